//! `dwa-studio [MAP] [--start ..] [--goal ..]`: opens the app.

use std::path::PathBuf;

use super::args::{load_map_with_overrides, PoseOverrides};
use super::CliError;
use crate::app::{run_app, AppOptions};

/// Opens the app on `map` (the built-in Map 1 when `None`).
///
/// A map the user named is checked first, so that a bad file is the same one-line error with
/// exit code 2 as for every other command; the app itself then loads it.
pub fn open_app(
    map: Option<PathBuf>,
    overrides: &PoseOverrides,
    play: bool,
) -> Result<(), CliError> {
    if let Some(path) = &map {
        load_map_with_overrides(path, overrides, None)?;
    }
    let options = AppOptions {
        map,
        start: overrides
            .start
            .map(|start| [start.x_m, start.y_m, start.heading_deg]),
        goal: overrides.goal.map(|goal| [goal.x_m, goal.y_m]),
        play,
    };
    run_app(options).map_err(CliError::failure)
}
