//! The whole app window rendered offscreen (`dwa-studio render --ui`): the app's ui runs on a
//! headless egui context for a few frames, is tessellated, and drawn by egui-wgpu (with the
//! canvas through the render bridge) into a texture that is read back.

use std::sync::Arc;

use dwa_render::{draw_and_read_back, headless_device, OffscreenTarget};
use image::RgbaImage;

use super::App;

/// The texture format of the offscreen window (read back as RGBA bytes).
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// A headless egui-wgpu render state (no window, no surface) on the renderer's headless
/// device, configured from the environment like the rest of the app (`WGPU_BACKEND`,
/// `WGPU_ADAPTER_NAME`).
pub fn headless_render_state() -> Result<egui_wgpu::RenderState, String> {
    let gpu = headless_device().map_err(|e| e.to_string())?;
    let renderer =
        egui_wgpu::Renderer::new(&gpu.device, FORMAT, egui_wgpu::RendererOptions::PREDICTABLE);
    Ok(egui_wgpu::RenderState {
        available_adapters: vec![gpu.adapter.clone()],
        adapter: gpu.adapter,
        instance: gpu.instance,
        device: gpu.device,
        queue: gpu.queue,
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
    dwa_render::egui_bridge::install(&rs);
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
    let image = draw_window(&rs, &ctx, &output, width_px, height_px);
    free_textures(&rs, output);
    image
}

fn free_textures(rs: &egui_wgpu::RenderState, mut output: egui::FullOutput) {
    let mut renderer = rs.renderer.write();
    for id in output.textures_delta.free.drain() {
        renderer.free_texture(&id);
    }
}

fn draw_window(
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
    let target = OffscreenTarget {
        format: FORMAT,
        width: width_px,
        height: height_px,
        clear: wgpu::Color::BLACK,
    };
    let renderer = &rs.renderer;
    let mut image = draw_and_read_back(
        &rs.device,
        &rs.queue,
        target,
        |encoder| {
            renderer
                .write()
                .update_buffers(&rs.device, &rs.queue, encoder, &primitives, &screen)
        },
        |pass| renderer.read().render(pass, &primitives, &screen),
    )
    .map_err(|e| format!("reading the window back failed: {e}"))?;
    // egui draws with premultiplied alpha onto an opaque clear: the window is opaque.
    for px in image.pixels_mut() {
        px.0[3] = 255;
    }
    Ok(image)
}
