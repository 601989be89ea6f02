//! Planarization by tangent-plane intersection (TPI), DESIGN §4.
//!
//! Every seed contributes its tangent plane; neighbouring tangent planes meet in the panel
//! vertices. The stage owns the choice of neighbours ([`neighbours`]), the TPI vertices and
//! panels as the dual of the neighbour triangulation ([`tpi`]), the boundary cut planes
//! ([`boundary`]) and the quality figures ([`quality`]). [`planarize`] runs them in order.
//!
//! Conventions:
//! - Panel cycles are counter-clockwise seen from the normal's tip. A global triangulation is
//!   counter-clockwise in uv, and so counter-clockwise seen from the normal unless
//!   `flip_normal` is set: the normal is always S_u × S_v normalised (a left-handed
//!   parametrisation turns the normal, not the order), negated by `flip_normal`.
//! - Cut planes have their normal pointing out of the shell: the inside is
//!   `signed_distance ≤ 0`, the side holding the surface point over the domain (or region)
//!   centre.

mod assemble;
pub(crate) mod border;
mod border_planes;
pub(crate) mod boundary;
pub(crate) mod error;
pub(crate) mod mesh;
pub(crate) mod neighbours;
mod options;
mod peel;
pub(crate) mod quality;
mod seam;
pub(crate) mod tpi;

pub use error::PlanarizeError;
pub use mesh::{
    CutPlane, Edge, Panel, PanelMesh, PlaneRef, SeedPoint, Vertex, VertexFlag, VertexKind,
};
pub use neighbours::{build as neighbourhood, Neighbourhood, SeedFan, Triangulation};
pub use options::{
    CutKind, CutSpec, NeighbourStrategy, PlanarizeSpec, RepairSpec, Side, DEFAULT_ANISOTROPY_CLAMP,
    DEFAULT_FAR_FACTOR, DEFAULT_MAX_FLIP_ROUNDS, DEFAULT_MAX_MOVE, DEFAULT_MAX_REMOVED,
};
pub use quality::Quality;
pub use tpi::triangle_vertices;

use crate::diagnostics::{Diagnostic, Level};
use crate::surface::{Surface, UvDomain};
use glam::{DVec2, DVec3};

use rayon::prelude::*;
use std::sync::Arc;
use tpi::{solve_all, triangle_refs, usable, Corner, Ctx, VKey};

/// What the planarization stage needs besides the surface and the `[planarize]` spec.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarizeInput {
    /// Seeds as (seed id, internal uv), any order; ids unique.
    pub seeds: Vec<(usize, DVec2)>,
    /// The uv domain (its sides get the cut planes).
    pub domain: UvDomain,
    /// Reverse the surface normal (DESIGN §2).
    pub flip_normal: bool,
    /// The closed uv polyline of `[ornament] region`, if any: one more cut side, `region`.
    pub region_border: Option<Vec<DVec2>>,
    /// The seed ids whose panels the caller reads, ascending, when not all (a repair's window:
    /// its outer ring is open and would cost the untangle pass most of its time). The untangle
    /// pass then mends only these seeds' panels; `None` mends every panel.
    pub focus: Option<Vec<usize>>,
}

/// The stage's result: the panel mesh and its quality figures.
#[derive(Debug, Clone, PartialEq)]
pub struct Planarized {
    /// The watertight (except for `paper`) mesh of planar panels; shared with the plates when
    /// they use it unchanged.
    pub mesh: Arc<PanelMesh>,
    /// Quality figures (report.json `quality`).
    pub quality: Quality,
    /// What the neighbour strategy did (flips, one-sided pairs).
    pub neighbour_stats: neighbours::NeighbourStats,
    /// What the TPI construction saw (triangles, one-sided pairs, unmatched sides).
    pub tpi_stats: TpiStats,
}

/// Figures about the neighbour structure as the TPI stage saw it.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct TpiStats {
    /// Triangles of the global triangulation used for the panels (0 for `paper`).
    pub triangles: usize,
    /// Hull slivers peeled off the triangulation because their TPI vertex was far or
    /// degenerate (their third seed's fan is closed by rays instead; see `peel`).
    pub peeled: usize,
    /// `paper`: neighbour pairs (i, j) where j is in i's ring but not i in j's.
    pub one_sided_pairs: usize,
    /// Panel sides whose neighbour's panel has no matching side (gaps; 0 when watertight).
    pub unmatched_sides: usize,
}

/// Seeds → panel mesh by tangent-plane intersection (DESIGN §4): seed geometry, seed spacing,
/// neighbours, TPI vertices and panels, boundary cuts, edges and quality.
///
/// Seeds where the normal vanishes are dropped with a diagnostic; a seed outside the domain,
/// duplicate seeds, fewer than three usable seeds or collinear seeds are errors naming them.
pub fn planarize(
    surface: &dyn Surface,
    input: &PlanarizeInput,
    spec: &PlanarizeSpec,
) -> Result<Planarized, PlanarizeError> {
    let mut diags: Vec<Diagnostic> = Vec::new();
    let raw = checked_seeds(input)?;
    // spade is serial: it triangulates the seeds' uv (in seed order; used when no seed was
    // dropped) while the other core evaluates their geometry and then the boundary cuts, which
    // need only the seeds' centroid. Errors are still reported in stage order: seeds,
    // neighbours, cuts.
    let uv: Vec<DVec2> = raw.iter().map(|s| s.1).collect();
    // A surface that closes on itself across the domain joins its seam (not with a region,
    // which keeps its own border): the seeds near it are copied across, see `seam`.
    let periods = match input.region_border {
        None => seam::periods(surface, &input.domain),
        Some(_) => [None, None],
    };
    let joined = periods.map(|p| p.is_some());
    let (geometry, early) = rayon::join(
        || {
            let seeds = seed_geometry(surface, input.flip_normal, &raw, &mut diags)?;
            let centroid = seeds.iter().map(|s| s.geo.point).sum::<DVec3>() / seeds.len() as f64;
            let (seeds, real_of, domain) = if joined.contains(&true) {
                seam::with_ghosts(&seeds, &input.domain, periods)
            } else {
                let real_of = (0..seeds.len()).collect();
                (seeds, real_of, input.domain)
            };
            let cuts = boundary::build_cuts(
                surface,
                &domain,
                input.flip_normal,
                input.region_border.as_deref(),
                &spec.cut,
                centroid,
                joined,
            );
            Ok::<_, PlanarizeError>((seeds, real_of, centroid, cuts))
        },
        || neighbours::uv_delaunay(&uv),
    );
    drop((raw, uv));
    let (seeds, real_of, centroid, cuts) = geometry?;
    let n = seeds.len();
    // The real seeds come first; their ghosts (a joined seam) after them.
    let real = real_of
        .iter()
        .enumerate()
        .take_while(|&(k, &r)| k == r)
        .count();

    let (hood, mut neighbour_stats, twins) = neighbours::build_on(
        &seeds,
        early,
        spec.neighbours,
        spec.anisotropy_clamp,
        spec.max_flip_rounds,
    )?;

    // Orientation: every seed's normal is S_u × S_v normalised, negated with `flip_normal`
    // (`Surface::geometry`), so uv-ccw is ccw seen from the normal exactly when not flipped.
    let reverse = input.flip_normal;

    let h = spacing(&seeds, &hood);
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for s in &seeds {
        lo = lo.min(s.geo.point);
        hi = hi.max(s.geo.point);
    }
    let extent = (hi - lo).length();
    let (boundary, cut_diags) = cuts?;
    diags.extend(cut_diags);
    let far_dist = spec.far_factor * h;
    let ctx = Ctx {
        seeds: &seeds,
        tangents: seeds.iter().map(|s| s.tangent_plane()).collect(),
        cuts: boundary.planes.iter().map(|c| c.plane).collect(),
        borders: &boundary.borders,
        surface: Some(surface),
        far_dist,
        ray_len: tpi::RAY_LENGTH_FACTOR * (extent + far_dist),
        centre: centroid,
    };

    let mut stats = TpiStats::default();
    let (polys, reverse, by_design) = match hood {
        Neighbourhood::Global(t) => {
            let mut triangles = t.triangles;
            let mut tri_v = solve_all(&ctx, &triangles);
            let mut mesh_fans = None;
            let untangles = matches!(
                spec.neighbours,
                NeighbourStrategy::Curvature | NeighbourStrategy::Exact
            );
            // Only the `untangle` pass uses the twins: they are kept through the peel for it.
            let mut twins = twins.filter(|_| untangles);
            stats.peeled = peel_slivers(&ctx, &mut triangles, &mut tri_v, twins.as_mut());
            if untangles {
                let vertex =
                    |a: usize, b: usize, c: usize| usable(ctx.solve(triangle_refs([a, b, c])));
                let finish_open = |s: usize, ring: &[usize], verts: &[DVec3]| {
                    finish_open_panel(&ctx, s, ring, verts, !reverse)
                };
                let known = |t: usize| tri_v.get(t).and_then(|&v| usable(v));
                let geometry = neighbours::PanelGeometry {
                    vertex: &vertex,
                    finish_open: &finish_open,
                    triangles: &triangles,
                    known: &known,
                };
                let focus: Option<Vec<bool>> = input.focus.as_ref().map(|ids| {
                    seeds
                        .iter()
                        .map(|s| ids.binary_search(&s.id).is_ok())
                        .collect()
                });
                let untangled = neighbours::untangle(
                    &seeds,
                    geometry,
                    twins.take(),
                    spec.max_flip_rounds,
                    focus.as_deref(),
                );
                let changed = untangled.changed;
                mesh_fans = untangled.fans;
                neighbour_stats.push_phase(untangled.phase);
                if !changed.is_empty() {
                    // The changed slots get their new triangle and vertex (in place: a large
                    // shell keeps one copy), the peeled ones go, and the hull is peeled again.
                    let mut keep = vec![true; triangles.len()];
                    for (t, now) in changed {
                        match now {
                            Some(tri) => {
                                triangles[t] = tri;
                                tri_v[t] = ctx.solve(triangle_refs(tri));
                            }
                            None => keep[t] = false,
                        }
                    }
                    retain_slots(&mut triangles, &mut tri_v, &keep);
                    stats.peeled += peel_slivers(&ctx, &mut triangles, &mut tri_v, None);
                }
            }
            stats.triangles = triangles.len();
            // The untangle pass's fans when it left the triangles as they were, else listed.
            let fans = match mesh_fans {
                Some(fans) => fans,
                None => tpi::global_fans(n, &triangles)
                    .map_err(|i| PlanarizeError::BrokenFan { seed: seeds[i].id })?,
            };
            let tri_key = |t_idx: usize| VKey::Planes(triangle_refs(triangles[t_idx]));
            let corners = |i: usize| {
                let f = &fans[i];
                (!f.tris.is_empty()).then(|| {
                    f.tris
                        .iter()
                        .map(|&t_idx| (tri_key(t_idx), tri_v[t_idx].0, tri_v[t_idx].1))
                        .collect()
                })
            };
            let far = |a: usize, b: usize| VKey::Far(a.min(b), a.max(b));
            let fan = |i: usize| (fans[i].ring.as_slice(), fans[i].closed);
            let (polys, by_design) = clip_panels(&ctx, real, fan, corners, !reverse, far)?;
            (polys, reverse, by_design)
        }
        Neighbourhood::PerSeed(fans) => {
            // Which triples occur in all three fans: only those vertices are shared.
            let mut triples: Vec<([usize; 3], usize)> = Vec::new();
            for (i, f) in fans.iter().enumerate() {
                let m = f.ring.len();
                let pairs = if f.closed { m } else { m.saturating_sub(1) };
                for k in 0..pairs {
                    let mut t = [i, f.ring[k], f.ring[(k + 1) % m]];
                    t.sort_unstable();
                    triples.push((t, i));
                }
            }
            triples.par_sort_unstable();
            let mut full: Vec<[usize; 3]> = Vec::new();
            let mut k = 0;
            while k < triples.len() {
                let mut e = k + 1;
                while e < triples.len() && triples[e].0 == triples[k].0 {
                    e += 1;
                }
                let owners: Vec<usize> = triples[k..e].iter().map(|x| x.1).collect();
                if owners.len() == 3 && owners[0] != owners[1] && owners[1] != owners[2] {
                    full.push(triples[k].0);
                }
                k = e;
            }
            let mut one_sided = 0;
            for (i, f) in fans.iter().enumerate() {
                for &j in &f.ring {
                    if !fans.get(j).is_some_and(|g| g.ring.contains(&i)) {
                        one_sided += 1;
                    }
                }
            }
            stats.one_sided_pairs = one_sided;
            let corners = |i: usize| {
                let f = &fans[i];
                let m = f.ring.len();
                let pairs = if f.closed { m } else { m.saturating_sub(1) };
                if pairs == 0 || (f.closed && m < 3) {
                    return None;
                }
                let verts: Vec<(VKey, DVec3, u8)> = (0..pairs)
                    .map(|k| {
                        let mut t = [i, f.ring[k], f.ring[(k + 1) % m]];
                        t.sort_unstable();
                        let refs = t.map(PlaneRef::Panel);
                        let (p, fl) = ctx.solve(refs);
                        let key = if full.binary_search(&t).is_ok() {
                            VKey::Planes(refs)
                        } else {
                            VKey::Own(i, refs)
                        };
                        (key, p, fl)
                    })
                    .collect();
                Some(verts)
            };
            let fan = |i: usize| (fans[i].ring.as_slice(), fans[i].closed);
            let (polys, by_design) = clip_panels(&ctx, real, fan, corners, true, VKey::FarOwn)?;
            (polys, false, by_design)
        }
    };
    let (mut polys, reverse, mut by_design) = (polys, reverse, by_design);
    if real < n {
        polys = seam::real_polygons(&ctx, polys, &real_of, real);
        by_design.truncate(real);
    }
    let mut cuts = boundary.planes;
    let mut border_stats = None;
    if boundary
        .borders
        .iter()
        .any(|b| b.cut == border::BorderCut::Normal)
    {
        let normals: Vec<DVec3> = ctx.tangents[..real].iter().map(|t| t.normal).collect();
        let (planes, bstats) = border_planes::finish_planes(
            surface,
            &boundary.borders,
            cuts.len(),
            &normals,
            &mut polys,
        );
        cuts.extend(planes);
        border_stats = Some(bstats);
    }
    if cuts.len() >= tpi::MAX_SEEDS {
        return Err(PlanarizeError::BadCut {
            side: "region".into(),
            reason: format!(
                "{} cut planes; the planarization takes at most {}",
                cuts.len(),
                tpi::MAX_SEEDS - 1
            ),
        });
    }
    dropped_diagnostics(&seeds[..real], &polys, &by_design, &mut diags);
    let mut tangents = ctx.tangents;
    tangents.truncate(real);
    let mut seeds = seeds;
    seeds.truncate(real);
    let (mut mesh, astats, adiags) = assemble::assemble(seeds, &tangents, polys, reverse);
    if mesh.panels.is_empty() {
        return Err(PlanarizeError::NoPanels);
    }
    stats.unmatched_sides = astats.unmatched_sides;
    diags.extend(adiags);
    if stats.one_sided_pairs > 0 {
        diags.push(Diagnostic::new(
            Level::Info,
            "one-sided-neighbours",
            format!(
                "{} neighbour pairs are one-sided (paper strategy): the panels may leave gaps or overlap",
                stats.one_sided_pairs
            ),
        ));
    }
    if stats.unmatched_sides > 0 {
        diags.push(Diagnostic::new(
            Level::Warning,
            "open-sides",
            format!(
                "{} panel sides have no matching side in their neighbour: the mesh is not watertight",
                stats.unmatched_sides
            ),
        ));
    }
    flag_diagnostics(&mesh, &mut diags);
    mesh.cuts = cuts;
    mesh.spacing = h;
    mesh.diagnostics = diags;
    let mut quality = quality::measure(surface, &input.domain, &mesh, &stats);
    quality.border = border_stats;
    Ok(Planarized {
        mesh: Arc::new(mesh),
        quality,
        neighbour_stats,
        tpi_stats: stats,
    })
}

/// Peels the hull slivers whose vertex is far or degenerate ([`peel::peel_hull`]) off the
/// triangles, their vertices and, when given, their twins, in place; returns how many went.
fn peel_slivers(
    ctx: &Ctx,
    triangles: &mut Vec<[usize; 3]>,
    tri_v: &mut Vec<(DVec3, u8)>,
    twins: Option<&mut neighbours::Twins>,
) -> usize {
    let bad: Vec<bool> = tri_v.iter().map(|&v| usable(v).is_none()).collect();
    let keep = peel::peel_hull(ctx.seeds.len(), triangles, &bad);
    let before = triangles.len();
    retain_slots(triangles, tri_v, &keep);
    if let Some(twins) = twins {
        twins.retain(&keep);
    }
    before - triangles.len()
}

/// Keeps the triangles (and their vertices) whose `keep` is set, in order, in place: a large
/// shell holds one copy of its triangles, not two.
fn retain_slots(triangles: &mut Vec<[usize; 3]>, tri_v: &mut Vec<(DVec3, u8)>, keep: &[bool]) {
    let mut k = 0;
    for (t, &kept) in keep.iter().enumerate() {
        if kept {
            triangles[k] = triangles[t];
            tri_v[k] = tri_v[t];
            k += 1;
        }
    }
    triangles.truncate(k);
    tri_v.truncate(k);
}

/// The finished panel of hull seed `s` from its open fan (the TPI vertex of each consecutive
/// ring pair), as the panels get it, or `None` when it does not close or a vertex is flagged.
fn finish_open_panel(
    ctx: &Ctx,
    s: usize,
    ring: &[usize],
    verts: &[DVec3],
    ccw: bool,
) -> Option<Vec<DVec3>> {
    let corners: Vec<(VKey, DVec3, u8)> = verts
        .iter()
        .enumerate()
        .map(|(k, &p)| (VKey::Planes(triangle_refs([s, ring[k], ring[k + 1]])), p, 0))
        .collect();
    let far = |a: usize, b: usize| VKey::Far(a.min(b), a.max(b));
    let poly = close_and_clip(ctx, s, ring, &corners, false, ccw, far).ok()?;
    poly.iter()
        .map(|c| usable((c.point, c.flags)))
        .collect::<Option<Vec<DVec3>>>()
}

/// Builds seed `i`'s polygon and clips it by the cuts: an open fan's rays are joined by a
/// straight far side first, by an arc through the fan's gap if that leaves the panel open.
fn close_and_clip(
    ctx: &Ctx,
    i: usize,
    ring: &[usize],
    verts: &[(VKey, DVec3, u8)],
    closed: bool,
    ccw: bool,
    far: impl Fn(usize, usize) -> VKey + Copy,
) -> Result<Vec<Corner>, ()> {
    let poly = tpi::fan_polygon(ctx, i, ring, verts, closed, None, far);
    match tpi::clip_all(ctx, i, ring, poly) {
        Ok(p) => Ok(p),
        Err(()) if !closed => {
            let poly = tpi::fan_polygon(ctx, i, ring, verts, closed, Some(ccw), far);
            tpi::clip_all(ctx, i, ring, poly)
        }
        Err(()) => Err(()),
    }
}

/// A panel's clipped polygon, or why it could not be closed.
type Clipped = Result<Vec<Corner>, PlanarizeError>;

/// Every seed's panel from its fan (`fan(i)`: ring and whether it closes; `corners(i)`: its
/// TPI corners, `None` for no panel), clipped by the borders; seeds from `real` on are ghosts
/// of a joined seam. Returns the polygons and, for
/// each seed, whether its panel was cut away wholly by design (its seed lies outside a border
/// that clipped it).
///
/// Each panel is first clipped by its own borders ([`tpi::own_borders`]): those near it in uv,
/// so a plane that crosses the shell again far from its side (a meridian plane of a sphere
/// band, a latitude plane of a torus) leaves the panels there whole. Then, until nothing
/// changes, two neighbours whose shared side came out differently are clipped by each other's
/// borders too ([`owed_borders`]): a shared side is cut alike in both panels and the mesh stays
/// watertight. An open fan the borders leave open is tried again with its rays
/// joined by an arc (`ccw`: the ring's sense seen from the normal).
fn clip_panels<'r>(
    ctx: &Ctx,
    real: usize,
    fan: impl Fn(usize) -> (&'r [usize], bool) + Sync,
    corners: impl Fn(usize) -> Option<Vec<(VKey, DVec3, u8)>> + Sync,
    ccw: bool,
    far: impl Fn(usize, usize) -> VKey + Copy + Sync,
) -> Result<(Vec<Vec<Corner>>, Vec<bool>), PlanarizeError> {
    let n = ctx.seeds.len();
    let polygon = |i: usize, arc: Option<bool>| {
        let (ring, closed) = fan(i);
        corners(i)
            .map(|verts| tpi::fan_polygon(ctx, i, ring, &verts, closed, arc, far))
            .unwrap_or_default()
    };
    // A ghost (`i ≥ real`) at the outer edge of a seam's margin has no border to close it:
    // it is only there for its neighbours, and left empty.
    let unclosed = |i: usize| {
        if i < real {
            Err(tpi::unclosed(&ctx.seeds[i]))
        } else {
            Ok(Vec::new())
        }
    };
    // The straight-sided polygon clipped by `order`, else tried again with the arc.
    let or_arc = |i: usize, order: &[usize], straight: Result<Vec<Corner>, ()>| match straight {
        Ok(p) => Ok(p),
        Err(()) if !fan(i).1 => {
            tpi::clip_by(ctx, i, order, polygon(i, Some(ccw))).or_else(|()| unclosed(i))
        }
        Err(()) => unclosed(i),
    };
    let clip =
        |i: usize, order: &[usize]| or_arc(i, order, tpi::clip_by(ctx, i, order, polygon(i, None)));
    // A ghost is clipped by the borders near it only: one its near borders leave open lies at
    // the outer edge of the margin, and is left empty and out of the agreement below.
    let first: Vec<(Vec<usize>, Clipped)> = (0..n)
        .into_par_iter()
        .map(|i| {
            if i >= real {
                let order = tpi::near_borders(ctx, i, fan(i).0).0;
                let poly = tpi::clip_by(ctx, i, &order, polygon(i, None)).unwrap_or_default();
                return (order, Ok(poly));
            }
            let (order, clipped) = tpi::own_borders(ctx, i, fan(i).0, polygon(i, None));
            let poly = or_arc(i, &order, clipped);
            (order, poly)
        })
        .collect();
    let (mut orders, polys): (Vec<Vec<usize>>, Vec<_>) = first.into_iter().unzip();
    let mut polys = polys.into_iter().collect::<Result<Vec<_>, _>>()?;
    // First only the borders that cross a side; if sides still differ (a border crossing a
    // side twice can remove it in one panel only), every border either panel lacks.
    let mut unify = false;
    loop {
        let mut owed = owed_borders(ctx, &orders, &polys, real, unify);
        if owed.is_empty() {
            if unify {
                break;
            }
            unify = true;
            continue;
        }
        owed.sort_unstable();
        owed.dedup();
        for &(j, b) in &owed {
            orders[j].push(b);
            // In border order (one-plane cuts first), as `own_borders` gives them.
            orders[j].sort_unstable();
        }
        let mut touched: Vec<usize> = owed.iter().map(|&(j, _)| j).collect();
        touched.dedup();
        let redone = touched
            .par_iter()
            .map(|&j| clip(j, &orders[j]))
            .collect::<Result<Vec<_>, _>>()?;
        for (&j, poly) in touched.iter().zip(redone) {
            polys[j] = poly;
        }
    }
    let by_design = (0..n)
        .map(|i| polys[i].is_empty() && tpi::seed_outside(ctx, i, &orders[i]))
        .collect();
    Ok((polys, by_design))
}

/// The (panel, border) pairs that make shared sides agree. Where a panel's side on a
/// neighbour's plane has no matching side (the same two corners, the other way) in the
/// neighbour, each of the two gets the borders only the other was clipped by that cross its
/// own side there (an end outside); a neighbour left with no side there at all gets all of
/// them (a border crossing the side twice removed it there). Clipped by the same borders in
/// the same order, a shared side is cut alike in both panels: its ends and every crossing on
/// it are found from the same corners. With `unify`, each gets every border only the other has.
/// Seeds from `real` on are ghosts.
fn owed_borders(
    ctx: &Ctx,
    orders: &[Vec<usize>],
    polys: &[Vec<Corner>],
    real: usize,
    unify: bool,
) -> Vec<(usize, usize)> {
    let n = polys.len();
    let sides_on = |p: usize, q: usize| {
        let poly = &polys[p];
        let m = poly.len();
        (0..m)
            .filter(move |&k| poly[k].side == Some(PlaneRef::Panel(q)))
            .map(move |k| (k, poly[k].key, poly[(k + 1) % m].key))
    };
    // The borders `q` has and `p` lacks that `p` must take for its side on τ_q.
    let lacks = |p: usize, q: usize| {
        let mine: Vec<usize> = sides_on(p, q).map(|(k, _, _)| k).collect();
        let poly = &polys[p];
        let m = poly.len();
        orders[q]
            .iter()
            .copied()
            .filter(|b| !orders[p].contains(b))
            .filter(|&b| {
                unify
                    || mine.is_empty()
                    || mine
                        .iter()
                        .any(|&k| tpi::crosses(ctx, b, &[poly[k], poly[(k + 1) % m]]))
            })
            .map(move |b| (p, b))
            .collect::<Vec<_>>()
    };
    (0..n)
        .into_par_iter()
        .flat_map_iter(|i| {
            let mut owed = Vec::new();
            for c in &polys[i] {
                let Some(PlaneRef::Panel(j)) = c.side else {
                    continue;
                };
                // An empty ghost (the margin's outer edge) asks and owes nothing.
                let dead = |p: usize| p >= real && polys[p].is_empty();
                if j >= n || orders[i] == orders[j] || dead(i) || dead(j) {
                    continue;
                }
                let matched = sides_on(i, j)
                    .all(|(_, a, b)| sides_on(j, i).any(|(_, x, y)| (x, y) == (b, a)));
                if !matched {
                    owed.extend(lacks(j, i));
                    owed.extend(lacks(i, j));
                }
            }
            owed
        })
        .collect()
}

/// The diagnostics of the panels that clipping left empty: an info for those cut away by
/// design (their seed lies outside a border), an error for those lost (no cut closes them, or
/// a cut took an inner part of the shell away: a hole).
fn dropped_diagnostics(
    seeds: &[SeedPoint],
    polys: &[Vec<Corner>],
    by_design: &[bool],
    diags: &mut Vec<Diagnostic>,
) {
    let (mut clipped, mut lost) = (Vec::new(), Vec::new());
    for (i, p) in polys.iter().enumerate() {
        if p.is_empty() {
            if by_design[i] {
                clipped.push(seeds[i].id);
            } else {
                lost.push(seeds[i].id);
            }
        }
    }
    if !clipped.is_empty() {
        diags.push(
            Diagnostic::new(
                Level::Info,
                "panel-clipped",
                format!(
                    "{} seeds lie outside the border and their panels were cut away (seeds {:?})",
                    clipped.len(),
                    clipped
                ),
            )
            .with_seeds(clipped),
        );
    }
    if !lost.is_empty() {
        diags.push(
            Diagnostic::new(
                Level::Error,
                "panel-lost",
                format!(
                    "{} panels inside the border were cut away (a hole in the shell): a cut plane crosses the shell away from its side; use kind = \"normal\" for that side (seeds {:?})",
                    lost.len(),
                    lost
                ),
            )
            .with_seeds(lost),
        );
    }
}

/// Diagnostics for flagged vertices, naming the panels around them.
fn flag_diagnostics(mesh: &PanelMesh, diags: &mut Vec<Diagnostic>) {
    for (flag, code, what) in [
        (
            VertexFlag::Degenerate,
            "degenerate-vertex",
            "meet in nearly parallel tangent planes (three seeds share one tangent plane); placed by least squares",
        ),
        (
            VertexFlag::Far,
            "far-vertex",
            "lie farther than far_factor seed spacings from their seeds",
        ),
    ] {
        let ids: Vec<usize> = mesh
            .vertices
            .iter()
            .filter(|v| v.flags.contains(&flag))
            .map(|v| v.id)
            .collect();
        if ids.is_empty() {
            continue;
        }
        let mut panels: Vec<usize> = Vec::new();
        for p in &mesh.panels {
            if p.vertices.iter().any(|v| ids.binary_search(v).is_ok()) {
                panels.push(p.id);
            }
        }
        let shown: Vec<usize> = ids.iter().copied().take(20).collect();
        diags.push(
            Diagnostic::new(
                Level::Warning,
                code,
                format!(
                    "{} vertices {what} (vertices {:?}{})",
                    ids.len(),
                    shown,
                    if ids.len() > 20 { ", …" } else { "" }
                ),
            )
            .with_panels(panels),
        );
    }
}

/// The seeds as (id, uv) in id order, checked: ids unique, uv inside the domain, no two at
/// the same uv.
fn checked_seeds(input: &PlanarizeInput) -> Result<Vec<(usize, DVec2)>, PlanarizeError> {
    if input.seeds.len() >= tpi::MAX_SEEDS {
        return Err(PlanarizeError::TooManySeeds {
            count: input.seeds.len(),
            max: tpi::MAX_SEEDS - 1,
        });
    }
    let d = &input.domain;
    let mut raw = input.seeds.clone();
    raw.sort_by_key(|s| s.0);
    for w in raw.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(PlanarizeError::DuplicateSeedId { id: w[0].0 });
        }
    }
    for &(id, uv) in &raw {
        if !uv.is_finite() || !d.contains(uv.x, uv.y) {
            return Err(PlanarizeError::SeedOutsideDomain {
                id,
                u: uv.x,
                v: uv.y,
                u0: d.u[0],
                u1: d.u[1],
                v0: d.v[0],
                v1: d.v[1],
            });
        }
    }
    let mut by_uv: Vec<(DVec2, usize)> = raw.iter().map(|&(id, uv)| (uv, id)).collect();
    by_uv.par_sort_unstable_by(|a, b| {
        a.0.x
            .total_cmp(&b.0.x)
            .then(a.0.y.total_cmp(&b.0.y))
            .then(a.1.cmp(&b.1))
    });
    for w in by_uv.windows(2) {
        if w[0].0 == w[1].0 {
            let (a, b) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
            return Err(PlanarizeError::DuplicateSeedUv {
                a,
                b,
                u: w[0].0.x,
                v: w[0].0.y,
            });
        }
    }
    Ok(raw)
}

/// The seeds' surface geometry, in the order of `raw`; seeds where it is not finite or the
/// normal vanishes are dropped with a diagnostic.
fn seed_geometry(
    surface: &dyn Surface,
    flip_normal: bool,
    raw: &[(usize, DVec2)],
    diags: &mut Vec<Diagnostic>,
) -> Result<Vec<SeedPoint>, PlanarizeError> {
    let geo: Vec<_> = raw
        .par_iter()
        .map(|&(id, uv)| (id, uv, surface.geometry(uv.x, uv.y, flip_normal)))
        .collect();
    let mut kept = Vec::with_capacity(geo.len());
    let mut dropped = Vec::new();
    for (id, uv, g) in geo {
        match g {
            Ok(geo) if geo.point.is_finite() && geo.normal.is_finite() => {
                kept.push(SeedPoint { id, uv, geo })
            }
            Ok(_) => {
                dropped.push(id);
                diags.push(
                    Diagnostic::new(
                        Level::Warning,
                        "seed-not-finite",
                        format!(
                            "seed {id} at uv ({}, {}): the surface is not finite there; the seed is dropped",
                            uv.x, uv.y
                        ),
                    )
                    .with_seeds(vec![id]),
                );
            }
            Err(e) => {
                dropped.push(id);
                diags.push(
                    Diagnostic::new(
                        Level::Warning,
                        "seed-degenerate-normal",
                        format!(
                            "seed {id} at uv ({}, {}): {e}; the seed is dropped",
                            uv.x, uv.y
                        ),
                    )
                    .with_seeds(vec![id]),
                );
            }
        }
    }
    if kept.len() < 3 {
        return Err(PlanarizeError::TooFewSeeds {
            kept: kept.len(),
            dropped,
        });
    }
    Ok(kept)
}

/// Seed spacing h: the median over seeds of the 3D distance to the nearest neighbour in the
/// neighbour structure (a Delaunay graph contains every nearest-neighbour pair in uv, which on a
/// smooth surface at seed scale are the nearest in 3D too).
fn spacing(seeds: &[SeedPoint], hood: &Neighbourhood) -> f64 {
    let n = seeds.len();
    let mut nearest = vec![f64::INFINITY; n];
    let dist = |a: usize, b: usize| (seeds[a].geo.point - seeds[b].geo.point).length();
    let mut see = |a: usize, b: usize, d: f64| {
        if d > 0.0 {
            nearest[a] = nearest[a].min(d);
            nearest[b] = nearest[b].min(d);
        }
    };
    match hood {
        Neighbourhood::Global(t) => {
            // The lengths in parallel, the minima (order-free) in one pass.
            let sides: Vec<[f64; 3]> = t
                .triangles
                .par_iter()
                .map(|&[a, b, c]| [dist(a, b), dist(b, c), dist(c, a)])
                .collect();
            for (&[a, b, c], [ab, bc, ca]) in t.triangles.iter().zip(sides) {
                see(a, b, ab);
                see(b, c, bc);
                see(c, a, ca);
            }
        }
        Neighbourhood::PerSeed(fans) => {
            for (i, f) in fans.iter().enumerate() {
                for &j in &f.ring {
                    if j < n {
                        see(i, j, dist(i, j));
                    }
                }
            }
        }
    }
    let mut finite: Vec<f64> = nearest.into_iter().filter(|d| d.is_finite()).collect();
    if finite.is_empty() {
        return 1.0;
    }
    let mid = finite.len() / 2;
    let (_, m, _) = finite.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

#[cfg(test)]
pub(crate) mod tests;
