//! The collision tests: jagua-rs's, and the cover's shortcuts before it (a probe in a covered
//! cell proves a collision; a core pole in one proves a deep one).

use super::sheet::SheetState;
use super::solver::Solver;
use crate::nest::geometry::Pose;
use glam::DVec2;
use jagua_rs::collision_detection::hazards::filter::NoFilter;
use jagua_rs::geometry::geo_traits::Transformable;
use jagua_rs::geometry::DTransformation;

impl Solver<'_> {
    /// The jagua-rs transformation of part `part` at `pose`.
    pub(super) fn d_transf(&self, part: usize, pose: &Pose) -> DTransformation {
        let pre = self.parts[part].pre;
        let t = pose.translation - pose.linear(pre);
        DTransformation::new(
            pose.rotation_deg.to_radians() as f32,
            (t.x as f32, t.y as f32),
        )
        .with_reflection(pose.mirrored)
    }

    /// Whether `part` at `pose` stays clear of the sheet's border and its placed parts: its
    /// fail-fast poles first (a hit proves a collision), then its polygon.
    pub(super) fn is_free(&self, sheet: &SheetState, part: usize, pose: &Pose) -> bool {
        let t = self.d_transf(part, pose).compose();
        let cd = self.parts[part].item.shape_cd();
        let cde = sheet.layout.cde();
        if cde.detect_surrogate_collision(cd.surrogate(), &t, &NoFilter) {
            return false;
        }
        !cde.detect_poly_collision(&cd.transform_clone(&t), &NoFilter)
    }

    /// [`Solver::is_free`] at the pose of `part` oriented `oi` at translation `t`, where a pole
    /// centre or a corner in a cell wholly inside a placed part proves the collision first
    /// (most collision tests end there, before any edge is tested).
    pub(super) fn is_free_at(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2) -> bool {
        if self.parts[part].probes[oi]
            .iter()
            .any(|&c| sheet.cover.holds(c + t))
        {
            return false;
        }
        self.is_free(sheet, part, &self.pose_of(part, oi, t))
    }

    /// Whether `part` oriented `oi` at translation `t` collides even shrunk by its band (a pole
    /// of its core collides): then it collides at every pose moved by at most the band from
    /// there. A core pole's centre in a covered cell proves it before jagua-rs is asked.
    pub(super) fn collides_deeply(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        t: DVec2,
    ) -> bool {
        self.covers_core(sheet, part, oi, t)
            || self.core_collides(sheet, part, &self.pose_of(part, oi, t))
    }

    /// Whether a pole centre of `part`'s core, oriented `oi` at translation `t`, lies in a
    /// covered cell: the cheap half of [`Solver::collides_deeply`].
    pub(super) fn covers_core(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2) -> bool {
        self.parts[part].core_probes[oi]
            .iter()
            .any(|&c| sheet.cover.holds(c + t))
    }

    /// Whether a pole of `part`'s core collides at `pose`, by jagua-rs's test.
    pub(super) fn core_collides(&self, sheet: &SheetState, part: usize, pose: &Pose) -> bool {
        self.parts[part].core.as_ref().is_some_and(|core| {
            let t = self.d_transf(part, pose).compose();
            sheet
                .layout
                .cde()
                .detect_surrogate_collision(core, &t, &NoFilter)
        })
    }
}
