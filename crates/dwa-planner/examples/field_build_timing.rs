//! Build-only timing of the distance structure: builds the 2000² 10 % grid (field_timing's seed) `N` times
//! and prints on-CPU time per build (thread CPU clock), for `perf stat` / comparisons.
use dwa_planner::{DistanceField, Grid};
use std::hint::black_box;

struct Rng(u64);
impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_grid(side: usize, resolution_m: f64, density: f64, seed: u64) -> Grid {
    let mut rng = Rng(seed);
    let mut grid = Grid::new(side, side, resolution_m, [0.0, 0.0]);
    for iy in 0..side {
        for ix in 0..side {
            if rng.unit() < density {
                grid.set(ix, iy, true);
            }
        }
    }
    grid
}

fn cpu_s() -> f64 {
    let mut ts = libc_timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // CLOCK_THREAD_CPUTIME_ID = 3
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
