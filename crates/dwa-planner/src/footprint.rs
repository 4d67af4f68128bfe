//! The exact clearance of a robot footprint: the distance between a placed convex polygon
//! ([`FootprintShape`]) and the nearest obstacle square or the map border (0 when they touch
//! or overlap), in `f64`. The disc footprint never comes here: its clearance is the distance
//! field's value less the radius.
//!
//! A query asks for `min(clearance, limit)`, exactly:
//!
//! - **Border.** The map is a rectangle, so the polygon point nearest its outside is a
//!   vertex.
//! - **What a neighbour learnt.** A query records the squares that came within its threshold
//!   `T` (every other square is at least `T` away). A neighbouring pose whose points are at
//!   most `s` away inherits that list with threshold `T − s`: when a listed square (or the
//!   border, or the limit) comes within it, that is the answer, with no scan.
//! - **Scan.** Otherwise only squares within `T` (the limit, lowered by the border) of the
//!   polygon's bounding box can be nearer; on coarse grids that box holds a few cells. When
//!   it holds many (fine grids, large limits), the [`DistanceField`] lowers `T` first: at the
//!   centre (`D − R ≥ T`, R the circumradius, proves the answer) and at each vertex (a
//!   point of the polygon, so an upper bound).
//! - **Narrow phase.** Convex polygon against axis-aligned square
//!   ([`crate::geometry::polygon_square_distance`]): 0 when they intersect (separating
//!   axes), else the smallest vertex-to-square distance and, for the square's corners that
//!   can be nearest, corner-to-edge distance.
//!
//! The planner's polygon rollouts bracket every pose's clearance from its neighbours and
//! query only the poses that can still be a candidate's minimum; [`Near`] carries what one
//! query learnt to the next.
//!
//! # Why not parry2d in the narrow phase
//! The planner makes hundreds of pose queries a cycle, each of one or more polygon–square
//! pairs, so the pair test is on the cycle's critical path. A general convex–convex distance
//! (parry2d's `query::distance`) does several times the work of the specialised test here,
//! which prunes the square's corners and the polygon's edges that cannot be nearest and uses
//! plain min/max on numbers known to be finite. The two agree to rounding; parry2d-f64 is a
//! dev-dependency and the tests' independent reference.

use crate::field::DistanceField;
use crate::geometry::{fmax, fmin};
use crate::grid::Grid;
use crate::robot::Pose;

pub use crate::robot::{Footprint, FootprintShape};

impl FootprintShape {
    /// The exact clearance at `pose`: distance from the placed polygon to the nearest obstacle
    /// square of `grid` or its border, 0 when they touch or overlap (and for a non-finite
    /// pose). `field` must be the distance field of `grid`.
    pub fn clearance_m(&self, grid: &Grid, field: &DistanceField, pose: Pose) -> f64 {
        self.clearance_capped_m(grid, field, pose, f64::INFINITY, &mut Vec::new())
    }

    /// `min(clearance_m(pose), cap_m)`, exactly, for `cap_m ≥ 0`; the smaller the cap, the
    /// less it scans. `scratch` holds the placed polygon (reused, no allocation once grown).
    pub fn clearance_capped_m(
        &self,
        grid: &Grid,
        field: &DistanceField,
        pose: Pose,
        cap_m: f64,
        scratch: &mut Vec<[f64; 2]>,
    ) -> f64 {
        if !(pose.x.is_finite() && pose.y.is_finite() && pose.heading_rad.is_finite()) {
            return 0.0f64.min(cap_m);
        }
        let (s, c) = pose.heading_rad.sin_cos();
        self.clearance_below_m(grid, field, [pose.x, pose.y], [s, c], cap_m, scratch)
    }

    /// `min(clearance, limit_m)` of the polygon placed at `centre` with heading sine and
    /// cosine `rot` (finite), exactly.
    pub(crate) fn clearance_below_m(
        &self,
        grid: &Grid,
        field: &DistanceField,
        centre: [f64; 2],
        rot: [f64; 2],
        limit_m: f64,
        scratch: &mut Vec<[f64; 2]>,
    ) -> f64 {
        let mut found = Near::NONE;
        self.clearance_near_m(
            &GridView::new(grid),
            field,
            centre,
            rot,
            limit_m,
            (&Near::NONE, f64::NEG_INFINITY),
            0.0,
            &mut found,
            scratch,
            &mut RowMasks::default(),
        )
        .0
    }

    /// [`clearance_below_m`](Self::clearance_below_m), with what a nearby pose learnt.
    ///
    /// `known` lists squares such that every other obstacle square is at least its threshold
    /// `T_k − known_spread_m` from this polygon (a neighbour's list and threshold `T_k`, the
    /// threshold lowered by how far the points can have moved). When one of them, the border or the limit comes within that
    /// threshold, it is the answer and nothing is scanned.
    ///
    /// Otherwise the nearest obstacle square, if nearer than `T` (the limit, lowered by the
    /// border distance), reaches within `T` of the polygon's bounding box, so only those
    /// cells are scanned. When that box holds many cells (fine grids, large limits), the
    /// distance field first lowers `T` cheaply: at the centre (`D − R ≥ T` proves the answer
    /// without any scan) and at each vertex (a point of the polygon: an upper bound).
    ///
    /// `found` receives this pose's list: the squares that came within `T` (all of them,
    /// when they fit); the threshold `T` is returned beside the clearance (`−∞`: nothing
    /// known, the rest of `found` is then not to be read). Thresholds live apart from the
    /// lists so that forgetting a list is one store into a dense array.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn clearance_near_m(
        &self,
        grid: &GridView<'_>,
        field: &DistanceField,
        centre: [f64; 2],
        rot: [f64; 2],
        limit_m: f64,
        (known, known_t_m): (&Near, f64),
        known_spread_m: f64,
        found: &mut Near,
        scratch: &mut Vec<[f64; 2]>,
        masks: &mut RowMasks,
    ) -> (f64, f64) {
        // Nothing known (threshold −∞), unless set below.
        const NOTHING: f64 = f64::NEG_INFINITY;
        found.n = 0;
        if limit_m <= 0.0 {
            return (limit_m, NOTHING);
        }
        let res = grid.res;
        let packed = self.place_packed(centre, rot, res, scratch);
        let bbox = packed.bbox();
        let [lo_x, lo_y, hi_x, hi_y] = bbox;
        // The map border: the polygon point nearest the outside is a vertex (0 when one is
        // outside, which is then the clearance).
        // The smallest border distance of a vertex, from the bounding box (the same numbers
        // as [`crate::geometry::border_distance`]).
        let ([x0, y0], [x1, y1]) = (grid.origin, grid.max_corner);
        let border = fmin(fmin(lo_x - x0, x1 - hi_x), fmin(lo_y - y0, y1 - hi_y));
        let mut best = fmin(limit_m, fmax(border, 0.0));
        if best <= 0.0 {
            return (0.0, NOTHING);
        }
        let (w, h) = (grid.width, grid.height);
        // `known` as seen from this pose: its threshold lowered by how far the points moved.
        let known_t = known_t_m - known_spread_m;
        if known_t > 0.0 {
            let c = best;
            // The squares' squared distances; one root of the smallest at the end (the root
            // is monotonic and correctly rounded: the same minimum).
            let mut c2 = f64::INFINITY;
            let (mut gaps, mut axes) = (known.gap, known.axis);
            for (i, &[ix, iy]) in known.cells[..known.n as usize].iter().enumerate() {
                let [sx, sy] = grid.cell_min_corner_m(usize::from(ix), usize::from(iy));
                let (sep, axis) = packed.separation(&bbox, sx, sy, res);
                gaps[i] = sep;
                axes[i] = axis;
                if sep >= c || sep * sep >= c2 {
                    continue;
                }
                if sep <= 0.0 {
                    return (0.0, NOTHING);
                }
                c2 = fmin(c2, packed.disjoint_square_distance2(&bbox, sx, sy, res));
            }
            let c = min_root(c, c2);
            if c <= known_t {
                *found = Near {
                    border_m: border,
                    centre,
                    turn_rad: 0.0,
                    n: known.n,
                    cells: known.cells,
                    gap: gaps,
                    axis: axes,
                };
                return (c, known_t);
            }
        }
        let [ox, oy] = grid.origin;
        // Cells [a, b) that overlap [lo, hi]; a conversion truncates toward 0 and saturates,
        // which is the floor for the non-negative values that matter (no libm call).
        // A product, not a quotient (a division's latency is on the query's path); its
        // rounding (a few units in the last place) is covered by widening the range by a
        // relative 1e-12, so the cells are those of the quotient or more.
        let inv_res = grid.inv_res;
        let span = |lo: f64, hi: f64, origin: f64, n: usize| -> (usize, usize) {
            let a = (lo - origin) * inv_res * (1.0 - 1e-12);
            let b = (hi - origin) * inv_res * (1.0 + 1e-12);
            let a = if a > 0.0 { (a as usize).min(n) } else { 0 };
            let b = if b >= 0.0 {
                ((b as usize).saturating_add(1)).min(n)
            } else {
                0
            };
            (a, b)
        };
        let mut xs = span(lo_x - best, hi_x + best, ox, w);
        let mut ys = span(lo_y - best, hi_y + best, oy, h);
        let r = self.circumradius_m;
        if (xs.1 - xs.0) * (ys.1 - ys.0) > SCAN_CELLS {
            // Every point of the polygon is within R of the centre: clearance ≥ D − R.
            let d = field.distance_capped_m(centre[0], centre[1], best + r);
            if d - r >= best {
                return (best, NOTHING);
            }
            for v in packed.vertices {
                best = best.min(field.distance_capped_m(v[0], v[1], best));
            }
            if best <= 0.0 {
                // A vertex in an obstacle.
                return (0.0, NOTHING);
            }
            xs = span(lo_x - best, hi_x + best, ox, w);
            ys = span(lo_y - best, hi_y + best, oy, h);
        }
        // Every square not measured below is at least `t` away.
        let t = best;
        let reach = t + r;
        let mut list_t = t;
        let mut list = Near {
            border_m: border,
            centre,
            ..Near::NONE
        };
        // The measured squares' smallest squared distance (its root taken once, at the end).
        let mut best2 = f64::INFINITY;
        // One occupied cell of the scan: measured (or listed) when it can be within `t`;
        // true when it overlaps the polygon (the clearance is then 0).
        let mut visit = |ix: usize, iy: usize| -> bool {
            let [sx, sy] = grid.cell_min_corner_m(ix, iy);
            // The gap between the square and the bounding box bounds the polygon's.
            let gx = fmax(sx - hi_x, lo_x - (sx + res));
            let gy = fmax(sy - hi_y, lo_y - (sy + res));
            let (gx0, gy0) = (fmax(gx, 0.0), fmax(gy, 0.0));
            if gx0 * gx0 + gy0 * gy0 >= t * t {
                return false;
            }
            // Every point of the polygon is within R of the centre.
            let cx = fmax(fmax(sx - centre[0], 0.0), centre[0] - (sx + res));
            let cy = fmax(fmax(sy - centre[1], 0.0), centre[1] - (sy + res));
            if cx * cx + cy * cy >= reach * reach {
                return false;
            }
            let (sep, axis) = packed.separation(&bbox, sx, sy, res);
            if sep >= t {
                return false;
            }
            if sep <= 0.0 {
                return true;
            }
            // A square no nearer than one already measured is listed, not measured.
            if sep * sep < best2 {
                best2 = fmin(best2, packed.disjoint_square_distance2(&bbox, sx, sy, res));
            }
            if (list.n as usize) < NEAR {
                let i = list.n as usize;
                // Grid sides fit in u16 (the field's limit is 16 000 cells).
                list.cells[i] = [ix as u16, iy as u16];
                list.gap[i] = sep;
                list.axis[i] = axis;
                list.n += 1;
            } else {
                // Too many to keep: nothing is known for the neighbours.
                list_t = NOTHING;
            }
            false
        };
        // The occupied cells, row by row, left to right: from the rows' occupancy bits when
        // the span lies in their window (a row without obstacles costs one test), else from
        // the cells.
        let cells = grid.cells;
        let window = masks.first_col..masks.first_col + masks.cols;
        if masks.cols > 0 && xs.0 >= window.start && xs.1 <= window.end {
            let (a, b) = (xs.0 - window.start, xs.1 - window.start);
            let span = if b - a == 64 {
                u64::MAX
            } else {
                ((1u64 << (b - a)) - 1) << a
            };
            for iy in ys.0..ys.1 {
                let mut bits = masks.row(cells, w, iy) & span;
                while bits != 0 {
                    let ix = window.start + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if visit(ix, iy) {
                        return (0.0, NOTHING);
                    }
                }
            }
        } else {
            for iy in ys.0..ys.1 {
                let row = &cells[iy * w + xs.0..iy * w + xs.1];
                for (ix, &occupied) in (xs.0..xs.1).zip(row) {
                    if occupied && visit(ix, iy) {
                        return (0.0, NOTHING);
                    }
                }
            }
        }
        *found = list;
        (min_root(best, best2), list_t)
    }
}

/// What a query reads of the grid, with the derived numbers (far corner, 1/resolution) worked
/// out once per cycle, not per query.
#[derive(Clone, Copy)]
pub(crate) struct GridView<'a> {
    pub(crate) origin: [f64; 2],
    pub(crate) max_corner: [f64; 2],
    pub(crate) res: f64,
    pub(crate) inv_res: f64,
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) cells: &'a [bool],
}

impl<'a> GridView<'a> {
    pub(crate) fn new(grid: &'a Grid) -> Self {
        let res = grid.resolution_m();
        Self {
            origin: grid.origin_m(),
            max_corner: grid.max_corner_m(),
            res,
            inv_res: 1.0 / res,
            width: grid.width(),
            height: grid.height(),
            cells: grid.cells(),
        }
    }

    /// [`Grid::cell_min_corner_m`], the same numbers: the indices (below the field's limit
    /// of 16 000 cells a side) converted through `u32`, one instruction where `usize` to
    /// `f64` takes several.
    #[inline]
    fn cell_min_corner_m(&self, ix: usize, iy: usize) -> [f64; 2] {
        [
            self.origin[0] + f64::from(ix as u32) * self.res,
            self.origin[1] + f64::from(iy as u32) * self.res,
        ]
    }
}

/// The occupancy of up to 64 grid columns from `first_col`, one word per row, each built on
/// its first use in a cycle (rows carry the cycle's stamp): a scan reads a row's obstacles
/// as bits instead of testing every cell. `cols == 0`: no window (every scan reads cells).
#[derive(Clone, Debug, Default)]
pub(crate) struct RowMasks {
    first_col: usize,
    cols: usize,
    cycle: u32,
    stamp: Vec<u32>,
    bits: Vec<u64>,
}

impl RowMasks {
    /// The bits of row `iy` (cell `first_col + j` is bit j); `cells`, `width`: the grid's.
    #[inline]
    fn row(&mut self, cells: &[bool], width: usize, iy: usize) -> u64 {
        if self.stamp[iy] != self.cycle {
            let start = iy * width + self.first_col;
            let mut bits = 0u64;
            for (j, &occupied) in cells[start..start + self.cols].iter().enumerate() {
                bits |= u64::from(occupied) << j;
            }
            self.bits[iy] = bits;
            self.stamp[iy] = self.cycle;
        }
        self.bits[iy]
    }
}

/// Starts a cycle of `masks` on `grid` with the window about column `centre_col`: every
/// row's bits are rebuilt on first use (the grid may have changed since the last cycle).
pub(crate) fn scratch_masks_start(masks: &mut RowMasks, grid: &Grid, centre_col: usize) {
    let (w, h) = (grid.width(), grid.height());
    masks.cols = w.min(64);
    masks.first_col = centre_col.saturating_sub(32).min(w - masks.cols);
    if masks.stamp.len() != h {
        masks.stamp.clear();
        masks.stamp.resize(h, 0);
        masks.bits.resize(h, 0);
    }
    masks.cycle = masks.cycle.wrapping_add(1);
    if masks.cycle == 0 {
        // Wrapped: no stale stamp may match.
        masks.stamp.fill(0);
        masks.cycle = 1;
    }
}

/// Squares kept per pose for its neighbours.
const NEAR: usize = 2;

/// What one pose's query learnt, for its neighbours: every obstacle square not in `cells`
/// (cell indices `[ix, iy]`) is at least its threshold (kept beside it, see
/// [`FootprintShape::clearance_near_m`]) from the pose's polygon; the polygon is
/// `border_m` from the map's outside; and listed square i is at least `gap[i]` away along
/// the unit axis `axis[i]` (see `Packed::separation` in [`crate::geometry`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Near {
    border_m: f64,
    /// The rotation centre of the pose that measured the gaps.
    centre: [f64; 2],
    /// How far (radians) the pose this describes may be turned from that one.
    turn_rad: f64,
    n: u32,
    cells: [[u16; 2]; NEAR],
    gap: [f64; NEAR],
    axis: [[f64; 2]; NEAR],
}

impl Near {
    /// Nothing known.
    pub(crate) const NONE: Self = Self {
        border_m: f64::NEG_INFINITY,
        centre: [0.0; 2],
        turn_rad: 0.0,
        n: 0,
        cells: [[0; 2]; NEAR],
        gap: [0.0; NEAR],
        axis: [[0.0; 2]; NEAR],
    };

    /// The same knowledge for a pose whose points are at most `spread_m` from this one's
    /// and whose heading is at most `turn_rad` from it (the clearance to any set is
    /// 1-Lipschitz in how far the points move); its threshold is this one's less `spread_m`.
    #[inline]
    pub(crate) fn moved(&self, spread_m: f64, turn_rad: f64) -> Self {
        Self {
            border_m: self.border_m - spread_m,
            turn_rad: self.turn_rad + turn_rad,
            ..*self
        }
    }

    /// A lower bound of the clearance of the pose this describes, its rotation centre at
    /// `centre`, for a footprint of circumradius `r_m`: along listed square i's axis `u`, the
    /// polygon moved by `d` (the centres' offset) and turned by at most `turn` has every
    /// point's `p·u` changed by at least `d·u − r·turn`, so the gap stays at least
    /// `gap[i] + d·u − r·turn`; every other square is at least `t_m` away and the outside
    /// `border_m`. `-∞` when nothing is known. `t_m` is this list's threshold. A pose moving along a wall keeps its gap to
    /// it, which the isotropic spreads cannot see.
    /// `moved(spread_m, turn_rad).lower_bound_m(..)` without the copy.
    #[inline]
    pub(crate) fn lower_bound_m(
        &self,
        t_m: f64,
        spread_m: f64,
        turn_rad: f64,
        centre: [f64; 2],
        r_m: f64,
    ) -> f64 {
        let rot = r_m * (self.turn_rad + turn_rad);
        let (dx, dy) = (centre[0] - self.centre[0], centre[1] - self.centre[1]);
        let mut lo = fmin(t_m, self.border_m) - spread_m;
        for (gap, axis) in self.gap.iter().zip(&self.axis).take(self.n as usize) {
            lo = fmin(lo, gap + dx * axis[0] + dy * axis[1] - rot);
        }
        // Rounding in the gaps and offsets (map coordinates ≤ 10⁴ m: far below this).
        lo - DIRECTIONAL_MARGIN_M
    }
}

/// Subtracted from directional lower bounds against rounding (metres).
const DIRECTIONAL_MARGIN_M: f64 = 1e-10;

/// Above this many cells in the scan box, the distance field lowers the scan limit first.
const SCAN_CELLS: usize = 48;

/// `min(c, √c2)` for `c > 0`, with the root taken only where it can be the smaller: for
/// `c2 ≥ c·c` (rounded) the root is at least `√(c·c) = c` (a correctly rounded root of a
/// rounded square gives back `c`, away from underflow; and the root is monotonic), so the
/// result is `c` either way: the same value as `fmin(c, c2.sqrt())`.
#[inline]
pub(crate) fn min_root(c: f64, c2: f64) -> f64 {
    if c2 >= c * c && c > 1e-150 {
        c
    } else {
        fmin(c, c2.sqrt())
    }
}
