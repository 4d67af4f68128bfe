//! Criterion benches of the benchmark figures, one bench per timed figure, named by its
//! JSON key, on exactly the inputs of `dwa_planner::bench` (the ratios `speedup_vs_naive`
//! and `cycle_many_obstacles_ratio` follow from the cycle benches).
//!
//! `cargo bench -p dwa-planner --bench planner [-- FILTER]`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use dwa_planner::bench::{
    brush_rect, brush_stroke, dense_state, field_grid, fuzzy_inputs, many_obstacles_state, map1,
    naive_check, paper_state, rect_state, CycleState,
};
use dwa_planner::experiment::try_experiment_on;
use dwa_planner::naive::naive_plan;
use dwa_planner::{DistanceField, FuzzyController, FuzzySystem, Params, Run};

/// A set-up that cannot fail for the built-in inputs; a failure is a bug worth a loud stop.
fn state(make: fn() -> Result<CycleState, String>) -> CycleState {
    match make() {
        Ok(state) => state,
        Err(message) => panic!("bench set-up failed: {message}"),
    }
}

fn bench_cycle(c: &mut Criterion, name: &str, state: &CycleState) {
    let mut planner = match state.planner() {
        Ok(planner) => planner,
        Err(message) => panic!("planner: {message}"),
    };
    let request = state.request();
    // As `dwa-studio bench` times it: the grid gives a non-disc footprint its exact
    // clearance (without it the planner would plan for the circumscribed disc).
    c.bench_function(name, |b| {
        b.iter(|| black_box(planner.plan(black_box(&request))))
    });
}

fn cycles(c: &mut Criterion) {
    let paper = state(paper_state);
    if let Err(message) = naive_check(&paper) {
        panic!("{message}");
    }
    bench_cycle(c, "cycle_paper_us", &paper);
    let rect = state(rect_state);
    if let Err(message) = naive_check(&rect) {
        panic!("{message}");
    }
    bench_cycle(c, "cycle_paper_rect_us", &rect);
    bench_cycle(c, "cycle_dense_us", &state(dense_state));
    bench_cycle(c, "cycle_many_obstacles_us", &state(many_obstacles_state));

    let controller = match FuzzyController::new(&paper.fuzzy) {
        Ok(controller) => controller,
        Err(error) => panic!("fuzzy: {error}"),
    };
    let mut group = c.benchmark_group("naive");
    group.sample_size(20);
    group.bench_function("cycle_paper_naive_us", |b| {
        b.iter(|| {
            black_box(naive_plan(
                black_box(&paper.grid),
                paper.pose,
                paper.twist,
                paper.goal,
                paper.start_goal_m,
                &paper.params,
                &controller,
            ))
        })
    });
    group.finish();
}

fn fields(c: &mut Criterion) {
    let grid_240 = field_grid(240);
    c.bench_function("field_build_ms_240", |b| {
        b.iter(|| black_box(DistanceField::new(black_box(&grid_240))))
    });
    let mut group = c.benchmark_group("field_2000");
    group.sample_size(10);
    let mut grid = field_grid(2000);
    group.bench_function("field_build_ms_2000", |b| {
        b.iter(|| black_box(DistanceField::new(black_box(&grid))))
    });
    let mut field = DistanceField::new(&grid);
    let rect = brush_rect(&grid);
    let mut paint = true;
    group.bench_function("field_update_ms_2000", |b| {
        b.iter(|| {
            brush_stroke(&mut grid, &mut field, rect, paint);
            paint = !paint;
        })
    });
    group.finish();
}

fn fuzzy(c: &mut Criterion) {
    let controller = match FuzzyController::new(&FuzzySystem::paper()) {
        Ok(controller) => controller,
        Err(error) => panic!("fuzzy: {error}"),
    };
    let inputs = fuzzy_inputs(256);
    let mut strengths = vec![0.0; controller.rule_count()];
    let mut k = 0usize;
    c.bench_function("fuzzy_infer_ns", |b| {
        b.iter(|| {
            let (d_o, d_g) = inputs[k % inputs.len()];
            k = k.wrapping_add(1);
            black_box(controller.infer_into(black_box(d_o), black_box(d_g), &mut strengths))
        })
    });
}

fn runs(c: &mut Criterion) {
    let map = map1();
    let params = Params::paper_improved();
    let fuzzy = FuzzySystem::paper();
    let mut group = c.benchmark_group("runs");
    group.sample_size(20);
    // As in `run_benchmarks`: construction (the field of Map 1) is part of a whole run.
    group.bench_function("run_map1_ms", |b| {
        b.iter(|| {
            match Run::from_parts(
                map.grid.clone(),
                map.start,
                map.goal,
                params.clone(),
                fuzzy.clone(),
            ) {
                Ok(mut run) => black_box(run.run_to_end()),
                Err(error) => panic!("run: {error}"),
            }
        })
    });
    group.sample_size(10);
    group.bench_function("experiment_map1_ms", |b| {
        b.iter(|| {
            black_box(try_experiment_on(
                &map.grid, map.start, map.goal, &params, &fuzzy,
            ))
        })
    });
    group.finish();
}

criterion_group!(benches, cycles, fields, fuzzy, runs);
criterion_main!(benches);
