//! The start tool: a click sets the start position, dragging from there sets its heading.

use dwa_planner::Pose;

use super::Map;

/// Below this drag length (metres) the heading is kept: a click only moves the start.
pub const MIN_HEADING_DRAG_M: f64 = 0.05;

/// The start pose for a press at `press` dragged to `current`, keeping `old_heading_rad`
/// for a click. `Err` names why the position is refused (outside the map, inside an obstacle).
pub fn start_from_drag(
    map: &Map,
    press: [f64; 2],
    current: [f64; 2],
    old_heading_rad: f64,
) -> Result<Pose, String> {
    let Some((ix, iy)) = map.grid.cell_at(press[0], press[1]) else {
        return Err("the start must be inside the map".to_string());
    };
    if map.grid.is_obstacle(ix, iy) {
        return Err("the start cannot be inside an obstacle".to_string());
    }
    let (dx, dy) = (current[0] - press[0], current[1] - press[1]);
    let heading_rad = if dx.hypot(dy) >= MIN_HEADING_DRAG_M {
        dy.atan2(dx)
    } else {
        old_heading_rad
    };
    Ok(Pose::new(press[0], press[1], heading_rad))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dwa_planner::Grid;

    #[test]
    fn drag_sets_heading_click_keeps_it_and_obstacles_refuse() {
        let mut grid = Grid::new(4, 4, 1.0, [0.0, 0.0]);
        grid.set(3, 3, true);
        let map = Map {
            name: "t".into(),
            grid,
            start: Pose::new(0.5, 0.5, 0.3),
            goal: [2.5, 2.5],
            movers: Vec::new(),
        };
        let up = start_from_drag(&map, [1.0, 1.0], [1.0, 2.0], 0.3).expect("free cell");
        assert!((up.heading_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let click = start_from_drag(&map, [1.0, 1.0], [1.0, 1.01], 0.3).expect("free cell");
        assert_eq!(click.heading_rad, 0.3);
        assert!(start_from_drag(&map, [3.5, 3.5], [3.5, 3.5], 0.0).is_err());
        assert!(start_from_drag(&map, [-1.0, 0.5], [0.0, 0.0], 0.0).is_err());
    }
}
