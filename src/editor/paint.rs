//! The paint tool: a square brush of `size` cells that marks cells as obstacles along the
//! pointer's path. The erase tool is the same stroke with the opposite value.

use super::Map;

use super::history::CellChange;

/// The cells under a square brush of `size_cells` cells centred on world point `at`.
/// Cells outside the grid are left out; an `at` outside the grid gives the cells of the brush
/// that still overlap it.
pub fn brush_cells(map: &Map, at: [f64; 2], size_cells: usize) -> Vec<(usize, usize)> {
    let grid = &map.grid;
    let res = grid.resolution_m();
    let [ox, oy] = grid.origin_m();
    // Signed cell coordinates so that a brush partly outside the grid still paints.
    let cx = ((at[0] - ox) / res).floor();
    let cy = ((at[1] - oy) / res).floor();
    if !cx.is_finite() || !cy.is_finite() {
        return Vec::new();
    }
    let size = size_cells.max(1) as i64;
    let lo = -(size - 1) / 2;
    let (cx, cy) = (cx as i64, cy as i64);
    let mut cells = Vec::with_capacity((size * size) as usize);
    for dy in lo..lo + size {
        for dx in lo..lo + size {
            let (ix, iy) = (cx + dx, cy + dy);
            if ix >= 0 && iy >= 0 && (ix as usize) < grid.width() && (iy as usize) < grid.height() {
                cells.push((ix as usize, iy as usize));
            }
        }
    }
    cells
}

/// Paints (or, with `occupied == false`, erases) the brush along the segment `from → to`,
/// in steps of half a cell so fast drags leave no gaps. Cells that change are applied to the
/// map and appended to `stroke` (each cell at most once per stroke). The cell holding the
/// start is never painted over: a start inside an obstacle would make the map invalid.
/// Returns the cells changed by this call, with their new value.
pub fn stroke_segment(
    map: &mut Map,
    from: [f64; 2],
    to: [f64; 2],
    size_cells: usize,
    occupied: bool,
    stroke: &mut Vec<CellChange>,
) -> Vec<(usize, usize, bool)> {
    let res = map.grid.resolution_m();
    let length_m = (to[0] - from[0]).hypot(to[1] - from[1]);
    let steps = if length_m.is_finite() {
        ((length_m / (0.5 * res)).ceil() as usize).clamp(1, 100_000)
    } else {
        1
    };
    let start_cell = map.grid.cell_at(map.start.x, map.start.y);
    let mut changed = Vec::new();
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let at = [
            from[0] + (to[0] - from[0]) * t,
            from[1] + (to[1] - from[1]) * t,
        ];
        for (ix, iy) in brush_cells(map, at, size_cells) {
            if occupied && start_cell == Some((ix, iy)) {
                continue;
            }
            let was = map.grid.is_obstacle(ix, iy);
            if map.grid.set(ix, iy, occupied) {
                stroke.push(CellChange {
                    ix,
                    iy,
                    was,
                    now: occupied,
                });
                changed.push((ix, iy, occupied));
            }
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use dwa_planner::{Grid, Pose};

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
    fn brush_of_three_covers_a_centred_square_clipped_at_the_border() {
        let m = map();
        assert_eq!(brush_cells(&m, [2.6, 2.6], 3).len(), 9);
        let corner = brush_cells(&m, [0.1, 0.1], 3);
        assert_eq!(corner.len(), 4, "only the quarter inside the grid");
        assert!(corner.contains(&(0, 0)) && corner.contains(&(1, 1)));
    }

    #[test]
    fn a_fast_drag_leaves_no_gap_and_skips_the_start_cell() {
        let mut m = map();
        let mut stroke = Vec::new();
        stroke_segment(&mut m, [0.1, 0.1], [4.9, 0.1], 1, true, &mut stroke);
        for ix in 1..10 {
            assert!(m.grid.is_obstacle(ix, 0), "cell {ix} painted");
        }
        assert!(!m.grid.is_obstacle(0, 0), "start cell kept free");
        assert_eq!(stroke.len(), 9);
        // Painting the same cells again changes nothing and records nothing.
        let again = stroke_segment(&mut m, [0.1, 0.1], [4.9, 0.1], 1, true, &mut stroke);
        assert!(again.is_empty());
    }
}
