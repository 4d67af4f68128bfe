//! The fuzzy editor: change the triangles of every set and the labels of the rules, see the
//! result validated at once (it is applied only when valid), restore the paper's system, and
//! save or load it as a file.
//!
//! The editor keeps a draft; the app owns the applied [`FuzzySystem`] and does the file
//! dialogs. Saving and loading go through [`save_fuzzy_file`] and [`load_fuzzy_file`], which
//! the app calls with the path the user chose.

use std::path::{Path, PathBuf};

use dwa_planner::{FuzzySystem, VarId};
use egui::{CollapsingHeader, ComboBox, DragValue, Grid, RichText, TextEdit, Ui};

use super::help;
use super::palette;

/// What the editor asks of the app this frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FuzzyEditorAction {
    /// Nothing.
    None,
    /// The applied system was replaced by a valid edit (the app should rebuild its run).
    Applied,
    /// The user asked to save the applied system to this path.
    Save(PathBuf),
    /// The user asked to load a system from this path.
    Load(PathBuf),
}

/// The editor's own state: the draft being edited and the path field.
pub struct FuzzyEditor {
    draft: FuzzySystem,
    /// The applied system the draft was last in step with: when the app's system changes
    /// (loaded, restored elsewhere) the draft follows it.
    synced: FuzzySystem,
    path: String,
    status: Option<(String, bool)>,
}

impl FuzzyEditor {
    /// An editor on `system`, with a default file name for saving.
    pub fn new(system: &FuzzySystem) -> Self {
        Self {
            draft: system.clone(),
            synced: system.clone(),
            path: "fuzzy.ron".to_owned(),
            status: None,
        }
    }

    /// The draft being edited (may be invalid).
    pub fn draft(&self) -> &FuzzySystem {
        &self.draft
    }

    /// Show the result of a save or load the app did (`ok` colours it).
    pub fn set_status(&mut self, message: impl Into<String>, ok: bool) {
        self.status = Some((message.into(), ok));
    }

    /// The path in the editor's file field.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// Set the file field (e.g. after a file dialog).
    pub fn set_path(&mut self, path: &Path) {
        self.path = path.display().to_string();
    }

    /// The editor. Edits are validated every frame and written into `applied` only when
    /// valid, and then `Applied` is returned.
    pub fn ui(&mut self, ui: &mut Ui, applied: &mut FuzzySystem) -> FuzzyEditorAction {
        if *applied != self.synced {
            self.draft = applied.clone();
            self.synced = applied.clone();
        }
        let mut action = FuzzyEditorAction::None;
        ui.horizontal(|ui| {
            ui.label(RichText::new("Fuzzy system").strong())
                .on_hover_text(help::FUZZY_EDITOR);
            ui.weak(&self.draft.name);
        });
        ui.horizontal(|ui| {
            if ui
                .button("Restore paper")
                .on_hover_text("Section 3.2 and Table 1 as printed (SPEC section 5).")
                .clicked()
            {
                self.draft = FuzzySystem::paper();
            }
            let path_label = ui.label("file");
            ui.add(TextEdit::singleline(&mut self.path).desired_width(140.0))
                .labelled_by(path_label.id)
                .on_hover_text(".ron (the app's format) or .fll (fuzzylite)");
            if ui
                .button("Save")
                .on_hover_text("Save the applied system to the file")
                .clicked()
            {
                action = FuzzyEditorAction::Save(PathBuf::from(self.path.trim()));
            }
            if ui
                .button("Load")
                .on_hover_text("Load a system from the file")
                .clicked()
            {
                action = FuzzyEditorAction::Load(PathBuf::from(self.path.trim()));
            }
        });
        if let Some((message, ok)) = &self.status {
            ui.colored_label(if *ok { palette::GOOD } else { palette::BAD }, message);
        }
        for var in VarId::ALL {
            sets_editor_ui(ui, &mut self.draft, var);
        }
        CollapsingHeader::new(format!("Rules ({})", self.draft.rules.len()))
            .id_salt("fuzzy_editor_rules")
            .default_open(true)
            .show(ui, |ui| rules_editor_ui(ui, &mut self.draft));
        match self.draft.validate() {
            Ok(()) => {
                if self.draft != *applied {
                    *applied = self.draft.clone();
                    self.synced = self.draft.clone();
                    if action == FuzzyEditorAction::None {
                        action = FuzzyEditorAction::Applied;
                    }
                }
                ui.colored_label(palette::GOOD, "valid: applied");
            }
            Err(error) => {
                ui.colored_label(palette::BAD, format!("not applied: {error}"));
            }
        }
        action
    }
}

/// The sets of one variable: label and triangle (a, b, c), each limited to the variable's
/// range and kept ordered a ≤ b ≤ c. Renaming a set renames it in the rules too.
fn sets_editor_ui(ui: &mut Ui, system: &mut FuzzySystem, which: VarId) {
    let (title, range) = {
        let var = system.variable(which);
        let unit = if var.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", var.unit)
        };
        (
            format!("{} [{}, {}]{unit}", var.name, var.min, var.max),
            (var.min, var.max),
        )
    };
    let mut renames: Vec<(String, String)> = Vec::new();
    CollapsingHeader::new(title)
        .id_salt(("fuzzy_editor_sets", which.key()))
        .default_open(false)
        .show(ui, |ui| {
            let var = system.variable_mut(which);
            let speed = (range.1 - range.0) / 200.0;
            Grid::new(("fuzzy_sets_grid", which.key()))
                .num_columns(4)
                .striped(true)
                .show(ui, |ui| {
                    ui.weak("label");
                    ui.weak("a");
                    ui.weak("b (peak)");
                    ui.weak("c");
                    ui.end_row();
                    for (index, set) in var.sets.iter_mut().enumerate() {
                        let old_label = set.label.clone();
                        let edit = ui
                            .add(TextEdit::singleline(&mut set.label).desired_width(36.0))
                            .on_hover_text(format!("{} set {} label", which.key(), index + 1));
                        // The rules follow a rename once it is finished (focus lost), not at
                        // every keystroke: half-typed labels could merge with another set's.
                        if edit.gained_focus() {
                            ui.data_mut(|d| d.insert_temp(edit.id, old_label.clone()));
                        }
                        if edit.lost_focus() {
                            if let Some(before) = ui.data_mut(|d| d.remove_temp::<String>(edit.id))
                            {
                                if before != set.label {
                                    renames.push((before, set.label.clone()));
                                }
                            }
                        }
                        let name = |corner: &str| format!("{} {old_label} {corner}", which.key());
                        let (a, b, c) = (set.a, set.b, set.c);
                        ui.add(DragValue::new(&mut set.a).range(range.0..=b).speed(speed))
                            .on_hover_text(name("a"));
                        ui.add(
                            DragValue::new(&mut set.b)
                                .range(a.max(range.0)..=c.min(range.1))
                                .speed(speed),
                        )
                        .on_hover_text(name("b"));
                        ui.add(DragValue::new(&mut set.c).range(b..=range.1).speed(speed))
                            .on_hover_text(name("c"));
                        ui.end_row();
                    }
                });
        });
    for (old, new) in renames {
        // A label that now names two sets is an error the validation reports; the rules are
        // left as they are until it is resolved.
        let uses = system
            .variable(which)
            .sets
            .iter()
            .filter(|s| s.label == new)
            .count();
        if uses != 1 {
            continue;
        }
        for rule in &mut system.rules {
            let slot = match which {
                VarId::DO => &mut rule.d_o,
                VarId::DG => &mut rule.d_g,
                VarId::Beta => &mut rule.beta,
                VarId::Gamma => &mut rule.gamma,
                VarId::Theta => &mut rule.theta,
            };
            if *slot == old {
                slot.clone_from(&new);
            }
        }
    }
}

/// The rules: one row per rule with a choice of label for each of the five variables; rows
/// can be removed and added.
fn rules_editor_ui(ui: &mut Ui, system: &mut FuzzySystem) {
    let labels: Vec<Vec<String>> = VarId::ALL
        .iter()
        .map(|&v| {
            system
                .variable(v)
                .sets
                .iter()
                .map(|s| s.label.clone())
                .collect()
        })
        .collect();
    let mut remove: Option<usize> = None;
    Grid::new("fuzzy_rules_editor")
        .num_columns(7)
        .striped(true)
        .show(ui, |ui| {
            ui.weak("#");
            ui.weak("d_o");
            ui.weak("d_g");
            ui.label(RichText::new("β").color(palette::BETA));
            ui.label(RichText::new("γ").color(palette::GAMMA));
            ui.label(RichText::new("θ").color(palette::THETA));
            ui.weak("");
            ui.end_row();
            for (r, rule) in system.rules.iter_mut().enumerate() {
                ui.label(format!("{}", r + 1));
                let slots = [
                    &mut rule.d_o,
                    &mut rule.d_g,
                    &mut rule.beta,
                    &mut rule.gamma,
                    &mut rule.theta,
                ];
                for ((slot, options), var) in slots.into_iter().zip(&labels).zip(VarId::ALL) {
                    ComboBox::from_id_salt(("rule_label", r, var.key()))
                        .selected_text(slot.as_str())
                        .width(44.0)
                        .show_ui(ui, |ui| {
                            for option in options {
                                ui.selectable_value(slot, option.clone(), option.as_str());
                            }
                        })
                        .response
                        .on_hover_text(format!("rule {} {}", r + 1, var.key()));
                }
                if ui
                    .small_button("×")
                    .on_hover_text(format!("remove rule {}", r + 1))
                    .clicked()
                {
                    remove = Some(r);
                }
                ui.end_row();
            }
        });
    if let Some(r) = remove {
        system.rules.remove(r);
    }
    if ui
        .button("Add rule")
        .on_hover_text("Append a copy of the last rule")
        .clicked()
    {
        if let Some(last) = system.rules.last().cloned() {
            system.rules.push(last);
        }
    }
}

/// Whether `path` names a fuzzylite `.fll` file (by extension, case-insensitive).
fn is_fll(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("fll"))
}

/// Saves `system` to `path`: fuzzylite `.fll` by extension, RON otherwise. Written to a temporary
/// file beside it and renamed, so a failed save never leaves half a file.
pub fn save_fuzzy_file(path: &Path, system: &FuzzySystem) -> Result<(), String> {
    system
        .validate()
        .map_err(|e| format!("{}: not saved: {e}", path.display()))?;
    let text = if is_fll(path) {
        system.to_fll_string()
    } else {
        system.to_ron_string()
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| format!("{}: not a file name", path.display()))?;
    let mut temp_name = file_name.to_os_string();
    temp_name.push(".tmp");
    let temp = path.with_file_name(temp_name);
    std::fs::write(&temp, text).map_err(|e| format!("{}: {e}", temp.display()))?;
    std::fs::rename(&temp, path).map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        format!("{}: {e}", path.display())
    })
}

/// Loads a fuzzy system from `path` (`.fll` by extension, RON otherwise) and validates it.
/// The message names the file.
pub fn load_fuzzy_file(path: &Path) -> Result<FuzzySystem, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let parsed = if is_fll(path) {
        FuzzySystem::from_fll_str(&text)
    } else {
        FuzzySystem::from_ron_str(&text)
    };
    parsed.map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn save_then_load_round_trips_ron_and_fll() {
        let dir = std::env::temp_dir().join(format!("dwa-fuzzy-editor-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let mut system = FuzzySystem::paper();
        system.rules[0].beta = "L".to_owned();
        for name in ["f.ron", "f.fll"] {
            let path = dir.join(name);
            save_fuzzy_file(&path, &system).expect("save");
            let back = load_fuzzy_file(&path).expect("load");
            assert_eq!(back.rules, system.rules, "{name}");
            assert_eq!(back.beta.sets, system.beta.sets, "{name}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn load_errors_name_the_file() {
        let missing = Path::new("/nonexistent/dir/fuzzy.ron");
        let error = load_fuzzy_file(missing).expect_err("missing file");
        assert!(error.contains("/nonexistent/dir/fuzzy.ron"), "{error}");
        let dir = std::env::temp_dir().join(format!("dwa-fuzzy-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let bad = dir.join("bad.ron");
        std::fs::write(&bad, "(name: 3)").expect("write");
        let error = load_fuzzy_file(&bad).expect_err("bad file");
        assert!(error.contains("bad.ron"), "{error}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn invalid_system_is_not_saved() {
        let mut system = FuzzySystem::paper();
        system.rules[0].beta = "nope".to_owned();
        let dir = std::env::temp_dir();
        let path = dir.join(format!("dwa-fuzzy-invalid-{}.ron", std::process::id()));
        assert!(save_fuzzy_file(&path, &system).is_err());
        assert!(!path.exists());
    }
}
