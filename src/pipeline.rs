//! Runs the stages in order, times them, and lays the outputs out in a folder.
//!
//! `check` stops after the plates; `run` goes on to nest them. Each stage is a pure
//! function of the previous stage's data; this module is the only place that strings them
//! together, and (through [`crate::export::folder`]) the only place that decides file names.

use crate::diagnostics::{Diagnostic, Level};
use crate::export::folder::{OutputError, OutputFolder};
pub use crate::export::Outcome;
use crate::export::{
    bom, bom_xlsx, dxf, model, nest_json, nest_svg, obj, ornament_svg, pdf, report,
};
use crate::fabricate::gate::Gate;
use crate::fabricate::{self, Plates};
use crate::job::{Job, JobError, Joint, NeighbourStrategy, OutputSpec, RepairSpec};
use crate::labels::{panel_label, sheet_file_stem};
use crate::nest::{self, Layout, Progress};
use crate::ornament::{self, OrnamentError};
use crate::planarize::PanelMesh;
use crate::planarize::{self, error::PlanarizeError, PlanarizeInput};
use crate::repair;
use crate::surface;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;

/// Samples per side of the uv grid the surface summary is measured on.
pub const SUMMARY_SAMPLES: usize = 64;

/// Where the pipeline stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stop {
    /// After the plates (`plateshell check`): no nesting, no cut files.
    AfterPlates,
    /// After every stage (`plateshell run`).
    #[default]
    Everything,
}

/// How to run a job.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options<'a> {
    /// Where to stop.
    pub stop: Stop,
    /// Overrides `[planarize] neighbours`.
    pub neighbours: Option<NeighbourStrategy>,
    /// Turns `[planarize] repair` on with these settings when the job leaves it off.
    pub repair: Option<RepairSpec>,
    /// Record wall times into report.json (making it differ between runs).
    pub timings: bool,
    /// Set from outside (the command's Ctrl-C) to stop the nesting search early and keep the
    /// best layout found so far.
    pub interrupt: Option<&'a AtomicBool>,
}

/// Why a job did not run to the end.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// The job file or a file it names.
    #[error(transparent)]
    Job(#[from] JobError),
    /// The ornament could not produce seeds.
    #[error("{path}: {source}")]
    Ornament {
        /// The job file.
        path: PathBuf,
        /// What went wrong.
        source: OrnamentError,
    },
    /// The planarization failed.
    #[error("{path}: {source}")]
    Planarize {
        /// The job file.
        path: PathBuf,
        /// What went wrong.
        source: PlanarizeError,
    },
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A nest instance file cannot be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A nest instance is malformed.
    #[error("{path}: {source}")]
    Instance {
        /// The instance file.
        path: PathBuf,
        /// What is wrong.
        source: nest::NestError,
    },
    /// `init --template` with a name that is no template.
    #[error("no template {name:?} (templates: {names}; `plateshell init --list` describes them)")]
    UnknownTemplate {
        /// The name given.
        name: String,
        /// The templates' names.
        names: String,
    },
    /// `init` would overwrite a file.
    #[error("{path}: already exists; plateshell init never overwrites a file")]
    Exists {
        /// The path given.
        path: PathBuf,
    },
}

/// The job's own warnings: title-block texts with a character the PDF's Helvetica cannot show
/// (only when a PDF is written).
fn job_diagnostics(job: &Job) -> Vec<Diagnostic> {
    if job.fabricate.is_none() {
        return Vec::new();
    }
    job.output
        .pdf
        .unprintable(&job.meta.name)
        .into_iter()
        .map(|(key, c)| {
            Diagnostic::new(
                Level::Warning,
                "pdf-text-replaced",
                format!(
                    "{key}: {c:?} (U+{:04X}) is not in the PDF's font (Helvetica, Windows-1252 \
                     letters and punctuation); it is drawn as ?",
                    c as u32
                ),
            )
        })
        .collect()
}

/// A shell smaller than this across, mm, is taken for a unit slip: no plate shell is the size
/// of a hand, and a surface drawn in metres but read as `units = "mm"` is a thousandth of its
/// size. (A scale model keeps its full-size geometry; `[fabricate] scale` shrinks the plates.)
const MIN_SHELL_MM: f64 = 100.0;
/// Plates thicker than this share of their typical panel's width are taken for a slip of
/// units, scale or material: a plate that is more edge than face cannot be mitred.
const MAX_THICKNESS_SHARE: f64 = 0.5;

/// Warnings on implausible sizes, naming the key and the likely cause: a shell the size of a
/// hand, plates thicker than half a panel's width.
fn plausibility(
    job: &Job,
    mesh: &PanelMesh,
    plates: Option<&fabricate::Plates>,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let (lo, hi) = mesh.vertices.iter().map(|v| v.point).fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    );
    let across = (hi - lo).length();
    let units = job.meta.units.name();
    if across.is_finite() && across < MIN_SHELL_MM {
        out.push(Diagnostic::new(
            Level::Warning,
            "implausible-size",
            format!(
                "the shell is only {across:.1} mm across: is [job] units = \"{units}\" right for \
                 this surface? (a surface drawn in metres needs units = \"m\")"
            ),
        ));
    }
    if let Some(p) = plates {
        let mut widths: Vec<f64> = p
            .plates
            .iter()
            .map(|pl| pl.area_outer.abs().sqrt())
            .collect();
        widths.sort_by(f64::total_cmp);
        let typical = widths.get(widths.len() / 2).copied().unwrap_or(0.0);
        if typical > 0.0 && p.thickness > MAX_THICKNESS_SHARE * typical {
            out.push(Diagnostic::new(
                Level::Warning,
                "implausible-size",
                format!(
                    "the {:.0} mm plates are thicker than half the typical panel ({typical:.0} mm \
                     across): check [job] units = \"{units}\", [fabricate] scale = {} and the \
                     material",
                    p.thickness, p.spec.scale
                ),
            ));
        }
    }
    out
}

struct Clock {
    start: Instant,
    laps: Vec<(&'static str, f64)>,
}

impl Clock {
    fn new() -> Self {
        Clock {
            start: Instant::now(),
            laps: Vec::new(),
        }
    }

    fn lap(&mut self, stage: &'static str) {
        let now = Instant::now();
        self.laps
            .push((stage, (now - self.start).as_secs_f64() * 1000.0));
        self.start = now;
    }
}

/// Runs the stages of `job` up to `options.stop`; `progress` hears from the nesting search.
pub fn run(
    job: &Job,
    options: &Options,
    progress: &dyn Fn(Progress),
) -> Result<Outcome, PipelineError> {
    let strategy = options.neighbours.unwrap_or(job.planarize.neighbours);
    let mut clock = Clock::new();
    let surface = surface::build(&job.surface);
    let domain = job.surface.domain;
    let summary = surface::summary(
        surface.as_ref(),
        &domain,
        job.surface.flip_normal,
        SUMMARY_SAMPLES,
    );
    clock.lap("surface");
    let seeds = ornament::generate(&job.ornament, surface.as_ref(), &domain).map_err(|source| {
        PipelineError::Ornament {
            path: job.path.clone(),
            source,
        }
    })?;
    clock.lap("ornament");
    let input = PlanarizeInput {
        seeds: seeds.seeds.iter().map(|s| (s.id, s.uv)).collect(),
        domain,
        flip_normal: job.surface.flip_normal,
        region_border: job.ornament.region_border(REGION_BORDER_SAMPLES),
        focus: None,
    };
    let mut spec = job.planarize.clone();
    spec.neighbours = strategy;
    spec.repair = spec.repair.or(options.repair);
    let planarize_error = |source: PlanarizeError| PipelineError::Planarize {
        path: job.path.clone(),
        source: source.in_job_uv(job.surface.uv_scale),
    };
    let (mut planarized, repair, repaired_plates) = match spec.repair {
        Some(options) => {
            let repaired = repair::repair(
                surface.as_ref(),
                &input,
                &spec,
                job.fabricate.as_ref(),
                options,
            )
            .map_err(planarize_error)?;
            (repaired.planarized, Some(repaired.report), repaired.plates)
        }
        None => (
            planarize::planarize(surface.as_ref(), &input, &spec).map_err(planarize_error)?,
            None,
            None,
        ),
    };
    clock.lap("planarize");
    // The repair judged the final shell on its plates: they are these.
    let plates = repaired_plates.or_else(|| {
        job.fabricate.as_ref().map(|spec| {
            fabricate::make_plates(Arc::clone(&planarized.mesh), surface.as_ref(), spec)
        })
    });
    if plates.is_some() {
        clock.lap("plates");
    }
    let gate = match &plates {
        Some(p) => p.gate.clone(),
        None => {
            let gate = Gate::of_panels(&planarized.mesh);
            if !gate.touching_vertices().is_empty() {
                gate.mark_touching(Arc::make_mut(&mut planarized.mesh));
            }
            gate
        }
    };
    let layout = match (&plates, &job.nest, options.stop) {
        (Some(p), Some(spec), Stop::Everything) => Some(nest::nest_plates(
            p,
            &gate,
            spec,
            progress,
            options.interrupt,
        )),
        _ => None,
    };
    if layout.is_some() {
        clock.lap("nest");
    }
    Ok(Outcome {
        name: job.meta.name.clone(),
        job_diagnostics: job_diagnostics(job)
            .into_iter()
            .chain(plausibility(job, &planarized.mesh, plates.as_ref()))
            .collect(),
        strategy,
        surface: summary,
        seeds,
        planarized,
        repair,
        plates,
        gate,
        layout,
        timings: clock.laps,
    })
}

/// Points on the ornament region's border handed to the boundary cut: enough that the fitted
/// plane of a smooth border does not depend on the sampling (the fit converges like 1/n²).
pub const REGION_BORDER_SAMPLES: usize = 256;

/// Writes the outputs of `outcome` into `folder` and moves it into place (all or nothing);
/// returns the wall time that took, ms (the `write` row of `--timings`).
/// Create the folder before running the stages, so a bad output path fails fast.
pub fn write_outputs(
    folder: OutputFolder,
    job: &Job,
    outcome: &Outcome,
    options: &Options,
) -> Result<f64, PipelineError> {
    let start = Instant::now();
    let mesh = &outcome.planarized.mesh;
    let diagnostics = outcome.diagnostics();
    let meta = model::ModelMeta {
        name: &job.meta.name,
        neighbours: outcome.strategy.name(),
        gate: &outcome.gate,
        diagnostics: &diagnostics,
        moves: outcome.repair.as_ref().map_or(&[], |r| r.moves.as_slice()),
    };
    let plates = outcome.plates.as_ref();
    let layout = outcome.layout.as_ref();
    let flat = flat_ornament_as_used(job, outcome);
    let seed_panels = seed_panels(outcome);
    let shell = plates.map_or(mesh, |p| &p.mesh);
    // The writers are pure and independent, each file its own: all run in parallel, the
    // longest first.
    let dir = &folder;
    let mut files: Vec<FileWriter> = Vec::new();
    if let Some(p) = plates.filter(|_| options.stop == Stop::Everything) {
        let title = pdf::TitleBlock::resolve(&job.output.pdf, &job.meta.name);
        let flat = &flat;
        files.push(Box::new(move || {
            let input = pdf::AssemblyInput {
                title: &title,
                plates: p,
                layout,
                ornament: Some(flat),
            };
            dir.write("assembly.pdf", |mut w| {
                pdf::write_assembly_pdf(&mut w, &input)
            })
        }));
    }
    files.push(Box::new(|| {
        dir.write("model.json", |w| {
            model::write_model(w, meta, mesh, plates, layout)
        })
    }));
    if let Some(p) = plates {
        files.push(Box::new(|| {
            dir.write("plates.obj", |w| {
                obj::write_plates_obj(w, &job.meta.name, p)
            })
        }));
    }
    files.push(Box::new(|| {
        dir.write("ornament.svg", |mut w| {
            ornament_svg::write_ornament_svg(&mut w, &flat, &seed_panels)
        })
    }));
    if let Some(p) = plates.filter(|_| options.stop == Stop::Everything) {
        files.push(Box::new(|| write_bom(dir, job, p, layout)));
        if let Some(l) = layout {
            files.push(Box::new(|| write_layout(dir, p, l, &job.output)));
        }
    }
    files.push(Box::new(|| {
        dir.write("shell.obj", |w| {
            obj::write_shell_obj(w, &job.meta.name, shell)
        })
    }));
    files.push(Box::new(|| {
        dir.write("report.json", |w| {
            report::write_report(w, outcome, options.timings)
        })
    }));
    let results: Vec<Result<(), OutputError>> =
        files.into_par_iter().map(|write| write()).collect();
    // The first failure in the order above, whichever thread met it first.
    results.into_iter().collect::<Result<Vec<()>, _>>()?;
    folder.commit()?;
    Ok(start.elapsed().as_secs_f64() * 1000.0)
}

/// Writes one or more output files.
type FileWriter<'a> = Box<dyn FnOnce() -> Result<(), OutputError> + Send + 'a>;

/// The bill of materials, `bom/*.csv` and `bom/bom.xlsx`.
fn write_bom(
    folder: &OutputFolder,
    job: &Job,
    plates: &Plates,
    layout: Option<&Layout>,
) -> Result<(), OutputError> {
    let bom = bom::Bom::new(plates, layout, job.output.gross_area_step_mm);
    let (panels, edges) = rayon::join(
        || folder.write("bom/panels.csv", |w| bom::write_panels_csv(w, &bom)),
        || folder.write("bom/edges.csv", |w| bom::write_edges_csv(w, &bom)),
    );
    panels?;
    edges?;
    folder.write("bom/sheets.csv", |w| bom::write_sheets_csv(w, &bom))?;
    folder.write("bom/summary.csv", |w| bom::write_summary_csv(w, &bom))?;
    folder.write("bom/bom.xlsx", |w| {
        bom_xlsx::write_bom_xlsx(w, &bom, &job.meta.name)
    })
}

/// nest.json and the cut files: per used sheet `cut/sheet-001.dxf` and `cut/sheet-001.svg` …,
/// and with `[output] panel_dxf` one `cut/panels/P-0001.dxf` … per panel in its own frame.
fn write_layout(
    folder: &OutputFolder,
    plates: &Plates,
    layout: &Layout,
    output: &OutputSpec,
) -> Result<(), OutputError> {
    folder.write("nest.json", |w| nest_json::write_nest_json(w, layout))?;
    let labels: Vec<String> = (0..plates.plates.len()).map(panel_label).collect();
    for (i, sheet) in dxf::cut_sheets(layout, plates, &labels).iter().enumerate() {
        let stem = sheet_file_stem(i);
        folder.write(&format!("cut/{stem}.dxf"), |w| {
            dxf::write_dxf(w, sheet, output)
        })?;
        folder.write(&format!("cut/{stem}.svg"), |w| {
            nest_svg::write_cut_svg(w, sheet, output.svg_face)
        })?;
    }
    if output.panel_dxf {
        for (p, label) in labels.iter().enumerate() {
            if !plates.gate.is_buildable(p) {
                continue;
            }
            let panel = dxf::panel_cut(plates, p, &labels);
            folder.write(&format!("cut/panels/{label}.dxf"), |w| {
                dxf::write_dxf(w, &panel, output)
            })?;
        }
    }
    Ok(())
}

/// Reads and nests a jagua-rs `ExtBPInstance` file (`plateshell nest`).
pub fn nest_instance_file(
    path: &Path,
    time_limit_s: f64,
    seed: u64,
    interrupt: Option<&AtomicBool>,
    progress: &dyn Fn(Progress),
) -> Result<nest::InstanceResult, PipelineError> {
    let json = std::fs::read_to_string(path).map_err(|source| PipelineError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    nest::nest_instance(&json, time_limit_s, seed, interrupt, progress).map_err(|source| {
        PipelineError::Instance {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// Writes `solution.json` and `sheet-001.svg` … into `folder` and moves it into place.
pub fn write_instance_outputs(
    folder: OutputFolder,
    result: &nest::InstanceResult,
) -> Result<(), PipelineError> {
    folder.write("solution.json", |w| {
        nest_json::write_solution_json(w, &result.solution)
    })?;
    for (i, sheet) in result.sheets.iter().enumerate() {
        let name = format!("{}.svg", sheet_file_stem(i));
        folder.write(&name, |w| nest_svg::write_sheet_svg(w, sheet))?;
    }
    folder.commit()?;
    Ok(())
}

/// What `plateshell nest` prints.
pub fn instance_lines(result: &nest::InstanceResult) -> Vec<String> {
    let mut lines = vec![format!(
        "{} bins used, {} improvement iterations",
        result.sheets.len(),
        result.iterations
    )];
    if result.time_limit_reached {
        lines.push(
            "warning nest-time-limit: the time limit stopped the search; the solution depends \
             on the machine's speed (--time-limit)"
                .to_string(),
        );
    }
    if result.interrupted {
        lines.push(
            "warning nest-interrupted: Ctrl-C stopped the search; the solution is the best \
             found so far"
                .to_string(),
        );
    }
    let why = if result.construction_cut {
        "were not placed before the time limit ran out (--time-limit)"
    } else {
        "fit no bin or found no stock left"
    };
    lines.extend(
        result
            .unplaced
            .iter()
            .map(|(id, copies)| format!("error unplaced: item {id}: {copies} copies {why}")),
    );
    lines
}

/// Writes new files (for `init`): none when any of them exists, and none left behind when one
/// cannot be written.
pub fn write_new_files(files: &[(PathBuf, String)]) -> Result<(), PipelineError> {
    if let Some((path, _)) = files.iter().find(|(p, _)| p.exists()) {
        return Err(PipelineError::Exists { path: path.clone() });
    }
    for (i, (path, text)) in files.iter().enumerate() {
        if let Err(e) = write_new_file(path, text) {
            for (written, _) in &files[..i] {
                let _ = std::fs::remove_file(written);
            }
            return Err(e);
        }
    }
    Ok(())
}

/// The flat ornament with the seeds where the shell uses them: moved and removed by the repair,
/// with the moves and removals drawn.
fn flat_ornament_as_used(job: &Job, outcome: &Outcome) -> ornament::FlatOrnament {
    let Some(r) = &outcome.repair else {
        return ornament::flat_ornament(&job.ornament, &outcome.seeds);
    };
    let mut seeds = outcome.seeds.clone();
    let removed = |id: usize| r.removed.binary_search(&id).is_ok();
    let removed_at: Vec<DVec2> = seeds
        .seeds
        .iter()
        .filter(|s| removed(s.id))
        .map(|s| s.uv)
        .collect();
    seeds.seeds.retain(|s| !removed(s.id));
    for s in &mut seeds.seeds {
        if let Some(m) = repair::move_of(&r.moves, s.id) {
            s.uv = m.uv;
        }
    }
    let mut flat = ornament::flat_ornament(&job.ornament, &seeds);
    flat.moves = r.moves.iter().map(|m| (m.ornament_uv, m.uv)).collect();
    flat.removed = removed_at;
    flat
}

/// Per seed id, the panel it became (label, and whether the gate rejects it).
fn seed_panels(outcome: &Outcome) -> Vec<Option<ornament_svg::SeedPanel>> {
    let mesh = &outcome.planarized.mesh;
    let seeds = mesh.panels.iter().map(|p| p.seed + 1).max().unwrap_or(0);
    let mut out = vec![None; seeds];
    for p in &mesh.panels {
        out[p.seed] = Some(ornament_svg::SeedPanel {
            label: panel_label(p.id),
            rejected: !outcome.gate.is_buildable(p.id),
        });
    }
    out
}

/// Writes a new file, refusing to overwrite one.
fn write_new_file(path: &Path, text: &str) -> Result<(), PipelineError> {
    use std::io::Write;
    let io = |source| {
        PipelineError::Output(OutputError::Io {
            path: path.to_path_buf(),
            source,
        })
    };
    let mut f = match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            return Err(PipelineError::Exists {
                path: path.to_path_buf(),
            })
        }
        Err(e) => return Err(io(e)),
    };
    f.write_all(text.as_bytes()).map_err(io)
}

/// The quality figures of every strategy, for `check --compare`.
pub fn compare(job: &Job) -> Result<Vec<(NeighbourStrategy, Outcome)>, PipelineError> {
    NeighbourStrategy::ALL
        .into_iter()
        .map(|s| {
            let options = Options {
                stop: Stop::AfterPlates,
                neighbours: Some(s),
                ..Options::default()
            };
            run(job, &options, &|_| {}).map(|o| (s, o))
        })
        .collect()
}

/// A few lines saying what a run produced.
pub fn summary_lines(outcome: &Outcome) -> Vec<String> {
    let mesh = &outcome.planarized.mesh;
    let mut lines = vec![format!(
        "{}: {} seeds, {} panels, {} vertices, {} edges ({} neighbours)",
        outcome.name,
        outcome.seeds.seeds.len(),
        mesh.panels.len(),
        mesh.vertices.len(),
        mesh.edges.len(),
        outcome.strategy.name()
    )];
    if let Some(p) = &outcome.plates {
        let s = &p.summary;
        // Four significant digits: a 1:20 model's 0.2 m² and 0.45 kg read as well as a
        // shell's 4,106 kg.
        lines.push(format!(
            "plates: {} mm {}, {} m², {} m³, {} kg, {}",
            s.thickness_mm,
            s.material,
            format_figure(s.area_outer_m2),
            format_figure(s.volume_m3),
            format_figure(s.mass_kg),
            bevel_text(s)
        ));
    }
    if let Some(r) = &outcome.repair {
        lines.push(repair_line(r));
    }
    let rejected = outcome.gate.rejected_count();
    if rejected > 0 {
        lines.push(format!(
            "unbuildable: {rejected} of {} panels, not nested and not cut (see unbuildable-panel)",
            mesh.panels.len()
        ));
    }
    if let Some(l) = &outcome.layout {
        let s = &l.summary;
        lines.push(format!(
            "nesting: {} sheets (lower bound {}), utilization {:.1} %",
            s.sheets_used,
            s.lower_bound,
            100.0 * s.utilization
        ));
    }
    lines
}

/// What the repair did, in one line: panels mended, seeds moved (how far, in seed spacings)
/// and removed, and what is left.
fn repair_line(r: &repair::RepairReport) -> String {
    if r.unbuildable_before == 0 {
        return "repair: every panel buildable, no seed moved".to_string();
    }
    format!(
        "repair: {} of {} unbuildable panels repaired; {} seeds moved (max {:.3}, mean {:.3} \
         spacings), {} removed; {} left",
        r.panels_repaired,
        r.unbuildable_before,
        r.seeds_moved,
        r.max_move,
        r.mean_move,
        r.seeds_removed,
        r.unbuildable_left
    )
}

/// The repair's moves and removals as `[[ornament.adjust]]` entries (du, dv in the job's own
/// uv units), so a designer can take them into the job and turn the repair off; empty without
/// a repair that changed anything.
pub fn repair_adjust_lines(job: &Job, outcome: &Outcome) -> Vec<String> {
    let Some(r) = &outcome.repair else {
        return Vec::new();
    };
    if r.moves.is_empty() && r.removed.is_empty() {
        return Vec::new();
    }
    let scale = job.surface.uv_scale;
    let mut lines = vec![format!(
        "# [planarize] repair of {:?}: {} seeds moved, {} removed. Add these to the job's \
         [ornament] and the repair has nothing left to do.",
        job.meta.name, r.seeds_moved, r.seeds_removed
    )];
    let mut entries: Vec<(usize, Vec<String>)> = r
        .moves
        .iter()
        .map(|m| {
            let d = (m.uv - m.ornament_uv) / scale;
            (
                m.id,
                vec![format!("du = {:?}", d.x), format!("dv = {:?}", d.y)],
            )
        })
        .chain(
            r.removed
                .iter()
                .map(|&id| (id, vec!["remove = true".to_string()])),
        )
        .collect();
    entries.sort_by_key(|(id, _)| *id);
    for (id, keys) in entries {
        lines.push(String::new());
        lines.push("[[ornament.adjust]]".to_string());
        lines.push(format!("id = {id}"));
        lines.extend(keys);
    }
    lines
}

/// The bevels as the summary and the cover state them: the interior range, the boundary range
/// and the steepest tilt, or that every cut is square.
pub fn bevel_text(s: &fabricate::PlateSummary) -> String {
    if s.joint == Joint::Square.name() {
        return "square joints: every cut at 0°".to_string();
    }
    format!(
        "bevels interior {:.1}°–{:.1}°, boundary {:.1}°–{:.1}°, saw tilt up to {:.1}°",
        s.bevel_deg[0],
        s.bevel_deg[2],
        s.boundary_bevel_deg[0],
        s.boundary_bevel_deg[2],
        s.max_tilt_deg
    )
}

/// Longest diagnostic message the command prints whole; report.json has every one in full.
const MAX_PRINTED_MESSAGE: usize = 600;

/// Diagnostics of one code the command prints before it counts the rest: a sheet too small for
/// every panel makes one error per panel, and a screenful of near-identical lines hides the
/// others.
const MAX_PRINTED_PER_CODE: usize = 3;

/// The diagnostics as the command prints them (on stderr), errors only when `errors_only`: one
/// line each, a long message cut short, and past [`MAX_PRINTED_PER_CODE`] of a code one line
/// counting the rest. report.json has every one in full.
pub fn diagnostic_lines(diagnostics: &[Diagnostic], errors_only: bool) -> Vec<String> {
    let shown: Vec<&Diagnostic> = diagnostics
        .iter()
        .filter(|d| !errors_only || d.level == Level::Error)
        .collect();
    let mut per_code: Vec<(&str, Level, usize)> = Vec::new();
    let mut lines = Vec::new();
    for d in &shown {
        let seen = match per_code
            .iter_mut()
            .find(|(c, l, _)| *c == d.code && *l == d.level)
        {
            Some(entry) => {
                entry.2 += 1;
                entry.2
            }
            None => {
                per_code.push((d.code.as_str(), d.level, 1));
                1
            }
        };
        if seen <= MAX_PRINTED_PER_CODE {
            lines.push(diagnostic_line(d));
        }
    }
    for (code, level, n) in per_code {
        if n > MAX_PRINTED_PER_CODE {
            lines.push(format!(
                "{} {code}: … and {} more (every one in report.json)",
                level.name(),
                n - MAX_PRINTED_PER_CODE
            ));
        }
    }
    lines
}

fn diagnostic_line(d: &Diagnostic) -> String {
    let mut message = d.message.clone();
    if let Some((cut, _)) = message.char_indices().nth(MAX_PRINTED_MESSAGE) {
        message.truncate(cut);
        message.push_str(" … (all of it in report.json)");
    }
    format!("{} {}: {}", d.level.name(), d.code, message)
}

/// The wall time per stage as table lines (`--timings`), with the output writing's when given.
pub fn timing_lines(outcome: &Outcome, write_ms: Option<f64>) -> Vec<String> {
    let mut lines = vec![format!("{:<12} {:>10}", "stage", "ms")];
    let rows: Vec<(&str, f64)> = outcome
        .timings
        .iter()
        .copied()
        .chain(write_ms.map(|ms| ("write", ms)))
        .collect();
    for (stage, ms) in &rows {
        lines.push(format!("{stage:<12} {ms:>10.1}"));
    }
    let total: f64 = rows.iter().map(|(_, ms)| ms).sum();
    lines.push(format!("{:<12} {total:>10.1}", "total"));
    lines
}

/// The quality figures of one run as a two-column table.
pub fn quality_table(outcome: &Outcome) -> Vec<String> {
    let all = flatten(&quality_value(outcome));
    let empty = empty_groups(std::slice::from_ref(&all));
    let rows: Vec<&(String, String)> = all
        .iter()
        .filter(|(k, _)| !empty.iter().any(|g| k.starts_with(g.as_str())))
        .collect();
    let mut lines = summary_lines(outcome);
    let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
    lines.extend(rows.iter().map(|(k, v)| format!("{k:<width$}  {v}")));
    lines
}

/// The quality figures of several runs side by side, one column per strategy. Curvature
/// classes with no panels in any run are left out.
pub fn compare_table(rows: &[(NeighbourStrategy, Outcome)]) -> Vec<String> {
    let columns: Vec<Vec<(String, String)>> = rows
        .iter()
        .map(|(_, o)| flatten(&quality_value(o)))
        .collect();
    let Some(first) = columns.first() else {
        return Vec::new();
    };
    let empty = empty_groups(&columns);
    let shown: Vec<usize> = (0..first.len())
        .filter(|&i| !empty.iter().any(|g| first[i].0.starts_with(g.as_str())))
        .collect();
    let width = shown.iter().map(|&i| first[i].0.len()).max().unwrap_or(0);
    let mut header = format!("{:<width$}", "figure");
    for (s, _) in rows {
        header.push_str(&format!("  {:>14}", s.name()));
    }
    let mut lines = vec![header];
    for i in shown {
        let mut line = format!("{:<width$}", first[i].0);
        for col in &columns {
            let v = col.get(i).map_or("", |(_, v)| v.as_str());
            line.push_str(&format!("  {v:>14}"));
        }
        lines.push(line);
    }
    lines
}

/// The `group.` prefixes whose `group.panels` is 0 in every column.
fn empty_groups(columns: &[Vec<(String, String)>]) -> Vec<String> {
    let Some(first) = columns.first() else {
        return Vec::new();
    };
    first
        .iter()
        .filter_map(|(k, _)| k.strip_suffix(".panels"))
        .filter(|group| {
            let key = format!("{group}.panels");
            columns
                .iter()
                .all(|c| c.iter().any(|(k, v)| *k == key && v == "0"))
        })
        .map(|group| format!("{group}."))
        .collect()
}

/// The figures `check` prints: the quality block, what the neighbour passes did and, with
/// plates, the plate summary. Every strategy gets the same keys, so `--compare` lines up.
fn quality_value(outcome: &Outcome) -> Value {
    let p = &outcome.planarized;
    let mut value = serde_json::to_value(&p.quality).unwrap_or(Value::Null);
    let Value::Object(map) = &mut value else {
        return value;
    };
    let untangle_peels: usize = p.neighbour_stats.phases.iter().map(|ph| ph.peeled).sum();
    map.insert(
        "neighbours".to_string(),
        serde_json::json!({
            "flips": p.neighbour_stats.flips,
            "hull_peels": untangle_peels + p.tpi_stats.peeled,
            "round_cap_hit": p.neighbour_stats.round_cap_hit,
        }),
    );
    if let Some(plates) = &outcome.plates {
        let summary = serde_json::to_value(&plates.summary).unwrap_or(Value::Null);
        map.insert("plates".to_string(), summary);
    }
    value
}

/// (dotted key, printed value) for every scalar in a JSON tree, in key order.
fn flatten(value: &Value) -> Vec<(String, String)> {
    let mut out = Vec::new();
    flatten_into(value, String::new(), &mut out);
    out
}

fn flatten_into(value: &Value, key: String, out: &mut Vec<(String, String)>) {
    let join = |k: &str| {
        if key.is_empty() {
            k.to_string()
        } else {
            format!("{key}.{k}")
        }
    };
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                flatten_into(v, join(k), out);
            }
        }
        Value::Array(items) => {
            let text: Vec<String> = items.iter().map(compact).collect();
            out.push((key, text.join(" ")));
        }
        _ => out.push((key, compact(value))),
    }
}

fn compact(value: &Value) -> String {
    match value {
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => format_figure(x),
            _ => n.to_string(),
        },
        Value::String(s) => s.clone(),
        Value::Null => "-".to_string(),
        other => other.to_string(),
    }
}

/// Four significant digits, without trailing noise.
fn format_figure(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let magnitude = x.abs().log10().floor();
    if !(-3.0..6.0).contains(&magnitude) {
        return format!("{x:.3e}");
    }
    let decimals = (3.0 - magnitude).max(0.0) as usize;
    format!("{x:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn many_diagnostics_of_one_code_are_counted_past_the_first_few() {
        let d = |level, code: &str, n: usize| Diagnostic::new(level, code, format!("panel {n}"));
        let mut all: Vec<Diagnostic> = (0..120)
            .map(|n| d(Level::Error, "panel-fits-no-sheet", n))
            .collect();
        all.insert(1, d(Level::Warning, "far-vertex", 0));
        let lines = diagnostic_lines(&all, false);
        assert_eq!(lines.len(), MAX_PRINTED_PER_CODE + 2, "{lines:?}");
        assert_eq!(lines[0], "error panel-fits-no-sheet: panel 0");
        assert_eq!(lines[1], "warning far-vertex: panel 0");
        assert_eq!(
            lines.last().unwrap(),
            "error panel-fits-no-sheet: … and 117 more (every one in report.json)"
        );
        let errors = diagnostic_lines(&all, true);
        assert!(errors.iter().all(|l| l.starts_with("error")), "{errors:?}");
        assert_eq!(errors.len(), MAX_PRINTED_PER_CODE + 1);
    }

    #[test]
    fn figures_print_with_four_significant_digits() {
        assert_eq!(format_figure(0.0), "0");
        assert_eq!(format_figure(1.23456), "1.235");
        assert_eq!(format_figure(1234.6), "1235");
        assert_eq!(format_figure(1.5e-7), "1.500e-7");
    }

    #[test]
    fn flatten_walks_objects_in_order() {
        let v: Value = serde_json::json!({"a": {"b": 1, "c": [1, 2]}, "d": "x"});
        let rows = flatten(&v);
        assert_eq!(
            rows,
            vec![
                ("a.b".to_string(), "1".to_string()),
                ("a.c".to_string(), "1 2".to_string()),
                ("d".to_string(), "x".to_string()),
            ]
        );
    }
}
