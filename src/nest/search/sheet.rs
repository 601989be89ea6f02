//! One sheet being filled: its jagua-rs layout, placed copies, obstacle edges and their indices,
//! and what earlier fills of it tried; opening an empty one and placing a part on it.

use super::cover::Cover;
use super::edge::{bucket_of, meets, Edge, LEAN_BUCKETS, N_BUCKETS};
use super::index::{Bucket, CellSpan, EdgeGrid, GridEdge, Hits};
use super::problem::Placed;
use super::solver::Solver;
use crate::nest::geometry::Pose;
use glam::DVec2;
use jagua_rs::entities::Layout as JLayout;

#[derive(Clone)]
pub(super) struct SheetState {
    pub(super) bin: usize,
    pub(super) layout: JLayout,
    pub(super) placed: Vec<Placed>,
    /// Raw bbox of each placed copy, for candidate positions.
    pub(super) boxes: Vec<(DVec2, DVec2)>,
    /// The index of each placed copy's first obstacle edge (its edges follow, up to the next).
    pub(super) first_edges: Vec<usize>,
    pub(super) area: f64,
    /// Obstacle edges: the walls and every placed part's edges.
    pub(super) edges: Vec<Edge>,
    /// The edges per direction bucket.
    pub(super) index: Vec<Bucket>,
    /// The edges by where they are.
    pub(super) grid: EdgeGrid,
    /// The cells wholly inside a placed part.
    pub(super) cover: Cover,
    /// Per part type: every dock of it against the obstacle edges below this index was tried
    /// and settles nowhere free. Placing parts only adds obstacles, so that stays true and a
    /// later fill of the sheet makes the type's docks from there on: an improvement step offers
    /// the removed parts to every unchanged sheet, most of them full.
    pub(super) docks_tried: Vec<usize>,
    /// Per part type: `Some(k)` once a bottom-left search found the sheet's corner and the
    /// anchors beside the first `k` placed boxes all colliding (and no other anchor free).
    /// Those anchors stay where they are and only gain obstacles, so a later search tests only
    /// the fixed anchors of the boxes placed since. It tests no random anchors either: the
    /// room they might find was there for the random anchors of the search that failed, and
    /// none of those drawn on such sheets was ever found free where it was counted (see
    /// benches/README.md). They are still drawn, so that the stream of random numbers stays
    /// the same and a layout changes only where one would have been.
    pub(super) anchors_tried: Vec<Option<usize>>,
}

impl SheetState {
    pub(super) fn add_edge(&mut self, e: Edge) {
        let b = bucket_of(e.t);
        self.index[b].push(self.edges.len(), &e);
        // (N_BUCKETS is at most 256, asserted where it is set.)
        let edge = GridEdge {
            index: self.edges.len() as u32,
            bucket: b as u8,
        };
        self.grid.add(edge, e.bbox());
        self.edges.push(e);
    }

    /// The direction buckets that may hold an edge within LEAN_SINE of anti-parallel to a
    /// direction whose reverse is in bucket `k`.
    pub(super) fn lean_span(k: usize) -> impl Iterator<Item = usize> {
        let first = Self::lean_first(k);
        (first..=first + 2 * LEAN_BUCKETS).map(|b| if b < N_BUCKETS { b } else { b - N_BUCKETS })
    }

    /// The first bucket of [`SheetState::lean_span`]`(k)`.
    pub(super) fn lean_first(k: usize) -> usize {
        (k + N_BUCKETS - LEAN_BUCKETS) % N_BUCKETS
    }

    /// Obstacle edges within LEAN_SINE of anti-parallel to the unit direction `t` with an index
    /// from `from` on (and some more: every such edge of the direction buckets that may hold
    /// one), given `k`, the direction bucket of −`t`.
    pub(super) fn antiparallel_from(
        &self,
        k: usize,
        t: DVec2,
        from: usize,
    ) -> impl Iterator<Item = (usize, &Edge)> + '_ {
        Self::lean_span(k)
            .flat_map(move |b| {
                self.index[b]
                    .from(from)
                    .iter()
                    .map(|&i| (i, &self.edges[i]))
            })
            .filter(move |(_, f)| f.t.dot(t) < 0.0)
    }

    /// Visits the edges [`SheetState::antiparallel_from`] gives from 0 whose box meets the box
    /// `lo`–`hi`, in the same order, with their indices.
    pub(super) fn visit_antiparallel_near(
        &self,
        k: usize,
        t: DVec2,
        (lo, hi): (DVec2, DVec2),
        mut visit: impl FnMut(usize, &Edge),
    ) {
        let cells = self.grid.span(lo, hi);
        if EdgeGrid::is_small(&cells) {
            let mut hits = Hits::default();
            if self.antiparallel_in_grid(k, t, (lo, hi), cells, &mut hits) {
                for &(_, i) in hits.as_slice() {
                    visit(i as usize, &self.edges[i as usize]);
                }
                return;
            }
        }
        for b in Self::lean_span(k) {
            self.index[b].visit_near(lo, hi, |i, _| {
                let f = &self.edges[i];
                if f.t.dot(t) < 0.0 {
                    visit(i, f);
                }
            });
        }
    }

    /// Puts in `hits` [`SheetState::visit_antiparallel_near`]'s edges found through the grid's
    /// `cells`, as (place of the bucket in the span, index) in order; false if they are more
    /// than EDGE_HITS.
    pub(super) fn antiparallel_in_grid(
        &self,
        k: usize,
        t: DVec2,
        (lo, hi): (DVec2, DVec2),
        cells: CellSpan,
        hits: &mut Hits,
    ) -> bool {
        let first = Self::lean_first(k);
        let mut full = false;
        self.grid.visit(cells, |GridEdge { index, bucket }| {
            let b = usize::from(bucket) + N_BUCKETS - first;
            let at = if b >= N_BUCKETS { b - N_BUCKETS } else { b };
            if at > 2 * LEAN_BUCKETS {
                return;
            }
            let f = &self.edges[index as usize];
            if meets(f.bbox(), (lo, hi)) && f.t.dot(t) < 0.0 {
                full |= !hits.push((at as u32, index));
            }
        });
        hits.sort_dedup();
        !full
    }

    /// The bounding box of the obstacle edges from index `from` on, if there are any.
    pub(super) fn box_from(&self, from: usize) -> Option<(DVec2, DVec2)> {
        self.edges
            .get(from..)?
            .iter()
            .map(Edge::bbox)
            .reduce(|(a, b), (lo, hi)| (a.min(lo), b.max(hi)))
    }
}

impl Solver<'_> {
    pub(super) fn empty_sheet(&self, bin: usize) -> SheetState {
        let mut sheet = SheetState {
            bin,
            layout: JLayout::new(self.bins[bin].container.clone()),
            placed: Vec::new(),
            boxes: Vec::new(),
            first_edges: Vec::new(),
            area: 0.0,
            edges: Vec::new(),
            index: vec![Bucket::default(); N_BUCKETS],
            grid: EdgeGrid::new(self.bins[bin].lo, self.bins[bin].hi, self.edge_cell),
            cover: Cover::new(self.bins[bin].lo, self.bins[bin].hi),
            docks_tried: vec![0; self.parts.len()],
            anchors_tried: vec![None; self.parts.len()],
        };
        for &w in &self.bins[bin].walls {
            sheet.add_edge(w);
        }
        sheet
    }

    pub(super) fn place(
        &self,
        sheet: &mut SheetState,
        part: usize,
        copy: usize,
        oi: usize,
        pose: Pose,
    ) {
        let d = self.d_transf(part, &pose);
        sheet.layout.place_item(&self.parts[part].item, d);
        let (lo, hi) = self.parts[part].oriented[oi];
        sheet
            .boxes
            .push((lo + pose.translation, hi + pose.translation));
        sheet.first_edges.push(sheet.edges.len());
        let poly = &self.parts[part].polys[oi];
        for i in 0..poly.len() {
            let t = pose.translation;
            if let Some(e) = Edge::new(poly[i] + t, poly[(i + 1) % poly.len()] + t) {
                sheet.add_edge(e);
            }
        }
        let placed: Vec<DVec2> = poly.iter().map(|&p| p + pose.translation).collect();
        sheet.cover.add(&placed);
        sheet.placed.push(Placed {
            part,
            copy,
            orientation: oi,
            pose,
        });
        sheet.area += self.parts[part].area;
    }
}
