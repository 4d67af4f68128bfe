//! The benchmark figures without the app: `cargo run --release -p dwa-planner --example
//! bench_report [-- --quick]` (the app's `dwa-studio bench [--json]` prints the same report).

use dwa_planner::bench::{run_benchmarks, BenchOptions};

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let options = if quick {
        BenchOptions::quick()
    } else {
        BenchOptions::full()
    };
    match run_benchmarks(&options) {
        Ok(report) => print!("{}", report.table()),
        Err(message) => {
            eprintln!("bench_report: error: {message}");
            std::process::exit(1);
        }
    }
}
