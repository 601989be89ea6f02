//! Whether a candidate settles free: as made, slid along its docking edge or jiggled; the
//! deep-collision tests that drop hopeless docks early; and the look-ahead that checks the
//! candidates next in line together.

use super::candidate::{Cand, CandKind};
use super::queue::Queue;
use super::sheet::SheetState;
use super::solver::Solver;
use glam::DVec2;

/// Directions of the jiggle around a colliding docked pose.
pub(super) const JIGGLE_DIRECTIONS: usize = 8;

/// Slide steps along the docking edge when the docked pose collides (a third part closes the
/// corner): the slide doubles from one separation up to the edge's length.
pub(super) const SLIDE_STEPS: usize = 14;

/// Bisection steps refining a successful slide.
pub(super) const SLIDE_REFINE: usize = 6;

/// Candidates checked at once when the search pops one to check: it and those next in line,
/// in parallel. Most popped candidates collide, so most checks made ahead are used; fewer per
/// batch and waking the other thread costs more than the checks save, more and the checks
/// past the first free candidate are wasted.
pub(super) const LOOK_AHEAD: usize = 32;

impl Solver<'_> {
    /// A free translation at or near a docked one: as docked, or slid along the docking edge
    /// (both ways, doubling) and refined by bisection.
    pub(super) fn settle(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        t: DVec2,
        slide: DVec2,
        max_slide: f64,
    ) -> Option<DVec2> {
        let free = |t: DVec2| self.is_free_at(sheet, part, oi, t);
        if free(t) {
            return Some(t);
        }
        let mut step = self.first_slide();
        let mut last = 0.0;
        for _ in 0..SLIDE_STEPS {
            if step > max_slide {
                break;
            }
            for dir in [slide, -slide] {
                if free(t + dir * step) {
                    let (mut bad, mut good) = (last, step);
                    for _ in 0..SLIDE_REFINE {
                        let mid = 0.5 * (bad + good);
                        if free(t + dir * mid) {
                            good = mid;
                        } else {
                            bad = mid;
                        }
                    }
                    return Some(t + dir * good);
                }
            }
            last = step;
            step *= 2.0;
        }
        // Jiggle: the nearest free pose in a few directions, up to the touching band; none if
        // the part collides at t even shrunk by the band (almost every dock that slides nowhere
        // free: on the 280 panels of a large saddle roof, 1.6M of them, 172 of which jiggled
        // free).
        if self.collides_deeply(sheet, part, oi, t) {
            return None;
        }
        let band = self.band(part);
        let mut step = self.problem.clearance;
        while step <= band {
            for k in 0..JIGGLE_DIRECTIONS {
                let a = std::f64::consts::TAU * k as f64 / JIGGLE_DIRECTIONS as f64;
                let u = t + DVec2::from_angle(a) * step;
                if free(u) {
                    return Some(u);
                }
            }
            step *= 2.0;
        }
        None
    }

    /// The first step of a dock's slide in [`Solver::settle`]: a dock that may slide less does
    /// not slide.
    pub(super) fn first_slide(&self) -> f64 {
        self.problem.separation.max(self.problem.clearance)
    }

    /// Whether the check of dock `c` must fail: it collides deeply (see
    /// [`Solver::collides_deeply`]) and does not slide, being leaning or locked. Placing parts
    /// only adds obstacles, so it fails on the sheet from now on.
    pub(super) fn hopeless(&self, sheet: &SheetState, c: &Cand) -> bool {
        self.stays_put(c) && self.collides_deeply(sheet, c.part, c.orient, c.translation)
    }

    /// Whether `c` is a dock that does not slide, being leaning or locked (or too short to):
    /// its check tests it where it is, and the jiggle near it.
    pub(super) fn stays_put(&self, c: &Cand) -> bool {
        let CandKind::Dock {
            max_slide, exact, ..
        } = c.kind
        else {
            return false;
        };
        !exact || max_slide < self.first_slide()
    }

    /// Whether dock `c` is worth keeping: one that does not slide and whose core lies in a
    /// placed part is hopeless, on its sheet from now on, and is dropped when made, before the
    /// docks are deduplicated and the rest of the deep test is asked. Most docks of a type
    /// admitted to a crowded sheet lie on its parts, so this cheap test spares most of them
    /// the deduplication and the deep test.
    pub(super) fn worth_keeping(&self, sheet: &SheetState, c: &Cand) -> bool {
        !(self.stays_put(c) && self.covers_core(sheet, c.part, c.orient, c.translation))
    }

    /// The free pose a docked or re-checked candidate settles at (orientation, translation), or
    /// `None` if it collides: a pure function of the sheet and the candidate.
    pub(super) fn check(&self, sheet: &SheetState, c: &Cand) -> Option<(usize, DVec2)> {
        let t = match c.kind {
            CandKind::Dock {
                slide,
                max_slide,
                exact: true,
            } => self.settle(sheet, c.part, c.orient, c.translation, slide, max_slide),
            CandKind::Dock { .. } | CandKind::Recheck => self
                .is_free_at(sheet, c.part, c.orient, c.translation)
                .then_some(c.translation),
            CandKind::Free | CandKind::Fallback => None,
        };
        t.map(|t| (c.orient, t))
    }

    /// Up to LOOK_AHEAD − 1 of the live docked or re-checked candidates next in `queue`, best
    /// first, stopping at one of another kind; the queue is left as it was, but for dead entries
    /// dropped from its top (the search skips those anyway).
    pub(super) fn look_ahead(
        &self,
        queue: &mut Queue,
        cands: &[Cand],
        alive: &[bool],
        count: &[usize],
    ) -> Vec<usize> {
        let mut next = Vec::new();
        let mut popped = Vec::new();
        while next.len() + 1 < LOOK_AHEAD {
            let Some(key) = queue.pop() else { break };
            let j = key.1 .0;
            if !alive[j] {
                continue;
            }
            let c = &cands[j];
            popped.push(key);
            if count[c.part] == 0 || !matches!(c.kind, CandKind::Recheck | CandKind::Dock { .. }) {
                break;
            }
            next.push(j);
        }
        queue.unpop(popped);
        next
    }
}
