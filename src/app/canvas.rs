//! The world canvas: builds the renderer's plain-data [`Scene`] from the app state, hands it
//! to the render bridge, and turns pointer input into camera moves and editor gestures.
//!
//! All screen↔world conversion goes through [`Camera`] (the one place that flips y).

use std::sync::Arc;

use egui::{PointerButton, Pos2, Rect, Sense, Stroke};

use super::scene_from_run;
use super::state::AppState;
use crate::editor::{Preview, Tool};
use crate::ui::candidate_colours::{colour_range, fmt_value, normalisation_text};
use crate::ui::ColourBy;
use dwa_render::egui_bridge::PrepareReport;
use dwa_render::glam::Vec2;
use dwa_render::scene::{next_revision, robot_color};
use dwa_render::{
    egui_bridge, Camera, CandidatePath, DistanceImage, GoalMarker, GridImage, PrepareStats,
    RobotMarker, Scene, StartMarker, Trail,
};

/// Free space around the map when it is fitted to the canvas, in points.
const FIT_MARGIN_PT: f32 = 16.0;

/// How near the cursor a candidate trajectory must pass to be picked, in points.
pub const PICK_RADIUS_PT: f32 = 8.0;
/// Trajectories this much farther from the cursor than the nearest one still count as under
/// it, in points: all of them start at the robot and straight ones run through each other's
/// ends, so among those the one whose endpoint is nearest wins (pointing at a tip picks it).
pub const PICK_TIE_PT: f32 = 2.0;

/// Hint of the Inspect tool (tool list and tooltip).
pub const INSPECT_HINT: &str = "hover a candidate trajectory to highlight it, click to \
     inspect its terms, weights and score (or hold Alt with any tool)";

/// What the canvas shows besides the map.
#[derive(Clone, Copy, Debug)]
pub struct CanvasView {
    pub candidates: bool,
    pub distance_field: bool,
    pub grid_lines: bool,
    /// What the candidates are coloured by, here and in velocity space.
    pub colour_by: ColourBy,
}

impl Default for CanvasView {
    fn default() -> Self {
        Self {
            candidates: true,
            distance_field: false,
            grid_lines: true,
            colour_by: ColourBy::Score,
        }
    }
}

/// The canvas's own state: camera, caches and where it was last laid out.
#[derive(Debug, Default)]
pub struct Canvas {
    pub camera: Camera,
    pub view: CanvasView,
    /// The canvas rectangle of the last frame, in points (for tests and the status bar).
    pub rect: Option<Rect>,
    /// `AppState::map_revision` the camera was last fitted to (`None`: fit next frame).
    fitted_revision: Option<u64>,
    /// The canvas size at the last fit; while the user has not zoomed or panned since, a
    /// new size (the first frames' layout, a window resize) fits again.
    fitted_size: Option<[f32; 2]>,
    grid_cache: Option<(u64, Arc<GridImage>)>,
    distance_cache: Option<(u64, Arc<DistanceImage>)>,
    /// The last frame's scene, with the key of the candidates it holds ([`CandidateKey`];
    /// `None`: none). A cycle's record never changes, so while the same cycle is shown its
    /// 30-pose rollouts (3 700 of them in the dense window) are neither recomputed nor
    /// copied: the next scene takes them over.
    last_scene: Option<(Option<CandidateKey>, Arc<Scene>)>,
    /// Candidate paths computed for picking before this frame's scene was built.
    pick_paths: Option<(CandidateKey, Vec<CandidatePath>)>,
    /// The `Scene::candidates_revision` given to the paths of a cycle: the same cycle keeps
    /// its number, so the renderer uploads its 110 000 segments once, not every frame.
    candidates_revision: Option<(CandidateKey, u64)>,
    /// The last pick: (shown cycle, cursor and scale bits) and the candidate found there.
    pick_cache: Option<PickCache>,
    /// Where the render bridge leaves the renderer's stats of each frame (the upload time in
    /// the status bar).
    prepare_report: Arc<PrepareReport>,
    /// The Inspect tool is active: the pointer picks candidates instead of editing.
    pub inspect: bool,
    /// The candidate (index into the shown cycle's candidates) under the cursor while
    /// inspecting.
    pub hovered_candidate: Option<usize>,
}

impl Canvas {
    /// Fits the map to the canvas at the next frame.
    pub fn request_fit(&mut self) {
        self.fitted_revision = None;
    }

    /// The screen position (points) of world point `world_m`, if the canvas has been laid out.
    pub fn screen_from_world(&self, world_m: [f64; 2]) -> Option<Pos2> {
        let rect = self.rect?;
        let [x, y] = self
            .camera
            .screen_point(world_m, [rect.width(), rect.height()])
            .to_array();
        Some(Pos2::new(rect.min.x + x, rect.min.y + y))
    }

    /// The world point under screen position `pos` (points).
    pub fn world_from_screen(&self, pos: Pos2) -> Option<[f64; 2]> {
        let rect = self.rect?;
        Some(
            self.camera
                .world_point(
                    [pos.x - rect.min.x, pos.y - rect.min.y],
                    [rect.width(), rect.height()],
                )
                .to_array(),
        )
    }

    /// Shows the canvas in all of `ui`'s remaining space. `inspected` is the candidate shown
    /// in the inspector: it is drawn highlighted, and a click while inspecting sets it.
    pub fn ui(&mut self, ui: &mut egui::Ui, state: &mut AppState, inspected: &mut Option<usize>) {
        let rect = ui.available_rect_before_wrap();
        // A fixed id: panels that come and go (notices) must not change the canvas's id in
        // the middle of a drag, or egui would forget the drag.
        ui.allocate_rect(rect, Sense::hover());
        let response = ui.interact(
            rect,
            egui::Id::unique("dwa-world-canvas"),
            Sense::click_and_drag(),
        );
        self.rect = Some(rect);
        if rect.width() < 1.0 || rect.height() < 1.0 {
            return;
        }
        let size = [rect.width(), rect.height()];
        // Refit on a new size only between gestures, so the map does not jump under the pen.
        let resized = self.fitted_size.is_some_and(|s| s != size) && !state.editor.is_active();
        if self.fitted_revision != Some(state.map_revision) || resized {
            let grid = &state.map.grid;
            let min = grid.origin_m();
            let max = grid.max_corner_m();
            self.camera = Camera::fit(min, max, size, FIT_MARGIN_PT);
            self.fitted_revision = Some(state.map_revision);
            self.fitted_size = Some(size);
        }

        let inspecting = self.inspecting(ui) && !state.editor.is_active();
        if inspecting {
            self.handle_camera_input(ui, &response, state);
            self.handle_pick(&response, state, inspected);
        } else {
            self.hovered_candidate = None;
            self.handle_input(ui, &response, state);
        }

        let scene = self.scene(state);
        ui.painter().add(egui_bridge::canvas_callback_reporting(
            rect,
            scene,
            self.camera,
            self.prepare_report.clone(),
        ));
        self.overlay_ui(ui, state, rect, inspecting);
        self.highlight_ui(ui, state, rect, *inspected);
    }

    /// What the renderer's last `prepare` of this canvas did and how long it took (`None`
    /// until a frame has been drawn through the render bridge).
    pub fn last_prepare(&self) -> Option<PrepareStats> {
        self.prepare_report.last()
    }

    /// The scene the canvas handed to the renderer last frame (headless measurements).
    pub fn last_scene(&self) -> Option<&Arc<Scene>> {
        self.last_scene.as_ref().map(|(_, scene)| scene)
    }

    /// The key of the shown cycle's candidates in the colouring in effect, when a cycle has
    /// run: a new colouring makes new paths (and a new upload), like a new cycle.
    fn candidate_key(&self, state: &AppState) -> Option<CandidateKey> {
        let shown = crate::ui::shown_cycle(state.selected_cycle, state.run.trace().len())?;
        let colour = self.view.colour_by.or_score(state.run.params());
        Some((state.run_generation, shown, colour))
    }

    /// Whether the pointer picks candidates this frame: the Inspect tool, or Alt held.
    fn inspecting(&self, ui: &egui::Ui) -> bool {
        self.inspect || ui.input(|i| i.modifiers.alt)
    }

    /// Calls `f` with the shown cycle's candidate paths as the renderer draws them (the last
    /// scene's when it shows that cycle, else computed once and kept for the next scene).
    /// `None` when no cycle has run.
    pub fn with_candidate_paths<R>(
        &mut self,
        state: &AppState,
        f: impl FnOnce(&[CandidatePath]) -> R,
    ) -> Option<R> {
        let key = self.candidate_key(state)?;
        if let Some((Some(k), scene)) = &self.last_scene {
            if *k == key {
                return Some(f(&scene.candidates));
            }
        }
        if self.pick_paths.as_ref().is_none_or(|(k, _)| *k != key) {
            let paths = fresh_candidate_paths(state, key);
            self.pick_paths = Some((key, paths));
        }
        self.pick_paths.as_ref().map(|(_, paths)| f(paths))
    }

    /// The candidate paths for this frame's scene: moved out of the last scene (or the
    /// picking cache) when they are the same cycle's, computed otherwise.
    fn take_candidate_paths(&mut self, state: &AppState, key: CandidateKey) -> Vec<CandidatePath> {
        match self.last_scene.take() {
            Some((Some(k), scene)) if k == key => {
                // The renderer has dropped last frame's scene by now: no copy. If it has
                // not, a copy is still cheaper than the rollouts.
                return match Arc::try_unwrap(scene) {
                    Ok(scene) => scene.candidates,
                    Err(scene) => scene.candidates.clone(),
                };
            }
            other => self.last_scene = other,
        }
        match self.pick_paths.take() {
            Some((k, paths)) if k == key => paths,
            _ => fresh_candidate_paths(state, key),
        }
    }

    /// Inspecting: hover highlights the candidate under the cursor, a click puts it into the
    /// inspector (a click on no candidate clears it).
    fn handle_pick(
        &mut self,
        response: &egui::Response,
        state: &AppState,
        inspected: &mut Option<usize>,
    ) {
        let at = response.hover_pos().and_then(|p| self.world_from_screen(p));
        // Point distances in world metres: the camera's scale turns the radius into metres.
        let per_pt = 1.0 / self.camera.pixels_per_m.max(f64::MIN_POSITIVE);
        // The pick is kept while the cursor, the scale and the cycle stay: testing the dense
        // window's 110 000 segments takes most of a millisecond.
        let pick_key = at
            .filter(|_| self.view.candidates)
            .zip(self.candidate_key(state))
            .map(|(at, key)| (key, [at[0].to_bits(), at[1].to_bits(), per_pt.to_bits()]));
        if let (Some(k), Some((cached, hovered))) = (pick_key, self.pick_cache) {
            if k == cached {
                self.hovered_candidate = hovered;
                if response.clicked_by(PointerButton::Primary) {
                    *inspected = self.hovered_candidate;
                }
                return;
            }
        }
        self.hovered_candidate = match at {
            Some(at) if self.view.candidates => self
                .with_candidate_paths(state, |paths| {
                    pick_candidate(
                        paths,
                        at,
                        f64::from(PICK_RADIUS_PT) * per_pt,
                        f64::from(PICK_TIE_PT) * per_pt,
                    )
                })
                .flatten(),
            _ => None,
        };
        self.pick_cache = pick_key.map(|k| (k, self.hovered_candidate));
        if response.clicked_by(PointerButton::Primary) {
            *inspected = self.hovered_candidate;
        }
    }

    /// Zoom and pan, and the cursor position for the status bar.
    fn handle_camera_input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        state: &mut AppState,
    ) {
        let rect = response.rect;
        let size = [rect.width(), rect.height()];
        let local = |p: Pos2| [p.x - rect.min.x, p.y - rect.min.y];

        // Hover: the cursor position for the status bar.
        state.cursor_world = response
            .hover_pos()
            .map(|p| self.camera.world_point(local(p), size).to_array());

        // Zoom at the cursor: the wheel, or a pinch / ctrl+wheel (egui's zoom delta).
        if let Some(p) = response.hover_pos() {
            let (scroll_y, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = f64::from(zoom) * (f64::from(scroll_y) * 0.0025).exp();
            if (factor - 1.0).abs() > 1e-6 {
                self.camera.zoom_at(local(p), factor, size);
                self.fitted_size = None;
            }
        }

        // Pan: middle or right drag.
        if response.dragged_by(PointerButton::Middle)
            || response.dragged_by(PointerButton::Secondary)
        {
            let d = response.drag_delta();
            self.camera.pan_by([d.x, d.y]);
            self.fitted_size = None;
        }
    }

    /// The inspected candidate (red) and the one under the cursor (white on dark), drawn over
    /// the GPU canvas with the camera's conversion.
    fn highlight_ui(
        &mut self,
        ui: &egui::Ui,
        state: &AppState,
        rect: Rect,
        inspected: Option<usize>,
    ) {
        if !self.view.candidates || (inspected.is_none() && self.hovered_candidate.is_none()) {
            return;
        }
        let camera = self.camera;
        let size = [rect.width(), rect.height()];
        let hovered = self.hovered_candidate;
        let Some((inspected_line, hovered_line)) = self.with_candidate_paths(state, |paths| {
            let line = |index: usize| -> Vec<Pos2> {
                paths.get(index).map_or_else(Vec::new, |path| {
                    path.points_m
                        .iter()
                        .map(|&p| {
                            let s = camera.screen_point(p.as_dvec2(), size);
                            Pos2::new(rect.min.x + s.x, rect.min.y + s.y)
                        })
                        .collect()
                })
            };
            (
                inspected.map(line),
                hovered.filter(|&i| Some(i) != inspected).map(line),
            )
        }) else {
            return;
        };
        let painter = ui.painter_at(rect);
        if let Some(points) = inspected_line {
            painter.add(egui::Shape::line(
                points.clone(),
                Stroke::new(5.0, egui::Color32::WHITE),
            ));
            painter.add(egui::Shape::line(
                points,
                Stroke::new(3.0, egui::Color32::from_rgb(220, 30, 30)),
            ));
        }
        if let Some(points) = hovered_line {
            painter.add(egui::Shape::line(
                points.clone(),
                Stroke::new(4.0, egui::Color32::from_black_alpha(200)),
            ));
            painter.add(egui::Shape::line(
                points,
                Stroke::new(2.0, egui::Color32::WHITE),
            ));
        }
    }

    fn handle_input(&mut self, ui: &egui::Ui, response: &egui::Response, state: &mut AppState) {
        self.handle_camera_input(ui, response, state);
        let rect = response.rect;
        let size = [rect.width(), rect.height()];
        let local = |p: Pos2| [p.x - rect.min.x, p.y - rect.min.y];

        // Tools: the primary button.
        let world_at = |p: Pos2| self.camera.world_point(local(p), size).to_array();
        if response.clicked_by(PointerButton::Primary) {
            if let Some(p) = response.interact_pointer_pos() {
                let at = world_at(p);
                let out = state.editor.press(&mut state.map, at);
                state.take_editor_output(out);
                let out = state.editor.release(&mut state.map, at);
                state.take_editor_output(out);
            }
        } else if response.drag_started_by(PointerButton::Primary) {
            let origin = ui
                .input(|i| i.pointer.press_origin())
                .or(response.interact_pointer_pos());
            if let Some(p) = origin {
                let out = state.editor.press(&mut state.map, world_at(p));
                state.take_editor_output(out);
            }
            if let Some(p) = response.interact_pointer_pos() {
                let out = state.editor.drag(&mut state.map, world_at(p));
                state.take_editor_output(out);
            }
        } else if response.dragged_by(PointerButton::Primary) && state.editor.is_active() {
            if let Some(p) = response.interact_pointer_pos() {
                let out = state.editor.drag(&mut state.map, world_at(p));
                state.take_editor_output(out);
            }
        }
        if response.drag_stopped_by(PointerButton::Primary) && state.editor.is_active() {
            let p = response
                .interact_pointer_pos()
                .or(ui.input(|i| i.pointer.latest_pos()));
            if let Some(p) = p {
                let out = state.editor.release(&mut state.map, world_at(p));
                state.take_editor_output(out);
            }
        }
    }

    /// Compare mode's legend in the canvas's top-left corner (Map 1's start and goal sit in
    /// the other corners): which colour is which planner.
    fn legend_ui(&self, ui: &egui::Ui, state: &AppState, rect: Rect) {
        if state.compare.run.is_none() {
            return;
        }
        let entries = [
            (
                robot_color(0),
                super::compare::main_label(state.run.params()),
            ),
            (robot_color(1), state.compare.label()),
        ];
        egui::Area::new(egui::Id::unique("dwa-compare-legend"))
            .order(egui::Order::Foreground)
            .interactable(false)
            // Drawn fully from its first frame (offscreen renders take only a few frames).
            .fade_in(false)
            .fixed_pos(rect.left_top() + egui::vec2(8.0, 8.0))
            .show(ui.ctx(), |ui| {
                egui::Frame::popup(ui.style())
                    .inner_margin(egui::Margin::symmetric(8, 4))
                    .show(ui, |ui| {
                        for (color, label) in entries {
                            ui.horizontal(|ui| {
                                let (dot, _) =
                                    ui.allocate_exact_size(egui::vec2(12.0, 12.0), Sense::hover());
                                let [r, g, b, a] = color;
                                ui.painter().circle_filled(
                                    dot.center(),
                                    5.0,
                                    egui::Color32::from_rgba_unmultiplied(r, g, b, a),
                                );
                                ui.label(label);
                            });
                        }
                    });
            });
    }

    /// The colour bar of a term's colours in the canvas's bottom-right corner (Map 1's start
    /// is bottom-left, its goal top-right): which term, how it is normalised and the range of
    /// this cycle. Nothing while the candidates are hidden or coloured by the score, whose
    /// colours the velocity space's line already explains.
    fn colour_legend_ui(&self, ui: &egui::Ui, state: &AppState, rect: Rect) {
        let params = state.run.params();
        let colour = self.view.colour_by.or_score(params);
        if !self.view.candidates || colour == ColourBy::Score {
            return;
        }
        let trace = state.run.trace();
        let Some(record) =
            crate::ui::shown_cycle(state.selected_cycle, trace.len()).and_then(|i| trace.get(i))
        else {
            return;
        };
        let Some(range) = colour_range(record, colour) else {
            return;
        };
        egui::Area::new(egui::Id::unique("dwa-colour-legend"))
            .order(egui::Order::Foreground)
            .interactable(false)
            .fade_in(false)
            .pivot(egui::Align2::RIGHT_BOTTOM)
            .fixed_pos(rect.right_bottom() + egui::vec2(-8.0, -8.0))
            .show(ui.ctx(), |ui| {
                egui::Frame::popup(ui.style())
                    .inner_margin(egui::Margin::symmetric(8, 4))
                    .show(ui, |ui| {
                        const BAR_WIDTH_PT: f32 = 200.0;
                        ui.set_max_width(BAR_WIDTH_PT);
                        ui.label(format!("colour: {}", colour.label(params)));
                        ui.weak(format!("normalised {}", normalisation_text(params)));
                        // The bar: the canvas's colour scale, low (left) to high (right).
                        let (bar, _) =
                            ui.allocate_exact_size(egui::vec2(BAR_WIDTH_PT, 10.0), Sense::hover());
                        const STEPS: usize = 32;
                        let w = bar.width() / STEPS as f32;
                        for i in 0..STEPS {
                            let t = (i as f64 + 0.5) / STEPS as f64;
                            let x = bar.left() + w * i as f32;
                            ui.painter().rect_filled(
                                Rect::from_min_size(
                                    Pos2::new(x, bar.top()),
                                    egui::vec2(w + 0.5, bar.height()),
                                ),
                                0.0,
                                crate::ui::palette::candidate_color(t),
                            );
                        }
                        let (lo, hi) = range;
                        ui.horizontal(|ui| {
                            ui.set_width(BAR_WIDTH_PT);
                            ui.weak(fmt_value(lo));
                            ui.with_layout(
                                egui::Layout::right_to_left(egui::Align::Center),
                                |ui| {
                                    ui.weak(fmt_value(hi));
                                },
                            );
                        });
                    });
            });
    }

    /// Editor previews and the brush outline, drawn with egui's painter over the GPU canvas.
    fn overlay_ui(&self, ui: &egui::Ui, state: &AppState, rect: Rect, inspecting: bool) {
        self.legend_ui(ui, state, rect);
        self.colour_legend_ui(ui, state, rect);
        let painter = ui.painter_at(rect);
        let size = [rect.width(), rect.height()];
        let to_screen = |w: [f64; 2]| {
            let [x, y] = self.camera.screen_point(w, size).to_array();
            Pos2::new(rect.min.x + x, rect.min.y + y)
        };
        let grid = &state.map.grid;
        let accent = Stroke::new(2.0, egui::Color32::from_rgb(255, 200, 40));
        // The Movers tool: every mover's waypoints and path, the selected one's in the
        // accent colour.
        if state.editor.tool == Tool::Movers && !inspecting {
            let [r, g, b, _] = scene_from_run::MOVER_COLOR;
            let mover_colour = egui::Color32::from_rgb(r, g, b);
            for (m, mover) in state.map.movers.iter().enumerate() {
                let stroke = if state.editor.selected_mover == Some(m) {
                    accent
                } else {
                    Stroke::new(1.5, mover_colour)
                };
                let mut points: Vec<Pos2> = mover.path.iter().map(|&p| to_screen(p)).collect();
                if mover.mode == dwa_planner::PathMode::Loop && points.len() > 2 {
                    points.push(points[0]);
                }
                painter.add(egui::Shape::dashed_line(&points, stroke, 6.0, 4.0));
                for (w, &p) in points.iter().take(mover.path.len()).enumerate() {
                    let radius = if w == 0 { 5.0 } else { 4.0 };
                    painter.circle(p, radius, egui::Color32::WHITE, stroke);
                }
            }
        }
        match state.editor.preview(&state.map) {
            Some(Preview::Rect(r)) => {
                let lo = grid.cell_min_corner_m(r.min_ix, r.min_iy);
                let hi = grid.cell_min_corner_m(r.max_ix, r.max_iy);
                painter.rect_stroke(
                    Rect::from_two_pos(to_screen(lo), to_screen(hi)),
                    0.0,
                    accent,
                    egui::StrokeKind::Middle,
                );
            }
            Some(Preview::Start(pose)) => {
                let p = to_screen([pose.x, pose.y]);
                let tip = to_screen([
                    pose.x + 0.6 * pose.heading_rad.cos(),
                    pose.y + 0.6 * pose.heading_rad.sin(),
                ]);
                painter.circle_stroke(p, 6.0, accent);
                painter.arrow(p, tip - p, accent);
                // A non-disc footprint previews its outline at the pose being placed.
                if let Ok(Some(shape)) = state.run.params().footprint.shape() {
                    let outline = shape.placed(pose).into_iter().map(to_screen).collect();
                    painter.add(egui::Shape::closed_line(outline, accent));
                }
            }
            None => {}
        }
        // The brush square under the cursor, so the user sees what a click paints.
        if matches!(state.editor.tool, Tool::Paint | Tool::Erase) && !inspecting {
            if let Some(at) = state.cursor_world {
                let cells = crate::editor::paint::brush_cells(
                    &state.map,
                    at,
                    state.editor.brush_size_cells,
                );
                if let (Some(first), Some(last)) = (cells.first(), cells.last()) {
                    let lo = grid.cell_min_corner_m(first.0, first.1);
                    let hi = grid.cell_min_corner_m(last.0 + 1, last.1 + 1);
                    painter.rect_stroke(
                        Rect::from_two_pos(to_screen(lo), to_screen(hi)),
                        0.0,
                        Stroke::new(1.5, egui::Color32::from_white_alpha(180)),
                        egui::StrokeKind::Middle,
                    );
                }
            }
        }
    }

    fn grid_image(&mut self, state: &AppState) -> Arc<GridImage> {
        if let Some((rev, image)) = &self.grid_cache {
            if *rev == state.grid_revision {
                return image.clone();
            }
        }
        // Updated in place: unchanged cells keep the renderer from uploading them again.
        let mut image = match self.grid_cache.take() {
            Some((_, image)) => image,
            None => Arc::new(scene_from_run::grid_image(
                state.run.world_grid(),
                state.run.known_grid(),
            )),
        };
        scene_from_run::update_grid_image(
            Arc::make_mut(&mut image),
            state.run.world_grid(),
            state.run.known_grid(),
        );
        self.grid_cache = Some((state.grid_revision, image.clone()));
        image
    }

    fn distance_image(&mut self, state: &AppState) -> Arc<DistanceImage> {
        if let Some((rev, image)) = &self.distance_cache {
            // During a stroke the overlay waits for the stroke to end: on a large map a
            // rebuild per frame would make painting stutter.
            if *rev == state.grid_revision || state.editor.is_active() {
                return image.clone();
            }
        }
        let image = Arc::new(scene_from_run::distance_image(
            state.run.field(),
            state.run.known_grid(),
        ));
        self.distance_cache = Some((state.grid_revision, image.clone()));
        image
    }

    /// The scene of this frame (kept, so that the next frame can take its candidate paths
    /// over when the shown cycle is the same).
    pub fn scene(&mut self, state: &AppState) -> Arc<Scene> {
        let run = &state.run;
        let trace = run.trace();
        let shown = crate::ui::shown_cycle(state.selected_cycle, trace.len());
        let record = shown.and_then(|i| trace.get(i));
        let mut scene = Scene {
            grid: Some(self.grid_image(state)),
            grid_lines: self.view.grid_lines,
            ..Scene::default()
        };
        if self.view.distance_field {
            scene.distance = Some(self.distance_image(state));
        }
        let key = self.candidate_key(state).filter(|_| self.view.candidates);
        if let Some(key) = key {
            scene.candidates = self.take_candidate_paths(state, key);
            scene.candidates_revision = match self.candidates_revision {
                Some((k, revision)) if k == key => revision,
                _ => {
                    let revision = next_revision();
                    self.candidates_revision = Some((key, revision));
                    revision
                }
            };
        }
        let trail_end = match (state.selected_cycle, shown) {
            (Some(_), Some(i)) => (i + 1).min(run.trail().len()),
            _ => run.trail().len(),
        };
        scene.trails.push(Trail {
            points_m: run.trail()[..trail_end]
                .iter()
                .map(|p| Vec2::new(p.x as f32, p.y as f32))
                .collect(),
            color: robot_color(0),
        });
        let pose = match (state.selected_cycle, record) {
            (Some(_), Some(r)) => r.pose,
            _ => run.pose(),
        };
        scene.robots.push(RobotMarker {
            position_m: Vec2::new(pose.x as f32, pose.y as f32),
            heading_rad: pose.heading_rad as f32,
            radius_m: scene_from_run::marker_radius_m(run.params()),
            color: robot_color(0),
            sensor_range_m: run.params().sensor_range_m.map(|r| r as f32),
        });
        scene_from_run::add_guidance(&mut scene, run, record, pose);
        // Movers where they are at the shown cycle (now, when live).
        let mover_time_s = match (state.selected_cycle, record) {
            (Some(_), Some(r)) => r.time_s,
            _ => run.steps() as f64 * run.params().dt_s,
        };
        scene_from_run::add_movers(&mut scene, run, mover_time_s, record);
        // Non-disc footprints: outlines at the robot, along the chosen path and at the start.
        scene_from_run::add_footprints(
            &mut scene,
            run.params(),
            pose,
            robot_color(0),
            record,
            Some(state.map.start),
        );
        if let Some(other) = &state.compare.run {
            // Compare mode: the original planner's robot and trail in the second colour, at
            // the same cycle (lockstep); its candidates stay hidden to keep the map readable.
            add_compare_robot(&mut scene, other, state.selected_cycle);
        }
        scene.start = Some(StartMarker {
            position_m: Vec2::new(state.map.start.x as f32, state.map.start.y as f32),
            heading_rad: state.map.start.heading_rad as f32,
        });
        scene.goal = Some(GoalMarker {
            position_m: Vec2::new(state.map.goal[0] as f32, state.map.goal[1] as f32),
            tolerance_m: run.params().goal_tolerance_m as f32,
        });
        let scene = Arc::new(scene);
        self.last_scene = Some((key, scene.clone()));
        scene
    }
}

/// Which cycle's candidates, coloured how: (`AppState::run_generation`, index of the shown
/// cycle, the colouring in effect).
type CandidateKey = (u64, usize, ColourBy);

/// A pick and what it was made for: the cycle, and the bits of the cursor's world x, y and
/// the metres per point.
type PickCache = ((CandidateKey, [u64; 3]), Option<usize>);

/// The candidate paths of the cycle of `key` (empty if the run has no such cycle).
fn fresh_candidate_paths(state: &AppState, key: CandidateKey) -> Vec<CandidatePath> {
    state
        .run
        .trace()
        .get(key.1)
        .map(|record| scene_from_run::candidate_paths_by(record, state.run.params(), key.2))
        .unwrap_or_default()
}

/// Adds compare mode's second robot and its trail to `scene`: at cycle `shown` when the
/// timeline is scrubbed (clamped to its last cycle when it ended earlier), else now.
fn add_compare_robot(scene: &mut Scene, run: &dwa_planner::Run, shown: Option<usize>) {
    let trace = run.trace();
    let index = shown.and_then(|i| trace.len().checked_sub(1).map(|last| i.min(last)));
    let (pose, trail_end) = match index {
        Some(i) => (trace[i].pose, (i + 1).min(run.trail().len())),
        None => (run.pose(), run.trail().len()),
    };
    let color = robot_color(1);
    scene.trails.push(Trail {
        points_m: run.trail()[..trail_end]
            .iter()
            .map(|p| Vec2::new(p.x as f32, p.y as f32))
            .collect(),
        color,
    });
    scene.robots.push(RobotMarker {
        position_m: Vec2::new(pose.x as f32, pose.y as f32),
        heading_rad: pose.heading_rad as f32,
        radius_m: scene_from_run::marker_radius_m(run.params()),
        color,
        sensor_range_m: None,
    });
    scene.outlines.extend(scene_from_run::footprint_outline(
        run.params(),
        pose,
        color,
        scene_from_run::FOOTPRINT_WIDTH_PT,
    ));
    let record = index.map_or_else(|| trace.last(), |i| trace.get(i));
    scene_from_run::add_guidance(scene, run, record, pose);
}

/// The candidate path nearest `at_m` (world metres) within `radius_m`. Paths within `tie_m` of
/// the nearest count as equally near; among those the one whose endpoint is nearest `at_m`
/// wins, then the lowest index (deterministic).
pub fn pick_candidate(
    paths: &[CandidatePath],
    at_m: [f64; 2],
    radius_m: f64,
    tie_m: f64,
) -> Option<usize> {
    let distances: Vec<Option<f64>> = paths
        .iter()
        .map(|p| path_distance_m(&p.points_m, at_m, radius_m))
        .collect();
    let nearest = distances.iter().flatten().copied().reduce(f64::min)?;
    let end_distance = |p: &CandidatePath| {
        p.points_m.last().map_or(f64::INFINITY, |&end| {
            (f64::from(end.x) - at_m[0]).hypot(f64::from(end.y) - at_m[1])
        })
    };
    let mut best: Option<(usize, f64)> = None;
    for (i, d) in distances.iter().enumerate() {
        if d.is_some_and(|d| d <= nearest + tie_m) {
            let e = end_distance(&paths[i]);
            if best.is_none_or(|(_, b)| e < b) {
                best = Some((i, e));
            }
        }
    }
    best.map(|(i, _)| i)
}

/// The distance from `at_m` to the polyline `points_m`, if it is at most `radius_m` (a
/// bounding-box test skips paths that are far away, most of them). Squared distances inside,
/// one square root at the end: hovering in the dense window tests 110 000 segments.
fn path_distance_m(points_m: &[Vec2], at_m: [f64; 2], radius_m: f64) -> Option<f64> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for &Vec2 { x, y } in points_m {
        lo = [lo[0].min(f64::from(x)), lo[1].min(f64::from(y))];
        hi = [hi[0].max(f64::from(x)), hi[1].max(f64::from(y))];
    }
    if at_m[0] < lo[0] - radius_m
        || at_m[0] > hi[0] + radius_m
        || at_m[1] < lo[1] - radius_m
        || at_m[1] > hi[1] + radius_m
    {
        return None;
    }
    // Relative to `at_m`, so the cursor is the origin.
    let local = |p: Vec2| [f64::from(p.x) - at_m[0], f64::from(p.y) - at_m[1]];
    let mut best2 = match points_m.first() {
        Some(&p) => {
            let p = local(p);
            p[0] * p[0] + p[1] * p[1]
        }
        None => return None,
    };
    for pair in points_m.windows(2) {
        let (a, b) = (local(pair[0]), local(pair[1]));
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (-(a[0] * dx + a[1] * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (cx, cy) = (a[0] + t * dx, a[1] + t * dy);
        best2 = best2.min(cx * cx + cy * cy);
    }
    let best = best2.sqrt();
    (best <= radius_m).then_some(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dwa_render::CandidateKind;

    fn path(points_m: Vec<[f32; 2]>) -> CandidatePath {
        CandidatePath {
            points_m: points_m.into_iter().map(Vec2::from).collect(),
            kind: CandidateKind::Admissible,
            score: 0.5,
        }
    }

    #[test]
    fn the_same_cycle_keeps_its_candidates_revision_and_a_new_one_takes_another() {
        let mut state = AppState::new(super::super::state::default_map(), None);
        let mut canvas = Canvas::default();
        assert_eq!(canvas.scene(&state).candidates_revision, 0, "no cycle yet");
        state.step_once();
        let first = canvas.scene(&state);
        assert!(!first.candidates.is_empty());
        assert_ne!(first.candidates_revision, 0);
        let (revision, paths) = (first.candidates_revision, first.candidates.clone());
        drop(first);
        let again = canvas.scene(&state);
        assert_eq!(
            again.candidates_revision, revision,
            "same cycle, same revision"
        );
        assert_eq!(again.candidates, paths);
        drop(again);
        state.step_once();
        let next = canvas.scene(&state);
        assert_ne!(
            next.candidates_revision, revision,
            "a new cycle, a new revision"
        );
        assert_ne!(next.candidates, paths);
        drop(next);
        canvas.view.candidates = false;
        let hidden = canvas.scene(&state);
        assert!(hidden.candidates.is_empty());
        assert_eq!(hidden.candidates_revision, 0);
    }

    #[test]
    fn picks_the_nearest_path_within_the_radius_only() {
        let paths = vec![
            path(vec![[0.0, 0.0], [1.0, 0.0]]),
            path(vec![[0.0, 1.0], [1.0, 1.0]]),
        ];
        assert_eq!(pick_candidate(&paths, [0.5, 0.8], 0.3, 0.0), Some(1));
        assert_eq!(pick_candidate(&paths, [0.5, 0.1], 0.3, 0.0), Some(0));
        assert_eq!(pick_candidate(&paths, [0.5, 0.5], 0.3, 0.0), None);
        assert_eq!(pick_candidate(&paths, [3.0, 0.0], 0.3, 0.0), None);
    }

    #[test]
    fn at_a_tip_the_path_that_ends_there_wins_over_one_running_through() {
        // A short and a long straight path: the short one's end lies on the long one.
        let paths = vec![
            path(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
            path(vec![[0.0, 0.0], [1.0, 0.0]]),
        ];
        assert_eq!(pick_candidate(&paths, [1.0, 0.01], 0.2, 0.05), Some(1));
        assert_eq!(pick_candidate(&paths, [1.9, 0.0], 0.2, 0.05), Some(0));
    }
}
