//! An office floor at 0.05 m: an outer wall, a corridor across the floor and a hall off it,
//! rooms on both sides of the corridor with one 0.9 m door each, and desks and cabinets at
//! the rooms' far sides. The start is in a room of the lower left, the goal in a room of the
//! upper right.

use super::{fill_box, Draft};
use crate::grid::Grid;
use crate::random::SplitMix64;
use crate::robot::Pose;

const RES_M: f64 = 0.05;
const WALL_M: f64 = 0.15;
const CORRIDOR_M: f64 = 2.0;
const DOOR_M: f64 = 0.9;
/// How far into its room the start or goal lies from the corridor wall.
const ENDPOINT_DEPTH_M: f64 = 1.5;

pub(super) fn draft(rng: &mut SplitMix64) -> Draft {
    let side_m = rng.range(16, 26) as f64;
    let n = (side_m / RES_M).round() as usize;
    let mut grid = Grid::new(n, n, RES_M, [0.0, 0.0]);
    // Outer walls.
    fill_box(&mut grid, [0.0, 0.0], [side_m, WALL_M], true);
    fill_box(&mut grid, [0.0, side_m - WALL_M], [side_m, side_m], true);
    fill_box(&mut grid, [0.0, 0.0], [WALL_M, side_m], true);
    fill_box(&mut grid, [side_m - WALL_M, 0.0], [side_m, side_m], true);
    // The corridor across the floor (y0..y1) and the hall off it (x0..x1), to the top wall.
    let y0 = (side_m / 2.0 - CORRIDOR_M / 2.0 + rng.uniform(-2.0, 2.0)).round();
    let y1 = y0 + CORRIDOR_M;
    let x0 = (side_m / 2.0 - CORRIDOR_M / 2.0 + rng.uniform(-2.0, 2.0)).round();
    let x1 = x0 + CORRIDOR_M;
    fill_box(&mut grid, [0.0, y0 - WALL_M], [side_m, y0], true);
    fill_box(&mut grid, [0.0, y1], [x0, y1 + WALL_M], true);
    fill_box(&mut grid, [x1, y1], [side_m, y1 + WALL_M], true);
    fill_box(&mut grid, [x0 - WALL_M, y1], [x0, side_m], true);
    fill_box(&mut grid, [x1, y1], [x1 + WALL_M, side_m], true);
    // Rooms: below the corridor across the whole floor, above it on both sides of the hall.
    let below = rooms(
        &mut grid,
        rng,
        [WALL_M, side_m - WALL_M],
        [WALL_M, y0 - WALL_M],
        true,
    );
    rooms(
        &mut grid,
        rng,
        [WALL_M, x0 - WALL_M],
        [y1 + WALL_M, side_m - WALL_M],
        false,
    );
    let above_right = rooms(
        &mut grid,
        rng,
        [x1 + WALL_M, side_m - WALL_M],
        [y1 + WALL_M, side_m - WALL_M],
        false,
    );
    // Start in one of the left half of the rooms below, goal in one of the rooms above right.
    let start_room = below[rng.below(below.len().div_ceil(2))];
    let goal_room = above_right[above_right.len() / 2 + rng.below(above_right.len().div_ceil(2))];
    let start = Pose::new(
        start_room,
        y0 - WALL_M - ENDPOINT_DEPTH_M,
        rng.uniform(0.0, 360.0).to_radians(),
    );
    let goal = [goal_room, y1 + WALL_M + ENDPOINT_DEPTH_M];
    Draft { grid, start, goal }
}

/// Splits `[x_lo, x_hi] × [y_lo, y_hi]` into rooms 4 to 7 m wide, each with a door onto the
/// corridor (at `y_hi` when `door_on_top`, else at `y_lo`) and furniture at its far side.
/// Returns the x of each room's middle.
fn rooms(
    grid: &mut Grid,
    rng: &mut SplitMix64,
    [x_lo, x_hi]: [f64; 2],
    [y_lo, y_hi]: [f64; 2],
    door_on_top: bool,
) -> Vec<f64> {
    let mut middles = Vec::new();
    let mut x = x_lo;
    while x < x_hi - 1.0 {
        let mut end = (x + rng.range(4, 7) as f64).min(x_hi);
        if x_hi - end < 3.0 {
            end = x_hi;
        }
        if end < x_hi {
            fill_box(grid, [end, y_lo], [end + WALL_M, y_hi], true);
        }
        let width = end - x;
        let door_x = x + 0.3 + rng.uniform(0.0, (width - DOOR_M - 0.6).max(0.0));
        let door_y = if door_on_top { y_hi } else { y_lo - WALL_M };
        fill_box(
            grid,
            [door_x, door_y],
            [door_x + DOOR_M, door_y + WALL_M],
            false,
        );
        for _ in 0..rng.range(1, 3) {
            let (fw, fh) = (rng.uniform(0.6, 1.4), rng.uniform(0.5, 1.0));
            let fx = x + 0.3 + rng.uniform(0.0, (width - fw - 0.6).max(0.0));
            // Against the far wall, or a little in front of it, never near the door's side.
            let gap = if rng.below(2) == 0 {
                0.0
            } else {
                rng.uniform(0.8, 1.5)
            };
            let fy = if door_on_top {
                y_lo + gap
            } else {
                y_hi - gap - fh
            };
            fill_box(grid, [fx, fy], [fx + fw, fy + fh], true);
        }
        middles.push((x + end) / 2.0);
        x = end + WALL_M;
    }
    middles
}
