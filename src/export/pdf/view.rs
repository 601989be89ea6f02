//! Parallel projections of the shell (z up): the cover's axonometric view, the top view and
//! elevations of the assembly map, and the small locator views. Panels are painted back to
//! front (painter's order by centroid depth); a panel faces the viewer when its outward normal
//! points towards the eye.

use super::canvas::{Align, Canvas, Fit, Stroke, BACK_FILL, BLACK, FRONT_FILL, HIGHLIGHT};
use crate::fabricate::gate::Gate;
use crate::geom::{bounds, vertex_centroid};
use crate::labels::panel_label;
use crate::planarize::PanelMesh;
use glam::{DVec2, DVec3};

/// A parallel projection: screen x = p·right, screen y = p·up, depth = p·towards_eye.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// Screen x direction.
    pub right: DVec3,
    /// Screen y direction.
    pub up: DVec3,
    /// Unit vector from the scene towards the eye.
    pub eye: DVec3,
    /// Name printed under the view.
    pub name: &'static str,
}

impl View {
    /// A view from azimuth `az` (degrees, counter-clockwise from +x) and elevation `el` above
    /// the horizon.
    pub fn from_angles(az_deg: f64, el_deg: f64, name: &'static str) -> Self {
        let (az, el) = (az_deg.to_radians(), el_deg.to_radians());
        let eye = DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let right = DVec3::new(-az.sin(), az.cos(), 0.0);
        let up = eye.cross(right);
        View {
            right,
            up,
            eye,
            name,
        }
    }

    /// The cover's axonometric view: from the south-west (front left), 30° up.
    pub fn axonometric() -> Self {
        View::from_angles(-120.0, 30.0, "axonometric view")
    }

    /// Plan: looking down, x right, y up.
    pub fn top() -> Self {
        View {
            right: DVec3::X,
            up: DVec3::Y,
            eye: DVec3::Z,
            name: "top view",
        }
    }

    /// Front elevation: looking along +y (from the south), x right.
    pub fn front() -> Self {
        View {
            right: DVec3::X,
            up: DVec3::Z,
            eye: DVec3::NEG_Y,
            name: "front elevation (from -y)",
        }
    }

    /// Side elevation: looking along −x (from the east), y right.
    pub fn side() -> Self {
        View {
            right: DVec3::Y,
            up: DVec3::Z,
            eye: DVec3::X,
            name: "side elevation (from +x)",
        }
    }

    /// A point on the screen (real mm).
    pub fn project(&self, p: DVec3) -> DVec2 {
        DVec2::new(p.dot(self.right), p.dot(self.up))
    }
}

/// Which panels get their label written in a shell view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Labels<'a> {
    /// None.
    None,
    /// Panels facing the viewer at least this much (cosine of normal and eye direction).
    Facing(f64),
    /// Exactly these panels (by id, a mask per panel).
    Only(&'a [bool]),
}

/// Panel corners projected by `view`.
fn projected(mesh: &PanelMesh, view: &View) -> Vec<Vec<DVec2>> {
    mesh.panels
        .iter()
        .map(|p| {
            p.vertices
                .iter()
                .map(|&v| view.project(mesh.vertices[v].point))
                .collect()
        })
        .collect()
}

/// Screen bounding box of the whole shell in `view`, real mm.
pub fn shell_bounds(mesh: &PanelMesh, view: &View) -> (DVec2, DVec2) {
    bounds(mesh.vertices.iter().map(|v| view.project(v.point))).unwrap_or((DVec2::ZERO, DVec2::ONE))
}

/// Largest font (mm) at which a label fits a panel drawn with `points`, capped at `max_mm`.
fn label_size(points: &[DVec2], max_mm: f64) -> f64 {
    let c = vertex_centroid(points);
    // The nearest corner bounds the label: "P-0001" is about 3.2 em wide, so 0.4 r keeps its
    // half width (0.64 r) inside a hexagon's inscribed circle (0.87 r).
    let r = points
        .iter()
        .map(|p| p.distance(c))
        .fold(f64::INFINITY, f64::min);
    (r * 0.4).min(max_mm)
}

/// Draws the whole shell through `fit`, back to front, panels filled and outlined; the panels
/// the gate rejects are filled red, so the site crew sees what will not arrive.
pub fn draw_shell(
    canvas: &mut Canvas,
    mesh: &PanelMesh,
    view: &View,
    fit: &Fit,
    labels: Labels,
    gate: &Gate,
    line_mm: f64,
) {
    let screen = projected(mesh, view);
    let mut order: Vec<(f64, usize)> = mesh
        .panels
        .iter()
        .map(|p| {
            let n = p.vertices.len().max(1) as f64;
            let c = p
                .vertices
                .iter()
                .map(|&v| mesh.vertices[v].point)
                .sum::<DVec3>()
                / n;
            (c.dot(view.eye), p.id)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let outline = Stroke::solid(BLACK, line_mm);
    for &(_, id) in &order {
        let facing = mesh.panels[id].plane.normal.dot(view.eye);
        let fill = if !gate.is_buildable(id) {
            HIGHLIGHT
        } else if facing >= 0.0 {
            FRONT_FILL
        } else {
            BACK_FILL
        };
        canvas.polygon(&fit.map_all(&screen[id]), Some(fill), Some(outline));
    }
    for &(_, id) in &order {
        let show = match labels {
            Labels::None => false,
            Labels::Facing(min) => mesh.panels[id].plane.normal.dot(view.eye) >= min,
            Labels::Only(mask) => mask.get(id).copied().unwrap_or(false),
        };
        if !show {
            continue;
        }
        let pts = fit.map_all(&screen[id]);
        let size = label_size(&pts, 3.0);
        let c = vertex_centroid(&pts);
        canvas.text(
            c - DVec2::new(0.0, size * 0.35),
            size,
            &panel_label(id),
            Align::Centre,
            false,
        );
    }
}

/// For each panel, the view (index into `views`) it faces most, if it faces any at least `min`.
pub fn best_view(mesh: &PanelMesh, views: &[View], min: f64) -> Vec<Option<usize>> {
    mesh.panels
        .iter()
        .map(|p| {
            views
                .iter()
                .enumerate()
                .map(|(i, v)| (p.plane.normal.dot(v.eye), i))
                .filter(|&(f, _)| f >= min)
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, i)| i)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_are_right_handed_and_unit() {
        for v in [
            View::axonometric(),
            View::top(),
            View::front(),
            View::side(),
        ] {
            assert!((v.right.cross(v.up) - v.eye).length() < 1e-12, "{}", v.name);
            assert!((v.eye.length() - 1.0).abs() < 1e-12);
        }
        // The axonometric eye is above the horizon: z projects upwards on the page.
        assert!(View::axonometric().project(DVec3::Z).y > 0.0);
    }
}
