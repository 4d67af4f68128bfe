//! The time plots of a run (egui_plot): v(t), ω(t) in °/s, the safe distance (clearance)(t)
//! and the weights β, γ, θ (t), all on one linked time axis with a marker at the selected
//! cycle. Clicking a plot selects the cycle nearest to the clicked time.
//!
//! [`compare_plots_ui`] overlays several runs (compare mode): each quantity keeps its colour,
//! each run has its own line style (solid, dashed, dotted).

use dwa_planner::CycleRecord;
use egui::{Color32, Id, RichText, Ui, Vec2b};
use egui_plot::{Line, LineStyle, Plot, PlotPoints, VLine};

use super::help;
use super::palette;
use super::widgets::{nice_grid_spacer, tick_label};

/// The id group that links the plots' time axes and cursors.
const TIME_LINK: &str = "dwa_time_axis";

/// One quantity drawn over time.
struct Quantity {
    name: &'static str,
    color: Color32,
    value: fn(&CycleRecord) -> f64,
}

/// One of the four plots.
struct PlotSpec {
    id: &'static str,
    title: &'static str,
    unit: &'static str,
    quantities: Vec<Quantity>,
    /// Values the y axis always includes (so that an idle run still shows a sensible scale).
    include_y: [f64; 2],
}

/// The four plots.
fn plot_specs() -> [PlotSpec; 4] {
    [
        PlotSpec {
            id: "plot_v",
            title: "v(t)",
            unit: "m/s",
            quantities: vec![Quantity {
                name: "v",
                color: palette::VELOCITY,
                value: |r| r.twist.v_mps,
            }],
            include_y: [0.0, 0.1],
        },
        PlotSpec {
            id: "plot_omega",
            title: "ω(t)",
            unit: "°/s",
            quantities: vec![Quantity {
                name: "ω",
                color: palette::OMEGA,
                value: |r| r.twist.omega_radps.to_degrees(),
            }],
            include_y: [-5.0, 5.0],
        },
        PlotSpec {
            id: "plot_clearance",
            title: "safe distance (clearance)(t)",
            unit: "m",
            quantities: vec![Quantity {
                name: "clearance",
                color: palette::CLEARANCE,
                value: |r| r.clearance_m,
            }],
            include_y: [0.0, 0.5],
        },
        PlotSpec {
            id: "plot_weights",
            title: "β, γ, θ (t)",
            unit: "",
            quantities: vec![
                Quantity {
                    name: "β",
                    color: palette::BETA,
                    value: |r| r.weights.beta,
                },
                Quantity {
                    name: "γ",
                    color: palette::GAMMA,
                    value: |r| r.weights.gamma,
                },
                Quantity {
                    name: "θ",
                    color: palette::THETA,
                    value: |r| r.weights.theta,
                },
            ],
            include_y: [0.0, 2.0],
        },
    ]
}

/// The line style of run `index` in compare mode.
fn run_style(index: usize) -> LineStyle {
    match index % 3 {
        0 => LineStyle::Solid,
        1 => LineStyle::dashed_dense(),
        _ => LineStyle::dotted_dense(),
    }
}

/// The index of the record whose time is nearest to `time_s` (`None` for an empty trace).
/// Records are in time order.
pub fn nearest_cycle(trace: &[CycleRecord], time_s: f64) -> Option<usize> {
    if trace.is_empty() || !time_s.is_finite() {
        return None;
    }
    let after = trace.partition_point(|r| r.time_s < time_s);
    let candidates = [after.checked_sub(1), (after < trace.len()).then_some(after)];
    candidates.into_iter().flatten().min_by(|&a, &b| {
        let da = (trace[a].time_s - time_s).abs();
        let db = (trace[b].time_s - time_s).abs();
        da.total_cmp(&db)
    })
}

/// The four time plots of a run, laid out to fit the space: one row of four when the
/// space is wide, two rows of two otherwise. Returns the cycle the user clicked, if any.
pub fn plots_ui(
    ui: &mut Ui,
    trace: &[CycleRecord],
    selected_cycle: Option<usize>,
) -> Option<usize> {
    let selected_time = selected_cycle.and_then(|i| trace.get(i)).map(|r| r.time_s);
    let clicked_time = plots_grid_ui(ui, &[("", trace)], selected_time);
    clicked_time.and_then(|t| nearest_cycle(trace, t))
}

/// The four time plots with several runs overlaid (compare mode), e.g.
/// `[("improved", trace_a), ("original β 0.8 γ 0.3", trace_b)]`: same colours per quantity,
/// one line style per run, a legend naming both. `selected_time_s` draws the marker.
/// Returns the time the user clicked, if any (each run maps it to its own cycle with
/// [`nearest_cycle`]).
pub fn compare_plots_ui(
    ui: &mut Ui,
    runs: &[(&str, &[CycleRecord])],
    selected_time_s: Option<f64>,
) -> Option<f64> {
    plots_grid_ui(ui, runs, selected_time_s)
}

fn plots_grid_ui(
    ui: &mut Ui,
    runs: &[(&str, &[CycleRecord])],
    selected_time: Option<f64>,
) -> Option<f64> {
    if runs.len() > 1 {
        run_legend_ui(ui, runs);
    }
    let specs = plot_specs();
    let columns = if ui.available_width() >= 900.0 { 4 } else { 2 };
    let rows = specs.len().div_ceil(columns);
    // Leave room for each plot's title line.
    let title_height = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    let plot_height = ((ui.available_height()
        - rows as f32 * (title_height + ui.spacing().item_spacing.y))
        / rows as f32)
        .max(80.0);
    let mut clicked = None;
    ui.scope(|ui| {
        ui.style_mut().interaction.selectable_labels = false;
        let mut specs = specs.into_iter();
        for _ in 0..rows {
            ui.columns(columns, |cols| {
                for col in cols.iter_mut() {
                    if let Some(spec) = specs.next() {
                        if let Some(t) = one_plot(col, &spec, runs, selected_time, plot_height) {
                            clicked = Some(t);
                        }
                    }
                }
            });
        }
    });
    clicked
}

/// The line style of each run next to its name (compare mode).
fn run_legend_ui(ui: &mut Ui, runs: &[(&str, &[CycleRecord])]) {
    ui.horizontal(|ui| {
        for (index, (name, _)) in runs.iter().enumerate() {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(28.0, 12.0), egui::Sense::hover());
            let y = rect.center().y;
            let stroke = egui::Stroke::new(1.5, ui.visuals().strong_text_color());
            let (dash, gap): (f32, f32) = match index % 3 {
                0 => (28.0, 0.0),
                1 => (5.0, 3.0),
                _ => (1.5, 3.0),
            };
            let mut x = rect.left();
            while x < rect.right() {
                let end = (x + dash).min(rect.right());
                ui.painter()
                    .line_segment([egui::pos2(x, y), egui::pos2(end, y)], stroke);
                x = end + gap.max(0.001);
            }
            ui.label(*name);
            ui.add_space(12.0);
        }
    });
}

fn one_plot(
    ui: &mut Ui,
    spec: &PlotSpec,
    runs: &[(&str, &[CycleRecord])],
    selected_time: Option<f64>,
    height: f32,
) -> Option<f64> {
    ui.horizontal(|ui| {
        // The title names each quantity in its colour, so no legend covers the data.
        ui.spacing_mut().item_spacing.x = 4.0;
        if let [only] = spec.quantities.as_slice() {
            ui.label(RichText::new(spec.title).strong().color(only.color))
                .on_hover_text(help::PLOTS);
        } else {
            for quantity in &spec.quantities {
                ui.label(RichText::new(quantity.name).strong().color(quantity.color))
                    .on_hover_text(help::PLOTS);
            }
            ui.label(RichText::new("(t)").strong());
        }
        if !spec.unit.is_empty() {
            ui.weak(format!("[{}]", spec.unit));
        }
    });
    let link = Id::unique(TIME_LINK);
    let plot = Plot::new(spec.id)
        .x_grid_spacer(nice_grid_spacer(72.0))
        .y_grid_spacer(nice_grid_spacer(30.0))
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
        .height(height)
        .link_axis(link, Vec2b::new(true, false))
        .link_cursor(link, Vec2b::new(true, false))
        .allow_scroll(false)
        .include_x(0.0)
        .include_y(spec.include_y[0])
        .include_y(spec.include_y[1])
        .x_axis_label("t [s]")
        .y_axis_min_width(28.0);
    let several_runs = runs.len() > 1;
    let response = plot.show(ui, |plot_ui| {
        for (run_index, (run_name, trace)) in runs.iter().enumerate() {
            for quantity in &spec.quantities {
                let points: Vec<[f64; 2]> = trace
                    .iter()
                    .map(|r| [r.time_s, (quantity.value)(r)])
                    .collect();
                let name = if several_runs {
                    format!("{} {run_name}", quantity.name)
                } else {
                    quantity.name.to_owned()
                };
                plot_ui.line(
                    Line::new(name, PlotPoints::new(points))
                        .color(quantity.color)
                        .style(run_style(run_index))
                        .width(1.5),
                );
            }
        }
        if let Some(t) = selected_time {
            plot_ui.vline(VLine::new("", t).color(palette::SELECTED).width(1.5));
        }
    });
    let plot_response = &response.response;
    if plot_response.clicked() {
        let pos = plot_response.interact_pointer_pos()?;
        return Some(response.transform.value_from_position(pos).x);
    }
    None
}
