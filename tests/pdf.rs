//! assembly.pdf end to end: the ellipsoid-cap sample runs, the PDF is a valid document with the
//! expected page count, names every panel, sets its fonts a few times per panel cell, and is
//! byte-identical on a second write.

use plateshell::export::pdf::{page_count, write_assembly_pdf, AssemblyInput, TitleBlock};
use plateshell::job::{self, PdfSpec};
use plateshell::ornament::flat_ornament;
use plateshell::pipeline::{self, Options};
use std::path::Path;

fn sample() -> (job::Job, pipeline::Outcome) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/ellipsoid-cap.toml");
    let job = job::load(&path).expect("sample loads");
    let outcome = pipeline::run(&job, &Options::default(), &|_| {}).expect("sample runs");
    (job, outcome)
}

#[test]
fn assembly_pdf_pages_labels_and_determinism() {
    let (job, outcome) = sample();
    let plates = outcome.plates.as_ref().expect("the sample has [fabricate]");
    let flat = flat_ornament(&job.ornament, &outcome.seeds);
    let title = TitleBlock::resolve(&job.output.pdf, &job.meta.name);
    let input = AssemblyInput {
        title: &title,
        plates,
        layout: outcome.layout.as_ref(),
        ornament: Some(&flat),
    };
    let write = || {
        let mut bytes = Vec::new();
        write_assembly_pdf(&mut bytes, &input).expect("writes");
        bytes
    };
    let a = write();
    assert_eq!(a, write(), "a second write gives the same bytes");
    assert!(a.starts_with(b"%PDF-"));
    // Cover, ornament, map, panel pages (3 × 2 cells up to 60 panels, 4 × 3 up to 300), sheets.
    let panels = plates.plates.len();
    let per_page = if panels > 300 {
        24
    } else if panels > 60 {
        12
    } else {
        6
    };
    let sheets = outcome.layout.as_ref().map_or(0, |l| l.sheets.len());
    let expected = 3 + panels.div_ceil(per_page) + sheets;
    assert_eq!(page_count(&input), expected);
    let doc = lopdf::Document::load_mem(&a).expect("lopdf reads it back");
    assert_eq!(doc.get_pages().len(), expected);
    // Every panel label is in some page's text.
    let text = doc
        .extract_text(&doc.get_pages().keys().copied().collect::<Vec<_>>())
        .expect("text extracts");
    for p in 0..panels {
        let label = plateshell::labels::panel_label(p);
        assert!(text.contains(&label), "{label} missing from the PDF text");
    }
    // The first panel page sets a font a few times per cell (title, edge labels, the data
    // keys, the data values), not once per text.
    let page = doc.get_pages()[&4];
    let content = doc.get_page_content(page);
    let fonts = content.windows(4).filter(|w| w == b" Tf\n").count();
    let cells = panels.min(per_page);
    assert!(
        fonts <= 6 * cells,
        "{fonts} font changes for {cells} panel cells"
    );
}

#[test]
fn a4_pages_come_from_output_pdf() {
    let spec: PdfSpec = toml::from_str("page = \"A4\"\nrevision = \"C\"").expect("parses");
    let tb = TitleBlock::resolve(&spec, "Cap");
    assert_eq!(tb.page.landscape_mm(), (297.0, 210.0));
    assert_eq!(tb.revision, "C");
    assert_eq!(tb.project, "Cap");
}
