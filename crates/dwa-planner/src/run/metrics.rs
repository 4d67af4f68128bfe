//! How a run ended and what it measured.

use std::fmt;

use serde::{Deserialize, Serialize};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Within the goal tolerance.
    Reached,
    /// An executed pose had clearance ≤ 0 to the grid (possible only with obstacles the
    /// planner had not seen, or a start inside an obstacle) or to a mover (which may also
    /// walk into the robot).
    Collided,
    /// The pose is less than 0.1 m from the pose 100 cycles ago.
    Stuck,
    /// `max_steps` cycles without any of the above.
    Timeout,
    /// Guided runs: no global path from the robot to the goal on the known grid.
    #[serde(rename = "no_path")]
    NoPath,
}

impl Outcome {
    /// The lowercase name (`reached`, `collided`, `stuck`, `timeout`, `no_path`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Collided => "collided",
            Outcome::Stuck => "stuck",
            Outcome::Timeout => "timeout",
            Outcome::NoPath => "no_path",
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The metrics of a run, so far or final. Keys serialise in snake_case as named.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// `None` while the run goes on.
    pub outcome: Option<Outcome>,
    /// Control cycles executed.
    pub steps: usize,
    /// `steps · dt`.
    pub time_s: f64,
    /// Sum of the distances between consecutive executed poses.
    pub path_length_m: f64,
    /// Minimum over the executed poses (start included) of their clearance in the world.
    pub min_clearance_m: f64,
    /// `path_length / time` (0 before the first cycle).
    pub mean_speed_mps: f64,
    /// Mean |Δv| between consecutive commands, the first one against the start velocity 0.
    pub mean_abs_dv: f64,
    /// Flips of the sign of Δv (|Δv| ≤ 1e-9 counts as no change) per 100 cycles.
    pub accel_sign_changes_per_100: f64,
    /// Σ |Δθ| = Σ |ω| dt.
    pub total_turn_rad: f64,
    /// Guided runs: recoveries started (0 otherwise).
    #[serde(default)]
    pub recoveries: usize,
    /// Guided runs: global paths planned after the first (0 otherwise).
    #[serde(default)]
    pub replans: usize,
    /// Maps with movers: the minimum over the executed poses (start included) of the
    /// clearance to every mover at that pose's time. `None` (and no key in JSON) on a map
    /// without movers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_mover_clearance_m: Option<f64>,
}

impl Metrics {
    /// The outcome's name, or `running` while the run goes on (as reports and tables write
    /// it).
    pub fn outcome_name(&self) -> &'static str {
        self.outcome.map_or("running", |outcome| outcome.as_str())
    }
}
