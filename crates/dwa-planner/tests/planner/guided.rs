//! Guided navigation: the global path against a brute-force Dijkstra, its rules (no corner
//! cutting, only enterable cells), the local goal, recovery, no_path and replanning.

use dwa_planner::guide::{GlobalPlanner, NoPath, RecoveryPhase};
use dwa_planner::random::random_grid;
use dwa_planner::{CellRect, DistanceField, FuzzySystem, Grid, Outcome, Params, Pose, Run};

/// The lattice cost of the cheapest path by plain Dijkstra over every lattice cell (an
/// O(n²) scan for the minimum, no heap, no heuristic), with the same rules as the planner.
fn brute_force_cost(
    planner: &mut GlobalPlanner,
    field: &DistanceField,
    source: usize,
    target: usize,
) -> Option<f64> {
    let (w, h, res) = planner.lattice();
    let n = w * h;
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[source] = 0.0;
    loop {
        let mut best = None;
        for i in 0..n {
            if !done[i] && dist[i].is_finite() && best.is_none_or(|b: usize| dist[i] < dist[b]) {
                best = Some(i);
            }
        }
        let u = best?;
        if u == target {
            return Some(dist[u]);
        }
        done[u] = true;
        let (ux, uy) = ((u % w) as i64, (u / w) as i64);
        let open = |p: &mut GlobalPlanner, x: i64, y: i64| {
            x >= 0
                && y >= 0
                && x < w as i64
                && y < h as i64
                && p.enterable(field, y as usize * w + x as usize)
        };
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                if dx == 0 && dy == 0 || !open(planner, ux + dx, uy + dy) {
                    continue;
                }
                if dx != 0 && dy != 0 && !(open(planner, ux + dx, uy) && open(planner, ux, uy + dy))
                {
                    continue;
                }
                let v = (uy + dy) as usize * w + (ux + dx) as usize;
                let step = if dx != 0 && dy != 0 {
                    res * std::f64::consts::SQRT_2
                } else {
                    res
                };
                let c = planner.clearance_of(field, v);
                let g = dist[u] + step * planner.cost_factor(c);
                if g < dist[v] {
                    dist[v] = g;
                }
            }
        }
    }
}

fn lattice_index(planner: &GlobalPlanner, p: [f64; 2]) -> usize {
    let (w, _, res) = planner.lattice();
    (p[1] / res).floor() as usize * w + (p[0] / res).floor() as usize
}

#[test]
fn the_global_path_is_optimal_and_keeps_the_rules() {
    let (mut compared, mut skipped) = (0, 0);
    for seed in 0..40u64 {
        let mut grid = random_grid(16, 0.25, 0.15, seed);
        // Room at both ends, so that most grids have a path to compare.
        for (cx, cy) in [(1usize, 1usize), (14, 14)] {
            for iy in cy - 1..=cy + 1 {
                for ix in cx - 1..=cx + 1 {
                    grid.set(ix, iy, false);
                }
            }
        }
        let field = DistanceField::new(&grid);
        let mut planner = GlobalPlanner::new(&grid, 0.2, 0.6);
        let (start, goal) = ([0.375, 0.375], [3.625, 3.625]);
        let result = planner.plan(&field, start, goal, 0.25);
        let source = lattice_index(&planner, start);
        let target = lattice_index(&planner, goal);
        if !planner.enterable(&field, source) || !planner.enterable(&field, target) {
            skipped += 1;
            continue;
        }
        let brute = brute_force_cost(&mut planner, &field, source, target);
        match (&result, brute) {
            (Ok(path), Some(cost)) => {
                compared += 1;
                let astar = planner.cost_to(target).expect("reached");
                assert!(
                    (astar - cost).abs() < 1e-9,
                    "seed {seed}: A* {astar} vs {cost}"
                );
                // Every cell of the chain is enterable and each step is a lattice
                // neighbour; diagonal steps have both cells beside them open.
                let (cells, _) = path.cells();
                let (w, _, _) = planner.lattice();
                for pair in cells.windows(2) {
                    let (a, b) = (pair[0] as usize, pair[1] as usize);
                    assert!(planner.enterable(&field, b), "seed {seed}: blocked cell");
                    let (dx, dy) = (
                        (b % w) as i64 - (a % w) as i64,
                        (b / w) as i64 - (a / w) as i64,
                    );
                    assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0));
                    if dx != 0 && dy != 0 {
                        let beside_x = (a as i64 + dx) as usize;
                        let beside_y = (a as i64 + dy * w as i64) as usize;
                        assert!(
                            planner.enterable(&field, beside_x)
                                && planner.enterable(&field, beside_y),
                            "seed {seed}: a corner was cut"
                        );
                    }
                }
            }
            (Err(NoPath::Unreachable), None) => {}
            (other, brute) => panic!("seed {seed}: planner {other:?}, brute force {brute:?}"),
        }
    }
    assert!(
        compared >= 10,
        "only {compared} grids had a path to compare ({skipped} with a blocked end)"
    );
}

fn guided(params: Params) -> Params {
    Params {
        guided: true,
        ..params
    }
}

/// A wall with one gap, the goal behind it.
fn wall_with_gap(gap_at_iy: usize) -> Grid {
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for iy in 0..24 {
        if iy < gap_at_iy || iy > gap_at_iy + 2 {
            grid.set(12, iy, true);
        }
    }
    grid
}

#[test]
fn a_guided_run_passes_the_u_trap_that_stops_the_local_planner() {
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for iy in 7..17 {
        grid.set(14, iy, true);
    }
    for ix in 9..15 {
        grid.set(ix, 7, true);
        grid.set(ix, 16, true);
    }
    // A U open toward the robot, the goal behind its bottom.
    let start = Pose::new(1.0, 6.0, 0.0);
    let goal = [11.0, 6.0];
    let local = Run::from_parts(
        grid.clone(),
        start,
        goal,
        Params::default(),
        FuzzySystem::paper(),
    )
    .expect("run")
    .run_to_end();
    assert_ne!(local.outcome, Some(Outcome::Reached), "{local:?}");
    let mut run = Run::from_parts(
        grid,
        start,
        goal,
        guided(Params::default()),
        FuzzySystem::paper(),
    )
    .expect("run");
    let metrics = run.run_to_end();
    assert_eq!(metrics.outcome, Some(Outcome::Reached), "{metrics:?}");
    // The local goal never moves back along one path.
    let trace = run.trace();
    let mut last_to_go = f64::INFINITY;
    for record in trace {
        let guide = record.guide.expect("guided records");
        if guide.replanned {
            last_to_go = f64::INFINITY;
        }
        assert!(guide.path_to_go_m <= last_to_go + 1e-9);
        last_to_go = guide.path_to_go_m;
    }
}

#[test]
fn no_recovery_on_an_open_map_and_recoveries_only_after_a_stall() {
    let grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    let mut run = Run::from_parts(
        grid,
        Pose::new(1.0, 1.0, 0.3),
        [11.0, 10.0],
        guided(Params::default()),
        FuzzySystem::paper(),
    )
    .expect("run");
    let metrics = run.run_to_end();
    assert_eq!(metrics.outcome, Some(Outcome::Reached));
    assert_eq!(metrics.recoveries, 0);
    assert!(run
        .trace()
        .iter()
        .all(|r| r.guide.is_some_and(|g| g.recovery == RecoveryPhase::None)));

    // Facing a wall at rest with the way out behind: the first cycles cannot make progress
    // along the path, so a recovery starts, but only after the stall time.
    let wall = wall_with_gap(20);
    let mut run = Run::from_parts(
        wall,
        Pose::new(5.5, 3.0, std::f64::consts::PI),
        [9.0, 3.0],
        guided(Params::default()),
        FuzzySystem::paper(),
    )
    .expect("run");
    let metrics = run.run_to_end();
    let first = run
        .trace()
        .iter()
        .position(|r| r.guide.is_some_and(|g| g.recovery != RecoveryPhase::None));
    if let Some(first) = first {
        assert!(
            first >= dwa_planner::guide::STALL_CYCLES,
            "recovery at cycle {first}"
        );
    }
    assert_eq!(metrics.outcome, Some(Outcome::Reached), "{metrics:?}");
}

#[test]
fn a_walled_in_goal_is_no_path() {
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for i in 16..21 {
        grid.set(i, 16, true);
        grid.set(i, 20, true);
        grid.set(16, i, true);
        grid.set(20, i, true);
    }
    let mut run = Run::from_parts(
        grid,
        Pose::new(1.0, 1.0, 0.0),
        [9.25, 9.25],
        guided(Params::default()),
        FuzzySystem::paper(),
    )
    .expect("run");
    assert_eq!(run.run_to_end().outcome, Some(Outcome::NoPath));
    assert_eq!(run.steps(), 0);
}

#[test]
fn a_sensor_reveal_that_closes_the_only_corridor_is_no_path() {
    // A solid wall across the map, unknown at first: the path is planned straight through
    // it and replanned when it comes into view; there is no way round.
    let mut grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    for iy in 0..24 {
        grid.set(12, iy, true);
    }
    let params = Params {
        sensor_range_m: Some(3.0),
        ..guided(Params::default())
    };
    let mut run = Run::from_parts(
        grid,
        Pose::new(1.0, 6.0, 0.0),
        [11.0, 6.0],
        params,
        FuzzySystem::paper(),
    )
    .expect("run");
    let metrics = run.run_to_end();
    assert_eq!(metrics.outcome, Some(Outcome::NoPath), "{metrics:?}");
    assert!(run.steps() > 0, "the wall was not known at the start");
}

#[test]
fn a_live_edit_across_the_path_replans_at_the_next_cycle() {
    let grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    let mut run = Run::from_parts(
        grid,
        Pose::new(1.0, 6.0, 0.0),
        [11.0, 6.0],
        guided(Params::default()),
        FuzzySystem::paper(),
    )
    .expect("run");
    for _ in 0..5 {
        run.step();
    }
    let before = run.guide().expect("guided").replans();
    // A wall across the straight path, with a way round above.
    run.set_cells(
        CellRect {
            min_ix: 12,
            min_iy: 0,
            max_ix: 13,
            max_iy: 18,
        },
        true,
    );
    run.step();
    let guide = run.guide().expect("guided");
    assert_eq!(guide.replans(), before + 1);
    let last = run.trace().last().expect("a cycle");
    assert!(last.guide.is_some_and(|g| g.replanned));
    // The new path goes round the wall's end.
    let path = guide.path().expect("a path");
    assert!(
        path.points().iter().any(|p| p[1] > 9.0),
        "{:?}",
        path.points()
    );
    assert_eq!(run.run_to_end().outcome, Some(Outcome::Reached));
}

#[test]
fn guidance_off_leaves_no_trace_of_it() {
    let grid = Grid::new(24, 24, 0.5, [0.0, 0.0]);
    let mut run = Run::from_parts(
        grid,
        Pose::new(1.0, 1.0, 0.3),
        [11.0, 10.0],
        Params::default(),
        FuzzySystem::paper(),
    )
    .expect("run");
    let metrics = run.run_to_end();
    assert!(run.guide().is_none());
    assert!(run.trace().iter().all(|r| r.guide.is_none()));
    assert_eq!((metrics.recoveries, metrics.replans), (0, 0));
}
