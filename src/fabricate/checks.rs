//! Machine checks on the plates: bevels beyond the saw's tilt, square joints that leave too
//! wide a gap, edges too short to cut or match, corners too sharp. Every finding names its
//! panels and values; all of them are listed, not just the first.

use super::gate::Gate;
use super::gate::{length_tolerance, without_short_sides};
use super::{EdgeCut, Plate, PlateSummary};
use super::{Fabrication, Joint};
use crate::diagnostics::{Diagnostic, Level};
use crate::geom::side_lengths;
use crate::labels::{edge_label, panel_label};
use crate::planarize::{Edge, PanelMesh};
use glam::DVec2;

/// Offenders quoted in one diagnostic message before "…and N more".
const MAX_QUOTED: usize = 8;

/// Checks the plates the gate lets through against the job's limits; returns the summary (its
/// totals over those plates) and the diagnostics. A face that cannot be cut at all is the
/// gate's business ([`crate::fabricate::gate`]), not a limit's, and a rejected plate is not held to the
/// limits: it is never cut.
pub fn check(
    mesh: &PanelMesh,
    plates: &[Plate],
    edges: &[EdgeCut],
    gate: &Gate,
    spec: &Fabrication,
) -> (PlateSummary, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let tol = length_tolerance(mesh);
    let steep = match spec.joint {
        Joint::Mitre => steep_bevels(mesh, edges, gate, spec.max_bevel_deg),
        Joint::Square => Findings::default(),
    };
    let gaps = wide_gaps(mesh, edges, gate, spec.max_gap_mm);
    let short = short_edges(mesh, plates, gate, spec.min_edge_mm, tol);
    let sharp = sharp_corners(plates, gate, spec.min_angle_deg, tol);
    let counts = [steep.count, gaps.count, short.count, sharp.count];
    push(
        &mut diagnostics,
        Level::Error,
        "bevel-over-limit",
        &format!(
            "bevels steeper than max_bevel_deg = {}°",
            spec.max_bevel_deg
        ),
        steep,
    );
    push(
        &mut diagnostics,
        Level::Warning,
        "gap-over-limit",
        &format!(
            "square joints leaving more than max_gap_mm = {} mm open or overlapping at the inner \
             face",
            spec.max_gap_mm
        ),
        gaps,
    );
    push(
        &mut diagnostics,
        Level::Warning,
        "short-edge",
        &format!("edges shorter than min_edge_mm = {} mm", spec.min_edge_mm),
        short,
    );
    push(
        &mut diagnostics,
        Level::Warning,
        "sharp-corner",
        &format!(
            "corners sharper than min_angle_deg = {}°",
            spec.min_angle_deg
        ),
        sharp,
    );
    let summary = summarize(mesh, plates, edges, gate, spec, counts);
    (summary, diagnostics)
}

/// The offenders of one check: how many, the first few quoted, and every panel they concern.
/// A small shell at a fine spacing can have an offender on every edge, so the texts of the
/// others are never made.
#[derive(Debug, Default)]
struct Findings {
    count: usize,
    quoted: Vec<String>,
    panels: Vec<usize>,
}

impl Findings {
    /// Records one offender concerning `panels`; `text` is called only for the quoted few.
    fn add(&mut self, panels: &[usize], text: impl FnOnce() -> String) {
        self.count += 1;
        if self.quoted.len() < MAX_QUOTED {
            self.quoted.push(text());
        }
        for &p in panels {
            // Offenders come panel by panel: skip the repeats here, dedup the rest later.
            if self.panels.last() != Some(&p) {
                self.panels.push(p);
            }
        }
    }
}

fn push(out: &mut Vec<Diagnostic>, level: Level, code: &str, what: &str, found: Findings) {
    if found.count == 0 {
        return;
    }
    let Findings {
        count,
        mut quoted,
        panels,
    } = found;
    let more = count.saturating_sub(MAX_QUOTED);
    let tail = if more > 0 {
        format!(" …and {more} more")
    } else {
        String::new()
    };
    quoted.sort_unstable();
    let message = format!("{count} {what}: {}{tail}", quoted.join(", "));
    out.push(Diagnostic::new(level, code, message).with_panels(panels));
}

/// Whether edge `e` is cut: one of its panels is built.
fn is_cut(e: &Edge, gate: &Gate) -> bool {
    e.panels.iter().any(|&p| gate.is_buildable(p))
}

fn steep_bevels(mesh: &PanelMesh, edges: &[EdgeCut], gate: &Gate, limit: f64) -> Findings {
    let mut found = Findings::default();
    for (e, c) in mesh.edges.iter().zip(edges) {
        if c.bevel_deg.abs() > limit && is_cut(e, gate) {
            found.add(&e.panels, || {
                format!("{} {:+.2}°", edge_label(e.id), c.bevel_deg)
            });
        }
    }
    found
}

/// Square joints' edges whose inner-face gap or overlap exceeds `limit`.
fn wide_gaps(mesh: &PanelMesh, edges: &[EdgeCut], gate: &Gate, limit: f64) -> Findings {
    let mut found = Findings::default();
    for (e, c) in mesh.edges.iter().zip(edges) {
        match c.square_gap_mm {
            Some(gap) if gap.abs() > limit && is_cut(e, gate) => found.add(&e.panels, || {
                let what = if gap > 0.0 { "gap" } else { "overlap" };
                format!("{} {what} {:.2} mm", edge_label(e.id), gap.abs())
            }),
            _ => {}
        }
    }
    found
}

/// Sides shorter than `limit` on either face; a side shorter than the length tolerance `tol` is
/// a repeated point (co-circular seeds), not an edge.
fn short_edges(mesh: &PanelMesh, plates: &[Plate], gate: &Gate, limit: f64, tol: f64) -> Findings {
    let mut found = Findings::default();
    for (p, plate) in mesh.panels.iter().zip(plates) {
        if !gate.is_buildable(p.id) {
            continue;
        }
        for (face, ring) in [("outer", &plate.outline), ("inner", &plate.inner_outline)] {
            for (i, len) in side_lengths(ring).enumerate() {
                if len < limit && len > tol {
                    found.add(&[p.id], || {
                        format!("{} side {i} ({face}) {len:.2} mm", panel_label(p.id))
                    });
                }
            }
        }
    }
    found
}

/// Interior angle at each corner of a counter-clockwise polygon, degrees (reflex > 180).
pub fn corner_angles(ring: &[DVec2]) -> Vec<f64> {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let prev = ring[(i + n - 1) % n] - ring[i];
            let next = ring[(i + 1) % n] - ring[i];
            let a = next.perp_dot(prev).atan2(next.dot(prev)).to_degrees();
            if a < 0.0 {
                a + 360.0
            } else {
                a
            }
        })
        .collect()
}

/// Corners sharper than `limit`, measured with the sides shorter than `tol` dropped (a corner
/// next to a repeated point has no angle of its own).
fn sharp_corners(plates: &[Plate], gate: &Gate, limit: f64, tol: f64) -> Findings {
    let mut found = Findings::default();
    for (id, plate) in plates.iter().enumerate() {
        if !gate.is_buildable(id) {
            continue;
        }
        let ring = without_short_sides(&plate.outline, tol);
        for (i, a) in corner_angles(&ring).into_iter().enumerate() {
            if a < limit {
                found.add(&[id], || format!("{} corner {i} {a:.1}°", panel_label(id)));
            }
        }
    }
    found
}

/// min, median and max of the |bevels|, 0s for none.
fn spread(mut bevels: Vec<f64>) -> [f64; 3] {
    bevels.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        if bevels.is_empty() {
            0.0
        } else {
            bevels[((bevels.len() - 1) as f64 * q).round() as usize]
        }
    };
    [pick(0.0), pick(0.5), pick(1.0)]
}

fn summarize(
    mesh: &PanelMesh,
    plates: &[Plate],
    edges: &[EdgeCut],
    gate: &Gate,
    spec: &Fabrication,
    [steep, gaps, short, sharp]: [usize; 4],
) -> PlateSummary {
    let bevels = |interior: bool| -> Vec<f64> {
        mesh.edges
            .iter()
            .zip(edges)
            .filter(|(e, _)| (e.panels.len() == 2) == interior && is_cut(e, gate))
            .map(|(_, c)| c.bevel_deg.abs())
            .collect()
    };
    let bevel_deg = spread(bevels(true));
    let boundary_bevel_deg = spread(bevels(false));
    let built = || {
        plates
            .iter()
            .enumerate()
            .filter(|(id, _)| gate.is_buildable(*id))
            .map(|(_, p)| p)
    };
    let volume_mm3: f64 = built().map(|p| p.volume).sum();
    let volume_m3 = volume_mm3 * 1e-9;
    PlateSummary {
        material: spec.material_name.clone(),
        thickness_mm: spec.thickness(),
        reference: spec.reference.name(),
        joint: spec.joint.name(),
        scale: spec.scale,
        bevel_deg,
        boundary_bevel_deg,
        max_tilt_deg: bevel_deg[2].max(boundary_bevel_deg[2]),
        bevels_over_limit: steep,
        short_edges: short,
        sharp_corners: sharp,
        max_square_gap_mm: edges
            .iter()
            .filter_map(|c| c.square_gap_mm)
            .fold(0.0, |m, g| m.max(g.abs())),
        gaps_over_limit: gaps,
        area_outer_m2: built().map(|p| p.area_outer).sum::<f64>() * 1e-6,
        volume_m3,
        mass_kg: volume_m3 * spec.material.density_kg_m3,
    }
}
