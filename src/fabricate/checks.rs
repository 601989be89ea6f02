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
    push(
        &mut diagnostics,
        Level::Error,
        "bevel-over-limit",
        &format!(
            "bevels steeper than max_bevel_deg = {}°",
            spec.max_bevel_deg
        ),
        &steep,
    );
    push(
        &mut diagnostics,
        Level::Warning,
        "short-edge",
        &format!("edges shorter than min_edge_mm = {} mm", spec.min_edge_mm),
        &short,
    );
    push(
        &mut diagnostics,
        Level::Warning,
        "sharp-corner",
        &format!(
            "corners sharper than min_angle_deg = {}°",
            spec.min_angle_deg
        ),
        &sharp,
    );
    push(
        &mut diagnostics,
        Level::Error,
        "plate-self-intersects",
        "plates whose inner face self-intersects through the thickness",
        &tangled,
    );
    let summary = summarize(
        mesh,
        plates,
        edges,
        spec,
        [&steep, &short, &sharp, &tangled],
    );
    (summary, diagnostics)
}

/// One offender: the panels it concerns and what to say about it.
struct Finding {
    panels: Vec<usize>,
    text: String,
}

fn push(out: &mut Vec<Diagnostic>, level: Level, code: &str, what: &str, found: &[Finding]) {
    if found.is_empty() {
        return;
    }
    let mut quoted: Vec<&str> = found
        .iter()
        .take(MAX_QUOTED)
        .map(|f| f.text.as_str())
        .collect();
    let more = found.len().saturating_sub(MAX_QUOTED);
    let tail = if more > 0 {
        format!(" …and {more} more")
    } else {
        String::new()
    };
    quoted.sort_unstable();
    let message = format!("{} {what}: {}{tail}", found.len(), quoted.join(", "));
    let panels = found
        .iter()
        .flat_map(|f| f.panels.iter().copied())
        .collect();
    out.push(Diagnostic::new(level, code, message).with_panels(panels));
}

fn steep_bevels(mesh: &PanelMesh, edges: &[EdgeCut], limit: f64) -> Vec<Finding> {
    mesh.edges
        .iter()
        .zip(edges)
        .filter(|(_, c)| c.bevel_deg.abs() > limit)
        .map(|(e, c)| Finding {
            panels: e.panels.clone(),
            text: format!("{} {:+.2}°", edge_label(e.id), c.bevel_deg),
        })
        .collect()
}

fn short_edges(mesh: &PanelMesh, plates: &[Plate], limit: f64) -> Vec<Finding> {
    let mut found = Vec::new();
    for (p, plate) in mesh.panels.iter().zip(plates) {
        for (face, ring) in [("outer", &plate.outline), ("inner", &plate.inner_outline)] {
            for (i, len) in side_lengths(ring).enumerate() {
                if len < limit {
                    found.push(Finding {
                        panels: vec![p.id],
                        text: format!("{} side {i} ({face}) {len:.2} mm", panel_label(p.id)),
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

fn sharp_corners(plates: &[Plate], limit: f64) -> Vec<Finding> {
    let mut found = Vec::new();
    for (id, plate) in plates.iter().enumerate() {
        for (i, a) in corner_angles(&plate.outline).into_iter().enumerate() {
            if a < limit && !degenerate_corner(&plate.outline, i) {
                found.push(Finding {
                    panels: vec![id],
                    text: format!("{} corner {i} {a:.1}°", panel_label(id)),
                });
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

fn tangled_inner_faces(plates: &[Plate], joint: Joint) -> Vec<Finding> {
    if joint == Joint::Square {
        return Vec::new();
    }
    plates
        .iter()
        .enumerate()
        .filter(|(_, p)| is_simple(&p.outline) && !is_simple(&p.inner_outline))
        .map(|(id, _)| Finding {
            panels: vec![id],
            text: panel_label(id),
        })
        .collect()
}

fn summarize(
    mesh: &PanelMesh,
    plates: &[Plate],
    edges: &[EdgeCut],
    spec: &Fabrication,
    [steep, short, sharp, tangled]: [&[Finding]; 4],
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
        bevels_over_limit: steep.len(),
        short_edges: short.len(),
        sharp_corners: sharp.len(),
        nonsimple_inner: tangled.len(),
        max_square_gap_mm: edges
            .iter()
            .filter_map(|c| c.square_gap_mm)
            .fold(0.0, |m, g| m.max(g.abs())),
        area_outer_m2: plates.iter().map(|p| p.area_outer).sum::<f64>() * 1e-6,
        volume_m3,
        mass_kg: volume_m3 * spec.material.density_kg_m3,
    }
}
