//! The map API the commands use, in one place: the planner's map module and its readers of
//! other formats.

pub use dwa_planner::formats::{load_map_with, ImportOptions};
pub use dwa_planner::{load_map, parse_map_ron, save_map, validate_map, Map, MapError};
