//! The job file: schema (serde, `deny_unknown_fields` everywhere), defaults, validation and
//! conversion to internal units, and the starter templates of `plateshell init`.
//!
//! Reading happens here and only here: the TOML itself and the files it names (a NURBS JSON, a
//! seeds CSV). [`load`] returns a [`Job`] whose lengths are all mm and whose uv values are
//! internal uv (see [`crate::surface`]), so no later stage ever converts a unit.

mod error;
mod fabricate;
pub(crate) mod limits;
mod nest;
pub(crate) mod nurbs_file;
mod ornament;
mod output;
mod planarize;
pub(crate) mod seeds_file;
mod surface;
pub(crate) mod templates;

pub use error::{Invalid, JobError};
pub use fabricate::*;
pub use nest::*;
pub use ornament::*;
pub use output::*;
pub use planarize::*;
pub use surface::*;
pub use templates::{names as template_names, template, Template, TEMPLATES};

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Length unit of `[surface]` and `[ornament]` lengths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Millimetres.
    Mm,
    /// Centimetres.
    Cm,
    /// Metres (the default: architects model shells in metres).
    #[default]
    M,
}

impl Units {
    /// Millimetres per unit.
    pub fn to_mm(self) -> f64 {
        match self {
            Units::Mm => 1.0,
            Units::Cm => 10.0,
            Units::M => 1000.0,
        }
    }

    /// The name as written in the job (`"mm"`, `"cm"`, `"m"`).
    pub fn name(self) -> &'static str {
        match self {
            Units::Mm => "mm",
            Units::Cm => "cm",
            Units::M => "m",
        }
    }
}

/// `[job]`: project metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobMeta {
    /// Project name, used in titles and file metadata.
    #[serde(default = "default_name")]
    pub name: String,
    /// Length unit of `[surface]` and `[ornament]`.
    #[serde(default)]
    pub units: Units,
}

fn default_name() -> String {
    "plateshell job".to_string()
}

impl Default for JobMeta {
    fn default() -> Self {
        JobMeta {
            name: default_name(),
            units: Units::default(),
        }
    }
}

/// A whole job as written in the TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobFile {
    /// `[job]`.
    #[serde(default)]
    pub job: JobMeta,
    /// `[surface]` (required).
    pub surface: SurfaceSpec,
    /// `[ornament]`.
    #[serde(default)]
    pub ornament: OrnamentSpec,
    /// `[planarize]`.
    #[serde(default)]
    pub planarize: PlanarizeSpec,
    /// `[fabricate]`; without it the run stops after the panels.
    #[serde(default)]
    pub fabricate: Option<FabricateSpec>,
    /// `[nest]`; without it the plates are not nested.
    #[serde(default)]
    pub nest: Option<NestSpec>,
    /// `[output]`.
    #[serde(default)]
    pub output: OutputSpec,
}

/// A validated job in internal units (lengths mm, internal uv), with its side files read.
#[derive(Debug, Clone)]
pub struct Job {
    /// The job file it came from.
    pub path: PathBuf,
    /// Every file the job was read from: the job file and its side files (NURBS JSON, seeds
    /// CSV). An output folder may never hold one of them.
    pub inputs: Vec<PathBuf>,
    /// `[job]`.
    pub meta: JobMeta,
    /// The surface, ready to build.
    pub surface: ResolvedSurface,
    /// The ornament, ready to generate seeds.
    pub ornament: ResolvedOrnament,
    /// `[planarize]`, validated.
    pub planarize: PlanarizeSpec,
    /// `[fabricate]`, validated; `None` when the job has no such section.
    pub fabricate: Option<Fabrication>,
    /// `[output]`, validated.
    pub output: OutputSpec,
    /// `[nest]`, validated; `None` when the job has no such section.
    pub nest: Option<Nesting>,
}

/// Reads, parses, validates and resolves the job at `path`.
pub fn load(path: &Path) -> Result<Job, JobError> {
    let text = std::fs::read_to_string(path).map_err(|source| JobError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses and resolves job text; `path` names the file in errors and anchors relative paths.
pub fn parse(text: &str, path: &Path) -> Result<Job, JobError> {
    let file: JobFile = toml::from_str(text).map_err(|e| JobError::syntax(path, text, &e))?;
    resolve(file, path)
}

/// Parses and validates NURBS JSON text (the format of `[surface] file`) into the surface,
/// control points scaled by `len_mm` (mm per job unit); `path` names the file in errors.
pub fn parse_nurbs(
    text: &str,
    path: &Path,
    len_mm: f64,
) -> Result<crate::surface::Nurbs, JobError> {
    nurbs_file::NurbsFile::parse(text, path)?.to_surface(len_mm, path)
}

/// Parses seeds CSV text (the format of `[ornament] points`) into (1-based line, uv) pairs in
/// job uv units; more than `max_seeds` rows is an error. `path` names the file in errors.
pub fn parse_seeds(
    text: &str,
    path: &Path,
    max_seeds: usize,
) -> Result<Vec<(usize, glam::DVec2)>, JobError> {
    seeds_file::parse(text, path, max_seeds)
}

/// Validates a parsed job file and converts it to internal units.
pub fn resolve(file: JobFile, path: &Path) -> Result<Job, JobError> {
    let base = path.parent().unwrap_or(Path::new("."));
    let invalid = |e: Invalid| JobError::invalid(path, e);
    let len = file.job.units.to_mm();
    let surface = file.surface.resolve(len, base, path)?;
    let ornament = file.ornament.resolve(len, &surface, base, path)?;
    let planarize = file.planarize.resolve(len).map_err(invalid)?;
    let fabricate = match &file.fabricate {
        Some(f) => Some(f.resolve().map_err(invalid)?),
        None => None,
    };
    let nest = match &file.nest {
        Some(_) if fabricate.is_none() => {
            return Err(invalid(Invalid::new(
                "nest",
                "(without [fabricate])",
                "the plates are what is nested: add [fabricate] with a material, or leave out \
                 [nest]",
            )))
        }
        Some(n) => Some(n.resolve(fabricate.as_ref()).map_err(invalid)?),
        None => None,
    };
    file.output.validate().map_err(invalid)?;
    let inputs = std::iter::once(path.to_path_buf())
        .chain(file.surface.file.as_deref().map(|f| base.join(f)))
        .chain(file.ornament.points.as_deref().map(|f| base.join(f)))
        .collect();
    Ok(Job {
        path: path.to_path_buf(),
        inputs,
        meta: file.job,
        surface,
        ornament,
        planarize,
        fabricate,
        nest,
        output: file.output,
    })
}
