//! `[ornament]`: lattice, motif, wallpaper symmetry, jitter, region, seed file and local
//! adjustments. (Being written: the full schema comes with the ornament work.)

use super::{JobError, ResolvedSurface};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `[ornament]` as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrnamentSpec {}

/// `[ornament]` in internal uv, with the seeds file (if any) read.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ResolvedOrnament {}

impl OrnamentSpec {
    /// Validates and converts to internal uv (`surface.uv_scale`), reading `points` relative
    /// to `base`; `job` names the job file in errors.
    pub fn resolve(
        &self,
        len_mm: f64,
        surface: &ResolvedSurface,
        base: &Path,
        job: &Path,
    ) -> Result<ResolvedOrnament, JobError> {
        let _ = (len_mm, surface, base, job);
        Ok(ResolvedOrnament {})
    }
}
