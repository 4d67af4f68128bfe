//! Layer: thin lines along the cell edges and the outline of the map, computed per fragment
//! from the grid geometry (no vertex data). Cell lines fade out when cells get smaller than a
//! few pixels, so a zoomed-out map does not turn grey.

use glam::{UVec2, Vec2, Vec4};

use crate::gpu_util::{self, LayerGpu, TargetConfig};
use crate::palette;
use crate::scene::GridImage;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LinesParams {
    origin_m: Vec2,
    resolution_m: f32,
    cell_lines: u32,
    size: UVec2,
    _pad: [u32; 2],
    line_color: Vec4,
    border_color: Vec4,
}

/// GPU state of the grid-lines layer.
pub(crate) struct GridLinesLayer {
    gpu: LayerGpu,
    bind_group: wgpu::BindGroup,
    visible: bool,
}

impl GridLinesLayer {
    pub(crate) fn new(
        device: &wgpu::Device,
        view_layout: &wgpu::BindGroupLayout,
        target: TargetConfig,
    ) -> Self {
        let gpu = LayerGpu::new(
            device,
            view_layout,
            target,
            "grid lines layer",
            "grid_lines.wgsl",
            &[gpu_util::uniform_entry(0)],
            &make_params(None, false),
        );
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("grid lines layer"),
            layout: &gpu.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: gpu.params.as_entire_binding(),
            }],
        });
        Self {
            gpu,
            bind_group,
            visible: false,
        }
    }

    pub(crate) fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        grid: Option<&GridImage>,
        cell_lines: bool,
    ) {
        let grid = grid.filter(|g| g.is_consistent());
        self.visible = grid.is_some();
        self.gpu.write_params(queue, &make_params(grid, cell_lines));
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        if !self.visible {
            return;
        }
        pass.set_pipeline(&self.gpu.pipeline);
        pass.set_bind_group(1, &self.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}

fn make_params(grid: Option<&GridImage>, cell_lines: bool) -> LinesParams {
    let (origin_m, resolution_m, size) = match grid {
        Some(g) => (g.origin_m, g.resolution_m, UVec2::new(g.width, g.height)),
        None => (Vec2::ZERO, 1.0, UVec2::ZERO),
    };
    LinesParams {
        origin_m,
        resolution_m,
        cell_lines: u32::from(cell_lines),
        size,
        _pad: [0; 2],
        line_color: gpu_util::color_vec4(palette::GRID_LINE),
        border_color: gpu_util::color_vec4(palette::MAP_BORDER),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_keep_the_shader_layout() {
        // `LinesParams` in shaders/grid_lines.wgsl: two 16-byte rows, then two colours.
        assert_eq!(std::mem::size_of::<LinesParams>(), 64);
        assert_eq!(std::mem::offset_of!(LinesParams, line_color), 32);
    }
}
