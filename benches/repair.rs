//! `[planarize] repair` against the `check` it adds to: a jittered saddle z = (x² − y²)/20 at
//! 10k and 20k seeds (25 and 103 unbuildable panels without repair), run up to the plates with
//! and without repair. The target: on the 10k saddle, repair adds at most one `check`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use plateshell::job::{self, Job, RepairSpec};
use plateshell::pipeline::{self, Options, Stop};
use std::path::Path;

/// The command's allocator, so the stages are timed as `plateshell` runs them.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn job(cells: [usize; 2]) -> Job {
    let text = format!(
        "[job]\nname = \"bench\"\nunits = \"m\"\n\
         [surface]\ntype = \"paraboloid\"\nkx = 0.1\nky = -0.1\n\
         [surface.domain]\nu = [-6.0, 6.0]\nv = [-6.0, 6.0]\n\
         [ornament]\nlattice = \"hex\"\ncells = [{}, {}]\njitter = 0.25\nrandom_seed = 7\n\
         [fabricate]\nmaterial = \"clt-3\"\n",
        cells[0], cells[1]
    );
    job::parse(&text, Path::new("bench.toml")).expect("the bench job is valid")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("repair");
    g.sample_size(10);
    for cells in [[113, 88], [160, 125]] {
        let job = job(cells);
        let n = cells[0] * cells[1];
        for (name, repair) in [
            ("check", None),
            ("check-repair", Some(RepairSpec::default())),
        ] {
            let options = Options {
                stop: Stop::AfterPlates,
                repair,
                ..Options::default()
            };
            g.bench_with_input(BenchmarkId::new(name, n), &job, |b, job| {
                b.iter(|| pipeline::run(job, &options, &|_| {}).expect("the saddle runs"))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
