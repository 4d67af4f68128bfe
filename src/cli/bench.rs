//! `dwa-studio bench`: the planner timings (measured by
//! [`dwa_planner::bench`]), as a table or one JSON object.

use clap::Args;
use dwa_planner::bench::{run_benchmarks, BenchOptions, BenchReport};

use super::{print_stdout, CliError};

/// Flags of `dwa-studio bench`.
#[derive(Clone, Debug, Args)]
pub struct BenchArgs {
    /// Print one JSON object (every figure) instead of the table.
    #[arg(long)]
    pub json: bool,

    /// A quick smoke run: every figure measured once or twice (rough; the 2000² field
    /// figures then come from a 400² grid).
    #[arg(long)]
    pub quick: bool,
}

/// The report as one JSON object: one key per figure.
pub fn report_json(report: &BenchReport) -> Result<String, CliError> {
    serde_json::to_string_pretty(report)
        .map_err(|error| CliError::failure(format!("cannot encode JSON: {error}")))
}

/// `dwa-studio bench`.
pub fn run(arguments: &BenchArgs) -> Result<(), CliError> {
    let options = if arguments.quick {
        BenchOptions::quick()
    } else {
        BenchOptions::full()
    };
    // A failed set-up or naive check is a failed check (exit 1), not bad input.
    let report = run_benchmarks(&options).map_err(CliError::failure)?;
    if arguments.json {
        print_stdout(&format!("{}\n", report_json(&report)?))
    } else {
        print_stdout(&format!(
            "planner benchmarks (SPEC sections 9 and 13): one thread, medians (batch and sweep: all cores, best of three); release build expected\n{}",
            report.table()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> BenchReport {
        BenchReport {
            cycle_paper_us: 1.0,
            cycle_paper_rect_us: 13.0,
            cycle_dense_us: 2.0,
            cycle_paper_naive_us: 3.0,
            speedup_vs_naive: 4.0,
            cycle_many_obstacles_us: 5.0,
            cycle_many_obstacles_ratio: 6.0,
            field_build_ms_240: 7.0,
            field_build_ms_2000: 8.0,
            field_update_ms_2000: 9.0,
            fuzzy_infer_ns: 10.0,
            run_map1_ms: 11.0,
            experiment_map1_ms: 12.0,
            global_plan_ms_600: 13.0,
            global_plan_ms_2000: 14.0,
            cycle_guided_us: 15.0,
            batch_runs_per_s: 16.0,
            sweep_map1_s: 17.0,
            cycle_movers_us: 18.0,
            cycle_movers_rect_us: 19.0,
            notes: vec!["not in the JSON".to_string()],
            cpu: vec![("cycle_paper_us", 0.5)],
        }
    }

    #[test]
    fn json_is_one_object_with_exactly_the_spec_keys() {
        let json = report_json(&report()).expect("encodes");
        let value: serde_json::Value = serde_json::from_str(&json).expect("parses");
        let object = value.as_object().expect("one object");
        let mut keys: Vec<&str> = object.keys().map(String::as_str).collect();
        keys.sort_unstable();
        let mut expected = vec![
            "cycle_paper_us",
            "cycle_paper_rect_us",
            "cycle_dense_us",
            "cycle_paper_naive_us",
            "speedup_vs_naive",
            "cycle_many_obstacles_us",
            "cycle_many_obstacles_ratio",
            "field_build_ms_240",
            "field_build_ms_2000",
            "field_update_ms_2000",
            "fuzzy_infer_ns",
            "run_map1_ms",
            "experiment_map1_ms",
            "global_plan_ms_600",
            "global_plan_ms_2000",
            "cycle_guided_us",
            "batch_runs_per_s",
            "sweep_map1_s",
            "cycle_movers_us",
            "cycle_movers_rect_us",
        ];
        expected.sort_unstable();
        assert_eq!(keys, expected);
        // Values are the figures, by key.
        assert_eq!(object["fuzzy_infer_ns"].as_f64(), Some(10.0));
        assert_eq!(object["cycle_paper_us"].as_f64(), Some(1.0));
    }
}
