//! Small shared pieces of the layers: the view uniform, grow-only buffers, shader loading and
//! the pipeline settings every layer uses.

use glam::{Mat4, Vec2, Vec4};
use wgpu::util::DeviceExt;

use crate::camera::Camera;
use crate::palette::Rgba8;

/// The WGSL prelude every layer shader is appended to (see `shaders/common.wgsl`).
pub const COMMON_WGSL: &str = include_str!("../../../shaders/common.wgsl");

/// Every layer shader as `(file name, source without the prelude)`. The renderer and the
/// shader-validation test both use this list.
pub const LAYER_SHADERS: &[(&str, &str)] = &[
    ("grid.wgsl", include_str!("../../../shaders/grid.wgsl")),
    (
        "grid_lines.wgsl",
        include_str!("../../../shaders/grid_lines.wgsl"),
    ),
    (
        "distance_overlay.wgsl",
        include_str!("../../../shaders/distance_overlay.wgsl"),
    ),
    ("lines.wgsl", include_str!("../../../shaders/lines.wgsl")),
    (
        "markers.wgsl",
        include_str!("../../../shaders/markers.wgsl"),
    ),
];

/// The full WGSL of a layer shader: the prelude followed by the layer's own source.
pub fn shader_source(layer_source: &str) -> String {
    let mut s = String::with_capacity(COMMON_WGSL.len() + layer_source.len() + 1);
    s.push_str(COMMON_WGSL);
    s.push('\n');
    s.push_str(layer_source);
    s
}

/// Compiles the layer shader called `name` (one of [`LAYER_SHADERS`]).
pub(crate) fn shader_module(device: &wgpu::Device, name: &str) -> wgpu::ShaderModule {
    let source = LAYER_SHADERS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
        // Internal invariant: layers only name shaders from the list above.
        .unwrap_or_else(|| panic!("unknown layer shader {name}"));
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(name),
        source: wgpu::ShaderSource::Wgsl(shader_source(source).into()),
    })
}

/// The size of the area drawn into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    /// Width and height in screen points — the unit the [`Camera`] uses.
    pub size_pt: Vec2,
    /// Physical pixels per point (egui's `pixels_per_point`; 1 for offscreen images).
    pub pixels_per_point: f32,
}

impl Viewport {
    /// A viewport of `width_px` × `height_px` physical pixels at one pixel per point.
    pub fn from_pixels(width_px: u32, height_px: u32) -> Self {
        Self {
            size_pt: Vec2::new(width_px as f32, height_px as f32),
            pixels_per_point: 1.0,
        }
    }

    /// The size in physical pixels.
    pub fn size_px(&self) -> Vec2 {
        self.size_pt * self.pixels_per_point
    }
}

/// The uniform shared by every layer (`View` in `shaders/common.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct ViewUniform {
    clip_from_world: Mat4,
    world_from_clip: Mat4,
    viewport_px: Vec2,
    px_per_m: f32,
    px_per_point: f32,
    srgb_target: u32,
    _pad: [u32; 3],
}

impl ViewUniform {
    pub(crate) fn new(camera: &Camera, viewport: Viewport, srgb_target: bool) -> Self {
        let ppp = if viewport.pixels_per_point.is_finite() && viewport.pixels_per_point > 0.0 {
            viewport.pixels_per_point
        } else {
            1.0
        };
        Self {
            clip_from_world: camera.clip_from_world(viewport.size_pt),
            world_from_clip: camera.world_from_clip(viewport.size_pt),
            viewport_px: (viewport.size_pt * ppp).max(Vec2::ONE),
            px_per_m: (camera.pixels_per_m * f64::from(ppp)) as f32,
            px_per_point: ppp,
            srgb_target: u32::from(srgb_target),
            _pad: [0; 3],
        }
    }
}

/// A colour as the `vec4<f32>` the shaders expect (sRGB values, straight alpha).
pub(crate) fn color_vec4(c: Rgba8) -> Vec4 {
    Vec4::from_array(c.map(|v| f32::from(v) / 255.0))
}

/// A uniform buffer with its contents.
pub(crate) fn uniform_buffer<T: bytemuck::Pod>(
    device: &wgpu::Device,
    label: &str,
    value: &T,
) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::bytes_of(value),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    })
}

/// A bind-group-layout entry for a uniform buffer seen by both stages.
pub(crate) fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A bind-group-layout entry for an unfiltered float texture read with `textureLoad`.
pub(crate) fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// What every layer pipeline must agree on with the render pass it draws into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetConfig {
    /// Colour format of the pass.
    pub format: wgpu::TextureFormat,
    /// MSAA sample count of the pass (1: none).
    pub sample_count: u32,
    /// Depth format of the pass, if it has a depth attachment (the layers neither test nor
    /// write depth).
    pub depth_format: Option<wgpu::TextureFormat>,
}

impl TargetConfig {
    /// A plain colour target: no MSAA, no depth.
    pub fn color_only(format: wgpu::TextureFormat) -> Self {
        Self {
            format,
            sample_count: 1,
            depth_format: None,
        }
    }
}

/// Builds a layer pipeline: alpha-blended (premultiplied), no culling, triangle list.
pub(crate) fn layer_pipeline(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    vertex_buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    target: TargetConfig,
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: layouts,
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: vertex_buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..wgpu::PrimitiveState::default()
        },
        depth_stencil: target.depth_format.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: target.sample_count.max(1),
            ..wgpu::MultisampleState::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: target.format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// What a full-screen layer (grid, grid lines, distance overlay) builds once: its pipeline,
/// the layout of its own bind group (group 1; group 0 is the view) and its parameter uniform.
pub(crate) struct LayerGpu {
    /// The layer's pipeline.
    pub(crate) pipeline: wgpu::RenderPipeline,
    /// The layout of the layer's bind group.
    pub(crate) layout: wgpu::BindGroupLayout,
    /// The layer's parameter uniform (binding 0 of its bind group).
    pub(crate) params: wgpu::Buffer,
}

impl LayerGpu {
    /// Builds the layer called `label` from the shader `shader` (one of [`LAYER_SHADERS`]),
    /// with a bind group of `entries` (binding 0 must be the parameter uniform) and the
    /// parameters `initial_params`. The layer draws without vertex buffers.
    pub(crate) fn new<P: bytemuck::Pod>(
        device: &wgpu::Device,
        view_layout: &wgpu::BindGroupLayout,
        target: TargetConfig,
        label: &str,
        shader: &str,
        entries: &[wgpu::BindGroupLayoutEntry],
        initial_params: &P,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries,
        });
        let module = shader_module(device, shader);
        let pipeline = layer_pipeline(
            device,
            label,
            &module,
            &[Some(view_layout), Some(&layout)],
            &[],
            target,
        );
        let params = uniform_buffer(device, &format!("{label} params"), initial_params);
        Self {
            pipeline,
            layout,
            params,
        }
    }

    /// Writes new parameters into the layer's uniform.
    pub(crate) fn write_params<P: bytemuck::Pod>(&self, queue: &wgpu::Queue, params: &P) {
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(params));
    }
}

/// A vertex/instance buffer that only ever grows, so steady frames allocate nothing.
pub(crate) struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
}

impl GrowBuffer {
    pub(crate) fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self {
            label,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            buffer: None,
        }
    }

    /// Uploads `bytes` to the start of the buffer, growing it (to a power of two) if needed.
    pub(crate) fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        if let Some(buffer) = self.reserve(device, bytes.len() as u64) {
            queue.write_buffer(buffer, 0, bytes);
        }
    }

    /// The buffer, grown (to a power of two, contents lost) if it holds fewer than `bytes`;
    /// `None` for 0 bytes before anything was written.
    fn reserve(&mut self, device: &wgpu::Device, bytes: u64) -> Option<&wgpu::Buffer> {
        let too_small = self.buffer.as_ref().is_none_or(|b| b.size() < bytes);
        if too_small && bytes > 0 {
            let size = bytes.next_power_of_two().max(4096);
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size,
                usage: self.usage,
                mapped_at_creation: false,
            }));
        }
        self.buffer.as_ref()
    }

    pub(crate) fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.buffer.as_ref()
    }

    /// Current capacity in bytes (0 before the first write).
    pub(crate) fn capacity(&self) -> u64 {
        self.buffer.as_ref().map_or(0, |b| b.size())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_uniform_keeps_the_shader_layout() {
        // `View` in shaders/common.wgsl: two matrices, then one 16-byte row and padding.
        assert_eq!(std::mem::size_of::<ViewUniform>(), 160);
        assert_eq!(std::mem::offset_of!(ViewUniform, viewport_px), 128);
    }

    #[test]
    fn colours_become_unit_floats() {
        assert_eq!(color_vec4([255, 0, 51, 255]), Vec4::new(1.0, 0.0, 0.2, 1.0));
    }
}
