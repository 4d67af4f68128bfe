//! Whole-map edits: a new empty map, clearing, and random obstacles. Each returns a new map
//! for an [`super::history::Edit::ReplaceMap`].

use dwa_planner::random::SplitMix64;
use dwa_planner::{Grid, Pose};

use super::Map;

/// The largest grid side the app accepts (maps above 4096 × 4096 cells are refused).
pub const MAX_CELLS_PER_SIDE: usize = 4096;

/// Cells around the start and goal that random obstacles leave free, in metres.
pub const KEEP_FREE_RADIUS_M: f64 = 0.6;

/// A new, empty map of `width_m × height_m` at `resolution_m` metres per cell, with the start
/// near the lower-left corner (heading 18°, as in Table 4) and the goal near the upper right.
pub fn new_map(width_m: f64, height_m: f64, resolution_m: f64) -> Result<Map, String> {
    if !(resolution_m.is_finite() && resolution_m > 0.0) {
        return Err("the resolution must be a positive number of metres".to_string());
    }
    if !(width_m.is_finite() && height_m.is_finite() && width_m > 0.0 && height_m > 0.0) {
        return Err("the size must be positive".to_string());
    }
    let width = (width_m / resolution_m).round().max(1.0);
    let height = (height_m / resolution_m).round().max(1.0);
    if width > MAX_CELLS_PER_SIDE as f64 || height > MAX_CELLS_PER_SIDE as f64 {
        return Err(format!(
            "{width} × {height} cells is more than {MAX_CELLS_PER_SIDE} × {MAX_CELLS_PER_SIDE}"
        ));
    }
    let grid = Grid::new(width as usize, height as usize, resolution_m, [0.0, 0.0]);
    let [w, h] = grid.max_corner_m();
    let margin_x = (0.1 * w).min(1.0);
    let margin_y = (0.1 * h).min(1.0);
    Ok(Map {
        name: "Untitled".to_string(),
        grid,
        start: Pose::new(margin_x, margin_y, 18f64.to_radians()),
        goal: [w - margin_x, h - margin_y],
        movers: Vec::new(),
    })
}

/// The map with every cell free.
pub fn cleared(map: &Map) -> Map {
    let mut out = map.clone();
    out.grid = Grid::new(
        map.grid.width(),
        map.grid.height(),
        map.grid.resolution_m(),
        map.grid.origin_m(),
    );
    out
}

/// The map with each free cell made an obstacle with probability `density` (0…1), keeping
/// a disc of [`KEEP_FREE_RADIUS_M`] around the start and the goal free. Existing obstacles
/// stay. Deterministic in `seed`.
pub fn with_random_obstacles(map: &Map, density: f64, seed: u64) -> Map {
    let density = if density.is_finite() {
        density.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut out = map.clone();
    let mut rng = SplitMix64(seed);
    let start = [map.start.x, map.start.y];
    for iy in 0..map.grid.height() {
        for ix in 0..map.grid.width() {
            // Draw for every cell so the pattern does not depend on which cells are kept free.
            let draw = rng.unit();
            let [cx, cy] = map.grid.cell_center_m(ix, iy);
            let near = |p: [f64; 2]| (cx - p[0]).hypot(cy - p[1]) <= KEEP_FREE_RADIUS_M;
            if draw < density && !near(start) && !near(map.goal) {
                out.grid.set(ix, iy, true);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_map_has_the_asked_size_and_valid_endpoints() {
        let map = new_map(12.0, 8.0, 0.5).expect("valid size");
        assert_eq!((map.grid.width(), map.grid.height()), (24, 16));
        assert!(map.grid.cell_at(map.start.x, map.start.y).is_some());
        assert!(map.grid.cell_at(map.goal[0], map.goal[1]).is_some());
        assert!(new_map(12.0, 8.0, 0.0).is_err());
        assert!(new_map(f64::NAN, 8.0, 0.5).is_err());
        assert!(new_map(5000.0, 1.0, 1.0).is_err());
    }

    #[test]
    fn random_obstacles_follow_the_seed_and_keep_endpoints_free() {
        let base = new_map(12.0, 12.0, 0.25).expect("valid size");
        let a = with_random_obstacles(&base, 0.3, 7);
        let b = with_random_obstacles(&base, 0.3, 7);
        let c = with_random_obstacles(&base, 0.3, 8);
        assert_eq!(a.grid, b.grid);
        assert_ne!(a.grid, c.grid);
        let fraction = a.grid.obstacle_count() as f64 / a.grid.cells().len() as f64;
        assert!((0.2..0.4).contains(&fraction), "density {fraction}");
        let (sx, sy) = a.grid.cell_at(a.start.x, a.start.y).expect("inside");
        assert!(!a.grid.is_obstacle(sx, sy));
        assert_eq!(cleared(&a).grid.obstacle_count(), 0);
    }
}
