//! Kinematics (Eq. 1) against closed forms.

use dwa_planner::robot::{rollout, step_pose};
use dwa_planner::World;
use dwa_planner::{DistanceField, Grid, Params, Pose, Twist};

use crate::common::{planner, request};

/// Closed form of the Euler recurrence with constant (v, ω):
/// x_n = x0 + v dt Σ_{k<n} cos(θ0 + kωdt), using Σ cos(a + kd) = sin(nd/2)/sin(d/2) cos(a + (n−1)d/2).
fn euler_closed_form(p: Pose, t: Twist, dt: f64, n: usize) -> (f64, f64) {
    let d = t.omega_radps * dt;
    let nf = n as f64;
    let (sum_cos, sum_sin) = if d.abs() < 1e-15 {
        (nf * p.heading_rad.cos(), nf * p.heading_rad.sin())
    } else {
        let ratio = (nf * d / 2.0).sin() / (d / 2.0).sin();
        let mid = p.heading_rad + (nf - 1.0) * d / 2.0;
        (ratio * mid.cos(), ratio * mid.sin())
    };
    (p.x + t.v_mps * dt * sum_cos, p.y + t.v_mps * dt * sum_sin)
}

/// The exact arc of a unicycle with constant (v, ω ≠ 0) after time T.
fn exact_arc(p: Pose, t: Twist, time_s: f64) -> (f64, f64) {
    let r = t.v_mps / t.omega_radps;
    let th = p.heading_rad + t.omega_radps * time_s;
    (
        p.x + r * (th.sin() - p.heading_rad.sin()),
        p.y - r * (th.cos() - p.heading_rad.cos()),
    )
}

#[test]
fn rollout_equals_the_closed_form_of_the_euler_recurrence() {
    let params = Params::paper_improved();
    let start = Pose::new(1.0, 2.0, 18f64.to_radians());
    for &(v, w) in &[
        (0.5, 0.3),
        (1.0, -0.785),
        (0.2, 0.0),
        (0.0, 0.5),
        (0.73, 0.01),
    ] {
        let t = Twist::new(v, w);
        let poses = rollout(start, t, &params);
        assert_eq!(poses.len(), 30, "30 predicted poses, current excluded");
        for (k, pose) in poses.iter().enumerate() {
            let (x, y) = euler_closed_form(start, t, params.dt_s, k + 1);
            assert!(
                (pose.x - x).abs() < 1e-12 && (pose.y - y).abs() < 1e-12,
                "v={v} w={w} k={k}"
            );
            let heading = start.heading_rad + (k + 1) as f64 * w * params.dt_s;
            assert!((pose.heading_rad - heading).abs() < 1e-12);
        }
    }
}

#[test]
fn euler_approaches_the_exact_circle_as_dt_shrinks() {
    let start = Pose::new(0.0, 0.0, 0.3);
    let t = Twist::new(0.8, 0.6);
    let time_s = 3.0;
    let mut errors = Vec::new();
    for &dt in &[0.1, 0.01, 0.001] {
        let n = (time_s / dt + 0.5) as usize;
        let mut p = start;
        for _ in 0..n {
            p = step_pose(p, t, dt);
        }
        let (x, y) = exact_arc(start, t, time_s);
        errors.push((p.x - x).hypot(p.y - y));
    }
    // First-order method: ten times smaller steps, about ten times smaller error.
    assert!(
        errors[1] < errors[0] / 8.0 && errors[2] < errors[1] / 8.0,
        "{errors:?}"
    );
    assert!(errors[2] < 2e-3, "{errors:?}");
    assert!(
        errors[0] > 1e-3,
        "dt = 0.1 is visibly off the circle: {errors:?}"
    );
}

#[test]
fn straight_line_with_zero_omega() {
    let params = Params::paper_improved();
    let start = Pose::new(1.0, 1.0, std::f64::consts::FRAC_PI_4);
    let poses = rollout(start, Twist::new(1.0, 0.0), &params);
    let last = poses[29];
    let expected = 1.0 + 3.0 * std::f64::consts::FRAC_1_SQRT_2;
    assert!((last.x - expected).abs() < 1e-12 && (last.y - expected).abs() < 1e-12);
    assert_eq!(last.heading_rad, start.heading_rad);
}

#[test]
fn fast_planner_endpoints_match_the_reference_rollout() {
    let params = Params::paper_improved();
    let grid = Grid::new(80, 80, 0.5, [0.0, 0.0]);
    let field = DistanceField::new(&grid);
    let mut planner = planner(params.clone());
    planner.set_exact_clearance(true);
    let pose = Pose::new(20.0, 20.0, 1.0);
    let now = Twist::new(0.6, -0.2);
    planner.plan(&request(
        pose,
        now,
        [30.0, 30.0],
        14.0,
        World::new(&grid, &field),
    ));
    let candidates = planner.candidates();
    assert_eq!(candidates.len(), 95);
    for c in &candidates {
        let reference = rollout(pose, c.twist, &params)[29];
        assert!((c.endpoint.x - reference.x).abs() < 1e-12);
        assert!((c.endpoint.y - reference.y).abs() < 1e-12);
        assert_eq!(
            c.endpoint.heading_rad, reference.heading_rad,
            "headings are summed the same way"
        );
    }
}
