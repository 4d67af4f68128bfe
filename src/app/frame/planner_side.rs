//! The planner side on the right: run metrics (both planners in compare mode), fuzzy
//! weights and rules, membership functions, velocity space, the candidate inspector, the
//! parameters and the fuzzy-system editor.

use super::App;

impl App {
    pub(super) fn planner_ui(&mut self, ui: &mut egui::Ui) {
        let record = self.shown_record().cloned();
        ui.heading("Run");
        match &self.state.compare.run {
            Some(other) => {
                // Compare mode: both planners side by side, like the paper's Table 5.
                let main = crate::app::compare::main_label(self.state.run.params());
                let other_label = self.state.compare.label();
                crate::ui::metrics_table_ui(
                    ui,
                    "compare",
                    &[
                        (main.as_str(), &self.state.run.metrics()),
                        (other_label.as_str(), &other.metrics()),
                    ],
                );
            }
            None => crate::ui::metrics_ui(ui, &self.state.run.metrics()),
        }
        if self.state.compare.enabled {
            self.compare_settings_ui(ui);
        }
        ui.separator();
        ui.heading("Fuzzy weights");
        crate::ui::fuzzy_gauges_ui(
            ui,
            record.as_ref(),
            &self.state.fuzzy,
            self.state.run.params().improvements.fuzzy_weights,
        );
        ui.add_space(4.0);
        let strengths = record
            .as_ref()
            .map(|r| r.rule_strengths.clone())
            .unwrap_or_default();
        crate::ui::rules_ui(ui, &self.state.fuzzy, &strengths);
        ui.separator();
        egui::CollapsingHeader::new("Membership functions")
            .default_open(false)
            .show(ui, |ui| {
                self.fuzzy_views.ui(
                    ui,
                    &self.state.fuzzy,
                    self.state.run.trace(),
                    self.state.selected_cycle,
                );
            });
        let count = record
            .as_ref()
            .and_then(|r| r.candidates.as_ref())
            .map_or(0, Vec::len);
        if self.inspected.is_some_and(|i| i >= count) {
            self.inspected = None;
        }
        egui::CollapsingHeader::new("Velocity space (this cycle's candidates)")
            .default_open(self.expand_views)
            .show(ui, |ui| self.velocity_space_ui(ui, record.as_ref()));
        self.sweep_section_ui(ui);
        // The inspector stands on its own, so a candidate picked on the canvas is explained
        // without opening velocity space.
        if let (Some(record), Some(index)) = (record.as_ref(), self.inspected) {
            ui.separator();
            ui.horizontal(|ui| {
                ui.heading("Candidate inspector");
                if ui.small_button("Clear").clicked() {
                    self.inspected = None;
                }
            });
            // Its own scroll area, so that a wide breakdown does not widen the panel (the
            // canvas would shrink and refit under the cursor that just picked).
            egui::ScrollArea::horizontal()
                .id_salt("candidate inspector")
                .show(ui, |ui| {
                    crate::ui::candidate_inspector_ui(ui, record, index, self.state.run.params());
                });
        }
        ui.separator();
        ui.heading("Planner");
        let mut params = self.state.params.clone();
        if crate::ui::params_ui(ui, &mut params) {
            self.state.set_params(params);
        }
        ui.separator();
        egui::CollapsingHeader::new("Edit the fuzzy system")
            .default_open(false)
            .show(ui, |ui| self.fuzzy_editor_ui(ui));
    }

    /// The original planner's fixed β and γ (compare mode), with the paper's pairs.
    pub(super) fn compare_settings_ui(&mut self, ui: &mut egui::Ui) {
        use crate::app::compare::{CompareWith, PAPER_PAIRS, WEIGHT_RANGE};
        ui.add_space(4.0);
        let mut with = self.state.compare.with;
        ui.horizontal(|ui| {
            ui.label("compare with");
            ui.radio_value(&mut with, CompareWith::Original, "original DWA")
                .on_hover_text(crate::app::compare::HELP);
            ui.radio_value(&mut with, CompareWith::OtherGuidance, "local vs guided")
                .on_hover_text(
                    "The same planner as the main run with the global path switched the \
                     other way: the paper's local planner beside guided navigation.",
                );
        });
        ui.horizontal(|ui| {
            ui.label("");
            ui.radio_value(&mut with, CompareWith::OtherMovers, "static vs predict")
                .on_hover_text(
                    "The same planner as the main run treating the map's moving obstacles the \
                     other way: static (where they are now, as obstacles that do not move) beside \
                     predict (extrapolated at constant velocity). No effect on a map without movers.",
                );
        });
        if with != self.state.compare.with {
            self.state.set_compare_with(with);
        }
        if matches!(with, CompareWith::OtherGuidance | CompareWith::OtherMovers) {
            return;
        }
        ui.label("Original DWA (Eq. 6), fixed weights")
            .on_hover_text(crate::app::compare::HELP);
        let (mut beta, mut gamma) = (self.state.compare.beta, self.state.compare.gamma);
        let mut changed = false;
        ui.horizontal(|ui| {
            let label = ui.label("compare β");
            changed |= ui
                .add(
                    egui::DragValue::new(&mut beta)
                        .range(WEIGHT_RANGE)
                        .speed(0.01)
                        .fixed_decimals(2),
                )
                .labelled_by(label.id)
                .on_hover_text(crate::ui::help::BETA_FIXED)
                .changed();
            let label = ui.label("compare γ");
            changed |= ui
                .add(
                    egui::DragValue::new(&mut gamma)
                        .range(WEIGHT_RANGE)
                        .speed(0.01)
                        .fixed_decimals(2),
                )
                .labelled_by(label.id)
                .on_hover_text(crate::ui::help::GAMMA_FIXED)
                .changed();
        });
        ui.horizontal_wrapped(|ui| {
            ui.weak("paper:");
            for (b, g) in PAPER_PAIRS {
                let current = b == beta && g == gamma;
                if ui
                    .selectable_label(current, format!("{b}, {g}"))
                    .on_hover_text(format!("β = {b}, γ = {g} (Figure 5, Tables 5 and 6)"))
                    .clicked()
                {
                    (beta, gamma) = (b, g);
                    changed = true;
                }
            }
        });
        if changed {
            self.state.set_compare_weights(beta, gamma);
        }
    }

    pub(super) fn velocity_space_ui(
        &mut self,
        ui: &mut egui::Ui,
        record: Option<&dwa_planner::CycleRecord>,
    ) {
        let trace = self.state.run.trace();
        let shown = crate::ui::shown_cycle(self.state.selected_cycle, trace.len());
        // The robot's velocity when the shown cycle began: the previous cycle's command.
        let current = shown
            .and_then(|i| i.checked_sub(1))
            .and_then(|i| trace.get(i))
            .map(|r| r.twist)
            .unwrap_or_default();
        let response = crate::ui::velocity_space_ui(
            ui,
            record,
            current,
            self.state.run.params(),
            self.inspected,
            self.canvas.view.colour_by,
        );
        if let Some(clicked) = response.clicked {
            self.inspected = Some(clicked);
        }
    }

    pub(super) fn fuzzy_editor_ui(&mut self, ui: &mut egui::Ui) {
        use crate::ui::FuzzyEditorAction;
        match self.fuzzy_editor.ui(ui, &mut self.state.fuzzy) {
            FuzzyEditorAction::None => {}
            FuzzyEditorAction::Applied => self.state.reset_run(),
            FuzzyEditorAction::Save(path) => {
                match crate::ui::save_fuzzy_file(&path, &self.state.fuzzy) {
                    Ok(()) => self
                        .fuzzy_editor
                        .set_status(format!("saved {}", path.display()), true),
                    Err(message) => self.fuzzy_editor.set_status(message, false),
                }
            }
            FuzzyEditorAction::Load(path) => match crate::ui::load_fuzzy_file(&path) {
                Ok(system) => {
                    self.state.fuzzy = system;
                    self.state.reset_run();
                    self.fuzzy_editor
                        .set_status(format!("loaded {}", path.display()), true);
                }
                Err(message) => self.fuzzy_editor.set_status(message, false),
            },
        }
    }

    pub(super) fn shown_record(&self) -> Option<&dwa_planner::CycleRecord> {
        let trace = self.state.run.trace();
        crate::ui::shown_cycle(self.state.selected_cycle, trace.len()).and_then(|i| trace.get(i))
    }
}
