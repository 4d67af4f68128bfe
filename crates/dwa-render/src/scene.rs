//! A plain-data description of one canvas frame: what to draw, in world metres.
//!
//! A `Scene` holds no GPU objects, so tests, the app and the `render` command can build one by
//! hand. Large parts (the grid and the distance overlay) sit behind `Arc`s so that a scene can
//! be rebuilt every frame without copying cells; their `revision` tells the renderer whether it
//! must upload anything at all.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use glam::Vec2;

use crate::palette::{self, Rgba8};

/// Cell values of a [`GridImage`].
pub mod cell {
    /// A free cell.
    pub const FREE: u8 = 0;
    /// An obstacle cell that exists in the world but that the planner has not seen yet.
    pub const UNSEEN_OBSTACLE: u8 = 128;
    /// An obstacle cell (known to the planner).
    pub const OBSTACLE: u8 = 255;
}

static NEXT_REVISION: AtomicU64 = AtomicU64::new(1);

/// A revision number no other grid or overlay in this process has used.
pub fn next_revision() -> u64 {
    NEXT_REVISION.fetch_add(1, Ordering::Relaxed)
}

/// The occupancy grid as the renderer sees it: one byte per cell (see [`cell`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GridImage {
    /// Cells along x.
    pub width: u32,
    /// Cells along y.
    pub height: u32,
    /// Edge length of a cell, metres.
    pub resolution_m: f32,
    /// World position of the lower-left corner of cell (0, 0), metres.
    pub origin_m: Vec2,
    /// `cells[iy * width + ix]`, row `iy = 0` at the bottom (lowest y), like the planner's grid.
    pub cells: Vec<u8>,
    /// Changes whenever `cells` change. The renderer skips the upload when the revision is the
    /// one it uploaded last; when it differs, it uploads only the rectangle of cells that
    /// actually differ. [`GridImage::set`] and [`GridImage::touch`] take fresh revisions.
    pub revision: u64,
}

impl GridImage {
    /// A grid of free cells.
    pub fn new(width: u32, height: u32, resolution_m: f32, origin_m: impl Into<Vec2>) -> Self {
        Self {
            width,
            height,
            resolution_m,
            origin_m: origin_m.into(),
            cells: vec![cell::FREE; width as usize * height as usize],
            revision: next_revision(),
        }
    }

    /// The value of cell `(ix, iy)`, or `None` outside the grid.
    pub fn get(&self, ix: u32, iy: u32) -> Option<u8> {
        if ix < self.width && iy < self.height {
            self.cells.get((iy * self.width + ix) as usize).copied()
        } else {
            None
        }
    }

    /// Sets cell `(ix, iy)` (ignored outside the grid) and takes a new revision if it changed.
    pub fn set(&mut self, ix: u32, iy: u32, value: u8) {
        if ix >= self.width || iy >= self.height {
            return;
        }
        let index = (iy * self.width + ix) as usize;
        if let Some(c) = self.cells.get_mut(index) {
            if *c != value {
                *c = value;
                self.touch();
            }
        }
    }

    /// Takes a new revision: call after editing `cells` directly.
    pub fn touch(&mut self) {
        self.revision = next_revision();
    }

    /// The world position of the grid's lower-left corner, metres.
    pub fn min_m(&self) -> Vec2 {
        self.origin_m
    }

    /// The world position of the grid's upper-right corner, metres.
    pub fn max_m(&self) -> Vec2 {
        self.origin_m + Vec2::new(self.width as f32, self.height as f32) * self.resolution_m
    }

    /// The world position of the centre of cell `(ix, iy)`, metres.
    pub fn cell_center_m(&self, ix: u32, iy: u32) -> Vec2 {
        self.origin_m + (Vec2::new(ix as f32, iy as f32) + 0.5) * self.resolution_m
    }

    /// Whether the fields agree with each other (cell count, positive finite resolution).
    pub fn is_consistent(&self) -> bool {
        self.width > 0
            && self.height > 0
            && self.cells.len() == self.width as usize * self.height as usize
            && self.resolution_m.is_finite()
            && self.resolution_m > 0.0
    }
}

/// Per-cell distance values (for example the distance field of the known grid), drawn as a
/// translucent overlay with contour lines.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceImage {
    /// Cells along x.
    pub width: u32,
    /// Cells along y.
    pub height: u32,
    /// Edge length of a cell, metres.
    pub resolution_m: f32,
    /// World position of the lower-left corner of cell (0, 0), metres.
    pub origin_m: Vec2,
    /// `values_m[iy * width + ix]`: the value at the centre of each cell, metres, row 0 at the
    /// bottom.
    pub values_m: Vec<f32>,
    /// Values at or above this are drawn fully transparent, metres.
    pub max_m: f32,
    /// Contour lines every this many metres (0 or less: none).
    pub contour_step_m: f32,
    /// Changes whenever the values change (see [`GridImage::revision`]); the overlay is
    /// uploaded whole when it changes.
    pub revision: u64,
}

impl DistanceImage {
    /// Whether the fields agree with each other.
    pub fn is_consistent(&self) -> bool {
        self.width > 0
            && self.height > 0
            && self.values_m.len() == self.width as usize * self.height as usize
            && self.resolution_m.is_finite()
            && self.resolution_m > 0.0
    }
}

/// What became of a candidate in the planning cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum CandidateKind {
    /// Rejected by the admissibility test (too fast for its clearance), grey.
    NonAdmissible,
    /// Admissible, coloured by its score.
    Admissible,
    /// Its predicted path collides, red and dashed.
    Colliding,
    /// The command the planner chose, highlighted and thick.
    Chosen,
}

/// One candidate trajectory: the predicted positions of a (v, ω) command.
#[derive(Clone, Debug, PartialEq)]
pub struct CandidatePath {
    /// Polyline in world metres, usually starting at the robot's current position.
    pub points_m: Vec<Vec2>,
    /// How it fared.
    pub kind: CandidateKind,
    /// The value it is coloured by, in [0, 1] among the cycle's admissible candidates: its
    /// score, or whatever the caller colours by (only used for [`CandidateKind::Admissible`],
    /// and for their draw order).
    pub score: f32,
}

/// An executed path.
#[derive(Clone, Debug, PartialEq)]
pub struct Trail {
    /// Executed positions in world metres, oldest first.
    pub points_m: Vec<Vec2>,
    /// Line colour.
    pub color: Rgba8,
}

/// A robot disc with its heading and, optionally, its sensor range.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotMarker {
    /// Centre, world metres.
    pub position_m: Vec2,
    /// Heading, radians counter-clockwise from +x.
    pub heading_rad: f32,
    /// Footprint radius, metres.
    pub radius_m: f32,
    /// Fill colour.
    pub color: Rgba8,
    /// Draw a sensor-range circle of this radius, metres.
    pub sensor_range_m: Option<f32>,
}

/// A closed outline (a robot footprint that is not a disc), drawn over the markers.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// Vertices in world metres; the last joins the first.
    pub points_m: Vec<Vec2>,
    /// Line colour.
    pub color: Rgba8,
    /// Line width, points.
    pub width_pt: f32,
}

/// The start pose marker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartMarker {
    /// World metres.
    pub position_m: Vec2,
    /// Radians counter-clockwise from +x.
    pub heading_rad: f32,
}

/// The goal marker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalMarker {
    /// World metres.
    pub position_m: Vec2,
    /// The goal counts as reached within this distance, metres (drawn as a translucent disc).
    pub tolerance_m: f32,
}

/// Line widths, in screen points (multiplied by the pixels-per-point of the target).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineStyle {
    /// Admissible candidates.
    pub candidate_width_pt: f32,
    /// Non-admissible and colliding candidates.
    pub rejected_width_pt: f32,
    /// The chosen candidate (its white outline adds 3 points).
    pub chosen_width_pt: f32,
    /// Executed trails.
    pub trail_width_pt: f32,
}

impl Default for LineStyle {
    fn default() -> Self {
        Self {
            candidate_width_pt: 1.25,
            rejected_width_pt: 1.0,
            chosen_width_pt: 3.5,
            trail_width_pt: 2.5,
        }
    }
}

/// Everything one canvas frame shows. Layers are drawn in field order, bottom to top: grid,
/// grid lines, distance overlay, candidates, trails, markers, outlines.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The occupancy grid; `None` draws only the background.
    pub grid: Option<Arc<GridImage>>,
    /// Draw the cell grid lines (they fade out when cells get smaller than a few pixels).
    pub grid_lines: bool,
    /// The distance-field overlay, if shown.
    pub distance: Option<Arc<DistanceImage>>,
    /// Candidate trajectories of the current cycle.
    pub candidates: Vec<CandidatePath>,
    /// Identifies the contents of `candidates` (a [`next_revision`] number; keep it while the
    /// paths are the same, take a new one when they change). The renderer rebuilds and
    /// uploads the candidate segments only when this or the line style differs from its last
    /// `prepare`: a dense cycle is 110 000 segments (3.5 MB). 0, the default, means "not
    /// tracked": the segments are uploaded on every `prepare`.
    pub candidates_revision: u64,
    /// Executed paths (one per robot in compare mode).
    pub trails: Vec<Trail>,
    /// Robot discs.
    pub robots: Vec<RobotMarker>,
    /// Closed outlines (non-disc footprints), drawn last.
    pub outlines: Vec<Outline>,
    /// The start marker.
    pub start: Option<StartMarker>,
    /// The goal marker.
    pub goal: Option<GoalMarker>,
    /// Line widths.
    pub style: LineStyle,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            grid: None,
            grid_lines: true,
            distance: None,
            candidates: Vec::new(),
            candidates_revision: 0,
            trails: Vec::new(),
            robots: Vec::new(),
            outlines: Vec::new(),
            start: None,
            goal: None,
            style: LineStyle::default(),
        }
    }
}

impl Scene {
    /// An empty scene showing `grid`.
    pub fn with_grid(grid: GridImage) -> Self {
        Self {
            grid: Some(Arc::new(grid)),
            ..Self::default()
        }
    }

    /// The world rectangle worth showing (`min_m`, `max_m`): the grid, or, without a grid, the
    /// markers and paths; `None` when the scene is empty.
    pub fn world_bounds(&self) -> Option<(Vec2, Vec2)> {
        if let Some(grid) = &self.grid {
            return Some((grid.min_m(), grid.max_m()));
        }
        let mut bounds: Option<(Vec2, Vec2)> = None;
        let mut add = |p: Vec2, r: f32| {
            let (lo, hi) = bounds.get_or_insert((p - r, p + r));
            *lo = lo.min(p - r);
            *hi = hi.max(p + r);
        };
        for c in &self.candidates {
            c.points_m.iter().for_each(|&p| add(p, 0.0));
        }
        for t in &self.trails {
            t.points_m.iter().for_each(|&p| add(p, 0.0));
        }
        for r in &self.robots {
            add(r.position_m, r.radius_m);
        }
        for o in &self.outlines {
            o.points_m.iter().for_each(|&p| add(p, 0.0));
        }
        if let Some(s) = self.start {
            add(s.position_m, 0.0);
        }
        if let Some(g) = self.goal {
            add(g.position_m, g.tolerance_m);
        }
        bounds
    }
}

/// The default colour of robot `index` (0 or 1; later ones reuse these).
pub fn robot_color(index: usize) -> Rgba8 {
    if index.is_multiple_of(2) {
        palette::ROBOT_A
    } else {
        palette::ROBOT_B
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_takes_a_new_revision_only_on_change() {
        let mut g = GridImage::new(4, 3, 0.5, [0.0, 0.0]);
        let r0 = g.revision;
        g.set(1, 2, cell::OBSTACLE);
        assert_ne!(g.revision, r0);
        assert_eq!(g.get(1, 2), Some(cell::OBSTACLE));
        assert_eq!(g.cells[2 * 4 + 1], cell::OBSTACLE);
        let r1 = g.revision;
        g.set(1, 2, cell::OBSTACLE);
        g.set(9, 9, cell::OBSTACLE);
        assert_eq!(g.revision, r1);
    }

    #[test]
    fn revisions_are_unique_across_grids() {
        let a = GridImage::new(2, 2, 1.0, [0.0, 0.0]);
        let b = GridImage::new(2, 2, 1.0, [0.0, 0.0]);
        assert_ne!(a.revision, b.revision);
    }

    #[test]
    fn bounds_of_grid_and_of_markers() {
        let s = Scene::with_grid(GridImage::new(24, 12, 0.5, [1.0, -1.0]));
        assert_eq!(
            s.world_bounds(),
            Some((Vec2::new(1.0, -1.0), Vec2::new(13.0, 5.0)))
        );
        let mut s = Scene::default();
        assert_eq!(s.world_bounds(), None);
        s.goal = Some(GoalMarker {
            position_m: Vec2::new(4.0, 5.0),
            tolerance_m: 0.5,
        });
        s.start = Some(StartMarker {
            position_m: Vec2::new(1.0, 1.0),
            heading_rad: 0.0,
        });
        assert_eq!(
            s.world_bounds(),
            Some((Vec2::new(1.0, 1.0), Vec2::new(4.5, 5.5)))
        );
    }
}
