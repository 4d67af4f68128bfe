//! The paper's table (Tables 5–6 layout).

use dwa_planner::experiment::try_experiment_on;
use dwa_planner::{FuzzySystem, Grid, Params, Pose, PAPER_PAIRS};

#[test]
fn experiment_has_five_original_rows_and_the_improved_one() {
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for (ix, iy) in [(6, 6), (7, 6), (12, 12), (12, 13), (16, 8)] {
        grid.set(ix, iy, true);
    }
    let rows = try_experiment_on(
        &grid,
        Pose::new(1.0, 1.0, 18f64.to_radians()),
        [11.0, 10.0],
        &Params::paper_improved(),
        &FuzzySystem::paper(),
    )
    .expect("valid");
    assert_eq!(rows.len(), 6);
    for (row, (beta, gamma)) in rows.iter().zip(PAPER_PAIRS) {
        assert_eq!(row.planner, "original");
        assert_eq!((row.beta, row.gamma), (Some(beta), Some(gamma)));
    }
    assert_eq!(rows[5].planner, "improved");
    assert_eq!((rows[5].beta, rows[5].gamma), (None, None));
    for row in &rows {
        let m = row.metrics;
        assert!(m.outcome.is_some());
        for v in [
            m.time_s,
            m.path_length_m,
            m.min_clearance_m,
            m.mean_speed_mps,
            m.mean_abs_dv,
            m.accel_sign_changes_per_100,
            m.total_turn_rad,
        ] {
            assert!(v.is_finite(), "{row:?}");
        }
    }
}

#[test]
fn experiment_on_map1_gives_six_rows_with_finite_metrics() {
    let map = dwa_planner::builtin_map1();
    let rows = dwa_planner::try_experiment(&map, &Params::paper_improved(), &FuzzySystem::paper())
        .expect("paper parameters");
    assert_eq!(rows.len(), 6);
    assert_eq!(rows.iter().filter(|r| r.planner == "original").count(), 5);
    for row in &rows {
        let m = row.metrics;
        assert!(m.outcome.is_some(), "{row:?}");
        assert!(m.steps > 0);
        for v in [
            m.time_s,
            m.path_length_m,
            m.min_clearance_m,
            m.mean_speed_mps,
            m.mean_abs_dv,
            m.accel_sign_changes_per_100,
            m.total_turn_rad,
        ] {
            assert!(v.is_finite(), "{row:?}");
        }
        // The planner knows the whole map, so it never collides.
        assert_ne!(m.outcome, Some(dwa_planner::Outcome::Collided), "{row:?}");
    }
}

#[test]
fn invalid_base_parameters_give_the_first_rows_error() {
    let map = dwa_planner::builtin_map1();
    let base = Params {
        dt_s: 0.0,
        ..Params::paper_improved()
    };
    let err = dwa_planner::try_experiment(&map, &base, &FuzzySystem::paper()).expect_err("dt = 0");
    assert_eq!(err.parameter, "dt_s");
}
