//! Rough timing of one fuzzy inference (three outputs), allocation-free path.
//!
//! `cargo run --release -p dwa-planner --example fuzzy_timing`
//!
//! The official figure (`fuzzy_infer_ns`) comes from the benchmarks; this is a quick check.

use dwa_planner::FuzzySystem;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let controller = match FuzzySystem::paper().compile() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("paper fuzzy system: {e}");
            std::process::exit(2);
        }
    };
    // Inputs spread over (and a little beyond) the ranges, fixed in advance so that the loop
    // times inference only.
    let mut state: u64 = 12345;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let inputs: Vec<(f64, f64)> = (0..4096)
        .map(|_| (next() * 2.2 - 0.1, next() * 16.0 - 0.5))
        .collect();
    let mut strengths = vec![0.0; controller.rule_count()];
    let mut sink = 0.0;
    // Warm up, then take the best of several rounds (least disturbed by other processes).
    for &(d_o, d_g) in &inputs {
        let (b, g, t) = controller.infer_into(d_o, d_g, &mut strengths);
        sink += b + g + t;
    }
    let rounds = 25;
    let per_round = 200_000;
    let mut best_ns = f64::INFINITY;
    let mut sum_ns = 0.0;
    for _ in 0..rounds {
        let start = Instant::now();
        for k in 0..per_round {
            let (d_o, d_g) = inputs[k & 4095];
            let (b, g, t) = controller.infer_into(black_box(d_o), black_box(d_g), &mut strengths);
            sink += b + g + t;
        }
        let ns = start.elapsed().as_nanos() as f64 / per_round as f64;
        best_ns = best_ns.min(ns);
        sum_ns += ns;
    }
    black_box(sink);
    println!(
        "fuzzy inference (3 outputs, {} rules): best {:.0} ns, mean {:.0} ns per inference",
        controller.rule_count(),
        best_ns,
        sum_ns / rounds as f64
    );
}
