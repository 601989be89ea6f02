//! `[nest]`: the stock sheets, spacing, edge margin, allowed rotations and the search budget of
//! the nesting stage. All lengths are mm. [`NestSpec::resolve`] validates and returns a
//! [`Nesting`], the plain data [`crate::nest::nest_plates`] consumes.

use super::{limits, Fabrication, Invalid};
pub use crate::nest::{
    Nesting, Rotation, Sheet, DEFAULT_ITERATION_PARTS, DEFAULT_MAX_ITERATIONS,
    DEFAULT_MIN_ITERATIONS,
};
use serde::{Deserialize, Serialize};

/// Default `spacing_mm`: an 8 mm CNC router bit plus 2 mm margin between parts.
pub const DEFAULT_SPACING_MM: f64 = 10.0;
/// Default `edge_margin_mm`: the sawn edge of a CLT master panel is not square to the mm.
pub const DEFAULT_EDGE_MARGIN_MM: f64 = 10.0;
/// Default `time_limit_s`: a safety cap; the default result is set by the iteration budget,
/// which finishes well inside it (a 1,000-panel CLT job in well under a minute on two cores).
pub const DEFAULT_TIME_LIMIT_S: f64 = 300.0;
/// Default `random_seed`.
pub const DEFAULT_RANDOM_SEED: u64 = 1;

/// One stock sheet size as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheetSpec {
    /// Name used in cut files and the bill of materials, e.g. `"master 2950x16000"`.
    pub name: String,
    /// Width, mm (the sheet's short side; the y axis of sheet coordinates).
    pub width_mm: f64,
    /// Length, mm (the CLT top layer's grain; the x axis of sheet coordinates).
    pub length_mm: f64,
    /// How many are in stock; omitted means as many as needed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
}

/// A named rotation rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotationName {
    /// Any angle (the search samples [`crate::nest::FREE_ROTATION_STEPS`] angles per turn plus
    /// each part's minimum-area-rectangle alignments).
    Free,
    /// The panel's grain (frame x axis) along the sheet's length: 0° or 180°.
    Grain,
}

/// `rotation = { steps = 90 }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationSteps {
    /// Angle step, degrees; must divide 360.
    pub steps: f64,
}

/// `rotation = "free" | "grain" | { steps = 90 }` as written.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum RotationSpec {
    /// `"free"` or `"grain"`.
    Named(RotationName),
    /// `{ steps = N }`.
    Steps(RotationSteps),
}

impl Default for RotationSpec {
    fn default() -> Self {
        RotationSpec::Named(RotationName::Grain)
    }
}

/// `[nest]` as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NestSpec {
    /// Stock sheet sizes (at least one).
    pub sheets: Vec<SheetSpec>,
    /// Smallest distance between two parts, mm (tool diameter or kerf plus margin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing_mm: Option<f64>,
    /// Smallest distance from a part to the sheet's edge, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_margin_mm: Option<f64>,
    /// Allowed rotations.
    #[serde(default)]
    pub rotation: RotationSpec,
    /// Also allow mirrored parts (needs a symmetric layup).
    #[serde(default)]
    pub mirror: bool,
    /// Wall-clock cap on the improvement phase, seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit_s: Option<f64>,
    /// Seed of the search's random choices.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub random_seed: Option<u64>,
    /// Iterations of the improvement phase (the deterministic budget).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<usize>,
}

/// Tolerance for "the step divides 360": steps are written to a few decimals in degrees.
const STEP_DIVIDES_TOL: f64 = 1e-9;

fn length(key: &str, x: f64, positive: bool) -> Result<f64, Invalid> {
    let ok = x.is_finite() && if positive { x > 0.0 } else { x >= 0.0 };
    if ok {
        Ok(x)
    } else {
        let why = if positive {
            "must be a positive length in mm"
        } else {
            "must be a length ≥ 0 in mm"
        };
        Err(Invalid::new(format!("nest.{key}"), x, why))
    }
}

impl NestSpec {
    /// Validates `[nest]`; `fabricate` tells whether the layup allows mirrored parts.
    pub fn resolve(&self, fabricate: Option<&Fabrication>) -> Result<Nesting, Invalid> {
        if self.sheets.is_empty() {
            return Err(Invalid::new(
                "nest.sheets",
                "[]",
                "give at least one sheet: sheets = [{ name = \"A\", width_mm = 2950, \
                 length_mm = 16000 }]",
            ));
        }
        let spacing_mm = length(
            "spacing_mm",
            self.spacing_mm.unwrap_or(DEFAULT_SPACING_MM),
            false,
        )?;
        let edge_margin_mm = length(
            "edge_margin_mm",
            self.edge_margin_mm.unwrap_or(DEFAULT_EDGE_MARGIN_MM),
            false,
        )?;
        let mut sheets = Vec::with_capacity(self.sheets.len());
        for (i, s) in self.sheets.iter().enumerate() {
            let key = format!("sheets[{i}]");
            if s.name.trim().is_empty() {
                return Err(Invalid::new(
                    format!("nest.{key}.name"),
                    format!("{:?}", s.name),
                    "must be a non-empty name",
                ));
            }
            if self.sheets[..i].iter().any(|o| o.name == s.name) {
                return Err(Invalid::new(
                    format!("nest.{key}.name"),
                    format!("{:?}", s.name),
                    "another sheet has this name; names must be unique",
                ));
            }
            let side = |name: &str, x: f64| {
                let k = format!("{key}.{name}");
                length(&k, x, true)?;
                limits::at_most(&format!("nest.{k}"), x, x, limits::MAX_SHEET_MM)
            };
            let width_mm = side("width_mm", s.width_mm)?;
            let length_mm = side("length_mm", s.length_mm)?;
            if 2.0 * edge_margin_mm >= width_mm.min(length_mm) {
                return Err(Invalid::new(
                    "nest.edge_margin_mm",
                    edge_margin_mm,
                    format!(
                        "twice the margin leaves nothing of sheet {:?} ({width_mm} × {length_mm} mm)",
                        s.name
                    ),
                ));
            }
            if spacing_mm >= width_mm.min(length_mm) {
                return Err(Invalid::new(
                    "nest.spacing_mm",
                    spacing_mm,
                    format!(
                        "is not less than the short side of sheet {:?} ({width_mm} × \
                         {length_mm} mm): no two parts could share it",
                        s.name
                    ),
                ));
            }
            if s.count == Some(0) {
                return Err(Invalid::new(
                    format!("nest.{key}.count"),
                    0,
                    "must be at least 1 (or omitted for unlimited stock)",
                ));
            }
            sheets.push(Sheet {
                name: s.name.clone(),
                width_mm,
                length_mm,
                count: s.count,
            });
        }
        let rotation = match self.rotation {
            RotationSpec::Named(RotationName::Free) => Rotation::Free,
            RotationSpec::Named(RotationName::Grain) => Rotation::Grain,
            RotationSpec::Steps(RotationSteps { steps }) => {
                let n = (360.0 / steps).round();
                if !(steps > 0.0 && steps <= 360.0 && (n * steps - 360.0).abs() <= STEP_DIVIDES_TOL)
                {
                    return Err(Invalid::new(
                        "nest.rotation.steps",
                        steps,
                        "must divide 360 (e.g. 90, 45, 30)",
                    ));
                }
                Rotation::Steps(steps)
            }
        };
        if self.mirror {
            if let Some(f) = fabricate {
                if !f.material.symmetric {
                    return Err(Invalid::new(
                        "nest.mirror",
                        true,
                        format!(
                            "the layup of material {:?} is not symmetric, so a mirrored part \
                             would put the wrong layer outside; set mirror = false",
                            f.material_name
                        ),
                    ));
                }
            }
        }
        let time_limit_s = self.time_limit_s.unwrap_or(DEFAULT_TIME_LIMIT_S);
        if !(time_limit_s > 0.0 && time_limit_s.is_finite()) {
            return Err(Invalid::new(
                "nest.time_limit_s",
                time_limit_s,
                "must be a positive number of seconds",
            ));
        }
        Ok(Nesting {
            sheets,
            spacing_mm,
            edge_margin_mm,
            rotation,
            mirror: self.mirror,
            time_limit_s,
            random_seed: self.random_seed.unwrap_or(DEFAULT_RANDOM_SEED),
            max_iterations: self.max_iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolve(text: &str) -> Result<Nesting, Invalid> {
        let spec: NestSpec = toml::from_str(text).expect("parses");
        spec.resolve(None)
    }

    const ONE: &str = "sheets = [{ name = \"A\", width_mm = 400, length_mm = 600 }]\n";

    #[test]
    fn defaults_resolve() {
        let n = resolve(ONE).unwrap();
        assert_eq!(n.rotation, Rotation::Grain);
        assert_eq!(n.spacing_mm, DEFAULT_SPACING_MM);
        assert_eq!(n.sheets[0].count, None);
        assert_eq!(n.max_iterations, None);
        assert_eq!(n.iterations_for(10), DEFAULT_MAX_ITERATIONS);
        assert_eq!(n.iterations_for(384), DEFAULT_ITERATION_PARTS / 384);
        assert_eq!(n.iterations_for(100_000), DEFAULT_MIN_ITERATIONS);
    }

    #[test]
    fn rotation_forms_parse() {
        let free = resolve(&format!("{ONE}rotation = \"free\"")).unwrap();
        assert_eq!(free.rotation, Rotation::Free);
        let steps = resolve(&format!("{ONE}rotation = {{ steps = 90 }}")).unwrap();
        assert_eq!(steps.rotation, Rotation::Steps(90.0));
        let bad = resolve(&format!("{ONE}rotation = {{ steps = 70 }}")).unwrap_err();
        assert_eq!(bad.key, "nest.rotation.steps");
        assert!(toml::from_str::<NestSpec>(&format!("{ONE}rotation = \"sideways\"")).is_err());
    }

    #[test]
    fn bad_values_name_their_key() {
        let e = resolve(
            "sheets = [{ name = \"A\", width_mm = 400, length_mm = 600 }, \
             { name = \"B\", width_mm = -3, length_mm = 600 }]",
        )
        .unwrap_err();
        assert_eq!(e.key, "nest.sheets[1].width_mm");
        assert_eq!(e.value, "-3");
        let e = resolve(&format!("{ONE}spacing_mm = -1")).unwrap_err();
        assert_eq!(e.key, "nest.spacing_mm");
        let e = resolve(&format!("{ONE}edge_margin_mm = 200")).unwrap_err();
        assert_eq!(e.key, "nest.edge_margin_mm");
        let e = resolve(&format!("{ONE}time_limit_s = 0")).unwrap_err();
        assert_eq!(e.key, "nest.time_limit_s");
        let e = resolve("sheets = []").unwrap_err();
        assert_eq!(e.key, "nest.sheets");
        let e = resolve("sheets = [{ name = \"A\", width_mm = 400, length_mm = 600, count = 0 }]")
            .unwrap_err();
        assert_eq!(e.key, "nest.sheets[0].count");
        let e = resolve(
            "sheets = [{ name = \"A\", width_mm = 400, length_mm = 600 }, \
             { name = \"A\", width_mm = 400, length_mm = 600 }]",
        )
        .unwrap_err();
        assert_eq!(e.key, "nest.sheets[1].name");
        assert!(toml::from_str::<NestSpec>(&format!("{ONE}spacing = 3")).is_err());
    }
}
