//! The greedy value of a pose: how its edges touch or lean on the obstacle edges, whether it is
//! locked, its area and its bottom-left term, and the weights between them.

use super::edge::{meets, Edge};
use super::sheet::SheetState;
use super::solver::Solver;
use glam::DVec2;

/// An edge touches an obstacle edge when their gap is at most the separation plus this many
/// clearances (docked parts: 0.5; pushed parts stop within 1–2; a slide adds up to 1).
pub(super) const TOUCH_BAND: f64 = 3.0;

/// ... or this fraction of the part's size if that is more: the jiggle that frees a docked part
/// between neighbours that are not quite where its exact fit wants them moves it that far.
pub(super) const TOUCH_REL: f64 = 1e-3;

/// Two edges count as anti-parallel when, over the shorter one, they drift apart by at most this
/// many clearances: a docked part then stays clear of the edge at its far end too (it keeps
/// DOCK_SLACK − DOCK_DRIFT of the clearance there).
pub(super) const DOCK_DRIFT: f64 = 0.25;

/// A part edge *leans* on an obstacle edge when their directions are anti-parallel within this
/// sine (≈ 11.5°). Real plate outlines are seldom exactly parallel to a neighbour's (grain
/// rotation allows only 0° and 180°), so a part docks against a leaning edge at the nearer
/// end's contact, the wedge between them left open; beyond ~12° the wedge of a 1 m edge is
/// wider than 200 mm and a bottom-left push does as well.
pub(super) const LEAN_SINE: f64 = 0.2;

/// A leaning edge counts as touching with a weight falling linearly from 1 at the separation to
/// 0 at the separation plus this fraction of the part's size (100 mm for a 2 m panel): the
/// narrower the wedge it leaves, the better the pose.
pub(super) const LEAN_GAP_REL: f64 = 0.05;

/// An edge is touched over its whole length when at most this fraction of it is free.
pub(super) const FULL_TOUCH: f64 = 1e-3;

/// Two fully touched edges lock a pose when their directions differ by more than ~6°.
pub(super) const LOCK_SINE: f64 = 0.1;

/// Weight of the part's area (relative to the largest part left) against its touching fraction
/// in the greedy choice of the next part and pose (tuned on the jigsaw test: 0.1–0.6 tried).
pub(super) const AREA_WEIGHT: f64 = 0.6;

/// Weight of the bottom-left term (right + top edge over the bin's extent): it makes the
/// layout grow from the corner, so that parts dock against parts rather than far walls.
pub(super) const BOTTOM_LEFT_WEIGHT: f64 = 0.1;

/// Extra weight of the length of edges touched over their whole length (exact fits).
pub(super) const FULL_WEIGHT: f64 = 0.5;

/// Bonus of a locked pose (fully touched edges in two directions).
pub(super) const LOCK_WEIGHT: f64 = 0.5;

/// See [`Solver::touch`].
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Touch {
    pub(super) length: f64,
    pub(super) full: f64,
    pub(super) locked: bool,
}

/// See [`Solver::contact`].
pub(super) enum Contact {
    /// Along the obstacle edge within the touching band, over this length.
    Along(f64),
    /// Leaning on it, this length weighted by the gap.
    Leaning(f64),
    /// Neither.
    Apart,
}

impl Solver<'_> {
    /// The touching band of a part beyond the separation: TOUCH_BAND clearances, or
    /// TOUCH_REL of the part's size if that is more.
    pub(super) fn band(&self, part: usize) -> f64 {
        self.parts[part].band
    }

    /// Whether obstacle edge `f` and part edge `e` are anti-parallel enough to touch along
    /// their length.
    pub(super) fn parallel(&self, e: &Edge, f: &Edge) -> bool {
        e.t.perp_dot(f.t).abs() * e.len.min(f.len) <= DOCK_DRIFT * self.problem.clearance
    }

    /// Whether part edge `e` leans on the anti-parallel obstacle edge `f` (see LEAN_SINE).
    pub(super) fn leans(e: &Edge, f: &Edge) -> bool {
        e.t.perp_dot(f.t).abs() <= LEAN_SINE
    }

    /// How the part edge `e`, from `p` to `q` (placed), touches the obstacle edge `f`, given the
    /// gaps (dmin, dmax, lean gap) of [`Solver::touch`].
    pub(super) fn contact(
        &self,
        (p, q): (DVec2, DVec2),
        e: &Edge,
        f: &Edge,
        (dmin, dmax, lean_gap): (f64, f64, f64),
    ) -> Contact {
        if !Self::leans(e, f) {
            return Contact::Apart;
        }
        let n = f.normal();
        let (d1, d2) = ((p - f.a).dot(n), (q - f.a).dot(n));
        // Wholly behind f's line, or beyond both the band and the leaning gaps: neither
        // touching nor leaning (most of the sheet's edges, skipped before the rest).
        let near = d1.min(d2);
        if d1.max(d2) < dmin || (near > dmax && near >= dmin + lean_gap) {
            return Contact::Apart;
        }
        let (s1, s2) = ((p - f.a).dot(f.t), (q - f.a).dot(f.t));
        if self.parallel(e, f) && d1.min(d2) >= dmin && d1.max(d2) <= dmax {
            let lo = s1.min(s2).max(0.0);
            let hi = s1.max(s2).min(f.len);
            return if hi > lo {
                Contact::Along(hi - lo)
            } else {
                Contact::Apart
            };
        }
        // Leaning: the part of e beside f, at gaps from ga to gb.
        if s1 == s2 {
            return Contact::Apart;
        }
        let u = |s: f64| ((s - s1) / (s2 - s1)).clamp(0.0, 1.0);
        let (u1, u2) = (u(0.0), u(f.len));
        let (u1, u2) = (u1.min(u2), u1.max(u2));
        if u2 <= u1 {
            return Contact::Apart;
        }
        let (ga, gb) = (d1 + u1 * (d2 - d1), d1 + u2 * (d2 - d1));
        Contact::Leaning((u2 - u1) * e.len * lean_weight(ga, gb, dmin, lean_gap))
    }

    /// The gaps at which an obstacle edge touches `part` oriented `oi` (dmin, dmax, leaning
    /// gap; see [`Solver::contact`]) and the reach beyond which it adds nothing to the touching.
    pub(super) fn touch_gaps(&self, part: usize, oi: usize) -> ((f64, f64, f64), f64) {
        self.parts[part].touch_gaps[oi]
    }

    /// [`Solver::touch_gaps`], computed from the part's band.
    pub(super) fn gaps_of(&self, part: usize, oi: usize) -> ((f64, f64, f64), f64) {
        let c = self.problem.clearance;
        let (dmin, dmax) = (
            self.problem.separation - c,
            self.problem.separation + self.band(part),
        );
        let (blo, bhi) = self.parts[part].oriented[oi];
        let lean_gap = LEAN_GAP_REL * blo.distance(bhi);
        // An obstacle edge adds to the touching only where a point of the part's edge lies
        // beside it (its projection on the edge's segment) at a gap from dmin to the band or
        // the leaning gap: within `reach` of the segment. The clearance covers rounding.
        let reach = dmin.abs().max(dmax).max((dmin + lean_gap).abs()) + c;
        ((dmin, dmax, lean_gap), reach)
    }

    /// How the part (oriented `oi`, at `t`) runs along the obstacle edges within the touching
    /// band: the touching length, the length of its edges touched over their whole length, and
    /// whether those fully touched edges run in two directions (the pose is locked, as a jigsaw
    /// piece between its neighbours or in a corner).
    pub(super) fn touch(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2) -> Touch {
        let (gaps, reach) = self.touch_gaps(part, oi);
        let poly = &self.parts[part].polys[oi];
        let mut out = Touch::default();
        let mut first_full: Option<DVec2> = None;
        for i in 0..poly.len() {
            let (p, q) = (poly[i] + t, poly[(i + 1) % poly.len()] + t);
            let Some(e) = Edge::new(p, q) else { continue };
            let (mut along, mut leaning) = (0.0, 0.0);
            let k = self.parts[part].reversed_buckets[oi][i];
            let (lo, hi) = (p.min(q) - reach, p.max(q) + reach);
            sheet.visit_antiparallel_near(k, e.t, (lo, hi), |_, f| {
                match self.contact((p, q), &e, f, gaps) {
                    Contact::Along(l) => along += l,
                    Contact::Leaning(l) => leaning += l,
                    Contact::Apart => {}
                }
            });
            out.length += (along + leaning).min(e.len);
            if along >= e.len * (1.0 - FULL_TOUCH) {
                out.full += e.len;
                match first_full {
                    None => first_full = Some(e.t),
                    Some(d) if d.perp_dot(e.t).abs() > LOCK_SINE => out.locked = true,
                    Some(_) => {}
                }
            }
        }
        out
    }

    /// Whether an edge of the parts placed since the sheet had `from` obstacle edges touches the
    /// part (oriented `oi`, at `t`) or leans on it. If none does, the pose's value is what it was
    /// then, bit for bit: the other edges are visited in the same order, and an edge adds to the
    /// sums of [`Solver::touch`] only where [`Solver::contact`] finds it touching or leaning,
    /// within the touching reach of the part.
    pub(super) fn touched_from(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        t: DVec2,
        from: usize,
    ) -> bool {
        let (gaps, reach) = self.touch_gaps(part, oi);
        let (lo, hi) = self.parts[part].oriented[oi];
        let (lo, hi) = (lo + t - reach, hi + t + reach);
        let poly = &self.parts[part].polys[oi];
        let first = sheet.first_edges.partition_point(|&e| e < from);
        (first..sheet.placed.len())
            .filter(|&k| meets(sheet.boxes[k], (lo, hi)))
            .any(|k| {
                let end = sheet.first_edges.get(k + 1).copied();
                let edges = &sheet.edges[sheet.first_edges[k]..end.unwrap_or(sheet.edges.len())];
                (0..poly.len()).any(|i| {
                    let (p, q) = (poly[i] + t, poly[(i + 1) % poly.len()] + t);
                    // (As in `touch`: an edge farther than the reach from part k adds nothing.)
                    if !meets((p.min(q) - reach, p.max(q) + reach), sheet.boxes[k]) {
                        return false;
                    }
                    let Some(e) = Edge::new(p, q) else {
                        return false;
                    };
                    // All of them, not only those of the anti-parallel buckets touch visits: the
                    // others do not lean on e.
                    edges.iter().any(|f| {
                        f.t.dot(e.t) < 0.0
                            && !matches!(self.contact((p, q), &e, f, gaps), Contact::Apart)
                    })
                })
            })
    }

    /// The greedy value of a pose: the touching fractions, the lock bonus, the area weight and
    /// the bottom-left tie-break.
    pub(super) fn value(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        t: DVec2,
        base: f64,
    ) -> f64 {
        let bin = &self.bins[sheet.bin];
        let hi = self.parts[part].oriented[oi].1 + t;
        let span = (bin.hi - bin.lo).x + (bin.hi - bin.lo).y;
        let bl = (hi.x + hi.y - bin.lo.x - bin.lo.y) / span.max(f64::MIN_POSITIVE);
        let touch = self.touch(sheet, part, oi, t);
        let per = self.parts[part].perimeter;
        touch.length / per
            + FULL_WEIGHT * touch.full / per
            + if touch.locked { LOCK_WEIGHT } else { 0.0 }
            + base
            - BOTTOM_LEFT_WEIGHT * bl
    }
}

/// The mean touching weight of a leaning edge whose gap runs linearly from `ga` to `gb`: 1 at
/// the separation `dmin`, falling linearly to 0 at `dmin + width`, 0 below `dmin` (the pose
/// collides there).
pub(super) fn lean_weight(ga: f64, gb: f64, dmin: f64, width: f64) -> f64 {
    // ∫ of the weight over the gap, from dmin: x − x²/(2·width) up to width, then width/2.
    let integral = |g: f64| {
        let x = (g - dmin).clamp(0.0, width);
        x - x * x / (2.0 * width)
    };
    let w = |g: f64| {
        if g < dmin {
            0.0
        } else {
            (1.0 - (g - dmin) / width).max(0.0)
        }
    };
    if ga.min(gb) < dmin || width <= 0.0 {
        return 0.0;
    }
    if (gb - ga).abs() <= f64::EPSILON * width {
        return w(ga);
    }
    (integral(gb) - integral(ga)) / (gb - ga)
}
