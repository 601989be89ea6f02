//! One cut plane per border side of a panel, for the borders that follow the surface
//! ([`super::border`], docs/borders.md).
//!
//! Once every panel is clipped, [`finish_planes`] gives each border side of a panel its own
//! plane: through its two border vertices and, in sequence along the border, through the line in
//! which the previous panel's plane meets the mitre plane of the two panels. Every offset of the
//! two panels' planes meets that line, so the vertex's inner point is one point on both cut
//! planes and every plate's boundary side face is planar whatever its thickness. A border that
//! closes on itself (a region inside the domain) cannot satisfy that at its last junction in
//! general: there the two planes differ by the border's twist, reported.

use super::border::Border;
use super::mesh::{CutPlane, PlaneRef};
use super::tpi::{Corner, PackedKey, VKey};
use crate::geom::Plane;
use crate::surface::Surface;
use glam::DVec3;
use std::collections::HashMap;

/// Below this |sin| between a plane's normal and the mitre plane's normal the two planes are
/// parallel (the panels are coplanar there) and the junction line is undefined: the next cut
/// plane is then built on its own, containing the surface normal.
const JUNCTION_PARALLEL_SIN: f64 = 1e-9;

/// What [`finish_planes`] measured.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct BorderStats {
    /// Border sides with their own cut plane.
    pub sides: usize,
    /// The largest angle between a border side's cut plane and the surface normal at its
    /// middle, degrees: how far the sequence of shared junction lines tilts the cuts away from
    /// the ideal "ruled" border.
    pub max_tilt_deg: f64,
    /// The largest angle at which a closed border's last junction misses its first, degrees
    /// (0 for open borders): the last plate's boundary side face is out of plane by about
    /// this angle times the thickness there.
    pub max_closing_deg: f64,
}

/// One panel side on a normal border, before it has its plane.
struct BorderSide {
    border: usize,
    panel: usize,
    corner: usize,
    start: PackedKey,
    end: PackedKey,
    from: DVec3,
    to: DVec3,
}

/// Gives every border side of a panel its cut plane: the cut refs `Cut(first + b)` that the
/// clipping left for normal border `b` become real cut planes, appended after `first`, and
/// every corner key and side naming them names the plane instead. Returns the new planes.
pub(crate) fn finish_planes(
    surface: &dyn Surface,
    borders: &[Border],
    first: usize,
    panel_normals: &[DVec3],
    polys: &mut [Vec<Corner>],
) -> (Vec<CutPlane>, BorderStats) {
    let mut sides = Vec::new();
    for (panel, poly) in polys.iter().enumerate() {
        let m = poly.len();
        for (corner, c) in poly.iter().enumerate() {
            if let Some(PlaneRef::Cut(r)) = c.side {
                if r >= first {
                    let next = &poly[(corner + 1) % m];
                    sides.push(BorderSide {
                        border: r - first,
                        panel,
                        corner,
                        start: c.key,
                        end: next.key,
                        from: c.point,
                        to: next.point,
                    });
                }
            }
        }
    }
    let mut stats = BorderStats {
        sides: sides.len(),
        ..BorderStats::default()
    };
    let mut planes: Vec<CutPlane> = Vec::with_capacity(sides.len());
    let mut plane_of = vec![usize::MAX; sides.len()];
    for (b, border) in borders.iter().enumerate() {
        let mine: Vec<usize> = (0..sides.len()).filter(|&s| sides[s].border == b).collect();
        for chain in chains(&sides, &mine) {
            let built = chain_planes(surface, border, &sides, &chain, panel_normals);
            stats.max_tilt_deg = stats.max_tilt_deg.max(built.max_tilt_deg);
            if chain.closed {
                stats.max_closing_deg = stats.max_closing_deg.max(built.closing_deg);
            }
            for (&s, plane) in chain.sides.iter().zip(built.planes) {
                plane_of[s] = first + planes.len();
                planes.push(CutPlane {
                    side: border.side.name().to_string(),
                    plane,
                });
            }
        }
    }
    rename(polys, &sides, &plane_of, first);
    (planes, stats)
}

/// A run of border sides joined end to start, in order along the border.
struct Chain {
    sides: Vec<usize>,
    closed: bool,
}

/// The border sides `mine` (indices into `sides`) as chains: each side is followed by the one
/// that starts where it ends. Open chains first (from the sides nothing leads to), then loops;
/// both in the order of their first side.
fn chains(sides: &[BorderSide], mine: &[usize]) -> Vec<Chain> {
    let by_start: HashMap<PackedKey, usize> = mine.iter().map(|&s| (sides[s].start, s)).collect();
    let led_to: std::collections::HashSet<PackedKey> = mine.iter().map(|&s| sides[s].end).collect();
    let next = |s: usize| {
        by_start
            .get(&sides[s].end)
            .copied()
            .filter(|&n| sides[n].panel != sides[s].panel)
    };
    let mut seen = vec![false; sides.len()];
    let mut out = Vec::new();
    let heads = mine
        .iter()
        .copied()
        .filter(|&s| !led_to.contains(&sides[s].start));
    for (head, open) in heads
        .map(|s| (s, true))
        .chain(mine.iter().map(|&s| (s, false)))
    {
        if seen[head] {
            continue;
        }
        let mut chain = vec![head];
        seen[head] = true;
        let mut closed = false;
        let mut at = head;
        while let Some(n) = next(at) {
            if n == head {
                closed = !open;
                break;
            }
            if seen[n] {
                break;
            }
            seen[n] = true;
            chain.push(n);
            at = n;
        }
        out.push(Chain {
            sides: chain,
            closed,
        });
    }
    out
}

/// The planes of one chain and what they cost.
struct ChainPlanes {
    planes: Vec<Plane>,
    max_tilt_deg: f64,
    closing_deg: f64,
}

/// The planes of a chain of border sides. An open chain starts from its middle side's ideal
/// plane (through both its vertices, containing the mean surface normal at them) and is built
/// outwards both ways; a loop starts from its first side and goes round.
fn chain_planes(
    surface: &dyn Surface,
    border: &Border,
    sides: &[BorderSide],
    chain: &Chain,
    panel_normals: &[DVec3],
) -> ChainPlanes {
    let (closed, chain) = (chain.closed, &chain.sides);
    let m = chain.len();
    let foot = |x: DVec3| border.curve.foot(surface, x);
    let outward_at = |s: &BorderSide| foot(s.from.lerp(s.to, 0.5)).map(|f| (f.outward, f.normal));
    let orient = |normal: DVec3, s: &BorderSide| {
        let out = outward_at(s).map(|o| o.0).unwrap_or(normal);
        let n = if normal.dot(out) < 0.0 {
            -normal
        } else {
            normal
        };
        Plane::through(s.from, n)
    };
    let ideal = |s: &BorderSide| {
        let mean = [s.from, s.to]
            .iter()
            .filter_map(|&x| foot(x))
            .map(|f| f.normal)
            .fold(DVec3::ZERO, |acc, n| {
                if acc.dot(n) < 0.0 {
                    acc - n
                } else {
                    acc + n
                }
            });
        let n = (s.to - s.from).cross(mean).normalize_or_zero();
        let n = if n == DVec3::ZERO {
            outward_at(s).map(|o| o.0).unwrap_or(DVec3::X)
        } else {
            n
        };
        orient(n, s)
    };
    // The plane of side `to` sharing the junction line of `from`'s plane at their common
    // vertex `at`: the line where `from`'s plane meets the two panels' mitre plane.
    let follow = |from: &Plane, pf: usize, to: &BorderSide, at: DVec3, other: DVec3| {
        let mitre = (panel_normals[pf] - panel_normals[to.panel]).normalize_or_zero();
        let line = from.normal.cross(mitre);
        if !(line.length() > JUNCTION_PARALLEL_SIN) {
            return ideal(to);
        }
        let n = (other - at).cross(line).normalize_or_zero();
        if n == DVec3::ZERO {
            return ideal(to);
        }
        orient(n, to)
    };
    let mut planes = vec![Plane::through(DVec3::ZERO, DVec3::Z); m];
    let start = if closed { 0 } else { m / 2 };
    planes[start] = ideal(&sides[chain[start]]);
    for k in start + 1..m {
        let (prev, s) = (&sides[chain[k - 1]], &sides[chain[k]]);
        planes[k] = follow(&planes[k - 1], prev.panel, s, s.from, s.to);
    }
    for k in (0..start).rev() {
        let (next, s) = (&sides[chain[k + 1]], &sides[chain[k]]);
        planes[k] = follow(&planes[k + 1], next.panel, s, s.to, s.from);
    }
    let angle = |a: DVec3, b: DVec3| a.cross(b).length().atan2(a.dot(b)).to_degrees();
    let max_tilt_deg = chain
        .iter()
        .zip(&planes)
        .filter_map(|(&s, p)| outward_at(&sides[s]).map(|(_, n)| (90.0 - angle(p.normal, n)).abs()))
        .fold(0.0_f64, f64::max);
    let closing_deg = if closed {
        let (last, first) = (&sides[chain[m - 1]], &sides[chain[0]]);
        let reached = follow(&planes[m - 1], last.panel, first, first.from, first.to);
        angle(reached.normal, planes[0].normal)
    } else {
        0.0
    };
    ChainPlanes {
        planes,
        max_tilt_deg,
        closing_deg,
    }
}

/// Renames the placeholder cut refs `Cut(first + b)` of the clipped polygons: a side names its
/// own plane, a corner names the plane of the border side that starts there (else of the one
/// that ends there). Both panels at a junction rename its key alike, so it stays one vertex.
fn rename(polys: &mut [Vec<Corner>], sides: &[BorderSide], plane_of: &[usize], first: usize) {
    let mut at: HashMap<(PackedKey, usize), usize> = HashMap::new();
    for (s, side) in sides.iter().enumerate() {
        at.insert((side.start, side.border), plane_of[s]);
    }
    for (s, side) in sides.iter().enumerate() {
        at.entry((side.end, side.border)).or_insert(plane_of[s]);
    }
    for (s, side) in sides.iter().enumerate() {
        polys[side.panel][side.corner].side = Some(PlaneRef::Cut(plane_of[s]));
    }
    for poly in polys.iter_mut() {
        for c in poly.iter_mut() {
            let VKey::Planes(refs) = c.key.unpack() else {
                continue;
            };
            if !refs
                .iter()
                .any(|r| matches!(r, PlaneRef::Cut(x) if *x >= first))
            {
                continue;
            }
            let key = c.key;
            let mut renamed = refs.map(|r| match r {
                PlaneRef::Cut(x) if x >= first => at
                    .get(&(key, x - first))
                    .map(|&p| PlaneRef::Cut(p))
                    .unwrap_or(r),
                r => r,
            });
            renamed.sort_unstable();
            c.key = VKey::Planes(renamed).packed();
        }
    }
}
