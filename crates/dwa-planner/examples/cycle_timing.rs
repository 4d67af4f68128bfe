//! Times the planning cycle on Map 1 (single-threaded; run in release):
//!
//! ```text
//! cargo run --release -p dwa-planner --example cycle_timing
//! ```
//!
//! Figures: the paper cycle (95 candidates × 30 poses) from a fixed mid-run state, the dense
//! window (v resolution 0.001 m/s, ω resolution 0.1 °/s, about 3 700 candidates), the naive
//! reference cycle on the same state (and whether it picks the same command), and whole runs.
//!
//! `-- --digest` instead prints digests (FNV-1a over the f64 bits) of everything the planner
//! decides and reports, cycle by cycle along runs on the maps and on random states, with
//! capture off and on: two builds of the planner that print the same digests make the same
//! decisions and report the same candidates, bit for bit. `-- --loop SECONDS` plans the
//! paper cycle repeatedly (for a profiler). `-- --replay` times every cycle of the improved
//! and the original 0.8/0.3 runs on Map 1 (fastest of 15 replays of 20 each, wall-clock) and prints
//! their sums: the planner's share of `run_map1_ms`, with little noise from a loaded machine.

use std::hint::black_box;
use std::time::Instant;

use dwa_planner::bench::rect_params;
use dwa_planner::naive::naive_plan;
use dwa_planner::random::{random_grid, SplitMix64};
use dwa_planner::{
    builtin_map1, load_map, Decision, DistanceField, FuzzyController, FuzzySystem, Normalization,
    Params, PlanRequest, Planner, Pose, Run, Twist, World,
};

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

/// FNV-1a over f64 bits.
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn eat(&mut self, x: f64) {
        self.0 ^= x.to_bits();
        self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
    }

    fn eat_usize(&mut self, x: usize) {
        self.eat(f64::from_bits(x as u64));
    }

    fn decision(&mut self, d: &Decision) {
        self.eat(d.twist.v_mps);
        self.eat(d.twist.omega_radps);
        self.eat(d.clearance_m);
        self.eat(d.d_o_m);
        self.eat(d.d_g_m);
        for w in [
            d.weights.alpha,
            d.weights.beta,
            d.weights.gamma,
            d.weights.theta,
        ] {
            self.eat(w);
        }
        self.eat_usize(d.candidate_count);
        self.eat_usize(d.admissible_count);
        self.eat_usize(d.braked as usize);
        self.eat_usize(d.chosen_index.map_or(usize::MAX, |i| i));
    }

    /// With capture off only admissibility and the admissible candidates' values are defined
    /// (an inadmissible one may stop early with a bound); with capture on, everything.
    fn candidates(&mut self, planner: &Planner, capture: bool) {
        for c in planner.candidates() {
            self.eat_usize(c.admissible as usize);
            if capture || c.admissible {
                for x in [
                    c.twist.v_mps,
                    c.twist.omega_radps,
                    c.head,
                    c.dist,
                    c.vel,
                    c.goal,
                    c.score,
                    c.clearance_m,
                    c.endpoint.x,
                    c.endpoint.y,
                    c.endpoint.heading_rad,
                ] {
                    self.eat(x);
                }
            }
            if capture {
                self.eat_usize(c.colliding as usize);
            }
        }
    }
}

/// Plans one state with capture off and on and folds everything into `digest`.
fn digest_state(digest: &mut Digest, planners: &mut [Planner; 2], request: &PlanRequest<'_>) {
    for (capture, planner) in planners.iter_mut().enumerate() {
        let d = planner.plan(request);
        digest.decision(&d);
        digest.candidates(planner, capture == 1);
    }
}

fn digest_planners(params: &Params, fuzzy: &FuzzySystem) -> [Planner; 2] {
    let fast = Planner::new(params.clone(), fuzzy).expect("valid");
    let mut exact = Planner::new(params.clone(), fuzzy).expect("valid");
    exact.set_exact_clearance(true);
    [fast, exact]
}

fn digests() {
    let fuzzy = FuzzySystem::paper();
    let mut param_sets: Vec<(&str, Params)> = vec![
        ("improved", Params::paper_improved()),
        ("original 0.8/0.3", Params::paper_original(0.8, 0.3)),
        ("original 1.7/0.4", Params::paper_original(1.7, 0.4)),
        (
            "bounds 1.2/1.3",
            Params {
                normalization: Normalization::Bounds,
                ..Params::paper_original(1.2, 1.3)
            },
        ),
        (
            "angular",
            Params {
                angular_admissibility: true,
                ..Params::paper_improved()
            },
        ),
        (
            "sensor 3 m",
            Params {
                sensor_range_m: Some(3.0),
                ..Params::paper_improved()
            },
        ),
        (
            "dense",
            Params {
                v_resolution_mps: 0.001,
                omega_resolution_radps: 0.1f64.to_radians(),
                ..Params::paper_improved()
            },
        ),
    ];
    param_sets.push(("rectangle", rect_params()));
    let mut maps = vec![("map1".to_string(), builtin_map1())];
    for name in [
        "map2-complex",
        "map3-random",
        "corridor",
        "slalom",
        "u-trap",
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../maps")
            .join(format!("{name}.ron"));
        if let Ok(map) = load_map(&path) {
            maps.push((name.to_string(), map));
        }
    }
    for (map_name, map) in &maps {
        for (label, params) in &param_sets {
            if *label == "dense" && map_name != "map1" {
                continue;
            }
            let mut run = Run::new(map, params.clone(), fuzzy.clone()).expect("valid");
            let mut planners = digest_planners(params, &fuzzy);
            let mut digest = Digest::new();
            let start_goal_m = map.start.distance_to_point(map.goal);
            let mut cycles = 0;
            while run.outcome().is_none() && cycles < 1500 {
                let request = PlanRequest {
                    pose: run.pose(),
                    twist: run.twist(),
                    goal: run.goal(),
                    start_goal_m,
                    world: run.known_world(),
                };
                digest_state(&mut digest, &mut planners, &request);
                run.step();
                cycles += 1;
            }
            println!(
                "{map_name} {label}: {cycles} cycles, digest {:016x}",
                digest.0
            );
        }
    }
    // Random grids and states, paper and odd parameters.
    let mut rng = SplitMix64(7);
    for (label, params) in &param_sets {
        let mut digest = Digest::new();
        let mut planners = digest_planners(params, &fuzzy);
        let mut states = 0;
        for g in 0..12u64 {
            let resolution_m = [0.05, 0.1, 0.25][(g % 3) as usize];
            let side = (6.0 / resolution_m) as usize;
            let grid = random_grid(side, resolution_m, 0.03 + 0.02 * (g % 4) as f64, 100 + g);
            let field = DistanceField::new(&grid);
            let extent = side as f64 * resolution_m;
            let count = if *label == "dense" { 4 } else { 40 };
            for _ in 0..count {
                let pose = Pose::new(
                    rng.unit() * extent,
                    rng.unit() * extent,
                    (rng.unit() * 2.0 - 1.0) * std::f64::consts::PI,
                );
                let twist = Twist::new(rng.unit(), (rng.unit() * 2.0 - 1.0) * 0.78);
                let goal = [rng.unit() * extent, rng.unit() * extent];
                let request = PlanRequest {
                    pose,
                    twist,
                    goal,
                    start_goal_m: 1.0 + rng.unit() * 8.0,
                    world: World::new(&grid, &field),
                };
                digest_state(&mut digest, &mut planners, &request);
                states += 1;
            }
        }
        println!("random {label}: {states} states, digest {:016x}", digest.0);
    }
}

/// Plans the paper cycle for `seconds` (for `perf record`).
fn plan_loop(seconds: f64) {
    let map = builtin_map1();
    let fuzzy = FuzzySystem::paper();
    let params = Params::paper_improved();
    let mut probe = Run::new(&map, params.clone(), fuzzy.clone()).expect("paper parameters");
    let total = probe.run_to_end().steps;
    let mut run = Run::new(&map, params.clone(), fuzzy.clone()).expect("paper parameters");
    for _ in 0..total / 2 {
        run.step();
    }
    let request = PlanRequest {
        pose: run.pose(),
        twist: run.twist(),
        goal: map.goal,
        start_goal_m: map.start.distance_to_point(map.goal),
        world: run.known_world(),
    };
    let mut planner = Planner::new(params, &fuzzy).expect("valid");
    let t = Instant::now();
    let cpu0 = thread_cpu_ns();
    let mut cycles = 0u64;
    while t.elapsed().as_secs_f64() < seconds {
        for _ in 0..1000 {
            black_box(planner.plan(black_box(&request)));
        }
        cycles += 1000;
    }
    let cpu_us = thread_cpu_ns().zip(cpu0).map(|(b, a)| (b - a) as f64 / 1e3);
    println!(
        "{cycles} paper cycles, {:.3} us each (wall), {:.3} us on CPU",
        t.elapsed().as_secs_f64() * 1e6 / cycles as f64,
        cpu_us.map_or(f64::NAN, |us| us / cycles as f64)
    );
}

/// Replays every cycle of whole runs on Map 1 and sums the fastest of 15 timings per cycle.
fn replay() {
    let map = builtin_map1();
    let fuzzy = FuzzySystem::paper();
    for (label, params) in [
        ("improved", Params::paper_improved()),
        ("original 0.8/0.3", Params::paper_original(0.8, 0.3)),
    ] {
        let mut run = Run::new(&map, params.clone(), fuzzy.clone()).expect("valid");
        let mut planner = Planner::new(params, &fuzzy).expect("valid");
        let start_goal_m = map.start.distance_to_point(map.goal);
        let (mut total_us, mut worst_us, mut cycles) = (0.0f64, 0.0f64, 0usize);
        while run.outcome().is_none() {
            let request = PlanRequest {
                pose: run.pose(),
                twist: run.twist(),
                goal: run.goal(),
                start_goal_m,
                world: run.known_world(),
            };
            let mut best = f64::INFINITY;
            for _ in 0..15 {
                let t0 = Instant::now();
                for _ in 0..20 {
                    black_box(planner.plan(black_box(&request)));
                }
                best = best.min(t0.elapsed().as_secs_f64() * 1e6 / 20.0);
            }
            total_us += best;
            worst_us = worst_us.max(best);
            cycles += 1;
            run.step();
        }
        println!(
            "replay {label}: {cycles} cycles, planner {:.3} ms (mean {:.2} us, slowest {:.2} us)",
            total_us / 1000.0,
            total_us / cycles as f64,
            worst_us
        );
    }
}

/// Nanoseconds this thread has run on a CPU (Linux), to see through preemption.
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--digest") {
        digests();
        return;
    }
    if args.iter().any(|a| a == "--replay") {
        replay();
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--loop") {
        let seconds = args.get(i + 1).and_then(|s| s.parse().ok()).unwrap_or(5.0);
        plan_loop(seconds);
        return;
    }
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
    let grid = run.known_grid().clone();
    let request = PlanRequest {
        pose,
        twist,
        goal: map.goal,
        start_goal_m,
        world: World::new(&grid, &field),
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
