//! Deliberately naive references: the definitions that the fast paths are tested against.
//!
//! Distances here scan every obstacle cell, with the exact distance functions of
//! [`crate::geometry`]: they define what "exact" means for the whole crate.
//! [`naive_plan`] is one planning cycle written the plain way (per-pose trigonometry, a full
//! scan of the grid for every distance, fresh allocations); the fast [`crate::Planner`] must
//! pick the same command.
//!
//! Architecture invariant: no production module uses this one; only the tests, the examples
//! and the timing module ([`crate::bench`]) do (a test checks it).

use crate::cost::{self, Scale, Weights};
use crate::fuzzy::FuzzyController;
use crate::geometry::{border_distance, packed_square_distance};
use crate::grid::Grid;
use crate::params::Params;
use crate::robot::{rollout, FootprintShape, Pose, Twist};
use crate::window::Window;

pub use crate::geometry::{distance_point_square, distance_to_border};

/// Distance from (x, y) to the nearest obstacle square or the map border, by scanning every
/// obstacle cell. 0 inside an obstacle or outside the map. NaN input gives 0 (treated as
/// outside the map).
pub fn naive_obstacle_distance_m(grid: &Grid, x: f64, y: f64) -> f64 {
    if x.is_nan() || y.is_nan() {
        return 0.0;
    }
    let res = grid.resolution_m();
    let mut best = distance_to_border(grid, x, y);
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.is_obstacle(ix, iy) {
                let [cx, cy] = grid.cell_min_corner_m(ix, iy);
                best = best.min(distance_point_square(x, y, cx, cy, res));
            }
        }
    }
    best
}

/// The brute-force clearance: the placed polygon against every obstacle square of `grid`
/// and its border, exactly; 0 when touching or overlapping, and for a non-finite pose.
pub fn naive_footprint_clearance_m(grid: &Grid, shape: &FootprintShape, pose: Pose) -> f64 {
    if !(pose.x.is_finite() && pose.y.is_finite() && pose.heading_rad.is_finite()) {
        return 0.0;
    }
    let (s, c) = pose.heading_rad.sin_cos();
    let mut buf = Vec::new();
    let polygon = shape.place_packed([pose.x, pose.y], [s, c], grid.resolution_m(), &mut buf);
    let res = grid.resolution_m();
    let mut best = border_distance(grid, polygon.vertices);
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.is_obstacle(ix, iy) {
                let [sx, sy] = grid.cell_min_corner_m(ix, iy);
                best = best.min(packed_square_distance(&polygon, sx, sy, res));
            }
        }
    }
    best
}

/// The result of [`naive_plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct NaiveDecision {
    /// The command to apply.
    pub twist: Twist,
    /// Index of the chosen candidate in lattice order, `None` when braking.
    pub chosen_index: Option<usize>,
    /// No candidate was admissible: the command brakes.
    pub braked: bool,
    /// The weights used.
    pub weights: Weights,
    /// Per candidate, lattice order: the exact minimum clearance along the whole rollout.
    pub clearances_m: Vec<f64>,
    /// Per candidate: admissibility.
    pub admissible: Vec<bool>,
    /// Per candidate: the score (`-inf` when not admissible).
    pub scores: Vec<f64>,
}

/// One planning cycle computed the plain way, for checking the fast planner and for the
/// benchmark's baseline: every predicted pose by [`rollout`] (two trigonometric calls per
/// pose), every distance by [`naive_obstacle_distance_m`] (a scan of the whole grid).
///
/// `now` is the robot's velocity now (v_prev of Eq. 7); `start_goal_m` is d of Eq. (8).
pub fn naive_plan(
    grid: &Grid,
    pose: Pose,
    now: Twist,
    goal: [f64; 2],
    start_goal_m: f64,
    params: &Params,
    fuzzy: &FuzzyController,
) -> NaiveDecision {
    let radius = params.robot_radius_m;
    // A non-disc footprint: the brute-force polygon clearance (the disc keeps its formula).
    let shape = params.footprint.shape().ok().flatten();
    let clearance_at = |p: Pose| match &shape {
        None => naive_obstacle_distance_m(grid, p.x, p.y) - radius,
        Some(shape) => naive_footprint_clearance_m(grid, shape, p),
    };
    let clearance_now = clearance_at(pose);
    let goal_now = ((goal[0] - pose.x).powi(2) + (goal[1] - pose.y).powi(2)).sqrt();
    let (beta, gamma, theta) = if params.improvements.fuzzy_weights {
        let system = fuzzy.system();
        let out = fuzzy.infer(system.d_o.clamp(clearance_now), system.d_g.clamp(goal_now));
        (out.beta, out.gamma, out.theta)
    } else {
        (params.beta, params.gamma, params.theta)
    };
    let weights = Weights {
        alpha: params.alpha,
        beta,
        gamma,
        theta: if params.improvements.goal_term {
            theta
        } else {
            0.0
        },
    };

    let window = Window::new(now, params);
    let mut twists = Vec::new();
    for v in window.v_samples(params) {
        for omega in window.omega_samples(params) {
            twists.push(Twist::new(v, omega));
        }
    }
    let mut clearances_m = Vec::new();
    let mut admissible = Vec::new();
    let mut terms = Vec::new();
    for &twist in &twists {
        let poses = rollout(pose, twist, params);
        let clearance = poses
            .iter()
            .map(|&p| clearance_at(p))
            .fold(f64::INFINITY, f64::min);
        let ok = cost::admissible(clearance, twist.v_mps, twist.omega_radps, params);
        let end = poses[poses.len() - 1];
        let (dx, dy) = (goal[0] - end.x, goal[1] - end.y);
        terms.push([
            cost::head_term(dx, dy, end.heading_rad.cos(), end.heading_rad.sin()),
            cost::dist_term(clearance, params.dist_cap_m),
            cost::velocity_term(twist.v_mps, now.v_mps, params),
            cost::goal_term((dx * dx + dy * dy).sqrt(), start_goal_m, params.k_goal),
        ]);
        clearances_m.push(clearance);
        admissible.push(ok);
    }
    let mut sums = [0.0f64; 4];
    for (t, _) in terms.iter().zip(&admissible).filter(|(_, &ok)| ok) {
        for (sum, value) in sums.iter_mut().zip(t) {
            *sum += value.abs();
        }
    }
    let scale = Scale::new(params.normalization, sums, params.dist_cap_m);
    let scores: Vec<f64> = terms
        .iter()
        .zip(&admissible)
        .map(|(t, &ok)| {
            if ok {
                cost::score(&weights, &scale, t[0], t[1], t[2], t[3])
            } else {
                f64::NEG_INFINITY
            }
        })
        .collect();
    let mut chosen_index = None;
    for (i, &s) in scores.iter().enumerate() {
        if admissible[i] && chosen_index.is_none_or(|b: usize| s > scores[b]) {
            chosen_index = Some(i);
        }
    }
    let (twist, braked) = match chosen_index {
        Some(i) => (twists[i], false),
        None => (window.brake(), true),
    };
    NaiveDecision {
        twist,
        chosen_index,
        braked,
        weights,
        clearances_m,
        admissible,
        scores,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn border_counts_as_obstacle() {
        let grid = Grid::new(10, 10, 1.0, [0.0, 0.0]);
        assert!((naive_obstacle_distance_m(&grid, 2.0, 5.0) - 2.0).abs() < 1e-12);
        assert_eq!(naive_obstacle_distance_m(&grid, -1.0, 5.0), 0.0);
    }
}
