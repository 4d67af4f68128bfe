//! Every parameter of the planner and of a run, in SI units.
//!
//! Paper defaults come from Tables 2–4; what the paper leaves open (footprint, l, k, θ when
//! the fuzzy controller is off, normalisation, tolerances) has the defaults documented on
//! each field.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::robot::{Footprint, Horizon};

/// How the cost terms are scaled before weighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Normalization {
    /// Each term divided by the sum of its absolute values over the admissible candidates.
    Sum,
    /// Raw terms, with dist divided by `dist_cap_m`.
    Bounds,
}

/// How the planner treats the map's moving obstacles (no effect on a map without them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MoverPlanning {
    /// The classic DWA: each cycle sees the movers where they are now, as obstacles that do
    /// not move.
    Static,
    /// Each predicted pose at time k·dt is checked against each mover extrapolated at
    /// constant velocity from its last two observed positions (the default).
    #[default]
    Predict,
}

impl MoverPlanning {
    /// The lowercase name (`static`, `predict`).
    pub fn as_str(&self) -> &'static str {
        match self {
            MoverPlanning::Static => "static",
            MoverPlanning::Predict => "predict",
        }
    }
}

/// The paper's three improvements, as independent switches (for ablation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Improvements {
    /// Use vel' (Eq. 7) instead of vel (Eq. 6).
    pub smooth_velocity: bool,
    /// Add the goal term (Eq. 8) with weight θ.
    pub goal_term: bool,
    /// Take β, γ, θ from the fuzzy controller each cycle instead of the fixed values.
    pub fuzzy_weights: bool,
}

impl Improvements {
    /// All three on: the improved DWA of Eq. (9).
    pub const ALL: Improvements = Improvements {
        smooth_velocity: true,
        goal_term: true,
        fuzzy_weights: true,
    };
    /// All three off: the original DWA of Eq. (6).
    pub const NONE: Improvements = Improvements {
        smooth_velocity: false,
        goal_term: false,
        fuzzy_weights: false,
    };
}

impl Default for Improvements {
    fn default() -> Self {
        Self::ALL
    }
}

/// All planner and run parameters. Angles in radians, angular rates in rad/s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// Lowest linear velocity (Table 2: 0 m/s).
    pub v_min_mps: f64,
    /// Highest linear velocity (Table 2: 1.0 m/s).
    pub v_max_mps: f64,
    /// Lowest angular velocity (Table 2: −45 °/s).
    pub omega_min_radps: f64,
    /// Highest angular velocity (Table 2: 45 °/s).
    pub omega_max_radps: f64,
    /// Linear acceleration limit (Table 2: 0.2 m/s²).
    pub accel_v_mps2: f64,
    /// Angular acceleration limit (Table 2: 45 °/s²).
    pub accel_omega_radps2: f64,
    /// Linear velocity sample spacing (Table 3: 0.01 m/s).
    pub v_resolution_mps: f64,
    /// Angular velocity sample spacing (Table 3: 0.5 °/s).
    pub omega_resolution_radps: f64,
    /// Control cycle and integration step (Table 3: 0.1 s).
    pub dt_s: f64,
    /// Prediction horizon of a candidate (Table 3: 3.0 s, 30 poses).
    pub predict_time_s: f64,
    /// Disc footprint radius (default: 0.2 m; the paper gives none).
    pub robot_radius_m: f64,
    /// The robot's shape (default: the disc of `robot_radius_m`). Older
    /// files without it load as the disc.
    pub footprint: Footprint,
    /// A run has reached the goal within this distance (default: 0.25 m).
    pub goal_tolerance_m: f64,
    /// A run times out after this many cycles (default: 3000).
    pub max_steps: usize,
    /// Sensor range: the planner knows only obstacle cells seen within it. `None`: all known.
    pub sensor_range_m: Option<f64>,
    /// Heading weight, always fixed (Table 4: 0.5).
    pub alpha: f64,
    /// Clearance weight when fixed.
    pub beta: f64,
    /// Velocity weight when fixed.
    pub gamma: f64,
    /// Goal-term weight when fixed (used when the goal term is on and fuzzy weights are off).
    pub theta: f64,
    /// Velocity-change penalty l of Eq. (7), must be below 1 (default: 0.5).
    pub l_penalty: f64,
    /// Goal-term coefficient k of Eq. (8) (default: 1).
    pub k_goal: f64,
    /// The dist term saturates here (default: 2.0 m, the fuzzy d_o range).
    pub dist_cap_m: f64,
    /// Cost normalisation (default: sum).
    pub normalization: Normalization,
    /// Also require |ω| ≤ sqrt(2 c a_ω) (the paper's angular Va part; default: off).
    pub angular_admissibility: bool,
    /// The paper's improvements.
    pub improvements: Improvements,
    /// Follow a global path planned on the known grid instead of heading straight for the
    /// goal (off in the paper's presets).
    pub guided: bool,
    /// Under guidance, recover from stalls (turn, back up, replan).
    pub recovery: bool,
    /// Under guidance, how far along the path the local goal lies ahead of the robot.
    pub lookahead_m: f64,
    /// Under guidance, path steps cost more where clearance is below this.
    pub inflation_m: f64,
    /// Under guidance, the weight of the path term (0: no path term).
    pub path_weight: f64,
    /// Moving obstacles: static or predicted (default: predict).
    pub movers: MoverPlanning,
}

impl Default for Params {
    fn default() -> Self {
        Self::paper_improved()
    }
}

/// A parameter that `Params::validate` refused, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    /// The field name, as in [`Params`].
    pub parameter: &'static str,
    /// What is wrong with it.
    pub message: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}`: {}", self.parameter, self.message)
    }
}

impl std::error::Error for ParamError {}

/// The default look-ahead of the local goal under guidance.
pub const DEFAULT_LOOKAHEAD_M: f64 = 1.5;
/// The default inflation distance of the global path.
pub const DEFAULT_INFLATION_M: f64 = 0.6;
/// The default weight of the path term.
pub const DEFAULT_PATH_WEIGHT: f64 = 0.0;

/// At most this many samples per window axis, so a tiny resolution cannot exhaust memory.
pub const MAX_SAMPLES_PER_AXIS: usize = 100_000;
/// At most this many candidates per cycle.
pub const MAX_CANDIDATES: usize = 1_000_000;
/// At most this many predicted poses per candidate.
pub const MAX_PREDICT_STEPS: usize = 100_000;

impl Params {
    /// The improved DWA (Eq. 9): vel', goal term and fuzzy weights on; α = 0.5. The fixed
    /// β, γ, θ (1.0 each, the centre of the outputs' range) are used only when the fuzzy
    /// switch is turned off.
    pub fn paper_improved() -> Self {
        Self {
            v_min_mps: 0.0,
            v_max_mps: 1.0,
            omega_min_radps: (-45.0f64).to_radians(),
            omega_max_radps: 45.0f64.to_radians(),
            accel_v_mps2: 0.2,
            accel_omega_radps2: 45.0f64.to_radians(),
            v_resolution_mps: 0.01,
            omega_resolution_radps: 0.5f64.to_radians(),
            dt_s: 0.1,
            predict_time_s: 3.0,
            robot_radius_m: 0.2,
            footprint: Footprint::Disc,
            goal_tolerance_m: 0.25,
            max_steps: 3000,
            sensor_range_m: None,
            alpha: 0.5,
            beta: 1.0,
            gamma: 1.0,
            theta: 1.0,
            l_penalty: 0.5,
            k_goal: 1.0,
            dist_cap_m: 2.0,
            normalization: Normalization::Sum,
            angular_admissibility: false,
            improvements: Improvements::ALL,
            guided: false,
            recovery: true,
            lookahead_m: DEFAULT_LOOKAHEAD_M,
            inflation_m: DEFAULT_INFLATION_M,
            path_weight: DEFAULT_PATH_WEIGHT,
            movers: MoverPlanning::Predict,
        }
    }

    /// The original DWA (Eq. 6) with fixed β and γ: vel, no goal term, no fuzzy weights.
    pub fn paper_original(beta: f64, gamma: f64) -> Self {
        Self {
            beta,
            gamma,
            improvements: Improvements::NONE,
            ..Self::paper_improved()
        }
    }

    /// Number of predicted poses per candidate: `predict_time / dt`, rounded down with a
    /// tolerance so that 3.0 / 0.1 gives 30.
    pub fn predict_steps(&self) -> usize {
        let ratio = self.predict_time_s / self.dt_s;
        if ratio.is_finite() && ratio > 0.0 {
            ((ratio + 1e-9).floor() as usize).max(1)
        } else {
            1
        }
    }

    /// Checks every parameter; the error names the first one that is wrong.
    pub fn validate(&self) -> Result<(), ParamError> {
        fn err(parameter: &'static str, message: impl Into<String>) -> Result<(), ParamError> {
            Err(ParamError {
                parameter,
                message: message.into(),
            })
        }
        let finite: [(&'static str, f64); 23] = [
            ("v_min_mps", self.v_min_mps),
            ("v_max_mps", self.v_max_mps),
            ("omega_min_radps", self.omega_min_radps),
            ("omega_max_radps", self.omega_max_radps),
            ("accel_v_mps2", self.accel_v_mps2),
            ("accel_omega_radps2", self.accel_omega_radps2),
            ("v_resolution_mps", self.v_resolution_mps),
            ("omega_resolution_radps", self.omega_resolution_radps),
            ("dt_s", self.dt_s),
            ("predict_time_s", self.predict_time_s),
            ("robot_radius_m", self.robot_radius_m),
            ("goal_tolerance_m", self.goal_tolerance_m),
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("gamma", self.gamma),
            ("theta", self.theta),
            ("l_penalty", self.l_penalty),
            ("k_goal", self.k_goal),
            ("dist_cap_m", self.dist_cap_m),
            ("sensor_range_m", self.sensor_range_m.unwrap_or(1.0)),
            ("lookahead_m", self.lookahead_m),
            ("inflation_m", self.inflation_m),
            ("path_weight", self.path_weight),
        ];
        for (name, value) in finite {
            if !value.is_finite() {
                return err(name, format!("must be a finite number, got {value}"));
            }
        }
        if self.dt_s <= 0.0 {
            return err("dt_s", format!("must be positive, got {}", self.dt_s));
        }
        if self.v_resolution_mps <= 0.0 {
            return err(
                "v_resolution_mps",
                format!("must be positive, got {}", self.v_resolution_mps),
            );
        }
        if self.omega_resolution_radps <= 0.0 {
            return err(
                "omega_resolution_radps",
                format!("must be positive, got {}", self.omega_resolution_radps),
            );
        }
        if self.v_min_mps > self.v_max_mps {
            return err(
                "v_min_mps",
                format!(
                    "must not exceed v_max_mps ({} > {})",
                    self.v_min_mps, self.v_max_mps
                ),
            );
        }
        if self.omega_min_radps > self.omega_max_radps {
            return err(
                "omega_min_radps",
                format!(
                    "must not exceed omega_max_radps ({} > {})",
                    self.omega_min_radps, self.omega_max_radps
                ),
            );
        }
        if self.v_max_mps <= 0.0 {
            return err(
                "v_max_mps",
                format!(
                    "must be positive (the velocity terms divide by it), got {}",
                    self.v_max_mps
                ),
            );
        }
        if self.accel_v_mps2 < 0.0 {
            return err(
                "accel_v_mps2",
                format!("must not be negative, got {}", self.accel_v_mps2),
            );
        }
        if self.accel_omega_radps2 < 0.0 {
            return err(
                "accel_omega_radps2",
                format!("must not be negative, got {}", self.accel_omega_radps2),
            );
        }
        if self.predict_time_s < self.dt_s {
            return err(
                "predict_time_s",
                format!(
                    "must be at least dt_s ({} < {})",
                    self.predict_time_s, self.dt_s
                ),
            );
        }
        if self.predict_steps() > MAX_PREDICT_STEPS {
            return err(
                "predict_time_s",
                format!(
                    "gives more than {MAX_PREDICT_STEPS} predicted poses \
                     ({} s at dt_s {} s)",
                    self.predict_time_s, self.dt_s
                ),
            );
        }
        if self.robot_radius_m < 0.0 {
            return err(
                "robot_radius_m",
                format!("must not be negative, got {}", self.robot_radius_m),
            );
        }
        if let Err(message) = self.footprint.validate() {
            return err("footprint", message);
        }
        if self.goal_tolerance_m <= 0.0 {
            return err(
                "goal_tolerance_m",
                format!("must be positive, got {}", self.goal_tolerance_m),
            );
        }
        if self.max_steps == 0 {
            return err(
                "max_steps",
                format!("must be at least 1, got {}", self.max_steps),
            );
        }
        if let Some(range) = self.sensor_range_m {
            if range <= 0.0 {
                return err(
                    "sensor_range_m",
                    format!("must be positive when set, got {range}"),
                );
            }
        }
        for (name, weight) in [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("gamma", self.gamma),
            ("theta", self.theta),
        ] {
            if weight < 0.0 {
                return err(name, format!("weights must not be negative, got {weight}"));
            }
        }
        // Eq. (8) has k > 0: a negative k turns the goal term into "move away from the goal".
        // 0 is allowed (the term then counts for nothing, like a zero weight).
        if self.k_goal < 0.0 {
            return err(
                "k_goal",
                format!(
                    "must not be negative (a negative k rewards moving away from the goal), got {}",
                    self.k_goal
                ),
            );
        }
        if !(0.0..1.0).contains(&self.l_penalty) {
            return err(
                "l_penalty",
                format!(
                    "must be in [0, 1) (with l ≥ 1 a robot at rest never accelerates), got {}",
                    self.l_penalty
                ),
            );
        }
        if self.lookahead_m <= 0.0 {
            return err(
                "lookahead_m",
                format!("must be positive, got {}", self.lookahead_m),
            );
        }
        if self.inflation_m <= 0.0 {
            return err(
                "inflation_m",
                format!("must be positive, got {}", self.inflation_m),
            );
        }
        if self.path_weight < 0.0 {
            return err(
                "path_weight",
                format!("weights must not be negative, got {}", self.path_weight),
            );
        }
        if self.dist_cap_m <= 0.0 {
            return err(
                "dist_cap_m",
                format!("must be positive, got {}", self.dist_cap_m),
            );
        }
        let v_span = 2.0 * self.accel_v_mps2 * self.dt_s;
        let w_span = 2.0 * self.accel_omega_radps2 * self.dt_s;
        let v_samples = v_span / self.v_resolution_mps + 2.0;
        let w_samples = w_span / self.omega_resolution_radps + 2.0;
        if v_samples > MAX_SAMPLES_PER_AXIS as f64 {
            return err(
                "v_resolution_mps",
                format!(
                    "too fine: more than {MAX_SAMPLES_PER_AXIS} samples per window, got {}",
                    self.v_resolution_mps
                ),
            );
        }
        if w_samples > MAX_SAMPLES_PER_AXIS as f64 {
            return err(
                "omega_resolution_radps",
                format!(
                    "too fine: more than {MAX_SAMPLES_PER_AXIS} samples per window, got {}",
                    self.omega_resolution_radps
                ),
            );
        }
        if v_samples * w_samples > MAX_CANDIDATES as f64 {
            return err(
                "omega_resolution_radps",
                format!(
                    "together with v_resolution_mps ({}) gives more than {MAX_CANDIDATES} \
                     candidates, got {}",
                    self.v_resolution_mps, self.omega_resolution_radps
                ),
            );
        }
        Ok(())
    }
}

impl From<&Params> for Horizon {
    /// The planner's prediction: `dt_s` and [`Params::predict_steps`].
    fn from(params: &Params) -> Self {
        Horizon {
            dt_s: params.dt_s,
            steps: params.predict_steps(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_predict_thirty_poses() {
        assert_eq!(Params::paper_improved().validate(), Ok(()));
        assert_eq!(Params::paper_original(0.8, 0.3).validate(), Ok(()));
        assert_eq!(Params::paper_improved().predict_steps(), 30);
    }

    #[test]
    fn every_refusal_names_the_parameter_and_its_value() {
        let d = Params::default;
        let cases: Vec<(&str, Params, &str)> = vec![
            (
                "k_goal",
                Params {
                    k_goal: -1.0,
                    ..d()
                },
                "-1",
            ),
            (
                "k_goal",
                Params {
                    k_goal: -0.25,
                    ..d()
                },
                "-0.25",
            ),
            (
                "k_goal",
                Params {
                    k_goal: f64::NAN,
                    ..d()
                },
                "NaN",
            ),
            ("dt_s", Params { dt_s: -0.1, ..d() }, "-0.1"),
            (
                "v_resolution_mps",
                Params {
                    v_resolution_mps: -0.01,
                    ..d()
                },
                "-0.01",
            ),
            (
                "omega_resolution_radps",
                Params {
                    omega_resolution_radps: -0.5,
                    ..d()
                },
                "-0.5",
            ),
            (
                "v_min_mps",
                Params {
                    v_min_mps: 2.0,
                    ..d()
                },
                "2",
            ),
            (
                "omega_min_radps",
                Params {
                    omega_min_radps: 1.5,
                    omega_max_radps: 1.0,
                    ..d()
                },
                "1.5",
            ),
            (
                "v_max_mps",
                Params {
                    v_max_mps: -0.5,
                    v_min_mps: -1.0,
                    ..d()
                },
                "-0.5",
            ),
            (
                "accel_v_mps2",
                Params {
                    accel_v_mps2: -0.2,
                    ..d()
                },
                "-0.2",
            ),
            (
                "accel_omega_radps2",
                Params {
                    accel_omega_radps2: -0.3,
                    ..d()
                },
                "-0.3",
            ),
            (
                "predict_time_s",
                Params {
                    predict_time_s: 0.05,
                    ..d()
                },
                "0.05",
            ),
            (
                "predict_time_s",
                Params {
                    predict_time_s: 1e6,
                    ..d()
                },
                "1000000",
            ),
            (
                "robot_radius_m",
                Params {
                    robot_radius_m: -0.2,
                    ..d()
                },
                "-0.2",
            ),
            (
                "goal_tolerance_m",
                Params {
                    goal_tolerance_m: 0.0,
                    ..d()
                },
                "got 0",
            ),
            (
                "max_steps",
                Params {
                    max_steps: 0,
                    ..d()
                },
                "got 0",
            ),
            (
                "sensor_range_m",
                Params {
                    sensor_range_m: Some(-3.0),
                    ..d()
                },
                "-3",
            ),
            ("alpha", Params { alpha: -0.5, ..d() }, "-0.5"),
            ("beta", Params { beta: -0.1, ..d() }, "-0.1"),
            ("gamma", Params { gamma: -2.0, ..d() }, "-2"),
            ("theta", Params { theta: -0.7, ..d() }, "-0.7"),
            (
                "l_penalty",
                Params {
                    l_penalty: -0.1,
                    ..d()
                },
                "-0.1",
            ),
            (
                "l_penalty",
                Params {
                    l_penalty: 1.0,
                    ..d()
                },
                "got 1",
            ),
            (
                "dist_cap_m",
                Params {
                    dist_cap_m: -2.0,
                    ..d()
                },
                "-2",
            ),
            (
                "v_resolution_mps",
                Params {
                    v_resolution_mps: 1e-12,
                    ..d()
                },
                "0.000000000001",
            ),
        ];
        for (name, params, value) in cases {
            let error = params.validate().expect_err(name);
            assert_eq!(error.parameter, name, "{error}");
            let shown = error.to_string();
            assert!(shown.contains(&format!("`{name}`")), "{shown}");
            assert!(
                shown.contains(value),
                "{name}: the value {value} is shown: {shown}"
            );
        }
        // Zero is allowed for k (the goal term then counts for nothing), as for the weights.
        assert_eq!(Params { k_goal: 0.0, ..d() }.validate(), Ok(()));
        assert_eq!(Params { theta: 0.0, ..d() }.validate(), Ok(()));
    }

    #[test]
    fn bad_values_name_their_parameter() {
        let cases: Vec<(&str, Params)> = vec![
            (
                "dt_s",
                Params {
                    dt_s: 0.0,
                    ..Params::default()
                },
            ),
            (
                "v_resolution_mps",
                Params {
                    v_resolution_mps: -0.01,
                    ..Params::default()
                },
            ),
            (
                "omega_resolution_radps",
                Params {
                    omega_resolution_radps: 0.0,
                    ..Params::default()
                },
            ),
            (
                "v_min_mps",
                Params {
                    v_min_mps: 2.0,
                    ..Params::default()
                },
            ),
            (
                "alpha",
                Params {
                    alpha: f64::NAN,
                    ..Params::default()
                },
            ),
            (
                "beta",
                Params {
                    beta: f64::INFINITY,
                    ..Params::default()
                },
            ),
            (
                "predict_time_s",
                Params {
                    predict_time_s: 0.05,
                    ..Params::default()
                },
            ),
            (
                "l_penalty",
                Params {
                    l_penalty: 1.0,
                    ..Params::default()
                },
            ),
            (
                "accel_v_mps2",
                Params {
                    accel_v_mps2: -0.1,
                    ..Params::default()
                },
            ),
            (
                "accel_omega_radps2",
                Params {
                    accel_omega_radps2: -0.1,
                    ..Params::default()
                },
            ),
            (
                "sensor_range_m",
                Params {
                    sensor_range_m: Some(0.0),
                    ..Params::default()
                },
            ),
            (
                "max_steps",
                Params {
                    max_steps: 0,
                    ..Params::default()
                },
            ),
            (
                "v_resolution_mps",
                Params {
                    v_resolution_mps: 1e-12,
                    ..Params::default()
                },
            ),
        ];
        for (name, params) in cases {
            let error = params.validate().expect_err(name);
            assert_eq!(error.parameter, name, "{error}");
            assert!(error.to_string().contains(name));
        }
    }

    #[test]
    fn serde_round_trip_and_missing_fields_default() {
        let params = Params::paper_original(1.7, 0.4);
        let text = ron::to_string(&params).expect("serialise");
        let back: Params = ron::from_str(&text).expect("parse");
        assert_eq!(back, params);
        let partial: Params = ron::from_str("(beta: 0.3)").expect("partial parse");
        assert_eq!(partial.beta, 0.3);
        assert_eq!(partial.v_max_mps, 1.0);
    }
}
