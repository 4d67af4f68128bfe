//! UI tests of the panels in `dwa_studio::ui` (egui_kittest): each panel is rendered from a
//! real cycle of a short planner run on the built-in Map 1 and must show that cycle's values;
//! controls must keep the parameters valid. Snapshot images go to `tests/snapshots/`
//! (regenerate with `UPDATE_SNAPSHOTS=1 cargo test --test it panels::`).

use dwa_planner::{
    builtin_map1, CycleRecord, FuzzySystem, Improvements, OutputId, Params, Run, Twist,
};
use dwa_studio::ui::{
    candidate_inspector, fuzzy_editor, fuzzy_panel, fuzzy_views, metrics_panel, params_panel,
    plots, timeline, velocity_space, ColourBy,
};
use egui::accesskit::Role;
use egui::Vec2;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use egui_kittest::Harness;

/// A run on the built-in Map 1 (the paper's dense-obstacle map) for `cycles` cycles with
/// candidates captured.
fn short_run(params: Params, cycles: usize) -> Run {
    let map = builtin_map1();
    let mut run = Run::new(&map, params, FuzzySystem::paper()).expect("valid run");
    run.set_capture_candidates(true);
    for _ in 0..cycles {
        if run.step().is_some() {
            break;
        }
    }
    run
}

fn improved_run(cycles: usize) -> Run {
    short_run(Params::paper_improved(), cycles)
}

fn last_record(run: &Run) -> CycleRecord {
    run.trace().last().cloned().expect("at least one cycle")
}

// ---------------------------------------------------------------------------------------------
// Planner panel

/// The panel's state in a test: the parameters and how many frames reported a change.
struct ParamsState {
    params: Params,
    changes: usize,
}

fn params_harness(params: Params) -> Harness<'static, ParamsState> {
    Harness::builder()
        .with_size(Vec2::new(420.0, 980.0))
        .build_ui_state(
            |ui, state: &mut ParamsState| {
                if params_panel::params_ui(ui, &mut state.params) {
                    state.changes += 1;
                }
            },
            ParamsState { params, changes: 0 },
        )
}

#[test]
fn paper_defaults_button_restores_paper_improved() {
    let mut params = Params::paper_original(1.7, 0.4);
    params.v_max_mps = 2.5;
    params.robot_radius_m = 0.5;
    params.sensor_range_m = Some(3.0);
    let mut harness = params_harness(params);
    harness.run();
    assert_eq!(
        harness.state().changes,
        0,
        "showing the panel changes nothing"
    );
    assert_ne!(harness.state().params, Params::paper_improved());
    harness.get_by_label("Paper defaults").click();
    harness.run();
    assert_eq!(harness.state().params, Params::paper_improved());
    assert_eq!(harness.state().changes, 1, "the reset is reported once");
}

#[test]
fn showing_paper_parameters_reports_no_change() {
    // Degree/radian conversion must never report a change the user did not make.
    for params in [Params::paper_improved(), Params::paper_original(0.8, 0.3)] {
        let mut harness = params_harness(params.clone());
        harness.run_steps(5);
        assert_eq!(harness.state().changes, 0);
        assert_eq!(harness.state().params, params);
    }
}

#[test]
fn angles_are_shown_in_degrees_and_stored_in_radians() {
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    let omega_max = harness.get_by_label("ω max");
    let shown = omega_max
        .accesskit_node()
        .numeric_value()
        .expect("a number");
    assert!((shown - 45.0).abs() < 1e-9, "shown {shown}");
    omega_max.set_value_accesskit(30.0);
    harness.run();
    let stored = harness.state().params.omega_max_radps;
    assert!(
        (stored - 30f64.to_radians()).abs() < 1e-12,
        "stored {stored}"
    );
    assert!(harness.state().changes >= 1);
}

#[test]
fn presets_set_the_three_switches() {
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    harness.get_by_label("Original DWA").click();
    harness.run();
    assert_eq!(harness.state().params.improvements, Improvements::NONE);
    harness.get_by_label("goal term θ·goal (Eq. 8)").click();
    harness.run();
    let imp = harness.state().params.improvements;
    assert!(imp.goal_term && !imp.smooth_velocity && !imp.fuzzy_weights);
    assert_eq!(params_panel::Preset::of(&imp), params_panel::Preset::Custom);
    harness.get_by_label("Improved DWA").click();
    harness.run();
    assert_eq!(harness.state().params.improvements, Improvements::ALL);
}

/// Every drag value of the panel pushed to absurd values (both ends) leaves valid parameters.
#[test]
fn drag_values_cannot_leave_their_ranges() {
    let mut start = Params::paper_original(1.0, 1.0);
    // Enable every control: the fixed weights need fuzzy off, θ needs the goal term, l needs
    // vel', the sensor range needs the sensor on.
    start.improvements = Improvements {
        smooth_velocity: true,
        goal_term: true,
        fuzzy_weights: false,
    };
    start.sensor_range_m = Some(5.0);
    let mut harness = params_harness(start);
    harness.run();
    let labels: Vec<String> = harness
        .query_all_by_role(Role::SpinButton)
        .filter_map(|node| node.accesskit_node().label())
        .collect();
    assert!(
        labels.len() >= 21 && labels.iter().any(|l| l == "sensor range"),
        "expected every parameter, found {labels:?}"
    );
    for extreme in [1e12, -1e12, 0.0, 1e-12] {
        for label in &labels {
            let node = harness.get_by_label(label);
            node.set_value_accesskit(extreme);
            harness.run();
            let params = &harness.state().params;
            assert_eq!(
                params.validate(),
                Ok(()),
                "after setting {label:?} to {extreme}"
            );
        }
    }
    let params = &harness.state().params;
    assert!(params.l_penalty < 1.0);
    assert!(params.v_min_mps <= params.v_max_mps);
    assert!(params.predict_time_s >= params.dt_s);
}

#[test]
fn l_penalty_is_capped_below_one() {
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    harness
        .get_by_label("l velocity-change penalty")
        .set_value_accesskit(5.0);
    harness.run();
    let l = harness.state().params.l_penalty;
    assert!(l < 1.0 && l > 0.9, "l = {l}");
}

#[test]
fn sampling_section_counts_the_papers_95_candidates() {
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    // 5 × 19 = 95 candidates mid-range with the paper's Tables 2–3.
    harness.get_by_label("5 × 19 = 95 candidates mid-window, 30 poses each");
}

#[test]
fn params_panel_snapshot() {
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    harness.fit_contents();
    harness.snapshot("params_panel");
}

#[test]
fn polygon_footprint_editor_snapshot() {
    let mut params = Params::paper_improved();
    params.footprint = dwa_planner::Footprint::Polygon {
        vertices_m: vec![[0.35, 0.0], [0.1, 0.22], [-0.2, 0.2], [-0.2, -0.2]],
    };
    let mut harness = params_harness(params);
    harness.run();
    harness.fit_contents();
    harness.snapshot("params_polygon_footprint");
}

// ---------------------------------------------------------------------------------------------
// Fuzzy gauges and rules

#[test]
fn gauges_show_this_cycles_weights_and_inputs() {
    let run = improved_run(40);
    let record = last_record(&run);
    let fuzzy = FuzzySystem::paper();
    let shown = record.clone();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(300.0, 220.0))
        .build_ui(move |ui| fuzzy_panel::fuzzy_gauges_ui(ui, Some(&shown), &fuzzy, true));
    harness.run();
    let w = record.weights;
    for (symbol, value) in [
        ("β", w.beta),
        ("γ", w.gamma),
        ("θ", w.theta),
        ("α", w.alpha),
    ] {
        let name = fuzzy_panel::gauge_name(symbol, value);
        let node = harness.get_by_label(&name);
        let bar_value = node.accesskit_node().numeric_value().expect("gauge value");
        assert!((bar_value - value).abs() < 1e-12 || symbol != "α", "{name}");
    }
    // The fuzzy weights moved away from the fixed defaults: the gauges show the trace.
    assert!(w.beta != 1.0 || w.gamma != 1.0 || w.theta != 1.0);
    harness.get_by_label(&format!("d_o = {:.2} m", record.d_o_m));
    harness.get_by_label(&format!("d_g = {:.2} m", record.d_g_m));
    harness.fit_contents();
    harness.snapshot("fuzzy_gauges");
}

#[test]
fn rules_table_shows_this_cycles_firing_strengths() {
    let run = improved_run(40);
    let record = last_record(&run);
    let fuzzy = FuzzySystem::paper();
    assert_eq!(record.rule_strengths.len(), 9);
    assert!(record.rule_strengths.iter().any(|&s| s > 0.0));
    let strengths = record.rule_strengths.clone();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(380.0, 300.0))
        .build_ui(move |ui| fuzzy_panel::rules_ui(ui, &fuzzy, &strengths));
    harness.run();
    for (i, &s) in record.rule_strengths.iter().enumerate() {
        let name = fuzzy_panel::rule_strength_name(i, s);
        let node = harness.get_by_label(&name);
        assert_eq!(
            node.accesskit_node().numeric_value(),
            Some(s),
            "rule {}",
            i + 1
        );
    }
    let strongest = fuzzy_panel::strongest_rule(&record.rule_strengths).expect("a rule fired");
    let max = record
        .rule_strengths
        .iter()
        .cloned()
        .fold(f64::MIN, f64::max);
    assert_eq!(record.rule_strengths[strongest], max);
    harness.fit_contents();
    harness.snapshot("fuzzy_rules");
}

#[test]
fn gauges_without_a_cycle_show_dashes() {
    let fuzzy = FuzzySystem::paper();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(300.0, 220.0))
        .build_ui(move |ui| fuzzy_panel::fuzzy_gauges_ui(ui, None, &fuzzy, true));
    harness.run();
    harness.get_by_label("β = —");
    harness.get_by_label("d_o = — m");
}

// ---------------------------------------------------------------------------------------------
// Plots and metrics

#[test]
fn plots_render_a_trace_and_a_click_selects_a_cycle() {
    let run = improved_run(60);
    let trace: Vec<CycleRecord> = run.trace().to_vec();
    let count = trace.len();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(1000.0, 220.0))
        .build_ui_state(
            move |ui, clicked: &mut Option<usize>| {
                if let Some(cycle) = plots::plots_ui(ui, &trace, Some(30)) {
                    *clicked = Some(cycle);
                }
            },
            None,
        );
    harness.run();
    harness.snapshot("plots");
    // Click in the middle of the first plot (v(t)): its time axis spans the run.
    let pos = egui::pos2(125.0, 120.0);
    harness.hover_at(pos);
    harness.run();
    harness.event(egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    harness.step();
    harness.event(egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    harness.run();
    let clicked = harness.state().expect("a click on a plot selects a cycle");
    assert!(
        clicked > 0 && clicked < count - 1,
        "clicked {clicked} of {count}"
    );
}

#[test]
fn compare_plots_overlay_two_runs() {
    let improved = improved_run(60);
    let original = short_run(Params::paper_original(0.8, 0.3), 60);
    let a: Vec<CycleRecord> = improved.trace().to_vec();
    let b: Vec<CycleRecord> = original.trace().to_vec();
    let selected = a[30].time_s;
    let mut harness = Harness::builder()
        .with_size(Vec2::new(1000.0, 220.0))
        .build_ui(move |ui| {
            plots::compare_plots_ui(ui, &[("improved", &a), ("original", &b)], Some(selected));
        });
    harness.run();
    // The run legend names both runs.
    harness.get_by_label("improved");
    harness.get_by_label("original");
    harness.snapshot("compare_plots");
}

#[test]
fn nearest_cycle_picks_the_closest_time() {
    let run = improved_run(10);
    let trace = run.trace();
    assert_eq!(plots::nearest_cycle(&[], 1.0), None);
    assert_eq!(plots::nearest_cycle(trace, -5.0), Some(0));
    assert_eq!(plots::nearest_cycle(trace, 1e9), Some(trace.len() - 1));
    let t = trace[4].time_s + 0.4 * (trace[5].time_s - trace[4].time_s);
    assert_eq!(plots::nearest_cycle(trace, t), Some(4));
    assert_eq!(plots::nearest_cycle(trace, f64::NAN), None);
}

#[test]
fn metrics_box_shows_the_runs_metrics() {
    let run = improved_run(80);
    let metrics = run.metrics();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(300.0, 260.0))
        .build_ui(move |ui| metrics_panel::metrics_ui(ui, &metrics));
    harness.run();
    harness.get_by_label(&metrics.steps.to_string());
    harness.get_by_label(&format!("{:.2}", metrics.path_length_m));
    harness.get_by_label(&format!("{:.3}", metrics.min_clearance_m));
    let (outcome, _) = metrics_panel::outcome_text(metrics.outcome);
    harness.get_by_label(outcome);
    harness.fit_contents();
    harness.snapshot("metrics");
}

#[test]
fn metrics_table_compares_runs_and_marks_failures() {
    let going = improved_run(50).metrics();
    let mut short = Params::paper_original(0.8, 0.3);
    short.max_steps = 20;
    let mut failed_run = short_run(short, 0);
    let failed = failed_run.run_to_end();
    assert_eq!(failed.outcome, Some(dwa_planner::Outcome::Timeout));
    let mut harness = Harness::builder()
        .with_size(Vec2::new(360.0, 250.0))
        .build_ui(move |ui| {
            metrics_panel::metrics_table_ui(
                ui,
                "t",
                &[("improved", &going), ("original", &failed)],
            );
        });
    harness.run();
    harness.get_by_label("improved");
    harness.get_by_label("original");
    harness.get_by_label("timeout");
    harness.get_by_label(&going.steps.to_string());
    harness.get_by_label(&format!("{:.2}", going.path_length_m));
    // The failed run's path figures read "/", as in the paper's tables.
    assert!(harness.query_all_by_label("/").count() >= 5);
    harness.run_steps(4);
    harness.snapshot("metrics_table");
}

// ---------------------------------------------------------------------------------------------
// Teaching views

/// The cycle of a run with the most colliding candidates (so the views have all kinds).
fn rich_record(run: &Run) -> (usize, CycleRecord) {
    let (index, record) = run
        .trace()
        .iter()
        .enumerate()
        .max_by_key(|(_, r)| {
            r.candidates.as_ref().map_or(0, |c| {
                c.iter().filter(|c| c.colliding || !c.admissible).count()
            })
        })
        .expect("cycles");
    (index, record.clone())
}

#[test]
fn velocity_space_shows_this_cycles_window_and_command() {
    let run = improved_run(120);
    let (index, record) = rich_record(&run);
    let current = if index == 0 {
        Twist::default()
    } else {
        run.trace()[index - 1].twist
    };
    let params = run.params().clone();
    let shown = record.clone();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(520.0, 420.0))
        .build_ui_state(
            move |ui, hovered: &mut Option<usize>| {
                let response = velocity_space::velocity_space_ui(
                    ui,
                    Some(&shown),
                    current,
                    &params,
                    None,
                    ColourBy::Score,
                );
                *hovered = response.hovered;
            },
            None,
        );
    harness.run();
    let v = format!("v = {:.3} m/s", record.twist.v_mps);
    let text = harness
        .get_by_label_contains(&v)
        .accesskit_node()
        .value()
        .unwrap_or_default()
        .to_string();
    assert!(
        text.contains(&format!("{} candidates", record.candidate_count)),
        "{text}"
    );
    assert!(
        text.contains(&format!("{} admissible", record.admissible_count)),
        "{text}"
    );
    let candidates = record.candidates.as_ref().expect("captured");
    assert!(
        candidates.iter().any(|c| !c.admissible),
        "the block ahead refuses some"
    );
    harness.snapshot("velocity_space");
    // Moving the pointer down the middle of the plot passes over samples: each one hovered
    // is reported by its index in the record's candidates.
    let mut hovered = Vec::new();
    for step in 0..80 {
        harness.hover_at(egui::pos2(270.0, 40.0 + 4.0 * step as f32));
        harness.run();
        if let Some(i) = *harness.state() {
            hovered.push(i);
        }
    }
    assert!(!hovered.is_empty(), "no sample was hovered");
    assert!(hovered.iter().all(|&i| i < candidates.len()));
}

/// The views read in egui's light theme as well (colours taken from the theme where they
/// must contrast with the background).
#[test]
fn views_in_the_light_theme() {
    let run = improved_run(120);
    let (index, record) = rich_record(&run);
    let current = run.trace()[index.saturating_sub(1)].twist;
    let params = run.params().clone();
    let fuzzy = FuzzySystem::paper();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(900.0, 470.0))
        .with_theme(egui::Theme::Light)
        .build_ui(move |ui| {
            ui.horizontal_top(|ui| {
                ui.vertical(|ui| {
                    ui.set_width(500.0);
                    velocity_space::velocity_space_ui(
                        ui,
                        Some(&record),
                        current,
                        &params,
                        record.chosen_index,
                        ColourBy::Score,
                    );
                });
                ui.vertical(|ui| {
                    fuzzy_panel::fuzzy_gauges_ui(ui, Some(&record), &fuzzy, true);
                    fuzzy_panel::rules_ui(ui, &fuzzy, &record.rule_strengths);
                });
            });
        });
    harness.run();
    harness.snapshot("views_light");
}

#[test]
fn candidate_breakdown_sums_to_the_planners_score() {
    let run = improved_run(120);
    let params = run.params().clone();
    let mut checked = 0;
    for record in run.trace() {
        let candidates = record.candidates.as_ref().expect("captured");
        for (i, c) in candidates.iter().enumerate().filter(|(_, c)| c.admissible) {
            let b = candidate_inspector::breakdown(record, i, &params).expect("breakdown");
            assert!(
                (b.total - c.score).abs() <= 1e-9 * c.score.abs().max(1.0),
                "cycle at {} s candidate {i}: {} vs {}",
                record.time_s,
                b.total,
                c.score
            );
            checked += 1;
        }
        if let Some(chosen) = record.chosen_index {
            let b = candidate_inspector::breakdown(record, chosen, &params).expect("breakdown");
            assert_eq!(b.rank, Some(1), "the chosen candidate is the best");
        }
    }
    assert!(checked > 1000, "checked {checked}");
}

/// Shows the inspector for the chosen or a refused candidate of a rich cycle and checks that
/// it explains it; one snapshot each.
fn inspect_candidate(chosen: bool) {
    let run = improved_run(120);
    let (_, record) = rich_record(&run);
    let params = run.params().clone();
    let candidates = record.candidates.clone().expect("captured");
    let index = if chosen {
        record.chosen_index.expect("not braking")
    } else {
        candidates
            .iter()
            .position(|c| !c.admissible)
            .expect("a refused candidate")
    };
    let shown = record.clone();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(460.0, 260.0))
        .build_ui(move |ui| {
            candidate_inspector::candidate_inspector_ui(ui, &shown, index, &params)
        });
    harness.run();
    let c = &candidates[index];
    let v = format!(
        "v = {:.3} m/s, ω = {:.2} °/s",
        c.twist.v_mps,
        c.twist.omega_radps.to_degrees()
    );
    harness.get_by_label(&v);
    harness.fit_contents();
    if chosen {
        assert!(c.admissible);
        harness.get_by_label_contains("Admissible");
        harness.get_by_label_contains(&format!("G = {:.5}", c.score));
        harness.snapshot("candidate_inspector");
    } else {
        harness.get_by_label_contains("Not admissible");
        harness.get_by_label_contains("G = −∞");
        harness.snapshot("candidate_inspector_refused");
    }
}

#[test]
fn candidate_inspector_explains_the_chosen_candidate() {
    inspect_candidate(true);
}

#[test]
fn candidate_inspector_explains_a_refused_candidate() {
    inspect_candidate(false);
}

#[test]
fn fuzzy_views_show_this_cycles_inference() {
    let run = improved_run(60);
    let trace: Vec<CycleRecord> = run.trace().to_vec();
    let cycle = 40;
    let record = trace[cycle].clone();
    let fuzzy = FuzzySystem::paper();
    let mut views = fuzzy_views::FuzzyViews::new();
    let mut harness = Harness::builder()
        .with_size(Vec2::new(1100.0, 820.0))
        .build_ui(move |ui| views.ui(ui, &fuzzy, &trace, Some(cycle)));
    harness.run();
    // The centroid the view draws is the weight the planner used.
    let w = record.weights;
    for (output, value) in [
        (OutputId::Beta, w.beta),
        (OutputId::Gamma, w.gamma),
        (OutputId::Theta, w.theta),
    ] {
        harness.get_by_label(&fuzzy_views::centroid_caption(output, value));
    }
    harness.get_by_label_contains(&format!("d_o = {:.2} m", record.d_o_m));
    harness.get_by_label_contains(&format!("d_g = {:.2} m", record.d_g_m));
    for (i, &s) in record.rule_strengths.iter().enumerate() {
        harness.get_by_label(&fuzzy_panel::rule_strength_name(i, s));
    }
    harness.snapshot("fuzzy_views");
}

/// Editing the fuzzy system (as the editor does) changes what the views draw at once: the
/// cached controller and surfaces follow the new system.
#[test]
fn fuzzy_views_follow_an_edited_system() {
    let run = improved_run(60);
    let trace: Vec<CycleRecord> = run.trace().to_vec();
    let cycle = 40;
    let strengths = trace[cycle].rule_strengths.clone();
    let strongest = fuzzy_panel::strongest_rule(&strengths).expect("a rule fired");
    struct State {
        views: fuzzy_views::FuzzyViews,
        fuzzy: FuzzySystem,
        trace: Vec<CycleRecord>,
    }
    let mut harness = Harness::builder()
        .with_size(Vec2::new(1100.0, 820.0))
        .build_ui_state(
            move |ui, s: &mut State| s.views.ui(ui, &s.fuzzy, &s.trace, Some(cycle)),
            State {
                views: fuzzy_views::FuzzyViews::new(),
                fuzzy: FuzzySystem::paper(),
                trace,
            },
        );
    harness.run();
    let before = FuzzySystem::paper()
        .compile()
        .expect("valid")
        .centroid(OutputId::Beta, &strengths);
    harness.get_by_label(&fuzzy_views::centroid_caption(OutputId::Beta, before));
    // The strongest rule now concludes β is S instead of what Table 1 says.
    let mut edited = FuzzySystem::paper();
    edited.rules[strongest].beta = if edited.rules[strongest].beta == "S" {
        "L"
    } else {
        "S"
    }
    .to_owned();
    let after = edited
        .compile()
        .expect("valid")
        .centroid(OutputId::Beta, &strengths);
    assert!(
        (after - before).abs() > 1e-3,
        "the edit changes β ({before} → {after})"
    );
    harness.state_mut().fuzzy = edited;
    harness.run();
    harness.get_by_label(&fuzzy_views::centroid_caption(OutputId::Beta, after));
}

#[test]
fn timeline_steps_scrubs_and_goes_live() {
    let mut harness = Harness::builder()
        .with_size(Vec2::new(700.0, 40.0))
        .build_ui_state(
            |ui, selected: &mut Option<usize>| {
                timeline::timeline_ui(ui, selected, 10, 0.1);
            },
            None,
        );
    harness.run();
    harness.get_by_label("‹").click();
    harness.run();
    assert_eq!(*harness.state(), Some(8));
    harness.get_by_label("«").click();
    harness.run();
    assert_eq!(*harness.state(), Some(0));
    harness
        .get_by_role_and_label(Role::Slider, "cycle")
        .set_value_accesskit(6.0);
    harness.run();
    assert_eq!(*harness.state(), Some(6));
    harness
        .get_by_role_and_label(Role::Slider, "cycle")
        .set_value_accesskit(99.0);
    harness.run();
    assert_eq!(*harness.state(), Some(9), "clamped to the last cycle");
    harness.get_by_label("Live").click();
    harness.run();
    assert_eq!(*harness.state(), None);
    harness.remove_cursor();
    harness.run();
    harness.snapshot("timeline");
}

/// The editor's test state: the applied system and the last action.
struct EditorState {
    editor: fuzzy_editor::FuzzyEditor,
    applied: FuzzySystem,
    last: fuzzy_editor::FuzzyEditorAction,
}

#[test]
fn fuzzy_editor_applies_valid_edits_only_and_restores_the_paper() {
    let paper = FuzzySystem::paper();
    let state = EditorState {
        editor: fuzzy_editor::FuzzyEditor::new(&paper),
        applied: paper.clone(),
        last: fuzzy_editor::FuzzyEditorAction::None,
    };
    let mut harness = Harness::builder()
        .with_size(Vec2::new(480.0, 900.0))
        .build_ui_state(
            |ui, s: &mut EditorState| {
                let action = s.editor.ui(ui, &mut s.applied);
                if action != fuzzy_editor::FuzzyEditorAction::None {
                    s.last = action;
                }
            },
            state,
        );
    harness.run();
    assert_eq!(
        harness.state().applied,
        paper,
        "opening the editor changes nothing"
    );
    harness.get_by_label("beta [0, 2]").click();
    harness.run();
    // Move the peak of β's M set: valid, applied.
    harness.get_by_label("beta M b").set_value_accesskit(1.25);
    harness.run();
    assert_eq!(harness.state().applied.beta.sets[1].b, 1.25);
    assert_eq!(
        harness.state().last,
        fuzzy_editor::FuzzyEditorAction::Applied
    );
    // Collapse β's S set to a point (a = b = c = 0): invalid, not applied.
    harness.get_by_label("beta S c").set_value_accesskit(0.0);
    harness.run();
    assert_eq!(
        harness.state().applied.beta.sets[0].c,
        1.0,
        "invalid edit not applied"
    );
    assert_eq!(harness.state().editor.draft().beta.sets[0].c, 0.0);
    harness.get_by_label_contains("not applied");
    harness.get_by_label("Restore paper").click();
    harness.run();
    assert_eq!(harness.state().applied, paper);
    // Rename β's L set to H: once the edit is finished, the rules that used L use H.
    let label_field = harness.get_by_label("beta set 3 label");
    label_field.focus();
    harness.run();
    harness
        .get_by_label("beta set 3 label")
        .set_text_value_accesskit("H");
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    let applied = &harness.state().applied;
    assert_eq!(applied.beta.sets[2].label, "H");
    let renamed: Vec<usize> = (0..9).filter(|&r| applied.rules[r].beta == "H").collect();
    let had_l: Vec<usize> = (0..9).filter(|&r| paper.rules[r].beta == "L").collect();
    assert_eq!(renamed, had_l);
    assert!(!had_l.is_empty());
    harness.get_by_label("Restore paper").click();
    harness.run();
    harness.get_by_label("Save").click();
    harness.run();
    assert_eq!(
        harness.state().last,
        fuzzy_editor::FuzzyEditorAction::Save(std::path::PathBuf::from("fuzzy.ron"))
    );
    harness.remove_cursor();
    harness.run();
    harness.fit_contents();
    harness.snapshot("fuzzy_editor");
}

#[test]
fn choosing_rectangle_sets_a_valid_rectangle_footprint() {
    use dwa_planner::Footprint;
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    assert_eq!(harness.state().params.footprint, Footprint::Disc);
    harness.get_by_label("rectangle").click();
    harness.run();
    let params = &harness.state().params;
    assert!(
        matches!(params.footprint, Footprint::Rectangle { .. }),
        "{:?}",
        params.footprint
    );
    assert_eq!(params.footprint.validate(), Ok(()));
    assert_eq!(params.validate(), Ok(()));
    assert_eq!(
        harness.state().changes,
        1,
        "the choice is reported as a change"
    );
    // Its drag values cannot make it invalid, whatever is typed.
    for extreme in [1e12, -1e12, 0.0] {
        for label in ["footprint length", "footprint width", "centre offset"] {
            harness.get_by_label(label).set_value_accesskit(extreme);
            harness.run();
            let params = &harness.state().params;
            assert_eq!(params.validate(), Ok(()), "{label} = {extreme}");
        }
    }
    harness.get_by_label("polygon").click();
    harness.run();
    harness.get_by_label("pentagon").click();
    harness.run();
    let params = &harness.state().params;
    assert!(
        matches!(&params.footprint, Footprint::Polygon { vertices_m } if vertices_m.len() == 5)
    );
    assert_eq!(params.validate(), Ok(()));
    harness.get_by_label("disc").click();
    harness.run();
    assert_eq!(harness.state().params.footprint, Footprint::Disc);
}

#[test]
fn polygon_vertices_are_edited_one_by_one_and_stay_convex() {
    use dwa_planner::Footprint;
    fn vertices(harness: &Harness<'static, ParamsState>) -> Vec<[f64; 2]> {
        match &harness.state().params.footprint {
            Footprint::Polygon { vertices_m } => vertices_m.clone(),
            other => panic!("expected a polygon, got {other:?}"),
        }
    }
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    harness.get_by_label("polygon").click();
    harness.run();
    let triangle = vertices(&harness);
    assert_eq!(triangle.len(), 3);
    assert_eq!(harness.get_all_by_label("x").count(), 3, "one x per vertex");
    // A triangle cannot lose a vertex: its remove buttons do nothing.
    harness
        .get_all_by_label("remove")
        .next()
        .expect("a remove button")
        .click();
    harness.run();
    assert_eq!(vertices(&harness), triangle);

    // Add a vertex: four, still valid, the old three kept in order around it.
    harness.get_by_label("add vertex").click();
    harness.run();
    let square_ish = vertices(&harness);
    assert_eq!(square_ish.len(), 4);
    assert_eq!(harness.state().params.validate(), Ok(()));
    assert!(triangle.iter().all(|v| square_ish.contains(v)));

    // Move one coordinate of one vertex: only that number changes.
    harness
        .get_all_by_label("x")
        .next()
        .expect("vertex 1 x")
        .set_value_accesskit(0.5);
    harness.run();
    let moved = vertices(&harness);
    assert_eq!(moved[0], [0.5, square_ish[0][1]]);
    assert_eq!(&moved[1..], &square_ish[1..]);

    // An edit that would dent the polygon is refused and said so; the polygon stays.
    let added = square_ish
        .iter()
        .position(|v| !triangle.contains(v))
        .expect("the added vertex");
    // Its y to 0 puts it inside the other three: a dent.
    harness
        .get_all_by_label("y")
        .nth(added)
        .expect("the added vertex's y")
        .set_value_accesskit(0.0);
    harness.run();
    assert_eq!(vertices(&harness), moved, "a dent is refused");
    assert!(harness
        .query_by_label_contains("edit refused: the polygon is not convex")
        .is_some());
    assert_eq!(harness.state().params.validate(), Ok(()));

    // Whatever is typed, the footprint stays valid.
    for extreme in [1e12, -1e12, 0.0, 0.3] {
        for (axis, index) in [("x", 1), ("y", 2), ("y", 0)] {
            harness
                .get_all_by_label(axis)
                .nth(index)
                .expect("a vertex field")
                .set_value_accesskit(extreme);
            harness.run();
            assert_eq!(
                harness.state().params.validate(),
                Ok(()),
                "{axis}{index} = {extreme}"
            );
        }
    }

    // Back to three: remove one; the remove buttons then do nothing again.
    harness
        .get_all_by_label("remove")
        .next()
        .expect("a remove button")
        .click();
    harness.run();
    assert_eq!(vertices(&harness).len(), 3);
    harness
        .get_all_by_label("remove")
        .next()
        .expect("a remove button")
        .click();
    harness.run();
    assert_eq!(vertices(&harness).len(), 3);
    assert_eq!(harness.state().params.validate(), Ok(()));
}

#[test]
fn the_global_path_switch_turns_guidance_on_and_its_rows_follow_it() {
    let mut harness = params_harness(Params::paper_improved());
    harness.run();
    assert!(!harness.state().params.guided);
    harness
        .get_by_label("Global path (guided navigation)")
        .click();
    harness.run();
    assert!(harness.state().params.guided);
    assert_eq!(harness.state().changes, 1);
    // The guidance rows are there and edit the guidance parameters.
    harness.get_by_label("Guided navigation").click();
    harness.run();
    let lookahead = harness.get_by_label("look-ahead");
    assert!(
        lookahead.value().is_some_and(|v| v.contains("1.5")),
        "{:?}",
        lookahead.value()
    );
}
