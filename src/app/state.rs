//! The app's state, independent of winit, wgpu and egui, so tests can drive it directly.
//!
//! Every map change goes through here: the editor changes the [`Map`], the history records
//! the edit, and [`AppState::apply_effect`] forwards it to the live [`Run`] so that the
//! planner sees it at its next cycle.

use std::path::{Path, PathBuf};
use std::time::Instant;

use dwa_planner::{CellRect, FuzzySystem, Params, Run};

use super::compare::Compare;
use super::playback::{FrameSteps, Playback, MAX_SPEED_BUDGET_S};
use super::recovery::Recovery;
use crate::editor::history::{Edit, EditEffect, History};
use crate::editor::{Editor, EditorOutput, Map};

use super::notices::Notices;

/// An action that would lose unsaved edits, waiting for the user's answer.
#[derive(Clone, Debug)]
pub enum Pending {
    /// Open this file.
    Open(PathBuf),
    /// Replace the map with this one (a new map).
    Replace(Box<Map>),
    /// Quit the app.
    Quit,
}

/// Everything the app knows.
pub struct AppState {
    /// The map being edited (the world the run drives in).
    pub map: Map,
    /// The live run on `map`.
    pub run: Run,
    /// Planner parameters the next run uses (the live run was built from them).
    pub params: Params,
    /// The fuzzy weight controller.
    pub fuzzy: FuzzySystem,
    pub playback: Playback,
    pub editor: Editor,
    pub history: History,
    /// The file the map was opened from or saved to (`None`: never saved).
    pub file: Option<PathBuf>,
    /// Edits since the last save or open.
    pub dirty: bool,
    pub notices: Notices,
    /// World position under the pointer, if it is over the canvas.
    pub cursor_world: Option<[f64; 2]>,
    /// The cycle the plots and canvas show (`None`: the newest).
    pub selected_cycle: Option<usize>,
    /// An action waiting for the unsaved-edits prompt.
    pub pending: Option<Pending>,
    /// The user confirmed quitting.
    pub quit: bool,
    /// Bumped whenever the world grid changes, so the canvas knows to re-upload cells.
    pub grid_revision: u64,
    /// Bumped whenever the map is replaced or opened, so the canvas fits it to the window.
    pub map_revision: u64,
    /// Where unsaved edits are autosaved (`None` in tests: no autosave).
    pub recovery: Option<Recovery>,
    /// Compare mode: the original planner's run beside `run`.
    pub compare: Compare,
    /// Bumped whenever `run` is replaced (reset, new map), so caches of its cycles (the
    /// canvas's candidate paths) know that cycle `i` is another cycle now.
    pub run_generation: u64,
}

/// A run on `map` with `params` and `fuzzy`, candidates captured for drawing.
pub fn new_run(map: &Map, params: &Params, fuzzy: &FuzzySystem) -> Result<Run, String> {
    let mut run = Run::from_parts(
        map.grid.clone(),
        map.start,
        map.goal,
        params.clone(),
        fuzzy.clone(),
    )
    .map_err(|e| e.to_string())?;
    run.set_movers(map.movers.clone())
        .map_err(|e| e.to_string())?;
    run.set_capture_candidates(true);
    Ok(run)
}

/// The map the app opens on when no file is given: Map 1 of the paper (Table 4 setting).
pub fn default_map() -> Map {
    dwa_planner::builtin_map1()
}

/// Runs of horizontally neighbouring cells of one value, from cells sorted by (row, column).
fn row_runs(cells: &[(usize, usize, bool)]) -> Vec<(CellRect, bool)> {
    let mut runs: Vec<(CellRect, bool)> = Vec::new();
    for &(ix, iy, value) in cells {
        match runs.last_mut() {
            Some((rect, v)) if *v == value && rect.min_iy == iy && rect.max_ix == ix => {
                rect.max_ix = ix + 1;
            }
            _ => runs.push((CellRect::cell(ix, iy), value)),
        }
    }
    runs
}

impl AppState {
    /// The state on `map` with the paper's improved planner.
    pub fn new(map: Map, recovery: Option<Recovery>) -> Self {
        let params = Params::paper_improved();
        let fuzzy = FuzzySystem::paper();
        let mut notices = Notices::default();
        let (map, run) = match new_run(&map, &params, &fuzzy) {
            Ok(run) => (map, run),
            Err(message) => {
                // The paper parameters are valid; only a map with non-finite endpoints fails.
                notices.error(format!("cannot run on that map ({message}): Map 1 instead"));
                let map = default_map();
                let run = new_run(&map, &params, &fuzzy)
                    .unwrap_or_else(|e| panic!("the built-in map must give a run: {e}"));
                (map, run)
            }
        };
        Self {
            map,
            run,
            params,
            fuzzy,
            playback: Playback::default(),
            editor: Editor::default(),
            history: History::new(),
            file: None,
            dirty: false,
            notices,
            cursor_world: None,
            selected_cycle: None,
            pending: None,
            quit: false,
            grid_revision: 0,
            map_revision: 0,
            recovery,
            compare: Compare::default(),
            run_generation: 0,
        }
    }

    /// Turns compare mode on (a second run of the original planner starts from the start
    /// with the main run) or off.
    pub fn set_compare(&mut self, enabled: bool) {
        self.compare.enabled = enabled;
        // Both runs start together, so that they stay in lockstep.
        self.reset_run();
    }

    /// Chooses what the second run of compare mode is; in compare mode both runs restart.
    pub fn set_compare_with(&mut self, with: crate::app::compare::CompareWith) {
        self.compare.with = with;
        if self.compare.enabled {
            self.reset_run();
        }
    }

    /// Sets the original planner's fixed β and γ; in compare mode both runs restart.
    pub fn set_compare_weights(&mut self, beta: f64, gamma: f64) {
        self.compare.beta = beta;
        self.compare.gamma = gamma;
        if self.compare.enabled {
            self.reset_run();
        }
    }

    /// The original planner's run on the current map, when compare mode is on. A failure
    /// turns compare mode off with a notice.
    fn rebuild_compare(&mut self) {
        self.compare.run = None;
        if !self.compare.enabled {
            return;
        }
        let params = self.compare.params(&self.params);
        match params
            .validate()
            .map_err(|e| e.to_string())
            .and_then(|()| new_run(&self.map, &params, &self.fuzzy))
        {
            Ok(run) => self.compare.run = Some(run),
            Err(message) => {
                self.compare.enabled = false;
                self.notices
                    .error(format!("cannot start the compare run: {message}"));
            }
        }
    }

    /// Whether every live run (the main one and, in compare mode, the original one) ended.
    pub fn finished(&self) -> bool {
        self.run.outcome().is_some()
            && self
                .compare
                .run
                .as_ref()
                .is_none_or(|r| r.outcome().is_some())
    }

    /// One cycle of every run that has not ended (lockstep: cycle i of both runs is time i·dt).
    fn step_all(&mut self) {
        if self.run.outcome().is_none() {
            self.run.step();
        }
        if let Some(run) = &mut self.compare.run {
            if run.outcome().is_none() {
                run.step();
            }
        }
    }

    /// The map's display name: the file name when there is one.
    pub fn display_name(&self) -> String {
        match &self.file {
            Some(path) => path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| path.display().to_string()),
            None => self.map.name.clone(),
        }
    }

    /// Rebuilds the run from the map and the parameters (Reset). Invalid parameters keep the
    /// old run and say why.
    pub fn reset_run(&mut self) {
        match new_run(&self.map, &self.params, &self.fuzzy) {
            Ok(run) => {
                self.run = run;
                self.run_generation += 1;
                self.selected_cycle = None;
                self.grid_revision += 1;
                self.rebuild_compare();
            }
            Err(message) => self
                .notices
                .error(format!("cannot restart the run: {message}")),
        }
        self.playback.stop();
    }

    /// Runs exactly one planning cycle (Step) of each run that has not ended (both runs in
    /// compare mode). Returns whether any run advanced.
    pub fn step_once(&mut self) -> bool {
        if self.finished() {
            return false;
        }
        self.step_all();
        self.after_steps();
        true
    }

    /// Advances playback for a frame that took `frame_s` seconds; returns the cycles run.
    pub fn advance(&mut self, frame_s: f64) -> usize {
        let dt_s = self.run.params().dt_s;
        let mut cycles = 0;
        match self.playback.steps_for_frame(frame_s, dt_s) {
            FrameSteps::Cycles(n) => {
                for _ in 0..n {
                    if self.finished() {
                        break;
                    }
                    self.step_all();
                    cycles += 1;
                }
            }
            FrameSteps::UntilBudget => {
                let started = Instant::now();
                while !self.finished() && started.elapsed().as_secs_f64() < MAX_SPEED_BUDGET_S {
                    self.step_all();
                    cycles += 1;
                }
            }
        }
        if cycles > 0 {
            self.after_steps();
        }
        cycles
    }

    fn after_steps(&mut self) {
        if self.finished() {
            self.playback.stop();
        }
        if self.params.sensor_range_m.is_some() {
            // What the planner knows changes as it moves.
            self.grid_revision += 1;
        }
    }

    /// Forwards one editor effect to the live run.
    pub fn apply_effect(&mut self, effect: EditEffect) {
        match effect {
            EditEffect::Cells { bounds, mut cells } => {
                // The run takes rectangles of one value. A full rectangle goes in one call;
                // anything else as runs of neighbouring cells along each row, so that even a
                // wide brush on a large map updates the distance field only where it changed.
                let all_same = cells.windows(2).all(|w| w[0].2 == w[1].2);
                let area = (bounds.max_ix - bounds.min_ix) * (bounds.max_iy - bounds.min_iy);
                if all_same && area == cells.len() {
                    if let Some(&(_, _, value)) = cells.first() {
                        self.run.set_cells(bounds, value);
                        if let Some(run) = &mut self.compare.run {
                            run.set_cells(bounds, value);
                        }
                    }
                } else {
                    cells.sort_unstable_by_key(|&(ix, iy, _)| (iy, ix));
                    for (rect, value) in row_runs(&cells) {
                        self.run.set_cells(rect, value);
                        // Compare mode: the original planner sees the same world.
                        if let Some(run) = &mut self.compare.run {
                            run.set_cells(rect, value);
                        }
                    }
                }
                self.grid_revision += 1;
            }
            EditEffect::Endpoints => self.reset_run(),
            EditEffect::Map => {
                self.reset_run();
                self.map_revision += 1;
            }
        }
        self.dirty = true;
    }

    /// Takes what one editor event did: effects to the run, a finished edit to the history.
    pub fn take_editor_output(&mut self, out: EditorOutput) {
        for effect in out.effects {
            self.apply_effect(effect);
        }
        if let Some(edit) = out.finished {
            self.history.record(edit);
        }
        if let Some(why) = out.refused {
            self.notices.error(why);
        }
    }

    /// Applies a whole-map edit (new map, clear, random obstacles) through the history.
    pub fn replace_map(&mut self, map: Map) {
        let edit = Edit::ReplaceMap {
            was: Box::new(self.map.clone()),
            now: Box::new(map),
        };
        let effect = edit.apply(&mut self.map, true);
        self.history.record(edit);
        self.apply_effect(effect);
    }

    /// Ctrl+Z.
    pub fn undo(&mut self) {
        if let Some(effect) = self.history.undo(&mut self.map) {
            self.apply_effect(effect);
        }
    }

    /// Ctrl+Shift+Z / Ctrl+Y.
    pub fn redo(&mut self) {
        if let Some(effect) = self.history.redo(&mut self.map) {
            self.apply_effect(effect);
        }
    }

    /// Opens `path`, asking first when there are unsaved edits. This is the path for the
    /// file dialog, drag-and-drop and the command line alike.
    pub fn request_open(&mut self, path: PathBuf) {
        if self.dirty {
            self.pending = Some(Pending::Open(path));
        } else {
            self.open_path(&path);
        }
    }

    /// Replaces the map with a new one, asking first when there are unsaved edits.
    pub fn request_new_map(&mut self, map: Map) {
        if self.dirty {
            self.pending = Some(Pending::Replace(Box::new(map)));
        } else {
            self.install_map(map, None);
        }
    }

    /// The window's close button: `true` when it may close now.
    pub fn request_quit(&mut self) -> bool {
        if self.dirty {
            self.pending = Some(Pending::Quit);
            false
        } else {
            self.quit = true;
            true
        }
    }

    /// The answer to the unsaved-edits prompt: `save` first (when the map has a file), or
    /// discard; `None` cancels.
    pub fn resolve_pending(&mut self, answer: Option<bool>) {
        let Some(pending) = self.pending.take() else {
            return;
        };
        match answer {
            None => {}
            Some(save) => {
                if save && !self.save() {
                    // Saving failed (the notice says why): keep the edits, do nothing.
                    return;
                }
                if !save {
                    // The user chose to lose the edits: the recovery copy goes with them.
                    if let Some(r) = &self.recovery {
                        r.remove();
                    }
                }
                match pending {
                    Pending::Open(path) => self.open_path(&path),
                    Pending::Replace(map) => self.install_map(*map, None),
                    Pending::Quit => self.quit = true,
                }
            }
        }
    }

    /// Loads `path`; a bad file leaves a notice and keeps the current map.
    pub fn open_path(&mut self, path: &Path) {
        match dwa_planner::load_map(path) {
            Ok(map) => {
                // Only RON files are saved back in place; other formats are "Save as".
                let is_ron = path
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("ron"));
                self.install_map(map, is_ron.then(|| path.to_path_buf()));
            }
            Err(e) => self.notices.error(format!("cannot open the map: {e}")),
        }
    }

    /// Makes `map` the current map, forgetting the history (its edits were the old map's).
    pub fn install_map(&mut self, map: Map, file: Option<PathBuf>) {
        match new_run(&map, &self.params, &self.fuzzy) {
            Ok(run) => {
                self.map = map;
                self.run = run;
                self.run_generation += 1;
                self.file = file;
                self.dirty = false;
                self.history.clear();
                self.editor.cancel();
                self.selected_cycle = None;
                self.playback.stop();
                self.grid_revision += 1;
                self.map_revision += 1;
                self.rebuild_compare();
            }
            Err(message) => self
                .notices
                .error(format!("cannot run on that map: {message}")),
        }
    }

    /// Saves to the current file; `false` (with a notice) when there is none or it fails.
    pub fn save(&mut self) -> bool {
        match self.file.clone() {
            Some(path) => self.save_as(&path),
            None => {
                self.notices
                    .error("the map has no file yet: use Save as… to choose one");
                false
            }
        }
    }

    /// Saves atomically to `path` (a `.ron` extension is added when missing).
    pub fn save_as(&mut self, path: &Path) -> bool {
        let path = if path.extension().is_none() {
            path.with_extension("ron")
        } else {
            path.to_path_buf()
        };
        match dwa_planner::save_map(&path, &self.map) {
            Ok(()) => {
                self.file = Some(path);
                self.dirty = false;
                if let Some(r) = &self.recovery {
                    r.remove();
                }
                true
            }
            Err(e) => {
                self.notices.error(format!("cannot save the map: {e}"));
                false
            }
        }
    }

    /// Sets new parameters: valid ones restart the run with them, invalid ones are refused
    /// with a notice that names the parameter.
    pub fn set_params(&mut self, params: Params) {
        match params.validate() {
            Ok(()) => {
                self.params = params;
                self.reset_run();
            }
            Err(e) => self.notices.error(e.to_string()),
        }
    }

    /// Writes the recovery copy when there are unsaved edits (called every few seconds).
    pub fn autosave(&mut self) {
        if !self.dirty {
            return;
        }
        if let Some(recovery) = &mut self.recovery {
            if let Err(message) = recovery.write(&self.map, self.file.as_deref()) {
                self.notices.error(message);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_runs_merge_neighbours_of_one_value_only() {
        let cells = [
            (1, 0, true),
            (2, 0, true),
            (3, 0, false),
            (5, 0, false),
            (1, 1, true),
            (2, 1, true),
        ];
        let runs = row_runs(&cells);
        let rects: Vec<(usize, usize, usize, bool)> = runs
            .iter()
            .map(|(r, v)| (r.min_ix, r.max_ix, r.min_iy, *v))
            .collect();
        assert_eq!(
            rects,
            [
                (1, 3, 0, true),
                (3, 4, 0, false),
                (5, 6, 0, false),
                (1, 3, 1, true)
            ]
        );
    }
}
