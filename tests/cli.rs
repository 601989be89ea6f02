//! End-to-end tests of the `plateshell` binary: samples, determinism, init, help and bad input.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn plateshell(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_plateshell"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the plateshell binary runs")
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn sample(name: &str) -> String {
    repo().join("samples").join(name).display().to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Every job in samples/ (so a new sample is covered without editing this list).
fn samples() -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(repo().join("samples"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 4, "{names:?}");
    names
}

/// report.json accounts for every seed and every panel (docs/outputs.md: Conservation).
fn assert_conservation(name: &str, report: &serde_json::Value) {
    let c = &report["counts"];
    let n = |k: &str| {
        c[k].as_u64()
            .unwrap_or_else(|| panic!("{name}: counts.{k} missing: {c}"))
    };
    assert_eq!(
        n("panels") + n("seeds_in_diagnostics") + n("seeds_unaccounted"),
        n("seeds"),
        "{name}: {c}"
    );
    assert_eq!(n("seeds_unaccounted"), 0, "{name}: {c}");
    if report.get("nesting").is_some() {
        assert_eq!(
            n("panels_on_sheets") + n("panels_in_diagnostics") + n("panels_unaccounted"),
            n("panels"),
            "{name}: {c}"
        );
        assert_eq!(n("panels_unaccounted"), 0, "{name}: {c}");
        let on_sheets: u64 = report["nesting"]["utilization_per_sheet"]
            .as_array()
            .map_or(0, |a| a.len() as u64);
        assert_eq!(
            on_sheets,
            report["nesting"]["sheets_used"].as_u64().unwrap()
        );
    }
}

#[test]
fn every_sample_runs_and_reruns_byte_identically() {
    let tmp = tempfile::tempdir().unwrap();
    for name in samples() {
        let name = name.as_str();
        let a = tmp.path().join(format!("{name}-a"));
        let b = tmp.path().join(format!("{name}-b"));
        for dir in [&a, &b] {
            let o = plateshell(
                &["run", &sample(name), "-o", dir.to_str().unwrap()],
                tmp.path(),
            );
            assert!(o.status.success(), "{name}: {}", stderr(&o));
        }
        let (ta, tb) = (common::tree(&a, false), common::tree(&b, false));
        let names: Vec<_> = ta.iter().map(|(p, _)| p.display().to_string()).collect();
        for want in ["model.json", "report.json", "ornament.svg", "shell.obj"] {
            assert!(
                names.iter().any(|n| n == want),
                "{name}: no {want} in {names:?}"
            );
        }
        assert_eq!(ta, tb, "{name}: two runs differ");
        let model: serde_json::Value =
            serde_json::from_slice(&fs::read(a.join("model.json")).unwrap()).unwrap();
        assert_eq!(model["format"], "plateshell-model");
        assert_eq!(model["version"], 1);
        assert!(!model["panels"].as_array().unwrap().is_empty());
        assert_eq!(model["panels"][0]["label"], "P-0001");
        assert_eq!(model["edges"][0]["label"], "E-0001");
        let report: serde_json::Value =
            serde_json::from_slice(&fs::read(a.join("report.json")).unwrap()).unwrap();
        assert_conservation(name, &report);
        // Every panel of model.json is on exactly one sheet of nest.json.
        if let Ok(nest) = fs::read(a.join("nest.json")) {
            let nest: serde_json::Value = serde_json::from_slice(&nest).unwrap();
            let mut placed: Vec<u64> = nest["sheets"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|s| s["panels"].as_array().unwrap().iter())
                .map(|p| p.as_u64().unwrap())
                .collect();
            placed.sort_unstable();
            let panels = model["panels"].as_array().unwrap().len() as u64;
            assert_eq!(placed, (0..panels).collect::<Vec<_>>(), "{name}");
        }
    }
}

#[test]
fn check_prints_quality_and_compare_prints_five_strategies() {
    let tmp = tempfile::tempdir().unwrap();
    let o = plateshell(&["check", &sample("saddle-roof.toml")], tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("panels"), "{}", stdout(&o));
    assert_eq!(
        fs::read_dir(tmp.path()).unwrap().count(),
        0,
        "check without -o wrote files"
    );

    let o = plateshell(
        &["check", &sample("saddle-roof.toml"), "--compare"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let header = stdout(&o).lines().next().unwrap_or_default().to_string();
    for s in ["uv", "tangent", "paper", "curvature", "exact"] {
        assert!(header.contains(s), "{header}");
    }
    // Every figure, the neighbour passes' counts included, has a value for each strategy.
    let out = stdout(&o);
    for key in [
        "all.non_simple",
        "neighbours.flips",
        "neighbours.hull_peels",
    ] {
        let line = out.lines().find(|l| l.starts_with(key));
        assert!(
            line.is_some_and(|l| l.split_whitespace().count() == 6),
            "{key}: {line:?}"
        );
    }
}

#[test]
fn timings_are_opt_in() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("t");
    let job = sample("ellipsoid-cap.toml");
    let o = plateshell(
        &["run", &job, "-o", dir.to_str().unwrap(), "--timings"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("planarize"));
    let report = fs::read_to_string(dir.join("report.json")).unwrap();
    assert!(report.contains("timings_ms"));
    let o = plateshell(&["run", &job, "-o", dir.to_str().unwrap()], tmp.path());
    assert!(o.status.success());
    assert!(!fs::read_to_string(dir.join("report.json"))
        .unwrap()
        .contains("timings_ms"));
}

#[test]
fn init_writes_each_template_which_then_checks_and_never_overwrites() {
    let tmp = tempfile::tempdir().unwrap();
    let list = plateshell(&["init", "--list"], tmp.path());
    let names: Vec<String> = stdout(&list)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect();
    assert!(names.len() >= 3, "{names:?}");
    for name in &names {
        let file = format!("{name}.toml");
        let o = plateshell(&["init", "--template", name, &file], tmp.path());
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let o = plateshell(&["check", &file], tmp.path());
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let again = plateshell(&["init", "--template", name, &file], tmp.path());
        assert_eq!(again.status.code(), Some(2));
        assert!(stderr(&again).contains("already exists"));
    }
    let o = plateshell(&["init", "--template", "nope"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn version_and_help_with_examples() {
    let tmp = tempfile::tempdir().unwrap();
    let v = plateshell(&["--version"], tmp.path());
    assert!(stdout(&v).starts_with("plateshell "));
    let h = plateshell(&["--help"], tmp.path());
    assert!(stdout(&h).contains("Examples:"));
    assert!(stdout(&h).contains("plateshell run samples/pavilion.toml"));
}

/// Writes `job` to a temp folder and runs `run` on it: exit 2, one line naming `needles`,
/// nothing written.
fn assert_refused(job: &str, needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("job.toml");
    fs::write(&path, job).unwrap();
    let out = tmp.path().join("out");
    let o = plateshell(
        &["run", "job.toml", "-o", out.to_str().unwrap()],
        tmp.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{job}\n{err}");
    assert!(err.starts_with("plateshell: "), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "{err:?} lacks {n:?}");
    }
    let left: Vec<_> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("job.toml")],
        "files left behind"
    );
}

const GOOD_SURFACE: &str = "[surface]\ntype = \"sphere\"\nradius = 5.0\n";

#[test]
fn bad_jobs_are_refused_with_one_line_naming_the_problem() {
    assert_refused("[surface\ntype = 1", &["job.toml:1:"]);
    assert_refused(
        &format!("{GOOD_SURFACE}colour = 3\n"),
        &["job.toml:", "colour"],
    );
    assert_refused(
        "[surface]\ntype = \"sphere\"\nradius = \"big\"\n",
        &["job.toml:3:"],
    );
    assert_refused(
        "[surface]\ntype = \"sphere\"\nradius = -1.0\n",
        &["surface.radius", "-1"],
    );
    assert_refused(
        "[surface]\ntype = \"sphere\"\nradius = nan\n",
        &["surface.radius", "NaN"],
    );
    assert_refused("[surface]\ntype = \"blob\"\n", &["job.toml:", "blob"]);
    assert_refused(
        &format!("{GOOD_SURFACE}[surface.domain]\nu = [10.0, -10.0]\nv = [0.0, 45.0]\n"),
        &["surface.domain.u"],
    );
    assert_refused(
        &format!("{GOOD_SURFACE}[surface.domain]\nu = [0.0, 10.0]\nv = [0.0, 95.0]\n"),
        &["surface.domain.v", "95"],
    );
    assert_refused(
        "[surface]\ntype = \"height_field\"\nexpr = \"x*q\"\n",
        &["surface.expr"],
    );
    assert_refused(
        &format!("{GOOD_SURFACE}[planarize]\nneighbours = \"magic\"\n"),
        &["job.toml:", "magic"],
    );
    assert_refused(
        &format!("{GOOD_SURFACE}[planarize]\nanisotropy_clamp = 0.0\n"),
        &["planarize.anisotropy_clamp", "0"],
    );
    assert_refused(
        "[job]\nunits = \"ft\"\n[surface]\ntype = \"sphere\"\nradius = 1.0\n",
        &["ft"],
    );
    assert_refused(
        &format!("{GOOD_SURFACE}[fabricate]\nthickness = 3\n"),
        &["thickness"],
    );
}

#[test]
fn a_missing_job_file_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let o = plateshell(&["run", "nowhere.toml"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nowhere.toml"));
}

#[test]
fn an_output_path_that_is_a_file_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    fs::write(tmp.path().join("taken"), b"x").unwrap();
    let o = plateshell(
        &["run", &sample("saddle-roof.toml"), "-o", "taken"],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("taken"));
    assert_eq!(fs::read(tmp.path().join("taken")).unwrap(), b"x");
}

/// A job quick enough to run many times: a small dome, panels only.
const SMALL_JOB: &str = "[job]\nname = \"Small\"\nunits = \"m\"\n[surface]\ntype = \"sphere\"\n\
radius = 5.0\n[surface.domain]\nu = [-40.0, 40.0]\nv = [20.0, 60.0]\n[ornament]\ncells = [4, 3]\n";

#[test]
fn output_folders_never_lose_what_plateshell_did_not_write() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("p");
    fs::create_dir(&p).unwrap();
    fs::write(p.join("job.toml"), SMALL_JOB).unwrap();
    fs::write(p.join("notes.txt"), b"x").unwrap();
    // The job's own folder: refused, with or without --force, and nothing touched.
    for force in [false, true] {
        let mut args = vec!["run", "p/job.toml", "-o", "p"];
        if force {
            args.push("--force");
        }
        let o = plateshell(&args, tmp.path());
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("job.toml"), "{}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1);
        assert_eq!(fs::read(p.join("notes.txt")).unwrap(), b"x");
        assert!(p.join("job.toml").exists());
    }
    // A folder of the user's: refused naming the first file; --force replaces it.
    fs::create_dir(tmp.path().join("q")).unwrap();
    fs::write(tmp.path().join("q/notes.txt"), b"x").unwrap();
    let o = plateshell(&["run", "p/job.toml", "-o", "q"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("notes.txt") && stderr(&o).contains("--force"));
    assert!(tmp.path().join("q/notes.txt").exists());
    let o = plateshell(&["run", "p/job.toml", "-o", "q", "--force"], tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!tmp.path().join("q/notes.txt").exists());
    // Its own output is replaced on a rerun; a file added since is not.
    let o = plateshell(&["run", "p/job.toml", "-o", "q"], tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    fs::write(tmp.path().join("q/added.txt"), b"x").unwrap();
    let o = plateshell(&["run", "p/job.toml", "-o", "q"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("added.txt"));
    // `-o .` is refused clearly, not with an OS error.
    let o = plateshell(&["run", "job.toml", "-o", "."], &p);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("current folder"), "{}", stderr(&o));
}

#[test]
fn diagnostics_go_to_stderr_and_quiet_keeps_the_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let job = repo().join("tests/unbuildable/egg-crate.toml");
    let job = job.to_str().unwrap();
    let o = plateshell(&["check", job], tmp.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("all.panels"), "{}", stdout(&o));
    assert!(!stdout(&o).contains("error unbuildable-panel"));
    assert!(stderr(&o).contains("error unbuildable-panel: 9 panels"));
    assert!(stderr(&o).contains("warning far-vertex"));
    let o = plateshell(&["check", job, "-q"], tmp.path());
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stdout(&o), "");
    assert!(stderr(&o).contains("error unbuildable-panel"));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[test]
fn a_title_text_the_font_lacks_is_drawn_as_a_question_mark_with_a_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let job = format!(
        "{SMALL_JOB}[fabricate]\nmaterial = \"clt-3\"\nmax_bevel_deg = 60\n[output.pdf]\n\
         client = \"Stadt Zürich – Hochbau\"\ndrawn_by = \"Жанна\"\n"
    );
    fs::write(tmp.path().join("job.toml"), job).unwrap();
    let o = plateshell(&["check", "job.toml"], tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning pdf-text-replaced: output.pdf.drawn_by: 'Ж' (U+0416)"),
        "{err}"
    );
    assert!(!err.contains("output.pdf.client"), "{err}");
}

#[test]
fn a_surface_read_in_the_wrong_unit_is_warned_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let job = SMALL_JOB.replace("units = \"m\"", "units = \"mm\"")
        + "[fabricate]\nmaterial = \"clt-3\"\n";
    fs::write(tmp.path().join("job.toml"), job).unwrap();
    let o = plateshell(&["check", "job.toml"], tmp.path());
    let err = stderr(&o);
    assert!(
        err.contains("warning implausible-size: the shell is only")
            && err.contains("units = \"mm\""),
        "{err}"
    );
    assert!(err.contains("thicker than half the typical panel"), "{err}");
    // The same shell in metres: no such warning.
    fs::write(tmp.path().join("m.toml"), SMALL_JOB).unwrap();
    let o = plateshell(&["check", "m.toml"], tmp.path());
    assert!(!stderr(&o).contains("implausible-size"), "{}", stderr(&o));
}

/// Ctrl-C during a long nest: the search stops, the best layout so far is written and marked
/// interrupted.
#[test]
fn ctrl_c_during_nesting_writes_the_best_layout_so_far() {
    let tmp = tempfile::tempdir().unwrap();
    let job = saddle_roof_with("max_iterations = 100000\ntime_limit_s = 600");
    fs::write(tmp.path().join("job.toml"), job).unwrap();
    let o = interrupted_after_3_s(&["run", "job.toml", "-o", "out"], tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning nest-interrupted"),
        "{}",
        stderr(&o)
    );
    let report: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("out/report.json")).unwrap())
            .unwrap();
    assert_eq!(report["nesting"]["interrupted"], true);
    assert!(tmp.path().join("out/cut/sheet-001.dxf").exists());
}

/// Runs plateshell with `args` in `cwd`, sends it SIGINT (Ctrl-C) after 3 s and waits for it.
fn interrupted_after_3_s(args: &[&str], cwd: &Path) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_plateshell"))
        .args(args)
        .current_dir(cwd)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(3));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    // Bounded: the search stops after its current iteration.
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        assert!(start.elapsed().as_secs() < 300, "the run did not stop");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    child.wait_with_output().unwrap()
}

/// `plateshell nest` on an instance whose search runs for minutes: Ctrl-C stops it with the
/// best solution so far and a warning.
#[test]
fn ctrl_c_during_an_instance_nest_writes_the_best_solution_so_far() {
    let tmp = tempfile::tempdir().unwrap();
    // Irregular quadrilaterals whose area bound the search does not reach.
    let mut state = 7u64;
    let mut unit = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let items: Vec<serde_json::Value> = (0..60)
        .map(|id| {
            let (w, h) = (100.0 + 300.0 * unit(), 100.0 + 300.0 * unit());
            let skew = 80.0 * unit();
            serde_json::json!({
                "id": id,
                "demand": 2,
                "orientation": { "rotation": { "mode": "stepped", "step": 90 }, "reflection_axes": [] },
                "shape": { "type": "simple_polygon",
                           "data": [[0.0, 0.0], [w, 0.0], [w + skew, h], [skew * 0.3, h * 0.8]] }
            })
        })
        .collect();
    write_instance(tmp.path(), 2.0, items, 100);
    let o = interrupted_after_3_s(
        &["nest", "inst.json", "-o", "out", "--time-limit", "600"],
        tmp.path(),
    );
    assert_nest_wrote(&o, tmp.path(), 0, "warning nest-interrupted");
}

/// Height fields of any depth and length load at once: a 100-term sum, a product of 60
/// factors and `sin` nested 50 deep (each once overflowed the stack or took seconds and GB).
#[test]
fn height_fields_of_any_depth_load_and_run() {
    let tmp = tempfile::tempdir().unwrap();
    let sum = format!("({})/100", vec!["x"; 100].join("+"));
    let product = format!("0.5*{}", vec!["x"; 60].join("*"));
    let nested = format!("0.3*{}x{}", "sin(".repeat(50), ")".repeat(50));
    for expr in [sum, product, nested] {
        let job = format!(
            "[surface]\ntype = \"height_field\"\nexpr = \"{expr}\"\n\
             [surface.domain]\nu = [-1.0, 1.0]\nv = [-1.0, 1.0]\n\
             [ornament]\nlattice = \"hex\"\ncells = [4, 4]\n"
        );
        fs::write(tmp.path().join("job.toml"), job).unwrap();
        let o = plateshell(&["check", "job.toml"], tmp.path());
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{expr}: {:?} {}",
            o.status,
            stderr(&o)
        );
    }
}

/// The time limit bounds the whole nest, the first layout's construction included: a million
/// copies with `--time-limit 2` stop, write what was placed and name the rest (exit 1).
#[test]
fn the_time_limit_bounds_the_construction_of_a_million_copies() {
    let tmp = tempfile::tempdir().unwrap();
    let square = serde_json::json!({ "id": 0, "demand": 1_000_000,
        "orientation": { "rotation": { "mode": "stepped", "step": 90 }, "reflection_axes": [] },
        "shape": { "type": "simple_polygon", "data": [[0, 0], [10, 0], [10, 10], [0, 10]] } });
    write_instance(tmp.path(), 0.0, vec![square], 100_000);
    let o = plateshell(
        &["nest", "inst.json", "-o", "out", "--time-limit", "2", "-q"],
        tmp.path(),
    );
    assert_nest_wrote(
        &o,
        tmp.path(),
        1,
        "were not placed before the time limit ran out",
    );
}

/// A run whose time limit runs out while the first layout is built writes what it placed and
/// names every panel it did not place in an error (exit 1).
#[test]
fn a_run_out_of_time_names_the_panels_it_did_not_place() {
    let tmp = tempfile::tempdir().unwrap();
    let job = saddle_roof_with("max_iterations = 0\ntime_limit_s = 0.000001");
    assert!(job.contains("time_limit_s = 0.000001"));
    fs::write(tmp.path().join("job.toml"), job).unwrap();
    let o = plateshell(&["run", "job.toml", "-o", "out", "-q"], tmp.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let report: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("out/report.json")).unwrap())
            .unwrap();
    let named = report["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["code"] == "panel-not-nested")
        .expect("a panel-not-nested error");
    assert_eq!(named["level"], "error");
    assert!(named["message"].as_str().unwrap().contains("P-0001"));
}

/// Writes `dir/inst.json`: `items` on 1000 × 1000 bins, `stock` of them, `separation` apart.
fn write_instance(dir: &Path, separation: f64, items: Vec<serde_json::Value>, stock: u64) {
    let instance = serde_json::json!({
        "name": "test",
        "min_item_separation": separation,
        "items": items,
        "bins": [{ "id": 0, "cost": 1, "stock": stock,
                   "shape": { "type": "rectangle",
                              "data": { "x_min": 0.0, "y_min": 0.0, "width": 1000.0, "height": 1000.0 } } }]
    });
    fs::write(dir.join("inst.json"), instance.to_string()).unwrap();
}

/// `plateshell nest` exited `code`, said `needle` on stderr and wrote its solution.
fn assert_nest_wrote(o: &Output, dir: &Path, code: i32, needle: &str) {
    assert_eq!(o.status.code(), Some(code), "{}", stderr(o));
    assert!(stderr(o).contains(needle), "{}", stderr(o));
    assert!(dir.join("out/solution.json").exists());
}

/// The saddle-roof sample with its `max_iterations` line replaced by `nest_lines`.
fn saddle_roof_with(nest_lines: &str) -> String {
    let job = fs::read_to_string(repo().join("samples/saddle-roof.toml")).unwrap();
    let edited: Vec<&str> = job
        .lines()
        .map(|l| {
            if l.starts_with("max_iterations") {
                nest_lines
            } else {
                l
            }
        })
        .collect();
    assert_ne!(edited.join("\n"), job.trim_end(), "no max_iterations line");
    edited.join("\n")
}
