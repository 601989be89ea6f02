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
    let rows = edge_rows(&vid_of, vertices.len());
    let shell = Shell {
        tangents,
        kept: &kept,
        vid_of: &vid_of,
        vertices: &vertices,
        leaving: &leaving,
    };
    let (edges, neighbours) = shell.edges(&rows, &mut stats);
    drop(rows);
    let panels: Vec<Panel> = kept
        .par_iter()
        .zip(neighbours)
        .enumerate()
        .map(|(p, (&i, neighbours))| Panel {
            id: p,
            seed: seeds[i].id,
            plane: tangents[i],
            vertices: vid_of[p].iter().map(|&v| v as usize).collect(),
            neighbours,
            boundary: leaving[p]
                .iter()
                .any(|side| matches!(side, Some(PlaneRef::Cut(_)))),
        })
        .collect();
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
    // Keys packed into two words each: a third of the table's size, and integer compares.
    let mut occ: Vec<(u64, u64, u32, u32)> = oriented
        .par_iter()
        .enumerate()
        .flat_map_iter(|(p, poly)| {
            poly.iter().enumerate().map(move |(k, c)| {
                let key = c.key.0;
                ((key >> 64) as u64, key as u64, p as u32, k as u32)
            })
        })
        .collect();
    occ.par_sort_unstable();
    let key = |k: usize| (occ[k].0, occ[k].1);
    // The first corner of each vertex, in key order: vertex ids are positions in this list.
    let firsts: Vec<usize> = (0..occ.len())
        .into_par_iter()
        .filter(|&k| k == 0 || key(k) != key(k - 1))
        .collect();
    let (vertices, orphans): (Vec<Vertex>, Vec<bool>) = firsts
        .par_iter()
        .enumerate()
        .map(|(id, &k)| {
            let (p0, c0) = (occ[k].2 as usize, occ[k].3 as usize);
            vertex(id, &oriented[p0][c0], kept[p0], p0, panel_of)
        })
        .unzip();
    stats.orphan_vertices += orphans.into_iter().filter(|&o| o).count();
    let mut vid_of: Vec<Vec<u32>> = oriented.iter().map(|p| vec![0; p.len()]).collect();
    let mut id = 0;
    for (k, &(_, _, p, c)) in occ.iter().enumerate() {
        if id + 1 < firsts.len() && firsts[id + 1] == k {
            id += 1;
        }
        vid_of[p as usize][c as usize] = id as u32;
    }
    (vertices, vid_of)
}

/// The vertex `id` at `corner` of panel `p0` (seed `seed0`): its planes renumbered from seeds
/// to panels (a dropped panel's plane counts as `p0`'s own: an orphan), kind and flags; and
/// whether it is an orphan.
fn vertex(
    id: usize,
    corner: &Corner,
    seed0: usize,
    p0: usize,
    panel_of: &[usize],
) -> (Vertex, bool) {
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
    let vertex = Vertex {
        id,
        point: corner.point,
        kind,
        planes,
        flags,
    };
    (vertex, orphan)
}

/// An edge before numbering: (panel, side, the other panel's side when two panels share it).
type EdgeRow = (u32, u32, Option<(u32, u32)>);

/// Sides → edge rows, sorted: side a→b of p paired with b→a of q; a side with no such partner
/// (on a cut, or a gap) is a row of its own, and so is every side of a vertex pair that more
/// than two sides share.
///
/// Linear: the sides are bucketed by their lower vertex id (a counting sort, each bucket in
/// (panel, side) order), and each side finds its partner in its bucket, panel by panel in
/// parallel; the rows come out in (panel, side) order, each pair at its first side.
fn edge_rows(vid_of: &[Vec<u32>], vertex_count: usize) -> Vec<EdgeRow> {
    let ends = |ids: &[u32], s: usize| (ids[s], ids[(s + 1) % ids.len()]);
    let mut start = vec![0usize; vertex_count + 1];
    for ids in vid_of {
        for s in 0..ids.len() {
            let (a, b) = ends(ids, s);
            start[a.min(b) as usize + 1] += 1;
        }
    }
    for v in 0..vertex_count {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut bucket = vec![(0u32, 0u32, 0u32); start[vertex_count]]; // (hi, panel, side)
    for (p, ids) in vid_of.iter().enumerate() {
        for s in 0..ids.len() {
            let (a, b) = ends(ids, s);
            let lo = a.min(b) as usize;
            bucket[fill[lo]] = (a.max(b), p as u32, s as u32);
            fill[lo] += 1;
        }
    }
    drop(fill);
    let dir = |p: u32, s: u32| vid_of[p as usize][s as usize];
    // Side s of p and the one other side on its vertex pair, if there is exactly one and it
    // runs the other way in another panel.
    let partner = |p: u32, s: u32| {
        let (a, b) = ends(&vid_of[p as usize], s as usize);
        let (lo, hi) = (a.min(b) as usize, a.max(b));
        let mut same = bucket[start[lo]..start[lo + 1]]
            .iter()
            .filter(|g| g.0 == hi && (g.1, g.2) != (p, s));
        match (same.next(), same.next()) {
            (Some(&(_, q, t)), None) if p != q && dir(p, s) != dir(q, t) => Some((q, t)),
            _ => None,
        }
    };
    vid_of
        .par_iter()
        .enumerate()
        .flat_map_iter(|(p, ids)| {
            let p = p as u32;
            (0..ids.len() as u32).filter_map(move |s| {
                let other = partner(p, s);
                match other {
                    Some(o) if o < (p, s) => None,
                    _ => Some((p, s, other)),
                }
            })
        })
        .collect()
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
    /// The edges, numbered in row order (made in parallel), and each panel's neighbour per
    /// side.
    fn edges(
        &self,
        rows: &[EdgeRow],
        stats: &mut AssemblyStats,
    ) -> (Vec<Edge>, Vec<Vec<Option<usize>>>) {
        let edges = rows
            .par_iter()
            .enumerate()
            .map(|(id, &row)| self.edge(id, row))
            .collect();
        stats.unmatched_sides += rows
            .par_iter()
            .filter(|&&(p, s, other)| {
                other.is_none()
                    && matches!(
                        self.leaving[p as usize][s as usize],
                        Some(PlaneRef::Panel(_))
                    )
            })
            .count();
        let mut neighbours: Vec<Vec<Option<usize>>> =
            self.vid_of.iter().map(|p| vec![None; p.len()]).collect();
        for &(p, s, other) in rows {
            if let Some((q, t)) = other {
                neighbours[p as usize][s as usize] = Some(q as usize);
                neighbours[q as usize][t as usize] = Some(p as usize);
            }
        }
        (edges, neighbours)
    }

    /// Edge `id` of its row: side s of panel p, and the other panel's side if shared.
    fn edge(&self, id: usize, (p, s, other): EdgeRow) -> Edge {
        let (p, s) = (p as usize, s as usize);
        let ids = &self.vid_of[p];
        let (a, b) = (ids[s] as usize, ids[(s + 1) % ids.len()] as usize);
        let length = (self.vertices[b].point - self.vertices[a].point).length();
        let (panels, fold_deg) = match other {
            Some((q, _)) => {
                let q = q as usize;
                let np = self.tangents[self.kept[p]].normal;
                let nq = self.tangents[self.kept[q]].normal;
                (
                    vec![p, q],
                    np.cross(nq).length().atan2(np.dot(nq)).to_degrees(),
                )
            }
            None => (vec![p], 0.0),
        };
        Edge {
            id,
            vertices: [a, b],
            panels,
            length,
            fold_deg,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The rows by sorting, as the definition reads: sides grouped by vertex pair, a group of
    /// two opposite sides of different panels paired, rows in (panel, side) order.
    fn rows_by_sorting(vid_of: &[Vec<u32>]) -> Vec<EdgeRow> {
        let mut sides = Vec::new();
        for (p, ids) in vid_of.iter().enumerate() {
            for s in 0..ids.len() {
                let (a, b) = (ids[s], ids[(s + 1) % ids.len()]);
                sides.push((a.min(b), a.max(b), p as u32, s as u32));
            }
        }
        sides.sort_unstable();
        let dir = |g: &(u32, u32, u32, u32)| vid_of[g.2 as usize][g.3 as usize];
        let mut rows = Vec::new();
        for group in sides.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
            if group.len() == 2 && group[0].2 != group[1].2 && dir(&group[0]) != dir(&group[1]) {
                rows.push((group[0].2, group[0].3, Some((group[1].2, group[1].3))));
            } else {
                rows.extend(group.iter().map(|g| (g.2, g.3, None)));
            }
        }
        rows.sort_unstable();
        rows
    }

    #[test]
    fn two_triangles_share_one_edge() {
        // 0-1-2 and 2-1-3 share 1–2 in opposite directions; 1–2 of a third panel, same way as
        // the first, would make three sides on it and unpair them all.
        let two = vec![vec![0, 1, 2], vec![2, 1, 3]];
        let rows = edge_rows(&two, 4);
        assert_eq!(
            rows,
            vec![
                (0, 0, None),
                (0, 1, Some((1, 0))),
                (0, 2, None),
                (1, 1, None),
                (1, 2, None),
            ]
        );
        let three = vec![vec![0, 1, 2], vec![2, 1, 3], vec![1, 2, 4]];
        assert!(edge_rows(&three, 5).iter().all(|r| r.2.is_none()));
    }

    proptest! {
        /// Random cycles over a few vertices, so sides repeat in every way: shared
        /// oppositely, shared the same way, by three panels, within one panel.
        #[test]
        fn bucketed_rows_are_the_sorted_rows(
            vid_of in prop::collection::vec(prop::collection::vec(0u32..12, 3..7), 1..40)
        ) {
            prop_assert_eq!(edge_rows(&vid_of, 12), rows_by_sorting(&vid_of));
        }
    }
}
