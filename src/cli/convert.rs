//! `dwa-studio convert IN OUT`: between the map formats, by file extension.

use std::path::PathBuf;

use clap::Args;

use super::args::{load_map_with_overrides, parse_positive, PoseOverrides};
use super::{print_stdout, CliError};

/// Flags of `dwa-studio convert`.
#[derive(Clone, Debug, Args)]
pub struct ConvertArgs {
    /// The map to read: RON, ROS map_server YAML, MovingAI .map or PNG.
    #[arg(value_name = "IN")]
    pub input: PathBuf,

    /// The file to write; its extension picks the format (.ron, or .yaml for ROS map_server
    /// with its image beside it).
    #[arg(value_name = "OUT")]
    pub output: PathBuf,

    /// Start and goal for formats without them (written into a RON output).
    #[command(flatten)]
    pub overrides: PoseOverrides,

    /// Metres per cell when IN is a PNG or MovingAI map (default 0.05 for PNG).
    #[arg(long, value_name = "M", value_parser = parse_positive, allow_hyphen_values = true)]
    pub resolution: Option<f64>,
}

/// `dwa-studio convert`.
pub fn run(arguments: &ConvertArgs) -> Result<(), CliError> {
    let map =
        load_map_with_overrides(&arguments.input, &arguments.overrides, arguments.resolution)?;
    let keeps_movers = arguments
        .output
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ron"));
    super::maps::save_map(&arguments.output, &map)?;
    if !map.movers.is_empty() && !keeps_movers {
        // A warning, not an error: the grid, start and goal are still worth converting.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "warning: {}: the {} mover(s) of {} are not written: only the RON format holds movers",
            arguments.output.display(),
            map.movers.len(),
            arguments.input.display()
        );
    }
    print_stdout(&format!(
        "{} -> {} ({} × {} cells)\n",
        arguments.input.display(),
        arguments.output.display(),
        map.grid.width(),
        map.grid.height()
    ))?;
    Ok(())
}
