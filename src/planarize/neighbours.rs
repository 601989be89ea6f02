//! Neighbour choice: which tangent planes are intersected (DESIGN §4 "Neighbours").
//!
//! [`build`] turns the seeds into a [`Neighbourhood`]: one global triangulation for `uv`,
//! `tangent`, `curvature` and `exact`, one local fan per seed for `paper`. The global strategies
//! all start from the Delaunay triangulation of the uv parameters (spade), copied into compact
//! half-edge arrays ([`halfedge`]) and improved by Lawson flips with a strategy-specific
//! predicate ([`flips`]): the in-circle test in each quad's tangent plane (`tangent`), in the
//! |II| metric ([`metric`], `curvature`), and then the folded-dual-edge test between elliptic
//! seeds ([`folded`], `exact`). [`paper`] is the literal per-seed method of the paper.
//!
//! Every topological decision is an exact predicate (`robust::orient2d`, `robust::incircle`) on
//! coordinates computed in f64; flips keep every triangle counter-clockwise in uv (a flip is
//! only made on a quad that is strictly convex in uv), so the result is always a valid
//! triangulation of the uv point set.

mod adjacency;
mod flips;
mod folded;
mod halfedge;
mod metric;
mod paper;
#[cfg(test)]
mod tests;
mod untangle;

pub use adjacency::Adjacency;
pub use halfedge::Twins;
pub use untangle::PanelGeometry;

use super::NeighbourStrategy;
use crate::planarize::SeedPoint;
use serde::{Deserialize, Serialize};

/// One global triangulation of the seeds: triangles as indices into the seed slice,
/// counter-clockwise in uv.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Triangulation {
    /// Triangles (i, j, k), counter-clockwise in uv.
    pub triangles: Vec<[usize; 3]>,
}

/// The neighbours of one seed in the `paper` strategy: its own local triangulation's ring.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeedFan {
    /// Neighbour indices (into the seed slice) counter-clockwise around the seed, seen from its
    /// normal's tip.
    pub ring: Vec<usize>,
    /// Whether the ring closes around the seed (false for seeds on the hull).
    pub closed: bool,
}

/// A seed's fan in a global triangulation: ring neighbours in uv-ccw order, the triangle
/// slot between consecutive ones, and whether the ring closes. An open fan runs from its
/// clockwise-most to its counter-clockwise-most neighbour and has one more ring neighbour than
/// triangles. The default, empty fan is that of a seed in no triangle.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct TriangleFan {
    /// Ring neighbours (seed indices).
    pub ring: Vec<usize>,
    /// Triangle slots between ring[k] and ring[k + 1].
    pub tris: Vec<usize>,
    /// Whether the ring closes around the seed.
    pub closed: bool,
}

/// The result of a neighbour strategy.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Neighbourhood {
    /// `uv`, `tangent`, `curvature`, `exact`: one consistent triangulation.
    Global(Triangulation),
    /// `paper`: one local fan per seed (pairs may be one-sided).
    PerSeed(Vec<SeedFan>),
}

/// What one flip phase did.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PhaseStats {
    /// `tangent`, `curvature` or `folded`.
    pub phase: String,
    /// Edges flipped.
    pub flips: usize,
    /// Rounds used; round r re-tests the outer edges of the quads flipped in round r − 1.
    pub rounds: usize,
    /// Whether the last allowed round still flipped edges (the result may not have settled;
    /// raise `max_flip_rounds`).
    pub round_cap_hit: bool,
    /// Edges whose test was skipped because it is ill-conditioned (three nearly dependent
    /// tangent planes, a degenerate metric).
    pub skipped_degenerate: usize,
    /// Hull triangles taken out (`untangle` only): their third seed joins the hull.
    pub peeled: usize,
}

/// What [`build`] did: per-phase flip counts and, for `paper`, the one-sided neighbour pairs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct NeighbourStats {
    /// The strategy used.
    pub strategy: NeighbourStrategy,
    /// Flip phases in the order they ran (empty for `uv` and `paper`).
    pub phases: Vec<PhaseStats>,
    /// Total flips over all phases.
    pub flips: usize,
    /// Whether any phase hit the round cap.
    pub round_cap_hit: bool,
    /// `paper`: number of one-sided pairs (j in ring(i) but i not in ring(j)); 0 otherwise.
    pub one_sided_pairs: usize,
    /// `paper`: the one-sided pairs [i, j] as seed indices, sorted.
    pub one_sided: Vec<[usize; 2]>,
}

/// Why the seeds cannot be triangulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NeighbourError {
    /// Fewer than three seeds: no triangle exists. Enlarge the ornament (more cells, a larger
    /// region) or check `[[ornament.adjust]]` removals.
    #[error(
        "only {count} seed(s): a shell needs at least three; add cells or seeds to the ornament"
    )]
    TooFewSeeds {
        /// Number of seeds given.
        count: usize,
    },
    /// Every seed lies on one line in uv, so no triangle exists. Use a two-dimensional lattice
    /// (`cells` with both counts ≥ 2) or add a seed off the line.
    #[error(
        "all {count} seeds are collinear in uv (from seed {first_id} at ({}, {}) to seed {last_id} \
         at ({}, {})); the ornament needs seeds off this line",
        first_uv[0], first_uv[1], last_uv[0], last_uv[1]
    )]
    Collinear {
        /// Number of seeds.
        count: usize,
        /// Id of the seed with the smallest (u, v).
        first_id: usize,
        /// Its uv.
        first_uv: [f64; 2],
        /// Id of the seed with the largest (u, v).
        last_id: usize,
        /// Its uv.
        last_uv: [f64; 2],
    },
    /// Two seeds have the same uv (they would be one vertex). Remove one with
    /// `[[ornament.adjust]] remove = true`, or move it.
    #[error("seeds {first_id} and {second_id} have the same uv ({}, {}); remove or move one", uv[0], uv[1])]
    DuplicateUv {
        /// Id of the first seed (by index).
        first_id: usize,
        /// Id of the second seed.
        second_id: usize,
        /// The shared uv.
        uv: [f64; 2],
    },
    /// A seed's uv or 3D geometry is not finite (or its uv is too large to triangulate).
    #[error("seed {id} has unusable coordinates: uv ({}, {}); check the surface evaluation there", uv[0], uv[1])]
    InvalidSeed {
        /// Seed id.
        id: usize,
        /// Its uv.
        uv: [f64; 2],
    },
}

/// Offsets of a per-seed table of triangle corners: the corners of seed a are at
/// `offsets[a]..offsets[a + 1]` (compressed sparse rows over `n` seeds).
pub(crate) fn corner_offsets(n: usize, tris: &[[usize; 3]]) -> Vec<usize> {
    let mut offsets = vec![0usize; n + 1];
    for t in tris {
        for &a in t {
            offsets[a + 1] += 1;
        }
    }
    for i in 0..n {
        offsets[i + 1] += offsets[i];
    }
    offsets
}

/// Chooses the neighbours of `seeds` with `strategy` (DESIGN §4).
///
/// `anisotropy_clamp` in (0, 1] bounds the |II| metric (and the `paper` scaling): the smaller
/// |κ| counts as at least this fraction of the larger. `max_flip_rounds` (≥ 1) caps each flip
/// phase. Triangles and rings are indices into `seeds`.
pub fn build(
    seeds: &[SeedPoint],
    strategy: NeighbourStrategy,
    anisotropy_clamp: f64,
    max_flip_rounds: usize,
) -> Result<(Neighbourhood, NeighbourStats), NeighbourError> {
    build_on(seeds, None, strategy, anisotropy_clamp, max_flip_rounds)
        .map(|(hood, stats, _)| (hood, stats))
}

/// The uv Delaunay triangulation of some points, made before their seeds' geometry (see
/// [`build_on`]).
pub(crate) struct UvDelaunay(halfedge::Mesh);

/// The uv Delaunay triangulation of `uv` (a point's index is its position), or `None` when
/// spade cannot triangulate the points as given; [`build`] then names the problem.
pub(crate) fn uv_delaunay(uv: &[glam::DVec2]) -> Option<UvDelaunay> {
    halfedge::Mesh::try_delaunay(uv).ok().map(UvDelaunay)
}

/// [`build`] starting from `early`, the uv Delaunay triangulation of these seeds' uv in this
/// order, when it was made beforehand; it is used only when it has one point per seed (the
/// caller made it from the same list), else the triangulation is made here. A global
/// triangulation comes with its twins, for [`untangle`].
pub(crate) fn build_on(
    seeds: &[SeedPoint],
    early: Option<UvDelaunay>,
    strategy: NeighbourStrategy,
    anisotropy_clamp: f64,
    max_flip_rounds: usize,
) -> Result<(Neighbourhood, NeighbourStats, Option<Twins>), NeighbourError> {
    let mut mesh = match early {
        Some(UvDelaunay(mesh)) if mesh.out.len() == seeds.len() => {
            halfedge::Mesh::check_seeds(seeds)?;
            mesh
        }
        _ => halfedge::Mesh::delaunay_uv(seeds)?,
    };
    let mut stats = NeighbourStats {
        strategy,
        phases: Vec::new(),
        flips: 0,
        round_cap_hit: false,
        one_sided_pairs: 0,
        one_sided: Vec::new(),
    };
    let clamp = anisotropy_clamp.clamp(f64::MIN_POSITIVE, 1.0);
    let rounds = max_flip_rounds.max(1);
    match strategy {
        NeighbourStrategy::Uv => {}
        NeighbourStrategy::Tangent => {
            let orient = flips::orientation(seeds, &mesh);
            let phase = flips::run(&mut mesh, seeds, rounds, "tangent", |q| {
                flips::tangent_incircle(seeds, orient, q)
            });
            stats.phases.push(phase);
        }
        NeighbourStrategy::Curvature | NeighbourStrategy::Exact => {
            let metrics = metric::seed_metrics(seeds, clamp);
            let phase = flips::run(&mut mesh, seeds, rounds, "curvature", |q| {
                metric::metric_incircle(seeds, &metrics, q)
            });
            stats.phases.push(phase);
            if strategy == NeighbourStrategy::Exact {
                let orient = flips::orientation(seeds, &mesh);
                stats
                    .phases
                    .push(folded::run(&mut mesh, seeds, orient, rounds));
            }
        }
        NeighbourStrategy::Paper => {
            let tri = mesh.into_triangulation();
            let fans = paper::fans(seeds, &tri, clamp);
            stats.one_sided = paper::one_sided(&fans);
            stats.one_sided_pairs = stats.one_sided.len();
            return Ok((Neighbourhood::PerSeed(fans), stats, None));
        }
    }
    stats.flips = stats.phases.iter().map(|p| p.flips).sum();
    stats.round_cap_hit = stats.phases.iter().any(|p| p.round_cap_hit);
    let (triangulation, twins) = mesh.into_parts();
    Ok((Neighbourhood::Global(triangulation), stats, Some(twins)))
}

/// A triangle slot the `untangle` pass changed: its index and the triangle now there (`None`
/// where it was peeled).
pub type ChangedSlot = (usize, Option<[usize; 3]>);

/// What the `untangle` pass did.
#[derive(Debug, Clone, PartialEq)]
pub struct Untangled {
    /// The slots of the triangles it started from that changed, in slot order.
    pub changed: Vec<ChangedSlot>,
    /// Its flips, peels and rounds.
    pub phase: PhaseStats,
    /// Every seed's fan in the triangles it started from, read off its half-edges, when it
    /// made no move (the triangles are then unchanged, and the fans are those the panels
    /// would list from them); `None` after a move.
    pub fans: Option<Vec<TriangleFan>>,
}

/// The `untangle` pass ([`untangle`]) on a finished (possibly peeled) triangulation of
/// `seeds`, `geometry.triangles`: flips and hull peels that make self-intersecting or
/// clockwise panels simple.
///
/// `geometry` gives the TPI vertex of a triangle and the finished panel of an open fan exactly
/// as the panels will get them, `None` when flagged; the pass never trades a bad panel for an
/// unusable vertex. Its `known` vertices spare solving the unchanged triangles again.
/// `twins`, when given, are those of `geometry.triangles` (from [`build_on`], kept through
/// any hull peel by [`Twins::retain`]); twins of another count of triangles are not used.
/// `focus`, when given, marks (per seed) the panels worth mending; the others are left as
/// they are.
pub fn untangle(
    seeds: &[SeedPoint],
    geometry: PanelGeometry<'_>,
    twins: Option<Twins>,
    max_flip_rounds: usize,
    focus: Option<&[bool]>,
) -> Untangled {
    let before = geometry.triangles;
    let n = seeds.len();
    let mut mesh = match twins {
        Some(twins) if twins.half_edges() == 3 * before.len() => {
            halfedge::Mesh::with_twins(before.to_vec(), twins, n)
        }
        _ => halfedge::Mesh::from_triangles(before.to_vec(), n),
    };
    let orient = flips::orientation(seeds, &mesh);
    let (phase, fans) = untangle::run(
        &mut mesh,
        seeds,
        orient,
        geometry,
        max_flip_rounds.max(1),
        focus,
    );
    Untangled {
        changed: mesh.changed_slots(before),
        fans,
        phase,
    }
}

impl NeighbourStats {
    /// Appends a phase and updates the totals.
    pub fn push_phase(&mut self, phase: PhaseStats) {
        self.flips += phase.flips;
        self.round_cap_hit |= phase.round_cap_hit;
        self.phases.push(phase);
    }
}

impl Triangulation {
    /// Fans, rings, hull flags and hull edges for `seed_count` seeds, in O(n) flat arrays.
    ///
    /// Fails (naming the edge) if the triangles are not an oriented manifold disk: an edge used
    /// twice in the same direction, or a seed whose triangles do not form one fan.
    pub fn adjacency(&self, seed_count: usize) -> Result<Adjacency, String> {
        Adjacency::new(self, seed_count)
    }

    /// Every edge once as [min, max] seed index, sorted.
    pub fn edges(&self) -> Vec<[usize; 2]> {
        let mut e: Vec<[usize; 2]> = self
            .triangles
            .iter()
            .flat_map(|t| {
                (0..3).map(move |i| {
                    let (a, b) = (t[i], t[(i + 1) % 3]);
                    [a.min(b), a.max(b)]
                })
            })
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    }

    /// Checks every invariant against the seeds' uv: indices in range, every triangle strictly
    /// counter-clockwise in uv (exact orient2d), every edge in one or two triangles in opposite
    /// directions, every seed in one fan, and Euler's V − E + F = 1 for a disk. Returns all
    /// problems found.
    pub fn sanity_check(&self, uv: &[glam::DVec2]) -> Result<(), Vec<String>> {
        let mut problems = Vec::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            if tri.iter().any(|&i| i >= uv.len()) {
                problems.push(format!(
                    "triangle {t} {tri:?} indexes past {} seeds",
                    uv.len()
                ));
                continue;
            }
            let o = crate::geom::orient(uv[tri[0]], uv[tri[1]], uv[tri[2]]);
            if o <= 0.0 {
                problems.push(format!(
                    "triangle {t} {tri:?} is not ccw in uv (orient {o:e})"
                ));
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        match self.adjacency(uv.len()) {
            Err(e) => problems.push(e),
            Ok(adj) => {
                let used = (0..uv.len()).filter(|&s| !adj.fan(s).is_empty()).count();
                let v = used as i64;
                let e = self.edges().len() as i64;
                let f = self.triangles.len() as i64;
                if v - e + f != 1 {
                    problems.push(format!("Euler V − E + F = {v} − {e} + {f} ≠ 1"));
                }
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }
}
