//! `dwa-studio run`: one headless run; prints the metrics.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use dwa_planner::preset::{FixedWeights, PlannerKind, Preset};
use dwa_planner::{FuzzySystem, Metrics, MoverPlanning, ParamError, Params, Run};
use serde::Serialize;

use super::args::{parse_non_negative, parse_positive, MapArgs};
use super::maps::Map;
use super::{print_stdout, CliError};
use dwa_planner::run::trace_csv;

/// The planner flags shared by `run` and `render`.
#[derive(Clone, Debug, Args)]
pub struct PlannerArgs {
    /// The planner: improved (Eq. 9, fuzzy weights) or original (Eq. 6, fixed weights).
    #[arg(long, default_value = "improved", value_parser = parse_planner_kind)]
    pub planner: PlannerKind,

    /// Fixed β (dist weight). Original: default 0.8 (Table 5's first pair). Improved: fixes β,
    /// γ and θ instead of taking them from the fuzzy controller.
    #[arg(long, value_name = "B", value_parser = parse_non_negative, allow_hyphen_values = true)]
    pub beta: Option<f64>,

    /// Fixed γ (velocity weight). Original: default 0.3. Improved: as --beta.
    #[arg(long, value_name = "G", value_parser = parse_non_negative, allow_hyphen_values = true)]
    pub gamma: Option<f64>,

    /// α (heading weight; default 0.5, Table 4).
    #[arg(long, value_name = "A", value_parser = parse_non_negative, allow_hyphen_values = true)]
    pub alpha: Option<f64>,

    /// Fixed θ (goal-term weight, improved planner only): fixes the weights as --beta does.
    #[arg(long, value_name = "T", value_parser = parse_non_negative, allow_hyphen_values = true)]
    pub theta: Option<f64>,

    /// Maximum control cycles before the run ends as `timeout` (default 3000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=10_000_000), allow_hyphen_values = true)]
    pub max_steps: Option<u64>,

    /// Sensor range in metres: the planner knows only obstacles seen within it so far.
    #[arg(long, value_name = "M", value_parser = parse_positive, allow_hyphen_values = true)]
    pub sensor_range: Option<f64>,

    /// The robot's shape: disc (default), rect:LENGTH,WIDTH[,OFFSET], polygon:X,Y;X,Y;X,Y
    /// (metres, robot frame: x ahead, y left) or the RON form, e.g. `Rectangle(length_m: 0.5,
    /// width_m: 0.3, center_offset_m: 0.0)`.
    #[arg(long, value_name = "SHAPE", value_parser = super::footprint_arg::parse_footprint, allow_hyphen_values = true)]
    pub footprint: Option<dwa_planner::Footprint>,

    /// How the planner treats the map's moving obstacles: `static` (where they are now, as
    /// obstacles that do not move) or `predict` (extrapolated at constant velocity from their
    /// last two observed positions). No effect on a map without movers.
    #[arg(long, value_enum, value_name = "static|predict", default_value_t = MoversArg::Predict)]
    pub movers: MoversArg,

    /// Guided navigation: follow a global path planned on the known grid (replanned as the
    /// map becomes known), with recovery from stalls.
    #[command(flatten)]
    pub guide: GuideArgs,
}

/// The values of `--movers`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MoversArg {
    /// Each cycle sees the movers where they are now, as obstacles that do not move.
    Static,
    /// Each predicted pose is checked against the movers extrapolated at constant velocity.
    Predict,
}

impl MoversArg {
    /// The planner's switch.
    pub fn planning(self) -> MoverPlanning {
        match self {
            MoversArg::Static => MoverPlanning::Static,
            MoversArg::Predict => MoverPlanning::Predict,
        }
    }
}

/// The guided-navigation flags shared by every command that runs the planner.
#[derive(Clone, Debug, Default, Args)]
pub struct GuideArgs {
    /// Follow a global path to the goal instead of heading straight for it.
    #[arg(long)]
    pub guided: bool,

    /// Under --guided: recover from stalls by turning, backing up and replanning (default on).
    #[arg(long, value_name = "on|off", value_parser = parse_on_off)]
    pub recovery: Option<bool>,

    /// Under --guided: how far along the path the local goal lies ahead (metres, default 1.5).
    #[arg(long, value_name = "M", value_parser = parse_positive, allow_hyphen_values = true)]
    pub lookahead: Option<f64>,

    /// Under --guided: path steps cost more where clearance is below this (metres, default 0.6).
    #[arg(long, value_name = "M", value_parser = parse_positive, allow_hyphen_values = true)]
    pub inflation: Option<f64>,

    /// Under --guided: the weight of the path term (default 0: none).
    #[arg(long, value_name = "W", value_parser = parse_non_negative, allow_hyphen_values = true)]
    pub path_weight: Option<f64>,
}

impl GuideArgs {
    /// Applies the flags to `params`. The guidance flags need `--guided`.
    pub fn apply(&self, params: &mut Params) -> Result<(), CliError> {
        if !self.guided {
            let stray = [
                ("--recovery", self.recovery.is_some()),
                ("--lookahead", self.lookahead.is_some()),
                ("--inflation", self.inflation.is_some()),
                ("--path-weight", self.path_weight.is_some()),
            ];
            if let Some((flag, _)) = stray.iter().find(|(_, set)| *set) {
                return Err(CliError::bad_input(format!("{flag} needs --guided")));
            }
            return Ok(());
        }
        params.guided = true;
        if let Some(on) = self.recovery {
            params.recovery = on;
        }
        if let Some(m) = self.lookahead {
            params.lookahead_m = m;
        }
        if let Some(m) = self.inflation {
            params.inflation_m = m;
        }
        if let Some(w) = self.path_weight {
            params.path_weight = w;
        }
        Ok(())
    }
}

/// `improved` or `original`.
pub fn parse_planner_kind(text: &str) -> Result<PlannerKind, String> {
    PlannerKind::from_name(text)
        .ok_or_else(|| format!("expected improved or original, got {text:?}"))
}

/// `on` or `off`.
fn parse_on_off(text: &str) -> Result<bool, String> {
    match text {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(format!("expected on or off, got {text:?}")),
    }
}

/// Flags of `dwa-studio run`.
#[derive(Clone, Debug, Args)]
pub struct RunArgs {
    /// The map and optional start/goal overrides.
    #[command(flatten)]
    pub map: MapArgs,

    /// The planner and its weights.
    #[command(flatten)]
    pub planner: PlannerArgs,

    /// Write the per-cycle trace as CSV (one row per cycle, a header row).
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,

    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The planner settings a run was made with, as reported beside its metrics.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerSetup {
    /// `"improved"` or `"original"`.
    pub planner: &'static str,
    /// β and γ where they are fixed (always for the original planner).
    pub fixed_beta_gamma: Option<(f64, f64)>,
    /// The parameters of the run.
    pub params: Params,
}

/// Builds the parameters of a run from the flags.
pub fn planner_setup(arguments: &PlannerArgs) -> Result<PlannerSetup, CliError> {
    let fixed = FixedWeights {
        beta: arguments.beta,
        gamma: arguments.gamma,
        theta: arguments.theta,
    };
    let Preset {
        mut params,
        fixed_beta_gamma,
        ..
    } = Preset::new(arguments.planner, fixed)
        .map_err(|message| CliError::bad_input(message.replace("theta", "--theta")))?;
    if let Some(alpha) = arguments.alpha {
        params.alpha = alpha;
    }
    if let Some(max_steps) = arguments.max_steps {
        params.max_steps = usize::try_from(max_steps)
            .map_err(|_| CliError::bad_input("--max-steps is too large for this machine"))?;
    }
    if let Some(range_m) = arguments.sensor_range {
        params.sensor_range_m = Some(range_m);
    }
    if let Some(footprint) = &arguments.footprint {
        params.footprint = footprint.clone();
    }
    params.movers = arguments.movers.planning();
    arguments.guide.apply(&mut params)?;
    params
        .validate()
        .map_err(|error| CliError::bad_input(format!("invalid {error}")))?;
    Ok(PlannerSetup {
        planner: arguments.planner.name(),
        fixed_beta_gamma,
        params,
    })
}

/// The JSON object of one run: the metric names, `planner`, and `beta`, `gamma` where they
/// are fixed. Written out field by field so that the keys stay exactly these even if
/// `Metrics` grows.
#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    /// `reached`, `collided`, `stuck`, `timeout` or `no_path`.
    pub outcome: String,
    /// Control cycles executed.
    pub steps: usize,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Length of the executed path, metres.
    pub path_length_m: f64,
    /// Minimum clearance over the executed poses, metres.
    pub min_clearance_m: f64,
    /// Mean linear speed, m/s.
    pub mean_speed_mps: f64,
    /// Mean |Δv| between cycles, m/s.
    pub mean_abs_dv: f64,
    /// Sign flips of Δv per 100 cycles.
    pub accel_sign_changes_per_100: f64,
    /// Σ|Δθ|, radians.
    pub total_turn_rad: f64,
    /// `improved` or `original`.
    pub planner: String,
    /// β where it is fixed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// γ where it is fixed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// Whether the run followed a global path.
    pub guided: bool,
    /// Recoveries started (guided runs).
    pub recoveries: usize,
    /// Global paths planned after the first (guided runs).
    pub replans: usize,
    /// Maps with movers: `static` or `predict`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub movers: Option<&'static str>,
    /// Maps with movers: the minimum clearance to a mover over the executed poses, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_mover_clearance_m: Option<f64>,
}

impl RunReport {
    /// The report of finished metrics.
    pub fn new(
        metrics: &Metrics,
        planner: &str,
        fixed_beta_gamma: Option<(f64, f64)>,
        guided: bool,
    ) -> Self {
        Self {
            outcome: metrics.outcome_name().to_string(),
            steps: metrics.steps,
            time_s: metrics.time_s,
            path_length_m: metrics.path_length_m,
            min_clearance_m: metrics.min_clearance_m,
            mean_speed_mps: metrics.mean_speed_mps,
            mean_abs_dv: metrics.mean_abs_dv,
            accel_sign_changes_per_100: metrics.accel_sign_changes_per_100,
            total_turn_rad: metrics.total_turn_rad,
            planner: planner.to_string(),
            beta: fixed_beta_gamma.map(|pair| pair.0),
            gamma: fixed_beta_gamma.map(|pair| pair.1),
            guided,
            recoveries: metrics.recoveries,
            replans: metrics.replans,
            movers: None,
            min_mover_clearance_m: metrics.min_mover_clearance_m,
        }
    }

    /// Names the mover planning in the report when the run had movers.
    pub fn with_mover_planning(mut self, planning: MoverPlanning) -> Self {
        if self.min_mover_clearance_m.is_some() {
            self.movers = Some(planning.as_str());
        }
        self
    }

    /// Human-readable lines, one metric per line.
    pub fn text(&self) -> String {
        let mut text = String::new();
        let weights = match (self.beta, self.gamma) {
            (Some(beta), Some(gamma)) => format!(" (fixed β = {beta}, γ = {gamma})"),
            _ => " (fuzzy weights)".to_string(),
        };
        text.push_str(&format!(
            "planner                     {}{weights}\n",
            self.planner
        ));
        text.push_str(&format!("outcome                     {}\n", self.outcome));
        text.push_str(&format!("steps                       {}\n", self.steps));
        text.push_str(&format!("time_s                      {:.1}\n", self.time_s));
        text.push_str(&format!(
            "path_length_m               {:.3}\n",
            self.path_length_m
        ));
        text.push_str(&format!(
            "min_clearance_m             {:.4}\n",
            self.min_clearance_m
        ));
        text.push_str(&format!(
            "mean_speed_mps              {:.4}\n",
            self.mean_speed_mps
        ));
        text.push_str(&format!(
            "mean_abs_dv                 {:.5}\n",
            self.mean_abs_dv
        ));
        text.push_str(&format!(
            "accel_sign_changes_per_100  {:.2}\n",
            self.accel_sign_changes_per_100
        ));
        text.push_str(&format!(
            "total_turn_rad              {:.3}\n",
            self.total_turn_rad
        ));
        if self.guided {
            text.push_str(&format!(
                "guided                      recoveries {}, replans {}\n",
                self.recoveries, self.replans
            ));
        }
        if let (Some(planning), Some(clearance)) = (self.movers, self.min_mover_clearance_m) {
            text.push_str(&format!(
                "min_mover_clearance_m       {clearance:.4} ({planning})\n"
            ));
        }
        text
    }
}

/// A run on `map` (its movers included) from its start, at rest.
pub fn start_run(map: &Map, params: Params, fuzzy: FuzzySystem) -> Result<Run, ParamError> {
    let mut run = Run::from_parts(map.grid.clone(), map.start, map.goal, params, fuzzy)?;
    run.set_movers(map.movers.clone())?;
    Ok(run)
}

/// One complete run on a loaded map; returns the run (for its trace) and its report.
pub fn run_once(map: &Map, setup: &PlannerSetup) -> Result<(Run, RunReport), CliError> {
    let mut run = start_run(map, setup.params.clone(), FuzzySystem::paper())
        .map_err(|error| CliError::bad_input(format!("invalid {error}")))?;
    let metrics = run.run_to_end();
    let report = RunReport::new(
        &metrics,
        setup.planner,
        setup.fixed_beta_gamma,
        setup.params.guided,
    )
    .with_mover_planning(setup.params.movers);
    Ok((run, report))
}

/// `dwa-studio run`.
pub fn run(arguments: &RunArgs) -> Result<(), CliError> {
    let map = arguments.map.load()?;
    let setup = planner_setup(&arguments.planner)?;
    // A log that cannot be written is refused before the run, not after thousands of cycles.
    if let Some(path) = &arguments.log {
        check_log_target(path)?;
    }
    let (run, report) = run_once(&map, &setup)?;
    if let Some(path) = &arguments.log {
        write_log(path, &run)?;
    }
    if arguments.json {
        let json = serde_json::to_string_pretty(&report)
            .map_err(|error| CliError::failure(format!("cannot encode JSON: {error}")))?;
        print_stdout(&format!("{json}\n"))?;
    } else {
        print_stdout(&report.text())?;
    }
    Ok(())
}

/// Checks that `--log` can be written: not a folder, and a file can be created where the
/// log will go (beside the real file when `path` is a link). A probe file is created and
/// removed at once; a missing or read-only folder is reported naming `path` (exit code 2).
fn check_log_target(path: &Path) -> Result<(), CliError> {
    if path.is_dir() {
        return Err(CliError::bad_input(format!(
            "{}: cannot write the log: it is a folder",
            path.display()
        )));
    }
    let target = dwa_planner::formats::save_target(path);
    let Some(name) = target.file_name() else {
        return Err(CliError::bad_input(format!(
            "{}: cannot write the log: the path names no file",
            path.display()
        )));
    };
    let mut probe_name = std::ffi::OsString::from(".");
    probe_name.push(name);
    probe_name.push(format!(".{}.probe", std::process::id()));
    let probe = target.with_file_name(probe_name);
    std::fs::File::create(&probe).map_err(|error| CliError::file(path, "create", &error))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Writes the run's trace CSV to `path` atomically (a temporary file beside it, renamed
/// over it), so that an interrupted run or a full disk leaves no half log.
fn write_log(path: &Path, run: &Run) -> Result<(), CliError> {
    let mut bytes = Vec::new();
    trace_csv::write_trace_csv(&mut bytes, run.trace())
        .map_err(|error| CliError::file(path, "write", &error))?;
    dwa_planner::formats::write_atomic(path, &bytes)
        .map_err(|error| CliError::bad_input(error.to_string()))
}
