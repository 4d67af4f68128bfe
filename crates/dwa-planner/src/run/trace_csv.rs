//! The per-cycle trace as CSV: the one writer behind the command line's `run --log` and the
//! app's timeline export, and [`csv_field`], the quoting every CSV the tools write shares.
//!
//! One header row, then one row per control cycle. Numbers are written with Rust's shortest
//! round-trip formatting, so parsing a cell gives back the exact `f64` of the trace.

use std::io::{self, Write};

use crate::planner::CycleRecord;

/// One CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The first columns, in order; `rule_1` … `rule_N` (fuzzy rule strengths) follow them, then
/// [`TAIL_COLUMNS`].
pub const HEAD_COLUMNS: [&str; 14] = [
    "cycle",
    "time_s",
    "x_m",
    "y_m",
    "heading_rad",
    "v_mps",
    "omega_radps",
    "clearance_m",
    "d_o_m",
    "d_g_m",
    "alpha",
    "beta",
    "gamma",
    "theta",
];

/// The columns after the rule strengths.
pub const TAIL_COLUMNS: [&str; 3] = ["candidate_count", "admissible_count", "braked"];

/// The columns of a guided run, after [`TAIL_COLUMNS`] (only when some cycle was guided).
pub const GUIDE_COLUMNS: [&str; 5] = [
    "local_goal_x_m",
    "local_goal_y_m",
    "path_to_go_m",
    "recovery",
    "replanned",
];

/// The columns of mover `N` (1-based), after the guided columns (only on maps with movers):
/// its true pose at the start of the cycle, and whether the planner knew it in that cycle.
pub const MOVER_COLUMNS: [&str; 4] = ["x_m", "y_m", "heading_rad", "seen"];

/// Writes `trace` as CSV: header row, one row per cycle.
///
/// The number of rule columns is the largest number of rule strengths of any cycle (9 with the
/// paper's rules; 0 when fuzzy weights are off); shorter rows leave those cells empty. On a
/// map with movers, each mover adds the columns `mover_N_x_m`, `mover_N_y_m`,
/// `mover_N_heading_rad` and `mover_N_seen` ([`MOVER_COLUMNS`]).
pub fn write_trace_csv<W: Write>(writer: &mut W, trace: &[CycleRecord]) -> io::Result<()> {
    let rule_count = trace
        .iter()
        .map(|record| record.rule_strengths.len())
        .max()
        .unwrap_or(0);
    let mut header: Vec<String> = HEAD_COLUMNS.iter().map(|name| name.to_string()).collect();
    header.extend((1..=rule_count).map(|index| format!("rule_{index}")));
    header.extend(TAIL_COLUMNS.iter().map(|name| name.to_string()));
    let guided = trace.iter().any(|record| record.guide.is_some());
    if guided {
        header.extend(GUIDE_COLUMNS.iter().map(|name| name.to_string()));
    }
    let mover_count = trace
        .iter()
        .map(|record| record.movers.len())
        .max()
        .unwrap_or(0);
    for index in 1..=mover_count {
        header.extend(
            MOVER_COLUMNS
                .iter()
                .map(|name| format!("mover_{index}_{name}")),
        );
    }
    writeln!(writer, "{}", header.join(","))?;

    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for (cycle, record) in trace.iter().enumerate() {
        row.clear();
        row.push(cycle.to_string());
        for value in [
            record.time_s,
            record.pose.x,
            record.pose.y,
            record.pose.heading_rad,
            record.twist.v_mps,
            record.twist.omega_radps,
            record.clearance_m,
            record.d_o_m,
            record.d_g_m,
            record.weights.alpha,
            record.weights.beta,
            record.weights.gamma,
            record.weights.theta,
        ] {
            row.push(value.to_string());
        }
        for index in 0..rule_count {
            row.push(
                record
                    .rule_strengths
                    .get(index)
                    .map_or_else(String::new, f64::to_string),
            );
        }
        row.push(record.candidate_count.to_string());
        row.push(record.admissible_count.to_string());
        row.push(record.braked.to_string());
        if guided {
            match &record.guide {
                Some(guide) => {
                    row.push(guide.local_goal[0].to_string());
                    row.push(guide.local_goal[1].to_string());
                    row.push(guide.path_to_go_m.to_string());
                    row.push(guide.recovery.as_str().to_string());
                    row.push(guide.replanned.to_string());
                }
                None => row.extend(std::iter::repeat_n(String::new(), GUIDE_COLUMNS.len())),
            }
        }
        for index in 0..mover_count {
            match record.movers.get(index) {
                Some(pose) => {
                    row.push(pose.x.to_string());
                    row.push(pose.y.to_string());
                    row.push(pose.heading_rad.to_string());
                    let seen = record.mover_view.iter().any(|m| m.index == index);
                    row.push(seen.to_string());
                }
                None => row.extend(std::iter::repeat_n(String::new(), MOVER_COLUMNS.len())),
            }
        }
        writeln!(writer, "{}", row.join(","))?;
    }
    Ok(())
}

/// [`write_trace_csv`] into a string.
pub fn trace_csv_string(trace: &[CycleRecord]) -> String {
    let mut bytes = Vec::new();
    // Writing into a `Vec` cannot fail.
    let _ = write_trace_csv(&mut bytes, trace);
    String::from_utf8(bytes).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        assert_eq!(csv_field("maps/a.ron"), "maps/a.ron");
        assert_eq!(csv_field("fixed 1,2"), "\"fixed 1,2\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("two\nlines"), "\"two\nlines\"");
    }
    use crate::cost::Weights;
    use crate::params::Params;
    use crate::robot::{Pose, Twist};
    use crate::window::Window;

    fn record(rule_strengths: Vec<f64>) -> CycleRecord {
        CycleRecord {
            guide: None,
            movers: Vec::new(),
            mover_view: Vec::new(),
            time_s: 0.1,
            pose: Pose::new(1.0, 2.5, -0.25),
            twist: Twist::new(0.5, 0.125),
            clearance_m: 0.75,
            d_o_m: 0.75,
            d_g_m: 10.0,
            weights: Weights {
                alpha: 0.05,
                beta: 0.2,
                gamma: 0.1,
                theta: 0.0,
            },
            scale: Default::default(),
            rule_strengths,
            window: Window::new(Twist::default(), &Params::default()),
            candidate_count: 95,
            admissible_count: 60,
            braked: false,
            chosen_index: Some(3),
            candidates: None,
        }
    }

    #[test]
    fn the_header_and_rows_keep_their_format() {
        let csv = trace_csv_string(&[record(vec![0.5, 1.0]), record(Vec::new())]);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines,
            [
                "cycle,time_s,x_m,y_m,heading_rad,v_mps,omega_radps,clearance_m,d_o_m,d_g_m,alpha,beta,gamma,theta,rule_1,rule_2,candidate_count,admissible_count,braked",
                "0,0.1,1,2.5,-0.25,0.5,0.125,0.75,0.75,10,0.05,0.2,0.1,0,0.5,1,95,60,false",
                "1,0.1,1,2.5,-0.25,0.5,0.125,0.75,0.75,10,0.05,0.2,0.1,0,,,95,60,false",
            ]
        );
        assert!(csv.ends_with('\n'));
    }

    #[test]
    fn an_empty_trace_is_the_header_without_rule_columns() {
        assert_eq!(
            trace_csv_string(&[]),
            "cycle,time_s,x_m,y_m,heading_rad,v_mps,omega_radps,clearance_m,d_o_m,d_g_m,alpha,beta,gamma,theta,candidate_count,admissible_count,braked\n"
        );
    }
}
