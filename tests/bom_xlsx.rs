//! `bom/bom.xlsx` read back by an independent reader (calamine): one sheet per CSV, every cell
//! the CSV's, numbers stored as numbers (so any locale's spreadsheet reads them), the header
//! frozen, and the document dates fixed.

use calamine::{Data, Reader, Xlsx};
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

const SHEETS: [&str; 4] = ["panels", "edges", "sheets", "summary"];

fn run_sample(name: &str, out: &Path) {
    let job = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("samples")
        .join(name);
    let o = Command::new(env!("CARGO_BIN_EXE_plateshell"))
        .arg("run")
        .arg(&job)
        .arg("-o")
        .arg(out)
        .arg("-q")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Text columns of the BOM: every other column holds numbers.
const TEXT_COLUMNS: [&str; 15] = [
    "label", "material", "layup", "grain", "sheet", "mirrored", "status", "reason", "panel_a",
    "panel_b", "kind", "stock", "figure", "class", "unit",
];

/// The sheet's cells equal the CSV's: numbers as floats of the same value, texts as strings,
/// empty cells empty.
fn assert_sheet_is_the_csv(book: &mut Xlsx<std::io::BufReader<fs::File>>, dir: &Path, name: &str) {
    let range = book.worksheet_range(name).unwrap();
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(dir.join(format!("{name}.csv")))
        .unwrap();
    let records: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(range.height(), records.len(), "{name}: rows");
    let header: Vec<String> = records[0].iter().map(str::to_string).collect();
    let mut numbers = 0;
    for (r, record) in records.iter().enumerate() {
        for (c, text) in record.iter().enumerate() {
            let cell = range.get((r, c)).unwrap_or(&Data::Empty);
            let numeric = r > 0 && !TEXT_COLUMNS.contains(&header[c].as_str());
            let what = format!("{name} row {r} column {}: {text:?} vs {cell:?}", header[c]);
            match cell {
                Data::Empty => assert!(text.is_empty(), "{what}"),
                Data::Float(x) => {
                    assert!(numeric, "{what}");
                    assert_eq!(*x, text.parse::<f64>().unwrap(), "{what}");
                    numbers += 1;
                }
                Data::String(s) => {
                    assert!(!numeric, "{what}");
                    assert_eq!(s, text, "{what}");
                }
                other => panic!("{what}: unexpected cell {other:?}"),
            }
        }
    }
    if records.len() > 1 {
        assert!(numbers > 0, "{name}: no number cells");
    }
}

/// A part of the workbook's zip, as text.
fn part(path: &Path, name: &str) -> String {
    let mut zip = zip::ZipArchive::new(fs::File::open(path).unwrap()).unwrap();
    let mut text = String::new();
    zip.by_name(name)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    text
}

#[test]
fn the_workbook_holds_every_csv_cell_typed() {
    let tmp = tempfile::tempdir().unwrap();
    for sample in ["pavilion.toml", "saddle-roof.toml"] {
        let out = tmp.path().join(sample);
        run_sample(sample, &out);
        let dir = out.join("bom");
        let path = dir.join("bom.xlsx");
        let mut book: Xlsx<_> = calamine::open_workbook(&path).unwrap();
        assert_eq!(book.sheet_names(), SHEETS.map(String::from).to_vec());
        for name in SHEETS {
            assert_sheet_is_the_csv(&mut book, &dir, name);
            // Sheet n is xl/worksheets/sheetN.xml; its header row is frozen.
            let n = SHEETS.iter().position(|s| *s == name).unwrap() + 1;
            let xml = part(&path, &format!("xl/worksheets/sheet{n}.xml"));
            assert!(
                xml.contains(r#"ySplit="1""#) && xml.contains(r#"state="frozen""#),
                "{xml}"
            );
        }
        // Mass shows the CSV's three decimals in the reader's locale.
        assert!(part(&path, "xl/styles.xml").contains(r#"formatCode="0.000""#));
        let core = part(&path, "docProps/core.xml");
        assert!(core.contains("1980-01-01T00:00:00Z"), "{core}");
    }
}
