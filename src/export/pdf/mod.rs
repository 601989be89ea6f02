//! `assembly.pdf`: the assembly sheets a site crew builds the shell from (DESIGN §7).
//!
//! Pages, in order: the cover (project, totals, axonometric view with labels), the flat
//! ornament beside a small view of the shell, the assembly map (top view and two elevations,
//! every panel labelled in the view it faces most), the panel drawings (several per page) and,
//! when the plates were nested, one page per sheet layout. Every page carries a title block
//! from `templates/sheet.toml` overridden by the job's `[output.pdf]`.
//!
//! The document uses the builtin Helvetica (no font files). Its pages are drawn, given their
//! title blocks and compressed in parallel, each straight into its PDF objects' bytes, and
//! written in order with the cross-reference table. Output is deterministic: the info dates
//! are the Unix epoch, the producer is fixed, and the trailer `/ID` is a hash of the
//! document's own bytes.

mod canvas;
mod pages;
mod view;
mod win_ansi;

pub use win_ansi::{pdf_printable, win_ansi};

use super::{PageSize, PdfSpec};
use crate::fabricate::Plates;
use crate::nest::Layout;
use crate::ornament::FlatOrnament;
use canvas::{Align, Canvas, Form, Stroke, BLACK, FONT_BOLD, FONT_REGULAR};
use glam::DVec2;
use rayon::prelude::*;
use std::io::{self, Write};

/// The title block defaults, `templates/sheet.toml`.
pub const SHEET_TOML: &str = include_str!("../../../templates/sheet.toml");

/// Page margin all round, mm (ISO 5457 filing margins are 20/10 mm; 10 mm keeps A4 usable).
const MARGIN_MM: f64 = 10.0;
/// Height of the title block strip along the page's bottom, mm.
const TITLE_BLOCK_MM: f64 = 22.0;

/// The resolved title block.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TitleBlock {
    /// Project.
    pub project: String,
    /// Client.
    pub client: String,
    /// Drawn by.
    pub drawn_by: String,
    /// Date as printed.
    pub date: String,
    /// Revision.
    pub revision: String,
    /// Page size.
    pub page: PageSize,
}

impl TitleBlock {
    /// `templates/sheet.toml` overridden by `spec`; the project falls back to `job_name`.
    pub fn resolve(spec: &PdfSpec, job_name: &str) -> Self {
        let defaults: PdfSpec = toml::from_str(SHEET_TOML).unwrap_or_default();
        let pick = |job: &Option<String>, template: &Option<String>, fallback: &str| {
            job.clone()
                .or_else(|| template.clone())
                .filter(|s| !s.trim().is_empty())
                .unwrap_or_else(|| fallback.to_string())
        };
        TitleBlock {
            project: pick(&spec.project, &defaults.project, job_name),
            client: pick(&spec.client, &defaults.client, "-"),
            drawn_by: pick(&spec.drawn_by, &defaults.drawn_by, "plateshell"),
            date: pick(&spec.date, &defaults.date, "-"),
            revision: pick(&spec.revision, &defaults.revision, "-"),
            page: spec.page.or(defaults.page).unwrap_or_default(),
        }
    }
}

/// Everything the assembly sheets show, as plain data.
#[derive(Debug, Clone, Copy)]
pub struct AssemblyInput<'a> {
    /// The title block.
    pub title: &'a TitleBlock,
    /// The plates.
    pub plates: &'a Plates,
    /// The nesting, when the run went that far (adds the sheet pages).
    pub layout: Option<&'a Layout>,
    /// The flat ornament (adds its page).
    pub ornament: Option<&'a FlatOrnament>,
}

/// A page before its title block: the drawing, its title and its scale.
#[derive(Debug, Default)]
pub struct PageDraft {
    /// The drawing.
    pub canvas: Canvas,
    /// What the page shows, for the title block.
    pub title: String,
    /// The drawing scale, e.g. `1:50`, or a note when views differ.
    pub scale: String,
}

/// The page frame: size and the drawing area above the title block.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// Page size, mm.
    pub size: DVec2,
    /// Lower-left corner of the drawing area.
    pub at: DVec2,
    /// Size of the drawing area.
    pub room: DVec2,
}

impl Frame {
    fn new(page: PageSize) -> Self {
        let (w, h) = page.landscape_mm();
        let at = DVec2::new(MARGIN_MM, MARGIN_MM + TITLE_BLOCK_MM + 4.0);
        Frame {
            size: DVec2::new(w, h),
            at,
            room: DVec2::new(w - 2.0 * MARGIN_MM, h - at.y - MARGIN_MM),
        }
    }
}

/// The number of pages [`write_assembly_pdf`] writes for `input`.
pub fn page_count(input: &AssemblyInput) -> usize {
    pages::Plan::new(input, &Frame::new(input.title.page)).page_count()
}

/// Draws the title block of page `n` of `of`, which shows `title` at `scale`, onto `c`.
fn title_block(
    c: &mut Canvas,
    frame: &Frame,
    t: &TitleBlock,
    title: &str,
    scale: &str,
    n: usize,
    of: usize,
) {
    let line = Stroke::solid(BLACK, 0.35);
    let thin = Stroke::solid(BLACK, 0.18);
    c.rect(
        DVec2::splat(MARGIN_MM),
        frame.size - 2.0 * DVec2::splat(MARGIN_MM),
        None,
        Some(line),
    );
    let at = DVec2::splat(MARGIN_MM);
    let w = frame.size.x - 2.0 * MARGIN_MM;
    c.rect(at, DVec2::new(w, TITLE_BLOCK_MM), None, Some(line));
    let scale = format!("{scale} (mm)");
    let page = format!("{n} / {of}");
    let fields: [(&str, &str, f64); 8] = [
        ("Project", &t.project, 0.22),
        ("Drawing", title, 0.26),
        ("Client", &t.client, 0.12),
        ("Drawn by", &t.drawn_by, 0.1),
        ("Date", &t.date, 0.08),
        ("Rev.", &t.revision, 0.05),
        ("Scale", &scale, 0.1),
        ("Page", &page, 0.07),
    ];
    let mut x = at.x;
    for (i, (key, value, share)) in fields.iter().enumerate() {
        let cw = w * share;
        if i > 0 {
            c.polyline(
                &[DVec2::new(x, at.y), DVec2::new(x, at.y + TITLE_BLOCK_MM)],
                thin,
            );
        }
        c.text(
            DVec2::new(x + 2.0, at.y + TITLE_BLOCK_MM - 5.0),
            2.5,
            key,
            Align::Left,
            false,
        );
        // Long values shrink to fit their field.
        let size = (cw - 4.0) / canvas::text_width(value, 1.0).max(1e-9);
        let size = size.clamp(2.0, if i < 2 { 5.0 } else { 3.5 });
        c.text(
            DVec2::new(x + 2.0, at.y + 5.0),
            size,
            value,
            Align::Left,
            i < 2,
        );
        x += cw;
    }
}

/// Object numbers of the document's fixed objects; the forms follow, then each page's
/// object and its content stream.
const CATALOG: usize = 1;
/// The page tree.
const PAGE_TREE: usize = 2;
/// The document information.
const INFO: usize = 3;
/// The resources every page shares: the two fonts and the forms.
const RESOURCES: usize = 4;
/// Helvetica, then Helvetica-Bold.
const FONTS: usize = 5;
/// The first form XObject.
const FIRST_FORM: usize = 7;

/// Writes the assembly sheets of `input` as one PDF document.
pub fn write_assembly_pdf(w: &mut dyn Write, input: &AssemblyInput) -> io::Result<()> {
    let frame = Frame::new(input.title.page);
    let plan = pages::Plan::new(input, &frame);
    let of = plan.page_count();
    let first_page = FIRST_FORM + plan.forms.len();
    let page_object = |i: usize| first_page + 2 * i;
    let media_box = {
        let mut b = Vec::new();
        b.extend_from_slice(b"[0 0 ");
        canvas::write_real(&mut b, frame.size.x * canvas::PT_PER_MM);
        b.push(b' ');
        canvas::write_real(&mut b, frame.size.y * canvas::PT_PER_MM);
        b.push(b']');
        b
    };
    // Every page drawn, titled and compressed on its own; only the compressed bytes are kept.
    let chunks: Vec<Chunk> = (0..of)
        .into_par_iter()
        .map(|i| {
            let mut draft = plan.draw(i).unwrap_or_default();
            let (title, scale) = (std::mem::take(&mut draft.title), draft.scale.clone());
            title_block(
                &mut draft.canvas,
                &frame,
                input.title,
                &title,
                &scale,
                i + 1,
                of,
            );
            let id = page_object(i);
            let mut page = Chunk::default();
            let mut dict = format!("<</Type/Page/Parent {PAGE_TREE} 0 R/MediaBox").into_bytes();
            dict.extend_from_slice(&media_box);
            dict.extend_from_slice(
                format!("/Resources {RESOURCES} 0 R/Contents {} 0 R>>", id + 1).as_bytes(),
            );
            page.object(id, &dict);
            page.stream(id + 1, "", draft.canvas.into_content());
            page.seal();
            page
        })
        .collect();

    let mut out = PdfWriter::new(w);
    out.raw(b"%PDF-1.3\n%\xbb\xad\xc0\xde\n")?;
    let mut head = Chunk::default();
    head.object(
        CATALOG,
        format!("<</Type/Catalog/Pages {PAGE_TREE} 0 R/PageLayout/OneColumn/PageMode/UseNone>>")
            .as_bytes(),
    );
    let kids: Vec<String> = (0..of).map(|i| format!("{} 0 R", page_object(i))).collect();
    head.object(
        PAGE_TREE,
        format!("<</Type/Pages/Count {of}/Kids[{}]>>", kids.join(" ")).as_bytes(),
    );
    let text = |s: &str| {
        let hex: String = std::iter::once(0xFEFF)
            .chain(s.encode_utf16())
            .map(|u| format!("{u:04X}"))
            .collect();
        format!("<{hex}>")
    };
    let t = input.title;
    head.object(
        INFO,
        format!(
            "<</Title{}/Author{}/Subject{}/Creator{}/Producer{}\
             /CreationDate(D:19700101000000+00'00')/ModDate(D:19700101000000+00'00')\
             /Trapped/False>>",
            text(&t.project),
            text(&t.drawn_by),
            text("assembly sheets"),
            text("plateshell"),
            text("plateshell"),
        )
        .as_bytes(),
    );
    let forms: String = plan
        .forms
        .iter()
        .enumerate()
        .map(|(k, (name, _))| format!("/{name} {} 0 R", FIRST_FORM + k))
        .collect();
    head.object(
        RESOURCES,
        format!(
            "<</Font<</{FONT_REGULAR} {FONTS} 0 R/{FONT_BOLD} {} 0 R>>/XObject<<{forms}>>>>",
            FONTS + 1
        )
        .as_bytes(),
    );
    for (k, font) in ["Helvetica", "Helvetica-Bold"].iter().enumerate() {
        head.object(
            FONTS + k,
            format!("<</Type/Font/Subtype/Type1/BaseFont/{font}/Encoding/WinAnsiEncoding>>")
                .as_bytes(),
        );
    }
    for (k, (_, form)) in plan.forms.iter().enumerate() {
        head.stream(FIRST_FORM + k, &form_dict(form), form.content.clone());
    }
    head.seal();
    out.chunk(&head)?;
    for c in &chunks {
        out.chunk(c)?;
    }
    out.finish(CATALOG, INFO)
}

/// The dictionary entries of a form XObject besides its length and filter.
fn form_dict(form: &Form) -> String {
    let mut bbox = Vec::new();
    for (i, &x) in form.bbox.iter().enumerate() {
        if i > 0 {
            bbox.push(b' ');
        }
        canvas::write_real(&mut bbox, x);
    }
    format!(
        "/Type/XObject/Subtype/Form/BBox[{}]",
        String::from_utf8_lossy(&bbox)
    )
}

/// Flate level for the content streams: 3 keeps the file within a few per cent of level 6's
/// size at well under its time; lower levels are faster but grow the file markedly (figures
/// in benches/README.md).
const FLATE_LEVEL: u32 = 3;

/// `content` deflated at [`FLATE_LEVEL`], when that makes it smaller.
fn deflate(content: &[u8]) -> Option<Vec<u8>> {
    use flate2::{write::ZlibEncoder, Compression};
    let mut e = ZlibEncoder::new(
        Vec::with_capacity(content.len() / 3),
        Compression::new(FLATE_LEVEL),
    );
    let packed = e.write_all(content).and_then(|()| e.finish()).ok()?;
    (packed.len() + 19 < content.len()).then_some(packed)
}

/// Consecutive PDF objects as bytes: where each begins, and a hash of them all.
#[derive(Debug, Default)]
struct Chunk {
    bytes: Vec<u8>,
    /// (object number, offset in `bytes`).
    starts: Vec<(usize, usize)>,
    /// FNV-1a of `bytes`, once sealed.
    digest: [u8; 16],
}

impl Chunk {
    /// Appends object `id` with the body `body` (a dictionary).
    fn object(&mut self, id: usize, body: &[u8]) {
        self.starts.push((id, self.bytes.len()));
        self.bytes
            .extend_from_slice(format!("{id} 0 obj\n").as_bytes());
        self.bytes.extend_from_slice(body);
        self.bytes.extend_from_slice(b"\nendobj\n");
    }

    /// Appends stream object `id` holding `content` (compressed when that helps), `dict`
    /// being its dictionary's other entries.
    fn stream(&mut self, id: usize, dict: &str, content: Vec<u8>) {
        let (data, filter) = match deflate(&content) {
            Some(packed) => (packed, "/Filter/FlateDecode"),
            None => (content, ""),
        };
        let head = format!(
            "{id} 0 obj\n<<{dict}/Length {}{filter}>>stream\n",
            data.len()
        );
        const TAIL: &[u8] = b"\nendstream\nendobj\n";
        self.bytes.reserve(head.len() + data.len() + TAIL.len());
        self.starts.push((id, self.bytes.len()));
        self.bytes.extend_from_slice(head.as_bytes());
        self.bytes.extend_from_slice(&data);
        self.bytes.extend_from_slice(TAIL);
    }

    /// Computes the digest (once every object is in).
    fn seal(&mut self) {
        self.digest = fnv128(FNV_OFFSET, &self.bytes).to_be_bytes();
    }
}

/// Writes chunks in order and then the cross-reference table and the trailer.
struct PdfWriter<'a> {
    w: &'a mut dyn Write,
    /// Bytes written so far.
    at: usize,
    /// Offset of every object, by number (index 0 unused).
    offsets: Vec<usize>,
    /// FNV-1a over the header and the chunks' digests: the trailer `/ID`.
    hash: u128,
}

impl<'a> PdfWriter<'a> {
    fn new(w: &'a mut dyn Write) -> Self {
        PdfWriter {
            w,
            at: 0,
            offsets: vec![0],
            hash: FNV_OFFSET,
        }
    }

    fn raw(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.hash = fnv128(self.hash, bytes);
        self.at += bytes.len();
        self.w.write_all(bytes)
    }

    fn chunk(&mut self, c: &Chunk) -> io::Result<()> {
        for &(id, start) in &c.starts {
            if self.offsets.len() <= id {
                self.offsets.resize(id + 1, 0);
            }
            self.offsets[id] = self.at + start;
        }
        self.hash = fnv128(self.hash, &c.digest);
        self.at += c.bytes.len();
        self.w.write_all(&c.bytes)
    }

    /// The cross-reference table and the trailer naming `root` and `info`.
    fn finish(self, root: usize, info: usize) -> io::Result<()> {
        let size = self.offsets.len();
        let mut xref = format!("xref\n0 {size}\n0000000000 65535 f \n").into_bytes();
        for &o in &self.offsets[1..] {
            xref.extend_from_slice(format!("{o:010} 00000 n \n").as_bytes());
        }
        let id: String = self
            .hash
            .to_be_bytes()
            .iter()
            .map(|b| format!("{b:02X}"))
            .collect();
        let start = self.at;
        xref.extend_from_slice(
            format!(
                "trailer\n<</Size {size}/Root {root} 0 R/Info {info} 0 R/ID[<{id}><{id}>]>>\n\
                 startxref\n{start}\n%%EOF"
            )
            .as_bytes(),
        );
        self.w.write_all(&xref)
    }
}

/// FNV-1a's 128-bit offset basis.
const FNV_OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;

/// FNV-1a, 128 bits, continued from `h` over `bytes`: a content hash for the trailer `/ID`
/// (not cryptographic, only unique).
fn fnv128(h: u128, bytes: &[u8]) -> u128 {
    const PRIME: u128 = 0x0000000001000000000000000000013b;
    bytes
        .iter()
        .fold(h, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn title_block_template_parses_and_job_overrides_it() {
        let t: PdfSpec = toml::from_str(SHEET_TOML).expect("templates/sheet.toml parses");
        assert_eq!(t.page, Some(PageSize::A3));
        let job = PdfSpec {
            client: Some("City".into()),
            page: Some(PageSize::A4),
            ..PdfSpec::default()
        };
        let tb = TitleBlock::resolve(&job, "Pavilion");
        assert_eq!(tb.project, "Pavilion");
        assert_eq!(tb.client, "City");
        assert_eq!(tb.drawn_by, "plateshell");
        assert_eq!(tb.page, PageSize::A4);
    }

    #[test]
    fn content_hash_differs_for_different_bytes() {
        assert_ne!(fnv128(FNV_OFFSET, b"a"), fnv128(FNV_OFFSET, b"b"));
        assert_eq!(fnv128(FNV_OFFSET, b""), FNV_OFFSET);
        assert_eq!(
            fnv128(fnv128(FNV_OFFSET, b"ab"), b"c"),
            fnv128(FNV_OFFSET, b"abc")
        );
    }
}
