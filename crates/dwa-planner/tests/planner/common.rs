//! Shared helpers: small deterministic random maps and states.

use dwa_planner::{DistanceField, FuzzySystem, Grid, PlanRequest, Planner, Pose, Twist};

/// A tiny deterministic generator (SplitMix64), so tests need no external state.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random grid of `n × n` cells with about `fill` of them occupied.
pub fn random_grid(rng: &mut Rng, n: usize, resolution_m: f64, fill: f64) -> Grid {
    let mut grid = Grid::new(n, n, resolution_m, [0.0, 0.0]);
    for iy in 0..n {
        for ix in 0..n {
            if rng.uniform(0.0, 1.0) < fill {
                grid.set(ix, iy, true);
            }
        }
    }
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
    field: &'a DistanceField,
) -> PlanRequest<'a> {
    PlanRequest {
        pose,
        twist,
        goal,
        start_goal_m,
        field,
    }
}
