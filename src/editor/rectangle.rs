//! The rectangle tool: drag from one corner to the other, every cell in between is filled
//! (or cleared).

use dwa_planner::CellRect;

use super::Map;

use super::history::{CellChange, Edit};

/// The cells between two world points (both corners included), clamped to the grid.
/// `None` when the grid is empty or a point is not finite.
pub fn rect_between(map: &Map, a: [f64; 2], b: [f64; 2]) -> Option<CellRect> {
    let grid = &map.grid;
    if grid.width() == 0 || grid.height() == 0 {
        return None;
    }
    let res = grid.resolution_m();
    let [ox, oy] = grid.origin_m();
    let to_cell = |v: f64, o: f64, n: usize| -> Option<usize> {
        let f = ((v - o) / res).floor();
        f.is_finite().then(|| f.clamp(0.0, (n - 1) as f64) as usize)
    };
    let (ax, ay) = (
        to_cell(a[0], ox, grid.width())?,
        to_cell(a[1], oy, grid.height())?,
    );
    let (bx, by) = (
        to_cell(b[0], ox, grid.width())?,
        to_cell(b[1], oy, grid.height())?,
    );
    Some(CellRect {
        min_ix: ax.min(bx),
        min_iy: ay.min(by),
        max_ix: ax.max(bx) + 1,
        max_iy: ay.max(by) + 1,
    })
}

/// Fills `rect` with `occupied`, applying it to the map, and returns the edit (only cells
/// that changed). As with the brush, the start's cell is never filled.
pub fn fill_rect(map: &mut Map, rect: CellRect, occupied: bool) -> Edit {
    let start_cell = map.grid.cell_at(map.start.x, map.start.y);
    let mut changes = Vec::new();
    for iy in rect.min_iy..rect.max_iy {
        for ix in rect.min_ix..rect.max_ix {
            if occupied && start_cell == Some((ix, iy)) {
                continue;
            }
            let was = map.grid.is_obstacle(ix, iy);
            if map.grid.set(ix, iy, occupied) {
                changes.push(CellChange {
                    ix,
                    iy,
                    was,
                    now: occupied,
                });
            }
        }
    }
    Edit::Cells(changes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dwa_planner::{Grid, Pose};

    #[test]
    fn corners_in_any_order_give_the_same_clamped_rect() {
        let map = Map {
            name: "t".into(),
            grid: Grid::new(8, 6, 0.5, [0.0, 0.0]),
            start: Pose::new(0.25, 0.25, 0.0),
            goal: [3.0, 2.0],
            movers: Vec::new(),
        };
        let r1 = rect_between(&map, [1.1, 0.6], [-5.0, 2.4]).expect("rect");
        let r2 = rect_between(&map, [-5.0, 2.4], [1.1, 0.6]).expect("rect");
        assert_eq!(r1, r2);
        assert_eq!(
            r1,
            CellRect {
                min_ix: 0,
                min_iy: 1,
                max_ix: 3,
                max_iy: 5
            }
        );
        let mut m = map.clone();
        let full = m.grid.full_rect();
        let Edit::Cells(changes) = fill_rect(&mut m, full, true) else {
            panic!("fill gives a cell edit");
        };
        assert_eq!(changes.len(), 8 * 6 - 1, "all but the start cell");
    }
}
