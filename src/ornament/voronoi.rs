//! The flat ornament: the Voronoi cells of the seeds in uv, clipped to the domain rectangle
//! (the paper's Fig. 10, left). Neighbours come from spade's Delaunay triangulation; each cell
//! is the domain rectangle clipped by the bisector half-plane of every Delaunay neighbour.

use super::ResolvedOrnament;
use super::{Seed, SeedSet};
use crate::surface::UvDomain;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// One seed's Voronoi cell, counter-clockwise in uv.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlatCell {
    /// The seed's id.
    pub seed: usize,
    /// The seed's symmetry copy (for colouring).
    pub copy: usize,
    /// The cell polygon (empty when the seed duplicates another exactly).
    pub polygon: Vec<DVec2>,
}

/// Everything `ornament.svg` shows, as plain data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlatOrnament {
    /// The uv domain (internal uv).
    pub domain: UvDomain,
    /// The seeds, sorted by id.
    pub seeds: Vec<Seed>,
    /// Their Voronoi cells, in seed order.
    pub cells: Vec<FlatCell>,
    /// Colour classes of the orbit; `copy == copies` marks an added seed.
    pub copies: usize,
    /// The region's border, if any (internal uv).
    pub region: Option<Vec<DVec2>>,
    /// Seeds moved after the ornament (by `[planarize] repair`): from where the ornament put
    /// them to where they are used (internal uv). `seeds` and `cells` are where they are used.
    pub moves: Vec<(DVec2, DVec2)>,
    /// Where the ornament put seeds that were removed after it (by the repair).
    pub removed: Vec<DVec2>,
}

/// Voronoi corners closer than this fraction of the mean seed spacing are merged.
pub const VORONOI_CORNER_TOL: f64 = 1e-9;

fn dedup_ring(poly: Vec<DVec2>, tol: f64) -> Vec<DVec2> {
    let mut out: Vec<DVec2> = Vec::with_capacity(poly.len());
    for p in poly {
        if out.last().is_none_or(|q: &DVec2| q.distance(p) > tol) {
            out.push(p);
        }
    }
    while out.len() > 1 && out[0].distance(out[out.len() - 1]) <= tol {
        out.pop();
    }
    out
}

/// Clips a convex polygon to the half-plane {x : (x − m)·n ≤ 0}.
fn clip(poly: &[DVec2], m: DVec2, n: DVec2) -> Vec<DVec2> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    let k = poly.len();
    for i in 0..k {
        let (p, q) = (poly[i], poly[(i + 1) % k]);
        let (dp, dq) = ((p - m).dot(n), (q - m).dot(n));
        if dp <= 0.0 {
            out.push(p);
        }
        if (dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0) {
            out.push(p + (q - p) * (dp / (dp - dq)));
        }
    }
    out
}

/// The Voronoi cell of every seed, clipped to `domain`, in seed order.
pub fn voronoi_cells(seeds: &[Seed], domain: &UvDomain) -> Vec<FlatCell> {
    let rect = vec![
        DVec2::new(domain.u[0], domain.v[0]),
        DVec2::new(domain.u[1], domain.v[0]),
        DVec2::new(domain.u[1], domain.v[1]),
        DVec2::new(domain.u[0], domain.v[1]),
    ];
    let mut tri: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
    // Vertex index → seed index; seeds that spade refuses or that repeat a vertex get no cell.
    let mut owner: Vec<Option<usize>> = Vec::new();
    let mut vertex_of: Vec<Option<usize>> = vec![None; seeds.len()];
    for (i, s) in seeds.iter().enumerate() {
        if let Ok(h) = tri.insert(Point2::new(s.uv.x, s.uv.y)) {
            let vi = h.index();
            if owner.len() <= vi {
                owner.resize(vi + 1, None);
            }
            if owner[vi].is_none() {
                owner[vi] = Some(i);
                vertex_of[i] = Some(vi);
            }
        }
    }
    // Co-circular seeds (a honeycomb, a square grid) make bisectors pass exactly through cell
    // corners; rounding then leaves slivers of zero length. Corners closer than this fraction
    // of the mean seed spacing are one corner.
    let spacing = (domain.width() * domain.height() / seeds.len().max(1) as f64).sqrt();
    let tol = VORONOI_CORNER_TOL * spacing;
    let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); seeds.len()];
    for e in tri.undirected_edges() {
        let [a, b] = e.vertices();
        if let (Some(Some(i)), Some(Some(j))) =
            (owner.get(a.fix().index()), owner.get(b.fix().index()))
        {
            nbrs[*i].push(*j);
            nbrs[*j].push(*i);
        }
    }
    seeds
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let polygon = if vertex_of[i].is_some() {
                let mut js = nbrs[i].clone();
                js.sort_unstable();
                let mut poly = rect.clone();
                for j in js {
                    let q = seeds[j].uv;
                    poly = clip(&poly, (s.uv + q) * 0.5, q - s.uv);
                    if poly.is_empty() {
                        break;
                    }
                }
                dedup_ring(poly, tol)
            } else {
                Vec::new()
            };
            FlatCell {
                seed: s.id,
                copy: s.copy,
                polygon,
            }
        })
        .collect()
}

/// The flat ornament of `seeds` (with `o`'s region border sampled at 256 points).
pub fn flat_ornament(o: &ResolvedOrnament, seeds: &SeedSet) -> FlatOrnament {
    FlatOrnament {
        domain: seeds.domain,
        seeds: seeds.seeds.clone(),
        cells: voronoi_cells(&seeds.seeds, &seeds.domain),
        copies: seeds.copies,
        region: o.region_border(256),
        moves: Vec::new(),
        removed: Vec::new(),
    }
}
