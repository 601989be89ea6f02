//! The candidates of one fill: their queue, best first, and the pool that keeps them and which
//! of them are alive.

use super::candidate::Cand;
use super::solver::Solver;
use glam::DVec2;
use std::collections::{BinaryHeap, VecDeque};

/// Heap key: value, then the earlier candidate (deterministic ties).
pub(super) struct Key(pub(super) f64, pub(super) std::cmp::Reverse<usize>);

impl PartialEq for Key {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == std::cmp::Ordering::Equal
    }
}

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Key {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0).then(self.1.cmp(&o.1))
    }
}

/// The candidates waiting to be tried, best first: a heap, and before it the entries a
/// look-ahead took from it, still in order. Popping takes the better of the two fronts, so the
/// order is the heap's alone; putting the look-ahead's entries back costs nothing.
#[derive(Default)]
pub(super) struct Queue {
    pub(super) heap: BinaryHeap<Key>,
    pub(super) front: VecDeque<Key>,
}

impl Queue {
    pub(super) fn push(&mut self, key: Key) {
        self.heap.push(key);
    }

    pub(super) fn pop(&mut self) -> Option<Key> {
        match (self.front.front(), self.heap.peek()) {
            (Some(f), Some(h)) if h > f => self.heap.pop(),
            (Some(_), _) => self.front.pop_front(),
            (None, _) => self.heap.pop(),
        }
    }

    /// Empties the queue, keeping its buffers.
    pub(super) fn clear(&mut self) {
        self.heap.clear();
        self.front.clear();
    }

    /// The number of entries, dead ones included.
    pub(super) fn len(&self) -> usize {
        self.heap.len() + self.front.len()
    }

    /// Keeps only the entries of the candidates `keep` holds.
    pub(super) fn retain(&mut self, keep: impl Fn(usize) -> bool) {
        self.heap.retain(|k| keep(k.1 .0));
        self.front.retain(|k| keep(k.1 .0));
    }

    /// Puts back entries just taken by [`Queue::pop`], in the order they were taken.
    pub(super) fn unpop(&mut self, taken: Vec<Key>) {
        for key in taken.into_iter().rev() {
            self.front.push_front(key);
        }
    }
}

/// A live candidate's entry in [`Pool::live`].
#[derive(Clone, Copy)]
pub(super) struct Live {
    /// Its index in the pool's candidates.
    pub(super) index: usize,
    pub(super) part: usize,
    pub(super) reach: (DVec2, DVec2),
}

/// The candidates of one fill: every one made so far (by index), whether each is still alive,
/// the entries of those alive (and some that died since), and their queue.
#[derive(Default)]
pub(super) struct Pool {
    pub(super) cands: Vec<Cand>,
    pub(super) alive: Vec<bool>,
    /// The live candidates, each with its part type and the box a new part must meet to change
    /// anything about it (see [`Solver::reach_of`]): a scan of them after a placement reads
    /// little of most.
    pub(super) live: Vec<Live>,
    pub(super) queue: Queue,
}

impl Pool {
    /// Empties the pool, keeping its buffers.
    pub(super) fn clear(&mut self) {
        self.cands.clear();
        self.alive.clear();
        self.live.clear();
        self.queue.clear();
    }

    /// Adds a live candidate of `solver`'s, queued by its value.
    pub(super) fn push(&mut self, c: Cand, solver: &Solver) {
        let i = self.cands.len();
        self.queue.push(Key(c.value, std::cmp::Reverse(i)));
        self.live.push(Live {
            index: i,
            part: c.part,
            reach: solver.reach_of(&c),
        });
        self.cands.push(c);
        self.alive.push(true);
    }
}
