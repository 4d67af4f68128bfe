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
    // Fills are mid-tone colours, so the theme's strong text reads over both parts.
    let text_color = visuals.strong_text_color();
    painter.text(
        rect.center(),
        Align2::CENTER_CENTER,
        spec.text,
        font,
        text_color,
    );
}

/// A grid spacer for egui_plot axes with steps of 1, 2 and 5 times a power of ten, so that
/// labelled ticks come about every `label_points` points (egui_plot's default uses powers of
/// ten only, which leaves a short axis with a single label). egui_plot labels ticks at least
/// 60 points apart on x and 20 on y, so pass at least 72 for x and 30 for y. Use it with
/// [`tick_label`] as the axis formatter: egui_plot's own picks decimals for powers of ten.
pub fn nice_grid_spacer(
    label_points: f64,
) -> Box<dyn Fn(egui_plot::GridInput) -> Vec<egui_plot::GridMark>> {
    egui_plot::uniform_grid_spacer(move |input: egui_plot::GridInput| {
        // `base_step_size` is the value spanned by 8 points (the default minimum spacing).
        let per_point = input.base_step_size.abs() / 8.0;
        let major = nice_step(per_point * label_points);
        // Nested steps (each divides the next), so the marks of different thickness agree;
        // the minor ones are too close to be labelled.
        let mantissa = major / 10f64.powf(major.log10().floor());
        let (minor, strong) = if (mantissa - 2.0).abs() < 1e-6 {
            (major / 4.0, major * 5.0)
        } else if (mantissa - 5.0).abs() < 1e-6 {
            (major / 5.0, major * 2.0)
        } else {
            (major / 5.0, major * 10.0)
        };
        [minor, major, strong]
    })
}

/// An axis tick label with as many decimals as the tick's step needs (0.5 → "0.5", 2 → "2").
pub fn tick_label(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let step = mark.step_size.abs();
    let decimals = if step > 0.0 && step.is_finite() {
        (-(step.log10() + 1e-9).floor()).max(0.0) as usize
    } else {
        0
    };
    let text = format!("{:.decimals$}", mark.value);
    // "-0" and "-0.0" read as zero.
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_owned()
    } else {
        text.replace('-', "−")
    }
}

/// The smallest of 1, 2, 5 × 10^k that is at least `x` (`x` > 0; 1 otherwise).
pub fn nice_step(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let power = 10f64.powf(x.log10().floor());
    for factor in [1.0, 2.0, 5.0, 10.0] {
        let step = factor * power;
        if step >= x * (1.0 - 1e-12) {
            return step;
        }
    }
    10.0 * power
}

/// A horizontal colour bar of [`super::palette::score_color`] between two captions, as the
/// legend of a colour map.
pub fn color_bar(ui: &mut Ui, low: &str, high: &str) {
    ui.weak(low);
    let (rect, _) = ui.allocate_exact_size(Vec2::new(60.0, 10.0), Sense::hover());
    let steps = 24;
    for i in 0..steps {
        let t0 = i as f32 / steps as f32;
        let t1 = (i + 1) as f32 / steps as f32;
        let cell = Rect::from_min_max(
            egui::pos2(rect.left() + rect.width() * t0, rect.top()),
            egui::pos2(rect.left() + rect.width() * t1, rect.bottom()),
        );
        let color = super::palette::score_color(f64::from((t0 + t1) * 0.5));
        ui.painter().rect_filled(cell, CornerRadius::ZERO, color);
    }
    ui.weak(high);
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
    use super::{fmt_num, nice_step};

    #[test]
    fn nice_steps_are_one_two_five() {
        assert_eq!(nice_step(0.7), 1.0);
        assert_eq!(nice_step(1.0), 1.0);
        assert_eq!(nice_step(1.3), 2.0);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(7.0), 10.0);
        assert!((nice_step(0.013) - 0.02).abs() < 1e-15);
        assert_eq!(nice_step(0.0), 1.0);
        assert_eq!(nice_step(f64::NAN), 1.0);
    }

    #[test]
    fn tick_labels_have_the_steps_decimals() {
        let mark = |value, step_size| egui_plot::GridMark { value, step_size };
        assert_eq!(super::tick_label(mark(0.5, 0.5), &(0.0..=1.0)), "0.5");
        assert_eq!(super::tick_label(mark(2.0, 2.0), &(0.0..=1.0)), "2");
        assert_eq!(super::tick_label(mark(-0.0, 0.2), &(0.0..=1.0)), "0.0");
        assert_eq!(super::tick_label(mark(-4.0, 2.0), &(0.0..=1.0)), "−4");
        assert_eq!(super::tick_label(mark(0.02, 0.01), &(0.0..=1.0)), "0.02");
    }

    #[test]
    fn fmt_num_handles_non_finite() {
        assert_eq!(fmt_num(1.23456, 3), "1.235");
        assert_eq!(fmt_num(f64::NAN, 2), "—");
        assert_eq!(fmt_num(f64::INFINITY, 2), "∞");
        assert_eq!(fmt_num(f64::NEG_INFINITY, 2), "−∞");
    }
}
