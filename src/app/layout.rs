//! [`App`]: the app state plus the frame's layout. `App::ui` builds the whole window, so a
//! headless egui context (tests, `render --ui`) shows exactly what the real window shows.
//!
//! Layout: a toolbar on top (files, playback, undo, view), tools on the left, the planner
//! and fuzzy panels on the right, plots and the timeline below, the status bar at the very
//! bottom, the canvas in the middle.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use egui::{Key, KeyboardShortcut, Modifiers, RichText};

use super::canvas::Canvas;
use super::file_dialog::{FileDialog, Mode};
use super::notices::Level;
use super::playback::SPEEDS;
use super::recovery::{Found, Recovery};
use super::state::{AppState, Pending};
use crate::editor::{generate, Tool};

/// Unsaved edits are written to the recovery file this often.
pub const AUTOSAVE_INTERVAL: Duration = Duration::from_secs(5);

/// Settings of the "New map" dialog.
#[derive(Clone, Debug)]
struct NewMapForm {
    width_m: f64,
    height_m: f64,
    resolution_m: f64,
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

/// Settings of the random-obstacles tool.
#[derive(Clone, Debug)]
struct RandomForm {
    density: f64,
    seed: u64,
}

/// The whole app: state, canvas and dialogs.
pub struct App {
    pub state: AppState,
    pub canvas: Canvas,
    file_dialog: Option<FileDialog>,
    new_map: Option<NewMapForm>,
    random: RandomForm,
    /// A recovery file from an earlier session, offered at start.
    recovery_offer: Option<Found>,
    last_autosave: Instant,
    /// Whether the run was playing at the end of the last frame (a frame that starts playing
    /// owes the run no time yet).
    was_playing: bool,
    /// Hide timings in the status bar (snapshot tests need identical frames).
    pub deterministic: bool,
    /// The last frame's work as measured by the shell (ui + tessellation + GPU submit).
    pub frame_work: Option<Duration>,
    /// How long the app's own ui code took last frame (planner steps included).
    app_work: Option<Duration>,
    /// How long the planner steps of the last frame took (part of `app_work`).
    planner_work: Option<Duration>,
    /// Seconds between the last two frames.
    frame_interval_s: f32,
    fuzzy_views: crate::ui::FuzzyViews,
    fuzzy_editor: crate::ui::FuzzyEditor,
    /// The candidate shown in the inspector (an index into the shown cycle's candidates).
    inspected: Option<usize>,
    /// Open velocity space at start instead of collapsed (screenshots: a fresh headless
    /// context cannot click it open).
    pub expand_views: bool,
}

impl App {
    /// An app on `state`. When `state.recovery` holds a copy from an earlier session, the app
    /// offers to restore it.
    pub fn new(state: AppState) -> Self {
        let recovery_offer = state.recovery.as_ref().and_then(Recovery::find);
        let fuzzy_editor = crate::ui::FuzzyEditor::new(&state.fuzzy);
        Self {
            state,
            canvas: Canvas::default(),
            file_dialog: None,
            new_map: None,
            random: RandomForm {
                density: 0.1,
                seed: 1,
            },
            recovery_offer,
            last_autosave: Instant::now(),
            was_playing: false,
            deterministic: false,
            frame_work: None,
            app_work: None,
            planner_work: None,
            frame_interval_s: 0.0,
            fuzzy_views: crate::ui::FuzzyViews::new(),
            fuzzy_editor,
            inspected: None,
            expand_views: false,
        }
    }

    /// The window title: "DWA Studio — <map name>", with a mark for unsaved edits.
    pub fn title(&self) -> String {
        let dirty = if self.state.dirty { " •" } else { "" };
        format!("DWA Studio — {}{dirty}", self.state.display_name())
    }

    /// The candidate shown in the inspector (an index into the shown cycle's candidates),
    /// picked on the canvas or in velocity space.
    pub fn inspected(&self) -> Option<usize> {
        self.inspected
    }

    /// Puts candidate `index` of the shown cycle into the inspector (`None` clears it), as
    /// a click on the canvas or in velocity space does.
    pub fn set_inspected(&mut self, index: Option<usize>) {
        self.inspected = index;
    }

    /// The app's own work in the last `App::ui` (planner steps, ui build, scene building);
    /// the status bar shows it as "app … ms".
    pub fn app_work(&self) -> Option<Duration> {
        self.app_work
    }

    /// Builds the whole frame.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let started = Instant::now();
        let ctx = ui.ctx().clone();
        self.frame_interval_s = ctx.input(|i| i.unstable_dt);

        self.take_dropped_files(&ctx);
        self.shortcuts(&ctx);
        // The wall time since the last frame: frames come only when something changes, so
        // egui's smoothed frame time would not measure it. Playing started in this frame
        // (or in a control drawn last frame) owes the run nothing yet.
        let frame_s = if self.was_playing {
            ctx.input(|i| f64::from(i.unstable_dt))
        } else {
            0.0
        };
        let planner_started = Instant::now();
        self.state.advance(frame_s);
        self.planner_work = Some(planner_started.elapsed());

        egui::Panel::top("toolbar").show(ui, |ui| self.toolbar_ui(ui));
        egui::Panel::bottom("status")
            .resizable(false)
            .show(ui, |ui| self.status_ui(ui));
        // The plots get a fixed share of the window's height, so the canvas keeps the rest
        // at any window size (1280 × 800 as well as 1920 × 1080).
        let screen_h = ctx.content_rect().height();
        let plots_h = (screen_h * 0.26).clamp(150.0, 320.0);
        egui::Panel::bottom("plots")
            .exact_size(plots_h)
            .show(ui, |ui| self.plots_ui(ui));
        egui::Panel::left("tools")
            .resizable(true)
            .default_size(200.0)
            .min_size(170.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.tools_ui(ui));
            });
        egui::Panel::right("planner")
            .resizable(true)
            .default_size(340.0)
            .min_size(260.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.planner_ui(ui));
            });
        egui::CentralPanel::no_frame().show(ui, |ui| {
            self.canvas.ui(ui, &mut self.state, &mut self.inspected);
        });

        // Notices float over the top of the canvas instead of taking a panel, so that one
        // appearing (an autosave error in the middle of a stroke) does not move the map.
        if !self.state.notices.items().is_empty() {
            let top = self.canvas.rect.map_or(40.0, |r| r.top() + 6.0);
            let width = self
                .canvas
                .rect
                .map_or(600.0, |r| (r.width() - 24.0).max(200.0));
            egui::Area::new(egui::Id::unique("dwa-notices"))
                .order(egui::Order::Foreground)
                .anchor(egui::Align2::CENTER_TOP, [0.0, top])
                .show(&ctx, |ui| {
                    ui.set_max_width(width);
                    self.notices_ui(ui);
                });
        }
        // A file held over the window: say what dropping it does.
        let hovering = ctx.input(|i| i.raw.hovered_files.len());
        if hovering > 0 {
            if let Some(rect) = self.canvas.rect {
                let painter = ctx.layer_painter(egui::LayerId::new(
                    egui::Order::Foreground,
                    egui::Id::unique("dwa-drop-hint"),
                ));
                painter.rect_filled(rect, 0.0, egui::Color32::from_black_alpha(150));
                painter.text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "Drop to open the map",
                    egui::FontId::proportional(24.0),
                    egui::Color32::WHITE,
                );
            }
        }
        self.dialogs_ui(&ctx);

        self.autosave_if_due();
        // The next frame: when the next cycle is due while playing (controls drawn this
        // frame may have started or stopped it), else on input only.
        self.was_playing = self.state.playback.playing && !self.state.finished();
        if self.was_playing {
            let dt_s = self.state.run.params().dt_s;
            match self.state.playback.until_next_cycle_s(dt_s) {
                Some(wait_s) => ctx.request_repaint_after(Duration::from_secs_f64(wait_s)),
                None => ctx.request_repaint(),
            }
        }
        self.app_work = Some(started.elapsed());
    }

    /// When unsaved edits are next due in the recovery file (`None`: nothing to save).
    pub fn next_autosave(&self) -> Option<Instant> {
        (self.state.dirty && self.state.recovery.is_some())
            .then(|| self.last_autosave + AUTOSAVE_INTERVAL)
    }

    /// Writes the recovery file when an autosave is due. Returns whether it left a notice
    /// to show (an error).
    pub fn autosave_if_due(&mut self) -> bool {
        if self.last_autosave.elapsed() < AUTOSAVE_INTERVAL {
            return false;
        }
        self.last_autosave = Instant::now();
        let notices = self.state.notices.items().len();
        self.state.autosave();
        self.state.notices.items().len() != notices
    }

    /// Files dropped onto the window open through the same path as the file dialog.
    fn take_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        // One map at a time: the last one dropped wins.
        if let Some(path) = dropped.into_iter().last() {
            self.state.request_open(path);
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let (redos, undos, do_save, do_open) = ctx.input_mut(|i| {
            // The more specific shortcut first: Ctrl+Shift+Z must not also undo. Counted, so
            // that presses arriving in one frame each undo one edit.
            let redos = i.count_and_consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
                + i.count_and_consume_key(Modifiers::COMMAND, Key::Y);
            let undos = i.count_and_consume_key(Modifiers::COMMAND, Key::Z);
            let save = i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::S));
            let open = i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::O));
            (redos, undos, save, open)
        });
        for _ in 0..undos {
            self.state.undo();
        }
        for _ in 0..redos {
            self.state.redo();
        }
        if do_save {
            self.save_or_ask();
        }
        if do_open {
            self.open_dialog(Mode::Open);
        }
        // Single keys only when no text field has the keyboard.
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (space, steps, reset) = ctx.input_mut(|i| {
            (
                i.consume_key(Modifiers::NONE, Key::Space),
                // Holding the arrow (key repeat) steps once per repeat.
                i.count_and_consume_key(Modifiers::NONE, Key::ArrowRight),
                i.consume_key(Modifiers::NONE, Key::R),
            )
        });
        if space {
            self.toggle_play();
        }
        if steps > 0 {
            self.state.playback.stop();
            for _ in 0..steps {
                self.state.step_once();
            }
        }
        if reset {
            self.state.reset_run();
        }
    }

    fn toggle_play(&mut self) {
        if self.state.finished() && !self.state.playback.playing {
            // Play on a finished run starts it over.
            self.state.reset_run();
        }
        self.state.playback.toggle();
    }

    fn save_or_ask(&mut self) {
        if self.state.file.is_some() {
            self.state.save();
        } else {
            self.open_dialog(Mode::Save);
        }
    }

    fn open_dialog(&mut self, mode: Mode) {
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

    fn toolbar_ui(&mut self, ui: &mut egui::Ui) {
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
                for kind in super::export::ExportKind::ALL {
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
                .on_hover_text(super::compare::HELP)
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

    fn notices_ui(&mut self, ui: &mut egui::Ui) {
        let mut dismiss = None;
        for (i, notice) in self.state.notices.items().iter().enumerate() {
            let (fill, text_color) = match notice.level {
                Level::Error => (egui::Color32::from_rgb(90, 24, 24), egui::Color32::WHITE),
                Level::Info => (egui::Color32::from_rgb(24, 52, 90), egui::Color32::WHITE),
            };
            egui::Frame::new()
                .fill(fill)
                .inner_margin(egui::Margin::symmetric(8, 4))
                .corner_radius(4.0)
                .show(ui, |ui| {
                    ui.horizontal(|ui| {
                        let icon = if notice.level == Level::Error {
                            "Error:"
                        } else {
                            "Note:"
                        };
                        ui.label(
                            RichText::new(format!("{icon} {}", notice.text)).color(text_color),
                        );
                        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                            if ui.small_button("Dismiss").clicked() {
                                dismiss = Some(i);
                            }
                        });
                    });
                });
        }
        if let Some(i) = dismiss {
            self.state.notices.dismiss(i);
        }
    }

    fn tools_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Tools");
        let editor = &mut self.state.editor;
        for tool in Tool::ALL {
            let selected = !self.canvas.inspect && editor.tool == tool;
            if ui
                .selectable_label(selected, tool.label())
                .on_hover_text(tool.hint())
                .clicked()
            {
                editor.tool = tool;
                self.canvas.inspect = false;
            }
        }
        if ui
            .selectable_label(self.canvas.inspect, "Inspect")
            .on_hover_text(super::canvas::INSPECT_HINT)
            .clicked()
        {
            self.canvas.inspect = true;
        }
        ui.add_space(4.0);
        ui.horizontal(|ui| {
            ui.label("Brush");
            ui.add(
                egui::DragValue::new(&mut editor.brush_size_cells)
                    .range(1..=64)
                    .suffix(" cell(s)"),
            );
        });
        ui.checkbox(&mut editor.rectangle_clears, "rectangle clears");
        if self.canvas.inspect {
            ui.weak(super::canvas::INSPECT_HINT);
        } else {
            ui.weak(editor.tool.hint());
        }

        ui.separator();
        ui.heading("Map");
        let grid = &self.state.map.grid;
        let [w, h] = [
            grid.width() as f64 * grid.resolution_m(),
            grid.height() as f64 * grid.resolution_m(),
        ];
        ui.label(format!(
            "{} × {} cells, {:.2} m/cell\n{w:.1} × {h:.1} m, {} obstacles",
            grid.width(),
            grid.height(),
            grid.resolution_m(),
            grid.obstacle_count()
        ));
        if ui.button("New map…").clicked() {
            self.new_map = Some(NewMapForm::default());
        }
        if ui.button("Clear obstacles").clicked() {
            let cleared = generate::cleared(&self.state.map);
            self.state.replace_map(cleared);
        }
        ui.add_space(4.0);
        ui.label("Random obstacles");
        ui.horizontal(|ui| {
            let label = ui.label("density");
            ui.add(
                egui::DragValue::new(&mut self.random.density)
                    .range(0.0..=0.9)
                    .speed(0.01)
                    .fixed_decimals(2),
            )
            .labelled_by(label.id);
        });
        ui.horizontal(|ui| {
            let label = ui.label("seed");
            ui.add(egui::DragValue::new(&mut self.random.seed))
                .labelled_by(label.id);
        });
        if ui.button("Add random obstacles").clicked() {
            let map = generate::with_random_obstacles(
                &self.state.map,
                self.random.density,
                self.random.seed,
            );
            self.state.replace_map(map);
        }
        ui.separator();
        ui.heading("File");
        match &self.state.file {
            Some(path) => ui.label(path.display().to_string()),
            None => ui.weak("not saved yet"),
        };
        if self.state.dirty {
            ui.colored_label(ui.visuals().warn_fg_color, "unsaved edits");
        }
        ui.weak("Drop a map file onto the window to open it.");
    }

    fn planner_ui(&mut self, ui: &mut egui::Ui) {
        let record = self.shown_record().cloned();
        ui.heading("Run");
        match &self.state.compare.run {
            Some(other) => {
                // Compare mode: both planners side by side, like the paper's Table 5.
                let main = super::compare::main_label(self.state.run.params());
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
    fn compare_settings_ui(&mut self, ui: &mut egui::Ui) {
        use super::compare::{PAPER_PAIRS, WEIGHT_RANGE};
        ui.add_space(4.0);
        ui.label("Original DWA (Eq. 6), fixed weights")
            .on_hover_text(super::compare::HELP);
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

    fn velocity_space_ui(&mut self, ui: &mut egui::Ui, record: Option<&dwa_planner::CycleRecord>) {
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
        );
        if let Some(clicked) = response.clicked {
            self.inspected = Some(clicked);
        }
    }

    fn fuzzy_editor_ui(&mut self, ui: &mut egui::Ui) {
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

    fn shown_record(&self) -> Option<&dwa_planner::CycleRecord> {
        let trace = self.state.run.trace();
        crate::ui::shown_cycle(self.state.selected_cycle, trace.len()).and_then(|i| trace.get(i))
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui) {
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
            let main = super::compare::main_label(self.state.run.params());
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

    fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            match self.state.cursor_world {
                Some([x, y]) => {
                    let cell = self
                        .state
                        .map
                        .grid
                        .cell_at(x, y)
                        .map(|(ix, iy)| format!("cell ({ix}, {iy})"))
                        .unwrap_or_else(|| "outside the map".to_string());
                    ui.monospace(format!("x {x:7.2} m  y {y:7.2} m  {cell}"));
                }
                None => {
                    ui.monospace("cursor off the canvas");
                }
            }
            ui.separator();
            let playing = self.state.playback.playing;
            let describe = |outcome: Option<dwa_planner::Outcome>| match outcome {
                Some(o) => format!("outcome: {o}"),
                None if playing => "running".to_string(),
                None => "paused".to_string(),
            };
            let mut cycles = self.state.run.steps();
            match &self.state.compare.run {
                Some(other) => {
                    // Compare mode: each planner's own state (one may end before the other).
                    cycles = cycles.max(other.steps());
                    ui.label(format!(
                        "{}: {} · {}: {}",
                        super::compare::main_label(self.state.run.params()),
                        describe(self.state.run.outcome()),
                        self.state.compare.label(),
                        describe(other.outcome())
                    ));
                }
                None => {
                    ui.label(describe(self.state.run.outcome()));
                }
            }
            ui.separator();
            ui.label(format!("cycle {cycles}"));
            ui.separator();
            let tool = if self.canvas.inspect {
                "Inspect"
            } else {
                self.state.editor.tool.label()
            };
            ui.label(format!("tool: {tool}"));
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if self.deterministic {
                    ui.monospace("frame — ms");
                } else {
                    let ms = |d: Option<Duration>| {
                        d.map_or("—".to_string(), |d| {
                            format!("{:.1}", d.as_secs_f64() * 1e3)
                        })
                    };
                    // The app's own work: planner steps and UI build (`App::ui`) plus the
                    // canvas's buffer upload (the renderer's prepare), all of last frame.
                    // The shell's figure also holds tessellation, waiting for the surface
                    // and presenting, so it is only in the tooltip.
                    let upload = self.canvas.last_prepare().map(|p| p.prepare_time);
                    let work = self.app_work.map(|a| a + upload.unwrap_or_default());
                    let ui_build = self
                        .app_work
                        .zip(self.planner_work)
                        .map(|(a, p)| a.saturating_sub(p));
                    ui.monospace(format!(
                        "work {} ms · frame {:.1} ms",
                        ms(work),
                        self.frame_interval_s * 1e3
                    ))
                    .on_hover_text(format!(
                        "work: the app's own work last frame (goal under 4 ms): planner {} ms \
                         + UI build {} ms + canvas upload {} ms.\nframe: time between the last \
                         two frames. The shell's whole frame (with tessellation, waiting for \
                         the window surface and presenting) took {} ms.",
                        ms(self.planner_work),
                        ms(ui_build),
                        ms(upload),
                        ms(self.frame_work)
                    ));
                }
            });
        });
    }

    fn dialogs_ui(&mut self, ctx: &egui::Context) {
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
                            super::export::export_from_app(self, kind, &path, window_px, ppp);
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

    fn restore_recovery(&mut self, restore: bool, origin: Option<PathBuf>) {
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
