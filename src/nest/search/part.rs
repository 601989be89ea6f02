//! What the solver derives from each part type once: the jagua-rs item and its fail-fast
//! surrogate, the oriented polygons and boxes, the probes the cover looks up and the core that
//! proves deep collisions.

use super::edge::{bucket_of, Edge};
use super::problem::{Orientation, PartType};
use crate::geom::{bbox, perimeter, signed_area};
use glam::DVec2;
use jagua_rs::entities::Item;
use jagua_rs::geometry::fail_fast::{SPSurrogate, SPSurrogateConfig};
use std::sync::Arc;

/// The fail-fast surrogate jagua-rs builds for each part: poles (inscribed circles, the largest
/// first) until they cover half the part (the share tested before the polygon), or 4 once they
/// cover a quarter, 8 at most.
/// Most poses tested overlap a placed part deeply, and a pole shows it without the polygon
/// being transformed and its edges tested. Each further pole is a search of its own, so the
/// limits trade poles made (setup time, grows with the limit) against polygon tests saved;
/// none is made beyond what is tested.
pub(super) const SURROGATE: SPSurrogateConfig = SPSurrogateConfig {
    n_pole_limits: [(8, 0.0), (4, 0.25), (1, 0.5)],
    ff_pole_area_ratio: 0.5,
};

/// Per part type: the jagua-rs item and, per orientation, the oriented raw polygon and bbox.
pub(super) struct PartData {
    pub(super) item: Arc<Item>,
    /// jagua-rs's centring: internal = original + pre.
    pub(super) pre: DVec2,
    pub(super) area: f64,
    pub(super) perimeter: f64,
    /// (lo, hi) of the oriented shape (pose without translation).
    pub(super) oriented: Vec<(DVec2, DVec2)>,
    /// The oriented shape (pose without translation), counter-clockwise.
    pub(super) polys: Vec<Vec<DVec2>>,
    /// Per orientation and edge (vertex i to i + 1): the direction bucket of the reversed edge,
    /// where its anti-parallel obstacle edges are indexed (an atan2 saved per lookup).
    pub(super) reversed_buckets: Vec<Vec<usize>>,
    /// The fail-fast poles shrunk by the touching band and the clearance (see [`core_of`]), if
    /// the largest is larger than that.
    pub(super) core: Option<SPSurrogate>,
    /// Per orientation: the centres of the fail-fast poles and the corners of the raw polygon
    /// (pose without translation), points of the part grown by half the separation: one inside
    /// a placed part's raw polygon proves a collision (see [`Cover`]).
    pub(super) probes: Vec<Vec<DVec2>>,
    /// Per orientation: the centres of the core's poles, likewise: one inside a placed part's
    /// raw polygon proves a deep collision (see [`Solver::collides_deeply`]).
    pub(super) core_probes: Vec<Vec<DVec2>>,
    /// The touching band (see [`Solver::band`]), set with the solver's clearance.
    pub(super) band: f64,
    /// Per orientation: [`Solver::touch_gaps`], set with the band (looked up for every value
    /// and every candidate a new part may touch, so computed once here).
    pub(super) touch_gaps: Vec<((f64, f64, f64), f64)>,
}

impl PartData {
    /// A part's data from its imported item and its problem part.
    pub(super) fn new(item: Arc<Item>, p: &PartType) -> PartData {
        let (tx, ty) = item.shape_orig().pre_transform.translation();
        let pre = DVec2::new(f64::from(tx), f64::from(ty));
        let polys: Vec<Vec<DVec2>> = p
            .orientations
            .iter()
            .map(|o| o.at(DVec2::ZERO).apply_polygon(&p.shape))
            .collect();
        let probes = p
            .orientations
            .iter()
            .zip(&polys)
            .map(|(o, corners)| {
                pole_centres(item.shape_cd().surrogate(), o, pre)
                    .chain(corners.iter().copied())
                    .collect()
            })
            .collect();
        PartData {
            probes,
            item,
            pre,
            area: signed_area(&p.shape).abs(),
            perimeter: perimeter(&p.shape),
            oriented: polys.iter().map(|q| bbox(q)).collect(),
            reversed_buckets: polys
                .iter()
                .map(|q| {
                    (0..q.len())
                        .map(|i| {
                            Edge::new(q[i], q[(i + 1) % q.len()]).map_or(0, |e| bucket_of(-e.t))
                        })
                        .collect()
                })
                .collect(),
            polys,
            core: None,
            core_probes: Vec::new(),
            band: 0.0,
            touch_gaps: Vec::new(),
        }
    }
}

/// The centres of the fail-fast poles of `surrogate` (jagua-rs's centred frame, `pre` its
/// centring) in orientation `o`, without translation.
pub(super) fn pole_centres<'s>(
    surrogate: &'s SPSurrogate,
    o: &Orientation,
    pre: DVec2,
) -> impl Iterator<Item = DVec2> + 's {
    let pose = o.at(DVec2::ZERO);
    surrogate
        .ff_poles()
        .iter()
        .map(move |c| pose.linear(DVec2::new(c.center.0.into(), c.center.1.into()) - pre))
}

/// `surrogate` with its fail-fast poles shrunk by `shrink`; a pole no larger than that becomes
/// a copy of the largest one, shrunk. Where one of them collides, so does the part at every pose
/// moved by less than `shrink` from it: the pole moved with the part holds the shrunk one (jagua
/// -rs's pole tests, "an edge within the radius or the centre inside", grow with the circle).
/// `None` if no pole is larger than `shrink`.
pub(super) fn core_of(surrogate: &SPSurrogate, shrink: f64) -> Option<SPSurrogate> {
    let n = surrogate.ff_poles().len();
    let largest = *surrogate
        .ff_poles()
        .iter()
        .max_by(|a, b| a.radius.total_cmp(&b.radius))?;
    let shrunk = |r: f32| f64::from(r) - shrink;
    if shrunk(largest.radius) <= 0.0 {
        return None;
    }
    let mut core = surrogate.clone();
    for pole in &mut core.poles[..n] {
        if shrunk(pole.radius) <= 0.0 {
            *pole = largest;
        }
        pole.radius = shrunk(pole.radius) as f32;
    }
    Some(core)
}
