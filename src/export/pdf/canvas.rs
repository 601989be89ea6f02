//! A page as a PDF content stream, drawn in millimetres from the page's bottom-left corner:
//! polygons, lines, text in the builtin Helvetica (with an approximate width table so labels
//! can be centred), and the fit-to-box scales with their standard ratios.
//!
//! The operators are written straight into the stream's bytes, one per line, with every number
//! an `f32` in its shortest round-trip decimal form (what lopdf writes for a real).

use glam::DVec2;

/// An RGB colour, components 0–1.
pub type Rgb3 = [f32; 3];

/// Black.
pub const BLACK: Rgb3 = [0.0, 0.0, 0.0];
/// Mid grey for secondary lines.
pub const GREY: Rgb3 = [0.45, 0.45, 0.45];
/// Panel fill facing the viewer.
pub const FRONT_FILL: Rgb3 = [0.93, 0.86, 0.72];
/// Panel fill facing away (seen from behind).
pub const BACK_FILL: Rgb3 = [0.78, 0.74, 0.68];
/// The highlighted panel of a locator view.
pub const HIGHLIGHT: Rgb3 = [0.84, 0.15, 0.16];

/// Points per millimetre (72 pt per inch).
const PT_PER_MM: f64 = 72.0 / 25.4;
/// Points per millimetre in `f32`, for text positions and the page size.
pub const PT_PER_MM_F32: f32 = 2.834_646;

/// The resource name of Helvetica in the page resources.
pub const FONT_REGULAR: &str = "F1";
/// The resource name of Helvetica-Bold.
pub const FONT_BOLD: &str = "F2";

/// Helvetica advance widths in 1/1000 em for the characters the drawings use (AFM metrics,
/// grouped); anything else counts as a digit's width. Only used to centre and fit text.
fn char_width(c: char) -> f64 {
    match c {
        '0'..='9' | '+' | '$' | '_' => 556.0,
        ' ' | '.' | ',' | ':' | ';' | 'i' | 'j' | 'l' | '/' | '!' | 'I' | 'f' | 't' => 278.0,
        '-' | '(' | ')' | 'r' => 333.0,
        '°' => 400.0,
        '%' | 'M' => 889.0,
        'm' | 'W' => 833.0,
        'w' => 722.0,
        'A'..='Z' => 690.0,
        'a'..='z' => 530.0,
        '²' | '³' => 333.0,
        _ => 556.0,
    }
}

/// Width of `text` at `size_mm` font size, mm.
pub fn text_width(text: &str, size_mm: f64) -> f64 {
    text.chars().map(char_width).sum::<f64>() / 1000.0 * size_mm
}

/// Horizontal anchor of a text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// The position is the text's left end.
    Left,
    /// The position is the text's centre.
    Centre,
    /// The position is the text's right end.
    Right,
}

/// Appends `x`: the shortest decimal that reads back as the same `f32`, never in exponent
/// form (`0`, `0.45`, `1190.5513`).
pub fn write_real(out: &mut Vec<u8>, x: f32) {
    crate::export::num::push(out, x);
}

/// Appends a line with the operands `xs` and then `operator`.
fn op(out: &mut Vec<u8>, xs: &[f32], operator: &str) {
    for &x in xs {
        write_real(out, x);
        out.push(b' ');
    }
    out.extend_from_slice(operator.as_bytes());
    out.push(b'\n');
}

/// A point in PDF points.
fn point(p: DVec2) -> [f32; 2] {
    [(p.x * PT_PER_MM) as f32, (p.y * PT_PER_MM) as f32]
}

/// Appends a path through `points` (`m`, then `l` per further point).
fn path(out: &mut Vec<u8>, points: &[DVec2]) {
    for (i, &p) in points.iter().enumerate() {
        op(out, &point(p), if i == 0 { "m" } else { "l" });
    }
}

/// The bytes of `text` in WinAnsiEncoding (the builtin fonts' encoding); a character outside
/// it becomes `?`. [`Canvas::text`] only passes characters that have one byte there.
fn win_ansi(text: &str) -> Vec<u8> {
    text.chars()
        .map(|c| match c as u32 {
            cp @ (0x20..=0x7E | 0xA0..=0xFF) => cp as u8,
            _ => b'?',
        })
        .collect()
}

/// Appends `bytes` as a PDF string: literal `(…)` when plain printable ASCII without
/// delimiters, else hexadecimal `<…>`.
fn string(out: &mut Vec<u8>, bytes: &[u8]) {
    let plain = bytes
        .iter()
        .all(|&b| (32..=126).contains(&b) && !b"()\\%".contains(&b));
    if plain {
        out.push(b'(');
        out.extend_from_slice(bytes);
        out.push(b')');
    } else {
        const HEX: &[u8; 16] = b"0123456789ABCDEF";
        out.push(b'<');
        for &b in bytes {
            out.push(HEX[usize::from(b >> 4)]);
            out.push(HEX[usize::from(b & 15)]);
        }
        out.push(b'>');
    }
}

/// One page's content stream.
#[derive(Debug, Default)]
pub struct Canvas {
    /// The stream's bytes so far, one operator per line.
    pub content: Vec<u8>,
}

/// How a shape's outline is stroked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Colour.
    pub colour: Rgb3,
    /// Line width, mm.
    pub width_mm: f64,
    /// Dash and gap lengths, mm; `None` for a solid line.
    pub dash: Option<[f64; 2]>,
}

impl Stroke {
    /// A solid line.
    pub fn solid(colour: Rgb3, width_mm: f64) -> Self {
        Stroke {
            colour,
            width_mm,
            dash: None,
        }
    }

    /// A dashed line.
    pub fn dashed(colour: Rgb3, width_mm: f64, dash: f64, gap: f64) -> Self {
        Stroke {
            colour,
            width_mm,
            dash: Some([dash, gap]),
        }
    }

    /// Appends the colour (`RG`), width (`w`) and dash (`d`) operators of this stroke.
    fn set(&self, out: &mut Vec<u8>) {
        op(out, &self.colour, "RG");
        op(out, &[(self.width_mm * PT_PER_MM) as f32], "w");
        out.push(b'[');
        if let Some([d, g]) = self.dash {
            write_real(out, (d * PT_PER_MM) as f32);
            out.push(b' ');
            write_real(out, (g * PT_PER_MM) as f32);
        }
        out.extend_from_slice(b"] 0 d\n");
    }
}

impl Canvas {
    /// A closed polygon, filled and/or stroked. Fewer than three points draw nothing.
    pub fn polygon(&mut self, points: &[DVec2], fill: Option<Rgb3>, stroke: Option<Stroke>) {
        if points.len() < 3 || (fill.is_none() && stroke.is_none()) {
            return;
        }
        let out = &mut self.content;
        if let Some(f) = fill {
            op(out, &f, "rg");
        }
        if let Some(s) = &stroke {
            s.set(out);
        }
        path(out, points);
        out.extend_from_slice(b"h\n");
        out.extend_from_slice(match (fill.is_some(), stroke.is_some()) {
            (true, true) => b"b\n",
            (true, false) => b"f\n",
            _ => b"S\n",
        });
    }

    /// An open polyline.
    pub fn polyline(&mut self, points: &[DVec2], stroke: Stroke) {
        if points.len() < 2 {
            return;
        }
        stroke.set(&mut self.content);
        path(&mut self.content, points);
        self.content.extend_from_slice(b"S\n");
    }

    /// An axis-aligned rectangle outline from its lower-left corner.
    pub fn rect(&mut self, at: DVec2, size: DVec2, fill: Option<Rgb3>, stroke: Option<Stroke>) {
        let pts = [
            at,
            at + DVec2::new(size.x, 0.0),
            at + size,
            at + DVec2::new(0.0, size.y),
        ];
        self.polygon(&pts, fill, stroke);
    }

    /// Places the form XObject `name` (see [`stroke_form`]) with its origin at `at`.
    pub fn place(&mut self, name: &str, at: DVec2) {
        let [x, y] = point(at);
        let out = &mut self.content;
        out.extend_from_slice(b"q\n");
        op(out, &[1.0, 0.0, 0.0, 1.0, x, y], "cm");
        out.push(b'/');
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(b" Do\nQ\n");
    }

    /// Text in Helvetica (`bold` for Helvetica-Bold) with its baseline at `at.y`. Characters
    /// Helvetica cannot show become `?`.
    pub fn text(&mut self, at: DVec2, size_mm: f64, text: &str, align: Align, bold: bool) {
        if text.is_empty() {
            return;
        }
        let shown: String = text
            .chars()
            .map(|c| if crate::job::pdf_printable(c) { c } else { '?' })
            .collect();
        let w = text_width(&shown, size_mm);
        let x = match align {
            Align::Left => at.x,
            Align::Centre => at.x - w / 2.0,
            Align::Right => at.x - w,
        };
        let font = if bold { FONT_BOLD } else { FONT_REGULAR };
        let out = &mut self.content;
        op(out, &BLACK, "rg");
        out.extend_from_slice(b"BT\n/");
        out.extend_from_slice(font.as_bytes());
        out.push(b' ');
        op(out, &[(size_mm * PT_PER_MM) as f32], "Tf");
        op(
            out,
            &[x as f32 * PT_PER_MM_F32, at.y as f32 * PT_PER_MM_F32],
            "Td",
        );
        string(out, &win_ansi(&shown));
        out.extend_from_slice(b" Tj\nET\n");
    }
}

/// A form XObject: a content stream drawn once in the document and placed many times.
#[derive(Debug, Clone, PartialEq)]
pub struct Form {
    /// The bounding box, points: lower-left x, y, upper-right x, y.
    pub bbox: [f32; 4],
    /// The content stream.
    pub content: Vec<u8>,
}

/// A form XObject stroking open `paths` (mm from the form's origin, within `size`) as one
/// path: drawn once in the document and placed many times with [`Canvas::place`].
pub fn stroke_form(paths: &[Vec<DVec2>], stroke: Stroke, size: DVec2) -> Form {
    let mut out = Vec::new();
    // A form inherits the graphics state where it is placed: set the dash, not only the
    // colour and width; round caps and joins.
    stroke.set(&mut out);
    out.extend_from_slice(b"1 J\n1 j\n");
    for p in paths.iter().filter(|p| p.len() >= 2) {
        path(&mut out, p);
    }
    out.extend_from_slice(b"S\n");
    let pad = stroke.width_mm;
    let bbox = [-pad, -pad, size.x + pad, size.y + pad].map(|x| (x * PT_PER_MM) as f32);
    Form { bbox, content: out }
}

/// Standard drawing scales 1:n, largest drawing first.
const STANDARD_SCALES: [f64; 19] = [
    1.0, 2.0, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0, 200.0, 250.0, 500.0, 1000.0, 2000.0, 2500.0,
    5000.0, 10000.0, 20000.0, 50000.0, 100000.0,
];

/// The largest standard scale 1:n at which a drawing of `extent` (mm, real size) fits `room`
/// (mm on paper); returns n. Beyond the table the exact ratio, rounded up.
pub fn fit_scale(extent: DVec2, room: DVec2) -> f64 {
    let need = (extent.x / room.x.max(1e-6)).max(extent.y / room.y.max(1e-6));
    STANDARD_SCALES
        .iter()
        .copied()
        .find(|&n| n >= need)
        .unwrap_or_else(|| need.ceil().max(1.0))
}

/// `1:n` as printed.
pub fn scale_text(n: f64) -> String {
    format!("1:{}", n.round() as u64)
}

/// Bounding box (min, max) of points; `None` when empty.
pub fn bounds(points: impl IntoIterator<Item = DVec2>) -> Option<(DVec2, DVec2)> {
    points.into_iter().fold(None, |acc, p| match acc {
        None => Some((p, p)),
        Some((lo, hi)) => Some((lo.min(p), hi.max(p))),
    })
}

/// Maps real coordinates (mm) into a page box at scale 1:n, centred.
#[derive(Debug, Clone, Copy)]
pub struct Fit {
    /// Paper mm per real mm (1/n).
    pub k: f64,
    /// Page position of the real origin.
    pub offset: DVec2,
}

impl Fit {
    /// Centres the real box (lo, hi) in the page box at `at` of `size`, at scale 1:n.
    pub fn centred(lo: DVec2, hi: DVec2, at: DVec2, size: DVec2, n: f64) -> Self {
        let k = 1.0 / n;
        let mid_real = (lo + hi) * 0.5;
        let mid_page = at + size * 0.5;
        Fit {
            k,
            offset: mid_page - mid_real * k,
        }
    }

    /// Centres the real box in the page box at the largest exact (not standard) scale.
    pub fn exact(lo: DVec2, hi: DVec2, at: DVec2, size: DVec2) -> Self {
        let e = (hi - lo).max(DVec2::splat(1e-9));
        let n = (e.x / size.x).max(e.y / size.y);
        Fit::centred(lo, hi, at, size, n.max(1e-12))
    }

    /// A real point on the page.
    pub fn map(&self, p: DVec2) -> DVec2 {
        self.offset + p * self.k
    }

    /// Real points on the page.
    pub fn map_all(&self, ps: &[DVec2]) -> Vec<DVec2> {
        ps.iter().map(|&p| self.map(p)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_scale_is_the_largest_that_fits() {
        // 10 m across into 380 mm: 1:26.3 needed, so 1:50 (1:25 would be 400 mm).
        assert_eq!(
            fit_scale(DVec2::new(10_000.0, 100.0), DVec2::new(380.0, 200.0)),
            50.0
        );
        assert_eq!(
            fit_scale(DVec2::new(100.0, 100.0), DVec2::new(200.0, 200.0)),
            1.0
        );
        assert_eq!(scale_text(50.0), "1:50");
    }

    #[test]
    fn centred_text_is_centred() {
        let w = text_width("P-0001", 10.0);
        // P (690) - (333) 0001 (4 × 556) = 3247 / 1000 em.
        assert!((w - 32.47).abs() < 1e-9, "{w}");
    }
}
