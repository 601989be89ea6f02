//! The part sets the nesting bench and `examples/nest_lab.rs` share: random star-shaped parts,
//! random CLT hexagons, the plates of a CLT dome and of the samples grown to 1,000 panels, and
//! the CLT master-panel nesting spec. Each of them takes only some of the sets.
#![allow(dead_code)]

use glam::DVec2;
use plateshell::geom::convex_hull;
use plateshell::job::{Nesting, Rotation, Sheet};
use plateshell::pipeline::{Options, Stop};
use std::path::Path;

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` random star-shaped hexagons: corners at 60–100 % of a radius of 60–120 mm.
pub fn parts(n: usize) -> Vec<Vec<DVec2>> {
    let mut unit = lcg(12345);
    (0..n)
        .map(|_| {
            let k = 6;
            let s = 60.0 + 60.0 * unit();
            (0..k)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / k as f64;
                    let r = s * (0.6 + 0.4 * unit());
                    DVec2::new(r * a.cos(), r * a.sin())
                })
                .collect()
        })
        .collect()
}

/// CLT panels: hexagons of circumradius 0.5–1.5 m (1–3 m across), corners jittered by ±6° and
/// up to 10 % inwards, each rotated a little off the grain, convex.
pub fn clt_panels(n: usize) -> Vec<Vec<DVec2>> {
    let mut unit = lcg(2026);
    (0..n)
        .map(|_| {
            let r = 500.0 + 1000.0 * unit();
            let turn = (unit() - 0.5) * 0.3;
            let corners: Vec<DVec2> = (0..6)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / 6.0
                        + turn
                        + (unit() - 0.5) * 12f64.to_radians();
                    let ri = r * (0.9 + 0.1 * unit());
                    DVec2::new(ri * a.cos(), ri * a.sin())
                })
                .collect();
            convex_hull(&corners)
        })
        .collect()
}

/// The `dome` set's job: an ellipsoid dome at CLT scale, cut into about 1,000 plates.
const DOME_JOB: &str = r#"
[job]
name = "CLT dome (nest bench)"
units = "m"

[surface]
type = "ellipsoid"
radii = [50.0, 36.0, 18.0]
[surface.domain]
u = [-70.0, 70.0]
v = [15.0, 78.0]

[ornament]
lattice = "hex"
cells = [40, 24]
symmetry = "p1"

[planarize]
neighbours = "exact"

[fabricate]
material = "clt-3"
reference = "outer"
joint = "mitre"
grain = "longest-edge"
"#;

/// The footprints of the dome's plates, in their frames (grain along x).
pub fn dome_panels() -> Vec<Vec<DVec2>> {
    let job = plateshell::job::parse(DOME_JOB, Path::new("dome.toml")).expect("a valid job");
    plate_footprints(&job)
}

/// The plates of `sample` (a job in `samples/`) with its ornament's `cells` set to `cells`.
pub fn sample_panels(sample: &str, cells: [u32; 2]) -> Vec<Vec<DVec2>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("samples")
        .join(sample);
    let text = std::fs::read_to_string(&path).expect("the sample job");
    let (mut set, mut lines) = (0, Vec::new());
    for line in text.lines() {
        if line.starts_with("cells = ") {
            set += 1;
            lines.push(format!("cells = [{}, {}]", cells[0], cells[1]));
        } else {
            lines.push(line.to_string());
        }
    }
    assert_eq!(set, 1, "{sample} sets its ornament's cells once");
    let job = plateshell::job::parse(&lines.join("\n"), &path).expect("a valid job");
    plate_footprints(&job)
}

/// The footprints of `job`'s plates, in their frames (grain along x).
fn plate_footprints(job: &plateshell::job::Job) -> Vec<Vec<DVec2>> {
    let options = Options {
        stop: Stop::AfterPlates,
        ..Options::default()
    };
    let outcome = plateshell::pipeline::run(job, &options, &|_| {}).expect("the job runs");
    let plates = outcome.plates.expect("the job has [fabricate]");
    plateshell::nest::footprints(&plates)
}

/// The samples' ornaments grown to 1,000 cells.
pub const SHELL_CELLS: [u32; 2] = [40, 25];

/// CLT master panels of 2950 × 16000 mm, 25 mm apart, grain-aligned, construction only.
pub fn clt_spec() -> Nesting {
    Nesting {
        sheets: vec![Sheet {
            name: "master-16".into(),
            width_mm: 2950.0,
            length_mm: 16000.0,
            count: None,
        }],
        spacing_mm: 25.0,
        edge_margin_mm: 30.0,
        rotation: Rotation::Grain,
        mirror: false,
        time_limit_s: 60.0,
        random_seed: 1,
        max_iterations: Some(0),
    }
}
