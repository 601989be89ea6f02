//! Oriented planes `normal·x = offset` and their intersections.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

/// An oriented plane `{x : normal·x = offset}` with a unit normal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// Unit normal.
    pub normal: DVec3,
    /// Signed distance of the plane from the origin along `normal`.
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` with unit normal `normal`.
    pub fn through(point: DVec3, normal: DVec3) -> Self {
        Plane {
            normal,
            offset: normal.dot(point),
        }
    }

    /// Signed distance of `x` from the plane (positive on the normal's side).
    pub fn signed_distance(&self, x: DVec3) -> f64 {
        self.normal.dot(x) - self.offset
    }

    /// The parallel plane moved by `distance` along the normal.
    pub fn shifted(&self, distance: f64) -> Self {
        Plane {
            normal: self.normal,
            offset: self.offset + distance,
        }
    }
}

/// The result of intersecting three planes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreePlanes {
    /// The intersection point (exact solve when well conditioned, least-squares otherwise).
    pub point: DVec3,
    /// |det| of the 3×3 normal matrix: the volume spanned by the three unit normals, in [0, 1].
    /// Near 0 the planes share a direction (two coincide, or all three contain one line).
    pub det: f64,
}

/// Intersects three planes: `N x = d` with the unit normals as rows of `N`.
///
/// `min_det` is the conditioning floor: below it (normals nearly coplanar) the exact solve is
/// meaningless, and the minimum-norm least-squares point closest to `anchor` is returned
/// instead, so the result is always finite. Callers flag such vertices.
pub fn intersect_three_planes(planes: [&Plane; 3], min_det: f64, anchor: DVec3) -> ThreePlanes {
    let [a, b, c] = planes;
    let n = DMat3::from_cols(a.normal, b.normal, c.normal).transpose();
    let det = n.determinant();
    let d = DVec3::new(a.offset, b.offset, c.offset);
    if det.abs() >= min_det {
        return ThreePlanes {
            point: n.inverse() * d,
            det: det.abs(),
        };
    }
    ThreePlanes {
        point: least_squares_near(n, d, anchor),
        det: det.abs(),
    }
}

/// The point minimising |N x − d|² closest to `anchor`, by a Tikhonov-regularised normal
/// equation: (NᵀN + λI) y = Nᵀ(d − N·anchor), x = anchor + y, with λ tiny relative to the
/// normals (unit rows, so NᵀN has entries ≤ 3). The regularisation picks, among the least-squares
/// solutions of the rank-deficient system, the one nearest the anchor.
fn least_squares_near(n: DMat3, d: DVec3, anchor: DVec3) -> DVec3 {
    const RIDGE: f64 = 1e-10;
    let nt = n.transpose();
    let m = nt * n + DMat3::from_diagonal(DVec3::splat(RIDGE));
    let rhs = nt * (d - n * anchor);
    let y = m.inverse() * rhs;
    if y.is_finite() {
        anchor + y
    } else {
        anchor
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_coordinate_planes_meet_at_their_offsets() {
        let p = [
            Plane::through(DVec3::new(1.0, 0.0, 0.0), DVec3::X),
            Plane::through(DVec3::new(0.0, 2.0, 0.0), DVec3::Y),
            Plane::through(DVec3::new(0.0, 0.0, 3.0), DVec3::Z),
        ];
        let r = intersect_three_planes([&p[0], &p[1], &p[2]], 1e-12, DVec3::ZERO);
        assert!((r.point - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-15);
        assert!((r.det - 1.0).abs() < 1e-15);
    }

    #[test]
    fn coincident_planes_fall_back_to_a_finite_point_near_the_anchor() {
        let a = Plane::through(DVec3::ZERO, DVec3::Z);
        let b = Plane::through(DVec3::new(0.0, 0.0, 1.0), DVec3::X);
        let r = intersect_three_planes([&a, &a, &b], 1e-9, DVec3::new(5.0, 7.0, 2.0));
        assert!(r.point.is_finite());
        assert!(r.det < 1e-9);
        // On both distinct planes and as close to the anchor as that allows.
        assert!(a.signed_distance(r.point).abs() < 1e-6);
        assert!(b.signed_distance(r.point).abs() < 1e-6);
        assert!((r.point.y - 7.0).abs() < 1e-6);
    }
}
