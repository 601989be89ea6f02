//! A sheet's spatial indices of its obstacle edges: per direction bucket, in runs with their
//! boxes ([`Bucket`]), and by the cells of a grid over the bin ([`EdgeGrid`]).

use super::edge::{meets, Edge};
use glam::DVec2;
use std::ops::RangeInclusive;

/// The cells of a sheet's [`EdgeGrid`] are this many times the median part type's diagonal: a
/// part edge's box then meets a few cells of a few edges each.
pub(super) const EDGE_CELL_PER_PART: f64 = 0.5;

/// At most this many cells in an [`EdgeGrid`], whatever the parts (a few per part of a large
/// job; 1.5 MB of empty lists per sheet at most).
pub(super) const EDGE_CELLS_MAX: usize = 65536;

/// A search of the obstacle edges near a box meeting more cells of the grid than this goes
/// through the direction buckets instead (the locked docks of a type new to a sheet search
/// near all of it).
pub(super) const EDGE_CELLS_VISITED: usize = 16;

/// Edges an [`EdgeGrid`] search keeps before sorting them: a part edge's box lies beside a few;
/// a search that keeps more goes through the direction buckets instead.
pub(super) const EDGE_HITS: usize = 32;

/// Obstacle edges per bounding box in a direction bucket of a sheet's index (see [`Bucket`]):
/// edges are added part by part, so a run of 8 holds the edges of a few neighbouring parts
/// (two per part in the busiest buckets, of the edges along the sheet), and its box is near a
/// pose only where those parts are.
pub(super) const BLOCK: usize = 8;

/// The obstacle edges of one direction bucket, in the order they were added, with the bounding
/// box of each and of each run of [`BLOCK`] of them: a search near a pose skips the runs far
/// from it, tests the boxes of the edges of the others, and meets the edges it keeps in the same
/// order as a full scan.
#[derive(Clone, Default)]
pub(super) struct Bucket {
    pub(super) edges: Vec<usize>,
    /// (lo, hi) of each edge, beside `edges`.
    pub(super) boxes: Vec<(DVec2, DVec2)>,
    /// (lo, hi) of edges[BLOCK·i ..][.. BLOCK].
    pub(super) blocks: Vec<(DVec2, DVec2)>,
}

impl Bucket {
    pub(super) fn push(&mut self, i: usize, e: &Edge) {
        let (lo, hi) = e.bbox();
        if self.edges.len().is_multiple_of(BLOCK) {
            self.blocks.push((lo, hi));
        } else if let Some(b) = self.blocks.last_mut() {
            *b = (b.0.min(lo), b.1.max(hi));
        }
        self.edges.push(i);
        self.boxes.push((lo, hi));
    }

    /// Visits the edges whose box meets the box `lo`–`hi`, in order, with their boxes.
    pub(super) fn visit_near(
        &self,
        lo: DVec2,
        hi: DVec2,
        mut visit: impl FnMut(usize, (DVec2, DVec2)),
    ) {
        for (k, (a, b)) in self.blocks.iter().enumerate() {
            if meets((*a, *b), (lo, hi)) {
                let run = BLOCK * k..(BLOCK * (k + 1)).min(self.edges.len());
                for (&i, &bbox) in self.edges[run.clone()].iter().zip(&self.boxes[run]) {
                    if meets(bbox, (lo, hi)) {
                        visit(i, bbox);
                    }
                }
            }
        }
    }

    /// The edges with an index from `from` on, in order.
    pub(super) fn from(&self, from: usize) -> &[usize] {
        &self.edges[self.edges.partition_point(|&i| i < from)..]
    }
}

/// A few edges found near a box, as (place of their bucket in a span, index): a fixed buffer,
/// as a search runs for every edge of every value.
pub(super) struct Hits {
    pub(super) len: usize,
    pub(super) found: [(u32, u32); EDGE_HITS],
}

impl Default for Hits {
    fn default() -> Self {
        Hits {
            len: 0,
            found: [(0, 0); EDGE_HITS],
        }
    }
}

impl Hits {
    /// Adds `hit`; false if the buffer is full.
    pub(super) fn push(&mut self, hit: (u32, u32)) -> bool {
        let Some(slot) = self.found.get_mut(self.len) else {
            return false;
        };
        *slot = hit;
        self.len += 1;
        true
    }

    /// Sorts the hits and drops repeats (an edge lies in every cell its box meets).
    pub(super) fn sort_dedup(&mut self) {
        let found = &mut self.found[..self.len];
        found.sort_unstable();
        let mut kept = 0;
        for i in 0..found.len() {
            if kept == 0 || found[kept - 1] != found[i] {
                found[kept] = found[i];
                kept += 1;
            }
        }
        self.len = kept;
    }

    pub(super) fn as_slice(&self) -> &[(u32, u32)] {
        &self.found[..self.len]
    }
}

/// The columns and rows of an [`EdgeGrid`]'s cells that a box meets.
pub(super) type CellSpan = (RangeInclusive<usize>, RangeInclusive<usize>);

/// A sheet's obstacle edges by the cells of a square grid over its bin that their boxes meet
/// (cells beyond the grid's edge clamped to it), for the edges near a small box: the touching
/// of a value asks for those beside each part edge, and on a crowded sheet each of the 13
/// direction buckets it would walk holds edges from all along the sheet.
#[derive(Clone)]
pub(super) struct EdgeGrid {
    pub(super) lo: DVec2,
    pub(super) cell: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    /// Per cell (row by row): the edges whose box meets it, in the order they were added, each
    /// with its direction bucket, so that a search tests the direction without a look-up.
    pub(super) cells: Vec<Vec<GridEdge>>,
}

/// An edge in a cell of an [`EdgeGrid`]: its index among the sheet's edges and its direction
/// bucket.
#[derive(Debug, Clone, Copy)]
pub(super) struct GridEdge {
    pub(super) index: u32,
    pub(super) bucket: u8,
}

impl EdgeGrid {
    /// An empty grid over the box `lo`–`hi` with cells about `cell` wide.
    pub(super) fn new(lo: DVec2, hi: DVec2, cell: f64) -> EdgeGrid {
        let size = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let fewest = (size.x * size.y / EDGE_CELLS_MAX as f64).sqrt();
        let cell = cell.max(fewest).max(f64::MIN_POSITIVE);
        let count = |l: f64| ((l / cell).ceil() as usize).clamp(1, EDGE_CELLS_MAX);
        let (nx, ny) = (count(size.x), count(size.y));
        EdgeGrid {
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }

    /// The columns and rows of the cells the box `lo`–`hi` meets: a point's cell is monotone
    /// in it, so two boxes that meet share a cell.
    pub(super) fn span(&self, lo: DVec2, hi: DVec2) -> CellSpan {
        // (Truncated: the floor of what is positive, without a call; NaN in the first cell.)
        let at = |v: f64, o: f64, n: usize| {
            let q = (v - o) / self.cell;
            if q > 0.0 {
                (q as usize).min(n - 1)
            } else {
                0
            }
        };
        (
            at(lo.x, self.lo.x, self.nx)..=at(hi.x, self.lo.x, self.nx),
            at(lo.y, self.lo.y, self.ny)..=at(hi.y, self.lo.y, self.ny),
        )
    }

    /// Whether a search of the cells `(xs, ys)` goes through the grid: they are at most
    /// EDGE_CELLS_VISITED.
    pub(super) fn is_small((xs, ys): &CellSpan) -> bool {
        xs.clone().count() * ys.clone().count() <= EDGE_CELLS_VISITED
    }

    pub(super) fn add(&mut self, edge: GridEdge, (lo, hi): (DVec2, DVec2)) {
        let (xs, ys) = self.span(lo, hi);
        for y in ys {
            for x in xs.clone() {
                self.cells[y * self.nx + x].push(edge);
            }
        }
    }

    /// Visits the edges in the cells `(xs, ys)` (of a box, from [`EdgeGrid::span`]), an edge
    /// once per cell: every edge whose box meets the box among them.
    pub(super) fn visit(&self, (xs, ys): CellSpan, mut visit: impl FnMut(GridEdge)) {
        for y in ys {
            for x in xs.clone() {
                for &e in &self.cells[y * self.nx + x] {
                    visit(e);
                }
            }
        }
    }
}
