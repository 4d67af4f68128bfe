//! ROS map_server maps: a YAML file and the PGM or PNG image it names.
//!
//! Reading follows map_server (ROS 1 `image_loader.cpp`, ROS 2 `nav2_map_server` `map_io`):
//!
//! - YAML keys `image` (relative to the YAML's folder unless absolute), `resolution` (m/pixel),
//!   `origin: [x, y, yaw]` (the world pose of the lower-left pixel), `negate` (0/1),
//!   `occupied_thresh`, `free_thresh`, all required, and `mode` (optional: `trinary`, the
//!   default, `scale` or `raw`). Unknown keys are ignored, as map_server ignores them.
//! - Per pixel, the mean of its samples: in `trinary` mode of all of them, alpha included (as
//!   map_server averages), in `scale` and `raw` of the colour samples only.
//! - `trinary` and `scale`: occ = (255 − mean)/255, or mean/255 when `negate`;
//!   occ > occupied_thresh → obstacle, occ < free_thresh → free, otherwise unknown.
//!   Unknown cells, and `scale` mode's in-between probabilities, are obstacles here: the grid
//!   is free-or-blocked, and a planner must not drive into what it does not know.
//! - `raw`: the (negated if asked) mean is the occupancy in percent; p = value/100 goes
//!   through the same thresholds, and values above 100 (map_server's 255 = unknown) are
//!   obstacles.
//! - Image row 0 is the top of the map (highest y). The origin's yaw is read and not applied:
//!   grids here are axis-aligned, as in most of ROS itself.
//!
//! Writing produces what `map_saver` does for a free-or-blocked grid: a `P5` PGM beside the
//! YAML (free 254, occupied 0), `negate: 0`, `occupied_thresh: 0.65`, `free_thresh: 0.196`,
//! and the grid's origin and resolution. Start, goal and name go into extra keys
//! (`dwa_start: [x_m, y_m, heading_deg]`, `dwa_goal: [x_m, y_m]`, `dwa_name`) that map_server
//! ignores and that this reader takes back, so RON → ROS → RON keeps them.

use std::path::{Path, PathBuf};

use super::raster::{decode_png, Raster};
use super::yaml::{parse_entries, Entry, Value};
use super::{
    file_error, line_error, pgm, read_bytes, stem_name, write_atomic, FormatError, ImportedMap,
};
use crate::grid::Grid;
use crate::robot::Pose;

/// How map_server turns pixels into occupancy (`mode:`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RosMode {
    /// Free, occupied or unknown by the two thresholds (the default).
    Trinary,
    /// Like trinary, with in-between values as occupancy probabilities.
    Scale,
    /// Pixel values are occupancy percentages.
    Raw,
}

/// The contents of a map_server YAML file.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMapYaml {
    /// The image file as written in the YAML.
    pub image: String,
    /// The 1-based line of `image:` (for errors about the image).
    pub image_line: usize,
    /// Metres per pixel.
    pub resolution_m: f64,
    /// World pose of the lower-left pixel: `[x_m, y_m, yaw_rad]`.
    pub origin: [f64; 3],
    /// Whether white means occupied.
    pub negate: bool,
    /// Occupancy above which a pixel is an obstacle.
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free.
    pub free_thresh: f64,
    /// How pixels become occupancy.
    pub mode: RosMode,
    /// `dwa_name`, where given.
    pub name: Option<String>,
    /// `dwa_start`, where given.
    pub start: Option<Pose>,
    /// `dwa_goal`, where given.
    pub goal: Option<[f64; 2]>,
}

/// The thresholds `map_saver` writes and this module writes.
pub const SAVE_OCCUPIED_THRESH: f64 = 0.65;
/// See [`SAVE_OCCUPIED_THRESH`].
pub const SAVE_FREE_THRESH: f64 = 0.196;
/// The grey value written for free cells.
pub const SAVE_FREE_GREY: u8 = 254;
/// The grey value written for obstacle cells.
pub const SAVE_OCCUPIED_GREY: u8 = 0;

/// Typed access to the YAML entries, with errors naming the line.
struct Entries<'a> {
    entries: &'a [Entry],
    file: &'a str,
}

impl Entries<'_> {
    fn get(&self, key: &str) -> Option<&Entry> {
        self.entries.iter().find(|entry| entry.key == key)
    }

    fn required(&self, key: &str) -> Result<&Entry, FormatError> {
        self.get(key)
            .ok_or_else(|| file_error(self.file, format!("the map_server YAML has no `{key}:`")))
    }

    fn scalar<'e>(&self, entry: &'e Entry) -> Result<&'e str, FormatError> {
        match &entry.value {
            Value::Scalar(text) if !text.is_empty() => Ok(text),
            _ => Err(line_error(
                self.file,
                entry.line,
                format!("`{}` must be a single value", entry.key),
            )),
        }
    }

    fn number(&self, entry: &Entry, text: &str) -> Result<f64, FormatError> {
        text.trim()
            .parse::<f64>()
            .ok()
            .filter(|value| value.is_finite())
            .ok_or_else(|| {
                line_error(
                    self.file,
                    entry.line,
                    format!("`{}` must be a number, not {text:?}", entry.key),
                )
            })
    }

    fn required_number(&self, key: &str) -> Result<f64, FormatError> {
        let entry = self.required(key)?;
        let text = self.scalar(entry)?;
        self.number(entry, text)
    }

    /// A list of exactly `N` numbers, or `None` when the key is absent.
    fn numbers<const N: usize>(
        &self,
        key: &str,
        shape: &str,
    ) -> Result<Option<[f64; N]>, FormatError> {
        let Some(entry) = self.get(key) else {
            return Ok(None);
        };
        let wrong = || {
            line_error(
                self.file,
                entry.line,
                format!("`{key}` must be a list of {N} numbers {shape}"),
            )
        };
        let Value::List(items) = &entry.value else {
            return Err(wrong());
        };
        if items.len() != N {
            return Err(wrong());
        }
        let mut out = [0.0; N];
        for (slot, item) in out.iter_mut().zip(items) {
            *slot = self.number(entry, item)?;
        }
        Ok(Some(out))
    }
}

/// Parses a map_server YAML file's text.
pub fn parse_ros_yaml(text: &str, file: &str) -> Result<RosMapYaml, FormatError> {
    let entries = parse_entries(text, file)?;
    let entries = Entries {
        entries: &entries,
        file,
    };

    let image_entry = entries.required("image")?;
    let image = entries.scalar(image_entry)?.to_string();

    let resolution_m = entries.required_number("resolution")?;
    if resolution_m <= 0.0 {
        let line = entries.required("resolution")?.line;
        return Err(line_error(
            file,
            line,
            format!("`resolution` must be positive (metres per pixel), not {resolution_m}"),
        ));
    }

    let origin = entries
        .numbers::<3>("origin", "[x, y, yaw]")?
        .ok_or_else(|| file_error(file, "the map_server YAML has no `origin:`"))?;

    let negate_entry = entries.required("negate")?;
    let negate = match entries.scalar(negate_entry)? {
        "0" | "false" | "False" | "FALSE" => false,
        "1" | "true" | "True" | "TRUE" => true,
        other => {
            return Err(line_error(
                file,
                negate_entry.line,
                format!("`negate` must be 0 or 1, not {other:?}"),
            ))
        }
    };

    let occupied_thresh = entries.required_number("occupied_thresh")?;
    let free_thresh = entries.required_number("free_thresh")?;

    let mode = match entries.get("mode") {
        None => RosMode::Trinary,
        Some(entry) => match entries.scalar(entry)?.to_ascii_lowercase().as_str() {
            "trinary" => RosMode::Trinary,
            "scale" => RosMode::Scale,
            "raw" => RosMode::Raw,
            other => {
                return Err(line_error(
                    file,
                    entry.line,
                    format!("`mode` must be trinary, scale or raw, not {other:?}"),
                ))
            }
        },
    };

    let name = match entries.get("dwa_name") {
        Some(entry) => Some(entries.scalar(entry)?.to_string()),
        None => None,
    };
    let start = entries
        .numbers::<3>("dwa_start", "[x_m, y_m, heading_deg]")?
        .map(|[x, y, heading_deg]| Pose::new(x, y, heading_deg.to_radians()));
    let goal = entries.numbers::<2>("dwa_goal", "[x_m, y_m]")?;

    Ok(RosMapYaml {
        image,
        image_line: image_entry.line,
        resolution_m,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
        name,
        start,
        goal,
    })
}

/// Whether a pixel is an obstacle by map_server's rule (see the module doc).
///
/// `mean` is the pixel's mean sample as [`RosMode`] averages it. (map_server also marks a
/// transparent in-between pixel unknown in `scale` mode; in-between is an obstacle here
/// either way, so alpha needs no test of its own.)
pub fn ros_pixel_is_obstacle(yaml: &RosMapYaml, mean: f64) -> bool {
    let shade = if yaml.negate { 255.0 - mean } else { mean };
    let occ = match yaml.mode {
        RosMode::Trinary | RosMode::Scale => (255.0 - shade) / 255.0,
        RosMode::Raw => {
            if shade > 100.0 {
                // Above 100 % is map_server's "unknown" (255) or invalid: not free.
                return true;
            }
            shade / 100.0
        }
    };
    if occ > yaml.occupied_thresh {
        true
    } else if occ < yaml.free_thresh {
        false
    } else {
        // Unknown (trinary) or an in-between probability (scale, raw): an obstacle here.
        true
    }
}

/// The grid of an image under `yaml`: row 0 of the image becomes the top row.
pub(crate) fn grid_from_raster(yaml: &RosMapYaml, raster: &Raster) -> Grid {
    let include_alpha = yaml.mode == RosMode::Trinary;
    let mut grid = Grid::new(
        raster.width,
        raster.height,
        yaml.resolution_m,
        [yaml.origin[0], yaml.origin[1]],
    );
    for row in 0..raster.height {
        let iy = raster.height - 1 - row;
        for col in 0..raster.width {
            let mean = raster.mean(col, row, include_alpha);
            if ros_pixel_is_obstacle(yaml, mean) {
                grid.set(col, iy, true);
            }
        }
    }
    grid
}

/// Reads an image named by a map_server YAML: PGM (`P2`/`P5`) or PNG, by content.
pub(crate) fn read_image(path: &Path) -> Result<Raster, FormatError> {
    let file = path.display().to_string();
    let bytes = read_bytes(path)?;
    if pgm::looks_like_pgm(&bytes) {
        pgm::decode_pgm(&bytes, &file)
    } else if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        decode_png(&bytes, &file)
    } else {
        Err(file_error(
            &file,
            "unsupported image: map_server images are read as PGM (P2/P5) or PNG",
        ))
    }
}

/// The image path a YAML names: relative to the YAML's folder unless absolute.
pub fn image_path(yaml_path: &Path, image: &str) -> PathBuf {
    let image = Path::new(image);
    if image.is_absolute() {
        image.to_path_buf()
    } else {
        yaml_path
            .parent()
            .map_or_else(|| image.to_path_buf(), |folder| folder.join(image))
    }
}

/// Reads a map_server YAML file and its image.
pub fn load_ros_map(path: &Path) -> Result<ImportedMap, FormatError> {
    let file = path.display().to_string();
    let bytes = read_bytes(path)?;
    let text = String::from_utf8(bytes)
        .map_err(|_| file_error(&file, "the map_server YAML is not UTF-8 text"))?;
    let yaml = parse_ros_yaml(&text, &file)?;
    // A relative image is beside the real YAML: through a link, the pair a save wrote.
    let raster = read_image(&image_path(&super::save_target(path), &yaml.image))
        .map_err(|error| image_error_on_yaml(error, &file, &yaml))?;
    let grid = grid_from_raster(&yaml, &raster);
    Ok(ImportedMap {
        name: yaml.name.clone().unwrap_or_else(|| stem_name(path)),
        grid,
        start: yaml.start,
        goal: yaml.goal,
    })
}

/// An error about the image a YAML names, turned into one about the YAML the user opened:
/// the YAML is the file, the `image:` line the place, and the image (with its own line and
/// column, where the image had them) is named in the message.
fn image_error_on_yaml(error: FormatError, yaml_file: &str, yaml: &RosMapYaml) -> FormatError {
    let mut place = String::new();
    if let Some(line) = error.line {
        place.push_str(&format!(":{line}"));
        if let Some(column) = error.column {
            place.push_str(&format!(":{column}"));
        }
    }
    line_error(
        yaml_file,
        yaml.image_line,
        format!(
            "its image {}{place} (from `image:`): {}",
            yaml.image, error.message
        ),
    )
}

/// `text` as a YAML double-quoted scalar.
fn quoted(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => {}
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The YAML text `save_ros_map` writes for `grid`, naming `image_name`.
///
/// Numbers use Rust's shortest round-trip form, so reading them back gives the same `f64`.
pub fn ros_yaml_string(
    image_name: &str,
    name: &str,
    grid: &Grid,
    start: Option<Pose>,
    goal: Option<[f64; 2]>,
) -> String {
    let [x, y] = grid.origin_m();
    let mut text = String::new();
    text.push_str("# ROS map_server map written by dwa-studio.\n");
    text.push_str(&format!("image: {}\n", quoted(image_name)));
    text.push_str("mode: trinary\n");
    text.push_str(&format!("resolution: {}\n", grid.resolution_m()));
    text.push_str(&format!("origin: [{x}, {y}, 0]\n"));
    text.push_str("negate: 0\n");
    text.push_str(&format!("occupied_thresh: {SAVE_OCCUPIED_THRESH}\n"));
    text.push_str(&format!("free_thresh: {SAVE_FREE_THRESH}\n"));
    text.push_str("# dwa-studio's own keys (map_server ignores them): name, start [x_m, y_m, heading_deg], goal [x_m, y_m].\n");
    text.push_str(&format!("dwa_name: {}\n", quoted(name)));
    if let Some(start) = start {
        text.push_str(&format!(
            "dwa_start: [{}, {}, {}]\n",
            start.x,
            start.y,
            start.heading_rad.to_degrees()
        ));
    }
    if let Some([gx, gy]) = goal {
        text.push_str(&format!("dwa_goal: [{gx}, {gy}]\n"));
    }
    text
}

/// The `P5` image `save_ros_map` writes for `grid` (free 254, occupied 0, row 0 on top).
pub fn ros_pgm_bytes(grid: &Grid) -> Vec<u8> {
    let mut samples = Vec::with_capacity(grid.width() * grid.height());
    for row in grid.rows_top_first() {
        samples.extend(row.into_iter().map(|occupied| {
            if occupied {
                SAVE_OCCUPIED_GREY
            } else {
                SAVE_FREE_GREY
            }
        }));
    }
    let comment = format!("CREATOR: dwa-studio {} m/pix", grid.resolution_m());
    pgm::encode_pgm_p5(grid.width(), grid.height(), &samples, &comment)
}

/// Writes `yaml_path` and, beside it, its PGM image (the YAML's stem + `.pgm`); each file
/// atomically, the image first so that the YAML never names a missing image. When
/// `yaml_path` is a symbolic link, the image goes beside the real YAML (which names it) and
/// takes the real YAML's stem. Errors name `yaml_path`, with the image in the message.
pub fn save_ros_map(
    yaml_path: &Path,
    name: &str,
    grid: &Grid,
    start: Option<Pose>,
    goal: Option<[f64; 2]>,
) -> Result<(), FormatError> {
    let file = yaml_path.display().to_string();
    super::check_size(grid.width(), grid.height(), &file)?;
    let real_yaml = super::save_target(yaml_path);
    let stem = real_yaml
        .file_stem()
        .map(|stem| stem.to_string_lossy().into_owned())
        .filter(|stem| !stem.is_empty())
        .ok_or_else(|| file_error(&file, "the YAML file needs a name"))?;
    let image_name = format!("{stem}.pgm");
    let image = real_yaml.with_file_name(&image_name);
    write_atomic(&image, &ros_pgm_bytes(grid)).map_err(|error| {
        // "cannot save (why): cause" about the image becomes the same about the YAML.
        let message = error.message.replacen(
            "cannot save",
            &format!("cannot save its image {image_name}"),
            1,
        );
        file_error(&file, message)
    })?;
    write_atomic(
        yaml_path,
        ros_yaml_string(&image_name, name, grid, start, goal).as_bytes(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::test_dir::TempDir;

    const YAML: &str = "image: room.pgm\nresolution: 0.25\norigin: [-1.0, 2.0, 0.0]\n\
                        negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    /// A 3 × 2 PGM, top row: white, black, unknown grey 205; bottom row: 100, 80, 254.
    fn write_room(dir: &TempDir, yaml: &str) -> PathBuf {
        let pgm = pgm::encode_pgm_p5(3, 2, &[255, 0, 205, 100, 80, 254], "test");
        std::fs::write(dir.join("room.pgm"), pgm).expect("pgm");
        let path = dir.join("room.yaml");
        std::fs::write(&path, yaml).expect("yaml");
        path
    }

    #[test]
    fn ros_map_loads_with_trinary_rule_unknown_as_obstacle_and_y_flip() {
        let dir = TempDir::new("ros-load");
        let map = load_ros_map(&write_room(&dir, YAML)).expect("loads");
        let grid = &map.grid;
        assert_eq!((grid.width(), grid.height()), (3, 2));
        assert_eq!(grid.resolution_m(), 0.25);
        assert_eq!(grid.origin_m(), [-1.0, 2.0]);
        assert_eq!(map.name, "room");
        assert_eq!((map.start, map.goal), (None, None));
        // Image top row is grid row 1: white free, black occupied, 205 unknown → obstacle.
        assert!(!grid.is_obstacle(0, 1));
        assert!(grid.is_obstacle(1, 1));
        assert!(
            grid.is_obstacle(2, 1),
            "205 is unknown (occ 0.19608 ≥ 0.196)"
        );
        // Bottom row: 100 → occ 0.608 unknown, 80 → occ 0.686 occupied, 254 free.
        assert!(grid.is_obstacle(0, 0));
        assert!(grid.is_obstacle(1, 0));
        assert!(!grid.is_obstacle(2, 0));
        // The world point of the lower-left pixel is the origin.
        assert_eq!(grid.cell_at(-0.9, 2.1), Some((0, 0)));
    }

    #[test]
    fn negate_swaps_dark_and_light() {
        let dir = TempDir::new("ros-negate");
        let yaml = YAML.replace("negate: 0", "negate: 1");
        let map = load_ros_map(&write_room(&dir, &yaml)).expect("loads");
        let grid = &map.grid;
        // occ = mean / 255: white (1.0) occupied, black (0) free, 205 (0.804) occupied,
        // 100 (0.392) unknown, 80 (0.314) unknown, 254 occupied.
        let expected_top = [true, false, true];
        let expected_bottom = [true, true, true];
        for ix in 0..3 {
            assert_eq!(grid.is_obstacle(ix, 1), expected_top[ix], "top {ix}");
            assert_eq!(grid.is_obstacle(ix, 0), expected_bottom[ix], "bottom {ix}");
        }
        // With a free threshold above 0.4, 100 and 80 become free.
        let yaml = yaml.replace("free_thresh: 0.196", "free_thresh: 0.4");
        let map = load_ros_map(&write_room(&dir, &yaml)).expect("loads");
        assert!(!map.grid.is_obstacle(0, 0));
        assert!(!map.grid.is_obstacle(1, 0));
        assert!(map.grid.is_obstacle(2, 0));
    }

    #[test]
    fn thresholds_are_strict_as_in_map_server() {
        let mut yaml = parse_ros_yaml(YAML, "t.yaml").expect("parses");
        yaml.occupied_thresh = 0.5;
        yaml.free_thresh = 0.5;
        // occ exactly at a threshold is neither above it nor below it: unknown.
        assert!(ros_pixel_is_obstacle(&yaml, 127.5));
        assert!(!ros_pixel_is_obstacle(&yaml, 128.0));
        assert!(ros_pixel_is_obstacle(&yaml, 127.0));
    }

    #[test]
    fn raw_and_scale_modes() {
        let mut yaml = parse_ros_yaml(&format!("{YAML}mode: raw\n"), "t.yaml").expect("raw");
        assert_eq!(yaml.mode, RosMode::Raw);
        assert!(!ros_pixel_is_obstacle(&yaml, 0.0), "0 % is free");
        assert!(ros_pixel_is_obstacle(&yaml, 100.0), "100 % is occupied");
        assert!(ros_pixel_is_obstacle(&yaml, 40.0), "in between is not free");
        assert!(ros_pixel_is_obstacle(&yaml, 255.0), "255 is unknown");
        yaml.mode = RosMode::Scale;
        assert!(!ros_pixel_is_obstacle(&yaml, 254.0));
        assert!(
            ros_pixel_is_obstacle(&yaml, 150.0),
            "in-between probability"
        );
    }

    #[test]
    fn trinary_averages_alpha_in_as_map_server_does() {
        let yaml = parse_ros_yaml(YAML, "t.yaml").expect("parses");
        // A white pixel with alpha 0: mean (255·3 + 0)/4 = 191.25 → occ 0.25: unknown.
        let raster = Raster {
            width: 1,
            height: 1,
            colour_channels: 3,
            has_alpha: true,
            samples: vec![255, 255, 255, 0],
        };
        assert!(grid_from_raster(&yaml, &raster).is_obstacle(0, 0));
        let opaque = Raster {
            samples: vec![255, 255, 255, 255],
            ..raster
        };
        assert!(!grid_from_raster(&yaml, &opaque).is_obstacle(0, 0));
    }

    #[test]
    fn png_image_beside_the_yaml_is_read() {
        let dir = TempDir::new("ros-png");
        let mut image = image::GrayImage::from_pixel(2, 3, image::Luma([255]));
        image.put_pixel(1, 0, image::Luma([0]));
        image.save(dir.join("room.png")).expect("png");
        let path = dir.join("room.yml");
        std::fs::write(&path, YAML.replace("room.pgm", "room.png")).expect("yaml");
        let map = load_ros_map(&path).expect("loads");
        assert_eq!((map.grid.width(), map.grid.height()), (2, 3));
        assert_eq!(map.grid.obstacle_count(), 1);
        assert!(map.grid.is_obstacle(1, 2), "pixel (1, 0) is the top row");
    }

    #[test]
    fn grid_round_trips_through_ros_files_with_endpoints() {
        let dir = TempDir::new("ros-round-trip");
        let rows: Vec<Vec<bool>> = ["#..#.", "..#..", "....#"]
            .iter()
            .map(|r| r.chars().map(|c| c == '#').collect())
            .collect();
        let grid = Grid::from_rows_top_first(&rows, 0.1, [0.3, -0.7]).expect("rows");
        let start = Pose::new(0.45, -0.55, 30f64.to_radians());
        let path = dir.join("out.yaml");
        save_ros_map(&path, "My \"map\"", &grid, Some(start), Some([0.65, -0.45])).expect("saves");
        assert!(dir.join("out.pgm").exists());
        let back = load_ros_map(&path).expect("loads back");
        assert_eq!(back.grid, grid);
        assert_eq!(back.name, "My \"map\"");
        assert_eq!(back.goal, Some([0.65, -0.45]));
        let back_start = back.start.expect("start kept");
        assert_eq!((back_start.x, back_start.y), (start.x, start.y));
        assert!((back_start.heading_rad - start.heading_rad).abs() < 1e-12);

        let text = std::fs::read_to_string(&path).expect("yaml");
        for line in [
            "image: \"out.pgm\"",
            "negate: 0",
            "occupied_thresh: 0.65",
            "free_thresh: 0.196",
        ] {
            assert!(
                text.lines().any(|l| l == line),
                "missing {line:?} in\n{text}"
            );
        }
        let pgm = std::fs::read(dir.join("out.pgm")).expect("pgm");
        assert!(pgm.starts_with(b"P5\n"));
        assert!(pgm.ends_with(&[254, 254, 254, 254, 0]), "bottom row last");
    }

    #[test]
    fn malformed_yaml_is_refused_naming_file_and_line() {
        let cases: [(&str, &str, Option<usize>, &str); 7] = [
            ("resolution: 0.25", "resolution: fast", Some(2), "number"),
            ("resolution: 0.25", "resolution: -1", Some(2), "positive"),
            (
                "origin: [-1.0, 2.0, 0.0]",
                "origin: [-1.0, 2.0]",
                Some(3),
                "3 numbers",
            ),
            ("negate: 0", "negate: maybe", Some(4), "negate"),
            (
                "free_thresh: 0.196",
                "free_thresh: 0.196\nmode: fuzzy",
                Some(7),
                "mode",
            ),
            ("free_thresh: 0.196\n", "", None, "free_thresh"),
            ("image: room.pgm\n", "", None, "image"),
        ];
        for (from, to, line, word) in cases {
            let text = YAML.replace(from, to);
            let error = parse_ros_yaml(&text, "bad.yaml").unwrap_err();
            assert_eq!(error.file, "bad.yaml");
            assert_eq!(error.line, line, "{error}");
            assert!(error.message.contains(word), "{error}");
        }
    }

    #[test]
    fn missing_or_broken_image_names_the_image() {
        let dir = TempDir::new("ros-missing");
        let path = dir.join("room.yaml");
        std::fs::write(&path, YAML).expect("yaml");
        // The error is about the YAML the user opened, at its `image:` line, and names the
        // image and the cause.
        let error = load_ros_map(&path).unwrap_err();
        assert!(error.file.ends_with("room.yaml"), "{error}");
        assert_eq!(error.line, Some(1), "{error}");
        assert!(error.message.contains("room.pgm"), "{error}");
        assert!(error.message.contains("No such file"), "{error}");
        std::fs::write(dir.join("room.pgm"), b"GIF89a").expect("junk");
        let error = load_ros_map(&path).unwrap_err();
        assert!(error.file.ends_with("room.yaml"), "{error}");
        assert!(error.message.contains("room.pgm"), "{error}");
        assert!(error.message.contains("PGM"), "{error}");
        // A text PGM broken on its line 2: the image's own place is kept in the message.
        std::fs::write(dir.join("room.pgm"), b"P2\n3 x\n255\n").expect("broken");
        let error = load_ros_map(&path).unwrap_err();
        assert!(error.file.ends_with("room.yaml"), "{error}");
        assert!(error.message.contains("room.pgm:2"), "{error}");
    }
}
