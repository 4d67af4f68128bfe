//! Moving obstacles in the app and its renders: the canvas draws each mover where it is, and
//! in predict mode where the planner expects it along the chosen trajectory; compare mode
//! runs static beside predict; the app's runs take the map's movers.

use dwa_planner::MoverPlanning;
use dwa_studio::app::compare::CompareWith;
use dwa_studio::app::scene_from_run::MOVER_COLOR;
use egui_kittest::kittest::Queryable;

use super::cli::{dwa, stderr, test_dir};
use super::common::app::{harness, map1_app};

/// Pixels whose colour is the mover's (outlines, within antialiasing) and pixels of the
/// faint prediction tint (pink over the light background).
fn mover_pixels(path: &std::path::Path) -> (usize, usize) {
    let image = image::open(path).expect("a PNG").to_rgb8();
    let [mr, mg, mb] = [
        MOVER_COLOR[0] as i32,
        MOVER_COLOR[1] as i32,
        MOVER_COLOR[2] as i32,
    ];
    let mut solid = 0;
    let mut faint = 0;
    for p in image.pixels() {
        let [r, g, b] = [p.0[0] as i32, p.0[1] as i32, p.0[2] as i32];
        if (r - mr).abs() < 20 && (g - mg).abs() < 20 && (b - mb).abs() < 20 {
            solid += 1;
        } else if r > 200 && g < r - 25 && b > g + 10 && b < r {
            faint += 1;
        }
    }
    (solid, faint)
}

#[test]
fn renders_show_the_movers_and_only_predict_shows_their_predictions() {
    let dir = test_dir("movers-render");
    let mut counts = Vec::new();
    for mode in ["predict", "static"] {
        let out = dir.join(format!("{mode}.png"));
        let output = dwa(&[
            "render",
            "--map",
            "maps/crossing.ron",
            "--steps",
            "40",
            "--movers",
            mode,
            "--width",
            "512",
            "--height",
            "512",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
        counts.push(mover_pixels(&out));
    }
    let ((solid_predict, faint_predict), (solid_static, faint_static)) = (counts[0], counts[1]);
    assert!(solid_predict > 100 && solid_static > 100, "{counts:?}");
    assert!(faint_predict > 5 * faint_static.max(20), "{counts:?}");
}

#[test]
fn the_apps_runs_take_the_maps_movers_and_compare_static_with_predict() {
    let mut app = map1_app();
    let map = dwa_planner::load_map(std::path::Path::new("maps/crossing.ron")).unwrap();
    let movers = map.movers.len();
    assert!(movers > 0);
    app.state.install_map(map, None);
    assert_eq!(app.state.run.movers().len(), movers);
    let mut h = harness(app);
    h.run();
    h.get_by_label("Compare").click();
    h.run();
    h.get_by_label("static vs predict").click();
    h.run();
    let state = &h.state().state;
    assert_eq!(state.compare.with, CompareWith::OtherMovers);
    let other = state.compare.run.as_ref().expect("the second run");
    assert_eq!(state.run.params().movers, MoverPlanning::Predict);
    assert_eq!(other.params().movers, MoverPlanning::Static);
    assert_eq!(other.movers().len(), movers);
    assert_eq!(state.compare.label(), "movers static");
}
