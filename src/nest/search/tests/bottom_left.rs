//! The bottom-left search leaves out only anchors that collide.

use super::{filled, pentagons, problem, six_times};
use crate::nest::search::bottom_left::RANDOM_CANDIDATES;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// After two fills of a sheet (the second with other parts), the bottom-left search of
    /// a part type that found none free on it leaves out only fixed anchors that collide,
    /// and its random ones, drawing the same random numbers as a search that remembers
    /// nothing; any other gives what that search gives; and some anchors are left out.
    #[test]
    fn the_anchors_left_out_collide(seed in any::<u64>()) {
        let problem = problem(pentagons(seed, 12));
        let (mut solver, mut sheet, mut left) = filled(&problem, seed, six_times(8));
        let ones = vec![1.0; problem.parts.len()];
        left.extend((6..12).flat_map(|p| [(p, 0), (p, 1)]));
        solver.fill(&mut sheet, &mut left, &ones);
        let mut forgot = sheet.clone();
        forgot.anchors_tried.iter_mut().for_each(|a| *a = None);
        let mut left_out = 0;
        for p in 0..problem.parts.len() {
            let rng = solver.rng.clone();
            let all = solver.anchors(&forgot, p);
            let drawn = solver.rng.0;
            solver.rng = rng;
            let kept = solver.anchors(&sheet, p);
            prop_assert_eq!(solver.rng.0, drawn, "part {}: other random numbers", p);
            prop_assert_eq!(all.len(), kept.len());
            if sheet.anchors_tried[p].is_none() {
                prop_assert_eq!(&all, &kept);
                continue;
            }
            for ((oi, all), (_, kept)) in all.into_iter().zip(kept) {
                // The random anchors come last: the forgetting search's are not kept.
                let fixed = &all[..all.len().saturating_sub(RANDOM_CANDIDATES)];
                let mut rest = kept.iter().peekable();
                for &a in fixed {
                    if rest.peek() == Some(&&a) {
                        rest.next();
                        continue;
                    }
                    left_out += 1;
                    let pose = solver.pose_of(p, oi, a - solver.parts[p].oriented[oi].0);
                    prop_assert!(!solver.is_free(&sheet, p, &pose), "part {} at {}", p, a);
                }
                prop_assert!(rest.next().is_none(), "part {}: an anchor it did not draw", p);
            }
        }
        prop_assert!(left_out > 0);
    }
}
