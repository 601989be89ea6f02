//! One SVG per used sheet (`sheet-001.svg` …) for laser cutters and for looking at a layout:
//! red hairline = cut (footprint), blue = the other face and labels, grey = stock and margin.
//! Sheet y points up, as in the model; the SVG is flipped so it reads the same.

use crate::nest::SheetDrawing;
use glam::DVec2;
use std::io::Write;

/// Stroke width of a hairline, mm: lasers cut any stroke under ~0.1 mm as a vector line.
const HAIRLINE_MM: f64 = 0.01;

fn path(poly: &[DVec2], height: f64) -> String {
    let mut d = String::new();
    for (i, p) in poly.iter().enumerate() {
        d.push_str(if i == 0 { "M" } else { " L" });
        d.push_str(&format!("{} {}", p.x, height - p.y));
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

/// Writes one sheet's drawing as SVG in mm.
pub fn write_sheet_svg(out: &mut dyn Write, sheet: &SheetDrawing) -> std::io::Result<()> {
    let (lo, hi) = sheet.outline.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let (lo, hi) = if lo.x <= hi.x {
        (lo, hi)
    } else {
        (DVec2::ZERO, DVec2::ONE)
    };
    let size = hi - lo;
    // Flip about y = lo.y + hi.y so that the sheet's y axis points up.
    let h = lo.y + hi.y;
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{hh}mm" viewBox="{x} {y} {w} {hh}">"#,
        w = size.x,
        hh = size.y,
        x = lo.x,
        y = lo.y,
    )?;
    writeln!(out, "<title>{}</title>", escape(&sheet.name))?;
    let mut stock = path(&sheet.outline, h);
    for hole in &sheet.holes {
        stock.push(' ');
        stock.push_str(&path(hole, h));
    }
    writeln!(
        out,
        r##"<path d="{stock}" fill="none" stroke="#808080" stroke-width="{HAIRLINE_MM}" fill-rule="evenodd"/>"##
    )?;
    if let Some(u) = &sheet.usable {
        writeln!(
            out,
            r##"<path d="{}" fill="none" stroke="#c0c0c0" stroke-width="{HAIRLINE_MM}" stroke-dasharray="5 5"/>"##,
            path(u, h)
        )?;
    }
    let diag = size.length();
    let font = (0.01 * diag).max(1.0);
    for part in &sheet.parts {
        writeln!(
            out,
            r##"<path d="{}" fill="none" stroke="#ff0000" stroke-width="{HAIRLINE_MM}"/>"##,
            path(&part.polygon, h)
        )?;
        if let Some(inner) = &part.inner {
            writeln!(
                out,
                r##"<path d="{}" fill="none" stroke="#0000ff" stroke-width="{HAIRLINE_MM}"/>"##,
                path(inner, h)
            )?;
        }
        let n = part.polygon.len().max(1) as f64;
        let c = part.polygon.iter().copied().sum::<DVec2>() / n;
        writeln!(
            out,
            r##"<text x="{}" y="{}" font-size="{font}" text-anchor="middle" dominant-baseline="middle" fill="#0000ff">{}</text>"##,
            c.x,
            h - c.y,
            escape(&part.label)
        )?;
    }
    writeln!(out, "</svg>")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nest::DrawnPart;

    #[test]
    fn svg_has_one_cut_path_per_part() {
        let sq = |x: f64| {
            vec![
                DVec2::new(x, 0.0),
                DVec2::new(x + 1.0, 0.0),
                DVec2::new(x + 1.0, 1.0),
                DVec2::new(x, 1.0),
            ]
        };
        let sheet = SheetDrawing {
            name: "A & B".into(),
            outline: vec![
                DVec2::ZERO,
                DVec2::new(10.0, 0.0),
                DVec2::new(10.0, 5.0),
                DVec2::new(0.0, 5.0),
            ],
            holes: vec![],
            usable: None,
            parts: vec![
                DrawnPart {
                    label: "P0".into(),
                    polygon: sq(1.0),
                    inner: None,
                },
                DrawnPart {
                    label: "P1".into(),
                    polygon: sq(3.0),
                    inner: None,
                },
            ],
        };
        let mut buf = Vec::new();
        write_sheet_svg(&mut buf, &sheet).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert_eq!(text.matches("#ff0000").count(), 2);
        assert!(text.contains("A &amp; B"));
        // y flipped: the part's bottom edge (y = 0) is drawn at the sheet's top (y = 5).
        assert!(text.contains("M1 5 L2 5"));
    }
}
