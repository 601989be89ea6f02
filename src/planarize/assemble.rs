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
    // Orient every kept polygon ccw seen from the normal: corners and their leaving sides.
    // The polygons are consumed: a large shell's corners are not held twice.
    let oriented: Vec<Vec<Corner>> = polys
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
        .collect();
    // Vertex ids: one per key, in key order.
    let mut occ: Vec<(VKey, u32, u32)> = oriented
        .iter()
        .enumerate()
        .flat_map(|(p, poly)| {
            poly.iter()
                .enumerate()
                .map(move |(k, c)| (c.key, p as u32, k as u32))
        })
        .collect();
    occ.par_sort_unstable();
    let mut vid_of: Vec<Vec<usize>> = oriented.iter().map(|p| vec![0; p.len()]).collect();
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut k = 0;
    while k < occ.len() {
        let key = occ[k].0;
        let (p0, c0) = (occ[k].1 as usize, occ[k].2 as usize);
        let corner = oriented[p0][c0];
        let id = vertices.len();
        let raw = match key {
            VKey::Planes(r) | VKey::Own(_, r) => r,
            _ => [PlaneRef::Panel(kept[p0]); 3],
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
        let mut flags = Vec::new();
        if corner.flags & FLAG_DEGENERATE != 0 {
            flags.push(VertexFlag::Degenerate);
        }
        if corner.flags & FLAG_FAR != 0 {
            flags.push(VertexFlag::Far);
        }
        if corner.flags & FLAG_LEAST_SQUARES != 0 {
            flags.push(VertexFlag::LeastSquares);
        }
        vertices.push(Vertex {
            id,
            point: corner.point,
            kind,
            planes,
            flags,
        });
        while k < occ.len() && occ[k].0 == key {
            vid_of[occ[k].1 as usize][occ[k].2 as usize] = id;
            k += 1;
        }
    }
    // Sides → edges: pair (a→b in p) with (b→a in q).
    let mut sides: Vec<(usize, usize, usize, usize)> = Vec::new(); // (lo, hi, panel, side)
    for (p, ids) in vid_of.iter().enumerate() {
        let m = ids.len();
        for s in 0..m {
            let (a, b) = (ids[s], ids[(s + 1) % m]);
            sides.push((a.min(b), a.max(b), p, s));
        }
    }
    sides.par_sort_unstable();
    type EdgeRow = (usize, usize, Option<(usize, usize)>); // (panel, side, other panel's side)
    let mut edge_list: Vec<EdgeRow> = Vec::new();
    let mut k = 0;
    while k < sides.len() {
        let mut e = k + 1;
        while e < sides.len() && sides[e].0 == sides[k].0 && sides[e].1 == sides[k].1 {
            e += 1;
        }
        let group = &sides[k..e];
        let dir = |g: &(usize, usize, usize, usize)| vid_of[g.2][g.3];
        if group.len() == 2 && group[0].2 != group[1].2 && dir(&group[0]) != dir(&group[1]) {
            let (a, b) = (group[0], group[1]);
            edge_list.push((a.2, a.3, Some((b.2, b.3))));
        } else {
            for g in group {
                edge_list.push((g.2, g.3, None));
            }
        }
        k = e;
    }
    edge_list.par_sort_unstable();
    let panel_count = oriented.len();
    let mut neighbours: Vec<Vec<Option<usize>>> =
        oriented.iter().map(|p| vec![None; p.len()]).collect();
    let mut edges = Vec::with_capacity(edge_list.len());
    for (id, &(p, s, other)) in edge_list.iter().enumerate() {
        let ids = &vid_of[p];
        let (a, b) = (ids[s], ids[(s + 1) % ids.len()]);
        let length = (vertices[b].point - vertices[a].point).length();
        let np = tangents[kept[p]].normal;
        let (panels, fold_deg) = match other {
            Some((q, t)) => {
                neighbours[p][s] = Some(q);
                neighbours[q][t] = Some(p);
                let nq = tangents[kept[q]].normal;
                (
                    vec![p, q],
                    np.cross(nq).length().atan2(np.dot(nq)).to_degrees(),
                )
            }
            None => {
                if matches!(oriented[p][s].side, Some(PlaneRef::Panel(_))) {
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
    let mut panels = Vec::with_capacity(panel_count);
    for (p, &i) in kept.iter().enumerate() {
        let boundary = oriented[p]
            .iter()
            .any(|c| matches!(c.side, Some(PlaneRef::Cut(_))));
        panels.push(Panel {
            id: p,
            seed: seeds[i].id,
            plane: tangents[i],
            vertices: vid_of[p].clone(),
            neighbours: std::mem::take(&mut neighbours[p]),
            boundary,
        });
    }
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
