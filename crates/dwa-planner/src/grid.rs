//! The occupancy grid: square cells of `resolution_m`, row 0 at the bottom (lowest y).
//!
//! Map files list rows top first; [`Grid::from_rows_top_first`] and [`Grid::rows_top_first`]
//! convert. Everything else in the crate indexes cells as `(ix, iy)` with `iy` growing upward,
//! so that cell `(ix, iy)` covers `[x0 + ix·res, x0 + (ix+1)·res] × [y0 + iy·res, y0 + (iy+1)·res]`.

use serde::{Deserialize, Serialize};

/// A rectangle of cells, inclusive of `min`, exclusive of `max`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellRect {
    /// First column.
    pub min_ix: usize,
    /// First row.
    pub min_iy: usize,
    /// One past the last column.
    pub max_ix: usize,
    /// One past the last row.
    pub max_iy: usize,
}

impl CellRect {
    /// The rectangle of one cell.
    pub fn cell(ix: usize, iy: usize) -> Self {
        Self {
            min_ix: ix,
            min_iy: iy,
            max_ix: ix + 1,
            max_iy: iy + 1,
        }
    }

    /// Whether the rectangle holds no cell.
    pub fn is_empty(&self) -> bool {
        self.min_ix >= self.max_ix || self.min_iy >= self.max_iy
    }

    /// The smallest rectangle holding both.
    pub fn union(&self, other: &CellRect) -> CellRect {
        if self.is_empty() {
            return *other;
        }
        if other.is_empty() {
            return *self;
        }
        CellRect {
            min_ix: self.min_ix.min(other.min_ix),
            min_iy: self.min_iy.min(other.min_iy),
            max_ix: self.max_ix.max(other.max_ix),
            max_iy: self.max_iy.max(other.max_iy),
        }
    }
}

/// An occupancy grid in the world frame (metres, y up).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin_m: [f64; 2],
    /// `cells[iy * width + ix]`, `iy = 0` at the bottom.
    cells: Vec<bool>,
}

impl Grid {
    /// An all-free grid. `resolution_m` must be positive and finite (checked by the map loader
    /// and by `Params`-style validation at the edges; here it is the caller's promise).
    pub fn new(width: usize, height: usize, resolution_m: f64, origin_m: [f64; 2]) -> Self {
        Self {
            width,
            height,
            resolution_m,
            origin_m,
            cells: vec![false; width * height],
        }
    }

    /// Builds a grid from rows listed top first (as in map files), `true` = obstacle.
    /// Returns `None` when the rows have unequal lengths.
    pub fn from_rows_top_first(
        rows: &[Vec<bool>],
        resolution_m: f64,
        origin_m: [f64; 2],
    ) -> Option<Self> {
        let height = rows.len();
        let width = rows.first().map_or(0, |r| r.len());
        if rows.iter().any(|r| r.len() != width) {
            return None;
        }
        let mut grid = Self::new(width, height, resolution_m, origin_m);
        for (row_from_top, row) in rows.iter().enumerate() {
            let iy = height - 1 - row_from_top;
            for (ix, &occupied) in row.iter().enumerate() {
                grid.cells[iy * width + ix] = occupied;
            }
        }
        Some(grid)
    }

    /// The rows, top first, `true` = obstacle.
    pub fn rows_top_first(&self) -> Vec<Vec<bool>> {
        (0..self.height)
            .rev()
            .map(|iy| self.cells[iy * self.width..(iy + 1) * self.width].to_vec())
            .collect()
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Side of a cell (metres).
    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// World position of the lower-left corner of cell (0, 0).
    pub fn origin_m(&self) -> [f64; 2] {
        self.origin_m
    }

    /// World position of the upper-right corner of the grid.
    pub fn max_corner_m(&self) -> [f64; 2] {
        [
            self.origin_m[0] + self.width as f64 * self.resolution_m,
            self.origin_m[1] + self.height as f64 * self.resolution_m,
        ]
    }

    /// Row-major cells, `iy = 0` at the bottom.
    pub fn cells(&self) -> &[bool] {
        &self.cells
    }

    /// Whether cell (ix, iy) is an obstacle; cells outside the grid count as obstacles.
    pub fn is_obstacle(&self, ix: usize, iy: usize) -> bool {
        ix >= self.width || iy >= self.height || self.cells[iy * self.width + ix]
    }

    /// Sets one cell; returns whether it changed. Cells outside the grid are ignored.
    pub fn set(&mut self, ix: usize, iy: usize, occupied: bool) -> bool {
        if ix >= self.width || iy >= self.height {
            return false;
        }
        let cell = &mut self.cells[iy * self.width + ix];
        let changed = *cell != occupied;
        *cell = occupied;
        changed
    }

    /// The cell holding world point (x, y), or `None` outside the grid.
    pub fn cell_at(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let fx = (x - self.origin_m[0]) / self.resolution_m;
        let fy = (y - self.origin_m[1]) / self.resolution_m;
        if !(fx >= 0.0 && fy >= 0.0) {
            return None;
        }
        let (ix, iy) = (fx as usize, fy as usize);
        (ix < self.width && iy < self.height).then_some((ix, iy))
    }

    /// World position of the lower-left corner of cell (ix, iy).
    pub fn cell_min_corner_m(&self, ix: usize, iy: usize) -> [f64; 2] {
        [
            self.origin_m[0] + ix as f64 * self.resolution_m,
            self.origin_m[1] + iy as f64 * self.resolution_m,
        ]
    }

    /// World position of the centre of cell (ix, iy).
    pub fn cell_center_m(&self, ix: usize, iy: usize) -> [f64; 2] {
        let [x, y] = self.cell_min_corner_m(ix, iy);
        [x + 0.5 * self.resolution_m, y + 0.5 * self.resolution_m]
    }

    /// Number of obstacle cells.
    pub fn obstacle_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c).count()
    }

    /// The whole grid as a rectangle.
    pub fn full_rect(&self) -> CellRect {
        CellRect {
            min_ix: 0,
            min_iy: 0,
            max_ix: self.width,
            max_iy: self.height,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_top_first_round_trip_puts_first_row_on_top() {
        let rows = vec![vec![true, false], vec![false, false], vec![false, true]];
        let grid = Grid::from_rows_top_first(&rows, 0.5, [0.0, 0.0]).expect("equal rows");
        assert!(grid.is_obstacle(0, 2), "first row is the top row");
        assert!(grid.is_obstacle(1, 0), "last row is the bottom row");
        assert!(!grid.is_obstacle(0, 0));
        assert_eq!(grid.rows_top_first(), rows);
    }

    #[test]
    fn ragged_rows_are_refused() {
        let rows = vec![vec![true, false], vec![false]];
        assert!(Grid::from_rows_top_first(&rows, 0.5, [0.0, 0.0]).is_none());
    }

    #[test]
    fn cell_at_maps_world_to_cells_and_refuses_outside() {
        let grid = Grid::new(4, 2, 0.5, [1.0, -1.0]);
        assert_eq!(grid.cell_at(1.0, -1.0), Some((0, 0)));
        assert_eq!(grid.cell_at(2.99, -0.01), Some((3, 1)));
        assert_eq!(grid.cell_at(3.0, 0.0), None);
        assert_eq!(grid.cell_at(0.99, 0.0), None);
        assert_eq!(grid.cell_at(f64::NAN, 0.0), None);
    }
}
