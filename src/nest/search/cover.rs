//! A sheet's cover: the cells of a grid wholly inside its placed parts, which prove a collision
//! with a lookup.

use crate::geom::bbox;
use glam::DVec2;

/// Cells of a sheet's [`Cover`] along its longer side: 15.6 mm on a 16 m master panel, small
/// beside the poles of panels half a metre across, and a bit map of 24 KB per sheet, cheap to
/// clone with the sheet.
pub(super) const COVER_CELLS: usize = 1024;

/// The cells of a square grid over a bin that lie wholly inside a placed part's raw polygon, a
/// bit each. A point of a part grown by half the separation (a fail-fast pole's centre, or a
/// corner of its raw polygon) in one of them lies inside the placed part grown likewise, by half
/// the separation more than the rounding of jagua-rs's f32 shapes: a collision, found with a
/// lookup instead of a collision test. Parts are only ever added to a sheet, so a cell once
/// covered stays covered.
#[derive(Clone)]
pub(super) struct Cover {
    pub(super) lo: DVec2,
    pub(super) cell: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) bits: Vec<u64>,
}

impl Cover {
    /// An empty grid over the box `lo`–`hi`, COVER_CELLS cells along its longer side.
    pub(super) fn new(lo: DVec2, hi: DVec2) -> Cover {
        let size = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let cell = size.max_element() / COVER_CELLS as f64;
        let (nx, ny) = (
            ((size.x / cell).ceil() as usize).max(1),
            ((size.y / cell).ceil() as usize).max(1),
        );
        Cover {
            lo,
            cell,
            nx,
            ny,
            bits: vec![0; (nx * ny).div_ceil(64)],
        }
    }

    /// The cell holding `p`, if it is on the grid.
    pub(super) fn cell_of(&self, p: DVec2) -> Option<usize> {
        let q = (p - self.lo) / self.cell;
        // (Truncation is the floor from 0 on; a NaN fails the test.)
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (i, j) = (q.x as usize, q.y as usize);
        (i < self.nx && j < self.ny).then(|| j * self.nx + i)
    }

    /// Whether `p` lies in a covered cell.
    pub(super) fn holds(&self, p: DVec2) -> bool {
        self.cell_of(p)
            .is_some_and(|k| self.bits[k / 64] & (1 << (k % 64)) != 0)
    }

    /// The centre of the cell in column `i`, row `j`.
    pub(super) fn centre(&self, i: usize, j: usize) -> DVec2 {
        self.lo + (DVec2::new(i as f64, j as f64) + 0.5) * self.cell
    }

    /// Covers cells wholly inside the simple polygon `poly`: row by row, the cells whose centre
    /// lies between two of the polygon's crossings of the row's centre line and, along the row,
    /// farther than half a cell's diagonal beyond each edge's stretch within that much of the
    /// line, so farther than that from the boundary. (Some cells wholly inside are missed
    /// beside edges slanted across the row; none outside is covered.)
    pub(super) fn add(&mut self, poly: &[DVec2]) {
        let (lo, hi) = bbox(poly);
        let reach = self.cell * std::f64::consts::FRAC_1_SQRT_2;
        let row = |y: f64| (y - self.lo.y) / self.cell - 0.5;
        let (j0, j1) = (
            row(lo.y).ceil().max(0.0) as usize,
            (row(hi.y).floor() + 1.0).clamp(0.0, self.ny as f64) as usize,
        );
        let (mut cuts, mut near) = (Vec::new(), Vec::new());
        for j in j0..j1 {
            let y = self.centre(0, j).y;
            cuts.clear();
            near.clear();
            for (k, &a) in poly.iter().enumerate() {
                let b = poly[(k + 1) % poly.len()];
                if (a.y > y) != (b.y > y) {
                    cuts.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
                }
                if let Some((xa, xb)) = stretch_near(a, b, y, reach) {
                    near.push((xa - reach, xb + reach));
                }
            }
            cuts.sort_by(f64::total_cmp);
            for inside in cuts.chunks_exact(2) {
                let col = |x: f64| (x - self.lo.x) / self.cell - 0.5;
                let i0 = col(inside[0]).ceil().max(0.0) as usize;
                let i1 = (col(inside[1]).floor() + 1.0).clamp(0.0, self.nx as f64) as usize;
                for i in i0..i1 {
                    let x = self.centre(i, j).x;
                    if near.iter().all(|&(xa, xb)| x < xa || x > xb) {
                        let k = j * self.nx + i;
                        self.bits[k / 64] |= 1 << (k % 64);
                    }
                }
            }
        }
    }
}

/// The x-range of the points of segment `a`–`b` within `reach` of the line at height `y`, if
/// any: a point on that line nearer the segment than `reach` lies within `reach` of it in x.
pub(super) fn stretch_near(a: DVec2, b: DVec2, y: f64, reach: f64) -> Option<(f64, f64)> {
    let (ylo, yhi) = (y - reach, y + reach);
    if a.y.max(b.y) < ylo || a.y.min(b.y) > yhi {
        return None;
    }
    if a.y == b.y {
        return Some((a.x.min(b.x), a.x.max(b.x)));
    }
    let at = |yy: f64| {
        let s = ((yy - a.y) / (b.y - a.y)).clamp(0.0, 1.0);
        a.x + s * (b.x - a.x)
    };
    let (x1, x2) = (at(ylo), at(yhi));
    Some((x1.min(x2), x1.max(x2)))
}
