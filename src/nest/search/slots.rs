//! The slots of the locked docks: per part edge, the translations at which it runs along each
//! obstacle edge it leans on, searched for those that meet a box.

use super::edge::{meets, Edge};
use glam::DVec2;

/// Matches of a part edge up to which [`Slots`] scans them all: a scan of a few boxes is
/// cheaper than a search.
pub(super) const SLOTS_SCANNED: usize = 128;

/// An obstacle edge `f` (index `k`) a part edge leans on, for the locked docks of
/// [`Solver::docks`]: its normal `n`, the `r` at which the part's translation t puts the part
/// edge's nearer end at the docking distance from f's line (n · t = r), and the box of the
/// translations on that line at which the part edge runs along f and the part lies in the bin.
#[derive(Clone, Copy)]
pub(super) struct Match {
    pub(super) k: usize,
    pub(super) f: Edge,
    pub(super) slots: (DVec2, DVec2),
    pub(super) n: DVec2,
    pub(super) r: f64,
}

/// The matches of one part edge, for finding those whose slots meet a box: scanned in order
/// when they are few, else sorted by their slots' low x in levels of width (up to the median,
/// twice that, four times, …), so that a box scans in each level only the slots that start
/// within that level's widest of it: the long slots (along the walls, the longest edges) do
/// not widen the search among the short ones. Crowded sheets need this: a type admitted to a
/// sheet of 250 small panels matches each of its edges with hundreds of obstacle edges, and
/// the pairs of them were most of the work of a 1,000-panel roof.
pub(super) struct Slots<'m> {
    pub(super) matches: &'m [Match],
    /// The levels that hold slots, narrowest first; none when the matches are few.
    pub(super) levels: Vec<SlotLevel>,
}

/// One level of [`Slots`]: its slots by their low x (then index), side by side.
pub(super) struct SlotLevel {
    /// The widest slot it may hold in x, grown by a margin for the rounding of the differences.
    pub(super) widest: f64,
    /// The slots' low x, in order.
    pub(super) xs: Vec<f64>,
    /// The slots, beside `xs`: a search scans them in a row, not through the matches.
    pub(super) boxes: Vec<(DVec2, DVec2)>,
    /// The matches' indices, beside `xs`.
    pub(super) indices: Vec<usize>,
}

/// Levels of [`Slots`] below the last, which holds whatever is wider.
pub(super) const SLOT_LEVELS: u32 = 30;

/// The buffers [`Slots::around`] fills: indices found, and their matches.
pub(super) type SlotsFound = (Vec<usize>, Vec<Match>);

impl<'m> Slots<'m> {
    /// The slots of `matches`, searched when there are more than `scanned` (margin: the
    /// rounding of the differences).
    pub(super) fn new(matches: &'m [Match], margin: f64, scanned: usize) -> Self {
        let mut slots = Slots {
            matches,
            levels: Vec::new(),
        };
        if matches.len() <= scanned {
            return slots;
        }
        let width = |m: &Match| m.slots.1.x - m.slots.0.x;
        let mut widths: Vec<f64> = matches.iter().map(width).collect();
        let median = *widths
            .select_nth_unstable_by(matches.len() / 2, f64::total_cmp)
            .1;
        let base = median.max(margin);
        let cap = |level: u32| base * f64::from(1u32 << level);
        let mut levels: Vec<(f64, Vec<(f64, usize)>)> = Vec::new();
        for (k, m) in matches.iter().enumerate() {
            // (A slot wider than 2³⁰ medians, none on a sheet, goes in the last level.)
            let level = (0..SLOT_LEVELS)
                .find(|&l| width(m) <= cap(l))
                .unwrap_or(SLOT_LEVELS);
            let level = level as usize;
            if levels.len() <= level {
                levels.resize_with(level + 1, || (0.0, Vec::new()));
            }
            let widest = &mut levels[level].0;
            *widest = widest.max(cap(level as u32).max(width(m)) + margin);
            levels[level].1.push((m.slots.0.x, k));
        }
        for (widest, mut by_x) in levels.into_iter().filter(|(_, l)| !l.is_empty()) {
            by_x.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            slots.levels.push(SlotLevel {
                widest,
                xs: by_x.iter().map(|&(x, _)| x).collect(),
                boxes: by_x.iter().map(|&(_, k)| matches[k].slots).collect(),
                indices: by_x.iter().map(|&(_, k)| k).collect(),
            });
        }
        slots
    }

    /// Whether the slots are searched in levels (many), not scanned.
    pub(super) fn searched(&self) -> bool {
        !self.levels.is_empty()
    }

    /// Sets `cursors` to the start of every level, for a run of [`Slots::around`] calls.
    pub(super) fn restart(&self, cursors: &mut Vec<usize>) {
        cursors.clear();
        cursors.resize(self.levels.len(), 0);
    }

    /// The matches that may meet `b`, in order: all of them when they are few, else those whose
    /// slots meet it (copied into `found`). The caller tests each with [`meets`], as it does
    /// the few. The boxes of one run of calls after [`Slots::restart`] come in order of their
    /// low x: each level's `cursors` entry then only moves forward (by a galloping search),
    /// where two binary searches over the whole level per box would dominate the locked
    /// docks' pair search on large jobs.
    pub(super) fn around<'s>(
        &'s self,
        b: (DVec2, DVec2),
        cursors: &mut [usize],
        found: &'s mut SlotsFound,
    ) -> &'s [Match] {
        if !self.searched() {
            return self.matches;
        }
        let (indices, hits) = found;
        indices.clear();
        for (level, from) in self.levels.iter().zip(cursors.iter_mut()) {
            // A slot meeting b starts at most its level's width before b does, and before b
            // ends.
            *from = gallop(&level.xs, *from, b.0.x - level.widest);
            let starting = level.xs[*from..].iter().take_while(|&&x| x <= b.1.x);
            let meeting = (*from..)
                .zip(starting)
                .filter(|&(r, _)| meets(level.boxes[r], b));
            indices.extend(meeting.map(|(r, _)| level.indices[r]));
        }
        indices.sort_unstable();
        hits.clear();
        hits.extend(indices.iter().map(|&k| self.matches[k]));
        hits
    }
}

/// The first place at or after `from` in the sorted `xs` whose value is not below `x`, found
/// by steps doubling from `from` and a binary search within the last: a cursor moving through
/// a sorted list pays for how far it moves, not for the list's length. `from` must be at most
/// that place.
pub(super) fn gallop(xs: &[f64], from: usize, x: f64) -> usize {
    if xs.get(from).is_none_or(|&v| v >= x) {
        return from;
    }
    // xs[from + step / 2] < x throughout.
    let mut step = 1;
    while xs.get(from + step).is_some_and(|&v| v < x) {
        step *= 2;
    }
    let (below, end) = (from + step / 2, (from + step).min(xs.len()));
    below + 1 + xs[below + 1..end].partition_point(|&v| v < x)
}
