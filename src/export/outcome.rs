//! What a run produced, stage by stage: the data the report, the model and the command summary
//! read.

use crate::diagnostics::{has_errors, Diagnostic};
use crate::fabricate::gate::Gate;
use crate::fabricate::Plates;
use crate::nest::Layout;
use crate::ornament::SeedSet;
use crate::planarize::{NeighbourStrategy, Planarized};
use crate::repair::RepairReport;
use crate::surface::SurfaceSummary;

/// Everything the stages produced.
#[derive(Debug)]
pub struct Outcome {
    /// The job's name.
    pub name: String,
    /// What the job itself deserves a word on (texts the PDF cannot show, implausible sizes).
    pub job_diagnostics: Vec<Diagnostic>,
    /// The neighbour strategy used.
    pub strategy: NeighbourStrategy,
    /// Bounding box and curvature figures of the surface over its domain.
    pub surface: SurfaceSummary,
    /// The seeds.
    pub seeds: SeedSet,
    /// The panels and their quality.
    pub planarized: Planarized,
    /// What `[planarize] repair` did, when the job asks for it.
    pub repair: Option<RepairReport>,
    /// The plates, when the job has `[fabricate]`.
    pub plates: Option<Plates>,
    /// Which panels can be built (both faces of the plates, or the panels without them).
    pub gate: Gate,
    /// The nesting, when the job has `[fabricate]` and `[nest]` and the run goes that far.
    pub layout: Option<Layout>,
    /// Wall time per stage, ms.
    pub timings: Vec<(&'static str, f64)>,
}

impl Outcome {
    /// Every diagnostic of every stage, in stage order.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut all = self.job_diagnostics.clone();
        all.extend(self.seeds.diagnostics.iter().cloned());
        all.extend(self.planarized.mesh.diagnostics.iter().cloned());
        if let Some(r) = &self.repair {
            all.extend(r.diagnostics.iter().cloned());
        }
        if let Some(p) = &self.plates {
            all.extend(p.diagnostics.iter().cloned());
        }
        all.extend(self.gate.diagnostic());
        if let Some(l) = &self.layout {
            all.extend(l.diagnostics.iter().cloned());
        }
        all
    }

    /// Whether any stage reported an error-level diagnostic.
    pub fn has_errors(&self) -> bool {
        has_errors(&self.diagnostics())
    }
}
