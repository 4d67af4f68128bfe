//! The sweep view: a heat map of the original planner's outcome at every fixed (β, γ) of
//! the current map, pending pairs in grey, the live run's fuzzy (β(t), γ(t)) drawn across it
//! up to the shown cycle with that cycle's point marked; hover a cell for its metrics,
//! click it to compare that pair with the live run.

use dwa_planner::evidence::sweep::SweepGrid;
use dwa_planner::Metrics;
use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};

use super::palette::{outcome_rgb, OUTCOME_RGB, SWEEP_PENDING_RGB};

/// What the view draws.
pub struct SweepPicture<'a> {
    /// The pairs.
    pub grid: &'a SweepGrid,
    /// Each pair's result, `None` while pending.
    pub results: &'a [Option<Metrics>],
    /// The live run's (β, γ) per cycle, up to the shown cycle.
    pub live_path: &'a [(f64, f64)],
}

fn rgb([r, g, b]: [u8; 3]) -> Color32 {
    Color32::from_rgb(r, g, b)
}

/// Left and bottom margins of the heat map for its axis labels, points.
const HEAT_MAP_MARGIN: Vec2 = Vec2::new(34.0, 18.0);

/// The largest side of the heat map, points.
const MAX_SIDE: f32 = 300.0;

/// What the heat map did this frame.
#[derive(Clone, Copy, Debug, Default)]
pub struct HeatMapResponse {
    /// The pair clicked, if any.
    pub clicked: Option<(f64, f64)>,
    /// Where the cells were drawn (without the axis margins).
    pub cells_rect: Option<Rect>,
}

/// Draws the view.
pub fn sweep_heat_map_ui(ui: &mut egui::Ui, picture: &SweepPicture<'_>) -> HeatMapResponse {
    let mut out = HeatMapResponse::default();
    out.clicked = heat_map(ui, picture, &mut out.cells_rect);
    out
}

fn heat_map(
    ui: &mut egui::Ui,
    picture: &SweepPicture<'_>,
    cells_rect: &mut Option<Rect>,
) -> Option<(f64, f64)> {
    let grid = picture.grid;
    let (nb, ng) = (grid.betas.len(), grid.gammas.len());
    if nb == 0 || ng == 0 {
        return None;
    }
    let side = ui.available_width().clamp(120.0, MAX_SIDE);
    let margin = HEAT_MAP_MARGIN;
    let (response, painter) =
        ui.allocate_painter(Vec2::new(side + margin.x, side + margin.y), Sense::click());
    let plot = Rect::from_min_size(
        response.rect.min + Vec2::new(margin.x, 0.0),
        Vec2::splat(side),
    );
    *cells_rect = Some(plot);
    let (cw, ch) = (side / nb as f32, side / ng as f32);
    let cell_rect = |ib: usize, ig: usize| {
        let min = Pos2::new(
            plot.left() + ib as f32 * cw,
            plot.bottom() - (ig + 1) as f32 * ch,
        );
        Rect::from_min_size(min, Vec2::new(cw, ch))
    };
    for ig in 0..ng {
        for ib in 0..nb {
            let colour = match picture.results.get(ig * nb + ib).copied().flatten() {
                Some(metrics) => rgb(outcome_rgb(metrics.outcome.map_or("", |o| o.as_str()))),
                None => rgb(SWEEP_PENDING_RGB),
            };
            painter.rect_filled(cell_rect(ib, ig), 0.0, colour);
        }
    }
    // Weight space → screen: the centres of the first and last cells span the axes.
    let (b0, b1) = (grid.betas[0], grid.betas[nb - 1]);
    let (g0, g1) = (grid.gammas[0], grid.gammas[ng - 1]);
    let to_screen = |(beta, gamma): (f64, f64)| {
        let fx = if b1 > b0 {
            (beta - b0) / (b1 - b0)
        } else {
            0.5
        };
        let fy = if g1 > g0 {
            (gamma - g0) / (g1 - g0)
        } else {
            0.5
        };
        Pos2::new(
            plot.left() + cw / 2.0 + fx as f32 * (side - cw),
            plot.bottom() - ch / 2.0 - fy as f32 * (side - ch),
        )
    };
    if picture.live_path.len() > 1 {
        let points: Vec<Pos2> = picture.live_path.iter().map(|&p| to_screen(p)).collect();
        painter.add(egui::Shape::line(
            points.clone(),
            Stroke::new(3.5, Color32::WHITE),
        ));
        painter.add(egui::Shape::line(points, Stroke::new(1.5, Color32::BLACK)));
    }
    if let Some(&first) = picture.live_path.first() {
        painter.circle(
            to_screen(first),
            4.0,
            Color32::WHITE,
            Stroke::new(1.5, Color32::BLACK),
        );
    }
    if let Some(&now) = picture.live_path.last() {
        painter.circle(
            to_screen(now),
            5.0,
            Color32::BLACK,
            Stroke::new(2.0, Color32::WHITE),
        );
    }
    // Axes.
    let text = ui.visuals().text_color();
    let font = egui::FontId::proportional(11.0);
    painter.text(
        plot.left_bottom() + Vec2::new(0.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("β {b0}"),
        font.clone(),
        text,
    );
    painter.text(
        plot.right_bottom() + Vec2::new(0.0, 2.0),
        egui::Align2::RIGHT_TOP,
        format!("{b1}"),
        font.clone(),
        text,
    );
    painter.text(
        plot.left_bottom() + Vec2::new(-3.0, 0.0),
        egui::Align2::RIGHT_BOTTOM,
        format!("γ {g0}"),
        font.clone(),
        text,
    );
    painter.text(
        plot.left_top() + Vec2::new(-3.0, 0.0),
        egui::Align2::RIGHT_TOP,
        format!("{g1}"),
        font,
        text,
    );

    // The cell under the pointer: its metrics, and a click compares it.
    let hovered = response.hover_pos().filter(|p| plot.contains(*p)).map(|p| {
        let ib = (((p.x - plot.left()) / cw) as usize).min(nb - 1);
        let ig = (((plot.bottom() - p.y) / ch) as usize).min(ng - 1);
        (ib, ig)
    });
    let (ib, ig) = hovered?;
    painter.rect_stroke(
        cell_rect(ib, ig),
        0.0,
        Stroke::new(2.0, Color32::BLACK),
        egui::StrokeKind::Inside,
    );
    let pair = (grid.betas[ib], grid.gammas[ig]);
    let metrics = picture.results.get(ig * nb + ib).copied().flatten();
    let clicked = response.clicked();
    response.on_hover_ui_at_pointer(|ui| {
        ui.label(cell_summary(pair, metrics.as_ref()));
        ui.weak("click: compare this pair with the live run");
    });
    clicked.then_some(pair)
}

/// One cell as text: the pair, and its outcome, steps, path length and clearance.
pub fn cell_summary((beta, gamma): (f64, f64), metrics: Option<&Metrics>) -> String {
    match metrics {
        None => format!("β {beta}, γ {gamma}: pending"),
        Some(m) => format!(
            "β {beta}, γ {gamma}: {} after {} steps\npath {:.2} m, min clearance {:.3} m",
            m.outcome_name(),
            m.steps,
            m.path_length_m,
            m.min_clearance_m
        ),
    }
}

/// The outcome colours, one line.
pub fn sweep_legend_ui(ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        for (name, colour) in OUTCOME_RGB
            .iter()
            .take(4)
            .chain([&("pending", SWEEP_PENDING_RGB)])
        {
            let (rect, _) = ui.allocate_exact_size(Vec2::splat(10.0), Sense::hover());
            ui.painter().rect_filled(rect, 1.0, rgb(*colour));
            ui.small(*name);
        }
    });
}
