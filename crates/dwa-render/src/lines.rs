//! The line primitive shared by the trajectory, trail and outline layers: polylines as a
//! stream of points, one instance per segment, expanded on the GPU into an anti-aliased quad
//! with round caps (`shaders/lines.wgsl`).
//!
//! Segment i joins point i and point i + 1: the same buffer is bound twice, the second time
//! one point further on, so each point is stored once (20 bytes) instead of twice per
//! 32-byte segment. A point whose segment must not be drawn (the last point of a polyline,
//! or a break at a non-finite point) carries [`NO_SEGMENT`] as its width. 3 700 candidates
//! of 31 points upload about 2.3 MB into a buffer that only grows.

use glam::Vec2;

use crate::gpu_util::{self, GrowBuffer, TargetConfig};
use crate::palette::{self, Rgba8};

/// Width (in [`WIDTH_UNITS_PER_PT`]) of a point that starts no segment.
pub(crate) const NO_SEGMENT: u16 = u16::MAX;
/// Widths and dash periods are stored in 1/256 of a point: every width the app uses
/// (1, 1.25, 2, 2.5, 3.5, 6.5 pt) and the 7 pt dash are exact.
pub(crate) const WIDTH_UNITS_PER_PT: f32 = 256.0;

/// One polyline point as the GPU sees it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct LinePoint {
    /// World metres.
    pub(crate) pos_m: Vec2,
    /// sRGB, straight alpha, packed R, G, B, A (of the segment starting here).
    pub(crate) color: u32,
    /// Distance along the polyline at this point, metres (for dashes).
    pub(crate) along_m: f32,
    /// Width and dash period (0: solid) of the segment starting here, in 1/256 pt; a width
    /// of [`NO_SEGMENT`] draws no segment from this point.
    pub(crate) width_dash: [u16; 2],
}

/// How one polyline is drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stroke {
    pub(crate) color: Rgba8,
    pub(crate) width_pt: f32,
    pub(crate) dash_pt: f32,
}

fn units(pt: f32) -> u16 {
    // NaN and negatives become 0; NO_SEGMENT stays reserved.
    (pt * WIDTH_UNITS_PER_PT)
        .round()
        .clamp(0.0, f32::from(NO_SEGMENT - 1)) as u16
}

/// Calls `emit` with the points of `points_m` as the GPU draws them, one per input point
/// (non-finite points break the polyline: no segment touches them). Returns the number of
/// segments that will be drawn.
fn polyline_points(points_m: &[Vec2], stroke: Stroke, mut emit: impl FnMut(LinePoint)) -> u32 {
    let color = palette::pack(stroke.color);
    let width_dash = [units(stroke.width_pt), units(stroke.dash_pt)];
    let finite = |p: &Vec2| p.is_finite();
    let mut along_m = 0.0f32;
    let mut segments = 0;
    for (i, p) in points_m.iter().enumerate() {
        let this_ok = finite(p);
        let next = points_m.get(i + 1).filter(|q| this_ok && finite(q));
        if next.is_some() {
            segments += 1;
        }
        emit(LinePoint {
            pos_m: if this_ok { *p } else { Vec2::ZERO },
            color,
            along_m,
            width_dash: [
                if next.is_some() {
                    width_dash[0]
                } else {
                    NO_SEGMENT
                },
                width_dash[1],
            ],
        });
        if let Some(q) = next {
            along_m += (*q - *p).length();
        }
    }
    segments
}

/// Appends the points of `points_m` to `out`; returns the segments they draw.
pub(crate) fn push_polyline(out: &mut Vec<LinePoint>, points_m: &[Vec2], stroke: Stroke) -> u32 {
    let finite = |p: &Vec2| p.is_finite();
    let (Some(&last), true) = (points_m.last(), points_m.iter().all(finite)) else {
        out.reserve(points_m.len());
        return polyline_points(points_m, stroke, |p| out.push(p));
    };
    // The common case (every point finite, 115 000 points per dense cycle): one tight loop
    // with no per-point branches, into exactly reserved space.
    let color = palette::pack(stroke.color);
    let width_dash = [units(stroke.width_pt), units(stroke.dash_pt)];
    let mut along_m = 0.0f32;
    out.extend(points_m.windows(2).map(|pair| {
        let (p, q) = (pair[0], pair[1]);
        let point = LinePoint {
            pos_m: p,
            color,
            along_m,
            width_dash,
        };
        along_m += (q - p).length();
        point
    }));
    out.push(LinePoint {
        pos_m: last,
        color,
        along_m,
        width_dash: [NO_SEGMENT, width_dash[1]],
    });
    points_m.len() as u32 - 1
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
        // The first end of a segment with its style, then the second end: the same points
        // seen one point further on.
        let first = wgpu::vertex_attr_array![
            0 => Float32x2,
            1 => Unorm8x4,
            2 => Float32,
            3 => Uint16x2,
        ];
        let second = wgpu::vertex_attr_array![4 => Float32x2];
        let stride = std::mem::size_of::<LinePoint>() as u64;
        let layouts = [
            Some(wgpu::VertexBufferLayout {
                array_stride: stride,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &first,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: stride,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &second,
            }),
        ];
        let pipeline = gpu_util::layer_pipeline(
            device,
            "line layer",
            &module,
            &[Some(view_layout)],
            &layouts,
            target,
        );
        Self { pipeline }
    }
}

/// A batch of polylines with its own grow-only point buffer.
pub(crate) struct LineBatch {
    buffer: GrowBuffer,
    /// Points in the buffer.
    points: u32,
    /// Segments they draw.
    segments: u32,
}

/// Bytes of one point.
const POINT_BYTES: u64 = std::mem::size_of::<LinePoint>() as u64;

impl LineBatch {
    pub(crate) fn new(label: &'static str) -> Self {
        Self {
            buffer: GrowBuffer::new(label, wgpu::BufferUsages::VERTEX),
            points: 0,
            segments: 0,
        }
    }

    /// Uploads `points` (drawing `segments` segments).
    pub(crate) fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        points: &[LinePoint],
        segments: u32,
    ) {
        self.buffer
            .write(device, queue, bytemuck::cast_slice(points));
        self.points = points.len() as u32;
        self.segments = segments;
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &LinePipeline) {
        let Some(buffer) = self.buffer.buffer() else {
            return;
        };
        if self.points < 2 || self.segments == 0 {
            return;
        }
        pass.set_pipeline(&pipeline.pipeline);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.set_vertex_buffer(1, buffer.slice(POINT_BYTES..));
        pass.draw(0..6, 0..self.points - 1);
    }

    /// Segments drawn.
    pub(crate) fn count(&self) -> u32 {
        self.segments
    }

    pub(crate) fn capacity_bytes(&self) -> u64 {
        self.buffer.capacity()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(xy: &[[f32; 2]]) -> Vec<Vec2> {
        xy.iter().copied().map(Vec2::from).collect()
    }

    #[test]
    fn polyline_points_carry_distance_along_and_mark_where_no_segment_starts() {
        let mut out = Vec::new();
        let stroke = Stroke {
            color: [1, 2, 3, 4],
            width_pt: 2.0,
            dash_pt: 7.0,
        };
        let segments = push_polyline(
            &mut out,
            &points(&[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]]),
            stroke,
        );
        assert_eq!(segments, 2);
        assert_eq!(out.len(), 3);
        assert_eq!(out[1].pos_m, Vec2::new(3.0, 4.0));
        assert_eq!(out[1].along_m, 5.0);
        assert_eq!(out[2].along_m, 6.0);
        assert_eq!(out[0].width_dash, [512, 1792]);
        assert_eq!(
            out[2].width_dash[0], NO_SEGMENT,
            "the last point starts nothing"
        );
        assert_eq!(std::mem::size_of::<LinePoint>(), 20);
        assert_eq!(push_polyline(&mut out, &[Vec2::ZERO], stroke), 0);
        assert_eq!(out[3].width_dash[0], NO_SEGMENT);
        // A NaN point: neither the segment into it nor the one out of it is drawn.
        out.clear();
        let pts = points(&[
            [0.0, 0.0],
            [1.0, 0.0],
            [f32::NAN, 1.0],
            [2.0, 0.0],
            [3.0, 0.0],
        ]);
        assert_eq!(push_polyline(&mut out, &pts, stroke), 2);
        let widths: Vec<u16> = out.iter().map(|p| p.width_dash[0]).collect();
        assert_eq!(widths, vec![512, NO_SEGMENT, NO_SEGMENT, 512, NO_SEGMENT]);
        assert!(out.iter().all(|p| p.pos_m.is_finite()));
        assert_eq!(out[4].along_m, 2.0, "the gap adds no length");
    }
}
