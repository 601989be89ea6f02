//! Planarization by tangent-plane intersection (TPI), DESIGN §4.
//!
//! Every seed contributes its tangent plane; neighbouring tangent planes meet in the panel
//! vertices. The stage owns the choice of neighbours ([`neighbours`]), the TPI vertices and
//! panels as the dual of the neighbour triangulation ([`tpi`]), the boundary cut planes
//! ([`boundary`]) and the quality figures ([`quality`]).

pub mod boundary;
pub mod error;
pub mod mesh;
pub mod neighbours;
pub mod quality;
pub mod tpi;

pub use mesh::{
    CutPlane, Edge, Panel, PanelMesh, PlaneRef, SeedPoint, Vertex, VertexFlag, VertexKind,
};
pub use neighbours::{Neighbourhood, SeedFan, Triangulation};
