//! Bill of materials (DESIGN §7): `bom/panels.csv`, `edges.csv`, `sheets.csv` and `summary.csv`,
//! the takeoff a contractor prices from — CLT by gross rectangle area and volume, CNC time by
//! cut length per bevel class.
//!
//! [`Bom::new`] turns the plates (and the layout, when the job was nested) into plain rows;
//! the `write_*_csv` functions write them. The files are UTF-8 without BOM, comma-separated,
//! `\n`-terminated, `.` as decimal separator, with a fixed number of decimals per column (the
//! type of each field, [`Fixed<D>`], says how many) and the unit in each column name. A cell is
//! empty where there is nothing to say (no nesting, a boundary edge) or the figure is undefined
//! (a degenerate panel's non-finite value). Column order is the field order of the row structs
//! and is part of the contract (docs/outputs.md, "Bill of materials").

use crate::export::num;
use crate::fabricate::gate::{Face, Reason};
use crate::fabricate::Joint;
use crate::fabricate::Plates;
use crate::geom::{min_area_rect, REL_LENGTH_TOL};
use crate::labels::{edge_label, panel_label, sheet_label};
use crate::nest::{footprints, Layout};
use glam::DVec2;
use rayon::prelude::*;
use serde::{Serialize, Serializer};
use std::io::{self, Write};

/// mm² per m².
const MM2_PER_M2: f64 = 1e6;
/// mm³ per m³.
const MM3_PER_M3: f64 = 1e9;
/// mm per m.
const MM_PER_M: f64 = 1e3;

/// A bevel at most this far from 0° counts as a square cut: half the 0.01° the bevel columns
/// print, so an edge shown as `0.00` is never counted as bevelled.
pub const SQUARE_CUT_TOL_DEG: f64 = 0.005;

/// Upper bounds of the bevel classes of summary.csv (|bevel| in degrees, each class is
/// (previous bound, bound]); the first class is the square cuts (≤ [`SQUARE_CUT_TOL_DEG`]) and
/// the last is everything above 45°. 15° steps are the usual tilt classes of CLT joinery
/// machines' pricing.
pub const BEVEL_CLASS_BOUNDS_DEG: [f64; 3] = [15.0, 30.0, 45.0];

/// Names of the bevel classes, in order: square, the bounded classes, over the last bound.
pub const BEVEL_CLASS_NAMES: [&str; 5] = ["0", "0-15", "15-30", "30-45", "45+"];

/// A number written with exactly `D` decimals (`-0.00` is written `0.00`); an empty cell when it
/// is not finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed<const D: usize>(pub f64);

impl<const D: usize> Fixed<D> {
    /// The cell text.
    pub fn text(self) -> String {
        if !self.0.is_finite() {
            return String::new();
        }
        num::fixed(self.0, D)
    }
}

impl<const D: usize> Serialize for Fixed<D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_newtype_struct(DECIMAL, &self.text())
    }
}

/// The newtype name under which decimal cells ([`Fixed`], [`Decimal`]) serialize their text:
/// CSV writes the text, and the spreadsheet writer (`bom_xlsx`) knows the cell is a number
/// with as many decimals as the text has.
pub const DECIMAL: &str = "plateshell::Decimal";

/// A number already written with its decimals (summary.csv's `value`: the decimals depend on
/// the unit); an empty text when undefined.
#[derive(Debug, Clone, PartialEq)]
pub struct Decimal(pub String);

impl Serialize for Decimal {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_newtype_struct(DECIMAL, &self.0)
    }
}

/// One row of panels.csv.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PanelRow {
    /// Panel label, `P-0001`.
    pub label: String,
    /// Number of sides.
    pub sides: usize,
    /// Material preset name.
    pub material: String,
    /// Layer thicknesses outer face first, mm, joined by `-` (`40-20-40`); empty if unknown.
    pub layup: String,
    /// Board thickness, mm.
    pub thickness_mm: Fixed<2>,
    /// The grain rule of the job (`longest-edge`, `t1`, `u`, …).
    pub grain: String,
    /// Grain direction (the frame's x axis) in model coordinates, unit vector: x.
    pub grain_x: Fixed<4>,
    /// … y.
    pub grain_y: Fixed<4>,
    /// … z.
    pub grain_z: Fixed<4>,
    /// Outer (top) face area, m².
    pub area_top_m2: Fixed<6>,
    /// Inner (bottom) face area, m².
    pub area_bottom_m2: Fixed<6>,
    /// Long side of the footprint's minimum-area enclosing rectangle, mm.
    pub bbox_length_mm: Fixed<2>,
    /// Short side of it, mm.
    pub bbox_width_mm: Fixed<2>,
    /// That rectangle with both sides rounded up to the gross-area step, m².
    pub gross_area_m2: Fixed<6>,
    /// Exact volume of the plate solid, m³.
    pub volume_m3: Fixed<9>,
    /// Volume × density, kg.
    pub mass_kg: Fixed<3>,
    /// Outer-face perimeter (every side is cut), m.
    pub perimeter_m: Fixed<4>,
    /// Outer-face length of the sides not cut square, m.
    pub bevel_edge_m: Fixed<4>,
    /// Largest |bevel| cut on the plate, degrees.
    pub max_bevel_deg: Fixed<2>,
    /// Sheet label (`S-001`); empty when not nested or not placed.
    pub sheet: String,
    /// Placement: translation x (along the sheet's length), mm.
    pub x_mm: Option<Fixed<2>>,
    /// Placement: translation y (along the sheet's width), mm.
    pub y_mm: Option<Fixed<2>>,
    /// Placement: rotation counter-clockwise about the frame origin, degrees.
    pub rotation_deg: Option<Fixed<4>>,
    /// Placement: mirrored (y → −y) before the rotation, `yes`/`no`.
    pub mirrored: String,
    /// `ok`, or `rejected` for a panel that cannot be built (never nested nor cut; its
    /// takeoff figures are empty and it counts in no total).
    pub status: &'static str,
    /// Why a rejected panel cannot be built (`outer face self-intersecting`, …); else empty.
    pub reason: String,
}

/// One row of edges.csv.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EdgeRow {
    /// Edge label, `E-0001`.
    pub label: String,
    /// The panel whose counter-clockwise cycle the edge runs in.
    pub panel_a: String,
    /// The other panel; empty on the boundary.
    pub panel_b: String,
    /// Length on the outer face, mm.
    pub length_mm: Fixed<2>,
    /// Fold angle between the two panels, degrees (0 on the boundary).
    pub fold_deg: Fixed<2>,
    /// Signed bevel as cut, degrees: + ridge (inner face smaller), − valley; 0 for square joints.
    pub bevel_deg: Fixed<2>,
    /// `interior` or `boundary`.
    pub kind: &'static str,
}

/// One row of sheets.csv.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SheetRow {
    /// Sheet label, `S-001` (its cut files are `cut/sheet-001.*`).
    pub sheet: String,
    /// Stock name.
    pub stock: String,
    /// Width (sheet y), mm.
    pub width_mm: Fixed<1>,
    /// Length (sheet x), mm.
    pub length_mm: Fixed<1>,
    /// Panels placed on it.
    pub parts: usize,
    /// Σ footprint area of its parts, m².
    pub net_area_m2: Fixed<6>,
    /// Net area / sheet area, %.
    pub utilization_pct: Fixed<2>,
    /// Sheet area − net area, m².
    pub waste_m2: Fixed<6>,
}

/// One row of summary.csv: a named figure, an optional class, its value and unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryRow {
    /// What is counted (`panels`, `sheets`, `area_top`, `cut_length`, …).
    pub figure: &'static str,
    /// Sub-class: the stock name for `sheets`, the bevel class for `cut_length`; else empty.
    pub class: String,
    /// The figure, with the decimals of its unit (counts 0, m 4, m² 6, m³ 9, kg 3, % 2).
    pub value: Decimal,
    /// `count`, `m`, `m2`, `m3`, `kg` or `pct`.
    pub unit: &'static str,
}

/// Column names of panels.csv, in order.
pub const PANEL_COLUMNS: [&str; 26] = [
    "label",
    "sides",
    "material",
    "layup",
    "thickness_mm",
    "grain",
    "grain_x",
    "grain_y",
    "grain_z",
    "area_top_m2",
    "area_bottom_m2",
    "bbox_length_mm",
    "bbox_width_mm",
    "gross_area_m2",
    "volume_m3",
    "mass_kg",
    "perimeter_m",
    "bevel_edge_m",
    "max_bevel_deg",
    "sheet",
    "x_mm",
    "y_mm",
    "rotation_deg",
    "mirrored",
    "status",
    "reason",
];
/// Column names of edges.csv, in order.
pub const EDGE_COLUMNS: [&str; 7] = [
    "label",
    "panel_a",
    "panel_b",
    "length_mm",
    "fold_deg",
    "bevel_deg",
    "kind",
];
/// Column names of sheets.csv, in order.
pub const SHEET_COLUMNS: [&str; 8] = [
    "sheet",
    "stock",
    "width_mm",
    "length_mm",
    "parts",
    "net_area_m2",
    "utilization_pct",
    "waste_m2",
];
/// Column names of summary.csv, in order.
pub const SUMMARY_COLUMNS: [&str; 4] = ["figure", "class", "value", "unit"];

/// The four tables.
#[derive(Debug, Clone, PartialEq)]
pub struct Bom {
    /// One row per panel, by panel id.
    pub panels: Vec<PanelRow>,
    /// One row per edge, by edge id.
    pub edges: Vec<EdgeRow>,
    /// One row per used sheet, in sheet order (none without nesting).
    pub sheets: Vec<SheetRow>,
    /// Totals.
    pub summary: Vec<SummaryRow>,
}

/// Per-panel figures in working units (mm, mm², mm³) before rounding, for the totals.
#[derive(Debug, Clone, Copy, Default)]
struct PanelFigures {
    gross_mm2: f64,
    perimeter_mm: f64,
    bevel_mm: f64,
    /// Cut length (outer face) per bevel class, mm.
    by_class_mm: [f64; 5],
}

impl Bom {
    /// The tables of `plates`, with the sheet columns filled from `layout` when given.
    /// `gross_area_step_mm` (> 0, `[output] gross_area_step_mm`) is the step both sides of each
    /// panel's minimum rectangle are rounded up to.
    pub fn new(plates: &Plates, layout: Option<&Layout>, gross_area_step_mm: f64) -> Bom {
        let side_cuts = side_cuts(plates);
        let (panels, figures): (Vec<PanelRow>, Vec<PanelFigures>) = (0..plates.plates.len())
            .into_par_iter()
            .map(|id| panel_row(plates, layout, id, &side_cuts[id], gross_area_step_mm))
            .unzip();
        let edges = edge_rows(plates);
        let sheets = layout.map_or_else(Vec::new, |l| sheet_rows(l, &footprints(plates)));
        let summary = summary_rows(plates, layout, &figures, &sheets);
        Bom {
            panels,
            edges,
            sheets,
            summary,
        }
    }
}

/// The row of panel `id` and its figures for the summary; `sides` are its (outer-face length,
/// cut bevel) pairs.
fn panel_row(
    plates: &Plates,
    layout: Option<&Layout>,
    id: usize,
    sides: &[(f64, f64)],
    gross_area_step_mm: f64,
) -> (PanelRow, PanelFigures) {
    let plate = &plates.plates[id];
    let mut f = PanelFigures::default();
    let mut max_bevel: f64 = 0.0;
    for &(length, bevel) in sides {
        f.perimeter_mm += length;
        f.by_class_mm[bevel_class(bevel)] += length;
        if bevel.abs() > SQUARE_CUT_TOL_DEG {
            f.bevel_mm += length;
        }
        max_bevel = max_bevel.max(bevel.abs());
    }
    // The blank must hold the footprint, the union of both faces; that union has the same
    // convex hull as the faces' corners, hence the same minimum rectangle.
    let corners: Vec<DVec2> = plate
        .outline
        .iter()
        .chain(&plate.inner_outline)
        .copied()
        .collect();
    let rect = min_area_rect(&corners);
    let (length, width) = rect.map_or((f64::NAN, f64::NAN), |r| (r.length, r.width));
    f.gross_mm2 = round_up(length, gross_area_step_mm) * round_up(width, gross_area_step_mm);
    let placed = layout.and_then(|l| l.placements.get(id).copied().flatten());
    let spec = &plates.spec;
    let g = plate.frame.x;
    let reason = plates.gate.reason(id);
    // A rejected panel is not bought, cut or priced: its takeoff figures are left empty, and
    // a face the gate found unsound has no area to give.
    let priced = |x: f64| if reason.is_some() { f64::NAN } else { x };
    let sound = |face: Face, x: f64| match reason.and_then(Reason::face) {
        Some(Face::Outer) => f64::NAN,
        Some(bad) if bad == face => f64::NAN,
        _ => x,
    };
    let row = PanelRow {
        label: panel_label(id),
        sides: plate.outline.len(),
        material: spec.material_name.clone(),
        layup: layup(&spec.material.layers_mm),
        thickness_mm: Fixed(plates.thickness),
        grain: grain_name(spec.grain).to_string(),
        grain_x: Fixed(g.x),
        grain_y: Fixed(g.y),
        grain_z: Fixed(g.z),
        area_top_m2: Fixed(sound(Face::Outer, plate.area_outer) / MM2_PER_M2),
        area_bottom_m2: Fixed(sound(Face::Inner, plate.area_inner) / MM2_PER_M2),
        bbox_length_mm: Fixed(length),
        bbox_width_mm: Fixed(width),
        gross_area_m2: Fixed(priced(f.gross_mm2) / MM2_PER_M2),
        volume_m3: Fixed(priced(plate.volume) / MM3_PER_M3),
        mass_kg: Fixed(priced(plate.volume) / MM3_PER_M3 * spec.material.density_kg_m3),
        perimeter_m: Fixed(priced(f.perimeter_mm) / MM_PER_M),
        bevel_edge_m: Fixed(priced(f.bevel_mm) / MM_PER_M),
        max_bevel_deg: Fixed(priced(max_bevel)),
        sheet: placed.map(|p| sheet_label(p.sheet)).unwrap_or_default(),
        x_mm: placed.map(|p| Fixed(p.x)),
        y_mm: placed.map(|p| Fixed(p.y)),
        rotation_deg: placed.map(|p| Fixed(p.rotation_deg)),
        mirrored: placed
            .map(|p| if p.mirrored { "yes" } else { "no" })
            .unwrap_or_default()
            .to_string(),
        status: if reason.is_some() { "rejected" } else { "ok" },
        reason: reason.map(|r| r.to_string()).unwrap_or_default(),
    };
    if reason.is_some() {
        f = PanelFigures::default();
    }
    (row, f)
}

/// The bevel a plate's edge is actually cut with: the mitre bevel, or 0 for square joints
/// (every side of a prism is cut perpendicular to the faces).
fn cut_bevel(plates: &Plates, edge: usize) -> f64 {
    match plates.spec.joint {
        Joint::Mitre => plates.edges.get(edge).map_or(0.0, |c| c.bevel_deg),
        Joint::Square => 0.0,
    }
}

/// For every panel, (outer-face length, cut bevel) of each side.
fn side_cuts(plates: &Plates) -> Vec<Vec<(f64, f64)>> {
    let mut sides = vec![Vec::new(); plates.plates.len()];
    for e in &plates.mesh.edges {
        let bevel = cut_bevel(plates, e.id);
        for &p in &e.panels {
            if let Some(s) = sides.get_mut(p) {
                s.push((e.length, bevel));
            }
        }
    }
    sides
}

/// Index into [`BEVEL_CLASS_NAMES`] of a signed bevel.
fn bevel_class(bevel_deg: f64) -> usize {
    let b = bevel_deg.abs();
    if b <= SQUARE_CUT_TOL_DEG {
        return 0;
    }
    1 + BEVEL_CLASS_BOUNDS_DEG
        .iter()
        .take_while(|&&bound| b > bound)
        .count()
}

/// `x` rounded up to a multiple of `step`; a length within [`REL_LENGTH_TOL`] of a multiple is
/// that multiple (a 1200 mm panel measured as 1200.000000001 mm is not priced as 1250).
fn round_up(x: f64, step: f64) -> f64 {
    if !(step > 0.0 && step.is_finite()) {
        return x;
    }
    (x / step - REL_LENGTH_TOL * (x / step).abs().max(1.0))
        .ceil()
        .max(0.0)
        * step
}

fn layup(layers_mm: &[f64]) -> String {
    layers_mm
        .iter()
        .map(|l| format!("{l}"))
        .collect::<Vec<_>>()
        .join("-")
}

fn grain_name(grain: crate::fabricate::Grain) -> &'static str {
    use crate::fabricate::Grain;
    match grain {
        Grain::LongestEdge => "longest-edge",
        Grain::T1 => "t1",
        Grain::T2 => "t2",
        Grain::U => "u",
        Grain::V => "v",
        Grain::Direction => "direction",
    }
}

fn edge_rows(plates: &Plates) -> Vec<EdgeRow> {
    plates
        .mesh
        .edges
        .par_iter()
        .map(|e| {
            let other = e.panels.get(1).copied();
            EdgeRow {
                label: edge_label(e.id),
                panel_a: e
                    .panels
                    .first()
                    .map(|&p| panel_label(p))
                    .unwrap_or_default(),
                panel_b: other.map(panel_label).unwrap_or_default(),
                length_mm: Fixed(e.length),
                fold_deg: Fixed(e.fold_deg),
                bevel_deg: Fixed(cut_bevel(plates, e.id)),
                kind: if other.is_some() {
                    "interior"
                } else {
                    "boundary"
                },
            }
        })
        .collect()
}

fn sheet_rows(layout: &Layout, feet: &[Vec<DVec2>]) -> Vec<SheetRow> {
    layout
        .sheets
        .iter()
        .map(|s| {
            let net: f64 = s
                .panels
                .iter()
                .filter_map(|&p| feet.get(p))
                .map(|f| crate::geom::signed_area(f).abs())
                .sum();
            let area = s.width_mm * s.length_mm;
            SheetRow {
                sheet: sheet_label(s.id),
                stock: s.name.clone(),
                width_mm: Fixed(s.width_mm),
                length_mm: Fixed(s.length_mm),
                parts: s.panels.len(),
                net_area_m2: Fixed(net / MM2_PER_M2),
                utilization_pct: Fixed(if area > 0.0 { 100.0 * net / area } else { 0.0 }),
                waste_m2: Fixed((area - net) / MM2_PER_M2),
            }
        })
        .collect()
}

fn summary_rows(
    plates: &Plates,
    layout: Option<&Layout>,
    figures: &[PanelFigures],
    sheets: &[SheetRow],
) -> Vec<SummaryRow> {
    let row = |figure, class: &str, value: String, unit| SummaryRow {
        figure,
        class: class.to_string(),
        value: Decimal(value),
        unit,
    };
    let count = |n: usize| n.to_string();
    let rejected = plates.gate.rejected_count();
    let mut rows = vec![
        row("panels", "", count(plates.plates.len()), "count"),
        row("rejected_panels", "", count(rejected), "count"),
    ];
    if let Some(l) = layout {
        rows.push(row("sheets", "", count(l.sheets.len()), "count"));
        let mut stocks: Vec<(usize, &str)> = l
            .sheets
            .iter()
            .map(|s| (s.stock, s.name.as_str()))
            .collect();
        stocks.sort_unstable();
        stocks.dedup();
        for (stock, name) in stocks {
            let n = l.sheets.iter().filter(|s| s.stock == stock).count();
            rows.push(row("sheets", name, count(n), "count"));
        }
        let unplaced = (0..plates.plates.len())
            .filter(|&p| {
                plates.gate.is_buildable(p) && l.placements.get(p).is_none_or(Option::is_none)
            })
            .count();
        rows.push(row("unplaced_panels", "", count(unplaced), "count"));
    }
    // Totals over the panels that are built; a rejected panel's figures are zero already.
    let sum = |f: &dyn Fn(usize) -> f64| {
        (0..plates.plates.len())
            .filter(|&p| plates.gate.is_buildable(p))
            .map(f)
            .sum::<f64>()
    };
    let m2 = |x: f64| Fixed::<6>(x / MM2_PER_M2).text();
    let m = |x: f64| Fixed::<4>(x / MM_PER_M).text();
    let volume = sum(&|i| plates.plates[i].volume);
    rows.push(row(
        "area_top",
        "",
        m2(sum(&|i| plates.plates[i].area_outer)),
        "m2",
    ));
    rows.push(row(
        "area_bottom",
        "",
        m2(sum(&|i| plates.plates[i].area_inner)),
        "m2",
    ));
    rows.push(row(
        "gross_area",
        "",
        m2(sum(&|i| figures[i].gross_mm2)),
        "m2",
    ));
    if layout.is_some() {
        let sheet_area: f64 = layout
            .map(|l| l.sheets.iter().map(|s| s.width_mm * s.length_mm).sum())
            .unwrap_or(0.0);
        let net: f64 = sheets.iter().map(|s| s.net_area_m2.0).sum::<f64>() * MM2_PER_M2;
        rows.push(row("sheet_area", "", m2(sheet_area), "m2"));
        rows.push(row("net_area_on_sheets", "", m2(net), "m2"));
        rows.push(row("waste", "", m2(sheet_area - net), "m2"));
        let pct = if sheet_area > 0.0 {
            100.0 * net / sheet_area
        } else {
            0.0
        };
        rows.push(row("utilization", "", Fixed::<2>(pct).text(), "pct"));
    }
    rows.push(row(
        "volume",
        "",
        Fixed::<9>(volume / MM3_PER_M3).text(),
        "m3",
    ));
    rows.push(row(
        "mass",
        "",
        Fixed::<3>(volume / MM3_PER_M3 * plates.spec.material.density_kg_m3).text(),
        "kg",
    ));
    rows.push(row(
        "cut_length",
        "",
        m(sum(&|i| figures[i].perimeter_mm)),
        "m",
    ));
    for (k, name) in BEVEL_CLASS_NAMES.iter().enumerate() {
        rows.push(row(
            "cut_length",
            name,
            m(sum(&|i| figures[i].by_class_mm[k])),
            "m",
        ));
    }
    rows
}

fn writer(w: &mut dyn Write) -> csv::Writer<&mut dyn Write> {
    csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(w)
}

/// Writes the header (always, so an empty table still has one) and the rows.
fn write_table<R: Serialize>(w: &mut dyn Write, header: &[&str], rows: &[R]) -> io::Result<()> {
    let mut out = writer(w);
    out.write_record(header)?;
    for r in rows {
        out.serialize(r)?;
    }
    out.flush()
}

/// Writes panels.csv.
pub fn write_panels_csv(w: &mut dyn Write, bom: &Bom) -> io::Result<()> {
    write_table(w, &PANEL_COLUMNS, &bom.panels)
}

/// Writes edges.csv.
pub fn write_edges_csv(w: &mut dyn Write, bom: &Bom) -> io::Result<()> {
    write_table(w, &EDGE_COLUMNS, &bom.edges)
}

/// Writes sheets.csv (only the header without nesting).
pub fn write_sheets_csv(w: &mut dyn Write, bom: &Bom) -> io::Result<()> {
    write_table(w, &SHEET_COLUMNS, &bom.sheets)
}

/// Writes summary.csv.
pub fn write_summary_csv(w: &mut dyn Write, bom: &Bom) -> io::Result<()> {
    write_table(w, &SUMMARY_COLUMNS, &bom.summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header serde would derive from a row's fields.
    fn derived_header<R: Serialize>(row: &R) -> String {
        let mut out = csv::Writer::from_writer(Vec::new());
        out.serialize(row).unwrap();
        let bytes = out.into_inner().unwrap();
        let text = String::from_utf8(bytes).unwrap();
        text.lines().next().unwrap().to_string()
    }

    #[test]
    fn column_constants_are_the_field_order() {
        let edge = EdgeRow {
            label: String::new(),
            panel_a: String::new(),
            panel_b: String::new(),
            length_mm: Fixed(0.0),
            fold_deg: Fixed(0.0),
            bevel_deg: Fixed(0.0),
            kind: "",
        };
        assert_eq!(derived_header(&edge), EDGE_COLUMNS.join(","));
        let sheet = SheetRow {
            sheet: String::new(),
            stock: String::new(),
            width_mm: Fixed(0.0),
            length_mm: Fixed(0.0),
            parts: 0,
            net_area_m2: Fixed(0.0),
            utilization_pct: Fixed(0.0),
            waste_m2: Fixed(0.0),
        };
        assert_eq!(derived_header(&sheet), SHEET_COLUMNS.join(","));
        let summary = SummaryRow {
            figure: "",
            class: String::new(),
            value: Decimal(String::new()),
            unit: "",
        };
        assert_eq!(derived_header(&summary), SUMMARY_COLUMNS.join(","));
        let z = Fixed(0.0);
        let panel = PanelRow {
            label: String::new(),
            sides: 0,
            material: String::new(),
            layup: String::new(),
            thickness_mm: z,
            grain: String::new(),
            grain_x: Fixed(0.0),
            grain_y: Fixed(0.0),
            grain_z: Fixed(0.0),
            area_top_m2: Fixed(0.0),
            area_bottom_m2: Fixed(0.0),
            bbox_length_mm: z,
            bbox_width_mm: z,
            gross_area_m2: Fixed(0.0),
            volume_m3: Fixed(0.0),
            mass_kg: Fixed(0.0),
            perimeter_m: Fixed(0.0),
            bevel_edge_m: Fixed(0.0),
            max_bevel_deg: z,
            sheet: String::new(),
            x_mm: None,
            y_mm: None,
            rotation_deg: None,
            mirrored: String::new(),
            status: "",
            reason: String::new(),
        };
        assert_eq!(derived_header(&panel), PANEL_COLUMNS.join(","));
    }

    #[test]
    fn fixed_decimals_never_print_negative_zero_or_nan() {
        assert_eq!(Fixed::<2>(1.005_1).text(), "1.01");
        assert_eq!(Fixed::<2>(-0.001).text(), "0.00");
        assert_eq!(Fixed::<0>(-0.4).text(), "0");
        assert_eq!(Fixed::<3>(-2.5).text(), "-2.500");
        assert_eq!(Fixed::<6>(f64::NAN).text(), "");
        assert_eq!(Fixed::<6>(f64::INFINITY).text(), "");
    }

    #[test]
    fn gross_sides_round_up_to_the_step_but_not_past_an_exact_multiple() {
        assert_eq!(round_up(1201.0, 50.0), 1250.0);
        assert_eq!(round_up(1200.0, 50.0), 1200.0);
        assert_eq!(round_up(1_200.000_000_1, 50.0), 1200.0);
        assert_eq!(round_up(1200.01, 50.0), 1250.0);
        assert_eq!(round_up(0.0, 50.0), 0.0);
        assert_eq!(round_up(3.2, 0.5), 3.5);
    }

    #[test]
    fn bevel_classes_are_half_open_from_below() {
        let classes: Vec<usize> = [
            0.0, 0.004, -0.01, 15.0, 15.01, -30.0, 44.99, 45.0, 45.1, 89.0,
        ]
        .iter()
        .map(|&b| bevel_class(b))
        .collect();
        assert_eq!(classes, [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]);
    }
}
