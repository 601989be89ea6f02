//! What the writers take from the job: the `[output]` schema (DXF version and layer names, the
//! laser SVG face, the BOM rounding, the PDF title block). serde reads the job file straight into
//! these types; `job` validates them.

use serde::{Deserialize, Serialize};

/// DXF flavour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum DxfVersion {
    /// AutoCAD R2000 (AC1015) with LWPOLYLINE contours (the default).
    #[default]
    R2000,
    /// AutoCAD R12 (AC1009) with POLYLINE contours, for old CAM software.
    R12,
}

/// Which contour the laser SVG cuts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SvgFace {
    /// The outer face (the default; for square joints both faces are the same).
    #[default]
    Outer,
    /// The inner face.
    Inner,
    /// The footprint: the union of both faces (what must be cut from the blank).
    Footprint,
}

/// `[output.layers]`: DXF layer names, so a shop can match its CAM's conventions.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LayerNames {
    /// Stock outline.
    pub sheet: String,
    /// Outer-face contour.
    pub cut_top: String,
    /// Inner-face contour (5-axis bevel cutting).
    pub cut_bottom: String,
    /// Panel label text.
    pub label: String,
    /// Per-edge bevel angle and neighbour label.
    pub edge: String,
}

impl Default for LayerNames {
    fn default() -> Self {
        LayerNames {
            sheet: "SHEET".into(),
            cut_top: "CUT_TOP".into(),
            cut_bottom: "CUT_BOTTOM".into(),
            label: "LABEL".into(),
            edge: "EDGE".into(),
        }
    }
}

/// Page size of `assembly.pdf` (landscape).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum PageSize {
    /// 420 × 297 mm (the default: a site drawing).
    #[default]
    A3,
    /// 297 × 210 mm.
    A4,
}

impl PageSize {
    /// Width and height in mm, landscape.
    pub fn landscape_mm(self) -> (f64, f64) {
        match self {
            PageSize::A3 => (420.0, 297.0),
            PageSize::A4 => (297.0, 210.0),
        }
    }
}

/// `[output.pdf]`: the title block of `assembly.pdf`. Every key left out takes its default from
/// `templates/sheet.toml`; the project defaults to the job's `[job] name`. Date and revision are
/// written as given (never the clock), so the same job gives the same PDF.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PdfSpec {
    /// Project name (default: `[job] name`).
    pub project: Option<String>,
    /// Client.
    pub client: Option<String>,
    /// Who drew it.
    pub drawn_by: Option<String>,
    /// Date as it should be printed, e.g. `2025-03-14`.
    pub date: Option<String>,
    /// Revision, e.g. `A`.
    pub revision: Option<String>,
    /// Page size.
    pub page: Option<PageSize>,
}

/// Default `gross_area_step_mm`: CLT is priced by the enclosing rectangle rounded up to 50 mm.
pub const DEFAULT_GROSS_AREA_STEP_MM: f64 = 50.0;

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// DXF version of the cut files.
    pub dxf_version: DxfVersion,
    /// Also write `cut/panels/P-0001.dxf` …, each part in its own frame.
    pub panel_dxf: bool,
    /// Which face the laser SVG's red cut lines follow.
    pub svg_face: SvgFace,
    /// DXF layer names.
    pub layers: LayerNames,
    /// BOM gross area: each panel's minimum-area rectangle rounded up to this step, mm.
    pub gross_area_step_mm: f64,
    /// `[output.pdf]`: the assembly sheets' title block.
    #[serde(default)]
    pub pdf: PdfSpec,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            dxf_version: DxfVersion::default(),
            panel_dxf: false,
            svg_face: SvgFace::default(),
            layers: LayerNames::default(),
            gross_area_step_mm: DEFAULT_GROSS_AREA_STEP_MM,
            pdf: PdfSpec::default(),
        }
    }
}
