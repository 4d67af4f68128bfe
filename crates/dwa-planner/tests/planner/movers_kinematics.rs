//! Movers' paths in closed form (loop, back and forth, phase, polyline corners) and the
//! robot–mover clearance (parry2d, and the closed form for two discs) against a brute-force
//! sampling of both shapes' boundaries.

use std::f64::consts::{FRAC_PI_2, PI};

use super::common::Rng;
use dwa_planner::movers::RobotBody;
use dwa_planner::{Footprint, Mover, MoverShape, PathMode, Pose};

fn mover(path: &[[f64; 2]], speed_mps: f64, mode: PathMode, phase_s: f64) -> Mover {
    Mover {
        shape: MoverShape::Disc { radius_m: 0.3 },
        path: path.to_vec(),
        speed_mps,
        mode,
        phase_s,
    }
}

/// `pose_at(t)` is `(x, y, heading)` within 1e-12.
fn check(m: &Mover, t: f64, expected: (f64, f64, f64)) {
    let p = m.pose_at(t);
    let heading_error = (p.heading_rad - expected.2 + PI).rem_euclid(2.0 * PI) - PI;
    assert!(
        (p.x - expected.0).abs() < 1e-12
            && (p.y - expected.1).abs() < 1e-12
            && heading_error.abs() < 1e-12,
        "t = {t}: got ({}, {}, {}), expected {expected:?}",
        p.x,
        p.y,
        p.heading_rad
    );
}

#[test]
fn a_loop_runs_round_the_closed_polyline() {
    let square = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
    let m = mover(&square, 1.0, PathMode::Loop, 0.0);
    check(&m, 0.0, (0.0, 0.0, 0.0));
    check(&m, 1.0, (1.0, 0.0, 0.0));
    // At a corner the heading is that of the segment being entered.
    check(&m, 2.0, (2.0, 0.0, FRAC_PI_2));
    check(&m, 5.0, (1.0, 2.0, PI));
    // The closing segment from the last waypoint back to the first.
    check(&m, 7.0, (0.0, 1.0, -FRAC_PI_2));
    check(&m, 8.0, (0.0, 0.0, 0.0));
    check(&m, 8.0 * 5.0 + 3.0, (2.0, 1.0, FRAC_PI_2));
    // Before t = 0 the loop runs backwards in time.
    check(&m, -1.0, (0.0, 1.0, -FRAC_PI_2));
}

#[test]
fn back_and_forth_turns_round_at_both_ends() {
    let m = mover(&[[0.0, 0.0], [4.0, 0.0]], 2.0, PathMode::PingPong, 0.0);
    check(&m, 1.0, (2.0, 0.0, 0.0));
    check(&m, 2.0, (4.0, 0.0, PI));
    check(&m, 3.0, (2.0, 0.0, PI));
    check(&m, 4.0, (0.0, 0.0, 0.0));
    check(&m, 5.5, (3.0, 0.0, 0.0));
    check(&m, 40.0 + 3.0, (2.0, 0.0, PI));
}

#[test]
fn polyline_corners_are_followed_both_ways() {
    let l_shape = [[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]];
    let m = mover(&l_shape, 1.0, PathMode::PingPong, 0.0);
    check(&m, 2.0, (2.0, 0.0, 0.0));
    check(&m, 3.0, (3.0, 0.0, FRAC_PI_2));
    check(&m, 5.0, (3.0, 2.0, FRAC_PI_2));
    check(&m, 7.0, (3.0, 4.0, -FRAC_PI_2));
    check(&m, 9.0, (3.0, 2.0, -FRAC_PI_2));
    // Back at the corner on the way back: heading for the first waypoint.
    check(&m, 11.0, (3.0, 0.0, PI));
    check(&m, 12.0, (2.0, 0.0, PI));
    check(&m, 14.0, (0.0, 0.0, 0.0));
    let looped = mover(&l_shape, 1.0, PathMode::Loop, 0.0);
    // The closing segment runs from (3, 4) to (0, 0), 5 m long.
    check(&looped, 9.5, (1.5, 2.0, (-4.0f64).atan2(-3.0)));
}

#[test]
fn the_phase_shifts_the_path_in_time() {
    let path = [[1.0, 1.0], [5.0, 1.0], [5.0, 3.0]];
    for mode in [PathMode::Loop, PathMode::PingPong] {
        let shifted = mover(&path, 0.5, mode, 2.5);
        let plain = mover(&path, 0.5, mode, 0.0);
        for k in 0..200 {
            let t = k as f64 * 0.1;
            let (a, b) = (shifted.pose_at(t), plain.pose_at(t + 2.5));
            assert!(
                (a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12,
                "{mode:?} t = {t}: {a:?} vs {b:?}"
            );
        }
        assert_ne!(shifted.pose_at(0.0), plain.pose_at(0.0));
    }
}

#[test]
fn the_same_time_gives_the_same_bits_in_any_order() {
    let m = mover(
        &[[0.5, 0.5], [7.25, 3.0], [2.0, 9.0]],
        0.73,
        PathMode::Loop,
        1.3,
    );
    let forward: Vec<Pose> = (0..500).map(|k| m.pose_at(k as f64 * 0.1)).collect();
    for k in (0..500).rev() {
        assert_eq!(m.pose_at(k as f64 * 0.1), forward[k]);
    }
}

// --- Robot–mover clearance against brute force --------------------------------------------

/// Boundary samples of a placed convex polygon (`vertices` in order), vertices included.
fn polygon_samples(vertices: &[[f64; 2]], per_edge: usize) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for i in 0..vertices.len() {
        let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
        for s in 0..per_edge {
            let f = s as f64 / per_edge as f64;
            out.push([a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f]);
        }
    }
    out
}

fn circle_samples(centre: [f64; 2], radius: f64, count: usize) -> Vec<[f64; 2]> {
    (0..count)
        .map(|s| {
            let a = 2.0 * PI * s as f64 / count as f64;
            [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
        })
        .collect()
}

/// A placed shape for the brute force: its boundary samples and its exact boundary.
struct Placed {
    samples: Vec<[f64; 2]>,
    /// `Some(vertices)` (counter-clockwise) for a polygon, `None` for a disc.
    polygon: Option<Vec<[f64; 2]>>,
    centre: [f64; 2],
    radius: f64,
}

fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let f = (((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / (ux * ux + uy * uy)).clamp(0.0, 1.0);
    (p[0] - a[0] - f * ux).hypot(p[1] - a[1] - f * uy)
}

impl Placed {
    fn contains(&self, p: [f64; 2]) -> bool {
        match &self.polygon {
            None => (p[0] - self.centre[0]).hypot(p[1] - self.centre[1]) < self.radius,
            Some(v) => (0..v.len()).all(|i| {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0.0
            }),
        }
    }

    /// Exact distance from `p` to the boundary.
    fn boundary_distance(&self, p: [f64; 2]) -> f64 {
        match &self.polygon {
            None => ((p[0] - self.centre[0]).hypot(p[1] - self.centre[1]) - self.radius).abs(),
            Some(v) => (0..v.len())
                .map(|i| point_segment(p, v[i], v[(i + 1) % v.len()]))
                .fold(f64::INFINITY, f64::min),
        }
    }
}

fn rect_vertices(pose: Pose, length: f64, width: f64) -> Vec<[f64; 2]> {
    let (s, c) = pose.heading_rad.sin_cos();
    [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
        .iter()
        .map(|q| {
            let (x, y) = (q[0] * length, q[1] * width);
            [pose.x + c * x - s * y, pose.y + s * x + c * y]
        })
        .collect()
}

/// The least distance from a boundary sample of either shape to the other's boundary (each
/// an upper bound of the true distance, and within ~1e-8 m of it with these samples: the
/// closest pair of two polygons includes a vertex, which is sampled exactly), and whether
/// the shapes overlap (a sample of one inside the other).
fn brute_force(a: &Placed, b: &Placed) -> (f64, bool) {
    let one_way = |from: &Placed, to: &Placed| {
        from.samples
            .iter()
            .map(|&p| to.boundary_distance(p))
            .fold(f64::INFINITY, f64::min)
    };
    let overlap = a.samples.iter().any(|&p| b.contains(p))
        || b.samples.iter().any(|&p| a.contains(p))
        || a.contains(b.centre)
        || b.contains(a.centre);
    (one_way(a, b).min(one_way(b, a)), overlap)
}

fn footprints() -> Vec<(Footprint, f64)> {
    vec![
        (Footprint::Disc, 0.25),
        (
            Footprint::Rectangle {
                length_m: 0.6,
                width_m: 0.4,
                center_offset_m: 0.1,
            },
            0.2,
        ),
        (
            Footprint::Polygon {
                vertices_m: vec![
                    [0.35, 0.0],
                    [0.0, 0.25],
                    [-0.25, 0.2],
                    [-0.25, -0.2],
                    [0.0, -0.25],
                ],
            },
            0.2,
        ),
    ]
}

#[test]
fn robot_mover_clearance_matches_brute_force_sampling_for_every_pair() {
    let mut rng = Rng(0x30E5);
    let movers = [
        MoverShape::Disc { radius_m: 0.3 },
        MoverShape::Rect {
            length_m: 0.8,
            width_m: 0.35,
        },
    ];
    let (mut apart, mut touching) = (0, 0);
    for (footprint, radius) in footprints() {
        let shape = footprint.shape().expect("valid footprint");
        let body = RobotBody::new(shape.as_ref(), radius);
        for mover_shape in &movers {
            for _ in 0..25 {
                let robot = Pose::new(
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-PI, PI),
                );
                let reach = body.bounding_radius_m() + mover_shape.bounding_radius_m();
                let angle = rng.uniform(-PI, PI);
                let gap = reach * rng.uniform(0.5, 1.6);
                let mover = Pose::new(
                    robot.x + gap * angle.cos(),
                    robot.y + gap * angle.sin(),
                    rng.uniform(-PI, PI),
                );
                let build = |n: usize| {
                    let robot_placed = match &shape {
                        None => Placed {
                            samples: circle_samples([robot.x, robot.y], radius, n * 4),
                            polygon: None,
                            centre: [robot.x, robot.y],
                            radius,
                        },
                        Some(s) => {
                            let v = s.placed(robot);
                            Placed {
                                samples: polygon_samples(&v, n),
                                polygon: Some(v),
                                centre: [robot.x, robot.y],
                                radius: s.circumradius_m(),
                            }
                        }
                    };
                    let mover_placed = match *mover_shape {
                        MoverShape::Disc { radius_m } => Placed {
                            samples: circle_samples([mover.x, mover.y], radius_m, n * 4),
                            polygon: None,
                            centre: [mover.x, mover.y],
                            radius: radius_m,
                        },
                        MoverShape::Rect { length_m, width_m } => {
                            let v = rect_vertices(mover, length_m, width_m);
                            Placed {
                                samples: polygon_samples(&v, n),
                                polygon: Some(v),
                                centre: [mover.x, mover.y],
                                radius: mover_shape.bounding_radius_m(),
                            }
                        }
                    };
                    (robot_placed, mover_placed)
                };
                let (robot_placed, mover_placed) = build(4000);
                let (expected, overlap) = brute_force(&robot_placed, &mover_placed);
                let got = body.clearance_m(robot, mover_shape, mover);
                if overlap {
                    touching += 1;
                    assert!(
                        got <= 1e-9,
                        "{footprint:?} vs {mover_shape:?}: overlap, got {got}"
                    );
                } else if expected > 1e-2 {
                    apart += 1;
                    assert!(
                        (got - expected).abs() <= 1e-6,
                        "{footprint:?} at {robot:?} vs {mover_shape:?} at {mover:?}: \
                         {got} vs brute force {expected}"
                    );
                }
                // The bounded query agrees wherever the answer is below the bound.
                let bound = expected + 0.1;
                let below = body.clearance_below_m(robot, mover_shape, mover, bound);
                assert!(below == got || (below >= bound && got >= bound));
            }
        }
    }
    assert!(
        apart >= 40 && touching >= 10,
        "apart {apart}, touching {touching}"
    );
}

#[test]
fn disc_against_disc_is_the_closed_form_and_agrees_with_parry2d() {
    use parry2d_f64::math::{Pose as Iso, Vector};
    use parry2d_f64::shape::Ball;
    let body = RobotBody::new(None, 0.2);
    let mut rng = Rng(7);
    for _ in 0..200 {
        let robot = Pose::new(rng.uniform(0.0, 3.0), rng.uniform(0.0, 3.0), 0.0);
        let mover = Pose::new(rng.uniform(0.0, 3.0), rng.uniform(0.0, 3.0), 1.0);
        let r = rng.uniform(0.1, 0.5);
        let got = body.clearance_m(robot, &MoverShape::Disc { radius_m: r }, mover);
        let parry = parry2d_f64::query::distance(
            &Iso::from_translation(Vector::new(robot.x, robot.y)),
            &Ball::new(0.2),
            &Iso::from_translation(Vector::new(mover.x, mover.y)),
            &Ball::new(r),
        )
        .expect("ball-ball is supported")
        .distance;
        assert!((got.max(0.0) - parry).abs() < 1e-12, "{got} vs {parry}");
    }
}

#[test]
fn a_touch_between_two_poses_is_found_as_sampling_the_motion_finds_it() {
    let mut rng = Rng(0x0701);
    let movers = [
        MoverShape::Disc { radius_m: 0.3 },
        MoverShape::Rect {
            length_m: 0.8,
            width_m: 0.35,
        },
    ];
    let (mut touched, mut missed) = (0, 0);
    for (footprint, radius) in footprints() {
        let shape = footprint.shape().expect("valid footprint");
        let body = RobotBody::new(shape.as_ref(), radius);
        for mover_shape in &movers {
            for _ in 0..40 {
                let heading = rng.uniform(-PI, PI);
                let robot_from = Pose::new(0.0, 0.0, heading);
                let robot_to = Pose::new(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), heading);
                // A fast mover crossing near the robot, often jumping clean over it.
                let mover_heading = rng.uniform(-PI, PI);
                let offset = rng.uniform(-0.7, 0.7);
                let (c, s) = (mover_heading.cos(), mover_heading.sin());
                let mover_from =
                    Pose::new(-1.5 * c - offset * s, -1.5 * s + offset * c, mover_heading);
                let mover_to = Pose::new(1.5 * c - offset * s, 1.5 * s + offset * c, mover_heading);
                let toi = body.touches_between(
                    (robot_from, robot_to),
                    mover_shape,
                    (mover_from, mover_to),
                );
                // The same motion sampled finely (the heading held, as the query holds it).
                let mut sampled_min = f64::INFINITY;
                for k in 0..=2000 {
                    let f = k as f64 / 2000.0;
                    let lerp = |a: Pose, b: Pose| {
                        Pose::new(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.heading_rad)
                    };
                    let c = body.clearance_m(
                        lerp(robot_from, robot_to),
                        mover_shape,
                        lerp(mover_from, mover_to),
                    );
                    sampled_min = sampled_min.min(c);
                }
                if sampled_min.abs() < 1e-3 {
                    continue; // grazing: the sampling cannot decide
                }
                assert_eq!(
                    toi,
                    sampled_min <= 0.0,
                    "min sampled clearance {sampled_min}"
                );
                // Both ends are apart in most cases: only the motion finds the touch.
                if toi {
                    touched += 1;
                } else {
                    missed += 1;
                }
            }
        }
    }
    assert!(
        touched > 20 && missed > 20,
        "touched {touched}, missed {missed}"
    );
}
