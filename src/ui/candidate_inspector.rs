//! The candidate inspector: one candidate (v, ω) of a cycle taken apart — its raw terms head,
//! dist, vel or vel', goal; the cycle's weights; each weighted, normalised contribution; its
//! score G (Eq. 6 or 9); and why it is or is not admissible.
//!
//! The normalisation divisors are rebuilt from the cycle's candidates with the planner's own
//! [`Scale`] and the contributions summed; the view shows whether that sum equals the score
//! the planner recorded, so it never silently disagrees with the planner.

use dwa_planner::cost::Scale;
use dwa_planner::{Candidate, CycleRecord, Params};
use egui::{Color32, Grid, RichText, Ui, Vec2};

use super::help;
use super::palette;
use super::widgets::{fmt_num, value_bar, BarSpec};

/// One term of the score.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// "head", "dist", "vel" or "vel'", "goal".
    pub name: &'static str,
    /// The weight's symbol.
    pub weight_symbol: &'static str,
    /// The raw term of the candidate.
    pub raw: f64,
    /// The divisor of the cycle's normalisation (0: the term is 0 for all).
    pub divisor: f64,
    /// raw / divisor.
    pub normalized: f64,
    /// The weight of this cycle.
    pub weight: f64,
    /// weight · normalized.
    pub contribution: f64,
}

/// A candidate's score, term by term.
#[derive(Clone, Debug, PartialEq)]
pub struct Breakdown {
    /// head (α), dist (β), vel/vel' (γ), goal (θ).
    pub terms: [Term; 4],
    /// Σ contributions (equals the planner's score for an admissible candidate).
    pub total: f64,
    /// Rank among the admissible candidates by score (1 = best), `None` if not admissible.
    pub rank: Option<usize>,
}

/// The score of candidate `index` of `record`, term by term. `None` when the candidates were
/// not captured or the index is out of range.
pub fn breakdown(record: &CycleRecord, index: usize, params: &Params) -> Option<Breakdown> {
    let candidates = record.candidates.as_deref()?;
    let c = candidates.get(index)?;
    let mut sums = [0.0f64; 4];
    for other in candidates.iter().filter(|o| o.admissible) {
        sums[0] += other.head.abs();
        sums[1] += other.dist.abs();
        sums[2] += other.vel.abs();
        sums[3] += other.goal.abs();
    }
    let scale = Scale::new(params.normalization, sums, params.dist_cap_m);
    let w = record.weights;
    let vel_name = if params.improvements.smooth_velocity {
        "vel'"
    } else {
        "vel"
    };
    let term = |name, weight_symbol, raw: f64, divisor: f64, weight: f64| {
        let normalized = if divisor != 0.0 { raw / divisor } else { 0.0 };
        Term {
            name,
            weight_symbol,
            raw,
            divisor,
            normalized,
            weight,
            contribution: weight * normalized,
        }
    };
    let terms = [
        term("head", "α", c.head, scale.head, w.alpha),
        term("dist", "β", c.dist, scale.dist, w.beta),
        term(vel_name, "γ", c.vel, scale.vel, w.gamma),
        term("goal", "θ", c.goal, scale.goal, w.theta),
    ];
    let total = terms.iter().map(|t| t.contribution).sum();
    let rank = c.admissible.then(|| {
        1 + candidates
            .iter()
            .filter(|o| o.admissible && o.score > c.score)
            .count()
    });
    Some(Breakdown { terms, total, rank })
}

/// Why the candidate is, or is not, admissible, in the paper's terms.
pub fn admissibility_text(c: &Candidate, params: &Params) -> String {
    let clearance = c.clearance_m;
    if c.colliding {
        return format!(
            "Not admissible: collides — a predicted pose has clearance {} m ≤ 0.",
            fmt_num(clearance, 3)
        );
    }
    let v_limit = (2.0 * clearance.max(0.0) * params.accel_v_mps2).sqrt();
    if c.twist.v_mps > v_limit {
        return format!(
            "Not admissible (Va, Eq. 4): v = {} m/s > sqrt(2·dist·a_v) = {} m/s — it could not stop within the clearance {} m.",
            fmt_num(c.twist.v_mps, 3),
            fmt_num(v_limit, 3),
            fmt_num(clearance, 3)
        );
    }
    let w_limit = (2.0 * clearance.max(0.0) * params.accel_omega_radps2).sqrt();
    if params.angular_admissibility && c.twist.omega_radps.abs() > w_limit {
        return format!(
            "Not admissible (angular Va): |ω| = {} rad/s > sqrt(2·dist·a_ω) = {} rad/s.",
            fmt_num(c.twist.omega_radps.abs(), 3),
            fmt_num(w_limit, 3)
        );
    }
    if c.admissible {
        format!(
            "Admissible: no collision (clearance {} m) and v = {} ≤ sqrt(2·dist·a_v) = {} m/s.",
            fmt_num(clearance, 3),
            fmt_num(c.twist.v_mps, 3),
            fmt_num(v_limit, 3)
        )
    } else {
        // The planner refused it for a reason this view does not know: say so honestly.
        "Not admissible (refused by the planner).".to_owned()
    }
}

/// The inspector for candidate `index` of `record` (the cycle shown).
pub fn candidate_inspector_ui(ui: &mut Ui, record: &CycleRecord, index: usize, params: &Params) {
    ui.label(RichText::new("Candidate").strong())
        .on_hover_text(help::INSPECTOR);
    let Some(candidates) = record.candidates.as_deref() else {
        ui.weak("Candidates were not captured for this cycle.");
        return;
    };
    let Some(c) = candidates.get(index) else {
        ui.weak("Hover or click a candidate to inspect it.");
        return;
    };
    let chosen = record.chosen_index == Some(index);
    ui.horizontal(|ui| {
        ui.label(format!(
            "v = {} m/s, ω = {} °/s",
            fmt_num(c.twist.v_mps, 3),
            fmt_num(c.twist.omega_radps.to_degrees(), 2)
        ));
        if chosen {
            ui.label(RichText::new("chosen").strong().color(palette::GOOD));
        }
    });
    ui.weak(format!(
        "endpoint ({}, {}) m, heading {}°, clearance {} m",
        fmt_num(c.endpoint.x, 2),
        fmt_num(c.endpoint.y, 2),
        fmt_num(c.endpoint.heading_rad.to_degrees(), 1),
        fmt_num(c.clearance_m, 3)
    ));
    let Some(b) = breakdown(record, index, params) else {
        return;
    };
    Grid::new("candidate_terms")
        .num_columns(6)
        .striped(true)
        .spacing([10.0, 3.0])
        .show(ui, |ui| {
            let largest = b
                .terms
                .iter()
                .map(|t| t.contribution.abs())
                .fold(0.0f64, f64::max);
            for header in ["term", "raw", "normalised", "weight", "contribution", ""] {
                ui.weak(header);
            }
            ui.end_row();
            for (k, t) in b.terms.iter().enumerate() {
                let color = match k {
                    0 => palette::ALPHA,
                    1 => palette::BETA,
                    2 => palette::GAMMA,
                    _ => palette::THETA,
                };
                ui.label(RichText::new(t.name).color(color));
                ui.label(RichText::new(fmt_num(t.raw, 4)).monospace());
                ui.label(RichText::new(fmt_num(t.normalized, 5)).monospace());
                ui.label(
                    RichText::new(format!("{} {}", t.weight_symbol, fmt_num(t.weight, 3)))
                        .color(color),
                );
                ui.label(RichText::new(fmt_num(t.contribution, 5)).monospace());
                // Each term's share of the score at a glance.
                value_bar(
                    ui,
                    &BarSpec {
                        value: t.contribution,
                        max: largest,
                        color,
                        text: "",
                        accessible_name: &format!("{} contribution", t.name),
                        size: Vec2::new(70.0, 12.0),
                        highlight: false,
                        ticks: &[],
                    },
                );
                ui.end_row();
            }
        });
    if c.admissible {
        let agrees = (b.total - c.score).abs() <= 1e-9 * c.score.abs().max(1.0);
        ui.horizontal(|ui| {
            ui.label(RichText::new(format!("G = {}", fmt_num(c.score, 5))).strong());
            if let Some(rank) = b.rank {
                ui.weak(format!("rank {rank} of {}", record.admissible_count));
            }
            let best = record
                .chosen_index
                .filter(|&i| i != index)
                .and_then(|i| candidates.get(i));
            if let Some(best) = best {
                ui.weak(format!(
                    "chosen G = {} ({} less)",
                    fmt_num(best.score, 5),
                    fmt_num(best.score - c.score, 5)
                ));
            }
            if !agrees {
                ui.colored_label(
                    palette::WARN,
                    format!(
                        "(terms sum to {}: normalisation differs)",
                        fmt_num(b.total, 5)
                    ),
                );
            }
        });
    } else {
        ui.label(
            RichText::new("G = −∞ (not admissible: never chosen)").color(Color32::from_gray(150)),
        );
    }
    let why_color = if c.admissible {
        palette::GOOD
    } else {
        palette::BAD
    };
    ui.label(RichText::new(admissibility_text(c, params)).color(why_color));
}
