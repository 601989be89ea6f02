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
//! Single runs of these sets and of the samples' plates, with their own budgets, seeds and a
//! dump of the placed polygons, are `examples/nest_lab.rs`.

mod nest_sets;

use criterion::{criterion_group, BenchmarkId, Criterion};
use glam::DVec2;
use nest_sets::{clt_panels, clt_spec, dome_panels, parts};
use plateshell::job::{Nesting, Rotation, Sheet};
use plateshell::nest::nest_parts;

/// The command's allocator, so the nesting is timed as `plateshell` runs it.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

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
    benches();
    Criterion::default().configure_from_args().final_summary();
}
