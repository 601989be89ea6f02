//! Plate solids: the closed polyhedron of an outer face, an inner face and the side quads, its
//! faces with outward orientation, and its exact volume.

use glam::{DVec2, DVec3};

/// The faces of the plate solid with outward normals (counter-clockwise seen from outside):
/// the outer face as given (counter-clockwise seen from the normal's tip), the inner face
/// reversed, and one side quad (a, a', b', b) per side a → b. Items are indices into
/// `outer ++ inner` (outer first, then inner in the same order).
pub fn solid_faces(sides: usize) -> Vec<Vec<usize>> {
    let mut faces = Vec::with_capacity(sides + 2);
    faces.push((0..sides).collect());
    faces.push((0..sides).rev().map(|i| sides + i).collect());
    for i in 0..sides {
        let j = (i + 1) % sides;
        faces.push(vec![i, sides + i, sides + j, j]);
    }
    faces
}

/// Exact volume of the plate solid (divergence theorem over fan triangles; the faces are planar,
/// so convexity does not matter), mm³.
pub fn solid_volume(outer: &[DVec3], inner: &[DVec3]) -> f64 {
    let points: Vec<DVec3> = outer.iter().chain(inner).copied().collect();
    let six_v: f64 = solid_faces(outer.len())
        .iter()
        .map(|face| {
            let p0 = points[face[0]];
            face.windows(2)
                .skip(1)
                .map(|w| p0.dot(points[w[0]].cross(points[w[1]])))
                .sum::<f64>()
        })
        .sum();
    six_v / 6.0
}

/// Area of a closed planar polygon (absolute; shoelace), mm².
pub fn polygon_area(pts: &[DVec2]) -> f64 {
    crate::geom::signed_area(pts).abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_cube_has_volume_one() {
        let outer = [
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        let inner = outer.map(|p| p - DVec3::Z);
        assert!((solid_volume(&outer, &inner) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn square_frustum_matches_the_closed_form() {
        // Top a × a at z = h, bottom b × b at z = 0 (45° bevels when b = a − 2h... any b):
        // V = h/3 · (a² + ab + b²).
        let (a, b, h) = (3.0, 1.0, 1.0);
        let sq = |s: f64, z: f64| {
            let r = s / 2.0;
            [
                DVec3::new(-r, -r, z),
                DVec3::new(r, -r, z),
                DVec3::new(r, r, z),
                DVec3::new(-r, r, z),
            ]
        };
        let v = solid_volume(&sq(a, h), &sq(b, 0.0));
        assert!((v - h / 3.0 * (a * a + a * b + b * b)).abs() < 1e-12, "{v}");
    }
}
