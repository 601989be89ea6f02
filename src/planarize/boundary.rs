//! Boundary cut planes (DESIGN §4 "Boundary"): one plane per side of the uv domain (or of the
//! ornament region), oriented so the surface's interior is inside (`signed_distance ≤ 0`).
//!
//! The clipping itself is symbolic and lives with the panels in [`super::tpi`]; this module
//! only decides the planes.

use super::error::PlanarizeError;
use super::mesh::CutPlane;
use super::{CutKind, CutSpec, Side};
use crate::diagnostics::{Diagnostic, Level};
use crate::geom::Plane;
use crate::surface::{Surface, UvDomain};
use glam::{DMat3, DVec2, DVec3};

/// Samples along each side's boundary curve for the `fit` plane. 129 points resolve a border
/// arc far below any fabrication tolerance while costing nothing next to the panels.
pub const SIDE_SAMPLES: usize = 129;

/// A side whose sampled curve spans less than this fraction of the surface's extent has
/// collapsed to a point (a pole) and gets no cut.
pub const COLLAPSED_SIDE_REL: f64 = 1e-9;

/// A boundary curve whose second principal variance is below this fraction of its first is a
/// straight line (to about √1e-12 = 1e-6 of its length): its least-squares plane is undefined,
/// so the cut is the plane through the line containing the mean surface normal (a hypar side).
pub const STRAIGHT_SIDE_REL: f64 = 1e-12;

/// A reference point closer to a cut plane than this fraction of the extent cannot tell the
/// inside: the seeds' centroid is used instead.
pub const INSIDE_REF_REL: f64 = 1e-9;

/// uv distance (relative to the domain size) within which the region border touches a side.
pub const REGION_TOUCH_REL: f64 = 1e-9;

/// The cut planes of a domain (and optional region border), with what was found on the way.
pub fn build_cuts(
    surface: &dyn Surface,
    domain: &UvDomain,
    flip: bool,
    region_border: Option<&[DVec2]>,
    specs: &[CutSpec],
    seed_centroid: DVec3,
) -> Result<(Vec<CutPlane>, Vec<Diagnostic>), PlanarizeError> {
    let mut diags = Vec::new();
    let (u0, u1, v0, v1) = (domain.u[0], domain.u[1], domain.v[0], domain.v[1]);
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    let side_uv = |side: Side, t: f64| match side {
        Side::U0 => DVec2::new(u0, lerp(v0, v1, t)),
        Side::U1 => DVec2::new(u1, lerp(v0, v1, t)),
        Side::V0 => DVec2::new(lerp(u0, u1, t), v0),
        Side::V1 => DVec2::new(lerp(u0, u1, t), v1),
        Side::Region => DVec2::ZERO,
    };
    let extent = surface_extent(surface, domain);
    let size = domain.width().max(domain.height());
    let mut sides: Vec<(Side, Vec<DVec2>)> = Vec::new();
    let mut reference_uv = DVec2::new(0.5 * (u0 + u1), 0.5 * (v0 + v1));
    let n = SIDE_SAMPLES;
    let line = |s: Side| -> Vec<DVec2> {
        (0..n)
            .map(|k| side_uv(s, k as f64 / (n - 1) as f64))
            .collect()
    };
    match region_border {
        None => {
            for s in [Side::U0, Side::U1, Side::V0, Side::V1] {
                sides.push((s, line(s)));
            }
        }
        Some(border) => {
            let tol = REGION_TOUCH_REL * size;
            let on = |p: DVec2, s: Side| match s {
                Side::U0 => (p.x - u0).abs() <= tol,
                Side::U1 => (p.x - u1).abs() <= tol,
                Side::V0 => (p.y - v0).abs() <= tol,
                Side::V1 => (p.y - v1).abs() <= tol,
                Side::Region => false,
            };
            let domain_sides = [Side::U0, Side::U1, Side::V0, Side::V1];
            for s in domain_sides {
                if border.iter().any(|&p| on(p, s)) {
                    sides.push((s, line(s)));
                }
            }
            let inner: Vec<DVec2> = densify(border)
                .into_iter()
                .filter(|&p| !domain_sides.iter().any(|&s| on(p, s)))
                .collect();
            if inner.len() >= 3 {
                sides.push((Side::Region, inner));
            }
            if !border.is_empty() {
                reference_uv = border.iter().copied().sum::<DVec2>() / border.len() as f64;
            }
        }
    }
    let reference = surface.eval(reference_uv.x, reference_uv.y).s;
    let mut cuts = Vec::new();
    for (side, uvs) in sides {
        let spec = specs.iter().find(|c| c.side == side);
        let pts: Vec<DVec3> = uvs.iter().map(|p| surface.eval(p.x, p.y).s).collect();
        let span = pts
            .iter()
            .map(|p| (*p - pts[0]).length())
            .fold(0.0_f64, f64::max);
        if !(span > COLLAPSED_SIDE_REL * extent) {
            diags.push(Diagnostic::new(
                Level::Info,
                "collapsed-side",
                format!(
                    "side {} collapses to a point (a pole): it gets no cut plane",
                    side.name()
                ),
            ));
            continue;
        }
        let kind = spec.map(|s| s.kind).unwrap_or_default();
        let plane = match kind {
            CutKind::Fit => {
                let normals: Vec<DVec3> = uvs
                    .iter()
                    .filter_map(|p| surface.geometry(p.x, p.y, flip).ok())
                    .map(|g| g.normal)
                    .collect();
                fit_plane(&pts, &normals).ok_or_else(|| PlanarizeError::BadCut {
                    side: side.name().into(),
                    reason: "the boundary curve gives no plane (not finite)".into(),
                })?
            }
            CutKind::Ground => {
                let z = spec
                    .and_then(|s| s.z)
                    .unwrap_or_else(|| pts.iter().map(|p| p.z).fold(f64::INFINITY, f64::min));
                Plane::through(DVec3::new(0.0, 0.0, z), DVec3::Z)
            }
            CutKind::Plane => {
                let (Some(p), Some(nrm)) =
                    (spec.and_then(|s| s.point), spec.and_then(|s| s.normal))
                else {
                    return Err(PlanarizeError::BadCut {
                        side: side.name().into(),
                        reason: "kind = \"plane\" needs point and normal".into(),
                    });
                };
                let nrm = DVec3::from(nrm);
                if !(nrm.length() > 0.0) || !nrm.is_finite() {
                    return Err(PlanarizeError::BadCut {
                        side: side.name().into(),
                        reason: format!("normal {nrm:?} is not a finite non-zero vector"),
                    });
                }
                Plane::through(DVec3::from(p), nrm.normalize())
            }
        };
        let mut d = plane.signed_distance(reference);
        if d.abs() <= INSIDE_REF_REL * extent {
            d = plane.signed_distance(seed_centroid);
        }
        if d.abs() <= INSIDE_REF_REL * extent {
            diags.push(Diagnostic::new(
                Level::Warning,
                "cut-inside-unclear",
                format!(
                    "cut plane of side {} passes through the surface's centre: its inside is a guess",
                    side.name()
                ),
            ));
        }
        let plane = if d > 0.0 {
            Plane {
                normal: -plane.normal,
                offset: -plane.offset,
            }
        } else {
            plane
        };
        cuts.push(CutPlane {
            side: side.name().to_string(),
            plane,
        });
    }
    Ok((cuts, diags))
}

/// The surface's size: the diagonal of the bounding box of a coarse sample grid.
fn surface_extent(surface: &dyn Surface, domain: &UvDomain) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for a in 0..=8 {
        for b in 0..=8 {
            let u = domain.u[0] + domain.width() * a as f64 / 8.0;
            let v = domain.v[0] + domain.height() * b as f64 / 8.0;
            let p = surface.eval(u, v).s;
            if p.is_finite() {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
    }
    (hi - lo).length().max(f64::MIN_POSITIVE)
}

/// Inserts points along each segment of a closed polyline so a sparse polygon region still
/// gives its plane fit enough samples.
fn densify(border: &[DVec2]) -> Vec<DVec2> {
    let n = border.len();
    if n == 0 {
        return Vec::new();
    }
    let per = (SIDE_SAMPLES / n).max(1);
    let mut out = Vec::with_capacity(n * per);
    for i in 0..n {
        let (a, b) = (border[i], border[(i + 1) % n]);
        for k in 0..per {
            out.push(a.lerp(b, k as f64 / per as f64));
        }
    }
    out
}

/// Least-squares plane of points (smallest principal axis of their covariance). A straight
/// curve gets the plane through its line containing the mean of `normals`.
pub fn fit_plane(pts: &[DVec3], normals: &[DVec3]) -> Option<Plane> {
    if pts.is_empty() {
        return None;
    }
    let c = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
    let mut m = DMat3::ZERO;
    for p in pts {
        let d = *p - c;
        m += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    let (vals, vecs) = symmetric_eigen_3x3(m);
    // vals ascending.
    let normal = if vals[1] <= STRAIGHT_SIDE_REL * vals[2] {
        let mean_n = normals.iter().copied().sum::<DVec3>();
        let dir = vecs[2];
        let n = dir.cross(mean_n);
        if n.length() > 0.0 && n.is_finite() {
            n.normalize()
        } else {
            vecs[0]
        }
    } else {
        vecs[0]
    };
    if !normal.is_finite() || !c.is_finite() {
        return None;
    }
    Some(Plane::through(c, normal))
}

/// Eigenvalues (ascending) and unit eigenvectors of a symmetric 3×3 matrix, by cyclic Jacobi
/// rotations (converges quadratically; 50 sweeps is far beyond what f64 needs).
#[allow(clippy::needless_range_loop)]
fn symmetric_eigen_3x3(m: DMat3) -> ([f64; 3], [DVec3; 3]) {
    let mut a = [[0.0; 3]; 3];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = m.col(j)[i];
        }
    }
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= f64::EPSILON * 1e-3 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let vals = idx.map(|i| a[i][i]);
    let vecs = idx.map(|i| DVec3::new(v[0][i], v[1][i], v[2][i]).normalize());
    (vals, vecs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_of_a_circle_is_its_plane() {
        let pts: Vec<DVec3> = (0..50)
            .map(|k| {
                let a = k as f64 * 0.1;
                DVec3::new(a.cos(), a.sin(), 2.0)
            })
            .collect();
        let p = fit_plane(&pts, &[]).unwrap();
        assert!((p.normal.z.abs() - 1.0).abs() < 1e-12);
        assert!((p.offset.abs() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn straight_side_contains_the_mean_normal() {
        // Hypar side x = 1 of z = x·y: the line (1, y, y); normals ∝ (−y, −1, 1).
        let pts: Vec<DVec3> = (0..11)
            .map(|k| {
                let y = -1.0 + 0.2 * k as f64;
                DVec3::new(1.0, y, y)
            })
            .collect();
        let normals: Vec<DVec3> = pts
            .iter()
            .map(|p| DVec3::new(-p.y, -1.0, 1.0).normalize())
            .collect();
        let p = fit_plane(&pts, &normals).unwrap();
        for q in &pts {
            assert!(p.signed_distance(*q).abs() < 1e-12);
        }
        let mean: DVec3 = normals.iter().copied().sum();
        assert!(p.normal.dot(mean).abs() < 1e-12);
    }
}
