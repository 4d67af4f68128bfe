//! The app's sweep view with egui_kittest: opening it sweeps the map on background threads,
//! a cell's tooltip gives its metrics, a click compares that pair with the live run, and a
//! sweep can be cancelled.

use std::time::{Duration, Instant};

use dwa_studio::app::App;
use egui::{Event, Pos2};
use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::Harness;

use super::common::app::{map1_app, press};

/// A tall window, so that the open section fits below the other panels without scrolling.
fn tall_harness(app: App) -> Harness<'static, App> {
    Harness::builder()
        .with_size([1280.0, 2000.0])
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut App| app.ui(ui), app)
}

fn open_sweep(h: &mut Harness<'_, App>) {
    h.get_by_label_contains("Weight sweep").click();
    h.step();
    h.step();
}

/// Frames until the sweep has finished (background threads), at most a minute.
fn wait_for_sweep(h: &mut Harness<'_, App>) {
    let start = Instant::now();
    loop {
        h.step();
        let done = h
            .state()
            .sweep
            .job
            .as_ref()
            .is_some_and(|job| job.is_done());
        if done {
            h.step();
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the sweep did not finish"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The screen centre of cell (ib, ig) of an n × n heat map.
fn cell_centre(h: &Harness<'_, App>, n: usize, ib: usize, ig: usize) -> Pos2 {
    let rect = h.state().sweep.cells_rect.expect("the heat map is shown");
    let cell = rect.width() / n as f32;
    Pos2::new(
        rect.left() + (ib as f32 + 0.5) * cell,
        rect.bottom() - (ig as f32 + 0.5) * cell,
    )
}

#[test]
fn a_cell_shows_its_metrics_and_a_click_compares_that_pair() {
    let mut app = map1_app();
    app.sweep.step = 1.0; // β, γ ∈ {0, 1, 2}: 9 pairs
    let mut h = tall_harness(app);
    open_sweep(&mut h);
    wait_for_sweep(&mut h);
    let job = h.state().sweep.job.as_ref().expect("a sweep ran");
    assert_eq!(job.progress(), (9, 9));
    let results = job.results();
    // Cell (β 2, γ 1): its tooltip names the pair and its own outcome and steps.
    let expected = results[3 + 2].expect("finished");
    let pos = cell_centre(&h, 3, 2, 1);
    // Tooltips show after the pointer has rested for a while.
    h.event(Event::PointerMoved(pos));
    h.run_steps(60);
    let tip = h.get_by_label_contains("β 2, γ 1:");
    let node = tip.accesskit_node();
    let text = node.value().or(node.label()).unwrap_or_default();
    assert!(
        text.contains(&format!("after {} steps", expected.steps)),
        "{text}"
    );
    assert!(text.contains(expected.outcome.unwrap().as_str()), "{text}");
    // A click on it: compare mode with that pair.
    press(&h, pos, true);
    press(&h, pos, false);
    h.step();
    h.step();
    let state = &h.state().state;
    assert!(state.compare.enabled);
    assert_eq!((state.compare.beta, state.compare.gamma), (2.0, 1.0));
    assert!(state.compare.run.is_some());
}

#[test]
fn a_running_sweep_can_be_cancelled() {
    let mut h = tall_harness(map1_app());
    open_sweep(&mut h);
    h.get_by_label("Cancel").click();
    h.step();
    h.step();
    let job = h.state().sweep.job.as_ref().expect("a sweep started");
    assert!(job.is_cancelled());
    let start = Instant::now();
    while !job.is_done() {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "the cancelled sweep went on"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(job.progress().0 < 441, "every pair ran although cancelled");
    h.step();
    h.get_by_label_contains("cancelled at");
    assert!(h.query_by_label("Recompute").is_some());
}
