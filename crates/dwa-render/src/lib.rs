//! # dwa-render
//!
//! The GPU renderer of the DWA Studio canvas: wgpu pipelines and WGSL shaders (in the
//! workspace's `shaders/` folder), one layer per file, drawing a plain-data [`Scene`] through
//! a [`Camera`]. It runs headless ([`offscreen`]: an image read back from the GPU, saved as
//! PNG) and, with the `egui` feature, inside an egui frame through one paint callback
//! ([`egui_bridge`]).
//!
//! Layers, bottom to top, one file each: `grid.rs` (cells and background), `grid_lines.rs`,
//! `distance_overlay.rs`, `trajectories.rs` (candidates), `trail.rs` (executed paths) and
//! `markers.rs` (robots, start, goal, sensor range); `lines.rs` is the line primitive the
//! trajectory and trail layers share.
//!
//! Architecture invariants: the renderer knows neither the planner nor any UI panel: a
//! [`Scene`] of plain values goes in, pixels come out. [`camera`] is the only place that
//! converts between screen coordinates (y down) and world metres (y up).

pub use glam;

pub mod camera;
mod distance_overlay;
#[cfg(feature = "egui")]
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
mod trail;
mod trajectories;

pub use camera::Camera;
pub use gpu::{headless_device, GpuError, HeadlessGpu};
pub use gpu_util::{shader_source, TargetConfig, Viewport, COMMON_WGSL, LAYER_SHADERS};
pub use grid::CellBox;
pub use offscreen::{
    draw_and_read_back, fit_camera, render_scene_png, save_png, Offscreen, OffscreenTarget,
    RenderError,
};
pub use palette::score_color;
pub use renderer::{PrepareStats, Renderer};
pub use scene::{
    CandidateKind, CandidatePath, DistanceImage, GoalMarker, GridImage, LineStyle, Outline,
    RobotMarker, Scene, StartMarker, Trail,
};
