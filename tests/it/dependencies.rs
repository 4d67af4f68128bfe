//! Architecture invariants on the dependency graph: the planner crate knows nothing of GPU,
//! window or UI; the renderer crate knows neither the planner nor the window nor the plots,
//! and reaches egui only through its optional bridge feature.
//!
//! Reads `cargo metadata` and walks the resolved dependency graph from a package along
//! normal (not dev, not build) edges; any forbidden crate reached fails the test, with the
//! path that pulls it in.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;

/// Crate names (or name prefixes, ending in `*`) the planner must not depend on.
const FORBIDDEN_IN_PLANNER: [&str; 6] = [
    "wgpu*",
    "egui*",
    "winit*",
    "naga",
    "raw-window-handle",
    "glow",
];

/// Crate names (or prefixes) the renderer must not reach outside its `egui` feature (`egui*`
/// covers `egui_plot` and `egui-winit`). wgpu itself brings raw-window-handle (for surfaces),
/// so that one is allowed here.
const FORBIDDEN_IN_RENDERER: [&str; 3] = ["dwa-planner", "egui*", "winit*"];

/// Features of the renderer through which it may reach egui (and nothing else forbidden).
const RENDERER_BRIDGE_DEPS: [&str; 2] = ["egui", "egui-wgpu"];

fn is_forbidden(name: &str, forbidden: &[&str]) -> bool {
    forbidden
        .iter()
        .any(|pattern| match pattern.strip_suffix('*') {
            Some(prefix) => name.starts_with(prefix),
            None => name == *pattern,
        })
}

/// Every package reachable from the package named `root` through normal dependencies, as
/// `name -> chain of names from root`.
fn normal_closure(metadata: &Value, root: &str) -> Result<BTreeMap<String, Vec<String>>, String> {
    normal_closure_without(metadata, root, &[])
}

/// Like [`normal_closure`], without following `root`'s own edges to the packages named in
/// `skipped` (its optional dependencies behind a feature).
fn normal_closure_without(
    metadata: &Value,
    root: &str,
    skipped: &[&str],
) -> Result<BTreeMap<String, Vec<String>>, String> {
    let packages = metadata["packages"]
        .as_array()
        .ok_or("metadata has no packages")?;
    let name_of: BTreeMap<&str, &str> = packages
        .iter()
        .filter_map(|p| Some((p["id"].as_str()?, p["name"].as_str()?)))
        .collect();
    let root_id = packages
        .iter()
        .find(|p| p["name"] == root)
        .and_then(|p| p["id"].as_str())
        .ok_or_else(|| format!("package {root} not in the metadata"))?;
    let nodes = metadata["resolve"]["nodes"]
        .as_array()
        .ok_or("metadata has no resolve graph")?;
    let node_of: BTreeMap<&str, &Value> = nodes
        .iter()
        .filter_map(|n| Some((n["id"].as_str()?, n)))
        .collect();

    let mut chains: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut seen: BTreeSet<&str> = BTreeSet::new();
    let mut queue: VecDeque<(&str, Vec<String>)> = VecDeque::new();
    queue.push_back((root_id, vec![root.to_string()]));
    seen.insert(root_id);
    while let Some((id, chain)) = queue.pop_front() {
        let node = node_of
            .get(id)
            .ok_or_else(|| format!("no resolve node for {id}"))?;
        for dep in node["deps"].as_array().into_iter().flatten() {
            // A null kind is a normal dependency; "dev" and "build" are not linked into the crate.
            let normal = dep["dep_kinds"]
                .as_array()
                .into_iter()
                .flatten()
                .any(|kind| kind["kind"].is_null());
            let Some(dep_id) = dep["pkg"].as_str() else {
                continue;
            };
            if !normal || !seen.insert(dep_id) {
                continue;
            }
            let name = name_of.get(dep_id).copied().unwrap_or(dep_id).to_string();
            if id == root_id && skipped.contains(&name.as_str()) {
                seen.remove(dep_id);
                continue;
            }
            let mut dep_chain = chain.clone();
            dep_chain.push(name.clone());
            chains.insert(name, dep_chain.clone());
            queue.push_back((dep_id, dep_chain));
        }
    }
    Ok(chains)
}

fn forbidden_in(closure: &BTreeMap<String, Vec<String>>, forbidden: &[&str]) -> Vec<String> {
    closure
        .iter()
        .filter(|(name, _)| is_forbidden(name, forbidden))
        .map(|(_, chain)| chain.join(" -> "))
        .collect()
}

/// The workspace's `cargo metadata`, run once for every test that reads it.
pub fn metadata() -> &'static Value {
    static METADATA: OnceLock<Value> = OnceLock::new();
    METADATA.get_or_init(|| {
        let output = Command::new(env!("CARGO"))
            .args(["metadata", "--format-version", "1"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("cargo metadata runs");
        assert!(
            output.status.success(),
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        serde_json::from_slice(&output.stdout).expect("cargo metadata is JSON")
    })
}

#[test]
fn planner_has_no_gpu_window_or_ui_dependency() {
    let metadata = metadata();
    let closure = normal_closure(metadata, "dwa-planner").expect("planner in the graph");
    // The walk must see the planner's real dependencies, or an empty result would prove nothing.
    assert!(
        closure.contains_key("serde"),
        "the walk did not reach serde: {closure:?}"
    );
    let bad = forbidden_in(&closure, &FORBIDDEN_IN_PLANNER);
    assert!(
        bad.is_empty(),
        "dwa-planner must not depend on GPU, window or UI crates: {bad:?}"
    );
    // And the app does use them, so the same walk would catch them if they were there.
    let app = normal_closure(metadata, "dwa-studio").expect("app in the graph");
    assert!(
        !forbidden_in(&app, &FORBIDDEN_IN_PLANNER).is_empty(),
        "the walk should find wgpu and egui under the app; otherwise it cannot see them at all"
    );
}

#[test]
fn renderer_knows_neither_planner_nor_window_nor_plots() {
    let metadata = metadata();
    let renderer = metadata["packages"]
        .as_array()
        .into_iter()
        .flatten()
        .find(|p| p["name"] == "dwa-render")
        .expect("dwa-render in the workspace");
    // Declared: no planner, window or plot crate at all; egui only as optional dependencies.
    for dep in renderer["dependencies"].as_array().into_iter().flatten() {
        let (name, normal) = (dep["name"].as_str().unwrap_or(""), dep["kind"].is_null());
        assert!(
            !((normal && ["dwa-planner", "egui_plot"].contains(&name))
                || name.starts_with("winit")),
            "dwa-render must not depend on {name}"
        );
        if normal && name.starts_with("egui") {
            assert!(
                RENDERER_BRIDGE_DEPS.contains(&name) && dep["optional"] == true,
                "dwa-render may reach {name} only as an optional dependency of its bridge feature"
            );
        }
    }
    // Resolved: without the bridge, nothing forbidden is reachable.
    let closure = normal_closure_without(metadata, "dwa-render", &RENDERER_BRIDGE_DEPS)
        .expect("renderer in the graph");
    assert!(
        closure.contains_key("wgpu"),
        "the walk did not reach wgpu: {closure:?}"
    );
    let bad = forbidden_in(&closure, &FORBIDDEN_IN_RENDERER);
    assert!(
        bad.is_empty(),
        "dwa-render must not reach the planner, egui, winit or egui_plot: {bad:?}"
    );
    // With the bridge the walk does reach egui, so it would see it if it were a plain edge.
    let with_bridge = normal_closure(metadata, "dwa-render").expect("renderer in the graph");
    assert!(closure.len() < with_bridge.len() && with_bridge.contains_key("egui"));
}

/// The walker on a hand-made graph: a forbidden crate two normal edges away is found, one
/// behind a dev edge is not.
#[test]
fn walker_follows_normal_edges_only() {
    let metadata: Value = serde_json::json!({
        "packages": [
            {"id": "p", "name": "dwa-planner"},
            {"id": "m", "name": "middle"},
            {"id": "w", "name": "wgpu-core"},
            {"id": "e", "name": "egui"},
        ],
        "resolve": {"nodes": [
            {"id": "p", "deps": [
                {"pkg": "m", "dep_kinds": [{"kind": null}]},
                {"pkg": "e", "dep_kinds": [{"kind": "dev"}]},
            ]},
            {"id": "m", "deps": [{"pkg": "w", "dep_kinds": [{"kind": null, "target": "cfg(unix)"}]}]},
            {"id": "w", "deps": []},
            {"id": "e", "deps": []},
        ]}
    });
    let closure = normal_closure(&metadata, "dwa-planner").unwrap();
    assert_eq!(
        forbidden_in(&closure, &FORBIDDEN_IN_PLANNER),
        vec!["dwa-planner -> middle -> wgpu-core".to_string()]
    );
    assert!(!closure.contains_key("egui"));
    let without_middle = normal_closure_without(&metadata, "dwa-planner", &["middle"]).unwrap();
    assert!(without_middle.is_empty(), "{without_middle:?}");
}
