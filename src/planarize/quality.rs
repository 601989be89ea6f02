//! Quality figures of a panel mesh (DESIGN §4 "Quality"), over all panels and split by the
//! class of each panel's seed.
//!
//! Distance to the surface: for every vertex, the closest surface point is found by
//! Gauss–Newton steps on ½|S(u, v) − x|² in uv, started where the uv of the seeds of the
//! panels holding the vertex, interpolated linearly, puts it (their mean uv for a vertex on a
//! cut), until a step moves the foot by less than
//! [`CLOSEST_POINT_TOL_REL`] of the spacing or [`CLOSEST_POINT_STEPS`] steps, clamped to the
//! domain. The figure is |S(u, v) − x| there.

use super::mesh::{frame, PanelMesh, PlaneRef, SeedPoint, VertexFlag};
use super::TpiStats;
use crate::geom::{boundary_distance, contains_nonzero};
use crate::surface::{CurvatureClass, Surface, UvDomain};
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use serde::Serialize;

/// Newton for the closest surface point stops when a step moves the foot point by less than
/// this fraction of the seed spacing: 1e-6·h is a micron on a metre-spaced shell, and the
/// distance itself, stationary at the foot, is then exact to O(step²) (1e-12·h).
pub const CLOSEST_POINT_TOL_REL: f64 = 1e-6;

/// Three seeds whose Gram determinant is below this fraction of |e1|²·|e2|² (the sine² of
/// their angle at the first seed: about 0.6°) are too close to a line to interpolate the foot's
/// uv from; the start is then their mean.
const COLLINEAR_SEEDS_REL: f64 = 1e-4;

/// Steps for the closest surface point: from a start within a panel's size each step cuts the
/// foot's error by about |S − x|·|κ| (≪ 1 for a vertex near the surface), so 8 steps reach
/// f64 precision with room to spare.
pub const CLOSEST_POINT_STEPS: usize = 8;

/// A dual edge counts as folded when σ < −this·h: co-circular seeds give σ = 0 up to rounding,
/// which must not count.
pub const FOLD_TOL_REL: f64 = 1e-9;

/// A panel counts as non-convex when a turn's cross product is below −this·size² (so collinear
/// consecutive sides from co-circular seeds do not count).
pub const CONVEX_TOL_REL: f64 = 1e-9;

/// A seed counts as outside its panel only when it is farther than this·size outside: a seed on
/// the domain's edge lies on its panel's cut side, where rounding alone puts it on either side.
pub const SEED_ON_SIDE_TOL_REL: f64 = 1e-9;

/// Minimum, median and maximum of a figure.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Spread {
    /// Smallest value.
    pub min: f64,
    /// Median (the lower middle value).
    pub median: f64,
    /// Largest value.
    pub max: f64,
}

impl Spread {
    /// Linear: the median is selected, not sorted for (values equal under `total_cmp` are
    /// the same bits, so the figures are those of a sorted list).
    fn of(mut xs: Vec<f64>) -> Spread {
        if xs.is_empty() {
            return Spread::default();
        }
        let mid = (xs.len() - 1) / 2;
        let (below, median, above) = xs.select_nth_unstable_by(mid, f64::total_cmp);
        let median = *median;
        Spread {
            min: below
                .iter()
                .copied()
                .min_by(f64::total_cmp)
                .unwrap_or(median),
            median,
            max: above
                .iter()
                .copied()
                .max_by(f64::total_cmp)
                .unwrap_or(median),
        }
    }
}

/// Figures over one group of panels.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GroupQuality {
    /// Panels in the group.
    pub panels: usize,
    /// Panel sides whose dual edge is folded: σ_j = (v_j − v_{j−1})·unit(n_P × (Q_j − P)) < 0.
    pub folded_sides: usize,
    /// Self-intersecting panels (in the panel plane).
    pub non_simple: usize,
    /// Panels whose seed lies outside the panel polygon.
    pub seed_outside: usize,
    /// Non-convex panels whose seed and neighbour seeds are all elliptic (should be 0 with
    /// `exact`).
    pub nonconvex_elliptic: usize,
    /// Panels with a vertex flagged far.
    pub with_far_vertex: usize,
    /// Panels with a vertex flagged degenerate.
    pub with_degenerate_vertex: usize,
    /// Largest distance from a panel vertex to the surface, mm.
    pub max_surface_distance: f64,
    /// Mean distance from panel vertices to the surface, mm (over vertex–panel incidences).
    pub mean_surface_distance: f64,
    /// Largest |n·v − d| over the panels' vertices, mm.
    pub max_planarity: f64,
    /// Largest planarity residual relative to its panel's size (largest seed–vertex distance).
    pub max_planarity_rel: f64,
    /// Coefficient of variation (standard deviation / mean) of the panel areas.
    pub area_cv: f64,
    /// Histogram of side counts: (sides, panels), by sides.
    pub sides: Vec<(usize, usize)>,
}

/// Quality of a panel mesh (report.json `quality`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Quality {
    /// Every panel.
    pub all: GroupQuality,
    /// Panels whose seed is elliptic (K > 0).
    pub elliptic: GroupQuality,
    /// Panels whose seed is hyperbolic (K < 0).
    pub hyperbolic: GroupQuality,
    /// Panels whose seed is parabolic (K ≈ 0).
    pub parabolic: GroupQuality,
    /// Edges whose dual edge is folded seen from either panel.
    pub folded_edges: usize,
    /// Vertices flagged far.
    pub far_vertices: usize,
    /// Vertices flagged degenerate (placed by least squares).
    pub degenerate_vertices: usize,
    /// `paper`: one-sided neighbour pairs.
    pub one_sided_pairs: usize,
    /// Panel sides without a matching side in the neighbour (0 when watertight).
    pub unmatched_sides: usize,
    /// Fold angle ∠(n_p, n_q) over two-panel edges, degrees.
    pub fold_deg: Spread,
    /// Seed spacing h, mm.
    pub spacing: f64,
    /// The borders whose panels have their own cut planes (`kind = "normal"`), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub border: Option<super::border_planes::BorderStats>,
}

struct PanelFig {
    class: CurvatureClass,
    sides: usize,
    folded: usize,
    simple: bool,
    seed_outside: bool,
    nonconvex_elliptic: bool,
    far: bool,
    degenerate: bool,
    dist_sum: f64,
    dist_max: f64,
    planarity: f64,
    planarity_rel: f64,
    area: f64,
}

/// Measures a mesh. `surface` and `domain` give the closest points.
pub fn measure(
    surface: &dyn Surface,
    domain: &UvDomain,
    mesh: &PanelMesh,
    stats: &TpiStats,
) -> Quality {
    let centre = DVec2::new(
        0.5 * (domain.u[0] + domain.u[1]),
        0.5 * (domain.v[0] + domain.v[1]),
    );
    let tol = CLOSEST_POINT_TOL_REL * mesh.spacing;
    let dist: Vec<f64> = mesh
        .vertices
        .par_iter()
        .map(|v| {
            let seeds = v.planes.map(|r| match r {
                PlaneRef::Panel(p) => mesh
                    .panels
                    .get(p)
                    .and_then(|p| mesh.seed_index(p.seed))
                    .map(|i| &mesh.seeds[i]),
                PlaneRef::Cut(_) => None,
            });
            let start = foot_guess(seeds, v.point).unwrap_or(centre);
            closest_distance(surface, domain, v.point, start, tol)
        })
        .collect();
    let h = mesh.spacing;
    let figs: Vec<PanelFig> = mesh
        .panels
        .par_iter()
        .map(|p| {
            let si = mesh.seed_index(p.seed);
            let seed = si.map(|s| &mesh.seeds[s]);
            let class = seed
                .map(|s| s.geo.class)
                .unwrap_or(CurvatureClass::Parabolic);
            let seed_pt = seed.map(|s| s.geo.point).unwrap_or(DVec3::ZERO);
            let n = p.plane.normal;
            let pts: Vec<DVec3> = p.vertices.iter().map(|&v| mesh.vertices[v].point).collect();
            let m = pts.len();
            let (e1, e2) = frame(n);
            let flat: Vec<DVec2> = pts
                .iter()
                .map(|x| DVec2::new((*x - seed_pt).dot(e1), (*x - seed_pt).dot(e2)))
                .collect();
            let size = pts
                .iter()
                .map(|x| (*x - seed_pt).length())
                .fold(0.0_f64, f64::max)
                .max(f64::MIN_POSITIVE);
            let mut folded = 0;
            let mut neighbour_elliptic = true;
            for s in 0..m {
                if let Some(q) = p.neighbours[s] {
                    let qs = mesh.seed_index(mesh.panels[q].seed).map(|k| &mesh.seeds[k]);
                    if let Some(qs) = qs {
                        neighbour_elliptic &= qs.geo.class == CurvatureClass::Elliptic;
                        let dir = n.cross(qs.geo.point - seed_pt).normalize_or_zero();
                        let sigma = (pts[(s + 1) % m] - pts[s]).dot(dir);
                        if sigma < -FOLD_TOL_REL * h {
                            folded += 1;
                        }
                    }
                }
            }
            let simple = crate::geom::is_simple(&flat);
            let convex = (0..m).all(|k| {
                let a = flat[(k + m - 1) % m];
                let b = flat[k];
                let c = flat[(k + 1) % m];
                (b - a).perp_dot(c - b) >= -CONVEX_TOL_REL * size * size
            });
            let flags = |f: VertexFlag| {
                p.vertices
                    .iter()
                    .any(|&v| mesh.vertices[v].flags.contains(&f))
            };
            let planarity = pts
                .iter()
                .map(|x| p.plane.signed_distance(*x).abs())
                .fold(0.0_f64, f64::max);
            let ds: Vec<f64> = p.vertices.iter().map(|&v| dist[v]).collect();
            PanelFig {
                class,
                sides: m,
                folded,
                simple,
                seed_outside: seed_outside(&flat, size),
                nonconvex_elliptic: !convex
                    && class == CurvatureClass::Elliptic
                    && neighbour_elliptic,
                far: flags(VertexFlag::Far),
                degenerate: flags(VertexFlag::Degenerate),
                dist_sum: ds.iter().sum(),
                dist_max: ds.iter().copied().fold(0.0, f64::max),
                planarity,
                planarity_rel: planarity / size,
                area: crate::geom::signed_area(&flat).abs(),
            }
        })
        .collect();
    let group = |pick: &dyn Fn(&PanelFig) -> bool| -> GroupQuality {
        let sel: Vec<&PanelFig> = figs.iter().filter(|f| pick(f)).collect();
        let mut g = GroupQuality {
            panels: sel.len(),
            ..Default::default()
        };
        let mut incid = 0usize;
        let mut dist_sum = 0.0;
        let mut hist: Vec<(usize, usize)> = Vec::new();
        let (mut a_sum, mut a_sq) = (0.0, 0.0);
        for f in &sel {
            g.folded_sides += f.folded;
            g.non_simple += usize::from(!f.simple);
            g.seed_outside += usize::from(f.seed_outside);
            g.nonconvex_elliptic += usize::from(f.nonconvex_elliptic);
            g.with_far_vertex += usize::from(f.far);
            g.with_degenerate_vertex += usize::from(f.degenerate);
            g.max_surface_distance = g.max_surface_distance.max(f.dist_max);
            dist_sum += f.dist_sum;
            incid += f.sides;
            g.max_planarity = g.max_planarity.max(f.planarity);
            g.max_planarity_rel = g.max_planarity_rel.max(f.planarity_rel);
            a_sum += f.area;
            a_sq += f.area * f.area;
            match hist.binary_search_by_key(&f.sides, |x| x.0) {
                Ok(k) => hist[k].1 += 1,
                Err(k) => hist.insert(k, (f.sides, 1)),
            }
        }
        if incid > 0 {
            g.mean_surface_distance = dist_sum / incid as f64;
        }
        if !sel.is_empty() && a_sum > 0.0 {
            let k = sel.len() as f64;
            let mean = a_sum / k;
            let var = (a_sq / k - mean * mean).max(0.0);
            g.area_cv = var.sqrt() / mean;
        }
        g.sides = hist;
        g
    };
    // Folded edges: seen from either side.
    let folded_edges = mesh
        .edges
        .par_iter()
        .filter(|e| {
            e.panels.len() == 2 && {
                let side_folded = |p: usize, a: usize, b: usize, q: usize| {
                    let (Some(sp), Some(sq)) = (
                        mesh.seed_index(mesh.panels[p].seed),
                        mesh.seed_index(mesh.panels[q].seed),
                    ) else {
                        return false;
                    };
                    let (pp, qq) = (mesh.seeds[sp].geo.point, mesh.seeds[sq].geo.point);
                    let dir = mesh.panels[p]
                        .plane
                        .normal
                        .cross(qq - pp)
                        .normalize_or_zero();
                    (mesh.vertices[b].point - mesh.vertices[a].point).dot(dir) < -FOLD_TOL_REL * h
                };
                let [a, b] = e.vertices;
                side_folded(e.panels[0], a, b, e.panels[1])
                    || side_folded(e.panels[1], b, a, e.panels[0])
            }
        })
        .count();
    // The groups side by side, each summed in panel order (the figures do not depend on the
    // thread count).
    let of_class = |c: CurvatureClass| group(&|f| f.class == c);
    let ((all, elliptic), (hyperbolic, parabolic)) = rayon::join(
        || rayon::join(|| group(&|_| true), || of_class(CurvatureClass::Elliptic)),
        || {
            rayon::join(
                || of_class(CurvatureClass::Hyperbolic),
                || of_class(CurvatureClass::Parabolic),
            )
        },
    );
    let flagged = |flag: VertexFlag| {
        mesh.vertices
            .par_iter()
            .filter(|v| v.flags.contains(&flag))
            .count()
    };
    Quality {
        all,
        elliptic,
        hyperbolic,
        parabolic,
        folded_edges,
        far_vertices: flagged(VertexFlag::Far),
        degenerate_vertices: flagged(VertexFlag::Degenerate),
        one_sided_pairs: stats.one_sided_pairs,
        unmatched_sides: stats.unmatched_sides,
        fold_deg: Spread::of(
            mesh.edges
                .par_iter()
                .filter(|e| e.panels.len() == 2)
                .map(|e| e.fold_deg)
                .collect(),
        ),
        spacing: h,
        border: None,
    }
}

/// Whether the seed (the origin of the panel's `flat` outline, `size` across) lies outside
/// the panel by more than [`SEED_ON_SIDE_TOL_REL`]·size.
fn seed_outside(flat: &[DVec2], size: f64) -> bool {
    !contains_nonzero(flat, DVec2::ZERO)
        && boundary_distance(flat, DVec2::ZERO) > SEED_ON_SIDE_TOL_REL * size
}

/// Where to start looking for the foot of `x` in uv: with three seeds, the uv interpolated
/// linearly at x's projection onto the plane of their points (second-order close to the foot,
/// which spares one Gauss–Newton step for an interior vertex); with fewer, or three nearly
/// collinear ones, their mean uv, within a panel's size of the foot. `None` without seeds.
fn foot_guess(seeds: [Option<&SeedPoint>; 3], x: DVec3) -> Option<DVec2> {
    let mean = || {
        let (sum, n) = seeds
            .iter()
            .flatten()
            .fold((DVec2::ZERO, 0.0), |(sum, n), s| (sum + s.uv, n + 1.0));
        (n > 0.0).then(|| sum / n)
    };
    let [Some(a), Some(b), Some(c)] = seeds else {
        return mean();
    };
    let (e1, e2, r) = (
        b.geo.point - a.geo.point,
        c.geo.point - a.geo.point,
        x - a.geo.point,
    );
    let (g11, g12, g22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let det = g11 * g22 - g12 * g12;
    // Nearly collinear seeds (a sliver triangle) give no stable interpolation.
    if !(det > COLLINEAR_SEEDS_REL * g11 * g22) {
        return mean();
    }
    let (r1, r2) = (e1.dot(r), e2.dot(r));
    let s = (g22 * r1 - g12 * r2) / det;
    let t = (g11 * r2 - g12 * r1) / det;
    Some(a.uv + s * (b.uv - a.uv) + t * (c.uv - a.uv))
}

/// Distance from `x` to the surface by Gauss–Newton steps in uv from `start`.
///
/// Gauss–Newton (first derivatives only) converges to the same foot as Newton: the step
/// solves the normal equations of the linearised residual, and its error shrinks by a factor
/// of about |S − x|·|κ| per step, which is tiny for a vertex within a panel's sagitta of the
/// surface.
pub fn closest_distance(
    surface: &dyn Surface,
    domain: &UvDomain,
    x: DVec3,
    start: DVec2,
    tol: f64,
) -> f64 {
    let clamp = |uv: DVec2| {
        DVec2::new(
            uv.x.clamp(domain.u[0], domain.u[1]),
            uv.y.clamp(domain.v[0], domain.v[1]),
        )
    };
    let mut uv = clamp(start);
    let mut best = f64::INFINITY;
    for _ in 0..CLOSEST_POINT_STEPS {
        let d = surface.eval_first(uv.x, uv.y);
        let r = d.s - x;
        let dist = r.length();
        if dist.is_finite() {
            best = best.min(dist);
        }
        let g = DVec2::new(d.su.dot(r), d.sv.dot(r));
        let (a, b, c) = (d.su.dot(d.su), d.su.dot(d.sv), d.sv.dot(d.sv));
        let det = a * c - b * b;
        if !(det > 0.0) {
            break;
        }
        let step = DVec2::new(c * g.x - b * g.y, a * g.y - b * g.x) / det;
        if !step.is_finite() {
            break;
        }
        let next = clamp(uv - step);
        let moved = d.su * (next.x - uv.x) + d.sv * (next.y - uv.y);
        if next == uv || moved.length() <= tol {
            // Converged: the distance changes by O(step²) from here on.
            return best;
        }
        uv = next;
    }
    let d = surface.eval_first(uv.x, uv.y).s - x;
    best.min(d.length())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_is_that_of_the_sorted_list() {
        assert_eq!(Spread::of(Vec::new()), Spread::default());
        let s = Spread::of(vec![3.0, -1.0, 7.5, 2.0]);
        assert_eq!(
            (s.min, s.median, s.max),
            (-1.0, 2.0, 7.5),
            "lower middle of four"
        );
        let s = Spread::of(vec![4.0]);
        assert_eq!((s.min, s.median, s.max), (4.0, 4.0, 4.0));
        let mut rng = 0x9e37_79b9_7f4a_7c15_u64;
        for n in 1..60 {
            let xs: Vec<f64> = (0..n)
                .map(|_| {
                    rng ^= rng << 13;
                    rng ^= rng >> 7;
                    rng ^= rng << 17;
                    (rng % 17) as f64 - 8.0
                })
                .collect();
            let mut sorted = xs.clone();
            sorted.sort_by(f64::total_cmp);
            let s = Spread::of(xs);
            assert_eq!(s.min, sorted[0]);
            assert_eq!(s.median, sorted[(n - 1) / 2]);
            assert_eq!(s.max, sorted[n - 1]);
        }
    }

    #[test]
    fn a_seed_on_its_panel_side_is_not_outside() {
        // A unit square with the seed (the origin) at the middle of its lower side, shifted
        // down by `below`.
        let square = |below: f64| {
            [(-0.5, 0.0), (0.5, 0.0), (0.5, 1.0), (-0.5, 1.0)]
                .map(|(x, y)| DVec2::new(x, y + below))
        };
        assert!(!seed_outside(&square(0.0), 1.0));
        assert!(!seed_outside(&square(3e-16), 1.0), "rounding either way");
        assert!(!seed_outside(&square(-3e-16), 1.0), "rounding either way");
        assert!(!seed_outside(&square(-0.5), 1.0), "inside");
        assert!(seed_outside(&square(1e-6), 1.0), "a micron out of a metre");
        assert!(seed_outside(&square(0.25), 1.0));
    }
}
