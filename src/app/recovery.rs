//! Autosave of unsaved edits to a recovery file, and the offer to restore it at the next
//! start.
//!
//! The recovery map lives in `$XDG_CONFIG_HOME/dwa-studio/recovery.ron` (or
//! `$HOME/.config/dwa-studio/recovery.ron`), written atomically by the map saver; beside it,
//! `recovery-origin.txt` names the file the edits belong to, if any. A save, or discarding the
//! edits, removes both.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use crate::editor::Map;

/// The recovery files in one directory.
#[derive(Clone, Debug)]
pub struct Recovery {
    dir: PathBuf,
    /// A failed write is reported once, not every few seconds.
    reported_failure: bool,
}

/// A recovery file found at start.
#[derive(Clone, Debug)]
pub struct Found {
    /// When it was written.
    pub modified: Option<SystemTime>,
    /// The file the edits belong to.
    pub origin: Option<PathBuf>,
}

impl Recovery {
    /// Recovery files in `dir` (created on the first write).
    pub fn in_dir(dir: PathBuf) -> Self {
        Self {
            dir,
            reported_failure: false,
        }
    }

    /// The platform's config directory for the app, from `XDG_CONFIG_HOME` or `HOME`;
    /// `None` when neither is set.
    pub fn platform_default() -> Option<Self> {
        let base = std::env::var_os("XDG_CONFIG_HOME")
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
            .or_else(|| {
                std::env::var_os("HOME")
                    .filter(|v| !v.is_empty())
                    .map(|home| PathBuf::from(home).join(".config"))
            })
            .or_else(|| std::env::var_os("APPDATA").map(PathBuf::from))?;
        Some(Self::in_dir(base.join("dwa-studio")))
    }

    /// The recovery map file.
    pub fn map_path(&self) -> PathBuf {
        self.dir.join("recovery.ron")
    }

    fn origin_path(&self) -> PathBuf {
        self.dir.join("recovery-origin.txt")
    }

    /// Writes the recovery copy of `map` (edits of `origin`, if any). Returns a message the
    /// first time a write fails; later failures are quiet.
    pub fn write(&mut self, map: &Map, origin: Option<&Path>) -> Result<(), String> {
        let result = std::fs::create_dir_all(&self.dir)
            .map_err(|e| format!("{}: {e}", self.dir.display()))
            .and_then(|()| dwa_planner::save_map(&self.map_path(), map).map_err(|e| e.to_string()))
            .and_then(|()| {
                let text = origin.map(|p| p.display().to_string()).unwrap_or_default();
                // Atomic like the map, so that a crash never leaves half a path.
                dwa_planner::formats::write_atomic(&self.origin_path(), text.as_bytes())
                    .map_err(|e| e.to_string())
            });
        match result {
            Ok(()) => {
                self.reported_failure = false;
                Ok(())
            }
            Err(message) if !self.reported_failure => {
                self.reported_failure = true;
                Err(format!("autosave failed: {message}"))
            }
            Err(_) => Ok(()),
        }
    }

    /// The recovery file, if one was left by an earlier session.
    pub fn find(&self) -> Option<Found> {
        let meta = std::fs::metadata(self.map_path()).ok()?;
        let origin = std::fs::read_to_string(self.origin_path())
            .ok()
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .map(PathBuf::from);
        Some(Found {
            modified: meta.modified().ok(),
            origin,
        })
    }

    /// Loads the recovery map.
    pub fn load(&self) -> Result<Map, String> {
        dwa_planner::load_map(&self.map_path()).map_err(|e| e.to_string())
    }

    /// Removes the recovery files (after a save, or when the edits were discarded).
    pub fn remove(&self) {
        // A missing file is the normal case; other errors leave a stale copy that the next
        // start offers again, which loses nothing.
        let _ = std::fs::remove_file(self.map_path());
        let _ = std::fs::remove_file(self.origin_path());
    }
}
