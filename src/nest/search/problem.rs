//! The problem the search solves and what it returns: part and bin types, the separation and
//! the clearance kept beyond it, the budget, the progress reports and the solution.

use crate::nest::geometry::Pose;
use glam::DVec2;
use jagua_rs::io::ext_repr::ExtShape;
use std::sync::atomic::AtomicBool;

/// Clearance per unit of spacing: jagua-rs's buffer, which shrinks the bins and grows a part
/// whose own growth fails (see `geometry::inflated`), approximates rounded corners by chords
/// every 0.1 rad, which cut 1 − cos 0.05 ≈ 1.25e-3 of the offset.
pub(super) const CLEARANCE_PER_SPACING: f64 = 1.5e-3;

/// Clearance per mm of sheet extent: jagua-rs works in f32 (relative rounding 6e-8) and drops
/// vertices closer than 1e-5 of a part's diameter, which may shave that much off a corner.
pub(super) const CLEARANCE_PER_EXTENT: f64 = 2e-5;

/// The clearance kept beyond the spacing for a given spacing and largest sheet extent, mm.
pub fn clearance(spacing: f64, extent: f64) -> f64 {
    CLEARANCE_PER_SPACING * spacing + CLEARANCE_PER_EXTENT * extent
}

/// An allowed orientation of a part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// Degrees counter-clockwise.
    pub rotation_deg: f64,
    /// Mirror y first.
    pub mirrored: bool,
}

impl Orientation {
    /// The pose of a part in this orientation at `translation`.
    pub fn at(self, translation: DVec2) -> Pose {
        Pose {
            rotation_deg: self.rotation_deg,
            mirrored: self.mirrored,
            translation,
        }
    }
}

/// A part type of the problem.
#[derive(Debug, Clone)]
pub struct PartType {
    /// Counter-clockwise polygon in the part's own coordinates, mm.
    pub shape: Vec<DVec2>,
    /// Allowed orientations (non-empty).
    pub orientations: Vec<Orientation>,
    /// Copies to place.
    pub demand: usize,
}

/// A bin type: the jagua-rs container of the raw collision test and its stock.
#[derive(Clone)]
pub struct BinType {
    /// Container shape given to jagua-rs (before it deflates it by half the separation).
    pub shape: ExtShape,
    /// Copies available (`usize::MAX` = unlimited).
    pub stock: usize,
    /// Cost of using one.
    pub cost: u64,
    /// Area counted for utilization, mm².
    pub area: f64,
}

/// A problem: parts, bins and the separation.
#[derive(Clone)]
pub struct Problem {
    /// Part types.
    pub parts: Vec<PartType>,
    /// Bin types; a new sheet is opened from the first type, in this order, that holds the part.
    pub bins: Vec<BinType>,
    /// Separation given to jagua-rs: spacing + clearance, mm.
    pub separation: f64,
    /// Push resolution, mm.
    pub clearance: f64,
    /// A proven lower bound on the bins (0 if none is known): the improvement stops when it
    /// is reached.
    pub min_bins: usize,
}

/// The search budget.
#[derive(Debug, Clone, Copy)]
pub struct Budget<'a> {
    /// Improvement iterations.
    pub max_iterations: usize,
    /// Wall-clock cap, s.
    pub time_limit_s: f64,
    /// Seed.
    pub seed: u64,
    /// Set from outside (Ctrl-C) to stop the improvement and keep the best layout so far.
    pub interrupt: Option<&'a AtomicBool>,
}

/// One placed copy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    /// Part type.
    pub part: usize,
    /// Copy number of that part type.
    pub copy: usize,
    /// Index of its orientation in the part type's.
    pub orientation: usize,
    /// The pose of the part's own coordinates on the sheet.
    pub pose: Pose,
}

/// One used bin.
#[derive(Debug, Clone)]
pub struct SolvedBin {
    /// Bin type.
    pub bin: usize,
    /// Placed copies.
    pub placed: Vec<Placed>,
    /// Placed part area / bin area.
    pub utilization: f64,
}

/// Search state reported to the progress callback.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Progress {
    /// Seconds since the search started.
    pub elapsed_s: f64,
    /// Improvement iterations done.
    pub iteration: usize,
    /// Iteration budget.
    pub max_iterations: usize,
    /// Sheets of the best solution so far.
    pub sheets: usize,
    /// Overall utilization of the best solution so far.
    pub utilization: f64,
}

/// The result of a search.
#[derive(Debug, Clone)]
pub struct Solved {
    /// Bins used, fullest first.
    pub bins: Vec<SolvedBin>,
    /// Copies placed nowhere (part, copy): the part fits no bin type, or stock ran out.
    pub unplaced: Vec<(usize, usize)>,
    /// Part types that fit no empty bin of any type in any allowed orientation.
    pub fits_nowhere: Vec<usize>,
    /// Iterations done.
    pub iterations: usize,
    /// The time limit stopped the search before its iteration budget: the layout then
    /// depends on the machine's speed.
    pub time_capped: bool,
    /// An interrupt stopped the search: the layout is the best found so far.
    pub interrupted: bool,
    /// The time limit ran out while the first layout was built: `unplaced` are the copies it
    /// had not reached (not copies without stock).
    pub construction_cut: bool,
    /// Seconds spent.
    pub time_s: f64,
}

/// Errors setting up jagua-rs (bad geometry in an instance).
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// A part's polygon is not a valid simple polygon for jagua-rs.
    #[error("part {part}: {why}")]
    Part {
        /// Part type index.
        part: usize,
        /// jagua-rs's message.
        why: String,
    },
    /// A bin's shape is not valid.
    #[error("bin {bin}: {why}")]
    Bin {
        /// Bin type index.
        bin: usize,
        /// jagua-rs's message.
        why: String,
    },
}
