//! Compact half-edge arrays for edge flips, and the uv Delaunay triangulation they start from.
//!
//! Half-edge `h` is edge `h % 3` of triangle `h / 3`: from `tri[h / 3][h % 3]` to
//! `tri[h / 3][(h % 3 + 1) % 3]`. `twin[h]` is the reverse half-edge or [`NONE`] on the hull.

use super::corner_offsets;
use super::{NeighbourError, Triangulation};
use crate::planarize::SeedPoint;
use glam::DVec2;
use rayon::prelude::*;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation as _};

/// No half-edge (the outside of the hull).
pub(super) const NONE: usize = usize::MAX;

/// The vertices of a triangle slot taken out by [`Mesh::remove`].
pub(super) const REMOVED: [usize; 3] = [NONE; 3];

/// A triangle taken out by [`Mesh::remove`]: its slot and seeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Removed {
    t: usize,
    tri: [usize; 3],
    /// The outgoing half-edges its seeds had.
    out: [usize; 3],
}

/// The half-edges leaving a seed: counter-clockwise from its `out` half-edge, round to it
/// again or to the hull, and then clockwise from it to the hull.
struct Outgoing<'a> {
    mesh: &'a Mesh,
    start: usize,
    next: Option<usize>,
    ccw: bool,
}

impl Outgoing<'_> {
    /// The half-edge clockwise of `h` about its seed, unless that is the hull or the start.
    fn clockwise(&self, h: usize) -> Option<usize> {
        let t = self.mesh.twin[h];
        if t == NONE {
            return None;
        }
        let g = Mesh::next(t);
        (g != self.start).then_some(g)
    }
}

impl Iterator for Outgoing<'_> {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        let h = self.next?;
        self.next = if self.ccw {
            match self.mesh.twin[Mesh::prev(h)] {
                NONE => {
                    self.ccw = false;
                    self.clockwise(self.start)
                }
                g if g == self.start => None,
                g => Some(g),
            }
        } else {
            self.clockwise(h)
        };
        Some(h)
    }
}

/// What [`Mesh::flip_undoable`] changed, to be put back exactly by [`Mesh::unflip`]: the two
/// slots' triangles and twins and the four seeds' outgoing half-edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Unflip {
    slots: [usize; 2],
    tri: [[usize; 3]; 2],
    twin: [usize; 6],
    out: [(usize, usize); 4],
}

/// A triangulation as half-edge arrays.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Mesh {
    /// Triangles, counter-clockwise in uv.
    pub tri: Vec<[usize; 3]>,
    /// Twin of each half-edge, [`NONE`] on the hull.
    pub twin: Vec<usize>,
    /// One outgoing half-edge per seed.
    pub out: Vec<usize>,
}

/// Each of `n` seeds' lowest-numbered outgoing half-edge in `tri` ([`NONE`] for a seed in no
/// triangle).
fn lowest_outgoing(tri: &[[usize; 3]], n: usize) -> Vec<usize> {
    let mut out = vec![NONE; n];
    for (h, &s) in tri.as_flattened().iter().enumerate().rev() {
        out[s] = h;
    }
    out
}

/// The twins of a triangulation's half-edges, as its flips left them: a later pass on the same
/// triangles, or on those a hull peel kept, makes its half-edge mesh from them
/// ([`Mesh::with_twins`]) instead of listing every seed's half-edges again.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Twins(Vec<usize>);

impl Twins {
    /// How many half-edges they are the twins of: three per triangle.
    pub fn half_edges(&self) -> usize {
        self.0.len()
    }

    /// The twins of the triangles whose `keep` is set, renumbered as those triangles are when
    /// the others are taken out and the rest close up in order; a side whose twin went is then
    /// on the hull. In place: each kept half-edge moves to a slot no later than its own.
    pub fn retain(&mut self, keep: &[bool]) {
        let mut slot = vec![NONE; keep.len()];
        let mut kept = 0;
        for (t, &k) in keep.iter().enumerate() {
            if k {
                slot[t] = kept;
                kept += 1;
            }
        }
        let twin = &mut self.0;
        for t in (0..keep.len()).filter(|&t| keep[t]) {
            for k in 0..3 {
                let g = twin[3 * t + k];
                let moved = if g == NONE { NONE } else { slot[g / 3] };
                twin[3 * slot[t] + k] = if moved == NONE {
                    NONE
                } else {
                    3 * moved + g % 3
                };
            }
        }
        twin.truncate(3 * kept);
    }
}

/// An interior edge a → b with its two opposite seeds: c in the triangle on the left of a → b,
/// d on the right. The quad a, d, b, c is counter-clockwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Quad {
    pub a: usize,
    pub b: usize,
    pub c: usize,
    pub d: usize,
    /// The half-edge a → b.
    pub h: usize,
}

/// Why spade could not triangulate a point set as given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Refusal {
    /// A coordinate beyond spade's range.
    Range,
    /// Duplicate points, or all of them collinear.
    Degenerate,
}

#[derive(Clone, Copy)]
struct Site {
    pos: Point2<f64>,
    index: usize,
}

impl HasPosition for Site {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

impl Mesh {
    /// The Delaunay triangulation of the seeds' uv, with the input checks of [`super::build`].
    pub fn delaunay_uv(seeds: &[SeedPoint]) -> Result<Mesh, NeighbourError> {
        Self::check_seeds(seeds)?;
        let uv: Vec<DVec2> = seeds.iter().map(|s| s.uv).collect();
        Self::try_delaunay(&uv).map_err(|refusal| match refusal {
            Refusal::Range => {
                // spade rejects coordinates beyond its range; name the largest one.
                let worst = (0..seeds.len())
                    .max_by(|&i, &j| {
                        let m = |k: usize| seeds[k].uv.abs().max_element();
                        m(i).total_cmp(&m(j))
                    })
                    .unwrap_or(0);
                NeighbourError::InvalidSeed {
                    id: seeds[worst].id,
                    uv: seeds[worst].uv.to_array(),
                }
            }
            Refusal::Degenerate => Self::name_degenerate(seeds),
        })
    }

    /// The input checks of [`super::build`]: at least three seeds, every uv, point and normal
    /// finite.
    pub fn check_seeds(seeds: &[SeedPoint]) -> Result<(), NeighbourError> {
        if seeds.len() < 3 {
            return Err(NeighbourError::TooFewSeeds { count: seeds.len() });
        }
        match seeds.iter().find(|s| {
            let g = &s.geo;
            !(s.uv.is_finite() && g.point.is_finite() && g.normal.is_finite())
        }) {
            Some(s) => Err(NeighbourError::InvalidSeed {
                id: s.id,
                uv: s.uv.to_array(),
            }),
            None => Ok(()),
        }
    }

    /// spade's Delaunay triangulation of the points `uv` (a point's index is its position), or
    /// why spade could not triangulate them as given.
    pub fn try_delaunay(uv: &[DVec2]) -> Result<Mesh, Refusal> {
        let sites: Vec<Site> = uv
            .iter()
            .enumerate()
            .map(|(index, p)| Site {
                pos: Point2::new(p.x, p.y),
                index,
            })
            .collect();
        let dt =
            DelaunayTriangulation::<Site>::bulk_load_stable(sites).map_err(|_| Refusal::Range)?;
        // spade merges duplicate points and leaves collinear ones without a face.
        if dt.num_vertices() < uv.len() || dt.num_inner_faces() == 0 {
            return Err(Refusal::Degenerate);
        }
        Ok(Mesh::from_spade(&dt, uv.len()))
    }

    /// The half-edge arrays read straight off spade's edges: triangle `t` is inner face
    /// `t + 1` (spade numbers its outer face 0 and the inner ones from 1), its half-edge `k`
    /// the face's edge from its vertex `k`, and a twin the reverse edge's place in its own face.
    /// The faces are read in parallel; the result is [`Mesh::from_triangles`]'s for spade's
    /// triangle list (a test compares the two), which it takes instead if the numbering is not
    /// as expected.
    fn from_spade(dt: &DelaunayTriangulation<Site>, n: usize) -> Mesh {
        type Face<'a> = spade::handles::FaceHandle<'a, spade::handles::InnerTag, Site, (), (), ()>;
        let faces: Vec<Face<'_>> = dt.inner_faces().collect();
        let tri = |f: &Face<'_>| f.vertices().map(|v| v.data().index);
        if faces
            .iter()
            .enumerate()
            .any(|(t, f)| f.fix().index() != t + 1)
        {
            return Mesh::from_triangles(faces.iter().map(tri).collect(), n);
        }
        let (tri, twin): (Vec<[usize; 3]>, Vec<[usize; 3]>) = faces
            .par_iter()
            .map(|f| {
                let twins = f.adjacent_edges().map(|e| {
                    let r = e.rev();
                    let Some(g) = r.face().as_inner() else {
                        return NONE;
                    };
                    let first = g.adjacent_edge();
                    let k = if r.fix() == first.fix() {
                        1
                    } else if r.fix() == first.prev().fix() {
                        0
                    } else {
                        2
                    };
                    3 * (g.fix().index() - 1) + k
                });
                (tri(f), twins)
            })
            .unzip();
        // The first half-edge leaving each seed, as `from_triangles` picks it.
        let out = lowest_outgoing(&tri, n);
        Mesh {
            tri,
            twin: twin.into_flattened(),
            out,
        }
    }

    /// The error for seeds spade found degenerate: the first two with the same uv in
    /// (u, v, index) order, or else (all collinear) the first and last in that order.
    fn name_degenerate(seeds: &[SeedPoint]) -> NeighbourError {
        let mut order: Vec<usize> = (0..seeds.len()).collect();
        order.sort_unstable_by(|&i, &j| {
            let (p, q) = (seeds[i].uv, seeds[j].uv);
            p.x.total_cmp(&q.x)
                .then(p.y.total_cmp(&q.y))
                .then(i.cmp(&j))
        });
        for w in order.windows(2) {
            let (p, q) = (&seeds[w[0]], &seeds[w[1]]);
            if p.uv == q.uv {
                return NeighbourError::DuplicateUv {
                    first_id: p.id,
                    second_id: q.id,
                    uv: p.uv.to_array(),
                };
            }
        }
        let (first, last) = (order[0], order[order.len() - 1]);
        NeighbourError::Collinear {
            count: seeds.len(),
            first_id: seeds[first].id,
            first_uv: seeds[first].uv.to_array(),
            last_id: seeds[last].id,
            last_uv: seeds[last].uv.to_array(),
        }
    }

    /// Half-edge arrays of a valid, counter-clockwise triangulation of `n` seeds.
    ///
    /// The half-edges leaving each seed are listed with the seed they reach (a counting sort
    /// in half-edge order), so the twin of a → b is found by scanning b's short list alone.
    pub fn from_triangles(tri: Vec<[usize; 3]>, n: usize) -> Mesh {
        let start = corner_offsets(n, &tri);
        let mut fill = start.clone();
        // (seed reached, half-edge) per half-edge, by seed left.
        let mut leaving = vec![(0usize, 0usize); tri.len() * 3];
        for (t, corners) in tri.iter().enumerate() {
            for k in 0..3 {
                let s = corners[k];
                leaving[fill[s]] = (corners[(k + 1) % 3], 3 * t + k);
                fill[s] += 1;
            }
        }
        drop(fill);
        let twin = tri
            .par_iter()
            .flat_map_iter(|corners| {
                let (start, leaving) = (&start, &leaving);
                (0..3).map(move |k| {
                    let (a, b) = (corners[k], corners[(k + 1) % 3]);
                    leaving[start[b]..start[b + 1]]
                        .iter()
                        .find(|e| e.0 == a)
                        .map_or(NONE, |e| e.1)
                })
            })
            .collect();
        let out = lowest_outgoing(&tri, n);
        Mesh { tri, twin, out }
    }

    /// [`Mesh::from_triangles`] of `tri` when `twin` already holds its twins (those of a mesh
    /// with these triangles, as [`Twins`] keeps them): only the outgoing half-edges are listed,
    /// each seed's lowest-numbered one, as there.
    pub fn with_twins(tri: Vec<[usize; 3]>, twin: Twins, n: usize) -> Mesh {
        let out = lowest_outgoing(&tri, n);
        Mesh {
            tri,
            twin: twin.0,
            out,
        }
    }

    /// The plain triangle list and the twins (the mesh's own, not copies).
    pub fn into_parts(self) -> (Triangulation, Twins) {
        (
            Triangulation {
                triangles: self.tri,
            },
            Twins(self.twin),
        )
    }

    /// The plain triangle list (the mesh's own, not a copy: its twin and outgoing tables go).
    pub fn into_triangulation(self) -> Triangulation {
        Triangulation {
            triangles: self.tri,
        }
    }

    #[inline]
    pub fn from(&self, h: usize) -> usize {
        self.tri[h / 3][h % 3]
    }

    #[inline]
    pub fn to(&self, h: usize) -> usize {
        self.tri[h / 3][(h % 3 + 1) % 3]
    }

    #[inline]
    pub(super) fn prev(h: usize) -> usize {
        3 * (h / 3) + (h % 3 + 2) % 3
    }

    #[inline]
    pub(super) fn next(h: usize) -> usize {
        3 * (h / 3) + (h % 3 + 1) % 3
    }

    /// [`Mesh::interior_half_edges`] without the half-edges (tests compare edge sets).
    #[cfg(test)]
    pub fn interior_edges(&self) -> Vec<[usize; 2]> {
        self.interior_half_edges()
            .into_iter()
            .map(|e| e.0)
            .collect()
    }

    /// Every interior edge once as [min, max], sorted, each with its half-edge min → max
    /// (valid until the mesh changes), so a first flip round need not look it up: seed by
    /// seed, each seed's larger neighbours across shared sides sorted, so no sort of the whole
    /// edge list. Blocks of seeds are listed in parallel, each into one buffer.
    pub fn interior_half_edges(&self) -> Vec<([usize; 2], usize)> {
        const BLOCK: usize = 4096;
        let seeds = self.out.len();
        let blocks: Vec<Vec<([usize; 2], usize)>> = (0..seeds.div_ceil(BLOCK))
            .into_par_iter()
            .map(|k| {
                let mut edges = Vec::with_capacity(3 * BLOCK);
                for a in k * BLOCK..seeds.min((k + 1) * BLOCK) {
                    let first = edges.len();
                    edges.extend(
                        self.outgoing(a)
                            .filter(|&h| self.twin[h] != NONE && self.to(h) > a)
                            .map(|h| ([a, self.to(h)], h)),
                    );
                    edges[first..].sort_unstable();
                }
                edges
            })
            .collect();
        blocks.concat()
    }

    /// The half-edge a → b, if the edge exists. O(valence of a).
    pub fn find(&self, a: usize, b: usize) -> Option<usize> {
        self.outgoing(a).find(|&h| self.to(h) == b)
    }

    /// The half-edges leaving seed `s`, one per triangle at `s`.
    fn outgoing(&self, s: usize) -> Outgoing<'_> {
        let start = self.out.get(s).copied().unwrap_or(NONE);
        Outgoing {
            mesh: self,
            start,
            next: (start != NONE).then_some(start),
            ccw: true,
        }
    }

    /// The quad of the interior edge {a, b}, oriented a → b with a < b; `None` on the hull or
    /// if the edge no longer exists.
    pub fn quad(&self, a: usize, b: usize) -> Option<Quad> {
        self.quad_of(self.find(a, b)?)
    }

    /// The quad of the edge of half-edge `h`, oriented as `h`; `None` on the hull.
    pub fn quad_of(&self, h: usize) -> Option<Quad> {
        let g = self.twin[h];
        if g == NONE {
            return None;
        }
        Some(Quad {
            a: self.from(h),
            b: self.to(h),
            c: self.opposite(h),
            d: self.opposite(g),
            h,
        })
    }

    /// Whether `q` is still a quad of the mesh as it was found: its half-edge still runs a → b
    /// with c opposite, and its twin has d opposite. O(1).
    pub fn still_has(&self, q: Quad) -> bool {
        let g = self.twin[q.h];
        self.from(q.h) == q.a
            && self.to(q.h) == q.b
            && self.opposite(q.h) == q.c
            && g != NONE
            && self.opposite(g) == q.d
    }

    /// The seed opposite half-edge `h` in its triangle.
    #[inline]
    fn opposite(&self, h: usize) -> usize {
        self.from(Mesh::prev(h))
    }

    /// Whether seed `s` lies inside the triangulation: its triangles close around it (no
    /// half-edge leaving it has a hull side coming in before it).
    pub fn is_interior(&self, s: usize) -> bool {
        let mut any = false;
        for h in self.outgoing(s) {
            if self.twin[Mesh::prev(h)] == NONE {
                return false;
            }
            any = true;
        }
        any
    }

    /// The hull triangles at seed `s` that can be taken out with the triangulation staying a
    /// disk ([`Mesh::remove`]): one side a → b on the hull, the other two shared, so a and b
    /// keep a triangle each, and the third seed c interior, so it becomes a hull seed rather
    /// than a pinch point. As (triangle, [a, b, c]).
    pub fn peelable_at(&self, s: usize) -> Vec<(usize, [usize; 3])> {
        self.outgoing(s)
            .filter_map(|h| {
                let t = h / 3;
                let hull: Vec<usize> = (0..3).filter(|&k| self.twin[3 * t + k] == NONE).collect();
                let [k] = hull[..] else { return None };
                let tri = self.tri[t];
                let abc = [tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]];
                self.is_interior(abc[2]).then_some((t, abc))
            })
            .collect()
    }

    /// Takes triangle `t` out: its three sides lose their twins and its seeds their outgoing
    /// half-edge in it. The slot stays, marked [`REMOVED`]; [`Mesh::restore`] puts it back.
    pub fn remove(&mut self, t: usize) -> Removed {
        let tri = self.tri[t];
        let out = tri.map(|s| self.out[s]);
        for (k, &s) in tri.iter().enumerate() {
            let h = 3 * t + k;
            if self.out[s] / 3 == t {
                // Another half-edge leaving s: the twin of the side coming in, or the one
                // after the twin of the side going out.
                let incoming = self.twin[Mesh::prev(h)];
                let outgoing = self.twin[h];
                self.out[s] = if incoming != NONE {
                    incoming
                } else if outgoing != NONE {
                    Mesh::next(outgoing)
                } else {
                    NONE
                };
            }
        }
        for h in 3 * t..3 * t + 3 {
            let g = self.twin[h];
            if g != NONE {
                self.twin[g] = NONE;
            }
            self.twin[h] = NONE;
        }
        self.tri[t] = REMOVED;
        Removed { t, tri, out }
    }

    /// Puts a removed triangle back, with its seeds' outgoing half-edges as they were (where
    /// those still leave them). Its neighbours are found by their seeds, so flips made and
    /// undone in between (which may renumber half-edges) do no harm.
    pub fn restore(&mut self, r: Removed) {
        let t = r.t;
        self.tri[t] = r.tri;
        for k in 0..3 {
            let (a, b) = (r.tri[k], r.tri[(k + 1) % 3]);
            if let Some(g) = self.find(b, a) {
                self.twin[3 * t + k] = g;
                self.twin[g] = 3 * t + k;
            }
        }
        for (k, (&s, &h)) in r.tri.iter().zip(&r.out).enumerate() {
            self.out[s] = if h < self.twin.len() && self.from(h) == s {
                h
            } else {
                3 * t + k
            };
        }
    }

    /// The slots whose triangle differs from `before` (the triangles the mesh was built
    /// from), in slot order, with the triangle now there (`None` where it was removed).
    pub fn changed_slots(&self, before: &[[usize; 3]]) -> Vec<super::ChangedSlot> {
        self.tri
            .iter()
            .zip(before)
            .enumerate()
            .filter(|(_, (now, was))| now != was)
            .map(|(t, (&now, _))| (t, (now != REMOVED).then_some(now)))
            .collect()
    }

    /// [`Mesh::flip`], remembering what it changes.
    pub fn flip_undoable(&mut self, q: Quad) -> Unflip {
        let slots = [q.h / 3, self.twin[q.h] / 3];
        let twin = |k: usize| self.twin[3 * slots[k / 3] + k % 3];
        let undo = Unflip {
            slots,
            tri: slots.map(|t| self.tri[t]),
            twin: std::array::from_fn(twin),
            out: [q.a, q.b, q.c, q.d].map(|s| (s, self.out[s])),
        };
        self.flip(q);
        undo
    }

    /// Takes back the last flip made by [`Mesh::flip_undoable`] (flips and removals are undone
    /// in the reverse order they were made).
    pub fn unflip(&mut self, u: Unflip) {
        for (k, &t) in u.slots.iter().enumerate() {
            self.tri[t] = u.tri[k];
        }
        for k in 0..6 {
            let h = 3 * u.slots[k / 3] + k % 3;
            let g = u.twin[k];
            self.twin[h] = g;
            if g != NONE {
                self.twin[g] = h;
            }
        }
        for (s, h) in u.out {
            self.out[s] = h;
        }
    }

    /// Replaces the diagonal a–b of the quad by c–d. The caller checks convexity.
    /// Triangle of h becomes (c, a, d), that of its twin (d, b, c).
    pub fn flip(&mut self, q: Quad) {
        let h = q.h;
        let g = self.twin[h];
        let (t, u) = (h / 3, g / 3);
        // Outer twins: b→c and c→a in t; a→d and d→b in u.
        let bc = self.twin[Mesh::next(h)];
        let ca = self.twin[Mesh::prev(h)];
        let ad = self.twin[Mesh::next(g)];
        let db = self.twin[Mesh::prev(g)];
        self.tri[t] = [q.c, q.a, q.d];
        self.tri[u] = [q.d, q.b, q.c];
        // t: 0 c→a, 1 a→d, 2 d→c; u: 0 d→b, 1 b→c, 2 c→d.
        let set = |twin: &mut Vec<usize>, x: usize, y: usize| {
            twin[x] = y;
            if y != NONE {
                twin[y] = x;
            }
        };
        set(&mut self.twin, 3 * t, ca);
        set(&mut self.twin, 3 * t + 1, ad);
        set(&mut self.twin, 3 * t + 2, 3 * u + 2);
        set(&mut self.twin, 3 * u, db);
        set(&mut self.twin, 3 * u + 1, bc);
        self.out[q.c] = 3 * t;
        self.out[q.a] = 3 * t + 1;
        self.out[q.d] = 3 * u;
        self.out[q.b] = 3 * u + 1;
    }
}
