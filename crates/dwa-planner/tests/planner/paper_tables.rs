//! The experiment tables on Maps 1–3, and the README's copies of them.
//!
//! The README's "Reproducing the paper" tables are the output of `dwa-studio experiment`; this
//! test recomputes them and fails when the README no longer says what the planner does.

use std::path::Path;

use dwa_planner::{load_map, try_experiment, ExperimentRow, FuzzySystem, Outcome, Params};

const MAPS: [(&str, &str); 3] = [
    ("map1-dense.ron", "### Map 1"),
    ("map2-complex.ron", "### Map 2"),
    ("map3-random.ron", "### Map 3"),
];

fn workspace_file(relative: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(relative)
}

/// The first four cells of our columns, as the README prints them.
fn expected_cells(row: &ExperimentRow) -> [String; 5] {
    let label = match (row.beta, row.gamma) {
        (Some(beta), Some(gamma)) => format!("β = {beta}, γ = {gamma}"),
        _ => "dynamic weight (improved)".to_string(),
    };
    let m = row.metrics;
    let outcome = m.outcome.map_or("none".to_string(), |o| o.to_string());
    if m.outcome == Some(Outcome::Reached) {
        [
            label,
            format!("{:.5}", m.min_clearance_m),
            m.steps.to_string(),
            format!("{:.2}", m.path_length_m),
            outcome,
        ]
    } else {
        [label, "/".into(), "/".into(), "/".into(), outcome]
    }
}

/// The table rows (label first) of the README section that starts at `heading`.
fn readme_rows(readme: &str, heading: &str) -> Vec<Vec<String>> {
    let start = readme
        .find(heading)
        .unwrap_or_else(|| panic!("README has no section {heading:?}"));
    let section = &readme[start + heading.len()..];
    let end = section.find("\n###").unwrap_or(section.len());
    section[..end]
        .lines()
        .filter(|l| l.starts_with("| β") || l.starts_with("| dynamic"))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

#[test]
fn experiment_tables_on_maps_1_to_3_are_complete_and_match_the_readme() {
    let readme = std::fs::read_to_string(workspace_file("README.md")).expect("README.md");
    for (file, heading) in MAPS {
        let map = load_map(&workspace_file(&format!("maps/{file}"))).expect("shipped map");
        let rows = try_experiment(&map, &Params::paper_improved(), &FuzzySystem::paper())
            .expect("paper parameters");
        assert_eq!(rows.len(), 6, "{file}");
        for row in &rows {
            let m = row.metrics;
            assert!(m.outcome.is_some(), "{file}: {row:?}");
            // The planner knows the whole map, so it never collides.
            assert_ne!(m.outcome, Some(Outcome::Collided), "{file}: {row:?}");
            assert!(m.min_clearance_m.is_finite() && m.path_length_m.is_finite());
        }
        let shown = readme_rows(&readme, heading);
        assert_eq!(
            shown.len(),
            rows.len(),
            "{file}: README rows under {heading}"
        );
        for (row, cells) in rows.iter().zip(&shown) {
            let expected = expected_cells(row);
            assert_eq!(
                &cells[..5],
                &expected[..],
                "{file}: README row differs from `dwa-studio experiment`"
            );
        }
    }
}
