//! The app's own work per frame with the dense window, headless.
//!
//! `cargo run --release --example app_frame [-- FRAMES] [--views] [--sweep] [--map F --guided]`
//!
//! `--map F --guided` measures a guided run of the paper's improved planner on the map file
//! `F` (the office floor, `maps/office.ron`, is the large case): its path, local goal and
//! candidates on the canvas, and the path upkeep in each cycle.
//!
//! `--sweep` measures the paper's window instead, with the weight sweep section open and its
//! sweep running on its background threads during the frames (the frames' work is what the
//! app does while a sweep runs).
//!
//! Builds the app on Map 1 with candidate capture on (the app always captures) and the dense
//! benchmark window (v every 0.001 m/s, ω every 0.1 °/s, about 3 700 candidates), then for
//! each frame: one planner cycle, `App::ui` on a 1600 × 1000 headless egui context (this
//! includes the canvas's scene building; velocity space is open under `--views`),
//! tessellation, and the renderer's buffer preparation of that scene (`Renderer::prepare`
//! and the queue submit that flushes its writes, on whatever adapter wgpu finds; skipped with
//! a note when there is none). The GPU's own drawing and the present are not part of it.
//! Prints the median of each part and of their sum, in milliseconds, for frames that run a
//! cycle each (the worst case: "as fast as possible" playback) and for frames that show the
//! same cycle (paused, or ×1 playback between cycles). The fastest frame is printed too: on
//! a busy shared machine it is the better estimate of the work itself.

use std::time::{Duration, Instant};

use dwa_render::{headless_device, Renderer, Viewport};
use dwa_studio::app::{build_app, AppOptions};

const WIDTH_PT: f32 = 1600.0;
const HEIGHT_PT: f32 = 1000.0;
/// Frames run before measuring (panels settle, caches fill).
const WARMUP_FRAMES: usize = 5;

fn median_ms(samples: &mut [Duration]) -> f64 {
    if samples.is_empty() {
        return f64::NAN;
    }
    samples.sort_unstable();
    samples[samples.len() / 2].as_secs_f64() * 1e3
}

/// A point in time of the frame.
struct Mark(Instant);

impl Mark {
    fn now() -> Self {
        Self(Instant::now())
    }
}

/// Durations of one part of the frame.
#[derive(Default)]
struct Samples(Vec<Duration>);

impl Samples {
    fn push(&mut self, from: &Mark, to: &Mark) {
        self.0.push(to.0 - from.0);
    }

    /// (median, fastest) in ms; NaN when there are no samples.
    fn medians(&mut self) -> (f64, f64) {
        let median = median_ms(&mut self.0);
        let fastest = self.0.first().map_or(f64::NAN, |d| d.as_secs_f64() * 1e3);
        (median, fastest)
    }
}

fn main() {
    let (mut frames, mut views, mut sweep) = (100usize, false, false);
    let (mut map, mut guided) = (None, false);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--views" => views = true,
            "--sweep" => sweep = true,
            "--guided" => guided = true,
            "--map" => map = args.next().map(std::path::PathBuf::from),
            _ => match arg.parse() {
                Ok(n) if n > 0 => frames = n,
                _ => {
                    eprintln!(
                        "usage: app_frame [FRAMES] [--views] [--sweep] [--map F] [--guided] (a \
                         positive number of frames; --views: velocity space open; --sweep: a \
                         weight sweep running; --map F --guided: a guided run on map F)"
                    );
                    std::process::exit(2);
                }
            },
        }
    }
    let options = AppOptions {
        map: map.clone(),
        ..AppOptions::default()
    };
    let mut app = build_app(&options, None);
    if app.state.notices.has_error() {
        eprintln!(
            "app_frame: the map did not open ({:?})",
            app.state.notices.items()
        );
        std::process::exit(1);
    }
    if guided {
        app.state.set_params(dwa_planner::Params {
            guided: true,
            ..dwa_planner::Params::paper_improved()
        });
    } else if sweep {
        app.expand_sweep = true;
    } else {
        app.state.set_params(dwa_planner::bench::dense_params());
    }
    // Velocity space draws every candidate of the cycle: open, it adds its share.
    app.expand_views = views;
    // The renderer's upload, when an adapter is there (llvmpipe will do: only the CPU side of
    // `prepare` is timed, not the drawing).
    let mut gpu = match headless_device() {
        Ok(gpu) => {
            let renderer = Renderer::new(&gpu.device, wgpu::TextureFormat::Rgba8UnormSrgb);
            Some((gpu, renderer))
        }
        Err(e) => {
            eprintln!("note: no adapter, buffer preparation not measured: {e}");
            None
        }
    };

    let ctx = egui::Context::default();
    // Per part: wall-clock samples and on-CPU samples, for stepping and for still frames.
    let mut stepping_parts: [Samples; 5] = Default::default();
    let mut still_parts: [Samples; 5] = Default::default();
    let mut candidates = 0;
    // Candidate bytes uploaded per frame, stepping frames first.
    let mut uploaded_bytes: Vec<u64> = Vec::new();
    // `Renderer::prepare`'s own time (from its stats), stepping frames first.
    let mut prepare_times: Vec<Duration> = Vec::new();
    // First frames that step, then as many that only redraw the same cycle.
    let stepping = frames + WARMUP_FRAMES;
    for frame in 0..2 * stepping {
        let steps = frame < stepping;
        if steps && app.state.finished() {
            app.state.reset_run();
        }
        let mut marks = vec![Mark::now()];
        if steps {
            app.state.step_once();
        }
        marks.push(Mark::now());
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(WIDTH_PT, HEIGHT_PT),
            )),
            time: Some(frame as f64 / 60.0),
            predicted_dt: 1.0 / 60.0,
            ..Default::default()
        };
        let mut output = ctx.run_ui(input, |ui| app.ui(ui));
        marks.push(Mark::now());
        let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
        // No painter takes the font atlas here; epaint insists that its updates are handled.
        output.textures_delta.clear();
        marks.push(Mark::now());
        if let Some((gpu, renderer)) = &mut gpu {
            // The scene the canvas handed to the render bridge this frame.
            let scene = app.canvas.last_scene().cloned().unwrap_or_default();
            let viewport = Viewport {
                size_pt: app
                    .canvas
                    .rect
                    .map_or([WIDTH_PT, HEIGHT_PT], |r| {
                        [r.width().max(1.0), r.height().max(1.0)]
                    })
                    .into(),
                pixels_per_point: 1.0,
            };
            renderer.prepare(
                &gpu.device,
                &gpu.queue,
                &scene,
                &app.canvas.camera,
                viewport,
            );
            // The shell submits every frame: that is when the queued writes are flushed
            // (without it they would pile up in fresh staging memory frame after frame).
            gpu.queue.submit([]);
            candidates = scene.candidates.len();
            let stats = renderer.stats();
            uploaded_bytes.push(stats.candidate_upload_bytes);
            prepare_times.push(stats.prepare_time);
        }
        // The frame is over: the shell drops its paint callbacks (and their scene) here too.
        drop(primitives);
        marks.push(Mark::now());
        if let Some((gpu, _)) = &gpu {
            // Finished submissions give their staging memory back (not timed: wgpu does
            // this on the next submit in the window).
            let _ = gpu.device.poll(wgpu::PollType::Poll);
        }
        let warm = if steps {
            frame >= WARMUP_FRAMES
        } else {
            frame >= stepping + WARMUP_FRAMES
        };
        if warm {
            let parts = if steps {
                &mut stepping_parts
            } else {
                &mut still_parts
            };
            for (i, pair) in marks.windows(2).enumerate() {
                parts[i].push(&pair[0], &pair[1]);
            }
            parts[4].push(&marks[0], &marks[4]);
        }
    }
    if let Some((gpu, _)) = &gpu {
        // Let the device finish the queued uploads before it is dropped.
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
    }
    let window = if guided {
        let name = map
            .as_ref()
            .map_or("Map 1".into(), |m| m.display().to_string());
        format!("paper window, a guided run on {name}")
    } else if sweep {
        let (done, all) = app.sweep.job.as_ref().map_or((0, 0), |job| job.progress());
        format!("paper window, a weight sweep running ({done}/{all} pairs done at the end)")
    } else {
        "dense window".to_string()
    };
    println!(
        "app work per frame, {window} ({candidates} candidates drawn), {frames} frames, \
         in ms, median / fastest frame:"
    );
    let names = [
        "planner step",
        "App::ui (+ scene)",
        "tessellate",
        "prepare + submit",
        "app work per frame",
    ];
    println!(
        "  {:<20} {:>17} {:>17}",
        "", "a cycle per frame", "same cycle"
    );
    let mut total_ms = f64::NAN;
    for (i, name) in names.iter().enumerate() {
        let (a_wall, a_cpu) = stepping_parts[i].medians();
        let (b_wall, b_cpu) = still_parts[i].medians();
        if i == 4 {
            total_ms = a_wall;
        }
        println!("  {name:<20} {a_wall:7.3} / {a_cpu:7.3} {b_wall:7.3} / {b_cpu:7.3}");
    }
    println!("  (goal: app work per frame < 4 ms)");
    if !uploaded_bytes.is_empty() {
        let split = stepping.min(uploaded_bytes.len());
        let (stepping_prepare, still_prepare) = prepare_times.split_at_mut(split);
        let (a_median, a_best) = Samples(stepping_prepare[WARMUP_FRAMES..].to_vec()).medians();
        let (b_median, b_best) = Samples(still_prepare[WARMUP_FRAMES..].to_vec()).medians();
        println!(
            "  of which prepare     {a_median:7.3} / {a_best:7.3} {b_median:7.3} / {b_best:7.3}"
        );
        let (stepping_bytes, still_bytes) = uploaded_bytes.split_at(split);
        let mean_mb = |b: &[u64]| b.iter().sum::<u64>() as f64 / b.len().max(1) as f64 / 1e6;
        println!(
            "  candidate segments uploaded per frame: {:.2} MB stepping, {:.2} MB same cycle",
            mean_mb(stepping_bytes),
            mean_mb(still_bytes)
        );
    }
    assert!(total_ms.is_finite(), "the frame time was measured");
}
