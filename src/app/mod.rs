//! The interactive app: the winit/wgpu shell, the app state, the frame's layout, files and
//! autosave, and the offscreen whole-window render.
//!
//! Architecture invariant: the state ([`state`]) and the frame's ui ([`App::ui`]) know
//! nothing of winit or wgpu, so tests drive them headless with egui_kittest; only [`shell`]
//! touches the window and the surface.

pub mod canvas;
pub mod compare;
pub mod export;
pub mod file_dialog;
pub mod frame;
pub mod notices;
pub mod offscreen_ui;
pub mod playback;
pub mod recovery;
pub mod scene_from_run;
pub mod settings;
pub mod shell;
pub mod state;
pub mod surface;
pub mod sweep;

use std::path::PathBuf;
use std::time::Duration;

use dwa_planner::Pose;

pub use frame::App;
pub use offscreen_ui::render_app_ui;
pub use state::AppState;

use recovery::Recovery;

/// What the command line hands to the app (`dwa-studio [MAP] [--start ..] [--goal ..]`).
#[derive(Clone, Debug, Default)]
pub struct AppOptions {
    /// A map file to open at start; `None` opens the built-in Map 1.
    pub map: Option<PathBuf>,
    /// Overrides the map's start: `[x_m, y_m, heading_deg]`.
    pub start: Option<[f64; 3]>,
    /// Overrides the map's goal: `[x_m, y_m]`.
    pub goal: Option<[f64; 2]>,
    /// Start playing the run at once.
    pub play: bool,
}

/// Builds the app for `opts`: the map (a file that does not load leaves a notice and the
/// built-in map), the overrides, and `recovery` for autosave.
pub fn build_app(opts: &AppOptions, recovery: Option<Recovery>) -> App {
    let mut state = AppState::new(state::default_map(), recovery);
    if let Some(path) = &opts.map {
        state.open_path(path);
    }
    if opts.start.is_some() || opts.goal.is_some() {
        let mut map = state.map.clone();
        if let Some([x, y, heading_deg]) = opts.start {
            map.start = Pose::new(x, y, heading_deg.to_radians());
        }
        if let Some(goal) = opts.goal {
            map.goal = goal;
        }
        let file = state.file.clone();
        state.install_map(map, file);
    }
    if opts.play && !state.playback.playing {
        state.playback.toggle();
    }
    App::new(state)
}

/// Opens the app window and runs until it is closed.
///
/// Returns a one-line, user-facing message when the app cannot start (no display, no
/// graphics adapter, a lost device).
pub fn run_app(opts: AppOptions) -> Result<(), String> {
    shell::check_display()?;
    let app = build_app(&opts, Recovery::platform_default());
    // Settings apply to the real window only (tests and `render --ui` stay independent of
    // the user's files); the last map opens when none was named.
    let store = settings::SettingsStore::platform_default();
    shell::run_shell(settings::PersistentApp::start(
        app,
        store,
        opts.map.is_none(),
    ))
}

impl shell::ShellApp for App {
    fn ui(&mut self, ui: &mut egui::Ui) {
        App::ui(self, ui);
    }

    fn title(&self) -> String {
        App::title(self)
    }

    fn close_requested(&mut self) -> bool {
        self.state.request_quit()
    }

    fn wants_to_quit(&self) -> bool {
        self.state.quit
    }

    fn gpu_ready(&mut self, render_state: &egui_wgpu::RenderState) {
        dwa_render::egui_bridge::install(render_state);
    }

    fn frame_work(&mut self, work: Duration) {
        self.frame_work = Some(work);
    }

    fn next_wake(&self) -> Option<std::time::Instant> {
        App::next_autosave(self)
    }

    fn wake(&mut self) -> bool {
        App::autosave_if_due(self)
    }

    fn exiting(&mut self) {
        // Unsaved edits that the user did not discard stay in the recovery file.
        if self.state.dirty && !self.state.quit {
            self.state.autosave();
        }
    }
}
