//! The candidates' queue.

use crate::nest::search::queue::{Key, Queue};
use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// One step on the candidates' queue: push a value (many equal, so the index breaks ties),
/// pop one, take up to n and put them back as the look-ahead does, or give up every
/// candidate so far whose index is a multiple of n and drop them from the queue.
#[derive(Debug, Clone)]
enum Step {
    Push(i8),
    Pop,
    LookAhead(usize),
    GiveUp(usize),
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        any::<i8>().prop_map(Step::Push),
        Just(Step::Pop),
        (1usize..6).prop_map(Step::LookAhead),
        (2usize..5).prop_map(Step::GiveUp),
    ]
}

proptest! {
    /// Entries a look-ahead took and put back wait in front of the heap, and the entries of
    /// candidates given up are dropped; the queue still pops exactly in the order a plain
    /// heap of the same pushes does, skipping those given up.
    #[test]
    fn the_queue_pops_in_heap_order(steps in prop::collection::vec(step(), 0..200)) {
        let mut queue = Queue::default();
        let mut heap = BinaryHeap::new();
        let mut alive: Vec<bool> = Vec::new();
        let live_pop = |heap: &mut BinaryHeap<Key>, alive: &[bool]| {
            std::iter::from_fn(|| heap.pop()).find(|k| alive[k.1 .0]).map(|k| k.1 .0)
        };
        for s in steps {
            match s {
                Step::Push(v) => {
                    let next = alive.len();
                    queue.push(Key(f64::from(v), Reverse(next)));
                    heap.push(Key(f64::from(v), Reverse(next)));
                    alive.push(true);
                }
                Step::Pop => {
                    prop_assert_eq!(queue.pop().map(|k| k.1 .0), live_pop(&mut heap, &alive));
                }
                Step::LookAhead(n) => {
                    let taken: Vec<Key> = (0..n).map_while(|_| queue.pop()).collect();
                    queue.unpop(taken);
                }
                Step::GiveUp(n) => {
                    (0..alive.len()).step_by(n).for_each(|i| alive[i] = false);
                    queue.retain(|i| alive[i]);
                }
            }
        }
        while let Some(i) = live_pop(&mut heap, &alive) {
            prop_assert_eq!(queue.pop().map(|k| k.1 .0), Some(i));
        }
        prop_assert!(queue.pop().is_none());
    }
}
