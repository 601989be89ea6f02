//! The buildability gate (DESIGN §5): which panels can be cut, and why the others cannot.
//!
//! A panel is *unbuildable* when its outer face or, once plated, its inner face is
//! self-intersecting, clockwise seen from the normal's tip or of zero area, or when one of its
//! vertices is flagged far (its neighbours' planes meet far from the seed: the panel reaches
//! across the shell). Sides shorter than the length tolerance are repeated points (co-circular
//! seeds), not sides, and are dropped before the faces are tested.
//!
//! The gate runs once, as the plates are made (on the panels alone when the job has no
//! `[fabricate]`); every later stage asks it. Unbuildable panels stay in model.json and the bill
//! of materials, marked rejected with their reason, but are never nested and never reach a cut
//! file. All of them are named in one error-level diagnostic, `unbuildable-panel`.

use super::{Joint, Plate};
use crate::diagnostics::{Diagnostic, Level};
use crate::geom::{bbox, ccw, is_simple, point_segment_distance, signed_area, REL_LENGTH_TOL};
use crate::labels::panel_label;
use crate::planarize::mesh::frame;
use crate::planarize::{PanelMesh, VertexFlag};
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use std::fmt;

/// A face of less area than this cannot be cut, mm²: a hundredth of a millimetre square, far
/// below any part a saw or a laser makes and far above the rounding of a face that closes up
/// on itself (the same threshold the cut files are checked with).
pub const ZERO_AREA_MM2: f64 = 1e-4;

/// The shortest length that is a side, mm, at the least; the gate's length tolerance is the
/// larger of this and [`REL_LENGTH_TOL`] × the shell's size (a micron on a kilometre shell).
/// Below it a side is rounding between two copies of one point.
pub const MIN_SIDE_MM: f64 = 1e-6;

/// The code of the gate's diagnostic.
pub const UNBUILDABLE_CODE: &str = "unbuildable-panel";

/// A face of a plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// The outer face (the panel polygon).
    Outer,
    /// The inner face, `thickness` below (for square joints the prism's, i.e. the outer outline).
    Inner,
}

impl Face {
    fn name(self) -> &'static str {
        match self {
            Face::Outer => "outer",
            Face::Inner => "inner",
        }
    }
}

/// Why a panel cannot be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reason {
    /// Two sides of the face cross or touch (a bow-tie).
    SelfIntersecting(Face),
    /// The corner at this vertex id lies within the length tolerance of a side of the face it
    /// does not bound: a spike of zero width or a waist pinched to a point. The vertex is
    /// flagged [`VertexFlag::Touching`].
    Touching(Face, usize),
    /// The face runs clockwise seen from the normal's tip (folded, or a plate turned inside
    /// out by its thickness).
    Clockwise(Face),
    /// The face encloses less than [`ZERO_AREA_MM2`].
    ZeroArea(Face),
    /// A vertex (this id) is flagged far: the panel reaches across the shell.
    FarVertex(usize),
}

impl Reason {
    /// The face the reason concerns, if any.
    pub fn face(self) -> Option<Face> {
        match self {
            Reason::SelfIntersecting(f)
            | Reason::Touching(f, _)
            | Reason::Clockwise(f)
            | Reason::ZeroArea(f) => Some(f),
            Reason::FarVertex(_) => None,
        }
    }
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::SelfIntersecting(face) => write!(f, "{} face self-intersecting", face.name()),
            Reason::Touching(face, v) => {
                write!(f, "{} face touches itself at vertex {v}", face.name())
            }
            Reason::Clockwise(face) => write!(f, "{} face clockwise", face.name()),
            Reason::ZeroArea(face) => write!(f, "{} face of zero area", face.name()),
            Reason::FarVertex(v) => write!(f, "vertex {v} far from its seeds"),
        }
    }
}

/// The gate's verdict on every panel.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Gate {
    /// Per panel id: why it cannot be built, `None` when it can.
    pub rejected: Vec<Option<Reason>>,
}

impl Gate {
    /// Judges the outer face of every panel of `mesh` (a shell without plates).
    pub fn of_panels(mesh: &PanelMesh) -> Gate {
        Gate::judge_all(mesh, |id| Some(in_plane(mesh, id)), |_| None)
    }

    /// Judges both faces of every plate: `plates[id]` is panel `id` of `mesh` (the plates'
    /// own mesh); a square joint's inner face is its outer outline, so only mitres have one of
    /// their own to test.
    pub fn of_plates(mesh: &PanelMesh, plates: &[Plate], joint: Joint) -> Gate {
        Gate::judge_all(
            mesh,
            |id| Some(plates.get(id)?.outline.clone()),
            |id| match joint {
                Joint::Mitre => Some(plates.get(id)?.inner_outline.clone()),
                Joint::Square => None,
            },
        )
    }

    /// Judges every panel by its outer and inner face (each a ring with one point per vertex
    /// of the panel, when there is one to test) and its vertices' flags (parallel over the
    /// panels).
    fn judge_all(
        mesh: &PanelMesh,
        outer: impl Fn(usize) -> Option<Vec<DVec2>> + Sync,
        inner: impl Fn(usize) -> Option<Vec<DVec2>> + Sync,
    ) -> Gate {
        let tol = length_tolerance(mesh);
        let vertices = |id: usize| mesh.panels[id].vertices.as_slice();
        let judge = |id: usize, face: Face, ring: Option<Vec<DVec2>>| {
            face_defect(&ring?, tol).map(|d| d.reason(face, vertices(id)))
        };
        let rejected = (0..mesh.panels.len())
            .into_par_iter()
            .map(|id| {
                judge(id, Face::Outer, outer(id))
                    .or_else(|| judge(id, Face::Inner, inner(id)))
                    .or_else(|| far_vertex(mesh, id).map(Reason::FarVertex))
            })
            .collect();
        Gate { rejected }
    }

    /// Flags [`VertexFlag::Touching`] on every vertex where a rejected face touches itself,
    /// so model.json shows where.
    pub fn mark_touching(&self, mesh: &mut PanelMesh) {
        for v in self.touching_vertices() {
            if let Some(vertex) = mesh.vertices.get_mut(v) {
                if !vertex.flags.contains(&VertexFlag::Touching) {
                    vertex.flags.push(VertexFlag::Touching);
                    vertex.flags.sort_unstable();
                }
            }
        }
    }

    /// The vertices where a rejected face touches itself.
    pub fn touching_vertices(&self) -> Vec<usize> {
        self.rejected
            .iter()
            .filter_map(|r| match r {
                Some(Reason::Touching(_, v)) => Some(*v),
                _ => None,
            })
            .collect()
    }

    /// Whether panel `id` can be built (a panel the gate has not seen can).
    pub fn is_buildable(&self, id: usize) -> bool {
        self.reason(id).is_none()
    }

    /// Why panel `id` cannot be built, if it cannot.
    pub fn reason(&self, id: usize) -> Option<Reason> {
        self.rejected.get(id).copied().flatten()
    }

    /// The ids of the unbuildable panels, ascending.
    pub fn rejected_ids(&self) -> Vec<usize> {
        (0..self.rejected.len())
            .filter(|&id| !self.is_buildable(id))
            .collect()
    }

    /// How many panels cannot be built.
    pub fn rejected_count(&self) -> usize {
        self.rejected.iter().filter(|r| r.is_some()).count()
    }

    /// The one `unbuildable-panel` error naming every unbuildable panel with its reason; none
    /// when every panel can be built.
    pub fn diagnostic(&self) -> Option<Diagnostic> {
        let ids = self.rejected_ids();
        if ids.is_empty() {
            return None;
        }
        let named: Vec<String> = ids
            .iter()
            .filter_map(|&id| Some(format!("{} ({})", panel_label(id), self.reason(id)?)))
            .collect();
        let message = format!(
            "{} {} cannot be built and {} left out of the nesting and the cut files (kept in \
             model.json and the BOM as rejected): {}",
            ids.len(),
            if ids.len() == 1 { "panel" } else { "panels" },
            if ids.len() == 1 { "is" } else { "are" },
            named.join(", ")
        );
        Some(Diagnostic::new(Level::Error, UNBUILDABLE_CODE, message).with_panels(ids))
    }
}

/// The gate's length tolerance for `mesh`: [`REL_LENGTH_TOL`] of its bounding box's diagonal,
/// at least [`MIN_SIDE_MM`].
pub fn length_tolerance(mesh: &PanelMesh) -> f64 {
    let (lo, hi) = mesh
        .vertices
        .iter()
        .map(|v| v.point)
        .filter(|p| p.is_finite())
        .fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
    let size = (hi - lo).length();
    if size.is_finite() {
        (REL_LENGTH_TOL * size).max(MIN_SIDE_MM)
    } else {
        MIN_SIDE_MM
    }
}

/// What is wrong with a face, before it is said of a face and a vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Defect {
    SelfIntersecting,
    /// At the ring's corner with this index.
    Touching(usize),
    Clockwise,
    ZeroArea,
}

impl Defect {
    /// The reason for `face` of a panel whose ring corners are `vertices`.
    fn reason(self, face: Face, vertices: &[usize]) -> Reason {
        match self {
            Defect::SelfIntersecting => Reason::SelfIntersecting(face),
            Defect::Touching(i) => Reason::Touching(face, vertices.get(i).copied().unwrap_or(i)),
            Defect::Clockwise => Reason::Clockwise(face),
            Defect::ZeroArea => Reason::ZeroArea(face),
        }
    }
}

/// The first vertex of panel `id` flagged far, if any.
fn far_vertex(mesh: &PanelMesh, id: usize) -> Option<usize> {
    mesh.panels[id].vertices.iter().copied().find(|&v| {
        mesh.vertices
            .get(v)
            .is_some_and(|v| v.flags.contains(&VertexFlag::Far))
    })
}

/// Panel `id`'s polygon in a right-handed basis of its plane.
fn in_plane(mesh: &PanelMesh, id: usize) -> Vec<DVec2> {
    let p = &mesh.panels[id];
    let (e1, e2) = frame(p.plane.normal);
    p.vertices
        .iter()
        .filter_map(|&v| mesh.vertices.get(v))
        .map(|v| DVec2::new(v.point.dot(e1), v.point.dot(e2)))
        .collect()
}

/// What is wrong with a face given counter-clockwise in its plane, if anything.
fn face_defect(ring: &[DVec2], tol: f64) -> Option<Defect> {
    let kept = kept_corners(ring, tol);
    let points: Vec<DVec2> = kept.iter().map(|&i| ring[i]).collect();
    if points.len() < 3 {
        return Some(Defect::ZeroArea);
    }
    if !is_simple(&points) {
        return Some(Defect::SelfIntersecting);
    }
    let area = signed_area(ring);
    if !area.is_finite() || area < -ZERO_AREA_MM2 {
        Some(Defect::Clockwise)
    } else if area <= ZERO_AREA_MM2 {
        Some(Defect::ZeroArea)
    } else {
        touching_corner(&points, tol).map(|k| Defect::Touching(kept[k]))
    }
}

/// Why an outline of either winding — a part handed to `plateshell nest` — cannot be cut, if
/// it cannot: its sides cross, it touches itself, or it encloses no area. Its length tolerance
/// is [`REL_LENGTH_TOL`] of its own size, at least [`MIN_SIDE_MM`].
pub fn outline_defect(ring: &[DVec2]) -> Option<String> {
    let (lo, hi) = bbox(ring);
    let tol = (REL_LENGTH_TOL * (hi - lo).length()).max(MIN_SIDE_MM);
    let ring = ccw(ring.to_vec());
    face_defect(&ring, tol).map(|d| match d {
        Defect::SelfIntersecting => "is self-intersecting (two sides cross)".to_string(),
        Defect::Touching(i) => format!(
            "touches itself at ({}, {}): a corner on a side it does not bound",
            ring[i].x, ring[i].y
        ),
        Defect::Clockwise | Defect::ZeroArea => {
            format!("encloses no area (less than {ZERO_AREA_MM2} square units)")
        }
    })
}

/// The first corner of `ring` that lies within `tol` of a side it does not bound: a spike of
/// zero width or a waist pinched to a point. Exactly simple, such a face still touches itself
/// once its coordinates are placed on a sheet and rounded, and no tool cuts it. (Two sides
/// that do not cross come closest at a corner of one of them, so corners against sides cover
/// every pair.)
fn touching_corner(ring: &[DVec2], tol: f64) -> Option<usize> {
    let n = ring.len();
    (0..n).find(|&i| {
        (0..n)
            .filter(|&j| j != i && (j + 1) % n != i)
            .any(|j| point_segment_distance(ring[i], ring[j], ring[(j + 1) % n]) <= tol)
    })
}

/// The ring without the points that lie within `tol` of the point before them (cyclically):
/// each side shorter than `tol` is dropped.
pub fn without_short_sides(ring: &[DVec2], tol: f64) -> Vec<DVec2> {
    kept_corners(ring, tol)
        .into_iter()
        .map(|i| ring[i])
        .collect()
}

/// The indices of the corners [`without_short_sides`] keeps.
fn kept_corners(ring: &[DVec2], tol: f64) -> Vec<usize> {
    let n = ring.len();
    (0..n)
        .filter(|&i| ring[i].distance(ring[(i + n - 1) % n]) > tol)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planarize::tests::{saddle_non_simple, simple_areas};
    use crate::planarize::NeighbourStrategy;

    /// A folded panel is never silent: the gate rejects every clockwise panel of a saddle.
    #[test]
    fn inverted_panels_are_rejected_by_the_gate() {
        let (_, _, r) = saddle_non_simple(NeighbourStrategy::Uv);
        let gate = Gate::of_panels(&r.mesh);
        for (id, a) in simple_areas(&r.mesh) {
            if a <= 0.0 {
                assert!(!gate.is_buildable(id), "panel {id} area {a}");
            }
        }
    }

    fn ring(pts: &[(f64, f64)]) -> Vec<DVec2> {
        pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    const TOL: f64 = 1e-6;

    /// A square with a corner at (5, 1e-12) on its bottom side's line: exactly simple, but a
    /// zero-width spike no tool cuts and rounding on a sheet closes.
    fn spike() -> Vec<DVec2> {
        ring(&[
            (0.0, 0.0),
            (10.0, 0.0),
            (5.0, 1e-12),
            (10.0, 10.0),
            (0.0, 10.0),
        ])
    }

    #[test]
    fn a_counter_clockwise_square_passes() {
        let square = ring(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]);
        assert_eq!(face_defect(&square, TOL), None);
    }

    #[test]
    fn a_bow_tie_is_self_intersecting() {
        let bow_tie = ring(&[(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)]);
        assert_eq!(face_defect(&bow_tie, TOL), Some(Defect::SelfIntersecting));
    }

    #[test]
    fn a_zero_width_spike_touches_itself_at_its_corner() {
        let spike = spike();
        assert!(is_simple(&spike));
        assert_eq!(face_defect(&spike, TOL), Some(Defect::Touching(2)));
        // A notch a millimetre deep is a face.
        let notch = ring(&[
            (0.0, 0.0),
            (10.0, 0.0),
            (5.0, 1.0),
            (10.0, 10.0),
            (0.0, 10.0),
        ]);
        assert_eq!(face_defect(&notch, TOL), None);
    }

    #[test]
    fn a_clockwise_square_is_clockwise_even_with_a_repeated_corner() {
        // The repeated corner is 1e-9 mm off: not the same bits, but no side.
        let square = ring(&[
            (0.0, 0.0),
            (0.0, 10.0),
            (1e-9, 10.0),
            (10.0, 10.0),
            (10.0, 0.0),
        ]);
        assert_eq!(face_defect(&square, TOL), Some(Defect::Clockwise));
    }

    #[test]
    fn a_doubled_segment_has_zero_area() {
        let segment = ring(&[(0.0, 0.0), (1100.0, 0.0), (0.0, 1e-12)]);
        assert_eq!(face_defect(&segment, TOL), Some(Defect::ZeroArea));
        let point = ring(&[(5.0, 5.0), (5.0, 5.0 + 1e-9), (5.0 + 1e-9, 5.0)]);
        assert_eq!(face_defect(&point, TOL), Some(Defect::ZeroArea));
    }

    #[test]
    fn an_outline_of_either_winding_is_judged_alike() {
        let square = ring(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]);
        let mut clockwise = square.clone();
        clockwise.reverse();
        assert_eq!(outline_defect(&square), None);
        assert_eq!(outline_defect(&clockwise), None);
        let bow_tie = ring(&[(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)]);
        assert!(outline_defect(&bow_tie)
            .unwrap()
            .contains("self-intersecting"));
        let segment = ring(&[(0.0, 0.0), (550.0, 0.0), (1100.0, 0.0), (550.0, 1e-7)]);
        assert!(outline_defect(&segment).unwrap().contains("no area"));
        let spike = spike();
        let why = outline_defect(&spike).unwrap();
        assert!(
            why.contains("touches itself at (5, 0.000000000001)"),
            "{why}"
        );
    }

    #[test]
    fn short_sides_are_dropped_relative_to_the_point_before() {
        let pts = ring(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1e-7), (0.0, 1.0)]);
        assert_eq!(
            without_short_sides(&pts, TOL),
            ring(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)])
        );
    }

    #[test]
    fn the_diagnostic_names_every_rejected_panel_with_its_reason() {
        let gate = Gate {
            rejected: vec![
                None,
                Some(Reason::SelfIntersecting(Face::Outer)),
                None,
                Some(Reason::FarVertex(7)),
                Some(Reason::Touching(Face::Inner, 12)),
            ],
        };
        assert!(gate.is_buildable(0) && !gate.is_buildable(1) && gate.is_buildable(9));
        assert_eq!(gate.rejected_count(), 3);
        assert_eq!(gate.touching_vertices(), vec![12]);
        let d = gate.diagnostic().expect("two rejected");
        assert_eq!(d.level, Level::Error);
        assert_eq!(d.code, UNBUILDABLE_CODE);
        assert_eq!(d.panels, vec![1, 3, 4]);
        assert!(
            d.message.contains("P-0002 (outer face self-intersecting)")
                && d.message.contains("P-0004 (vertex 7 far from its seeds)")
                && d.message
                    .contains("P-0005 (inner face touches itself at vertex 12)"),
            "{}",
            d.message
        );
        assert_eq!(Gate::default().diagnostic(), None);
    }
}
