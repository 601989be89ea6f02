//! `[output]`: how the cut files and the bill of materials are written — DXF version and layer
//! names a shop's CAM expects, per-panel DXFs, which face the laser SVG cuts, and the BOM's
//! gross-area rounding. All lengths mm.

use super::Invalid;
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

impl PdfSpec {
    /// The texts by key (`project` is `project_default` when not given).
    fn texts<'a>(&'a self, project_default: &'a str) -> [(&'static str, &'a str); 5] {
        let or = |t: &'a Option<String>| t.as_deref().unwrap_or("");
        [
            (
                "project",
                self.project.as_deref().unwrap_or(project_default),
            ),
            ("client", or(&self.client)),
            ("drawn_by", or(&self.drawn_by)),
            ("date", or(&self.date)),
            ("revision", or(&self.revision)),
        ]
    }

    /// Validates the texts: a control character (a tab, a line break) has no place in a title
    /// block.
    pub fn validate(&self) -> Result<(), Invalid> {
        for (key, text) in self.texts("") {
            if text.chars().any(char::is_control) {
                return Err(Invalid::new(
                    format!("output.pdf.{key}"),
                    format!("{text:?}"),
                    "a title block line has no control characters (tabs, line breaks)",
                ));
            }
        }
        Ok(())
    }

    /// Each text's first character the PDF's Helvetica cannot show (it is drawn `?`), by key,
    /// as `(key, character)`; `project_default` is the job's name.
    pub fn unprintable(&self, project_default: &str) -> Vec<(String, char)> {
        self.texts(project_default)
            .into_iter()
            .filter_map(|(key, text)| {
                let c = text.chars().find(|&c| !pdf_printable(c))?;
                Some((format!("output.pdf.{key}"), c))
            })
            .collect()
    }
}

/// The characters of Windows-1252 between 0x80 and 0x9F, by byte: the builtin fonts'
/// WinAnsiEncoding puts typographic punctuation there (`–`, `—`, `…`, `„`, `€`); `None` where
/// the code is unused.
const WIN_ANSI_HIGH: [Option<char>; 32] = [
    Some('€'),
    None,
    Some('‚'),
    Some('ƒ'),
    Some('„'),
    Some('…'),
    Some('†'),
    Some('‡'),
    Some('ˆ'),
    Some('‰'),
    Some('Š'),
    Some('‹'),
    Some('Œ'),
    None,
    Some('Ž'),
    None,
    None,
    Some('‘'),
    Some('’'),
    Some('“'),
    Some('”'),
    Some('•'),
    Some('–'),
    Some('—'),
    Some('˜'),
    Some('™'),
    Some('š'),
    Some('›'),
    Some('œ'),
    None,
    Some('ž'),
    Some('Ÿ'),
];

/// The byte of `c` in WinAnsiEncoding (the builtin Helvetica's), if it has one: printable
/// ASCII, Latin-1, and the typographic characters of Windows-1252.
pub fn win_ansi(c: char) -> Option<u8> {
    match c as u32 {
        code @ (0x20..=0x7E | 0xA0..=0xFF) => u8::try_from(code).ok(),
        _ => WIN_ANSI_HIGH
            .iter()
            .position(|&w| w == Some(c))
            .and_then(|i| u8::try_from(0x80 + i).ok()),
    }
}

/// Whether the builtin Helvetica (WinAnsi encoding) can show `c`.
pub fn pdf_printable(c: char) -> bool {
    win_ansi(c).is_some()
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

impl OutputSpec {
    /// Validates the section.
    pub fn validate(&self) -> Result<(), Invalid> {
        let s = self.gross_area_step_mm;
        if !(s > 0.0 && s.is_finite()) {
            return Err(Invalid::new(
                "output.gross_area_step_mm",
                s,
                "must be a positive length (50 mm is usual)",
            ));
        }
        self.pdf.validate()?;
        let l = &self.layers;
        let names = [
            ("sheet", &l.sheet),
            ("cut_top", &l.cut_top),
            ("cut_bottom", &l.cut_bottom),
            ("label", &l.label),
            ("edge", &l.edge),
        ];
        for (i, (key, name)) in names.iter().enumerate() {
            if !valid_layer_name(name) {
                return Err(Invalid::new(
                    format!("output.layers.{key}"),
                    format!("{name:?}"),
                    "a DXF layer name: 1–255 characters, none of <>/\\\":;?*|=`",
                ));
            }
            if names[..i]
                .iter()
                .any(|(_, other)| other.eq_ignore_ascii_case(name))
            {
                return Err(Invalid::new(
                    format!("output.layers.{key}"),
                    format!("{name:?}"),
                    "two layers with the same name (DXF layer names ignore case)",
                ));
            }
        }
        Ok(())
    }
}

fn valid_layer_name(name: &str) -> bool {
    !name.is_empty()
        && name.chars().count() <= 255
        && !name
            .chars()
            .any(|c| "<>/\\\":;?*|=`".contains(c) || c.is_control())
        && name.trim() == name
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> OutputSpec {
        toml::from_str(text).expect("parses")
    }

    #[test]
    fn defaults_are_the_contract_layer_names() {
        let s = spec("");
        assert_eq!(s.layers.cut_top, "CUT_TOP");
        assert_eq!(s.dxf_version, DxfVersion::R2000);
        assert!(s.validate().is_ok());
    }

    #[test]
    fn shop_layer_names_are_checked() {
        let s = spec("[layers]\ncut_top = \"FRAESEN_OBEN\"\n");
        assert!(s.validate().is_ok());
        let e = spec("[layers]\nlabel = \"A/B\"\n").validate().unwrap_err();
        assert_eq!(e.key, "output.layers.label");
        let e = spec("[layers]\nedge = \"cut_top\"\n")
            .validate()
            .unwrap_err();
        assert!(e.why.contains("same name"), "{e}");
        let e = spec("gross_area_step_mm = 0.0").validate().unwrap_err();
        assert_eq!(e.key, "output.gross_area_step_mm");
    }

    #[test]
    fn pdf_title_block_keys_are_checked() {
        let s = spec("[pdf]\nclient = \"Stadt Zürich\"\npage = \"A4\"\n");
        assert_eq!(s.pdf.page, Some(PageSize::A4));
        assert!(s.validate().is_ok());
        // A letter the font lacks is drawn `?` (a warning names it); a line break is refused.
        let greek = spec("[pdf]\nproject = \"Ωmega – Halle\"\n");
        assert!(greek.validate().is_ok());
        assert_eq!(
            greek.pdf.unprintable("job"),
            vec![("output.pdf.project".to_string(), 'Ω')]
        );
        assert!(spec("[pdf]\nclient = \"A – B\"\n")
            .pdf
            .unprintable("job")
            .is_empty());
        let e = spec("[pdf]\nclient = \"A\\nB\"\n").validate().unwrap_err();
        assert_eq!(e.key, "output.pdf.client");
        assert!(toml::from_str::<OutputSpec>("[pdf]\npage = \"A5\"\n").is_err());
    }
}
