//! Cost terms, normalisation, ties and braking through the planner.

use dwa_planner::cost::{head_term, Weights};
use dwa_planner::robot::rollout;
use dwa_planner::World;
use dwa_planner::{Candidate, DistanceField, Grid, Normalization, Params, Pose, Twist};

use crate::common::{planner, request};

fn capture(
    params: &Params,
    grid: &Grid,
    pose: Pose,
    now: Twist,
    goal: [f64; 2],
) -> (dwa_planner::Decision, Vec<Candidate>) {
    let field = DistanceField::new(grid);
    let mut p = planner(params.clone());
    p.set_exact_clearance(true);
    let start_goal = 10.0;
    let d = p.plan(&request(
        pose,
        now,
        goal,
        start_goal,
        World::new(grid, &field),
    ));
    (d, p.candidates())
}

fn score_of(c: &Candidate, w: &Weights, sums: [f64; 4]) -> f64 {
    let n = |t: f64, s: f64| if s != 0.0 { t / s } else { 0.0 };
    w.alpha * n(c.head, sums[0])
        + w.beta * n(c.dist, sums[1])
        + w.gamma * n(c.vel, sums[2])
        + w.theta * n(c.goal, sums[3])
}

#[test]
fn raw_terms_follow_their_definitions() {
    let params = Params::paper_improved();
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for iy in 10..14 {
        grid.set(14, iy, true);
    }
    let pose = Pose::new(4.0, 6.0, 0.2);
    let now = Twist::new(0.4, 0.1);
    let goal = [11.0, 10.0];
    let (_, candidates) = capture(&params, &grid, pose, now, goal);
    let field = DistanceField::new(&grid);
    for c in &candidates {
        let poses = rollout(pose, c.twist, &params);
        let end = poses[29];
        let clearance = poses
            .iter()
            .map(|p| dwa_planner::naive::naive_obstacle_distance_m(&grid, p.x, p.y) - 0.2)
            .fold(f64::INFINITY, f64::min);
        assert!(
            (c.clearance_m - clearance).abs() < 1e-9,
            "exact clearance when captured"
        );
        assert!((c.dist - clearance.min(2.0)).abs() < 1e-9);
        // head from the definition: angle between heading and direction to the goal.
        let to_goal = (goal[1] - end.y).atan2(goal[0] - end.x);
        let mut diff = (to_goal - end.heading_rad) % std::f64::consts::TAU;
        if diff > std::f64::consts::PI {
            diff -= std::f64::consts::TAU;
        }
        if diff < -std::f64::consts::PI {
            diff += std::f64::consts::TAU;
        }
        assert!((c.head - (1.0 - diff.abs() / std::f64::consts::PI)).abs() < 1e-9);
        let d_g = (goal[0] - end.x).hypot(goal[1] - end.y);
        assert!((c.goal - (1.0 - d_g / 10.0)).abs() < 1e-9);
        let vel_prime = (c.twist.v_mps - 0.5 * (c.twist.v_mps - 0.4).abs()) / 1.0;
        assert!((c.vel - vel_prime).abs() < 1e-12);
        let _ = field.distance_m(end.x, end.y);
    }
    // With the original planner, vel is v / v_max.
    let (_, original) = capture(&Params::paper_original(0.8, 0.3), &grid, pose, now, goal);
    for c in &original {
        assert!((c.vel - c.twist.v_mps).abs() < 1e-15);
    }
}

#[test]
fn sum_normalisation_divides_by_the_sum_over_admissible_candidates() {
    let params = Params::paper_improved();
    let grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    // Heading for the east wall, turning: some candidates are too fast to stop (Va).
    let mut found = None;
    for k in 0..40 {
        let x = 8.0 + 0.1 * k as f64;
        let (d, candidates) = capture(
            &params,
            &grid,
            Pose::new(x, 3.0, 0.0),
            Twist::new(0.5, 0.6),
            [11.0, 10.0],
        );
        let count = candidates.iter().filter(|c| c.admissible).count();
        if count > 10 && count < candidates.len() {
            found = Some((d, candidates));
            break;
        }
    }
    let (d, candidates) = found.expect("a pose where Va excludes some candidates");
    let admissible: Vec<&Candidate> = candidates.iter().filter(|c| c.admissible).collect();
    let mut sums = [0.0; 4];
    for c in &admissible {
        sums[0] += c.head.abs();
        sums[1] += c.dist.abs();
        sums[2] += c.vel.abs();
        sums[3] += c.goal.abs();
    }
    for c in &candidates {
        if c.admissible {
            assert!((c.score - score_of(c, &d.weights, sums)).abs() < 1e-12);
        } else {
            assert_eq!(c.score, f64::NEG_INFINITY);
        }
    }
    // The weights are the fuzzy ones, α fixed.
    assert_eq!(d.weights.alpha, 0.5);
    assert!(d.weights.theta > 0.0);
}

#[test]
fn bounds_normalisation_uses_raw_terms_and_dist_over_cap() {
    let params = Params {
        normalization: Normalization::Bounds,
        ..Params::paper_original(1.2, 1.3)
    };
    let grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    let (d, candidates) = capture(
        &params,
        &grid,
        Pose::new(3.0, 3.0, 0.3),
        Twist::new(0.3, 0.0),
        [11.0, 10.0],
    );
    assert_eq!(
        d.weights,
        Weights {
            alpha: 0.5,
            beta: 1.2,
            gamma: 1.3,
            theta: 0.0
        }
    );
    for c in candidates.iter().filter(|c| c.admissible) {
        let expected = 0.5 * c.head + 1.2 * c.dist / 2.0 + 1.3 * c.vel;
        assert!((c.score - expected).abs() < 1e-12);
    }
}

#[test]
fn chosen_candidate_is_the_first_maximum_in_lattice_order() {
    // The goal straight behind the robot in the middle of an empty map: turning left and
    // right tie exactly (dist is capped for every candidate, the map is mirror-symmetric).
    let params = Params {
        dist_cap_m: 0.01,
        ..Params::paper_original(1.0, 1.0)
    };
    let grid = Grid::new(40, 40, 0.5, [0.0, 0.0]);
    let pose = Pose::new(10.0, 10.0, 0.0);
    let (d, candidates) = capture(&params, &grid, pose, Twist::new(0.3, 0.0), [2.0, 10.0]);
    let chosen = d.chosen_index.expect("something is admissible");
    let best = candidates[chosen].score;
    assert!(
        candidates[..chosen].iter().all(|c| c.score < best),
        "no earlier candidate ties or wins"
    );
    assert!(candidates[chosen..].iter().all(|c| c.score <= best));
    let tied: Vec<&Candidate> = candidates.iter().filter(|c| c.score == best).collect();
    assert!(tied.len() >= 2, "the mirror candidate ties exactly");
    assert!(
        d.twist.omega_radps < 0.0,
        "ω ascending: the negative turn comes first"
    );
    assert_eq!(tied[0].twist, d.twist);
    // Lattice order: v ascending, then ω ascending.
    for pair in candidates.windows(2) {
        let (a, b) = (pair[0].twist, pair[1].twist);
        assert!(a.v_mps < b.v_mps || (a.v_mps == b.v_mps && a.omega_radps < b.omega_radps));
    }
    let _ = head_term(1.0, 0.0, 1.0, 0.0);
}

#[test]
fn boxed_in_robot_brakes() {
    // One free cell, everything else obstacle: every candidate of the moving robot collides.
    let mut grid = Grid::new(5, 5, 0.5, [0.0, 0.0]);
    for iy in 0..5 {
        for ix in 0..5 {
            grid.set(ix, iy, !(ix == 2 && iy == 2));
        }
    }
    let params = Params::paper_improved();
    let (d, candidates) = capture(
        &params,
        &grid,
        Pose::new(1.25, 1.25, 0.0),
        Twist::new(0.5, 0.1),
        [2.0, 2.0],
    );
    assert!(d.braked);
    assert_eq!(d.chosen_index, None);
    assert_eq!(d.admissible_count, 0);
    assert!(candidates.iter().all(|c| c.colliding && !c.admissible));
    assert!(
        (d.twist.v_mps - 0.48).abs() < 1e-12,
        "brake as hard as Vd allows"
    );
    assert!((d.twist.omega_radps - (0.1 - 45f64.to_radians() * 0.1)).abs() < 1e-12);
}

#[test]
fn va_excludes_candidates_too_fast_to_stop() {
    // A wall 0.8 m ahead: at 0.5 m/s only clearances of at least v²/(2 a_v) = 0.625 m pass.
    let mut grid = Grid::new(40, 40, 0.25, [0.0, 0.0]);
    for iy in 0..40 {
        grid.set(24, iy, true);
    }
    let params = Params::paper_improved();
    let (_, candidates) = capture(
        &params,
        &grid,
        Pose::new(3.6, 5.0, 0.0),
        Twist::new(0.5, 0.0),
        [9.0, 5.0],
    );
    for c in &candidates {
        let va = c.clearance_m > 0.0 && c.twist.v_mps <= (2.0 * c.clearance_m * 0.2).sqrt();
        assert_eq!(c.admissible, va && !c.colliding, "{c:?}");
    }
    assert!(candidates.iter().any(|c| !c.admissible) && candidates.iter().any(|c| c.admissible));
}
