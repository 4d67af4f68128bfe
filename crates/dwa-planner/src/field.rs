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
//! few dozen bit operations (`Window::list`; a dozen when the nearest obstacle is diagonal or
//! two cells away on an axis, the commonest cases); cells with more than four such squares
//! keep those no other dominates (a compile-time table per window bit); cells 3–4 cells from
//! the nearest obstacle take a 9 × 9 window through the same N × N builder; the rest take the
//! outward scan (tested to agree cell by cell).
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

mod added;
mod cells;
mod columns;
#[allow(unsafe_code)]
mod kernel;
mod scan;
mod sweep;
#[cfg(test)]
mod tests;
mod window;

use std::collections::BTreeMap;

use crate::cell_buffer::CellBuffer;
use crate::grid::{CellRect, Grid};
use cells::*;
use kernel::slots_min2;
use sweep::RowScratch;
use window::*;

/// The default radius within which answers come from the per-cell lists (metres). The planner
/// needs exact values up to about 2.5 m plus the robot radius.
pub const DEFAULT_EXACT_RADIUS_M: f64 = 3.0;

/// Largest supported grid side, in cells (lists store cell indices as `i16`, with a one-cell
/// border ring). Map files are limited to 4096 × 4096 by the loader.
pub const MAX_SIDE_CELLS: usize = 16_000;

/// Largest exact radius in cells (list offsets are `i8`); larger radii are cut to it, which
/// only sends more far queries to the exact column scan.
pub const MAX_RADIUS_CELLS: i32 = 120;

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
        let obstacles = grid.obstacle_count();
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
            scan_cells: obstacles * 20 >= cells,
        };
        field.copy_cells(grid, grid.full_rect());
        field.build_columns(grid, 0, width);
        if obstacles == 0 {
            field.build_empty_lists();
        } else {
            field.rebuild_region(grid.full_rect());
        }
        field
    }

    /// The lists of a grid with no obstacle: only the border ring is near, so the cells
    /// farther than the radius from it have no list and only the band along the border is
    /// computed (an empty known grid is built at the start of every sensor run).
    fn build_empty_lists(&mut self) {
        let (w, h) = (self.width, self.height);
        self.lists = CellBuffer::filled(w * h, CellList::EMPTY);
        // A cell's list depends on the grid within radius + 2 cells of it (module docs).
        let band = self.radius_cells as usize + 2;
        let spans = (0..h).flat_map(|j| {
            let whole = j < band || j + band >= h || 2 * band >= w;
            let (left, right) = if whole {
                ((j, 0, w), None)
            } else {
                ((j, 0, band), Some((j, w - band, w)))
            };
            std::iter::once(left).chain(right)
        });
        self.rebuild_spans(spans);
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
        self.distance_capped_from_m(x, y, cap_m, f64::INFINITY)
    }

    /// [`distance_capped_m`](Self::distance_capped_m)`(x, y, cap_m)` for each `x` of `xs`,
    /// into `out` (as long as `xs`): the same values, for a run of points along a row at a
    /// time. It reads the per-cell lists in order and skips the square root where a list's
    /// squared distance already gives the cap.
    pub fn distances_capped_m(&self, xs: &[f64], y: f64, cap_m: f64, out: &mut [f64]) {
        // The smallest squared distance (cell units²) taken to give the cap: `sqrt` and the
        // product with the resolution are correctly rounded, so monotone, and the check makes
        // that smallest one give at least the cap, and so every larger one. A positive cap
        // only: an answer equal to it then has its bits.
        let t = cap_m * self.inv_resolution;
        let t2 = t * t * (1.0 + 1e-9);
        let capped2 = if cap_m > 0.0 && t2.is_finite() && t2.sqrt() * self.resolution_m >= cap_m {
            t2
        } else {
            f64::INFINITY
        };
        for (&x, d) in xs.iter().zip(out) {
            *d = self.distance_capped_from_m(x, y, cap_m, capped2);
        }
    }

    /// `distance_capped_m(x, y, cap_m)`, taking a list's squared distance of at least
    /// `capped2` to give `cap_m` (see `distances_capped_m`).
    #[inline(always)]
    fn distance_capped_from_m(&self, x: f64, y: f64, cap_m: f64, capped2: f64) -> f64 {
        let u = (x - self.origin_m[0]) * self.inv_resolution;
        let v = (y - self.origin_m[1]) * self.inv_resolution;
        if !(u >= 0.0 && v >= 0.0 && u < self.width_f && v < self.height_f) {
            return cap_m.min(0.0);
        }
        // In range, so the narrow conversion is exact (and cheaper than to usize).
        let (i, j) = (u as i32 as usize, v as i32 as usize);
        let d2 = self.list_min2(i, j, u, v);
        if d2 <= self.radius2_cells {
            if d2 >= capped2 {
                return cap_m;
            }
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

    /// Recomputes the lists of the cells in `region` (`padded`, `below` and `above` must be
    /// current). A full build starts with `lists` empty and pushes the cells in order (one
    /// pass over the largest array instead of filling it first and then overwriting it).
    fn rebuild_region(&mut self, region: CellRect) {
        let spans = (region.min_iy..region.max_iy).map(|j| (j, region.min_ix, region.max_ix));
        self.rebuild_spans(spans);
    }

    /// Recomputes the lists of the cells of `spans` (row, first column, one past the last; not
    /// empty, rows ascending for a full build), as [`rebuild_region`](Self::rebuild_region).
    fn rebuild_spans(&mut self, spans: impl IntoIterator<Item = (usize, usize, usize)>) {
        let builder = ListBuilder {
            padded: &self.padded,
            padded_bytes: self.padded.as_bytes(),
            below: &self.below,
            above: &self.above,
            width: self.width as i32,
            height: self.height as i32,
            radius: self.radius_cells,
        };
        builder.rebuild_into(spans, self.scan_cells, &mut self.lists, &mut self.overflow);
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
