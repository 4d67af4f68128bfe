//! The `dwa-studio` command line: one file per command.
//!
//! Every command returns `Result<(), CliError>`; [`main`] turns an error into one line on
//! stderr and the exit code it carries (2 for bad input, 1 for a failed check or a missing
//! capability). Nothing a user types or feeds in may panic.

pub mod args;
pub mod batch;
pub mod bench;
pub mod convert;
pub mod error;
pub mod experiment;
pub mod footprint_arg;
pub mod generate;
pub mod info;
pub mod maps;
pub mod open;
pub mod render;
pub mod run;
pub mod soak;
pub mod soak_movers;
pub mod sweep;
pub mod sweep_picture;

use std::ffi::OsString;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use error::CliError;

/// `dwa-studio`: the original and the fuzzy-weighted improved Dynamic Window Approach,
/// live in a window or headless.
#[derive(Debug, Parser)]
#[command(
    name = "dwa-studio",
    version,
    about = "Dynamic Window Approach planner studio: the original DWA and the fuzzy-weighted improved DWA",
    long_about = "Dynamic Window Approach planner studio: the original DWA and the fuzzy-weighted \
                  improved DWA of \"A Local Path Planning Algorithm for Robots Based on Improved DWA\".\n\n\
                  Without a command, opens the app on MAP (or on the built-in Map 1).",
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    /// Map to open in the app: RON, ROS map_server YAML, MovingAI .map or PNG.
    #[arg(value_name = "MAP")]
    pub map: Option<PathBuf>,

    /// Start pose override for the app.
    #[command(flatten)]
    pub overrides: args::PoseOverrides,

    /// Start playing the run as soon as the app opens.
    #[arg(long)]
    pub play: bool,

    /// A headless command; without one the app opens.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The headless commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// One headless run; prints the metrics.
    Run(run::RunArgs),
    /// The paper's table (Tables 5-6) for a map: five fixed (β, γ) pairs and the improved planner.
    Experiment(experiment::ExperimentArgs),
    /// Size, resolution, obstacle count, start and goal of a map.
    Info(info::InfoArgs),
    /// Convert a map between formats, by file extension.
    Convert(convert::ConvertArgs),
    /// Headless GPU render of a run to a PNG: the map, the robot, its trail and the last cycle's candidates.
    Render(render::RenderArgs),
    /// Planner timings: planning cycles and distance-field builds.
    Bench(bench::BenchArgs),
    /// Every map (files, folders) under every configuration: a summary per configuration, CSV/JSON per run.
    Batch(batch::BatchArgs),
    /// Generate a set of maps (random, office, maze, corridor) for benchmarks.
    Generate(generate::GenerateArgs),
    /// The original planner at every fixed (beta, gamma) of a grid on a map or a set: a heat map PNG, CSV, JSON.
    Sweep(sweep::SweepArgs),
    /// Soak test: N random maps, both planners; fails on any panic, NaN or broken invariant.
    Soak(soak::SoakArgs),
}

/// Parses the process arguments, runs the command, and returns the process exit code.
pub fn main() -> ExitCode {
    main_with_args(std::env::args_os())
}

/// [`main`] with explicit arguments (the first one is the program name).
pub fn main_with_args<I, T>(arguments: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(arguments) {
        Ok(cli) => cli,
        Err(error) => return report_clap_error(error),
    };
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            print_error_line(&error.message);
            ExitCode::from(error.exit_code)
        }
    }
}

/// Runs the parsed command line.
pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        None => open::open_app(cli.map, &cli.overrides, cli.play),
        Some(Command::Run(arguments)) => run::run(&arguments),
        Some(Command::Experiment(arguments)) => experiment::run(&arguments),
        Some(Command::Info(arguments)) => info::run(&arguments),
        Some(Command::Convert(arguments)) => convert::run(&arguments),
        Some(Command::Render(arguments)) => render::run(&arguments),
        Some(Command::Bench(arguments)) => bench::run(&arguments),
        Some(Command::Soak(arguments)) => soak::run(&arguments),
        Some(Command::Batch(arguments)) => batch::run(&arguments),
        Some(Command::Generate(arguments)) => generate::run(&arguments),
        Some(Command::Sweep(arguments)) => sweep::run(&arguments),
    }
}

/// `--help` and `--version` print as clap prints them (exit 0); every real parse error becomes
/// a one-line error with exit code 2.
fn report_clap_error(error: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match error.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // Printing help can only fail when stdout is closed; nothing useful is left to do then.
            let _ = error.print();
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!(
                "dwa-studio: error: {} (see --help)",
                clap_error_line(&error)
            );
            ExitCode::from(error::EXIT_BAD_INPUT)
        }
    }
}

/// Writes `text` to stdout. A reader that went away (`dwa-studio experiment … | head -1`) is
/// not an error; any other failure is one line with exit code 1, never `println!`'s panic.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(error) => Err(CliError::failure(format!(
            "cannot write to stdout: {error}"
        ))),
    }
}

/// The one error line on stderr. If stderr itself is gone there is nobody left to tell, so a
/// failed write is ignored rather than turned into a panic.
fn print_error_line(message: &str) {
    let _ = writeln!(std::io::stderr().lock(), "dwa-studio: error: {message}");
}

/// clap's message folded onto one line: its lines up to the usage block, without the
/// "error: " prefix.
fn clap_error_line(error: &clap::Error) -> String {
    let rendered = error.render().to_string();
    let parts: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .take_while(|line| !line.starts_with("Usage:") && !line.starts_with("For more information"))
        .filter(|line| !line.is_empty())
        .collect();
    let line = parts.join(" ");
    let line = line.strip_prefix("error: ").unwrap_or(&line).to_string();
    if line.is_empty() {
        "invalid command line".to_string()
    } else {
        line
    }
}
