//! Headless rendering: a [`Scene`] through a [`Camera`] into an RGBA8 image, read back from
//! the GPU, and saved as PNG. This powers `dwa-studio render` and the pixel tests.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use glam::Vec2;
use image::RgbaImage;

use crate::camera::Camera;
use crate::gpu::{headless_device, GpuError, HeadlessGpu};
use crate::gpu_util::Viewport;
use crate::palette;
use crate::renderer::Renderer;
use crate::scene::Scene;

/// The colour format of offscreen images. Not sRGB: the shaders write sRGB values directly,
/// so pixels read back are exactly the palette bytes.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Margin kept around the map when the camera is fitted to it, pixels.
pub const FIT_MARGIN_PX: f32 = 12.0;

/// Why an offscreen render or its PNG failed.
#[derive(Debug)]
pub enum RenderError {
    /// No GPU device.
    Gpu(GpuError),
    /// The requested image size is zero or above the device's texture limit.
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The device's largest texture side.
        max: u32,
    },
    /// Reading the image back from the GPU failed.
    Readback(String),
    /// Writing the PNG failed.
    Io {
        /// The file being written.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Gpu(e) => write!(f, "{e}"),
            RenderError::BadSize { width, height, max } => write!(
                f,
                "image size {width}x{height} is not allowed: each side must be between 1 and {max} pixels"
            ),
            RenderError::Readback(m) => write!(f, "reading the image back from the GPU failed: {m}"),
            RenderError::Io { path, message } => write!(f, "{}: {message}", path.display()),
        }
    }
}

impl std::error::Error for RenderError {}

impl From<GpuError> for RenderError {
    fn from(e: GpuError) -> Self {
        RenderError::Gpu(e)
    }
}

/// A headless device with a [`Renderer`] for [`OFFSCREEN_FORMAT`]; render many frames with it.
pub struct Offscreen {
    gpu: HeadlessGpu,
    renderer: Renderer,
}

impl Offscreen {
    /// Creates the headless device (see [`headless_device`]) and the renderer.
    ///
    /// # Errors
    /// [`GpuError`] when there is no usable adapter.
    pub fn new() -> Result<Self, GpuError> {
        let gpu = headless_device()?;
        let renderer = Renderer::new(&gpu.device, OFFSCREEN_FORMAT);
        Ok(Self { gpu, renderer })
    }

    /// Renders `scene` seen through `camera` (in pixels) into a `width` × `height` image.
    ///
    /// # Errors
    /// [`RenderError::BadSize`] or [`RenderError::Readback`].
    pub fn render(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        render_to_image(
            &self.gpu.device,
            &self.gpu.queue,
            &mut self.renderer,
            scene,
            camera,
            width,
            height,
        )
    }

    /// The renderer (for its [`Renderer::stats`]).
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Which adapter renders.
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.gpu.adapter_info
    }
}

/// Renders `scene` into a new `width` × `height` texture of `renderer`'s format (which must be
/// [`OFFSCREEN_FORMAT`] or another 4-byte RGBA or BGRA format) and reads it back.
///
/// # Errors
/// [`RenderError::BadSize`] or [`RenderError::Readback`].
pub fn render_to_image(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    renderer: &mut Renderer,
    scene: &Scene,
    camera: &Camera,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    check_size(device, width, height)?;
    renderer.prepare(
        device,
        queue,
        scene,
        camera,
        Viewport::from_pixels(width, height),
    );
    let clear = palette::BACKGROUND.map(|c| f64::from(c) / 255.0);
    let clear = wgpu::Color {
        r: clear[0],
        g: clear[1],
        b: clear[2],
        a: 1.0,
    };
    let target = OffscreenTarget {
        format: renderer.target().format,
        width,
        height,
        clear,
    };
    draw_and_read_back(
        device,
        queue,
        target,
        |_encoder| Vec::new(),
        |pass| {
            renderer.paint(pass);
        },
    )
}

/// The texture [`draw_and_read_back`] draws into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OffscreenTarget {
    /// A 4-byte RGBA or BGRA colour format (BGRA is swapped to RGBA on read-back).
    pub format: wgpu::TextureFormat,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The colour the pass clears to.
    pub clear: wgpu::Color,
}

/// The one offscreen pass with read-back: creates a texture for `target`, lets `encode`
/// record what must run before the pass into the frame's encoder (it returns command
/// buffers to submit ahead of that encoder, as egui-wgpu's `update_buffers` does), lets
/// `paint` draw in one render pass that clears the texture, copies the texture into a
/// buffer and returns its pixels as an RGBA image.
///
/// # Errors
/// [`RenderError::BadSize`] or [`RenderError::Readback`].
pub fn draw_and_read_back(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    target: OffscreenTarget,
    encode: impl FnOnce(&mut wgpu::CommandEncoder) -> Vec<wgpu::CommandBuffer>,
    paint: impl FnOnce(&mut wgpu::RenderPass<'static>),
) -> Result<RgbaImage, RenderError> {
    let OffscreenTarget {
        format,
        width,
        height,
        clear,
    } = target;
    check_size(device, width, height)?;
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("offscreen target"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());

    // Rows of a texture-to-buffer copy must start at multiples of 256 bytes.
    let unpadded_row = width * 4;
    let padded_row = unpadded_row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("offscreen readback"),
        size: u64::from(padded_row) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });

    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("offscreen frame"),
    });
    let before = encode(&mut encoder);
    {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("offscreen pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        paint(&mut pass);
    }
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(height),
            },
        },
        size,
    );
    queue.submit(before.into_iter().chain(std::iter::once(encoder.finish())));

    let (sender, receiver) = mpsc::channel();
    readback.map_async(wgpu::MapMode::Read, .., move |result| {
        // The receiver waits below; if it is gone there is nobody to tell.
        let _ = sender.send(result);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;

    let mut pixels = Vec::with_capacity(unpadded_row as usize * height as usize);
    {
        let mapped = readback
            .get_mapped_range(..)
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        for row in mapped.chunks_exact(padded_row as usize) {
            pixels.extend_from_slice(&row[..unpadded_row as usize]);
        }
    }
    readback.unmap();
    if matches!(
        format,
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
    ) {
        for px in pixels.chunks_exact_mut(4) {
            px.swap(0, 2);
        }
    }
    RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError::Readback("image buffer has the wrong size".into()))
}

/// [`RenderError::BadSize`] unless both sides are between 1 and the device's texture limit.
fn check_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(RenderError::BadSize { width, height, max });
    }
    Ok(())
}

/// Writes `image` as a PNG at `path` atomically: to a temporary file beside it, then renamed,
/// so a reader never sees half a file.
///
/// # Errors
/// [`RenderError::Io`] naming `path`.
pub fn save_png(image: &RgbaImage, path: &Path) -> Result<(), RenderError> {
    let io_error = |message: String| RenderError::Io {
        path: path.to_path_buf(),
        message,
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| io_error("not a file name".into()))?
        .to_string_lossy()
        .into_owned();
    let temp = path.with_file_name(format!(".{file_name}.tmp-{}", std::process::id()));
    let result = image
        .save_with_format(&temp, image::ImageFormat::Png)
        .map_err(|e| io_error(e.to_string()))
        .and_then(|()| std::fs::rename(&temp, path).map_err(|e| io_error(e.to_string())));
    if result.is_err() {
        // Best effort: the temporary file may not even exist.
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// The camera that fits `scene`'s world bounds into a `width` × `height` image (a 10 m square
/// around the origin for an empty scene).
pub fn fit_camera(scene: &Scene, width: u32, height: u32) -> Camera {
    let (min_m, max_m) = scene
        .world_bounds()
        .unwrap_or((Vec2::splat(-5.0), Vec2::splat(5.0)));
    Camera::fit(
        min_m.as_dvec2(),
        max_m.as_dvec2(),
        [width as f32, height as f32],
        FIT_MARGIN_PX,
    )
}

/// Renders `scene` into a `width` × `height` PNG at `path` on a fresh headless device;
/// `camera: None` fits the scene into the image.
///
/// # Errors
/// Every [`RenderError`]: no GPU (with the install hint), bad size, read-back, file.
pub fn render_scene_png(
    scene: &Scene,
    camera: Option<Camera>,
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    let mut offscreen = Offscreen::new()?;
    let camera = camera.unwrap_or_else(|| fit_camera(scene, width, height));
    let image = offscreen.render(scene, &camera, width, height)?;
    save_png(&image, path)
}
