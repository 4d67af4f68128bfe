//! Times the rectangle-footprint paper cycle (`bench::rect_state`, the state behind
//! `cycle_paper_rect_us`) in batches of 100 cycles and prints the best, 10th-percentile and median batch in
//! wall-clock microseconds per cycle, and the mean on-CPU time over all batches (this
//! thread's time on a core, from /proc/thread-self/schedstat, which sees through preemption
//! on a loaded machine but may tick in milliseconds, too coarse for one batch).
//!
//! `cargo run --release -p dwa-planner --example rect_timing -- [BATCHES]` (default 400);
//! `-- --loop SECONDS` only plans, for `perf record`.

use std::hint::black_box;
use std::time::Instant;

use dwa_planner::bench::rect_state;

/// Nanoseconds this thread has run on a CPU (Linux).
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let state = rect_state()?;
    let mut planner = state.planner()?;
    let request = state.request();
    let mut plan = || {
        black_box(planner.plan(black_box(&request)));
    };
    if let Some(i) = args.iter().position(|a| a == "--loop") {
        let seconds: f64 = args.get(i + 1).and_then(|s| s.parse().ok()).unwrap_or(5.0);
        let t = Instant::now();
        let mut cycles = 0u64;
        while t.elapsed().as_secs_f64() < seconds {
            for _ in 0..1000 {
                plan();
            }
            cycles += 1000;
        }
        println!(
            "{cycles} rect cycles, {:.3} us each (wall)",
            t.elapsed().as_secs_f64() * 1e6 / cycles as f64
        );
        return Ok(());
    }
    let batches: usize = args
        .get(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(400)
        .max(1);
    // Warm-up.
    for _ in 0..2000 {
        plan();
    }
    let mut wall = Vec::with_capacity(batches);
    let cpu0 = thread_cpu_ns();
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..100 {
            plan();
        }
        wall.push(t.elapsed().as_secs_f64() * 1e4);
    }
    let cpu_us = thread_cpu_ns().zip(cpu0).map_or(f64::NAN, |(b, a)| {
        (b - a) as f64 / 1e3 / (100 * batches) as f64
    });
    wall.sort_by(f64::total_cmp);
    let (best, p10, median) = (wall[0], wall[wall.len() / 10], wall[wall.len() / 2]);
    println!(
        "rect cycle: wall best {best:.2} p10 {p10:.2} median {median:.2} us; on-CPU mean {cpu_us:.2} us; {} queries",
        planner.last_query_count()
    );
    Ok(())
}
