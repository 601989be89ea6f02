//! plateshell turns a freeform double-curved surface and a 2D ornament into a buildable shell of
//! planar plates, and then into what a workshop needs.
//!
//! The module tree is the pipeline (see `DESIGN.md` §1):
//!
//! ```text
//! Job (TOML) ─► Surface ─► Seeds ─► Triangulation ─► PanelMesh ─► Plates ─► Gate ─► Layout ─► outputs
//!   job/        surface/   ornament/   planarize/      planarize/   fabricate/ fabricate/ nest/ export/
//! ```
//!
//! Each stage owns its option types (`surface::options`, …, `export::options`); [`job`] parses
//! the TOML into them and checks them. A module uses only its own layer and lower ones
//! (`docs/architecture.md`; `tests/architecture.rs` keeps it so).
//!
//! The crate root is the front door: [`load`] or [`parse`] a job, [`run`] it, [`write_outputs`].
//! Each stage's own types and entry points are in its namespace ([`surface`], [`planarize`],
//! [`fabricate`], [`nest`], [`export`], …); what a stage builds them from is crate-private.
//!
//! Every stage is a pure function from one plain, serde-serializable data type to the next; I/O
//! lives only in [`job`] (reading) and [`export`] (writing). [`pipeline`] runs the stages.
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]
// `!(x > tol)` is this crate's idiom for "not safely above tol, NaN included": every guard on a
// user-controlled number must reject NaN, which `x <= tol` silently lets through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod diagnostics;
pub mod export;
pub mod fabricate;
pub mod geom;
pub mod job;
pub mod labels;
pub mod nest;
pub mod ornament;
pub mod pipeline;
pub mod planarize;
pub mod repair;
pub mod surface;

pub use diagnostics::{Diagnostic, Level};
pub use job::{load, parse, Job, JobError};
pub use pipeline::{run, write_outputs, Options, Outcome, PipelineError, Stop};
