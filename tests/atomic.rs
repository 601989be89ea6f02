//! Atomic outputs: a run writes into a hidden folder beside DIR and renames it into place at
//! the end, so killing a run at any point leaves DIR as the previous complete output (or, if
//! the kill lands between the two renames of the commit, no DIR and the previous output in
//! the `.old` folder beside it) — never a mixture and never a half-written file.
//!
//! The kills are placed by watching the staging folder, not by a clock: before the first
//! file, and after the 1st, 2nd, 5th, 20th and 60th file of the write phase.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    common::tree(dir, false)
}

fn count_files(dir: &Path) -> usize {
    common::entries(dir).iter().filter(|(_, d)| !d).count()
}

/// A sphere of 80 plates, nested, with one DXF per panel: a write phase of some 95 files.
fn job(dir: &Path) -> PathBuf {
    let text = "[surface]\ntype = \"sphere\"\nradius = 5.0\n[ornament]\ncells = [10, 8]\n\
                [fabricate]\nmaterial = \"clt-3\"\nmax_bevel_deg = 89.0\n[nest]\nsheets = [{ name = \"A\", \
                width_mm = 2950, length_mm = 16000 }]\nmax_iterations = 0\n\
                [output]\npanel_dxf = true\n";
    let path = dir.join("job.toml");
    fs::write(&path, text).unwrap();
    path
}

fn spawn(job: &Path, out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_plateshell"))
        .args(["run", "--quiet"])
        .arg(job)
        .arg("-o")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the plateshell binary runs")
}

/// The run's staging folder, `.out.partial-PID`, beside `out`.
fn staging(out: &Path, pid: u32) -> PathBuf {
    out.with_file_name(format!(
        ".{}.partial-{pid}",
        out.file_name().unwrap().to_string_lossy()
    ))
}

/// Starts a run and kills it (SIGKILL) once its staging folder holds `files` files, or
/// `None` if the run finished first.
fn kill_after(job: &Path, out: &Path, files: usize) -> Option<()> {
    let mut child = spawn(job, out);
    let stage = staging(out, child.id());
    loop {
        if let Ok(Some(_)) = child.try_wait() {
            return None;
        }
        let ready = if files == 0 {
            stage.is_dir()
        } else {
            count_files(&stage) >= files
        };
        if ready {
            child.kill().unwrap();
            child.wait().unwrap();
            return Some(());
        }
        std::thread::sleep(Duration::from_micros(200));
    }
}

#[test]
fn a_killed_run_leaves_the_previous_output_or_none() {
    let tmp = tempfile::tempdir().unwrap();
    let job = job(tmp.path());
    let out = tmp.path().join("out");
    let status = spawn(&job, &out).wait().unwrap();
    assert!(status.success());
    let previous = tree(&out);
    assert!(previous.len() > 60, "only {} files", previous.len());

    let mut killed = 0;
    for files in [0, 1, 2, 5, 20, 60] {
        if kill_after(&job, &out, files).is_some() {
            killed += 1;
        }
        // DIR is exactly the previous output, or gone with the previous output in `.old`.
        if out.exists() {
            assert_eq!(
                tree(&out),
                previous,
                "killed after {files} files: DIR changed"
            );
        } else {
            let olds: Vec<PathBuf> = fs::read_dir(tmp.path())
                .unwrap()
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "old"))
                .collect();
            assert_eq!(
                olds.len(),
                1,
                "killed after {files} files: no DIR and no .old"
            );
            assert_eq!(tree(&olds[0]), previous);
            fs::rename(&olds[0], &out).unwrap();
        }
    }
    assert!(
        killed >= 4,
        "only {killed} runs were killed before they finished"
    );

    // A run to the end replaces the output with the same complete files, and clears the
    // staging folders the killed runs left.
    let status = spawn(&job, &out).wait().unwrap();
    assert!(status.success());
    assert_eq!(tree(&out), previous);
    let left: Vec<String> = fs::read_dir(tmp.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".out."))
        .collect();
    assert!(left.is_empty(), "left beside the output: {left:?}");
}

#[test]
fn a_killed_first_run_leaves_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let job = job(tmp.path());
    let out = tmp.path().join("out");
    for files in [0, 3] {
        if kill_after(&job, &out, files).is_some() {
            assert!(
                !out.exists(),
                "killed after {files} files: a partial DIR exists"
            );
        } else {
            // The run won the race: then it is complete.
            assert!(out.join("report.json").exists());
            fs::remove_dir_all(&out).unwrap();
        }
    }
}
