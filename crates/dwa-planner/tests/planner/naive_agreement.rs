//! The fast planner picks the same command as the naive reference.

use dwa_planner::naive::naive_plan;
use dwa_planner::World;
use dwa_planner::{
    DistanceField, FuzzyController, FuzzySystem, Grid, Normalization, Params, Pose, Twist,
};

use crate::common::{planner, random_free_pose, random_grid, random_twist, request, Rng};

fn check_state(
    params: &Params,
    grid: &Grid,
    field: &DistanceField,
    pose: Pose,
    now: Twist,
    goal: [f64; 2],
    start_goal: f64,
) {
    let fuzzy = FuzzyController::new(&FuzzySystem::paper()).expect("paper system");
    let mut fast = planner(params.clone());
    let d = fast.plan(&request(
        pose,
        now,
        goal,
        start_goal,
        World::new(grid, field),
    ));
    let n = naive_plan(grid, pose, now, goal, start_goal, params, &fuzzy);
    assert_eq!(d.twist, n.twist, "pose {pose:?} now {now:?} goal {goal:?}");
    assert_eq!(d.chosen_index, n.chosen_index);
    assert_eq!(d.braked, n.braked);
    // The fuzzy inputs come from two distance computations that agree to 1e-9, not bitwise.
    for (a, b) in [
        (d.weights.beta, n.weights.beta),
        (d.weights.gamma, n.weights.gamma),
        (d.weights.theta, n.weights.theta),
    ] {
        assert!((a - b).abs() < 1e-9, "{:?} vs {:?}", d.weights, n.weights);
    }
    assert_eq!(
        d.admissible_count,
        n.admissible.iter().filter(|&&a| a).count()
    );
    // Without capture: admissibility agrees candidate by candidate; an admissible
    // candidate's clearance is exact below the clearance that matters (and at least that
    // above it); an inadmissible one may stop early with an upper bound of its clearance,
    // and reports a collision only when it is certain.
    for (i, c) in fast.candidates().iter().enumerate() {
        let exact = n.clearances_m[i];
        assert_eq!(c.admissible, n.admissible[i], "candidate {i}");
        if c.colliding {
            assert!(
                exact <= 0.0,
                "candidate {i}: reported colliding, naive {exact}"
            );
        }
        if c.admissible {
            let need = dwa_planner::cost::clearance_that_matters_m(
                c.twist.v_mps,
                c.twist.omega_radps,
                params,
            );
            if exact < need {
                assert!(
                    (c.clearance_m - exact).abs() < 1e-9,
                    "candidate {i}: {} vs {exact}",
                    c.clearance_m
                );
            } else {
                assert!(
                    c.clearance_m >= need - 1e-9,
                    "candidate {i}: {} below {need}",
                    c.clearance_m
                );
            }
        } else {
            assert!(
                c.clearance_m >= exact - 1e-9,
                "candidate {i}: {} below the true {exact}",
                c.clearance_m
            );
        }
    }
    // With capture on (exact clearances) the decision is the same.
    fast.set_exact_clearance(true);
    let e = fast.plan(&request(
        pose,
        now,
        goal,
        start_goal,
        World::new(grid, field),
    ));
    assert_eq!(e.twist, d.twist);
    for (c, &naive_c) in fast.candidates().iter().zip(&n.clearances_m) {
        if !c.colliding {
            assert!((c.clearance_m - naive_c).abs() < 1e-9);
        }
    }
}

fn parameter_sets() -> Vec<Params> {
    vec![
        Params::paper_improved(),
        Params::paper_original(0.8, 0.3),
        Params::paper_original(1.7, 0.4),
        Params {
            normalization: Normalization::Bounds,
            ..Params::paper_original(1.2, 1.3)
        },
        Params {
            angular_admissibility: true,
            ..Params::paper_improved()
        },
    ]
}

#[test]
fn same_command_on_random_maps_and_states() {
    let mut rng = Rng::new(7);
    let mut checked = 0;
    for map_index in 0..12 {
        let grid = random_grid(&mut rng, 24, 0.5, 0.08 + 0.02 * map_index as f64);
        let field = DistanceField::new(&grid);
        for params in parameter_sets() {
            for _ in 0..3 {
                let Some(pose) = random_free_pose(&mut rng, &grid, &field, 0.2) else {
                    continue;
                };
                let goal = [rng.uniform(0.5, 11.5), rng.uniform(0.5, 11.5)];
                let start_goal = rng.uniform(1.0, 15.0);
                check_state(
                    &params,
                    &grid,
                    &field,
                    pose,
                    random_twist(&mut rng),
                    goal,
                    start_goal,
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "only {checked} states");
}

#[test]
fn same_command_along_runs_on_a_random_map() {
    let mut rng = Rng::new(11);
    let grid = random_grid(&mut rng, 24, 0.5, 0.1);
    let field = DistanceField::new(&grid);
    let start = random_free_pose(&mut rng, &grid, &field, 0.2).expect("a free start");
    for params in [Params::paper_improved(), Params::paper_original(0.5, 0.3)] {
        let mut run = dwa_planner::Run::from_parts(
            grid.clone(),
            start,
            [11.0, 10.0],
            params.clone(),
            FuzzySystem::paper(),
        )
        .expect("valid");
        let start_goal = start.distance_to_point([11.0, 10.0]);
        let mut cycle = 0;
        while run.outcome().is_none() && cycle < 400 {
            if cycle % 7 == 0 {
                check_state(
                    &params,
                    &grid,
                    &field,
                    run.pose(),
                    run.twist(),
                    [11.0, 10.0],
                    start_goal,
                );
            }
            run.step();
            cycle += 1;
        }
    }
}

#[test]
fn same_command_along_runs_on_map1() {
    let map = dwa_planner::builtin_map1();
    let field = DistanceField::new(&map.grid);
    let start_goal = map.start.distance_to_point(map.goal);
    for params in [
        Params::paper_improved(),
        Params::paper_original(0.8, 0.3),
        Params::paper_original(1.7, 0.4),
    ] {
        let mut run =
            dwa_planner::Run::new(&map, params.clone(), FuzzySystem::paper()).expect("valid");
        let mut cycle = 0;
        while run.outcome().is_none() && cycle < 600 {
            if cycle % 9 == 0 {
                check_state(
                    &params,
                    &map.grid,
                    &field,
                    run.pose(),
                    run.twist(),
                    map.goal,
                    start_goal,
                );
            }
            run.step();
            cycle += 1;
        }
    }
}

#[test]
fn same_command_with_the_dense_window_on_map1() {
    let map = dwa_planner::builtin_map1();
    let field = DistanceField::new(&map.grid);
    let start_goal = map.start.distance_to_point(map.goal);
    let params = Params {
        v_resolution_mps: 0.001,
        omega_resolution_radps: 0.1f64.to_radians(),
        ..Params::paper_improved()
    };
    let mut run = dwa_planner::Run::new(&map, params.clone(), FuzzySystem::paper()).expect("valid");
    for cycle in 0..240 {
        if cycle % 80 == 40 {
            check_state(
                &params,
                &map.grid,
                &field,
                run.pose(),
                run.twist(),
                map.goal,
                start_goal,
            );
        }
        if run.step().is_some() {
            break;
        }
    }
}

#[test]
fn same_command_on_what_a_limited_sensor_has_seen() {
    let map = dwa_planner::builtin_map1();
    let start_goal = map.start.distance_to_point(map.goal);
    let params = Params {
        sensor_range_m: Some(1.5),
        ..Params::paper_improved()
    };
    let mut run = dwa_planner::Run::new(&map, params.clone(), FuzzySystem::paper()).expect("valid");
    let mut cycle = 0;
    while run.outcome().is_none() && cycle < 400 {
        run.step();
        cycle += 1;
        if cycle % 25 == 0 {
            // The incrementally updated field must answer for the known grid exactly as
            // the naive scan of that grid does.
            let known = run.known_grid().clone();
            let field = run.field().clone();
            check_state(
                &params,
                &known,
                &field,
                run.pose(),
                run.twist(),
                map.goal,
                start_goal,
            );
        }
    }
}
