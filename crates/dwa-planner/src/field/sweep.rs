//! The row sweeps: the lists of a whole row on sparse grids, from two sweeps that keep each
//! side's staircases as stacks (amortised O(1) per cell).

use super::*;

impl<'f> ListBuilder<'f> {
    /// The lists of the cells `[x0, x1)` of row `j` by the per-cell outward scan of
    /// [`cell_list`](Self::cell_list) (the same squares), handed to `emit(i, list)` in order.
    /// Cheapest where obstacles are near everywhere: the lookups go to the row's slices, and
    /// cells with an obstacle beside them skip the filter (all their squares touch the cell).
    pub(super) fn row_scan(
        &self,
        j: i32,
        x0: i32,
        x1: i32,
        out: &mut Vec<Square>,
        mut emit: impl FnMut(i32, &[Square]),
    ) {
        let (w, h) = (self.width as usize, self.height as usize);
        let stride = w + 2 * PAD;
        let jr = j as usize;
        // Padded rows j − 1, j, j + 1: square (a, ·) at index a + PAD.
        let base = (jr + PAD) * stride;
        let row = &self.padded[base..base + stride];
        let row_down = &self.padded[base - stride..base];
        let row_up = &self.padded[base + stride..base + 2 * stride];
        let below_here = &self.below[jr * w..jr * w + w];
        let above_here = &self.above[jr * w..jr * w + w];
        // The column arrays of the rows beside (empty at the map's edge, never read there).
        let below_down: &[u16] = if jr > 0 {
            &self.below[(jr - 1) * w..jr * w]
        } else {
            &[]
        };
        let above_up: &[u16] = if jr + 1 < h {
            &self.above[(jr + 1) * w..(jr + 2) * w]
        } else {
            &[]
        };
        let (has_lower, has_upper) = (jr > 0, jr + 1 < h);
        let radius = self.radius;
        let radius2 = radius * radius;
        let (jj, ji) = (j as i16, j);
        let mut cand: Vec<(Square, i32)> = Vec::new();
        for i in x0..x1 {
            out.clear();
            let p = i as usize + PAD;
            let ii = i as i16;
            if row[p] {
                out.push([ii, jj]);
                emit(i, out);
                continue;
            }
            let (left, right, down, up) = (row[p - 1], row[p + 1], row_down[p], row_up[p]);
            if left | right | down | up {
                // U = 1: only squares touching the cell are kept (at most three, so no
                // pruning): the obstacles beside it and the diagonal ones whose two
                // neighbours beside the cell are free (otherwise those dominate them).
                if left {
                    out.push([ii - 1, jj]);
                }
                if right {
                    out.push([ii + 1, jj]);
                }
                if down {
                    out.push([ii, jj - 1]);
                }
                if up {
                    out.push([ii, jj + 1]);
                }
                if !down {
                    if !left && row_down[p - 1] {
                        out.push([ii - 1, jj - 1]);
                    }
                    if !right && row_down[p + 1] {
                        out.push([ii + 1, jj - 1]);
                    }
                }
                if !up {
                    if !left && row_up[p - 1] {
                        out.push([ii - 1, jj + 1]);
                    }
                    if !right && row_up[p + 1] {
                        out.push([ii + 1, jj + 1]);
                    }
                }
                emit(i, out);
                continue;
            }
            // Candidates with their squared gaps (known here, so the filter is a compare).
            cand.clear();
            let iu = i as usize;
            let below = i32::from(below_here[iu]) - 1;
            let above = i32::from(above_here[iu]);
            let (db, da) = (ji - below, above - ji);
            let mut u2 = (db * db).min(da * da);
            // A square whose gap is not below the current U can never be kept (U only
            // shrinks), so it is not even collected.
            if (db - 1) * (db - 1) < u2 {
                cand.push(([ii, below as i16], (db - 1) * (db - 1)));
            }
            if (da - 1) * (da - 1) < u2 {
                cand.push(([ii, above as i16], (da - 1) * (da - 1)));
            }
            // Both sides outward in step, so that U shrinks early. Per side: still
            // scanning; the staircases' nearest rows so far (the column blockers dominate
            // what is not nearer).
            let mut alive = [true, true];
            let mut lower = [below, below];
            let mut upper = [above, above];
            for d in 1.. {
                let gap_x = d - 1;
                if gap_x > radius || gap_x * gap_x >= u2 || alive == [false, false] {
                    break;
                }
                for (side, a) in [(0, i - d), (1, i + d)] {
                    if !alive[side] {
                        continue;
                    }
                    if row[(a + PAD as i32) as usize] {
                        // The row blocker (the ring, at the latest).
                        cand.push(([a as i16, jj], gap_x * gap_x));
                        u2 = u2.min(d * d);
                        alive[side] = false;
                        continue;
                    }
                    // Not the ring, so a column of the grid.
                    let au = a as usize;
                    if has_lower {
                        let b = i32::from(below_down[au]) - 1;
                        if b > lower[side] {
                            lower[side] = b;
                            let gy = ji - b - 1;
                            let g = gap_x * gap_x + gy * gy;
                            if g < u2 {
                                cand.push(([a as i16, b as i16], g));
                                u2 = u2.min(d * d + (gy + 1) * (gy + 1));
                            }
                        }
                    }
                    if has_upper {
                        let t = i32::from(above_up[au]);
                        if t < upper[side] {
                            upper[side] = t;
                            let gy = t - ji - 1;
                            let g = gap_x * gap_x + gy * gy;
                            if g < u2 {
                                cand.push(([a as i16, t as i16], g));
                                u2 = u2.min(d * d + (gy + 1) * (gy + 1));
                            }
                        }
                    }
                }
            }
            // Kept: gap below U and within the radius (as `keep_undominated` filters);
            // only lists longer than the slots need the domination pass.
            let limit = u2.min(radius2 + 1);
            out.extend(cand.iter().filter(|c| c.1 < limit).map(|c| c.0));
            if out.len() > SLOTS {
                keep_undominated(out, i, ji, u2, radius2);
            }
            emit(i, out);
        }
    }
}

/// Reused buffers of [`ListBuilder::row_lists`].
#[derive(Default)]
pub(super) struct RowScratch {
    /// Staircase of the lower quadrant on the side being swept: nearest column last.
    pub(super) lower: Vec<Square>,
    /// Staircase of the upper quadrant on the side being swept: nearest column last.
    pub(super) upper: Vec<Square>,
    /// The right-side candidates of every cell of the row, and each cell's range of them.
    pub(super) right: Vec<Square>,
    pub(super) right_spans: Vec<(u32, u32)>,
    pub(super) list: Vec<Square>,
    /// The cells of a row left to the exact per-cell scan by [`ListBuilder::row_window`], and
    /// whether the 9 × 9 window may settle them.
    pub(super) slow: Vec<(i32, bool)>,
}

impl<'f> ListBuilder<'f> {
    /// Adds column `a` (the new nearest column of the sweep) to the staircases of row `j`:
    /// its topmost obstacle below the row and bottommost above it, each replacing the
    /// staircase squares it dominates (as near in y or less, and farther in x).
    #[inline]
    pub(super) fn push_column(&self, a: i32, j: i32, scratch: &mut RowScratch) {
        if j > 0 {
            let b = self.below(a, j - 1);
            while scratch.lower.last().is_some_and(|s| i32::from(s[1]) <= b) {
                scratch.lower.pop();
            }
            scratch.lower.push([a as i16, b as i16]);
        }
        if j + 1 < self.height {
            let t = self.above(a, j + 1);
            while scratch.upper.last().is_some_and(|s| i32::from(s[1]) >= t) {
                scratch.upper.pop();
            }
            scratch.upper.push([a as i16, t as i16]);
        }
    }

    /// Appends to `out` the staircase squares of one side of free cell (i, j) that can
    /// matter, nearest column first, lowering `u2` by each one's farthest distance: squares
    /// the cell's column blockers dominate are skipped, and the walk stops where the gap in x
    /// alone reaches `U` or exceeds the radius.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn gather(
        &self,
        stair: &[Square],
        i: i32,
        j: i32,
        column_blocker: i32,
        lower: bool,
        u2: &mut i32,
        out: &mut Vec<Square>,
    ) {
        for &sq in stair.iter().rev() {
            let (a, b) = (i32::from(sq[0]), i32::from(sq[1]));
            let gap_x = (a - i).abs() - 1;
            if gap_x > self.radius || gap_x * gap_x >= *u2 {
                break;
            }
            let dominated = if lower {
                b <= column_blocker
            } else {
                b >= column_blocker
            };
            if !dominated {
                out.push(sq);
                *u2 = (*u2).min(far2(a, b, i, j));
            }
        }
    }

    /// The lists of the cells `[x0, x1)` of row `j`, handed to `emit(i, list)` in order.
    ///
    /// Equivalent to [`cell_list`](Self::cell_list) per cell, but sweeping the row twice
    /// (right to left, then left to right) with each side's staircases kept as stacks, so a
    /// cell costs O(1) amortised plus its few candidates.
    pub(super) fn row_lists(
        &self,
        j: i32,
        x0: i32,
        x1: i32,
        scratch: &mut RowScratch,
        mut emit: impl FnMut(i32, &[Square]),
    ) {
        let radius = self.radius;
        let columns = (x1 - x0) as usize;
        scratch.right.clear();
        scratch.right_spans.clear();
        scratch.right_spans.resize(columns, (0, 0));

        // Right to left: each free cell's right blocker and right staircase candidates.
        scratch.lower.clear();
        scratch.upper.clear();
        // Seed with the columns right of the region that can matter (the ring included).
        let mut blocker = None;
        for c in (x1..=(x1 + radius).min(self.width)).rev() {
            if self.obstacle(c, j) {
                blocker = Some(c);
                scratch.lower.clear();
                scratch.upper.clear();
            } else {
                self.push_column(c, j, scratch);
            }
        }
        for i in (x0..x1).rev() {
            if self.obstacle(i, j) {
                blocker = Some(i);
                scratch.lower.clear();
                scratch.upper.clear();
                continue;
            }
            let (below, above) = (self.below(i, j), self.above(i, j));
            let mut u2 = far2(i, below, i, j).min(far2(i, above, i, j));
            let mut right = std::mem::take(&mut scratch.right);
            let start = right.len();
            if let Some(a) = blocker.filter(|&a| a - i - 1 <= radius) {
                right.push([a as i16, j as i16]);
                u2 = u2.min(far2(a, j, i, j));
            }
            self.gather(&scratch.lower, i, j, below, true, &mut u2, &mut right);
            self.gather(&scratch.upper, i, j, above, false, &mut u2, &mut right);
            scratch.right_spans[(i - x0) as usize] = (start as u32, (right.len() - start) as u32);
            scratch.right = right;
            self.push_column(i, j, scratch);
        }

        // Left to right: the left side, then the whole list.
        scratch.lower.clear();
        scratch.upper.clear();
        let mut blocker = None;
        for c in (x0 - radius - 1).max(-1)..x0 {
            if self.obstacle(c, j) {
                blocker = Some(c);
                scratch.lower.clear();
                scratch.upper.clear();
            } else {
                self.push_column(c, j, scratch);
            }
        }
        let mut list = std::mem::take(&mut scratch.list);
        for i in x0..x1 {
            list.clear();
            if self.obstacle(i, j) {
                blocker = Some(i);
                scratch.lower.clear();
                scratch.upper.clear();
                list.push([i as i16, j as i16]);
                emit(i, &list);
                continue;
            }
            let (below, above) = (self.below(i, j), self.above(i, j));
            list.push([i as i16, below as i16]);
            list.push([i as i16, above as i16]);
            let mut u2 = far2(i, below, i, j).min(far2(i, above, i, j));
            let (start, len) = scratch.right_spans[(i - x0) as usize];
            for &sq in &scratch.right[start as usize..(start + len) as usize] {
                list.push(sq);
                u2 = u2.min(far2(i32::from(sq[0]), i32::from(sq[1]), i, j));
            }
            if let Some(a) = blocker.filter(|&a| i - a - 1 <= radius) {
                list.push([a as i16, j as i16]);
                u2 = u2.min(far2(a, j, i, j));
            }
            self.gather(&scratch.lower, i, j, below, true, &mut u2, &mut list);
            self.gather(&scratch.upper, i, j, above, false, &mut u2, &mut list);
            keep_undominated(&mut list, i, j, u2, radius * radius);
            emit(i, &list);
            self.push_column(i, j, scratch);
        }
        scratch.list = list;
    }
}
