//! The map formats through the public map API: `load_map` / `save_map` dispatch by
//! extension, RON → ROS → RON round trips, and defaults for files without a start and goal.

use std::path::PathBuf;

use dwa_planner::formats::{load_map_with, ImportOptions, DEFAULT_MOVINGAI_RESOLUTION_M};
use dwa_planner::{builtin_map1, load_map, naive, save_map};

/// A fresh temp folder for one test, removed at the end.
struct Dir(PathBuf);

impl Dir {
    fn new(label: &str) -> Self {
        let path =
            std::env::temp_dir().join(format!("dwa-formats-it-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).expect("temp dir");
        Self(path)
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn ron_to_ros_to_ron_round_trips_the_map() {
    let dir = Dir::new("round-trip");
    let original = builtin_map1();
    let yaml = dir.0.join("map1.yaml");
    save_map(&yaml, &original).expect("save ROS");
    assert!(
        dir.0.join("map1.pgm").is_file(),
        "the image is written beside the YAML"
    );

    let from_ros = load_map(&yaml).expect("load ROS");
    assert_eq!(from_ros.grid, original.grid);
    assert_eq!(from_ros.name, original.name);
    assert_eq!(from_ros.goal, original.goal);
    assert_eq!(
        (from_ros.start.x, from_ros.start.y),
        (original.start.x, original.start.y)
    );
    assert!((from_ros.start.heading_rad - original.start.heading_rad).abs() < 1e-12);

    let ron = dir.0.join("again.ron");
    save_map(&ron, &from_ros).expect("save RON");
    let back = load_map(&ron).expect("load RON");
    assert_eq!(back.grid, original.grid);
    assert_eq!(back.goal, original.goal);
    assert_eq!(
        (back.start.x, back.start.y),
        (original.start.x, original.start.y)
    );
}

#[test]
fn movingai_and_png_open_with_valid_default_endpoints() {
    let dir = Dir::new("defaults");
    let text = "type octile\nheight 6\nwidth 8\nmap\n........\n........\n..@@@...\n........\n........\n........\n";
    let path = dir.0.join("room.map");
    std::fs::write(&path, text).expect("write");
    let map = load_map(&path).expect("loads");
    assert_eq!(map.grid.resolution_m(), DEFAULT_MOVINGAI_RESOLUTION_M);
    assert_eq!(map.grid.obstacle_count(), 3);
    for point in [[map.start.x, map.start.y], map.goal] {
        let clearance = naive::naive_obstacle_distance_m(&map.grid, point[0], point[1]);
        assert!(clearance >= 0.5, "{point:?} has {clearance} m of room");
    }
    assert!(map.start.x < map.goal[0] && map.start.y < map.goal[1]);

    let png = dir.0.join("floor.png");
    let mut image = image::GrayImage::from_pixel(40, 30, image::Luma([255]));
    for x in 10..30 {
        image.put_pixel(x, 15, image::Luma([0]));
    }
    image.save(&png).expect("png");
    let map = load_map_with(
        &png,
        &ImportOptions {
            resolution_m: Some(0.1),
        },
    )
    .expect("loads");
    assert_eq!(map.grid.max_corner_m(), [4.0, 3.0]);
    assert_eq!(map.grid.obstacle_count(), 20);
    // The dark row is image row 15 of 30, grid row 14.
    assert!((10..30).all(|ix| map.grid.is_obstacle(ix, 14)));
}

#[test]
fn unwritable_formats_and_bad_files_are_refused_with_the_file_named() {
    let dir = Dir::new("refused");
    let map = builtin_map1();
    for name in ["out.map", "out.png"] {
        let path = dir.0.join(name);
        let error = save_map(&path, &map).expect_err("not written");
        assert!(error.message.contains("cannot write"), "{error}");
        assert!(!path.exists());
    }
    let bad = dir.0.join("bad.yaml");
    std::fs::write(&bad, "image: none.pgm\nresolution: 0.1\norigin: [0, 0]\n").expect("write");
    let error = load_map(&bad).expect_err("bad origin");
    assert_eq!(error.file, bad.display().to_string());
    assert_eq!(error.line, Some(3));
}
