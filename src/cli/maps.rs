//! The map API the commands use, in one place (SPEC section 7).
//!
//! TEMPORARY: the planner's map module (`dwa_planner::map`, CONTRACT.md) has not landed yet;
//! until it does, these stand-ins have its signatures and refuse every file, so that the
//! command line builds and the app opens on its built-in map. This file then becomes
//! `pub use dwa_planner::{load_map, parse_map_ron, save_map, validate_map, Map, MapError};`.

use std::fmt;
use std::path::Path;

use dwa_planner::{Grid, Pose};

/// A map: grid, start and goal (CONTRACT.md).
#[derive(Clone, Debug)]
pub struct Map {
    /// Display name.
    pub name: String,
    /// The occupancy grid.
    pub grid: Grid,
    /// Start pose.
    pub start: Pose,
    /// Goal position, metres.
    pub goal: [f64; 2],
}

/// A refused map file: file, line and column where known, and what is wrong.
#[derive(Clone, Debug)]
pub struct MapError {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// 1-based column, where known.
    pub column: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for MapError {}

fn not_yet(file: &str) -> MapError {
    MapError {
        file: file.to_string(),
        line: None,
        column: None,
        message: "map files cannot be read by this build yet (the map module is not built)"
            .to_string(),
    }
}

/// Loads a map file (stand-in: refuses).
pub fn load_map(path: &Path) -> Result<Map, MapError> {
    Err(not_yet(&path.display().to_string()))
}

/// Parses RON map text (stand-in: refuses).
pub fn parse_map_ron(_text: &str, file: &str) -> Result<Map, MapError> {
    Err(not_yet(file))
}

/// Saves a map (stand-in: refuses).
pub fn save_map(path: &Path, _map: &Map) -> Result<(), MapError> {
    Err(not_yet(&path.display().to_string()))
}

/// Validates a map (stand-in: refuses).
pub fn validate_map(_map: &Map, file: &str) -> Result<(), MapError> {
    Err(not_yet(file))
}
