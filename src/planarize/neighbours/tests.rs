//! Tests of the neighbour strategies against closed-form answers (DESIGN §4).
//!
//! Some tests print the figures they measure (run with `--nocapture`).
#![allow(clippy::print_stderr)]

use super::flips::orientation;
use super::folded::{above, signed_dual_length, tpi_vertex};
use super::halfedge::Mesh;
use super::*;
use crate::surface::{local_geometry, Derivatives};
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use spade::{DelaunayTriangulation, Point2, Triangulation as _};
use std::collections::BTreeSet;

const CLAMP: f64 = 0.05;
const ROUNDS: usize = 100;

/// z = ½(a x² + b y²), uv = (x, y), exact derivatives.
fn paraboloid(a: f64, b: f64) -> impl Fn(DVec2) -> Derivatives {
    move |p: DVec2| Derivatives {
        s: DVec3::new(p.x, p.y, 0.5 * (a * p.x * p.x + b * p.y * p.y)),
        su: DVec3::new(1.0, 0.0, a * p.x),
        sv: DVec3::new(0.0, 1.0, b * p.y),
        suu: DVec3::new(0.0, 0.0, a),
        suv: DVec3::ZERO,
        svv: DVec3::new(0.0, 0.0, b),
    }
}

/// Ellipsoid with radii (ra, rb, rc), uv = (longitude, latitude) in radians; outward normal.
fn ellipsoid(ra: f64, rb: f64, rc: f64) -> impl Fn(DVec2) -> Derivatives {
    move |p: DVec2| {
        let (su_, cu) = p.x.sin_cos();
        let (sv_, cv) = p.y.sin_cos();
        Derivatives {
            s: DVec3::new(ra * cv * cu, rb * cv * su_, rc * sv_),
            su: DVec3::new(-ra * cv * su_, rb * cv * cu, 0.0),
            sv: DVec3::new(-ra * sv_ * cu, -rb * sv_ * su_, rc * cv),
            suu: DVec3::new(-ra * cv * cu, -rb * cv * su_, 0.0),
            suv: DVec3::new(ra * sv_ * su_, -rb * sv_ * cu, 0.0),
            svv: DVec3::new(-ra * cv * cu, -rb * cv * su_, -rc * sv_),
        }
    }
}

/// Hex lattice over [lo, hi]² (spacing h), each coordinate jittered uniformly by ±jitter·h.
fn hex(lo: DVec2, hi: DVec2, h: f64, jitter: f64, seed: u64) -> Vec<DVec2> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let dy = h * 3f64.sqrt() / 2.0;
    let mut pts = Vec::new();
    let mut row = 0;
    let mut y = lo.y;
    while y <= hi.y + 1e-12 {
        let mut x = lo.x + if row % 2 == 1 { 0.5 * h } else { 0.0 };
        while x <= hi.x + 1e-12 {
            let jx: f64 = rng.random_range(-1.0..1.0);
            let jy: f64 = rng.random_range(-1.0..1.0);
            pts.push(DVec2::new(x + jx * jitter * h, y + jy * jitter * h));
            x += h;
        }
        y += dy;
        row += 1;
    }
    pts
}

/// `n` uniformly random points of the unit square, from `seed`.
fn uniform_uv(seed: u64, n: usize) -> Vec<DVec2> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| DVec2::new(rng.random::<f64>(), rng.random::<f64>()))
        .collect()
}

fn seeds_on(surface: impl Fn(DVec2) -> Derivatives, uv: &[DVec2]) -> Vec<SeedPoint> {
    uv.iter()
        .enumerate()
        .map(|(id, &p)| SeedPoint {
            id,
            uv: p,
            geo: local_geometry(&surface(p), false).expect("test surface is regular"),
        })
        .collect()
}

fn triangulation(seeds: &[SeedPoint], s: NeighbourStrategy) -> (Triangulation, NeighbourStats) {
    match build(seeds, s, CLAMP, ROUNDS).expect("valid seeds") {
        (Neighbourhood::Global(t), st) => (t, st),
        (Neighbourhood::PerSeed(_), _) => panic!("{s:?} must give a global triangulation"),
    }
}

/// Delaunay triangulation of mapped points, as an edge set.
fn delaunay_edges(pts: &[DVec2]) -> BTreeSet<[usize; 2]> {
    let mut dt = DelaunayTriangulation::<Point2<f64>>::new();
    let mut idx = Vec::new();
    for p in pts {
        idx.push(dt.insert(Point2::new(p.x, p.y)).expect("finite").index());
    }
    let back: std::collections::BTreeMap<usize, usize> =
        idx.iter().enumerate().map(|(i, &h)| (h, i)).collect();
    dt.undirected_edges()
        .map(|e| {
            let [a, b] = e.vertices().map(|v| back[&v.fix().index()]);
            [a.min(b), a.max(b)]
        })
        .collect()
}

fn edge_set(t: &Triangulation) -> BTreeSet<[usize; 2]> {
    t.edges().into_iter().collect()
}

fn ring_set(adj: &Adjacency, s: usize) -> BTreeSet<usize> {
    adj.ring(s).iter().copied().collect()
}

/// Fraction of the true neighbour pairs that `got` misses.
fn wrong_fraction(got: &BTreeSet<[usize; 2]>, truth: &BTreeSet<[usize; 2]>) -> f64 {
    truth.difference(got).count() as f64 / truth.len() as f64
}

fn stretched_paraboloid_seeds(jitter: f64, seed: u64) -> Vec<SeedPoint> {
    // Spacing 0.08 over [-1, 1]²: ~720 seeds, slopes up to 9 at the y ends.
    let uv = hex(DVec2::splat(-1.0), DVec2::splat(1.0), 0.08, jitter, seed);
    seeds_on(paraboloid(1.0, 9.0), &uv)
}

#[test]
fn exact_and_curvature_match_the_stretched_delaunay_on_a_paraboloid() {
    let seeds = stretched_paraboloid_seeds(0.3, 7);
    let truth_pts: Vec<DVec2> = seeds
        .iter()
        .map(|s| DVec2::new(s.uv.x, 3.0 * s.uv.y))
        .collect();
    let truth = delaunay_edges(&truth_pts);
    let truth_tri = Triangulation {
        triangles: Mesh::delaunay_uv(
            &seeds
                .iter()
                .map(|s| SeedPoint {
                    uv: DVec2::new(s.uv.x, 3.0 * s.uv.y),
                    ..*s
                })
                .collect::<Vec<_>>(),
        )
        .expect("valid")
        .tri,
    };
    let truth_adj = truth_tri.adjacency(seeds.len()).expect("valid");
    for s in [NeighbourStrategy::Curvature, NeighbourStrategy::Exact] {
        let (t, stats) = triangulation(&seeds, s);
        let adj = t.adjacency(seeds.len()).expect("valid");
        let mut interior = 0;
        for i in 0..seeds.len() {
            if truth_adj.is_on_hull(i) {
                continue;
            }
            interior += 1;
            assert_eq!(ring_set(&adj, i), ring_set(&truth_adj, i), "{s:?} seed {i}");
        }
        assert!(interior > 500);
        assert_eq!(edge_set(&t), truth, "{s:?}: every edge");
        assert!(!stats.round_cap_hit);
    }
    let (uv, _) = triangulation(&seeds, NeighbourStrategy::Uv);
    let wrong = wrong_fraction(&edge_set(&uv), &truth);
    assert!(wrong > 0.15, "uv wrong fraction {wrong}");
}

/// DESIGN §4: uv-Delaunay neighbours are about 7 %, 21 %, 30 % wrong at jitter 0.1, 0.2, 0.3.
#[test]
fn uv_neighbours_are_wrong_in_proportion_to_the_jitter() {
    let mut fractions = Vec::new();
    for jitter in [0.1, 0.2, 0.3] {
        let seeds = stretched_paraboloid_seeds(jitter, 11);
        let truth_pts: Vec<DVec2> = seeds
            .iter()
            .map(|s| DVec2::new(s.uv.x, 3.0 * s.uv.y))
            .collect();
        let truth = delaunay_edges(&truth_pts);
        let (uv, _) = triangulation(&seeds, NeighbourStrategy::Uv);
        fractions.push(wrong_fraction(&edge_set(&uv), &truth));
    }
    eprintln!("uv wrong-neighbour fractions at jitter 0.1/0.2/0.3: {fractions:?}");
    assert!(fractions[0] < fractions[1] && fractions[1] < fractions[2]);
    assert!(fractions[0] > 0.02 && fractions[2] < 0.5, "{fractions:?}");
}

/// Every TPI vertex of the triangulation against every nearby seed's tangent plane: how many
/// (vertex, plane) pairs have the vertex cut off (strictly outside the plane by more than tol).
fn cut_off_vertices(seeds: &[SeedPoint], t: &Triangulation, h: f64) -> usize {
    // Vertices sit about one spacing from their seeds; planes farther than 4h cannot cut them
    // on these surfaces without cutting nearer planes first. Tolerance: 1e-9 of the spacing.
    let tol = 1e-9 * h;
    let mut count = 0;
    for tri in &t.triangles {
        let Some(v) = tpi_vertex(seeds, tri[0], tri[1], tri[2]) else {
            continue;
        };
        let c = (seeds[tri[0]].geo.point + seeds[tri[1]].geo.point + seeds[tri[2]].geo.point) / 3.0;
        for k in 0..seeds.len() {
            if tri.contains(&k) || (seeds[k].geo.point - c).length() > 4.0 * h {
                continue;
            }
            if above(seeds, k, v, tol) {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn exact_on_an_ellipsoid_cuts_off_no_vertex_and_uv_does() {
    // Ellipsoid 3 × 2 × 1.5 in lon/lat (radians), jittered hex in lon/lat away from the poles.
    let d2r = std::f64::consts::PI / 180.0;
    let uv = hex(
        DVec2::new(-60.0 * d2r, -50.0 * d2r),
        DVec2::new(60.0 * d2r, 50.0 * d2r),
        5.0 * d2r,
        0.3,
        3,
    );
    let seeds = seeds_on(ellipsoid(3.0, 2.0, 1.5), &uv);
    let h = 5.0 * d2r * 2.0; // spacing on the surface, roughly
    let (ex, stats) = triangulation(&seeds, NeighbourStrategy::Exact);
    assert_eq!(cut_off_vertices(&seeds, &ex, h), 0, "{stats:?}");
    let (uvt, _) = triangulation(&seeds, NeighbourStrategy::Uv);
    let cut = cut_off_vertices(&seeds, &uvt, h);
    eprintln!(
        "ellipsoid, {} seeds: uv has {cut} (vertex, plane) cut-offs of {} triangles; exact {:?}",
        seeds.len(),
        uvt.triangles.len(),
        stats.phases
    );
    assert!(cut > 0, "uv should be cut off somewhere");
    // No folded dual edge is left between elliptic seeds.
    let mesh = Mesh::from_triangles(ex.triangles.clone(), seeds.len());
    let o = orientation(&seeds, &mesh);
    for [a, b] in mesh.interior_edges() {
        let q = mesh.quad(a, b).expect("interior");
        if let Some(s) = signed_dual_length(&seeds, o, q) {
            assert!(s >= -1e-9 * h, "edge {a}-{b} folded: {s}");
        }
    }
}

#[test]
fn exact_on_a_sphere_cuts_off_no_vertex() {
    let d2r = std::f64::consts::PI / 180.0;
    let uv = hex(
        DVec2::new(-80.0 * d2r, -60.0 * d2r),
        DVec2::new(80.0 * d2r, 60.0 * d2r),
        6.0 * d2r,
        0.3,
        5,
    );
    let seeds = seeds_on(ellipsoid(2.0, 2.0, 2.0), &uv);
    let (ex, _) = triangulation(&seeds, NeighbourStrategy::Exact);
    assert_eq!(cut_off_vertices(&seeds, &ex, 6.0 * d2r * 2.0), 0);
}

/// Folded dual edges over all interior edges (either endpoint's σ), for the saddle test.
fn folded_count(seeds: &[SeedPoint], t: &Triangulation) -> usize {
    let mesh = Mesh::from_triangles(t.triangles.clone(), seeds.len());
    let o = orientation(seeds, &mesh);
    let mut n = 0;
    for [a, b] in mesh.interior_edges() {
        let q = mesh.quad(a, b).expect("interior");
        let sigma_a = signed_dual_length(seeds, o, q);
        let rev = super::halfedge::Quad {
            a: q.b,
            b: q.a,
            c: q.d,
            d: q.c,
            h: mesh.twin[q.h],
        };
        let sigma_b = signed_dual_length(seeds, o, rev);
        if sigma_a.is_some_and(|s| s < 0.0) || sigma_b.is_some_and(|s| s < 0.0) {
            n += 1;
        }
    }
    n
}

#[test]
fn the_curvature_metric_folds_fewer_dual_edges_on_an_anisotropic_saddle() {
    let uv = hex(DVec2::splat(-1.0), DVec2::splat(1.0), 0.08, 0.3, 13);
    let seeds = seeds_on(paraboloid(1.0, -0.2), &uv);
    let (u, _) = triangulation(&seeds, NeighbourStrategy::Uv);
    let (c, _) = triangulation(&seeds, NeighbourStrategy::Curvature);
    let (e, _) = triangulation(&seeds, NeighbourStrategy::Exact);
    let (fu, fc, fe) = (
        folded_count(&seeds, &u),
        folded_count(&seeds, &c),
        folded_count(&seeds, &e),
    );
    eprintln!("saddle folded dual edges: uv {fu}, curvature {fc}, exact {fe}");
    assert!(fc < fu && fe < fu, "uv {fu}, curvature {fc}, exact {fe}");
}

#[test]
fn every_strategy_gives_a_valid_deterministic_result() {
    let seeds = stretched_paraboloid_seeds(0.3, 21);
    let uv: Vec<DVec2> = seeds.iter().map(|s| s.uv).collect();
    for s in NeighbourStrategy::ALL {
        let first = build(&seeds, s, CLAMP, ROUNDS).expect("valid");
        let again = build(&seeds, s, CLAMP, ROUNDS).expect("valid");
        assert_eq!(first, again, "{s:?} is not deterministic");
        match &first.0 {
            Neighbourhood::Global(t) => {
                t.sanity_check(&uv)
                    .unwrap_or_else(|e| panic!("{s:?}: {e:?}"));
                let adj = t.adjacency(seeds.len()).expect("valid");
                // Interior edges in exactly two triangles, hull edges in one (checked by
                // adjacency); rings agree with fans.
                for i in 0..seeds.len() {
                    let extra = usize::from(adj.is_on_hull(i));
                    assert_eq!(adj.ring(i).len(), adj.fan(i).len() + extra);
                    for (j, &f) in adj.fan(i).iter().enumerate() {
                        let tri = t.triangles[f];
                        let r = adj.ring(i);
                        let k = tri.iter().position(|&x| x == i).expect("in fan");
                        assert_eq!(tri[(k + 1) % 3], r[j]);
                        assert_eq!(tri[(k + 2) % 3], r[(j + 1) % r.len()]);
                    }
                }
                // Hull edges ccw: consecutive, closed.
                for w in adj.hull.windows(2) {
                    assert_eq!(w[0][1], w[1][0]);
                }
                let area: f64 = adj
                    .hull
                    .iter()
                    .map(|&[a, b]| uv[a].perp_dot(uv[b]))
                    .sum::<f64>();
                assert!(area > 0.0, "hull is ccw");
            }
            Neighbourhood::PerSeed(fans) => {
                assert_eq!(fans.len(), seeds.len());
                assert_eq!(first.1.one_sided_pairs, first.1.one_sided.len());
                let closed = fans.iter().filter(|f| f.closed).count();
                assert!(closed > seeds.len() / 2);
            }
        }
    }
}

#[test]
fn the_round_cap_is_respected() {
    let seeds = stretched_paraboloid_seeds(0.3, 7);
    let (_, full) = triangulation(&seeds, NeighbourStrategy::Curvature);
    assert!(full.phases[0].rounds > 1);
    let (_, capped) = match build(&seeds, NeighbourStrategy::Curvature, CLAMP, 1).expect("ok") {
        (Neighbourhood::Global(t), st) => (t, st),
        _ => unreachable!(),
    };
    assert_eq!(capped.phases[0].rounds, 1);
    assert!(capped.round_cap_hit);
    assert!(capped.flips <= full.flips);
}

#[test]
fn bad_inputs_are_named() {
    let seeds = seeds_on(paraboloid(1.0, 1.0), &[DVec2::ZERO, DVec2::X]);
    assert_eq!(
        build(&seeds, NeighbourStrategy::Exact, CLAMP, ROUNDS),
        Err(NeighbourError::TooFewSeeds { count: 2 })
    );
    let line: Vec<DVec2> = (0..5)
        .map(|i| DVec2::new(i as f64, 2.0 * i as f64))
        .collect();
    let seeds = seeds_on(paraboloid(1.0, 1.0), &line);
    match build(&seeds, NeighbourStrategy::Uv, CLAMP, ROUNDS) {
        Err(NeighbourError::Collinear {
            count: 5,
            first_id: 0,
            last_id: 4,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    let dup = [DVec2::ZERO, DVec2::X, DVec2::Y, DVec2::X];
    let seeds = seeds_on(paraboloid(1.0, 1.0), &dup);
    let err = build(&seeds, NeighbourStrategy::Uv, CLAMP, ROUNDS).expect_err("duplicate");
    assert_eq!(
        err,
        NeighbourError::DuplicateUv {
            first_id: 1,
            second_id: 3,
            uv: [1.0, 0.0]
        }
    );
    assert!(err.to_string().contains("seeds 1 and 3"));
}

#[test]
fn the_flip_sign_convention_is_positive_on_a_correct_convex_quad() {
    // a = origin, b = +x on a bowl; c on the left (+y), d on the right.
    let uv = [
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(0.5, 0.8),
        DVec2::new(0.5, -0.8),
    ];
    let seeds = seeds_on(paraboloid(0.3, 0.3), &uv);
    let mesh = Mesh::from_triangles(vec![[0, 1, 2], [1, 0, 3]], 4);
    let q = mesh.quad(0, 1).expect("interior");
    assert_eq!((q.c, q.d), (2, 3));
    let s = signed_dual_length(&seeds, 1.0, q).expect("regular");
    assert!(s > 0.0, "σ = {s}");
    // Flipped normals: the same quad is still positive with the orientation factor.
    let flipped: Vec<SeedPoint> = uv
        .iter()
        .enumerate()
        .map(|(id, &p)| SeedPoint {
            id,
            uv: p,
            geo: local_geometry(&paraboloid(0.3, 0.3)(p), true).expect("regular"),
        })
        .collect();
    let o = orientation(&flipped, &mesh);
    assert_eq!(o, -1.0);
    assert!(signed_dual_length(&flipped, o, q).expect("regular") > 0.0);
}

/// Timing on 10k and 100k seeds (release: `cargo test --release --lib
/// planarize::neighbours -- --ignored --nocapture`).
#[test]
#[ignore]
fn timing() {
    for n_side in [100usize, 316] {
        let h = 2.0 / n_side as f64;
        let uv = hex(DVec2::splat(-1.0), DVec2::splat(1.0), h, 0.3, 1);
        let seeds = seeds_on(paraboloid(1.0, 9.0), &uv);
        for s in [
            NeighbourStrategy::Uv,
            NeighbourStrategy::Tangent,
            NeighbourStrategy::Curvature,
            NeighbourStrategy::Exact,
            NeighbourStrategy::Paper,
        ] {
            let t0 = std::time::Instant::now();
            let (_, st) = build(&seeds, s, CLAMP, ROUNDS).expect("valid");
            let flips: Vec<(String, usize, usize)> = st
                .phases
                .iter()
                .map(|p| (p.phase.clone(), p.flips, p.rounds))
                .collect();
            eprintln!(
                "{} seeds {:>9}: {:>8.1} ms, flips {:?}, one-sided {}",
                seeds.len(),
                s.name(),
                t0.elapsed().as_secs_f64() * 1e3,
                flips,
                st.one_sided_pairs
            );
        }
    }
}

/// Peeling a hull triangle keeps a disk and can be taken back exactly, even across flips made
/// and undone in between.
#[test]
fn a_hull_triangle_peels_and_restores() {
    // Seeds 0 (0,0), 1 (2,0), 2 (1,0.2) just above the hull edge 0–1, 3 (1,2), 4 (3,1),
    // 5 (−1,1): 2 is the only interior seed, and the three triangles it shares with a hull
    // edge (0–1, 3–5, 5–0) can peel.
    let tri = vec![[0, 1, 2], [1, 3, 2], [2, 3, 5], [0, 2, 5], [1, 4, 3]];
    let mut m = Mesh::from_triangles(tri.clone(), 6);
    let before = m.clone();
    assert!(m.is_interior(2));
    assert!(!m.is_interior(0));
    let peel = m.peelable_at(2);
    assert_eq!(peel, vec![(0, [0, 1, 2]), (2, [3, 5, 2]), (3, [5, 0, 2])]);
    // (1, 4, 3) has two hull sides: taking it out would strand 4.
    assert!(m.peelable_at(4).is_empty());
    let r = m.remove(0);
    assert!(!m.is_interior(2));
    assert!(m.quad(0, 1).is_none() && m.find(0, 1).is_none());
    assert!(m.find(0, 2).is_some() && m.find(2, 1).is_some());
    // A flip elsewhere, undone, renumbers half-edges; the restore finds its twins anyway.
    let q = m.quad(2, 3).expect("interior edge 2–3");
    m.flip(q);
    let back = m.quad(q.c.min(q.d), q.c.max(q.d)).expect("new diagonal");
    m.flip(back);
    m.restore(r);
    assert!(m.is_interior(2));
    let edges = |m: &Mesh| {
        let mut e = m.interior_edges();
        e.sort_unstable();
        e
    };
    assert_eq!(edges(&m), edges(&before));
    for h in 0..m.twin.len() {
        if m.twin[h] != super::halfedge::NONE {
            assert_eq!(m.twin[m.twin[h]], h);
            assert_eq!(m.from(h), m.to(m.twin[h]));
        }
    }
    // An undoable flip and a removal, taken back in reverse order, leave every slot as it
    // was (what lets the untangle pass keep vertices by slot).
    let mut exact = Mesh::from_triangles(tri.clone(), 6);
    let r = exact.remove(0);
    assert_eq!(exact.changed_slots(&tri), vec![(0, None)]);
    let q = exact.quad(2, 3).expect("interior edge 2–3");
    let undo = exact.flip_undoable(q);
    assert_eq!(exact.changed_slots(&tri).len(), 3);
    exact.unflip(undo);
    exact.restore(r);
    assert!(exact.changed_slots(&tri).is_empty());
    assert_eq!(exact.twin, before.twin);
    assert_eq!(exact.out, before.out);
}

/// What the parallel flip rounds rely on: `interior_half_edges` lists exactly the edges with
/// two triangles, sorted, each with its half-edge min → max, and `still_has` says whether a
/// quad found earlier is the quad its edge has now, flip after flip.
#[test]
fn interior_half_edges_and_still_has_agree_with_the_half_edges() {
    let mut rng = Pcg64::seed_from_u64(11);
    let pts: Vec<Point2<f64>> = (0..400)
        .map(|_| Point2::new(rng.random::<f64>(), rng.random::<f64>()))
        .collect();
    let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(pts.clone()).expect("points");
    let tri: Vec<[usize; 3]> = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index()))
        .collect();
    let mut m = Mesh::from_triangles(tri, pts.len());
    let brute = |m: &Mesh| {
        let mut e: Vec<[usize; 2]> = (0..m.twin.len())
            .filter(|&h| m.twin[h] != super::halfedge::NONE)
            .map(|h| [m.from(h).min(m.to(h)), m.from(h).max(m.to(h))])
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    };
    let uv = |i: usize| DVec2::new(pts[i].x, pts[i].y);
    let mut flips = 0;
    for step in 0..200 {
        let listed = m.interior_half_edges();
        let edges: Vec<[usize; 2]> = listed.iter().map(|e| e.0).collect();
        assert_eq!(edges, brute(&m), "step {step}");
        let quads: Vec<_> = edges.iter().filter_map(|&[a, b]| m.quad(a, b)).collect();
        // Each listed half-edge runs min → max and has the quad the lookup finds.
        for (&([a, b], h), q) in listed.iter().zip(&quads) {
            assert_eq!((m.from(h), m.to(h)), (a, b), "step {step}");
            assert_eq!(m.quad_of(h), Some(*q), "step {step}");
        }
        assert_eq!(quads.len(), listed.len());
        let pick = quads[rng.random_range(0..quads.len())];
        if !super::flips::strictly_convex(uv(pick.a), uv(pick.b), uv(pick.c), uv(pick.d)) {
            continue;
        }
        m.flip(pick);
        flips += 1;
        assert!(!m.still_has(pick));
        let mut kept = 0;
        for q in quads {
            let now = m.quad(q.a, q.b);
            assert_eq!(m.still_has(q), now == Some(q), "step {step}, quad {q:?}");
            kept += usize::from(now == Some(q));
        }
        assert!(kept + 5 >= edges.len(), "a flip changes at most five quads");
    }
    assert!(flips > 100, "{flips} flips");
}

/// The flip walk of `flips::run_from` without its parallel decisions or its skipping: every
/// candidate decided on the mesh as it is when reached. Returns (flips, degenerate).
fn serial_flip_walk(
    mesh: &mut Mesh,
    seeds: &[SeedPoint],
    mut current: Vec<[usize; 2]>,
    rounds: usize,
    predicate: impl Fn(super::halfedge::Quad) -> super::flips::Decision,
) -> (usize, usize) {
    use super::flips::{strictly_convex, Decision};
    let (mut flips, mut degenerate) = (0, 0);
    for _ in 0..rounds {
        let mut next = Vec::new();
        for &[a, b] in &current {
            let Some(q) = mesh.quad(a, b) else { continue };
            match predicate(q) {
                Decision::Keep => {}
                Decision::Degenerate => degenerate += 1,
                Decision::Flip => {
                    let uv = |i: usize| seeds[i].uv;
                    if strictly_convex(uv(q.a), uv(q.b), uv(q.c), uv(q.d)) {
                        mesh.flip(q);
                        flips += 1;
                        for [x, y] in [[q.a, q.c], [q.c, q.b], [q.b, q.d], [q.d, q.a]] {
                            next.push([x.min(y), x.max(y)]);
                        }
                    }
                }
            }
        }
        next.sort_unstable();
        next.dedup();
        current = next;
    }
    (flips, degenerate)
}

/// The parallel rounds flip exactly what the plain serial walk flips, on predicates whose
/// flips overlap a lot: one that wants a pseudo-random half of all quads (a hash of the four
/// seeds in order, so a quad and its flip disagree and flips chain), and the uv Delaunay test
/// from a start those hashed flips scrambled.
#[test]
fn parallel_flip_rounds_make_the_serial_walks_flips() {
    use super::flips::{delaunay_decision, run_from, Decision};
    use super::halfedge::Quad;
    let uv = uniform_uv(5, 2000);
    let seeds = seeds_on(paraboloid(1.0, 0.5), &uv);
    let pts: Vec<Point2<f64>> = uv.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(pts).expect("points");
    let tri: Vec<[usize; 3]> = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index()))
        .collect();
    let hashed = |q: Quad| {
        let h = [q.a, q.b, q.c, q.d]
            .iter()
            .fold(0xcbf2_9ce4_8422_2325_u64, |h, &s| {
                (h ^ s as u64).wrapping_mul(0x0100_0000_01b3)
            });
        match h >> 61 {
            0..=3 => Decision::Flip,
            4 => Decision::Degenerate,
            _ => Decision::Keep,
        }
    };
    let delaunay = |q: Quad| {
        let p = |i: usize| seeds[i].uv;
        delaunay_decision(p(q.a), p(q.b), p(q.c), p(q.d))
    };
    let compare = |name: &str,
                   base: &[[usize; 3]],
                   rounds: usize,
                   pred: &(dyn Fn(Quad) -> Decision + Sync)| {
        let mut parallel = Mesh::from_triangles(base.to_vec(), uv.len());
        let mut serial = parallel.clone();
        let start = parallel.interior_half_edges();
        let edges = start.iter().map(|e| e.0).collect();
        let got = run_from(&mut parallel, &seeds, start, rounds, name, pred);
        let want = serial_flip_walk(&mut serial, &seeds, edges, rounds, pred);
        assert_eq!(
            (got.flips, got.skipped_degenerate),
            want,
            "{name}: flips, degenerate"
        );
        assert_eq!(parallel.tri, serial.tri, "{name}: triangles");
        assert_eq!(parallel.twin, serial.twin, "{name}: twins");
        assert!(got.flips > 100, "{name}: {} flips", got.flips);
        parallel
    };
    let scrambled = compare("hashed", &tri, 6, &hashed);
    let delaunay_mesh = compare("delaunay", &scrambled.tri, ROUNDS, &delaunay);
    // The walk reached the Delaunay triangulation again.
    let edges = |triangles: &[[usize; 3]]| {
        Triangulation {
            triangles: triangles.to_vec(),
        }
        .edges()
    };
    assert_eq!(edges(&delaunay_mesh.tri), edges(&tri));
}

#[test]
fn spade_edges_give_the_half_edges_the_triangle_list_gives() {
    // Jittered grid rows (hull edges, collinear runs along the border) and uniform points.
    let mut rng = Pcg64::seed_from_u64(11);
    let grid = (0..900).map(|k| {
        let j = 0.3 * (rng.random::<f64>() - 0.5);
        DVec2::new(
            (k % 30) as f64 + if k % 30 == 0 { 0.0 } else { j },
            (k / 30) as f64,
        )
    });
    let uv: Vec<DVec2> = grid.collect();
    let random: Vec<DVec2> = (0..3000)
        .map(|_| DVec2::new(rng.random::<f64>(), rng.random::<f64>()))
        .collect();
    for points in [uv, random] {
        let mesh = Mesh::try_delaunay(&points).expect("triangulable");
        let listed = Mesh::from_triangles(mesh.tri.clone(), points.len());
        assert_eq!(mesh.twin, listed.twin, "twins");
        assert_eq!(mesh.out, listed.out, "outgoing half-edges");
        assert!(mesh.twin.iter().filter(|&&g| g == halfedge::NONE).count() > 3);
    }
}

/// The twins the flips leave, carried through a removal of triangles, make the mesh that
/// listing the kept triangles' half-edges makes.
#[test]
fn twins_kept_through_flips_and_a_peel_are_the_listed_twins() {
    let uv = uniform_uv(13, 2000);
    let seeds = seeds_on(paraboloid(1.0, -0.5), &uv);
    let (hood, stats, twins) =
        build_on(&seeds, None, NeighbourStrategy::Exact, 0.1, ROUNDS).expect("neighbours");
    let (Neighbourhood::Global(t), Some(mut twins)) = (hood, twins) else {
        panic!("exact gives a global triangulation and its twins");
    };
    assert!(stats.flips > 50, "{} flips", stats.flips);
    let n = uv.len();
    let listed = |tri: &[[usize; 3]]| Mesh::from_triangles(tri.to_vec(), n);
    assert_eq!(
        Mesh::with_twins(t.triangles.clone(), twins.clone(), n),
        listed(&t.triangles)
    );
    // Every seventh triangle goes, and the first and last, so sides of both kinds lose twins.
    let keep: Vec<bool> = (0..t.triangles.len())
        .map(|k| k % 7 != 3 && k != 0 && k + 1 != t.triangles.len())
        .collect();
    let kept: Vec<[usize; 3]> = t
        .triangles
        .iter()
        .zip(&keep)
        .filter(|(_, &k)| k)
        .map(|(&tri, _)| tri)
        .collect();
    twins.retain(&keep);
    assert_eq!(Mesh::with_twins(kept.clone(), twins, n), listed(&kept));
}

#[test]
fn fans_read_off_the_half_edges_are_the_listed_fans() {
    use crate::planarize::tpi::global_fans;
    let uv = uniform_uv(12, 2000);
    let full = Mesh::try_delaunay(&uv).expect("triangulable");
    // The same triangles with every peelable hull triangle at the first hull seeds taken
    // out, so some fans open at a new place.
    let peeled: Vec<usize> = (0..uv.len())
        .filter(|&s| !full.is_interior(s))
        .flat_map(|s| full.peelable_at(s).into_iter().map(|(t, _)| t))
        .take(40)
        .collect();
    let kept: Vec<[usize; 3]> = (0..full.tri.len())
        .filter(|t| !peeled.contains(t))
        .map(|t| full.tri[t])
        .collect();
    assert!(kept.len() + 10 < full.tri.len());
    for tri in [full.tri.clone(), kept] {
        let mesh = Mesh::from_triangles(tri.clone(), uv.len());
        let read = untangle::fans(&mesh).expect("fans close or reach the hull");
        let listed = global_fans(uv.len(), &tri).expect("a disk");
        assert_eq!(read, listed);
        assert!(read.iter().any(|f| !f.closed) && read.iter().any(|f| f.closed));
    }
}
