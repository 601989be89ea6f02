//! Per-seed fans and rings, triangle adjacency and the hull of a [`Triangulation`], in flat
//! arrays built in O(n): what the TPI vertices, panels and boundary rays are read from.

use super::Triangulation;

const NONE: usize = usize::MAX;

/// Adjacency of a triangulation (see [`Triangulation::adjacency`]).
///
/// Edge `e` of triangle `t` runs from `triangles[t][e]` to `triangles[t][(e + 1) % 3]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Adjacency {
    /// For each triangle and edge: the triangle across it, `None` on the hull.
    pub across: Vec<[Option<usize>; 3]>,
    /// `fan[fan_start[s]..fan_start[s + 1]]`: the triangles around seed s, counter-clockwise
    /// in uv. For a hull seed the fan starts at the triangle holding its outgoing hull edge.
    pub fan_start: Vec<usize>,
    /// See `fan_start`.
    pub fan: Vec<usize>,
    /// `ring[ring_start[s]..ring_start[s + 1]]`: the neighbours of seed s counter-clockwise:
    /// fan triangle j is (s, ring[j], ring[j + 1]) (cyclic for interior seeds). A hull seed's
    /// ring has one more entry than its fan: it runs from its hull successor to its hull
    /// predecessor.
    pub ring_start: Vec<usize>,
    /// See `ring_start`.
    pub ring: Vec<usize>,
    /// Whether each seed is on the hull (its fan is open).
    pub on_hull: Vec<bool>,
    /// Hull edges [a, b] in counter-clockwise order (the triangles on their left); empty if no
    /// triangles.
    pub hull: Vec<[usize; 2]>,
}

impl Adjacency {
    /// The triangles around `seed`, counter-clockwise.
    pub fn fan(&self, seed: usize) -> &[usize] {
        &self.fan[self.fan_start[seed]..self.fan_start[seed + 1]]
    }

    /// The neighbours of `seed`, counter-clockwise (see [`Adjacency::ring_start`]).
    pub fn ring(&self, seed: usize) -> &[usize] {
        &self.ring[self.ring_start[seed]..self.ring_start[seed + 1]]
    }

    /// Whether `seed` is on the hull.
    pub fn is_on_hull(&self, seed: usize) -> bool {
        self.on_hull[seed]
    }

    pub(super) fn new(tri: &Triangulation, n: usize) -> Result<Adjacency, String> {
        let t = &tri.triangles;
        let he = t.len() * 3;
        let from = |h: usize| t[h / 3][h % 3];
        let to = |h: usize| t[h / 3][(h % 3 + 1) % 3];
        // Outgoing half-edges per seed (CSR).
        let mut out_start = vec![0usize; n + 1];
        for tr in t {
            for &s in tr {
                if s >= n {
                    return Err(format!("triangle {tr:?} indexes past {n} seeds"));
                }
                out_start[s + 1] += 1;
            }
        }
        for s in 0..n {
            out_start[s + 1] += out_start[s];
        }
        let mut fill = out_start.clone();
        let mut out = vec![0usize; he];
        for h in 0..he {
            let s = from(h);
            out[fill[s]] = h;
            fill[s] += 1;
        }
        // Twins: scan the outgoing half-edges of the head for the reverse.
        let mut twin = vec![NONE; he];
        for (h, slot) in twin.iter_mut().enumerate() {
            let (a, b) = (from(h), to(h));
            let mut found = NONE;
            for &g in &out[out_start[b]..out_start[b + 1]] {
                if to(g) == a {
                    if found != NONE {
                        return Err(format!("edge {b}→{a} is used by two triangles"));
                    }
                    found = g;
                }
            }
            for &g in &out[out_start[a]..out_start[a + 1]] {
                if g != h && to(g) == b {
                    return Err(format!("edge {a}→{b} is used twice in the same direction"));
                }
            }
            *slot = found;
        }
        let across = (0..t.len())
            .map(|k| {
                let mut a = [None; 3];
                for (e, slot) in a.iter_mut().enumerate() {
                    let g = twin[3 * k + e];
                    if g != NONE {
                        *slot = Some(g / 3);
                    }
                }
                a
            })
            .collect();
        // Fans: start at the outgoing hull edge if any, rotate ccw via twin(prev(h)).
        let prev = |h: usize| 3 * (h / 3) + (h % 3 + 2) % 3;
        let mut fan_start = Vec::with_capacity(n + 1);
        let mut ring_start = Vec::with_capacity(n + 1);
        let mut fan = Vec::with_capacity(he);
        let mut ring = Vec::with_capacity(he + n);
        let mut on_hull = vec![false; n];
        let mut hull_next = vec![NONE; n];
        for s in 0..n {
            fan_start.push(fan.len());
            ring_start.push(ring.len());
            let outs = &out[out_start[s]..out_start[s + 1]];
            if outs.is_empty() {
                continue;
            }
            let hull_out: Vec<usize> = outs.iter().copied().filter(|&h| twin[h] == NONE).collect();
            if hull_out.len() > 1 {
                return Err(format!(
                    "seed {s} is on the hull more than once (a pinched fan)"
                ));
            }
            let start = hull_out.first().copied().unwrap_or(outs[0]);
            on_hull[s] = !hull_out.is_empty();
            if let Some(&h) = hull_out.first() {
                hull_next[s] = to(h);
            }
            let mut h = start;
            loop {
                fan.push(h / 3);
                ring.push(to(h));
                let p = prev(h);
                let g = twin[p];
                if g == NONE {
                    ring.push(from(p));
                    break;
                }
                if g == start {
                    break;
                }
                h = g;
                if fan.len() - fan_start[s] > outs.len() {
                    return Err(format!("seed {s}: its fan does not close"));
                }
            }
            if fan.len() - fan_start[s] != outs.len() {
                return Err(format!(
                    "seed {s}: its {} triangles form more than one fan",
                    outs.len()
                ));
            }
        }
        fan_start.push(fan.len());
        ring_start.push(ring.len());
        let mut hull = Vec::new();
        if let Some(first) = (0..n).find(|&s| hull_next[s] != NONE) {
            let mut a = first;
            loop {
                let b = hull_next[a];
                hull.push([a, b]);
                if b == NONE || b == first || hull.len() > n {
                    break;
                }
                a = b;
            }
            let hull_count = on_hull.iter().filter(|&&h| h).count();
            if hull.last().map(|e| e[1]) != Some(first) || hull.len() != hull_count {
                return Err("the hull is not one closed loop".to_string());
            }
        }
        Ok(Adjacency {
            across,
            fan_start,
            fan,
            ring_start,
            ring,
            on_hull,
            hull,
        })
    }
}
