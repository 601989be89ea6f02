//! Writers: every output format, each taking `impl Write` and plain stage data. The pipeline
//! decides paths; writers never touch the file system.

pub mod bom;
pub mod bom_xlsx;
pub mod dxf;
pub mod folder;
pub mod model;
pub mod nest_json;
pub mod nest_svg;
pub mod num;
pub mod obj;
mod options;
pub mod ornament_svg;
mod outcome;
pub mod pdf;
pub mod report;

pub use options::{
    DxfVersion, LayerNames, OutputSpec, PageSize, PdfSpec, SvgFace, DEFAULT_GROSS_AREA_STEP_MM,
};
pub use outcome::Outcome;
