//! Wavefront OBJ: `shell.obj` (outer faces, one group per panel label). Opens in Rhino, Blender
//! and MeshLab; coordinates in mm, full f64 precision (shortest round-trip form).

use super::labels::panel_label;
use crate::fabricate::{solid_faces, Plates};
use crate::job::Joint;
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

/// Writes every plate as a closed solid with outward normals, one group per panel label: outer
/// face, inner face, and a side quad per edge. Square-jointed plates are prisms.
pub fn write_plates_obj(w: &mut dyn Write, name: &str, plates: &Plates) -> io::Result<()> {
    writeln!(w, "# plateshell plates: {name}")?;
    writeln!(
        w,
        "# closed plate solids, thickness {} mm, {} joints; units mm",
        plates.thickness,
        plates.spec.joint.name()
    )?;
    let mesh = &plates.mesh;
    let mut base = 1;
    for p in &mesh.panels {
        writeln!(w, "g {}", panel_label(p.id))?;
        let outer = p.vertices.iter().map(|&v| mesh.vertices[v].point);
        let inner: Vec<_> = match plates.spec.joint {
            Joint::Mitre => p.vertices.iter().map(|&v| plates.inner[v]).collect(),
            Joint::Square => outer
                .clone()
                .map(|x| x - p.plane.normal * plates.thickness)
                .collect(),
        };
        for x in outer.chain(inner) {
            writeln!(w, "v {} {} {}", x.x, x.y, x.z)?;
        }
        for face in solid_faces(p.vertices.len()) {
            write!(w, "f")?;
            for i in face {
                write!(w, " {}", base + i)?;
            }
            writeln!(w)?;
        }
        base += 2 * p.vertices.len();
    }
    Ok(())
}
