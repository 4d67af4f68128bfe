//! `dwa-studio batch`, `generate` and `sweep` as a user runs them: one CSV row per (map,
//! configuration) equal to single runs, the same bytes whatever `--jobs`, shards that
//! concatenate to the whole, and unreadable maps or configurations named with their place.

use std::fs;
use std::path::Path;

use serde_json::Value;

use super::cli::{dwa, json, stderr, stdout, test_dir, write};

/// Three generated 12 x 12 m maps in `dir/maps`; returns that folder.
fn map_set(dir: &Path) -> String {
    let maps = dir.join("maps");
    let out = dwa(&[
        "generate",
        "--kind",
        "random",
        "--count",
        "3",
        "--seed",
        "40",
        "--out",
        maps.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    maps.to_string_lossy().into_owned()
}

/// Two configurations, one of them with a lower step limit so that runs stay short.
fn configs(dir: &Path) -> String {
    write(
        dir,
        "configs.ron",
        r#"[
            (name: "improved", planner: "improved", max_steps: 600),
            (name: "fixed, 1.2/1.3", planner: "original", beta: 1.2, gamma: 1.3, max_steps: 600),
        ]"#,
    )
}

/// The CSV's rows split into fields (no field of these tests holds a quoted comma but the
/// configuration name, which is quoted).
fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|line| {
            let mut fields = Vec::new();
            let mut field = String::new();
            let mut quoted = false;
            for c in line.chars() {
                match c {
                    '"' => quoted = !quoted,
                    ',' if !quoted => fields.push(std::mem::take(&mut field)),
                    _ => field.push(c),
                }
            }
            fields.push(field);
            fields
        })
        .collect()
}

#[test]
fn batch_csv_has_one_row_per_map_and_configuration_equal_to_single_runs() {
    let dir = test_dir("batch-rows");
    let maps = map_set(&dir);
    let configs = configs(&dir);
    let csv = dir.join("runs.csv");
    let out = dwa(&[
        "batch",
        &maps,
        "--configs",
        &configs,
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let table = stdout(&out);
    assert!(
        table.contains("improved") && table.contains("95% interval"),
        "{table}"
    );
    let rows = csv_rows(&fs::read_to_string(&csv).unwrap());
    let header = &rows[0];
    assert_eq!(&header[..3], ["map", "config", "outcome"]);
    assert_eq!(rows.len(), 1 + 3 * 2);
    // Each row equals `run --json` of its map and configuration, number for number.
    for row in &rows[1..] {
        let mut arguments = vec![
            "run",
            "--json",
            "--map",
            row[0].as_str(),
            "--max-steps",
            "600",
        ];
        if row[1] == "fixed, 1.2/1.3" {
            arguments.extend(["--planner", "original", "--beta", "1.2", "--gamma", "1.3"]);
        }
        let single = json(&dwa(&arguments));
        for (key, field) in header.iter().zip(row).skip(2) {
            let Some(expected) = single.get(key) else {
                // Keys `run --json` leaves out (fixed weights of a fuzzy run, the error of
                // a run that ran) are empty fields.
                assert_eq!(field, "", "{key} is not in `run --json` but has a value");
                continue;
            };
            let same = match expected {
                Value::Number(n) => field.parse::<f64>().ok() == n.as_f64(),
                Value::String(s) => field == s,
                Value::Bool(b) => field == &b.to_string(),
                other => panic!("unexpected JSON value {other}"),
            };
            assert!(
                same,
                "{key}: CSV {field} vs run --json {expected} ({row:?})"
            );
        }
    }
}

#[test]
fn batch_bytes_do_not_depend_on_jobs_and_shards_concatenate_to_the_whole() {
    let dir = test_dir("batch-jobs");
    let maps = map_set(&dir);
    let configs = configs(&dir);
    let run = |name: &str, extra: &[&str]| {
        let csv = dir.join(name);
        let mut arguments = vec![
            "batch",
            &maps,
            "--configs",
            &configs,
            "--csv",
            csv.to_str().unwrap(),
        ];
        arguments.extend(extra);
        let out = dwa(&arguments);
        assert!(out.status.success(), "{}", stderr(&out));
        fs::read_to_string(&csv).unwrap()
    };
    let one = run("jobs1.csv", &["--jobs", "1"]);
    let two = run("jobs2.csv", &["--jobs", "2"]);
    assert_eq!(one, two);
    let mut joined = String::new();
    for k in 1..=4 {
        let part = run(&format!("shard{k}.csv"), &["--shard", &format!("{k}/4")]);
        let mut lines = part.lines();
        assert_eq!(
            lines.next(),
            one.lines().next(),
            "every shard has the header"
        );
        for line in lines {
            joined.push_str(line);
            joined.push('\n');
        }
    }
    let whole: String = one
        .lines()
        .skip(1)
        .map(|line| format!("{line}\n"))
        .collect();
    assert_eq!(joined, whole);
}

#[test]
fn an_unreadable_map_is_an_error_row_and_every_other_run_still_runs() {
    let dir = test_dir("batch-bad-map");
    let maps = map_set(&dir);
    let bad = write(
        &dir,
        "broken.ron",
        "(\n    name: \"broken\",\n    resolution: oops,\n)\n",
    );
    let csv = dir.join("runs.csv");
    let out = dwa(&[
        "batch",
        &maps,
        &bad,
        "--max-steps",
        "300",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("broken.ron:3"), "{}", stderr(&out));
    let rows = csv_rows(&fs::read_to_string(&csv).unwrap());
    assert_eq!(rows.len(), 1 + 4);
    let error_row = rows
        .iter()
        .find(|row| row[0].ends_with("broken.ron"))
        .unwrap();
    assert_eq!(error_row[2], "error");
    assert!(
        error_row.last().unwrap().contains("broken.ron:3"),
        "{error_row:?}"
    );
    let others = rows[1..].iter().filter(|row| row[2] != "error").count();
    assert_eq!(others, 3);
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["summaries"][0]["runs"], 3);
    assert_eq!(report["summaries"][0]["errors"], 1);
    assert_eq!(report["runs"].as_array().unwrap().len(), 4);
}

#[test]
fn a_bad_configurations_file_is_refused_at_its_line_and_column() {
    let dir = test_dir("batch-bad-configs");
    let maps = map_set(&dir);
    let bad = write(
        &dir,
        "configs.ron",
        "[\n    (name: \"a\", planner: \"improved\",\n     bta: 1.0),\n]\n",
    );
    let out = dwa(&["batch", &maps, "--configs", &bad]);
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert!(message.contains("configs.ron:3:"), "{message}");
    assert!(message.contains("bta"), "{message}");
    let both = dwa(&["batch", &maps, "--configs", &bad, "--beta", "1.0"]);
    assert_eq!(both.status.code(), Some(2));
    assert!(
        stderr(&both).contains("--beta cannot be combined"),
        "{}",
        stderr(&both)
    );
}

#[test]
fn generate_is_deterministic_and_writes_count_maps_of_each_kind() {
    let dir = test_dir("generate");
    for kind in ["random", "office", "maze", "corridor"] {
        let mut sets = Vec::new();
        for copy in ["a", "b"] {
            let out_dir = dir.join(format!("{kind}-{copy}"));
            let out = dwa(&[
                "generate",
                "--kind",
                kind,
                "--count",
                "2",
                "--seed",
                "9",
                "--out",
                out_dir.to_str().unwrap(),
            ]);
            assert!(out.status.success(), "{}", stderr(&out));
            let mut files: Vec<_> = fs::read_dir(&out_dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .collect();
            files.sort();
            assert_eq!(files.len(), 2, "{kind}");
            sets.push(
                files
                    .iter()
                    .map(|f| fs::read(f).unwrap())
                    .collect::<Vec<_>>(),
            );
        }
        assert_eq!(
            sets[0], sets[1],
            "{kind}: the same seed gave different maps"
        );
        assert_ne!(
            sets[0][0], sets[0][1],
            "{kind}: two seeds gave the same map"
        );
        let info = json(&dwa(&[
            "info",
            "--json",
            "--map",
            dir.join(format!("{kind}-a/{kind}-000.ron"))
                .to_str()
                .unwrap(),
        ]));
        assert!(info["obstacle_cells"].as_u64().unwrap() > 0, "{info}");
    }
    let bad = dwa(&[
        "generate",
        "--kind",
        "forest",
        "--count",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("forest"));
}

/// Pixels of exactly this colour in the PNG at `path`.
fn pixels_of(path: &Path, rgb: [u8; 3]) -> usize {
    let image = image::open(path).expect("a PNG").to_rgb8();
    image.pixels().filter(|p| p.0 == rgb).count()
}

const REACHED_GREEN: [u8; 3] = [46, 158, 91];
const STUCK_ORANGE: [u8; 3] = [232, 163, 61];

#[test]
fn sweep_cells_equal_single_runs_and_the_picture_shows_their_outcomes() {
    let dir = test_dir("sweep-one-map");
    let map = "maps/map1-dense.ron";
    let png = dir.join("sweep.png");
    let out = dwa(&[
        "sweep",
        "--map",
        map,
        "--beta",
        "0.6:1.2:0.3",
        "--gamma",
        "0:1:0.5",
        "--max-steps",
        "1200",
        "--out",
        png.to_str().unwrap(),
        "--json",
    ]);
    let report = json(&out);
    let cells = report["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 3 * 3);
    let mut outcomes = std::collections::BTreeSet::new();
    for cell in cells {
        let (beta, gamma) = (
            cell["beta"].as_f64().unwrap(),
            cell["gamma"].as_f64().unwrap(),
        );
        let single = json(&dwa(&[
            "run",
            "--json",
            "--map",
            map,
            "--planner",
            "original",
            "--beta",
            &beta.to_string(),
            "--gamma",
            &gamma.to_string(),
            "--max-steps",
            "1200",
        ]));
        assert_eq!(
            cell["outcome"], single["outcome"],
            "beta {beta} gamma {gamma}"
        );
        if single["outcome"] == "reached" {
            assert_eq!(cell["mean_steps"].as_f64(), single["steps"].as_f64());
        }
        outcomes.insert(single["outcome"].as_str().unwrap().to_string());
    }
    assert!(
        outcomes.contains("reached") && outcomes.contains("stuck"),
        "{outcomes:?}"
    );
    let improved = &report["improved"][0];
    assert!(
        improved["weights"].as_array().unwrap().len()
            == improved["steps"].as_u64().unwrap() as usize
    );
    // The picture: both outcomes' colours appear, as large cells.
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (1040, 780));
    assert!(pixels_of(&png, REACHED_GREEN) > 10_000);
    assert!(pixels_of(&png, STUCK_ORANGE) > 10_000);
}

#[test]
fn a_sweep_where_every_pair_reaches_draws_no_stuck_cell() {
    let dir = test_dir("sweep-all-reached");
    let png = dir.join("sweep.png");
    let out = dwa(&[
        "sweep",
        "--map",
        "maps/map1-dense.ron",
        "--beta",
        "0.5:1.5:0.5",
        "--gamma",
        "1.2:1.6:0.4",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("fixed pairs: 6/6 runs reached"),
        "{}",
        stdout(&out)
    );
    // The legend's swatch is the only orange left.
    assert!(pixels_of(&png, STUCK_ORANGE) < 1_000);
    assert!(pixels_of(&png, REACHED_GREEN) > 100_000);
}

#[test]
fn a_set_sweep_gives_success_rates_and_bad_axes_are_refused() {
    let dir = test_dir("sweep-set");
    let maps = map_set(&dir);
    let out = dwa(&[
        "sweep",
        "--maps",
        &maps,
        "--beta",
        "0.8:1.2:0.4",
        "--gamma",
        "0:1.2:1.2",
        "--json",
    ]);
    let report = json(&out);
    for cell in report["cells"].as_array().unwrap() {
        assert_eq!(cell["runs"], 3);
        let rate = cell["success_rate"].as_f64().unwrap();
        assert_eq!(rate, cell["reached"].as_f64().unwrap() / 3.0);
        assert!(cell.get("outcome").is_none());
    }
    assert_eq!(report["improved"].as_array().unwrap().len(), 3);
    for bad in ["2:0:0.1", "0:2", "0:2:0"] {
        let out = dwa(&["sweep", "--map", "maps/map1-dense.ron", "--beta", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
    }
    let outcome_on_set = dwa(&["sweep", "--maps", &maps, "--metric", "outcome"]);
    assert_eq!(outcome_on_set.status.code(), Some(2));
}
