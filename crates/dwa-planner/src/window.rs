//! The dynamic window Vs ∩ Vd (Eqs. 2, 3, 5) and its sample lattice.

use serde::{Deserialize, Serialize};

use crate::params::Params;
use crate::robot::Twist;

/// The velocity window of one cycle: `[v_lo, v_hi] × [omega_lo, omega_hi]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Window {
    /// Lowest linear velocity (m/s).
    pub v_lo: f64,
    /// Highest linear velocity (m/s).
    pub v_hi: f64,
    /// Lowest angular velocity (rad/s).
    pub omega_lo: f64,
    /// Highest angular velocity (rad/s).
    pub omega_hi: f64,
}

/// One axis of the window: Vs ∩ Vd. When the two do not meet (the current velocity lies
/// outside the robot's limits, e.g. after the limits were edited), the window collapses to
/// the reachable value nearest to the limits: the robot moves toward Vs as fast as Vd allows.
fn axis(now: f64, accel: f64, dt_s: f64, min: f64, max: f64) -> (f64, f64) {
    let reach_lo = now - accel * dt_s;
    let reach_hi = now + accel * dt_s;
    let lo = min.max(reach_lo);
    let hi = max.min(reach_hi);
    if lo <= hi {
        (lo, hi)
    } else if reach_hi < min {
        (reach_hi, reach_hi)
    } else {
        (reach_lo, reach_lo)
    }
}

impl Window {
    /// Vs ∩ Vd for the current velocity `now`.
    pub fn new(now: Twist, params: &Params) -> Self {
        let (v_lo, v_hi) = axis(
            now.v_mps,
            params.accel_v_mps2,
            params.dt_s,
            params.v_min_mps,
            params.v_max_mps,
        );
        let (omega_lo, omega_hi) = axis(
            now.omega_radps,
            params.accel_omega_radps2,
            params.dt_s,
            params.omega_min_radps,
            params.omega_max_radps,
        );
        Self {
            v_lo,
            v_hi,
            omega_lo,
            omega_hi,
        }
    }

    /// Whether `twist` lies in the window (closed bounds).
    pub fn contains(&self, twist: Twist) -> bool {
        twist.v_mps >= self.v_lo
            && twist.v_mps <= self.v_hi
            && twist.omega_radps >= self.omega_lo
            && twist.omega_radps <= self.omega_hi
    }

    /// The linear velocity samples, ascending.
    pub fn v_samples(&self, params: &Params) -> Vec<f64> {
        let mut out = Vec::new();
        push_samples(self.v_lo, self.v_hi, params.v_resolution_mps, &mut out);
        out
    }

    /// The angular velocity samples, ascending.
    pub fn omega_samples(&self, params: &Params) -> Vec<f64> {
        let mut out = Vec::new();
        push_samples(
            self.omega_lo,
            self.omega_hi,
            params.omega_resolution_radps,
            &mut out,
        );
        out
    }

    /// The braking command: on each axis, the value in the window nearest to 0 (v and ω as
    /// close to 0 as Vd allows).
    pub fn brake(&self) -> Twist {
        Twist {
            v_mps: 0.0f64.clamp(self.v_lo, self.v_hi),
            omega_radps: 0.0f64.clamp(self.omega_lo, self.omega_hi),
        }
    }
}

/// Appends the lattice `lo + i·res` (i = 0, 1, …) while below `hi − 1e-9·res`, then `hi`
/// itself. `lo ≤ hi` and `res > 0` are the caller's promise.
pub fn push_samples(lo: f64, hi: f64, res: f64, out: &mut Vec<f64>) {
    let limit = hi - 1e-9 * res;
    let mut i = 0usize;
    loop {
        let value = lo + i as f64 * res;
        if value >= limit || value.is_nan() {
            break;
        }
        out.push(value);
        i += 1;
    }
    out.push(hi);
}

/// Number of samples `push_samples` would produce.
pub fn sample_count(lo: f64, hi: f64, res: f64) -> usize {
    let limit = hi - 1e-9 * res;
    let mut i = 0usize;
    while lo + i as f64 * res < limit {
        i += 1;
    }
    i + 1
}
