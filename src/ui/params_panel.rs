//! The planner panel: preset (original / improved), the three improvements as switches, and
//! every parameter of the paper's Tables 2–4 plus what the app adds (l, k, fixed weights,
//! footprint, tolerances, sensor range, normalisation, angular admissibility).
//!
//! Every control has a range chosen so that no combination it allows fails
//! [`Params::validate`]: the user cannot type an invalid planner. Angles are shown in degrees
//! (as in the paper's tables) and stored in radians.

use std::ops::RangeInclusive;

use dwa_planner::window::sample_count;
use dwa_planner::{Footprint, Improvements, MoverPlanning, Normalization, Params};
use egui::{CollapsingHeader, DragValue, Grid, RichText, Ui};

use super::help;
use super::palette;

/// Upper bound on the samples per window axis the resolution controls allow. With both axes
/// at this bound a cycle has about 810 000 candidates, below the planner's limit of 1 000 000.
const MAX_AXIS_SAMPLES: f64 = 900.0;

/// Which named preset the switches amount to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// The original DWA, Eq. (6): no improvement on.
    Original,
    /// The improved DWA, Eq. (9): all three on.
    Improved,
    /// Some improvements on, some off (an ablation).
    Custom,
}

impl Preset {
    /// The preset the switches of `improvements` amount to.
    pub fn of(improvements: &Improvements) -> Self {
        if *improvements == Improvements::ALL {
            Preset::Improved
        } else if *improvements == Improvements::NONE {
            Preset::Original
        } else {
            Preset::Custom
        }
    }
}

/// The planner panel. Returns `true` when any parameter changed this frame (so the app can
/// reset the run).
pub fn params_ui(ui: &mut Ui, params: &mut Params) -> bool {
    let before = params.clone();
    preset_ui(ui, params);
    ui.add_space(4.0);
    CollapsingHeader::new("Weights (Eqs. 6, 9)")
        .default_open(true)
        .show(ui, |ui| weights_ui(ui, params));
    CollapsingHeader::new("Robot (Table 2)")
        .default_open(true)
        .show(ui, |ui| robot_ui(ui, params));
    CollapsingHeader::new("Footprint")
        .default_open(true)
        .show(ui, |ui| footprint_ui(ui, params));
    CollapsingHeader::new("Sampling (Table 3)")
        .default_open(true)
        .show(ui, |ui| sampling_ui(ui, params));
    CollapsingHeader::new("Cost terms and admissibility")
        .default_open(true)
        .show(ui, |ui| cost_ui(ui, params));
    CollapsingHeader::new("Run and sensor")
        .default_open(true)
        .show(ui, |ui| run_ui(ui, params));
    CollapsingHeader::new("Guided navigation")
        .default_open(params.guided)
        .show(ui, |ui| guide_ui(ui, params));
    ui.add_space(4.0);
    ui.horizontal(|ui| {
        if ui
            .button("Paper defaults")
            .on_hover_text(help::PAPER_DEFAULTS)
            .clicked()
        {
            *params = Params::paper_improved();
        }
        if let Err(error) = params.validate() {
            // The ranges above should make this unreachable; say so plainly if it is not.
            ui.colored_label(palette::BAD, error.to_string());
        }
    });
    *params != before
}

fn preset_ui(ui: &mut Ui, params: &mut Params) {
    let preset = Preset::of(&params.improvements);
    ui.horizontal(|ui| {
        ui.label(RichText::new("Planner").strong());
        if ui
            .selectable_label(preset == Preset::Original, "Original DWA")
            .on_hover_text(help::PRESET_ORIGINAL)
            .clicked()
        {
            params.improvements = Improvements::NONE;
        }
        if ui
            .selectable_label(preset == Preset::Improved, "Improved DWA")
            .on_hover_text(help::PRESET_IMPROVED)
            .clicked()
        {
            params.improvements = Improvements::ALL;
        }
        if preset == Preset::Custom {
            ui.weak("(ablation)");
        }
    });
    let imp = &mut params.improvements;
    ui.checkbox(&mut imp.smooth_velocity, "vel' smooth velocity (Eq. 7)")
        .on_hover_text(help::SWITCH_SMOOTH_VELOCITY);
    ui.checkbox(&mut imp.goal_term, "goal term θ·goal (Eq. 8)")
        .on_hover_text(help::SWITCH_GOAL_TERM);
    ui.checkbox(&mut imp.fuzzy_weights, "fuzzy weights β, γ, θ (Table 1)")
        .on_hover_text(help::SWITCH_FUZZY);
    ui.checkbox(&mut params.guided, "Global path (guided navigation)")
        .on_hover_text(help::GUIDED);
    ui.horizontal(|ui| {
        ui.label("moving obstacles").on_hover_text(MOVERS_HELP);
        ui.radio_value(&mut params.movers, MoverPlanning::Static, "static")
            .on_hover_text(MOVERS_HELP);
        ui.radio_value(&mut params.movers, MoverPlanning::Predict, "predict")
            .on_hover_text(MOVERS_HELP);
    });
}

/// What the mover switch means.
const MOVERS_HELP: &str = "How the planner treats the map's moving obstacles. static: the \
classic DWA, each cycle sees them where they are now, as obstacles that do not move. predict: \
each predicted pose at time k·dt is checked against each mover extrapolated at constant \
velocity from its last two observed positions (drawn faint on the canvas). No effect on a map \
without movers.";

/// The guidance parameters (editable while guidance is on).
const GUIDE_ROWS: [NumberRow<Params>; 3] = [
    NumberRow {
        label: "look-ahead",
        hint: help::LOOKAHEAD,
        unit: " m",
        degrees: false,
        value: |p| &mut p.lookahead_m,
        range: |_, _| 0.2..=10.0,
        speed: 0.05,
        enabled: |p| p.guided,
    },
    NumberRow {
        label: "inflation",
        hint: help::INFLATION,
        unit: " m",
        degrees: false,
        value: |p| &mut p.inflation_m,
        range: |_, _| 0.05..=3.0,
        speed: 0.01,
        enabled: |p| p.guided,
    },
    NumberRow {
        label: "path weight",
        hint: help::PATH_WEIGHT,
        unit: "",
        degrees: false,
        value: |p| &mut p.path_weight,
        range: |_, _| 0.0..=5.0,
        speed: 0.01,
        enabled: |p| p.guided,
    },
];

fn guide_ui(ui: &mut Ui, params: &mut Params) {
    Grid::new("params_guide")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| number_rows(ui, &GUIDE_ROWS, params));
    ui.add_enabled(
        params.guided,
        egui::Checkbox::new(&mut params.recovery, "recovery (turn, back up, replan)"),
    )
    .on_hover_text(help::RECOVERY);
}

/// One number of a parameter grid: a label (with its help text) and a drag value named by
/// the label. The rows of each grid are a table ([`WEIGHT_ROWS`], [`ROBOT_ROWS`], …) over
/// the value they edit (`T`: the [`Params`], or the sides of a rectangle footprint).
struct NumberRow<T> {
    label: &'static str,
    hint: &'static str,
    /// The suffix shown after the value (`""`: none).
    unit: &'static str,
    /// The value is stored in radians and shown in degrees (`range` and `speed` in degrees).
    degrees: bool,
    /// Where the value lives.
    value: fn(&mut T) -> &mut f64,
    /// The values allowed, in the shown unit, from the target as it is when the row is shown
    /// and as it was when the grid began (earlier rows of the grid may have changed it).
    range: fn(&T, &T) -> RangeInclusive<f64>,
    /// Drag speed, in the shown unit per point.
    speed: f64,
    /// Whether the value can be edited (it is shown greyed out otherwise).
    enabled: fn(&T) -> bool,
}

fn always<T>(_: &T) -> bool {
    true
}

/// Shows `rows` of a grid over `target`, one grid row each.
fn number_rows<T: Clone>(ui: &mut Ui, rows: &[NumberRow<T>], target: &mut T) {
    let at_start = target.clone();
    for row in rows {
        let range = (row.range)(target, &at_start);
        let enabled = (row.enabled)(target);
        let value = (row.value)(target);
        if row.degrees {
            degrees_row(ui, row, value, range);
        } else {
            number_row(ui, row, value, range, enabled);
        }
    }
}

/// A row whose value is shown as it is stored, clamped to `range`.
fn number_row<T>(
    ui: &mut Ui,
    row: &NumberRow<T>,
    value: &mut f64,
    range: RangeInclusive<f64>,
    enabled: bool,
) {
    let label_response = ui.label(row.label).on_hover_text(row.hint);
    let drag = DragValue::new(value)
        .range(range)
        .speed(row.speed)
        .suffix(row.unit);
    ui.add_enabled(enabled, drag)
        .labelled_by(label_response.id)
        .on_hover_text(row.hint);
    ui.end_row();
}

/// A row for an angle or angular rate stored in radians and shown in degrees.
///
/// The value is written back only when it changed by more than rounding, so converting
/// back and forth can never report a change the user did not make.
fn degrees_row<T>(
    ui: &mut Ui,
    row: &NumberRow<T>,
    radians: &mut f64,
    range_deg: RangeInclusive<f64>,
) {
    let label_response = ui.label(row.label).on_hover_text(row.hint);
    let old_deg = radians.to_degrees();
    let mut deg = old_deg;
    ui.add(
        DragValue::new(&mut deg)
            .range(range_deg)
            .speed(row.speed)
            .suffix(row.unit),
    )
    .labelled_by(label_response.id)
    .on_hover_text(row.hint);
    if (deg - old_deg).abs() > 1e-9 * old_deg.abs().max(1.0) {
        *radians = deg.to_radians();
    }
    ui.end_row();
}

/// The range of every weight.
fn weight_range(_: &Params, _: &Params) -> RangeInclusive<f64> {
    0.0..=5.0
}

/// A weight in the usual range of the paper's weights.
const fn weight_row(
    label: &'static str,
    hint: &'static str,
    value: fn(&mut Params) -> &mut f64,
    enabled: fn(&Params) -> bool,
) -> NumberRow<Params> {
    NumberRow {
        label,
        hint,
        unit: "",
        degrees: false,
        value,
        range: weight_range,
        speed: 0.01,
        enabled,
    }
}

/// The weights of Eqs. (6) and (9); the fixed ones are greyed out while the fuzzy
/// controller sets them.
const WEIGHT_ROWS: [NumberRow<Params>; 4] = [
    weight_row("α heading", help::ALPHA, |p| &mut p.alpha, always),
    weight_row(
        "β clearance (fixed)",
        help::BETA_FIXED,
        |p| &mut p.beta,
        |p| !p.improvements.fuzzy_weights,
    ),
    weight_row(
        "γ velocity (fixed)",
        help::GAMMA_FIXED,
        |p| &mut p.gamma,
        |p| !p.improvements.fuzzy_weights,
    ),
    weight_row(
        "θ goal (fixed)",
        help::THETA_FIXED,
        |p| &mut p.theta,
        |p| p.improvements.goal_term && !p.improvements.fuzzy_weights,
    ),
];

/// The robot of Table 2. Each limit's range keeps it on the right side of its partner, so
/// v min ≤ v max and ω min ≤ ω max whatever is dragged.
const ROBOT_ROWS: [NumberRow<Params>; 7] = [
    NumberRow {
        label: "v max",
        hint: help::V_MAX,
        unit: " m/s",
        degrees: false,
        value: |p| &mut p.v_max_mps,
        range: |p, _| p.v_min_mps.max(0.05)..=5.0,
        speed: 0.01,
        enabled: always,
    },
    NumberRow {
        label: "v min",
        hint: help::V_MIN,
        unit: " m/s",
        degrees: false,
        value: |p| &mut p.v_min_mps,
        range: |p, at_start| -2.0..=at_start.v_max_mps.min(p.v_max_mps),
        speed: 0.01,
        enabled: always,
    },
    NumberRow {
        label: "ω max",
        hint: help::OMEGA_MAX,
        unit: " °/s",
        degrees: true,
        value: |p| &mut p.omega_max_radps,
        range: |p, _| p.omega_min_radps.to_degrees().max(1.0)..=360.0,
        speed: 0.5,
        enabled: always,
    },
    NumberRow {
        label: "ω min",
        hint: help::OMEGA_MIN,
        unit: " °/s",
        degrees: true,
        value: |p| &mut p.omega_min_radps,
        range: |p, _| -360.0..=p.omega_max_radps.to_degrees(),
        speed: 0.5,
        enabled: always,
    },
    NumberRow {
        label: "a_v linear accel.",
        hint: help::ACCEL_V,
        unit: " m/s²",
        degrees: false,
        value: |p| &mut p.accel_v_mps2,
        range: |_, _| 0.01..=2.0,
        speed: 0.01,
        enabled: always,
    },
    NumberRow {
        label: "a_ω angular accel.",
        hint: help::ACCEL_OMEGA,
        unit: " °/s²",
        degrees: true,
        value: |p| &mut p.accel_omega_radps2,
        range: |_, _| 1.0..=360.0,
        speed: 0.5,
        enabled: always,
    },
    NumberRow {
        label: "robot radius",
        hint: help::ROBOT_RADIUS,
        unit: " m",
        degrees: false,
        value: |p| &mut p.robot_radius_m,
        range: |_, _| 0.05..=1.0,
        speed: 0.005,
        enabled: always,
    },
];

/// The sides of a rectangle footprint, as `[length, width, centre offset]` in metres.
const RECTANGLE_ROWS: [NumberRow<[f64; 3]>; 3] = [
    NumberRow {
        label: "footprint length",
        hint: FOOTPRINT_HINT,
        unit: " m",
        degrees: false,
        value: |r| &mut r[0],
        range: |_, _| 0.05..=2.0,
        speed: 0.005,
        enabled: always,
    },
    NumberRow {
        label: "footprint width",
        hint: FOOTPRINT_HINT,
        unit: " m",
        degrees: false,
        value: |r| &mut r[1],
        range: |_, _| 0.05..=2.0,
        speed: 0.005,
        enabled: always,
    },
    NumberRow {
        label: "centre offset",
        hint: OFFSET_HINT,
        unit: " m",
        degrees: false,
        value: |r| &mut r[2],
        // A shorter length clamps the offset into the new range.
        range: |r, _| -0.5 * r[0]..=0.5 * r[0],
        speed: 0.005,
        enabled: always,
    },
];

/// Sampling of Table 3. The window spans 2·a·dt on each axis; the resolutions keep the
/// samples per axis bounded, so the candidate count stays below the planner's limit
/// whatever else is set.
const SAMPLING_ROWS: [NumberRow<Params>; 4] = [
    NumberRow {
        label: "dt control cycle",
        hint: help::DT,
        unit: " s",
        degrees: false,
        value: |p| &mut p.dt_s,
        range: |_, _| 0.01..=0.5,
        speed: 0.005,
        enabled: always,
    },
    NumberRow {
        label: "prediction time",
        hint: help::PREDICT_TIME,
        unit: " s",
        degrees: false,
        value: |p| &mut p.predict_time_s,
        range: |p, _| p.dt_s..=10.0,
        speed: 0.05,
        enabled: always,
    },
    NumberRow {
        label: "v resolution",
        hint: help::V_RESOLUTION,
        unit: " m/s",
        degrees: false,
        value: |p| &mut p.v_resolution_mps,
        range: |p, _| {
            let v_span = 2.0 * p.accel_v_mps2 * p.dt_s;
            (v_span / MAX_AXIS_SAMPLES).max(0.001)..=0.5
        },
        speed: 0.001,
        enabled: always,
    },
    NumberRow {
        label: "ω resolution",
        hint: help::OMEGA_RESOLUTION,
        unit: " °/s",
        degrees: true,
        value: |p| &mut p.omega_resolution_radps,
        range: |p, _| {
            let w_span_deg = (2.0 * p.accel_omega_radps2 * p.dt_s).to_degrees();
            (w_span_deg / MAX_AXIS_SAMPLES).max(0.05)..=30.0
        },
        speed: 0.05,
        enabled: always,
    },
];

/// The cost terms' coefficients; each is greyed out while its improvement is off.
const COST_ROWS: [NumberRow<Params>; 3] = [
    NumberRow {
        label: "l velocity-change penalty",
        hint: help::L_PENALTY,
        unit: "",
        degrees: false,
        value: |p| &mut p.l_penalty,
        range: |_, _| 0.0..=0.99,
        speed: 0.01,
        enabled: |p| p.improvements.smooth_velocity,
    },
    NumberRow {
        label: "k goal coefficient",
        hint: help::K_GOAL,
        unit: "",
        degrees: false,
        value: |p| &mut p.k_goal,
        range: |_, _| 0.0..=10.0,
        speed: 0.01,
        enabled: |p| p.improvements.goal_term,
    },
    NumberRow {
        label: "dist cap",
        hint: help::DIST_CAP,
        unit: " m",
        degrees: false,
        value: |p| &mut p.dist_cap_m,
        range: |_, _| 0.1..=10.0,
        speed: 0.05,
        enabled: always,
    },
];

/// The run's own numbers (the rest of its grid is not a plain number).
const RUN_ROWS: [NumberRow<Params>; 1] = [NumberRow {
    label: "goal tolerance",
    hint: help::GOAL_TOLERANCE,
    unit: " m",
    degrees: false,
    value: |p| &mut p.goal_tolerance_m,
    range: |_, _| 0.05..=2.0,
    speed: 0.01,
    enabled: always,
}];

fn weights_ui(ui: &mut Ui, params: &mut Params) {
    Grid::new("params_weights")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| number_rows(ui, &WEIGHT_ROWS, params));
    if params.improvements.fuzzy_weights {
        ui.weak("β, γ, θ come from the fuzzy controller each cycle.");
    }
}

fn robot_ui(ui: &mut Ui, params: &mut Params) {
    Grid::new("params_robot")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| number_rows(ui, &ROBOT_ROWS, params));
}

/// Hover text of the footprint choice.
const FOOTPRINT_HINT: &str = "The robot's shape for clearance and collisions. Disc: the robot \
radius. Rectangle and polygons: the exact distance from the placed shape to the nearest obstacle \
square or the map border, about the rotation centre (robot frame: x ahead, y left).";
/// Hover text of the rectangle's centre offset.
const OFFSET_HINT: &str = "How far the rotation centre lies ahead of the rectangle's centre \
(negative: behind it), at most half the length either way.";
/// The rectangle chosen when switching from another footprint (the bench's 0.5 × 0.3 m).
const DEFAULT_RECTANGLE: Footprint = Footprint::Rectangle {
    length_m: 0.5,
    width_m: 0.3,
    center_offset_m: 0.0,
};

/// A triangle pointing ahead, robot frame, metres.
pub fn triangle_preset() -> Footprint {
    Footprint::Polygon {
        vertices_m: vec![[0.35, 0.0], [-0.2, 0.2], [-0.2, -0.2]],
    }
}

/// A regular pentagon of circumradius 0.25 m with a vertex straight ahead, robot frame.
pub fn pentagon_preset() -> Footprint {
    let vertices_m = (0..5)
        .map(|i| {
            let angle = f64::from(i) * std::f64::consts::TAU / 5.0;
            [0.25 * angle.cos(), 0.25 * angle.sin()]
        })
        .collect();
    Footprint::Polygon { vertices_m }
}

fn footprint_ui(ui: &mut Ui, params: &mut Params) {
    let footprint = &mut params.footprint;
    // Lower-case names: the editor's "Rectangle" tool already owns that accessible label.
    ui.horizontal(|ui| {
        let is_disc = matches!(footprint, Footprint::Disc);
        let is_rect = matches!(footprint, Footprint::Rectangle { .. });
        let is_polygon = matches!(footprint, Footprint::Polygon { .. });
        if ui
            .selectable_label(is_disc, "disc")
            .on_hover_text(FOOTPRINT_HINT)
            .clicked()
        {
            *footprint = Footprint::Disc;
        }
        if ui
            .selectable_label(is_rect, "rectangle")
            .on_hover_text(FOOTPRINT_HINT)
            .clicked()
            && !is_rect
        {
            *footprint = DEFAULT_RECTANGLE;
        }
        if ui
            .selectable_label(is_polygon, "polygon")
            .on_hover_text(FOOTPRINT_HINT)
            .clicked()
            && !is_polygon
        {
            *footprint = triangle_preset();
        }
    });
    match footprint {
        Footprint::Disc => {
            ui.weak("a disc of the robot radius (Robot section)");
        }
        Footprint::Rectangle {
            length_m,
            width_m,
            center_offset_m,
        } => {
            let mut sides = [*length_m, *width_m, *center_offset_m];
            Grid::new("params_footprint")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| number_rows(ui, &RECTANGLE_ROWS, &mut sides));
            [*length_m, *width_m, *center_offset_m] = sides;
        }
        Footprint::Polygon { vertices_m } => polygon_ui(ui, vertices_m),
    }
    if matches!(footprint, Footprint::Polygon { .. }) {
        ui.horizontal(|ui| {
            ui.label("preset");
            if ui.button("triangle").clicked() {
                *footprint = triangle_preset();
            }
            if ui.button("pentagon").clicked() {
                *footprint = pentagon_preset();
            }
        });
    }
    if let Err(message) = footprint.validate() {
        // Only a footprint loaded from a file can get here: the controls keep it valid.
        ui.colored_label(palette::BAD, message);
    }
}

/// How far from the rotation centre a polygon vertex may be placed, metres.
const VERTEX_LIMIT_M: f64 = 2.0;
/// Hover text of the vertex table.
const VERTEX_HINT: &str = "A vertex of the footprint, robot frame (x ahead, y left), metres. \
An edit that would make the polygon non-convex or flat is refused: the vertex stays where it \
was and the reason shows below.";

/// The vertex table of a polygon footprint: every vertex's x and y, a button to remove it
/// (while more than three are left) and one to add a vertex.
///
/// Every edit is tried on a copy and kept only if the polygon stays valid, so the controls
/// cannot produce a footprint that [`Footprint::validate`] refuses; the last refusal is shown
/// until the next accepted edit.
fn polygon_ui(ui: &mut Ui, vertices: &mut Vec<[f64; 2]>) {
    let refusal_id = ui.scope_id().with("polygon_refusal");
    let mut edit: Option<Vec<[f64; 2]>> = None;
    Grid::new("params_polygon")
        .num_columns(6)
        .striped(true)
        .show(ui, |ui| {
            for (i, vertex) in vertices.iter().enumerate() {
                ui.label(format!("vertex {}", i + 1))
                    .on_hover_text(VERTEX_HINT);
                for (axis, name) in ["x", "y"].into_iter().enumerate() {
                    let label = ui.label(name);
                    let mut value = vertex[axis];
                    let response = ui
                        .add(
                            DragValue::new(&mut value)
                                .range(-VERTEX_LIMIT_M..=VERTEX_LIMIT_M)
                                .speed(0.005)
                                .fixed_decimals(3)
                                .suffix(" m"),
                        )
                        .labelled_by(label.id)
                        .on_hover_text(VERTEX_HINT);
                    if response.changed() && value != vertex[axis] {
                        let mut moved = vertices.clone();
                        moved[i][axis] = value;
                        edit = Some(moved);
                    }
                }
                let removable = vertices.len() > 3;
                if ui
                    .add_enabled(removable, egui::Button::new("remove"))
                    .on_hover_text("Remove this vertex (a polygon keeps at least three)")
                    .on_disabled_hover_text("A polygon needs at least three vertices")
                    .clicked()
                {
                    let mut fewer = vertices.clone();
                    fewer.remove(i);
                    edit = Some(fewer);
                }
                ui.end_row();
            }
        });
    if ui
        .button("add vertex")
        .on_hover_text("Split the longest edge at its midpoint; then drag the new vertex out")
        .clicked()
    {
        match with_vertex_added(vertices) {
            Some(more) => edit = Some(more),
            None => ui.data_mut(|data| {
                data.insert_temp(
                    refusal_id,
                    "no vertex can be added to this polygon without making it non-convex"
                        .to_string(),
                );
            }),
        }
    }
    if let Some(candidate) = edit {
        match (Footprint::Polygon {
            vertices_m: candidate.clone(),
        })
        .validate()
        {
            Ok(()) => {
                *vertices = candidate;
                ui.data_mut(|data| data.remove::<String>(refusal_id));
            }
            Err(message) => ui.data_mut(|data| {
                data.insert_temp(refusal_id, message);
            }),
        }
    }
    if let Some(message) = ui.data(|data| data.get_temp::<String>(refusal_id)) {
        ui.colored_label(palette::WARN, format!("edit refused: {message}"));
    }
}

/// `vertices` with a new vertex just outside the midpoint of the longest edge. The midpoint
/// itself is collinear with its neighbours, which the footprint refuses, so it is pushed
/// outwards by the largest of a few fractions of the edge length that keeps the polygon
/// convex: the vertex is visibly there to drag. `None` if no such push exists.
fn with_vertex_added(vertices: &[[f64; 2]]) -> Option<Vec<[f64; 2]>> {
    let n = vertices.len();
    let edge_length = |i: usize| {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        (b[0] - a[0]).hypot(b[1] - a[1])
    };
    let longest = (0..n).max_by(|&i, &j| edge_length(i).total_cmp(&edge_length(j)))?;
    let (a, b) = (vertices[longest], vertices[(longest + 1) % n]);
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    // The winding tells which normal of the edge points out.
    let area2: f64 = (0..n)
        .map(|i| {
            let (p, q) = (vertices[i], vertices[(i + 1) % n]);
            p[0] * q[1] - p[1] * q[0]
        })
        .sum();
    let outward = if area2 >= 0.0 { [ey, -ex] } else { [-ey, ex] };
    let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
    [0.1, 0.03, 0.01, 0.001].into_iter().find_map(|push| {
        let new_vertex = [
            (mid[0] + push * outward[0]).clamp(-VERTEX_LIMIT_M, VERTEX_LIMIT_M),
            (mid[1] + push * outward[1]).clamp(-VERTEX_LIMIT_M, VERTEX_LIMIT_M),
        ];
        let mut out = vertices.to_vec();
        out.insert(longest + 1, new_vertex);
        let valid = Footprint::Polygon {
            vertices_m: out.clone(),
        }
        .validate()
        .is_ok();
        valid.then_some(out)
    })
}

fn sampling_ui(ui: &mut Ui, params: &mut Params) {
    Grid::new("params_sampling")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| number_rows(ui, &SAMPLING_ROWS, params));
    // The planner's own lattice count, for a window not clipped by the limits.
    let window_v = sample_count(
        0.0,
        2.0 * params.accel_v_mps2 * params.dt_s,
        params.v_resolution_mps,
    );
    let window_w = sample_count(
        0.0,
        2.0 * params.accel_omega_radps2 * params.dt_s,
        params.omega_resolution_radps,
    );
    ui.weak(format!(
        "{window_v} × {window_w} = {} candidates mid-window, {} poses each",
        window_v * window_w,
        params.predict_steps()
    ));
}

fn cost_ui(ui: &mut Ui, params: &mut Params) {
    Grid::new("params_cost")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            number_rows(ui, &COST_ROWS, params);
            ui.label("normalisation").on_hover_text(help::NORMALIZATION);
            ui.horizontal(|ui| {
                ui.radio_value(&mut params.normalization, Normalization::Sum, "sum")
                    .on_hover_text(help::NORMALIZATION);
                ui.radio_value(&mut params.normalization, Normalization::Bounds, "bounds")
                    .on_hover_text(help::NORMALIZATION);
            });
            ui.end_row();
        });
    ui.checkbox(
        &mut params.angular_admissibility,
        "angular admissibility |ω| ≤ sqrt(2·c·a_ω)",
    )
    .on_hover_text(help::ANGULAR_ADMISSIBILITY);
}

/// The sensor range used when the switch is turned on and no range was set before.
const DEFAULT_SENSOR_RANGE_M: f64 = 5.0;

fn run_ui(ui: &mut Ui, params: &mut Params) {
    Grid::new("params_run")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            number_rows(ui, &RUN_ROWS, params);
            let label_response = ui.label("max steps").on_hover_text(help::MAX_STEPS);
            ui.add(
                DragValue::new(&mut params.max_steps)
                    .range(10..=100_000)
                    .speed(10.0)
                    .suffix(" cycles"),
            )
            .labelled_by(label_response.id)
            .on_hover_text(help::MAX_STEPS);
            ui.end_row();

            let mut sensor_on = params.sensor_range_m.is_some();
            let sensor_switch = ui
                .checkbox(&mut sensor_on, "sensor range")
                .on_hover_text(help::SENSOR_RANGE);
            if sensor_switch.changed() {
                params.sensor_range_m = sensor_on.then_some(DEFAULT_SENSOR_RANGE_M);
            }
            match params.sensor_range_m.as_mut() {
                Some(range_m) => {
                    ui.add(
                        DragValue::new(range_m)
                            .range(0.5..=50.0)
                            .speed(0.05)
                            .suffix(" m"),
                    )
                    .labelled_by(sensor_switch.id)
                    .on_hover_text(help::SENSOR_RANGE);
                }
                None => {
                    ui.weak("off: the whole map is known");
                }
            }
            ui.end_row();
        });
}
