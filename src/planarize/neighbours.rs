//! Neighbour choice: which tangent planes are intersected (DESIGN §4 "Neighbours").

use serde::{Deserialize, Serialize};

/// One global triangulation of the seeds: triangles as indices into the seed slice,
/// counter-clockwise in uv.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Triangulation {
    /// Triangles (i, j, k), counter-clockwise in uv.
    pub triangles: Vec<[usize; 3]>,
}

/// The neighbours of one seed in the `paper` strategy: its own local triangulation's ring.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeedFan {
    /// Neighbour indices (into the seed slice) counter-clockwise around the seed, seen from its
    /// normal's tip.
    pub ring: Vec<usize>,
    /// Whether the ring closes around the seed (false for seeds on the hull).
    pub closed: bool,
}

/// The result of a neighbour strategy.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Neighbourhood {
    /// `uv`, `tangent`, `curvature`, `exact`: one consistent triangulation.
    Global(Triangulation),
    /// `paper`: one local fan per seed (pairs may be one-sided).
    PerSeed(Vec<SeedFan>),
}
