//! The Wilson score interval of a success rate.

/// The normal quantile of a two-sided 95 % interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The 95 % Wilson score interval `(low, high)` of `successes` out of `trials`, within
/// [0, 1]. Unlike the normal approximation it stays inside [0, 1] and is not empty at 0 or
/// `trials` successes, which are common in planner benchmarks. `(0, 1)` for no trials.
pub fn wilson_interval(successes: usize, trials: usize) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let n = trials as f64;
    let p = successes.min(trials) as f64 / n;
    let z2 = Z_95 * Z_95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z_95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: (f64, f64), b: (f64, f64)) -> bool {
        (a.0 - b.0).abs() < 5e-5 && (a.1 - b.1).abs() < 5e-5
    }

    #[test]
    fn matches_published_values() {
        // Published values of the Wilson interval at z = 1.96, to four places.
        assert!(
            close(wilson_interval(81, 263), (0.2553, 0.3662)),
            "{:?}",
            wilson_interval(81, 263)
        );
        assert!(
            close(wilson_interval(15, 148), (0.0624, 0.1605)),
            "{:?}",
            wilson_interval(15, 148)
        );
        assert!(
            close(wilson_interval(0, 20), (0.0, 0.1611)),
            "{:?}",
            wilson_interval(0, 20)
        );
        assert!(
            close(wilson_interval(20, 20), (0.8389, 1.0)),
            "{:?}",
            wilson_interval(20, 20)
        );
        assert_eq!(wilson_interval(0, 0), (0.0, 1.0));
    }

    #[test]
    fn narrows_with_more_trials() {
        let (lo_10, hi_10) = wilson_interval(5, 10);
        let (lo_1000, hi_1000) = wilson_interval(500, 1000);
        assert!(hi_1000 - lo_1000 < hi_10 - lo_10);
        assert!(lo_10 < 0.5 && hi_10 > 0.5);
    }
}
