//! Undo and redo of every map edit.
//!
//! An [`Edit`] records both sides of a change (what was, what is now), so undo and redo are
//! the same operation in two directions. The history knows nothing of the planner: applying
//! an edit returns an [`EditEffect`] that says what changed, and the app forwards that to the
//! live run.

use dwa_planner::{CellRect, Mover, Pose};

use super::Map;

/// One changed cell of a stroke or fill.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellChange {
    pub ix: usize,
    pub iy: usize,
    /// The cell before the edit (`true` = obstacle).
    pub was: bool,
    /// The cell after the edit.
    pub now: bool,
}

/// One undoable edit of the map.
#[derive(Clone, Debug)]
pub enum Edit {
    /// A brush stroke or a rectangle fill: only cells that really changed are listed.
    Cells(Vec<CellChange>),
    /// The start pose moved or turned.
    Start { was: Pose, now: Pose },
    /// The goal moved.
    Goal { was: [f64; 2], now: [f64; 2] },
    /// The whole map was replaced (new map, clear, random obstacles).
    ReplaceMap { was: Box<Map>, now: Box<Map> },
    /// The moving obstacles changed (placed, moved, edited, deleted).
    Movers { was: Vec<Mover>, now: Vec<Mover> },
}

/// What applying an edit changed, so the app can tell the live run.
#[derive(Clone, Debug, PartialEq)]
pub enum EditEffect {
    /// Cells changed; the listed cells now hold the given values. `bounds` holds them all.
    Cells {
        bounds: CellRect,
        cells: Vec<(usize, usize, bool)>,
    },
    /// The start, the goal or the movers changed: the run must restart.
    Endpoints,
    /// The whole map changed: the run must be rebuilt.
    Map,
}

impl Edit {
    /// Applies the edit forward (`redo == true`) or backward.
    pub fn apply(&self, map: &mut Map, redo: bool) -> EditEffect {
        match self {
            Edit::Cells(changes) => {
                let mut bounds = CellRect {
                    min_ix: 0,
                    min_iy: 0,
                    max_ix: 0,
                    max_iy: 0,
                };
                let mut cells = Vec::with_capacity(changes.len());
                for c in changes {
                    let value = if redo { c.now } else { c.was };
                    map.grid.set(c.ix, c.iy, value);
                    bounds = bounds.union(&CellRect::cell(c.ix, c.iy));
                    cells.push((c.ix, c.iy, value));
                }
                EditEffect::Cells { bounds, cells }
            }
            Edit::Start { was, now } => {
                map.start = if redo { *now } else { *was };
                EditEffect::Endpoints
            }
            Edit::Goal { was, now } => {
                map.goal = if redo { *now } else { *was };
                EditEffect::Endpoints
            }
            Edit::ReplaceMap { was, now } => {
                *map = if redo {
                    (**now).clone()
                } else {
                    (**was).clone()
                };
                EditEffect::Map
            }
            Edit::Movers { was, now } => {
                map.movers = if redo { now.clone() } else { was.clone() };
                EditEffect::Endpoints
            }
        }
    }

    /// Whether the edit changes nothing (an empty stroke, a click that moved nothing).
    pub fn is_noop(&self) -> bool {
        match self {
            Edit::Cells(changes) => changes.is_empty(),
            Edit::Start { was, now } => was == now,
            Edit::Goal { was, now } => was == now,
            Edit::ReplaceMap { was, now } => was == now,
            Edit::Movers { was, now } => was == now,
        }
    }
}

/// The undo and redo stacks.
#[derive(Debug, Default)]
pub struct History {
    undo: Vec<Edit>,
    redo: Vec<Edit>,
}

/// How many edits are kept; the oldest are dropped first (a map replacement can be large).
const MAX_EDITS: usize = 200;

impl History {
    /// An empty history.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records an edit that has already been applied to the map. Clears the redo stack.
    /// No-op edits are not recorded.
    pub fn record(&mut self, edit: Edit) {
        if edit.is_noop() {
            return;
        }
        self.redo.clear();
        self.undo.push(edit);
        if self.undo.len() > MAX_EDITS {
            self.undo.remove(0);
        }
    }

    /// Undoes the newest edit; `None` when there is nothing to undo.
    pub fn undo(&mut self, map: &mut Map) -> Option<EditEffect> {
        let edit = self.undo.pop()?;
        let effect = edit.apply(map, false);
        self.redo.push(edit);
        Some(effect)
    }

    /// Redoes the newest undone edit; `None` when there is nothing to redo.
    pub fn redo(&mut self, map: &mut Map) -> Option<EditEffect> {
        let edit = self.redo.pop()?;
        let effect = edit.apply(map, true);
        self.undo.push(edit);
        Some(effect)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Forgets everything (a file was opened: its edits are not this map's).
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dwa_planner::Grid;

    fn small_map() -> Map {
        Map {
            name: "t".into(),
            grid: Grid::new(4, 4, 0.5, [0.0, 0.0]),
            start: Pose::new(0.25, 0.25, 0.0),
            goal: [1.75, 1.75],
            movers: Vec::new(),
        }
    }

    #[test]
    fn undo_then_redo_restores_both_sides() {
        let mut map = small_map();
        let mut history = History::new();
        map.grid.set(2, 1, true);
        history.record(Edit::Cells(vec![CellChange {
            ix: 2,
            iy: 1,
            was: false,
            now: true,
        }]));
        assert!(history.undo(&mut map).is_some());
        assert!(!map.grid.is_obstacle(2, 1));
        assert!(history.redo(&mut map).is_some());
        assert!(map.grid.is_obstacle(2, 1));
        assert!(history.redo(&mut map).is_none(), "nothing left to redo");
    }

    #[test]
    fn a_new_edit_clears_redo_and_noops_are_not_recorded() {
        let mut map = small_map();
        let mut history = History::new();
        let goal_edit = Edit::Goal {
            was: map.goal,
            now: [1.0, 1.0],
        };
        goal_edit.apply(&mut map, true);
        history.record(goal_edit);
        history.undo(&mut map);
        assert_eq!(map.goal, [1.75, 1.75]);
        history.record(Edit::Cells(vec![]));
        assert!(history.can_redo(), "an empty stroke must not clear redo");
        history.record(Edit::Start {
            was: map.start,
            now: Pose::new(1.0, 0.25, 0.0),
        });
        assert!(!history.can_redo());
    }
}
