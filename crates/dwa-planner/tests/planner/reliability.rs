//! Reliability at the planner level: every way a map file can be wrong gives one
//! error naming the file (and line and column where there is one); bad parameters are refused
//! by name; saving is atomic under a read-only directory, a full disk and a crash; and the
//! planner ends every run on odd maps and odd (valid) parameters with an outcome, never a
//! panic or a NaN.
//!
//! Files are written to a fresh temporary directory per test, so the tests run in parallel.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use dwa_planner::formats::{load_map_with, ImportOptions};
use dwa_planner::{
    load_map, map_to_ron_string, parse_map_ron, save_map, CellRect, FuzzySystem, Grid, Map,
    MapError, Metrics, Outcome, Params, Pose, Run,
};

// ---------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------

/// A fresh directory under the system temp folder, removed (made writable first) on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(label: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!("dwa-rel-{label}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).expect("temp dir");
        Self(path)
    }

    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// The names in the directory, sorted.
    fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .expect("list temp dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        make_writable(&self.0);
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Undoes what `make_read_only` did (both steps are harmless when not needed).
fn make_writable(dir: &Path) {
    let _ = Command::new("chattr").arg("-i").arg(dir).output();
    let _ = std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o755));
}

/// Whether a new file can be created in `dir` (a probe that leaves nothing behind).
fn can_create_in(dir: &Path) -> bool {
    let probe = dir.join(".probe");
    match std::fs::File::create(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            true
        }
        Err(_) => false,
    }
}

/// Makes `dir` refuse new files: mode 0555, and where that is not enough (root ignores
/// permission bits) the immutable attribute. Fails the test if neither works, so that the
/// read-only case is never silently skipped.
fn make_read_only(dir: &Path) {
    std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o555)).expect("chmod");
    if can_create_in(dir) {
        let status = Command::new("chattr").arg("+i").arg(dir).status();
        assert!(
            matches!(status, Ok(s) if s.success()) && !can_create_in(dir),
            "cannot make {} read-only on this machine (running as root without chattr?)",
            dir.display()
        );
    }
}

/// The paper's improved planner with a short run (keeps debug tests fast).
fn improved(max_steps: usize) -> Params {
    Params {
        max_steps,
        ..Params::paper_improved()
    }
}

fn original(max_steps: usize) -> Params {
    Params {
        max_steps,
        ..Params::paper_original(0.8, 0.3)
    }
}

/// A map from rows (top first, '#' obstacle).
fn grid_from(rows: &[&str], resolution_m: f64) -> Grid {
    let rows: Vec<Vec<bool>> = rows
        .iter()
        .map(|r| r.chars().map(|c| c == '#').collect())
        .collect();
    Grid::from_rows_top_first(&rows, resolution_m, [0.0, 0.0]).expect("equal rows")
}

/// The outcome of a run and what was checked on the way.
struct Checked {
    outcome: Outcome,
    metrics: Metrics,
}

/// Drives `run` to its end with candidate capture on, checking every cycle: no NaN anywhere,
/// the chosen command inside the cycle's window, an admissible non-colliding choice while
/// any is admissible, and an end within `max_steps` cycles. Panics (with `label`) otherwise.
fn drive(label: &str, mut run: Run) -> Checked {
    run.set_capture_candidates(true);
    let max_steps = run.params().max_steps;
    let mut cycles = 0usize;
    let outcome = loop {
        if let Some(outcome) = run.step() {
            break outcome;
        }
        cycles += 1;
        assert!(cycles <= max_steps, "{label}: no outcome after max_steps");
        let record = run.trace().last().expect("a cycle was recorded");
        let numbers = [
            record.time_s,
            record.pose.x,
            record.pose.y,
            record.pose.heading_rad,
            record.twist.v_mps,
            record.twist.omega_radps,
            record.d_o_m,
            record.d_g_m,
            record.weights.alpha,
            record.weights.beta,
            record.weights.gamma,
            record.weights.theta,
            record.window.v_lo,
            record.window.v_hi,
            record.window.omega_lo,
            record.window.omega_hi,
        ];
        assert!(
            numbers.iter().all(|x| x.is_finite()),
            "{label}: cycle {cycles}: a non-finite number in {numbers:?}"
        );
        assert!(!record.clearance_m.is_nan(), "{label}: clearance NaN");
        assert!(
            record.rule_strengths.iter().all(|s| s.is_finite()),
            "{label}: rule strength not finite"
        );
        assert!(
            record.window.contains(record.twist),
            "{label}: cycle {cycles}: chosen {:?} outside its window {:?}",
            record.twist,
            record.window
        );
        let candidates = record.candidates.as_ref().expect("captured");
        assert_eq!(candidates.len(), record.candidate_count, "{label}");
        for c in candidates {
            assert!(!c.clearance_m.is_nan(), "{label}: candidate clearance NaN");
            assert!(!c.score.is_nan(), "{label}: candidate score NaN");
            assert!(
                [c.head, c.dist, c.vel, c.goal].iter().all(|t| !t.is_nan()),
                "{label}: candidate term NaN: {c:?}"
            );
        }
        match record.chosen_index {
            Some(i) => {
                let chosen = &candidates[i];
                assert!(chosen.admissible && !chosen.colliding, "{label}");
            }
            None => {
                assert!(
                    record.braked && record.admissible_count == 0,
                    "{label}: no choice although admissible candidates exist"
                );
            }
        }
    };
    let metrics = run.metrics();
    assert_eq!(metrics.outcome, Some(outcome), "{label}");
    let values = [
        metrics.time_s,
        metrics.path_length_m,
        metrics.mean_speed_mps,
        metrics.mean_abs_dv,
        metrics.accel_sign_changes_per_100,
        metrics.total_turn_rad,
    ];
    assert!(
        values.iter().all(|x| x.is_finite()),
        "{label}: metrics {metrics:?}"
    );
    assert!(!metrics.min_clearance_m.is_nan(), "{label}: {metrics:?}");
    assert!(
        run.trail()
            .iter()
            .all(|p| p.x.is_finite() && p.y.is_finite() && p.heading_rad.is_finite()),
        "{label}: trail not finite"
    );
    Checked { outcome, metrics }
}

fn run_on(grid: Grid, start: Pose, goal: [f64; 2], params: Params) -> Run {
    Run::from_parts(grid, start, goal, params, FuzzySystem::paper()).expect("valid parameters")
}

// ---------------------------------------------------------------------------------------
// Every way a map file can be wrong
// ---------------------------------------------------------------------------------------

/// A valid map in the native RON layout (line numbers below refer to it).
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

/// Where an error must point.
#[derive(Clone, Copy, Debug)]
enum At {
    /// No place in the file (a missing, empty or binary file).
    Nowhere,
    /// This line, any column (or none).
    Line(usize),
    /// This line and some column.
    LineAndColumn(usize),
    /// This line and exactly this column.
    Exactly(usize, usize),
}

/// Checks one refusal: the file is named (first, in the Display form), the message is one
/// line, mentions `says`, and the place is as expected.
fn check_refusal(case: &str, path: &Path, error: &MapError, at: At, says: &str) {
    let file = path.display().to_string();
    let shown = error.to_string();
    assert_eq!(error.file, file, "{case}: {shown}");
    assert!(shown.starts_with(&file), "{case}: {shown}");
    assert!(
        !shown.contains('\n'),
        "{case}: more than one line: {shown:?}"
    );
    assert!(!error.message.is_empty(), "{case}");
    assert!(
        error.message.to_lowercase().contains(&says.to_lowercase()),
        "{case}: message should say {says:?}: {shown}"
    );
    match at {
        At::Nowhere => assert_eq!(error.line, None, "{case}: {shown}"),
        At::Line(line) => assert_eq!(error.line, Some(line), "{case}: {shown}"),
        At::LineAndColumn(line) => {
            assert_eq!(error.line, Some(line), "{case}: {shown}");
            assert!(error.column.is_some(), "{case}: no column: {shown}");
            assert!(
                shown.starts_with(&format!("{file}:{line}:{}: ", error.column.unwrap_or(0))),
                "{case}: {shown}"
            );
        }
        At::Exactly(line, column) => {
            assert_eq!(
                (error.line, error.column),
                (Some(line), Some(column)),
                "{case}: {shown}"
            );
            assert!(
                shown.starts_with(&format!("{file}:{line}:{column}: ")),
                "{case}: {shown}"
            );
        }
    }
}

/// The RON cases: (case, file contents, where, what the message says).
fn ron_cases() -> Vec<(&'static str, Vec<u8>, At, &'static str)> {
    let s = |from: &str, to: &str| {
        let text = SMALL.replacen(from, to, 1);
        assert_ne!(text, SMALL, "the case must change the file: {from}");
        text.into_bytes()
    };
    let wide = format!(
        "(resolution: 1.0, start: (x: 0.5, y: 0.5), goal: (x: 1.5, y: 0.5),\n cells: [\"{}\"])",
        ".".repeat(4097)
    );
    let tall = format!(
        "(resolution: 1.0, start: (x: 0.5, y: 0.5), goal: (x: 0.5, y: 1.5),\n cells: [{}])",
        "\".\",".repeat(4097)
    );
    vec![
        (
            "syntax: missing comma",
            s("(x: 1.75, y: 1.25)", "(x: 1.75 y: 1.25)"),
            At::LineAndColumn(6),
            "",
        ),
        (
            "syntax: unclosed string",
            s("\".#..\",", "\".#..,"),
            // The string runs on to the next quote, on line 10, where the parser stops.
            At::LineAndColumn(10),
            "",
        ),
        (
            "syntax: truncated file",
            SMALL.as_bytes()[..SMALL.find("cells").expect("cells") + 12].to_vec(),
            // ron points after the last token it read, the `[` of line 7.
            At::LineAndColumn(7),
            "",
        ),
        (
            "syntax: a word where a number belongs",
            s("resolution: 0.5", "resolution: fine"),
            At::LineAndColumn(3),
            "",
        ),
        (
            "ragged rows",
            s("\".#..\"", "\".#.\""),
            At::Line(9),
            "same length",
        ),
        (
            "start outside the map",
            s("x: 0.75, y: 0.25", "x: 2.5, y: 0.25"),
            At::Line(5),
            "outside",
        ),
        (
            "start below the map",
            s("x: 0.75, y: 0.25", "x: 0.75, y: -3.0"),
            At::Line(5),
            "outside",
        ),
        (
            "goal outside the map",
            s("x: 1.75, y: 1.25", "x: 1.75, y: 9.0"),
            At::Line(6),
            "goal",
        ),
        (
            "start inside an obstacle",
            s("x: 0.75, y: 0.25", "x: 0.75, y: 0.75"),
            At::Line(5),
            "inside an obstacle",
        ),
        (
            "start NaN",
            s("x: 0.75, y: 0.25", "x: NaN, y: 0.25"),
            At::Line(5),
            "finite",
        ),
        (
            "unknown cell character",
            s("\".#..\"", "\".#x.\""),
            At::Exactly(9, 12),
            "'x'",
        ),
        (
            "unknown field",
            s("origin:", "orign:"),
            At::LineAndColumn(4),
            "orign",
        ),
        (
            "missing field",
            s("    goal: (x: 1.75, y: 1.25),\n", ""),
            At::LineAndColumn(11),
            "goal",
        ),
        ("empty file", Vec::new(), At::Nowhere, "empty"),
        ("blank file", b"\n  \n\t\n".to_vec(), At::Nowhere, "empty"),
        (
            "binary file (not UTF-8)",
            b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe".to_vec(),
            At::Line(1),
            "binary",
        ),
        (
            "binary file (NUL bytes)",
            b"(\n  name: \"x\0\0\0\"".to_vec(),
            At::Exactly(2, 11),
            "binary",
        ),
        ("too wide", wide.into_bytes(), At::Line(2), "4097 x 1"),
        ("too tall", tall.into_bytes(), At::Line(2), "1 x 4097"),
        (
            "no cells",
            s(
                "cells: [\n        \"...#\",\n        \".#..\",\n        \"....\",\n    ]",
                "cells: []",
            ),
            At::Line(7),
            "no cells",
        ),
        (
            "resolution zero",
            s("resolution: 0.5", "resolution: 0.0"),
            At::Line(3),
            "resolution",
        ),
        (
            "resolution negative",
            s("resolution: 0.5", "resolution: -0.5"),
            At::Line(3),
            "resolution",
        ),
        (
            "resolution NaN",
            s("resolution: 0.5", "resolution: NaN"),
            At::Line(3),
            "resolution",
        ),
        (
            "resolution infinite",
            s("resolution: 0.5", "resolution: inf"),
            At::Line(3),
            "resolution",
        ),
        (
            "origin infinite",
            s("origin: (0.0, 0.0)", "origin: (-inf, 0.0)"),
            At::Line(4),
            "origin",
        ),
    ]
}

#[test]
fn every_bad_ron_map_gives_one_error_naming_the_file_and_place() {
    let dir = TempDir::new("ron-cases");
    for (k, (case, bytes, at, says)) in ron_cases().into_iter().enumerate() {
        let path = dir.join(&format!("case {k}.ron"));
        std::fs::write(&path, &bytes).expect("write case");
        let error = match load_map(&path) {
            Ok(_) => panic!("{case}: loaded although it is wrong"),
            Err(error) => error,
        };
        check_refusal(case, &path, &error, at, says);
        // The text parser agrees with the file loader where the bytes are text.
        if let Ok(text) = std::str::from_utf8(&bytes) {
            let again = parse_map_ron(text, &path.display().to_string())
                .expect_err("parse_map_ron refuses it too");
            assert_eq!(again, error, "{case}");
        }
    }
}

#[test]
fn missing_files_directories_and_unknown_extensions_name_the_file() {
    let dir = TempDir::new("files");
    let missing = dir.join("no such map.ron");
    let error = load_map(&missing).expect_err("missing");
    check_refusal("missing .ron", &missing, &error, At::Nowhere, "not found");
    for name in ["gone.yaml", "gone.map", "gone.png"] {
        let path = dir.join(name);
        let error = load_map(&path).expect_err(name);
        check_refusal(name, &path, &error, At::Nowhere, "");
    }
    let folder = dir.join("folder.ron");
    std::fs::create_dir(&folder).expect("mkdir");
    let error = load_map(&folder).expect_err("a directory");
    check_refusal("directory", &folder, &error, At::Nowhere, "directory");
    let text = dir.join("map.txt");
    std::fs::write(&text, SMALL).expect("write");
    let error = load_map(&text).expect_err("txt");
    check_refusal(".txt", &text, &error, At::Nowhere, "format");
    let bare = dir.join("noextension");
    std::fs::write(&bare, SMALL).expect("write");
    let error = load_map(&bare).expect_err("no extension");
    check_refusal("no extension", &bare, &error, At::Nowhere, "extension");
}

/// The other formats fail the same way: one error, the file named, line and column where
/// the format has lines.
#[test]
fn bad_files_in_the_other_formats_name_the_file_and_place() {
    let dir = TempDir::new("formats");
    let movingai = |height: &str, width: &str, rows: &str| {
        format!("type octile\nheight {height}\nwidth {width}\nmap\n{rows}")
    };
    let cases: Vec<(&str, &str, Vec<u8>, At, &str)> = vec![
        (
            "MovingAI unknown cell",
            "a.map",
            movingai("2", "3", "...\n.x.\n").into_bytes(),
            At::Exactly(6, 2),
            "'x'",
        ),
        (
            "MovingAI short row",
            "b.map",
            movingai("2", "3", "...\n..\n").into_bytes(),
            At::Line(6),
            "width",
        ),
        (
            "MovingAI too few rows",
            "c.map",
            movingai("3", "3", "...\n...\n").into_bytes(),
            At::Line(6),
            "height",
        ),
        (
            "MovingAI too large",
            "d.map",
            movingai("4097", "4097", "").into_bytes(),
            At::Nowhere,
            "4097 x 4097",
        ),
        (
            "MovingAI height not a number",
            "e.map",
            movingai("-1", "3", "...\n").into_bytes(),
            At::Line(2),
            "height",
        ),
        (
            "MovingAI empty",
            "f.map",
            Vec::new(),
            At::Nowhere,
            "",
        ),
        (
            "MovingAI binary",
            "g.map",
            vec![0xff, 0xfe, 0x00, 0x01],
            At::Nowhere,
            "text",
        ),
        (
            "MovingAI all obstacles",
            "h.map",
            movingai("1", "2", "@@\n").into_bytes(),
            At::Nowhere,
            "no free cell",
        ),
        (
            "ROS YAML missing key",
            "a.yaml",
            b"image: a.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                .to_vec(),
            At::Nowhere,
            "resolution",
        ),
        (
            "ROS YAML negative resolution",
            "b.yaml",
            b"image: a.pgm\nresolution: -0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                .to_vec(),
            At::Line(2),
            "resolution",
        ),
        (
            "ROS YAML bad negate",
            "c.yaml",
            b"image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: maybe\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                .to_vec(),
            At::Line(4),
            "negate",
        ),
        (
            "ROS YAML binary",
            "d.yaml",
            vec![0xff, 0xfe, 0x00, 0x01],
            At::Nowhere,
            "UTF-8",
        ),
        (
            "PNG broken",
            "a.png",
            b"\x89PNG\r\n\x1a\nbroken".to_vec(),
            At::Nowhere,
            "PNG",
        ),
        (
            "PNG that is text",
            "b.png",
            SMALL.as_bytes().to_vec(),
            At::Nowhere,
            "PNG",
        ),
        ("PNG empty", "c.png", Vec::new(), At::Nowhere, "PNG"),
    ];
    for (case, name, bytes, at, says) in cases {
        let path = dir.join(name);
        std::fs::write(&path, &bytes).expect("write case");
        let error = load_map(&path).expect_err(case);
        check_refusal(case, &path, &error, at, says);
    }

    // A YAML whose image is missing names the YAML (at its `image:` line) and the image;
    // one whose PGM claims 5000 × 5000 pixels is refused by size before anything that big
    // is allocated.
    let yaml = "image: IMAGE\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let path = dir.join("missing-image.yaml");
    std::fs::write(&path, yaml.replace("IMAGE", "nowhere.pgm")).expect("write");
    let error = load_map(&path).expect_err("missing image");
    assert!(error.file.ends_with("missing-image.yaml"), "{error}");
    assert_eq!(error.line, Some(1), "{error}");
    assert!(error.message.contains("its image nowhere.pgm"), "{error}");
    assert!(!error.to_string().contains('\n'));
    for (name, pgm, says) in [
        ("huge.pgm", b"P5\n5000 5000\n255\n".to_vec(), "5000 x 5000"),
        ("short.pgm", b"P5\n4 4\n255\n\0\0\0".to_vec(), "too short"),
        ("bad.pgm", b"P5\n4 four\n255\n".to_vec(), "height"),
        ("p2.pgm", b"P2\n2 1\n255\n0 999\n".to_vec(), "999"),
    ] {
        std::fs::write(dir.join(name), &pgm).expect("write pgm");
        let path = dir.join(&format!("{name}.yaml"));
        std::fs::write(&path, yaml.replace("IMAGE", name)).expect("write yaml");
        let error = load_map(&path).expect_err(name);
        assert!(
            error.file.ends_with(&format!("{name}.yaml")),
            "{name}: {error}"
        );
        assert!(error.message.contains(name), "{name}: {error}");
        assert!(error.message.contains(says), "{name}: {error}");
        assert!(!error.to_string().contains('\n'), "{name}: {error}");
    }

    // A PNG of 4097 × 1 pixels is refused by size; an all-dark one has no free cell.
    let wide = image::GrayImage::from_pixel(4097, 1, image::Luma([255]));
    let path = dir.join("wide.png");
    wide.save(&path).expect("png");
    let error = load_map(&path).expect_err("wide png");
    check_refusal("PNG too wide", &path, &error, At::Nowhere, "4097 x 1");
    let dark = image::GrayImage::from_pixel(3, 3, image::Luma([0]));
    let path = dir.join("dark.png");
    dark.save(&path).expect("png");
    let error = load_map(&path).expect_err("dark png");
    check_refusal("PNG all dark", &path, &error, At::Nowhere, "no free cell");
    // A bad resolution for a format without one of its own names the file too.
    let light = image::GrayImage::from_pixel(3, 3, image::Luma([255]));
    let path = dir.join("light.png");
    light.save(&path).expect("png");
    for resolution_m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let options = ImportOptions {
            resolution_m: Some(resolution_m),
        };
        let error = load_map_with(&path, &options).expect_err("bad resolution");
        check_refusal("PNG resolution", &path, &error, At::Nowhere, "resolution");
    }
    assert!(load_map(&path).is_ok(), "the light PNG itself is fine");
}

// ---------------------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------------------

/// One change to the defaults and the parameter that must be named.
type ParamCase = (&'static str, fn(&mut Params));

fn bad_param_cases() -> Vec<ParamCase> {
    vec![
        ("dt_s", |p| p.dt_s = 0.0),
        ("dt_s", |p| p.dt_s = -0.1),
        ("dt_s", |p| p.dt_s = f64::NAN),
        ("dt_s", |p| p.dt_s = f64::INFINITY),
        ("v_resolution_mps", |p| p.v_resolution_mps = 0.0),
        ("v_resolution_mps", |p| p.v_resolution_mps = -0.01),
        ("v_resolution_mps", |p| p.v_resolution_mps = 1e-300),
        ("omega_resolution_radps", |p| p.omega_resolution_radps = 0.0),
        ("omega_resolution_radps", |p| {
            p.omega_resolution_radps = f64::NEG_INFINITY
        }),
        ("v_min_mps", |p| p.v_min_mps = 1.5),
        ("v_min_mps", |p| p.v_min_mps = f64::NAN),
        ("v_max_mps", |p| p.v_max_mps = f64::INFINITY),
        ("v_max_mps", |p| {
            p.v_min_mps = 0.0;
            p.v_max_mps = 0.0
        }),
        ("omega_min_radps", |p| p.omega_min_radps = 1.0),
        ("omega_max_radps", |p| p.omega_max_radps = f64::NAN),
        ("accel_v_mps2", |p| p.accel_v_mps2 = -0.2),
        ("accel_v_mps2", |p| p.accel_v_mps2 = f64::NAN),
        ("accel_omega_radps2", |p| p.accel_omega_radps2 = -1.0),
        ("predict_time_s", |p| p.predict_time_s = 0.05),
        ("predict_time_s", |p| p.predict_time_s = 0.0),
        ("predict_time_s", |p| p.predict_time_s = f64::NAN),
        ("predict_time_s", |p| p.predict_time_s = 1e9),
        ("robot_radius_m", |p| p.robot_radius_m = -0.2),
        ("robot_radius_m", |p| p.robot_radius_m = f64::INFINITY),
        ("goal_tolerance_m", |p| p.goal_tolerance_m = 0.0),
        ("goal_tolerance_m", |p| p.goal_tolerance_m = f64::NAN),
        ("max_steps", |p| p.max_steps = 0),
        ("sensor_range_m", |p| p.sensor_range_m = Some(0.0)),
        ("sensor_range_m", |p| p.sensor_range_m = Some(-1.0)),
        ("sensor_range_m", |p| p.sensor_range_m = Some(f64::NAN)),
        ("sensor_range_m", |p| p.sensor_range_m = Some(f64::INFINITY)),
        ("alpha", |p| p.alpha = -0.5),
        ("alpha", |p| p.alpha = f64::NAN),
        ("beta", |p| p.beta = f64::INFINITY),
        ("beta", |p| p.beta = -1.0),
        ("gamma", |p| p.gamma = f64::NAN),
        ("theta", |p| p.theta = -0.1),
        ("l_penalty", |p| p.l_penalty = 1.0),
        ("l_penalty", |p| p.l_penalty = 1.5),
        ("l_penalty", |p| p.l_penalty = -0.1),
        ("l_penalty", |p| p.l_penalty = f64::NAN),
        ("k_goal", |p| p.k_goal = f64::NAN),
        ("dist_cap_m", |p| p.dist_cap_m = 0.0),
        ("dist_cap_m", |p| p.dist_cap_m = f64::INFINITY),
    ]
}

#[test]
fn invalid_parameters_are_refused_by_name_and_by_run() {
    let map = dwa_planner::builtin_map1();
    for (k, (name, change)) in bad_param_cases().into_iter().enumerate() {
        for base in [Params::paper_improved(), Params::paper_original(0.8, 0.3)] {
            let mut params = base;
            change(&mut params);
            let error = params
                .validate()
                .expect_err(&format!("case {k} ({name}) was accepted"));
            assert_eq!(error.parameter, name, "case {k}: {error}");
            let shown = error.to_string();
            assert!(shown.contains(name), "case {k}: {shown}");
            assert!(!shown.contains('\n'), "case {k}: {shown}");
            // A run refuses the same parameters with the same error (never panics later).
            let refused = Run::new(&map, params, FuzzySystem::paper()).expect_err("run refuses");
            assert_eq!(refused, error, "case {k}");
        }
    }
}

#[test]
fn edge_values_that_are_valid_are_accepted() {
    let accepted: Vec<fn(&mut Params)> = vec![
        |p| p.predict_time_s = p.dt_s,     // one predicted pose
        |p| p.l_penalty = 0.0,             // no penalty
        |p| p.l_penalty = 0.999,           // just below 1
        |p| p.accel_v_mps2 = 0.0,          // a window of one v
        |p| p.accel_omega_radps2 = 0.0,    // a window of one ω
        |p| p.robot_radius_m = 0.0,        // a point robot
        |p| p.alpha = 0.0,                 // a zero weight
        |p| p.v_min_mps = p.v_max_mps,     // Vs of one v
        |p| p.omega_min_radps = 0.0,       // Vs of one ω …
        |p| p.omega_max_radps = 0.0,       // … (with the line above, separately)
        |p| p.sensor_range_m = Some(1e-9), // a sensor that sees next to nothing
        |p| p.max_steps = 1,
    ];
    for (k, change) in accepted.into_iter().enumerate() {
        let mut params = Params::paper_improved();
        change(&mut params);
        assert_eq!(params.validate(), Ok(()), "case {k}: {params:?}");
    }
}

// ---------------------------------------------------------------------------------------
// Atomic save
// ---------------------------------------------------------------------------------------

fn small_map() -> Map {
    parse_map_ron(SMALL, "small.ron").expect("SMALL is valid")
}

/// A different map of a size that makes the file large (so a write limit bites mid-file).
fn big_map() -> Map {
    let mut map = small_map();
    map.name = "big".to_string();
    map.grid = Grid::new(400, 200, 0.05, [0.0, 0.0]);
    map.start = Pose::new(1.0, 1.0, 0.0);
    map.goal = [15.0, 8.0];
    map
}

/// Whether a save error is about the target `name` the user chose (`…/name: …`); for a
/// YAML target whose PGM (written first) failed, the PGM is named in the message.
fn names_target(shown: &str, name: &str) -> bool {
    let names_file = shown.contains(&format!("/{name}: "));
    match name.strip_suffix(".yaml") {
        Some(stem) if shown.contains(".pgm") => {
            names_file && shown.contains(&format!("its image {stem}.pgm"))
        }
        _ => names_file,
    }
}

#[test]
fn saving_into_a_read_only_directory_fails_cleanly_and_keeps_the_old_file() {
    for name in ["map.ron", "map.yaml"] {
        let dir = TempDir::new("readonly");
        let path = dir.join(name);
        save_map(&path, &small_map()).expect("first save");
        let before_names = dir.names();
        let before: Vec<Vec<u8>> = before_names
            .iter()
            .map(|n| std::fs::read(dir.join(n)).expect("read"))
            .collect();
        make_read_only(&dir.0);
        let error = save_map(&path, &big_map()).expect_err("a read-only directory");
        make_writable(&dir.0);
        let shown = error.to_string();
        // A YAML save writes its PGM first; the error still names the YAML the user chose.
        assert!(names_target(&shown, name), "{shown}");
        assert!(!shown.contains('\n'), "{shown}");
        assert!(
            shown.to_lowercase().contains("permi") || shown.contains("denied"),
            "the cause is shown: {shown}"
        );
        assert_eq!(dir.names(), before_names, "no temporary file is left");
        for (n, old) in before_names.iter().zip(&before) {
            assert_eq!(
                &std::fs::read(dir.join(n)).expect("read"),
                old,
                "{n} untouched"
            );
        }
        let old = load_map(&path).expect("old map loads");
        assert_eq!(old.grid, small_map().grid, "{name}");
        assert_eq!(old.goal, small_map().goal, "{name}");
    }
}

#[test]
fn overwriting_and_failed_saves_leave_no_temporary_files() {
    let dir = TempDir::new("temps");
    let path = dir.join("map.ron");
    save_map(&path, &small_map()).expect("save");
    save_map(&path, &big_map()).expect("overwrite");
    assert_eq!(dir.names(), vec!["map.ron".to_string()]);
    assert_eq!(load_map(&path).expect("new map").grid, big_map().grid);
    let yaml = dir.join("ros.yaml");
    save_map(&yaml, &small_map()).expect("yaml");
    save_map(&yaml, &big_map()).expect("yaml again");
    assert_eq!(
        dir.names(),
        vec![
            "map.ron".to_string(),
            "ros.pgm".to_string(),
            "ros.yaml".to_string()
        ]
    );
    // Refused targets write nothing at all.
    for name in [
        "map.png",
        "map.map",
        "map.pgm",
        "map.txt",
        "sub/dir/map.ron",
    ] {
        let error = save_map(&dir.join(name), &small_map()).expect_err(name);
        assert!(!error.to_string().contains('\n'), "{error}");
        assert!(error.to_string().contains(name), "{name}: {error}");
    }
    // A target that is a directory: the save fails and the directory is untouched.
    let folder = dir.join("folder.ron");
    std::fs::create_dir(&folder).expect("mkdir");
    std::fs::write(folder.join("keep"), b"x").expect("write");
    assert!(save_map(&folder, &small_map()).is_err());
    assert_eq!(std::fs::read(folder.join("keep")).expect("kept"), b"x");
    assert_eq!(
        dir.names(),
        vec![
            "folder.ron".to_string(),
            "map.ron".to_string(),
            "ros.pgm".to_string(),
            "ros.yaml".to_string()
        ]
    );
}

/// The child side of the write-limit tests: saves `big_map()` over the file named by
/// `DWA_REL_SAVE_TARGET` and prints the result. Run by the tests below in a child process
/// whose file size is limited (with `--ignored`); never run on its own.
#[test]
#[ignore = "the child side of the write-limit tests, run by them with --ignored"]
fn child_save_under_a_write_limit() {
    let Some(target) = std::env::var_os("DWA_REL_SAVE_TARGET") else {
        return;
    };
    match save_map(Path::new(&target), &big_map()) {
        Ok(()) => println!("CHILD-RESULT: ok"),
        Err(error) => println!("CHILD-RESULT: err: {error}"),
    }
}

/// Runs `child_save_under_a_write_limit` in a child process with the file size limited to
/// 4 KiB (`ulimit -f 4`), SIGXFSZ ignored (`ignore_signal`: the write fails with EFBIG, as
/// on a full disk) or not (the child is killed mid-write, as by a crash or power loss).
fn save_in_limited_child(target: &Path, ignore_signal: bool) -> std::process::Output {
    let exe = std::env::current_exe().expect("test binary");
    let trap = if ignore_signal { "trap '' XFSZ; " } else { "" };
    let script = format!("{trap}ulimit -c 0; ulimit -f 4; exec \"$0\" \"$@\"");
    Command::new("bash")
        .arg("-c")
        .arg(script)
        .arg(exe)
        .args([
            "--exact",
            "reliability::child_save_under_a_write_limit",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("DWA_REL_SAVE_TARGET", target)
        .output()
        .expect("run the child")
}

#[test]
fn a_full_disk_during_save_fails_cleanly_and_keeps_the_old_file() {
    for name in ["map.ron", "map.yaml"] {
        let dir = TempDir::new("fulldisk");
        let path = dir.join(name);
        save_map(&path, &small_map()).expect("first save");
        let before_names = dir.names();
        let before: Vec<Vec<u8>> = before_names
            .iter()
            .map(|n| std::fs::read(dir.join(n)).expect("read"))
            .collect();
        assert!(
            map_to_ron_string(&big_map()).len() > 8 * 4096,
            "the new file must exceed the limit"
        );
        let output = save_in_limited_child(&path, true);
        let stdout = String::from_utf8_lossy(&output.stdout);
        let line = stdout
            .lines()
            .find_map(|l| l.find("CHILD-RESULT: ").map(|at| &l[at..]))
            .unwrap_or_else(|| {
                panic!(
                    "{name}: the child reported nothing: {stdout}\n{}",
                    String::from_utf8_lossy(&output.stderr)
                )
            });
        assert!(line.starts_with("CHILD-RESULT: err: "), "{name}: {line}");
        assert!(
            names_target(line, name),
            "{name}: the file is named: {line}"
        );
        assert!(
            line.contains("too large"),
            "{name}: the cause is named: {line}"
        );
        assert_eq!(dir.names(), before_names, "{name}: no temporary file left");
        for (n, old) in before_names.iter().zip(&before) {
            assert_eq!(&std::fs::read(dir.join(n)).expect("read"), old, "{n}");
        }
    }
}

#[test]
fn a_crash_during_save_leaves_the_old_file_complete() {
    let dir = TempDir::new("crash");
    let path = dir.join("map.ron");
    save_map(&path, &small_map()).expect("first save");
    let before = std::fs::read(&path).expect("read");
    let output = save_in_limited_child(&path, false);
    assert!(
        !output.status.success(),
        "the child must have been killed mid-write: {}",
        String::from_utf8_lossy(&output.stdout)
    );
    // The old file is there, whole and loadable; a half-written temporary may be left (a
    // crash cannot clean up), but never in place of the map.
    assert_eq!(std::fs::read(&path).expect("read"), before);
    assert_eq!(
        load_map(&path).expect("old map loads").grid,
        small_map().grid
    );
    // A later save still works and leaves only the map and at most the crash's temporary.
    save_map(&path, &big_map()).expect("save after the crash");
    assert_eq!(load_map(&path).expect("new map").grid, big_map().grid);
    let names = dir.names();
    assert!(names.contains(&"map.ron".to_string()), "{names:?}");
    assert!(names.len() <= 2, "{names:?}");
}

// ---------------------------------------------------------------------------------------
// Odd maps and odd (valid) parameters: always an outcome, never a panic or NaN
// ---------------------------------------------------------------------------------------

#[test]
fn a_start_in_a_narrow_gap_neither_collides_nor_panics() {
    // 0.25 m cells; a wall with a gap of two cells (0.5 m) for a 0.4 m wide robot, the start
    // in the middle of the gap.
    let rows = [
        "................",
        "................",
        "................",
        "................",
        "................",
        "################",
        "################",
        "#######..#######",
        "#######..#######",
        "#######..#######",
        "################",
        "................",
        "................",
        "................",
        "................",
        "................",
    ];
    let grid = grid_from(&rows, 0.25);
    // The gap is columns 7–8, rows 7–9 from the top: x 1.75–2.25, y 1.5–2.25.
    for params in [improved(400), original(400)] {
        let run = run_on(grid.clone(), Pose::new(2.0, 1.875, 1.2), [2.0, 3.5], params);
        let checked = drive("narrow gap", run);
        assert_ne!(checked.outcome, Outcome::Collided);
        assert_ne!(checked.outcome, Outcome::Reached, "the gap is closed");
        assert!(checked.metrics.min_clearance_m > 0.0);
    }
}

#[test]
fn a_goal_inside_an_obstacle_ends_with_a_clear_outcome() {
    let text = SMALL
        .replace("resolution: 0.5", "resolution: 1.0")
        .replace("x: 0.75, y: 0.25", "x: 0.5, y: 0.5")
        .replace("x: 1.75, y: 1.25", "x: 3.5, y: 2.5");
    let map = parse_map_ron(&text, "goal-in-obstacle.ron").expect("a goal in an obstacle loads");
    for params in [improved(600), original(600)] {
        let run = Run::new(&map, params, FuzzySystem::paper()).expect("valid");
        let checked = drive("goal in obstacle", run);
        assert!(
            matches!(checked.outcome, Outcome::Stuck | Outcome::Timeout),
            "{:?}",
            checked.outcome
        );
    }
}

#[test]
fn a_boxed_in_robot_gets_stuck_and_never_collides() {
    let rows = [
        "..........",
        ".########.",
        ".#......#.",
        ".#......#.",
        ".#......#.",
        ".#......#.",
        ".########.",
        "..........",
    ];
    let grid = grid_from(&rows, 0.5);
    for params in [improved(1500), original(1500)] {
        let run = run_on(grid.clone(), Pose::new(2.5, 2.0, 0.3), [4.75, 3.75], params);
        let checked = drive("boxed in", run);
        assert!(
            matches!(checked.outcome, Outcome::Stuck | Outcome::Timeout),
            "{:?}",
            checked.outcome
        );
    }
}

#[test]
fn tiny_maps_end_cleanly() {
    // 1 × 1 cell: goal at the start is reached at once; a goal across the cell is not
    // reachable by a robot that barely fits.
    let one = Grid::new(1, 1, 0.5, [0.0, 0.0]);
    let run = run_on(
        one.clone(),
        Pose::new(0.25, 0.25, 0.0),
        [0.25, 0.25],
        improved(50),
    );
    let checked = drive("1x1 at goal", run);
    assert_eq!(checked.outcome, Outcome::Reached);
    assert_eq!(checked.metrics.steps, 0);
    for params in [improved(300), original(300)] {
        let run = run_on(
            one.clone(),
            Pose::new(0.25, 0.25, 2.0),
            [0.49, 0.49],
            params,
        );
        let checked = drive("1x1", run);
        assert_ne!(checked.outcome, Outcome::Collided);
    }
    // A map smaller than the robot: the start already touches the border.
    let small = Grid::new(2, 2, 0.1, [0.0, 0.0]);
    let run = run_on(small, Pose::new(0.1, 0.1, 0.0), [0.15, 0.15], improved(50));
    let checked = drive("smaller than the robot", run);
    assert_eq!(checked.outcome, Outcome::Collided);
    assert_eq!(checked.metrics.steps, 0);
}

#[test]
fn an_open_map_is_crossed_by_both_planners() {
    let grid = Grid::new(20, 20, 0.5, [0.0, 0.0]);
    for params in [improved(1500), original(1500)] {
        let run = run_on(grid.clone(), Pose::new(2.0, 2.0, 0.0), [8.0, 8.0], params);
        let checked = drive("open map", run);
        assert_eq!(checked.outcome, Outcome::Reached);
        assert!(checked.metrics.path_length_m > 8.0);
    }
}

#[test]
fn tiny_and_huge_resolutions_end_cleanly() {
    // 1 mm cells: 1000 × 500 cells = 1 m × 0.5 m; the 0.4 m robot has 5 cm to spare on
    // each side of the middle line.
    let fine = Grid::new(1000, 500, 1e-3, [0.0, 0.0]);
    let run = run_on(
        fine,
        Pose::new(0.25, 0.25, 0.0),
        [0.75, 0.25],
        improved(300),
    );
    let checked = drive("1 mm cells", run);
    assert_ne!(checked.outcome, Outcome::Collided);
    // 1 µm cells: the robot does not fit; the run ends at once, as a collision.
    let finer = Grid::new(10, 10, 1e-6, [0.0, 0.0]);
    let run = run_on(
        finer,
        Pose::new(5e-6, 5e-6, 0.0),
        [8e-6, 8e-6],
        improved(50),
    );
    assert_eq!(drive("1 µm cells", run).outcome, Outcome::Collided);
    // 1 km cells: 3 × 3 cells, a goal 6 m away is reached; one 1 km away is too far.
    let coarse = Grid::new(3, 3, 1e3, [-1e3, 5e5]);
    let start = Pose::new(500.0, 5e5 + 1500.0, 0.0);
    let run = run_on(coarse.clone(), start, [506.0, 5e5 + 1500.0], improved(300));
    assert_eq!(drive("1 km cells", run).outcome, Outcome::Reached);
    let run = run_on(coarse, start, [1500.0, 5e5 + 2500.0], original(200));
    assert_eq!(drive("1 km cells, far goal", run).outcome, Outcome::Timeout);
    // A huge origin offset.
    let far = Grid::new(20, 20, 0.5, [1e9, -1e9]);
    let run = run_on(
        far,
        Pose::new(1e9 + 2.0, -1e9 + 2.0, 0.0),
        [1e9 + 6.0, -1e9 + 5.0],
        improved(1000),
    );
    assert_eq!(drive("far origin", run).outcome, Outcome::Reached);
}

#[test]
fn zero_size_windows_end_cleanly() {
    let grid = Grid::new(24, 12, 0.5, [0.0, 0.0]);
    let start = Pose::new(1.0, 3.0, 0.0);
    let goal = [10.0, 3.0];
    // No acceleration at all: the window is the single point (0, 0); the robot never
    // moves and is stuck after 100 cycles.
    let mut params = improved(500);
    params.accel_v_mps2 = 0.0;
    params.accel_omega_radps2 = 0.0;
    let checked = drive("no acceleration", run_on(grid.clone(), start, goal, params));
    assert_eq!(checked.outcome, Outcome::Stuck);
    assert_eq!(checked.metrics.path_length_m, 0.0);
    // Vs of one (v, ω): v_min = v_max and ω_min = ω_max = 0. At rest, Vs and Vd do not
    // meet: the robot speeds up toward Vs, then drives straight to the goal.
    for base in [improved(500), original(500)] {
        let mut params = base;
        params.v_min_mps = 0.5;
        params.v_max_mps = 0.5;
        params.omega_min_radps = 0.0;
        params.omega_max_radps = 0.0;
        let checked = drive("Vs of one point", run_on(grid.clone(), start, goal, params));
        assert_eq!(checked.outcome, Outcome::Reached);
    }
    // Vs of one ω only, facing away from the goal: cannot turn, so never reaches it.
    let mut params = improved(400);
    params.omega_min_radps = 0.0;
    params.omega_max_radps = 0.0;
    let away = Pose::new(6.0, 3.0, std::f64::consts::PI);
    let checked = drive("cannot turn", run_on(grid.clone(), away, goal, params));
    assert_ne!(checked.outcome, Outcome::Reached);
    assert_ne!(checked.outcome, Outcome::Collided);
    // One predicted pose, a point robot, coarse sampling.
    let mut params = improved(600);
    params.predict_time_s = params.dt_s;
    params.robot_radius_m = 0.0;
    params.v_resolution_mps = 10.0;
    params.omega_resolution_radps = 10.0;
    let checked = drive("one pose, point robot", run_on(grid, start, goal, params));
    assert_ne!(checked.outcome, Outcome::Collided);
}

#[test]
fn a_tiny_sensor_range_and_live_edits_end_cleanly() {
    let map = dwa_planner::builtin_map1();
    // Sees next to nothing: may collide with what it never saw, but must end cleanly.
    for range_m in [1e-9, 0.05, 1e9] {
        let mut params = improved(800);
        params.sensor_range_m = Some(range_m);
        let run = Run::new(&map, params, FuzzySystem::paper()).expect("valid");
        let checked = drive(&format!("sensor {range_m} m"), run);
        if range_m >= 1e9 {
            assert_ne!(checked.outcome, Outcome::Collided);
        }
    }
    // Painting a wall onto the robot mid-run, then over the whole map, then a new grid.
    let mut run = Run::new(&map, improved(200), FuzzySystem::paper()).expect("valid");
    for _ in 0..10 {
        run.step();
    }
    let cell = run
        .world_grid()
        .cell_at(run.pose().x, run.pose().y)
        .expect("on the map");
    run.set_cells(CellRect::cell(cell.0, cell.1), true);
    let outcome = run.step();
    assert_eq!(
        outcome,
        Some(Outcome::Collided),
        "a wall painted on the robot"
    );
    let mut run = Run::new(&map, improved(200), FuzzySystem::paper()).expect("valid");
    run.step();
    run.set_cells(
        CellRect {
            min_ix: 0,
            min_iy: 0,
            max_ix: usize::MAX,
            max_iy: usize::MAX,
        },
        false,
    );
    run.replace_grid(Grid::new(1, 1, 0.5, [0.0, 0.0]));
    let checked = drive("grid replaced by 1x1", run);
    assert_eq!(
        checked.outcome,
        Outcome::Collided,
        "the robot is off the new map"
    );
}

#[test]
fn odd_starts_and_headings_end_cleanly() {
    let grid = Grid::new(20, 20, 0.5, [0.0, 0.0]);
    // Outside the map (only Run::from_parts allows it; maps refuse it): a collision at once.
    let run = run_on(
        grid.clone(),
        Pose::new(-5.0, 3.0, 0.0),
        [5.0, 5.0],
        improved(50),
    );
    let checked = drive("start outside", run);
    assert_eq!(checked.outcome, Outcome::Collided);
    assert_eq!(checked.metrics.steps, 0);
    // Goal outside the map: never reached, never a panic.
    let run = run_on(
        grid.clone(),
        Pose::new(5.0, 5.0, 0.0),
        [50.0, 5.0],
        improved(400),
    );
    let checked = drive("goal outside", run);
    assert_ne!(checked.outcome, Outcome::Reached);
    // Headings far from [-π, π].
    for heading_rad in [1e6, -1e9, 7.0 * std::f64::consts::PI] {
        let run = run_on(
            grid.clone(),
            Pose::new(3.0, 3.0, heading_rad),
            [8.0, 8.0],
            improved(600),
        );
        let checked = drive("big heading", run);
        assert_eq!(checked.outcome, Outcome::Reached, "heading {heading_rad}");
    }
    // A non-finite start or goal is refused by Run, not run.
    for (start, goal) in [
        (Pose::new(f64::NAN, 1.0, 0.0), [2.0, 2.0]),
        (Pose::new(1.0, 1.0, f64::INFINITY), [2.0, 2.0]),
        (Pose::new(1.0, 1.0, 0.0), [f64::NAN, 2.0]),
    ] {
        let refused = Run::from_parts(
            grid.clone(),
            start,
            goal,
            improved(10),
            FuzzySystem::paper(),
        );
        assert!(refused.is_err(), "{start:?} {goal:?}");
    }
}

/// `Run::from_parts` takes any grid (the map loader validates files, but a program can build
/// a grid itself): an empty grid, a resolution that is zero, negative or NaN, or an infinite
/// origin ends the run at once as a collision (the robot is not on the map), not a panic.
#[test]
fn unvalidated_grids_end_at_once_without_a_panic() {
    for (label, grid) in [
        ("0 x 0", Grid::new(0, 0, 0.5, [0.0, 0.0])),
        ("0 x 5", Grid::new(0, 5, 0.5, [0.0, 0.0])),
        ("resolution 0", Grid::new(4, 4, 0.0, [0.0, 0.0])),
        ("resolution NaN", Grid::new(4, 4, f64::NAN, [0.0, 0.0])),
        ("resolution -1", Grid::new(4, 4, -1.0, [0.0, 0.0])),
        ("origin inf", Grid::new(4, 4, 0.5, [f64::INFINITY, 0.0])),
    ] {
        let run = run_on(grid, Pose::new(1.0, 1.0, 0.0), [1.5, 1.5], improved(20));
        let checked = drive(label, run);
        assert_eq!(checked.outcome, Outcome::Collided, "{label}");
        assert_eq!(checked.metrics.steps, 0, "{label}");
    }
}

#[test]
fn saving_through_a_symlink_updates_the_real_file_and_keeps_its_mode() {
    for (name, image) in [("map.ron", None), ("map.yaml", Some("map.pgm"))] {
        // dir/real/map.* (mode 0600) and dir/link.* -> real/map.*
        let dir = TempDir::new("symlink");
        std::fs::create_dir_all(dir.join("real")).expect("mkdir");
        let real = dir.join("real").join(name);
        save_map(&real, &small_map()).expect("first save");
        std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o600)).expect("chmod");
        let extension = name.rsplit('.').next().expect("extension");
        let link = dir.join(&format!("link.{extension}"));
        std::os::unix::fs::symlink(Path::new("real").join(name), &link).expect("symlink");

        save_map(&link, &big_map()).expect("save through the link");

        let link_kind = std::fs::symlink_metadata(&link).expect("lstat").file_type();
        assert!(link_kind.is_symlink(), "{name}: the link stays a link");
        assert_eq!(
            load_map(&real).expect("real").grid,
            big_map().grid,
            "{name}"
        );
        assert_eq!(
            load_map(&link).expect("link").grid,
            big_map().grid,
            "{name}"
        );
        let mode = std::fs::metadata(&real).expect("stat").permissions().mode();
        assert_eq!(mode & 0o777, 0o600, "{name}: the mode is kept");
        // Nothing but the link beside it; the image (for a YAML) beside the real file.
        assert_eq!(
            dir.names(),
            vec![format!("link.{extension}"), "real".to_string()]
        );
        let mut beside_real: Vec<String> = std::fs::read_dir(dir.join("real"))
            .expect("list")
            .map(|entry| {
                entry
                    .expect("entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        beside_real.sort();
        let mut expected = vec![name.to_string()];
        expected.extend(image.map(str::to_string));
        expected.sort();
        assert_eq!(beside_real, expected, "{name}: no temporary file left");
    }
}

#[test]
fn a_link_to_a_missing_file_gets_the_file_and_stays_a_link() {
    let dir = TempDir::new("dangling");
    std::fs::create_dir_all(dir.join("real")).expect("mkdir");
    let link = dir.join("link.ron");
    std::os::unix::fs::symlink("real/new.ron", &link).expect("symlink");
    save_map(&link, &small_map()).expect("save through a dangling link");
    assert!(std::fs::symlink_metadata(&link)
        .expect("lstat")
        .file_type()
        .is_symlink());
    let real = dir.join("real").join("new.ron");
    assert_eq!(load_map(&real).expect("real").grid, small_map().grid);
}

#[test]
fn a_file_too_large_to_be_a_map_is_refused_before_it_is_read() {
    // Sparse files: 200 MiB on paper, nothing on disk; a reader that read them whole would
    // allocate 200 MiB before the cell limit could refuse them.
    let dir = TempDir::new("oversize");
    let size: u64 = 200 * 1024 * 1024;
    for name in ["huge.ron", "huge.map", "huge.png", "huge.yaml"] {
        let path = dir.join(name);
        std::fs::File::create(&path)
            .and_then(|file| file.set_len(size))
            .expect("sparse file");
        let error = load_map(&path).expect_err(name);
        let shown = error.to_string();
        assert!(error.file.ends_with(name), "{name}: {shown}");
        assert!(shown.contains("too large"), "{name}: {shown}");
        assert!(
            shown.contains("200.0 MiB"),
            "{name}: the size is named: {shown}"
        );
        assert!(!shown.contains('\n'), "{name}: {shown}");
    }
    // A YAML naming an oversized image: the YAML is the file, the image in the message.
    std::fs::File::create(dir.join("huge.pgm"))
        .and_then(|file| file.set_len(size))
        .expect("sparse image");
    let yaml = dir.join("image.yaml");
    std::fs::write(
        &yaml,
        "image: huge.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .expect("yaml");
    let error = load_map(&yaml).expect_err("oversized image");
    assert!(error.file.ends_with("image.yaml"), "{error}");
    assert!(error.message.contains("huge.pgm"), "{error}");
    assert!(error.message.contains("too large"), "{error}");
    // Just under the limit is read (and refused for what it holds, not for its size).
    let path = dir.join("big-but-allowed.ron");
    std::fs::File::create(&path)
        .and_then(|file| file.set_len(dwa_planner::formats::MAX_MAP_FILE_BYTES))
        .expect("sparse file");
    let error = load_map(&path).expect_err("zeros are no map");
    assert!(!error.message.contains("too large"), "{error}");
}
