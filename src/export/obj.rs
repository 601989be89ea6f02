//! Wavefront OBJ: `shell.obj` (outer faces, one group per panel label). Opens in Rhino, Blender
//! and MeshLab; coordinates in mm, full f64 precision (shortest round-trip form).

use super::num;
use crate::fabricate::Joint;
use crate::fabricate::{solid_faces, Plates};
use crate::labels::panel_label;
use crate::planarize::PanelMesh;
use glam::DVec3;
use rayon::prelude::*;
use std::io::{self, Write};

/// Panels formatted per parallel task: big enough to amortise the task, small enough that the
/// formatted chunks waiting to be written stay a few MB.
const CHUNK_PANELS: usize = 4096;

/// Appends `v x y z` for a point.
fn vertex(out: &mut Vec<u8>, p: DVec3) {
    out.extend_from_slice(b"v ");
    num::push(out, p.x);
    out.push(b' ');
    num::push(out, p.y);
    out.push(b' ');
    num::push(out, p.z);
    out.push(b'\n');
}

/// Appends `f a b c …` with the 1-based vertex numbers `base + i`.
fn face(out: &mut Vec<u8>, base: usize, indices: impl IntoIterator<Item = usize>) {
    let mut int = itoa::Buffer::new();
    out.push(b'f');
    for i in indices {
        out.push(b' ');
        out.extend_from_slice(int.format(base + i).as_bytes());
    }
    out.push(b'\n');
}

/// Appends `g <label>` for panel `id`.
fn group(out: &mut Vec<u8>, id: usize) {
    out.extend_from_slice(b"g ");
    out.extend_from_slice(panel_label(id).as_bytes());
    out.push(b'\n');
}

/// Formats `count` items in parallel chunks with `chunk(range, buffer)` and writes them in
/// order.
fn write_chunked(
    w: &mut dyn Write,
    count: usize,
    chunk: impl Fn(std::ops::Range<usize>, &mut Vec<u8>) + Sync,
) -> io::Result<()> {
    let starts: Vec<usize> = (0..count).step_by(CHUNK_PANELS).collect();
    // Groups of chunks, so that only a group's text waits to be written at a time.
    for group in starts.chunks(2 * rayon::current_num_threads().max(1)) {
        let texts: Vec<Vec<u8>> = group
            .par_iter()
            .map(|&first| {
                let mut out = Vec::new();
                chunk(first..(first + CHUNK_PANELS).min(count), &mut out);
                out
            })
            .collect();
        for t in &texts {
            w.write_all(t)?;
        }
    }
    Ok(())
}

/// Writes every panel's outer face as one polygon in a group named by its label.
pub fn write_shell_obj(w: &mut dyn Write, name: &str, mesh: &PanelMesh) -> io::Result<()> {
    writeln!(w, "# plateshell shell: {name}")?;
    writeln!(w, "# outer faces, one group per panel; units mm")?;
    write_chunked(w, mesh.vertices.len(), |range, out| {
        for v in &mesh.vertices[range] {
            vertex(out, v.point);
        }
    })?;
    write_chunked(w, mesh.panels.len(), |range, out| {
        for p in &mesh.panels[range] {
            group(out, p.id);
            face(out, 1, p.vertices.iter().copied());
        }
    })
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
    // The 1-based number of each panel's first vertex: two per corner before it.
    let bases: Vec<usize> = mesh
        .panels
        .iter()
        .scan(1, |next, p| {
            let base = *next;
            *next += 2 * p.vertices.len();
            Some(base)
        })
        .collect();
    write_chunked(w, mesh.panels.len(), |range, out| {
        for (p, &base) in mesh.panels[range.clone()].iter().zip(&bases[range]) {
            group(out, p.id);
            let outer = p.vertices.iter().map(|&v| mesh.vertices[v].point);
            let inner: Vec<_> = match plates.spec.joint {
                Joint::Mitre => p.vertices.iter().map(|&v| plates.inner[v]).collect(),
                Joint::Square => outer
                    .clone()
                    .map(|x| x - p.plane.normal * plates.thickness)
                    .collect(),
            };
            for x in outer.chain(inner) {
                vertex(out, x);
            }
            for f in solid_faces(p.vertices.len()) {
                face(out, base, f);
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_are_written_in_order() {
        let mut out = Vec::new();
        let n = 3 * CHUNK_PANELS + 7;
        write_chunked(&mut out, n, |range, buf| {
            for i in range {
                buf.extend_from_slice(format!("{i}\n").as_bytes());
            }
        })
        .expect("writes");
        let expected: String = (0..n).map(|i| format!("{i}\n")).collect();
        assert_eq!(String::from_utf8(out).expect("utf-8"), expected);
    }

    #[test]
    fn vertex_and_face_lines() {
        let mut out = Vec::new();
        vertex(&mut out, DVec3::new(1.0, -0.5, 1e-7));
        face(&mut out, 10, [0, 1, 2]);
        group(&mut out, 0);
        assert_eq!(
            String::from_utf8(out).expect("utf-8"),
            format!("v 1 -0.5 {}\nf 10 11 12\ng P-0001\n", 1e-7)
        );
    }
}
