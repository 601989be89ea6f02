//! The pipeline's stages on the freeform pavilion surface (NURBS) at 10k and 100k seeds:
//! surface sampling (the report's summary grid, and the local geometry at every seed), seeds,
//! planarize with uv / curvature / exact (TPI, cuts and quality included), the TPI vertices of
//! the exact triangulation on their own, plates — and a plain spade Delaunay triangulation of
//! the same uv points as the reference the planarization is measured against (target: exact
//! ≤ 8 × Delaunay).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use plateshell::job::{self, Job, NeighbourStrategy};
use plateshell::pipeline::SUMMARY_SAMPLES;
use plateshell::planarize::{neighbourhood, triangle_vertices, Neighbourhood};
use plateshell::planarize::{planarize, PlanarizeInput};
use plateshell::{fabricate, ornament, surface};
use spade::{DelaunayTriangulation, Point2, Triangulation};
use std::path::Path;
use std::sync::Arc;

/// The command's allocator, so the stages are timed as `plateshell` runs them.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn job(cells: [usize; 2]) -> Job {
    let text = format!(
        "[job]\nname = \"bench\"\nunits = \"m\"\n\
         [surface]\ntype = \"nurbs\"\nfile = \"pavilion-surface.json\"\n\
         [ornament]\nlattice = \"hex\"\ncells = [{}, {}]\njitter = 0.2\n\
         [fabricate]\nmaterial = \"clt-3\"\n",
        cells[0], cells[1]
    );
    job::parse(&text, Path::new("samples/bench.toml")).expect("the bench job is valid")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("stages");
    g.sample_size(10);
    for cells in [[115, 87], [365, 274]] {
        let job = job(cells);
        let surf = surface::build(&job.surface);
        let domain = job.surface.domain;
        if cells == [115, 87] {
            g.bench_with_input(
                BenchmarkId::new("surface-summary", SUMMARY_SAMPLES * SUMMARY_SAMPLES),
                &domain,
                |b, d| b.iter(|| surface::summary(surf.as_ref(), d, false, SUMMARY_SAMPLES)),
            );
        }
        let seeds = ornament::generate(&job.ornament, surf.as_ref(), &domain).expect("seeds");
        let n = seeds.seeds.len();
        g.bench_with_input(BenchmarkId::new("surface-geometry", n), &seeds, |b, s| {
            b.iter(|| {
                s.seeds
                    .iter()
                    .filter_map(|s| surf.geometry(s.uv.x, s.uv.y, false).ok())
                    .count()
            })
        });
        g.bench_with_input(BenchmarkId::new("seeds", n), &job, |b, job| {
            b.iter(|| ornament::generate(&job.ornament, surf.as_ref(), &domain))
        });
        let points: Vec<Point2<f64>> = seeds
            .seeds
            .iter()
            .map(|s| Point2::new(s.uv.x, s.uv.y))
            .collect();
        g.bench_with_input(BenchmarkId::new("spade-delaunay", n), &points, |b, p| {
            b.iter(|| {
                DelaunayTriangulation::<Point2<f64>>::bulk_load(p.clone())
                    .map(|t| t.num_inner_faces())
            })
        });
        let input = PlanarizeInput {
            seeds: seeds.seeds.iter().map(|s| (s.id, s.uv)).collect(),
            domain,
            flip_normal: false,
            region_border: None,
            focus: None,
        };
        for strategy in [
            NeighbourStrategy::Uv,
            NeighbourStrategy::Curvature,
            NeighbourStrategy::Exact,
        ] {
            let mut spec = job.planarize.clone();
            spec.neighbours = strategy;
            g.bench_with_input(
                BenchmarkId::new(format!("planarize-{}", strategy.name()), n),
                &spec,
                |b, spec| b.iter(|| planarize(surf.as_ref(), &input, spec)),
            );
        }
        let mesh = planarize(surf.as_ref(), &input, &job.planarize)
            .expect("planarizes")
            .mesh;
        // The seeds with the geometry the planarization evaluated.
        let points = &mesh.seeds;
        let spec = &job.planarize;
        let (hood, _) = neighbourhood(
            points,
            NeighbourStrategy::Exact,
            spec.anisotropy_clamp,
            spec.max_flip_rounds,
        )
        .expect("the exact neighbours");
        if let Neighbourhood::Global(t) = hood {
            let far = spec.far_factor * mesh.spacing;
            g.bench_with_input(BenchmarkId::new("tpi", n), &t.triangles, |b, tris| {
                b.iter(|| triangle_vertices(points, tris, far))
            });
        }
        let fab = job
            .fabricate
            .clone()
            .expect("the bench job has [fabricate]");
        g.bench_with_input(BenchmarkId::new("plates", n), &mesh, |b, mesh| {
            b.iter(|| fabricate::make_plates(Arc::clone(mesh), surf.as_ref(), &fab))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
