//! The `untangle` pass: flips that turn self-intersecting or clockwise interior panels simple.
//!
//! On a hyperbolic patch no triangulation makes every dual edge positive: in the metric
//! normalised by the principal curvatures the second fundamental form is x² − y², the
//! bisector of two seeds is the *Lorentz*-perpendicular of the edge between them, and an edge
//! near an asymptotic direction puts its two TPI vertices far apart along a line almost
//! parallel to it. The |II|-metric in-circle test does not see the asymptotic directions, so a
//! jittered seed lattice keeps a few panels whose TPI polygon crosses itself or runs clockwise
//! (every side folded). Their repair is local and measurable: flipping an edge of the quad
//! a, d, b, c changes exactly the four panels of a, b, c and d.
//!
//! The pass visits every bad panel of a seed with a closed fan (in seed order) and searches
//! the sequences of up to [`MAX_MOVES`] moves that start around it, each next move around a
//! seed the previous one changed, shortest first. A move is a flip of a strictly convex quad or
//! a *peel*: taking out a hull triangle (a, b, c) whose third seed c is interior, so c joins the
//! hull and the boundary cuts finish its panel (the triangulation stays a disk, as in the
//! sliver peel of `planarize::peel`). Peels reach the outer rows, where a bad vertex belongs
//! to a hull triangle and no flip can move it. The pass makes the sequence that removes the
//! most bad panels among the seeds it touches (ties: the first found) without making an open
//! fan worse or leaving a vertex the solver would flag. The count of bad panels falls with
//! every sequence made, so the pass ends; a round cap bounds it anyway. A hull seed's panel is
//! finished by the boundary cuts, not by its TPI ring, so it is judged as the cuts will finish
//! it: closed by its outer rays and clipped, with no vertex flagged (a peel whose new rays
//! graze a cut and run to a far corner is refused).

use super::flips::strictly_convex;
use super::halfedge::{Mesh, Removed, Unflip, NONE};
use super::{PhaseStats, TriangleFan};
use crate::geom::{is_simple, signed_area};
use crate::planarize::SeedPoint;
use glam::{DVec2, DVec3};
use rayon::prelude::*;

/// A panel counts as clockwise when its signed area is below this fraction of its seed's
/// squared distance to the nearest ring neighbour: relative, so a flat-ish but correct panel
/// of any size is never flipped for rounding noise, and one of a millionth of its expected
/// area is.
const MIN_AREA_REL: f64 = 1e-9;

/// The TPI vertex of the triangle (a, b, c) as the panels will get it, or `None` when the
/// solver would flag it (degenerate or far): such a vertex makes its panels bad.
pub type VertexFn<'a> = dyn Fn(usize, usize, usize) -> Option<DVec3> + Sync + 'a;

/// Longest move sequence searched from one bad panel. One move repairs most interior panels;
/// two and three repair those whose neighbour would break in turn. The search grows about
/// 24-fold per extra move, so a fourth would cost far more than the few panels it could still
/// repair; longer searches run only where the shorter ones found nothing.
const MAX_MOVES: usize = 3;

/// A fan's initial capacity: a seed has six neighbours on average, rarely more than eight.
const FAN_CAPACITY: usize = 9;

/// Seed `s`'s fan, or `None` when it has no triangle. A closed fan starts at the seed's
/// outgoing half-edge, an open one at its clockwise-most.
fn fan(mesh: &Mesh, s: usize) -> Option<TriangleFan> {
    let start = *mesh.out.get(s)?;
    if start == NONE {
        return None;
    }
    // Counter-clockwise from the outgoing half-edge: an interior seed (most) is done in one
    // turn; a hull seed's walk meets the hull and starts again from its clockwise-most edge.
    let fan = walk_counter_clockwise(mesh, start)?;
    if fan.closed {
        return Some(fan);
    }
    let mut h = start;
    for _ in 0..mesh.tri.len() {
        let t = mesh.twin[h];
        if t == NONE {
            break;
        }
        h = Mesh::next(t);
    }
    walk_counter_clockwise(mesh, h)
}

/// The fan from half-edge `first` counter-clockwise to the hull or round to `first` again
/// (`None` if neither comes within as many steps as there are triangles).
fn walk_counter_clockwise(mesh: &Mesh, first: usize) -> Option<TriangleFan> {
    // Room for the usual valence (six, up to eight), so the ring is allocated once.
    let mut ring = Vec::with_capacity(FAN_CAPACITY);
    let mut tris = Vec::with_capacity(FAN_CAPACITY);
    let mut h = first;
    for _ in 0..=mesh.tri.len() {
        ring.push(mesh.to(h));
        tris.push(h / 3);
        let g = mesh.twin[Mesh::prev(h)];
        if g == NONE {
            ring.push(mesh.from(Mesh::prev(h)));
            return Some(TriangleFan {
                ring,
                tris,
                closed: false,
            });
        }
        if g == first {
            return Some(TriangleFan {
                ring,
                tris,
                closed: true,
            });
        }
        h = g;
    }
    None
}

/// Every seed's fan (an empty one for a seed in no triangle), in parallel; `None` if one
/// does not close or reach the hull.
pub(super) fn fans(mesh: &Mesh) -> Option<Vec<TriangleFan>> {
    (0..mesh.out.len())
        .into_par_iter()
        .map(|s| match mesh.out[s] {
            NONE => Some(TriangleFan::default()),
            _ => fan(mesh, s),
        })
        .collect()
}

/// The finished polygon of a hull seed's panel from its open fan (s, ring, the TPI vertex of
/// each consecutive pair), closed by its outer rays and clipped by the cuts exactly as the
/// panels will be; `None` when it does not close or a vertex would be flagged.
pub type OpenPanelFn<'a> = dyn Fn(usize, &[usize], &[DVec3]) -> Option<Vec<DVec3>> + Sync + 'a;

/// The vertex solved beforehand for a triangle slot (`None` when flagged).
pub type KnownFn<'a> = dyn Fn(usize) -> Option<DVec3> + Sync + 'a;

/// How the pass sees the panels it judges.
pub struct PanelGeometry<'a> {
    /// The TPI vertex of a triangle.
    pub vertex: &'a VertexFn<'a>,
    /// The finished panel of an open fan.
    pub finish_open: &'a OpenPanelFn<'a>,
    /// The triangles the pass starts from, by slot.
    pub triangles: &'a [[usize; 3]],
    /// The vertex of the triangle in a slot as `vertex` gives it, solved beforehand: valid
    /// for a slot as long as it holds the triangle it held then (moves are undone exactly, so
    /// a trial leaves none stale).
    pub known: &'a KnownFn<'a>,
}

/// Whether seed `s`'s panel is simple and counter-clockwise seen from the normal's tip
/// (`orient` as in [`super::flips::orientation`]), `None` when one of its vertices is
/// unusable. A closed fan is judged by its TPI polygon, an open one by the panel the boundary
/// cuts finish from it.
fn panel_is_good(judge: &Judge<'_>, mesh: &Mesh, s: usize, fan: &TriangleFan) -> Option<bool> {
    let seeds = judge.seeds;
    let ring = &fan.ring;
    // Filled in a loop at its final size: collecting into an Option<Vec> grows it step by step.
    let mut verts = Vec::with_capacity(fan.tris.len());
    for (i, &t) in fan.tris.iter().enumerate() {
        verts.push(judge.vertex_of(mesh, t, s, ring[i], ring[(i + 1) % ring.len()])?);
    }
    let polygon = if fan.closed {
        verts
    } else {
        (judge.geometry.finish_open)(s, ring, &verts)?
    };
    let n = seeds[s].geo.normal * judge.orient;
    let e1 = n.any_orthonormal_vector();
    let e2 = n.cross(e1);
    let origin = seeds[s].geo.point;
    let pts: Vec<DVec2> = polygon
        .iter()
        .map(|&p| {
            let d = p - origin;
            DVec2::new(d.dot(e1), d.dot(e2))
        })
        .collect();
    let reach = ring
        .iter()
        .map(|&x| (seeds[x].geo.point - origin).length_squared())
        .fold(f64::INFINITY, f64::min);
    Some(is_simple(&pts) && signed_area(&pts) > MIN_AREA_REL * reach)
}

/// Judges panels by their TPI polygons.
struct Judge<'a> {
    seeds: &'a [SeedPoint],
    orient: f64,
    geometry: PanelGeometry<'a>,
}

/// A seed's panel verdict: whether it is bad, whether that is because a vertex is unusable,
/// and whether its fan is closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Verdict {
    bad: bool,
    unusable: bool,
    closed: bool,
}

impl Verdict {
    /// Adds this verdict to [bad closed fans, bad open fans, unusable panels].
    fn count(&self, n: &mut [usize; 3]) {
        n[usize::from(!self.closed)] += usize::from(self.bad);
        n[2] += usize::from(self.unusable);
    }
}

impl Judge<'_> {
    /// The TPI vertex of the triangle in slot `t`, (s, x, y): the one solved before the pass
    /// while the slot is unchanged, else solved now.
    fn vertex_of(&self, mesh: &Mesh, t: usize, s: usize, x: usize, y: usize) -> Option<DVec3> {
        let g = &self.geometry;
        match g.triangles.get(t) {
            Some(&tri) if tri == mesh.tri[t] => (g.known)(t),
            _ => (g.vertex)(s, x, y),
        }
    }

    /// The verdict on seed `s`'s panel, or `None` when its fan is broken (or it has none).
    fn verdict(&self, mesh: &Mesh, s: usize) -> Option<Verdict> {
        Some(self.verdict_on(mesh, s, &fan(mesh, s)?))
    }

    /// The verdict on seed `s`'s panel from its fan `fan` in `mesh`.
    fn verdict_on(&self, mesh: &Mesh, s: usize, fan: &TriangleFan) -> Verdict {
        let good = panel_is_good(self, mesh, s, fan);
        Verdict {
            bad: good != Some(true),
            unusable: good.is_none(),
            closed: fan.closed,
        }
    }

    /// How many fewer bad interior panels `set` has than `before` ([closed fans, open fans,
    /// unusable] as [`Verdict::count`] adds them), or `None` unless that is more than none
    /// with no open fan and no vertex worse (or when a fan is broken). The counts only grow,
    /// so the first panel that makes one too many settles it: most trial moves are rejected
    /// after judging a panel or two.
    fn gain(&self, mesh: &Mesh, set: &[usize], before: [usize; 3]) -> Option<usize> {
        let worse = |after: &[usize; 3]| {
            after[0] >= before[0] || after[1] > before[1] || after[2] > before[2]
        };
        let mut after = [0; 3];
        if worse(&after) {
            return None;
        }
        for &s in set {
            self.verdict(mesh, s)?.count(&mut after);
            if worse(&after) {
                return None;
            }
        }
        Some(before[0] - after[0])
    }

    /// The moves around `s`: the flips of its strictly convex quads, then the peels of its
    /// hull triangles.
    fn candidates(&self, mesh: &Mesh, s: usize) -> Vec<Move> {
        let Some(fan) = fan(mesh, s) else {
            return Vec::new();
        };
        let uv = |i: usize| self.seeds[i].uv;
        let flips = fan
            .ring
            .iter()
            .filter_map(|&x| mesh.quad(s.min(x), s.max(x)))
            .filter(|q| strictly_convex(uv(q.a), uv(q.b), uv(q.c), uv(q.d)))
            .map(|q| Move::Flip([q.a, q.b]));
        let peels = mesh
            .peelable_at(s)
            .into_iter()
            .map(|(_, abc)| Move::Peel(abc));
        flips.chain(peels).collect()
    }

    /// The best improving flip sequence from seed `s`, shortest first, as the seed pairs of
    /// the edges to flip in order. The mesh is left as it was.
    fn best_moves(
        &self,
        mesh: &mut Mesh,
        status: &[Option<Verdict>],
        s: usize,
    ) -> Option<Vec<Move>> {
        (1..=MAX_MOVES).find_map(|depth| {
            let mut search = Search {
                status,
                moves: Vec::new(),
                touched: Vec::new(),
                best: None,
            };
            self.extend(mesh, &mut search, &[s], depth);
            search.best.map(|(_, moves)| moves)
        })
    }

    /// Tries every move around the seeds `around` after the moves made so far, then deeper
    /// ones while `depth` allows; every move is undone before returning.
    fn extend(&self, mesh: &mut Mesh, search: &mut Search, around: &[usize], depth: usize) {
        for &t in around {
            for m in self.candidates(mesh, t) {
                let Some((undo, seeds)) = make(mesh, m) else {
                    continue;
                };
                search.moves.push(m);
                let mark = search.touched.len();
                search.touched.extend_from_slice(&seeds);
                if depth == 1 {
                    search.score(self, mesh);
                } else {
                    self.extend(mesh, search, &seeds, depth - 1);
                }
                search.touched.truncate(mark);
                search.moves.pop();
                undo.apply(mesh);
            }
        }
    }
}

/// One step of a repair: flip the interior edge {a, b}, or peel the hull triangle (a, b, c)
/// whose side a → b is on the hull, so that c joins the hull and the boundary cuts finish its
/// panel. A peel repairs what no flip can: a panel next to the hull whose bad vertex belongs
/// to a hull triangle (flips only reach interior edges).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Move {
    Flip([usize; 2]),
    Peel([usize; 3]),
}

/// How to take a move back exactly: the same triangles in the same slots, so the vertices
/// known by slot stay valid.
enum Undo {
    Flip(Unflip),
    Peel(Removed),
}

impl Undo {
    fn apply(self, mesh: &mut Mesh) {
        match self {
            Undo::Flip(u) => mesh.unflip(u),
            Undo::Peel(r) => mesh.restore(r),
        }
    }
}

/// Makes a move if it is still possible, returning its undo and the seeds whose panels it
/// changes.
fn make(mesh: &mut Mesh, m: Move) -> Option<(Undo, [usize; 4])> {
    match m {
        Move::Flip([a, b]) => {
            let q = mesh.quad(a.min(b), a.max(b))?;
            let undo = mesh.flip_undoable(q);
            Some((Undo::Flip(undo), [q.a, q.b, q.c, q.d]))
        }
        Move::Peel([a, b, c]) => {
            let (t, _) = mesh
                .peelable_at(c)
                .into_iter()
                .find(|&(_, abc)| abc == [a, b, c])?;
            Some((Undo::Peel(mesh.remove(t)), [a, b, c, c]))
        }
    }
}

/// One move search: the flips made so far, the seeds they touched, and the best improvement
/// found (bad interior panels removed, moves).
struct Search<'a> {
    status: &'a [Option<Verdict>],
    moves: Vec<Move>,
    touched: Vec<usize>,
    best: Option<(usize, Vec<Move>)>,
}

impl Search<'_> {
    /// Scores the moves made so far against the status before them: interior panels must
    /// get better without an open fan or a vertex getting worse.
    fn score(&mut self, judge: &Judge, mesh: &Mesh) {
        let mut set = self.touched.clone();
        set.sort_unstable();
        set.dedup();
        let mut before = [0; 3];
        for &s in &set {
            let Some(v) = self.status[s] else { return };
            v.count(&mut before);
        }
        let Some(gain) = judge.gain(mesh, &set, before) else {
            return;
        };
        if self.best.as_ref().is_none_or(|(g, _)| gain > *g) {
            self.best = Some((gain, self.moves.clone()));
        }
    }
}

fn is_bad_interior(v: Option<Verdict>) -> bool {
    v.is_some_and(|v| v.bad && v.closed)
}

/// Runs the untangle pass over every bad interior panel. Returns what it did and, when it
/// made no move, every seed's fan in the mesh (as [`fans`] reads them; the pass judged the
/// panels on them).
pub(super) fn run(
    mesh: &mut Mesh,
    seeds: &[SeedPoint],
    orient: f64,
    geometry: PanelGeometry<'_>,
    max_rounds: usize,
    focus: Option<&[bool]>,
) -> (PhaseStats, Option<Vec<TriangleFan>>) {
    let wanted = |s: usize| focus.is_none_or(|f| f.get(s).copied().unwrap_or(false));
    let judge = Judge {
        seeds,
        orient,
        geometry,
    };
    let mut stats = PhaseStats {
        phase: "untangle".to_string(),
        flips: 0,
        rounds: 0,
        round_cap_hit: false,
        skipped_degenerate: 0,
        peeled: 0,
    };
    let shared: &Mesh = mesh;
    let mut unmoved = fans(shared);
    let mut status: Vec<Option<Verdict>> = match &unmoved {
        Some(fans) => fans
            .par_iter()
            .enumerate()
            .map(|(s, fan)| (!fan.tris.is_empty()).then(|| judge.verdict_on(shared, s, fan)))
            .collect(),
        None => (0..seeds.len())
            .into_par_iter()
            .map(|s| judge.verdict(shared, s))
            .collect(),
    };
    let mut current: Vec<usize> = (0..seeds.len())
        .filter(|&s| wanted(s) && is_bad_interior(status[s]))
        .collect();
    while !current.is_empty() && stats.rounds < max_rounds {
        stats.rounds += 1;
        let mut next = Vec::new();
        for &s in &current {
            if !is_bad_interior(status[s]) {
                continue;
            }
            let Some(moves) = judge.best_moves(mesh, &status, s) else {
                continue;
            };
            for m in moves {
                if let Some((_, changed)) = make(mesh, m) {
                    unmoved = None;
                    match m {
                        Move::Flip(_) => stats.flips += 1,
                        Move::Peel(_) => stats.peeled += 1,
                    }
                    for t in changed {
                        status[t] = judge.verdict(mesh, t);
                        next.push(t);
                    }
                }
            }
        }
        next.sort_unstable();
        next.dedup();
        next.retain(|&s| wanted(s) && is_bad_interior(status[s]));
        current = next;
    }
    stats.round_cap_hit = !current.is_empty() && stats.rounds == max_rounds;
    (stats, unmoved)
}
