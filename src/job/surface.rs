//! `[surface]`: the surface type, its keys, the uv domain and the normal's orientation
//! (DESIGN §9). Resolving converts job units to mm and internal uv, builds the surface and
//! checks every value, so [`crate::surface::build`] cannot fail.

use super::{limits, nurbs_file, Invalid, JobError};
use crate::surface::{
    Ellipsoid, HeightField, Hypar, MonkeySaddle, Paraboloid, Sphere, Surface, SurfaceKind, Torus,
    UvDomain,
};
pub use crate::surface::{ResolvedSurface, SurfaceType};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Default (x, y) half-width of the graph types' domain, job units: a square of 4 × 4 units.
pub const DEFAULT_XY_HALF_WIDTH: f64 = 2.0;
/// Default longitude range of sphere and ellipsoid, degrees: a third of the way round, no seam.
pub const DEFAULT_LON: [f64; 2] = [-60.0, 60.0];
/// Default latitude range of sphere and ellipsoid, degrees: a cap that stops short of the pole
/// (where the normal is undefined) and of the equator.
pub const DEFAULT_LAT: [f64; 2] = [5.0, 80.0];
/// Default torus range about the axis, degrees.
pub const DEFAULT_TORUS_U: [f64; 2] = [-45.0, 45.0];
/// Default torus range about the tube, degrees: the outer (elliptic) part up to the top circle
/// and on into the inner (hyperbolic) part.
pub const DEFAULT_TORUS_V: [f64; 2] = [0.0, 120.0];
/// Grid per side on which a height field expression is checked to be finite at resolve time.
const EXPR_CHECK_SAMPLES: usize = 9;

/// `[surface.domain]`: the uv rectangle in job uv (degrees, job lengths or knot values).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// `[u0, u1]`, u0 < u1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u: Option<[f64; 2]>,
    /// `[v0, v1]`, v0 < v1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v: Option<[f64; 2]>,
}

/// `[surface]` as written. Only the keys of the chosen `type` (see [`SurfaceType::keys`]) plus
/// `center`, `flip_normal` and `domain` may be given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// Surface type.
    #[serde(rename = "type")]
    pub kind: SurfaceType,
    /// Sphere radius, job units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Ellipsoid semi-axes along x, y, z, job units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radii: Option<[f64; 3]>,
    /// Paraboloid curvature along x, 1/job unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kx: Option<f64>,
    /// Paraboloid curvature along y, 1/job unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ky: Option<f64>,
    /// Hypar twist (1/job unit) or monkey saddle coefficient (1/job unit²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c: Option<f64>,
    /// Torus major radius, job units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub major_radius: Option<f64>,
    /// Torus tube radius, job units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub minor_radius: Option<f64>,
    /// Height field z = f(x, y), all in job units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expr: Option<String>,
    /// NURBS JSON file, relative to the job file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Translation of the whole surface, job units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 3]>,
    /// Reverse the normal.
    #[serde(default)]
    pub flip_normal: bool,
    /// The uv rectangle; each side defaults per type.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<DomainSpec>,
}

fn key(k: &str) -> String {
    format!("surface.{k}")
}

fn pair(r: [f64; 2]) -> String {
    format!("[{}, {}]", r[0], r[1])
}

impl SurfaceSpec {
    /// Validates and converts to internal units; `len_mm` is mm per job length unit, `base` the
    /// job file's folder (for `nurbs.file`), `job` the job file (for errors).
    pub fn resolve(
        &self,
        len_mm: f64,
        base: &Path,
        job: &Path,
    ) -> Result<ResolvedSurface, JobError> {
        let invalid = |e: Invalid| JobError::invalid(job, e);
        self.check_keys().map_err(invalid)?;
        let center = match self.center {
            Some(c) if c.iter().any(|x| !x.is_finite()) => {
                return Err(invalid(Invalid::new(
                    key("center"),
                    format!("{c:?}"),
                    "must be finite",
                )))
            }
            Some(c) => {
                for (i, x) in c.iter().enumerate() {
                    limits::at_most(
                        &key(&format!("center[{i}]")),
                        *x,
                        x * len_mm,
                        limits::MAX_EXTENT_MM,
                    )
                    .map_err(invalid)?;
                }
                DVec3::from_array(c) * len_mm
            }
            None => DVec3::ZERO,
        };
        let kind = match self.kind {
            SurfaceType::Nurbs => {
                let file = self.file.as_deref().unwrap_or_default();
                SurfaceKind::Nurbs(nurbs_file::read(&base.join(file), len_mm)?)
            }
            _ => self.analytic(len_mm, center).map_err(invalid)?,
        };
        let uv_scale = if self.kind.is_xy() { len_mm } else { 1.0 };
        let domain = self.domain(&kind, uv_scale).map_err(invalid)?;
        if let SurfaceKind::HeightField(h) = &kind {
            check_finite(h, &domain).map_err(invalid)?;
        }
        Ok(ResolvedSurface {
            domain,
            uv_scale,
            flip_normal: self.flip_normal,
            surface_type: self.kind,
            kind,
        })
    }

    /// Every type-specific key present, with its value as written.
    fn given(&self) -> Vec<(&'static str, String)> {
        let f = |k: &'static str, v: Option<f64>| v.map(|x| (k, x.to_string()));
        let a = |k: &'static str, v: Option<[f64; 3]>| v.map(|x| (k, format!("{x:?}")));
        let s = |k: &'static str, v: &Option<String>| v.as_ref().map(|x| (k, format!("{x:?}")));
        [
            f("radius", self.radius),
            a("radii", self.radii),
            f("kx", self.kx),
            f("ky", self.ky),
            f("c", self.c),
            f("major_radius", self.major_radius),
            f("minor_radius", self.minor_radius),
            s("expr", &self.expr),
            s("file", &self.file),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// Stray keys of another type, then missing keys of this one.
    fn check_keys(&self) -> Result<(), Invalid> {
        let wanted = self.kind.keys();
        let given = self.given();
        let name = self.kind.name();
        if let Some((k, v)) = given.iter().find(|(k, _)| !wanted.contains(k)) {
            return Err(Invalid::new(
                key(k),
                v,
                format!(
                    "does not apply to type = \"{name}\" (it takes {})",
                    wanted.join(", ")
                ),
            ));
        }
        if let Some(k) = wanted.iter().find(|k| !given.iter().any(|(g, _)| g == *k)) {
            return Err(Invalid::new(
                key(k),
                "(missing)",
                format!("type = \"{name}\" needs {}", wanted.join(" and ")),
            ));
        }
        Ok(())
    }

    /// The analytic surface in mm (keys already known present).
    fn analytic(&self, len: f64, center: DVec3) -> Result<SurfaceKind, Invalid> {
        let num = |k: &str, v: Option<f64>| -> Result<f64, Invalid> {
            match v {
                Some(x) if x.is_finite() => Ok(x),
                Some(x) => Err(Invalid::new(key(k), x, "must be a finite number")),
                None => Err(Invalid::new(key(k), "(missing)", "is required")),
            }
        };
        let length = |k: &str, v: Option<f64>| -> Result<f64, Invalid> {
            let x = num(k, v)?;
            if x > 0.0 {
                limits::at_most(&key(k), x, x * len, limits::MAX_EXTENT_MM)
            } else {
                Err(Invalid::new(key(k), x, "must be a positive length"))
            }
        };
        let nonzero = |k: &str, v: Option<f64>| -> Result<f64, Invalid> {
            let x = num(k, v)?;
            if x != 0.0 {
                Ok(x)
            } else {
                Err(Invalid::new(
                    key(k),
                    x,
                    "0 makes a flat plane: nothing to planarize",
                ))
            }
        };
        Ok(match self.kind {
            SurfaceType::Sphere => {
                SurfaceKind::Sphere(Sphere::new(length("radius", self.radius)?, center))
            }
            SurfaceType::Ellipsoid => {
                let r = self.radii.unwrap_or([0.0; 3]);
                if r.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                    return Err(Invalid::new(
                        key("radii"),
                        format!("{r:?}"),
                        "every radius must be a positive, finite length",
                    ));
                }
                for x in r {
                    limits::at_most(&key("radii"), x, x * len, limits::MAX_EXTENT_MM)?;
                }
                SurfaceKind::Ellipsoid(Ellipsoid::new(r.map(|x| x * len), center))
            }
            SurfaceType::Paraboloid => {
                let (kx, ky) = (num("kx", self.kx)?, num("ky", self.ky)?);
                if kx == 0.0 && ky == 0.0 {
                    return Err(Invalid::new(
                        key("kx"),
                        0,
                        "kx = ky = 0 makes a flat plane: nothing to planarize",
                    ));
                }
                SurfaceKind::Paraboloid(Paraboloid::new(kx / len, ky / len, center))
            }
            SurfaceType::Hypar => {
                SurfaceKind::Hypar(Hypar::new(nonzero("c", self.c)? / len, center))
            }
            SurfaceType::MonkeySaddle => SurfaceKind::MonkeySaddle(MonkeySaddle::new(
                nonzero("c", self.c)? / (len * len),
                center,
            )),
            SurfaceType::Torus => {
                let big = length("major_radius", self.major_radius)?;
                let r = length("minor_radius", self.minor_radius)?;
                if r >= big {
                    return Err(Invalid::new(
                        key("minor_radius"),
                        r / len,
                        format!("must be smaller than major_radius = {}: a torus with minor ≥ major radius intersects itself", big / len),
                    ));
                }
                SurfaceKind::Torus(Torus::new(big, r, center))
            }
            SurfaceType::HeightField => {
                let text = self.expr.as_deref().unwrap_or_default();
                let h = HeightField::new(text, len, center)
                    .map_err(|e| Invalid::new(key("expr"), quoted_excerpt(text), e.to_string()))?;
                SurfaceKind::HeightField(h)
            }
            SurfaceType::Nurbs => return Err(Invalid::new(
                key("type"),
                "nurbs",
                "internal: a NURBS surface is read from its file (this is a bug, please report)",
            )),
        })
    }

    /// The domain in internal uv: defaults per type, each given side checked.
    fn domain(&self, kind: &SurfaceKind, uv_scale: f64) -> Result<UvDomain, Invalid> {
        let natural = kind.natural_domain();
        let (du, dv) = match self.kind {
            SurfaceType::Sphere | SurfaceType::Ellipsoid => (DEFAULT_LON, DEFAULT_LAT),
            SurfaceType::Torus => (DEFAULT_TORUS_U, DEFAULT_TORUS_V),
            SurfaceType::Nurbs => (natural.u, natural.v),
            _ => {
                let h = DEFAULT_XY_HALF_WIDTH;
                ([-h, h], [-h, h])
            }
        };
        let given = self.domain.unwrap_or_default();
        let u = match given.u {
            Some(u) => self.side("u", u, natural.u)?.map(|x| x * uv_scale),
            None => {
                if self.kind.is_xy() {
                    du.map(|x| x * uv_scale)
                } else {
                    du
                }
            }
        };
        let v = match given.v {
            Some(v) => self.side("v", v, natural.v)?.map(|x| x * uv_scale),
            None => {
                if self.kind.is_xy() {
                    dv.map(|x| x * uv_scale)
                } else {
                    dv
                }
            }
        };
        if self.kind.is_xy() {
            for (axis, side, written) in [("u", u, given.u), ("v", v, given.v)] {
                for (i, x) in side.iter().enumerate() {
                    let shown = written.map_or(*x / uv_scale, |w| w[i]);
                    limits::at_most(
                        &key(&format!("domain.{axis}")),
                        shown,
                        *x,
                        limits::MAX_EXTENT_MM,
                    )?;
                }
            }
        }
        Ok(UvDomain { u, v })
    }

    /// One side `[a, b]` of `[surface.domain]` (job uv) against the natural range (internal uv;
    /// the natural range of the angle and knot types is in job uv too, the xy types' is
    /// unbounded).
    fn side(&self, axis: &str, r: [f64; 2], natural: [f64; 2]) -> Result<[f64; 2], Invalid> {
        let k = key(&format!("domain.{axis}"));
        if r.iter().any(|x| !x.is_finite()) {
            return Err(Invalid::new(k, pair(r), "must be finite"));
        }
        if r[0] >= r[1] {
            return Err(Invalid::new(
                k,
                pair(r),
                "must be [start, end] with start < end",
            ));
        }
        let angles = matches!(
            self.kind,
            SurfaceType::Sphere | SurfaceType::Ellipsoid | SurfaceType::Torus
        );
        if r[0] < natural[0] || r[1] > natural[1] {
            let why = match (self.kind, axis) {
                (SurfaceType::Sphere | SurfaceType::Ellipsoid, "v") => {
                    "latitude must lie within [-90, 90] degrees".to_string()
                }
                (SurfaceType::Nurbs, _) => {
                    format!("must lie within the knot range {}", pair(natural))
                }
                _ => format!("must lie within {} degrees", pair(natural)),
            };
            return Err(Invalid::new(k, pair(r), why));
        }
        let periodic = angles && !(axis == "v" && self.kind != SurfaceType::Torus);
        if periodic && r[1] - r[0] > 360.0 {
            return Err(Invalid::new(
                k,
                pair(r),
                "spans more than one turn (360 degrees): the surface would overlap itself",
            ));
        }
        Ok(r)
    }
}

/// A height field must be finite on its domain (an expression like sqrt(1 - x*x) is not
/// everywhere); checked on a grid, naming the first bad point in job units.
fn check_finite(h: &HeightField, d: &UvDomain) -> Result<(), Invalid> {
    let n = EXPR_CHECK_SAMPLES;
    for i in 0..n {
        for j in 0..n {
            let u = d.u[0] + d.width() * i as f64 / (n - 1) as f64;
            let v = d.v[0] + d.height() * j as f64 / (n - 1) as f64;
            let e = h.eval(u, v);
            let ok = [e.s, e.su, e.sv, e.suu, e.suv, e.svv]
                .iter()
                .all(|x| x.is_finite());
            if !ok {
                let unit = h.unit_mm();
                return Err(Invalid::new(
                    key("expr"),
                    format!("{:?}", h.expr()),
                    format!(
                        "is not finite (or not differentiable) at (x, y) = ({}, {})",
                        u / unit,
                        v / unit
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Characters of an expression an error line quotes: enough to recognise it.
const QUOTED_EXPR_CHARS: usize = 60;

/// `text` quoted, its first [`QUOTED_EXPR_CHARS`] characters and `…` when longer.
fn quoted_excerpt(text: &str) -> String {
    if text.chars().count() <= QUOTED_EXPR_CHARS {
        return format!("{text:?}");
    }
    let head: String = text.chars().take(QUOTED_EXPR_CHARS).collect();
    format!("{head:?}…")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// Resolves a `[surface]` body (without the header) with `len_mm` per unit; errors as text.
    fn resolve_in(text: &str, len_mm: f64, base: &Path) -> Result<ResolvedSurface, String> {
        let spec: SurfaceSpec = toml::from_str(text).map_err(|e| e.to_string())?;
        spec.resolve(len_mm, base, &base.join("job.toml"))
            .map_err(|e| e.to_string())
    }

    fn resolve(text: &str) -> Result<ResolvedSurface, String> {
        resolve_in(text, 1000.0, Path::new("."))
    }

    /// Asserts an error that names `key` and `value` on one line.
    #[track_caller]
    fn fails(text: &str, key: &str, value: &str) {
        let e = resolve(text).expect_err("should fail");
        assert!(e.contains(key) && e.contains(value), "{e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }

    #[test]
    fn sphere_in_metres_and_its_default_domain() {
        let r = resolve("type = \"sphere\"\nradius = 5.0\ncenter = [1.0, 0.0, 0.0]").unwrap();
        assert_eq!(
            r.domain,
            UvDomain {
                u: DEFAULT_LON,
                v: DEFAULT_LAT
            }
        );
        assert_eq!(r.uv_scale, 1.0);
        assert_eq!(
            r.kind,
            SurfaceKind::Sphere(Sphere::new(5000.0, DVec3::new(1000.0, 0.0, 0.0)))
        );
    }

    #[test]
    fn xy_types_scale_lengths_curvatures_and_domain() {
        let r = resolve("type = \"paraboloid\"\nkx = 0.5\nky = -0.25\n[domain]\nu = [-1.0, 3.0]")
            .unwrap();
        assert_eq!(
            r.kind,
            SurfaceKind::Paraboloid(Paraboloid::new(0.5e-3, -0.25e-3, DVec3::ZERO))
        );
        assert_eq!(
            r.domain,
            UvDomain {
                u: [-1000.0, 3000.0],
                v: [-2000.0, 2000.0]
            }
        );
        assert_eq!(r.uv_scale, 1000.0);
        let h = resolve("type = \"hypar\"\nc = 0.2").unwrap();
        assert_eq!(h.kind, SurfaceKind::Hypar(Hypar::new(0.2e-3, DVec3::ZERO)));
        let m = resolve("type = \"monkey_saddle\"\nc = 0.2").unwrap();
        assert_eq!(
            m.kind,
            SurfaceKind::MonkeySaddle(MonkeySaddle::new(0.2 / 1e6, DVec3::ZERO))
        );
        let t = resolve("type = \"torus\"\nmajor_radius = 5\nminor_radius = 2\nflip_normal = true")
            .unwrap();
        assert_eq!(
            t.kind,
            SurfaceKind::Torus(Torus::new(5000.0, 2000.0, DVec3::ZERO))
        );
        assert!(t.flip_normal);
        let e = resolve("type = \"ellipsoid\"\nradii = [6, 4, 3]").unwrap();
        assert_eq!(
            e.kind,
            SurfaceKind::Ellipsoid(Ellipsoid::new([6e3, 4e3, 3e3], DVec3::ZERO))
        );
        assert!(resolve("type = \"height_field\"\nexpr = \"0.1*x*x - 0.05*y*y\"").is_ok());
    }

    #[test]
    fn whole_job_in_metres_resolves_the_surface() {
        let job = "[job]\nunits = \"cm\"\n[surface]\ntype = \"sphere\"\nradius = 100\n[surface.domain]\nv = [10, 90]\n";
        let j = crate::job::parse(job, Path::new("job.toml")).unwrap();
        assert_eq!(
            j.surface.kind,
            SurfaceKind::Sphere(Sphere::new(1000.0, DVec3::ZERO))
        );
        assert_eq!(j.surface.domain.v, [10.0, 90.0]);
    }

    #[test]
    fn stray_and_missing_keys() {
        fails(
            "type = \"hypar\"\nc = 1\nradius = 2",
            "surface.radius",
            "does not apply to type = \"hypar\"",
        );
        fails("type = \"sphere\"", "surface.radius", "(missing)");
        fails("type = \"paraboloid\"\nkx = 1", "surface.ky", "(missing)");
        fails(
            "type = \"torus\"\nmajor_radius = 1",
            "surface.minor_radius",
            "(missing)",
        );
        fails("type = \"nurbs\"", "surface.file", "(missing)");
        assert!(resolve("type = \"cone\"").unwrap_err().contains("cone"));
        assert!(resolve("type = \"sphere\"\nradius = 1\nradiuss = 2")
            .unwrap_err()
            .contains("radiuss"));
        assert!(resolve("type = \"sphere\"\nradius = 1\n[domain]\nw = [0, 1]").is_err());
    }

    #[test]
    fn bad_numbers() {
        fails("type = \"sphere\"\nradius = -2", "surface.radius", "-2");
        fails(
            "type = \"sphere\"\nradius = 0",
            "surface.radius",
            "positive",
        );
        fails("type = \"sphere\"\nradius = nan", "surface.radius", "NaN");
        fails("type = \"sphere\"\nradius = inf", "surface.radius", "inf");
        fails(
            "type = \"ellipsoid\"\nradii = [1, 0, 1]",
            "surface.radii",
            "[1.0, 0.0, 1.0]",
        );
        fails("type = \"hypar\"\nc = 0", "surface.c", "flat");
        fails(
            "type = \"paraboloid\"\nkx = 0\nky = 0",
            "surface.kx",
            "flat",
        );
        fails(
            "type = \"paraboloid\"\nkx = inf\nky = 0",
            "surface.kx",
            "inf",
        );
        fails(
            "type = \"sphere\"\nradius = 1\ncenter = [0, nan, 0]",
            "surface.center",
            "NaN",
        );
        fails(
            "type = \"torus\"\nmajor_radius = 2\nminor_radius = 2",
            "surface.minor_radius",
            "intersects itself",
        );
        fails(
            "type = \"torus\"\nmajor_radius = 2\nminor_radius = 3",
            "surface.minor_radius",
            "3",
        );
    }

    #[test]
    fn bad_domains() {
        let s = "type = \"sphere\"\nradius = 1\n[domain]\n";
        fails(&format!("{s}u = [10, 10]"), "surface.domain.u", "[10, 10]");
        fails(
            &format!("{s}u = [20, -20]"),
            "surface.domain.u",
            "start < end",
        );
        fails(&format!("{s}v = [0, 95]"), "surface.domain.v", "latitude");
        fails(&format!("{s}v = [-91, 0]"), "surface.domain.v", "[-91, 0]");
        fails(
            &format!("{s}u = [-400, 0]"),
            "surface.domain.u",
            "[-400, 0]",
        );
        fails(&format!("{s}u = [-200, 200]"), "surface.domain.u", "360");
        fails(&format!("{s}u = [0, inf]"), "surface.domain.u", "finite");
        fails(
            "type = \"hypar\"\nc = 1\n[domain]\nv = [1, nan]",
            "surface.domain.v",
            "NaN",
        );
    }

    #[test]
    fn bad_expressions() {
        fails(
            "type = \"height_field\"\nexpr = \"x*z\"",
            "surface.expr",
            "`z`",
        );
        fails(
            "type = \"height_field\"\nexpr = \"x*(y\"",
            "surface.expr",
            "x*(y",
        );
        fails(
            "type = \"height_field\"\nexpr = \"sqrt(1 - x*x)\"",
            "surface.expr",
            "not finite",
        );
    }

    const GOOD: &str = r#"{"degree_u": 1, "degree_v": 1, "knots_u": [0, 0, 2, 2], "knots_v": [0, 0, 1, 1],
        "control_points": [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]]}"#;

    fn nurbs(json: &str, domain: &str) -> Result<ResolvedSurface, String> {
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        std::fs::write(dir.path().join("s.json"), json).map_err(|e| e.to_string())?;
        resolve_in(
            &format!("type = \"nurbs\"\nfile = \"s.json\"\n{domain}"),
            1000.0,
            dir.path(),
        )
    }

    #[track_caller]
    fn nurbs_fails(json: &str, domain: &str, needle: &[&str]) {
        let e = nurbs(json, domain).expect_err("should fail");
        assert!(needle.iter().all(|n| e.contains(n)), "{e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }

    #[test]
    fn nurbs_file_resolves_with_knot_domain_and_mm_points() {
        let r = nurbs(GOOD, "").unwrap();
        assert_eq!(
            r.domain,
            UvDomain {
                u: [0.0, 2.0],
                v: [0.0, 1.0]
            }
        );
        assert_eq!(r.uv_scale, 1.0);
        assert_eq!(r.kind.eval(2.0, 1.0).s, DVec3::new(1000.0, 1000.0, 1000.0));
        assert!(nurbs(GOOD, "[domain]\nu = [0.5, 1.5]").is_ok());
    }

    #[test]
    fn bad_nurbs_files() {
        nurbs_fails(
            GOOD,
            "[domain]\nu = [0, 3]",
            &["surface.domain.u", "knot range [0, 2]"],
        );
        nurbs_fails(
            "{\"degree_u\": 1,\n  \"knots_u\": [0, 0, 1, ]}",
            "",
            &["s.json:2:", "column"],
        );
        nurbs_fails("{\"degree_u\": 1}", "", &["s.json:1:", "missing field"]);
        nurbs_fails(
            &GOOD.replace("[0, 0, 2, 2]", "[0, 2, 1, 2]"),
            "",
            &["knots_u[2]", "decrease"],
        );
        nurbs_fails(
            &GOOD.replace("[0, 0, 2, 2]", "[0, 2, 2]"),
            "",
            &["knots_u", "Rhino"],
        );
        nurbs_fails(
            &GOOD.replace("]]]}", "]]], \"weights\": [[1, 1], [1, -1]]}"),
            "",
            &["weights[1][1]", "-1"],
        );
        nurbs_fails(
            &GOOD.replace("]]]}", "]]], \"weights\": [[1, 1]]}"),
            "",
            &["weights", "1 rows"],
        );
        nurbs_fails(&GOOD.replace("]]]}", "]]], \"extra\": 1}"), "", &["extra"]);
        let e = resolve_in(
            "type = \"nurbs\"\nfile = \"missing.json\"",
            1.0,
            Path::new("/nonexistent"),
        );
        assert!(e.unwrap_err().contains(
            &PathBuf::from("/nonexistent/missing.json")
                .display()
                .to_string()
        ));
    }
}
