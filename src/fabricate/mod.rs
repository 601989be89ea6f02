//! Plates: the planar panels made into boards of real thickness that meet in exact mitres
//! (DESIGN §5).
//!
//! For a trivalent planar mesh this is exact. Every vertex lies on three planes (three panels, or
//! two panels and a cut, or one panel and two cuts); moving the panel planes by the thickness
//! and keeping the cuts gives the vertex's one inner point, shared by all its plates. Each side
//! face (a, b, b', a') is then planar and lies in the bisector plane of its two plates. The stage
//! owns the offsets, the bevels, the unrolled frames (grain), the solids and the machine checks.

mod checks;
mod frame;
pub(crate) mod gate;
mod options;
mod solid;

pub use frame::Frame;
pub use options::{Fabrication, Grain, Joint, Material, Reference};
pub use solid::{polygon_area, solid_faces, solid_volume};

use crate::diagnostics::Diagnostic;
use crate::geom::{intersect_three_planes, Plane};
use crate::planarize::{PanelMesh, PlaneRef, VertexFlag};
use crate::surface::Surface;
use gate::Gate;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;

/// Conditioning floor of the offset solve (|det| of the three unit normals). The same floor as
/// the TPI vertices': an offset vertex is as well conditioned as the vertex it comes from, and a
/// vertex that was already degenerate is solved by least squares again.
pub const OFFSET_MIN_DET: f64 = crate::planarize::tpi::TPI_MIN_DET;

/// One plate: its bevels, frame and outlines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plate {
    /// Signed bevel per side (degrees; the side's edge bevel), in the panel's side order.
    pub bevels: Vec<f64>,
    /// The unrolled frame: x along the grain, y = n × x.
    pub frame: Frame,
    /// Outer face in the frame, counter-clockwise, mm.
    pub outline: Vec<DVec2>,
    /// Inner face in the frame (equal to `outline` for square joints), mm.
    pub inner_outline: Vec<DVec2>,
    /// Outer face area, mm².
    pub area_outer: f64,
    /// Inner face area, mm².
    pub area_inner: f64,
    /// Volume of the plate solid, mm³.
    pub volume: f64,
}

/// The bevel of one edge and, for square joints, what the square cut leaves there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EdgeCut {
    /// Signed bevel from a square cut, degrees: + where the inner face is smaller (a ridge, a
    /// dome), − where larger (a valley). On a cut: the tilt of the cut plane. 0 for square
    /// joints, which cut every edge square.
    pub bevel_deg: f64,
    /// Square joints: opening between the two prisms at the inner face, mm (+ gap,
    /// − overlap). `None` for mitres and boundary edges.
    pub square_gap_mm: Option<f64>,
}

/// Figures of the plates for report.json `plates`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlateSummary {
    /// Material preset name.
    pub material: String,
    /// Thickness, mm.
    pub thickness_mm: f64,
    /// Reference face.
    pub reference: &'static str,
    /// Joint.
    pub joint: &'static str,
    /// Geometry scale factor applied before the offsets.
    pub scale: f64,
    /// |bevel| over the interior edges (the mitres between plates): min, median, max, degrees.
    /// All 0 for square joints.
    pub bevel_deg: [f64; 3],
    /// |bevel| over the boundary edges (the cuts along the shell's border): min, median, max,
    /// degrees. All 0 for square joints.
    pub boundary_bevel_deg: [f64; 3],
    /// The steepest bevel of any cut, interior or boundary: what the saw must tilt to, degrees.
    pub max_tilt_deg: f64,
    /// Edges whose |bevel| exceeds `max_bevel_deg` (never for square joints).
    pub bevels_over_limit: usize,
    /// Edges shorter than `min_edge_mm` (outer or inner face).
    pub short_edges: usize,
    /// Corners sharper than `min_angle_deg`.
    pub sharp_corners: usize,
    /// Square joints: the largest |gap or overlap| at the inner face, mm.
    pub max_square_gap_mm: f64,
    /// Square joints: edges whose |gap or overlap| exceeds `max_gap_mm`.
    pub gaps_over_limit: usize,
    /// Sum of the outer face areas of the buildable plates, m².
    pub area_outer_m2: f64,
    /// Sum of the buildable plates' volumes, m³.
    pub volume_m3: f64,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// The plated shell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plates {
    /// The panel mesh scaled and with every vertex on the outer face (the planarized mesh
    /// itself, shared, at scale 1 with the outer face as reference).
    pub mesh: Arc<PanelMesh>,
    /// Inner point per vertex (the exact mitre point), mm.
    pub inner: Vec<DVec3>,
    /// One plate per panel, by panel id.
    pub plates: Vec<Plate>,
    /// One cut per edge, by edge id.
    pub edges: Vec<EdgeCut>,
    /// Thickness, mm.
    pub thickness: f64,
    /// The resolved `[fabricate]`.
    pub spec: Fabrication,
    /// Which plates can be built (both faces tested).
    #[serde(skip)]
    pub gate: Gate,
    /// Figures over the buildable plates.
    pub summary: PlateSummary,
    /// Limits exceeded, named by panel.
    pub diagnostics: Vec<Diagnostic>,
}

/// Makes the plates of `mesh` (pure). `surface` gives the u/v iso-line directions for
/// `grain = "u" | "v"`.
///
/// At scale 1 with the outer face as reference the plates' mesh is `mesh` itself, shared rather
/// than copied (at a million seeds the copy would be a third of the peak memory).
pub fn make_plates(mesh: Arc<PanelMesh>, surface: &dyn Surface, spec: &Fabrication) -> Plates {
    let t = spec.thickness();
    let outer_shift = spec.reference.depth() * t;
    let mut mesh = if spec.scale == 1.0 && outer_shift == 0.0 {
        mesh
    } else {
        let owned = Arc::unwrap_or_clone(mesh);
        Arc::new(shift_panels(scaled(owned, spec.scale), outer_shift))
    };
    // Every vertex, edge and plate is independent: parallel, collected in index order.
    let inner: Vec<DVec3> = (0..mesh.vertices.len())
        .into_par_iter()
        .map(|v| solve_vertex(&mesh, v, -t))
        .collect();
    let edges: Vec<EdgeCut> = mesh
        .edges
        .par_iter()
        .map(|e| edge_cut(&mesh, e, t, spec.joint))
        .collect();
    let side_edges = side_edge_ids(&mesh);
    let plates: Vec<Plate> = mesh
        .panels
        .par_iter()
        .map(|p| {
            let bevels = side_edges[p.id]
                .iter()
                .map(|&e| edges[e].bevel_deg)
                .collect();
            let frame = frame::frame(&mesh, p, surface, spec);
            let outer: Vec<DVec3> = p.vertices.iter().map(|&v| mesh.vertices[v].point).collect();
            let inner_face: Vec<DVec3> = match spec.joint {
                Joint::Mitre => p.vertices.iter().map(|&v| inner[v]).collect(),
                Joint::Square => outer.iter().map(|&x| x - p.plane.normal * t).collect(),
            };
            let outline = frame.flatten(&outer);
            let inner_outline = match spec.joint {
                Joint::Mitre => frame.flatten(&inner_face),
                Joint::Square => outline.clone(),
            };
            Plate {
                bevels,
                area_outer: polygon_area(&outline),
                area_inner: polygon_area(&inner_outline),
                volume: solid_volume(&outer, &inner_face),
                frame,
                outline,
                inner_outline,
            }
        })
        .collect();
    let gate = Gate::of_plates(&mesh, &plates, spec.joint);
    if !gate.touching_vertices().is_empty() {
        gate.mark_touching(Arc::make_mut(&mut mesh));
    }
    let (summary, diagnostics) = checks::check(&mesh, &plates, &edges, &gate, spec);
    Plates {
        mesh,
        inner,
        plates,
        edges,
        thickness: t,
        spec: spec.clone(),
        gate,
        summary,
        diagnostics,
    }
}

/// The mesh with every length multiplied by `s` (curvatures divided by it).
fn scaled(mut m: PanelMesh, s: f64) -> PanelMesh {
    if s == 1.0 {
        return m;
    }
    let scale_plane = |p: &mut Plane| p.offset *= s;
    for seed in &mut m.seeds {
        seed.geo.point *= s;
        seed.geo.k1 /= s;
        seed.geo.k2 /= s;
        seed.geo.mean /= s;
        seed.geo.gauss /= s * s;
    }
    for v in &mut m.vertices {
        v.point *= s;
    }
    for p in &mut m.panels {
        scale_plane(&mut p.plane);
    }
    for c in &mut m.cuts {
        scale_plane(&mut c.plane);
    }
    for e in &mut m.edges {
        e.length *= s;
    }
    m.spacing *= s;
    m
}

/// The mesh with every panel plane moved `shift` along its normal (the cuts stay), vertices
/// re-solved: the outer faces when the tangent planes are the mid or inner faces.
fn shift_panels(mut m: PanelMesh, shift: f64) -> PanelMesh {
    if shift == 0.0 {
        return m;
    }
    let moved: Vec<DVec3> = (0..m.vertices.len())
        .into_par_iter()
        .map(|v| solve_vertex(&m, v, shift))
        .collect();
    for (v, point) in m.vertices.iter_mut().zip(moved) {
        v.point = point;
    }
    for p in &mut m.panels {
        p.plane.offset += shift;
    }
    for e in &mut m.edges {
        let [a, b] = e.vertices;
        e.length = (m.vertices[b].point - m.vertices[a].point).length();
    }
    m
}

/// Vertex `v` re-solved with its panel planes moved `shift` along their normals (cuts fixed).
/// Solved about the vertex itself, so the result is as precise as the shift.
fn solve_vertex(mesh: &PanelMesh, v: usize, shift: f64) -> DVec3 {
    let vertex = &mesh.vertices[v];
    let anchor = vertex.point;
    let local = vertex.planes.map(|r| {
        let (plane, moved) = match r {
            PlaneRef::Panel(p) => (mesh.panels[p].plane, shift),
            PlaneRef::Cut(c) => (mesh.cuts[c].plane, 0.0),
        };
        Plane {
            normal: plane.normal,
            offset: plane.offset + moved - plane.normal.dot(anchor),
        }
    });
    let min_det = if vertex.flags.contains(&VertexFlag::Degenerate) {
        f64::INFINITY // always least squares: the exact solve was meaningless already
    } else {
        OFFSET_MIN_DET
    };
    let r = intersect_three_planes([&local[0], &local[1], &local[2]], min_det, DVec3::ZERO);
    anchor + r.point
}

/// For every panel, the edge id of each side.
fn side_edge_ids(mesh: &PanelMesh) -> Vec<Vec<usize>> {
    let mut keyed: Vec<((usize, usize), usize)> = mesh
        .edges
        .iter()
        .map(|e| {
            let [a, b] = e.vertices;
            ((a.min(b), a.max(b)), e.id)
        })
        .collect();
    keyed.sort_unstable();
    mesh.panels
        .iter()
        .map(|p| {
            let n = p.vertices.len();
            (0..n)
                .map(|i| {
                    let (a, b) = (p.vertices[i], p.vertices[(i + 1) % n]);
                    let key = (a.min(b), a.max(b));
                    keyed
                        .binary_search_by(|(k, _)| k.cmp(&key))
                        .map(|at| keyed[at].1)
                        .unwrap_or(usize::MAX)
                })
                .collect()
        })
        .collect()
}

/// Angle between two unit normals in degrees, robust near 0° (atan2, not arccos).
pub fn fold_deg(n: DVec3, m: DVec3) -> f64 {
    n.cross(m).length().atan2(n.dot(m)).to_degrees()
}

fn edge_cut(mesh: &PanelMesh, e: &crate::planarize::Edge, t: f64, joint: Joint) -> EdgeCut {
    let [a, b] = e.vertices;
    let run = mesh.vertices[b].point - mesh.vertices[a].point;
    let np = mesh.panels[e.panels[0]].plane.normal;
    match e.panels.as_slice() {
        [_, q] => {
            let nq = mesh.panels[*q].plane.normal;
            let fold = fold_deg(np, nq);
            let ridge = run.dot(np.cross(nq)) > 0.0;
            let sign = if ridge { 1.0 } else { -1.0 };
            match joint {
                Joint::Mitre => EdgeCut {
                    bevel_deg: sign * fold / 2.0,
                    square_gap_mm: None,
                },
                // A square cut meets its neighbour exactly at the outer face; at the inner face
                // the two prisms' edges are t·|n_p − n_q| = 2t·sin(θ/2) apart: overlapping at
                // a ridge, open at a valley.
                Joint::Square => EdgeCut {
                    bevel_deg: 0.0,
                    square_gap_mm: Some(-sign * 2.0 * t * (0.5 * fold.to_radians()).sin()),
                },
            }
        }
        _ => EdgeCut {
            bevel_deg: match joint {
                Joint::Mitre => boundary_bevel(mesh, a, b, np),
                Joint::Square => 0.0,
            },
            square_gap_mm: None,
        },
    }
}

/// The tilt of the cut plane an edge lies on, from a square cut: + when the plate's inner face
/// is the smaller (the cut's outward normal leans against the plate normal).
fn boundary_bevel(mesh: &PanelMesh, a: usize, b: usize, n: DVec3) -> f64 {
    match edge_cut_plane(mesh, a, b) {
        Some(c) => {
            let beta = mesh.cuts[c].plane.normal;
            (-n.dot(beta)).clamp(-1.0, 1.0).asin().to_degrees()
        }
        None => 0.0,
    }
}

/// The cut plane a boundary edge a → b lies on: the one both ends name, else (a border whose
/// panels have their own planes, where a junction names one of its two) the cut either end
/// names that passes closest to both.
fn edge_cut_plane(mesh: &PanelMesh, a: usize, b: usize) -> Option<usize> {
    let cuts = |v: usize| {
        mesh.vertices[v].planes.into_iter().filter_map(|r| match r {
            PlaneRef::Cut(c) => Some(c),
            PlaneRef::Panel(_) => None,
        })
    };
    if let Some(c) = cuts(a).find(|&c| cuts(b).any(|d| d == c)) {
        return Some(c);
    }
    let (pa, pb) = (mesh.vertices[a].point, mesh.vertices[b].point);
    let off = |c: usize| {
        let plane = &mesh.cuts[c].plane;
        plane
            .signed_distance(pa)
            .abs()
            .max(plane.signed_distance(pb).abs())
    };
    cuts(a)
        .chain(cuts(b))
        .min_by(|&c, &d| off(c).total_cmp(&off(d)))
}

#[cfg(test)]
mod tests;
