//! Compare mode through the whole app window with egui_kittest: the toggle starts
//! the original planner (Eq. 6) with the chosen β, γ beside the improved one, Step and Reset
//! drive both in lockstep, painted cells reach both planners, and the Run table lists both.

use dwa_planner::{Improvements, Params};
use dwa_studio::app::App;
use dwa_studio::ui::widgets::fmt_num;
use egui::{Event, Key, Modifiers};
use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::Harness;

use crate::common::app as app_harness;

use app_harness::{empty_app, harness, map1_app, press, snapshot_harness};

/// Clicks the toolbar's Compare toggle.
fn toggle_compare(h: &mut Harness<'_, App>) {
    h.get_by_label("Compare").click();
    h.run();
}

#[test]
fn compare_toggle_starts_the_original_planner_with_the_chosen_weights() {
    let mut h = harness(map1_app());
    h.run();
    assert!(h.state().state.compare.run.is_none(), "off at start");
    toggle_compare(&mut h);
    {
        let state = &h.state().state;
        let other = state.compare.run.as_ref().expect("compare run started");
        assert_eq!(
            other.params(),
            &Params::paper_original(1.2, 1.3),
            "defaults"
        );
        assert_eq!(state.run.params().improvements, Improvements::ALL);
        assert_eq!(other.start(), state.run.start(), "same map, same start");
        assert_eq!(other.goal(), state.run.goal());
    }
    // A paper pair from the quick buttons restarts the original planner with it.
    h.state_mut().state.step_once();
    h.get_by_label("0.8, 0.3").click();
    h.run();
    {
        let state = &h.state().state;
        let other = state.compare.run.as_ref().expect("compare run");
        assert_eq!(other.params(), &Params::paper_original(0.8, 0.3));
        assert_eq!(other.params().improvements, Improvements::NONE);
        assert_eq!((state.run.steps(), other.steps()), (0, 0), "both restarted");
    }
    // Off again: the second run goes away.
    toggle_compare(&mut h);
    assert!(h.state().state.compare.run.is_none());
}

#[test]
fn step_reset_and_play_drive_both_runs_in_lockstep() {
    let mut h = harness(empty_app());
    h.run();
    toggle_compare(&mut h);
    h.get_by_label("Step").click();
    h.run();
    let steps = |h: &Harness<'_, App>| {
        let s = &h.state().state;
        let other = s.compare.run.as_ref().expect("compare run");
        (s.run.steps(), other.steps(), other.trace().len())
    };
    assert_eq!(steps(&h), (1, 1, 1), "Step: exactly one cycle each");
    h.key_press(Key::ArrowRight);
    h.run();
    assert_eq!(steps(&h), (2, 2, 2));
    h.get_by_label("Reset").click();
    h.run();
    assert_eq!(steps(&h), (0, 0, 0), "Reset restarts both");
    h.get_by_label("Play").click();
    h.run_steps(30);
    h.get_by_label("Pause").click();
    h.run();
    let (a, b, _) = steps(&h);
    assert!(a >= 3, "played {a} cycles");
    assert_eq!(a, b, "playback keeps both runs at the same cycle");

    // Changing the planner's parameters restarts both.
    let mut params = h.state().state.params.clone();
    params.v_max_mps = 0.8;
    h.state_mut().state.set_params(params);
    h.run();
    assert_eq!(steps(&h), (0, 0, 0));
    let other = h.state().state.compare.run.as_ref().expect("compare run");
    assert_eq!(other.params().v_max_mps, 0.8, "the same robot in both runs");
    assert_eq!(other.params().improvements, Improvements::NONE);
}

#[test]
fn painted_cells_reach_both_runs_and_undo_removes_them_from_both() {
    let mut h = harness(empty_app());
    h.run();
    toggle_compare(&mut h);
    h.get_by_label("Step").click();
    h.run();
    let grid = h.state().state.map.grid.clone();
    let pa = h
        .state()
        .canvas
        .screen_from_world(grid.cell_center_m(10, 12))
        .expect("laid out");
    let pb = h
        .state()
        .canvas
        .screen_from_world(grid.cell_center_m(13, 12))
        .expect("laid out");
    h.event(Event::PointerMoved(pa));
    press(&h, pa, true);
    h.step();
    for t in [0.25f32, 0.5, 0.75, 1.0] {
        h.event(Event::PointerMoved(pa + (pb - pa) * t));
        h.step();
    }
    press(&h, pb, false);
    h.run();
    {
        let state = &h.state().state;
        let other = state.compare.run.as_ref().expect("compare run");
        for ix in 10..=13 {
            assert!(
                state.run.known_grid().is_obstacle(ix, 12),
                "main ({ix}, 12)"
            );
            assert!(
                other.known_grid().is_obstacle(ix, 12),
                "original ({ix}, 12)"
            );
        }
        assert_eq!(other.known_grid().obstacle_count(), 4, "only the stroke");
        assert_eq!(other.steps(), 1, "painting keeps the compare run going");
        // Its distance field follows the edit as if built afresh.
        let fresh = dwa_planner::DistanceField::new(other.known_grid());
        for &(x, y) in &[(5.2, 6.1), (6.0, 6.3), (1.0, 1.0)] {
            assert!((other.field().distance_m(x, y) - fresh.distance_m(x, y)).abs() < 1e-9);
        }
    }
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    let other = h.state().state.compare.run.as_ref().expect("compare run");
    assert_eq!(
        other.known_grid().obstacle_count(),
        0,
        "undo reaches it too"
    );
}

#[test]
fn the_run_table_lists_both_planners_and_follows_the_cycles() {
    let mut h = harness(map1_app());
    h.run();
    assert!(h.query_by_label("original β 1.2 γ 1.3").is_none());
    toggle_compare(&mut h);
    for _ in 0..40 {
        h.state_mut().state.step_once();
    }
    h.run();
    // The names head the table's columns (and label the plots and the canvas legend).
    assert!(h.query_all_by_label("improved").count() >= 2);
    assert!(h.query_all_by_label("original β 1.2 γ 1.3").count() >= 2);
    let values = |h: &Harness<'_, App>| {
        let s = &h.state().state;
        let other = s.compare.run.as_ref().expect("compare run").metrics();
        let main = s.run.metrics();
        [
            fmt_num(main.path_length_m, 2),
            fmt_num(other.path_length_m, 2),
        ]
    };
    let before = values(&h);
    assert_ne!(before[0], before[1], "the planners drive differently");
    for text in &before {
        assert!(h.query_by_label(text).is_some(), "path length {text} shown");
    }
    // Live: ten more cycles change both columns.
    for _ in 0..10 {
        h.state_mut().state.step_once();
    }
    h.run();
    let after = values(&h);
    for (text, old) in after.iter().zip(&before) {
        assert_ne!(text, old);
        assert!(h.query_by_label(text).is_some(), "path length {text} shown");
    }
}

#[test]
fn offscreen_window_shows_both_robots_in_their_colours() {
    let mut app = map1_app();
    app.state.set_compare(true);
    for _ in 0..150 {
        app.state.step_once();
    }
    let image = dwa_studio::app::render_app_ui(&mut app, 1280, 800, 1.0, 3).expect("offscreen ui");
    let out = std::env::temp_dir().join("dwa-compare-window.png");
    image.save(&out).expect("write the window image");
    let near = |pose: dwa_planner::Pose, color: [u8; 4]| {
        let p = app
            .canvas
            .screen_from_world([pose.x, pose.y])
            .expect("laid out");
        let px = image.get_pixel(p.x as u32, p.y as u32).0;
        px.iter()
            .zip(color)
            .take(3)
            .all(|(a, b)| (i32::from(*a) - i32::from(b)).abs() <= 40)
    };
    let main = app.state.run.pose();
    let other = app.state.compare.run.as_ref().expect("compare run").pose();
    assert!(
        (main.x - other.x).hypot(main.y - other.y) > 0.5,
        "the robots are apart after 150 cycles"
    );
    assert!(near(main, dwa_render::palette::ROBOT_A), "main robot");
    assert!(near(other, dwa_render::palette::ROBOT_B), "original robot");
}

#[test]
fn compare_window_snapshot() {
    let mut app = map1_app();
    app.state.set_compare_weights(0.8, 0.3);
    app.state.set_compare(true);
    for _ in 0..60 {
        app.state.step_once();
    }
    let mut h = snapshot_harness(app);
    h.run();
    h.snapshot("compare_window");
}

#[test]
fn a_new_map_restarts_both_runs_on_it() {
    let mut h = harness(map1_app());
    h.run();
    toggle_compare(&mut h);
    for _ in 0..5 {
        h.state_mut().state.step_once();
    }
    h.get_by_label("Clear obstacles").click();
    h.run();
    let state = &h.state().state;
    let other = state.compare.run.as_ref().expect("compare run");
    assert_eq!((state.run.steps(), other.steps()), (0, 0));
    assert_eq!(other.known_grid().obstacle_count(), 0, "the cleared map");
    assert_eq!(other.params(), &Params::paper_original(1.2, 1.3));
}

#[test]
fn the_timeline_scrubs_both_runs_to_the_end_of_the_longer_one() {
    let mut h = harness(empty_app());
    h.run();
    toggle_compare(&mut h);
    let mut cycles = 0;
    while !h.state().state.finished() && cycles < 3000 {
        h.state_mut().state.step_once();
        cycles += 1;
    }
    h.run();
    let (main_len, other_len) = {
        let s = &h.state().state;
        let other = s.compare.run.as_ref().expect("compare run");
        assert!(s.run.outcome().is_some() && other.outcome().is_some());
        (s.run.trace().len(), other.trace().len())
    };
    assert_ne!(main_len, other_len, "the planners take different times");
    let longer = main_len.max(other_len);
    // Leaving Live selects the newest cycle of the longer run.
    h.get_by_label("Live").click();
    h.run();
    assert_eq!(h.state().state.selected_cycle, Some(longer - 1));
    let robots = |h: &mut Harness<'_, App>| {
        let app = h.state_mut();
        let scene = app.canvas.scene(&app.state);
        assert_eq!(scene.robots.len(), 2, "two robots");
        assert_eq!(scene.trails.len(), 2, "two trails");
        [
            scene.robots[0].position_m.to_array(),
            scene.robots[1].position_m.to_array(),
        ]
    };
    let at = |pose: dwa_planner::Pose| [pose.x as f32, pose.y as f32];
    let [a, b] = robots(&mut h);
    {
        let s = &h.state().state;
        let other = s.compare.run.as_ref().expect("compare run");
        let shorter_last = main_len.min(other_len) - 1;
        let (main_i, other_i) = if main_len > other_len {
            (longer - 1, shorter_last)
        } else {
            (shorter_last, longer - 1)
        };
        assert_eq!(a, at(s.run.trace()[main_i].pose));
        assert_eq!(b, at(other.trace()[other_i].pose));
    }
    // The first cycle: both robots at the start.
    h.get_by_label("«").click();
    h.run();
    assert_eq!(h.state().state.selected_cycle, Some(0));
    let [a, b] = robots(&mut h);
    let start = h.state().state.map.start;
    assert_eq!(a, at(start));
    assert_eq!(b, at(start));
}

#[test]
fn the_compare_toggle_explains_the_mode_in_the_papers_terms() {
    let mut h = harness(map1_app());
    h.run();
    h.get_by_label("Compare").hover();
    // Tooltips wait for the pointer to rest.
    h.run_steps(60);
    let tip = h.get_by_label_contains("original DWA (Eq. 6");
    // A label's text is its accesskit value.
    let node = tip.accesskit_node();
    let text = node.value().or(node.label()).unwrap_or_default();
    for term in ["fixed β, γ", "Eq. 9", "fuzzy β, γ, θ", "Table 5"] {
        assert!(text.contains(term), "the tooltip names {term}: {text}");
    }
}

#[test]
fn local_vs_guided_is_one_click_and_flips_only_the_global_path() {
    let mut h = harness(map1_app());
    h.run();
    toggle_compare(&mut h);
    h.get_by_label("local vs guided").click();
    h.run();
    let state = &h.state().state;
    let other = state.compare.run.as_ref().expect("compare run");
    assert!(!state.run.params().guided);
    assert!(other.params().guided);
    assert_eq!(
        &Params {
            guided: false,
            ..other.params().clone()
        },
        state.run.params(),
        "the same planner otherwise"
    );
    assert_eq!(state.compare.label(), "guided");
    // Both drive in lockstep; the guided one plans a global path.
    h.state_mut().state.step_once();
    h.run();
    let state = &h.state().state;
    let other = state.compare.run.as_ref().expect("compare run");
    assert_eq!((state.run.steps(), other.steps()), (1, 1));
    assert!(other.guide().and_then(|g| g.path()).is_some());
}
