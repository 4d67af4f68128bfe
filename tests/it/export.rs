//! The Export menu clicked through in the headless window: the file dialog opens in the map's
//! folder with the kind's default name, and confirming writes the file and leaves a notice.
//! The window PNG is rendered from inside the frame's ui (a nested offscreen render).

use std::path::PathBuf;

use dwa_studio::app::{build_app, App, AppOptions};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;

use crate::common::app as app_harness;

use app_harness::harness;

fn temp_dir(label: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dwa-export-ui-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Opens Export ▸ `entry` and confirms the proposed name.
fn export_through_the_menu(h: &mut Harness<'static, App>, entry: &str) {
    h.get_by_label("Export").click();
    h.run();
    h.get_by_label(entry).click();
    h.run();
    // The toolbar's menu button and the dialog's confirm button share the word: the
    // dialog's is the last one.
    let confirm = h
        .get_all_by_label("Export")
        .last()
        .expect("the dialog's button");
    confirm.click();
    h.run();
}

#[test]
fn export_menu_writes_the_trace_and_the_window_picture() {
    let dir = temp_dir("menu");
    let mut app = build_app(&AppOptions::default(), None);
    app.deterministic = true;
    // The dialog opens in the folder of the map's file.
    app.state.file = Some(dir.join("map1.ron"));
    for _ in 0..5 {
        app.state.step_once();
    }
    let mut h = harness(app);
    h.run();

    export_through_the_menu(&mut h, "Export trace (CSV)");
    let trace = std::fs::read_to_string(dir.join("run.csv")).expect("run.csv written");
    assert_eq!(trace.lines().count(), 1 + h.state().state.run.trace().len());

    export_through_the_menu(&mut h, "Export window (PNG)");
    let image = image::open(dir.join("window.png")).expect("window.png written");
    assert_eq!(image.width(), 1280);
    assert!(!h.state().state.notices.has_error());
    let _ = std::fs::remove_dir_all(&dir);
}
