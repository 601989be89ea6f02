//! Borders close every domain without dropping a panel: sides far apart in uv but close in space
//! (a sphere band over 358° of longitude), planes that cross the shell again away from their
//! side (a torus band's latitude planes), and a region whose border no plane can follow (an
//! ellipse on a freeform NURBS, closed by `kind = "normal"`). Every boundary edge lies in its
//! panel's cut plane, and so does its inner edge: the boundary side faces are planar.

use plateshell::pipeline::{self, Options, Outcome, Stop};
use std::path::Path;

/// A job in metres with a CLT plate, given its surface and ornament sections.
fn run(name: &str, body: &str) -> Outcome {
    let text = format!(
        "[job]\nname = \"{name}\"\nunits = \"m\"\n{body}\n\
         [fabricate]\nmaterial = \"clt-3\"\njoint = \"mitre\"\n"
    );
    let job = plateshell::job::parse(
        &text,
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("j.toml")
            .as_path(),
    )
    .expect("the job is valid");
    let options = Options {
        stop: Stop::AfterPlates,
        ..Options::default()
    };
    pipeline::run(&job, &options, &|_| {}).expect("the job runs")
}

/// The sphere band of radius 5 m over latitudes 20°–70° and longitudes ±`half`.
fn sphere_band(half: f64, cells: usize, cuts: &str) -> Outcome {
    run(
        "sphere band",
        &format!(
            "[surface]\ntype = \"sphere\"\nradius = 5.0\n\
             [surface.domain]\nu = [{}, {half}]\nv = [20.0, 70.0]\n\
             [ornament]\nlattice = \"hex\"\ncells = [{cells}, 4]\n{cuts}",
            -half
        ),
    )
}

/// Every seed has its panel, nothing is lost or left open, and the mesh is watertight.
fn assert_closed(o: &Outcome, seeds: usize) {
    let mesh = &o.planarized.mesh;
    assert_eq!(mesh.panels.len(), seeds, "every seed keeps its panel");
    for d in &mesh.diagnostics {
        assert!(
            !["panel-lost", "panel-clipped", "open-sides", "orphan-vertex"]
                .contains(&d.code.as_str()),
            "{}: {}",
            d.code,
            d.message
        );
    }
    if let Err(bad) = mesh.sanity_check() {
        panic!("not watertight: {bad:?}");
    }
}

/// The largest distance of a boundary edge's outer and inner ends from the cut plane it lies
/// on (the cut either end names that fits both best), mm.
fn max_boundary_off_cut(o: &Outcome) -> f64 {
    let plates = o.plates.as_ref().expect("plated");
    let mesh = &plates.mesh;
    let mut worst = 0.0_f64;
    for e in mesh.edges.iter().filter(|e| e.panels.len() == 1) {
        let [a, b] = e.vertices;
        let ends = [
            mesh.vertices[a].point,
            mesh.vertices[b].point,
            plates.inner[a],
            plates.inner[b],
        ];
        let off = [a, b]
            .iter()
            .flat_map(|&v| mesh.vertices[v].planes)
            .filter_map(|r| match r {
                plateshell::planarize::PlaneRef::Cut(c) => Some(c),
                plateshell::planarize::PlaneRef::Panel(_) => None,
            })
            .map(|c| {
                let plane = &mesh.cuts[c].plane;
                ends.iter()
                    .map(|&x| plane.signed_distance(x).abs())
                    .fold(0.0_f64, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(off);
    }
    worst
}

#[test]
fn a_sphere_band_over_240_degrees_keeps_every_panel() {
    let o = sphere_band(120.0, 12, "");
    assert_closed(&o, 48);
    assert!(
        max_boundary_off_cut(&o) < 1e-6,
        "{}",
        max_boundary_off_cut(&o)
    );
}

#[test]
fn a_sphere_band_over_358_degrees_keeps_every_panel() {
    // The two meridian sides are 2° apart in space: each closes only the panels along it.
    let o = sphere_band(179.0, 30, "");
    assert_closed(&o, 120);
    assert!(
        max_boundary_off_cut(&o) < 1e-6,
        "{}",
        max_boundary_off_cut(&o)
    );
}

#[test]
fn a_torus_band_across_the_inner_equator_keeps_every_panel() {
    // The latitude planes z = ±0.5 m cross the tube again on its outer side (v = ±30°).
    let o = run(
        "torus band",
        "[surface]\ntype = \"torus\"\nmajor_radius = 5.0\nminor_radius = 1.0\n\
         [surface.domain]\nu = [-90.0, 90.0]\nv = [-150.0, 150.0]\n\
         [ornament]\nlattice = \"hex\"\ncells = [28, 10]\n",
    );
    assert_closed(&o, 280);
    assert!(
        max_boundary_off_cut(&o) < 1e-6,
        "{}",
        max_boundary_off_cut(&o)
    );
}

#[test]
fn normal_cuts_of_a_meridian_side_are_its_meridian_plane() {
    // The surface normal along a meridian lies in the meridian plane, so every panel's own cut
    // plane there is that plane: through the sphere's axis, normal horizontal.
    let o = sphere_band(
        120.0,
        12,
        "[[planarize.cut]]\nside = \"u0\"\nkind = \"normal\"\n",
    );
    assert_closed(&o, 48);
    let mesh = &o.planarized.mesh;
    let own: Vec<_> = mesh.cuts.iter().filter(|c| c.side == "u0").collect();
    assert!(own.len() >= 4, "one plane per border panel: {}", own.len());
    for c in own {
        assert!(
            c.plane.offset.abs() < 1e-6,
            "through the axis: {:?}",
            c.plane
        );
        assert!(c.plane.normal.z.abs() < 1e-9, "vertical: {:?}", c.plane);
    }
    let border = o.planarized.quality.border.expect("border figures");
    assert!(border.max_tilt_deg < 1e-6, "{border:?}");
    assert!(
        max_boundary_off_cut(&o) < 1e-6,
        "{}",
        max_boundary_off_cut(&o)
    );
}

#[test]
fn an_ellipse_region_on_a_nurbs_closes_by_following_its_border() {
    let surface = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/pavilion-surface.json");
    let o = run(
        "region",
        &format!(
            "[surface]\ntype = \"nurbs\"\nfile = {surface:?}\n\
             [ornament]\nlattice = \"hex\"\ncells = [14, 10]\n\
             region = {{ ellipse = {{ center = [1.5, 1.5], radii = [1.1, 0.9] }} }}\n"
        ),
    );
    let seeds = o.planarized.mesh.seeds.len();
    assert_closed(&o, seeds);
    let border = o
        .planarized
        .quality
        .border
        .expect("the region border is followed");
    assert!(border.sides > 10, "{border:?}");
    // The loop closes with one junction off by the border's twist; everywhere else the
    // boundary side faces are planar. The inner ends there are off by about t·sin(twist).
    let t = o.plates.as_ref().expect("plated").thickness;
    let twist = t * border.max_closing_deg.to_radians().sin();
    let off = max_boundary_off_cut(&o);
    assert!(
        off <= 2.0 * twist + 1e-6,
        "{off} mm against twist {twist} mm"
    );
}

#[test]
fn an_ellipse_region_closes_on_every_surface_type() {
    // Each type over its default domain with an ellipse in the middle of it (uv as written).
    let cases = [
        ("type = \"sphere\"\nradius = 5.0", [0.0, 42.5], [45.0, 30.0]),
        (
            "type = \"ellipsoid\"\nradii = [6.0, 5.0, 4.0]",
            [0.0, 42.5],
            [45.0, 30.0],
        ),
        (
            "type = \"paraboloid\"\nkx = 0.2\nky = 0.1",
            [0.0, 0.0],
            [1.6, 1.3],
        ),
        ("type = \"hypar\"\nc = 0.1", [0.0, 0.0], [1.6, 1.3]),
        (
            "type = \"torus\"\nmajor_radius = 5.0\nminor_radius = 1.5",
            [0.0, 60.0],
            [35.0, 50.0],
        ),
        ("type = \"monkey_saddle\"\nc = 0.02", [0.0, 0.0], [1.6, 1.3]),
        (
            "type = \"height_field\"\nexpr = \"0.1*x*x - 0.05*y*y + 0.02*x*y*y\"",
            [0.0, 0.0],
            [1.6, 1.3],
        ),
    ];
    for (surface, center, radii) in cases {
        let o = run(
            "region",
            &format!(
                "[surface]\n{surface}\n[ornament]\nlattice = \"hex\"\ncells = [12, 10]\n\
                 region = {{ ellipse = {{ center = {center:?}, radii = {radii:?} }} }}\n"
            ),
        );
        let seeds = o.planarized.mesh.seeds.len();
        assert!(seeds > 20, "{surface}: {seeds} seeds");
        assert_closed(&o, seeds);
    }
}

#[test]
fn a_cap_up_to_the_pole_needs_no_cut_there() {
    let o = run(
        "cap",
        "[surface]\ntype = \"sphere\"\nradius = 5.0\n\
         [surface.domain]\nu = [-60.0, 60.0]\nv = [30.0, 90.0]\n\
         [ornament]\nlattice = \"hex\"\ncells = [8, 5]\n",
    );
    assert_closed(&o, 40);
    let mesh = &o.planarized.mesh;
    assert!(
        mesh.cuts.iter().all(|c| c.side != "v1"),
        "no cut at the pole"
    );
    assert!(mesh.diagnostics.iter().any(|d| d.code == "collapsed-side"));
}

#[test]
fn panels_outside_a_cut_are_clipped_by_design_and_named() {
    // A plane across the middle of a roof closes its u0 side: the panels wholly on its far side
    // are cut away and named by an info (their seeds lie beyond it), and what is left is
    // watertight.
    let o = run(
        "half roof",
        "[surface]\ntype = \"paraboloid\"\nkx = 0.06\nky = -0.03\n\
         [surface.domain]\nu = [-6.0, 6.0]\nv = [-4.0, 4.0]\n\
         [ornament]\nlattice = \"square\"\ncells = [12, 8]\n\
         [[planarize.cut]]\nside = \"u0\"\nkind = \"plane\"\npoint = [0.3, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\n",
    );
    let mesh = &o.planarized.mesh;
    let clipped = mesh
        .diagnostics
        .iter()
        .find(|d| d.code == "panel-clipped")
        .expect("the panels beyond the plane are named");
    assert_eq!(clipped.level, plateshell::diagnostics::Level::Info);
    let x = |id: usize| mesh.seeds[mesh.seed_index(id).expect("a seed")].geo.point.x;
    assert!(
        clipped.seeds.iter().all(|&s| x(s) < 300.0),
        "{:?}",
        clipped.seeds
    );
    let far_west = mesh.seeds.iter().filter(|s| s.geo.point.x < -1000.0);
    assert!(far_west.clone().all(|s| clipped.seeds.contains(&s.id)));
    assert!(far_west.count() >= 40);
    assert!(!mesh.diagnostics.iter().any(|d| d.code == "panel-lost"));
    assert_eq!(mesh.panels.len() + clipped.seeds.len(), 96);
    if let Err(bad) = mesh.sanity_check() {
        panic!("not watertight: {bad:?}");
    }
}

/// The Euler characteristic V − E + F of the panel mesh.
fn euler(o: &Outcome) -> i64 {
    let m = &o.planarized.mesh;
    m.vertices.len() as i64 - m.edges.len() as i64 + m.panels.len() as i64
}

#[test]
fn a_full_turn_joins_its_seam() {
    // A sphere band over all 360° of longitude and a torus band all the way round: no cut on
    // the seam, every panel kept, and the mesh an annulus (V − E + F = 0) with no open side.
    let band = sphere_band(180.0, 30, "");
    let torus = run(
        "torus ring",
        "[surface]\ntype = \"torus\"\nmajor_radius = 5.0\nminor_radius = 1.0\n\
         [surface.domain]\nu = [-180.0, 180.0]\nv = [-150.0, 150.0]\n\
         [ornament]\nlattice = \"hex\"\ncells = [28, 10]\n",
    );
    for (o, seeds) in [(band, 120), (torus, 280)] {
        assert_closed(&o, seeds);
        let mesh = &o.planarized.mesh;
        assert!(mesh.cuts.iter().all(|c| c.side != "u0" && c.side != "u1"));
        assert!(mesh.diagnostics.iter().any(|d| d.code == "seam-joined"));
        assert_eq!(euler(&o), 0, "an annulus");
        assert!(max_boundary_off_cut(&o) < 1e-6);
    }
}
