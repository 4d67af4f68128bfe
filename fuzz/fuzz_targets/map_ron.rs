//! Fuzzes the RON map parser (`parse_map_ron`), the one every `.ron` file goes through.
//!
//! Besides "no panic", each input is checked as the regular tests check it: an error names
//! the file on one line (a column only with a line); an accepted map passes `validate_map`
//! and comes back unchanged from `map_to_ron_string`.
#![no_main]

use dwa_planner::{map_to_ron_string, parse_map_ron, validate_map};
use libfuzzer_sys::fuzz_target;

const FILE: &str = "fuzz.ron";

fuzz_target!(|data: &[u8]| {
    // Files that are not UTF-8 are refused by the loader before parsing; the parser also
    // gets their lossy text, so such bytes are not wasted.
    let text = String::from_utf8_lossy(data);
    match parse_map_ron(&text, FILE) {
        Ok(map) => {
            assert!(validate_map(&map, FILE).is_ok(), "accepted but invalid");
            let again = parse_map_ron(&map_to_ron_string(&map), "again.ron")
                .expect("an accepted map round-trips");
            assert_eq!(again.grid, map.grid);
            assert_eq!(again.goal, map.goal);
            assert_eq!(again.name, map.name);
        }
        Err(error) => {
            let shown = error.to_string();
            assert_eq!(error.file, FILE);
            assert!(shown.starts_with(FILE), "{shown}");
            assert!(!shown.contains('\n'), "{shown:?}");
            assert!(!error.message.trim().is_empty());
            assert!(error.column.is_none() || error.line.is_some());
        }
    }
});
