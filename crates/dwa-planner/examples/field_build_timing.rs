//! Build-only timing of the distance structure: builds the 2000² 10 % grid (field_timing's seed) `N` times
//! and prints on-CPU time per build (thread CPU clock), for `perf stat` / comparisons.
// The thread CPU clock is read through libc's `clock_gettime` (the workspace denies
// `unsafe_code`; this timing program allows it for that one call).
#![allow(unsafe_code)]

use dwa_planner::random::random_grid;
use dwa_planner::DistanceField;
use std::hint::black_box;

fn cpu_s() -> f64 {
    let mut ts = libc_timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // CLOCK_THREAD_CPUTIME_ID = 3
    // SAFETY: `ts` is a live, writable `timespec` of the C layout for the call's duration.
    unsafe { clock_gettime(3, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}
#[repr(C)]
struct libc_timespec {
    tv_sec: i64,
    tv_nsec: i64,
}
extern "C" {
    fn clock_gettime(clk: i32, ts: *mut libc_timespec) -> i32;
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let side: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let density: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.1);
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5);
    let grid = random_grid(side, 0.05, density, 13);
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let t = cpu_s();
        let f = black_box(DistanceField::new(black_box(&grid)));
        best = best.min(cpu_s() - t);
        drop(f);
    }
    println!(
        "side {side} density {density}: best on-CPU build {:.2} ms",
        best * 1e3
    );
}
