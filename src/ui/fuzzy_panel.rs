//! The fuzzy weight panel: gauges for this cycle's weights β, γ, θ (and the fixed α), the
//! controller's inputs d_o and d_g, and the nine rules of Table 1 with their firing strengths.

use dwa_planner::{CycleRecord, FuzzySystem, FuzzyVariable};
use egui::{Grid, RichText, Ui, Vec2};

use super::help;
use super::palette;
use super::widgets::{fmt_num, value_bar, BarSpec};

/// Narrowest and widest gauge bar in points (they fill the panel in between).
const GAUGE_WIDTH_RANGE: (f32, f32) = (110.0, 240.0);
/// Room the symbol and set-label columns of the gauge grid take.
const GAUGE_LABELS_WIDTH: f32 = 95.0;
/// Height of a gauge bar in points.
const GAUGE_HEIGHT: f32 = 18.0;

/// The label of the set of `var` with the highest membership at `x` (first on ties), for a
/// short reading like "β 1.32 (M)".
pub fn dominant_label(var: &FuzzyVariable, x: f64) -> Option<&str> {
    let x = var.clamp(x);
    let mut best: Option<(&str, f64)> = None;
    for set in &var.sets {
        let mu = set.membership(x);
        if best.is_none_or(|(_, m)| mu > m) {
            best = Some((set.label.as_str(), mu));
        }
    }
    best.map(|(label, _)| label)
}

/// The accessible name of the gauge of weight `symbol` showing `value`, e.g. "β = 1.320".
/// Tests look gauges up by it.
pub fn gauge_name(symbol: &str, value: f64) -> String {
    format!("{symbol} = {}", fmt_num(value, 3))
}

/// The accessible name of the strength bar of rule `index` (0-based) showing `strength`, e.g.
/// "rule 3 strength 0.250". Tests look strengths up by it.
pub fn rule_strength_name(index: usize, strength: f64) -> String {
    format!("rule {} strength {}", index + 1, fmt_num(strength, 3))
}

/// The gauges: β, γ, θ on [0, 2] (or the outputs' ranges), α fixed, and the inputs d_o, d_g.
///
/// With no record yet (before the first cycle) the bars are empty and show "—".
/// `fuzzy_on` says whether the weights came from the controller this run (otherwise they are
/// the fixed ones and the gauges say so).
pub fn fuzzy_gauges_ui(
    ui: &mut Ui,
    record: Option<&CycleRecord>,
    fuzzy: &FuzzySystem,
    fuzzy_on: bool,
) {
    let gauge_width =
        (ui.available_width() - GAUGE_LABELS_WIDTH).clamp(GAUGE_WIDTH_RANGE.0, GAUGE_WIDTH_RANGE.1);
    let weights = record.map(|r| r.weights);
    let nan = f64::NAN;
    ui.horizontal(|ui| {
        ui.label(RichText::new("Weights").strong())
            .on_hover_text(help::GAUGES);
        ui.weak(if fuzzy_on {
            "from the fuzzy controller"
        } else {
            "fixed"
        });
    });
    Grid::new("fuzzy_gauges")
        .num_columns(3)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            let outputs: [(&str, &FuzzyVariable, f64); 3] = [
                ("β", &fuzzy.beta, weights.map_or(nan, |w| w.beta)),
                ("γ", &fuzzy.gamma, weights.map_or(nan, |w| w.gamma)),
                ("θ", &fuzzy.theta, weights.map_or(nan, |w| w.theta)),
            ];
            for (index, (symbol, var, value)) in outputs.into_iter().enumerate() {
                let color = palette::output_color(index);
                ui.label(RichText::new(symbol).color(color).strong());
                let ticks: Vec<f64> = var.sets.iter().map(|s| s.b).collect();
                value_bar(
                    ui,
                    &BarSpec {
                        value: value - var.min,
                        max: var.max - var.min,
                        color,
                        text: &fmt_num(value, 3),
                        accessible_name: &gauge_name(symbol, value),
                        size: Vec2::new(gauge_width, GAUGE_HEIGHT),
                        highlight: false,
                        ticks: &ticks,
                    },
                );
                let label = if value.is_finite() && fuzzy_on {
                    dominant_label(var, value).unwrap_or("")
                } else {
                    ""
                };
                ui.weak(label);
                ui.end_row();
            }
            let alpha = weights.map_or(nan, |w| w.alpha);
            ui.label(RichText::new("α").color(palette::ALPHA).strong());
            value_bar(
                ui,
                &BarSpec {
                    value: alpha,
                    max: 2.0,
                    color: palette::ALPHA,
                    text: &fmt_num(alpha, 3),
                    accessible_name: &gauge_name("α", alpha),
                    size: Vec2::new(gauge_width, GAUGE_HEIGHT),
                    highlight: false,
                    ticks: &[],
                },
            );
            ui.weak("fixed");
            ui.end_row();
        });
    ui.add_space(4.0);
    ui.label(RichText::new("Inputs").strong())
        .on_hover_text(help::GAUGES);
    Grid::new("fuzzy_inputs")
        .num_columns(3)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            let inputs: [(&str, &FuzzyVariable, f64, egui::Color32); 2] = [
                (
                    "d_o",
                    &fuzzy.d_o,
                    record.map_or(nan, |r| r.d_o_m),
                    palette::CLEARANCE,
                ),
                (
                    "d_g",
                    &fuzzy.d_g,
                    record.map_or(nan, |r| r.d_g_m),
                    palette::DIST_GOAL,
                ),
            ];
            for (symbol, var, value, color) in inputs {
                ui.label(RichText::new(symbol).color(color).strong());
                let ticks: Vec<f64> = var.sets.iter().map(|s| s.b).collect();
                value_bar(
                    ui,
                    &BarSpec {
                        value: value - var.min,
                        max: var.max - var.min,
                        color,
                        text: &format!("{} m", fmt_num(value, 2)),
                        accessible_name: &format!("{symbol} = {} m", fmt_num(value, 2)),
                        size: Vec2::new(gauge_width, GAUGE_HEIGHT),
                        highlight: false,
                        ticks: &ticks,
                    },
                );
                let label = if value.is_finite() {
                    dominant_label(var, value).unwrap_or("")
                } else {
                    ""
                };
                ui.weak(label);
                ui.end_row();
            }
        });
}

/// The rules of `fuzzy` (Table 1) as a table, with this cycle's firing strength of each as a
/// bar; the strongest rule is outlined and its row bold. `strengths` may be empty (no cycle
/// yet) or shorter than the rules: missing strengths show as "—".
pub fn rules_ui(ui: &mut Ui, fuzzy: &FuzzySystem, strengths: &[f64]) {
    ui.label(RichText::new("Rules (Table 1)").strong())
        .on_hover_text(help::RULES);
    let strongest = strongest_rule(strengths);
    Grid::new("fuzzy_rules")
        .num_columns(7)
        .striped(true)
        .spacing([8.0, 3.0])
        .show(ui, |ui| {
            ui.weak("#");
            ui.weak("d_o");
            ui.weak("d_g");
            ui.label(RichText::new("β").color(palette::BETA));
            ui.label(RichText::new("γ").color(palette::GAMMA));
            ui.label(RichText::new("θ").color(palette::THETA));
            ui.weak("strength");
            ui.end_row();
            for (index, rule) in fuzzy.rules.iter().enumerate() {
                let strength = strengths.get(index).copied().unwrap_or(f64::NAN);
                let is_strongest = strongest == Some(index);
                let cell = |text: &str| {
                    let rich = RichText::new(text);
                    if is_strongest {
                        rich.strong()
                    } else {
                        rich
                    }
                };
                ui.label(cell(&format!("{}", index + 1)));
                ui.label(cell(&rule.d_o));
                ui.label(cell(&rule.d_g));
                ui.label(cell(&rule.beta).color(palette::BETA));
                ui.label(cell(&rule.gamma).color(palette::GAMMA));
                ui.label(cell(&rule.theta).color(palette::THETA));
                value_bar(
                    ui,
                    &BarSpec {
                        value: strength,
                        max: 1.0,
                        color: if is_strongest {
                            palette::STRONGEST
                        } else {
                            palette::ALPHA
                        },
                        text: &fmt_num(strength, 3),
                        accessible_name: &rule_strength_name(index, strength),
                        size: Vec2::new(84.0, 15.0),
                        highlight: is_strongest,
                        ticks: &[],
                    },
                )
                .on_hover_text(fuzzy.rule_text(index).unwrap_or_default());
                ui.end_row();
            }
        });
}

/// Index of the rule with the highest finite strength above 0 (the first on ties).
pub fn strongest_rule(strengths: &[f64]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (index, &s) in strengths.iter().enumerate() {
        if s.is_finite() && s > 0.0 && best.is_none_or(|(_, b)| s > b) {
            best = Some((index, s));
        }
    }
    best.map(|(index, _)| index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strongest_rule_picks_first_maximum_and_ignores_nan() {
        assert_eq!(strongest_rule(&[]), None);
        assert_eq!(strongest_rule(&[0.0, 0.0]), None);
        assert_eq!(strongest_rule(&[0.2, f64::NAN, 0.7, 0.7]), Some(2));
    }

    #[test]
    fn dominant_label_of_paper_sets() {
        let fuzzy = FuzzySystem::paper();
        assert_eq!(dominant_label(&fuzzy.beta, 1.9), Some("L"));
        assert_eq!(dominant_label(&fuzzy.beta, 1.0), Some("M"));
        assert_eq!(dominant_label(&fuzzy.d_o, 0.1), Some("C"));
    }
}
