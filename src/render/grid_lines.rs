//! Layer: thin lines along the cell edges and the outline of the map, computed per fragment
//! from the grid geometry (no vertex data). Cell lines fade out when cells get smaller than a
//! few pixels, so a zoomed-out map does not turn grey.

use super::gpu_util::{self, TargetConfig};
use super::palette;
use super::scene::GridImage;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LinesParams {
    origin_m: [f32; 2],
    resolution_m: f32,
    cell_lines: u32,
    size: [u32; 2],
    _pad: [u32; 2],
    line_color: [f32; 4],
    border_color: [f32; 4],
}

/// GPU state of the grid-lines layer.
pub(crate) struct GridLinesLayer {
    pipeline: wgpu::RenderPipeline,
    params: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    visible: bool,
}

impl GridLinesLayer {
    pub(crate) fn new(
        device: &wgpu::Device,
        view_layout: &wgpu::BindGroupLayout,
        target: TargetConfig,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("grid lines layer"),
            entries: &[gpu_util::uniform_entry(0)],
        });
        let module = gpu_util::shader_module(device, "grid_lines.wgsl");
        let pipeline = gpu_util::layer_pipeline(
            device,
            "grid lines layer",
            &module,
            &[Some(view_layout), Some(&layout)],
            &[],
            target,
        );
        let params =
            gpu_util::uniform_buffer(device, "grid lines params", &make_params(None, false));
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("grid lines layer"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: params.as_entire_binding(),
            }],
        });
        Self {
            pipeline,
            params,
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
        queue.write_buffer(
            &self.params,
            0,
            bytemuck::bytes_of(&make_params(grid, cell_lines)),
        );
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        if !self.visible {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(1, &self.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}

fn make_params(grid: Option<&GridImage>, cell_lines: bool) -> LinesParams {
    let (origin_m, resolution_m, size) = match grid {
        Some(g) => (g.origin_m, g.resolution_m, [g.width, g.height]),
        None => ([0.0, 0.0], 1.0, [0, 0]),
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
