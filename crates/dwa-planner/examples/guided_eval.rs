//! Runs guided navigation over a set of maps and prints each outcome and a summary.
//!
//! ```sh
//! cargo run --release -p dwa-planner --example guided_eval -- [--local] [--sensor M] \
//!     [--recovery off] [--lookahead M] [--inflation M] [--path-weight W] MAP...
//! ```
//! A map argument that is a directory stands for every `.ron` map in it.

use std::path::PathBuf;
use std::time::Instant;

use dwa_planner::{load_map, FuzzySystem, Outcome, Params, Run};

fn path_ref<T, E>(r: &Result<T, E>) -> bool {
    r.is_ok()
}
fn path_display(ok: bool) -> &'static str {
    if ok {
        "ok"
    } else {
        "none"
    }
}
fn path_name(state: &str, name: &str) -> String {
    format!("{name} [{state}]")
}

fn main() {
    let mut params = Params::paper_improved();
    params.guided = true;
    let mut maps: Vec<PathBuf> = Vec::new();
    let mut args = std::env::args().skip(1);
    let mut verbose = false;
    let mut plan_only = false;
    while let Some(arg) = args.next() {
        let mut value = || -> f64 {
            args.next()
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("{arg} needs a number"))
        };
        match arg.as_str() {
            "--local" => params.guided = false,
            "--sensor" => params.sensor_range_m = Some(value()),
            "--recovery-off" => params.recovery = false,
            "--lookahead" => params.lookahead_m = value(),
            "--inflation" => params.inflation_m = value(),
            "--path-weight" => params.path_weight = value(),
            "--max-steps" => params.max_steps = value() as usize,
            "-v" => verbose = true,
            "--plan-only" => plan_only = true,
            _ => {
                let path = PathBuf::from(&arg);
                if path.is_dir() {
                    let mut found: Vec<PathBuf> = std::fs::read_dir(&path)
                        .expect("read dir")
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|p| p.extension().is_some_and(|e| e == "ron" || e == "yaml"))
                        .collect();
                    found.sort();
                    maps.extend(found);
                } else {
                    maps.push(path);
                }
            }
        }
    }
    let fuzzy = FuzzySystem::paper();
    let mut counts = std::collections::BTreeMap::new();
    let started = Instant::now();
    let mut cycles = 0usize;
    for path in &maps {
        let map = match load_map(path) {
            Ok(map) => map,
            Err(e) => {
                println!("{}: {e}", path.display());
                continue;
            }
        };
        if plan_only {
            let t = Instant::now();
            let field = dwa_planner::DistanceField::new(&map.grid);
            let built = t.elapsed();
            let mut planner =
                dwa_planner::guide::GlobalPlanner::new(&map.grid, 0.2, params.inflation_m);
            for round in 0..3 {
                planner.invalidate_all();
                let t = Instant::now();
                let path = planner.plan(&field, [map.start.x, map.start.y], map.goal, 0.25);
                println!(
                    "{}: field {:.1} ms, plan {round} {:.2} ms, expanded {}, length {:?}",
                    path_name(path_display(path_ref(&path)), &map.name),
                    built.as_secs_f64() * 1e3,
                    t.elapsed().as_secs_f64() * 1e3,
                    planner.expanded(),
                    path.as_ref().map(|p| p.length_m())
                );
            }
            continue;
        }
        let t = Instant::now();
        let mut run = Run::new(&map, params.clone(), fuzzy.clone()).expect("run");
        let m = run.run_to_end();
        cycles += m.steps;
        let outcome = m.outcome.unwrap_or(Outcome::Timeout);
        *counts.entry(outcome.as_str()).or_insert(0usize) += 1;
        if verbose || outcome != Outcome::Reached {
            println!(
                "{:<40} {:<9} steps {:>5} replans {:>3} recoveries {:>2} min_clear {:>6.3} {:>7.1} ms",
                path.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned()),
                outcome.as_str(),
                m.steps,
                m.replans,
                m.recoveries,
                m.min_clearance_m,
                t.elapsed().as_secs_f64() * 1e3
            );
        }
    }
    println!(
        "{} maps: {:?}; {} cycles in {:.2} s",
        maps.len(),
        counts,
        cycles,
        started.elapsed().as_secs_f64()
    );
}
