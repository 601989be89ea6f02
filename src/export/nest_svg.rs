//! One SVG per used sheet (`cut/sheet-001.svg` …) for laser cutters, whose drivers map stroke
//! colours to operations: red 0.01 mm hairlines are cuts (the contour of the face chosen by
//! `[output] svg_face`), blue is engraving (labels and edge notes as text), grey is the stock
//! and its margin, for reference only (set it to "no output"). Width and height in mm with a
//! matching viewBox, so 1 user unit = 1 mm; every path is closed. Sheet y points up, as in the
//! model; the SVG is flipped so it reads the same. `plateshell nest` draws its bins the same way.

use super::SvgFace;
use crate::export::dxf::{edge_placements, label_placement, CutSheet, TextPlacement};
use crate::geom::{bounds, vertex_centroid};
use crate::nest::{footprint, SheetDrawing, Stock};
use glam::DVec2;
use std::io::Write;

/// Stroke width of a hairline, mm: lasers cut any stroke under ~0.1 mm as a vector line.
pub const HAIRLINE_MM: f64 = 0.01;

/// Cut colour (red: the usual "vector cut" pen of laser drivers).
pub const CUT_COLOUR: &str = "#ff0000";

/// Engrave/score colour (blue).
pub const ENGRAVE_COLOUR: &str = "#0000ff";

/// Reference colour for the stock and its margin (grey: not a cut, not an engraving).
pub const REFERENCE_COLOUR: &str = "#808080";

/// SVG font size (em) over the cap height the texts are planned for: sans-serif capitals are
/// about 0.7 em tall.
const EM_OF_CAP_HEIGHT: f64 = 1.0 / 0.7;

/// Text height of `plateshell nest` labels over the sheet diagonal (no part geometry to size it).
const INSTANCE_LABEL_OF_DIAGONAL: f64 = 0.01;

/// One part as the SVG draws it.
struct SvgPart {
    cut: Vec<DVec2>,
    texts: Vec<(String, TextPlacement)>,
}

fn path(poly: &[DVec2], flip: f64) -> String {
    let mut d = String::new();
    for (i, p) in poly.iter().enumerate() {
        d.push_str(if i == 0 { "M" } else { " L" });
        d.push_str(&format!("{} {}", p.x, flip - p.y));
    }
    d.push_str(" Z");
    d
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Writes one sheet of plates: each part's `face` contour in red, its label and edge notes in
/// blue, the stock in grey.
pub fn write_cut_svg(out: &mut dyn Write, sheet: &CutSheet, face: SvgFace) -> std::io::Result<()> {
    let parts: Vec<SvgPart> = sheet
        .parts
        .iter()
        .map(|part| {
            let cut = match (face, &part.bottom) {
                (SvgFace::Outer, _) | (_, None) => part.top.clone(),
                (SvgFace::Inner, Some(bottom)) => bottom.clone(),
                (SvgFace::Footprint, Some(bottom)) => footprint(&part.top, bottom),
            };
            let label = label_placement(part);
            let mut texts = vec![(part.label.clone(), label)];
            let notes = edge_placements(part, label.height, |e| e.text("°"));
            texts.extend(part.edges.iter().map(|e| e.text("°")).zip(notes));
            SvgPart { cut, texts }
        })
        .collect();
    write_svg(out, &sheet.name, sheet.stock.as_ref(), &parts)
}

/// Writes one bin of `plateshell nest`: each part's polygon in red with its label in blue.
pub fn write_sheet_svg(out: &mut dyn Write, sheet: &SheetDrawing) -> std::io::Result<()> {
    let (lo, hi) = drawn_bounds(&sheet.stock.outline);
    let height = INSTANCE_LABEL_OF_DIAGONAL * (hi - lo).length();
    let parts: Vec<SvgPart> = sheet
        .parts
        .iter()
        .map(|p| {
            let place = TextPlacement {
                at: vertex_centroid(&p.polygon),
                height,
                angle_deg: 0.0,
            };
            SvgPart {
                cut: p.polygon.clone(),
                texts: vec![(p.label.clone(), place)],
            }
        })
        .collect();
    write_svg(out, &sheet.name, Some(&sheet.stock), &parts)
}

/// The bounds of what is drawn; the unit square when nothing is.
fn drawn_bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    bounds(points.iter().copied()).unwrap_or((DVec2::ZERO, DVec2::ONE))
}

/// The drawing spans the stock, or the parts when there is none.
fn write_svg(
    out: &mut dyn Write,
    name: &str,
    stock: Option<&Stock>,
    parts: &[SvgPart],
) -> std::io::Result<()> {
    let (lo, hi) = match stock {
        Some(stock) => drawn_bounds(&stock.outline),
        None => drawn_bounds(
            &parts
                .iter()
                .flat_map(|p| p.cut.iter().copied())
                .collect::<Vec<_>>(),
        ),
    };
    let size = hi - lo;
    // Flip about y = (lo.y + hi.y) / 2 so that the sheet's y axis points up.
    let flip = lo.y + hi.y;
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="{x} {y} {w} {h}">"#,
        w = size.x,
        h = size.y,
        x = lo.x,
        y = lo.y,
    )?;
    writeln!(out, "<title>{}</title>", escape(name))?;
    if let Some(stock) = stock {
        writeln!(
            out,
            r#"<g id="stock" fill="none" stroke="{REFERENCE_COLOUR}" stroke-width="{HAIRLINE_MM}">"#
        )?;
        let d: Vec<String> = std::iter::once(&stock.outline)
            .chain(&stock.holes)
            .map(|p| path(p, flip))
            .collect();
        writeln!(out, r#"<path d="{}" fill-rule="evenodd"/>"#, d.join(" "))?;
        if let Some(u) = &stock.usable {
            writeln!(
                out,
                r#"<path d="{}" stroke-dasharray="5 5"/>"#,
                path(u, flip)
            )?;
        }
        writeln!(out, "</g>")?;
    }
    writeln!(
        out,
        r#"<g id="cut" fill="none" stroke="{CUT_COLOUR}" stroke-width="{HAIRLINE_MM}">"#
    )?;
    for part in parts {
        writeln!(out, r#"<path d="{}"/>"#, path(&part.cut, flip))?;
    }
    writeln!(out, "</g>")?;
    writeln!(
        out,
        r#"<g id="engrave" fill="{ENGRAVE_COLOUR}" stroke="none" font-family="sans-serif" text-anchor="middle" dominant-baseline="central">"#
    )?;
    for part in parts {
        for (text, place) in &part.texts {
            let (x, y) = (place.at.x, flip - place.at.y);
            let rotate = if place.angle_deg != 0.0 {
                // The flip turns counter-clockwise angles clockwise.
                format!(r#" transform="rotate({} {x} {y})""#, -place.angle_deg)
            } else {
                String::new()
            };
            writeln!(
                out,
                r#"<text x="{x}" y="{y}" font-size="{}"{rotate}>{}</text>"#,
                place.height * EM_OF_CAP_HEIGHT,
                escape(text)
            )?;
        }
    }
    writeln!(out, "</g>")?;
    writeln!(out, "</svg>")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::dxf::{CutPart, EdgeNote};
    use crate::nest::DrawnPart;

    fn sq(x: f64) -> Vec<DVec2> {
        vec![
            DVec2::new(x, 0.0),
            DVec2::new(x + 1.0, 0.0),
            DVec2::new(x + 1.0, 1.0),
            DVec2::new(x, 1.0),
        ]
    }

    fn stock() -> Stock {
        Stock {
            outline: crate::geom::rectangle(DVec2::ZERO, DVec2::new(10.0, 5.0)),
            holes: vec![],
            usable: None,
        }
    }

    #[test]
    fn bins_have_one_red_closed_path_per_part_and_a_grey_stock() {
        let sheet = SheetDrawing {
            name: "A & B".into(),
            stock: stock(),
            parts: ["P0", "P1"]
                .iter()
                .zip([1.0, 3.0])
                .map(|(l, x)| DrawnPart {
                    label: (*l).into(),
                    polygon: sq(x),
                    inner: None,
                })
                .collect(),
        };
        let mut buf = Vec::new();
        write_sheet_svg(&mut buf, &sheet).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let cut = text.split(r#"<g id="cut""#).nth(1).unwrap();
        let cut = cut.split("</g>").next().unwrap();
        assert_eq!(cut.matches("<path").count(), 2);
        assert_eq!(text.matches("<path").count(), 3);
        assert_eq!(text.matches(" Z\"").count(), 3, "every path closed");
        assert!(text.contains(r#"width="10mm" height="5mm" viewBox="0 0 10 5""#));
        assert!(text.contains("A &amp; B"));
        // y flipped: the part's bottom edge (y = 0) is drawn at the sheet's top (y = 5).
        assert!(text.contains("M1 5 L2 5"));
        let stock = text.split(r#"<g id="stock""#).nth(1).unwrap();
        assert!(stock.starts_with(&format!(r#" fill="none" stroke="{REFERENCE_COLOUR}""#)));
    }

    #[test]
    fn the_chosen_face_is_the_red_cut() {
        let top = vec![
            DVec2::new(1.0, 1.0),
            DVec2::new(4.0, 1.0),
            DVec2::new(4.0, 4.0),
            DVec2::new(1.0, 4.0),
        ];
        let bottom: Vec<DVec2> = top.iter().map(|&p| p + DVec2::new(0.5, 0.0)).collect();
        let sheet = CutSheet {
            name: "S".into(),
            stock: Some(stock()),
            parts: vec![CutPart {
                label: "P-0001".into(),
                top: top.clone(),
                bottom: Some(bottom.clone()),
                edges: vec![EdgeNote {
                    from: top[0],
                    to: top[1],
                    bevel_deg: -1.0,
                    neighbour: None,
                }],
            }],
        };
        let svg = |face| {
            let mut buf = Vec::new();
            write_cut_svg(&mut buf, &sheet, face).unwrap();
            String::from_utf8(buf).unwrap()
        };
        assert!(svg(SvgFace::Outer).contains(r#"<path d="M1 4 L4 4 L4 1 L1 1 Z"/>"#));
        assert!(svg(SvgFace::Inner).contains(r#"<path d="M1.5 4 L4.5 4 L4.5 1 L1.5 1 Z"/>"#));
        assert!(svg(SvgFace::Footprint).contains("4.5"));
        let outer = svg(SvgFace::Outer);
        assert!(outer.contains(">P-0001</text>"));
        assert!(outer.contains(">-1.0° boundary</text>"));
    }
}
