//! `model.json`: the full geometric model, the contract of DESIGN §7 (format
//! `plateshell-model`, version 1; lengths mm, angles degrees, floats at full f64 precision).

use super::labels::{edge_label, panel_label};
use crate::diagnostics::Diagnostic;
use crate::planarize::{PanelMesh, VertexFlag, VertexKind};
use crate::surface::CurvatureClass;
use serde::Serialize;
use std::io::{self, Write};

/// The format name written into every model.json.
pub const MODEL_FORMAT: &str = "plateshell-model";
/// The contract version.
pub const MODEL_VERSION: u32 = 1;

#[derive(Serialize)]
struct ModelOut<'a> {
    format: &'static str,
    version: u32,
    name: &'a str,
    units: &'static str,
    neighbours: &'a str,
    seeds: Vec<SeedOut>,
    vertices: Vec<VertexOut<'a>>,
    panels: Vec<PanelOut<'a>>,
    edges: Vec<EdgeOut<'a>>,
    diagnostics: &'a [Diagnostic],
}

#[derive(Serialize)]
struct SeedOut {
    id: usize,
    uv: [f64; 2],
    point: [f64; 3],
    normal: [f64; 3],
    k1: f64,
    k2: f64,
    class: CurvatureClass,
}

#[derive(Serialize)]
struct VertexOut<'a> {
    id: usize,
    point: [f64; 3],
    kind: VertexKind,
    flags: &'a [VertexFlag],
}

#[derive(Serialize)]
struct PanelOut<'a> {
    id: usize,
    label: String,
    seed: usize,
    normal: [f64; 3],
    offset: f64,
    vertices: &'a [usize],
    neighbours: &'a [Option<usize>],
    boundary: bool,
}

#[derive(Serialize)]
struct EdgeOut<'a> {
    id: usize,
    label: String,
    vertices: [usize; 2],
    panels: &'a [usize],
    length: f64,
    fold: f64,
}

/// What model.json says about the job besides the mesh.
#[derive(Debug, Clone, Copy)]
pub struct ModelMeta<'a> {
    /// `[job] name`.
    pub name: &'a str,
    /// The neighbour strategy that made the mesh.
    pub neighbours: &'a str,
}

/// Writes model.json for a planarized shell (no plate fields yet).
pub fn write_model(w: &mut dyn Write, meta: ModelMeta, mesh: &PanelMesh) -> io::Result<()> {
    let out = ModelOut {
        format: MODEL_FORMAT,
        version: MODEL_VERSION,
        name: meta.name,
        units: "mm",
        neighbours: meta.neighbours,
        seeds: mesh
            .seeds
            .iter()
            .map(|s| SeedOut {
                id: s.id,
                uv: s.uv.to_array(),
                point: s.geo.point.to_array(),
                normal: s.geo.normal.to_array(),
                k1: s.geo.k1,
                k2: s.geo.k2,
                class: s.geo.class,
            })
            .collect(),
        vertices: mesh
            .vertices
            .iter()
            .map(|v| VertexOut {
                id: v.id,
                point: v.point.to_array(),
                kind: v.kind,
                flags: &v.flags,
            })
            .collect(),
        panels: mesh
            .panels
            .iter()
            .map(|p| PanelOut {
                id: p.id,
                label: panel_label(p.id),
                seed: p.seed,
                normal: p.plane.normal.to_array(),
                offset: p.plane.offset,
                vertices: &p.vertices,
                neighbours: &p.neighbours,
                boundary: p.boundary,
            })
            .collect(),
        edges: mesh
            .edges
            .iter()
            .map(|e| EdgeOut {
                id: e.id,
                label: edge_label(e.id),
                vertices: e.vertices,
                panels: &e.panels,
                length: e.length,
                fold: e.fold_deg,
            })
            .collect(),
        diagnostics: &mesh.diagnostics,
    };
    serde_json::to_writer_pretty(&mut *w, &out)?;
    w.write_all(b"\n")
}
