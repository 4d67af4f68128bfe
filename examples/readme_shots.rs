//! Screenshots of the teaching views for the README (the whole window, offscreen).
//!
//! `cargo run --release --example readme_shots -- OUT_DIR`
//!
//! Writes `OUT_DIR/teaching-views.png` (1600 × 1500, tall so the planner panel shows the
//! views without scrolling): Map 1 after 60 cycles with velocity space open and the chosen
//! candidate in the inspector (highlighted on the canvas).

use std::path::PathBuf;

use dwa_studio::app::{build_app, render_app_ui, AppOptions};

fn main() {
    let Some(out_dir) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: readme_shots OUT_DIR");
        std::process::exit(2);
    };
    let mut app = build_app(&AppOptions::default(), None);
    app.deterministic = true;
    app.expand_views = true;
    for _ in 0..60 {
        app.state.step_once();
    }
    let chosen = app.state.run.trace().last().and_then(|r| r.chosen_index);
    app.set_inspected(chosen);
    let path = out_dir.join("teaching-views.png");
    match render_app_ui(&mut app, 1600, 1500, 1.0, 3) {
        Ok(image) => match image.save(&path) {
            Ok(()) => println!("wrote {}", path.display()),
            Err(e) => {
                eprintln!("cannot write {}: {e}", path.display());
                std::process::exit(1);
            }
        },
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
