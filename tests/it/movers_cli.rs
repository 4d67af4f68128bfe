//! The binary on maps with movers: `run --movers static|predict --json`, the mover columns of
//! `--log`, `convert`'s warning, and a bad mover refused with file, line and column.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_dwa-studio");
const CROSSING: &str = "maps/crossing.ron";

fn dwa(arguments: &[&str]) -> Output {
    Command::new(BIN)
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary starts")
}

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("movers-cli-tests")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("test dir");
    dir
}

fn run_json(arguments: &[&str]) -> Value {
    let output = dwa(arguments);
    assert!(
        output.status.success(),
        "{arguments:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("JSON")
}

#[test]
fn run_reports_the_mover_mode_and_clearance_on_a_map_with_movers() {
    for mode in ["static", "predict"] {
        let report = run_json(&["run", "--map", CROSSING, "--movers", mode, "--json"]);
        assert_eq!(report["movers"], mode);
        let clearance = report["min_mover_clearance_m"].as_f64().expect("a number");
        let outcome = report["outcome"].as_str().expect("an outcome");
        assert!(
            (outcome == "collided") == (clearance <= 0.0),
            "{mode}: {outcome} with mover clearance {clearance}"
        );
    }
    // Predict is the default.
    let default = run_json(&["run", "--map", CROSSING, "--json"]);
    let predict = run_json(&["run", "--map", CROSSING, "--movers", "predict", "--json"]);
    assert_eq!(default, predict);
}

#[test]
fn a_map_without_movers_keeps_its_json_keys() {
    let report = run_json(&[
        "run",
        "--map",
        "maps/corridor.ron",
        "--movers",
        "static",
        "--json",
    ]);
    let object = report.as_object().expect("an object");
    assert!(!object.contains_key("movers") && !object.contains_key("min_mover_clearance_m"));
    let other = run_json(&["run", "--map", "maps/corridor.ron", "--json"]);
    assert_eq!(report, other, "the switch changes nothing without movers");
}

#[test]
fn a_bad_movers_value_is_refused() {
    let output = dwa(&["run", "--map", CROSSING, "--movers", "ignore"]);
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn the_log_has_mover_columns_only_on_a_map_with_movers() {
    let dir = test_dir("log");
    let log = dir.join("run.csv");
    let log_arg = log.to_string_lossy().into_owned();
    let output = dwa(&[
        "run",
        "--map",
        CROSSING,
        "--max-steps",
        "20",
        "--log",
        &log_arg,
    ]);
    assert!(output.status.success());
    let text = fs::read_to_string(&log).expect("log written");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    for k in 1..=3 {
        for column in ["x_m", "y_m", "heading_rad", "seen"] {
            assert!(
                header.contains(&format!("mover_{k}_{column}").as_str()),
                "{header:?}"
            );
        }
    }
    let x = header
        .iter()
        .position(|&c| c == "mover_1_x_m")
        .expect("column");
    let first: Vec<&str> = lines.next().expect("a row").split(',').collect();
    assert_eq!(first.len(), header.len());
    // Mover 1 walks x = 4.0 (maps/crossing.ron).
    assert_eq!(first[x], "4");

    let plain = dir.join("plain.csv");
    let plain_arg = plain.to_string_lossy().into_owned();
    let output = dwa(&[
        "run",
        "--map",
        "maps/corridor.ron",
        "--max-steps",
        "5",
        "--log",
        &plain_arg,
    ]);
    assert!(output.status.success());
    let text = fs::read_to_string(&plain).expect("log written");
    assert!(!text.lines().next().expect("header").contains("mover"));
}

#[test]
fn convert_warns_when_the_format_cannot_hold_movers() {
    let dir = test_dir("convert");
    let yaml = dir.join("crossing.yaml");
    let output = dwa(&["convert", CROSSING, &yaml.to_string_lossy()]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.starts_with("warning: ") && stderr.contains("3 mover(s)") && stderr.contains("RON"),
        "{stderr}"
    );
    assert!(yaml.is_file() && dir.join("crossing.pgm").is_file());
    // RON keeps them, silently.
    let ron = dir.join("again.ron");
    let output = dwa(&["convert", CROSSING, &ron.to_string_lossy()]);
    assert!(output.status.success() && output.stderr.is_empty());
    assert!(fs::read_to_string(&ron)
        .expect("written")
        .contains("movers: ["));
}

#[test]
fn a_bad_mover_is_refused_with_file_line_and_column() {
    let dir = test_dir("bad");
    let map = dir.join("bad.ron");
    let text = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(CROSSING))
        .expect("crossing map")
        .replacen("speed_mps: 0.60", "speed_mps: -0.60", 1);
    fs::write(&map, &text).expect("write");
    let output = dwa(&["run", "--map", &map.to_string_lossy()]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    let line = 1 + text
        .lines()
        .position(|l| l.contains("speed_mps: -0.60"))
        .expect("the edited line");
    assert!(
        stderr.contains(&format!("bad.ron:{line}:")) && stderr.contains("mover 2: speed_mps"),
        "{stderr}"
    );
}

#[test]
fn experiment_runs_every_row_among_the_movers() {
    let rows = run_json(&[
        "experiment",
        "--map",
        CROSSING,
        "--movers",
        "static",
        "--json",
    ]);
    let rows = rows.as_array().expect("a list");
    assert_eq!(rows.len(), 6);
    for row in rows {
        assert_eq!(row["movers"], "static");
        assert!(row["min_mover_clearance_m"].is_number(), "{row}");
    }
}
