//! The timeline scrubber: a slider over the cycles of a run, with step buttons and a "Live"
//! switch that follows the newest cycle.

use egui::{Slider, Ui};

use super::help;

/// The cycle a view should show: the selected one, or the newest when following live.
/// `None` when the run has no cycle yet.
pub fn shown_cycle(selected: Option<usize>, cycle_count: usize) -> Option<usize> {
    match selected {
        Some(index) if index < cycle_count => Some(index),
        _ => cycle_count.checked_sub(1),
    }
}

/// The scrubber. `selected` is `None` while following the newest cycle ("Live"), or the
/// index of the cycle being looked at. Returns `true` when the user changed it.
///
/// `dt_s` is only used to show the time of the cycle.
pub fn timeline_ui(
    ui: &mut Ui,
    selected: &mut Option<usize>,
    cycle_count: usize,
    dt_s: f64,
) -> bool {
    let before = *selected;
    // A selection beyond the run (after a reset) falls back to live.
    if selected.is_some_and(|i| i >= cycle_count) {
        *selected = None;
    }
    ui.horizontal(|ui| {
        let mut live = selected.is_none();
        if ui
            .toggle_value(&mut live, "Live")
            .on_hover_text(help::TIMELINE)
            .changed()
        {
            *selected = if live {
                None
            } else {
                cycle_count.checked_sub(1)
            };
        }
        let Some(last) = cycle_count.checked_sub(1) else {
            ui.weak("no cycles yet");
            return;
        };
        let mut index = selected.unwrap_or(last);
        let step_button =
            |ui: &mut Ui, text: &str, hint: &str| ui.button(text).on_hover_text(hint).clicked();
        if step_button(ui, "«", "First cycle") {
            index = 0;
        }
        if step_button(ui, "‹", "Previous cycle") {
            index = index.saturating_sub(1);
        }
        // Leave room for the slider's name, the two buttons after it and the reading.
        let width = (ui.available_width() - 270.0).max(80.0);
        ui.spacing_mut().slider_width = width;
        let slider = ui
            .add(
                Slider::new(&mut index, 0..=last)
                    .text("cycle")
                    .show_value(false)
                    .clamping(egui::SliderClamping::Always),
            )
            .on_hover_text(help::TIMELINE);
        if step_button(ui, "›", "Next cycle") {
            index = (index + 1).min(last);
        }
        if step_button(ui, "»", "Newest cycle") {
            index = last;
        }
        let changed_index = index != selected.unwrap_or(last) || slider.changed();
        if changed_index {
            // Scrubbing to the newest cycle keeps looking at it; "Live" follows new ones.
            *selected = Some(index.min(last));
        }
        let shown = selected.unwrap_or(last);
        ui.weak(format!(
            "{} / {} · t = {:.1} s",
            shown + 1,
            cycle_count,
            shown as f64 * dt_s
        ));
    });
    *selected != before
}

#[cfg(test)]
mod tests {
    use super::shown_cycle;

    #[test]
    fn shown_cycle_follows_live_and_clamps() {
        assert_eq!(shown_cycle(None, 0), None);
        assert_eq!(shown_cycle(None, 5), Some(4));
        assert_eq!(shown_cycle(Some(2), 5), Some(2));
        assert_eq!(shown_cycle(Some(9), 5), Some(4));
    }
}
