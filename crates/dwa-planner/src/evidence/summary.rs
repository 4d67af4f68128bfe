//! A batch's results per configuration: how often each outcome happened, the success rate
//! with its 95 % Wilson interval, and the means over the runs that reached the goal.

use serde::Serialize;

use super::batch::{BatchItem, ItemResult};
use super::wilson::wilson_interval;
use crate::run::Outcome;

/// The summary of one configuration.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ConfigSummary {
    /// The configuration's name.
    pub config: String,
    /// Runs that ran (errors excluded).
    pub runs: usize,
    /// Runs that reached the goal.
    pub reached: usize,
    /// Lower end of the 95 % Wilson interval of `reached / runs`.
    pub reached_low: f64,
    /// Upper end of that interval.
    pub reached_high: f64,
    /// Runs that ended in a collision.
    pub collided: usize,
    /// Runs that got stuck.
    pub stuck: usize,
    /// Runs that timed out.
    pub timeout: usize,
    /// Guided runs that found no path.
    pub no_path: usize,
    /// Items that could not run (a map that could not be read).
    pub errors: usize,
    /// Mean steps over reached runs (`None` when none reached).
    pub mean_steps: Option<f64>,
    /// Mean path length over reached runs, metres.
    pub mean_path_length_m: Option<f64>,
    /// Mean of the runs' minimum clearance over reached runs, metres.
    pub mean_min_clearance_m: Option<f64>,
}

/// One summary per configuration, in the order of `names`.
pub fn summarise(
    names: &[String],
    items: &[BatchItem],
    results: &[ItemResult],
) -> Vec<ConfigSummary> {
    let mut out: Vec<ConfigSummary> = names
        .iter()
        .map(|name| ConfigSummary {
            config: name.clone(),
            ..ConfigSummary::default()
        })
        .collect();
    let mut sums = vec![[0.0f64; 3]; names.len()];
    for (item, result) in items.iter().zip(results) {
        let summary = &mut out[item.config];
        let metrics = match result {
            Ok(metrics) => metrics,
            Err(_) => {
                summary.errors += 1;
                continue;
            }
        };
        summary.runs += 1;
        match metrics.outcome {
            Some(Outcome::Reached) => {
                summary.reached += 1;
                let sum = &mut sums[item.config];
                sum[0] += metrics.steps as f64;
                sum[1] += metrics.path_length_m;
                sum[2] += metrics.min_clearance_m;
            }
            Some(Outcome::Collided) => summary.collided += 1,
            Some(Outcome::Stuck) => summary.stuck += 1,
            Some(Outcome::Timeout) | None => summary.timeout += 1,
            Some(Outcome::NoPath) => summary.no_path += 1,
        }
    }
    for (summary, sum) in out.iter_mut().zip(&sums) {
        (summary.reached_low, summary.reached_high) =
            wilson_interval(summary.reached, summary.runs);
        if summary.reached > 0 {
            let n = summary.reached as f64;
            summary.mean_steps = Some(sum[0] / n);
            summary.mean_path_length_m = Some(sum[1] / n);
            summary.mean_min_clearance_m = Some(sum[2] / n);
        }
    }
    out
}

/// The summaries as a text table, one line per configuration.
pub fn summary_table(summaries: &[ConfigSummary]) -> String {
    let width = summaries
        .iter()
        .map(|s| s.config.chars().count())
        .max()
        .unwrap_or(0)
        .max("config".len());
    let mut text = format!(
        "{:<width$}  {:>9}  {:>13}  {:>8}  {:>5}  {:>7}  {:>7}  {:>6}  {:>8}  {:>7}\n",
        "config",
        "reached",
        "95% interval",
        "collided",
        "stuck",
        "timeout",
        "no_path",
        "steps",
        "length_m",
        "clear_m"
    );
    let mean = |value: Option<f64>, places: usize| match value {
        Some(v) => format!("{v:.places$}"),
        None => "-".to_string(),
    };
    for s in summaries {
        text.push_str(&format!(
            "{:<width$}  {:>9}  {:>13}  {:>8}  {:>5}  {:>7}  {:>7}  {:>6}  {:>8}  {:>7}\n",
            s.config,
            format!("{}/{}", s.reached, s.runs),
            format!(
                "{:.1}-{:.1} %",
                100.0 * s.reached_low,
                100.0 * s.reached_high
            ),
            s.collided,
            s.stuck,
            s.timeout,
            s.no_path,
            mean(s.mean_steps, 0),
            mean(s.mean_path_length_m, 2),
            mean(s.mean_min_clearance_m, 3),
        ));
        if s.errors > 0 {
            text.push_str(&format!(
                "{:<width$}  ({} runs not run: their map could not be read)\n",
                "", s.errors
            ));
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::Metrics;

    fn metrics(outcome: Outcome, steps: usize) -> Metrics {
        Metrics {
            outcome: Some(outcome),
            steps,
            time_s: steps as f64 * 0.1,
            path_length_m: steps as f64 * 0.05,
            min_clearance_m: 0.3,
            mean_speed_mps: 0.5,
            mean_abs_dv: 0.0,
            accel_sign_changes_per_100: 0.0,
            total_turn_rad: 0.0,
            recoveries: 0,
            replans: 0,
            min_mover_clearance_m: None,
        }
    }

    #[test]
    fn counts_outcomes_and_means_over_reached_runs_only() {
        let names = vec!["a".to_string(), "b".to_string()];
        let items = [
            BatchItem { map: 0, config: 0 },
            BatchItem { map: 0, config: 1 },
            BatchItem { map: 1, config: 0 },
            BatchItem { map: 1, config: 1 },
            BatchItem { map: 2, config: 0 },
            BatchItem { map: 2, config: 1 },
        ];
        let results = vec![
            Ok(metrics(Outcome::Reached, 100)),
            Ok(metrics(Outcome::Stuck, 900)),
            Ok(metrics(Outcome::Reached, 300)),
            Ok(metrics(Outcome::Collided, 10)),
            Err("m.ron:3: bad".to_string()),
            Err("m.ron:3: bad".to_string()),
        ];
        let out = summarise(&names, &items, &results);
        assert_eq!((out[0].runs, out[0].reached, out[0].errors), (2, 2, 1));
        assert_eq!(out[0].mean_steps, Some(200.0));
        assert_eq!((out[1].reached, out[1].stuck, out[1].collided), (0, 1, 1));
        assert_eq!(out[1].mean_steps, None);
        assert_eq!(
            (out[1].reached_low, out[1].reached_high),
            wilson_interval(0, 2)
        );
        let table = summary_table(&out);
        assert!(table.lines().nth(1).unwrap().contains("2/2"), "{table}");
        assert!(table.contains("could not be read"), "{table}");
    }
}
