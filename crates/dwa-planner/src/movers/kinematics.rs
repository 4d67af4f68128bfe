//! Where a mover is at time t: closed form from t, so that the run, the trace, the app's
//! timeline and the tests all get the same bits for the same t, in any order.
//!
//! The distance travelled is `s = speed · (t + phase)`. Round a loop the closed polyline
//! (the last waypoint joined back to the first) has length `L`, and the mover is at
//! `s mod L` along it. Back and forth the open polyline has length `L`, one period is `2L`:
//! at `u = s mod 2L` the mover is `u` along the polyline when `u < L`, else `2L − u` along it
//! on the way back, facing the other way. The heading is the direction of the segment being
//! travelled; at a waypoint, the segment being entered. Segments of zero length are passed
//! over. A path of zero length holds the mover at its first waypoint, heading 0 (+x) unless
//! some segment gives a direction.

use super::{Mover, PathMode};
use crate::robot::{wrap_angle_rad, Pose};

/// The length of the open polyline through `path`.
pub fn open_length_m(path: &[[f64; 2]]) -> f64 {
    path.windows(2).map(|w| segment_length(w[0], w[1])).sum()
}

fn segment_length(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// The segments travelled forward, in order: the open polyline, and for a loop the closing
/// segment from the last waypoint back to the first.
fn segments(path: &[[f64; 2]], mode: PathMode) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
    let closing = match (mode, path) {
        (PathMode::Loop, [first, .., last]) => Some((*last, *first)),
        _ => None,
    };
    path.windows(2).map(|w| (w[0], w[1])).chain(closing)
}

/// Where a point `d` along the forward segments lies: its position and the segment's
/// direction. `entering_next` picks, at a waypoint, the segment that starts there (forward
/// travel) rather than the one that ends there (travel back).
fn locate(path: &[[f64; 2]], mode: PathMode, d: f64, entering_next: bool) -> Option<Pose> {
    let mut start = 0.0;
    let mut last = None;
    for (a, b) in segments(path, mode) {
        let length = segment_length(a, b);
        if length == 0.0 {
            continue;
        }
        let end = start + length;
        let inside = if entering_next { d < end } else { d <= end };
        let heading = (b[1] - a[1]).atan2(b[0] - a[0]);
        if inside {
            let f = ((d - start) / length).clamp(0.0, 1.0);
            return Some(Pose::new(
                a[0] + (b[0] - a[0]) * f,
                a[1] + (b[1] - a[1]) * f,
                heading,
            ));
        }
        last = Some(Pose::new(b[0], b[1], heading));
        start = end;
    }
    // Past the end only by rounding: the end of the last segment.
    last
}

/// The pose of `mover` at time `t_s`: its centre and its direction of travel (see the
/// module's description). Not finite only if the mover's data are not (see
/// [`Mover::validate`]).
pub fn mover_pose_at(mover: &Mover, t_s: f64) -> Pose {
    let path = &mover.path;
    let Some(&first) = path.first() else {
        return Pose::new(f64::NAN, f64::NAN, f64::NAN);
    };
    let s = mover.speed_mps * (t_s + mover.phase_s);
    let resting = || {
        let heading = locate(path, mover.mode, 0.0, true).map_or(0.0, |p| p.heading_rad);
        Pose::new(first[0], first[1], heading)
    };
    let open = open_length_m(path);
    match mover.mode {
        PathMode::Loop => {
            let total = open + path.last().map_or(0.0, |&last| segment_length(last, first));
            if total == 0.0 || s == 0.0 {
                return resting();
            }
            let u = s.rem_euclid(total);
            locate(path, PathMode::Loop, u, true).unwrap_or_else(resting)
        }
        PathMode::PingPong => {
            if open == 0.0 || s == 0.0 {
                return resting();
            }
            let u = s.rem_euclid(2.0 * open);
            if u < open {
                locate(path, PathMode::PingPong, u, true).unwrap_or_else(resting)
            } else {
                let back = locate(path, PathMode::PingPong, 2.0 * open - u, false);
                back.map_or_else(resting, |p| {
                    Pose::new(
                        p.x,
                        p.y,
                        wrap_angle_rad(p.heading_rad + std::f64::consts::PI),
                    )
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::movers::MoverShape;

    fn mover(path: Vec<[f64; 2]>, mode: PathMode) -> Mover {
        Mover {
            shape: MoverShape::Disc { radius_m: 0.3 },
            path,
            speed_mps: 1.0,
            mode,
            phase_s: 0.0,
        }
    }

    #[test]
    fn repeated_waypoints_are_passed_over() {
        let m = mover(vec![[0.0, 0.0], [0.0, 0.0], [2.0, 0.0]], PathMode::PingPong);
        let p = m.pose_at(0.0);
        assert_eq!((p.x, p.y, p.heading_rad), (0.0, 0.0, 0.0));
        let p = m.pose_at(3.0);
        assert!((p.x - 1.0).abs() < 1e-12 && p.y == 0.0);
        assert!((p.heading_rad - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn a_single_waypoint_holds_the_mover() {
        let mut m = mover(vec![[1.5, 2.5]], PathMode::Loop);
        m.speed_mps = 0.0;
        for t in [0.0, 1.0, -7.0, 1e6] {
            let p = m.pose_at(t);
            assert_eq!((p.x, p.y, p.heading_rad), (1.5, 2.5, 0.0));
        }
    }
}
