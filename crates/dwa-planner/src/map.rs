//! Maps: an occupancy grid with a start pose and a goal, and their files (SPEC section 7).
//!
//! The native format is RON:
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
use std::path::Path;

use serde::Deserialize;

use crate::grid::Grid;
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
    fn new(file: &str, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            line: None,
            column: None,
            message: message.into(),
        }
    }

    fn at(file: &str, place: Option<Place>, message: impl Into<String>) -> Self {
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

/// The map file formats, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapFormat {
    /// The native RON format (`.ron`).
    Ron,
}

impl MapFormat {
    /// The format of a file by its extension (case-insensitive), or an error naming the
    /// extensions that are supported.
    pub fn of_path(path: &Path) -> Result<Self, MapError> {
        let file = path.display().to_string();
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("ron") => Ok(Self::Ron),
            Some(other @ ("map" | "png")) => Err(MapError::new(
                &file,
                format!(
                    "cannot write .{other} maps (maps are written as .ron or ROS map_server .yaml)"
                ),
            )),
            Some("pgm") => Err(MapError::new(
                &file,
                "a .pgm image is opened through its ROS map_server .yaml file",
            )),
            Some(other) => Err(MapError::new(
                &file,
                format!("unsupported map format .{other} (supported: {SUPPORTED})"),
            )),
            None => Err(MapError::new(
                &file,
                format!(
                    "the file has no extension, so its format is unknown (supported: {SUPPORTED})"
                ),
            )),
        }
    }
}

/// The extensions `load_map` reads, for messages.
const SUPPORTED: &str = ".ron, .yaml/.yml (ROS map_server), .map (MovingAI), .png";

/// Loads a map file, by its extension: `.ron` here; ROS `.yaml`/`.yml`, MovingAI `.map` and
/// `.png` through [`crate::formats`] with default options (see
/// [`crate::formats::load_map_with`] for a PNG or MovingAI resolution).
pub fn load_map(path: &Path) -> Result<Map, MapError> {
    if let Some(format) = crate::formats::Format::from_path(path) {
        return crate::formats::load_format_as_map(path, format, &Default::default());
    }
    let file = path.display().to_string();
    match MapFormat::of_path(path)? {
        MapFormat::Ron => {
            let text = read_text(path)?;
            parse_map_ron(&text, &file)
        }
    }
}

/// Reads a text file, with errors for a missing, unreadable, empty or non-UTF-8 file.
fn read_text(path: &Path) -> Result<String, MapError> {
    let file = path.display().to_string();
    use crate::formats::ReadError;
    let bytes = crate::formats::read_whole_file(path).map_err(|error| {
        let what = match error {
            ReadError::TooLarge(bytes) => crate::formats::too_large_message(bytes),
            ReadError::Io(e) => match e.kind() {
                std::io::ErrorKind::NotFound => "file not found".to_string(),
                std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
                _ if path.is_dir() => "is a directory, not a map file".to_string(),
                _ => format!("cannot read the file: {e}"),
            },
        };
        MapError::new(&file, what)
    })?;
    if bytes.is_empty() {
        return Err(MapError::new(&file, "the file is empty"));
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(&e.as_bytes()[..offset]).into_owned();
        let place = place_of_offset(&text, text.len());
        MapError::at(
            &file,
            Some(place),
            format!("not a text map: the bytes are not UTF-8 (at byte {offset}); is this a binary file?"),
        )
    })
}

/// Parses a RON map and validates it; `file` names it in errors.
pub fn parse_map_ron(text: &str, file: &str) -> Result<Map, MapError> {
    if text.trim().is_empty() {
        return Err(MapError::new(file, "the file is empty"));
    }
    if let Some(offset) = text.find('\0') {
        return Err(MapError::at(
            file,
            Some(place_of_offset(text, offset)),
            "not a text map: it contains a NUL byte; is this a binary file?",
        ));
    }
    let raw: RawMap = ron::Options::default().from_str(text).map_err(|e| {
        let place = Place {
            line: e.span.start.line,
            column: e.span.start.col,
        };
        MapError::at(file, Some(place), e.code.to_string())
    })?;
    let places = FieldPlaces::scan(text);
    let map = raw.into_map(file, &places)?;
    validate_at(&map, file, &places)?;
    Ok(map)
}

/// Checks what every map must satisfy: a size within [`MAX_MAP_SIDE_CELLS`] and at least one
/// cell, a positive finite resolution, a finite origin, and a start and goal inside the map
/// with the start not in an obstacle (a goal in an obstacle is allowed: the run ends with a
/// clear outcome).
pub fn validate_map(map: &Map, file: &str) -> Result<(), MapError> {
    validate_at(map, file, &FieldPlaces::default())
}

fn validate_at(map: &Map, file: &str, places: &FieldPlaces) -> Result<(), MapError> {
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

fn check_size(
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

/// The RON text of a map, in the layout of SPEC section 7 (loads back to an equal map).
pub fn map_to_ron_string(map: &Map) -> String {
    let grid = &map.grid;
    let name = ron::to_string(&map.name).unwrap_or_else(|_| "\"\"".to_string());
    let [ox, oy] = grid.origin_m();
    let mut out = String::new();
    out.push_str("(\n");
    out.push_str(&format!("    name: {name},\n"));
    out.push_str(&format!(
        "    resolution: {:?}, // metres per cell\n",
        grid.resolution_m()
    ));
    out.push_str(&format!(
        "    origin: ({ox:?}, {oy:?}), // world position of the lower-left corner of the grid\n"
    ));
    out.push_str(&format!(
        "    start: (x: {:?}, y: {:?}, heading_deg: {:?}),\n",
        map.start.x,
        map.start.y,
        heading_deg_for_file(map.start.heading_rad)
    ));
    out.push_str(&format!(
        "    goal: (x: {:?}, y: {:?}),\n",
        map.goal[0], map.goal[1]
    ));
    out.push_str(
        "    // one string per row, the first row is the TOP of the map; '#' obstacle, '.' free\n",
    );
    out.push_str("    cells: [\n");
    for row in grid.rows_top_first() {
        let text: String = row.iter().map(|&o| if o { '#' } else { '.' }).collect();
        out.push_str(&format!("        \"{text}\",\n"));
    }
    out.push_str("    ],\n)\n");
    out
}

/// Degrees for the file: rounded to 1e-9° when that converts back to exactly the same
/// radians (so 18° stays `18.0`), else the full value.
fn heading_deg_for_file(heading_rad: f64) -> f64 {
    let deg = heading_rad.to_degrees();
    let rounded = (deg * 1e9).round() / 1e9;
    if rounded.to_radians() == heading_rad {
        rounded
    } else {
        deg
    }
}

/// Writes a map atomically: a temporary file beside the target is written, flushed and
/// synced, then renamed over the target, so a crash or a full disk never leaves a
/// half-written map; a symbolic link is followed and the old file's permissions are kept
/// ([`crate::formats::write_atomic`]). The format follows the extension: `.ron`, or ROS
/// map_server `.yaml`/`.yml` with its PGM beside it ([`crate::formats::save_map_as_ros`]).
pub fn save_map(path: &Path, map: &Map) -> Result<(), MapError> {
    if crate::formats::Format::from_path(path) == Some(crate::formats::Format::RosYaml) {
        return crate::formats::save_map_as_ros(path, map);
    }
    let text = match MapFormat::of_path(path)? {
        MapFormat::Ron => map_to_ron_string(map),
    };
    crate::formats::write_atomic(path, text.as_bytes())
}

/// The built-in default map (Map 1 of the paper, `maps/map1-dense.ron`).
pub fn builtin_map1() -> Map {
    const TEXT: &str = include_str!("../../../maps/map1-dense.ron");
    // The file is part of the build and tested to parse; failing here is a build defect.
    parse_map_ron(TEXT, "maps/map1-dense.ron").expect("the built-in Map 1 parses")
}

/// A place in a text file (1-based line and character column).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Place {
    line: usize,
    column: usize,
}

/// Line and column of byte `offset` in `text`.
fn place_of_offset(text: &str, offset: usize) -> Place {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    Place {
        line,
        column: before[line_start..].chars().count() + 1,
    }
}

/// The file as serde sees it. Optional fields have defaults so that older files load.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    #[serde(default)]
    name: String,
    resolution: f64,
    #[serde(default)]
    origin: (f64, f64),
    start: RawStart,
    goal: RawPoint,
    cells: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStart {
    x: f64,
    y: f64,
    #[serde(default)]
    heading_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoint {
    x: f64,
    y: f64,
}

impl RawMap {
    fn into_map(self, file: &str, places: &FieldPlaces) -> Result<Map, MapError> {
        let res = self.resolution;
        if !(res.is_finite() && res > 0.0) {
            return Err(MapError::at(
                file,
                places.resolution,
                format!("resolution must be a positive number of metres per cell, not {res}"),
            ));
        }
        let height = self.cells.len();
        let width = self.cells.first().map_or(0, |r| r.chars().count());
        check_size(width, height, file, places.cells)?;
        let mut rows = Vec::with_capacity(height);
        for (k, row) in self.cells.iter().enumerate() {
            let row_place = places.rows.get(k).copied();
            let len = row.chars().count();
            if len != width {
                return Err(MapError::at(
                    file,
                    row_place,
                    format!(
                        "row {} of `cells` has {len} cells, but the first row has {width}: \
                         all rows must have the same length",
                        k + 1
                    ),
                ));
            }
            let mut cells = Vec::with_capacity(width);
            for (c, ch) in row.chars().enumerate() {
                match ch {
                    '#' => cells.push(true),
                    '.' => cells.push(false),
                    other => {
                        // The character's own column, when the row is a plain one-line string.
                        let place = row_place.map(|p| Place {
                            line: p.line,
                            column: p.column + 1 + c,
                        });
                        return Err(MapError::at(
                            file,
                            place,
                            format!(
                                "unknown cell character {other:?} in row {} of `cells`, \
                                 cell {} (use '#' for an obstacle and '.' for free space)",
                                k + 1,
                                c + 1
                            ),
                        ));
                    }
                }
            }
            rows.push(cells);
        }
        let origin = [self.origin.0, self.origin.1];
        let grid = Grid::from_rows_top_first(&rows, res, origin).ok_or_else(|| {
            MapError::at(file, places.cells, "the rows of `cells` differ in length")
        })?;
        let name = if self.name.is_empty() {
            default_name(file)
        } else {
            self.name
        };
        Ok(Map {
            name,
            grid,
            start: Pose::new(
                self.start.x,
                self.start.y,
                self.start.heading_deg.to_radians(),
            ),
            goal: [self.goal.x, self.goal.y],
        })
    }
}

/// The name of a map without one: its file name without the extension.
fn default_name(file: &str) -> String {
    Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unnamed map".to_string())
}

/// Where the top-level fields (and each row of `cells`) start in the text, for messages
/// about values that parsed but are wrong. Found by a small scanner that knows RON's
/// comments and strings; a place it cannot find is simply left out of the message.
#[derive(Debug, Default)]
struct FieldPlaces {
    resolution: Option<Place>,
    origin: Option<Place>,
    start: Option<Place>,
    goal: Option<Place>,
    cells: Option<Place>,
    rows: Vec<Place>,
}

impl FieldPlaces {
    fn scan(text: &str) -> Self {
        let mut places = Self::default();
        let chars: Vec<char> = text.chars().collect();
        let (mut k, mut line, mut column) = (0usize, 1usize, 1usize);
        let mut depth = 0usize;
        let mut in_cells = false;
        let mut cells_depth = 0usize;
        // Advance one character, keeping line and column.
        let step = |k: &mut usize, line: &mut usize, column: &mut usize| {
            if chars[*k] == '\n' {
                *line += 1;
                *column = 1;
            } else {
                *column += 1;
            }
            *k += 1;
        };
        while k < chars.len() {
            let c = chars[k];
            let next = chars.get(k + 1).copied();
            if c == '/' && next == Some('/') {
                while k < chars.len() && chars[k] != '\n' {
                    step(&mut k, &mut line, &mut column);
                }
            } else if c == '/' && next == Some('*') {
                let mut nesting = 0usize;
                while k < chars.len() {
                    if chars[k] == '/' && chars.get(k + 1) == Some(&'*') {
                        nesting += 1;
                        step(&mut k, &mut line, &mut column);
                    } else if chars[k] == '*' && chars.get(k + 1) == Some(&'/') {
                        nesting -= 1;
                        step(&mut k, &mut line, &mut column);
                        if nesting == 0 {
                            step(&mut k, &mut line, &mut column);
                            break;
                        }
                    }
                    step(&mut k, &mut line, &mut column);
                }
            } else if c == '"' {
                if in_cells && depth == cells_depth + 1 {
                    places.rows.push(Place { line, column });
                }
                step(&mut k, &mut line, &mut column);
                while k < chars.len() && chars[k] != '"' {
                    if chars[k] == '\\' {
                        step(&mut k, &mut line, &mut column);
                        if k >= chars.len() {
                            break;
                        }
                    }
                    step(&mut k, &mut line, &mut column);
                }
                if k < chars.len() {
                    step(&mut k, &mut line, &mut column);
                }
            } else if c == '(' || c == '[' || c == '{' {
                depth += 1;
                step(&mut k, &mut line, &mut column);
            } else if c == ')' || c == ']' || c == '}' {
                depth = depth.saturating_sub(1);
                if in_cells && depth <= cells_depth {
                    in_cells = false;
                }
                step(&mut k, &mut line, &mut column);
            } else if c.is_ascii_alphabetic() || c == '_' {
                let place = Place { line, column };
                let mut ident = String::new();
                while k < chars.len() && (chars[k].is_ascii_alphanumeric() || chars[k] == '_') {
                    ident.push(chars[k]);
                    step(&mut k, &mut line, &mut column);
                }
                if depth == 1 {
                    match ident.as_str() {
                        "resolution" => places.resolution = Some(place),
                        "origin" => places.origin = Some(place),
                        "start" => places.start = Some(place),
                        "goal" => places.goal = Some(place),
                        "cells" => {
                            places.cells = Some(place);
                            places.rows.clear();
                            in_cells = true;
                            cells_depth = depth;
                        }
                        _ => {}
                    }
                }
            } else {
                step(&mut k, &mut line, &mut column);
            }
        }
        places
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::naive::naive_obstacle_distance_m;

    const SMALL: &str = r#"(
    name: "small",
    resolution: 0.5,
    origin: (0.0, 0.0),
    start: (x: 0.75, y: 0.25, heading_deg: 90.0),
    goal: (x: 1.75, y: 1.25),
    cells: [
        "...#",
        ".#..",
        "....",
    ],
)
"#;

    fn parse(text: &str) -> Result<Map, MapError> {
        parse_map_ron(text, "test.ron")
    }

    fn error(text: &str) -> MapError {
        match parse(text) {
            Ok(_) => panic!("expected an error for:\n{text}"),
            Err(e) => e,
        }
    }

    #[test]
    fn parses_the_spec_layout() {
        let map = parse(SMALL).expect("valid map");
        assert_eq!(map.name, "small");
        assert_eq!((map.grid.width(), map.grid.height()), (4, 3));
        assert!(map.grid.is_obstacle(3, 2), "first row is the top row");
        assert!(map.grid.is_obstacle(1, 1));
        assert!(!map.grid.is_obstacle(0, 0));
        assert_eq!(map.start.x, 0.75);
        assert!((map.start.heading_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(map.goal, [1.75, 1.25]);
    }

    #[test]
    fn optional_fields_default() {
        let text = r#"(resolution: 1.0, start: (x: 0.5, y: 0.5), goal: (x: 1.5, y: 0.5),
            cells: ["..", ".."])"#;
        let map = parse_map_ron(text, "dir/my-map.ron").expect("valid map");
        assert_eq!(map.name, "my-map");
        assert_eq!(map.grid.origin_m(), [0.0, 0.0]);
        assert_eq!(map.start.heading_rad, 0.0);
    }

    #[test]
    fn syntax_errors_name_line_and_column() {
        let text = SMALL.replace("goal: (x: 1.75, y: 1.25),", "goal: (x: 1.75 y: 1.25),");
        let e = error(&text);
        assert_eq!(e.file, "test.ron");
        assert_eq!(e.line, Some(6), "{e}");
        assert!(e.column.is_some(), "{e}");
        assert!(e.to_string().starts_with("test.ron:6:"), "{e}");
    }

    #[test]
    fn unknown_and_missing_fields_are_refused() {
        let e = error(&SMALL.replace("resolution:", "resolutoin:"));
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.message.contains("resolutoin"), "{e}");
        let e = error(&SMALL.replace("    goal: (x: 1.75, y: 1.25),\n", ""));
        assert!(e.message.contains("goal"), "{e}");
    }

    #[test]
    fn ragged_rows_name_the_row_and_its_line() {
        let e = error(&SMALL.replace("\".#..\"", "\".#.\""));
        assert_eq!(e.line, Some(9), "{e}");
        assert!(e.message.contains("row 2"), "{e}");
        assert!(e.message.contains("3 cells"), "{e}");
    }

    #[test]
    fn unknown_characters_name_the_character_and_its_place() {
        let e = error(&SMALL.replace("\".#..\"", "\".#x.\""));
        assert_eq!((e.line, e.column), (Some(9), Some(12)), "{e}");
        assert!(e.message.contains("'x'"), "{e}");
    }

    #[test]
    fn start_and_goal_are_checked() {
        let e = error(&SMALL.replace("x: 0.75, y: 0.25", "x: 2.5, y: 0.25"));
        assert_eq!(e.line, Some(5), "{e}");
        assert!(e.message.contains("outside"), "{e}");
        let e = error(&SMALL.replace("x: 1.75, y: 1.25", "x: -0.1, y: 1.25"));
        assert_eq!(e.line, Some(6), "{e}");
        assert!(e.message.contains("goal"), "{e}");
        // Cell (1, 1) from the bottom is the obstacle at x 0.5..1.0, y 0.5..1.0.
        let e = error(&SMALL.replace("x: 0.75, y: 0.25", "x: 0.75, y: 0.75"));
        assert!(e.message.contains("inside an obstacle"), "{e}");
        // On the obstacle's edge counts as inside.
        let e = error(&SMALL.replace("x: 0.75, y: 0.25", "x: 0.75, y: 0.5"));
        assert!(e.message.contains("inside an obstacle"), "{e}");
        // A goal in an obstacle is allowed (the run reports it).
        assert!(parse(&SMALL.replace("x: 1.75, y: 1.25", "x: 1.75, y: 1.4")).is_ok());
    }

    #[test]
    fn bad_resolutions_are_refused() {
        for bad in ["0.0", "-0.5", "NaN", "inf"] {
            let e = error(&SMALL.replace("resolution: 0.5", &format!("resolution: {bad}")));
            assert!(e.message.contains("resolution"), "{bad}: {e}");
            assert_eq!(e.line, Some(3), "{bad}: {e}");
        }
    }

    #[test]
    fn empty_binary_and_oversized_inputs_are_refused() {
        assert!(error("").message.contains("empty"));
        assert!(error("\n\n").message.contains("empty"));
        assert!(error("(\0\0\0)").message.contains("binary"));
        assert!(error(&SMALL.replace(
            "cells: [\n        \"...#\",\n        \".#..\",\n        \"....\",\n    ]",
            "cells: []"
        ))
        .message
        .contains("no cells"));
        let wide = format!(
            "(resolution: 1.0, start: (x: 0.5, y: 0.5), goal: (x: 1.5, y: 0.5), cells: [\"{}\"])",
            ".".repeat(MAX_MAP_SIDE_CELLS + 1)
        );
        let e = error(&wide);
        assert!(e.message.contains("4097 x 1"), "{e}");
    }

    #[test]
    fn files_missing_empty_binary_and_of_unknown_format() {
        let dir = std::env::temp_dir().join(format!("dwa-map-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let missing = dir.join("missing.ron");
        let e = load_map(&missing).expect_err("missing file");
        assert!(e.message.contains("not found"), "{e}");
        assert!(e.file.ends_with("missing.ron"));

        let empty = dir.join("empty.ron");
        std::fs::write(&empty, b"").expect("write");
        assert!(load_map(&empty)
            .expect_err("empty")
            .message
            .contains("empty"));

        let binary = dir.join("binary.ron");
        std::fs::write(&binary, [0x28u8, 0xff, 0xfe, 0x00, 0x89]).expect("write");
        let e = load_map(&binary).expect_err("binary");
        assert!(e.message.contains("UTF-8"), "{e}");

        let txt = dir.join("map.txt");
        std::fs::write(&txt, SMALL).expect("write");
        let e = load_map(&txt).expect_err("txt");
        assert!(e.message.contains("unsupported"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn save_and_load_round_trip_atomically() {
        let dir = std::env::temp_dir().join(format!("dwa-map-save-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("round trip.ron");
        let mut map = parse(SMALL).expect("valid");
        map.name = "quote \" and unicode ü".to_string();
        map.start.heading_rad = 0.1234;
        save_map(&path, &map).expect("save");
        let back = load_map(&path).expect("load");
        assert_eq!(back.grid, map.grid);
        assert_eq!(back.name, map.name);
        assert_eq!(back.goal, map.goal);
        assert_eq!((back.start.x, back.start.y), (map.start.x, map.start.y));
        assert!((back.start.heading_rad - map.start.heading_rad).abs() < 1e-15);
        // Overwriting keeps one file and no temporary beside it.
        save_map(&path, &back).expect("save again");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        // A target in a missing directory fails cleanly.
        let e = save_map(&dir.join("no/such/dir.ron"), &map).expect_err("missing dir");
        assert!(e.message.contains("cannot save"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn heading_in_degrees_stays_readable() {
        let mut map = parse(SMALL).expect("valid");
        map.start.heading_rad = 18f64.to_radians();
        assert!(map_to_ron_string(&map).contains("heading_deg: 18.0"));
    }

    #[test]
    fn builtin_map1_is_the_paper_setup() {
        let map = builtin_map1();
        assert_eq!((map.start.x, map.start.y), (1.0, 1.0));
        assert!((map.start.heading_rad - 18f64.to_radians()).abs() < 1e-12);
        assert_eq!(map.goal, [11.0, 10.0]);
        assert_eq!(map.grid.max_corner_m(), [12.0, 12.0]);
        assert!(map.grid.obstacle_count() > 20, "dense obstacles");
    }

    /// Every map shipped in `maps/` loads, and its start and goal have room for the robot.
    #[test]
    fn every_shipped_map_is_valid() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps");
        let mut count = 0;
        for entry in std::fs::read_dir(&dir).expect("maps/ exists") {
            let path = entry.expect("entry").path();
            if path.extension().and_then(|e| e.to_str()) != Some("ron") {
                continue;
            }
            count += 1;
            let map = load_map(&path).unwrap_or_else(|e| panic!("{e}"));
            let radius_m = 0.2;
            let start = naive_obstacle_distance_m(&map.grid, map.start.x, map.start.y);
            let goal = naive_obstacle_distance_m(&map.grid, map.goal[0], map.goal[1]);
            assert!(
                start > radius_m,
                "{}: start clearance {start}",
                path.display()
            );
            assert!(goal > radius_m, "{}: goal clearance {goal}", path.display());
            // Saving and loading gives the same map.
            let again = parse_map_ron(&map_to_ron_string(&map), "again.ron").expect("reparse");
            assert_eq!(again.grid, map.grid, "{}", path.display());
        }
        assert!(count >= 7, "expected the seven shipped maps, found {count}");
    }

    /// Mutations of a valid file (deleted, doubled and replaced characters) never panic and
    /// either parse or give an error naming the file.
    #[test]
    fn mutated_files_never_panic() {
        let mut seed = 0x1234_5678_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let base: Vec<char> = SMALL.chars().collect();
        let alphabet: Vec<char> = "()[]{}:,.\"#x0-9 \n/*eE+".chars().collect();
        for _ in 0..3000 {
            let mut text = base.clone();
            for _ in 0..1 + next() % 3 {
                let at = (next() % text.len() as u64) as usize;
                match next() % 3 {
                    0 => {
                        text.remove(at);
                    }
                    1 => text.insert(at, text[at]),
                    _ => text[at] = alphabet[(next() % alphabet.len() as u64) as usize],
                }
                if text.is_empty() {
                    break;
                }
            }
            let text: String = text.into_iter().collect();
            if let Err(e) = parse(&text) {
                assert_eq!(e.file, "test.ron");
                assert!(!e.message.is_empty());
            }
        }
    }
}
