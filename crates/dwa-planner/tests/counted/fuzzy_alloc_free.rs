//! `FuzzyController::infer_into` must not allocate: it runs every control cycle.
//!
//! Its own test binary, because it installs a counting global allocator.

use dwa_planner::FuzzySystem;

use crate::counting_alloc::allocations;

#[test]
fn infer_into_does_not_allocate() {
    let controller = FuzzySystem::paper().compile().unwrap();
    let mut strengths = vec![0.0; controller.rule_count()];
    let inputs: Vec<(f64, f64)> = (0..2000)
        .map(|k| {
            let t = k as f64;
            ((t * 0.37) % 2.4 - 0.2, (t * 1.73) % 16.0 - 0.5)
        })
        .chain([(f64::NAN, f64::INFINITY), (f64::NEG_INFINITY, f64::NAN)])
        .collect();
    let mut sum = 0.0;
    let before = allocations();
    for &(d_o, d_g) in &inputs {
        let (b, g, t) = controller.infer_into(d_o, d_g, &mut strengths);
        sum += b + g + t;
    }
    let after = allocations();
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "infer_into allocated");
    // And the allocating variant does allocate (the counter works).
    let _ = controller.infer(0.5, 5.0);
    assert!(allocations() > after);
}
