//! Small painted widgets the panels share: a value bar (gauge) with its number, and a colour
//! swatch. Each carries an accessible name, so a screen reader (and the UI tests) can read
//! the value it shows.

use egui::{
    Align2, Color32, CornerRadius, FontId, Rect, Response, Role, Sense, Stroke, StrokeKind, Ui,
    Vec2, WidgetInfo,
};

/// What a [`value_bar`] draws.
pub struct BarSpec<'a> {
    /// The value, drawn as a fill from 0.
    pub value: f64,
    /// The value at the right end of the bar (must be > 0; values above are drawn full).
    pub max: f64,
    /// The fill colour.
    pub color: Color32,
    /// The text drawn on the bar (usually the value).
    pub text: &'a str,
    /// The accessible name: what a screen reader says and what tests look up.
    pub accessible_name: &'a str,
    /// Size of the bar in points.
    pub size: Vec2,
    /// Draw a thicker outline (the strongest rule, the chosen item).
    pub highlight: bool,
    /// Tick marks at these values (e.g. the peaks of the output sets).
    pub ticks: &'a [f64],
}

/// A horizontal bar filled to `value / max`, with the text centred on it.
///
/// Non-finite values draw an empty bar; the text is the caller's, so it can say "—".
pub fn value_bar(ui: &mut Ui, spec: &BarSpec<'_>) -> Response {
    let (rect, response) = ui.allocate_exact_size(spec.size, Sense::hover());
    let name = spec.accessible_name.to_owned();
    let value = spec.value;
    response.widget_info(|| WidgetInfo {
        value: value.is_finite().then_some(value),
        ..WidgetInfo::labeled(Role::ProgressIndicator, true, &name)
    });
    if ui.is_rect_visible(rect) {
        paint_bar(ui, rect, spec);
    }
    response
}

fn paint_bar(ui: &Ui, rect: Rect, spec: &BarSpec<'_>) {
    let painter = ui.painter();
    let visuals = ui.visuals();
    let radius = CornerRadius::same(3);
    painter.rect_filled(rect, radius, visuals.extreme_bg_color);
    let fraction = if spec.value.is_finite() && spec.max > 0.0 {
        (spec.value / spec.max).clamp(0.0, 1.0) as f32
    } else {
        0.0
    };
    if fraction > 0.0 {
        let mut fill_rect = rect;
        fill_rect.set_width(rect.width() * fraction);
        painter.rect_filled(fill_rect, radius, spec.color.gamma_multiply(0.85));
    }
    for &tick in spec.ticks {
        if spec.max > 0.0 && tick > 0.0 && tick < spec.max {
            let x = rect.left() + rect.width() * (tick / spec.max) as f32;
            painter.vline(
                x,
                rect.y_range(),
                Stroke::new(1.0, visuals.weak_text_color().gamma_multiply(0.6)),
            );
        }
    }
    let outline = if spec.highlight {
        Stroke::new(2.0, visuals.strong_text_color())
    } else {
        Stroke::new(1.0, visuals.widgets.noninteractive.bg_stroke.color)
    };
    painter.rect_stroke(rect, radius, outline, StrokeKind::Inside);
    let font = FontId::proportional((rect.height() - 4.0).clamp(9.0, 14.0));
    painter.text(
        rect.center(),
        Align2::CENTER_CENTER,
        spec.text,
        font,
        visuals.strong_text_color(),
    );
}

/// A small filled square of a colour, as a legend entry beside a label.
pub fn swatch(ui: &mut Ui, color: Color32) -> Response {
    let size = Vec2::splat(ui.text_style_height(&egui::TextStyle::Body) * 0.8);
    let (rect, response) = ui.allocate_exact_size(size, Sense::hover());
    ui.painter().rect_filled(rect, CornerRadius::same(2), color);
    response
}

/// Format a number for a panel: fixed decimals, "—" for NaN and "∞" for infinities.
pub fn fmt_num(value: f64, decimals: usize) -> String {
    if value.is_nan() {
        "—".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "∞" } else { "−∞" }.to_owned()
    } else {
        format!("{value:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_num;

    #[test]
    fn fmt_num_handles_non_finite() {
        assert_eq!(fmt_num(1.23456, 3), "1.235");
        assert_eq!(fmt_num(f64::NAN, 2), "—");
        assert_eq!(fmt_num(f64::INFINITY, 2), "∞");
        assert_eq!(fmt_num(f64::NEG_INFINITY, 2), "−∞");
    }
}
