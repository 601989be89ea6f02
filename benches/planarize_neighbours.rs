//! Neighbour strategies on jittered hex seeds over z = ½(x² + 9y²): uv, curvature, exact at
//! 10k and 100k seeds.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::{DVec2, DVec3};
use plateshell::job::NeighbourStrategy;
use plateshell::planarize::neighbourhood;
use plateshell::planarize::SeedPoint;
use plateshell::surface::{local_geometry, Derivatives};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

fn seeds(n_side: usize) -> Vec<SeedPoint> {
    let mut rng = Pcg64::seed_from_u64(1);
    let h = 2.0 / n_side as f64;
    let dy = h * 3f64.sqrt() / 2.0;
    let mut out = Vec::new();
    let mut row = 0;
    let mut y = -1.0;
    while y <= 1.0 {
        let mut x = -1.0 + if row % 2 == 1 { 0.5 * h } else { 0.0 };
        while x <= 1.0 {
            let jx: f64 = rng.random_range(-0.3..0.3);
            let jy: f64 = rng.random_range(-0.3..0.3);
            let p = DVec2::new(x + jx * h, y + jy * h);
            let d = Derivatives {
                s: DVec3::new(p.x, p.y, 0.5 * (p.x * p.x + 9.0 * p.y * p.y)),
                su: DVec3::new(1.0, 0.0, p.x),
                sv: DVec3::new(0.0, 1.0, 9.0 * p.y),
                suu: DVec3::new(0.0, 0.0, 1.0),
                suv: DVec3::ZERO,
                svv: DVec3::new(0.0, 0.0, 9.0),
            };
            if let Ok(geo) = local_geometry(&d, false) {
                out.push(SeedPoint {
                    id: out.len(),
                    uv: p,
                    geo,
                });
            }
            x += h;
        }
        y += dy;
        row += 1;
    }
    out
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("neighbours");
    g.sample_size(10);
    for n_side in [100usize, 316] {
        let s = seeds(n_side);
        for strategy in [
            NeighbourStrategy::Uv,
            NeighbourStrategy::Curvature,
            NeighbourStrategy::Exact,
        ] {
            g.bench_with_input(BenchmarkId::new(strategy.name(), s.len()), &s, |b, s| {
                b.iter(|| neighbourhood(s, strategy, 0.05, 100))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
