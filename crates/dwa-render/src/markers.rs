//! Layer: round markers as signed-distance shapes (`shaders/markers.wgsl`): robot discs with
//! a heading line, the start pose, the goal with its tolerance disc, and dashed sensor-range
//! circles. Each has a minimum on-screen radius so it stays visible when zoomed out.

use glam::Vec2;

use crate::gpu_util::{self, GrowBuffer, TargetConfig};
use crate::palette::{self, Rgba8};
use crate::scene::Scene;

const KIND_ROBOT: f32 = 0.0;
const KIND_RING: f32 = 1.0;
const KIND_GOAL: f32 = 2.0;
const KIND_START: f32 = 3.0;

/// One marker as the GPU sees it (40 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct MarkerInstance {
    /// (x, y) in metres, radius in metres, heading in radians.
    shape: [f32; 4],
    fill: u32,
    stroke: u32,
    /// (kind, stroke width pt, minimum radius pt, dash period pt).
    params: [f32; 4],
}

/// How a marker looks, apart from where it is.
#[derive(Clone, Copy)]
struct Look {
    fill: Rgba8,
    stroke: Rgba8,
    stroke_pt: f32,
    /// The radius never drops below this on screen, points.
    min_radius_pt: f32,
    /// Dash period of rings, points (0: solid).
    dash_pt: f32,
}

fn marker(
    kind: f32,
    position_m: Vec2,
    radius_m: f32,
    heading_rad: f32,
    look: Look,
) -> MarkerInstance {
    MarkerInstance {
        shape: [position_m.x, position_m.y, radius_m, heading_rad],
        fill: palette::pack(look.fill),
        stroke: palette::pack(look.stroke),
        params: [kind, look.stroke_pt, look.min_radius_pt, look.dash_pt],
    }
}

/// The markers of a scene in draw order: sensor circles, goal, start, robots.
pub(crate) fn build_instances(scene: &Scene, out: &mut Vec<MarkerInstance>) {
    out.clear();
    let finite = |p: Vec2| p.is_finite();
    for robot in scene.robots.iter().filter(|r| finite(r.position_m)) {
        if let Some(range_m) = robot.sensor_range_m.filter(|r| r.is_finite() && *r > 0.0) {
            let color = palette::with_alpha(robot.color, palette::SENSOR[3]);
            let look = Look {
                fill: color,
                stroke: color,
                stroke_pt: 1.5,
                min_radius_pt: 0.0,
                dash_pt: 9.0,
            };
            out.push(marker(KIND_RING, robot.position_m, range_m, 0.0, look));
        }
    }
    if let Some(goal) = scene.goal.filter(|g| finite(g.position_m)) {
        let look = Look {
            fill: palette::GOAL_AREA,
            stroke: palette::GOAL,
            stroke_pt: 2.0,
            min_radius_pt: 7.0,
            dash_pt: 0.0,
        };
        let radius_m = goal.tolerance_m.max(0.0);
        out.push(marker(KIND_GOAL, goal.position_m, radius_m, 0.0, look));
    }
    if let Some(start) = scene.start.filter(|s| finite(s.position_m)) {
        let look = Look {
            fill: palette::with_alpha(palette::START, 60),
            stroke: palette::START,
            stroke_pt: 2.0,
            min_radius_pt: 6.0,
            dash_pt: 0.0,
        };
        out.push(marker(
            KIND_START,
            start.position_m,
            0.0,
            start.heading_rad,
            look,
        ));
    }
    for robot in scene.robots.iter().filter(|r| finite(r.position_m)) {
        let look = Look {
            fill: robot.color,
            stroke: palette::MARKER_OUTLINE,
            stroke_pt: 1.5,
            min_radius_pt: 5.0,
            dash_pt: 0.0,
        };
        let radius_m = robot.radius_m.max(0.0);
        out.push(marker(
            KIND_ROBOT,
            robot.position_m,
            radius_m,
            robot.heading_rad,
            look,
        ));
    }
}

/// GPU state of the marker layer.
pub(crate) struct MarkerLayer {
    pipeline: wgpu::RenderPipeline,
    buffer: GrowBuffer,
    scratch: Vec<MarkerInstance>,
    count: u32,
}

impl MarkerLayer {
    pub(crate) fn new(
        device: &wgpu::Device,
        view_layout: &wgpu::BindGroupLayout,
        target: TargetConfig,
    ) -> Self {
        let module = gpu_util::shader_module(device, "markers.wgsl");
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x4,
            1 => Unorm8x4,
            2 => Unorm8x4,
            3 => Float32x4,
        ];
        let instance_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<MarkerInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &attributes,
        };
        let pipeline = gpu_util::layer_pipeline(
            device,
            "marker layer",
            &module,
            &[Some(view_layout)],
            &[Some(instance_layout)],
            target,
        );
        Self {
            pipeline,
            buffer: GrowBuffer::new("markers", wgpu::BufferUsages::VERTEX),
            scratch: Vec::new(),
            count: 0,
        }
    }

    pub(crate) fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        build_instances(scene, &mut self.scratch);
        self.buffer
            .write(device, queue, bytemuck::cast_slice(&self.scratch));
        self.count = self.scratch.len() as u32;
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        let Some(buffer) = self.buffer.buffer() else {
            return;
        };
        if self.count == 0 {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.draw(0..6, 0..self.count);
    }
}
