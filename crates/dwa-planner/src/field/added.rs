//! The update after obstacles were only added (a sensor revealing walls): only the cells whose
//! lists an added square can change are recomputed.
//!
//! An added square S leaves the list of a cell C as it was when
//! - its gap to C is at least U: then S is not kept, it lies in the box of no kept square
//!   (those have gaps below U, and a square inside the box of C and T is no farther from C
//!   than T), and U stays (S's centre is farther than its gap); or
//! - its gap to C exceeds the radius: then S is not kept, it lies in the box of no kept
//!   square (those are within the radius), and whatever it lowers U to stays above the gaps
//!   of the kept squares (S's centre distance is at least its gap).
//!
//! So the kept squares, and with them the list after pruning, stay the same. `U²` is at most
//! the squared centre distance of any listed square, so a cell is recomputed only where an
//! added square's squared gap is below `min(that, radius² + 1)`; a list with no square takes
//! `radius² + 1`. Added squares apply one at a time in the argument (each leaves U as it
//! was), so the test against the lists before the update holds for all of them together.

use super::*;

/// A row's cells that need no new list between two runs that do are recomputed with them
/// when there are at most this many: each run of the row sweeps first seeds both sides'
/// staircases over the radius, which costs more than a few cells.
const JOIN_GAP_CELLS: i32 = 8;

/// More added squares than this take the rectangle update instead: the test compares each
/// cell near them with every one.
const MAX_TESTED: usize = 64;

impl DistanceField {
    /// Brings the structure up to date after the cells `added` became obstacles in `grid`,
    /// with no other change since the structure was last brought up to date: the same lists
    /// as [`update`](Self::update) over their bounding rectangle (and so as a fresh build),
    /// recomputing only the cells whose lists an added square can change. Cells outside the
    /// grid, and cells that were already obstacles, are ignored; if a cell of `added` is
    /// free in `grid`, this is [`update`](Self::update) over their bounding rectangle.
    ///
    /// # Performance
    /// Each cell within the exact radius of an added square takes a test (its list and the
    /// added squares near its row), and only those that fail it are recomputed.
    pub fn update_added_obstacles(&mut self, grid: &Grid, added: &[(usize, usize)]) {
        let (w, h) = (self.width, self.height);
        let in_grid = |&&(a, b): &&(usize, usize)| a < w && b < h;
        let nothing = CellRect {
            min_ix: 0,
            min_iy: 0,
            max_ix: 0,
            max_iy: 0,
        };
        let bounds = added
            .iter()
            .filter(in_grid)
            .fold(nothing, |r, &(a, b)| r.union(&CellRect::cell(a, b)));
        let fits = grid.width() == w
            && grid.height() == h
            && grid.resolution_m() == self.resolution_m
            && grid.origin_m() == self.origin_m;
        let all_occupied = || {
            added
                .iter()
                .filter(in_grid)
                .all(|&(a, b)| grid.is_obstacle(a, b))
        };
        if !fits || added.len() > MAX_TESTED || !all_occupied() {
            self.update(grid, bounds);
            return;
        }
        let stride = w + 2 * PAD;
        // The squares that are new here, by column.
        let mut fresh: Vec<(i32, i32)> = Vec::with_capacity(added.len());
        for &(a, b) in added.iter().filter(in_grid) {
            let p = (b + PAD) * stride + a + PAD;
            if self.padded[p] {
                continue;
            }
            self.padded[p] = true;
            self.add_to_columns(a, b);
            fresh.push((a as i32, b as i32));
        }
        if fresh.is_empty() {
            return;
        }
        fresh.sort_unstable();
        let r = self.radius_cells;
        let r2 = r * r;
        let limit_empty = r2 + 1;
        let (min_b, max_b) = fresh
            .iter()
            .fold((i32::MAX, i32::MIN), |(lo, hi), &(_, b)| {
                (lo.min(b), hi.max(b))
            });
        // Only cells whose gap to an added square is within the radius can change: rows
        // within r + 1 of one, and in a row the columns within r + 1 of it less what the
        // row gap takes.
        let reach = r + 1;
        let rows = (min_b - reach).max(0)..(max_b + reach + 1).min(h as i32);
        let mut spans: Vec<(usize, usize, usize)> = Vec::new();
        // Per row: the added squares that can reach it (column, squared row gap) and the
        // columns they reach, [lo, hi).
        let mut near: Vec<(i32, i32)> = Vec::with_capacity(fresh.len());
        let mut reached: Vec<(i32, i32)> = Vec::with_capacity(fresh.len());
        for j in rows {
            near.clear();
            reached.clear();
            for &(a, b) in &fresh {
                let gy = ((b - j).abs() - 1).max(0);
                if gy > r {
                    continue;
                }
                near.push((a, gy * gy));
                // The largest column gap with gx² + gy² ≤ r² (exact: small integers).
                let gx = f64::from(r2 - gy * gy).sqrt() as i32;
                reached.push(((a - gx - 1).max(0), (a + gx + 2).min(w as i32)));
            }
            if near.is_empty() {
                continue;
            }
            reached.sort_unstable();
            let row = j as usize * w;
            // The run being collected in this row: [start, end).
            let mut run: Option<(i32, i32)> = None;
            let mut next = 0;
            while next < reached.len() {
                // The columns reached by the squares from `next` on that overlap.
                let (lo, mut hi) = reached[next];
                next += 1;
                while next < reached.len() && reached[next].0 <= hi {
                    hi = hi.max(reached[next].1);
                    next += 1;
                }
                for i in lo..hi {
                    let limit = listed_far2_bound(&self.lists[row + i as usize]).min(limit_empty);
                    let changes = near.iter().any(|&(a, gy2)| {
                        let gx = ((a - i).abs() - 1).max(0);
                        gx * gx + gy2 < limit
                    });
                    if !changes {
                        continue;
                    }
                    run = match run {
                        Some((start, end)) if i - end <= JOIN_GAP_CELLS => Some((start, i + 1)),
                        Some((start, end)) => {
                            spans.push((j as usize, start as usize, end as usize));
                            Some((i, i + 1))
                        }
                        None => Some((i, i + 1)),
                    };
                }
            }
            if let Some((start, end)) = run {
                spans.push((j as usize, start as usize, end as usize));
            }
        }
        self.rebuild_spans(spans);
    }

    /// Brings `below` and `above` up to date after cell (a, b) became an obstacle: the rows
    /// above it up to the next obstacle now have it as their nearest below, the rows below
    /// it down to the next obstacle as their nearest above.
    fn add_to_columns(&mut self, a: usize, b: usize) {
        let w = self.width;
        let mark_below = (b + 1) as u16;
        for r in b..self.height {
            let value = &mut self.below[r * w + a];
            if *value >= mark_below {
                break;
            }
            *value = mark_below;
        }
        let mark_above = b as u16;
        for r in (0..=b).rev() {
            let value = &mut self.above[r * w + a];
            if *value <= mark_above {
                break;
            }
            *value = mark_above;
        }
    }
}

/// The least squared centre distance (cell units²) of the squares held inline by `list`,
/// which bounds the cell's `U²` from above; `i32::MAX` for a list with no square.
#[inline]
fn listed_far2_bound(list: &CellList) -> i32 {
    if list.0[0] == LIST_FAR {
        return i32::MAX;
    }
    let used = if list.overflows() { SLOTS - 1 } else { SLOTS };
    list.0[..2 * used]
        .chunks_exact(2)
        .map(|d| i32::from(d[0]) * i32::from(d[0]) + i32::from(d[1]) * i32::from(d[1]))
        .min()
        .unwrap_or(i32::MAX)
}
