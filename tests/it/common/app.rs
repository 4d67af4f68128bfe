//! The headless app the UI test files drive: built without recovery or settings, with
//! wall-clock timings hidden, inside an egui_kittest harness of the README's 1280 × 800.

use dwa_studio::app::{build_app, App, AppOptions};
use dwa_studio::editor::generate;
use egui::{Event, Modifiers, PointerButton, Pos2};
use egui_kittest::Harness;

/// The app on the built-in Map 1.
pub fn map1_app() -> App {
    let mut app = build_app(&AppOptions::default(), None);
    app.deterministic = true;
    app
}

/// The app on an empty 12 × 12 m map at 0.5 m, so tests know which cells are free.
pub fn empty_app() -> App {
    let mut app = map1_app();
    let empty = generate::new_map(12.0, 12.0, 0.5).expect("valid size");
    app.state.install_map(empty, None);
    app
}

/// A harness that runs the whole frame of `app`.
pub fn harness(app: App) -> Harness<'static, App> {
    Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut App| app.ui(ui), app)
}

/// A harness that also draws the canvas (the renderer installed in kittest's wgpu renderer),
/// for whole-window snapshots.
pub fn snapshot_harness(app: App) -> Harness<'static, App> {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    dwa_render::egui_bridge::install(&render_state);
    Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(1.0 / 60.0)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state,
        ))
        .build_ui_state(|ui, app: &mut App| app.ui(ui), app)
}

/// A primary-button press (or release) at `pos`.
pub fn press(h: &Harness<'_, App>, pos: Pos2, pressed: bool) {
    h.event(Event::PointerButton {
        pos,
        button: PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    });
}
