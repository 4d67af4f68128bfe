//! `dwa-studio soak --maps N --seed S`: random maps, both planners, every cycle checked.
//!
//! Each map is generated from the seed alone (the planner's SplitMix64, so the maps do not depend
//! on any crate's random-number algorithm), written as RON text and read back with the real
//! parser (so the soak also exercises it), then driven by the improved planner and by the
//! original planner with one of the paper's fixed pairs, each local and guided. Runs go in parallel; each is wrapped
//! in `catch_unwind` so a panic is counted, not fatal. Per cycle the soak checks:
//!
//! - the chosen command lies in Vs ∩ Vd (recomputed here from the previous command);
//! - while an admissible candidate exists, the chosen one is admissible, not colliding, and the
//!   best-scoring admissible candidate (the first one among equals);
//! - with no admissible candidate the robot brakes and says so;
//! - the recorded counts match the captured candidates;
//! - no NaN anywhere in the trace, the candidates' terms or the metrics;
//! - without a sensor range no run ends `collided` (the planner sees every obstacle);
//! - on every fifth map, the run repeated with candidate capture off gives bit-identical
//!   metrics and trail (determinism, and capture does not change decisions).
//!
//! Then each map again with random movers, in static and predict mode, and one escape
//! scenario per map: see [`super::soak_movers`].

use std::fmt::Write as _;
use std::panic::{catch_unwind, AssertUnwindSafe};

use clap::{Args, ValueEnum};
use dwa_planner::{CycleRecord, FuzzySystem, Metrics, Outcome, Params, Twist, PAPER_PAIRS};
use rayon::prelude::*;

use super::maps::{parse_map_ron, Map};
use super::run::start_run;
use super::{print_stdout, CliError};

/// Flags of `dwa-studio soak`.
#[derive(Clone, Debug, Args)]
pub struct SoakArgs {
    /// Number of random maps (each is run by both planners).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1_000_000), allow_hyphen_values = true)]
    pub maps: u64,

    /// Seed of the map generator: the same seed gives the same maps and results.
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub seed: u64,

    /// Maximum control cycles per run (default: the planner's, 3000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=10_000_000), allow_hyphen_values = true)]
    pub max_steps: Option<u64>,

    /// Print the RON text of the map of each failing run.
    #[arg(long)]
    pub show_failing_maps: bool,

    /// Also soak this map file with every planner (repeatable; any format `run` reads).
    #[arg(long = "map", value_name = "FILE")]
    pub extra_maps: Vec<std::path::PathBuf>,

    /// For tests of the soak itself: break the improved run of map 0 on purpose, to show
    /// that a violation is reported and exits 1. Not a user feature, hidden from --help.
    #[arg(long, value_enum, hide = true, value_name = "FAULT")]
    pub inject_fault: Option<Fault>,
}

/// A fault `--inject-fault` puts into the improved run of map 0, at its first cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Fault {
    /// The recorded command is moved 1 m/s above the dynamic window.
    Window,
    /// The recorded clearance becomes NaN.
    Nan,
    /// The run panics.
    Panic,
}

/// The first-cycle record as `fault` spoils it (the planner's own record is left alone, so
/// the next cycle's window is computed from the real command and only one cycle fails).
fn inject(fault: Fault, record: &CycleRecord) -> CycleRecord {
    let mut spoiled = record.clone();
    match fault {
        Fault::Window => spoiled.twist.v_mps += 1.0,
        Fault::Nan => spoiled.clearance_m = f64::NAN,
        Fault::Panic => panic!("fault injected by --inject-fault panic"),
    }
    spoiled
}

/// Tolerance of the window check: the planner's samples are `lo + i·res` and `hi`, exact up to
/// rounding.
const WINDOW_TOLERANCE: f64 = 1e-9;

/// Sensor range used on every third map, so that the sensor model is soaked too.
pub(super) const SOAK_SENSOR_RANGE_M: f64 = 3.0;

pub use dwa_planner::random::SplitMix64;

/// The RON text of random map number `index` of `seed`: a border-less grid of 16–48 cells a
/// side at 0.25 or 0.5 m, random rectangles at 3–25 % density, sometimes a U-trap around the
/// goal, a random start (with a free neighbourhood) and goal (now and then inside an obstacle).
pub fn random_map_ron(seed: u64, index: u64) -> String {
    let mut rng = SplitMix64::new(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
    let width = rng.range(16, 48);
    let height = rng.range(16, 48);
    let resolution_m = if rng.unit() < 0.5 { 0.25 } else { 0.5 };
    // cells[iy][ix], iy = 0 at the bottom.
    let mut cells = vec![vec![false; width]; height];
    let density = 0.03 + 0.22 * rng.unit();
    let mut target = ((width * height) as f64 * density) as usize;
    while target > 0 {
        let w = rng.range(1, 4);
        let h = rng.range(1, 4);
        let x0 = rng.range(0, width - 1);
        let y0 = rng.range(0, height - 1);
        for row in cells.iter_mut().skip(y0).take(h) {
            for cell in row.iter_mut().skip(x0).take(w) {
                *cell = true;
            }
        }
        target = target.saturating_sub(w * h);
    }
    // `margin` cells from the border on every side (the border counts as an obstacle).
    let pick_free = |rng: &mut SplitMix64, cells: &[Vec<bool>], margin: usize| -> (usize, usize) {
        for _ in 0..10_000 {
            let ix = rng.range(margin, width - 1 - margin);
            let iy = rng.range(margin, height - 1 - margin);
            if !cells[iy][ix] {
                return (ix, iy);
            }
        }
        (margin, margin)
    };
    let (start_ix, start_iy) = pick_free(&mut rng, &cells, 1);
    // One goal in eight may land on an obstacle: the run must still end cleanly.
    let (goal_ix, goal_iy) = if rng.unit() < 0.125 {
        (rng.range(0, width - 1), rng.range(0, height - 1))
    } else {
        pick_free(&mut rng, &cells, 0)
    };
    if rng.unit() < 0.25 {
        // A U-trap around the goal, open toward the start's side: the local minimum DWA is known for.
        let open_left = start_ix < goal_ix;
        for dy in -2i64..=2 {
            for dx in -2i64..=2 {
                let on_ring = dx.abs() == 2 || dy.abs() == 2;
                let is_opening = if open_left { dx == -2 } else { dx == 2 };
                if on_ring && !is_opening {
                    let ix = goal_ix as i64 + dx;
                    let iy = goal_iy as i64 + dy;
                    let inside =
                        ix >= 0 && iy >= 0 && (ix as usize) < width && (iy as usize) < height;
                    if inside && (ix as usize, iy as usize) != (start_ix, start_iy) {
                        cells[iy as usize][ix as usize] = true;
                    }
                }
            }
        }
    }
    // The start is one cell from the border and it and its eight neighbours are free, so the
    // start pose has positive clearance (half a cell + one cell > robot radius at both
    // resolutions): a run that then collides is the planner's fault, not the map's.
    let near_start = |i: usize, center: usize| i + 1 >= center && i <= center + 1;
    for (iy, row) in cells.iter_mut().enumerate() {
        for (ix, cell) in row.iter_mut().enumerate() {
            if near_start(iy, start_iy) && near_start(ix, start_ix) {
                *cell = false;
            }
        }
    }
    let heading_deg = (rng.unit() * 360.0 - 180.0).round();
    let center = |i: usize| (i as f64 + 0.5) * resolution_m;

    let mut text = String::new();
    let _ = writeln!(text, "(");
    let _ = writeln!(text, "    name: \"soak seed {seed} map {index}\",");
    let _ = writeln!(text, "    resolution: {resolution_m:?},");
    let _ = writeln!(text, "    origin: (0.0, 0.0),");
    let _ = writeln!(
        text,
        "    start: (x: {:?}, y: {:?}, heading_deg: {heading_deg:?}),",
        center(start_ix),
        center(start_iy)
    );
    let _ = writeln!(
        text,
        "    goal: (x: {:?}, y: {:?}),",
        center(goal_ix),
        center(goal_iy)
    );
    let _ = writeln!(text, "    cells: [");
    for row in cells.iter().rev() {
        let line: String = row.iter().map(|&o| if o { '#' } else { '.' }).collect();
        let _ = writeln!(text, "        \"{line}\",");
    }
    let _ = writeln!(text, "    ],");
    let _ = writeln!(text, ")");
    text
}

/// Which planner a soak run uses.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SoakPlanner {
    Improved,
    Original(f64, f64),
    /// The improved planner following a global path.
    GuidedImproved,
    /// The original planner following a global path.
    GuidedOriginal(f64, f64),
}

/// The planners every soak map is run with, in report order.
const SOAK_PLANNER_NAMES: [&str; 4] =
    ["improved", "original", "guided improved", "guided original"];

impl SoakPlanner {
    fn name(self) -> &'static str {
        match self {
            SoakPlanner::Improved => SOAK_PLANNER_NAMES[0],
            SoakPlanner::Original(..) => SOAK_PLANNER_NAMES[1],
            SoakPlanner::GuidedImproved => SOAK_PLANNER_NAMES[2],
            SoakPlanner::GuidedOriginal(..) => SOAK_PLANNER_NAMES[3],
        }
    }

    fn params(self) -> Params {
        match self {
            SoakPlanner::Improved => Params::paper_improved(),
            SoakPlanner::Original(beta, gamma) => Params::paper_original(beta, gamma),
            SoakPlanner::GuidedImproved => Params {
                guided: true,
                ..Params::paper_improved()
            },
            SoakPlanner::GuidedOriginal(beta, gamma) => Params {
                guided: true,
                ..Params::paper_original(beta, gamma)
            },
        }
    }
}

/// The result of one soak run.
#[derive(Clone, Debug)]
struct RunResult {
    map_index: u64,
    planner: SoakPlanner,
    outcome: Option<Outcome>,
    violations: Vec<String>,
}

/// `dwa-studio soak`.
pub fn run(arguments: &SoakArgs) -> Result<(), CliError> {
    let max_steps = arguments
        .max_steps
        .map(|steps| {
            usize::try_from(steps)
                .map_err(|_| CliError::bad_input("--max-steps is too large for this machine"))
        })
        .transpose()?;
    let seed = arguments.seed;

    // Maps that the parser refuses (a start outside, say) would be a generator bug; they are
    // reported as violations, not skipped, so that the soak cannot quietly test less.
    let jobs: Vec<(u64, SoakPlanner)> = (0..arguments.maps)
        .flat_map(|index| {
            let (beta, gamma) = PAPER_PAIRS[(index % PAPER_PAIRS.len() as u64) as usize];
            [
                (index, SoakPlanner::Improved),
                (index, SoakPlanner::Original(beta, gamma)),
                (index, SoakPlanner::GuidedImproved),
                (index, SoakPlanner::GuidedOriginal(beta, gamma)),
            ]
        })
        .collect();

    // The extra maps are loaded first: one that cannot be read is a bad input (exit 2).
    let mut extra = Vec::new();
    for path in &arguments.extra_maps {
        extra.push(super::maps::load_map(path)?);
    }
    let extra_jobs: Vec<(u64, SoakPlanner)> = (0..extra.len() as u64)
        .flat_map(|k| {
            let index = arguments.maps + k;
            let (beta, gamma) = PAPER_PAIRS[0];
            [
                (index, SoakPlanner::Improved),
                (index, SoakPlanner::Original(beta, gamma)),
                (index, SoakPlanner::GuidedImproved),
                (index, SoakPlanner::GuidedOriginal(beta, gamma)),
            ]
        })
        .collect();
    let jobs: Vec<(u64, SoakPlanner)> = jobs.into_iter().chain(extra_jobs).collect();
    let map_of = |index: u64| -> Result<Map, String> {
        match index.checked_sub(arguments.maps) {
            Some(k) => Ok(extra[k as usize].clone()),
            None => parse_map_ron(
                &random_map_ron(seed, index),
                &format!("soak-{seed}-{index}.ron"),
            )
            .map_err(|error| format!("generated map refused by the parser: {error}")),
        }
    };

    let fuzzy = FuzzySystem::paper();
    let mut results: Vec<RunResult> = jobs
        .into_par_iter()
        .map(|(index, planner)| {
            let fault = arguments
                .inject_fault
                .filter(|_| index == 0 && planner == SoakPlanner::Improved);
            soak_one(map_of(index), index, planner, max_steps, &fuzzy, fault)
        })
        .collect();
    results.sort_by_key(|result| (result.map_index, result.planner.name()));

    let mut report = String::new();
    let _ = writeln!(
        report,
        "soak: {} maps from seed {seed} and {} named, {} runs (improved and original, local and guided)",
        arguments.maps,
        extra.len(),
        results.len()
    );
    for planner in SOAK_PLANNER_NAMES {
        let count = |wanted: Option<Outcome>| {
            results
                .iter()
                .filter(|r| r.planner.name() == planner && r.outcome == wanted)
                .count()
        };
        let _ = writeln!(
            report,
            "{planner:<16} reached {:>4}  collided {:>4}  stuck {:>4}  timeout {:>4}  no_path {:>4}  unfinished {:>4}",
            count(Some(Outcome::Reached)),
            count(Some(Outcome::Collided)),
            count(Some(Outcome::Stuck)),
            count(Some(Outcome::Timeout)),
            count(Some(Outcome::NoPath)),
            count(None),
        );
    }

    let failing: Vec<&RunResult> = results
        .iter()
        .filter(|result| !result.violations.is_empty())
        .collect();
    let violation_count: usize = failing.iter().map(|result| result.violations.len()).sum();
    let _ = writeln!(report, "violations: {violation_count}");
    for result in &failing {
        for violation in result.violations.iter().take(5) {
            let _ = writeln!(
                report,
                "  map {} ({}): {violation}",
                result.map_index,
                planner_label(result.planner)
            );
        }
        if result.violations.len() > 5 {
            let _ = writeln!(report, "  … and {} more", result.violations.len() - 5);
        }
        if arguments.show_failing_maps {
            match result.map_index.checked_sub(arguments.maps) {
                Some(k) => {
                    let _ = writeln!(report, "{}", arguments.extra_maps[k as usize].display());
                }
                None => {
                    let _ = writeln!(report, "{}", random_map_ron(seed, result.map_index));
                }
            }
        }
    }
    let mover_violations =
        super::soak_movers::soak_movers_part(seed, arguments.maps, max_steps, &mut report);
    let violation_count = violation_count + mover_violations;
    print_stdout(&report)?;
    if violation_count > 0 {
        return Err(CliError::failure(format!(
            "soak failed: {violation_count} violations in {} of {} runs (seed {seed}; --show-failing-maps prints the maps)",
            failing.len(),
            results.len()
        )));
    }
    Ok(())
}

fn planner_label(planner: SoakPlanner) -> String {
    match planner {
        SoakPlanner::Improved | SoakPlanner::GuidedImproved => planner.name().to_string(),
        SoakPlanner::Original(beta, gamma) | SoakPlanner::GuidedOriginal(beta, gamma) => {
            format!("{} β = {beta}, γ = {gamma}", planner.name())
        }
    }
}

/// One run, every cycle checked; a panic becomes a violation.
fn soak_one(
    map: Result<Map, String>,
    index: u64,
    planner: SoakPlanner,
    max_steps: Option<usize>,
    fuzzy: &FuzzySystem,
    fault: Option<Fault>,
) -> RunResult {
    let mut result = RunResult {
        map_index: index,
        planner,
        outcome: None,
        violations: Vec::new(),
    };
    let map = match map {
        Ok(map) => map,
        Err(error) => {
            result.violations.push(error);
            return result;
        }
    };
    let mut params = planner.params();
    if index % 3 == 2 {
        params.sensor_range_m = Some(SOAK_SENSOR_RANGE_M);
    }
    if let Some(max_steps) = max_steps {
        params.max_steps = max_steps;
    }
    let repeat = index.is_multiple_of(5);
    let checked = catch_unwind(AssertUnwindSafe(|| {
        drive_and_check(&map, params, fuzzy.clone(), repeat, fault)
    }));
    match checked {
        Ok((outcome, violations)) => {
            result.outcome = outcome;
            result.violations = violations;
        }
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|text| text.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown payload".to_string());
            result.violations.push(format!("panic: {message}"));
        }
    }
    result
}

/// Runs to the end with candidate capture on, checking each cycle as it is made; with
/// `repeat`, runs again without capture and compares. `fault` spoils the first cycle's
/// record before it is checked (`--inject-fault`).
fn drive_and_check(
    map: &Map,
    params: Params,
    fuzzy: FuzzySystem,
    repeat: bool,
    fault: Option<Fault>,
) -> (Option<Outcome>, Vec<String>) {
    let mut violations = Vec::new();
    let sensor_on = params.sensor_range_m.is_some();
    let checked_params = params.clone();
    let repeat_with = repeat.then(|| (params.clone(), fuzzy.clone()));
    let mut run = match start_run(map, params, fuzzy) {
        Ok(run) => run,
        Err(error) => {
            violations.push(format!("paper parameters refused: {error}"));
            return (None, violations);
        }
    };
    run.set_capture_candidates(true);
    let mut previous = Twist::default();
    let mut checked_cycles = 0usize;
    let mut stall_watch = StallWatch::default();
    // The planner must end every run by max_steps; the bound guards the soak against a
    // planner that never does.
    let cycle_limit = checked_params.max_steps.saturating_add(1);
    let mut outcome = None;
    while outcome.is_none() && checked_cycles <= cycle_limit {
        outcome = run.step();
        let trace = run.trace();
        while checked_cycles < trace.len() {
            let record = &trace[checked_cycles];
            let spoiled = fault
                .filter(|_| checked_cycles == 0)
                .map(|fault| inject(fault, record));
            check_cycle(
                checked_cycles,
                spoiled.as_ref().unwrap_or(record),
                previous,
                &checked_params,
                &mut violations,
            );
            stall_watch.check(checked_cycles, record, &mut violations);
            previous = record.twist;
            checked_cycles += 1;
        }
        if violations.len() > 50 {
            violations.push("too many violations; run abandoned".to_string());
            break;
        }
    }
    if outcome.is_none() && violations.is_empty() {
        violations.push(format!(
            "run did not end within max_steps = {}",
            checked_params.max_steps
        ));
    }
    check_metrics(&run.metrics(), &mut violations);
    if outcome == Some(Outcome::Collided) && !sensor_on {
        violations.push(format!(
            "collided at cycle {} although the planner knew every obstacle (no sensor range)",
            run.trace().len()
        ));
    }
    if let Some((params, fuzzy)) = repeat_with {
        match start_run(map, params, fuzzy) {
            Ok(mut again) => {
                let metrics = again.run_to_end();
                if metrics != run.metrics() || again.trail() != run.trail() {
                    violations.push(
                        "the same run without candidate capture gave different results".to_string(),
                    );
                }
            }
            Err(error) => violations.push(format!("repeat run refused: {error}")),
        }
    }
    (outcome, violations)
}

/// Checks that a guided run starts a recovery only after a stall: no progress of
/// `guide::PROGRESS_M` along the path over the last `guide::STALL_CYCLES` cycles (since the
/// path was last planned), or no admissible command at rest.
#[derive(Default)]
struct StallWatch {
    /// Path to go per cycle since the last replan or recovery.
    to_go: Vec<f64>,
    /// The previous cycle's recovery phase.
    recovering: bool,
}

impl StallWatch {
    fn check(&mut self, cycle: usize, record: &CycleRecord, violations: &mut Vec<String>) {
        use dwa_planner::guide::{RecoveryPhase, PROGRESS_M, STALL_CYCLES};
        let Some(guide) = &record.guide else {
            return;
        };
        let recovering = guide.recovery != RecoveryPhase::None;
        if guide.replanned {
            self.to_go.clear();
        }
        if recovering && !self.recovering {
            let at_rest = record.braked;
            let window = &self.to_go[self.to_go.len().saturating_sub(STALL_CYCLES)..];
            let best_before = window.iter().copied().fold(f64::INFINITY, f64::min);
            let progressed = window.len() >= STALL_CYCLES
                && window
                    .first()
                    .is_some_and(|&first| first - best_before >= PROGRESS_M + 1e-9);
            if !at_rest && (window.len() < STALL_CYCLES || progressed) {
                violations.push(format!(
                    "cycle {cycle}: a recovery started without a stall ({} cycles on this path, \
                     {:.3} m of progress in the last ones)",
                    window.len(),
                    window.first().map_or(0.0, |&first| first - best_before)
                ));
            }
        }
        if !recovering && self.recovering {
            // The stall clock starts again after a recovery.
            self.to_go.clear();
        }
        self.recovering = recovering;
        self.to_go.push(guide.path_to_go_m);
    }
}

/// The invariants of one control cycle.
pub(super) fn check_cycle(
    cycle: usize,
    record: &CycleRecord,
    previous: Twist,
    params: &Params,
    violations: &mut Vec<String>,
) {
    let mut fail = |message: String| violations.push(format!("cycle {cycle}: {message}"));

    let numbers = [
        ("time_s", record.time_s),
        ("x", record.pose.x),
        ("y", record.pose.y),
        ("heading_rad", record.pose.heading_rad),
        ("v_mps", record.twist.v_mps),
        ("omega_radps", record.twist.omega_radps),
        ("clearance_m", record.clearance_m),
        ("d_o_m", record.d_o_m),
        ("d_g_m", record.d_g_m),
        ("alpha", record.weights.alpha),
        ("beta", record.weights.beta),
        ("gamma", record.weights.gamma),
        ("theta", record.weights.theta),
    ];
    for (name, value) in numbers {
        if value.is_nan() {
            fail(format!("{name} is NaN"));
        }
    }
    if record.rule_strengths.iter().any(|s| s.is_nan()) {
        fail("a rule strength is NaN".to_string());
    }

    // Vs ∩ Vd from the previous command, computed here independently of the planner. A
    // recovery may back up (below Vs, at most the back-up speed); after it, while the
    // velocity is still outside Vs, the window is the reachable value nearest to Vs.
    let recovering = record
        .guide
        .is_some_and(|g| g.recovery != dwa_planner::guide::RecoveryPhase::None);
    let dt_s = params.dt_s;
    let v_min = if recovering {
        params
            .v_min_mps
            .min(-dwa_planner::guide::recovery::BACKUP_SPEED_MPS)
    } else {
        params.v_min_mps
    };
    let axis = |now: f64, accel: f64, min: f64, max: f64| {
        let (reach_lo, reach_hi) = (now - accel * dt_s, now + accel * dt_s);
        let (lo, hi) = (min.max(reach_lo), max.min(reach_hi));
        if lo <= hi {
            (lo, hi)
        } else if reach_hi < min {
            (reach_hi, reach_hi)
        } else {
            (reach_lo, reach_lo)
        }
    };
    let (v_lo, v_hi) = axis(previous.v_mps, params.accel_v_mps2, v_min, params.v_max_mps);
    let (w_lo, w_hi) = axis(
        previous.omega_radps,
        params.accel_omega_radps2,
        params.omega_min_radps,
        params.omega_max_radps,
    );
    let twist = record.twist;
    let inside = twist.v_mps >= v_lo - WINDOW_TOLERANCE
        && twist.v_mps <= v_hi + WINDOW_TOLERANCE
        && twist.omega_radps >= w_lo - WINDOW_TOLERANCE
        && twist.omega_radps <= w_hi + WINDOW_TOLERANCE;
    if !inside {
        fail(format!(
            "chosen (v, ω) = ({}, {}) outside Vs ∩ Vd = [{v_lo}, {v_hi}] × [{w_lo}, {w_hi}]",
            twist.v_mps, twist.omega_radps
        ));
    }

    let Some(candidates) = &record.candidates else {
        fail("candidates not captured although capture is on".to_string());
        return;
    };
    if candidates.len() != record.candidate_count {
        fail(format!(
            "candidate_count {} but {} captured",
            record.candidate_count,
            candidates.len()
        ));
    }
    let admissible: Vec<usize> = (0..candidates.len())
        .filter(|&i| candidates[i].admissible)
        .collect();
    if admissible.len() != record.admissible_count {
        fail(format!(
            "admissible_count {} but {} captured candidates are admissible",
            record.admissible_count,
            admissible.len()
        ));
    }
    for (i, candidate) in candidates.iter().enumerate() {
        if candidate.clearance_m.is_nan() {
            fail(format!("candidate {i}: clearance is NaN"));
        }
        if candidate.admissible && candidate.colliding {
            fail(format!("candidate {i} is admissible and colliding"));
        }
        if candidate.admissible {
            let terms = [
                candidate.head,
                candidate.dist,
                candidate.vel,
                candidate.goal,
                candidate.score,
            ];
            if terms.iter().any(|t| t.is_nan()) {
                fail(format!("candidate {i}: a term or the score is NaN"));
            }
        }
    }

    if recovering {
        // The recovery's command replaces the planner's choice.
        if record.chosen_index.is_some() {
            fail("a candidate is chosen during a recovery".to_string());
        }
        return;
    }
    match (admissible.is_empty(), record.chosen_index) {
        (false, None) => fail(format!(
            "{} admissible candidates but none chosen",
            admissible.len()
        )),
        (false, Some(chosen)) => match candidates.get(chosen) {
            None => fail(format!("chosen index {chosen} out of range")),
            Some(best) => {
                if !best.admissible || best.colliding {
                    fail(format!(
                        "chose candidate {chosen} (admissible {}, colliding {}) while an admissible one existed",
                        best.admissible, best.colliding
                    ));
                }
                if best.twist != record.twist {
                    fail(format!(
                        "executed twist differs from chosen candidate {chosen}"
                    ));
                }
                if record.braked {
                    fail("braked although an admissible candidate existed".to_string());
                }
                // Maximal score; among equals the first in lattice order.
                for &i in &admissible {
                    let other = candidates[i].score;
                    if other > best.score || (other == best.score && i < chosen) {
                        fail(format!(
                            "candidate {i} (score {other}) beats chosen {chosen} (score {})",
                            best.score
                        ));
                        break;
                    }
                }
            }
        },
        (true, chosen) => {
            if !record.braked {
                fail("no admissible candidate but not braking".to_string());
            }
            if let Some(chosen) = chosen {
                fail(format!(
                    "chose candidate {chosen} although none is admissible"
                ));
            }
        }
    }
}

/// The metrics of a finished run: all numbers, none NaN.
fn check_metrics(metrics: &Metrics, violations: &mut Vec<String>) {
    let values = [
        ("time_s", metrics.time_s),
        ("path_length_m", metrics.path_length_m),
        ("min_clearance_m", metrics.min_clearance_m),
        ("mean_speed_mps", metrics.mean_speed_mps),
        ("mean_abs_dv", metrics.mean_abs_dv),
        (
            "accel_sign_changes_per_100",
            metrics.accel_sign_changes_per_100,
        ),
        ("total_turn_rad", metrics.total_turn_rad),
    ];
    for (name, value) in values {
        if value.is_nan() {
            violations.push(format!("metric {name} is NaN"));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_is_deterministic_and_spread() {
        let mut a = SplitMix64::new(7);
        let mut b = SplitMix64::new(7);
        let first: Vec<u64> = (0..4).map(|_| a.next_u64()).collect();
        let second: Vec<u64> = (0..4).map(|_| b.next_u64()).collect();
        assert_eq!(first, second);
        assert_ne!(first[0], first[1]);
        let mut rng = SplitMix64::new(1);
        for _ in 0..1000 {
            let u = rng.unit();
            assert!((0.0..1.0).contains(&u));
            let r = rng.range(3, 5);
            assert!((3..=5).contains(&r));
        }
    }

    #[test]
    fn random_maps_depend_on_seed_and_index_only() {
        assert_eq!(random_map_ron(1, 3), random_map_ron(1, 3));
        assert_ne!(random_map_ron(1, 3), random_map_ron(1, 4));
        assert_ne!(random_map_ron(1, 3), random_map_ron(2, 3));
    }

    #[test]
    fn random_maps_parse() {
        for index in 0..50 {
            let text = random_map_ron(42, index);
            if let Err(error) = parse_map_ron(&text, "soak.ron") {
                panic!("map {index} refused: {error}\n{text}");
            }
        }
    }

    /// A real cycle record of a small open map, after a few cycles.
    fn real_record() -> (CycleRecord, Twist, Params) {
        let grid = dwa_planner::Grid::new(20, 20, 0.5, [0.0, 0.0]);
        let start = dwa_planner::Pose {
            x: 2.0,
            y: 2.0,
            heading_rad: 0.0,
        };
        let params = Params::paper_improved();
        let mut run = dwa_planner::Run::from_parts(
            grid,
            start,
            [8.0, 8.0],
            params.clone(),
            FuzzySystem::paper(),
        )
        .expect("run starts");
        run.set_capture_candidates(true);
        for _ in 0..5 {
            run.step();
        }
        let trace = run.trace();
        (trace[4].clone(), trace[3].twist, params)
    }

    fn violations_of(record: &CycleRecord, previous: Twist, params: &Params) -> Vec<String> {
        let mut violations = Vec::new();
        check_cycle(4, record, previous, params, &mut violations);
        violations
    }

    #[test]
    fn an_honest_cycle_passes() {
        let (record, previous, params) = real_record();
        assert!(record.admissible_count > 0);
        assert_eq!(
            violations_of(&record, previous, &params),
            Vec::<String>::new()
        );
    }

    #[test]
    fn a_command_outside_the_window_is_caught() {
        let (mut record, previous, params) = real_record();
        record.twist.v_mps = previous.v_mps + 0.5;
        let found = violations_of(&record, previous, &params);
        assert!(
            found.iter().any(|v| v.contains("outside Vs ∩ Vd")),
            "{found:?}"
        );
    }

    #[test]
    fn choosing_a_worse_or_inadmissible_candidate_is_caught() {
        let (mut record, previous, params) = real_record();
        let candidates = record.candidates.clone().expect("captured");
        let chosen = record.chosen_index.expect("chosen");
        let worse = (0..candidates.len())
            .find(|&i| candidates[i].admissible && candidates[i].score < candidates[chosen].score)
            .expect("a worse admissible candidate exists on an open map");
        record.chosen_index = Some(worse);
        record.twist = candidates[worse].twist;
        let found = violations_of(&record, previous, &params);
        assert!(
            found.iter().any(|v| v.contains("beats chosen")),
            "{found:?}"
        );

        let (mut record, previous, params) = real_record();
        if let Some(candidates) = record.candidates.as_mut() {
            let chosen = record.chosen_index.expect("chosen");
            candidates[chosen].admissible = false;
            candidates[chosen].colliding = true;
        }
        let found = violations_of(&record, previous, &params);
        assert!(
            found
                .iter()
                .any(|v| v.contains("while an admissible one existed")
                    || v.contains("admissible_count")),
            "{found:?}"
        );
    }

    #[test]
    fn nan_is_caught() {
        let (mut record, previous, params) = real_record();
        record.d_g_m = f64::NAN;
        let found = violations_of(&record, previous, &params);
        assert!(
            found.iter().any(|v| v.contains("d_g_m is NaN")),
            "{found:?}"
        );
    }
}
