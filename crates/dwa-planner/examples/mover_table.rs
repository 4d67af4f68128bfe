//! Static vs predict among movers: for each named map (or every `.ron` map in a named
//! folder), the improved planner in both modes; prints a Markdown table of reached, collided
//! and the minimum clearance to a mover.
//!
//! ```text
//! python3 maps/make_maps.py crossings /tmp/crossings 100
//! cargo run --release -p dwa-planner --example mover_table -- \
//!     maps/crossing.ron maps/oncoming.ron maps/cluttered-movers.ron /tmp/crossings
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use dwa_planner::{load_map, FuzzySystem, Map, MoverPlanning, Outcome, Params, Run};

/// The maps of a file or of every `.ron` file in a folder, sorted by name.
fn maps_of(path: &Path) -> Result<Vec<Map>, String> {
    if !path.is_dir() {
        return load_map(path).map(|m| vec![m]).map_err(|e| e.to_string());
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|f| load_map(f).map_err(|e| e.to_string()))
        .collect()
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() {
        eprintln!("usage: mover_table MAP_OR_DIR...");
        return ExitCode::from(2);
    }
    println!(
        "| maps | mode | reached | collided | other | min mover clearance (m): min / median |"
    );
    println!("|---|---|---|---|---|---|");
    for arg in &args {
        let maps = match maps_of(Path::new(arg)) {
            Ok(maps) => maps,
            Err(error) => {
                eprintln!("{error}");
                return ExitCode::from(2);
            }
        };
        for planning in [MoverPlanning::Static, MoverPlanning::Predict] {
            let (mut reached, mut collided, mut other) = (0, 0, 0);
            let mut clearances = Vec::new();
            for map in &maps {
                let params = Params {
                    movers: planning,
                    ..Params::paper_improved()
                };
                let metrics = match Run::new(map, params, FuzzySystem::paper()) {
                    Ok(mut run) => run.run_to_end(),
                    Err(error) => {
                        eprintln!("{}: {error}", map.name);
                        return ExitCode::from(2);
                    }
                };
                match metrics.outcome {
                    Some(Outcome::Reached) => reached += 1,
                    Some(Outcome::Collided) => collided += 1,
                    _ => other += 1,
                }
                if let Some(c) = metrics.min_mover_clearance_m {
                    clearances.push(c);
                }
            }
            clearances.sort_by(f64::total_cmp);
            let (min, median) = match clearances.len() {
                0 => ("-".to_string(), "-".to_string()),
                n => (
                    format!("{:.3}", clearances[0]),
                    format!("{:.3}", clearances[n / 2]),
                ),
            };
            let name = if maps.len() == 1 {
                maps[0].name.clone()
            } else {
                format!("{arg} ({} maps)", maps.len())
            };
            println!(
                "| {name} | {} | {reached} | {collided} | {other} | {min} / {median} |",
                planning.as_str()
            );
        }
    }
    ExitCode::SUCCESS
}
