//! `report.json`: counts, the surface summary, quality figures, diagnostics and (on request)
//! timings. Deterministic unless timings are asked for.

use super::Outcome;
use crate::diagnostics::Diagnostic;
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
    repair: Option<&'a crate::repair::RepairReport>,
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
    /// Panels the buildability gate rejects (named by the `unbuildable-panel` error).
    unbuildable_panels: usize,
    removed_by_region: usize,
    dropped_seeds: usize,
    /// Dropped seeds that a diagnostic names: `panels + seeds_in_diagnostics +
    /// seeds_unaccounted = seeds`.
    seeds_in_diagnostics: usize,
    /// Seeds that became no panel and no diagnostic names (always 0 unless there is a bug).
    seeds_unaccounted: usize,
    /// With a layout: panels placed on exactly one sheet.
    #[serde(skip_serializing_if = "Option::is_none")]
    panels_on_sheets: Option<usize>,
    /// With a layout: unplaced panels that an error diagnostic names.
    #[serde(skip_serializing_if = "Option::is_none")]
    panels_in_diagnostics: Option<usize>,
    /// With a layout: panels on no sheet and in no error diagnostic, or on more than one
    /// sheet (always 0 unless there is a bug). `panels_on_sheets + panels_in_diagnostics +
    /// panels_unaccounted = panels`.
    #[serde(skip_serializing_if = "Option::is_none")]
    panels_unaccounted: Option<usize>,
}

/// Where the seeds and panels went (see [`Counts`]).
struct Conservation {
    seeds_in_diagnostics: usize,
    seeds_unaccounted: usize,
    /// With a layout: (on one sheet, in error diagnostics, unaccounted).
    panels: Option<(usize, usize, usize)>,
}

/// Counts where every seed and (with a layout) every panel went.
fn conservation(outcome: &Outcome) -> Conservation {
    use crate::diagnostics::Level;
    use std::collections::BTreeSet;
    let mesh = &outcome.planarized.mesh;
    let diagnostics = outcome.diagnostics();
    let as_panels: BTreeSet<usize> = mesh.panels.iter().map(|p| p.seed).collect();
    let named: BTreeSet<usize> = diagnostics
        .iter()
        .flat_map(|d| d.seeds.iter().copied())
        .collect();
    let (mut in_diagnostics, mut unaccounted) = (0, 0);
    for s in &outcome.seeds.seeds {
        if as_panels.contains(&s.id) {
            continue;
        }
        if named.contains(&s.id) {
            in_diagnostics += 1;
        } else {
            unaccounted += 1;
        }
    }
    let mut out = Conservation {
        seeds_in_diagnostics: in_diagnostics,
        seeds_unaccounted: unaccounted,
        panels: None,
    };
    let Some(layout) = &outcome.layout else {
        return out;
    };
    let n = mesh.panels.len();
    let mut on = vec![0usize; n];
    let mut stray = 0;
    for p in layout.sheets.iter().flat_map(|s| s.panels.iter()) {
        match on.get_mut(*p) {
            Some(c) => *c += 1,
            None => stray += 1,
        }
    }
    let errors: BTreeSet<usize> = diagnostics
        .iter()
        .filter(|d| d.level == Level::Error)
        .flat_map(|d| d.panels.iter().copied())
        .collect();
    let whole_run_failed = layout
        .diagnostics
        .iter()
        .any(|d| d.level == Level::Error && d.panels.is_empty());
    let (mut on_sheets, mut in_errors, mut unaccounted) = (0, 0, stray);
    for (p, &count) in on.iter().enumerate() {
        let placed = layout.placements.get(p).is_some_and(Option::is_some);
        match (count, placed) {
            (1, true) => on_sheets += 1,
            (0, false) if errors.contains(&p) || whole_run_failed => in_errors += 1,
            _ => unaccounted += 1,
        }
    }
    out.panels = Some((on_sheets, in_errors, unaccounted));
    out
}

/// Writes report.json; `timings` adds the wall time per stage.
pub fn write_report(w: &mut dyn Write, outcome: &Outcome, timings: bool) -> io::Result<()> {
    let mesh = &outcome.planarized.mesh;
    let seeds = outcome.seeds.seeds.len();
    let fate = conservation(outcome);
    let panels = fate.panels;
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
            unbuildable_panels: outcome.gate.rejected_count(),
            removed_by_region: outcome.seeds.removed_by_region,
            dropped_seeds: seeds.saturating_sub(mesh.panels.len()),
            seeds_in_diagnostics: fate.seeds_in_diagnostics,
            seeds_unaccounted: fate.seeds_unaccounted,
            panels_on_sheets: panels.map(|p| p.0),
            panels_in_diagnostics: panels.map(|p| p.1),
            panels_unaccounted: panels.map(|p| p.2),
        },
        surface: &outcome.surface,
        quality: &outcome.planarized.quality,
        repair: outcome.repair.as_ref(),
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
