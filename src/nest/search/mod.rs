//! The search: jagua-rs answers "does this placed polygon collide?"; everything else is ours.
//!
//! Construction fills one sheet at a time, greedily: at each step the free pose of highest
//! value over all part types left. Candidates dock a part (one of its edges along an
//! anti-parallel obstacle edge — a placed part's or the bin's border — at the docking distance,
//! one end at either end of it, slid along it when a third part is in the way), lock it (two
//! of its edges along two obstacle edges at once), or are its bottom-left pose (the sheet's
//! corner, the neighbours' corners and a few seeded samples, pushed down and left). Edges that
//! are only nearly anti-parallel *lean*: the nearer end of the part's edge docks, the wedge
//! stays open, and the touching value counts it less the wider the wedge.
//! Values (touching fraction, whole-edge touches, lock bonus, area, bottom-left) are computed
//! before the collision test and candidates are tested best first, lazily. Improvement then
//! repeats, for a fixed seeded number of iterations and at most until the time limit: take the
//! weakest sheet and one or two others, empty them and re-fill them with seeded random scaling
//! of the values; accept if the objective (cost, sheets, stock area, then Σ utilization² —
//! which rewards an emptier last sheet) is not worse. The best solution so far is always kept.
//!
//! Touching counts as a collision in jagua-rs. Parts are therefore inflated by half of
//! spacing + clearance, so two parts end up at least `spacing` apart in exact arithmetic even
//! where f32 rounding and jagua-rs's short-edge removal (and its round-join buffer, where it
//! grows a part) make its polygons a little smaller than ours; the pushes stop within one
//! clearance of contact.
//!
//! # Map
//!
//! Each file owns one concern; the solver's methods are split over several `impl Solver`
//! blocks, one per concern. Tuning constants stand beside the code they tune.
//!
//! | file | owns |
//! |---|---|
//! | `problem.rs` | the public types: [`Problem`] and its part and bin types, [`Budget`], [`Progress`], [`Solved`], [`SetupError`], and [`clearance`] |
//! | `solver.rs` | the `Solver` struct and its setup (parts and bins imported into jagua-rs), `BinData`, running work on rayon's pool |
//! | `part.rs` | `PartData`: what the solver derives per part type (oriented polygons, probes, the fail-fast surrogate and its core) |
//! | `rng.rs` | the seeded SplitMix64 generator |
//! | `edge.rs` | obstacle edges, box tests, the direction buckets |
//! | `index.rs` | a sheet's spatial indices of its edges: per direction bucket in boxed runs, and by grid cell |
//! | `cover.rs` | the cells wholly inside a sheet's placed parts, which prove collisions by lookup |
//! | `sheet.rs` | `SheetState`: one sheet being filled, its edge queries; opening a sheet and placing a part |
//! | `collide.rs` | the collision tests: jagua-rs's and the cover's shortcuts, deep collisions |
//! | `bottom_left.rs` | a part's bottom-left search: anchors, pushes, the score |
//! | `value.rs` | the greedy value of a pose: touching, leaning, locking, and the weights |
//! | `dock.rs` | docks and locked docks of a part against a sheet's edges, their deduplication |
//! | `slots.rs` | the locked docks' slots, searched by level for those meeting a box |
//! | `check.rs` | whether a candidate settles free: slide, jiggle, hopeless docks, the look-ahead |
//! | `candidate.rs` | the candidate type and its kinds |
//! | `queue.rs` | the candidates' queue and the pool of one fill |
//! | `refresh.rs` | valuing candidates, and keeping them current after each placement |
//! | `construct.rs` | the greedy fill of one sheet and its window of part types |
//! | `stock.rs` | which sheets take the copies: open ones, new ones from stock, a smaller last one |
//! | `improve.rs` | [`solve`]: the first layout, the improvement loop and the objective |
//! | `tests/` | the tests, one file per concern, and the problems they share (`tests/mod.rs`) |

mod bottom_left;
mod candidate;
mod check;
mod collide;
mod construct;
mod cover;
mod dock;
mod edge;
mod improve;
mod index;
mod part;
mod problem;
mod queue;
mod refresh;
mod rng;
mod sheet;
mod slots;
mod solver;
mod stock;
mod value;

#[cfg(test)]
mod tests;

pub use improve::solve;
pub use problem::{
    clearance, BinType, Budget, Orientation, PartType, Problem, Progress, SetupError, Solved,
};
