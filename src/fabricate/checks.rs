//! Machine checks on the plates: bevels beyond the saw's tilt, edges too short to cut or
//! match, corners too sharp, plates that self-intersect through their thickness. Every finding
//! names its panels and values; all of them are listed, not just the first.

use super::{EdgeCut, Plate, PlateSummary};
use crate::diagnostics::{Diagnostic, Level};
use crate::export::labels::{edge_label, panel_label};
use crate::geom::is_simple;
use crate::job::{Fabrication, Joint};
use crate::planarize::PanelMesh;
use glam::DVec2;

/// Offenders quoted in one diagnostic message before "…and N more".
const MAX_QUOTED: usize = 8;

/// Checks the plates against the job's limits; returns the summary and the diagnostics.
pub fn check(
    mesh: &PanelMesh,
    plates: &[Plate],
    edges: &[EdgeCut],
    spec: &Fabrication,
) -> (PlateSummary, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let steep = steep_bevels(mesh, edges, spec.max_bevel_deg);
    let short = short_edges(mesh, plates, spec.min_edge_mm);
    let sharp = sharp_corners(plates, spec.min_angle_deg);
    let tangled = tangled_inner_faces(plates, spec.joint);
    let counts = [steep.count, short.count, sharp.count, tangled.count];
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
    push(
        &mut diagnostics,
        Level::Error,
        "plate-self-intersects",
        "plates whose inner face self-intersects through the thickness",
        tangled,
    );
    let summary = summarize(mesh, plates, edges, spec, counts);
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

fn steep_bevels(mesh: &PanelMesh, edges: &[EdgeCut], limit: f64) -> Findings {
    let mut found = Findings::default();
    for (e, c) in mesh.edges.iter().zip(edges) {
        if c.bevel_deg.abs() > limit {
            found.add(&e.panels, || {
                format!("{} {:+.2}°", edge_label(e.id), c.bevel_deg)
            });
        }
    }
    found
}

fn short_edges(mesh: &PanelMesh, plates: &[Plate], limit: f64) -> Findings {
    let mut found = Findings::default();
    for (p, plate) in mesh.panels.iter().zip(plates) {
        for (face, ring) in [("outer", &plate.outline), ("inner", &plate.inner_outline)] {
            for (i, len) in side_lengths(ring).enumerate() {
                if len < limit {
                    found.add(&[p.id], || {
                        format!("{} side {i} ({face}) {len:.2} mm", panel_label(p.id))
                    });
                }
            }
        }
    }
    found
}

fn side_lengths(ring: &[DVec2]) -> impl Iterator<Item = f64> + '_ {
    let n = ring.len();
    (0..n).map(move |i| (ring[(i + 1) % n] - ring[i]).length())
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

fn sharp_corners(plates: &[Plate], limit: f64) -> Findings {
    let mut found = Findings::default();
    for (id, plate) in plates.iter().enumerate() {
        for (i, a) in corner_angles(&plate.outline).into_iter().enumerate() {
            if a < limit && !degenerate_corner(&plate.outline, i) {
                found.add(&[id], || format!("{} corner {i} {a:.1}°", panel_label(id)));
            }
        }
    }
    found
}

/// A corner next to a zero-length side (four co-circular seeds) has no angle of its own.
fn degenerate_corner(ring: &[DVec2], i: usize) -> bool {
    let n = ring.len();
    let tiny = |a: DVec2, b: DVec2| (a - b).length() <= 1e-9 * a.length().max(b.length()).max(1.0);
    tiny(ring[i], ring[(i + 1) % n]) || tiny(ring[i], ring[(i + n - 1) % n])
}

fn tangled_inner_faces(plates: &[Plate], joint: Joint) -> Findings {
    let mut found = Findings::default();
    if joint == Joint::Square {
        return found;
    }
    for (id, p) in plates.iter().enumerate() {
        if is_simple(&p.outline) && !is_simple(&p.inner_outline) {
            found.add(&[id], || panel_label(id));
        }
    }
    found
}

fn summarize(
    mesh: &PanelMesh,
    plates: &[Plate],
    edges: &[EdgeCut],
    spec: &Fabrication,
    [steep, short, sharp, tangled]: [usize; 4],
) -> PlateSummary {
    let mut bevels: Vec<f64> = mesh
        .edges
        .iter()
        .zip(edges)
        .filter(|(e, _)| e.panels.len() == 2)
        .map(|(_, c)| c.bevel_deg.abs())
        .collect();
    bevels.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        if bevels.is_empty() {
            0.0
        } else {
            bevels[((bevels.len() - 1) as f64 * q).round() as usize]
        }
    };
    let volume_mm3: f64 = plates.iter().map(|p| p.volume).sum();
    let volume_m3 = volume_mm3 * 1e-9;
    PlateSummary {
        material: spec.material_name.clone(),
        thickness_mm: spec.thickness(),
        reference: spec.reference.name(),
        joint: spec.joint.name(),
        scale: spec.scale,
        bevel_deg: [pick(0.0), pick(0.5), pick(1.0)],
        bevels_over_limit: steep,
        short_edges: short,
        sharp_corners: sharp,
        nonsimple_inner: tangled,
        max_square_gap_mm: edges
            .iter()
            .filter_map(|c| c.square_gap_mm)
            .fold(0.0, |m, g| m.max(g.abs())),
        area_outer_m2: plates.iter().map(|p| p.area_outer).sum::<f64>() * 1e-6,
        volume_m3,
        mass_kg: volume_m3 * spec.material.density_kg_m3,
    }
}
