//! The bottom panel: the timeline and the plots (both runs overlaid in compare mode).

use super::App;

impl App {
    pub(super) fn plots_ui(&mut self, ui: &mut egui::Ui) {
        // Compare mode: the timeline spans the longer run (the runs are in lockstep, so
        // cycle i is the same time in both), so the one still driving can be scrubbed too.
        let count = self.state.run.trace().len().max(
            self.state
                .compare
                .run
                .as_ref()
                .map_or(0, |r| r.trace().len()),
        );
        let dt_s = self.state.run.params().dt_s;
        crate::ui::timeline_ui(ui, &mut self.state.selected_cycle, count, dt_s);
        if let Some(other) = &self.state.compare.run {
            // Both runs overlaid, one line style each.
            let trace = self.state.run.trace();
            let longer = if other.trace().len() > trace.len() {
                other.trace()
            } else {
                trace
            };
            let main = crate::app::compare::main_label(self.state.run.params());
            let other_label = self.state.compare.label();
            let selected_time_s = self
                .state
                .selected_cycle
                .and_then(|i| longer.get(i))
                .map(|r| r.time_s);
            let clicked = crate::ui::compare_plots_ui(
                ui,
                &[
                    (main.as_str(), trace),
                    (other_label.as_str(), other.trace()),
                ],
                selected_time_s,
            );
            if let Some(t) = clicked {
                if let Some(i) = crate::ui::plots::nearest_cycle(longer, t) {
                    self.state.selected_cycle = Some(i);
                }
            }
        } else if let Some(clicked) =
            crate::ui::plots_ui(ui, self.state.run.trace(), self.state.selected_cycle)
        {
            self.state.selected_cycle = Some(clicked);
        }
    }
}
