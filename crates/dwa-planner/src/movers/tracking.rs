//! What the planner knows of the movers each cycle.
//!
//! - **Seen.** Without a sensor range every mover is seen. With one, a mover is seen in a
//!   cycle when some point of its shape lies within `sensor_range_m` of the robot's centre
//!   (the rule the sensor applies to obstacle cells); a mover out of range is unknown to the
//!   planner, and forgotten when it leaves.
//! - **Static.** A seen mover is an obstacle where it is now, for the whole prediction.
//! - **Predict.** A seen mover is extrapolated at constant velocity from its last two
//!   observed positions (this cycle's and the previous cycle's, one dt apart); its heading
//!   is kept. A mover seen for the first time (no previous observation) is taken to stand
//!   still until the next cycle. This is an estimate from observations, not the mover's true
//!   future path: a mover about to turn a corner is predicted to go straight on.

use serde::{Deserialize, Serialize};

use super::{Mover, MoverShape};
use crate::params::MoverPlanning;
use crate::robot::Pose;

/// A mover as the planner sees it in one cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackedMover {
    /// Index of the mover in the map's list.
    pub index: usize,
    /// Its shape.
    pub shape: MoverShape,
    /// Where it is seen now.
    pub pose: Pose,
    /// The velocity it is assumed to keep (m/s, world frame); zero in static mode.
    pub velocity_mps: [f64; 2],
}

impl TrackedMover {
    /// Where the planner expects the mover `after_s` seconds from now (for a predicted pose
    /// of a candidate, and for drawing the prediction at a trajectory's time steps).
    #[inline]
    pub fn pose_after(&self, after_s: f64) -> Pose {
        Pose::new(
            self.pose.x + self.velocity_mps[0] * after_s,
            self.pose.y + self.velocity_mps[1] * after_s,
            self.pose.heading_rad,
        )
    }
}

/// The observations a run keeps between cycles: for each mover, its position in the
/// previous cycle if it was seen then.
#[derive(Clone, Debug, Default)]
pub struct MoverTracker {
    previous: Vec<Option<[f64; 2]>>,
}

/// One cycle's view of the world for [`MoverTracker::observe`].
#[derive(Clone, Copy, Debug)]
pub struct Observation {
    /// The run's time now (seconds).
    pub t_s: f64,
    /// The control cycle (seconds), the time between two observations.
    pub dt_s: f64,
    /// The robot's pose now.
    pub robot: Pose,
    /// The sensor range, if any (metres).
    pub sensor_range_m: Option<f64>,
    /// Static or predict.
    pub planning: MoverPlanning,
}

impl MoverTracker {
    /// Forgets every observation (a new run, or new movers).
    pub fn reset(&mut self) {
        self.previous.clear();
    }

    /// Observes `movers` at `obs.t_s` and writes what the planner knows of them into `out`
    /// (cleared first), in the movers' order.
    pub fn observe(&mut self, movers: &[Mover], obs: Observation, out: &mut Vec<TrackedMover>) {
        out.clear();
        self.previous.resize(movers.len(), None);
        for (index, mover) in movers.iter().enumerate() {
            let pose = mover.pose_at(obs.t_s);
            let seen = obs.sensor_range_m.is_none_or(|range| {
                mover
                    .shape
                    .distance_from_point_m(pose, obs.robot.x, obs.robot.y)
                    <= range
            });
            let previous =
                std::mem::replace(&mut self.previous[index], seen.then_some([pose.x, pose.y]));
            if !seen {
                continue;
            }
            let velocity_mps = match (obs.planning, previous) {
                (MoverPlanning::Predict, Some(p)) if obs.dt_s > 0.0 => {
                    [(pose.x - p[0]) / obs.dt_s, (pose.y - p[1]) / obs.dt_s]
                }
                _ => [0.0, 0.0],
            };
            out.push(TrackedMover {
                index,
                shape: mover.shape,
                pose,
                velocity_mps,
            });
        }
    }
}
