//! The movers part of `dwa-studio soak`: random movers on the random maps, and crossing
//! scenarios with an escape.
//!
//! On every random map of the soak, a copy with 1–4 random movers (discs and rectangles,
//! paths of 1–4 waypoints, loops and back-and-forth, speeds 0–0.8 m/s, random phases) is
//! written as RON and read back with the real parser, then run by the improved planner in
//! static and in predict mode with candidate capture on. Per cycle:
//!
//! - every cycle passes the soak's planner checks (window, best admissible choice, counts);
//! - each mover's recorded pose equals its path formula, recomputed here independently (the
//!   path unrolled into one closed list of segments, walked lap by lap), within 1e-9 m;
//! - nothing is NaN (mover poses, what the planner saw, the mover clearance);
//! - every fifth map: the same run again gives the same trace (determinism).
//!
//! **Escape scenarios.** On an open map (no obstacle within 5 m of the scene), the robot
//! starts at rest 10 m from its goal, facing it. One disc mover (radius 0.2–0.4 m) walks a
//! straight line at constant velocity (0.2–0.6 m/s; its path is long enough that it never
//! turns during the run) across the robot's straight path to the goal, 3–8 m ahead, at
//! 50–130° to it, reaching that crossing at a random time of 0–20 s. Its line passes at least
//! 1 m plus both radii from the start, so an escape exists: the robot may wait at the start.
//! In predict mode such a run must not end `collided`. (Static mode gets no such promise.)

use std::fmt::Write as _;
use std::panic::{catch_unwind, AssertUnwindSafe};

use dwa_planner::{
    CycleRecord, FuzzySystem, Grid, Mover, MoverPlanning, MoverShape, Outcome, Params, PathMode,
    Pose, Run, Twist,
};
use rayon::prelude::*;

use super::maps::parse_map_ron;
use super::run::start_run;
use super::soak::{check_cycle, random_map_ron, SplitMix64, SOAK_SENSOR_RANGE_M};

/// Metres within which a recorded mover pose must equal the independent recomputation.
const POSE_TOLERANCE_M: f64 = 1e-9;

/// 1–4 random movers for a map of `width_m` × `height_m`, as RON entries.
pub fn random_movers_ron(rng: &mut SplitMix64, width_m: f64, height_m: f64) -> Vec<String> {
    let count = rng.range(1, 4);
    (0..count)
        .map(|_| {
            let shape = if rng.unit() < 0.5 {
                format!("Disc(radius_m: {:?})", 0.1 + 0.3 * rng.unit())
            } else {
                format!(
                    "Rect(length_m: {:?}, width_m: {:?})",
                    0.2 + 0.6 * rng.unit(),
                    0.2 + 0.3 * rng.unit()
                )
            };
            let points = rng.range(1, 4);
            let path: Vec<String> = (0..points)
                .map(|_| format!("({:?}, {:?})", width_m * rng.unit(), height_m * rng.unit()))
                .collect();
            // A single waypoint stands still (speed 0), as the format requires.
            let speed = if points == 1 { 0.0 } else { 0.8 * rng.unit() };
            let mode = if rng.unit() < 0.5 { "Loop" } else { "PingPong" };
            let phase = 30.0 * rng.unit() - 10.0;
            format!(
                "(shape: {shape}, path: [{}], speed_mps: {speed:?}, mode: {mode}, phase_s: {phase:?})",
                path.join(", ")
            )
        })
        .collect()
}

/// `map_ron` (a random map of the soak) with `movers` added before its cells.
pub fn with_movers_ron(map_ron: &str, movers: &[String]) -> String {
    let entries: String = movers.iter().map(|m| format!("        {m},\n")).collect();
    map_ron.replacen(
        "    cells: [",
        &format!("    movers: [\n{entries}    ],\n    cells: ["),
        1,
    )
}

/// The pose of `mover` at `t_s`, computed independently of the planner's closed form: the
/// path is unrolled into one closed list of segments (back and forth: out along the
/// polyline and back along it reversed), whole laps are removed by division, and the rest
/// is walked segment by segment.
pub fn independent_pose(mover: &Mover, t_s: f64) -> Option<[f64; 2]> {
    let points = &mover.path;
    let mut lap: Vec<([f64; 2], [f64; 2])> = Vec::new();
    for w in points.windows(2) {
        lap.push((w[0], w[1]));
    }
    match mover.mode {
        PathMode::Loop => {
            if let (Some(&first), Some(&last)) = (points.first(), points.last()) {
                lap.push((last, first));
            }
        }
        PathMode::PingPong => {
            let back: Vec<_> = lap.iter().rev().map(|&(a, b)| (b, a)).collect();
            lap.extend(back);
        }
    }
    let length = |(a, b): ([f64; 2], [f64; 2])| (b[0] - a[0]).hypot(b[1] - a[1]);
    let total: f64 = lap.iter().map(|&s| length(s)).sum();
    let first = *points.first()?;
    let s = mover.speed_mps * (t_s + mover.phase_s);
    if total == 0.0 || s == 0.0 {
        return Some(first);
    }
    let laps = (s / total).floor();
    let mut rest = s - laps * total;
    for &(a, b) in &lap {
        let l = length((a, b));
        if rest <= l && l > 0.0 {
            let f = rest / l;
            return Some([a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f]);
        }
        rest -= l;
    }
    Some(first)
}

/// Per-cycle mover checks of one record (`movers` are the run's).
pub fn check_mover_cycle(
    cycle: usize,
    record: &CycleRecord,
    movers: &[Mover],
    violations: &mut Vec<String>,
) {
    if record.movers.len() != movers.len() {
        violations.push(format!(
            "cycle {cycle}: {} mover poses recorded for {} movers",
            record.movers.len(),
            movers.len()
        ));
        return;
    }
    for (k, (pose, mover)) in record.movers.iter().zip(movers).enumerate() {
        if pose.x.is_nan() || pose.y.is_nan() || pose.heading_rad.is_nan() {
            violations.push(format!("cycle {cycle}: mover {} pose is NaN", k + 1));
            continue;
        }
        match independent_pose(mover, record.time_s) {
            Some(p) if (p[0] - pose.x).hypot(p[1] - pose.y) <= POSE_TOLERANCE_M => {}
            other => violations.push(format!(
                "cycle {cycle}: mover {} at ({}, {}), its path formula gives {other:?}",
                k + 1,
                pose.x,
                pose.y
            )),
        }
    }
    for seen in &record.mover_view {
        let values = [
            seen.pose.x,
            seen.pose.y,
            seen.pose.heading_rad,
            seen.velocity_mps[0],
            seen.velocity_mps[1],
        ];
        if values.iter().any(|v| v.is_nan()) {
            violations.push(format!(
                "cycle {cycle}: the planner's view of a mover is NaN"
            ));
        }
    }
}

/// Runs `run` to its end with capture on, checking every cycle; returns the outcome.
pub fn drive_movers_run(
    mut run: Run,
    params: &Params,
    violations: &mut Vec<String>,
) -> (Run, Option<Outcome>) {
    run.set_capture_candidates(true);
    let movers = run.movers().to_vec();
    let mut previous = Twist::default();
    let mut checked = 0usize;
    let mut outcome = None;
    while outcome.is_none() && checked <= params.max_steps {
        outcome = run.step();
        while checked < run.trace().len() {
            let record = &run.trace()[checked];
            check_cycle(checked, record, previous, params, violations);
            check_mover_cycle(checked, record, &movers, violations);
            previous = record.twist;
            checked += 1;
        }
        if violations.len() > 50 {
            violations.push("too many violations; run abandoned".to_string());
            break;
        }
    }
    match run.metrics().min_mover_clearance_m {
        Some(c) if !c.is_nan() => {}
        other => violations.push(format!("min_mover_clearance_m is {other:?}")),
    }
    (run, outcome)
}

/// Escape scenario `index` of `seed` (see the module's description): the run, and a line
/// that describes it for a report.
pub fn escape_scenario(seed: u64, index: u64) -> Result<(Run, String), String> {
    let mut rng = SplitMix64::new(seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x00E5_CA9E);
    // 30 x 20 m open map; the scene lies in its middle, more than 5 m from the border.
    let grid = Grid::new(60, 40, 0.5, [0.0, 0.0]);
    let start = Pose::new(8.0, 10.0, 0.0);
    let goal = [18.0, 10.0];
    let radius_m = 0.2 + 0.2 * rng.unit();
    let speed_mps = 0.2 + 0.4 * rng.unit();
    let cross_x = 11.0 + 5.0 * rng.unit();
    let angle = (50.0 + 80.0 * rng.unit()).to_radians() * if rng.unit() < 0.5 { 1.0 } else { -1.0 };
    let arrive_s = 20.0 * rng.unit();
    let direction = [angle.cos(), angle.sin()];
    // The line through (cross_x, 10) along `direction`; its distance from the start.
    let apart = ((start.x - cross_x) * direction[1] - (start.y - 10.0) * direction[0]).abs();
    let needed = 1.0 + radius_m + 0.2;
    if apart < needed {
        return Err(format!(
            "scenario {index}: line {apart:.2} m from the start"
        ));
    }
    // From far back along the line to far beyond: 200 m, never reached in a run.
    let from = [cross_x - 100.0 * direction[0], 10.0 - 100.0 * direction[1]];
    let to = [cross_x + 100.0 * direction[0], 10.0 + 100.0 * direction[1]];
    let mover = Mover {
        shape: MoverShape::Disc { radius_m },
        path: vec![from, to],
        speed_mps,
        mode: PathMode::PingPong,
        // At t = arrive_s the mover is 100 m along: at the crossing.
        phase_s: 100.0 / speed_mps - arrive_s,
    };
    let params = Params {
        movers: MoverPlanning::Predict,
        max_steps: 600,
        ..Params::paper_improved()
    };
    let mut run = Run::from_parts(grid, start, goal, params, FuzzySystem::paper())
        .map_err(|e| e.to_string())?;
    run.set_movers(vec![mover]).map_err(|e| e.to_string())?;
    let label = format!(
        "escape scenario {index}: disc {radius_m:.2} m at {speed_mps:.2} m/s crossing x = {cross_x:.2} at {:.0} deg, t = {arrive_s:.1} s",
        angle.to_degrees()
    );
    Ok((run, label))
}

/// The movers part (see [`super::soak_movers`]): every map with random movers in static and
/// predict mode, and one escape scenario per map. Appends its lines to `report`; returns the
/// number of violations.
pub fn soak_movers_part(
    seed: u64,
    maps: u64,
    max_steps: Option<usize>,
    report: &mut String,
) -> usize {
    use super::soak_movers::{
        drive_movers_run, escape_scenario, random_movers_ron, with_movers_ron,
    };
    use dwa_planner::MoverPlanning;

    let jobs: Vec<(u64, MoverPlanning)> = (0..maps)
        .flat_map(|index| {
            [
                (index, MoverPlanning::Static),
                (index, MoverPlanning::Predict),
            ]
        })
        .collect();
    let results: Vec<(u64, MoverPlanning, Option<Outcome>, Vec<String>)> = jobs
        .into_par_iter()
        .map(|(index, planning)| {
            let mut violations = Vec::new();
            let checked = catch_unwind(AssertUnwindSafe(|| {
                let plain = random_map_ron(seed, index);
                let mut rng = SplitMix64::new(seed ^ index.wrapping_mul(0xA076_1D64_78BD_642F));
                // The map's size from the parsed plain map, for the movers' waypoints.
                let plain_map = parse_map_ron(&plain, "soak.ron").map_err(|e| e.to_string())?;
                let [w, h] = plain_map.grid.max_corner_m();
                let movers = random_movers_ron(&mut rng, w, h);
                let text = with_movers_ron(&plain, &movers);
                let map = parse_map_ron(&text, &format!("soak-movers-{seed}-{index}.ron"))
                    .map_err(|e| format!("generated map with movers refused: {e}"))?;
                let mut params = Params {
                    movers: planning,
                    ..Params::paper_improved()
                };
                if index % 3 == 2 {
                    params.sensor_range_m = Some(SOAK_SENSOR_RANGE_M);
                }
                if let Some(max_steps) = max_steps {
                    params.max_steps = max_steps;
                }
                let fuzzy = FuzzySystem::paper();
                let run =
                    start_run(&map, params.clone(), fuzzy.clone()).map_err(|e| e.to_string())?;
                let mut local = Vec::new();
                let (run, outcome) = drive_movers_run(run, &params, &mut local);
                if index.is_multiple_of(5) {
                    let mut again = start_run(&map, params, fuzzy).map_err(|e| e.to_string())?;
                    let metrics = again.run_to_end();
                    if metrics != run.metrics() || again.trail() != run.trail() {
                        local.push("the same run among movers gave different results".to_string());
                    }
                }
                Ok::<_, String>((outcome, local))
            }));
            let outcome = match checked {
                Ok(Ok((outcome, local))) => {
                    violations.extend(local);
                    outcome
                }
                Ok(Err(error)) => {
                    violations.push(error);
                    None
                }
                Err(_) => {
                    violations.push("panic in a run among movers".to_string());
                    None
                }
            };
            (index, planning, outcome, violations)
        })
        .collect();
    let escapes: Vec<(u64, Option<Outcome>, String, Vec<String>)> = (0..maps)
        .into_par_iter()
        .map(|index| {
            let checked = catch_unwind(AssertUnwindSafe(|| {
                let (run, label) = escape_scenario(seed, index)?;
                let params = run.params().clone();
                let mut local = Vec::new();
                let (_, outcome) = drive_movers_run(run, &params, &mut local);
                if outcome == Some(Outcome::Collided) {
                    local.push(format!(
                        "{label}: predict mode collided although an escape existed"
                    ));
                }
                Ok::<_, String>((outcome, label, local))
            }));
            match checked {
                Ok(Ok((outcome, label, local))) => (index, outcome, label, local),
                Ok(Err(error)) => (index, None, String::new(), vec![error]),
                Err(_) => (
                    index,
                    None,
                    String::new(),
                    vec!["panic in an escape scenario".to_string()],
                ),
            }
        })
        .collect();

    let mut violations = 0;
    for planning in [MoverPlanning::Static, MoverPlanning::Predict] {
        let count = |wanted: Option<Outcome>| {
            results
                .iter()
                .filter(|r| r.1 == planning && r.2 == wanted)
                .count()
        };
        let _ = writeln!(
            report,
            "movers {:<9} reached {:>4}  collided {:>4}  stuck {:>4}  timeout {:>4}  unfinished {:>4}",
            planning.as_str(),
            count(Some(Outcome::Reached)),
            count(Some(Outcome::Collided)),
            count(Some(Outcome::Stuck)),
            count(Some(Outcome::Timeout)),
            count(None),
        );
    }
    let escaped = escapes
        .iter()
        .filter(|e| matches!(e.1, Some(o) if o != Outcome::Collided))
        .count();
    let _ = writeln!(
        report,
        "escape scenarios (predict): {} run, {escaped} without collision",
        escapes.len()
    );
    for (index, planning, _, found) in &results {
        violations += found.len();
        for violation in found.iter().take(5) {
            let _ = writeln!(
                report,
                "  map {index} with movers ({}): {violation}",
                planning.as_str()
            );
        }
    }
    for (index, _, _, found) in &escapes {
        violations += found.len();
        for violation in found.iter().take(5) {
            let _ = writeln!(report, "  escape {index}: {violation}");
        }
    }
    let _ = writeln!(report, "mover violations: {violations}");
    violations
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_independent_pose_agrees_with_the_closed_form() {
        let mut rng = SplitMix64::new(5);
        for _ in 0..200 {
            let movers = random_movers_ron(&mut rng, 10.0, 8.0);
            let text = with_movers_ron(&super::super::soak::random_map_ron(1, 0), &movers);
            let map = dwa_planner::parse_map_ron(&text, "t.ron").expect("random movers parse");
            for mover in &map.movers {
                for k in 0..50 {
                    let t = k as f64 * 0.7;
                    let p = mover.pose_at(t);
                    let q = independent_pose(mover, t).expect("a path");
                    assert!((p.x - q[0]).hypot(p.y - q[1]) < 1e-9, "{mover:?} t {t}");
                }
            }
        }
    }

    #[test]
    fn a_wrong_mover_pose_is_caught() {
        let (run, _) = escape_scenario(1, 0).expect("scenario");
        let mut run = run;
        run.step();
        let mut record = run.trace()[0].clone();
        record.movers[0].x += 0.01;
        let mut violations = Vec::new();
        check_mover_cycle(0, &record, run.movers(), &mut violations);
        assert!(
            violations.iter().any(|v| v.contains("path formula")),
            "{violations:?}"
        );
    }
}
