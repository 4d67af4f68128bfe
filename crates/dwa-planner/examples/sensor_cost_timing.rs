//! Times a guided run with the map fully known against the same run with a sensor range, and
//! prints the ratio, with each run's outcome, steps, replans and a digest of its trail:
//!
//! ```text
//! cargo run --release -p dwa-planner --example sensor_cost_timing -- [--reps N] [--sensor M]
//! ```
//!
//! Maps: `maps/office.ron`, `maps/maze.ron` and generated office, maze and corridor maps. Each
//! time is the fastest of `N` runs (default 5; known and sensor runs alternate), construction
//! included. Two builds that print the same digests drive the same trails, bit for bit.

use std::time::Instant;

use dwa_planner::generate::{generate_map, MapKind};
use dwa_planner::{load_map, DistanceField, FuzzySystem, Grid, Map, Metrics, Params, Run};

/// The exact radius of a guided sensor run's known field (as `run.rs` sets it).
const KNOWN_FIELD_RADIUS_M: f64 = 1.0;

/// FNV-1a over the trail's f64 bits and the step count.
fn trail_digest(run: &Run) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |bits: u64| {
        for byte in bits.to_le_bytes() {
            h ^= u64::from(byte);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    eat(run.steps() as u64);
    for pose in run.trail() {
        eat(pose.x.to_bits());
        eat(pose.y.to_bits());
        eat(pose.heading_rad.to_bits());
    }
    h
}

/// The fastest of `reps` runs (seconds), the metrics and the trail digest.
fn time_run(map: &Map, params: &Params, fuzzy: &FuzzySystem) -> (f64, Metrics, u64) {
    let t = Instant::now();
    let mut run = Run::new(map, params.clone(), fuzzy.clone()).expect("run");
    run.set_record_trace(false);
    let metrics = run.run_to_end();
    (t.elapsed().as_secs_f64(), metrics, trail_digest(&run))
}

fn describe(m: &Metrics, digest: u64) -> String {
    format!(
        "{:<8} steps {:>5} replans {:>3} digest {digest:016x}",
        m.outcome.map_or("running", |o| o.as_str()),
        m.steps,
        m.replans
    )
}

fn main() {
    let mut reps = 5usize;
    let mut range_m = 3.0;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value =
            || -> String { args.next().unwrap_or_else(|| panic!("{arg} needs a value")) };
        match arg.as_str() {
            "--reps" => reps = value().parse().expect("--reps N"),
            "--sensor" => range_m = value().parse().expect("--sensor M"),
            other => panic!("unknown argument {other}"),
        }
    }
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/");
    let mut maps: Vec<Map> = ["office.ron", "maze.ron"]
        .iter()
        .map(|name| load_map(std::path::Path::new(&format!("{root}{name}"))).expect("map"))
        .collect();
    for kind in [MapKind::Office, MapKind::Maze, MapKind::Corridor] {
        for seed in [1, 2] {
            maps.extend(generate_map(kind, seed));
        }
    }
    let fuzzy = FuzzySystem::paper();
    let mut known = Params::paper_improved();
    known.guided = true;
    let sensor = Params {
        sensor_range_m: Some(range_m),
        ..known.clone()
    };
    println!("sensor range {range_m} m, fastest of {reps} runs each");
    for map in &maps {
        let (mut best_known, mut best_sensor) = (f64::INFINITY, f64::INFINITY);
        let (mut known_run, mut sensor_run) = (None, None);
        for _ in 0..reps {
            let (t, m, d) = time_run(map, &known, &fuzzy);
            best_known = best_known.min(t);
            known_run = Some((m, d));
            let (t, m, d) = time_run(map, &sensor, &fuzzy);
            best_sensor = best_sensor.min(t);
            sensor_run = Some((m, d));
        }
        let (km, kd) = known_run.expect("reps ≥ 1");
        let (sm, sd) = sensor_run.expect("reps ≥ 1");
        println!(
            "{:<14} known {:>7.1} ms  sensor {:>7.1} ms  ratio {:>5.2}",
            map.name,
            best_known * 1e3,
            best_sensor * 1e3,
            best_sensor / best_known
        );
        let grid = &map.grid;
        let empty = Grid::new(
            grid.width(),
            grid.height(),
            grid.resolution_m(),
            grid.origin_m(),
        );
        let build_ms = |f: &dyn Fn() -> DistanceField| {
            (0..reps)
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(f());
                    t.elapsed().as_secs_f64() * 1e3
                })
                .fold(f64::INFINITY, f64::min)
        };
        println!(
            "    builds: world field {:.1} ms, empty known field ({} m) {:.1} ms",
            build_ms(&|| DistanceField::new(grid)),
            KNOWN_FIELD_RADIUS_M,
            build_ms(&|| DistanceField::with_exact_radius_m(&empty, KNOWN_FIELD_RADIUS_M))
        );
        println!("    known:  {}", describe(&km, kd));
        println!("    sensor: {}", describe(&sm, sd));
    }
}
