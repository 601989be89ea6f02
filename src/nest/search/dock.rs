//! Docks: a part's edge laid along an anti-parallel obstacle edge, one end at either end of it,
//! and locked docks, two of its edges along two obstacle edges at once; their deduplication.

use super::candidate::Cand;
use super::edge::{bucket_of, clip, meets, Edge};
use super::sheet::SheetState;
use super::slots::{Match, Slots, SlotsFound};
use super::solver::{BinData, Solver};
use super::value::{LEAN_SINE, LOCK_SINE};
use glam::DVec2;

/// Docking puts a part's edge this many clearances beyond the separation from the edge it docks
/// to: half a clearance of room for jagua-rs's f32 coordinates (1e-3 mm at 16 m, far less than
/// the 0.17 mm this gives there), and the rest of the clearance is what the spacing check keeps.
pub(super) const DOCK_SLACK: f64 = 0.5;

impl Solver<'_> {
    /// The box of the translations t = `base` + s · f.t (`base` on f's normal) at which part
    /// edge `e` [`runs_along`] obstacle edge `f`, grown by the clearance to hold such a t
    /// computed with rounding.
    pub(super) fn run_along(&self, e: &Edge, f: &Edge, base: DVec2) -> (DVec2, DVec2) {
        let along = |x: DVec2| (x - f.a).dot(f.t);
        let (u, w) = (along(e.a).min(along(e.b())), along(e.a).max(along(e.b())));
        let (p, q) = (base - f.t * w, base + f.t * (f.len - u));
        let c = DVec2::splat(self.problem.clearance);
        (p.min(q) - c, p.max(q) + c)
    }

    /// Docking translations of `part` in orientation `oi`: each of its edges laid along an
    /// anti-parallel obstacle edge at the docking distance, one end at either end of it. Only
    /// docks that use an obstacle edge with index ≥ `new_from` (added since the last call).
    pub(super) fn docks(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        new_from: usize,
    ) -> Vec<Cand> {
        let bin = &self.bins[sheet.bin];
        let (lo, hi) = self.parts[part].oriented[oi];
        let d = self.problem.separation + DOCK_SLACK * self.problem.clearance;
        let poly = &self.parts[part].polys[oi];
        let mut out = Vec::new();
        for i in 0..poly.len() {
            let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
            let Some(e) = Edge::new(p, q) else { continue };
            let kb = self.parts[part].reversed_buckets[oi][i];
            for (_, f) in sheet.antiparallel_from(kb, e.t, new_from) {
                if !Self::leans(&e, f) {
                    continue;
                }
                let n = f.normal();
                // One end of e at the docking distance from f's end; a leaning e moved out so
                // that its nearer end keeps the docking distance from f's line.
                let out_of = |t: DVec2| {
                    let near = (p + t - f.a).dot(n).min((q + t - f.a).dot(n));
                    t + n * (d - near).max(0.0)
                };
                for (t, slide) in [
                    (out_of(f.a + n * d - q), f.t),
                    (out_of(f.b() + n * d - p), -f.t),
                ] {
                    if (lo + t).cmplt(bin.lo).any() || (hi + t).cmpgt(bin.hi).any() {
                        continue;
                    }
                    let dock =
                        Cand::dock(part, oi, t, slide, e.len.min(f.len), self.parallel(&e, f));
                    if self.worth_keeping(sheet, &dock) {
                        out.push(dock);
                    }
                }
            }
        }
        // Locked docks: two non-parallel edges of the part laid along two obstacle edges at
        // once — at a vertex (a corner of the bin, the notch between placed parts) or apart (a
        // panel between a neighbour's slanted edge and the far wall, as in a zigzag of panels
        // wider than half the sheet).
        // Each uses an obstacle edge from `new_from` on. At the dock, a point of each of the two
        // part edges lies beside its obstacle edge, at most d + LEAN_SINE · its length from it
        // (its nearer end at d; the edges lean by LEAN_SINE at most), and the two points are
        // within the part's diameter of each other. So both obstacle edges lie within `reach`
        // of the new edges' box (the clearance covers rounding).
        let edges: Vec<Edge> = (0..poly.len())
            .filter_map(|i| Edge::new(poly[i], poly[(i + 1) % poly.len()]))
            .collect();
        let (Some((new_lo, new_hi)), Some(longest)) = (
            sheet.box_from(new_from),
            edges.iter().map(|e| e.len).max_by(f64::total_cmp),
        ) else {
            return dedup_docks(out, self.problem.clearance);
        };
        let reach = lo.distance(hi) + 2.0 * d + 2.0 * LEAN_SINE * longest + self.problem.clearance;
        let near_new = (new_lo - reach, new_hi + reach);
        // Per part edge: the obstacle edges it leans on near the new ones, each with its normal,
        // the offset r of the part's translation along that normal at which the part edge's
        // nearer end is at the docking distance (n · t = r), and its slots: the translations
        // on that line at which the part edge runs along it inside the bin. A pair of them
        // docks only where their slots meet.
        let near = |e: &Edge, n: DVec2| n.dot(e.a).min(n.dot(e.b()));
        // The translations that keep the part inside the bin, as the test below makes it.
        let c = DVec2::splat(self.problem.clearance);
        let inside = (bin.lo - lo - c, bin.hi - hi + c);
        let matches: Vec<Vec<Match>> = edges
            .iter()
            .map(|e| {
                let mut m = Vec::new();
                sheet.visit_antiparallel_near(bucket_of(-e.t), e.t, near_new, |k, f| {
                    if !Self::leans(e, f) {
                        return;
                    }
                    let n = f.normal();
                    let r = n.dot(f.a) + d - near(e, n);
                    let slots = clip(self.run_along(e, f, n * r), inside);
                    if let Some(slots) = slots {
                        m.push(Match {
                            k,
                            f: *f,
                            slots,
                            n,
                            r,
                        });
                    }
                });
                m
            })
            .collect();
        let new_matches: Vec<Vec<Match>> = matches
            .iter()
            .map(|m| m.iter().filter(|m| m.k >= new_from).copied().collect())
            .collect();
        let (all, new): (Vec<Slots>, Vec<Slots>) = (
            (matches.iter())
                .map(|m| Slots::new(m, c.x, self.slots_scanned))
                .collect(),
            (new_matches.iter())
                .map(|m| Slots::new(m, c.x, self.slots_scanned))
                .collect(),
        );
        let mut hits = SlotsFound::default();
        let (mut cursors_all, mut cursors_new) = (Vec::new(), Vec::new());
        // A part edge's matches pair in order of their slots' low x when some partners are
        // searched, so that their cursors move forward. (The deduplication goes by the docks'
        // translations; the order they are made in only breaks exact ties.)
        let searched: Vec<bool> = (0..edges.len())
            .map(|j| all[j].searched() || new[j].searched())
            .collect();
        let mut by_x = Vec::new();
        for i in 0..edges.len() {
            let sorted = searched[i + 1..].contains(&true);
            if sorted {
                by_x.clear();
                by_x.extend(0..matches[i].len());
                by_x.sort_unstable_by(|&a, &b| {
                    let x = |k: usize| matches[i][k].slots.0.x;
                    x(a).total_cmp(&x(b)).then(a.cmp(&b))
                });
            }
            for j in i + 1..edges.len() {
                let (e1, e2) = (&edges[i], &edges[j]);
                if e1.t.perp_dot(e2.t).abs() <= LOCK_SINE {
                    continue;
                }
                all[j].restart(&mut cursors_all);
                new[j].restart(&mut cursors_new);
                for n in 0..matches[i].len() {
                    let m1 = &matches[i][if sorted { by_x[n] } else { n }];
                    // At least one of the two obstacle edges new: an old one pairs only with
                    // the new ones (in the same order).
                    let (partners, cursors) = if m1.k < new_from {
                        (&new[j], &mut cursors_new)
                    } else {
                        (&all[j], &mut cursors_all)
                    };
                    // The dock is a translation both edges run along their obstacle edges at.
                    for m2 in partners.around(m1.slots, cursors, &mut hits) {
                        let dock = self.locked_dock(part, oi, (e1, m1), (e2, m2), bin);
                        if let Some(dock) = dock.filter(|c| self.worth_keeping(sheet, c)) {
                            out.push(dock);
                        }
                    }
                }
            }
        }
        dedup_docks(out, self.problem.clearance)
    }

    /// The locked dock of part edges `e1` and `e2` along the obstacle edges of matches `m1` and
    /// `m2`, if their slots meet, the obstacle edges are not parallel, the part lies in the bin
    /// there and both edges run along their obstacle edges.
    pub(super) fn locked_dock(
        &self,
        part: usize,
        oi: usize,
        (e1, m1): (&Edge, &Match),
        (e2, m2): (&Edge, &Match),
        bin: &BinData,
    ) -> Option<Cand> {
        if !meets(m1.slots, m2.slots) {
            return None;
        }
        let (n1, n2) = (m1.n, m2.n);
        let det = n1.perp_dot(n2);
        if det.abs() <= LOCK_SINE {
            return None;
        }
        // The nearer end of each edge at the docking distance from its obstacle edge's line:
        // n1 · (x1 + t) = n1 · f1.a + d, and so for n2.
        let (r1, r2) = (m1.r, m2.r);
        let t = DVec2::new(r1 * n2.y - r2 * n1.y, n1.x * r2 - n2.x * r1) / det;
        let (lo, hi) = self.parts[part].oriented[oi];
        if (lo + t).cmplt(bin.lo).any() || (hi + t).cmpgt(bin.hi).any() {
            return None;
        }
        // Both edges must actually run along their obstacle edges.
        if !runs_along(e1, &m1.f, t) || !runs_along(e2, &m2.f, t) {
            return None;
        }
        let parallel = self.parallel(e1, &m1.f) && self.parallel(e2, &m2.f);
        Some(Cand::dock(part, oi, t, DVec2::ZERO, 0.0, parallel))
    }
}

/// Whether part edge `e`, moved by `t`, and obstacle edge `f` overlap in their projections
/// onto f.
pub(super) fn runs_along(e: &Edge, f: &Edge, t: DVec2) -> bool {
    let (s1, s2) = ((e.a + t - f.a).dot(f.t), (e.b() + t - f.a).dot(f.t));
    s1.min(s2).max(0.0) < s1.max(s2).min(f.len)
}

/// Docks that coincide (two edges giving the same pose, within the clearance `c`) are tried
/// once: in the order of their translations (x, then y, then the order they were made in), the
/// first of each run kept. A crowded sheet makes tens of thousands of docks at a type's
/// admission, so the sort moves small keys, not the candidates.
pub(super) fn dedup_docks(out: Vec<Cand>, c: f64) -> Vec<Cand> {
    let mut keys: Vec<(u64, u64, usize)> = out
        .iter()
        .enumerate()
        .map(|(i, d)| (ordered(d.translation.x), ordered(d.translation.y), i))
        .collect();
    keys.sort_unstable();
    let mut kept: Vec<Cand> = Vec::with_capacity(keys.len());
    for &(_, _, i) in &keys {
        // The docks are in order of x, so most are farther than c in x alone from the last
        // kept: no distance needed (rounded, it is at least |dx|, which c far exceeds the
        // underflow of).
        let near = |k: &Cand| {
            let t = out[i].translation;
            t.x - k.translation.x < c && k.translation.distance(t) < c
        };
        if kept.last().is_some_and(near) {
            continue;
        }
        kept.push(out[i]);
    }
    kept
}

/// `x` as an unsigned key in the order of [`f64::total_cmp`]: negative numbers' bits reversed
/// below the positive ones'.
pub(super) fn ordered(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}
