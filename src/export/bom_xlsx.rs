//! `bom/bom.xlsx`: the four bill-of-materials tables as one workbook, one sheet per CSV
//! (`panels`, `edges`, `sheets`, `summary`), for the spreadsheet a contractor prices in.
//!
//! The sheets hold what the CSVs hold, cell for cell: the same columns (units in the names),
//! the same rows, the same rounding. Numbers are stored as numbers with a display format of
//! the CSV's decimals, so a spreadsheet in any locale shows them with its own decimal mark
//! (CSV's `.` turns 54.263 kg into 54263 in a German one); empty CSV cells stay empty. The
//! header row is bold and frozen, the columns fitted to their contents.
//!
//! The row structs of [`bom`](super::bom) are read through serde, so a column added there
//! reaches the workbook with its type: a [`Fixed`](super::bom::Fixed) or
//! [`Decimal`](super::bom::Decimal) becomes a number, an integer a whole number, anything else
//! text. The workbook is deterministic: its document dates are fixed ([`DOCUMENT_DATE`]) and
//! the zip entries carry the zip format's epoch.

use super::bom::{Bom, DECIMAL, EDGE_COLUMNS, PANEL_COLUMNS, SHEET_COLUMNS, SUMMARY_COLUMNS};
use rust_xlsxwriter::{DocProperties, ExcelDateTime, Format, Workbook, Worksheet, XlsxError};
use serde::ser::{self, Impossible, Serialize, SerializeStruct};
use std::fmt;
use std::io::{self, Write};

/// The document's created and modified date (year, month, day): fixed, so the same job gives
/// the same bytes; the zip format's epoch, the date the zip entries carry too.
pub const DOCUMENT_DATE: (u16, u8, u8) = (1980, 1, 1);

/// Writes the workbook of `bom`; `title` is the document title (the job's name).
pub fn write_bom_xlsx(w: &mut dyn Write, bom: &Bom, title: &str) -> io::Result<()> {
    let bytes = workbook(bom, title).map_err(io::Error::other)?;
    w.write_all(&bytes)
}

fn workbook(bom: &Bom, title: &str) -> Result<Vec<u8>, XlsxError> {
    let mut book = Workbook::new();
    let (y, m, d) = DOCUMENT_DATE;
    let date = ExcelDateTime::from_ymd(y, m, d)?;
    book.set_properties(
        &DocProperties::new()
            .set_title(title)
            .set_subject("bill of materials")
            .set_creation_datetime(&date),
    );
    add_sheet(&mut book, "panels", &PANEL_COLUMNS, &bom.panels)?;
    add_sheet(&mut book, "edges", &EDGE_COLUMNS, &bom.edges)?;
    add_sheet(&mut book, "sheets", &SHEET_COLUMNS, &bom.sheets)?;
    add_sheet(&mut book, "summary", &SUMMARY_COLUMNS, &bom.summary)?;
    book.save_to_buffer()
}

/// One sheet: the bold, frozen header, then one row per table row.
fn add_sheet<R: Serialize>(
    book: &mut Workbook,
    name: &str,
    header: &[&str],
    rows: &[R],
) -> Result<(), XlsxError> {
    let sheet = book.add_worksheet();
    sheet.set_name(name)?;
    let bold = Format::new().set_bold();
    for (col, title) in (0u16..).zip(header) {
        sheet.write_string_with_format(0, col, *title, &bold)?;
    }
    sheet.set_freeze_panes(1, 0)?;
    // One format per number of decimals, shared by every cell that has it.
    let mut formats: Vec<Format> = Vec::new();
    for (r, row) in (1u32..).zip(rows) {
        let cells = row
            .serialize(CellSerializer)
            .map_err(|e| XlsxError::ParameterError(e.0))?;
        for (col, cell) in (0u16..).zip(cells) {
            write_cell(sheet, r, col, cell, &mut formats)?;
        }
    }
    sheet.autofit();
    Ok(())
}

fn write_cell(
    sheet: &mut Worksheet,
    row: u32,
    col: u16,
    cell: Cell,
    formats: &mut Vec<Format>,
) -> Result<(), XlsxError> {
    match cell {
        Cell::Empty => {}
        Cell::Text(text) => {
            sheet.write_string(row, col, text)?;
        }
        Cell::Number { value, decimals } => {
            while formats.len() <= decimals {
                formats.push(number_format(formats.len()));
            }
            sheet.write_number_with_format(row, col, value, &formats[decimals])?;
        }
    }
    Ok(())
}

/// `0`, `0.0`, `0.00`, …: the number shown with `decimals` places in the reader's locale.
fn number_format(decimals: usize) -> Format {
    let pattern = if decimals == 0 {
        "0".to_string()
    } else {
        format!("0.{}", "0".repeat(decimals))
    };
    Format::new().set_num_format(pattern)
}

/// One spreadsheet cell of a table row.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    /// Nothing to say (an empty CSV cell).
    Empty,
    /// Text.
    Text(String),
    /// A number shown with `decimals` places.
    Number { value: f64, decimals: usize },
}

impl Cell {
    /// The cell of a decimal's text: a number with the text's decimals, empty when the text is.
    fn decimal(text: &str) -> Result<Cell, CellError> {
        if text.is_empty() {
            return Ok(Cell::Empty);
        }
        let value: f64 = text
            .parse()
            .map_err(|_| CellError(format!("decimal cell {text:?} is not a number")))?;
        let decimals = text.split_once('.').map_or(0, |(_, frac)| frac.len());
        Ok(Cell::Number { value, decimals })
    }
}

/// A table row that cannot be a row of cells (a nested or binary field).
#[derive(Debug)]
struct CellError(String);

impl fmt::Display for CellError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CellError {}

impl ser::Error for CellError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        CellError(msg.to_string())
    }
}

/// Serializes a row struct into its cells, field by field.
struct CellSerializer;

/// The cells of a row struct being serialized.
struct RowCells(Vec<Cell>);

impl SerializeStruct for RowCells {
    type Ok = Vec<Cell>;
    type Error = CellError;

    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        _key: &'static str,
        value: &T,
    ) -> Result<(), CellError> {
        self.0.push(value.serialize(FieldSerializer)?);
        Ok(())
    }

    fn end(self) -> Result<Vec<Cell>, CellError> {
        Ok(self.0)
    }
}

/// Serializes one field into its cell.
struct FieldSerializer;

fn unsupported<T>(what: &str) -> Result<T, CellError> {
    Err(CellError(format!("a BOM cell cannot be {what}")))
}

/// The serializer methods that have no cell: every one refuses with `what`.
macro_rules! refuse {
    ($($method:ident($($arg:ident: $ty:ty),*) -> $ret:ty, $what:literal;)*) => {
        $(fn $method(self, $($arg: $ty),*) -> Result<$ret, CellError> {
            $(let _ = $arg;)*
            unsupported($what)
        })*
    };
}

/// The serializer methods of the narrower numbers: each widens its number and hands it to
/// `serialize_i64`, `serialize_u64` or `serialize_f64`.
macro_rules! widen_numbers {
    ($ok:ty) => {
        widen_numbers!($ok: serialize_i8(i8) => serialize_i64, serialize_i16(i16) => serialize_i64,
            serialize_i32(i32) => serialize_i64, serialize_u8(u8) => serialize_u64,
            serialize_u16(u16) => serialize_u64, serialize_u32(u32) => serialize_u64,
            serialize_f32(f32) => serialize_f64);
    };
    ($ok:ty: $($method:ident($ty:ty) => $wide:ident),*) => {
        $(fn $method(self, v: $ty) -> Result<$ok, CellError> {
            self.$wide(v.into())
        })*
    };
}

impl ser::Serializer for CellSerializer {
    type Ok = Vec<Cell>;
    type Error = CellError;
    type SerializeSeq = Impossible<Vec<Cell>, CellError>;
    type SerializeTuple = Impossible<Vec<Cell>, CellError>;
    type SerializeTupleStruct = Impossible<Vec<Cell>, CellError>;
    type SerializeTupleVariant = Impossible<Vec<Cell>, CellError>;
    type SerializeMap = Impossible<Vec<Cell>, CellError>;
    type SerializeStruct = RowCells;
    type SerializeStructVariant = Impossible<Vec<Cell>, CellError>;

    fn serialize_struct(self, _name: &'static str, len: usize) -> Result<RowCells, CellError> {
        Ok(RowCells(Vec::with_capacity(len)))
    }

    widen_numbers!(Vec<Cell>);

    // A row is a struct: every other value at the top is refused.
    refuse! {
        serialize_bool(v: bool) -> Vec<Cell>, "a row";
        serialize_i64(v: i64) -> Vec<Cell>, "a row";
        serialize_u64(v: u64) -> Vec<Cell>, "a row";
        serialize_f64(v: f64) -> Vec<Cell>, "a row";
        serialize_char(v: char) -> Vec<Cell>, "a row";
        serialize_str(v: &str) -> Vec<Cell>, "a row";
        serialize_bytes(v: &[u8]) -> Vec<Cell>, "a row";
        serialize_none() -> Vec<Cell>, "a row";
        serialize_unit() -> Vec<Cell>, "a row";
        serialize_unit_struct(name: &'static str) -> Vec<Cell>, "a row";
        serialize_unit_variant(name: &'static str, index: u32, variant: &'static str) -> Vec<Cell>, "a row";
        serialize_seq(len: Option<usize>) -> Self::SerializeSeq, "a sequence";
        serialize_tuple(len: usize) -> Self::SerializeTuple, "a tuple";
        serialize_tuple_struct(name: &'static str, len: usize) -> Self::SerializeTupleStruct, "a tuple";
        serialize_tuple_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> Self::SerializeTupleVariant, "a tuple";
        serialize_map(len: Option<usize>) -> Self::SerializeMap, "a map";
        serialize_struct_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> Self::SerializeStructVariant, "a variant";
    }

    fn serialize_some<T: ?Sized + Serialize>(self, _value: &T) -> Result<Vec<Cell>, CellError> {
        unsupported("a row")
    }

    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _name: &'static str,
        _value: &T,
    ) -> Result<Vec<Cell>, CellError> {
        unsupported("a row")
    }

    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _value: &T,
    ) -> Result<Vec<Cell>, CellError> {
        unsupported("a row")
    }
}

impl ser::Serializer for FieldSerializer {
    type Ok = Cell;
    type Error = CellError;
    type SerializeSeq = Impossible<Cell, CellError>;
    type SerializeTuple = Impossible<Cell, CellError>;
    type SerializeTupleStruct = Impossible<Cell, CellError>;
    type SerializeTupleVariant = Impossible<Cell, CellError>;
    type SerializeMap = Impossible<Cell, CellError>;
    type SerializeStruct = Impossible<Cell, CellError>;
    type SerializeStructVariant = Impossible<Cell, CellError>;

    fn serialize_bool(self, v: bool) -> Result<Cell, CellError> {
        Ok(Cell::Text(v.to_string()))
    }
    widen_numbers!(Cell);
    fn serialize_i64(self, v: i64) -> Result<Cell, CellError> {
        Cell::decimal(&v.to_string())
    }
    fn serialize_u64(self, v: u64) -> Result<Cell, CellError> {
        Cell::decimal(&v.to_string())
    }
    fn serialize_f64(self, v: f64) -> Result<Cell, CellError> {
        // A bare float has no decimals of its own: the shortest text that reads back.
        if v.is_finite() {
            Cell::decimal(&v.to_string())
        } else {
            Ok(Cell::Empty)
        }
    }
    fn serialize_char(self, v: char) -> Result<Cell, CellError> {
        Ok(Cell::Text(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Cell, CellError> {
        Ok(if v.is_empty() {
            Cell::Empty
        } else {
            Cell::Text(v.to_string())
        })
    }
    fn serialize_none(self) -> Result<Cell, CellError> {
        Ok(Cell::Empty)
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<Cell, CellError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<Cell, CellError> {
        Ok(Cell::Empty)
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<Cell, CellError> {
        Ok(Cell::Empty)
    }
    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
    ) -> Result<Cell, CellError> {
        Ok(Cell::Text(variant.to_string()))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        name: &'static str,
        value: &T,
    ) -> Result<Cell, CellError> {
        let cell = value.serialize(self)?;
        if name != DECIMAL {
            return Ok(cell);
        }
        match cell {
            Cell::Text(text) => Cell::decimal(&text),
            other => Ok(other),
        }
    }

    refuse! {
        serialize_bytes(v: &[u8]) -> Cell, "bytes";
        serialize_seq(len: Option<usize>) -> Self::SerializeSeq, "a sequence";
        serialize_tuple(len: usize) -> Self::SerializeTuple, "a tuple";
        serialize_tuple_struct(name: &'static str, len: usize) -> Self::SerializeTupleStruct, "a tuple";
        serialize_tuple_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> Self::SerializeTupleVariant, "a tuple";
        serialize_map(len: Option<usize>) -> Self::SerializeMap, "a map";
        serialize_struct(name: &'static str, len: usize) -> Self::SerializeStruct, "a nested struct";
        serialize_struct_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> Self::SerializeStructVariant, "a variant";
    }

    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _value: &T,
    ) -> Result<Cell, CellError> {
        unsupported("a variant")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::bom::{Decimal, Fixed, SheetRow, SummaryRow};

    fn cells<R: Serialize>(row: &R) -> Vec<Cell> {
        row.serialize(CellSerializer).unwrap()
    }

    #[test]
    fn decimals_become_numbers_with_their_places_and_texts_stay_texts() {
        let row = SheetRow {
            sheet: "S-001".into(),
            stock: "3000".into(),
            width_mm: Fixed(2950.0),
            length_mm: Fixed(f64::NAN),
            parts: 7,
            net_area_m2: Fixed(54.263_4),
            utilization_pct: Fixed(-0.0),
            waste_m2: Fixed(1.5),
        };
        assert_eq!(
            cells(&row),
            vec![
                Cell::Text("S-001".into()),
                // A stock named by digits is still text: only typed fields become numbers.
                Cell::Text("3000".into()),
                Cell::Number {
                    value: 2950.0,
                    decimals: 1
                },
                Cell::Empty,
                Cell::Number {
                    value: 7.0,
                    decimals: 0
                },
                Cell::Number {
                    value: 54.263_4,
                    decimals: 6
                },
                Cell::Number {
                    value: 0.0,
                    decimals: 2
                },
                Cell::Number {
                    value: 1.5,
                    decimals: 6
                },
            ]
        );
    }

    fn mass(value: &str) -> SummaryRow {
        SummaryRow {
            figure: "mass",
            class: String::new(),
            value: Decimal(value.into()),
            unit: "kg",
        }
    }

    #[test]
    fn summary_values_keep_the_decimals_of_their_unit() {
        assert_eq!(
            cells(&mass("54.263")),
            vec![
                Cell::Text("mass".into()),
                Cell::Empty,
                Cell::Number {
                    value: 54.263,
                    decimals: 3
                },
                Cell::Text("kg".into()),
            ]
        );
    }

    #[test]
    fn a_decimal_that_is_no_number_is_refused() {
        assert!(mass("54,263").serialize(CellSerializer).is_err());
    }

    #[test]
    fn number_formats_show_the_places() {
        assert_eq!(number_format(0), Format::new().set_num_format("0"));
        assert_eq!(number_format(3), Format::new().set_num_format("0.000"));
    }
}
