//! Quick release-mode timings of the distance field (the real benches live in `benches/`).
//!
//! `cargo run --release -p dwa-planner --example field_timing [CASE]`
//!
//! Each figure is the best of several repetitions (the least disturbed on a busy machine).

use std::hint::black_box;
use std::time::Instant;

use dwa_planner::random::{random_grid, SplitMix64 as Rng};
use dwa_planner::{CellRect, DistanceField, Grid};

/// Random rectangular blocks of 1–20 cells covering about `coverage` of the map.
fn block_grid(side: usize, resolution_m: f64, blocks: usize, seed: u64) -> Grid {
    let mut rng = Rng(seed);
    let mut grid = Grid::new(side, side, resolution_m, [0.0, 0.0]);
    for _ in 0..blocks {
        let (x, y) = (
            (rng.unit() * side as f64) as usize,
            (rng.unit() * side as f64) as usize,
        );
        let (w, h) = (
            1 + (rng.unit() * 20.0) as usize,
            1 + (rng.unit() * 20.0) as usize,
        );
        for iy in y..(y + h).min(side) {
            for ix in x..(x + w).min(side) {
                grid.set(ix, iy, true);
            }
        }
    }
    grid
}

/// The fastest of the repetitions: on a busy machine it is the one least disturbed.
fn best(v: Vec<f64>) -> f64 {
    v.into_iter().fold(f64::INFINITY, f64::min)
}

fn time_ms(reps: usize, mut f: impl FnMut()) -> f64 {
    best(
        (0..reps)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    )
}

fn report(name: &str, grid: &Grid) {
    // An optional argument picks the cases whose name contains it.
    if let Some(filter) = std::env::args().nth(1) {
        if !name.contains(&filter) {
            return;
        }
    }
    let reps = if grid.width() > 500 { 5 } else { 50 };
    let build_ms = time_ms(reps, || {
        black_box(DistanceField::new(black_box(grid)));
    });
    let mut field = DistanceField::new(grid);
    let stats = field.stats();

    // Paint a 10 x 10 square, then erase it again, alternating (both count as updates).
    let (cx, cy) = (grid.width() / 2, grid.height() / 2);
    let rect = CellRect {
        min_ix: cx.saturating_sub(5),
        min_iy: cy.saturating_sub(5),
        max_ix: (cx + 5).min(grid.width()),
        max_iy: (cy + 5).min(grid.height()),
    };
    let mut painted = grid.clone();
    let mut updates = Vec::new();
    for rep in 0..20 {
        for iy in rect.min_iy..rect.max_iy {
            for ix in rect.min_ix..rect.max_ix {
                painted.set(ix, iy, rep % 2 == 0 || grid.is_obstacle(ix, iy));
            }
        }
        let t = Instant::now();
        field.update(&painted, rect);
        updates.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let update_ms = best(updates);

    // Queries: random points, and points along short arcs (as a planner's rollouts are).
    let field = DistanceField::new(grid);
    let mut rng = Rng(99);
    let [w, h] = grid.max_corner_m();
    let random: Vec<(f64, f64)> = (0..4096)
        .map(|_| (rng.unit() * w, rng.unit() * h))
        .collect();
    let mut arcs = Vec::new();
    for _ in 0..100 {
        let (mut x, mut y) = (rng.unit() * w, rng.unit() * h);
        let mut heading: f64 = rng.unit() * std::f64::consts::TAU;
        for _ in 0..30 {
            x += 0.05 * heading.cos();
            y += 0.05 * heading.sin();
            heading += 0.02;
            arcs.push((x, y));
        }
    }
    let ns_per = |points: &[(f64, f64)], capped: bool| {
        let mut times = Vec::new();
        for _ in 0..100 {
            let t = Instant::now();
            let mut sum = 0.0;
            for &(x, y) in points {
                sum += if capped {
                    field.distance_capped_m(black_box(x), black_box(y), 2.7)
                } else {
                    field.distance_m(black_box(x), black_box(y))
                };
            }
            black_box(sum);
            times.push(t.elapsed().as_secs_f64() * 1e9 / points.len() as f64);
        }
        best(times)
    };
    println!(
        "{name:<34} build {build_ms:8.3} ms  update10x10 {update_ms:7.3} ms  \
         query random {:6.1} ns (capped {:6.1})  arcs {:6.1} ns (capped {:6.1})  \
         lists: mean {:.2} max {} far {} hist {:?}",
        ns_per(&random, false),
        ns_per(&random, true),
        ns_per(&arcs, false),
        ns_per(&arcs, true),
        stats.entries as f64 / stats.cells as f64,
        stats.max_list_len,
        stats.far_cells,
        stats.histogram
    );
}

/// `field_timing queries`: only queries, for `perf stat` (instructions and cycles per query).
fn queries_only() {
    let grid = block_grid(240, 0.05, 60, 3);
    let field = DistanceField::new(&grid);
    let mut rng = Rng(99);
    let [w, h] = grid.max_corner_m();
    let points: Vec<(f64, f64)> = (0..4096)
        .map(|_| (rng.unit() * w, rng.unit() * h))
        .collect();
    let t = Instant::now();
    let mut sum = 0.0;
    let reps = 10_000;
    for _ in 0..reps {
        for &(x, y) in &points {
            sum += field.distance_m(black_box(x), black_box(y));
        }
    }
    black_box(sum);
    let n = (reps * points.len()) as f64;
    println!(
        "{n} queries, {:.2} ns each",
        t.elapsed().as_secs_f64() * 1e9 / n
    );
}

fn main() {
    match std::env::args().nth(1).as_deref() {
        Some("queries") => return queries_only(),
        Some("build") => {
            // One build of a 240² 10 % grid, for instruction counts (`valgrind --tool=callgrind`).
            black_box(DistanceField::new(&random_grid(240, 0.05, 0.1, 12)));
            return;
        }
        _ => {}
    }
    report(
        "map1-like 24x24 @0.5 m, 15%",
        &random_grid(24, 0.5, 0.15, 1),
    );
    report("240x240 @0.05 m, 40%", &random_grid(240, 0.05, 0.4, 2));
    report("240x240 @0.05 m, 10%", &random_grid(240, 0.05, 0.1, 12));
    report(
        "240x240 @0.05 m, empty",
        &Grid::new(240, 240, 0.05, [0.0, 0.0]),
    );
    report("240x240 @0.05 m, 60 blocks", &block_grid(240, 0.05, 60, 3));
    report("2000x2000 @0.05 m, 40%", &random_grid(2000, 0.05, 0.4, 4));
    report("2000x2000 @0.05 m, 10%", &random_grid(2000, 0.05, 0.1, 13));
    report("2000x2000 @0.05 m, 5%", &random_grid(2000, 0.05, 0.05, 5));
    report(
        "2000x2000 @0.05 m, 0.1%",
        &random_grid(2000, 0.05, 0.001, 6),
    );
    report(
        "2000x2000 @0.05 m, empty",
        &Grid::new(2000, 2000, 0.05, [0.0, 0.0]),
    );
    report(
        "2000x2000 @0.05 m, 3000 blocks",
        &block_grid(2000, 0.05, 3000, 7),
    );
    report(
        "2000x2000 @0.006 m, 3000 blocks",
        &block_grid(2000, 0.006, 3000, 7),
    );
}
