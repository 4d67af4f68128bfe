//! `dwa-studio render`: a headless GPU render of a run to a PNG.
//!
//! Loads the map, runs N cycles with candidate capture on, and draws the map, the robot, its
//! trail and every candidate of the last cycle with the app's own renderer, offscreen.

use std::path::{Path, PathBuf};

use clap::Args;
use dwa_planner::{FuzzySystem, Params};

use super::args::MapArgs;
use super::run::{planner_setup, start_run, PlannerArgs};
use super::{print_stdout, CliError};
use crate::app::scene_from_run::{render_run_png, SceneOptions};
use crate::app::{build_app, render_app_ui, AppOptions};
use dwa_render::{save_png, RenderError};

/// Largest image side accepted on the command line; the GPU's own limit may be lower and is
/// checked by the renderer.
pub const MAX_SIDE_PX: u32 = 16_384;

/// Frames of the app's ui before the picture is taken: panels settle after the first two.
const UI_FRAMES: usize = 3;

/// Flags of `dwa-studio render`.
#[derive(Clone, Debug, Args)]
pub struct RenderArgs {
    /// The map and optional start/goal overrides.
    #[command(flatten)]
    pub map: MapArgs,

    /// The PNG file to write.
    #[arg(long, value_name = "PNG")]
    pub out: PathBuf,

    /// Control cycles to run before drawing (0: the map, start and goal only).
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=10_000_000), allow_hyphen_values = true)]
    pub steps: u64,

    /// Image width, pixels.
    #[arg(long, value_name = "W", default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE_PX)), allow_hyphen_values = true)]
    pub width: u32,

    /// Image height, pixels.
    #[arg(long, value_name = "H", default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE_PX)), allow_hyphen_values = true)]
    pub height: u32,

    /// Render the whole app window (panels, gauges, plots) instead of the canvas alone.
    #[arg(long)]
    pub ui: bool,

    /// With `--ui`: open the teaching views (velocity space, below the fuzzy panel: give the
    /// picture room, e.g. `--height 1500`).
    #[arg(long, requires = "ui")]
    pub views: bool,

    /// The planner and its weights.
    #[command(flatten)]
    pub planner: PlannerArgs,
}

/// `dwa-studio render`.
pub fn run(arguments: &RenderArgs) -> Result<(), CliError> {
    let map = arguments.map.load()?;
    let setup = planner_setup(&arguments.planner)?;
    check_output_dir(&arguments.out)?;
    if arguments.ui {
        return render_window(arguments, setup.params);
    }
    let mut run = start_run(&map, setup.params, FuzzySystem::paper())
        .map_err(|error| CliError::bad_input(format!("invalid {error}")))?;
    run.set_capture_candidates(true);
    for _ in 0..arguments.steps {
        if run.step().is_some() {
            break;
        }
    }
    render_run_png(
        &run,
        &SceneOptions::default(),
        arguments.width,
        arguments.height,
        &arguments.out,
    )
    .map_err(render_error)?;
    print_stdout(&format!(
        "{}: {} × {} px after {} cycles{}\n",
        arguments.out.display(),
        arguments.width,
        arguments.height,
        run.trace().len(),
        run.outcome()
            .map_or_else(String::new, |outcome| format!(" (run ended: {outcome})"))
    ))?;
    Ok(())
}

/// `render --ui`: the whole app window, built headless on the same map and parameters, after
/// the same number of cycles.
fn render_window(arguments: &RenderArgs, params: Params) -> Result<(), CliError> {
    let overrides = &arguments.map.overrides;
    let options = AppOptions {
        map: Some(arguments.map.map.clone()),
        start: overrides
            .start
            .map(|start| [start.x_m, start.y_m, start.heading_deg]),
        goal: overrides.goal.map(|goal| [goal.x_m, goal.y_m]),
        play: false,
    };
    // No recovery: a screenshot must neither offer nor write an autosave.
    let mut app = build_app(&options, None);
    // Hide wall-clock timings, so that the same command gives the same picture.
    app.deterministic = true;
    app.expand_views = arguments.views;
    app.state.set_params(params);
    let mut cycles = 0u64;
    while cycles < arguments.steps && app.state.step_once() {
        cycles += 1;
    }
    let image = render_app_ui(&mut app, arguments.width, arguments.height, 1.0, UI_FRAMES)
        .map_err(CliError::failure)?;
    save_png(&image, &arguments.out).map_err(render_error)?;
    print_stdout(&format!(
        "{}: the app window, {} × {} px, after {cycles} cycles\n",
        arguments.out.display(),
        arguments.width,
        arguments.height
    ))?;
    Ok(())
}

/// Fails fast, before the GPU starts, when the PNG's folder does not exist.
fn check_output_dir(out: &Path) -> Result<(), CliError> {
    let parent = out.parent().filter(|parent| !parent.as_os_str().is_empty());
    match parent {
        Some(parent) if !parent.is_dir() => Err(CliError::bad_input(format!(
            "{}: cannot write: the folder {} does not exist",
            out.display(),
            parent.display()
        ))),
        _ => Ok(()),
    }
}

/// A file the user named that cannot be written, or a size the GPU refuses, is bad input;
/// no adapter or a failed read-back is a missing capability.
fn render_error(error: RenderError) -> CliError {
    match error {
        RenderError::BadSize { .. } | RenderError::Io { .. } => {
            CliError::bad_input(error.to_string())
        }
        RenderError::Gpu(_) | RenderError::Readback(_) => CliError::failure(error.to_string()),
    }
}
