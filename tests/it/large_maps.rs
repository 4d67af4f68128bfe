//! A building-sized ROS map in the app: the 600 × 600 office floor opens fitted to the canvas,
//! and a guided run on it stays visible at that zoom (about one pixel a cell): the path, the
//! candidates and the robot are drawn at their minimum on-screen widths.

use std::path::PathBuf;

use dwa_render::palette::ROBOT_A;
use dwa_studio::app::scene_from_run::PATH_COLOR;
use dwa_studio::app::{build_app, AppOptions};

use crate::common::app::harness;
use crate::common::gpu;

fn office_app() -> dwa_studio::app::App {
    let options = AppOptions {
        map: Some(PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/maps/office.yaml"
        ))),
        start: Some([2.0, 5.0, 0.0]),
        goal: Some([27.5, 27.5]),
        play: false,
    };
    let mut app = build_app(&options, None);
    app.deterministic = true;
    app
}

#[test]
fn the_office_ros_map_opens_fitted_and_its_guided_run_stays_visible() {
    let mut app = office_app();
    assert!(
        !app.state.notices.has_error(),
        "{:?}",
        app.state.notices.items()
    );
    let grid = app.state.map.grid.clone();
    assert_eq!((grid.width(), grid.height()), (600, 600));
    app.state.set_params(dwa_planner::Params {
        guided: true,
        ..dwa_planner::Params::paper_improved()
    });
    for _ in 0..30 {
        app.state.step_once();
    }
    let mut harness = harness(app);
    harness.run();
    let app = harness.state();

    // Fitted: both corners of the map are on the canvas, and the map fills it along one axis.
    let rect = app.canvas.rect.expect("the canvas was laid out");
    let size = [rect.width(), rect.height()];
    let corner = |m: [f64; 2]| app.canvas.camera.screen_point(m, size);
    let (low, high) = (corner(grid.origin_m()), corner(grid.max_corner_m()));
    for p in [low, high] {
        assert!(
            p.x >= 0.0 && p.x <= size[0] && p.y >= 0.0 && p.y <= size[1],
            "a map corner at {p:?} is off the {size:?} canvas"
        );
    }
    let (map_w, map_h) = ((high.x - low.x).abs(), (high.y - low.y).abs());
    assert!(
        map_w >= 0.8 * size[0] || map_h >= 0.8 * size[1],
        "the map covers {map_w} × {map_h} of a {size:?} canvas"
    );

    // What the canvas drew, rendered through its own camera.
    let scene = app.canvas.last_scene().expect("the canvas built a scene");
    assert!(!scene.candidates.is_empty(), "no candidates in the scene");
    assert!(
        scene.trails.iter().any(|t| t.color == PATH_COLOR),
        "no global path in the scene"
    );
    let (w, h) = (size[0].round() as u32, size[1].round() as u32);
    let img = gpu::offscreen()
        .render(scene, &app.canvas.camera, w, h)
        .expect("render");
    if let Some(out) = std::env::var_os("DWA_RENDER_OFFICE") {
        dwa_render::offscreen::save_png(&img, std::path::Path::new(&out)).expect("save");
    }
    let count = |wanted: &dyn Fn([u8; 4]) -> bool| img.pixels().filter(|p| wanted(p.0)).count();
    // The path: bluish pixels (blended over the floor), far more than its cells alone would
    // give at a pixel a cell.
    let path = count(&|c| c[2] > 180 && c[0] < 170 && c[2] > c[0] + 40);
    assert!(path > 400, "{path} path pixels");
    // The robot: its 0.2 m disc would be about three pixels in radius at this zoom; its
    // marker's minimum on-screen radius draws it larger than that.
    let near = |c: [u8; 4], want: [u8; 4]| (0..3).all(|i| c[i].abs_diff(want[i]) <= 30);
    let robot = count(&|c| near(c, ROBOT_A));
    let true_size_px = std::f64::consts::PI * (0.2 * app.canvas.camera.pixels_per_m).powi(2);
    assert!(
        robot as f64 > 1.3 * true_size_px,
        "{robot} robot pixels, {true_size_px:.0} for the disc at its true size"
    );
    // The candidates fan out from the robot: green to red pixels that are neither floor nor
    // wall nor path.
    let candidates = count(&|c| (c[0] > 150 || c[1] > 150) && c[2] < 110);
    assert!(candidates > 50, "{candidates} candidate pixels");
}
