//! `dwa-studio batch`: every map under every planner configuration, in one process, on all
//! cores; a summary per configuration, and every run as CSV or JSON.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use clap::Args;
use dwa_planner::evidence::batch::{batch_items, run_batch, BatchItem, ItemResult};
use dwa_planner::evidence::configs::{parse_configs, NamedConfig};
use dwa_planner::evidence::shard::Shard;
use dwa_planner::evidence::summary::{summarise, summary_table, ConfigSummary};
use dwa_planner::formats::Format;
use dwa_planner::run::trace_csv::csv_field;
use serde::Serialize;

use super::args::{load_map_with_overrides, parse_positive, PoseOverrides};
use super::run::{planner_setup, PlannerArgs, RunReport};
use super::{print_stdout, CliError};

/// Flags of `dwa-studio batch`.
#[derive(Clone, Debug, Args)]
pub struct BatchArgs {
    /// Map files and folders of maps (every .ron, .yaml/.yml, .map and .png in a folder,
    /// by name).
    #[arg(value_name = "MAP_OR_DIR", required = true)]
    pub maps: Vec<PathBuf>,

    /// One configuration from the planner flags (used when --configs is not given).
    #[command(flatten)]
    pub planner: PlannerArgs,

    /// A RON list of named configurations instead of the planner flags (see README).
    #[arg(long, value_name = "F.ron")]
    pub configs: Option<PathBuf>,

    /// Worker threads (default: all cores). The results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=4096))]
    pub jobs: Option<u64>,

    /// Run only the K-th of N slices of the (map, configuration) list; the slices' CSVs
    /// concatenate (header once) to the whole batch's.
    #[arg(long, value_name = "K/N", value_parser = Shard::parse)]
    pub shard: Option<Shard>,

    /// Write one CSV row per (map, configuration): map, config, the run's JSON keys, error.
    #[arg(long, value_name = "F")]
    pub csv: Option<PathBuf>,

    /// Print one JSON object (summaries and runs) instead of the table.
    #[arg(long)]
    pub json: bool,

    /// Metres per cell for PNG and MovingAI maps.
    #[arg(long, value_name = "M", value_parser = parse_positive, allow_hyphen_values = true)]
    pub resolution: Option<f64>,

    /// Start and goal for every map (needed where a format has none).
    #[command(flatten)]
    pub overrides: PoseOverrides,
}

/// One run of the batch as written: where and how it ran, and its report or error.
#[derive(Clone, Debug, Serialize)]
pub struct BatchRow {
    /// The map file.
    pub map: String,
    /// The configuration's name.
    pub config: String,
    /// The run (absent when it could not run).
    #[serde(flatten)]
    pub report: Option<RunReport>,
    /// Why it could not run (a map that could not be read).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// What `--json` prints.
#[derive(Serialize)]
struct BatchJson<'a> {
    summaries: &'a [ConfigSummary],
    runs: &'a [BatchRow],
}

/// `dwa-studio batch`.
pub fn run(arguments: &BatchArgs) -> Result<(), CliError> {
    let configs = configurations(arguments)?;
    let maps = map_files(&arguments.maps)?;
    let items = batch_items(
        maps.len(),
        configs.len(),
        arguments.shard.unwrap_or(Shard::ALL),
    );
    let threads = arguments.jobs.map_or(0, |jobs| jobs as usize);
    let progress = progress_bar(items.len());
    let load = |i: usize| {
        load_map_with_overrides(&maps[i], &arguments.overrides, arguments.resolution)
            .map_err(|error| error.message)
    };
    let tick = |_: usize, _: &ItemResult| progress.inc(1);
    let never = AtomicBool::new(false);
    let results = run_batch(&items, &configs, threads, &load, &tick, &never)
        .ok_or_else(|| CliError::failure("the batch was cancelled"))?;
    progress.finish_and_clear();

    let rows = batch_rows(&maps, &configs, &items, &results);
    let names: Vec<String> = configs.iter().map(|config| config.name.clone()).collect();
    let summaries = summarise(&names, &items, &results);
    if let Some(path) = &arguments.csv {
        dwa_planner::formats::write_atomic(path, batch_csv(&rows).as_bytes())
            .map_err(|error| CliError::bad_input(error.to_string()))?;
    }
    if arguments.json {
        let json = serde_json::to_string_pretty(&BatchJson {
            summaries: &summaries,
            runs: &rows,
        })
        .map_err(|error| CliError::failure(format!("cannot encode JSON: {error}")))?;
        print_stdout(&format!("{json}\n"))?;
    } else {
        print_stdout(&summary_table(&summaries))?;
    }
    report_unreadable_maps(&rows)
}

/// The configurations: the file's, or one from the planner flags.
fn configurations(arguments: &BatchArgs) -> Result<Vec<NamedConfig>, CliError> {
    let Some(path) = &arguments.configs else {
        let setup = planner_setup(&arguments.planner)?;
        let mut name = setup.planner.to_string();
        if let Some((beta, gamma)) = setup.fixed_beta_gamma {
            name.push_str(&format!(" b={beta} g={gamma}"));
        }
        if setup.params.guided {
            name.push_str(" guided");
        }
        return Ok(vec![NamedConfig {
            name,
            kind: arguments.planner.planner,
            fixed_beta_gamma: setup.fixed_beta_gamma,
            params: setup.params,
        }]);
    };
    if let Some(flag) = planner_flag_given(&arguments.planner) {
        return Err(CliError::bad_input(format!(
            "{flag} cannot be combined with --configs (set it in the configurations file)"
        )));
    }
    let text =
        std::fs::read_to_string(path).map_err(|error| CliError::file(path, "read", &error))?;
    parse_configs(&text)
        .map_err(|error| CliError::bad_input(error.describe(&path.display().to_string())))
}

/// The first planner flag given, which a configurations file would silently override.
fn planner_flag_given(planner: &PlannerArgs) -> Option<&'static str> {
    let given = [
        (
            "--planner original",
            planner.planner != dwa_planner::preset::PlannerKind::Improved,
        ),
        ("--beta", planner.beta.is_some()),
        ("--gamma", planner.gamma.is_some()),
        ("--alpha", planner.alpha.is_some()),
        ("--theta", planner.theta.is_some()),
        ("--max-steps", planner.max_steps.is_some()),
        ("--sensor-range", planner.sensor_range.is_some()),
        ("--footprint", planner.footprint.is_some()),
        ("--guided", planner.guide.guided),
        (
            "--movers static",
            planner.movers == super::run::MoversArg::Static,
        ),
    ];
    given.iter().find(|(_, set)| *set).map(|(flag, _)| *flag)
}

/// The map files: files as given, folders expanded to their map files by name.
pub fn map_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CliError> {
    let mut files = Vec::new();
    for path in paths {
        if !path.is_dir() {
            // A file that is missing or unreadable becomes an error row, not a stop.
            files.push(path.clone());
            continue;
        }
        let entries =
            std::fs::read_dir(path).map_err(|error| CliError::file(path, "read", &error))?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|entry| entry.ok().map(|entry| entry.path()))
            .filter(|file| file.is_file() && is_map_file(file))
            .collect();
        if found.is_empty() {
            return Err(CliError::bad_input(format!(
                "{}: the folder holds no map file (.ron, .yaml, .yml, .map, .png)",
                path.display()
            )));
        }
        found.sort();
        files.extend(found);
    }
    Ok(files)
}

fn is_map_file(path: &Path) -> bool {
    let ron = path
        .extension()
        .and_then(|extension| extension.to_str())
        .is_some_and(|extension| extension.eq_ignore_ascii_case("ron"));
    ron || Format::from_path(path).is_some()
}

/// A progress bar on stderr when it is a terminal, hidden otherwise.
pub fn progress_bar(len: usize) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, {eta} left")
    {
        bar.set_style(style);
    }
    bar
}

/// One row per item, in the batch's order.
pub fn batch_rows(
    maps: &[PathBuf],
    configs: &[NamedConfig],
    items: &[BatchItem],
    results: &[ItemResult],
) -> Vec<BatchRow> {
    items
        .iter()
        .zip(results)
        .map(|(item, result)| {
            let config = &configs[item.config];
            let (report, error) = match result {
                Ok(metrics) => (
                    Some(
                        RunReport::new(
                            metrics,
                            config.kind.name(),
                            config.fixed_beta_gamma,
                            config.params.guided,
                        )
                        .with_mover_planning(config.params.movers),
                    ),
                    None,
                ),
                Err(message) => (None, Some(message.clone())),
            };
            BatchRow {
                map: maps[item.map].display().to_string(),
                config: config.name.clone(),
                report,
                error,
            }
        })
        .collect()
}

/// The CSV columns, in order.
pub const CSV_COLUMNS: [&str; 20] = [
    "map",
    "config",
    "outcome",
    "steps",
    "time_s",
    "path_length_m",
    "min_clearance_m",
    "mean_speed_mps",
    "mean_abs_dv",
    "accel_sign_changes_per_100",
    "total_turn_rad",
    "planner",
    "beta",
    "gamma",
    "guided",
    "recoveries",
    "replans",
    "movers",
    "min_mover_clearance_m",
    "error",
];

/// The rows as CSV with a header. Numbers are written in their shortest exact form, so
/// reading them back gives the runs' values bit for bit.
pub fn batch_csv(rows: &[BatchRow]) -> String {
    let mut text = CSV_COLUMNS.join(",");
    text.push('\n');
    for row in rows {
        let mut fields = vec![csv_field(&row.map), csv_field(&row.config)];
        match &row.report {
            Some(r) => {
                let optional = |value: Option<f64>| value.map_or(String::new(), |v| v.to_string());
                fields.extend([
                    r.outcome.clone(),
                    r.steps.to_string(),
                    r.time_s.to_string(),
                    r.path_length_m.to_string(),
                    r.min_clearance_m.to_string(),
                    r.mean_speed_mps.to_string(),
                    r.mean_abs_dv.to_string(),
                    r.accel_sign_changes_per_100.to_string(),
                    r.total_turn_rad.to_string(),
                    r.planner.clone(),
                    optional(r.beta),
                    optional(r.gamma),
                    r.guided.to_string(),
                    r.recoveries.to_string(),
                    r.replans.to_string(),
                    r.movers.unwrap_or("").to_string(),
                    optional(r.min_mover_clearance_m),
                    String::new(),
                ]);
            }
            None => {
                fields.push("error".to_string());
                fields.extend(std::iter::repeat_n(String::new(), CSV_COLUMNS.len() - 4));
                fields.push(csv_field(row.error.as_deref().unwrap_or("")));
            }
        }
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// Every map that could not be read, one line each on stderr, then exit code 2; nothing when
/// every map was read.
fn report_unreadable_maps(rows: &[BatchRow]) -> Result<(), CliError> {
    let mut unreadable: Vec<&str> = rows.iter().filter_map(|row| row.error.as_deref()).collect();
    unreadable.dedup();
    if unreadable.is_empty() {
        return Ok(());
    }
    for message in &unreadable {
        eprintln!("dwa-studio: cannot run: {message}");
    }
    Err(CliError::bad_input(format!(
        "{} map(s) could not be read; their rows say why, every other run was written",
        unreadable.len()
    )))
}
