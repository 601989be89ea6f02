//! Differential geometry from S and its derivatives: normal, fundamental forms, Gaussian and
//! mean curvature, principal curvatures and directions, and the point's class.

use super::Derivatives;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Relative tolerance of |S_u × S_v| against |S_u|·|S_v| below which the normal is undefined
/// (a pole, a cusp, a collapsed edge). 1e-12 is far above f64 noise yet far below any
/// parametrisation an architect would draw (an angle of 1e-12 rad between the tangents).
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

/// The normal is undefined: S_u × S_v vanishes (relative to |S_u|·|S_v|).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the surface normal vanishes at this point (|Su×Sv| / (|Su|·|Sv|) = {ratio:e})")]
pub struct DegenerateNormal {
    /// |S_u × S_v| / (|S_u|·|S_v|), 0 when a tangent itself vanishes.
    pub ratio: f64,
}

/// Local geometry from derivatives. See DESIGN §2 for the formulas.
pub fn local_geometry(d: &Derivatives, flip: bool) -> Result<LocalGeometry, DegenerateNormal> {
    let cross = d.su.cross(d.sv);
    let scale = d.su.length() * d.sv.length();
    let ratio = if scale > 0.0 && scale.is_finite() {
        cross.length() / scale
    } else {
        0.0
    };
    if !(ratio > DEGENERATE_NORMAL_REL_TOL) || !cross.is_finite() {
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
