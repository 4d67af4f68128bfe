//! Reliability of the `dwa-studio` binary: every way a map file can
//! be wrong, and every bad flag value, is one line on stderr naming the file (and line and
//! column where there is one) or the flag, with exit code 2 and never a panic; `convert`
//! saves atomically (read-only folder, full disk, crash); and `soak` runs clean and fails on
//! what it must.
//!
//! Each test writes its files into its own folder under cargo's target tmp dir.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

const BIN: &str = env!("CARGO_BIN_EXE_dwa-studio");

/// Runs the binary with a backtrace requested, so that a panic could not hide.
fn dwa(arguments: &[&str]) -> Output {
    Command::new(BIN)
        .args(arguments)
        .env("RUST_BACKTRACE", "1")
        .env("XDG_RUNTIME_DIR", runtime_dir())
        .output()
        .expect("the binary starts")
}

/// A private runtime dir (mode 0700), so that no library warns about a missing one.
fn runtime_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        use std::os::unix::fs::PermissionsExt;
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("reliability-cli-xdg");
        fs::create_dir_all(&dir).expect("runtime dir");
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o700)).expect("chmod 0700");
        dir
    })
}

/// A fresh folder for one test (made writable and emptied first).
fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("reliability-cli")
        .join(name);
    make_writable(&dir);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("tmp dir");
    dir
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Exit code 2, exactly one line on stderr that mentions every one of `mentions`, and no
/// sign of a panic.
fn assert_bad_input(case: &str, output: &Output, mentions: &[&str]) {
    let message = stderr(output);
    assert!(
        !message.contains("panicked") && !message.contains("stack backtrace"),
        "{case}: a panic: {message}"
    );
    assert_eq!(
        output.status.code(),
        Some(2),
        "{case}: exit code 2 expected; stderr: {message}"
    );
    assert_eq!(
        message.trim_end().lines().count(),
        1,
        "{case}: one line expected: {message:?}"
    );
    assert!(
        message.starts_with("dwa-studio: error: "),
        "{case}: {message}"
    );
    for wanted in mentions {
        assert!(
            message.contains(wanted),
            "{case}: should mention {wanted:?}: {message}"
        );
    }
    assert!(stdout(output).is_empty(), "{case}: nothing on stdout");
}

/// A small valid map (line numbers in the cases refer to it).
const GOOD: &str = r#"(
    name: "good",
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

/// Where the message must point: `None` for no place, `Some((line, None))` for a line with
/// or without a column, `Some((line, Some(column)))` for both.
type Place = Option<(usize, Option<usize>)>;

/// The bad map files: (case, file name, bytes, place, a word the message must contain).
fn bad_maps() -> Vec<(&'static str, &'static str, Vec<u8>, Place, &'static str)> {
    let s = |from: &str, to: &str| {
        let text = GOOD.replacen(from, to, 1);
        assert_ne!(text, GOOD, "{from}");
        text.into_bytes()
    };
    let wide = format!(
        "(resolution: 1.0, start: (x: 0.5, y: 0.5), goal: (x: 1.5, y: 0.5),\n cells: [\"{}\"])",
        ".".repeat(4097)
    );
    let movingai = "type octile\nheight 2\nwidth 3\nmap\n...\n.?.\n";
    vec![
        (
            "syntax error",
            "syntax.ron",
            s("(x: 1.75, y: 1.25)", "(x: 1.75 y: 1.25)"),
            Some((6, Some(0))),
            "",
        ),
        (
            "ragged rows",
            "ragged.ron",
            s("\".#..\"", "\".#.\""),
            Some((9, None)),
            "same length",
        ),
        (
            "start outside",
            "start-outside.ron",
            s("x: 0.75, y: 0.25", "x: 5.0, y: 0.25"),
            Some((5, None)),
            "outside",
        ),
        (
            "goal outside",
            "goal-outside.ron",
            s("x: 1.75, y: 1.25", "x: 1.75, y: -1.25"),
            Some((6, None)),
            "outside",
        ),
        (
            "start in an obstacle",
            "start-in-obstacle.ron",
            s("x: 0.75, y: 0.25", "x: 0.75, y: 0.75"),
            Some((5, None)),
            "obstacle",
        ),
        (
            "unknown character",
            "unknown-char.ron",
            s("\".#..\"", "\".#x.\""),
            Some((9, Some(12))),
            "'x'",
        ),
        ("empty file", "empty.ron", Vec::new(), None, "empty"),
        (
            "binary file",
            "binary.ron",
            vec![0x28, 0xff, 0xfe, 0x00, 0x89, 0x50, 0x4e, 0x47],
            Some((1, Some(0))),
            "binary",
        ),
        ("too large", "too-large.ron", wide.into_bytes(), Some((2, None)), "4097 x 1"),
        (
            "zero resolution",
            "zero-resolution.ron",
            s("resolution: 0.5", "resolution: 0.0"),
            Some((3, None)),
            "resolution",
        ),
        (
            "NaN resolution",
            "nan-resolution.ron",
            s("resolution: 0.5", "resolution: NaN"),
            Some((3, None)),
            "resolution",
        ),
        (
            "MovingAI unknown cell",
            "bad-cell.map",
            movingai.as_bytes().to_vec(),
            Some((6, Some(2))),
            "'?'",
        ),
        (
            "broken PNG",
            "broken.png",
            b"\x89PNG\r\n\x1a\nbroken".to_vec(),
            None,
            "PNG",
        ),
        (
            "YAML without its image",
            "no-image.yaml",
            b"image: nowhere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n".to_vec(),
            Some((1, None)),
            "its image nowhere.pgm",
        ),
        (
            "unsupported extension",
            "map.txt",
            GOOD.as_bytes().to_vec(),
            None,
            "format",
        ),
    ]
}

/// `info --map F` and `run --map F` (and `experiment`, `render`, `convert` and the app launch,
/// which load the map first) refuse each bad file the same way.
#[test]
fn every_bad_map_file_is_one_line_with_file_line_and_column_and_exit_2() {
    let dir = test_dir("bad-maps");
    let out = dir.join("out.ron").display().to_string();
    for (case, name, bytes, place, says) in bad_maps() {
        let path = dir.join(name);
        fs::write(&path, &bytes).expect("write case");
        let file = path.display().to_string();
        // The file the user named is named first (a YAML's image is named in the message).
        let mut mentions = vec![name, says];
        let located = match place {
            None => String::new(),
            Some((line, None)) => format!("{file}:{line}:"),
            // Column 0 stands for "some column": the parser decides where it stops.
            Some((line, Some(0))) => format!("{file}:{line}:"),
            Some((line, Some(column))) => format!("{file}:{line}:{column}: "),
        };
        if !located.is_empty() {
            mentions.push(&located);
        }
        let commands: Vec<Vec<&str>> = vec![
            vec!["info", "--map", &file],
            vec!["info", "--map", &file, "--json"],
            vec!["run", "--map", &file],
            vec!["run", "--map", &file, "--json", "--planner", "original"],
            vec!["experiment", "--map", &file],
            vec!["convert", &file, &out],
            vec![&file],
        ];
        for arguments in &commands {
            let output = dwa(arguments);
            assert_bad_input(&format!("{case}: {arguments:?}"), &output, &mentions);
            if let Some((_, Some(0))) = place {
                // A line and a column, whatever the column is.
                let message = stderr(&output);
                let after = &message[message.find(&located).expect("located") + located.len()..];
                let column: String = after.chars().take_while(|c| c.is_ascii_digit()).collect();
                assert!(
                    column.parse::<usize>().is_ok_and(|c| c >= 1),
                    "{case}: a column after {located}: {message}"
                );
            }
        }
    }
    // Nothing was written by the failed conversions.
    assert!(!dir.join("out.ron").exists());
    // A missing file and a directory.
    let missing = dir.join("no such map.ron").display().to_string();
    for command in ["info", "run"] {
        assert_bad_input(
            "missing",
            &dwa(&[command, "--map", &missing]),
            &["no such map.ron", "not found"],
        );
    }
    let folder = dir.join("folder.ron");
    fs::create_dir_all(&folder).expect("mkdir");
    let folder = folder.display().to_string();
    assert_bad_input(
        "directory",
        &dwa(&["info", "--map", &folder]),
        &["folder.ron", "directory"],
    );
}

#[test]
fn bad_flag_values_name_the_flag_with_exit_2() {
    let dir = test_dir("bad-flags");
    let map = dir.join("good.ron");
    fs::write(&map, GOOD).expect("write");
    let map = map.display().to_string();
    let png = dir.join("light.png");
    image::GrayImage::from_pixel(40, 40, image::Luma([255]))
        .save(&png)
        .expect("png");
    let png = png.display().to_string();
    let run = |extra: &[&str]| {
        let mut arguments = vec!["run", "--map", map.as_str()];
        arguments.extend_from_slice(extra);
        dwa(&arguments)
    };
    let cases: Vec<(&[&str], &str)> = vec![
        (&["--beta", "NaN"], "--beta"),
        (&["--beta", "inf"], "--beta"),
        (&["--beta", "-0.5"], "--beta"),
        (&["--beta", ""], "--beta"),
        (&["--gamma", "nan"], "--gamma"),
        (&["--alpha", "-inf"], "--alpha"),
        (&["--theta", "1e400"], "--theta"),
        (&["--max-steps", "0"], "--max-steps"),
        (&["--max-steps", "-5"], "--max-steps"),
        (&["--max-steps", "1.5"], "--max-steps"),
        (&["--max-steps", "99999999999999999999999"], "--max-steps"),
        (&["--sensor-range", "-1"], "--sensor-range"),
        (&["--sensor-range", "0"], "--sensor-range"),
        (&["--sensor-range", "NaN"], "--sensor-range"),
        (&["--sensor-range", "inf"], "--sensor-range"),
        (&["--start", "1,2,NaN"], "--start"),
        (&["--start", "1,2"], "--start"),
        (&["--goal", "inf,1"], "--goal"),
        (&["--goal", "1;1"], "--goal"),
        (&["--planner", "best"], "--planner"),
        (&["--log"], "--log"),
    ];
    for (extra, flag) in cases {
        assert_bad_input(&format!("run {extra:?}"), &run(extra), &[flag]);
    }
    // --resolution for formats without one of their own.
    for bad in ["0", "-0.05", "NaN", "inf"] {
        assert_bad_input(
            &format!("--resolution {bad}"),
            &dwa(&["info", "--map", &png, "--resolution", bad]),
            &["--resolution"],
        );
    }
    // Overrides that put the start or goal off the map are refused as the file's error.
    for (flag, value) in [("--start", "50,50,0"), ("--goal", "-3,1")] {
        assert_bad_input(
            &format!("{flag} {value}"),
            &run(&[flag, value]),
            &["good.ron", "outside", "--start/--goal"],
        );
    }
    // soak flags.
    assert_bad_input(
        "soak --maps 0",
        &dwa(&["soak", "--maps", "0", "--seed", "1"]),
        &["--maps"],
    );
    assert_bad_input(
        "soak --seed -1",
        &dwa(&["soak", "--maps", "1", "--seed", "-1"]),
        &["--seed"],
    );
    // Negative counts name their flag (not "unexpected argument '-5'").
    for (arguments, flag) in [
        (vec!["soak", "--maps", "-1", "--seed", "1"], "--maps"),
        (
            vec!["soak", "--maps", "1", "--seed", "1", "--max-steps", "-3"],
            "--max-steps",
        ),
        (
            vec!["experiment", "--map", map.as_str(), "--max-steps", "-3"],
            "--max-steps",
        ),
        (
            vec![
                "render",
                "--map",
                map.as_str(),
                "--out",
                "x.png",
                "--steps",
                "-1",
            ],
            "--steps",
        ),
        (
            vec![
                "render",
                "--map",
                map.as_str(),
                "--out",
                "x.png",
                "--width",
                "-8",
            ],
            "--width",
        ),
    ] {
        assert_bad_input(&format!("{arguments:?}"), &dwa(&arguments), &[flag]);
    }
    // A --log file that cannot be written is bad input naming it, not a panic.
    let log = dir.join("no/such/dir/run.csv").display().to_string();
    assert_bad_input("--log", &run(&["--log", &log]), &["run.csv"]);
}

// ---------------------------------------------------------------------------------------
// Atomic save through `convert`
// ---------------------------------------------------------------------------------------

/// A map big enough (about 20 kB of RON) that a 4 KiB write limit bites mid-file.
fn big_map_ron() -> String {
    let row = ".".repeat(200);
    let rows: String = (0..100).map(|_| format!("        \"{row}\",\n")).collect();
    format!(
        "(\n    name: \"big\",\n    resolution: 0.1,\n    start: (x: 1.0, y: 1.0),\n    \
         goal: (x: 15.0, y: 8.0),\n    cells: [\n{rows}    ],\n)\n"
    )
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn make_writable(dir: &Path) {
    use std::os::unix::fs::PermissionsExt;
    if dir.exists() {
        let _ = Command::new("chattr").arg("-i").arg(dir).output();
        let _ = fs::set_permissions(dir, fs::Permissions::from_mode(0o755));
    }
}

/// Mode 0555, and the immutable attribute where permission bits do not bind (root).
fn make_read_only(dir: &Path) {
    use std::os::unix::fs::PermissionsExt;
    fs::set_permissions(dir, fs::Permissions::from_mode(0o555)).expect("chmod");
    let probe = dir.join(".probe");
    if fs::write(&probe, b"").is_ok() {
        let _ = fs::remove_file(&probe);
        let status = Command::new("chattr").arg("+i").arg(dir).status();
        assert!(
            matches!(status, Ok(s) if s.success()) && fs::write(&probe, b"").is_err(),
            "cannot make {} read-only here",
            dir.display()
        );
    }
}

#[test]
fn convert_into_a_read_only_folder_fails_cleanly_and_keeps_the_old_file() {
    let dir = test_dir("convert-readonly");
    let input = dir.join("big.ron");
    fs::write(&input, big_map_ron()).expect("write");
    let out_dir = dir.join("out");
    fs::create_dir_all(&out_dir).expect("mkdir");
    let target = out_dir.join("map.ron");
    fs::write(&target, GOOD).expect("old file");
    make_read_only(&out_dir);
    let output = dwa(&[
        "convert",
        &input.display().to_string(),
        &target.display().to_string(),
    ]);
    make_writable(&out_dir);
    assert_bad_input("read-only", &output, &["map.ron"]);
    assert_eq!(
        fs::read_to_string(&target).expect("read"),
        GOOD,
        "untouched"
    );
    assert_eq!(
        names(&out_dir),
        vec!["map.ron".to_string()],
        "no temporary left"
    );
}

/// `convert` in a child shell whose file size is limited to 4 KiB; with SIGXFSZ ignored the
/// write fails (as on a full disk), without it the process is killed mid-write (a crash).
fn convert_limited(input: &Path, target: &Path, ignore_signal: bool) -> Output {
    let trap = if ignore_signal { "trap '' XFSZ; " } else { "" };
    Command::new("bash")
        .arg("-c")
        .arg(format!(
            "{trap}ulimit -c 0; ulimit -f 4; exec \"$0\" \"$@\""
        ))
        .arg(BIN)
        .arg("convert")
        .arg(input)
        .arg(target)
        .env("RUST_BACKTRACE", "1")
        .env("XDG_RUNTIME_DIR", runtime_dir())
        .output()
        .expect("bash runs")
}

#[test]
fn convert_on_a_full_disk_fails_cleanly_and_keeps_the_old_file() {
    let dir = test_dir("convert-full");
    let input = dir.join("big.ron");
    fs::write(&input, big_map_ron()).expect("write");
    let out_dir = dir.join("out");
    fs::create_dir_all(&out_dir).expect("mkdir");
    for name in ["map.ron", "map.yaml"] {
        let target = out_dir.join(name);
        // The old map, in the target's format.
        let good = dir.join("good.ron");
        fs::write(&good, GOOD).expect("write");
        let first = dwa(&[
            "convert",
            &good.display().to_string(),
            &target.display().to_string(),
        ]);
        assert!(first.status.success(), "{}", stderr(&first));
        let before_names = names(&out_dir);
        let before: Vec<Vec<u8>> = before_names
            .iter()
            .map(|n| fs::read(out_dir.join(n)).expect("read"))
            .collect();
        let output = convert_limited(&input, &target, true);
        let stem = name.split('.').next().expect("stem");
        assert_bad_input(&format!("full disk {name}"), &output, &[stem, "too large"]);
        assert_eq!(names(&out_dir), before_names, "{name}: no temporary left");
        for (n, old) in before_names.iter().zip(&before) {
            assert_eq!(&fs::read(out_dir.join(n)).expect("read"), old, "{n}");
        }
        // Still loads as the old map.
        let info = dwa(&["info", "--map", &target.display().to_string(), "--json"]);
        assert!(info.status.success(), "{}", stderr(&info));
        assert!(stdout(&info).contains("\"width\": 4"), "{}", stdout(&info));
    }
}

#[test]
fn convert_killed_mid_write_leaves_the_old_file_whole() {
    let dir = test_dir("convert-crash");
    let input = dir.join("big.ron");
    fs::write(&input, big_map_ron()).expect("write");
    let target = dir.join("map.ron");
    fs::write(&target, GOOD).expect("old");
    let output = convert_limited(&input, &target, false);
    assert_eq!(
        output.status.code(),
        None,
        "killed by a signal: {}",
        stderr(&output)
    );
    assert_eq!(fs::read_to_string(&target).expect("read"), GOOD);
    let info = dwa(&["info", "--map", &target.display().to_string()]);
    assert!(info.status.success(), "{}", stderr(&info));
}

// ---------------------------------------------------------------------------------------
// Soak
// ---------------------------------------------------------------------------------------

#[test]
fn a_short_soak_runs_clean_and_counts_outcomes() {
    let output = dwa(&["soak", "--maps", "4", "--seed", "11", "--max-steps", "300"]);
    let out = stdout(&output);
    assert!(output.status.success(), "{out}\n{}", stderr(&output));
    assert!(
        out.contains("4 maps from seed 11 and 0 named, 16 runs"),
        "{out}"
    );
    assert!(out.contains("violations: 0"), "{out}");
    // Each planner's counts add up to its four runs, local and guided.
    for planner in ["improved", "original", "guided improved", "guided original"] {
        let line = out
            .lines()
            .find(|l| l.starts_with(planner))
            .unwrap_or_else(|| panic!("a line for {planner}: {out}"));
        let total: usize = line
            .split_whitespace()
            .filter_map(|w| w.parse::<usize>().ok())
            .sum();
        assert_eq!(total, 4, "{line}");
    }
}

/// A violation found by the soak (here put in on purpose by the hidden `--inject-fault`)
/// exits 1, counts it, and names the run and the cycle in the report.
#[test]
fn a_soak_violation_exits_1_with_the_report_lines() {
    for (fault, says) in [
        ("window", "cycle 0: chosen (v, ω)"),
        ("nan", "cycle 0: clearance_m is NaN"),
        ("panic", "panic: fault injected by --inject-fault panic"),
    ] {
        let output = dwa(&[
            "soak",
            "--maps",
            "2",
            "--seed",
            "5",
            "--max-steps",
            "40",
            "--inject-fault",
            fault,
        ]);
        let out = stdout(&output);
        let err = stderr(&output);
        assert_eq!(output.status.code(), Some(1), "{fault}: {out}{err}");
        let count: usize = out
            .lines()
            .find_map(|line| line.strip_prefix("violations: "))
            .and_then(|n| n.trim().parse().ok())
            .unwrap_or_else(|| panic!("{fault}: a violation count: {out}"));
        assert!(count >= 1, "{fault}: {out}");
        // Every violation is a line naming map 0's improved run (fewer than 5: all shown),
        // and no other run failed.
        let lines: Vec<&str> = out
            .lines()
            .filter(|line| line.starts_with("  map "))
            .collect();
        assert_eq!(lines.len(), count, "{fault}: {out}");
        assert!(
            lines
                .iter()
                .all(|line| line.starts_with("  map 0 (improved): ")),
            "{fault}: {out}"
        );
        assert!(
            lines.iter().any(|line| line.contains(says)),
            "{fault}: {out}"
        );
        assert!(
            err.contains(&format!("soak failed: {count} violations in 1 of 8 runs")),
            "{fault}: {err}"
        );
    }
    // The flag is hidden from --help.
    let help = stdout(&dwa(&["soak", "--help"]));
    assert!(!help.contains("inject"), "{help}");
}

/// `run --log FILE` that cannot be written fails before the run, with exit 2 naming the
/// file; a good one gets the whole CSV, written through a temporary file.
#[test]
fn run_log_into_a_missing_or_read_only_folder_fails_fast_naming_the_file() {
    let dir = test_dir("run-log");
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/map1-dense.ron");
    let map = map.display().to_string();
    let missing = dir.join("no such folder").join("run.csv");
    let output = dwa(&[
        "run",
        "--map",
        &map,
        "--log",
        &missing.display().to_string(),
    ]);
    assert_bad_input(
        "missing folder",
        &output,
        &["no such folder/run.csv", "cannot create"],
    );
    let folder = dir.join("folder.csv");
    fs::create_dir_all(&folder).expect("mkdir");
    let output = dwa(&["run", "--map", &map, "--log", &folder.display().to_string()]);
    assert_bad_input("a folder", &output, &["folder.csv", "folder"]);

    // A read-only folder with an old log: refused, the old log kept whole, no probe left.
    let locked = dir.join("locked");
    fs::create_dir_all(&locked).expect("mkdir");
    let old_log = locked.join("run.csv");
    fs::write(&old_log, "old\n").expect("old log");
    make_read_only(&locked);
    let output = dwa(&[
        "run",
        "--map",
        &map,
        "--log",
        &old_log.display().to_string(),
    ]);
    let before = names(&locked);
    make_writable(&locked);
    assert_bad_input("read-only folder", &output, &["locked/run.csv"]);
    assert_eq!(
        before,
        vec!["run.csv".to_string()],
        "nothing left beside it"
    );
    assert_eq!(fs::read_to_string(&old_log).expect("read"), "old\n");

    // A good path: the report on stdout and a CSV with a header and one row per cycle.
    let log = dir.join("run.csv");
    let output = dwa(&["run", "--map", &map, "--log", &log.display().to_string()]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let steps: usize = stdout(&output)
        .lines()
        .find_map(|line| line.strip_prefix("steps"))
        .and_then(|n| n.trim().parse().ok())
        .expect("steps in the report");
    let csv = fs::read_to_string(&log).expect("the log");
    assert_eq!(csv.lines().count(), steps + 1, "header + one row per cycle");
    assert_eq!(names(&dir), vec!["folder.csv", "locked", "run.csv"]);
}

/// CI runs a short soak of the binary.
#[test]
fn ci_runs_a_short_soak() {
    let script = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(".ci/run"))
        .expect(".ci/run exists");
    let line = script
        .lines()
        .find(|l| !l.trim_start().starts_with('#') && l.contains(" soak --maps"))
        .unwrap_or_else(|| panic!(".ci/run has no soak line"));
    let maps: usize = line
        .split("--maps")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("a map count in {line:?}"));
    assert!((1..=200).contains(&maps), "a short soak: {line}");
    assert!(line.contains("--seed"), "{line}");
}

// ---------------------------------------------------------------------------------------
// The app's state: bad files leave a notice and keep the map; autosave failures are quiet
// ---------------------------------------------------------------------------------------

/// Opening each bad file in the app leaves one dismissable error notice that names the file
/// (with line and column where there is one) and keeps the current map and its run.
#[test]
fn the_app_keeps_its_map_and_shows_one_notice_for_each_bad_file() {
    use dwa_studio::app::notices::Level;
    use dwa_studio::app::AppState;

    let dir = test_dir("app-open");
    let mut state = AppState::new(dwa_planner::builtin_map1(), None);
    let before = state.map.clone();
    for (case, name, bytes, place, _) in bad_maps() {
        let path = dir.join(name);
        fs::write(&path, &bytes).expect("write case");
        state.open_path(&path);
        assert_eq!(state.map, before, "{case}: the map is kept");
        assert_eq!(state.run.start(), before.start, "{case}: the run is kept");
        assert!(!state.dirty, "{case}");
        let notices = state.notices.items();
        assert_eq!(notices.len(), 1, "{case}: one notice: {notices:?}");
        assert_eq!(notices[0].level, Level::Error, "{case}");
        let text = &notices[0].text;
        assert!(!text.contains('\n'), "{case}: {text:?}");
        if !name.ends_with(".yaml") {
            assert!(text.contains(name), "{case}: {text}");
        }
        if let Some((line, _)) = place {
            let file = path.display().to_string();
            assert!(text.contains(&format!("{file}:{line}:")), "{case}: {text}");
        }
        state.notices.dismiss(0);
        assert!(state.notices.items().is_empty(), "{case}: dismissed");
    }
    // A good file after all that opens.
    let good = dir.join("good.ron");
    fs::write(&good, GOOD).expect("write");
    state.open_path(&good);
    assert_eq!(state.map.grid.width(), 4);
    assert!(!state.notices.has_error());
}

/// Autosave into a folder that cannot be written reports once (then stays quiet, not a
/// notice every five seconds), and starts working again when the folder does.
#[test]
fn autosave_failures_are_reported_once_and_recover() {
    use dwa_studio::app::recovery::Recovery;

    let dir = test_dir("autosave");
    let recovery_dir = dir.join("config");
    fs::create_dir_all(&recovery_dir).expect("mkdir");
    let mut recovery = Recovery::in_dir(recovery_dir.clone());
    let map = dwa_planner::builtin_map1();
    make_read_only(&recovery_dir);
    let first = recovery.write(&map, None);
    let second = recovery.write(&map, None);
    make_writable(&recovery_dir);
    let message = first.expect_err("the first failure is reported");
    assert!(message.contains("autosave failed"), "{message}");
    assert!(message.contains("recovery"), "names the file: {message}");
    assert_eq!(second, Ok(()), "later failures are quiet");
    assert!(
        recovery.find().is_none(),
        "nothing half-written was left to offer"
    );
    assert_eq!(
        names(&recovery_dir),
        Vec::<String>::new(),
        "no temporary left"
    );
    // The folder is writable again: the next autosave works and can be restored.
    let origin = dir.join("mine.ron");
    recovery
        .write(&map, Some(&origin))
        .expect("autosave works again");
    let found = recovery.find().expect("offered");
    assert_eq!(found.origin.as_deref(), Some(origin.as_path()));
    assert_eq!(recovery.load().expect("restores").grid, map.grid);
    // A recovery file damaged by something else is refused with its name, not a panic.
    fs::write(recovery.map_path(), b"(\0garbage").expect("damage");
    let error = recovery.load().expect_err("damaged");
    assert!(error.contains("recovery.ron"), "{error}");
    recovery.remove();
    assert!(recovery.find().is_none());
}
