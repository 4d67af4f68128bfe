//! The toolbar: files, export, playback, compare, undo and the view switches.

use super::dialogs::NewMapForm;
use super::App;
use crate::app::file_dialog::Mode;
use crate::app::playback::SPEEDS;

impl App {
    pub(super) fn toolbar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.strong("DWA Studio");
            ui.separator();
            if ui.button("New…").on_hover_text("a new empty map").clicked() {
                self.new_map = Some(NewMapForm::default());
            }
            if ui
                .button("Open…")
                .on_hover_text("open a map (Ctrl+O)")
                .clicked()
            {
                self.open_dialog(Mode::Open);
            }
            if ui
                .add_enabled(self.state.file.is_some(), egui::Button::new("Save"))
                .on_hover_text("save to the current file (Ctrl+S)")
                .clicked()
            {
                self.state.save();
            }
            if ui.button("Save as…").clicked() {
                self.open_dialog(Mode::Save);
            }
            ui.menu_button("Export", |ui| {
                for kind in crate::app::export::ExportKind::ALL {
                    if ui.button(kind.title()).clicked() {
                        self.open_dialog(Mode::Export(kind));
                    }
                }
            });
            ui.separator();
            let play_label = if self.state.playback.playing {
                "Pause"
            } else {
                "Play"
            };
            if ui.button(play_label).on_hover_text("Space").clicked() {
                self.toggle_play();
            }
            if ui
                .add_enabled(!self.state.finished(), egui::Button::new("Step"))
                .on_hover_text("one cycle (Right arrow)")
                .clicked()
            {
                self.state.playback.stop();
                self.state.step_once();
            }
            if ui.button("Reset").on_hover_text("R").clicked() {
                self.state.reset_run();
            }
            let speed = self.state.playback.speed();
            egui::ComboBox::from_label("speed")
                .selected_text(speed.label())
                .show_ui(ui, |ui| {
                    for (i, s) in SPEEDS.iter().enumerate() {
                        ui.selectable_value(&mut self.state.playback.speed_index, i, s.label());
                    }
                });
            ui.separator();
            let mut compare = self.state.compare.enabled;
            if ui
                .checkbox(&mut compare, "Compare")
                .on_hover_text(crate::app::compare::HELP)
                .changed()
            {
                self.state.set_compare(compare);
            }
            ui.separator();
            if ui
                .add_enabled(self.state.history.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z")
                .clicked()
            {
                self.state.undo();
            }
            if ui
                .add_enabled(self.state.history.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z / Ctrl+Y")
                .clicked()
            {
                self.state.redo();
            }
            ui.separator();
            let view = &mut self.canvas.view;
            ui.checkbox(&mut view.candidates, "candidates");
            crate::ui::colour_by_ui(ui, &mut view.colour_by, self.state.run.params());
            ui.checkbox(&mut view.distance_field, "distance field");
            ui.checkbox(&mut view.grid_lines, "grid lines");
            if ui
                .button("Fit")
                .on_hover_text("fit the map to the canvas")
                .clicked()
            {
                self.canvas.request_fit();
            }
        });
    }

    pub(super) fn toggle_play(&mut self) {
        if self.state.finished() && !self.state.playback.playing {
            // Play on a finished run starts it over.
            self.state.reset_run();
        }
        self.state.playback.toggle();
    }
}
