//! Runs among movers: predict avoids a crossing mover that static mode hits, the sensor
//! model hides a mover until it is seen, touching a mover ends the run, runs stay
//! deterministic, and the paper's runs are unchanged by an empty mover list.

use dwa_planner::{
    FuzzySystem, Grid, Mover, MoverPlanning, MoverShape, Outcome, Params, PathMode, Pose, Run,
};

/// The open 12 x 12 m map (only the border), start (1, 6) facing the goal (11, 6).
fn open_run(params: Params, movers: Vec<Mover>) -> Run {
    let grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    let mut run = Run::from_parts(
        grid,
        Pose::new(1.0, 6.0, 0.0),
        [11.0, 6.0],
        params,
        FuzzySystem::paper(),
    )
    .expect("valid run");
    run.set_movers(movers).expect("valid movers");
    run
}

/// A person (a disc of 0.3 m) walking north across the straight path at x = 5 m, timed to
/// arrive on the path about when the robot does.
fn crossing_mover() -> Mover {
    Mover {
        shape: MoverShape::Disc { radius_m: 0.3 },
        path: vec![[CROSS_X_M, 0.5], [CROSS_X_M, 30.0]],
        speed_mps: CROSS_SPEED_MPS,
        mode: PathMode::PingPong,
        phase_s: CROSS_PHASE_S,
    }
}

const CROSS_X_M: f64 = 5.0;
const CROSS_SPEED_MPS: f64 = 0.5;
const CROSS_PHASE_S: f64 = 3.0;

fn with(planning: MoverPlanning) -> Params {
    Params {
        movers: planning,
        max_steps: 600,
        ..Params::paper_improved()
    }
}

#[test]
fn predict_avoids_a_crossing_mover_that_static_mode_hits() {
    let static_metrics = open_run(with(MoverPlanning::Static), vec![crossing_mover()]).run_to_end();
    assert_eq!(
        static_metrics.outcome,
        Some(Outcome::Collided),
        "static: {static_metrics:?}"
    );
    assert!(static_metrics
        .min_mover_clearance_m
        .is_some_and(|c| c <= 0.0));
    let predict_metrics =
        open_run(with(MoverPlanning::Predict), vec![crossing_mover()]).run_to_end();
    assert_eq!(
        predict_metrics.outcome,
        Some(Outcome::Reached),
        "predict: {predict_metrics:?}"
    );
    assert!(predict_metrics
        .min_mover_clearance_m
        .is_some_and(|c| c > 0.0));
}

#[test]
fn a_mover_beyond_the_sensor_range_is_unknown_until_seen() {
    // A standing person on the path 5 m ahead; the sensor reaches 2 m.
    let standing = Mover {
        shape: MoverShape::Disc { radius_m: 0.3 },
        path: vec![[6.0, 6.0]],
        speed_mps: 0.0,
        mode: PathMode::Loop,
        phase_s: 0.0,
    };
    let params = Params {
        sensor_range_m: Some(2.0),
        ..with(MoverPlanning::Predict)
    };
    let mut seeing = open_run(params.clone(), vec![standing]);
    let mut blind = open_run(params, Vec::new());
    let mut first_seen = None;
    for cycle in 0..200 {
        let (a, b) = (seeing.step(), blind.step());
        let record = &seeing.trace()[cycle];
        let within = record.movers[0].x - record.pose.x - 0.3 <= 2.0 + 1e-9;
        assert_eq!(record.mover_view.is_empty(), !within, "cycle {cycle}");
        if within {
            first_seen.get_or_insert(cycle);
            break;
        }
        // Unseen, the mover changes nothing: the same command as on a map without it.
        assert_eq!(record.twist, blind.trace()[cycle].twist, "cycle {cycle}");
        assert!(a.is_none() && b.is_none());
    }
    let first_seen = first_seen.expect("the robot comes within range");
    assert!(
        first_seen > 5,
        "seen at cycle {first_seen}, not from the start"
    );
    let record = &seeing.trace()[first_seen];
    assert_eq!(record.mover_view[0].index, 0);
    assert_eq!(record.mover_view[0].velocity_mps, [0.0, 0.0]);
}

#[test]
fn a_predicted_mover_has_the_velocity_of_its_last_two_observations() {
    let mut run = open_run(with(MoverPlanning::Predict), vec![crossing_mover()]);
    run.step();
    assert_eq!(run.trace()[0].mover_view[0].velocity_mps, [0.0, 0.0]);
    run.step();
    let v = run.trace()[1].mover_view[0].velocity_mps;
    assert!(
        v[0].abs() < 1e-12 && (v[1] - CROSS_SPEED_MPS).abs() < 1e-9,
        "{v:?}"
    );
    let mut stat = open_run(with(MoverPlanning::Static), vec![crossing_mover()]);
    stat.step();
    stat.step();
    assert_eq!(stat.trace()[1].mover_view[0].velocity_mps, [0.0, 0.0]);
}

#[test]
fn a_mover_that_runs_into_a_standing_robot_ends_the_run_collided() {
    // The robot can hardly move (a_v of 1e-6 m/s²); the mover walks into it.
    let params = Params {
        accel_v_mps2: 1e-6,
        max_steps: 200,
        ..with(MoverPlanning::Predict)
    };
    let mover = Mover {
        shape: MoverShape::Rect {
            length_m: 0.8,
            width_m: 0.4,
        },
        path: vec![[4.0, 6.0], [1.0, 6.0]],
        speed_mps: 1.0,
        mode: PathMode::PingPong,
        phase_s: 0.0,
    };
    let mut run = open_run(params, vec![mover]);
    let metrics = run.run_to_end();
    assert_eq!(metrics.outcome, Some(Outcome::Collided));
    // Rect front at 4 − 0.4 − t, robot edge at 1.2: contact at t = 2.4 s, cycle 24.
    assert_eq!(metrics.steps, 24);
}

#[test]
fn runs_among_movers_are_deterministic() {
    for planning in [MoverPlanning::Static, MoverPlanning::Predict] {
        let mut a = open_run(with(planning), vec![crossing_mover()]);
        let mut b = open_run(with(planning), vec![crossing_mover()]);
        assert_eq!(a.run_to_end(), b.run_to_end());
        assert_eq!(a.trace(), b.trace());
    }
}

#[test]
fn a_map_without_movers_runs_exactly_as_before() {
    let map = dwa_planner::builtin_map1();
    assert!(map.movers.is_empty());
    let mut with_empty =
        Run::new(&map, Params::paper_improved(), FuzzySystem::paper()).expect("valid");
    let mut plain = Run::from_parts(
        map.grid.clone(),
        map.start,
        map.goal,
        Params::paper_improved(),
        FuzzySystem::paper(),
    )
    .expect("valid");
    let metrics = with_empty.run_to_end();
    assert_eq!(metrics, plain.run_to_end());
    assert_eq!(metrics.min_mover_clearance_m, None);
    assert!(with_empty.trace().iter().all(|r| r.movers.is_empty()));
}

#[test]
fn an_invalid_mover_is_refused_by_the_run() {
    let mut run = open_run(with(MoverPlanning::Predict), Vec::new());
    let bad = Mover {
        speed_mps: f64::NAN,
        ..crossing_mover()
    };
    let error = run
        .set_movers(vec![crossing_mover(), bad])
        .expect_err("NaN speed");
    assert_eq!(error.parameter, "movers");
    assert!(
        error.message.starts_with("mover 2: speed_mps"),
        "{}",
        error.message
    );
}

#[test]
fn every_candidates_clearance_is_the_minimum_over_its_poses_to_the_grid_and_the_movers() {
    use dwa_planner::bench::{movers_around, paper_state, rect_state};
    use dwa_planner::movers::RobotBody;
    use dwa_planner::robot::rollout;
    for (state, rectangles) in [
        (paper_state().expect("paper state"), false),
        (rect_state().expect("rectangle state"), true),
    ] {
        let movers = movers_around(state.pose, rectangles);
        let mut planner = state.planner().expect("planner");
        planner.set_exact_clearance(true);
        let plain = planner.plan(&state.request());
        let decision = planner.plan_with_movers(&state.request(), None, &movers);
        let candidates = planner.candidates();
        let shape = state.params.footprint.shape().expect("footprint");
        let body = RobotBody::new(shape.as_ref(), state.params.robot_radius_m);
        let dt = state.params.dt_s;
        let (mut below_static, mut colliding) = (0, 0);
        for candidate in &candidates {
            let poses = rollout(state.pose, candidate.twist, &state.params);
            let mut grid_min = f64::INFINITY;
            let mut mover_min = f64::INFINITY;
            for (k, pose) in poses.iter().enumerate() {
                let grid_c = match &shape {
                    None => state.field.distance_m(pose.x, pose.y) - state.params.robot_radius_m,
                    Some(s) => s.clearance_m(&state.grid, &state.field, *pose),
                };
                grid_min = grid_min.min(grid_c);
                for mover in &movers {
                    let c = body.clearance_m(
                        *pose,
                        &mover.shape,
                        mover.pose_after((k + 1) as f64 * dt),
                    );
                    mover_min = mover_min.min(c);
                }
            }
            let expected = grid_min.min(mover_min);
            if mover_min < grid_min {
                below_static += 1;
            }
            if expected <= 0.0 {
                colliding += 1;
                assert!(
                    candidate.colliding && !candidate.admissible && candidate.clearance_m <= 0.0,
                    "{candidate:?}"
                );
                continue;
            }
            assert!(
                (candidate.clearance_m - expected).abs() < 1e-9,
                "{:?}: {} vs {expected}",
                candidate.twist,
                candidate.clearance_m
            );
        }
        // The movers matter in this state: they lower clearances and rule candidates out,
        // leaving some admissible.
        assert!(
            below_static > 10 && decision.admissible_count > 0,
            "{below_static} nearer a mover, {colliding} colliding, {} admissible",
            decision.admissible_count
        );
        assert!(decision.admissible_count < plain.admissible_count);
        assert!(decision.clearance_m <= plain.clearance_m);
    }
}

#[test]
fn a_mover_that_passes_through_the_robot_between_two_cycles_ends_the_run_collided() {
    // A 0.1 m disc at 20 m/s jumps 2 m a cycle: at the executed poses it is never within
    // reach of the standing robot, but its motion crosses it.
    let params = Params {
        accel_v_mps2: 1e-6,
        max_steps: 100,
        ..with(MoverPlanning::Static)
    };
    let mover = Mover {
        shape: MoverShape::Disc { radius_m: 0.1 },
        path: vec![[1.0, 0.9], [1.0, 11.1]],
        speed_mps: 20.0,
        mode: PathMode::PingPong,
        phase_s: 0.0,
    };
    let mut run = open_run(params, vec![mover.clone()]);
    let metrics = run.run_to_end();
    assert_eq!(metrics.outcome, Some(Outcome::Collided), "{metrics:?}");
    assert_eq!(metrics.min_mover_clearance_m, Some(0.0));
    // Its positions at the cycles themselves never touch the robot (that is what the test
    // is about).
    for k in 0..=metrics.steps {
        let p = mover.pose_at(k as f64 * 0.1);
        let robot = run.trail()[k.min(run.trail().len() - 1)];
        assert!(
            (p.x - robot.x).hypot(p.y - robot.y) > 0.3,
            "cycle {k} touches at a sample"
        );
    }
}
