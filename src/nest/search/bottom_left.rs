//! A part's bottom-left search: anchors beside the placed parts and at random, checked in
//! parallel, the free ones pushed down and left.

use super::sheet::SheetState;
use super::solver::Solver;
use crate::nest::geometry::Pose;
use glam::DVec2;
use rayon::prelude::*;

/// Candidate positions sampled at random per orientation, besides the neighbours' corners.
pub(super) const RANDOM_CANDIDATES: usize = 16;

/// Free candidates, best first before pushing, that are pushed per orientation.
pub(super) const PUSHED_CANDIDATES: usize = 8;

/// Down-then-left push rounds per candidate.
pub(super) const PUSH_ROUNDS: usize = 4;

/// Bottom-left anchors checked per parallel task: a collision test takes about a microsecond.
pub(super) const ANCHOR_CHUNK: usize = 8;

impl Solver<'_> {
    /// Pushes a free pose along `dir` (a unit axis, negative) as far as it stays free.
    pub(super) fn push(
        &self,
        sheet: &SheetState,
        part: usize,
        pose: Pose,
        dir: DVec2,
        room: f64,
    ) -> Pose {
        let eps = self.problem.clearance;
        if room <= eps {
            return pose;
        }
        let at = |d: f64| Pose {
            translation: pose.translation + dir * d,
            ..pose
        };
        if self.is_free(sheet, part, &at(room)) {
            return at(room);
        }
        let (mut free, mut hit) = (0.0, room);
        while hit - free > eps {
            let mid = 0.5 * (free + hit);
            if self.is_free(sheet, part, &at(mid)) {
                free = mid;
            } else {
                hit = mid;
            }
        }
        at(free)
    }

    /// The best bottom-left free pose of `part` on `sheet`, if any: (score, orientation, pose).
    /// The anchors (random ones included) are drawn first, in order, and then checked and pushed
    /// in parallel; the result does not depend on the thread count.
    pub(super) fn best_pose(
        &mut self,
        sheet: &SheetState,
        part: usize,
    ) -> Option<(f64, usize, Pose)> {
        let anchors = self.anchors(sheet, part);
        let this = &*self;
        let mut starts: Vec<(usize, Pose)> = Vec::new();
        for (oi, anchors) in anchors {
            let (lo, hi) = this.parts[part].oriented[oi];
            let mut free: Vec<(f64, Pose)> = anchors
                .par_iter()
                .with_min_len(ANCHOR_CHUNK)
                .filter_map(|&a| {
                    let pose = this.pose_of(part, oi, a - lo);
                    this.is_free(sheet, part, &pose)
                        .then(|| (score(&pose, lo, hi), pose))
                })
                .collect();
            free.sort_by(|a, b| a.0.total_cmp(&b.0));
            free.dedup_by(|a, b| {
                a.1.translation.distance(b.1.translation) < this.problem.clearance
            });
            starts.extend(free.iter().take(PUSHED_CANDIDATES).map(|&(_, p)| (oi, p)));
        }
        let pushed: Vec<(f64, usize, Pose)> = starts
            .par_iter()
            .map(|&(oi, start)| {
                let pose = this.pushed_bottom_left(sheet, part, oi, start);
                let (lo, hi) = this.parts[part].oriented[oi];
                (score(&pose, lo, hi), oi, pose)
            })
            .collect();
        pushed.into_iter().fold(None, |best, (s, oi, pose)| {
            if best.is_none_or(|(b, _, _)| s < b) {
                Some((s, oi, pose))
            } else {
                best
            }
        })
    }

    /// The anchors of the bottom-left search for each orientation of `part` that fits the
    /// sheet: candidate places of its oriented bounding box's lower-left corner (the sheet's
    /// corner, beside and above each placed part's box, and RANDOM_CANDIDATES seeded samples),
    /// those that keep the box on the sheet. After a search of the part found none free on the
    /// sheet, only the fixed anchors of the boxes placed since are kept (see
    /// `SheetState::anchors_tried`); the random ones are still drawn, and dropped.
    pub(super) fn anchors(&mut self, sheet: &SheetState, part: usize) -> Vec<(usize, Vec<DVec2>)> {
        let bin = &self.bins[sheet.bin];
        let (ulo, uhi) = (bin.lo, bin.hi);
        let gap = self.problem.separation + 2.0 * self.problem.clearance;
        let mut all = Vec::new();
        for oi in 0..self.problem.parts[part].orientations.len() {
            let (lo, hi) = self.parts[part].oriented[oi];
            let size = hi - lo;
            if size.x > uhi.x - ulo.x || size.y > uhi.y - ulo.y {
                continue;
            }
            let tried = sheet.anchors_tried[part];
            let mut anchors = if tried.is_some() { vec![] } else { vec![ulo] };
            for &(a, b) in &sheet.boxes[tried.unwrap_or(0)..] {
                anchors.push(DVec2::new(b.x + gap, a.y));
                anchors.push(DVec2::new(a.x, b.y + gap));
                anchors.push(DVec2::new(b.x + gap, ulo.y));
                anchors.push(DVec2::new(ulo.x, b.y + gap));
            }
            for _ in 0..RANDOM_CANDIDATES {
                let a = DVec2::new(
                    ulo.x + self.rng.unit() * (uhi.x - ulo.x - size.x),
                    ulo.y + self.rng.unit() * (uhi.y - ulo.y - size.y),
                );
                if tried.is_none() {
                    anchors.push(a);
                }
            }
            anchors.retain(|a| a.x + size.x <= uhi.x && a.y + size.y <= uhi.y);
            all.push((oi, anchors));
        }
        all
    }

    /// A free pose pushed down and then left, as far as it stays free, for up to PUSH_ROUNDS
    /// rounds or until it no longer moves.
    pub(super) fn pushed_bottom_left(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        start: Pose,
    ) -> Pose {
        let ulo = self.bins[sheet.bin].lo;
        let lo = self.parts[part].oriented[oi].0;
        let mut pose = start;
        for _ in 0..PUSH_ROUNDS {
            let before = pose.translation;
            let room_y = pose.translation.y + lo.y - ulo.y;
            pose = self.push(sheet, part, pose, DVec2::NEG_Y, room_y);
            let room_x = pose.translation.x + lo.x - ulo.x;
            pose = self.push(sheet, part, pose, DVec2::NEG_X, room_x);
            if pose.translation.distance(before) <= self.problem.clearance {
                break;
            }
        }
        pose
    }
}

/// Bottom-left score along the sheet's length: the part's right edge, then its top edge.
pub(super) fn score(pose: &Pose, lo: DVec2, hi: DVec2) -> f64 {
    let right = pose.translation.x + hi.x;
    let top = pose.translation.y + hi.y;
    let _ = lo;
    right + top
}
