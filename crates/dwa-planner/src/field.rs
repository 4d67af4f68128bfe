//! The distance structure: exact distance from any point to the nearest obstacle square or the
//! map border, answered in a few nanoseconds.
//!
//! # How it works
//!
//! Work in cell units (`u = (x − x0) / res`). For a point `p` in the free cell `C = (i, j)`, an
//! obstacle square `S = (a, b)` is one of
//! - in the same row or column as `C`: then only the nearest obstacle to the left, right,
//!   below and above in that row or column can be nearest (the "blockers"); or
//! - strictly diagonal, in one of the four quadrants around `C`: then its distance to `p` is the
//!   distance to its corner facing `C`, and within a quadrant a square that is at least as close
//!   in both axes (closer in x *and* in y) dominates the other for every point of `C`. So only
//!   the Pareto staircase of each quadrant can be nearest.
//!
//! The staircase of a quadrant is the staircase of its two neighbours' quadrants merged (plus
//! the square at the quadrant's apex, which dominates all), so four raster sweeps compute every
//! staircase in O(cells · staircase length), integer arithmetic only. Each cell then keeps the
//! blockers and staircase squares whose distance to the cell rectangle is at most
//! `U = min over candidates of their farthest distance to the cell` (no point of the cell can be
//! farther than `U` from its nearest obstacle). A query is one cell lookup and a min over that
//! short list (typically one to four squares); obstacle cells hold themselves and answer 0.
//!
//! Lists only hold squares within `exact_radius_m` of their cell. That keeps the structure
//! local: an edit changes only cells within that radius, so [`DistanceField::update`] rebuilds a
//! small window. Points farther than the radius from every obstacle get an exact answer from a
//! slower column scan (per column, the nearest obstacle above and below each row), and
//! [`DistanceField::distance_capped_m`] skips even that when the cap is within the radius.
//!
//! Architecture invariant: the lists of a cell depend only on the grid within
//! `exact_radius + 2` cells of it, so `update` after an edit gives exactly the lists of a
//! fresh build (tested).

use crate::grid::{CellRect, Grid};

/// The default radius within which answers come from the per-cell lists (metres). The planner
/// needs exact values up to about 2.5 m plus the robot radius.
pub const DEFAULT_EXACT_RADIUS_M: f64 = 3.0;

/// Largest supported grid side, in cells (list entries store cell indices as `i16`, with a
/// one-cell border ring). Map files are limited to 4096 × 4096 by the loader.
pub const MAX_SIDE_CELLS: usize = 16_000;

/// An obstacle square by cell index; `-1` and `width` / `height` are the border ring.
type Square = [i16; 2];

/// A range of `entries`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Span {
    start: u32,
    len: u32,
}

impl Span {
    #[inline]
    fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.start as usize + self.len as usize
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
}

/// Exact distance to the nearest obstacle boundary (obstacle squares and the map border).
///
/// # Performance
/// `new` is linear in the cells (times the staircase length, small in practice);
/// `update` rebuilds a window of about `(edit + 4 · exact_radius)²` cells; queries near
/// obstacles cost a cell lookup plus a few multiply-adds.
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
    /// `radius_cells²` as f64, in cell units².
    radius2_cells: f64,
    /// Per cell (`iy * width + ix`): its candidate list in `entries`.
    spans: Vec<Span>,
    entries: Vec<Square>,
    /// Entries no span points to any more (replaced by `update`).
    garbage: usize,
    /// Per cell: 1 + row of the nearest obstacle at or below it in its column, 0 = none.
    below: Vec<u16>,
    /// Per cell: row of the nearest obstacle at or above it in its column, `height` = none.
    above: Vec<u16>,
}

impl DistanceField {
    /// Builds the structure for `grid` with the default exact radius
    /// ([`DEFAULT_EXACT_RADIUS_M`]).
    ///
    /// # Panics
    /// If a side of the grid exceeds [`MAX_SIDE_CELLS`] (map loading refuses such grids).
    pub fn new(grid: &Grid) -> Self {
        Self::with_exact_radius_m(grid, DEFAULT_EXACT_RADIUS_M)
    }

    /// Builds the structure with lists covering distances up to at least `radius_m`
    /// (rounded up to whole cells, at least one). Larger radii make more queries take the fast
    /// path and make `new` and `update` slower; [`distance_m`](Self::distance_m) is exact
    /// whatever the radius. A non-finite or non-positive radius takes the default.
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
        let limit = (width.max(height) + 2) as f64;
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
            spans: vec![Span::default(); cells],
            entries: Vec::new(),
            garbage: 0,
            below: vec![0; cells],
            above: vec![0; cells],
        };
        field.build_columns(grid, 0, width);
        field.rebuild_region(grid, grid.full_rect());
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
        self.build_columns(grid, changed.min_ix, changed.max_ix);
        // A cell's list depends on the grid within radius + 2 cells of it (module docs).
        let margin = self.radius_cells as usize + 2;
        let region = CellRect {
            min_ix: changed.min_ix.saturating_sub(margin),
            min_iy: changed.min_iy.saturating_sub(margin),
            max_ix: (changed.max_ix + margin).min(self.width),
            max_iy: (changed.max_iy + margin).min(self.height),
        };
        self.rebuild_region(grid, region);
        if self.garbage > 1024 && self.garbage > self.entries.len() / 2 {
            self.compact();
        }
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
        let (i, j) = (u as usize, v as usize);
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
        let (i, j) = (u as usize, v as usize);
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

    /// Size figures (entries, longest list, far cells).
    pub fn stats(&self) -> FieldStats {
        let mut entries = 0;
        let mut max_list_len = 0;
        let mut far_cells = 0;
        for span in &self.spans {
            entries += span.len as usize;
            max_list_len = max_list_len.max(span.len as usize);
            far_cells += usize::from(span.len == 0);
        }
        FieldStats {
            cells: self.spans.len(),
            entries,
            max_list_len,
            far_cells,
        }
    }

    /// Minimum squared distance (cell units²) from (u, v) in cell (i, j) to the squares in the
    /// cell's list; infinity for an empty list.
    #[inline]
    fn list_min2(&self, i: usize, j: usize, u: f64, v: f64) -> f64 {
        let span = self.spans[j * self.width + i];
        let mut best = f64::INFINITY;
        for &[a, b] in &self.entries[span.range()] {
            let (a, b) = (f64::from(a), f64::from(b));
            let gx = gap(u, a);
            let gy = gap(v, b);
            let d2 = gx * gx + gy * gy;
            best = if d2 < best { d2 } else { best };
        }
        best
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

    /// Recomputes `below` and `above` for the columns `[c0, c1)`.
    fn build_columns(&mut self, grid: &Grid, c0: usize, c1: usize) {
        let (w, h) = (self.width, self.height);
        let cells = grid.cells();
        for j in 0..h {
            let row = j * w;
            for c in c0..c1 {
                self.below[row + c] = if cells[row + c] {
                    (j + 1) as u16
                } else if j > 0 {
                    self.below[row - w + c]
                } else {
                    0
                };
            }
        }
        for j in (0..h).rev() {
            let row = j * w;
            for c in c0..c1 {
                self.above[row + c] = if cells[row + c] {
                    j as u16
                } else if j + 1 < h {
                    self.above[row + w + c]
                } else {
                    h as u16
                };
            }
        }
    }

    /// Recomputes the lists of the cells in `region` (`below` / `above` must be current).
    fn rebuild_region(&mut self, grid: &Grid, region: CellRect) {
        if region.is_empty() {
            return;
        }
        let builder = RegionBuilder::new(grid, region, self.radius_cells);
        let below = &self.below;
        let above = &self.above;
        let width = self.width;
        let column_blockers = |i: i32, j: i32| -> (i32, i32) {
            let k = j as usize * width + i as usize;
            (i32::from(below[k]) - 1, i32::from(above[k]))
        };
        let bottom_up = builder.bottom_up(&column_blockers);
        let spans = &mut self.spans;
        let entries = &mut self.entries;
        let garbage = &mut self.garbage;
        builder.top_down(&column_blockers, &bottom_up, |i, j, list| {
            let span = &mut spans[j * width + i];
            *garbage += span.len as usize;
            *span = Span {
                start: entries.len() as u32,
                len: list.len() as u32,
            };
            entries.extend_from_slice(list);
        });
    }

    /// Drops entries that no span points to any more.
    fn compact(&mut self) {
        let mut entries = Vec::with_capacity(self.entries.len() - self.garbage);
        for span in &mut self.spans {
            let start = entries.len() as u32;
            entries.extend_from_slice(&self.entries[span.range()]);
            span.start = start;
        }
        self.entries = entries;
        self.garbage = 0;
    }
}

/// Gap between coordinate `t` and the unit interval `[a, a + 1]` (0 inside).
#[inline(always)]
fn gap(t: f64, a: f64) -> f64 {
    let before = a - t;
    let after = t - a - 1.0;
    let g = if before > after { before } else { after };
    if g > 0.0 {
        g
    } else {
        0.0
    }
}

fn clamp_rect(rect: CellRect, width: usize, height: usize) -> CellRect {
    CellRect {
        min_ix: rect.min_ix.min(width),
        min_iy: rect.min_iy.min(height),
        max_ix: rect.max_ix.min(width),
        max_iy: rect.max_iy.min(height),
    }
}

/// One of the four diagonal quadrants around a cell, as signs: `sx = 1` for squares to the
/// left (a < i), `-1` to the right; `sy` likewise for below / above. With keys
/// `kx = sx · a`, `ky = sy · b`, a larger key is closer, and the gap to cell (i, j) is
/// `sx · i − kx − 1` (and likewise in y).
#[derive(Clone, Copy)]
struct Quadrant {
    sx: i32,
    sy: i32,
}

const LOWER_LEFT: Quadrant = Quadrant { sx: 1, sy: 1 };
const LOWER_RIGHT: Quadrant = Quadrant { sx: -1, sy: 1 };
const UPPER_LEFT: Quadrant = Quadrant { sx: 1, sy: -1 };
const UPPER_RIGHT: Quadrant = Quadrant { sx: -1, sy: -1 };

/// The staircases of one row of a sweep, indexed by column within the window.
struct RowStairs {
    squares: Vec<Square>,
    spans: Vec<Span>,
}

impl RowStairs {
    fn new(columns: usize) -> Self {
        Self {
            squares: Vec::new(),
            spans: vec![Span::default(); columns],
        }
    }
}

/// Squared gap (cell units²) between square (a, b) and cell (i, j).
#[inline]
fn gap2(a: i32, b: i32, i: i32, j: i32) -> i32 {
    let gx = ((a - i).abs() - 1).max(0);
    let gy = ((b - j).abs() - 1).max(0);
    gx * gx + gy * gy
}

/// Squared distance (cell units²) from square (a, b) to the farthest point of cell (i, j): no
/// point of the cell is farther than this from its nearest obstacle.
#[inline]
fn far2(a: i32, b: i32, i: i32, j: i32) -> i32 {
    (a - i) * (a - i) + (b - j) * (b - j)
}

/// The nearest obstacles in the cell's own row and column that are within the radius.
#[derive(Clone, Copy)]
struct Blockers {
    left: Option<i32>,
    right: Option<i32>,
    below: Option<i32>,
    above: Option<i32>,
}

impl Blockers {
    /// Whether the diagonal square (a, b) of quadrant `q` is dominated by a blocker: a
    /// blocker in the same row at least as close in x (or column, in y) is at least as close
    /// for every point of the cell.
    #[inline]
    fn dominates(&self, q: Quadrant, a: i32, b: i32) -> bool {
        let by_row = if q.sx > 0 { self.left } else { self.right };
        let by_column = if q.sy > 0 { self.below } else { self.above };
        by_row.is_some_and(|r| q.sx * a <= q.sx * r)
            || by_column.is_some_and(|c| q.sy * b <= q.sy * c)
    }

    /// The blockers as squares of cell (i, j).
    fn squares(&self, i: i32, j: i32) -> impl Iterator<Item = (i32, i32)> {
        [
            self.left.map(|a| (a, j)),
            self.right.map(|a| (a, j)),
            self.below.map(|b| (i, b)),
            self.above.map(|b| (i, b)),
        ]
        .into_iter()
        .flatten()
    }
}

/// Builds the lists of one region of cells: sweeps over the region widened by the radius
/// (the staircases of the region's cells only hold squares within the radius, so the window
/// sees all of them), then assembles each cell's list.
struct RegionBuilder<'g> {
    cells: &'g [bool],
    width: i32,
    height: i32,
    radius: i32,
    radius2: i32,
    region: [i32; 4],
    /// Window columns `[wx0, wx1)`.
    wx0: i32,
    wx1: i32,
}

/// The filtered lower-quadrant squares of each region cell, from the bottom-up sweep.
struct BottomUp {
    squares: Vec<Square>,
    spans: Vec<Span>,
}

impl<'g> RegionBuilder<'g> {
    fn new(grid: &'g Grid, region: CellRect, radius: i32) -> Self {
        let (width, height) = (grid.width() as i32, grid.height() as i32);
        let region = [
            region.min_ix as i32,
            region.min_iy as i32,
            region.max_ix as i32,
            region.max_iy as i32,
        ];
        Self {
            cells: grid.cells(),
            width,
            height,
            radius,
            radius2: radius * radius,
            region,
            wx0: (region[0] - radius).max(0),
            wx1: (region[2] + radius).min(width),
        }
    }

    /// Whether square (a, b) is an obstacle; everything outside the grid is.
    #[inline]
    fn obstacle(&self, a: i32, b: i32) -> bool {
        a < 0
            || b < 0
            || a >= self.width
            || b >= self.height
            || self.cells[(b * self.width + a) as usize]
    }

    fn region_columns(&self) -> usize {
        (self.region[2] - self.region[0]) as usize
    }

    /// The staircases of row `j` for quadrant `q`, from the previous row's (`prev`, the row
    /// at `j − q.sy`; `None` at the window's first row).
    fn sweep_row(&self, q: Quadrant, j: i32, prev: Option<&RowStairs>, cur: &mut RowStairs) {
        cur.squares.clear();
        let columns = (self.wx1 - self.wx0) as usize;
        let mut previous: Option<Span> = None;
        for step in 0..columns {
            let k = if q.sx > 0 { step } else { columns - 1 - step };
            let i = self.wx0 + k as i32;
            let start = cur.squares.len();
            let (apex_a, apex_b) = (i - q.sx, j - q.sy);
            if self.obstacle(apex_a, apex_b) {
                // The apex square is at least as close in both axes as any other.
                cur.squares.push([apex_a as i16, apex_b as i16]);
            } else {
                let from_side = previous.map_or(0..0, Span::range);
                let from_prev = prev.map_or(&[][..], |p| &p.squares[p.spans[k].range()]);
                merge_staircases(&mut cur.squares, from_side, from_prev, q, i, j, self.radius2);
            }
            let span = Span {
                start: start as u32,
                len: (cur.squares.len() - start) as u32,
            };
            cur.spans[k] = span;
            previous = Some(span);
        }
    }

    /// The row blockers of the region's cells in row `j` (only those within the radius).
    fn row_blockers(&self, j: i32, left: &mut Vec<Option<i32>>, right: &mut Vec<Option<i32>>) {
        let [x0, _, x1, _] = self.region;
        let reach = self.radius + 1;
        left.clear();
        right.clear();
        let mut last = ((x0 - 1 - reach).max(-1)..x0)
            .rev()
            .find(|&a| self.obstacle(a, j));
        for i in x0..x1 {
            left.push(last.filter(|&a| i - a - 1 <= self.radius));
            if self.obstacle(i, j) {
                last = Some(i);
            }
        }
        let mut last = (x1..=(x1 + reach).min(self.width)).find(|&a| self.obstacle(a, j));
        right.resize(left.len(), None);
        for i in (x0..x1).rev() {
            right[(i - x0) as usize] = last.filter(|&a| a - i - 1 <= self.radius);
            if self.obstacle(i, j) {
                last = Some(i);
            }
        }
    }

    fn blockers(
        &self,
        j: i32,
        left: Option<i32>,
        right: Option<i32>,
        column: (i32, i32),
    ) -> Blockers {
        let (below, above) = column;
        Blockers {
            left,
            right,
            below: Some(below).filter(|&b| j - b - 1 <= self.radius),
            above: Some(above).filter(|&b| b - j - 1 <= self.radius),
        }
    }

    /// Sweeps rows upward (lower quadrants) and keeps, for each free region cell, its lower
    /// staircase squares that can matter.
    fn bottom_up(&self, column_blockers: &dyn Fn(i32, i32) -> (i32, i32)) -> BottomUp {
        let [x0, y0, x1, y1] = self.region;
        let columns = (self.wx1 - self.wx0) as usize;
        let mut out = BottomUp {
            squares: Vec::new(),
            spans: vec![Span::default(); self.region_columns() * (y1 - y0) as usize],
        };
        let mut ll = (RowStairs::new(columns), RowStairs::new(columns));
        let mut lr = (RowStairs::new(columns), RowStairs::new(columns));
        let (mut left, mut right) = (Vec::new(), Vec::new());
        let first = (y0 - self.radius).max(0);
        for j in first..y1 {
            let has_prev = j > first;
            self.sweep_row(LOWER_LEFT, j, has_prev.then_some(&ll.0), &mut ll.1);
            self.sweep_row(LOWER_RIGHT, j, has_prev.then_some(&lr.0), &mut lr.1);
            if j >= y0 {
                self.row_blockers(j, &mut left, &mut right);
                for i in x0..x1 {
                    let r = (i - x0) as usize;
                    let slot = (j - y0) as usize * self.region_columns() + r;
                    if self.obstacle(i, j) {
                        continue;
                    }
                    let blk = self.blockers(j, left[r], right[r], column_blockers(i, j));
                    let k = (i - self.wx0) as usize;
                    let quads = [
                        (LOWER_LEFT, &ll.1.squares[ll.1.spans[k].range()]),
                        (LOWER_RIGHT, &lr.1.squares[lr.1.spans[k].range()]),
                    ];
                    let start = out.squares.len();
                    self.keep_candidates(i, j, &blk, &quads, &[], &mut out.squares, false);
                    out.spans[slot] = Span {
                        start: start as u32,
                        len: (out.squares.len() - start) as u32,
                    };
                }
            }
            std::mem::swap(&mut ll.0, &mut ll.1);
            std::mem::swap(&mut lr.0, &mut lr.1);
        }
        out
    }

    /// Sweeps rows downward (upper quadrants) and hands each region cell's final list to
    /// `emit(i, j, list)`.
    fn top_down(
        &self,
        column_blockers: &dyn Fn(i32, i32) -> (i32, i32),
        bottom_up: &BottomUp,
        mut emit: impl FnMut(usize, usize, &[Square]),
    ) {
        let [x0, y0, x1, y1] = self.region;
        let columns = (self.wx1 - self.wx0) as usize;
        let mut ul = (RowStairs::new(columns), RowStairs::new(columns));
        let mut ur = (RowStairs::new(columns), RowStairs::new(columns));
        let (mut left, mut right) = (Vec::new(), Vec::new());
        let mut list: Vec<Square> = Vec::new();
        let first = (y1 + self.radius).min(self.height) - 1;
        for j in (y0..=first).rev() {
            let has_prev = j < first;
            self.sweep_row(UPPER_LEFT, j, has_prev.then_some(&ul.0), &mut ul.1);
            self.sweep_row(UPPER_RIGHT, j, has_prev.then_some(&ur.0), &mut ur.1);
            if j < y1 {
                self.row_blockers(j, &mut left, &mut right);
                for i in x0..x1 {
                    let r = (i - x0) as usize;
                    list.clear();
                    if self.obstacle(i, j) {
                        list.push([i as i16, j as i16]);
                    } else {
                        let blk = self.blockers(j, left[r], right[r], column_blockers(i, j));
                        let k = (i - self.wx0) as usize;
                        let slot = (j - y0) as usize * self.region_columns() + r;
                        let quads = [
                            (UPPER_LEFT, &ul.1.squares[ul.1.spans[k].range()]),
                            (UPPER_RIGHT, &ur.1.squares[ur.1.spans[k].range()]),
                        ];
                        let lower = &bottom_up.squares[bottom_up.spans[slot].range()];
                        self.keep_candidates(i, j, &blk, &quads, lower, &mut list, true);
                    }
                    emit(i as usize, j as usize, &list);
                }
            }
            std::mem::swap(&mut ul.0, &mut ul.1);
            std::mem::swap(&mut ur.0, &mut ur.1);
        }
    }

    /// Appends to `out` the candidates of free cell (i, j) that can be nearest to some point
    /// of it: squares not dominated by a blocker whose gap to the cell is at most
    /// `min(U, radius)`, `U` the smallest farthest-distance of any candidate. `settled` are
    /// squares already filtered (the lower quadrants); `with_blockers` adds the blockers.
    #[allow(clippy::too_many_arguments)]
    fn keep_candidates(
        &self,
        i: i32,
        j: i32,
        blk: &Blockers,
        quads: &[(Quadrant, &[Square]); 2],
        settled: &[Square],
        out: &mut Vec<Square>,
        with_blockers: bool,
    ) {
        let mut u2 = i32::MAX;
        for (a, b) in blk.squares(i, j) {
            u2 = u2.min(far2(a, b, i, j));
        }
        for &[a, b] in quads.iter().flat_map(|(_, s)| s.iter()).chain(settled) {
            u2 = u2.min(far2(i32::from(a), i32::from(b), i, j));
        }
        let t2 = u2.min(self.radius2);
        if with_blockers {
            for (a, b) in blk.squares(i, j) {
                if gap2(a, b, i, j) <= t2 {
                    out.push([a as i16, b as i16]);
                }
            }
        }
        for &sq in settled {
            if gap2(i32::from(sq[0]), i32::from(sq[1]), i, j) <= t2 {
                out.push(sq);
            }
        }
        for &(q, squares) in quads {
            for &sq in squares {
                let (a, b) = (i32::from(sq[0]), i32::from(sq[1]));
                if !blk.dominates(q, a, b) && gap2(a, b, i, j) <= t2 {
                    out.push(sq);
                }
            }
        }
    }
}

/// Appends to `out` the staircase of quadrant `q` of cell (i, j): the Pareto-closest squares
/// of the union of `out[side]` (the neighbouring cell's staircase along the row) and
/// `from_prev` (the previous row's), each ordered by `kx` descending (`ky` ascending), keeping
/// only squares within the radius.
fn merge_staircases(
    out: &mut Vec<Square>,
    side: std::ops::Range<usize>,
    from_prev: &[Square],
    q: Quadrant,
    i: i32,
    j: i32,
    radius2: i32,
) {
    let key = |s: Square| (q.sx * i32::from(s[0]), q.sy * i32::from(s[1]));
    let (cx, cy) = (q.sx * i, q.sy * j);
    let (mut ia, end_a) = (side.start, side.end);
    let mut ib = 0;
    let mut max_ky = i32::MIN;
    loop {
        let take_side = match (ia < end_a, ib < from_prev.len()) {
            (false, false) => break,
            (true, false) => true,
            (false, true) => false,
            (true, true) => key(out[ia]) >= key(from_prev[ib]),
        };
        let s = if take_side {
            ia += 1;
            out[ia - 1]
        } else {
            ib += 1;
            from_prev[ib - 1]
        };
        let (kx, ky) = key(s);
        if ky > max_ky {
            // Not dominated by an earlier (closer in x, at least as close in y) square. Even
            // when it lies beyond the radius, it dominates the squares after it.
            max_ky = ky;
            let gx = cx - kx - 1;
            let gy = cy - ky - 1;
            if gx * gx + gy * gy <= radius2 {
                out.push(s);
            }
        }
    }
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
                for cell in 0..w * h {
                    assert_eq!(
                        &field.entries[field.spans[cell].range()],
                        &fresh.entries[fresh.spans[cell].range()],
                        "cell {} of {w}x{h} after painting {rect:?}",
                        cell
                    );
                }
                check_against_naive(&field, &grid, &mut rng, 100);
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
        assert!(stats.max_list_len <= 12, "longest list {}", stats.max_list_len);
    }
}
