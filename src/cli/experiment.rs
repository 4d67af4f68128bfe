//! `dwa-studio experiment`: the paper's Tables 5–6 for one map.
//!
//! Six runs: the original planner with each fixed (β, γ) pair of the paper, and the improved
//! planner ("dynamic weight"). They are independent, so they run in parallel; each run is
//! itself deterministic, so the table does not depend on the thread count.

use clap::Args;
use dwa_planner::experiment::experiment_params;
use dwa_planner::{FuzzySystem, Params};
use rayon::prelude::*;

use super::args::MapArgs;
use super::maps::Map;
use super::run::{start_run, RunReport};
use super::{print_stdout, CliError};

/// Flags of `dwa-studio experiment`.
#[derive(Clone, Debug, Args)]
pub struct ExperimentArgs {
    /// The map and optional start/goal overrides.
    #[command(flatten)]
    pub map: MapArgs,

    /// Maximum control cycles per run (default 3000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=10_000_000), allow_hyphen_values = true)]
    pub max_steps: Option<u64>,

    /// The robot's shape for every row, as `run --footprint`.
    #[arg(long, value_name = "SHAPE", value_parser = super::footprint_arg::parse_footprint, allow_hyphen_values = true)]
    pub footprint: Option<dwa_planner::Footprint>,

    /// How every row treats the map's moving obstacles, as `run --movers`.
    #[arg(long, value_enum, value_name = "static|predict", default_value_t = super::run::MoversArg::Predict)]
    pub movers: super::run::MoversArg,

    /// Print a JSON list of run objects (as `run --json`) instead of the table.
    #[arg(long)]
    pub json: bool,

    /// Guided navigation for every row (off: the paper's purely local planner).
    #[command(flatten)]
    pub guide: super::run::GuideArgs,
}

/// One row of the table: its label and the run's report.
#[derive(Clone, Debug)]
pub struct TableRow {
    /// `β = 0.8, γ = 0.3` or `dynamic weight`, as in the paper.
    pub label: String,
    /// The run's metrics and planner.
    pub report: RunReport,
}

pub use dwa_planner::IMPROVED_LABEL;

/// Runs the table on `map` with `base` parameters (the planner's
/// `experiment::experiment_params` decides the rows), in parallel; rows in the table's order.
pub fn experiment_rows(map: &Map, base: &Params) -> Result<Vec<TableRow>, CliError> {
    let fuzzy = FuzzySystem::paper();
    experiment_params(base)
        .into_par_iter()
        .map(|(row, params)| {
            let (guided, planning) = (params.guided, params.movers);
            let mut run = start_run(map, params, fuzzy.clone())
                .map_err(|error| CliError::bad_input(format!("invalid {error}")))?;
            let metrics = run.run_to_end();
            let fixed = row.beta.zip(row.gamma);
            let label = if row.planner == "improved" {
                IMPROVED_LABEL.to_string()
            } else {
                row.label
            };
            Ok(TableRow {
                label,
                report: RunReport::new(&metrics, &row.planner, fixed, guided)
                    .with_mover_planning(planning),
            })
        })
        .collect()
}

/// The paper-style table: a header row and one row per configuration. Runs that do not reach
/// the goal show "/" in the metric columns, as Tables 5–6 do; the outcome column says why.
pub fn format_table(title: &str, rows: &[TableRow]) -> String {
    let mut text = format!("{title}\n");
    text.push_str(&format!(
        "{:<20} {:>23} {:>13} {:>14}  {}\n",
        "Weights", "Minimum Safe Distance/m", "Time Steps/n", "Path Length/m", "Outcome"
    ));
    for row in rows {
        let report = &row.report;
        let (distance, steps, length) = if report.outcome == "reached" {
            (
                format!("{:.5}", report.min_clearance_m),
                report.steps.to_string(),
                format!("{:.2}", report.path_length_m),
            )
        } else {
            ("/".to_string(), "/".to_string(), "/".to_string())
        };
        text.push_str(&format!(
            "{:<20} {:>23} {:>13} {:>14}  {}\n",
            row.label, distance, steps, length, report.outcome
        ));
    }
    text
}

/// `dwa-studio experiment`.
pub fn run(arguments: &ExperimentArgs) -> Result<(), CliError> {
    let map = arguments.map.load()?;
    let mut base = Params::paper_improved();
    if let Some(max_steps) = arguments.max_steps {
        base.max_steps = usize::try_from(max_steps)
            .map_err(|_| CliError::bad_input("--max-steps is too large for this machine"))?;
    }
    if let Some(footprint) = &arguments.footprint {
        base.footprint = footprint.clone();
    }
    base.movers = arguments.movers.planning();
    arguments.guide.apply(&mut base)?;
    base.validate()
        .map_err(|error| CliError::bad_input(format!("invalid {error}")))?;
    let rows = experiment_rows(&map, &base)?;
    if arguments.json {
        let reports: Vec<&RunReport> = rows.iter().map(|row| &row.report).collect();
        let json = serde_json::to_string_pretty(&reports)
            .map_err(|error| CliError::failure(format!("cannot encode JSON: {error}")))?;
        print_stdout(&format!("{json}\n"))?;
    } else {
        let title = format!("{} ({})", map.name, arguments.map.map.display());
        print_stdout(&format_table(&title, &rows))?;
    }
    Ok(())
}
