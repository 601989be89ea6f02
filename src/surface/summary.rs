//! A sampled overview of a surface patch for report.json: extent, curvature ranges and how
//! much of it is elliptic, hyperbolic or parabolic.

use super::diffgeo::{classify, CurvatureClass, LocalGeometry, PARABOLIC_REL_TOL};
use super::{Surface, UvDomain};
use glam::DVec3;
use serde::Serialize;

/// Closed range of a sampled quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Range {
    /// Smallest sample.
    pub min: f64,
    /// Largest sample.
    pub max: f64,
}

impl Range {
    fn of(values: impl Iterator<Item = f64>) -> Option<Range> {
        values.fold(None, |acc, x| match acc {
            None => Some(Range { min: x, max: x }),
            Some(r) => Some(Range {
                min: r.min.min(x),
                max: r.max.max(x),
            }),
        })
    }
}

/// The surface over its uv domain, sampled on a regular grid (edges included).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceSummary {
    /// Grid points sampled (samples_per_side²).
    pub samples: usize,
    /// Smallest corner of the sampled points' bounding box, mm.
    pub bbox_min: [f64; 3],
    /// Largest corner of the bounding box, mm.
    pub bbox_max: [f64; 3],
    /// Range of κ1, 1/mm (over samples with a normal; `None` when there are none).
    pub k1: Option<Range>,
    /// Range of κ2, 1/mm.
    pub k2: Option<Range>,
    /// Range of the Gaussian curvature K, 1/mm².
    pub gauss: Option<Range>,
    /// Range of the mean curvature H, 1/mm.
    pub mean: Option<Range>,
    /// Fraction of the samples with a normal that are elliptic (K > 0).
    pub elliptic: f64,
    /// Fraction that are hyperbolic (K < 0).
    pub hyperbolic: f64,
    /// Fraction that are parabolic: |K| ≤ `parabolic_rel_tol` · max |K| over the samples.
    pub parabolic: f64,
    /// The relative tolerance used for `parabolic`.
    pub parabolic_rel_tol: f64,
    /// Samples where the normal is undefined (poles, collapsed edges).
    pub degenerate: usize,
}

/// Samples `surface` on a `samples_per_side` × `samples_per_side` grid over `domain` (at least
/// 2 per side) with the normal reversed when `flip`. A point counts as parabolic relative to
/// the largest |K| of the patch (see [`classify`]), not to its own curvature, so a nearly flat
/// region of a strongly curved shell is reported as parabolic.
pub fn summary(
    surface: &dyn Surface,
    domain: &UvDomain,
    flip: bool,
    samples_per_side: usize,
) -> SurfaceSummary {
    let n = samples_per_side.max(2);
    let mut points = Vec::with_capacity(n * n);
    let mut geometry: Vec<LocalGeometry> = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let u = lerp(domain.u, i as f64 / (n - 1) as f64);
            let v = lerp(domain.v, j as f64 / (n - 1) as f64);
            points.push(surface.eval(u, v).s);
            if let Ok(g) = surface.geometry(u, v, flip) {
                geometry.push(g);
            }
        }
    }
    let finite = points.iter().filter(|p| p.is_finite());
    let bbox_min = finite.clone().fold(DVec3::INFINITY, |a, p| a.min(*p));
    let bbox_max = finite.fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
    let k_max = geometry.iter().map(|g| g.gauss.abs()).fold(0.0, f64::max);
    let count = |c: CurvatureClass| {
        let hits = geometry
            .iter()
            .filter(|g| classify(g.gauss, k_max) == c)
            .count();
        if geometry.is_empty() {
            0.0
        } else {
            hits as f64 / geometry.len() as f64
        }
    };
    SurfaceSummary {
        samples: n * n,
        bbox_min: bbox_min.to_array(),
        bbox_max: bbox_max.to_array(),
        k1: Range::of(geometry.iter().map(|g| g.k1)),
        k2: Range::of(geometry.iter().map(|g| g.k2)),
        gauss: Range::of(geometry.iter().map(|g| g.gauss)),
        mean: Range::of(geometry.iter().map(|g| g.mean)),
        elliptic: count(CurvatureClass::Elliptic),
        hyperbolic: count(CurvatureClass::Hyperbolic),
        parabolic: count(CurvatureClass::Parabolic),
        parabolic_rel_tol: PARABOLIC_REL_TOL,
        degenerate: n * n - geometry.len(),
    }
}

fn lerp(r: [f64; 2], t: f64) -> f64 {
    r[0] + (r[1] - r[0]) * t
}
