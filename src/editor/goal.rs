//! The goal tool: a click sets the goal. A goal inside an obstacle is allowed (the run then
//! ends with a clear outcome); a goal outside the map is not.

use super::Map;

/// The goal for a click at `at`; `Err` when it is outside the map.
pub fn goal_at(map: &Map, at: [f64; 2]) -> Result<[f64; 2], String> {
    match map.grid.cell_at(at[0], at[1]) {
        Some(_) => Ok(at),
        None => Err("the goal must be inside the map".to_string()),
    }
}
