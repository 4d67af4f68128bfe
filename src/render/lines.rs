//! The line primitive shared by the trajectory and trail layers: one instance per polyline
//! segment, expanded on the GPU into an anti-aliased quad with round caps (`shaders/lines.wgsl`).
//!
//! Instances are 32 bytes; 3 700 candidates × 30 segments upload about 3.5 MB per frame into a
//! buffer that only grows.

use super::gpu_util::{self, GrowBuffer, TargetConfig};
use super::palette::{self, Rgba8};

/// One segment as the GPU sees it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct LineInstance {
    /// (x0, y0, x1, y1), world metres.
    ends_m: [f32; 4],
    /// sRGB, straight alpha, packed R, G, B, A.
    color: u32,
    /// Width in points.
    width_pt: f32,
    /// Distance along the polyline at the first end, metres (for dashes).
    along_m: f32,
    /// Dash period in points, 0 for a solid line.
    dash_pt: f32,
}

/// How one polyline is drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stroke {
    pub(crate) color: Rgba8,
    pub(crate) width_pt: f32,
    pub(crate) dash_pt: f32,
}

/// Appends the segments of `points_m` to `out`. Non-finite points break the polyline.
pub(crate) fn push_polyline(out: &mut Vec<LineInstance>, points_m: &[[f32; 2]], stroke: Stroke) {
    let color = palette::pack(stroke.color);
    let mut along_m = 0.0f32;
    for pair in points_m.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if !(a[0].is_finite() && a[1].is_finite() && b[0].is_finite() && b[1].is_finite()) {
            continue;
        }
        out.push(LineInstance {
            ends_m: [a[0], a[1], b[0], b[1]],
            color,
            width_pt: stroke.width_pt,
            along_m,
            dash_pt: stroke.dash_pt,
        });
        along_m += ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    }
}

/// The pipeline, built once and shared by both line layers.
pub(crate) struct LinePipeline {
    pipeline: wgpu::RenderPipeline,
}

impl LinePipeline {
    pub(crate) fn new(
        device: &wgpu::Device,
        view_layout: &wgpu::BindGroupLayout,
        target: TargetConfig,
    ) -> Self {
        let module = gpu_util::shader_module(device, "lines.wgsl");
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x4,
            1 => Unorm8x4,
            2 => Float32x3,
        ];
        let instance_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<LineInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &attributes,
        };
        let pipeline = gpu_util::layer_pipeline(
            device,
            "line layer",
            &module,
            &[Some(view_layout)],
            &[Some(instance_layout)],
            target,
        );
        Self { pipeline }
    }
}

/// A batch of segments with its own grow-only instance buffer.
pub(crate) struct LineBatch {
    buffer: GrowBuffer,
    count: u32,
}

impl LineBatch {
    pub(crate) fn new(label: &'static str) -> Self {
        Self {
            buffer: GrowBuffer::new(label, wgpu::BufferUsages::VERTEX),
            count: 0,
        }
    }

    pub(crate) fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lines: &[LineInstance],
    ) {
        self.buffer
            .write(device, queue, bytemuck::cast_slice(lines));
        self.count = lines.len() as u32;
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &LinePipeline) {
        let Some(buffer) = self.buffer.buffer() else {
            return;
        };
        if self.count == 0 {
            return;
        }
        pass.set_pipeline(&pipeline.pipeline);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.draw(0..6, 0..self.count);
    }

    pub(crate) fn count(&self) -> u32 {
        self.count
    }

    pub(crate) fn capacity_bytes(&self) -> u64 {
        self.buffer.capacity()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polyline_segments_carry_distance_along() {
        let mut out = Vec::new();
        let stroke = Stroke {
            color: [1, 2, 3, 4],
            width_pt: 2.0,
            dash_pt: 0.0,
        };
        push_polyline(&mut out, &[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]], stroke);
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].ends_m, [0.0, 0.0, 3.0, 4.0]);
        assert_eq!(out[1].along_m, 5.0);
        assert_eq!(std::mem::size_of::<LineInstance>(), 32);
        push_polyline(&mut out, &[[0.0, 0.0]], stroke);
        push_polyline(&mut out, &[[0.0, f32::NAN], [1.0, 1.0]], stroke);
        assert_eq!(out.len(), 2, "single points and NaN segments draw nothing");
    }
}
