//! `[planarize]`: the neighbour strategy, its parameters and the boundary cut planes.

use super::{limits, Invalid};
pub use crate::planarize::{
    CutKind, CutSpec, NeighbourStrategy, PlanarizeSpec, RepairSpec, Side, DEFAULT_ANISOTROPY_CLAMP,
    DEFAULT_FAR_FACTOR, DEFAULT_MAX_FLIP_ROUNDS, DEFAULT_MAX_MOVE, DEFAULT_MAX_REMOVED,
};

impl PlanarizeSpec {
    /// Validates and converts cut lengths from job units to mm (`len_mm` per unit).
    pub fn resolve(mut self, len_mm: f64) -> Result<PlanarizeSpec, Invalid> {
        let c = self.anisotropy_clamp;
        if !(c > 0.0 && c <= 1.0) {
            return Err(Invalid::new(
                "planarize.anisotropy_clamp",
                c,
                "must be in (0, 1]; 0.05 is the default",
            ));
        }
        if !(self.far_factor > 1.0 && self.far_factor.is_finite()) {
            return Err(Invalid::new(
                "planarize.far_factor",
                self.far_factor,
                "must be a finite number above 1 (seed spacings)",
            ));
        }
        if self.max_flip_rounds == 0 {
            return Err(Invalid::new(
                "planarize.max_flip_rounds",
                0,
                "must be at least 1",
            ));
        }
        if let Some(repair) = &self.repair {
            repair.validate()?;
        }
        let mut seen = Vec::new();
        for (i, cut) in self.cut.iter_mut().enumerate() {
            let key = |k: &str| format!("planarize.cut[{i}].{k}");
            if seen.contains(&cut.side) {
                return Err(Invalid::new(
                    key("side"),
                    cut.side.name(),
                    "a second cut for this side",
                ));
            }
            seen.push(cut.side);
            cut.resolve(len_mm, key)?;
        }
        Ok(self)
    }
}

impl RepairSpec {
    fn validate(&self) -> Result<(), Invalid> {
        if !(self.max_move > 0.0 && self.max_move <= 1.0) {
            return Err(Invalid::new(
                "planarize.repair.max_move",
                self.max_move,
                "must be in (0, 1] seed spacings; 0.35 is the default",
            ));
        }
        if !(0.0..=0.5).contains(&self.max_removed) {
            return Err(Invalid::new(
                "planarize.repair.max_removed",
                self.max_removed,
                "must be a fraction of the seeds in [0, 0.5]; 0.01 is the default",
            ));
        }
        Ok(())
    }
}

impl CutSpec {
    fn resolve(&mut self, len_mm: f64, key: impl Fn(&str) -> String) -> Result<(), Invalid> {
        let stray = |k: &str, kind: &str| {
            Invalid::new(key(k), "…", format!("does not apply to kind = \"{kind}\""))
        };
        match self.kind {
            CutKind::Auto | CutKind::Fit | CutKind::Normal => {
                let kind = match self.kind {
                    CutKind::Auto => "auto",
                    CutKind::Fit => "fit",
                    _ => "normal",
                };
                if self.z.is_some() {
                    return Err(stray("z", kind));
                }
                if self.point.is_some() || self.normal.is_some() {
                    return Err(stray("point/normal", kind));
                }
            }
            CutKind::Ground => {
                if self.point.is_some() || self.normal.is_some() {
                    return Err(stray("point/normal", "ground"));
                }
                if let Some(z) = self.z {
                    if !z.is_finite() {
                        return Err(Invalid::new(key("z"), z, "must be finite"));
                    }
                    self.z = Some(limits::at_most(
                        &key("z"),
                        z,
                        z * len_mm,
                        limits::MAX_EXTENT_MM,
                    )?);
                }
            }
            CutKind::Plane => {
                if self.z.is_some() {
                    return Err(stray("z", "plane"));
                }
                let point = self.point.ok_or_else(|| {
                    Invalid::new(key("point"), "(missing)", "kind = \"plane\" needs a point")
                })?;
                let normal = self.normal.ok_or_else(|| {
                    Invalid::new(
                        key("normal"),
                        "(missing)",
                        "kind = \"plane\" needs a normal",
                    )
                })?;
                if point.iter().any(|x| !x.is_finite()) {
                    return Err(Invalid::new(
                        key("point"),
                        format!("{point:?}"),
                        "must be finite",
                    ));
                }
                let len = normal.iter().map(|x| x * x).sum::<f64>().sqrt();
                if !(len > 0.0 && len.is_finite()) {
                    return Err(Invalid::new(
                        key("normal"),
                        format!("{normal:?}"),
                        "must be a finite, non-zero vector",
                    ));
                }
                for x in point {
                    limits::at_most(&key("point"), x, x * len_mm, limits::MAX_EXTENT_MM)?;
                }
                self.point = Some(point.map(|x| x * len_mm));
                self.normal = Some(normal.map(|x| x / len));
            }
        }
        Ok(())
    }
}
