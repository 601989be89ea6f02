//! `report.json`: counts, the surface summary, quality figures, diagnostics and (on request)
//! timings. Deterministic unless timings are asked for.

use crate::diagnostics::Diagnostic;
use crate::pipeline::Outcome;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{self, Write};

/// The format name written into every report.json.
pub const REPORT_FORMAT: &str = "plateshell-report";

#[derive(Serialize)]
struct ReportOut<'a> {
    format: &'static str,
    version: u32,
    name: &'a str,
    neighbours: &'static str,
    counts: Counts,
    surface: &'a crate::surface::SurfaceSummary,
    quality: &'a crate::planarize::quality::Quality,
    #[serde(skip_serializing_if = "Option::is_none")]
    plates: Option<&'a crate::fabricate::PlateSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nesting: Option<serde_json::Value>,
    diagnostics: Vec<Diagnostic>,
    #[serde(skip_serializing_if = "Option::is_none")]
    timings_ms: Option<BTreeMap<&'static str, f64>>,
}

#[derive(Serialize)]
struct Counts {
    seeds: usize,
    kept_seeds: usize,
    panels: usize,
    vertices: usize,
    edges: usize,
    merged_seeds: usize,
    removed_by_region: usize,
    dropped_seeds: usize,
}

/// Writes report.json; `timings` adds the wall time per stage.
pub fn write_report(w: &mut dyn Write, outcome: &Outcome, timings: bool) -> io::Result<()> {
    let mesh = &outcome.planarized.mesh;
    let seeds = outcome.seeds.seeds.len();
    let out = ReportOut {
        format: REPORT_FORMAT,
        version: 1,
        name: &outcome.name,
        neighbours: outcome.strategy.name(),
        counts: Counts {
            seeds,
            kept_seeds: mesh.seeds.len(),
            panels: mesh.panels.len(),
            vertices: mesh.vertices.len(),
            edges: mesh.edges.len(),
            merged_seeds: outcome.seeds.merged,
            removed_by_region: outcome.seeds.removed_by_region,
            dropped_seeds: seeds - mesh.panels.len(),
        },
        surface: &outcome.surface,
        quality: &outcome.planarized.quality,
        plates: outcome.plates.as_ref().map(|p| &p.summary),
        nesting: outcome.layout.as_ref().map(|l| nesting(l, timings)),
        diagnostics: outcome.diagnostics(),
        timings_ms: timings.then(|| outcome.timings.iter().copied().collect()),
    };
    serde_json::to_writer_pretty(&mut *w, &out)?;
    w.write_all(b"\n")
}

/// The nesting figures; the search time only with `timings` (it differs between runs).
fn nesting(layout: &crate::nest::Layout, timings: bool) -> serde_json::Value {
    let mut value = serde_json::to_value(&layout.summary).unwrap_or_default();
    if let (false, serde_json::Value::Object(map)) = (timings, &mut value) {
        map.remove("time_s");
    }
    value
}
