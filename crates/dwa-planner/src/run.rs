//! A run: the robot driven by the planner on a map until it reaches the goal, collides, gets
//! stuck or times out, with its metrics and per-cycle trace.
//!
//! The world grid is the truth; the planner sees the known grid. Without a sensor range the
//! two are the same; with one, the known grid starts empty and obstacle cells are copied in
//! from the world as they come within range, and the planner's distance field is updated
//! incrementally over the changed cells only.
//!
//! Movers (a map's moving obstacles) are placed at each cycle's time `t = steps · dt` by
//! their path formula; the planner is given the ones it sees ([`crate::movers::tracking`]),
//! and every executed pose is checked against every mover's true pose at that pose's time:
//! touching one (clearance ≤ 0) ends the run `collided`. A map without movers takes none of
//! these steps.

pub mod experiment;
mod metrics;
pub mod trace_csv;

use crate::field::DistanceField;
use crate::fuzzy::FuzzySystem;
use crate::geometry::distance_point_square;
use crate::grid::{CellRect, Grid};
use crate::guide::{inscribed_radius_m, CycleState, Guide, Verdict};
use crate::map::Map;
use crate::movers::{Mover, MoverTracker, Observation, TrackedMover};
use crate::params::{ParamError, Params};
use crate::planner::{CycleRecord, Guidance, PlanRequest, Planner, World};
use crate::robot::{step_pose, wrap_angle_rad, FootprintShape, Pose, Twist};

pub use metrics::{Metrics, Outcome};

/// |Δv| at or below this is "no change" for counting acceleration sign flips (the lattice
/// reproduces a speed only to rounding).
const DV_EPS_MPS: f64 = 1e-9;
/// Stuck: moved less than this over `STUCK_CYCLES`.
const STUCK_DISTANCE_M: f64 = 0.1;
const STUCK_CYCLES: usize = 100;
/// The exact radius of the known distance field of a guided run with a sensor range.
const KNOWN_FIELD_RADIUS_M: f64 = 1.0;
/// Captured candidates are kept for this many most recent cycles by default (a dense window
/// captures about half a megabyte per cycle).
pub const DEFAULT_CAPTURE_HISTORY: usize = 500;

/// What the planner knows when a sensor range is set: its own grid and distance field.
#[derive(Clone, Debug)]
struct Known {
    grid: Grid,
    field: DistanceField,
    /// The cells that became obstacles in the last sensing (reused buffer).
    added: Vec<(usize, usize)>,
}

/// The robot's clearance at `pose` in `world`: the disc's distance less `radius_m`, or the
/// exact clearance of a non-disc footprint `shape`.
fn robot_clearance_m(
    shape: Option<&FootprintShape>,
    radius_m: f64,
    world: World<'_>,
    pose: Pose,
) -> f64 {
    match shape {
        None => world.field().distance_m(pose.x, pose.y) - radius_m,
        Some(shape) => shape.clearance_m(world.grid(), world.field(), pose),
    }
}

/// The world the planner plans in: what it knows with a sensor range, else the world itself.
fn planning_world<'a>(
    known: Option<&'a Known>,
    world: &'a Grid,
    world_field: &'a DistanceField,
) -> World<'a> {
    match known {
        Some(known) => World::new(&known.grid, &known.field),
        None => World::new(world, world_field),
    }
}

/// One simulated run.
#[derive(Clone, Debug)]
pub struct Run {
    params: Params,
    fuzzy: FuzzySystem,
    planner: Planner,
    start: Pose,
    goal: [f64; 2],
    start_goal_m: f64,
    world: Grid,
    world_field: DistanceField,
    known: Option<Known>,
    /// Guided runs: the global path and recovery state.
    guide: Option<Guide>,
    pose: Pose,
    twist: Twist,
    steps: usize,
    trail: Vec<Pose>,
    trace: Vec<CycleRecord>,
    outcome: Option<Outcome>,
    capture: bool,
    capture_history: usize,
    /// Whether each cycle is recorded in the trace (off for runs whose metrics are all that
    /// is wanted: batches and sweeps).
    record_trace: bool,
    path_length_m: f64,
    min_clearance_m: f64,
    sum_abs_dv: f64,
    sign_changes: usize,
    last_dv_sign: f64,
    total_turn_rad: f64,
    /// The map's moving obstacles.
    movers: Vec<Mover>,
    /// What the planner has observed of them.
    tracker: MoverTracker,
    /// The movers the planner knows in the current cycle (reused buffer).
    mover_view: Vec<TrackedMover>,
    /// Minimum clearance to a mover over the executed poses (infinite without movers).
    min_mover_clearance_m: f64,
}

impl Run {
    /// A run on `map` from its start pose at rest. Refuses invalid parameters, an invalid
    /// fuzzy system (`parameter: "fuzzy"`) and a non-finite start or goal.
    pub fn new(map: &Map, params: Params, fuzzy: FuzzySystem) -> Result<Run, ParamError> {
        let mut run = Self::from_parts(map.grid.clone(), map.start, map.goal, params, fuzzy)?;
        run.set_movers(map.movers.clone())?;
        Ok(run)
    }

    /// Replaces the moving obstacles (refused, with the mover's number, if one is invalid:
    /// see [`Mover::validate`]). The planner's observations start afresh; the run keeps its
    /// pose and time.
    pub fn set_movers(&mut self, movers: Vec<Mover>) -> Result<(), ParamError> {
        for (k, mover) in movers.iter().enumerate() {
            mover.validate().map_err(|message| ParamError {
                parameter: "movers",
                message: format!("mover {}: {message}", k + 1),
            })?;
        }
        self.movers = movers;
        self.tracker.reset();
        self.mover_view.clear();
        if self.steps == 0 {
            self.min_mover_clearance_m = self.mover_clearance_at(self.pose, 0.0);
        }
        Ok(())
    }

    /// The moving obstacles.
    pub fn movers(&self) -> &[Mover] {
        &self.movers
    }

    /// The movers the planner knew in the last cycle, as it saw them.
    pub fn mover_view(&self) -> &[TrackedMover] {
        &self.mover_view
    }

    /// The robot's clearance at `pose` to every mover at its true pose at time `t_s`
    /// (infinite without movers).
    pub fn mover_clearance_at(&self, pose: Pose, t_s: f64) -> f64 {
        let body = self.planner.robot_body();
        self.movers
            .iter()
            .map(|mover| body.clearance_m(pose, &mover.shape, mover.pose_at(t_s)))
            .fold(f64::INFINITY, f64::min)
    }

    /// A run on `grid` from `start` (at rest) to `goal`.
    pub fn from_parts(
        grid: Grid,
        start: Pose,
        goal: [f64; 2],
        params: Params,
        fuzzy: FuzzySystem,
    ) -> Result<Run, ParamError> {
        let field = DistanceField::new(&grid);
        Self::with_world_field(grid, field, start, goal, params, fuzzy)
    }

    /// [`from_parts`](Self::from_parts) with the world's distance field already built (it
    /// must be `DistanceField::new(&grid)`), so that many runs on one map build it once.
    pub fn with_world_field(
        grid: Grid,
        world_field: DistanceField,
        start: Pose,
        goal: [f64; 2],
        params: Params,
        fuzzy: FuzzySystem,
    ) -> Result<Run, ParamError> {
        let planner = Planner::new(params.clone(), &fuzzy)?;
        for (what, value) in [
            ("start.x", start.x),
            ("start.y", start.y),
            ("start.heading_rad", start.heading_rad),
            ("goal.x", goal[0]),
            ("goal.y", goal[1]),
        ] {
            if !value.is_finite() {
                return Err(ParamError {
                    parameter: if what.starts_with("start") {
                        "start"
                    } else {
                        "goal"
                    },
                    message: format!("{what} must be finite, got {value}"),
                });
            }
        }
        let min_clearance_m = robot_clearance_m(
            planner.footprint_shape(),
            params.robot_radius_m,
            World::new(&grid, &world_field),
            start,
        );
        let mut run = Run {
            start_goal_m: start.distance_to_point(goal),
            known: None,
            guide: None,
            world: grid,
            world_field,
            planner,
            fuzzy,
            start,
            goal,
            pose: start,
            twist: Twist::default(),
            steps: 0,
            trail: vec![start],
            trace: Vec::new(),
            outcome: None,
            capture: false,
            capture_history: DEFAULT_CAPTURE_HISTORY,
            record_trace: true,
            path_length_m: 0.0,
            min_clearance_m,
            sum_abs_dv: 0.0,
            sign_changes: 0,
            last_dv_sign: 0.0,
            total_turn_rad: 0.0,
            movers: Vec::new(),
            tracker: MoverTracker::default(),
            mover_view: Vec::new(),
            min_mover_clearance_m: f64::INFINITY,
            params,
        };
        run.reset_knowledge();
        Ok(run)
    }

    /// This cycle's request to the planner in `world`: the robot's pose and velocity now and
    /// the run's goal.
    fn plan_request<'w>(&self, world: World<'w>) -> PlanRequest<'w> {
        PlanRequest {
            pose: self.pose,
            twist: self.twist,
            goal: self.goal,
            start_goal_m: self.start_goal_m,
            world,
        }
    }

    /// Rebuilds the known grid from nothing (sensor) or drops it (no sensor), and starts the
    /// guidance afresh.
    fn reset_knowledge(&mut self) {
        self.guide = self.params.guided.then(|| {
            let inscribed_m = match self.planner.footprint_shape() {
                None => self.params.robot_radius_m,
                Some(shape) => inscribed_radius_m(shape),
            };
            Guide::new(&self.world, inscribed_m, &self.params)
        });
        self.known = self.params.sensor_range_m.map(|_| {
            let grid = Grid::new(
                self.world.width(),
                self.world.height(),
                self.world.resolution_m(),
                self.world.origin_m(),
            );
            // Guided runs update the known field every cycle as walls come into view; a
            // smaller exact radius keeps each update local (queries stay exact, farther
            // ones take the slower column scan).
            let field = if self.params.guided {
                DistanceField::with_exact_radius_m(&grid, KNOWN_FIELD_RADIUS_M)
            } else {
                DistanceField::new(&grid)
            };
            Known {
                grid,
                field,
                added: Vec::new(),
            }
        });
        self.sense(None);
    }

    /// Copies the world's cells within sensor range of the robot into the known grid, plus
    /// `also` (cells already changed in the known grid), and updates the known field.
    fn sense(&mut self, also: Option<CellRect>) {
        let (Some(range), Some(known)) = (self.params.sensor_range_m, self.known.as_mut()) else {
            return;
        };
        let mut changed = also.unwrap_or(CellRect {
            min_ix: 0,
            min_iy: 0,
            max_ix: 0,
            max_iy: 0,
        });
        let res = self.world.resolution_m();
        let [x0, y0] = self.world.origin_m();
        let (px, py) = (self.pose.x, self.pose.y);
        let cell_range = |lo: f64, origin: f64, n: usize| -> usize {
            let f = ((lo - origin) / res).floor();
            if f <= 0.0 {
                0
            } else {
                (f as usize).min(n)
            }
        };
        let ix_lo = cell_range(px - range, x0, self.world.width());
        let ix_hi = (cell_range(px + range, x0, self.world.width()) + 1).min(self.world.width());
        let iy_lo = cell_range(py - range, y0, self.world.height());
        let iy_hi = (cell_range(py + range, y0, self.world.height()) + 1).min(self.world.height());
        known.added.clear();
        let mut erased = false;
        let width = self.world.width();
        for iy in iy_lo..iy_hi {
            let within = |ix: usize| {
                let [cx, cy] = self.world.cell_min_corner_m(ix, iy);
                distance_point_square(px, py, cx, cy, res) <= range
            };
            // Along a row the distance to a cell's square falls and then rises, so the cells
            // within range are one run: found from both ends, then copied where they differ.
            let Some(lo) = (ix_lo..ix_hi).find(|&ix| within(ix)) else {
                continue;
            };
            let hi = (lo + 1..ix_hi).rev().find(|&ix| within(ix)).unwrap_or(lo) + 1;
            let row = iy * width;
            let seen = &self.world.cells()[row + lo..row + hi];
            if seen == &known.grid.cells()[row + lo..row + hi] {
                continue;
            }
            for (ix, &occupied) in (lo..hi).zip(seen) {
                if known.grid.set(ix, iy, occupied) {
                    changed = changed.union(&CellRect::cell(ix, iy));
                    if occupied {
                        known.added.push((ix, iy));
                    } else {
                        erased = true;
                    }
                }
            }
        }
        if !changed.is_empty() {
            // Cells that only became obstacles take the update that recomputes just the
            // lists they can change; erased cells take the rectangle update.
            if also.is_some() || erased {
                known.field.update(&known.grid, changed);
            } else {
                known
                    .field
                    .update_added_obstacles(&known.grid, &known.added);
            }
            if let Some(guide) = self.guide.as_mut() {
                guide.known_changed(&known.grid, &known.field, changed, also.is_some());
            }
        }
    }

    /// Records each cycle in the trace (on by default) or not: the metrics are the same
    /// either way, and a run whose metrics are all that is wanted (batches, sweeps) saves the
    /// record of every cycle.
    pub fn set_record_trace(&mut self, on: bool) {
        self.record_trace = on;
    }

    /// Turns candidate capture on or off (off by default; off costs nothing).
    pub fn set_capture_candidates(&mut self, on: bool) {
        self.capture = on;
        self.planner.set_exact_clearance(on);
    }

    /// Keeps captured candidates in the trace for only the `cycles` most recent cycles (older
    /// records keep everything else and get `candidates: None`), so that memory stays bounded.
    pub fn set_capture_history(&mut self, cycles: usize) {
        self.capture_history = cycles;
        self.drop_old_candidates();
    }

    fn drop_old_candidates(&mut self) {
        let keep_from = self.trace.len().saturating_sub(self.capture_history);
        for record in &mut self.trace[..keep_from] {
            record.candidates = None;
        }
    }

    /// Whether candidates are captured into the trace.
    pub fn capture_candidates(&self) -> bool {
        self.capture
    }

    /// Ends the run with `outcome` if `condition`.
    fn end_if(&mut self, condition: bool, outcome: Outcome) -> bool {
        if condition && self.outcome.is_none() {
            self.outcome = Some(outcome);
        }
        self.outcome.is_some()
    }

    /// One control cycle. Once the run has ended, a no-op returning the outcome.
    pub fn step(&mut self) -> Option<Outcome> {
        if self.outcome.is_some() {
            return self.outcome;
        }
        if self.steps == 0 {
            if let Some(outcome) = self.start_outcome() {
                self.outcome = Some(outcome);
                return self.outcome;
            }
        }
        self.sense(None);
        let time_s = self.steps as f64 * self.params.dt_s;
        if !self.movers.is_empty() {
            let observation = Observation {
                t_s: time_s,
                dt_s: self.params.dt_s,
                robot: self.pose,
                sensor_range_m: self.params.sensor_range_m,
                planning: self.params.movers,
            };
            self.tracker
                .observe(&self.movers, observation, &mut self.mover_view);
        }
        let movers = &self.mover_view;
        let world = planning_world(self.known.as_ref(), &self.world, &self.world_field);
        let request = self.plan_request(world);
        let (decision, guide_record) = match self.guide.as_mut() {
            None if self.movers.is_empty() => (self.planner.plan(&request), None),
            None => (self.planner.plan_with_movers(&request, None, movers), None),
            Some(guide) => {
                let aim = match guide.prepare(
                    self.steps,
                    self.pose,
                    world.field(),
                    self.goal,
                    self.params.goal_tolerance_m,
                ) {
                    Ok(aim) => aim,
                    Err(_) => {
                        self.outcome = Some(Outcome::NoPath);
                        return self.outcome;
                    }
                };
                let request = PlanRequest {
                    goal: aim.local_goal,
                    start_goal_m: aim.local_goal_distance_m,
                    ..request
                };
                let path_ahead = guide.path_ahead(&aim);
                let guidance = Guidance {
                    d_g_m: aim.path_to_go_m,
                    path: path_ahead,
                    path_weight: self.params.path_weight,
                    path_scale_m: self.params.lookahead_m,
                };
                let mut decision = if self.movers.is_empty() {
                    self.planner.plan_guided(&request, &guidance)
                } else {
                    self.planner
                        .plan_with_movers(&request, Some(&guidance), movers)
                };
                let footprint = self.planner.footprint_shape();
                let radius = self.params.robot_radius_m;
                let clearance = |pose: Pose| robot_clearance_m(footprint, radius, world, pose);
                let cycle = CycleState {
                    step: self.steps,
                    pose: self.pose,
                    twist: self.twist,
                    braked: decision.braked,
                };
                let verdict = guide.after_plan(cycle, &aim, &self.params, &clearance);
                match verdict {
                    Verdict::Planner => {}
                    Verdict::Recovery(twist) => {
                        decision.twist = twist;
                        decision.chosen_index = None;
                    }
                    Verdict::Stuck => {
                        self.outcome = Some(Outcome::Stuck);
                        return self.outcome;
                    }
                }
                (decision, Some(guide.record(&aim)))
            }
        };
        if self.record_trace {
            let candidates = self.capture.then(|| self.planner.candidates());
            let mover_poses = self.movers.iter().map(|m| m.pose_at(time_s)).collect();
            self.trace.push(CycleRecord {
                movers: mover_poses,
                mover_view: self.mover_view.clone(),
                time_s,
                pose: self.pose,
                twist: decision.twist,
                clearance_m: decision.clearance_m,
                d_o_m: decision.d_o_m,
                d_g_m: decision.d_g_m,
                weights: decision.weights,
                scale: decision.scale,
                rule_strengths: self.planner.rule_strengths().to_vec(),
                window: decision.window,
                candidate_count: decision.candidate_count,
                admissible_count: decision.admissible_count,
                braked: decision.braked,
                chosen_index: decision.chosen_index,
                candidates,
                guide: guide_record,
            });
            if self.capture {
                self.drop_old_candidates();
            }
        }

        // Apply the command for one cycle (Eq. 1).
        let twist = decision.twist;
        let moved = step_pose(self.pose, twist, self.params.dt_s);
        let next = Pose::new(moved.x, moved.y, wrap_angle_rad(moved.heading_rad));
        self.path_length_m += self.pose.distance_to(&next);
        self.total_turn_rad += twist.omega_radps.abs() * self.params.dt_s;
        let dv = twist.v_mps - self.twist.v_mps;
        self.sum_abs_dv += dv.abs();
        if dv.abs() > DV_EPS_MPS {
            let sign = dv.signum();
            if self.last_dv_sign != 0.0 && sign != self.last_dv_sign {
                self.sign_changes += 1;
            }
            self.last_dv_sign = sign;
        }
        self.pose = next;
        self.twist = twist;
        self.steps += 1;
        self.trail.push(next);

        let clearance = self.clearance_at(next);
        self.min_clearance_m = self.min_clearance_m.min(clearance);
        let (mover_clearance, swept_into_mover) = if self.movers.is_empty() {
            (f64::INFINITY, false)
        } else {
            let t_s = self.steps as f64 * self.params.dt_s;
            let before_s = t_s - self.params.dt_s;
            let previous = self.trail[self.steps - 1];
            let body = self.planner.robot_body();
            let swept = self.movers.iter().any(|mover| {
                body.touches_between(
                    (previous, next),
                    &mover.shape,
                    (mover.pose_at(before_s), mover.pose_at(t_s)),
                )
            });
            // A touch between the poses is a clearance of 0 over the cycle's motion.
            let at_next = self.mover_clearance_at(next, t_s);
            (if swept { at_next.min(0.0) } else { at_next }, swept)
        };
        self.min_mover_clearance_m = self.min_mover_clearance_m.min(mover_clearance);
        // With recovery on, a guided run is stuck only when its recoveries fail.
        let recovering = self.params.guided && self.params.recovery;
        let stuck = !recovering
            && self.steps >= STUCK_CYCLES
            && next.distance_to(&self.trail[self.steps - STUCK_CYCLES]) < STUCK_DISTANCE_M;
        let touched_mover = mover_clearance.is_nan() || mover_clearance <= 0.0 || swept_into_mover;
        let _ = self.end_if(clearance.is_nan() || clearance <= 0.0, Outcome::Collided)
            || self.end_if(touched_mover, Outcome::Collided)
            || self.end_if(
                next.distance_to_point(self.goal) <= self.params.goal_tolerance_m,
                Outcome::Reached,
            )
            || self.end_if(stuck, Outcome::Stuck)
            || self.end_if(self.steps >= self.params.max_steps, Outcome::Timeout);
        self.outcome
    }

    /// How the run ends at its start, if it does: the start pose counts as executed, so a
    /// start inside an obstacle or a mover is a collision, and a start within tolerance of the
    /// goal is already there.
    fn start_outcome(&self) -> Option<Outcome> {
        let c = self.clearance_at(self.pose);
        let c_movers = self.min_mover_clearance_m;
        if c.is_nan() || c <= 0.0 || c_movers.is_nan() || c_movers <= 0.0 {
            Some(Outcome::Collided)
        } else if self.pose.distance_to_point(self.goal) <= self.params.goal_tolerance_m {
            Some(Outcome::Reached)
        } else {
            None
        }
    }

    /// The candidate each fixed `(β, γ)` of `pairs` would choose in the next cycle, found
    /// with one evaluation of the cycle ([`Planner::choices_for_weights`]). Returns `false`
    /// and writes nothing where that does not apply: the run has ended or ends at its start,
    /// or it is guided, or its weights are fuzzy, or it has movers.
    pub fn next_choices(&mut self, pairs: &[(f64, f64)], out: &mut Vec<Option<usize>>) -> bool {
        if self.outcome.is_some()
            || self.guide.is_some()
            || self.params.improvements.fuzzy_weights
            || !self.movers.is_empty()
        {
            return false;
        }
        if self.steps == 0 && self.start_outcome().is_some() {
            return false;
        }
        self.sense(None);
        let world = planning_world(self.known.as_ref(), &self.world, &self.world_field);
        let request = self.plan_request(world);
        self.planner.choices_for_weights(&request, pairs, out);
        true
    }

    /// Replaces the fixed β and γ from the next cycle on (weights sweeps; fuzzy weights
    /// ignore them).
    pub fn set_fixed_weights(&mut self, beta: f64, gamma: f64) {
        self.params.beta = beta;
        self.params.gamma = gamma;
        self.planner.set_fixed_weights(beta, gamma);
    }

    /// Lets a cycle whose state equals the last evaluated one reuse that evaluation
    /// ([`Planner::set_reuse_evaluation`]); for runs that plan each state with several
    /// weights and never edit the world.
    pub fn set_reuse_evaluation(&mut self, on: bool) {
        self.planner.set_reuse_evaluation(on);
    }

    /// The clearance of the robot at `pose` in the world (collisions and metrics): the disc's
    /// distance less its radius, or the exact polygon clearance of another footprint.
    pub fn clearance_at(&self, pose: Pose) -> f64 {
        robot_clearance_m(
            self.planner.footprint_shape(),
            self.params.robot_radius_m,
            World::new(&self.world, &self.world_field),
            pose,
        )
    }

    /// Steps until the run ends; returns the final metrics.
    pub fn run_to_end(&mut self) -> Metrics {
        while self.step().is_none() {}
        self.metrics()
    }

    /// The metrics so far (final once the run has ended).
    pub fn metrics(&self) -> Metrics {
        let steps = self.steps;
        let time_s = steps as f64 * self.params.dt_s;
        let per_step = |x: f64| if steps > 0 { x / steps as f64 } else { 0.0 };
        Metrics {
            outcome: self.outcome,
            steps,
            time_s,
            path_length_m: self.path_length_m,
            min_clearance_m: self.min_clearance_m,
            mean_speed_mps: if time_s > 0.0 {
                self.path_length_m / time_s
            } else {
                0.0
            },
            mean_abs_dv: per_step(self.sum_abs_dv),
            accel_sign_changes_per_100: per_step(100.0 * self.sign_changes as f64),
            total_turn_rad: self.total_turn_rad,
            recoveries: self.guide.as_ref().map_or(0, Guide::recoveries),
            replans: self.guide.as_ref().map_or(0, Guide::replans),
            min_mover_clearance_m: (!self.movers.is_empty()).then_some(self.min_mover_clearance_m),
        }
    }

    /// The guidance (guided runs only): the global path and recovery state.
    pub fn guide(&self) -> Option<&Guide> {
        self.guide.as_ref()
    }

    /// The outcome, `None` while running.
    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    /// The pose now.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The velocity now (the last command).
    pub fn twist(&self) -> Twist {
        self.twist
    }

    /// Control cycles executed so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// One record per executed cycle.
    pub fn trace(&self) -> &[CycleRecord] {
        &self.trace
    }

    /// The executed poses, start included.
    pub fn trail(&self) -> &[Pose] {
        &self.trail
    }

    /// The true map.
    pub fn world_grid(&self) -> &Grid {
        &self.world
    }

    /// What the planner knows (the world itself without a sensor range).
    pub fn known_grid(&self) -> &Grid {
        match &self.known {
            Some(known) => &known.grid,
            None => &self.world,
        }
    }

    /// The planner's distance field (of the known grid).
    pub fn field(&self) -> &DistanceField {
        match &self.known {
            Some(known) => &known.field,
            None => &self.world_field,
        }
    }

    /// What the planner plans in: the known grid and its distance field.
    pub fn known_world(&self) -> World<'_> {
        World::new(self.known_grid(), self.field())
    }

    /// The distance field of the world grid (used for collisions and the metrics).
    pub fn world_field(&self) -> &DistanceField {
        &self.world_field
    }

    /// The goal position.
    pub fn goal(&self) -> [f64; 2] {
        self.goal
    }

    /// The start pose.
    pub fn start(&self) -> Pose {
        self.start
    }

    /// The run's parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The fuzzy system of the weights.
    pub fn fuzzy(&self) -> &FuzzySystem {
        &self.fuzzy
    }

    /// The planner (for its last cycle's candidates and rule strengths).
    pub fn planner(&self) -> &Planner {
        &self.planner
    }

    /// Paints (`occupied`) or erases the cells of `rect` (clipped to the grid) in the world.
    /// Without a sensor the planner knows it at once. With one, painted cells become known
    /// when seen, erased cells are forgotten at once (the planner keeps no phantom
    /// obstacles). The next cycle sees the change.
    pub fn set_cells(&mut self, rect: CellRect, occupied: bool) {
        let rect = CellRect {
            min_ix: rect.min_ix.min(self.world.width()),
            min_iy: rect.min_iy.min(self.world.height()),
            max_ix: rect.max_ix.min(self.world.width()),
            max_iy: rect.max_iy.min(self.world.height()),
        };
        if rect.is_empty() {
            return;
        }
        let mut changed = false;
        for iy in rect.min_iy..rect.max_iy {
            for ix in rect.min_ix..rect.max_ix {
                changed |= self.world.set(ix, iy, occupied);
            }
        }
        if changed {
            self.world_field.update(&self.world, rect);
            if self.known.is_none() {
                if let Some(guide) = self.guide.as_mut() {
                    guide.known_changed(&self.world, &self.world_field, rect, true);
                }
            }
        }
        let mut known_changed = None;
        if let Some(known) = self.known.as_mut() {
            if !occupied {
                let mut any = false;
                for iy in rect.min_iy..rect.max_iy {
                    for ix in rect.min_ix..rect.max_ix {
                        any |= known.grid.set(ix, iy, false);
                    }
                }
                known_changed = any.then_some(rect);
            }
        }
        self.sense(known_changed);
    }

    /// Replaces the world grid (e.g. a new map in the editor); the run keeps its pose.
    pub fn replace_grid(&mut self, grid: Grid) {
        self.world_field = DistanceField::new(&grid);
        self.world = grid;
        self.reset_knowledge();
    }
}
