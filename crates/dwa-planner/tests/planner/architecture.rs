//! The crate's layering, checked from its sources: no two top-level modules of `src/` import
//! each other, directly or round a longer loop, and no production module but the timing
//! module (`bench`) uses the naive reference (`naive`), which is for tests and benchmarks.
//!
//! The import graph itself is read by `import_graph.rs`, which the app package's layering
//! test shares.

#[path = "import_graph.rs"]
mod import_graph;

use import_graph::{find_cycle, import_graph, named_modules, production_code, Graph};
use std::path::{Path, PathBuf};

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn top_level_modules_import_one_way() {
    let graph = import_graph(&src_dir());
    assert!(graph.len() > 10, "too few modules found: {graph:?}");
    // The layering is real: the planner uses the field, the field does not use the planner.
    assert!(graph["planner"].contains("field"), "{graph:?}");
    if let Some(cycle) = find_cycle(&graph) {
        panic!(
            "import loop between top-level modules: {}",
            cycle.join(" → ")
        );
    }
}

#[test]
fn only_the_timing_module_uses_the_naive_reference() {
    let graph = import_graph(&src_dir());
    assert!(graph["bench"].contains("naive"), "{graph:?}");
    let users: Vec<&String> = graph
        .iter()
        .filter(|(module, imports)| *module != "bench" && imports.contains("naive"))
        .map(|(module, _)| module)
        .collect();
    assert!(
        users.is_empty(),
        "production modules that use `naive`: {users:?}"
    );
}

#[test]
fn the_checker_sees_imports_and_loops() {
    let code = production_code(
        "use crate::grid::Grid;\n\
         use crate::{field::DistanceField, robot};\n\
         // use crate::comment;\n\
         fn f() { crate::cost::score(); }\n\
         #[cfg(test)]\n\
         mod tests {\n    use crate::naive;\n}\n",
    );
    let names: Vec<String> = named_modules(&code).into_iter().collect();
    assert_eq!(names, ["cost", "field", "grid", "robot"]);

    let graph = |edges: &[(&str, &str)]| {
        let mut graph = Graph::new();
        for (from, to) in edges {
            graph
                .entry(from.to_string())
                .or_default()
                .insert(to.to_string());
            graph.entry(to.to_string()).or_default();
        }
        graph
    };
    assert_eq!(find_cycle(&graph(&[("a", "b"), ("b", "c")])), None);
    assert_eq!(
        find_cycle(&graph(&[("a", "b"), ("b", "c"), ("c", "a")])),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
}
