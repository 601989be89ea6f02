//! The cut files of a sample read back with the `dxf` crate (not our writer) and compared with
//! model.json: every CUT_TOP contour is its panel's `outline` under its `placement` (DESIGN §7,
//! written out again here), every label is on exactly one part, units are mm; R12 and the
//! per-panel files too; and a rerun gives the same bytes.

use dxf::entities::EntityType;
use dxf::enums::{AcadVersion, Units};
use dxf::Drawing;
use glam::DVec2;
use plateshell::export::folder::OutputFolder;
use plateshell::geom::contains_even_odd;
use plateshell::job::DxfVersion;
use plateshell::pipeline::{self, Options, Outcome};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest distance between a drawn vertex and the placed outline's vertex, mm: the writer keeps
/// every f64 digit, so only the rotation's rounding remains (coordinates ≤ 16 m).
const CONTOUR_TOL_MM: f64 = 1e-6;

fn sample(name: &str) -> (plateshell::job::Job, Outcome) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("samples")
        .join(name);
    let job = plateshell::job::load(&path).expect("the sample loads");
    let outcome = pipeline::run(&job, &Options::default(), &|_| {}).expect("the sample runs");
    (job, outcome)
}

fn write(job: &plateshell::job::Job, outcome: &Outcome, dir: &Path) {
    let folder = OutputFolder::create(dir).expect("output folder");
    pipeline::write_outputs(folder, job, outcome, &Options::default()).expect("outputs written");
}

/// Mirror y, rotate, translate (DESIGN §7), from model.json's numbers.
fn place(p: DVec2, placement: &Value) -> DVec2 {
    let num = |k: &str| placement[k].as_f64().expect("placement number");
    let (s, c) = num("rotation").to_radians().sin_cos();
    let y = if placement["mirrored"].as_bool() == Some(true) {
        -p.y
    } else {
        p.y
    };
    DVec2::new(c * p.x - s * y + num("x"), s * p.x + c * y + num("y"))
}

fn points(v: &Value) -> Vec<DVec2> {
    v.as_array()
        .expect("an outline")
        .iter()
        .map(|p| DVec2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

/// What one file holds: closed contours per layer and (layer, text, anchor) per TEXT.
struct Read {
    version: AcadVersion,
    units: Units,
    contours: BTreeMap<String, Vec<Vec<DVec2>>>,
    texts: Vec<(String, String, DVec2)>,
    open: usize,
}

fn read(path: &Path) -> Read {
    let d = Drawing::load_file(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut r = Read {
        version: d.header.version,
        units: d.header.default_drawing_units,
        contours: BTreeMap::new(),
        texts: Vec::new(),
        open: 0,
    };
    for e in d.entities() {
        let layer = e.common.layer.clone();
        let (ring, closed) = match &e.specific {
            EntityType::LwPolyline(p) => (
                p.vertices.iter().map(|v| DVec2::new(v.x, v.y)).collect(),
                p.is_closed(),
            ),
            EntityType::Polyline(p) => (
                p.vertices()
                    .map(|v| DVec2::new(v.location.x, v.location.y))
                    .collect(),
                p.is_closed(),
            ),
            EntityType::Text(t) => {
                let at = DVec2::new(t.second_alignment_point.x, t.second_alignment_point.y);
                r.texts.push((layer, t.value.clone(), at));
                continue;
            }
            _ => continue,
        };
        if !closed {
            r.open += 1;
        }
        r.contours.entry(layer).or_default().push(ring);
    }
    r
}

/// Checks every sheet DXF in `dir/cut` against `dir/model.json`; returns how many parts.
/// `bevelled`: mitre joints, a `CUT_BOTTOM` contour per part; square joints cut one contour.
fn check_sheets(dir: &Path, version: AcadVersion, bevelled: bool) -> usize {
    let model: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("model.json")).unwrap()).unwrap();
    let panels: BTreeMap<String, &Value> = model["panels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["label"].as_str().unwrap().to_string(), p))
        .collect();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join("cut"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "dxf"))
        .collect();
    files.sort();
    assert_eq!(files.len(), model["sheets"].as_array().unwrap().len());
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for (s, file) in files.iter().enumerate() {
        let r = read(file);
        assert_eq!(r.version, version, "{}", file.display());
        if version != AcadVersion::R12 {
            // R12 has no $INSUNITS.
            assert_eq!(r.units, Units::Millimeters, "{}", file.display());
        }
        assert_eq!(r.open, 0, "{}: open contours", file.display());
        assert_eq!(r.contours["SHEET"].len(), 1);
        let tops = &r.contours["CUT_TOP"];
        let bottoms = r.contours.get("CUT_BOTTOM").map_or(0, Vec::len);
        assert_eq!(bottoms, if bevelled { tops.len() } else { 0 });
        for ring in tops {
            let labels: Vec<&String> = r
                .texts
                .iter()
                .filter(|(layer, _, at)| layer == "LABEL" && contains_even_odd(ring, *at))
                .map(|(_, text, _)| text)
                .collect();
            assert_eq!(labels.len(), 1, "{}: labels {labels:?}", file.display());
            let panel = panels[labels[0].as_str()];
            assert_eq!(panel["sheet"].as_u64(), Some(s as u64));
            *seen.entry(labels[0].clone()).or_default() += 1;
            let placed: Vec<DVec2> = points(&panel["outline"])
                .into_iter()
                .map(|p| place(p, &panel["placement"]))
                .collect();
            assert_eq!(ring.len(), placed.len(), "{}", labels[0]);
            for &v in ring {
                let d = placed
                    .iter()
                    .map(|q| q.distance(v))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d <= CONTOUR_TOL_MM,
                    "{}: vertex {v} is {d} mm off",
                    labels[0]
                );
            }
        }
        let edges = r.texts.iter().filter(|(l, _, _)| l == "EDGE").count();
        let sides: usize = tops.iter().map(Vec::len).sum();
        assert_eq!(edges, sides, "one edge note per side");
    }
    let once: Vec<&String> = seen
        .iter()
        .filter(|(_, &n)| n == 1)
        .map(|(l, _)| l)
        .collect();
    assert_eq!(
        once.len(),
        panels.len(),
        "every label exactly once: {seen:?}"
    );
    seen.values().sum()
}

fn files_under(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}

#[test]
fn cut_files_read_back_match_the_model_and_repeat_byte_for_byte() {
    let (mut job, outcome) = sample("pavilion-model.toml");
    let tmp = tempfile::tempdir().unwrap();
    job.output.panel_dxf = true;
    write(&job, &outcome, &tmp.path().join("a"));
    // Square joints: one contour per part, no bottom copy.
    let parts = check_sheets(&tmp.path().join("a"), AcadVersion::R2000, false);
    assert_eq!(parts, outcome.planarized.mesh.panels.len());

    // Per-panel files: the outline in the panel's own frame, untouched.
    let plates = outcome.plates.as_ref().unwrap();
    let r = read(&tmp.path().join("a/cut/panels/P-0001.dxf"));
    assert!(!r.contours.contains_key("SHEET"));
    assert_eq!(
        r.contours["CUT_TOP"],
        vec![plates.plates[0].outline.clone()]
    );
    assert!(!r.contours.contains_key("CUT_BOTTOM"));
    assert_eq!(r.texts.iter().filter(|t| t.0 == "LABEL").count(), 1);

    // The same outcome written again: the same bytes in cut/.
    write(&job, &outcome, &tmp.path().join("b"));
    let a = files_under(&tmp.path().join("a/cut"));
    assert_eq!(a, files_under(&tmp.path().join("b/cut")));
    assert!(a.keys().any(|k| k.extension().is_some_and(|x| x == "svg")));

    // R12 on request: POLYLINE contours, read back the same.
    job.output.dxf_version = DxfVersion::R12;
    write(&job, &outcome, &tmp.path().join("r12"));
    assert_eq!(
        check_sheets(&tmp.path().join("r12"), AcadVersion::R12, false),
        parts
    );
    let text = std::fs::read_to_string(tmp.path().join("r12/cut/sheet-001.dxf")).unwrap();
    assert!(text.contains("POLYLINE") && !text.contains("LWPOLYLINE"));
}

/// Mitre joints: each part's bottom outline beside its top, in the sheets and per panel.
#[test]
fn mitre_parts_cut_a_bottom_contour_beside_the_top() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/pavilion-model.toml");
    let mut job = plateshell::job::load(&path).expect("the sample loads");
    job.fabricate.as_mut().expect("[fabricate]").joint = plateshell::job::Joint::Mitre;
    job.output.panel_dxf = true;
    let outcome = pipeline::run(&job, &Options::default(), &|_| {}).expect("the job runs");
    let tmp = tempfile::tempdir().unwrap();
    write(&job, &outcome, tmp.path());
    let parts = check_sheets(tmp.path(), AcadVersion::R2000, true);
    assert_eq!(parts, outcome.planarized.mesh.panels.len());
    let plates = outcome.plates.as_ref().unwrap();
    let r = read(&tmp.path().join("cut/panels/P-0001.dxf"));
    assert_eq!(
        r.contours["CUT_BOTTOM"],
        vec![plates.plates[0].inner_outline.clone()]
    );
    assert_ne!(plates.plates[0].inner_outline, plates.plates[0].outline);
}
