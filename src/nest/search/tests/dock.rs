//! Docks: locked docks, where a part edge runs along an obstacle edge, and their deduplication.

use super::{pentagons, problem};
use crate::nest::search::candidate::{Cand, CandKind};
use crate::nest::search::dock::{dedup_docks, ordered, runs_along, DOCK_SLACK};
use crate::nest::search::edge::{meets, Edge};
use crate::nest::search::solver::Solver;
use glam::DVec2;
use proptest::prelude::*;

/// A trapezoid between the sheet's left edge and a neighbour's slanted side, its part's
/// width away (the zigzag of panels): the locked dock that lays its two sides along both is
/// found from the neighbour's edges, exactly where both gaps are the docking distance, and
/// it is free.
#[test]
fn a_part_locks_between_the_wall_and_a_slanted_neighbour() {
    let neighbour = [(300.0, 0.0), (600.0, 0.0), (600.0, 400.0), (200.0, 400.0)];
    let trapezoid = [(0.0, 0.0), (280.0, 0.0), (180.0, 400.0), (0.0, 400.0)];
    let problem = problem(vec![
        neighbour.map(DVec2::from).to_vec(),
        trapezoid.map(DVec2::from).to_vec(),
    ]);
    let solver = Solver::new(&problem, 1).expect("valid parts");
    let mut sheet = solver.empty_sheet(0);
    let up = DVec2::new(0.0, 100.0);
    solver.place(&mut sheet, 0, 0, 0, solver.pose_of(0, 0, up));
    let d = problem.separation + DOCK_SLACK * problem.clearance;
    // The slanted sides run 1 across per 4 up: the trapezoid's is 20 mm left of the
    // neighbour's at the same height, and moving up by y takes it y / 4 further left.
    let slant = DVec2::new(4.0, 1.0).normalize();
    let y = 4.0 * (20.0 - d - d / slant.x);
    let expected = DVec2::new(d, 100.0 + y);
    let locked: Vec<Cand> = solver
        .docks(&sheet, 1, 0, sheet.first_edges[0])
        .into_iter()
        .filter(|c| matches!(c.kind, CandKind::Dock { max_slide, .. } if max_slide == 0.0))
        .collect();
    let found = locked
        .iter()
        .find(|c| c.translation.distance(expected) < 1e-6)
        .unwrap_or_else(|| panic!("no locked dock at {expected}: {locked:?}"));
    assert!(solver.is_free(&sheet, 1, &solver.pose_of(1, 0, found.translation)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every translation on (or within rounding of) the line n · t = r at which a part edge
    /// runs along a leaning obstacle edge lies in the box `run_along` gives, which is no
    /// larger than the box of a segment as long as both edges together; and some
    /// translations on the line run along, some do not.
    #[test]
    fn a_part_edge_runs_along_an_obstacle_edge_only_within_its_slots(
        f in (0.0..1000.0f64, 0.0..1000.0f64, 0.0..std::f64::consts::TAU, 1.0..500.0f64),
        e in (-300.0..300.0f64, -300.0..300.0f64, -0.2..0.2f64, 1.0..500.0f64),
        r in -500.0..500.0f64,
        along in prop::collection::vec((-1500.0..1500.0f64, -1e-7..1e-7f64), 64),
    ) {
        let problem = problem(pentagons(7, 1));
        let solver = Solver::new(&problem, 7).expect("valid part");
        let c = problem.clearance;
        let (fa, fdir) = (DVec2::new(f.0, f.1), DVec2::from_angle(f.2));
        let f = Edge::new(fa, fa + fdir * f.3).expect("not degenerate");
        let ea = DVec2::new(e.0, e.1);
        let e = Edge::new(ea, ea - DVec2::from_angle(f.t.to_angle() + e.2) * e.3)
            .expect("not degenerate");
        let n = f.normal();
        let (lo, hi) = solver.run_along(&e, &f, n * r);
        let diagonal = (hi - lo - DVec2::splat(2.0 * c)).element_sum();
        prop_assert!(diagonal <= std::f64::consts::SQRT_2 * (e.len + f.len) + 1e-9);
        // The part edge's middle beside the obstacle edge's middle runs along it.
        let middle = (fa + f.t * 0.5 * f.len - 0.5 * (e.a + e.b())).dot(f.t);
        let (mut running, mut not) = (0, 0);
        for (s, off) in along.into_iter().chain([(middle, 0.0)]) {
            let t = n * (r + off) + f.t * s;
            if !runs_along(&e, &f, t) {
                not += 1;
                continue;
            }
            running += 1;
            prop_assert!(meets((t, t), (lo, hi)), "{} outside {:?}", t, (lo, hi));
        }
        prop_assert!(running > 0 && not > 0, "{} running, {} not", running, not);
    }
}

/// The docks' deduplication keeps what a stable sort by translation and a scan keep: the
/// first of each run of docks within the clearance of the last one kept.
fn dedup_by_stable_sort(mut docks: Vec<Cand>, c: f64) -> Vec<Cand> {
    docks.sort_by(|a, b| {
        (a.translation.x.total_cmp(&b.translation.x))
            .then(a.translation.y.total_cmp(&b.translation.y))
    });
    let mut kept: Vec<Cand> = Vec::new();
    for d in docks {
        if kept
            .last()
            .is_none_or(|k| k.translation.distance(d.translation) >= c)
        {
            kept.push(d);
        }
    }
    kept
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Keys in the order of `total_cmp`, over all bit patterns (NaNs, zeros, infinities).
    #[test]
    fn ordered_keys_sort_as_total_cmp(a in any::<u64>(), b in any::<u64>()) {
        for (x, y) in [(a, b), (a, a ^ 1 << 63), (0, 1 << 63)] {
            let (x, y) = (f64::from_bits(x), f64::from_bits(y));
            prop_assert_eq!(ordered(x).cmp(&ordered(y)), x.total_cmp(&y), "{} {}", x, y);
        }
    }

    /// Docks on a coarse grid (many equal translations, many within the clearance, of
    /// either sign), told apart by their part: the same docks kept, in the same order.
    #[test]
    fn dock_dedup_keeps_what_a_stable_sort_keeps(
        grid in prop::collection::vec((-20i32..20, -20i32..20), 0..300),
    ) {
        let docks: Vec<Cand> = grid
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| {
                let t = DVec2::new(f64::from(x), f64::from(y)) * 0.3;
                Cand::dock(i, 0, t, DVec2::ZERO, 0.0, false)
            })
            .collect();
        let parts = |v: Vec<Cand>| v.iter().map(|d| d.part).collect::<Vec<_>>();
        prop_assert_eq!(
            parts(dedup_docks(docks.clone(), 0.5)),
            parts(dedup_by_stable_sort(docks, 0.5))
        );
    }
}
