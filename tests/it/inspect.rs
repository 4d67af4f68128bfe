//! Candidate inspection from the canvas: hovering with the Inspect tool (or with
//! Alt held) highlights the candidate trajectory nearest the cursor, a click puts it into the
//! same inspector that velocity space uses.

use dwa_studio::app::{build_app, App, AppOptions};
use egui::{Event, Modifiers, PointerButton, Pos2};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;

/// The app on Map 1 after `cycles` cycles, laid out at 1280 × 800.
fn stepped_harness(cycles: usize) -> Harness<'static, App> {
    let mut app = build_app(&AppOptions::default(), None);
    app.deterministic = true;
    for _ in 0..cycles {
        assert!(
            app.state.step_once(),
            "Map 1 runs for more than {cycles} cycles"
        );
    }
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut App| app.ui(ui), app);
    h.run();
    h
}

/// The endpoints (world metres) of the newest cycle's candidates, as the planner recorded them.
fn endpoints(app: &App) -> Vec<[f64; 2]> {
    let record = app.state.run.trace().last().expect("a cycle ran");
    record
        .candidates
        .as_ref()
        .expect("the app captures candidates")
        .iter()
        .map(|c| [c.endpoint.x, c.endpoint.y])
        .collect()
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Checks that candidate `picked`'s endpoint is (one of) the nearest to the world point
/// under `pos`.
fn assert_nearest_endpoint(app: &App, pos: Pos2, picked: usize) {
    let at = app.canvas.world_from_screen(pos).expect("canvas laid out");
    let ends = endpoints(app);
    let nearest = ends
        .iter()
        .map(|&e| distance(e, at))
        .fold(f64::INFINITY, f64::min);
    let got = distance(ends[picked], at);
    assert!(
        got <= nearest + 1e-9,
        "picked candidate {picked} ends {got} m from the cursor, but one ends {nearest} m away"
    );
}

fn click(h: &Harness<'_, App>, pos: Pos2, modifiers: Modifiers) {
    for pressed in [true, false] {
        h.event(Event::PointerButton {
            pos,
            button: PointerButton::Primary,
            pressed,
            modifiers,
        });
    }
}

#[test]
fn inspect_tool_hover_highlights_and_click_selects_the_candidate_under_the_cursor() {
    let mut h = stepped_harness(8);
    h.get_by_label("Inspect").click();
    h.run();
    assert!(h.state().canvas.inspect, "the Inspect tool is active");
    assert_eq!(h.state().inspected(), None);

    let record = h.state().state.run.trace().last().expect("a cycle").clone();
    let chosen = record
        .chosen_index
        .expect("Map 1's early cycles choose a command");
    let candidates = record.candidates.as_ref().expect("captured");
    // The chosen one and the fastest non-admissible one (one the inspector must explain).
    let refused = candidates
        .iter()
        .enumerate()
        .filter(|(_, c)| !c.admissible)
        .max_by(|a, b| a.1.twist.v_mps.total_cmp(&b.1.twist.v_mps))
        .map(|(i, _)| i);
    let mut targets = vec![chosen];
    targets.extend(refused);

    for target in targets {
        let end = endpoints(h.state())[target];
        let pos = h
            .state()
            .canvas
            .screen_from_world(end)
            .expect("canvas laid out");
        h.hover_at(pos);
        h.run();
        let hovered = h
            .state()
            .canvas
            .hovered_candidate
            .expect("a candidate is under the cursor at its own endpoint");
        assert_nearest_endpoint(h.state(), pos, hovered);
        assert_eq!(
            h.state().inspected(),
            None,
            "hovering alone selects nothing"
        );

        click(&h, pos, Modifiers::NONE);
        h.run();
        let picked = h
            .state()
            .inspected()
            .expect("the click selected a candidate");
        assert_eq!(
            picked, hovered,
            "the click selects the highlighted candidate"
        );
        assert_nearest_endpoint(h.state(), pos, picked);
        // The inspector shows that candidate's command, formatted as the inspector does.
        let c = &candidates[picked];
        let line = format!("v = {:.3} m/s", c.twist.v_mps);
        h.get_by_label("Candidate inspector");
        assert!(
            h.query_all_by_label_contains(&line).next().is_some(),
            "the inspector shows {line}"
        );
        // Selecting does not edit the map.
        assert!(!h.state().state.dirty, "inspecting painted nothing");
        // Unselect for the next target (a click on empty canvas clears the inspector).
        h.state_mut().canvas.hovered_candidate = None;
        let corner = h.state().canvas.rect.expect("laid out").left_top() + egui::vec2(3.0, 3.0);
        click(&h, corner, Modifiers::NONE);
        h.run();
        assert_eq!(
            h.state().inspected(),
            None,
            "a click on no candidate clears it"
        );
    }
}

#[test]
fn alt_click_with_the_paint_tool_inspects_instead_of_painting() {
    // Far enough from the start that the chosen endpoint is outside the start's cell (the
    // brush never paints over the start).
    let mut h = stepped_harness(30);
    assert!(!h.state().canvas.inspect, "the default tool edits");
    let obstacles = h.state().state.map.grid.obstacle_count();
    let record = h.state().state.run.trace().last().expect("a cycle").clone();
    let chosen = record.chosen_index.expect("a command was chosen");
    let end = endpoints(h.state())[chosen];
    let pos = h.state().canvas.screen_from_world(end).expect("laid out");
    let map = &h.state().state.map;
    assert_ne!(
        map.grid.cell_at(end[0], end[1]),
        map.grid.cell_at(map.start.x, map.start.y),
        "the test clicks outside the start's cell"
    );

    h.event(Event::ModifiersChanged(Modifiers::ALT));
    h.hover_at(pos);
    h.run();
    assert!(
        h.state().canvas.hovered_candidate.is_some(),
        "Alt hover highlights"
    );
    click(&h, pos, Modifiers::ALT);
    h.run();
    let picked = h.state().inspected().expect("Alt+click selects");
    assert_nearest_endpoint(h.state(), pos, picked);
    assert_eq!(
        h.state().state.map.grid.obstacle_count(),
        obstacles,
        "Alt+click does not paint"
    );

    // Without Alt the same click paints again (the tool is back).
    h.event(Event::ModifiersChanged(Modifiers::NONE));
    // Past egui's double-click time, so the next press is a click of its own.
    h.run_steps(60);
    assert_eq!(h.state().canvas.hovered_candidate, None);
    click(&h, pos, Modifiers::NONE);
    h.run();
    assert!(
        h.state().state.map.grid.obstacle_count() > obstacles,
        "a plain click with the Paint tool paints"
    );
}
