//! `dwa-studio info`: what a map holds.

use std::fmt::Write as _;

use clap::Args;
use serde::Serialize;

use super::args::MapArgs;
use super::maps::Map;
use super::{print_stdout, CliError};

/// Flags of `dwa-studio info`.
#[derive(Clone, Debug, Args)]
pub struct InfoArgs {
    /// The map and optional start/goal overrides.
    #[command(flatten)]
    pub map: MapArgs,

    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The start pose as files and flags show it (degrees).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StartInfo {
    /// Metres.
    pub x: f64,
    /// Metres.
    pub y: f64,
    /// Degrees counter-clockwise from +x.
    pub heading_deg: f64,
}

/// The goal position.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GoalInfo {
    /// Metres.
    pub x: f64,
    /// Metres.
    pub y: f64,
}

/// The JSON object of `info --json`, with fixed keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MapInfo {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// Metres per cell.
    pub resolution: f64,
    /// Number of obstacle cells.
    pub obstacle_cells: usize,
    /// Start pose.
    pub start: StartInfo,
    /// Goal position.
    pub goal: GoalInfo,
}

impl MapInfo {
    /// The facts of `map`.
    pub fn of(map: &Map) -> Self {
        Self {
            width: map.grid.width(),
            height: map.grid.height(),
            resolution: map.grid.resolution_m(),
            obstacle_cells: map.grid.obstacle_count(),
            start: StartInfo {
                x: map.start.x,
                y: map.start.y,
                // Degrees → radians → degrees is not exact; files hold short decimals.
                heading_deg: round_to_nanodegrees(map.start.heading_rad.to_degrees()),
            },
            goal: GoalInfo {
                x: map.goal[0],
                y: map.goal[1],
            },
        }
    }
}

/// Rounds to 1e-9°, so that 18° read from a file prints as 18, not 18.000000000000004.
fn round_to_nanodegrees(degrees: f64) -> f64 {
    (degrees * 1e9).round() / 1e9
}

/// `dwa-studio info`.
pub fn run(arguments: &InfoArgs) -> Result<(), CliError> {
    let map = arguments.map.load()?;
    let info = MapInfo::of(&map);
    if arguments.json {
        let json = serde_json::to_string_pretty(&info)
            .map_err(|error| CliError::failure(format!("cannot encode JSON: {error}")))?;
        print_stdout(&format!("{json}\n"))?;
    } else {
        let mut text = String::new();
        let origin = map.grid.origin_m();
        let size = map.grid.max_corner_m();
        let _ = writeln!(text, "name            {}", map.name);
        let _ = writeln!(text, "file            {}", arguments.map.map.display());
        let _ = writeln!(
            text,
            "size            {} × {} cells, {:.2} × {:.2} m",
            info.width,
            info.height,
            size[0] - origin[0],
            size[1] - origin[1]
        );
        let _ = writeln!(text, "resolution      {} m/cell", info.resolution);
        let _ = writeln!(text, "origin          ({}, {}) m", origin[0], origin[1]);
        let _ = writeln!(text, "obstacle_cells  {}", info.obstacle_cells);
        let _ = writeln!(
            text,
            "start           ({}, {}) m, heading {}°",
            info.start.x, info.start.y, info.start.heading_deg
        );
        let _ = writeln!(text, "goal            ({}, {}) m", info.goal.x, info.goal.y);
        print_stdout(&text)?;
    }
    Ok(())
}
