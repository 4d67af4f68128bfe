//! Maps: an occupancy grid with a start pose and a goal, and what every map must satisfy
//! ([`validate_map`]), whatever file it came from. Reading and writing files is
//! [`crate::io`]'s; the native format is RON:
//!
//! ```ron
//! (
//!     name: "Map 1: dense obstacles",
//!     resolution: 0.5,            // metres per cell
//!     origin: (0.0, 0.0),         // world position of the lower-left corner of the grid
//!     start: (x: 1.0, y: 1.0, heading_deg: 18.0),
//!     goal: (x: 11.0, y: 10.0),
//!     cells: [                    // first row = top of the map; '#' obstacle, '.' free
//!         "........",
//!     ],
//! )
//! ```
//!
//! `name`, `origin` and `heading_deg` are optional (defaults: the file's name, (0, 0), 0°),
//! so that files written before a field existed still load; new optional fields must get
//! defaults too. Unknown fields are refused (a misspelt field is an error, not a silent
//! default). Every refusal is one [`MapError`] that names the file, and the line and column
//! where there is one.

use std::fmt;

use crate::grid::Grid;
use crate::movers::Mover;
use crate::robot::Pose;

/// The largest map accepted, in cells per side.
pub const MAX_MAP_SIDE_CELLS: usize = 4096;

/// A map: grid, start pose and goal position (metres, world frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// Display name.
    pub name: String,
    /// The occupancy grid.
    pub grid: Grid,
    /// Start pose (the robot starts at rest).
    pub start: Pose,
    /// Goal position.
    pub goal: [f64; 2],
    /// Moving obstacles (none in most maps; only the RON format holds them).
    pub movers: Vec<Mover>,
}

/// A refused map file: which file, where in it when known, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapError {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line, when the problem has a place in the file.
    pub line: Option<usize>,
    /// 1-based column (characters), when known.
    pub column: Option<usize>,
    /// What is wrong, in words.
    pub message: String,
}

impl MapError {
    pub(crate) fn new(file: &str, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            line: None,
            column: None,
            message: message.into(),
        }
    }

    pub(crate) fn at(file: &str, place: Option<Place>, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            line: place.map(|p| p.line),
            column: place.map(|p| p.column),
            message: message.into(),
        }
    }
}

impl fmt::Display for MapError {
    /// `file:line:column: message`, leaving out the parts that are not known.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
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

/// Checks what every map must satisfy: a size within [`MAX_MAP_SIDE_CELLS`] and at least one
/// cell, a positive finite resolution, a finite origin, and a start and goal inside the map
/// with the start not in an obstacle (a goal in an obstacle is allowed: the run ends with a
/// clear outcome).
pub fn validate_map(map: &Map, file: &str) -> Result<(), MapError> {
    validate_at(map, file, &FieldPlaces::default())
}

/// [`validate_map`], with the places of the fields in the file's text for the messages.
pub(crate) fn validate_at(map: &Map, file: &str, places: &FieldPlaces) -> Result<(), MapError> {
    let grid = &map.grid;
    let res = grid.resolution_m();
    if !(res.is_finite() && res > 0.0) {
        return Err(MapError::at(
            file,
            places.resolution,
            format!("resolution must be a positive number of metres per cell, not {res}"),
        ));
    }
    let [ox, oy] = grid.origin_m();
    if !(ox.is_finite() && oy.is_finite()) {
        return Err(MapError::at(
            file,
            places.origin,
            format!("origin must be finite, not ({ox}, {oy})"),
        ));
    }
    check_size(grid.width(), grid.height(), file, places.cells)?;
    let [x1, y1] = grid.max_corner_m();
    let inside = |x: f64, y: f64| x >= ox && x <= x1 && y >= oy && y <= y1;
    let bounds = format!("[{ox}, {x1}] x [{oy}, {y1}] m");
    let start = map.start;
    if !(start.x.is_finite() && start.y.is_finite() && start.heading_rad.is_finite()) {
        return Err(MapError::at(
            file,
            places.start,
            format!(
                "start must be finite, not ({}, {}, heading {} rad)",
                start.x, start.y, start.heading_rad
            ),
        ));
    }
    if !inside(start.x, start.y) {
        return Err(MapError::at(
            file,
            places.start,
            format!(
                "start ({}, {}) is outside the map {bounds}",
                start.x, start.y
            ),
        ));
    }
    let [gx, gy] = map.goal;
    if !(gx.is_finite() && gy.is_finite()) {
        return Err(MapError::at(
            file,
            places.goal,
            format!("goal must be finite, not ({gx}, {gy})"),
        ));
    }
    if !inside(gx, gy) {
        return Err(MapError::at(
            file,
            places.goal,
            format!("goal ({gx}, {gy}) is outside the map {bounds}"),
        ));
    }
    for (k, mover) in map.movers.iter().enumerate() {
        if let Err((field, message)) = mover.check() {
            let place = places
                .movers
                .get(k)
                .and_then(|m| m.field(field).or(m.start));
            return Err(MapError::at(
                file,
                place,
                format!("mover {}: {message}", k + 1),
            ));
        }
    }
    if let Some((ix, iy)) = touching_obstacle(grid, start.x, start.y) {
        return Err(MapError::at(
            file,
            places.start,
            format!(
                "start ({}, {}) is inside an obstacle (cell column {ix}, row {} from the top)",
                start.x,
                start.y,
                grid.height() - 1 - iy
            ),
        ));
    }
    Ok(())
}

/// The obstacle cell that holds (x, y), also on its boundary (a start on an obstacle's edge
/// is inside it as far as collisions go).
fn touching_obstacle(grid: &Grid, x: f64, y: f64) -> Option<(usize, usize)> {
    let [ox, oy] = grid.origin_m();
    let res = grid.resolution_m();
    let fx = (x - ox) / res;
    let fy = (y - oy) / res;
    let xs = [fx.floor(), fx.ceil() - 1.0];
    let ys = [fy.floor(), fy.ceil() - 1.0];
    for &cx in &xs {
        for &cy in &ys {
            if cx >= 0.0 && cy >= 0.0 {
                let (ix, iy) = (cx as usize, cy as usize);
                if ix < grid.width() && iy < grid.height() && grid.is_obstacle(ix, iy) {
                    return Some((ix, iy));
                }
            }
        }
    }
    None
}

/// Refuses a grid of no cells or with a side above [`MAX_MAP_SIDE_CELLS`].
pub(crate) fn check_size(
    width: usize,
    height: usize,
    file: &str,
    place: Option<Place>,
) -> Result<(), MapError> {
    if width == 0 || height == 0 {
        return Err(MapError::at(
            file,
            place,
            "the map has no cells: `cells` needs at least one non-empty row",
        ));
    }
    if width > MAX_MAP_SIDE_CELLS || height > MAX_MAP_SIDE_CELLS {
        return Err(MapError::at(
            file,
            place,
            format!(
                "the map is {width} x {height} cells; the most accepted is \
                 {MAX_MAP_SIDE_CELLS} x {MAX_MAP_SIDE_CELLS}"
            ),
        ));
    }
    Ok(())
}

/// A place in a text file (1-based line and character column).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Place {
    /// 1-based line.
    pub(crate) line: usize,
    /// 1-based character column.
    pub(crate) column: usize,
}

/// Where the top-level fields (and each row of `cells`) start in the text, for messages
/// about values that parsed but are wrong. Found by a small scanner that knows RON's
/// comments and strings ([`crate::io`]); a place it cannot find is simply left out of the
/// message.
#[derive(Debug, Default)]
pub(crate) struct FieldPlaces {
    pub(crate) resolution: Option<Place>,
    pub(crate) origin: Option<Place>,
    pub(crate) start: Option<Place>,
    pub(crate) goal: Option<Place>,
    pub(crate) cells: Option<Place>,
    pub(crate) rows: Vec<Place>,
    /// Each entry of `movers`, in order.
    pub(crate) movers: Vec<MoverPlaces>,
}

/// Where one mover of `movers` and its fields start in the text.
#[derive(Debug, Default)]
pub(crate) struct MoverPlaces {
    /// The mover's opening parenthesis.
    pub(crate) start: Option<Place>,
    /// Its fields by name (`shape`, `path`, `speed_mps`, `mode`, `phase_s`).
    pub(crate) fields: Vec<(String, Place)>,
}

impl MoverPlaces {
    /// Where the field `name` starts.
    pub(crate) fn field(&self, name: &str) -> Option<Place> {
        self.fields
            .iter()
            .find(|(field, _)| field == name)
            .map(|(_, place)| *place)
    }
}
