//! TPI vertices and panels as the dual of the neighbour triangulation (DESIGN §4), closed and
//! clipped by the boundary cuts.
//!
//! Everything here is symbolic first: a panel is a cycle of corners, each corner knows which
//! three planes define it ([`VKey`]) and each side knows the plane it lies on besides the
//! panel's own. Clipping by a cut (Sutherland–Hodgman on that cycle) creates the new corner
//! τ_i ∩ s ∩ β from the plane triple, solved in a canonical (sorted) order, so a vertex shared by
//! several panels is computed from the same inputs by the same flops and is bit-identical in all
//! of them; since a shared corner is classified against a cut by the same numbers in every
//! panel, the panels are cut consistently and the mesh stays watertight.

use super::border::{Border, BorderCut};
use super::error::PlanarizeError;
use super::mesh::{PlaneRef, SeedPoint};
use super::neighbours::{corner_offsets, TriangleFan};
use crate::geom::{intersect_three_planes, Plane};
use crate::surface::Surface;
use glam::DVec3;
use rayon::prelude::*;

/// Conditioning floor for a TPI vertex: |det| of the three unit normals (the volume they span,
/// in [0, 1]) below which the exact solve is meaningless. The solve is done about the seeds'
/// centroid, so its error is about ε/|det| seed spacings: 1e-9 keeps it below 1e-7·h, and three
/// planes that share a direction (coincident tangent planes on a torus's top circle, the
/// rulings of a cylinder) fall under it (their |det| is f64 noise, ~1e-17).
pub const TPI_MIN_DET: f64 = 1e-9;

/// |n_a × n_b| below which two tangent planes count as parallel for a boundary ray: the ray
/// then runs in τ_a perpendicular to the seeds' chord instead of along the (undefined) line.
pub const RAY_PARALLEL_SIN: f64 = 1e-9;

/// |sin| of the angle between a hull ray's line τ_a ∩ τ_b and the seeds' chord below which the
/// line runs along the chord: both seeds lie on one asymptotic line of the surface (a hypar's
/// ruling), where the planes' rounding alone decides which side of the chord the line leans to
/// (about 1e-15 of the normals' spread); 1e-9 is far above that noise and far below any real
/// lean (a jittered seed moves the line by a fraction of a radian).
pub const RAY_ALONG_CHORD_SIN: f64 = 1e-9;

/// The far end of an open fan's outer rays, in multiples of the seeds' extent (bounding-box
/// diagonal plus the far distance): far enough that every cut plane crosses the rays before.
pub const RAY_LENGTH_FACTOR: f64 = 16.0;

/// Flag bits of a symbolic corner (mapped to [`super::mesh::VertexFlag`] at the end).
pub(crate) const FLAG_DEGENERATE: u8 = 1;
/// Farther than `far_factor`·h from its seeds.
pub(crate) const FLAG_FAR: u8 = 2;
/// Placed by the least-squares fallback.
pub(crate) const FLAG_LEAST_SQUARES: u8 = 4;

/// What defines a corner, and so which corners of different panels are the same vertex.
/// `PlaneRef::Panel` holds seed indices (into the kept seeds) here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum VKey {
    /// The intersection of three planes (sorted): shared by every panel that has it.
    Planes([PlaneRef; 3]),
    /// `paper`: a triple that not all three fans contain; owned by one panel.
    Own(usize, [PlaneRef; 3]),
    /// The far end of the ray on τ_a ∩ τ_b (a < b), shared by the two hull panels.
    Far(usize, usize),
    /// `paper`: a panel's own far ray end (panel, neighbour).
    FarOwn(usize, usize),
    /// A point on a panel's far side made by a cut (panel, serial). Never survives.
    Local(usize, usize),
    /// A point of the arc that joins an open fan's two rays far out (panel, index).
    Arc(usize, usize),
}

/// Bits per field of a [`VKey::packed`] key: a 3-bit variant tag and four 31-bit fields fill
/// 127 bits of a u128.
const PACKED_FIELD_BITS: u32 = 31;

/// A packed [`PlaneRef::Cut`]'s bit: above every panel index, so panels sort before cuts as
/// [`PlaneRef`]'s derived order has them.
const PACKED_CUT_BIT: u128 = 1 << (PACKED_FIELD_BITS - 1);

/// The most seeds (and cut planes) the planarization takes: every seed and cut index must fit
/// a packed key's plane field (30 bits). A billion seeds would need terabytes long before this.
pub const MAX_SEEDS: usize = 1 << (PACKED_FIELD_BITS - 1);

/// A [`VKey`] packed into one integer ([`VKey::packed`]): 16 bytes where the key takes 64, so
/// a large shell's corners take half the memory, and sorting them compares integers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct PackedKey(pub u128);

/// The variant tags of a packed key, in [`VKey`]'s declaration order.
const TAG_PLANES: u128 = 0;
const TAG_OWN: u128 = 1;
const TAG_FAR: u128 = 2;
const TAG_FAR_OWN: u128 = 3;
const TAG_LOCAL: u128 = 4;
const TAG_ARC: u128 = 5;

impl PackedKey {
    /// Whether the key is a point at the far end of an open fan (must be cut away): every
    /// variant after `Own`.
    pub(crate) fn is_far(self) -> bool {
        self.tag() >= TAG_FAR
    }

    fn tag(self) -> u128 {
        self.0 >> (4 * PACKED_FIELD_BITS)
    }

    /// The key back.
    pub fn unpack(self) -> VKey {
        let mask = (1u128 << PACKED_FIELD_BITS) - 1;
        let field = |k: u32| ((self.0 >> ((3 - k) * PACKED_FIELD_BITS)) & mask) as usize;
        let plane = |k: u32| {
            let f = field(k);
            if f as u128 & PACKED_CUT_BIT != 0 {
                PlaneRef::Cut(f & !(PACKED_CUT_BIT as usize))
            } else {
                PlaneRef::Panel(f)
            }
        };
        match self.tag() {
            TAG_PLANES => VKey::Planes([plane(0), plane(1), plane(2)]),
            TAG_OWN => VKey::Own(field(0), [plane(1), plane(2), plane(3)]),
            TAG_FAR => VKey::Far(field(0), field(1)),
            TAG_FAR_OWN => VKey::FarOwn(field(0), field(1)),
            TAG_LOCAL => VKey::Local(field(0), field(1)),
            _ => VKey::Arc(field(0), field(1)),
        }
    }
}

impl VKey {
    /// The key as one integer in the same order as the key's derived `Ord` (variant, then the
    /// fields in turn), for seed and cut indices below [`MAX_SEEDS`].
    pub fn packed(&self) -> PackedKey {
        let plane = |r: PlaneRef| match r {
            PlaneRef::Panel(s) => s as u128,
            PlaneRef::Cut(c) => PACKED_CUT_BIT | c as u128,
        };
        let pair = |a: usize, b: usize| [a as u128, b as u128, 0, 0];
        let (tag, fields) = match *self {
            VKey::Planes([a, b, c]) => (TAG_PLANES, [plane(a), plane(b), plane(c), 0]),
            VKey::Own(i, [a, b, c]) => (TAG_OWN, [i as u128, plane(a), plane(b), plane(c)]),
            VKey::Far(a, b) => (TAG_FAR, pair(a, b)),
            VKey::FarOwn(a, b) => (TAG_FAR_OWN, pair(a, b)),
            VKey::Local(a, b) => (TAG_LOCAL, pair(a, b)),
            VKey::Arc(a, b) => (TAG_ARC, pair(a, b)),
        };
        debug_assert!(fields.iter().all(|&f| f < 1 << PACKED_FIELD_BITS));
        PackedKey(
            fields
                .iter()
                .fold(tag, |key, &f| (key << PACKED_FIELD_BITS) | f),
        )
    }
}

/// One corner of a symbolic panel polygon and the side that leaves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Corner {
    /// What defines the corner.
    pub key: PackedKey,
    /// Its position.
    pub point: DVec3,
    /// `FLAG_*` bits.
    pub flags: u8,
    /// The plane (other than the panel's own) that the side from this corner to the next lies
    /// on; `None` for the side joining an open fan's two rays far out.
    pub side: Option<PlaneRef>,
}

/// The planes and scales the symbolic construction works with.
pub(crate) struct Ctx<'a> {
    /// Kept seeds.
    pub seeds: &'a [SeedPoint],
    /// Tangent planes, by seed index.
    pub tangents: Vec<Plane>,
    /// One-plane cuts (normal out of the shell), by [`PlaneRef::Cut`] index.
    pub cuts: Vec<Plane>,
    /// Every border, one-plane ones first; a panel is cut only by the borders that reach it.
    pub borders: &'a [Border],
    /// The surface the `normal` borders follow (`None` where no panel is clipped).
    pub surface: Option<&'a dyn Surface>,
    /// `far_factor`·h.
    pub far_dist: f64,
    /// Length of the open fans' outer rays beyond the seeds' region.
    pub ray_len: f64,
    /// The seeds' centroid: the rays end at least `ray_len` from it.
    pub centre: DVec3,
}

impl Ctx<'_> {
    fn plane(&self, r: PlaneRef) -> &Plane {
        match r {
            PlaneRef::Panel(i) => &self.tangents[i],
            PlaneRef::Cut(c) => &self.cuts[c],
        }
    }

    /// τ/β triple intersection from sorted refs, solved about the centroid of the seeds among
    /// them (the same inputs in the same order wherever the triple occurs).
    pub fn solve(&self, refs: [PlaneRef; 3]) -> (DVec3, u8) {
        let mut anchor = DVec3::ZERO;
        let mut count = 0.0;
        for r in refs {
            if let PlaneRef::Panel(i) = r {
                anchor += self.seeds[i].geo.point;
                count += 1.0;
            }
        }
        if count > 0.0 {
            anchor /= count;
        }
        let local = refs.map(|r| {
            let p = self.plane(r);
            Plane {
                normal: p.normal,
                offset: p.offset - p.normal.dot(anchor),
            }
        });
        let r = intersect_three_planes([&local[0], &local[1], &local[2]], TPI_MIN_DET, DVec3::ZERO);
        let mut flags = 0;
        if r.det < TPI_MIN_DET {
            flags |= FLAG_DEGENERATE | FLAG_LEAST_SQUARES;
        }
        if r.point.length() > self.far_dist {
            flags |= FLAG_FAR;
        }
        (anchor + r.point, flags)
    }

    /// The far end of the ray on τ_a ∩ τ_b leaving `from` (the vertex of the triangle
    /// (a, b, third)) away from the third seed. Canonical in (a, b).
    fn far_point(&self, a: usize, b: usize, third: usize, from: DVec3) -> DVec3 {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let (pl, ph) = (self.seeds[lo].geo.point, self.seeds[hi].geo.point);
        let (nl, nh) = (self.seeds[lo].geo.normal, self.seeds[hi].geo.normal);
        let mut dir = nl.cross(nh);
        if !(dir.length() > RAY_PARALLEL_SIN) {
            dir = nl.cross(ph - pl);
        }
        let dir = dir.normalize_or_zero();
        // "Away from the third seed" is measured across the chord within the surface: along
        // b = n̄ × chord, the in-surface perpendicular of the chord (a steep surface would
        // otherwise let the ray's normal component decide).
        let b = (nl + nh).cross(ph - pl);
        let mid = 0.5 * (pl + ph);
        let away = (self.seeds[third].geo.point - mid).dot(b);
        let across = dir.dot(b.normalize_or_zero());
        let dir = if across.abs() <= RAY_ALONG_CHORD_SIN {
            // The line runs along the chord (both seeds on one asymptotic line, e.g. a ruling
            // of a hypar): "away from the third seed" is rounding noise. Take the hull's own
            // sense instead, from the hull edge's start to its end (the ccw triangle runs
            // start → end → third), the same for both panels of the edge. Then every ray of a
            // straight run of hull edges points the same way and the corner panel, whose two
            // rays both run along the hull, stays counter-clockwise.
            let uv = |k: usize| self.seeds[k].uv;
            let ccw = (uv(hi) - uv(lo)).perp_dot(uv(third) - uv(lo)) > 0.0;
            let along = if ccw { ph - pl } else { pl - ph };
            if dir.dot(along) < 0.0 {
                -dir
            } else {
                dir
            }
        } else if across * away > 0.0 {
            -dir
        } else {
            dir
        };
        from + dir * (self.ray_len + (from - self.centre).length())
    }
}

/// The TPI vertex of each triangle `[a, b, c]` of `seeds`: where the three seeds' tangent
/// planes meet, solved about their centroid exactly as the planarization solves a global
/// triangulation's vertices, or `None` where the planes are degenerate (|det| below
/// [`TPI_MIN_DET`]) or meet farther than `far_dist` from that centroid (the planarization uses
/// `far_factor` × the seed spacing). In parallel, in triangle order.
pub fn triangle_vertices(
    seeds: &[SeedPoint],
    triangles: &[[usize; 3]],
    far_dist: f64,
) -> Vec<Option<DVec3>> {
    let ctx = Ctx {
        seeds,
        tangents: seeds.iter().map(SeedPoint::tangent_plane).collect(),
        cuts: Vec::new(),
        borders: &[],
        surface: None,
        far_dist,
        // Only the far rays of open fans use these; a triangle's vertex does not.
        ray_len: 0.0,
        centre: DVec3::ZERO,
    };
    solve_all(&ctx, triangles).into_iter().map(usable).collect()
}

/// The sorted plane references of a triangle's TPI vertex.
pub(crate) fn triangle_refs([a, b, c]: [usize; 3]) -> [PlaneRef; 3] {
    sorted([PlaneRef::Panel(a), PlaneRef::Panel(b), PlaneRef::Panel(c)])
}

/// A solved vertex as the untangle pass sees it: `None` when flagged far or degenerate.
pub(crate) fn usable((p, flags): (DVec3, u8)) -> Option<DVec3> {
    (flags & (FLAG_FAR | FLAG_DEGENERATE) == 0).then_some(p)
}

/// The TPI vertex of every triangle.
pub(crate) fn solve_all(ctx: &Ctx, all: &[[usize; 3]]) -> Vec<(DVec3, u8)> {
    all.par_iter()
        .map(|&t| ctx.solve(triangle_refs(t)))
        .collect()
}

/// Sorted triple of refs.
pub(crate) fn sorted(mut r: [PlaneRef; 3]) -> [PlaneRef; 3] {
    r.sort_unstable();
    r
}

/// Fans of every seed of a triangulation (ccw in uv). A seed in no triangle gets an empty fan.
pub(crate) fn global_fans(n: usize, tris: &[[usize; 3]]) -> Result<Vec<TriangleFan>, usize> {
    // CSR of (b, c, t) per corner a: in a's fan, triangle t runs from neighbour b to c (ccw).
    let count = corner_offsets(n, tris);
    let mut fill = count.clone();
    let mut entries = vec![(0usize, 0usize, 0usize); tris.len() * 3];
    for (ti, t) in tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            entries[fill[a]] = (b, c, ti);
            fill[a] += 1;
        }
    }
    (0..n)
        .into_par_iter()
        .map(|i| {
            let es = &entries[count[i]..count[i + 1]];
            if es.is_empty() {
                return Ok(TriangleFan::default());
            }
            // Start at an entry whose b is no entry's c (the hull start), else anywhere.
            let start = es
                .iter()
                .position(|e| !es.iter().any(|f| f.1 == e.0))
                .unwrap_or(0);
            let closed = es.iter().all(|e| es.iter().any(|f| f.1 == e.0));
            let mut ring = vec![es[start].0];
            let mut tri_list = Vec::with_capacity(es.len());
            let mut cur = start;
            for _ in 0..es.len() {
                let (_, c, t) = es[cur];
                tri_list.push(t);
                if closed && c == ring[0] {
                    break;
                }
                ring.push(c);
                match es.iter().position(|f| f.0 == c) {
                    Some(next) => cur = next,
                    None => break,
                }
            }
            if tri_list.len() != es.len() || (closed && ring.len() != tri_list.len()) {
                return Err(i);
            }
            Ok(TriangleFan {
                ring,
                tris: tri_list,
                closed,
            })
        })
        .collect()
}

/// The symbolic polygon of seed `i` from a fan: `verts[k]` is the corner between ring[k] and
/// ring[k+1]. Open fans are closed by their two outer rays joined far out. `far_key` makes the
/// key of a ray end (i, neighbour). The ray ends are joined by a straight far side when `ccw`
/// is `None`, else by an arc through the fan's gap (`ccw`: whether the ring runs
/// counter-clockwise seen from the normal) — the fallback where the straight side crosses the
/// cut region (a saddle whose hull ray runs back across the domain).
pub(crate) fn fan_polygon(
    ctx: &Ctx,
    i: usize,
    ring: &[usize],
    verts: &[(VKey, DVec3, u8)],
    closed: bool,
    ccw: Option<bool>,
    far_key: impl Fn(usize, usize) -> VKey,
) -> Vec<Corner> {
    let m = verts.len();
    // Exactly m for a closed fan: most panels are kept as built (until assembly, for every
    // panel at once), so spare room would cost as much as two corners per panel.
    let mut poly = Vec::with_capacity(if closed { m } else { m + 2 });
    for (k, &(key, point, flags)) in verts.iter().enumerate() {
        let next = if closed {
            ring[(k + 1) % ring.len()]
        } else {
            ring[k + 1]
        };
        poly.push(Corner {
            key: key.packed(),
            point,
            flags,
            side: Some(PlaneRef::Panel(next)),
        });
    }
    if !closed && m >= 1 && ring.len() == m + 1 {
        let (first, last) = (ring[0], ring[m]);
        let end = ctx.far_point(i, last, ring[m - 1], verts[m - 1].1);
        let start_third = if m >= 2 { ring[1] } else { last };
        let start = ctx.far_point(i, first, start_third, verts[0].1);
        poly.push(Corner {
            key: far_key(i, last).packed(),
            point: end,
            flags: 0,
            side: None,
        });
        // Join the ray ends along a circle about the seed in τ_i, through the fan's gap (the
        // polygon's own rotational sense from the last ray to the first), with a radius beyond
        // every corner: the arc lies outside every bounded cut region, wherever the rays point
        // (on a saddle a hull ray may run back across the domain).
        let Some(ccw) = ccw else {
            poly.push(Corner {
                key: far_key(i, first).packed(),
                point: start,
                flags: 0,
                side: Some(PlaneRef::Panel(first)),
            });
            return poly;
        };
        let centre = ctx.seeds[i].geo.point;
        let n = ctx.tangents[i].normal;
        let (e1, e2) = super::mesh::frame(n);
        let radius = 2.0
            * verts
                .iter()
                .map(|v| (v.1 - centre).length())
                .chain([(end - centre).length(), (start - centre).length()])
                .fold(0.0_f64, f64::max);
        let angle = |x: DVec3| (x - centre).dot(e2).atan2((x - centre).dot(e1));
        let (a0, a1) = (angle(end), angle(start));
        let tau = std::f64::consts::TAU;
        let sweep = if ccw {
            (a1 - a0).rem_euclid(tau)
        } else {
            -(a0 - a1).rem_euclid(tau)
        };
        let steps = ((sweep.abs() / (std::f64::consts::PI / 8.0)).ceil() as usize).max(1);
        for k in 0..=steps {
            let a = a0 + sweep * k as f64 / steps as f64;
            poly.push(Corner {
                key: VKey::Arc(i, k).packed(),
                point: centre + radius * (a.cos() * e1 + a.sin() * e2),
                flags: 0,
                side: None,
            });
        }
        poly.push(Corner {
            key: far_key(i, first).packed(),
            point: start,
            flags: 0,
            side: Some(PlaneRef::Panel(first)),
        });
    }
    poly
}

/// Clips panel `i`'s polygon by one-plane cut `c` (keeps `signed_distance ≤ 0`); a polygon
/// wholly inside (most panels, against most cuts) comes back as it is. A new corner on a side
/// is τ_i ∩ side ∩ cut, solved from the sorted triple.
pub(crate) fn clip(
    ctx: &Ctx,
    i: usize,
    c: usize,
    poly: Vec<Corner>,
    serial: &mut usize,
) -> Vec<Corner> {
    let cut = &ctx.cuts[c];
    let d: Vec<f64> = poly.iter().map(|p| cut.signed_distance(p.point)).collect();
    sutherland_hodgman(
        i,
        PlaneRef::Cut(c),
        poly,
        &d,
        serial,
        |a, b, refs| match refs {
            Some(refs) => ctx.solve(refs),
            None => {
                let (da, db) = (cut.signed_distance(a.point), cut.signed_distance(b.point));
                (a.point.lerp(b.point, da / (da - db)), 0)
            }
        },
    )
}

/// Clips panel `i`'s polygon by a border that the panels' own planes follow
/// ([`super::border`]): its corners are classified by the side of the swept surface, a new
/// corner is where the side crosses it (on a ray, within `reach` of its inner end). The border side left is named `Cut(placeholder)`
/// until [`super::border_planes::finish_planes`] gives it its plane.
fn clip_following(
    surface: &dyn Surface,
    reach: f64,
    i: usize,
    border: &Border,
    placeholder: usize,
    poly: Vec<Corner>,
    serial: &mut usize,
) -> Vec<Corner> {
    // The far ends of open fans lie outside every border; the swept surface's side is only
    // meaningful near the border, so they are not asked.
    let d: Vec<f64> = poly
        .iter()
        .map(|p| {
            if p.key.is_far() {
                f64::INFINITY
            } else {
                border.curve.side_of(surface, p.point)
            }
        })
        .collect();
    sutherland_hodgman(
        i,
        PlaneRef::Cut(placeholder),
        poly,
        &d,
        serial,
        |a, b, _| {
            let (lo, hi) = if a.key <= b.key { (a, b) } else { (b, a) };
            let end = |c: &Corner| (c.point, c.key.is_far());
            (border.curve.crossing(surface, end(lo), end(hi), reach), 0)
        },
    )
}

/// Sutherland–Hodgman on a symbolic polygon whose corners lie at `d` from the cut (inside
/// ≤ 0): `cross(a, b, refs)` places the corner where side a → b leaves or enters, with `refs`
/// the sorted triple τ_i, the side's plane, `cut` when the side lies on a plane (then the
/// corner's key), `None` for a far side (then a corner of this panel alone).
fn sutherland_hodgman(
    i: usize,
    cut: PlaneRef,
    poly: Vec<Corner>,
    d: &[f64],
    serial: &mut usize,
    cross: impl Fn(&Corner, &Corner, Option<[PlaneRef; 3]>) -> (DVec3, u8),
) -> Vec<Corner> {
    if d.iter().all(|&x| x <= 0.0) {
        return poly;
    }
    let n = poly.len();
    let mut out = Vec::with_capacity(n + 2);
    for k in 0..n {
        let (a, b) = (&poly[k], &poly[(k + 1) % n]);
        let (a_in, b_in) = (d[k] <= 0.0, d[(k + 1) % n] <= 0.0);
        let mut crossing = |out: &mut Vec<Corner>, side: Option<PlaneRef>| {
            let refs = a.side.map(|s| sorted([PlaneRef::Panel(i), s, cut]));
            let (point, flags) = cross(a, b, refs);
            let key = match refs {
                Some(refs) => VKey::Planes(refs),
                None => {
                    *serial += 1;
                    VKey::Local(i, *serial)
                }
            };
            out.push(Corner {
                key: key.packed(),
                point,
                flags,
                side,
            });
        };
        match (a_in, b_in) {
            (true, true) => out.push(*a),
            (true, false) => {
                out.push(*a);
                crossing(&mut out, Some(cut));
            }
            (false, true) => crossing(&mut out, a.side),
            (false, false) => {}
        }
    }
    out
}

/// Clips panel `i`'s polygon by border `b`.
fn clip_by_border(
    ctx: &Ctx,
    i: usize,
    b: usize,
    poly: Vec<Corner>,
    serial: &mut usize,
) -> Vec<Corner> {
    match (&ctx.borders[b].cut, ctx.surface) {
        (BorderCut::Plane(c), _) => clip(ctx, i, *c, poly, serial),
        (BorderCut::Normal, Some(surface)) => {
            let placeholder = ctx.cuts.len() + b;
            clip_following(
                surface,
                ctx.far_dist,
                i,
                &ctx.borders[b],
                placeholder,
                poly,
                serial,
            )
        }
        (BorderCut::Normal, None) => poly,
    }
}

/// Whether a polygon still runs out to the far ends of an open fan.
pub(crate) fn is_open(poly: &[Corner]) -> bool {
    poly.iter().any(|p| p.key.is_far() || p.side.is_none())
}

/// Whether any corner of `corners` lies outside border `b` (a far end always does).
pub(crate) fn crosses(ctx: &Ctx, b: usize, corners: &[Corner]) -> bool {
    let follows = ctx.borders[b].cut == BorderCut::Normal;
    corners
        .iter()
        .any(|c| (follows && c.key.is_far()) || outside(ctx, b, c.point))
}

/// Whether `x` lies outside border `b`: beyond its plane, or on the outer side of the surface
/// a followed border sweeps.
fn outside(ctx: &Ctx, b: usize, x: DVec3) -> bool {
    let border = &ctx.borders[b];
    match (&border.cut, ctx.surface) {
        (BorderCut::Plane(p), _) => ctx.cuts[*p].signed_distance(x) > 0.0,
        (BorderCut::Normal, Some(surface)) => border.curve.side_of(surface, x) > 0.0,
        (BorderCut::Normal, None) => false,
    }
}

/// Whether border `b` reaches the panel of seed `i` in uv ([`Border::reaches`]).
fn reaches(ctx: &Ctx, b: usize, i: usize, ring: &[usize]) -> bool {
    ctx.borders[b].reaches(ctx.seeds[i].uv, ring.iter().map(|&j| ctx.seeds[j].uv))
}

/// The borders that close panel `i` (polygon `poly`, ring `ring`) by themselves: those that
/// reach it in uv, in order (the one-plane ones first), and, if they leave it open (on a saddle
/// a hull ray may run back across the shell), every other one after them.
/// Returns them with the polygon they clip `poly` to.
pub(crate) fn own_borders(
    ctx: &Ctx,
    i: usize,
    ring: &[usize],
    poly: Vec<Corner>,
) -> (Vec<usize>, Result<Vec<Corner>, ()>) {
    let (mut near, far) = near_borders(ctx, i, ring);
    let clipped = clip_by(ctx, i, &near, poly.clone());
    if clipped.is_ok() || far.is_empty() {
        return (near, clipped);
    }
    near.extend(far);
    // In border order: the one-plane cuts before the followed borders, whose sides only the
    // followed borders' clipping can cross.
    near.sort_unstable();
    let clipped = clip_by(ctx, i, &near, poly);
    (near, clipped)
}

/// The borders that reach panel `i` in uv, and the others, each in order.
pub(crate) fn near_borders(ctx: &Ctx, i: usize, ring: &[usize]) -> (Vec<usize>, Vec<usize>) {
    (0..ctx.borders.len()).partition(|&b| reaches(ctx, b, i, ring))
}

/// Clips one panel by its own borders ([`own_borders`]) and checks that it closed: the
/// judgement of a single border panel while the neighbours are still changing.
pub(crate) fn clip_all(
    ctx: &Ctx,
    i: usize,
    ring: &[usize],
    poly: Vec<Corner>,
) -> Result<Vec<Corner>, ()> {
    own_borders(ctx, i, ring, poly).1
}

/// Clips panel `i`'s polygon by the borders `applied`, in order, and checks that it closed.
pub(crate) fn clip_by(
    ctx: &Ctx,
    i: usize,
    applied: &[usize],
    mut poly: Vec<Corner>,
) -> Result<Vec<Corner>, ()> {
    let mut serial = 0;
    for &b in applied {
        poly = clip_by_border(ctx, i, b, poly, &mut serial);
        if poly.is_empty() {
            return Ok(poly);
        }
    }
    if is_open(&poly) {
        return Err(());
    }
    Ok(poly)
}

/// Whether seed `i` lies outside one of the borders that clipped it: its panel, if cut away
/// wholly, was cut away by design, not lost.
pub(crate) fn seed_outside(ctx: &Ctx, i: usize, applied: &[usize]) -> bool {
    let point = ctx.seeds[i].geo.point;
    applied.iter().any(|&b| outside(ctx, b, point))
}

/// Shorthand for errors naming a seed.
pub(crate) fn unclosed(seed: &SeedPoint) -> PlanarizeError {
    PlanarizeError::UnclosedPanel {
        seed: seed.id,
        u: seed.uv.x,
        v: seed.uv.y,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Indices near both ends of the packed range, so a field that spilt into its neighbour
    /// or a cut that sorted among the panels would show.
    fn index() -> impl Strategy<Value = usize> {
        prop_oneof![0usize..4, (MAX_SEEDS - 4)..MAX_SEEDS]
    }

    fn plane() -> impl Strategy<Value = PlaneRef> {
        prop_oneof![
            index().prop_map(PlaneRef::Panel),
            index().prop_map(PlaneRef::Cut)
        ]
    }

    fn key() -> impl Strategy<Value = VKey> {
        let planes = || [plane(), plane(), plane()];
        prop_oneof![
            planes().prop_map(VKey::Planes),
            (index(), planes()).prop_map(|(i, r)| VKey::Own(i, r)),
            (index(), index()).prop_map(|(a, b)| VKey::Far(a, b)),
            (index(), index()).prop_map(|(a, b)| VKey::FarOwn(a, b)),
            (index(), index()).prop_map(|(a, b)| VKey::Local(a, b)),
            (index(), index()).prop_map(|(a, b)| VKey::Arc(a, b)),
        ]
    }

    /// Seeds on a sphere of radius `r` about the origin at (longitude, latitude) in degrees.
    fn sphere_seeds(r: f64, at: &[(f64, f64)]) -> Vec<SeedPoint> {
        use crate::surface::{analytic::Sphere, Surface};
        let sphere = Sphere::new(r, DVec3::ZERO);
        at.iter()
            .enumerate()
            .map(|(id, &(u, v))| SeedPoint {
                id,
                uv: glam::DVec2::new(u, v),
                geo: sphere.geometry(u, v, false).expect("off the poles"),
            })
            .collect()
    }

    #[test]
    fn three_tangent_planes_of_a_sphere_meet_on_its_axis() {
        // Seeds at latitude φ, 120° apart: by symmetry the planes meet on the z axis, where
        // the tangent plane n·x = R with n = (cos φ, 0, sin φ) gives z = R / sin φ.
        let r = 1000.0;
        let phi = 60f64;
        let seeds = sphere_seeds(r, &[(0.0, phi), (120.0, phi), (240.0, phi)]);
        let v = triangle_vertices(&seeds, &[[0, 1, 2], [2, 0, 1]], 10.0 * r);
        let expected = DVec3::new(0.0, 0.0, r / phi.to_radians().sin());
        for p in &v {
            let p = p.expect("a usable vertex");
            assert!((p - expected).length() < 1e-9 * r, "{p} against {expected}");
        }
        // The triple is solved in one canonical order, whichever way the triangle is listed.
        assert_eq!(v[0], v[1]);
    }

    #[test]
    fn far_and_degenerate_vertices_are_not_usable() {
        let r = 1000.0;
        // Near the equator the planes meet far up the axis (R / sin 1° ≈ 57 R).
        let low = sphere_seeds(r, &[(0.0, 1.0), (120.0, 1.0), (240.0, 1.0)]);
        assert_eq!(triangle_vertices(&low, &[[0, 1, 2]], 10.0 * r), vec![None]);
        assert!(triangle_vertices(&low, &[[0, 1, 2]], 100.0 * r)[0].is_some());
        // Three seeds on one meridian: their normals are coplanar, the planes share a line.
        let meridian = sphere_seeds(r, &[(0.0, 10.0), (0.0, 20.0), (0.0, 30.0)]);
        assert_eq!(
            triangle_vertices(&meridian, &[[0, 1, 2]], 1e9 * r),
            vec![None]
        );
    }

    proptest! {
        #[test]
        fn packed_keys_sort_as_the_keys_and_unpack(a in key(), b in key()) {
            prop_assert_eq!(a.packed().cmp(&b.packed()), a.cmp(&b));
            prop_assert_eq!(a.packed().unpack(), a);
        }
    }
}
