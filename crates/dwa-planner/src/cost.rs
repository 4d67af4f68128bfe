//! The cost terms (maximised) and the weighted scores of Eqs. (6) and (9).
//!
//! These functions are shared by the fast planner and the naive reference, so that both
//! score a candidate with the same arithmetic; they differ only in how the rollout and the
//! distances are computed.

use serde::{Deserialize, Serialize};

use crate::params::{Normalization, Params};

/// The weights of one cycle, as used (θ is 0 when the goal term is off).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// α: the weight of the heading term.
    pub alpha: f64,
    /// β: the weight of the dist (clearance) term.
    pub beta: f64,
    /// γ: the weight of the velocity term.
    pub gamma: f64,
    /// θ: the weight of the goal term of Eq. (9).
    pub theta: f64,
}

/// `head` = 1 − |angle between the endpoint heading and the direction from the endpoint to
/// the goal| / π, with the heading given as a unit vector `(cos θ, sin θ)` and the goal as the
/// offset `(dx, dy)` from the endpoint. 1 when facing the goal, 0 when facing away.
/// At the goal itself (zero offset) the angle is taken as 0.
#[inline]
pub fn head_term(dx: f64, dy: f64, cos_heading: f64, sin_heading: f64) -> f64 {
    let cross = cos_heading * dy - sin_heading * dx;
    let dot = cos_heading * dx + sin_heading * dy;
    1.0 - cross.atan2(dot).abs() * std::f64::consts::FRAC_1_PI
}

/// `dist` = min(c, dist_cap).
#[inline]
pub fn dist_term(clearance_m: f64, dist_cap_m: f64) -> f64 {
    clearance_m.min(dist_cap_m)
}

/// `vel` (Eq. 6) = v / v_max.
#[inline]
pub fn vel_term(v_mps: f64, v_max_mps: f64) -> f64 {
    v_mps / v_max_mps
}

/// `vel'` (Eq. 7, in the form used here) = (v − l·|v − v_prev|) / v_max.
#[inline]
pub fn smooth_vel_term(v_mps: f64, v_prev_mps: f64, l_penalty: f64, v_max_mps: f64) -> f64 {
    (v_mps - l_penalty * (v_mps - v_prev_mps).abs()) / v_max_mps
}

/// `goal` (Eq. 8) = k · (1 − d_g / d), d_g from the endpoint to the goal, d from the run's
/// start to the goal (not clamped). 0 when d is 0 (nothing to measure progress against).
#[inline]
pub fn goal_term(d_g_m: f64, start_goal_m: f64, k_goal: f64) -> f64 {
    if start_goal_m > 0.0 {
        k_goal * (1.0 - d_g_m / start_goal_m)
    } else {
        0.0
    }
}

/// The velocity term of the configuration: vel' with the smooth-velocity improvement, else vel.
#[inline]
pub fn velocity_term(v_mps: f64, v_prev_mps: f64, params: &Params) -> f64 {
    if params.improvements.smooth_velocity {
        smooth_vel_term(v_mps, v_prev_mps, params.l_penalty, params.v_max_mps)
    } else {
        vel_term(v_mps, params.v_max_mps)
    }
}

/// Whether a candidate with clearance `c` and command (v, ω) is admissible: `c > 0` and
/// Va (Eq. 4) `v ≤ sqrt(2 c a_v)`, and `|ω| ≤ sqrt(2 c a_ω)` when that switch is on.
#[inline]
pub fn admissible(clearance_m: f64, v_mps: f64, omega_radps: f64, params: &Params) -> bool {
    if clearance_m.is_nan() || clearance_m <= 0.0 {
        return false;
    }
    // Squared (both sides are non-negative where it matters): no square root per candidate.
    if v_mps > 0.0 && v_mps * v_mps > 2.0 * clearance_m * params.accel_v_mps2 {
        return false;
    }
    !(params.angular_admissibility
        && omega_radps * omega_radps > 2.0 * clearance_m * params.accel_omega_radps2)
}

/// The smallest clearance at which (v, ω) passes Va: `v²/(2 a_v)` for v > 0 (and
/// `ω²/(2 a_ω)` with the angular part on); 0 at rest (then only `c > 0` is asked);
/// infinite when an acceleration is 0 and the velocity is not.
#[inline]
pub fn admissible_clearance_m(v_mps: f64, omega_radps: f64, params: &Params) -> f64 {
    let part = |x: f64, accel: f64| {
        if x == 0.0 {
            0.0
        } else if accel > 0.0 {
            x * x / (2.0 * accel)
        } else {
            f64::INFINITY
        }
    };
    let linear = if v_mps > 0.0 {
        part(v_mps, params.accel_v_mps2)
    } else {
        0.0
    };
    if params.angular_admissibility {
        linear.max(part(omega_radps, params.accel_omega_radps2))
    } else {
        linear
    }
}

/// The clearance above which neither `dist` nor admissibility of (v, ω) can change, with a
/// small safety margin: the planner may stop refining a candidate's clearance there.
#[inline]
pub fn clearance_that_matters_m(v_mps: f64, omega_radps: f64, params: &Params) -> f64 {
    let margin = |c: f64| c * (1.0 + 1e-9) + 1e-9;
    let mut need = params.dist_cap_m;
    if params.accel_v_mps2 > 0.0 {
        need = need.max(margin(v_mps * v_mps / (2.0 * params.accel_v_mps2)));
    } else if v_mps > 0.0 {
        // With a_v = 0 no positive speed is admissible at any clearance.
        need = f64::INFINITY;
    }
    if params.angular_admissibility {
        if params.accel_omega_radps2 > 0.0 {
            need = need.max(margin(
                omega_radps * omega_radps / (2.0 * params.accel_omega_radps2),
            ));
        } else if omega_radps != 0.0 {
            need = f64::INFINITY;
        }
    }
    need
}

/// One term of a score: the four of Eqs. (6) and (9), and the path term of guided cycles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Term {
    /// The heading term (weight α).
    Head,
    /// The dist (clearance) term (weight β).
    Dist,
    /// The velocity term, vel or vel' (weight γ).
    Vel,
    /// The goal term of Eq. (8) (weight θ).
    Goal,
    /// The path term of a guided cycle (its path weight).
    Path,
}

/// The divisors of the normalisation for one cycle: a raw term is divided by its divisor
/// (0 means the term is 0 for every candidate).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Scale {
    /// Divisor of the heading term.
    pub head: f64,
    /// Divisor of the dist term.
    pub dist: f64,
    /// Divisor of the velocity term.
    pub vel: f64,
    /// Divisor of the goal term.
    pub goal: f64,
    /// Divisor of the path term: 0 unless the cycle is guided with a path term, which sets it.
    #[serde(default)]
    pub path: f64,
}

impl Scale {
    /// The divisors for `normalization`, from the sums of absolute values over the admissible
    /// candidates (used by `Sum`). The path divisor is 0 (no path term).
    pub fn new(normalization: Normalization, abs_sums: [f64; 4], dist_cap_m: f64) -> Self {
        match normalization {
            Normalization::Sum => Self {
                head: abs_sums[0],
                dist: abs_sums[1],
                vel: abs_sums[2],
                goal: abs_sums[3],
                path: 0.0,
            },
            Normalization::Bounds => Self {
                head: 1.0,
                dist: dist_cap_m,
                vel: 1.0,
                goal: 1.0,
                path: 0.0,
            },
        }
    }

    /// The divisor of `term`.
    pub fn divisor(&self, term: Term) -> f64 {
        match term {
            Term::Head => self.head,
            Term::Dist => self.dist,
            Term::Vel => self.vel,
            Term::Goal => self.goal,
            Term::Path => self.path,
        }
    }

    /// The raw value `raw` of `term` normalised as the score uses it: divided by the term's
    /// divisor, 0 when that is 0 — the division [`score`] makes, so a term shown on its own is
    /// exactly the value the score weighted.
    #[inline]
    pub fn normalized(&self, term: Term, raw: f64) -> f64 {
        scaled(raw, self.divisor(term))
    }
}

#[inline]
fn scaled(term: f64, divisor: f64) -> f64 {
    if divisor != 0.0 {
        term / divisor
    } else {
        0.0
    }
}

/// The score of Eq. (6) / Eq. (9): `α head + β dist + γ vel + θ goal` with normalised terms
/// (θ is 0 when the goal term is off).
#[inline]
pub fn score(weights: &Weights, scale: &Scale, head: f64, dist: f64, vel: f64, goal: f64) -> f64 {
    weights.alpha * scaled(head, scale.head)
        + weights.beta * scaled(dist, scale.dist)
        + weights.gamma * scaled(vel, scale.vel)
        + weights.theta * scaled(goal, scale.goal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_is_one_facing_the_goal_and_zero_facing_away() {
        assert!((head_term(1.0, 0.0, 1.0, 0.0) - 1.0).abs() < 1e-15);
        assert!(head_term(-1.0, 0.0, 1.0, 0.0).abs() < 1e-15);
        // 90° off: one half.
        assert!((head_term(0.0, 2.0, 1.0, 0.0) - 0.5).abs() < 1e-15);
        assert!((head_term(0.0, -2.0, 1.0, 0.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn velocity_terms_follow_eq_6_and_7() {
        assert_eq!(vel_term(0.5, 1.0), 0.5);
        assert!((smooth_vel_term(0.5, 0.3, 0.5, 1.0) - 0.4).abs() < 1e-15);
        assert!((smooth_vel_term(0.3, 0.5, 0.5, 2.0) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn goal_term_is_zero_at_start_distance_and_k_at_goal() {
        assert_eq!(goal_term(10.0, 10.0, 1.0), 0.0);
        assert_eq!(goal_term(0.0, 10.0, 2.0), 2.0);
        assert!(goal_term(12.0, 10.0, 1.0) < 0.0, "not clamped");
        assert_eq!(goal_term(1.0, 0.0, 1.0), 0.0);
    }

    #[test]
    fn admissibility_follows_va() {
        let params = Params::paper_improved();
        // sqrt(2 · 0.4 · 0.2) = 0.4
        assert!(admissible(0.4, 0.39, 0.0, &params));
        assert!(!admissible(0.4, 0.41, 0.0, &params));
        assert!(!admissible(0.0, 0.0, 0.0, &params));
        let angular = Params {
            angular_admissibility: true,
            ..params
        };
        assert!(!admissible(0.01, 0.0, 0.5, &angular));
        assert!(admissible(0.01, 0.0, 0.1, &angular));
    }
}
