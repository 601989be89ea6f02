//! Docks dropped before their check fail it.

use super::{filled, pentagons, problem, six_times};
use crate::nest::search::candidate::Cand;
use crate::nest::search::rng::Rng;
use glam::DVec2;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// The docks dropped when made (they do not slide and their core lies in a covered
    /// cell) fail their check, so dropping them loses nothing; every other dock made on the
    /// sheet without its cover is kept, or lies within the clearance of one kept. Three
    /// pentagons and three rectangles (whose parallel edges make docks that slide) in both
    /// orientations, on a sheet a fill placed copies of them on.
    #[test]
    fn a_dock_dropped_when_made_fails_its_check(seed in any::<u64>()) {
        let mut shapes = pentagons(seed, 3);
        let mut rng = Rng(seed ^ 0x4ec7);
        shapes.extend((0..3).map(|_| {
            let (w, h) = (60.0 + 200.0 * rng.unit(), 40.0 + 120.0 * rng.unit());
            vec![DVec2::ZERO, DVec2::new(w, 0.0), DVec2::new(w, h), DVec2::new(0.0, h)]
        }));
        let problem = problem(shapes);
        let (solver, sheet, _) = filled(&problem, seed, six_times(2));
        let mut bare = sheet.clone();
        bare.cover.bits.fill(0);
        let c = problem.clearance;
        let (mut dropped, mut made) = (0, 0);
        for (p, oi) in (0..6).flat_map(|p| [(p, 0), (p, 1)]) {
            let kept = solver.docks(&sheet, p, oi, 0);
            prop_assert!(kept.iter().all(|k| solver.worth_keeping(&sheet, k)));
            for d in solver.docks(&bare, p, oi, 0) {
                made += 1;
                if solver.worth_keeping(&sheet, &d) {
                    let near = |k: &Cand| k.translation.distance(d.translation) < c;
                    prop_assert!(kept.iter().any(near), "part {} at {}", p, d.translation);
                } else {
                    dropped += 1;
                    prop_assert!(solver.check(&sheet, &d).is_none(), "part {} at {}", p, d.translation);
                }
            }
        }
        prop_assert!(dropped > 0 && dropped < made, "{} of {} dropped", dropped, made);
    }

    /// Every dock on a sheet a fill placed six parts on that is dropped as hopeless before
    /// it is valued fails its check; and some are dropped.
    #[test]
    fn a_hopeless_dock_fails_its_check(seed in any::<u64>()) {
        let problem = problem(pentagons(seed, 6));
        let (solver, sheet, _) = filled(&problem, seed, six_times(1));
        let mut hopeless = 0;
        for p in 0..6 {
            for oi in 0..2 {
                for c in solver.docks(&sheet, p, oi, 0) {
                    if solver.hopeless(&sheet, &c) {
                        hopeless += 1;
                        prop_assert!(solver.check(&sheet, &c).is_none(), "{:?}", c);
                    }
                }
            }
        }
        prop_assert!(hopeless > 0);
    }
}
