//! The interactive app: the winit/wgpu shell, the app state, the frame's layout, files and
//! autosave, and the offscreen whole-window render.
//!
//! Architecture invariant: the state ([`state`]) and the frame's ui know nothing of winit or
//! wgpu, so tests drive them headless with egui_kittest; only the shell touches the window.

pub mod shell;

use std::path::PathBuf;

/// What the command line hands to the app (`dwa-studio [MAP] [--start ..] [--goal ..]`).
#[derive(Clone, Debug, Default)]
pub struct AppOptions {
    /// A map file to open at start; `None` opens the built-in Map 1.
    pub map: Option<PathBuf>,
    /// Overrides the map's start: `[x_m, y_m, heading_deg]`.
    pub start: Option<[f64; 3]>,
    /// Overrides the map's goal: `[x_m, y_m]`.
    pub goal: Option<[f64; 2]>,
}

/// Opens the app window and runs until it is closed.
///
/// Returns a one-line, user-facing message when the app cannot start (no display, no
/// graphics adapter, a lost device).
pub fn run_app(opts: AppOptions) -> Result<(), String> {
    let _ = opts;
    Err("the app window is not built yet".to_string())
}
