//! A perfect maze of square cells (one path between any two cells), carved by depth-first
//! search; start and goal in opposite corner cells.

use super::{fill_box, Draft};
use crate::grid::Grid;
use crate::random::SplitMix64;
use crate::robot::Pose;

const CELL_M: f64 = 1.2;
const WALL_M: f64 = 0.1;
const RES_M: f64 = 0.05;

pub(super) fn draft(rng: &mut SplitMix64) -> Draft {
    let cells = rng.range(6, 12);
    let side_m = cells as f64 * CELL_M;
    let n = (side_m / RES_M).round() as usize;
    let mut grid = Grid::new(n, n, RES_M, [0.0, 0.0]);
    for i in 0..=cells {
        let at = i as f64 * CELL_M;
        fill_box(
            &mut grid,
            [0.0, at - WALL_M / 2.0],
            [side_m, at + WALL_M / 2.0],
            true,
        );
        fill_box(
            &mut grid,
            [at - WALL_M / 2.0, 0.0],
            [at + WALL_M / 2.0, side_m],
            true,
        );
    }
    let mut seen = vec![false; cells * cells];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    while let Some(&(cx, cy)) = stack.last() {
        let options: Vec<(usize, usize)> = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
            .iter()
            .filter_map(|&(dx, dy)| {
                let (nx, ny) = (cx as i64 + dx, cy as i64 + dy);
                let inside = (0..cells as i64).contains(&nx) && (0..cells as i64).contains(&ny);
                (inside && !seen[ny as usize * cells + nx as usize])
                    .then_some((nx as usize, ny as usize))
            })
            .collect();
        if options.is_empty() {
            stack.pop();
            continue;
        }
        let (nx, ny) = options[rng.below(options.len())];
        // The wall between the two cells goes, its ends (the corner posts) stay.
        if nx != cx {
            let x = cx.max(nx) as f64 * CELL_M;
            let y = cy as f64 * CELL_M;
            fill_box(
                &mut grid,
                [x - WALL_M, y + WALL_M],
                [x + WALL_M, y + CELL_M - WALL_M],
                false,
            );
        } else {
            let y = cy.max(ny) as f64 * CELL_M;
            let x = cx as f64 * CELL_M;
            fill_box(
                &mut grid,
                [x + WALL_M, y - WALL_M],
                [x + CELL_M - WALL_M, y + WALL_M],
                false,
            );
        }
        seen[ny * cells + nx] = true;
        stack.push((nx, ny));
    }
    let half = CELL_M / 2.0;
    Draft {
        grid,
        start: Pose::new(half, half, 0.0),
        goal: [side_m - half, side_m - half],
    }
}
