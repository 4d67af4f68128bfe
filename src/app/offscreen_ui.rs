//! The whole app window rendered offscreen (`dwa-studio render --ui`): the app's ui runs on a
//! headless egui context for a few frames, is tessellated, and drawn by egui-wgpu (with the
//! canvas through the render bridge) into a texture that is read back.

use std::sync::{mpsc, Arc};

use image::RgbaImage;

use super::App;

/// The texture format of the offscreen window (read back as RGBA bytes).
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// A headless egui-wgpu render state (no window, no surface), configured from the
/// environment like the rest of the app (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME`).
pub fn headless_render_state() -> Result<egui_wgpu::RenderState, String> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
        ..wgpu::RequestAdapterOptions::default()
    }))
    .map_err(|e| {
        crate::render::GpuError::NoAdapter {
            detail: e.to_string(),
        }
        .to_string()
    })?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("dwa-studio offscreen ui"),
        required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
        ..wgpu::DeviceDescriptor::default()
    }))
    .map_err(|e| format!("the graphics adapter refused a device: {e}"))?;
    let renderer =
        egui_wgpu::Renderer::new(&device, FORMAT, egui_wgpu::RendererOptions::PREDICTABLE);
    Ok(egui_wgpu::RenderState {
        available_adapters: vec![adapter.clone()],
        adapter,
        instance,
        device,
        queue,
        target_format: FORMAT,
        renderer: Arc::new(egui::epaint::mutex::RwLock::new(renderer)),
    })
}

/// Runs `app`'s ui for `frames` frames (at least two, so panels settle) on a
/// `width_px × height_px` window at `pixels_per_point`, and returns the last frame as an image.
pub fn render_app_ui(
    app: &mut App,
    width_px: u32,
    height_px: u32,
    pixels_per_point: f32,
    frames: usize,
) -> Result<RgbaImage, String> {
    let rs = headless_render_state()?;
    let max = rs.device.limits().max_texture_dimension_2d;
    if width_px == 0 || height_px == 0 || width_px > max || height_px > max {
        return Err(format!(
            "a {width_px} × {height_px} window does not fit this GPU (1 to {max} pixels a side)"
        ));
    }
    let ppp = if pixels_per_point.is_finite() && pixels_per_point > 0.0 {
        pixels_per_point
    } else {
        1.0
    };
    crate::render::egui_bridge::install(&rs);
    let ctx = egui::Context::default();
    let size_pt = egui::vec2(width_px as f32 / ppp, height_px as f32 / ppp);
    let frame_dt_s = 1.0 / 60.0;
    let mut last = None;
    for i in 0..frames.max(2) {
        let mut input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, size_pt)),
            time: Some(i as f64 * f64::from(frame_dt_s)),
            predicted_dt: frame_dt_s,
            ..Default::default()
        };
        if let Some(viewport) = input.viewports.get_mut(&egui::ViewportId::ROOT) {
            viewport.native_pixels_per_point = Some(ppp);
        }
        let mut output = ctx.run_ui(input, |ui| app.ui(ui));
        {
            let mut renderer = rs.renderer.write();
            for (id, deltas) in output.textures_delta.set.drain() {
                for delta in deltas {
                    renderer.update_texture(&rs.device, &rs.queue, id, &delta);
                }
            }
        }
        if let Some(previous) = last.replace(output) {
            free_textures(&rs, previous);
        }
    }
    let Some(output) = last else {
        return Err("no frame was drawn".to_string());
    };
    let image = draw_and_read_back(&rs, &ctx, &output, width_px, height_px);
    free_textures(&rs, output);
    image
}

fn free_textures(rs: &egui_wgpu::RenderState, mut output: egui::FullOutput) {
    let mut renderer = rs.renderer.write();
    for id in output.textures_delta.free.drain() {
        renderer.free_texture(&id);
    }
}

fn draw_and_read_back(
    rs: &egui_wgpu::RenderState,
    ctx: &egui::Context,
    output: &egui::FullOutput,
    width_px: u32,
    height_px: u32,
) -> Result<RgbaImage, String> {
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: [width_px, height_px],
        pixels_per_point: output.pixels_per_point,
    };
    let primitives = ctx.tessellate(output.shapes.clone(), output.pixels_per_point);
    let size = wgpu::Extent3d {
        width: width_px,
        height: height_px,
        depth_or_array_layers: 1,
    };
    let texture = rs.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("offscreen window"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    // Texture-to-buffer rows start at multiples of 256 bytes.
    let row = width_px * 4;
    let padded_row =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = rs.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("offscreen window readback"),
        size: u64::from(padded_row) * u64::from(height_px),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = rs
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("offscreen window"),
        });
    let user_buffers = {
        let mut renderer = rs.renderer.write();
        let buffers =
            renderer.update_buffers(&rs.device, &rs.queue, &mut encoder, &primitives, &screen);
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("offscreen egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                ..Default::default()
            })
            .forget_lifetime();
        renderer.render(&mut pass, &primitives, &screen);
        drop(pass);
        buffers
    };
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
                rows_per_image: Some(height_px),
            },
        },
        size,
    );
    rs.queue.submit(
        user_buffers
            .into_iter()
            .chain(std::iter::once(encoder.finish())),
    );
    let (sender, receiver) = mpsc::channel();
    readback.map_async(wgpu::MapMode::Read, .., move |result| {
        // Nobody to tell if the receiver is gone.
        let _ = sender.send(result);
    });
    rs.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| format!("reading the window back failed: {e}"))?;
    receiver
        .recv()
        .map_err(|e| format!("reading the window back failed: {e}"))?
        .map_err(|e| format!("reading the window back failed: {e}"))?;
    let mut pixels = Vec::with_capacity(row as usize * height_px as usize);
    {
        let mapped = readback
            .get_mapped_range(..)
            .map_err(|e| format!("reading the window back failed: {e}"))?;
        for line in mapped.chunks_exact(padded_row as usize) {
            pixels.extend_from_slice(&line[..row as usize]);
        }
    }
    readback.unmap();
    // egui draws with premultiplied alpha onto an opaque clear: the window is opaque.
    for px in pixels.chunks_exact_mut(4) {
        px[3] = 255;
    }
    RgbaImage::from_raw(width_px, height_px, pixels)
        .ok_or_else(|| "the read-back image has the wrong size".to_string())
}
