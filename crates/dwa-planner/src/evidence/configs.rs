//! Named planner configurations: the RON file a batch runs every map under.
//!
//! The file is a list; each entry has a `name`, a `planner` (`"improved"` or `"original"`),
//! optionally fixed weights `beta`, `gamma`, `theta` (as the command line's `--beta` …: see
//! [`Preset::new`]) and any other field of [`Params`], which replaces the preset's value:
//!
//! ```ron
//! [
//!     (name: "improved", planner: "improved"),
//!     (name: "fixed 1.2/1.3", planner: "original", beta: 1.2, gamma: 1.3),
//!     (name: "guided", planner: "improved", guided: true),
//! ]
//! ```
//!
//! Each entry is read field by field against the list of [`Params`] fields, so an unknown
//! field or a value of the wrong type is reported at its line and column.

use std::collections::HashSet;

use serde::Deserialize;

use crate::params::{Improvements, MoverPlanning, Normalization, Params};
use crate::preset::{FixedWeights, PlannerKind, Preset};
use crate::robot::Footprint;

/// One configuration: its name and the parameters of its runs.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedConfig {
    /// The name the batch's rows and summary carry.
    pub name: String,
    /// The planner.
    pub kind: PlannerKind,
    /// β and γ where they are fixed.
    pub fixed_beta_gamma: Option<(f64, f64)>,
    /// The parameters of every run of this configuration.
    pub params: Params,
}

/// Why a configurations file was refused: the line and column where known (1-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// 1-based line, where the error has a place in the text.
    pub line: Option<usize>,
    /// 1-based column on that line.
    pub column: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl ConfigError {
    /// `file:line:column: message`, leaving out what is not known.
    pub fn describe(&self, file: &str) -> String {
        match (self.line, self.column) {
            (Some(line), Some(column)) => format!("{file}:{line}:{column}: {}", self.message),
            (Some(line), None) => format!("{file}:{line}: {}", self.message),
            _ => format!("{file}: {}", self.message),
        }
    }
}

/// Declares the overridable fields of [`Params`] once: the entry struct that reads them and
/// the function that applies them.
macro_rules! param_overrides {
    ($($field:ident: $ty:ty,)*) => {
        /// One entry of the file as written: every field optional, unknown ones refused.
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Entry {
            name: String,
            #[serde(deserialize_with = "planner_by_name")]
            planner: PlannerKind,
            #[serde(default)]
            beta: Option<f64>,
            #[serde(default)]
            gamma: Option<f64>,
            #[serde(default)]
            theta: Option<f64>,
            $(
                #[serde(default)]
                $field: Option<$ty>,
            )*
        }

        impl Entry {
            /// Replaces each field of `params` the entry names.
            fn apply_overrides(&self, params: &mut Params) {
                $(
                    if let Some(value) = &self.$field {
                        params.$field = value.clone().into();
                    }
                )*
            }
        }

        /// The [`Params`] fields an entry may set besides the weights.
        #[cfg(test)]
        const OVERRIDABLE_FIELDS: &[&str] = &[$(stringify!($field)),*];
    };
}

param_overrides! {
    v_min_mps: f64,
    v_max_mps: f64,
    omega_min_radps: f64,
    omega_max_radps: f64,
    accel_v_mps2: f64,
    accel_omega_radps2: f64,
    v_resolution_mps: f64,
    omega_resolution_radps: f64,
    dt_s: f64,
    predict_time_s: f64,
    robot_radius_m: f64,
    footprint: Footprint,
    goal_tolerance_m: f64,
    max_steps: usize,
    sensor_range_m: f64,
    alpha: f64,
    l_penalty: f64,
    k_goal: f64,
    dist_cap_m: f64,
    normalization: Normalization,
    angular_admissibility: bool,
    improvements: Improvements,
    guided: bool,
    recovery: bool,
    lookahead_m: f64,
    inflation_m: f64,
    path_weight: f64,
    movers: MoverPlanning,
}

/// `"improved"` or `"original"`, as strings (as the command line's `--planner` spells them).
fn planner_by_name<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<PlannerKind, D::Error> {
    let name = String::deserialize(deserializer)?;
    PlannerKind::from_name(&name).ok_or_else(|| {
        serde::de::Error::custom(format!(
            "planner must be \"improved\" or \"original\", got {name:?}"
        ))
    })
}

impl Entry {
    fn into_config(self) -> Result<NamedConfig, String> {
        let fixed = FixedWeights {
            beta: self.beta,
            gamma: self.gamma,
            theta: self.theta,
        };
        let preset = Preset::new(self.planner, fixed)?;
        let mut params = preset.params;
        self.apply_overrides(&mut params);
        params
            .validate()
            .map_err(|error| format!("invalid {error}"))?;
        Ok(NamedConfig {
            name: self.name,
            kind: self.planner,
            fixed_beta_gamma: preset.fixed_beta_gamma,
            params,
        })
    }
}

/// Reads a configurations file. Refuses a syntax error, an unknown field or a wrong type
/// at its line and column, and an empty list, a repeated name or invalid parameters naming
/// the entry.
pub fn parse_configs(text: &str) -> Result<Vec<NamedConfig>, ConfigError> {
    // Optional fields are written bare (`beta: 1.2`, not `beta: Some(1.2)`).
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let entries: Vec<Entry> = options.from_str(text).map_err(|error| ConfigError {
        line: Some(error.span.start.line),
        column: Some(error.span.start.col),
        message: error.code.to_string(),
    })?;
    if entries.is_empty() {
        return Err(ConfigError {
            line: None,
            column: None,
            message: "the list of configurations is empty".to_string(),
        });
    }
    let mut names = HashSet::new();
    let mut configs = Vec::with_capacity(entries.len());
    for (index, entry) in entries.into_iter().enumerate() {
        let name = entry.name.clone();
        let fail = |message: String| ConfigError {
            line: None,
            column: None,
            message: format!("configuration {} ({name:?}): {message}", index + 1),
        };
        if name.trim().is_empty() {
            return Err(fail("the name is empty".to_string()));
        }
        if !names.insert(name.clone()) {
            return Err(fail("the name is used twice".to_string()));
        }
        configs.push(entry.into_config().map_err(fail)?);
    }
    Ok(configs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_example_of_the_module() {
        let configs = parse_configs(
            r#"[
                (name: "improved", planner: "improved"),
                (name: "fixed 1.2/1.3", planner: "original", beta: 1.2, gamma: 1.3),
                (name: "guided", planner: "improved", guided: true, max_steps: 500),
            ]"#,
        )
        .unwrap();
        assert_eq!(configs.len(), 3);
        assert_eq!(configs[0].params, Params::paper_improved());
        assert_eq!(configs[0].fixed_beta_gamma, None);
        assert_eq!(configs[1].params, Params::paper_original(1.2, 1.3));
        assert_eq!(configs[1].kind, PlannerKind::Original);
        assert!(configs[2].params.guided);
        assert_eq!(configs[2].params.max_steps, 500);
    }

    #[test]
    fn every_params_field_but_the_weights_can_be_set() {
        let text = ron::to_string(&Params::paper_improved()).unwrap();
        let value: ron::Value = ron::from_str(&text).unwrap();
        let ron::Value::Map(map) = value else {
            panic!("Params did not serialise as a map: {text}");
        };
        for (key, _) in map.iter() {
            let ron::Value::String(key) = key else {
                panic!("a key is not a name: {key:?}");
            };
            if ["beta", "gamma", "theta"].contains(&key.as_str()) {
                continue;
            }
            assert!(
                OVERRIDABLE_FIELDS.contains(&key.as_str()),
                "configuration entries cannot set `{key}`"
            );
        }
    }

    #[test]
    fn unknown_fields_and_wrong_types_are_placed() {
        let error = parse_configs("[\n  (name: \"a\", planner: \"original\",\n   bta: 1.2),\n]")
            .unwrap_err();
        assert_eq!(error.line, Some(3), "{error:?}");
        assert!(error.message.contains("bta"), "{error:?}");
        let error =
            parse_configs("[(name: \"a\", planner: \"original\", beta: \"x\")]").unwrap_err();
        assert_eq!(error.line, Some(1));
        assert!(error.column.is_some());
        let error = parse_configs("[(name: \"a\", planner: \"greedy\")]").unwrap_err();
        assert!(error.message.contains("greedy"), "{error:?}");
        assert!(error
            .describe("c.ron")
            .starts_with(&format!("c.ron:1:{}: ", error.column.unwrap())));
    }

    #[test]
    fn empty_lists_repeated_names_and_invalid_params_are_refused() {
        assert!(parse_configs("[]").unwrap_err().message.contains("empty"));
        let twice = parse_configs(
            r#"[(name: "a", planner: "improved"), (name: "a", planner: "original")]"#,
        )
        .unwrap_err();
        assert!(twice.message.contains("configuration 2"), "{twice:?}");
        let invalid =
            parse_configs(r#"[(name: "a", planner: "improved", dt_s: -1.0)]"#).unwrap_err();
        assert!(invalid.message.contains("dt_s"), "{invalid:?}");
        let theta = parse_configs(r#"[(name: "a", planner: "original", theta: 1.0)]"#).unwrap_err();
        assert!(theta.message.contains("improved planner only"), "{theta:?}");
    }
}
