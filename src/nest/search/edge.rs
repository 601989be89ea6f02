//! Obstacle edges, boxes, and the direction buckets edges are indexed by.

use glam::DVec2;

/// A directed edge of an obstacle (a placed part, counter-clockwise, or the container's
/// boundary, oriented so that its outward side faces the free room).
#[derive(Debug, Clone, Copy)]
pub(super) struct Edge {
    pub(super) a: DVec2,
    /// Unit direction.
    pub(super) t: DVec2,
    pub(super) len: f64,
}

impl Edge {
    pub(super) fn new(a: DVec2, b: DVec2) -> Option<Edge> {
        let len = a.distance(b);
        (len > 0.0).then(|| Edge {
            a,
            t: (b - a) / len,
            len,
        })
    }
    /// Outward normal (the right-hand side of a counter-clockwise edge).
    pub(super) fn normal(&self) -> DVec2 {
        DVec2::new(self.t.y, -self.t.x)
    }
    pub(super) fn b(&self) -> DVec2 {
        self.a + self.t * self.len
    }
    /// Bounding box (lo, hi).
    pub(super) fn bbox(&self) -> (DVec2, DVec2) {
        (self.a.min(self.b()), self.a.max(self.b()))
    }
}

/// Whether the boxes (lo, hi) `a` and `b` meet (touching counts).
pub(super) fn meets((alo, ahi): (DVec2, DVec2), (blo, bhi): (DVec2, DVec2)) -> bool {
    alo.cmple(bhi).all() && blo.cmple(ahi).all()
}

/// The part of box `a` inside box `b`, if any (touching counts).
pub(super) fn clip(
    (alo, ahi): (DVec2, DVec2),
    (blo, bhi): (DVec2, DVec2),
) -> Option<(DVec2, DVec2)> {
    let (lo, hi) = (alo.max(blo), ahi.min(bhi));
    lo.cmple(hi).all().then_some((lo, hi))
}

/// Angle buckets of the obstacle-edge index, rad: wide enough that a pair within DOCK_DRIFT
/// over a short edge (≥ 5 clearances long) lies in the same or an adjacent bucket.
pub(super) const ANGLE_BUCKET: f64 = 0.05;

/// The direction buckets: ⌈2π ÷ ANGLE_BUCKET⌉ (a test checks it; `ceil` is not a const fn).
pub(super) const N_BUCKETS: usize = 126;

// A sheet keeps each edge's bucket in a byte.
const _: () = assert!(N_BUCKETS <= 256);

/// Direction buckets either side of a direction's own that may hold a leaning edge:
/// ⌈asin(LEAN_SINE) ÷ ANGLE_BUCKET⌉ + 1 (a test checks it). A constant, not an asin where it
/// is used: a bucket span is walked for every part edge of every value.
pub(super) const LEAN_BUCKETS: usize = 6;

pub(super) fn bucket_of(t: DVec2) -> usize {
    let a = t.y.atan2(t.x) + std::f64::consts::PI;
    ((a / ANGLE_BUCKET).floor() as usize).min(N_BUCKETS - 1)
}
