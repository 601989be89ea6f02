//! The 17 wallpaper groups acting on the unit cell, in cell coordinates.
//!
//! Each group is a list of operations `x ↦ M·x + t` on cell coordinates (x, y), with `M` an
//! integer matrix (it maps the lattice onto itself) and `t` a fraction of the cell. The list is
//! the group modulo the lattice translations (the cell orbit), so a general motif point gets
//! exactly `ops.len()` copies per cell. Linear parts are written for the lattice's own basis
//! (see [`crate::ornament::Lattice::basis`]): for the square and brick cell cell coordinates are
//! Cartesian; for the 60° hexagonal cell a rotation by 60° is `(x, y) ↦ (−y, x + y)`.

use super::lattice::Lattice;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// One of the 17 plane crystallographic (wallpaper) groups.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[allow(missing_docs)] // the variants are the standard (IUCr short) names
pub enum WallpaperGroup {
    P1,
    P2,
    Pm,
    Pg,
    Cm,
    Pmm,
    Pmg,
    Pgg,
    Cmm,
    P4,
    P4m,
    P4g,
    P3,
    P3m1,
    P31m,
    P6,
    P6m,
}

/// The lattice family a group needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    Oblique,
    Rectangular,
    Centred,
    Square,
    Hexagonal,
}

/// An affine map of cell coordinates: `x ↦ m·x + t` (`m` row-major).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CellOp {
    /// Integer linear part, row-major: x' = m[0][0]·x + m[0][1]·y.
    pub m: [[i32; 2]; 2],
    /// Translation as a fraction of the cell.
    pub t: [f64; 2],
}

impl CellOp {
    const fn new(m: [[i32; 2]; 2], t: [f64; 2]) -> Self {
        CellOp { m, t }
    }

    /// Applies the map to a point in cell coordinates (no reduction into the cell).
    pub fn apply(&self, p: DVec2) -> DVec2 {
        let m = self.m;
        DVec2::new(
            f64::from(m[0][0]) * p.x + f64::from(m[0][1]) * p.y + self.t[0],
            f64::from(m[1][0]) * p.x + f64::from(m[1][1]) * p.y + self.t[1],
        )
    }

    /// `self ∘ other` (apply `other` first).
    fn then_after(&self, other: &CellOp) -> CellOp {
        let (a, b) = (self.m, other.m);
        let mut m = [[0; 2]; 2];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = a[i][0] * b[0][j] + a[i][1] * b[1][j];
            }
        }
        let t = self.apply(DVec2::from(other.t));
        CellOp { m, t: [t.x, t.y] }
    }
}

const Z: [f64; 2] = [0.0, 0.0];
const H0: [f64; 2] = [0.5, 0.0];
const H1: [f64; 2] = [0.0, 0.5];
const HH: [f64; 2] = [0.5, 0.5];
const I: [[i32; 2]; 2] = [[1, 0], [0, 1]];
const R2: [[i32; 2]; 2] = [[-1, 0], [0, -1]];
/// Square cell: mirror in the line x = 0 ((x, y) ↦ (−x, y)).
const MX: [[i32; 2]; 2] = [[-1, 0], [0, 1]];
/// Square cell: mirror in the line y = 0.
const MY: [[i32; 2]; 2] = [[1, 0], [0, -1]];
/// Square cell: rotation by +90°.
const R4: [[i32; 2]; 2] = [[0, -1], [1, 0]];
/// Square cell: rotation by −90°.
const R4I: [[i32; 2]; 2] = [[0, 1], [-1, 0]];
/// Swap of the two basis vectors: for |a| = |b| the mirror in their bisector.
const SW: [[i32; 2]; 2] = [[0, 1], [1, 0]];
/// Minus the swap: the mirror perpendicular to the bisector.
const SWN: [[i32; 2]; 2] = [[0, -1], [-1, 0]];
/// 60° cell: rotation by +60° (a ↦ b, b ↦ b − a).
const H6: [[i32; 2]; 2] = [[0, -1], [1, 1]];
/// 60° cell: mirror in the line perpendicular to a (Cartesian x ↦ −x): a ↦ −a, b ↦ b − a.
const HM_PERP: [[i32; 2]; 2] = [[-1, -1], [0, 1]];
/// 60° cell: mirror in the line along a (Cartesian y ↦ −y): a ↦ a, b ↦ a − b.
const HM_ALONG: [[i32; 2]; 2] = [[1, 1], [0, -1]];

fn ops(list: &[([[i32; 2]; 2], [f64; 2])]) -> Vec<CellOp> {
    list.iter().map(|&(m, t)| CellOp::new(m, t)).collect()
}

/// `gens` closed under composition with the powers of the rotation `r` of order `n`.
fn with_rotations(r: [[i32; 2]; 2], n: usize, mirror: Option<[[i32; 2]; 2]>) -> Vec<CellOp> {
    let r = CellOp::new(r, Z);
    let mut rot = vec![CellOp::new(I, Z)];
    for k in 1..n {
        rot.push(r.then_after(&rot[k - 1]));
    }
    let mut out = rot.clone();
    if let Some(m) = mirror {
        let m = CellOp::new(m, Z);
        out.extend(rot.iter().map(|g| m.then_after(g)));
    }
    out
}

impl WallpaperGroup {
    /// All 17 groups in the conventional order.
    pub const ALL: [WallpaperGroup; 17] = [
        WallpaperGroup::P1,
        WallpaperGroup::P2,
        WallpaperGroup::Pm,
        WallpaperGroup::Pg,
        WallpaperGroup::Cm,
        WallpaperGroup::Pmm,
        WallpaperGroup::Pmg,
        WallpaperGroup::Pgg,
        WallpaperGroup::Cmm,
        WallpaperGroup::P4,
        WallpaperGroup::P4m,
        WallpaperGroup::P4g,
        WallpaperGroup::P3,
        WallpaperGroup::P3m1,
        WallpaperGroup::P31m,
        WallpaperGroup::P6,
        WallpaperGroup::P6m,
    ];

    /// The job-file name (IUCr short symbol, lowercase).
    pub fn name(self) -> &'static str {
        use WallpaperGroup::*;
        match self {
            P1 => "p1",
            P2 => "p2",
            Pm => "pm",
            Pg => "pg",
            Cm => "cm",
            Pmm => "pmm",
            Pmg => "pmg",
            Pgg => "pgg",
            Cmm => "cmm",
            P4 => "p4",
            P4m => "p4m",
            P4g => "p4g",
            P3 => "p3",
            P3m1 => "p3m1",
            P31m => "p31m",
            P6 => "p6",
            P6m => "p6m",
        }
    }

    /// Parses a job-file name (case-insensitive).
    pub fn from_name(name: &str) -> Option<WallpaperGroup> {
        let lower = name.to_ascii_lowercase();
        WallpaperGroup::ALL.into_iter().find(|g| g.name() == lower)
    }

    fn family(self) -> Family {
        use WallpaperGroup::*;
        match self {
            P1 | P2 => Family::Oblique,
            Pm | Pg | Pmm | Pmg | Pgg => Family::Rectangular,
            Cm | Cmm => Family::Centred,
            P4 | P4m | P4g => Family::Square,
            P3 | P3m1 | P31m | P6 | P6m => Family::Hexagonal,
        }
    }

    /// Whether the group acts on `lattice`'s cell: oblique groups on every lattice; the
    /// rectangular ones on square and brick; the centred ones on every lattice but in two
    /// settings (see [`WallpaperGroup::cell_ops`]); the square ones on square; the hexagonal
    /// ones on hex and triangle.
    pub fn fits(self, lattice: Lattice) -> bool {
        match self.family() {
            Family::Oblique | Family::Centred => true,
            Family::Rectangular => lattice.is_rectangular(),
            Family::Square => lattice == Lattice::Square,
            Family::Hexagonal => matches!(lattice, Lattice::Hex | Lattice::Triangle),
        }
    }

    /// What the group needs, for error messages ("a square lattice").
    pub fn needs(self) -> &'static str {
        match self.family() {
            Family::Oblique | Family::Centred => "any lattice",
            Family::Rectangular => "a rectangular lattice (square or brick)",
            Family::Square => "a square lattice",
            Family::Hexagonal => "a hexagonal lattice (hex or triangle)",
        }
    }

    /// The groups that fit `lattice`, in the conventional order.
    pub fn fitting(lattice: Lattice) -> Vec<WallpaperGroup> {
        WallpaperGroup::ALL
            .into_iter()
            .filter(|g| g.fits(lattice))
            .collect()
    }

    /// The cell orbit: the group's operations modulo lattice translations, on `lattice`'s cell.
    /// `None` when the group does not fit the lattice. The first operation is the identity.
    ///
    /// cm and cmm on the square and brick cells use the conventional centred rectangle: the
    /// mirrors are the lines x = const and the centring translation (½, ½) is part of the orbit
    /// (4 and 8 copies per cell). On the rhombic, hex and triangle cells the cell is primitive
    /// and the mirror swaps the two equal basis vectors (2 and 4 copies per cell).
    pub fn cell_ops(self, lattice: Lattice) -> Option<Vec<CellOp>> {
        use WallpaperGroup::*;
        if !self.fits(lattice) {
            return None;
        }
        let hexagonal = matches!(lattice, Lattice::Hex | Lattice::Triangle);
        let v = match self {
            P1 => ops(&[(I, Z)]),
            P2 => ops(&[(I, Z), (R2, Z)]),
            Pm => ops(&[(I, Z), (MX, Z)]),
            Pg => ops(&[(I, Z), (MX, H1)]),
            Pmm => ops(&[(I, Z), (R2, Z), (MX, Z), (MY, Z)]),
            Pmg => ops(&[(I, Z), (R2, Z), (MX, H0), (MY, H0)]),
            Pgg => ops(&[(I, Z), (R2, Z), (MX, HH), (MY, HH)]),
            Cm if lattice.is_rectangular() => ops(&[(I, Z), (MX, Z), (I, HH), (MX, HH)]),
            Cm => ops(&[(I, Z), (SW, Z)]),
            Cmm if lattice.is_rectangular() => ops(&[
                (I, Z),
                (R2, Z),
                (MX, Z),
                (MY, Z),
                (I, HH),
                (R2, HH),
                (MX, HH),
                (MY, HH),
            ]),
            Cmm => ops(&[(I, Z), (R2, Z), (SW, Z), (SWN, Z)]),
            P4 => ops(&[(I, Z), (R4, Z), (R2, Z), (R4I, Z)]),
            P4m => ops(&[
                (I, Z),
                (R4, Z),
                (R2, Z),
                (R4I, Z),
                (MX, Z),
                (MY, Z),
                (SW, Z),
                (SWN, Z),
            ]),
            P4g => ops(&[
                (I, Z),
                (R4, Z),
                (R2, Z),
                (R4I, Z),
                (MX, HH),
                (MY, HH),
                (SW, HH),
                (SWN, HH),
            ]),
            P3 | P3m1 | P31m | P6 | P6m if hexagonal => {
                let r6 = CellOp::new(H6, Z);
                let r3 = r6.then_after(&r6).m;
                match self {
                    P3 => with_rotations(r3, 3, None),
                    P3m1 => with_rotations(r3, 3, Some(HM_PERP)),
                    P31m => with_rotations(r3, 3, Some(HM_ALONG)),
                    P6 => with_rotations(H6, 6, None),
                    _ => with_rotations(H6, 6, Some(HM_PERP)),
                }
            }
            _ => return None,
        };
        Some(v)
    }

    /// What the group does, in one picture-free sentence (for the docs and `--help`).
    pub fn describe(self) -> &'static str {
        use WallpaperGroup::*;
        match self {
            P1 => "translations only: the motif is repeated unchanged in every cell",
            P2 => "adds half-turns: each motif point also appears rotated 180° about the cell corners, edge midpoints and centre",
            Pm => "adds parallel mirror lines (along v, at x = 0 and x = ½ of the cell)",
            Pg => "adds parallel glide reflections: mirror across a line along v, then shift half a cell along it",
            Cm => "mirror lines along v alternating with glide lines, on a centred (rhombic) lattice",
            Pmm => "mirror lines in both directions, crossing at right angles; half-turns where they cross",
            Pmg => "mirror lines in one direction, glide lines at right angles to them, half-turns between",
            Pgg => "glide reflections in two perpendicular directions and half-turns; no mirrors",
            Cmm => "perpendicular mirror lines on a centred lattice, with half-turns both on and between them",
            P4 => "quarter-turns about the cell corners and centre, half-turns at the edge midpoints; no mirrors",
            P4m => "quarter-turns plus mirror lines along the cell edges and both diagonals (the square's full symmetry)",
            P4g => "quarter-turns whose centres lie off the mirrors: mirror lines run diagonally between the centres, glides along the edges",
            P3 => "turns by 120° about three kinds of centres; no mirrors",
            P3m1 => "120° turns plus mirrors across the short lattice directions; every turn centre lies on a mirror",
            P31m => "120° turns plus mirrors along the short lattice directions; some turn centres lie off the mirrors",
            P6 => "turns by 60° about the lattice points (with 120° and 180° centres between); no mirrors",
            P6m => "60° turns plus mirrors in six directions (the hexagon's full symmetry)",
        }
    }
}

/// Reduces cell coordinates into [0, 1)²; values within `snap` of 1 become 0 so that a
/// motif point on the cell border is not duplicated by rounding.
pub fn reduce_into_cell(p: DVec2, snap: f64) -> DVec2 {
    let r = |x: f64| {
        let f = x - x.floor();
        if f > 1.0 - snap {
            0.0
        } else {
            f
        }
    };
    DVec2::new(r(p.x), r(p.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cartesian linear part B·M·B⁻¹ of each operation must be orthogonal: the operation is
    /// a true isometry of the lattice's pattern plane, not just an affine map of the cell.
    #[test]
    fn every_operation_is_an_isometry_of_its_lattice() {
        for lattice in Lattice::ALL {
            let [a, b] = lattice.basis();
            let bm = glam::DMat2::from_cols(a, b);
            let inv = bm.inverse();
            for g in WallpaperGroup::fitting(lattice) {
                for op in g.cell_ops(lattice).unwrap_or_default() {
                    let m = glam::DMat2::from_cols(
                        DVec2::new(f64::from(op.m[0][0]), f64::from(op.m[1][0])),
                        DVec2::new(f64::from(op.m[0][1]), f64::from(op.m[1][1])),
                    );
                    let c = bm * m * inv;
                    let ctc = c.transpose() * c;
                    let err = (ctc - glam::DMat2::IDENTITY).abs_diff_eq(glam::DMat2::ZERO, 1e-12);
                    assert!(
                        err,
                        "{} on {}: {:?} is not orthogonal",
                        g.name(),
                        lattice.name(),
                        c
                    );
                }
            }
        }
    }

    #[test]
    fn names_round_trip_and_fit_table() {
        for g in WallpaperGroup::ALL {
            assert_eq!(WallpaperGroup::from_name(g.name()), Some(g));
        }
        assert!(WallpaperGroup::from_name("p5").is_none());
        assert!(!WallpaperGroup::P4.fits(Lattice::Hex));
        assert!(!WallpaperGroup::P6.fits(Lattice::Square));
        assert!(!WallpaperGroup::Pmg.fits(Lattice::Rhombic));
        assert!(WallpaperGroup::Cmm.fits(Lattice::Rhombic));
        assert_eq!(WallpaperGroup::fitting(Lattice::Square).len(), 12);
        assert_eq!(WallpaperGroup::fitting(Lattice::Hex).len(), 9);
        assert_eq!(WallpaperGroup::fitting(Lattice::Rhombic).len(), 4);
        assert_eq!(WallpaperGroup::fitting(Lattice::Brick).len(), 9);
    }
}
