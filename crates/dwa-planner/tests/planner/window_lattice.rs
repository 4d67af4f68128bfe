//! The dynamic window and its sample lattice.

use dwa_planner::window::{push_samples, sample_count};
use dwa_planner::{Params, Twist, Window};

fn counts(twist: Twist, params: &Params) -> (usize, usize) {
    let w = Window::new(twist, params);
    (w.v_samples(params).len(), w.omega_samples(params).len())
}

#[test]
fn paper_window_has_95_candidates_mid_range() {
    let params = Params::paper_improved();
    assert_eq!(counts(Twist::new(0.5, 0.0), &params), (5, 19));
    assert_eq!(counts(Twist::new(0.37, 0.2), &params), (5, 19));
}

#[test]
fn window_is_clipped_at_the_limits() {
    let params = Params::paper_improved();
    // At rest: v in [0, 0.02] gives 3 samples.
    assert_eq!(counts(Twist::new(0.0, 0.0), &params), (3, 19));
    // At v_max: [0.98, 1.0] gives 3; at ω_max: [40.5°, 45°] gives 10.
    assert_eq!(
        counts(Twist::new(1.0, 45f64.to_radians()), &params),
        (3, 10)
    );
    assert_eq!(
        counts(Twist::new(0.01, (-44.0f64).to_radians()), &params),
        (4, 12)
    );
    let w = Window::new(Twist::new(1.0, 45f64.to_radians()), &params);
    assert_eq!(w.v_hi, 1.0);
    assert_eq!(w.omega_hi, 45f64.to_radians());
    assert!((w.v_lo - 0.98).abs() < 1e-12);
}

#[test]
fn dense_window_has_about_3700_candidates() {
    let params = Params {
        v_resolution_mps: 0.001,
        omega_resolution_radps: 0.1f64.to_radians(),
        ..Params::paper_improved()
    };
    let (nv, nw) = counts(Twist::new(0.5, 0.0), &params);
    assert_eq!((nv, nw), (41, 91));
}

#[test]
fn lattice_starts_at_lo_ends_at_hi_and_is_evenly_spaced() {
    let mut s = Vec::new();
    push_samples(0.1, 0.35, 0.1, &mut s);
    assert_eq!(s.len(), 4);
    assert_eq!(s[0], 0.1);
    assert_eq!(*s.last().expect("non-empty"), 0.35);
    assert!((s[1] - 0.2).abs() < 1e-15 && (s[2] - 0.3).abs() < 1e-15);
    assert_eq!(sample_count(0.1, 0.35, 0.1), 4);
    // A sample within the tolerance of hi is replaced by hi itself, not duplicated.
    let mut t = Vec::new();
    push_samples(0.0, 0.3, 0.1, &mut t);
    assert_eq!(t.len(), 4, "{t:?}");
    // lo == hi: one sample.
    let mut u = Vec::new();
    push_samples(0.5, 0.5, 0.01, &mut u);
    assert_eq!(u, vec![0.5]);
}

#[test]
fn window_is_vs_intersect_vd() {
    let params = Params::paper_improved();
    let w = Window::new(Twist::new(0.5, 0.1), &params);
    assert!((w.v_lo - 0.48).abs() < 1e-12 && (w.v_hi - 0.52).abs() < 1e-12);
    let dw = 45f64.to_radians() * 0.1;
    assert!((w.omega_lo - (0.1 - dw)).abs() < 1e-12);
    assert!((w.omega_hi - (0.1 + dw)).abs() < 1e-12);
    assert!(w.contains(Twist::new(0.5, 0.1)));
    assert!(!w.contains(Twist::new(0.53, 0.1)));
}

#[test]
fn brake_moves_toward_zero_as_hard_as_vd_allows() {
    let params = Params::paper_improved();
    let w = Window::new(Twist::new(0.5, 0.1), &params);
    let b = w.brake();
    assert!((b.v_mps - 0.48).abs() < 1e-12);
    assert!((b.omega_radps - (0.1 - 45f64.to_radians() * 0.1)).abs() < 1e-12);
    let slow = Window::new(Twist::new(0.01, -0.05), &params).brake();
    assert_eq!(slow, Twist::new(0.0, 0.0));
}

#[test]
fn velocity_outside_the_limits_moves_back_toward_them() {
    let params = Params {
        v_min_mps: 0.5,
        ..Params::paper_improved()
    };
    let w = Window::new(Twist::new(0.0, 0.0), &params);
    assert!((w.v_lo - 0.02).abs() < 1e-12 && w.v_lo == w.v_hi, "{w:?}");
}
