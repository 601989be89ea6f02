//! What the planarize stage takes from the job: the neighbour strategy, its parameters and the
//! boundary cut planes (the `[planarize]` schema itself: serde reads the job file straight into
//! these types, and `job` validates and converts them to mm).

use serde::{Deserialize, Serialize};

/// Which tangent planes are intersected (DESIGN §4 "Neighbours").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NeighbourStrategy {
    /// Delaunay of the uv parameters (the baseline the paper criticises).
    Uv,
    /// `uv`, then in-circle flips in each quad's tangent plane (isotropic, "spatial").
    Tangent,
    /// The paper's literal per-seed method: each seed triangulates its own scaled 2-ring.
    Paper,
    /// `uv`, then in-circle flips in the |II| metric averaged over each quad.
    Curvature,
    /// `curvature`, then flips of folded dual edges between elliptic seeds (default).
    #[default]
    Exact,
}

impl NeighbourStrategy {
    /// All strategies, in the order `check --compare` prints them.
    pub const ALL: [NeighbourStrategy; 5] = [
        NeighbourStrategy::Uv,
        NeighbourStrategy::Tangent,
        NeighbourStrategy::Paper,
        NeighbourStrategy::Curvature,
        NeighbourStrategy::Exact,
    ];

    /// The job-file name.
    pub fn name(self) -> &'static str {
        match self {
            NeighbourStrategy::Uv => "uv",
            NeighbourStrategy::Tangent => "tangent",
            NeighbourStrategy::Paper => "paper",
            NeighbourStrategy::Curvature => "curvature",
            NeighbourStrategy::Exact => "exact",
        }
    }
}

/// A side of the uv domain (or of the ornament region) that a cut plane closes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// u = u0.
    U0,
    /// u = u1.
    U1,
    /// v = v0.
    V0,
    /// v = v1.
    V1,
    /// The border of `[ornament] region`.
    Region,
}

impl Side {
    /// The job-file name.
    pub fn name(self) -> &'static str {
        match self {
            Side::U0 => "u0",
            Side::U1 => "u1",
            Side::V0 => "v0",
            Side::V1 => "v1",
            Side::Region => "region",
        }
    }
}

/// How a side's cut plane is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CutKind {
    /// `fit` where the side's boundary curve is planar (within
    /// [`super::boundary::PLANAR_SIDE_REL`] of the surface's size), else `normal` (the default).
    #[default]
    Auto,
    /// Least-squares plane of the side's boundary curve.
    Fit,
    /// One plane per border panel that follows the border: through the border curve where the
    /// panel meets it, containing the surface normal there (a ruled border).
    Normal,
    /// Horizontal plane at `z`, or at the side's lowest point.
    Ground,
    /// The plane through `point` with `normal`.
    Plane,
}

/// `[[planarize.cut]]`: overrides the cut plane of one side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutSpec {
    /// The side.
    pub side: Side,
    /// How the plane is chosen.
    #[serde(default)]
    pub kind: CutKind,
    /// `ground`: the height (job units; mm once resolved). Default: the side's lowest z.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// `plane`: a point on it (job units; mm once resolved).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<[f64; 3]>,
    /// `plane`: its normal (any length but zero; its sign does not matter, the inside is the
    /// side holding the surface).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f64; 3]>,
}

/// Default `anisotropy_clamp`: the smaller |κ| is raised to at least 5 % of the larger, so the
/// |II| metric never stretches a neighbourhood more than √20 ≈ 4.5 : 1 (a parabolic-cylinder
/// region would otherwise pull neighbours from arbitrarily far along its rulings).
pub const DEFAULT_ANISOTROPY_CLAMP: f64 = 0.05;
/// Default `far_factor`: a TPI vertex farther than 4 seed spacings from its seeds is flagged;
/// on a smooth surface vertices sit within about one spacing of their seeds.
pub const DEFAULT_FAR_FACTOR: f64 = 4.0;
/// Default cap on flip rounds; each round visits every edge once. Flip sequences on the
/// samples settle in well under ten rounds.
pub const DEFAULT_MAX_FLIP_ROUNDS: usize = 100;

/// `[planarize]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarizeSpec {
    /// Neighbour strategy.
    #[serde(default)]
    pub neighbours: NeighbourStrategy,
    /// Smaller |κ| clamped to at least this fraction of the larger, in (0, 1].
    #[serde(default = "default_clamp")]
    pub anisotropy_clamp: f64,
    /// Flag vertices farther than this many seed spacings from their seeds (> 1).
    #[serde(default = "default_far")]
    pub far_factor: f64,
    /// Cap on flip rounds (≥ 1).
    #[serde(default = "default_rounds")]
    pub max_flip_rounds: usize,
    /// Cut plane overrides, at most one per side.
    #[serde(default)]
    pub cut: Vec<CutSpec>,
    /// `repair`: move seeds (or remove a few) until every panel can be built; off by default.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "repair_setting"
    )]
    pub repair: Option<RepairSpec>,
}

/// Default `max_move`: a repair moves a seed at most 0.35 seed spacings (3D, on the surface)
/// from where the ornament put it: far enough to step off a parabolic line or out of a
/// near-co-circular quad, near enough that the ornament stays recognisable.
pub const DEFAULT_MAX_MOVE: f64 = 0.35;
/// Default `max_removed`: at most 1 % of the seeds may be removed where no move helps.
pub const DEFAULT_MAX_REMOVED: f64 = 0.01;

/// `[planarize] repair = { max_move, max_removed }` (or `repair = true` for the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepairSpec {
    /// The farthest a seed moves from its ornament position, in seed spacings (3D distance).
    #[serde(default = "default_max_move")]
    pub max_move: f64,
    /// The largest fraction of the seeds that may be removed.
    #[serde(default = "default_max_removed")]
    pub max_removed: f64,
}

impl Default for RepairSpec {
    fn default() -> Self {
        RepairSpec {
            max_move: DEFAULT_MAX_MOVE,
            max_removed: DEFAULT_MAX_REMOVED,
        }
    }
}

fn default_max_move() -> f64 {
    DEFAULT_MAX_MOVE
}
fn default_max_removed() -> f64 {
    DEFAULT_MAX_REMOVED
}

/// `repair` is a switch (`true` = the defaults, `false` = off) or a table of its settings.
mod repair_setting {
    use super::RepairSpec;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Deserialize)]
    #[serde(
        untagged,
        expecting = "planarize.repair must be true, false or a table { max_move, max_removed }"
    )]
    enum Setting {
        Switch(bool),
        Table(RepairSpec),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<RepairSpec>, D::Error> {
        Ok(match Setting::deserialize(d)? {
            Setting::Switch(on) => on.then(RepairSpec::default),
            Setting::Table(spec) => Some(spec),
        })
    }

    pub fn serialize<S: Serializer>(spec: &Option<RepairSpec>, s: S) -> Result<S::Ok, S::Error> {
        spec.serialize(s)
    }
}

fn default_clamp() -> f64 {
    DEFAULT_ANISOTROPY_CLAMP
}
fn default_far() -> f64 {
    DEFAULT_FAR_FACTOR
}
fn default_rounds() -> usize {
    DEFAULT_MAX_FLIP_ROUNDS
}

impl Default for PlanarizeSpec {
    fn default() -> Self {
        PlanarizeSpec {
            neighbours: NeighbourStrategy::default(),
            anisotropy_clamp: DEFAULT_ANISOTROPY_CLAMP,
            far_factor: DEFAULT_FAR_FACTOR,
            max_flip_rounds: DEFAULT_MAX_FLIP_ROUNDS,
            cut: Vec::new(),
            repair: None,
        }
    }
}
