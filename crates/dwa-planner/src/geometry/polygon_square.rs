//! The convex polygon–square narrow phase: separating axes for overlap, then the exact
//! distance of a disjoint pair from vertices, corners and edges.

use super::{fmax, fmin};

/// Appends, after the `n` vertices in `out`, the edge vectors (vertex i to i + 1) and their
/// inverse squared lengths: the packed layout of [`Packed`] without the normals.
pub(crate) fn push_edges(out: &mut Vec<[f64; 2]>) {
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
pub(crate) struct Packed<'a> {
    pub(crate) vertices: &'a [[f64; 2]],
    pub(crate) edges: &'a [[f64; 2]],
    pub(crate) inv_len2: &'a [[f64; 2]],
    pub(crate) normals: &'a [[f64; 2]],
    /// `side · (min(m_x, 0) + min(m_y, 0))` of normal `m` for the squares of this query
    /// (first component): how far a square's corners reach against the normal beyond its
    /// minimum corner, which does not depend on the square.
    pub(crate) corner_reach: &'a [[f64; 2]],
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
    pub(crate) fn separation(
        &self,
        bbox: &[f64; 4],
        x0: f64,
        y0: f64,
        side: f64,
    ) -> (f64, [f64; 2]) {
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
    pub(crate) fn bbox(&self) -> [f64; 4] {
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
    pub(crate) fn disjoint_square_distance2(
        &self,
        bbox: &[f64; 4],
        x0: f64,
        y0: f64,
        side: f64,
    ) -> f64 {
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

/// Exact distance between a convex counter-clockwise polygon and the axis-aligned square
/// `[x0, x0+side] × [y0, y0+side]`; 0 when they touch or overlap.
pub fn polygon_square_distance(polygon: &[[f64; 2]], x0: f64, y0: f64, side: f64) -> f64 {
    let mut buf = polygon.to_vec();
    push_edges(&mut buf);
    packed_square_distance(&Packed::new(&buf, polygon.len()), x0, y0, side)
}

/// [`polygon_square_distance`] on a packed polygon (normals not needed).
pub(crate) fn packed_square_distance(polygon: &Packed<'_>, x0: f64, y0: f64, side: f64) -> f64 {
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
