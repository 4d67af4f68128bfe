//! Compare mode: the original DWA (Eq. 6, fixed β and γ) drives the same map
//! beside the live run (by default the improved DWA of Eq. 9), stepped in lockstep, so a
//! student sees the two robots, their trails, their plots and a Table-5-like metrics table
//! side by side while they run.
//!
//! This module holds the second run's settings and how its parameters follow from the main
//! run's; [`super::state::AppState`] builds, steps, edits and resets it with the main run.

use dwa_planner::{Improvements, MoverPlanning, Params, Run};

/// The fixed (β, γ) pairs the paper tries on its maps (Figure 5, Tables 5 and 6).
pub const PAPER_PAIRS: [(f64, f64); 5] =
    [(0.8, 0.3), (1.2, 1.3), (1.7, 0.4), (1.3, 0.5), (0.5, 0.3)];

/// β of the original planner when compare mode first opens (Figure 5b: reaches the goal).
pub const DEFAULT_BETA: f64 = 1.2;
/// γ of the original planner when compare mode first opens.
pub const DEFAULT_GAMMA: f64 = 1.3;

/// The range offered for the fixed weights (the paper's pairs lie well inside it).
pub const WEIGHT_RANGE: std::ops::RangeInclusive<f64> = 0.0..=5.0;

/// What the Compare toggle's tooltip says, in the paper's terms.
pub const HELP: &str = "Compare mode: the original DWA (Eq. 6: G = α·head + β·dist + γ·vel \
with fixed β, γ of your choice) drives the same map at the same time as the improved DWA \
(Eq. 9: vel', the goal term and fuzzy β, γ, θ). Both take one control cycle per Step, both \
restart on Reset and when the map or the parameters change, and both see painted cells. \
The canvas shows two robots and two trails, the plots overlay both runs, and the Run table \
lists both like the paper's Table 5.";

/// What the second run of compare mode is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CompareWith {
    /// The original DWA with fixed β and γ (the paper's comparison).
    #[default]
    Original,
    /// The main run's own planner with the global path switched the other way: local vs
    /// guided on the same map.
    OtherGuidance,
    /// The main run's own planner treating the map's movers the other way: static vs
    /// predict on the same map.
    OtherMovers,
}

/// Compare mode's settings and its second run.
#[derive(Debug)]
pub struct Compare {
    /// Whether compare mode is on (then `run` is `Some` unless the run could not start).
    pub enabled: bool,
    /// What the second run is.
    pub with: CompareWith,
    /// The original planner's fixed distance weight β.
    pub beta: f64,
    /// The original planner's fixed velocity weight γ.
    pub gamma: f64,
    /// The original planner's run on the app's map (`None` while compare mode is off).
    pub run: Option<Run>,
}

impl Default for Compare {
    fn default() -> Self {
        Self {
            enabled: false,
            with: CompareWith::Original,
            beta: DEFAULT_BETA,
            gamma: DEFAULT_GAMMA,
            run: None,
        }
    }
}

impl Compare {
    /// The name of the second run in legends and tables, e.g. "original β 1.2 γ 1.3".
    pub fn label(&self) -> String {
        match (self.with, &self.run) {
            (CompareWith::OtherGuidance, Some(run)) if run.params().guided => "guided".to_string(),
            (CompareWith::OtherGuidance, _) => "local".to_string(),
            (CompareWith::OtherMovers, Some(run)) => {
                format!("movers {}", run.params().movers.as_str())
            }
            (CompareWith::OtherMovers, None) => "movers".to_string(),
            (CompareWith::Original, _) => {
                format!("original β {:.1} γ {:.1}", self.beta, self.gamma)
            }
        }
    }

    /// The second run's parameters next to the main run's `main`.
    pub fn params(&self, main: &Params) -> Params {
        match self.with {
            CompareWith::Original => original_params(main, self.beta, self.gamma),
            CompareWith::OtherGuidance => Params {
                guided: !main.guided,
                ..main.clone()
            },
            CompareWith::OtherMovers => Params {
                movers: match main.movers {
                    MoverPlanning::Static => MoverPlanning::Predict,
                    MoverPlanning::Predict => MoverPlanning::Static,
                },
                ..main.clone()
            },
        }
    }
}

/// The original planner's parameters next to the main run's `main`: the robot, window,
/// sensor and stop rules are shared (same robot, same map), the cost is Eq. 6 (vel, no goal
/// term, no fuzzy weights) with the fixed `beta` and `gamma`.
pub fn original_params(main: &Params, beta: f64, gamma: f64) -> Params {
    Params {
        beta,
        gamma,
        improvements: Improvements::NONE,
        ..main.clone()
    }
}

/// The name of the main run in legends and tables: "improved" for the paper's improved
/// planner, otherwise what it is.
pub fn main_label(params: &Params) -> String {
    if params.improvements == Improvements::ALL {
        "improved".to_string()
    } else if params.improvements == Improvements::NONE {
        format!("main β {:.1} γ {:.1}", params.beta, params.gamma)
    } else {
        "main (mixed)".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn original_params_are_the_paper_preset_on_the_paper_defaults() {
        for (beta, gamma) in PAPER_PAIRS {
            let p = original_params(&Params::paper_improved(), beta, gamma);
            assert_eq!(p, Params::paper_original(beta, gamma));
            assert_eq!(p.validate(), Ok(()));
        }
    }

    #[test]
    fn original_params_share_the_robot_of_the_main_run() {
        let mut main = Params::paper_improved();
        main.v_max_mps = 0.7;
        main.sensor_range_m = Some(3.0);
        let p = original_params(&main, 0.8, 0.3);
        assert_eq!(p.v_max_mps, 0.7);
        assert_eq!(p.sensor_range_m, Some(3.0));
        assert_eq!(p.improvements, Improvements::NONE);
        assert_eq!((p.beta, p.gamma), (0.8, 0.3));
    }

    #[test]
    fn other_guidance_flips_only_the_global_path() {
        let compare = Compare {
            with: CompareWith::OtherGuidance,
            ..Compare::default()
        };
        let main = Params::paper_improved();
        let second = compare.params(&main);
        assert!(second.guided);
        assert_eq!(
            Params {
                guided: false,
                ..second.clone()
            },
            main
        );
        let guided_main = Params {
            guided: true,
            ..main
        };
        assert!(!compare.params(&guided_main).guided);
    }

    #[test]
    fn other_movers_flips_only_the_mover_planning() {
        let compare = Compare {
            with: CompareWith::OtherMovers,
            ..Compare::default()
        };
        let main = Params::paper_improved();
        assert_eq!(main.movers, MoverPlanning::Predict);
        let second = compare.params(&main);
        assert_eq!(second.movers, MoverPlanning::Static);
        assert_eq!(
            Params {
                movers: MoverPlanning::Predict,
                ..second
            },
            main
        );
    }

    #[test]
    fn labels_name_the_planners() {
        let c = Compare::default();
        assert_eq!(c.label(), "original β 1.2 γ 1.3");
        assert_eq!(main_label(&Params::paper_improved()), "improved");
        assert_eq!(
            main_label(&Params::paper_original(0.8, 0.3)),
            "main β 0.8 γ 0.3"
        );
    }
}
