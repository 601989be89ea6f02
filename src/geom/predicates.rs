//! Exact orientation and in-circle predicates (Shewchuk's adaptive arithmetic, the `robust`
//! crate) on glam points: every topological decision of the crate goes through these.

use glam::DVec2;
use robust::Coord;

#[inline]
fn coord(p: DVec2) -> Coord<f64> {
    Coord { x: p.x, y: p.y }
}

/// Exact orientation: > 0 when a, b, c turn counter-clockwise, < 0 clockwise, 0 collinear.
#[inline]
pub(crate) fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    robust::orient2d(coord(a), coord(b), coord(c))
}

/// Exact in-circle: > 0 when d lies strictly inside the circle through the counter-clockwise
/// triangle a, b, c.
#[inline]
pub(crate) fn incircle(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> f64 {
    robust::incircle(coord(a), coord(b), coord(c), coord(d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_and_in_circle_signs() {
        let (a, b, c) = (DVec2::ZERO, DVec2::X, DVec2::Y);
        assert!(orient(a, b, c) > 0.0);
        assert!(orient(a, c, b) < 0.0);
        assert_eq!(orient(a, b, 2.0 * b), 0.0);
        assert!(incircle(a, b, c, DVec2::splat(0.5)) > 0.0);
        assert!(incircle(a, b, c, DVec2::splat(2.0)) < 0.0);
        assert_eq!(incircle(a, b, c, DVec2::ONE), 0.0);
    }
}
