//! The Movers tool's panel: the map's movers, and the selected one's shape, speed, mode and
//! phase; delete it, or start a new one. Every change is one undoable edit.

use dwa_planner::{MoverShape, PathMode};

use super::App;
use crate::editor::history::EditEffect;
use crate::editor::movers::movers_edit;
use crate::editor::EditorOutput;

impl App {
    pub(super) fn movers_panel_ui(&mut self, ui: &mut egui::Ui) {
        let count = self.state.map.movers.len();
        let selected = self.state.editor.selected_mover.filter(|&m| m < count);
        ui.label(format!("{count} mover(s)"));
        ui.horizontal_wrapped(|ui| {
            for m in 0..count {
                if ui
                    .selectable_label(selected == Some(m), format!("mover {}", m + 1))
                    .clicked()
                {
                    self.state.editor.selected_mover = Some(m);
                }
            }
        });
        if ui
            .button("New mover")
            .on_hover_text("the next click on the map places a new mover")
            .clicked()
        {
            self.state.editor.selected_mover = None;
        }
        let Some(m) = selected else {
            ui.weak("click on the map to place a mover");
            return;
        };
        let was = self.state.map.movers.clone();
        let mut mover = was[m].clone();
        ui.label(format!("mover {}: {} waypoint(s)", m + 1, mover.path.len()));
        let mut disc = matches!(mover.shape, MoverShape::Disc { .. });
        ui.horizontal(|ui| {
            ui.radio_value(&mut disc, true, "disc shape");
            ui.radio_value(&mut disc, false, "rectangle shape");
        });
        mover.shape = match (disc, mover.shape) {
            (true, MoverShape::Rect { width_m, .. }) => MoverShape::Disc {
                radius_m: 0.5 * width_m,
            },
            (false, MoverShape::Disc { radius_m }) => MoverShape::Rect {
                length_m: 2.0 * radius_m,
                width_m: 2.0 * radius_m,
            },
            (_, shape) => shape,
        };
        match &mut mover.shape {
            MoverShape::Disc { radius_m } => {
                ui.add(
                    egui::DragValue::new(radius_m)
                        .range(0.05..=3.0)
                        .speed(0.01)
                        .prefix("radius ")
                        .suffix(" m"),
                );
            }
            MoverShape::Rect { length_m, width_m } => {
                ui.add(
                    egui::DragValue::new(length_m)
                        .range(0.05..=6.0)
                        .speed(0.01)
                        .prefix("length ")
                        .suffix(" m"),
                );
                ui.add(
                    egui::DragValue::new(width_m)
                        .range(0.05..=6.0)
                        .speed(0.01)
                        .prefix("width ")
                        .suffix(" m"),
                );
            }
        }
        let can_move = mover.path.len() > 1;
        ui.add_enabled(
            can_move,
            egui::DragValue::new(&mut mover.speed_mps)
                .range(0.0..=3.0)
                .speed(0.01)
                .prefix("speed ")
                .suffix(" m/s"),
        )
        .on_disabled_hover_text("a mover needs two waypoints to move");
        ui.horizontal(|ui| {
            ui.radio_value(&mut mover.mode, PathMode::PingPong, "back and forth");
            ui.radio_value(&mut mover.mode, PathMode::Loop, "loop");
        });
        ui.add(
            egui::DragValue::new(&mut mover.phase_s)
                .range(0.0..=600.0)
                .speed(0.1)
                .prefix("phase ")
                .suffix(" s"),
        )
        .on_hover_text("how far along its path the mover is at the start, in seconds of travel");
        let delete = ui.button("Delete mover").clicked();
        let mut now = was.clone();
        if delete {
            now.remove(m);
            self.state.editor.selected_mover = None;
        } else {
            now[m] = mover;
        }
        if now != was {
            self.state.map.movers = now;
            let edit = movers_edit(was, &self.state.map);
            self.state.take_editor_output(EditorOutput {
                effects: vec![EditEffect::Endpoints],
                finished: edit,
                refused: None,
            });
        }
    }
}
