//! Movers in a cycle: each candidate's clearance becomes the minimum of its clearance to the
//! static obstacles (from the rollouts) and to every mover the planner knows, pose by pose
//! at the pose's own time, and its collision and admissibility follow from that clearance
//! exactly as they do for static obstacles.
//!
//! Pose k (k = 1…steps) of a candidate lies k·dt ahead and is checked against each mover's
//! pose k·dt ahead ([`TrackedMover::pose_after`]: where it is now in static mode, its
//! constant-velocity extrapolation in predict mode).
//!
//! # Performance
//! Nothing runs on a map without movers (the pass is not entered). A mover that no pose of
//! any candidate can come near within the clearance that matters is dropped for the whole
//! cycle; for the rest, each pose is tested against bounding circles (squared, no root)
//! before the exact query, and only a clearance below the candidate's current minimum is
//! asked for, so that parry2d sees the few poses that can change a decision.

use crate::cost;
use crate::movers::{RobotBody, TrackedMover};
use crate::params::Params;
use crate::robot::Pose;

/// One cycle's inputs to the pass.
pub(super) struct MoverPass<'a> {
    pub movers: &'a [TrackedMover],
    pub body: &'a RobotBody,
    pub params: &'a Params,
    pub pose: Pose,
    pub v: &'a [f64],
    pub omega: &'a [f64],
    /// Path shapes, k-major (`k * nw + iw`), as the rollouts use them.
    pub shape_x: &'a [f64],
    pub shape_y: &'a [f64],
    pub steps: usize,
    /// Every candidate, not only the admissible ones, and without a cap (capture).
    pub capture: bool,
    /// No candidate's clearance matters above this (infinite when capturing).
    pub clearance_cap: f64,
}

/// The per-candidate arrays the pass reads and updates.
pub(super) struct PassOut<'a> {
    pub clearance: &'a mut [f64],
    pub colliding: &'a mut [bool],
    pub admissible: &'a mut [bool],
    /// Reused list of the movers that can matter this cycle.
    pub active: &'a mut Vec<usize>,
}

impl MoverPass<'_> {
    /// Folds the movers into every candidate; returns the new number of admissible
    /// candidates.
    pub(super) fn apply(&self, out: PassOut<'_>) -> usize {
        let dt = self.params.dt_s;
        let nw = self.omega.len();
        let horizon_s = self.steps as f64 * dt;
        let reach_m = self.v.iter().fold(0.0f64, |a, &v| a.max(v.abs())) * horizon_s;
        out.active.clear();
        for (j, mover) in self.movers.iter().enumerate() {
            let from = mover.pose_after(0.0);
            let to = mover.pose_after(horizon_s);
            let apart =
                distance_point_segment([self.pose.x, self.pose.y], [from.x, from.y], [to.x, to.y]);
            let lower =
                apart - reach_m - self.body.bounding_radius_m() - mover.shape.bounding_radius_m();
            // Kept unless certainly beyond the clearance that matters (a NaN bound keeps it).
            let beyond = lower >= self.clearance_cap;
            if !beyond {
                out.active.push(j);
            }
        }
        let mut admissible_count = 0;
        for i in 0..out.clearance.len() {
            if out.active.is_empty() || !(self.capture || out.admissible[i]) {
                admissible_count += out.admissible[i] as usize;
                continue;
            }
            let (iv, iw) = (i / nw, i % nw);
            let (v, omega) = (self.v[iv], self.omega[iw]);
            let vdt = v * dt;
            let mut lowest = out.clearance[i];
            let mut mover_lowest = f64::INFINITY;
            'poses: for k in 0..self.steps {
                let ahead_s = (k + 1) as f64 * dt;
                let at = Pose::new(
                    self.pose.x + vdt * self.shape_x[k * nw + iw],
                    self.pose.y + vdt * self.shape_y[k * nw + iw],
                    self.pose.heading_rad + omega * ahead_s,
                );
                for &j in out.active.iter() {
                    let mover = &self.movers[j];
                    let c = self.body.clearance_below_m(
                        at,
                        &mover.shape,
                        mover.pose_after(ahead_s),
                        lowest,
                    );
                    if c < lowest {
                        lowest = c;
                        mover_lowest = c;
                        // Past a collision nothing changes the candidate's fate.
                        if c <= 0.0 && !self.capture {
                            break 'poses;
                        }
                    }
                }
            }
            if mover_lowest < out.clearance[i] {
                out.clearance[i] = mover_lowest;
                let collided = mover_lowest <= 0.0;
                out.colliding[i] |= collided;
                out.admissible[i] = out.admissible[i]
                    && !collided
                    && cost::admissible(mover_lowest, v, omega, self.params);
            }
            admissible_count += out.admissible[i] as usize;
        }
        admissible_count
    }
}

/// Distance from `p` to the segment from `a` to `b`.
fn distance_point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let length2 = ux * ux + uy * uy;
    let f = if length2 > 0.0 {
        (((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - f * ux).hypot(p[1] - a[1] - f * uy)
}
