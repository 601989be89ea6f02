//! What the fabricate stage takes from the job: the material, the reference face, the joint,
//! the grain rule and the machine limits, validated (`Fabrication`).

use serde::{Deserialize, Serialize};

/// Where the seeds' tangent planes sit in the plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Reference {
    /// The tangent planes are the outer faces; plates grow along −n (the default).
    #[default]
    Outer,
    /// The tangent planes are the mid-planes.
    Mid,
    /// The tangent planes are the inner faces; plates grow along +n.
    Inner,
}

impl Reference {
    /// Depth of the reference plane below the outer face, as a fraction of the thickness.
    pub fn depth(self) -> f64 {
        match self {
            Reference::Outer => 0.0,
            Reference::Mid => 0.5,
            Reference::Inner => 1.0,
        }
    }

    /// The job-file name.
    pub fn name(self) -> &'static str {
        match self {
            Reference::Outer => "outer",
            Reference::Mid => "mid",
            Reference::Inner => "inner",
        }
    }
}

/// How plate edges are cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Joint {
    /// Each side face lies in the bisector plane of the two plates: a perfect mitre (default).
    #[default]
    Mitre,
    /// Every side is cut perpendicular to the plate (what a laser can do); plates are prisms.
    Square,
}

impl Joint {
    /// The job-file name.
    pub fn name(self) -> &'static str {
        match self {
            Joint::Mitre => "mitre",
            Joint::Square => "square",
        }
    }
}

/// The direction the x axis of each panel's unrolled frame follows (the CLT top layer's grain).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Grain {
    /// The panel's longest outer edge (the default: long parts lie along long sheets).
    #[default]
    LongestEdge,
    /// The principal direction of the larger curvature at the seed.
    T1,
    /// The principal direction of the smaller curvature at the seed.
    T2,
    /// The u iso-line direction S_u at the seed.
    U,
    /// The v iso-line direction S_v at the seed.
    V,
    /// `grain_direction`, a global direction projected onto each panel.
    Direction,
}

/// A board material: thickness, layup, density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// One line for humans.
    #[serde(default)]
    pub description: String,
    /// Board thickness, mm.
    pub thickness_mm: f64,
    /// Layer thicknesses, outer face first; they sum to `thickness_mm`.
    #[serde(default)]
    pub layers_mm: Vec<f64>,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Whether the layup is the same read from either face (mirrored parts allowed).
    #[serde(default)]
    pub symmetric: bool,
}

/// `[fabricate]` validated, with the material resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fabrication {
    /// The material's name (`custom` without a preset).
    pub material_name: String,
    /// The material.
    pub material: Material,
    /// Where the tangent planes sit.
    pub reference: Reference,
    /// Mitre or square edges.
    pub joint: Joint,
    /// Grain rule.
    pub grain: Grain,
    /// Unit global grain direction (only for [`Grain::Direction`]).
    pub grain_direction: Option<[f64; 3]>,
    /// Largest allowed bevel, degrees.
    pub max_bevel_deg: f64,
    /// Shortest allowed edge, mm.
    pub min_edge_mm: f64,
    /// Smallest allowed inner angle, degrees.
    pub min_angle_deg: f64,
    /// Square joints: the widest gap or overlap allowed at the inner face, mm.
    pub max_gap_mm: f64,
    /// Geometry scale factor.
    pub scale: f64,
}

impl Fabrication {
    /// Plate thickness, mm.
    pub fn thickness(&self) -> f64 {
        self.material.thickness_mm
    }
}
