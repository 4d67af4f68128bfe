//! The [`Renderer`]: every layer's pipeline, built once, and the per-frame upload and draw.

use std::time::{Duration, Instant};

use crate::camera::Camera;
use crate::distance_overlay::DistanceLayer;
use crate::gpu_util::{self, TargetConfig, ViewUniform, Viewport};
use crate::grid::{CellBox, GridLayer};
use crate::grid_lines::GridLinesLayer;
use crate::lines::LinePipeline;
use crate::markers::MarkerLayer;
use crate::scene::Scene;
use crate::trail::{OutlineLayer, TrailLayer};
use crate::trajectories::TrajectoryLayer;

/// What the last [`Renderer::prepare`] did, for tests and the status bar.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PrepareStats {
    /// The grid cells uploaded to the texture (`None`: the texture was already up to date).
    pub grid_upload: Option<CellBox>,
    /// Candidate segments drawn.
    pub candidate_segments: u32,
    /// Bytes the candidate instance buffer can hold (it only grows).
    pub candidate_capacity_bytes: u64,
    /// Bytes of candidate segments this `prepare` built and wrote: 0 when the scene's
    /// `candidates_revision` (non-zero) and line style were those of the last one.
    pub candidate_upload_bytes: u64,
    /// How long `prepare` took on the CPU (building and queueing the uploads).
    pub prepare_time: Duration,
}

/// Draws [`Scene`]s into a render pass. Pipelines are built once in [`Renderer::new`]; each
/// frame call [`Renderer::prepare`] (uploads) and then [`Renderer::paint`] (draw calls) inside
/// a pass whose colour target matches the format given at construction.
///
/// # Example
/// ```no_run
/// # fn demo(device: &wgpu::Device, queue: &wgpu::Queue, pass: &mut wgpu::RenderPass<'_>) {
/// use dwa_render::{Camera, Renderer, Scene, Viewport};
/// let mut renderer = Renderer::new(device, wgpu::TextureFormat::Rgba8Unorm);
/// let scene = Scene::default();
/// let camera = Camera::new([6.0, 6.0], 40.0);
/// renderer.prepare(device, queue, &scene, &camera, Viewport::from_pixels(640, 480));
/// renderer.paint(pass);
/// # }
/// ```
pub struct Renderer {
    target: TargetConfig,
    view_buffer: wgpu::Buffer,
    view_bind_group: wgpu::BindGroup,
    grid: GridLayer,
    grid_lines: GridLinesLayer,
    distance: DistanceLayer,
    line_pipeline: LinePipeline,
    trajectories: TrajectoryLayer,
    trail: TrailLayer,
    markers: MarkerLayer,
    outlines: OutlineLayer,
    stats: PrepareStats,
}

impl Renderer {
    /// Builds every pipeline for a pass with one colour target of `target_format`, no MSAA and
    /// no depth attachment.
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        Self::with_target(device, TargetConfig::color_only(target_format))
    }

    /// Builds every pipeline for a pass described by `target` (MSAA, depth attachment).
    pub fn with_target(device: &wgpu::Device, target: TargetConfig) -> Self {
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("canvas view"),
            entries: &[gpu_util::uniform_entry(0)],
        });
        let initial = ViewUniform::new(&Camera::default(), Viewport::from_pixels(1, 1), false);
        let view_buffer = gpu_util::uniform_buffer(device, "canvas view", &initial);
        let view_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("canvas view"),
            layout: &view_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: view_buffer.as_entire_binding(),
            }],
        });
        Self {
            target,
            grid: GridLayer::new(device, &view_layout, target),
            grid_lines: GridLinesLayer::new(device, &view_layout, target),
            distance: DistanceLayer::new(device, &view_layout, target),
            line_pipeline: LinePipeline::new(device, &view_layout, target),
            trajectories: TrajectoryLayer::new(),
            trail: TrailLayer::new(),
            markers: MarkerLayer::new(device, &view_layout, target),
            outlines: OutlineLayer::new(),
            view_buffer,
            view_bind_group,
            stats: PrepareStats::default(),
        }
    }

    /// The pass description the pipelines were built for.
    pub fn target(&self) -> TargetConfig {
        self.target
    }

    /// Uploads everything `scene` needs for a viewport of `viewport` seen through `camera`
    /// (camera in the viewport's points). Buffers are reused and only grow; the grid texture
    /// is touched only where cells changed.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &Camera,
        viewport: Viewport,
    ) {
        let started = Instant::now();
        let view = ViewUniform::new(camera, viewport, self.target.format.is_srgb());
        queue.write_buffer(&self.view_buffer, 0, bytemuck::bytes_of(&view));
        let grid = scene.grid.as_deref();
        self.grid.prepare(device, queue, grid);
        self.grid_lines.prepare(queue, grid, scene.grid_lines);
        self.distance
            .prepare(device, queue, scene.distance.as_deref());
        self.trajectories.prepare(
            device,
            queue,
            &scene.candidates,
            scene.candidates_revision,
            &scene.style,
        );
        self.trail
            .prepare(device, queue, &scene.trails, &scene.style);
        self.markers.prepare(device, queue, scene);
        self.outlines.prepare(device, queue, &scene.outlines);
        self.stats = PrepareStats {
            grid_upload: self.grid.last_upload(),
            candidate_segments: self.trajectories.segment_count(),
            candidate_capacity_bytes: self.trajectories.capacity_bytes(),
            candidate_upload_bytes: self.trajectories.last_upload_bytes(),
            prepare_time: started.elapsed(),
        };
    }

    /// Records the draw calls of the last prepared scene, bottom layer first. The pass's
    /// viewport must be the canvas area that `prepare` was given.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.view_bind_group, &[]);
        self.grid.paint(pass);
        self.grid_lines.paint(pass);
        self.distance.paint(pass);
        self.trajectories.paint(pass, &self.line_pipeline);
        self.trail.paint(pass, &self.line_pipeline);
        self.markers.paint(pass);
        self.outlines.paint(pass, &self.line_pipeline);
    }

    /// What the last `prepare` uploaded.
    pub fn stats(&self) -> PrepareStats {
        self.stats
    }
}
