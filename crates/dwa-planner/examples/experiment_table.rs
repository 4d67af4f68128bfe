//! The paper's comparison table (Tables 5–6 layout) on one map, headless:
//!
//! ```text
//! cargo run --release -p dwa-planner --example experiment_table -- maps/map1-dense.ron
//! ```
//!
//! Rows: the original DWA with each fixed (β, γ) pair of the paper, then the improved DWA;
//! a run that does not reach the goal shows its outcome and "/" for the paper's columns.

use std::path::PathBuf;
use std::process::ExitCode;

use dwa_planner::{load_map, try_experiment, FuzzySystem, Outcome, Params};

fn main() -> ExitCode {
    let path = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("maps/map1-dense.ron"));
    let map = match load_map(&path) {
        Ok(map) => map,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    println!("{} ({})", map.name, path.display());
    println!(
        "{:<18} {:<9} {:>6} {:>10} {:>15} {:>10} {:>11} {:>12} {:>9}",
        "planner",
        "outcome",
        "steps",
        "path (m)",
        "min clear. (m)",
        "v mean",
        "mean |dv|",
        "dv flips/100",
        "turn (rad)"
    );
    let rows = match try_experiment(&map, &Params::paper_improved(), &FuzzySystem::paper()) {
        Ok(rows) => rows,
        Err(error) => {
            eprintln!("experiment_table: invalid {error}");
            std::process::exit(1);
        }
    };
    for row in rows {
        let m = row.metrics;
        let outcome = m.outcome.map_or("-".to_string(), |o| o.to_string());
        let label = match (row.beta, row.gamma) {
            (Some(b), Some(g)) => format!("β={b}, γ={g}"),
            _ => row.label.clone(),
        };
        if m.outcome == Some(Outcome::Reached) {
            println!(
                "{:<18} {:<9} {:>6} {:>10.2} {:>15.3} {:>10.3} {:>11.4} {:>12.2} {:>9.2}",
                label,
                outcome,
                m.steps,
                m.path_length_m,
                m.min_clearance_m,
                m.mean_speed_mps,
                m.mean_abs_dv,
                m.accel_sign_changes_per_100,
                m.total_turn_rad
            );
        } else {
            println!(
                "{:<18} {:<9} {:>6} {:>10} {:>15.3} {:>10.3} {:>11.4} {:>12.2} {:>9.2}   (after {} steps, {:.2} m)",
                label,
                outcome,
                "/",
                "/",
                m.min_clearance_m,
                m.mean_speed_mps,
                m.mean_abs_dv,
                m.accel_sign_changes_per_100,
                m.total_turn_rad,
                m.steps,
                m.path_length_m
            );
        }
    }
    ExitCode::SUCCESS
}
