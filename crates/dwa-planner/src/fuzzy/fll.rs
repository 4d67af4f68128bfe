//! fuzzylite's FuzzyLite Language (`.fll`, fuzzylite 6 keywords): export, and an import good
//! enough to read back what the export writes.
//!
//! Mapping of the semantics:
//! - Inputs get `lock-range: true`, which makes fuzzylite clamp them to the range, as we do.
//! - A left shoulder at the range minimum is `Triangle min min c` (fuzzylite's triangle is 1 at
//!   `x == a == b`, and no input lies left of the minimum); a left shoulder further in is
//!   `Trapezoid min min b c`, flat at 1 from the minimum. Right shoulders likewise.
//! - Outputs: `aggregation: Maximum`, `defuzzifier: Centroid 10001` (fuzzylite integrates
//!   numerically; we integrate exactly), `default` = the range midpoint, our output when no rule
//!   fires.
//! - One rule block: `conjunction: Minimum`, `implication: Minimum`, `activation: General`.

use super::{FuzzyRule, FuzzySet, FuzzySystem, FuzzyVariable, VarId};
use std::fmt::Write as _;

/// Shortest text that parses back to the same f64 (Rust's `Display` for floats).
fn num(x: f64) -> String {
    format!("{x}")
}

fn identifier(s: &str) -> String {
    let id: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if id.is_empty() {
        "dwa_fuzzy".to_string()
    } else {
        id
    }
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

fn term_line(v: &FuzzyVariable, s: &FuzzySet) -> String {
    if s.a == s.b && s.a > v.min {
        format!(
            "  term: {} Trapezoid {} {} {} {}",
            s.label,
            num(v.min),
            num(v.min),
            num(s.b),
            num(s.c)
        )
    } else if s.b == s.c && s.c < v.max {
        format!(
            "  term: {} Trapezoid {} {} {} {}",
            s.label,
            num(s.a),
            num(s.b),
            num(v.max),
            num(v.max)
        )
    } else {
        format!(
            "  term: {} Triangle {} {} {}",
            s.label,
            num(s.a),
            num(s.b),
            num(s.c)
        )
    }
}

fn variable_header(out: &mut String, kind: &str, v: &FuzzyVariable, lock_range: bool) {
    let _ = writeln!(out, "{kind}: {}", v.name);
    if !v.unit.is_empty() {
        let _ = writeln!(out, "  description: {}", one_line(&v.unit));
    }
    let _ = writeln!(out, "  enabled: true");
    let _ = writeln!(out, "  range: {} {}", num(v.min), num(v.max));
    let _ = writeln!(out, "  lock-range: {lock_range}");
}

pub(super) fn to_fll_string(system: &FuzzySystem) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# FuzzyLite Language (fuzzylite 6), written by DWA Studio."
    );
    let _ = writeln!(out, "# Variable descriptions hold units.");
    let _ = writeln!(out, "Engine: {}", identifier(&system.name));
    let _ = writeln!(out, "  description: {}", one_line(&system.name));
    for var in [VarId::DO, VarId::DG] {
        let v = system.variable(var);
        variable_header(&mut out, "InputVariable", v, true);
        for s in &v.sets {
            let _ = writeln!(out, "{}", term_line(v, s));
        }
    }
    for var in [VarId::Beta, VarId::Gamma, VarId::Theta] {
        let v = system.variable(var);
        variable_header(&mut out, "OutputVariable", v, false);
        let _ = writeln!(out, "  aggregation: Maximum");
        let _ = writeln!(out, "  defuzzifier: Centroid 10001");
        let _ = writeln!(out, "  default: {}", num(v.midpoint()));
        let _ = writeln!(out, "  lock-previous: false");
        for s in &v.sets {
            let _ = writeln!(out, "{}", term_line(v, s));
        }
    }
    let _ = writeln!(out, "RuleBlock: mamdani");
    let _ = writeln!(out, "  enabled: true");
    let _ = writeln!(out, "  conjunction: Minimum");
    let _ = writeln!(out, "  disjunction: none");
    let _ = writeln!(out, "  implication: Minimum");
    let _ = writeln!(out, "  activation: General");
    for i in 0..system.rules.len() {
        if let Some(text) = system.rule_text(i) {
            let _ = writeln!(out, "  rule: {text}");
        }
    }
    out
}

/// A variable while it is being read.
struct VarBuild {
    line: usize,
    name: String,
    unit: String,
    range: Option<(f64, f64)>,
    /// (line, label, shape, parameters)
    terms: Vec<(usize, String, String, Vec<f64>)>,
}

impl VarBuild {
    fn new(line: usize, name: &str) -> Self {
        Self {
            line,
            name: name.to_string(),
            unit: String::new(),
            range: None,
            terms: Vec::new(),
        }
    }

    fn finish(self) -> Result<FuzzyVariable, String> {
        let (min, max) = self
            .range
            .ok_or_else(|| format!("line {}: variable {} has no range", self.line, self.name))?;
        let mut sets = Vec::with_capacity(self.terms.len());
        for (line, label, shape, p) in self.terms {
            let set = match (shape.as_str(), p.as_slice()) {
                ("Triangle", &[a, b, c]) => FuzzySet::new(&label, a, b, c),
                ("Trapezoid", &[a, b, c, d]) if a == min && b == min => {
                    FuzzySet::new(&label, c, c, d)
                }
                ("Trapezoid", &[a, b, c, d]) if c == max && d == max => {
                    FuzzySet::new(&label, a, b, b)
                }
                _ => {
                    return Err(format!(
                        "line {line}: term {label}: only Triangle a b c, and Trapezoid shoulders \
                         that start or end at the range, are supported (got {shape} with {} \
                         parameters)",
                        p.len()
                    ))
                }
            };
            sets.push(set);
        }
        Ok(FuzzyVariable {
            name: self.name,
            unit: self.unit,
            min,
            max,
            sets,
        })
    }
}

enum Section {
    None,
    Engine,
    Input,
    Output,
    Rules,
}

fn parse_numbers(line: usize, value: &str) -> Result<Vec<f64>, String> {
    value
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("line {line}: \"{t}\" is not a number"))
        })
        .collect()
}

fn expect_value(line: usize, key: &str, value: &str, allowed: &[&str]) -> Result<(), String> {
    let first = value.split_whitespace().next().unwrap_or("");
    if allowed.contains(&first) {
        Ok(())
    } else {
        Err(format!(
            "line {line}: {key}: {value} is not supported (this controller uses {})",
            allowed.join(" or ")
        ))
    }
}

/// `if A is X and B is Y then O1 is P and O2 is Q and O3 is R` → (variable, label) pairs of
/// the antecedent and of the consequent.
type Clauses = Vec<(String, String)>;

fn parse_rule(line: usize, text: &str) -> Result<(Clauses, Clauses), String> {
    let bad = || {
        format!(
            "line {line}: rule \"{text}\" is not of the supported form \
             `if A is X and B is Y then C is P and D is Q and E is R`"
        )
    };
    let tokens: Vec<&str> = text.split_whitespace().collect();
    if tokens.first() != Some(&"if") {
        return Err(bad());
    }
    let then = tokens.iter().position(|t| *t == "then").ok_or_else(bad)?;
    let clauses = |part: &[&str]| -> Result<Clauses, String> {
        // Groups of "var is label" joined by "and".
        let mut out = Vec::new();
        let mut i = 0;
        loop {
            match part.get(i..i + 3) {
                Some([var, "is", label]) => out.push((var.to_string(), label.to_string())),
                _ => return Err(bad()),
            }
            i += 3;
            match part.get(i) {
                None => return Ok(out),
                Some(&"and") => i += 1,
                Some(_) => return Err(bad()),
            }
        }
    };
    Ok((clauses(&tokens[1..then])?, clauses(&tokens[then + 1..])?))
}

pub(super) fn from_fll_str(text: &str) -> Result<FuzzySystem, String> {
    let mut section = Section::None;
    let mut engine_name: Option<String> = None;
    let mut description: Option<String> = None;
    let mut inputs: Vec<VarBuild> = Vec::new();
    let mut outputs: Vec<VarBuild> = Vec::new();
    let mut rules: Vec<(usize, String)> = Vec::new();
    let mut rule_blocks = 0;

    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let (key, value) = match content.split_once(':') {
            Some((k, v)) => (k.trim(), v.trim()),
            None => {
                return Err(format!(
                    "line {line}: expected `key: value`, got \"{content}\""
                ))
            }
        };
        match key {
            "Engine" => {
                section = Section::Engine;
                engine_name = Some(value.to_string());
                continue;
            }
            "InputVariable" => {
                section = Section::Input;
                inputs.push(VarBuild::new(line, value));
                continue;
            }
            "OutputVariable" => {
                section = Section::Output;
                outputs.push(VarBuild::new(line, value));
                continue;
            }
            "RuleBlock" => {
                section = Section::Rules;
                rule_blocks += 1;
                if rule_blocks > 1 {
                    return Err(format!("line {line}: only one RuleBlock is supported"));
                }
                continue;
            }
            _ => {}
        }
        let current = match section {
            Section::Input => inputs.last_mut(),
            Section::Output => outputs.last_mut(),
            _ => None,
        };
        match (&section, key, current) {
            (Section::Engine, "description", _) => description = Some(value.to_string()),
            (Section::Input | Section::Output, _, Some(v)) => match key {
                "description" => v.unit = value.to_string(),
                "enabled" => expect_value(line, key, value, &["true"])?,
                "range" => match parse_numbers(line, value)?.as_slice() {
                    &[lo, hi] => v.range = Some((lo, hi)),
                    _ => return Err(format!("line {line}: range needs two numbers")),
                },
                "lock-range" | "lock-previous" | "lock-valid" | "default" => {}
                "aggregation" | "accumulation" => expect_value(line, key, value, &["Maximum"])?,
                "defuzzifier" => expect_value(line, key, value, &["Centroid"])?,
                "term" => {
                    let mut parts = value.split_whitespace();
                    let (Some(label), Some(shape)) = (parts.next(), parts.next()) else {
                        return Err(format!("line {line}: term needs a name and a shape"));
                    };
                    let rest: Vec<&str> = parts.collect();
                    let params = parse_numbers(line, &rest.join(" "))?;
                    v.terms
                        .push((line, label.to_string(), shape.to_string(), params));
                }
                _ => return Err(format!("line {line}: unknown key \"{key}\" in a variable")),
            },
            (Section::Rules, _, _) => match key {
                "enabled" => expect_value(line, key, value, &["true"])?,
                "description" | "disjunction" | "or" => {}
                "conjunction" | "and" => expect_value(line, key, value, &["Minimum"])?,
                "implication" => expect_value(line, key, value, &["Minimum"])?,
                "activation" => expect_value(line, key, value, &["General", "none"])?,
                "rule" => rules.push((line, value.to_string())),
                _ => return Err(format!("line {line}: unknown key \"{key}\" in a RuleBlock")),
            },
            _ => return Err(format!("line {line}: \"{key}\" outside a known block")),
        }
    }

    if inputs.len() != 2 || outputs.len() != 3 {
        return Err(format!(
            "expected 2 input variables (d_o, d_g) and 3 output variables (beta, gamma, theta), \
             found {} and {}",
            inputs.len(),
            outputs.len()
        ));
    }
    let mut outputs = outputs.into_iter();
    let mut inputs = inputs.into_iter();
    let take = |it: &mut std::vec::IntoIter<VarBuild>| -> Result<FuzzyVariable, String> {
        match it.next() {
            Some(v) => v.finish(),
            None => Err("missing variable".to_string()),
        }
    };
    let d_o = take(&mut inputs)?;
    let d_g = take(&mut inputs)?;
    let beta = take(&mut outputs)?;
    let gamma = take(&mut outputs)?;
    let theta = take(&mut outputs)?;

    let mut parsed_rules = Vec::with_capacity(rules.len());
    for (line, text) in &rules {
        let (antecedent, consequent) = parse_rule(*line, text)?;
        let find = |clauses: &Clauses, v: &FuzzyVariable| -> Result<String, String> {
            let mut hits = clauses.iter().filter(|(name, _)| *name == v.name);
            match (hits.next(), hits.next()) {
                (Some((_, label)), None) => Ok(label.clone()),
                _ => Err(format!(
                    "line {line}: the rule must name {} exactly once",
                    v.name
                )),
            }
        };
        if antecedent.len() != 2 || consequent.len() != 3 {
            return Err(format!(
                "line {line}: a rule needs 2 conditions and 3 conclusions"
            ));
        }
        parsed_rules.push(FuzzyRule {
            d_o: find(&antecedent, &d_o)?,
            d_g: find(&antecedent, &d_g)?,
            beta: find(&consequent, &beta)?,
            gamma: find(&consequent, &gamma)?,
            theta: find(&consequent, &theta)?,
        });
    }

    let system = FuzzySystem {
        name: description.or(engine_name).unwrap_or_default(),
        d_o,
        d_g,
        beta,
        gamma,
        theta,
        rules: parsed_rules,
    };
    system
        .validate()
        .map_err(|e| format!("fuzzy system: {e}"))?;
    Ok(system)
}
