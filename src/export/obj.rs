//! Wavefront OBJ: `shell.obj` (outer faces, one group per panel label). Opens in Rhino, Blender
//! and MeshLab; coordinates in mm, full f64 precision (shortest round-trip form).

use super::labels::panel_label;
use crate::planarize::PanelMesh;
use std::io::{self, Write};

/// Writes every panel's outer face as one polygon in a group named by its label.
pub fn write_shell_obj(w: &mut dyn Write, name: &str, mesh: &PanelMesh) -> io::Result<()> {
    writeln!(w, "# plateshell shell: {name}")?;
    writeln!(w, "# outer faces, one group per panel; units mm")?;
    for v in &mesh.vertices {
        let p = v.point;
        writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
    }
    for p in &mesh.panels {
        writeln!(w, "g {}", panel_label(p.id))?;
        write!(w, "f")?;
        for &v in &p.vertices {
            write!(w, " {}", v + 1)?;
        }
        writeln!(w)?;
    }
    Ok(())
}
