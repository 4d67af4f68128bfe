//! The distance structure: exact distance from any point to the nearest obstacle square or the
//! map border, answered in a few nanoseconds.
//!
//! # How it works
//!
//! Work in cell units (`u = (x − x0) / res`). For a point `p` in the free cell `C = (i, j)`, an
//! obstacle square `S = (a, b)` is either
//! - in the same row or column as `C`: then only the nearest obstacle to the left, right,
//!   below and above (the "blockers") can be nearest; or
//! - strictly diagonal, in one of the four quadrants around `C`: then within the quadrant a
//!   square at least as close in x *and* in y dominates another for every point of `C`, so
//!   only the Pareto staircase of the quadrant can be nearest (less what a blocker dominates).
//!
//! Within a quadrant the staircase is, column by column outward, the nearest obstacle on the
//! far side of the cell's row (from the per-column "nearest obstacle below / above" arrays),
//! kept when it is nearer in y than every one before it. Each cell keeps the blockers and
//! staircase squares that can be nearest somewhere in it: those whose gap to the cell is below
//! `U`, the smallest farthest-distance of any candidate (no point of the cell is farther than
//! `U` from an obstacle, and a square at `U` can only tie), and, when more than four remain,
//! only those that no other dominates over the whole cell (an exact test, see
//! `EndGaps2::dominates`). The scan outward stops where the gap in x alone reaches `U`, so on
//! grids where obstacles are near everywhere a cell costs a few lookups; on sparse grids the
//! lists come from two sweeps per row that keep each side's staircases as stacks (amortised
//! O(1) per cell; both ways give the same squares, tested). Integer arithmetic throughout.
//!
//! Put another way, a cell's candidates are the obstacle squares whose bounding box with the
//! cell holds no other obstacle, and `U²` is the squared distance from the cell's centre to
//! the nearest obstacle centre. On dense grids that gives the fastest build: where an obstacle
//! is within three cells (`U² ≤ 9`), the whole list lies in the 7 × 7 cells around the cell,
//! which the build keeps as a 49-bit mask sliding along the row and turns into the list with a
//! few dozen bit operations (`window_list`; a dozen when the nearest obstacle is diagonal or
//! two cells away on an axis, the commonest cases); cells with more than four such squares
//! keep those no other dominates (a compile-time table per window bit); cells 3–4 cells from
//! the nearest obstacle take a 9 × 9 window the same way; the rest take the outward scan
//! (tested to agree cell by cell).
//!
//! A query is one cell lookup and a branch-free min over four slots (longer lists, rare,
//! continue in a side table); obstacle cells hold themselves and give 0. A cell's slots are
//! `i8` offsets from it, 8 bytes a cell, and the per-cell arrays sit on huge pages where the
//! system has them (`cell_buffer.rs`): at 2000² the build is about as much memory
//! traffic as list computation.
//!
//! Lists only hold squares within `exact_radius_m` of their cell. That keeps the structure
//! local: an edit changes only cells within that radius, so [`DistanceField::update`] rebuilds a
//! small window. Points farther than the radius from every obstacle get an exact answer from a
//! slower column scan (per column, the nearest obstacle above and below each row), and
//! [`DistanceField::distance_capped_m`] skips even that when the cap is within the radius.
//!
//! Architecture invariant: the list of a cell depends only on the grid within
//! `exact_radius + 2` cells of it, so `update` after an edit gives exactly the lists of a
//! fresh build (tested).

use std::collections::BTreeMap;

use crate::cell_buffer::CellBuffer;
use crate::grid::{CellRect, Grid};

/// The default radius within which answers come from the per-cell lists (metres). The planner
/// needs exact values up to about 2.5 m plus the robot radius.
pub const DEFAULT_EXACT_RADIUS_M: f64 = 3.0;

/// Largest supported grid side, in cells (lists store cell indices as `i16`, with a one-cell
/// border ring). Map files are limited to 4096 × 4096 by the loader.
pub const MAX_SIDE_CELLS: usize = 16_000;

/// Largest exact radius in cells (list offsets are `i8`); larger radii are cut to it, which
/// only sends more far queries to the exact column scan.
pub const MAX_RADIUS_CELLS: i32 = 120;

/// An obstacle square by cell index; `-1` and `width` / `height` are the border ring.
type Square = [i16; 2];

/// Slots per cell in the inline list.
const SLOTS: usize = 4;

/// How the inline part of a cell's list is stored ([`CellList`]; a trait, so that another
/// layout can be measured against it). Unused slots repeat slot 0.
trait Slots: Copy + Default {
    /// The list of a cell with no obstacle within the radius.
    const EMPTY: Self;
    /// The list of cell (i, j) with `squares` in its slots (`overflows`: the last slot marks
    /// a list that continues in the side table).
    fn from_squares(squares: &[Square; SLOTS], overflows: bool, i: i32, j: i32) -> Self;
    /// The list of cell (i, j) holding the squares at `offsets` from it (at most three
    /// cells away).
    fn from_offsets(offsets: &[[i8; 2]; SLOTS], i: i32, j: i32) -> Self;
    /// Whether the list continues in the side table.
    fn overflows(&self) -> bool;
    /// The squares held inline by the list of cell (i, j), with repeats.
    fn inline_squares(&self, i: i32, j: i32) -> Vec<Square>;
}

/// The inline part of `list` for cell (i, j), and the rest when it does not fit.
fn pack<P: Slots>(list: &[Square], i: i32, j: i32) -> (P, Option<Box<[Square]>>) {
    let Some(&first) = list.first() else {
        return (P::EMPTY, None);
    };
    let mut slots = [first; SLOTS];
    let overflows = list.len() > SLOTS;
    let inline = if overflows { SLOTS - 1 } else { list.len() };
    slots[..inline].copy_from_slice(&list[..inline]);
    let packed = P::from_squares(&slots, overflows, i, j);
    (packed, overflows.then(|| list[inline..].into()))
}

/// Number of distinct squares held inline.
fn inline_len<P: Slots>(list: &P, i: i32, j: i32) -> usize {
    let mut squares = list.inline_squares(i, j);
    squares.sort_unstable();
    squares.dedup();
    squares.len()
}

/// The candidate squares of one cell as offsets from the cell, interleaved (`da0, db0, da1,
/// db1, …`). 8 bytes a cell (32 MB for a 2000² grid): the build writes each in one store and
/// the query widens the bytes to `f64` pairs with a few vector instructions. Offsets reach
/// at most [`MAX_RADIUS_CELLS`] + 1 cells, which an `i8` holds beside the two markers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(8))]
struct CellList([i8; 2 * SLOTS]);

/// Slot value of a list with no obstacle within the radius: a square 127 or more cells away
/// on each axis from any point of the cell (squared: ≥ 32 258), farther than any radius²
/// (≤ 14 400) and than any listed square from any point of its cell.
const LIST_FAR: i8 = i8::MIN;
/// Value of the last slot of a list that continues in the side table (as far as `LIST_FAR`,
/// less one cell).
const LIST_OVERFLOW: i8 = i8::MIN + 1;

impl Slots for CellList {
    const EMPTY: Self = Self([LIST_FAR; 2 * SLOTS]);

    #[inline(always)]
    fn from_offsets(offsets: &[[i8; 2]; SLOTS], _i: i32, _j: i32) -> Self {
        let mut s = [0; 2 * SLOTS];
        s.copy_from_slice(offsets.as_flattened());
        Self(s)
    }

    #[inline(always)]
    fn from_squares(squares: &[Square; SLOTS], overflows: bool, i: i32, j: i32) -> Self {
        let mut s = [0; 2 * SLOTS];
        for (k, &[a, b]) in squares.iter().enumerate() {
            // In range: lists hold squares within the radius (module docs).
            s[2 * k] = (i32::from(a) - i) as i8;
            s[2 * k + 1] = (i32::from(b) - j) as i8;
        }
        if overflows {
            s[2 * SLOTS - 2] = LIST_OVERFLOW;
            s[2 * SLOTS - 1] = LIST_OVERFLOW;
        }
        Self(s)
    }

    #[inline(always)]
    fn overflows(&self) -> bool {
        self.0[2 * SLOTS - 2] == LIST_OVERFLOW
    }

    fn inline_squares(&self, i: i32, j: i32) -> Vec<Square> {
        let used = if self.0[0] == LIST_FAR {
            0
        } else if self.overflows() {
            SLOTS - 1
        } else {
            SLOTS
        };
        (0..used)
            .map(|k| {
                let a = i + i32::from(self.0[2 * k]);
                let b = j + i32::from(self.0[2 * k + 1]);
                [a as i16, b as i16]
            })
            .collect()
    }
}

/// Size figures of a built field, for benchmarks and reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldStats {
    /// Grid cells.
    pub cells: usize,
    /// Candidate squares stored over all cells (obstacle cells hold one).
    pub entries: usize,
    /// The longest list of one cell.
    pub max_list_len: usize,
    /// Free cells with no obstacle within the exact radius (answered by the column scan).
    pub far_cells: usize,
    /// Cells whose list does not fit the four inline slots.
    pub overflow_cells: usize,
    /// Cells by list length: `[0], [1], …, [7]`, the last counting 7 and more.
    pub histogram: [usize; 8],
}

/// Exact distance to the nearest obstacle boundary (obstacle squares and the map border).
///
/// # Performance
/// `new` is linear in the cells (times the staircase length, small in practice);
/// `update` rebuilds a window of about `(edit + 4 · exact_radius)²` cells; a query near
/// obstacles costs a cell lookup and four branch-free distance evaluations.
#[derive(Clone, Debug)]
pub struct DistanceField {
    width: usize,
    height: usize,
    resolution_m: f64,
    inv_resolution: f64,
    origin_m: [f64; 2],
    width_f: f64,
    height_f: f64,
    /// Exact radius in cells; lists hold only squares within it.
    radius_cells: i32,
    /// `radius_cells²` in cell units².
    radius2_cells: f64,
    /// Per cell (`iy * width + ix`).
    lists: CellBuffer<CellList>,
    /// The rest of the lists longer than the inline slots, by cell index.
    overflow: BTreeMap<u32, Box<[Square]>>,
    /// Per cell: 1 + row of the nearest obstacle at or below it in its column, 0 = none.
    below: CellBuffer<u16>,
    /// Per cell: row of the nearest obstacle at or above it in its column, `height` = none.
    above: CellBuffer<u16>,
    /// Occupancy with a border of [`PAD`] cells, all obstacles: `(width + 2 PAD) × (height +
    /// 2 PAD)`, cell (a, b) at `(b + PAD) · (width + 2 PAD) + a + PAD`. Only the ring next to
    /// the grid matters to any list (it lies between every cell and what is beyond it, and
    /// is nearer); the rest lets the 9 × 9 window run up to the grid's edge.
    padded: CellBuffer<bool>,
    /// How lists are computed: per cell by scanning outward (cheapest when obstacles are
    /// near everywhere) or by row sweeps (cheapest on sparse grids). Both give the same
    /// squares; chosen once from the obstacle density so that updates match the build.
    scan_cells: bool,
}

impl DistanceField {
    /// The squares in the list of `cell`, sorted (tests compare lists as sets: the two ways
    /// of computing them may order them differently).
    #[cfg(test)]
    fn squares_of(&self, cell: usize) -> Vec<Square> {
        let (i, j) = ((cell % self.width) as i32, (cell / self.width) as i32);
        let mut squares = self.lists[cell].inline_squares(i, j);
        if let Some(rest) = self.overflow.get(&(cell as u32)) {
            squares.extend_from_slice(rest);
        }
        squares.sort_unstable();
        squares.dedup();
        squares
    }

    /// Builds the structure for `grid` with the default exact radius
    /// ([`DEFAULT_EXACT_RADIUS_M`]).
    ///
    /// # Panics
    /// If a side of the grid exceeds [`MAX_SIDE_CELLS`] (map loading refuses such grids).
    pub fn new(grid: &Grid) -> Self {
        Self::with_exact_radius_m(grid, DEFAULT_EXACT_RADIUS_M)
    }

    /// Builds the structure with lists covering distances up to at least `radius_m`, rounded
    /// up to whole cells: at least one, at most [`MAX_RADIUS_CELLS`] and at most the map's
    /// size ([`exact_radius_m`](Self::exact_radius_m) tells the result). Larger radii make
    /// more queries take the fast path and make `new` and `update` slower;
    /// [`distance_m`](Self::distance_m) is exact whatever the radius. A non-finite or
    /// non-positive radius takes the default.
    ///
    /// # Panics
    /// If a side of the grid exceeds [`MAX_SIDE_CELLS`].
    pub fn with_exact_radius_m(grid: &Grid, radius_m: f64) -> Self {
        let (width, height) = (grid.width(), grid.height());
        assert!(
            width <= MAX_SIDE_CELLS && height <= MAX_SIDE_CELLS,
            "grid {width}x{height} exceeds the distance field's {MAX_SIDE_CELLS} cells per side"
        );
        let resolution_m = grid.resolution_m();
        let radius_m = if radius_m.is_finite() && radius_m > 0.0 {
            radius_m
        } else {
            DEFAULT_EXACT_RADIUS_M
        };
        // Beyond the map's size a larger radius changes nothing: every cell is that close to
        // the border ring.
        let limit = (width.max(height) + 2).min(MAX_RADIUS_CELLS as usize) as f64;
        let radius_cells = (radius_m / resolution_m).ceil();
        let radius_cells = if radius_cells.is_finite() {
            radius_cells.clamp(1.0, limit) as i32
        } else {
            1
        };
        let cells = width * height;
        let mut field = Self {
            width,
            height,
            resolution_m,
            inv_resolution: 1.0 / resolution_m,
            origin_m: grid.origin_m(),
            width_f: width as f64,
            height_f: height as f64,
            radius_cells,
            radius2_cells: f64::from(radius_cells) * f64::from(radius_cells),
            // Grown a row at a time by the build below (each cell written once, in order).
            lists: CellBuffer::with_capacity(cells),
            overflow: BTreeMap::new(),
            below: CellBuffer::filled(cells, 0),
            above: CellBuffer::filled(cells, 0),
            padded: CellBuffer::filled((width + 2 * PAD) * (height + 2 * PAD), true),
            // At 5 % obstacles and more the outward scans stop within a few cells.
            scan_cells: grid.obstacle_count() * 20 >= cells,
        };
        field.copy_cells(grid, grid.full_rect());
        field.build_columns(grid, 0, width);
        field.rebuild_region(grid.full_rect());
        field
    }

    /// Brings the structure up to date after the cells inside `changed` were edited in `grid`
    /// (which must have the same size as the grid it was built from; a grid of another size,
    /// resolution or origin is rebuilt from scratch). Only cells within the exact radius of
    /// `changed` are recomputed.
    pub fn update(&mut self, grid: &Grid, changed: CellRect) {
        if grid.width() != self.width
            || grid.height() != self.height
            || grid.resolution_m() != self.resolution_m
            || grid.origin_m() != self.origin_m
        {
            let radius_m = f64::from(self.radius_cells) * self.resolution_m;
            *self = Self::with_exact_radius_m(grid, radius_m);
            return;
        }
        let changed = clamp_rect(changed, self.width, self.height);
        if changed.is_empty() {
            return;
        }
        self.copy_cells(grid, changed);
        self.build_columns(grid, changed.min_ix, changed.max_ix);
        // A cell's list depends on the grid within radius + 2 cells of it (module docs).
        let margin = self.radius_cells as usize + 2;
        let region = CellRect {
            min_ix: changed.min_ix.saturating_sub(margin),
            min_iy: changed.min_iy.saturating_sub(margin),
            max_ix: (changed.max_ix + margin).min(self.width),
            max_iy: (changed.max_iy + margin).min(self.height),
        };
        self.rebuild_region(region);
    }

    /// Distance in metres from (x, y) to the nearest obstacle square or the map border;
    /// 0 inside an obstacle, outside the map and for NaN. Equals
    /// [`naive_obstacle_distance_m`](crate::naive::naive_obstacle_distance_m) within 1e-9 m.
    #[inline]
    pub fn distance_m(&self, x: f64, y: f64) -> f64 {
        let u = (x - self.origin_m[0]) * self.inv_resolution;
        let v = (y - self.origin_m[1]) * self.inv_resolution;
        if !(u >= 0.0 && v >= 0.0 && u < self.width_f && v < self.height_f) {
            return 0.0;
        }
        // In range, so the narrow conversion is exact (and cheaper than to usize).
        let (i, j) = (u as i32 as usize, v as i32 as usize);
        let d2 = self.list_min2(i, j, u, v);
        let d2 = if d2 <= self.radius2_cells {
            d2
        } else {
            self.scan_columns2(i, j, u, v)
        };
        d2.sqrt() * self.resolution_m
    }

    /// `min(distance_m(x, y), cap_m)`, exactly, for `cap_m ≥ 0`; faster than
    /// [`distance_m`](Self::distance_m) far from obstacles when `cap_m` is within
    /// [`exact_radius_m`](Self::exact_radius_m) (no column scan).
    #[inline]
    pub fn distance_capped_m(&self, x: f64, y: f64, cap_m: f64) -> f64 {
        let u = (x - self.origin_m[0]) * self.inv_resolution;
        let v = (y - self.origin_m[1]) * self.inv_resolution;
        if !(u >= 0.0 && v >= 0.0 && u < self.width_f && v < self.height_f) {
            return cap_m.min(0.0);
        }
        // In range, so the narrow conversion is exact (and cheaper than to usize).
        let (i, j) = (u as i32 as usize, v as i32 as usize);
        let d2 = self.list_min2(i, j, u, v);
        if d2 <= self.radius2_cells {
            return (d2.sqrt() * self.resolution_m).min(cap_m);
        }
        // No obstacle within the radius, so the true distance exceeds it.
        if cap_m <= self.exact_radius_m() {
            return cap_m;
        }
        (self.scan_columns2(i, j, u, v).sqrt() * self.resolution_m).min(cap_m)
    }

    /// The radius (metres) within which queries take the fast path: a whole number of cells,
    /// at least the radius asked for.
    pub fn exact_radius_m(&self) -> f64 {
        f64::from(self.radius_cells) * self.resolution_m
    }

    /// Grid width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Grid height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Size figures (entries, longest list, far and overflowing cells).
    pub fn stats(&self) -> FieldStats {
        let cells = self.width * self.height;
        let mut stats = FieldStats {
            cells,
            entries: 0,
            max_list_len: 0,
            far_cells: 0,
            overflow_cells: self.overflow.len(),
            histogram: [0; 8],
        };
        for cell in 0..cells {
            let extra = self
                .overflow
                .get(&(cell as u32))
                .map_or(0, |rest| rest.len());
            let (i, j) = ((cell % self.width) as i32, (cell / self.width) as i32);
            let len = extra + inline_len(&self.lists[cell], i, j);
            stats.entries += len;
            stats.max_list_len = stats.max_list_len.max(len);
            stats.far_cells += usize::from(len == 0);
            stats.histogram[len.min(7)] += 1;
        }
        stats
    }

    /// Minimum squared distance (cell units²) from (u, v), in cell (i, j), to the squares in
    /// its list; above any radius for a cell with no list.
    #[inline(always)]
    fn list_min2(&self, i: usize, j: usize, u: f64, v: f64) -> f64 {
        let cell = j * self.width + i;
        let list = &self.lists[cell];
        // Relative to the cell: `u − i` is exact, and each gap `(a − i) − (u − i)` is then the
        // same real number as `a − u`, rounded once, so the answers keep every bit.
        let (fu, fv) = (u - f64::from(i as i32), v - f64::from(j as i32));
        let best = slots_min2(list.0, fu, fv);
        let overflows = list.overflows();
        if overflows {
            return min(best, self.overflow_min2(cell, u, v));
        }
        best
    }

    #[cold]
    #[inline(never)]
    fn overflow_min2(&self, cell: usize, u: f64, v: f64) -> f64 {
        let rest = self
            .overflow
            .get(&(cell as u32))
            .map_or(&[][..], |r| &r[..]);
        rest.iter().fold(f64::INFINITY, |best, &[a, b]| {
            let gx = gap(u, f64::from(a));
            let gy = gap(v, f64::from(b));
            min(best, gx * gx + gy * gy)
        })
    }

    /// Exact squared distance (cell units²) by scanning columns outward from column `i`,
    /// stopping once the horizontal gap alone exceeds the best so far.
    fn scan_columns2(&self, i: usize, j: usize, u: f64, v: f64) -> f64 {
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

    /// Copies the cells of `rect` into the padded occupancy.
    fn copy_cells(&mut self, grid: &Grid, rect: CellRect) {
        let stride = self.width + 2 * PAD;
        let cells = grid.cells();
        for j in rect.min_iy..rect.max_iy {
            let src = &cells[j * self.width + rect.min_ix..j * self.width + rect.max_ix];
            let dst = (j + PAD) * stride + rect.min_ix + PAD;
            self.padded[dst..dst + src.len()].copy_from_slice(src);
        }
    }

    /// Recomputes `below` and `above` for the columns `[c0, c1)`, a row at a time from the
    /// row before (whole-row slices, so the selects vectorise).
    fn build_columns(&mut self, grid: &Grid, c0: usize, c1: usize) {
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

    /// Recomputes the lists of the cells in `region` (`padded`, `below` and `above` must be
    /// current). A full build starts with `lists` empty and pushes the cells in order (one
    /// pass over the largest array instead of filling it first and then overwriting it).
    fn rebuild_region(&mut self, region: CellRect) {
        let builder = ListBuilder {
            padded: &self.padded,
            padded_bytes: self.padded.as_bytes(),
            below: &self.below,
            above: &self.above,
            width: self.width as i32,
            height: self.height as i32,
            radius: self.radius_cells,
        };
        builder.rebuild_into(region, self.scan_cells, &mut self.lists, &mut self.overflow);
    }
}

impl<'f> ListBuilder<'f> {
    /// The lists of the cells in `region` into `lists` (which a full build grows a row at a
    /// time) and `overflow`.
    fn rebuild_into<P: Slots>(
        &self,
        region: CellRect,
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
        let (x0, x1) = (region.min_ix as i32, region.max_ix as i32);
        let mut scratch = RowScratch::default();
        // The windows need a radius of at least three (four) cells: they never stop early
        // for the radius. The padding holds their cells beyond the grid.
        let fast = scan_cells && self.radius >= WINDOW_REACH;
        let wide = self.radius >= WIDE_REACH;
        // Rows where most cells are far from obstacles (open floor) are cheaper by the
        // per-cell scan alone: after a row where the window settled less than half the
        // cells, the next rows take the scan, then the window is tried again. (Both give the
        // same lists, so where the switch falls changes nothing but the time.)
        let mut legacy_rows: u32 = 0;
        for j in region.min_iy..region.max_iy {
            let row = j * width;
            let jj = j as i32;
            if lists.len() < row + width {
                // A full build: this row's lists come next (none continues in the table).
                lists.resize(row + width, P::default());
            } else {
                // Lists that continued in the side table are replaced: drop their rest first
                // (the window scan writes lists without looking at the table).
                let span = row + region.min_ix..row + region.max_ix;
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
    fn row_window<P: Slots>(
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
            window = (window >> 1) & !WINDOW_COLUMN[6];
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
                window_list(window)
            };
            // At most four squares, or the exact scan decides.
            let mut rest = kept;
            for _ in 0..SLOTS {
                rest &= rest.wrapping_sub(1);
            }
            if rest != 0 {
                // More than fit the slots: keep those no other dominates over the cell, as
                // the scan's pruning does (rare: about 1.5 % of the cells of a 10 % grid).
                kept = undominated(kept);
                rest = kept;
                for _ in 0..SLOTS {
                    rest &= rest.wrapping_sub(1);
                }
            }
            if kept == 0 || rest != 0 {
                slow.push((i, kept == 0));
                continue;
            }
            // The squares in bit order; past the last, the first again (the lowest bit put
            // back by a mask, not a branch on the number of squares, which is random).
            let lowest = kept & kept.wrapping_neg();
            let mut rest = kept;
            let mut offsets = [[0; 2]; SLOTS];
            for offset in &mut offsets {
                let pick = rest | (lowest & u64::from(rest == 0).wrapping_neg());
                *offset = WINDOW_OFFSETS[pick.trailing_zeros() as usize];
                rest &= rest.wrapping_sub(1);
            }
            row_lists[i as usize] = P::from_offsets(&offsets, i, j);
        }
    }

    /// The list of cell (i, j) from its 9 × 9 window (`4 ≤ j + 1`, `j + 4 ≤ height`, same for
    /// i and the width, radius ≥ 4), as offsets, when it has at most four squares (after
    /// dropping those another dominates) and an obstacle within a squared centre distance of
    /// 16; otherwise `None`.
    fn wide_window(&self, i: i32, j: i32) -> Option<[[i8; 2]; SLOTS]> {
        let stride = self.width as usize + 2 * PAD;
        let mut window = 0u128;
        for r in 0..9 {
            // Padded row of grid row j − 4 + r, from padded column of grid column i − 4.
            let start = (j as usize + r + PAD - 4) * stride + i as usize + PAD - 4;
            let bytes = &self.padded_bytes[start..start + 9];
            window |= u128::from(row_bits(bytes)) << (9 * r);
        }
        let mut kept = wide_list(window);
        if kept.count_ones() as usize > SLOTS {
            // As in the 7 × 7 window: only the squares no other dominates can be nearest.
            kept = wide_undominated(kept);
        }
        if kept == 0 || kept.count_ones() as usize > SLOTS {
            return None;
        }
        let offset = |bit: u32| [(bit % 9) as i8 - 4, (bit / 9) as i8 - 4];
        let lowest = kept & kept.wrapping_neg();
        let mut rest = kept;
        let mut offsets = [[0; 2]; SLOTS];
        for slot in &mut offsets {
            let pick = rest | (lowest & u128::from(rest == 0).wrapping_neg());
            *slot = offset(pick.trailing_zeros());
            rest &= rest.wrapping_sub(1);
        }
        Some(offsets)
    }
}

/// Width of the obstacle border around the padded occupancy: the 9 × 9 window's reach.
const PAD: usize = 4;

/// Rows taken by the per-cell scan after a row the window mostly could not settle.
const OPEN_FLOOR_ROWS: u32 = 7;

/// Cells each way of the window of [`ListBuilder::row_window`].
const WINDOW_REACH: i32 = 3;

/// The window's columns (dx + 3), as masks.
const WINDOW_COLUMN: [u64; 7] = {
    let mut masks = [0u64; 7];
    let mut c = 0;
    while c < 7 {
        let mut r = 0;
        while r < 7 {
            masks[c] |= 1 << (7 * r + c);
            r += 1;
        }
        c += 1;
    }
    masks
};

/// The window's rows (dy + 3), as masks.
const WINDOW_ROW: [u64; 7] = {
    let mut masks = [0u64; 7];
    let mut r = 0;
    while r < 7 {
        masks[r] = 0x7F << (7 * r);
        r += 1;
    }
    masks
};

/// The offset (dx, dy) of each window bit.
const WINDOW_OFFSETS: [[i8; 2]; 49] = {
    let mut offsets = [[0i8; 2]; 49];
    let mut k = 0;
    while k < 49 {
        offsets[k] = [(k % 7) as i8 - 3, (k / 7) as i8 - 3];
        k += 1;
    }
    offsets
};

/// Per squared centre distance `d2` (0 ..= 9): the window cells at exactly that distance
/// from the centre, and the cells whose squared gap to the centre cell is below `d2` (for
/// `d2 = 0`, an obstacle cell, the cell itself).
const WINDOW_RINGS: [(u64, u64); 10] = {
    let mut rings = [(0u64, 0u64); 10];
    let mut d2 = 0;
    while d2 < 10 {
        let mut k: i32 = 0;
        while k < 49 {
            let (dx, dy) = (k % 7 - 3, k / 7 - 3);
            if dx * dx + dy * dy == d2 {
                rings[d2 as usize].0 |= 1 << k;
            }
            let gx = if dx.abs() > 1 { dx.abs() - 1 } else { 0 };
            let gy = if dy.abs() > 1 { dy.abs() - 1 } else { 0 };
            if gx * gx + gy * gy < d2 || (d2 == 0 && k == 24) {
                rings[d2 as usize].1 |= 1 << k;
            }
            k += 1;
        }
        d2 += 1;
    }
    rings
};

/// The list of the window's centre cell as a mask of window cells: the obstacles whose
/// bounding box with the centre holds no other obstacle and whose gap is below U (U² = the
/// squared distance to the nearest obstacle centre); 0 when no obstacle is within a squared
/// centre distance of 9 (the list may then reach beyond the window).
#[inline(always)]
const fn window_list(window: u64) -> u64 {
    let col = WINDOW_COLUMN;
    let row = WINDOW_ROW;
    let right = col[3] | col[4] | col[5] | col[6];
    let left = col[0] | col[1] | col[2] | col[3];
    let up = row[3] | row[4] | row[5] | row[6];
    let down = row[0] | row[1] | row[2] | row[3];
    let outer_r = col[4] | col[5] | col[6];
    let outer_l = col[0] | col[1] | col[2];
    let outer_u = row[4] | row[5] | row[6];
    let outer_d = row[0] | row[1] | row[2];
    // Per quadrant, `filled` = whether the box from the centre to a cell holds an obstacle:
    // prefix ORs outward from the centre column, then outward from the centre row.
    let mut xr = window & right;
    xr |= (xr << 1) & outer_r;
    xr |= (xr << 2) & (col[5] | col[6]);
    let mut xl = window & left;
    xl |= (xl >> 1) & outer_l;
    xl |= (xl >> 2) & (col[0] | col[1]);
    let (mut f_ur, mut f_ul) = (xr & up, xl & up);
    f_ur |= (f_ur << 7) & outer_u;
    f_ul |= (f_ul << 7) & outer_u;
    f_ur |= (f_ur << 14) & (row[5] | row[6]);
    f_ul |= (f_ul << 14) & (row[5] | row[6]);
    let (mut f_dr, mut f_dl) = (xr & down, xl & down);
    f_dr |= (f_dr >> 7) & outer_d;
    f_dl |= (f_dl >> 7) & outer_d;
    f_dr |= (f_dr >> 14) & (row[0] | row[1]);
    f_dl |= (f_dl >> 14) & (row[0] | row[1]);
    // A cell's box less the cell is the union of the boxes of its neighbours toward the
    // centre; a cell whose box (in the quadrant, or either quadrant for a cell on an axis:
    // both give the same answer there) holds another obstacle is not a candidate.
    let blocked = (right & up & (((f_ur << 1) & outer_r) | ((f_ur << 7) & outer_u)))
        | (left & up & (((f_ul >> 1) & outer_l) | ((f_ul << 7) & outer_u)))
        | (right & down & (((f_dr << 1) & outer_r) | ((f_dr >> 7) & outer_d)))
        | (left & down & (((f_dl >> 1) & outer_l) | ((f_dl >> 7) & outer_d)));
    let candidates = window & !blocked;
    // The nearest ring holding an obstacle gives U², hence which gaps are below U.
    let mut reach = 0u64;
    let mut d2 = WINDOW_RINGS.len();
    while d2 > 0 {
        d2 -= 1;
        let (ring, below_u) = WINDOW_RINGS[d2];
        reach = if window & ring != 0 { below_u } else { reach };
    }
    candidates & reach
}

/// Per window bit: the window bits whose square it dominates over the centre cell (at least
/// as close everywhere in the cell, [`EndGaps2::dominates`]), itself excluded.
const WINDOW_DOMINATES: [u64; 49] = {
    let mut table = [0u64; 49];
    let mut k = 0;
    while k < 49 {
        let dominator = EndGaps2::of_offset(WINDOW_OFFSETS[k]);
        let mut m = 0;
        while m < 49 {
            if m != k && dominator.dominates(&EndGaps2::of_offset(WINDOW_OFFSETS[m])) {
                table[k] |= 1 << m;
            }
            m += 1;
        }
        k += 1;
    }
    table
};

/// The squares of the window list `kept` that no other of them dominates over the centre
/// cell: what [`keep_undominated`] keeps of the same list.
#[inline]
fn undominated(kept: u64) -> u64 {
    let mut dominated = 0;
    let mut rest = kept;
    while rest != 0 {
        dominated |= WINDOW_DOMINATES[rest.trailing_zeros() as usize];
        rest &= rest - 1;
    }
    kept & !dominated
}

/// Window bit of offset (dx, dy), for the tables below.
const fn bit(dx: i32, dy: i32) -> u64 {
    1 << (7 * (dy + 3) + dx + 3)
}

/// The four cells diagonal to the centre: with one an obstacle and none beside the cell,
/// U² = 2.
const WINDOW_DIAGONAL: u64 = bit(1, 1) | bit(-1, 1) | bit(1, -1) | bit(-1, -1);

/// [`window_list`] of a window with no obstacle in or beside the centre and one diagonal to
/// it (U² = 2): the squares with a gap below √2 are the diagonal four (their box holds only
/// free cells) and those at gap 1: the four two cells away on an axis (same) and the eight
/// beside those, each blocked by its neighbour toward the centre in x or in y. A dozen bit
/// operations instead of a hundred, for about two cells in five of those the window settles.
#[inline(always)]
const fn diagonal_list(window: u64) -> u64 {
    let squares = WINDOW_DIAGONAL | WINDOW_AXIS2 | BESIDE_AXIS2;
    window & squares & !beside_axis2_blocked(window)
}

/// The four cells two away from the centre on an axis: with one an obstacle and none in the
/// 3 × 3 cells around the centre but the centre's, U² = 4.
const WINDOW_AXIS2: u64 = bit(2, 0) | bit(-2, 0) | bit(0, 2) | bit(0, -2);

/// The eight cells beside those ((±2, ±1) and (±1, ±2)), and by the side their neighbours
/// toward the centre in x and in y lie on.
const BESIDE_AXIS2: u64 = BESIDE_AXIS2_RIGHT | BESIDE_AXIS2_LEFT;
const BESIDE_AXIS2_RIGHT: u64 = bit(2, 1) | bit(2, -1) | bit(1, 2) | bit(1, -2);
const BESIDE_AXIS2_LEFT: u64 = bit(-2, 1) | bit(-2, -1) | bit(-1, 2) | bit(-1, -2);
const BESIDE_AXIS2_UP: u64 = bit(2, 1) | bit(-2, 1) | bit(1, 2) | bit(-1, 2);
const BESIDE_AXIS2_DOWN: u64 = bit(2, -1) | bit(-2, -1) | bit(1, -2) | bit(-1, -2);

/// Of [`BESIDE_AXIS2`], those whose neighbour toward the centre in x or in y is an obstacle:
/// the rest of their box is the centre and the cells beside it, free wherever this is used,
/// so these are exactly the blocked ones.
#[inline(always)]
const fn beside_axis2_blocked(window: u64) -> u64 {
    ((window << 1) & BESIDE_AXIS2_RIGHT)
        | ((window >> 1) & BESIDE_AXIS2_LEFT)
        | ((window << 7) & BESIDE_AXIS2_UP)
        | ((window >> 7) & BESIDE_AXIS2_DOWN)
}

/// [`window_list`] of a window whose nearest obstacle is two cells away on an axis (U² = 4,
/// the 3 × 3 cells around the centre free): the squares with a gap below 2 are those at gap 1
/// (as in [`diagonal_list`]: the four on the axes always, the eight beside them unless the
/// axis cell next to them is an obstacle) and the four at (±2, ±2), blocked by any obstacle
/// in their box, which outside the free 3 × 3 is (±2, ±1), (±1, ±2), (±2, 0) and (0, ±2).
#[inline(always)]
fn axis2_list(window: u64) -> u64 {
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
const WINDOW_NEAR: u64 = 1 << 17 | 1 << 23 | 1 << 24 | 1 << 25 | 1 << 31;

/// The 3 × 3 cells around the window's centre as a 9-bit index (bit `3 · (dy + 1) + dx + 1`).
#[inline(always)]
const fn near_index(window: u64) -> usize {
    ((window >> 16) & 7 | ((window >> 23) & 7) << 3 | ((window >> 30) & 7) << 6) as usize
}

/// Per 3 × 3 neighbourhood with an obstacle in the cell or beside it: the cell's list as
/// offsets, unused slots repeating slot 0 (at most four squares: an obstacle cell holds
/// itself; otherwise each obstacle beside the cell rules out two corners). The same as
/// [`window_list`] of that neighbourhood, from which it is computed.
const NEAR_LISTS: [[[i8; 2]; SLOTS]; 512] = {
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
        let mut rest = window_list(window);
        if window & WINDOW_NEAR != 0 {
            let first = WINDOW_OFFSETS[rest.trailing_zeros() as usize];
            let mut slot = 0;
            while slot < SLOTS {
                table[index][slot] = if rest != 0 {
                    WINDOW_OFFSETS[rest.trailing_zeros() as usize]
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

/// Cells each way of the wide window of [`ListBuilder::wide_window`] (9 × 9 cells, for the
/// cells whose nearest obstacle is 3 to 4 cells away).
const WIDE_REACH: i32 = 4;

/// The wide window's columns (dx + 4) and rows (dy + 4), as masks.
const WIDE_COLUMN: [u128; 9] = {
    let mut masks = [0u128; 9];
    let mut c = 0;
    while c < 9 {
        let mut r = 0;
        while r < 9 {
            masks[c] |= 1 << (9 * r + c);
            r += 1;
        }
        c += 1;
    }
    masks
};

/// The wide window's rows (dy + 4), as masks.
const WIDE_ROW: [u128; 9] = {
    let mut masks = [0u128; 9];
    let mut r = 0;
    while r < 9 {
        masks[r] = 0x1FF << (9 * r);
        r += 1;
    }
    masks
};

/// Per squared centre distance `d2` (0 ..= 16): the wide window's cells at exactly that
/// distance, and the cells whose squared gap to the centre cell is below `d2`.
const WIDE_RINGS: [(u128, u128); 17] = {
    let mut rings = [(0u128, 0u128); 17];
    let mut d2 = 0;
    while d2 < 17 {
        let mut k: i32 = 0;
        while k < 81 {
            let (dx, dy) = (k % 9 - 4, k / 9 - 4);
            if dx * dx + dy * dy == d2 {
                rings[d2 as usize].0 |= 1 << k;
            }
            let gx = if dx.abs() > 1 { dx.abs() - 1 } else { 0 };
            let gy = if dy.abs() > 1 { dy.abs() - 1 } else { 0 };
            if gx * gx + gy * gy < d2 || (d2 == 0 && k == 40) {
                rings[d2 as usize].1 |= 1 << k;
            }
            k += 1;
        }
        d2 += 1;
    }
    rings
};

/// Nine occupancy bytes (0 or 1) as bits, the first lowest: eight at once by a multiply that
/// gathers each byte's low bit into the top byte (every partial product lands on a bit of
/// its own, so nothing carries) instead of a shift and an or per cell.
#[inline(always)]
fn row_bits(bytes: &[u8]) -> u16 {
    let mut eight = [0; 8];
    eight.copy_from_slice(&bytes[..8]);
    let low = (u64::from_le_bytes(eight).wrapping_mul(0x0102_0408_1020_4080) >> 56) as u16;
    low | u16::from(bytes[8]) << 8
}

/// [`WINDOW_DOMINATES`] for the 9 × 9 window.
const WIDE_DOMINATES: [u128; 81] = {
    const fn offset(bit: usize) -> [i8; 2] {
        [(bit % 9) as i8 - 4, (bit / 9) as i8 - 4]
    }
    let mut table = [0u128; 81];
    let mut k = 0;
    while k < 81 {
        let dominator = EndGaps2::of_offset(offset(k));
        let mut m = 0;
        while m < 81 {
            if m != k && dominator.dominates(&EndGaps2::of_offset(offset(m))) {
                table[k] |= 1 << m;
            }
            m += 1;
        }
        k += 1;
    }
    table
};

/// [`undominated`] for the 9 × 9 window.
fn wide_undominated(kept: u128) -> u128 {
    let mut dominated = 0;
    let mut rest = kept;
    while rest != 0 {
        dominated |= WIDE_DOMINATES[rest.trailing_zeros() as usize];
        rest &= rest - 1;
    }
    kept & !dominated
}

/// [`window_list`] for the 9 × 9 window (bit `9 · (dy + 4) + dx + 4`): 0 when no obstacle
/// is within a squared centre distance of 16.
fn wide_list(window: u128) -> u128 {
    let col = WIDE_COLUMN;
    let row = WIDE_ROW;
    let cols = |from: usize, to: usize| (from..=to).fold(0u128, |m, c| m | col[c]);
    let rows = |from: usize, to: usize| (from..=to).fold(0u128, |m, r| m | row[r]);
    let (right, left, up, down) = (cols(4, 8), cols(0, 4), rows(4, 8), rows(0, 4));
    let (outer_r, outer_l, outer_u, outer_d) = (cols(5, 8), cols(0, 3), rows(5, 8), rows(0, 3));
    let mut xr = window & right;
    xr |= (xr << 1) & outer_r;
    xr |= (xr << 2) & cols(6, 8);
    xr |= (xr << 4) & cols(8, 8);
    let mut xl = window & left;
    xl |= (xl >> 1) & outer_l;
    xl |= (xl >> 2) & cols(0, 2);
    xl |= (xl >> 4) & cols(0, 0);
    let smear_up = |x: u128| {
        let mut y = x & up;
        y |= (y << 9) & outer_u;
        y |= (y << 18) & rows(6, 8);
        y | ((y << 36) & rows(8, 8))
    };
    let smear_down = |x: u128| {
        let mut y = x & down;
        y |= (y >> 9) & outer_d;
        y |= (y >> 18) & rows(0, 2);
        y | ((y >> 36) & rows(0, 0))
    };
    let (f_ur, f_ul) = (smear_up(xr), smear_up(xl));
    let (f_dr, f_dl) = (smear_down(xr), smear_down(xl));
    let blocked = (right & up & (((f_ur << 1) & outer_r) | ((f_ur << 9) & outer_u)))
        | (left & up & (((f_ul >> 1) & outer_l) | ((f_ul << 9) & outer_u)))
        | (right & down & (((f_dr << 1) & outer_r) | ((f_dr >> 9) & outer_d)))
        | (left & down & (((f_dl >> 1) & outer_l) | ((f_dl >> 9) & outer_d)));
    let candidates = window & !blocked;
    let mut reach = 0u128;
    for &(ring, below_u) in WIDE_RINGS.iter().rev() {
        reach = if window & ring != 0 { below_u } else { reach };
    }
    candidates & reach
}

/// Minimum squared distance (cell units²) from (u, v) to the four interleaved slots `s`
/// (offsets from the cell, with (u, v) relative to it too).
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[inline(always)]
fn slots_min2(s: [i8; 2 * SLOTS], u: f64, v: f64) -> f64 {
    let (u1, v1) = (u - 1.0, v - 1.0);
    let mut d2 = [0.0; SLOTS];
    for (k, d) in d2.iter_mut().enumerate() {
        let (a, b) = (f64::from(s[2 * k]), f64::from(s[2 * k + 1]));
        // Gap to the interval [a, a + 1]: max(a − u, u − a − 1, 0).
        let gx = max(max(a - u, u1 - a), 0.0);
        let gy = max(max(b - v, v1 - b), 0.0);
        *d = gx * gx + gy * gy;
    }
    min(min(d2[0], d2[1]), min(d2[2], d2[3]))
}

/// The same as the portable version above, written with SSE2 (the x86-64 baseline): the
/// compiler widened the bytes with a scalar shift and insert per slot, 2 ns a query; here
/// they take four shuffles and shifts for all eight. Each lane does the portable version's
/// operations in its order (`max`/`min` with the same operand order, `gx² + gy²`), so the
/// bits are the same.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline(always)]
fn slots_min2(s: [i8; 2 * SLOTS], u: f64, v: f64) -> f64 {
    use std::arch::x86_64::*;
    // SAFETY: these intrinsics need SSE2 only, which this build enables (the `cfg` above);
    // none of them touches memory.
    unsafe {
        let bytes = _mm_cvtsi64_si128(i64::from_le_bytes(s.map(|b| b as u8)));
        // Bytes to i16 (each byte doubled, then shifted down with its sign), then to i32.
        let halves = _mm_srai_epi16::<8>(_mm_unpacklo_epi8(bytes, bytes));
        let low = _mm_srai_epi32::<16>(_mm_unpacklo_epi16(halves, halves));
        let high = _mm_srai_epi32::<16>(_mm_unpackhi_epi16(halves, halves));
        // (a, b) of each slot as an f64 pair.
        let slots = [
            _mm_cvtepi32_pd(low),
            _mm_cvtepi32_pd(_mm_shuffle_epi32::<0b1110>(low)),
            _mm_cvtepi32_pd(high),
            _mm_cvtepi32_pd(_mm_shuffle_epi32::<0b1110>(high)),
        ];
        let point = _mm_set_pd(v, u);
        let point1 = _mm_sub_pd(point, _mm_set1_pd(1.0));
        let zero = _mm_setzero_pd();
        // `_mm_max_pd(x, y)` is `if x > y { x } else { y }` per lane, as `max` below.
        let d2 = slots.map(|ab| {
            let g = _mm_max_pd(
                _mm_max_pd(_mm_sub_pd(ab, point), _mm_sub_pd(point1, ab)),
                zero,
            );
            let g2 = _mm_mul_pd(g, g);
            _mm_add_sd(g2, _mm_unpackhi_pd(g2, g2))
        });
        // `_mm_min_sd(x, y)` is `if x < y { x } else { y }`, as `min` below.
        _mm_cvtsd_f64(_mm_min_sd(
            _mm_min_sd(d2[0], d2[1]),
            _mm_min_sd(d2[2], d2[3]),
        ))
    }
}

/// The smaller of two numbers that are never NaN here (compiles to one instruction).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// The larger of two numbers that are never NaN here (compiles to one instruction).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// Gap between coordinate `t` and the unit interval `[a, a + 1]` (0 inside).
#[inline(always)]
fn gap(t: f64, a: f64) -> f64 {
    max(max(a - t, t - a - 1.0), 0.0)
}

fn clamp_rect(rect: CellRect, width: usize, height: usize) -> CellRect {
    CellRect {
        min_ix: rect.min_ix.min(width),
        min_iy: rect.min_iy.min(height),
        max_ix: rect.max_ix.min(width),
        max_iy: rect.max_iy.min(height),
    }
}

/// Squared gap (cell units²) between square (a, b) and cell (i, j).
#[inline]
fn gap2(a: i32, b: i32, i: i32, j: i32) -> i32 {
    let gx = ((a - i).abs() - 1).max(0);
    let gy = ((b - j).abs() - 1).max(0);
    gx * gx + gy * gy
}

/// Squared distance (cell units²) from square (a, b) to the farthest point of cell (i, j),
/// which bounds how far any point of the cell can be from its nearest obstacle.
#[inline]
fn far2(a: i32, b: i32, i: i32, j: i32) -> i32 {
    (a - i) * (a - i) + (b - j) * (b - j)
}

/// Computes cell lists from the padded occupancy and the column arrays.
struct ListBuilder<'f> {
    padded: &'f [bool],
    /// `padded` as bytes.
    padded_bytes: &'f [u8],
    below: &'f [u16],
    above: &'f [u16],
    width: i32,
    height: i32,
    radius: i32,
}

impl<'f> ListBuilder<'f> {
    /// Whether square (a, b) is an obstacle, for `-1 ≤ a ≤ width`, `-1 ≤ b ≤ height` (the
    /// ring around the grid is).
    #[inline]
    fn obstacle(&self, a: i32, b: i32) -> bool {
        let pad = PAD as i32;
        self.padded[((b + pad) * (self.width + 2 * pad) + a + pad) as usize]
    }

    /// Row of the nearest obstacle at or below cell (a, b) in its column (`-1`: the ring).
    #[inline]
    fn below(&self, a: i32, b: i32) -> i32 {
        i32::from(self.below[(b * self.width + a) as usize]) - 1
    }

    /// Row of the nearest obstacle at or above cell (a, b) in its column (`height`: the ring).
    #[inline]
    fn above(&self, a: i32, b: i32) -> i32 {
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
    fn cell_list(&self, i: i32, j: i32, out: &mut Vec<Square>) {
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

impl<'f> ListBuilder<'f> {
    /// The lists of the cells `[x0, x1)` of row `j` by the per-cell outward scan of
    /// [`cell_list`](Self::cell_list) (the same squares), handed to `emit(i, list)` in order.
    /// Cheapest where obstacles are near everywhere: the lookups go to the row's slices, and
    /// cells with an obstacle beside them skip the filter (all their squares touch the cell).
    fn row_scan(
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
struct RowScratch {
    /// Staircase of the lower quadrant on the side being swept: nearest column last.
    lower: Vec<Square>,
    /// Staircase of the upper quadrant on the side being swept: nearest column last.
    upper: Vec<Square>,
    /// The right-side candidates of every cell of the row, and each cell's range of them.
    right: Vec<Square>,
    right_spans: Vec<(u32, u32)>,
    list: Vec<Square>,
    /// The cells of a row left to the exact per-cell scan by [`ListBuilder::row_window`], and
    /// whether the 9 × 9 window may settle them.
    slow: Vec<(i32, bool)>,
}

impl<'f> ListBuilder<'f> {
    /// Adds column `a` (the new nearest column of the sweep) to the staircases of row `j`:
    /// its topmost obstacle below the row and bottommost above it, each replacing the
    /// staircase squares it dominates (as near in y or less, and farther in x).
    #[inline]
    fn push_column(&self, a: i32, j: i32, scratch: &mut RowScratch) {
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
    fn gather(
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
    fn row_lists(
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

/// A candidate's squared gaps at the ends of the cell's intervals: `[gx(i)², gx(i + 1)²,
/// gy(j)², gy(j + 1)²]`.
///
/// Within a cell the squared distance to a square is `gx(u)² + gy(v)²`, each gap either 0 or
/// the distance to a fixed edge outside the cell's interval. So `gx_t² − gx_s²` is linear,
/// convex, or concave with its vertex outside the interval: its maximum is at an end, which
/// makes [`EndGaps2::dominates`] an exact test of "at least as close everywhere in the cell".
#[derive(Clone, Copy)]
struct EndGaps2([i32; 4]);

impl EndGaps2 {
    #[inline]
    fn of(sq: Square, i: i32, j: i32) -> Self {
        let [gx0, gx1] = end_gaps(i32::from(sq[0]), i);
        let [gy0, gy1] = end_gaps(i32::from(sq[1]), j);
        Self([gx0 * gx0, gx1 * gx1, gy0 * gy0, gy1 * gy1])
    }

    /// [`of`](Self::of) the square at `offset` (dx, dy) from the cell (the gaps depend on the
    /// offset only).
    const fn of_offset(offset: [i8; 2]) -> Self {
        let [gx0, gx1] = end_gaps(offset[0] as i32, 0);
        let [gy0, gy1] = end_gaps(offset[1] as i32, 0);
        Self([gx0 * gx0, gx1 * gx1, gy0 * gy0, gy1 * gy1])
    }

    /// Whether `self` is at least as close as `other` everywhere in the cell.
    #[inline]
    const fn dominates(&self, other: &Self) -> bool {
        let [t0, t1, t2, t3] = self.0;
        let [s0, s1, s2, s3] = other.0;
        // `Ord::max` is not `const`.
        const fn max(a: i32, b: i32) -> i32 {
            if a > b {
                a
            } else {
                b
            }
        }
        max(t0 - s0, t1 - s1) + max(t2 - s2, t3 - s3) <= 0
    }
}

/// Keeps in `list` the squares within the radius whose gap to cell (i, j) is below `U`
/// (`u2 = U²`) and, when more than fit the inline slots, only those that no other kept
/// square dominates over the cell.
#[inline]
fn keep_undominated(list: &mut Vec<Square>, i: i32, j: i32, u2: i32, radius2: i32) {
    // Plain in-place compaction (cheaper here than `retain`).
    let limit = u2.min(radius2 + 1);
    let mut kept = 0;
    for k in 0..list.len() {
        let sq = list[k];
        if gap2(i32::from(sq[0]), i32::from(sq[1]), i, j) < limit {
            list[kept] = sq;
            kept += 1;
        }
    }
    list.truncate(kept);
    // The query always evaluates all inline slots, so pruning a list that fits them buys
    // nothing at query time; only longer lists are pruned to what can be nearest.
    if list.len() <= SLOTS {
        return;
    }
    // Usually a handful; longer lists (far from obstacles) take the heap.
    let mut stack = [EndGaps2([0; 4]); 16];
    let mut heap = Vec::new();
    let gaps: &mut [EndGaps2] = if list.len() <= stack.len() {
        &mut stack[..list.len()]
    } else {
        heap.resize(list.len(), EndGaps2([0; 4]));
        &mut heap
    };
    for (g, &sq) in gaps.iter_mut().zip(list.iter()) {
        *g = EndGaps2::of(sq, i, j);
    }
    // Domination is a strict partial order here (two distinct squares never have the same
    // distance over a whole cell), so dropping every dominated square at once keeps exactly
    // the undominated ones, and each dropped one has an undominated dominator.
    let mut kept = 0;
    for k in 0..list.len() {
        let dominated = (0..gaps.len()).any(|m| m != k && gaps[m].dominates(&gaps[k]));
        if !dominated {
            list[kept] = list[k];
            kept += 1;
        }
    }
    list.truncate(kept);
}

/// Gaps of the square's interval starting at `a` to the cell's interval `[i, i + 1]`, at the
/// cell's two ends.
#[inline]
const fn end_gaps(a: i32, i: i32) -> [i32; 2] {
    // `Ord::max` is not `const`.
    const fn gap(a: i32, t: i32) -> i32 {
        let (before, after) = (a - t, t - a - 1);
        let g = if before > after { before } else { after };
        if g > 0 {
            g
        } else {
            0
        }
    }
    [gap(a, i), gap(a, i + 1)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::naive::naive_obstacle_distance_m;

    /// SplitMix64: a tiny deterministic generator for the tests.
    struct Rng(u64);

    impl Rng {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn unit(&mut self) -> f64 {
            (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
        }
        fn below(&mut self, n: usize) -> usize {
            (self.next_u64() % n as u64) as usize
        }
    }

    fn random_grid(rng: &mut Rng, w: usize, h: usize, density: f64) -> Grid {
        let res = [0.05, 0.1, 0.25, 0.5, 1.0, 0.3][rng.below(6)];
        let origin = [rng.unit() * 10.0 - 5.0, rng.unit() * 10.0 - 5.0];
        let mut grid = Grid::new(w, h, res, origin);
        for iy in 0..h {
            for ix in 0..w {
                if rng.unit() < density {
                    grid.set(ix, iy, true);
                }
            }
        }
        grid
    }

    /// A point in or slightly around the map; a third of them on cell edges or corners.
    fn random_point(rng: &mut Rng, grid: &Grid) -> (f64, f64) {
        let (w, h) = (grid.width() as f64, grid.height() as f64);
        let mut u = rng.unit() * (w + 2.0) - 1.0;
        let mut v = rng.unit() * (h + 2.0) - 1.0;
        match rng.below(6) {
            0 => u = u.round(),
            1 => v = v.round(),
            2 => {
                u = u.round();
                v = v.round();
            }
            _ => {}
        }
        let [x0, y0] = grid.origin_m();
        let res = grid.resolution_m();
        (x0 + u * res, y0 + v * res)
    }

    fn check_against_naive(field: &DistanceField, grid: &Grid, rng: &mut Rng, points: usize) {
        for _ in 0..points {
            let (x, y) = random_point(rng, grid);
            let want = naive_obstacle_distance_m(grid, x, y);
            let got = field.distance_m(x, y);
            assert!(
                (got - want).abs() <= 1e-9,
                "distance at ({x}, {y}) on {}x{} res {}: got {got}, naive {want}",
                grid.width(),
                grid.height(),
                grid.resolution_m()
            );
            let cap = rng.unit() * 4.0;
            let capped = field.distance_capped_m(x, y, cap);
            assert!(
                (capped - want.min(cap)).abs() <= 1e-9,
                "capped distance at ({x}, {y}) cap {cap}: got {capped}, naive {want}"
            );
        }
    }

    #[test]
    fn matches_naive_on_random_grids() {
        let mut rng = Rng(7);
        for case in 0..60 {
            let w = 1 + rng.below(30);
            let h = 1 + rng.below(30);
            let density = [0.0, 0.02, 0.1, 0.3, 0.6, 1.0][case % 6];
            let grid = random_grid(&mut rng, w, h, density);
            // Small radii force the column-scan path; large ones the lists everywhere.
            let radius_m = [0.1, 0.6, 3.0, 50.0][rng.below(4)];
            let field = DistanceField::with_exact_radius_m(&grid, radius_m);
            check_against_naive(&field, &grid, &mut rng, 400);
        }
    }

    #[test]
    fn radii_beyond_the_offset_range_are_cut_and_stay_exact() {
        // 0.01 m cells: the default 3 m would be 300 cells, more than the lists' offsets hold.
        let mut rng = Rng(12);
        let mut grid = Grid::new(400, 260, 0.01, [0.0, 0.0]);
        for _ in 0..12 {
            grid.set(rng.below(400), rng.below(260), true);
        }
        let field = DistanceField::new(&grid);
        assert_eq!(field.radius_cells, MAX_RADIUS_CELLS);
        assert!((field.exact_radius_m() - 1.2).abs() < 1e-12);
        check_against_naive(&field, &grid, &mut rng, 3000);
        for cap_m in [0.5, 1.2, 2.0, 3.0] {
            for _ in 0..300 {
                let (x, y) = (rng.unit() * 4.0, rng.unit() * 2.6);
                let exact = naive_obstacle_distance_m(&grid, x, y).min(cap_m);
                let capped = field.distance_capped_m(x, y, cap_m);
                assert!((capped - exact).abs() < 1e-9, "({x}, {y}) cap {cap_m}");
            }
        }
    }

    #[test]
    fn matches_naive_on_a_larger_sparse_grid() {
        let mut rng = Rng(11);
        let grid = random_grid(&mut rng, 90, 70, 0.01);
        for radius_m in [0.2, 1.0, DEFAULT_EXACT_RADIUS_M] {
            let field = DistanceField::with_exact_radius_m(&grid, radius_m);
            check_against_naive(&field, &grid, &mut rng, 2000);
        }
    }

    #[test]
    fn empty_and_full_grids() {
        let mut rng = Rng(3);
        let empty = Grid::new(20, 13, 0.5, [1.0, -2.0]);
        let field = DistanceField::new(&empty);
        check_against_naive(&field, &empty, &mut rng, 1000);
        assert!((field.distance_m(6.0, 1.25) - 3.25).abs() < 1e-12);

        let mut full = Grid::new(9, 4, 0.25, [0.0, 0.0]);
        for iy in 0..4 {
            for ix in 0..9 {
                full.set(ix, iy, true);
            }
        }
        let field = DistanceField::new(&full);
        check_against_naive(&field, &full, &mut rng, 500);

        let nothing = Grid::new(0, 0, 0.5, [0.0, 0.0]);
        let field = DistanceField::new(&nothing);
        assert_eq!(field.distance_m(0.0, 0.0), 0.0);
        assert_eq!(field.distance_capped_m(0.0, 0.0, 1.0), 0.0);
    }

    #[test]
    fn outside_inside_and_nan_are_zero() {
        let rows: Vec<Vec<bool>> = ["....", ".#..", "...."]
            .iter()
            .map(|r| r.chars().map(|c| c == '#').collect())
            .collect();
        let grid = Grid::from_rows_top_first(&rows, 1.0, [0.0, 0.0]).expect("equal rows");
        let field = DistanceField::new(&grid);
        assert_eq!(field.distance_m(1.5, 1.5), 0.0, "inside the obstacle");
        assert_eq!(field.distance_m(-0.1, 1.5), 0.0, "left of the map");
        assert_eq!(field.distance_m(4.0, 1.5), 0.0, "on the right border");
        assert_eq!(field.distance_m(f64::NAN, 1.0), 0.0);
        assert_eq!(field.distance_m(f64::INFINITY, 1.0), 0.0);
        // Corner of the obstacle square to (3, 2.5): hypot(1, 0.5); the border is 0.5 away.
        assert!((field.distance_m(3.0, 2.5) - 0.5).abs() < 1e-12);
        assert!((field.distance_m(2.5, 1.0) - 0.5).abs() < 1e-12);
        assert!((field.distance_m(3.0, 2.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn update_gives_the_lists_of_a_fresh_build() {
        let mut rng = Rng(21);
        for case in 0..25 {
            let (w, h) = (5 + rng.below(40), 5 + rng.below(40));
            let mut grid = random_grid(&mut rng, w, h, [0.0, 0.05, 0.2, 0.5][case % 4]);
            let radius_m = [0.3, 1.0, 3.0][rng.below(3)];
            let mut field = DistanceField::with_exact_radius_m(&grid, radius_m);
            for _ in 0..8 {
                let (x0, y0) = (rng.below(w), rng.below(h));
                let rect = CellRect {
                    min_ix: x0,
                    min_iy: y0,
                    max_ix: (x0 + 1 + rng.below(6)).min(w),
                    max_iy: (y0 + 1 + rng.below(6)).min(h),
                };
                let occupied = rng.below(2) == 0;
                for iy in rect.min_iy..rect.max_iy {
                    for ix in rect.min_ix..rect.max_ix {
                        grid.set(ix, iy, occupied);
                    }
                }
                field.update(&grid, rect);
                let fresh = DistanceField::with_exact_radius_m(&grid, radius_m);
                assert_eq!(field.below, fresh.below);
                assert_eq!(field.above, fresh.above);
                assert_eq!(field.padded, fresh.padded);
                for cell in 0..w * h {
                    assert_eq!(
                        field.squares_of(cell),
                        fresh.squares_of(cell),
                        "cell {cell} of {w}x{h} after painting {rect:?}"
                    );
                }
                check_against_naive(&field, &grid, &mut rng, 100);
            }
        }
    }

    /// The row sweeps and the row scan give, cell by cell, the same squares as the direct
    /// per-cell reference scan.
    #[test]
    fn row_sweeps_match_the_per_cell_reference() {
        let mut rng = Rng(33);
        for case in 0..40 {
            let (w, h) = (1 + rng.below(35), 1 + rng.below(35));
            let density = [0.0, 0.03, 0.1, 0.3, 0.7][case % 5];
            let grid = random_grid(&mut rng, w, h, density);
            let radius_m = [0.2, 0.7, 3.0][rng.below(3)];
            let field = DistanceField::with_exact_radius_m(&grid, radius_m);
            let builder = ListBuilder {
                padded: &field.padded,
                padded_bytes: field.padded.as_bytes(),
                below: &field.below,
                above: &field.above,
                width: w as i32,
                height: h as i32,
                radius: field.radius_cells,
            };
            let (x0, x1) = (rng.below(w), w - rng.below(w / 2 + 1));
            let mut scratch = RowScratch::default();
            let mut reference = Vec::new();
            let mut list = Vec::new();
            for j in 0..h as i32 {
                builder.row_lists(j, x0 as i32, x1.max(x0) as i32, &mut scratch, |i, list| {
                    builder.cell_list(i, j, &mut reference);
                    let mut got = list.to_vec();
                    got.sort_unstable();
                    reference.sort_unstable();
                    assert_eq!(got, reference, "cell ({i}, {j}) of {w}x{h}, case {case}");
                });
                let mut visited = x0 as i32;
                builder.row_scan(j, x0 as i32, x1.max(x0) as i32, &mut list, |i, got| {
                    assert_eq!(i, visited, "row_scan hands the cells in order");
                    visited += 1;
                    builder.cell_list(i, j, &mut reference);
                    let mut got = got.to_vec();
                    got.sort_unstable();
                    reference.sort_unstable();
                    assert_eq!(
                        got, reference,
                        "scan of cell ({i}, {j}), {w}x{h}, case {case}"
                    );
                });
                assert_eq!(visited, x1.max(x0) as i32);
            }
        }
    }

    /// A full build (the 7 × 7 window where it applies, the per-cell scan elsewhere) holds,
    /// cell by cell, the squares of the direct per-cell reference scan.
    #[test]
    fn built_lists_match_the_per_cell_reference() {
        let mut rng = Rng(45);
        for case in 0..64 {
            // Small grids of every kind, and a few as large and dense as the benchmark's
            // (every path of the window build, many times over).
            let large = case >= 60;
            let (w, h) = if large {
                (150 + rng.below(100), 150 + rng.below(100))
            } else {
                (1 + rng.below(45), 1 + rng.below(45))
            };
            let density = [0.05, 0.1, 0.2, 0.4, 0.7, 0.06][case % 6];
            let grid = random_grid(&mut rng, w, h, density);
            let radius_m = if large {
                3.0
            } else {
                [0.2, 0.7, 3.0, 50.0][rng.below(4)]
            };
            let field = DistanceField::with_exact_radius_m(&grid, radius_m);
            let builder = ListBuilder {
                padded: &field.padded,
                padded_bytes: field.padded.as_bytes(),
                below: &field.below,
                above: &field.above,
                width: w as i32,
                height: h as i32,
                radius: field.radius_cells,
            };
            let mut reference = Vec::new();
            for j in 0..h {
                for i in 0..w {
                    builder.cell_list(i as i32, j as i32, &mut reference);
                    reference.sort_unstable();
                    reference.dedup();
                    assert_eq!(
                        field.squares_of(j * w + i),
                        reference,
                        "cell ({i}, {j}) of {w}x{h}, density {density}, case {case}"
                    );
                }
            }
        }
    }

    #[test]
    fn update_with_another_size_rebuilds() {
        let grid = Grid::new(10, 10, 0.5, [0.0, 0.0]);
        let mut field = DistanceField::new(&grid);
        let mut bigger = Grid::new(20, 12, 0.5, [0.0, 0.0]);
        bigger.set(15, 6, true);
        field.update(&bigger, CellRect::cell(15, 6));
        let mut rng = Rng(5);
        check_against_naive(&field, &bigger, &mut rng, 500);
    }

    #[test]
    fn lists_stay_short_on_dense_maps() {
        let mut rng = Rng(9);
        let mut grid = Grid::new(240, 240, 0.05, [0.0, 0.0]);
        for iy in 0..240 {
            for ix in 0..240 {
                if rng.unit() < 0.4 {
                    grid.set(ix, iy, true);
                }
            }
        }
        let stats = DistanceField::new(&grid).stats();
        let mean = stats.entries as f64 / stats.cells as f64;
        assert!(mean < 3.0, "mean list length {mean}");
        assert!(
            stats.max_list_len <= 12,
            "longest list {}",
            stats.max_list_len
        );
    }
}
