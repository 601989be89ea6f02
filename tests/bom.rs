//! The bill of materials through its writers: a square plate with 45° bevels is a frustum of a
//! pyramid whose volume, areas, rectangle and cut lengths have closed forms; on the samples,
//! the rows agree with the model, the layout and the nesting-free run, and rerun byte for byte.

use glam::{DVec2, DVec3};
use plateshell::export::bom::{self, Bom};
use plateshell::export::folder::OutputFolder;
use plateshell::fabricate::{make_plates, Plates};
use plateshell::geom::Plane;
use plateshell::job::FabricateSpec;
use plateshell::pipeline::{self, Options, Outcome, Stop};
use plateshell::planarize::{
    CutPlane, Edge, Panel, PanelMesh, PlaneRef, SeedPoint, Vertex, VertexKind,
};
use plateshell::surface::{CurvatureClass, Derivatives, LocalGeometry, Surface, UvDomain};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Side of the square outer face, mm.
const A: f64 = 1000.0;
/// Thickness, mm.
const T: f64 = 100.0;

/// A flat surface; never evaluated under the default grain rule.
#[derive(Debug)]
struct Flat;

impl Surface for Flat {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        Derivatives {
            s: DVec3::new(u, v, 0.0),
            su: DVec3::X,
            sv: DVec3::Y,
            suu: DVec3::ZERO,
            suv: DVec3::ZERO,
            svv: DVec3::ZERO,
        }
    }
    fn natural_domain(&self) -> UvDomain {
        UvDomain {
            u: [0.0, 1.0],
            v: [0.0, 1.0],
        }
    }
}

/// One square panel A × A in z = 0, normal +z, closed by four cut planes leaning 45° inwards:
/// the plate is the frustum with the inner face (A − 2T)² at z = −T.
fn frustum_mesh() -> PanelMesh {
    let h = A / 2.0;
    let corners = [(-h, -h), (h, -h), (h, h), (-h, h)];
    // Cut k holds side k (corner k → k + 1); its outward normal leans down by 45°.
    let outward = [-DVec3::Y, DVec3::X, DVec3::Y, -DVec3::X];
    let cuts: Vec<CutPlane> = outward
        .iter()
        .zip(["v0", "u1", "v1", "u0"])
        .map(|(&o, side)| CutPlane {
            side: side.to_string(),
            plane: Plane::through(o * h, (o - DVec3::Z).normalize()),
        })
        .collect();
    let vertices = (0..4)
        .map(|k| {
            let mut planes = [
                PlaneRef::Panel(0),
                PlaneRef::Cut((k + 3) % 4),
                PlaneRef::Cut(k),
            ];
            planes.sort();
            Vertex {
                id: k,
                point: DVec3::new(corners[k].0, corners[k].1, 0.0),
                kind: VertexKind::Corner,
                planes,
                flags: Vec::new(),
            }
        })
        .collect();
    let edges = (0..4)
        .map(|k| Edge {
            id: k,
            vertices: [k, (k + 1) % 4],
            panels: vec![0],
            length: A,
            fold_deg: 0.0,
        })
        .collect();
    let seed = SeedPoint {
        id: 0,
        uv: DVec2::ZERO,
        geo: LocalGeometry {
            point: DVec3::ZERO,
            normal: DVec3::Z,
            first: [1.0, 0.0, 1.0],
            second: [0.0; 3],
            gauss: 0.0,
            mean: 0.0,
            k1: 0.0,
            k2: 0.0,
            t1: DVec3::X,
            t2: DVec3::Y,
            class: CurvatureClass::Parabolic,
        },
    };
    PanelMesh {
        seeds: vec![seed],
        vertices,
        panels: vec![Panel {
            id: 0,
            seed: 0,
            plane: Plane::through(DVec3::ZERO, DVec3::Z),
            vertices: vec![0, 1, 2, 3],
            neighbours: vec![None; 4],
            boundary: true,
        }],
        edges,
        cuts,
        spacing: A,
        diagnostics: Vec::new(),
    }
}

fn frustum_plates() -> Plates {
    let spec = toml::from_str::<FabricateSpec>("thickness_mm = 100.0\ndensity_kg_m3 = 500.0")
        .expect("parses")
        .resolve()
        .expect("valid");
    make_plates(frustum_mesh().into(), &Flat, &spec)
}

/// A written table as (header, rows) of strings.
fn table(write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>) -> Table {
    let mut bytes = Vec::new();
    write(&mut bytes).expect("writes to memory");
    let text = String::from_utf8(bytes).expect("UTF-8");
    assert!(!text.contains('\r'), "LF line ends");
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect());
    Table {
        header: lines.next().unwrap_or_default(),
        rows: lines.collect(),
    }
}

struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn cell(&self, row: usize, column: &str) -> &str {
        let c = self
            .header
            .iter()
            .position(|h| h == column)
            .unwrap_or_else(|| panic!("no column {column}"));
        &self.rows[row][c]
    }

    fn number(&self, row: usize, column: &str) -> f64 {
        let cell = self.cell(row, column);
        cell.parse()
            .unwrap_or_else(|_| panic!("{column} row {row}: {cell:?} is no number"))
    }

    fn summary(&self, figure: &str, class: &str) -> f64 {
        let row = self
            .rows
            .iter()
            .position(|r| r[0] == figure && r[1] == class)
            .unwrap_or_else(|| panic!("no summary row {figure} {class}"));
        self.number(row, "value")
    }
}

#[test]
fn a_square_plate_with_45_degree_bevels_is_a_frustum_in_the_bom() {
    let plates = frustum_plates();
    let b = A - 2.0 * T;
    let bom = Bom::new(&plates, None, 50.0);
    let panels = table(|w| bom::write_panels_csv(w, &bom));
    assert_eq!(panels.rows.len(), 1);
    // V = h/3 (a² + ab + b²) = 100/3 · 2.44e6 mm³ = 0.081333333 m³ (9 decimals: 1 mm³).
    let volume_mm3 = T / 3.0 * (A * A + A * b + b * b);
    assert_eq!(
        panels.cell(0, "volume_m3"),
        format!("{:.9}", volume_mm3 / 1e9)
    );
    assert_eq!(panels.cell(0, "volume_m3"), "0.081333333");
    assert_eq!(panels.cell(0, "mass_kg"), "40.667"); // × 500 kg/m³
    assert_eq!(panels.cell(0, "area_top_m2"), "1.000000");
    assert_eq!(panels.cell(0, "area_bottom_m2"), "0.640000");
    // The footprint is the outer square (the inner one lies inside it).
    assert_eq!(panels.cell(0, "bbox_length_mm"), "1000.00");
    assert_eq!(panels.cell(0, "bbox_width_mm"), "1000.00");
    assert_eq!(panels.cell(0, "gross_area_m2"), "1.000000");
    assert_eq!(panels.cell(0, "perimeter_m"), "4.0000");
    assert_eq!(panels.cell(0, "bevel_edge_m"), "4.0000");
    assert_eq!(panels.cell(0, "max_bevel_deg"), "45.00");
    assert_eq!(panels.cell(0, "sides"), "4");
    assert_eq!(panels.cell(0, "thickness_mm"), "100.00");
    for placement in ["sheet", "x_mm", "y_mm", "rotation_deg", "mirrored"] {
        assert_eq!(panels.cell(0, placement), "", "{placement} without nesting");
    }
    // 1000 mm rounded up to 300 mm steps: 1200 × 1200.
    let coarse = Bom::new(&plates, None, 300.0);
    let coarse = table(|w| bom::write_panels_csv(w, &coarse));
    assert_eq!(coarse.cell(0, "gross_area_m2"), "1.440000");

    let edges = table(|w| bom::write_edges_csv(w, &bom));
    assert_eq!(edges.rows.len(), 4);
    for r in 0..4 {
        assert_eq!(edges.cell(r, "kind"), "boundary");
        assert_eq!(edges.cell(r, "panel_a"), "P-0001");
        assert_eq!(edges.cell(r, "panel_b"), "");
        assert_eq!(edges.cell(r, "bevel_deg"), "45.00", "a ridge-like cut: +");
        assert_eq!(edges.cell(r, "length_mm"), "1000.00");
    }
    let sheets = table(|w| bom::write_sheets_csv(w, &bom));
    assert_eq!(sheets.header, bom::SHEET_COLUMNS);
    assert!(sheets.rows.is_empty(), "no sheets without nesting");
    let summary = table(|w| bom::write_summary_csv(w, &bom));
    assert_eq!(summary.summary("volume", ""), 0.081333333);
    assert_eq!(summary.summary("cut_length", ""), 4.0);
    assert_eq!(summary.summary("cut_length", "30-45"), 4.0);
    assert_eq!(summary.summary("cut_length", "0"), 0.0);
    assert_eq!(summary.summary("cut_length", "45+"), 0.0);
}

#[test]
fn square_joints_are_priced_as_square_cuts() {
    let spec = toml::from_str::<FabricateSpec>("thickness_mm = 100.0\njoint = \"square\"")
        .expect("parses")
        .resolve()
        .expect("valid");
    let plates = make_plates(frustum_mesh().into(), &Flat, &spec);
    let bom = Bom::new(&plates, None, 50.0);
    let panels = table(|w| bom::write_panels_csv(w, &bom));
    // A prism A × A × T.
    assert_eq!(panels.cell(0, "volume_m3"), "0.100000000");
    assert_eq!(panels.cell(0, "area_bottom_m2"), "1.000000");
    assert_eq!(panels.cell(0, "bevel_edge_m"), "0.0000");
    assert_eq!(panels.cell(0, "max_bevel_deg"), "0.00");
    let summary = table(|w| bom::write_summary_csv(w, &bom));
    assert_eq!(summary.summary("cut_length", "0"), 4.0);
}

fn sample(name: &str, stop: Stop) -> (plateshell::job::Job, Outcome) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("samples")
        .join(name);
    let job = plateshell::job::load(&path).expect("the sample loads");
    let options = Options {
        stop,
        ..Options::default()
    };
    let outcome = pipeline::run(&job, &options, &|_| {}).expect("the sample runs");
    (job, outcome)
}

#[test]
fn the_pavilion_bom_agrees_with_the_model_and_the_layout() {
    let (job, o) = sample("pavilion.toml", Stop::Everything);
    let plates = o.plates.as_ref().expect("plates");
    let layout = o.layout.as_ref().expect("nested");
    let bom = Bom::new(plates, Some(layout), job.output.gross_area_step_mm);
    let panels = table(|w| bom::write_panels_csv(w, &bom));
    assert_eq!(panels.header, bom::PANEL_COLUMNS);
    // Every model panel once, in id order.
    let labels: Vec<&str> = (0..panels.rows.len())
        .map(|r| panels.cell(r, "label"))
        .collect();
    let want: Vec<String> = (0..plates.plates.len())
        .map(plateshell::labels::panel_label)
        .collect();
    assert_eq!(labels, want);
    // Area sums: each cell is rounded to 1 mm² (0.5e-6 m²).
    let n = plates.plates.len() as f64;
    for (column, exact) in [
        (
            "area_top_m2",
            plates.plates.iter().map(|p| p.area_outer).sum::<f64>(),
        ),
        (
            "area_bottom_m2",
            plates.plates.iter().map(|p| p.area_inner).sum::<f64>(),
        ),
        (
            "volume_m3",
            plates.plates.iter().map(|p| p.volume).sum::<f64>() * 1e-3,
        ),
    ] {
        let sum: f64 = (0..panels.rows.len())
            .map(|r| panels.number(r, column))
            .sum();
        assert!(
            (sum - exact * 1e-6).abs() <= n * 0.5e-6,
            "{column}: {sum} vs {exact}"
        );
    }
    // Gross ≥ rectangle ≥ net, per panel.
    for r in 0..panels.rows.len() {
        let rect = panels.number(r, "bbox_length_mm") * panels.number(r, "bbox_width_mm") * 1e-6;
        let gross = panels.number(r, "gross_area_m2");
        assert!(gross + 1e-6 >= rect && rect + 1e-6 >= panels.number(r, "area_top_m2"));
        assert!(panels.number(r, "bbox_length_mm") >= panels.number(r, "bbox_width_mm"));
    }
    // Sheets: one row per used sheet, parts adding up to the placed panels, utilization as
    // the nester reports it.
    let sheets = table(|w| bom::write_sheets_csv(w, &bom));
    assert_eq!(sheets.rows.len(), layout.sheets.len());
    let mut parts_per_sheet: BTreeMap<String, usize> = BTreeMap::new();
    for r in 0..panels.rows.len() {
        *parts_per_sheet
            .entry(panels.cell(r, "sheet").to_string())
            .or_default() += 1;
    }
    for (r, s) in layout.sheets.iter().enumerate() {
        let label = sheets.cell(r, "sheet");
        assert_eq!(label, plateshell::labels::sheet_label(s.id));
        assert_eq!(sheets.number(r, "parts") as usize, s.panels.len());
        assert_eq!(parts_per_sheet.get(label).copied(), Some(s.panels.len()));
        let pct = sheets.number(r, "utilization_pct");
        assert!(
            (pct - 100.0 * s.utilization).abs() <= 0.01,
            "{pct} vs {}",
            s.utilization
        );
        let area = s.width_mm * s.length_mm * 1e-6;
        let (net, waste) = (
            sheets.number(r, "net_area_m2"),
            sheets.number(r, "waste_m2"),
        );
        assert!((net + waste - area).abs() <= 2e-6);
    }
    let summary = table(|w| bom::write_summary_csv(w, &bom));
    assert_eq!(summary.summary("panels", ""), n);
    assert_eq!(summary.summary("sheets", "") as usize, layout.sheets.len());
    let classes: f64 = bom::BEVEL_CLASS_NAMES
        .iter()
        .map(|c| summary.summary("cut_length", c))
        .sum();
    assert!((classes - summary.summary("cut_length", "")).abs() <= 5e-4);
    // An interior side is cut on both its plates: cut length = 2 interior + boundary lengths.
    let twice: f64 = plates
        .mesh
        .edges
        .iter()
        .map(|e| e.length * e.panels.len() as f64)
        .sum();
    assert!((summary.summary("cut_length", "") - twice * 1e-3).abs() <= 5e-5);
}

#[test]
fn without_nesting_the_sheet_columns_are_empty_and_a_rerun_is_byte_identical() {
    let (job, o) = sample("pavilion.toml", Stop::AfterPlates);
    assert!(o.layout.is_none());
    let dir = tempfile::tempdir().expect("temp dir");
    let mut written = Vec::new();
    for run in ["a", "b"] {
        let target = dir.path().join(run);
        let folder = OutputFolder::create(&target).expect("folder");
        pipeline::write_outputs(folder, &job, &o, &Options::default()).expect("writes");
        let files: Vec<Vec<u8>> = ["panels", "edges", "sheets", "summary"]
            .iter()
            .map(|f| std::fs::read(target.join("bom").join(format!("{f}.csv"))).expect("bom"))
            .collect();
        written.push(files);
    }
    assert_eq!(written[0], written[1]);
    let sheets = String::from_utf8(written[0][2].clone()).expect("UTF-8");
    assert_eq!(sheets, format!("{}\n", bom::SHEET_COLUMNS.join(",")));
    let panels = table(|w| w.write_all(&written[0][0]));
    assert_eq!(panels.rows.len(), o.planarized.mesh.panels.len());
    for r in 0..panels.rows.len() {
        assert_eq!(panels.cell(r, "sheet"), "");
        assert_eq!(panels.cell(r, "x_mm"), "");
    }
    let summary = table(|w| w.write_all(&written[0][3]));
    assert!(summary.rows.iter().all(|r| r[0] != "sheets"));
}
