//! Writes the paper's fuzzy system as a fuzzylite `.fll` file, and optionally the crate's
//! outputs on a grid, so that the file can be checked in fuzzylite or QtFuzzyLite.
//!
//! `cargo run -p dwa-planner --example fuzzy_fll_export -- paper.fll [grid.csv]`
//!
//! `grid.csv` has the columns `d_o,d_g,beta,gamma,theta` on a 21 × 21 grid of the input ranges.

use dwa_planner::FuzzySystem;
use std::fmt::Write as _;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(fll_path) = args.first() else {
        eprintln!("usage: fuzzy_fll_export OUT.fll [GRID.csv]");
        std::process::exit(2);
    };
    let system = FuzzySystem::paper();
    if let Err(e) = std::fs::write(fll_path, system.to_fll_string()) {
        eprintln!("{fll_path}: {e}");
        std::process::exit(2);
    }
    if let Some(csv_path) = args.get(1) {
        let controller = match system.compile() {
            Ok(c) => c,
            Err(e) => {
                eprintln!("paper fuzzy system: {e}");
                std::process::exit(2);
            }
        };
        let mut csv = String::from("d_o,d_g,beta,gamma,theta\n");
        for j in 0..=20 {
            for i in 0..=20 {
                let d_o = 2.0 * i as f64 / 20.0;
                let d_g = 15.0 * j as f64 / 20.0;
                let o = controller.infer(d_o, d_g);
                let _ = writeln!(csv, "{d_o},{d_g},{},{},{}", o.beta, o.gamma, o.theta);
            }
        }
        if let Err(e) = std::fs::write(csv_path, csv) {
            eprintln!("{csv_path}: {e}");
            std::process::exit(2);
        }
    }
}
