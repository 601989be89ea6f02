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
