//! The column arrays (per column, the nearest obstacle below and above each row) and the
//! exact column scan that answers points beyond the lists' radius.

use super::*;

impl DistanceField {
    /// Exact squared distance (cell units²) by scanning columns outward from column `i`,
    /// stopping once the horizontal gap alone exceeds the best so far.
    pub(super) fn scan_columns2(&self, i: usize, j: usize, u: f64, v: f64) -> f64 {
        let row = j * self.width;
        let column_dy2 = |c: usize| -> f64 {
            let below = self.below[row + c];
            if usize::from(below) == j + 1 {
                return 0.0;
            }
            let dy = (v - f64::from(below)).min(f64::from(self.above[row + c]) - v);
            dy * dy
        };
        let border = u.min(self.width_f - u).min(v).min(self.height_f - v);
        let mut best = (border * border).min(column_dy2(i));
        for c in (0..i).rev() {
            let gx = u - (c + 1) as f64;
            if gx * gx >= best {
                break;
            }
            best = best.min(gx * gx + column_dy2(c));
        }
        for c in i + 1..self.width {
            let gx = c as f64 - u;
            if gx * gx >= best {
                break;
            }
            best = best.min(gx * gx + column_dy2(c));
        }
        best
    }

    /// Recomputes `below` and `above` for the columns `[c0, c1)`, a row at a time from the
    /// row before (whole-row slices, so the selects vectorise).
    pub(super) fn build_columns(&mut self, grid: &Grid, c0: usize, c1: usize) {
        /// One row of either array: `mark` where occupied, else the row before's value. A
        /// function of its own, so that the slices are known not to overlap and the select
        /// vectorises (inlined into the loop below it stayed a mispredicted branch per cell,
        /// 3x slower on random grids).
        #[inline(never)]
        fn mark_row(out: &mut [u16], prev: &[u16], occupied: &[bool], mark: u16) {
            for ((o, &p), &c) in out.iter_mut().zip(prev).zip(occupied) {
                let mask = u16::from(c).wrapping_neg();
                *o = (mark & mask) | (p & !mask);
            }
        }
        let (w, h) = (self.width, self.height);
        if c0 >= c1 {
            return;
        }
        let cells = grid.cells();
        let none_below = vec![0; c1 - c0];
        let none_above = vec![h as u16; c1 - c0];
        for j in 0..h {
            let row = j * w;
            let occupied = &cells[row + c0..row + c1];
            let (done, rest) = self.below.split_at_mut(row);
            let prev = if j == 0 {
                &none_below[..]
            } else {
                &done[row - w + c0..row - w + c1]
            };
            mark_row(&mut rest[c0..c1], prev, occupied, (j + 1) as u16);
        }
        for j in (0..h).rev() {
            let row = j * w;
            let occupied = &cells[row + c0..row + c1];
            let (head, next) = self.above.split_at_mut(row + w);
            let prev = if j + 1 == h {
                &none_above[..]
            } else {
                &next[c0..c1]
            };
            mark_row(&mut head[row + c0..row + c1], prev, occupied, j as u16);
        }
    }
}
