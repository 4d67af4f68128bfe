//! Random blocks on a 12 × 12 m map at 0.5 m, as the paper's maps: blocks of 1 to 2 cells
//! a side, at least two free cells from each other and the border, none within 1 m of the
//! start or the goal.

use super::{fill_box, Draft};
use crate::grid::Grid;
use crate::random::SplitMix64;
use crate::robot::Pose;

const SIDE_CELLS: usize = 24;
const RES_M: f64 = 0.5;
/// Free cells between two blocks and between a block and the border.
const GAP: usize = 2;

pub(super) fn draft(rng: &mut SplitMix64) -> Draft {
    let mut grid = Grid::new(SIDE_CELLS, SIDE_CELLS, RES_M, [0.0, 0.0]);
    let start = Pose::new(
        rng.uniform(0.8, 2.0),
        rng.uniform(0.8, 2.0),
        rng.uniform(0.0, 90.0).to_radians(),
    );
    let goal = [rng.uniform(10.0, 11.2), rng.uniform(10.0, 11.2)];
    let wanted = rng.range(18, 34);
    let mut blocks: Vec<[usize; 4]> = Vec::new();
    for _ in 0..4000 {
        if blocks.len() >= wanted {
            break;
        }
        let (w, h) = (rng.range(1, 2), rng.range(1, 2));
        let ix = rng.range(GAP, SIDE_CELLS - GAP - w);
        let iy = rng.range(GAP, SIDE_CELLS - GAP - h);
        let apart = blocks.iter().all(|&[bx, by, bw, bh]| {
            ix + w + GAP <= bx || bx + bw + GAP <= ix || iy + h + GAP <= by || by + bh + GAP <= iy
        });
        let x0 = ix as f64 * RES_M;
        let y0 = iy as f64 * RES_M;
        let (x1, y1) = (x0 + w as f64 * RES_M, y0 + h as f64 * RES_M);
        let far = |px: f64, py: f64| {
            let dx = (x0 - px).max(px - x1).max(0.0);
            let dy = (y0 - py).max(py - y1).max(0.0);
            dx.hypot(dy) >= 1.0
        };
        if apart && far(start.x, start.y) && far(goal[0], goal[1]) {
            blocks.push([ix, iy, w, h]);
            fill_box(&mut grid, [x0, y0], [x1, y1], true);
        }
    }
    Draft { grid, start, goal }
}
