//! Layer: the executed trail of each robot (two in compare mode), solid lines in the robot's
//! colour, drawn over the candidates.

use glam::Vec2;

use crate::lines::{push_polyline, LineBatch, LinePipeline, LinePoint, Stroke};
use crate::scene::{LineStyle, Outline, Trail};

/// GPU state of the trail layer.
pub(crate) struct TrailLayer {
    batch: LineBatch,
    scratch: Vec<LinePoint>,
}

impl TrailLayer {
    pub(crate) fn new() -> Self {
        Self {
            batch: LineBatch::new("trail segments"),
            scratch: Vec::new(),
        }
    }

    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        trails: &[Trail],
        style: &LineStyle,
    ) {
        self.scratch.clear();
        let mut segments = 0;
        for trail in trails {
            let stroke = Stroke {
                color: trail.color,
                width_pt: style.trail_width_pt,
                dash_pt: 0.0,
            };
            segments += push_polyline(&mut self.scratch, &trail.points_m, stroke);
        }
        self.batch.upload(device, queue, &self.scratch, segments);
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &LinePipeline) {
        self.batch.paint(pass, pipeline);
    }
}

/// GPU state of the outline layer: closed polylines (non-disc footprints) over the markers,
/// through the same line pipeline as the trails.
pub(crate) struct OutlineLayer {
    batch: LineBatch,
    scratch: Vec<LinePoint>,
    closed: Vec<Vec2>,
}

impl OutlineLayer {
    pub(crate) fn new() -> Self {
        Self {
            batch: LineBatch::new("outline segments"),
            scratch: Vec::new(),
            closed: Vec::new(),
        }
    }

    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        outlines: &[Outline],
    ) {
        self.scratch.clear();
        let mut segments = 0;
        for outline in outlines {
            let Some(&first) = outline.points_m.first() else {
                continue;
            };
            self.closed.clear();
            self.closed.extend_from_slice(&outline.points_m);
            self.closed.push(first);
            let stroke = Stroke {
                color: outline.color,
                width_pt: outline.width_pt,
                dash_pt: 0.0,
            };
            segments += push_polyline(&mut self.scratch, &self.closed, stroke);
        }
        self.batch.upload(device, queue, &self.scratch, segments);
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &LinePipeline) {
        self.batch.paint(pass, pipeline);
    }
}
