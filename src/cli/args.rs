//! Flags shared by several commands (`--map`, `--start`, `--goal`) and their value parsers.
//!
//! Value parsers return a message that clap prints as the one-line error (exit code 2).

use std::path::{Path, PathBuf};

use clap::Args;
use dwa_planner::Pose;

use super::maps::{load_map_with, validate_map, ImportOptions, Map};

use super::CliError;

/// `--start X,Y,HEADING_DEG`: metres, metres, degrees counter-clockwise from +x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartOverride {
    /// x of the start position, metres.
    pub x_m: f64,
    /// y of the start position, metres.
    pub y_m: f64,
    /// Start heading, degrees counter-clockwise from +x.
    pub heading_deg: f64,
}

impl StartOverride {
    /// The start pose in the planner's units (radians).
    pub fn pose(&self) -> Pose {
        Pose {
            x: self.x_m,
            y: self.y_m,
            heading_rad: self.heading_deg.to_radians(),
        }
    }
}

/// `--goal X,Y`: metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalOverride {
    /// x of the goal, metres.
    pub x_m: f64,
    /// y of the goal, metres.
    pub y_m: f64,
}

/// `--start` and `--goal`: needed for formats without them, and override a RON map's.
#[derive(Clone, Debug, Default, Args)]
pub struct PoseOverrides {
    /// Start pose, metres and degrees (needed for ROS, MovingAI and PNG maps; overrides a RON map's).
    #[arg(long, value_name = "X,Y,HEADING_DEG", value_parser = parse_start, allow_hyphen_values = true)]
    pub start: Option<StartOverride>,

    /// Goal position, metres (needed for ROS, MovingAI and PNG maps; overrides a RON map's).
    #[arg(long, value_name = "X,Y", value_parser = parse_goal, allow_hyphen_values = true)]
    pub goal: Option<GoalOverride>,
}

/// `--map F` plus the pose overrides.
#[derive(Clone, Debug, Args)]
pub struct MapArgs {
    /// Map file: RON (maps/*.ron), ROS map_server YAML (its image beside it), MovingAI .map, or PNG (dark = obstacle).
    #[arg(long, value_name = "F")]
    pub map: PathBuf,

    /// Metres per cell for PNG and MovingAI maps (default 0.05 for PNG); RON and ROS maps
    /// carry their own.
    #[arg(long, value_name = "M", value_parser = parse_positive, allow_hyphen_values = true)]
    pub resolution: Option<f64>,

    /// Start and goal overrides.
    #[command(flatten)]
    pub overrides: PoseOverrides,
}

impl MapArgs {
    /// Loads the map, applies `--start` / `--goal`, and validates the result.
    pub fn load(&self) -> Result<Map, CliError> {
        load_map_with_overrides(&self.map, &self.overrides, self.resolution)
    }
}

/// Loads any supported map format (`resolution_m` for formats without one), applies the
/// overrides and validates the result, so that an override that puts the start inside an
/// obstacle is refused like a bad file.
pub fn load_map_with_overrides(
    path: &Path,
    overrides: &PoseOverrides,
    resolution_m: Option<f64>,
) -> Result<Map, CliError> {
    let options = ImportOptions { resolution_m };
    let mut map = load_map_with(path, &options)?;
    apply_overrides(&mut map, overrides);
    if overrides.start.is_some() || overrides.goal.is_some() {
        let file = path.display().to_string();
        validate_map(&map, &file).map_err(|error| {
            CliError::bad_input(format!("{error} (after applying --start/--goal)"))
        })?;
    }
    Ok(map)
}

/// Replaces the map's start and goal by the overrides given.
pub fn apply_overrides(map: &mut Map, overrides: &PoseOverrides) {
    if let Some(start) = overrides.start {
        map.start = start.pose();
    }
    if let Some(goal) = overrides.goal {
        map.goal = [goal.x_m, goal.y_m];
    }
}

/// Parses `X,Y,HEADING_DEG`.
pub fn parse_start(text: &str) -> Result<StartOverride, String> {
    let numbers = parse_numbers(text, 3, "X,Y,HEADING_DEG (metres, metres, degrees)")?;
    Ok(StartOverride {
        x_m: numbers[0],
        y_m: numbers[1],
        heading_deg: numbers[2],
    })
}

/// Parses `X,Y`.
pub fn parse_goal(text: &str) -> Result<GoalOverride, String> {
    let numbers = parse_numbers(text, 2, "X,Y (metres)")?;
    Ok(GoalOverride {
        x_m: numbers[0],
        y_m: numbers[1],
    })
}

/// Parses exactly `count` comma-separated finite numbers.
fn parse_numbers(text: &str, count: usize, shape: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != count {
        return Err(format!(
            "expected {count} comma-separated numbers {shape}, got {}",
            parts.len()
        ));
    }
    parts
        .iter()
        .map(|part| parse_finite(part).map_err(|message| format!("{message} in {shape}")))
        .collect()
}

/// A finite number (no NaN, no infinity).
pub fn parse_finite(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("'{text}' is not a finite number"))
    }
}

/// A finite number ≥ 0 (weights).
pub fn parse_non_negative(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(format!("'{text}' must not be negative"))
    }
}

/// A finite number > 0 (ranges, sizes).
pub fn parse_positive(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(format!("'{text}' must be greater than 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_parses_three_numbers_and_converts_degrees() {
        let start = parse_start("1.5, -2,90").unwrap();
        assert_eq!(start.x_m, 1.5);
        assert_eq!(start.y_m, -2.0);
        assert!((start.pose().heading_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn start_refuses_wrong_count_and_non_numbers() {
        assert!(parse_start("1,2").unwrap_err().contains("expected 3"));
        assert!(parse_start("1,x,3")
            .unwrap_err()
            .contains("'x' is not a number"));
        assert!(parse_start("1,2,NaN").unwrap_err().contains("not a finite"));
        assert!(parse_start("1,2,inf").unwrap_err().contains("not a finite"));
    }

    #[test]
    fn goal_parses_two_numbers() {
        assert_eq!(
            parse_goal("11,10").unwrap(),
            GoalOverride {
                x_m: 11.0,
                y_m: 10.0
            }
        );
        assert!(parse_goal("11,10,3").is_err());
        assert!(parse_goal("").is_err());
    }

    #[test]
    fn number_parsers_check_sign() {
        assert_eq!(parse_non_negative("0").unwrap(), 0.0);
        assert!(parse_non_negative("-0.1").is_err());
        assert!(parse_positive("0").is_err());
        assert_eq!(parse_positive("2.5").unwrap(), 2.5);
    }
}
