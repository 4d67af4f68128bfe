//! Layer: the executed trail of each robot (two in compare mode), solid lines in the robot's
//! colour, drawn over the candidates.

use super::lines::{push_polyline, LineBatch, LineInstance, LinePipeline, Stroke};
use super::scene::{LineStyle, Trail};

/// GPU state of the trail layer.
pub(crate) struct TrailLayer {
    batch: LineBatch,
    scratch: Vec<LineInstance>,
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
        for trail in trails {
            let stroke = Stroke {
                color: trail.color,
                width_pt: style.trail_width_pt,
                dash_pt: 0.0,
            };
            push_polyline(&mut self.scratch, &trail.points_m, stroke);
        }
        self.batch.upload(device, queue, &self.scratch);
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &LinePipeline) {
        self.batch.paint(pass, pipeline);
    }
}
