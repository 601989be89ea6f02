//! The |II| metric of the `curvature` strategy.
//!
//! Per seed, |II| is the second fundamental form with its principal curvatures replaced by
//! their clamped absolute values: eigenvalue λ_big = max(|κ|) along the principal direction of
//! larger |κ| and λ_small = max(min(|κ|), clamp·λ_big) across it, isotropic (λ_big = λ_small)
//! at flat points. It is held as a symmetric 2×2 form on uv displacements, the pull-back
//!
//! ```text
//! |II|_uv = α·II + β·I,   α = (f1 − f2)/(κ1 − κ2),   β = (f2·κ1 − f1·κ2)/(κ1 − κ2)
//! ```
//!
//! (f = the clamped |κ|), which is exact: the shape operator S = I⁻¹II has eigenvalues κ1, κ2
//! and |S| = αS + β·Id. Working in uv keeps the test exact where it matters most: on
//! z = ½(a x² + b y²) with uv = (x, y), II_uv = diag(a, b)/W at every point (W = √(1+|∇z|²)),
//! so the quad metric is proportional to diag(a, b) everywhere and the flips reach the Delaunay
//! triangulation of (√a x, √b y), the true TPI neighbours (DESIGN §4). Projecting the 3D
//! points into a tangent plane instead would mix the surface's height into the plane by the
//! plane's tilt and miss that answer on steep parts.
//!
//! The quad test averages the four seeds' forms, maps the uv displacements from the quad's
//! centroid by a square root R (RᵀR = M, upper triangular: orientation preserving) and runs the
//! exact in-circle test there.

use super::flips::{delaunay_decision, Decision};
use super::halfedge::Quad;
use crate::planarize::SeedPoint;
use glam::DVec2;
use rayon::prelude::*;

/// Below this fraction of the surface's largest |κ| a seed counts as flat: its metric is the
/// first fundamental form scaled to this floor (isotropic on the tangent plane). 1e-3 of the
/// largest curvature is far below any curvature that changes the neighbours (a radius 1000
/// times the smallest) and keeps the metric positive definite where II vanishes.
pub(super) const FLAT_CURVATURE_REL: f64 = 1e-3;

/// Relative gap |κ1 − κ2| / λ_big below which a seed counts as umbilic (|II| = λ·I): the
/// divided difference α would be noise there.
const UMBILIC_REL: f64 = 1e-12;

/// The quad-averaged form counts as singular when its determinant over a is below this
/// fraction of its trace: opposite saddles cancelling leave no shape information, and the
/// in-circle test in a collapsed metric would be noise.
const SINGULAR_FORM_REL: f64 = 1e-12;

/// A symmetric 2×2 form [m00, m01, m11] on uv displacements.
pub(super) type Form = [f64; 3];

/// The clamped |II| form of every seed (in parallel).
pub(super) fn seed_metrics(seeds: &[SeedPoint], clamp: f64) -> Vec<Form> {
    let kmax = seeds
        .iter()
        .map(|s| s.geo.k1.abs().max(s.geo.k2.abs()))
        .filter(|k| k.is_finite())
        .fold(0.0, f64::max);
    // On a plane every seed is isotropic; any positive scale does.
    let floor = if kmax > 0.0 {
        FLAT_CURVATURE_REL * kmax
    } else {
        1.0
    };
    seeds
        .par_iter()
        .map(|s| seed_metric(s, clamp, floor))
        .collect()
}

fn seed_metric(s: &SeedPoint, clamp: f64, floor: f64) -> Form {
    let g = &s.geo;
    let (k1, k2) = (g.k1, g.k2);
    let [e, f, gg] = g.first;
    let [l, m, n] = g.second;
    if !(k1.is_finite() && k2.is_finite()) {
        return [floor * e, floor * f, floor * gg];
    }
    let big = k1.abs().max(k2.abs()).max(floor);
    let small = k1.abs().min(k2.abs()).max(clamp * big).max(floor);
    let (f1, f2) = if k1.abs() >= k2.abs() {
        (big, small)
    } else {
        (small, big)
    };
    let gap = k1 - k2;
    if gap.abs() <= UMBILIC_REL * big {
        let lam = 0.5 * (f1 + f2);
        return [lam * e, lam * f, lam * gg];
    }
    let alpha = (f1 - f2) / gap;
    let beta = (f2 * k1 - f1 * k2) / gap;
    [
        alpha * l + beta * e,
        alpha * m + beta * f,
        alpha * n + beta * gg,
    ]
}

/// Upper-triangular R with RᵀR = M, as the map x ↦ R x; `None` unless M is positive definite.
#[inline]
pub(super) fn sqrt_map(m: Form) -> Option<impl Fn(DVec2) -> DVec2> {
    let [a, b, c] = m;
    if a.is_nan() || a <= 0.0 {
        return None;
    }
    let ra = a.sqrt();
    let rb = b / ra;
    let rc2 = c - rb * rb;
    if rc2.is_nan() || rc2 <= SINGULAR_FORM_REL * (a + c) {
        return None;
    }
    let rc = rc2.sqrt();
    Some(move |x: DVec2| DVec2::new(ra * x.x + rb * x.y, rc * x.y))
}

/// The averaged form of the quad's four seeds.
#[inline]
pub(super) fn quad_form(metrics: &[Form], q: Quad) -> Form {
    let mut m = [0.0; 3];
    for i in [q.a, q.b, q.c, q.d] {
        for k in 0..3 {
            m[k] += 0.25 * metrics[i][k];
        }
    }
    m
}

/// `curvature`: the in-circle test in the quad-averaged |II| metric.
pub(super) fn metric_incircle(seeds: &[SeedPoint], metrics: &[Form], q: Quad) -> Decision {
    let Some(r) = sqrt_map(quad_form(metrics, q)) else {
        return Decision::Degenerate;
    };
    let centroid = (seeds[q.a].uv + seeds[q.b].uv + seeds[q.c].uv + seeds[q.d].uv) * 0.25;
    let p = |i: usize| r(seeds[i].uv - centroid);
    delaunay_decision(p(q.a), p(q.b), p(q.c), p(q.d))
}
