//! The flat ornament as SVG (`ornament.svg`, the paper's Fig. 10, left): the uv domain, each
//! seed's Voronoi cell filled by the symmetry copy it came from, the seeds as dots labelled with
//! their ids (what `[[ornament.adjust]]` refers to) and their panels' labels (what the
//! diagnostics name), unbuildable panels in red, the region's border, and what the repair
//! changed: each moved seed's path from its ornament position, each removed seed's position.
//!
//! The drawing is 200 mm wide; u runs right and v up, both at the same scale. Numbers have
//! fixed decimals and elements come in seed order, so the same job gives the same bytes.

use super::num::{fixed, push_fixed};
use crate::ornament::FlatOrnament;
use glam::DVec2;
use std::io::{self, Write};

/// Drawing width, mm.
pub const ORNAMENT_SVG_WIDTH_MM: f64 = 200.0;

/// Fill colours by symmetry copy (cycled); added seeds are grey.
const PALETTE: [&str; 12] = [
    "#8dd3c7", "#ffffb3", "#bebada", "#fb8072", "#80b1d3", "#fdb462", "#b3de69", "#fccde5",
    "#bc80bd", "#ccebc5", "#ffed6f", "#a6cee3",
];
const ADDED: &str = "#d9d9d9";

/// Decimals of every number in the drawing (mm): a micron, far below what a screen or printer
/// shows.
const DECIMALS: usize = 3;

/// A number with [`DECIMALS`] decimals, never "-0.000".
fn num(x: f64) -> String {
    fixed(x, DECIMALS)
}

/// The panel a seed became, as the ornament shows it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SeedPanel {
    /// The panel's label, `P-0001` ….
    pub label: String,
    /// The gate rejects the panel: its seed is the one to move.
    pub rejected: bool,
}

/// Writes `flat` as a standalone SVG document; `panels[seed id]` is the panel the seed became
/// (none for a seed that became no panel, or past the end).
pub fn write_ornament_svg(
    w: &mut impl Write,
    flat: &FlatOrnament,
    panels: &[Option<SeedPanel>],
) -> io::Result<()> {
    let d = flat.domain;
    let (du, dv) = (d.width(), d.height());
    let s = if du > 0.0 {
        ORNAMENT_SVG_WIDTH_MM / du
    } else {
        1.0
    };
    let (wmm, hmm) = (du * s, dv * s);
    // `x,y x,y …` in drawing coordinates.
    let points = |ps: &[DVec2]| {
        let mut out = Vec::with_capacity(ps.len() * 20);
        for (i, p) in ps.iter().enumerate() {
            if i > 0 {
                out.push(b' ');
            }
            push_fixed(&mut out, (p.x - d.u[0]) * s, DECIMALS);
            out.push(b',');
            push_fixed(&mut out, (d.v[1] - p.y) * s, DECIMALS);
        }
        // Digits, signs, points, commas and spaces only.
        String::from_utf8(out).unwrap_or_default()
    };
    // Dot and label size from the mean seed spacing in the drawing.
    let n = flat.seeds.len().max(1) as f64;
    let h = (wmm * hmm / n).sqrt();
    let (r, font, stroke) = (0.06 * h, 0.22 * h, (0.02 * h).min(0.3));
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
    writeln!(
        w,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}mm" height="{}mm" viewBox="0 0 {} {}">"#,
        num(wmm),
        num(hmm),
        num(wmm),
        num(hmm)
    )?;
    writeln!(
        w,
        "<title>plateshell flat ornament: {} seeds, uv u = [{}, {}], v = [{}, {}]</title>",
        flat.seeds.len(),
        num(d.u[0]),
        num(d.u[1]),
        num(d.v[0]),
        num(d.v[1])
    )?;
    writeln!(
        w,
        r##"<g id="cells" stroke="#333333" stroke-width="{}" stroke-linejoin="round">"##,
        num(stroke)
    )?;
    for c in &flat.cells {
        if c.polygon.len() < 3 {
            continue;
        }
        let fill = if c.copy >= flat.copies {
            ADDED
        } else {
            PALETTE[c.copy % PALETTE.len()]
        };
        writeln!(
            w,
            r#"<polygon id="cell-{}" data-copy="{}" fill="{}" points="{}"/>"#,
            c.seed,
            c.copy,
            fill,
            points(&c.polygon)
        )?;
    }
    writeln!(w, "</g>")?;
    if let Some(border) = &flat.region {
        writeln!(
            w,
            r##"<polygon id="region" fill="none" stroke="#d62728" stroke-width="{}" stroke-dasharray="{} {}" points="{}"/>"##,
            num(2.0 * stroke),
            num(4.0 * stroke),
            num(2.0 * stroke),
            points(border)
        )?;
    }
    writeln!(
        w,
        r##"<rect id="domain" x="0.000" y="0.000" width="{}" height="{}" fill="none" stroke="#000000" stroke-width="{}"/>"##,
        num(wmm),
        num(hmm),
        num(2.0 * stroke)
    )?;
    writeln!(
        w,
        r##"<g id="seeds" fill="#000000" font-family="sans-serif" font-size="{}">"##,
        num(font)
    )?;
    for sd in &flat.seeds {
        let (x, y) = ((sd.uv.x - d.u[0]) * s, (d.v[1] - sd.uv.y) * s);
        let (label, fill) = match panels.get(sd.id).and_then(Option::as_ref) {
            Some(p) if p.rejected => (format!(" {}", p.label), r##" fill="#d62728""##),
            Some(p) => (format!(" {}", p.label), ""),
            None => (String::new(), ""),
        };
        writeln!(
            w,
            r#"<circle cx="{}" cy="{}" r="{}"{fill}/><text x="{}" y="{}"{fill}>{}{label}</text>"#,
            num(x),
            num(y),
            num(r),
            num(x + 1.5 * r),
            num(y - 1.5 * r),
            sd.id
        )?;
    }
    writeln!(w, "</g>")?;
    write_moves(w, flat, &points, r, stroke)?;
    writeln!(w, "</svg>")
}

/// Colour of the repair's marks: a seed's move from its ornament position (hollow dot) to where
/// it is used, and a removed seed (hollow dot with a cross).
const MOVE_COLOUR: &str = "#1f77b4";

fn write_moves(
    w: &mut impl Write,
    flat: &FlatOrnament,
    points: &dyn Fn(&[DVec2]) -> String,
    r: f64,
    stroke: f64,
) -> io::Result<()> {
    if flat.moves.is_empty() && flat.removed.is_empty() {
        return Ok(());
    }
    writeln!(
        w,
        r#"<g id="repair" fill="none" stroke="{MOVE_COLOUR}" stroke-width="{}">"#,
        num(2.0 * stroke)
    )?;
    for (from, to) in &flat.moves {
        let line = points(&[*from, *to]);
        let at = points(&[*from]);
        let (x, y) = at.split_once(',').unwrap_or(("0", "0"));
        writeln!(
            w,
            r#"<polyline class="move" points="{line}"/><circle cx="{x}" cy="{y}" r="{}"/>"#,
            num(r)
        )?;
    }
    for at in &flat.removed {
        let at = points(&[*at]);
        let (x, y) = at.split_once(',').unwrap_or(("0", "0"));
        writeln!(
            w,
            r#"<circle class="removed" cx="{x}" cy="{y}" r="{}"/>"#,
            num(2.0 * r)
        )?;
    }
    writeln!(w, "</g>")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ornament::{
        flat_ornament, generate, Adjust, CellSize, Lattice, Pattern, Region, ResolvedOrnament,
        SeedSource, WallpaperGroup,
    };
    use crate::surface::{Paraboloid, UvDomain};
    use glam::DVec3;

    #[test]
    fn same_job_gives_the_same_svg_bytes() {
        let cells = [7, 5];
        let dom = UvDomain {
            u: [-3.0, 4.0],
            v: [1.0, 6.0],
        };
        let mut o = ResolvedOrnament {
            source: SeedSource::Lattice(Pattern {
                lattice: Lattice::Hex,
                size: CellSize::Cells(cells),
                // A motif point on no mirror, glide or rotation centre.
                motif: vec![DVec2::new(0.137, 0.291)],
                symmetry: WallpaperGroup::P6,
            }),
            ..ResolvedOrnament::default()
        };
        o.jitter = 0.05;
        o.region = Some(Region::Ellipse {
            center: DVec2::new(0.5, 3.5),
            radii: DVec2::new(3.0, 2.0),
        });
        o.adjust = vec![Adjust::Add {
            uv: DVec2::new(0.5, 3.5),
        }];
        // z = 0: uv distances are surface distances.
        let plane = Paraboloid {
            kx: 0.0,
            ky: 0.0,
            center: DVec3::ZERO,
        };
        let svg = || {
            let set = generate(&o, &plane, &dom).unwrap();
            let mut out = Vec::new();
            // The first seed became P-0001, rejected; the others no panel.
            let mut panels = vec![None; set.seeds[0].id + 1];
            panels[set.seeds[0].id] = Some(SeedPanel {
                label: "P-0001".into(),
                rejected: true,
            });
            write_ornament_svg(&mut out, &flat_ornament(&o, &set), &panels).unwrap();
            let ids = (set.seeds[0].id, set.seeds[1].id);
            (set.seeds.len(), ids, String::from_utf8(out).unwrap())
        };
        let (n, (first, second), a) = svg();
        let (_, _, b) = svg();
        assert_eq!(a, b);
        assert_eq!(a.matches("<polygon id=\"cell-").count(), n);
        assert_eq!(a.matches("<circle").count(), n);
        assert!(a.contains("id=\"region\"") && a.contains("#d9d9d9"));
        // The first seed carries its panel's label, in red as the panel is rejected; the next its
        // id alone.
        assert!(
            a.contains(&format!(" fill=\"#d62728\">{first} P-0001</text>")),
            "{a}"
        );
        assert!(a.contains(&format!(">{second}</text>")));
        assert!(!a.contains("NaN") && !a.contains("-0.000"));
    }
}
