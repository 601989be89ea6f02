//! Valuing candidates in parallel, and bringing a fill's candidates up to date after a placement:
//! which are gone, which may collide with the new part, which it touches.

use super::candidate::{Cand, CandKind};
use super::edge::meets;
use super::queue::{Live, Pool};
use super::sheet::SheetState;
use super::solver::Solver;
use glam::DVec2;
use rayon::prelude::*;

/// Candidates valued per parallel task: a value takes a few microseconds, a task's hand-off
/// about as long.
pub(super) const VALUE_CHUNK: usize = 16;

/// The queue keeps dead entries (candidates re-pushed or given up) until they outnumber the
/// live ones by this many plus the live count: dropping them costs a pass over the queue.
pub(super) const COMPACT_MIN: usize = 4096;

/// What placing a part does to a live candidate (see [`Solver::refresh`]).
#[derive(Debug, Clone, Copy)]
pub(super) enum Effect {
    /// Its type has no copies left, or it died before.
    Gone,
    /// Nothing: a bottom-left search (it stands for its type anywhere on the sheet), or a pose
    /// too far from the part to collide with it or touch it.
    Untouched,
    /// The part does not touch it, so its value stands; `near`: it may collide with it.
    Current { near: bool },
    /// The part touches it or leans on it: its value changes.
    Touched { near: bool },
}

impl Solver<'_> {
    /// The docks of each of `types` (part type, `new_from`) in every orientation against the
    /// obstacle edges from its `new_from` on, valued, in the order [`Solver::docks`] lists
    /// them. With `precheck`, those that settle nowhere free now are dropped before they are
    /// valued: placing parts only adds obstacles, so their check when popped would fail too, and
    /// the search goes on exactly as if they had been queued. The types are worked on in
    /// parallel, and so are their orientations, the checks and the values of one type's docks;
    /// the result does not depend on the thread count.
    pub(super) fn valued_docks(
        &self,
        sheet: &SheetState,
        types: &[(usize, usize)],
        bias: &[f64],
        base: &(impl Fn(&Self, usize) -> f64 + Sync),
        precheck: bool,
    ) -> Vec<Vec<Cand>> {
        types
            .par_iter()
            .map(|&(p, new_from)| {
                let mut docks: Vec<Cand> = (0..self.problem.parts[p].orientations.len())
                    .into_par_iter()
                    .flat_map_iter(|oi| self.docks(sheet, p, oi, new_from))
                    .collect();
                docks = if precheck {
                    docks
                        .into_par_iter()
                        .filter(|c| self.check(sheet, c).is_some())
                        .collect()
                } else {
                    docks
                        .into_par_iter()
                        .with_min_len(VALUE_CHUNK)
                        .filter(|c| !self.hopeless(sheet, c))
                        .collect()
                };
                self.revalue(sheet, &mut docks, bias, base);
                docks
            })
            .collect()
    }

    /// Sets each candidate's value on `sheet` (scaled by its type's `bias`), in parallel.
    pub(super) fn revalue<'c>(
        &self,
        sheet: &SheetState,
        cands: impl IntoParallelIterator<Item = &'c mut Cand, Iter: IndexedParallelIterator>,
        bias: &[f64],
        base: &(impl Fn(&Self, usize) -> f64 + Sync),
    ) {
        cands
            .into_par_iter()
            .with_min_len(VALUE_CHUNK)
            .for_each(|c| {
                c.value = bias[c.part]
                    * self.value(sheet, c.part, c.orient, c.translation, base(self, c.part));
                c.valued_with = sheet.edges.len();
            });
    }

    /// Brings the pool up to date after a part was placed on `sheet` (its last): drops the
    /// candidates of types with no copies left; marks those near enough to collide with it (a
    /// dock as far as it may slide), a free one to be re-checked; and gives every candidate
    /// that a part placed since its value was set touches or leans on its new value, in a new
    /// entry (the others keep theirs, and their place in the queue). Every live candidate's
    /// value is then the one [`Solver::value`] gives it on the sheet.
    pub(super) fn refresh(
        &self,
        sheet: &SheetState,
        pool: &mut Pool,
        count: &[usize],
        bias: &[f64],
        base: &(impl Fn(&Self, usize) -> f64 + Sync),
    ) {
        let now = sheet.edges.len();
        let Pool {
            cands, alive, live, ..
        } = pool;
        let placed = *sheet.boxes.last().expect("a part was placed");
        // What the new part does to each live candidate, found in parallel (the list is long:
        // hundreds of thousands on large jobs); the changes are then made in the list's order.
        // Those out of its reach are untouched, or gone, without a look at the candidate.
        let effects: Vec<Effect> = live
            .par_iter()
            .with_min_len(VALUE_CHUNK)
            .map(
                |&Live {
                     index: i,
                     part,
                     reach,
                 }| {
                    if !alive[i] || count[part] == 0 {
                        Effect::Gone
                    } else if !meets(reach, placed) {
                        Effect::Untouched
                    } else {
                        self.effect(sheet, &cands[i], alive[i], count)
                    }
                },
            )
            .collect();
        let (mut near, mut leaned): (Vec<Cand>, Vec<Cand>) = (Vec::new(), Vec::new());
        let mut effect = effects.into_iter();
        live.retain(|&Live { index: i, .. }| {
            let c = &mut cands[i];
            let (recheck, touched) = match effect.next() {
                Some(Effect::Untouched) | None => return true,
                Some(Effect::Gone) => {
                    alive[i] = false;
                    return false;
                }
                Some(Effect::Current { near }) => (near, false),
                Some(Effect::Touched { near }) => (near, true),
            };
            if recheck && c.kind == CandKind::Free {
                c.kind = CandKind::Recheck;
            }
            if !touched {
                c.valued_with = now;
                return true;
            }
            // Its value changes, and so does its place in the queue.
            alive[i] = false;
            if recheck { &mut near } else { &mut leaned }.push(*c);
            false
        });
        self.revalue(sheet, &mut near, bias, base);
        self.revalue(sheet, &mut leaned, bias, base);
        for c in near.into_iter().chain(leaned) {
            pool.push(c, self);
        }
        // Every entry left alive is in `live`: the dead ones are dropped from the queue once
        // they are most of it (the order it pops in is the same).
        if pool.queue.len() > 2 * pool.live.len() + COMPACT_MIN {
            let alive = &pool.alive;
            pool.queue.retain(|i| alive[i]);
        }
    }

    /// What placing the sheet's last part does to candidate `c` (see [`Solver::refresh`]).
    pub(super) fn effect(
        &self,
        sheet: &SheetState,
        c: &Cand,
        alive: bool,
        count: &[usize],
    ) -> Effect {
        if !alive || count[c.part] == 0 {
            return Effect::Gone;
        }
        if c.kind == CandKind::Fallback {
            return Effect::Untouched;
        }
        let placed = *sheet.boxes.last().expect("a part was placed");
        let within = |r: f64| meets(self.grown(c, r), placed);
        let (collide, touch) = self.reaches(c);
        // Near: it may collide with the part (a dock as far as it may slide). Farther, only
        // within the touching reach may the part touch it or lean on it.
        let near = within(collide);
        if !near && !within(touch) {
            return Effect::Untouched;
        }
        if self.touched_from(sheet, c.part, c.orient, c.translation, c.valued_with) {
            Effect::Touched { near }
        } else {
            Effect::Current { near }
        }
    }

    /// How far from candidate `c` a new part may collide with it (a dock as far as it may
    /// slide), and how far it may touch it.
    pub(super) fn reaches(&self, c: &Cand) -> (f64, f64) {
        let reach = self.problem.separation + self.band(c.part) + self.problem.clearance;
        let slack = match c.kind {
            CandKind::Dock { max_slide, .. } => max_slide,
            _ => 0.0,
        };
        (reach + slack, self.touch_gaps(c.part, c.orient).1)
    }

    /// The box of candidate `c`'s part at its pose, grown by `r`.
    pub(super) fn grown(&self, c: &Cand, r: f64) -> (DVec2, DVec2) {
        let (lo, hi) = self.parts[c.part].oriented[c.orient];
        let r = DVec2::splat(r);
        (lo + c.translation - r, hi + c.translation + r)
    }

    /// The box a new part's box must meet to change anything about candidate `c` (see
    /// [`Solver::effect`]): its box grown by the larger of its reaches, which holds the box
    /// grown by the other, rounded as it is; none for a bottom-left fallback, which no new
    /// part changes.
    pub(super) fn reach_of(&self, c: &Cand) -> (DVec2, DVec2) {
        if c.kind == CandKind::Fallback {
            return (DVec2::INFINITY, DVec2::NEG_INFINITY);
        }
        let (collide, touch) = self.reaches(c);
        self.grown(c, collide.max(touch))
    }
}
