//! Layer: the occupancy grid as an R8 texture (one texel per cell, read nearest), and the
//! canvas background around it.
//!
//! The texture is re-uploaded only when the grid's revision changes, and then only over the
//! rectangle of cells that differ from what was uploaded before (a CPU copy of the uploaded
//! cells is kept for the comparison), so painting one cell uploads one texel.

use glam::{UVec2, Vec2, Vec4};

use crate::gpu_util::{self, LayerGpu, TargetConfig};
use crate::palette;
use crate::scene::GridImage;

/// A rectangle of cells, `min` inclusive, `max` exclusive (row 0 at the bottom).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellBox {
    /// First column.
    pub min_ix: u32,
    /// First row.
    pub min_iy: u32,
    /// One past the last column.
    pub max_ix: u32,
    /// One past the last row.
    pub max_iy: u32,
}

impl CellBox {
    /// Number of cells inside.
    pub fn cell_count(&self) -> u64 {
        u64::from(self.max_ix - self.min_ix) * u64::from(self.max_iy - self.min_iy)
    }
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GridParams {
    origin_m: Vec2,
    resolution_m: f32,
    _pad: f32,
    size: UVec2,
    _pad2: [u32; 2],
    background: Vec4,
    free: Vec4,
    obstacle: Vec4,
    unseen: Vec4,
}

/// The cells texture and what was uploaded to it.
struct CellsTexture {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    width: u32,
    height: u32,
    uploaded: Vec<u8>,
    revision: u64,
}

/// GPU state of the grid layer.
pub(crate) struct GridLayer {
    gpu: LayerGpu,
    /// A 1×1 texture bound while there is no grid.
    empty_bind_group: wgpu::BindGroup,
    cells: Option<CellsTexture>,
    has_grid: bool,
    last_upload: Option<CellBox>,
}

impl GridLayer {
    pub(crate) fn new(
        device: &wgpu::Device,
        view_layout: &wgpu::BindGroupLayout,
        target: TargetConfig,
    ) -> Self {
        let gpu = LayerGpu::new(
            device,
            view_layout,
            target,
            "grid layer",
            "grid.wgsl",
            &[gpu_util::uniform_entry(0), gpu_util::texture_entry(1)],
            &make_params(None),
        );
        let empty = create_texture(device, 1, 1);
        let empty_bind_group = bind_group(device, &gpu.layout, &gpu.params, &empty);
        Self {
            gpu,
            empty_bind_group,
            cells: None,
            has_grid: false,
            last_upload: None,
        }
    }

    /// Uploads what changed since the last call.
    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        grid: Option<&GridImage>,
    ) {
        self.last_upload = None;
        let max_dim = device.limits().max_texture_dimension_2d;
        let grid = grid.filter(|g| g.is_consistent() && g.width <= max_dim && g.height <= max_dim);
        self.has_grid = grid.is_some();
        self.gpu.write_params(queue, &make_params(grid));
        let Some(grid) = grid else {
            return;
        };

        let reuse = self
            .cells
            .as_ref()
            .is_some_and(|c| c.width == grid.width && c.height == grid.height);
        if !reuse {
            let texture = create_texture(device, grid.width, grid.height);
            let bind_group = bind_group(device, &self.gpu.layout, &self.gpu.params, &texture);
            let full = CellBox {
                min_ix: 0,
                min_iy: 0,
                max_ix: grid.width,
                max_iy: grid.height,
            };
            write_cells(queue, &texture, grid, full);
            self.cells = Some(CellsTexture {
                texture,
                bind_group,
                width: grid.width,
                height: grid.height,
                uploaded: grid.cells.clone(),
                revision: grid.revision,
            });
            self.last_upload = Some(full);
            return;
        }
        let Some(cells) = self.cells.as_mut() else {
            return;
        };
        if cells.revision == grid.revision {
            return;
        }
        cells.revision = grid.revision;
        if let Some(changed) = changed_box(&cells.uploaded, &grid.cells, grid.width) {
            write_cells(queue, &cells.texture, grid, changed);
            copy_box(&mut cells.uploaded, &grid.cells, grid.width, changed);
            self.last_upload = Some(changed);
        }
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        let bind_group = match (&self.cells, self.has_grid) {
            (Some(cells), true) => &cells.bind_group,
            _ => &self.empty_bind_group,
        };
        pass.set_pipeline(&self.gpu.pipeline);
        pass.set_bind_group(1, bind_group, &[]);
        pass.draw(0..3, 0..1);
    }

    /// The cells uploaded by the last `prepare` (`None`: nothing was uploaded).
    pub(crate) fn last_upload(&self) -> Option<CellBox> {
        self.last_upload
    }
}

fn make_params(grid: Option<&GridImage>) -> GridParams {
    let (origin_m, resolution_m, size) = match grid {
        Some(g) => (g.origin_m, g.resolution_m, UVec2::new(g.width, g.height)),
        None => (Vec2::ZERO, 1.0, UVec2::ZERO),
    };
    GridParams {
        origin_m,
        resolution_m,
        _pad: 0.0,
        size,
        _pad2: [0; 2],
        background: gpu_util::color_vec4(palette::BACKGROUND),
        free: gpu_util::color_vec4(palette::FREE),
        obstacle: gpu_util::color_vec4(palette::OBSTACLE),
        unseen: gpu_util::color_vec4(palette::UNSEEN_OBSTACLE),
    }
}

fn create_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("grid cells"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::R8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    params: &wgpu::Buffer,
    texture: &wgpu::Texture,
) -> wgpu::BindGroup {
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("grid layer"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: params.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&view),
            },
        ],
    })
}

/// Writes the cells of `rect` from the grid to the texture (texture row = cell row `iy`).
fn write_cells(queue: &wgpu::Queue, texture: &wgpu::Texture, grid: &GridImage, rect: CellBox) {
    // The source rows are the full grid rows; the layout offset skips to the box's corner.
    let offset = u64::from(rect.min_iy) * u64::from(grid.width) + u64::from(rect.min_ix);
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: rect.min_ix,
                y: rect.min_iy,
                z: 0,
            },
            aspect: wgpu::TextureAspect::All,
        },
        &grid.cells,
        wgpu::TexelCopyBufferLayout {
            offset,
            bytes_per_row: Some(grid.width),
            rows_per_image: Some(rect.max_iy - rect.min_iy),
        },
        wgpu::Extent3d {
            width: rect.max_ix - rect.min_ix,
            height: rect.max_iy - rect.min_iy,
            depth_or_array_layers: 1,
        },
    );
}

/// The smallest box holding every cell where `old` and `new` differ (`None`: identical).
pub(crate) fn changed_box(old: &[u8], new: &[u8], width: u32) -> Option<CellBox> {
    let w = width as usize;
    let mut found: Option<CellBox> = None;
    for (iy, (a, b)) in old.chunks_exact(w).zip(new.chunks_exact(w)).enumerate() {
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(x, y)| x != y).unwrap_or(0);
        let last = w
            - 1
            - a.iter()
                .rev()
                .zip(b.iter().rev())
                .position(|(x, y)| x != y)
                .unwrap_or(0);
        let iy = iy as u32;
        let row = CellBox {
            min_ix: first as u32,
            min_iy: iy,
            max_ix: last as u32 + 1,
            max_iy: iy + 1,
        };
        found = Some(match found {
            None => row,
            Some(f) => CellBox {
                min_ix: f.min_ix.min(row.min_ix),
                min_iy: f.min_iy,
                max_ix: f.max_ix.max(row.max_ix),
                max_iy: row.max_iy,
            },
        });
    }
    found
}

fn copy_box(dst: &mut [u8], src: &[u8], width: u32, rect: CellBox) {
    let w = width as usize;
    for iy in rect.min_iy as usize..rect.max_iy as usize {
        let range = iy * w + rect.min_ix as usize..iy * w + rect.max_ix as usize;
        dst[range.clone()].copy_from_slice(&src[range]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_keep_the_shader_layout() {
        // `GridParams` in shaders/grid.wgsl: two 16-byte rows, then four colours.
        assert_eq!(std::mem::size_of::<GridParams>(), 96);
        assert_eq!(std::mem::offset_of!(GridParams, background), 32);
    }

    #[test]
    fn changed_box_finds_the_edited_cells() {
        let old = vec![0u8; 5 * 4];
        assert_eq!(changed_box(&old, &old, 5), None);
        let mut new = old.clone();
        new[2 * 5 + 3] = 255;
        assert_eq!(
            changed_box(&old, &new, 5),
            Some(CellBox {
                min_ix: 3,
                min_iy: 2,
                max_ix: 4,
                max_iy: 3
            })
        );
        new[5] = 255;
        assert_eq!(
            changed_box(&old, &new, 5),
            Some(CellBox {
                min_ix: 0,
                min_iy: 1,
                max_ix: 4,
                max_iy: 3
            })
        );
    }

    #[test]
    fn copy_box_copies_only_the_box() {
        let src = vec![7u8; 12];
        let mut dst = vec![0u8; 12];
        copy_box(
            &mut dst,
            &src,
            4,
            CellBox {
                min_ix: 1,
                min_iy: 1,
                max_ix: 3,
                max_iy: 2,
            },
        );
        assert_eq!(dst, vec![0, 0, 0, 0, 0, 7, 7, 0, 0, 0, 0, 0]);
    }
}
