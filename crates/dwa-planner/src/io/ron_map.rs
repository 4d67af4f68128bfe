//! The native map format, RON: reading ([`load_map`], [`parse_map_ron`]), writing
//! ([`save_map`], [`map_to_ron_string`]) and the built-in Map 1. `load_map` and `save_map`
//! also dispatch the other formats of [`crate::io`] by extension.

use std::path::Path;

use serde::Deserialize;

use crate::grid::Grid;
use crate::map::{check_size, validate_at, FieldPlaces, Map, MapError, MoverPlaces, Place};
use crate::movers::{Mover, MoverShape, PathMode};
use crate::robot::Pose;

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
/// `.png` through [`crate::io`] with default options (see
/// [`crate::io::load_map_with`] for a PNG or MovingAI resolution).
pub fn load_map(path: &Path) -> Result<Map, MapError> {
    if let Some(format) = crate::io::Format::from_path(path) {
        return crate::io::load_format_as_map(path, format, &Default::default());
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
    use crate::io::ReadError;
    let bytes = crate::io::read_whole_file(path).map_err(|error| {
        let what = match error {
            ReadError::TooLarge(bytes) => crate::io::too_large_message(bytes),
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

/// The RON text of a map, in the layout shown in [`crate::map`] (loads back to an equal map).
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
    if !map.movers.is_empty() {
        out.push_str("    movers: [\n");
        for mover in &map.movers {
            out.push_str(&format!("        {},\n", mover_to_ron(mover)));
        }
        out.push_str("    ],\n");
    }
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

/// One mover as RON, on one line, with every number in its shortest exact form.
fn mover_to_ron(mover: &Mover) -> String {
    let shape = match mover.shape {
        MoverShape::Disc { radius_m } => format!("Disc(radius_m: {radius_m:?})"),
        MoverShape::Rect { length_m, width_m } => {
            format!("Rect(length_m: {length_m:?}, width_m: {width_m:?})")
        }
    };
    let path: Vec<String> = mover
        .path
        .iter()
        .map(|p| format!("({:?}, {:?})", p[0], p[1]))
        .collect();
    let mode = match mover.mode {
        PathMode::Loop => "Loop",
        PathMode::PingPong => "PingPong",
    };
    format!(
        "(shape: {shape}, path: [{}], speed_mps: {:?}, mode: {mode}, phase_s: {:?})",
        path.join(", "),
        mover.speed_mps,
        mover.phase_s
    )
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
/// ([`crate::io::write_atomic`]). The format follows the extension: `.ron`, or ROS
/// map_server `.yaml`/`.yml` with its PGM beside it ([`crate::io::save_map_as_ros`]).
pub fn save_map(path: &Path, map: &Map) -> Result<(), MapError> {
    if crate::io::Format::from_path(path) == Some(crate::io::Format::RosYaml) {
        return crate::io::save_map_as_ros(path, map);
    }
    let text = match MapFormat::of_path(path)? {
        MapFormat::Ron => map_to_ron_string(map),
    };
    crate::io::write_atomic(path, text.as_bytes())
}

/// The built-in default map (Map 1 of the paper, `maps/map1-dense.ron`).
pub fn builtin_map1() -> Map {
    const TEXT: &str = include_str!("../../../../maps/map1-dense.ron");
    // The file is part of the build and tested to parse; failing here is a build defect.
    parse_map_ron(TEXT, "maps/map1-dense.ron").expect("the built-in Map 1 parses")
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
    #[serde(default)]
    movers: Vec<Mover>,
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
            movers: self.movers,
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

impl FieldPlaces {
    fn scan(text: &str) -> Self {
        let mut places = Self::default();
        let chars: Vec<char> = text.chars().collect();
        let (mut k, mut line, mut column) = (0usize, 1usize, 1usize);
        let mut depth = 0usize;
        let mut in_cells = false;
        let mut cells_depth = 0usize;
        // Inside `movers: [ (…), (…) ]`: each entry opens at depth 2, its fields at depth 3.
        let mut in_movers = false;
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
                if in_movers && depth == 2 {
                    places.movers.push(MoverPlaces {
                        start: Some(Place { line, column }),
                        fields: Vec::new(),
                    });
                }
                depth += 1;
                step(&mut k, &mut line, &mut column);
            } else if c == ')' || c == ']' || c == '}' {
                depth = depth.saturating_sub(1);
                if in_cells && depth <= cells_depth {
                    in_cells = false;
                }
                if in_movers && depth <= 1 {
                    in_movers = false;
                }
                step(&mut k, &mut line, &mut column);
            } else if c.is_ascii_alphabetic() || c == '_' {
                let place = Place { line, column };
                let mut ident = String::new();
                while k < chars.len() && (chars[k].is_ascii_alphanumeric() || chars[k] == '_') {
                    ident.push(chars[k]);
                    step(&mut k, &mut line, &mut column);
                }
                if in_movers && depth == 3 {
                    if let Some(mover) = places.movers.last_mut() {
                        mover.fields.push((ident.clone(), place));
                    }
                }
                if depth == 1 {
                    match ident.as_str() {
                        "movers" => {
                            places.movers.clear();
                            in_movers = true;
                        }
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
mod tests;
