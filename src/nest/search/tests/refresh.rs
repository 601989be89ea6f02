//! Candidates keep their current values as parts are placed.

use super::{filled, pentagons, problem, six_times};
use crate::nest::search::candidate::{Cand, CandKind};
use crate::nest::search::edge::meets;
use crate::nest::search::queue::Pool;
use crate::nest::search::sheet::SheetState;
use crate::nest::search::solver::Solver;
use crate::nest::search::value::AREA_WEIGHT;
use glam::DVec2;
use proptest::prelude::*;
use std::collections::VecDeque;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Part by part as a fill placed them, every dock against the sheet of one, two or three
    /// parts before keeps its value, bit for bit, when none of the parts placed since
    /// touches it; and some docks are touched.
    #[test]
    fn a_pose_the_new_parts_do_not_touch_keeps_its_value(seed in any::<u64>()) {
        let problem = problem(pentagons(seed, 6));
        let (solver, full, _) = filled(&problem, seed, six_times(8));
        let mut sheet = solver.empty_sheet(0);
        // The sheets of the last three steps, with their docks.
        let mut earlier: VecDeque<(SheetState, Vec<Cand>)> = VecDeque::new();
        let (mut touched, mut kept) = (0, 0);
        for placed in &full.placed {
            let poses: Vec<Cand> = (0..6)
                .flat_map(|p| (0..2).map(move |oi| (p, oi)))
                .flat_map(|(p, oi)| solver.docks(&sheet, p, oi, 0))
                .collect();
            earlier.push_back((sheet.clone(), poses));
            if earlier.len() > 3 {
                earlier.pop_front();
            }
            solver.place(&mut sheet, placed.part, placed.copy, placed.orientation, placed.pose);
            for (before, poses) in &earlier {
                for &Cand { part: p, orient: oi, translation: t, .. } in poses {
                    if solver.touched_from(&sheet, p, oi, t, before.edges.len()) {
                        touched += 1;
                        continue;
                    }
                    kept += 1;
                    let value = |s: &SheetState| solver.value(s, p, oi, t, 0.3).to_bits();
                    prop_assert_eq!(value(before), value(&sheet), "part {} at {}", p, t);
                }
            }
        }
        prop_assert!(touched > 0 && kept > 0, "{} touched, {} kept", touched, kept);
    }
}

/// Part by part as a fill placed them, with every dock made (queued both as a dock and as a
/// free pose) against the sheet so far: after each placement, every live candidate holds
/// the value it has on the sheet, bit for bit, and a free one near enough to collide waits
/// to be re-checked. Returns how many beyond that took a new value.
fn live_values_are_current(seed: u64) -> Result<usize, TestCaseError> {
    let problem = problem(pentagons(seed, 6));
    let (solver, full, _) = filled(&problem, seed, six_times(8));
    let (ones, count) = ([1.0; 6], [1; 6]);
    let base = |s: &Solver, p: usize| AREA_WEIGHT * s.parts[p].area / 1e5;
    let mut sheet = solver.empty_sheet(0);
    let mut pool = Pool::default();
    let mut leaned = 0;
    for placed in &full.placed {
        let types: Vec<(usize, usize)> = (0..6).map(|p| (p, 0)).collect();
        for c in solver
            .valued_docks(&sheet, &types, &ones, &base, false)
            .concat()
        {
            pool.push(c, &solver);
            let free = Cand {
                kind: CandKind::Free,
                ..c
            };
            pool.push(free, &solver);
        }
        let queued = pool.cands.len();
        solver.place(
            &mut sheet,
            placed.part,
            placed.copy,
            placed.orientation,
            placed.pose,
        );
        solver.refresh(&sheet, &mut pool, &count, &ones, &base);
        for (i, c) in pool
            .cands
            .iter()
            .enumerate()
            .filter(|&(i, _)| pool.alive[i])
        {
            let now = solver.value(
                &sheet,
                c.part,
                c.orient,
                c.translation,
                base(&solver, c.part),
            );
            prop_assert_eq!(c.value.to_bits(), now.to_bits(), "{:?}", c);
            let (lo, hi) = solver.parts[c.part].oriented[c.orient];
            let r = DVec2::splat(problem.separation + solver.band(c.part) + problem.clearance);
            let near = meets(
                (lo + c.translation - r, hi + c.translation + r),
                *sheet.boxes.last().expect("placed"),
            );
            prop_assert!(!(near && c.kind == CandKind::Free), "{:?}", c);
            leaned += usize::from(i >= queued && c.kind == CandKind::Free);
        }
    }
    Ok(leaned)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    #[test]
    fn every_live_candidate_holds_its_current_value(seed in any::<u64>()) {
        live_values_are_current(seed)?;
    }
}

/// Some candidates too far from a new part to collide with it do take a new value from it
/// (on some sheets none does): the proptest above is not vacuous.
#[test]
fn a_part_leans_on_candidates_beyond_its_collision_reach() {
    let leaned: usize = (1..=8)
        .map(|seed| live_values_are_current(seed).expect("values are current"))
        .sum();
    assert!(leaned > 0);
}
