//! Map generators for users' own benchmarks: random blocks (the paper's kind of map), office
//! floors, mazes and cluttered corridors. Each map is fully determined by its kind and seed,
//! and is kept only if a disc robot of [`PASSAGE_RADIUS_M`] can drive from start to goal.

mod corridor;
mod maze;
mod office;
mod random_blocks;

use std::fmt;
use std::str::FromStr;

use crate::field::DistanceField;
use crate::grid::Grid;
use crate::map::Map;
use crate::random::SplitMix64;
use crate::robot::Pose;

/// Every generated map lets a disc of this radius (the paper's robot, 0.2 m, and a margin)
/// through from start to goal along cell centres.
pub const PASSAGE_RADIUS_M: f64 = 0.25;

/// Seeds tried for one map before the generator gives up (it never needs nearly as many).
const MAX_TRIES: u64 = 1000;

/// What kind of map to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    /// 12 × 12 m at 0.5 m with random blocks of 1 to 2 cells, as the paper's maps.
    Random,
    /// An office floor at 0.05 m: corridors, rooms with doors, furniture.
    Office,
    /// A perfect maze of 1.2 m cells at 0.05 m.
    Maze,
    /// A 4.5 × 9 m cluttered corridor at 0.15 m (random fill smoothed by a cellular automaton).
    Corridor,
}

impl MapKind {
    /// Every kind, in the order of [`MapKind::name`]'s list.
    pub const ALL: [MapKind; 4] = [
        MapKind::Random,
        MapKind::Office,
        MapKind::Maze,
        MapKind::Corridor,
    ];

    /// The kind's name on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            MapKind::Random => "random",
            MapKind::Office => "office",
            MapKind::Maze => "maze",
            MapKind::Corridor => "corridor",
        }
    }
}

impl fmt::Display for MapKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MapKind {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        MapKind::ALL
            .into_iter()
            .find(|kind| kind.name() == text)
            .ok_or_else(|| {
                format!("unknown map kind {text:?}: expected random, office, maze or corridor")
            })
    }
}

/// The map of `kind` for `seed`: the first passable map of the seeds derived from it.
/// Returns `None` only if [`MAX_TRIES`] seeds give none (no kind comes near that).
pub fn generate_map(kind: MapKind, seed: u64) -> Option<Map> {
    (0..MAX_TRIES).find_map(|attempt| {
        // Each attempt draws from its own stream, so that a map does not depend on how many
        // attempts before it failed in some other way.
        let mut rng = SplitMix64::new(seed ^ attempt.wrapping_mul(0xA076_1D64_78BD_642F));
        let draft = match kind {
            MapKind::Random => random_blocks::draft(&mut rng),
            MapKind::Office => office::draft(&mut rng),
            MapKind::Maze => maze::draft(&mut rng),
            MapKind::Corridor => corridor::draft(&mut rng),
        };
        passable(&draft.grid, draft.start, draft.goal).then(|| Map {
            name: format!("{} {seed}", kind.name()),
            grid: draft.grid,
            start: draft.start,
            goal: draft.goal,
            movers: Vec::new(),
        })
    })
}

/// `count` maps of `kind`, map `i` made from seed `seed + i`.
pub fn generate_set(kind: MapKind, count: usize, seed: u64) -> Vec<Map> {
    (0..count as u64)
        .filter_map(|i| generate_map(kind, seed.wrapping_add(i)))
        .collect()
}

/// A generator's map before the passability check.
struct Draft {
    grid: Grid,
    start: Pose,
    goal: [f64; 2],
}

/// Sets the cells whose centres lie in `[x0, x1) × [y0, y1)` (metres from the grid's corner).
fn fill_box(grid: &mut Grid, [x0, y0]: [f64; 2], [x1, y1]: [f64; 2], occupied: bool) {
    let res = grid.resolution_m();
    let cells = |lo: f64, hi: f64, n: usize| {
        let a = (lo / res).round().max(0.0) as usize;
        let b = ((hi / res).round().max(0.0) as usize).min(n);
        a..b.max(a)
    };
    for iy in cells(y0, y1, grid.height()) {
        for ix in cells(x0, x1, grid.width()) {
            grid.set(ix, iy, occupied);
        }
    }
}

/// Whether a disc of [`PASSAGE_RADIUS_M`] can move from the start's cell to the goal's
/// through 4-connected cell centres, each farther than the radius from every obstacle.
fn passable(grid: &Grid, start: Pose, goal: [f64; 2]) -> bool {
    let field = DistanceField::new(grid);
    let clear = |ix: usize, iy: usize| {
        let [x, y] = grid.cell_center_m(ix, iy);
        field.distance_m(x, y) > PASSAGE_RADIUS_M
    };
    let (Some(from), Some(to)) = (
        grid.cell_at(start.x, start.y),
        grid.cell_at(goal[0], goal[1]),
    ) else {
        return false;
    };
    if !clear(from.0, from.1) || !clear(to.0, to.1) {
        return false;
    }
    let (w, h) = (grid.width(), grid.height());
    let mut seen = vec![false; w * h];
    let mut todo = vec![from];
    seen[from.1 * w + from.0] = true;
    while let Some((ix, iy)) = todo.pop() {
        if (ix, iy) == to {
            return true;
        }
        let neighbours = [
            (ix.wrapping_sub(1), iy),
            (ix + 1, iy),
            (ix, iy.wrapping_sub(1)),
            (ix, iy + 1),
        ];
        for (nx, ny) in neighbours {
            if nx < w && ny < h && !seen[ny * w + nx] && clear(nx, ny) {
                seen[ny * w + nx] = true;
                todo.push((nx, ny));
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_is_deterministic_passable_and_varies_with_the_seed() {
        for kind in MapKind::ALL {
            let a = generate_map(kind, 5).expect("a map");
            let b = generate_map(kind, 5).expect("a map");
            let c = generate_map(kind, 6).expect("a map");
            assert_eq!(a.grid, b.grid, "{kind}");
            assert_eq!((a.start, a.goal), (b.start, b.goal), "{kind}");
            assert_ne!(a.grid, c.grid, "{kind}: seeds 5 and 6 gave the same map");
            assert!(passable(&a.grid, a.start, a.goal));
            assert!(a.grid.obstacle_count() > 0, "{kind}");
            crate::map::validate_map(&a, "generated").unwrap();
        }
    }

    #[test]
    fn a_walled_off_goal_is_not_passable() {
        let mut grid = Grid::new(20, 20, 0.5, [0.0, 0.0]);
        fill_box(&mut grid, [5.0, 0.0], [5.5, 10.0], true);
        let start = Pose::new(1.0, 1.0, 0.0);
        assert!(!passable(&grid, start, [9.0, 9.0]));
        fill_box(&mut grid, [5.0, 4.0], [5.5, 6.0], false);
        assert!(passable(&grid, start, [9.0, 9.0]));
    }

    #[test]
    fn kinds_parse_by_name() {
        for kind in MapKind::ALL {
            assert_eq!(kind.name().parse::<MapKind>().unwrap(), kind);
        }
        assert!("forest".parse::<MapKind>().unwrap_err().contains("forest"));
    }
}
