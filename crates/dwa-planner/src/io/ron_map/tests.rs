//! Tests of the RON format and of map validation through it.

use super::*;
use crate::map::MAX_MAP_SIDE_CELLS;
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
