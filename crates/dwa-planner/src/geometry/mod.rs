//! Exact distances between the shapes of the map: point–square, point–border and
//! convex polygon–square.
//!
//! These are the definitions the whole crate measures with: the fast paths (the distance
//! field, the footprint clearance) and the naive reference ([`crate::naive`]) call the same
//! functions, so that both sides of every comparison agree on what "distance" means.
//!
//! Architecture invariant: this module knows the grid and nothing above it.

mod polygon_square;

pub use polygon_square::polygon_square_distance;
pub(crate) use polygon_square::{packed_square_distance, push_edges, Packed};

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

/// Distance from the convex polygon (world frame) to the outside of the map rectangle: the
/// smallest border distance of a vertex (0 when a vertex is outside).
pub fn border_distance(grid: &Grid, polygon: &[[f64; 2]]) -> f64 {
    polygon
        .iter()
        .map(|v| distance_to_border(grid, v[0], v[1]))
        .fold(f64::INFINITY, f64::min)
}

/// `max` for numbers known not to be NaN (one instruction, no NaN handling).
#[inline]
pub(crate) fn fmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `min` for numbers known not to be NaN.
#[inline]
pub(crate) fn fmin(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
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
    fn border_distance_is_zero_outside_the_map() {
        let grid = Grid::new(10, 10, 1.0, [0.0, 0.0]);
        assert!((distance_to_border(&grid, 2.0, 5.0) - 2.0).abs() < 1e-12);
        assert_eq!(distance_to_border(&grid, -1.0, 5.0), 0.0);
        let triangle = [[1.0, 1.0], [3.0, 1.0], [1.0, 4.0]];
        assert!((border_distance(&grid, &triangle) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn polygon_square_distance_cases() {
        let tri = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        // Overlapping.
        assert_eq!(polygon_square_distance(&tri, 0.2, 0.2, 0.1), 0.0);
        // Beyond the hypotenuse: the square's corner (0.6, 0.6) is nearest to the edge.
        let d = polygon_square_distance(&tri, 0.6, 0.6, 1.0);
        assert!((d - 0.2 / 2f64.sqrt()).abs() < 1e-12, "{d}");
        // Inside the bounding box but outside the triangle: the separating axes must tell.
        assert!(polygon_square_distance(&tri, 0.8, 0.8, 0.1) > 0.0);
        // Left of the triangle: a vertex nearest.
        assert!((polygon_square_distance(&tri, -2.0, 0.0, 1.0) - 1.0).abs() < 1e-12);
    }
}
