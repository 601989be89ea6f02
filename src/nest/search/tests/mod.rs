//! The search's tests, by concern, and the problems and sheets they share.

mod bottom_left;
mod check;
mod collide;
mod construct;
mod dock;
mod index;
mod queue;
mod refresh;
mod slots;

use super::problem::{clearance, BinType, Orientation, PartType, Problem};
use super::rng::Rng;
use super::sheet::SheetState;
use super::solver::{ext_shape_of, Solver};
use glam::DVec2;

/// A problem of `parts` (each in 0° and 180°) on 1000 × 600 bins, 2 mm apart.
fn problem(parts: Vec<Vec<DVec2>>) -> Problem {
    let orientations = || {
        [0.0, 180.0]
            .map(|rotation_deg| Orientation {
                rotation_deg,
                mirrored: false,
            })
            .to_vec()
    };
    let bin = [(0.0, 0.0), (1000.0, 0.0), (1000.0, 600.0), (0.0, 600.0)].map(DVec2::from);
    Problem {
        parts: parts
            .into_iter()
            .map(|shape| PartType {
                shape,
                orientations: orientations(),
                demand: 8,
            })
            .collect(),
        bins: vec![BinType {
            shape: ext_shape_of(&bin),
            stock: usize::MAX,
            cost: 1,
            area: 600_000.0,
        }],
        separation: 2.0,
        clearance: clearance(2.0, 1000.0),
        min_bins: 0,
    }
}

/// A solver of `problem` from `seed`, a sheet it filled from `copies` (unbiased), and the
/// copies that did not fit.
fn filled(
    problem: &Problem,
    seed: u64,
    mut copies: Vec<(usize, usize)>,
) -> (Solver<'_>, SheetState, Vec<(usize, usize)>) {
    let mut solver = Solver::new(problem, seed).expect("valid parts");
    let mut sheet = solver.empty_sheet(0);
    solver.fill(&mut sheet, &mut copies, &vec![1.0; problem.parts.len()]);
    (solver, sheet, copies)
}

/// `n` copies of each of the first six part types.
fn six_times(n: usize) -> Vec<(usize, usize)> {
    (0..6).flat_map(|p| (0..n).map(move |c| (p, c))).collect()
}

/// `shapes` moved far from the origin, so that jagua-rs's centring moves them.
fn far_from_the_origin(shapes: Vec<Vec<DVec2>>) -> Vec<Vec<DVec2>> {
    let far = DVec2::new(700.0, -400.0);
    shapes
        .into_iter()
        .map(|q| q.into_iter().map(|v| v + far).collect())
        .collect()
}

/// Convex pentagons of circumradius 40–160 mm, corners jittered, from `seed`.
fn pentagons(seed: u64, n: usize) -> Vec<Vec<DVec2>> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|_| {
            let r = 40.0 + 120.0 * rng.unit();
            (0..5)
                .map(|k| {
                    let a = std::f64::consts::TAU * (k as f64 + 0.3 * rng.unit()) / 5.0;
                    DVec2::from_angle(a) * r
                })
                .collect()
        })
        .collect()
}
