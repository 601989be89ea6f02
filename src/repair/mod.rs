//! Repair (`[planarize] repair`): the smallest local changes to the ornament that make every
//! panel buildable.
//!
//! The stage owns the search between the neighbours and the plates. It judges the whole shell
//! (planarize, plates when the job has `[fabricate]`, the buildability gate) and then, for each
//! unbuildable panel in seed-id order:
//!
//! - tries moving one seed — the panel's own, then its neighbours' — to each of
//!   [`DIRECTIONS`] × [`STEPS`] points around the seed's *ornament* position, every point at
//!   most `max_move` seed spacings from it (3D distance on the surface), so a seed moved twice
//!   is still within the bound. A seed on a parabolic line has candidates on both sides of it;
//! - judges each candidate on the whole shell when it has at most [`WHOLE_SHELL_SEEDS`] seeds,
//!   else on a window ([`WINDOW_RINGS`] rings of neighbours, planarized on its own with the same
//!   cuts, the untangle pass mending only the [`JUDGED_RINGS`] judged ones): it is acceptable
//!   only when no judged panel that was buildable becomes unbuildable, and the best is the one
//!   that leaves the fewest unbuildable panels, then the shortest move; the search stops at the
//!   first step whose best candidate mends the panel;
//! - where no move helps, removes one seed (the panel's own or a neighbour's: its panel merges
//!   into its neighbours'), at most `max_removed` of the seeds in all, each named in an info
//!   diagnostic `seed-removed`.
//!
//! After each round the whole shell is judged again; a change that made a panel worse outside
//! its window (a non-local flip) is taken back and its seed frozen. Everything runs in a fixed
//! order with ties broken by candidate index, so the same job gives the same seeds.

use crate::diagnostics::{Diagnostic, Level};
use crate::fabricate::{self, gate::Gate, Fabrication, Plates};
use crate::geom::contains_nonzero;
use crate::planarize::{
    self, PlanarizeError, PlanarizeInput, PlanarizeSpec, Planarized, RepairSpec,
};
use crate::surface::Surface;
use glam::DVec2;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

/// Rings of neighbours around an unbuildable panel's seed on which a candidate is judged: the
/// panel, its neighbours (whose seeds move too) and theirs (whose vertices those moves change).
pub const JUDGED_RINGS: usize = 3;
/// Rings planarized for a candidate: one beyond the judged ones, so every judged panel's
/// vertices and flips see the neighbours they see in the whole shell (the settling after each
/// round catches a flip reaching farther).
pub const WINDOW_RINGS: usize = 4;
/// Shells of at most this many seeds judge every candidate on the whole shell: the answer is
/// then exactly the final one (a window's can differ where co-circular lattice seeds let the
/// triangulation choose), at a few times a window's cost.
pub const WHOLE_SHELL_SEEDS: usize = 400;
/// Directions a seed is tried in, evenly spaced by angle in uv with equal 3D step lengths.
pub const DIRECTIONS: usize = 8;
/// Step lengths tried, as fractions of `max_move`, shortest first: the shortest step that
/// mends the panel wins, so no seed moves farther than it must.
pub const STEPS: [f64; 3] = [1.0 / 3.0, 2.0 / 3.0, 1.0];
/// Rounds of the search; each starts from the whole shell judged again, and stops early when
/// a round changes nothing.
pub const MAX_ROUNDS: usize = 16;

/// The code of the info diagnostic naming a removed seed.
pub const REMOVED_CODE: &str = "seed-removed";

/// One seed the repair moved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedMove {
    /// The seed id.
    pub id: usize,
    /// Where the ornament put it (internal uv).
    pub ornament_uv: DVec2,
    /// Where the shell uses it (internal uv).
    pub uv: DVec2,
    /// The 3D distance between the two, in seed spacings.
    pub distance: f64,
}

/// What the repair did (report.json `repair`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RepairReport {
    /// Unbuildable panels before the repair.
    pub unbuildable_before: usize,
    /// Of those, panels buildable after it.
    pub panels_repaired: usize,
    /// Seeds moved.
    pub seeds_moved: usize,
    /// The longest move, in seed spacings (3D distance on the surface).
    pub max_move: f64,
    /// The mean move of the moved seeds, in seed spacings.
    pub mean_move: f64,
    /// Seeds removed.
    pub seeds_removed: usize,
    /// Unbuildable panels left (still named by the `unbuildable-panel` error).
    pub unbuildable_left: usize,
    /// Rounds run.
    pub rounds: usize,
    /// Windows and shells planarized to judge candidates.
    pub evaluations: usize,
    /// The seed spacing the moves are measured in, mm.
    pub spacing: f64,
    /// Every moved seed, ascending by id (look one up with [`move_of`]).
    #[serde(skip)]
    pub moves: Vec<SeedMove>,
    /// Every removed seed id, ascending.
    #[serde(skip)]
    pub removed: Vec<usize>,
    /// One `seed-removed` info per removed seed.
    #[serde(skip)]
    pub diagnostics: Vec<Diagnostic>,
}

/// The repaired seeds and the shell planarized from them.
#[derive(Debug, Clone)]
pub struct Repaired {
    /// The seeds as used: (id, internal uv), in the input's order, removed seeds left out.
    pub seeds: Vec<(usize, DVec2)>,
    /// The shell of those seeds (what `planarize` gives for them).
    pub planarized: Planarized,
    /// Its plates (what `make_plates` gives for it), when the repair was given a fabrication.
    pub plates: Option<Plates>,
    /// What the repair did.
    pub report: RepairReport,
}

/// The whole shell or a window of it, judged: per seed id, whether its panel can be built (a
/// seed without a panel cannot), and the seeds' neighbours.
struct Verdict {
    buildable: BTreeMap<usize, bool>,
    neighbours: BTreeMap<usize, Vec<usize>>,
}

impl Verdict {
    fn of(planarized: &Planarized, gate: &Gate) -> Verdict {
        let mesh = &planarized.mesh;
        let mut buildable = BTreeMap::new();
        let mut neighbours = BTreeMap::new();
        for p in &mesh.panels {
            buildable.insert(p.seed, gate.is_buildable(p.id));
            let ring = p
                .neighbours
                .iter()
                .flatten()
                .filter_map(|&q| mesh.panels.get(q).map(|n| n.seed))
                .collect::<BTreeSet<_>>();
            neighbours.insert(p.seed, ring.into_iter().collect());
        }
        Verdict {
            buildable,
            neighbours,
        }
    }

    fn is_buildable(&self, seed: usize) -> bool {
        self.buildable.get(&seed).copied().unwrap_or(false)
    }

    /// The seeds within `rings` steps of `centre`, ascending.
    fn rings(&self, centre: usize, rings: usize) -> BTreeSet<usize> {
        let mut seen = BTreeSet::from([centre]);
        let mut front = vec![centre];
        for _ in 0..rings {
            let mut next = Vec::new();
            for s in front {
                for &n in self.neighbours.get(&s).map(Vec::as_slice).unwrap_or(&[]) {
                    if seen.insert(n) {
                        next.push(n);
                    }
                }
            }
            front = next;
        }
        seen
    }

    /// Unbuildable panels among `judged` (but the `removed` seed's), or `None` when one that
    /// `before` could build cannot be built now.
    fn score(
        &self,
        judged: &BTreeSet<usize>,
        before: &Verdict,
        removed: Option<usize>,
    ) -> Option<usize> {
        let mut bad = 0;
        for &s in judged.iter().filter(|&&s| Some(s) != removed) {
            if self.is_buildable(s) {
                continue;
            }
            if before.is_buildable(s) {
                return None;
            }
            bad += 1;
        }
        Some(bad)
    }
}

/// A change tried on one seed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Change {
    Move(usize, DVec2),
    Remove(usize),
}

impl Change {
    fn seed(self) -> usize {
        match self {
            Change::Move(s, _) | Change::Remove(s) => s,
        }
    }
}

/// One unbuildable panel being mended: its seed, the seeds judged and planarized for it, and
/// the verdict on them as they are.
struct Task {
    bad: usize,
    judged: BTreeSet<usize>,
    window: Window,
    base: Verdict,
    /// Unbuildable judged panels as they are: a candidate must leave fewer.
    base_bad: usize,
}

/// The seeds planarized to judge a candidate, and those whose panels are read.
struct Window {
    seeds: Vec<(usize, DVec2)>,
    /// `None`: the whole shell, every panel read and mended as in the final run.
    focus: Option<Vec<usize>>,
}

/// A candidate found better than the shell as it is.
#[derive(Debug, Clone, Copy)]
struct Found {
    change: Change,
    /// Unbuildable judged panels it leaves.
    left: usize,
    /// Whether the panel it was sought for can then be built (or is removed).
    mends_target: bool,
}

/// The search's state: the seeds, where the ornament put them and what has been changed.
struct Search<'a> {
    surface: &'a dyn Surface,
    input: &'a PlanarizeInput,
    spec: &'a PlanarizeSpec,
    fabrication: Option<&'a Fabrication>,
    options: RepairSpec,
    /// The input seeds in order, as currently used.
    seeds: Vec<(usize, DVec2)>,
    ornament: BTreeMap<usize, DVec2>,
    removed: BTreeSet<usize>,
    frozen: BTreeSet<usize>,
    spacing: f64,
    evaluations: usize,
}

/// Repairs the seeds of `input` (see the module documentation): returns them as used, the
/// shell planarized from them and what changed. A shell every panel of which can be built is
/// returned as it is, its seeds unchanged.
pub fn repair(
    surface: &dyn Surface,
    input: &PlanarizeInput,
    spec: &PlanarizeSpec,
    fabrication: Option<&Fabrication>,
    options: RepairSpec,
) -> Result<Repaired, PlanarizeError> {
    let first = planarize::planarize(surface, input, spec)?;
    let first = judge(surface, first, fabrication);
    let verdict = Verdict::of(&first.shell, &first.gate);
    let unbuildable_before = first.gate.rejected_count();
    let mut search = Search {
        surface,
        input,
        spec,
        fabrication,
        options,
        seeds: input.seeds.clone(),
        ornament: input.seeds.iter().copied().collect(),
        removed: BTreeSet::new(),
        frozen: BTreeSet::new(),
        spacing: first.shell.quality.spacing,
        evaluations: 1,
    };
    let bad_before: Vec<usize> = bad_seeds(&verdict);
    let (last, verdict, rounds, diagnostics) = if bad_before.is_empty() {
        (first, verdict, 0, Vec::new())
    } else {
        search.run(first, verdict)?
    };
    let left = verdict.buildable.values().filter(|b| !**b).count();
    let mut report = search.report(&bad_before, &verdict, unbuildable_before, left, rounds);
    report.diagnostics = diagnostics;
    Ok(Repaired {
        seeds: search.used(),
        planarized: last.shell,
        plates: last.plates,
        report,
    })
}

/// A planarized shell with the gate's verdict on it, and its plates when the job makes them.
struct Judged {
    shell: Planarized,
    gate: Gate,
    plates: Option<Plates>,
}

/// The gate on a planarized shell: on its plates when the job makes them (a mitre's inner
/// face can fold where the outer one does not), else on its panels.
fn judge(surface: &dyn Surface, shell: Planarized, fabrication: Option<&Fabrication>) -> Judged {
    match fabrication {
        Some(f) => {
            let plates = fabricate::make_plates(Arc::clone(&shell.mesh), surface, f);
            let gate = plates.gate.clone();
            Judged {
                shell,
                gate,
                plates: Some(plates),
            }
        }
        None => {
            let gate = Gate::of_panels(&shell.mesh);
            Judged {
                shell,
                gate,
                plates: None,
            }
        }
    }
}

fn bad_seeds(verdict: &Verdict) -> Vec<usize> {
    verdict
        .buildable
        .iter()
        .filter(|(_, b)| !**b)
        .map(|(s, _)| *s)
        .collect()
}

impl Search<'_> {
    /// Rounds of moves (and, when a round of moves mends nothing, of removals) until every
    /// panel can be built or nothing more helps; returns the last shell, its verdict, the
    /// rounds run and the removals' diagnostics.
    fn run(
        &mut self,
        mut shell: Judged,
        mut verdict: Verdict,
    ) -> Result<(Judged, Verdict, usize, Vec<Diagnostic>), PlanarizeError> {
        let mut diagnostics = Vec::new();
        let mut rounds = 0;
        let mut removing = false;
        while rounds < MAX_ROUNDS && !bad_seeds(&verdict).is_empty() {
            rounds += 1;
            let changes = self.round(&verdict, removing);
            if changes.is_empty() {
                if removing || self.removal_budget() == 0 {
                    break;
                }
                removing = true;
                continue;
            }
            let (next_shell, next_verdict, kept) = self.settle(&verdict, changes)?;
            diagnostics.extend(kept.iter().filter_map(|c| match c {
                Change::Remove(s) => Some(self.removal_diagnostic(*s)),
                Change::Move(..) => None,
            }));
            shell = next_shell;
            verdict = next_verdict;
            removing = false;
        }
        Ok((shell, verdict, rounds, diagnostics))
    }

    /// One pass over the unbuildable panels in seed order, applying each best change at once
    /// (later windows see it); returns the changes made with the uv each moved seed had.
    fn round(&mut self, verdict: &Verdict, removing: bool) -> Vec<(Change, Option<DVec2>)> {
        let mut made = Vec::new();
        for bad in bad_seeds(verdict) {
            if removing && self.removed.len() >= self.removal_budget() {
                break;
            }
            if self.removed.contains(&bad) {
                continue;
            }
            let (judged, window) = self.window(verdict, bad);
            let Some(base) = self.judge_window(&window, None) else {
                continue;
            };
            let Some(base_bad) = base.score(&judged, &base, None) else {
                continue;
            };
            if base.is_buildable(bad) {
                continue;
            }
            let task = Task {
                bad,
                judged,
                window,
                base,
                base_bad,
            };
            let movable: Vec<usize> = std::iter::once(bad)
                .chain(verdict.neighbours.get(&bad).into_iter().flatten().copied())
                .filter(|s| !self.frozen.contains(s) && !self.removed.contains(s))
                .collect();
            let best = if removing {
                let candidates: Vec<Change> = movable.iter().map(|&s| Change::Remove(s)).collect();
                self.best(&candidates, &task)
            } else {
                self.best_move(&movable, &task)
            };
            if let Some(found) = best {
                made.push((found.change, self.apply(found.change)));
            }
        }
        made
    }

    /// The best move for `task`'s panel: the panel's own seed first, then its neighbours',
    /// each at the steps of [`STEPS`] in turn, stopping at the first step whose best candidate
    /// makes the panel buildable.
    fn best_move(&mut self, movable: &[usize], task: &Task) -> Option<Found> {
        let mut best: Option<Found> = None;
        let (own, others) = movable.split_at(movable.len().min(1));
        for seeds in [own, others] {
            for step in STEPS {
                let candidates: Vec<Change> =
                    seeds.iter().flat_map(|&s| self.moves(s, step)).collect();
                if let Some(f) = self.best(&candidates, task) {
                    if best.is_none_or(|b| f.left < b.left) {
                        best = Some(f);
                    }
                }
                if best.is_some_and(|b| b.mends_target) {
                    return best;
                }
            }
        }
        best
    }

    /// The candidate leaving the fewest unbuildable judged panels (fewer than the task's
    /// `base_bad`), ties to the shortest move, then the first.
    fn best(&mut self, candidates: &[Change], task: &Task) -> Option<Found> {
        self.evaluations += candidates.len();
        let scored: Vec<Option<(usize, bool, f64)>> = candidates
            .par_iter()
            .map(|&c| {
                let verdict = self.judge_window(&task.window, Some(c))?;
                let removed = match c {
                    Change::Remove(s) => Some(s),
                    Change::Move(..) => None,
                };
                let bad = verdict.score(&task.judged, &task.base, removed)?;
                let mends = removed == Some(task.bad) || verdict.is_buildable(task.bad);
                Some((bad, mends, self.distance_of(c)))
            })
            .collect();
        let mut best: Option<(Found, f64)> = None;
        for (&change, s) in candidates.iter().zip(&scored) {
            let Some((left, mends_target, dist)) = *s else {
                continue;
            };
            if left >= task.base_bad {
                continue;
            }
            if best.is_none_or(|(b, d)| left < b.left || (left == b.left && dist < d)) {
                let found = Found {
                    change,
                    left,
                    mends_target,
                };
                best = Some((found, dist));
            }
        }
        best.map(|(found, _)| found)
    }

    /// The seeds a candidate near `bad` is judged on, and the seeds planarized to judge it: the
    /// whole shell when it is small (every panel judged exactly as the final run will build
    /// it), else rings around `bad`, the untangle pass mending only the judged ones (the
    /// window's open outer ring would cost it most of its time).
    fn window(&self, verdict: &Verdict, bad: usize) -> (BTreeSet<usize>, Window) {
        if self.seeds.len() <= WHOLE_SHELL_SEEDS {
            let all = verdict.buildable.keys().copied().collect();
            let whole = Window {
                seeds: self.used(),
                focus: None,
            };
            return (all, whole);
        }
        let judged = verdict.rings(bad, JUDGED_RINGS);
        let window = Window {
            seeds: self.window_seeds(&verdict.rings(bad, WINDOW_RINGS)),
            focus: Some(judged.iter().copied().collect()),
        };
        (judged, window)
    }

    /// The seeds of `ids` as used now, in the input's order.
    fn window_seeds(&self, ids: &BTreeSet<usize>) -> Vec<(usize, DVec2)> {
        self.seeds
            .iter()
            .filter(|(id, _)| ids.contains(id) && !self.removed.contains(id))
            .copied()
            .collect()
    }

    /// Planarizes the `window` seeds (with `change` applied) and judges them; `None` when
    /// they give no shell (too few, or collinear).
    fn judge_window(&self, window: &Window, change: Option<Change>) -> Option<Verdict> {
        let seeds = window
            .seeds
            .iter()
            .filter_map(|&(id, uv)| match change {
                Some(Change::Remove(s)) if s == id => None,
                Some(Change::Move(s, to)) if s == id => Some((id, to)),
                _ => Some((id, uv)),
            })
            .collect();
        let judged = self.judge_seeds(seeds, window.focus.clone()).ok()?;
        Some(Verdict::of(&judged.shell, &judged.gate))
    }

    fn judge_seeds(
        &self,
        seeds: Vec<(usize, DVec2)>,
        focus: Option<Vec<usize>>,
    ) -> Result<Judged, PlanarizeError> {
        let input = PlanarizeInput {
            seeds,
            focus,
            ..self.input.clone()
        };
        let shell = planarize::planarize(self.surface, &input, self.spec)?;
        Ok(judge(self.surface, shell, self.fabrication))
    }

    /// The candidate positions of seed `s` at `step` × `max_move` spacings from its ornament
    /// position, in [`DIRECTIONS`] directions, inside the domain and the region.
    fn moves(&self, s: usize, step: f64) -> Vec<Change> {
        let Some(&home) = self.ornament.get(&s) else {
            return Vec::new();
        };
        let Ok(geo) = self.surface.geometry(home.x, home.y, false) else {
            return Vec::new();
        };
        let [e, f, g] = geo.first;
        let reach = step * self.options.max_move * self.spacing;
        (0..DIRECTIONS)
            .filter_map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / DIRECTIONS as f64;
                let (sin, cos) = angle.sin_cos();
                let length = (e * cos * cos + 2.0 * f * cos * sin + g * sin * sin).sqrt();
                let mut to = home + DVec2::new(cos, sin) * (reach / length);
                // The step is measured along the tangent; on the surface it is a chord, a
                // little shorter or longer: bring it back within the bound.
                let chord = self.chord(home, to)?;
                if chord > reach {
                    to = home + (to - home) * (reach / chord);
                }
                (to.is_finite() && self.inside(to) && self.chord(home, to)? <= reach * 1.000_001)
                    .then_some(Change::Move(s, to))
            })
            .collect()
    }

    fn chord(&self, a: DVec2, b: DVec2) -> Option<f64> {
        let pa = self.surface.eval_first(a.x, a.y).s;
        let pb = self.surface.eval_first(b.x, b.y).s;
        let d = pa.distance(pb);
        d.is_finite().then_some(d)
    }

    fn inside(&self, uv: DVec2) -> bool {
        self.input.domain.contains(uv.x, uv.y)
            && self
                .input
                .region_border
                .as_deref()
                .is_none_or(|border| contains_nonzero(border, uv))
    }

    /// The distance a change moves its seed from its ornament position, in spacings (a
    /// removal counts as the longest move, so any move that helps as much is preferred).
    fn distance_of(&self, change: Change) -> f64 {
        match change {
            Change::Move(s, to) => self
                .ornament
                .get(&s)
                .and_then(|&home| self.chord(home, to))
                .map_or(f64::INFINITY, |d| d / self.spacing),
            Change::Remove(_) => f64::INFINITY,
        }
    }

    /// Applies `change`; returns the uv the seed had (a move), for taking it back.
    fn apply(&mut self, change: Change) -> Option<DVec2> {
        match change {
            Change::Move(s, to) => {
                let entry = self.seeds.iter_mut().find(|(id, _)| *id == s)?;
                Some(std::mem::replace(&mut entry.1, to))
            }
            Change::Remove(s) => {
                self.removed.insert(s);
                None
            }
        }
    }

    fn undo(&mut self, change: Change, was: Option<DVec2>) {
        match (change, was) {
            (Change::Move(s, _), Some(uv)) => {
                if let Some(entry) = self.seeds.iter_mut().find(|(id, _)| *id == s) {
                    entry.1 = uv;
                }
            }
            (Change::Remove(s), _) => {
                self.removed.remove(&s);
            }
            (Change::Move(..), None) => {}
        }
        self.frozen.insert(change.seed());
    }

    /// Judges the whole shell after a round's `changes`. Changes near a panel that became
    /// unbuildable (the window missed a flip reaching farther) are taken back and their seeds
    /// frozen, until no panel is worse than before the round; returns the shell, its verdict
    /// and the changes kept.
    fn settle(
        &mut self,
        before: &Verdict,
        mut changes: Vec<(Change, Option<DVec2>)>,
    ) -> Result<(Judged, Verdict, Vec<Change>), PlanarizeError> {
        loop {
            self.evaluations += 1;
            let shell = match self.judge_seeds(self.used(), None) {
                Ok(shell) => shell,
                // The round's seeds give no shell (a candidate its window could planarize):
                // take the whole round back; the shell before it planarized.
                Err(_) if !changes.is_empty() => {
                    for (c, was) in changes.drain(..).rev() {
                        self.undo(c, was);
                    }
                    continue;
                }
                Err(e) => return Err(e),
            };
            let verdict = Verdict::of(&shell.shell, &shell.gate);
            let worse: Vec<usize> = before
                .buildable
                .iter()
                .filter(|&(&s, &b)| b && !verdict.is_buildable(s))
                .map(|(&s, _)| s)
                .collect();
            if worse.is_empty() || changes.is_empty() {
                return Ok((
                    shell,
                    verdict,
                    changes.into_iter().map(|(c, _)| c).collect(),
                ));
            }
            let near: BTreeSet<usize> = worse
                .iter()
                .flat_map(|&s| before.rings(s, WINDOW_RINGS))
                .collect();
            let (undo, keep): (Vec<_>, Vec<_>) = changes
                .into_iter()
                .partition(|(c, _)| near.contains(&c.seed()));
            // A worse panel far from every change (it should not happen): take back all.
            let (undo, keep) = if undo.is_empty() {
                (keep, Vec::new())
            } else {
                (undo, keep)
            };
            for (c, was) in undo.into_iter().rev() {
                self.undo(c, was);
            }
            changes = keep;
        }
    }

    fn removal_budget(&self) -> usize {
        (self.options.max_removed * self.ornament.len() as f64).floor() as usize
    }

    fn removal_diagnostic(&self, seed: usize) -> Diagnostic {
        Diagnostic::new(
            Level::Info,
            REMOVED_CODE,
            format!(
                "seed {seed} removed by the repair (its neighbours' panels take its place): no \
                 move within {} seed spacings made the panels around it buildable",
                self.options.max_move
            ),
        )
        .with_seeds(vec![seed])
    }

    /// The seeds as used now, in the input's order.
    fn used(&self) -> Vec<(usize, DVec2)> {
        self.seeds
            .iter()
            .filter(|(id, _)| !self.removed.contains(id))
            .copied()
            .collect()
    }

    fn report(
        &self,
        bad_before: &[usize],
        after: &Verdict,
        unbuildable_before: usize,
        unbuildable_left: usize,
        rounds: usize,
    ) -> RepairReport {
        let moves: Vec<SeedMove> = self
            .seeds
            .iter()
            .filter(|(id, _)| !self.removed.contains(id))
            .filter_map(|&(id, uv)| {
                let home = *self.ornament.get(&id)?;
                (home != uv).then(|| SeedMove {
                    id,
                    ornament_uv: home,
                    uv,
                    distance: self.chord(home, uv).unwrap_or(f64::NAN) / self.spacing,
                })
            })
            .collect();
        let mut moves = moves;
        moves.sort_by_key(|m| m.id);
        let max_move = moves.iter().map(|m| m.distance).fold(0.0, f64::max);
        let mean_move = if moves.is_empty() {
            0.0
        } else {
            moves.iter().map(|m| m.distance).sum::<f64>() / moves.len() as f64
        };
        RepairReport {
            unbuildable_before,
            panels_repaired: bad_before
                .iter()
                .filter(|&&s| after.is_buildable(s))
                .count(),
            seeds_moved: moves.len(),
            max_move,
            mean_move,
            seeds_removed: self.removed.len(),
            unbuildable_left,
            rounds,
            evaluations: self.evaluations,
            spacing: self.spacing,
            moves,
            removed: self.removed.iter().copied().collect(),
            diagnostics: Vec::new(),
        }
    }
}

/// The move of seed `id` among `moves` (ascending by id, as [`RepairReport::moves`]).
pub fn move_of(moves: &[SeedMove], id: usize) -> Option<&SeedMove> {
    moves
        .binary_search_by_key(&id, |m| m.id)
        .ok()
        .and_then(|k| moves.get(k))
}
