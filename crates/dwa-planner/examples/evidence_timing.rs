//! The two all-core figures of the benchmark report alone, `batch_runs_per_s` and
//! `sweep_map1_s`, for A/B comparisons of batch and sweep changes:
//! `cargo run --release -p dwa-planner --example evidence_timing [-- --quick]`.

use dwa_planner::bench::{evidence_figures, map1, BenchOptions};

fn main() {
    let options = if std::env::args().any(|a| a == "--quick") {
        BenchOptions::quick()
    } else {
        BenchOptions::full()
    };
    let mut notes = Vec::new();
    match evidence_figures(&options, &map1(), &mut notes) {
        Ok((runs_per_s, sweep_s)) => {
            println!("batch_runs_per_s  {runs_per_s:.1}");
            println!("sweep_map1_s      {sweep_s:.3}");
            for note in notes {
                println!("  {note}");
            }
        }
        Err(error) => {
            eprintln!("evidence_timing: {error}");
            std::process::exit(1);
        }
    }
}
