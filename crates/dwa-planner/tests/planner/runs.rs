//! Runs: outcomes, metrics, trace, sensor model and live editing.

use dwa_planner::{CellRect, FuzzySystem, Grid, Outcome, Params, Pose, Run};

fn run_on(grid: Grid, start: Pose, goal: [f64; 2], params: Params) -> Run {
    Run::from_parts(grid, start, goal, params, FuzzySystem::paper()).expect("valid test run")
}

#[test]
fn empty_map_is_reached_by_both_planners() {
    for params in [
        Params::paper_improved(),
        Params::paper_original(0.8, 0.3),
        Params::paper_original(1.2, 1.3),
    ] {
        let mut run = run_on(
            Grid::new(24, 24, 0.5, [0.0, 0.0]),
            Pose::new(1.0, 1.0, 18f64.to_radians()),
            [11.0, 10.0],
            params,
        );
        let m = run.run_to_end();
        assert_eq!(m.outcome, Some(Outcome::Reached), "{m:?}");
        assert!(run.pose().distance_to_point([11.0, 10.0]) <= 0.25);
        assert_eq!(run.trail().len(), m.steps + 1);
        assert_eq!(run.trace().len(), m.steps);
        let straight = Pose::new(1.0, 1.0, 0.0).distance_to_point([11.0, 10.0]);
        assert!(
            m.path_length_m >= straight - 0.25 && m.path_length_m < 2.0 * straight,
            "{m:?}"
        );
        assert!((m.time_s - m.steps as f64 * 0.1).abs() < 1e-9);
        assert!((m.mean_speed_mps - m.path_length_m / m.time_s).abs() < 1e-12);
        assert!(m.min_clearance_m > 0.0 && m.min_clearance_m <= 1.0 - 0.2 + 1e-9);
        assert!(m.total_turn_rad > 0.0 && m.mean_abs_dv > 0.0);
        // Once ended, step is a no-op returning the outcome.
        assert_eq!(run.step(), Some(Outcome::Reached));
        assert_eq!(run.trace().len(), m.steps);
    }
}

#[test]
fn metrics_match_the_trace() {
    let mut run = run_on(
        Grid::new(24, 24, 0.5, [0.0, 0.0]),
        Pose::new(1.0, 1.0, 0.3),
        [11.0, 10.0],
        Params::paper_improved(),
    );
    let m = run.run_to_end();
    let mut prev_v = 0.0;
    let (mut sum_dv, mut turn, mut flips, mut last) = (0.0, 0.0, 0, 0.0f64);
    for r in run.trace() {
        let dv: f64 = r.twist.v_mps - prev_v;
        sum_dv += dv.abs();
        turn += r.twist.omega_radps.abs() * 0.1;
        if dv.abs() > 1e-9 {
            if last != 0.0 && dv.signum() != last {
                flips += 1;
            }
            last = dv.signum();
        }
        prev_v = r.twist.v_mps;
    }
    assert!((m.mean_abs_dv - sum_dv / m.steps as f64).abs() < 1e-12);
    assert!((m.total_turn_rad - turn).abs() < 1e-9);
    assert!((m.accel_sign_changes_per_100 - 100.0 * flips as f64 / m.steps as f64).abs() < 1e-9);
    let length: f64 = run
        .trail()
        .windows(2)
        .map(|w| w[0].distance_to(&w[1]))
        .sum();
    assert!((m.path_length_m - length).abs() < 1e-9);
    let serialized = ron::to_string(&m).expect("metrics serialise");
    for key in [
        "outcome",
        "steps",
        "time_s",
        "path_length_m",
        "min_clearance_m",
        "mean_speed_mps",
        "mean_abs_dv",
        "accel_sign_changes_per_100",
        "total_turn_rad",
    ] {
        assert!(serialized.contains(key), "{key} missing in {serialized}");
    }
    assert!(serialized.contains("reached") || serialized.contains("Reached"));
}

#[test]
fn goal_inside_a_wall_ends_cleanly_without_reaching() {
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for iy in 16..24 {
        for ix in 16..24 {
            grid.set(ix, iy, true);
        }
    }
    let params = Params {
        max_steps: 1500,
        ..Params::paper_improved()
    };
    let mut run = run_on(grid, Pose::new(1.0, 1.0, 0.3), [10.0, 10.0], params);
    let m = run.run_to_end();
    assert!(
        matches!(m.outcome, Some(Outcome::Stuck) | Some(Outcome::Timeout)),
        "{m:?}"
    );
    assert!(
        m.min_clearance_m > 0.0,
        "the planner never drives into a known wall"
    );
}

#[test]
fn start_inside_an_obstacle_collides_at_once() {
    let mut grid = Grid::new(10, 10, 0.5, [0.0, 0.0]);
    grid.set(2, 2, true);
    let mut run = run_on(
        grid,
        Pose::new(1.25, 1.25, 0.0),
        [4.0, 4.0],
        Params::paper_improved(),
    );
    assert_eq!(run.step(), Some(Outcome::Collided));
    assert_eq!(run.metrics().steps, 0);
}

#[test]
fn start_at_the_goal_is_reached_at_once() {
    let mut run = run_on(
        Grid::new(10, 10, 0.5, [0.0, 0.0]),
        Pose::new(2.0, 2.0, 0.0),
        [2.1, 2.0],
        Params::paper_improved(),
    );
    assert_eq!(run.step(), Some(Outcome::Reached));
}

#[test]
fn boxed_in_robot_gets_stuck() {
    let mut grid = Grid::new(5, 5, 0.5, [0.0, 0.0]);
    for iy in 0..5 {
        for ix in 0..5 {
            grid.set(ix, iy, !(ix == 2 && iy == 2));
        }
    }
    let mut run = run_on(
        grid,
        Pose::new(1.25, 1.25, 0.0),
        [2.2, 2.2],
        Params::paper_improved(),
    );
    let m = run.run_to_end();
    assert_eq!(m.outcome, Some(Outcome::Stuck), "{m:?}");
    assert!(m.steps >= 100);
    assert!(m.min_clearance_m > 0.0);
}

#[test]
fn timeout_after_max_steps() {
    let params = Params {
        max_steps: 20,
        ..Params::paper_improved()
    };
    let mut run = run_on(
        Grid::new(24, 24, 0.5, [0.0, 0.0]),
        Pose::new(1.0, 1.0, 0.3),
        [11.0, 10.0],
        params,
    );
    let m = run.run_to_end();
    assert_eq!(m.outcome, Some(Outcome::Timeout));
    assert_eq!(m.steps, 20);
}

#[test]
fn invalid_params_are_refused_by_name() {
    let params = Params {
        dt_s: -0.1,
        ..Params::paper_improved()
    };
    let err = Run::from_parts(
        Grid::new(4, 4, 0.5, [0.0, 0.0]),
        Pose::new(1.0, 1.0, 0.0),
        [1.5, 1.5],
        params,
        FuzzySystem::paper(),
    )
    .expect_err("dt < 0");
    assert_eq!(err.parameter, "dt_s");
}

#[test]
fn capture_records_every_candidate_and_changes_nothing() {
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for iy in 6..14 {
        grid.set(10, iy, true);
    }
    let start = Pose::new(1.0, 1.0, 0.3);
    let mut plain = run_on(grid.clone(), start, [11.0, 10.0], Params::paper_improved());
    let mut captured = run_on(grid, start, [11.0, 10.0], Params::paper_improved());
    captured.set_capture_candidates(true);
    for _ in 0..60 {
        plain.step();
        captured.step();
    }
    assert_eq!(plain.trail(), captured.trail());
    for r in plain.trace() {
        assert!(r.candidates.is_none());
    }
    for r in captured.trace() {
        let c = r.candidates.as_ref().expect("captured");
        assert_eq!(c.len(), r.candidate_count);
        assert_eq!(
            c.iter().filter(|c| c.admissible).count(),
            r.admissible_count
        );
        if let Some(i) = r.chosen_index {
            assert_eq!(c[i].twist, r.twist);
        }
    }
}

#[test]
fn painted_wall_is_seen_next_cycle_and_unseen_wall_collides() {
    let start = Pose::new(1.0, 1.5, 0.0);
    let mut run = run_on(
        Grid::new(40, 12, 0.25, [0.0, 0.0]),
        start,
        [9.0, 1.5],
        Params::paper_improved(),
    );
    for _ in 0..40 {
        run.step();
    }
    let before = run.field().distance_m(run.pose().x, run.pose().y);
    // A wall across the corridor a little ahead of the robot.
    let (ix, _) = run
        .world_grid()
        .cell_at(run.pose().x + 0.6, 1.5)
        .expect("inside");
    run.set_cells(
        CellRect {
            min_ix: ix,
            min_iy: 0,
            max_ix: ix + 1,
            max_iy: 12,
        },
        true,
    );
    assert!(
        run.known_grid().is_obstacle(ix, 5),
        "without a sensor the planner knows at once"
    );
    let after = run.field().distance_m(run.pose().x, run.pose().y);
    assert!(after < before, "the field is updated");
    run.run_to_end();
    assert_ne!(
        run.outcome(),
        Some(Outcome::Reached),
        "the wall closes the corridor"
    );
    // Erasing it again.
    run.set_cells(
        CellRect {
            min_ix: ix,
            min_iy: 0,
            max_ix: ix + 1,
            max_iy: 12,
        },
        false,
    );
    assert!(!run.known_grid().is_obstacle(ix, 5));
    // With a short sensor range, a wall dropped right in front of a fast robot is a collision
    // it could not avoid (it had no chance to see it); the planner never knew more than it saw.
    let params = Params {
        sensor_range_m: Some(0.6),
        ..Params::paper_original(0.8, 0.3)
    };
    let mut blind = run_on(
        Grid::new(40, 12, 0.25, [0.0, 0.0]),
        start,
        [9.0, 1.5],
        params,
    );
    while blind.twist().v_mps < 0.5 && blind.outcome().is_none() {
        blind.step();
    }
    let (ix, _) = blind
        .world_grid()
        .cell_at(blind.pose().x + 0.35, 1.5)
        .expect("inside");
    blind.set_cells(
        CellRect {
            min_ix: ix,
            min_iy: 0,
            max_ix: ix + 1,
            max_iy: 12,
        },
        true,
    );
    let m = blind.run_to_end();
    assert_eq!(m.outcome, Some(Outcome::Collided), "{m:?}");
    assert!(m.min_clearance_m <= 0.0);
}

#[test]
fn sensor_reveals_only_cells_within_range() {
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    grid.set(20, 20, true);
    grid.set(2, 4, true);
    let params = Params {
        sensor_range_m: Some(1.5),
        max_steps: 5,
        ..Params::paper_improved()
    };
    let mut run = run_on(grid, Pose::new(1.0, 1.0, 0.0), [11.0, 10.0], params);
    run.step();
    assert!(run.known_grid().is_obstacle(2, 4) == (distance_to_cell(run.pose(), 2, 4) <= 1.5));
    assert!(
        !run.known_grid().is_obstacle(20, 20),
        "far cells are unknown"
    );
    assert!(run.world_grid().is_obstacle(20, 20));
    assert!(run.known_grid().obstacle_count() <= run.world_grid().obstacle_count());
}

fn distance_to_cell(p: Pose, ix: usize, iy: usize) -> f64 {
    dwa_planner::naive::distance_point_square(p.x, p.y, ix as f64 * 0.5, iy as f64 * 0.5, 0.5)
}

#[test]
fn captured_candidates_are_kept_for_the_recent_cycles_only() {
    let mut run = run_on(
        Grid::new(24, 24, 0.5, [0.0, 0.0]),
        Pose::new(1.0, 1.0, 0.3),
        [11.0, 10.0],
        Params::paper_improved(),
    );
    run.set_capture_candidates(true);
    run.set_capture_history(5);
    for _ in 0..12 {
        run.step();
    }
    let kept: Vec<bool> = run.trace().iter().map(|r| r.candidates.is_some()).collect();
    assert_eq!(kept.iter().filter(|&&k| k).count(), 5);
    assert!(
        kept[7..].iter().all(|&k| k),
        "the most recent ones: {kept:?}"
    );
}

#[test]
fn map1_runs_end_and_the_sensor_model_never_knows_more_than_the_world() {
    let map = dwa_planner::builtin_map1();
    let params = Params {
        sensor_range_m: Some(2.0),
        ..Params::paper_improved()
    };
    let mut run = Run::new(&map, params, FuzzySystem::paper()).expect("valid");
    let m = run.run_to_end();
    assert!(m.outcome.is_some());
    let (world, known) = (run.world_grid(), run.known_grid());
    for iy in 0..world.height() {
        for ix in 0..world.width() {
            assert!(!known.is_obstacle(ix, iy) || world.is_obstacle(ix, iy));
        }
    }
    assert!(
        known.obstacle_count() > 0,
        "it saw something on a dense map"
    );
    // The known field is the field of the known grid.
    let fresh = dwa_planner::DistanceField::new(known);
    for p in run.trail().iter().step_by(17) {
        assert!((fresh.distance_m(p.x, p.y) - run.field().distance_m(p.x, p.y)).abs() < 1e-9);
    }
}
