//! The app's side of drawing a run: [`Scene`]s for the renderer built from the planner's data
//! (a [`dwa_planner::Run`], its grids, trail and the last cycle's candidates). Data flows
//! map → planner → trace → scene; nothing here plans, and the renderer never sees a planner
//! type.
//!
//! The pieces are separate functions so that the app can cache the expensive ones (the grid
//! image is updated in place and keeps its revision when nothing changed; the distance image
//! only needs rebuilding when the map changes).

use std::path::Path;
use std::sync::Arc;

use dwa_planner::movers::MoverShape;
use dwa_planner::robot::rollout;
use dwa_planner::{CycleRecord, DistanceField, Footprint, Grid, MoverPlanning, Params, Pose, Run};
use dwa_render::glam::{DVec2, Vec2};
use dwa_render::palette::{self, Rgba8};
use dwa_render::scene::{
    cell, next_revision, robot_color, CandidateKind, CandidatePath, DistanceImage, GoalMarker,
    GridImage, Outline, RobotMarker, Scene, StartMarker, Trail,
};
use dwa_render::{render_scene_png, RenderError};

use crate::ui::candidate_colours::{self, ColourBy};

/// What [`scene_from_run`] includes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneOptions {
    /// The last cycle's candidates (needs candidate capture on the run).
    pub candidates: bool,
    /// The distance-field overlay of the planner's known grid.
    pub distance_overlay: bool,
    /// Cell grid lines.
    pub grid_lines: bool,
    /// The sensor-range circle, when the run has a sensor range.
    pub sensor_circle: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            candidates: true,
            distance_overlay: false,
            grid_lines: true,
            sensor_circle: true,
        }
    }
}

/// Distances above this are not shaded by the overlay (the fuzzy input range of d_o).
pub const OVERLAY_MAX_M: f32 = 2.0;
/// Contour spacing of the overlay.
pub const OVERLAY_CONTOUR_STEP_M: f32 = 0.25;

fn cell_value(world: &Grid, known: &Grid, ix: usize, iy: usize) -> u8 {
    if known.is_obstacle(ix, iy) {
        cell::OBSTACLE
    } else if world.is_obstacle(ix, iy) {
        cell::UNSEEN_OBSTACLE
    } else {
        cell::FREE
    }
}

/// The grid image of a run: obstacles the planner knows, and (lighter) world obstacles it has
/// not seen yet. Pass the same grid twice when there is no sensor model.
pub fn grid_image(world: &Grid, known: &Grid) -> GridImage {
    let mut image = GridImage::new(
        world.width() as u32,
        world.height() as u32,
        world.resolution_m() as f32,
        origin_f32(world.origin_m()),
    );
    update_grid_image(&mut image, world, known);
    image
}

/// Brings `image` up to date with the grids, in place. It takes a new revision only if a cell
/// (or the geometry) changed, so calling this every frame costs no GPU upload when nothing did.
pub fn update_grid_image(image: &mut GridImage, world: &Grid, known: &Grid) {
    let (w, h) = (world.width(), world.height());
    let same_shape = known.width() == w && known.height() == h;
    let geometry = (
        w as u32,
        h as u32,
        world.resolution_m() as f32,
        origin_f32(world.origin_m()),
    );
    let mut changed = (
        image.width,
        image.height,
        image.resolution_m,
        image.origin_m,
    ) != geometry;
    if changed {
        image.width = geometry.0;
        image.height = geometry.1;
        image.resolution_m = geometry.2;
        image.origin_m = geometry.3;
        image.cells = vec![cell::FREE; w * h];
    }
    for iy in 0..h {
        for ix in 0..w {
            let value = if same_shape {
                cell_value(world, known, ix, iy)
            } else if world.is_obstacle(ix, iy) {
                cell::OBSTACLE
            } else {
                cell::FREE
            };
            let slot = &mut image.cells[iy * w + ix];
            if *slot != value {
                *slot = value;
                changed = true;
            }
        }
    }
    if changed {
        image.touch();
    }
}

/// The distance overlay: `field` sampled at every cell centre of `grid`.
pub fn distance_image(field: &DistanceField, grid: &Grid) -> DistanceImage {
    let (w, h) = (grid.width(), grid.height());
    let mut values_m = Vec::with_capacity(w * h);
    for iy in 0..h {
        for ix in 0..w {
            let c = grid.cell_center_m(ix, iy);
            values_m.push(field.distance_m(c[0], c[1]) as f32);
        }
    }
    DistanceImage {
        width: w as u32,
        height: h as u32,
        resolution_m: grid.resolution_m() as f32,
        origin_m: origin_f32(grid.origin_m()),
        values_m,
        max_m: OVERLAY_MAX_M,
        contour_step_m: OVERLAY_CONTOUR_STEP_M,
        revision: next_revision(),
    }
}

fn point(p: &Pose) -> Vec2 {
    Vec2::new(p.x as f32, p.y as f32)
}

/// A map origin (f64 metres) as the renderer's f32.
fn origin_f32(origin_m: [f64; 2]) -> Vec2 {
    DVec2::from(origin_m).as_vec2()
}

/// The candidates of one cycle as paths (each starting at the cycle's pose, then its
/// predicted poses), coloured by their scores rescaled to [0, 1] over the cycle's admissible
/// candidates. Empty when the cycle did not capture candidates.
pub fn candidate_paths(record: &CycleRecord, params: &Params) -> Vec<CandidatePath> {
    candidate_paths_by(record, params, ColourBy::Score)
}

/// The candidate paths of [`candidate_paths`], coloured by `colour`: the score or one of its
/// normalised terms ([`crate::ui::candidate_colours`]), rescaled to [0, 1] over the cycle's
/// admissible candidates (the score where the planner of `params` does not weight the term).
///
/// The poses are those of [`rollout`] (Eq. 1, Euler with the old heading) to within f64
/// rounding, far below the f32 the paths are drawn in, but computed without per-pose
/// trigonometry: every command with the same ω turns through the same headings, so the
/// offsets `dt·Σ(cos θ_j, sin θ_j)` are computed once per ω ([`RolloutShapes`]) and a
/// candidate's poses are the cycle's pose plus v times them (a dense window has 3 700
/// candidates but only about 90 distinct ω).
pub fn candidate_paths_by(
    record: &CycleRecord,
    params: &Params,
    colour: ColourBy,
) -> Vec<CandidatePath> {
    let Some(candidates) = &record.candidates else {
        return Vec::new();
    };
    let colour = colour.or_score(params);
    let (lo, hi) = candidate_colours::colour_range(record, colour)
        .unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
    let mut shapes = RolloutShapes::new(record.pose, params);
    let start = point(&record.pose);
    candidates
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let kind = if record.chosen_index == Some(i) {
                CandidateKind::Chosen
            } else if c.colliding {
                CandidateKind::Colliding
            } else if !c.admissible {
                CandidateKind::NonAdmissible
            } else {
                CandidateKind::Admissible
            };
            // Only admissible candidates are drawn by their value (the others by their kind).
            let value = if c.admissible {
                candidate_colours::colour_value(record, c, colour)
            } else {
                f64::NAN
            };
            let score = if value.is_finite() && hi > lo {
                ((value - lo) / (hi - lo)) as f32
            } else if value.is_finite() {
                1.0
            } else {
                0.0
            };
            let offsets = shapes.offsets(c.twist.omega_radps);
            let (x0, y0, v) = (record.pose.x, record.pose.y, c.twist.v_mps);
            let mut points_m = Vec::with_capacity(offsets.len() + 1);
            points_m.push(start);
            points_m.extend(
                offsets
                    .iter()
                    .map(|&[dx, dy]| Vec2::new((x0 + v * dx) as f32, (y0 + v * dy) as f32)),
            );
            CandidatePath {
                points_m,
                kind,
                score,
            }
        })
        .collect()
}

/// The per-ω part of the rollouts of one cycle: for a turn rate ω, the headings
/// θ_k = θ_0 + k·ω·dt (accumulated step by step, as [`rollout`] does) and the offsets
/// `dt·Σ_{j<k}(cos θ_j, sin θ_j)`, k = 1..=steps, that the position moves per m/s of v.
struct RolloutShapes {
    heading_rad: f64,
    dt_s: f64,
    steps: usize,
    /// ω's bit pattern → index of its offsets in `offsets` (lookups only: no iteration).
    index: std::collections::HashMap<u64, usize>,
    offsets: Vec<[f64; 2]>,
}

impl RolloutShapes {
    fn new(pose: Pose, params: &Params) -> Self {
        Self {
            heading_rad: pose.heading_rad,
            dt_s: params.dt_s,
            steps: params.predict_steps(),
            index: std::collections::HashMap::new(),
            offsets: Vec::new(),
        }
    }

    /// The `steps` offsets of turn rate `omega_radps` (computed on first use).
    fn offsets(&mut self, omega_radps: f64) -> &[[f64; 2]] {
        let steps = self.steps;
        let start = match self.index.get(&omega_radps.to_bits()) {
            Some(&start) => start,
            None => {
                let start = self.offsets.len();
                let (mut heading_rad, mut sum) = (self.heading_rad, [0.0f64; 2]);
                for _ in 0..steps {
                    let (sin, cos) = heading_rad.sin_cos();
                    sum = [sum[0] + cos * self.dt_s, sum[1] + sin * self.dt_s];
                    self.offsets.push(sum);
                    heading_rad += omega_radps * self.dt_s;
                }
                self.index.insert(omega_radps.to_bits(), start);
                start
            }
        };
        &self.offsets[start..start + steps]
    }
}

/// The executed trail of `run` in `color`.
pub fn trail(run: &Run, color: Rgba8) -> Trail {
    Trail {
        points_m: run.trail().iter().map(point).collect(),
        color,
    }
}

/// The robot disc of `run` now, with its sensor circle if asked and the run has a range.
pub fn robot_marker(run: &Run, color: Rgba8, sensor_circle: bool) -> RobotMarker {
    let pose = run.pose();
    RobotMarker {
        position_m: point(&pose),
        heading_rad: pose.heading_rad as f32,
        radius_m: marker_radius_m(run.params()),
        color,
        sensor_range_m: run
            .params()
            .sensor_range_m
            .filter(|_| sensor_circle)
            .map(|r| r as f32),
    }
}

/// A whole scene for one run: its grid (known obstacles dark, unseen ones light), the trail,
/// the robot, start, goal and — if captured — the last cycle's candidates.
pub fn scene_from_run(run: &Run, options: &SceneOptions) -> Scene {
    let mut scene = Scene::with_grid(grid_image(run.world_grid(), run.known_grid()));
    scene.grid_lines = options.grid_lines;
    if options.distance_overlay {
        scene.distance = Some(Arc::new(distance_image(run.field(), run.known_grid())));
    }
    if options.candidates {
        if let Some(last) = run.trace().last() {
            scene.candidates = candidate_paths(last, run.params());
        }
    }
    let start = run.start();
    scene.start = Some(StartMarker {
        position_m: point(&start),
        heading_rad: start.heading_rad as f32,
    });
    let goal = run.goal();
    scene.goal = Some(GoalMarker {
        position_m: DVec2::from(goal).as_vec2(),
        tolerance_m: run.params().goal_tolerance_m as f32,
    });
    add_robot(&mut scene, run, robot_color(0), options.sensor_circle);
    add_guidance(&mut scene, run, run.trace().last(), run.pose());
    let now_s = run.steps() as f64 * run.params().dt_s;
    add_movers(&mut scene, run, now_s, run.trace().last());
    add_footprints(
        &mut scene,
        run.params(),
        run.pose(),
        robot_color(0),
        run.trace().last(),
        Some(start),
    );
    scene
}

/// The colour of the global path of a guided run.
pub const PATH_COLOR: Rgba8 = [40, 170, 230, 170];
/// The colour of the local goal's marker (and of a recovery's ring around the robot).
pub const LOCAL_GOAL_COLOR: Rgba8 = [230, 120, 20, 255];
/// Half the diagonal of the local goal's diamond, metres.
const LOCAL_GOAL_SIZE_M: f32 = 0.2;

/// Adds a guided run's global path, and the local goal of `record` (a cycle of the run), to
/// `scene`: the path as a line under the trails, the local goal as a diamond, and a ring
/// round the robot at `pose` while it recovers. Nothing for a run without guidance.
pub fn add_guidance(
    scene: &mut Scene,
    run: &Run,
    record: Option<&dwa_planner::CycleRecord>,
    pose: dwa_planner::Pose,
) {
    let Some(path) = run.guide().and_then(|guide| guide.path()) else {
        return;
    };
    scene.trails.insert(
        0,
        Trail {
            points_m: path
                .points()
                .iter()
                .map(|p| DVec2::from(*p).as_vec2())
                .collect(),
            color: PATH_COLOR,
        },
    );
    let Some(guide) = record.and_then(|r| r.guide) else {
        return;
    };
    let c = DVec2::from(guide.local_goal).as_vec2();
    let s = LOCAL_GOAL_SIZE_M;
    scene.outlines.push(Outline {
        points_m: vec![
            c + Vec2::new(s, 0.0),
            c + Vec2::new(0.0, s),
            c + Vec2::new(-s, 0.0),
            c + Vec2::new(0.0, -s),
        ],
        color: LOCAL_GOAL_COLOR,
        width_pt: FOOTPRINT_WIDTH_PT,
    });
    if guide.recovery != dwa_planner::guide::RecoveryPhase::None {
        let r = marker_radius_m(run.params()).max(0.2) + 0.15;
        let centre = Vec2::new(pose.x as f32, pose.y as f32);
        scene.outlines.push(Outline {
            points_m: (0..24)
                .map(|i| {
                    let a = i as f32 / 24.0 * std::f32::consts::TAU;
                    centre + r * Vec2::new(a.cos(), a.sin())
                })
                .collect(),
            color: LOCAL_GOAL_COLOR,
            width_pt: FOOTPRINT_WIDTH_PT,
        });
    }
}

/// The colour of a moving obstacle.
pub const MOVER_COLOR: Rgba8 = [205, 50, 150, 255];
/// The colour of a mover where the planner expects it later (predict mode).
pub const MOVER_PREDICTED_COLOR: Rgba8 = [205, 50, 150, 80];
/// Predicted mover outlines are drawn every this many of the trajectory's time steps.
const PREDICTION_EVERY_STEPS: usize = 5;

/// The outline of a mover of `shape` at `pose`: a disc as a polygon, a rectangle turned to
/// its direction of travel.
pub fn mover_outline(shape: &MoverShape, pose: dwa_planner::Pose) -> Vec<Vec2> {
    let centre = Vec2::new(pose.x as f32, pose.y as f32);
    match *shape {
        MoverShape::Disc { radius_m } => (0..24)
            .map(|i| {
                let a = i as f32 / 24.0 * std::f32::consts::TAU;
                centre + radius_m as f32 * Vec2::new(a.cos(), a.sin())
            })
            .collect(),
        MoverShape::Rect { length_m, width_m } => {
            let (hl, hw) = (0.5 * length_m as f32, 0.5 * width_m as f32);
            let (sin, cos) = (pose.heading_rad as f32).sin_cos();
            [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)]
                .into_iter()
                .map(|(x, y)| centre + Vec2::new(cos * x - sin * y, sin * x + cos * y))
                .collect()
        }
    }
}

/// Adds the run's moving obstacles to `scene` where they are at `time_s`, and, in predict
/// mode, where the planner expected them in cycle `record` at its chosen trajectory's time
/// steps, faint. Nothing for a map without movers.
pub fn add_movers(
    scene: &mut Scene,
    run: &Run,
    time_s: f64,
    record: Option<&dwa_planner::CycleRecord>,
) {
    let movers = run.movers();
    if movers.is_empty() {
        return;
    }
    let params = run.params();
    for mover in movers {
        scene.outlines.push(Outline {
            points_m: mover_outline(&mover.shape, mover.pose_at(time_s)),
            color: MOVER_COLOR,
            width_pt: FOOTPRINT_WIDTH_PT + 0.5,
        });
    }
    let Some(record) = record else {
        return;
    };
    if params.movers != MoverPlanning::Predict || record.chosen_index.is_none() {
        return;
    }
    for tracked in &record.mover_view {
        for k in (PREDICTION_EVERY_STEPS..=params.predict_steps()).step_by(PREDICTION_EVERY_STEPS) {
            scene.outlines.push(Outline {
                points_m: mover_outline(&tracked.shape, tracked.pose_after(k as f64 * params.dt_s)),
                color: MOVER_PREDICTED_COLOR,
                width_pt: FOOTPRINT_WIDTH_PT,
            });
        }
    }
}

/// Adds a run's trail and robot to `scene` (the second robot of compare mode).
pub fn add_robot(scene: &mut Scene, run: &Run, color: Rgba8, sensor_circle: bool) {
    scene.trails.push(trail(run, color));
    scene.robots.push(robot_marker(run, color, sensor_circle));
}

/// Line width of the robot's footprint outline, points.
pub const FOOTPRINT_WIDTH_PT: f32 = 2.0;
/// Line width of the faint footprints along the chosen trajectory and at the start, points.
pub const FOOTPRINT_FAINT_WIDTH_PT: f32 = 1.25;
/// Every this many predicted poses of the chosen trajectory gets a faint footprint.
pub const FOOTPRINT_EVERY: usize = 5;
/// Alpha of the faint footprints.
const FOOTPRINT_FAINT_ALPHA: u8 = 110;

/// The radius of the robot marker: the disc itself for the disc footprint; 0 (the marker's
/// minimum on-screen size, a dot with its heading) for a polygon, whose outline shows the body.
pub fn marker_radius_m(params: &Params) -> f32 {
    match params.footprint {
        Footprint::Disc => params.robot_radius_m as f32,
        _ => 0.0,
    }
}

/// The closed outline of the robot's footprint at `pose`; `None` for the disc (drawn as the
/// robot marker) and for an invalid footprint (which `Params::validate` refuses anyway).
pub fn footprint_outline(
    params: &Params,
    pose: Pose,
    color: Rgba8,
    width_pt: f32,
) -> Option<Outline> {
    let shape = params.footprint.shape().ok().flatten()?;
    Some(Outline {
        points_m: shape
            .placed(pose)
            .iter()
            .map(|&v| DVec2::from(v).as_vec2())
            .collect(),
        color,
        width_pt,
    })
}

/// Adds the footprint outlines of a non-disc robot: at `robot` (solid, `color`), at every
/// [`FOOTPRINT_EVERY`]th predicted pose of the command `record` chose (faint), and at `start`
/// (faint, the start marker's colour). Adds nothing for the disc, so its drawing is unchanged.
pub fn add_footprints(
    scene: &mut Scene,
    params: &Params,
    robot: Pose,
    color: Rgba8,
    record: Option<&CycleRecord>,
    start: Option<Pose>,
) {
    if matches!(params.footprint, Footprint::Disc) {
        return;
    }
    if let Some(start) = start {
        let faint = palette::with_alpha(palette::START, FOOTPRINT_FAINT_ALPHA + 40);
        scene.outlines.extend(footprint_outline(
            params,
            start,
            faint,
            FOOTPRINT_FAINT_WIDTH_PT,
        ));
    }
    if let Some(record) = record.filter(|r| r.chosen_index.is_some()) {
        let faint = palette::with_alpha(color, FOOTPRINT_FAINT_ALPHA);
        let poses = rollout(record.pose, record.twist, params);
        for pose in poses
            .iter()
            .skip(FOOTPRINT_EVERY - 1)
            .step_by(FOOTPRINT_EVERY)
        {
            scene.outlines.extend(footprint_outline(
                params,
                *pose,
                faint,
                FOOTPRINT_FAINT_WIDTH_PT,
            ));
        }
    }
    scene
        .outlines
        .extend(footprint_outline(params, robot, color, FOOTPRINT_WIDTH_PT));
}

/// Renders the current state of `run` (see [`scene_from_run`]) into a `width` × `height` PNG
/// at `path`, the camera fitted to the map. This is `dwa-studio render` without the `--ui`.
///
/// # Errors
/// Every [`RenderError`].
pub fn render_run_png(
    run: &Run,
    options: &SceneOptions,
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    render_scene_png(&scene_from_run(run, options), None, width, height, path)
}
