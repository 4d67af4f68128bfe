//! The app package's layering, checked from its sources: no two top-level modules of `src/`
//! (`app`, `cli`, `editor`, `ui`) import each other, directly or round a longer loop. The
//! import graph is read as the planner's layering test reads its own, by the same code.

#[path = "../../crates/dwa-planner/tests/planner/import_graph.rs"]
mod import_graph;

use import_graph::{find_cycle, import_graph};
use std::path::Path;

#[test]
fn top_level_modules_import_one_way() {
    let graph = import_graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    let modules: Vec<&str> = graph.keys().map(String::as_str).collect();
    assert_eq!(modules, ["app", "cli", "editor", "ui"], "{graph:?}");
    // The layering is real: the app uses the panels and the editor, which do not use the app.
    assert!(graph["app"].contains("ui"), "{graph:?}");
    assert!(graph["app"].contains("editor"), "{graph:?}");
    if let Some(cycle) = find_cycle(&graph) {
        panic!(
            "import loop between top-level modules: {}",
            cycle.join(" → ")
        );
    }
}
