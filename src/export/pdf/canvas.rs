//! A page as a PDF content stream, drawn in millimetres from the page's bottom-left corner:
//! polygons, lines, text in the builtin Helvetica (with an approximate width table so labels
//! can be centred), and the fit-to-box scales with their standard ratios.
//!
//! The operators are written straight into the stream's bytes, one per line. A colour, line
//! width, dash or font is set only when it differs from the one in force, and every number is
//! written to [`DECIMALS`] places with trailing zeros dropped.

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
pub const PT_PER_MM: f64 = 72.0 / 25.4;

/// Decimal places of every number in the content streams. 0.001 pt is 0.35 µm on paper, a
/// hundredth of a 600 dpi printer dot and invisible even at a viewer's 6400 % zoom; the PDF
/// reference (Annex C) counts on about five fraction digits of a real, so three are read
/// exactly by every viewer.
pub const DECIMALS: u32 = 3;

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

/// Appends `x` rounded to [`DECIMALS`] places, trailing zeros and a zero's sign dropped, never
/// in exponent form (`0`, `0.45`, `-3.2`, `1190.551`). Beyond ±9·10¹⁵ the value saturates
/// (nothing on a page is that far out) and a NaN writes `0`.
pub fn write_real(out: &mut Vec<u8>, x: f64) {
    write_units(out, units(x));
}

/// `x` in units of the last decimal place, rounded; `as` saturates at the i64 range and turns
/// NaN into 0.
fn units(x: f64) -> i64 {
    (x * 10f64.powi(DECIMALS as i32)).round() as i64
}

/// Appends `units` of the last decimal place as [`write_real`] writes the number.
fn write_units(out: &mut Vec<u8>, units: i64) {
    let scale = 10u64.pow(DECIMALS);
    if units < 0 {
        out.push(b'-');
    }
    let units = units.unsigned_abs();
    out.extend_from_slice(itoa::Buffer::new().format(units / scale).as_bytes());
    let mut fraction = units % scale;
    if fraction == 0 {
        return;
    }
    out.push(b'.');
    let mut place = scale / 10;
    while fraction > 0 {
        out.push(b'0' + (fraction / place) as u8);
        fraction %= place;
        place /= 10;
    }
}

/// Appends a line with the operands `xs` and then `operator`.
fn op(out: &mut Vec<u8>, xs: &[f64], operator: &str) {
    for &x in xs {
        write_real(out, x);
        out.push(b' ');
    }
    out.extend_from_slice(operator.as_bytes());
    out.push(b'\n');
}

/// The operands of a colour.
fn rgb(c: Rgb3) -> [f64; 3] {
    c.map(f64::from)
}

/// A point in PDF points.
fn point(p: DVec2) -> [f64; 2] {
    [p.x * PT_PER_MM, p.y * PT_PER_MM]
}

/// Appends a path through `points` (`m`, then `l` per further point).
fn path(out: &mut Vec<u8>, points: &[DVec2]) {
    for (i, &p) in points.iter().enumerate() {
        op(out, &point(p), if i == 0 { "m" } else { "l" });
    }
}

/// The byte of `c` in WinAnsiEncoding (the builtin fonts' encoding, [`super::win_ansi`]);
/// a character Helvetica cannot show is `?`.
fn win_ansi_byte(c: char) -> u8 {
    super::win_ansi(c).unwrap_or(b'?')
}

/// Appends `text` in WinAnsiEncoding as a literal PDF string: `(`, `)` and `\` escaped with a
/// backslash, bytes outside printable ASCII as three-digit octal escapes (`°` is `\260`).
fn string(out: &mut Vec<u8>, text: &str) {
    out.push(b'(');
    for b in text.chars().map(win_ansi_byte) {
        match b {
            b'(' | b')' | b'\\' => out.extend_from_slice(&[b'\\', b]),
            32..=126 => out.push(b),
            _ => out.extend_from_slice(&[
                b'\\',
                b'0' + (b >> 6),
                b'0' + ((b >> 3) & 7),
                b'0' + (b & 7),
            ]),
        }
    }
    out.push(b')');
}

/// One page's content stream.
#[derive(Debug, Default)]
pub struct Canvas {
    /// The stream's bytes so far, one operator per line.
    content: Vec<u8>,
    /// What the stream has set so far.
    state: State,
    /// Inside a text object (`BT`): where the current line starts, in units of the last
    /// decimal place of points. Consecutive texts share one text object, each placed relative
    /// to the one before.
    line_start: Option<[i64; 2]>,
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
}

/// The part of the graphics state a content stream sets: each entry is what the stream last
/// set, `None` before it first sets it (so the first use is always written, whatever the
/// reader's default). [`Canvas::place`] brackets its form with `q … Q`, which restores the
/// state, so the entries stay true across a placed form.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct State {
    /// The fill colour (`rg`).
    fill: Option<Rgb3>,
    /// The stroke colour (`RG`).
    stroke_colour: Option<Rgb3>,
    /// The line width (`w`), mm.
    width_mm: Option<f64>,
    /// The dash (`d`), mm; `Some(None)` for solid.
    dash: Option<Option<[f64; 2]>>,
    /// The font (`Tf`): bold or not, and the size in mm.
    font: Option<(bool, f64)>,
}

impl State {
    /// Sets the fill colour to `c`, writing `rg` only when it changes.
    fn fill(&mut self, out: &mut Vec<u8>, c: Rgb3) {
        if self.fill != Some(c) {
            op(out, &rgb(c), "rg");
            self.fill = Some(c);
        }
    }

    /// Sets the stroke colour (`RG`), width (`w`) and dash (`d`) of `s`, writing only the
    /// operators whose values change.
    fn stroke(&mut self, out: &mut Vec<u8>, s: &Stroke) {
        if self.stroke_colour != Some(s.colour) {
            op(out, &rgb(s.colour), "RG");
            self.stroke_colour = Some(s.colour);
        }
        if self.width_mm != Some(s.width_mm) {
            op(out, &[s.width_mm * PT_PER_MM], "w");
            self.width_mm = Some(s.width_mm);
        }
        if self.dash != Some(s.dash) {
            out.push(b'[');
            if let Some([d, g]) = s.dash {
                write_real(out, d * PT_PER_MM);
                out.push(b' ');
                write_real(out, g * PT_PER_MM);
            }
            out.extend_from_slice(b"] 0 d\n");
            self.dash = Some(s.dash);
        }
    }

    /// Sets the font (inside a text object), writing `Tf` only when it changes; text state
    /// lasts from one text object to the next.
    fn font(&mut self, out: &mut Vec<u8>, bold: bool, size_mm: f64) {
        if self.font != Some((bold, size_mm)) {
            out.push(b'/');
            out.extend_from_slice(if bold { FONT_BOLD } else { FONT_REGULAR }.as_bytes());
            out.push(b' ');
            op(out, &[size_mm * PT_PER_MM], "Tf");
            self.font = Some((bold, size_mm));
        }
    }
}

impl Canvas {
    /// The content stream's bytes.
    pub fn into_content(mut self) -> Vec<u8> {
        self.end_text();
        self.content
    }

    /// Closes the open text object, if any: paths and forms are drawn outside text objects.
    fn end_text(&mut self) {
        if self.line_start.take().is_some() {
            self.content.extend_from_slice(b"ET\n");
        }
    }

    /// A closed polygon, filled and/or stroked. Fewer than three points draw nothing.
    pub fn polygon(&mut self, points: &[DVec2], fill: Option<Rgb3>, stroke: Option<Stroke>) {
        if points.len() < 3 || (fill.is_none() && stroke.is_none()) {
            return;
        }
        self.end_text();
        let out = &mut self.content;
        if let Some(f) = fill {
            self.state.fill(out, f);
        }
        if let Some(s) = &stroke {
            self.state.stroke(out, s);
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
        self.end_text();
        self.state.stroke(&mut self.content, &stroke);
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
        self.end_text();
        let out = &mut self.content;
        out.extend_from_slice(b"q\n");
        op(out, &[1.0, 0.0, 0.0, 1.0, x, y], "cm");
        out.push(b'/');
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(b" Do\nQ\n");
    }

    /// Text in Helvetica (`bold` for Helvetica-Bold) with its baseline at `at.y`. Characters
    /// Helvetica cannot show become `?`. A text whose size rounds to 0 pt in the stream (a
    /// label fitted into a degenerate outline) draws nothing: a zero font size makes the
    /// text matrix singular.
    pub fn text(&mut self, at: DVec2, size_mm: f64, text: &str, align: Align, bold: bool) {
        self.text_in(BLACK, at, size_mm, text, align, bold);
    }

    /// [`Canvas::text`] in `colour`.
    pub fn text_in(
        &mut self,
        colour: Rgb3,
        at: DVec2,
        size_mm: f64,
        text: &str,
        align: Align,
        bold: bool,
    ) {
        if text.is_empty() || units(size_mm * PT_PER_MM) <= 0 {
            return;
        }
        // A character Helvetica cannot show is written `?`, which is as wide as the unknown
        // characters of the width table.
        let w = text_width(text, size_mm);
        let x = match align {
            Align::Left => at.x,
            Align::Centre => at.x - w / 2.0,
            Align::Right => at.x - w,
        };
        let out = &mut self.content;
        let start = point(DVec2::new(x, at.y)).map(units);
        // A text object starts with its line at the origin; `Td` moves the line start by its
        // operands.
        let from = self.line_start.unwrap_or_else(|| {
            out.extend_from_slice(b"BT\n");
            [0, 0]
        });
        self.state.fill(out, colour);
        self.state.font(out, bold, size_mm);
        write_units(out, start[0] - from[0]);
        out.push(b' ');
        write_units(out, start[1] - from[1]);
        out.extend_from_slice(b" Td\n");
        string(out, text);
        out.extend_from_slice(b" Tj\n");
        self.line_start = Some(start);
    }
}

/// A form XObject: a content stream drawn once in the document and placed many times.
#[derive(Debug, Clone, PartialEq)]
pub struct Form {
    /// The bounding box, points: lower-left x, y, upper-right x, y.
    pub bbox: [f64; 4],
    /// The content stream.
    pub content: Vec<u8>,
}

/// A form XObject stroking open `paths` (mm from the form's origin, within `size`) as one
/// path: drawn once in the document and placed many times with [`Canvas::place`].
pub fn stroke_form(paths: &[Vec<DVec2>], stroke: Stroke, size: DVec2) -> Form {
    let mut out = Vec::new();
    // A form inherits the graphics state where it is placed: set all of the stroke, the dash
    // too, from an unknown state; round caps and joins.
    State::default().stroke(&mut out, &stroke);
    out.extend_from_slice(b"1 J\n1 j\n");
    for p in paths.iter().filter(|p| p.len() >= 2) {
        path(&mut out, p);
    }
    out.extend_from_slice(b"S\n");
    let pad = stroke.width_mm;
    let bbox = [-pad, -pad, size.x + pad, size.y + pad].map(|x| x * PT_PER_MM);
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
    fn strings_escape_delimiters_and_latin_1() {
        let mut out = Vec::new();
        string(&mut out, "P-0001 +0.5° (a\\b) 100%");
        assert_eq!(out, b"(P-0001 +0.5\\260 \\(a\\\\b\\) 100%)".to_vec());
        out.clear();
        // Outside Windows-1252: shown as `?`; its typographic characters keep their codes.
        string(&mut out, "αé – … €");
        assert_eq!(out, b"(?\\351 \\226 \\205 \\200)".to_vec());
    }

    /// How often each operator occurs in `c`'s content stream.
    fn operator_counts(c: Canvas) -> std::collections::HashMap<String, usize> {
        let content = String::from_utf8(c.into_content()).expect("ascii");
        let mut counts = std::collections::HashMap::new();
        for line in content.lines() {
            let op = line.rsplit(' ').next().unwrap_or("").to_string();
            *counts.entry(op).or_insert(0) += 1;
        }
        counts
    }

    #[test]
    fn state_operators_are_written_only_when_they_change() {
        let mut c = Canvas::default();
        let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let line = Stroke::solid(BLACK, 0.35);
        c.polygon(&square, Some(FRONT_FILL), Some(line));
        c.polygon(&square, Some(FRONT_FILL), Some(line));
        // A placed form is bracketed by q … Q and leaves the state as it was.
        c.place("Rim", DVec2::ONE);
        c.polygon(
            &square,
            Some(BACK_FILL),
            Some(Stroke::dashed(BLACK, 0.35, 1.0, 1.0)),
        );
        c.text(DVec2::ONE, 3.0, "a", Align::Left, false);
        c.text(DVec2::ONE, 3.0, "b", Align::Left, false);
        c.text(DVec2::ONE, 3.0, "c", Align::Left, true);
        // Too small to have a size in the stream: not drawn.
        c.text(DVec2::ONE, 1e-5, "d", Align::Left, true);
        let n = operator_counts(c);
        let count = |op: &str| n.get(op).copied().unwrap_or(0);
        // Fill: front, back, black for the texts; one stroke colour and width; solid, dashed.
        assert_eq!(count("rg"), 3);
        assert_eq!((count("RG"), count("w"), count("d")), (1, 1, 2));
        // Regular 3 mm, then bold: the second regular text keeps the font; the three share
        // one text object.
        assert_eq!((count("Tf"), count("Tj")), (2, 3));
        assert_eq!((count("BT"), count("ET")), (1, 1));
    }

    #[test]
    fn texts_in_one_object_are_placed_where_asked() {
        let mut c = Canvas::default();
        let at = [
            DVec2::new(10.0, 20.0),
            DVec2::new(12.5, 14.25),
            DVec2::new(3.0001, 90.0),
        ];
        for p in at {
            c.text(p, 2.0, "x", Align::Left, false);
        }
        c.polyline(&[DVec2::ZERO, DVec2::ONE], Stroke::solid(BLACK, 0.1));
        c.text(at[0], 2.0, "y", Align::Left, false);
        let content = String::from_utf8(c.into_content()).expect("ascii");
        // Each `Td` moves the line start from the previous one; a new text object starts at 0.
        let mut line = [0.0, 0.0];
        let mut placed = Vec::new();
        for l in content.lines() {
            if l == "BT" {
                line = [0.0, 0.0];
            }
            if let Some(operands) = l.strip_suffix(" Td") {
                let d: Vec<f64> = operands
                    .split(' ')
                    .map(|t| t.parse().expect("a number"))
                    .collect();
                line = [line[0] + d[0], line[1] + d[1]];
                placed.push(line);
            }
        }
        assert_eq!(content.matches("BT").count(), 2, "{content}");
        assert_eq!(content.matches("ET").count(), 2, "{content}");
        assert!(content.find("ET").unwrap_or(0) < content.find(" l\n").unwrap_or(0));
        // Within half the last decimal place of where they were asked: rounding does not add
        // up along the object.
        let near = |a: f64, b: f64| (a - b).abs() <= 0.5e-3 + 1e-9;
        for (p, want) in placed.iter().zip(at.iter().chain([&at[0]])) {
            let want = point(*want);
            assert!(near(p[0], want[0]) && near(p[1], want[1]), "{p:?} {want:?}");
        }
        assert_eq!(placed.len(), 4);
    }

    #[test]
    fn reals_have_three_decimals_at_most() {
        let text = |x: f64| {
            let mut out = Vec::new();
            write_real(&mut out, x);
            String::from_utf8(out).expect("ascii")
        };
        assert_eq!(text(0.0), "0");
        assert_eq!(text(-0.0001), "0");
        assert_eq!(text(0.45), "0.45");
        assert_eq!(text(-3.2), "-3.2");
        assert_eq!(text(1190.5512), "1190.551");
        assert_eq!(text(2.0004999), "2");
        assert_eq!(text(-12.0625), "-12.063");
        assert_eq!(text(f64::NAN), "0");
    }

    #[test]
    fn centred_text_is_centred() {
        let w = text_width("P-0001", 10.0);
        // P (690) - (333) 0001 (4 × 556) = 3247 / 1000 em.
        assert!((w - 32.47).abs() < 1e-9, "{w}");
    }
}
