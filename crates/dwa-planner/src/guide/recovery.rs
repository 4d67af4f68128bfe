//! Recovery from a stall under guidance: turn in place toward the local goal, back up where
//! that is clear, then replan. Every command stays within the acceleration limits (it is
//! reachable from the current velocity in one cycle); backing up is the one motion outside
//! the forward velocity range, at most [`BACKUP_SPEED_MPS`].

use serde::{Deserialize, Serialize};

use crate::params::Params;
use crate::robot::{step_pose, wrap_angle_rad, Pose, Twist};

/// How fast the robot backs up.
pub const BACKUP_SPEED_MPS: f64 = 0.1;
/// How far the robot backs up.
pub const BACKUP_DISTANCE_M: f64 = 0.3;
/// The clearance backing up must keep (in the known map).
pub const BACKUP_MARGIN_M: f64 = 0.03;
/// The turn ends once the heading is within this of the local goal's direction.
pub const TURN_DONE_RAD: f64 = 0.087;
/// A phase gives up after this many cycles (a turn that cannot finish, a back-up that
/// cannot stop).
pub const PHASE_CYCLES: usize = 80;

/// What the recovery is doing this cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecoveryPhase {
    /// Not recovering: the planner drives.
    #[default]
    None,
    /// Turning in place toward the local goal.
    Turn,
    /// Backing up.
    BackUp,
}

impl RecoveryPhase {
    /// The name used in logs (`none`, `turn`, `back_up`).
    pub fn as_str(&self) -> &'static str {
        match self {
            RecoveryPhase::None => "none",
            RecoveryPhase::Turn => "turn",
            RecoveryPhase::BackUp => "back_up",
        }
    }
}

/// A recovery in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recovery {
    phase: RecoveryPhase,
    /// Cycles spent in the current phase.
    cycles: usize,
    /// Where backing up started.
    backup_from: Pose,
    /// Backing up has stopped (done or blocked); the robot is braking to rest.
    backup_stopping: bool,
}

/// What the recovery commands this cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RecoveryStep {
    /// Apply this command.
    Drive(Twist),
    /// The recovery is over: replan and hand back to the planner.
    Done,
}

/// `value` moved toward `target` by at most `max_change`.
fn toward(value: f64, target: f64, max_change: f64) -> f64 {
    value + (target - value).clamp(-max_change, max_change)
}

impl Recovery {
    /// A recovery that starts with the turn.
    pub fn start(pose: Pose) -> Self {
        Self {
            phase: RecoveryPhase::Turn,
            cycles: 0,
            backup_from: pose,
            backup_stopping: false,
        }
    }

    /// The current phase.
    pub fn phase(&self) -> RecoveryPhase {
        self.phase
    }

    /// The command for this cycle. `clearance` is the robot's clearance at a pose in the
    /// known map; `aim` the point to turn toward.
    pub fn step(
        &mut self,
        pose: Pose,
        now: Twist,
        aim: [f64; 2],
        params: &Params,
        clearance: &dyn Fn(Pose) -> f64,
    ) -> RecoveryStep {
        let dv = params.accel_v_mps2 * params.dt_s;
        let dw = params.accel_omega_radps2 * params.dt_s;
        self.cycles += 1;
        if self.phase == RecoveryPhase::Turn {
            let error = wrap_angle_rad((aim[1] - pose.y).atan2(aim[0] - pose.x) - pose.heading_rad);
            let settled = error.abs() <= TURN_DONE_RAD && now.omega_radps.abs() <= dw;
            if settled || self.cycles > PHASE_CYCLES {
                self.enter_backup(pose);
            } else {
                // The fastest turn that can still stop at the target heading.
                let stop_rate = (2.0 * params.accel_omega_radps2 * error.abs()).sqrt();
                let rate = stop_rate
                    .min(
                        params
                            .omega_max_radps
                            .abs()
                            .max(params.omega_min_radps.abs()),
                    )
                    .copysign(error);
                let omega = toward(now.omega_radps, rate, dw)
                    .clamp(params.omega_min_radps, params.omega_max_radps);
                let v = toward(now.v_mps, 0.0, dv);
                let twist = Twist::new(v, omega);
                if clearance(step_pose(pose, twist, params.dt_s)) > 0.0 {
                    return RecoveryStep::Drive(twist);
                }
                // A footprint that cannot turn here: go on to backing up.
                self.enter_backup(pose);
            }
        }
        // Backing up.
        let omega = toward(now.omega_radps, 0.0, dw);
        let moved = pose.distance_to(&self.backup_from);
        let speed = -now.v_mps.min(0.0);
        // Distance covered while braking from the current reverse speed.
        let braking_m = if params.accel_v_mps2 > 0.0 {
            speed * speed / (2.0 * params.accel_v_mps2) + speed * params.dt_s
        } else {
            0.0
        };
        if !self.backup_stopping {
            let faster = toward(now.v_mps, -BACKUP_SPEED_MPS, dv);
            let ahead_m = -faster * params.dt_s
                + faster * faster / (2.0 * params.accel_v_mps2.max(1e-9))
                + BACKUP_MARGIN_M;
            let behind = Pose::new(
                pose.x - ahead_m * pose.heading_rad.cos(),
                pose.y - ahead_m * pose.heading_rad.sin(),
                pose.heading_rad,
            );
            let clear = clearance(behind) > BACKUP_MARGIN_M
                && clearance(step_pose(pose, Twist::new(faster, omega), params.dt_s))
                    > BACKUP_MARGIN_M;
            if clear && moved + braking_m < BACKUP_DISTANCE_M && self.cycles <= PHASE_CYCLES {
                return RecoveryStep::Drive(Twist::new(faster, omega));
            }
            self.backup_stopping = true;
        }
        if now.v_mps.abs() > 1e-12 || now.omega_radps.abs() > 1e-12 {
            return RecoveryStep::Drive(Twist::new(toward(now.v_mps, 0.0, dv), omega));
        }
        RecoveryStep::Done
    }

    fn enter_backup(&mut self, pose: Pose) {
        self.phase = RecoveryPhase::BackUp;
        self.cycles = 0;
        self.backup_from = pose;
        self.backup_stopping = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(_: Pose) -> f64 {
        1.0
    }

    #[test]
    fn turns_then_backs_up_then_ends_within_the_limits() {
        let params = Params::default();
        let mut pose = Pose::new(0.0, 0.0, 0.0);
        let mut twist = Twist::default();
        let mut recovery = Recovery::start(pose);
        let mut phases = vec![];
        for _ in 0..400 {
            match recovery.step(pose, twist, [0.0, 5.0], &params, &open) {
                RecoveryStep::Drive(next) => {
                    assert!((next.v_mps - twist.v_mps).abs() <= 0.02 + 1e-12);
                    assert!(
                        (next.omega_radps - twist.omega_radps).abs()
                            <= params.accel_omega_radps2 * 0.1 + 1e-12
                    );
                    assert!(next.v_mps >= -BACKUP_SPEED_MPS - 1e-12 && next.v_mps <= 0.0);
                    pose = step_pose(pose, next, params.dt_s);
                    twist = next;
                    if phases.last() != Some(&recovery.phase()) {
                        phases.push(recovery.phase());
                    }
                }
                RecoveryStep::Done => break,
            }
        }
        assert_eq!(phases, vec![RecoveryPhase::Turn, RecoveryPhase::BackUp]);
        // Facing the aim point (+y), then backed up about 0.3 m along −y.
        assert!((wrap_angle_rad(pose.heading_rad - std::f64::consts::FRAC_PI_2)).abs() < 0.1);
        assert!(pose.y < -0.2 && pose.y > -0.35, "{pose:?}");
        assert_eq!(twist, Twist::new(0.0, 0.0));
    }

    #[test]
    fn does_not_back_into_a_wall() {
        let params = Params::default();
        let pose = Pose::new(0.0, 0.0, 0.0);
        // A wall right behind: x < -0.02 is blocked.
        let wall = |p: Pose| p.x + 0.02;
        let mut recovery = Recovery::start(pose);
        let step = recovery.step(pose, Twist::default(), [5.0, 0.0], &params, &wall);
        assert_eq!(step, RecoveryStep::Done);
    }
}
