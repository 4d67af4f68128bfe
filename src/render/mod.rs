//! The GPU renderer of the world canvas: wgpu pipelines and WGSL shaders (in `shaders/`), one
//! layer per file, drawing a plain-data [`Scene`] through a [`Camera`].
//!
//! Data flows map → planner → trace → [`Scene`] → [`Renderer`]. The renderer knows the
//! planner's data types (for [`mod@scene_from_run`]) but nothing of egui panels; its one bridge
//! into egui is [`egui_bridge`]. It renders headless too ([`offscreen`]), for the `render`
//! command and the tests.
//!
//! Layers, bottom to top, one file each: `grid.rs` (cells and background), `grid_lines.rs`,
//! `distance_overlay.rs`, `trajectories.rs` (candidates), `trail.rs` (executed paths) and
//! `markers.rs` (robots, start, goal, sensor range); `lines.rs` is the line primitive the
//! trajectory and trail layers share.
//!
//! Architecture invariant: [`camera`] is the only place that converts between screen
//! coordinates (y down) and world metres (y up).

pub mod camera;
mod distance_overlay;
pub mod egui_bridge;
pub mod gpu;
mod gpu_util;
mod grid;
mod grid_lines;
mod lines;
mod markers;
pub mod offscreen;
pub mod palette;
mod renderer;
pub mod scene;
pub mod scene_from_run;
mod trail;
mod trajectories;

pub use camera::Camera;
pub use gpu::{headless_device, GpuError, HeadlessGpu};
pub use gpu_util::{shader_source, TargetConfig, Viewport, COMMON_WGSL, LAYER_SHADERS};
pub use grid::CellBox;
pub use offscreen::{
    fit_camera, render_run_png, render_scene_png, save_png, Offscreen, RenderError,
};
pub use palette::score_color;
pub use renderer::{PrepareStats, Renderer};
pub use scene::{
    CandidateKind, CandidatePath, DistanceImage, GoalMarker, GridImage, LineStyle, Outline,
    RobotMarker, Scene, StartMarker, Trail,
};
pub use scene_from_run::{scene_from_run, SceneOptions};
