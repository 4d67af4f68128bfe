//! The planning cycle must not allocate once its buffers have grown: it runs every
//! control cycle, and thousands of times per experiment.
//!
//! Its own test binary, because it installs a counting global allocator.

use dwa_planner::World;
use dwa_planner::{builtin_map1, FuzzySystem, Params, PlanRequest, Planner, Run};

use crate::counting_alloc::allocations;

#[test]
fn planning_cycles_along_a_run_do_not_allocate() {
    let map = builtin_map1();
    let fuzzy = FuzzySystem::paper();
    for params in [Params::paper_improved(), Params::paper_original(0.8, 0.3)] {
        // The states of a real run, recorded first (the run itself allocates its trace).
        let mut run = Run::new(&map, params.clone(), fuzzy.clone()).expect("valid");
        run.run_to_end();
        let states: Vec<_> = run.trace().iter().map(|r| r.pose).collect();
        let twists: Vec<_> = std::iter::once(dwa_planner::Twist::default())
            .chain(run.trace().iter().map(|r| r.twist))
            .collect();
        let field = run.field().clone();
        let grid = run.known_grid().clone();
        let mut planner = Planner::new(params, &fuzzy).expect("valid");
        // Warm-up: the first cycles grow the buffers to the largest window.
        let request = |i: usize| PlanRequest {
            pose: states[i],
            twist: twists[i],
            goal: map.goal,
            start_goal_m: map.start.distance_to_point(map.goal),
            world: World::new(&grid, &field),
        };
        for i in 0..states.len() {
            planner.plan(&request(i));
        }
        let before = allocations();
        for i in 0..states.len() {
            std::hint::black_box(planner.plan(&request(i)));
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{} allocations in {} cycles",
            after - before,
            states.len()
        );
    }
}
