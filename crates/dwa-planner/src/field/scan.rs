//! The per-cell outward scan: a cell's list from the column arrays, column by column
//! outward (the reference the window builders and the row sweeps are tested against, and
//! the fallback for cells they cannot settle).

use super::*;

impl<'f> ListBuilder<'f> {
    /// Whether square (a, b) is an obstacle, for `-1 ≤ a ≤ width`, `-1 ≤ b ≤ height` (the
    /// ring around the grid is).
    #[inline]
    pub(super) fn obstacle(&self, a: i32, b: i32) -> bool {
        let pad = PAD as i32;
        self.padded[((b + pad) * (self.width + 2 * pad) + a + pad) as usize]
    }

    /// Row of the nearest obstacle at or below cell (a, b) in its column (`-1`: the ring).
    #[inline]
    pub(super) fn below(&self, a: i32, b: i32) -> i32 {
        i32::from(self.below[(b * self.width + a) as usize]) - 1
    }

    /// Row of the nearest obstacle at or above cell (a, b) in its column (`height`: the ring).
    #[inline]
    pub(super) fn above(&self, a: i32, b: i32) -> i32 {
        i32::from(self.above[(b * self.width + a) as usize])
    }

    /// Puts into `out` the squares that can be nearest to some point of cell (i, j) at a
    /// distance within the radius: the reference the tests hold
    /// [`row_scan`](Self::row_scan) and [`row_lists`](Self::row_lists) to.
    ///
    /// Candidates: the blockers (nearest obstacle left, right, below and above in the cell's
    /// row and column) and, per diagonal quadrant, its Pareto staircase: scanning columns
    /// outward, the topmost obstacle below the cell's row in each column (bottommost above),
    /// kept only when nearer in y than every one in the columns nearer in x and than the
    /// column blocker. Each candidate's farthest distance to the cell bounds `U`, how far any
    /// point of the cell can be from an obstacle; the scan stops where the gap in x alone
    /// reaches `U` or the radius. Kept are candidates within the radius with a gap below `U`
    /// (one at `U` or beyond can at best tie with the one giving `U`) that no other
    /// candidate dominates over the cell.
    #[cfg(test)]
    pub(super) fn cell_list(&self, i: i32, j: i32, out: &mut Vec<Square>) {
        out.clear();
        if self.obstacle(i, j) {
            out.push([i as i16, j as i16]);
            return;
        }
        let radius = self.radius;
        let radius2 = radius * radius;
        let (left, right) = (self.obstacle(i - 1, j), self.obstacle(i + 1, j));
        let (down, up) = (self.obstacle(i, j - 1), self.obstacle(i, j + 1));
        if left || right || down || up {
            // An obstacle beside the cell makes U = 1: only squares touching the cell can be
            // kept, namely the obstacles beside it and the diagonal ones whose two neighbours
            // beside the cell are free (otherwise those neighbours dominate them).
            for (a, b, here) in [
                (i - 1, j, left),
                (i + 1, j, right),
                (i, j - 1, down),
                (i, j + 1, up),
            ] {
                if here {
                    out.push([a as i16, b as i16]);
                }
            }
            for (a, b, side, column) in [
                (i - 1, j - 1, left, down),
                (i + 1, j - 1, right, down),
                (i - 1, j + 1, left, up),
                (i + 1, j + 1, right, up),
            ] {
                if !side && !column && self.obstacle(a, b) {
                    out.push([a as i16, b as i16]);
                }
            }
            keep_undominated(out, i, j, 1, radius2);
            return;
        }
        let (below, above) = (self.below(i, j), self.above(i, j));
        let mut u2 = far2(i, below, i, j).min(far2(i, above, i, j));
        out.push([i as i16, below as i16]);
        out.push([i as i16, above as i16]);
        // Per side (left, right): still scanning; the lower staircase's nearest row so far
        // (the column blocker dominates what is not above it); the upper one's.
        let mut alive = [true, true];
        let mut lower = [below, below];
        let mut upper = [above, above];
        let has_lower = j > 0;
        let has_upper = j + 1 < self.height;
        for d in 1.. {
            let gap_x = d - 1;
            if gap_x > radius || gap_x * gap_x >= u2 || alive == [false, false] {
                break;
            }
            for (side, step) in [(0, -1), (1, 1)] {
                if !alive[side] {
                    continue;
                }
                let a = i + step * d;
                if self.obstacle(a, j) {
                    // The row blocker (the ring, at the latest): nothing beyond it can beat it.
                    out.push([a as i16, j as i16]);
                    u2 = u2.min(d * d);
                    alive[side] = false;
                    continue;
                }
                if has_lower {
                    let b = self.below(a, j - 1);
                    if b > lower[side] {
                        lower[side] = b;
                        out.push([a as i16, b as i16]);
                        u2 = u2.min(far2(a, b, i, j));
                    }
                }
                if has_upper {
                    let t = self.above(a, j + 1);
                    if t < upper[side] {
                        upper[side] = t;
                        out.push([a as i16, t as i16]);
                        u2 = u2.min(far2(a, t, i, j));
                    }
                }
            }
        }
        keep_undominated(out, i, j, u2, radius2);
    }
}
