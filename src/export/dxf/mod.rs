//! Cut files for the CNC: one DXF per sheet (`cut/sheet-001.dxf` …) and optionally one per
//! panel in its own frame (DESIGN §7).
//!
//! Layers (names from `[output.layers]`): the stock outline, the outer-face contour (closed
//! polyline, in sheet coordinates as placed: a mirrored part shows its outer face mirrored), the
//! inner-face contour for 5-axis bevel cutting, the panel label (one TEXT inside the part, sized
//! to it) and per edge a note inside the part next to it: the signed bevel and the neighbouring
//! panel's label. Units mm, extents and limits from the content, no clock time, no GUIDs.

mod cut;
mod writer;

pub use cut::{
    cut_sheets, edge_placements, label_placement, panel_cut, CutPart, CutSheet, EdgeNote,
    TextPlacement, BOUNDARY_WORD, CHAR_WIDTH_OF_HEIGHT, EDGE_HEIGHT_OF_LABEL, EDGE_INSET_OF_HEIGHT,
    EDGE_WIDTH_OF_LENGTH, LABEL_HEIGHT_OF_CLEARANCE, LABEL_WIDTH_OF_DIAMETER,
};
pub use writer::{write_dxf, DXF_DEGREE};
