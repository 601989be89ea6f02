//! The Lawson flip driver shared by the flip strategies, and the `tangent` in-circle test.
//!
//! Round 1 tests every candidate edge in sorted (min, max) seed order; each flip queues the four
//! outer edges of its quad for the next round (sorted, deduplicated), so the result does not
//! depend on thread count or hash order. A flip is made only when the predicate asks for it
//! and the quad is strictly convex in uv (exact orient2d), which keeps every triangle
//! counter-clockwise in uv.

use super::halfedge::{Mesh, Quad, NONE};
use super::PhaseStats;
use crate::geom::{incircle, orient};
use crate::planarize::SeedPoint;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// What a flip predicate decided for one quad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Decision {
    /// Replace the diagonal a–b by c–d (if the quad is strictly convex in uv).
    Flip,
    /// The edge is fine.
    Keep,
    /// The test is ill-conditioned here; the edge is kept and counted.
    Degenerate,
}

/// Whether the quad a, d, b, c (counter-clockwise) is strictly convex.
#[inline]
pub(super) fn strictly_convex(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    orient(a, d, b) > 0.0 && orient(d, b, c) > 0.0 && orient(b, c, a) > 0.0 && orient(c, a, d) > 0.0
}

/// The Delaunay criterion on a quad mapped to 2D: flip when d is inside circle(a, b, c) and the
/// mapped quad is strictly convex.
#[inline]
pub(super) fn delaunay_decision(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> Decision {
    if incircle(a, b, c, d) > 0.0 && strictly_convex(a, b, c, d) {
        Decision::Flip
    } else {
        Decision::Keep
    }
}

/// Runs flip rounds until no flip or `max_rounds`, starting from every interior edge.
pub(super) fn run(
    mesh: &mut Mesh,
    seeds: &[SeedPoint],
    max_rounds: usize,
    phase: &str,
    predicate: impl Fn(Quad) -> Decision + Sync,
) -> PhaseStats {
    let start = mesh.interior_half_edges();
    run_from(mesh, seeds, start, max_rounds, phase, predicate)
}

/// Runs flip rounds from the given sorted candidate edges, each with its half-edge min → max
/// in `mesh` as it is now (the first round's quads are read off it) or [`NONE`] (looked up).
///
/// Each round decides every candidate's quad in parallel on the mesh as the round found it
/// and keeps the ones that are not `Keep`. The serial walk then visits, in candidate order,
/// those and the candidates whose quad a flip of this round has changed: a flip of a–b
/// replaces exactly the quads of its five edges a–c, c–b, b–d, d–a and c–d. Every other
/// candidate still has the quad it was decided on, and the predicate, a function of the quad's
/// four seeds alone, would keep it again. A visited candidate uses its early decision while its
/// quad is still there ([`Mesh::still_has`]) and is decided again otherwise. The flips made are
/// therefore those of a plain serial walk over every candidate, whatever the thread count.
pub(super) fn run_from(
    mesh: &mut Mesh,
    seeds: &[SeedPoint],
    start: Vec<([usize; 2], usize)>,
    max_rounds: usize,
    phase: &str,
    predicate: impl Fn(Quad) -> Decision + Sync,
) -> PhaseStats {
    let (mut current, mut known_half_edges): (Vec<[usize; 2]>, Vec<usize>) =
        start.into_iter().unzip();
    let mut stats = PhaseStats {
        phase: phase.to_string(),
        flips: 0,
        rounds: 0,
        round_cap_hit: false,
        skipped_degenerate: 0,
        peeled: 0,
    };
    let mut next = Vec::new();
    while !current.is_empty() && stats.rounds < max_rounds {
        stats.rounds += 1;
        let early: Vec<(usize, Quad, Decision)> = {
            let mesh = &*mesh;
            let half_edges = &known_half_edges;
            current
                .par_iter()
                .enumerate()
                .filter_map(|(i, &[a, b])| {
                    let q = match half_edges.get(i) {
                        Some(&h) if h != NONE => mesh.quad_of(h)?,
                        _ => mesh.quad(a, b)?,
                    };
                    let d = predicate(q);
                    (d != Decision::Keep).then_some((i, q, d))
                })
                .collect()
        };
        // The walk below changes the mesh: later rounds look their half-edges up.
        known_half_edges = Vec::new();
        let mut early = early.into_iter().peekable();
        // Candidates after the walk's position whose quad a flip changed, smallest first.
        let mut changed: BinaryHeap<Reverse<usize>> = BinaryHeap::new();
        let mut flipped = 0;
        loop {
            let i = match (early.peek(), changed.peek()) {
                (Some(e), Some(&Reverse(c))) => e.0.min(c),
                (Some(e), None) => e.0,
                (None, Some(&Reverse(c))) => c,
                (None, None) => break,
            };
            while changed.peek() == Some(&Reverse(i)) {
                changed.pop();
            }
            let known = early.next_if(|e| e.0 == i);
            let [a, b] = current[i];
            let (q, decision) = match known {
                Some((_, q, d)) if mesh.still_has(q) => (q, d),
                _ => match mesh.quad(a, b) {
                    Some(q) => (q, predicate(q)),
                    None => continue,
                },
            };
            match decision {
                Decision::Keep => {}
                Decision::Degenerate => stats.skipped_degenerate += 1,
                Decision::Flip => {
                    let uv = |i: usize| seeds[i].uv;
                    if !strictly_convex(uv(q.a), uv(q.b), uv(q.c), uv(q.d)) {
                        continue;
                    }
                    mesh.flip(q);
                    flipped += 1;
                    let outer = [[q.a, q.c], [q.c, q.b], [q.b, q.d], [q.d, q.a]];
                    for [x, y] in outer.into_iter().chain([[q.c, q.d]]) {
                        if let Ok(j) = current.binary_search(&[x.min(y), x.max(y)]) {
                            if j > i {
                                changed.push(Reverse(j));
                            }
                        }
                    }
                    for [x, y] in outer {
                        next.push([x.min(y), x.max(y)]);
                    }
                }
            }
        }
        stats.flips += flipped;
        next.sort_unstable();
        next.dedup();
        current = std::mem::take(&mut next);
        if stats.rounds == max_rounds && flipped > 0 && !current.is_empty() {
            stats.round_cap_hit = true;
        }
    }
    stats
}

/// +1 when uv-counter-clockwise triangles are counter-clockwise seen from the seeds' normals
/// (normal = S_u × S_v), −1 when the normals were flipped. Decided by the majority of triangles.
pub(super) fn orientation(seeds: &[SeedPoint], mesh: &Mesh) -> f64 {
    let votes: i64 = mesh
        .tri
        .par_iter()
        .map(|t| {
            let p = |k: usize| seeds[t[k]].geo.point;
            let n = seeds[t[0]].geo.normal + seeds[t[1]].geo.normal + seeds[t[2]].geo.normal;
            let s = (p(1) - p(0)).cross(p(2) - p(0)).dot(n);
            if s > 0.0 {
                1
            } else if s < 0.0 {
                -1
            } else {
                0
            }
        })
        .sum();
    if votes < 0 {
        -1.0
    } else {
        1.0
    }
}

/// An orthonormal basis (e1, e2) of the plane with unit normal `n`, e1 × e2 = n.
pub(super) fn plane_basis(n: DVec3) -> (DVec3, DVec3) {
    let e1 = n.any_orthonormal_vector();
    (e1, n.cross(e1))
}

/// `tangent`: the in-circle test of the quad's 3D points projected (relative to their
/// centroid) into the plane of the quad's averaged normal.
pub(super) fn tangent_incircle(seeds: &[SeedPoint], orient: f64, q: Quad) -> Decision {
    let ids = [q.a, q.b, q.c, q.d];
    let n: DVec3 = ids.iter().map(|&i| seeds[i].geo.normal).sum::<DVec3>() * orient;
    let Some(n) = n.try_normalize() else {
        return Decision::Degenerate;
    };
    let (e1, e2) = plane_basis(n);
    let centroid = ids.iter().map(|&i| seeds[i].geo.point).sum::<DVec3>() * 0.25;
    let p = |i: usize| {
        let d = seeds[i].geo.point - centroid;
        DVec2::new(d.dot(e1), d.dot(e2))
    };
    delaunay_decision(p(q.a), p(q.b), p(q.c), p(q.d))
}
