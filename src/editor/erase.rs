//! The erase tool: the paint stroke with free cells (see [`super::paint`]).

use super::Map;

use super::history::CellChange;
use super::paint::stroke_segment;

/// Frees the brush's cells along `from → to`; see [`stroke_segment`].
pub fn erase_segment(
    map: &mut Map,
    from: [f64; 2],
    to: [f64; 2],
    size_cells: usize,
    stroke: &mut Vec<CellChange>,
) -> Vec<(usize, usize, bool)> {
    stroke_segment(map, from, to, size_cells, false, stroke)
}
