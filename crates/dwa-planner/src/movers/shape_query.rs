//! The clearance between the robot and a mover: both shapes placed at their poses, by
//! parry2d's distance query, after a bounding-circle test that most poses fail (the robot is
//! usually far from every mover, and then parry2d is not asked).
//!
//! A disc robot against a disc mover takes the closed form (centre distance less both
//! radii), which the tests hold to parry2d. For a polygon footprint a second, tighter bound
//! comes before parry2d: the distance from the mover's centre to the footprint less the
//! mover's bounding radius, and from the robot's centre to the mover's shape less the
//! footprint's circumradius. Every other pair (disc, rectangle or polygon
//! footprint against a disc or rectangle mover) is a parry2d query: `Ball`, `ConvexPolygon`
//! and `Cuboid` shapes placed by `Pose` isometries.
//!
//! # Returns
//! A clearance in metres: positive while apart, 0 (parry2d) or the negative overlap (disc
//! against disc) when the shapes touch or overlap. Either way `≤ 0` means touching.

use parry2d_f64::math::{Pose as Iso, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape};

use super::MoverShape;
use crate::robot::{FootprintShape, Pose};

/// The robot's shape as the mover queries see it, built once per planner or run.
#[derive(Clone, Debug)]
pub enum RobotBody {
    /// A disc footprint of this radius.
    Disc {
        /// Radius (metres).
        radius_m: f64,
    },
    /// A polygon footprint (rectangle or convex polygon) in the robot frame.
    Polygon {
        /// The footprint as a parry2d shape.
        polygon: ConvexPolygon,
        /// Its vertices, counter-clockwise, robot frame (for the tighter bound).
        vertices_m: Vec<[f64; 2]>,
        /// Radius of the circle about the rotation centre that holds it.
        circumradius_m: f64,
    },
}

impl RobotBody {
    /// The body of a disc of `radius_m` (`shape` is `None`) or of the polygon `shape`. A
    /// polygon that parry2d will not take (it cannot happen for a validated footprint) is
    /// replaced by its circumscribed disc, which errs on the safe side.
    pub fn new(shape: Option<&FootprintShape>, radius_m: f64) -> Self {
        let Some(shape) = shape else {
            return RobotBody::Disc { radius_m };
        };
        let points = shape
            .vertices_m()
            .iter()
            .map(|v| Vector::new(v[0], v[1]))
            .collect();
        match ConvexPolygon::from_convex_polyline(points) {
            Some(polygon) => RobotBody::Polygon {
                polygon,
                vertices_m: shape.vertices_m().to_vec(),
                circumradius_m: shape.circumradius_m(),
            },
            None => RobotBody::Disc {
                radius_m: shape.circumradius_m(),
            },
        }
    }

    /// Radius of the circle about the robot's rotation centre that holds the robot.
    pub fn bounding_radius_m(&self) -> f64 {
        match self {
            RobotBody::Disc { radius_m } => *radius_m,
            RobotBody::Polygon { circumradius_m, .. } => *circumradius_m,
        }
    }

    /// The clearance between the robot at `robot` and the mover `shape` at `mover`, exact
    /// (see the module's description of the sign).
    pub fn clearance_m(&self, robot: Pose, shape: &MoverShape, mover: Pose) -> f64 {
        if let (RobotBody::Disc { radius_m }, MoverShape::Disc { radius_m: r }) = (self, shape) {
            return (robot.x - mover.x).hypot(robot.y - mover.y) - radius_m - r;
        }
        let robot_at = Iso::new(Vector::new(robot.x, robot.y), robot.heading_rad);
        let mover_at = Iso::new(Vector::new(mover.x, mover.y), mover.heading_rad);
        let distance = self.with_shapes(shape, |robot_shape, mover_shape| {
            query::distance(&robot_at, robot_shape, &mover_at, mover_shape)
        });
        match distance {
            Ok(d) => d.distance,
            // Every pair used here is supported; the bounding circles are the safe answer
            // should one not be.
            Err(_) => self.lower_bound_m(robot, shape, mover),
        }
    }

    /// Runs `query` on the robot's and the mover's parry2d shapes.
    fn with_shapes<R>(
        &self,
        shape: &MoverShape,
        query: impl FnOnce(&dyn Shape, &dyn Shape) -> R,
    ) -> R {
        let ball;
        let cuboid;
        let mover_shape: &dyn Shape = match *shape {
            MoverShape::Disc { radius_m } => {
                ball = Ball::new(radius_m);
                &ball
            }
            MoverShape::Rect { length_m, width_m } => {
                cuboid = Cuboid::new(Vector::new(0.5 * length_m, 0.5 * width_m));
                &cuboid
            }
        };
        let robot_ball;
        let robot_shape: &dyn Shape = match self {
            RobotBody::Disc { radius_m } => {
                robot_ball = Ball::new(*radius_m);
                &robot_ball
            }
            RobotBody::Polygon { polygon, .. } => polygon,
        };
        query(robot_shape, mover_shape)
    }

    /// Whether the robot, moving in a straight line from `robot_from` to `robot_to`, and the
    /// mover `shape`, moving from `mover_from` to `mover_to` over the same time, touch at any
    /// moment in between: parry2d's time of impact of the two linear motions (the robot's
    /// heading held at `robot_from`'s: within one cycle it turns by at most ω·dt). Catches a
    /// fast mover that passes through the robot between two executed poses. Swept bounding
    /// circles that never meet answer `false` without asking parry2d.
    pub fn touches_between(
        &self,
        (robot_from, robot_to): (Pose, Pose),
        shape: &MoverShape,
        (mover_from, mover_to): (Pose, Pose),
    ) -> bool {
        // Closest approach of the two centres over the motion, s in [0, 1].
        let (px, py) = (robot_from.x - mover_from.x, robot_from.y - mover_from.y);
        let (vx, vy) = (
            (robot_to.x - robot_from.x) - (mover_to.x - mover_from.x),
            (robot_to.y - robot_from.y) - (mover_to.y - mover_from.y),
        );
        let vv = vx * vx + vy * vy;
        let s = if vv > 0.0 {
            (-(px * vx + py * vy) / vv).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let closest = (px + s * vx).hypot(py + s * vy);
        if closest > self.bounding_radius_m() + shape.bounding_radius_m() {
            return false;
        }
        let robot_at = Iso::new(
            Vector::new(robot_from.x, robot_from.y),
            robot_from.heading_rad,
        );
        let mover_at = Iso::new(
            Vector::new(mover_from.x, mover_from.y),
            mover_from.heading_rad,
        );
        let robot_velocity = Vector::new(robot_to.x - robot_from.x, robot_to.y - robot_from.y);
        let mover_velocity = Vector::new(mover_to.x - mover_from.x, mover_to.y - mover_from.y);
        let options = query::ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: false,
        };
        let hit = self.with_shapes(shape, |robot_shape, mover_shape| {
            query::cast_shapes(
                &robot_at,
                robot_velocity,
                robot_shape,
                &mover_at,
                mover_velocity,
                mover_shape,
                options,
            )
        });
        match hit {
            Ok(hit) => hit.is_some_and(|hit| hit.time_of_impact <= 1.0),
            // Every pair used here is supported; should one not be, the swept bounding
            // circles (which met) are the safe answer.
            Err(_) => true,
        }
    }

    /// A lower bound of [`clearance_m`](Self::clearance_m) from the bounding circles: the
    /// broad phase.
    pub fn lower_bound_m(&self, robot: Pose, shape: &MoverShape, mover: Pose) -> f64 {
        (robot.x - mover.x).hypot(robot.y - mover.y)
            - self.bounding_radius_m()
            - shape.bounding_radius_m()
    }

    /// The clearance when it is below `below_m`, else any value of at least `below_m`
    /// (without asking parry2d): what a minimum over many poses needs.
    #[inline]
    pub fn clearance_below_m(
        &self,
        robot: Pose,
        shape: &MoverShape,
        mover: Pose,
        below_m: f64,
    ) -> f64 {
        let reach = below_m + self.bounding_radius_m() + shape.bounding_radius_m();
        let (dx, dy) = (robot.x - mover.x, robot.y - mover.y);
        if reach > 0.0 && dx * dx + dy * dy >= reach * reach {
            return below_m;
        }
        if let RobotBody::Polygon {
            vertices_m,
            circumradius_m,
            ..
        } = self
        {
            let to_footprint = distance_to_placed_polygon(vertices_m, robot, [mover.x, mover.y])
                - shape.bounding_radius_m();
            let to_mover = shape.distance_from_point_m(mover, robot.x, robot.y) - circumradius_m;
            if to_footprint.max(to_mover) >= below_m {
                return below_m;
            }
        }
        self.clearance_m(robot, shape, mover)
    }
}

/// Distance from the world point `p` to the convex polygon `vertices` (counter-clockwise,
/// robot frame) placed at `pose`; 0 inside.
fn distance_to_placed_polygon(vertices: &[[f64; 2]], pose: Pose, p: [f64; 2]) -> f64 {
    let (s, c) = pose.heading_rad.sin_cos();
    let (wx, wy) = (p[0] - pose.x, p[1] - pose.y);
    let q = [c * wx + s * wy, -s * wx + c * wy];
    let mut inside = true;
    let mut best = f64::INFINITY;
    for i in 0..vertices.len() {
        let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
        let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
        let (vx, vy) = (q[0] - a[0], q[1] - a[1]);
        if ux * vy - uy * vx < 0.0 {
            inside = false;
        }
        let length2 = ux * ux + uy * uy;
        let f = if length2 > 0.0 {
            ((vx * ux + vy * uy) / length2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        best = best.min((vx - f * ux).hypot(vy - f * uy));
    }
    if inside {
        0.0
    } else {
        best
    }
}
