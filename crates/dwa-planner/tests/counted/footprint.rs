//! Footprints beyond the disc: exact polygon clearance against brute force, a
//! rectangle through a gap that only fits lengthwise, planner against the naive reference
//! with a rectangle, and the disc unchanged.

use dwa_planner::naive::{naive_footprint_clearance_m, naive_plan};
use dwa_planner::random::{fill_random, SplitMix64 as Rng};
use dwa_planner::{
    builtin_map1, DistanceField, Footprint, FootprintShape, FuzzyController, FuzzySystem, Grid,
    Map, Outcome, Params, PlanRequest, Planner, Pose, Run, Twist, World,
};

use crate::counting_alloc::allocations;

fn rect(length_m: f64, width_m: f64, center_offset_m: f64) -> Footprint {
    Footprint::Rectangle {
        length_m,
        width_m,
        center_offset_m,
    }
}

fn shape_of(fp: &Footprint) -> FootprintShape {
    fp.shape().expect("valid footprint").expect("not the disc")
}

fn random_grid(rng: &mut Rng, n: usize, resolution_m: f64, fill: f64) -> Grid {
    let mut grid = Grid::new(n, n, resolution_m, [0.5, -1.0]);
    fill_random(&mut grid, rng, fill);
    grid
}

#[test]
fn clearance_equals_brute_force_on_random_poses() {
    let mut rng = Rng(7);
    let shapes = [
        shape_of(&rect(0.5, 0.3, 0.0)),
        shape_of(&rect(0.8, 0.4, 0.25)),
        shape_of(&Footprint::Polygon {
            vertices_m: vec![
                [0.35, 0.0],
                [0.1, 0.25],
                [-0.3, 0.2],
                [-0.3, -0.2],
                [0.1, -0.25],
            ],
        }),
    ];
    let map1 = builtin_map1().grid;
    let grids = [
        map1,
        random_grid(&mut rng, 40, 0.25, 0.1),
        random_grid(&mut rng, 60, 0.1, 0.03),
    ];
    let (mut touching, mut free) = (0, 0);
    for grid in &grids {
        let field = DistanceField::new(grid);
        let [x0, y0] = grid.origin_m();
        let [x1, y1] = grid.max_corner_m();
        let mut scratch = Vec::new();
        for shape in &shapes {
            for _ in 0..300 {
                let pose = Pose::new(
                    rng.uniform(x0 - 0.2, x1 + 0.2),
                    rng.uniform(y0 - 0.2, y1 + 0.2),
                    rng.uniform(-4.0, 4.0),
                );
                let brute = naive_footprint_clearance_m(grid, shape, pose);
                let fast = shape.clearance_m(grid, &field, pose);
                assert!(
                    (fast - brute).abs() <= 1e-6,
                    "pose {pose:?}: fast {fast} brute {brute}"
                );
                for cap in [0.05, 0.3, 1.0, 2.5] {
                    let capped = shape.clearance_capped_m(grid, &field, pose, cap, &mut scratch);
                    assert!(
                        (capped - brute.min(cap)).abs() <= 1e-6,
                        "pose {pose:?} cap {cap}: {capped} vs {brute}"
                    );
                }
                if brute <= 0.0 {
                    touching += 1;
                } else {
                    free += 1;
                }
            }
        }
    }
    // Both kinds of pose were exercised.
    assert!(
        touching > 100 && free > 100,
        "{touching} touching, {free} free"
    );
}

#[test]
fn brute_force_matches_hand_computed_distances() {
    // One obstacle square [4, 5] × [2, 3] on a 10 m map; a 1 × 0.5 rectangle at (2.9, 2.5)
    // heading 0 spans x ∈ [2.4, 3.4]: 0.6 m from the square (the border is farther).
    let mut grid = Grid::new(10, 10, 1.0, [0.0, 0.0]);
    grid.set(4, 2, true);
    let shape = shape_of(&rect(1.0, 0.5, 0.0));
    let d = naive_footprint_clearance_m(&grid, &shape, Pose::new(2.9, 2.5, 0.0));
    assert!((d - 0.6).abs() < 1e-12, "{d}");
    // Turned 90°: x ∈ [2.65, 3.15], y ∈ [2, 3]: 0.85 from the square, 2 from the floor.
    let d = naive_footprint_clearance_m(
        &grid,
        &shape,
        Pose::new(2.9, 2.5, std::f64::consts::FRAC_PI_2),
    );
    assert!((d - 0.85).abs() < 1e-12, "{d}");
    // Rotation centre 0.5 ahead of the rectangle's centre: at x = 3.4 the rectangle lies
    // behind it, as in the first case (without the offset it would be 0.1 from the square).
    let shape = shape_of(&rect(1.0, 0.5, 0.5));
    let d = naive_footprint_clearance_m(&grid, &shape, Pose::new(3.4, 2.5, 0.0));
    assert!((d - 0.6).abs() < 1e-12, "{d}");
}

/// A 6 × 4 m map at 0.05 m with a wall at x ∈ [3.0, 3.2] and a gap y ∈ [1.75, 2.25]
/// (0.5 m: wider than the rectangle's 0.3 m width, narrower than its 0.6 m length).
fn gap_map() -> Map {
    let res = 0.05;
    let (w, h) = (120usize, 80usize);
    let mut grid = Grid::new(w, h, res, [0.0, 0.0]);
    for iy in 0..h {
        let yc = (iy as f64 + 0.5) * res;
        if (1.75..2.25).contains(&yc) {
            continue;
        }
        for ix in 60..64 {
            grid.set(ix, iy, true);
        }
    }
    Map {
        grid,
        start: Pose::new(1.0, 2.0, 0.0),
        goal: [5.0, 2.0],
        ..builtin_map1()
    }
}

#[test]
fn rectangle_fits_the_gap_only_lengthwise() {
    let map = gap_map();
    let field = DistanceField::new(&map.grid);
    let shape = shape_of(&rect(0.6, 0.3, 0.0));
    let in_gap = |heading: f64| shape.clearance_m(&map.grid, &field, Pose::new(3.1, 2.0, heading));
    let aligned = in_gap(0.0);
    assert!((aligned - 0.1).abs() < 1e-9, "aligned clearance {aligned}");
    assert!(in_gap(std::f64::consts::PI) > 0.0);
    assert!(in_gap(std::f64::consts::FRAC_PI_2) <= 0.0);
    assert!(in_gap(1.0) <= 0.0);
    // The brute force agrees.
    for heading in [0.0, 0.6, 1.0, std::f64::consts::FRAC_PI_2] {
        let pose = Pose::new(3.1, 2.0, heading);
        let brute = naive_footprint_clearance_m(&map.grid, &shape, pose);
        assert!((brute - shape.clearance_m(&map.grid, &field, pose)).abs() < 1e-9);
    }
    // A disc as wide as the rectangle's circumcircle cannot be there at all.
    assert!(field.distance_m(3.1, 2.0) - shape.circumradius_m() <= 0.0);
}

#[test]
fn rectangle_run_goes_through_the_gap_and_turned_start_collides() {
    let map = gap_map();
    // A 0.1 m clearance in the gap makes every DWA weighting that favours clearance stop at
    // its mouth (a local minimum of the method, not of the footprint); a velocity-heavy
    // original DWA drives through.
    let params = Params {
        footprint: rect(0.6, 0.3, 0.0),
        ..Params::paper_original(0.3, 1.0)
    };
    let mut run = Run::new(&map, params.clone(), FuzzySystem::paper()).expect("valid");
    let metrics = run.run_to_end();
    assert_eq!(metrics.outcome, Some(Outcome::Reached), "{metrics:?}");
    assert!(metrics.min_clearance_m > 0.0);
    // It went through the gap (the only way to x > 3.2).
    assert!(run
        .trail()
        .iter()
        .any(|p| (3.0..3.2).contains(&p.x) && (p.y - 2.0).abs() < 0.25));
    // Every executed pose's clearance is the exact polygon clearance, positive.
    let shape = shape_of(&params.footprint);
    for &p in run.trail() {
        assert!(shape.clearance_m(run.world_grid(), run.world_field(), p) > 0.0);
        assert_eq!(
            run.clearance_at(p),
            shape.clearance_m(run.world_grid(), run.world_field(), p)
        );
    }
    // Placed turned inside the gap, the rectangle collides at once.
    let turned = Map {
        start: Pose::new(3.1, 2.0, std::f64::consts::FRAC_PI_2),
        ..gap_map()
    };
    let mut run = Run::new(&turned, params, FuzzySystem::paper()).expect("valid");
    assert_eq!(run.run_to_end().outcome, Some(Outcome::Collided));
}

#[test]
fn planner_with_a_rectangle_agrees_with_the_naive_reference() {
    let map = builtin_map1();
    let field = DistanceField::new(&map.grid);
    let fuzzy_system = FuzzySystem::paper();
    let fuzzy = FuzzyController::new(&fuzzy_system).expect("paper fuzzy system");
    let mut rng = Rng(11);
    let mut checked = 0;
    for params in [
        Params {
            footprint: rect(0.5, 0.3, 0.1),
            ..Params::paper_improved()
        },
        Params {
            footprint: rect(0.5, 0.3, 0.0),
            ..Params::paper_original(0.8, 0.3)
        },
    ] {
        let shape = shape_of(&params.footprint);
        let mut planner = Planner::new(params.clone(), &fuzzy_system).expect("valid");
        let mut exact = Planner::new(params.clone(), &fuzzy_system).expect("valid");
        exact.set_exact_clearance(true);
        let goal = map.goal;
        for _ in 0..60 {
            let pose = Pose::new(
                rng.uniform(0.3, 11.7),
                rng.uniform(0.3, 11.7),
                rng.uniform(-3.1, 3.1),
            );
            if shape.clearance_m(&map.grid, &field, pose) <= 0.0 {
                continue;
            }
            let twist = Twist::new(rng.uniform(0.0, 1.0), rng.uniform(-0.7, 0.7));
            let req = PlanRequest {
                pose,
                twist,
                goal,
                start_goal_m: 13.45,
                world: World::new(&map.grid, &field),
            };
            let fast = planner.plan(&req);
            let full = exact.plan(&req);
            let naive = naive_plan(&map.grid, pose, twist, goal, 13.45, &params, &fuzzy);
            assert_eq!(fast.twist, naive.twist, "pose {pose:?}");
            assert_eq!(full.twist, naive.twist);
            assert!(
                (fast.clearance_m - naive_footprint_clearance_m(&map.grid, &shape, pose)).abs()
                    < 1e-9
            );
            for (c, n) in exact.candidates().iter().zip(&naive.clearances_m) {
                if !c.colliding {
                    assert!((c.clearance_m - n).abs() < 1e-6, "{} vs {n}", c.clearance_m);
                } else {
                    assert!(*n <= 0.0);
                }
            }
            for (c, &ok) in planner.candidates().iter().zip(&naive.admissible) {
                assert_eq!(c.admissible, ok);
            }
            checked += 1;
        }
    }
    assert!(checked > 40, "{checked}");
}

/// f64 bits of a Map 1 run's poses and commands, folded (FNV-1a over the bits).
fn run_digest(params: Params) -> (u64, usize) {
    let mut run = Run::new(&builtin_map1(), params, FuzzySystem::paper()).expect("valid");
    let metrics = run.run_to_end();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f64| {
        h ^= x.to_bits();
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for r in run.trace() {
        eat(r.pose.x);
        eat(r.pose.y);
        eat(r.pose.heading_rad);
        eat(r.twist.v_mps);
        eat(r.twist.omega_radps);
    }
    eat(metrics.min_clearance_m);
    eat(metrics.path_length_m);
    (h, metrics.steps)
}

#[test]
fn disc_runs_are_bit_identical_to_before_footprints() {
    // Footprint::Disc explicitly equals the default parameters, trace for trace.
    let explicit = Params {
        footprint: Footprint::Disc,
        ..Params::paper_improved()
    };
    let mut a = Run::new(&builtin_map1(), explicit, FuzzySystem::paper()).expect("valid");
    let mut b = Run::new(&builtin_map1(), Params::default(), FuzzySystem::paper()).expect("valid");
    a.run_to_end();
    b.run_to_end();
    assert_eq!(a.trace().len(), b.trace().len());
    for (x, y) in a.trace().iter().zip(b.trace()) {
        assert_eq!(x.pose.x.to_bits(), y.pose.x.to_bits());
        assert_eq!(x.pose.y.to_bits(), y.pose.y.to_bits());
        assert_eq!(x.twist.v_mps.to_bits(), y.twist.v_mps.to_bits());
        assert_eq!(x.clearance_m.to_bits(), y.clearance_m.to_bits());
    }
    // The same runs as the code before footprints existed: digests of poses, commands, min
    // clearance and path length computed with the sources of commit b5cb734 (this function
    // run there). Valid speed-ups of the planner keep its decisions, so keep these too.
    assert_eq!(
        run_digest(Params::paper_improved()),
        (11163357206806737652, 336)
    );
    assert_eq!(
        run_digest(Params::paper_original(0.8, 0.3)),
        (12182781531534802333, 737)
    );
}

#[test]
fn params_without_a_footprint_load_as_the_disc_and_bad_ones_are_refused() {
    let text = ron::to_string(&Params::default()).expect("serialise");
    let without: String = {
        let start = text.find("footprint:").expect("field present");
        let end = start + text[start..].find(',').expect("comma") + 1;
        format!("{}{}", &text[..start], &text[end..])
    };
    let loaded: Params = ron::from_str(&without).expect("loads");
    assert_eq!(loaded.footprint, Footprint::Disc);
    assert_eq!(loaded, Params::default());
    let with_rect = Params {
        footprint: rect(0.5, 0.3, 0.0),
        ..Params::default()
    };
    let text = ron::to_string(&with_rect).expect("serialise");
    assert_eq!(ron::from_str::<Params>(&text).expect("loads"), with_rect);
    let bad = Params {
        footprint: Footprint::Polygon {
            vertices_m: vec![[0.0, 0.0], [1.0, 0.0]],
        },
        ..Params::default()
    };
    let err = bad.validate().expect_err("refused");
    assert_eq!(err.parameter, "footprint");
    assert!(err.message.contains("3 vertices"), "{}", err.message);
}

#[test]
fn footprint_runs_on_map1_agree_with_the_naive_reference() {
    let map = builtin_map1();
    let fuzzy_system = FuzzySystem::paper();
    let fuzzy = FuzzyController::new(&fuzzy_system).expect("paper fuzzy system");
    for params in [
        Params {
            footprint: rect(0.5, 0.3, 0.0),
            ..Params::paper_improved()
        },
        Params {
            footprint: Footprint::Polygon {
                vertices_m: vec![[0.3, 0.0], [-0.2, 0.2], [-0.2, -0.2]],
            },
            ..Params::paper_original(0.8, 0.3)
        },
    ] {
        let shape = shape_of(&params.footprint);
        let mut run = Run::new(&map, params.clone(), fuzzy_system.clone()).expect("valid");
        let metrics = run.run_to_end();
        assert!(metrics.outcome.is_some());
        let start_goal_m = map.start.distance_to_point(map.goal);
        let mut min_clearance = f64::INFINITY;
        for (i, record) in run.trace().iter().enumerate() {
            let naive_now = naive_footprint_clearance_m(&map.grid, &shape, record.pose);
            assert!((record.clearance_m - naive_now).abs() < 1e-9, "cycle {i}");
            min_clearance = min_clearance.min(naive_now);
            if i % 10 == 0 {
                let previous = if i == 0 {
                    Twist::default()
                } else {
                    run.trace()[i - 1].twist
                };
                let naive = naive_plan(
                    &map.grid,
                    record.pose,
                    previous,
                    map.goal,
                    start_goal_m,
                    &params,
                    &fuzzy,
                );
                assert_eq!(naive.twist, record.twist, "cycle {i}");
            }
        }
        let last = *run.trail().last().expect("trail");
        min_clearance = min_clearance.min(naive_footprint_clearance_m(&map.grid, &shape, last));
        assert!((metrics.min_clearance_m - min_clearance).abs() < 1e-9);
    }
}

/// The clearance by parry2d (an independent implementation): the placed footprint as a
/// `ConvexPolygon` against every obstacle square as a `Cuboid`, and against the outside of the
/// map as four slabs (cuboids 100 m thick along each side).
fn parry_clearance_m(grid: &Grid, shape: &FootprintShape, pose: Pose) -> f64 {
    use parry2d_f64::math::{Pose as Iso, Vector};
    use parry2d_f64::query;
    use parry2d_f64::shape::{ConvexPolygon, Cuboid};

    let polygon = ConvexPolygon::from_convex_polyline(
        shape
            .vertices_m()
            .iter()
            .map(|v| Vector::new(v[0], v[1]))
            .collect(),
    )
    .expect("a valid footprint is a valid parry polygon");
    let at = Iso::new(Vector::new(pose.x, pose.y), pose.heading_rad);
    let distance = |cuboid: &Cuboid, centre: [f64; 2]| {
        let place = Iso::from_translation(Vector::new(centre[0], centre[1]));
        query::distance(&at, &polygon, &place, cuboid)
            .expect("polygon-cuboid distance is supported")
            .distance
    };
    let res = grid.resolution_m();
    let square = Cuboid::new(Vector::new(0.5 * res, 0.5 * res));
    let mut best = f64::INFINITY;
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.is_obstacle(ix, iy) {
                let [sx, sy] = grid.cell_min_corner_m(ix, iy);
                best = best.min(distance(&square, [sx + 0.5 * res, sy + 0.5 * res]));
            }
        }
    }
    let [x0, y0] = grid.origin_m();
    let [x1, y1] = grid.max_corner_m();
    let (slab, far) = (100.0, 300.0);
    let vertical = Cuboid::new(Vector::new(slab, far));
    let horizontal = Cuboid::new(Vector::new(far, slab));
    for (cuboid, centre) in [
        (&vertical, [x0 - slab, 0.5 * (y0 + y1)]),
        (&vertical, [x1 + slab, 0.5 * (y0 + y1)]),
        (&horizontal, [0.5 * (x0 + x1), y0 - slab]),
        (&horizontal, [0.5 * (x0 + x1), y1 + slab]),
    ] {
        best = best.min(distance(cuboid, centre));
    }
    best
}

/// A random convex polygon: 3 to 8 points on an ellipse at increasing angles, shifted off the
/// rotation centre.
fn random_polygon(rng: &mut Rng) -> Footprint {
    let n = 3 + (rng.next_u64() % 6) as usize;
    let (a, b) = (rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.4));
    let (dx, dy) = (rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1));
    let mut angles: Vec<f64> = (0..n)
        .map(|i| (i as f64 + rng.uniform(0.1, 0.9)) * std::f64::consts::TAU / n as f64)
        .collect();
    angles.sort_by(f64::total_cmp);
    Footprint::Polygon {
        vertices_m: angles
            .iter()
            .map(|t| [dx + a * t.cos(), dy + b * t.sin()])
            .collect(),
    }
}

#[test]
fn clearance_equals_parry2d_distance_on_random_poses_and_shapes() {
    let mut rng = Rng(0x9A77);
    let grids = [
        builtin_map1().grid,
        random_grid(&mut rng, 40, 0.25, 0.1),
        random_grid(&mut rng, 60, 0.1, 0.03),
    ];
    let (mut touching, mut free) = (0, 0);
    for grid in &grids {
        let field = DistanceField::new(grid);
        let [x0, y0] = grid.origin_m();
        let [x1, y1] = grid.max_corner_m();
        let mut scratch = Vec::new();
        for _ in 0..12 {
            let footprint = if rng.uniform(0.0, 1.0) < 0.5 {
                rect(
                    rng.uniform(0.1, 1.0),
                    rng.uniform(0.1, 0.6),
                    rng.uniform(-0.3, 0.3),
                )
            } else {
                random_polygon(&mut rng)
            };
            let shape = shape_of(&footprint);
            for _ in 0..40 {
                let pose = Pose::new(
                    rng.uniform(x0 - 0.2, x1 + 0.2),
                    rng.uniform(y0 - 0.2, y1 + 0.2),
                    rng.uniform(-4.0, 4.0),
                );
                let reference = parry_clearance_m(grid, &shape, pose);
                let fast = shape.clearance_m(grid, &field, pose);
                assert!(
                    (fast - reference).abs() <= 1e-6,
                    "{footprint:?} at {pose:?}: ours {fast}, parry2d {reference}"
                );
                let cap = rng.uniform(0.0, 1.5);
                let capped = shape.clearance_capped_m(grid, &field, pose, cap, &mut scratch);
                assert!(
                    (capped - reference.min(cap)).abs() <= 1e-6,
                    "{footprint:?} at {pose:?} cap {cap}: ours {capped}, parry2d {reference}"
                );
                if reference <= 0.0 {
                    touching += 1;
                } else {
                    free += 1;
                }
            }
        }
    }
    assert!(
        touching > 100 && free > 300,
        "{touching} touching, {free} free"
    );
}

#[test]
fn planner_on_a_fine_random_grid_agrees_with_the_naive_reference() {
    // Fine cells: several squares come near each footprint, so the rollouts' inherited square
    // lists, their directional bounds and the scan all take part.
    let mut rng = Rng(0xF1E);
    let grid = random_grid(&mut rng, 60, 0.1, 0.04);
    let field = DistanceField::new(&grid);
    let fuzzy_system = FuzzySystem::paper();
    let fuzzy = FuzzyController::new(&fuzzy_system).expect("paper fuzzy system");
    let [x0, y0] = grid.origin_m();
    let goal = [x0 + 5.5, y0 + 5.5];
    let mut checked = 0;
    for footprint in [
        rect(0.5, 0.3, 0.0),
        Footprint::Polygon {
            vertices_m: vec![
                [0.3, 0.0],
                [0.0, 0.2],
                [-0.25, 0.1],
                [-0.25, -0.1],
                [0.0, -0.2],
            ],
        },
    ] {
        let params = Params {
            footprint,
            ..Params::paper_improved()
        };
        let shape = shape_of(&params.footprint);
        let mut planner = Planner::new(params.clone(), &fuzzy_system).expect("valid");
        for _ in 0..80 {
            let pose = Pose::new(
                rng.uniform(x0 + 0.4, x0 + 5.6),
                rng.uniform(y0 + 0.4, y0 + 5.6),
                rng.uniform(-3.1, 3.1),
            );
            if shape.clearance_m(&grid, &field, pose) <= 0.0 {
                continue;
            }
            let twist = Twist::new(rng.uniform(0.0, 1.0), rng.uniform(-0.7, 0.7));
            let req = PlanRequest {
                pose,
                twist,
                goal,
                start_goal_m: 7.0,
                world: World::new(&grid, &field),
            };
            let fast = planner.plan(&req);
            let naive = naive_plan(&grid, pose, twist, goal, 7.0, &params, &fuzzy);
            assert_eq!(fast.twist, naive.twist, "pose {pose:?} twist {twist:?}");
            for (c, &ok) in planner.candidates().iter().zip(&naive.admissible) {
                assert_eq!(c.admissible, ok, "pose {pose:?}");
            }
            checked += 1;
        }
    }
    assert!(checked >= 30, "{checked} poses checked");
}

#[test]
fn footprint_planning_cycles_do_not_allocate_once_grown() {
    let map = builtin_map1();
    let fuzzy = FuzzySystem::paper();
    let params = Params {
        footprint: rect(0.5, 0.3, 0.0),
        ..Params::paper_improved()
    };
    let mut run = Run::new(&map, params.clone(), fuzzy.clone()).expect("valid");
    run.run_to_end();
    let poses: Vec<Pose> = run.trace().iter().map(|r| r.pose).collect();
    let twists: Vec<Twist> = std::iter::once(Twist::default())
        .chain(run.trace().iter().map(|r| r.twist))
        .collect();
    let field = run.field().clone();
    let grid = run.known_grid().clone();
    let mut planner = Planner::new(params, &fuzzy).expect("valid");
    let request = |i: usize| PlanRequest {
        pose: poses[i],
        twist: twists[i],
        goal: map.goal,
        start_goal_m: map.start.distance_to_point(map.goal),
        world: World::new(&grid, &field),
    };
    // Warm-up: the first cycles grow the buffers to the largest window.
    for i in 0..poses.len() {
        planner.plan(&request(i));
    }
    let before = allocations();
    for i in 0..poses.len() {
        std::hint::black_box(planner.plan(&request(i)));
    }
    let allocations = allocations() - before;
    assert!(poses.len() > 100, "{} cycles", poses.len());
    assert_eq!(
        allocations,
        0,
        "{allocations} allocations in {} cycles",
        poses.len()
    );
}
