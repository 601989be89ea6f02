//! The collision tests' shortcuts: probes, the cover, and deep collisions.

use super::{far_from_the_origin, filled, pentagons, problem, six_times};
use crate::geom::{boundary_distance, contains_nonzero as inside};
use crate::nest::search::candidate::Cand;
use crate::nest::search::check::JIGGLE_DIRECTIONS;
use crate::nest::search::cover::Cover;
use crate::nest::search::problem::Orientation;
use crate::nest::search::rng::Rng;
use crate::nest::search::solver::Solver;
use glam::DVec2;
use proptest::prelude::*;

/// Every probe of a part (its poles' centres, then its corners), in every orientation,
/// mirrored ones too, lies in the part grown by half the separation, the poles' centres
/// inside the raw polygon: the points the cover looks up stand for the part jagua-rs tests.
/// The parts lie far from the origin, so that jagua-rs's centring moves them.
#[test]
fn a_parts_probes_lie_in_the_part() {
    let mut problem = problem(far_from_the_origin(pentagons(5, 6)));
    for part in &mut problem.parts {
        part.orientations = [(0.0, false), (90.0, false), (180.0, true), (270.0, true)]
            .map(|(rotation_deg, mirrored)| Orientation {
                rotation_deg,
                mirrored,
            })
            .to_vec();
    }
    let solver = Solver::new(&problem, 5).expect("valid parts");
    for (p, part) in solver.parts.iter().enumerate() {
        let poles = part.item.shape_cd().surrogate().ff_poles().len();
        for (oi, probes) in part.probes.iter().enumerate() {
            let poly = &part.polys[oi];
            assert_eq!(probes.len(), poles + poly.len());
            assert!(poles > 0);
            for (k, &q) in probes.iter().enumerate() {
                let inside = inside(poly, q);
                if k < poles {
                    assert!(inside, "part {p} orientation {oi}: pole {k} at {q}");
                } else {
                    assert_eq!(q, poly[k - poles]);
                }
            }
            let core = &part.core_probes[oi];
            assert_eq!(
                core.len(),
                part.core.as_ref().map_or(0, |c| c.ff_poles().len())
            );
            for q in core {
                assert!(
                    probes[..poles].contains(q),
                    "part {p} orientation {oi}: {q}"
                );
            }
        }
    }
}

proptest! {
    /// A sheet's cover holds only points inside the polygons added to it: every covered
    /// cell's centre lies inside one, at least half the cell's diagonal from its boundary,
    /// and so does every random point `holds` accepts; and the cover holds at least half
    /// the cells deeper inside than the cover's own margin (of star-shaped polygons, convex or
    /// not, 20–60 cells across).
    #[test]
    fn a_sheet_cover_holds_only_points_inside_its_parts(
        stars in prop::collection::vec(
            (200.0..15800.0f64, 200.0..2800.0f64, 150.0..450.0f64,
             prop::collection::vec((0.6..1.0f64, -0.4..0.4f64), 3..12)),
            1..4),
        points in prop::collection::vec((-100.0..16100.0f64, -100.0..3100.0f64), 400),
    ) {
        let (lo, hi) = (DVec2::ZERO, DVec2::new(16000.0, 2950.0));
        let mut cover = Cover::new(lo, hi);
        let polys: Vec<Vec<DVec2>> = stars
            .iter()
            .map(|(x, y, r, spokes)| {
                let n = spokes.len() as f64;
                spokes
                    .iter()
                    .enumerate()
                    .map(|(k, &(f, jitter))| {
                        let a = (k as f64 + jitter) * std::f64::consts::TAU / n;
                        DVec2::new(*x, *y) + DVec2::from_angle(a) * r * f
                    })
                    .collect()
            })
            .collect();
        for poly in &polys {
            cover.add(poly);
        }
        let reach = cover.cell * std::f64::consts::FRAC_1_SQRT_2;
        let (mut held, mut deep) = (0, 0);
        for j in 0..cover.ny {
            for i in 0..cover.nx {
                let c = cover.centre(i, j);
                let depth = |q: &Vec<DVec2>| {
                    if inside(q, c) {
                        boundary_distance(q, c)
                    } else {
                        0.0
                    }
                };
                let wholly = polys.iter().any(|q| depth(q) >= reach);
                let covered = cover.holds(c);
                prop_assert!(!covered || wholly, "cell {} {} at {}", i, j, c);
                held += usize::from(covered);
                // The cover leaves out cells within an edge's stretch along the row, which
                // reaches up to √2 half-diagonals from a slanted edge: count only the cells
                // deeper than that (a thin spike has cells wholly inside that it rightly
                // skips).
                deep += usize::from(polys.iter().any(|q| depth(q) >= 2.0 * reach));
            }
        }
        prop_assert!(2 * held >= deep && (held > 0 || deep == 0), "{} of {} cells", held, deep);
        for (x, y) in points {
            let p = DVec2::new(x, y);
            if cover.holds(p) {
                prop_assert!(polys.iter().any(|q| inside(q, p)), "{}", p);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Where a core pole's centre lies in a covered cell, jagua-rs finds the core colliding
    /// too: the cover's shortcut of the deep test never says what the full test would not.
    /// Random poses of six part types over a sheet a fill placed copies of them on; some
    /// are proved by the cover, some only by jagua-rs.
    #[test]
    fn a_covered_core_pole_collides_by_jagua_rs_too(seed in any::<u64>()) {
        let problem = problem(far_from_the_origin(pentagons(seed, 6)));
        let (solver, sheet, _) = filled(&problem, seed, six_times(2));
        let mut rng = Rng(seed ^ 0xc0e);
        let (lo, hi) = (solver.bins[0].lo, solver.bins[0].hi);
        let (mut covered, mut by_jagua) = (0, 0);
        for _ in 0..2000 {
            let (p, oi) = (rng.below(6), rng.below(2));
            let (a, b) = solver.parts[p].oriented[oi];
            let t = lo + (hi - lo) * DVec2::new(rng.unit(), rng.unit()) - 0.5 * (a + b);
            let pose = solver.pose_of(p, oi, t);
            let probes = &solver.parts[p].core_probes[oi];
            if probes.iter().any(|&c| sheet.cover.holds(c + t)) {
                covered += 1;
                prop_assert!(solver.core_collides(&sheet, p, &pose), "part {} at {}", p, t);
            } else {
                by_jagua += usize::from(solver.core_collides(&sheet, p, &pose));
            }
        }
        prop_assert!(covered > 0 && by_jagua > 0, "{} covered, {} by jagua-rs", covered, by_jagua);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Where a part collides even shrunk by its band, it collides at every pose within the
    /// band: at the jiggle's poses and at random ones, from poses a few bands and half a band
    /// from each dock of six part types on a sheet a fill placed three of them on; and some
    /// poses collide deeply, some only shallowly.
    #[test]
    fn a_deep_collision_holds_within_the_band(seed in any::<u64>()) {
        let problem = problem(pentagons(seed, 6));
        // Three parts leave room on the sheet, so some docks are free (a full sheet can have
        // none, and then no pose near a dock collides only shallowly).
        let three = (0..3).map(|p| (p, 0)).collect();
        let (solver, sheet, _) = filled(&problem, seed, three);
        let mut rng = Rng(seed ^ 0x5eed);
        let (mut deep, mut shallow) = (0, 0);
        let docks: Vec<Cand> = (0..6)
            .flat_map(|p| (0..2).map(move |oi| (p, oi)))
            .flat_map(|(p, oi)| solver.docks(&sheet, p, oi, 0))
            .collect();
        // Each dock is tried a few bands off, where deep collisions are common, and within
        // half a band, where a free dock can collide only shallowly.
        let reaches = docks.iter().flat_map(|c| [(c, 4.0), (c, 0.5)]);
        for (c, reach) in reaches {
            let (p, oi) = (c.part, c.orient);
            let off = DVec2::from_angle(std::f64::consts::TAU * rng.unit()) * rng.unit();
            let t = c.translation + off * reach * solver.band(p);
            let pose = solver.pose_of(p, oi, t);
            if !solver.collides_deeply(&sheet, p, oi, t) {
                shallow += usize::from(!solver.is_free(&sheet, p, &pose));
                continue;
            }
            deep += 1;
            let band = solver.band(p);
            let jiggled = (0..JIGGLE_DIRECTIONS).map(|k| {
                DVec2::from_angle(std::f64::consts::TAU * k as f64 / JIGGLE_DIRECTIONS as f64)
            });
            let random: Vec<DVec2> = (0..8)
                .map(|_| DVec2::from_angle(std::f64::consts::TAU * rng.unit()) * rng.unit())
                .collect();
            for u in jiggled.chain(random) {
                let moved = solver.pose_of(p, oi, t + u * band);
                prop_assert!(!solver.is_free(&sheet, p, &moved), "part {} at {} + {}", p, t, u);
            }
        }
        prop_assert!(deep > 0 && shallow > 0, "{} deep, {} shallow", deep, shallow);
    }
}
