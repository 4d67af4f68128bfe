//! No unused dependency: every dependency that a workspace package's `Cargo.toml` declares
//! (as `cargo metadata` reads it) must be named in that package's Rust code. A normal
//! dependency must appear in `src/` (or `build.rs` for a build dependency); a
//! dev-dependency in `src/`, `tests/`, `benches/` or `examples/`.
//!
//! "Named" means the crate's name (with `-` turned into `_`, or its `package = ` rename) as a
//! path (`name::`) or in a `use name` / `extern crate name`.

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

/// One declared dependency: the name code uses and where it must appear.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Declared {
    /// The crate name as code writes it (`-` turned into `_`).
    crate_name: String,
    /// The folders (relative to the package) and files where it counts as used.
    places: &'static [&'static str],
}

const NORMAL_PLACES: &[&str] = &["src"];
const DEV_PLACES: &[&str] = &["src", "tests", "benches", "examples"];
const BUILD_PLACES: &[&str] = &["build.rs"];

/// The dependencies of the package `package` (an entry of metadata's `packages`).
fn declared(package: &Value) -> Vec<Declared> {
    package["dependencies"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|dep| {
            let name = dep["rename"].as_str().or(dep["name"].as_str())?;
            let places = match dep["kind"].as_str() {
                None => NORMAL_PLACES,
                Some("dev") => DEV_PLACES,
                Some("build") => BUILD_PLACES,
                Some(_) => return None,
            };
            Some(Declared {
                crate_name: name.replace('-', "_"),
                places,
            })
        })
        .collect()
}

/// Every `.rs` file under `path` (itself, if it is one).
fn rust_files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_file() {
        if path.extension().is_some_and(|e| e == "rs") {
            out.push(path.to_path_buf());
        }
        return;
    }
    let Ok(entries) = fs::read_dir(path) else {
        return;
    };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| Some(e.ok()?.path())).collect();
    paths.sort();
    for p in paths {
        rust_files(&p, out);
    }
}

fn is_ident_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Whether `source` names the crate `crate_name`: `crate_name::…`, `use crate_name…` or
/// `extern crate crate_name`, the name standing alone (not the end of a longer identifier).
fn names_crate(source: &str, crate_name: &str) -> bool {
    source.match_indices(crate_name).any(|(at, _)| {
        let before = &source[..at];
        let after = &source[at + crate_name.len()..];
        if before.chars().next_back().is_some_and(is_ident_char)
            || after.chars().next().is_some_and(is_ident_char)
        {
            return false;
        }
        after.starts_with("::")
            || before.ends_with("use ")
            || before.ends_with("extern crate ")
            || before.ends_with("use ::")
    })
}

/// The declared dependencies of the package in `package_dir` that none of its Rust files in
/// their places name.
fn unused(package_dir: &Path, deps: &[Declared]) -> Vec<String> {
    deps.iter()
        .filter(|dep| {
            let mut files = Vec::new();
            for place in dep.places {
                rust_files(&package_dir.join(place), &mut files);
            }
            !files.iter().any(|file| {
                fs::read_to_string(file).is_ok_and(|source| names_crate(&source, &dep.crate_name))
            })
        })
        .map(|dep| dep.crate_name.clone())
        .collect()
}

/// The workspace packages as `(name, package directory, metadata entry)`.
fn workspace_packages(metadata: &Value) -> Vec<(String, PathBuf, &Value)> {
    let members: Vec<&str> = metadata["workspace_members"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .collect();
    metadata["packages"]
        .as_array()
        .into_iter()
        .flatten()
        .filter(|p| p["id"].as_str().is_some_and(|id| members.contains(&id)))
        .filter_map(|p| {
            let manifest = PathBuf::from(p["manifest_path"].as_str()?);
            Some((
                p["name"].as_str()?.to_string(),
                manifest.parent()?.to_path_buf(),
                p,
            ))
        })
        .collect()
}

#[test]
fn every_declared_dependency_is_used() {
    let metadata = crate::dependencies::metadata();
    let packages = workspace_packages(metadata);
    let names: Vec<&str> = packages.iter().map(|(name, _, _)| name.as_str()).collect();
    for expected in ["dwa-studio", "dwa-planner", "dwa-render"] {
        assert!(names.contains(&expected), "{expected} not among {names:?}");
    }
    let mut problems = Vec::new();
    for (name, dir, package) in &packages {
        let deps = declared(package);
        assert!(
            !deps.is_empty(),
            "{name} declares no dependency: the parse is wrong"
        );
        for crate_name in unused(dir, &deps) {
            problems.push(format!(
                "{name} declares {crate_name} but its code never names it"
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "unused dependencies:\n{}",
        problems.join("\n")
    );
}

/// The check can fail: a dependency the code never names is reported, one it names is not.
#[test]
fn a_dependency_nobody_names_is_reported() {
    let metadata = crate::dependencies::metadata();
    let (_, dir, package) = workspace_packages(metadata)
        .into_iter()
        .find(|(name, _, _)| name == "dwa-render")
        .expect("dwa-render in the workspace");
    let mut deps = declared(package);
    assert!(unused(&dir, &deps).is_empty());
    deps.push(Declared {
        crate_name: "no_such_crate_anywhere".to_string(),
        places: NORMAL_PLACES,
    });
    deps.push(Declared {
        // Named only in the package's tests, which do not count for a normal dependency.
        crate_name: "wgpu".to_string(),
        places: &["tests"],
    });
    assert_eq!(
        unused(&dir, &deps),
        vec!["no_such_crate_anywhere".to_string(), "wgpu".to_string()]
    );
}

#[test]
fn names_crate_needs_a_path_or_a_use() {
    let check = |source: &str| names_crate(source, "glam");
    assert!(check("let v = glam::Vec2::ZERO;"));
    assert!(check("use glam::{DVec2, Vec2};"));
    assert!(check("use glam;"));
    assert!(check("extern crate glam;"));
    assert!(!check("// glam is a vector library"));
    assert!(!check("let glamour = 1; notglam::x();"));
    assert!(!check("my_glam::Vec2"));
}
