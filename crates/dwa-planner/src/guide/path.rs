//! A global path as a polyline in world metres, with its arc lengths: where the robot is
//! along it, the point a given distance along it, and how far a point lies from it.

/// A polyline from the robot's position to the goal, with the grid cells it was planned
/// through (for checking that it is still free after the known grid changes).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GuidePath {
    /// Corner points, first the robot's position when planned, last the goal.
    points: Vec<[f64; 2]>,
    /// `arc[i]`: length of the polyline from `points[0]` to `points[i]`.
    arc: Vec<f64>,
    /// Every cell of the planned chain, from the start cell to the goal cell, as
    /// `iy * width + ix`.
    cells: Vec<u32>,
    /// `cell_arc[j]`: approximate arc position of `cells[j]` (along the cell chain).
    cell_arc: Vec<f64>,
}

/// Where a point projects onto a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// The segment (from `points[segment]` to `points[segment + 1]`).
    pub segment: usize,
    /// Arc position of the projected point.
    pub arc_m: f64,
    /// Distance from the point to the path.
    pub distance_m: f64,
}

impl GuidePath {
    /// A path through `points` (at least one) and the cell chain it follows.
    pub fn new(points: Vec<[f64; 2]>, cells: Vec<u32>, cell_arc: Vec<f64>) -> Self {
        let mut arc = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                s += distance(points[i - 1], *p);
            }
            arc.push(s);
        }
        Self {
            points,
            arc,
            cells,
            cell_arc,
        }
    }

    /// The corner points.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The arc position of each corner point.
    pub fn arcs(&self) -> &[f64] {
        &self.arc
    }

    /// The cells of the planned chain and their approximate arc positions.
    pub fn cells(&self) -> (&[u32], &[f64]) {
        (&self.cells, &self.cell_arc)
    }

    /// Total length in metres.
    pub fn length_m(&self) -> f64 {
        self.arc.last().copied().unwrap_or(0.0)
    }

    /// The point `arc_m` along the path (clamped to its ends).
    pub fn point_at(&self, arc_m: f64) -> [f64; 2] {
        let n = self.points.len();
        if n == 0 {
            return [0.0, 0.0];
        }
        if arc_m <= 0.0 {
            return self.points[0];
        }
        if arc_m >= self.length_m() {
            return self.points[n - 1];
        }
        // The first segment whose end lies at or beyond arc_m.
        let i = self.arc.partition_point(|&s| s < arc_m).clamp(1, n - 1);
        let (s0, s1) = (self.arc[i - 1], self.arc[i]);
        let t = if s1 > s0 {
            (arc_m - s0) / (s1 - s0)
        } else {
            0.0
        };
        let (a, b) = (self.points[i - 1], self.points[i]);
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
    }

    /// The nearest point to `p` on the segments from `from_segment` that start at or before
    /// the arc position `until_m` (the robot never looks back along the path, and not
    /// arbitrarily far ahead). The first nearest wins.
    pub fn project(&self, p: [f64; 2], from_segment: usize, until_m: f64) -> Projection {
        let n = self.points.len();
        if n < 2 {
            let q = self.points.first().copied().unwrap_or(p);
            return Projection {
                segment: 0,
                arc_m: 0.0,
                distance_m: distance(p, q),
            };
        }
        let first = from_segment.min(n - 2);
        let limit = until_m;
        let mut best = Projection {
            segment: first,
            arc_m: self.arc[first],
            distance_m: f64::INFINITY,
        };
        for i in first..n - 1 {
            if self.arc[i] > limit {
                break;
            }
            let (t, d) = segment_projection(p, self.points[i], self.points[i + 1]);
            if d < best.distance_m {
                best = Projection {
                    segment: i,
                    arc_m: self.arc[i] + t * (self.arc[i + 1] - self.arc[i]),
                    distance_m: d,
                };
            }
        }
        best
    }

    /// Distance from `p` to the part of the path between arc positions `from_m` and `to_m`.
    pub fn distance_between(&self, p: [f64; 2], from_m: f64, to_m: f64) -> f64 {
        let n = self.points.len();
        if n < 2 {
            return self
                .points
                .first()
                .map_or(f64::INFINITY, |&q| distance(p, q));
        }
        let first = self.arc.partition_point(|&s| s <= from_m).saturating_sub(1);
        let mut best = f64::INFINITY;
        for i in first.min(n - 2)..n - 1 {
            if self.arc[i] > to_m {
                break;
            }
            best = best.min(segment_projection(p, self.points[i], self.points[i + 1]).1);
        }
        best
    }
}

/// Euclidean distance of two points.
#[inline]
pub fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The parameter `t ∈ [0, 1]` of the point of segment `a`–`b` nearest to `p`, and its
/// distance from `p`.
#[inline]
pub fn segment_projection(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64) {
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let len2 = ex * ex + ey * ey;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * ex, a[1] + t * ey];
    (t, distance(p, q))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ell() -> GuidePath {
        GuidePath::new(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 3.0]], vec![], vec![])
    }

    #[test]
    fn arc_lengths_and_points_along() {
        let p = ell();
        assert_eq!(p.length_m(), 5.0);
        assert_eq!(p.point_at(1.0), [1.0, 0.0]);
        assert_eq!(p.point_at(3.5), [2.0, 1.5]);
        assert_eq!(p.point_at(-1.0), [0.0, 0.0]);
        assert_eq!(p.point_at(9.0), [2.0, 3.0]);
    }

    #[test]
    fn projection_looks_forward_only() {
        let p = ell();
        let q = p.project([2.5, 1.0], 0, 10.0);
        assert_eq!(q.segment, 1);
        assert!((q.arc_m - 3.0).abs() < 1e-12);
        assert!((q.distance_m - 0.5).abs() < 1e-12);
        // From segment 1 on, a point beside the first segment projects onto the second.
        let back = p.project([0.5, 0.1], 1, 10.0);
        assert_eq!(back.segment, 1);
        assert!(back.arc_m >= 2.0);
    }

    #[test]
    fn distance_between_arc_positions() {
        let p = ell();
        assert!((p.distance_between([1.0, 1.0], 0.0, 1.0) - 1.0).abs() < 1e-12);
        assert!((p.distance_between([3.0, 2.0], 2.5, 5.0) - 1.0).abs() < 1e-12);
    }
}
