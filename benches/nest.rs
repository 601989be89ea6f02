//! Nesting benches: construction plus a fixed improvement budget on star-shaped parts, sweeping
//! the number of parts; and CLT panels on 2950 × 16000 master panels (the goal: 1,000 panels
//! within 2 sheets of the area lower bound in at most 60 s), benchmarked in two sets:
//!
//! - `hex`: random hexagons of 1–3 m across, 100 and 1,000 of them — a stress case: most are
//!   wider than half the sheet and their sizes vary threefold;
//! - `dome`: the 960 plates of an actual plateshell shell at CLT scale (an ellipsoid dome of
//!   100 m × 72 m × 18 m, a hex ornament of 40 × 24 cells, clt-3, grain along the longest
//!   edge): similar-sized convex panels of about 2.2 × 1.4 m, as real plate shells have.
//!
//! `NEST_ONCE=1000 cargo bench --bench nest` nests that many hexagons once and prints the
//! sheets, the lower bounds (the best and the area's) and the time instead of benchmarking;
//! `NEST_SET=dome` nests the dome's plates instead (`NEST_ONCE` then only switches to the single
//! run), and `NEST_SET=roof` or `NEST_SET=pavilion` the plates of that sample grown to 1,000
//! panels (`cells = [40, 25]`: the roof's non-convex butterflies of about 0.1 m², some 250 to a
//! sheet, the pavilion's convex hexagons) — single runs only, as the roof's construction takes
//! most of a minute. `NEST_ITERATIONS=k` sets the improvement budget (the bench uses the
//! construction only), `NEST_TIME=t` its time limit in seconds (60), `NEST_SEED=s` the search's
//! seed (1); `NEST_DUMP=path` writes the placed polygons as JSON `[[sheet, [[x, y], …]], …]`.

use criterion::{criterion_group, BenchmarkId, Criterion};
use glam::DVec2;
use plateshell::geom::convex_hull;
use plateshell::job::{Nesting, Rotation, Sheet};
use plateshell::nest::nest_parts;
use plateshell::pipeline::{Options, Stop};
use std::path::Path;
use std::time::Instant;

/// The command's allocator, so the nesting is timed as `plateshell` runs it.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn parts(n: usize) -> Vec<Vec<DVec2>> {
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
fn clt_panels(n: usize) -> Vec<Vec<DVec2>> {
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
fn dome_panels() -> Vec<Vec<DVec2>> {
    let job = plateshell::job::parse(DOME_JOB, Path::new("dome.toml")).expect("a valid job");
    plate_footprints(&job)
}

/// The plates of `sample` (a job in `samples/`) with its ornament's `cells` set to `cells`.
fn sample_panels(sample: &str, cells: [u32; 2]) -> Vec<Vec<DVec2>> {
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

/// The samples' ornaments grown to 1,000 cells for `NEST_SET=roof` and `pavilion`.
const SHELL_CELLS: [u32; 2] = [40, 25];

fn clt_spec() -> Nesting {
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

fn bench(c: &mut Criterion) {
    let spec = Nesting {
        sheets: vec![Sheet {
            name: "laser".into(),
            width_mm: 600.0,
            length_mm: 1200.0,
            count: None,
        }],
        spacing_mm: 2.0,
        edge_margin_mm: 5.0,
        rotation: Rotation::Steps(90.0),
        mirror: false,
        time_limit_s: 60.0,
        random_seed: 1,
        max_iterations: Some(10),
    };
    let sets: Vec<_> = [10usize, 30, 60]
        .into_iter()
        .map(|n| (n, parts(n)))
        .collect();
    nest_group(c, "nest_parts", &spec, &sets);
    let spec = clt_spec();
    let sets: Vec<_> = [100usize, 1000]
        .into_iter()
        .map(|n| (n, clt_panels(n)))
        .collect();
    nest_group(c, "clt_panels", &spec, &sets);
    let ps = dome_panels();
    nest_group(c, "clt_dome", &spec, &[(ps.len(), ps)]);
}

/// One criterion group nesting each part set (named by its size) with `spec`.
fn nest_group(c: &mut Criterion, name: &str, spec: &Nesting, sets: &[(usize, Vec<Vec<DVec2>>)]) {
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    for (n, ps) in sets {
        group.bench_with_input(BenchmarkId::from_parameter(n), ps, |b, ps| {
            b.iter(|| nest_parts(ps, spec, &|_| {}))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);

fn main() {
    if let Some(n) = std::env::var("NEST_ONCE").ok().and_then(|v| v.parse().ok()) {
        let (set, ps) = match std::env::var("NEST_SET").as_deref() {
            Ok("dome") => ("dome", dome_panels()),
            Ok("roof") => ("roof", sample_panels("saddle-roof.toml", SHELL_CELLS)),
            Ok("pavilion") => ("pavilion", sample_panels("pavilion.toml", SHELL_CELLS)),
            Ok("hex") | Err(_) => ("hex", clt_panels(n)),
            Ok(other) => {
                eprintln!("NEST_SET={other}: the sets are hex (the default), dome, roof, pavilion");
                std::process::exit(2);
            }
        };
        let t = Instant::now();
        let mut spec = clt_spec();
        if let Some(it) = std::env::var("NEST_ITERATIONS")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            spec.max_iterations = Some(it);
        }
        if let Some(seed) = std::env::var("NEST_SEED").ok().and_then(|v| v.parse().ok()) {
            spec.random_seed = seed;
        }
        if let Some(limit) = std::env::var("NEST_TIME").ok().and_then(|v| v.parse().ok()) {
            spec.time_limit_s = limit;
        }
        let layout = nest_parts(&ps, &spec, &|_| {});
        let s = &layout.summary;
        println!(
            "clt {set} {} panels: {} sheets, lower bound {} (area {}), utilization {:.3}, \
             {} iterations, {:.1} s",
            ps.len(),
            s.sheets_used,
            s.lower_bound,
            s.area_lower_bound,
            s.utilization,
            s.iterations,
            t.elapsed().as_secs_f64()
        );
        if let Ok(path) = std::env::var("NEST_DUMP") {
            let placed: Vec<(usize, Vec<DVec2>)> = layout
                .placements
                .iter()
                .zip(&ps)
                .filter_map(|(pl, p)| pl.map(|pl| (pl.sheet, pl.pose().apply_polygon(p))))
                .collect();
            let json = serde_json::to_string(&placed).expect("plain data");
            std::fs::write(path, json).expect("writable dump path");
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
