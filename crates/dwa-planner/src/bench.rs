//! The planner timings of the benchmark report, shared by `dwa-studio bench` and the criterion
//! benches in `benches/planner.rs`.
//!
//! Everything here is single-threaded and uses only `std`: [`std::time::Instant`] around short
//! batches of repetitions, the median over the batches, and [`std::hint::black_box`] so that
//! the optimiser cannot drop or hoist the work. The set-up functions (fixed mid-run states,
//! the random maps) are public so that the criterion benches time exactly the same inputs.
//!
//! Timings depend on the machine and its load; the report says nothing about either. Only the
//! naive check ([`naive_check`]) is a correctness statement: the fast cycle and the naive
//! reference must pick the same command, else [`run_benchmarks`] fails.

use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

use serde::Serialize;

use crate::field::DistanceField;
use crate::fuzzy::{FuzzyController, FuzzySystem};
use crate::grid::{CellRect, Grid};
use crate::guide::Guide;
use crate::io::builtin_map1;
use crate::map::Map;
use crate::movers::{MoverShape, TrackedMover};
use crate::naive::naive_plan;
use crate::params::Params;
use crate::planner::{Decision, Guidance, PlanRequest, Planner, World};
pub use crate::random::{random_grid, SplitMix64};
use crate::robot::{Pose, Twist};
use crate::run::experiment::try_experiment_on;
use crate::run::Run;

/// The figures of the benchmark report (JSON keys as named there), plus the absolute cycle time on
/// the many-obstacles map behind its ratio.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchReport {
    /// One improved-planner cycle, paper window (≈95 candidates × 30 poses), Map 1 mid-run.
    pub cycle_paper_us: f64,
    /// The same kind of cycle for a 0.5 × 0.3 m rectangle footprint (exact polygon
    /// clearance, [`crate::footprint`]), Map 1 mid-run of the rectangle's own run.
    pub cycle_paper_rect_us: f64,
    /// The same state with v resolution 0.001 m/s and ω resolution 0.1 °/s (≈3 700 candidates).
    pub cycle_dense_us: f64,
    /// The same cycle as `cycle_paper_us` by the naive reference ([`crate::naive::naive_plan`]).
    pub cycle_paper_naive_us: f64,
    /// `cycle_paper_naive_us / cycle_paper_us`.
    pub speedup_vs_naive: f64,
    /// The paper cycle on the 12 × 12 m, 0.05 m, 40 %-occupied map.
    pub cycle_many_obstacles_us: f64,
    /// `cycle_many_obstacles_us / cycle_paper_us`.
    pub cycle_many_obstacles_ratio: f64,
    /// Building the distance field of a 240 × 240 grid (10 % random obstacles).
    pub field_build_ms_240: f64,
    /// Building the distance field of a 2000 × 2000 grid (10 % random obstacles).
    pub field_build_ms_2000: f64,
    /// Updating the 2000 × 2000 field after painting (or erasing) a 10 × 10 cell square.
    pub field_update_ms_2000: f64,
    /// One fuzzy inference (β, γ, θ) of the compiled controller, inputs varying.
    pub fuzzy_infer_ns: f64,
    /// A whole improved run on Map 1, from construction to the end.
    pub run_map1_ms: f64,
    /// The whole experiment table (five fixed pairs and the improved planner) on Map 1.
    pub experiment_map1_ms: f64,
    /// One global path across a 600 × 600 office floor at 0.05 m, clearances not cached.
    pub global_plan_ms_600: f64,
    /// The same on a 2000 × 2000 floor of the same offices.
    pub global_plan_ms_2000: f64,
    /// One guided cycle on Map 1 from the paper cycle's state, with the path upkeep of a
    /// whole guided run (its global paths) spread over that run's cycles.
    pub cycle_guided_us: f64,
    /// Runs per second of a batch of the improved planner over [`BATCH_MAPS`] generated
    /// random maps, all cores.
    pub batch_runs_per_s: f64,
    /// The 441-pair sweep (β, γ ∈ 0:2:0.1) of Map 1, all cores, seconds.
    pub sweep_map1_s: f64,
    /// One predict cycle of the paper state (disc robot) among 5 disc movers around the
    /// robot ([`movers_around`]).
    pub cycle_movers_us: f64,
    /// The same for the 0.5 × 0.3 m rectangle robot of `cycle_paper_rect_us` among 5
    /// rectangle movers (every pose near a mover is a parry2d polygon–cuboid query).
    pub cycle_movers_rect_us: f64,
    /// What was measured, for the human table (not serialised: the JSON has only figures).
    #[serde(skip)]
    pub notes: Vec<String>,
    /// Per timed figure (key, value in the key's unit): the mean time this thread spent on a
    /// CPU, where the system reports it. On a loaded machine the wall-clock figures include
    /// waiting for a core; this does not. Not serialised.
    #[serde(skip)]
    pub cpu: Vec<(&'static str, f64)>,
}

/// Whether a figure must stay at most or at least its goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoalKind {
    /// The figure must be at most the limit.
    AtMost,
    /// The figure must be at least the limit.
    AtLeast,
}

/// The goals of the figures, by JSON key (figures without a goal are not listed).
pub const GOALS: [(&str, GoalKind, f64); 16] = [
    ("cycle_paper_us", GoalKind::AtMost, 10.0),
    ("cycle_paper_rect_us", GoalKind::AtMost, 40.0),
    ("cycle_dense_us", GoalKind::AtMost, 400.0),
    ("speedup_vs_naive", GoalKind::AtLeast, 50.0),
    ("cycle_many_obstacles_ratio", GoalKind::AtMost, 1.5),
    ("field_build_ms_2000", GoalKind::AtMost, 100.0),
    ("field_update_ms_2000", GoalKind::AtMost, 2.0),
    ("fuzzy_infer_ns", GoalKind::AtMost, 2000.0),
    ("run_map1_ms", GoalKind::AtMost, 10.0),
    ("experiment_map1_ms", GoalKind::AtMost, 60.0),
    ("global_plan_ms_600", GoalKind::AtMost, 10.0),
    ("global_plan_ms_2000", GoalKind::AtMost, 120.0),
    ("cycle_guided_us", GoalKind::AtMost, 12.0),
    ("batch_runs_per_s", GoalKind::AtLeast, 300.0),
    ("sweep_map1_s", GoalKind::AtMost, 2.5),
    ("cycle_movers_us", GoalKind::AtMost, 50.0),
];

impl BenchReport {
    /// Every figure as (JSON key, value), in the order of the benchmark report.
    pub fn figures(&self) -> [(&'static str, f64); 20] {
        [
            ("cycle_paper_us", self.cycle_paper_us),
            ("cycle_paper_rect_us", self.cycle_paper_rect_us),
            ("cycle_dense_us", self.cycle_dense_us),
            ("cycle_paper_naive_us", self.cycle_paper_naive_us),
            ("speedup_vs_naive", self.speedup_vs_naive),
            ("cycle_many_obstacles_us", self.cycle_many_obstacles_us),
            (
                "cycle_many_obstacles_ratio",
                self.cycle_many_obstacles_ratio,
            ),
            ("field_build_ms_240", self.field_build_ms_240),
            ("field_build_ms_2000", self.field_build_ms_2000),
            ("field_update_ms_2000", self.field_update_ms_2000),
            ("fuzzy_infer_ns", self.fuzzy_infer_ns),
            ("run_map1_ms", self.run_map1_ms),
            ("experiment_map1_ms", self.experiment_map1_ms),
            ("global_plan_ms_600", self.global_plan_ms_600),
            ("global_plan_ms_2000", self.global_plan_ms_2000),
            ("cycle_guided_us", self.cycle_guided_us),
            ("batch_runs_per_s", self.batch_runs_per_s),
            ("sweep_map1_s", self.sweep_map1_s),
            ("cycle_movers_us", self.cycle_movers_us),
            ("cycle_movers_rect_us", self.cycle_movers_rect_us),
        ]
    }

    /// The keys whose figure misses its goal (empty when all are met).
    pub fn missed_goals(&self) -> Vec<&'static str> {
        let figures = self.figures();
        GOALS
            .iter()
            .filter(|(key, kind, limit)| {
                let value = figures
                    .iter()
                    .find(|(k, _)| k == key)
                    .map_or(f64::NAN, |&(_, v)| v);
                !meets(value, *kind, *limit)
            })
            .map(|&(key, _, _)| key)
            .collect()
    }

    /// The human table: figure, value, goal and whether it is met, then the notes.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:<28} {:>12}  {:<10} {:<7} {:>12}",
            "figure", "value", "goal", "", "on-CPU"
        );
        for (key, value) in self.figures() {
            let goal = GOALS.iter().find(|(k, _, _)| *k == key);
            let (goal_text, verdict) = match goal {
                Some(&(_, kind, limit)) => (
                    format!(
                        "{} {limit}",
                        if kind == GoalKind::AtMost { "<=" } else { ">=" }
                    ),
                    if meets(value, kind, limit) {
                        "ok"
                    } else {
                        "MISSED"
                    },
                ),
                None => (String::new(), ""),
            };
            let cpu = self
                .cpu
                .iter()
                .find(|(k, _)| *k == key)
                .map_or(String::new(), |(_, v)| format!("{v:.3}"));
            let _ = writeln!(
                out,
                "{key:<28} {value:>12.3}  {goal_text:<10} {verdict:<7} {cpu:>12}"
            );
        }
        let _ = writeln!(
            out,
            "value: median wall-clock time over short batches, the lowest of the rounds (three; one when quick); on-CPU: mean time this thread ran in that round"
        );
        for note in &self.notes {
            let _ = writeln!(out, "  {note}");
        }
        out
    }
}

fn meets(value: f64, kind: GoalKind, limit: f64) -> bool {
    match kind {
        GoalKind::AtMost => value <= limit,
        GoalKind::AtLeast => value >= limit,
    }
}

/// How long to measure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BenchOptions {
    /// Few, short batches: for tests and smoke checks (the figures are then rough).
    pub quick: bool,
}

impl BenchOptions {
    /// The real measurement (a few seconds to a minute, depending on the machine).
    pub fn full() -> Self {
        Self { quick: false }
    }

    /// A smoke run: every figure, measured once or twice.
    pub fn quick() -> Self {
        Self { quick: true }
    }
}

/// Median-of-batches timing: each batch repeats the work enough times to last about
/// `batch_s`, the figure is the median over the batches of the time per repetition.
///
/// Batches are short (0.5 ms, well below a scheduler time slice) so that on a loaded machine
/// most of them run without being preempted and the median is the undisturbed time; work
/// longer than that is timed one call per batch.
#[derive(Clone, Copy, Debug)]
struct Timer {
    batches: usize,
    /// Batches for work that takes longer than a batch by itself: at most this many, fewer
    /// (but at least 3) when they would take longer than `slow_budget_s` together.
    slow_batches: usize,
    slow_budget_s: f64,
    batch_s: f64,
}

impl Timer {
    fn new(options: &BenchOptions) -> Self {
        if options.quick {
            Self {
                batches: 3,
                slow_batches: 1,
                slow_budget_s: 0.0,
                batch_s: 2e-4,
            }
        } else {
            // 401 batches: 0.2 s a figure, so that a slow spell of the machine shorter than
            // 0.1 s cannot move the median.
            Self {
                batches: 401,
                slow_batches: 51,
                slow_budget_s: 3.0,
                batch_s: 5e-4,
            }
        }
    }

    /// Seconds per call of `work`: the median over the batches of the wall-clock time, and,
    /// where the system reports it, the mean on-CPU time of this thread per call.
    fn time(&self, mut work: impl FnMut()) -> Timing {
        // Warm caches and branch predictors once, then calibrate on a second call.
        work();
        let t = Instant::now();
        work();
        let once_s = t.elapsed().as_secs_f64();
        let (batches, calls) = if once_s >= self.batch_s {
            let affordable = (self.slow_budget_s / once_s) as usize;
            (
                affordable
                    .clamp(3, self.slow_batches.max(3))
                    .min(self.slow_batches),
                1,
            )
        } else {
            let calls = (self.batch_s / once_s.max(1e-9)).ceil();
            (self.batches, calls.min(1e7) as usize)
        };
        let cpu_before = thread_cpu_ns();
        let mut per_call_s: Vec<f64> = (0..batches)
            .map(|_| {
                let t = Instant::now();
                for _ in 0..calls {
                    work();
                }
                t.elapsed().as_secs_f64() / calls as f64
            })
            .collect();
        let cpu_s = match (cpu_before, thread_cpu_ns()) {
            (Some(a), Some(b)) if b >= a => Some((b - a) as f64 * 1e-9 / (batches * calls) as f64),
            _ => None,
        };
        Timing {
            wall_s: median(&mut per_call_s),
            cpu_s,
        }
    }
}

/// One measured figure, seconds per call.
#[derive(Clone, Copy, Debug)]
struct Timing {
    /// Median over the batches of the wall-clock time (the figure).
    wall_s: f64,
    /// Mean on-CPU time of the measuring thread (Linux only; for context on a loaded machine).
    cpu_s: Option<f64>,
}

/// Nanoseconds this thread has run on a CPU, from `/proc/thread-self/schedstat` (Linux; the
/// kernel updates it at ticks and context switches, so it is only good over many
/// milliseconds). `None` where unavailable.
pub fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// The 1, 5 and 15 minute load averages (Linux), for the notes.
fn load_average() -> Option<String> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let parts: Vec<&str> = text.split_whitespace().take(3).collect();
    (parts.len() == 3).then(|| parts.join(" "))
}

/// Rounds of every figure in a full run (see `run_benchmarks`).
const ROUNDS: usize = 3;

/// Collects the on-CPU times next to the figures.
struct Recorder {
    timer: Timer,
    /// Per key, its best round so far: the wall-clock figure and that round's on-CPU time.
    best: Vec<(&'static str, f64, Option<f64>)>,
}

impl Recorder {
    /// Times `work` for figure `key`; `scale` converts seconds per call into the key's unit
    /// (e.g. 1e6 for µs, or 1e9 / 256 for ns per inference of a 256-inference call).
    fn figure(&mut self, key: &'static str, scale: f64, work: impl FnMut()) -> f64 {
        let timing = self.timer.time(work);
        let round = (
            key,
            timing.wall_s * scale,
            timing.cpu_s.map(|cpu_s| cpu_s * scale),
        );
        match self.best.iter_mut().find(|(k, _, _)| *k == key) {
            Some(best) if best.1 <= round.1 => {}
            Some(best) => *best = round,
            None => self.best.push(round),
        }
        round.1
    }

    /// The lowest figure timed for `key` (NaN if it never was).
    fn best(&self, key: &str) -> f64 {
        self.best
            .iter()
            .find(|(k, _, _)| *k == key)
            .map_or(f64::NAN, |&(_, wall, _)| wall)
    }

    /// The on-CPU time of each figure's best round, where the system reports it.
    fn cpu(&self) -> Vec<(&'static str, f64)> {
        self.best
            .iter()
            .filter_map(|&(key, _, cpu)| Some((key, cpu?)))
            .collect()
    }
}

/// The median (the upper one of an even count). `values` must not be empty.
fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Frees every cell that comes within `radius_m` of `(x, y)`.
pub fn clear_disc(grid: &mut Grid, x: f64, y: f64, radius_m: f64) {
    let res = grid.resolution_m();
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            let [cx, cy] = grid.cell_min_corner_m(ix, iy);
            if crate::naive::distance_point_square(x, y, cx, cy, res) < radius_m {
                grid.set(ix, iy, false);
            }
        }
    }
}

/// Map 1 of the paper, the built-in one ([`crate::io::builtin_map1`]).
pub fn map1() -> Map {
    builtin_map1()
}

/// One planner input frozen for timing: the field of what the planner knows, the robot's pose
/// and velocity, the goal, and the parameters of the cycle.
#[derive(Clone, Debug)]
pub struct CycleState {
    /// What the state stands for (for the table).
    pub label: String,
    /// The grid the planner knows.
    pub grid: Grid,
    /// The distance field of `grid`.
    pub field: DistanceField,
    /// The robot's pose now.
    pub pose: Pose,
    /// The robot's velocity now (the last command).
    pub twist: Twist,
    /// The goal position (metres).
    pub goal: [f64; 2],
    /// d of Eq. (8): from the run's start to the goal.
    pub start_goal_m: f64,
    /// The planner's parameters.
    pub params: Params,
    /// The fuzzy system of the weights.
    pub fuzzy: FuzzySystem,
}

impl CycleState {
    /// The planner's request for this state.
    pub fn request(&self) -> PlanRequest<'_> {
        PlanRequest {
            pose: self.pose,
            twist: self.twist,
            goal: self.goal,
            start_goal_m: self.start_goal_m,
            world: World::new(&self.grid, &self.field),
        }
    }

    /// A fast planner for this state's parameters.
    pub fn planner(&self) -> Result<Planner, String> {
        Planner::new(self.params.clone(), &self.fuzzy).map_err(|e| e.to_string())
    }

    /// One cycle of the fast planner (allocates the planner; for checks, not for timing).
    pub fn plan_once(&self) -> Result<Decision, String> {
        Ok(self.planner()?.plan(&self.request()))
    }
}

/// The run halfway through on `map` with `params`, and the whole run's length: the run is
/// driven to its end once, then replayed for half its cycles (at least one).
fn run_to_middle(map: &Map, params: &Params, fuzzy: &FuzzySystem) -> Result<(Run, usize), String> {
    let new_run = || {
        Run::from_parts(
            map.grid.clone(),
            map.start,
            map.goal,
            params.clone(),
            fuzzy.clone(),
        )
        .map_err(|e| e.to_string())
    };
    let steps = new_run()?.run_to_end().steps;
    let mut run = new_run()?;
    for _ in 0..(steps / 2).max(1) {
        if run.step().is_some() {
            break;
        }
    }
    Ok((run, steps))
}

/// The state halfway through the improved planner's run on `map` with `params`.
pub fn mid_run_state(map: &Map, params: &Params, label: &str) -> Result<CycleState, String> {
    let fuzzy = FuzzySystem::paper();
    let (run, steps) = run_to_middle(map, params, &fuzzy)?;
    Ok(state_of(
        &run,
        map,
        params,
        fuzzy,
        &format!("{label}: {}", map.name),
        steps,
    ))
}

/// The planner's view of `run` now, as a [`CycleState`] labelled `label`.
fn state_of(
    run: &Run,
    map: &Map,
    params: &Params,
    fuzzy: FuzzySystem,
    label: &str,
    steps: usize,
) -> CycleState {
    CycleState {
        label: format!(
            "{label} after {} of {steps} cycles, pose ({:.2}, {:.2}), v {:.2} m/s",
            run.steps(),
            run.pose().x,
            run.pose().y,
            run.twist().v_mps
        ),
        grid: run.known_grid().clone(),
        field: run.field().clone(),
        pose: run.pose(),
        twist: run.twist(),
        goal: map.goal,
        start_goal_m: map.start.distance_to_point(map.goal),
        params: params.clone(),
        fuzzy,
    }
}

/// A guided cycle of the paper cycle's state, and what a whole guided run on its map costs
/// in path upkeep (its length and its global paths).
pub struct GuidedCycleState {
    /// The planner's view: a [`mid_run_state`], with guidance switched on in its parameters.
    pub state: CycleState,
    /// Guidance at that state: a global path from there, the projection and local goal.
    pub guide: Guide,
    /// The cycle the state is at.
    pub step: usize,
    /// The map's start, where a guided run plans its first global path.
    pub start: Pose,
    /// Cycles of the whole guided run on the map.
    pub steps: usize,
    /// Global paths that run planned (the first one and its replans).
    pub plans: usize,
}

impl GuidedCycleState {
    /// The state halfway through the local run on `map` with `params` (as
    /// [`mid_run_state`]), guided, for the disc robot of `params` (its inscribed radius is
    /// its radius); the path upkeep is that of the guided run on `map`.
    pub fn new(map: &Map, params: &Params) -> Result<Self, String> {
        let fuzzy = FuzzySystem::paper();
        let (run, local_steps) = run_to_middle(map, params, &fuzzy)?;
        let params = Params {
            guided: true,
            ..params.clone()
        };
        let label = format!("guided cycle: {}", map.name);
        let state = state_of(&run, map, &params, fuzzy.clone(), &label, local_steps);
        let mut guide = Guide::new(&state.grid, params.robot_radius_m, &params);
        guide
            .prepare(
                run.steps(),
                state.pose,
                &state.field,
                state.goal,
                params.goal_tolerance_m,
            )
            .map_err(|e| format!("no global path from the guided state: {e:?}"))?;
        let whole = Run::from_parts(map.grid.clone(), map.start, map.goal, params.clone(), fuzzy)
            .map_err(|e| e.to_string())?
            .run_to_end();
        Ok(Self {
            state,
            guide,
            step: run.steps(),
            start: map.start,
            steps: whole.steps.max(1),
            plans: whole.replans + 1,
        })
    }

    /// One guided cycle at this state: the path upkeep of the cycle (projection, local
    /// goal, progress watch), then the planner aimed at the local goal. Repeating it changes
    /// nothing: the robot does not move, so neither do the projection and the local goal.
    pub fn cycle(&mut self, planner: &mut Planner) -> Result<Decision, String> {
        let state = &self.state;
        let params = &state.params;
        let aim = self
            .guide
            .prepare(
                self.step,
                state.pose,
                &state.field,
                state.goal,
                params.goal_tolerance_m,
            )
            .map_err(|e| format!("no global path at the guided state: {e:?}"))?;
        let request = PlanRequest {
            goal: aim.local_goal,
            start_goal_m: aim.local_goal_distance_m,
            ..state.request()
        };
        let guidance = Guidance {
            d_g_m: aim.path_to_go_m,
            path: self.guide.path_ahead(&aim),
            path_weight: params.path_weight,
            path_scale_m: params.lookahead_m,
        };
        let decision = planner.plan_guided(&request, &guidance);
        let cycle = crate::guide::CycleState {
            step: self.step,
            pose: state.pose,
            twist: state.twist,
            braked: decision.braked,
        };
        let clearance = |pose: Pose| state.field.distance_m(pose.x, pose.y) - params.robot_radius_m;
        black_box(self.guide.after_plan(cycle, &aim, params, &clearance));
        Ok(decision)
    }

    /// The run's first global path, planned afresh from the start as the run plans it.
    pub fn first_plan(&self) -> bool {
        let state = &self.state;
        let params = &state.params;
        let mut guide = Guide::new(&state.grid, params.robot_radius_m, params);
        guide
            .prepare(
                0,
                self.start,
                &state.field,
                state.goal,
                params.goal_tolerance_m,
            )
            .is_ok()
    }
}

/// [`mid_run_state`] on Map 1 with the paper's improved parameters.
pub fn paper_state() -> Result<CycleState, String> {
    mid_run_state(&map1(), &Params::paper_improved(), "paper cycle")
}

/// The paper's improved parameters with a 0.5 × 0.3 m rectangle footprint (rotation centre
/// at its middle).
pub fn rect_params() -> Params {
    Params {
        footprint: crate::footprint::Footprint::Rectangle {
            length_m: 0.5,
            width_m: 0.3,
            center_offset_m: 0.0,
        },
        ..Params::paper_improved()
    }
}

/// [`mid_run_state`] on Map 1 with [`rect_params`].
pub fn rect_state() -> Result<CycleState, String> {
    mid_run_state(&map1(), &rect_params(), "paper rectangle cycle")
}

/// The paper parameters with the dense window: v every 0.001 m/s, ω every 0.1 °/s.
pub fn dense_params() -> Params {
    Params {
        v_resolution_mps: 0.001,
        omega_resolution_radps: 0.1f64.to_radians(),
        ..Params::paper_improved()
    }
}

/// The paper state (same pose and velocity) planned with [`dense_params`].
pub fn dense_state() -> Result<CycleState, String> {
    let mut state = paper_state()?;
    state.params = dense_params();
    state.label = state.label.replacen("paper cycle", "dense cycle", 1);
    Ok(state)
}

/// Radius of the discs freed around the start, the goal and the robot on the
/// many-obstacles map.
pub const MANY_OBSTACLES_CLEAR_RADIUS_M: f64 = 1.5;

/// The 12 × 12 m map at 0.05 m (240 × 240 cells) with 40 % of the cells occupied, seeded, and
/// discs of [`MANY_OBSTACLES_CLEAR_RADIUS_M`] freed around Map 1's start and goal and around
/// `robot` (the pose the cycle is timed at).
pub fn many_obstacles_grid(robot: Pose) -> Grid {
    let map = map1();
    let mut grid = random_grid(240, 0.05, 0.40, 0x4F42_5354);
    for (x, y) in [
        (map.start.x, map.start.y),
        (map.goal[0], map.goal[1]),
        (robot.x, robot.y),
    ] {
        clear_disc(&mut grid, x, y, MANY_OBSTACLES_CLEAR_RADIUS_M);
    }
    grid
}

/// The paper state (same pose, velocity, goal and parameters) moved onto
/// [`many_obstacles_grid`]: the same window and candidates, about 23 000 obstacle cells.
pub fn many_obstacles_state() -> Result<CycleState, String> {
    let mut state = paper_state()?;
    state.grid = many_obstacles_grid(state.pose);
    state.field = DistanceField::new(&state.grid);
    state.label = format!(
        "many obstacles: 240x240 @ 0.05 m, {} obstacle cells, the paper cycle's pose and velocity",
        state.grid.obstacle_count()
    );
    Ok(state)
}

/// Runs the naive reference on `state` and the fast planner, and fails unless both pick the
/// same command (bit for bit) and the same candidate.
pub fn naive_check(state: &CycleState) -> Result<(), String> {
    let controller = FuzzyController::new(&state.fuzzy).map_err(|e| e.to_string())?;
    let naive = naive_plan(
        &state.grid,
        state.pose,
        state.twist,
        state.goal,
        state.start_goal_m,
        &state.params,
        &controller,
    );
    let fast = state.plan_once()?;
    let same_twist = naive.twist.v_mps.to_bits() == fast.twist.v_mps.to_bits()
        && naive.twist.omega_radps.to_bits() == fast.twist.omega_radps.to_bits();
    if same_twist && naive.chosen_index == fast.chosen_index {
        Ok(())
    } else {
        Err(format!(
            "naive check failed ({}): fast planner chose {:?} (candidate {:?}), naive reference {:?} (candidate {:?})",
            state.label, fast.twist, fast.chosen_index, naive.twist, naive.chosen_index
        ))
    }
}

/// Microseconds per fast cycle on `state`, as figure `key`.
fn time_cycle_us(rec: &mut Recorder, key: &'static str, state: &CycleState) -> Result<f64, String> {
    let mut planner = state.planner()?;
    let request = state.request();
    Ok(rec.figure(key, 1e6, || {
        black_box(planner.plan(black_box(&request)));
    }))
}

/// Microseconds per planning cycle on `state` among `movers`, as figure `key`.
fn time_movers_cycle_us(
    rec: &mut Recorder,
    key: &'static str,
    state: &CycleState,
    movers: &[TrackedMover],
) -> Result<f64, String> {
    let mut planner = state.planner()?;
    let request = state.request();
    Ok(rec.figure(key, 1e6, || {
        black_box(planner.plan_with_movers(black_box(&request), None, black_box(movers)));
    }))
}

/// Five movers as the predict planner sees them around `pose`: 1.5 to 2.9 m away, spread
/// round the robot, each walking at 0.5 m/s across the robot's heading (so that every one
/// can come within reach of some candidate's poses). Discs of 0.3 m radius, or 0.6 × 0.4 m
/// rectangles facing their direction of travel.
pub fn movers_around(pose: Pose, rectangles: bool) -> Vec<TrackedMover> {
    (0..5)
        .map(|k| {
            let angle = pose.heading_rad + (k as f64 * 72.0 + 36.0).to_radians();
            let distance_m = 1.5 + 0.35 * k as f64;
            let travel = pose.heading_rad + if k % 2 == 0 { 1.5 } else { -1.5 };
            let shape = if rectangles {
                MoverShape::Rect {
                    length_m: 0.6,
                    width_m: 0.4,
                }
            } else {
                MoverShape::Disc { radius_m: 0.3 }
            };
            TrackedMover {
                index: k,
                shape,
                pose: Pose::new(
                    pose.x + distance_m * angle.cos(),
                    pose.y + distance_m * angle.sin(),
                    travel,
                ),
                velocity_mps: [0.5 * travel.cos(), 0.5 * travel.sin()],
            }
        })
        .collect()
}

/// Microseconds per naive reference cycle on `state`, as figure `key`.
fn time_naive_us(rec: &mut Recorder, key: &'static str, state: &CycleState) -> Result<f64, String> {
    let controller = FuzzyController::new(&state.fuzzy).map_err(|e| e.to_string())?;
    Ok(rec.figure(key, 1e6, || {
        black_box(naive_plan(
            black_box(&state.grid),
            state.pose,
            state.twist,
            state.goal,
            state.start_goal_m,
            &state.params,
            &controller,
        ));
    }))
}

/// Density of the random grids whose fields are built and updated.
pub const FIELD_DENSITY: f64 = 0.10;
/// Resolution of those grids (metres per cell): 240² is Map 1's 12 × 12 m at 0.05 m.
pub const FIELD_RESOLUTION_M: f64 = 0.05;

/// The random grid of the field benchmarks (`side × side`, [`FIELD_DENSITY`]).
pub fn field_grid(side: usize) -> Grid {
    random_grid(
        side,
        FIELD_RESOLUTION_M,
        FIELD_DENSITY,
        0x4649_454C + side as u64,
    )
}

/// The 10 × 10 cell square painted for the update benchmark: the middle of the grid.
pub fn brush_rect(grid: &Grid) -> CellRect {
    let (cx, cy) = (grid.width() / 2, grid.height() / 2);
    CellRect {
        min_ix: cx.saturating_sub(5),
        min_iy: cy.saturating_sub(5),
        max_ix: (cx + 5).min(grid.width()),
        max_iy: (cy + 5).min(grid.height()),
    }
}

/// Paints (`occupied`) or erases `rect` in `grid` and updates `field`: one brush stroke.
pub fn brush_stroke(grid: &mut Grid, field: &mut DistanceField, rect: CellRect, occupied: bool) {
    for iy in rect.min_iy..rect.max_iy {
        for ix in rect.min_ix..rect.max_ix {
            grid.set(ix, iy, occupied);
        }
    }
    field.update(grid, rect);
}

/// An office floor of `side` × `side` cells at 0.05 m: an outer wall, corridors 2 m wide
/// every 12 m, rooms 6 m wide between them, each room with a 0.9 m door onto each corridor
/// beside it; the start and goal lie in opposite corner rooms.
pub fn office_grid(side: usize) -> (Grid, [f64; 2], [f64; 2]) {
    let res = 0.05;
    let mut grid = Grid::new(side, side, res, [0.0, 0.0]);
    let cells = |m: f64| (m / res).round() as usize;
    let wall = 3;
    let mut fill = |x0: usize, y0: usize, x1: usize, y1: usize, on: bool| {
        for iy in y0..y1.min(side) {
            for ix in x0..x1.min(side) {
                grid.set(ix, iy, on);
            }
        }
    };
    fill(0, 0, side, wall, true);
    fill(0, side - wall, side, side, true);
    fill(0, 0, wall, side, true);
    fill(side - wall, 0, side, side, true);
    let (band, room_w, corridor) = (cells(12.0), cells(6.0), cells(2.0));
    let mut y = band;
    while y + wall < side {
        // A corridor from y to y + corridor: walls along both sides, with one door per room.
        for wall_y in [y - wall, y + corridor] {
            fill(0, wall_y, side, wall_y + wall, true);
            let mut x = wall;
            while x + cells(3.0) < side {
                let door = x + cells(2.0);
                fill(door, wall_y, door + cells(0.9), wall_y + wall, false);
                x += room_w;
            }
        }
        // Room walls across the bands above and below the corridor.
        let mut x = room_w;
        while x + wall < side {
            fill(
                x,
                y.saturating_sub(band) + corridor,
                x + wall,
                y - wall,
                true,
            );
            fill(
                x,
                y + corridor + wall,
                x + wall,
                (y + band - wall).min(side),
                true,
            );
            x += room_w;
        }
        y += band;
    }
    let extent = side as f64 * res;
    (grid, [2.5, 2.5], [extent - 2.5, extent - 2.5])
}

/// One global path across `grid` with a planner whose clearances are not cached yet.
fn global_plan(grid: &Grid, field: &DistanceField, start: [f64; 2], goal: [f64; 2]) -> bool {
    let mut planner =
        crate::guide::GlobalPlanner::new(grid, 0.2, crate::params::DEFAULT_INFLATION_M);
    planner.plan(field, start, goal, 0.25).is_ok()
}

/// Fuzzy inputs spread over the ranges of the paper system (d_o, d_g), seeded.
pub fn fuzzy_inputs(count: usize) -> Vec<(f64, f64)> {
    let mut rng = SplitMix64(0x46_5A5A);
    (0..count)
        .map(|_| (rng.unit() * 2.0, rng.unit() * 15.0))
        .collect()
}

/// Every figure of the benchmark report. Fails if a set-up fails or the naive check does.
pub fn run_benchmarks(options: &BenchOptions) -> Result<BenchReport, String> {
    let mut rec = Recorder {
        timer: Timer::new(options),
        best: Vec::new(),
    };
    let mut notes = Vec::new();
    if let Some(load) = load_average() {
        notes.push(format!("load average at the start: {load}"));
    }

    // Cycles.
    let paper = paper_state()?;
    naive_check(&paper)?;
    notes.push(format!(
        "{} ({} candidates); naive check: same command",
        paper.label,
        paper.planner()?.plan(&paper.request()).candidate_count
    ));

    let rect = rect_state()?;
    naive_check(&rect)?;
    notes.push(format!(
        "{} (0.5 x 0.3 m rectangle); naive check: same command",
        rect.label
    ));

    let dense = dense_state()?;
    notes.push(format!(
        "dense window: {} candidates",
        dense.plan_once()?.candidate_count
    ));

    let movers = movers_around(paper.pose, false);
    let rect_movers = movers_around(rect.pose, true);
    notes.push(
        "movers: the paper cycle (and the rectangle cycle) in predict mode among 5 movers 1.5-2.9 m \
         around the robot, walking at 0.5 m/s (discs of 0.3 m; 0.6 x 0.4 m rectangles for the rectangle robot)"
            .to_string(),
    );

    let many = many_obstacles_state()?;
    if !options.quick {
        // A scan of 57 600 cells per pose: seconds in a debug build, so full runs only.
        naive_check(&many)?;
    }
    notes.push(format!(
        "{}{}",
        many.label,
        if options.quick {
            ""
        } else {
            "; naive check: same command"
        }
    ));

    // Distance field: the build grids, and a copy for the update figure to paint on.
    let grid_240 = field_grid(240);
    // A debug-build test cannot afford 2000² builds: quick runs time a 400² grid instead.
    let large_side = if options.quick { 400 } else { 2000 };
    let grid_2000 = field_grid(large_side);
    let mut painted_2000 = grid_2000.clone();
    let mut field_2000 = DistanceField::new(&painted_2000);
    let brush = brush_rect(&painted_2000);
    let mut paint = true;
    notes.push(format!(
        "fields: random grids at {FIELD_RESOLUTION_M} m, {:.0} % obstacles; update: a 10x10 square painted/erased alternately{}",
        FIELD_DENSITY * 100.0,
        if options.quick { "; QUICK: the *_2000 figures are of a 400x400 grid" } else { "" }
    ));

    // Fuzzy inference.
    let controller = FuzzyController::new(&FuzzySystem::paper()).map_err(|e| e.to_string())?;
    let inputs = fuzzy_inputs(256);
    let mut strengths = vec![0.0; controller.rule_count()];

    // Whole runs. Construction cannot fail for the paper parameters; make sure it did not.
    let map = map1();
    let params = Params::paper_improved();
    let fuzzy = FuzzySystem::paper();
    let local_steps = Run::from_parts(
        map.grid.clone(),
        map.start,
        map.goal,
        params.clone(),
        fuzzy.clone(),
    )
    .map_err(|e| e.to_string())?
    .run_to_end()
    .steps
    .max(1);
    notes.push(format!(
        "runs on {}: improved planner; experiment: 5 fixed pairs + improved, one thread",
        map.name
    ));

    // Global paths across office floors (the 2000² one only in full runs), and guided runs.
    let (office_600, start_600, goal_600) = office_grid(600);
    let field_600 = DistanceField::new(&office_600);
    let office_large = office_grid(large_side);
    let field_large = DistanceField::new(&office_large.0);
    for (grid, field, start, goal) in [
        (&office_600, &field_600, start_600, goal_600),
        (
            &office_large.0,
            &field_large,
            office_large.1,
            office_large.2,
        ),
    ] {
        if !global_plan(grid, field, start, goal) {
            return Err(format!(
                "no global path across the {0}x{0} office benchmark floor",
                grid.width()
            ));
        }
    }
    let mut guided = GuidedCycleState::new(&map, &params)?;
    let mut guided_planner = guided.state.planner()?;
    if !guided.first_plan() {
        return Err(format!("no global path on {}", map.name));
    }
    let guided_params = guided.state.params.clone();
    notes.push(format!(
        "global paths: office floors of 600x600{} cells at 0.05 m, corner room to corner room",
        if options.quick {
            " and 400x400 (QUICK)"
        } else {
            " and 2000x2000"
        },
    ));
    notes.push(format!(
        "{}; path upkeep: a guided run's {} global path(s) over its {} cycles",
        guided.state.label, guided.plans, guided.steps
    ));

    // Every figure in rounds, each keeping its lowest median: a shared machine has slow
    // spells of a second or two that slow every figure in them, and rounds seconds apart
    // leave each figure at least one undisturbed median.
    let rounds = if options.quick { 1 } else { ROUNDS };
    for _ in 0..rounds {
        time_cycle_us(&mut rec, "cycle_paper_us", &paper)?;
        time_naive_us(&mut rec, "cycle_paper_naive_us", &paper)?;
        time_cycle_us(&mut rec, "cycle_paper_rect_us", &rect)?;
        time_cycle_us(&mut rec, "cycle_dense_us", &dense)?;
        time_cycle_us(&mut rec, "cycle_many_obstacles_us", &many)?;
        time_movers_cycle_us(&mut rec, "cycle_movers_us", &paper, &movers)?;
        time_movers_cycle_us(&mut rec, "cycle_movers_rect_us", &rect, &rect_movers)?;
        rec.figure("field_build_ms_240", 1e3, || {
            black_box(DistanceField::new(black_box(&grid_240)));
        });
        rec.figure("field_build_ms_2000", 1e3, || {
            black_box(DistanceField::new(black_box(&grid_2000)));
        });
        // Alternately paint and erase the square, so that every update has a real change.
        rec.figure("field_update_ms_2000", 1e3, || {
            brush_stroke(&mut painted_2000, &mut field_2000, brush, paint);
            paint = !paint;
            black_box(&field_2000);
        });
        rec.figure("fuzzy_infer_ns", 1e9 / inputs.len() as f64, || {
            for &(d_o, d_g) in &inputs {
                black_box(controller.infer_into(black_box(d_o), black_box(d_g), &mut strengths));
            }
        });
        rec.figure("run_map1_ms", 1e3, || {
            let run = Run::from_parts(
                map.grid.clone(),
                map.start,
                map.goal,
                params.clone(),
                fuzzy.clone(),
            );
            if let Ok(mut run) = run {
                black_box(run.run_to_end());
            }
        });
        rec.figure("experiment_map1_ms", 1e3, || {
            black_box(try_experiment_on(&map.grid, map.start, map.goal, &params, &fuzzy).ok());
        });
        rec.figure("global_plan_ms_600", 1e3, || {
            black_box(global_plan(&office_600, &field_600, start_600, goal_600));
        });
        rec.figure("global_plan_ms_2000", 1e3, || {
            black_box(global_plan(
                &office_large.0,
                &field_large,
                office_large.1,
                office_large.2,
            ));
        });
        // A guided run's cycles with its global paths spread over them: as many cycles at
        // the guided state as the run has, and as many fresh plans as it made.
        let mut guided_result = Ok(());
        rec.figure("cycle_guided_us", 1e6 / guided.steps as f64, || {
            for _ in 0..guided.plans {
                black_box(guided.first_plan());
            }
            for _ in 0..guided.steps {
                if let Err(e) = guided.cycle(&mut guided_planner) {
                    guided_result = Err(e);
                }
            }
        });
        guided_result?;
        rec.figure("run_map1_guided_ms", 1e3, || {
            let run = Run::from_parts(
                map.grid.clone(),
                map.start,
                map.goal,
                guided_params.clone(),
                fuzzy.clone(),
            );
            if let Ok(mut run) = run {
                black_box(run.run_to_end());
            }
        });
    }
    // Whole runs per cycle include the run's set-up and the cycles near obstacles, so they
    // cost more a cycle than the mid-run states above: the guided one beside the local one.
    notes.push(format!(
        "whole runs on {} per cycle: local {:.1} µs, guided {:.1} µs",
        map.name,
        rec.best("run_map1_ms") * 1e3 / local_steps as f64,
        rec.best("run_map1_guided_ms") * 1e3 / guided.steps as f64
    ));
    let (batch_runs_per_s, sweep_map1_s) = evidence_figures(options, &map, &mut notes)?;
    let cycle_paper_us = rec.best("cycle_paper_us");
    let cycle_paper_naive_us = rec.best("cycle_paper_naive_us");
    let cycle_many_obstacles_us = rec.best("cycle_many_obstacles_us");

    if let Some(load) = load_average() {
        notes.push(format!("load average at the end: {load}"));
    }
    Ok(BenchReport {
        cycle_paper_us,
        cycle_paper_rect_us: rec.best("cycle_paper_rect_us"),
        cycle_dense_us: rec.best("cycle_dense_us"),
        cycle_paper_naive_us,
        speedup_vs_naive: cycle_paper_naive_us / cycle_paper_us,
        cycle_many_obstacles_us,
        cycle_many_obstacles_ratio: cycle_many_obstacles_us / cycle_paper_us,
        field_build_ms_240: rec.best("field_build_ms_240"),
        field_build_ms_2000: rec.best("field_build_ms_2000"),
        field_update_ms_2000: rec.best("field_update_ms_2000"),
        fuzzy_infer_ns: rec.best("fuzzy_infer_ns"),
        run_map1_ms: rec.best("run_map1_ms"),
        experiment_map1_ms: rec.best("experiment_map1_ms"),
        global_plan_ms_600: rec.best("global_plan_ms_600"),
        global_plan_ms_2000: rec.best("global_plan_ms_2000"),
        cycle_guided_us: rec.best("cycle_guided_us"),
        batch_runs_per_s,
        sweep_map1_s,
        cycle_movers_us: rec.best("cycle_movers_us"),
        cycle_movers_rect_us: rec.best("cycle_movers_rect_us"),
        cpu: rec.cpu(),
        notes,
    })
}

/// The generated maps of `batch_runs_per_s`: random 12 × 12 m maps of seeds 1 to 100, the
/// set `dwa-studio generate --kind random --count 100 --seed 1` writes.
pub const BATCH_MAPS: usize = 100;

/// `batch_runs_per_s` and `sweep_map1_s` (in that order): wall-clock time on all cores, the best of three
/// (quick runs: one batch of 4 maps and a 3 × 3 sweep, scaled; rough).
pub fn evidence_figures(
    options: &BenchOptions,
    map1: &Map,
    notes: &mut Vec<String>,
) -> Result<(f64, f64), String> {
    use crate::evidence::configs::NamedConfig;
    use crate::evidence::sweep::{run_sweep, Axis, SweepGrid};
    use crate::generate::{generate_set, MapKind};
    use std::sync::atomic::AtomicBool;

    let (map_count, axis, repeats) = if options.quick {
        (4, Axis::parse("0:2:1")?, 1)
    } else {
        (BATCH_MAPS, Axis::PAPER, 3)
    };
    let maps = generate_set(MapKind::Random, map_count, 1);
    let improved = [NamedConfig {
        name: "improved".to_string(),
        kind: crate::preset::PlannerKind::Improved,
        fixed_beta_gamma: None,
        params: Params::paper_improved(),
    }];
    let items =
        crate::evidence::batch::batch_items(maps.len(), 1, crate::evidence::shard::Shard::ALL);
    let never = AtomicBool::new(false);
    let grid = SweepGrid::new(axis, axis);
    let (mut batch_s, mut sweep_s) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..repeats {
        let t = Instant::now();
        let load = |i: usize| Ok(maps[i].clone());
        crate::evidence::batch::run_batch(&items, &improved, 0, &load, &|_, _| {}, &never)
            .ok_or("the batch benchmark was cancelled")?;
        batch_s = batch_s.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let base = Params::paper_original(0.0, 0.0);
        run_sweep(
            std::slice::from_ref(map1),
            &base,
            &grid,
            0,
            &|_, _| {},
            &never,
        )
        .ok_or("the sweep benchmark was cancelled")?;
        sweep_s = sweep_s.min(t.elapsed().as_secs_f64());
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    notes.push(format!(
        "batch: improved planner on {} generated random maps (seeds 1..); sweep: {} pairs on {}; {threads} threads{}",
        maps.len(),
        grid.len(),
        map1.name,
        if options.quick { "; QUICK: a 3x3 sweep scaled to 441 pairs" } else { "" }
    ));
    let sweep_scale = 441.0 / grid.len() as f64;
    Ok((maps.len() as f64 / batch_s, sweep_s * sweep_scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_report_has_every_figure_finite_and_positive() {
        let report = run_benchmarks(&BenchOptions::quick()).expect("benchmarks run");
        for (key, value) in report.figures() {
            assert!(
                value.is_finite() && value > 0.0,
                "{key} = {value} is not a positive finite figure"
            );
        }
        // The table names every figure and the goals.
        let table = report.table();
        for (key, _) in report.figures() {
            assert!(table.contains(key), "table lacks {key}");
        }
        // Goals refer only to figures that exist.
        let keys: Vec<&str> = report.figures().iter().map(|(k, _)| *k).collect();
        for (key, _, _) in GOALS {
            assert!(keys.contains(&key), "goal for unknown figure {key}");
        }
    }

    #[test]
    fn naive_check_passes_on_the_paper_state_and_fails_when_the_worlds_differ() {
        let state = paper_state().expect("paper state");
        naive_check(&state).expect("fast and naive agree");
        let fast = state.plan_once().expect("plan");
        assert!(
            fast.chosen_index.is_some(),
            "mid-run, some candidate is admissible"
        );
        // The naive reference on a fully occupied grid brakes, while the fast planner keeps
        // the real field and chooses a candidate: the check must report the difference.
        let mut other = state.clone();
        for iy in 0..other.grid.height() {
            for ix in 0..other.grid.width() {
                other.grid.set(ix, iy, true);
            }
        }
        let error = naive_check(&other).expect_err("different worlds must be caught");
        assert!(error.contains("naive check failed"), "{error}");
    }

    #[test]
    fn states_are_mid_run_and_have_the_expected_windows() {
        let paper = paper_state().expect("paper state");
        let decision = paper.plan_once().expect("plan");
        assert!(paper.twist.v_mps > 0.0, "mid-run: the robot moves");
        assert!(
            (50..=95).contains(&decision.candidate_count),
            "paper window: {} candidates",
            decision.candidate_count
        );
        let dense = dense_state().expect("dense state");
        let count = dense.plan_once().expect("plan").candidate_count;
        assert!(
            (2_000..=4_000).contains(&count),
            "dense window: {count} candidates"
        );
        let many = many_obstacles_state().expect("many-obstacles state");
        let occupied = many.grid.obstacle_count() as f64 / (240.0 * 240.0);
        assert!(
            (0.30..0.40).contains(&occupied),
            "about 40 % occupied less the cleared discs: {occupied}"
        );
        assert!(!many.grid.is_obstacle(20, 20), "start cleared");
        assert_eq!(
            many.plan_once().expect("plan").candidate_count,
            decision.candidate_count,
            "same window as the paper cycle"
        );
    }

    #[test]
    fn median_takes_the_middle() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [5.0, 1.0, 4.0, 2.0]), 4.0);
    }
}
