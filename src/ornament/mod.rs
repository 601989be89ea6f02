//! Ornament → seeds (DESIGN §3): lattices, the 17 wallpaper groups, jitter, the uv region, a
//! seeds file as an alternative source, local adjustments by id, and the flat Voronoi ornament.
//!
//! This module owns the pure stage [`generate`]: a [`ResolvedOrnament`] (internal
//! uv, validated) and the surface in, a [`SeedSet`] out. Reading the job and the seeds CSV lives
//! in `job`; writing `ornament.svg` in `export::ornament_svg`.
//!
//! # Seed ids
//! Ids number the *unjittered* lattice seeds that fall inside the domain, in the order: cell row
//! (along v, bottom to top), cell column (along u, left to right), motif point (as listed), then
//! symmetry copy (the group's cell orbit, identity first). Then, in this order: coinciding copies
//! are merged (the lowest id survives), jitter moves seeds, `region` removes seeds, and
//! `adjust` entries move, remove or add seeds. Merged and removed seeds keep their ids (ids may
//! have gaps), so an `adjust` entry keeps pointing at the same seed when jitter, the random seed,
//! the region or other adjust entries change. Added seeds get ids after the largest generated
//! id, in the order of the adjust list. With a points file the ids are the file's data rows,
//! from 0.

mod error;
mod lattice;
mod options;
mod region;
mod voronoi;
mod wallpaper;

pub use error::OrnamentError;
pub use lattice::{Lattice, RHOMBIC_ANGLE_DEG};
pub use options::{ResolvedOrnament, DEFAULT_CELLS};
pub use region::Region;
pub use voronoi::{flat_ornament, voronoi_cells, FlatCell, FlatOrnament, VORONOI_CORNER_TOL};
pub use wallpaper::{reduce_into_cell, CellOp, WallpaperGroup};

use crate::diagnostics::{Diagnostic, Level};
use crate::surface::{Surface, UvDomain};
use foldhash::fast::FixedState;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

/// Symmetry copies closer than this fraction of the cell edge are one seed. Orbit points are a
/// few flops from the motif, so true coincidences agree to ~1e-15; a designer's distinct points
/// differ by far more than a millionth of a cell.
pub const MERGE_TOL: f64 = 1e-6;

/// Seeds within this fraction of the cell edge of the domain border count as inside it (so a
/// motif point on the cell border gives seeds on both domain edges, not one by rounding luck).
pub const BORDER_TOL: f64 = 1e-9;

/// Largest jitter, as a fraction of the cell: at ½ two neighbouring seeds could coincide.
pub const MAX_JITTER: f64 = 0.5;

/// The default of `[ornament] max_seeds`: more seeds than this is a typo (a spacing in mm with
/// units = "m"), not a shell, and is refused before any memory is spent on it.
pub const MAX_SEEDS: usize = 2_000_000;

/// How the cell count is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellSize {
    /// `cells = [nu, nv]` over the domain (both ≥ 1).
    Cells([usize; 2]),
    /// `spacing`: target seed distance on the surface, mm (and the value as written, for
    /// messages).
    Spacing {
        /// mm.
        mm: f64,
        /// As written, job units.
        written: f64,
    },
}

/// A lattice pattern: lattice, cell count, motif and symmetry (validated together).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pattern {
    /// The lattice.
    pub lattice: Lattice,
    /// Cell count or spacing.
    pub size: CellSize,
    /// Motif points in cell coordinates, each in [0, 1]².
    pub motif: Vec<DVec2>,
    /// The wallpaper group (fits the lattice).
    pub symmetry: WallpaperGroup,
}

/// Where the seeds come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SeedSource {
    /// A lattice pattern.
    Lattice(Pattern),
    /// `points = "file.csv"`: uv seeds (internal uv, inside the domain).
    Points {
        /// The file, as resolved.
        file: PathBuf,
        /// The points, in file order.
        uv: Vec<DVec2>,
    },
}

/// One `[[ornament.adjust]]` entry, internal uv.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Adjust {
    /// Move seed `id` by `delta`.
    Move {
        /// Seed id.
        id: usize,
        /// (du, dv), internal uv.
        delta: DVec2,
    },
    /// Remove seed `id`.
    Remove {
        /// Seed id.
        id: usize,
    },
    /// Add a seed at `uv`.
    Add {
        /// Position, internal uv (inside the domain).
        uv: DVec2,
    },
}

/// One seed in the uv domain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Seed {
    /// Stable id (see the module documentation).
    pub id: usize,
    /// Position, internal uv.
    pub uv: DVec2,
    /// Which symmetry copy of which motif point: `motif_index · orbit_size + op_index`, an
    /// index into the cell orbit, for colouring. Seeds from a points file have 0; added seeds
    /// have [`SeedSet::copies`] (one past the orbit).
    pub copy: usize,
}

/// The seeds and what generating them did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedSet {
    /// The seeds, sorted by id.
    pub seeds: Vec<Seed>,
    /// The uv domain the seeds lie in.
    pub domain: UvDomain,
    /// The lattice, when the seeds come from one.
    pub lattice: Option<Lattice>,
    /// The wallpaper group, when the seeds come from a lattice.
    pub symmetry: Option<WallpaperGroup>,
    /// Cells along u and v (after `spacing` was resolved).
    pub cells: Option<[usize; 2]>,
    /// The cell's basis vectors a, b mapped into internal uv.
    pub cell_uv: Option<[DVec2; 2]>,
    /// Copies per motif point per cell (the group's cell-orbit size; 1 for a points file).
    pub orbit_size: usize,
    /// Colour classes: motif points × orbit size (1 for a points file).
    pub copies: usize,
    /// One past the largest generated id (the first id `add` gives).
    pub next_id: usize,
    /// Seeds merged into a coinciding one (their ids are gaps).
    pub merged: usize,
    /// Seeds removed by `region`.
    pub removed_by_region: usize,
    /// Seeds removed by `adjust`.
    pub removed_by_adjust: usize,
    /// Seeds moved by `adjust`.
    pub moved: usize,
    /// Seeds added by `adjust`.
    pub added: usize,
    /// Findings worth reporting (merges, region removals).
    pub diagnostics: Vec<Diagnostic>,
}

/// A seed on its way through the stage, in pattern coordinates (lattice) or uv (points).
#[derive(Debug, Clone, Copy)]
struct Raw {
    id: usize,
    p: DVec2,
    copy: usize,
}

/// The lattice in pattern coordinates and its affine map to uv.
#[derive(Debug, Clone, Copy)]
struct Frame {
    basis: [DVec2; 2],
    /// Pattern rectangle [0, w] × [0, h].
    w: f64,
    h: f64,
    domain: UvDomain,
}

impl Frame {
    fn to_uv(self, p: DVec2) -> DVec2 {
        DVec2::new(
            self.domain.u[0] + p.x / self.w * self.domain.width(),
            self.domain.v[0] + p.y / self.h * self.domain.height(),
        )
    }

    fn vec_to_uv(self, d: DVec2) -> DVec2 {
        DVec2::new(
            d.x / self.w * self.domain.width(),
            d.y / self.h * self.domain.height(),
        )
    }
}

/// The distinct points of one cell's orbit of `motif` (for seed-count estimates).
fn distinct_in_cell(motif: &[DVec2], ops: &[CellOp]) -> usize {
    let mut pts: Vec<DVec2> = Vec::new();
    for &m in motif {
        for op in ops {
            let q = reduce_into_cell(op.apply(m), BORDER_TOL);
            let near = |a: f64, b: f64| {
                let d = (a - b).abs();
                d.min(1.0 - d) < MERGE_TOL
            };
            if !pts.iter().any(|p| near(p.x, q.x) && near(p.y, q.y)) {
                pts.push(q);
            }
        }
    }
    pts.len().max(1)
}

/// Cells along u and v for `spacing` (mm): the cell's pattern unit is scaled so that seeds are
/// `spacing` apart in a hexagonal packing of the cell's distinct seeds, and the uv cell size
/// follows from the mean |S_u|, |S_v| over an 8 × 8 grid of the domain.
fn cells_for_spacing(
    p: &Pattern,
    mm: f64,
    written: f64,
    ops: &[CellOp],
    surface: &dyn Surface,
    domain: &UvDomain,
    max_seeds: usize,
) -> Result<[usize; 2], OrnamentError> {
    const N: usize = 8;
    let (mut su, mut sv) = (0.0, 0.0);
    for i in 0..N {
        for j in 0..N {
            let u = domain.u[0] + (i as f64 + 0.5) / N as f64 * domain.width();
            let v = domain.v[0] + (j as f64 + 0.5) / N as f64 * domain.height();
            let d = surface.eval(u, v);
            su += d.su.length();
            sv += d.sv.length();
        }
    }
    su /= (N * N) as f64;
    sv /= (N * N) as f64;
    let metric = |detail: &str| OrnamentError::Metric {
        spacing: written,
        detail: detail.to_string(),
    };
    if !(su.is_finite() && sv.is_finite()) {
        return Err(metric("the surface derivatives are not finite"));
    }
    if su <= 0.0 || sv <= 0.0 {
        return Err(metric("|S_u| or |S_v| vanishes over the domain"));
    }
    let area = p.lattice.row_height(); // |a × b| with |a| = 1
    let per_seed = area / distinct_in_cell(&p.motif, ops) as f64;
    // Hexagonal packing: a seed's area is (√3/2)·d² for neighbour distance d.
    let unit_mm = mm / (per_seed * 2.0 / 3f64.sqrt()).sqrt();
    let (width_mm, height_mm) = (domain.width() * su, domain.height() * sv);
    if mm > width_mm.max(height_mm) {
        return Err(OrnamentError::SpacingExceedsSurface {
            spacing: written,
            spacing_mm: mm,
            width_mm,
            height_mm,
        });
    }
    let nu = (width_mm / unit_mm).round();
    let nv = (height_mm / (unit_mm * p.lattice.row_height())).round();
    let est = nu.max(1.0) * nv.max(1.0) * (p.motif.len() * ops.len()) as f64;
    if !est.is_finite() || est > max_seeds as f64 {
        return Err(OrnamentError::TooManySeeds {
            key: format!("ornament.spacing = {written}"),
            count: if est.is_finite() {
                est as usize
            } else {
                usize::MAX
            },
            max: max_seeds,
        });
    }
    Ok([nu.max(1.0) as usize, nv.max(1.0) as usize])
}

/// The unjittered lattice seeds inside the pattern rectangle, numbered in id order.
fn lattice_seeds(p: &Pattern, ops: &[CellOp], frame: &Frame) -> Vec<Raw> {
    let [a, b] = frame.basis;
    // Cell orbit once, in cell coordinates, with its copy index.
    let mut orbit: Vec<(DVec2, usize)> = Vec::new();
    for (k, &m) in p.motif.iter().enumerate() {
        for (g, op) in ops.iter().enumerate() {
            orbit.push((reduce_into_cell(op.apply(m), BORDER_TOL), k * ops.len() + g));
        }
    }
    let nv = (frame.h / b.y).round() as i64;
    let (w, h) = (frame.w, frame.h);
    let mut out = Vec::new();
    for m in -1..=nv {
        let n_lo = (-1.0 - (m + 1) as f64 * b.x).floor() as i64;
        let n_hi = (w - m as f64 * b.x).ceil() as i64;
        for n in n_lo..=n_hi {
            for &(f, copy) in &orbit {
                let mut q = (n as f64 + f.x) * a + (m as f64 + f.y) * b;
                let inside = q.x >= -BORDER_TOL
                    && q.x <= w + BORDER_TOL
                    && q.y >= -BORDER_TOL
                    && q.y <= h + BORDER_TOL;
                if inside {
                    q = q.clamp(DVec2::ZERO, DVec2::new(w, h));
                    out.push(Raw {
                        id: out.len(),
                        p: q,
                        copy,
                    });
                }
            }
        }
    }
    out
}

/// Merges points closer than `tol` (lowest id survives). Returns survivors and (id, into) pairs.
fn merge(raw: Vec<Raw>, tol: f64) -> (Vec<Raw>, Vec<(usize, usize)>) {
    let key = |p: DVec2| ((p.x / tol).floor() as i64, (p.y / tol).floor() as i64);
    // Only looked up, never iterated: the hash order cannot reach the result.
    let mut grid: HashMap<(i64, i64), Vec<usize>, FixedState> =
        HashMap::with_capacity_and_hasher(raw.len(), FixedState::default());
    let mut kept: Vec<Raw> = Vec::with_capacity(raw.len());
    let mut merged = Vec::new();
    for r in raw {
        let (kx, ky) = key(r.p);
        let mut into = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(list) = grid.get(&(kx + dx, ky + dy)) {
                    for &i in list {
                        if kept[i].p.distance(r.p) < tol {
                            into = Some(kept[i].id);
                            break 'search;
                        }
                    }
                }
            }
        }
        match into {
            Some(i) => merged.push((r.id, i)),
            None => {
                grid.entry((kx, ky)).or_default().push(kept.len());
                kept.push(r);
            }
        }
    }
    (kept, merged)
}

/// A portable uniform float in [0, 1) for seed `id`: PCG-64 seeded from `random_seed` and the
/// id (through SplitMix64, so neighbouring ids are uncorrelated), 53 bits from `next_u64`.
/// Per-seed streams keep each seed's jitter independent of every other seed's fate.
fn jitter_pair(random_seed: u64, id: usize) -> DVec2 {
    use rand::Rng;
    fn splitmix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    let s0 = splitmix(random_seed ^ splitmix(id as u64));
    let s1 = splitmix(s0 ^ 0xD1B5_4A32_D192_ED03);
    let mut rng = rand_pcg::Pcg64::new((u128::from(s0) << 64) | u128::from(s1), 0xA02B_DBF7);
    let mut unit = || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    DVec2::new(unit(), unit())
}

fn id_range(next_id: usize) -> String {
    if next_id == 0 {
        "there are no seeds".to_string()
    } else {
        format!("ids 0..={}", next_id - 1)
    }
}

/// Generates the seeds of `o` over `domain` (internal uv) on `surface` (needed only for
/// `spacing`). Pure and deterministic: the same inputs give the same seeds, ids and order on
/// every machine.
pub fn generate(
    o: &ResolvedOrnament,
    surface: &dyn Surface,
    domain: &UvDomain,
) -> Result<SeedSet, OrnamentError> {
    let mut diagnostics = Vec::new();
    let mut set = SeedSet {
        seeds: Vec::new(),
        domain: *domain,
        lattice: None,
        symmetry: None,
        cells: None,
        cell_uv: None,
        orbit_size: 1,
        copies: 1,
        next_id: 0,
        merged: 0,
        removed_by_region: 0,
        removed_by_adjust: 0,
        moved: 0,
        added: 0,
        diagnostics: Vec::new(),
    };
    let (survivors, merged_pairs) = match &o.source {
        SeedSource::Lattice(p) => {
            let ops = p.symmetry.cell_ops(p.lattice).unwrap_or_else(|| {
                vec![CellOp {
                    m: [[1, 0], [0, 1]],
                    t: [0.0, 0.0],
                }]
            });
            let cells = match p.size {
                CellSize::Cells(c) => c,
                CellSize::Spacing { mm, written } => {
                    cells_for_spacing(p, mm, written, &ops, surface, domain, o.max_seeds)?
                }
            };
            let count = cells[0]
                .saturating_mul(cells[1])
                .saturating_mul(p.motif.len())
                .saturating_mul(ops.len());
            if count > o.max_seeds {
                return Err(OrnamentError::TooManySeeds {
                    key: format!("ornament.cells = [{}, {}]", cells[0], cells[1]),
                    count,
                    max: o.max_seeds,
                });
            }
            let basis = p.lattice.basis();
            let frame = Frame {
                basis,
                w: cells[0] as f64,
                h: cells[1] as f64 * p.lattice.row_height(),
                domain: *domain,
            };
            let raw = lattice_seeds(p, &ops, &frame);
            set.next_id = raw.len();
            let (mut kept, merged) = merge(raw, MERGE_TOL);
            // Jitter in cell coordinates, then clamp to the pattern rectangle.
            if o.jitter > 0.0 {
                for r in &mut kept {
                    let q = (jitter_pair(o.random_seed, r.id) * 2.0 - DVec2::ONE) * o.jitter;
                    r.p = (r.p + q.x * basis[0] + q.y * basis[1])
                        .clamp(DVec2::ZERO, DVec2::new(frame.w, frame.h));
                }
            }
            for r in &mut kept {
                r.p = frame.to_uv(r.p);
            }
            set.lattice = Some(p.lattice);
            set.symmetry = Some(p.symmetry);
            set.cells = Some(cells);
            set.cell_uv = Some([frame.vec_to_uv(basis[0]), frame.vec_to_uv(basis[1])]);
            set.orbit_size = ops.len();
            set.copies = p.motif.len() * ops.len();
            (kept, merged)
        }
        SeedSource::Points { uv, .. } => {
            let raw: Vec<Raw> = uv
                .iter()
                .enumerate()
                .map(|(id, &p)| Raw { id, p, copy: 0 })
                .collect();
            set.next_id = raw.len();
            // The mean seed spacing stands in for the cell size.
            let h = (domain.width() * domain.height() / raw.len().max(1) as f64).sqrt();
            merge(raw, MERGE_TOL * h)
        }
    };
    set.merged = merged_pairs.len();
    if set.merged > 0 {
        diagnostics.push(
            Diagnostic::new(
                Level::Info,
                "ornament-merged",
                format!(
                    "{} seeds coincided with another seed (symmetry copies on a mirror or turn \
                     centre, or repeated points) and were merged",
                    set.merged
                ),
            )
            .with_seeds(merged_pairs.iter().map(|&(id, _)| id).collect()),
        );
    }
    let merged_into: BTreeMap<usize, usize> = merged_pairs.into_iter().collect();

    // Region.
    let mut outside: Vec<usize> = Vec::new();
    let mut seeds: Vec<Seed> = Vec::with_capacity(survivors.len());
    for r in survivors {
        let keep = o.region.as_ref().is_none_or(|reg| reg.contains(r.p));
        if keep {
            seeds.push(Seed {
                id: r.id,
                uv: r.p,
                copy: r.copy,
            });
        } else {
            outside.push(r.id);
        }
    }
    set.removed_by_region = outside.len();
    if !outside.is_empty() {
        diagnostics.push(
            Diagnostic::new(
                Level::Info,
                "ornament-region",
                format!(
                    "{} seeds lie outside ornament.region and were removed",
                    outside.len()
                ),
            )
            .with_seeds(outside.clone()),
        );
    }
    let outside: std::collections::BTreeSet<usize> = outside.into_iter().collect();

    // Adjust, in list order. `seeds` is sorted by id; added ids are larger than every other.
    let mut removed_by: BTreeMap<usize, usize> = BTreeMap::new();
    let mut next_add = set.next_id;
    for (index, a) in o.adjust.iter().enumerate() {
        let find = |seeds: &[Seed], id: usize| -> Result<usize, OrnamentError> {
            if let Ok(i) = seeds.binary_search_by_key(&id, |s| s.id) {
                return Ok(i);
            }
            Err(if let Some(&into) = merged_into.get(&id) {
                OrnamentError::MergedSeed { index, id, into }
            } else if outside.contains(&id) {
                OrnamentError::OutsideRegion { index, id }
            } else if let Some(&by) = removed_by.get(&id) {
                OrnamentError::AlreadyRemoved { index, id, by }
            } else {
                OrnamentError::UnknownSeed {
                    index,
                    id,
                    range: id_range(next_add),
                }
            })
        };
        match *a {
            Adjust::Move { id, delta } => {
                let i = find(&seeds, id)?;
                let to = seeds[i].uv + delta;
                if !domain.contains(to.x, to.y) {
                    return Err(OrnamentError::MovedOutside {
                        index,
                        id,
                        u: to.x / o.uv_scale,
                        v: to.y / o.uv_scale,
                    });
                }
                seeds[i].uv = to;
                set.moved += 1;
            }
            Adjust::Remove { id } => {
                let i = find(&seeds, id)?;
                seeds.remove(i);
                removed_by.insert(id, index);
                set.removed_by_adjust += 1;
            }
            Adjust::Add { uv } => {
                seeds.push(Seed {
                    id: next_add,
                    uv,
                    copy: set.copies,
                });
                next_add += 1;
                set.added += 1;
            }
        }
    }
    if seeds.is_empty() {
        let why = if set.removed_by_adjust > 0 {
            "ornament.adjust removed them all"
        } else if set.removed_by_region > 0 {
            "none lies inside ornament.region"
        } else {
            "the pattern has no seed inside the domain"
        };
        return Err(OrnamentError::NoSeeds {
            why: why.to_string(),
        });
    }
    set.seeds = seeds;
    set.diagnostics = diagnostics;
    Ok(set)
}

#[cfg(test)]
mod tests;
