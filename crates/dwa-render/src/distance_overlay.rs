//! Layer: the distance-field overlay, an R32Float texture of per-cell distances shaded warm
//! near obstacles and fading out with distance, with contour lines. Uploaded whole when its
//! revision changes (the field changes only when the map is edited).

use glam::{UVec2, Vec2, Vec4};

use crate::gpu_util::{self, LayerGpu, TargetConfig};
use crate::scene::DistanceImage;

/// Colour near obstacles (sRGB, straight alpha).
const NEAR: [u8; 4] = [230, 85, 40, 125];
/// Colour at `max_m` (its alpha fades to zero there anyway).
const FAR: [u8; 4] = [70, 130, 220, 60];
/// Contour lines.
const CONTOUR: [u8; 4] = [90, 40, 20, 110];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct DistanceParams {
    origin_m: Vec2,
    resolution_m: f32,
    max_m: f32,
    size: UVec2,
    contour_step_m: f32,
    _pad: f32,
    near: Vec4,
    far: Vec4,
    contour: Vec4,
}

struct ValuesTexture {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    width: u32,
    height: u32,
    revision: u64,
}

/// GPU state of the distance overlay layer.
pub(crate) struct DistanceLayer {
    gpu: LayerGpu,
    values: Option<ValuesTexture>,
    visible: bool,
}

impl DistanceLayer {
    pub(crate) fn new(
        device: &wgpu::Device,
        view_layout: &wgpu::BindGroupLayout,
        target: TargetConfig,
    ) -> Self {
        let gpu = LayerGpu::new(
            device,
            view_layout,
            target,
            "distance overlay layer",
            "distance_overlay.wgsl",
            &[gpu_util::uniform_entry(0), gpu_util::texture_entry(1)],
            &make_params(None),
        );
        Self {
            gpu,
            values: None,
            visible: false,
        }
    }

    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        overlay: Option<&DistanceImage>,
    ) {
        let max_dim = device.limits().max_texture_dimension_2d;
        let overlay =
            overlay.filter(|o| o.is_consistent() && o.width <= max_dim && o.height <= max_dim);
        self.visible = overlay.is_some();
        self.gpu.write_params(queue, &make_params(overlay));
        let Some(overlay) = overlay else {
            return;
        };
        let reuse = self
            .values
            .as_ref()
            .is_some_and(|v| v.width == overlay.width && v.height == overlay.height);
        if !reuse {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("distance values"),
                size: wgpu::Extent3d {
                    width: overlay.width,
                    height: overlay.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::R32Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("distance overlay layer"),
                layout: &self.gpu.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.gpu.params.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&view),
                    },
                ],
            });
            self.values = Some(ValuesTexture {
                texture,
                bind_group,
                width: overlay.width,
                height: overlay.height,
                // Forces the upload below.
                revision: overlay.revision.wrapping_add(1),
            });
        }
        let Some(values) = self.values.as_mut() else {
            return;
        };
        if values.revision != overlay.revision {
            values.revision = overlay.revision;
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &values.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&overlay.values_m),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(overlay.width * 4),
                    rows_per_image: Some(overlay.height),
                },
                wgpu::Extent3d {
                    width: overlay.width,
                    height: overlay.height,
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        let (true, Some(values)) = (self.visible, &self.values) else {
            return;
        };
        pass.set_pipeline(&self.gpu.pipeline);
        pass.set_bind_group(1, &values.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}

fn make_params(overlay: Option<&DistanceImage>) -> DistanceParams {
    let (origin_m, resolution_m, size, max_m, contour_step_m) = match overlay {
        Some(o) => (
            o.origin_m,
            o.resolution_m,
            UVec2::new(o.width, o.height),
            o.max_m,
            o.contour_step_m,
        ),
        None => (Vec2::ZERO, 1.0, UVec2::ZERO, 1.0, 0.0),
    };
    DistanceParams {
        origin_m,
        resolution_m,
        max_m: if max_m.is_finite() && max_m > 0.0 {
            max_m
        } else {
            1.0
        },
        size,
        contour_step_m: if contour_step_m.is_finite() {
            contour_step_m
        } else {
            0.0
        },
        _pad: 0.0,
        near: gpu_util::color_vec4(NEAR),
        far: gpu_util::color_vec4(FAR),
        contour: gpu_util::color_vec4(CONTOUR),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_keep_the_shader_layout() {
        // `DistanceParams` in shaders/distance_overlay.wgsl: two 16-byte rows, then colours.
        assert_eq!(std::mem::size_of::<DistanceParams>(), 80);
        assert_eq!(std::mem::offset_of!(DistanceParams, near), 32);
    }
}
