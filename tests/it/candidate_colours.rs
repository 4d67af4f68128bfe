//! Colouring the candidates by one term: the toolbar's "colour by" control lists only the
//! terms the planner weights, and a choice recolours the canvas's candidates (pixels of the
//! whole window rendered offscreen) and reaches velocity space.

use crate::common::app::{harness, map1_app};

use dwa_planner::{Params, Run};
use dwa_studio::app::{render_app_ui, App};
use dwa_studio::ui::ColourBy;
use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use egui_kittest::Harness;
use image::RgbaImage;

/// Opens the "colour by" combo box of the toolbar (the one whose value is `current`).
fn open_colour_by(h: &mut Harness<'_, App>, current: &str) {
    h.get_by(|node| node.role() == Role::ComboBox && node.value().as_deref() == Some(current))
        .click();
    h.run();
}

/// The entries of the open combo box among every choice's label.
fn listed(h: &Harness<'_, App>, params: &Params) -> Vec<ColourBy> {
    ColourBy::ALL
        .into_iter()
        .filter(|c| {
            h.query_all_by_label(&c.label(params))
                .any(|n| n.accesskit_node().role() != Role::ComboBox)
        })
        .collect()
}

#[test]
fn the_control_lists_only_the_planners_terms_and_sets_the_colouring() {
    let mut h = harness(map1_app());
    h.run();
    let improved = h.state().state.run.params().clone();
    assert!(improved.improvements.goal_term && improved.improvements.smooth_velocity);
    open_colour_by(&mut h, "score G");
    assert_eq!(
        listed(&h, &improved),
        [
            ColourBy::Score,
            ColourBy::Head,
            ColourBy::Dist,
            ColourBy::Vel,
            ColourBy::Goal
        ]
    );
    assert!(h.query_by_label("vel' (γ)").is_some());
    h.get_by_label("dist (β)").click();
    h.run();
    assert_eq!(h.state().canvas.view.colour_by, ColourBy::Dist);

    // The original planner (Eq. 6): vel instead of vel', no goal term.
    h.state_mut()
        .state
        .set_params(Params::paper_original(0.8, 0.3));
    h.run();
    let original = h.state().state.run.params().clone();
    open_colour_by(&mut h, "dist (β)");
    assert_eq!(
        listed(&h, &original),
        [
            ColourBy::Score,
            ColourBy::Head,
            ColourBy::Dist,
            ColourBy::Vel
        ]
    );
    assert!(h.query_by_label("vel (γ)").is_some());
    assert!(h.query_by_label("goal (θ)").is_none());
    h.get_by_label("head (α)").click();
    h.run();
    assert_eq!(h.state().canvas.view.colour_by, ColourBy::Head);

    // Guided with a path weight: the path term joins the list.
    let guided = Params {
        guided: true,
        path_weight: 0.5,
        ..original
    };
    h.state_mut().state.set_params(guided.clone());
    h.run();
    open_colour_by(&mut h, "head (α)");
    assert!(listed(&h, &guided).contains(&ColourBy::Path));
    h.get_by_label("path (path weight)").click();
    h.run();
    assert_eq!(h.state().canvas.view.colour_by, ColourBy::Path);

    // Back to the paper's local planner: the path term is gone, the colouring falls back.
    h.state_mut().state.set_params(Params::paper_improved());
    h.run();
    assert_eq!(h.state().canvas.view.colour_by, ColourBy::Score);
}

/// The screen rectangle (pixels, scale 1) round the shown cycle's candidates, a little inside
/// their extent so that only trajectory pixels and the map under them are compared.
fn candidate_box(app: &App) -> (u32, u32, u32, u32) {
    let run: &Run = &app.state.run;
    let record = run.trace().last().expect("cycles ran");
    let candidates = record
        .candidates
        .as_ref()
        .expect("the app captures candidates");
    let mut points = vec![[record.pose.x, record.pose.y]];
    points.extend(candidates.iter().map(|c| [c.endpoint.x, c.endpoint.y]));
    let screen: Vec<egui::Pos2> = points
        .iter()
        .map(|&p| app.canvas.screen_from_world(p).expect("canvas laid out"))
        .collect();
    let min_x = screen.iter().map(|p| p.x).fold(f32::INFINITY, f32::min);
    let max_x = screen.iter().map(|p| p.x).fold(f32::NEG_INFINITY, f32::max);
    let min_y = screen.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let max_y = screen.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
    (
        min_x.floor() as u32,
        min_y.floor() as u32,
        max_x.ceil() as u32,
        max_y.ceil() as u32,
    )
}

/// Pixels that differ between `a` and `b` inside `area`.
fn differing(a: &RgbaImage, b: &RgbaImage, area: (u32, u32, u32, u32)) -> usize {
    let (x0, y0, x1, y1) = area;
    let mut n = 0;
    for y in y0..=y1 {
        for x in x0..=x1 {
            if a.get_pixel(x, y) != b.get_pixel(x, y) {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn a_term_recolours_the_canvas_candidates() {
    let mut app = map1_app();
    for _ in 0..60 {
        app.state.step_once();
    }
    let render = |app: &mut App, colour: ColourBy| {
        app.canvas.view.colour_by = colour;
        render_app_ui(app, 1280, 800, 1.0, 3).expect("offscreen ui")
    };
    let score = render(&mut app, ColourBy::Score);
    let area = candidate_box(&app);
    let (x0, y0, x1, y1) = area;
    assert!(x1 > x0 + 10 && y1 > y0 + 5, "candidates span {area:?}");
    let dist = render(&mut app, ColourBy::Dist);
    let head = render(&mut app, ColourBy::Head);
    let again = render(&mut app, ColourBy::Score);
    let size = ((x1 - x0 + 1) * (y1 - y0 + 1)) as usize;
    let score_dist = differing(&score, &dist, area);
    let dist_head = differing(&dist, &head, area);
    assert!(
        score_dist * 50 > size,
        "dist recolours {score_dist} of {size} pixels"
    );
    assert!(
        dist_head * 50 > size,
        "head and dist differ in {dist_head} of {size} pixels"
    );
    assert_eq!(differing(&score, &again, area), 0, "back to the score");
    // The map away from the candidates is the same whatever they are coloured by.
    let goal = app.state.map.goal;
    let at = app.canvas.screen_from_world(goal).expect("canvas laid out");
    let (gx, gy) = (at.x as u32, at.y as u32);
    assert_eq!(score.get_pixel(gx, gy), dist.get_pixel(gx, gy));
    if let Some(dir) = std::env::var_os("DWA_COLOUR_BY_PNGS") {
        let dir = std::path::PathBuf::from(dir);
        for (name, image) in [("score", &score), ("dist", &dist), ("head", &head)] {
            image
                .save(dir.join(format!("colour-by-{name}.png")))
                .expect("save");
        }
    }
}

#[test]
fn velocity_space_is_coloured_and_labelled_by_the_same_choice() {
    use dwa_studio::ui::candidate_colours::{colour_range, legend_text};
    use dwa_studio::ui::velocity_space::velocity_space_ui;
    let mut app = map1_app();
    for _ in 0..60 {
        app.state.step_once();
    }
    let trace = app.state.run.trace();
    let record = trace.last().expect("cycles ran").clone();
    let current = trace[trace.len() - 2].twist;
    let params = app.state.run.params().clone();
    let range = colour_range(&record, ColourBy::Dist).expect("admissible candidates");
    let expected = legend_text(ColourBy::Dist, range, &params);
    assert!(expected.starts_with("dist normalised"), "{expected}");
    let shown = record.clone();
    let shown_params = params.clone();
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(520.0, 420.0))
        .build_ui(move |ui| {
            velocity_space_ui(
                ui,
                Some(&shown),
                current,
                &shown_params,
                None,
                ColourBy::Dist,
            );
        });
    h.run();
    let _ = h.get_by_label(&expected);
    let by_dist = h.render().expect("velocity space renders");
    // The same cycle coloured by the score: the samples change colour.
    let (shown, shown_params) = (record.clone(), params.clone());
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(520.0, 420.0))
        .build_ui(move |ui| {
            velocity_space_ui(
                ui,
                Some(&shown),
                current,
                &shown_params,
                None,
                ColourBy::Score,
            );
        });
    h.run();
    let by_score = h.render().expect("velocity space renders");
    let changed = by_dist
        .pixels()
        .zip(by_score.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > 200, "{changed} pixels changed");
    if let Some(dir) = std::env::var_os("DWA_COLOUR_BY_PNGS") {
        let dir = std::path::PathBuf::from(dir);
        by_dist
            .save(dir.join("velocity-space-dist.png"))
            .expect("save");
    }
    // A term the planner does not weight falls back to the score's line.
    let score_range = colour_range(&record, ColourBy::Score).expect("admissible candidates");
    let original = Params::paper_original(0.8, 0.3);
    let score_text = legend_text(ColourBy::Score, score_range, &original);
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(520.0, 420.0))
        .build_ui(move |ui| {
            velocity_space_ui(ui, Some(&record), current, &original, None, ColourBy::Goal);
        });
    h.run();
    let _ = h.get_by_label(&score_text);
}
