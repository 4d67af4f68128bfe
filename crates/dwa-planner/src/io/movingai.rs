//! MovingAI benchmark grids (`.map`, <https://movingai.com/benchmarks/formats.html>):
//!
//! ```text
//! type octile
//! height 4
//! width 6
//! map
//! ......
//! ..@@..
//! ..TT..
//! ......
//! ```
//!
//! The header lines may come in any order before `map`; the first row is the top of the map.
//! `.`, `G` (ground) and `S` (swamp) are free; `@`, `O` (out of bounds), `T` (trees) and
//! `W` (water) are obstacles; any other character is refused with its line and column.
//! The files carry no unit: one cell is `resolution_m` metres
//! ([`DEFAULT_MOVINGAI_RESOLUTION_M`] unless the caller names one), the origin is (0, 0),
//! and there is no start or goal.

use std::path::Path;

use super::{
    check_resolution, check_size, file_error, line_error, place_error, read_bytes, stem_name,
    FormatError, ImportedMap, DEFAULT_MOVINGAI_RESOLUTION_M,
};
use crate::grid::Grid;

/// Reads a MovingAI `.map` file.
pub fn load_movingai_map(
    path: &Path,
    resolution_m: Option<f64>,
) -> Result<ImportedMap, FormatError> {
    let file = path.display().to_string();
    let bytes = read_bytes(path)?;
    let text = String::from_utf8(bytes)
        .map_err(|_| file_error(&file, "a MovingAI map must be text (ASCII)"))?;
    let grid = parse_movingai(
        &text,
        &file,
        resolution_m.unwrap_or(DEFAULT_MOVINGAI_RESOLUTION_M),
    )?;
    Ok(ImportedMap {
        name: stem_name(path),
        grid,
        start: None,
        goal: None,
    })
}

/// Parses MovingAI map text into a grid of `resolution_m` metres per cell, origin (0, 0).
pub fn parse_movingai(text: &str, file: &str, resolution_m: f64) -> Result<Grid, FormatError> {
    check_resolution(resolution_m, file)?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')));

    let mut height: Option<usize> = None;
    let mut width: Option<usize> = None;
    let mut typed = false;
    let mut map_line = None;
    for (line, content) in lines.by_ref() {
        let mut words = content.split_whitespace();
        let Some(key) = words.next() else {
            continue;
        };
        let value = words.next();
        if words.next().is_some() {
            return Err(line_error(
                file,
                line,
                format!("expected one `key value` header line, found {content:?}"),
            ));
        }
        match (key, value) {
            ("map", None) => {
                map_line = Some(line);
                break;
            }
            ("type", Some("octile")) => typed = true,
            ("type", Some(other)) => {
                return Err(line_error(
                    file,
                    line,
                    format!("only `type octile` maps are read, not `type {other}`"),
                ))
            }
            ("height" | "width", Some(number)) => {
                let n = number.parse::<usize>().map_err(|_| {
                    line_error(
                        file,
                        line,
                        format!("`{key}` must be a whole number, not {number:?}"),
                    )
                })?;
                let slot = if key == "height" { &mut height } else { &mut width };
                if slot.replace(n).is_some() {
                    return Err(line_error(file, line, format!("`{key}` is given twice")));
                }
            }
            _ => {
                return Err(line_error(
                    file,
                    line,
                    format!(
                        "expected a MovingAI header line (`type octile`, `height H`, `width W`, `map`), found {content:?}"
                    ),
                ))
            }
        }
    }
    let missing = |what: &str| {
        file_error(
            file,
            format!("the MovingAI header has no {what} before `map`"),
        )
    };
    let map_line = map_line.ok_or_else(|| missing("`map` line (end of the header)"))?;
    if !typed {
        return Err(missing("`type octile` line"));
    }
    let height = height.ok_or_else(|| missing("`height`"))?;
    let width = width.ok_or_else(|| missing("`width`"))?;
    check_size(width, height, file)?;

    let mut rows: Vec<Vec<bool>> = Vec::with_capacity(height);
    let mut last_line = map_line;
    for (line, content) in lines {
        last_line = line;
        if rows.len() == height {
            if content.trim().is_empty() {
                continue;
            }
            return Err(line_error(
                file,
                line,
                format!("more rows than the header's height {height}"),
            ));
        }
        let mut row = Vec::with_capacity(width);
        for (index, c) in content.chars().enumerate() {
            let occupied = match c {
                '.' | 'G' | 'S' => false,
                '@' | 'O' | 'T' | 'W' => true,
                other => {
                    return Err(place_error(
                        file,
                        line,
                        index + 1,
                        format!(
                            "{other:?} is not a MovingAI cell (free: . G S; obstacle: @ O T W)"
                        ),
                    ))
                }
            };
            row.push(occupied);
        }
        if row.len() != width {
            return Err(line_error(
                file,
                line,
                format!("row has {} cells, the header's width is {width}", row.len()),
            ));
        }
        rows.push(row);
    }
    if rows.len() < height {
        return Err(line_error(
            file,
            last_line,
            format!(
                "the file ends after {} rows, the header's height is {height}",
                rows.len()
            ),
        ));
    }
    Grid::from_rows_top_first(&rows, resolution_m, [0.0, 0.0])
        .ok_or_else(|| file_error(file, "rows of unequal length"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::test_dir::TempDir;

    const MAP: &str = "type octile\nheight 3\nwidth 4\nmap\n.G@.\nS..T\nOW..\n";

    #[test]
    fn movingai_map_loads_with_the_first_row_on_top() {
        let dir = TempDir::new("movingai");
        let path = dir.join("arena.map");
        std::fs::write(&path, MAP.replace('\n', "\r\n")).expect("write");
        let map = load_movingai_map(&path, None).expect("loads");
        assert_eq!(map.name, "arena");
        let grid = &map.grid;
        assert_eq!((grid.width(), grid.height()), (4, 3));
        assert_eq!(grid.resolution_m(), DEFAULT_MOVINGAI_RESOLUTION_M);
        let expected_top_first = ["..#.", "...#", "##.."];
        for (row_from_top, expected) in expected_top_first.iter().enumerate() {
            let iy = 2 - row_from_top;
            for (ix, c) in expected.chars().enumerate() {
                assert_eq!(grid.is_obstacle(ix, iy), c == '#', "cell ({ix}, {iy})");
            }
        }
        let coarse = load_movingai_map(&path, Some(2.0)).expect("loads");
        assert_eq!(coarse.grid.max_corner_m(), [8.0, 6.0]);
    }

    #[test]
    fn header_order_is_free_and_trailing_blank_lines_are_fine() {
        let text = "width 4\ntype octile\nheight 3\nmap\n.G@.\nS..T\nOW..\n\n";
        let grid = parse_movingai(text, "m.map", 1.0).expect("parses");
        assert_eq!(grid, parse_movingai(MAP, "m.map", 1.0).expect("parses"));
    }

    #[test]
    fn malformed_maps_name_file_line_and_column() {
        let check = |text: &str, line: Option<usize>, column: Option<usize>, word: &str| {
            let error = parse_movingai(text, "bad.map", 1.0).unwrap_err();
            assert_eq!(error.file, "bad.map");
            assert_eq!((error.line, error.column), (line, column), "{error}");
            assert!(error.message.contains(word), "{error}");
        };
        check(&MAP.replace("S..T", "S.xT"), Some(6), Some(3), "'x'");
        check(&MAP.replace("S..T", "S..TT"), Some(6), None, "width is 4");
        check(
            &MAP.replace("OW..\n", ""),
            Some(6),
            None,
            "ends after 2 rows",
        );
        check(&format!("{MAP}....\n"), Some(8), None, "more rows");
        check(
            &MAP.replace("height 3", "height three"),
            Some(2),
            None,
            "whole number",
        );
        check(&MAP.replace("octile", "hex"), Some(1), None, "octile");
        check(&MAP.replace("width 4\n", ""), None, None, "width");
        check(&MAP.replace("map\n", ""), Some(4), None, "header line");
        check(&MAP.replace("height 3", "height 5000"), None, None, "4096");
        assert!(parse_movingai(MAP, "m.map", 0.0).is_err());
    }
}
