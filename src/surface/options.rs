//! What the surface stage takes from the job: the surface type and the resolved surface.

use super::{SurfaceKind, UvDomain};
use serde::{Deserialize, Serialize};

/// `type` of `[surface]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceType {
    /// `radius`; (u, v) = (longitude, latitude), degrees.
    Sphere,
    /// `radii = [a, b, c]`; (u, v) = (longitude, latitude), degrees.
    Ellipsoid,
    /// `kx`, `ky`: z = ½(kx x² + ky y²); (u, v) = (x, y).
    Paraboloid,
    /// `c`: z = c·x·y; (u, v) = (x, y).
    Hypar,
    /// `major_radius`, `minor_radius`; u about z, v about the tube, degrees.
    Torus,
    /// `c`: z = c·(x³ − 3xy²); (u, v) = (x, y).
    MonkeySaddle,
    /// `expr` in x and y; (u, v) = (x, y).
    HeightField,
    /// `file`: NURBS JSON; (u, v) = knot values.
    Nurbs,
}

impl SurfaceType {
    /// The job-file name.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceType::Sphere => "sphere",
            SurfaceType::Ellipsoid => "ellipsoid",
            SurfaceType::Paraboloid => "paraboloid",
            SurfaceType::Hypar => "hypar",
            SurfaceType::Torus => "torus",
            SurfaceType::MonkeySaddle => "monkey_saddle",
            SurfaceType::HeightField => "height_field",
            SurfaceType::Nurbs => "nurbs",
        }
    }

    /// The type-specific keys it requires (and the only ones it accepts).
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            SurfaceType::Sphere => &["radius"],
            SurfaceType::Ellipsoid => &["radii"],
            SurfaceType::Paraboloid => &["kx", "ky"],
            SurfaceType::Hypar | SurfaceType::MonkeySaddle => &["c"],
            SurfaceType::Torus => &["major_radius", "minor_radius"],
            SurfaceType::HeightField => &["expr"],
            SurfaceType::Nurbs => &["file"],
        }
    }

    /// Whether (u, v) are (x, y) lengths (else angles or knot values).
    pub fn is_xy(self) -> bool {
        matches!(
            self,
            SurfaceType::Paraboloid
                | SurfaceType::Hypar
                | SurfaceType::MonkeySaddle
                | SurfaceType::HeightField
        )
    }
}

/// `[surface]` in internal units, ready for [`crate::surface::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedSurface {
    /// The uv domain in internal uv.
    pub domain: UvDomain,
    /// Internal uv per job uv unit (the length factor for (x, y) surfaces, 1 otherwise).
    pub uv_scale: f64,
    /// Reverse the normal.
    pub flip_normal: bool,
    /// The job-file type.
    pub surface_type: SurfaceType,
    /// The surface itself, in mm, validated.
    pub kind: SurfaceKind,
}
