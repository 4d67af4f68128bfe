//! Moving obstacles ("movers"): a shape that travels along a polyline of waypoints at a
//! constant speed, round a loop or back and forth.
//!
//! - [`kinematics`]: where a mover is at time t, in closed form from t (nothing is
//!   accumulated, so any time can be asked in any order and gives the same bits).
//! - [`shape_query`]: the clearance between a placed robot footprint and a placed mover shape,
//!   by parry2d (the closed form for a disc against a disc), with a bounding-circle test
//!   first.
//! - [`tracking`]: what the planner knows of the movers: the ones within sensor range, each
//!   either where it is now (static) or extrapolated at constant velocity from its last two
//!   observed positions (predict).
//!
//! A map's movers are plain data ([`Mover`]); validation ([`Mover::validate`]) says what is
//! wrong in words, and the map reader adds the file, line and column.

pub mod kinematics;
pub mod shape_query;
pub mod tracking;

use serde::{Deserialize, Serialize};

pub use kinematics::mover_pose_at;
pub use shape_query::RobotBody;
pub use tracking::{MoverTracker, Observation, TrackedMover};

/// Waypoints lie within this distance of the origin on each axis (metres), so that path
/// lengths and positions stay far from overflow.
pub const MAX_COORDINATE_M: f64 = 1e6;
/// The highest mover speed accepted (m/s).
pub const MAX_SPEED_MPS: f64 = 1e3;
/// The largest phase accepted, either way (seconds).
pub const MAX_PHASE_S: f64 = 1e9;

/// The shape of a mover, in metres, centred on its position.
///
/// RON: `Disc(radius_m: 0.3)`, `Rect(length_m: 0.6, width_m: 0.4)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum MoverShape {
    /// A disc.
    Disc {
        /// Radius (metres, positive).
        radius_m: f64,
    },
    /// A rectangle whose length lies along the mover's direction of travel.
    Rect {
        /// Along the direction of travel (metres, positive).
        length_m: f64,
        /// Across it (metres, positive).
        width_m: f64,
    },
}

impl MoverShape {
    /// The radius of the smallest circle about the centre that holds the shape: the
    /// broad-phase bound of every robot–mover query.
    pub fn bounding_radius_m(&self) -> f64 {
        match *self {
            MoverShape::Disc { radius_m } => radius_m,
            MoverShape::Rect { length_m, width_m } => (0.5 * length_m).hypot(0.5 * width_m),
        }
    }

    /// Checks the sizes; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "{name} must be a positive number of metres, not {value}"
                ))
            }
        };
        match *self {
            MoverShape::Disc { radius_m } => positive("radius_m", radius_m),
            MoverShape::Rect { length_m, width_m } => {
                positive("length_m", length_m)?;
                positive("width_m", width_m)
            }
        }
    }

    /// Distance from the point `(x, y)` to the shape placed at `pose` (0 inside it): how far
    /// a sensor at that point must reach to see the mover.
    pub fn distance_from_point_m(&self, pose: crate::robot::Pose, x: f64, y: f64) -> f64 {
        let (dx, dy) = (x - pose.x, y - pose.y);
        match *self {
            MoverShape::Disc { radius_m } => (dx.hypot(dy) - radius_m).max(0.0),
            MoverShape::Rect { length_m, width_m } => {
                let (s, c) = pose.heading_rad.sin_cos();
                let along = (c * dx + s * dy).abs() - 0.5 * length_m;
                let across = (-s * dx + c * dy).abs() - 0.5 * width_m;
                along.max(0.0).hypot(across.max(0.0))
            }
        }
    }
}

/// How a mover runs its path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PathMode {
    /// Round the closed polyline: after the last waypoint, straight back to the first.
    #[default]
    Loop,
    /// Back and forth: to the last waypoint, then back along the same polyline to the first.
    PingPong,
}

/// A moving obstacle of a map.
///
/// RON: `(shape: Disc(radius_m: 0.3), path: [(4.0, 2.0), (4.0, 10.0)], speed_mps: 0.5,
/// mode: PingPong, phase_s: 0.0)`; `phase_s` is optional (default 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mover {
    /// The shape, centred on the mover's position.
    pub shape: MoverShape,
    /// The waypoints (metres, world frame), at least one.
    pub path: Vec<[f64; 2]>,
    /// Speed along the path (m/s, at least 0).
    pub speed_mps: f64,
    /// Round the loop or back and forth.
    pub mode: PathMode,
    /// The mover is where it would be this many seconds into its path at t = 0 (may be
    /// negative).
    #[serde(default)]
    pub phase_s: f64,
}

impl Mover {
    /// Checks the mover: a valid shape, at least one waypoint, finite waypoints, a finite
    /// speed of at least 0, a finite phase; a mover with a positive speed needs a path of
    /// positive length (a single waypoint is a mover that stands still, so its speed must
    /// be 0). Waypoints may lie outside the map. The message names the field.
    pub fn validate(&self) -> Result<(), String> {
        self.check().map_err(|(_, message)| message)
    }

    /// [`validate`](Self::validate), with the name of the field that is wrong (`shape`,
    /// `path`, `speed_mps` or `phase_s`), so that a map reader can point at it.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        self.shape.validate().map_err(|m| ("shape", m))?;
        if self.path.is_empty() {
            return Err(("path", "path needs at least one waypoint".to_string()));
        }
        if let Some(i) = self
            .path
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err((
                "path",
                format!(
                    "path waypoint {} is not finite: ({}, {})",
                    i + 1,
                    self.path[i][0],
                    self.path[i][1]
                ),
            ));
        }
        if let Some(i) = self
            .path
            .iter()
            .position(|p| p[0].abs() > MAX_COORDINATE_M || p[1].abs() > MAX_COORDINATE_M)
        {
            return Err((
                "path",
                format!(
                    "path waypoint {} lies more than {MAX_COORDINATE_M} m from the origin",
                    i + 1
                ),
            ));
        }
        let speed = self.speed_mps;
        if !(speed.is_finite() && speed >= 0.0) {
            return Err((
                "speed_mps",
                format!("speed_mps must be a finite number of at least 0, not {speed}"),
            ));
        }
        if speed > MAX_SPEED_MPS {
            return Err((
                "speed_mps",
                format!("speed_mps must be at most {MAX_SPEED_MPS}, not {speed}"),
            ));
        }
        if !(self.phase_s.is_finite() && self.phase_s.abs() <= MAX_PHASE_S) {
            return Err((
                "phase_s",
                format!(
                    "phase_s must be finite and within ±{MAX_PHASE_S} s, not {}",
                    self.phase_s
                ),
            ));
        }
        if speed > 0.0 && kinematics::open_length_m(&self.path) == 0.0 {
            return Err((
                "path",
                format!(
                    "a mover with speed_mps {speed} needs a path of positive length \
                     (a single waypoint is a mover that stands still: give it speed_mps 0.0)"
                ),
            ));
        }
        Ok(())
    }

    /// The mover's pose (centre and direction of travel) at time `t_s` of the run.
    pub fn pose_at(&self, t_s: f64) -> crate::robot::Pose {
        mover_pose_at(self, t_s)
    }
}
