//! Guided navigation: the local planner follows a global path instead of heading straight
//! for the goal, and recovers from stalls. A switch beside the paper's purely local planner
//! (`Params::guided`), off in the paper's presets.
//!
//! Each cycle of a guided run:
//! 1. The path is (re)planned when there is none yet, when the known grid changed so that
//!    a cell of the path ahead is no longer enterable (a sensor reveal), after a live edit,
//!    when the robot is more than [`STRAY_M`] from the path, and after a recovery.
//! 2. The robot's position is projected onto the path (never backward); the local goal is
//!    the point `lookahead_m` further along, and it never moves back.
//! 3. The planner aims its head and goal terms at the local goal, may add the path term,
//!    and its fuzzy input d_g is the path length still to go.
//! 4. Without progress of [`PROGRESS_M`] along the path for [`STALL_CYCLES`] cycles (or
//!    with no admissible command at rest), a recovery runs (see [`recovery`]); after
//!    [`MAX_STRIKES`] recoveries without progress the run is stuck.

pub mod global_path;
mod open_list;
pub mod path;
pub mod recovery;

use serde::{Deserialize, Serialize};

use crate::field::DistanceField;
use crate::footprint::FootprintShape;
use crate::grid::{CellRect, Grid};
use crate::params::Params;
use crate::robot::{Pose, Twist};

pub use global_path::{GlobalPlanner, NoPath};
pub use path::GuidePath;
pub use recovery::{Recovery, RecoveryPhase, RecoveryStep};

/// A robot farther than this from its path replans.
pub const STRAY_M: f64 = 1.0;
/// Progress along the path that counts (metres).
pub const PROGRESS_M: f64 = 0.1;
/// Cycles without progress that make a stall (3 s at the paper's dt).
pub const STALL_CYCLES: usize = 30;
/// Recoveries without progress before the run is stuck.
pub const MAX_STRIKES: usize = 3;

/// What the guidance adds to a cycle's trace.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GuideRecord {
    /// The point the planner aimed at.
    pub local_goal: [f64; 2],
    /// Path length from the robot's projection to the goal.
    pub path_to_go_m: f64,
    /// What the recovery did this cycle.
    pub recovery: RecoveryPhase,
    /// The path was planned anew at the start of this cycle.
    pub replanned: bool,
}

/// Where the planner should aim this cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aim {
    /// The local goal.
    pub local_goal: [f64; 2],
    /// Path length still to go (the fuzzy input d_g).
    pub path_to_go_m: f64,
    /// Distance from the robot to the local goal (d of the goal term).
    pub local_goal_distance_m: f64,
    /// Arc position of the robot's projection on the path.
    pub path_from_m: f64,
    /// Arc position of the local goal on the path.
    pub path_to_m: f64,
}

/// The robot and the planner's verdict at one cycle, for [`Guide::after_plan`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleState {
    /// The cycle's index.
    pub step: usize,
    /// The pose at the start of the cycle.
    pub pose: Pose,
    /// The velocity now (the last command).
    pub twist: Twist,
    /// The planner found no admissible command.
    pub braked: bool,
}

/// What a guided cycle decided after the planner ran.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// Apply the planner's command.
    Planner,
    /// Apply the recovery's command instead.
    Recovery(Twist),
    /// Three recoveries without progress: the run is stuck.
    Stuck,
}

/// The guidance state of one run.
#[derive(Clone, Debug)]
pub struct Guide {
    planner: GlobalPlanner,
    inscribed_m: f64,
    lookahead_m: f64,
    inflation_m: f64,
    recovery_on: bool,
    path: Option<GuidePath>,
    /// The robot's segment and arc position on the path.
    segment: usize,
    robot_arc_m: f64,
    /// Arc position of the local goal (never decreases on one path).
    local_arc_m: f64,
    replan_pending: bool,
    /// Plans made after the first.
    replans: usize,
    /// Plans made in all.
    plans: usize,
    recoveries: usize,
    /// Recoveries since the last progress.
    strikes: usize,
    /// Path to go at the last progress, and the cycle of it.
    mark_to_go_m: f64,
    mark_step: usize,
    recovery: Option<Recovery>,
    /// Whether the last `prepare` planned.
    replanned: bool,
}

/// The radius of the largest disc about the rotation centre inside `shape` (0 when the
/// centre lies outside it).
pub fn inscribed_radius_m(shape: &FootprintShape) -> f64 {
    let v = shape.vertices_m();
    let n = v.len();
    let mut r = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = ex.hypot(ey);
        if len > 0.0 {
            // Counter-clockwise: the inside lies to the left of each edge.
            let inside = (ex * -a[1] - ey * -a[0]) / len;
            r = r.min(inside);
        }
    }
    if r.is_finite() {
        r.max(0.0)
    } else {
        0.0
    }
}

impl Guide {
    /// Guidance for runs on grids like `grid`, for a robot of inscribed radius `inscribed_m`.
    pub fn new(grid: &Grid, inscribed_m: f64, params: &Params) -> Self {
        Self {
            planner: GlobalPlanner::new(grid, inscribed_m, params.inflation_m),
            inscribed_m,
            lookahead_m: params.lookahead_m,
            inflation_m: params.inflation_m,
            recovery_on: params.recovery,
            path: None,
            segment: 0,
            robot_arc_m: 0.0,
            local_arc_m: 0.0,
            replan_pending: true,
            replans: 0,
            plans: 0,
            recoveries: 0,
            strikes: 0,
            mark_to_go_m: f64::INFINITY,
            mark_step: 0,
            recovery: None,
            replanned: false,
        }
    }

    /// The current path, if one has been planned.
    pub fn path(&self) -> Option<&GuidePath> {
        self.path.as_ref()
    }

    /// Plans made after the first one.
    pub fn replans(&self) -> usize {
        self.replans
    }

    /// Recoveries started.
    pub fn recoveries(&self) -> usize {
        self.recoveries
    }

    /// The recovery phase now.
    pub fn phase(&self) -> RecoveryPhase {
        self.recovery.map_or(RecoveryPhase::None, |r| r.phase())
    }

    /// The global planner (for its diagnostics).
    pub fn global_planner(&self) -> &GlobalPlanner {
        &self.planner
    }

    /// The known grid changed in `changed` (already applied to `field`). A live edit always
    /// replans; a sensor reveal replans when a path cell ahead can no longer be entered.
    pub fn known_changed(
        &mut self,
        grid: &Grid,
        field: &DistanceField,
        changed: CellRect,
        edit: bool,
    ) {
        if changed.is_empty() {
            return;
        }
        if !self.planner.fits(grid) {
            self.planner = GlobalPlanner::new(grid, self.inscribed_m, self.inflation_m);
            self.replan_pending = true;
            return;
        }
        self.planner.invalidate(changed);
        if edit {
            self.replan_pending = true;
            return;
        }
        let Some(path) = &self.path else {
            return;
        };
        let (width, _, spacing_m) = self.planner.lattice();
        let changed = self.planner.lattice_rect(changed);
        let margin = ((self.inscribed_m + self.inflation_m) / spacing_m).ceil() as usize + 1;
        let near = CellRect {
            min_ix: changed.min_ix.saturating_sub(margin),
            min_iy: changed.min_iy.saturating_sub(margin),
            max_ix: changed.max_ix + margin,
            max_iy: changed.max_iy + margin,
        };
        let behind_m = self.robot_arc_m - 2.0 * spacing_m;
        let (cells, cell_arc) = path.cells();
        let first = cell_arc.partition_point(|&s| s < behind_m);
        // The robot's own cell may be one it could not enter; only the cells after it count.
        for &cell in &cells[first.max(1)..] {
            let cell = cell as usize;
            let (ix, iy) = (cell % width, cell / width);
            if ix >= near.min_ix
                && ix < near.max_ix
                && iy >= near.min_iy
                && iy < near.max_iy
                && !self.planner.enterable(field, cell)
            {
                self.replan_pending = true;
                return;
            }
        }
    }

    /// Replans now (at cycle `step`) if anything asked for it, moves the robot's projection
    /// and the local goal along the path, and says where to aim. `Err` when there is no path
    /// on the known grid.
    pub fn prepare(
        &mut self,
        step: usize,
        pose: Pose,
        field: &DistanceField,
        goal: [f64; 2],
        tolerance_m: f64,
    ) -> Result<Aim, NoPath> {
        self.replanned = false;
        let robot = [pose.x, pose.y];
        let mut projection = if self.replan_pending {
            None
        } else {
            self.project(robot)
        };
        if projection.is_some_and(|p| p.distance_m > STRAY_M) {
            self.replan_pending = true;
        }
        if self.replan_pending || self.path.is_none() {
            let path = self.planner.plan(field, robot, goal, tolerance_m)?;
            if self.plans > 0 {
                self.replans += 1;
            }
            self.plans += 1;
            self.replan_pending = false;
            self.replanned = true;
            self.segment = 0;
            self.robot_arc_m = 0.0;
            self.local_arc_m = 0.0;
            // Progress is measured along the new path from here on.
            self.mark_to_go_m = path.length_m();
            self.mark_step = step;
            self.path = Some(path);
            projection = self.project(robot);
        }
        let (Some(path), Some(projection)) = (&self.path, projection) else {
            return Err(NoPath::Unreachable);
        };
        if projection.arc_m >= self.robot_arc_m {
            self.segment = projection.segment;
            self.robot_arc_m = projection.arc_m;
        }
        let length = path.length_m();
        self.local_arc_m = self
            .local_arc_m
            .max(self.robot_arc_m + self.lookahead_m)
            .min(length);
        let local_goal = if length - self.robot_arc_m <= self.lookahead_m {
            goal
        } else {
            path.point_at(self.local_arc_m)
        };
        let local_goal_distance_m = (local_goal[0] - pose.x).hypot(local_goal[1] - pose.y);
        Ok(Aim {
            local_goal,
            path_to_go_m: (length - self.robot_arc_m).max(0.0),
            local_goal_distance_m,
            path_from_m: self.robot_arc_m,
            path_to_m: self.local_arc_m,
        })
    }

    /// Where `robot` projects onto the current path, looking ahead from the robot's last
    /// arc position only (`None` without a path).
    fn project(&self, robot: [f64; 2]) -> Option<path::Projection> {
        let path = self.path.as_ref()?;
        let until_m = self.robot_arc_m + self.lookahead_m + 2.0 * STRAY_M;
        Some(path.project(robot, self.segment, until_m))
    }

    /// After the planner ran: watches progress, starts, steps and ends recoveries.
    /// `clearance` gives the robot's clearance at a pose in the known map.
    pub fn after_plan(
        &mut self,
        cycle: CycleState,
        aim: &Aim,
        params: &Params,
        clearance: &dyn Fn(Pose) -> f64,
    ) -> Verdict {
        let CycleState {
            step,
            pose,
            twist: now,
            braked,
        } = cycle;
        if aim.path_to_go_m <= self.mark_to_go_m - PROGRESS_M {
            self.mark_to_go_m = aim.path_to_go_m;
            self.mark_step = step;
            self.strikes = 0;
        }
        if !self.recovery_on {
            return Verdict::Planner;
        }
        if self.recovery.is_none() {
            let at_rest = now.v_mps.abs() < 1e-9 && now.omega_radps.abs() < 1e-9;
            let stalled =
                step.saturating_sub(self.mark_step) >= STALL_CYCLES || (braked && at_rest);
            if !stalled {
                return Verdict::Planner;
            }
            if self.strikes >= MAX_STRIKES {
                return Verdict::Stuck;
            }
            self.strikes += 1;
            self.recoveries += 1;
            self.recovery = Some(Recovery::start(pose));
        }
        let Some(recovery) = self.recovery.as_mut() else {
            return Verdict::Planner;
        };
        match recovery.step(pose, now, aim.local_goal, params, clearance) {
            RecoveryStep::Drive(twist) => Verdict::Recovery(twist),
            RecoveryStep::Done => {
                self.recovery = None;
                self.replan_pending = true;
                // The stall clock starts again after the recovery.
                self.mark_step = step;
                Verdict::Planner
            }
        }
    }

    /// The corner points of the path from the robot's segment to the local goal's.
    pub fn path_ahead(&self, aim: &Aim) -> &[[f64; 2]] {
        let Some(path) = &self.path else {
            return &[];
        };
        let points = path.points();
        if points.is_empty() {
            return &[];
        }
        let last = path
            .arcs()
            .partition_point(|&s| s < aim.path_to_m)
            .min(points.len() - 1);
        let first = self.segment.min(last);
        &points[first..=last]
    }

    /// The record of this cycle for the trace.
    pub fn record(&self, aim: &Aim) -> GuideRecord {
        GuideRecord {
            local_goal: aim.local_goal,
            path_to_go_m: aim.path_to_go_m,
            recovery: self.phase(),
            replanned: self.replanned,
        }
    }
}
