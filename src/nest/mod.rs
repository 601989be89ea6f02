//! Nesting (DESIGN §6): the plates' footprints placed on stock sheets, and the `plateshell nest`
//! solver for any jagua-rs bin-packing instance.
//!
//! This module owns the parts (each plate's footprint in its frame: the union of its outer and
//! inner outlines), the allowed orientations (`free`, `steps`, `grain`, optionally mirrored),
//! the search ([`search`]: jagua-rs for collision detection only; construction and improvement
//! are ours), the proven lower bounds on the sheets (`bound`), the [`Layout`] it returns and the
//! drawings of the used sheets.
//!
//! Sheet coordinates: x along the sheet's length, y along its width, origin at a corner, mm.
//! A placement maps the panel frame to the sheet: mirror y → −y first when `mirrored`, then
//! rotate by `rotation_deg` counter-clockwise about the frame origin, then translate by (x, y).
//!
//! Determinism: the improvement phase runs a fixed, seeded number of iterations
//! (`max_iterations`, by default sized to the number of panels); the time limit only caps it,
//! and says so in a `nest-time-limit` warning. The same job therefore gives the same layout on
//! any machine fast enough to finish the iterations within the limit.

mod bound;
mod congruent;
mod geometry;
mod instance;
mod options;
pub(crate) mod search;
mod shape;

pub use geometry::{footprint, Pose};
pub use instance::{
    nest_instance, nest_instance_within, parse_instance, InstanceResult, NestError,
    INSTANCE_MAX_ITERATIONS,
};
pub use options::{
    Nesting, Rotation, Sheet, DEFAULT_ITERATION_PARTS, DEFAULT_MAX_ITERATIONS,
    DEFAULT_MIN_ITERATIONS,
};
pub use search::{Budget, Progress};

use crate::diagnostics::{Diagnostic, Level};
use crate::fabricate::gate::Gate;
use crate::fabricate::Plates;
use crate::geom::rectangle;
use crate::labels::{label_or_id, panel_label};
use glam::DVec2;
use jagua_rs::io::ext_repr::ExtShape;
use search::{BinType, Orientation, PartType, Problem};
use serde::Serialize;
use std::sync::atomic::AtomicBool;

/// Angles per turn sampled for `rotation = "free"` (and jagua-rs `continuous` rotation), besides
/// each part's minimum-area-rectangle alignments: every 15°.
pub const FREE_ROTATION_STEPS: usize = 24;

/// Where one panel lies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Placement {
    /// Index into [`Layout::sheets`].
    pub sheet: usize,
    /// Translation x (along the sheet's length), mm.
    pub x: f64,
    /// Translation y (along the sheet's width), mm.
    pub y: f64,
    /// Rotation, degrees counter-clockwise, in [0, 360).
    pub rotation_deg: f64,
    /// Mirrored (y → −y) before the rotation.
    pub mirrored: bool,
}

impl Placement {
    /// The pose as a transform.
    pub fn pose(&self) -> Pose {
        Pose {
            rotation_deg: self.rotation_deg,
            mirrored: self.mirrored,
            translation: DVec2::new(self.x, self.y),
        }
    }
}

/// One used sheet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SheetUse {
    /// Index in [`Layout::sheets`] (0-based; `sheet-001` is 0).
    pub id: usize,
    /// Index of the stock size in [`Nesting::sheets`].
    pub stock: usize,
    /// Stock name.
    pub name: String,
    /// Width (sheet y), mm.
    pub width_mm: f64,
    /// Length (sheet x), mm.
    pub length_mm: f64,
    /// Panels on it, sorted.
    pub panels: Vec<usize>,
    /// Footprint area / sheet area.
    pub utilization: f64,
}

/// The figures of report.json `nesting`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NestSummary {
    /// Sheets used.
    pub sheets_used: usize,
    /// The best proven lower bound on the sheets: the larger of [`Self::area_lower_bound`]
    /// and the bound from the parts' chords across the sheet (docs/nesting.md, "Lower bounds").
    pub lower_bound: usize,
    /// ⌈Σ footprint area grown by half the spacing ÷ the largest usable sheet area grown
    /// likewise⌉.
    pub area_lower_bound: usize,
    /// Σ footprint area / Σ used sheet area.
    pub utilization: f64,
    /// Per used sheet, in sheet order.
    pub utilization_per_sheet: Vec<f64>,
    /// Spacing, mm.
    pub spacing_mm: f64,
    /// Edge margin, mm.
    pub edge_margin_mm: f64,
    /// Extra distance kept beyond spacing and margin because touching counts as collision, mm.
    pub clearance_mm: f64,
    /// Distinct outlines nested: panels of one shape in an allowed orientation, vertex for
    /// vertex within a micron (the pairs of a symmetric shell), count once.
    pub part_types: usize,
    /// Improvement iterations done (equal to the budget unless the time limit stopped it, or
    /// the layout reached its lower bound first).
    pub iterations: usize,
    /// The improvement budget, `max_iterations`.
    pub max_iterations: usize,
    /// The time limit stopped the search before its budget: the layout depends on the
    /// machine's speed (a `nest-time-limit` warning says so).
    pub time_limit_reached: bool,
    /// Ctrl-C stopped the search: the layout is the best found so far, not the job's
    /// reproducible result (a `nest-interrupted` warning says so).
    pub interrupted: bool,
    /// Search seed.
    pub random_seed: u64,
    /// Seconds spent (not part of the reproducible output).
    pub time_s: f64,
}

/// The nested plates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Layout {
    /// Used sheets, fullest first.
    pub sheets: Vec<SheetUse>,
    /// Per panel id: its placement, or `None` with an error diagnostic naming it.
    pub placements: Vec<Option<Placement>>,
    /// Figures.
    pub summary: NestSummary,
    /// Panels that fit no sheet or found no stock left.
    pub diagnostics: Vec<Diagnostic>,
}

/// One part drawn on a sheet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrawnPart {
    /// Label written inside it.
    pub label: String,
    /// Cut contour in sheet coordinates (the footprint), counter-clockwise.
    pub polygon: Vec<DVec2>,
    /// The other face's contour where it differs (plates: the inner face), sheet coordinates.
    pub inner: Option<Vec<DVec2>>,
}

/// A sheet's stock as drawn, sheet coordinates, mm: what the sheet drawings and the cut files
/// draw for reference around the parts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stock {
    /// Outline.
    pub outline: Vec<DVec2>,
    /// Holes in it.
    pub holes: Vec<Vec<DVec2>>,
    /// The usable area inside the edge margin, if there is one.
    pub usable: Option<Vec<DVec2>>,
}

/// A used sheet as the nester sees it, as plain geometry: each part's footprint (what it takes
/// up on the sheet), for the sheet pages of the assembly PDF and the SVGs of `plateshell nest`.
/// The cut files draw the same sheets as `export::dxf::CutSheet`: both faces and the edge notes
/// of each part instead of its footprint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SheetDrawing {
    /// Title.
    pub name: String,
    /// The stock.
    pub stock: Stock,
    /// Parts.
    pub parts: Vec<DrawnPart>,
}

/// The allowed orientations of a part under `spec`.
fn orientations(spec: &Nesting, part: &[DVec2]) -> Vec<Orientation> {
    let mut angles: Vec<f64> = match spec.rotation {
        Rotation::Grain => vec![0.0, 180.0],
        Rotation::Steps(s) => {
            let n = (360.0 / s).round() as usize;
            (0..n).map(|i| i as f64 * 360.0 / n as f64).collect()
        }
        Rotation::Free => {
            let mut a: Vec<f64> = (0..FREE_ROTATION_STEPS)
                .map(|i| i as f64 * 360.0 / FREE_ROTATION_STEPS as f64)
                .collect();
            a.extend(geometry::min_rectangle_angles(part));
            a
        }
    };
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let mut out: Vec<Orientation> = angles
        .iter()
        .map(|&a| Orientation {
            rotation_deg: a,
            mirrored: false,
        })
        .collect();
    if spec.mirror {
        out.extend(angles.iter().map(|&a| Orientation {
            rotation_deg: a,
            mirrored: true,
        }));
    }
    out
}

/// The footprint of each plate in its frame (the union of outer and inner faces).
pub fn footprints(plates: &Plates) -> Vec<Vec<DVec2>> {
    plates
        .plates
        .iter()
        .map(|p| footprint(&p.outline, &p.inner_outline))
        .collect()
}

/// Nests the plates the gate lets through on the stock sheets of `spec` (pure apart from the
/// clock that caps the improvement phase). Every buildable panel is placed exactly once or
/// named in an error diagnostic; an unbuildable one is never placed (the gate's own error
/// names it).
pub fn nest_plates(
    plates: &Plates,
    gate: &Gate,
    spec: &Nesting,
    progress: &dyn Fn(Progress),
    interrupt: Option<&AtomicBool>,
) -> Layout {
    let parts = footprints(plates);
    let buildable: Vec<usize> = (0..parts.len()).filter(|&p| gate.is_buildable(p)).collect();
    nest_selected(&parts, &buildable, spec, progress, interrupt)
}

/// [`nest_plates`] for plain footprints (panel id = index), counter-clockwise, mm: every part
/// is nested.
pub fn nest_parts(parts: &[Vec<DVec2>], spec: &Nesting, progress: &dyn Fn(Progress)) -> Layout {
    let all: Vec<usize> = (0..parts.len()).collect();
    nest_selected(parts, &all, spec, progress, None)
}

/// Nests the parts whose ids (indices into `parts`, ascending) are `selected`; the layout has
/// a placement slot for every part, `None` for those not selected.
fn nest_selected(
    parts: &[Vec<DVec2>],
    selected: &[usize],
    spec: &Nesting,
    progress: &dyn Fn(Progress),
    interrupt: Option<&AtomicBool>,
) -> Layout {
    let s = spec.spacing_mm;
    let m = spec.edge_margin_mm;
    let extent = spec
        .sheets
        .iter()
        .map(|sh| sh.length_mm.max(sh.width_mm))
        .fold(0.0, f64::max);
    let clearance = search::clearance(s, extent);
    let separation = s + clearance;
    // New sheets are opened largest first (fewest sheets); stock order breaks ties.
    let mut order: Vec<usize> = (0..spec.sheets.len()).collect();
    order.sort_by(|&a, &b| {
        let area = |i: usize| spec.sheets[i].length_mm * spec.sheets[i].width_mm;
        area(b).total_cmp(&area(a)).then(a.cmp(&b))
    });
    // jagua-rs deflates the container by separation/2 and inflates parts by separation/2, so a
    // part's own polygon stays `separation` inside the container: the container is the sheet
    // less (margin − separation).
    let bins: Vec<BinType> = order
        .iter()
        .map(|&i| {
            let sh = &spec.sheets[i];
            let inset = m - separation;
            BinType {
                shape: ExtShape::Rectangle {
                    x_min: inset as f32,
                    y_min: inset as f32,
                    width: (sh.length_mm - 2.0 * inset) as f32,
                    height: (sh.width_mm - 2.0 * inset) as f32,
                },
                stock: sh.count.unwrap_or(usize::MAX),
                cost: 1,
                area: sh.length_mm * sh.width_mm,
            }
        })
        .collect();
    let panel_types: Vec<PartType> = selected
        .iter()
        .map(|&p| PartType {
            shape: crate::geom::ccw(parts[p].clone()),
            orientations: orientations(spec, &parts[p]),
            demand: 1,
        })
        .collect();
    let bounds = sheet_bounds(&panel_types, spec);
    // Panels of one shape are one part type (see `congruent`). The tolerance stays well
    // inside the clearance, which is what a copy a little off the nested outline uses up.
    let shapes: Vec<Vec<DVec2>> = panel_types.iter().map(|t| t.shape.clone()).collect();
    let selected_orientations: Vec<Vec<Orientation>> =
        panel_types.into_iter().map(|t| t.orientations).collect();
    let tolerance = congruent::TOLERANCE_MM.min(clearance / 4.0);
    let mut groups = congruent::group(&shapes, &selected_orientations, tolerance);
    // From here on a member's `panel` is the part's own id; shapes and orientations are
    // looked up by it.
    let mut panel_orientations: Vec<Vec<Orientation>> = vec![Vec::new(); parts.len()];
    let mut panel_shapes: Vec<Vec<DVec2>> = vec![Vec::new(); parts.len()];
    for ((&p, o), shape) in selected.iter().zip(selected_orientations).zip(shapes) {
        panel_orientations[p] = o;
        panel_shapes[p] = shape;
    }
    for m in groups.iter_mut().flat_map(|g| g.members.iter_mut()) {
        m.panel = selected[m.panel];
    }
    let part_types: Vec<PartType> = groups
        .iter()
        .map(|g| {
            let first = g.members[0].panel;
            PartType {
                shape: panel_shapes[first].clone(),
                orientations: panel_orientations[first].clone(),
                demand: g.members.len(),
            }
        })
        .collect();
    let problem = Problem {
        parts: part_types,
        bins,
        separation,
        clearance,
        min_bins: bounds.best(),
    };
    let max_iterations = spec.iterations_for(selected.len());
    let budget = Budget {
        max_iterations,
        time_limit_s: spec.time_limit_s,
        seed: spec.random_seed,
        interrupt,
    };
    let mut diagnostics = Vec::new();
    let solved = match search::solve(&problem, budget, progress) {
        Ok(solved) => solved,
        Err(e) => {
            // A footprint jagua-rs cannot take (degenerate polygon): name its panels (the
            // search names the part type), place nothing.
            let failed = match &e {
                search::SetupError::Part { part, why } => {
                    let panels: Vec<usize> =
                        groups[*part].members.iter().map(|m| m.panel).collect();
                    Diagnostic::new(
                        Level::Error,
                        "nest-failed",
                        format!("nesting could not start: panels {}: {why}", labels(&panels)),
                    )
                    .with_panels(panels)
                }
                search::SetupError::Bin { .. } => Diagnostic::new(
                    Level::Error,
                    "nest-failed",
                    format!("nesting could not start: {e}"),
                ),
            };
            // The other panels are not out of stock: nothing was nested. They are named, so
            // that every panel is on a sheet or in an error.
            let mut others: Vec<usize> = groups
                .iter()
                .flat_map(|g| g.members.iter().map(|m| m.panel))
                .filter(|p| !failed.panels.contains(p))
                .collect();
            others.sort_unstable();
            diagnostics.push(failed);
            if !others.is_empty() {
                diagnostics.push(
                    Diagnostic::new(
                        Level::Error,
                        "nest-not-started",
                        format!(
                            "panels {} were not nested: the nesting could not start (see \
                             nest-failed)",
                            labels(&others)
                        ),
                    )
                    .with_panels(others),
                );
            }
            search::Solved {
                bins: Vec::new(),
                unplaced: Vec::new(),
                fits_nowhere: Vec::new(),
                iterations: 0,
                time_capped: false,
                construction_cut: false,
                interrupted: false,
                time_s: 0.0,
            }
        }
    };
    let mut placements: Vec<Option<Placement>> = vec![None; parts.len()];
    let mut sheets = Vec::new();
    for (id, b) in solved.bins.iter().enumerate() {
        let stock = order[b.bin];
        let sh = &spec.sheets[stock];
        let mut panels = Vec::with_capacity(b.placed.len());
        for p in &b.placed {
            let (panel, pose) = groups[p.part].member_pose(
                p.copy,
                p.orientation,
                p.pose.translation,
                &panel_orientations,
            );
            placements[panel] = Some(Placement {
                sheet: id,
                x: pose.translation.x,
                y: pose.translation.y,
                rotation_deg: pose.rotation_deg.rem_euclid(360.0),
                mirrored: pose.mirrored,
            });
            panels.push(panel);
        }
        panels.sort_unstable();
        sheets.push(SheetUse {
            id,
            stock,
            name: sh.name.clone(),
            width_mm: sh.width_mm,
            length_mm: sh.length_mm,
            panels,
            utilization: b.utilization,
        });
    }
    for &t in &solved.fits_nowhere {
        for m in &groups[t].members {
            diagnostics.push(fits_nowhere(m.panel, &parts[m.panel], spec));
        }
    }
    let mut no_stock: Vec<usize> = solved
        .unplaced
        .iter()
        .map(|&(t, c)| groups[t].members[c].panel)
        .collect();
    no_stock.sort_unstable();
    if !no_stock.is_empty() && solved.construction_cut {
        diagnostics.push(
            Diagnostic::new(
                Level::Error,
                "panel-not-nested",
                format!(
                    "panels {} were not placed: the time limit (time_limit_s = {}) ran out \
                     while the first layout was built; raise time_limit_s",
                    labels(&no_stock),
                    spec.time_limit_s
                ),
            )
            .with_panels(no_stock),
        );
    } else if !no_stock.is_empty() {
        diagnostics.push(
            Diagnostic::new(
                Level::Error,
                "sheet-stock-exhausted",
                format!(
                    "panels {} fit a sheet but no stock is left: raise a sheet's count or add \
                     a size",
                    labels(&no_stock)
                ),
            )
            .with_panels(no_stock),
        );
    }
    if solved.interrupted {
        diagnostics.push(Diagnostic::new(
            Level::Warning,
            "nest-interrupted",
            format!(
                "interrupted after {} of {max_iterations} iterations: the layout is the best \
                 found so far, not the job's reproducible result",
                solved.iterations
            ),
        ));
    }
    if solved.time_capped {
        diagnostics.push(time_limit_warning(
            solved.iterations,
            max_iterations,
            spec.time_limit_s,
        ));
    }
    let placed_area: f64 = sheets
        .iter()
        .flat_map(|s| s.panels.iter())
        .map(|&p| crate::geom::signed_area(&parts[p]).abs())
        .sum();
    let sheet_area: f64 = sheets.iter().map(|s| s.length_mm * s.width_mm).sum();
    Layout {
        summary: NestSummary {
            sheets_used: sheets.len(),
            lower_bound: bounds.best(),
            area_lower_bound: bounds.area,
            utilization: if sheet_area > 0.0 {
                placed_area / sheet_area
            } else {
                0.0
            },
            utilization_per_sheet: sheets.iter().map(|s| s.utilization).collect(),
            spacing_mm: s,
            edge_margin_mm: m,
            clearance_mm: clearance,
            part_types: groups.len(),
            iterations: solved.iterations,
            max_iterations,
            time_limit_reached: solved.time_capped,
            interrupted: solved.interrupted,
            random_seed: spec.random_seed,
            time_s: solved.time_s,
        },
        sheets,
        placements,
        diagnostics,
    }
}

/// The lower bounds on the sheets for the parts in their allowed orientations on the stock
/// sizes of `spec`, less the edge margin.
fn sheet_bounds(parts: &[PartType], spec: &Nesting) -> bound::SheetBounds {
    let oriented: Vec<Vec<Vec<DVec2>>> = parts
        .iter()
        .map(|p| {
            p.orientations
                .iter()
                .map(|o| o.at(DVec2::ZERO).apply_polygon(&p.shape))
                .collect()
        })
        .collect();
    let m = spec.edge_margin_mm;
    let stock: Vec<bound::Usable> = spec
        .sheets
        .iter()
        .map(|sh| bound::Usable {
            length: sh.length_mm - 2.0 * m,
            width: sh.width_mm - 2.0 * m,
        })
        .collect();
    bound::sheet_bounds(&oriented, &stock, spec.spacing_mm)
}

/// The error for a panel that fits no sheet, with its size and, if it would fit exactly
/// (within the clearance), the hint that touching counts as collision.
fn fits_nowhere(panel: usize, part: &[DVec2], spec: &Nesting) -> Diagnostic {
    let (lo, hi) = crate::geom::bbox(part);
    let size = hi - lo;
    let largest = spec
        .sheets
        .iter()
        .map(|s| {
            format!(
                "{:?} usable {} × {} mm",
                s.name,
                s.width_mm - 2.0 * spec.edge_margin_mm,
                s.length_mm - 2.0 * spec.edge_margin_mm
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    Diagnostic::new(
        Level::Error,
        "panel-fits-no-sheet",
        format!(
            "panel {} ({:.1} × {:.1} mm along its grain × across) fits no sheet in any \
             allowed orientation ({largest}); a part must stay clear of the margin line, so an \
             exact fit needs a slightly smaller edge_margin_mm, a larger sheet or rotation = \"free\"",
            panel_label(panel),
            size.x,
            size.y
        ),
    )
    .with_panels(vec![panel])
}

/// The warning that the time limit cut the search short, so the layout depends on the machine.
fn time_limit_warning(done: usize, budget: usize, limit_s: f64) -> Diagnostic {
    Diagnostic::new(
        Level::Warning,
        "nest-time-limit",
        format!(
            "time limit reached after {done} of {budget} iterations; the layout depends on the \
             machine's speed (raise time_limit_s = {limit_s} or lower max_iterations for \
             identical reruns)"
        ),
    )
}

/// The panels' labels, comma-separated.
fn labels(panels: &[usize]) -> String {
    panels
        .iter()
        .map(|&p| panel_label(p))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Layout {
    /// The stock of the used sheet `sheet`: its rectangle and, with an edge margin, the usable
    /// rectangle that far inside it; no holes.
    pub fn stock(&self, sheet: &SheetUse) -> Stock {
        let m = self.summary.edge_margin_mm;
        let size = DVec2::new(sheet.length_mm, sheet.width_mm);
        Stock {
            outline: rectangle(DVec2::ZERO, size),
            holes: Vec::new(),
            usable: (m > 0.0).then(|| rectangle(DVec2::splat(m), size - m)),
        }
    }

    /// The panels on the used sheet `sheet`, in panel order, each with its pose.
    pub fn placed<'a>(&'a self, sheet: &'a SheetUse) -> impl Iterator<Item = (usize, Pose)> + 'a {
        sheet
            .panels
            .iter()
            .filter_map(|&p| Some((p, self.placements.get(p).copied().flatten()?.pose())))
    }
}

/// Drawings of the used sheets: stock outline, usable area, each panel's footprint (labelled
/// `labels[panel]`) and, where it differs, its inner face.
pub fn sheet_drawings(layout: &Layout, plates: &Plates, labels: &[String]) -> Vec<SheetDrawing> {
    let parts = footprints(plates);
    layout
        .sheets
        .iter()
        .map(|s| SheetDrawing {
            name: s.name.clone(),
            stock: layout.stock(s),
            parts: layout
                .placed(s)
                .map(|(p, pose)| {
                    let plate = &plates.plates[p];
                    let inner = (plate.inner_outline != plate.outline)
                        .then(|| pose.apply_polygon(&plate.inner_outline));
                    DrawnPart {
                        label: label_or_id(labels, p),
                        polygon: pose.apply_polygon(&parts[p]),
                        inner,
                    }
                })
                .collect(),
        })
        .collect()
}
