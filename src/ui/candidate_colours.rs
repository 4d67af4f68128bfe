//! What the candidates are coloured by, on the canvas and in velocity space: the score G, or
//! one of its terms — head, dist, vel (vel'), goal, path — as the planner normalised it in
//! that cycle.
//!
//! A term's value is the cycle's recorded [`Scale`](dwa_planner::cost::Scale) applied to the
//! candidate's raw term ([`Scale::normalized`](dwa_planner::cost::Scale::normalized)), the
//! very division the score was made with, so the colours show what the weight multiplied.
//! As for the score, the colours span the values of the cycle's admissible candidates: the
//! lowest dark, the highest green. Candidates that collide or fail Va keep their own marks.

use dwa_planner::cost::Term;
use dwa_planner::{Candidate, CycleRecord, Normalization, Params};
use egui::Ui;

/// What the candidates are coloured by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ColourBy {
    /// The score G of Eq. (6) or (9) (and the path term of a guided cycle).
    #[default]
    Score,
    /// The heading term.
    Head,
    /// The dist (clearance) term.
    Dist,
    /// The velocity term: vel, or vel' with the smooth-velocity improvement.
    Vel,
    /// The goal term of Eq. (8) (only where the planner uses it).
    Goal,
    /// The path term of guided navigation (only where it has a weight).
    Path,
}

impl ColourBy {
    /// Every choice, in the order the control lists them.
    pub const ALL: [Self; 6] = [
        Self::Score,
        Self::Head,
        Self::Dist,
        Self::Vel,
        Self::Goal,
        Self::Path,
    ];

    /// The planner term this colours by (`None`: the score).
    pub fn term(self) -> Option<Term> {
        match self {
            Self::Score => None,
            Self::Head => Some(Term::Head),
            Self::Dist => Some(Term::Dist),
            Self::Vel => Some(Term::Vel),
            Self::Goal => Some(Term::Goal),
            Self::Path => Some(Term::Path),
        }
    }

    /// The term's name as the score writes it under `params` ("vel'" with the
    /// smooth-velocity improvement).
    pub fn name(self, params: &Params) -> &'static str {
        match self {
            Self::Score => "score G",
            Self::Head => "head",
            Self::Dist => "dist",
            Self::Vel if params.improvements.smooth_velocity => "vel'",
            Self::Vel => "vel",
            Self::Goal => "goal",
            Self::Path => "path",
        }
    }

    /// The control's entry: the name and the weight it carries.
    pub fn label(self, params: &Params) -> String {
        let weight = match self {
            Self::Score => return self.name(params).to_owned(),
            Self::Head => "α",
            Self::Dist => "β",
            Self::Vel => "γ",
            Self::Goal => "θ",
            Self::Path => "path weight",
        };
        format!("{} ({weight})", self.name(params))
    }

    /// Whether the planner of `params` scores with this: the goal term only with that
    /// improvement on, the path term only in guided runs that weight it.
    pub fn used_by(self, params: &Params) -> bool {
        match self {
            Self::Score | Self::Head | Self::Dist | Self::Vel => true,
            Self::Goal => params.improvements.goal_term,
            Self::Path => params.guided && params.path_weight > 0.0,
        }
    }

    /// The choices for the planner of `params`, in the control's order.
    pub fn choices(params: &Params) -> Vec<Self> {
        Self::ALL
            .into_iter()
            .filter(|c| c.used_by(params))
            .collect()
    }

    /// This choice where the planner of `params` uses it, else the score (a term the planner
    /// does not weight would colour every candidate alike).
    pub fn or_score(self, params: &Params) -> Self {
        if self.used_by(params) {
            self
        } else {
            Self::Score
        }
    }
}

/// The value candidate `c` of `record` is coloured by: its score, or its raw term divided by
/// the cycle's divisor for that term, exactly as the score used it.
pub fn colour_value(record: &CycleRecord, c: &Candidate, by: ColourBy) -> f64 {
    match by.term() {
        None => c.score,
        Some(term) => record.scale.normalized(term, c.raw(term)),
    }
}

/// The range of [`colour_value`] over the admissible candidates of `record` (`None` when no
/// candidate was captured or none is admissible).
pub fn colour_range(record: &CycleRecord, by: ColourBy) -> Option<(f64, f64)> {
    record
        .candidates
        .as_deref()?
        .iter()
        .filter(|c| c.admissible)
        .map(|c| colour_value(record, c, by))
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// `value` with about three significant digits: normalised terms under the sum
/// normalisation are small (near one over the number of admissible candidates).
pub fn fmt_value(value: f64) -> String {
    let decimals = if value.is_finite() && value != 0.0 {
        (2 - value.abs().log10().floor() as i32).clamp(3, 8) as usize
    } else {
        3
    };
    super::widgets::fmt_num(value, decimals)
}

/// The legend of a term's colours: which term, how it is normalised and the range the colours
/// span in this cycle. For the score, the velocity space's long-standing line.
pub fn legend_text(by: ColourBy, range: (f64, f64), params: &Params) -> String {
    let (lo, hi) = range;
    match by {
        ColourBy::Score => format!(
            "score G from {} (dark) to {} (green)",
            super::widgets::fmt_num(lo, 4),
            super::widgets::fmt_num(hi, 4)
        ),
        _ => format!(
            "{} normalised ({}) from {} (dark) to {} (green)",
            by.name(params),
            normalisation_text(params),
            fmt_value(lo),
            fmt_value(hi)
        ),
    }
}

/// How the planner of `params` normalises a term, in a few words.
pub fn normalisation_text(params: &Params) -> &'static str {
    match params.normalization {
        Normalization::Sum => "÷ its sum over the admissible candidates",
        Normalization::Bounds => "by its bound",
    }
}

/// The "colour by" control: a combo box of the choices the planner of `params` uses. A
/// choice the planner no longer weights (after a planner switch) falls back to the score.
/// Returns whether the choice changed.
pub fn colour_by_ui(ui: &mut Ui, by: &mut ColourBy, params: &Params) -> bool {
    let before = *by;
    *by = by.or_score(params);
    egui::ComboBox::from_label("colour by")
        .selected_text(by.label(params))
        .show_ui(ui, |ui| {
            for choice in ColourBy::choices(params) {
                ui.selectable_value(by, choice, choice.label(params));
            }
        })
        .response
        .on_hover_text(super::help::COLOUR_BY);
    *by != before
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ui::candidate_inspector::breakdown;
    use dwa_planner::{builtin_map1, FuzzySystem, Run};

    /// A run on Map 1 with capture on, `cycles` cycles in.
    fn run_with(params: Params, cycles: usize) -> Run {
        let mut run = Run::new(&builtin_map1(), params, FuzzySystem::paper()).expect("valid");
        run.set_capture_candidates(true);
        for _ in 0..cycles {
            run.step();
        }
        run
    }

    /// Every term's colour value of every admissible candidate, weighted by the cycle's
    /// weights and summed in the score's order, gives back the planner's score: bit for bit
    /// without a path term, within rounding with one (the planner divides the weighted path
    /// term, `w·p/d`). The values are the normalised terms the planner weighted.
    fn assert_terms_rebuild_the_score(run: &Run) -> usize {
        let params = run.params();
        let mut checked = 0;
        for record in run.trace() {
            let Some(candidates) = record.candidates.as_deref() else {
                continue;
            };
            let w = record.weights;
            for c in candidates.iter().filter(|c| c.admissible) {
                let v = |by| colour_value(record, c, by);
                let mut score = w.alpha * v(ColourBy::Head)
                    + w.beta * v(ColourBy::Dist)
                    + w.gamma * v(ColourBy::Vel)
                    + w.theta * v(ColourBy::Goal);
                if ColourBy::Path.used_by(params) && record.scale.path != 0.0 {
                    score += params.path_weight * v(ColourBy::Path);
                    let tolerance = 1e-14 * c.score.abs().max(1.0);
                    assert!(
                        (score - c.score).abs() <= tolerance,
                        "{score} vs {}",
                        c.score
                    );
                } else {
                    assert_eq!(score.to_bits(), c.score.to_bits(), "{score} vs {}", c.score);
                }
                assert_eq!(v(ColourBy::Score), c.score);
                checked += 1;
            }
        }
        checked
    }

    #[test]
    fn term_values_are_the_planners_normalised_terms() {
        let run = run_with(Params::paper_improved(), 60);
        assert!(assert_terms_rebuild_the_score(&run) > 1000);
        // The inspector rebuilds the divisors from the candidates: the same values.
        let record = run.trace().last().expect("cycles ran");
        let candidates = record.candidates.as_deref().expect("captured");
        let params = run.params();
        for (i, c) in candidates.iter().enumerate().filter(|(_, c)| c.admissible) {
            let b = breakdown(record, i, params).expect("breakdown");
            for (t, by) in b.terms.iter().zip(&ColourBy::ALL[1..5]) {
                let value = colour_value(record, c, *by);
                assert!(
                    (t.normalized - value).abs() <= 1e-12 * value.abs().max(1e-3),
                    "{}: {} vs {value}",
                    t.name,
                    t.normalized
                );
            }
        }
        // The terms differ from each other and from the score, so the checks above can fail.
        let values = |by| -> Vec<f64> {
            candidates
                .iter()
                .filter(|c| c.admissible)
                .map(|c| colour_value(record, c, by))
                .collect()
        };
        let all: Vec<Vec<f64>> = ColourBy::ALL[..5].iter().map(|&by| values(by)).collect();
        for a in 0..all.len() {
            for b in a + 1..all.len() {
                assert_ne!(
                    all[a],
                    all[b],
                    "{:?} and {:?}",
                    ColourBy::ALL[a],
                    ColourBy::ALL[b]
                );
            }
        }
        // Under the sum normalisation each non-negative term sums to 1 over the admissible.
        let dist_sum: f64 = values(ColourBy::Dist).iter().sum();
        assert!((dist_sum - 1.0).abs() < 1e-12, "{dist_sum}");
    }

    #[test]
    fn the_path_term_of_a_guided_run_is_normalised_too() {
        let params = Params {
            guided: true,
            path_weight: 0.5,
            ..Params::paper_improved()
        };
        let run = run_with(params, 40);
        assert!(assert_terms_rebuild_the_score(&run) > 500);
        let record = run.trace().last().expect("cycles ran");
        assert!(record.scale.path > 0.0, "the path divisor is recorded");
        let (lo, hi) = colour_range(record, ColourBy::Path).expect("admissible candidates");
        assert!(lo < hi, "path values vary: {lo} .. {hi}");
        // Without guidance the path term is 0 everywhere and not offered.
        let local = run_with(Params::paper_improved(), 5);
        let record = local.trace().last().expect("cycles ran");
        assert_eq!(colour_range(record, ColourBy::Path), Some((0.0, 0.0)));
    }

    #[test]
    fn choices_are_the_terms_the_planner_weights() {
        let improved = Params::paper_improved();
        assert_eq!(
            ColourBy::choices(&improved),
            [
                ColourBy::Score,
                ColourBy::Head,
                ColourBy::Dist,
                ColourBy::Vel,
                ColourBy::Goal
            ]
        );
        assert_eq!(ColourBy::Vel.name(&improved), "vel'");
        let original = Params::paper_original(0.8, 0.3);
        assert_eq!(
            ColourBy::choices(&original),
            [
                ColourBy::Score,
                ColourBy::Head,
                ColourBy::Dist,
                ColourBy::Vel
            ]
        );
        assert_eq!(ColourBy::Vel.name(&original), "vel");
        assert_eq!(ColourBy::Goal.or_score(&original), ColourBy::Score);
        let guided = Params {
            guided: true,
            path_weight: 1.0,
            ..original
        };
        assert!(ColourBy::choices(&guided).contains(&ColourBy::Path));
        let unweighted = Params {
            path_weight: 0.0,
            ..guided
        };
        assert!(!ColourBy::choices(&unweighted).contains(&ColourBy::Path));
    }

    #[test]
    fn values_print_with_three_significant_digits() {
        assert_eq!(fmt_value(0.010_54), "0.0105");
        assert_eq!(fmt_value(0.000_310_2), "0.000310");
        assert_eq!(fmt_value(1.5), "1.500");
        assert_eq!(fmt_value(0.0), "0.000");
        assert_eq!(fmt_value(f64::NAN), "—");
    }
}
