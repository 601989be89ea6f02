//! The `exact` pass: flip edges between elliptic seeds whose dual TPI edge is folded.
//!
//! For the interior edge a → b with c on its left and d on its right (uv, counter-clockwise),
//! the dual edge runs from v_R = τa∩τb∩τd to v_L = τa∩τb∩τc along the line τa∩τb, and its
//! signed length is
//!
//! ```text
//! σ = (v_L − v_R) · o·unit(n_a × (P_b − P_a))
//! ```
//!
//! where o = ±1 makes uv-counter-clockwise agree with counter-clockwise seen from the normals
//! (o = +1 for normal = S_u × S_v). This is DESIGN's σ_j = (v_j − v_{j−1})·unit(n_P × (Q_j − P))
//! for P = a, Q_j = b: walking ccw around a, v_j is the vertex of the triangle after b (a, b, c)
//! and v_{j−1} that of the triangle before it (a, d, b). In a correct convex configuration the
//! face of a lies to the left of the direction a → b seen from the normal, so the vertex shared
//! with c is further along n_a × (P_b − P_a) than the one shared with d: σ > 0. σ < 0 means the
//! planes τc and τd cut τa∩τb in the wrong order: the edge a–b is not an edge of the polyhedron
//! ∩{tangent half-spaces}, and c–d is. Flipping every such edge (Lawson) reaches that
//! polyhedron's face structure on a convex surface.

use super::flips::{run_from, strictly_convex, Decision};
use super::halfedge::{Mesh, Quad};
use super::PhaseStats;
use crate::geom::{intersect_three_planes, REL_LENGTH_TOL};
use crate::planarize::SeedPoint;
use crate::surface::CurvatureClass;
use glam::DVec3;

/// Conditioning floor of a TPI vertex, relative: |det(n_a, n_b, n_c)| against
/// |n_a × n_b|·|n_a × n_c| (the sine of the angle between the two normal differences on the
/// Gauss sphere). Neighbouring normals differ by ~κh, so det itself is O((κh)²) and an absolute
/// floor would depend on the spacing; the ratio is scale-free. Below 1e-6 the three planes
/// share a line to within a micro-radian and the vertex position is noise: skip the test.
pub(super) const TPI_DET_REL_FLOOR: f64 = 1e-6;

/// A dual edge counts as folded when σ < −this·|P_b − P_a|: relative to the edge's length so a
/// cocircular (tie) quad, σ ≈ 0 up to rounding, is not flipped back and forth.
const FOLD_REL_TOL: f64 = REL_LENGTH_TOL;

/// Rounding noise of a TPI vertex in units of ε·|position|/(sine of the normals' spread)²: the
/// 3×3 solve has condition ~1/|n_a × n_b|·|n_a × n_c|, which grows as (κh)⁻² on fine seeds, so
/// σ of a tie can exceed [`FOLD_REL_TOL`] there. 64 ulps covers the solve's few dozen flops; a
/// real fold is orders of magnitude larger (a fraction of the spacing).
const TPI_NOISE_ULPS: f64 = 64.0;

/// The TPI vertex τa∩τb∩τc, or `None` when the three planes are ill-conditioned.
pub(super) fn tpi_vertex(seeds: &[SeedPoint], a: usize, b: usize, c: usize) -> Option<DVec3> {
    let (na, nb, nc) = (
        seeds[a].geo.normal,
        seeds[b].geo.normal,
        seeds[c].geo.normal,
    );
    let scale = na.cross(nb).length() * na.cross(nc).length();
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    let min_det = TPI_DET_REL_FLOOR * scale;
    let pa = seeds[a].tangent_plane();
    let pb = seeds[b].tangent_plane();
    let pc = seeds[c].tangent_plane();
    let anchor = (seeds[a].geo.point + seeds[b].geo.point + seeds[c].geo.point) / 3.0;
    let r = intersect_three_planes([&pa, &pb, &pc], min_det, anchor);
    (r.det >= min_det && r.point.is_finite()).then_some(r.point)
}

/// σ of the edge a → b with c on the left and d on the right (see the module doc), or `None`
/// when a vertex is ill-conditioned.
pub(super) fn signed_dual_length(seeds: &[SeedPoint], orient: f64, q: Quad) -> Option<f64> {
    let vl = tpi_vertex(seeds, q.a, q.b, q.c)?;
    let vr = tpi_vertex(seeds, q.a, q.b, q.d)?;
    let pa = seeds[q.a].geo.point;
    let dir = (seeds[q.a].geo.normal.cross(seeds[q.b].geo.point - pa) * orient).try_normalize()?;
    Some((vl - vr).dot(dir))
}

fn elliptic(s: &SeedPoint) -> bool {
    s.geo.class == CurvatureClass::Elliptic
}

/// Runs the folded-edge flips on every edge between elliptic seeds.
pub(super) fn run(
    mesh: &mut Mesh,
    seeds: &[SeedPoint],
    orient: f64,
    max_rounds: usize,
) -> PhaseStats {
    let start: Vec<([usize; 2], usize)> = mesh
        .interior_half_edges()
        .into_iter()
        .filter(|&([a, b], _)| elliptic(&seeds[a]) && elliptic(&seeds[b]))
        .collect();
    run_from(mesh, seeds, start, max_rounds, "folded", |q| {
        if !(elliptic(&seeds[q.a]) && elliptic(&seeds[q.b])) {
            return Decision::Keep;
        }
        let uv = |i: usize| seeds[i].uv;
        if !strictly_convex(uv(q.a), uv(q.b), uv(q.c), uv(q.d)) {
            return Decision::Keep;
        }
        let Some(sigma) = signed_dual_length(seeds, orient, q) else {
            return Decision::Degenerate;
        };
        let (pa, pb) = (seeds[q.a].geo.point, seeds[q.b].geo.point);
        let len = (pb - pa).length();
        let (na, nb) = (seeds[q.a].geo.normal, seeds[q.b].geo.normal);
        let spread = na.cross(nb).length()
            * na.cross(seeds[q.c].geo.normal)
                .length()
                .min(na.cross(seeds[q.d].geo.normal).length());
        let noise = TPI_NOISE_ULPS * f64::EPSILON * (pa.length() + len) / spread;
        if sigma < -(FOLD_REL_TOL * len).max(noise) {
            Decision::Flip
        } else {
            Decision::Keep
        }
    })
}

/// Whether the plane of seed `k` has `x` strictly on its outer (normal) side by more than
/// `tol`. Used by tests to check that no tangent plane cuts off a TPI vertex.
#[cfg(test)]
pub(super) fn above(seeds: &[SeedPoint], k: usize, x: DVec3, tol: f64) -> bool {
    let p = seeds[k].tangent_plane();
    p.signed_distance(x) > tol
}
