//! `[fabricate]`: plate thickness and material, the reference face, joints, grain, scale and the
//! machine limits the plates are checked against. Material presets come from
//! `templates/materials.toml` (embedded) plus the job's own `[fabricate.materials.<name>]`.

use super::{limits, Invalid};
pub use crate::fabricate::{Fabrication, Grain, Joint, Material, Reference};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The embedded material presets.
pub const MATERIALS_TOML: &str = include_str!("../../templates/materials.toml");

/// Default `max_bevel_deg`: a 5-axis CLT joinery machine's saw tilts to about 60°; 45° keeps a
/// margin and is where a laminate edge starts to splinter.
pub const DEFAULT_MAX_BEVEL_DEG: f64 = 45.0;
/// Default `min_edge_mm`: shorter edges cannot be matched by hand on site or cut cleanly.
pub const DEFAULT_MIN_EDGE_MM: f64 = 10.0;
/// Default `min_angle_deg`: sharper corners break off in CLT and burn on a laser.
pub const DEFAULT_MIN_ANGLE_DEG: f64 = 15.0;
/// Default `max_gap_mm`: the widest opening (or overlap) a square joint may leave at the inner
/// face before it is worth a warning; a glue line or a sealant bead still fills a millimetre.
pub const DEFAULT_MAX_GAP_MM: f64 = 1.0;
/// Density used when no material is named: spruce CLT.
pub const DEFAULT_DENSITY_KG_M3: f64 = 470.0;

/// `[fabricate]` as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FabricateSpec {
    /// A material preset name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// The job's own presets.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub materials: BTreeMap<String, Material>,
    /// Thickness, mm (required without `material`; must agree with it otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_mm: Option<f64>,
    /// Density without `material`, kg/m³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// Where the tangent planes sit.
    #[serde(default)]
    pub reference: Reference,
    /// Mitre or square edges.
    #[serde(default)]
    pub joint: Joint,
    /// Grain rule of the unrolled frames.
    #[serde(default)]
    pub grain: Grain,
    /// Global direction for `grain = "direction"` (job axes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grain_direction: Option<[f64; 3]>,
    /// Largest allowed bevel, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_bevel_deg: Option<f64>,
    /// Shortest allowed edge, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_edge_mm: Option<f64>,
    /// Smallest allowed inner corner angle, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_angle_deg: Option<f64>,
    /// Square joints: the widest gap or overlap allowed at the inner face, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_gap_mm: Option<f64>,
    /// Model scale: the shell's geometry is multiplied by this before the plates are made (a
    /// 1:20 model has 0.05); the thickness stays the real board's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
}

/// Parses the embedded presets.
pub fn presets() -> Result<BTreeMap<String, Material>, Invalid> {
    toml::from_str(MATERIALS_TOML)
        .map_err(|e| Invalid::new("templates/materials.toml", "…", e.message().to_string()))
}

fn positive(key: &str, x: f64, why: &str) -> Result<f64, Invalid> {
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(Invalid::new(format!("fabricate.{key}"), x, why))
    }
}

fn length(key: &str, x: f64) -> Result<f64, Invalid> {
    if x >= 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(Invalid::new(
            format!("fabricate.{key}"),
            x,
            "must be a length ≥ 0",
        ))
    }
}

fn within(key: &str, x: f64, lo: f64, hi: f64) -> Result<f64, Invalid> {
    if x >= lo && x <= hi {
        Ok(x)
    } else {
        Err(Invalid::new(
            format!("fabricate.{key}"),
            x,
            format!("must be between {lo} and {hi}"),
        ))
    }
}

/// A positive thickness, at most [`limits::MAX_THICKNESS_MM`].
fn thickness(key: &str, x: f64) -> Result<f64, Invalid> {
    positive(key, x, "must be a positive thickness")?;
    limits::at_most(&format!("fabricate.{key}"), x, x, limits::MAX_THICKNESS_MM)
}

fn check_material(key: &str, m: &Material) -> Result<(), Invalid> {
    thickness(&format!("{key}.thickness_mm"), m.thickness_mm)?;
    positive(
        &format!("{key}.density_kg_m3"),
        m.density_kg_m3,
        "must be a positive density",
    )?;
    within(
        &format!("{key}.density_kg_m3"),
        m.density_kg_m3,
        0.0,
        limits::MAX_DENSITY_KG_M3,
    )?;
    if !m.layers_mm.is_empty() {
        for (i, &l) in m.layers_mm.iter().enumerate() {
            positive(
                &format!("{key}.layers_mm[{i}]"),
                l,
                "layers must be positive",
            )?;
        }
        let sum: f64 = m.layers_mm.iter().sum();
        // Layups are written to 0.1 mm; allow rounding of each layer.
        if (sum - m.thickness_mm).abs() > 1e-6 * m.thickness_mm.max(1.0) {
            return Err(Invalid::new(
                format!("fabricate.{key}.layers_mm"),
                format!("{:?}", m.layers_mm),
                format!(
                    "layers sum to {sum} mm, not thickness_mm = {}",
                    m.thickness_mm
                ),
            ));
        }
    }
    Ok(())
}

impl FabricateSpec {
    /// Validates and resolves the material.
    pub fn resolve(&self) -> Result<Fabrication, Invalid> {
        for (name, m) in &self.materials {
            check_material(&format!("materials.{name}"), m)?;
        }
        let (material_name, material) = self.material()?;
        let grain_direction = self.grain_direction()?;
        let [lo, hi] = limits::SCALE_RANGE;
        let scale = within("scale", self.scale.unwrap_or(1.0), lo, hi)?;
        let max_bevel_deg = within(
            "max_bevel_deg",
            self.max_bevel_deg.unwrap_or(DEFAULT_MAX_BEVEL_DEG),
            0.0,
            90.0,
        )?;
        let min_angle_deg = within(
            "min_angle_deg",
            self.min_angle_deg.unwrap_or(DEFAULT_MIN_ANGLE_DEG),
            0.0,
            180.0,
        )?;
        let min_edge_mm = length(
            "min_edge_mm",
            self.min_edge_mm.unwrap_or(DEFAULT_MIN_EDGE_MM),
        )?;
        let max_gap_mm = length("max_gap_mm", self.max_gap_mm.unwrap_or(DEFAULT_MAX_GAP_MM))?;
        Ok(Fabrication {
            material_name,
            material,
            reference: self.reference,
            joint: self.joint,
            grain: self.grain,
            grain_direction,
            max_bevel_deg,
            min_edge_mm,
            min_angle_deg,
            max_gap_mm,
            scale,
        })
    }

    fn material(&self) -> Result<(String, Material), Invalid> {
        let Some(name) = &self.material else {
            let t = self.thickness_mm.ok_or_else(|| {
                Invalid::new(
                    "fabricate.thickness_mm",
                    "(missing)",
                    "give thickness_mm or a material preset (e.g. material = \"clt-5\")",
                )
            })?;
            let m = Material {
                description: format!("board, {t} mm"),
                thickness_mm: thickness("thickness_mm", t)?,
                layers_mm: Vec::new(),
                density_kg_m3: positive(
                    "density_kg_m3",
                    self.density_kg_m3.unwrap_or(DEFAULT_DENSITY_KG_M3),
                    "must be a positive density",
                )?,
                symmetric: true,
            };
            return Ok(("custom".to_string(), m));
        };
        if self.density_kg_m3.is_some() {
            return Err(Invalid::new(
                "fabricate.density_kg_m3",
                "…",
                format!("the material {name:?} sets the density; remove density_kg_m3"),
            ));
        }
        let mut all = presets()?;
        all.extend(self.materials.clone());
        let m = all.get(name).cloned().ok_or_else(|| {
            let names: Vec<&str> = all.keys().map(String::as_str).collect();
            Invalid::new(
                "fabricate.material",
                format!("{name:?}"),
                format!("no such material (presets: {})", names.join(", ")),
            )
        })?;
        if let Some(t) = self.thickness_mm {
            if t != m.thickness_mm {
                return Err(Invalid::new(
                    "fabricate.thickness_mm",
                    t,
                    format!(
                        "the material {name:?} is {} mm thick; remove thickness_mm or \
                         add a preset under [fabricate.materials]",
                        m.thickness_mm
                    ),
                ));
            }
        }
        Ok((name.clone(), m))
    }

    fn grain_direction(&self) -> Result<Option<[f64; 3]>, Invalid> {
        match (self.grain, self.grain_direction) {
            (Grain::Direction, Some(d)) => {
                let len = d.iter().map(|x| x * x).sum::<f64>().sqrt();
                if !(len > 0.0 && len.is_finite()) {
                    return Err(Invalid::new(
                        "fabricate.grain_direction",
                        format!("{d:?}"),
                        "must be a finite, non-zero vector",
                    ));
                }
                Ok(Some(d.map(|x| x / len)))
            }
            (Grain::Direction, None) => Err(Invalid::new(
                "fabricate.grain_direction",
                "(missing)",
                "grain = \"direction\" needs grain_direction = [x, y, z]",
            )),
            (_, Some(d)) => Err(Invalid::new(
                "fabricate.grain_direction",
                format!("{d:?}"),
                "only applies with grain = \"direction\"",
            )),
            (_, None) => Ok(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> FabricateSpec {
        toml::from_str(text).expect("parses")
    }

    #[test]
    fn presets_parse_and_their_layups_add_up() {
        let all = presets().unwrap();
        for name in [
            "clt-3",
            "clt-5",
            "clt-7",
            "birch-ply-3",
            "birch-ply-4",
            "card-2",
        ] {
            let m = &all[name];
            check_material(name, m).unwrap();
        }
        assert_eq!(all["clt-5"].thickness_mm, 160.0);
        assert_eq!(all["clt-5"].density_kg_m3, 470.0);
    }

    #[test]
    fn material_or_thickness_is_required_and_must_agree() {
        assert!(spec("").resolve().is_err());
        let f = spec("thickness_mm = 80.0").resolve().unwrap();
        assert_eq!(f.thickness(), 80.0);
        assert_eq!(f.material.density_kg_m3, DEFAULT_DENSITY_KG_M3);
        let f = spec("material = \"clt-3\"").resolve().unwrap();
        assert_eq!(f.thickness(), 100.0);
        let e = spec("material = \"clt-3\"\nthickness_mm = 90.0")
            .resolve()
            .unwrap_err();
        assert_eq!(e.key, "fabricate.thickness_mm");
        let e = spec("material = \"oak\"").resolve().unwrap_err();
        assert!(e.why.contains("clt-5"), "{e}");
    }

    #[test]
    fn user_presets_are_checked() {
        let text = "material = \"mine\"\n[materials.mine]\nthickness_mm = 50.0\n\
                    layers_mm = [20.0, 20.0]\ndensity_kg_m3 = 500.0\n";
        let e = spec(text).resolve().unwrap_err();
        assert_eq!(e.key, "fabricate.materials.mine.layers_mm");
    }

    #[test]
    fn limits_and_grain_are_validated() {
        let e = spec("thickness_mm = 10.0\nmax_bevel_deg = 95.0")
            .resolve()
            .unwrap_err();
        assert_eq!(e.key, "fabricate.max_bevel_deg");
        let e = spec("thickness_mm = 10.0\nscale = 0.0")
            .resolve()
            .unwrap_err();
        assert_eq!(e.key, "fabricate.scale");
        let e = spec("thickness_mm = 10.0\ngrain = \"direction\"")
            .resolve()
            .unwrap_err();
        assert_eq!(e.key, "fabricate.grain_direction");
        let f = spec("thickness_mm = 10.0\ngrain = \"direction\"\ngrain_direction = [0, 3, 4]")
            .resolve()
            .unwrap();
        assert_eq!(f.grain_direction, Some([0.0, 0.6, 0.8]));
    }
}
