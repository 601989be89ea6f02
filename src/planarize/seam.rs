//! Surfaces that close on themselves across the uv domain (a full turn of longitude, a whole
//! torus tube): the seam joins, with no cut.
//!
//! The uv triangulation is planar, so a seam would be two borders. Instead the seeds within a
//! margin of each seam side are copied across it, shifted by the period (ghosts, with the very
//! same geometry): the neighbours, the flips and the panels are built on the extended set as
//! on any shell, and then only the real seeds' panels are kept, every ghost's plane named as its
//! seed's. A panel across the seam thus meets its neighbour in the same symbolic vertices as
//! anywhere else.

use super::mesh::{PlaneRef, SeedPoint};
use super::tpi::{Corner, Ctx, VKey};
use crate::surface::{Surface, UvDomain};
use glam::DVec2;

/// Two points closer than this fraction of the surface's size are one point: the surface is
/// periodic across the domain when its two sides (and a curve a tenth of the period past
/// each) coincide within it. Far below any seam a surface is drawn with, far above rounding.
pub const SEAM_REL: f64 = 1e-9;

/// Samples along each side for the periodicity test.
const SEAM_SAMPLES: usize = 9;

/// The margin copied across a seam, in uv cells of the seeds (the square root of the domain's
/// area per seed): four rings of neighbours, so the triangulation next to the seam sees the
/// same neighbourhood on both sides.
const MARGIN_CELLS: f64 = 4.0;

/// The period of the domain in u and in v, where the surface closes on itself across it.
pub(crate) fn periods(surface: &dyn Surface, domain: &UvDomain) -> [Option<f64>; 2] {
    let (u0, u1, v0, v1) = (domain.u[0], domain.u[1], domain.v[0], domain.v[1]);
    let at = |u: f64, v: f64| surface.eval_first(u, v).s;
    let tol = SEAM_REL * super::boundary::surface_extent(surface, domain);
    let closes = |side: &dyn Fn(f64, f64) -> [glam::DVec3; 2]| {
        (0..SEAM_SAMPLES).all(|k| {
            let t = k as f64 / (SEAM_SAMPLES - 1) as f64;
            [0.0, 0.1].iter().all(|&past| {
                let [a, b] = side(t, past);
                a.is_finite() && b.is_finite() && (a - b).length() <= tol
            })
        })
    };
    let pu = u1 - u0;
    let pv = v1 - v0;
    let in_u = closes(&|t, past| {
        let v = v0 + (v1 - v0) * t;
        [at(u0 + past * pu, v), at(u1 + past * pu, v)]
    });
    let in_v = closes(&|t, past| {
        let u = u0 + (u1 - u0) * t;
        [at(u, v0 + past * pv), at(u, v1 + past * pv)]
    });
    [in_u.then_some(pu), in_v.then_some(pv)]
}

/// The seeds with their ghosts appended, each ghost's real seed index, and the domain grown by
/// the margin on each periodic axis.
pub(crate) fn with_ghosts(
    seeds: &[SeedPoint],
    domain: &UvDomain,
    periods: [Option<f64>; 2],
) -> (Vec<SeedPoint>, Vec<usize>, UvDomain) {
    let cell = (domain.width() * domain.height() / seeds.len().max(1) as f64).sqrt();
    let margin = |p: Option<f64>| p.map(|p| (MARGIN_CELLS * cell).min(0.5 * p)).unwrap_or(0.0);
    let (mu, mv) = (margin(periods[0]), margin(periods[1]));
    let shifts = |p: Option<f64>| match p {
        Some(p) => vec![0.0, p, -p],
        None => vec![0.0],
    };
    let mut all = seeds.to_vec();
    let mut real_of: Vec<usize> = (0..seeds.len()).collect();
    let grown = UvDomain {
        u: [domain.u[0] - mu, domain.u[1] + mu],
        v: [domain.v[0] - mv, domain.v[1] + mv],
    };
    for du in shifts(periods[0]) {
        for dv in shifts(periods[1]) {
            if du == 0.0 && dv == 0.0 {
                continue;
            }
            for (i, s) in seeds.iter().enumerate() {
                let uv = s.uv + DVec2::new(du, dv);
                if grown.contains(uv.x, uv.y) {
                    all.push(SeedPoint { uv, ..*s });
                    real_of.push(i);
                }
            }
        }
    }
    (all, real_of, grown)
}

/// The polygons of the `real` seeds (the first ones), every ghost's plane renamed as its
/// seed's (`real_of`): in the keys (re-solved from the renamed planes, so the bits are the
/// same as the neighbour's across the seam) and in the sides.
pub(crate) fn real_polygons(
    ctx: &Ctx,
    polys: Vec<Vec<Corner>>,
    real_of: &[usize],
    real: usize,
) -> Vec<Vec<Corner>> {
    let rename = |r: PlaneRef| match r {
        PlaneRef::Panel(g) => PlaneRef::Panel(real_of[g]),
        cut => cut,
    };
    let plane_cuts = ctx.cuts.len();
    polys
        .into_iter()
        .take(real)
        .map(|poly| {
            poly.into_iter()
                .map(|mut c| {
                    c.side = c.side.map(rename);
                    match c.key.unpack() {
                        VKey::Planes(refs) => {
                            let mut refs = refs.map(rename);
                            refs.sort_unstable();
                            let solvable = refs
                                .iter()
                                .all(|r| !matches!(r, PlaneRef::Cut(x) if *x >= plane_cuts));
                            if solvable {
                                let (point, flags) = ctx.solve(refs);
                                c.point = point;
                                c.flags = flags;
                            }
                            c.key = VKey::Planes(refs).packed();
                        }
                        VKey::Own(i, refs) => {
                            let mut refs = refs.map(rename);
                            refs.sort_unstable();
                            c.key = VKey::Own(real_of[i], refs).packed();
                        }
                        _ => {}
                    }
                    c
                })
                .collect()
        })
        .collect()
}
