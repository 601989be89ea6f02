//! `assembly.pdf`: the assembly sheets a site crew builds the shell from (DESIGN §7).
//!
//! Pages, in order: the cover (project, totals, axonometric view with labels), the flat
//! ornament beside a small view of the shell, the assembly map (top view and two elevations,
//! every panel labelled in the view it faces most), the panel drawings (several per page) and,
//! when the plates were nested, one page per sheet layout. Every page carries a title block
//! from `templates/sheet.toml` overridden by the job's `[output.pdf]`.
//!
//! The document is built in memory with printpdf's builtin Helvetica (no font files) and
//! written in one go. Output is deterministic: the info dates are the Unix epoch, the producer
//! is fixed, and the trailer `/ID` (which printpdf fills from a process-wide counter) is
//! replaced by a hash of the document's own bytes.

mod canvas;
mod pages;
mod view;

use crate::fabricate::Plates;
use crate::job::{PageSize, PdfSpec};
use crate::nest::Layout;
use crate::ornament::FlatOrnament;
use canvas::{Align, Canvas, Stroke, BLACK};
use glam::DVec2;
use printpdf::{Mm, PdfDocument, PdfPage, PdfSaveOptions, XObject, XObjectId};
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
    pages::build(input, &Frame::new(input.title.page))
        .pages
        .len()
}

fn title_block(
    c: &mut Canvas,
    frame: &Frame,
    t: &TitleBlock,
    draft: &PageDraft,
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
    let scale = format!("{} (mm)", draft.scale);
    let page = format!("{n} / {of}");
    let fields: [(&str, &str, f64); 8] = [
        ("Project", &t.project, 0.22),
        ("Drawing", &draft.title, 0.26),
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

/// Writes the assembly sheets of `input` as one PDF document.
pub fn write_assembly_pdf(w: &mut dyn Write, input: &AssemblyInput) -> io::Result<()> {
    let frame = Frame::new(input.title.page);
    let pages::Drawings {
        pages: drafts,
        forms,
    } = pages::build(input, &frame);
    let of = drafts.len();
    let width = Mm(frame.size.x as f32);
    let height = Mm(frame.size.y as f32);
    let pdf_pages: Vec<PdfPage> = drafts
        .into_iter()
        .enumerate()
        .map(|(i, mut d)| {
            let mut tb = Canvas::default();
            title_block(&mut tb, &frame, input.title, &d, i + 1, of);
            d.canvas.ops.extend(tb.ops);
            PdfPage::new(width, height, d.canvas.ops)
        })
        .collect();
    let mut doc = PdfDocument::new(&input.title.project);
    doc.metadata.info.producer = "plateshell".to_string();
    doc.metadata.info.creator = "plateshell".to_string();
    doc.metadata.info.author = input.title.drawn_by.clone();
    doc.metadata.info.subject = "assembly sheets".to_string();
    doc.with_pages(pdf_pages);
    for (name, form) in forms {
        doc.resources
            .xobjects
            .map
            .insert(XObjectId(name), XObject::External(form));
    }
    let mut warnings = Vec::new();
    let mut lo = doc.to_lopdf_document(&PdfSaveOptions::default(), &mut warnings);
    compress_streams(&mut lo);
    // The trailer /ID is a hash of the document written with a zero /ID, patched in place
    // (same length, so the cross-reference offsets stay right).
    let id = |bytes: &[u8]| lopdf::Object::String(bytes.to_vec(), lopdf::StringFormat::Hexadecimal);
    lo.trailer
        .set("ID", lopdf::Object::Array(vec![id(&[0; 16]), id(&[0; 16])]));
    let mut bytes = Vec::new();
    lo.save_to(&mut bytes).map_err(io::Error::other)?;
    drop(lo);
    let digest = fnv128(&bytes);
    let zero = format!("<{}>", "00".repeat(16));
    let hex: String = digest.iter().map(|b| format!("{b:02X}")).collect();
    let hex = format!("<{hex}>");
    let mut end = bytes.len();
    for _ in 0..2 {
        let at = find_last(&bytes[..end], zero.as_bytes())
            .ok_or_else(|| io::Error::other("assembly.pdf: the trailer /ID was not written"))?;
        bytes[at..at + hex.len()].copy_from_slice(hex.as_bytes());
        end = at;
    }
    w.write_all(&bytes)
}

/// Flate level for the page streams. Measured on a 10 000-panel document (37 MB of streams):
/// level 3 takes a third of the time of level 6 for a file 13 % larger, a fifth of level 9's
/// (lopdf's `compress`, the level before) for 15 % larger.
const FLATE_LEVEL: u32 = 3;

/// Compresses every stream that allows it (as lopdf's `Document::compress`, at
/// [`FLATE_LEVEL`]), in parallel. Deterministic: each stream's bytes depend only on its content.
fn compress_streams(doc: &mut lopdf::Document) {
    use flate2::{write::ZlibEncoder, Compression};
    use rayon::prelude::*;
    let mut streams: Vec<&mut lopdf::Stream> = doc
        .objects
        .values_mut()
        .filter_map(|o| match o {
            lopdf::Object::Stream(s) if s.allows_compression && s.dict.get(b"Filter").is_err() => {
                Some(s)
            }
            _ => None,
        })
        .collect();
    streams.par_iter_mut().for_each(|s| {
        let mut e = ZlibEncoder::new(Vec::new(), Compression::new(FLATE_LEVEL));
        let packed = e.write_all(&s.content).and_then(|()| e.finish());
        if let Ok(packed) = packed {
            if packed.len() + 19 < s.content.len() {
                s.dict.set("Filter", "FlateDecode");
                s.set_content(packed);
            }
        }
    });
}

/// Start of the last occurrence of `needle` in `hay`.
fn find_last(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).rposition(|w| w == needle)
}

/// FNV-1a, 128 bits: a content hash for the trailer `/ID` (not cryptographic, only unique).
fn fnv128(bytes: &[u8]) -> [u8; 16] {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013b;
    let h = bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME));
    h.to_be_bytes()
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
        assert_ne!(fnv128(b"a"), fnv128(b"b"));
        assert_eq!(
            fnv128(b""),
            0x6c62272e07bb014262b821756295c58du128.to_be_bytes()
        );
    }
}
