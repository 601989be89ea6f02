//! What a cut file draws, as plain data: per sheet the stock outline and, per part, both face
//! contours as placed, the panel label and one note per edge (bevel and neighbour). Also where
//! the texts go, so the DXF and the laser SVG put them in the same places.

use crate::fabricate::gate::{length_tolerance, without_short_sides};
use crate::fabricate::Plates;
use crate::geom::{deepest_point, vertex_centroid};
use crate::labels::label_or_id;
use crate::nest::{Layout, Pose, Stock};
use glam::DVec2;

/// One sheet (or one panel on its own) as the cut files draw it, sheet coordinates, mm. Its
/// stock is the nester's ([`Layout::stock`]); its parts, unlike a
/// [`crate::nest::SheetDrawing`]'s footprints, are what is cut: both faces and the edge notes.
#[derive(Debug, Clone, PartialEq)]
pub struct CutSheet {
    /// Title (the stock name, or the panel label for a per-panel file).
    pub name: String,
    /// The stock (its usable area drawn by the SVG only), `None` for a part in its own frame.
    pub stock: Option<Stock>,
    /// The parts on it.
    pub parts: Vec<CutPart>,
}

/// One plate as placed.
#[derive(Debug, Clone, PartialEq)]
pub struct CutPart {
    /// Panel label.
    pub label: String,
    /// Outer-face contour (the panel `outline` under its placement), counter-clockwise.
    pub top: Vec<DVec2>,
    /// Inner-face contour (`inner_outline` under the same placement), counter-clockwise;
    /// `None` where it is the outer one (a square-cut prism: one contour, one toolpath).
    pub bottom: Option<Vec<DVec2>>,
    /// One note per side of the outer face.
    pub edges: Vec<EdgeNote>,
}

/// What the crew needs at one edge to cut and match it.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeNote {
    /// Start of the side on the outer face; the part lies to the left of `from` → `to`.
    pub from: DVec2,
    /// End of the side.
    pub to: DVec2,
    /// Signed bevel from a square cut, degrees (+ where the inner face is smaller).
    pub bevel_deg: f64,
    /// The neighbouring panel's label, `None` on the shell's boundary.
    pub neighbour: Option<String>,
}

impl EdgeNote {
    /// The note as text, `degree` being the degree sign of the target format.
    pub fn text(&self, degree: &str) -> String {
        let other = self.neighbour.as_deref().unwrap_or(BOUNDARY_WORD);
        format!("{:+.1}{degree} {other}", self.bevel_deg)
    }
}

/// What an edge note names instead of a neighbour on the shell's boundary.
pub const BOUNDARY_WORD: &str = "boundary";

/// Where and how large a text is drawn: centred (horizontally and vertically) on `at`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextPlacement {
    /// Centre of the text, sheet coordinates.
    pub at: DVec2,
    /// Cap height, mm.
    pub height: f64,
    /// Direction of the baseline, degrees counter-clockwise from the sheet's x axis.
    pub angle_deg: f64,
}

/// Width of one character over the text height, a generous estimate for the usual CAD fonts
/// (txt, simplex, Arial caps are 0.6–0.9): texts are sized so that they fit at this width.
pub const CHAR_WIDTH_OF_HEIGHT: f64 = 0.9;

/// Label height over the part's clearance (the radius of the largest circle inside it): large
/// enough to read across a workshop, small enough to leave room for the edge notes.
pub const LABEL_HEIGHT_OF_CLEARANCE: f64 = 0.3;

/// Share of the clearance circle's diameter the label may span.
pub const LABEL_WIDTH_OF_DIAMETER: f64 = 0.8;

/// Edge note height over the label height: secondary information.
pub const EDGE_HEIGHT_OF_LABEL: f64 = 0.4;

/// Share of its edge's length an edge note may span, so that notes of neighbouring sides do not
/// run into each other at the corners.
pub const EDGE_WIDTH_OF_LENGTH: f64 = 0.6;

/// Distance of an edge note's centre line from its edge, in note heights: half a height clear.
pub const EDGE_INSET_OF_HEIGHT: f64 = 1.0;

/// The sheets of `layout` as the cut files draw them, in sheet order; `labels[p]` names panel p.
pub fn cut_sheets(layout: &Layout, plates: &Plates, labels: &[String]) -> Vec<CutSheet> {
    let tol = length_tolerance(&plates.mesh);
    layout
        .sheets
        .iter()
        .map(|s| CutSheet {
            name: s.name.clone(),
            stock: Some(layout.stock(s)),
            parts: layout
                .placed(s)
                .map(|(p, pose)| cut_part(plates, p, &pose, labels, tol))
                .collect(),
        })
        .collect()
}

/// Panel `panel` alone in its own frame (x along the grain), for shops that nest themselves.
pub fn panel_cut(plates: &Plates, panel: usize, labels: &[String]) -> CutSheet {
    let identity = Pose {
        rotation_deg: 0.0,
        mirrored: false,
        translation: DVec2::ZERO,
    };
    let part = cut_part(
        plates,
        panel,
        &identity,
        labels,
        length_tolerance(&plates.mesh),
    );
    CutSheet {
        name: part.label.clone(),
        stock: None,
        parts: vec![part],
    }
}

/// Panel `p` under `pose`. Sides no longer than `tol` (repeated points where seeds are
/// co-circular) are left out of the contours and get no note: a zero-length segment is no
/// toolpath, and a reader would see the contour touch itself there.
fn cut_part(plates: &Plates, p: usize, pose: &Pose, labels: &[String], tol: f64) -> CutPart {
    let plate = &plates.plates[p];
    let neighbours = plates.mesh.panels.get(p).map(|panel| &panel.neighbours);
    let n = plate.outline.len();
    let edges = (0..n)
        .filter(|&i| plate.outline[i].distance(plate.outline[(i + 1) % n]) > tol)
        .map(|i| {
            let (a, b) = (
                pose.apply(plate.outline[i]),
                pose.apply(plate.outline[(i + 1) % n]),
            );
            // A mirror turns the counter-clockwise side around: keep the part on the left.
            let (from, to) = if pose.mirrored { (b, a) } else { (a, b) };
            EdgeNote {
                from,
                to,
                bevel_deg: plate.bevels.get(i).copied().unwrap_or(0.0),
                neighbour: neighbours
                    .and_then(|ns| ns.get(i).copied().flatten())
                    .map(|q| label_or_id(labels, q)),
            }
        })
        .collect();
    let contour = |ring: &[DVec2]| pose.apply_polygon(&without_short_sides(ring, tol));
    CutPart {
        label: label_or_id(labels, p),
        top: contour(&plate.outline),
        bottom: (plate.inner_outline != plate.outline).then(|| contour(&plate.inner_outline)),
        edges,
    }
}

/// Where a part's label goes: at its deepest point, horizontal, sized to the part.
pub fn label_placement(part: &CutPart) -> TextPlacement {
    let (at, clearance) = deepest_point(&part.top).unwrap_or((vertex_centroid(&part.top), 0.0));
    let chars = part.label.chars().count().max(1) as f64;
    let by_width = LABEL_WIDTH_OF_DIAMETER * 2.0 * clearance / (CHAR_WIDTH_OF_HEIGHT * chars);
    TextPlacement {
        at,
        height: (LABEL_HEIGHT_OF_CLEARANCE * clearance).min(by_width),
        angle_deg: 0.0,
    }
}

/// Where each edge note goes: along its side, inside the part, `text(i)` being its text.
pub fn edge_placements(
    part: &CutPart,
    label_height: f64,
    text: impl Fn(&EdgeNote) -> String,
) -> Vec<TextPlacement> {
    part.edges
        .iter()
        .map(|e| {
            let run = e.to - e.from;
            let length = run.length();
            let dir = if length > 0.0 { run / length } else { DVec2::X };
            let chars = text(e).chars().count().max(1) as f64;
            let height = (EDGE_HEIGHT_OF_LABEL * label_height)
                .min(EDGE_WIDTH_OF_LENGTH * length / (CHAR_WIDTH_OF_HEIGHT * chars));
            TextPlacement {
                at: (e.from + e.to) * 0.5 + dir.perp() * (EDGE_INSET_OF_HEIGHT * height),
                height,
                angle_deg: dir.y.atan2(dir.x).to_degrees(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::rectangle;

    fn square(side: f64) -> Vec<DVec2> {
        rectangle(DVec2::ZERO, DVec2::splat(side))
    }

    #[test]
    fn the_label_of_an_l_shape_lies_inside_it() {
        // An L whose centroid (about (3.5, 3.5)) lies outside the part.
        let l = vec![
            DVec2::ZERO,
            DVec2::new(10.0, 0.0),
            DVec2::new(10.0, 2.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 10.0),
            DVec2::new(0.0, 10.0),
        ];
        let part = CutPart {
            label: "P-0001".into(),
            top: l.clone(),
            bottom: None,
            edges: vec![],
        };
        let t = label_placement(&part);
        assert!(crate::geom::contains_even_odd(&l, t.at), "{:?}", t.at);
        // The largest circle touches x = 0, y = 0 and the inner corner (2, 2): centre (a, a)
        // with a = √2·(2 − a). For six characters the width limit 0.8·2·a/(0.9·6) wins.
        let a = 2.0 * 2f64.sqrt() / (1.0 + 2f64.sqrt());
        assert!((t.at - DVec2::splat(a)).length() < 1e-3, "{:?}", t.at);
        assert!((t.height - 1.6 * a / 5.4).abs() < 1e-3, "{}", t.height);
    }

    #[test]
    fn edge_notes_sit_inside_next_to_their_side() {
        let top = square(100.0);
        let note = EdgeNote {
            from: top[0],
            to: top[1],
            bevel_deg: 2.34,
            neighbour: Some("P-0002".into()),
        };
        assert_eq!(note.text("°"), "+2.3° P-0002");
        let part = CutPart {
            label: "P-0001".into(),
            top: top.clone(),
            bottom: None,
            edges: vec![note],
        };
        let t = edge_placements(&part, 10.0, |e| e.text("°"))[0];
        assert_eq!(t.angle_deg, 0.0);
        assert!((t.height - 4.0).abs() < 1e-12);
        assert!(
            (t.at - DVec2::new(50.0, 4.0)).length() < 1e-12,
            "{:?}",
            t.at
        );
    }
}
