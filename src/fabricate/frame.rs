//! Unrolled panel frames: origin, x along the grain, y = n × x; outlines are coordinates in it.

use super::{Fabrication, Grain};
use crate::planarize::{Panel, PanelMesh};
use crate::surface::Surface;
use glam::{DVec2, DVec3};
use serde::Serialize;

/// A grain direction closer than this to the panel normal (sine of the angle to the plane) has
/// no usable projection: 1° keeps the frame's x axis stable to well under a micron per metre.
pub const MIN_GRAIN_PROJECTION: f64 = 0.017_452_406_437_283_5; // sin 1°

/// An orthonormal frame in a panel's plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Frame {
    /// Origin: the mean of the outer vertices, mm.
    pub origin: DVec3,
    /// Unit x axis (the grain), in the panel plane.
    pub x: DVec3,
    /// Unit y axis, n × x.
    pub y: DVec3,
}

impl Frame {
    /// Coordinates ((p − origin)·x, (p − origin)·y) of each point.
    pub fn flatten(&self, points: &[DVec3]) -> Vec<DVec2> {
        points
            .iter()
            .map(|&p| {
                let d = p - self.origin;
                DVec2::new(d.dot(self.x), d.dot(self.y))
            })
            .collect()
    }
}

/// The frame of `panel` under the job's grain rule; falls back to the longest edge where the
/// rule's direction is (nearly) normal to the panel.
pub fn frame(mesh: &PanelMesh, panel: &Panel, surface: &dyn Surface, spec: &Fabrication) -> Frame {
    let n = panel.plane.normal;
    let points: Vec<DVec3> = panel
        .vertices
        .iter()
        .map(|&v| mesh.vertices[v].point)
        .collect();
    let origin = points.iter().copied().sum::<DVec3>() / points.len().max(1) as f64;
    let x = grain_direction(mesh, panel, surface, spec)
        .and_then(|g| project(g, n))
        .or_else(|| longest_edge(&points).and_then(|g| project(g, n)))
        .unwrap_or_else(|| any_perpendicular(n));
    Frame {
        origin,
        x,
        y: n.cross(x),
    }
}

/// The raw grain direction of the rule (before projection), if the rule gives one.
fn grain_direction(
    mesh: &PanelMesh,
    panel: &Panel,
    surface: &dyn Surface,
    spec: &Fabrication,
) -> Option<DVec3> {
    let at = mesh.seed_index(panel.seed)?;
    let seed = &mesh.seeds[at];
    match spec.grain {
        Grain::LongestEdge => None,
        Grain::T1 => Some(seed.geo.t1),
        Grain::T2 => Some(seed.geo.t2),
        Grain::U => Some(surface.eval(seed.uv.x, seed.uv.y).su),
        Grain::V => Some(surface.eval(seed.uv.x, seed.uv.y).sv),
        Grain::Direction => spec.grain_direction.map(DVec3::from_array),
    }
}

/// `g` projected into the plane with unit normal `n` and normalised, if it has a usable part.
fn project(g: DVec3, n: DVec3) -> Option<DVec3> {
    let len = g.length();
    if !(len > 0.0 && len.is_finite()) {
        return None;
    }
    let p = g - n * n.dot(g);
    (p.length() > MIN_GRAIN_PROJECTION * len).then(|| p.normalize())
}

/// Direction of the longest side of a closed polygon (the first of equal ones).
fn longest_edge(points: &[DVec3]) -> Option<DVec3> {
    let n = points.len();
    (0..n).map(|i| points[(i + 1) % n] - points[i]).fold(
        None,
        |best: Option<DVec3>, d| match best {
            Some(b) if b.length_squared() >= d.length_squared() => Some(b),
            _ => Some(d),
        },
    )
}

fn any_perpendicular(n: DVec3) -> DVec3 {
    n.any_orthonormal_vector()
}
