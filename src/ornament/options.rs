//! What the ornament stage takes from the job: the resolved `[ornament]`.

use super::{Adjust, CellSize, Lattice, Pattern, Region, SeedSource, WallpaperGroup, MAX_SEEDS};
use glam::DVec2;
use serde::Serialize;

/// Cells along u and v when neither `cells` nor `spacing` is given.
pub const DEFAULT_CELLS: [usize; 2] = [10, 10];

/// `[ornament]` in internal uv, with the seeds file (if any) read.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolvedOrnament {
    /// Lattice pattern or points file.
    pub source: SeedSource,
    /// Jitter, fraction of the cell (0 for a points file).
    pub jitter: f64,
    /// Seed of the jitter's generator.
    pub random_seed: u64,
    /// The region, internal uv.
    pub region: Option<Region>,
    /// Adjust entries in list order, internal uv.
    pub adjust: Vec<Adjust>,
    /// Internal uv per job uv unit (to write uv values back in job units in messages).
    pub uv_scale: f64,
    /// The most seeds the ornament may make (`[ornament] max_seeds`).
    pub max_seeds: usize,
}

impl Default for ResolvedOrnament {
    fn default() -> Self {
        ResolvedOrnament {
            source: SeedSource::Lattice(Pattern {
                lattice: Lattice::Hex,
                size: CellSize::Cells(DEFAULT_CELLS),
                motif: Lattice::Hex.default_motif(),
                symmetry: WallpaperGroup::P1,
            }),
            jitter: 0.0,
            random_seed: 1,
            region: None,
            adjust: Vec::new(),
            uv_scale: 1.0,
            max_seeds: MAX_SEEDS,
        }
    }
}

impl ResolvedOrnament {
    /// The region's border as a closed uv polyline (internal uv, counter-clockwise, first point
    /// not repeated; an ellipse sampled at `samples` points), or `None` without a region.
    pub fn region_border(&self, samples: usize) -> Option<Vec<DVec2>> {
        self.region.as_ref().map(|r| r.border(samples))
    }

    /// Whether `uv` (internal) is inside the region; `true` when there is none.
    pub fn region_contains(&self, uv: DVec2) -> bool {
        self.region.as_ref().is_none_or(|r| r.contains(uv))
    }
}
