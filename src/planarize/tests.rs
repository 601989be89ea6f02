//! Tests of the planarization stage against closed-form answers (DESIGN §4).

use super::*;
use crate::surface::{Ellipsoid, Hypar, Paraboloid, Sphere, Torus};
use glam::{DVec2, DVec3};

/// Portable uniform floats in [0, 1) from PCG-64.
struct Unit(rand_pcg::Pcg64);
impl Unit {
    fn new(seed: u64) -> Self {
        Unit(rand_pcg::Pcg64::new(
            u128::from(seed) << 64 | 0x5851_f42d,
            0xA02B_DBF7,
        ))
    }
    fn next(&mut self) -> f64 {
        use rand::Rng;
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Hex lattice of spacing `s` over the domain shrunk by `margin`, each point jittered by up to
/// `jitter`·s in each coordinate (uniform), ids 0..n.
pub(crate) fn hex_seeds(d: &UvDomain, s: f64, jitter: f64, seed: u64) -> Vec<(usize, DVec2)> {
    let mut rng = Unit::new(seed);
    let margin = 0.3 * s;
    let dy = s * 3f64.sqrt() / 2.0;
    let mut out = Vec::new();
    let mut row = 0;
    let mut y = d.v[0] + margin;
    while y <= d.v[1] - margin {
        let mut x = d.u[0] + margin + if row % 2 == 1 { 0.5 * s } else { 0.0 };
        while x <= d.u[1] - margin {
            let j = DVec2::new(rng.next() - 0.5, rng.next() - 0.5) * 2.0 * jitter * s;
            let p = DVec2::new(x, y) + j;
            let p = DVec2::new(
                p.x.clamp(d.u[0] + 1e-6 * s, d.u[1] - 1e-6 * s),
                p.y.clamp(d.v[0] + 1e-6 * s, d.v[1] - 1e-6 * s),
            );
            out.push((out.len(), p));
            x += s;
        }
        y += dy;
        row += 1;
    }
    out
}

fn input(d: UvDomain, seeds: Vec<(usize, DVec2)>) -> PlanarizeInput {
    PlanarizeInput {
        seeds,
        domain: d,
        flip_normal: false,
        region_border: None,
        focus: None,
    }
}

fn square(a: f64) -> UvDomain {
    UvDomain {
        u: [-a, a],
        v: [-a, a],
    }
}

fn spec(strategy: NeighbourStrategy) -> PlanarizeSpec {
    PlanarizeSpec {
        neighbours: strategy,
        ..PlanarizeSpec::default()
    }
}

fn assert_sane(m: &PanelMesh) {
    if let Err(e) = m.sanity_check() {
        panic!("{} problems, first: {:?}", e.len(), &e[..e.len().min(8)]);
    }
}

fn circumcentre(a: DVec2, b: DVec2, c: DVec2) -> (DVec2, f64) {
    let (b, c) = (b - a, c - a);
    let d = 2.0 * b.perp_dot(c);
    let ux = (c.y * b.length_squared() - b.y * c.length_squared()) / d;
    let uy = (b.x * c.length_squared() - c.x * b.length_squared()) / d;
    let o = DVec2::new(ux, uy);
    (a + o, o.length())
}

#[test]
fn paraboloid_vertices_sit_over_circumcentres_half_r_squared_below() {
    let d = square(1000.0);
    let surf = Paraboloid::new(1.0 / 1000.0, 1.0 / 1000.0, DVec3::ZERO);
    let seeds = hex_seeds(&d, 100.0, 0.3, 7);
    let r = planarize(&surf, &input(d, seeds), &spec(NeighbourStrategy::Uv)).expect("planarize");
    let m = &r.mesh;
    assert_sane(m);
    let k = 1.0 / 1000.0;
    let mut checked = 0;
    for v in m.vertices.iter().filter(|v| v.kind == VertexKind::Interior) {
        let uv: Vec<DVec2> = v
            .planes
            .iter()
            .map(|p| match p {
                PlaneRef::Panel(i) => {
                    let sid = m.panels[*i].seed;
                    m.seeds.iter().find(|s| s.id == sid).map(|s| s.uv).unwrap()
                }
                PlaneRef::Cut(_) => unreachable!(),
            })
            .collect();
        let (c, rad) = circumcentre(uv[0], uv[1], uv[2]);
        let scale = m.spacing;
        assert!(
            (DVec2::new(v.point.x, v.point.y) - c).length() <= 1e-9 * scale,
            "vertex {} at {:?}, circumcentre {c:?}",
            v.id,
            v.point
        );
        let surface_z = 0.5 * k * c.length_squared();
        let want = surface_z - 0.5 * k * rad * rad;
        let drop = 0.5 * k * rad * rad;
        assert!(
            (v.point.z - want).abs() <= 1e-9 * drop.max(1e-300),
            "vertex {}: z {} want {want}",
            v.id,
            v.point.z
        );
        checked += 1;
    }
    assert!(checked > 300, "{checked}");
}

#[test]
fn boundary_cuts_tile_the_uv_square() {
    let a = 1000.0;
    let d = square(a);
    let surf = Paraboloid::new(1.0 / 1000.0, 0.15 / 1000.0, DVec3::ZERO);
    let seeds = hex_seeds(&d, 90.0, 0.25, 3);
    let r = planarize(&surf, &input(d, seeds), &spec(NeighbourStrategy::Uv)).expect("planarize");
    let m = &r.mesh;
    assert_sane(m);
    let mut around = vec![0; m.vertices.len()];
    for p in &m.panels {
        for &v in &p.vertices {
            around[v] += 1;
        }
    }
    let kinds = |k: VertexKind| m.vertices.iter().filter(|v| v.kind == k).count();
    assert_eq!(kinds(VertexKind::Corner), 4);
    assert!(kinds(VertexKind::Boundary) > 40);
    for v in &m.vertices {
        let want = match v.kind {
            VertexKind::Interior => 3,
            VertexKind::Boundary => 2,
            VertexKind::Corner => 1,
        };
        assert_eq!(around[v.id], want, "vertex {} {:?}", v.id, v.kind);
    }
    let area: f64 = m
        .panels
        .iter()
        .map(|p| {
            let xy: Vec<DVec2> = p
                .vertices
                .iter()
                .map(|&v| m.vertices[v].point.truncate())
                .collect();
            crate::geom::signed_area(&xy)
        })
        .sum();
    let want = (2.0 * a) * (2.0 * a);
    assert!(
        ((area - want) / want).abs() <= 1e-9,
        "area {area} want {want}"
    );
    // Corners are the domain corners.
    for v in m.vertices.iter().filter(|v| v.kind == VertexKind::Corner) {
        assert!((v.point.x.abs() - a).abs() < 1e-9 * a && (v.point.y.abs() - a).abs() < 1e-9 * a);
    }
}

#[test]
fn flipped_normal_keeps_panels_counter_clockwise() {
    let d = square(1000.0);
    let surf = Paraboloid::new(1.0 / 1000.0, 0.5 / 1000.0, DVec3::ZERO);
    let mut inp = input(d, hex_seeds(&d, 150.0, 0.2, 5));
    inp.flip_normal = true;
    let r = planarize(&surf, &inp, &spec(NeighbourStrategy::Uv)).expect("planarize");
    assert_sane(&r.mesh);
    assert!(r.mesh.panels[0].plane.normal.z < 0.0);
}

/// Every vertex lies on the surface's side of (or on) every tangent plane.
fn assert_inside_all_planes(m: &PanelMesh) -> usize {
    let tol = 1e-9 * m.spacing;
    let mut bad = 0;
    for v in &m.vertices {
        for p in &m.panels {
            if p.plane.signed_distance(v.point) > tol {
                bad += 1;
            }
        }
    }
    bad
}

fn sphere_like(strategy: NeighbourStrategy, ellipsoid: bool) -> (usize, PanelMesh) {
    let d = UvDomain {
        u: [-60.0, 60.0],
        v: [-45.0, 50.0],
    };
    let seeds = hex_seeds(&d, 7.0, 0.25, 11);
    let r = if ellipsoid {
        let s = Ellipsoid::new([6000.0, 4000.0, 3000.0], DVec3::ZERO);
        planarize(&s, &input(d, seeds), &spec(strategy))
    } else {
        let s = Sphere::new(5000.0, DVec3::ZERO);
        planarize(&s, &input(d, seeds), &spec(strategy))
    }
    .expect("planarize");
    assert_sane(&r.mesh);
    (
        assert_inside_all_planes(&r.mesh),
        Arc::unwrap_or_clone(r.mesh),
    )
}

#[test]
fn sphere_and_ellipsoid_exact_vertices_are_inside_every_tangent_plane() {
    let (bad, _) = sphere_like(NeighbourStrategy::Exact, false);
    assert_eq!(bad, 0, "sphere");
    let (bad, _) = sphere_like(NeighbourStrategy::Exact, true);
    assert_eq!(bad, 0, "ellipsoid");
}

#[test]
fn torus_across_the_top_circle_stays_finite() {
    let t = Torus::new(6000.0, 2000.0, DVec3::ZERO);
    let d = UvDomain {
        u: [-40.0, 40.0],
        v: [40.0, 140.0],
    };
    let mut seeds = hex_seeds(&d, 8.0, 0.0, 1);
    // Three seeds exactly on the top circle (v = 90°): one tangent plane z = r.
    let n = seeds.len();
    seeds.retain(|s| (s.1.y - 90.0).abs() > 3.0);
    for (k, u) in [-16.0, -8.0, 0.0, 8.0, 16.0].into_iter().enumerate() {
        seeds.push((n + k, DVec2::new(u, 90.0)));
    }
    let r = planarize(&t, &input(d, seeds), &PlanarizeSpec::default()).expect("planarize");
    let m = &r.mesh;
    for v in &m.vertices {
        assert!(v.point.is_finite(), "vertex {} {:?}", v.id, v.point);
    }
    for p in &m.panels {
        assert!(p.plane.normal.is_finite() && p.plane.offset.is_finite());
    }
    assert!(r.quality.degenerate_vertices > 0, "{:?}", r.quality);
    assert!(m.diagnostics.iter().any(|d| d.code == "degenerate-vertex"));
    assert!(serde_json::to_string(&r.quality).is_ok());
}

#[test]
fn bad_seeds_are_named() {
    let d = square(1000.0);
    let surf = Paraboloid::new(1.0 / 1000.0, 1.0 / 1000.0, DVec3::ZERO);
    let sp = PlanarizeSpec::default();
    let mut seeds = hex_seeds(&d, 200.0, 0.1, 1);
    seeds.push((999, DVec2::new(2000.0, 0.0)));
    match planarize(&surf, &input(d, seeds), &sp) {
        Err(PlanarizeError::SeedOutsideDomain { id: 999, u, .. }) => assert_eq!(u, 2000.0),
        other => panic!("{other:?}"),
    }
    let two = vec![(0, DVec2::ZERO), (1, DVec2::new(10.0, 0.0))];
    assert!(matches!(
        planarize(&surf, &input(d, two), &sp),
        Err(PlanarizeError::TooFewSeeds { kept: 2, .. })
    ));
    let line: Vec<(usize, DVec2)> = (0..10)
        .map(|i| (i, DVec2::new(i as f64 * 50.0, 3.0)))
        .collect();
    assert!(matches!(
        planarize(&surf, &input(d, line), &sp),
        Err(PlanarizeError::Neighbours(
            super::neighbours::NeighbourError::Collinear { count: 10, .. }
        ))
    ));
    let nan = vec![
        (0, DVec2::ZERO),
        (1, DVec2::new(f64::NAN, 0.0)),
        (2, DVec2::ONE),
    ];
    assert!(matches!(
        planarize(&surf, &input(d, nan), &sp),
        Err(PlanarizeError::SeedOutsideDomain { id: 1, .. })
    ));
}

/// A sphere of radius 5 m and a lat/long domain whose v1 side is the pole.
fn polar_cap() -> (Sphere, UvDomain) {
    let d = UvDomain {
        u: [-60.0, 60.0],
        v: [30.0, 90.0],
    };
    (Sphere::new(5000.0, DVec3::ZERO), d)
}

#[test]
fn a_seed_at_the_pole_is_dropped_with_a_diagnostic() {
    let (s, d) = polar_cap();
    let mut seeds = hex_seeds(&d, 8.0, 0.0, 1);
    let pole = seeds.len();
    seeds.push((pole, DVec2::new(0.0, 90.0)));
    let r = planarize(&s, &input(d, seeds), &PlanarizeSpec::default()).expect("planarize");
    assert!(r
        .mesh
        .diagnostics
        .iter()
        .any(|x| x.code == "seed-degenerate-normal" && x.seeds == vec![pole]));
    assert!(r.mesh.panels.iter().all(|p| p.seed != pole));
    // The v1 side collapses to the pole: no cut there.
    assert!(r.mesh.cuts.iter().all(|c| c.side != "v1"));
    let few = vec![
        (0, DVec2::new(0.0, 90.0)),
        (1, DVec2::new(10.0, 40.0)),
        (2, DVec2::new(-10.0, 40.0)),
    ];
    match planarize(&s, &input(d, few), &PlanarizeSpec::default()) {
        Err(PlanarizeError::TooFewSeeds { kept: 2, dropped }) => assert_eq!(dropped, vec![0]),
        other => panic!("{other:?}"),
    }
}

/// A seed dropped before the others leaves the ids with a gap: every panel still finds its
/// own seed (and the quality figures their seeds) by id.
#[test]
fn seeds_are_found_by_id_across_a_dropped_one() {
    let (s, d) = polar_cap();
    let mut seeds = vec![(0, DVec2::new(0.0, 90.0))];
    seeds.extend(
        hex_seeds(&d, 8.0, 0.0, 1)
            .into_iter()
            .map(|(id, uv)| (id + 1, uv)),
    );
    let r = planarize(&s, &input(d, seeds), &PlanarizeSpec::default()).expect("planarize");
    let m = &r.mesh;
    assert_eq!(m.seeds[0].id, 1, "the pole (id 0) is dropped");
    for p in &m.panels {
        let i = m.seed_index(p.seed).expect("the panel's seed");
        assert_eq!(m.seeds[i].id, p.seed);
    }
    assert_eq!(m.seed_index(0), None);
    assert!(r.quality.all.mean_surface_distance > 0.0);
}

/// Self-intersecting panels on z = ½(x² − 0.2y²) for a strategy.
#[allow(clippy::print_stderr)]
pub(crate) fn saddle_non_simple(strategy: NeighbourStrategy) -> (usize, usize, Planarized) {
    let d = square(1000.0);
    let surf = Paraboloid::new(1.0 / 1000.0, -0.2 / 1000.0, DVec3::ZERO);
    let seeds = hex_seeds(&d, 60.0, 0.3, 21);
    let r = planarize(&surf, &input(d, seeds), &spec(strategy)).expect("planarize");
    (r.quality.all.non_simple, r.quality.all.panels, r)
}

/// Self-intersecting panels among those whose seed lies more than 100 mm (1⅔ spacings) inside
/// the border of `saddle_non_simple`'s square.
fn centre_non_simple(r: &Planarized) -> (usize, usize) {
    let m = &r.mesh;
    let centre = |id: usize| {
        let u = m.seeds[m.panels[id].seed].uv;
        u.x.abs() < 900.0 && u.y.abs() < 900.0
    };
    let total = (0..m.panels.len()).filter(|&id| centre(id)).count();
    let simple = simple_areas(m)
        .into_iter()
        .filter(|&(id, _)| centre(id))
        .count();
    (total - simple, total)
}

#[test]
#[allow(clippy::print_stderr)]
fn anisotropic_saddle_exact_panels_are_simple_where_uv_are_not() {
    use NeighbourStrategy as S;
    let (uv, n, ru) = saddle_non_simple(S::Uv);
    let (ex, n2, re) = saddle_non_simple(S::Exact);
    let (cu, n3, rc) = saddle_non_simple(S::Curvature);
    eprintln!("saddle non-simple panels: uv {uv}/{n}, curvature {cu}/{n3}, exact {ex}/{n2}");
    assert_eq!((n, n2, n3), (1254, 1254, 1254));
    // uv: most panels self-intersect, everywhere.
    assert!(uv * 2 >= n, "uv {uv}/{n}");
    let (uc, total) = centre_non_simple(&ru);
    assert!(uc * 2 >= total, "uv centre {uc}/{total}");
    // curvature/exact: the untangle pass leaves at most 1 in 1000 away from the border and
    // at most 1 % overall (2 of 1254: boundary panels whose cut finishes them crossed), and
    // no panel clockwise. Its peels of hull triangles are what repairs the outer rows (18
    // self-intersecting and 7 clockwise panels with flips alone).
    for (st, r, k) in [(S::Exact, &re, ex), (S::Curvature, &rc, cu)] {
        let (c, total) = centre_non_simple(r);
        assert!(c * 1000 <= total, "{st:?} centre {c}/{total}");
        assert!(k * 100 <= n, "{st:?} {k}/{n}");
        assert!(
            simple_areas(&r.mesh).iter().all(|&(_, a)| a > 0.0),
            "{st:?}"
        );
        let untangle = r
            .neighbour_stats
            .phases
            .iter()
            .find(|p| p.phase == "untangle");
        assert!(
            untangle.is_some_and(|p| p.flips > 0 && p.peeled > 0),
            "{st:?} {untangle:?}"
        );
    }
}

#[test]
fn paper_strategy_builds_without_crashing() {
    let d = square(1000.0);
    let surf = Paraboloid::new(1.0 / 1000.0, -0.2 / 1000.0, DVec3::ZERO);
    let seeds = hex_seeds(&d, 100.0, 0.3, 4);
    let r = planarize(&surf, &input(d, seeds), &spec(NeighbourStrategy::Paper)).expect("planarize");
    for v in &r.mesh.vertices {
        assert!(v.point.is_finite());
    }
    assert_eq!(r.quality.one_sided_pairs, r.neighbour_stats.one_sided_pairs);
    assert!(serde_json::to_string(&r.mesh).is_ok());
}

#[test]
fn every_strategy_on_a_sphere_is_sane_and_deterministic() {
    let s = Sphere::new(5000.0, DVec3::ZERO);
    let d = UvDomain {
        u: [-50.0, 50.0],
        v: [-30.0, 60.0],
    };
    let seeds = hex_seeds(&d, 9.0, 0.2, 2);
    for st in NeighbourStrategy::ALL {
        let a = planarize(&s, &input(d, seeds.clone()), &spec(st)).expect("planarize");
        let b = planarize(&s, &input(d, seeds.clone()), &spec(st)).expect("planarize");
        assert_eq!(a.mesh, b.mesh, "{st:?}");
        if st != NeighbourStrategy::Paper {
            assert_sane(&a.mesh);
        }
    }
}

#[test]
#[ignore]
#[allow(clippy::print_stderr)]
fn timing() {
    let surf = Paraboloid::new(1.0 / 1000.0, 0.5 / 1000.0, DVec3::ZERO);
    for (n, s) in [(10_000usize, 20.0), (100_000, 6.3)] {
        let d = square(1000.0);
        let seeds = hex_seeds(&d, s, 0.2, 9);
        let t = std::time::Instant::now();
        let r = planarize(&surf, &input(d, seeds.clone()), &PlanarizeSpec::default()).unwrap();
        eprintln!(
            "~{n} seeds ({}): exact incl. quality {:.3} s, {} panels",
            seeds.len(),
            t.elapsed().as_secs_f64(),
            r.mesh.panels.len()
        );
    }
}

/// Signed areas (in the panel plane, seen from the normal) of the simple panels, by panel id.
pub(crate) fn simple_areas(m: &PanelMesh) -> Vec<(usize, f64)> {
    m.panels
        .iter()
        .filter_map(|p| {
            let (e1, e2) = super::mesh::frame(p.plane.normal);
            let pts: Vec<DVec2> = p
                .vertices
                .iter()
                .map(|&v| DVec2::new(m.vertices[v].point.dot(e1), m.vertices[v].point.dot(e2)))
                .collect();
            crate::geom::is_simple(&pts).then(|| (p.id, crate::geom::signed_area(&pts)))
        })
        .collect()
}

/// `samples/saddle-roof.toml` as it was: z = 0.06·x·y (per m) over 12 × 8 m, the unjittered
/// hex lattice of cells [12, 8]. Every seed row lies on a ruling (and so does every column of
/// border seeds), so the boundary rays run along their hull edges; their sense used to be
/// rounding noise, which sent both rays of the low corners' panels across the whole domain
/// and left them clockwise with 95 m² each.
#[test]
fn hypar_on_rulings_keeps_its_corner_panels_counter_clockwise() {
    let d = UvDomain {
        u: [-6000.0, 6000.0],
        v: [-4000.0, 4000.0],
    };
    let mut seeds = Vec::new();
    for row in 0..8 {
        let x0 = if row % 2 == 0 { -5250.0 } else { -5750.0 };
        for j in 0..12 {
            let id = seeds.len();
            seeds.push((
                id,
                DVec2::new(x0 + 1000.0 * j as f64, -3500.0 + 1000.0 * row as f64),
            ));
        }
    }
    let surf = Hypar::new(0.06e-3, DVec3::ZERO);
    let r = planarize(&surf, &input(d, seeds), &PlanarizeSpec::default()).expect("planarize");
    let m = &r.mesh;
    assert_sane(m);
    // Bow-ties on the border are the gate's to reject; no simple panel is folded clockwise
    // (area > 0). A 1 m cell's panel is about 1 m²; clipped boundary strips may reach along a side, but
    // nothing may cover the shell (96 m²).
    for (id, a) in simple_areas(m) {
        assert!(a > 0.0, "panel {id} area {a}");
        assert!(a < 20.0e6, "panel {id} area {a} mm²");
    }
    // The low corners (u1, v0) and (u0, v1) are where the two rays used to cross.
    for corner in [DVec2::new(5750.0, -3500.0), DVec2::new(-5750.0, 3500.0)] {
        let seed = m
            .seeds
            .iter()
            .find(|s| s.uv == corner)
            .expect("corner seed");
        let p = m
            .panels
            .iter()
            .find(|p| p.seed == seed.id)
            .expect("corner panel");
        assert!(p.boundary, "{corner:?}");
    }
}

/// Hull slivers of the jittered border on a saddle put their TPI vertex across the domain;
/// they are peeled, so no vertex is far and the border rows stay counter-clockwise.
#[test]
fn saddle_hull_slivers_are_peeled() {
    for st in [NeighbourStrategy::Uv, NeighbourStrategy::Exact] {
        let (_, _, r) = saddle_non_simple(st);
        assert!(r.tpi_stats.peeled > 10, "{st:?} {:?}", r.tpi_stats);
        assert_eq!(r.quality.far_vertices, 0, "{st:?}");
        let border: Vec<(usize, f64)> = simple_areas(&r.mesh)
            .into_iter()
            .filter(|&(id, _)| r.mesh.seeds[id].uv.y < -960.0)
            .collect();
        assert!(border.iter().all(|&(_, a)| a > 0.0), "{st:?} {border:?}");
    }
}
