//! The winit shell: the window, the wgpu surface and device, egui-winit input and the
//! egui-wgpu renderer. It knows nothing of maps or planners: it drives any [`ShellApp`].
//!
//! What windows do and how the shell answers is decided in [`super::surface`] (pure, unit
//! tested): minimised, resized, surface `Outdated` / `Suboptimal` / `Lost` / `Timeout` /
//! `Occluded`, device lost. An uncaptured GPU error also ends the loop with a clear message,
//! no hang; no display is refused before any window is tried, with a message that says what
//! to do.
//!
//! With `DWA_STUDIO_TRACE_FRAMES=1` in the environment the shell prints one line per
//! presented frame on stderr (`dwa-studio: frame presented WxH`), for the end-to-end window
//! test; it is not a user feature.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

use super::surface::{self, Acquired, FrameAction, Prepare, SizePx};

/// What the shell needs from the app it runs.
pub trait ShellApp {
    /// Builds the whole frame.
    fn ui(&mut self, ui: &mut egui::Ui);
    /// The window title.
    fn title(&self) -> String;
    /// The window's close button was pressed. `true`: close now; `false`: the app asks first
    /// (it shows a prompt and later answers `true` from [`ShellApp::wants_to_quit`]).
    fn close_requested(&mut self) -> bool;
    /// The app decided to quit (its quit prompt was confirmed).
    fn wants_to_quit(&self) -> bool;
    /// The GPU is ready: install custom paint resources into the egui renderer.
    fn gpu_ready(&mut self, render_state: &egui_wgpu::RenderState);
    /// How long the last frame's work took (ui, tessellation, rendering), for the status bar.
    fn frame_work(&mut self, work: Duration);
    /// The loop is ending (for a last autosave).
    fn exiting(&mut self);
    /// When the app next wants to do background work without drawing (an autosave);
    /// `None`: never by itself.
    fn next_wake(&self) -> Option<Instant> {
        None
    }
    /// The time from [`ShellApp::next_wake`] has come. Returns whether the window must be
    /// drawn again (the work changed what it shows).
    fn wake(&mut self) -> bool {
        false
    }
    /// The window's inner size at start, in logical points.
    fn initial_size_pt(&self) -> [f32; 2] {
        [1440.0, 900.0]
    }
}

/// Events sent to the loop from other threads.
#[derive(Debug)]
enum ShellEvent {
    /// The device was lost or raised an uncaptured error: the message to show.
    GpuFatal(String),
}

/// Checks for a display before winit is asked for one, so the user reads what is missing
/// instead of a backend error.
pub fn check_display() -> Result<(), String> {
    if cfg!(all(
        unix,
        not(target_os = "macos"),
        not(target_os = "android")
    )) {
        let has = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
        if !has("DISPLAY") && !has("WAYLAND_DISPLAY") {
            return Err(
                "no display: the DWA Studio window needs a graphical session \
                 (DISPLAY or WAYLAND_DISPLAY is not set); headless, use \
                 `dwa-studio run` or `dwa-studio render --ui`"
                    .to_string(),
            );
        }
    }
    Ok(())
}

/// Runs `app` in a window until it quits. Errors are one-line, user-facing messages.
pub fn run_shell<A: ShellApp>(app: A) -> Result<(), String> {
    check_display()?;
    let event_loop = EventLoop::<ShellEvent>::with_user_event()
        .build()
        .map_err(|e| format!("cannot open a window: {e}"))?;
    let proxy = event_loop.create_proxy();
    let mut shell = Shell {
        app,
        proxy,
        window: None,
        gpu: None,
        egui_state: None,
        ctx: egui::Context::default(),
        fatal: None,
        next_repaint: None,
        title: String::new(),
        trace_frames: std::env::var_os("DWA_STUDIO_TRACE_FRAMES").is_some_and(|v| v == "1"),
    };
    event_loop
        .run_app(&mut shell)
        .map_err(|e| format!("the window's event loop failed: {e}"))?;
    match shell.fatal {
        Some(message) => Err(message),
        None => Ok(()),
    }
}

/// The wgpu objects of the window.
struct Gpu {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The size the surface was last configured to (`None`: never, e.g. started minimised).
    configured_px: Option<SizePx>,
    /// Set by the device-lost callback: the message to end with.
    device_lost: Arc<Mutex<Option<String>>>,
    /// Instance, adapter, device, queue and the egui renderer, shared with paint callbacks.
    render_state: egui_wgpu::RenderState,
}

struct Shell<A: ShellApp> {
    app: A,
    proxy: EventLoopProxy<ShellEvent>,
    window: Option<Arc<Window>>,
    gpu: Option<Gpu>,
    egui_state: Option<egui_winit::State>,
    ctx: egui::Context,
    /// Set when the loop must end with an error.
    fatal: Option<String>,
    /// When egui next wants a frame (`None`: only on input).
    next_repaint: Option<Instant>,
    /// The title last given to the window.
    title: String,
    /// Print a line per presented frame (`DWA_STUDIO_TRACE_FRAMES=1`, for tests).
    trace_frames: bool,
}

/// The message for "no adapter", with what to install on Linux.
fn no_adapter_message(detail: &str) -> String {
    format!(
        "no graphics adapter found ({detail}); on Linux without a GPU install \
         mesa-vulkan-drivers (software Vulkan) and try again"
    )
}

fn create_gpu(
    event_loop: &ActiveEventLoop,
    window: Arc<Window>,
    proxy: EventLoopProxy<ShellEvent>,
) -> Result<Gpu, String> {
    let descriptor = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
        event_loop.owned_display_handle(),
    ));
    let instance = wgpu::Instance::new(descriptor);
    let surface = instance
        .create_surface(window.clone())
        .map_err(|e| format!("cannot create a drawing surface for the window: {e}"))?;
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference:
            wgpu::PowerPreference::from_env().unwrap_or(wgpu::PowerPreference::HighPerformance),
        force_fallback_adapter: false,
        compatible_surface: Some(&surface),
        apply_limit_buckets: false,
    }))
    .map_err(|e| no_adapter_message(&e.to_string()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("dwa-studio"),
        required_limits: adapter.limits(),
        ..Default::default()
    }))
    .map_err(|e| format!("the graphics adapter refused a device: {e}"))?;

    // A lost device cannot be recovered in place here; end the loop with a clear message.
    // The flag stops drawing at once (the event may queue behind a redraw); `Destroyed` is
    // the device being dropped at a normal exit and is not an error.
    let device_lost = Arc::new(Mutex::new(None));
    let lost_flag = device_lost.clone();
    let lost_proxy = proxy.clone();
    device.set_device_lost_callback(move |reason, detail| {
        if let Some(message) = surface::device_lost_message(reason, &detail) {
            if let Ok(mut flag) = lost_flag.lock() {
                flag.get_or_insert_with(|| message.clone());
            }
            let _ = lost_proxy.send_event(ShellEvent::GpuFatal(message));
        }
    });
    // wgpu's default handler panics; an error the app cannot fix becomes a clean exit.
    let error_proxy = Mutex::new(proxy);
    device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
        if let Ok(p) = error_proxy.lock() {
            let _ = p.send_event(ShellEvent::GpuFatal(format!("graphics error: {error}")));
        }
    }));

    let size = window.inner_size();
    let caps = surface.get_capabilities(&adapter);
    let format = egui_wgpu::preferred_framebuffer_format(&caps.formats)
        .map_err(|e| format!("the window surface offers no usable format: {e}"))?;
    let mut config = surface
        .get_default_config(&adapter, size.width.max(1), size.height.max(1))
        .ok_or_else(|| "the window surface is not supported by the adapter".to_string())?;
    config.format = format;
    config.present_mode = wgpu::PresentMode::AutoVsync;
    let mut configured_px = None;
    if surface::has_area([size.width, size.height]) {
        surface.configure(&device, &config);
        configured_px = Some([config.width, config.height]);
    }
    let renderer = egui_wgpu::Renderer::new(&device, format, egui_wgpu::RendererOptions::default());
    Ok(Gpu {
        surface,
        config,
        configured_px,
        device_lost,
        render_state: egui_wgpu::RenderState {
            available_adapters: vec![adapter.clone()],
            adapter,
            instance,
            device,
            queue,
            target_format: format,
            renderer: Arc::new(egui::epaint::mutex::RwLock::new(renderer)),
        },
    })
}

impl Gpu {
    /// Configures the surface to `size_px` (which must have an area) and remembers it.
    fn configure(&mut self, size_px: SizePx) {
        self.config.width = size_px[0];
        self.config.height = size_px[1];
        self.surface
            .configure(&self.render_state.device, &self.config);
        self.configured_px = Some(size_px);
    }

    /// Configures the surface again at its current size.
    fn reconfigure(&mut self) {
        self.configure([self.config.width, self.config.height]);
    }

    /// The message of a lost device, once the callback has set it.
    fn device_lost(&self) -> Option<String> {
        self.device_lost.lock().ok().and_then(|flag| flag.clone())
    }
}

impl<A: ShellApp> Shell<A> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, message: String) {
        if self.fatal.is_none() {
            self.fatal = Some(message);
        }
        self.app.exiting();
        event_loop.exit();
    }

    fn resize(&mut self, width: u32, height: u32) {
        if let (Some(gpu), Some(size_px)) = (&mut self.gpu, surface::on_resized([width, height])) {
            if gpu.device_lost().is_none() {
                gpu.configure(size_px);
            }
        }
    }

    /// Recreates the surface after `Lost`; it is configured when the window has an area
    /// (otherwise at the next frame that has one).
    fn recreate_surface(&mut self) -> Result<(), String> {
        let (Some(gpu), Some(window)) = (&mut self.gpu, &self.window) else {
            return Ok(());
        };
        gpu.surface = gpu
            .render_state
            .instance
            .create_surface(window.clone())
            .map_err(|e| format!("cannot recreate the window surface: {e}"))?;
        gpu.configured_px = None;
        let size = window.inner_size();
        if let Some(size_px) = surface::on_resized([size.width, size.height]) {
            gpu.configure(size_px);
        }
        Ok(())
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let (Some(window), Some(egui_state)) = (self.window.clone(), self.egui_state.as_mut())
        else {
            return;
        };
        let Some(gpu) = self.gpu.as_ref() else {
            return;
        };
        let size = window.inner_size();
        let window_px = [size.width, size.height];
        let prepare =
            surface::prepare_frame(window_px, gpu.configured_px, gpu.device_lost().as_deref());
        match &prepare {
            Prepare::Exit(message) => {
                let message = message.clone();
                self.fail(event_loop, message);
                return;
            }
            // Minimised: nothing to draw into. Input still reaches egui on the next frame.
            Prepare::Skip => return,
            Prepare::ConfigureThenAcquire(_) | Prepare::Acquire => {}
        }
        let work_start = Instant::now();
        let raw_input = egui_state.take_egui_input(&window);
        let app = &mut self.app;
        let full_output = self.ctx.run_ui(raw_input, |ui| app.ui(ui));
        egui_state.handle_platform_output(&window, full_output.platform_output);
        let title = self.app.title();
        if title != self.title {
            window.set_title(&title);
            self.title = title;
        }

        let repaint_delay = full_output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(Duration::MAX, |v| v.repaint_delay);
        self.next_repaint = Instant::now().checked_add(repaint_delay);

        let pixels_per_point = full_output.pixels_per_point;
        let primitives = self.ctx.tessellate(full_output.shapes, pixels_per_point);
        let mut textures = full_output.textures_delta;
        let Some(gpu) = self.gpu.as_mut() else {
            return;
        };
        // Texture uploads happen even when this frame cannot be presented: the font atlas
        // and images must not be lost.
        let rs = &gpu.render_state;
        for (id, deltas) in textures.set.drain() {
            for delta in deltas {
                rs.renderer
                    .write()
                    .update_texture(&rs.device, &rs.queue, id, &delta);
            }
        }

        if let Prepare::ConfigureThenAcquire(size_px) = prepare {
            gpu.configure(size_px);
        }
        let answer = gpu.surface.get_current_texture();
        let action = surface::after_acquire(Acquired::of(&answer));
        let frame = match answer {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => Some(frame),
            _ => None,
        };
        let mut reconfigure_after_present = false;
        match action {
            FrameAction::Draw => {}
            FrameAction::DrawThenReconfigure => reconfigure_after_present = true,
            FrameAction::ReconfigureAndRetry => {
                gpu.reconfigure();
                window.request_redraw();
            }
            FrameAction::RecreateAndRetry => {
                if let Err(message) = self.recreate_surface() {
                    self.fail(event_loop, message);
                    return;
                }
                window.request_redraw();
            }
            FrameAction::SkipAndRetry => window.request_redraw(),
            FrameAction::Skip => {}
            FrameAction::Exit(message) => {
                self.fail(event_loop, message);
                return;
            }
        }
        let Some(gpu) = self.gpu.as_mut() else {
            return;
        };
        if let Some(frame) = frame {
            let screen = egui_wgpu::ScreenDescriptor {
                size_in_pixels: [gpu.config.width, gpu.config.height],
                pixels_per_point,
            };
            let rs = &gpu.render_state;
            let mut renderer = rs.renderer.write();
            let mut encoder = rs
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("dwa-studio frame"),
                });
            let user_buffers =
                renderer.update_buffers(&rs.device, &rs.queue, &mut encoder, &primitives, &screen);
            let view = frame
                .texture
                .create_view(&wgpu::TextureViewDescriptor::default());
            {
                let mut pass = encoder
                    .begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("egui"),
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
            }
            rs.queue.submit(
                user_buffers
                    .into_iter()
                    .chain(std::iter::once(encoder.finish())),
            );
            window.pre_present_notify();
            rs.queue.present(frame);
            drop(renderer);
            if self.trace_frames {
                eprintln!(
                    "dwa-studio: frame presented {}x{}",
                    gpu.config.width, gpu.config.height
                );
            }
            if reconfigure_after_present {
                gpu.reconfigure();
            }
        }
        let mut renderer = gpu.render_state.renderer.write();
        for id in textures.free.drain() {
            renderer.free_texture(&id);
        }
        drop(renderer);
        self.app.frame_work(work_start.elapsed());
    }
}

impl<A: ShellApp> ApplicationHandler<ShellEvent> for Shell<A> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title(self.app.title())
            .with_inner_size({
                let [width, height] = self.app.initial_size_pt();
                winit::dpi::LogicalSize::new(f64::from(width), f64::from(height))
            })
            .with_min_inner_size(winit::dpi::LogicalSize::new(900.0, 560.0));
        let window = match event_loop.create_window(attributes) {
            Ok(window) => Arc::new(window),
            Err(e) => {
                self.fail(event_loop, format!("cannot open a window: {e}"));
                return;
            }
        };
        let gpu = match create_gpu(event_loop, window.clone(), self.proxy.clone()) {
            Ok(gpu) => gpu,
            Err(message) => {
                self.fail(event_loop, message);
                return;
            }
        };
        self.app.gpu_ready(&gpu.render_state);
        let max_texture_side = gpu.render_state.device.limits().max_texture_dimension_2d as usize;
        self.egui_state = Some(egui_winit::State::new(
            self.ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(max_texture_side),
        ));
        self.gpu = Some(gpu);
        window.request_redraw();
        self.window = Some(window);
    }

    fn user_event(&mut self, event_loop: &ActiveEventLoop, event: ShellEvent) {
        match event {
            ShellEvent::GpuFatal(message) => self.fail(event_loop, message),
        }
    }

    fn window_event(
        &mut self,
        event_loop: &ActiveEventLoop,
        _window_id: WindowId,
        event: WindowEvent,
    ) {
        let Some(window) = self.window.clone() else {
            return;
        };
        if matches!(event, WindowEvent::Destroyed) {
            // Destroyed from outside (another X client, a session ending): nothing is left
            // to draw into, and waiting would hang without a window. The window must not be
            // asked anything now (winit panics on a size query), so no egui input either.
            // End as a close does; unsaved edits go to the recovery file.
            self.window = None;
            self.app.exiting();
            event_loop.exit();
            return;
        }
        if let Some(state) = self.egui_state.as_mut() {
            let response = state.on_window_event(&window, &event);
            // egui-winit asks for a repaint on `RedrawRequested` itself; answering it with
            // another request would redraw for ever. The frame it asks for is this one.
            if response.repaint && !matches!(event, WindowEvent::RedrawRequested) {
                window.request_redraw();
            }
        }
        match event {
            WindowEvent::CloseRequested => {
                if self.app.close_requested() {
                    self.app.exiting();
                    event_loop.exit();
                } else {
                    window.request_redraw();
                }
            }
            WindowEvent::Resized(size) => {
                self.resize(size.width, size.height);
                window.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                self.redraw(event_loop);
                if self.app.wants_to_quit() {
                    self.app.exiting();
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(window) = self.window.clone() else {
            return;
        };
        let now = Instant::now();
        // Background work that is due runs here, without a frame unless it asks for one.
        if self.app.next_wake().is_some_and(|at| at <= now) && self.app.wake() {
            self.next_repaint = Some(now);
        }
        if self.next_repaint.is_some_and(|at| at <= now) {
            self.next_repaint = None;
            window.request_redraw();
        }
        // Sleep until the next frame egui asked for or the app's next wake, whichever is
        // first; with neither, until input arrives.
        let wake_at = match (self.next_repaint, self.app.next_wake()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        match wake_at {
            Some(at) => event_loop.set_control_flow(ControlFlow::WaitUntil(at.max(now))),
            None => event_loop.set_control_flow(ControlFlow::Wait),
        }
    }
}
