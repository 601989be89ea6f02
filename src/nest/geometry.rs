//! f64 polygon helpers of the nester: footprints (union of the two faces), placements as
//! transforms, bounding boxes, and the angles that align a part with the sheet's axes.

use glam::DVec2;

/// Signed area (counter-clockwise positive), mm².
pub fn signed_area(poly: &[DVec2]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| poly[i].perp_dot(poly[(i + 1) % n]))
        .sum::<f64>()
        / 2.0
}

/// Perimeter, mm.
pub fn perimeter(poly: &[DVec2]) -> f64 {
    let n = poly.len();
    (0..n).map(|i| poly[i].distance(poly[(i + 1) % n])).sum()
}

/// The polygon counter-clockwise (reversed if it was clockwise).
pub fn ccw(mut poly: Vec<DVec2>) -> Vec<DVec2> {
    if signed_area(&poly) < 0.0 {
        poly.reverse();
    }
    poly
}

/// The union of a plate's outer and inner faces: what must be cut from the blank. Falls back to
/// the convex hull of both (a superset) if the boolean operation yields no single polygon.
pub fn footprint(outer: &[DVec2], inner: &[DVec2]) -> Vec<DVec2> {
    use geo::BooleanOps;
    if inner.is_empty() || outer == inner {
        return ccw(outer.to_vec());
    }
    let to_geo = |p: &[DVec2]| {
        geo::Polygon::new(
            geo::LineString::from(p.iter().map(|v| (v.x, v.y)).collect::<Vec<_>>()),
            vec![],
        )
    };
    let union = to_geo(outer).union(&to_geo(inner));
    if union.0.len() == 1 {
        let ring: Vec<DVec2> = union.0[0]
            .exterior()
            .points()
            .map(|p| DVec2::new(p.x(), p.y()))
            .collect();
        let ring = strip_closing(ring);
        if ring.len() >= 3 {
            return ccw(ring);
        }
    }
    let mut all = outer.to_vec();
    all.extend_from_slice(inner);
    convex_hull(&all)
}

fn strip_closing(mut ring: Vec<DVec2>) -> Vec<DVec2> {
    if ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
}

/// Convex hull, counter-clockwise (Andrew's monotone chain).
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// A rigid placement: mirror y → −y when `mirrored`, rotate by `rotation_deg` counter-clockwise
/// about the origin, then translate by `translation` (DESIGN §7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Rotation, degrees counter-clockwise.
    pub rotation_deg: f64,
    /// Mirror y first.
    pub mirrored: bool,
    /// Translation, mm.
    pub translation: DVec2,
}

impl Pose {
    /// The placed point.
    pub fn apply(&self, p: DVec2) -> DVec2 {
        self.linear(p) + self.translation
    }

    /// Mirror and rotation only (no translation).
    pub fn linear(&self, p: DVec2) -> DVec2 {
        let q = if self.mirrored {
            DVec2::new(p.x, -p.y)
        } else {
            p
        };
        DVec2::from_angle(self.rotation_deg.to_radians()).rotate(q)
    }

    /// The placed polygon, counter-clockwise (a mirrored polygon is reversed back).
    pub fn apply_polygon(&self, poly: &[DVec2]) -> Vec<DVec2> {
        let mut out: Vec<DVec2> = poly.iter().map(|&p| self.apply(p)).collect();
        if self.mirrored {
            out.reverse();
        }
        out
    }
}

/// Axis-aligned bounding box (min, max).
pub fn bbox(poly: &[DVec2]) -> (DVec2, DVec2) {
    poly.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Rotations (degrees, in [0, 360)) that turn the hull edge of the part's minimum-area bounding
/// rectangle onto the x axis, and the three quarter turns of it: the angles at which a part
/// packs best against a rectangle's sides.
pub fn min_rectangle_angles(poly: &[DVec2]) -> [f64; 4] {
    let hull = convex_hull(poly);
    let mut best = (f64::INFINITY, 0.0);
    for i in 0..hull.len() {
        let e = hull[(i + 1) % hull.len()] - hull[i];
        if e.length_squared() == 0.0 {
            continue;
        }
        let a = e.y.atan2(e.x);
        let rot = DVec2::from_angle(-a);
        let (lo, hi) = bbox(&hull.iter().map(|&p| rot.rotate(p)).collect::<Vec<_>>());
        let area = (hi - lo).x * (hi - lo).y;
        if area < best.0 {
            best = (area, -a.to_degrees());
        }
    }
    let base = best.1.rem_euclid(90.0);
    [base, base + 90.0, base + 180.0, base + 270.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_of_offset_squares_is_their_outline() {
        let a = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 0.0),
            DVec2::new(10.0, 10.0),
            DVec2::new(0.0, 10.0),
        ];
        let b: Vec<DVec2> = a.iter().map(|&p| p + DVec2::new(5.0, 0.0)).collect();
        let u = footprint(&a, &b);
        assert!((signed_area(&u) - 150.0).abs() < 1e-9);
    }

    #[test]
    fn mirrored_pose_keeps_counter_clockwise_order() {
        let tri = vec![DVec2::ZERO, DVec2::X, DVec2::Y];
        let pose = Pose {
            rotation_deg: 90.0,
            mirrored: true,
            translation: DVec2::new(5.0, 0.0),
        };
        let placed = pose.apply_polygon(&tri);
        assert!(signed_area(&placed) > 0.0);
        // (0, 1) → mirror (0, −1) → rotate 90° (1, 0) → translate (6, 0).
        assert!(placed
            .iter()
            .any(|p| p.distance(DVec2::new(6.0, 0.0)) < 1e-12));
    }

    #[test]
    fn rectangle_angles_align_a_tilted_square() {
        let sq: Vec<DVec2> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| DVec2::from_angle(0.3).rotate(DVec2::new(x, y)))
            .collect();
        let a = min_rectangle_angles(&sq)[0];
        let expected = (-0.3f64).to_degrees().rem_euclid(90.0);
        assert!((a - expected).abs() < 1e-9, "{a} vs {expected}");
    }
}
