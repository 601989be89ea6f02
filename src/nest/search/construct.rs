//! The greedy construction: a sheet filled from the copies left, at each step the free pose of
//! highest value over the part types in the window.

use super::candidate::{Cand, CandKind};
use super::queue::{Key, Pool};
use super::sheet::SheetState;
use super::solver::Solver;
use super::value::{AREA_WEIGHT, BOTTOM_LEFT_WEIGHT};
use glam::DVec2;
use rayon::prelude::*;
use std::time::Instant;

/// Part types the greedy construction weighs at each step: half of them a spread over all sizes
/// left, the others the largest ones left, all that may still fit the sheet. It bounds a
/// step's work on large jobs (1,000 panels) and leaves the choice unchanged on small ones (the
/// jigsaw's 75 pieces: all of them).
pub(super) const GREEDY_WINDOW: usize = 96;

impl Solver<'_> {
    /// Fills `sheet` greedily from `left`: at each step the free pose of highest value over the
    /// part types in the window (docked candidates, and each part's bottom-left pose), until
    /// none fits. `bias` scales each part type's values.
    ///
    /// The candidates are kept from step to step: placing a part only adds obstacles, so a
    /// candidate that collided stays dropped, docks are generated only against the new part's
    /// edges, only the candidates near enough to the new part to collide are re-checked, and
    /// those within its touching reach re-valued if a part placed since their value was set
    /// touches them (their touching grows; see [`Solver::refresh`]). The window holds
    /// the GREEDY_WINDOW largest part types left that may still fit this sheet; a type leaves it
    /// when its copies are placed or its bottom-left search finds no room, and the next largest
    /// type enters.
    pub(super) fn fill(
        &mut self,
        sheet: &mut SheetState,
        left: &mut Vec<(usize, usize)>,
        bias: &[f64],
    ) {
        // A type admitted while the sheet holds parts docks against all of their edges, and
        // most of those docks collide: an unchanged sheet an improvement step offers the
        // removed parts is mostly full, and a type that enters the window late in a fill
        // finds its sheet crowded. They are checked as they are made and only the free ones
        // valued (see `valued_docks`): the same layout, without valuing docks that collide.
        self.fill_checking(sheet, left, bias, true);
    }

    /// [`Solver::fill`], checking the docks of a type it admits while the sheet holds parts as
    /// they are made when `precheck` is set (the same placements either way).
    pub(super) fn fill_checking(
        &mut self,
        sheet: &mut SheetState,
        left: &mut Vec<(usize, usize)>,
        bias: &[f64],
        precheck: bool,
    ) {
        let mut pool = std::mem::take(&mut self.pool);
        pool.clear();
        self.fill_from(sheet, left, bias, precheck, &mut pool);
        self.pool = pool;
    }

    /// [`Solver::fill_checking`] with the candidates in `pool` (empty).
    pub(super) fn fill_from(
        &mut self,
        sheet: &mut SheetState,
        left: &mut Vec<(usize, usize)>,
        bias: &[f64],
        precheck: bool,
        pool: &mut Pool,
    ) {
        let n = self.problem.parts.len();
        let mut count = vec![0usize; n];
        for &(p, _) in left.iter() {
            count[p] += 1;
        }
        let mut order: Vec<usize> = (0..n).filter(|&p| count[p] > 0).collect();
        order.sort_by(|&a, &b| {
            self.parts[b]
                .area
                .total_cmp(&self.parts[a].area)
                .then(a.cmp(&b))
        });
        let Some(&first) = order.first() else { return };
        let max_area = self.parts[first].area;
        // Admission order: a spread of sizes first (every k-th type by area, so that small
        // parts are at hand to fill the room the large ones leave), then by area.
        if order.len() > GREEDY_WINDOW {
            let spread = GREEDY_WINDOW / 2;
            let mut taken = vec![false; order.len()];
            let mut admit: Vec<usize> = Vec::with_capacity(order.len());
            for j in 0..spread {
                let k = j * order.len() / spread;
                if !taken[k] {
                    taken[k] = true;
                    admit.push(order[k]);
                }
            }
            admit.extend((0..order.len()).filter(|&k| !taken[k]).map(|k| order[k]));
            order = admit;
        }
        let base = |s: &Self, p: usize| AREA_WEIGHT * s.parts[p].area / max_area;
        let mut next = 0;
        let mut in_window = 0;
        let mut active = vec![false; n];
        // Per type: the docks made so far in this fill use the obstacle edges below this.
        let mut made_to = vec![0usize; n];
        let fallback = |s: &Self, p: usize| Cand {
            value: bias[p] * (base(s, p) - BOTTOM_LEFT_WEIGHT),
            part: p,
            orient: 0,
            translation: DVec2::ZERO,
            kind: CandKind::Fallback,
            from_fallback: true,
            valued_with: 0,
        };
        loop {
            if self.deadline.is_some_and(|d| Instant::now() >= d) {
                return;
            }
            // Admit the next types into the window.
            let mut admitted = Vec::new();
            while in_window < GREEDY_WINDOW && next < order.len() {
                let p = order[next];
                next += 1;
                active[p] = true;
                in_window += 1;
                admitted.push(p);
            }
            // Each type's docks from the edges its earlier fills of this sheet have not tried.
            let from: Vec<(usize, usize)> = admitted
                .iter()
                .map(|&p| (p, sheet.docks_tried[p]))
                .collect();
            let crowded = precheck && !sheet.placed.is_empty();
            let valued = self.valued_docks(sheet, &from, bias, &base, crowded);
            for &p in &admitted {
                made_to[p] = sheet.edges.len();
            }
            for (&p, docks) in admitted.iter().zip(valued) {
                for c in docks {
                    pool.push(c, self);
                }
                pool.push(fallback(self, p), self);
            }
            let mut chosen = None;
            let mut admit = false;
            // Checks of the candidates next in line, made beside the one popped (the sheet does
            // not change until a part is placed): (candidate, result).
            let mut ahead: Vec<(usize, Option<(usize, DVec2)>)> = Vec::new();
            while let Some(Key(_, std::cmp::Reverse(i))) = pool.queue.pop() {
                if !pool.alive[i] {
                    continue;
                }
                pool.alive[i] = false;
                let c = pool.cands[i];
                if count[c.part] == 0 {
                    continue;
                }
                let b = base(self, c.part);
                let checked = if matches!(c.kind, CandKind::Recheck | CandKind::Dock { .. }) {
                    match ahead.iter().position(|&(j, _)| j == i) {
                        Some(k) => ahead.swap_remove(k).1,
                        None => {
                            let next =
                                self.look_ahead(&mut pool.queue, &pool.cands, &pool.alive, &count);
                            let mut batch: Vec<(usize, Option<(usize, DVec2)>)> =
                                std::iter::once(i).chain(next).map(|j| (j, None)).collect();
                            batch
                                .par_iter_mut()
                                .for_each(|(j, r)| *r = self.check(sheet, &pool.cands[*j]));
                            let first = batch.swap_remove(0).1;
                            ahead.extend(batch);
                            first
                        }
                    }
                } else {
                    None
                };
                let settled = match c.kind {
                    CandKind::Free => {
                        chosen = Some(c);
                        break;
                    }
                    CandKind::Recheck => {
                        if checked.is_some() {
                            chosen = Some(c);
                            break;
                        }
                        if c.from_fallback && active[c.part] {
                            pool.push(fallback(self, c.part), self);
                        }
                        None
                    }
                    CandKind::Dock { .. } => checked,
                    CandKind::Fallback => match self.best_pose(sheet, c.part) {
                        Some((_, oi, pose)) => Some((oi, pose.translation)),
                        None => {
                            sheet.anchors_tried[c.part] = Some(sheet.boxes.len());
                            // No room left for it on this sheet: the next type takes its slot.
                            if active[c.part] {
                                active[c.part] = false;
                                in_window -= 1;
                                if next < order.len() {
                                    admit = true;
                                    break;
                                }
                            }
                            None
                        }
                    },
                };
                if let Some((oi, t)) = settled {
                    let v = bias[c.part] * self.value(sheet, c.part, oi, t, b);
                    let free = Cand {
                        value: v,
                        orient: oi,
                        translation: t,
                        kind: CandKind::Free,
                        valued_with: sheet.edges.len(),
                        ..c
                    };
                    pool.push(free, self);
                }
            }
            if admit {
                continue;
            }
            let Some(c) = chosen else {
                // Every candidate was popped: each type with copies left has tried all the docks
                // made for it, and they settle nowhere free.
                for p in (0..n).filter(|&p| count[p] > 0) {
                    sheet.docks_tried[p] = sheet.docks_tried[p].max(made_to[p]);
                }
                return;
            };
            let Some(k) = left.iter().position(|&(p, _)| p == c.part) else {
                return;
            };
            let (part, copy) = left.remove(k);
            count[part] -= 1;
            if count[part] == 0 && active[part] {
                active[part] = false;
                in_window -= 1;
            } else if count[part] > 0 {
                // The next copy may take the same pose's neighbourhood again.
                if c.from_fallback {
                    pool.push(fallback(self, part), self);
                }
            }
            let pose = self.pose_of(part, c.orient, c.translation);
            let e0 = sheet.edges.len();
            self.place(sheet, part, copy, c.orient, pose);
            self.refresh(sheet, pool, &count, bias, &base);
            // Docks against the new part's edges.
            let window: Vec<(usize, usize)> =
                (0..n).filter(|&p| active[p]).map(|p| (p, e0)).collect();
            for &(p, _) in &window {
                made_to[p] = sheet.edges.len();
            }
            for c in self
                .valued_docks(sheet, &window, bias, &base, false)
                .into_iter()
                .flatten()
            {
                pool.push(c, self);
            }
        }
    }
}
