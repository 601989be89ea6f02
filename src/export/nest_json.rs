//! `DIR/nest.json` (the plates' [`crate::nest::Layout`]) and `DIR/solution.json` (a jagua-rs
//! `ExtBPSolution` from `plateshell nest`). Both pretty-printed, floats at full precision.

use crate::nest::Layout;
use jagua_rs::probs::bpp::io::ext_repr::ExtBPSolution;
use std::io::Write;

/// The `format` tag of nest.json.
pub const NEST_FORMAT: &str = "plateshell-nest";

#[derive(serde::Serialize)]
struct NestFile<'a> {
    format: &'static str,
    version: u32,
    #[serde(flatten)]
    layout: &'a Layout,
}

/// Writes nest.json. `time_s` is left out so that reruns are byte-identical; report.json
/// carries it.
pub fn write_nest_json(out: &mut dyn Write, layout: &Layout) -> std::io::Result<()> {
    let mut layout = layout.clone();
    layout.summary.time_s = 0.0;
    let file = NestFile {
        format: NEST_FORMAT,
        version: 1,
        layout: &layout,
    };
    serde_json::to_writer_pretty(&mut *out, &file)?;
    out.write_all(b"\n")
}

/// Writes solution.json in jagua-rs's `ExtBPSolution` form.
pub fn write_solution_json(out: &mut dyn Write, solution: &ExtBPSolution) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, solution)?;
    out.write_all(b"\n")
}
