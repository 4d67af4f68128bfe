//! The status bar (cursor, outcome, cycle, tool, timings) and the notices over the canvas.

use std::time::Duration;

use egui::RichText;

use super::App;
use crate::app::notices::Level;

impl App {
    pub(super) fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            match self.state.cursor_world {
                Some([x, y]) => {
                    let cell = self
                        .state
                        .map
                        .grid
                        .cell_at(x, y)
                        .map(|(ix, iy)| format!("cell ({ix}, {iy})"))
                        .unwrap_or_else(|| "outside the map".to_string());
                    ui.monospace(format!("x {x:7.2} m  y {y:7.2} m  {cell}"));
                }
                None => {
                    ui.monospace("cursor off the canvas");
                }
            }
            ui.separator();
            let playing = self.state.playback.playing;
            let describe = |outcome: Option<dwa_planner::Outcome>| match outcome {
                Some(o) => format!("outcome: {o}"),
                None if playing => "running".to_string(),
                None => "paused".to_string(),
            };
            let mut cycles = self.state.run.steps();
            match &self.state.compare.run {
                Some(other) => {
                    // Compare mode: each planner's own state (one may end before the other).
                    cycles = cycles.max(other.steps());
                    ui.label(format!(
                        "{}: {} · {}: {}",
                        crate::app::compare::main_label(self.state.run.params()),
                        describe(self.state.run.outcome()),
                        self.state.compare.label(),
                        describe(other.outcome())
                    ));
                }
                None => {
                    ui.label(describe(self.state.run.outcome()));
                }
            }
            ui.separator();
            ui.label(format!("cycle {cycles}"));
            if let Some(guide) = self.state.run.guide() {
                ui.separator();
                let phase = guide.phase();
                let recovering = phase != dwa_planner::guide::RecoveryPhase::None;
                let text = format!(
                    "path: {} replans, {} recoveries{}",
                    guide.replans(),
                    guide.recoveries(),
                    if recovering {
                        format!(" (recovering: {})", phase.as_str())
                    } else {
                        String::new()
                    }
                );
                if recovering {
                    ui.colored_label(crate::ui::palette::WARN, text);
                } else {
                    ui.label(text);
                }
            }
            ui.separator();
            let tool = if self.canvas.inspect {
                "Inspect"
            } else {
                self.state.editor.tool.label()
            };
            ui.label(format!("tool: {tool}"));
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if self.deterministic {
                    ui.monospace("frame — ms");
                } else {
                    let ms = |d: Option<Duration>| {
                        d.map_or("—".to_string(), |d| {
                            format!("{:.1}", d.as_secs_f64() * 1e3)
                        })
                    };
                    // The app's own work: planner steps and UI build (`App::ui`) plus the
                    // canvas's buffer upload (the renderer's prepare), all of last frame.
                    // The shell's figure also holds tessellation, waiting for the surface
                    // and presenting, so it is only in the tooltip.
                    let upload = self.canvas.last_prepare().map(|p| p.prepare_time);
                    let work = self.app_work.map(|a| a + upload.unwrap_or_default());
                    let ui_build = self
                        .app_work
                        .zip(self.planner_work)
                        .map(|(a, p)| a.saturating_sub(p));
                    ui.monospace(format!(
                        "work {} ms · frame {:.1} ms",
                        ms(work),
                        self.frame_interval_s * 1e3
                    ))
                    .on_hover_text(format!(
                        "work: the app's own work last frame (goal under 4 ms): planner {} ms \
                         + UI build {} ms + canvas upload {} ms.\nframe: time between the last \
                         two frames. The shell's whole frame (with tessellation, waiting for \
                         the window surface and presenting) took {} ms.",
                        ms(self.planner_work),
                        ms(ui_build),
                        ms(upload),
                        ms(self.frame_work)
                    ));
                }
            });
        });
    }

    pub(super) fn notices_ui(&mut self, ui: &mut egui::Ui) {
        let mut dismiss = None;
        for (i, notice) in self.state.notices.items().iter().enumerate() {
            let (fill, text_color) = match notice.level {
                Level::Error => (egui::Color32::from_rgb(90, 24, 24), egui::Color32::WHITE),
                Level::Info => (egui::Color32::from_rgb(24, 52, 90), egui::Color32::WHITE),
            };
            egui::Frame::new()
                .fill(fill)
                .inner_margin(egui::Margin::symmetric(8, 4))
                .corner_radius(4.0)
                .show(ui, |ui| {
                    ui.horizontal(|ui| {
                        let icon = if notice.level == Level::Error {
                            "Error:"
                        } else {
                            "Note:"
                        };
                        ui.label(
                            RichText::new(format!("{icon} {}", notice.text)).color(text_color),
                        );
                        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                            if ui.small_button("Dismiss").clicked() {
                                dismiss = Some(i);
                            }
                        });
                    });
                });
        }
        if let Some(i) = dismiss {
            self.state.notices.dismiss(i);
        }
    }
}
