//! The in-app file dialog: a small egui window listing a directory, with a path field.
//! (No native dialog crate: the app stays one dependency-light binary that also runs under
//! Xvfb and in tests.)

use std::path::{Path, PathBuf};

/// What the dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Open,
    Save,
    /// Write an export (trace, table, pictures, fuzzy system).
    Export(super::export::ExportKind),
}

/// One directory entry.
#[derive(Clone, Debug)]
struct Entry {
    name: String,
    is_dir: bool,
}

/// Map file extensions the dialog lists.
pub const MAP_EXTENSIONS: [&str; 6] = ["ron", "yaml", "yml", "map", "png", "pgm"];

/// The dialog's state.
#[derive(Clone, Debug)]
pub struct FileDialog {
    pub mode: Mode,
    dir: PathBuf,
    /// The path field: a file name (relative to `dir`) or a full path.
    pub path_text: String,
    entries: Vec<Entry>,
    error: Option<String>,
}

impl FileDialog {
    /// A dialog showing `dir`, with `file_name` in the path field.
    pub fn new(mode: Mode, dir: PathBuf, file_name: String) -> Self {
        let mut dialog = Self {
            mode,
            dir,
            path_text: file_name,
            entries: Vec::new(),
            error: None,
        };
        dialog.refresh();
        dialog
    }

    fn refresh(&mut self) {
        self.entries.clear();
        self.error = None;
        let extensions: &[&str] = match self.mode {
            Mode::Export(kind) => kind.extensions(),
            Mode::Open | Mode::Save => &MAP_EXTENSIONS,
        };
        match std::fs::read_dir(&self.dir) {
            Ok(read) => {
                for entry in read.flatten() {
                    let name = entry.file_name().to_string_lossy().into_owned();
                    if name.starts_with('.') {
                        continue;
                    }
                    let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
                    let listed = is_dir
                        || Path::new(&name)
                            .extension()
                            .and_then(|e| e.to_str())
                            .is_some_and(|e| extensions.iter().any(|m| e.eq_ignore_ascii_case(m)));
                    if listed {
                        self.entries.push(Entry { name, is_dir });
                    }
                }
                // Directories first, then files, each by name: a stable, readable order.
                self.entries
                    .sort_by(|a, b| b.is_dir.cmp(&a.is_dir).then(a.name.cmp(&b.name)));
            }
            Err(e) => self.error = Some(format!("{}: {e}", self.dir.display())),
        }
    }

    fn go_to(&mut self, dir: PathBuf) {
        self.dir = dir;
        self.refresh();
    }

    /// The chosen path: the path field, relative to the listed directory unless absolute.
    pub fn chosen_path(&self) -> Option<PathBuf> {
        let text = self.path_text.trim();
        if text.is_empty() {
            return None;
        }
        let p = PathBuf::from(text);
        Some(if p.is_absolute() { p } else { self.dir.join(p) })
    }

    /// Shows the dialog. Returns `Some(Some(path))` when confirmed, `Some(None)` when
    /// cancelled, `None` while still open.
    pub fn ui(&mut self, ctx: &egui::Context) -> Option<Option<PathBuf>> {
        let mut result = None;
        let title = match self.mode {
            Mode::Open => "Open map",
            Mode::Save => "Save map as",
            Mode::Export(kind) => kind.title(),
        };
        egui::Window::new(title)
            .collapsible(false)
            .resizable(true)
            .default_size([460.0, 380.0])
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("Up").on_hover_text("parent directory").clicked() {
                        if let Some(parent) = self.dir.parent().map(Path::to_path_buf) {
                            self.go_to(parent);
                        }
                    }
                    ui.label(self.dir.display().to_string());
                });
                ui.separator();
                let mut open_dir = None;
                let mut confirm = false;
                egui::ScrollArea::vertical()
                    .max_height(240.0)
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        if let Some(error) = &self.error {
                            ui.colored_label(ui.visuals().error_fg_color, error);
                        }
                        if self.entries.is_empty() && self.error.is_none() {
                            ui.weak("(no map files here)");
                        }
                        for entry in &self.entries {
                            let label = if entry.is_dir {
                                format!("[dir] {}", entry.name)
                            } else {
                                entry.name.clone()
                            };
                            let selected = !entry.is_dir && self.path_text == entry.name;
                            let response = ui.selectable_label(selected, label);
                            if response.clicked() {
                                if entry.is_dir {
                                    open_dir = Some(self.dir.join(&entry.name));
                                } else {
                                    self.path_text = entry.name.clone();
                                }
                            }
                            if response.double_clicked() && !entry.is_dir {
                                confirm = true;
                            }
                        }
                    });
                if let Some(dir) = open_dir {
                    self.go_to(dir);
                }
                ui.separator();
                ui.horizontal(|ui| {
                    ui.label("File:");
                    let edit = ui.add(
                        egui::TextEdit::singleline(&mut self.path_text)
                            .desired_width(f32::INFINITY)
                            .hint_text("name.ron or a full path"),
                    );
                    if edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                        confirm = true;
                    }
                });
                ui.horizontal(|ui| {
                    let verb = match self.mode {
                        Mode::Open => "Open",
                        Mode::Save => "Save",
                        Mode::Export(_) => "Export",
                    };
                    if ui
                        .add_enabled(self.chosen_path().is_some(), egui::Button::new(verb))
                        .clicked()
                    {
                        confirm = true;
                    }
                    if ui.button("Cancel").clicked() {
                        result = Some(None);
                    }
                });
                if confirm {
                    if let Some(path) = self.chosen_path() {
                        if path.is_dir() {
                            self.go_to(path);
                            self.path_text.clear();
                        } else {
                            result = Some(Some(path));
                        }
                    }
                }
            });
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_directories_then_map_files_and_resolves_relative_names() {
        let dir = std::env::temp_dir().join(format!("dwa-dialog-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).expect("temp dir");
        for name in ["b.ron", "a.yaml", "notes.txt", ".hidden.ron"] {
            std::fs::write(dir.join(name), "").expect("temp file");
        }
        let mut dialog = FileDialog::new(Mode::Open, dir.clone(), String::new());
        let names: Vec<&str> = dialog.entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["sub", "a.yaml", "b.ron"]);
        assert!(
            dialog.chosen_path().is_none(),
            "an empty field chooses nothing"
        );
        dialog.path_text = "b.ron".into();
        assert_eq!(dialog.chosen_path(), Some(dir.join("b.ron")));
        dialog.path_text = "/elsewhere/x.ron".into();
        assert_eq!(
            dialog.chosen_path(),
            Some(PathBuf::from("/elsewhere/x.ron"))
        );
        let missing = FileDialog::new(Mode::Open, dir.join("nope"), String::new());
        assert!(missing.error.is_some(), "an unreadable directory says so");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
