//! The search: jagua-rs answers "does this placed polygon collide?"; everything else is ours.
//!
//! Construction places the parts largest first; each goes to the first open sheet where some
//! allowed orientation fits, at the best of a set of candidate positions (the sheet's corner,
//! the right and top neighbours of every placed part, a few seeded samples), each pushed down
//! and left until it touches. Improvement then repeats, for a fixed seeded number of iterations
//! and at most until the time limit: take the weakest sheet and one or two others, empty them
//! and re-insert their parts in a perturbed order; accept if the objective (cost, sheets, stock
//! area, then Σ utilization² — which rewards an emptier last sheet) is not worse. The best
//! solution so far is always kept.
//!
//! Touching counts as a collision in jagua-rs. Parts are therefore inflated by half of
//! spacing + clearance, so two parts end up at least `spacing` apart in exact arithmetic even
//! where f32 rounding, jagua-rs's round-join buffer and its short-edge removal make its
//! polygons a little smaller than ours; the pushes stop within one clearance of contact.

use super::geometry::{bbox, Pose};
use glam::DVec2;
use jagua_rs::collision_detection::hazards::filter::NoFilter;
use jagua_rs::collision_detection::CDEConfig;
use jagua_rs::entities::{Container, Item, Layout as JLayout};
use jagua_rs::geometry::fail_fast::SPSurrogateConfig;
use jagua_rs::geometry::geo_traits::Transformable;
use jagua_rs::geometry::DTransformation;
use jagua_rs::io::ext_repr::{ExtContainer, ExtItem, ExtOrientation, ExtRotation, ExtShape};
use jagua_rs::io::import::Importer;
use std::sync::Arc;
use std::time::Instant;

/// Clearance per unit of spacing: jagua-rs's buffer approximates the rounded corners of an
/// inflated part by chords every 0.1 rad, which cut 1 − cos 0.05 ≈ 1.25e-3 of the offset.
const CLEARANCE_PER_SPACING: f64 = 1.5e-3;
/// Clearance per mm of sheet extent: jagua-rs works in f32 (relative rounding 6e-8) and drops
/// vertices closer than 1e-5 of a part's diameter, which may shave that much off a corner.
const CLEARANCE_PER_EXTENT: f64 = 2e-5;
/// Candidate positions sampled at random per orientation, besides the neighbours' corners.
const RANDOM_CANDIDATES: usize = 16;
/// Free candidates, best first before pushing, that are pushed per orientation.
const PUSHED_CANDIDATES: usize = 8;
/// Down-then-left push rounds per candidate.
const PUSH_ROUNDS: usize = 4;

/// The clearance kept beyond the spacing for a given spacing and largest sheet extent, mm.
pub fn clearance(spacing: f64, extent: f64) -> f64 {
    CLEARANCE_PER_SPACING * spacing + CLEARANCE_PER_EXTENT * extent
}

/// An allowed orientation of a part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// Degrees counter-clockwise.
    pub rotation_deg: f64,
    /// Mirror y first.
    pub mirrored: bool,
}

/// A part type of the problem.
#[derive(Debug, Clone)]
pub struct PartType {
    /// Counter-clockwise polygon in the part's own coordinates, mm.
    pub shape: Vec<DVec2>,
    /// Allowed orientations (non-empty).
    pub orientations: Vec<Orientation>,
    /// Copies to place.
    pub demand: usize,
}

/// A bin type: the jagua-rs container of the raw collision test and its stock.
#[derive(Clone)]
pub struct BinType {
    /// Container shape given to jagua-rs (before it deflates it by half the separation).
    pub shape: ExtShape,
    /// Copies available (`usize::MAX` = unlimited).
    pub stock: usize,
    /// Cost of using one.
    pub cost: u64,
    /// Area counted for utilization, mm².
    pub area: f64,
}

/// A problem: parts, bins and the separation.
#[derive(Clone)]
pub struct Problem {
    /// Part types.
    pub parts: Vec<PartType>,
    /// Bin types; a new sheet is opened from the first type, in this order, that holds the part.
    pub bins: Vec<BinType>,
    /// Separation given to jagua-rs: spacing + clearance, mm.
    pub separation: f64,
    /// Push resolution, mm.
    pub clearance: f64,
}

/// The search budget.
#[derive(Debug, Clone, Copy)]
pub struct Budget {
    /// Improvement iterations.
    pub max_iterations: usize,
    /// Wall-clock cap, s.
    pub time_limit_s: f64,
    /// Seed.
    pub seed: u64,
}

/// One placed copy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    /// Part type.
    pub part: usize,
    /// Copy number of that part type.
    pub copy: usize,
    /// The pose of the part's own coordinates on the sheet.
    pub pose: Pose,
}

/// One used bin.
#[derive(Debug, Clone)]
pub struct SolvedBin {
    /// Bin type.
    pub bin: usize,
    /// Placed copies.
    pub placed: Vec<Placed>,
    /// Placed part area / bin area.
    pub utilization: f64,
}

/// Search state reported to the progress callback.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Progress {
    /// Seconds since the search started.
    pub elapsed_s: f64,
    /// Improvement iterations done.
    pub iteration: usize,
    /// Iteration budget.
    pub max_iterations: usize,
    /// Sheets of the best solution so far.
    pub sheets: usize,
    /// Overall utilization of the best solution so far.
    pub utilization: f64,
}

/// The result of a search.
#[derive(Debug, Clone)]
pub struct Solved {
    /// Bins used, fullest first.
    pub bins: Vec<SolvedBin>,
    /// Copies placed nowhere (part, copy): the part fits no bin type, or stock ran out.
    pub unplaced: Vec<(usize, usize)>,
    /// Part types that fit no empty bin of any type in any allowed orientation.
    pub fits_nowhere: Vec<usize>,
    /// Iterations done.
    pub iterations: usize,
    /// Seconds spent.
    pub time_s: f64,
}

/// Errors setting up jagua-rs (bad geometry in an instance).
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// A part's polygon is not a valid simple polygon for jagua-rs.
    #[error("part {part}: {why}")]
    Part {
        /// Part type index.
        part: usize,
        /// jagua-rs's message.
        why: String,
    },
    /// A bin's shape is not valid.
    #[error("bin {bin}: {why}")]
    Bin {
        /// Bin type index.
        bin: usize,
        /// jagua-rs's message.
        why: String,
    },
}

/// A deterministic SplitMix64 generator (the search must not depend on a crate's stream).
#[derive(Debug, Clone)]
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Per part type: the jagua-rs item and, per orientation, the oriented raw bbox.
struct PartData {
    item: Arc<Item>,
    /// jagua-rs's centring: internal = original + pre.
    pre: DVec2,
    area: f64,
    /// (lo, hi) of the oriented shape (pose without translation).
    oriented: Vec<(DVec2, DVec2)>,
}

struct BinData {
    container: Container,
    /// Where a part's raw polygon may lie: the container's bbox less the separation.
    lo: DVec2,
    hi: DVec2,
}

#[derive(Clone)]
struct SheetState {
    bin: usize,
    layout: JLayout,
    placed: Vec<Placed>,
    /// Raw bbox of each placed copy, for candidate positions.
    boxes: Vec<(DVec2, DVec2)>,
    area: f64,
}

struct Solver<'a> {
    problem: &'a Problem,
    parts: Vec<PartData>,
    bins: Vec<BinData>,
    rng: Rng,
}

fn ext_shape_of(poly: &[DVec2]) -> ExtShape {
    ExtShape::SimplePolygon(jagua_rs::io::ext_repr::ExtSPolygon(
        poly.iter().map(|p| (p.x as f32, p.y as f32)).collect(),
    ))
}

impl<'a> Solver<'a> {
    fn new(problem: &'a Problem, seed: u64) -> Result<Self, SetupError> {
        let importer = Importer::new(
            CDEConfig {
                item_surrogate_config: SPSurrogateConfig::none(),
            },
            None,
            None,
        )
        .with_min_item_separation(problem.separation as f32)
        .map_err(|e| SetupError::Bin {
            bin: 0,
            why: e.to_string(),
        })?;
        let mut parts = Vec::with_capacity(problem.parts.len());
        for (i, p) in problem.parts.iter().enumerate() {
            let ext = ExtItem {
                id: i as u64,
                orientation: ExtOrientation {
                    rotation: ExtRotation::Continuous {},
                    reflection_axes: vec![],
                },
                shape: ext_shape_of(&p.shape),
                min_quality: None,
            };
            let item = importer
                .import_item(&ext, i)
                .map_err(|e| SetupError::Part {
                    part: i,
                    why: format!("{e:#}"),
                })?;
            let (tx, ty) = item.shape_orig().pre_transform.translation();
            let oriented = p
                .orientations
                .iter()
                .map(|o| {
                    let pose = Pose {
                        rotation_deg: o.rotation_deg,
                        mirrored: o.mirrored,
                        translation: DVec2::ZERO,
                    };
                    bbox(&p.shape.iter().map(|&q| pose.apply(q)).collect::<Vec<_>>())
                })
                .collect();
            parts.push(PartData {
                item,
                pre: DVec2::new(f64::from(tx), f64::from(ty)),
                area: super::geometry::signed_area(&p.shape).abs(),
                oriented,
            });
        }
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
            let (lo, hi) = bbox(&super::instance::shape_outline(&b.shape));
            let sep = DVec2::splat(problem.separation);
            bins.push(BinData {
                container,
                lo: lo + sep,
                hi: hi - sep,
            });
        }
        Ok(Solver {
            problem,
            parts,
            bins,
            rng: Rng(seed),
        })
    }

    fn empty_sheet(&self, bin: usize) -> SheetState {
        SheetState {
            bin,
            layout: JLayout::new(self.bins[bin].container.clone()),
            placed: Vec::new(),
            boxes: Vec::new(),
            area: 0.0,
        }
    }

    /// The jagua-rs transformation of part `part` at `pose`.
    fn d_transf(&self, part: usize, pose: &Pose) -> DTransformation {
        let pre = self.parts[part].pre;
        let t = pose.translation - pose.linear(pre);
        DTransformation::new(
            pose.rotation_deg.to_radians() as f32,
            (t.x as f32, t.y as f32),
        )
        .with_reflection(pose.mirrored)
    }

    fn is_free(&self, sheet: &SheetState, part: usize, pose: &Pose) -> bool {
        let d = self.d_transf(part, pose);
        let shape = self.parts[part]
            .item
            .shape_cd()
            .transform_clone(&d.compose());
        !sheet.layout.cde().detect_poly_collision(&shape, &NoFilter)
    }

    /// Pushes a free pose along `dir` (a unit axis, negative) as far as it stays free.
    fn push(&self, sheet: &SheetState, part: usize, pose: Pose, dir: DVec2, room: f64) -> Pose {
        let eps = self.problem.clearance;
        if room <= eps {
            return pose;
        }
        let at = |d: f64| Pose {
            translation: pose.translation + dir * d,
            ..pose
        };
        if self.is_free(sheet, part, &at(room)) {
            return at(room);
        }
        let (mut free, mut hit) = (0.0, room);
        while hit - free > eps {
            let mid = 0.5 * (free + hit);
            if self.is_free(sheet, part, &at(mid)) {
                free = mid;
            } else {
                hit = mid;
            }
        }
        at(free)
    }

    /// The best free pose of `part` on `sheet`, if any: (score, orientation, pose).
    fn best_pose(&mut self, sheet: &SheetState, part: usize) -> Option<(f64, Pose)> {
        let bin = &self.bins[sheet.bin];
        let (ulo, uhi) = (bin.lo, bin.hi);
        let gap = self.problem.separation + 2.0 * self.problem.clearance;
        let mut best: Option<(f64, Pose)> = None;
        let n_orient = self.problem.parts[part].orientations.len();
        for oi in 0..n_orient {
            let o = self.problem.parts[part].orientations[oi];
            let (lo, hi) = self.parts[part].oriented[oi];
            let size = hi - lo;
            if size.x > uhi.x - ulo.x || size.y > uhi.y - ulo.y {
                continue;
            }
            // Anchors for the oriented bbox's lower-left corner.
            let mut anchors = vec![ulo];
            for &(a, b) in &sheet.boxes {
                anchors.push(DVec2::new(b.x + gap, a.y));
                anchors.push(DVec2::new(a.x, b.y + gap));
                anchors.push(DVec2::new(b.x + gap, ulo.y));
                anchors.push(DVec2::new(ulo.x, b.y + gap));
            }
            for _ in 0..RANDOM_CANDIDATES {
                anchors.push(DVec2::new(
                    ulo.x + self.rng.unit() * (uhi.x - ulo.x - size.x),
                    ulo.y + self.rng.unit() * (uhi.y - ulo.y - size.y),
                ));
            }
            let mut free: Vec<(f64, Pose)> = Vec::new();
            for a in anchors {
                if a.x + size.x > uhi.x || a.y + size.y > uhi.y {
                    continue;
                }
                let pose = Pose {
                    rotation_deg: o.rotation_deg,
                    mirrored: o.mirrored,
                    translation: a - lo,
                };
                if self.is_free(sheet, part, &pose) {
                    free.push((score(&pose, lo, hi), pose));
                }
            }
            free.sort_by(|a, b| a.0.total_cmp(&b.0));
            free.dedup_by(|a, b| {
                a.1.translation.distance(b.1.translation) < self.problem.clearance
            });
            for &(_, start) in free.iter().take(PUSHED_CANDIDATES) {
                let mut pose = start;
                for _ in 0..PUSH_ROUNDS {
                    let before = pose.translation;
                    let room_y = pose.translation.y + lo.y - ulo.y;
                    pose = self.push(sheet, part, pose, DVec2::NEG_Y, room_y);
                    let room_x = pose.translation.x + lo.x - ulo.x;
                    pose = self.push(sheet, part, pose, DVec2::NEG_X, room_x);
                    if pose.translation.distance(before) <= self.problem.clearance {
                        break;
                    }
                }
                let s = score(&pose, lo, hi);
                if best.is_none_or(|(b, _)| s < b) {
                    best = Some((s, pose));
                }
            }
        }
        best
    }

    fn place(&self, sheet: &mut SheetState, part: usize, copy: usize, pose: Pose) {
        let d = self.d_transf(part, &pose);
        sheet.layout.place_item(&self.parts[part].item, d);
        let oi = self.problem.parts[part]
            .orientations
            .iter()
            .position(|o| o.rotation_deg == pose.rotation_deg && o.mirrored == pose.mirrored)
            .unwrap_or(0);
        let (lo, hi) = self.parts[part].oriented[oi];
        sheet
            .boxes
            .push((lo + pose.translation, hi + pose.translation));
        sheet.placed.push(Placed { part, copy, pose });
        sheet.area += self.parts[part].area;
    }

    /// Inserts copies first-fit into `sheets`, opening new ones from the stock in `used`.
    /// Returns the copies that found no place.
    fn insert(
        &mut self,
        sheets: &mut Vec<SheetState>,
        used: &mut [usize],
        copies: &[(usize, usize)],
    ) -> Vec<(usize, usize)> {
        let mut left = Vec::new();
        'copies: for &(part, copy) in copies {
            for sheet in sheets.iter_mut() {
                if let Some((_, pose)) = self.best_pose(sheet, part) {
                    self.place(sheet, part, copy, pose);
                    continue 'copies;
                }
            }
            for (bin, n_used) in used.iter_mut().enumerate() {
                if *n_used >= self.problem.bins[bin].stock {
                    continue;
                }
                let mut sheet = self.empty_sheet(bin);
                if let Some((_, pose)) = self.best_pose(&sheet, part) {
                    self.place(&mut sheet, part, copy, pose);
                    *n_used += 1;
                    sheets.push(sheet);
                    continue 'copies;
                }
            }
            left.push((part, copy));
        }
        left
    }

    fn utilization(&self, s: &SheetState) -> f64 {
        s.area / self.problem.bins[s.bin].area
    }

    /// Lexicographic objective, smaller is better.
    fn objective(&self, sheets: &[SheetState], unplaced: usize) -> (usize, u64, usize, f64, f64) {
        let cost = sheets.iter().map(|s| self.problem.bins[s.bin].cost).sum();
        let area: f64 = sheets.iter().map(|s| self.problem.bins[s.bin].area).sum();
        let sq: f64 = sheets.iter().map(|s| self.utilization(s).powi(2)).sum();
        (unplaced, cost, sheets.len(), area, -sq)
    }
}

/// Bottom-left score along the sheet's length: the part's right edge, then its top edge.
fn score(pose: &Pose, lo: DVec2, hi: DVec2) -> f64 {
    let right = pose.translation.x + hi.x;
    let top = pose.translation.y + hi.y;
    let _ = lo;
    right + top
}

fn better(a: (usize, u64, usize, f64, f64), b: (usize, u64, usize, f64, f64)) -> bool {
    // Strictly better by the lexicographic order; areas compared with a relative tolerance so
    // that float noise never decides.
    const REL: f64 = 1e-12;
    if a.0 != b.0 {
        return a.0 < b.0;
    }
    if a.1 != b.1 {
        return a.1 < b.1;
    }
    if a.2 != b.2 {
        return a.2 < b.2;
    }
    if (a.3 - b.3).abs() > REL * a.3.abs().max(1.0) {
        return a.3 < b.3;
    }
    a.4 < b.4 - REL
}

/// Solves `problem` (pure apart from the clock for the time cap).
pub fn solve(
    problem: &Problem,
    budget: Budget,
    progress: &dyn Fn(Progress),
) -> Result<Solved, SetupError> {
    let start = Instant::now();
    let mut solver = Solver::new(problem, budget.seed)?;
    // Which part types fit an empty bin at all.
    let mut fits_nowhere = Vec::new();
    for part in 0..problem.parts.len() {
        let fits = (0..solver.bins.len()).any(|b| {
            let sheet = solver.empty_sheet(b);
            solver.best_pose(&sheet, part).is_some()
        });
        if !fits {
            fits_nowhere.push(part);
        }
    }
    let mut copies: Vec<(usize, usize)> = problem
        .parts
        .iter()
        .enumerate()
        .filter(|(i, _)| !fits_nowhere.contains(i))
        .flat_map(|(i, p)| (0..p.demand).map(move |c| (i, c)))
        .collect();
    copies.sort_by(|a, b| {
        solver.parts[b.0]
            .area
            .total_cmp(&solver.parts[a.0].area)
            .then(a.cmp(b))
    });
    let mut used = vec![0usize; problem.bins.len()];
    let mut sheets = Vec::new();
    let mut unplaced = solver.insert(&mut sheets, &mut used, &copies);
    let mut best = (sheets.clone(), unplaced.clone());
    let mut best_obj = solver.objective(&sheets, unplaced.len());
    let report = |it: usize, sheets: &[SheetState], solver: &Solver| {
        let area: f64 = sheets.iter().map(|s| s.area).sum();
        let total: f64 = sheets.iter().map(|s| problem.bins[s.bin].area).sum();
        progress(Progress {
            elapsed_s: start.elapsed().as_secs_f64(),
            iteration: it,
            max_iterations: budget.max_iterations,
            sheets: sheets.len(),
            utilization: if total > 0.0 { area / total } else { 0.0 },
        });
        let _ = solver;
    };
    report(0, &sheets, &solver);
    let mut iterations = 0;
    while iterations < budget.max_iterations && sheets.len() > 1 {
        if start.elapsed().as_secs_f64() > budget.time_limit_s {
            break;
        }
        iterations += 1;
        // The weakest sheet, and one or two others at random.
        let weakest = (0..sheets.len())
            .min_by(|&a, &b| {
                solver
                    .utilization(&sheets[a])
                    .total_cmp(&solver.utilization(&sheets[b]))
                    .then(b.cmp(&a))
            })
            .unwrap_or(0);
        let mut chosen = vec![weakest];
        let extra = 1 + solver.rng.below(2);
        for _ in 0..extra {
            let s = solver.rng.below(sheets.len());
            if !chosen.contains(&s) {
                chosen.push(s);
            }
        }
        let mut trial: Vec<SheetState> = Vec::with_capacity(sheets.len());
        let mut removed: Vec<(usize, usize)> = unplaced.clone();
        let mut trial_used = vec![0usize; problem.bins.len()];
        for (i, s) in sheets.iter().enumerate() {
            if chosen.contains(&i) {
                removed.extend(s.placed.iter().map(|p| (p.part, p.copy)));
            } else {
                trial_used[s.bin] += 1;
                trial.push(s.clone());
            }
        }
        // Reopen the chosen non-weakest sheets empty, so their parts have a home first.
        let mut reopened: Vec<SheetState> = Vec::new();
        for &c in &chosen[1..] {
            trial_used[sheets[c].bin] += 1;
            reopened.push(solver.empty_sheet(sheets[c].bin));
        }
        // Perturbed largest-first order.
        let mut keyed: Vec<(f64, (usize, usize))> = removed
            .iter()
            .map(|&pc| {
                (
                    solver.parts[pc.0].area * (0.6 + 0.8 * solver.rng.unit()),
                    pc,
                )
            })
            .collect();
        keyed.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let order: Vec<(usize, usize)> = keyed.into_iter().map(|(_, pc)| pc).collect();
        let mut pool: Vec<SheetState> = reopened;
        pool.append(&mut trial);
        let left = solver.insert(&mut pool, &mut trial_used, &order);
        pool.retain(|s| !s.placed.is_empty());
        let obj = solver.objective(&pool, left.len());
        let cur = solver.objective(&sheets, unplaced.len());
        if !better(cur, obj) {
            sheets = pool;
            unplaced = left;
            if better(obj, best_obj) {
                best_obj = obj;
                best = (sheets.clone(), unplaced.clone());
            }
        }
        report(iterations, &best.0, &solver);
    }
    let (mut sheets, unplaced) = best;
    sheets.sort_by(|a, b| solver.utilization(b).total_cmp(&solver.utilization(a)));
    let bins = sheets
        .iter()
        .map(|s| SolvedBin {
            bin: s.bin,
            placed: s.placed.clone(),
            utilization: solver.utilization(s),
        })
        .collect();
    Ok(Solved {
        bins,
        unplaced,
        fits_nowhere,
        iterations,
        time_s: start.elapsed().as_secs_f64(),
    })
}
