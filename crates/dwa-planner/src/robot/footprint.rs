//! The robot's shape: the [`Footprint`] as configured (disc, rectangle, convex polygon) and,
//! for a non-disc footprint, its validated polygon [`FootprintShape`].
//!
//! This module only describes and places the shape; the exact clearance of a placed shape
//! against a grid is [`crate::footprint`]'s.

use serde::{Deserialize, Serialize};

use super::Pose;
use crate::geometry::{fmin, push_edges, Packed};

/// The robot's shape in its own frame: x forward, y to the left, the origin at the rotation
/// centre (the point that the unicycle model moves).
///
/// RON: `Disc`, `Rectangle(length_m: 0.5, width_m: 0.3, center_offset_m: 0.0)`,
/// `Polygon(vertices_m: [(0.3, 0.0), (-0.2, 0.2), (-0.2, -0.2)])`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Footprint {
    /// A disc of radius [`Params::robot_radius_m`](crate::Params::robot_radius_m) about the
    /// rotation centre (the default).
    #[default]
    Disc,
    /// A rectangle along the robot's x axis. The rotation centre lies `center_offset_m`
    /// ahead of the rectangle's centre along x (negative: behind it).
    Rectangle {
        /// Length along the robot's x axis (metres).
        length_m: f64,
        /// Width across it (metres).
        width_m: f64,
        /// How far the rotation centre lies ahead of the rectangle's centre (metres).
        center_offset_m: f64,
    },
    /// A convex polygon in the robot frame, in either winding.
    Polygon {
        /// The vertices (metres, robot frame).
        vertices_m: Vec<[f64; 2]>,
    },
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
    pub(crate) vertices: Vec<[f64; 2]>,
    /// Unit outward normal of edge i (from vertex i to i + 1), robot frame.
    normals: Vec<[f64; 2]>,
    /// Edge i (vertex i to i + 1), robot frame, and `(1/|edge|², 0)`: rotated, not
    /// recomputed, when placed.
    edges: Vec<[f64; 2]>,
    inv_len2: Vec<[f64; 2]>,
    pub(crate) circumradius_m: f64,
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

    /// Places the polygon at `centre` with heading sine and cosine `rot` into `out`
    /// (vertices, edges, normals, and for squares of side `side` each normal's corner
    /// reach, see [`Packed::separation`]) and returns it packed as [`Packed`], with the
    /// robot frame's inverse squared edge lengths (a rotation keeps lengths).
    #[inline(always)]
    pub(crate) fn place_packed<'a>(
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
