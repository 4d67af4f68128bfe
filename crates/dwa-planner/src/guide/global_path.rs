//! The global path: the cheapest 8-connected chain of cells from the robot's cell to the
//! goal's on the known grid, A* with an octile heuristic.
//!
//! - The search runs on a lattice of the grid's cells split `k × k`, so that its spacing is
//!   at most half the robot's inscribed radius: on a coarse grid a gap a little wider than
//!   the robot still has lattice points it can pass through (on building maps at 0.05 m,
//!   `k` is 1 and the lattice is the grid).
//! - A cell can be entered when the robot's inscribed disc at its centre has positive exact
//!   clearance (the distance structure's distance less the inscribed radius).
//! - A diagonal step needs both cells it passes beside to be enterable: no corner cutting.
//! - A step costs its length times `1 + INFLATION_WEIGHT · ((inflation − c) / inflation)²`
//!   for a destination cell of clearance `c` below `inflation_m`: like a costmap's inflation,
//!   the path keeps away from walls where there is room, and still passes narrow doors.
//!
//! Clearances are computed lazily, capped at `inflation_m` (so the queries stay in the
//! distance structure's fast path), a run of cells along a row at a time (the structure's
//! per-cell lists are then read in order), and kept between plans: after the known grid
//! changes, [`GlobalPlanner::invalidate`] forgets only the cells within reach of the change.
//! Every array is sized once per grid; a plan allocates nothing but the path it returns and
//! what its open list grows to.
//!
//! Determinism: a fixed neighbour order and ties in the open list broken by cell index.

use super::open_list::OpenList;
use super::path::GuidePath;
use crate::cell_buffer::CellBuffer;
use crate::field::DistanceField;
use crate::grid::{CellRect, Grid};

/// How much a step next to an obstacle costs beyond its length, at zero clearance.
pub const INFLATION_WEIGHT: f64 = 4.0;

/// The lattice never holds more cells than this (a coarse grid is split less).
pub const MAX_LATTICE_CELLS: usize = 16_000_000;

/// Open-list buckets per lattice spacing of f: a few dozen keys per bucket on building maps.
const BUCKETS_PER_STEP: f64 = 64.0;

/// Not yet computed (a clearance is never NaN once computed).
const UNKNOWN: f32 = f32::NAN;

/// Neighbour steps: the four axis steps, then the four diagonals (the search's order).
const STEPS: [(i32, i32); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// Lattice cells along a row whose clearances are computed together.
const CLEARANCE_RUN: usize = 32;

/// `Cell::state`: the step from the parent (an index into [`STEPS`]) in the low bits, then
/// the expanded flag, then the generation of the plan that reached the cell (0: none).
const STEP_BITS: u32 = 0b111;
const EXPANDED: u32 = 0b1000;
const GENERATION_SHIFT: u32 = 4;
/// Generations wrap here: every state is cleared and counting starts again.
const MAX_GENERATION: u32 = u32::MAX >> GENERATION_SHIFT;

/// One lattice cell: its clearance (kept between plans) and its search state in the current
/// plan, side by side because a step reads both.
#[derive(Clone, Copy, Debug)]
struct Cell {
    /// Cost from the start (valid when `state` is of the current plan).
    cost: f64,
    /// Clearance capped at `inflation_m`, or [`UNKNOWN`].
    clearance: f32,
    /// See [`STEP_BITS`].
    state: u32,
}

impl Cell {
    const NEW: Cell = Cell {
        cost: 0.0,
        clearance: UNKNOWN,
        state: 0,
    };
}

/// The cell being expanded, as its steps to its neighbours see it.
struct Expansion {
    index: usize,
    ix: i64,
    iy: i64,
    /// Its cost from the start.
    cost: f64,
    /// The current plan's state of a reached cell (no step bits).
    reached: u32,
}

/// Why no path was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoPath {
    /// The start lies outside the grid.
    StartOutside,
    /// No enterable cell within the goal tolerance of the goal.
    GoalBlocked,
    /// The goal cannot be reached from the start.
    Unreachable,
}

/// The planner's reusable state for one grid size.
#[derive(Clone, Debug)]
pub struct GlobalPlanner {
    /// The grid this planner was made for: size, resolution, origin.
    grid_size: (usize, usize, f64),
    /// Lattice cells per grid cell along each axis.
    split: usize,
    /// The index offsets of [`STEPS`].
    offsets: [isize; 8],
    /// The lattice.
    width: usize,
    height: usize,
    resolution_m: f64,
    origin_m: [f64; 2],
    inscribed_m: f64,
    inflation_m: f64,
    /// Per lattice cell (`iy · width + ix`).
    cells: CellBuffer<Cell>,
    /// The current plan's number (0 before the first), in the cells' states.
    generation: u32,
    /// The open list, ordered by f, then by cell index.
    open: OpenList,
    /// Cells expanded by the last plan.
    expanded: usize,
}

impl GlobalPlanner {
    /// A planner for grids like `grid`, for a robot whose inscribed radius is `inscribed_m`,
    /// with inflation up to `inflation_m` (positive).
    pub fn new(grid: &Grid, inscribed_m: f64, inflation_m: f64) -> Self {
        let grid_cells = (grid.width() * grid.height()).max(1);
        let wanted = if inscribed_m > 0.0 {
            (grid.resolution_m() / (0.5 * inscribed_m)).ceil()
        } else {
            1.0
        };
        let room = ((MAX_LATTICE_CELLS / grid_cells) as f64)
            .sqrt()
            .floor()
            .max(1.0);
        let split = if wanted.is_finite() {
            wanted.clamp(1.0, room) as usize
        } else {
            1
        };
        let (width, height) = (grid.width() * split, grid.height() * split);
        let cells = width * height;
        Self {
            grid_size: (grid.width(), grid.height(), grid.resolution_m()),
            split,
            offsets: STEPS.map(|(dx, dy)| dx as isize + dy as isize * width as isize),
            width,
            height,
            resolution_m: grid.resolution_m() / split as f64,
            origin_m: grid.origin_m(),
            inscribed_m,
            inflation_m,
            cells: CellBuffer::filled(cells, Cell::NEW),
            generation: 0,
            open: OpenList::new(BUCKETS_PER_STEP / (grid.resolution_m() / split as f64)),
            expanded: 0,
        }
    }

    /// Whether this planner was made for grids of `grid`'s size, resolution and origin.
    pub fn fits(&self, grid: &Grid) -> bool {
        self.grid_size == (grid.width(), grid.height(), grid.resolution_m())
            && self.origin_m == grid.origin_m()
    }

    /// The lattice: width, height (cells) and spacing (metres).
    pub fn lattice(&self) -> (usize, usize, f64) {
        (self.width, self.height, self.resolution_m)
    }

    /// The lattice cells of the grid cells in `rect`.
    pub fn lattice_rect(&self, rect: CellRect) -> CellRect {
        CellRect {
            min_ix: rect.min_ix * self.split,
            min_iy: rect.min_iy * self.split,
            max_ix: (rect.max_ix * self.split).min(self.width),
            max_iy: (rect.max_iy * self.split).min(self.height),
        }
    }

    /// Cells expanded by the last plan (a diagnostic).
    pub fn expanded(&self) -> usize {
        self.expanded
    }

    /// Forgets the clearances that a change of the grid cells in `changed` can affect.
    pub fn invalidate(&mut self, changed: CellRect) {
        let changed = self.lattice_rect(changed);
        let margin =
            ((self.inscribed_m + self.inflation_m) / self.resolution_m).ceil() as usize + 2;
        let rect = CellRect {
            min_ix: changed.min_ix.saturating_sub(margin),
            min_iy: changed.min_iy.saturating_sub(margin),
            max_ix: (changed.max_ix + margin).min(self.width),
            max_iy: (changed.max_iy + margin).min(self.height),
        };
        for iy in rect.min_iy..rect.max_iy {
            let row = iy * self.width;
            for cell in &mut self.cells[row + rect.min_ix..row + rect.max_ix] {
                cell.clearance = UNKNOWN;
            }
        }
    }

    /// Forgets every clearance.
    pub fn invalidate_all(&mut self) {
        for cell in self.cells.iter_mut() {
            cell.clearance = UNKNOWN;
        }
    }

    /// The capped clearance of cell `index`, computed on first use.
    #[inline]
    pub fn clearance_of(&mut self, field: &DistanceField, index: usize) -> f32 {
        let c = self.cells[index].clearance;
        if !c.is_nan() {
            return c;
        }
        self.compute_clearances(field, index);
        self.cells[index].clearance
    }

    /// Computes the unknown clearances of the run of [`CLEARANCE_RUN`] cells along the row
    /// that holds cell `index`. Each is the same function of its cell alone, so it does not
    /// matter which cell asked first.
    #[cold]
    #[inline(never)]
    fn compute_clearances(&mut self, field: &DistanceField, index: usize) {
        let (ix, iy) = (index % self.width, index / self.width);
        let first = ix - ix % CLEARANCE_RUN;
        let last = (first + CLEARANCE_RUN).min(self.width);
        let y = self.origin_m[1] + (iy as f64 + 0.5) * self.resolution_m;
        let cap = self.inscribed_m + self.inflation_m;
        let mut xs = [0.0; CLEARANCE_RUN];
        for (x, ix) in xs.iter_mut().zip(first..last) {
            *x = self.origin_m[0] + (ix as f64 + 0.5) * self.resolution_m;
        }
        let mut distances = [0.0; CLEARANCE_RUN];
        let n = last - first;
        field.distances_capped_m(&xs[..n], y, cap, &mut distances[..n]);
        let row = iy * self.width;
        for (cell, d) in self.cells[row + first..row + last]
            .iter_mut()
            .zip(distances)
        {
            if cell.clearance.is_nan() {
                cell.clearance = (d - self.inscribed_m) as f32;
            }
        }
    }

    /// Whether the robot may stand at the centre of cell `index`.
    #[inline]
    pub fn enterable(&mut self, field: &DistanceField, index: usize) -> bool {
        self.clearance_of(field, index) > 0.0
    }

    /// The cost factor of entering a cell of clearance `c`: 1 away from obstacles, rising to
    /// `1 + INFLATION_WEIGHT` at zero clearance. Never increases with `c`.
    #[inline]
    pub fn cost_factor(&self, c: f32) -> f64 {
        let c = f64::from(c);
        if c >= self.inflation_m {
            1.0
        } else {
            let t = (self.inflation_m - c.max(0.0)) / self.inflation_m;
            1.0 + INFLATION_WEIGHT * t * t
        }
    }

    /// The cell to aim for: the goal's own cell when enterable, else the enterable cell
    /// nearest the goal whose centre lies within `tolerance_m` of it.
    fn target_cell(
        &mut self,
        field: &DistanceField,
        goal: [f64; 2],
        tolerance_m: f64,
    ) -> Option<usize> {
        let res = self.resolution_m;
        let to_cell = |v: f64, o: f64| ((v - o) / res).floor();
        let (gx, gy) = (
            to_cell(goal[0], self.origin_m[0]),
            to_cell(goal[1], self.origin_m[1]),
        );
        if !(gx.is_finite() && gy.is_finite()) {
            return None;
        }
        let inside = |x: f64, n: usize| x >= 0.0 && x < n as f64;
        if inside(gx, self.width) && inside(gy, self.height) {
            let index = gy as usize * self.width + gx as usize;
            if self.enterable(field, index) {
                return Some(index);
            }
        }
        let reach = (tolerance_m / res).ceil() + 1.0;
        let lo_x = (gx - reach).max(0.0) as usize;
        let lo_y = (gy - reach).max(0.0) as usize;
        let hi_x = ((gx + reach + 1.0).max(0.0) as usize).min(self.width);
        let hi_y = ((gy + reach + 1.0).max(0.0) as usize).min(self.height);
        let mut best: Option<(f64, usize)> = None;
        for iy in lo_y..hi_y {
            for ix in lo_x..hi_x {
                let cx = self.origin_m[0] + (ix as f64 + 0.5) * res;
                let cy = self.origin_m[1] + (iy as f64 + 0.5) * res;
                let d = (cx - goal[0]).hypot(cy - goal[1]);
                let index = iy * self.width + ix;
                if d <= tolerance_m
                    && best.is_none_or(|(b, _)| d < b)
                    && self.enterable(field, index)
                {
                    best = Some((d, index));
                }
            }
        }
        best.map(|(_, index)| index)
    }

    /// The cheapest path from `start` to `goal` on the grid that `field` was built from (the
    /// planner's grid size), ending within `tolerance_m` of the goal. The robot's own cell
    /// may be one it could not enter (it starts there); every other cell is enterable.
    pub fn plan(
        &mut self,
        field: &DistanceField,
        start: [f64; 2],
        goal: [f64; 2],
        tolerance_m: f64,
    ) -> Result<GuidePath, NoPath> {
        self.expanded = 0;
        let res = self.resolution_m;
        let (w, h) = (self.width, self.height);
        let cell_of = |p: [f64; 2]| -> Option<usize> {
            let u = ((p[0] - self.origin_m[0]) / res).floor();
            let v = ((p[1] - self.origin_m[1]) / res).floor();
            (u >= 0.0 && v >= 0.0 && u < w as f64 && v < h as f64)
                .then(|| v as usize * w + u as usize)
        };
        let source = cell_of(start).ok_or(NoPath::StartOutside)?;
        let target = self
            .target_cell(field, goal, tolerance_m)
            .ok_or(NoPath::GoalBlocked)?;

        if self.generation >= MAX_GENERATION {
            // Old states could collide with the new generation.
            for cell in self.cells.iter_mut() {
                cell.state = 0;
            }
            self.generation = 0;
        }
        self.generation += 1;
        let reached = self.generation << GENERATION_SHIFT;
        let expanded = reached | EXPANDED;
        let (tx, ty) = ((target % w) as i64, (target / w) as i64);
        let diagonal = std::f64::consts::SQRT_2 * res;
        let heuristic = |ix: i64, iy: i64| -> f64 {
            let dx = (ix - tx).unsigned_abs() as f64;
            let dy = (iy - ty).unsigned_abs() as f64;
            let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
            ((hi - lo) * res) + lo * diagonal
        };
        self.open.clear();
        self.cells[source].cost = 0.0;
        self.cells[source].state = reached;
        let (sx, sy) = ((source % w) as i64, (source / w) as i64);
        self.open.push(heuristic(sx, sy), source as u32);
        let mut found = false;
        while let Some(index) = self.open.pop() {
            let index = index as usize;
            let state = self.cells[index].state;
            if state & !STEP_BITS == expanded {
                continue;
            }
            self.cells[index].state = state | EXPANDED;
            self.expanded += 1;
            if index == target {
                found = true;
                break;
            }
            // The cell most likely expanded next and its neighbours: their memory arrives
            // while this one is expanded.
            if let Some(next) = self.open.peek() {
                let next = next as usize;
                for row in [next.wrapping_sub(w), next, next + w] {
                    self.cells.prefetch(row.wrapping_sub(1));
                    self.cells.prefetch(row + 1);
                }
            }
            let (ix, iy) = (index % w, index / w);
            let from = Expansion {
                index,
                ix: ix as i64,
                iy: iy as i64,
                cost: self.cells[index].cost,
                reached,
            };
            // Axis neighbours first: the diagonals need to know whether they are open.
            let right = ix + 1 < w && self.relax(field, &from, 0, res, &heuristic);
            let left = ix > 0 && self.relax(field, &from, 1, res, &heuristic);
            let up = iy + 1 < h && self.relax(field, &from, 2, res, &heuristic);
            let down = iy > 0 && self.relax(field, &from, 3, res, &heuristic);
            // No corner cutting: both cells beside a diagonal must be open (and so inside).
            if right && up {
                self.relax(field, &from, 4, diagonal, &heuristic);
            }
            if left && up {
                self.relax(field, &from, 5, diagonal, &heuristic);
            }
            if right && down {
                self.relax(field, &from, 6, diagonal, &heuristic);
            }
            if left && down {
                self.relax(field, &from, 7, diagonal, &heuristic);
            }
        }
        if !found {
            return Err(NoPath::Unreachable);
        }
        Ok(self.trace_back(source, target, start, goal))
    }

    /// Steps from the cell being expanded along `STEPS[k]` (inside the lattice), `step_m`
    /// long. Returns whether the neighbour there can be entered.
    #[inline(always)]
    fn relax(
        &mut self,
        field: &DistanceField,
        from: &Expansion,
        k: usize,
        step_m: f64,
        heuristic: &impl Fn(i64, i64) -> f64,
    ) -> bool {
        let next = from.index.wrapping_add_signed(self.offsets[k]);
        let c = self.clearance_of(field, next);
        if c <= 0.0 {
            return false;
        }
        let cell = self.cells[next];
        let known = cell.state & !STEP_BITS;
        if known == from.reached | EXPANDED {
            return true;
        }
        let g = from.cost + step_m * self.cost_factor(c);
        if known != from.reached || g < cell.cost {
            self.cells[next].cost = g;
            self.cells[next].state = from.reached | k as u32;
            let (dx, dy) = STEPS[k];
            let f = g + heuristic(from.ix + i64::from(dx), from.iy + i64::from(dy));
            self.open.push(f, next as u32);
        }
        true
    }

    /// The cost of the last plan to `index` (valid for cells the last plan reached).
    pub fn cost_to(&self, index: usize) -> Option<f64> {
        let cell = self.cells.get(index)?;
        (self.generation > 0 && cell.state >> GENERATION_SHIFT == self.generation)
            .then_some(cell.cost)
    }

    /// Walks the parents back from `target` and turns the chain into a polyline: the start
    /// point, the centres of the cells where the chain turns, the target's centre and the
    /// goal point.
    fn trace_back(
        &self,
        source: usize,
        target: usize,
        start: [f64; 2],
        goal: [f64; 2],
    ) -> GuidePath {
        let w = self.width;
        let mut cells = vec![target as u32];
        let mut at = target;
        while at != source {
            let k = (self.cells[at].state & STEP_BITS) as usize;
            at = at.wrapping_add_signed(-self.offsets[k]);
            cells.push(at as u32);
        }
        cells.reverse();
        let centre = |index: u32| -> [f64; 2] {
            let index = index as usize;
            [
                self.origin_m[0] + ((index % w) as f64 + 0.5) * self.resolution_m,
                self.origin_m[1] + ((index / w) as f64 + 0.5) * self.resolution_m,
            ]
        };
        let step = |a: u32, b: u32| -> (i64, i64) {
            let (a, b) = (a as i64, b as i64);
            let w = w as i64;
            (b % w - a % w, b / w - a / w)
        };
        let mut points = vec![start];
        let mut cell_arc = Vec::with_capacity(cells.len());
        let mut s = 0.0;
        for j in 0..cells.len() {
            if j > 0 {
                let (dx, dy) = step(cells[j - 1], cells[j]);
                s += if dx != 0 && dy != 0 {
                    std::f64::consts::SQRT_2 * self.resolution_m
                } else {
                    self.resolution_m
                };
            }
            cell_arc.push(s);
            // A corner: the chain turns here (the start cell is replaced by the start point).
            if j > 0
                && j + 1 < cells.len()
                && step(cells[j - 1], cells[j]) != step(cells[j], cells[j + 1])
            {
                points.push(centre(cells[j]));
            }
        }
        if cells.len() > 1 {
            points.push(centre(target as u32));
        }
        if points.last() != Some(&goal) {
            points.push(goal);
        }
        GuidePath::new(points, cells, cell_arc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_from(rows: &[&str], res: f64) -> Grid {
        let rows: Vec<Vec<bool>> = rows
            .iter()
            .map(|r| r.chars().map(|c| c == '#').collect())
            .collect();
        Grid::from_rows_top_first(&rows, res, [0.0, 0.0]).expect("grid")
    }

    #[test]
    fn goes_around_a_wall() {
        let grid = grid_from(
            &[
                "..........",
                "..........",
                "....#.....",
                "....#.....",
                "....#.....",
                "....#.....",
                "....#.....",
                "..........",
            ],
            1.0,
        );
        let field = DistanceField::new(&grid);
        let mut planner = GlobalPlanner::new(&grid, 0.2, 0.6);
        let path = planner
            .plan(&field, [1.5, 3.5], [8.5, 3.5], 0.25)
            .expect("path");
        assert!(path.length_m() > 7.0, "{}", path.length_m());
        for p in path.points() {
            assert!(field.distance_m(p[0], p[1]) > 0.2 || *p == [1.5, 3.5]);
        }
    }

    #[test]
    fn walled_in_goal_has_no_path() {
        let grid = grid_from(
            &[
                "..........",
                "......###.",
                "......#.#.",
                "......###.",
                "..........",
            ],
            1.0,
        );
        let field = DistanceField::new(&grid);
        let mut planner = GlobalPlanner::new(&grid, 0.2, 0.6);
        assert_eq!(
            planner.plan(&field, [0.5, 0.5], [7.5, 2.5], 0.25),
            Err(NoPath::Unreachable)
        );
    }

    #[test]
    fn cost_factor_never_rises_with_clearance() {
        let grid = Grid::new(4, 4, 0.1, [0.0, 0.0]);
        let planner = GlobalPlanner::new(&grid, 0.2, 0.6);
        let mut last = f64::INFINITY;
        for i in 0..=100 {
            let f = planner.cost_factor(i as f32 * 0.01);
            assert!(f <= last && f >= 1.0);
            last = f;
        }
        assert_eq!(planner.cost_factor(0.6), 1.0);
        assert!(planner.cost_factor(0.0) > planner.cost_factor(0.3));
    }
}
