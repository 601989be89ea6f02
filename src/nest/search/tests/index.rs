//! The direction buckets and a sheet's search of the obstacle edges near a box.

use super::{pentagons, problem};
use crate::nest::search::edge::{bucket_of, meets, Edge, ANGLE_BUCKET, LEAN_BUCKETS, N_BUCKETS};
use crate::nest::search::index::{Bucket, EdgeGrid, Hits};
use crate::nest::search::sheet::SheetState;
use crate::nest::search::solver::Solver;
use crate::nest::search::value::LEAN_SINE;
use glam::DVec2;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A sheet's search for the anti-parallel edges near a box, through the grid (small
    /// boxes) or the direction buckets (large ones, or more edges than the grid's buffer
    /// holds), visits what a scan of the leaning buckets visits, in that order: the edges of
    /// each bucket whose box meets the box and that run against the direction. The edges
    /// are short and long, some of them piled on one spot, some beyond the bin; the boxes
    /// small and large, some beyond the bin.
    #[test]
    fn a_sheets_search_near_a_box_visits_what_its_buckets_hold(
        edges in prop::collection::vec(
            (-100.0..1100.0f64, -100.0..1100.0f64, 0.0..6.3f64, 0.0..1.0f64), 0..300),
        piled in 0usize..60,
        queries in prop::collection::vec(
            (-100.0..1100.0f64, -100.0..1100.0f64, 0.0..1.0f64, 0.0..6.3f64), 24),
    ) {
        let problem = problem(pentagons(1, 3));
        let solver = Solver::new(&problem, 1).expect("valid parts");
        let mut sheet = solver.empty_sheet(0);
        // More edges along one direction on one spot than the grid's buffer holds.
        let pile = (0..piled).map(|k| (500.0 + 0.1 * k as f64, 500.0, 0.001 * k as f64, 0.05));
        for (x, y, a, l) in edges.iter().copied().chain(pile) {
            let a0 = DVec2::new(x, y);
            let e = Edge::new(a0, a0 + DVec2::from_angle(a) * 1000.0 * l.powi(3));
            if let Some(e) = e {
                sheet.add_edge(e);
            }
        }
        let mut by_grid = 0;
        let at_the_pile = (495.0, 495.0, 0.5, std::f64::consts::PI);
        for (x, y, size, a) in queries.into_iter().chain([at_the_pile]) {
            let t = DVec2::from_angle(a);
            let k = bucket_of(-t);
            let lo = DVec2::new(x, y);
            let b = (lo, lo + DVec2::splat(400.0 * size.powi(4)));
            let mut found = Vec::new();
            sheet.visit_antiparallel_near(k, t, b, |i, _| found.push(i));
            let scanned: Vec<usize> = SheetState::lean_span(k)
                .flat_map(|bucket| sheet.index[bucket].edges.iter().copied())
                .filter(|&i| meets(sheet.edges[i].bbox(), b) && sheet.edges[i].t.dot(t) < 0.0)
                .collect();
            prop_assert_eq!(&found, &scanned);
            let cells = sheet.grid.span(b.0, b.1);
            let small = EdgeGrid::is_small(&cells);
            by_grid += usize::from(
                small && sheet.antiparallel_in_grid(k, t, b, cells, &mut Hits::default()),
            );
        }
        prop_assert!(by_grid > 0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A bucket's search near a box meets exactly the edges whose box meets it, in the order
    /// the edges were added, with their boxes, and its edges from an index on are exactly
    /// those.
    #[test]
    fn a_bucket_finds_the_edges_near_a_box_in_order(
        ends in prop::collection::vec((0.0..1000.0f64, 0.0..1000.0f64, 1.0..200.0f64), 0..60),
        corner in (0.0..1000.0f64, 0.0..1000.0f64),
        size in (0.0..300.0f64, 0.0..300.0f64),
        from in 0usize..80,
    ) {
        let mut bucket = Bucket::default();
        let mut all = Vec::new();
        for (i, &(x, y, len)) in ends.iter().enumerate() {
            let a = DVec2::new(x, y);
            // Indices with gaps, as a bucket holds only the edges of its direction.
            let index = 3 * i + 1;
            let e = Edge::new(a, a + DVec2::new(len, 0.3 * len)).expect("not degenerate");
            bucket.push(index, &e);
            all.push((index, e));
        }
        let lo = DVec2::new(corner.0, corner.1);
        let hi = lo + DVec2::new(size.0, size.1);
        let mut found = Vec::new();
        bucket.visit_near(lo, hi, |i, bbox| found.push((i, bbox)));
        let meeting: Vec<(usize, (DVec2, DVec2))> = all
            .iter()
            .map(|(i, e)| (*i, e.bbox()))
            .filter(|&(_, bbox)| meets(bbox, (lo, hi)))
            .collect();
        prop_assert_eq!(found, meeting);
        let after: Vec<usize> = all.iter().map(|&(i, _)| i).filter(|&i| i >= from).collect();
        prop_assert_eq!(bucket.from(from), &after[..]);
    }
}

/// The bucket counts, constants, are those their angles give.
#[test]
fn the_bucket_counts_are_those_their_angles_give() {
    let all = (std::f64::consts::TAU / ANGLE_BUCKET).ceil() as usize;
    let lean = (LEAN_SINE.asin() / ANGLE_BUCKET).ceil() as usize + 1;
    assert_eq!((N_BUCKETS, LEAN_BUCKETS), (all, lean));
}

/// The buckets an edge leans from are the LEAN_BUCKETS on either side of its own, in
/// order round the circle, wrapping at both ends.
#[test]
fn the_leaning_buckets_wrap_round_the_circle() {
    let n = N_BUCKETS as isize;
    for k in 0..N_BUCKETS {
        let around: Vec<usize> = (-(LEAN_BUCKETS as isize)..=LEAN_BUCKETS as isize)
            .map(|j| (k as isize + j).rem_euclid(n) as usize)
            .collect();
        assert_eq!(
            SheetState::lean_span(k).collect::<Vec<_>>(),
            around,
            "bucket {k}"
        );
    }
}
