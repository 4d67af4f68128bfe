//! The per-cycle trace as CSV (`run --log`; the app's timeline export uses the same writer).
//!
//! One header row, then one row per control cycle. Numbers are written with Rust's shortest
//! round-trip formatting, so parsing a cell gives back the exact `f64` of the trace.

use std::io::{self, Write};

use dwa_planner::CycleRecord;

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

/// Writes `trace` as CSV: header row, one row per cycle.
///
/// The number of rule columns is the largest number of rule strengths of any cycle (9 with the
/// paper's rules; 0 when fuzzy weights are off); shorter rows leave those cells empty.
pub fn write_trace_csv<W: Write>(writer: &mut W, trace: &[CycleRecord]) -> io::Result<()> {
    let rule_count = trace
        .iter()
        .map(|record| record.rule_strengths.len())
        .max()
        .unwrap_or(0);
    let mut header: Vec<String> = HEAD_COLUMNS.iter().map(|name| name.to_string()).collect();
    header.extend((1..=rule_count).map(|index| format!("rule_{index}")));
    header.extend(TAIL_COLUMNS.iter().map(|name| name.to_string()));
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
        writeln!(writer, "{}", row.join(","))?;
    }
    Ok(())
}
