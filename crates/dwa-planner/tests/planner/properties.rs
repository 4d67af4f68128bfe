//! Properties over random inputs (proptest): window membership, safety, determinism, no NaN.

use dwa_planner::World;
use dwa_planner::{DistanceField, FuzzySystem, Normalization, Params, Pose, Run, Twist, Window};
use proptest::prelude::*;

use crate::common::{planner, random_grid, request, Rng};

fn arb_params() -> impl Strategy<Value = Params> {
    (
        (
            0.1f64..2.0,
            0.05f64..1.0,
            0.0f64..0.6,
            0.0f64..2.0,
            0.0f64..2.0,
            0.0f64..2.0,
        ),
        (0.0f64..0.99, 0.0f64..0.5, 0.1f64..3.0),
        (
            any::<bool>(),
            any::<bool>(),
            any::<bool>(),
            any::<bool>(),
            any::<bool>(),
        ),
        (0.005f64..0.05, 0.2f64..2.0, 1.0f64..3.0),
    )
        .prop_map(|(a, b, c, d)| {
            let (v_max, accel_v, radius, beta, gamma, theta) = a;
            let (l, alpha, dist_cap) = b;
            let (smooth, goal, fuzzy, bounds, angular) = c;
            let (v_res, w_res_deg, predict) = d;
            Params {
                v_max_mps: v_max,
                accel_v_mps2: accel_v,
                robot_radius_m: radius,
                beta,
                gamma,
                theta,
                l_penalty: l,
                alpha,
                dist_cap_m: dist_cap,
                v_resolution_mps: v_res,
                omega_resolution_radps: w_res_deg.to_radians(),
                predict_time_s: predict,
                normalization: if bounds {
                    Normalization::Bounds
                } else {
                    Normalization::Sum
                },
                angular_admissibility: angular,
                improvements: dwa_planner::Improvements {
                    smooth_velocity: smooth,
                    goal_term: goal,
                    fuzzy_weights: fuzzy,
                },
                ..Params::paper_improved()
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn chosen_command_is_in_the_window_and_never_colliding(
        params in arb_params(),
        seed in 0u64..1000,
        x in -1.0f64..13.0, y in -1.0f64..13.0, heading in -10.0f64..10.0,
        v in -0.5f64..2.5, w in -2.0f64..2.0,
        gx in -5.0f64..20.0, gy in -5.0f64..20.0, start_goal in 0.0f64..20.0,
    ) {
        prop_assert!(params.validate().is_ok());
        let mut rng = Rng::new(seed);
        let grid = random_grid(&mut rng, 24, 0.5, 0.15);
        let field = DistanceField::new(&grid);
        let mut p = planner(params.clone());
        p.set_exact_clearance(true);
        let now = Twist::new(v, w);
        let d = p.plan(&request(Pose::new(x, y, heading), now, [gx, gy], start_goal, World::new(&grid, &field)));
        let window = Window::new(now, &params);
        prop_assert!(window.contains(d.twist), "{:?} not in {:?}", d.twist, window);
        prop_assert!(d.twist.v_mps.is_finite() && d.twist.omega_radps.is_finite());
        let inside_vs = d.twist.v_mps >= params.v_min_mps && d.twist.v_mps <= params.v_max_mps
            && d.twist.omega_radps >= params.omega_min_radps && d.twist.omega_radps <= params.omega_max_radps;
        let now_inside_vs = v >= params.v_min_mps - params.accel_v_mps2 * params.dt_s
            && v <= params.v_max_mps + params.accel_v_mps2 * params.dt_s
            && w >= params.omega_min_radps - params.accel_omega_radps2 * params.dt_s
            && w <= params.omega_max_radps + params.accel_omega_radps2 * params.dt_s;
        if now_inside_vs {
            prop_assert!(inside_vs, "within reach of Vs, the command lies in Vs");
        }
        let candidates = p.candidates();
        for c in &candidates {
            prop_assert!(!c.score.is_nan() && !c.head.is_nan() && !c.dist.is_nan() && !c.vel.is_nan() && !c.goal.is_nan());
            prop_assert!(!c.clearance_m.is_nan());
        }
        match d.chosen_index {
            Some(i) => {
                prop_assert!(candidates[i].admissible && !candidates[i].colliding);
                prop_assert!(candidates[i].clearance_m > 0.0);
                prop_assert_eq!(candidates[i].twist, d.twist);
            }
            None => prop_assert!(candidates.iter().all(|c| !c.admissible)),
        }
        prop_assert!(!d.weights.beta.is_nan() && !d.weights.gamma.is_nan() && !d.weights.theta.is_nan());
        prop_assert!(!d.d_o_m.is_nan() && !d.d_g_m.is_nan());
    }

    #[test]
    fn same_inputs_give_bit_identical_runs(seed in 0u64..10_000, improved in any::<bool>(), sensor in any::<bool>()) {
        let mut rng = Rng::new(seed);
        let grid = random_grid(&mut rng, 20, 0.5, 0.1);
        let params = Params {
            max_steps: 150,
            sensor_range_m: sensor.then_some(2.0),
            ..if improved { Params::paper_improved() } else { Params::paper_original(0.8, 0.3) }
        };
        let start = Pose::new(1.0, 1.0, 0.3);
        let mut runs = Vec::new();
        for _ in 0..2 {
            let mut free = grid.clone();
            for iy in 0..4 { for ix in 0..4 { free.set(ix, iy, false); } }
            let mut run = Run::from_parts(free, start, [9.0, 9.0], params.clone(), FuzzySystem::paper()).expect("valid");
            run.run_to_end();
            runs.push(run);
        }
        let bits = |run: &Run| -> Vec<u64> {
            let mut out = Vec::new();
            for r in run.trace() {
                for value in [r.pose.x, r.pose.y, r.pose.heading_rad, r.twist.v_mps, r.twist.omega_radps,
                              r.clearance_m, r.d_o_m, r.d_g_m, r.weights.beta, r.weights.gamma, r.weights.theta] {
                    out.push(value.to_bits());
                }
                out.extend(r.rule_strengths.iter().map(|s| s.to_bits()));
            }
            let m = run.metrics();
            for value in [m.path_length_m, m.min_clearance_m, m.mean_abs_dv, m.total_turn_rad] {
                out.push(value.to_bits());
            }
            out
        };
        prop_assert_eq!(bits(&runs[0]), bits(&runs[1]));
        prop_assert_eq!(runs[0].outcome(), runs[1].outcome());
    }
}
