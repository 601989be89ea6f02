//! The solver: the problem, the data derived from its parts and bins, and the buffers kept from
//! fill to fill; its setup imports the parts and bins into jagua-rs.

use super::edge::Edge;
use super::index::EDGE_CELL_PER_PART;
use super::part::{core_of, pole_centres, PartData, SURROGATE};
use super::problem::{Problem, SetupError};
use super::queue::Pool;
use super::rng::Rng;
use super::slots::SLOTS_SCANNED;
use super::value::{TOUCH_BAND, TOUCH_REL};
use crate::geom::{bbox, ccw};
use crate::nest::geometry::Pose;
use crate::nest::shape::{shape_holes, shape_outline};
use glam::DVec2;
use jagua_rs::collision_detection::CDEConfig;
use jagua_rs::entities::Container;
use jagua_rs::io::ext_repr::{ExtContainer, ExtItem, ExtOrientation, ExtRotation, ExtShape};
use jagua_rs::io::import::Importer;
use rayon::prelude::*;
use std::time::Instant;

pub(super) struct Solver<'a> {
    pub(super) problem: &'a Problem,
    pub(super) parts: Vec<PartData>,
    pub(super) bins: Vec<BinData>,
    pub(super) rng: Rng,
    /// The cell size of the sheets' [`EdgeGrid`]s.
    pub(super) edge_cell: f64,
    /// Matches of a part edge up to which [`Slots`] scans them: [`SLOTS_SCANNED`]; the tests
    /// set it to compare the search with the scan.
    pub(super) slots_scanned: usize,
    /// The candidates' buffers, kept from fill to fill: a fill of a large job makes millions
    /// of candidates, and fresh buffers per sheet would be zeroed and copied as they grow;
    /// kept, they cost their peak size in memory for the solver's life.
    pub(super) pool: Pool,
    /// When the time limit runs out: a fill stops placing then, leaving the rest unplaced.
    pub(super) deadline: Option<Instant>,
}

pub(super) struct BinData {
    pub(super) container: Container,
    /// Where a part's raw polygon may lie: the container's bbox less the separation.
    pub(super) lo: DVec2,
    pub(super) hi: DVec2,
    /// The container's boundary as obstacle edges (outward = into the bin).
    pub(super) walls: Vec<Edge>,
}

pub(super) fn ext_shape_of(poly: &[DVec2]) -> ExtShape {
    ExtShape::SimplePolygon(jagua_rs::io::ext_repr::ExtSPolygon(
        poly.iter().map(|p| (p.x as f32, p.y as f32)).collect(),
    ))
}

impl<'a> Solver<'a> {
    pub(super) fn new(problem: &'a Problem, seed: u64) -> Result<Self, SetupError> {
        // Parts grown here are imported as they are; the bins, and a part whose growth
        // fails, get jagua-rs's own offset by half the separation.
        let grown_importer = Importer::new(
            CDEConfig {
                item_surrogate_config: SURROGATE,
            },
            None,
            None,
        );
        let importer = grown_importer
            .with_min_item_separation(problem.separation as f32)
            .map_err(|e| SetupError::Bin {
                bin: 0,
                why: e.to_string(),
            })?;
        // Importing a part (its inflated shape and what jagua-rs derives from it) is the slow
        // part of the setup: the parts are imported in parallel, and the first error in part
        // order is the one reported.
        let parts = problem
            .parts
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                // Each part is grown by half the separation here, its corners by a few chords
                // (see `geometry::inflated`), and given to jagua-rs as it is; only a part whose
                // growth is not one polygon is left to jagua-rs's buffer, a chord every 0.1 rad.
                // The collision tests' cost follows the parts' edge counts, so a few chords
                // per corner (a regular hexagon: 24 edges, against 66 from the buffer) keep
                // them cheap at a slightly larger grown outline.
                let grown = crate::nest::geometry::inflated(&p.shape, problem.separation / 2.0);
                let ext = ExtItem {
                    id: i as u64,
                    orientation: ExtOrientation {
                        rotation: ExtRotation::Continuous {},
                        reflection_axes: vec![],
                    },
                    shape: ext_shape_of(grown.as_deref().unwrap_or(&p.shape)),
                    min_quality: None,
                };
                let by = if grown.is_some() {
                    &grown_importer
                } else {
                    &importer
                };
                let item = by.import_item(&ext, i).map_err(|e| SetupError::Part {
                    part: i,
                    why: format!("{e:#}"),
                })?;
                Ok(PartData::new(item, p))
            })
            .collect::<Vec<Result<PartData, SetupError>>>()
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?;
        let mut bins = Vec::with_capacity(problem.bins.len());
        for (i, b) in problem.bins.iter().enumerate() {
            let container = importer
                .import_container(&ExtContainer {
                    id: i as u64,
                    shape: b.shape.clone(),
                    zones: vec![],
                })
                .map_err(|e| SetupError::Bin {
                    bin: i,
                    why: format!("{e:#}"),
                })?;
            let outline = ccw(shape_outline(&b.shape));
            let (lo, hi) = bbox(&outline);
            let sep = DVec2::splat(problem.separation);
            // The outer ring clockwise and the holes counter-clockwise: outward = into the bin.
            let mut rings = vec![outline.into_iter().rev().collect::<Vec<_>>()];
            rings.extend(shape_holes(&b.shape).into_iter().map(ccw));
            let walls = rings
                .iter()
                .flat_map(|r| (0..r.len()).filter_map(|i| Edge::new(r[i], r[(i + 1) % r.len()])))
                .collect();
            bins.push(BinData {
                container,
                lo: lo + sep,
                hi: hi - sep,
                walls,
            });
        }
        let mut diagonals: Vec<f64> = parts
            .iter()
            .map(|p| p.oriented[0].0.distance(p.oriented[0].1))
            .collect();
        diagonals.sort_by(f64::total_cmp);
        let median = diagonals.get(diagonals.len() / 2).copied().unwrap_or(0.0);
        let mut solver = Solver {
            problem,
            parts,
            bins,
            edge_cell: EDGE_CELL_PER_PART * median,
            rng: Rng(seed),
            pool: Pool::default(),
            deadline: None,
            slots_scanned: SLOTS_SCANNED,
        };
        // The jiggle of `settle` moves a part by up to its band; the clearance covers the
        // rounding of jagua-rs's f32 (1e-7 of the sheet, the clearance at least 2e-5 of it).
        for p in 0..solver.parts.len() {
            let (lo, hi) = solver.parts[p].oriented[0];
            solver.parts[p].band =
                (TOUCH_BAND * problem.clearance).max(TOUCH_REL * lo.distance(hi));
            solver.parts[p].touch_gaps = (0..solver.parts[p].polys.len())
                .map(|oi| solver.gaps_of(p, oi))
                .collect();
            let shrink = solver.band(p) + problem.clearance;
            let part = &mut solver.parts[p];
            part.core = core_of(part.item.shape_cd().surrogate(), shrink);
            part.core_probes = problem.parts[p]
                .orientations
                .iter()
                .map(|o| {
                    let centres = part.core.iter().flat_map(|c| pole_centres(c, o, part.pre));
                    centres.collect()
                })
                .collect();
        }
        Ok(solver)
    }

    pub(super) fn pose_of(&self, part: usize, oi: usize, translation: DVec2) -> Pose {
        self.problem.parts[part].orientations[oi].at(translation)
    }
}

/// Runs `work` on a thread of rayon's pool. The search's parallel steps are many and short (a
/// batch of collision tests, the values of one type's docks): started from a worker, each is
/// shared with the other threads and the starting thread takes its part, instead of the pool
/// being woken from outside and the caller sleeping until the step is done.
pub(super) fn in_pool<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| work())
}
