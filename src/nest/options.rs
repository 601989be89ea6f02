//! What the nest stage takes from the job: the stock sheets, spacing, margin, rotations and the
//! search budget (`Nesting`), validated, lengths in mm.

use serde::Serialize;

/// The default improvement budget is this many part insertions: `max_iterations` =
/// this ÷ the number of panels, within [`DEFAULT_MIN_ITERATIONS`, `DEFAULT_MAX_ITERATIONS`].
/// An iteration re-nests two or three sheets, so it costs more the more panels a job has; a
/// fixed number of insertions shared out over the panels keeps the budget a number (same job,
/// same layout on any machine) that ends far inside the time cap on a 1,000-panel job, which
/// gets fewer, dearer iterations than a small one.
pub const DEFAULT_ITERATION_PARTS: usize = 4_000;
/// The fewest default iterations (1,000 panels and more).
pub const DEFAULT_MIN_ITERATIONS: usize = 4;
/// The most default iterations (a few dozen panels): enough to empty a weak last sheet.
pub const DEFAULT_MAX_ITERATIONS: usize = 300;

/// A stock sheet size, validated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sheet {
    /// Name.
    pub name: String,
    /// Width (short side, sheet y), mm.
    pub width_mm: f64,
    /// Length (long side, sheet x), mm.
    pub length_mm: f64,
    /// Stock; `None` = unlimited.
    pub count: Option<usize>,
}

/// The resolved rotation rule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Rotation {
    /// Any angle.
    Free,
    /// Grain along the sheet length: 0° and 180°.
    Grain,
    /// Multiples of this step, degrees.
    Steps(f64),
}

/// `[nest]` validated: what [`crate::nest::nest_plates`] needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Nesting {
    /// Stock sizes, in the job's order.
    pub sheets: Vec<Sheet>,
    /// Smallest part-to-part distance, mm.
    pub spacing_mm: f64,
    /// Smallest part-to-edge distance, mm.
    pub edge_margin_mm: f64,
    /// Allowed rotations.
    pub rotation: Rotation,
    /// Mirrored parts allowed.
    pub mirror: bool,
    /// Wall-clock cap of the improvement phase, s.
    pub time_limit_s: f64,
    /// Search seed.
    pub random_seed: u64,
    /// Improvement iterations as written; `None` sizes them to the job
    /// ([`Nesting::iterations_for`]).
    pub max_iterations: Option<usize>,
}

impl Nesting {
    /// The improvement budget for `parts` panels: `max_iterations` as written, or the default
    /// [`DEFAULT_ITERATION_PARTS`] ÷ `parts` within its bounds. It depends on the job alone,
    /// never on the machine.
    pub fn iterations_for(&self, parts: usize) -> usize {
        self.max_iterations.unwrap_or_else(|| {
            (DEFAULT_ITERATION_PARTS / parts.max(1))
                .clamp(DEFAULT_MIN_ITERATIONS, DEFAULT_MAX_ITERATIONS)
        })
    }
}
