//! The slots of the locked docks: searched as a scan finds them, and the docks the same either
//! way.

use super::{filled, pentagons, problem, six_times};
use crate::nest::search::candidate::{Cand, CandKind};
use crate::nest::search::edge::{meets, Edge};
use crate::nest::search::slots::{gallop, Match, Slots, SlotsFound, SLOTS_SCANNED};
use glam::DVec2;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `Slots::around`, filtered by `meets` as the docks filter it, gives the matches whose
    /// slots meet a box, in order, whether it scans them (few) or searches them sorted
    /// (many): the same as a filter of the list. The slots are segments' boxes on a 16 m
    /// sheet, most of them short, a few as long as the sheet, some of them points.
    #[test]
    fn the_slots_meeting_a_box_are_those_a_scan_finds(
        slots in prop::collection::vec(
            (0.0..16000.0f64, 0.0..3000.0f64, 0.0..1.0f64, 0.0..1.0f64), 0..400),
        queries in prop::collection::vec(
            (0.0..16000.0f64, 0.0..3000.0f64, 0.0..2000.0f64, 0.0..2000.0f64), 16),
    ) {
        let f = Edge::new(DVec2::ZERO, DVec2::X).expect("not degenerate");
        let matches: Vec<Match> = slots
            .iter()
            .enumerate()
            .map(|(k, &(x, y, u, h))| (k, x, y, 16000.0 * u.powi(4), h))
            .map(|(k, x, y, w, h)| Match {
                k,
                f,
                slots: (DVec2::new(x, y), DVec2::new(x + w, y + w * h)),
                n: DVec2::Y,
                r: 0.0,
            })
            .collect();
        let index = Slots::new(&matches, 1e-3, SLOTS_SCANNED);
        let levelled: usize = index.levels.iter().map(|l| l.xs.len()).sum();
        prop_assert_eq!(levelled, matches.len() * usize::from(matches.len() > SLOTS_SCANNED));
        let mut buf = SlotsFound::default();
        let mut cursors = Vec::new();
        let scan = |b| -> Vec<usize> {
            (0..matches.len()).filter(|&k| meets(matches[k].slots, b)).collect()
        };
        let found = |b, cursors: &mut Vec<usize>, buf: &mut SlotsFound| -> Vec<usize> {
            index.around(b, cursors, buf).iter().filter(|m| meets(m.slots, b)).map(|m| m.k).collect()
        };
        let boxes: Vec<(DVec2, DVec2)> = queries
            .iter()
            .map(|&(x, y, w, h)| (DVec2::new(x, y), DVec2::new(x + w, y + h)))
            .collect();
        let mut hits = 0;
        for &b in &boxes {
            // Each box on its own, from the levels' starts.
            index.restart(&mut cursors);
            let alone = found(b, &mut cursors, &mut buf);
            prop_assert_eq!(&alone, &scan(b));
            hits += alone.len();
            // A point at a slot's low corner meets it (touching counts).
            if let Some(m) = matches.get(hits % matches.len().max(1)) {
                let at = (m.slots.0, m.slots.0);
                index.restart(&mut cursors);
                prop_assert!(index.around(at, &mut cursors, &mut buf).iter().any(|n| n.k == m.k));
            }
        }
        // The boxes in order of their low x, one run of calls: the cursors move on.
        let mut by_x = boxes.clone();
        by_x.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
        index.restart(&mut cursors);
        for &b in &by_x {
            prop_assert_eq!(found(b, &mut cursors, &mut buf), scan(b));
        }
    }

    /// The galloping search finds, from any place at or before it, the first place whose
    /// value is not below x: the same as a binary search of the whole list.
    #[test]
    fn a_gallop_finds_what_a_binary_search_finds(
        mut xs in prop::collection::vec(0.0..100.0f64, 0..300),
        x in -1.0..101.0f64,
        back in 0.0..1.0f64,
    ) {
        xs.sort_by(f64::total_cmp);
        let place = xs.partition_point(|&v| v < x);
        let from = (place as f64 * back) as usize;
        prop_assert_eq!(gallop(&xs, from, x), place);
        prop_assert_eq!(gallop(&xs, place, x), place);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// A part's docks are the same, in the same order, whether its edges' partners are
    /// searched in the slots' levels (every one here, the matches taken in order of low x)
    /// or scanned (in the order they were found): the galloping cursors miss no slot and the
    /// order of the pairs changes nothing after the deduplication. Six types in both
    /// orientations on a sheet a fill placed copies of them on, against all its edges and
    /// against the last third of them.
    #[test]
    fn docks_are_the_same_whether_the_slots_are_searched_or_scanned(seed in any::<u64>()) {
        let problem = problem(pentagons(seed, 6));
        let (mut solver, sheet, _) = filled(&problem, seed, six_times(2));
        let key = |c: &Cand| (c.orient, c.translation.to_array().map(f64::to_bits), c.kind);
        let mut locked = 0;
        for (p, oi) in (0..6).flat_map(|p| [(p, 0), (p, 1)]) {
            for new_from in [0, 2 * sheet.edges.len() / 3] {
                solver.slots_scanned = 0;
                let searched: Vec<_> = solver.docks(&sheet, p, oi, new_from).iter().map(key).collect();
                solver.slots_scanned = usize::MAX;
                let scanned: Vec<_> = solver.docks(&sheet, p, oi, new_from).iter().map(key).collect();
                prop_assert!(searched == scanned, "part {} orientation {} from {}", p, oi, new_from);
                let is_locked = |k: &&(usize, [u64; 2], CandKind)| {
                    matches!(k.2, CandKind::Dock { slide, .. } if slide == DVec2::ZERO)
                };
                locked += searched.iter().filter(is_locked).count();
            }
        }
        prop_assert!(locked > 0);
    }
}
