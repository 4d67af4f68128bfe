//! The list build: the row driver ([`ListBuilder::rebuild_into`]) and the window builders
//! that settle most cells from an occupancy mask — the 7 × 7 window, slid along the row, for
//! cells with an obstacle within three cells and the 9 × 9 window for those three to four
//! cells away. Both read their lists with the one N × N builder, [`Window`], and its
//! compile-time tables; the 7 × 7 window adds shortcuts for its commonest cases.

use super::*;

impl<'f> ListBuilder<'f> {
    /// The lists of the cells of `spans` (row, first column, one past the last; rows in
    /// ascending order, spans not empty) into `lists` (which a full build grows a row at a
    /// time) and `overflow`.
    pub(super) fn rebuild_into<P: Slots>(
        &self,
        spans: impl IntoIterator<Item = (usize, usize, usize)>,
        scan_cells: bool,
        lists: &mut CellBuffer<P>,
        overflow: &mut BTreeMap<u32, Box<[Square]>>,
    ) {
        let width = self.width as usize;
        fn store<P: Slots>(
            lists: &mut [P],
            overflow: &mut BTreeMap<u32, Box<[Square]>>,
            cell: usize,
            i: i32,
            j: i32,
            list: &[Square],
        ) {
            let (packed, rest) = pack(list, i, j);
            lists[cell] = packed;
            if let Some(rest) = rest {
                overflow.insert(cell as u32, rest);
            }
        }
        let mut scratch = RowScratch::default();
        // The windows need a radius of at least three (four) cells: they never stop early
        // for the radius. The padding holds their cells beyond the grid.
        let fast = scan_cells && self.radius >= WINDOW_REACH;
        let wide = self.radius >= WIDE_REACH;
        // Rows where most cells are far from obstacles (open floor) are cheaper by the
        // per-cell scan alone: after a row where the window left more than a third of the
        // cells unsettled, the next rows take the scan, then the window is tried again. (Both give the
        // same lists, so where the switch falls changes nothing but the time.)
        let mut legacy_rows: u32 = 0;
        for (j, min_ix, max_ix) in spans {
            let (x0, x1) = (min_ix as i32, max_ix as i32);
            let row = j * width;
            let jj = j as i32;
            if lists.len() < row + width {
                // A full build: this row's lists come next (none continues in the table).
                lists.resize(row + width, P::default());
            } else {
                // Lists that continued in the side table are replaced: drop their rest first
                // (the window scan writes lists without looking at the table).
                let span = row + min_ix..row + max_ix;
                for (cell, list) in span.clone().zip(&lists[span]) {
                    if list.overflows() {
                        overflow.remove(&(cell as u32));
                    }
                }
            }
            let emit =
                |i: i32, list: &[Square]| store(lists, overflow, row + i as usize, i, jj, list);
            let fast_row = fast && x0 < x1 && legacy_rows == 0;
            legacy_rows = legacy_rows.saturating_sub(1);
            if !scan_cells {
                self.row_lists(jj, x0, x1, &mut scratch, emit);
            } else if !fast_row {
                self.row_scan(jj, x0, x1, &mut scratch.list, emit);
            } else {
                scratch.slow.clear();
                self.row_window(jj, x0, x1, &mut lists[row..row + width], &mut scratch.slow);
                // The cells the window could not settle (lists longer than the slots, or no
                // obstacle within three cells): the 9 × 9 window, else the per-cell scan.
                if 3 * scratch.slow.len() > (x1 - x0) as usize {
                    legacy_rows = OPEN_FLOOR_ROWS;
                }
                for k in 0..scratch.slow.len() {
                    let (i, near) = scratch.slow[k];
                    // Worth the wide window only when the 7 × 7 one found no obstacle within
                    // three cells (not when it found too many squares: the same squares
                    // would be too many again).
                    let wide_cell = near && wide;
                    match wide_cell.then(|| self.wide_window(i, jj)).flatten() {
                        Some(offsets) => {
                            lists[row + i as usize] = P::from_offsets(&offsets, i, jj);
                        }
                        None => {
                            let emit = |i: i32, list: &[Square]| {
                                store(lists, overflow, row + i as usize, i, jj, list);
                            };
                            self.row_scan(jj, i, i + 1, &mut scratch.list, emit);
                        }
                    }
                }
            }
        }
    }

    /// The lists of the cells `[x0, x1)` of row `j` that fit the inline slots and have an
    /// obstacle within three cells, written into `row_lists` (the row's lists); the other cells
    /// go to `slow` (with whether the reason is no obstacle within three cells, which the
    /// 9 × 9 window may settle).
    ///
    /// The same squares as [`row_scan`](Self::row_scan) (see the module docs): the list of a
    /// free cell is the obstacle squares whose bounding box with the cell holds no other
    /// obstacle, with a gap to the cell below U, where U² (the smallest farthest-distance of
    /// those squares) is the squared distance between the cell's centre and the nearest
    /// obstacle centre. With an obstacle within three cells (U² ≤ 9) all of that lies in the
    /// 7 × 7 cells around the cell, which this keeps as a 49-bit mask while it moves along
    /// the row, and answers with a few dozen bit operations and no data-dependent branch.
    pub(super) fn row_window<P: Slots>(
        &self,
        j: i32,
        x0: i32,
        x1: i32,
        row_lists: &mut [P],
        slow: &mut Vec<(i32, bool)>,
    ) {
        let stride = self.width as usize + 2 * PAD;
        // Padded rows of grid rows j − 3 … j + 3 (the padding is obstacles, so the edges need
        // no special case).
        let rows: [&[bool]; 7] = std::array::from_fn(|r| {
            let start = (j as usize + r + PAD - 3) * stride;
            &self.padded[start..start + stride]
        });
        // The window of the cell before x0 (grid columns x0 − 4 … x0 + 2), less its column 0,
        // which the first slide drops anyway (and which may lie outside the padding).
        let mut window = 0u64;
        for (r, row) in rows.iter().enumerate() {
            for c in 1..7 {
                window |= u64::from(row[x0 as usize + c + PAD - 4]) << (7 * r + c);
            }
        }
        for i in x0..x1 {
            // Slide one column: drop column 0, add the new column 6 (grid column i + 3).
            window = (window >> 1) & !const { Near::columns(6, 6) as u64 };
            let p = i as usize + 3 + PAD;
            for (r, row) in rows.iter().enumerate() {
                window |= u64::from(row[p]) << (7 * r + 6);
            }
            if window & WINDOW_NEAR != 0 {
                // Obstacle cells (themselves) and cells with an obstacle beside them.
                let offsets = &NEAR_LISTS[near_index(window)];
                row_lists[i as usize] = P::from_offsets(offsets, i, j);
                continue;
            }
            let mut kept = if window & WINDOW_DIAGONAL != 0 {
                diagonal_list(window)
            } else if window & WINDOW_AXIS2 != 0 {
                axis2_list(window)
            } else {
                Near::list(u128::from(window)) as u64
            };
            // At most four squares, or the exact scan decides.
            let mut rest = kept;
            for _ in 0..SLOTS {
                rest &= rest.wrapping_sub(1);
            }
            if rest != 0 {
                // More than fit the slots: keep those no other dominates over the cell, as
                // the scan's pruning does (rare: about 1.5 % of the cells of a 10 % grid).
                kept = Near::undominated(u128::from(kept)) as u64;
                rest = kept;
                for _ in 0..SLOTS {
                    rest &= rest.wrapping_sub(1);
                }
            }
            if kept == 0 || rest != 0 {
                slow.push((i, kept == 0));
                continue;
            }
            row_lists[i as usize] = P::from_offsets(&Near::slots(u128::from(kept)), i, j);
        }
    }

    /// The list of cell (i, j) from its 9 × 9 window (`4 ≤ j + 1`, `j + 4 ≤ height`, same for
    /// i and the width, radius ≥ 4), as offsets, when it has at most four squares (after
    /// dropping those another dominates) and an obstacle within a squared centre distance of
    /// 16; otherwise `None`.
    pub(super) fn wide_window(&self, i: i32, j: i32) -> Option<[[i8; 2]; SLOTS]> {
        let stride = self.width as usize + 2 * PAD;
        let mut window = 0u128;
        for r in 0..9 {
            // Padded row of grid row j − 4 + r, from padded column of grid column i − 4.
            let start = (j as usize + r + PAD - 4) * stride + i as usize + PAD - 4;
            let bytes = &self.padded_bytes[start..start + 9];
            window |= u128::from(row_bits(bytes)) << (9 * r);
        }
        let mut kept = Wide::list(window);
        if kept.count_ones() as usize > SLOTS {
            // As in the 7 × 7 window: only the squares no other dominates can be nearest.
            kept = Wide::undominated(kept);
        }
        if kept == 0 || kept.count_ones() as usize > SLOTS {
            return None;
        }
        Some(Wide::slots(kept))
    }
}

/// Width of the obstacle border around the padded occupancy: the 9 × 9 window's reach.
pub(super) const PAD: usize = 4;

/// Rows taken by the per-cell scan after a row where the window left more than a third of
/// the cells unsettled.
pub(super) const OPEN_FLOOR_ROWS: u32 = 7;

/// Cells each way of the window of [`ListBuilder::row_window`].
pub(super) const WINDOW_REACH: i32 = Near::REACH;

/// Cells each way of the wide window of [`ListBuilder::wide_window`] (9 × 9 cells, for the
/// cells whose nearest obstacle is 3 to 4 cells away).
pub(super) const WIDE_REACH: i32 = Wide::REACH;

/// The 7 × 7 window of [`ListBuilder::row_window`].
pub(super) type Near = Window<7>;

/// The 9 × 9 window of [`ListBuilder::wide_window`].
pub(super) type Wide = Window<9>;

/// The N × N cells around a cell (N odd, at most 9), as a mask: bit `N · (dy + R) + dx + R`
/// for the cell at offset (dx, dy), R = N / 2 the reach. The mask is a `u128` for every N;
/// the 7 × 7 window slides its 49 bits along the row in a `u64` and widens them for these
/// calls, whose upper half then stays zero (no slower than a `u64` version: the field build
/// timing in `docs/perf-findings.md`).
///
/// [`list`](Self::list) gives the list of the centre cell from its window, as the per-cell
/// scan would (see the module docs); the tables it and the callers use are computed at
/// compile time for each N (a window wider than 9 cells fails to compile: its tables do not
/// fit).
pub(super) struct Window<const N: usize>;

/// The most columns (and rows) a window has.
const MAX_SIDE: usize = 9;

/// The most bits a window has (9 × 9).
const MAX_BITS: usize = 81;

/// The most rings (squared centre distances 0 ..= R²) a window has (9 × 9: 0 ..= 16).
const MAX_RINGS: usize = 17;

impl<const N: usize> Window<N> {
    /// Cells each way of the centre.
    pub(super) const REACH: i32 = (N / 2) as i32;

    /// The window's columns `from ..= to` (dx + R), as a mask.
    pub(super) const fn columns(from: usize, to: usize) -> u128 {
        let mut mask = 0u128;
        let mut r = 0;
        while r < N {
            let mut c = from;
            while c <= to {
                mask |= 1 << (N * r + c);
                c += 1;
            }
            r += 1;
        }
        mask
    }

    /// The window's rows `from ..= to` (dy + R), as a mask.
    pub(super) const fn rows(from: usize, to: usize) -> u128 {
        let mut mask = 0u128;
        let mut r = from;
        while r <= to {
            mask |= ((1 << N) - 1) << (N * r);
            r += 1;
        }
        mask
    }

    /// `[k]`: the columns `k ..= N − 1` (the masks [`list`](Self::list) reads as constants).
    const COLUMNS_FROM: [u128; MAX_SIDE] = Self::spans(true, true);
    /// `[k]`: the columns `0 ..= k`.
    const COLUMNS_TO: [u128; MAX_SIDE] = Self::spans(true, false);
    /// `[k]`: the rows `k ..= N − 1`.
    const ROWS_FROM: [u128; MAX_SIDE] = Self::spans(false, true);
    /// `[k]`: the rows `0 ..= k`.
    const ROWS_TO: [u128; MAX_SIDE] = Self::spans(false, false);

    /// Per k, the columns (else the rows) `k ..= N − 1` when `from`, else `0 ..= k`.
    const fn spans(columns: bool, from: bool) -> [u128; MAX_SIDE] {
        let mut masks = [0u128; MAX_SIDE];
        let mut k = 0;
        while k < N {
            let (lo, hi) = if from { (k, N - 1) } else { (0, k) };
            masks[k] = if columns {
                Self::columns(lo, hi)
            } else {
                Self::rows(lo, hi)
            };
            k += 1;
        }
        masks
    }

    /// The offset (dx, dy) of each window bit (the bits past N² unused).
    pub(super) const OFFSETS: [[i8; 2]; MAX_BITS] = {
        let mut offsets = [[0i8; 2]; MAX_BITS];
        let mut k = 0;
        while k < N * N {
            offsets[k] = [
                (k % N) as i8 - Self::REACH as i8,
                (k / N) as i8 - Self::REACH as i8,
            ];
            k += 1;
        }
        offsets
    };

    /// Per squared centre distance `d2` (0 ..= R²): the window cells at exactly that distance
    /// from the centre, and the cells whose squared gap to the centre cell is below `d2` (for
    /// `d2 = 0`, an obstacle cell, the cell itself).
    pub(super) const RINGS: [(u128, u128); MAX_RINGS] = {
        let reach = Self::REACH;
        let mut rings = [(0u128, 0u128); MAX_RINGS];
        let mut d2 = 0;
        while d2 <= reach * reach {
            let mut k = 0;
            while k < (N * N) as i32 {
                let (dx, dy) = (k % N as i32 - reach, k / N as i32 - reach);
                if dx * dx + dy * dy == d2 {
                    rings[d2 as usize].0 |= 1 << k;
                }
                let gx = if dx.abs() > 1 { dx.abs() - 1 } else { 0 };
                let gy = if dy.abs() > 1 { dy.abs() - 1 } else { 0 };
                if gx * gx + gy * gy < d2 || (d2 == 0 && k == (N * N / 2) as i32) {
                    rings[d2 as usize].1 |= 1 << k;
                }
                k += 1;
            }
            d2 += 1;
        }
        rings
    };

    /// Per window bit: the window bits whose square it dominates over the centre cell (at
    /// least as close everywhere in the cell, [`EndGaps2::dominates`]), itself excluded.
    pub(super) const DOMINATES: [u128; MAX_BITS] = {
        let mut table = [0u128; MAX_BITS];
        let mut k = 0;
        while k < N * N {
            let dominator = EndGaps2::of_offset(Self::OFFSETS[k]);
            let mut m = 0;
            while m < N * N {
                if m != k && dominator.dominates(&EndGaps2::of_offset(Self::OFFSETS[m])) {
                    table[k] |= 1 << m;
                }
                m += 1;
            }
            k += 1;
        }
        table
    };

    /// The list of the window's centre cell as a mask of window cells: the obstacles whose
    /// bounding box with the centre holds no other obstacle and whose gap is below U (U² =
    /// the squared distance to the nearest obstacle centre); 0 when no obstacle is within a
    /// squared centre distance of R² (the list may then reach beyond the window).
    #[inline(always)]
    pub(super) const fn list(window: u128) -> u128 {
        let c = N / 2;
        let right = Self::COLUMNS_FROM[c];
        let left = Self::COLUMNS_TO[c];
        let up = Self::ROWS_FROM[c];
        let down = Self::ROWS_TO[c];
        let outer_r = Self::COLUMNS_FROM[c + 1];
        let outer_l = Self::COLUMNS_TO[c - 1];
        let outer_u = Self::ROWS_FROM[c + 1];
        let outer_d = Self::ROWS_TO[c - 1];
        // Per quadrant, `filled` = whether the box from the centre to a cell holds an
        // obstacle: prefix ORs outward from the centre column (steps of 1, 2, 4 … cells),
        // then outward from the centre row.
        let mut xr = window & right;
        let mut xl = window & left;
        let mut step = 1;
        while step <= c {
            xr |= (xr << step) & Self::COLUMNS_FROM[c + step];
            xl |= (xl >> step) & Self::COLUMNS_TO[c - step];
            step *= 2;
        }
        let (mut f_ur, mut f_ul) = (xr & up, xl & up);
        let (mut f_dr, mut f_dl) = (xr & down, xl & down);
        let mut step = 1;
        while step <= c {
            let (above, below) = (Self::ROWS_FROM[c + step], Self::ROWS_TO[c - step]);
            f_ur |= (f_ur << (N * step)) & above;
            f_ul |= (f_ul << (N * step)) & above;
            f_dr |= (f_dr >> (N * step)) & below;
            f_dl |= (f_dl >> (N * step)) & below;
            step *= 2;
        }
        // A cell's box less the cell is the union of the boxes of its neighbours toward the
        // centre; a cell whose box (in the quadrant, or either quadrant for a cell on an axis:
        // both give the same answer there) holds another obstacle is not a candidate.
        let blocked = (right & up & (((f_ur << 1) & outer_r) | ((f_ur << N) & outer_u)))
            | (left & up & (((f_ul >> 1) & outer_l) | ((f_ul << N) & outer_u)))
            | (right & down & (((f_dr << 1) & outer_r) | ((f_dr >> N) & outer_d)))
            | (left & down & (((f_dl >> 1) & outer_l) | ((f_dl >> N) & outer_d)));
        let candidates = window & !blocked;
        // The nearest ring holding an obstacle gives U², hence which gaps are below U.
        let mut reach = 0u128;
        let mut d2 = c * c + 1;
        while d2 > 0 {
            d2 -= 1;
            let (ring, below_u) = Self::RINGS[d2];
            reach = if window & ring != 0 { below_u } else { reach };
        }
        candidates & reach
    }

    /// The squares of the window list `kept` that no other of them dominates over the centre
    /// cell: what [`keep_undominated`] keeps of the same list.
    #[inline]
    pub(super) fn undominated(kept: u128) -> u128 {
        let mut dominated = 0;
        let mut rest = kept;
        while rest != 0 {
            dominated |= Self::DOMINATES[rest.trailing_zeros() as usize];
            rest &= rest - 1;
        }
        kept & !dominated
    }

    /// The slots of a window list of one to [`SLOTS`] squares, as offsets: the squares in bit
    /// order, and past the last the first again (the lowest bit put back by a mask, not a
    /// branch on the number of squares, which is random).
    #[inline(always)]
    pub(super) fn slots(kept: u128) -> [[i8; 2]; SLOTS] {
        let lowest = kept & kept.wrapping_neg();
        let mut rest = kept;
        let mut offsets = [[0; 2]; SLOTS];
        for offset in &mut offsets {
            let pick = rest | (lowest & u128::from(rest == 0).wrapping_neg());
            *offset = Self::OFFSETS[pick.trailing_zeros() as usize];
            rest &= rest.wrapping_sub(1);
        }
        offsets
    }
}

/// Window bit of offset (dx, dy) of the 7 × 7 window, for the tables below.
pub(super) const fn bit(dx: i32, dy: i32) -> u64 {
    1 << (7 * (dy + 3) + dx + 3)
}

/// The four cells diagonal to the centre: with one an obstacle and none beside the cell,
/// U² = 2.
pub(super) const WINDOW_DIAGONAL: u64 = bit(1, 1) | bit(-1, 1) | bit(1, -1) | bit(-1, -1);

/// [`Window::list`] of a window with no obstacle in or beside the centre and one diagonal to
/// it (U² = 2): the squares with a gap below √2 are the diagonal four (their box holds only
/// free cells) and those at gap 1: the four two cells away on an axis (same) and the eight
/// beside those, each blocked by its neighbour toward the centre in x or in y. A dozen bit
/// operations instead of a hundred, for about two cells in five of those the window settles.
#[inline(always)]
pub(super) const fn diagonal_list(window: u64) -> u64 {
    let squares = WINDOW_DIAGONAL | WINDOW_AXIS2 | BESIDE_AXIS2;
    window & squares & !beside_axis2_blocked(window)
}

/// The four cells two away from the centre on an axis: with one an obstacle and none in the
/// 3 × 3 cells around the centre but the centre's, U² = 4.
pub(super) const WINDOW_AXIS2: u64 = bit(2, 0) | bit(-2, 0) | bit(0, 2) | bit(0, -2);

/// The eight cells beside those ((±2, ±1) and (±1, ±2)), and by the side their neighbours
/// toward the centre in x and in y lie on.
pub(super) const BESIDE_AXIS2: u64 = BESIDE_AXIS2_RIGHT | BESIDE_AXIS2_LEFT;
pub(super) const BESIDE_AXIS2_RIGHT: u64 = bit(2, 1) | bit(2, -1) | bit(1, 2) | bit(1, -2);
pub(super) const BESIDE_AXIS2_LEFT: u64 = bit(-2, 1) | bit(-2, -1) | bit(-1, 2) | bit(-1, -2);
pub(super) const BESIDE_AXIS2_UP: u64 = bit(2, 1) | bit(-2, 1) | bit(1, 2) | bit(-1, 2);
pub(super) const BESIDE_AXIS2_DOWN: u64 = bit(2, -1) | bit(-2, -1) | bit(1, -2) | bit(-1, -2);

/// Of [`BESIDE_AXIS2`], those whose neighbour toward the centre in x or in y is an obstacle:
/// the rest of their box is the centre and the cells beside it, free wherever this is used,
/// so these are exactly the blocked ones.
#[inline(always)]
pub(super) const fn beside_axis2_blocked(window: u64) -> u64 {
    ((window << 1) & BESIDE_AXIS2_RIGHT)
        | ((window >> 1) & BESIDE_AXIS2_LEFT)
        | ((window << 7) & BESIDE_AXIS2_UP)
        | ((window >> 7) & BESIDE_AXIS2_DOWN)
}

/// [`Window::list`] of a window whose nearest obstacle is two cells away on an axis (U² = 4,
/// the 3 × 3 cells around the centre free): the squares with a gap below 2 are those at gap 1
/// (as in [`diagonal_list`]: the four on the axes always, the eight beside them unless the
/// axis cell next to them is an obstacle) and the four at (±2, ±2), blocked by any obstacle
/// in their box, which outside the free 3 × 3 is (±2, ±1), (±1, ±2), (±2, 0) and (0, ±2).
#[inline(always)]
pub(super) fn axis2_list(window: u64) -> u64 {
    const CORNERS_RIGHT: u64 = bit(2, 2) | bit(2, -2);
    const CORNERS_LEFT: u64 = bit(-2, 2) | bit(-2, -2);
    const CORNERS_UP: u64 = bit(2, 2) | bit(-2, 2);
    const CORNERS_DOWN: u64 = bit(-2, -2) | bit(2, -2);
    // The corners: by the cells one and two steps toward the centre in x and in y (the rest
    // of their box is the free 3 × 3).
    let corner_blocked = (((window << 1) | (window << 2)) & CORNERS_RIGHT)
        | (((window >> 1) | (window >> 2)) & CORNERS_LEFT)
        | (((window << 7) | (window << 14)) & CORNERS_UP)
        | (((window >> 7) | (window >> 14)) & CORNERS_DOWN);
    let squares = WINDOW_AXIS2 | BESIDE_AXIS2 | CORNERS_RIGHT | CORNERS_LEFT;
    window & squares & !(beside_axis2_blocked(window) | corner_blocked)
}

/// The window bits of the cell and the four beside it: when one is an obstacle, U ≤ 1 and
/// the list depends on the 3 × 3 cells around the cell only ([`NEAR_LISTS`]).
pub(super) const WINDOW_NEAR: u64 = 1 << 17 | 1 << 23 | 1 << 24 | 1 << 25 | 1 << 31;

/// The 3 × 3 cells around the window's centre as a 9-bit index (bit `3 · (dy + 1) + dx + 1`).
#[inline(always)]
pub(super) const fn near_index(window: u64) -> usize {
    ((window >> 16) & 7 | ((window >> 23) & 7) << 3 | ((window >> 30) & 7) << 6) as usize
}

/// Per 3 × 3 neighbourhood with an obstacle in the cell or beside it: the cell's list as
/// offsets, unused slots repeating slot 0 (at most four squares: an obstacle cell holds
/// itself; otherwise each obstacle beside the cell rules out two corners). The same as
/// [`Window::list`] of that neighbourhood, from which it is computed.
pub(super) const NEAR_LISTS: [[[i8; 2]; SLOTS]; 512] = {
    let mut table = [[[0i8; 2]; SLOTS]; 512];
    let mut index = 0;
    while index < 512 {
        let mut window = 0u64;
        let mut k = 0;
        while k < 9 {
            if index >> k & 1 == 1 {
                window |= 1 << (7 * (k / 3 + 2) + k % 3 + 2);
            }
            k += 1;
        }
        let mut rest = Near::list(window as u128) as u64;
        if window & WINDOW_NEAR != 0 {
            let first = Near::OFFSETS[rest.trailing_zeros() as usize];
            let mut slot = 0;
            while slot < SLOTS {
                table[index][slot] = if rest != 0 {
                    Near::OFFSETS[rest.trailing_zeros() as usize]
                } else {
                    first
                };
                rest &= rest.wrapping_sub(1);
                slot += 1;
            }
            // Never more than the slots (see above).
            assert!(rest == 0);
        }
        index += 1;
    }
    table
};

/// Nine occupancy bytes (0 or 1) as bits, the first lowest: eight at once by a multiply that
/// gathers each byte's low bit into the top byte (every partial product lands on a bit of
/// its own, so nothing carries) instead of a shift and an or per cell.
#[inline(always)]
pub(super) fn row_bits(bytes: &[u8]) -> u16 {
    let mut eight = [0; 8];
    eight.copy_from_slice(&bytes[..8]);
    let low = (u64::from_le_bytes(eight).wrapping_mul(0x0102_0408_1020_4080) >> 56) as u16;
    low | u16::from(bytes[8]) << 8
}
