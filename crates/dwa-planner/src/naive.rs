//! Deliberately naive references: the definitions that the fast paths are tested against.
//!
//! Distances here scan every obstacle cell. They define what "exact" means for the whole crate.

use crate::grid::Grid;

/// Distance from (x, y) to the axis-aligned square `[x0, x0+s] × [y0, y0+s]` (0 inside it).
pub fn distance_point_square(x: f64, y: f64, x0: f64, y0: f64, side: f64) -> f64 {
    let dx = (x0 - x).max(0.0).max(x - (x0 + side));
    let dy = (y0 - y).max(0.0).max(y - (y0 + side));
    (dx * dx + dy * dy).sqrt()
}

/// Distance from (x, y) to the outside of the map rectangle: 0 outside the map.
pub fn distance_to_border(grid: &Grid, x: f64, y: f64) -> f64 {
    let [x0, y0] = grid.origin_m();
    let [x1, y1] = grid.max_corner_m();
    (x - x0).min(x1 - x).min(y - y0).min(y1 - y).max(0.0)
}

/// Distance from (x, y) to the nearest obstacle square or the map border, by scanning every
/// obstacle cell. 0 inside an obstacle or outside the map. NaN input gives 0 (treated as
/// outside the map).
pub fn naive_obstacle_distance_m(grid: &Grid, x: f64, y: f64) -> f64 {
    if x.is_nan() || y.is_nan() {
        return 0.0;
    }
    let res = grid.resolution_m();
    let mut best = distance_to_border(grid, x, y);
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.is_obstacle(ix, iy) {
                let [cx, cy] = grid.cell_min_corner_m(ix, iy);
                best = best.min(distance_point_square(x, y, cx, cy, res));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_distance_is_zero_inside_and_euclidean_at_corners() {
        assert_eq!(distance_point_square(0.5, 0.5, 0.0, 0.0, 1.0), 0.0);
        assert!((distance_point_square(2.0, 2.0, 0.0, 0.0, 1.0) - 2f64.sqrt()).abs() < 1e-12);
        assert!((distance_point_square(0.5, -3.0, 0.0, 0.0, 1.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn border_counts_as_obstacle() {
        let grid = Grid::new(10, 10, 1.0, [0.0, 0.0]);
        assert!((naive_obstacle_distance_m(&grid, 2.0, 5.0) - 2.0).abs() < 1e-12);
        assert_eq!(naive_obstacle_distance_m(&grid, -1.0, 5.0), 0.0);
    }
}
