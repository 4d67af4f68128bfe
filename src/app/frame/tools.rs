//! The tools panel on the left: map tools, the map's size, new and random maps, the file.

use super::dialogs::NewMapForm;
use super::App;
use crate::editor::{generate, Tool};

/// Settings of the random-obstacles tool.
#[derive(Clone, Debug)]
pub(super) struct RandomForm {
    pub(super) density: f64,
    pub(super) seed: u64,
}

impl App {
    pub(super) fn tools_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Tools");
        let editor = &mut self.state.editor;
        for tool in Tool::ALL {
            let selected = !self.canvas.inspect && editor.tool == tool;
            if ui
                .selectable_label(selected, tool.label())
                .on_hover_text(tool.hint())
                .clicked()
            {
                editor.tool = tool;
                self.canvas.inspect = false;
            }
        }
        if ui
            .selectable_label(self.canvas.inspect, "Inspect")
            .on_hover_text(crate::app::canvas::INSPECT_HINT)
            .clicked()
        {
            self.canvas.inspect = true;
        }
        ui.add_space(4.0);
        ui.horizontal(|ui| {
            ui.label("Brush");
            ui.add(
                egui::DragValue::new(&mut editor.brush_size_cells)
                    .range(1..=64)
                    .suffix(" cell(s)"),
            );
        });
        ui.checkbox(&mut editor.rectangle_clears, "rectangle clears");
        if self.canvas.inspect {
            ui.weak(crate::app::canvas::INSPECT_HINT);
        } else {
            ui.weak(editor.tool.hint());
        }
        if !self.canvas.inspect && self.state.editor.tool == Tool::Movers {
            ui.separator();
            ui.heading("Movers");
            self.movers_panel_ui(ui);
        }

        ui.separator();
        ui.heading("Map");
        let grid = &self.state.map.grid;
        let [w, h] = [
            grid.width() as f64 * grid.resolution_m(),
            grid.height() as f64 * grid.resolution_m(),
        ];
        ui.label(format!(
            "{} × {} cells, {:.2} m/cell\n{w:.1} × {h:.1} m, {} obstacles",
            grid.width(),
            grid.height(),
            grid.resolution_m(),
            grid.obstacle_count()
        ));
        if ui.button("New map…").clicked() {
            self.new_map = Some(NewMapForm::default());
        }
        if ui.button("Clear obstacles").clicked() {
            let cleared = generate::cleared(&self.state.map);
            self.state.replace_map(cleared);
        }
        ui.add_space(4.0);
        ui.label("Random obstacles");
        ui.horizontal(|ui| {
            let label = ui.label("density");
            ui.add(
                egui::DragValue::new(&mut self.random.density)
                    .range(0.0..=0.9)
                    .speed(0.01)
                    .fixed_decimals(2),
            )
            .labelled_by(label.id);
        });
        ui.horizontal(|ui| {
            let label = ui.label("seed");
            ui.add(egui::DragValue::new(&mut self.random.seed))
                .labelled_by(label.id);
        });
        if ui.button("Add random obstacles").clicked() {
            let map = generate::with_random_obstacles(
                &self.state.map,
                self.random.density,
                self.random.seed,
            );
            self.state.replace_map(map);
        }
        ui.separator();
        ui.heading("File");
        match &self.state.file {
            Some(path) => ui.label(path.display().to_string()),
            None => ui.weak("not saved yet"),
        };
        if self.state.dirty {
            ui.colored_label(ui.visuals().warn_fg_color, "unsaved edits");
        }
        ui.weak("Drop a map file onto the window to open it.");
    }
}
