//! `model.json`: the full geometric model, the contract of DESIGN §7 (format
//! `plateshell-model`, version 1; lengths mm, angles degrees, floats at full f64 precision).

use crate::diagnostics::Diagnostic;
use crate::fabricate::gate::Gate;
use crate::fabricate::{Frame, Plates};
use crate::labels::sheet_file_stem;
use crate::labels::{edge_label, panel_label, sheet_label};
use crate::nest::Layout;
use crate::planarize::{PanelMesh, VertexFlag, VertexKind};
use crate::repair::{move_of, SeedMove};
use crate::surface::CurvatureClass;
use serde::Serialize;
use serde_json::ser::Formatter;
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
    #[serde(skip_serializing_if = "Option::is_none")]
    thickness: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reference: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    joint: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    material: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    scale: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sheets: Option<Vec<SheetOut>>,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    ornament_uv: Option<[f64; 2]>,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    inner: Option<[f64; 3]>,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    bevel: Option<&'a [f64]>,
    boundary: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    frame: Option<FrameOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outline: Option<Vec<[f64; 2]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    inner_outline: Option<Vec<[f64; 2]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sheet: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    placement: Option<PlacementOut>,
    /// Why the panel cannot be built (then it is on no sheet and in no cut file).
    #[serde(skip_serializing_if = "Option::is_none")]
    rejected: Option<String>,
}

#[derive(Serialize)]
struct PlacementOut {
    x: f64,
    y: f64,
    rotation: f64,
    mirrored: bool,
}

#[derive(Serialize)]
struct SheetOut {
    id: usize,
    name: String,
    label: String,
    stock: String,
    width: f64,
    length: f64,
}

#[derive(Serialize)]
struct FrameOut {
    origin: [f64; 3],
    x: [f64; 3],
    y: [f64; 3],
}

impl From<&Frame> for FrameOut {
    fn from(f: &Frame) -> Self {
        FrameOut {
            origin: f.origin.to_array(),
            x: f.x.to_array(),
            y: f.y.to_array(),
        }
    }
}

#[derive(Serialize)]
struct EdgeOut<'a> {
    id: usize,
    label: String,
    vertices: [usize; 2],
    panels: &'a [usize],
    length: f64,
    fold: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    bevel: Option<f64>,
}

/// What model.json says about the job besides the mesh.
#[derive(Debug, Clone, Copy)]
pub struct ModelMeta<'a> {
    /// `[job] name`.
    pub name: &'a str,
    /// The neighbour strategy that made the mesh.
    pub neighbours: &'a str,
    /// Which panels can be built: the others carry their reason as `rejected`.
    pub gate: &'a Gate,
    /// Every stage's diagnostics.
    pub diagnostics: &'a [Diagnostic],
    /// The seeds the repair moved, ascending by id: each one's ornament uv beside the uv used.
    pub moves: &'a [SeedMove],
}

fn flat(points: &[glam::DVec2]) -> Vec<[f64; 2]> {
    points.iter().map(|p| p.to_array()).collect()
}

/// Writes model.json: the planarized shell, with the plate fields when `plates` is given (its
/// scaled mesh, whose points are on the outer face, replaces `mesh`) and the sheets and
/// placements when `layout` is.
pub fn write_model(
    w: &mut dyn Write,
    meta: ModelMeta,
    mesh: &PanelMesh,
    plates: Option<&Plates>,
    layout: Option<&Layout>,
) -> io::Result<()> {
    let mesh = plates.map_or(mesh, |p| &p.mesh);
    let out = ModelOut {
        format: MODEL_FORMAT,
        version: MODEL_VERSION,
        name: meta.name,
        units: "mm",
        neighbours: meta.neighbours,
        thickness: plates.map(|p| p.thickness),
        reference: plates.map(|p| p.spec.reference.name()),
        joint: plates.map(|p| p.spec.joint.name()),
        material: plates.map(|p| p.spec.material_name.as_str()),
        scale: plates.map(|p| p.spec.scale),
        sheets: layout.map(|l| {
            l.sheets
                .iter()
                .map(|s| SheetOut {
                    id: s.id,
                    name: sheet_file_stem(s.id),
                    label: sheet_label(s.id),
                    stock: s.name.clone(),
                    width: s.width_mm,
                    length: s.length_mm,
                })
                .collect()
        }),
        seeds: mesh
            .seeds
            .iter()
            .map(|s| SeedOut {
                id: s.id,
                uv: s.uv.to_array(),
                ornament_uv: move_of(meta.moves, s.id).map(|m| m.ornament_uv.to_array()),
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
                inner: plates.map(|p| p.inner[v.id].to_array()),
                kind: v.kind,
                flags: &v.flags,
            })
            .collect(),
        panels: mesh
            .panels
            .iter()
            .map(|p| {
                let plate = plates.map(|pl| &pl.plates[p.id]);
                let placed = layout.and_then(|l| l.placements.get(p.id).copied().flatten());
                PanelOut {
                    id: p.id,
                    label: panel_label(p.id),
                    seed: p.seed,
                    normal: p.plane.normal.to_array(),
                    offset: p.plane.offset,
                    vertices: &p.vertices,
                    neighbours: &p.neighbours,
                    bevel: plate.map(|pl| pl.bevels.as_slice()),
                    boundary: p.boundary,
                    frame: plate.map(|pl| FrameOut::from(&pl.frame)),
                    outline: plate.map(|pl| flat(&pl.outline)),
                    inner_outline: plate.map(|pl| flat(&pl.inner_outline)),
                    sheet: placed.map(|pl| pl.sheet),
                    placement: placed.map(|pl| PlacementOut {
                        x: pl.x,
                        y: pl.y,
                        rotation: pl.rotation_deg,
                        mirrored: pl.mirrored,
                    }),
                    rejected: meta.gate.reason(p.id).map(|r| r.to_string()),
                }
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
                bevel: plates.map(|p| p.edges[e.id].bevel_deg),
            })
            .collect(),
        diagnostics: meta.diagnostics,
    };
    // The serializer writes token by token: into a buffer of its own, a concrete writer whose
    // small writes inline, rather than through `w`'s dynamic calls.
    let mut buffered = io::BufWriter::with_capacity(MODEL_BUFFER_BYTES, &mut *w);
    let mut ser = serde_json::Serializer::with_formatter(&mut buffered, LeafArrays::default());
    out.serialize(&mut ser)?;
    buffered.write_all(b"\n")?;
    buffered.flush()
}

/// The serializer's own buffer: large enough that `w` sees few, large writes.
const MODEL_BUFFER_BYTES: usize = 1 << 16;

/// Pretty JSON (two-space indent, as `to_writer_pretty`) except that an array of scalars or of
/// such arrays stays on one line: `"point": [1.5, 2.0, 3.25]`, `"outline": [[0.0, 1.0], …]`.
/// One number per line would make model.json much larger for the same values and digits.
#[derive(Debug, Default)]
struct LeafArrays {
    /// Object and block-array nesting depth.
    indent: usize,
    /// Per open array: whether its items are objects (one per line), once known.
    arrays: Vec<Option<bool>>,
    /// An array item has begun (first?) but the layout waits for what the item is.
    pending: Option<bool>,
    /// Whether the current object has a key yet.
    has_key: bool,
}

impl LeafArrays {
    fn newline<W: ?Sized + Write>(&self, w: &mut W) -> io::Result<()> {
        /// A newline and 16 levels of indentation, far deeper than model.json nests.
        const LINE: &[u8] = b"\n                                ";
        match LINE.get(..1 + 2 * self.indent) {
            Some(line) => w.write_all(line),
            None => {
                w.write_all(b"\n")?;
                w.write_all(&b"  ".repeat(self.indent))
            }
        }
    }

    /// Lays out the pending array item now that it is known to be an object or not.
    fn resolve<W: ?Sized + Write>(&mut self, w: &mut W, object: bool) -> io::Result<()> {
        let Some(first) = self.pending.take() else {
            return Ok(());
        };
        let block = match self.arrays.last_mut() {
            Some(Some(b)) => *b,
            Some(slot) => {
                *slot = Some(object);
                if object {
                    self.indent += 1;
                }
                object
            }
            None => object,
        };
        if !first {
            w.write_all(b",")?;
        }
        if block {
            self.newline(w)
        } else if first {
            Ok(())
        } else {
            w.write_all(b" ")
        }
    }
}

macro_rules! resolved {
    ($($name:ident($t:ty)),* $(,)?) => {
        $(
            fn $name<W: ?Sized + Write>(&mut self, w: &mut W, value: $t) -> io::Result<()> {
                self.resolve(w, false)?;
                serde_json::ser::CompactFormatter.$name(w, value)
            }
        )*
    };
}

impl Formatter for LeafArrays {
    resolved!(
        write_bool(bool),
        write_i8(i8),
        write_i16(i16),
        write_i32(i32),
        write_i64(i64),
        write_i128(i128),
        write_u8(u8),
        write_u16(u16),
        write_u32(u32),
        write_u64(u64),
        write_u128(u128),
        write_f32(f32),
        write_f64(f64),
        write_number_str(&str),
        write_byte_array(&[u8]),
        write_raw_fragment(&str),
    );

    fn write_null<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.resolve(w, false)?;
        w.write_all(b"null")
    }

    fn begin_string<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.resolve(w, false)?;
        w.write_all(b"\"")
    }

    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.resolve(w, false)?;
        self.arrays.push(None);
        w.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        if let Some(Some(true)) = self.arrays.pop() {
            self.indent -= 1;
            self.newline(w)?;
        }
        w.write_all(b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(&mut self, _: &mut W, first: bool) -> io::Result<()> {
        self.pending = Some(first);
        Ok(())
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.resolve(w, true)?;
        self.indent += 1;
        self.has_key = false;
        w.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.indent -= 1;
        if self.has_key {
            self.newline(w)?;
        }
        self.has_key = true;
        w.write_all(b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.has_key = true;
        if !first {
            w.write_all(b",")?;
        }
        self.newline(w)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }
}
