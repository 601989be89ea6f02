//! The minimum-area enclosing rectangle of a planar point set: rotating calipers on the convex
//! hull. By Freeman and Shapira (1975) one side of the optimum lies on a hull edge, so the
//! calipers visit each hull edge once with three pointers (farthest forward, farthest across,
//! farthest back) that only ever advance: O(n log n) for the hull, O(n) for the rectangle.

use super::predicates::orient;
use glam::DVec2;

/// An enclosing rectangle: `length` along the unit `axis`, `width` across it (`length ≥ width`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinRect {
    /// Centre of the rectangle.
    pub center: DVec2,
    /// Unit direction of the long side.
    pub axis: DVec2,
    /// Extent along `axis`.
    pub length: f64,
    /// Extent across `axis`.
    pub width: f64,
}

impl MinRect {
    /// Area, `length · width`.
    pub fn area(&self) -> f64 {
        self.length * self.width
    }

    /// The four corners, counter-clockwise.
    pub fn corners(&self) -> [DVec2; 4] {
        let u = self.axis * (0.5 * self.length);
        let v = self.axis.perp() * (0.5 * self.width);
        let c = self.center;
        [c - u - v, c + u - v, c + u + v, c - u + v]
    }
}

/// Convex hull, counter-clockwise, without repeated or collinear points (Andrew's monotone
/// chain with the robust orientation predicate). Fewer than three distinct points, or all of
/// them collinear, give the distinct extreme points (0, 1 or 2).
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut p: Vec<DVec2> = points.iter().copied().filter(|q| q.is_finite()).collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        for i in 0..p.len() {
            let q = if pass == 0 { p[i] } else { p[p.len() - 1 - i] };
            while hull.len() >= start + 2
                && orient(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// The minimum-area rectangle enclosing `points` (non-finite points ignored); `None` without a
/// finite point. Collinear points give a rectangle of width 0, a single point one of size 0.
/// Ties between hull edges go to the first edge in hull order, so the result is deterministic.
pub fn min_area_rect(points: &[DVec2]) -> Option<MinRect> {
    let hull = convex_hull(points);
    match hull.len() {
        0 => None,
        1 => Some(MinRect {
            center: hull[0],
            axis: DVec2::X,
            length: 0.0,
            width: 0.0,
        }),
        2 => {
            let d = hull[1] - hull[0];
            Some(MinRect {
                center: 0.5 * (hull[0] + hull[1]),
                axis: d.normalize_or(DVec2::X),
                length: d.length(),
                width: 0.0,
            })
        }
        _ => Some(calipers(&hull)),
    }
}

/// Rotating calipers over a strictly convex, counter-clockwise hull of at least three points.
fn calipers(hull: &[DVec2]) -> MinRect {
    let n = hull.len();
    let at = |i: usize| hull[i % n];
    // Pointers as unbounded indices (taken mod n); each advances at most 2n steps in total,
    // the bound only guards against rounding on nearly collinear hulls.
    let (mut ahead, mut across, mut behind) = (1usize, 1usize, 0usize);
    let mut best: Option<(f64, MinRect)> = None;
    for (i, &origin) in hull.iter().enumerate() {
        let u = (at(i + 1) - origin).normalize();
        let v = u.perp(); // inward: the hull is on the left of a counter-clockwise edge
        let along = |k: usize| (at(k) - origin).dot(u);
        let up = |k: usize| (at(k) - origin).dot(v);
        ahead = ahead.max(i + 1);
        let mut steps = 0;
        while along(ahead + 1) > along(ahead) && steps < n {
            ahead += 1;
            steps += 1;
        }
        across = across.max(ahead);
        steps = 0;
        while up(across + 1) > up(across) && steps < n {
            across += 1;
            steps += 1;
        }
        if i == 0 {
            behind = across;
        }
        behind = behind.max(across);
        steps = 0;
        while along(behind + 1) < along(behind) && steps < n {
            behind += 1;
            steps += 1;
        }
        let (lo, hi) = (along(behind).min(0.0), along(ahead));
        let height = up(across);
        let area = (hi - lo) * height;
        if best.as_ref().is_none_or(|(a, _)| area < *a) {
            let center = origin + u * (0.5 * (lo + hi)) + v * (0.5 * height);
            let rect = if hi - lo >= height {
                MinRect {
                    center,
                    axis: u,
                    length: hi - lo,
                    width: height,
                }
            } else {
                MinRect {
                    center,
                    axis: v,
                    length: height,
                    width: hi - lo,
                }
            };
            best = Some((area, rect));
        }
    }
    // n ≥ 3, so the loop ran and `best` is set; the fallback is never taken.
    best.map_or(
        MinRect {
            center: hull[0],
            axis: DVec2::X,
            length: 0.0,
            width: 0.0,
        },
        |(_, r)| r,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    /// Brute force: the rectangle flush with every hull edge, the smallest area.
    fn brute_force_area(points: &[DVec2]) -> f64 {
        let hull = convex_hull(points);
        let n = hull.len();
        (0..n)
            .map(|i| {
                let u = (hull[(i + 1) % n] - hull[i]).normalize();
                let w = u.perp();
                let (mut a0, mut a1, mut b0, mut b1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
                for p in &hull {
                    a0 = a0.min(p.dot(u));
                    a1 = a1.max(p.dot(u));
                    b0 = b0.min(p.dot(w));
                    b1 = b1.max(p.dot(w));
                }
                (a1 - a0) * (b1 - b0)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_rotated_rectangle_is_its_own_minimum() {
        let rot = DVec2::from_angle(0.4);
        let pts: Vec<DVec2> = [
            v(0.0, 0.0),
            v(3.0, 0.0),
            v(3.0, 1.0),
            v(0.0, 1.0),
            v(1.0, 0.5),
        ]
        .iter()
        .map(|&p| rot.rotate(p) + v(10.0, -5.0))
        .collect();
        let r = min_area_rect(&pts).unwrap();
        assert!((r.length - 3.0).abs() < 1e-12, "{r:?}");
        assert!((r.width - 1.0).abs() < 1e-12, "{r:?}");
        assert!((r.axis.dot(rot.rotate(DVec2::X)).abs() - 1.0).abs() < 1e-12);
        let c = rot.rotate(v(1.5, 0.5)) + v(10.0, -5.0);
        assert!(r.center.distance(c) < 1e-12);
    }

    #[test]
    fn a_regular_octagon_fits_its_axis_square() {
        // Side-to-side width of a regular octagon with circumradius 1: 2 cos(π/8).
        let pts: Vec<DVec2> = (0..8)
            .map(|k| DVec2::from_angle((k as f64 + 0.5) * std::f64::consts::FRAC_PI_4))
            .collect();
        let r = min_area_rect(&pts).unwrap();
        let w = 2.0 * (std::f64::consts::PI / 8.0).cos();
        assert!(
            (r.length - w).abs() < 1e-12 && (r.width - w).abs() < 1e-12,
            "{r:?}"
        );
    }

    #[test]
    fn a_thin_rhombus_is_measured_along_its_side_not_the_axes() {
        // Rhombus with diagonals 2 and 0.2, side s = √1.01: the axis-aligned box is 2 × 0.2 =
        // 0.4; flush with a side the rectangle is 2/s × 0.2/s = 0.4/1.01.
        let pts = [v(-1.0, 0.0), v(0.0, -0.1), v(1.0, 0.0), v(0.0, 0.1)];
        let r = min_area_rect(&pts).unwrap();
        let s = 1.01f64.sqrt();
        assert!((r.length - 2.0 / s).abs() < 1e-12, "{r:?}");
        assert!((r.width - 0.2 / s).abs() < 1e-12, "{r:?}");
        assert!((r.area() - 0.4 / 1.01).abs() < 1e-12);
    }

    #[test]
    fn degenerate_inputs() {
        assert_eq!(min_area_rect(&[]), None);
        assert_eq!(min_area_rect(&[v(f64::NAN, 0.0)]), None);
        let one = min_area_rect(&[v(2.0, 3.0), v(2.0, 3.0)]).unwrap();
        assert_eq!((one.length, one.width, one.center), (0.0, 0.0, v(2.0, 3.0)));
        let line = min_area_rect(&[v(0.0, 0.0), v(1.0, 1.0), v(2.0, 2.0)]).unwrap();
        assert!((line.length - 8f64.sqrt()).abs() < 1e-15 && line.width == 0.0);
    }

    #[test]
    fn hull_drops_interior_and_collinear_points() {
        let pts = [
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 2.0),
            v(1.0, 1.0),
            v(0.0, 2.0),
        ];
        let h = convex_hull(&pts);
        assert_eq!(h, vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn calipers_match_brute_force_and_enclose_every_point(
            pts in prop::collection::vec((-1e3f64..1e3, -1e3f64..1e3), 3..40)
        ) {
            let pts: Vec<DVec2> = pts.into_iter().map(|(x, y)| v(x, y)).collect();
            prop_assume!(convex_hull(&pts).len() >= 3);
            let r = min_area_rect(&pts).unwrap();
            let want = brute_force_area(&pts);
            prop_assert!((r.area() - want).abs() <= 1e-9 * want.max(1.0), "{} vs {want}", r.area());
            prop_assert!(r.length >= r.width);
            let tol = 1e-9 * 1e3;
            for p in &pts {
                let d = *p - r.center;
                prop_assert!(d.dot(r.axis).abs() <= 0.5 * r.length + tol);
                prop_assert!(d.dot(r.axis.perp()).abs() <= 0.5 * r.width + tol);
            }
        }
    }
}
