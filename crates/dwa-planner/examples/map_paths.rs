//! Runs the improved planner (and the original with the paper's first pair) on every shipped
//! map and prints the outcome and points along the path: how the maps were checked and how
//! Map 3's extra obstacles were placed on the improved planner's Map 2 path.
//!
//! `cargo run --release -p dwa-planner --example map_paths [MAP.ron]`

use std::path::PathBuf;

use dwa_planner::{load_map, FuzzySystem, Map, Params, Run};

fn run(map: &Map, params: Params) -> Option<Run> {
    let mut run = Run::from_parts(
        map.grid.clone(),
        map.start,
        map.goal,
        params,
        FuzzySystem::paper(),
    )
    .ok()?;
    run.run_to_end();
    Some(run)
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../maps");
    let mut paths: Vec<PathBuf> = match std::env::args().nth(1) {
        Some(p) => vec![PathBuf::from(p)],
        None => std::fs::read_dir(&dir)
            .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default(),
    };
    paths.retain(|p| p.extension().is_some_and(|e| e == "ron"));
    paths.sort();
    for path in paths {
        let map = match load_map(&path) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        for (label, params) in [
            ("improved", Params::paper_improved()),
            ("original 0.8/0.3", Params::paper_original(0.8, 0.3)),
        ] {
            let Some(run) = run(&map, params) else {
                continue;
            };
            let m = run.metrics();
            let trail = run.trail();
            let samples: Vec<String> = (1..=9)
                .map(|k| {
                    let p = trail[(trail.len() - 1) * k / 10];
                    format!("({:.2}, {:.2})", p.x, p.y)
                })
                .collect();
            println!(
                "{:<18} {:<17} {:>8} steps {:>5} length {:5.2} m min clearance {:5.3} m",
                path.file_name()
                    .map_or(String::new(), |n| n.to_string_lossy().into_owned()),
                label,
                m.outcome.map_or("running".to_string(), |o| o.to_string()),
                m.steps,
                m.path_length_m,
                m.min_clearance_m,
            );
            if label == "improved" {
                println!("    path at 10..90 %: {}", samples.join(" "));
            }
        }
    }
}
