//! Writers: every output format, each taking `impl Write` and plain stage data. The pipeline
//! decides paths; writers never touch the file system.

pub mod ornament_svg;
