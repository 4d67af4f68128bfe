//! The one bridge between the renderer and egui: an [`egui_wgpu::CallbackTrait`] whose
//! `prepare` uploads a [`Scene`] and whose `paint` draws it inside egui's render pass.
//!
//! The [`Renderer`] lives in egui-wgpu's `callback_resources`, put there once by [`install`];
//! each frame's callback carries only plain values (an `Arc` of the scene, the camera, the
//! canvas rectangle). When no renderer is installed (for example in egui_kittest UI tests that
//! never call [`install`]), the callback silently draws nothing.
//!
//! # Example (inside the app's UI code)
//! ```no_run
//! # fn canvas_ui(ui: &mut egui::Ui, scene: std::sync::Arc<dwa_render::Scene>,
//! #              camera: dwa_render::Camera) {
//! let (rect, _response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
//! ui.painter().add(dwa_render::egui_bridge::canvas_callback(rect, scene, camera));
//! # }
//! ```
//!
//! The camera is in egui points with the screen origin at `rect.min`: convert a pointer
//! position with `camera.world_point([p.x - rect.min.x, p.y - rect.min.y], [rect.width(), rect.height()])`.
//! Only one canvas can be drawn per frame (all callbacks share one renderer's buffers).

use std::sync::{Arc, Mutex};

use egui_wgpu::{CallbackResources, CallbackTrait, ScreenDescriptor};
use glam::Vec2;

use crate::camera::Camera;
use crate::gpu_util::{TargetConfig, Viewport};
use crate::renderer::{PrepareStats, Renderer};
use crate::scene::Scene;

/// The renderer as stored in egui-wgpu's callback resources.
struct CanvasRenderer(Renderer);

/// Builds the renderer for egui's target format and stores it in the egui-wgpu renderer's
/// callback resources. Call once after the window's render state exists. The pass is assumed
/// to have no MSAA and no depth attachment (egui-wgpu's defaults); use [`install_with`]
/// otherwise.
pub fn install(render_state: &egui_wgpu::RenderState) {
    install_with(
        render_state,
        TargetConfig::color_only(render_state.target_format),
    );
}

/// Like [`install`], for an egui pass with MSAA or a depth attachment.
pub fn install_with(render_state: &egui_wgpu::RenderState, target: TargetConfig) {
    let renderer = Renderer::with_target(&render_state.device, target);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(CanvasRenderer(renderer));
}

/// Whether [`install`] has been called for this render state.
pub fn is_installed(render_state: &egui_wgpu::RenderState) -> bool {
    render_state
        .renderer
        .read()
        .callback_resources
        .contains::<CanvasRenderer>()
}

/// The paint callback that draws `scene` through `camera` (in points, origin at `rect.min`)
/// into `rect`. Add it with `ui.painter().add(...)`.
pub fn canvas_callback(rect: egui::Rect, scene: Arc<Scene>, camera: Camera) -> egui::PaintCallback {
    paint_callback(rect, scene, camera, None)
}

/// Like [`canvas_callback`], and the renderer's [`PrepareStats`] of this frame are left in
/// `report` once egui-wgpu has run the callback's `prepare` (after the UI code of the frame:
/// the UI reads the previous frame's).
pub fn canvas_callback_reporting(
    rect: egui::Rect,
    scene: Arc<Scene>,
    camera: Camera,
    report: Arc<PrepareReport>,
) -> egui::PaintCallback {
    paint_callback(rect, scene, camera, Some(report))
}

fn paint_callback(
    rect: egui::Rect,
    scene: Arc<Scene>,
    camera: Camera,
    report: Option<Arc<PrepareReport>>,
) -> egui::PaintCallback {
    egui_wgpu::Callback::new_paint_callback(
        rect,
        CanvasCallback {
            scene,
            camera,
            rect,
            report,
        },
    )
}

/// The stats of the last `prepare` of a canvas callback, shared between the UI (which reads
/// them, e.g. for the status bar) and the callback (which writes them).
#[derive(Debug, Default)]
pub struct PrepareReport(Mutex<Option<PrepareStats>>);

impl PrepareReport {
    /// The stats of the last prepare (`None`: none has run yet).
    pub fn last(&self) -> Option<PrepareStats> {
        *self
            .0
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn set(&self, stats: PrepareStats) {
        *self
            .0
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(stats);
    }
}

/// One frame's canvas: plain values only.
struct CanvasCallback {
    scene: Arc<Scene>,
    camera: Camera,
    rect: egui::Rect,
    report: Option<Arc<PrepareReport>>,
}

impl CallbackTrait for CanvasCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(CanvasRenderer(renderer)) = resources.get_mut::<CanvasRenderer>() {
            let (camera, viewport) = visible_view(
                &self.camera,
                self.rect,
                screen.pixels_per_point,
                screen.size_in_pixels,
            );
            renderer.prepare(device, queue, &self.scene, &camera, viewport);
            if let Some(report) = &self.report {
                report.set(renderer.stats());
            }
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(CanvasRenderer(renderer)) = resources.get::<CanvasRenderer>() {
            renderer.paint(render_pass);
        }
    }
}

/// The camera and viewport for the part of `rect` that lies on screen. egui-wgpu clamps the
/// pass viewport to the screen (rounding to whole pixels); this recentres the camera on that
/// visible part so a canvas partly off screen is not squashed.
fn visible_view(
    camera: &Camera,
    rect: egui::Rect,
    pixels_per_point: f32,
    screen_px: [u32; 2],
) -> (Camera, Viewport) {
    let ppp = if pixels_per_point.is_finite() && pixels_per_point > 0.0 {
        pixels_per_point
    } else {
        1.0
    };
    // The same rounding and clamping as egui's `ViewportInPixels::from_points`.
    let (sw, sh) = (screen_px[0] as f32, screen_px[1] as f32);
    let left = (ppp * rect.min.x).round().clamp(0.0, sw);
    let right = (ppp * rect.max.x).round().clamp(left, sw);
    let top = (ppp * rect.min.y).round().clamp(0.0, sh);
    let bottom = (ppp * rect.max.y).round().clamp(top, sh);
    let visible_size_pt = Vec2::new((right - left) / ppp, (bottom - top) / ppp);
    let visible_center_pt = Vec2::new(
        0.5 * (left + right) / ppp - rect.min.x,
        0.5 * (top + bottom) / ppp - rect.min.y,
    );
    let center_m = camera.world_point(visible_center_pt, [rect.width(), rect.height()]);
    (
        Camera::new(center_m, camera.pixels_per_m),
        Viewport {
            size_pt: visible_size_pt,
            pixels_per_point: ppp,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fully_visible_canvas_keeps_its_camera() {
        let cam = Camera::new([6.0, 6.0], 40.0);
        let rect = egui::Rect::from_min_size(egui::pos2(100.0, 50.0), egui::vec2(400.0, 300.0));
        let (c, v) = visible_view(&cam, rect, 2.0, [2000, 1000]);
        assert_eq!(v.size_pt, Vec2::new(400.0, 300.0));
        assert!(
            (c.center_m - glam::DVec2::new(6.0, 6.0))
                .abs()
                .max_element()
                < 1e-9
        );
    }

    #[test]
    fn clipped_canvas_is_recentred_not_squashed() {
        let cam = Camera::new([0.0, 0.0], 10.0);
        // 200 points wide, the right half off a 150-pixel screen.
        let rect = egui::Rect::from_min_size(egui::pos2(50.0, 0.0), egui::vec2(200.0, 100.0));
        let (c, v) = visible_view(&cam, rect, 1.0, [150, 100]);
        assert_eq!(v.size_pt, Vec2::new(100.0, 100.0));
        // The visible part is the left half: its centre is 50 points left of the rect centre.
        assert!((c.center_m.x + 5.0).abs() < 1e-9, "{:?}", c.center_m);
        assert_eq!(c.pixels_per_m, 10.0);
        // Both views start at the rect's left edge, so a world point keeps its position.
        let p = [3.0, 2.0];
        let s_full = cam.screen_point(p, [200.0f32, 100.0]);
        let s_vis = c.screen_point(p, v.size_pt);
        assert!((s_full - s_vis).abs().max_element() < 1e-3);
    }
}
