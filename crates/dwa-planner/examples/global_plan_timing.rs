//! Timing and identity check of the global planner.
//!
//! Times the benchmark's `global_plan` (a fresh planner, then one plan: allocation and every
//! clearance included) on the 600² and 2000² office floors of `bench.rs`, and prints each
//! path's cost, length, cell count, expanded cells and a digest of its bits. Then prints a
//! digest over plans on generated maps, the repository's maps, random grids and replans after
//! edits (cached clearances invalidated around the change), so that a faster planner can be
//! shown to find the very same paths.
//!
//! `cargo run --release -p dwa-planner --example global_plan_timing -- [repeats] [--digest-only]
//! [--timing-only]`

use std::hint::black_box;
use std::time::Instant;

use dwa_planner::bench::{brush_stroke, office_grid, thread_cpu_ns};
use dwa_planner::generate::{generate_set, MapKind};
use dwa_planner::guide::{GlobalPlanner, NoPath};
use dwa_planner::params::DEFAULT_INFLATION_M;
use dwa_planner::random::random_grid;
use dwa_planner::{load_map, CellRect, DistanceField, Grid};

/// Seconds this thread has run on a CPU (less disturbed than wall time on a shared
/// machine; NaN where the system does not say).
fn cpu_s() -> f64 {
    thread_cpu_ns().map_or(f64::NAN, |ns| ns as f64 * 1e-9)
}

/// FNV-1a over 64-bit words.
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn plan(
        &mut self,
        planner: &GlobalPlanner,
        result: &Result<dwa_planner::guide::GuidePath, NoPath>,
    ) {
        match result {
            Ok(path) => {
                self.word(1);
                for p in path.points() {
                    self.word(p[0].to_bits());
                    self.word(p[1].to_bits());
                }
                let (cells, arcs) = path.cells();
                for (&c, &s) in cells.iter().zip(arcs) {
                    self.word(u64::from(c));
                    self.word(s.to_bits());
                }
                let target = cells.last().copied().unwrap_or(0) as usize;
                self.word(planner.cost_to(target).map_or(u64::MAX, f64::to_bits));
                self.word(planner.expanded() as u64);
            }
            Err(e) => self.word(100 + *e as u64),
        }
    }
}

fn summary(
    planner: &GlobalPlanner,
    result: &Result<dwa_planner::guide::GuidePath, NoPath>,
) -> String {
    let mut d = Digest::new();
    d.plan(planner, result);
    match result {
        Ok(path) => {
            let (cells, _) = path.cells();
            let target = cells.last().copied().unwrap_or(0) as usize;
            format!(
                "cost {:.9} length {:.6} cells {} points {} expanded {} digest {:016x}",
                planner.cost_to(target).unwrap_or(f64::NAN),
                path.length_m(),
                cells.len(),
                path.points().len(),
                planner.expanded(),
                d.0
            )
        }
        Err(e) => format!("{e:?} digest {:016x}", d.0),
    }
}

/// The benchmark's plan: a fresh planner, one plan.
fn fresh_plan(
    grid: &Grid,
    field: &DistanceField,
    start: [f64; 2],
    goal: [f64; 2],
) -> (GlobalPlanner, Result<dwa_planner::guide::GuidePath, NoPath>) {
    let mut planner = GlobalPlanner::new(grid, 0.2, DEFAULT_INFLATION_M);
    let result = planner.plan(field, start, goal, 0.25);
    (planner, result)
}

fn timing(side: usize, repeats: usize) {
    let (grid, start, goal) = office_grid(side);
    let field = DistanceField::new(&grid);
    let (planner, result) = fresh_plan(&grid, &field, start, goal);
    println!("office {side}: {}", summary(&planner, &result));
    drop(planner);
    let (mut wall, mut cpu) = (Vec::with_capacity(repeats), Vec::with_capacity(repeats));
    for _ in 0..repeats {
        let (t, c) = (Instant::now(), cpu_s());
        black_box(
            fresh_plan(&grid, &field, black_box(start), black_box(goal))
                .1
                .is_ok(),
        );
        cpu.push((cpu_s() - c) * 1e3);
        wall.push(t.elapsed().as_secs_f64() * 1e3);
    }
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    println!(
        "office {side}: fresh plan min {:.2} ms median {:.2} ms, on-CPU min {:.2} ms median {:.2} ms ({repeats} repeats)",
        wall[0],
        wall[repeats / 2],
        cpu[0],
        cpu[repeats / 2]
    );
}

/// Plans on many grids into one digest (and one line per group).
fn identity() {
    let mut all = Digest::new();
    let mut group = |name: &str, plans: &mut dyn FnMut(&mut Digest)| {
        let mut d = Digest::new();
        plans(&mut d);
        all.word(d.0);
        println!("digest {name}: {:016x}", d.0);
    };
    for side in [600, 2000] {
        group(&format!("office_grid {side}"), &mut |d| {
            let (grid, start, goal) = office_grid(side);
            let field = DistanceField::new(&grid);
            let (planner, result) = fresh_plan(&grid, &field, start, goal);
            d.plan(&planner, &result);
            // Back the other way, and to a point in a wall (the goal tolerance search).
            let (planner, result) = fresh_plan(&grid, &field, goal, start);
            d.plan(&planner, &result);
            let (planner, result) = fresh_plan(&grid, &field, start, [12.0 + 0.01, 9.0]);
            d.plan(&planner, &result);
        });
    }
    for kind in MapKind::ALL {
        group(&format!("generated {kind}"), &mut |d| {
            for map in generate_set(kind, 12, 7) {
                let field = DistanceField::new(&map.grid);
                let start = [map.start.x, map.start.y];
                for radius in [0.2, 0.1, 0.3] {
                    let mut planner = GlobalPlanner::new(&map.grid, radius, DEFAULT_INFLATION_M);
                    let result = planner.plan(&field, start, map.goal, 0.25);
                    d.plan(&planner, &result);
                    // Again with every clearance cached.
                    let result = planner.plan(&field, start, map.goal, 0.25);
                    d.plan(&planner, &result);
                }
            }
        });
    }
    group("maps/", &mut |d| {
        let mut files: Vec<_> = std::fs::read_dir("maps")
            .map(|dir| dir.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        files.retain(|p| p.extension().is_some_and(|e| e == "ron"));
        files.sort();
        for file in files {
            let Ok(map) = load_map(&file) else { continue };
            let field = DistanceField::new(&map.grid);
            let mut planner = GlobalPlanner::new(&map.grid, 0.2, DEFAULT_INFLATION_M);
            let result = planner.plan(&field, [map.start.x, map.start.y], map.goal, 0.25);
            d.plan(&planner, &result);
        }
    });
    group("random grids", &mut |d| {
        for seed in 0..24u64 {
            let side = [40, 97, 250][seed as usize % 3];
            let res = [0.05, 0.1, 0.25][(seed as usize / 3) % 3];
            let density = [0.02, 0.08, 0.15, 0.25][seed as usize % 4];
            let grid = random_grid(side, res, density, seed);
            let field = DistanceField::new(&grid);
            let extent = side as f64 * res;
            let mut planner = GlobalPlanner::new(&grid, 0.2, DEFAULT_INFLATION_M);
            for (s, g) in [
                ([0.1, 0.1], [0.9, 0.9]),
                ([0.5, 0.1], [0.5, 0.9]),
                ([0.9, 0.2], [0.15, 0.7]),
            ] {
                let at = |p: [f64; 2]| [p[0] * extent, p[1] * extent];
                let result = planner.plan(&field, at(s), at(g), 0.25);
                d.plan(&planner, &result);
            }
        }
    });
    group("replans after edits", &mut |d| {
        let (mut grid, start, goal) = office_grid(600);
        let mut field = DistanceField::new(&grid);
        let mut planner = GlobalPlanner::new(&grid, 0.2, DEFAULT_INFLATION_M);
        let result = planner.plan(&field, start, goal, 0.25);
        d.plan(&planner, &result);
        let mut rng = dwa_planner::random::SplitMix64(99);
        for k in 0..12 {
            let (x, y) = (
                (rng.next_u64() % 560) as usize + 20,
                (rng.next_u64() % 560) as usize + 20,
            );
            let rect = CellRect {
                min_ix: x,
                min_iy: y,
                max_ix: x + 3 + k,
                max_iy: y + 20,
            };
            brush_stroke(&mut grid, &mut field, rect, k % 3 != 2);
            planner.invalidate(rect);
            let result = planner.plan(&field, start, goal, 0.25);
            d.plan(&planner, &result);
        }
    });
    println!("digest all: {:016x}", all.0);
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let digest_only = args.iter().any(|a| a == "--digest-only");
    let repeats = args
        .iter()
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(9)
        .max(1);
    // `--once SIDE`: one fresh plan on the SIDE² floor and nothing else (for a profiler).
    if let Some(side) = args
        .iter()
        .position(|a| a == "--once")
        .and_then(|k| args.get(k + 1)?.parse::<usize>().ok())
    {
        let (grid, start, goal) = office_grid(side);
        let field = DistanceField::new(&grid);
        let (planner, result) = fresh_plan(&grid, &field, start, goal);
        println!("office {side}: {}", summary(&planner, &result));
        return;
    }
    if !args.iter().any(|a| a == "--timing-only") {
        identity();
    }
    if !digest_only {
        timing(600, repeats * 4);
        timing(2000, repeats);
    }
}
