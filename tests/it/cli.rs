//! The `dwa-studio` binary as a user sees it: flags, JSON keys, the CSV log,
//! the experiment table, exit codes and one-line errors.
//!
//! Maps are written by each test into its own folder under cargo's target tmp dir, so the
//! expected values come from the test's own data, not from a file that may change.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_dwa-studio");

/// The metric keys that `run --json` prints with `planner`.
const METRIC_KEYS: [&str; 9] = [
    "outcome",
    "steps",
    "time_s",
    "path_length_m",
    "min_clearance_m",
    "mean_speed_mps",
    "mean_abs_dv",
    "accel_sign_changes_per_100",
    "total_turn_rad",
];

pub fn dwa(arguments: &[&str]) -> Output {
    Command::new(BIN)
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // Mesa's loaders print a warning of their own without a runtime dir; give the child
        // one (as .ci/run does), so that stderr holds only what dwa-studio says.
        .env("XDG_RUNTIME_DIR", runtime_dir())
        .output()
        .expect("the binary starts")
}

/// A private runtime dir (mode 0700, as the XDG spec requires), made once per test binary.
fn runtime_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-tests-xdg");
        fs::create_dir_all(&dir).expect("runtime dir");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            fs::set_permissions(&dir, fs::Permissions::from_mode(0o700)).expect("chmod 0700");
        }
        dir
    })
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

pub fn json(output: &Output) -> Value {
    assert!(
        output.status.success(),
        "command failed ({:?}): {}",
        output.status.code(),
        stderr(output)
    );
    serde_json::from_slice(&output.stdout).unwrap_or_else(|error| {
        panic!("stdout is not JSON ({error}): {}", stdout(output));
    })
}

/// A fresh folder for one test.
pub fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli-tests")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("tmp dir");
    dir
}

/// A RON map from its parts; `rows` top first.
pub fn map_ron(resolution: f64, start: (f64, f64, f64), goal: (f64, f64), rows: &[&str]) -> String {
    let cells: String = rows
        .iter()
        .map(|row| format!("        \"{row}\",\n"))
        .collect();
    format!(
        "(\n    name: \"test map\",\n    resolution: {resolution:?},\n    origin: (0.0, 0.0),\n    \
         start: (x: {:?}, y: {:?}, heading_deg: {:?}),\n    goal: (x: {:?}, y: {:?}),\n    \
         cells: [\n{cells}    ],\n)\n",
        start.0, start.1, start.2, goal.0, goal.1
    )
}

pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    fs::write(&path, text).expect("write test file");
    path.to_string_lossy().into_owned()
}

/// An open 6 × 6 m map, 0.5 m cells, one small obstacle away from the straight line.
fn open_map(dir: &Path) -> String {
    let mut rows = vec!["............"; 12];
    rows[8] = "........##..";
    write(
        dir,
        "open.ron",
        &map_ron(0.5, (1.0, 1.0, 45.0), (4.5, 4.5), &rows),
    )
}

fn keys(value: &Value) -> BTreeSet<String> {
    value
        .as_object()
        .expect("a JSON object")
        .keys()
        .cloned()
        .collect()
}

fn assert_bad_input(output: &Output, must_mention: &str) {
    assert_eq!(
        output.status.code(),
        Some(2),
        "exit code 2 expected; stderr: {}",
        stderr(output)
    );
    let message = stderr(output);
    assert_eq!(
        message.trim_end().lines().count(),
        1,
        "one-line error expected, got: {message}"
    );
    assert!(
        message.contains(must_mention),
        "error should mention {must_mention:?}: {message}"
    );
    assert!(!message.contains("panicked"), "a panic: {message}");
}

#[test]
fn info_json_has_spec_keys_and_the_map_values() {
    let dir = test_dir("info");
    let rows = ["#.....", "......", "..##..", "......"];
    let path = write(
        &dir,
        "small.ron",
        &map_ron(0.5, (0.75, 0.25, 18.0), (2.25, 1.75), &rows),
    );
    let info = json(&dwa(&["info", "--map", &path, "--json"]));
    let expected: BTreeSet<String> = [
        "width",
        "height",
        "resolution",
        "obstacle_cells",
        "start",
        "goal",
    ]
    .iter()
    .map(|key| key.to_string())
    .collect();
    assert_eq!(keys(&info), expected);
    assert_eq!(info["width"], 6);
    assert_eq!(info["height"], 4);
    assert_eq!(info["resolution"], 0.5);
    assert_eq!(info["obstacle_cells"], 3);
    assert_eq!(info["start"]["x"], 0.75);
    assert_eq!(info["start"]["y"], 0.25);
    let heading = info["start"]["heading_deg"]
        .as_f64()
        .expect("heading number");
    assert!((heading - 18.0).abs() < 1e-9, "heading {heading}");
    assert_eq!(info["goal"]["x"], 2.25);
    assert_eq!(info["goal"]["y"], 1.75);

    // --start / --goal override the file's.
    let info = json(&dwa(&[
        "info",
        "--map",
        &path,
        "--json",
        "--start",
        "2.75,0.25,-90",
        "--goal",
        "0.25,0.75",
    ]));
    assert_eq!(info["start"]["x"], 2.75);
    let heading = info["start"]["heading_deg"]
        .as_f64()
        .expect("heading number");
    assert!((heading + 90.0).abs() < 1e-9, "heading {heading}");
    assert_eq!(info["goal"]["y"], 0.75);

    let text = stdout(&dwa(&["info", "--map", &path]));
    assert!(
        text.contains("obstacle_cells") && text.contains('3'),
        "{text}"
    );
}

#[test]
fn run_json_has_exactly_the_spec_keys() {
    let dir = test_dir("run-json");
    let path = open_map(&dir);
    let improved = json(&dwa(&["run", "--map", &path, "--json"]));
    let mut expected: BTreeSet<String> = METRIC_KEYS.iter().map(|key| key.to_string()).collect();
    for key in ["planner", "guided", "recoveries", "replans"] {
        expected.insert(key.to_string());
    }
    assert_eq!(
        keys(&improved),
        expected,
        "improved: fuzzy weights, no beta/gamma"
    );
    assert_eq!(improved["planner"], "improved");
    assert_eq!(improved["outcome"], "reached", "an open map: {improved}");
    let steps = improved["steps"].as_u64().expect("steps");
    assert!(steps > 0);
    let time_s = improved["time_s"].as_f64().expect("time_s");
    assert!(
        (time_s - steps as f64 * 0.1).abs() < 1e-6,
        "time_s = steps × dt"
    );
    // Straight line from (1, 1) to within 0.25 m of (4.5, 4.5).
    let length = improved["path_length_m"].as_f64().expect("length");
    assert!(length >= 3.5f64.hypot(3.5) - 0.25 - 1e-9, "path {length}");

    let original = json(&dwa(&[
        "run",
        "--map",
        &path,
        "--json",
        "--planner",
        "original",
        "--beta",
        "1.2",
        "--gamma",
        "1.3",
    ]));
    expected.insert("beta".to_string());
    expected.insert("gamma".to_string());
    assert_eq!(keys(&original), expected, "original: fixed beta and gamma");
    assert_eq!(original["planner"], "original");
    assert_eq!(original["beta"], 1.2);
    assert_eq!(original["gamma"], 1.3);

    let text = stdout(&dwa(&["run", "--map", &path]));
    for key in METRIC_KEYS {
        assert!(text.contains(key), "text output lacks {key}: {text}");
    }
}

#[test]
fn run_is_deterministic() {
    let dir = test_dir("run-determinism");
    let path = open_map(&dir);
    let first = stdout(&dwa(&[
        "run",
        "--map",
        &path,
        "--json",
        "--planner",
        "original",
    ]));
    let second = stdout(&dwa(&[
        "run",
        "--map",
        &path,
        "--json",
        "--planner",
        "original",
    ]));
    assert!(!first.is_empty());
    assert_eq!(first, second);
}

#[test]
fn run_that_does_not_reach_the_goal_exits_0() {
    let dir = test_dir("run-enclosed");
    // The goal sits inside a closed box of obstacles.
    let rows = [
        "............",
        "......#####.",
        "......#...#.",
        "......#...#.",
        "......#####.",
        "............",
        "............",
        "............",
    ];
    let path = write(
        &dir,
        "enclosed.ron",
        &map_ron(0.5, (1.0, 1.0, 0.0), (4.25, 2.75), &rows),
    );
    let output = dwa(&["run", "--map", &path, "--json", "--max-steps", "300"]);
    let result = json(&output);
    assert_ne!(result["outcome"], "reached");
    assert!(result["steps"].as_u64().expect("steps") <= 300);
}

#[test]
fn run_log_has_a_header_and_one_row_per_cycle() {
    let dir = test_dir("run-log");
    let path = open_map(&dir);
    let log = dir.join("run.csv");
    let log_arg = log.to_string_lossy().into_owned();
    let result = json(&dwa(&["run", "--map", &path, "--json", "--log", &log_arg]));
    let text = fs::read_to_string(&log).expect("log written");
    let lines: Vec<&str> = text.lines().collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    for column in [
        "time_s",
        "x_m",
        "y_m",
        "v_mps",
        "omega_radps",
        "clearance_m",
        "d_o_m",
        "d_g_m",
        "beta",
        "gamma",
        "theta",
        "rule_1",
    ] {
        assert!(
            header.contains(&column),
            "header lacks {column}: {}",
            lines[0]
        );
    }
    let steps = result["steps"].as_u64().expect("steps") as usize;
    assert_eq!(lines.len() - 1, steps, "one row per cycle");
    let column = |name: &str| header.iter().position(|c| *c == name).expect("column");
    for line in &lines[1..] {
        assert_eq!(line.split(',').count(), header.len(), "ragged row {line}");
    }
    let first: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(
        first[column("x_m")].parse::<f64>().expect("x"),
        1.0,
        "first row at the start"
    );
    assert_eq!(first[column("y_m")].parse::<f64>().expect("y"), 1.0);
    assert_eq!(first[column("time_s")].parse::<f64>().expect("t"), 0.0);
}

#[test]
fn experiment_prints_the_paper_table() {
    let output = dwa(&["experiment", "--map", "maps/map1-dense.ron"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("Minimum Safe Distance/m"), "{text}");
    assert!(
        text.contains("Time Steps/n") && text.contains("Path Length/m"),
        "{text}"
    );
    let rows: Vec<&str> = text
        .lines()
        .filter(|line| line.starts_with("β =") || line.starts_with("dynamic weight"))
        .collect();
    assert_eq!(rows.len(), 6, "six rows: {text}");
    for (row, pair) in rows.iter().zip([
        "β = 0.8, γ = 0.3",
        "β = 1.2, γ = 1.3",
        "β = 1.7, γ = 0.4",
        "β = 1.3, γ = 0.5",
        "β = 0.5, γ = 0.3",
        "dynamic weight",
    ]) {
        assert!(row.starts_with(pair), "row order: {row}");
        // A failed run shows "/" in all three metric columns, a reached one shows none.
        let slashes = row.split_whitespace().filter(|cell| *cell == "/").count();
        if row.trim_end().ends_with("reached") {
            assert_eq!(slashes, 0, "{row}");
        } else {
            assert_eq!(slashes, 3, "{row}");
        }
    }
}

#[test]
fn experiment_json_is_a_list_of_run_objects() {
    let dir = test_dir("experiment-json");
    let path = open_map(&dir);
    let list = json(&dwa(&["experiment", "--map", &path, "--json"]));
    let runs = list.as_array().expect("a list");
    assert_eq!(runs.len(), 6);
    let pairs = [(0.8, 0.3), (1.2, 1.3), (1.7, 0.4), (1.3, 0.5), (0.5, 0.3)];
    for (run, (beta, gamma)) in runs.iter().zip(pairs) {
        assert_eq!(run["planner"], "original");
        assert_eq!(run["beta"], beta);
        assert_eq!(run["gamma"], gamma);
        for key in METRIC_KEYS {
            assert!(run.get(key).is_some(), "{key} missing in {run}");
        }
    }
    assert_eq!(runs[5]["planner"], "improved");
    assert!(runs[5].get("beta").is_none());
}

#[test]
fn malformed_map_names_file_line_and_column() {
    let dir = test_dir("bad-map");
    // Line 4 has a missing comma after `origin: (0.0, 0.0)`.
    let text = "(\n    name: \"bad\",\n    resolution: 0.5,\n    origin: (0.0, 0.0)\n    start: (x: 1.0, y: 1.0, heading_deg: 0.0),\n    goal: (x: 2.0, y: 2.0),\n    cells: [\"....\"],\n)\n";
    let path = write(&dir, "bad.ron", text);
    for command in ["info", "run", "experiment"] {
        let output = dwa(&[command, "--map", &path]);
        assert_bad_input(&output, "bad.ron:");
        let message = stderr(&output);
        let after = message.split("bad.ron:").nth(1).expect("file named");
        let mut parts = after.splitn(3, ':');
        let line: usize = parts
            .next()
            .and_then(|p| p.trim().parse().ok())
            .unwrap_or_else(|| panic!("line number in {message}"));
        let column: usize = parts
            .next()
            .and_then(|p| p.trim().parse().ok())
            .unwrap_or_else(|| panic!("column number in {message}"));
        assert!(
            (4..=5).contains(&line),
            "the error is at the end of line 4 or the start of 5: {message}"
        );
        assert!(column >= 1, "{message}");
    }
}

#[test]
fn ragged_rows_and_bad_start_are_refused_with_the_file_named() {
    let dir = test_dir("refused-maps");
    let ragged = write(
        &dir,
        "ragged.ron",
        &map_ron(
            0.5,
            (0.25, 0.25, 0.0),
            (1.25, 0.75),
            &["....", "...", "...."],
        ),
    );
    assert_bad_input(&dwa(&["info", "--map", &ragged]), "ragged.ron");
    let outside = write(
        &dir,
        "outside.ron",
        &map_ron(0.5, (9.0, 0.25, 0.0), (1.25, 0.75), &["....", "...."]),
    );
    assert_bad_input(&dwa(&["run", "--map", &outside]), "outside.ron");
    let good = write(
        &dir,
        "good.ron",
        &map_ron(0.5, (0.25, 0.25, 0.0), (1.25, 0.75), &["..#.", "...."]),
    );
    // An override that puts the start into the obstacle is refused like a bad file.
    assert_bad_input(
        &dwa(&["info", "--map", &good, "--start", "1.25,0.75,0"]),
        "good.ron",
    );
}

#[test]
fn missing_and_empty_files_are_bad_input() {
    let dir = test_dir("missing");
    let missing = dir.join("no-such-map.ron").to_string_lossy().into_owned();
    assert_bad_input(&dwa(&["info", "--map", &missing]), "no-such-map.ron");
    assert_bad_input(
        &dwa(&["run", "--map", &missing, "--json"]),
        "no-such-map.ron",
    );
    let empty = write(&dir, "empty.ron", "");
    assert_bad_input(&dwa(&["info", "--map", &empty]), "empty.ron");
    let binary = dir.join("binary.ron");
    fs::write(&binary, [0u8, 159, 146, 150, 255, 0, 1]).expect("write");
    assert_bad_input(
        &dwa(&["info", "--map", &binary.to_string_lossy()]),
        "binary.ron",
    );
}

#[test]
fn bad_flag_values_are_one_line_errors_with_exit_2() {
    let dir = test_dir("bad-flags");
    let path = open_map(&dir);
    assert_bad_input(&dwa(&["run", "--map", &path, "--start", "1,2"]), "--start");
    assert_bad_input(
        &dwa(&["run", "--map", &path, "--start", "1,x,3"]),
        "--start",
    );
    assert_bad_input(&dwa(&["run", "--map", &path, "--goal", "nan,1"]), "--goal");
    assert_bad_input(&dwa(&["run", "--map", &path, "--beta", "abc"]), "--beta");
    assert_bad_input(&dwa(&["run", "--map", &path, "--beta", "-1"]), "--beta");
    assert_bad_input(
        &dwa(&["run", "--map", &path, "--max-steps", "0"]),
        "--max-steps",
    );
    assert_bad_input(
        &dwa(&["run", "--map", &path, "--sensor-range", "0"]),
        "--sensor-range",
    );
    assert_bad_input(
        &dwa(&["run", "--map", &path, "--planner", "fancy"]),
        "--planner",
    );
    assert_bad_input(
        &dwa(&[
            "run",
            "--map",
            &path,
            "--planner",
            "original",
            "--theta",
            "1",
        ]),
        "--theta",
    );
    assert_bad_input(&dwa(&["run", "--json"]), "--map");
    assert_bad_input(&dwa(&["soak", "--maps", "3"]), "--seed");
    assert_bad_input(&dwa(&["frobnicate", "--now"]), "--now");
}

#[test]
fn every_command_has_help() {
    let output = dwa(&["--help"]);
    assert!(output.status.success());
    let top = stdout(&output);
    let commands = [
        "run",
        "experiment",
        "info",
        "convert",
        "render",
        "bench",
        "soak",
    ];
    for command in commands {
        assert!(
            top.contains(command),
            "top-level help lists {command}: {top}"
        );
        let output = dwa(&[command, "--help"]);
        assert!(
            output.status.success(),
            "{command} --help: {}",
            stderr(&output)
        );
        let text = stdout(&output);
        assert!(
            text.contains(&format!("Usage: dwa-studio {command}")),
            "{command} --help: {text}"
        );
    }
}

#[test]
fn convert_ron_to_ron_keeps_the_map() {
    let dir = test_dir("convert");
    let rows = ["#.....", "......", "..##..", "......"];
    let input = write(
        &dir,
        "in.ron",
        &map_ron(0.5, (0.75, 0.25, 18.0), (2.25, 1.75), &rows),
    );
    let output = dir.join("out.ron").to_string_lossy().into_owned();
    let result = dwa(&["convert", &input, &output]);
    assert!(result.status.success(), "{}", stderr(&result));
    let before = json(&dwa(&["info", "--map", &input, "--json"]));
    let after = json(&dwa(&["info", "--map", &output, "--json"]));
    assert_eq!(before, after);
    // An unknown output extension is bad input.
    let unknown = dir.join("out.xyz").to_string_lossy().into_owned();
    assert_bad_input(&dwa(&["convert", &input, &unknown]), "out.xyz");
}

/// Distinct colours in an image, to tell a drawing from a blank one.
fn colour_count(image: &image::RgbaImage) -> usize {
    image
        .pixels()
        .map(|pixel| pixel.0)
        .collect::<BTreeSet<[u8; 4]>>()
        .len()
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = test_dir("render");
    let path = open_map(&dir);
    let out = dir.join("shot.png");
    let out_arg = out.to_string_lossy().into_owned();
    let output = dwa(&[
        "render", "--map", &path, "--out", &out_arg, "--steps", "20", "--width", "160", "--height",
        "120",
    ]);
    assert!(
        output.status.success(),
        "render failed: {}",
        stderr(&output)
    );
    let image = image::open(&out).expect("a PNG was written").to_rgba8();
    assert_eq!(image.dimensions(), (160, 120));
    assert!(
        colour_count(&image) > 3,
        "the map, robot and candidates are drawn"
    );

    // Bad sizes and an unwritable file are bad input.
    assert_bad_input(
        &dwa(&["render", "--map", &path, "--out", &out_arg, "--width", "0"]),
        "--width",
    );
    let nowhere = dir.join("no-such-dir").join("shot.png");
    assert_bad_input(
        &dwa(&[
            "render",
            "--map",
            &path,
            "--out",
            &nowhere.to_string_lossy(),
        ]),
        "no-such-dir",
    );
}

#[test]
fn render_ui_writes_the_whole_window() {
    let dir = test_dir("render-ui");
    let path = open_map(&dir);
    let out = dir.join("window.png");
    let out_arg = out.to_string_lossy().into_owned();
    let output = dwa(&[
        "render", "--map", &path, "--out", &out_arg, "--steps", "10", "--width", "800", "--height",
        "500", "--ui",
    ]);
    assert!(
        output.status.success(),
        "render --ui failed: {}",
        stderr(&output)
    );
    let image = image::open(&out).expect("a PNG was written").to_rgba8();
    assert_eq!(image.dimensions(), (800, 500));
    // Panels, text and plots give far more colours than the canvas alone.
    assert!(
        colour_count(&image) > 50,
        "a whole window: {} colours",
        colour_count(&image)
    );
}

#[test]
fn render_ui_views_opens_the_teaching_views() {
    let dir = test_dir("render-ui-views");
    let path = open_map(&dir);
    let render = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let out_arg = out.to_string_lossy().into_owned();
        let mut arguments = vec![
            "render", "--map", &path, "--out", &out_arg, "--steps", "10", "--width", "1280",
            "--height", "800", "--ui",
        ];
        arguments.extend_from_slice(extra);
        let output = dwa(&arguments);
        assert!(
            output.status.success(),
            "render failed: {}",
            stderr(&output)
        );
        image::open(&out).expect("a PNG was written").to_rgba8()
    };
    let plain = render("plain.png", &[]);
    let views = render("views.png", &["--views"]);
    assert_eq!(plain.dimensions(), views.dimensions());
    let changed = plain
        .pixels()
        .zip(views.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > 1000,
        "--views changes the picture: {changed} pixels"
    );
    // `--views` belongs to the window picture.
    let out = dir.join("canvas.png").to_string_lossy().into_owned();
    let output = dwa(&["render", "--map", &path, "--out", &out, "--views"]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    let dir = test_dir("closed-stdout");
    let path = open_map(&dir);
    for arguments in [
        vec!["info", "--map", path.as_str()],
        vec!["experiment", "--map", path.as_str(), "--max-steps", "50"],
    ] {
        let mut child = Command::new(BIN)
            .args(&arguments)
            .env("XDG_RUNTIME_DIR", runtime_dir())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        // The reader goes away before anything is written (as `| head -0` would).
        drop(child.stdout.take());
        let output = child.wait_with_output().expect("the binary ends");
        assert!(
            output.status.success(),
            "{arguments:?}: {:?} {}",
            output.status.code(),
            stderr(&output)
        );
        assert!(!stderr(&output).contains("panicked"), "{}", stderr(&output));
    }
}

#[test]
fn footprint_flag_changes_the_robot_shape_in_every_form() {
    let dir = test_dir("footprint-flag");
    let path = open_map(&dir);
    let run = |footprint: &str| {
        let output = dwa(&[
            "run",
            "--map",
            &path,
            "--json",
            "--max-steps",
            "60",
            "--footprint",
            footprint,
        ]);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{footprint}: {}",
            stderr(&output)
        );
        json(&output)
    };
    let disc = run("disc");
    let square = run("rect:0.8,0.8");
    // The same square in the polygon and the RON forms gives the same bits.
    assert_eq!(run("polygon:0.4,0.4;-0.4,0.4;-0.4,-0.4;0.4,-0.4"), square);
    assert_eq!(
        run("Rectangle(length_m: 0.8, width_m: 0.8, center_offset_m: 0.0)"),
        square
    );
    let clearance = |value: &Value| value["min_clearance_m"].as_f64().expect("clearance");
    // Its corners reach 0.57 m from the centre, the disc 0.2 m: the square comes closer.
    assert!(
        clearance(&square) < clearance(&disc) - 0.1,
        "square {} vs disc {}",
        clearance(&square),
        clearance(&disc)
    );
    // The experiment takes the flag for all of its rows.
    let table = dwa(&[
        "experiment",
        "--map",
        &path,
        "--max-steps",
        "20",
        "--footprint",
        "rect:0.5,0.3",
    ]);
    assert_eq!(table.status.code(), Some(0), "{}", stderr(&table));
    for (bad, says) in [
        ("rect:0.5", "LENGTH,WIDTH"),
        ("polygon:0,0;1,0;0.2,0.2;0,1", "not convex"),
        ("hexagon", "not a footprint"),
    ] {
        let output = dwa(&["run", "--map", &path, "--footprint", bad]);
        assert_bad_input(&output, says);
        assert!(
            stderr(&output).contains("--footprint"),
            "{}",
            stderr(&output)
        );
    }
}

#[test]
fn guided_runs_report_their_guidance_and_bad_guidance_flags_exit_2() {
    let local = json(&dwa(&["run", "--map", "maps/u-trap.ron", "--json"]));
    assert_eq!(local["guided"], false);
    assert_eq!(local["outcome"], "stuck");
    let guided = json(&dwa(&[
        "run",
        "--map",
        "maps/u-trap.ron",
        "--guided",
        "--json",
    ]));
    assert_eq!(guided["guided"], true);
    assert_eq!(guided["outcome"], "reached");
    assert!(guided["replans"].is_u64() && guided["recoveries"].is_u64());

    // The log gains the guidance columns, and only for a guided run.
    let dir = test_dir("guided-log");
    let log = dir.join("guided.csv");
    let output = dwa(&[
        "run",
        "--map",
        "maps/u-trap.ron",
        "--guided",
        "--log",
        &log.display().to_string(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = fs::read_to_string(&log).expect("log");
    let header = text.lines().next().expect("header");
    assert!(
        header.ends_with("braked,local_goal_x_m,local_goal_y_m,path_to_go_m,recovery,replanned"),
        "{header}"
    );
    let plain = dir.join("local.csv");
    let output = dwa(&[
        "run",
        "--map",
        "maps/u-trap.ron",
        "--log",
        &plain.display().to_string(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = fs::read_to_string(&plain).expect("log");
    assert!(text.lines().next().expect("header").ends_with(",braked"));

    for (arguments, flag) in [
        (vec!["--guided", "--lookahead", "-1"], "--lookahead"),
        (vec!["--guided", "--inflation", "0"], "--inflation"),
        (vec!["--guided", "--path-weight", "-0.5"], "--path-weight"),
        (vec!["--guided", "--recovery", "maybe"], "--recovery"),
        (vec!["--lookahead", "2"], "--lookahead"),
    ] {
        let mut all = vec!["run", "--map", "maps/map1-dense.ron"];
        all.extend(arguments);
        assert_bad_input(&dwa(&all), flag);
    }
    // experiment takes the same switch; its table stays the paper's local planner without it.
    let table = json(&dwa(&[
        "experiment",
        "--map",
        "maps/u-trap.ron",
        "--guided",
        "--json",
    ]));
    let rows = table.as_array().expect("rows");
    assert!(rows.iter().all(|row| row["guided"] == true));
}
