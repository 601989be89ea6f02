//! A candidate pose of the greedy construction and its kinds.

use glam::DVec2;

/// A candidate of the greedy construction.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cand {
    pub(super) value: f64,
    pub(super) part: usize,
    pub(super) orient: usize,
    pub(super) translation: DVec2,
    pub(super) kind: CandKind,
    /// Found by (or standing for) the part's bottom-left search: when it stops being free, the
    /// search runs again.
    pub(super) from_fallback: bool,
    /// The number of obstacle edges on the sheet when `value` was set: the edges added since
    /// are those that may have changed it.
    pub(super) valued_with: usize,
}

impl Cand {
    /// An unscored, unchecked dock of `part` in orientation `orient` at `translation`.
    pub(super) fn dock(
        part: usize,
        orient: usize,
        translation: DVec2,
        slide: DVec2,
        max_slide: f64,
        exact: bool,
    ) -> Self {
        Cand {
            value: 0.0,
            part,
            orient,
            translation,
            kind: CandKind::Dock {
                slide,
                max_slide,
                exact,
            },
            from_fallback: false,
            valued_with: 0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum CandKind {
    /// Docked to an obstacle edge with direction `slide`; not collision-checked yet. Only an
    /// `exact` dock (every edge along a parallel obstacle edge) is slid or jiggled free when it
    /// collides: a leaning one that collides has a third part in its wedge and is dropped, which
    /// keeps the collision tests few where leaning docks are many.
    Dock {
        slide: DVec2,
        max_slide: f64,
        exact: bool,
    },
    /// The bottom-left search of the part, not run yet.
    Fallback,
    /// Checked: free at `translation`.
    Free,
    /// Was free, but a part has been placed near it since: free if it still does not collide.
    Recheck,
}
