//! Writers: every output format, each taking `impl Write` and plain stage data. The pipeline
//! decides paths; writers never touch the file system.

pub mod bom;
pub(crate) mod bom_xlsx;
pub mod dxf;
pub mod folder;
pub mod model;
pub(crate) mod nest_json;
pub(crate) mod nest_svg;
pub(crate) mod num;
pub(crate) mod obj;
mod options;
pub(crate) mod ornament_svg;
mod outcome;
pub mod pdf;
pub(crate) mod report;

pub use options::{
    DxfVersion, LayerNames, OutputSpec, PageSize, PdfSpec, SvgFace, DEFAULT_GROSS_AREA_STEP_MM,
};
pub use outcome::Outcome;
