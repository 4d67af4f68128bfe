//! Fuzzes the readers of the other map formats (SPEC section 7): MovingAI `.map` text, ROS
//! map_server YAML text, PNG bytes and (through a file, as the decoder is internal) PGM
//! images named by a YAML. The first byte picks the reader, the rest is the input.
//!
//! Besides "no panic": errors name the file on one line; a grid that is read becomes a map
//! the way `load_map` makes one (default start and goal, validation) without panicking.
#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use dwa_planner::formats::movingai::parse_movingai;
use dwa_planner::formats::png::parse_png_map;
use dwa_planner::formats::ros::parse_ros_yaml;
use dwa_planner::formats::{imported_into_map, ImportedMap};
use dwa_planner::{load_map, Grid, MapError};
use libfuzzer_sys::fuzz_target;

fn check_error(error: &MapError, file: &str) {
    let shown = error.to_string();
    assert_eq!(error.file, file, "{shown}");
    assert!(!shown.contains('\n'), "{shown:?}");
    assert!(!error.message.trim().is_empty());
    assert!(error.column.is_none() || error.line.is_some());
}

/// Turns a read grid into a map as `load_map` does; either outcome is fine, a panic is not.
fn import(grid: Grid, file: &str) {
    let imported = ImportedMap {
        name: "fuzz".to_string(),
        grid,
        start: None,
        goal: None,
    };
    match imported_into_map(imported, file) {
        Ok(map) => assert!(dwa_planner::validate_map(&map, file).is_ok()),
        Err(error) => check_error(&error, file),
    }
}

/// A private folder with a fixed YAML that names `image.pgm` beside it.
fn pgm_dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = if std::path::Path::new("/dev/shm").is_dir() {
            PathBuf::from("/dev/shm")
        } else {
            std::env::temp_dir()
        };
        let dir = base.join(format!("dwa-fuzz-pgm-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("fuzz temp dir");
        std::fs::write(
            dir.join("map.yaml"),
            "image: image.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n\
             occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        )
        .expect("fuzz yaml");
        dir
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, input)) = data.split_first() else {
        return;
    };
    match which % 4 {
        0 => {
            let file = "fuzz.map";
            let text = String::from_utf8_lossy(input);
            match parse_movingai(&text, file, 0.5) {
                Ok(grid) => import(grid, file),
                Err(error) => check_error(&error, file),
            }
        }
        1 => {
            let file = "fuzz.yaml";
            let text = String::from_utf8_lossy(input);
            match parse_ros_yaml(&text, file) {
                Ok(yaml) => {
                    // Whatever the YAML says, the map-making rule must not panic.
                    for mean in [0.0, 127.5, 254.0, 255.0] {
                        let _ = dwa_planner::formats::ros::ros_pixel_is_obstacle(&yaml, mean);
                    }
                }
                Err(error) => check_error(&error, file),
            }
        }
        2 => {
            let file = "fuzz.png";
            match parse_png_map(input, file, 0.5) {
                Ok(grid) => import(grid, file),
                Err(error) => check_error(&error, file),
            }
        }
        _ => {
            let dir = pgm_dir();
            let image = dir.join("image.pgm");
            std::fs::write(&image, input).expect("write fuzz pgm");
            let yaml = dir.join("map.yaml");
            match load_map(&yaml) {
                Ok(map) => assert!(dwa_planner::validate_map(&map, "map.yaml").is_ok()),
                Err(error) => {
                    let image_file = image.display().to_string();
                    let yaml_file = yaml.display().to_string();
                    if error.file == image_file {
                        check_error(&error, &image_file);
                    } else {
                        check_error(&error, &yaml_file);
                    }
                }
            }
        }
    }
});
