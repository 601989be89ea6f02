//! `[output]`: how the cut files and the bill of materials are written — DXF version and layer
//! names a shop's CAM expects, per-panel DXFs, which face the laser SVG cuts, and the BOM's
//! gross-area rounding. All lengths mm.

use super::Invalid;
pub use crate::export::pdf::{pdf_printable, win_ansi};
pub use crate::export::{
    DxfVersion, LayerNames, OutputSpec, PageSize, PdfSpec, SvgFace, DEFAULT_GROSS_AREA_STEP_MM,
};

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
