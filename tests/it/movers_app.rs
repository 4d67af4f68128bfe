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

/// A click of the primary button on the canvas at world point `at`.
fn click_world(h: &mut egui_kittest::Harness<'_, dwa_studio::app::App>, at: [f64; 2]) {
    let p = h.state().canvas.screen_from_world(at).expect("laid out");
    h.event(egui::Event::PointerMoved(p));
    super::common::app::press(h, p, true);
    h.step();
    super::common::app::press(h, p, false);
    h.run();
}

#[test]
fn the_movers_tool_places_a_mover_adds_waypoints_drags_them_and_undoes() {
    let mut h = harness(super::common::app::empty_app());
    h.run();
    h.get_by_label("Movers").click();
    h.run();
    click_world(&mut h, [3.0, 6.0]);
    assert_eq!(h.state().state.map.movers.len(), 1);
    let near = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) < 0.05;
    let path = h.state().state.map.movers[0].path.clone();
    assert!(path.len() == 1 && near(path[0], [3.0, 6.0]), "{path:?}");
    click_world(&mut h, [9.0, 6.0]);
    {
        let state = &h.state().state;
        let mover = &state.map.movers[0];
        assert!(
            mover.path.len() == 2 && near(mover.path[1], [9.0, 6.0]),
            "{:?}",
            mover.path
        );
        assert!(
            mover.speed_mps > 0.0,
            "the second waypoint starts it walking"
        );
        assert_eq!(
            state.run.movers(),
            state.map.movers.as_slice(),
            "the run has it"
        );
    }
    // Drag the second waypoint up by 2 m.
    let a = h.state().canvas.screen_from_world([9.0, 6.0]).unwrap();
    let b = h.state().canvas.screen_from_world([9.0, 8.0]).unwrap();
    h.event(egui::Event::PointerMoved(a));
    super::common::app::press(&h, a, true);
    h.step();
    for i in 1..=4 {
        h.event(egui::Event::PointerMoved(a + (b - a) * (i as f32 / 4.0)));
        h.step();
    }
    super::common::app::press(&h, b, false);
    h.run();
    let end = h.state().state.map.movers[0].path[1];
    assert!(
        (end[0] - 9.0).abs() < 0.1 && (end[1] - 8.0).abs() < 0.1,
        "{end:?}"
    );
    // The panel sets its shape: a rectangle.
    h.get_by_label("rectangle shape").scroll_to_me();
    h.run();
    h.get_by_label("rectangle shape").click();
    h.run();
    assert!(matches!(
        h.state().state.map.movers[0].shape,
        dwa_planner::MoverShape::Rect { .. }
    ));
    // Undo walks back: disc, the waypoint's old place, one waypoint, no mover.
    for expected_len in [2, 2, 1, 0] {
        h.get_by_label("Undo").click();
        h.run();
        let movers = &h.state().state.map.movers;
        let len = movers.first().map_or(0, |m| m.path.len());
        assert_eq!(len, expected_len);
    }
    assert!(h.state().state.map.movers.is_empty());
    assert!(h.state().state.run.movers().is_empty());
    // Redo brings the first mover back; Delete removes it (undoable too).
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().state.map.movers.len(), 1);
    h.get_by_label("mover 1").click();
    h.run();
    // The panel's lower rows lie below the tools panel's fold: scroll them in first.
    h.get_by_label("Delete mover").scroll_to_me();
    h.run();
    h.get_by_label("Delete mover").click();
    h.run();
    assert!(
        h.state().state.map.movers.is_empty(),
        "{:?} selected {:?}",
        h.state().state.map.movers,
        h.state().state.editor.selected_mover
    );
}
