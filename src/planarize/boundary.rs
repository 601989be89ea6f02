//! Boundary cuts (DESIGN §4 "Boundary"): per side of the uv domain (or of the ornament region)
//! one plane, oriented so the surface's interior is inside (`signed_distance ≤ 0`), or a border
//! that the panels' own cut planes follow ([`super::border`]).
//!
//! The clipping itself is symbolic and lives with the panels in [`super::tpi`]; this module
//! only decides the planes.

use super::border::{Border, BorderCurve, BorderCut};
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

/// A side whose boundary curve lies within this fraction of the surface's extent of its
/// least-squares plane is planar: `kind = "auto"` closes it with that plane (`fit`), any other
/// with cut planes that follow it (`normal`). 1e-6 is 0.01 mm on a 10 m shell, below any saw's
/// tolerance, so a planar side's fit plane follows its border as closely as the shop can tell,
/// while a border that bends out of its plane by more than that is followed exactly.
pub const PLANAR_SIDE_REL: f64 = 1e-6;

/// |cos| between a cut plane's normal and the surface's inward direction at the middle of its
/// side below which that direction cannot tell the plane's inside (the surface runs along the
/// plane there): the reference point decides instead.
pub const INWARD_COS: f64 = 1e-9;

/// How the shell's border is closed: the planes of the sides closed by one plane (their
/// [`PlaneRef::Cut`](super::mesh::PlaneRef) indices), and every border with its curve, the
/// one-plane borders first.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Boundary {
    /// The one-plane cuts, normal pointing out of the shell.
    pub planes: Vec<CutPlane>,
    /// Every border: the one-plane ones first, then those that follow the surface.
    pub borders: Vec<Border>,
}

/// One side to close: its name, the uv samples along it, its curve (as a polyline) and the
/// uv direction into the shell at its middle.
struct SideCurve {
    side: Side,
    samples: Vec<DVec2>,
    polyline: Vec<DVec2>,
    closed: bool,
    outward_left: bool,
    middle: (DVec2, DVec2),
}

/// The cuts of a domain (and optional region border), with what was found on the way.
pub(crate) fn build_cuts(
    surface: &dyn Surface,
    domain: &UvDomain,
    flip: bool,
    region_border: Option<&[DVec2]>,
    specs: &[CutSpec],
    seed_centroid: DVec3,
    joined: [bool; 2],
) -> Result<(Boundary, Vec<Diagnostic>), PlanarizeError> {
    let mut diags = Vec::new();
    let extent = surface_extent(surface, domain);
    let (mut sides, reference_uv) = side_curves(domain, region_border);
    for (axis, pair) in [(0, "u0 and u1"), (1, "v0 and v1")] {
        if joined[axis] {
            diags.push(Diagnostic::new(
                Level::Info,
                "seam-joined",
                format!(
                    "the surface closes on itself across sides {pair}: the seam joins, with no cut"
                ),
            ));
        }
    }
    sides.retain(|c| match c.side {
        Side::U0 | Side::U1 => !joined[0],
        Side::V0 | Side::V1 => !joined[1],
        Side::Region => true,
    });
    let reference = surface.eval(reference_uv.x, reference_uv.y).s;
    let mut planes = Vec::new();
    let mut borders_out = Vec::new();
    for curve in sides {
        let side = curve.side;
        let spec = specs.iter().find(|c| c.side == side);
        let uvs = &curve.samples;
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
        let fitted = || {
            let normals: Vec<DVec3> = uvs
                .iter()
                .filter_map(|p| surface.geometry(p.x, p.y, flip).ok())
                .map(|g| g.normal)
                .collect();
            fit_plane(&pts, &normals).ok_or_else(|| PlanarizeError::BadCut {
                side: side.name().into(),
                reason: "the boundary curve gives no plane (not finite)".into(),
            })
        };
        let plane = match kind {
            CutKind::Auto => {
                let plane = fitted()?;
                let off = pts
                    .iter()
                    .map(|p| plane.signed_distance(*p).abs())
                    .fold(0.0_f64, f64::max);
                (off <= PLANAR_SIDE_REL * extent).then_some(plane)
            }
            CutKind::Fit => Some(fitted()?),
            CutKind::Normal => None,
            CutKind::Ground => {
                let z = spec
                    .and_then(|s| s.z)
                    .unwrap_or_else(|| pts.iter().map(|p| p.z).fold(f64::INFINITY, f64::min));
                Some(Plane::through(DVec3::new(0.0, 0.0, z), DVec3::Z))
            }
            CutKind::Plane => Some(given_plane(side, spec)?),
        };
        let border_curve = BorderCurve::new(
            surface,
            curve.polyline.clone(),
            curve.closed,
            curve.outward_left,
        );
        let Some(plane) = plane else {
            borders_out.push(Border {
                side,
                curve: border_curve,
                cut: BorderCut::Normal,
            });
            continue;
        };
        let plane = outward(
            surface,
            plane,
            &curve,
            [reference, seed_centroid],
            extent,
            &mut diags,
        );
        let cut = BorderCut::Plane(planes.len());
        planes.push(CutPlane {
            side: side.name().to_string(),
            plane,
        });
        borders_out.insert(
            planes.len() - 1,
            Border {
                side,
                curve: border_curve,
                cut,
            },
        );
    }
    Ok((
        Boundary {
            planes,
            borders: borders_out,
        },
        diags,
    ))
}

/// The sides to close (domain sides the region touches, and the region's own border) and the
/// uv of the reference point that tells a cut's inside where the surface cannot.
fn side_curves(domain: &UvDomain, region_border: Option<&[DVec2]>) -> (Vec<SideCurve>, DVec2) {
    let (u0, u1, v0, v1) = (domain.u[0], domain.u[1], domain.v[0], domain.v[1]);
    let corner = [
        DVec2::new(u0, v0),
        DVec2::new(u1, v0),
        DVec2::new(u1, v1),
        DVec2::new(u0, v1),
    ];
    // Each side runs from one corner to another; the outside is to the left of u0 (running
    // up in v) and v1 (running up in u), to the right of u1 and v0.
    let ends = |s: Side| match s {
        Side::U0 => (corner[0], corner[3], true, DVec2::X),
        Side::U1 => (corner[1], corner[2], false, -DVec2::X),
        Side::V0 => (corner[0], corner[1], false, DVec2::Y),
        Side::V1 => (corner[3], corner[2], true, -DVec2::Y),
        Side::Region => unreachable!("the region is not a domain side"),
    };
    let n = SIDE_SAMPLES;
    let domain_side = |s: Side| {
        let (a, b, outward_left, inward) = ends(s);
        SideCurve {
            side: s,
            samples: (0..n)
                .map(|k| a.lerp(b, k as f64 / (n - 1) as f64))
                .collect(),
            polyline: vec![a, b],
            closed: false,
            outward_left,
            middle: (a.lerp(b, 0.5), inward),
        }
    };
    let domain_sides = [Side::U0, Side::U1, Side::V0, Side::V1];
    let mut reference_uv = DVec2::new(0.5 * (u0 + u1), 0.5 * (v0 + v1));
    let Some(border) = region_border else {
        return (domain_sides.map(domain_side).into(), reference_uv);
    };
    let size = domain.width().max(domain.height());
    let tol = REGION_TOUCH_REL * size;
    let on = |p: DVec2, s: Side| match s {
        Side::U0 => (p.x - u0).abs() <= tol,
        Side::U1 => (p.x - u1).abs() <= tol,
        Side::V0 => (p.y - v0).abs() <= tol,
        Side::V1 => (p.y - v1).abs() <= tol,
        Side::Region => false,
    };
    let off_sides = |p: DVec2| !domain_sides.iter().any(|&s| on(p, s));
    let mut sides: Vec<SideCurve> = domain_sides
        .into_iter()
        .filter(|&s| border.iter().any(|&p| on(p, s)))
        .map(domain_side)
        .collect();
    let dense = densify(border);
    let inner: Vec<DVec2> = dense.iter().copied().filter(|&p| off_sides(p)).collect();
    if inner.len() >= 3 {
        let outward_left = crate::geom::signed_area(border) < 0.0;
        let closed = border.iter().all(|&p| off_sides(p));
        // The curve: the whole border when it touches no side, else its longest run off the
        // sides (from the first point after a touching one).
        let polyline = match (closed, longest_run(&dense, off_sides)) {
            (true, _) => border.to_vec(),
            (false, run) if run.len() >= 2 => run,
            // The border only grazes the inside between touches: its inner points in order.
            (false, _) => inner.clone(),
        };
        let mid = inner.len() / 2;
        let along = inner[(mid + 1) % inner.len()] - inner[mid];
        let inward = if outward_left {
            -along.perp()
        } else {
            along.perp()
        };
        let middle = (inner[mid], inward);
        sides.push(SideCurve {
            side: Side::Region,
            samples: inner,
            polyline,
            closed,
            outward_left,
            middle,
        });
    }
    if !border.is_empty() {
        reference_uv = border.iter().copied().sum::<DVec2>() / border.len() as f64;
    }
    (sides, reference_uv)
}

/// The longest cyclic run of consecutive points of `ring` that `keep` holds.
fn longest_run(ring: &[DVec2], keep: impl Fn(DVec2) -> bool) -> Vec<DVec2> {
    let n = ring.len();
    let Some(start) = (0..n).find(|&k| !keep(ring[k])) else {
        return ring.to_vec();
    };
    let mut best: Vec<DVec2> = Vec::new();
    let mut run = Vec::new();
    for k in 1..=n {
        let p = ring[(start + k) % n];
        if keep(p) {
            run.push(p);
        } else {
            if run.len() > best.len() {
                best = std::mem::take(&mut run);
            }
            run.clear();
        }
    }
    best
}

/// The plane of `kind = "plane"`: its point and normal, checked.
fn given_plane(side: Side, spec: Option<&CutSpec>) -> Result<Plane, PlanarizeError> {
    let (Some(p), Some(nrm)) = (spec.and_then(|s| s.point), spec.and_then(|s| s.normal)) else {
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
    Ok(Plane::through(DVec3::from(p), nrm.normalize()))
}

/// The plane with its normal pointing out of the shell: away from the surface's inward
/// direction at the middle of its side, or, where the surface runs along the plane there, away
/// from the first reference point (then the second) not on it.
fn outward(
    surface: &dyn Surface,
    plane: Plane,
    curve: &SideCurve,
    references: [DVec3; 2],
    extent: f64,
    diags: &mut Vec<Diagnostic>,
) -> Plane {
    let (at, inward) = curve.middle;
    let d = surface.eval_first(at.x, at.y);
    let into = (d.su * inward.x + d.sv * inward.y).normalize_or_zero();
    let mut towards = plane.normal.dot(into);
    if !(towards.abs() > INWARD_COS) {
        towards = references
            .iter()
            .map(|&r| plane.signed_distance(r))
            .find(|d| d.abs() > INSIDE_REF_REL * extent)
            .unwrap_or(0.0);
        if towards == 0.0 {
            diags.push(Diagnostic::new(
                Level::Warning,
                "cut-inside-unclear",
                format!(
                    "cut plane of side {} passes through the surface's centre: its inside is a guess",
                    curve.side.name()
                ),
            ));
        }
    }
    if towards > 0.0 {
        Plane {
            normal: -plane.normal,
            offset: -plane.offset,
        }
    } else {
        plane
    }
}

/// The surface's size: the diagonal of the bounding box of a coarse sample grid.
pub(crate) fn surface_extent(surface: &dyn Surface, domain: &UvDomain) -> f64 {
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
