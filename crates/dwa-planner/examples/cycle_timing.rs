//! Times the planning cycle on Map 1 (single-threaded; run in release):
//!
//! ```text
//! cargo run --release -p dwa-planner --example cycle_timing
//! ```
//!
//! Figures: the paper cycle (95 candidates × 30 poses) from a fixed mid-run state, the dense
//! window (v resolution 0.001 m/s, ω resolution 0.1 °/s, about 3 700 candidates), the naive
//! reference cycle on the same state (and whether it picks the same command), and whole runs.

use std::hint::black_box;
use std::time::Instant;

use dwa_planner::map::builtin_map1;
use dwa_planner::naive::naive_plan;
use dwa_planner::{FuzzyController, FuzzySystem, Params, PlanRequest, Planner, Run};

/// Timings of `f` in microseconds: `samples` batches, each the mean of `inner` calls.
struct Timing {
    median_us: f64,
    /// The fastest batch: on a loaded machine the closest to the uncontended time.
    min_us: f64,
}

fn time_us(samples: usize, inner: usize, mut f: impl FnMut()) -> Timing {
    let mut times = Vec::with_capacity(samples);
    for _ in 0..samples {
        let t = Instant::now();
        for _ in 0..inner {
            f();
        }
        times.push(t.elapsed().as_secs_f64() * 1e6 / inner as f64);
    }
    times.sort_by(|a, b| a.total_cmp(b));
    Timing {
        median_us: times[samples / 2],
        min_us: times[0],
    }
}

fn main() {
    let map = builtin_map1();
    let fuzzy = FuzzySystem::paper();
    let params = Params::paper_improved();

    // The fixed mid-run state: the improved planner's pose and velocity after half its run.
    let mut probe = Run::new(&map, params.clone(), fuzzy.clone()).expect("paper parameters");
    let total = probe.run_to_end().steps;
    let mut run = Run::new(&map, params.clone(), fuzzy.clone()).expect("paper parameters");
    for _ in 0..total / 2 {
        run.step();
    }
    let (pose, twist) = (run.pose(), run.twist());
    let start_goal_m = map.start.distance_to_point(map.goal);
    println!(
        "state: cycle {} of {total}, pose ({:.3}, {:.3}, {:.1}°), v {:.3} m/s, ω {:.1} °/s",
        total / 2,
        pose.x,
        pose.y,
        pose.heading_rad.to_degrees(),
        twist.v_mps,
        twist.omega_radps.to_degrees()
    );
    let field = run.field().clone();
    let request = PlanRequest {
        pose,
        twist,
        goal: map.goal,
        start_goal_m,
        field: &field,
    };

    let dense = Params {
        v_resolution_mps: 0.001,
        omega_resolution_radps: 0.1f64.to_radians(),
        ..params.clone()
    };
    println!("figure: median (fastest batch); the fastest batch is the best guess of the uncontended time on a loaded machine");
    for (name, p, samples, inner) in [("paper", &params, 1001, 100), ("dense", &dense, 201, 5)] {
        let mut planner = Planner::new(p.clone(), &fuzzy).expect("valid");
        let decision = planner.plan(&request);
        let t = time_us(samples, inner, || {
            black_box(planner.plan(black_box(&request)));
        });
        let controller = FuzzyController::new(&fuzzy).expect("paper system");
        let naive_decision = naive_plan(
            &map.grid,
            pose,
            twist,
            map.goal,
            start_goal_m,
            p,
            &controller,
        );
        let naive = time_us(11, 1, || {
            black_box(naive_plan(
                &map.grid,
                pose,
                twist,
                map.goal,
                start_goal_m,
                p,
                &controller,
            ));
        });
        println!(
            "cycle_{name}_us {:.2} ({:.2}); {} candidates, {} admissible, {} of {} poses queried; naive {:.0} us ({:.0}), speedup {:.0}x ({:.0}x); same command: {}",
            t.median_us,
            t.min_us,
            decision.candidate_count,
            decision.admissible_count,
            planner.last_query_count(),
            decision.candidate_count * p.predict_steps(),
            naive.median_us,
            naive.min_us,
            naive.median_us / t.median_us,
            naive.min_us / t.min_us,
            naive_decision.twist == decision.twist
        );
    }

    for (label, p) in [
        ("improved", params.clone()),
        ("original 0.8/0.3", Params::paper_original(0.8, 0.3)),
    ] {
        let mut steps = 0;
        let t = time_us(31, 1, || {
            let mut r = Run::new(&map, p.clone(), fuzzy.clone()).expect("valid");
            steps = r.run_to_end().steps;
        });
        println!(
            "run_map1_ms ({label}) {:.3} ({:.3}); {steps} cycles",
            t.median_us / 1000.0,
            t.min_us / 1000.0
        );
    }
}
