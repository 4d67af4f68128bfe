//! Which planner drives the robot, and the parameters it starts from: the original DWA
//! (Eq. 6) with fixed β and γ, or the improved DWA (Eq. 9) with fuzzy weights, or with
//! weights fixed by the user.
//!
//! The command line, configuration files of batch runs and weight sweeps all name planners
//! this way, so that "original, β = 1.2" means the same parameters everywhere.

use serde::{Deserialize, Serialize};

use crate::params::Params;
use crate::run::experiment::PAPER_PAIRS;

/// The planner of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlannerKind {
    /// The paper's improved DWA, Eq. (9): vel′, the goal term and fuzzy weights.
    #[default]
    Improved,
    /// The original DWA, Eq. (6), with fixed weights.
    Original,
}

impl PlannerKind {
    /// The planner named `name` ([`PlannerKind::name`]'s spelling), if any.
    pub fn from_name(name: &str) -> Option<PlannerKind> {
        [PlannerKind::Improved, PlannerKind::Original]
            .into_iter()
            .find(|kind| kind.name() == name)
    }

    /// The name used in output, JSON and configuration files.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Improved => "improved",
            PlannerKind::Original => "original",
        }
    }
}

/// Weights the user fixes; `None` keeps the planner's own.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FixedWeights {
    /// β, the clearance weight.
    pub beta: Option<f64>,
    /// γ, the velocity weight.
    pub gamma: Option<f64>,
    /// θ, the goal-term weight (improved planner only).
    pub theta: Option<f64>,
}

impl FixedWeights {
    /// Whether any weight is fixed.
    pub fn any(&self) -> bool {
        self.beta.is_some() || self.gamma.is_some() || self.theta.is_some()
    }
}

/// A planner's starting parameters and the (β, γ) it runs with where they are fixed.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// The planner.
    pub kind: PlannerKind,
    /// Its parameters before any other change.
    pub params: Params,
    /// β and γ where they are fixed (always for the original planner), `None` where the
    /// fuzzy controller sets them.
    pub fixed_beta_gamma: Option<(f64, f64)>,
}

impl Preset {
    /// The parameters of `kind` with `fixed` weights. The original planner defaults to the
    /// paper's first pair (β = 0.8, γ = 0.3) and has no θ. Fixing any weight of the improved
    /// planner replaces its fuzzy controller (vel′ and the goal term stay on), the others
    /// keeping their fixed defaults.
    pub fn new(kind: PlannerKind, fixed: FixedWeights) -> Result<Preset, String> {
        match kind {
            PlannerKind::Original => {
                if fixed.theta.is_some() {
                    return Err(
                        "theta applies to the improved planner only (the original DWA has no goal term)"
                            .to_string(),
                    );
                }
                let (default_beta, default_gamma) = PAPER_PAIRS[0];
                let beta = fixed.beta.unwrap_or(default_beta);
                let gamma = fixed.gamma.unwrap_or(default_gamma);
                Ok(Preset {
                    kind,
                    params: Params::paper_original(beta, gamma),
                    fixed_beta_gamma: Some((beta, gamma)),
                })
            }
            PlannerKind::Improved => {
                let mut params = Params::paper_improved();
                let fixed_beta_gamma = if fixed.any() {
                    params.improvements.fuzzy_weights = false;
                    params.beta = fixed.beta.unwrap_or(params.beta);
                    params.gamma = fixed.gamma.unwrap_or(params.gamma);
                    params.theta = fixed.theta.unwrap_or(params.theta);
                    Some((params.beta, params.gamma))
                } else {
                    None
                };
                Ok(Preset {
                    kind,
                    params,
                    fixed_beta_gamma,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planners_are_found_by_their_names_only() {
        for kind in [PlannerKind::Improved, PlannerKind::Original] {
            assert_eq!(PlannerKind::from_name(kind.name()), Some(kind));
        }
        assert_eq!(PlannerKind::from_name("Improved"), None);
        assert_eq!(PlannerKind::from_name("dynamic weight"), None);
    }

    #[test]
    fn original_defaults_to_the_first_paper_pair_and_refuses_theta() {
        let preset = Preset::new(PlannerKind::Original, FixedWeights::default()).unwrap();
        assert_eq!(preset.params, Params::paper_original(0.8, 0.3));
        assert_eq!(preset.fixed_beta_gamma, Some((0.8, 0.3)));
        let theta = FixedWeights {
            theta: Some(1.0),
            ..FixedWeights::default()
        };
        assert!(Preset::new(PlannerKind::Original, theta)
            .unwrap_err()
            .contains("improved planner only"));
    }

    #[test]
    fn improved_keeps_fuzzy_weights_unless_one_is_fixed() {
        let fuzzy = Preset::new(PlannerKind::Improved, FixedWeights::default()).unwrap();
        assert_eq!(fuzzy.params, Params::paper_improved());
        assert_eq!(fuzzy.fixed_beta_gamma, None);
        let fixed = Preset::new(
            PlannerKind::Improved,
            FixedWeights {
                gamma: Some(0.4),
                ..FixedWeights::default()
            },
        )
        .unwrap();
        assert!(!fixed.params.improvements.fuzzy_weights);
        assert!(fixed.params.improvements.goal_term);
        assert_eq!(fixed.fixed_beta_gamma, Some((1.0, 0.4)));
    }
}
