//! Fuzzes runs: a small grid, start, goal and parameters decoded from the input bytes, driven
//! for up to 60 cycles. Parameters that `Params::validate` refuses must be refused (not
//! panic); for accepted ones the run must never panic or produce NaN, the chosen command must
//! lie in its window and be admissible whenever a candidate is, and the run must end by
//! `max_steps`.
#![no_main]

use dwa_planner::{FuzzySystem, Grid, Params, Pose, Run};
use libfuzzer_sys::fuzz_target;

/// Reads bytes off the front of the input (zeros once it runs out).
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }

    /// One of `choices`.
    fn pick<T: Copy>(&mut self, choices: &[T]) -> T {
        choices[self.u8() as usize % choices.len()]
    }

    /// In [0, 1].
    fn unit(&mut self) -> f64 {
        f64::from(self.u8()) / 255.0
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let width = 1 + b.u8() as usize % 24;
    let height = 1 + b.u8() as usize % 24;
    let resolution_m = b.pick(&[1e-3, 0.05, 0.1, 0.25, 0.5, 1.0, 10.0, 1e3]);
    let origin = b.pick(&[[0.0, 0.0], [-3.5, 2.25], [1e6, -1e6]]);
    let mut grid = Grid::new(width, height, resolution_m, origin);
    let density = b.u8() % 4; // 0: none, up to 3/8 of the cells
    for iy in 0..height {
        for ix in 0..width {
            if density > 0 && b.u8() % 8 < density {
                grid.set(ix, iy, true);
            }
        }
    }
    let [x0, y0] = origin;
    let span = |n: usize| n as f64 * resolution_m;
    // Start and goal anywhere on (or, rarely, just off) the map.
    let start = Pose::new(
        x0 + span(width) * (b.unit() * 1.1 - 0.05),
        y0 + span(height) * (b.unit() * 1.1 - 0.05),
        (b.unit() - 0.5) * 4.0 * std::f64::consts::PI,
    );
    let goal = [x0 + span(width) * b.unit(), y0 + span(height) * b.unit()];

    let mut params = if b.u8() % 2 == 0 {
        Params::paper_improved()
    } else {
        Params::paper_original(b.pick(&[0.0, 0.5, 0.8, 1.7]), b.pick(&[0.0, 0.3, 1.3]))
    };
    params.max_steps = 1 + b.u8() as usize % 60;
    params.accel_v_mps2 = b.pick(&[0.2, 0.0, 0.05, 2.0]);
    params.accel_omega_radps2 = b.pick(&[45f64.to_radians(), 0.0, 5.0]);
    match b.u8() % 4 {
        1 => params.v_min_mps = params.v_max_mps,
        2 => params.v_min_mps = -0.3,
        3 => params.v_min_mps = 2.0, // above v_max: must be refused
        _ => {}
    }
    if b.u8() % 3 == 1 {
        params.omega_min_radps = 0.0;
        params.omega_max_radps = 0.0;
    }
    params.v_resolution_mps = b.pick(&[0.01, 0.05, 1.0, 0.0]);
    params.omega_resolution_radps = b.pick(&[0.5f64.to_radians(), 0.1, 10.0]);
    params.dt_s = b.pick(&[0.1, 0.05, 0.5, 1.0]);
    params.predict_time_s = b.pick(&[3.0, 0.1, 1.0, 0.05]);
    params.robot_radius_m = b.pick(&[0.2, 0.0, 0.05, 1.0]);
    params.sensor_range_m = b.pick(&[None, Some(1e-9), Some(0.5), Some(3.0), Some(0.0)]);
    params.l_penalty = b.pick(&[0.5, 0.0, 0.99, 1.0]);
    params.alpha = b.pick(&[0.5, 0.0, 2.0]);
    params.angular_admissibility = b.u8() % 2 == 1;

    let valid = params.validate().is_ok();
    let run = Run::from_parts(grid, start, goal, params.clone(), FuzzySystem::paper());
    let mut run = match (valid, run) {
        (true, Ok(run)) => run,
        (false, Err(_)) => return,
        (true, Err(error)) => panic!("valid parameters refused by Run: {error}"),
        (false, Ok(_)) => panic!("Run accepted parameters that validate refuses"),
    };
    run.set_capture_candidates(b.u8() % 2 == 0);
    let mut cycles = 0usize;
    while run.step().is_none() {
        cycles += 1;
        assert!(cycles <= params.max_steps, "no outcome by max_steps");
        let record = run.trace().last().expect("a record per cycle");
        for value in [
            record.pose.x,
            record.pose.y,
            record.pose.heading_rad,
            record.twist.v_mps,
            record.twist.omega_radps,
            record.d_o_m,
            record.d_g_m,
            record.weights.alpha,
            record.weights.beta,
            record.weights.gamma,
            record.weights.theta,
        ] {
            assert!(value.is_finite(), "non-finite value in {record:?}");
        }
        assert!(!record.clearance_m.is_nan());
        assert!(
            record.window.contains(record.twist),
            "outside the window: {record:?}"
        );
        if let Some(candidates) = &record.candidates {
            assert_eq!(candidates.len(), record.candidate_count);
            for c in candidates {
                assert!(!c.score.is_nan() && !c.clearance_m.is_nan(), "{c:?}");
            }
            if let Some(i) = record.chosen_index {
                assert!(candidates[i].admissible && !candidates[i].colliding);
            }
        }
        assert_eq!(record.chosen_index.is_none(), record.admissible_count == 0);
    }
    let m = run.metrics();
    for value in [
        m.time_s,
        m.path_length_m,
        m.mean_speed_mps,
        m.mean_abs_dv,
        m.total_turn_rad,
    ] {
        assert!(value.is_finite(), "{m:?}");
    }
    assert!(!m.min_clearance_m.is_nan(), "{m:?}");
});
