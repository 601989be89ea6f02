//! Differential geometry from S and its derivatives: normal, fundamental forms, Gaussian and
//! mean curvature, principal curvatures and directions, and the point's class.

use super::Derivatives;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Relative tolerance of |S_u × S_v| against max(|S_u|, |S_v|)² below which the normal is
/// undefined (a pole, a cusp, a collapsed edge). Measuring against the larger tangent squared,
/// not |S_u|·|S_v|, also catches a tangent that collapses only to rounding (at a pole
/// cos 90° ≈ 6e-17, so S_u is tiny but still perpendicular to S_v). 1e-12 is far above f64
/// noise yet far below any parametrisation an architect would draw (tangents at an angle of
/// 1e-12 rad, or one a trillion times shorter than the other).
pub const DEGENERATE_NORMAL_REL_TOL: f64 = 1e-12;

/// Relative tolerance for parabolic points: |K| ≤ this · (scale of K) counts as K = 0. The scale
/// is the squared larger principal curvature at the point, |κ1|² ∨ |κ2|², or a caller-given
/// global scale (max |K| over the surface) through [`classify`].
pub const PARABOLIC_REL_TOL: f64 = 1e-6;

/// Elliptic (K > 0), hyperbolic (K < 0) or parabolic (K ≈ 0, including flat points).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CurvatureClass {
    /// K > 0: the surface lies on one side of its tangent plane near the point.
    Elliptic,
    /// K < 0: a saddle.
    Hyperbolic,
    /// K ≈ 0: a parabolic or flat point.
    Parabolic,
}

/// Everything the pipeline needs to know about the surface at one point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LocalGeometry {
    /// S(u, v), mm.
    pub point: DVec3,
    /// Unit normal (S_u × S_v normalised, flipped when asked).
    pub normal: DVec3,
    /// First fundamental form [E, F, G].
    pub first: [f64; 3],
    /// Second fundamental form [L, M, N] against `normal`.
    pub second: [f64; 3],
    /// Gaussian curvature K, 1/mm².
    pub gauss: f64,
    /// Mean curvature H, 1/mm (sign follows `normal`).
    pub mean: f64,
    /// Larger principal curvature κ1, 1/mm.
    pub k1: f64,
    /// Smaller principal curvature κ2 ≤ κ1, 1/mm.
    pub k2: f64,
    /// Unit principal direction of κ1 (tangent).
    pub t1: DVec3,
    /// Unit principal direction of κ2, t2 = normal × t1.
    pub t2: DVec3,
    /// Class from K with [`PARABOLIC_REL_TOL`] relative to κ1² ∨ κ2².
    pub class: CurvatureClass,
}

/// The normal is undefined: S_u × S_v vanishes (relative to max(|S_u|, |S_v|)²).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the surface normal vanishes at this point (|Su×Sv| / max(|Su|, |Sv|)² = {ratio:e})")]
pub struct DegenerateNormal {
    /// |S_u × S_v| / max(|S_u|, |S_v|)², 0 when both tangents vanish or are not finite.
    pub ratio: f64,
}

/// Local geometry from derivatives. See DESIGN §2 for the formulas. Fails where the normal
/// is undefined, and also where any derivative is not finite (a height field outside its
/// expression's domain), so that no NaN ever reaches a curvature or a class.
pub fn local_geometry(d: &Derivatives, flip: bool) -> Result<LocalGeometry, DegenerateNormal> {
    let all = [d.s, d.su, d.sv, d.suu, d.suv, d.svv];
    if !all.iter().all(|x| x.is_finite()) {
        return Err(DegenerateNormal { ratio: 0.0 });
    }
    let cross = d.su.cross(d.sv);
    let scale = d.su.length().max(d.sv.length()).powi(2);
    let ratio = if scale > 0.0 && scale.is_finite() {
        cross.length() / scale
    } else {
        0.0
    };
    if ratio.is_nan() || ratio <= DEGENERATE_NORMAL_REL_TOL || !cross.is_finite() {
        return Err(DegenerateNormal { ratio });
    }
    let mut normal = cross / cross.length();
    if flip {
        normal = -normal;
    }
    let (e, f, g) = (d.su.dot(d.su), d.su.dot(d.sv), d.sv.dot(d.sv));
    let (l, m, n) = (d.suu.dot(normal), d.suv.dot(normal), d.svv.dot(normal));
    let det_i = e * g - f * f;
    let gauss = (l * n - m * m) / det_i;
    let mean = (e * n - 2.0 * f * m + g * l) / (2.0 * det_i);

    // Shape operator in the orthonormal tangent frame e1 = Su/|Su|, e2 = n × e1:
    // B = J⁻ᵀ II J⁻¹ with J = [[Su·e1, Sv·e1], [Su·e2, Sv·e2]] = [[a, b], [0, c]].
    let e1 = d.su / d.su.length();
    let e2 = normal.cross(e1);
    let (a, b, c) = (d.su.dot(e1), d.sv.dot(e1), d.sv.dot(e2));
    // J⁻¹ = [[1/a, −b/(ac)], [0, 1/c]]
    let (ji00, ji01, ji11) = (1.0 / a, -b / (a * c), 1.0 / c);
    // B = J⁻ᵀ II J⁻¹, II = [[l, m], [m, n]].
    let b00 = ji00 * ji00 * l;
    let b01 = ji00 * (ji01 * l + ji11 * m);
    let b11 = ji01 * ji01 * l + 2.0 * ji01 * ji11 * m + ji11 * ji11 * n;
    let (k1, k2, angle) = symmetric_eigen_2x2(b00, b01, b11);
    let t1 = e1 * angle.cos() + e2 * angle.sin();
    let t2 = normal.cross(t1);
    let kscale = k1.abs().max(k2.abs());
    let class = classify(k1 * k2, kscale * kscale);
    Ok(LocalGeometry {
        point: d.s,
        normal,
        first: [e, f, g],
        second: [l, m, n],
        gauss,
        mean,
        k1,
        k2,
        t1,
        t2,
        class,
    })
}

/// Class of a point with Gaussian curvature `k`, where `k_scale` ≥ 0 is the size of K that
/// counts as "curved" (per point: κ_max²; across a surface: max |K|).
pub fn classify(k: f64, k_scale: f64) -> CurvatureClass {
    if k.abs() <= PARABOLIC_REL_TOL * k_scale || k == 0.0 {
        CurvatureClass::Parabolic
    } else if k > 0.0 {
        CurvatureClass::Elliptic
    } else {
        CurvatureClass::Hyperbolic
    }
}

/// Eigenvalues λ1 ≥ λ2 of [[a, b], [b, c]] and the angle θ of λ1's eigenvector (cos θ, sin θ).
fn symmetric_eigen_2x2(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    let half_diff = 0.5 * (a - c);
    let radius = half_diff.hypot(b);
    let mid = 0.5 * (a + c);
    let angle = 0.5 * b.atan2(half_diff) + 0.0;
    (mid + radius, mid - radius, angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(suu: DVec3) -> Derivatives {
        Derivatives {
            s: DVec3::ZERO,
            su: DVec3::X,
            sv: DVec3::Y,
            suu,
            suv: DVec3::ZERO,
            svv: DVec3::ZERO,
        }
    }

    #[test]
    fn non_finite_derivatives_are_rejected_not_classified() {
        assert!(local_geometry(&flat(DVec3::new(0.0, 0.0, f64::NAN)), false).is_err());
    }

    #[test]
    fn parallel_or_vanishing_tangents_have_no_normal() {
        let mut d = flat(DVec3::ZERO);
        d.sv = DVec3::X * 3.0;
        assert!(local_geometry(&d, false).is_err());
        d.sv = DVec3::Y * 1e-17;
        assert!(local_geometry(&d, false).is_err());
    }

    #[test]
    fn skewed_parametrisation_gives_the_same_curvatures() {
        // z = ½(x² + 3y²) at the origin in the skewed parameters x = u + v, y = v:
        // S_u = (1, 0, 0), S_v = (1, 1, 0), S_uu = (0,0,1), S_uv = (0,0,1), S_vv = (0,0,4).
        let d = Derivatives {
            s: DVec3::ZERO,
            su: DVec3::X,
            sv: DVec3::new(1.0, 1.0, 0.0),
            suu: DVec3::Z,
            suv: DVec3::Z,
            svv: DVec3::Z * 4.0,
        };
        let g = local_geometry(&d, false).unwrap();
        assert!((g.k1 - 3.0).abs() < 1e-12 && (g.k2 - 1.0).abs() < 1e-12);
        assert!((g.t1.abs() - DVec3::Y).length() < 1e-12);
        assert!((g.gauss - 3.0).abs() < 1e-12 && (g.mean - 2.0).abs() < 1e-12);
    }

    #[test]
    fn classify_against_a_scale() {
        assert_eq!(classify(1e-9, 1.0), CurvatureClass::Parabolic);
        assert_eq!(classify(1e-3, 1.0), CurvatureClass::Elliptic);
        assert_eq!(classify(-1e-3, 1.0), CurvatureClass::Hyperbolic);
        assert_eq!(classify(0.0, 0.0), CurvatureClass::Parabolic);
    }
}
