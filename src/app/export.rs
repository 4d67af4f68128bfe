//! What the app exports, as plain functions the menus call:
//!
//! - the per-cycle trace as CSV, the very format of `dwa-studio run --log` (the writer is the
//!   command line's, [`dwa_planner::run::trace_csv`], not a copy);
//! - the experiment table (Tables 5–6 style) as CSV or Markdown;
//! - the fuzzy system as a fuzzylite `.fll` file;
//! - a PNG of the canvas (the scene it shows, at its framing) or of the whole window
//!   ([`super::render_app_ui`]).
//!
//! Every file is written atomically (temporary file beside it, then renamed), and every error
//! is one line that names the file, ready for a notice.

use std::path::Path;

use dwa_planner::{CycleRecord, ExperimentRow, FuzzySystem, Improvements, Metrics, Params};

use dwa_planner::run::trace_csv::{csv_field, write_trace_csv};
use dwa_planner::IMPROVED_LABEL;
use dwa_render::offscreen::{fit_camera, save_png, Offscreen};
use dwa_render::{Camera, Scene};

use super::App;

/// Writes `bytes` atomically, with a one-line error naming `path`.
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    dwa_planner::formats::write_atomic(path, bytes).map_err(|error| error.to_string())
}

/// The trace as `run --log` CSV text: a header row, then one row per cycle.
pub fn trace_csv_string(trace: &[CycleRecord]) -> String {
    let mut bytes = Vec::new();
    // Writing into a Vec cannot fail; the io::Result is the writer's general signature.
    if write_trace_csv(&mut bytes, trace).is_err() {
        unreachable!("writing CSV into memory failed");
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Saves the trace (all of it, or the slice the timeline selects) as CSV.
pub fn save_trace_csv(path: &Path, trace: &[CycleRecord]) -> Result<(), String> {
    write_file(path, trace_csv_string(trace).as_bytes())
}

/// A table row for a run of the app (the main run, or compare mode's second run) from its
/// label, parameters and metrics: planner "improved" when every improvement is on,
/// "original" when none is, "mixed" otherwise; β and γ where they are fixed (no fuzzy weights).
pub fn table_row(label: &str, params: &Params, metrics: Metrics) -> ExperimentRow {
    let planner = if params.improvements == Improvements::ALL {
        "improved"
    } else if params.improvements == Improvements::NONE {
        "original"
    } else {
        "mixed"
    };
    let fixed = !params.improvements.fuzzy_weights;
    ExperimentRow {
        label: label.to_string(),
        planner: planner.to_string(),
        beta: fixed.then_some(params.beta),
        gamma: fixed.then_some(params.gamma),
        metrics,
    }
}

/// The row's name in the table: the fixed weights, or the paper's "dynamic weight".
fn row_label(row: &ExperimentRow) -> &str {
    if row.planner == "improved" {
        IMPROVED_LABEL
    } else {
        &row.label
    }
}

/// The metric columns of the CSV, after `label, planner, beta, gamma, outcome`, with the key
/// names of `run --json`.
const METRIC_COLUMNS: [&str; 8] = [
    "steps",
    "time_s",
    "path_length_m",
    "min_clearance_m",
    "mean_speed_mps",
    "mean_abs_dv",
    "accel_sign_changes_per_100",
    "total_turn_rad",
];

/// The experiment table as CSV: one header row and one row per run, every metric in full
/// precision (shortest round-trip form), β and γ empty where they are not fixed.
pub fn experiment_csv(rows: &[ExperimentRow]) -> String {
    let mut text = String::from("label,planner,beta,gamma,outcome");
    for column in METRIC_COLUMNS {
        text.push(',');
        text.push_str(column);
    }
    text.push('\n');
    for row in rows {
        let m = &row.metrics;
        let optional = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
        let fields = [
            csv_field(row_label(row)),
            csv_field(&row.planner),
            optional(row.beta),
            optional(row.gamma),
            m.outcome_name().to_string(),
            m.steps.to_string(),
            m.time_s.to_string(),
            m.path_length_m.to_string(),
            m.min_clearance_m.to_string(),
            m.mean_speed_mps.to_string(),
            m.mean_abs_dv.to_string(),
            m.accel_sign_changes_per_100.to_string(),
            m.total_turn_rad.to_string(),
        ];
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// One Markdown table cell: pipes escaped, line breaks as spaces.
fn md_cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The experiment table as Markdown, in the layout of the paper's Tables 5–6 (minimum safe
/// distance, time steps, path length; "/" for runs that did not reach the goal) plus the
/// outcome and the smoothness figures, under a `title` heading.
pub fn experiment_markdown(title: &str, rows: &[ExperimentRow]) -> String {
    let mut text = format!("### {}\n\n", md_cell(title));
    text.push_str(
        "| Weights | Minimum Safe Distance/m | Time Steps/n | Path Length/m | Outcome | \
         Mean speed/(m/s) | Mean abs Δv/(m/s) | Accel. sign changes/100 | Total turn/rad |\n",
    );
    text.push_str("|---|---:|---:|---:|---|---:|---:|---:|---:|\n");
    for row in rows {
        let m = &row.metrics;
        let reached = m.outcome == Some(dwa_planner::Outcome::Reached);
        let or_slash = |text: String| if reached { text } else { "/".to_string() };
        let cells = [
            md_cell(row_label(row)),
            or_slash(format!("{:.5}", m.min_clearance_m)),
            or_slash(m.steps.to_string()),
            or_slash(format!("{:.2}", m.path_length_m)),
            m.outcome_name().to_string(),
            format!("{:.3}", m.mean_speed_mps),
            format!("{:.4}", m.mean_abs_dv),
            format!("{:.2}", m.accel_sign_changes_per_100),
            format!("{:.3}", m.total_turn_rad),
        ];
        text.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    text
}

/// Saves the experiment table, as Markdown for `.md` / `.markdown` and as CSV otherwise.
pub fn save_experiment_table(
    path: &Path,
    title: &str,
    rows: &[ExperimentRow],
) -> Result<(), String> {
    let markdown = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("md") || e.eq_ignore_ascii_case("markdown"));
    let text = if markdown {
        experiment_markdown(title, rows)
    } else {
        experiment_csv(rows)
    };
    write_file(path, text.as_bytes())
}

/// Saves the fuzzy system as a fuzzylite `.fll` file.
pub fn save_fuzzy_fll(path: &Path, fuzzy: &FuzzySystem) -> Result<(), String> {
    write_file(path, fuzzy.to_fll_string().as_bytes())
}

/// The canvas's framing: its camera and its size in points, as laid out last frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanvasFrame {
    /// The canvas camera (points per metre).
    pub camera: Camera,
    /// The canvas size in points, `[width, height]`.
    pub size_pt: [f32; 2],
}

/// An image size and the camera to render a canvas frame at it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanvasPixels {
    pub width_px: u32,
    pub height_px: u32,
    /// The canvas camera scaled to pixels.
    pub camera: Camera,
}

/// The pixel size and camera that show `frame` at `pixels_per_point`: the same world
/// rectangle, `pixels_per_point` times as many pixels as points.
pub fn canvas_pixels(frame: &CanvasFrame, pixels_per_point: f32) -> Result<CanvasPixels, String> {
    let ppp = if pixels_per_point.is_finite() && pixels_per_point > 0.0 {
        pixels_per_point
    } else {
        1.0
    };
    let [w, h] = frame.size_pt;
    let (w_px, h_px) = ((w * ppp).round(), (h * ppp).round());
    if !(w_px >= 1.0 && h_px >= 1.0 && w_px <= 16384.0 && h_px <= 16384.0) {
        return Err(format!("the canvas is {w} × {h} points; nothing to export"));
    }
    Ok(CanvasPixels {
        width_px: w_px as u32,
        height_px: h_px as u32,
        camera: Camera {
            center_m: frame.camera.center_m,
            pixels_per_m: frame.camera.pixels_per_m * f64::from(ppp),
        },
    })
}

/// Renders `scene` (the canvas's [`super::canvas::Canvas::scene`]) into a PNG at `path`:
/// framed as the canvas shows it when `frame` is given (at `pixels_per_point`), else the
/// whole map fitted into `fallback_px` pixels.
pub fn save_canvas_png(
    path: &Path,
    scene: &Scene,
    frame: Option<&CanvasFrame>,
    pixels_per_point: f32,
    fallback_px: [u32; 2],
) -> Result<(), String> {
    let pixels = match frame {
        Some(frame) => canvas_pixels(frame, pixels_per_point)?,
        None => {
            let [width_px, height_px] = fallback_px;
            CanvasPixels {
                width_px,
                height_px,
                camera: fit_camera(scene, width_px, height_px),
            }
        }
    };
    let mut offscreen = Offscreen::new().map_err(|error| error.to_string())?;
    let image = offscreen
        .render(scene, &pixels.camera, pixels.width_px, pixels.height_px)
        .map_err(|error| error.to_string())?;
    save_png(&image, path).map_err(|error| error.to_string())
}

/// Renders the whole window of `app` offscreen at `width_px × height_px` and
/// `pixels_per_point` into a PNG at `path`. Playback is paused while the frames render, so
/// the picture shows the run as it stands.
pub fn save_window_png(
    path: &Path,
    app: &mut App,
    width_px: u32,
    height_px: u32,
    pixels_per_point: f32,
) -> Result<(), String> {
    let playing = std::mem::replace(&mut app.state.playback.playing, false);
    let image = super::render_app_ui(app, width_px, height_px, pixels_per_point, 3);
    app.state.playback.playing = playing;
    save_png(&image?, path).map_err(|error| error.to_string())
}

/// The exports the app's Export menu offers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportKind {
    /// The per-cycle trace (CSV).
    Trace,
    /// The run table of the main run (and compare mode's run), CSV or Markdown.
    Table,
    /// The canvas as shown (PNG).
    Canvas,
    /// The whole window (PNG).
    Window,
    /// The fuzzy system (fuzzylite .fll).
    Fuzzy,
}

impl ExportKind {
    /// Every kind, in menu order.
    pub const ALL: [ExportKind; 5] = [
        ExportKind::Trace,
        ExportKind::Table,
        ExportKind::Canvas,
        ExportKind::Window,
        ExportKind::Fuzzy,
    ];

    /// The menu entry and dialog title.
    pub fn title(self) -> &'static str {
        match self {
            ExportKind::Trace => "Export trace (CSV)",
            ExportKind::Table => "Export run table (CSV or Markdown)",
            ExportKind::Canvas => "Export canvas (PNG)",
            ExportKind::Window => "Export window (PNG)",
            ExportKind::Fuzzy => "Export fuzzy system (.fll)",
        }
    }

    /// The file name the dialog proposes.
    pub fn default_name(self) -> &'static str {
        match self {
            ExportKind::Trace => "run.csv",
            ExportKind::Table => "runs.md",
            ExportKind::Canvas => "canvas.png",
            ExportKind::Window => "window.png",
            ExportKind::Fuzzy => "fuzzy.fll",
        }
    }

    /// The extensions the dialog lists.
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            ExportKind::Trace => &["csv"],
            ExportKind::Table => &["csv", "md", "markdown"],
            ExportKind::Canvas | ExportKind::Window => &["png"],
            ExportKind::Fuzzy => &["fll"],
        }
    }
}

/// Runs the export `kind` of `app` to `path` and reports the result as a notice.
/// `window_px` and `pixels_per_point` are the window's, for the PNGs.
pub fn export_from_app(
    app: &mut App,
    kind: ExportKind,
    path: &Path,
    window_px: [u32; 2],
    pixels_per_point: f32,
) {
    let result = match kind {
        ExportKind::Trace => save_trace_csv(path, app.state.run.trace()),
        ExportKind::Table => {
            let main = super::compare::main_label(app.state.run.params());
            let mut rows = vec![table_row(
                &main,
                app.state.run.params(),
                app.state.run.metrics(),
            )];
            if let Some(other) = &app.state.compare.run {
                rows.push(table_row(
                    &app.state.compare.label(),
                    other.params(),
                    other.metrics(),
                ));
            }
            save_experiment_table(path, &app.state.map.name, &rows)
        }
        ExportKind::Canvas => {
            let frame = app.canvas.rect.map(|rect| CanvasFrame {
                camera: app.canvas.camera,
                size_pt: [rect.width(), rect.height()],
            });
            let scene = app.canvas.scene(&app.state);
            save_canvas_png(path, &scene, frame.as_ref(), pixels_per_point, [1280, 960])
        }
        ExportKind::Window => {
            let [width_px, height_px] = window_px;
            save_window_png(path, app, width_px, height_px, pixels_per_point)
        }
        ExportKind::Fuzzy => save_fuzzy_fll(path, &app.state.fuzzy),
    };
    match result {
        Ok(()) => app
            .state
            .notices
            .info(format!("exported {}", path.display())),
        Err(message) => app.state.notices.error(format!("export failed: {message}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dwa_planner::{builtin_map1, Outcome, Run};
    use std::path::PathBuf;

    /// A fresh temp folder for one test.
    fn temp_dir(label: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("dwa-export-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    fn run_of(cycles: usize) -> Run {
        let mut run = Run::new(
            &builtin_map1(),
            Params::paper_improved(),
            FuzzySystem::paper(),
        )
        .expect("paper parameters are valid");
        run.set_capture_candidates(true);
        for _ in 0..cycles {
            run.step();
        }
        run
    }

    fn metrics(outcome: Outcome, steps: usize) -> Metrics {
        Metrics {
            outcome: Some(outcome),
            steps,
            time_s: steps as f64 * 0.1,
            path_length_m: 14.123456,
            min_clearance_m: 0.1234567,
            mean_speed_mps: 0.5,
            mean_abs_dv: 0.01,
            accel_sign_changes_per_100: 3.25,
            total_turn_rad: 2.5,
            recoveries: 0,
            replans: 0,
            min_mover_clearance_m: None,
        }
    }

    fn rows() -> Vec<ExperimentRow> {
        vec![
            ExperimentRow {
                label: "β = 0.8, γ = 0.3".into(),
                planner: "original".into(),
                beta: Some(0.8),
                gamma: Some(0.3),
                metrics: metrics(Outcome::Collided, 40),
            },
            ExperimentRow {
                label: "improved".into(),
                planner: "improved".into(),
                beta: None,
                gamma: None,
                metrics: metrics(Outcome::Reached, 187),
            },
        ]
    }

    #[test]
    fn trace_csv_has_one_row_per_cycle_matching_the_trace() {
        let run = run_of(25);
        let trace = run.trace();
        assert_eq!(trace.len(), 25);
        let dir = temp_dir("trace");
        let path = dir.join("run.csv");
        save_trace_csv(&path, trace).expect("saves");
        let text = std::fs::read_to_string(&path).expect("read");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines.len(),
            1 + trace.len(),
            "a header and one row per cycle"
        );
        let header: Vec<&str> = lines[0].split(',').collect();
        let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
        let rules = header.iter().filter(|h| h.starts_with("rule_")).count();
        assert_eq!(rules, trace[0].rule_strengths.len());
        for (record, line) in trace.iter().zip(&lines[1..]) {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), header.len());
            let value = |name: &str| cells[column(name)].parse::<f64>().expect("number");
            assert_eq!(value("time_s"), record.time_s);
            assert_eq!(value("x_m"), record.pose.x);
            assert_eq!(value("omega_radps"), record.twist.omega_radps);
            assert_eq!(value("beta"), record.weights.beta);
        }
        // The very bytes of `run --log`.
        assert_eq!(text, trace_csv_string(trace));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn experiment_csv_quotes_labels_and_keeps_full_precision() {
        let text = experiment_csv(&rows());
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[0].starts_with("label,planner,beta,gamma,outcome,steps,time_s"));
        assert!(
            lines[1].starts_with("\"β = 0.8, γ = 0.3\",original,0.8,0.3,collided,40,"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2].starts_with(&format!("{IMPROVED_LABEL},improved,,,reached,187,")),
            "{}",
            lines[2]
        );
        assert!(
            lines[2].contains(",0.1234567,"),
            "full precision: {}",
            lines[2]
        );
        let columns = lines[0].split(',').count();
        assert_eq!(lines[2].split(',').count(), columns);
    }

    #[test]
    fn experiment_markdown_shows_failures_as_slashes() {
        let text = experiment_markdown("Map 1 | dense", &rows());
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "### Map 1 \\| dense");
        let collided = lines.iter().find(|l| l.contains("β = 0.8")).expect("row");
        assert!(
            collided.starts_with("| β = 0.8, γ = 0.3 | / | / | / | collided |"),
            "{collided}"
        );
        let reached = lines
            .iter()
            .find(|l| l.contains(IMPROVED_LABEL))
            .expect("row");
        assert!(
            reached.contains("| 0.12346 | 187 | 14.12 | reached |"),
            "{reached}"
        );
        let cells = |line: &str| line.matches('|').count();
        assert_eq!(
            cells(collided),
            cells(lines[2]),
            "as many cells as the header"
        );
    }

    #[test]
    fn table_rows_of_app_runs_name_the_planner_and_fixed_weights() {
        let improved = table_row(
            "improved",
            &Params::paper_improved(),
            metrics(Outcome::Reached, 9),
        );
        assert_eq!(improved.planner, "improved");
        assert_eq!((improved.beta, improved.gamma), (None, None));
        let original = table_row(
            "orig",
            &Params::paper_original(1.2, 1.3),
            metrics(Outcome::Stuck, 9),
        );
        assert_eq!(original.planner, "original");
        assert_eq!((original.beta, original.gamma), (Some(1.2), Some(1.3)));
        let mut params = Params::paper_original(0.5, 0.3);
        params.improvements.goal_term = true;
        assert_eq!(
            table_row("m", &params, metrics(Outcome::Timeout, 1)).planner,
            "mixed"
        );
    }

    #[test]
    fn experiment_table_format_follows_the_extension() {
        let dir = temp_dir("table");
        save_experiment_table(&dir.join("t.md"), "T", &rows()).expect("md");
        save_experiment_table(&dir.join("t.csv"), "T", &rows()).expect("csv");
        let md = std::fs::read_to_string(dir.join("t.md")).expect("read");
        let csv = std::fs::read_to_string(dir.join("t.csv")).expect("read");
        assert_eq!(md, experiment_markdown("T", &rows()));
        assert_eq!(csv, experiment_csv(&rows()));
        let error = save_experiment_table(&dir.join("no/such/dir/t.csv"), "T", &rows())
            .expect_err("no folder");
        assert!(error.contains("t.csv"), "{error}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn fll_file_parses_back_to_the_same_system() {
        let dir = temp_dir("fll");
        let path = dir.join("paper.fll");
        let paper = FuzzySystem::paper();
        save_fuzzy_fll(&path, &paper).expect("saves");
        let text = std::fs::read_to_string(&path).expect("read");
        let back = FuzzySystem::from_fll_str(&text).expect("parses");
        assert_eq!(back, paper);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn exports_from_the_app_write_files_and_leave_notices() {
        let dir = temp_dir("from-app");
        let mut app = crate::app::build_app(&crate::app::AppOptions::default(), None);
        for _ in 0..5 {
            app.state.step_once();
        }
        for kind in ExportKind::ALL {
            let path = dir.join(kind.default_name());
            let before = app.state.notices.items().len();
            export_from_app(&mut app, kind, &path, [800, 600], 1.0);
            assert!(path.is_file(), "{kind:?}");
            assert_eq!(app.state.notices.items().len(), before + 1);
            assert!(!app.state.notices.has_error(), "{kind:?}");
        }
        let window = image::open(dir.join("window.png")).expect("png").to_rgba8();
        assert_eq!(window.dimensions(), (800, 600));
        let trace = std::fs::read_to_string(dir.join("run.csv")).expect("read");
        assert_eq!(trace.lines().count(), 1 + app.state.run.trace().len());
        let table = std::fs::read_to_string(dir.join("runs.md")).expect("read");
        assert!(table.contains(IMPROVED_LABEL), "{table}");
        export_from_app(
            &mut app,
            ExportKind::Trace,
            &dir.join("no/dir/x.csv"),
            [1, 1],
            1.0,
        );
        assert!(app.state.notices.has_error());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn canvas_pixels_scale_the_framing() {
        let frame = CanvasFrame {
            camera: Camera::new([6.0, 6.0], 40.0),
            size_pt: [300.0, 200.5],
        };
        let pixels = canvas_pixels(&frame, 2.0).expect("fits");
        assert_eq!((pixels.width_px, pixels.height_px), (600, 401));
        assert_eq!(pixels.camera.center_m.to_array(), [6.0, 6.0]);
        assert_eq!(pixels.camera.pixels_per_m, 80.0);
        let empty = CanvasFrame {
            size_pt: [0.0, 10.0],
            ..frame
        };
        assert!(canvas_pixels(&empty, 1.0).is_err());
    }

    #[test]
    fn canvas_and_window_png_exports_render_images() {
        let dir = temp_dir("png");
        let run = run_of(10);
        let scene = crate::app::scene_from_run::scene_from_run(
            &run,
            &crate::app::scene_from_run::SceneOptions::default(),
        );
        let frame = CanvasFrame {
            camera: Camera::new([6.0, 6.0], 10.0),
            size_pt: [160.0, 90.0],
        };
        let canvas = dir.join("canvas.png");
        save_canvas_png(&canvas, &scene, Some(&frame), 1.5, [1, 1]).expect("canvas png");
        let image = image::open(&canvas).expect("a PNG").to_rgba8();
        assert_eq!(image.dimensions(), (240, 135));
        let first = *image.get_pixel(0, 0);
        assert!(image.pixels().any(|p| *p != first), "the map is drawn");

        let fitted = dir.join("fitted.png");
        save_canvas_png(&fitted, &scene, None, 1.0, [64, 48]).expect("fitted png");
        assert_eq!(
            image::open(&fitted).expect("png").to_rgba8().dimensions(),
            (64, 48)
        );

        let mut app = crate::app::build_app(&crate::app::AppOptions::default(), None);
        app.deterministic = true;
        app.state.playback.playing = true;
        let window = dir.join("window.png");
        save_window_png(&window, &mut app, 480, 320, 1.0).expect("window png");
        assert!(app.state.playback.playing, "playback state restored");
        let image = image::open(&window).expect("png").to_rgba8();
        assert_eq!(image.dimensions(), (480, 320));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
