//! Which sheets the copies go on: the open ones in order, then new ones from the stock, and the
//! last one moved to a smaller stock size that takes it.

use super::sheet::SheetState;
use super::solver::Solver;

impl Solver<'_> {
    /// Fills `sheets` in order with the copies, then opens new ones from the stock in `used`
    /// (the first bin type, in order, that takes a copy). Returns the copies that found no place.
    pub(super) fn insert(
        &mut self,
        sheets: &mut Vec<SheetState>,
        used: &mut [usize],
        copies: &[(usize, usize)],
        bias: &[f64],
    ) -> Vec<(usize, usize)> {
        let mut left = copies.to_vec();
        for sheet in sheets.iter_mut() {
            if left.is_empty() {
                break;
            }
            self.fill(sheet, &mut left, bias);
        }
        let mut opened = false;
        'open: while !left.is_empty() {
            for (bin, n_used) in used.iter_mut().enumerate() {
                if *n_used >= self.problem.bins[bin].stock {
                    continue;
                }
                let mut sheet = self.empty_sheet(bin);
                let before = left.len();
                self.fill(&mut sheet, &mut left, bias);
                if left.len() < before {
                    *n_used += 1;
                    sheets.push(sheet);
                    opened = true;
                    continue 'open;
                }
            }
            break;
        }
        if opened && left.is_empty() {
            self.shrink_last(sheets, used, bias);
        }
        left
    }

    /// Moves the copies on the last sheet onto a sheet of the smallest stock size with less area
    /// that takes them all, if there is one in stock. The sizes are opened in order, the largest
    /// first, so the last sheet holds only what the others left, often a small part of it.
    pub(super) fn shrink_last(
        &mut self,
        sheets: &mut [SheetState],
        used: &mut [usize],
        bias: &[f64],
    ) {
        let Some(last) = sheets.last_mut() else {
            return;
        };
        let bins = &self.problem.bins;
        let mut smaller: Vec<usize> = (0..bins.len())
            .filter(|&b| {
                bins[b].area < bins[last.bin].area
                    && bins[b].area >= last.area
                    && used[b] < bins[b].stock
            })
            .collect();
        smaller.sort_by(|&a, &b| bins[a].area.total_cmp(&bins[b].area).then(a.cmp(&b)));
        let mut copies: Vec<(usize, usize)> =
            last.placed.iter().map(|p| (p.part, p.copy)).collect();
        self.largest_first(&mut copies);
        for bin in smaller {
            let mut sheet = self.empty_sheet(bin);
            let mut left = copies.clone();
            self.fill(&mut sheet, &mut left, bias);
            if left.is_empty() {
                used[last.bin] -= 1;
                used[bin] += 1;
                *last = sheet;
                return;
            }
        }
    }

    /// Sorts copies (part type, copy) by their type's area, the largest first, then by type
    /// and copy: the order the construction places them in.
    pub(super) fn largest_first(&self, copies: &mut [(usize, usize)]) {
        copies.sort_by(|a, b| {
            self.parts[b.0]
                .area
                .total_cmp(&self.parts[a.0].area)
                .then(a.cmp(b))
        });
    }
}
