//! Robot footprints beyond the disc: rectangles and convex polygons, with exact clearance.
//!
//! The disc (the SPEC default) keeps its own fast path in the planner and never comes here.
//! For any other footprint, the clearance at a pose is the exact distance between the placed
//! convex polygon and the nearest obstacle square or the map border (0 when they touch or
//! overlap), in `f64`. A query asks for `min(clearance, limit)`, exactly:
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
//! - **Narrow phase.** Convex polygon against axis-aligned square: 0 when they intersect
//!   (separating axes), else the smallest vertex-to-square distance and, for the square's
//!   corners that can be nearest, corner-to-edge distance.
//!
//! The planner's rollouts (`Rollouts::evaluate`) bracket every pose's clearance from its
//! neighbours (1-Lipschitz in how far the footprint's points move) and query only the poses
//! that can still be a candidate's minimum, with the limit just above the candidate's
//! running bound. Before querying, a pose also tries a directional lower bound from the
//! neighbours' lists (and from the last queried pose of its own rollout): along each listed
//! square's separating axis the gap changes by the
//! centres' offset along that axis, less R times the turn, so a pose that moves along a wall
//! keeps its gap, which the isotropic spreads cannot see.
//!
//! [`naive_footprint_clearance_m`] is the brute force over every obstacle square that the
//! tests hold the fast query to; the tests also hold it to parry2d's distance.
//!
//! # Why not parry2d in the narrow phase
//! Measured (release, this machine, 20 000 random rectangle–square pairs at 0.5 m cells):
//! `parry2d_f64::query::distance` ConvexPolygon–Cuboid ≈ 150 ns and Cuboid–Cuboid ≈ 100 ns
//! a pair, `intersection_test` ≈ 100 and 64 ns; our own polygon–square distance was ≈ 100 ns
//! with placement and trigonometry, ≈ 35 ns after pruning corners and edges (and below
//! 20 ns with plain min/max), the separating-axis test a few ns. The paper cycle makes 330
//! to 500 pose queries of one or more pairs each, so parry2d alone would cost 35–75 µs of
//! the 40 µs budget. The results agree to 1.3e-15 m; parry2d-f64 (0.31, with glam 0.33) is a
//! dev-dependency and the tests' independent reference.

use serde::{Deserialize, Serialize};

use crate::cost;
use crate::field::DistanceField;
use crate::grid::Grid;
use crate::naive::distance_to_border;
use crate::params::Params;
use crate::robot::Pose;

/// The robot's shape in its own frame: x forward, y to the left, the origin at the rotation
/// centre (the point that the unicycle model moves).
///
/// RON: `Disc`, `Rectangle(length_m: 0.5, width_m: 0.3, center_offset_m: 0.0)`,
/// `Polygon(vertices_m: [(0.3, 0.0), (-0.2, 0.2), (-0.2, -0.2)])`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Footprint {
    /// A disc of radius [`Params::robot_radius_m`](crate::Params::robot_radius_m) about the
    /// rotation centre (SPEC section 2; the default, unchanged behaviour and figures).
    #[default]
    Disc,
    /// A rectangle along the robot's x axis. The rotation centre lies `center_offset_m`
    /// ahead of the rectangle's centre along x (negative: behind it).
    Rectangle {
        length_m: f64,
        width_m: f64,
        center_offset_m: f64,
    },
    /// A convex polygon in the robot frame, in either winding.
    Polygon { vertices_m: Vec<[f64; 2]> },
}

impl Footprint {
    /// Checks the footprint; the message says what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        self.shape().map(|_| ())
    }

    /// The polygon of a non-disc footprint (`Ok(None)` for the disc), or why it is invalid.
    pub fn shape(&self) -> Result<Option<FootprintShape>, String> {
        match self {
            Footprint::Disc => Ok(None),
            Footprint::Rectangle {
                length_m,
                width_m,
                center_offset_m,
            } => {
                let (l, w, off) = (*length_m, *width_m, *center_offset_m);
                if !(l.is_finite() && l > 0.0) {
                    return Err(format!("rectangle length_m must be positive, got {l}"));
                }
                if !(w.is_finite() && w > 0.0) {
                    return Err(format!("rectangle width_m must be positive, got {w}"));
                }
                if !off.is_finite() {
                    return Err(format!(
                        "rectangle center_offset_m must be finite, got {off}"
                    ));
                }
                // The rectangle's centre sits at x = −offset in the robot frame.
                let (cx, hl, hw) = (-off, 0.5 * l, 0.5 * w);
                FootprintShape::new(vec![
                    [cx - hl, -hw],
                    [cx + hl, -hw],
                    [cx + hl, hw],
                    [cx - hl, hw],
                ])
                .map(Some)
            }
            Footprint::Polygon { vertices_m } => FootprintShape::new(vertices_m.clone()).map(Some),
        }
    }

    /// A short human-readable name (for the UI and reports).
    pub fn label(&self) -> String {
        match self {
            Footprint::Disc => "disc".to_string(),
            Footprint::Rectangle {
                length_m, width_m, ..
            } => format!("rectangle {length_m} × {width_m} m"),
            Footprint::Polygon { vertices_m } => format!("polygon ({} vertices)", vertices_m.len()),
        }
    }
}

/// A validated convex polygon about the rotation centre, counter-clockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct FootprintShape {
    vertices: Vec<[f64; 2]>,
    /// Unit outward normal of edge i (from vertex i to i + 1), robot frame.
    normals: Vec<[f64; 2]>,
    /// Edge i (vertex i to i + 1), robot frame, and `(1/|edge|², 0)`: rotated, not
    /// recomputed, when placed.
    edges: Vec<[f64; 2]>,
    inv_len2: Vec<[f64; 2]>,
    circumradius_m: f64,
}

impl FootprintShape {
    /// Validates `vertices` (≥ 3, finite, convex, positive area, no repeated or collinear
    /// consecutive vertices) and orders them counter-clockwise.
    pub fn new(mut vertices: Vec<[f64; 2]>) -> Result<Self, String> {
        let n = vertices.len();
        if n < 3 {
            return Err(format!("a polygon needs at least 3 vertices, got {n}"));
        }
        if let Some(i) = vertices
            .iter()
            .position(|v| !(v[0].is_finite() && v[1].is_finite()))
        {
            return Err(format!(
                "polygon vertex {i} is not finite: {:?}",
                vertices[i]
            ));
        }
        let area2: f64 = (0..n)
            .map(|i| {
                let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        let scale = vertices
            .iter()
            .map(|v| v[0].abs().max(v[1].abs()))
            .fold(0.0, f64::max);
        if area2.abs() <= 1e-12 * scale * scale || scale == 0.0 {
            return Err("the polygon is degenerate (zero area)".to_string());
        }
        if area2 < 0.0 {
            vertices.reverse();
        }
        // Every turn strictly to the left, and the turns add up to one full circle (a
        // self-intersecting star also turns left everywhere, but twice round).
        let mut turning = 0.0;
        for i in 0..n {
            let (a, b, c) = (vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
            let e1 = [b[0] - a[0], b[1] - a[1]];
            let e2 = [c[0] - b[0], c[1] - b[1]];
            if e1 == [0.0, 0.0] || e2 == [0.0, 0.0] {
                return Err(format!(
                    "polygon vertex {} repeats its neighbour",
                    (i + 1) % n
                ));
            }
            let cross = e1[0] * e2[1] - e1[1] * e2[0];
            let dot = e1[0] * e2[0] + e1[1] * e2[1];
            if cross <= 1e-12 * (e1[0].hypot(e1[1]) * e2[0].hypot(e2[1])) {
                return Err(format!(
                    "the polygon is not convex (or has collinear vertices) at vertex {}",
                    (i + 1) % n
                ));
            }
            turning += cross.atan2(dot);
        }
        if (turning - std::f64::consts::TAU).abs() > 1e-6 {
            return Err("the polygon is not convex (its edges cross)".to_string());
        }
        let circumradius_m = vertices
            .iter()
            .map(|v| v[0].hypot(v[1]))
            .fold(0.0, f64::max);
        let mut edges = vertices.clone();
        push_edges(&mut edges);
        let inv_len2 = edges.split_off(2 * n);
        let edges = edges.split_off(n);
        let normals = (0..n)
            .map(|i| {
                let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                let len = ex.hypot(ey);
                [ey / len, -ex / len]
            })
            .collect();
        Ok(Self {
            vertices,
            normals,
            edges,
            inv_len2,
            circumradius_m,
        })
    }

    /// The vertices in the robot frame, counter-clockwise.
    pub fn vertices_m(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// The largest distance of a vertex from the rotation centre: every point of the
    /// footprint lies within it, whatever the heading.
    pub fn circumradius_m(&self) -> f64 {
        self.circumradius_m
    }

    /// The vertices in the world frame at `pose`, counter-clockwise (into `out`, cleared).
    pub fn place_into(&self, pose: Pose, out: &mut Vec<[f64; 2]>) {
        let (s, c) = pose.heading_rad.sin_cos();
        out.clear();
        out.extend(
            self.vertices
                .iter()
                .map(|v| [pose.x + c * v[0] - s * v[1], pose.y + s * v[0] + c * v[1]]),
        );
    }

    /// The vertices in the world frame at `pose` (allocates; for drawing and tests).
    pub fn placed(&self, pose: Pose) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(self.vertices.len());
        self.place_into(pose, &mut out);
        out
    }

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

    /// Places the polygon at `centre` with heading sine and cosine `rot` into `out`
    /// (vertices, edges, normals, and for squares of side `side` each normal's corner
    /// reach, see [`Packed::separation`]) and returns it packed as [`Packed`], with the
    /// robot frame's inverse squared edge lengths (a rotation keeps lengths).
    #[inline(always)]
    fn place_packed<'a>(
        &'a self,
        centre: [f64; 2],
        rot: [f64; 2],
        side: f64,
        out: &'a mut Vec<[f64; 2]>,
    ) -> Packed<'a> {
        let ([x, y], [s, c]) = (centre, rot);
        let n = self.vertices.len();
        out.resize(4 * n, [0.0; 2]);
        let (vertices, rest) = out.split_at_mut(n);
        let (edges, rest) = rest.split_at_mut(n);
        let (normals, reach) = rest.split_at_mut(n);
        for (out, v) in vertices.iter_mut().zip(&self.vertices) {
            *out = [x + c * v[0] - s * v[1], y + s * v[0] + c * v[1]];
        }
        for (out, e) in edges.iter_mut().zip(&self.edges) {
            *out = rotate_vector(*e, c, s);
        }
        for ((out, reach), m) in normals.iter_mut().zip(reach).zip(&self.normals) {
            let m = rotate_vector(*m, c, s);
            *out = m;
            *reach = [side * (fmin(m[0], 0.0) + fmin(m[1], 0.0)), 0.0];
        }
        let out: &'a [[f64; 2]] = out;
        let (vertices, rest) = out.split_at(n);
        let (edges, rest) = rest.split_at(n);
        let (normals, reach) = rest.split_at(n);
        Packed {
            vertices,
            edges,
            inv_len2: &self.inv_len2,
            normals,
            corner_reach: reach,
        }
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
    fn clearance_near_m(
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
        // as [`border_distance`]).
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
struct GridView<'a> {
    origin: [f64; 2],
    max_corner: [f64; 2],
    res: f64,
    inv_res: f64,
    width: usize,
    height: usize,
    cells: &'a [bool],
}

impl<'a> GridView<'a> {
    fn new(grid: &'a Grid) -> Self {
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

/// `[c·x − s·y, s·x + c·y]`, skipping the products with a component that is exactly 0 (the
/// edges and normals of a rectangle, and of any polygon's axis-parallel edges): a product
/// with 0 is ±0 and adding or subtracting ±0 leaves a number's value unchanged, so the
/// values are those of the full formula (at most the sign of a zero differs, which no later
/// comparison or sum can tell). The branches go the same way for every pose of a shape.
#[inline]
fn rotate_vector([x, y]: [f64; 2], c: f64, s: f64) -> [f64; 2] {
    if y == 0.0 {
        [c * x, s * x]
    } else if x == 0.0 {
        [-(s * y), c * y]
    } else {
        [c * x - s * y, s * x + c * y]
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
fn scratch_masks_start(masks: &mut RowMasks, grid: &Grid, centre_col: usize) {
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
/// the unit axis `axis[i]` (see [`Packed::separation`]).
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
    const NONE: Self = Self {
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
    fn moved(&self, spread_m: f64, turn_rad: f64) -> Self {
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
    fn lower_bound_m(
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

/// Appends, after the `n` vertices in `out`, the edge vectors (vertex i to i + 1) and their
/// inverse squared lengths: the packed layout of [`Packed`] without the normals.
fn push_edges(out: &mut Vec<[f64; 2]>) {
    let n = out.len();
    out.resize(3 * n, [0.0; 2]);
    let (vertices, rest) = out.split_at_mut(n);
    let (edges, inv_len2) = rest.split_at_mut(n);
    // Vertex i to i + 1, the last back to the first (no modulo in the loop).
    let next = vertices[1..].iter().chain(&vertices[..1]);
    for (((a, b), e), inv) in vertices.iter().zip(next).zip(edges).zip(inv_len2) {
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        *e = [ex, ey];
        *inv = [1.0 / (ex * ex + ey * ey), 0.0];
    }
}

/// A placed convex polygon (world frame, counter-clockwise) as packed in a scratch vector:
/// `n` vertices, `n` edge vectors, `n` inverse squared edge lengths, then (the fast path
/// only) `n` outward unit normals and their corner reaches.
struct Packed<'a> {
    vertices: &'a [[f64; 2]],
    edges: &'a [[f64; 2]],
    inv_len2: &'a [[f64; 2]],
    normals: &'a [[f64; 2]],
    /// `side · (min(m_x, 0) + min(m_y, 0))` of normal `m` for the squares of this query
    /// (first component): how far a square's corners reach against the normal beyond its
    /// minimum corner, which does not depend on the square.
    corner_reach: &'a [[f64; 2]],
}

impl<'a> Packed<'a> {
    fn new(buf: &'a [[f64; 2]], n: usize) -> Self {
        let (vertices, rest) = buf.split_at(n);
        let (edges, rest) = rest.split_at(n);
        let (inv_len2, normals) = rest.split_at(n);
        Self {
            vertices,
            edges,
            inv_len2,
            normals,
            corner_reach: &[],
        }
    }

    /// A lower bound of the distance to the square `[x0, x0+side] × [y0, y0+side]` by
    /// separating axes (the bounding box `[lo_x, lo_y, hi_x, hi_y]` against the square's
    /// axes, then each edge normal); at most 0 means the two intersect. With it, the axis
    /// `u` (unit, from the square toward the polygon) it was found along: the bound is
    /// `min over the polygon of p·u − max over the square of s·u`.
    ///
    /// `side` must be the side the polygon was placed for (its corner reaches).
    #[inline]
    fn separation(&self, bbox: &[f64; 4], x0: f64, y0: f64, side: f64) -> (f64, [f64; 2]) {
        // The first largest gap wins, as an index (selects, not branches on the data); the
        // axis is looked up once at the end.
        let box_gaps = [
            x0 - bbox[2],
            bbox[0] - (x0 + side),
            y0 - bbox[3],
            bbox[1] - (y0 + side),
        ];
        let (mut best, mut at) = (box_gaps[0], 0usize);
        for (i, &gap) in box_gaps.iter().enumerate().skip(1) {
            let wider = gap > best;
            best = if wider { gap } else { best };
            at = if wider { i } else { at };
        }
        for (j, ((a, m), reach)) in self
            .vertices
            .iter()
            .zip(self.normals)
            .zip(self.corner_reach)
            .enumerate()
        {
            let (px, py) = (x0 - a[0], y0 - a[1]);
            // The square's corner that reaches farthest against the normal (the polygon's
            // farthest point along it is the edge's own vertex).
            let gap = px * m[0] + py * m[1] + reach[0];
            let wider = gap > best;
            best = if wider { gap } else { best };
            at = if wider { 4 + j } else { at };
        }
        const BOX_AXES: [[f64; 2]; 4] = [[-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]];
        let axis = match at.checked_sub(4) {
            None => BOX_AXES[at],
            Some(j) => [-self.normals[j][0], -self.normals[j][1]],
        };
        (best, axis)
    }

    /// Exact distance to the square `[x0, x0+side] × [y0, y0+side]`, known not to
    /// intersect the polygon. Every point of the square nearest to a polygon point `q` is
    /// `q` clamped to the square, so the distance is the smallest of: a vertex's distance to
    /// the square, and a corner's distance to the polygon for the corners that are the clamp
    /// of some polygon point (the polygon's bounding box reaches that corner's quadrant).
    /// A corner outside the polygon is nearest to an edge it lies outside of, so only those
    /// edges are measured. Squared distances, one square root at the end (the root is
    /// monotonic and correctly rounded, so this is the minimum of the distances).
    fn disjoint_square_distance(&self, x0: f64, y0: f64, side: f64) -> f64 {
        self.disjoint_square_distance2(&self.bbox(), x0, y0, side)
            .sqrt()
    }

    /// The polygon's bounding box `[lo_x, lo_y, hi_x, hi_y]`.
    #[inline]
    fn bbox(&self) -> [f64; 4] {
        let (mut lo_x, mut lo_y) = (f64::INFINITY, f64::INFINITY);
        let (mut hi_x, mut hi_y) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        // Finite numbers (a placed polygon of a finite pose): plain min/max.
        for v in self.vertices {
            lo_x = fmin(lo_x, v[0]);
            lo_y = fmin(lo_y, v[1]);
            hi_x = fmax(hi_x, v[0]);
            hi_y = fmax(hi_y, v[1]);
        }
        [lo_x, lo_y, hi_x, hi_y]
    }

    /// The square of [`disjoint_square_distance`](Self::disjoint_square_distance), with the
    /// polygon's bounding box `bbox` ([`bbox`](Self::bbox)).
    #[inline(always)]
    fn disjoint_square_distance2(&self, bbox: &[f64; 4], x0: f64, y0: f64, side: f64) -> f64 {
        let (x1, y1) = (x0 + side, y0 + side);
        let [lo_x, lo_y, hi_x, hi_y] = *bbox;
        let mut best2 = f64::INFINITY;
        // Finite numbers throughout (a placed polygon of a finite pose): plain min/max.
        for v in self.vertices {
            let dx = fmax(fmax(x0 - v[0], 0.0), v[0] - x1);
            let dy = fmax(fmax(y0 - v[1], 0.0), v[1] - y1);
            best2 = fmin(best2, dx * dx + dy * dy);
        }
        let corner_to_edges = |c: [f64; 2], best2: &mut f64| {
            for ((a, e), inv) in self.vertices.iter().zip(self.edges).zip(self.inv_len2) {
                let [ex, ey] = *e;
                let (px, py) = (c[0] - a[0], c[1] - a[1]);
                // Counter-clockwise: outside the edge's line when the corner is to its right;
                // the other edges count as +∞ (a select, not a branch on the data).
                let outside = px * ey - py * ex > 0.0;
                let t = fmin(fmax((px * ex + py * ey) * inv[0], 0.0), 1.0);
                let (dx, dy) = (px - t * ex, py - t * ey);
                let d2 = if outside {
                    dx * dx + dy * dy
                } else {
                    f64::INFINITY
                };
                *best2 = fmin(*best2, d2);
            }
        };
        if lo_x <= x0 && lo_y <= y0 {
            corner_to_edges([x0, y0], &mut best2);
        }
        if hi_x >= x1 && lo_y <= y0 {
            corner_to_edges([x1, y0], &mut best2);
        }
        if hi_x >= x1 && hi_y >= y1 {
            corner_to_edges([x1, y1], &mut best2);
        }
        if lo_x <= x0 && hi_y >= y1 {
            corner_to_edges([x0, y1], &mut best2);
        }
        best2
    }
}

/// Distance from the convex polygon (world frame) to the outside of the map rectangle: the
/// smallest border distance of a vertex (0 when a vertex is outside).
pub fn border_distance(grid: &Grid, polygon: &[[f64; 2]]) -> f64 {
    polygon
        .iter()
        .map(|v| distance_to_border(grid, v[0], v[1]))
        .fold(f64::INFINITY, f64::min)
}

/// Exact distance between a convex counter-clockwise polygon and the axis-aligned square
/// `[x0, x0+side] × [y0, y0+side]`; 0 when they touch or overlap.
pub fn polygon_square_distance(polygon: &[[f64; 2]], x0: f64, y0: f64, side: f64) -> f64 {
    let mut buf = polygon.to_vec();
    push_edges(&mut buf);
    packed_square_distance(&Packed::new(&buf, polygon.len()), x0, y0, side)
}

/// [`polygon_square_distance`] on a packed polygon (normals not needed).
fn packed_square_distance(polygon: &Packed<'_>, x0: f64, y0: f64, side: f64) -> f64 {
    let corners = [
        [x0, y0],
        [x0 + side, y0],
        [x0 + side, y0 + side],
        [x0, y0 + side],
    ];
    if convex_overlap(polygon.vertices, &corners) {
        return 0.0;
    }
    polygon.disjoint_square_distance(x0, y0, side)
}

/// Separating-axis test for a convex CCW polygon and a square given by its CCW corners:
/// whether they intersect (touching counts).
fn convex_overlap(polygon: &[[f64; 2]], square: &[[f64; 2]; 4]) -> bool {
    // The square's axes: the polygon's bounding box against the square.
    let (mut lo_x, mut lo_y) = (f64::INFINITY, f64::INFINITY);
    let (mut hi_x, mut hi_y) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for v in polygon {
        lo_x = lo_x.min(v[0]);
        lo_y = lo_y.min(v[1]);
        hi_x = hi_x.max(v[0]);
        hi_y = hi_y.max(v[1]);
    }
    if hi_x < square[0][0] || lo_x > square[2][0] || hi_y < square[0][1] || lo_y > square[2][1] {
        return false;
    }
    // The polygon's edge normals: the square entirely on the outer side of an edge.
    let n = polygon.len();
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        // Outward normal of a CCW edge: (ey, −ex).
        let outside = square
            .iter()
            .all(|c| (c[0] - a[0]) * ey - (c[1] - a[1]) * ex > 0.0);
        if outside {
            return false;
        }
    }
    true
}

/// The brute-force clearance: the placed polygon against every obstacle square of `grid`
/// and its border, exactly; 0 when touching or overlapping, and for a non-finite pose.
pub fn naive_footprint_clearance_m(grid: &Grid, shape: &FootprintShape, pose: Pose) -> f64 {
    if !(pose.x.is_finite() && pose.y.is_finite() && pose.heading_rad.is_finite()) {
        return 0.0;
    }
    let (s, c) = pose.heading_rad.sin_cos();
    let mut buf = Vec::new();
    let polygon = shape.place_packed([pose.x, pose.y], [s, c], grid.resolution_m(), &mut buf);
    let res = grid.resolution_m();
    let mut best = border_distance(grid, polygon.vertices);
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.is_obstacle(ix, iy) {
                let [sx, sy] = grid.cell_min_corner_m(ix, iy);
                best = best.min(packed_square_distance(&polygon, sx, sy, res));
            }
        }
    }
    best
}

/// What the planner's footprint rollouts of one cycle need: the lattice, the shared path
/// shapes (`shape_x[k * nw + iw]` is S_k of ω sample `iw`, pose k = p0 + v·dt·S_k) and the
/// world.
pub(crate) struct Rollouts<'a> {
    pub shape: &'a FootprintShape,
    pub grid: &'a Grid,
    pub field: &'a DistanceField,
    pub pose: Pose,
    pub v: &'a [f64],
    pub omega: &'a [f64],
    pub shape_x: &'a [f64],
    pub shape_y: &'a [f64],
    pub steps: usize,
    pub params: &'a Params,
    /// Exact clearances for every candidate (capture), else only what can matter.
    pub capture: bool,
}

/// Per-candidate results of [`Rollouts::evaluate`], lattice order.
pub(crate) struct RolloutOut<'a> {
    pub clearance: &'a mut [f64],
    pub end_x: &'a mut [f64],
    pub end_y: &'a mut [f64],
    pub colliding: &'a mut [bool],
    pub admissible: &'a mut [bool],
}

/// Reused buffers of the footprint rollouts (no allocation once grown).
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    /// The placed polygon of the pose being queried (packed, see [`Packed`]).
    pub(crate) vertices: Vec<[f64; 2]>,
    /// Clearance brackets of every pose of the current and the previous v row
    /// (`iw * steps + k`).
    lo: Vec<f64>,
    hi: Vec<f64>,
    prev_lo: Vec<f64>,
    prev_hi: Vec<f64>,
    /// `(sin, cos)` of the heading of pose k of ω sample iw (`iw * steps + k`), NaN until
    /// first needed: every v shares the headings, so each is computed once per cycle.
    rot: Vec<[f64; 2]>,
    /// What each pose's query learnt (current and previous v row, like the brackets).
    near: Vec<Near>,
    prev_near: Vec<Near>,
    /// Their thresholds (`−∞`: nothing known), apart so that forgetting is dense stores.
    near_t: Vec<f64>,
    prev_near_t: Vec<f64>,
    /// How far pose k's points can be from pose k of the previous v (this v row) and of
    /// the previous ω (this row and Δω): `spread_v[k]`, `spread_w[k]`.
    spread_v: Vec<f64>,
    spread_w: Vec<f64>,
    /// The angular parts of each ω sample's needed and admissible clearance.
    need_w: Vec<f64>,
    adm_w: Vec<f64>,
    /// The grid's occupancy bits near the robot, for the queries' scans.
    row_masks: RowMasks,
    /// The heading of pose k of ω sample iw (`iw * steps + k`), summed step by step as
    /// `step_pose` does (every v shares them).
    headings: Vec<f64>,
}

/// `max` for numbers known not to be NaN (one instruction, no NaN handling).
#[inline]
fn fmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `min` for numbers known not to be NaN.
#[inline]
fn fmin(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// Writes a candidate's brackets from its neighbours' (`a`, and `b` when both exist), each
/// widened by how far their poses can be (`spread_*`): `lo = max(a_lo − sa, b_lo − sb)`,
/// `hi = min(a_hi + sa, b_hi + sb)`, and returns the smallest `hi`. Branch-free (brackets are
/// never NaN), in blocks of four poses as arrays (packed operations, no bounds checks),
/// whose lanes keep four independent minima, not one chain of dependent compares; the same
/// operations in any order give the same values.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn widen_brackets(
    out: (&mut [f64], &mut [f64]),
    a: (&[f64], &[f64]),
    spread_a: &[f64],
    b: Option<((&[f64], &[f64]), &[f64])>,
) -> f64 {
    const L: usize = 4;
    let n = out.0.len();
    let (lo, hi) = (out.0, &mut out.1[..n]);
    let (a_lo, a_hi, sa) = (&a.0[..n], &a.1[..n], &spread_a[..n]);
    // With no second neighbour, one that changes nothing: fmax(x, −∞) = x, fmin(x, +∞) = x.
    let (b_lo, b_hi, sb): (&[f64], &[f64], &[f64]) = match b {
        Some(((b_lo, b_hi), sb)) => (&b_lo[..n], &b_hi[..n], &sb[..n]),
        None => (&[], &[], &[]),
    };
    let two = !b_lo.is_empty();
    let mut lanes = [f64::INFINITY; L];
    let blocks = n / L * L;
    let mut k = 0;
    while k < blocks {
        let (mut l, mut h) = ([0.0; L], [0.0; L]);
        for j in 0..L {
            l[j] = a_lo[k + j] - sa[k + j];
            h[j] = a_hi[k + j] + sa[k + j];
        }
        if two {
            for j in 0..L {
                l[j] = fmax(l[j], b_lo[k + j] - sb[k + j]);
                h[j] = fmin(h[j], b_hi[k + j] + sb[k + j]);
            }
        }
        lo[k..k + L].copy_from_slice(&l);
        hi[k..k + L].copy_from_slice(&h);
        for j in 0..L {
            lanes[j] = fmin(lanes[j], h[j]);
        }
        k += L;
    }
    for k in blocks..n {
        let (mut l, mut h) = (a_lo[k] - sa[k], a_hi[k] + sa[k]);
        if two {
            l = fmax(l, b_lo[k] - sb[k]);
            h = fmin(h, b_hi[k] + sb[k]);
        }
        lo[k] = l;
        hi[k] = h;
        lanes[k - blocks] = fmin(lanes[k - blocks], h);
    }
    fmin(fmin(lanes[0], lanes[1]), fmin(lanes[2], lanes[3]))
}

/// `min(c, √c2)` for `c > 0`, with the root taken only where it can be the smaller: for
/// `c2 ≥ c·c` (rounded) the root is at least `√(c·c) = c` (a correctly rounded root of a
/// rounded square gives back `c`, away from underflow; and the root is monotonic), so the
/// result is `c` either way: the same value as `fmin(c, c2.sqrt())`.
#[inline]
fn min_root(c: f64, c2: f64) -> f64 {
    if c2 >= c * c && c > 1e-150 {
        c
    } else {
        fmin(c, c2.sqrt())
    }
}

/// A pose is skipped only if its lower bracket is above the bound by this much (metres).
const BRACKET_MARGIN_M: f64 = 1e-9;
/// Relative widening, so that rounding can only loosen the brackets.
const WIDEN: f64 = 1.0 + 1e-12;
/// How far above a candidate's running bound a query still looks for the exact value
/// (metres): a pose proved only "above the limit" gives its neighbours that limit as lower
/// bracket, and their bounds differ a little from this candidate's.
const QUERY_HEADROOM_M: f64 = 0.15;

impl Rollouts<'_> {
    /// The sine and cosine of heading `headings[slot]` (cached per cycle in `rot`).
    #[inline]
    fn rotation(rot: &mut [[f64; 2]], headings: &[f64], slot: usize) -> [f64; 2] {
        let cached = &mut rot[slot];
        if cached[0].is_nan() {
            let (s, c) = headings[slot].sin_cos();
            *cached = [s, c];
        }
        *cached
    }

    /// Clearance, endpoint, collision and admissibility of every candidate; returns the
    /// number of admissible candidates and of clearance queries.
    ///
    /// Every pose carries a bracket `[lo, hi]` of its clearance. The clearance of a set is
    /// 1-Lipschitz in how far its points move, and no point of the footprint moves more than:
    /// - from pose k to pose k + 1 of one rollout: `|v|·dt + R·|ω|·dt` (R the circumradius);
    /// - from pose k of the previous v (same ω, same headings): `|Δv|·dt·(k+1)`;
    /// - from pose k of the previous ω (same v): `|v|·dt·|Δω|·dt·k(k+1)/2` for the centre plus
    ///   `R·(k+1)·|Δω|·dt` for the turn.
    ///
    /// A pose is queried only when its lower bracket reaches below the clearance that can
    /// still matter (the bound), so the minimum below it is exact, as if every pose were
    /// queried. A query asks only for `min(clearance, bound + headroom)`: exact below that
    /// limit, else a proof that the pose is no nearer than the limit (its new lower
    /// bracket).
    pub(crate) fn evaluate(&self, out: RolloutOut<'_>, scratch: &mut Scratch) -> (usize, usize) {
        let p = self.params;
        let dt = p.dt_s;
        let nw = self.omega.len();
        let steps = self.steps;
        let r = self.shape.circumradius_m();
        let m = nw * steps;
        for buffer in [
            &mut scratch.lo,
            &mut scratch.hi,
            &mut scratch.prev_lo,
            &mut scratch.prev_hi,
        ] {
            buffer.resize(m, 0.0);
        }
        scratch.spread_v.resize(steps, 0.0);
        scratch.spread_w.resize(steps, 0.0);
        scratch.rot.clear();
        scratch.rot.resize(m, [f64::NAN; 2]);
        // No reset: every pose of a row writes its slot before anything reads it (the
        // previous row's only from the second row on), and the lists are large.
        for buffer in [&mut scratch.near, &mut scratch.prev_near] {
            buffer.resize(m, Near::NONE);
        }
        for buffer in [&mut scratch.near_t, &mut scratch.prev_near_t] {
            buffer.resize(m, f64::NEG_INFINITY);
        }
        // One cap for every query of the cycle, above what any candidate needs (with
        // headroom).
        let query_cap = match (
            self.v.first(),
            self.v.last(),
            self.omega.first(),
            self.omega.last(),
        ) {
            (Some(&v0), Some(&v1), Some(&w0), Some(&w1)) if !self.capture => {
                let mut cap = 0.0f64;
                for v in [v0, v1] {
                    for w in [w0, w1] {
                        cap = cap.max(cost::clearance_that_matters_m(v, w, p));
                    }
                }
                cap + 0.25
            }
            _ => f64::INFINITY,
        };
        // The buffers as separate borrows, so that the loops keep them in registers.
        let Scratch {
            vertices,
            lo: row_lo,
            hi: row_hi,
            prev_lo,
            prev_hi,
            rot: rot_cache,
            near,
            prev_near,
            near_t,
            prev_near_t: prev_t,
            spread_v: spread_v_table,
            spread_w: spread_w_table,
            need_w,
            adm_w,
            row_masks,
            headings,
        } = scratch;
        // Every pose's heading, once per cycle: pose k carries the heading after k + 1 steps,
        // the same sums in the same order as the rollouts, and no chain of additions waits
        // in front of a query.
        headings.clear();
        for &omega in self.omega {
            let mut heading = self.pose.heading_rad;
            headings.extend((0..steps).map(|_| {
                heading += omega * dt;
                heading
            }));
        }
        let grid_view = GridView::new(self.grid);
        // The occupancy window: 64 columns about the robot (every scan near it).
        let robot_col = (self.pose.x - grid_view.origin[0]) * grid_view.inv_res;
        // A conversion saturates (and maps NaN to 0): any column is correct, a scan outside
        // the window reads the cells.
        scratch_masks_start(row_masks, self.grid, robot_col as usize);
        // What a candidate needs is the larger of a linear part (of v) and an angular part
        // (of ω): `clearance_that_matters_m(v, ω) = max(its value at (v, 0), at (0, ω))`,
        // and the same for `admissible_clearance_m` (each is a max of a floor, a v term and
        // an ω term, and the terms at 0 are at most the others), so the divisions are made
        // once per v and once per ω, not per candidate: the same values.
        need_w.clear();
        need_w.extend(
            self.omega
                .iter()
                .map(|&w| cost::clearance_that_matters_m(0.0, w, p)),
        );
        adm_w.clear();
        adm_w.extend(
            self.omega
                .iter()
                .map(|&w| cost::admissible_clearance_m(0.0, w, p)),
        );
        let mut admissible_count = 0;
        let mut queries = 0;
        let mut vdt_prev = 0.0f64;
        for (iv, &v) in self.v.iter().enumerate() {
            let vdt = v * dt;
            let dv = (vdt - vdt_prev).abs() * WIDEN;
            // The linear parts of what each candidate of this row needs (see `need_w`).
            let (need_v, adm_v) = (
                cost::clearance_that_matters_m(v, 0.0, p),
                cost::admissible_clearance_m(v, 0.0, p),
            );
            // Through i32 (a pose index is small): a packed conversion, where usize to f64
            // takes a sequence of instructions; the same values.
            for (k, out) in spread_v_table[..steps].iter_mut().enumerate() {
                *out = dv * ((k + 1) as i32) as f64;
            }
            // The Δω that the ω-spread table holds (none yet in this row).
            let mut table_dw = f64::NAN;
            for (iw, &omega) in self.omega.iter().enumerate() {
                let i = iv * nw + iw;
                let (need, too_fast_below) = if self.capture {
                    (f64::INFINITY, f64::NEG_INFINITY)
                } else {
                    (
                        need_v.max(need_w[iw]),
                        adm_v.max(adm_w[iw]) * (1.0 - 1e-9) - 1e-9,
                    )
                };
                // The neighbours' brackets, widened by how far their poses can be.
                let dw = if iw > 0 {
                    (omega - self.omega[iw - 1]).abs() * dt * WIDEN
                } else {
                    0.0
                };
                let base = iw * steps;
                // How far pose k's points can be from pose k of each neighbour.
                // Through i32 (a pose index is small): a packed conversion, where usize to
                // f64 takes a sequence of instructions; the same values.
                // `(|v|·dt·Δω·dt·k(k+1)/2 + R·(k+1)·Δω·dt)`, factored as (k+1)·(a·k + b): fewer
                // products, rounding covered by WIDEN. Tabled once per v row and Δω (the ω
                // samples are evenly spaced, so once per row): the same values.
                if iw > 0 && dw.to_bits() != table_dw.to_bits() {
                    let (spread_a, spread_b) = (vdt.abs() * dw * 0.5, r * dw);
                    for (k, out) in spread_w_table[..steps].iter_mut().enumerate() {
                        let kf = ((k + 1) as i32) as f64;
                        *out = kf * (spread_a * (kf - 1.0) + spread_b) * WIDEN;
                    }
                    table_dw = dw;
                }
                let spread_v_table = &spread_v_table[..steps];
                let spread_w_table = &spread_w_table[..steps];
                let spread_v = |k: usize| spread_v_table[k];
                let spread_w = |k: usize| spread_w_table[k];
                // This candidate's brackets, written straight into its row slots (the loop
                // below tightens them in place): the neighbours' brackets widened by how far
                // their poses can be, in one branch-free pass (brackets are never NaN), and the
                // smallest upper bracket in four independent lanes, not one chain of 30
                // dependent compares. The same operations as separate passes (the previous v
                // first, then the previous ω): the same values.
                let best_hi = {
                    let (left_lo, cand_lo) = row_lo.split_at_mut(base);
                    let (left_hi, cand_hi) = row_hi.split_at_mut(base);
                    let cand = (&mut cand_lo[..steps], &mut cand_hi[..steps]);
                    let prev = (&prev_lo[base..base + steps], &prev_hi[base..base + steps]);
                    let left = (
                        &left_lo[base.saturating_sub(steps)..],
                        &left_hi[base.saturating_sub(steps)..],
                    );
                    match (iv > 0, iw > 0) {
                        (true, true) => {
                            widen_brackets(cand, prev, spread_v_table, Some((left, spread_w_table)))
                        }
                        (true, false) => widen_brackets(cand, prev, spread_v_table, None),
                        // fmax(−∞, x) = x and fmin(+∞, x) = x.
                        (false, true) => widen_brackets(cand, left, spread_w_table, None),
                        (false, false) => {
                            cand.0.fill(f64::NEG_INFINITY);
                            cand.1.fill(f64::INFINITY);
                            f64::INFINITY
                        }
                    }
                };
                // What pose k (centre at `centre`) inherits from its neighbours' queries: the
                // list with the higher threshold, and the better directional lower bound.
                // Pose k of the previous v has the same heading; of the previous ω, one
                // turned by (k + 1)·Δω·dt.
                // Which list it inherits is named, not copied: (source, spread, turn), the
                // source 1 for the previous v, 2 for the previous ω, 0 for none.
                // The thresholds are read from their dense arrays first: the lists only when
                // there is one.
                let inherit = |(prev_t, prev_near): (&[f64], &[Near]),
                               (near_t, near): (&[f64], &[Near]),
                               k: usize,
                               centre: [f64; 2]| {
                    let (mut from, mut t, mut lo) =
                        ((0u8, 0.0, 0.0), f64::NEG_INFINITY, f64::NEG_INFINITY);
                    if iv > 0 {
                        let (src_t, spread) = (prev_t[base + k], spread_v(k));
                        if src_t > f64::NEG_INFINITY {
                            let src = &prev_near[base + k];
                            lo = src.lower_bound_m(src_t, spread, 0.0, centre, r);
                            t = src_t - spread;
                            from = (1, spread, 0.0);
                        }
                    }
                    if iw > 0 {
                        let (src_t, spread) = (near_t[base - steps + k], spread_w(k));
                        if src_t > f64::NEG_INFINITY {
                            let src = &near[base - steps + k];
                            let turn = f64::from((k + 1) as u32) * dw;
                            lo = fmax(lo, src.lower_bound_m(src_t, spread, turn, centre, r));
                            if src_t - spread > t {
                                from = (2, spread, turn);
                            }
                        }
                    }
                    (from, lo)
                };
                let step = (vdt.abs() + r * (omega * dt).abs()) * WIDEN;
                let mut bound = need.min(best_hi);
                let mut min_c = f64::INFINITY;
                let mut own_lo = f64::NEG_INFINITY;
                // An upper bracket at or below 0 is a certain collision; one below what Va
                // needs, a certain refusal: nothing to query either way.
                let mut collided = best_hi <= 0.0;
                let mut too_fast = best_hi < too_fast_below;
                let limit = |bound: f64| fmin((bound + QUERY_HEADROOM_M) * WIDEN, query_cap);
                // The pose queried before the pass below (its list is its own).
                let (mut first, mut first_t) = (usize::MAX, f64::NEG_INFINITY);
                // The pose with the lowest upper bracket first: most likely the minimum, its
                // value lets most others be skipped.
                if best_hi.is_finite() && !collided && !too_fast {
                    if let Some(k) = row_hi[base..base + steps]
                        .iter()
                        .position(|&h| h == best_hi)
                    {
                        let centre = [
                            self.pose.x + vdt * self.shape_x[k * nw + iw],
                            self.pose.y + vdt * self.shape_y[k * nw + iw],
                        ];
                        let rot = Self::rotation(rot_cache, headings, base + k);
                        queries += 1;
                        // Its upper bracket is below the limit, so this is exact.
                        let lim = limit(bound);
                        first = k;
                        let (from, _) = inherit((prev_t, prev_near), (near_t, near), k, centre);
                        let (done, row) = near.split_at_mut(base);
                        let known = match from.0 {
                            1 => (&prev_near[base + k], prev_t[base + k]),
                            2 => (&done[base - steps + k], near_t[base - steps + k]),
                            _ => (&Near::NONE, f64::NEG_INFINITY),
                        };
                        let (c, found_t) = self.shape.clearance_near_m(
                            &grid_view,
                            self.field,
                            centre,
                            rot,
                            lim,
                            known,
                            from.1,
                            &mut row[k],
                            vertices,
                            row_masks,
                        );
                        near_t[base + k] = found_t;
                        first_t = found_t;
                        // The pass below finds an exact bracket closed.
                        if c < lim {
                            row_lo[base + k] = c;
                            row_hi[base + k] = c;
                            min_c = fmin(min_c, c);
                            bound = fmin(bound, c);
                            collided = c <= 0.0;
                            too_fast = c < too_fast_below;
                        } else {
                            row_lo[base + k] = fmax(row_lo[base + k], lim);
                        }
                    }
                }
                // The poses before the first that the loop below would query or measure: each
                // keeps its neighbours' brackets (no query yet, so no bound of its own), already
                // in place, so the loop starts past them.
                let k0 = if collided || too_fast {
                    0
                } else {
                    row_lo[base..base + steps]
                        .iter()
                        .zip(&row_hi[base..base + steps])
                        .position(|(&lo, &hi)| !(lo - BRACKET_MARGIN_M > bound || lo == hi))
                        .unwrap_or(steps)
                };
                // Their lists forgotten (but the first pose's, which is its own).
                near_t[base..base + k0].fill(f64::NEG_INFINITY);
                if first < k0 {
                    near_t[base + first] = first_t;
                }
                // The last pose of this rollout that was queried (its slot), and how far the
                // poses since can have moved and turned from it.
                // (`usize::MAX`: none yet; the distances are kept up from any start, and only
                // read from the first query on, which resets them.)
                let (mut own, mut own_spread, mut own_turn) = (usize::MAX, 0.0, 0.0);
                let turn_step = (omega * dt).abs() * WIDEN;
                let mut k = k0;
                while k < steps && !collided && !too_fast {
                    own_spread += step;
                    own_turn += turn_step;
                    let lo = fmax(row_lo[base + k], own_lo);
                    let hi = row_hi[base + k];
                    if lo - BRACKET_MARGIN_M > bound || lo == hi {
                        row_lo[base + k] = lo;
                        if k != first {
                            near_t[base + k] = f64::NEG_INFINITY;
                        }
                        own_lo -= step;
                        k += 1;
                        continue;
                    }
                    let centre = [
                        self.pose.x + vdt * self.shape_x[k * nw + iw],
                        self.pose.y + vdt * self.shape_y[k * nw + iw],
                    ];
                    let (from, mut lo_dir) =
                        inherit((prev_t, prev_near), (near_t, near), k, centre);
                    if own != usize::MAX {
                        let own_bound =
                            near[own].lower_bound_m(near_t[own], own_spread, own_turn, centre, r);
                        lo_dir = fmax(lo_dir, own_bound);
                    }
                    let lo = fmax(lo, lo_dir);
                    if lo - BRACKET_MARGIN_M > bound {
                        // The neighbours' gaps along their axes clear the bound.
                        row_lo[base + k] = lo;
                        // The inherited list, moved to this pose.
                        let (list, t) = match from.0 {
                            1 => (&prev_near[base + k], prev_t[base + k]),
                            2 => (&near[base - steps + k], near_t[base - steps + k]),
                            _ => (&Near::NONE, f64::NEG_INFINITY),
                        };
                        near[base + k] = list.moved(from.1, from.2);
                        near_t[base + k] = t - from.1;
                        own_lo = lo - step;
                        k += 1;
                        continue;
                    }
                    let rot = Self::rotation(rot_cache, headings, base + k);
                    queries += 1;
                    // min(exact, limit): exact wherever it is below what can matter.
                    let lim = limit(bound);
                    // The inherited list, borrowed (not copied) beside this pose's slot.
                    let (done, row) = near.split_at_mut(base);
                    let known = match from.0 {
                        1 => (&prev_near[base + k], prev_t[base + k]),
                        2 => (&done[base - steps + k], near_t[base - steps + k]),
                        _ => (&Near::NONE, f64::NEG_INFINITY),
                    };
                    let (c, found_t) = self.shape.clearance_near_m(
                        &grid_view,
                        self.field,
                        centre,
                        rot,
                        lim,
                        known,
                        from.1,
                        &mut row[k],
                        vertices,
                        row_masks,
                    );
                    near_t[base + k] = found_t;
                    if c < lim {
                        row_lo[base + k] = c;
                        row_hi[base + k] = c;
                        min_c = fmin(min_c, c);
                        bound = fmin(bound, c);
                        collided = c <= 0.0;
                        too_fast = c < too_fast_below;
                        own_lo = c - step;
                    } else {
                        // (The upper bracket stays.)
                        row_lo[base + k] = fmax(lo, lim);
                        own_lo = lim - step;
                    }
                    (own, own_spread, own_turn) = (base + k, 0.0, 0.0);
                    k += 1;
                }
                // Poses not reached keep their neighbours' brackets (already in place).
                near_t[base + k..base + steps].fill(f64::NEG_INFINITY);
                if (k..steps).contains(&first) {
                    near_t[base + first] = first_t;
                }
                let clearance = min_c.min(best_hi).min(need);
                out.clearance[i] = clearance;
                out.end_x[i] = self.pose.x + vdt * self.shape_x[(steps - 1) * nw + iw];
                out.end_y[i] = self.pose.y + vdt * self.shape_y[(steps - 1) * nw + iw];
                out.colliding[i] = collided;
                let ok = !too_fast && !collided && cost::admissible(clearance, v, omega, p);
                out.admissible[i] = ok;
                admissible_count += ok as usize;
            }
            std::mem::swap(row_lo, prev_lo);
            std::mem::swap(row_hi, prev_hi);
            std::mem::swap(near, prev_near);
            std::mem::swap(near_t, prev_t);
            vdt_prev = vdt;
        }
        (admissible_count, queries)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_vertices_follow_the_offset() {
        let fp = Footprint::Rectangle {
            length_m: 0.5,
            width_m: 0.3,
            center_offset_m: 0.1,
        };
        let shape = fp.shape().unwrap().unwrap();
        let xs: Vec<f64> = shape.vertices_m().iter().map(|v| v[0]).collect();
        assert!((xs.iter().cloned().fold(f64::INFINITY, f64::min) + 0.35).abs() < 1e-12);
        assert!((xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - 0.15).abs() < 1e-12);
        assert!((shape.circumradius_m() - 0.35f64.hypot(0.15)).abs() < 1e-12);
    }

    #[test]
    fn bad_polygons_are_refused_with_reasons() {
        let poly = |v: Vec<[f64; 2]>| Footprint::Polygon { vertices_m: v }.validate();
        assert!(poly(vec![[0.0, 0.0], [1.0, 0.0]])
            .unwrap_err()
            .contains("at least 3"));
        assert!(poly(vec![[0.0, 0.0], [1.0, 0.0], [f64::NAN, 1.0]])
            .unwrap_err()
            .contains("finite"));
        assert!(poly(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
            .unwrap_err()
            .contains("degenerate"));
        // A dart (concave).
        assert!(poly(vec![[0.0, 0.0], [1.0, 0.5], [0.0, 1.0], [0.3, 0.5]])
            .unwrap_err()
            .contains("convex"));
        // A pentagram: left turns only, but twice round.
        let star: Vec<[f64; 2]> = (0..5)
            .map(|i| {
                let a = (i * 2) as f64 * std::f64::consts::TAU / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert!(poly(star).is_err());
        // Clockwise is fine.
        assert!(poly(vec![[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]).is_ok());
        let rect = Footprint::Rectangle {
            length_m: 0.0,
            width_m: 0.3,
            center_offset_m: 0.0,
        };
        assert!(rect.validate().unwrap_err().contains("length_m"));
    }

    #[test]
    fn polygon_square_distance_cases() {
        let tri = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        // Overlapping.
        assert_eq!(polygon_square_distance(&tri, 0.2, 0.2, 0.1), 0.0);
        // Beyond the hypotenuse: the square's corner (0.6, 0.6) is nearest to the edge.
        let d = polygon_square_distance(&tri, 0.6, 0.6, 1.0);
        assert!((d - 0.2 / 2f64.sqrt()).abs() < 1e-12, "{d}");
        // Inside the bounding box but outside the triangle: SAT must separate.
        assert!(polygon_square_distance(&tri, 0.8, 0.8, 0.1) > 0.0);
        // Left of the triangle: a vertex nearest.
        assert!((polygon_square_distance(&tri, -2.0, 0.0, 1.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn footprint_ron_form() {
        let fp = Footprint::Rectangle {
            length_m: 0.5,
            width_m: 0.3,
            center_offset_m: 0.0,
        };
        let text = ron::to_string(&fp).unwrap();
        assert_eq!(ron::from_str::<Footprint>(&text).unwrap(), fp);
        let poly: Footprint =
            ron::from_str("Polygon(vertices_m: [(0.3, 0.0), (-0.2, 0.2), (-0.2, -0.2)])").unwrap();
        assert!(poly.validate().is_ok());
        assert_eq!(ron::from_str::<Footprint>("Disc").unwrap(), Footprint::Disc);
    }
}
