//! The paper's comparison (Tables 5–6): the original DWA with each fixed (β, γ) pair and the
//! improved DWA, on one map, and the names the tables give their rows.

use serde::{Deserialize, Serialize};

use super::{Metrics, Run};
use crate::fuzzy::FuzzySystem;
use crate::grid::Grid;
use crate::map::Map;
use crate::params::{Improvements, Params};
use crate::robot::Pose;

/// The paper's name for the improved planner's row in Tables 5–6.
pub const IMPROVED_LABEL: &str = "dynamic weight";

/// [`ExperimentRow::planner`] of the original planner's rows.
pub const ORIGINAL_PLANNER: &str = "original";

/// [`ExperimentRow::planner`] (and [`ExperimentRow::label`]) of the improved planner's row.
pub const IMPROVED_PLANNER: &str = "improved";

/// The fixed (β, γ) pairs of Tables 5–6.
pub const PAPER_PAIRS: [(f64, f64); 5] =
    [(0.8, 0.3), (1.2, 1.3), (1.7, 0.4), (1.3, 0.5), (0.5, 0.3)];

/// One row of the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExperimentRow {
    /// For display: `β = 0.8, γ = 0.3` or `improved`.
    pub label: String,
    /// `original` or `improved`.
    pub planner: String,
    /// The fixed β (original rows only).
    pub beta: Option<f64>,
    /// The fixed γ (original rows only).
    pub gamma: Option<f64>,
    /// The run's metrics (zeros and no outcome before it ran).
    pub metrics: Metrics,
}

impl ExperimentRow {
    /// The row's name in the paper's tables: the fixed weights (`β = 0.8, γ = 0.3`), or
    /// [`IMPROVED_LABEL`] for the improved planner.
    pub fn table_label(&self) -> &str {
        if self.planner == IMPROVED_PLANNER {
            IMPROVED_LABEL
        } else {
            &self.label
        }
    }
}

/// The parameter sets of the table, with their rows' labels: every pair of [`PAPER_PAIRS`]
/// as the original planner (Eq. 6, all improvements off), then the improved planner (Eq. 9,
/// all on); everything else from `base`.
pub fn experiment_params(base: &Params) -> Vec<(ExperimentRow, Params)> {
    let mut out = Vec::new();
    for (beta, gamma) in PAPER_PAIRS {
        let params = Params {
            beta,
            gamma,
            improvements: Improvements::NONE,
            ..base.clone()
        };
        out.push((
            ExperimentRow {
                label: format!("β = {beta}, γ = {gamma}"),
                planner: ORIGINAL_PLANNER.to_string(),
                beta: Some(beta),
                gamma: Some(gamma),
                metrics: empty_metrics(),
            },
            params,
        ));
    }
    out.push((
        ExperimentRow {
            label: IMPROVED_PLANNER.to_string(),
            planner: IMPROVED_PLANNER.to_string(),
            beta: None,
            gamma: None,
            metrics: empty_metrics(),
        },
        Params {
            improvements: Improvements::ALL,
            ..base.clone()
        },
    ));
    out
}

/// Metrics of a run that never started (outcome `None`, zeros).
fn empty_metrics() -> Metrics {
    Metrics {
        outcome: None,
        steps: 0,
        time_s: 0.0,
        path_length_m: 0.0,
        min_clearance_m: 0.0,
        mean_speed_mps: 0.0,
        mean_abs_dv: 0.0,
        accel_sign_changes_per_100: 0.0,
        total_turn_rad: 0.0,
        recoveries: 0,
        replans: 0,
        min_mover_clearance_m: None,
    }
}

/// The table on a grid with a start and goal. Invalid parameters or fuzzy system: the error
/// of the first row that cannot start.
pub fn try_experiment_on(
    grid: &Grid,
    start: Pose,
    goal: [f64; 2],
    base: &Params,
    fuzzy: &FuzzySystem,
) -> Result<Vec<ExperimentRow>, crate::params::ParamError> {
    let mut rows = Vec::new();
    for (mut row, params) in experiment_params(base) {
        let mut run = Run::from_parts(grid.clone(), start, goal, params, fuzzy.clone())?;
        row.metrics = run.run_to_end();
        rows.push(row);
    }
    Ok(rows)
}

/// The paper's table on `map`: [`PAPER_PAIRS`] with the original planner, then the improved
/// planner, each run to its end from the map's start; everything but the planner choice
/// from `base`. Invalid parameters or fuzzy system: the error of the first row that cannot
/// start.
pub fn try_experiment(
    map: &Map,
    base: &Params,
    fuzzy: &FuzzySystem,
) -> Result<Vec<ExperimentRow>, crate::params::ParamError> {
    if map.movers.is_empty() {
        return try_experiment_on(&map.grid, map.start, map.goal, base, fuzzy);
    }
    let mut rows = Vec::new();
    for (mut row, params) in experiment_params(base) {
        let mut run = Run::new(map, params, fuzzy.clone())?;
        row.metrics = run.run_to_end();
        rows.push(row);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_the_five_pairs_then_the_improved_planner_with_the_papers_labels() {
        let rows = experiment_params(&Params::paper_improved());
        let labels: Vec<&str> = rows.iter().map(|(row, _)| row.table_label()).collect();
        assert_eq!(
            labels,
            [
                "β = 0.8, γ = 0.3",
                "β = 1.2, γ = 1.3",
                "β = 1.7, γ = 0.4",
                "β = 1.3, γ = 0.5",
                "β = 0.5, γ = 0.3",
                "dynamic weight",
            ]
        );
        assert_eq!(rows[5].0.planner, "improved");
        assert!(rows[..5].iter().all(|(row, _)| row.planner == "original"));
    }
}
