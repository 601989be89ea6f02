//! Filling sheets: docks tried once, and the last sheet moved to a smaller stock size.

use super::{pentagons, problem};
use crate::nest::search::problem::{BinType, Problem};
use crate::nest::search::solver::{ext_shape_of, Solver};
use glam::DVec2;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// A fill of a sheet that earlier fills left full makes each type's docks only against
    /// the edges they have not tried, and checks them before valuing them; it places
    /// exactly what a fill that makes every dock again, or values them all, places, and
    /// draws the same random numbers. So does the first fill, checking the docks of the
    /// types it admits onto the sheet as it fills, or not.
    #[test]
    fn tried_docks_are_not_made_again(seed in any::<u64>()) {
        let problem = problem(pentagons(seed, 12));
        // How the fills run: checking the docks of the types admitted onto a sheet that
        // holds parts as they are made (as `fill` does) or not; the second one remembering
        // the first one's tried docks or forgetting them.
        let fill_twice = |forget: bool, precheck: bool| {
            let mut solver = Solver::new(&problem, seed).expect("valid parts");
            let mut sheet = solver.empty_sheet(0);
            let ones = vec![1.0; problem.parts.len()];
            // The large half first (more than one sheet holds, but for a few seeds of
            // small pentagons, which are rejected), then the rest with what did not fit,
            // under another bias.
            let mut left: Vec<(usize, usize)> =
                (0..6).flat_map(|p| (0..8).map(move |c| (p, c))).collect();
            solver.fill_checking(&mut sheet, &mut left, &ones, precheck);
            let overfull = !left.is_empty();
            if forget {
                sheet.docks_tried.iter_mut().for_each(|d| *d = 0);
            }
            left.extend((6..12).flat_map(|p| [(p, 0), (p, 1)]));
            let bias: Vec<f64> = (0..problem.parts.len())
                .map(|p| 0.8 + 0.03 * p as f64)
                .collect();
            solver.fill_checking(&mut sheet, &mut left, &bias, precheck);
            let placed: Vec<(usize, usize, [u64; 2])> = sheet
                .placed
                .iter()
                .map(|p| (p.part, p.copy, p.pose.translation.to_array().map(f64::to_bits)))
                .collect();
            (placed, left, solver.rng.0, overfull)
        };
        let remembered = fill_twice(false, true);
        // Only a first fill that leaves copies leaves tried docks to remember.
        prop_assume!(remembered.3);
        prop_assert_eq!(&remembered, &fill_twice(true, true));
        prop_assert_eq!(&remembered, &fill_twice(false, false));
    }
}

/// Seventeen 190 mm squares on 1000 × 600 sheets, 15 to a sheet: the two left over move to
/// the smallest stock size that takes them both (500 × 600, not 600 × 600; 380 × 200 is too
/// narrow for two), the next one up when that is out of stock, and stay where they are when
/// no smaller size is left.
#[test]
fn the_last_sheet_moves_to_the_smallest_stock_size_that_takes_it() {
    let square = [(0.0, 0.0), (190.0, 0.0), (190.0, 190.0), (0.0, 190.0)];
    let mut problem = problem(vec![square.map(DVec2::from).to_vec()]);
    let large = problem.bins[0].clone();
    problem.bins = [
        (1000.0, 600.0),
        (600.0, 600.0),
        (500.0, 600.0),
        (380.0, 200.0),
    ]
    .map(|(w, h)| BinType {
        shape: ext_shape_of(&[(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)].map(DVec2::from)),
        area: w * h,
        ..large.clone()
    })
    .to_vec();
    let copies: Vec<(usize, usize)> = (0..17).map(|c| (0, c)).collect();
    let nest = |problem: &Problem| {
        let mut solver = Solver::new(problem, 1).expect("valid parts");
        let (mut sheets, mut used) = (Vec::new(), vec![0; 4]);
        let left = solver.insert(&mut sheets, &mut used, &copies, &[1.0]);
        assert!(left.is_empty());
        let placed: Vec<(usize, usize)> = sheets.iter().map(|s| (s.bin, s.placed.len())).collect();
        (placed, used)
    };
    assert_eq!(nest(&problem), (vec![(0, 15), (2, 2)], vec![1, 0, 1, 0]));
    problem.bins[2].stock = 0;
    assert_eq!(nest(&problem), (vec![(0, 15), (1, 2)], vec![1, 1, 0, 0]));
    problem.bins[1].stock = 0;
    assert_eq!(nest(&problem), (vec![(0, 15), (0, 2)], vec![2, 0, 0, 0]));
}
