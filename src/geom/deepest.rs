//! The point deepest inside a polygon, where a label fits best.

use super::polygon::{bbox, boundary_distance, contains_even_odd, vertex_centroid};
use glam::DVec2;

/// Grid steps per side of the polygon's bounding box in the search for the deepest point.
const GRID: usize = 16;

/// Refinement rounds around the best grid point (each halves the cell).
const REFINE_ROUNDS: usize = 12;

/// The point deepest inside `poly` (centre of its largest inscribed circle, found on a grid and
/// refined; inside by the even-odd rule) and its distance to the boundary. Deterministic;
/// `None` for a degenerate polygon.
pub fn deepest_point(poly: &[DVec2]) -> Option<(DVec2, f64)> {
    let (lo, hi) = bbox(poly);
    let size = hi - lo;
    if poly.len() < 3 || !(size.x > 0.0 && size.y > 0.0) {
        return None;
    }
    let score = |p: DVec2| contains_even_odd(poly, p).then(|| boundary_distance(poly, p));
    let mut best: Option<(DVec2, f64)> = None;
    let consider = |p: DVec2, best: &mut Option<(DVec2, f64)>| {
        if let Some(d) = score(p) {
            if best.is_none_or(|(_, b)| d > b) {
                *best = Some((p, d));
            }
        }
    };
    consider(vertex_centroid(poly), &mut best);
    let mut cell = size / GRID as f64;
    for i in 0..GRID {
        for j in 0..GRID {
            let p = lo + cell * DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
            consider(p, &mut best);
        }
    }
    for _ in 0..REFINE_ROUNDS {
        let (centre, _) = best?;
        cell *= 0.5;
        for dx in [-1.0, 0.0, 1.0] {
            for dy in [-1.0, 0.0, 1.0] {
                consider(centre + cell * DVec2::new(dx, dy), &mut best);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::rectangle;

    #[test]
    fn the_deepest_point_of_a_square_is_its_centre() {
        let (p, d) = deepest_point(&rectangle(DVec2::ZERO, DVec2::splat(10.0))).expect("a square");
        assert!(p.distance(DVec2::splat(5.0)) < 1e-3, "{p}");
        assert!((d - 5.0).abs() < 1e-3, "{d}");
    }

    #[test]
    fn a_degenerate_polygon_has_none() {
        assert_eq!(deepest_point(&[]), None);
        let flat = [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)];
        assert_eq!(deepest_point(&flat), None);
    }
}
