//! The map editor: one file per tool (erasing is the paint stroke with free cells, in
//! [`paint`]) and an undo history. Tools turn pointer gestures (in
//! world coordinates: the canvas converts with the camera first) into map changes; every
//! finished gesture becomes one [`history::Edit`].
//!
//! Architecture invariant: the editor knows nothing of egui, the renderer or the planner's
//! run. It changes a [`Map`] and reports what changed ([`history::EditEffect`]); the app
//! forwards that to the live run and records the edit.

pub mod generate;
pub mod goal;
pub mod history;
pub mod movers;
pub mod paint;
pub mod rectangle;
pub mod start;

use dwa_planner::{CellRect, Pose};

/// The map type the editor changes (the planner's).
pub use dwa_planner::Map;

use history::{CellChange, Edit, EditEffect};

/// The editing tools.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    Paint,
    Erase,
    Rectangle,
    Start,
    Goal,
    Movers,
}

impl Tool {
    /// All tools, in toolbar order.
    pub const ALL: [Tool; 6] = [
        Tool::Paint,
        Tool::Erase,
        Tool::Rectangle,
        Tool::Start,
        Tool::Goal,
        Tool::Movers,
    ];

    /// The toolbar label.
    pub fn label(self) -> &'static str {
        match self {
            Tool::Paint => "Paint",
            Tool::Erase => "Erase",
            Tool::Rectangle => "Rectangle",
            Tool::Start => "Start",
            Tool::Goal => "Goal",
            Tool::Movers => "Movers",
        }
    }

    /// A one-line hint for the tooltip and status bar.
    pub fn hint(self) -> &'static str {
        match self {
            Tool::Paint => "drag to paint obstacles",
            Tool::Erase => "drag to erase obstacles",
            Tool::Rectangle => "drag from corner to corner to fill",
            Tool::Start => "click to place the start, drag to set its heading",
            Tool::Goal => "click to place the goal",
            Tool::Movers => {
                "click to place a mover, click again to give it waypoints, drag a waypoint to move it"
            }
        }
    }
}

/// A gesture in progress.
#[derive(Clone, Debug)]
enum Gesture {
    Stroke {
        last: [f64; 2],
        occupied: bool,
        changes: Vec<CellChange>,
    },
    Rect {
        anchor: [f64; 2],
        current: [f64; 2],
    },
    Start {
        press: [f64; 2],
        current: [f64; 2],
    },
    /// A mover's waypoint being dragged; `was` the movers before.
    Waypoint {
        mover: usize,
        index: usize,
        was: Vec<dwa_planner::Mover>,
    },
}

/// What one pointer event did.
#[derive(Debug, Default)]
pub struct EditorOutput {
    /// Changes already applied to the map, to forward to the live run now.
    pub effects: Vec<EditEffect>,
    /// A finished gesture, to record in the history.
    pub finished: Option<Edit>,
    /// A refusal to show the user (a start inside an obstacle, a goal outside the map).
    pub refused: Option<String>,
}

/// What the canvas draws on top of the map while a gesture is in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Preview {
    /// The rectangle that will be filled.
    Rect(CellRect),
    /// The start that will be placed.
    Start(Pose),
}

/// The editor's state: the tool, its settings and the gesture in progress.
#[derive(Clone, Debug)]
pub struct Editor {
    pub tool: Tool,
    /// Side of the square brush, in cells.
    pub brush_size_cells: usize,
    /// The rectangle tool clears instead of filling.
    pub rectangle_clears: bool,
    /// The mover the Movers tool edits (its panel shows it; a click adds a waypoint to it).
    pub selected_mover: Option<usize>,
    gesture: Option<Gesture>,
}

impl Default for Editor {
    fn default() -> Self {
        Self {
            tool: Tool::Paint,
            brush_size_cells: 1,
            rectangle_clears: false,
            selected_mover: None,
            gesture: None,
        }
    }
}

impl Editor {
    /// The pointer went down on the canvas at world point `at`.
    pub fn press(&mut self, map: &mut Map, at: [f64; 2]) -> EditorOutput {
        let mut out = EditorOutput::default();
        match self.tool {
            Tool::Paint | Tool::Erase => {
                let occupied = self.tool == Tool::Paint;
                let mut changes = Vec::new();
                let cells = paint::stroke_segment(
                    map,
                    at,
                    at,
                    self.brush_size_cells,
                    occupied,
                    &mut changes,
                );
                push_cells(&mut out, cells);
                self.gesture = Some(Gesture::Stroke {
                    last: at,
                    occupied,
                    changes,
                });
            }
            Tool::Rectangle => {
                self.gesture = Some(Gesture::Rect {
                    anchor: at,
                    current: at,
                })
            }
            Tool::Start => {
                self.gesture = Some(Gesture::Start {
                    press: at,
                    current: at,
                })
            }
            Tool::Movers => self.press_movers(map, at, &mut out),
            Tool::Goal => match goal::goal_at(map, at) {
                Ok(goal) => {
                    let edit = Edit::Goal {
                        was: map.goal,
                        now: goal,
                    };
                    out.effects.push(edit.apply(map, true));
                    out.finished = Some(edit);
                }
                Err(why) => out.refused = Some(why),
            },
        }
        out
    }

    /// The Movers tool's press: pick up a waypoint, or add one to the selected mover, or
    /// place a new mover.
    fn press_movers(&mut self, map: &mut Map, at: [f64; 2], out: &mut EditorOutput) {
        self.selected_mover = self.selected_mover.filter(|&m| m < map.movers.len());
        if let Some((mover, index)) = movers::waypoint_near(map, self.selected_mover, at) {
            self.selected_mover = Some(mover);
            self.gesture = Some(Gesture::Waypoint {
                mover,
                index,
                was: map.movers.clone(),
            });
            return;
        }
        let was = map.movers.clone();
        match self.selected_mover {
            Some(m) => map.movers = movers::with_waypoint(&map.movers, m, at),
            None => {
                map.movers.push(movers::new_mover(at));
                self.selected_mover = Some(map.movers.len() - 1);
            }
        }
        if let Some(edit) = movers::movers_edit(was, map) {
            out.effects.push(EditEffect::Endpoints);
            out.finished = Some(edit);
        }
    }

    /// The pointer moved to `at` with the button held.
    pub fn drag(&mut self, map: &mut Map, at: [f64; 2]) -> EditorOutput {
        let mut out = EditorOutput::default();
        let size = self.brush_size_cells;
        match &mut self.gesture {
            Some(Gesture::Stroke {
                last,
                occupied,
                changes,
            }) => {
                let cells = paint::stroke_segment(map, *last, at, size, *occupied, changes);
                *last = at;
                push_cells(&mut out, cells);
            }
            Some(Gesture::Rect { current, .. }) | Some(Gesture::Start { current, .. }) => {
                *current = at;
            }
            Some(Gesture::Waypoint { mover, index, .. }) => {
                // The map follows the pointer; the run takes the change on release.
                if let Some(point) = map
                    .movers
                    .get_mut(*mover)
                    .and_then(|m| m.path.get_mut(*index))
                {
                    *point = at;
                }
            }
            None => {}
        }
        out
    }

    /// The pointer was released at `at`: the gesture becomes one edit.
    pub fn release(&mut self, map: &mut Map, at: [f64; 2]) -> EditorOutput {
        let mut out = self.drag(map, at);
        match self.gesture.take() {
            Some(Gesture::Stroke { changes, .. }) => out.finished = Some(Edit::Cells(changes)),
            Some(Gesture::Rect { anchor, current }) => {
                if let Some(rect) = rectangle::rect_between(map, anchor, current) {
                    let edit = rectangle::fill_rect(map, rect, !self.rectangle_clears);
                    if let Edit::Cells(changes) = &edit {
                        push_cells(
                            &mut out,
                            changes.iter().map(|c| (c.ix, c.iy, c.now)).collect(),
                        );
                    }
                    out.finished = Some(edit);
                }
            }
            Some(Gesture::Start { press, current }) => {
                match start::start_from_drag(map, press, current, map.start.heading_rad) {
                    Ok(pose) => {
                        let edit = Edit::Start {
                            was: map.start,
                            now: pose,
                        };
                        out.effects.push(edit.apply(map, true));
                        out.finished = Some(edit);
                    }
                    Err(why) => out.refused = Some(why),
                }
            }
            Some(Gesture::Waypoint { was, .. }) => {
                if let Some(edit) = movers::movers_edit(was, map) {
                    out.effects.push(EditEffect::Endpoints);
                    out.finished = Some(edit);
                }
            }
            None => {}
        }
        out
    }

    /// Drops the gesture in progress (the map it was on was replaced).
    pub fn cancel(&mut self) {
        self.gesture = None;
    }

    /// Whether a gesture is in progress.
    pub fn is_active(&self) -> bool {
        self.gesture.is_some()
    }

    /// What to draw for the gesture in progress.
    pub fn preview(&self, map: &Map) -> Option<Preview> {
        match &self.gesture {
            Some(Gesture::Rect { anchor, current }) => {
                rectangle::rect_between(map, *anchor, *current).map(Preview::Rect)
            }
            Some(Gesture::Start { press, current }) => {
                start::start_from_drag(map, *press, *current, map.start.heading_rad)
                    .ok()
                    .map(Preview::Start)
            }
            _ => None,
        }
    }
}

fn push_cells(out: &mut EditorOutput, cells: Vec<(usize, usize, bool)>) {
    if cells.is_empty() {
        return;
    }
    let bounds = cells
        .iter()
        .fold(CellRect::cell(cells[0].0, cells[0].1), |b, &(ix, iy, _)| {
            b.union(&CellRect::cell(ix, iy))
        });
    out.effects.push(EditEffect::Cells { bounds, cells });
}

#[cfg(test)]
mod tests {
    use super::*;
    use dwa_planner::Grid;

    fn map() -> Map {
        Map {
            name: "t".into(),
            grid: Grid::new(10, 10, 0.5, [0.0, 0.0]),
            start: Pose::new(0.25, 0.25, 0.0),
            goal: [4.0, 4.0],
            movers: Vec::new(),
        }
    }

    #[test]
    fn a_stroke_is_one_edit_that_undo_removes() {
        let mut m = map();
        let mut editor = Editor::default();
        let mut history = history::History::new();
        let first = editor.press(&mut m, [1.1, 1.1]);
        assert_eq!(first.effects.len(), 1, "the press paints at once");
        editor.drag(&mut m, [3.1, 1.1]);
        let done = editor.release(&mut m, [3.1, 1.1]);
        let edit = done.finished.expect("a finished stroke");
        history.record(edit);
        assert_eq!(m.grid.obstacle_count(), 5);
        history.undo(&mut m);
        assert_eq!(m.grid.obstacle_count(), 0);
    }

    #[test]
    fn start_drag_sets_heading_and_refusal_is_reported() {
        let mut m = map();
        let mut editor = Editor {
            tool: Tool::Start,
            ..Editor::default()
        };
        editor.press(&mut m, [2.0, 2.0]);
        editor.drag(&mut m, [2.0, 3.0]);
        assert!(matches!(editor.preview(&m), Some(Preview::Start(_))));
        let out = editor.release(&mut m, [2.0, 3.0]);
        assert!(out.finished.is_some());
        assert!((m.start.heading_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        m.grid.set(8, 8, true);
        editor.press(&mut m, [4.2, 4.2]);
        let refused = editor.release(&mut m, [4.2, 4.2]);
        assert!(refused.refused.is_some() && refused.finished.is_none());
    }
}
