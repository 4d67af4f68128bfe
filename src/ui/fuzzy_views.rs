//! The fuzzy controller, opened up (Section 3.2 of the paper): the membership functions of
//! d_o and d_g with this cycle's inputs marked, each rule's firing strength, the clipped and
//! aggregated output sets of β, γ, θ with the centroid line, and the three control surfaces
//! over (d_o, d_g) — the paper's Figure 4 — as colour maps with the operating point and its
//! trail over the run.
//!
//! Everything is computed by the planner's [`FuzzyController`] (memberships, clip levels,
//! aggregated curve, centroid, surface): this module only draws.

use dwa_planner::{CycleRecord, FuzzyController, FuzzySystem, FuzzyVariable, OutputId, VarId};
use egui::{Color32, ColorImage, RichText, TextureHandle, TextureOptions, Ui, Vec2b};
use egui_plot::{
    Line, LineStyle, MarkerShape, Plot, PlotBounds, PlotImage, PlotPoint, PlotPoints, Points, Text,
    VLine,
};

use super::fuzzy_panel::rules_ui;
use super::help;
use super::palette;
use super::widgets::{color_bar, fmt_num, nice_grid_spacer, tick_label};

/// Samples per axis of a control surface.
const SURFACE_SAMPLES: usize = 64;
/// Samples of an output curve across its range (vertices are added exactly).
const CURVE_SAMPLES: usize = 240;
/// Width the rule table takes in the first row of [`FuzzyViews::ui`].
const RULES_WIDTH: f32 = 372.0;

/// The symbol and colour of an output.
pub fn output_style(output: OutputId) -> (&'static str, Color32) {
    match output {
        OutputId::Beta => ("β", palette::BETA),
        OutputId::Gamma => ("γ", palette::GAMMA),
        OutputId::Theta => ("θ", palette::THETA),
    }
}

/// The accessible/visible caption of an output's centroid, e.g. "β = 1.320 (centroid)".
/// Tests compare it with the trace.
pub fn centroid_caption(output: OutputId, value: f64) -> String {
    format!(
        "{} = {} (centroid)",
        output_style(output).0,
        fmt_num(value, 3)
    )
}

/// The fuzzy controller views, with the control surfaces cached as textures (recomputed only
/// when the fuzzy system changes).
#[derive(Default)]
pub struct FuzzyViews {
    cache: Option<Cache>,
}

struct Cache {
    system: FuzzySystem,
    controller: FuzzyController,
    /// One texture per output, in `OutputId::ALL` order.
    surfaces: Vec<TextureHandle>,
}

impl FuzzyViews {
    /// A view with nothing cached yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The controller for `fuzzy`, compiled once per change. `None` (with the reason) when the
    /// system does not validate.
    fn cache_for(&mut self, ui: &Ui, fuzzy: &FuzzySystem) -> Result<&Cache, String> {
        let stale = self.cache.as_ref().is_none_or(|c| c.system != *fuzzy);
        if stale {
            let controller = fuzzy.compile().map_err(|e| e.to_string())?;
            let surfaces = OutputId::ALL
                .iter()
                .map(|&output| {
                    let var = fuzzy.variable(output.var());
                    let image = surface_image(&controller, output, var);
                    ui.ctx().load_texture(
                        format!("fuzzy_surface_{}", var.name),
                        image,
                        TextureOptions::LINEAR,
                    )
                })
                .collect();
            self.cache = Some(Cache {
                system: fuzzy.clone(),
                controller,
                surfaces,
            });
        }
        match self.cache.as_ref() {
            Some(cache) => Ok(cache),
            None => Err("no fuzzy system".to_owned()),
        }
    }

    /// All the fuzzy views for cycle `cycle` of `trace` (the newest when `None`), laid out in
    /// three rows: inputs and rules, outputs, surfaces.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        fuzzy: &FuzzySystem,
        trace: &[CycleRecord],
        cycle: Option<usize>,
    ) {
        let record = cycle.and_then(|i| trace.get(i)).or(trace.last());
        let shown = cycle.map_or(trace.len(), |i| (i + 1).min(trace.len()));
        let strengths: &[f64] = record.map_or(&[], |r| r.rule_strengths.as_slice());
        let cache = match self.cache_for(ui, fuzzy) {
            Ok(cache) => cache,
            Err(message) => {
                ui.colored_label(
                    palette::BAD,
                    format!("The fuzzy system is not valid: {message}"),
                );
                return;
            }
        };
        let plot_height = ((ui.available_height() - 120.0) / 3.0).clamp(110.0, 220.0);
        // Row 1: the two inputs share what the rule table (fixed width) leaves.
        ui.horizontal_top(|ui| {
            let spacing = ui.spacing().item_spacing.x;
            let input_width =
                ((ui.available_width() - RULES_WIDTH - 2.0 * spacing) / 2.0).max(160.0);
            ui.vertical(|ui| {
                ui.set_width(input_width);
                membership_ui(
                    ui,
                    &fuzzy.d_o,
                    VarId::DO,
                    record.map(|r| r.d_o_m),
                    plot_height,
                );
            });
            ui.vertical(|ui| {
                ui.set_width(input_width);
                membership_ui(
                    ui,
                    &fuzzy.d_g,
                    VarId::DG,
                    record.map(|r| r.d_g_m),
                    plot_height,
                );
            });
            ui.vertical(|ui| rules_ui(ui, fuzzy, strengths));
        });
        ui.separator();
        ui.columns(3, |cols| {
            for (col, output) in cols.iter_mut().zip(OutputId::ALL) {
                output_sets_ui(col, &cache.controller, output, strengths, plot_height);
            }
        });
        ui.separator();
        let trail: Vec<[f64; 2]> = trace[..shown].iter().map(|r| [r.d_o_m, r.d_g_m]).collect();
        let point = record.map(|r| [r.d_o_m, r.d_g_m]);
        ui.columns(3, |cols| {
            for ((col, output), texture) in cols.iter_mut().zip(OutputId::ALL).zip(&cache.surfaces)
            {
                surface_ui(col, fuzzy, output, texture, &trail, point, plot_height);
            }
        });
    }

    /// Only the three control surfaces (Figure 4), for a compact layout.
    pub fn surfaces_ui(
        &mut self,
        ui: &mut Ui,
        fuzzy: &FuzzySystem,
        trace: &[CycleRecord],
        cycle: Option<usize>,
    ) {
        let record = cycle.and_then(|i| trace.get(i)).or(trace.last());
        let shown = cycle.map_or(trace.len(), |i| (i + 1).min(trace.len()));
        let cache = match self.cache_for(ui, fuzzy) {
            Ok(cache) => cache,
            Err(message) => {
                ui.colored_label(
                    palette::BAD,
                    format!("The fuzzy system is not valid: {message}"),
                );
                return;
            }
        };
        let height = (ui.available_height() - 30.0).clamp(110.0, 260.0);
        let trail: Vec<[f64; 2]> = trace[..shown].iter().map(|r| [r.d_o_m, r.d_g_m]).collect();
        let point = record.map(|r| [r.d_o_m, r.d_g_m]);
        ui.columns(3, |cols| {
            for ((col, output), texture) in cols.iter_mut().zip(OutputId::ALL).zip(&cache.surfaces)
            {
                surface_ui(col, fuzzy, output, texture, &trail, point, height);
            }
        });
    }
}

/// The membership functions of an input with a marker at `x` (this cycle's input, already
/// clamped to the range by the planner) and a dot at each set's membership there.
pub fn membership_ui(ui: &mut Ui, var: &FuzzyVariable, which: VarId, x: Option<f64>, height: f32) {
    let color = match which {
        VarId::DO => palette::CLEARANCE,
        _ => palette::DIST_GOAL,
    };
    ui.horizontal(|ui| {
        ui.label(
            RichText::new(format!("μ({})", var.name))
                .strong()
                .color(color),
        )
        .on_hover_text(help::MEMBERSHIP);
        match x {
            Some(x) => {
                let readings: Vec<String> = var
                    .sets
                    .iter()
                    .map(|s| format!("{} {}", s.label, fmt_num(s.membership(var.clamp(x)), 2)))
                    .collect();
                ui.weak(format!(
                    "{} = {} {} · {}",
                    var.name,
                    fmt_num(x, 2),
                    var.unit,
                    readings.join(", ")
                ));
            }
            None => {
                ui.weak("no cycle yet");
            }
        }
    });
    let xs = curve_xs(var);
    Plot::new(("membership", var.name.as_str()))
        .x_grid_spacer(nice_grid_spacer(72.0))
        .y_grid_spacer(nice_grid_spacer(30.0))
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
        .height(height)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show_x(false)
        .show_y(false)
        .x_axis_label(if var.unit.is_empty() {
            var.name.clone()
        } else {
            format!("{} [{}]", var.name, var.unit)
        })
        .y_axis_min_width(22.0)
        .show(ui, |plot_ui| {
            plot_ui.set_plot_bounds(padded_bounds(var));
            for (k, set) in var.sets.iter().enumerate() {
                let points: Vec<[f64; 2]> = xs.iter().map(|&x| [x, set.membership(x)]).collect();
                let shade = set_shade(color, k, var.sets.len());
                plot_ui.line(
                    Line::new(set.label.as_str(), PlotPoints::new(points))
                        .color(shade)
                        .width(1.5),
                );
                plot_ui.text(
                    Text::new(
                        "",
                        PlotPoint::new(set.b.clamp(var.min, var.max), 1.06),
                        set.label.as_str(),
                    )
                    .color(shade),
                );
            }
            if let Some(x) = x {
                let x = var.clamp(x);
                plot_ui.vline(VLine::new("", x).color(palette::SELECTED).width(1.5));
                let dots: Vec<[f64; 2]> = var.sets.iter().map(|s| [x, s.membership(x)]).collect();
                plot_ui.points(
                    Points::new("", PlotPoints::new(dots))
                        .color(palette::SELECTED)
                        .radius(3.5)
                        .shape(MarkerShape::Circle),
                );
            }
        });
}

/// One output: every set (thin), each clipped at its rule strength (dashed), their max (the
/// filled aggregate) and its centroid (the vertical line) — the crisp weight of this cycle.
pub fn output_sets_ui(
    ui: &mut Ui,
    controller: &FuzzyController,
    output: OutputId,
    strengths: &[f64],
    height: f32,
) {
    let var = controller.system().variable(output.var());
    let (symbol, color) = output_style(output);
    let fired = strengths.iter().any(|s| s.is_finite() && *s > 0.0);
    let centroid = fired.then(|| controller.centroid(output, strengths));
    ui.horizontal(|ui| {
        ui.label(
            RichText::new(format!("{symbol}: clipped and aggregated sets"))
                .strong()
                .color(color),
        )
        .on_hover_text(help::OUTPUT_SETS);
    });
    match centroid {
        Some(value) => ui.label(centroid_caption(output, value)),
        None => ui.weak("no rule fired (no cycle, or fuzzy weights off)"),
    };
    let xs = curve_xs(var);
    let clip = controller.clip_levels(output, strengths);
    Plot::new(("output_sets", var.name.as_str()))
        .x_grid_spacer(nice_grid_spacer(72.0))
        .y_grid_spacer(nice_grid_spacer(30.0))
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
        .height(height)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show_x(false)
        .show_y(false)
        .x_axis_label(symbol)
        .y_axis_min_width(22.0)
        .show(ui, |plot_ui| {
            plot_ui.set_plot_bounds(padded_bounds(var));
            let faint = Color32::from_gray(140);
            for (k, set) in var.sets.iter().enumerate() {
                let full: Vec<[f64; 2]> = xs.iter().map(|&x| [x, set.membership(x)]).collect();
                plot_ui.line(
                    Line::new("", PlotPoints::new(full))
                        .color(faint)
                        .width(1.0)
                        .allow_hover(false),
                );
                plot_ui.text(
                    Text::new(
                        "",
                        PlotPoint::new(set.b.clamp(var.min, var.max), 1.06),
                        set.label.as_str(),
                    )
                    .color(faint),
                );
                let level = clip.get(k).copied().unwrap_or(0.0);
                if level > 0.0 {
                    let clipped: Vec<[f64; 2]> = xs
                        .iter()
                        .map(|&x| [x, set.membership(x).min(level)])
                        .collect();
                    plot_ui.line(
                        Line::new("", PlotPoints::new(clipped))
                            .color(color)
                            .width(1.0)
                            .style(LineStyle::dashed_dense())
                            .allow_hover(false),
                    );
                }
            }
            if fired {
                let aggregate: Vec<[f64; 2]> = xs
                    .iter()
                    .map(|&x| [x, controller.aggregated_value(output, strengths, x)])
                    .collect();
                plot_ui.line(
                    Line::new("aggregate", PlotPoints::new(aggregate))
                        .color(color)
                        .width(2.0)
                        .fill(0.0)
                        .fill_alpha(0.35),
                );
            }
            if let Some(value) = centroid {
                plot_ui.vline(VLine::new("", value).color(color).width(2.5));
            }
        });
}

/// One control surface (Figure 4) as a colour map over (d_o, d_g), with the trail of the
/// operating point over the run and the point of the shown cycle.
fn surface_ui(
    ui: &mut Ui,
    fuzzy: &FuzzySystem,
    output: OutputId,
    texture: &TextureHandle,
    trail: &[[f64; 2]],
    point: Option<[f64; 2]>,
    height: f32,
) {
    let (symbol, color) = output_style(output);
    let d_o = &fuzzy.d_o;
    let d_g = &fuzzy.d_g;
    let var = fuzzy.variable(output.var());
    ui.horizontal(|ui| {
        ui.label(
            RichText::new(format!("{symbol}(d_o, d_g)"))
                .strong()
                .color(color),
        )
        .on_hover_text(help::SURFACES);
        color_bar(ui, &fmt_num(var.min, 1), &fmt_num(var.max, 1));
    });
    Plot::new(("surface", var.name.as_str()))
        .x_grid_spacer(nice_grid_spacer(72.0))
        .y_grid_spacer(nice_grid_spacer(30.0))
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
        .height(height)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show_grid(Vec2b::new(false, false))
        .x_axis_label(format!("{} [{}]", d_o.name, d_o.unit))
        .y_axis_label(format!("{} [{}]", d_g.name, d_g.unit))
        .y_axis_min_width(22.0)
        .show(ui, |plot_ui| {
            plot_ui.set_plot_bounds(PlotBounds::from_min_max(
                [d_o.min, d_g.min],
                [d_o.max, d_g.max],
            ));
            let center = PlotPoint::new(0.5 * (d_o.min + d_o.max), 0.5 * (d_g.min + d_g.max));
            let size = [(d_o.max - d_o.min) as f32, (d_g.max - d_g.min) as f32];
            plot_ui.image(PlotImage::new("", texture.id(), center, size).allow_hover(false));
            if trail.len() > 1 {
                plot_ui.line(
                    Line::new("trail", PlotPoints::new(trail.to_vec()))
                        .color(Color32::from_white_alpha(170))
                        .width(1.2)
                        .allow_hover(false),
                );
            }
            if let Some(p) = point {
                plot_ui.points(
                    Points::new("operating point", PlotPoints::new(vec![p]))
                        .color(Color32::WHITE)
                        .radius(4.5)
                        .filled(true),
                );
                plot_ui.points(
                    Points::new("", PlotPoints::new(vec![p]))
                        .color(Color32::BLACK)
                        .radius(6.0)
                        .filled(false)
                        .allow_hover(false),
                );
            }
        });
}

/// The bounds of a membership plot: the variable's range with a small margin on x (so the
/// labels of the shoulder sets at the ends stay readable) and [0, 1] on y with room above for
/// the labels.
fn padded_bounds(var: &FuzzyVariable) -> PlotBounds {
    let margin = 0.04 * (var.max - var.min);
    PlotBounds::from_min_max([var.min - margin, -0.03], [var.max + margin, 1.14])
}

/// The x values an output or membership curve is drawn at: an even grid plus every triangle
/// vertex (so the corners are drawn exactly), sorted.
fn curve_xs(var: &FuzzyVariable) -> Vec<f64> {
    let mut xs: Vec<f64> = (0..=CURVE_SAMPLES)
        .map(|i| var.min + (var.max - var.min) * i as f64 / CURVE_SAMPLES as f64)
        .collect();
    for set in &var.sets {
        xs.extend([set.a, set.b, set.c]);
    }
    xs.retain(|x| x.is_finite() && *x >= var.min && *x <= var.max);
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs
}

/// Distinct shades of one colour for the sets of a variable (darker for the low sets).
fn set_shade(color: Color32, index: usize, count: usize) -> Color32 {
    let t = if count > 1 {
        index as f32 / (count - 1) as f32
    } else {
        0.5
    };
    let mix = |c: u8, target: f32| {
        (c as f32 + (target - c as f32) * (0.45 - 0.9 * t).abs()).round() as u8
    };
    let target = if t < 0.5 { 40.0 } else { 255.0 };
    Color32::from_rgb(
        mix(color.r(), target),
        mix(color.g(), target),
        mix(color.b(), target),
    )
}

/// The colour map of one output's surface, scaled over the output's range (so the three maps
/// compare), as an image with d_o along x and d_g up (row 0 is the top: the largest d_g).
fn surface_image(
    controller: &FuzzyController,
    output: OutputId,
    var: &FuzzyVariable,
) -> ColorImage {
    let n = SURFACE_SAMPLES;
    let values = controller.surface(output, n, n);
    let span = var.max - var.min;
    let mut pixels = Vec::with_capacity(n * n);
    for row in 0..n {
        let j = n - 1 - row;
        for i in 0..n {
            let value = values.get(j * n + i).copied().unwrap_or(f64::NAN);
            let t = if span > 0.0 {
                (value - var.min) / span
            } else {
                0.5
            };
            pixels.push(palette::score_color(t));
        }
    }
    ColorImage::new([n, n], pixels)
}
