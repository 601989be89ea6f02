//! Planarization errors: bad seeds, a neighbour structure that gives no panels, a panel that no
//! cut closes. Every variant names the seed or panel and the value, and says how to fix it.

use thiserror::Error;

/// Why the planarization stage could not produce a panel mesh.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanarizeError {
    /// A seed's uv lies outside the uv domain (or is not finite). Move or remove the seed
    /// (`[[ornament.adjust]]`), or widen `[surface.domain]`.
    #[error(
        "seed {id} at uv ({u}, {v}) lies outside the uv domain u ∈ [{u0}, {u1}], v ∈ [{v0}, {v1}]"
    )]
    SeedOutsideDomain {
        /// Seed id.
        id: usize,
        /// Its u.
        u: f64,
        /// Its v.
        v: f64,
        /// Domain u0.
        u0: f64,
        /// Domain u1.
        u1: f64,
        /// Domain v0.
        v0: f64,
        /// Domain v1.
        v1: f64,
    },
    /// More seeds than the planarization's indices hold ([`super::tpi::MAX_SEEDS`]). Split
    /// the shell into regions.
    #[error("{count} seeds: the planarization takes at most {max}; split the shell into regions")]
    TooManySeeds {
        /// Seeds given.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// Two seeds carry the same id (the ornament stage numbers seeds uniquely).
    #[error("seed id {id} occurs twice")]
    DuplicateSeedId {
        /// The repeated id.
        id: usize,
    },
    /// Two seeds sit at the same uv: their tangent planes coincide. Merge or move one.
    #[error("seeds {a} and {b} share the uv ({u}, {v})")]
    DuplicateSeedUv {
        /// The first seed id.
        a: usize,
        /// The second seed id.
        b: usize,
        /// The common u.
        u: f64,
        /// The common v.
        v: f64,
    },
    /// Fewer than three usable seeds (after dropping seeds where the normal vanishes).
    #[error("{kept} usable seeds (need at least 3){}", dropped_note(.dropped))]
    TooFewSeeds {
        /// Seeds left.
        kept: usize,
        /// Seeds dropped because the surface normal vanishes there (pole, cusp).
        dropped: Vec<usize>,
    },
    /// All seeds lie on one line in uv: they span no triangle, so no tangent planes meet in a
    /// point. Use a 2D pattern.
    #[error("all {count} seeds lie on one line in uv; no triangle of neighbours exists")]
    CollinearSeeds {
        /// Number of seeds.
        count: usize,
    },
    /// The neighbour strategy could not triangulate the seeds (collinear, duplicate uv, …).
    #[error(transparent)]
    Neighbours(#[from] super::neighbours::NeighbourError),
    /// A seed's neighbour fan is not a single path or cycle (the triangulation is not a
    /// manifold there): an internal bug of the neighbour strategy.
    #[error("seed {seed}: its triangles do not form one fan (neighbour triangulation is not a manifold there; this is a bug, please report)")]
    BrokenFan {
        /// Seed id.
        seed: usize,
    },
    /// The panel of this seed is open after all cuts: no cut plane closes its outer rays.
    /// Add a `[[planarize.cut]]` for the side the seed is near, or move the seed inwards.
    #[error("panel of seed {seed} at uv ({u}, {v}) is not closed by any cut plane (its outer rays run to infinity): near a domain side without a cut, add a [[planarize.cut]] for it; near one with a cut, the cut misses the panel (check its height or plane); inside the domain, the surface is degenerate there (a pole or a cusp): move the seed or shrink the domain")]
    UnclosedPanel {
        /// Seed id.
        seed: usize,
        /// Seed u.
        u: f64,
        /// Seed v.
        v: f64,
    },
    /// A cut plane could not be built for a side.
    #[error("cut for side {side}: {reason}")]
    BadCut {
        /// The side (`u0`, `u1`, `v0`, `v1`, `region`).
        side: String,
        /// What is wrong.
        reason: String,
    },
    /// Every panel was clipped away.
    #[error("every panel lies outside the cut planes; check the cut planes' sides and heights")]
    NoPanels,
}

impl PlanarizeError {
    /// The error with its uv values in job units: internal uv divided by `uv_scale` (the
    /// length factor of the (x, y) surfaces; 1 for the others).
    pub fn in_job_uv(self, uv_scale: f64) -> PlanarizeError {
        let k = 1.0 / uv_scale;
        match self {
            PlanarizeError::SeedOutsideDomain {
                id,
                u,
                v,
                u0,
                u1,
                v0,
                v1,
            } => PlanarizeError::SeedOutsideDomain {
                id,
                u: u * k,
                v: v * k,
                u0: u0 * k,
                u1: u1 * k,
                v0: v0 * k,
                v1: v1 * k,
            },
            PlanarizeError::DuplicateSeedUv { a, b, u, v } => PlanarizeError::DuplicateSeedUv {
                a,
                b,
                u: u * k,
                v: v * k,
            },
            PlanarizeError::UnclosedPanel { seed, u, v } => PlanarizeError::UnclosedPanel {
                seed,
                u: u * k,
                v: v * k,
            },
            other => other,
        }
    }
}

/// Seed ids an error lists before it summarises the rest.
const LISTED_SEEDS: usize = 8;

fn dropped_note(dropped: &[usize]) -> String {
    if dropped.is_empty() {
        return String::new();
    }
    let listed: Vec<String> = dropped
        .iter()
        .take(LISTED_SEEDS)
        .map(usize::to_string)
        .collect();
    let more = match dropped.len().saturating_sub(LISTED_SEEDS) {
        0 => String::new(),
        n => format!(" … and {n} more"),
    };
    format!(
        "; the surface normal vanishes at {} seeds ({}{more}), which were dropped: check \
         [surface] for a point, a pole or a net on one line",
        dropped.len(),
        listed.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uv_in_errors_is_given_in_job_units() {
        let e = PlanarizeError::UnclosedPanel {
            seed: 7,
            u: 1500.0,
            v: -500.0,
        };
        assert!(e.in_job_uv(1000.0).to_string().contains("uv (1.5, -0.5)"));
        let many: Vec<usize> = (0..20).collect();
        let e = PlanarizeError::TooFewSeeds {
            kept: 0,
            dropped: many,
        };
        let text = e.to_string();
        assert!(
            text.contains("at 20 seeds (0, 1, 2, 3, 4, 5, 6, 7 … and 12 more)"),
            "{text}"
        );
    }
}
