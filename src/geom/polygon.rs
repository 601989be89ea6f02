//! Planar polygon measures: signed area (winding), perimeter, bounds, simplicity, the
//! distance to the sides and whether a point lies inside.

use super::predicates::orient;
use glam::DVec2;
use std::borrow::Cow;

/// Signed area of a closed polygon: positive when counter-clockwise.
pub fn signed_area(pts: &[DVec2]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|i| pts[i].perp_dot(pts[(i + 1) % n]))
        .sum::<f64>()
        * 0.5
}

/// The polygon counter-clockwise: reversed if its signed area is negative.
pub fn ccw(mut poly: Vec<DVec2>) -> Vec<DVec2> {
    if signed_area(&poly) < 0.0 {
        poly.reverse();
    }
    poly
}

/// The length of each side of a closed polygon, side i running from corner i to corner i + 1.
pub fn side_lengths(ring: &[DVec2]) -> impl Iterator<Item = f64> + '_ {
    let n = ring.len();
    (0..n).map(move |i| (ring[(i + 1) % n] - ring[i]).length())
}

/// Perimeter of a closed polygon.
pub fn perimeter(poly: &[DVec2]) -> f64 {
    side_lengths(poly).sum()
}

/// Axis-aligned bounding box (min, max) of points; `None` when there are none.
pub fn bounds(points: impl IntoIterator<Item = DVec2>) -> Option<(DVec2, DVec2)> {
    points.into_iter().fold(None, |acc, p| match acc {
        None => Some((p, p)),
        Some((lo, hi)) => Some((lo.min(p), hi.max(p))),
    })
}

/// Axis-aligned bounding box (min, max) of a polygon: [`bounds`], (+∞, −∞) when empty (a box
/// that meets nothing).
pub fn bbox(poly: &[DVec2]) -> (DVec2, DVec2) {
    bounds(poly.iter().copied()).unwrap_or((DVec2::INFINITY, DVec2::NEG_INFINITY))
}

/// The axis-aligned rectangle from `lo` to `hi`, counter-clockwise from `lo`.
pub fn rectangle(lo: DVec2, hi: DVec2) -> Vec<DVec2> {
    vec![lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)]
}

/// The mean of the points (their vertex centroid); the origin when there are none.
pub fn vertex_centroid(points: &[DVec2]) -> DVec2 {
    points.iter().copied().sum::<DVec2>() / points.len().max(1) as f64
}

/// Distance from `p` to the segment `a`–`b` (to `a` when the segment has no length).
pub fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let e = b - a;
    let t = if e.length_squared() > 0.0 {
        ((p - a).dot(e) / e.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + e * t)
}

/// Distance from `p` to the nearest side of `poly`.
pub fn boundary_distance(poly: &[DVec2], p: DVec2) -> f64 {
    (0..poly.len())
        .map(|i| point_segment_distance(p, poly[i], poly[(i + 1) % poly.len()]))
        .fold(f64::INFINITY, f64::min)
}

/// Whether `p` lies inside `poly` by the even-odd rule (a point inside a self-overlapping
/// loop twice is outside). Points on the boundary fall either way.
pub fn contains_even_odd(poly: &[DVec2], p: DVec2) -> bool {
    let mut inside = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

/// Whether `p` lies inside `poly` by its winding number (the non-zero rule: a point the
/// polygon winds around at all is inside, which also suits self-intersecting polygons). Points
/// on the boundary fall either way.
pub fn contains_nonzero(poly: &[DVec2], p: DVec2) -> bool {
    let n = poly.len();
    let mut w = 0i32;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let side = (b - a).perp_dot(p - a);
        if a.y <= p.y {
            if b.y > p.y && side > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && side < 0.0 {
            w -= 1;
        }
    }
    w != 0
}

/// Whether a closed polygon has no two non-adjacent sides that touch or cross, using robust
/// orientation predicates. A ring that turns the same way at every corner is decided in O(n)
/// ([`convex_verdict`]), any other by testing every pair of sides, O(n²): panels have few
/// sides. Sides of zero length are skipped (a vertex where four seeds are co-circular shows up
/// as a repeated point, not a crossing).
pub fn is_simple(pts: &[DVec2]) -> bool {
    let ring = dedup_ring(pts);
    if ring.len() < 3 {
        return false;
    }
    convex_verdict(&ring).unwrap_or_else(|| no_sides_cross(&ring))
}

/// The answer for a ring that turns the same way at every corner (strictly, by exact
/// orientation): such a ring is simple exactly when its sides' direction goes round once — a
/// locally convex closed polygon with total turning 2π is convex. `None` for any other ring
/// (a reflex or straight corner), which needs the side-by-side test.
///
/// Each turn is less than π, so the direction passes the +x axis once per time round; each
/// pass is a step from the lower half-circle of directions to the upper one (or the reverse,
/// turning clockwise). The halves are decided by the signs of the coordinate differences,
/// which floating-point subtraction gets exactly right.
fn convex_verdict(ring: &[DVec2]) -> Option<bool> {
    let n = ring.len();
    let turn = |i: usize| orient(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
    let first = turn(0);
    if first == 0.0 || (1..n).any(|i| turn(i) * first <= 0.0) {
        return None;
    }
    let upper = |i: usize| {
        let d = ring[(i + 1) % n] - ring[i];
        d.y > 0.0 || (d.y == 0.0 && d.x > 0.0)
    };
    let rising = first > 0.0;
    let passes = (0..n)
        .filter(|&i| upper(i) != rising && upper((i + 1) % n) == rising)
        .count();
    Some(passes == 1)
}

/// Whether no two non-adjacent sides of a ring touch or cross: the O(n²) side-by-side test.
fn no_sides_cross(ring: &[DVec2]) -> bool {
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        for j in (i + 1)..n {
            if j == i || (j + 1) % n == i || j == (i + 1) % n {
                continue;
            }
            let (c, d) = (ring[j], ring[(j + 1) % n]);
            if segments_intersect(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

/// The ring without repeated consecutive points (nor a last point equal to the first);
/// borrowed as it is when it repeats none, as most do.
fn dedup_ring(pts: &[DVec2]) -> Cow<'_, [DVec2]> {
    let repeats =
        pts.windows(2).any(|w| w[0] == w[1]) || (pts.len() > 1 && pts[0] == pts[pts.len() - 1]);
    if !repeats {
        return Cow::Borrowed(pts);
    }
    let mut out: Vec<DVec2> = Vec::with_capacity(pts.len());
    for &p in pts {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    Cow::Owned(out)
}

fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether closed segments ab and cd share a point (robust).
pub(crate) fn segments_intersect(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn unit_square_has_area_one_and_is_simple() {
        let sq = [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)];
        assert_eq!(signed_area(&sq), 1.0);
        assert!(is_simple(&sq));
        let cw: Vec<_> = sq.iter().rev().copied().collect();
        assert_eq!(signed_area(&cw), -1.0);
    }

    #[test]
    fn perimeter_bounds_and_orientation_of_a_rectangle() {
        let r = rectangle(v(1.0, 2.0), v(4.0, 6.0));
        assert_eq!(signed_area(&r), 12.0);
        assert_eq!(perimeter(&r), 14.0);
        assert_eq!(side_lengths(&r).collect::<Vec<_>>(), [3.0, 4.0, 3.0, 4.0]);
        assert_eq!(bbox(&r), (v(1.0, 2.0), v(4.0, 6.0)));
        assert_eq!(bounds([]), None);
        let (lo, hi) = bbox(&[]);
        assert!(lo.x > hi.x && lo.y > hi.y, "an empty box meets nothing");
        assert_eq!(vertex_centroid(&r), v(2.5, 4.0));
        assert_eq!(vertex_centroid(&[]), DVec2::ZERO);
        let cw: Vec<DVec2> = r.iter().rev().copied().collect();
        assert_eq!(ccw(cw), r);
        assert_eq!(ccw(r.clone()), r);
    }

    #[test]
    fn distances_to_a_segment_and_to_the_sides() {
        assert_eq!(
            point_segment_distance(v(0.5, 2.0), v(0.0, 0.0), v(1.0, 0.0)),
            2.0
        );
        assert_eq!(
            point_segment_distance(v(4.0, 4.0), v(0.0, 0.0), v(1.0, 0.0)),
            5.0
        );
        assert_eq!(
            point_segment_distance(v(3.0, 4.0), v(0.0, 0.0), v(0.0, 0.0)),
            5.0
        );
        let sq = rectangle(v(0.0, 0.0), v(10.0, 10.0));
        assert_eq!(boundary_distance(&sq, v(3.0, 5.0)), 3.0);
        assert_eq!(boundary_distance(&sq, v(13.0, 14.0)), 5.0);
    }

    #[test]
    fn the_two_fill_rules_differ_only_where_a_polygon_overlaps_itself() {
        let sq = rectangle(v(0.0, 0.0), v(10.0, 10.0));
        for rule in [contains_even_odd, contains_nonzero] {
            assert!(rule(&sq, v(5.0, 5.0)));
            assert!(!rule(&sq, v(15.0, 5.0)));
            assert!(!rule(&sq, v(5.0, -1.0)));
        }
        // A square traced twice: wound around twice, so inside by the winding number, but
        // crossed an even number of times.
        let twice: Vec<DVec2> = sq.iter().chain(&sq).copied().collect();
        assert!(contains_nonzero(&twice, v(5.0, 5.0)));
        assert!(!contains_even_odd(&twice, v(5.0, 5.0)));
    }

    #[test]
    fn bow_tie_is_not_simple() {
        let bow = [v(0.0, 0.0), v(1.0, 1.0), v(1.0, 0.0), v(0.0, 1.0)];
        assert!(!is_simple(&bow));
    }

    #[test]
    fn repeated_vertex_is_not_a_crossing() {
        let sq = [
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(1.0, 0.0),
            v(1.0, 1.0),
            v(0.0, 1.0),
        ];
        assert!(is_simple(&sq));
    }

    #[test]
    fn a_pentagram_turns_left_everywhere_and_is_not_simple() {
        // Every corner of the star {5/2} turns the same way, but it goes round twice.
        let star: Vec<DVec2> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                v(a.cos(), a.sin())
            })
            .collect();
        assert_eq!(convex_verdict(&star), Some(false));
        assert!(!is_simple(&star));
        let hexagon: Vec<DVec2> = (0..6)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 6.0;
                v(a.cos(), a.sin())
            })
            .collect();
        assert_eq!(convex_verdict(&hexagon), Some(true));
        let cw: Vec<DVec2> = hexagon.iter().rev().copied().collect();
        assert_eq!(convex_verdict(&cw), Some(true));
    }

    /// Rings of 3–9 corners on a unit circle at random angles over one or two turns (so many
    /// are convex, some wind twice), their radii and order perturbed.
    fn rings() -> impl Strategy<Value = Vec<DVec2>> {
        (3usize..10, 1usize..3, any::<bool>()).prop_flat_map(|(n, turns, shuffle)| {
            (
                prop::collection::vec(0.0..1.0f64, n),
                prop::collection::vec(0.5..1.5f64, n),
                Just(turns),
                Just(shuffle),
            )
                .prop_map(|(mut at, radii, turns, shuffle)| {
                    at.sort_by(f64::total_cmp);
                    if shuffle {
                        let middle = at.len() / 2;
                        at.swap(0, middle);
                    }
                    at.iter()
                        .zip(&radii)
                        .map(|(&t, &r)| {
                            let a = std::f64::consts::TAU * turns as f64 * t;
                            v(r * a.cos(), r * a.sin())
                        })
                        .collect()
                })
        })
    }

    proptest! {
        #[test]
        fn the_convex_shortcut_agrees_with_the_side_by_side_test(ring in rings()) {
            let ring = dedup_ring(&ring);
            prop_assume!(ring.len() >= 3);
            if let Some(simple) = convex_verdict(&ring) {
                prop_assert_eq!(simple, no_sides_cross(&ring));
            }
        }
    }
}
