//! The nester's own geometry: footprints (union of the two faces), their growth by half the
//! separation, placements as transforms, and the angles that align a part with the sheet's
//! axes. Polygon measures, hulls and rectangles come from [`crate::geom`].

use crate::geom::{ccw, convex_hull, min_area_rect, signed_area};
use glam::DVec2;

/// The union of a plate's outer and inner faces: what must be cut from the blank. Falls back to
/// the convex hull of both (a superset) if the boolean operation yields no single polygon.
pub fn footprint(outer: &[DVec2], inner: &[DVec2]) -> Vec<DVec2> {
    use geo::BooleanOps;
    if inner.is_empty() || outer == inner {
        return ccw(outer.to_vec());
    }
    let union = to_geo(outer).union(&to_geo(inner));
    if let [one] = union.0.as_slice() {
        let ring = exterior_of(one);
        if ring.len() >= 3 {
            return ccw(ring);
        }
    }
    let mut all = outer.to_vec();
    all.extend_from_slice(inner);
    convex_hull(&all)
}

/// Largest turn of a corner's arc per chord of [`inflated`], radians. The chords circumscribe
/// the arc, so a corner stands at most r (1 / cos 0.15 − 1) ≈ 0.0113 r beyond the round offset
/// (0.14 mm on a CLT panel 25 mm from its neighbours), and a hexagon's corner takes four chords
/// where jagua-rs's round join, a chord every 0.1 rad, takes eleven.
pub const ARC_STEP: f64 = 0.3;

/// Corners of an inflated polygon this close to the chord of their neighbours, relative to the
/// offset, are dropped: the edges' tangent points, which the union keeps up to its grid's
/// rounding (about 1e-9 of the polygon's size).
const STRAIGHT_REL: f64 = 1e-6;

/// The polygon (counter-clockwise) grown by `r` > 0: the union of the polygon, each edge swept
/// `r` to either side, and at each convex corner a fan of chords circumscribing its arc (one
/// per [`ARC_STEP`] of turn at most). Its edges lie exactly `r` out, its corners a little
/// beyond the round offset, so it holds every point within `r` of the polygon; reflex corners
/// and notches narrower than 2r are filled by the union. `None` if the polygon encloses no
/// area (its growth would pass a flat footprint as a plate), an edge has no length or the
/// union is not one polygon.
pub fn inflated(poly: &[DVec2], r: f64) -> Option<Vec<DVec2>> {
    if signed_area(poly) <= 0.0 {
        return None;
    }
    let n = poly.len();
    let normals = (0..n)
        .map(|i| {
            let d = (poly[(i + 1) % n] - poly[i]).try_normalize()?;
            Some(DVec2::new(d.y, -d.x))
        })
        .collect::<Option<Vec<DVec2>>>()?;
    let mut pieces = vec![to_geo(poly)];
    for i in 0..n {
        let (a, b, m) = (poly[i], poly[(i + 1) % n], r * normals[i]);
        // The edge's own ends are corners of its strip, so that the strip and the fans at its
        // ends share those sides exactly, on the union's grid too.
        pieces.push(to_geo(&[a + m, b + m, b, b - m, a - m, a]));
        let n0 = normals[(i + n - 1) % n];
        if let Some(fan) = corner_fan(a, n0, normals[i], r) {
            pieces.push(to_geo(&fan));
        }
    }
    let union = geo::unary_union(&pieces);
    let [grown] = union.0.as_slice() else {
        return None;
    };
    let ring = without_straight_corners(exterior_of(grown), STRAIGHT_REL * r);
    (ring.len() >= 3).then(|| ccw(ring))
}

/// The fan at corner `v` between the outward normals `n0` (edge in) and `n1` (edge out) of a
/// counter-clockwise polygon: `v`, its two tangent points at distance `r`, and between them the
/// chords circumscribing the arc. `None` at a reflex or straight corner.
fn corner_fan(v: DVec2, n0: DVec2, n1: DVec2, r: f64) -> Option<Vec<DVec2>> {
    let turn = n0.perp_dot(n1).atan2(n0.dot(n1));
    if turn <= 0.0 {
        return None;
    }
    let chords = (turn / ARC_STEP).ceil();
    let step = turn / chords;
    let reach = r / (step / 2.0).cos();
    let start = n0.y.atan2(n0.x);
    let mut fan = vec![v, v + r * n0];
    fan.extend((0..chords as usize).map(|j| {
        let angle = start + (j as f64 + 0.5) * step;
        v + reach * DVec2::new(angle.cos(), angle.sin())
    }));
    fan.push(v + r * n1);
    Some(fan)
}

/// The ring without the corners within `tol` of the line through their neighbours (kept
/// corners), first to last.
fn without_straight_corners(ring: Vec<DVec2>, tol: f64) -> Vec<DVec2> {
    let straight = |prev: DVec2, v: DVec2, next: DVec2| {
        (next - prev)
            .try_normalize()
            .is_some_and(|d| d.perp_dot(v - prev).abs() <= tol)
    };
    // The first corner is always kept, so the last one's next is a kept corner too.
    let mut kept: Vec<DVec2> = Vec::with_capacity(ring.len());
    for (i, &v) in ring.iter().enumerate() {
        let next = ring[(i + 1) % ring.len()];
        match kept.last() {
            Some(&prev) if straight(prev, v, next) => {}
            _ => kept.push(v),
        }
    }
    if kept.len() > 3 && straight(kept[kept.len() - 1], kept[0], kept[1]) {
        kept.remove(0);
    }
    kept
}

fn to_geo(p: &[DVec2]) -> geo::Polygon {
    geo::Polygon::new(
        geo::LineString::from(p.iter().map(|v| (v.x, v.y)).collect::<Vec<_>>()),
        vec![],
    )
}

/// A geo polygon's outer ring, without its closing point.
fn exterior_of(polygon: &geo::Polygon) -> Vec<DVec2> {
    let mut ring: Vec<DVec2> = polygon
        .exterior()
        .points()
        .map(|p| DVec2::new(p.x(), p.y()))
        .collect();
    if ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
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

/// Rotations (degrees, in [0, 360)) that turn a side of the part's minimum-area bounding
/// rectangle ([`min_area_rect`]) onto the x axis, and the three quarter turns of it: the angles
/// at which a part packs best against a rectangle's sides.
pub fn min_rectangle_angles(poly: &[DVec2]) -> [f64; 4] {
    let base = min_area_rect(poly).map_or(0.0, |r| {
        (-r.axis.y.atan2(r.axis.x).to_degrees()).rem_euclid(90.0)
    });
    [base, base + 90.0, base + 180.0, base + 270.0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{bbox, boundary_distance, contains_nonzero as inside};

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

    /// The grown polygon's corners all lie between `r` and the chords' reach from the
    /// polygon, outside it, and every point within `r` of the polygon lies inside it: the
    /// `samples` and points just inside the round offset (around each corner, beside each
    /// edge).
    fn check_inflated(poly: &[DVec2], r: f64, samples: &[DVec2]) -> Result<(), String> {
        let near = 0.999 * r;
        let mut samples = samples.to_vec();
        for (i, &v) in poly.iter().enumerate() {
            samples.extend((0..32).map(|k| v + near * DVec2::from_angle(k as f64 * 0.2)));
            let w = poly[(i + 1) % poly.len()];
            let out = (w - v).perp().normalize_or_zero();
            samples.extend((1..8).map(|k| v.lerp(w, k as f64 / 8.0) - near * out));
        }
        let grown = inflated(poly, r).ok_or("not one polygon")?;
        let extent = bbox(poly).1 - bbox(poly).0;
        // The union's grid rounds to about 1e-9 of the extent.
        let tol = 1e-7 * extent.max_element() + 1e-6 * r;
        let reach = r / (ARC_STEP / 2.0).cos();
        if signed_area(&grown) <= 0.0 {
            return Err("not counter-clockwise".into());
        }
        for &v in &grown {
            let d = boundary_distance(poly, v);
            if inside(poly, v) || d < r - tol || d > reach + tol {
                return Err(format!("corner {v} at {d} from the polygon (r {r})"));
            }
        }
        for &q in &samples {
            let near = inside(poly, q) || boundary_distance(poly, q) < r - tol;
            if near && !inside(&grown, q) && boundary_distance(&grown, q) > tol {
                return Err(format!(
                    "{q} is within {r} of the polygon but outside its growth"
                ));
            }
        }
        Ok(())
    }

    #[test]
    fn an_inflated_square_has_exact_edges_and_circumscribed_corners() {
        let square = vec![
            DVec2::ZERO,
            DVec2::new(100.0, 0.0),
            DVec2::new(100.0, 100.0),
            DVec2::new(0.0, 100.0),
        ];
        let grown = inflated(&square, 5.0).unwrap();
        // Each right-angled corner: ⌈(π/2) / ARC_STEP⌉ = 6 chords circumscribing a quarter
        // circle, a fan of area r² · 6 · tan(π/24) each, and no tangent points.
        let chords = (std::f64::consts::FRAC_PI_2 / ARC_STEP).ceil();
        assert_eq!(chords, 6.0);
        assert_eq!(grown.len(), 4 * 6);
        let step = std::f64::consts::FRAC_PI_2 / chords;
        let fans = 4.0 * 25.0 * chords * (step / 2.0).tan();
        let expected = 100.0 * 100.0 + 4.0 * 100.0 * 5.0 + fans;
        assert!(
            (signed_area(&grown) - expected).abs() < 1e-6,
            "{}",
            signed_area(&grown)
        );
        // Along the edges the growth is exactly 5 out.
        let (lo, hi) = bbox(&grown);
        assert!((lo - DVec2::splat(-5.0)).abs().max_element() < 1e-9, "{lo}");
        assert!(
            (hi - DVec2::splat(105.0)).abs().max_element() < 1e-9,
            "{hi}"
        );
    }

    #[test]
    fn an_inflated_notched_footprint_is_one_polygon_with_the_notches_filled() {
        // A plate's footprint with the 3 mm steps its bevels leave, grown by 12.7 mm: the
        // moved edges of a step cross, and the union fills the step.
        let footprint: Vec<DVec2> = [
            (-46.985, 104.792),
            (-825.779, -681.150),
            (682.467, -681.150),
            (683.450, -649.822),
            (693.470, -649.822),
            (733.691, 631.516),
            (-533.186, 631.516),
            (-530.622, 628.754),
            (-533.287, 628.754),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect();
        check_inflated(&footprint, 12.7, &[]).unwrap();
        let grown = inflated(&footprint, 12.7).unwrap();
        assert!(grown.len() < 40, "{} corners", grown.len());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Star-shaped polygons, convex or not, grown by 0.1–10 % of their size.
        #[test]
        fn inflated_polygons_hold_every_point_within_the_offset(
            corners in proptest::collection::vec((0.0f64..1.0, 0.2f64..1.0), 3..12),
            size in 100.0f64..3000.0,
            rel in 0.001f64..0.1,
            points in proptest::collection::vec((-1.2f64..1.2, -1.2f64..1.2), 64),
        ) {
            let mut corners = corners;
            corners.sort_by(|a, b| a.0.total_cmp(&b.0));
            corners.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-3);
            proptest::prop_assume!(corners.len() >= 3);
            // Every gap between successive directions under half a turn: the origin sees the
            // whole boundary, so the polygon is simple.
            let gaps = corners.windows(2).map(|w| w[1].0 - w[0].0);
            let wrap = 1.0 + corners[0].0 - corners[corners.len() - 1].0;
            proptest::prop_assume!(gaps.chain([wrap]).all(|g| g < 0.45));
            let poly: Vec<DVec2> = corners
                .iter()
                .map(|&(t, rad)| size * rad * DVec2::from_angle(t * std::f64::consts::TAU))
                .collect();
            proptest::prop_assume!(signed_area(&poly) > 1e-3 * size * size);
            let samples: Vec<DVec2> =
                points.iter().map(|&(x, y)| size * DVec2::new(x, y)).collect();
            let result = check_inflated(&poly, rel * size, &samples);
            proptest::prop_assert!(result.is_ok(), "{:?}: {:?}", poly, result);
        }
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
