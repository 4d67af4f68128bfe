//! `dwa-studio generate`: map sets for users' own benchmarks, written as RON files.

use std::path::PathBuf;

use clap::Args;
use dwa_planner::generate::{generate_map, MapKind};

use super::maps::save_map;
use super::{print_stdout, CliError};

/// Flags of `dwa-studio generate`.
#[derive(Clone, Debug, Args)]
pub struct GenerateArgs {
    /// random (12 x 12 m blocks, as the paper's maps), office, maze or corridor.
    #[arg(long, value_parser = parse_kind)]
    pub kind: MapKind,

    /// How many maps.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub count: u64,

    /// The first seed; map i is made from seed S + i, so a set is the same on every machine.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,

    /// The folder to write KIND-NNN.ron into (made if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

fn parse_kind(text: &str) -> Result<MapKind, String> {
    text.parse()
}

/// `dwa-studio generate`.
pub fn run(arguments: &GenerateArgs) -> Result<(), CliError> {
    std::fs::create_dir_all(&arguments.out)
        .map_err(|error| CliError::file(&arguments.out, "create", &error))?;
    let digits = arguments.count.saturating_sub(1).to_string().len().max(3);
    for i in 0..arguments.count {
        let seed = arguments.seed.wrapping_add(i);
        let map = generate_map(arguments.kind, seed).ok_or_else(|| {
            CliError::failure(format!(
                "no passable {} map from seed {seed}",
                arguments.kind
            ))
        })?;
        let path = arguments
            .out
            .join(format!("{}-{i:0digits$}.ron", arguments.kind.name()));
        save_map(&path, &map).map_err(|error| CliError::bad_input(error.to_string()))?;
    }
    print_stdout(&format!(
        "wrote {} {} maps to {}\n",
        arguments.count,
        arguments.kind,
        arguments.out.display()
    ))
}
