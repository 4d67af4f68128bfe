//! Weight sweeps and batches: the shared sweep gives every pair exactly what its own run
//! gives, whatever the thread count, and a batch's results equal single runs.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use dwa_planner::evidence::batch::{batch_items, run_batch};
use dwa_planner::evidence::configs::parse_configs;
use dwa_planner::evidence::shard::Shard;
use dwa_planner::evidence::sweep::{run_sweep, Axis, SweepGrid};
use dwa_planner::generate::{generate_map, MapKind};
use dwa_planner::{builtin_map1, Footprint, FuzzySystem, Map, Metrics, Params, Run};

fn own_run(map: &Map, params: &Params) -> Metrics {
    Run::new(map, params.clone(), FuzzySystem::paper())
        .expect("valid parameters")
        .run_to_end()
}

fn check_sweep_equals_own_runs(maps: &[Map], base: &Params, grid: &SweepGrid, threads: usize) {
    let done = AtomicUsize::new(0);
    let seen = std::sync::Mutex::new(vec![false; maps.len() * grid.len()]);
    let on_done = |i: usize, _: &dwa_planner::evidence::batch::ItemResult| {
        done.fetch_add(1, Ordering::Relaxed);
        seen.lock().unwrap()[i] = true;
    };
    let never = AtomicBool::new(false);
    let results = run_sweep(maps, base, grid, threads, &on_done, &never).expect("not cancelled");
    assert_eq!(results.len(), maps.len() * grid.len());
    assert_eq!(
        done.load(Ordering::Relaxed),
        results.len(),
        "one progress tick per pair"
    );
    let mut outcomes = std::collections::BTreeSet::new();
    for (m, map) in maps.iter().enumerate() {
        for i in 0..grid.len() {
            let (beta, gamma) = grid.pair(i);
            let params = Params {
                beta,
                gamma,
                improvements: dwa_planner::Improvements::NONE,
                ..base.clone()
            };
            let own = own_run(map, &params);
            let shared = results[m * grid.len() + i].as_ref().expect("ran");
            assert_eq!(shared, &own, "{} at beta {beta}, gamma {gamma}", map.name);
            outcomes.insert(own.outcome.map(|o| o.as_str()));
        }
    }
    // The grids are chosen so that pairs differ: a sweep where every pair did the same
    // would not test the splitting.
    assert!(
        outcomes.len() > 1 || grid.len() == 1,
        "every pair had the same outcome: {outcomes:?}"
    );
}

#[test]
fn the_shared_sweep_of_map1_equals_each_pairs_own_run() {
    let axis = Axis::parse("0:2:0.4").unwrap();
    let grid = SweepGrid::new(axis, axis);
    let base = Params {
        max_steps: 1500,
        ..Params::paper_original(0.0, 0.0)
    };
    check_sweep_equals_own_runs(&[builtin_map1()], &base, &grid, 2);
}

#[test]
fn the_shared_sweep_holds_for_a_rectangle_with_a_sensor_range_on_one_thread() {
    let maps: Vec<Map> = (3..5)
        .map(|seed| generate_map(MapKind::Random, seed).unwrap())
        .collect();
    let grid = SweepGrid::new(
        Axis::parse("0.2:1.8:0.8").unwrap(),
        Axis::parse("0.1:1.3:0.6").unwrap(),
    );
    let base = Params {
        footprint: Footprint::Rectangle {
            length_m: 0.5,
            width_m: 0.3,
            center_offset_m: 0.0,
        },
        sensor_range_m: Some(2.0),
        max_steps: 800,
        ..Params::paper_original(0.0, 0.0)
    };
    check_sweep_equals_own_runs(&maps, &base, &grid, 1);
}

#[test]
fn a_cancelled_sweep_returns_nothing() {
    let cancel = AtomicBool::new(true);
    let grid = SweepGrid::new(Axis::PAPER, Axis::PAPER);
    let out = run_sweep(
        &[builtin_map1()],
        &Params::paper_original(0.0, 0.0),
        &grid,
        2,
        &|_, _| {},
        &cancel,
    );
    assert!(out.is_none());
}

#[test]
fn a_batch_gives_each_map_and_configuration_its_own_run() {
    let configs = parse_configs(
        r#"[(name: "improved", planner: "improved", max_steps: 700),
            (name: "fixed", planner: "original", beta: 1.2, gamma: 1.3, max_steps: 700)]"#,
    )
    .unwrap();
    let maps: Vec<Map> = (10..13)
        .map(|seed| generate_map(MapKind::Random, seed).unwrap())
        .collect();
    let items = batch_items(maps.len(), configs.len(), Shard::ALL);
    let never = AtomicBool::new(false);
    let load = |i: usize| Ok(maps[i].clone());
    let results = run_batch(&items, &configs, 2, &load, &|_, _| {}, &never).unwrap();
    for (item, result) in items.iter().zip(&results) {
        let own = own_run(&maps[item.map], &configs[item.config].params);
        assert_eq!(result.as_ref().unwrap(), &own);
    }
}
