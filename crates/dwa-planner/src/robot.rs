//! The robot model: a unicycle (Eq. 1 of the paper) and its footprint.
//!
//! Integration is forward Euler with the *old* heading for the position update:
//! `x += v cosθ dt; y += v sinθ dt; θ += ω dt`. Every rollout of the crate (the planner's
//! fast recurrence included) sums poses in this order, so they agree to the bit where they
//! are meant to.

mod footprint;

use serde::{Deserialize, Serialize};

pub use footprint::{Footprint, FootprintShape};

/// Position (metres, world frame) and heading (radians, counter-clockwise from +x).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position along the world x axis (metres).
    pub x: f64,
    /// Position along the world y axis (metres).
    pub y: f64,
    /// Heading, counter-clockwise from +x (radians).
    pub heading_rad: f64,
}

impl Pose {
    /// A pose from position and heading.
    pub fn new(x: f64, y: f64, heading_rad: f64) -> Self {
        Self { x, y, heading_rad }
    }

    /// Euclidean distance between the positions of two poses (headings ignored).
    pub fn distance_to(&self, other: &Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// Euclidean distance from the position to a point.
    pub fn distance_to_point(&self, point: [f64; 2]) -> f64 {
        (self.x - point[0]).hypot(self.y - point[1])
    }
}

/// A velocity command: linear (m/s) and angular (rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity along the heading (m/s).
    pub v_mps: f64,
    /// Angular velocity, counter-clockwise (rad/s).
    pub omega_radps: f64,
}

impl Twist {
    /// A twist from linear and angular velocity.
    pub fn new(v_mps: f64, omega_radps: f64) -> Self {
        Self { v_mps, omega_radps }
    }
}

/// One Euler step of Eq. (1): the position moves along the old heading, then the heading turns.
pub fn step_pose(pose: Pose, twist: Twist, dt_s: f64) -> Pose {
    Pose {
        x: pose.x + twist.v_mps * pose.heading_rad.cos() * dt_s,
        y: pose.y + twist.v_mps * pose.heading_rad.sin() * dt_s,
        heading_rad: pose.heading_rad + twist.omega_radps * dt_s,
    }
}

/// How far a rollout predicts: the time step and the number of steps.
///
/// [`crate::Params`] converts into it (`&params` gives its `dt_s` and `predict_steps()`), so
/// `rollout(pose, twist, &params)` predicts what the planner predicts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Horizon {
    /// The time step (seconds).
    pub dt_s: f64,
    /// The number of steps.
    pub steps: usize,
}

/// The predicted poses of a constant command over `horizon`, not including the current pose
/// (`horizon.steps` of them: 30 with the paper's defaults).
///
/// This is the reference rollout (per-pose trigonometry); the planner's fast path uses a
/// rotation recurrence that is checked against it.
pub fn rollout(pose: Pose, twist: Twist, horizon: impl Into<Horizon>) -> Vec<Pose> {
    let Horizon { dt_s, steps } = horizon.into();
    let mut poses = Vec::with_capacity(steps);
    let mut current = pose;
    for _ in 0..steps {
        current = step_pose(current, twist, dt_s);
        poses.push(current);
    }
    poses
}

/// Wraps an angle to `(-π, π]`.
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if angle_rad > -PI && angle_rad <= PI {
        return angle_rad;
    }
    let wrapped = (angle_rad + PI).rem_euclid(TAU) - PI;
    // rem_euclid gives [0, 2π), so the result is in [-π, π); map -π to π.
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn step_uses_the_old_heading() {
        let p = step_pose(Pose::new(1.0, 2.0, 0.0), Twist::new(1.0, 1.0), 0.1);
        assert_eq!(p.y, 2.0, "the first step moves along the old heading (0)");
        assert!((p.x - 1.1).abs() < 1e-15);
        assert!((p.heading_rad - 0.1).abs() < 1e-15);
    }

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        assert!((wrap_angle_rad(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle_rad(-3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle_rad(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_angle_rad(2.0 * PI + 0.5) - 0.5).abs() < 1e-12);
        assert!(wrap_angle_rad(-PI) > 0.0);
    }
}
