//! The velocity space view: the classic figure of Fox et al., live. The dynamic window of
//! this cycle in the (ω, v) plane — Vs (every velocity the robot may have), Vd (those it can
//! reach within one cycle), the sampled candidates coloured by their score G (or one of its
//! terms, [`ColourBy`]), the ones that collide or fail Va marked, and the chosen command.
//!
//! The window is tiny next to Vs (with the paper's numbers 0.04 m/s × 9 °/s inside
//! 1 m/s × 90 °/s), so the plot is zoomed on the window and an inset shows where it sits in Vs.

use dwa_planner::{Candidate, CycleRecord, Params, Twist};
use egui::{
    Align2, Color32, CornerRadius, FontId, Pos2, Rect, RichText, Sense, Stroke, StrokeKind, Ui,
    Vec2,
};
use egui_plot::{Line, MarkerShape, Plot, PlotBounds, PlotPoint, PlotPoints, Points, Polygon};

use super::candidate_colours::{colour_range, colour_value, legend_text, ColourBy};
use super::help;
use super::palette;
use super::widgets::{fmt_num, nice_grid_spacer, tick_label};

/// Number of colour bins the samples are drawn with (one plot item per bin).
const SCORE_BINS: usize = 16;

/// What the user did in the velocity space this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VelocitySpaceResponse {
    /// Index (into the record's candidates) of the sample under the pointer.
    pub hovered: Option<usize>,
    /// Index of the sample the user clicked.
    pub clicked: Option<usize>,
}

/// Where a colour value sits in the cycle's range, in [0, 1] (0.5 when all are equal).
fn colour_fraction(value: f64, range: (f64, f64)) -> f64 {
    let (lo, hi) = range;
    if hi > lo {
        ((value - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    }
}

/// The one-line summary under the plot; tests compare it with the record.
pub fn summary_text(record: &CycleRecord) -> String {
    let chosen = record
        .chosen_index
        .and_then(|i| record.candidates.as_ref().and_then(|c| c.get(i)));
    let command = format!(
        "command v = {} m/s, ω = {} °/s",
        fmt_num(record.twist.v_mps, 3),
        fmt_num(record.twist.omega_radps.to_degrees(), 2)
    );
    let score = match chosen {
        Some(c) => format!(", G = {}", fmt_num(c.score, 4)),
        None if record.braked => " (braking: no admissible candidate)".to_owned(),
        None => String::new(),
    };
    format!(
        "{command}{score} · {} candidates, {} admissible",
        record.candidate_count, record.admissible_count
    )
}

/// The velocity space of `record` (the cycle shown). `current` is the robot's velocity at the
/// start of that cycle (the previous command; zero at the first), the centre of Vd.
///
/// `inspected` (an index into the record's candidates, e.g. the one shown in the candidate
/// inspector) is drawn with a square marker. The admissible samples are coloured by `colour`
/// (the score where the planner of `params` does not weight that term).
///
/// Without captured candidates (`record.candidates == None`) only the windows and the command
/// are drawn, with a note.
pub fn velocity_space_ui(
    ui: &mut Ui,
    record: Option<&CycleRecord>,
    current: Twist,
    params: &Params,
    inspected: Option<usize>,
    colour: ColourBy,
) -> VelocitySpaceResponse {
    let colour = colour.or_score(params);
    let mut out = VelocitySpaceResponse::default();
    // The theme's strongest colour marks Vd, the current velocity and the chosen command,
    // so they read on dark and light backgrounds alike.
    let strong = ui.visuals().strong_text_color();
    ui.horizontal(|ui| {
        ui.label(RichText::new("Velocity space (ω, v)").strong())
            .on_hover_text(help::VELOCITY_SPACE);
        legend_ui(ui);
    });
    let Some(record) = record else {
        ui.weak("No cycle yet: press Step or Play.");
        return out;
    };
    let candidates: &[Candidate] = record.candidates.as_deref().unwrap_or(&[]);
    let window = record.window;
    let deg = f64::to_degrees;
    // Zoom on Vd with a margin, so the samples are legible.
    let v_span = (window.v_hi - window.v_lo).max(params.v_resolution_mps * 2.0);
    let w_span =
        deg(window.omega_hi - window.omega_lo).max(deg(params.omega_resolution_radps) * 2.0);
    let bounds = PlotBounds::from_min_max(
        [
            deg(window.omega_lo) - 0.45 * w_span,
            window.v_lo - 0.45 * v_span,
        ],
        [
            deg(window.omega_hi) + 0.45 * w_span,
            window.v_hi + 0.45 * v_span,
        ],
    );
    let range = colour_range(record, colour);
    let height =
        (ui.available_height() - 2.0 * ui.text_style_height(&egui::TextStyle::Body) - 16.0)
            .clamp(140.0, 420.0);
    let plot = Plot::new("velocity_space")
        .x_grid_spacer(nice_grid_spacer(72.0))
        .y_grid_spacer(nice_grid_spacer(30.0))
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
        .height(height)
        .x_axis_label("ω [°/s]")
        .y_axis_label("v [m/s]")
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show_grid(true)
        .y_axis_min_width(36.0);
    let response = plot.show(ui, |plot_ui| {
        plot_ui.set_plot_bounds(bounds);
        // Vs: the robot's limits (usually larger than the view: only its edges show).
        plot_ui.polygon(
            Polygon::new(
                "Vs",
                rect_points(
                    deg(params.omega_min_radps),
                    params.v_min_mps,
                    deg(params.omega_max_radps),
                    params.v_max_mps,
                ),
            )
            .fill_color(Color32::from_gray(128).gamma_multiply(0.12))
            .stroke(Stroke::new(1.0, Color32::from_gray(150)))
            .allow_hover(false),
        );
        // Vd ∩ Vs: the window of this cycle.
        plot_ui.polygon(
            Polygon::new(
                "Vd",
                rect_points(
                    deg(window.omega_lo),
                    window.v_lo,
                    deg(window.omega_hi),
                    window.v_hi,
                ),
            )
            .fill_color(Color32::TRANSPARENT)
            .stroke(Stroke::new(1.5, strong))
            .allow_hover(false),
        );
        // Samples by kind: colliding, refused by Va, admissible by score bin.
        let point = |c: &Candidate| [deg(c.twist.omega_radps), c.twist.v_mps];
        let colliding: Vec<[f64; 2]> = candidates
            .iter()
            .filter(|c| c.colliding)
            .map(point)
            .collect();
        let refused: Vec<[f64; 2]> = candidates
            .iter()
            .filter(|c| !c.colliding && !c.admissible)
            .map(point)
            .collect();
        let mut bins: Vec<Vec<[f64; 2]>> = vec![Vec::new(); SCORE_BINS];
        if let Some(range) = range {
            for c in candidates.iter().filter(|c| c.admissible) {
                let value = colour_value(record, c, colour);
                let bin = ((colour_fraction(value, range) * SCORE_BINS as f64) as usize)
                    .min(SCORE_BINS - 1);
                bins[bin].push(point(c));
            }
        }
        for (bin, points) in bins.into_iter().enumerate() {
            let t = (bin as f64 + 0.5) / SCORE_BINS as f64;
            plot_ui.points(
                Points::new("", PlotPoints::new(points))
                    .color(palette::candidate_color(t))
                    .radius(3.5)
                    .filled(true)
                    .allow_hover(false),
            );
        }
        plot_ui.points(
            Points::new("", PlotPoints::new(refused))
                .color(palette::NOT_ADMISSIBLE)
                .radius(3.5)
                .filled(false)
                .allow_hover(false),
        );
        plot_ui.points(
            Points::new("", PlotPoints::new(colliding))
                .color(palette::COLLIDING)
                .shape(MarkerShape::Cross)
                .radius(4.0)
                .allow_hover(false),
        );
        if let Some(c) = inspected.and_then(|i| candidates.get(i)) {
            plot_ui.points(
                Points::new("", PlotPoints::new(vec![point(c)]))
                    .color(palette::SELECTED)
                    .shape(MarkerShape::Square)
                    .radius(6.0)
                    .filled(false)
                    .allow_hover(false),
            );
        }
        // The current velocity (centre of Vd) and the chosen command.
        plot_ui.points(
            Points::new(
                "",
                PlotPoints::new(vec![[deg(current.omega_radps), current.v_mps]]),
            )
            .color(strong)
            .shape(MarkerShape::Plus)
            .radius(6.0)
            .allow_hover(false),
        );
        // The chosen command: the canvas's chosen colour inside an outline.
        let chosen = [deg(record.twist.omega_radps), record.twist.v_mps];
        for (color, radius) in [(strong, 8.0), (palette::CHOSEN, 6.5)] {
            plot_ui.points(
                Points::new("", PlotPoints::new(vec![chosen]))
                    .color(color)
                    .radius(radius)
                    .filled(false)
                    .allow_hover(false),
            );
        }
        plot_ui.line(
            Line::new(
                "",
                PlotPoints::new(vec![
                    [deg(current.omega_radps), current.v_mps],
                    [deg(record.twist.omega_radps), record.twist.v_mps],
                ]),
            )
            .color(strong.gamma_multiply(0.6))
            .width(1.0)
            .allow_hover(false),
        );
        plot_ui.pointer_coordinate()
    });
    // The sample under the pointer, within a few points on screen.
    if let Some(pointer) = response.inner {
        let pointer_screen = response.transform.position_from_point(&pointer);
        let mut best: Option<(usize, f32)> = None;
        for (i, c) in candidates.iter().enumerate() {
            let p = response
                .transform
                .position_from_point(&PlotPoint::new(deg(c.twist.omega_radps), c.twist.v_mps));
            let d = p.distance(pointer_screen);
            if d < 8.0 && best.is_none_or(|(_, bd)| d < bd) {
                best = Some((i, d));
            }
        }
        out.hovered = best.map(|(i, _)| i);
        if response.response.clicked() {
            out.clicked = out.hovered;
        }
    }
    inset_ui(ui, response.response.rect, record, current, params);
    ui.label(summary_text(record));
    if record.candidates.is_none() {
        ui.weak("Candidates were not captured for this cycle.");
    } else if let Some(range) = range {
        ui.weak(legend_text(colour, range, params));
    }
    out
}

fn rect_points(x0: f64, y0: f64, x1: f64, y1: f64) -> PlotPoints<'static> {
    PlotPoints::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
}

/// A small legend of the marks, drawn inline.
fn legend_ui(ui: &mut Ui) {
    let strong = ui.visuals().strong_text_color();
    let item = |ui: &mut Ui, draw: &dyn Fn(&egui::Painter, Pos2), text: &str| {
        let (rect, _) = ui.allocate_exact_size(Vec2::splat(12.0), Sense::hover());
        draw(ui.painter(), rect.center());
        ui.weak(text);
    };
    item(
        ui,
        &|p, c| {
            p.circle_filled(c, 4.0, palette::candidate_color(0.9));
        },
        "admissible",
    );
    item(
        ui,
        &|p, c| {
            p.circle_stroke(c, 4.0, Stroke::new(1.0, palette::NOT_ADMISSIBLE));
        },
        "fails Va",
    );
    item(
        ui,
        &|p, c| {
            let s = Stroke::new(1.5, palette::COLLIDING);
            p.line_segment([c + Vec2::new(-4.0, -4.0), c + Vec2::new(4.0, 4.0)], s);
            p.line_segment([c + Vec2::new(-4.0, 4.0), c + Vec2::new(4.0, -4.0)], s);
        },
        "collides",
    );
    item(
        ui,
        &|p, c| {
            p.circle_stroke(c, 5.5, Stroke::new(1.5, strong));
            p.circle_stroke(c, 4.0, Stroke::new(1.5, palette::CHOSEN));
        },
        "chosen",
    );
}

/// The inset: Vs at true scale with Vd as a filled rectangle, in the top-left corner of the
/// plot, so that the zoom is not mistaken for the whole velocity space.
fn inset_ui(ui: &Ui, plot_rect: Rect, record: &CycleRecord, current: Twist, params: &Params) {
    let strong = ui.visuals().strong_text_color();
    let size = Vec2::new(78.0, 52.0);
    let rect = Rect::from_min_size(plot_rect.min + Vec2::new(44.0, 6.0), size);
    if plot_rect.width() < 260.0 || plot_rect.height() < 120.0 {
        return;
    }
    let painter = ui.painter().with_clip_rect(plot_rect);
    painter.rect_filled(
        rect,
        CornerRadius::same(3),
        ui.visuals().extreme_bg_color.gamma_multiply(0.92),
    );
    painter.rect_stroke(
        rect,
        CornerRadius::same(3),
        Stroke::new(1.0, Color32::from_gray(150)),
        StrokeKind::Inside,
    );
    let w_lo = params.omega_min_radps;
    let w_hi = params.omega_max_radps;
    let v_lo = params.v_min_mps;
    let v_hi = params.v_max_mps;
    let inner = rect.shrink(4.0);
    let to_screen = |omega: f64, v: f64| {
        let fx = if w_hi > w_lo {
            (omega - w_lo) / (w_hi - w_lo)
        } else {
            0.5
        };
        let fy = if v_hi > v_lo {
            (v - v_lo) / (v_hi - v_lo)
        } else {
            0.5
        };
        Pos2::new(
            inner.left() + inner.width() * fx.clamp(0.0, 1.0) as f32,
            inner.bottom() - inner.height() * fy.clamp(0.0, 1.0) as f32,
        )
    };
    let w = record.window;
    let vd = Rect::from_two_pos(to_screen(w.omega_lo, w.v_lo), to_screen(w.omega_hi, w.v_hi));
    // At least a couple of pixels, so the window is visible at true scale.
    let vd = Rect::from_center_size(vd.center(), vd.size().max(Vec2::splat(3.0)));
    painter.rect_filled(vd, CornerRadius::ZERO, palette::candidate_color(0.9));
    painter.circle_filled(to_screen(current.omega_radps, current.v_mps), 1.5, strong);
    painter.text(
        rect.left_bottom() + Vec2::new(3.0, -2.0),
        Align2::LEFT_BOTTOM,
        "Vs",
        FontId::proportional(10.0),
        ui.visuals().weak_text_color(),
    );
}
