//! The writers on the freeform pavilion surface at 10k panels (no nesting): assembly.pdf,
//! model.json and the bill of materials (CSV); and the DXF cut files of the nested
//! ellipsoid-cap sample. Each writes into memory, so only the formatting is measured.

use criterion::{criterion_group, criterion_main, Criterion};
use plateshell::export::{bom, dxf, model, pdf};
use plateshell::job::{self, Job};
use plateshell::labels::panel_label;
use plateshell::ornament::flat_ornament;
use plateshell::pipeline::{self, Options, Outcome};
use std::path::Path;

fn pavilion_10k() -> Job {
    let text = "[job]\nname = \"bench\"\nunits = \"m\"\n\
         [surface]\ntype = \"nurbs\"\nfile = \"pavilion-surface.json\"\n\
         [ornament]\nlattice = \"hex\"\ncells = [115, 87]\njitter = 0.2\n\
         [fabricate]\nmaterial = \"clt-3\"\n";
    job::parse(text, Path::new("samples/bench.toml")).expect("the bench job is valid")
}

fn run(job: &Job) -> Outcome {
    pipeline::run(job, &Options::default(), &|_| {}).expect("the job runs")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("export");
    g.sample_size(10);

    let job = pavilion_10k();
    let outcome = run(&job);
    let plates = outcome.plates.as_ref().expect("the job has [fabricate]");
    let n = plates.plates.len();
    let flat = flat_ornament(&job.ornament, &outcome.seeds);
    let title = pdf::TitleBlock::resolve(&job.output.pdf, &job.meta.name);
    let input = pdf::AssemblyInput {
        title: &title,
        plates,
        layout: None,
        ornament: Some(&flat),
    };
    g.bench_function(format!("pdf/{n}"), |b| {
        b.iter(|| {
            let mut out = Vec::new();
            pdf::write_assembly_pdf(&mut out, &input).expect("writes");
            out.len()
        })
    });
    let diagnostics = outcome.diagnostics();
    let meta = model::ModelMeta {
        name: &job.meta.name,
        neighbours: outcome.strategy.name(),
        gate: &outcome.gate,
        diagnostics: &diagnostics,
        moves: &[],
    };
    g.bench_function(format!("model_json/{n}"), |b| {
        b.iter(|| {
            let mut out = Vec::new();
            model::write_model(&mut out, meta, &outcome.planarized.mesh, Some(plates), None)
                .expect("writes");
            out.len()
        })
    });
    g.bench_function(format!("csv/{n}"), |b| {
        b.iter(|| {
            let bom = bom::Bom::new(plates, None, job.output.gross_area_step_mm);
            let mut out = Vec::new();
            bom::write_panels_csv(&mut out, &bom).expect("writes");
            bom::write_edges_csv(&mut out, &bom).expect("writes");
            bom::write_sheets_csv(&mut out, &bom).expect("writes");
            bom::write_summary_csv(&mut out, &bom).expect("writes");
            out.len()
        })
    });

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/ellipsoid-cap.toml");
    let cap = job::load(&path).expect("the sample loads");
    let outcome = run(&cap);
    let plates = outcome.plates.as_ref().expect("the sample has [fabricate]");
    let layout = outcome.layout.as_ref().expect("the sample has [nest]");
    let labels: Vec<String> = (0..plates.plates.len()).map(panel_label).collect();
    g.bench_function(format!("dxf/{}", plates.plates.len()), |b| {
        b.iter(|| {
            let mut out = Vec::new();
            for sheet in dxf::cut_sheets(layout, plates, &labels) {
                dxf::write_dxf(&mut out, &sheet, &cap.output).expect("writes");
            }
            out.len()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
