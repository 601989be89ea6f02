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
             region = {{ ellipse = {{ center = [1.5, 1.5], radii = [1.1, 0.9] }} }}\n\
             [[planarize.cut]]\nside = \"region\"\nkind = \"normal\"\n"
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
