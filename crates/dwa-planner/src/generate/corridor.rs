//! A cluttered corridor: a strip filled at random and smoothed by a cellular automaton (a
//! cell becomes an obstacle with 5 or more obstacle cells among its 9, free with 3 or fewer,
//! cells off the strip counting as obstacles), with free pockets at both ends for the start
//! and the goal.

use super::Draft;
use crate::grid::Grid;
use crate::random::SplitMix64;
use crate::robot::Pose;

const WIDTH: usize = 30;
const LENGTH: usize = 60;
const RES_M: f64 = 0.15;
const POCKET_M: f64 = 1.5;

pub(super) fn draft(rng: &mut SplitMix64) -> Draft {
    let fill = rng.uniform(0.22, 0.33);
    let rounds = rng.range(2, 3);
    let mut cells: Vec<bool> = (0..WIDTH * LENGTH).map(|_| rng.unit() < fill).collect();
    for _ in 0..rounds {
        let mut next = cells.clone();
        for iy in 0..LENGTH {
            for ix in 0..WIDTH {
                let mut count = 0;
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let (x, y) = (ix as i64 + dx, iy as i64 + dy);
                        let inside =
                            (0..WIDTH as i64).contains(&x) && (0..LENGTH as i64).contains(&y);
                        if !inside || cells[y as usize * WIDTH + x as usize] {
                            count += 1;
                        }
                    }
                }
                if count >= 5 {
                    next[iy * WIDTH + ix] = true;
                } else if count <= 3 {
                    next[iy * WIDTH + ix] = false;
                }
            }
        }
        cells = next;
    }
    let pocket = (POCKET_M / RES_M).round() as usize;
    let mut grid = Grid::new(WIDTH, LENGTH, RES_M, [0.0, 0.0]);
    for iy in pocket..LENGTH - pocket {
        for ix in 0..WIDTH {
            grid.set(ix, iy, cells[iy * WIDTH + ix]);
        }
    }
    let mid = WIDTH as f64 * RES_M / 2.0;
    Draft {
        grid,
        start: Pose::new(mid, POCKET_M / 2.0, std::f64::consts::FRAC_PI_2),
        goal: [mid, LENGTH as f64 * RES_M - POCKET_M / 2.0],
    }
}
