//! Errors of the ornament stage: the ones that need the generated seeds to be detected (an
//! `adjust` id that does not exist, a `spacing` the surface cannot support). Errors that need
//! no generation are found earlier, in `job::ornament`. The CLI maps these to exit code 2.

/// Why seeds could not be generated. Each message names the job key and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrnamentError {
    /// An `adjust` entry names an id that was never generated. Fix: use an id from
    /// `ornament.svg` (each seed is labelled with its id).
    #[error("ornament.adjust[{index}].id = {id}: no seed has this id ({range})")]
    UnknownSeed {
        /// Index of the adjust entry.
        index: usize,
        /// The id as written.
        id: usize,
        /// The ids that exist, e.g. `ids 0..=341`.
        range: String,
    },
    /// An `adjust` entry names a seed that was merged into another (coinciding symmetry
    /// copies). Fix: adjust the seed it was merged into.
    #[error(
        "ornament.adjust[{index}].id = {id}: this seed coincides with seed {into} after the \
         symmetry copies and was merged into it; adjust seed {into} instead"
    )]
    MergedSeed {
        /// Index of the adjust entry.
        index: usize,
        /// The id as written.
        id: usize,
        /// The surviving seed.
        into: usize,
    },
    /// An `adjust` entry names a seed that `region` removed. Fix: adjust a seed inside it.
    #[error(
        "ornament.adjust[{index}].id = {id}: this seed lies outside ornament.region and was \
         removed; adjust a seed inside the region"
    )]
    OutsideRegion {
        /// Index of the adjust entry.
        index: usize,
        /// The id as written.
        id: usize,
    },
    /// An `adjust` entry names a seed an earlier entry removed.
    #[error("ornament.adjust[{index}].id = {id}: seed already removed by ornament.adjust[{by}]")]
    AlreadyRemoved {
        /// Index of the adjust entry.
        index: usize,
        /// The id as written.
        id: usize,
        /// The entry that removed it.
        by: usize,
    },
    /// A move would take a seed out of the uv domain.
    #[error(
        "ornament.adjust[{index}] (id = {id}): the move puts the seed at uv ({u}, {v}), outside \
         the surface domain; use a smaller du/dv"
    )]
    MovedOutside {
        /// Index of the adjust entry.
        index: usize,
        /// The seed.
        id: usize,
        /// New u, job units.
        u: f64,
        /// New v, job units.
        v: f64,
    },
    /// `spacing` needs the surface's first fundamental form, and it is degenerate or not finite.
    #[error("ornament.spacing = {spacing}: cannot size the cells on this surface: {detail}")]
    Metric {
        /// The spacing as written (job units).
        spacing: f64,
        /// What went wrong.
        detail: String,
    },
    /// The spacing is larger than the surface: no two seeds fit along it (a spacing written in
    /// the wrong unit, most often).
    #[error(
        "ornament.spacing = {spacing}: {spacing_mm:.0} mm, larger than the surface, which is \
         about {width_mm:.0} × {height_mm:.0} mm along u × v; are [job] units right for this \
         spacing?"
    )]
    SpacingExceedsSurface {
        /// The spacing as written (job units).
        spacing: f64,
        /// The spacing, mm.
        spacing_mm: f64,
        /// The surface's mean extent along u, mm.
        width_mm: f64,
        /// The surface's mean extent along v, mm.
        height_mm: f64,
    },
    /// The pattern would be too large to be meant.
    #[error(
        "{key}: the ornament would have about {count} seeds (the limit is ornament.max_seeds = \
         {max}); use fewer cells or a larger spacing, or raise max_seeds"
    )]
    TooManySeeds {
        /// `ornament.cells` or `ornament.spacing` (with its value).
        key: String,
        /// Estimated seed count.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// Nothing is left to build with.
    #[error("ornament: no seeds are left ({why})")]
    NoSeeds {
        /// Which step removed the last seed.
        why: String,
    },
}
