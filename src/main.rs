//! The `plateshell` command: parse arguments, call the library, print, exit.
//!
//! Exit codes: 0 success; 1 the run finished but found error-level problems (every output is
//! still written); 2 bad usage, bad input or an I/O failure (nothing is written).

use clap::{Args, Parser, Subcommand};
use plateshell::export::folder::{OutputError, OutputFolder, Replace};
use plateshell::job::{NeighbourStrategy, RepairSpec};
use plateshell::nest::Progress;
use plateshell::pipeline::{self, Options, Stop};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const EXAMPLES: &str = "\
Examples:
  plateshell run samples/pavilion.toml -o out/pavilion
  plateshell check samples/saddle-roof.toml --compare
  plateshell init --template dome my-shell.toml
  plateshell nest parts.json -o out/parts --time-limit 30";

/// Turns a freeform surface and a 2D ornament into a buildable shell of planar plates.
#[derive(Parser)]
#[command(name = "plateshell", version, about, after_help = EXAMPLES)]
struct Cli {
    /// Print nothing but errors.
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every stage of a job and write all outputs to DIR.
    #[command(after_help = "Example:\n  plateshell run samples/pavilion.toml -o out/pavilion")]
    Run(RunArgs),
    /// Run up to the panels and print the quality figures (the fast design loop).
    #[command(after_help = "Examples:\n  plateshell check samples/pavilion.toml\n  \
                            plateshell check samples/saddle-roof.toml --compare -o out/saddle")]
    Check(CheckArgs),
    /// Write a starter job file from a template.
    #[command(after_help = "Example:\n  plateshell init --template saddle roof.toml")]
    Init(InitArgs),
    /// Nest any parts given as a jagua-rs ExtBPInstance JSON; writes DIR/solution.json and
    /// DIR/sheet-001.svg ….
    #[command(after_help = "Example:\n  plateshell nest parts.json -o out/parts --time-limit 30")]
    Nest(NestArgs),
}

#[derive(Args)]
struct NestArgs {
    /// The instance (jagua-rs ExtBPInstance JSON).
    instance: PathBuf,
    /// Output folder [default: out/<instance name>].
    #[arg(short, long, value_name = "DIR")]
    output: Option<PathBuf>,
    /// Wall-clock cap of the search, seconds.
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = parse_seconds)]
    time_limit: f64,
    /// Search seed.
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// Replace the output folder even if it holds files plateshell did not write (never one
    /// that holds the job's own input files).
    #[arg(long)]
    force: bool,
}

#[derive(Args)]
struct RunArgs {
    /// The job file (TOML).
    job: PathBuf,
    /// Output folder [default: out/<job name>].
    #[arg(short, long, value_name = "DIR")]
    output: Option<PathBuf>,
    /// Override `[planarize] neighbours`.
    #[arg(long, value_name = "STRATEGY", value_parser = parse_strategy)]
    neighbours: Option<NeighbourStrategy>,
    /// Repair unbuildable panels by moving seeds (as `[planarize] repair = true`, when the job
    /// leaves repair off).
    #[arg(long)]
    repair: bool,
    /// Print the wall time per stage and add `timings_ms` to report.json (which then differs
    /// between runs).
    #[arg(long)]
    timings: bool,
    /// Replace the output folder even if it holds files plateshell did not write (never one
    /// that holds the job's own input files).
    #[arg(long)]
    force: bool,
}

#[derive(Args)]
struct CheckArgs {
    /// The job file (TOML).
    job: PathBuf,
    /// Also write model.json, report.json, ornament.svg and shell.obj to DIR.
    #[arg(short, long, value_name = "DIR")]
    output: Option<PathBuf>,
    /// Override `[planarize] neighbours`.
    #[arg(long, value_name = "STRATEGY", value_parser = parse_strategy, conflicts_with = "compare")]
    neighbours: Option<NeighbourStrategy>,
    /// Run all five neighbour strategies and print their quality side by side.
    #[arg(long)]
    compare: bool,
    /// Repair unbuildable panels by moving seeds (as `[planarize] repair = true`, when the job
    /// leaves repair off).
    #[arg(long, conflicts_with = "compare")]
    repair: bool,
    /// Print the repair's moves as `[[ornament.adjust]]` entries for the job file (turns
    /// `--repair` on).
    #[arg(long, conflicts_with = "compare")]
    repair_adjust: bool,
    /// Replace the output folder even if it holds files plateshell did not write (never one
    /// that holds the job's own input files).
    #[arg(long)]
    force: bool,
}

#[derive(Args)]
struct InitArgs {
    /// Template name (see --list).
    #[arg(short, long, default_value = "dome")]
    template: String,
    /// List the templates and exit.
    #[arg(long)]
    list: bool,
    /// Where to write the job [default: <template>.toml]. An existing file is never
    /// overwritten.
    path: Option<PathBuf>,
}

fn parse_strategy(s: &str) -> Result<NeighbourStrategy, String> {
    NeighbourStrategy::ALL
        .into_iter()
        .find(|k| k.name() == s)
        .ok_or_else(|| format!("unknown strategy {s:?} (uv, tangent, paper, curvature, exact)"))
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t >= 0.0 => Ok(t),
        _ => Err(format!("{s:?} is not a time in seconds ≥ 0")),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let quiet = cli.quiet;
    let result = match cli.command {
        Command::Run(a) => run(a, quiet),
        Command::Check(a) => check(a, quiet),
        Command::Init(a) => init(a, quiet),
        Command::Nest(a) => nest(a, quiet),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // One line, whatever a path or key in it holds.
            eprintln!(
                "plateshell: {}",
                plateshell::diagnostics::one_line(&e.to_string())
            );
            ExitCode::from(2)
        }
    }
}

fn default_output(job: &Path) -> PathBuf {
    let stem = job
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "job".to_string());
    Path::new("out").join(stem)
}

/// The output folder `dir`, refused when it holds what plateshell did not write (unless
/// `force`) or any of `inputs`.
fn output_folder(dir: &Path, force: bool, inputs: &[PathBuf]) -> Result<OutputFolder, OutputError> {
    OutputFolder::create_replacing(dir, Replace { force, inputs })
}

fn run(a: RunArgs, quiet: bool) -> Result<ExitCode, pipeline::PipelineError> {
    let job = plateshell::job::load(&a.job)?;
    let interrupt = interrupt_on_ctrl_c(quiet);
    let options = Options {
        stop: Stop::Everything,
        neighbours: a.neighbours,
        repair: a.repair.then(RepairSpec::default),
        timings: a.timings,
        interrupt: Some(&interrupt),
    };
    let dir = a.output.unwrap_or_else(|| default_output(&a.job));
    let folder = output_folder(&dir, a.force, &job.inputs)?;
    let bar = ProgressBar::new(quiet);
    let outcome = pipeline::run(&job, &options, &|p| bar.show(&p))?;
    bar.finish();
    let write_ms = pipeline::write_outputs(folder, &job, &outcome, &options)?;
    print_diagnostics(&outcome, quiet);
    if !quiet {
        print_lines(&pipeline::summary_lines(&outcome));
        if a.timings {
            print_lines(&pipeline::timing_lines(&outcome, Some(write_ms)));
        }
        print_lines(&[format!("wrote {}", dir.display())]);
    }
    Ok(exit_code(&outcome))
}

fn check(a: CheckArgs, quiet: bool) -> Result<ExitCode, pipeline::PipelineError> {
    let job = plateshell::job::load(&a.job)?;
    if a.compare {
        let rows = pipeline::compare(&job)?;
        print_lines(&pipeline::compare_table(&rows));
        return Ok(ExitCode::SUCCESS);
    }
    let options = Options {
        stop: Stop::AfterPlates,
        neighbours: a.neighbours,
        repair: (a.repair || a.repair_adjust).then(RepairSpec::default),
        timings: false,
        interrupt: None,
    };
    let folder = a
        .output
        .as_deref()
        .map(|dir| output_folder(dir, a.force, &job.inputs))
        .transpose()?;
    let outcome = pipeline::run(&job, &options, &|_| {})?;
    if let Some(folder) = folder {
        pipeline::write_outputs(folder, &job, &outcome, &options)?;
    }
    print_diagnostics(&outcome, quiet);
    if !quiet {
        print_lines(&pipeline::quality_table(&outcome));
        if let Some(dir) = &a.output {
            print_lines(&[format!("wrote {}", dir.display())]);
        }
    }
    if a.repair_adjust {
        print_lines(&pipeline::repair_adjust_lines(&job, &outcome));
    }
    Ok(exit_code(&outcome))
}

/// A flag the first Ctrl-C sets: the nesting then stops after its current iteration and the
/// run writes the best layout found so far (marked interrupted). A second Ctrl-C aborts at
/// once, as without the handler. Without a handler (none could be installed) the flag stays
/// clear and Ctrl-C aborts.
fn interrupt_on_ctrl_c(quiet: bool) -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let seen = Arc::clone(&flag);
    let _ = ctrlc::set_handler(move || {
        if seen.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        if !quiet {
            eprintln!(
                "\nplateshell: stopping the nesting with the best layout so far (Ctrl-C again aborts)"
            );
        }
    });
    flag
}

/// The run's diagnostics on stderr, where a user looks for problems (`> log` keeps the
/// results); with `quiet` the errors only.
fn print_diagnostics(outcome: &pipeline::Outcome, quiet: bool) {
    let lines = pipeline::diagnostic_lines(&outcome.diagnostics(), quiet);
    let mut err = std::io::stderr().lock();
    for line in lines {
        if writeln!(err, "{line}").is_err() {
            return;
        }
    }
}

fn exit_code(outcome: &pipeline::Outcome) -> ExitCode {
    if outcome.has_errors() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn init(a: InitArgs, quiet: bool) -> Result<ExitCode, pipeline::PipelineError> {
    use plateshell::job::{template, template_names as names, TEMPLATES};
    if a.list {
        let lines: Vec<String> = TEMPLATES
            .iter()
            .map(|t| format!("{:<10} {}", t.name, t.about))
            .collect();
        print_lines(&lines);
        return Ok(ExitCode::SUCCESS);
    }
    let t = template(&a.template).ok_or_else(|| pipeline::PipelineError::UnknownTemplate {
        name: a.template.clone(),
        names: names(),
    })?;
    let path = a
        .path
        .unwrap_or_else(|| PathBuf::from(format!("{}.toml", a.template)));
    let files = t.files(&path);
    pipeline::write_new_files(&files)?;
    if !quiet {
        let written: Vec<String> = files.iter().map(|(p, _)| p.display().to_string()).collect();
        print_lines(&[format!(
            "wrote {} (template {}); next: plateshell check {}, then plateshell run {}",
            written.join(" and "),
            a.template,
            path.display(),
            path.display()
        )]);
    }
    Ok(ExitCode::SUCCESS)
}

fn nest(a: NestArgs, quiet: bool) -> Result<ExitCode, pipeline::PipelineError> {
    let dir = a.output.unwrap_or_else(|| default_output(&a.instance));
    let folder = output_folder(&dir, a.force, std::slice::from_ref(&a.instance))?;
    let bar = ProgressBar::new(quiet);
    let interrupt = interrupt_on_ctrl_c(quiet);
    let result =
        pipeline::nest_instance_file(&a.instance, a.time_limit, a.seed, Some(&interrupt), &|p| {
            bar.show(&p)
        })?;
    bar.finish();
    pipeline::write_instance_outputs(folder, &result)?;
    // Results on stdout; warnings and errors on stderr, the errors even with --quiet.
    let (notes, results): (Vec<String>, Vec<String>) = pipeline::instance_lines(&result)
        .into_iter()
        .partition(|l| l.starts_with("warning ") || l.starts_with("error "));
    for line in notes.iter().filter(|l| !quiet || l.starts_with("error ")) {
        eprintln!("{line}");
    }
    if !quiet {
        print_lines(&results);
        print_lines(&[format!("wrote {}", dir.display())]);
    }
    Ok(if result.unplaced.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// How often the nesting progress is redrawn while the search has nothing new to report, ms.
const PROGRESS_TICK_MS: u64 = 250;

/// The nesting progress on stderr: elapsed time, iterations, sheets and utilization. Hidden
/// with --quiet or when stderr is not a terminal.
struct ProgressBar(Option<indicatif::ProgressBar>);

impl ProgressBar {
    fn new(quiet: bool) -> Self {
        if quiet {
            return ProgressBar(None);
        }
        let bar = indicatif::ProgressBar::new(0);
        let style = indicatif::ProgressStyle::with_template(
            "nesting [{elapsed_precise}] {bar:30} {pos}/{len} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        bar.set_style(style);
        // The construction reports once it has a layout (seconds on a few hundred small
        // panels): until then the clock ticks on its own, so the run is seen to be working.
        bar.set_message("building the first layout");
        bar.enable_steady_tick(std::time::Duration::from_millis(PROGRESS_TICK_MS));
        ProgressBar(Some(bar))
    }

    fn show(&self, p: &Progress) {
        if let Some(bar) = &self.0 {
            bar.set_length(p.max_iterations as u64);
            bar.set_position(p.iteration as u64);
            bar.set_message(format!(
                "{} sheets, {:.1} % used",
                p.sheets,
                100.0 * p.utilization
            ));
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}

/// Prints lines to stdout; a closed pipe (`| head`) is not an error.
fn print_lines(lines: &[String]) {
    let mut out = std::io::stdout().lock();
    for line in lines {
        if writeln!(out, "{line}").is_err() {
            return;
        }
    }
}
