//! From clipped symbolic polygons to the [`PanelMesh`]: vertex ids (one per plane triple),
//! counter-clockwise cycles, the edge table and the panel neighbours.

use super::mesh::{Edge, Panel, PanelMesh, PlaneRef, SeedPoint, Vertex, VertexFlag, VertexKind};
use super::tpi::{Corner, VKey, FLAG_DEGENERATE, FLAG_FAR, FLAG_LEAST_SQUARES};
use crate::diagnostics::{Diagnostic, Level};
use crate::geom::Plane;
use rayon::prelude::*;

/// Figures the assembly found (for diagnostics and quality).
#[derive(Debug, Clone, Default)]
pub(crate) struct AssemblyStats {
    /// Panel sides with a neighbour plane that found no matching side in that panel.
    pub unmatched_sides: usize,
    /// Vertices referring to a dropped panel's plane.
    pub orphan_vertices: usize,
}

/// Builds the mesh. `polys[i]` is seed i's clipped polygon (empty: dropped) in uv-ccw order
/// when `reverse` (then reversed to ccw seen from the normal) or already normal-ccw.
/// The polygon with each run of corners that share a key (a zero-length side: a polygon that
/// passes exactly through a point on two cuts is clipped there twice) merged into its first
/// corner, which takes the last one's leaving side. Keys are exact symbolic plane triples, so
/// equal keys are one point.
fn without_repeated_corners(mut p: Vec<Corner>) -> Vec<Corner> {
    let mut k = 0;
    while p.len() > 1 && k < p.len() {
        let next = (k + 1) % p.len();
        if p[next].key == p[k].key {
            p[k].side = p[next].side;
            p.remove(next);
            if next < k {
                k -= 1;
            }
        } else {
            k += 1;
        }
    }
    p
}

pub(crate) fn assemble(
    seeds: Vec<SeedPoint>,
    tangents: &[Plane],
    polys: Vec<Vec<Corner>>,
    reverse: bool,
) -> (PanelMesh, AssemblyStats, Vec<Diagnostic>) {
    let mut stats = AssemblyStats::default();
    let mut diags = Vec::new();
    let n = seeds.len();
    let polys: Vec<Vec<Corner>> = polys
        .into_par_iter()
        .map(without_repeated_corners)
        .collect();
    let mut panel_of = vec![usize::MAX; n];
    let mut kept = Vec::new();
    for (i, p) in polys.iter().enumerate() {
        if p.len() >= 3 {
            panel_of[i] = kept.len();
            kept.push(i);
        }
    }
    // Each phase consumes what the next one no longer needs, so a large shell's corners, keys
    // and side tables are never all held at once.
    let oriented = orient(polys, reverse);
    let (vertices, vid_of) = number_vertices(&oriented, &kept, &panel_of, &mut stats);
    let leaving: Vec<Vec<Option<PlaneRef>>> = oriented
        .into_par_iter()
        .map(|p| p.into_iter().map(|c| c.side).collect())
        .collect();
    let rows = edge_rows(&vid_of);
    let shell = Shell {
        tangents,
        kept: &kept,
        vid_of: &vid_of,
        vertices: &vertices,
        leaving: &leaving,
    };
    let (edges, mut neighbours) = shell.edges(&rows, &mut stats);
    drop(rows);
    let panels: Vec<Panel> = kept
        .iter()
        .enumerate()
        .map(|(p, &i)| Panel {
            id: p,
            seed: seeds[i].id,
            plane: tangents[i],
            vertices: vid_of[p].iter().map(|&v| v as usize).collect(),
            neighbours: std::mem::take(&mut neighbours[p]),
            boundary: leaving[p]
                .iter()
                .any(|side| matches!(side, Some(PlaneRef::Cut(_)))),
        })
        .collect();
    let dropped: Vec<usize> = (0..n)
        .filter(|&i| panel_of[i] == usize::MAX)
        .map(|i| seeds[i].id)
        .collect();
    if !dropped.is_empty() {
        diags.push(
            Diagnostic::new(
                Level::Warning,
                "panel-dropped",
                format!(
                    "{} panels lie wholly outside the cut planes and were dropped (seeds {:?})",
                    dropped.len(),
                    dropped
                ),
            )
            .with_seeds(dropped),
        );
    }
    if stats.orphan_vertices > 0 {
        diags.push(Diagnostic::new(
            Level::Warning,
            "orphan-vertex",
            format!(
                "{} vertices lie on the plane of a dropped panel",
                stats.orphan_vertices
            ),
        ));
    }
    let mesh = PanelMesh {
        seeds,
        vertices,
        panels,
        edges,
        cuts: Vec::new(),
        spacing: 0.0,
        diagnostics: Vec::new(),
    };
    (mesh, stats, diags)
}

/// Every kept polygon (consumed) counter-clockwise seen from the normal: corners and their
/// leaving sides.
fn orient(polys: Vec<Vec<Corner>>, reverse: bool) -> Vec<Vec<Corner>> {
    polys
        .into_par_iter()
        .filter(|p| p.len() >= 3)
        .map(|p| {
            if !reverse {
                return p;
            }
            let m = p.len();
            (0..m)
                .map(|k| {
                    let c = p[m - 1 - k];
                    // side from c_{m-1-k} to c_{m-2-k} is the side leaving c_{m-2-k}.
                    let side = p[(2 * m - 2 - k) % m].side;
                    Corner { side, ..c }
                })
                .collect()
        })
        .collect()
}

/// One vertex per corner key, in key order, and each panel's vertex ids in corner order.
fn number_vertices(
    oriented: &[Vec<Corner>],
    kept: &[usize],
    panel_of: &[usize],
    stats: &mut AssemblyStats,
) -> (Vec<Vertex>, Vec<Vec<u32>>) {
    // Reserved up front: grown by doubling, the table's copies and fresh pages cost more than
    // the sort.
    let corners: usize = oriented.iter().map(Vec::len).sum();
    // Keys packed into two words each: a third of the table's size, and integer compares.
    let mut occ: Vec<(u64, u64, u32, u32)> = Vec::with_capacity(corners);
    for (p, poly) in oriented.iter().enumerate() {
        occ.extend(poly.iter().enumerate().map(|(k, c)| {
            let key = c.key.0;
            ((key >> 64) as u64, key as u64, p as u32, k as u32)
        }));
    }
    occ.par_sort_unstable();
    let mut vid_of: Vec<Vec<u32>> = oriented.iter().map(|p| vec![0; p.len()]).collect();
    // Interior vertices are shared by three corners: a third of the corners, plus the border.
    let mut vertices: Vec<Vertex> = Vec::with_capacity(occ.len() / 3 + oriented.len() / 8);
    let mut k = 0;
    while k < occ.len() {
        let key = (occ[k].0, occ[k].1);
        let (p0, c0) = (occ[k].2 as usize, occ[k].3 as usize);
        let id = vertices.len();
        vertices.push(vertex(id, &oriented[p0][c0], kept[p0], p0, panel_of, stats));
        while k < occ.len() && (occ[k].0, occ[k].1) == key {
            vid_of[occ[k].2 as usize][occ[k].3 as usize] = id as u32;
            k += 1;
        }
    }
    (vertices, vid_of)
}

/// The vertex `id` at `corner` of panel `p0` (seed `seed0`): its planes renumbered from seeds
/// to panels (a dropped panel's plane counts as `p0`'s own: an orphan), kind and flags.
fn vertex(
    id: usize,
    corner: &Corner,
    seed0: usize,
    p0: usize,
    panel_of: &[usize],
    stats: &mut AssemblyStats,
) -> Vertex {
    let raw = match corner.key.unpack() {
        VKey::Planes(r) | VKey::Own(_, r) => r,
        _ => [PlaneRef::Panel(seed0); 3],
    };
    let mut orphan = false;
    let mut planes = raw.map(|r| match r {
        PlaneRef::Panel(s) if panel_of[s] != usize::MAX => PlaneRef::Panel(panel_of[s]),
        PlaneRef::Panel(_) => {
            orphan = true;
            PlaneRef::Panel(p0)
        }
        c => c,
    });
    planes.sort_unstable();
    if orphan {
        stats.orphan_vertices += 1;
    }
    let cuts = planes
        .iter()
        .filter(|r| matches!(r, PlaneRef::Cut(_)))
        .count();
    let kind = match cuts {
        0 => VertexKind::Interior,
        1 => VertexKind::Boundary,
        _ => VertexKind::Corner,
    };
    let flags = [
        (FLAG_DEGENERATE, VertexFlag::Degenerate),
        (FLAG_FAR, VertexFlag::Far),
        (FLAG_LEAST_SQUARES, VertexFlag::LeastSquares),
    ]
    .into_iter()
    .filter(|&(bit, _)| corner.flags & bit != 0)
    .map(|(_, flag)| flag)
    .collect();
    Vertex {
        id,
        point: corner.point,
        kind,
        planes,
        flags,
    }
}

/// An edge before numbering: (panel, side, the other panel's side when two panels share it).
type EdgeRow = (u32, u32, Option<(u32, u32)>);

/// Sides → edge rows, sorted: side a→b of p paired with b→a of q; a side with no such partner
/// (on a cut, or a gap) is a row of its own.
fn edge_rows(vid_of: &[Vec<u32>]) -> Vec<EdgeRow> {
    let corners: usize = vid_of.iter().map(Vec::len).sum();
    let mut sides: Vec<(u32, u32, u32, u32)> = Vec::with_capacity(corners); // (lo, hi, panel, side)
    for (p, ids) in vid_of.iter().enumerate() {
        let m = ids.len();
        for s in 0..m {
            let (a, b) = (ids[s], ids[(s + 1) % m]);
            sides.push((a.min(b), a.max(b), p as u32, s as u32));
        }
    }
    sides.par_sort_unstable();
    let dir = |g: &(u32, u32, u32, u32)| vid_of[g.2 as usize][g.3 as usize];
    let mut rows: Vec<EdgeRow> = Vec::with_capacity(sides.len() / 2 + vid_of.len());
    for group in sides.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        if group.len() == 2 && group[0].2 != group[1].2 && dir(&group[0]) != dir(&group[1]) {
            let (a, b) = (group[0], group[1]);
            rows.push((a.2, a.3, Some((b.2, b.3))));
        } else {
            rows.extend(group.iter().map(|g| (g.2, g.3, None)));
        }
    }
    rows.par_sort_unstable();
    rows
}

/// What the edge table is made from: the panels' planes, vertex cycles and leaving sides.
struct Shell<'a> {
    tangents: &'a [Plane],
    kept: &'a [usize],
    vid_of: &'a [Vec<u32>],
    vertices: &'a [Vertex],
    leaving: &'a [Vec<Option<PlaneRef>>],
}

impl Shell<'_> {
    /// The edges, numbered in row order, and each panel's neighbour per side.
    fn edges(
        &self,
        rows: &[EdgeRow],
        stats: &mut AssemblyStats,
    ) -> (Vec<Edge>, Vec<Vec<Option<usize>>>) {
        let mut neighbours: Vec<Vec<Option<usize>>> =
            self.vid_of.iter().map(|p| vec![None; p.len()]).collect();
        let mut edges = Vec::with_capacity(rows.len());
        for (id, &(p, s, other)) in rows.iter().enumerate() {
            let (p, s) = (p as usize, s as usize);
            let ids = &self.vid_of[p];
            let (a, b) = (ids[s] as usize, ids[(s + 1) % ids.len()] as usize);
            let length = (self.vertices[b].point - self.vertices[a].point).length();
            let np = self.tangents[self.kept[p]].normal;
            let (panels, fold_deg) = match other {
                Some((q, t)) => {
                    let (q, t) = (q as usize, t as usize);
                    neighbours[p][s] = Some(q);
                    neighbours[q][t] = Some(p);
                    let nq = self.tangents[self.kept[q]].normal;
                    (
                        vec![p, q],
                        np.cross(nq).length().atan2(np.dot(nq)).to_degrees(),
                    )
                }
                None => {
                    if matches!(self.leaving[p][s], Some(PlaneRef::Panel(_))) {
                        stats.unmatched_sides += 1;
                    }
                    (vec![p], 0.0)
                }
            };
            edges.push(Edge {
                id,
                vertices: [a, b],
                panels,
                length,
                fold_deg,
            });
        }
        (edges, neighbours)
    }
}
