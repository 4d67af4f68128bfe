//! The colours every panel shares, so that β, γ, θ (and α) read as the same thing everywhere:
//! in the gauges, the rule table, the plots, the fuzzy views and the candidate inspector.
//! Candidate colours (score, colliding, refused, chosen) are the canvas's
//! (`dwa_render::palette`), so the velocity space and the canvas agree.

use egui::Color32;

use dwa_render::palette as canvas;

/// An opaque egui colour from the canvas's sRGB bytes (alpha dropped).
const fn rgb(c: canvas::Rgba8) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}

/// α, the heading weight (fixed): a neutral slate, since it is never adapted.
pub const ALPHA: Color32 = Color32::from_rgb(140, 150, 170);
/// β, the clearance (dist) weight: orange, the colour of "obstacle".
pub const BETA: Color32 = Color32::from_rgb(235, 125, 45);
/// γ, the velocity weight: green, the colour of "go".
pub const GAMMA: Color32 = Color32::from_rgb(70, 180, 95);
/// θ, the goal-term weight: blue, the colour of the goal.
pub const THETA: Color32 = Color32::from_rgb(80, 140, 235);

/// Linear velocity v in the plots.
pub const VELOCITY: Color32 = Color32::from_rgb(40, 190, 200);
/// Angular velocity ω in the plots.
pub const OMEGA: Color32 = Color32::from_rgb(190, 110, 220);
/// Clearance (the paper's safe distance) in the plots and gauges.
pub const CLEARANCE: Color32 = Color32::from_rgb(225, 170, 60);
/// The input d_g (distance to goal): the goal's blue, lighter.
pub const DIST_GOAL: Color32 = Color32::from_rgb(120, 170, 240);
/// The selected cycle: a marker line in every time plot.
pub const SELECTED: Color32 = Color32::from_rgb(245, 80, 80);
/// The strongest rule's bar: a warm accent that reads on both themes.
pub const STRONGEST: Color32 = Color32::from_rgb(250, 200, 80);
/// Colliding candidates (clearance ≤ 0): the canvas's colour.
pub const COLLIDING: Color32 = rgb(canvas::COLLIDING);
/// Candidates refused by Va (too fast to stop in time), not colliding: the canvas's colour.
pub const NOT_ADMISSIBLE: Color32 = rgb(canvas::NON_ADMISSIBLE);
/// The chosen candidate: the canvas's colour (drawn over an outline in the theme's strong
/// colour, as the canvas does).
pub const CHOSEN: Color32 = rgb(canvas::CHOSEN);

/// Outcome colours for the metrics box.
pub const GOOD: Color32 = Color32::from_rgb(80, 200, 110);
/// A run that failed (collided).
pub const BAD: Color32 = Color32::from_rgb(230, 80, 70);
/// A run that neither reached nor collided (stuck, timeout).
pub const WARN: Color32 = Color32::from_rgb(230, 170, 60);

/// The colour of a fuzzy output by its index in (β, γ, θ).
pub fn output_color(index: usize) -> Color32 {
    match index {
        0 => BETA,
        1 => GAMMA,
        _ => THETA,
    }
}

/// The colour of a candidate with normalised score `t` (0 worst, 1 best of its cycle): the
/// canvas's own scale ([`dwa_render::palette::score_color`]), so a sample in the velocity
/// space has the colour of its trajectory on the canvas.
pub fn candidate_color(t: f64) -> Color32 {
    let [r, g, b, _] = canvas::score_color(t as f32);
    Color32::from_rgb(r, g, b)
}

/// A perceptually ordered colour map (an approximation of viridis) for scores and surfaces:
/// `t = 0` dark purple, `t = 1` yellow. `t` is clamped to [0, 1]; NaN maps to 0.
pub fn score_color(t: f64) -> Color32 {
    // Control points of viridis at t = 0, 0.25, 0.5, 0.75, 1.
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } as f32;
    let scaled = t * (STOPS.len() - 1) as f32;
    let index = (scaled.floor() as usize).min(STOPS.len() - 2);
    let frac = scaled - index as f32;
    let [r0, g0, b0] = STOPS[index];
    let [r1, g1, b1] = STOPS[index + 1];
    let lerp = |a: f32, b: f32| (a + (b - a) * frac).round().clamp(0.0, 255.0) as u8;
    Color32::from_rgb(lerp(r0, r1), lerp(g0, g1), lerp(b0, b1))
}

/// The colour of each run outcome in sweep heat maps (the app's view and the `sweep` PNG).
pub const OUTCOME_RGB: [(&str, [u8; 3]); 5] = [
    ("reached", [46, 158, 91]),
    ("stuck", [232, 163, 61]),
    ("collided", [209, 73, 91]),
    ("timeout", [141, 141, 141]),
    ("no_path", [123, 94, 167]),
];

/// A sweep cell whose run has not finished yet (or has no value for the chosen metric).
pub const SWEEP_PENDING_RGB: [u8; 3] = [225, 225, 225];

/// The sweep colour of outcome `name` (the pending colour for anything else).
pub fn outcome_rgb(name: &str) -> [u8; 3] {
    OUTCOME_RGB
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(SWEEP_PENDING_RGB, |&(_, rgb)| rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn score_color_ends_and_clamps() {
        assert_eq!(score_color(0.0), Color32::from_rgb(68, 1, 84));
        assert_eq!(score_color(1.0), Color32::from_rgb(253, 231, 37));
        assert_eq!(score_color(-3.0), score_color(0.0));
        assert_eq!(score_color(7.0), score_color(1.0));
        assert_eq!(score_color(f64::NAN), score_color(0.0));
        assert_eq!(score_color(0.5), Color32::from_rgb(33, 145, 140));
    }

    #[test]
    fn outputs_have_distinct_colours() {
        assert_ne!(output_color(0), output_color(1));
        assert_ne!(output_color(1), output_color(2));
        assert_ne!(output_color(0), output_color(2));
    }
}
