//! [`solve`]: the setup, the first layout, and the improvement loop that empties and re-fills
//! a few sheets at a time under seeded random biases, keeping the best layout by the objective.

use super::problem::{Budget, Problem, Progress, SetupError, Solved, SolvedBin};
use super::sheet::SheetState;
use super::solver::{in_pool, Solver};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// Random bias of the greedy values in the improvement phase: each part's value is scaled by a
/// factor in [1 − BIAS, 1 + BIAS] drawn per iteration.
pub(super) const BIAS: f64 = 0.25;

impl Solver<'_> {
    pub(super) fn utilization(&self, s: &SheetState) -> f64 {
        s.area / self.problem.bins[s.bin].area
    }

    /// Lexicographic objective, smaller is better.
    pub(super) fn objective(
        &self,
        sheets: &[SheetState],
        unplaced: usize,
    ) -> (usize, u64, usize, f64, f64) {
        let cost = sheets.iter().map(|s| self.problem.bins[s.bin].cost).sum();
        let area: f64 = sheets.iter().map(|s| self.problem.bins[s.bin].area).sum();
        let sq: f64 = sheets.iter().map(|s| self.utilization(s).powi(2)).sum();
        (unplaced, cost, sheets.len(), area, -sq)
    }
}

pub(super) fn better(a: (usize, u64, usize, f64, f64), b: (usize, u64, usize, f64, f64)) -> bool {
    // Strictly better by the lexicographic order; areas compared with a relative tolerance so
    // that float noise never decides.
    const REL: f64 = 1e-12;
    if a.0 != b.0 {
        return a.0 < b.0;
    }
    if a.1 != b.1 {
        return a.1 < b.1;
    }
    if a.2 != b.2 {
        return a.2 < b.2;
    }
    if (a.3 - b.3).abs() > REL * a.3.abs().max(1.0) {
        return a.3 < b.3;
    }
    a.4 < b.4 - REL
}

/// Solves `problem` (pure apart from the clock for the time cap).
pub fn solve(
    problem: &Problem,
    budget: Budget<'_>,
    progress: &dyn Fn(Progress),
) -> Result<Solved, SetupError> {
    let start = Instant::now();
    // The time limit bounds the whole search, the first layout's construction included.
    let deadline = Duration::try_from_secs_f64(budget.time_limit_s)
        .ok()
        .and_then(|d| start.checked_add(d));
    let (mut solver, fits_nowhere) = in_pool(|| {
        let mut solver = Solver::new(problem, budget.seed)?;
        // Which part types fit an empty bin at all.
        let mut fits_nowhere = Vec::new();
        for part in 0..problem.parts.len() {
            let fits = (0..solver.bins.len()).any(|b| {
                let sheet = solver.empty_sheet(b);
                solver.best_pose(&sheet, part).is_some()
            });
            if !fits {
                fits_nowhere.push(part);
            }
        }
        Ok::<_, SetupError>((solver, fits_nowhere))
    })?;
    solver.deadline = deadline;
    let mut copies: Vec<(usize, usize)> = problem
        .parts
        .iter()
        .enumerate()
        .filter(|(i, _)| !fits_nowhere.contains(i))
        .flat_map(|(i, p)| (0..p.demand).map(move |c| (i, c)))
        .collect();
    solver.largest_first(&mut copies);
    let mut used = vec![0usize; problem.bins.len()];
    let mut sheets = Vec::new();
    let unit_bias = vec![1.0; problem.parts.len()];
    let mut unplaced = in_pool(|| solver.insert(&mut sheets, &mut used, &copies, &unit_bias));
    let construction_cut = deadline.is_some_and(|d| Instant::now() >= d) && !unplaced.is_empty();
    let mut best = (sheets.clone(), unplaced.clone());
    let mut best_obj = solver.objective(&sheets, unplaced.len());
    let report = |it: usize, sheets: &[SheetState]| {
        let area: f64 = sheets.iter().map(|s| s.area).sum();
        let total: f64 = sheets.iter().map(|s| problem.bins[s.bin].area).sum();
        progress(Progress {
            elapsed_s: start.elapsed().as_secs_f64(),
            iteration: it,
            max_iterations: budget.max_iterations,
            sheets: sheets.len(),
            utilization: if total > 0.0 { area / total } else { 0.0 },
        });
    };
    report(0, &sheets);
    // Fewer sheets than Σ part area / the largest bin's area, or the problem's own bound, are
    // impossible: the search stops there (deterministically: it depends on the solution, not
    // the clock). The problem's bound counts every part, so it holds only if all can be placed.
    let total_area: f64 = copies.iter().map(|&(p, _)| solver.parts[p].area).sum();
    let largest = problem.bins.iter().map(|b| b.area).fold(0.0, f64::max);
    let area_bound = if largest > 0.0 {
        (total_area / largest).ceil() as usize
    } else {
        0
    };
    let lower_bound = if fits_nowhere.is_empty() {
        area_bound.max(problem.min_bins)
    } else {
        area_bound
    };
    let mut iterations = 0;
    let mut time_capped = construction_cut;
    let mut interrupted = false;
    while !construction_cut
        && iterations < budget.max_iterations
        && sheets.len() > 1
        && !(best.1.is_empty() && best.0.len() <= lower_bound)
    {
        if budget.interrupt.is_some_and(|i| i.load(Ordering::Relaxed)) {
            interrupted = true;
            break;
        }
        if start.elapsed().as_secs_f64() > budget.time_limit_s {
            time_capped = true;
            break;
        }
        iterations += 1;
        // The weakest sheet, and one or two others at random.
        let weakest = (0..sheets.len())
            .min_by(|&a, &b| {
                solver
                    .utilization(&sheets[a])
                    .total_cmp(&solver.utilization(&sheets[b]))
                    .then(b.cmp(&a))
            })
            .unwrap_or(0);
        let mut chosen = vec![weakest];
        let extra = 1 + solver.rng.below(2);
        for _ in 0..extra {
            let s = solver.rng.below(sheets.len());
            if !chosen.contains(&s) {
                chosen.push(s);
            }
        }
        let mut trial: Vec<SheetState> = Vec::with_capacity(sheets.len());
        let mut removed: Vec<(usize, usize)> = unplaced.clone();
        let mut trial_used = vec![0usize; problem.bins.len()];
        for (i, s) in sheets.iter().enumerate() {
            if chosen.contains(&i) {
                removed.extend(s.placed.iter().map(|p| (p.part, p.copy)));
            } else {
                trial_used[s.bin] += 1;
                trial.push(s.clone());
            }
        }
        // Reopen the chosen non-weakest sheets empty, so their parts have a home first.
        let mut reopened: Vec<SheetState> = Vec::new();
        for &c in &chosen[1..] {
            trial_used[sheets[c].bin] += 1;
            reopened.push(solver.empty_sheet(sheets[c].bin));
        }
        // Perturbed greedy values.
        let bias: Vec<f64> = (0..problem.parts.len())
            .map(|_| 1.0 + BIAS * (2.0 * solver.rng.unit() - 1.0))
            .collect();
        removed.sort_unstable();
        let mut pool: Vec<SheetState> = reopened;
        pool.append(&mut trial);
        let left = in_pool(|| solver.insert(&mut pool, &mut trial_used, &removed, &bias));
        pool.retain(|s| !s.placed.is_empty());
        let obj = solver.objective(&pool, left.len());
        let cur = solver.objective(&sheets, unplaced.len());
        if !better(cur, obj) {
            sheets = pool;
            unplaced = left;
            if better(obj, best_obj) {
                best_obj = obj;
                best = (sheets.clone(), unplaced.clone());
            }
        }
        report(iterations, &best.0);
    }
    let (mut sheets, unplaced) = best;
    sheets.sort_by(|a, b| solver.utilization(b).total_cmp(&solver.utilization(a)));
    let bins = sheets
        .iter()
        .map(|s| SolvedBin {
            bin: s.bin,
            placed: s.placed.clone(),
            utilization: solver.utilization(s),
        })
        .collect();
    Ok(Solved {
        bins,
        unplaced,
        fits_nowhere,
        iterations,
        time_capped,
        interrupted,
        construction_cut,
        time_s: start.elapsed().as_secs_f64(),
    })
}
