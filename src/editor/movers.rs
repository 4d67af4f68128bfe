//! The Movers tool: click on the map to place a mover, click again to give it waypoints,
//! drag a waypoint to move it; its shape, speed, mode and phase are set in the tools panel.
//! Every change is one [`Edit::Movers`], so it undoes like any other edit.

use dwa_planner::{Mover, MoverShape, PathMode};

use super::history::Edit;
use super::Map;

/// A new mover: a disc of a person's size.
pub const NEW_SHAPE: MoverShape = MoverShape::Disc { radius_m: 0.3 };
/// The speed a mover gets with its second waypoint (a walking pace).
pub const DEFAULT_SPEED_MPS: f64 = 0.5;
/// A press this close to a waypoint (metres) picks it up instead of adding one.
pub const PICK_RADIUS_M: f64 = 0.3;

/// A mover standing at `at`: one waypoint and no speed (a single waypoint cannot move).
pub fn new_mover(at: [f64; 2]) -> Mover {
    Mover {
        shape: NEW_SHAPE,
        path: vec![at],
        speed_mps: 0.0,
        mode: PathMode::PingPong,
        phase_s: 0.0,
    }
}

/// The waypoint nearest `at` within [`PICK_RADIUS_M`]: (mover, waypoint), the selected
/// mover's first.
pub fn waypoint_near(map: &Map, selected: Option<usize>, at: [f64; 2]) -> Option<(usize, usize)> {
    let mut best: Option<((usize, usize), f64)> = None;
    for (m, mover) in map.movers.iter().enumerate() {
        for (w, p) in mover.path.iter().enumerate() {
            let mut d = (p[0] - at[0]).hypot(p[1] - at[1]);
            if Some(m) == selected {
                // Ties go to the mover being edited.
                d -= 1e-6;
            }
            if d <= PICK_RADIUS_M && best.is_none_or(|(_, b)| d < b) {
                best = Some(((m, w), d));
            }
        }
    }
    best.map(|(pick, _)| pick)
}

/// `movers` with waypoint `at` appended to mover `index`; a mover that could not move gets
/// [`DEFAULT_SPEED_MPS`] with its second waypoint.
pub fn with_waypoint(movers: &[Mover], index: usize, at: [f64; 2]) -> Vec<Mover> {
    let mut out = movers.to_vec();
    if let Some(mover) = out.get_mut(index) {
        mover.path.push(at);
        if mover.path.len() == 2 && mover.speed_mps == 0.0 {
            mover.speed_mps = DEFAULT_SPEED_MPS;
        }
    }
    out
}

/// The edit from `was` to the map's movers now (`None` when nothing changed).
pub fn movers_edit(was: Vec<Mover>, map: &Map) -> Option<Edit> {
    (was != map.movers).then(|| Edit::Movers {
        was,
        now: map.movers.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_waypoint_starts_a_standing_mover_walking() {
        let movers = vec![new_mover([1.0, 1.0])];
        assert!(movers[0].validate().is_ok());
        let two = with_waypoint(&movers, 0, [3.0, 1.0]);
        assert_eq!(two[0].path, vec![[1.0, 1.0], [3.0, 1.0]]);
        assert_eq!(two[0].speed_mps, DEFAULT_SPEED_MPS);
        assert!(two[0].validate().is_ok());
        let mut fast = two.clone();
        fast[0].speed_mps = 1.2;
        let three = with_waypoint(&fast, 0, [3.0, 3.0]);
        assert_eq!(three[0].speed_mps, 1.2, "a third waypoint keeps the speed");
    }

    #[test]
    fn waypoints_are_picked_within_the_radius_selected_mover_first() {
        let mut map = crate::app::state::default_map();
        map.movers = vec![new_mover([2.0, 2.0]), new_mover([2.1, 2.0])];
        assert_eq!(waypoint_near(&map, None, [2.04, 2.0]), Some((0, 0)));
        assert_eq!(waypoint_near(&map, None, [2.08, 2.0]), Some((1, 0)));
        assert_eq!(waypoint_near(&map, Some(1), [2.05, 2.0]), Some((1, 0)));
        assert_eq!(waypoint_near(&map, None, [5.0, 5.0]), None);
    }
}
