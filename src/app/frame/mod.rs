//! [`App`]: the app state plus the frame, built by `App::ui` from one file per part, so a
//! headless egui context (tests, `render --ui`) shows exactly what the real window shows.
//!
//! Layout: a toolbar on top (files, playback, undo, view: [`toolbar`]), tools on the left
//! ([`tools`]), the planner and fuzzy panels on the right ([`planner_side`]), plots and the
//! timeline below ([`bottom`]), the status bar at the very bottom with the notices floating
//! over the canvas ([`status_bar`]), the canvas in the middle; dialogs and the recovery
//! offer ([`dialogs`]); keyboard shortcuts and dropped files ([`shortcuts`]).

mod bottom;
mod dialogs;
mod movers_panel;
mod planner_side;
mod shortcuts;
mod status_bar;
mod sweep_panel;
mod toolbar;
mod tools;

use std::time::{Duration, Instant};

use crate::app::canvas::Canvas;
use crate::app::file_dialog::FileDialog;
use crate::app::recovery::{Found, Recovery};
use crate::app::state::AppState;

use dialogs::NewMapForm;
use tools::RandomForm;

/// Unsaved edits are written to the recovery file this often.
pub const AUTOSAVE_INTERVAL: Duration = Duration::from_secs(5);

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
    /// The weight sweep of the map (runs while its section is open).
    pub sweep: crate::app::sweep::SweepView,
    /// Open the weight sweep section at start (headless timings: a fresh context cannot click
    /// it open).
    pub expand_sweep: bool,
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
            sweep: crate::app::sweep::SweepView::default(),
            expand_sweep: false,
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
        self.update_sweep(&ctx);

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
}
