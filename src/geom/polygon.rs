//! Planar polygon measures: signed area (winding), simplicity and the distance to the sides.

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

/// Distance from `p` to the nearest side of `poly`.
pub fn boundary_distance(poly: &[DVec2], p: DVec2) -> f64 {
    (0..poly.len())
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let e = b - a;
            let t = if e.length_squared() > 0.0 {
                ((p - a).dot(e) / e.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p.distance(a + e * t)
        })
        .fold(f64::INFINITY, f64::min)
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

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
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
