//! Shared helpers: small deterministic random maps and states.

use dwa_planner::random::fill_random;
pub use dwa_planner::random::SplitMix64 as Rng;
use dwa_planner::{DistanceField, FuzzySystem, Grid, PlanRequest, Planner, Pose, Twist, World};

/// A random grid of `n × n` cells with about `fill` of them occupied.
pub fn random_grid(rng: &mut Rng, n: usize, resolution_m: f64, fill: f64) -> Grid {
    let mut grid = Grid::new(n, n, resolution_m, [0.0, 0.0]);
    fill_random(&mut grid, rng, fill);
    grid
}

/// A random pose whose clearance (for `radius`) is positive, or `None` after many tries.
pub fn random_free_pose(
    rng: &mut Rng,
    grid: &Grid,
    field: &DistanceField,
    radius: f64,
) -> Option<Pose> {
    let [x1, y1] = grid.max_corner_m();
    for _ in 0..1000 {
        let pose = Pose::new(
            rng.uniform(0.0, x1),
            rng.uniform(0.0, y1),
            rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
        );
        if field.distance_m(pose.x, pose.y) - radius > 0.0 {
            return Some(pose);
        }
    }
    None
}

/// A random velocity within the paper's limits.
pub fn random_twist(rng: &mut Rng) -> Twist {
    Twist::new(rng.uniform(0.0, 1.0), rng.uniform(-0.78, 0.78))
}

/// A planner with the paper's fuzzy system.
pub fn planner(params: dwa_planner::Params) -> Planner {
    Planner::new(params, &FuzzySystem::paper()).expect("valid test parameters")
}

/// A plan request.
pub fn request<'a>(
    pose: Pose,
    twist: Twist,
    goal: [f64; 2],
    start_goal_m: f64,
    world: World<'a>,
) -> PlanRequest<'a> {
    PlanRequest {
        pose,
        twist,
        goal,
        start_goal_m,
        world,
    }
}
