//! The time plots of a run (egui_plot): v(t), ω(t) in °/s, the safe distance (clearance)(t)
//! and the weights β, γ, θ (t), all on one linked time axis with a marker at the selected
//! cycle. Clicking a plot selects the cycle nearest to the clicked time.

use dwa_planner::CycleRecord;
use egui::{Color32, Id, RichText, Ui, Vec2b};
use egui_plot::{Corner, Legend, Line, Plot, PlotPoints, VLine};

use super::help;
use super::palette;
use super::widgets::{nice_grid_spacer, tick_label};

/// The id group that links the plots' time axes and cursors.
const TIME_LINK: &str = "dwa_time_axis";

/// One data series of a plot.
struct Series {
    name: &'static str,
    color: Color32,
    points: Vec<[f64; 2]>,
}

/// One of the four plots.
struct PlotSpec {
    id: &'static str,
    title: &'static str,
    unit: &'static str,
    series: Vec<Series>,
    /// Values the y axis always includes (so that an idle run still shows a sensible scale).
    include_y: [f64; 2],
}

/// Collects `(time_s, value)` for every record.
fn series_of(trace: &[CycleRecord], value: impl Fn(&CycleRecord) -> f64) -> Vec<[f64; 2]> {
    trace.iter().map(|r| [r.time_s, value(r)]).collect()
}

/// The four plots' data from a trace (shared by the plot view and its tests).
fn plot_specs(trace: &[CycleRecord]) -> [PlotSpec; 4] {
    [
        PlotSpec {
            id: "plot_v",
            title: "v(t)",
            unit: "m/s",
            series: vec![Series {
                name: "v",
                color: palette::VELOCITY,
                points: series_of(trace, |r| r.twist.v_mps),
            }],
            include_y: [0.0, 0.1],
        },
        PlotSpec {
            id: "plot_omega",
            title: "ω(t)",
            unit: "°/s",
            series: vec![Series {
                name: "ω",
                color: palette::OMEGA,
                points: series_of(trace, |r| r.twist.omega_radps.to_degrees()),
            }],
            include_y: [-5.0, 5.0],
        },
        PlotSpec {
            id: "plot_clearance",
            title: "safe distance (clearance)(t)",
            unit: "m",
            series: vec![Series {
                name: "clearance",
                color: palette::CLEARANCE,
                points: series_of(trace, |r| r.clearance_m),
            }],
            include_y: [0.0, 0.5],
        },
        PlotSpec {
            id: "plot_weights",
            title: "β, γ, θ (t)",
            unit: "",
            series: vec![
                Series {
                    name: "β",
                    color: palette::BETA,
                    points: series_of(trace, |r| r.weights.beta),
                },
                Series {
                    name: "γ",
                    color: palette::GAMMA,
                    points: series_of(trace, |r| r.weights.gamma),
                },
                Series {
                    name: "θ",
                    color: palette::THETA,
                    points: series_of(trace, |r| r.weights.theta),
                },
            ],
            include_y: [0.0, 2.0],
        },
    ]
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
    let specs = plot_specs(trace);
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
                        if let Some(cycle) = one_plot(col, spec, trace, selected_time, plot_height)
                        {
                            clicked = Some(cycle);
                        }
                    }
                }
            });
        }
    });
    clicked
}

fn one_plot(
    ui: &mut Ui,
    spec: PlotSpec,
    trace: &[CycleRecord],
    selected_time: Option<f64>,
    height: f32,
) -> Option<usize> {
    ui.horizontal(|ui| {
        let mut title = RichText::new(spec.title).strong();
        if let [only] = spec.series.as_slice() {
            title = title.color(only.color);
        }
        ui.label(title).on_hover_text(help::PLOTS);
        if !spec.unit.is_empty() {
            ui.weak(format!("[{}]", spec.unit));
        }
    });
    let link = Id::unique(TIME_LINK);
    let mut plot = Plot::new(spec.id)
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
    if spec.series.len() > 1 {
        plot = plot.legend(Legend::default().position(Corner::RightTop));
    }
    let response = plot.show(ui, |plot_ui| {
        for series in spec.series {
            plot_ui.line(
                Line::new(series.name, PlotPoints::new(series.points))
                    .color(series.color)
                    .width(1.5),
            );
        }
        if let Some(t) = selected_time {
            plot_ui.vline(VLine::new("", t).color(palette::SELECTED).width(1.5));
        }
    });
    let plot_response = &response.response;
    if plot_response.clicked() {
        let pos = plot_response.interact_pointer_pos()?;
        let time_s = response.transform.value_from_position(pos).x;
        return nearest_cycle(trace, time_s);
    }
    None
}
