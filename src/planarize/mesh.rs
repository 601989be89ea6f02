//! The planarization stage's output: a watertight mesh of planar panels (plain data).

use crate::diagnostics::Diagnostic;
use crate::geom::Plane;
use crate::surface::LocalGeometry;
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

/// A seed on the surface: its id (from the ornament), uv and local geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeedPoint {
    /// Seed id, stable from the ornament stage.
    pub id: usize,
    /// Internal uv parameters.
    pub uv: DVec2,
    /// Point, normal, curvatures and principal frame.
    pub geo: LocalGeometry,
}

impl SeedPoint {
    /// The seed's tangent plane τ (outer face before plates): normal·x = normal·point.
    pub fn tangent_plane(&self) -> Plane {
        Plane::through(self.geo.point, self.geo.normal)
    }
}

/// How many panels meet at a vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VertexKind {
    /// τ_i ∩ τ_j ∩ τ_k: three panels.
    Interior,
    /// τ_a ∩ τ_b ∩ β: two panels and a cut plane.
    Boundary,
    /// τ_a ∩ β1 ∩ β2: one panel and two cut planes.
    Corner,
}

/// Why a vertex is not an exact, well-conditioned TPI point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VertexFlag {
    /// The three planes are nearly dependent (|det| below the conditioning floor).
    Degenerate,
    /// Farther than `far_factor`·h from its seeds.
    Far,
    /// Placed by the least-squares fallback, not an exact intersection.
    LeastSquares,
    /// A panel's face touches itself here: the corner lies on a side of the face it does not
    /// bound (set by the buildability gate of the fabricate stage).
    Touching,
}

/// A plane a vertex lies on: a seed's tangent plane or a boundary cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlaneRef {
    /// The tangent plane of the panel with this id.
    Panel(usize),
    /// The cut plane with this index in [`PanelMesh::cuts`].
    Cut(usize),
}

/// A panel corner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vertex {
    /// Index in [`PanelMesh::vertices`].
    pub id: usize,
    /// The point on the outer face, mm.
    pub point: DVec3,
    /// Interior, boundary or corner.
    pub kind: VertexKind,
    /// The three planes it is the intersection of (sorted).
    pub planes: [PlaneRef; 3],
    /// Why the point is not exact, if it is not (sorted, empty for a clean vertex).
    pub flags: Vec<VertexFlag>,
}

/// A planar panel: the part of one seed's tangent plane bounded by its neighbours' planes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Index in [`PanelMesh::panels`]; the label is `P-` + (id + 1), four digits.
    pub id: usize,
    /// The seed id this panel belongs to.
    pub seed: usize,
    /// The panel plane (the seed's tangent plane): `plane.normal·v = plane.offset`.
    pub plane: Plane,
    /// Vertex ids, counter-clockwise seen from the normal's tip.
    pub vertices: Vec<usize>,
    /// For side i (vertices[i] → vertices[i+1]): the neighbouring panel, `None` on a cut.
    pub neighbours: Vec<Option<usize>>,
    /// Whether any side lies on a boundary cut.
    pub boundary: bool,
}

/// A panel side shared by two panels, or lying on a cut.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// Index in [`PanelMesh::edges`]; the label is `E-` + (id + 1), four digits.
    pub id: usize,
    /// [a, b], running a → b in the counter-clockwise cycle of `panels[0]`.
    pub vertices: [usize; 2],
    /// One panel (on a cut) or two (`panels[0]` first, then the other).
    pub panels: Vec<usize>,
    /// |b − a|, mm.
    pub length: f64,
    /// ∠(n_p, n_q) in degrees; 0 for a boundary edge.
    pub fold_deg: f64,
}

/// The planarized shell: the data model.json is written from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PanelMesh {
    /// Every kept seed with its geometry, in seed-id order.
    pub seeds: Vec<SeedPoint>,
    /// Panel corners.
    pub vertices: Vec<Vertex>,
    /// Panels, in seed-id order.
    pub panels: Vec<Panel>,
    /// Edges, sorted by (panels[0], side index).
    pub edges: Vec<Edge>,
    /// Boundary cut planes (inside = the side holding the surface), with the uv side they close.
    pub cuts: Vec<CutPlane>,
    /// The seed spacing h the tolerances are relative to, mm.
    pub spacing: f64,
    /// What the stage found.
    pub diagnostics: Vec<Diagnostic>,
}

/// A boundary cut plane. Points with `plane.signed_distance(x) ≤ 0` are inside the shell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CutPlane {
    /// The side it closes: `u0`, `u1`, `v0`, `v1` or `region`.
    pub side: String,
    /// The plane, normal pointing out of the shell.
    pub plane: Plane,
}

/// Planarity tolerance of [`PanelMesh::sanity_check`], relative to the panel's size (its
/// largest vertex distance from the seed). Vertices come from 3×3 solves about the seeds, so
/// their residual is a few ulps of the panel size; 1e-9 leaves ample margin.
pub const PLANARITY_REL_TOL: f64 = 1e-9;

impl PanelMesh {
    /// The index in [`PanelMesh::seeds`] of the seed with `id`: `id` itself when the ids are
    /// 0..n with none dropped (the common case, O(1)), else found by binary search (the seeds
    /// are in id order).
    pub fn seed_index(&self, id: usize) -> Option<usize> {
        if self.seeds.get(id).is_some_and(|s| s.id == id) {
            return Some(id);
        }
        self.seeds.binary_search_by_key(&id, |s| s.id).ok()
    }

    /// Checks every invariant of a watertight panel mesh and lists every violation:
    /// finite points, planarity (≤ [`PLANARITY_REL_TOL`] of the panel size, flagged
    /// least-squares vertices exempt), vertex valence by kind (interior 3 panels, boundary 2,
    /// corner 1), each panel side exactly one edge, two-panel edges running in opposite
    /// directions, neighbour entries agreeing with the edges, and simple panels
    /// counter-clockwise seen from their normal.
    pub fn sanity_check(&self) -> Result<(), Vec<String>> {
        let mut bad = Vec::new();
        let nv = self.vertices.len();
        for v in &self.vertices {
            if !v.point.is_finite() {
                bad.push(format!("vertex {} is not finite: {:?}", v.id, v.point));
            }
        }
        let mut around = vec![0usize; nv];
        for p in &self.panels {
            if p.vertices.len() < 3 || p.neighbours.len() != p.vertices.len() {
                bad.push(format!(
                    "panel {} has {} vertices and {} neighbours",
                    p.id,
                    p.vertices.len(),
                    p.neighbours.len()
                ));
                continue;
            }
            let seed_pt = self
                .seeds
                .iter()
                .find(|s| s.id == p.seed)
                .map(|s| s.geo.point);
            let size = p
                .vertices
                .iter()
                .filter_map(|&v| self.vertices.get(v))
                .map(|v| (v.point - seed_pt.unwrap_or(v.point)).length())
                .fold(0.0_f64, f64::max)
                .max(self.spacing);
            for &vid in &p.vertices {
                let Some(v) = self.vertices.get(vid) else {
                    bad.push(format!("panel {} refers to missing vertex {vid}", p.id));
                    continue;
                };
                around[vid] += 1;
                let r = p.plane.signed_distance(v.point).abs();
                if !v.flags.contains(&VertexFlag::LeastSquares) && !(r <= PLANARITY_REL_TOL * size)
                {
                    bad.push(format!(
                        "panel {} vertex {vid} is {r:e} mm off the panel plane (size {size:e} mm)",
                        p.id
                    ));
                }
            }
            let (e1, e2) = frame(p.plane.normal);
            let pts: Vec<glam::DVec2> = p
                .vertices
                .iter()
                .filter_map(|&v| self.vertices.get(v))
                .map(|v| glam::DVec2::new(v.point.dot(e1), v.point.dot(e2)))
                .collect();
            if crate::geom::is_simple(&pts) && crate::geom::signed_area(&pts) <= 0.0 {
                bad.push(format!("simple panel {} is not counter-clockwise", p.id));
            }
        }
        for v in &self.vertices {
            let want = match v.kind {
                VertexKind::Interior => 3,
                VertexKind::Boundary => 2,
                VertexKind::Corner => 1,
            };
            if around[v.id] != want {
                bad.push(format!(
                    "{:?} vertex {} is in {} panels (want {want})",
                    v.kind, v.id, around[v.id]
                ));
            }
        }
        // Each side exactly one edge, in the right direction.
        let mut sides: Vec<((usize, usize), usize, usize)> = Vec::new();
        for e in &self.edges {
            sides.push(((e.vertices[0], e.vertices[1]), e.panels[0], e.id));
            if e.panels.len() == 2 {
                sides.push(((e.vertices[1], e.vertices[0]), e.panels[1], e.id));
            }
        }
        sides.sort_unstable();
        for w in sides.windows(2) {
            if w[0].0 == w[1].0 && w[0].1 == w[1].1 {
                bad.push(format!(
                    "panel {} side {:?} is on two edges",
                    w[0].1, w[0].0
                ));
            }
        }
        for p in &self.panels {
            let m = p.vertices.len();
            for s in 0..m {
                let key = (p.vertices[s], p.vertices[(s + 1) % m]);
                let found = sides
                    .binary_search_by(|x| (x.0, x.1).cmp(&(key, p.id)))
                    .ok()
                    .map(|k| sides[k].2);
                match found {
                    None => bad.push(format!("panel {} side {s} {key:?} is on no edge", p.id)),
                    Some(eid) => {
                        let e = &self.edges[eid];
                        let other = e.panels.iter().copied().find(|&q| q != p.id);
                        if p.neighbours.get(s).copied().flatten() != other {
                            bad.push(format!(
                                "panel {} side {s}: neighbour {:?}, edge {} says {other:?}",
                                p.id, p.neighbours[s], e.id
                            ));
                        }
                        if e.panels.len() == 1
                            && !matches!(
                                (self.vertices[key.0].kind, self.vertices[key.1].kind),
                                (
                                    VertexKind::Boundary | VertexKind::Corner,
                                    VertexKind::Boundary | VertexKind::Corner
                                )
                            )
                        {
                            bad.push(format!(
                                "panel {} side {s} is open but not on a cut (edge {})",
                                p.id, e.id
                            ));
                        }
                    }
                }
            }
        }
        if bad.is_empty() {
            Ok(())
        } else {
            Err(bad)
        }
    }
}

/// An orthonormal pair (e1, e2) with e1 × e2 = n, so 2D coordinates (x·e1, x·e2) are seen from
/// the normal's tip.
pub fn frame(n: DVec3) -> (DVec3, DVec3) {
    let helper = if n.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
    let e1 = helper.cross(n).normalize();
    let e2 = n.cross(e1);
    (e1, e2)
}
