//! The dialogs: the file dialog (open, save, export), the new-map form, the unsaved-edits
//! prompt and the offer to restore an earlier session's unsaved edits.

use std::path::PathBuf;

use super::App;
use crate::app::file_dialog::{FileDialog, Mode};
use crate::app::state::Pending;
use crate::editor::generate;

/// Settings of the "New map" dialog.
#[derive(Clone, Debug)]
pub(super) struct NewMapForm {
    pub(super) width_m: f64,
    pub(super) height_m: f64,
    pub(super) resolution_m: f64,
}

impl Default for NewMapForm {
    fn default() -> Self {
        Self {
            width_m: 12.0,
            height_m: 12.0,
            resolution_m: 0.5,
        }
    }
}

impl App {
    pub(super) fn dialogs_ui(&mut self, ctx: &egui::Context) {
        if let Some(dialog) = &mut self.file_dialog {
            if let Some(answer) = dialog.ui(ctx) {
                let mode = dialog.mode;
                self.file_dialog = None;
                if let Some(path) = answer {
                    match mode {
                        Mode::Open => self.state.request_open(path),
                        Mode::Save => {
                            self.state.save_as(&path);
                        }
                        Mode::Export(kind) => {
                            let ppp = ctx.pixels_per_point();
                            let size = ctx.content_rect().size() * ppp;
                            let window_px = [size.x.round() as u32, size.y.round() as u32];
                            crate::app::export::export_from_app(self, kind, &path, window_px, ppp);
                        }
                    }
                }
            }
        }

        if let Some(form) = &mut self.new_map {
            let mut close = false;
            let mut create = None;
            egui::Window::new("New map")
                .collapsible(false)
                .resizable(false)
                .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
                .show(ctx, |ui| {
                    egui::Grid::new("new_map_grid")
                        .num_columns(2)
                        .show(ui, |ui| {
                            ui.label("width");
                            ui.add(
                                egui::DragValue::new(&mut form.width_m)
                                    .range(0.5..=2000.0)
                                    .suffix(" m"),
                            );
                            ui.end_row();
                            ui.label("height");
                            ui.add(
                                egui::DragValue::new(&mut form.height_m)
                                    .range(0.5..=2000.0)
                                    .suffix(" m"),
                            );
                            ui.end_row();
                            ui.label("resolution");
                            ui.add(
                                egui::DragValue::new(&mut form.resolution_m)
                                    .range(0.01..=5.0)
                                    .speed(0.01)
                                    .suffix(" m/cell"),
                            );
                            ui.end_row();
                        });
                    let cells = [
                        (form.width_m / form.resolution_m).round(),
                        (form.height_m / form.resolution_m).round(),
                    ];
                    ui.weak(format!("{} × {} cells", cells[0], cells[1]));
                    ui.horizontal(|ui| {
                        if ui.button("Create").clicked() {
                            create = Some(generate::new_map(
                                form.width_m,
                                form.height_m,
                                form.resolution_m,
                            ));
                        }
                        if ui.button("Cancel").clicked() {
                            close = true;
                        }
                    });
                });
            match create {
                Some(Ok(map)) => {
                    self.new_map = None;
                    self.state.request_new_map(map);
                }
                Some(Err(message)) => self.state.notices.error(message),
                None if close => self.new_map = None,
                None => {}
            }
        }

        if let Some(pending) = &self.state.pending {
            let what = match pending {
                Pending::Open(path) => format!("open {}", path.display()),
                Pending::Replace(_) => "start a new map".to_string(),
                Pending::Quit => "quit".to_string(),
            };
            let can_save = self.state.file.is_some();
            let mut answer: Option<Option<bool>> = None;
            egui::Modal::new(egui::Id::unique("unsaved_prompt")).show(ctx, |ui| {
                ui.heading("Unsaved edits");
                ui.label(format!(
                    "{} has edits that are not saved. Save them before you {what}?",
                    self.state.display_name()
                ));
                ui.horizontal(|ui| {
                    if ui
                        .add_enabled(can_save, egui::Button::new("Save"))
                        .on_disabled_hover_text("no file yet: cancel and use Save as…")
                        .clicked()
                    {
                        answer = Some(Some(true));
                    }
                    if ui.button("Discard edits").clicked() {
                        answer = Some(Some(false));
                    }
                    if ui.button("Cancel").clicked() {
                        answer = Some(None);
                    }
                });
            });
            if let Some(answer) = answer {
                self.state.resolve_pending(answer);
            }
        }

        if let Some(found) = &self.recovery_offer {
            let mut answer = None;
            let origin = found
                .origin
                .as_ref()
                .map(|p| format!(" (edits of {})", p.display()))
                .unwrap_or_default();
            egui::Modal::new(egui::Id::unique("recovery_prompt")).show(ctx, |ui| {
                ui.heading("Restore unsaved edits?");
                ui.label(format!(
                    "The last session ended with unsaved edits{origin}. They were kept in the \
                     recovery file."
                ));
                ui.horizontal(|ui| {
                    if ui.button("Restore").clicked() {
                        answer = Some(true);
                    }
                    if ui.button("Discard").clicked() {
                        answer = Some(false);
                    }
                });
            });
            if let Some(restore) = answer {
                let origin = found.origin.clone();
                self.recovery_offer = None;
                self.restore_recovery(restore, origin);
            }
        }
    }

    pub(super) fn save_or_ask(&mut self) {
        if self.state.file.is_some() {
            self.state.save();
        } else {
            self.open_dialog(Mode::Save);
        }
    }

    pub(super) fn open_dialog(&mut self, mode: Mode) {
        let dir = self
            .state
            .file
            .as_ref()
            .and_then(|p| p.parent().map(|d| d.to_path_buf()))
            .filter(|d| d.is_dir())
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("."));
        let name = match mode {
            Mode::Open => String::new(),
            Mode::Save => self
                .state
                .file
                .as_ref()
                .and_then(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "map.ron".to_string()),
            Mode::Export(kind) => kind.default_name().to_string(),
        };
        self.file_dialog = Some(FileDialog::new(mode, dir, name));
    }

    pub(super) fn restore_recovery(&mut self, restore: bool, origin: Option<PathBuf>) {
        let Some(recovery) = self.state.recovery.clone() else {
            return;
        };
        if !restore {
            recovery.remove();
            return;
        }
        match recovery.load() {
            Ok(map) => {
                self.state.install_map(map, origin);
                // Still unsaved: the recovered edits are not in the file yet.
                self.state.dirty = true;
            }
            Err(message) => self
                .state
                .notices
                .error(format!("the recovery file could not be read: {message}")),
        }
    }
}
