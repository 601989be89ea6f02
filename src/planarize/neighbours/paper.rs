//! The `paper` strategy, literally (seeds/000, section 3): per seed P_i, its 2-ring in the uv
//! Delaunay triangulation is scaled by the transformation T_i, projected into τ_i and
//! triangulated; P_i's neighbours are its link in that local triangulation.
//!
//! T_i is the orthogonal affinity that makes P_i umbilic: with λ_big ≥ λ_small the principal
//! curvatures' absolute values, it scales along the direction of λ_small by
//! f = √(λ_small / λ_big), clamped to f ≥ √anisotropy_clamp (so the osculating paraboloid
//! ½(λ_big x² + λ_small y²) becomes one of revolution). Flat seeds are not scaled. In τ_i the
//! local coordinates are (x·t_big, f·x·t_small) with t_small = n × t_big, so counter-clockwise
//! there is counter-clockwise seen from the normal's tip.
//!
//! Each seed decides alone, so pairs can be one-sided; [`one_sided`] lists them.

use super::metric::FLAT_CURVATURE_REL;
use super::{SeedFan, Triangulation};
use crate::planarize::SeedPoint;
use glam::DVec2;
use rayon::prelude::*;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation as _};

#[derive(Clone, Copy)]
struct Local {
    pos: Point2<f64>,
    index: usize,
}

impl HasPosition for Local {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

/// One fan per seed.
pub(super) fn fans(seeds: &[SeedPoint], tri: &Triangulation, clamp: f64) -> Vec<SeedFan> {
    let n = seeds.len();
    // 1-ring adjacency as CSR (sorted, deduplicated).
    let mut deg = vec![0usize; n + 1];
    let edges = tri.edges();
    for &[a, b] in &edges {
        deg[a + 1] += 1;
        deg[b + 1] += 1;
    }
    for s in 0..n {
        deg[s + 1] += deg[s];
    }
    let mut fill = deg.clone();
    let mut nb = vec![0usize; deg[n]];
    for &[a, b] in &edges {
        nb[fill[a]] = b;
        fill[a] += 1;
        nb[fill[b]] = a;
        fill[b] += 1;
    }
    let ring1 = |s: usize| &nb[deg[s]..deg[s + 1]];
    let kmax = seeds
        .iter()
        .map(|s| s.geo.k1.abs().max(s.geo.k2.abs()))
        .filter(|k| k.is_finite())
        .fold(0.0, f64::max);
    let floor = FLAT_CURVATURE_REL * kmax;
    (0..n)
        .into_par_iter()
        .map(|i| {
            let mut local: Vec<usize> = vec![i];
            for &j in ring1(i) {
                local.push(j);
                local.extend_from_slice(ring1(j));
            }
            local.sort_unstable();
            local.dedup();
            fan_of(seeds, i, &local, clamp, floor)
        })
        .collect()
}

fn fan_of(seeds: &[SeedPoint], i: usize, local: &[usize], clamp: f64, floor: f64) -> SeedFan {
    let g = &seeds[i].geo;
    let (big, small, t_big) = if g.k1.abs() >= g.k2.abs() {
        (g.k1.abs(), g.k2.abs(), g.t1)
    } else {
        (g.k2.abs(), g.k1.abs(), g.t2)
    };
    let f = if big > floor && big.is_finite() {
        (small / big).max(clamp).min(1.0).sqrt()
    } else {
        1.0
    };
    let t_small = g.normal.cross(t_big);
    let map = |j: usize| {
        let d = seeds[j].geo.point - g.point;
        DVec2::new(d.dot(t_big), f * d.dot(t_small))
    };
    let mut dt = DelaunayTriangulation::<Local>::new();
    let mut me = None;
    for &j in local {
        let p = map(j);
        let Ok(h) = dt.insert(Local {
            pos: Point2::new(p.x, p.y),
            index: j,
        }) else {
            continue;
        };
        if j == i {
            me = Some(h);
        }
    }
    let empty = SeedFan {
        ring: Vec::new(),
        closed: false,
    };
    let Some(me) = me else { return empty };
    if dt.num_inner_faces() == 0 {
        return empty;
    }
    let v = dt.vertex(me);
    if v.data().index != i {
        return empty;
    }
    let mut ring: Vec<(f64, usize)> = v
        .out_edges()
        .map(|e| {
            let j = e.to().data().index;
            let d = map(j);
            (d.y.atan2(d.x), j)
        })
        .collect();
    ring.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let closed = !v
        .out_edges()
        .any(|e| e.is_outer_edge() || e.rev().is_outer_edge());
    let mut ring: Vec<usize> = ring.into_iter().map(|(_, j)| j).collect();
    if !closed {
        // Start after the outer-face gap: rotate so that the ring runs ccw from the hull
        // successor to the hull predecessor.
        if let Some(start) = v.out_edges().find(|e| e.rev().face().is_outer()) {
            let first = start.to().data().index;
            if let Some(k) = ring.iter().position(|&j| j == first) {
                ring.rotate_left(k);
            }
        }
    }
    SeedFan { ring, closed }
}

/// The one-sided pairs [i, j]: j in ring(i) but i not in ring(j), sorted.
pub(super) fn one_sided(fans: &[SeedFan]) -> Vec<[usize; 2]> {
    let mut pairs = Vec::new();
    for (i, f) in fans.iter().enumerate() {
        for &j in &f.ring {
            if !fans[j].ring.contains(&i) {
                pairs.push([i, j]);
            }
        }
    }
    pairs.sort_unstable();
    pairs
}
