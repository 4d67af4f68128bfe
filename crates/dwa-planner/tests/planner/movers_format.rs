//! The `movers` field of RON maps: a round trip, older maps unchanged, and bad mover data
//! refused with the file, line and column.

use dwa_planner::{map_to_ron_string, parse_map_ron, MoverShape, PathMode};

const MAPS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps");

/// A small map whose movers (if any) are `movers`, each entry on its own line from line 7.
fn map_text(movers: &[&str]) -> String {
    let mut text = String::from(
        "(\n    name: \"t\",\n    resolution: 0.5,\n    start: (x: 0.75, y: 0.75),\n    goal: (x: 3.0, y: 3.0),\n",
    );
    if !movers.is_empty() {
        text.push_str("    movers: [\n");
        for mover in movers {
            text.push_str(&format!("        {mover},\n"));
        }
        text.push_str("    ],\n");
    }
    text.push_str("    cells: [\"........\", \"........\", \"........\", \"........\", \"........\", \"........\", \"........\", \"........\"],\n)\n");
    text
}

const GOOD: &str = "(shape: Disc(radius_m: 0.3), path: [(1.0, 2.0), (3.0, 2.0)], speed_mps: 0.5, mode: PingPong, phase_s: 0.25)";

#[test]
fn movers_load_with_their_fields_and_phase_defaults_to_zero() {
    let rect = "(shape: Rect(length_m: 0.6, width_m: 0.4), path: [(1.0, 1.0), (3.0, 1.0), (3.0, 3.0)], speed_mps: 0.4, mode: Loop)";
    let map = parse_map_ron(&map_text(&[GOOD, rect]), "t.ron").expect("valid movers");
    assert_eq!(map.movers.len(), 2);
    assert_eq!(map.movers[0].shape, MoverShape::Disc { radius_m: 0.3 });
    assert_eq!(map.movers[0].path, vec![[1.0, 2.0], [3.0, 2.0]]);
    assert_eq!(map.movers[0].mode, PathMode::PingPong);
    assert_eq!(map.movers[0].phase_s, 0.25);
    assert_eq!(
        map.movers[1].shape,
        MoverShape::Rect {
            length_m: 0.6,
            width_m: 0.4
        }
    );
    assert_eq!(map.movers[1].mode, PathMode::Loop);
    assert_eq!(map.movers[1].phase_s, 0.0);
}

#[test]
fn a_map_with_movers_round_trips_and_one_without_writes_no_movers() {
    for name in ["crossing.ron", "oncoming.ron", "cluttered-movers.ron"] {
        let text = std::fs::read_to_string(format!("{MAPS}/{name}")).expect("shipped map");
        let map = parse_map_ron(&text, name).expect("shipped map parses");
        assert!(!map.movers.is_empty(), "{name} has movers");
        let written = map_to_ron_string(&map);
        assert!(written.contains("movers: ["));
        let again = parse_map_ron(&written, name).expect("written map parses");
        assert_eq!(again, map, "{name}");
        assert_eq!(
            map_to_ron_string(&again),
            written,
            "{name}: writing is stable"
        );
    }
    let plain = parse_map_ron(&map_text(&[]), "t.ron").expect("valid");
    assert!(plain.movers.is_empty());
    assert!(!map_to_ron_string(&plain).contains("movers"));
}

#[test]
fn every_older_shipped_map_loads_without_movers() {
    for name in [
        "map1-dense.ron",
        "map2-complex.ron",
        "map3-random.ron",
        "corridor.ron",
        "empty.ron",
        "slalom.ron",
        "u-trap.ron",
        "maze.ron",
        "office.ron",
        "cluttered-corridor.ron",
    ] {
        let text = std::fs::read_to_string(format!("{MAPS}/{name}")).expect("shipped map");
        let map = parse_map_ron(&text, name).expect("older map parses");
        assert!(map.movers.is_empty(), "{name}");
    }
}

/// The error of `mover` (the only mover, on line 7) as `file:line:column: message`.
fn refusal(mover: &str) -> String {
    match parse_map_ron(&map_text(&[mover]), "bad.ron") {
        Ok(_) => panic!("{mover} was accepted"),
        Err(error) => error.to_string(),
    }
}

/// The 1-based column of `needle` in `mover` as it sits on its line (8 spaces of indent).
fn column_of(mover: &str, needle: &str) -> usize {
    9 + mover.find(needle).expect("needle in mover")
}

#[test]
fn bad_mover_data_is_refused_with_file_line_and_column() {
    let cases = [
        (
            "(shape: Disc(radius_m: 0.3), path: [], speed_mps: 0.5, mode: Loop)",
            "path",
            "at least one waypoint",
        ),
        (
            "(shape: Disc(radius_m: 0.3), path: [(1.0, 1.0), (2.0, 1.0)], speed_mps: -0.5, mode: Loop)",
            "speed_mps",
            "at least 0",
        ),
        (
            "(shape: Disc(radius_m: 0.0), path: [(1.0, 1.0), (2.0, 1.0)], speed_mps: 0.5, mode: Loop)",
            "shape",
            "radius_m must be a positive",
        ),
        (
            "(shape: Rect(length_m: 0.6, width_m: -1.0), path: [(1.0, 1.0)], speed_mps: 0.0, mode: Loop)",
            "shape",
            "width_m must be a positive",
        ),
        (
            "(shape: Disc(radius_m: 0.3), path: [(1.0, 1.0)], speed_mps: 0.5, mode: Loop)",
            "path",
            "needs a path of positive length",
        ),
        (
            "(shape: Disc(radius_m: 0.3), path: [(1.0, 1.0), (2.0, 1.0)], speed_mps: 0.5, mode: Loop, phase_s: inf)",
            "phase_s",
            "phase_s must be finite",
        ),
        (
            "(shape: Disc(radius_m: 0.3), path: [(1.0, 1.0), (1e300, 1.0)], speed_mps: 0.5, mode: Loop)",
            "path",
            "more than 1000000 m from the origin",
        ),
    ];
    for (mover, field, words) in cases {
        let message = refusal(mover);
        let place = format!("bad.ron:7:{}: mover 1: ", column_of(mover, field));
        assert!(
            message.starts_with(&place) && message.contains(words),
            "{mover}: expected {place}…{words}, got {message}"
        );
    }
}

#[test]
fn an_unknown_shape_or_mode_or_field_is_refused_on_its_line() {
    for (mover, needle) in [
        (
            "(shape: Triangle(side_m: 0.3), path: [(1.0, 1.0)], speed_mps: 0.0, mode: Loop)",
            "Triangle",
        ),
        (
            "(shape: Disc(radius_m: 0.3), path: [(1.0, 1.0)], speed_mps: 0.0, mode: Bounce)",
            "Bounce",
        ),
        (
            "(shape: Disc(radius_m: 0.3), path: [(1.0, 1.0)], speed_mps: 0.0, mode: Loop, colour: 3)",
            "colour",
        ),
    ] {
        let message = refusal(mover);
        assert!(
            message.starts_with("bad.ron:7:") && message.contains(needle),
            "{mover}: {message}"
        );
    }
}
