//! Architecture invariant: the planner crate knows nothing of GPU, window or UI.
//!
//! Reads `cargo metadata` and walks the resolved dependency graph from `dwa-planner` along
//! normal (not dev, not build) edges; any GPU, window or UI crate reached fails the test,
//! with the path that pulls it in.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::process::Command;

use serde_json::Value;

/// Crate names (or name prefixes, ending in `*`) the planner must not depend on.
const FORBIDDEN: [&str; 6] = [
    "wgpu*",
    "egui*",
    "winit*",
    "naga",
    "raw-window-handle",
    "glow",
];

fn is_forbidden(name: &str) -> bool {
    FORBIDDEN
        .iter()
        .any(|pattern| match pattern.strip_suffix('*') {
            Some(prefix) => name.starts_with(prefix),
            None => name == *pattern,
        })
}

/// Every package reachable from the package named `root` through normal dependencies, as
/// `name -> chain of names from root`.
fn normal_closure(metadata: &Value, root: &str) -> Result<BTreeMap<String, Vec<String>>, String> {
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
            let mut dep_chain = chain.clone();
            dep_chain.push(name.clone());
            chains.insert(name, dep_chain.clone());
            queue.push_back((dep_id, dep_chain));
        }
    }
    Ok(chains)
}

fn forbidden_in(closure: &BTreeMap<String, Vec<String>>) -> Vec<String> {
    closure
        .iter()
        .filter(|(name, _)| is_forbidden(name))
        .map(|(_, chain)| chain.join(" -> "))
        .collect()
}

#[test]
fn planner_has_no_gpu_window_or_ui_dependency() {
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
    let metadata: Value = serde_json::from_slice(&output.stdout).expect("cargo metadata is JSON");
    let closure = normal_closure(&metadata, "dwa-planner").expect("planner in the graph");
    // The walk must see the planner's real dependencies, or an empty result would prove nothing.
    assert!(
        closure.contains_key("serde"),
        "the walk did not reach serde: {closure:?}"
    );
    let bad = forbidden_in(&closure);
    assert!(
        bad.is_empty(),
        "dwa-planner must not depend on GPU, window or UI crates: {bad:?}"
    );
    // And the app does use them, so the same walk would catch them if they were there.
    let app = normal_closure(&metadata, "dwa-studio").expect("app in the graph");
    assert!(
        !forbidden_in(&app).is_empty(),
        "the walk should find wgpu and egui under the app; otherwise it cannot see them at all"
    );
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
        forbidden_in(&closure),
        vec!["dwa-planner -> middle -> wgpu-core".to_string()]
    );
    assert!(!closure.contains_key("egui"));
}
