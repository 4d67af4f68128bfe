//! Headless UI tests of the whole app window with egui_kittest: playback, stepping, painting
//! on the canvas into the live run, undo, a bad file, and a snapshot of the window
//! (regenerate with `UPDATE_SNAPSHOTS=1 cargo test --test it ui::`).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use dwa_studio::app::{build_app, App, AppOptions};
use egui::{Event, Key, Modifiers};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;

use crate::common::app as app_harness;

use app_harness::{empty_app, harness, map1_app, press, snapshot_harness};

/// A file dropped onto the window, as egui-winit hands it over.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn play_advances_the_run_and_pause_stops_it() {
    let mut h = harness(empty_app());
    h.run();
    assert_eq!(h.state().state.run.steps(), 0);
    h.get_by_label("Play").click();
    // Playing repaints continuously; 60 frames of 1/60 s at ×1 are about ten 0.1 s cycles.
    h.run_steps(60);
    let played = h.state().state.run.steps();
    assert!(played >= 5, "the run advanced only {played} cycles");
    h.get_by_label("Pause").click();
    h.run_steps(2);
    let paused_at = h.state().state.run.steps();
    h.run_steps(30);
    assert_eq!(
        h.state().state.run.steps(),
        paused_at,
        "paused runs stay put"
    );
    h.key_press(Key::Space);
    h.run_steps(30);
    assert!(h.state().state.run.steps() > paused_at, "Space plays again");
}

#[test]
fn step_button_and_right_arrow_advance_exactly_one_cycle_each() {
    let mut h = harness(empty_app());
    h.run();
    h.get_by_label("Step").click();
    h.run();
    assert_eq!(h.state().state.run.steps(), 1);
    assert_eq!(h.state().state.run.trace().len(), 1);
    h.key_press(Key::ArrowRight);
    h.run();
    assert_eq!(h.state().state.run.steps(), 2);
    h.key_press(Key::R);
    h.run();
    assert_eq!(h.state().state.run.steps(), 0, "R resets the run");
}

#[test]
fn painting_on_the_canvas_reaches_the_planner_and_undo_removes_it() {
    let mut h = harness(empty_app());
    h.run();
    // Start a run first: painting must change what the *live* run sees.
    h.get_by_label("Step").click();
    h.run();
    let grid = h.state().state.map.grid.clone();
    let res = grid.resolution_m();
    // Cells (10, 12) to (13, 12): a short wall in the middle of the map.
    let world = |ix: usize| grid.cell_center_m(ix, 12);
    let (a, b) = (world(10), world(13));
    assert!(!h.state().state.run.known_grid().is_obstacle(10, 12));
    let pa = h
        .state()
        .canvas
        .screen_from_world(a)
        .expect("canvas laid out");
    let pb = h
        .state()
        .canvas
        .screen_from_world(b)
        .expect("canvas laid out");
    assert!(
        (pb.x - pa.x) > 3.0 * res as f32,
        "the canvas shows cells bigger than a pixel"
    );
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
        let run = &h.state().state.run;
        for ix in 10..=13 {
            assert!(
                run.known_grid().is_obstacle(ix, 12),
                "cell ({ix}, 12) painted"
            );
            assert!(run.world_grid().is_obstacle(ix, 12));
        }
        assert!(
            !run.known_grid().is_obstacle(10, 13),
            "only the stroke's cells"
        );
        assert!(h.state().state.dirty);
    }
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    let run = &h.state().state.run;
    for ix in 10..=13 {
        assert!(
            !run.known_grid().is_obstacle(ix, 12),
            "undo removed ({ix}, 12)"
        );
    }
    assert_eq!(run.steps(), 1, "editing cells keeps the live run going");
    // The planner's distance field follows the edits exactly (as if built afresh).
    let fresh = dwa_planner::DistanceField::new(run.known_grid());
    for &(x, y) in &[(5.2, 6.1), (6.0, 6.3), (7.9, 5.5), (1.0, 1.0)] {
        assert!((run.field().distance_m(x, y) - fresh.distance_m(x, y)).abs() < 1e-9);
    }
}

#[test]
fn a_bad_dropped_file_shows_an_error_and_keeps_the_map() {
    let dir = std::env::temp_dir().join(format!("dwa-ui-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bad = dir.join("broken.ron");
    std::fs::write(&bad, "( name: \"half a map\", cells: [ \"..#").expect("write temp file");

    let mut h = harness(empty_app());
    h.run();
    let before = h.state().state.map.clone();
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(bad.clone())));
    h.run();
    let state = &h.state().state;
    assert!(state.notices.has_error(), "an error notice is shown");
    let text = &state.notices.items()[0].text;
    assert!(
        text.contains("broken.ron"),
        "the notice names the file: {text}"
    );
    assert_eq!(state.map.grid, before.grid, "the map is kept");
    assert_eq!(state.map.name, before.name);
    assert!(state.file.is_none());
    // The notice is on screen and can be dismissed.
    let _ = h.get_by_label_contains("broken.ron");
    h.get_by_label("Dismiss").click();
    h.run();
    assert!(!h.state().state.notices.has_error());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn whole_window_snapshot() {
    let mut app = map1_app();
    assert_eq!(app.state.map.name, "Map 1: dense obstacles");
    for _ in 0..25 {
        app.state.step_once();
    }
    let mut h = snapshot_harness(app);
    h.run();
    h.snapshot("app_window");
}

#[test]
fn offscreen_window_render_shows_panels_and_a_painted_cell() {
    let mut app = empty_app();
    // An obstacle block in the middle of the map, painted through the state.
    for ix in 10..14 {
        for iy in 10..14 {
            app.state.map.grid.set(ix, iy, true);
        }
    }
    let grid = app.state.map.grid.clone();
    app.state.install_map(app.state.map.clone(), None);
    let image = dwa_studio::app::render_app_ui(&mut app, 1280, 800, 1.0, 3).expect("offscreen ui");
    assert_eq!(image.dimensions(), (1280, 800));
    let [x, y] = grid.cell_center_m(12, 12);
    let p = app
        .canvas
        .screen_from_world([x, y])
        .expect("canvas laid out");
    let px = image.get_pixel(p.x as u32, p.y as u32).0;
    let obstacle = dwa_render::palette::OBSTACLE;
    let close = px
        .iter()
        .zip(obstacle)
        .all(|(a, b)| (i32::from(*a) - i32::from(b)).abs() <= 8);
    assert!(
        close,
        "obstacle cell drawn at {p:?}: {px:?} vs {obstacle:?}"
    );
    // A free cell is drawn in the free colour, so the check above can fail.
    let [fx, fy] = grid.cell_center_m(3, 18);
    let q = app
        .canvas
        .screen_from_world([fx, fy])
        .expect("canvas laid out");
    let free = image.get_pixel(q.x as u32, q.y as u32).0;
    assert_ne!(free, px, "free and obstacle cells differ");
}

#[test]
fn a_notice_appearing_mid_stroke_keeps_the_stroke_whole_and_undoable() {
    let mut h = harness(empty_app());
    h.run();
    h.state_mut().state.playback.toggle();
    h.run_steps(3);
    let grid = h.state().state.map.grid.clone();
    let pa = h
        .state()
        .canvas
        .screen_from_world(grid.cell_center_m(10, 12));
    let pb = h
        .state()
        .canvas
        .screen_from_world(grid.cell_center_m(15, 12));
    let (pa, pb) = (pa.expect("laid out"), pb.expect("laid out"));
    h.event(Event::PointerMoved(pa));
    press(&h, pa, true);
    h.run_steps(2);
    for i in 0..10 {
        h.event(Event::PointerMoved(pa + (pb - pa) * (i as f32 / 9.0)));
        if i == 5 {
            // What an autosave failure does in the middle of a stroke.
            h.state_mut().state.notices.error("autosave failed: test");
        }
        h.run_steps(1);
    }
    press(&h, pb, false);
    h.run_steps(3);
    let state = &h.state().state;
    assert!(!state.editor.is_active(), "the stroke ended");
    assert!(state.history.can_undo(), "the stroke is one undoable edit");
    for ix in 10..=15 {
        assert!(
            state.run.world_grid().is_obstacle(ix, 12),
            "cell ({ix}, 12)"
        );
    }
    assert_eq!(state.map.grid.obstacle_count(), 6, "only the stroke's row");
}

/// Paints one cell through the state, so the map has unsaved edits.
fn make_dirty(h: &mut Harness<'_, App>) {
    let state = &mut h.state_mut().state;
    let at = state.map.grid.cell_center_m(5, 5);
    let out = state.editor.press(&mut state.map, at);
    state.take_editor_output(out);
    let out = state.editor.release(&mut state.map, at);
    state.take_editor_output(out);
    assert!(state.dirty);
}

#[test]
fn unsaved_edits_prompt_before_open_and_cancel_keeps_them() {
    let dir = std::env::temp_dir().join(format!("dwa-ui-prompt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let other = dir.join("other.ron");
    std::fs::write(&other, "not a map").expect("write temp file");

    let mut h = harness(empty_app());
    h.run();
    make_dirty(&mut h);
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(other.clone())));
    h.run();
    let _ = h.get_by_label("Unsaved edits");
    assert!(
        !h.state().state.notices.has_error(),
        "nothing was opened yet: the prompt waits"
    );
    h.get_by_label("Cancel").click();
    h.run();
    assert!(h.state().state.pending.is_none());
    assert!(h.state().state.dirty, "cancel keeps the edits");
    assert!(h.state().state.map.grid.is_obstacle(5, 5));

    // Asked again, "Discard edits" goes on with the open (here a bad file: an error, map kept).
    h.state_mut().state.request_open(other.clone());
    h.run();
    h.get_by_label("Discard edits").click();
    h.run();
    assert!(h.state().state.notices.has_error());
    assert!(h.state().state.pending.is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn closing_with_unsaved_edits_asks_first() {
    let mut h = harness(empty_app());
    h.run();
    assert!(
        h.state_mut().state.request_quit(),
        "no edits: the window closes at once"
    );
    let mut h = harness(empty_app());
    h.run();
    make_dirty(&mut h);
    assert!(!h.state_mut().state.request_quit(), "edits: ask first");
    h.run();
    assert!(!h.state().state.quit);
    h.get_by_label("Discard edits").click();
    h.run();
    assert!(h.state().state.quit, "discarding confirms the quit");
}

fn temp_dir(label: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dwa-ui-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn save_as_then_dropping_the_file_opens_it_again() {
    let dir = temp_dir("save");
    let mut h = harness(empty_app());
    h.run();
    make_dirty(&mut h);
    let path = dir.join("edited");
    assert!(h.state_mut().state.save_as(&path), "saved");
    let saved = dir.join("edited.ron");
    assert!(saved.is_file(), "a .ron extension is added");
    assert!(!h.state().state.dirty);
    assert_eq!(h.state().state.file.as_deref(), Some(saved.as_path()));

    // A fresh app on Map 1 opens the saved file by drag-and-drop.
    let mut h2 = harness(map1_app());
    h2.run();
    h2.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(saved.clone())));
    h2.run();
    let opened = &h2.state().state;
    assert!(!opened.notices.has_error(), "{:?}", opened.notices.items());
    assert_eq!(opened.map.grid, h.state().state.map.grid);
    assert!(opened.map.grid.is_obstacle(5, 5));
    assert_eq!(h2.state().title(), "DWA Studio — edited.ron");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn autosaved_edits_are_offered_back_at_the_next_start() {
    use dwa_studio::app::recovery::Recovery;
    let dir = temp_dir("recovery");
    let mut app = build_app(&AppOptions::default(), Some(Recovery::in_dir(dir.clone())));
    app.deterministic = true;
    let mut h = harness(app);
    h.run();
    assert!(
        h.query_by_label("Restore").is_none(),
        "no recovery file yet: no offer"
    );
    make_dirty(&mut h);
    h.state_mut().state.autosave();
    assert!(
        dir.join("recovery.ron").is_file(),
        "autosave wrote the copy"
    );
    let edited = h.state().state.map.grid.clone();
    drop(h);

    // The next start offers the copy; Restore brings the edits back, still unsaved.
    let mut app = build_app(&AppOptions::default(), Some(Recovery::in_dir(dir.clone())));
    app.deterministic = true;
    let mut h = harness(app);
    h.run();
    assert_ne!(h.state().state.map.grid, edited, "Map 1 until restored");
    h.get_by_label("Restore").click();
    h.run();
    assert_eq!(h.state().state.map.grid, edited);
    assert!(h.state().state.dirty);
    // Saving removes the recovery copy.
    assert!(h.state_mut().state.save_as(&dir.join("kept.ron")));
    assert!(!dir.join("recovery.ron").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Drags the primary button across the canvas from world point `a` to `b`.
fn drag_world(h: &mut Harness<'_, App>, a: [f64; 2], b: [f64; 2]) {
    let pa = h.state().canvas.screen_from_world(a).expect("laid out");
    let pb = h.state().canvas.screen_from_world(b).expect("laid out");
    h.event(Event::PointerMoved(pa));
    press(h, pa, true);
    h.step();
    for i in 1..=5 {
        h.event(Event::PointerMoved(pa + (pb - pa) * (i as f32 / 5.0)));
        h.step();
    }
    press(h, pb, false);
    h.run();
}

#[test]
fn rectangle_and_start_tools_work_through_the_canvas() {
    let mut h = harness(empty_app());
    h.run();
    h.get_by_label("Rectangle").click();
    h.run();
    let grid = h.state().state.map.grid.clone();
    drag_world(&mut h, grid.cell_center_m(4, 8), grid.cell_center_m(6, 9));
    {
        let run = &h.state().state.run;
        for ix in 4..=6 {
            for iy in 8..=9 {
                assert!(run.known_grid().is_obstacle(ix, iy), "({ix}, {iy}) filled");
            }
        }
        assert_eq!(run.known_grid().obstacle_count(), 6);
    }

    // Start: press at a free point, drag straight up: heading 90°.
    h.get_by_label("Start").click();
    h.run();
    drag_world(&mut h, [8.0, 3.0], [8.0, 5.0]);
    let start = h.state().state.map.start;
    assert!(
        (start.x - 8.0).abs() < 0.05 && (start.y - 3.0).abs() < 0.05,
        "{start:?}"
    );
    assert!(
        (start.heading_rad - std::f64::consts::FRAC_PI_2).abs() < 0.05,
        "heading {}",
        start.heading_rad
    );
    assert_eq!(
        h.state().state.run.start(),
        start,
        "the run restarts from it"
    );

    // Undo twice: the start goes back, then the rectangle.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().state.run.known_grid().obstacle_count(), 0);
    assert!((h.state().state.map.start.x - 8.0).abs() > 0.5);
    // Redo with Ctrl+Y brings the rectangle back.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Y);
    h.run();
    assert_eq!(h.state().state.run.known_grid().obstacle_count(), 6);
}
