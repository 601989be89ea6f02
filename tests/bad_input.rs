//! A catalogue of bad inputs, across every section of the job and every file format plateshell
//! reads (job TOML, NURBS JSON, seeds CSV, nest instance JSON) and the output path.
//!
//! Each case runs the binary in a fresh folder that holds the case's files and a previous
//! output `out/previous.txt` (listed in its manifest). A bad input must exit 2 with one line on stderr that names the
//! file and the key or line and the bad value, must not panic, and must leave the previous
//! output exactly as it was and no new file anywhere. Problems found only while running (a
//! panel that fits no sheet) exit 1 with a diagnostic naming them, and every output written.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// What a case must give.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Expect {
    /// Exit 2: one line on stderr, nothing written.
    Refused,
    /// Exit 1: the run finished, stdout names the error diagnostic, outputs written.
    Diagnosed,
}

struct Case {
    name: &'static str,
    /// Files written into the case's folder before the run.
    files: Vec<(&'static str, String)>,
    /// The command line; `job.toml` and `out` are relative to the case's folder.
    args: Vec<String>,
    expect: Expect,
    /// Texts the error line (stderr, or stdout for `Diagnosed`) must contain.
    needles: Vec<&'static str>,
}

const SPHERE: &str = "[surface]\ntype = \"sphere\"\nradius = 5.0\n";
const SMALL: &str = "[ornament]\nlattice = \"hex\"\ncells = [4, 3]\n";
const FABRICATE: &str = "[fabricate]\nmaterial = \"clt-3\"\n";
const SHEETS: &str = "sheets = [{ name = \"A\", width_mm = 2950, length_mm = 16000 }]\n";

fn args(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

fn run_args() -> Vec<String> {
    args(&["run", "job.toml", "-o", "out"])
}

/// A job refused by `run`.
fn job(name: &'static str, text: impl Into<String>, needles: &[&'static str]) -> Case {
    Case {
        name,
        files: vec![("job.toml", text.into())],
        args: run_args(),
        expect: Expect::Refused,
        needles: needles.to_vec(),
    }
}

/// A job with a side file (`s.json` or `s.csv`), refused by `run`.
fn with_file(
    name: &'static str,
    text: impl Into<String>,
    file: &'static str,
    content: impl Into<String>,
    needles: &[&'static str],
) -> Case {
    Case {
        name,
        files: vec![("job.toml", text.into()), (file, content.into())],
        args: run_args(),
        expect: Expect::Refused,
        needles: needles.to_vec(),
    }
}

/// A nest instance refused by `plateshell nest`.
fn instance(name: &'static str, json: impl Into<String>, needles: &[&'static str]) -> Case {
    Case {
        name,
        files: vec![("inst.json", json.into())],
        args: args(&["nest", "inst.json", "-o", "out", "--time-limit", "1"]),
        expect: Expect::Refused,
        needles: needles.to_vec(),
    }
}

/// The pavilion's NURBS JSON, edited by `edit`.
fn nurbs(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/pavilion-surface.json");
    let mut v: serde_json::Value = serde_json::from_slice(&fs::read(path).unwrap()).unwrap();
    edit(&mut v);
    serde_json::to_string_pretty(&v).unwrap()
}

const NURBS_JOB: &str =
    "[surface]\ntype = \"nurbs\"\nfile = \"s.json\"\n[ornament]\ncells = [4, 3]\n";

fn csv_job(extra: &str) -> String {
    format!(
        "[surface]\ntype = \"paraboloid\"\nkx = 0.1\nky = 0.1\n[ornament]\npoints = \"s.csv\"\n{extra}"
    )
}

fn good_instance(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v = serde_json::json!({
        "name": "demo",
        "min_item_separation": 2.0,
        "items": [{
            "id": 0, "demand": 3,
            "orientation": { "rotation": { "mode": "stepped", "step": 90 }, "reflection_axes": [] },
            "shape": { "type": "simple_polygon", "data": [[0, 0], [100, 0], [100, 50], [0, 50]] }
        }],
        "bins": [{
            "id": 0, "stock": 10, "cost": 1,
            "shape": { "type": "rectangle",
                       "data": { "x_min": 0, "y_min": 0, "width": 600, "height": 400 } }
        }]
    });
    edit(&mut v);
    v.to_string()
}

fn cases() -> Vec<Case> {
    let mut c = vec![
        // --- TOML syntax ---
        job("unclosed table header", "[surface\ntype = 1", &["job.toml:1:"]),
        job(
            "unterminated string",
            "[surface]\ntype = \"sphere\nradius = 5.0\n",
            &["job.toml:2:"],
        ),
        job(
            "duplicate key",
            "[surface]\ntype = \"sphere\"\nradius = 1.0\nradius = 2.0\n",
            &["job.toml:4:", "duplicate key"],
        ),
        job("not toml at all", "{\"surface\": 1}", &["job.toml:1:"]),
        job("no surface", "[job]\nname = \"x\"\n", &["job.toml:", "surface"]),
        // --- unknown keys ---
        job(
            "unknown top-level key",
            format!("{SPHERE}colour = 3\n"),
            &["job.toml:", "colour"],
        ),
        job(
            "unknown section",
            format!("{SPHERE}[surfaces]\nx = 1\n"),
            &["job.toml:", "surfaces"],
        ),
        job(
            "unknown ornament key",
            format!("{SPHERE}[ornament]\ncels = [3, 3]\n"),
            &["job.toml:", "cels"],
        ),
        job(
            "unknown fabricate key",
            format!("{SPHERE}[fabricate]\nthickness = 3\n"),
            &["job.toml:", "thickness"],
        ),
        job(
            "unknown nest key",
            format!("{SPHERE}{FABRICATE}[nest]\n{SHEETS}spacing = 3\n"),
            &["job.toml:", "spacing"],
        ),
        job(
            "key of another surface type",
            "[surface]\ntype = \"hypar\"\nc = 0.1\nradius = 2.0\n",
            &["surface.radius", "hypar"],
        ),
        job(
            "missing surface key",
            "[surface]\ntype = \"torus\"\nmajor_radius = 5.0\n",
            &["job.toml", "minor_radius"],
        ),
        // --- wrong types ---
        job(
            "string for a number",
            "[surface]\ntype = \"sphere\"\nradius = \"big\"\n",
            &["job.toml:3:"],
        ),
        job(
            "float cell count",
            format!("{SPHERE}[ornament]\ncells = [3.5, 2]\n"),
            &["job.toml:5:"],
        ),
        job(
            "string jitter",
            format!("{SPHERE}[ornament]\njitter = \"lots\"\n"),
            &["job.toml:5:"],
        ),
        job(
            "sheets not a list",
            format!("{SPHERE}{FABRICATE}[nest]\nsheets = \"A\"\n"),
            &["job.toml:7:"],
        ),
        job(
            "unknown unit",
            format!("[job]\nunits = \"ft\"\n{SPHERE}"),
            &["job.toml:2:", "ft"],
        ),
        job("unknown surface type", "[surface]\ntype = \"blob\"\n", &["job.toml:", "blob"]),
        job(
            "unknown neighbour strategy",
            format!("{SPHERE}[planarize]\nneighbours = \"magic\"\n"),
            &["job.toml:", "magic"],
        ),
        // --- out of range and non-finite ---
        job(
            "negative radius",
            "[surface]\ntype = \"sphere\"\nradius = -1.0\n",
            &["job.toml", "surface.radius", "-1"],
        ),
        job(
            "NaN radius",
            "[surface]\ntype = \"sphere\"\nradius = nan\n",
            &["surface.radius", "NaN"],
        ),
        job(
            "infinite radius",
            "[surface]\ntype = \"sphere\"\nradius = inf\n",
            &["surface.radius", "inf"],
        ),
        job(
            "jitter of one half",
            format!("{SPHERE}[ornament]\njitter = 0.5\n"),
            &["ornament.jitter", "0.5"],
        ),
        job(
            "zero anisotropy clamp",
            format!("{SPHERE}[planarize]\nanisotropy_clamp = 0.0\n"),
            &["planarize.anisotropy_clamp", "0"],
        ),
        job(
            "zero cells",
            format!("{SPHERE}[ornament]\ncells = [0, 5]\n"),
            &["ornament.cells", "[0, 5]"],
        ),
        job(
            "negative thickness",
            format!("{SPHERE}[fabricate]\nthickness_mm = -100.0\n"),
            &["fabricate.thickness_mm", "-100"],
        ),
        job(
            "infinite spacing",
            format!("{SPHERE}{FABRICATE}[nest]\n{SHEETS}spacing_mm = inf\n"),
            &["nest.spacing_mm", "inf"],
        ),
        job(
            "zero gross area step",
            format!("{SPHERE}[output]\ngross_area_step_mm = 0.0\n"),
            &["output.gross_area_step_mm", "0"],
        ),
        // --- domains ---
        job(
            "inverted domain",
            format!("{SPHERE}[surface.domain]\nu = [10.0, -10.0]\nv = [0.0, 45.0]\n"),
            &["surface.domain.u", "10"],
        ),
        job(
            "empty domain",
            format!("{SPHERE}[surface.domain]\nu = [5.0, 5.0]\nv = [0.0, 45.0]\n"),
            &["surface.domain.u", "5"],
        ),
        job(
            "latitude past the pole",
            format!("{SPHERE}[surface.domain]\nu = [0.0, 10.0]\nv = [0.0, 95.0]\n"),
            &["surface.domain.v", "95"],
        ),
        job(
            "longitude over a turn",
            format!("{SPHERE}[surface.domain]\nu = [-200.0, 200.0]\nv = [0.0, 45.0]\n"),
            &["surface.domain.u", "200"],
        ),
        job(
            "non-finite domain",
            format!("{SPHERE}[surface.domain]\nu = [0.0, inf]\nv = [0.0, 45.0]\n"),
            &["surface.domain.u", "inf"],
        ),
        // --- degenerate surfaces ---
        job(
            "torus tube wider than its ring",
            "[surface]\ntype = \"torus\"\nmajor_radius = 2.0\nminor_radius = 3.0\n",
            &["surface.minor_radius", "3"],
        ),
        job(
            "flat paraboloid",
            "[surface]\ntype = \"paraboloid\"\nkx = 0.0\nky = 0.0\n",
            &["surface.k", "0"],
        ),
        job(
            "flat hypar",
            "[surface]\ntype = \"hypar\"\nc = 0.0\n",
            &["surface.c", "0"],
        ),
        job(
            "ellipsoid with a zero radius",
            "[surface]\ntype = \"ellipsoid\"\nradii = [6.0, 0.0, 4.0]\n",
            &["surface.radii", "0"],
        ),
        // --- sizes beyond the limits (docs/reliability.md) ---
        job(
            "sphere of 1e10 mm",
            format!("[job]\nunits = \"mm\"\n[surface]\ntype = \"sphere\"\nradius = 1e10\n{FABRICATE}[nest]\n{SHEETS}"),
            &["surface.radius", "1e10 mm", "±1e7 mm"],
        ),
        job(
            "centre of 1e308",
            "[surface]\ntype = \"sphere\"\nradius = 5.0\ncenter = [1e308, 0, 0]\n",
            &["surface.center[0]", "1e308"],
        ),
        job(
            "xy domain of 1e300",
            "[surface]\ntype = \"paraboloid\"\nkx = 0.1\nky = 0.1\n[surface.domain]\nu = [-1e300, 1e300]\n",
            &["surface.domain.u", "-1e300"],
        ),
        job(
            "a cut 1e9 m away",
            format!("{SPHERE}[[planarize.cut]]\nside = \"v0\"\nkind = \"ground\"\nz = 1e9\n"),
            &["planarize.cut[0].z = 1000000000", "1e12 mm", "±1e7 mm"],
        ),
        job(
            "a region of 1e12",
            "[surface]\ntype = \"paraboloid\"\nkx = 0.1\nky = 0.1\n[ornament]\n\
             region = { polygon = [[-1e12, -1e12], [1e12, -1e12], [0.0, 1e12]] }\n",
            &["ornament.region.polygon[0]", "±1e7 mm"],
        ),
        job(
            "plates of 1e308 mm",
            format!("{SPHERE}[fabricate]\nthickness_mm = 1e308\n"),
            &["fabricate.thickness_mm", "1e308", "±2000 mm"],
        ),
        job(
            "a subnormal scale",
            format!("{SPHERE}[fabricate]\nmaterial = \"birch-ply-3\"\nscale = 1e-310\n"),
            &["fabricate.scale", "1e-310", "0.0001"],
        ),
        job(
            "sheets of 1e18 mm",
            format!("{SPHERE}{FABRICATE}[nest]\nsheets = [{{ name = \"A\", width_mm = 1e18, length_mm = 16000 }}]\n"),
            &["nest.sheets[0].width_mm", "1e18"],
        ),
        // --- height fields ---
        job(
            "height field with an unknown variable",
            "[surface]\ntype = \"height_field\"\nexpr = \"x*q\"\n",
            &["surface.expr", "x*q"],
        ),
        job(
            "height field syntax error",
            "[surface]\ntype = \"height_field\"\nexpr = \"x*+*y\"\n",
            &["surface.expr", "x*+*y"],
        ),
        job(
            "height field not finite on the domain",
            "[surface]\ntype = \"height_field\"\nexpr = \"sqrt(1 - x*x)\"\n",
            &["surface.expr", "sqrt(1 - x*x)"],
        ),
        job(
            "height field with a log of a negative",
            "[surface]\ntype = \"height_field\"\nexpr = \"ln(x)\"\n",
            &["surface.expr", "ln(x)"],
        ),
        job(
            "height field of 20,000 terms",
            format!(
                "[surface]\ntype = \"height_field\"\nexpr = \"{}\"\n",
                vec!["x"; 20_000].join("+")
            ),
            &["surface.expr", "\"x+x+x", "at most 10000"],
        ),
        job(
            "height field with 50 unclosed sin(",
            format!(
                "[surface]\ntype = \"height_field\"\nexpr = \"{}x\"\n",
                "sin(".repeat(50)
            ),
            &["surface.expr", "missing ')'"],
        ),
        job(
            "empty height field",
            "[surface]\ntype = \"height_field\"\nexpr = \"\"\n",
            &["surface.expr"],
        ),
        // --- NURBS JSON ---
        with_file(
            "NURBS JSON syntax error",
            NURBS_JOB,
            "s.json",
            "{\"degree_u\": 3,\n \"degree_v\": 3,\n \"knots_u\": [0, 0,, 1]\n}",
            &["s.json:3", "column"],
        ),
        with_file(
            "NURBS net on one line",
            NURBS_JOB,
            "s.json",
            nurbs(|v| {
                for (i, row) in v["control_points"].as_array_mut().unwrap().iter_mut().enumerate() {
                    for (j, p) in row.as_array_mut().unwrap().iter_mut().enumerate() {
                        let t = (i * 10 + j) as f64;
                        *p = serde_json::json!([t, 2.0 * t, -t]);
                    }
                }
            }),
            &["s.json", "control_points", "one line", "no normal"],
        ),
        with_file(
            "NURBS knots of 1e308",
            NURBS_JOB,
            "s.json",
            nurbs(|v| {
                let n = v["knots_u"].as_array().unwrap().len();
                for i in n - 4..n {
                    v["knots_u"][i] = serde_json::json!(1e308);
                }
            }),
            &["s.json", "knots_u[", "1e9"],
        ),
        with_file(
            "NURBS control point of 1e308",
            NURBS_JOB,
            "s.json",
            nurbs(|v| v["control_points"][0][0][0] = serde_json::json!(1e308)),
            &["s.json", "control_points[0][0]", "1e7 mm"],
        ),
        with_file(
            "NURBS knots decrease",
            NURBS_JOB,
            "s.json",
            nurbs(|v| v["knots_u"][5] = serde_json::json!(0.5)),
            &["s.json", "knots_u[5]", "0.5"],
        ),
        with_file(
            "NURBS knot count wrong",
            NURBS_JOB,
            "s.json",
            nurbs(|v| {
                v["knots_v"].as_array_mut().unwrap().pop();
            }),
            &["s.json", "knots_v"],
        ),
        with_file(
            "NURBS ragged control net",
            NURBS_JOB,
            "s.json",
            nurbs(|v| {
                v["control_points"][2].as_array_mut().unwrap().pop();
            }),
            &["s.json", "control_points"],
        ),
        with_file(
            "NURBS negative weight",
            NURBS_JOB,
            "s.json",
            nurbs(|v| {
                let row = vec![serde_json::json!(1.0); 6];
                let mut w = vec![serde_json::json!(row); 6];
                w[1][2] = serde_json::json!(-1.0);
                v["weights"] = serde_json::json!(w);
            }),
            &["s.json", "weights", "-1"],
        ),
        with_file(
            "NURBS degree zero",
            NURBS_JOB,
            "s.json",
            nurbs(|v| v["degree_u"] = serde_json::json!(0)),
            &["s.json", "degree_u", "0"],
        ),
        with_file(
            "NURBS unknown field",
            NURBS_JOB,
            "s.json",
            nurbs(|v| v["colour"] = serde_json::json!("red")),
            &["s.json:", "colour"],
        ),
        with_file(
            "NURBS coordinate out of range",
            NURBS_JOB,
            "s.json",
            nurbs(|v| v["control_points"][0][0][0] = serde_json::json!(0.0))
                .replacen("0.0", "1e400", 1),
            &["s.json:"],
        ),
        with_file(
            "NURBS all control points equal",
            NURBS_JOB,
            "s.json",
            nurbs(|v| {
                let net = vec![vec![serde_json::json!([1.0, 2.0, 3.0]); 6]; 6];
                v["control_points"] = serde_json::json!(net);
            }),
            &["s.json", "control_points", "[1, 2, 3]"],
        ),
        with_file(
            "NURBS domain outside the knots",
            format!("{NURBS_JOB}[surface.domain]\nu = [0.0, 4.0]\nv = [0.0, 3.0]\n")
                .replacen("[ornament]\ncells = [4, 3]\n", "", 1)
                .replace("[surface.domain]", "[ornament]\ncells = [4, 3]\n[surface.domain]"),
            "s.json",
            nurbs(|_| {}),
            &["surface.domain.u", "4"],
        ),
        job(
            "NURBS file missing",
            NURBS_JOB,
            &["s.json", "cannot read"],
        ),
        // --- seeds CSV ---
        with_file(
            "seeds CSV with a semicolon",
            csv_job(""),
            "s.csv",
            "u,v\n0.1,0.2\n0.3;0.4\n",
            &["s.csv:3", "0.3;0.4"],
        ),
        with_file(
            "seeds CSV with NaN",
            csv_job(""),
            "s.csv",
            "0.1,0.2\n0.3,NaN\n",
            &["s.csv:2", "NaN"],
        ),
        with_file(
            "seeds CSV point outside the domain",
            csv_job(""),
            "s.csv",
            "0.1,0.2\n# far away\n30.0,0.4\n",
            &["s.csv:3", "30"],
        ),
        with_file(
            "seeds CSV without seeds",
            csv_job(""),
            "s.csv",
            "u,v\n# nothing\n\n",
            &["s.csv", "no seeds"],
        ),
        with_file(
            "seeds CSV with three fields",
            csv_job(""),
            "s.csv",
            "0.1,0.2,0.3\n",
            &["s.csv:1", "3 fields", "0.1,0.2,0.3"],
        ),
        with_file(
            "seeds CSV beside a lattice",
            csv_job("lattice = \"hex\"\n"),
            "s.csv",
            "0.1,0.2\n",
            &["ornament.points", "lattice"],
        ),
        job("seeds CSV missing", csv_job(""), &["s.csv", "cannot read"]),
        with_file(
            "seeds CSV over max_seeds",
            csv_job("max_seeds = 2\n"),
            "s.csv",
            "0.1,0.2\n0.3,0.4\n0.5,0.6\n",
            &["s.csv:3", "max_seeds"],
        ),
        // --- ornament settings that cannot be met ---
        job(
            "p4 on a hex lattice",
            format!("{SPHERE}[ornament]\nlattice = \"hex\"\nsymmetry = \"p4\"\n"),
            &["ornament.symmetry", "p4", "square"],
        ),
        job(
            "unknown wallpaper group",
            format!("{SPHERE}[ornament]\nsymmetry = \"p5\"\n"),
            &["ornament.symmetry", "p5"],
        ),
        job(
            "motif outside the cell",
            format!("{SPHERE}[ornament]\nmotif = [[0.5, 1.5]]\n"),
            &["ornament.motif[0]", "1.5"],
        ),
        job(
            "cells and spacing",
            format!("{SPHERE}[ornament]\ncells = [4, 4]\nspacing = 1.0\n"),
            &["ornament.spacing", "cells"],
        ),
        job(
            "adjust a seed that does not exist",
            format!("{SPHERE}{SMALL}[[ornament.adjust]]\nid = 9999\nremove = true\n"),
            &["job.toml", "9999"],
        ),
        job(
            "add a seed outside the domain",
            format!("{SPHERE}{SMALL}[[ornament.adjust]]\nadd = [500.0, 10.0]\n"),
            &["ornament.adjust[0].add", "500"],
        ),
        job(
            "a region that keeps no seed",
            format!(
                "{SPHERE}{SMALL}region = {{ ellipse = {{ center = [0.0, 40.0], radii = [0.01, 0.01] }} }}\n"
            ),
            &["job.toml", "no seeds"],
        ),
        job(
            "a self-crossing region",
            format!(
                "{SPHERE}{SMALL}region = {{ polygon = [[0.0, 10.0], [10.0, 20.0], [10.0, 10.0], [0.0, 20.0]] }}\n"
            ),
            &["ornament.region.polygon"],
        ),
        // --- the seed limit ---
        job(
            "cells over the default seed limit",
            format!("{SPHERE}[ornament]\ncells = [2000, 2000]\n"),
            &["ornament.cells", "[2000, 2000]", "2000000"],
        ),
        job(
            "cells over a lowered seed limit",
            format!("{SPHERE}[ornament]\ncells = [20, 20]\nmax_seeds = 100\n"),
            &["ornament.cells", "[20, 20]", "max_seeds = 100"],
        ),
        job(
            "spacing in mm with units m",
            format!("{SPHERE}[ornament]\nspacing = 0.001\n"),
            &["ornament.spacing = 0.001", "max_seeds"],
        ),
        job(
            "zero max_seeds",
            format!("{SPHERE}[ornament]\nmax_seeds = 0\n"),
            &["ornament.max_seeds", "0"],
        ),
        job(
            "spacing in the wrong unit",
            format!("{SPHERE}[ornament]\nspacing = 800\n"),
            &["job.toml", "ornament.spacing = 800", "larger than the surface", "units"],
        ),
        // --- nesting ---
        job(
            "nest without fabricate",
            format!("{SPHERE}[nest]\n{SHEETS}"),
            &["job.toml", "nest", "[fabricate]"],
        ),
        job(
            "spacing wider than the sheet",
            format!("{SPHERE}{FABRICATE}[nest]\n{SHEETS}spacing_mm = 5000.0\n"),
            &["nest.spacing_mm", "5000", "\"A\""],
        ),
        job(
            "margin eats the sheet",
            format!("{SPHERE}{FABRICATE}[nest]\n{SHEETS}edge_margin_mm = 1500.0\n"),
            &["nest.edge_margin_mm", "1500"],
        ),
        job(
            "no sheets",
            format!("{SPHERE}{FABRICATE}[nest]\nsheets = []\n"),
            &["nest.sheets", "[]"],
        ),
        job(
            "duplicate sheet names",
            format!(
                "{SPHERE}{FABRICATE}[nest]\nsheets = [{{ name = \"A\", width_mm = 100, length_mm = 200 }}, {{ name = \"A\", width_mm = 100, length_mm = 300 }}]\n"
            ),
            &["nest.sheets[1].name", "\"A\""],
        ),
        job(
            "zero sheet count",
            format!(
                "{SPHERE}{FABRICATE}[nest]\nsheets = [{{ name = \"A\", width_mm = 2950, length_mm = 16000, count = 0 }}]\n"
            ),
            &["nest.sheets[0].count", "0"],
        ),
        job(
            "rotation step that does not divide 360",
            format!("{SPHERE}{FABRICATE}[nest]\n{SHEETS}rotation = {{ steps = 7 }}\n"),
            &["nest.rotation.steps", "7"],
        ),
        Case {
            name: "sheets smaller than every panel",
            files: vec![(
                "job.toml",
                format!(
                    "{SPHERE}{SMALL}{FABRICATE}[nest]\nsheets = [{{ name = \"tiny\", width_mm = 100, length_mm = 120 }}]\nedge_margin_mm = 5\nspacing_mm = 5\nmax_iterations = 0\n"
                ),
            )],
            args: run_args(),
            expect: Expect::Diagnosed,
            needles: vec!["error panel-fits-no-sheet", "tiny"],
        },
        // --- the output path ---
        Case {
            name: "output path is a file",
            files: vec![("job.toml", format!("{SPHERE}{SMALL}")), ("taken", "x".into())],
            args: args(&["run", "job.toml", "-o", "taken"]),
            expect: Expect::Refused,
            needles: vec!["taken", "not a folder"],
        },
        Case {
            name: "output path below a file",
            files: vec![("job.toml", format!("{SPHERE}{SMALL}")), ("taken", "x".into())],
            args: args(&["run", "job.toml", "-o", "taken/sub"]),
            expect: Expect::Refused,
            needles: vec!["taken"],
        },
        Case {
            name: "output path not writable",
            files: vec![("job.toml", format!("{SPHERE}{SMALL}"))],
            args: args(&["run", "job.toml", "-o", "/proc/plateshell-out"]),
            expect: Expect::Refused,
            needles: vec!["/proc"],
        },
        Case {
            name: "check output path is a file",
            files: vec![("job.toml", format!("{SPHERE}{SMALL}")), ("taken", "x".into())],
            args: args(&["check", "job.toml", "-o", "taken"]),
            expect: Expect::Refused,
            needles: vec!["taken", "not a folder"],
        },
        // --- nest instances ---
        instance(
            "instance JSON syntax error",
            "{\"name\": \"x\",\n \"items\": [,]}",
            &["inst.json", "line 2"],
        ),
        instance(
            "instance without bins",
            good_instance(|v| {
                v.as_object_mut().unwrap().remove("bins");
            }),
            &["inst.json", "bins"],
        ),
        instance(
            "instance rotation step 7",
            good_instance(|v| v["items"][0]["orientation"]["rotation"]["step"] = 7.into()),
            &["inst.json", "items[0] (id 0).orientation", "360"],
        ),
        instance(
            "instance item with two points",
            good_instance(|v| {
                v["items"][0]["shape"]["data"] = serde_json::json!([[0, 0], [10, 0]]);
            }),
            &["inst.json", "items[0] (id 0).shape", "three points"],
        ),
        instance(
            "instance bow-tie item",
            good_instance(|v| {
                v["items"][0]["shape"]["data"] =
                    serde_json::json!([[0, 0], [100, 50], [100, 0], [0, 50]]);
            }),
            &["inst.json", "items[0] (id 0).shape", "self-intersecting"],
        ),
        instance(
            "instance doubled segment item",
            good_instance(|v| {
                v["items"][0]["shape"]["data"] = serde_json::json!([[0, 0], [550, 0], [1100, 0], [550, 1e-7]]);
            }),
            &["inst.json", "items[0] (id 0).shape", "no area"],
        ),
        instance(
            "instance item with a zero-width spike",
            good_instance(|v| {
                v["items"][0]["shape"]["data"] =
                    serde_json::json!([[0, 0], [100, 0], [50, 1e-9], [100, 50], [0, 50]]);
            }),
            &["inst.json", "items[0] (id 0).shape", "touches itself at (50, "],
        ),
        instance(
            "instance self-intersecting bin",
            good_instance(|v| {
                v["bins"][0]["shape"] = serde_json::json!({
                    "type": "simple_polygon",
                    "data": [[0, 0], [600, 400], [600, 0], [0, 400]]
                });
            }),
            &["inst.json", "bins[0] (id 0).shape", "self-intersecting"],
        ),
        instance(
            "instance negative separation",
            good_instance(|v| v["min_item_separation"] = (-2.0).into()),
            &["inst.json", "min_item_separation", "-2"],
        ),
        instance(
            "instance with a huge demand",
            good_instance(|v| v["items"][0]["demand"] = 1_000_000_000_000u64.into()),
            &["inst.json", "demand", "1000000000000"],
        ),
        instance(
            "instance with an empty bin",
            good_instance(|v| v["bins"][0]["shape"]["data"]["width"] = 0.into()),
            &["inst.json", "bins[0] (id 0).shape"],
        ),
        instance(
            "instance coordinate beyond f32",
            good_instance(|v| v["items"][0]["shape"]["data"][1][0] = 7.into())
                .replacen("[7,0]", "[1e39,0]", 1),
            &["inst.json", "items[0] (id 0).shape", "finite"],
        ),
        instance(
            "instance unknown shape type",
            good_instance(|v| v["items"][0]["shape"]["type"] = "circle".into()),
            &["inst.json", "circle"],
        ),
        // A refusal after the output folder was started leaves no folder it created.
        Case {
            name: "refused run into new nested folders",
            files: vec![("job.toml", format!("{SPHERE}[ornament]\nspacing = 800\n"))],
            args: args(&["run", "job.toml", "-o", "new/deeper/out"]),
            expect: Expect::Refused,
            needles: vec!["ornament.spacing = 800"],
        },
        Case {
            name: "missing instance into new nested folders",
            files: vec![],
            args: args(&["nest", "inst.json", "-o", "new/deeper/out"]),
            expect: Expect::Refused,
            needles: vec!["inst.json", "cannot read"],
        },
        instance(
            "instance separation wider than every bin",
            good_instance(|v| v["min_item_separation"] = 1e15.into()),
            &["inst.json", "min_item_separation", "largest bin"],
        ),
        instance(
            "instance coordinates of 1e30",
            good_instance(|v| {
                v["items"][0]["shape"]["data"] = serde_json::json!([[0, 0], [1e30, 0], [1e30, 1e30]])
            }),
            &["inst.json", "items[0]", "1e30", "within ±1e7"],
        ),
        instance(
            "instance bin of 1e18",
            good_instance(|v| v["bins"][0]["shape"]["data"]["width"] = 1e18.into()),
            &["inst.json", "bins[0]", "within ±1e7"],
        ),
        instance(
            "instance circle of 100,000 points",
            good_instance(|v| {
                let n = 100_000;
                let pts: Vec<[f64; 2]> = (0..n)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / n as f64;
                        [100.0 * a.cos(), 100.0 * a.sin()]
                    })
                    .collect();
                v["items"][0]["shape"]["data"] = serde_json::json!(pts);
            }),
            &["inst.json", "items[0]", "100000 points", "limit of 5000"],
        ),
        instance(
            "instance key with a line break",
            good_instance(|v| v["items"][0]["shape"]["type"] = "circ\nle".into()),
            &["inst.json", "circ\\nle"],
        ),
        Case {
            name: "job path with a line break",
            files: vec![(
                "bad\nname.toml",
                "[surface]\ntype = \"sphere\"\nradius = 0.0\n".into(),
            )],
            args: args(&["run", "bad\nname.toml", "-o", "out"]),
            expect: Expect::Refused,
            needles: vec!["bad\\nname.toml", "surface.radius"],
        },
        Case {
            name: "instance file missing",
            files: vec![],
            args: args(&["nest", "inst.json", "-o", "out"]),
            expect: Expect::Refused,
            needles: vec!["inst.json", "cannot read"],
        },
    ];
    // Every job problem is also refused by `check -o`, not only by `run`.
    c.push(Case {
        name: "check refuses a bad job too",
        files: vec![(
            "job.toml",
            "[surface]\ntype = \"sphere\"\nradius = 0.0\n".into(),
        )],
        args: args(&["check", "job.toml", "-o", "out"]),
        expect: Expect::Refused,
        needles: vec!["surface.radius", "0"],
    });
    c
}

/// Runs one case; `Err` says what was wrong.
fn check(case: &Case) -> Result<(), String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let dir = tmp.path();
    for (name, text) in &case.files {
        fs::write(dir.join(name), text).map_err(|e| e.to_string())?;
    }
    fs::create_dir(dir.join("out")).map_err(|e| e.to_string())?;
    fs::write(dir.join("out/previous.txt"), b"the previous output").map_err(|e| e.to_string())?;
    // A previous output of plateshell's: its manifest lists what it wrote.
    fs::write(
        dir.join("out/.plateshell-manifest"),
        b"# files\nprevious.txt\n",
    )
    .map_err(|e| e.to_string())?;
    let before = common::tree(dir, true);
    let o: Output = Command::new(env!("CARGO_BIN_EXE_plateshell"))
        .args(&case.args)
        .arg("--quiet")
        .current_dir(dir)
        .output()
        .map_err(|e| e.to_string())?;
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    if err.contains("panicked") || out.contains("panicked") {
        return Err(format!("panicked: {err}"));
    }
    match case.expect {
        Expect::Refused => {
            if o.status.code() != Some(2) {
                return Err(format!("exit {:?}, not 2: {err}{out}", o.status.code()));
            }
            if !err.starts_with("plateshell: ") || err.trim_end().lines().count() != 1 {
                return Err(format!("not one `plateshell: ` line: {err:?}"));
            }
            if let Some(n) = case.needles.iter().find(|n| !err.contains(*n)) {
                return Err(format!("{err:?} lacks {n:?}"));
            }
            let after = common::tree(dir, true);
            if after != before {
                let names = |t: &[(PathBuf, Vec<u8>)]| {
                    t.iter()
                        .map(|(p, _)| p.display().to_string())
                        .collect::<Vec<_>>()
                };
                return Err(format!(
                    "files changed: before {:?}, after {:?}",
                    names(&before),
                    names(&after)
                ));
            }
        }
        Expect::Diagnosed => {
            if o.status.code() != Some(1) {
                return Err(format!("exit {:?}, not 1: {err}{out}", o.status.code()));
            }
            // --quiet prints nothing; the diagnostic is in report.json.
            let report = fs::read_to_string(dir.join("out/report.json"))
                .map_err(|e| format!("no report.json: {e}"))?;
            let report: serde_json::Value =
                serde_json::from_str(&report).map_err(|e| e.to_string())?;
            let lines: Vec<String> = report["diagnostics"]
                .as_array()
                .into_iter()
                .flatten()
                .map(|d| {
                    format!(
                        "{} {}: {}",
                        d["level"].as_str().unwrap_or(""),
                        d["code"].as_str().unwrap_or(""),
                        d["message"].as_str().unwrap_or("")
                    )
                })
                .collect();
            let all = lines.join("\n");
            if let Some(n) = case.needles.iter().find(|n| !all.contains(*n)) {
                return Err(format!("diagnostics lack {n:?}: {all}"));
            }
            // Conservation: each panel on one sheet or in an error diagnostic.
            let c = &report["counts"];
            let n = |k: &str| c[k].as_u64().unwrap_or(u64::MAX);
            if n("panels_on_sheets") + n("panels_in_diagnostics") != n("panels")
                || n("panels_unaccounted") != 0
                || n("seeds_unaccounted") != 0
            {
                return Err(format!("counts do not add up: {c}"));
            }
            if dir.join("out/previous.txt").exists() {
                return Err("the previous output was not replaced".into());
            }
        }
    }
    let stray: Vec<String> = fs::read_dir(dir)
        .map_err(|e| e.to_string())?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    if !stray.is_empty() {
        return Err(format!("staging folders left: {stray:?}"));
    }
    Ok(())
}

#[test]
fn every_bad_input_is_refused_with_one_line_and_nothing_written() {
    let cases = cases();
    assert!(cases.len() >= 40, "only {} cases", cases.len());
    let mut names: Vec<&str> = cases.iter().map(|c| c.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), cases.len(), "case names repeat");
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = cases
            .chunks(cases.len().div_ceil(2))
            .map(|chunk| {
                s.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|c| check(c).err().map(|e| format!("{}: {e}", c.name)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// Bad command-line values are usage errors (clap's message, exit 2), nothing written.
#[test]
fn bad_command_line_values_are_usage_errors() {
    let tmp = tempfile::tempdir().unwrap();
    fs::write(tmp.path().join("inst.json"), good_instance(|_| {})).unwrap();
    fs::write(tmp.path().join("job.toml"), SPHERE).unwrap();
    for a in [
        &["nest", "inst.json", "-o", "out", "--time-limit", "-1"][..],
        &["nest", "inst.json", "-o", "out", "--time-limit", "NaN"],
        &["nest", "inst.json", "-o", "out", "--seed", "-3"],
        &["run", "job.toml", "-o", "out", "--neighbours", "magic"],
        &["check", "job.toml", "--compare", "--neighbours", "uv"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_plateshell"))
            .args(a)
            .current_dir(tmp.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.starts_with("error: "), "{a:?}: {err}");
        assert!(!err.contains("panicked"), "{a:?}: {err}");
        assert!(!tmp.path().join("out").exists(), "{a:?} wrote out/");
    }
}
