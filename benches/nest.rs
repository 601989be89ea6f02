//! Nesting bench: construction plus a fixed improvement budget on star-shaped parts, sweeping
//! the number of parts.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::DVec2;
use plateshell::job::{Nesting, Rotation, Sheet};
use plateshell::nest::nest_parts;

fn parts(n: usize) -> Vec<Vec<DVec2>> {
    let mut state = 12345u64;
    let mut unit = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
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
        max_iterations: 10,
    };
    let mut group = c.benchmark_group("nest_parts");
    group.sample_size(10);
    for n in [10usize, 30, 60] {
        let ps = parts(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &ps, |b, ps| {
            b.iter(|| nest_parts(ps, &spec, &|_| {}))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
