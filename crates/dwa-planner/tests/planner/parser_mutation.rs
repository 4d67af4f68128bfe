//! Mutation test of the map parsers, without nightly: every map in `maps/`, and the
//! same maps as MovingAI text, ROS map_server YAML + PGM and PNG, mutated thousands of times
//! with seeded random byte edits (bit flips, inserted and deleted bytes, tokens from the
//! formats' alphabets, duplicated and deleted lines, truncation). Each input must give `Ok` or
//! `Err`, never a panic; an `Err` must name the file on one line; an `Ok` must be a map that
//! passes validation and survives a save/load round trip.
//!
//! Panics are caught per input (`catch_unwind`) and reported with the seed, the case and the
//! input itself, so a failure can be replayed. The cargo-fuzz targets in `fuzz/` search the
//! same functions with coverage guidance; this test keeps a fixed, fast sample in every
//! `cargo test`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use dwa_planner::formats::movingai::parse_movingai;
use dwa_planner::formats::png::parse_png_map;
use dwa_planner::formats::ros::{parse_ros_yaml, ros_pgm_bytes, ros_yaml_string};
use dwa_planner::formats::{imported_into_map, ImportedMap};
use dwa_planner::random::SplitMix64 as Rng;
use dwa_planner::{load_map, map_to_ron_string, parse_map_ron, validate_map, Map, MapError};

/// Tokens that the parsers treat specially, inserted whole so that mutations reach past the
/// first syntax error: RON punctuation and number forms, MovingAI cells and header words,
/// YAML keys and PGM magic numbers.
const TOKENS: &[&[u8]] = &[
    b"(",
    b")",
    b"[",
    b"]",
    b"{",
    b"}",
    b"\"",
    b",",
    b":",
    b"#",
    b".",
    b"\n",
    b" ",
    b"\t",
    b"\r\n",
    b"//",
    b"/*",
    b"*/",
    b"\\",
    b"\\u{0}",
    b"0",
    b"-1",
    b"1e308",
    b"-1e-320",
    b"NaN",
    b"inf",
    b"-inf",
    b"18446744073709551616",
    b"4097",
    b"0.0",
    b"1.0",
    b"x:",
    b"y:",
    b"name:",
    b"cells:",
    b"start:",
    b"goal:",
    b"resolution:",
    b"origin:",
    b"heading_deg:",
    b"Some(",
    b"@",
    b"T",
    b"W",
    b"G",
    b"S",
    b"O",
    b"type octile",
    b"height",
    b"width",
    b"map",
    b"image:",
    b"negate:",
    b"mode: raw",
    b"- ",
    b"'",
    b"P2",
    b"P5",
    b"65535",
    b"\xff",
    b"\x00",
    b"\xc3\xa9",
    b"\xe2\x82",
    b"\xf0\x9f\x98\x80",
];

/// One to four random edits of `input`.
fn mutate(input: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = out.len();
        match rng.below(10) {
            // Flip one bit.
            0 if len > 0 => {
                let at = rng.below(len);
                out[at] ^= 1 << rng.below(8);
            }
            // Replace a byte by a random one.
            1 if len > 0 => {
                let at = rng.below(len);
                out[at] = rng.below(256) as u8;
            }
            // Insert a token.
            2 | 3 => {
                let at = rng.below(len + 1);
                let token = TOKENS[rng.below(TOKENS.len())];
                out.splice(at..at, token.iter().copied());
            }
            // Delete a run of 1–8 bytes.
            4 if len > 0 => {
                let at = rng.below(len);
                let end = (at + 1 + rng.below(8)).min(len);
                out.drain(at..end);
            }
            // Duplicate a line.
            5 => {
                if let Some((start, end)) = random_line(&out, rng) {
                    let line: Vec<u8> = out[start..end].to_vec();
                    out.splice(end..end, line);
                }
            }
            // Delete a line.
            6 => {
                if let Some((start, end)) = random_line(&out, rng) {
                    out.drain(start..end);
                }
            }
            // Truncate.
            7 => {
                let at = rng.below(len + 1);
                out.truncate(at);
            }
            // Copy a run of bytes to another place (repeats structure: fields, rows).
            8 if len > 1 => {
                let from = rng.below(len);
                let end = (from + 1 + rng.below(32)).min(len);
                let run: Vec<u8> = out[from..end].to_vec();
                let at = rng.below(len + 1);
                out.splice(at..at, run);
            }
            // Replace a digit by another (numbers move, sizes change).
            _ => {
                let digits: Vec<usize> = (0..len).filter(|&i| out[i].is_ascii_digit()).collect();
                if !digits.is_empty() {
                    let at = digits[rng.below(digits.len())];
                    out[at] = b'0' + rng.below(10) as u8;
                }
            }
        }
    }
    out
}

/// The byte range of a random line, its newline included.
fn random_line(bytes: &[u8], rng: &mut Rng) -> Option<(usize, usize)> {
    if bytes.is_empty() {
        return None;
    }
    let at = rng.below(bytes.len());
    let start = bytes[..at]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let end = bytes[at..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |i| at + i + 1);
    Some((start, end))
}

/// What went wrong with one input.
struct Failure {
    case: String,
    problem: String,
    input: Vec<u8>,
}

/// Collects failures and reports them all at the end, with the inputs (escaped, cut).
#[derive(Default)]
struct Report {
    failures: Vec<Failure>,
    inputs: usize,
}

impl Report {
    /// Runs `check` on `input`; a panic or a returned problem is a failure.
    fn check(&mut self, case: String, input: &[u8], check: impl FnOnce() -> Result<(), String>) {
        self.inputs += 1;
        let problem = match catch_unwind(AssertUnwindSafe(check)) {
            Ok(Ok(())) => return,
            Ok(Err(problem)) => problem,
            Err(payload) => {
                let message = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "a panic".to_string());
                format!("PANIC: {message}")
            }
        };
        self.failures.push(Failure {
            case,
            problem,
            input: input.to_vec(),
        });
    }

    fn assert_clean(&self, what: &str, min_inputs: usize) {
        assert!(
            self.inputs >= min_inputs,
            "{what}: only {} inputs were checked",
            self.inputs
        );
        if self.failures.is_empty() {
            return;
        }
        let mut text = format!(
            "{what}: {} of {} mutated inputs failed:\n",
            self.failures.len(),
            self.inputs
        );
        for failure in self.failures.iter().take(5) {
            let shown: String = String::from_utf8_lossy(&failure.input)
                .chars()
                .take(600)
                .collect();
            text.push_str(&format!(
                "--- {}: {}\n{}\n",
                failure.case,
                failure.problem,
                shown.escape_debug()
            ));
        }
        panic!("{text}");
    }
}

/// An error must name `file` first and stay on one line.
fn check_error(error: &MapError, file: &str) -> Result<(), String> {
    let shown = error.to_string();
    if error.file != file || !shown.starts_with(file) {
        return Err(format!("the error does not name {file}: {shown}"));
    }
    if shown.contains('\n') || shown.contains('\r') {
        return Err(format!("the error is not one line: {shown:?}"));
    }
    if error.message.trim().is_empty() {
        return Err("the error says nothing".to_string());
    }
    if error.column.is_some() && error.line.is_none() {
        return Err(format!("a column without a line: {shown}"));
    }
    Ok(())
}

/// An accepted map must be valid and survive a RON save/load round trip.
fn check_map(map: &Map, file: &str) -> Result<(), String> {
    validate_map(map, file).map_err(|e| format!("accepted but invalid: {e}"))?;
    let again = parse_map_ron(&map_to_ron_string(map), "round-trip.ron")
        .map_err(|e| format!("accepted map does not round-trip: {e}"))?;
    if again.grid != map.grid || again.goal != map.goal {
        return Err("accepted map changed in a round trip".to_string());
    }
    Ok(())
}

fn maps_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps")
}

/// The shipped maps: (file name, bytes), sorted by name.
fn shipped_maps() -> Vec<(String, Vec<u8>)> {
    let mut maps: Vec<(String, Vec<u8>)> = std::fs::read_dir(maps_dir())
        .expect("maps/ exists")
        .map(|entry| entry.expect("entry").path())
        .filter(|path| path.extension().and_then(|e| e.to_str()) == Some("ron"))
        .map(|path| {
            let name = path
                .file_name()
                .expect("a file name")
                .to_string_lossy()
                .into_owned();
            (name, std::fs::read(&path).expect("read map"))
        })
        .collect();
    maps.sort();
    assert!(
        maps.len() >= 7,
        "expected the shipped maps, found {}",
        maps.len()
    );
    maps
}

fn loaded_maps() -> Vec<(String, Map)> {
    shipped_maps()
        .into_iter()
        .map(|(name, bytes)| {
            let text = String::from_utf8(bytes).expect("UTF-8 map");
            let map = parse_map_ron(&text, &name).unwrap_or_else(|e| panic!("{e}"));
            (name, map)
        })
        .collect()
}

fn movingai_text(map: &Map) -> String {
    let grid = &map.grid;
    let mut text = format!(
        "type octile\nheight {}\nwidth {}\nmap\n",
        grid.height(),
        grid.width()
    );
    for row in grid.rows_top_first() {
        text.extend(row.iter().map(|&o| if o { '@' } else { '.' }));
        text.push('\n');
    }
    text
}

fn png_bytes(map: &Map) -> Vec<u8> {
    let grid = &map.grid;
    let mut image = image::GrayImage::new(grid.width() as u32, grid.height() as u32);
    for (row, cells) in grid.rows_top_first().into_iter().enumerate() {
        for (col, occupied) in cells.into_iter().enumerate() {
            let grey = if occupied { 0 } else { 255 };
            image.put_pixel(col as u32, row as u32, image::Luma([grey]));
        }
    }
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .expect("encode png");
    bytes
}

/// A map from a non-RON reader's grid, defaults filled in and validated as `load_map` does.
fn import(grid: dwa_planner::Grid, file: &str) -> Result<Map, MapError> {
    imported_into_map(
        ImportedMap {
            name: "mutant".to_string(),
            grid,
            start: None,
            goal: None,
        },
        file,
    )
}

/// A fresh directory under the system temp folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(label: &str) -> Self {
        let path =
            std::env::temp_dir().join(format!("dwa-mutation-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).expect("temp dir");
        Self(path)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const RON_MUTATIONS_PER_MAP: usize = 1500;

#[test]
fn mutated_ron_maps_never_panic_and_errors_name_the_file() {
    let dir = TempDir::new("ron");
    let mut report = Report::default();
    let mut accepted = 0usize;
    for (k, (name, bytes)) in shipped_maps().into_iter().enumerate() {
        let mut rng = Rng(0x5EED_0000 + k as u64);
        for i in 0..RON_MUTATIONS_PER_MAP {
            let input = mutate(&bytes, &mut rng);
            let file = format!("mutant-{i}-{name}");
            let case = format!("{name} mutation {i} (seed {:#x})", 0x5EED_0000 + k as u64);
            match std::str::from_utf8(&input) {
                Ok(text) => report.check(case, &input, || match parse_map_ron(text, &file) {
                    Ok(map) => {
                        accepted += 1;
                        check_map(&map, &file)
                    }
                    Err(error) => check_error(&error, &file),
                }),
                Err(_) => {
                    // Not text: the file loader must say so (every fourth goes through a
                    // real file), and the lossy text must not panic the parser either.
                    let lossy = String::from_utf8_lossy(&input).into_owned();
                    report.check(case.clone(), &input, || {
                        match parse_map_ron(&lossy, &file) {
                            Ok(map) => check_map(&map, &file),
                            Err(error) => check_error(&error, &file),
                        }
                    });
                    if i % 4 == 0 {
                        let path = dir.0.join(&file);
                        std::fs::write(&path, &input).expect("write mutant");
                        let shown_file = path.display().to_string();
                        report.check(format!("{case} as a file"), &input, || {
                            match load_map(&path) {
                                Ok(_) => Err("a non-UTF-8 file was accepted".to_string()),
                                Err(error) => check_error(&error, &shown_file),
                            }
                        });
                        let _ = std::fs::remove_file(&path);
                    }
                }
            }
        }
    }
    report.assert_clean("RON", 7 * RON_MUTATIONS_PER_MAP);
    // The mutations must not all be trivially fatal: some inputs still parse (comments,
    // names, free cells changed), so the checks on accepted maps ran too.
    assert!(accepted > 100, "only {accepted} mutated maps parsed");
}

#[test]
fn mutated_movingai_maps_never_panic_and_errors_name_the_file() {
    let mut report = Report::default();
    let mut accepted = 0usize;
    for (k, (name, map)) in loaded_maps().into_iter().enumerate() {
        let text = movingai_text(&map);
        let file = name.replace(".ron", ".map");
        assert!(
            parse_movingai(&text, &file, 0.5).is_ok(),
            "{file}: the sample parses"
        );
        let mut rng = Rng(0xA1_0000 + k as u64);
        for i in 0..600 {
            let input = mutate(text.as_bytes(), &mut rng);
            let lossy = String::from_utf8_lossy(&input).into_owned();
            let case = format!("{file} mutation {i} (seed {:#x})", 0xA1_0000 + k as u64);
            report.check(case, &input, || match parse_movingai(&lossy, &file, 0.5) {
                Ok(grid) => {
                    accepted += 1;
                    match import(grid, &file) {
                        Ok(map) => check_map(&map, &file),
                        Err(error) => check_error(&error, &file),
                    }
                }
                Err(error) => check_error(&error, &file),
            });
        }
    }
    report.assert_clean("MovingAI", 7 * 600);
    assert!(
        accepted > 20,
        "only {accepted} mutated MovingAI maps parsed"
    );
}

#[test]
fn mutated_ros_yaml_never_panics_and_errors_name_the_file() {
    let dir = TempDir::new("yaml");
    let mut report = Report::default();
    let mut accepted = 0usize;
    for (k, (name, map)) in loaded_maps().into_iter().enumerate() {
        let image = format!("image-{k}.pgm");
        std::fs::write(dir.0.join(&image), ros_pgm_bytes(&map.grid)).expect("write pgm");
        let text = ros_yaml_string(
            &image,
            &map.name,
            &map.grid,
            Some(map.start),
            Some(map.goal),
        );
        let yaml_path = dir.0.join(name.replace(".ron", ".yaml"));
        let file = yaml_path.display().to_string();
        assert!(
            parse_ros_yaml(&text, &file).is_ok(),
            "{file}: the sample parses"
        );
        let seed = 0x905_0000 + k as u64;
        let mut rng = Rng(seed);
        for i in 0..600 {
            let input = mutate(text.as_bytes(), &mut rng);
            let lossy = String::from_utf8_lossy(&input).into_owned();
            let case = format!("{name} as YAML, mutation {i} (seed {seed:#x})");
            report.check(case.clone(), &input, || {
                match parse_ros_yaml(&lossy, &file) {
                    Ok(_) => Ok(()),
                    Err(error) => check_error(&error, &file),
                }
            });
            // Every third mutant goes through the whole loader: image, defaults, validation.
            if i % 3 == 0 {
                std::fs::write(&yaml_path, &input).expect("write mutant");
                report.check(format!("{case} as a file"), &input, || {
                    match load_map(&yaml_path) {
                        Ok(map) => {
                            accepted += 1;
                            check_map(&map, &file)
                        }
                        // An error about the image names the image (beside the YAML).
                        Err(error) if error.file != file => {
                            if Path::new(&error.file).starts_with(&dir.0) {
                                check_error(&error, &error.file.clone())
                            } else {
                                Err(format!(
                                    "the error names neither the YAML nor its image: {error}"
                                ))
                            }
                        }
                        Err(error) => check_error(&error, &file),
                    }
                });
            }
        }
    }
    report.assert_clean("ROS YAML", 7 * 800);
    assert!(accepted > 50, "only {accepted} mutated YAML files loaded");
}

/// PGM images are read only through their YAML (the decoder is internal), so these go
/// through real files: a fixed YAML beside a mutated PGM, loaded with `load_map`.
#[test]
fn mutated_pgm_images_never_panic_and_errors_name_a_file() {
    let dir = TempDir::new("pgm");
    let mut report = Report::default();
    let mut accepted = 0usize;
    let maps = loaded_maps();
    for (k, (name, map)) in maps.iter().take(3).enumerate() {
        let yaml_path = dir.0.join(name.replace(".ron", ".yaml"));
        let pgm_name = name.replace(".ron", ".pgm");
        let pgm_path = dir.0.join(&pgm_name);
        let yaml = ros_yaml_string(
            &pgm_name,
            &map.name,
            &map.grid,
            Some(map.start),
            Some(map.goal),
        );
        std::fs::write(&yaml_path, yaml).expect("write yaml");
        let p5 = ros_pgm_bytes(&map.grid);
        // The same image as ASCII P2, so the text decoder is mutated too.
        let mut p2 = format!(
            "P2\n# {name}\n{} {}\n255\n",
            map.grid.width(),
            map.grid.height()
        );
        for row in map.grid.rows_top_first() {
            let values: Vec<&str> = row.iter().map(|&o| if o { "0" } else { "254" }).collect();
            p2.push_str(&values.join(" "));
            p2.push('\n');
        }
        let yaml_file = yaml_path.display().to_string();
        let pgm_file = pgm_path.display().to_string();
        for (kind, sample) in [("P5", p5), ("P2", p2.into_bytes())] {
            std::fs::write(&pgm_path, &sample).expect("write pgm");
            assert!(
                load_map(&yaml_path).is_ok(),
                "{name} {kind}: the sample loads"
            );
            let mut rng = Rng(0x96_0000 + k as u64);
            for i in 0..150 {
                let input = mutate(&sample, &mut rng);
                std::fs::write(&pgm_path, &input).expect("write mutant");
                let case = format!("{pgm_name} {kind} mutation {i} (seed {:#x})", 0x96_0000 + k);
                report.check(case, &input, || match load_map(&yaml_path) {
                    Ok(map) => {
                        accepted += 1;
                        check_map(&map, &yaml_file)
                    }
                    Err(error) if error.file == pgm_file => check_error(&error, &pgm_file),
                    Err(error) => check_error(&error, &yaml_file),
                });
            }
        }
    }
    report.assert_clean("PGM", 3 * 2 * 150);
    assert!(accepted > 20, "only {accepted} mutated PGM images loaded");
}

#[test]
fn mutated_png_images_never_panic_and_errors_name_the_file() {
    let mut report = Report::default();
    let mut accepted = 0usize;
    for (k, (name, map)) in loaded_maps().into_iter().enumerate() {
        let bytes = png_bytes(&map);
        let file = name.replace(".ron", ".png");
        assert!(
            parse_png_map(&bytes, &file, 0.5).is_ok(),
            "{file}: the sample decodes"
        );
        let mut rng = Rng(0x9E6_0000 + k as u64);
        for i in 0..300 {
            let input = mutate(&bytes, &mut rng);
            let case = format!("{file} mutation {i} (seed {:#x})", 0x9E6_0000 + k as u64);
            report.check(case, &input, || match parse_png_map(&input, &file, 0.5) {
                Ok(grid) => {
                    accepted += 1;
                    match import(grid, &file) {
                        Ok(map) => check_map(&map, &file),
                        Err(error) => check_error(&error, &file),
                    }
                }
                Err(error) => check_error(&error, &file),
            });
        }
    }
    report.assert_clean("PNG", 7 * 300);
    // PNG chunks carry CRCs, so most mutants are refused; a few (truncations after IEND,
    // edits of ancillary bytes) still decode.
    assert!(accepted > 5, "only {accepted} mutated PNG images decoded");
}

/// The mutator itself: the same seed gives the same mutants, and it does produce each kind
/// of change (so the test above is not quietly feeding unchanged maps).
#[test]
fn the_mutator_is_deterministic_and_changes_its_input() {
    let (_, bytes) = &shipped_maps()[0];
    let a: Vec<Vec<u8>> = {
        let mut rng = Rng(7);
        (0..200).map(|_| mutate(bytes, &mut rng)).collect()
    };
    let b: Vec<Vec<u8>> = {
        let mut rng = Rng(7);
        (0..200).map(|_| mutate(bytes, &mut rng)).collect()
    };
    assert_eq!(a, b);
    let changed = a.iter().filter(|m| *m != bytes).count();
    assert!(changed > 180, "only {changed} of 200 mutants differ");
    assert!(a.iter().any(|m| m.len() < bytes.len() / 2), "truncation");
    assert!(a.iter().any(|m| m.len() > bytes.len()), "insertion");
    assert!(
        a.iter().any(|m| std::str::from_utf8(m).is_err()),
        "non-UTF-8 bytes"
    );
}

/// The harness itself: a panicking check and an error that names another file are both
/// reported, with the input, and fail `assert_clean`.
#[test]
fn the_report_catches_panics_and_errors_that_do_not_name_the_file() {
    let mut report = Report::default();
    report.check("fine".to_string(), b"ok", || Ok(()));
    report.check("panics".to_string(), b"boom", || panic!("deliberate"));
    let wrong = parse_map_ron("", "other.ron").expect_err("empty");
    report.check("wrong file".to_string(), b"", || {
        check_error(&wrong, "mine.ron")
    });
    assert_eq!(report.inputs, 3);
    assert_eq!(report.failures.len(), 2);
    assert!(report.failures[0].problem.contains("PANIC: deliberate"));
    assert_eq!(report.failures[0].input, b"boom");
    assert!(report.failures[1]
        .problem
        .contains("does not name mine.ron"));
    let outcome = catch_unwind(AssertUnwindSafe(|| report.assert_clean("harness", 1)));
    assert!(outcome.is_err(), "failures must fail the test");
}
