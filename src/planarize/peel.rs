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

/// The directed edges at the seeds of the flagged triangles, in flat arrays: every query of
/// the peel starts at such a seed (a peeled triangle is flagged, and its hull test, its
/// removal and the triangles it uncovers all start at its own corners), so the rest of a
/// large triangulation is never listed.
struct Owners {
    /// Each seed's place in `start`, [`NONE`] for a seed of no flagged triangle.
    slot: Vec<usize>,
    /// `start[i]..start[i + 1]` indexes the edges leaving the seed in slot i.
    start: Vec<usize>,
    /// (b, the seed before a, triangle) per directed edge a → b; the triangle is `NONE` once
    /// removed.
    edges: Vec<(usize, usize, usize)>,
}

const NONE: usize = usize::MAX;

impl Owners {
    fn new(n: usize, tris: &[[usize; 3]], bad: &[bool]) -> Owners {
        let mut slot = vec![NONE; n];
        let mut listed = 0;
        for (tri, _) in tris.iter().zip(bad).filter(|(_, &b)| b) {
            for &a in tri {
                if slot[a] == NONE {
                    slot[a] = listed;
                    listed += 1;
                }
            }
        }
        // (slot, b, c, t) for each corner a of a triangle (a, b, c), in triangle order.
        let corners: Vec<(usize, usize, usize, usize)> = (0..tris.len())
            .into_par_iter()
            .flat_map_iter(|t| {
                let (tri, slot) = (tris[t], &slot);
                (0..3).filter_map(move |k| {
                    let i = slot[tri[k]];
                    (i != NONE).then_some((i, tri[(k + 1) % 3], tri[(k + 2) % 3], t))
                })
            })
            .collect();
        let mut start = vec![0usize; listed + 1];
        for c in &corners {
            start[c.0 + 1] += 1;
        }
        for i in 0..listed {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut edges = vec![(NONE, NONE, NONE); corners.len()];
        for (i, b, c, t) in corners {
            edges[fill[i]] = (b, c, t);
            fill[i] += 1;
        }
        Owners { slot, start, edges }
    }

    /// The edges leaving `a` (none for a seed of no flagged triangle).
    fn at(&self, a: usize) -> &[(usize, usize, usize)] {
        match self.slot[a] {
            NONE => &[],
            i => &self.edges[self.start[i]..self.start[i + 1]],
        }
    }

    /// How many triangles are still at `a`.
    fn triangles_at(&self, a: usize) -> usize {
        self.at(a).iter().filter(|e| e.2 != NONE).count()
    }

    /// The triangle owning a → b, if it is still there.
    fn get(&self, a: usize, b: usize) -> Option<usize> {
        self.at(a)
            .iter()
            .find(|e| e.0 == b && e.2 != NONE)
            .map(|e| e.2)
    }

    fn remove(&mut self, a: usize, b: usize) {
        let i = self.slot[a];
        if i == NONE {
            return;
        }
        if let Some(e) = self.edges[self.start[i]..self.start[i + 1]]
            .iter_mut()
            .find(|e| e.0 == b && e.2 != NONE)
        {
            e.2 = NONE;
        }
    }

    fn is_hull(&self, a: usize, b: usize) -> bool {
        self.get(b, a).is_none()
    }

    /// Whether listed seed `a` has a hull side in the whole triangulation: an edge a → b
    /// with no b → a (no triangle at a has b before a) or an edge c → a with no a → c. Read
    /// off a's own triangles alone.
    fn on_hull(&self, a: usize) -> bool {
        let es = self.at(a);
        es.iter().any(|e| !es.iter().any(|f| f.1 == e.0))
            || es.iter().any(|e| !es.iter().any(|f| f.0 == e.1))
    }
}

/// Which triangles to keep after peeling: `bad[t]` says triangle t's TPI vertex is unusable.
/// Deterministic (triangles are visited in index order, round by round).
pub(crate) fn peel_hull(n: usize, tris: &[[usize; 3]], bad: &[bool]) -> Vec<bool> {
    let mut keep = vec![true; tris.len()];
    if !bad.contains(&true) {
        return keep;
    }
    let mut owner = Owners::new(n, tris, bad);
    let mut on_hull: Vec<bool> = (0..n).map(|a| owner.on_hull(a)).collect();
    // Only flagged triangles are ever peeled: the hull ones start the queue.
    let mut queue: Vec<usize> = (0..tris.len())
        .filter(|&t| bad[t] && (0..3).any(|k| owner.is_hull(tris[t][k], tris[t][(k + 1) % 3])))
        .collect();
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
            if on_hull[c] || owner.triangles_at(a) < 2 || owner.triangles_at(b) < 2 {
                continue;
            }
            keep[t] = false;
            for j in 0..3 {
                owner.remove(tri[j], tri[(j + 1) % 3]);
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

    /// Hull sides of a triangle list: a → b with no b → a.
    fn hull_sides(tris: &[[usize; 3]]) -> std::collections::BTreeSet<(usize, usize)> {
        let sides: std::collections::BTreeSet<(usize, usize)> = tris
            .iter()
            .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
            .collect();
        sides
            .iter()
            .copied()
            .filter(|&(a, b)| !sides.contains(&(b, a)))
            .collect()
    }

    proptest::proptest! {
        /// Over random Delaunay triangulations with random flagged triangles: only flagged
        /// triangles go, the rest is still a disk (every seed kept, one fan each, Euler), and
        /// no flagged triangle is left that could go (one hull side, both hull seeds in
        /// another triangle, the third seed interior).
        #[test]
        fn peeling_leaves_a_disk_and_no_peelable_flagged_triangle(
            pts in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0), 20..150),
            flags in proptest::collection::vec(proptest::bool::weighted(0.6), 400),
        ) {
            use spade::{DelaunayTriangulation, Point2, Triangulation as _};
            let uv: Vec<glam::DVec2> = pts.iter().map(|&(x, y)| glam::DVec2::new(x, y)).collect();
            let sites: Vec<Point2<f64>> = pts.iter().map(|&(x, y)| Point2::new(x, y)).collect();
            let Ok(dt) = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(sites) else {
                return Ok(());
            };
            if dt.num_vertices() < uv.len() || dt.num_inner_faces() == 0 {
                return Ok(());
            }
            let tris: Vec<[usize; 3]> = dt
                .inner_faces()
                .map(|f| f.vertices().map(|v| v.fix().index()))
                .collect();
            let bad: Vec<bool> = (0..tris.len()).map(|t| flags[t % flags.len()]).collect();
            let keep = peel_hull(uv.len(), &tris, &bad);
            for t in 0..tris.len() {
                proptest::prop_assert!(keep[t] || bad[t], "good triangle {} peeled", t);
            }
            let kept: Vec<[usize; 3]> = (0..tris.len()).filter(|&t| keep[t]).map(|t| tris[t]).collect();
            let disk = crate::planarize::Triangulation { triangles: kept.clone() }.sanity_check(&uv);
            proptest::prop_assert!(disk.is_ok(), "{:?}", disk);
            let hull = hull_sides(&kept);
            let on_hull = |s: usize| hull.iter().any(|&(a, b)| a == s || b == s);
            let at = |s: usize| kept.iter().filter(|t| t.contains(&s)).count();
            for (t, tri) in tris.iter().enumerate().filter(|&(t, _)| keep[t] && bad[t]) {
                let sides: Vec<usize> = (0..3)
                    .filter(|&k| hull.contains(&(tri[k], tri[(k + 1) % 3])))
                    .collect();
                if let [k] = sides[..] {
                    let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
                    proptest::prop_assert!(
                        on_hull(c) || at(a) < 2 || at(b) < 2,
                        "flagged triangle {} could still go", t
                    );
                }
            }
        }
    }
}
