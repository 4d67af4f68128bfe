//! The distance structure: exact distance from any point to the nearest obstacle square or the
//! map border, answered fast.
//!
//! TEMPORARY: this first version answers with the naive scan so that the rest of the crate can
//! be built against the final API. The fast exact structure replaces the body, not the API.

use crate::grid::{CellRect, Grid};
use crate::naive::naive_obstacle_distance_m;

/// Exact distance to the nearest obstacle boundary (obstacle squares and the map border).
#[derive(Clone, Debug)]
pub struct DistanceField {
    grid: Grid,
}

impl DistanceField {
    /// Builds the structure for `grid`.
    pub fn new(grid: &Grid) -> Self {
        Self { grid: grid.clone() }
    }

    /// Brings the structure up to date after the cells inside `changed` were edited in `grid`
    /// (which must have the same size as the grid it was built from).
    pub fn update(&mut self, grid: &Grid, changed: CellRect) {
        let _ = changed;
        self.grid = grid.clone();
    }

    /// Distance in metres from (x, y) to the nearest obstacle square or the map border;
    /// 0 inside an obstacle or outside the map. Equals
    /// [`naive_obstacle_distance_m`] within 1e-9 m.
    pub fn distance_m(&self, x: f64, y: f64) -> f64 {
        naive_obstacle_distance_m(&self.grid, x, y)
    }
}
