//! The Mamdani fuzzy weight controller of the paper's Section 3.2 and Table 1.
//!
//! Two inputs, d_o (clearance to the nearest obstacle, m) and d_g (distance to the goal, m),
//! give three cost weights, β (dist), γ (velocity) and θ (goal), once per control cycle.
//!
//! The controller is *data* ([`FuzzySystem`]: ranges, triangular sets, rules, all with string
//! labels so that the app can edit them, stored as RON) and a compiled, read-only form
//! ([`FuzzyController`]) that is built once and does the per-cycle inference without allocating.
//!
//! # Semantics
//! - Membership functions are triangles `(a, b, c)` with `a ≤ b ≤ c` and `a < c`. `a == b` makes
//!   a left shoulder (membership 1 for every `x ≤ b`), `b == c` a right shoulder (1 for every
//!   `x ≥ b`). See [`FuzzySet::membership`].
//! - Inputs are clamped to their ranges. NaN inputs are read as the *lower* end of the range
//!   (the cautious reading: close to an obstacle, close to the goal); ±∞ clamp to the nearer end.
//! - Rule strength = min of the two input memberships; implication clips the output set at that
//!   strength (min); aggregation is max; defuzzification is the centroid of the aggregated
//!   curve over the output's range, computed exactly (the curve is piecewise linear, so it is
//!   integrated piece by piece between its breakpoints, not sampled).
//! - When no rule fires (the aggregated curve is zero everywhere), an output is the midpoint of
//!   its range.
//!
//! Architecture invariant: this module knows nothing of the planner; it maps two numbers to
//! three numbers.

mod engine;
mod fll;
#[cfg(test)]
mod tests;

pub use engine::{FuzzyController, FuzzyOutput};

use serde::{Deserialize, Serialize};
use std::fmt;

/// At most this many sets per variable. It bounds the fixed-size scratch arrays that keep
/// inference allocation-free; the paper needs 5.
pub const MAX_SETS_PER_VARIABLE: usize = 9;

/// The RON text of the paper's controller, compiled into the crate.
pub const PAPER_RON: &str = include_str!("../../../../assets/fuzzy-paper.ron");

/// One triangular fuzzy set of a variable: `label` and the triangle `(a, b, c)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzySet {
    /// Linguistic label used by the rules ("C", "XS", ...): letters, digits and `_`.
    pub label: String,
    /// Left foot of the triangle (membership 0 here unless `a == b`).
    pub a: f64,
    /// Peak (membership 1).
    pub b: f64,
    /// Right foot (membership 0 here unless `b == c`).
    pub c: f64,
}

impl FuzzySet {
    /// A set from its label and triangle.
    pub fn new(label: &str, a: f64, b: f64, c: f64) -> Self {
        Self {
            label: label.to_string(),
            a,
            b,
            c,
        }
    }

    /// Membership of `x` in this set, in [0, 1].
    ///
    /// Left of `a`: 0, or 1 when `a == b` (left shoulder). Right of `c`: 0, or 1 when `b == c`
    /// (right shoulder). Linear in between with the peak 1 at `b`. NaN gives 0.
    pub fn membership(&self, x: f64) -> f64 {
        triangle_membership(self.a, self.b, self.c, x)
    }

    /// True when the set is a left shoulder (`a == b`).
    pub fn is_left_shoulder(&self) -> bool {
        self.a == self.b
    }

    /// True when the set is a right shoulder (`b == c`).
    pub fn is_right_shoulder(&self) -> bool {
        self.b == self.c
    }
}

/// The membership function shared by the data model and the compiled controller.
#[inline]
pub(crate) fn triangle_membership(a: f64, b: f64, c: f64, x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else if x < b {
        if a == b {
            1.0
        } else if x <= a {
            0.0
        } else {
            (x - a) / (b - a)
        }
    } else if x > b {
        if b == c {
            1.0
        } else if x >= c {
            0.0
        } else {
            (c - x) / (c - b)
        }
    } else {
        1.0
    }
}

/// A linguistic variable: its name, unit, range and sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyVariable {
    /// Name shown in the UI and written to `.fll` ("d_o", "beta", ...): letters, digits, `_`.
    pub name: String,
    /// Unit shown in the UI ("m" for the inputs, empty for the weights).
    #[serde(default)]
    pub unit: String,
    /// Lower end of the range.
    pub min: f64,
    /// Upper end of the range.
    pub max: f64,
    /// The sets, in the order they are drawn.
    pub sets: Vec<FuzzySet>,
}

impl FuzzyVariable {
    /// A variable from its parts.
    pub fn new(name: &str, unit: &str, min: f64, max: f64, sets: Vec<FuzzySet>) -> Self {
        Self {
            name: name.to_string(),
            unit: unit.to_string(),
            min,
            max,
            sets,
        }
    }

    /// Index of the set with this label.
    pub fn set_index(&self, label: &str) -> Option<usize> {
        self.sets.iter().position(|s| s.label == label)
    }

    /// Membership of `x` in the set with index `set` (0 when there is no such set).
    pub fn membership(&self, set: usize, x: f64) -> f64 {
        self.sets.get(set).map_or(0.0, |s| s.membership(x))
    }

    /// Midpoint of the range: the output when no rule fires.
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.min + self.max)
    }

    /// `x` clamped to the range; NaN becomes `min` (see the module docs).
    pub fn clamp(&self, x: f64) -> f64 {
        if x.is_nan() {
            self.min
        } else {
            x.clamp(self.min, self.max)
        }
    }
}

/// One rule of Table 1: `if d_o is D_O and d_g is D_G then β is BETA, γ is GAMMA, θ is THETA`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyRule {
    /// Label of a set of d_o.
    pub d_o: String,
    /// Label of a set of d_g.
    pub d_g: String,
    /// Label of a set of β.
    pub beta: String,
    /// Label of a set of γ.
    pub gamma: String,
    /// Label of a set of θ.
    pub theta: String,
}

impl FuzzyRule {
    /// A rule from its five labels, in Table 1's column order (d_o, d_g, β, γ, θ).
    pub fn new(d_o: &str, d_g: &str, beta: &str, gamma: &str, theta: &str) -> Self {
        Self {
            d_o: d_o.to_string(),
            d_g: d_g.to_string(),
            beta: beta.to_string(),
            gamma: gamma.to_string(),
            theta: theta.to_string(),
        }
    }

    /// The label this rule uses for variable `var`.
    pub fn label(&self, var: VarId) -> &str {
        match var {
            VarId::DO => &self.d_o,
            VarId::DG => &self.d_g,
            VarId::Beta => &self.beta,
            VarId::Gamma => &self.gamma,
            VarId::Theta => &self.theta,
        }
    }
}

/// Which of the five variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum VarId {
    /// Input: clearance to the nearest obstacle, m.
    DO,
    /// Input: distance to the goal, m.
    DG,
    /// Output: weight of the dist term.
    Beta,
    /// Output: weight of the velocity term.
    Gamma,
    /// Output: weight of the goal term.
    Theta,
}

impl VarId {
    /// All five, inputs first, in Table 1's column order.
    pub const ALL: [VarId; 5] = [
        VarId::DO,
        VarId::DG,
        VarId::Beta,
        VarId::Gamma,
        VarId::Theta,
    ];

    /// The field name used in the RON file and in messages.
    pub fn key(self) -> &'static str {
        match self {
            VarId::DO => "d_o",
            VarId::DG => "d_g",
            VarId::Beta => "beta",
            VarId::Gamma => "gamma",
            VarId::Theta => "theta",
        }
    }
}

/// Which of the three outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum OutputId {
    /// Weight of the dist term.
    Beta,
    /// Weight of the velocity term.
    Gamma,
    /// Weight of the goal term.
    Theta,
}

impl OutputId {
    /// All three, in Table 1's column order.
    pub const ALL: [OutputId; 3] = [OutputId::Beta, OutputId::Gamma, OutputId::Theta];

    /// The same variable as a [`VarId`].
    pub fn var(self) -> VarId {
        match self {
            OutputId::Beta => VarId::Beta,
            OutputId::Gamma => VarId::Gamma,
            OutputId::Theta => VarId::Theta,
        }
    }

    /// Position in `ALL` (0, 1, 2).
    pub fn index(self) -> usize {
        match self {
            OutputId::Beta => 0,
            OutputId::Gamma => 1,
            OutputId::Theta => 2,
        }
    }
}

/// Why a fuzzy system is not valid: where (`"gamma.sets[2]"`, `"rules[4].d_g"`) and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FuzzyError {
    /// The place in the data, as a path of field names.
    pub location: String,
    /// What is wrong, in words.
    pub message: String,
}

impl FuzzyError {
    fn new(location: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            location: location.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for FuzzyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.location.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.location, self.message)
        }
    }
}

impl std::error::Error for FuzzyError {}

/// The whole fuzzy weight controller as editable data (serde, RON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzySystem {
    /// Human-readable name ("Paper (Section 3.2, Table 1)").
    pub name: String,
    /// Input: clearance to the nearest obstacle (paper: [0, 2] m, C M F).
    pub d_o: FuzzyVariable,
    /// Input: distance to the goal (paper: [0, 15] m, C M F).
    pub d_g: FuzzyVariable,
    /// Output: β, weight of dist (paper: [0, 2], S M L).
    pub beta: FuzzyVariable,
    /// Output: γ, weight of vel (paper: [0, 2], XS S M L XL).
    pub gamma: FuzzyVariable,
    /// Output: θ, weight of goal (paper: [0, 2], S M L).
    pub theta: FuzzyVariable,
    /// The rules (paper: Table 1, 9 rules).
    pub rules: Vec<FuzzyRule>,
}

impl FuzzySystem {
    /// The paper's controller: the parse of `assets/fuzzy-paper.ron`.
    ///
    /// A unit test checks that the file parses, validates and equals a system built in code,
    /// so this cannot fail at run time.
    pub fn paper() -> Self {
        match Self::from_ron_str(PAPER_RON) {
            Ok(system) => system,
            // Internal invariant: the embedded asset is covered by a test.
            Err(e) => panic!("assets/fuzzy-paper.ron is broken: {e}"),
        }
    }

    /// Parses a RON fuzzy system and validates it. The message names the line and column
    /// of a syntax error, or the place of a validation error.
    pub fn from_ron_str(text: &str) -> Result<Self, String> {
        let system: FuzzySystem =
            ron::from_str(text).map_err(|e| format!("fuzzy system RON: {e}"))?;
        system
            .validate()
            .map_err(|e| format!("fuzzy system: {e}"))?;
        Ok(system)
    }

    /// The system as pretty RON that [`FuzzySystem::from_ron_str`] reads back to an equal value.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(3);
        match ron::ser::to_string_pretty(self, config) {
            Ok(text) => text,
            // Internal invariant: plain structs of strings, floats and vectors always serialise.
            Err(e) => panic!("serialising a fuzzy system to RON failed: {e}"),
        }
    }

    /// The variable `var`.
    pub fn variable(&self, var: VarId) -> &FuzzyVariable {
        match var {
            VarId::DO => &self.d_o,
            VarId::DG => &self.d_g,
            VarId::Beta => &self.beta,
            VarId::Gamma => &self.gamma,
            VarId::Theta => &self.theta,
        }
    }

    /// The variable `var`, for editing.
    pub fn variable_mut(&mut self, var: VarId) -> &mut FuzzyVariable {
        match var {
            VarId::DO => &mut self.d_o,
            VarId::DG => &mut self.d_g,
            VarId::Beta => &mut self.beta,
            VarId::Gamma => &mut self.gamma,
            VarId::Theta => &mut self.theta,
        }
    }

    /// Membership of `x` in the set `label` of variable `var` (`None` for an unknown label).
    /// For drawing; `x` is not clamped (shoulders stay at 1 beyond the range).
    pub fn membership(&self, var: VarId, label: &str, x: f64) -> Option<f64> {
        let v = self.variable(var);
        v.set_index(label).map(|i| v.membership(i, x))
    }

    /// Number of rules.
    pub fn rule_count(&self) -> usize {
        self.rules.len()
    }

    /// Rule `i` in words with the variables' names, e.g.
    /// `if d_o is C and d_g is C then beta is M and gamma is XS and theta is L` (the `.fll` form).
    pub fn rule_text(&self, i: usize) -> Option<String> {
        let r = self.rules.get(i)?;
        Some(format!(
            "if {} is {} and {} is {} then {} is {} and {} is {} and {} is {}",
            self.d_o.name,
            r.d_o,
            self.d_g.name,
            r.d_g,
            self.beta.name,
            r.beta,
            self.gamma.name,
            r.gamma,
            self.theta.name,
            r.theta
        ))
    }

    /// Checks everything inference relies on, and returns the first problem found:
    /// names and labels are identifiers (letters, digits, `_`; needed for `.fll`), variable
    /// names and set labels are unique, ranges are finite with `min < max`, each variable has
    /// 1 to [`MAX_SETS_PER_VARIABLE`] sets, each triangle is finite with `a ≤ b ≤ c`, `a < c`
    /// and lies within its range, there is at least one rule and every rule label exists.
    pub fn validate(&self) -> Result<(), FuzzyError> {
        for (n, var) in VarId::ALL.iter().enumerate() {
            let v = self.variable(*var);
            validate_variable(var.key(), v)?;
            for other in &VarId::ALL[..n] {
                if self.variable(*other).name == v.name {
                    return Err(FuzzyError::new(
                        format!("{}.name", var.key()),
                        format!("name \"{}\" is already used by {}", v.name, other.key()),
                    ));
                }
            }
        }
        if self.rules.is_empty() {
            return Err(FuzzyError::new("rules", "there must be at least one rule"));
        }
        for (i, rule) in self.rules.iter().enumerate() {
            for var in VarId::ALL {
                let label = rule.label(var);
                let v = self.variable(var);
                if v.set_index(label).is_none() {
                    let known: Vec<&str> = v.sets.iter().map(|s| s.label.as_str()).collect();
                    return Err(FuzzyError::new(
                        format!("rules[{i}].{}", var.key()),
                        format!(
                            "unknown label \"{label}\" ({} has the sets {})",
                            v.name,
                            known.join(", ")
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Compiles the system into a [`FuzzyController`] for fast inference (validates first).
    pub fn compile(&self) -> Result<FuzzyController, FuzzyError> {
        FuzzyController::new(self)
    }

    /// One inference, compiling on the fly: convenient for one-off queries, slow in loops
    /// (compile once with [`FuzzySystem::compile`] instead). For an invalid system every
    /// output is its range midpoint (0 when that is not finite) and every rule strength is 0.
    pub fn infer(&self, d_o_m: f64, d_g_m: f64) -> FuzzyOutput {
        match self.compile() {
            Ok(controller) => controller.infer(d_o_m, d_g_m),
            Err(_) => {
                let fallback = |v: &FuzzyVariable| {
                    let m = v.midpoint();
                    if m.is_finite() {
                        m
                    } else {
                        0.0
                    }
                };
                FuzzyOutput {
                    beta: fallback(&self.beta),
                    gamma: fallback(&self.gamma),
                    theta: fallback(&self.theta),
                    rule_strengths: vec![0.0; self.rules.len()],
                }
            }
        }
    }

    /// The system as a fuzzylite `.fll` file (FuzzyLite Language, fuzzylite 6), so that it can
    /// be checked in fuzzylite or QtFuzzyLite. See [`FuzzySystem::from_fll_str`].
    pub fn to_fll_string(&self) -> String {
        fll::to_fll_string(self)
    }

    /// Reads a `.fll` file of the shape [`FuzzySystem::to_fll_string`] writes: one engine with
    /// two input and three output variables (in the order d_o, d_g, β, γ, θ), triangular
    /// terms (and the trapezoid shoulders the writer uses), one Mamdani rule block with
    /// Minimum / Minimum / Maximum / Centroid, and rules of the form
    /// `if d_o is X and d_g is Y then beta is A and gamma is B and theta is C`.
    /// Validates the result.
    pub fn from_fll_str(text: &str) -> Result<Self, String> {
        fll::from_fll_str(text)
    }
}

fn is_identifier(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn validate_variable(key: &str, v: &FuzzyVariable) -> Result<(), FuzzyError> {
    if !is_identifier(&v.name) {
        return Err(FuzzyError::new(
            format!("{key}.name"),
            format!(
                "name \"{}\" must be non-empty and use only letters, digits and _",
                v.name
            ),
        ));
    }
    if !v.min.is_finite() || !v.max.is_finite() {
        return Err(FuzzyError::new(
            format!("{key}.min/max"),
            format!("range [{}, {}] must be finite", v.min, v.max),
        ));
    }
    if v.min >= v.max {
        return Err(FuzzyError::new(
            format!("{key}.min/max"),
            format!(
                "range must be ordered with min < max, got [{}, {}]",
                v.min, v.max
            ),
        ));
    }
    if v.sets.is_empty() {
        return Err(FuzzyError::new(
            format!("{key}.sets"),
            "a variable needs at least one set",
        ));
    }
    if v.sets.len() > MAX_SETS_PER_VARIABLE {
        return Err(FuzzyError::new(
            format!("{key}.sets"),
            format!(
                "{} sets is more than the {MAX_SETS_PER_VARIABLE} supported",
                v.sets.len()
            ),
        ));
    }
    for (i, s) in v.sets.iter().enumerate() {
        let at = format!("{key}.sets[{i}]");
        if !is_identifier(&s.label) {
            return Err(FuzzyError::new(
                at,
                format!(
                    "label \"{}\" must be non-empty and use only letters, digits and _",
                    s.label
                ),
            ));
        }
        if v.sets[..i].iter().any(|o| o.label == s.label) {
            return Err(FuzzyError::new(
                at,
                format!("label \"{}\" is used twice in {}", s.label, v.name),
            ));
        }
        if !(s.a.is_finite() && s.b.is_finite() && s.c.is_finite()) {
            return Err(FuzzyError::new(
                at,
                format!(
                    "set {}: triangle ({}, {}, {}) must be finite",
                    s.label, s.a, s.b, s.c
                ),
            ));
        }
        if !(s.a <= s.b && s.b <= s.c) {
            return Err(FuzzyError::new(
                at,
                format!(
                    "set {}: triangle ({}, {}, {}) must be ordered a <= b <= c",
                    s.label, s.a, s.b, s.c
                ),
            ));
        }
        if s.a >= s.c {
            return Err(FuzzyError::new(
                at,
                format!(
                    "set {}: triangle ({}, {}, {}) has zero width (needs a < c)",
                    s.label, s.a, s.b, s.c
                ),
            ));
        }
        if s.a < v.min || s.c > v.max {
            return Err(FuzzyError::new(
                at,
                format!(
                    "set {}: triangle ({}, {}, {}) lies outside the range [{}, {}]",
                    s.label, s.a, s.b, s.c, v.min, v.max
                ),
            ));
        }
    }
    Ok(())
}
