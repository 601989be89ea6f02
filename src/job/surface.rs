//! `[surface]`: the surface type, its keys, the uv domain and the normal's orientation.
//! (Being written: the full schema of DESIGN §9 comes with the surfaces work.)

use super::JobError;
use crate::surface::UvDomain;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `[surface]` as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// Surface type.
    #[serde(rename = "type")]
    pub kind: String,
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
        let _ = (len_mm, base, job);
        Ok(ResolvedSurface {
            domain: UvDomain {
                u: [0.0, 1.0],
                v: [0.0, 1.0],
            },
            uv_scale: 1.0,
            flip_normal: false,
        })
    }
}
