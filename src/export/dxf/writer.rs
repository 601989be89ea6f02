//! The DXF text itself, written tag by tag: AutoCAD R2000 (AC1015) with LWPOLYLINE contours, or
//! R12 (AC1009) with POLYLINE contours.
//!
//! Written by hand rather than with the `dxf` crate: that crate leaves the symbol tables without
//! handles (ezdxf's audit then has to repair seven tables per file) and stamps the clock and
//! random GUIDs into the header. This writer emits a fixed skeleton — every symbol table with
//! its handle and the entries AutoCAD requires, the model and paper space blocks and layouts, the
//! root dictionary — so the files audit clean and the same sheet gives the same bytes: handles
//! are counted in drawing order, and there is no creation time and no GUID.

use super::cut::{edge_placements, label_placement, CutPart, CutSheet, TextPlacement};
use crate::export::{DxfVersion, OutputSpec};
use crate::geom::bounds;
use glam::DVec2;
use std::io::{self, Write};

/// `$INSUNITS` value for millimetres.
const INSUNITS_MM: i32 = 4;

/// `$MEASUREMENT` value for metric (hatch patterns and linetypes from the metric files).
const MEASUREMENT_METRIC: i32 = 1;

/// Degree sign in DXF text (AutoCAD's control code, understood by every DXF reader).
pub const DXF_DEGREE: &str = "%%d";

/// Margin added around the content for the initial view, as a share of its size.
const VIEW_MARGIN: f64 = 0.05;

/// A layer of the cut files: what it holds, its AutoCAD colour index and lineweight.
struct LayerStyle<'a> {
    name: &'a str,
    /// AutoCAD colour index (1 red, 3 green, 5 blue, 6 magenta, 8 grey).
    colour: i16,
    /// Lineweight in 1/100 mm, one of AutoCAD's standard values.
    lineweight: i16,
}

/// The layers in table order: stock grey and thin, cuts red (outer) and magenta (inner) at
/// 0.35 mm so they stand out, texts blue and cyan at 0.18 / 0.13 mm.
fn layer_styles(spec: &OutputSpec) -> [LayerStyle<'_>; 5] {
    let l = &spec.layers;
    [
        LayerStyle {
            name: &l.sheet,
            colour: 8,
            lineweight: 25,
        },
        LayerStyle {
            name: &l.cut_top,
            colour: 1,
            lineweight: 35,
        },
        LayerStyle {
            name: &l.cut_bottom,
            colour: 6,
            lineweight: 35,
        },
        LayerStyle {
            name: &l.label,
            colour: 5,
            lineweight: 18,
        },
        LayerStyle {
            name: &l.edge,
            colour: 4,
            lineweight: 13,
        },
    ]
}

/// Fixed handles of the R2000 skeleton (hexadecimal in the file). Entities follow from
/// [`FIRST_ENTITY_HANDLE`] in drawing order.
mod handle {
    pub const ROOT_DICT: u64 = 0x1;
    pub const GROUP_DICT: u64 = 0x2;
    pub const LAYOUT_DICT: u64 = 0x3;
    pub const VPORT_TABLE: u64 = 0x4;
    pub const LTYPE_TABLE: u64 = 0x5;
    pub const LAYER_TABLE: u64 = 0x6;
    pub const STYLE_TABLE: u64 = 0x7;
    pub const VIEW_TABLE: u64 = 0x8;
    pub const UCS_TABLE: u64 = 0x9;
    pub const APPID_TABLE: u64 = 0xA;
    pub const DIMSTYLE_TABLE: u64 = 0xB;
    pub const BLOCK_RECORD_TABLE: u64 = 0xC;
    pub const VPORT_ACTIVE: u64 = 0xD;
    pub const LTYPE_BYBLOCK: u64 = 0xE;
    pub const LTYPE_BYLAYER: u64 = 0xF;
    pub const LTYPE_CONTINUOUS: u64 = 0x10;
    pub const STYLE_STANDARD: u64 = 0x11;
    pub const APPID_ACAD: u64 = 0x12;
    pub const DIMSTYLE_STANDARD: u64 = 0x13;
    pub const RECORD_MODEL: u64 = 0x14;
    pub const RECORD_PAPER: u64 = 0x15;
    pub const BLOCK_MODEL: u64 = 0x16;
    pub const ENDBLK_MODEL: u64 = 0x17;
    pub const BLOCK_PAPER: u64 = 0x18;
    pub const ENDBLK_PAPER: u64 = 0x19;
    pub const LAYOUT_MODEL: u64 = 0x1A;
    pub const LAYOUT_PAPER: u64 = 0x1B;
    /// Layer "0", then the five cut layers.
    pub const FIRST_LAYER: u64 = 0x20;
    /// The first entity.
    pub const FIRST_ENTITY_HANDLE: u64 = 0x30;
}
use handle::FIRST_ENTITY_HANDLE;

/// A real number as DXF text: the shortest form that reads back as the same f64 (so contours
/// keep full precision), always with a decimal point, never `-0`.
fn real(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    let s = format!("{x}");
    if s.contains('.') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        s + ".0"
    }
}

/// Group-code/value pairs with handle numbering.
struct Tags<'a> {
    out: &'a mut dyn Write,
    next_handle: u64,
}

impl Tags<'_> {
    fn tag(&mut self, code: u16, value: impl std::fmt::Display) -> io::Result<()> {
        write!(self.out, "{code:>3}\r\n{value}\r\n")
    }

    fn real(&mut self, code: u16, x: f64) -> io::Result<()> {
        self.tag(code, real(x))
    }

    /// x, y (and z = 0) at codes `code`, `code + 10`, `code + 20`.
    fn point(&mut self, code: u16, p: DVec2) -> io::Result<()> {
        self.real(code, p.x)?;
        self.real(code + 10, p.y)?;
        self.real(code + 20, 0.0)
    }

    fn point2(&mut self, code: u16, p: DVec2) -> io::Result<()> {
        self.real(code, p.x)?;
        self.real(code + 10, p.y)
    }

    fn handle(&mut self, code: u16, h: u64) -> io::Result<()> {
        self.tag(code, format!("{h:X}"))
    }

    fn new_handle(&mut self) -> io::Result<()> {
        let h = self.next_handle;
        self.next_handle += 1;
        self.handle(5, h)
    }

    fn section(&mut self, name: &str) -> io::Result<()> {
        self.tag(0, "SECTION")?;
        self.tag(2, name)
    }

    fn end_section(&mut self) -> io::Result<()> {
        self.tag(0, "ENDSEC")
    }
}

/// One text to draw.
struct TextItem<'a> {
    layer: &'a str,
    text: String,
    place: TextPlacement,
}

/// Everything one file draws, in drawing order.
struct Content<'a> {
    polylines: Vec<(&'a str, &'a [DVec2])>,
    texts: Vec<TextItem<'a>>,
}

fn content<'a>(sheet: &'a CutSheet, spec: &'a OutputSpec) -> Content<'a> {
    let l = &spec.layers;
    let mut polylines: Vec<(&str, &[DVec2])> = Vec::new();
    let mut texts = Vec::new();
    if let Some(stock) = &sheet.stock {
        polylines.push((&l.sheet, &stock.outline));
        polylines.extend(stock.holes.iter().map(|h| (l.sheet.as_str(), h.as_slice())));
    }
    for part in &sheet.parts {
        // The inner face first, so that viewers draw the outer cut on top of it.
        if let Some(bottom) = &part.bottom {
            polylines.push((&l.cut_bottom, bottom));
        }
        polylines.push((&l.cut_top, &part.top));
        texts.extend(part_texts(part, spec));
    }
    Content { polylines, texts }
}

fn part_texts<'a>(part: &'a CutPart, spec: &'a OutputSpec) -> Vec<TextItem<'a>> {
    let label = label_placement(part);
    let mut out = vec![TextItem {
        layer: &spec.layers.label,
        text: part.label.clone(),
        place: label,
    }];
    let notes = edge_placements(part, label.height, |e| e.text(DXF_DEGREE));
    for (e, place) in part.edges.iter().zip(notes) {
        out.push(TextItem {
            layer: &spec.layers.edge,
            text: e.text(DXF_DEGREE),
            place,
        });
    }
    out
}

/// Bounding box of every drawn point (contours and text anchors); the unit square when empty.
fn extents(c: &Content) -> (DVec2, DVec2) {
    let points = c
        .polylines
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .chain(c.texts.iter().map(|t| t.place.at));
    bounds(points).unwrap_or((DVec2::ZERO, DVec2::ONE))
}

/// Writes one cut file: `sheet` in the DXF version and with the layer names of `spec`.
pub fn write_dxf(out: &mut dyn Write, sheet: &CutSheet, spec: &OutputSpec) -> io::Result<()> {
    let c = content(sheet, spec);
    let mut t = Tags {
        out,
        next_handle: FIRST_ENTITY_HANDLE,
    };
    match spec.dxf_version {
        DxfVersion::R2000 => write_r2000(&mut t, sheet, spec, &c),
        DxfVersion::R12 => write_r12(&mut t, sheet, spec, &c),
    }
}

/// $LIMMIN/$LIMMAX: the stock when there is one, else the content.
fn limits(sheet: &CutSheet, ext: (DVec2, DVec2)) -> (DVec2, DVec2) {
    match &sheet.stock {
        Some(stock) => bounds(stock.outline.iter().copied()).unwrap_or(ext),
        None => ext,
    }
}

fn header_common(t: &mut Tags, sheet: &CutSheet, c: &Content) -> io::Result<()> {
    let ext = extents(c);
    let lim = limits(sheet, ext);
    t.tag(9, "$INSBASE")?;
    t.point(10, DVec2::ZERO)?;
    t.tag(9, "$EXTMIN")?;
    t.point(10, ext.0)?;
    t.tag(9, "$EXTMAX")?;
    t.point(10, ext.1)?;
    t.tag(9, "$LIMMIN")?;
    t.point2(10, lim.0)?;
    t.tag(9, "$LIMMAX")?;
    t.point2(10, lim.1)
}

fn write_r2000(t: &mut Tags, sheet: &CutSheet, spec: &OutputSpec, c: &Content) -> io::Result<()> {
    let entity_count = (c.polylines.len() + c.texts.len()) as u64;
    t.section("HEADER")?;
    t.tag(9, "$ACADVER")?;
    t.tag(1, "AC1015")?;
    t.tag(9, "$DWGCODEPAGE")?;
    t.tag(3, "ANSI_1252")?;
    header_common(t, sheet, c)?;
    t.tag(9, "$CLAYER")?;
    t.tag(8, "0")?;
    t.tag(9, "$TEXTSTYLE")?;
    t.tag(7, "Standard")?;
    t.tag(9, "$LUNITS")?;
    t.tag(70, 2)?;
    t.tag(9, "$LUPREC")?;
    t.tag(70, 4)?;
    t.tag(9, "$HANDSEED")?;
    t.handle(5, FIRST_ENTITY_HANDLE + entity_count)?;
    t.tag(9, "$MEASUREMENT")?;
    t.tag(70, MEASUREMENT_METRIC)?;
    t.tag(9, "$INSUNITS")?;
    t.tag(70, INSUNITS_MM)?;
    t.tag(9, "$LWDISPLAY")?;
    t.tag(290, 1)?;
    t.end_section()?;
    t.section("CLASSES")?;
    t.end_section()?;
    tables_r2000(t, spec, extents(c))?;
    blocks_r2000(t)?;
    t.section("ENTITIES")?;
    for (layer, poly) in &c.polylines {
        lwpolyline(t, layer, poly)?;
    }
    for text in &c.texts {
        text_r2000(t, text)?;
    }
    t.end_section()?;
    objects_r2000(t)?;
    t.tag(0, "EOF")
}

/// A table head with its handle and entry count.
fn table_head(t: &mut Tags, name: &str, h: u64, count: usize) -> io::Result<()> {
    t.tag(0, "TABLE")?;
    t.tag(2, name)?;
    t.handle(5, h)?;
    t.handle(330, 0)?;
    t.tag(100, "AcDbSymbolTable")?;
    t.tag(70, count)
}

/// The start of a table entry: handle, owner, subclass markers.
/// The Standard text style after its name (R2000 and R12 alike): no flags, variable height,
/// width 1, upright, last height 2.5, the `txt` font.
fn text_style_body(t: &mut Tags) -> io::Result<()> {
    t.tag(70, 0)?;
    t.real(40, 0.0)?;
    t.real(41, 1.0)?;
    t.real(50, 0.0)?;
    t.tag(71, 0)?;
    t.real(42, 2.5)?;
    t.tag(3, "txt")?;
    t.tag(4, "")?;
    Ok(())
}

fn record(t: &mut Tags, kind: &str, h: u64, table: u64, subclass: &str) -> io::Result<()> {
    t.tag(0, kind)?;
    t.handle(if kind == "DIMSTYLE" { 105 } else { 5 }, h)?;
    t.handle(330, table)?;
    t.tag(100, "AcDbSymbolTableRecord")?;
    t.tag(100, subclass)
}

fn tables_r2000(t: &mut Tags, spec: &OutputSpec, ext: (DVec2, DVec2)) -> io::Result<()> {
    use handle::*;
    t.section("TABLES")?;
    // The active viewport looks at the whole content.
    table_head(t, "VPORT", VPORT_TABLE, 1)?;
    record(
        t,
        "VPORT",
        VPORT_ACTIVE,
        VPORT_TABLE,
        "AcDbViewportTableRecord",
    )?;
    t.tag(2, "*Active")?;
    t.tag(70, 0)?;
    let size = (ext.1 - ext.0) * (1.0 + 2.0 * VIEW_MARGIN);
    let height = size.y.max(size.x / 2.0).max(1.0);
    t.point2(10, DVec2::ZERO)?;
    t.point2(11, DVec2::ONE)?;
    t.point2(12, (ext.0 + ext.1) * 0.5)?;
    t.point2(13, DVec2::ZERO)?;
    t.point2(14, DVec2::splat(10.0))?;
    t.point2(15, DVec2::splat(10.0))?;
    t.real(16, 0.0)?;
    t.real(26, 0.0)?;
    t.real(36, 1.0)?;
    t.point(17, DVec2::ZERO)?;
    t.real(40, height)?;
    t.real(41, (size.x / height).max(1e-3))?;
    t.real(42, 50.0)?;
    t.real(43, 0.0)?;
    t.real(44, 0.0)?;
    t.real(50, 0.0)?;
    t.real(51, 0.0)?;
    for (code, v) in [
        (71, 0),
        (72, 1000),
        (73, 1),
        (74, 3),
        (75, 0),
        (76, 0),
        (77, 0),
        (78, 0),
    ] {
        t.tag(code, v)?;
    }
    t.tag(0, "ENDTAB")?;

    table_head(t, "LTYPE", LTYPE_TABLE, 3)?;
    for (h, name, description) in [
        (LTYPE_BYBLOCK, "ByBlock", ""),
        (LTYPE_BYLAYER, "ByLayer", ""),
        (LTYPE_CONTINUOUS, "Continuous", "Solid line"),
    ] {
        record(t, "LTYPE", h, LTYPE_TABLE, "AcDbLinetypeTableRecord")?;
        t.tag(2, name)?;
        t.tag(70, 0)?;
        t.tag(3, description)?;
        t.tag(72, 65)?;
        t.tag(73, 0)?;
        t.real(40, 0.0)?;
    }
    t.tag(0, "ENDTAB")?;

    let styles = layer_styles(spec);
    table_head(t, "LAYER", LAYER_TABLE, 1 + styles.len())?;
    let zero = LayerStyle {
        name: "0",
        colour: 7,
        lineweight: -3, // default
    };
    for (i, layer) in std::iter::once(&zero).chain(styles.iter()).enumerate() {
        record(
            t,
            "LAYER",
            FIRST_LAYER + i as u64,
            LAYER_TABLE,
            "AcDbLayerTableRecord",
        )?;
        t.tag(2, layer.name)?;
        t.tag(70, 0)?;
        t.tag(62, layer.colour)?;
        t.tag(6, "Continuous")?;
        t.tag(370, layer.lineweight)?;
    }
    t.tag(0, "ENDTAB")?;

    table_head(t, "STYLE", STYLE_TABLE, 1)?;
    record(
        t,
        "STYLE",
        STYLE_STANDARD,
        STYLE_TABLE,
        "AcDbTextStyleTableRecord",
    )?;
    t.tag(2, "Standard")?;
    text_style_body(t)?;
    t.tag(0, "ENDTAB")?;

    table_head(t, "VIEW", VIEW_TABLE, 0)?;
    t.tag(0, "ENDTAB")?;
    table_head(t, "UCS", UCS_TABLE, 0)?;
    t.tag(0, "ENDTAB")?;

    table_head(t, "APPID", APPID_TABLE, 1)?;
    record(t, "APPID", APPID_ACAD, APPID_TABLE, "AcDbRegAppTableRecord")?;
    t.tag(2, "ACAD")?;
    t.tag(70, 0)?;
    t.tag(0, "ENDTAB")?;

    table_head(t, "DIMSTYLE", DIMSTYLE_TABLE, 1)?;
    t.tag(100, "AcDbDimStyleTable")?;
    record(
        t,
        "DIMSTYLE",
        DIMSTYLE_STANDARD,
        DIMSTYLE_TABLE,
        "AcDbDimStyleTableRecord",
    )?;
    t.tag(2, "Standard")?;
    t.tag(70, 0)?;
    t.tag(0, "ENDTAB")?;

    table_head(t, "BLOCK_RECORD", BLOCK_RECORD_TABLE, 2)?;
    for (h, name, layout) in [
        (RECORD_MODEL, "*Model_Space", LAYOUT_MODEL),
        (RECORD_PAPER, "*Paper_Space", LAYOUT_PAPER),
    ] {
        record(
            t,
            "BLOCK_RECORD",
            h,
            BLOCK_RECORD_TABLE,
            "AcDbBlockTableRecord",
        )?;
        t.tag(2, name)?;
        t.handle(340, layout)?;
    }
    t.tag(0, "ENDTAB")?;
    t.end_section()
}

fn blocks_r2000(t: &mut Tags) -> io::Result<()> {
    use handle::*;
    t.section("BLOCKS")?;
    for (begin, end, owner, name) in [
        (BLOCK_MODEL, ENDBLK_MODEL, RECORD_MODEL, "*Model_Space"),
        (BLOCK_PAPER, ENDBLK_PAPER, RECORD_PAPER, "*Paper_Space"),
    ] {
        t.tag(0, "BLOCK")?;
        t.handle(5, begin)?;
        t.handle(330, owner)?;
        t.tag(100, "AcDbEntity")?;
        t.tag(8, "0")?;
        t.tag(100, "AcDbBlockBegin")?;
        t.tag(2, name)?;
        t.tag(70, 0)?;
        t.point(10, DVec2::ZERO)?;
        t.tag(3, name)?;
        t.tag(1, "")?;
        t.tag(0, "ENDBLK")?;
        t.handle(5, end)?;
        t.handle(330, owner)?;
        t.tag(100, "AcDbEntity")?;
        t.tag(8, "0")?;
        t.tag(100, "AcDbBlockEnd")?;
    }
    t.end_section()
}

fn entity_start(t: &mut Tags, kind: &str, layer: &str) -> io::Result<()> {
    t.tag(0, kind)?;
    t.new_handle()?;
    t.handle(330, handle::RECORD_MODEL)?;
    t.tag(100, "AcDbEntity")?;
    t.tag(8, layer)
}

fn lwpolyline(t: &mut Tags, layer: &str, poly: &[DVec2]) -> io::Result<()> {
    entity_start(t, "LWPOLYLINE", layer)?;
    t.tag(100, "AcDbPolyline")?;
    t.tag(90, poly.len())?;
    t.tag(70, 1)?; // closed
    for &p in poly {
        t.point2(10, p)?;
    }
    Ok(())
}

fn text_r2000(t: &mut Tags, text: &TextItem) -> io::Result<()> {
    entity_start(t, "TEXT", text.layer)?;
    t.tag(100, "AcDbText")?;
    text_body(t, text)?;
    t.tag(100, "AcDbText")?;
    t.tag(73, 2) // vertically centred
}

/// Insertion and alignment point (both the centre), height, text, rotation, centred.
fn text_body(t: &mut Tags, text: &TextItem) -> io::Result<()> {
    let p = &text.place;
    t.point(10, p.at)?;
    t.real(40, p.height)?;
    t.tag(1, &text.text)?;
    if p.angle_deg != 0.0 {
        t.real(50, p.angle_deg)?;
    }
    t.tag(72, 1)?; // horizontally centred
    t.point(11, p.at)
}

fn layout_object(t: &mut Tags, h: u64, name: &str, tab: i32, record: u64) -> io::Result<()> {
    t.tag(0, "LAYOUT")?;
    t.handle(5, h)?;
    t.handle(330, handle::LAYOUT_DICT)?;
    t.tag(100, "AcDbPlotSettings")?;
    t.tag(1, "")?;
    t.tag(4, "A3")?;
    t.tag(6, "")?;
    for (code, v) in [
        (40, 7.5),
        (41, 20.0),
        (42, 7.5),
        (43, 20.0),
        (44, 420.0),
        (45, 297.0),
    ] {
        t.real(code, v)?;
    }
    for code in [46, 47, 48, 49, 140, 141] {
        t.real(code, 0.0)?;
    }
    t.real(142, 1.0)?;
    t.real(143, 1.0)?;
    t.tag(70, if tab == 0 { 1024 } else { 0 })?;
    t.tag(72, 1)?;
    t.tag(73, 0)?;
    t.tag(74, 5)?;
    t.tag(7, "")?;
    t.tag(75, 16)?;
    t.tag(76, 0)?;
    t.tag(77, 2)?;
    t.tag(78, 300)?;
    t.real(147, 1.0)?;
    t.real(148, 0.0)?;
    t.real(149, 0.0)?;
    t.tag(100, "AcDbLayout")?;
    t.tag(1, name)?;
    t.tag(70, 1)?;
    t.tag(71, tab)?;
    t.point2(10, DVec2::ZERO)?;
    t.point2(11, DVec2::new(420.0, 297.0))?;
    t.point(12, DVec2::ZERO)?;
    for (code, v) in [
        (14, 1e20),
        (24, 1e20),
        (34, 1e20),
        (15, -1e20),
        (25, -1e20),
        (35, -1e20),
    ] {
        t.real(code, v)?;
    }
    t.real(146, 0.0)?;
    t.point(13, DVec2::ZERO)?;
    t.point(16, DVec2::X)?;
    t.point(17, DVec2::Y)?;
    t.tag(76, 1)?;
    t.handle(330, record)
}

fn dictionary(t: &mut Tags, h: u64, owner: u64, entries: &[(&str, u64)]) -> io::Result<()> {
    t.tag(0, "DICTIONARY")?;
    t.handle(5, h)?;
    t.handle(330, owner)?;
    t.tag(100, "AcDbDictionary")?;
    t.tag(281, 1)?;
    for (name, target) in entries {
        t.tag(3, name)?;
        t.handle(350, *target)?;
    }
    Ok(())
}

fn objects_r2000(t: &mut Tags) -> io::Result<()> {
    use handle::*;
    t.section("OBJECTS")?;
    dictionary(
        t,
        ROOT_DICT,
        0,
        &[("ACAD_GROUP", GROUP_DICT), ("ACAD_LAYOUT", LAYOUT_DICT)],
    )?;
    dictionary(t, GROUP_DICT, ROOT_DICT, &[])?;
    dictionary(
        t,
        LAYOUT_DICT,
        ROOT_DICT,
        &[("Layout1", LAYOUT_PAPER), ("Model", LAYOUT_MODEL)],
    )?;
    layout_object(t, LAYOUT_MODEL, "Model", 0, RECORD_MODEL)?;
    layout_object(t, LAYOUT_PAPER, "Layout1", 1, RECORD_PAPER)?;
    t.end_section()
}

/// R12: no handles, no classes or objects, POLYLINE/VERTEX/SEQEND contours, no lineweights.
fn write_r12(t: &mut Tags, sheet: &CutSheet, spec: &OutputSpec, c: &Content) -> io::Result<()> {
    t.section("HEADER")?;
    t.tag(9, "$ACADVER")?;
    t.tag(1, "AC1009")?;
    header_common(t, sheet, c)?;
    t.tag(9, "$CLAYER")?;
    t.tag(8, "0")?;
    t.end_section()?;
    t.section("TABLES")?;
    t.tag(0, "TABLE")?;
    t.tag(2, "LTYPE")?;
    t.tag(70, 1)?;
    t.tag(0, "LTYPE")?;
    t.tag(2, "CONTINUOUS")?;
    t.tag(70, 0)?;
    t.tag(3, "Solid line")?;
    t.tag(72, 65)?;
    t.tag(73, 0)?;
    t.real(40, 0.0)?;
    t.tag(0, "ENDTAB")?;
    let styles = layer_styles(spec);
    t.tag(0, "TABLE")?;
    t.tag(2, "LAYER")?;
    t.tag(70, 1 + styles.len())?;
    let zero = LayerStyle {
        name: "0",
        colour: 7,
        lineweight: 0,
    };
    for layer in std::iter::once(&zero).chain(styles.iter()) {
        t.tag(0, "LAYER")?;
        t.tag(2, layer.name)?;
        t.tag(70, 0)?;
        t.tag(62, layer.colour)?;
        t.tag(6, "CONTINUOUS")?;
    }
    t.tag(0, "ENDTAB")?;
    t.tag(0, "TABLE")?;
    t.tag(2, "STYLE")?;
    t.tag(70, 1)?;
    t.tag(0, "STYLE")?;
    t.tag(2, "STANDARD")?;
    text_style_body(t)?;
    t.tag(0, "ENDTAB")?;
    t.end_section()?;
    t.section("BLOCKS")?;
    t.end_section()?;
    t.section("ENTITIES")?;
    for (layer, poly) in &c.polylines {
        t.tag(0, "POLYLINE")?;
        t.tag(8, layer)?;
        t.tag(66, 1)?;
        t.point(10, DVec2::ZERO)?;
        t.tag(70, 1)?; // closed
        for &p in poly.iter() {
            t.tag(0, "VERTEX")?;
            t.tag(8, layer)?;
            t.point(10, p)?;
        }
        t.tag(0, "SEQEND")?;
        t.tag(8, layer)?;
    }
    for text in &c.texts {
        t.tag(0, "TEXT")?;
        t.tag(8, text.layer)?;
        text_body(t, text)?;
        t.tag(73, 2)?;
    }
    t.end_section()?;
    t.tag(0, "EOF")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_keep_full_precision_and_a_decimal_point() {
        assert_eq!(real(100.0), "100.0");
        assert_eq!(real(-0.0), "0.0");
        assert_eq!(real(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(real(1e-7), "0.0000001");
        let x = 1_234.567_890_123_456_7_f64;
        assert_eq!(real(x).parse::<f64>().ok(), Some(x));
    }
}
