//! The unbuildable-panel gate through the binary, on the regression jobs in
//! `tests/unbuildable/` (surfaces the samples do not cover: egg crates, a monkey saddle, a
//! steep hypar, a p4m ornament on a hypar, a small sphere in thick CLT). Each job has panels
//! that cannot be built; the run must say so and exit 1, name them in one error, keep them
//! in model.json and the BOM as rejected, and never nest or cut them.

use dxf::entities::EntityType;
use dxf::Drawing;
use serde_json::Value;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn jobs() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/unbuildable");
    let mut jobs: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    jobs.sort();
    jobs
}

/// The labels of the panels model.json marks rejected, and those it places on a sheet.
fn rejected_and_placed(model: &Value) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut rejected = BTreeSet::new();
    let mut placed = BTreeSet::new();
    for p in model["panels"].as_array().unwrap() {
        let label = p["label"].as_str().unwrap().to_string();
        if p["rejected"].is_string() {
            rejected.insert(label.clone());
        }
        if !p["sheet"].is_null() {
            placed.insert(label);
        }
    }
    (rejected, placed)
}

/// The texts on the LABEL layer of every DXF under `dir`.
fn cut_labels(dir: &Path) -> BTreeSet<String> {
    let mut labels = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "dxf") {
                let drawing = Drawing::load_file(&p).unwrap();
                for e in drawing.entities() {
                    if let EntityType::Text(t) = &e.specific {
                        if e.common.layer == "LABEL" {
                            labels.insert(t.value.clone());
                        }
                    }
                }
            }
        }
    }
    labels
}

/// `panels.csv` as (label, sheet, status) per row.
fn bom_rows(path: &Path) -> Vec<(String, String, String)> {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (sheet, status) = (col("sheet"), col("status"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].to_string(),
                f[sheet].to_string(),
                f[status].to_string(),
            )
        })
        .collect()
}

fn check_job(job: &Path, out: &Path) {
    let name = job.file_stem().unwrap().to_string_lossy().into_owned();
    let o = Command::new(env!("CARGO_BIN_EXE_plateshell"))
        .args(["run", job.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    let printed =
        String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{name}: {printed}");
    assert!(printed.contains("unbuildable: "), "{name}: {printed}");

    let model: Value =
        serde_json::from_str(&fs::read_to_string(out.join("model.json")).unwrap()).unwrap();
    let (rejected, placed) = rejected_and_placed(&model);
    assert!(!rejected.is_empty(), "{name}: nothing rejected");
    // One error names exactly the rejected panels.
    let named: Vec<&Value> = model["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["code"] == "unbuildable-panel")
        .collect();
    assert_eq!(named.len(), 1, "{name}");
    assert_eq!(named[0]["level"], "error");
    let ids: BTreeSet<String> = named[0]["panels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|id| format!("P-{:04}", id.as_u64().unwrap() + 1))
        .collect();
    assert_eq!(ids, rejected, "{name}");
    // Never nested, never cut; the rest is cut once each.
    assert!(placed.is_disjoint(&rejected), "{name}");
    let cut = cut_labels(&out.join("cut"));
    assert!(cut.is_disjoint(&rejected), "{name}: cut {cut:?}");
    assert_eq!(cut, placed, "{name}");
    // The BOM keeps every panel, the rejected ones marked and on no sheet.
    let rows = bom_rows(&out.join("bom/panels.csv"));
    assert_eq!(rows.len(), model["panels"].as_array().unwrap().len());
    for (label, sheet, status) in rows {
        let expected = if rejected.contains(&label) {
            "rejected"
        } else {
            "ok"
        };
        assert_eq!(status, expected, "{name} {label}");
        if status == "rejected" {
            assert!(sheet.is_empty(), "{name} {label} on {sheet}");
        }
    }
    let report: Value =
        serde_json::from_str(&fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(
        report["counts"]["unbuildable_panels"].as_u64(),
        Some(rejected.len() as u64),
        "{name}"
    );
    // Square joints are square everywhere.
    if model["joint"] == "square" {
        for e in model["edges"].as_array().unwrap() {
            assert_eq!(e["bevel"].as_f64(), Some(0.0), "{name} {}", e["label"]);
        }
    }
}

#[test]
fn every_regression_job_rejects_its_unbuildable_panels_and_exits_1() {
    let tmp = tempfile::tempdir().unwrap();
    let jobs = jobs();
    assert!(jobs.len() >= 6, "{jobs:?}");
    for job in &jobs {
        let out = tmp.path().join(job.file_stem().unwrap());
        check_job(job, &out);
    }
}
