//! The five lattices of `[ornament] lattice`: the cell's basis in the pattern plane, the
//! default motif and which wallpaper-group families the lattice carries.
//!
//! Every lattice has `a = (1, 0)` (rows run along u) and `b` with positive y (rows stack along
//! v). Cell coordinates (x, y) ∈ [0, 1]² name the point `x·a + y·b` of the pattern plane.

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The interior angle of the rhombic lattice's cell, degrees: neither 60° (hex) nor 90°
/// (square), so the lattice is a genuinely centred rectangular one.
pub const RHOMBIC_ANGLE_DEG: f64 = 72.0;

/// A lattice of `[ornament] lattice`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lattice {
    /// Unit square cell; carries every group except the hexagonal ones.
    Square,
    /// A rectangular cell holding two courses of a running bond (default motif: two seeds
    /// offset by half a cell); the rectangular and centred groups, not the square ones.
    Brick,
    /// Hexagonal lattice (60° rhombus cell); default: one seed per cell, hexagonal plates.
    Hex,
    /// The hexagonal cell with two seeds (1/3, 1/3) and (2/3, 2/3): the seeds form a honeycomb
    /// and their Voronoi cells are triangles.
    Triangle,
    /// A rhombus cell with [`RHOMBIC_ANGLE_DEG`]: the centred rectangular lattice.
    Rhombic,
}

impl Lattice {
    /// Every lattice, in documentation order.
    pub const ALL: [Lattice; 5] = [
        Lattice::Hex,
        Lattice::Square,
        Lattice::Triangle,
        Lattice::Brick,
        Lattice::Rhombic,
    ];

    /// The job-file name.
    pub fn name(self) -> &'static str {
        match self {
            Lattice::Square => "square",
            Lattice::Brick => "brick",
            Lattice::Hex => "hex",
            Lattice::Triangle => "triangle",
            Lattice::Rhombic => "rhombic",
        }
    }

    /// Parses a job-file name.
    pub fn from_name(name: &str) -> Option<Lattice> {
        Lattice::ALL.into_iter().find(|l| l.name() == name)
    }

    /// The cell's basis `[a, b]` in the pattern plane (|a| = 1).
    pub fn basis(self) -> [DVec2; 2] {
        let a = DVec2::X;
        let b = match self {
            Lattice::Square | Lattice::Brick => DVec2::Y,
            Lattice::Hex | Lattice::Triangle => DVec2::new(0.5, 3f64.sqrt() / 2.0),
            Lattice::Rhombic => {
                let t = RHOMBIC_ANGLE_DEG.to_radians();
                DVec2::new(t.cos(), t.sin())
            }
        };
        [a, b]
    }

    /// Height of one row of cells along v in the pattern plane (b's y component).
    pub fn row_height(self) -> f64 {
        self.basis()[1].y
    }

    /// The motif used when `motif` is not given.
    pub fn default_motif(self) -> Vec<DVec2> {
        match self {
            Lattice::Square | Lattice::Hex | Lattice::Rhombic => vec![DVec2::new(0.5, 0.5)],
            Lattice::Brick => vec![DVec2::new(0.25, 0.25), DVec2::new(0.75, 0.75)],
            Lattice::Triangle => vec![
                DVec2::new(1.0 / 3.0, 1.0 / 3.0),
                DVec2::new(2.0 / 3.0, 2.0 / 3.0),
            ],
        }
    }

    /// Whether the cell is a conventional centred-capable rectangle (square, brick): there the
    /// centred groups cm and cmm add the centring translation (½, ½) and so have twice as many
    /// copies per cell as in the primitive rhombic/hexagonal cells.
    pub fn is_rectangular(self) -> bool {
        matches!(self, Lattice::Square | Lattice::Brick)
    }
}
