//! `[planarize] repair`: seeds moved within their bound until the panels can be built, no panel
//! made worse, the same job giving the same seeds, convex shells left alone, and the moves
//! handed back to the designer as `[[ornament.adjust]]` entries.

mod props;

use plateshell::job::RepairSpec;
use plateshell::pipeline::{self, Options, Outcome, Stop};
use plateshell::surface::Surface;
use plateshell::{parse, Job};
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::process::Command;

fn job(path: &str) -> Job {
    plateshell::load(Path::new(path)).expect("the job loads")
}

fn check(job: &Job, repair: Option<RepairSpec>) -> Outcome {
    let options = Options {
        stop: Stop::AfterPlates,
        repair,
        ..Options::default()
    };
    pipeline::run(job, &options, &|_| {}).expect("the job runs")
}

/// Per seed id, whether its panel can be built.
fn buildable(outcome: &Outcome) -> BTreeMap<usize, bool> {
    outcome
        .planarized
        .mesh
        .panels
        .iter()
        .map(|p| (p.seed, outcome.gate.is_buildable(p.id)))
        .collect()
}

/// The 3D distance of every moved seed from its ornament position, in seed spacings, measured
/// here on the surface the job builds.
fn move_distances(job: &Job, outcome: &Outcome) -> Vec<f64> {
    let surface: Box<dyn Surface> = plateshell::surface::build(&job.surface);
    let r = outcome.repair.as_ref().expect("a repair report");
    let used: BTreeMap<usize, glam::DVec2> = outcome
        .planarized
        .mesh
        .seeds
        .iter()
        .map(|s| (s.id, s.uv))
        .collect();
    let ornament: BTreeMap<usize, glam::DVec2> =
        outcome.seeds.seeds.iter().map(|s| (s.id, s.uv)).collect();
    r.moves
        .iter()
        .map(|m| {
            assert_eq!(
                used[&m.id], m.uv,
                "seed {} is used where it was moved",
                m.id
            );
            assert_eq!(
                ornament[&m.id], m.ornament_uv,
                "seed {}'s ornament uv",
                m.id
            );
            let a = surface.eval_first(m.ornament_uv.x, m.ornament_uv.y).s;
            let b = surface.eval_first(m.uv.x, m.uv.y).s;
            a.distance(b) / r.spacing
        })
        .collect()
}

/// Runs `job` with its own repair setting (or the defaults) and checks it leaves no panel
/// unbuildable, with every move within 0.35 spacings and at most 1 % of the seeds removed.
fn assert_mended(path: &str, job: &Job, repair: Option<RepairSpec>) {
    let after = check(job, repair);
    let r = after.repair.as_ref().expect("a repair report");
    assert!(r.unbuildable_before > 0, "{path}: nothing to mend");
    assert_eq!(after.gate.rejected_count(), 0, "{path}: {r:?}");
    // Every panel that could not be built now can, or its seed was removed.
    assert!(
        r.panels_repaired + r.seeds_removed >= r.unbuildable_before,
        "{path}: {r:?}"
    );
    assert_eq!(r.unbuildable_left, 0);
    assert_eq!(r.seeds_moved, r.moves.len());
    let distances = move_distances(job, &after);
    for d in &distances {
        assert!(
            *d > 0.0 && *d <= 0.35 + 1e-9,
            "{path}: a move of {d} spacings"
        );
    }
    let max = distances.iter().copied().fold(0.0, f64::max);
    assert!((max - r.max_move).abs() < 1e-9, "{path}");
    assert!(
        r.seeds_removed * 100 <= after.seeds.seeds.len(),
        "{path}: {r:?}"
    );
    assert!(!after
        .diagnostics()
        .iter()
        .any(|d| d.code == "unbuildable-panel"));
}

#[test]
fn repair_mends_every_panel_of_the_monkey_saddle_and_the_egg_crate() {
    for path in [
        "tests/unbuildable/monkey-saddle.toml",
        "tests/unbuildable/egg-crate.toml",
    ] {
        let job = job(path);
        assert!(job.planarize.repair.is_none());
        assert_mended(path, &job, Some(RepairSpec::default()));
    }
}

#[test]
fn repair_mends_every_panel_of_each_regression_job() {
    let mut paths: Vec<_> = fs::read_dir("tests/repair")
        .expect("tests/repair")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 3);
    for path in paths {
        let name = path.display().to_string();
        let job = job(&name);
        assert!(job.planarize.repair.is_some(), "{name} asks for repair");
        assert_mended(&name, &job, None);
    }
}

#[test]
fn repair_makes_no_buildable_panel_unbuildable() {
    for path in [
        "tests/unbuildable/egg-crate-12.toml",
        "tests/unbuildable/steep-hypar.toml",
    ] {
        let job = job(path);
        let before = check(&job, None);
        let after = check(&job, Some(RepairSpec::default()));
        let (was, now) = (buildable(&before), buildable(&after));
        for (seed, ok) in &was {
            if *ok {
                assert_eq!(now.get(seed), Some(&true), "{path}: seed {seed}'s panel");
            }
        }
        let r = after.repair.as_ref().expect("a repair report");
        assert!(r.unbuildable_left < r.unbuildable_before, "{path}: {r:?}");
        assert_eq!(r.unbuildable_left, after.gate.rejected_count());
        for d in move_distances(&job, &after) {
            assert!(d <= 0.35 + 1e-9, "{path}: a move of {d} spacings");
        }
    }
}

#[test]
fn the_same_job_repairs_to_the_same_shell() {
    let job = job("tests/unbuildable/egg-crate.toml");
    let a = check(&job, Some(RepairSpec::default()));
    let b = check(&job, Some(RepairSpec::default()));
    assert_eq!(a.repair, b.repair);
    assert_eq!(a.planarized, b.planarized);
}

#[test]
fn a_tight_bound_removes_seeds_within_the_budget_and_names_each() {
    // The jittered saddle at 4,000 seeds, with moves of at most 0.05 spacings: two of its three
    // bad panels need their seed removed.
    let path = "tests/repair/saddle-jittered.toml";
    let text = fs::read_to_string(path)
        .unwrap()
        .replace("cells = [160, 125]", "cells = [70, 57]")
        .replace(
            "repair = true",
            "repair = { max_move = 0.05, max_removed = 0.02 }",
        );
    let job = parse(&text, Path::new(path)).expect("the job parses");
    let after = check(&job, None);
    let r = after.repair.as_ref().expect("a repair report");
    assert!(r.seeds_removed > 0, "{r:?}");
    assert!(r.seeds_removed * 50 <= after.seeds.seeds.len(), "{r:?}");
    assert_eq!(after.gate.rejected_count(), 0, "{r:?}");
    let named: Vec<usize> = after
        .diagnostics()
        .iter()
        .filter(|d| d.code == "seed-removed")
        .flat_map(|d| d.seeds.clone())
        .collect();
    assert_eq!(named, r.removed);
    for id in &r.removed {
        assert!(!after.planarized.mesh.seeds.iter().any(|s| s.id == *id));
    }
    for d in move_distances(&job, &after) {
        assert!(d <= 0.05 + 1e-9, "a move of {d} spacings");
    }
}

fn plateshell_cmd(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_plateshell"))
        .args(args)
        .output()
        .expect("plateshell runs")
}

#[test]
fn repair_changes_no_byte_of_a_convex_shell() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let plain = dir.path().join("plain");
    let repaired = dir.path().join("repaired");
    let job = "samples/ellipsoid-cap.toml";
    let a = plateshell_cmd(&["check", job, "-q", "-o", plain.to_str().unwrap()]);
    let b = plateshell_cmd(&[
        "check",
        job,
        "-q",
        "--repair",
        "-o",
        repaired.to_str().unwrap(),
    ]);
    assert!(a.status.success() && b.status.success());
    for file in ["model.json", "ornament.svg", "shell.obj", "plates.obj"] {
        let (x, y) = (fs::read(plain.join(file)), fs::read(repaired.join(file)));
        if let (Ok(x), Ok(y)) = (x, y) {
            assert!(x == y, "{file} differs with --repair");
        }
    }
    let report: serde_json::Value =
        serde_json::from_slice(&fs::read(repaired.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["repair"]["unbuildable_before"], 0);
    assert_eq!(report["repair"]["seeds_moved"], 0);
}

#[test]
fn repair_adjust_entries_put_into_the_job_reproduce_the_repaired_seeds() {
    let path = "tests/unbuildable/monkey-saddle.toml";
    let out = plateshell_cmd(&["check", path, "-q", "--repair-adjust"]);
    let entries = String::from_utf8(out.stdout).expect("utf-8");
    assert!(entries.contains("[[ornament.adjust]]"), "{entries}");
    let text = fs::read_to_string(path).unwrap();
    let adjusted = text.replacen("[planarize]", &format!("{entries}\n[planarize]"), 1);
    let adjusted_job = parse(&adjusted, Path::new(path)).expect("the entries parse");
    let plain = check(&adjusted_job, None);
    assert_eq!(plain.gate.rejected_count(), 0);
    let repaired = check(&job(path), Some(RepairSpec::default()));
    let uv = |o: &Outcome| -> Vec<(usize, [f64; 2])> {
        let mesh = &o.planarized.mesh;
        mesh.seeds.iter().map(|s| (s.id, s.uv.to_array())).collect()
    };
    assert_eq!(uv(&plain), uv(&repaired));
}

#[test]
fn the_repair_setting_is_a_switch_or_a_table() {
    let base = fs::read_to_string("tests/unbuildable/monkey-saddle.toml").unwrap();
    let with = |setting: &str| {
        let text = base.replacen(
            "[planarize]",
            &format!("[planarize]\nrepair = {setting}"),
            1,
        );
        parse(&text, Path::new("job.toml"))
    };
    assert_eq!(with("false").unwrap().planarize.repair, None);
    assert_eq!(
        with("true").unwrap().planarize.repair,
        Some(RepairSpec::default())
    );
    let table = with("{ max_move = 0.2 }")
        .unwrap()
        .planarize
        .repair
        .unwrap();
    assert_eq!((table.max_move, table.max_removed), (0.2, 0.01));
    for (bad, key) in [
        ("{ max_move = 0 }", "planarize.repair.max_move"),
        ("{ max_move = 1.5 }", "planarize.repair.max_move"),
        ("{ max_removed = 0.9 }", "planarize.repair.max_removed"),
        ("\"yes\"", "repair"),
        ("{ max_moves = 0.2 }", "repair"),
    ] {
        let e = with(bad).expect_err(bad).to_string();
        assert!(e.contains(key), "{bad}: {e}");
    }
}

/// Random egg crates z = a sin(bx) cos(cy) + d·xy with random hex lattices and jitter: the
/// repair never makes a buildable panel unbuildable, moves every seed within its bound,
/// removes within its budget and reports what is left as the gate does.
fn egg_crate() -> impl Strategy<Value = String> {
    (
        0.05..0.25f64,
        0.5..1.5f64,
        0.5..1.5f64,
        -0.05..0.05f64,
        4..7usize,
        4..7usize,
        0.0..0.3f64,
        any::<u64>(),
    )
        .prop_map(|(a, b, c, d, nx, ny, jitter, seed)| {
            format!(
                "[job]\nunits = \"m\"\n[surface]\ntype = \"height_field\"\n\
                 expr = \"{a}*sin({b}*x)*cos({c}*y) + {d}*x*y\"\n\
                 [surface.domain]\nu = [-4.0, 4.0]\nv = [-4.0, 4.0]\n\
                 [ornament]\nlattice = \"hex\"\ncells = [{nx}, {ny}]\njitter = {jitter}\n\
                 random_seed = {seed}\n[planarize]\nneighbours = \"exact\"\n\
                 repair = {{ max_move = 0.3, max_removed = 0.02 }}\n"
            )
        })
}

proptest! {
    #![proptest_config(props::config(6, 42))]

    #[test]
    fn repair_on_random_egg_crates_keeps_its_promises(text in egg_crate()) {
        let job = parse(&text, Path::new("job.toml")).expect("the generated job parses");
        let spec = job.planarize.repair.expect("repair is on");
        let mut plain_job = job.clone();
        plain_job.planarize.repair = None;
        let before = check(&plain_job, None);
        let after = check(&job, None);
        let r = after.repair.as_ref().expect("a repair report");
        prop_assert_eq!(r.unbuildable_before, before.gate.rejected_count());
        prop_assert_eq!(r.unbuildable_left, after.gate.rejected_count());
        let now = buildable(&after);
        for (seed, ok) in buildable(&before) {
            if ok {
                prop_assert_eq!(now.get(&seed), Some(&true), "seed {}'s panel", seed);
            }
        }
        for d in move_distances(&job, &after) {
            prop_assert!(d <= spec.max_move + 1e-9, "a move of {} spacings", d);
        }
        let budget = (spec.max_removed * after.seeds.seeds.len() as f64).floor() as usize;
        prop_assert!(r.seeds_removed <= budget, "{:?}", r);
    }
}
