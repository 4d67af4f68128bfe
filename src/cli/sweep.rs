//! `dwa-studio sweep`: the original planner at every fixed (β, γ) of a grid, on one map or a
//! set, with the improved planner's own weights over its run drawn across the result.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use clap::{Args, ValueEnum};
use dwa_planner::evidence::batch::{batch_items, ItemResult};
use dwa_planner::evidence::shard::Shard;
use dwa_planner::evidence::sweep::{fuzzy_weight_path, run_sweep, Axis, SweepGrid};
use dwa_planner::evidence::wilson::wilson_interval;
use dwa_planner::{Metrics, Outcome};
use serde::Serialize;

use super::args::{load_map_with_overrides, parse_positive, PoseOverrides};
use super::batch::{batch_csv, batch_rows};
use super::maps::Map;
use super::sweep_picture::{draw_heat_map, HeatMap};
use super::{print_stdout, CliError};

/// What the heat map shows per pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepMetric {
    /// How the run ended (one map).
    Outcome,
    /// The share of maps reached (the default for a set).
    Success,
    /// Steps to the goal (mean over the maps reached).
    Steps,
    /// Minimum clearance over the run, metres (mean over the maps reached).
    Clearance,
}

/// Flags of `dwa-studio sweep`.
#[derive(Clone, Debug, Args)]
pub struct SweepArgs {
    /// The map to sweep.
    #[arg(
        long,
        value_name = "F",
        required_unless_present = "maps",
        conflicts_with = "maps"
    )]
    pub map: Option<PathBuf>,

    /// Sweep every map of this folder instead (.ron, .yaml/.yml, .map, .png): the success
    /// rate per pair.
    #[arg(long, value_name = "DIR")]
    pub maps: Option<PathBuf>,

    /// The β values, LO:HI:STEP.
    #[arg(long, value_name = "LO:HI:STEP", default_value = "0:2:0.1", value_parser = Axis::parse)]
    pub beta: Axis,

    /// The γ values, LO:HI:STEP.
    #[arg(long, value_name = "LO:HI:STEP", default_value = "0:2:0.1", value_parser = Axis::parse)]
    pub gamma: Axis,

    /// What the picture shows (default: outcome for one map, success for a set).
    #[arg(long, value_enum)]
    pub metric: Option<SweepMetric>,

    /// Write the heat map as a PNG.
    #[arg(long, value_name = "P.png")]
    pub out: Option<PathBuf>,

    /// Write one CSV row per (map, pair), as `batch --csv`.
    #[arg(long, value_name = "F")]
    pub csv: Option<PathBuf>,

    /// Print one JSON object instead of the text grid.
    #[arg(long)]
    pub json: bool,

    /// Worker threads (default: all cores). The results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=4096))]
    pub jobs: Option<u64>,

    /// α, the heading weight of every pair (default 0.5).
    #[arg(long, value_name = "A", value_parser = super::args::parse_non_negative)]
    pub alpha: Option<f64>,

    /// Maximum control cycles per run (default 3000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub max_steps: Option<u64>,

    /// The robot's shape, as `run --footprint`.
    #[arg(long, value_name = "SHAPE", value_parser = super::footprint_arg::parse_footprint, allow_hyphen_values = true)]
    pub footprint: Option<dwa_planner::Footprint>,

    /// Sensor range in metres, as `run --sensor-range`.
    #[arg(long, value_name = "M", value_parser = parse_positive)]
    pub sensor_range: Option<f64>,

    /// Metres per cell for PNG and MovingAI maps.
    #[arg(long, value_name = "M", value_parser = parse_positive)]
    pub resolution: Option<f64>,

    /// Start and goal overrides for every map.
    #[command(flatten)]
    pub overrides: PoseOverrides,
}

/// One pair's results over the maps.
#[derive(Clone, Debug, Serialize)]
pub struct SweepCell {
    /// β.
    pub beta: f64,
    /// γ.
    pub gamma: f64,
    /// Maps run.
    pub runs: usize,
    /// Maps reached.
    pub reached: usize,
    /// `reached / runs`.
    pub success_rate: f64,
    /// The outcome (one map only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outcome: Option<String>,
    /// Mean steps over the maps reached.
    pub mean_steps: Option<f64>,
    /// Mean path length over the maps reached, metres.
    pub mean_path_length_m: Option<f64>,
    /// Mean minimum clearance over the maps reached, metres.
    pub mean_min_clearance_m: Option<f64>,
}

/// The improved planner on one map of the sweep.
#[derive(Clone, Debug, Serialize)]
pub struct ImprovedRun {
    /// The map file.
    pub map: String,
    /// How it ended.
    pub outcome: String,
    /// Its steps.
    pub steps: usize,
    /// Its path length, metres.
    pub path_length_m: f64,
    /// Its minimum clearance, metres.
    pub min_clearance_m: f64,
    /// (β, γ) at each cycle.
    pub weights: Vec<(f64, f64)>,
}

/// What `--json` prints.
#[derive(Serialize)]
struct SweepJson<'a> {
    betas: &'a [f64],
    gammas: &'a [f64],
    metric: SweepMetric,
    cells: &'a [SweepCell],
    improved: &'a [ImprovedRun],
}

/// `dwa-studio sweep`.
pub fn run(arguments: &SweepArgs) -> Result<(), CliError> {
    let paths = match (&arguments.map, &arguments.maps) {
        (Some(map), _) => vec![map.clone()],
        (None, Some(dir)) => super::batch::map_files(std::slice::from_ref(dir))?,
        (None, None) => return Err(CliError::bad_input("give --map F or --maps DIR")),
    };
    let maps: Vec<Map> = paths
        .iter()
        .map(|path| load_map_with_overrides(path, &arguments.overrides, arguments.resolution))
        .collect::<Result<_, _>>()?;
    let one_map = maps.len() == 1;
    let metric = arguments.metric.unwrap_or(if one_map {
        SweepMetric::Outcome
    } else {
        SweepMetric::Success
    });
    if metric == SweepMetric::Outcome && !one_map {
        return Err(CliError::bad_input(
            "--metric outcome needs one map; a set shows success, steps or clearance",
        ));
    }
    let base = base_params(arguments)?;
    let grid = SweepGrid::new(arguments.beta, arguments.gamma);
    let threads = arguments.jobs.map_or(0, |jobs| jobs as usize);
    let never = AtomicBool::new(false);
    let progress = super::batch::progress_bar(maps.len() * grid.len());
    let tick = |_: usize, _: &ItemResult| progress.inc(1);
    let results = run_sweep(&maps, &base, &grid, threads, &tick, &never)
        .ok_or_else(|| CliError::failure("the sweep was cancelled"))?;
    progress.finish_and_clear();

    let cells = sweep_cells(&grid, maps.len(), &results);
    let improved = improved_runs(&maps, &paths, &base)?;
    if let Some(path) = &arguments.csv {
        let configs = grid.configs(&base);
        let items = batch_items(maps.len(), configs.len(), Shard::ALL);
        let rows = batch_rows(&paths, &configs, &items, &results);
        dwa_planner::formats::write_atomic(path, batch_csv(&rows).as_bytes())
            .map_err(|error| CliError::bad_input(error.to_string()))?;
    }
    if let Some(path) = &arguments.out {
        let title = if one_map {
            maps[0].name.clone()
        } else {
            format!("{} maps of {}", maps.len(), paths_label(arguments))
        };
        let heat_map = HeatMap {
            title,
            betas: &grid.betas,
            gammas: &grid.gammas,
            cells: &cells,
            metric,
            improved: &improved,
        };
        let png = draw_heat_map(&heat_map).map_err(CliError::failure)?;
        dwa_planner::formats::write_atomic(path, &png)
            .map_err(|error| CliError::bad_input(error.to_string()))?;
    }
    if arguments.json {
        let json = serde_json::to_string_pretty(&SweepJson {
            betas: &grid.betas,
            gammas: &grid.gammas,
            metric,
            cells: &cells,
            improved: &improved,
        })
        .map_err(|error| CliError::failure(format!("cannot encode JSON: {error}")))?;
        print_stdout(&format!("{json}\n"))
    } else {
        print_stdout(&text_grid(&grid, &cells, &improved, one_map))
    }
}

fn paths_label(arguments: &SweepArgs) -> String {
    arguments
        .maps
        .as_ref()
        .map_or_else(String::new, |dir| dir.display().to_string())
}

/// The parameters every pair shares: the original planner's, with the flags applied.
fn base_params(arguments: &SweepArgs) -> Result<dwa_planner::Params, CliError> {
    let mut params = dwa_planner::Params::paper_original(0.0, 0.0);
    if let Some(alpha) = arguments.alpha {
        params.alpha = alpha;
    }
    if let Some(max_steps) = arguments.max_steps {
        params.max_steps = usize::try_from(max_steps)
            .map_err(|_| CliError::bad_input("--max-steps is too large for this machine"))?;
    }
    if let Some(footprint) = &arguments.footprint {
        params.footprint = footprint.clone();
    }
    params.sensor_range_m = arguments.sensor_range.or(params.sensor_range_m);
    params
        .validate()
        .map_err(|error| CliError::bad_input(format!("invalid {error}")))?;
    Ok(params)
}

/// Per pair: its results over the maps.
fn sweep_cells(grid: &SweepGrid, map_count: usize, results: &[ItemResult]) -> Vec<SweepCell> {
    (0..grid.len())
        .map(|i| {
            let (beta, gamma) = grid.pair(i);
            let runs: Vec<&Metrics> = (0..map_count)
                .filter_map(|m| results[m * grid.len() + i].as_ref().ok())
                .collect();
            let reached: Vec<&&Metrics> = runs
                .iter()
                .filter(|metrics| metrics.outcome == Some(Outcome::Reached))
                .collect();
            let mean = |value: fn(&Metrics) -> f64| {
                (!reached.is_empty())
                    .then(|| reached.iter().map(|m| value(m)).sum::<f64>() / reached.len() as f64)
            };
            SweepCell {
                beta,
                gamma,
                runs: runs.len(),
                reached: reached.len(),
                success_rate: if runs.is_empty() {
                    0.0
                } else {
                    reached.len() as f64 / runs.len() as f64
                },
                outcome: (map_count == 1).then(|| {
                    runs.first()
                        .and_then(|m| m.outcome)
                        .map_or("error", |o| o.as_str())
                        .to_string()
                }),
                mean_steps: mean(|m| m.steps as f64),
                mean_path_length_m: mean(|m| m.path_length_m),
                mean_min_clearance_m: mean(|m| m.min_clearance_m),
            }
        })
        .collect()
}

/// The improved planner (fuzzy weights) on every map, with its weights over the run.
fn improved_runs(
    maps: &[Map],
    paths: &[PathBuf],
    base: &dwa_planner::Params,
) -> Result<Vec<ImprovedRun>, CliError> {
    maps.iter()
        .zip(paths)
        .map(|(map, path)| {
            let (metrics, weights) = fuzzy_weight_path(map, base).map_err(CliError::bad_input)?;
            Ok(ImprovedRun {
                map: path.display().to_string(),
                outcome: metrics.outcome_name().to_string(),
                steps: metrics.steps,
                path_length_m: metrics.path_length_m,
                min_clearance_m: metrics.min_clearance_m,
                weights,
            })
        })
        .collect()
}

/// The grid as text: γ rows from the top, β columns; one map: the outcome's first letter
/// (R reached, C collided, S stuck, T timeout, N no path); a set: the success rate in
/// tenths (0-9, `*` for all).
fn text_grid(
    grid: &SweepGrid,
    cells: &[SweepCell],
    improved: &[ImprovedRun],
    one_map: bool,
) -> String {
    let nb = grid.betas.len();
    let mut text = String::from(if one_map {
        "original DWA per fixed (beta, gamma): R reached, C collided, S stuck, T timeout\n"
    } else {
        "original DWA per fixed (beta, gamma): share of maps reached in tenths (* = all)\n"
    });
    for (ig, gamma) in grid.gammas.iter().enumerate().rev() {
        text.push_str(&format!("gamma {gamma:>5.2} | "));
        for cell in &cells[ig * nb..(ig + 1) * nb] {
            let c = if one_map {
                cell.outcome
                    .as_deref()
                    .and_then(|o| o.chars().next())
                    .map_or('?', |c| c.to_ascii_uppercase())
            } else if cell.runs > 0 && cell.reached == cell.runs {
                '*'
            } else {
                char::from_digit((cell.success_rate * 10.0).floor() as u32, 10).unwrap_or('?')
            };
            text.push(c);
            text.push(' ');
        }
        text.push('\n');
    }
    text.push_str(&format!(
        "             beta {} .. {} ({} values)\n",
        grid.betas.first().copied().unwrap_or(0.0),
        grid.betas.last().copied().unwrap_or(0.0),
        nb
    ));
    let reached = cells
        .iter()
        .filter(|c| c.runs > 0)
        .map(|c| c.reached)
        .sum::<usize>();
    let runs = cells.iter().map(|c| c.runs).sum::<usize>();
    text.push_str(&format!("fixed pairs: {reached}/{runs} runs reached\n"));
    let improved_reached = improved.iter().filter(|r| r.outcome == "reached").count();
    let (lo, hi) = wilson_interval(improved_reached, improved.len());
    if let [only] = improved {
        text.push_str(&format!(
            "improved (fuzzy weights): {} in {} steps, {:.2} m\n",
            only.outcome, only.steps, only.path_length_m
        ));
    } else {
        text.push_str(&format!(
            "improved (fuzzy weights): {improved_reached}/{} reached (95% {:.1}-{:.1} %)\n",
            improved.len(),
            100.0 * lo,
            100.0 * hi
        ));
    }
    text
}
