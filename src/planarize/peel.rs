//! Peeling hull slivers off the neighbour triangulation before the panels are built.
//!
//! A global triangulation covers the convex hull of the seeds in uv. Along a border of
//! jittered seeds that hull is nearly straight, so it is lined with slivers: triangles (a, b, c)
//! on a hull edge a–b whose third seed c lies just inside the edge. Their TPI vertex
//! τa ∩ τb ∩ τc is far from the seeds (the three planes meet at a grazing angle). On an
//! elliptic surface it lies outside the border and is cut away; on a saddle the indefinite
//! second fundamental form puts it on the *inner* side, often across the whole domain, and the
//! panels of a, b and c run out to it and come back clockwise or self-intersecting. The flip
//! passes cannot help: they only flip interior edges. (The `untangle` pass peels too, where
//! taking a hull triangle out makes a bad panel good; here it is the flagged vertex that
//! decides.)
//!
//! Such a triangle is not needed to close the shell: without it, c becomes a hull seed, its
//! fan opens and is closed by the rays of the new hull edges a–c and c–b, which run along the
//! same lines τa ∩ τc, τc ∩ τb as the sliver's inner dual edges and meet the cut planes in the
//! same boundary vertices wherever the sliver's vertex lay outside the cuts. So every hull
//! triangle whose TPI vertex is flagged (far or degenerate) is removed, repeatedly, as long as
//! the triangulation stays a disk: the third seed must be interior (else it would become a
//! pinch point with two gaps) and the two hull seeds must keep another triangle.

use rayon::prelude::*;

/// Directed edges by their start seed, in flat arrays: the triangle owning each directed
/// edge a → b (a triangulation has each directed edge once), removable.
struct Owners {
    /// `start[a]..start[a + 1]` indexes the edges leaving a.
    start: Vec<usize>,
    /// (b, triangle) per directed edge; the triangle is `NONE` once removed.
    edges: Vec<(usize, usize)>,
}

const NONE: usize = usize::MAX;

impl Owners {
    fn new(n: usize, tris: &[[usize; 3]]) -> Owners {
        let start = super::tpi::corner_offsets(n, tris);
        let mut fill = start.clone();
        let mut edges = vec![(NONE, NONE); 3 * tris.len()];
        for (t, tri) in tris.iter().enumerate() {
            for k in 0..3 {
                let a = tri[k];
                edges[fill[a]] = (tri[(k + 1) % 3], t);
                fill[a] += 1;
            }
        }
        Owners { start, edges }
    }

    /// The triangle owning a → b, if it is still there.
    fn get(&self, a: usize, b: usize) -> Option<usize> {
        self.edges[self.start[a]..self.start[a + 1]]
            .iter()
            .find(|&&(to, t)| to == b && t != NONE)
            .map(|&(_, t)| t)
    }

    fn remove(&mut self, a: usize, b: usize) {
        if let Some(e) = self.edges[self.start[a]..self.start[a + 1]]
            .iter_mut()
            .find(|(to, t)| *to == b && *t != NONE)
        {
            e.1 = NONE;
        }
    }

    fn is_hull(&self, a: usize, b: usize) -> bool {
        self.get(b, a).is_none()
    }
}

/// Which triangles to keep after peeling: `bad[t]` says triangle t's TPI vertex is unusable.
/// Deterministic (triangles are visited in index order, round by round).
pub(crate) fn peel_hull(n: usize, tris: &[[usize; 3]], bad: &[bool]) -> Vec<bool> {
    let mut keep = vec![true; tris.len()];
    if !bad.contains(&true) {
        return keep;
    }
    let mut owner = Owners::new(n, tris);
    // A seed's triangles: one directed edge leaves it in each.
    let mut count: Vec<usize> = owner.start.windows(2).map(|w| w[1] - w[0]).collect();
    let hull_edges: Vec<(usize, usize, usize)> = (0..tris.len())
        .into_par_iter()
        .flat_map_iter(|t| {
            let owner = &owner;
            (0..3).filter_map(move |k| {
                let (a, b) = (tris[t][k], tris[t][(k + 1) % 3]);
                owner.is_hull(a, b).then_some((t, a, b))
            })
        })
        .collect();
    let mut on_hull = vec![false; n];
    let mut queue: Vec<usize> = Vec::with_capacity(hull_edges.len());
    for (t, a, b) in hull_edges {
        on_hull[a] = true;
        on_hull[b] = true;
        queue.push(t);
    }
    while !queue.is_empty() {
        queue.sort_unstable();
        queue.dedup();
        let mut next = Vec::new();
        for t in std::mem::take(&mut queue) {
            if !keep[t] || !bad[t] {
                continue;
            }
            let tri = tris[t];
            let hull: Vec<usize> = (0..3)
                .filter(|&k| owner.is_hull(tri[k], tri[(k + 1) % 3]))
                .collect();
            let [k] = hull[..] else { continue };
            let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
            if on_hull[c] || count[a] < 2 || count[b] < 2 {
                continue;
            }
            keep[t] = false;
            for j in 0..3 {
                owner.remove(tri[j], tri[(j + 1) % 3]);
                count[tri[j]] -= 1;
            }
            on_hull[c] = true;
            // The triangles behind the new hull edges: they own a → c and c → b.
            for (x, y) in [(a, c), (c, b)] {
                if let Some(u) = owner.get(x, y) {
                    next.push(u);
                }
            }
        }
        queue = next;
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fan of four triangles over a nearly straight bottom row 0, 1, 2 (1 just above 0–2):
    /// the sliver (0, 2, 1) peels, the others stay.
    #[test]
    fn a_bad_hull_sliver_is_peeled_and_the_rest_stays_a_disk() {
        // Seeds: 0 (0,0), 1 (1, 0.01), 2 (2, 0), 3 (1, 1).
        let tris = [[0, 2, 1], [0, 1, 3], [1, 2, 3]];
        let keep = peel_hull(4, &tris, &[true, false, false]);
        assert_eq!(keep, vec![false, true, true]);
        // Not when it is good.
        assert_eq!(peel_hull(4, &tris, &[false; 3]), vec![true; 3]);
        // The outer triangles are ears or would strand a seed: never peeled.
        let keep = peel_hull(4, &tris, &[true; 3]);
        assert_eq!(keep, vec![false, true, true]);
    }

    #[test]
    fn a_third_seed_on_the_hull_is_not_pinched() {
        // Square 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1) with centre 4: every hull triangle's
        // third seed (4) is interior, but after one peel 4 is on the hull and the rest stay.
        let tris = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]];
        let keep = peel_hull(5, &tris, &[true; 4]);
        assert_eq!(keep.iter().filter(|&&k| !k).count(), 1);
        assert!(!keep[0]);
    }
}
