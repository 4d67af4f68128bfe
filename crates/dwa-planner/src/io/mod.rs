//! Map files: the native RON format ([`load_map`], [`save_map`]) and the formats that users
//! already have: ROS map_server YAML with its PGM or PNG image (read and written), MovingAI
//! `.map` (read) and plain PNG images (read).
//!
//! Each reader gives an [`ImportedMap`]: the grid, and a start and goal where the format has
//! them (only the YAML files this crate writes carry them, as extra keys map_server ignores).
//! [`endpoints_or_defaults`] fills in what is missing, so that a file without a start and goal
//! still opens; the command line's `--start` / `--goal` then override those.
//!
//! Architecture invariant: every map file goes through this module, and [`crate::map`] knows
//! no file format; [`load_map`] and [`save_map`] pick the format by the file's extension.

pub mod movingai;
pub mod pgm;
pub mod png;
mod raster;
mod ron_map;
pub mod ros;
mod yaml;

use std::io::Write;
use std::path::Path;

use crate::grid::Grid;
use crate::map::{validate_map, Map, MapError};
use crate::robot::Pose;

pub use crate::map::MAX_MAP_SIDE_CELLS;
pub use ron_map::{builtin_map1, load_map, map_to_ron_string, parse_map_ron, save_map, MapFormat};

/// Metres per cell of a PNG map when the caller names none.
pub const DEFAULT_PNG_RESOLUTION_M: f64 = 0.05;

/// Metres per cell of a MovingAI map when the caller names none.
///
/// MovingAI maps are unitless game grids whose corridors are often one cell wide; 0.5 m (the
/// cell size of the paper-style RON maps) lets the default 0.2 m-radius robot pass such a
/// corridor, where 0.05 m would make a 512-cell map 25 m wide and every corridor impassable.
pub const DEFAULT_MOVINGAI_RESOLUTION_M: f64 = 0.5;

/// The clearance (metres to the nearest obstacle or the border) that a default start or goal
/// looks for: the default robot's 0.2 m radius and a margin.
pub const DEFAULT_ENDPOINT_CLEARANCE_M: f64 = 0.5;

/// The errors of this module are the map loader's: file, line and column where known.
pub type FormatError = MapError;

/// An error about the whole file.
pub(crate) fn file_error(file: &str, message: impl Into<String>) -> FormatError {
    MapError {
        file: file.to_string(),
        line: None,
        column: None,
        message: message.into(),
    }
}

/// An error on one line (1-based).
pub(crate) fn line_error(file: &str, line: usize, message: impl Into<String>) -> FormatError {
    MapError {
        line: Some(line),
        ..file_error(file, message)
    }
}

/// An error at one line and column (1-based).
pub(crate) fn place_error(
    file: &str,
    line: usize,
    column: usize,
    message: impl Into<String>,
) -> FormatError {
    MapError {
        line: Some(line),
        column: Some(column),
        ..file_error(file, message)
    }
}

/// A map read from a non-RON file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedMap {
    /// Display name (the file's stem unless the file names one).
    pub name: String,
    /// The occupancy grid, row 0 at the bottom.
    pub grid: Grid,
    /// The start, where the file has one.
    pub start: Option<Pose>,
    /// The goal (metres), where the file has one.
    pub goal: Option<[f64; 2]>,
}

/// What a reader needs beyond the file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImportOptions {
    /// Metres per cell for formats that have no resolution of their own (PNG, MovingAI);
    /// `None` takes [`DEFAULT_PNG_RESOLUTION_M`] / [`DEFAULT_MOVINGAI_RESOLUTION_M`].
    /// ROS maps always use their YAML's `resolution`.
    pub resolution_m: Option<f64>,
}

/// The map formats of this module, by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// ROS map_server: `.yaml` / `.yml` and the image it names.
    RosYaml,
    /// MovingAI benchmark grid: `.map`.
    MovingAi,
    /// A plain image, one cell per pixel: `.png`.
    Png,
}

impl Format {
    /// The format of `path` by its extension (case-insensitive), or `None` for others.
    pub fn from_path(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "yaml" | "yml" => Some(Self::RosYaml),
            "map" => Some(Self::MovingAi),
            "png" => Some(Self::Png),
            _ => None,
        }
    }
}

/// Reads a ROS YAML, MovingAI or PNG map, picking the reader by the file's extension.
pub fn import_map(path: &Path, options: &ImportOptions) -> Result<ImportedMap, FormatError> {
    match Format::from_path(path) {
        Some(format) => import_format(path, format, options),
        None => Err(file_error(
            &path.display().to_string(),
            "unknown map format: expected .ron, .yaml/.yml (ROS map_server), .map (MovingAI) or .png",
        )),
    }
}

fn import_format(
    path: &Path,
    format: Format,
    options: &ImportOptions,
) -> Result<ImportedMap, FormatError> {
    match format {
        Format::RosYaml => ros::load_ros_map(path),
        Format::MovingAi => movingai::load_movingai_map(path, options.resolution_m),
        Format::Png => png::load_png_map(path, options.resolution_m),
    }
}

/// Loads a map in any format by its extension: RON through [`load_map`], the
/// others through this module with `options`, start and goal defaulted where the file has
/// none (see [`endpoints_or_defaults`]), and validated as RON maps are.
pub fn load_map_with(path: &Path, options: &ImportOptions) -> Result<Map, MapError> {
    match Format::from_path(path) {
        Some(format) => load_format_as_map(path, format, options),
        None => load_map(path),
    }
}

/// Reads a non-RON map file of `format` as a validated [`Map`] (what `load_map` calls).
pub fn load_format_as_map(
    path: &Path,
    format: Format,
    options: &ImportOptions,
) -> Result<Map, MapError> {
    let file = path.display().to_string();
    imported_into_map(import_format(path, format, options)?, &file)
}

/// An imported map as a [`Map`]: missing endpoints defaulted, then validated.
pub fn imported_into_map(imported: ImportedMap, file: &str) -> Result<Map, MapError> {
    let (start, goal) = endpoints_or_defaults(&imported, file)?;
    let map = Map {
        name: imported.name,
        grid: imported.grid,
        start,
        goal,
        movers: Vec::new(),
    };
    validate_map(&map, file)?;
    Ok(map)
}

/// Writes `map` as a ROS map_server YAML at `path` with its PGM beside it (what `save_map`
/// calls for `.yaml` / `.yml`); see [`ros::save_ros_map`].
pub fn save_map_as_ros(path: &Path, map: &Map) -> Result<(), MapError> {
    ros::save_ros_map(path, &map.name, &map.grid, Some(map.start), Some(map.goal))
}

/// Refuses grids larger than [`MAX_MAP_SIDE_CELLS`] per side, or empty ones, before a reader
/// allocates them.
pub fn check_size(width: usize, height: usize, file: &str) -> Result<(), FormatError> {
    if width == 0 || height == 0 {
        return Err(file_error(
            file,
            format!("the map has no cells ({width} x {height})"),
        ));
    }
    if width > MAX_MAP_SIDE_CELLS || height > MAX_MAP_SIDE_CELLS {
        return Err(file_error(
            file,
            format!(
                "the map is {width} x {height} cells; the most accepted is \
                 {MAX_MAP_SIDE_CELLS} x {MAX_MAP_SIDE_CELLS}"
            ),
        ));
    }
    Ok(())
}

/// Refuses a resolution that is not a positive, finite number of metres.
pub fn check_resolution(resolution_m: f64, file: &str) -> Result<(), FormatError> {
    if resolution_m.is_finite() && resolution_m > 0.0 {
        Ok(())
    } else {
        Err(file_error(
            file,
            format!(
                "the resolution must be a positive number of metres per cell, not {resolution_m}"
            ),
        ))
    }
}

/// The start and goal of `map`, with defaults for those the file lacks.
///
/// The default start is the centre of the free cell nearest the grid's lower-left corner
/// that has [`DEFAULT_ENDPOINT_CLEARANCE_M`] of room (to obstacles and the border), the
/// default goal the same nearest the upper-right corner; where no cell has that much room,
/// half as much is asked for, and so on, down to any free cell. Ties go to the lower row,
/// then the left column, so the choice is deterministic. The default heading points from
/// the start at the goal. Returns an error only when the grid has no free cell at all.
///
/// # Performance
/// The search walks outward from the corner and stops at the first ring of cells farther
/// than the best cell found, checking each cell's room against the cells around it, so an
/// open 4096 × 4096 map costs about as much as a small one.
pub fn endpoints_or_defaults(
    map: &ImportedMap,
    file: &str,
) -> Result<(Pose, [f64; 2]), FormatError> {
    if let (Some(start), Some(goal)) = (map.start, map.goal) {
        return Ok((start, goal));
    }
    let grid = &map.grid;
    let goal = match map.goal {
        Some(goal) => goal,
        None => roomy_cell_near(grid, Corner::UpperRight)
            .ok_or_else(|| file_error(file, "the map has no free cell for a goal"))?,
    };
    let start = match map.start {
        Some(start) => start,
        None => {
            let [x, y] = roomy_cell_near(grid, Corner::LowerLeft)
                .ok_or_else(|| file_error(file, "the map has no free cell for a start"))?;
            let heading_rad = if (goal[0] - x).hypot(goal[1] - y) > 0.0 {
                (goal[1] - y).atan2(goal[0] - x)
            } else {
                0.0
            };
            Pose::new(x, y, heading_rad)
        }
    };
    Ok((start, goal))
}

/// The grid corner a default endpoint is sought near.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Corner {
    LowerLeft,
    UpperRight,
}

/// The centre of the free cell nearest `corner` with the most room asked for that any cell
/// has: [`DEFAULT_ENDPOINT_CLEARANCE_M`], halved until found; `None` for a grid without a
/// free cell.
fn roomy_cell_near(grid: &Grid, corner: Corner) -> Option<[f64; 2]> {
    let mut clearance_m = DEFAULT_ENDPOINT_CLEARANCE_M;
    // Every free cell's centre has half a cell of room, so below that any free cell does;
    // the last try asks for none at all, so rounding cannot turn a free cell away.
    while clearance_m > 0.5 * grid.resolution_m() {
        if let Some(centre) = nearest_with_clearance(grid, corner, clearance_m) {
            return Some(centre);
        }
        clearance_m *= 0.5;
    }
    nearest_with_clearance(grid, corner, 0.0)
}

/// The centre of the free cell nearest `corner` whose centre is at least `clearance_m` from
/// every obstacle cell and from the border.
fn nearest_with_clearance(grid: &Grid, corner: Corner, clearance_m: f64) -> Option<[f64; 2]> {
    let (width, height) = (grid.width(), grid.height());
    let resolution_m = grid.resolution_m();
    // Cell (i, j) counted from the corner, as grid cell (ix, iy).
    let cell = |i: usize, j: usize| match corner {
        Corner::LowerLeft => (i, j),
        Corner::UpperRight => (width - 1 - i, height - 1 - j),
    };
    // (distance², iy, ix) of the best cell so far: nearest, then lower row, then left column.
    let mut best: Option<(f64, usize, usize)> = None;
    for ring in 0..width.max(height) {
        // Every centre of ring k is at least (k + ½) cells from the corner.
        let ring_min_m = (ring as f64 + 0.5) * resolution_m;
        if best.is_some_and(|(d2, _, _)| ring_min_m * ring_min_m > d2) {
            break;
        }
        // Ring k: i = k with j ≤ k, and j = k with i < k (within the grid).
        let column = (ring < width).then_some(ring);
        let row = (ring < height).then_some(ring);
        let side_a = column
            .into_iter()
            .flat_map(|i| (0..=ring.min(height - 1)).map(move |j| (i, j)));
        let side_b = row
            .into_iter()
            .flat_map(|j| (0..ring.min(width)).map(move |i| (i, j)));
        for (i, j) in side_a.chain(side_b) {
            let (ix, iy) = cell(i, j);
            if grid.is_obstacle(ix, iy) {
                continue;
            }
            let d2 = ((i as f64 + 0.5) * resolution_m).powi(2)
                + ((j as f64 + 0.5) * resolution_m).powi(2);
            let better = best.is_none_or(|(bd2, biy, bix)| (d2, iy, ix) < (bd2, biy, bix));
            if better && has_clearance(grid, ix, iy, clearance_m) {
                best = Some((d2, iy, ix));
            }
        }
    }
    best.map(|(_, iy, ix)| grid.cell_center_m(ix, iy))
}

/// Whether the centre of cell (ix, iy) is at least `clearance_m` from the border and from
/// every obstacle cell (only the cells within that distance are looked at).
fn has_clearance(grid: &Grid, ix: usize, iy: usize, clearance_m: f64) -> bool {
    let [x, y] = grid.cell_center_m(ix, iy);
    let [x0, y0] = grid.origin_m();
    let [x1, y1] = grid.max_corner_m();
    if x - x0 < clearance_m || x1 - x < clearance_m || y - y0 < clearance_m || y1 - y < clearance_m
    {
        return false;
    }
    let resolution_m = grid.resolution_m();
    let reach = (clearance_m / resolution_m).ceil() as usize + 1;
    let limit2 = clearance_m * clearance_m;
    for b in iy.saturating_sub(reach)..(iy + reach + 1).min(grid.height()) {
        for a in ix.saturating_sub(reach)..(ix + reach + 1).min(grid.width()) {
            if !grid.is_obstacle(a, b) {
                continue;
            }
            let [sx, sy] = grid.cell_min_corner_m(a, b);
            let dx = (sx - x).max(x - (sx + resolution_m)).max(0.0);
            let dy = (sy - y).max(y - (sy + resolution_m)).max(0.0);
            if dx * dx + dy * dy < limit2 {
                return false;
            }
        }
    }
    true
}

/// The file's stem as a display name, or "Untitled".
pub(crate) fn stem_name(path: &Path) -> String {
    path.file_stem()
        .map(|stem| stem.to_string_lossy().into_owned())
        .filter(|stem| !stem.is_empty())
        .unwrap_or_else(|| "Untitled".to_string())
}

/// The largest map or map image file read, in bytes. A full 4096 × 4096 RON map is about
/// 17 MiB and a text (`P2`) PGM of that size about 64 MiB; the limit keeps a mistaken
/// multi-gigabyte file from being read into memory before the cell limit could refuse it.
pub const MAX_MAP_FILE_BYTES: u64 = 128 * 1024 * 1024;

/// Why a whole-file read failed.
#[derive(Debug)]
pub(crate) enum ReadError {
    /// Opening or reading failed.
    Io(std::io::Error),
    /// The file holds more than [`MAX_MAP_FILE_BYTES`]: its size in bytes (at least).
    TooLarge(u64),
}

/// Reads a whole file of at most [`MAX_MAP_FILE_BYTES`]. The size is checked before
/// reading, and the read itself stops past the limit (a file that grows, or a device that
/// reports no size, cannot make it read more).
pub(crate) fn read_whole_file(path: &Path) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let reported = file.metadata().map_err(ReadError::Io)?.len();
    if reported > MAX_MAP_FILE_BYTES {
        return Err(ReadError::TooLarge(reported));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(reported).unwrap_or(0));
    file.take(MAX_MAP_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    let read = bytes.len() as u64;
    if read > MAX_MAP_FILE_BYTES {
        return Err(ReadError::TooLarge(read));
    }
    Ok(bytes)
}

/// The message for a file over [`MAX_MAP_FILE_BYTES`] of `bytes` bytes.
pub(crate) fn too_large_message(bytes: u64) -> String {
    const MIB: f64 = 1024.0 * 1024.0;
    format!(
        "the file is too large to be a map: {:.1} MiB; map files are at most {} MiB \
         (maps are at most {MAX_MAP_SIDE_CELLS} x {MAX_MAP_SIDE_CELLS} cells)",
        bytes as f64 / MIB,
        MAX_MAP_FILE_BYTES / (1024 * 1024)
    )
}

/// Reads a whole file (at most [`MAX_MAP_FILE_BYTES`]), with an error naming it.
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, FormatError> {
    let file = path.display().to_string();
    read_whole_file(path).map_err(|error| match error {
        ReadError::Io(error) => file_error(&file, format!("cannot read: {error}")),
        ReadError::TooLarge(bytes) => file_error(&file, too_large_message(bytes)),
    })
}

/// The file a save to `path` must replace: `path` itself, or where it leads when it is a
/// symbolic link, so that the link stays a link and the real file gets the save. A link
/// whose target does not exist yet is followed one step.
pub fn save_target(path: &Path) -> std::path::PathBuf {
    if let Ok(real) = std::fs::canonicalize(path) {
        return real;
    }
    match std::fs::read_link(path) {
        Ok(target) => path
            .parent()
            .map_or_else(|| target.clone(), |folder| folder.join(&target)),
        Err(_) => path.to_path_buf(),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file beside the real file, flushed and
/// synced, then renamed over it, so that a crash or a full disk never leaves half a file.
/// A symbolic link is followed (the file it leads to is replaced, the link stays), and the
/// replaced file's permissions are kept. Errors name `path` as given.
///
/// This is the one atomic writer of the project: maps in every format, settings and exports.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FormatError> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    // Two saves from one process (say an autosave and a save on another thread) must not
    // share a temporary file.
    static SAVES: AtomicUsize = AtomicUsize::new(0);

    let file = path.display().to_string();
    let fail = |what: &str, error: std::io::Error| {
        file_error(&file, format!("cannot save ({what}): {error}"))
    };
    if path.file_name().is_none() {
        return Err(file_error(&file, "not a file name"));
    }
    let target = save_target(path);
    let Some(target_name) = target.file_name() else {
        return Err(file_error(&file, "not a file name"));
    };
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(target_name);
    temp_name.push(format!(
        ".{}-{}.tmp",
        std::process::id(),
        SAVES.fetch_add(1, Ordering::Relaxed)
    ));
    let temp_path = target.with_file_name(temp_name);
    let old_permissions = std::fs::metadata(&target).ok().map(|m| m.permissions());
    let result = (|| {
        let mut temp = std::fs::File::create(&temp_path)
            .map_err(|e| fail("creating a temporary file beside it", e))?;
        temp.write_all(bytes).map_err(|e| fail("writing", e))?;
        temp.sync_all().map_err(|e| fail("writing", e))?;
        drop(temp);
        if let Some(permissions) = old_permissions {
            std::fs::set_permissions(&temp_path, permissions)
                .map_err(|e| fail("keeping its permissions", e))?;
        }
        std::fs::rename(&temp_path, &target).map_err(|e| fail("replacing it", e))
    })();
    if result.is_err() {
        // The temporary file is ours; a failed write should not leave it behind.
        let _ = std::fs::remove_file(&temp_path);
    }
    result
}

#[cfg(test)]
pub(crate) mod test_dir {
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A fresh, empty directory under the system temp folder, removed when dropped.
    pub struct TempDir(pub PathBuf);

    impl TempDir {
        pub fn new(label: &str) -> Self {
            static COUNTER: AtomicUsize = AtomicUsize::new(0);
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let path = std::env::temp_dir()
                .join(format!("dwa-formats-{label}-{}-{n}", std::process::id()));
            let _ = std::fs::remove_dir_all(&path);
            std::fs::create_dir_all(&path).expect("temp dir");
            Self(path)
        }

        pub fn join(&self, name: &str) -> PathBuf {
            self.0.join(name)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_follows_the_extension_case_insensitively() {
        assert_eq!(
            Format::from_path(Path::new("a/b.YAML")),
            Some(Format::RosYaml)
        );
        assert_eq!(Format::from_path(Path::new("b.yml")), Some(Format::RosYaml));
        assert_eq!(
            Format::from_path(Path::new("b.map")),
            Some(Format::MovingAi)
        );
        assert_eq!(Format::from_path(Path::new("b.Png")), Some(Format::Png));
        assert_eq!(Format::from_path(Path::new("b.ron")), None);
        assert_eq!(Format::from_path(Path::new("noext")), None);
    }

    #[test]
    fn oversized_and_empty_grids_are_refused_with_the_file_named() {
        assert!(check_size(4096, 4096, "f").is_ok());
        let error = check_size(4097, 10, "big.png").unwrap_err();
        assert_eq!(error.file, "big.png");
        assert!(error.message.contains("4097 x 10"), "{}", error.message);
        assert!(check_size(0, 3, "f").is_err());
    }

    #[test]
    fn default_endpoints_have_room_near_opposite_corners() {
        // 8 × 8 cells of 0.25 m, one obstacle at cell (2, 2) = [0.5, 0.75]².
        let mut grid = Grid::new(8, 8, 0.25, [0.0, 0.0]);
        grid.set(2, 2, true);
        let map = ImportedMap {
            name: "t".into(),
            grid,
            start: None,
            goal: None,
        };
        let (start, goal) = endpoints_or_defaults(&map, "t").expect("free cells");
        // Without the obstacle the start would be cell (2, 2) itself, 0.625 m from each
        // border. With it, cells (5, 2) and (2, 5) are the nearest with 0.5 m of room
        // (0.625 m to the square); they tie and the lower row wins.
        assert_eq!([start.x, start.y], [1.375, 0.625]);
        // Cell (5, 5): 0.625 m from the top and right borders; (6, 6) has only 0.375 m.
        assert_eq!(goal, [1.375, 1.375]);
        assert!((start.heading_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn default_endpoints_fall_back_to_the_roomiest_cell() {
        // 3 × 3 cells of 0.1 m: no cell has 0.5 m of room; the middle one has the most.
        let map = ImportedMap {
            name: "t".into(),
            grid: Grid::new(3, 3, 0.1, [0.0, 0.0]),
            start: None,
            goal: None,
        };
        let (start, goal) = endpoints_or_defaults(&map, "t").expect("free cells");
        assert!((start.x - 0.15).abs() < 1e-12 && (start.y - 0.15).abs() < 1e-12);
        assert_eq!(goal, [start.x, start.y]);
    }

    #[test]
    fn ring_search_agrees_with_a_brute_force_search() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for case in 0..300 {
            let (width, height) = (1 + (next() % 14) as usize, 1 + (next() % 14) as usize);
            let resolution_m = [0.1, 0.25, 0.5][case % 3];
            let density = (next() % 60) as f64 / 100.0;
            let mut grid = Grid::new(width, height, resolution_m, [-1.0, 2.0]);
            for iy in 0..height {
                for ix in 0..width {
                    if (next() % 1000) as f64 / 1000.0 < density {
                        grid.set(ix, iy, true);
                    }
                }
            }
            for clearance_m in [0.0, 0.1, 0.3, 0.5] {
                for corner in [Corner::LowerLeft, Corner::UpperRight] {
                    // Every free cell, its distance from the corner in cells counted from it.
                    let mut expected: Option<(f64, usize, usize)> = None;
                    for iy in 0..height {
                        for ix in 0..width {
                            let [x, y] = grid.cell_center_m(ix, iy);
                            let room = crate::naive::naive_obstacle_distance_m(&grid, x, y);
                            if grid.is_obstacle(ix, iy) || room < clearance_m {
                                continue;
                            }
                            let (i, j) = match corner {
                                Corner::LowerLeft => (ix, iy),
                                Corner::UpperRight => (width - 1 - ix, height - 1 - iy),
                            };
                            let d2 = ((i as f64 + 0.5) * resolution_m).powi(2)
                                + ((j as f64 + 0.5) * resolution_m).powi(2);
                            if expected.is_none_or(|e| (d2, iy, ix) < e) {
                                expected = Some((d2, iy, ix));
                            }
                        }
                    }
                    let expected = expected.map(|(_, iy, ix)| grid.cell_center_m(ix, iy));
                    assert_eq!(
                        nearest_with_clearance(&grid, corner, clearance_m),
                        expected,
                        "case {case}, {width} × {height}, {clearance_m} m, {corner:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn given_endpoints_are_kept_and_a_full_grid_is_refused() {
        let mut grid = Grid::new(2, 2, 1.0, [0.0, 0.0]);
        let map = ImportedMap {
            name: "t".into(),
            grid: grid.clone(),
            start: Some(Pose::new(0.5, 0.5, 1.0)),
            goal: Some([1.5, 1.5]),
        };
        let (start, goal) = endpoints_or_defaults(&map, "t").expect("given");
        assert_eq!(start, Pose::new(0.5, 0.5, 1.0));
        assert_eq!(goal, [1.5, 1.5]);
        for (ix, iy) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            grid.set(ix, iy, true);
        }
        let full = ImportedMap {
            grid,
            start: None,
            goal: None,
            ..map
        };
        assert!(endpoints_or_defaults(&full, "full.png").is_err());
    }

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temp() {
        let dir = test_dir::TempDir::new("atomic");
        let path = dir.join("out.txt");
        write_atomic(&path, b"one").expect("write");
        write_atomic(&path, b"two").expect("rewrite");
        assert_eq!(std::fs::read(&path).expect("read"), b"two");
        let entries: Vec<_> = std::fs::read_dir(&dir.0).expect("dir").collect();
        assert_eq!(entries.len(), 1, "only the file itself remains");
    }
}
