//! The picture of a weight sweep: a heat map over (β, γ) with axis labels and a colour bar
//! or legend, and the improved planner's own (β(t), γ(t)) drawn across it, start and end
//! marked, its result beside it.
//!
//! Drawn with plotters into a pixel buffer (axes, ticks and text layout are its job), with
//! the font the app uses, and written as PNG by the `image` crate.

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use super::sweep::{ImprovedRun, SweepCell, SweepMetric};
use crate::ui::palette;

/// Picture size, pixels.
const WIDTH: u32 = 1040;
const HEIGHT: u32 = 780;
/// Width of the panel right of the chart (legend and result).
const PANEL: u32 = 270;

/// What the picture shows.
pub struct HeatMap<'a> {
    /// The map's name (or the set's).
    pub title: String,
    /// β values (columns).
    pub betas: &'a [f64],
    /// γ values (rows).
    pub gammas: &'a [f64],
    /// One per pair, γ-major.
    pub cells: &'a [SweepCell],
    /// What the colour is.
    pub metric: SweepMetric,
    /// The improved planner's runs (one per map).
    pub improved: &'a [ImprovedRun],
}

const fn colour([r, g, b]: [u8; 3]) -> RGBColor {
    RGBColor(r, g, b)
}

const NO_VALUE: RGBColor = colour(palette::SWEEP_PENDING_RGB);

/// A perceptually ordered ramp (dark blue → teal → yellow) at `t` in [0, 1].
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let i = STOPS
        .iter()
        .position(|(at, _)| *at >= t)
        .unwrap_or(4)
        .max(1);
    let (t0, a) = STOPS[i - 1];
    let (t1, b) = STOPS[i];
    let f = (t - t0) / (t1 - t0);
    let mix = |k: usize| (a[k] + (b[k] - a[k]) * f).round() as u8;
    RGBColor(mix(0), mix(1), mix(2))
}

/// The value a cell is coloured by, for the continuous metrics.
fn value(cell: &SweepCell, metric: SweepMetric) -> Option<f64> {
    match metric {
        SweepMetric::Outcome => None,
        SweepMetric::Success => (cell.runs > 0).then_some(cell.success_rate),
        SweepMetric::Steps => cell.mean_steps,
        SweepMetric::Clearance => cell.mean_min_clearance_m,
    }
}

fn outcome_colour(outcome: Option<&str>) -> RGBColor {
    colour(palette::outcome_rgb(outcome.unwrap_or("")))
}

/// Half the spacing of `values` (1 for a single value), for the cells' extent.
fn half_step(values: &[f64]) -> f64 {
    match values {
        [a, b, ..] => (b - a).abs() / 2.0,
        _ => 0.5,
    }
}

/// The heat map as PNG bytes.
pub fn draw_heat_map(map: &HeatMap<'_>) -> Result<Vec<u8>, String> {
    // Registering the same font again is harmless; failing means the bytes are no font.
    register_font(
        "sans-serif",
        FontStyle::Normal,
        epaint_default_fonts::UBUNTU_LIGHT,
    )
    .map_err(|_| "the chart font could not be loaded".to_string())?;
    let mut pixels = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    draw_into(map, &mut pixels)
        .map_err(|error| format!("cannot draw the sweep picture: {error}"))?;
    let image = image::RgbImage::from_raw(WIDTH, HEIGHT, pixels)
        .ok_or_else(|| "the picture buffer has the wrong size".to_string())?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|error| format!("cannot encode the PNG: {error}"))?;
    Ok(png)
}

fn draw_into(map: &HeatMap<'_>, pixels: &mut [u8]) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::with_buffer(pixels, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE)?;
    let (chart_area, panel) = root.split_horizontally(WIDTH - PANEL);
    let (hb, hg) = (half_step(map.betas), half_step(map.gammas));
    let (b0, b1) = (
        map.betas.first().copied().unwrap_or(0.0),
        map.betas.last().copied().unwrap_or(0.0),
    );
    let (g0, g1) = (
        map.gammas.first().copied().unwrap_or(0.0),
        map.gammas.last().copied().unwrap_or(0.0),
    );
    let caption = match map.metric {
        SweepMetric::Outcome => "outcome",
        SweepMetric::Success => "share of maps reached",
        SweepMetric::Steps => "steps to the goal",
        SweepMetric::Clearance => "minimum clearance (m)",
    };
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(
            format!("{}: original DWA, {caption} per fixed (β, γ)", map.title),
            ("sans-serif", 22),
        )
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(58)
        .build_cartesian_2d((b0 - hb)..(b1 + hb), (g0 - hg)..(g1 + hg))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("β (clearance weight)")
        .y_desc("γ (velocity weight)")
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()?;

    // Cells.
    let values: Vec<f64> = map
        .cells
        .iter()
        .filter_map(|c| value(c, map.metric))
        .collect();
    let (lo, hi) = match map.metric {
        SweepMetric::Success => (0.0, 1.0),
        _ => (
            values.iter().copied().fold(f64::INFINITY, f64::min),
            values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ),
    };
    let scale = |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 1.0 };
    chart.draw_series(map.cells.iter().map(|cell| {
        let colour = match map.metric {
            SweepMetric::Outcome => outcome_colour(cell.outcome.as_deref()),
            metric => value(cell, metric).map_or(NO_VALUE, |v| ramp(scale(v))),
        };
        Rectangle::new(
            [
                (cell.beta - hb, cell.gamma - hg),
                (cell.beta + hb, cell.gamma + hg),
            ],
            colour.filled(),
        )
    }))?;

    // The improved planner's weights over its run(s): one bold line for one map, faint
    // lines for a set.
    let one = map.improved.len() == 1;
    for run in map.improved.iter().take(200) {
        let points: Vec<(f64, f64)> = run.weights.clone();
        if one {
            chart.draw_series(LineSeries::new(points.clone(), WHITE.stroke_width(5)))?;
            chart.draw_series(LineSeries::new(points.clone(), BLACK.stroke_width(2)))?;
        } else {
            chart.draw_series(LineSeries::new(
                points.clone(),
                BLACK.mix(0.25).stroke_width(1),
            ))?;
        }
        if let (Some(&start), Some(&end)) = (points.first(), points.last()) {
            let size = if one { 7 } else { 3 };
            chart.draw_series([
                Circle::new(start, size, WHITE.filled()),
                Circle::new(start, size, BLACK.stroke_width(2)),
            ])?;
            let (px, py) = chart.backend_coord(&end);
            let square = [(px - size, py - size), (px + size, py + size)];
            chart_area.draw(&Rectangle::new(square, BLACK.filled()))?;
        }
    }

    draw_panel(&panel, map, lo, hi)?;
    root.present()?;
    Ok(())
}

/// The legend or colour bar, and the improved planner's result.
fn draw_panel(
    panel: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    map: &HeatMap<'_>,
    lo: f64,
    hi: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let text = |s: &str, y: i32, size: i32| {
        Text::new(s.to_string(), (10, y), ("sans-serif", size).into_font())
    };
    let mut y = 70;
    if map.metric == SweepMetric::Outcome {
        panel.draw(&text("outcome", y, 18))?;
        y += 30;
        for (name, rgb) in palette::OUTCOME_RGB {
            panel.draw(&Rectangle::new(
                [(10, y), (34, y + 20)],
                colour(rgb).filled(),
            ))?;
            panel.draw(&Text::new(
                name.to_string(),
                (44, y + 2),
                ("sans-serif", 16).into_font(),
            ))?;
            y += 28;
        }
    } else {
        let label = match map.metric {
            SweepMetric::Success => "share reached",
            SweepMetric::Steps => "mean steps (reached)",
            _ => "mean min clearance, m",
        };
        panel.draw(&text(label, y, 18))?;
        y += 30;
        let bar = 260;
        for k in 0..bar {
            let t = 1.0 - k as f64 / (bar - 1) as f64;
            panel.draw(&Rectangle::new(
                [(10, y + k), (40, y + k + 1)],
                ramp(t).filled(),
            ))?;
        }
        for (k, t) in [(0, 1.0), (bar / 2, 0.5), (bar - 1, 0.0)] {
            let v = lo + (hi - lo) * t;
            let label = if map.metric == SweepMetric::Steps {
                format!("{v:.0}")
            } else {
                format!("{v:.2}")
            };
            panel.draw(&Text::new(
                label,
                (48, y + k - 8),
                ("sans-serif", 16).into_font(),
            ))?;
        }
        y += bar + 12;
        panel.draw(&Rectangle::new([(10, y), (40, y + 18)], NO_VALUE.filled()))?;
        panel.draw(&Text::new(
            "not reached".to_string(),
            (48, y + 1),
            ("sans-serif", 16).into_font(),
        ))?;
        y += 30;
    }
    y += 20;
    panel.draw(&text("improved DWA (fuzzy):", y, 18))?;
    y += 26;
    let reached = map
        .improved
        .iter()
        .filter(|r| r.outcome == "reached")
        .count();
    let lines: Vec<String> = match map.improved {
        [only] => vec![
            format!("{} in {} steps", only.outcome, only.steps),
            format!(
                "{:.2} m, clearance {:.2} m",
                only.path_length_m, only.min_clearance_m
            ),
        ],
        runs => vec![format!("{reached}/{} maps reached", runs.len())],
    };
    for line in lines {
        panel.draw(&text(&line, y, 16))?;
        y += 22;
    }
    y += 12;
    panel.draw(&text("line: its (β, γ) over the run", y, 15))?;
    y += 26;
    panel.draw(&Circle::new((18, y + 8), 6, BLACK.stroke_width(2)))?;
    panel.draw(&Text::new(
        "start".to_string(),
        (30, y),
        ("sans-serif", 15).into_font(),
    ))?;
    panel.draw(&Rectangle::new([(82, y + 2), (94, y + 14)], BLACK.filled()))?;
    panel.draw(&Text::new(
        "end".to_string(),
        (100, y),
        ("sans-serif", 15).into_font(),
    ))?;
    Ok(())
}
