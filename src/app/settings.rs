//! Settings that persist between starts: window size, the last map, which panels are shown,
//! the planner parameters and the playback speed.
//!
//! They live in the platform's config folder, `$XDG_CONFIG_HOME/dwa-studio/settings.ron`
//! (else `$HOME/.config/dwa-studio/settings.ron`, else `%APPDATA%\dwa-studio\settings.ron`),
//! as RON, written atomically (temporary file beside it, then renamed). Every field has a
//! default, so a file from an older or newer version loads with what it has; a file that
//! does not parse, or holds parameters that do not validate, is ignored with a notice and
//! the defaults are used. Nothing here can crash the app.
//!
//! Architecture invariant: this module knows nothing of egui or winit; the app reads a
//! [`Settings`] at start and hands one back at exit.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use dwa_planner::Params;
use serde::{Deserialize, Serialize};

use super::playback::{Speed, SPEEDS};
use super::shell::ShellApp;
use super::App;

/// The settings file's name inside the config folder.
pub const SETTINGS_FILE: &str = "settings.ron";

/// Which panels of the window are shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct PanelVisibility {
    /// Editing tools (left).
    pub tools: bool,
    /// Planner parameters (right).
    pub planner: bool,
    /// Fuzzy controller views (right).
    pub fuzzy: bool,
    /// Time plots (bottom).
    pub plots: bool,
    /// The timeline (bottom).
    pub timeline: bool,
}

impl Default for PanelVisibility {
    fn default() -> Self {
        Self {
            tools: true,
            planner: true,
            fuzzy: true,
            plots: true,
            timeline: true,
        }
    }
}

/// Everything the app remembers between starts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Inner window size in logical points (egui points), `[width, height]`.
    pub window_size_pt: [f32; 2],
    /// The map file open at the last exit (`None`: the built-in map).
    pub last_map: Option<PathBuf>,
    /// Which panels are shown.
    pub panels: PanelVisibility,
    /// The planner parameters.
    pub params: Params,
    /// Playback speed as a multiple of real time; `None` is "as fast as possible".
    pub speed: Option<f64>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            window_size_pt: [1400.0, 900.0],
            last_map: None,
            panels: PanelVisibility::default(),
            params: Params::paper_improved(),
            speed: Some(1.0),
        }
    }
}

/// Settings read at start, and what to tell the user about them.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedSettings {
    /// The settings to use (defaults where the file had none or was unusable).
    pub settings: Settings,
    /// A one-line notice when the file was ignored in whole or in part.
    pub notice: Option<String>,
}

/// Where the settings file is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SettingsStore {
    path: PathBuf,
}

/// The app's config folder from the given environment values: `XDG_CONFIG_HOME`, else
/// `HOME/.config`, else `APPDATA`, each followed by `dwa-studio`; empty values count as unset.
pub fn config_dir_from(
    xdg_config_home: Option<OsString>,
    home: Option<OsString>,
    appdata: Option<OsString>,
) -> Option<PathBuf> {
    let set = |value: Option<OsString>| value.filter(|v| !v.is_empty()).map(PathBuf::from);
    let base = set(xdg_config_home)
        .or_else(|| set(home).map(|home| home.join(".config")))
        .or_else(|| set(appdata))?;
    Some(base.join("dwa-studio"))
}

/// The app's config folder from this process's environment (see [`config_dir_from`]).
pub fn config_dir() -> Option<PathBuf> {
    config_dir_from(
        std::env::var_os("XDG_CONFIG_HOME"),
        std::env::var_os("HOME"),
        std::env::var_os("APPDATA"),
    )
}

impl SettingsStore {
    /// Settings in the platform's config folder; `None` when no folder is known.
    pub fn platform_default() -> Option<Self> {
        config_dir().map(|dir| Self::at(dir.join(SETTINGS_FILE)))
    }

    /// Settings in the file `path`.
    pub fn at(path: PathBuf) -> Self {
        Self { path }
    }

    /// The settings file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Reads the settings. A missing file gives the defaults quietly; an unreadable or
    /// corrupt one gives the defaults and a notice; parameters that do not validate give
    /// the default parameters (and the rest of the file) and a notice.
    pub fn load(&self) -> LoadedSettings {
        let file = self.path.display();
        let text = match std::fs::read_to_string(&self.path) {
            Ok(text) => text,
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
                return LoadedSettings {
                    settings: Settings::default(),
                    notice: None,
                }
            }
            Err(error) => {
                return LoadedSettings {
                    settings: Settings::default(),
                    notice: Some(format!(
                        "settings not read ({file}: {error}); using the defaults"
                    )),
                }
            }
        };
        parse_settings(&text, &file.to_string())
    }

    /// Writes `settings` atomically, creating the config folder if needed.
    pub fn save(&self, settings: &Settings) -> Result<(), String> {
        if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|error| {
                format!(
                    "cannot create the settings folder {}: {error}",
                    dir.display()
                )
            })?;
        }
        let text = settings_to_ron(settings)?;
        dwa_planner::formats::write_atomic(&self.path, text.as_bytes())
            .map_err(|error| format!("settings not saved: {error}"))
    }
}

/// The RON text of `settings`.
pub fn settings_to_ron(settings: &Settings) -> Result<String, String> {
    let config = ron::ser::PrettyConfig::new().depth_limit(3);
    ron::ser::to_string_pretty(settings, config)
        .map_err(|error| format!("cannot encode the settings: {error}"))
}

/// Parses settings text; `file` names it in the notice. Never fails: see [`SettingsStore::load`].
pub fn parse_settings(text: &str, file: &str) -> LoadedSettings {
    let mut settings: Settings = match ron::from_str(text) {
        Ok(settings) => settings,
        Err(error) => {
            return LoadedSettings {
                settings: Settings::default(),
                notice: Some(format!(
                    "settings ignored ({file}:{}:{}: {}); using the defaults",
                    error.span.start.line, error.span.start.col, error.code
                )),
            }
        }
    };
    let mut problems = Vec::new();
    if let Err(error) = settings.params.validate() {
        problems.push(format!("parameters reset ({error})"));
        settings.params = Params::paper_improved();
    }
    let [width, height] = settings.window_size_pt;
    let defaults = Settings::default();
    if !(width.is_finite() && height.is_finite() && width >= 200.0 && height >= 150.0) {
        problems.push(format!("window size {width} × {height} reset"));
        settings.window_size_pt = defaults.window_size_pt;
    }
    if settings.speed.is_some_and(|s| !(s.is_finite() && s > 0.0)) {
        problems.push("speed reset".to_string());
        settings.speed = defaults.speed;
    }
    let notice =
        (!problems.is_empty()).then(|| format!("settings from {file}: {}", problems.join("; ")));
    LoadedSettings { settings, notice }
}

/// The index into `speeds` (the app's speed menu, as multiples of real time with `None` for
/// "max") nearest to `speed`; `None` picks the "max" entry when there is one.
pub fn speed_index(speed: Option<f64>, speeds: &[Option<f64>]) -> Option<usize> {
    match speed {
        None => speeds.iter().position(Option::is_none),
        Some(wanted) => speeds
            .iter()
            .enumerate()
            .filter_map(|(index, s)| s.map(|s| (index, (s.ln() - wanted.ln()).abs())))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(index, _)| index),
    }
}

/// The playback menu as [`speed_index`] takes it.
fn speed_menu() -> Vec<Option<f64>> {
    SPEEDS
        .iter()
        .map(|speed| match speed {
            Speed::Times(times) => Some(*times),
            Speed::Max => None,
        })
        .collect()
}

/// Applies `settings` to a freshly built app: parameters, playback speed, and the last map
/// when `open_last_map` (no map was named on the command line) and the file still exists.
/// Problems (a map that no longer loads) become the app's usual notices.
pub fn apply_settings(app: &mut App, settings: &Settings, open_last_map: bool) {
    if open_last_map {
        if let Some(path) = settings.last_map.as_deref().filter(|p| p.is_file()) {
            app.state.open_path(path);
        }
    }
    if settings.params != app.state.params {
        app.state.set_params(settings.params.clone());
    }
    if let Some(index) = speed_index(settings.speed, &speed_menu()) {
        app.state.playback.speed_index = index;
    }
}

/// The settings to save for `app` now: `base` (what was loaded, so fields the app does not
/// change stay as they were) with the app's map file, parameters and speed, and the window
/// size last seen.
pub fn settings_of_app(app: &App, base: &Settings, window_size_pt: Option<[f32; 2]>) -> Settings {
    let speed = match SPEEDS.get(app.state.playback.speed_index) {
        Some(Speed::Times(times)) => Some(*times),
        Some(Speed::Max) => None,
        None => base.speed,
    };
    Settings {
        window_size_pt: window_size_pt.unwrap_or(base.window_size_pt),
        last_map: app.state.file.clone(),
        panels: base.panels,
        params: app.state.params.clone(),
        speed,
    }
}

/// The app with its settings: loads them at start, and saves them when the window closes.
pub struct PersistentApp {
    /// The app itself.
    pub app: App,
    store: Option<SettingsStore>,
    loaded: Settings,
    /// The window's size in points, as of the last frame.
    window_size_pt: Option<[f32; 2]>,
}

impl PersistentApp {
    /// Wraps `app`: reads `store` (none: nothing is read or written), applies the settings
    /// (see [`apply_settings`]) and shows a notice when the file was ignored.
    pub fn start(mut app: App, store: Option<SettingsStore>, open_last_map: bool) -> Self {
        let loaded = match &store {
            Some(store) => store.load(),
            None => LoadedSettings {
                settings: Settings::default(),
                notice: None,
            },
        };
        apply_settings(&mut app, &loaded.settings, open_last_map);
        if let Some(notice) = loaded.notice {
            app.state.notices.info(notice);
        }
        Self {
            app,
            store,
            loaded: loaded.settings,
            window_size_pt: None,
        }
    }

    /// Saves the settings now (also done when the window closes).
    pub fn save(&self) -> Result<(), String> {
        match &self.store {
            Some(store) => store.save(&settings_of_app(
                &self.app,
                &self.loaded,
                self.window_size_pt,
            )),
            None => Ok(()),
        }
    }
}

impl ShellApp for PersistentApp {
    fn ui(&mut self, ui: &mut egui::Ui) {
        let size = ui.ctx().content_rect().size();
        if size.x.is_finite() && size.y.is_finite() && size.x > 0.0 && size.y > 0.0 {
            self.window_size_pt = Some([size.x, size.y]);
        }
        ShellApp::ui(&mut self.app, ui);
    }

    fn title(&self) -> String {
        ShellApp::title(&self.app)
    }

    fn close_requested(&mut self) -> bool {
        self.app.close_requested()
    }

    fn wants_to_quit(&self) -> bool {
        self.app.wants_to_quit()
    }

    fn gpu_ready(&mut self, render_state: &egui_wgpu::RenderState) {
        self.app.gpu_ready(render_state);
    }

    fn frame_work(&mut self, work: std::time::Duration) {
        ShellApp::frame_work(&mut self.app, work);
    }

    fn initial_size_pt(&self) -> [f32; 2] {
        self.loaded.window_size_pt
    }

    fn next_wake(&self) -> Option<std::time::Instant> {
        self.app.next_wake()
    }

    fn wake(&mut self) -> bool {
        self.app.wake()
    }

    fn exiting(&mut self) {
        self.app.exiting();
        if let Err(message) = self.save() {
            // The window is closing: stderr is the one place left to say it.
            eprintln!("dwa-studio: {message}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(label: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("dwa-settings-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn config_dir_prefers_xdg_then_home_then_appdata() {
        let os = |s: &str| Some(OsString::from(s));
        assert_eq!(
            config_dir_from(os("/x"), os("/h"), os("/a")),
            Some(PathBuf::from("/x/dwa-studio"))
        );
        assert_eq!(
            config_dir_from(os(""), os("/h"), None),
            Some(PathBuf::from("/h/.config/dwa-studio"))
        );
        assert_eq!(
            config_dir_from(None, None, os("C:/a")),
            Some(PathBuf::from("C:/a/dwa-studio"))
        );
        assert_eq!(config_dir_from(None, os(""), None), None);
    }

    #[test]
    fn settings_round_trip_through_the_file() {
        let dir = temp_dir("round-trip");
        let store = SettingsStore::at(dir.join("nested").join(SETTINGS_FILE));
        let mut settings = Settings {
            window_size_pt: [1024.0, 700.5],
            last_map: Some(PathBuf::from("/maps/u trap.ron")),
            panels: PanelVisibility {
                fuzzy: false,
                ..PanelVisibility::default()
            },
            speed: None,
            ..Settings::default()
        };
        settings.params.v_max_mps = 0.75;
        settings.params.sensor_range_m = Some(3.0);
        store.save(&settings).expect("saves, creating the folder");
        let loaded = store.load();
        assert_eq!(loaded.notice, None);
        assert_eq!(loaded.settings, settings);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn missing_file_is_quietly_the_defaults() {
        let store = SettingsStore::at(temp_dir("missing").join(SETTINGS_FILE));
        let loaded = store.load();
        assert_eq!(loaded.settings, Settings::default());
        assert_eq!(loaded.notice, None);
    }

    #[test]
    fn corrupt_file_is_ignored_with_a_notice_naming_it() {
        let dir = temp_dir("corrupt");
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join(SETTINGS_FILE);
        std::fs::write(&path, "(window_size_pt: [1.0, oops").expect("write");
        let loaded = SettingsStore::at(path.clone()).load();
        assert_eq!(loaded.settings, Settings::default());
        let notice = loaded.notice.expect("a notice");
        assert!(notice.contains(&path.display().to_string()), "{notice}");
        assert!(notice.contains("defaults"), "{notice}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn partial_and_invalid_values_fall_back_field_by_field() {
        // An older file with only some fields; a newer one with a field this build lacks.
        let loaded = parse_settings("(last_map: Some(\"a.ron\"), from_the_future: 3)", "s.ron");
        assert_eq!(loaded.notice, None);
        assert_eq!(loaded.settings.last_map, Some(PathBuf::from("a.ron")));
        assert_eq!(loaded.settings.params, Params::paper_improved());

        let loaded = parse_settings(
            "(window_size_pt: (10.0, 5.0), speed: Some(-2.0), params: (v_max_mps: -1.0))",
            "s.ron",
        );
        let notice = loaded.notice.expect("notice");
        assert!(notice.contains("parameters reset"), "{notice}");
        assert!(notice.contains("window size"), "{notice}");
        assert!(notice.contains("speed"), "{notice}");
        assert_eq!(loaded.settings.params, Params::paper_improved());
        assert_eq!(
            loaded.settings.window_size_pt,
            Settings::default().window_size_pt
        );
        assert_eq!(loaded.settings.speed, Settings::default().speed);
    }

    #[test]
    fn settings_apply_to_an_app_and_come_back_from_it() {
        let dir = temp_dir("apply");
        std::fs::create_dir_all(&dir).expect("dir");
        let map_path = dir.join("corridor.ron");
        dwa_planner::save_map(&map_path, &dwa_planner::builtin_map1()).expect("map");
        let mut params = Params::paper_improved();
        params.v_max_mps = 0.6;
        let settings = Settings {
            last_map: Some(map_path.clone()),
            params: params.clone(),
            speed: Some(4.0),
            ..Settings::default()
        };
        let store = SettingsStore::at(dir.join(SETTINGS_FILE));
        store.save(&settings).expect("save");

        let app = crate::app::build_app(&crate::app::AppOptions::default(), None);
        let persistent = PersistentApp::start(app, Some(store.clone()), true);
        let app = &persistent.app;
        assert_eq!(app.state.file.as_deref(), Some(map_path.as_path()));
        assert_eq!(app.state.params, params);
        assert_eq!(app.state.run.params().v_max_mps, 0.6, "the run uses them");
        assert!(matches!(SPEEDS[app.state.playback.speed_index], Speed::Times(t) if t == 4.0));

        let back = settings_of_app(app, &settings, Some([1000.0, 700.0]));
        assert_eq!(back.params, params);
        assert_eq!(back.last_map, Some(map_path.clone()));
        assert_eq!(back.speed, Some(4.0));
        assert_eq!(back.window_size_pt, [1000.0, 700.0]);
        persistent.save().expect("saves");
        assert_eq!(store.load().settings.last_map, Some(map_path));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_map_named_on_the_command_line_wins_and_a_corrupt_file_leaves_a_notice() {
        let dir = temp_dir("notice");
        std::fs::create_dir_all(&dir).expect("dir");
        let store = SettingsStore::at(dir.join(SETTINGS_FILE));
        std::fs::write(store.path(), "garbage(").expect("write");
        let app = crate::app::build_app(&crate::app::AppOptions::default(), None);
        let before = app.state.notices.items().len();
        let persistent = PersistentApp::start(app, Some(store), false);
        assert_eq!(persistent.app.state.notices.items().len(), before + 1);
        assert_eq!(persistent.app.state.params, Params::paper_improved());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn speed_index_picks_the_nearest_menu_entry() {
        let menu = [Some(0.5), Some(1.0), Some(4.0), None];
        assert_eq!(speed_index(Some(1.0), &menu), Some(1));
        assert_eq!(speed_index(Some(3.0), &menu), Some(2));
        assert_eq!(speed_index(Some(0.1), &menu), Some(0));
        assert_eq!(speed_index(None, &menu), Some(3));
        assert_eq!(speed_index(None, &menu[..3]), None);
    }
}
