//! The metrics box, like the paper's Table 5 (outcome, steps, path length, min clearance)
//! plus time, mean speed and the smoothness figures Eq. (7) is about; and a table of several
//! runs side by side (compare mode, the experiment of Tables 5–6).

use dwa_planner::{Metrics, Outcome};
use egui::{Color32, Grid, RichText, Ui};

use super::help;
use super::palette;
use super::widgets::fmt_num;

/// The text and colour of an outcome; `None` is a run still going.
pub fn outcome_text(outcome: Option<Outcome>) -> (&'static str, Color32) {
    match outcome {
        None => ("running", palette::ALPHA),
        Some(Outcome::Reached) => ("reached", palette::GOOD),
        Some(Outcome::Collided) => ("collided", palette::BAD),
        Some(Outcome::Stuck) => ("stuck", palette::WARN),
        Some(Outcome::Timeout) => ("timeout", palette::WARN),
        Some(Outcome::NoPath) => ("no path", palette::BAD),
    }
}

/// One metric: its name, unit and how it is shown.
struct Row {
    name: &'static str,
    unit: &'static str,
    value: fn(&Metrics) -> String,
    hint: &'static str,
}

/// The rows after the outcome, in the paper's order first.
const ROWS: [Row; 8] = [
    Row {
        name: "steps",
        unit: "cycles",
        value: |m| m.steps.to_string(),
        hint: "Control cycles executed (the paper's time steps).",
    },
    Row {
        name: "path length",
        unit: "m",
        value: |m| fmt_num(m.path_length_m, 2),
        hint: "Sum of the distances between consecutive executed poses.",
    },
    Row {
        name: "min clearance",
        unit: "m",
        value: |m| fmt_num(m.min_clearance_m, 3),
        hint: "Smallest distance to an obstacle boundary minus the robot radius over the run.",
    },
    Row {
        name: "time",
        unit: "s",
        value: |m| fmt_num(m.time_s, 1),
        hint: "steps · dt.",
    },
    Row {
        name: "mean speed",
        unit: "m/s",
        value: |m| fmt_num(m.mean_speed_mps, 3),
        hint: "Path length / time.",
    },
    Row {
        name: "mean |Δv|",
        unit: "m/s",
        value: |m| fmt_num(m.mean_abs_dv, 4),
        hint: "Mean change of the linear velocity between cycles (smoothness).",
    },
    Row {
        name: "accel. sign changes",
        unit: "/100 cycles",
        value: |m| fmt_num(m.accel_sign_changes_per_100, 1),
        hint:
            "How often the acceleration flips sign per 100 cycles: the jerkiness Eq. (7) reduces.",
    },
    Row {
        name: "total turn",
        unit: "°",
        value: |m| fmt_num(m.total_turn_rad.to_degrees(), 0),
        hint: "Σ|Δθ| over the run.",
    },
];

/// The metrics box of one run.
pub fn metrics_ui(ui: &mut Ui, metrics: &Metrics) {
    ui.label(RichText::new("Metrics (Table 5)").strong())
        .on_hover_text(help::METRICS);
    Grid::new("metrics_box")
        .num_columns(3)
        .striped(true)
        .spacing([12.0, 3.0])
        .show(ui, |ui| {
            let (text, color) = outcome_text(metrics.outcome);
            ui.label("outcome");
            ui.label(RichText::new(text).color(color).strong());
            ui.label("");
            ui.end_row();
            for row in &ROWS {
                ui.label(row.name).on_hover_text(row.hint);
                ui.label(RichText::new((row.value)(metrics)).monospace());
                ui.weak(row.unit);
                ui.end_row();
            }
        });
}

/// Several runs side by side, one column each, like the paper's Tables 5–6. A run that did
/// not reach the goal shows "/" for its path figures, as the paper does.
pub fn metrics_table_ui(ui: &mut Ui, id_salt: &str, runs: &[(&str, &Metrics)]) {
    Grid::new(("metrics_table", id_salt))
        .num_columns(runs.len() + 1)
        .striped(true)
        .spacing([12.0, 3.0])
        .min_col_width(64.0)
        .show(ui, |ui| {
            ui.label("");
            for (label, _) in runs {
                ui.label(RichText::new(*label).strong());
            }
            ui.end_row();
            ui.label("outcome");
            for (_, metrics) in runs {
                let (text, color) = outcome_text(metrics.outcome);
                ui.label(RichText::new(text).color(color));
            }
            ui.end_row();
            for row in &ROWS {
                ui.label(format!("{} [{}]", row.name, row.unit))
                    .on_hover_text(row.hint);
                for (_, metrics) in runs {
                    let failed = matches!(
                        metrics.outcome,
                        Some(
                            Outcome::Collided | Outcome::Stuck | Outcome::Timeout | Outcome::NoPath
                        )
                    );
                    let text = if failed && row.name != "steps" && row.name != "time" {
                        "/".to_owned()
                    } else {
                        (row.value)(metrics)
                    };
                    ui.label(RichText::new(text).monospace());
                }
                ui.end_row();
            }
        });
}
