//! The weight sweep in the planner side: its progress and controls, the heat map with the
//! live run's fuzzy weights across it, and a click that compares a pair with the live run.

use std::time::Instant;

use super::App;
use crate::app::compare::CompareWith;

/// Axis steps offered (over 0…2): 441, 121 or 25 pairs.
const STEPS: [f64; 3] = [0.1, 0.2, 0.5];

impl App {
    /// The collapsing "Weight sweep" section; the sweep runs only while it is open.
    pub(super) fn sweep_section_ui(&mut self, ui: &mut egui::Ui) {
        let shown = egui::CollapsingHeader::new("Weight sweep (original DWA per fixed β, γ)")
            .default_open(self.expand_sweep)
            .show(ui, |ui| self.sweep_ui(ui));
        self.sweep.open = shown.body_returned.is_some();
        if !self.sweep.open {
            self.sweep.cells_rect = None;
        }
    }

    fn sweep_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.label("step");
            let mut step = self.sweep.step;
            egui::ComboBox::from_id_salt("sweep-step")
                .selected_text(format!("{step}"))
                .show_ui(ui, |ui| {
                    for s in STEPS {
                        ui.selectable_value(&mut step, s, format!("{s}"));
                    }
                });
            self.sweep.step = step;
            let running = self.sweep.job.as_ref().is_some_and(|job| !job.is_done());
            if running && ui.button("Cancel").clicked() {
                self.sweep.cancel();
            }
            let cancelled = self
                .sweep
                .job
                .as_ref()
                .is_some_and(|job| job.is_cancelled());
            if cancelled && ui.button("Recompute").clicked() {
                let grid = self.sweep.grid();
                self.sweep
                    .restart(&self.state.map, &self.state.params, grid);
            }
        });
        if let Some(error) = &self.sweep.error {
            ui.colored_label(ui.visuals().error_fg_color, error);
        }
        let Some(job) = &self.sweep.job else {
            ui.weak("starting…");
            return;
        };
        let (done, all) = job.progress();
        if job.is_cancelled() && done < all {
            ui.weak(format!("cancelled at {done}/{all} pairs"));
        } else if done < all {
            ui.add(
                egui::ProgressBar::new(done as f32 / all as f32)
                    .text(format!("{done}/{all} pairs")),
            );
        } else {
            let reached = job
                .results()
                .iter()
                .filter(|m| m.and_then(|m| m.outcome) == Some(dwa_planner::Outcome::Reached))
                .count();
            ui.label(format!("{reached}/{all} fixed pairs reach the goal"));
        }
        if self.sweep.is_stale(&self.state.map, &self.state.params) {
            ui.weak("the map or parameters changed: a new sweep starts after a pause");
        }
        let results = job.results();
        let trace = self.state.run.trace();
        let shown = crate::ui::shown_cycle(self.state.selected_cycle, trace.len());
        let live_path: Vec<(f64, f64)> = shown
            .map(|last| {
                trace[..=last]
                    .iter()
                    .map(|r| (r.weights.beta, r.weights.gamma))
                    .collect()
            })
            .unwrap_or_default();
        let picture = crate::ui::SweepPicture {
            grid: &job.grid,
            results: &results,
            live_path: &live_path,
        };
        let response = crate::ui::sweep_heat_map_ui(ui, &picture);
        self.sweep.cells_rect = response.cells_rect;
        crate::ui::sweep_legend_ui(ui);
        ui.weak("line: the live run's (β, γ) up to the shown cycle");
        if let Some((beta, gamma)) = response.clicked {
            self.state.compare.with = CompareWith::Original;
            self.state.compare.beta = beta;
            self.state.compare.gamma = gamma;
            self.state.set_compare(true);
        }
    }

    /// Keeps the sweep in step with the map and parameters; asks for a frame while it runs
    /// or waits out its pause.
    pub(super) fn update_sweep(&mut self, ctx: &egui::Context) {
        if let Some(wait) = self
            .sweep
            .update(&self.state.map, &self.state.params, Instant::now())
        {
            ctx.request_repaint_after(wait);
        }
    }
}
