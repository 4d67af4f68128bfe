//! Weight sweeps: the original planner at every fixed (β, γ) of a grid on one map, and the
//! improved planner's own weights over its run on the same map, to draw across them.

use std::sync::atomic::AtomicBool;

use rayon::prelude::*;

use super::batch::{batch_items, on_threads, run_batch, ItemResult, OnResult};
use super::configs::NamedConfig;
use super::shard::Shard;
use super::shared_sweep::shared_sweep;
use crate::field::DistanceField;
use crate::fuzzy::FuzzySystem;
use crate::map::Map;
use crate::params::Params;
use crate::preset::PlannerKind;
use crate::run::{Metrics, Run};

/// `LO:HI:STEP`: the values LO, LO + STEP, … up to HI (inclusive, to rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// First value.
    pub lo: f64,
    /// Last value (included when a whole number of steps from `lo`).
    pub hi: f64,
    /// Distance between values, > 0.
    pub step: f64,
}

/// At most this many values per axis (a sweep of 1000 × 1000 runs is already days).
pub const MAX_AXIS_VALUES: usize = 1000;

impl Axis {
    /// The paper's range for β and γ, 0 to 2 in steps of 0.1 (21 values).
    pub const PAPER: Axis = Axis {
        lo: 0.0,
        hi: 2.0,
        step: 0.1,
    };

    /// Parses `LO:HI:STEP` (weights are never negative).
    pub fn parse(text: &str) -> Result<Axis, String> {
        let parts: Vec<&str> = text.split(':').collect();
        let [lo, hi, step] = parts[..] else {
            return Err(format!("expected LO:HI:STEP (e.g. 0:2:0.1), got {text:?}"));
        };
        let number = |part: &str, what: &str| -> Result<f64, String> {
            let value: f64 = part
                .trim()
                .parse()
                .map_err(|_| format!("{what} {part:?} in {text:?} is not a number"))?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(format!("{what} in {text:?} is not finite"))
            }
        };
        let axis = Axis {
            lo: number(lo, "LO")?,
            hi: number(hi, "HI")?,
            step: number(step, "STEP")?,
        };
        if axis.lo < 0.0 || axis.hi < axis.lo {
            return Err(format!("expected 0 <= LO <= HI in {text:?}"));
        }
        if axis.step <= 0.0 {
            return Err(format!("STEP must be greater than 0 in {text:?}"));
        }
        if axis.count() > MAX_AXIS_VALUES {
            return Err(format!(
                "{text:?} has {} values, more than {MAX_AXIS_VALUES}",
                axis.count()
            ));
        }
        Ok(axis)
    }

    /// How many values.
    pub fn count(&self) -> usize {
        let steps = ((self.hi - self.lo) / self.step + 1e-9).floor();
        if steps.is_finite() && steps >= 0.0 {
            (steps as usize).saturating_add(1)
        } else {
            1
        }
    }

    /// The values, each rounded to 1e-9 so that 0.1 · 3 is 0.3 (the weight a user types).
    pub fn values(&self) -> Vec<f64> {
        (0..self.count())
            .map(|i| ((self.lo + i as f64 * self.step) * 1e9).round() / 1e9)
            .collect()
    }
}

/// The (β, γ) pairs of a sweep, γ-major: pair `ig · betas.len() + ib` is
/// `(betas[ib], gammas[ig])`, so a picture's rows are the γ values.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepGrid {
    /// The β values (columns).
    pub betas: Vec<f64>,
    /// The γ values (rows).
    pub gammas: Vec<f64>,
}

impl SweepGrid {
    /// The grid of two axes.
    pub fn new(beta: Axis, gamma: Axis) -> SweepGrid {
        SweepGrid {
            betas: beta.values(),
            gammas: gamma.values(),
        }
    }

    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.betas.len() * self.gammas.len()
    }

    /// Whether the grid has no pair.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Pair `i` as (β, γ).
    pub fn pair(&self, i: usize) -> (f64, f64) {
        let nb = self.betas.len();
        (self.betas[i % nb], self.gammas[i / nb])
    }

    /// The configurations of the grid's pairs: the original planner of `base` (its
    /// improvements off) with each fixed (β, γ).
    pub fn configs(&self, base: &Params) -> Vec<NamedConfig> {
        (0..self.len())
            .map(|i| {
                let (beta, gamma) = self.pair(i);
                NamedConfig {
                    name: format!("b={beta} g={gamma}"),
                    kind: PlannerKind::Original,
                    fixed_beta_gamma: Some((beta, gamma)),
                    params: Params {
                        beta,
                        gamma,
                        improvements: crate::params::Improvements::NONE,
                        ..base.clone()
                    },
                }
            })
            .collect()
    }
}

/// Runs every pair of `grid` on every map of `maps` (map-major: map `m`'s results are
/// `[m · grid.len() .. (m + 1) · grid.len()]`) on `threads` threads (0: all cores), sharing
/// the work of pairs that are still in the same state ([`shared_sweep`]); `None` when
/// cancelled; `on_result(i, result)` as result `i` is known. Guided runs and maps with
/// movers, whose cycles depend on more than the state, run pair by pair.
pub fn run_sweep(
    maps: &[Map],
    base: &Params,
    grid: &SweepGrid,
    threads: usize,
    on_result: &OnResult<'_>,
    cancel: &AtomicBool,
) -> Option<Vec<ItemResult>> {
    let configs = grid.configs(base);
    // Guided cycles and cycles among movers depend on more than the state: such sweeps
    // run pair by pair.
    if base.guided || maps.iter().any(|map| !map.movers.is_empty()) {
        let items = batch_items(maps.len(), configs.len(), Shard::ALL);
        let load = |i: usize| Ok(maps[i].clone());
        return run_batch(&items, &configs, threads, &load, on_result, cancel);
    }
    let pairs: Vec<(f64, f64)> = (0..grid.len()).map(|i| grid.pair(i)).collect();
    let params = &configs.first()?.params;
    let work = || -> Option<Vec<Vec<ItemResult>>> {
        maps.par_iter()
            .enumerate()
            .map(|(m, map)| {
                let field = DistanceField::new(&map.grid);
                shared_sweep(
                    map,
                    &field,
                    params,
                    &pairs,
                    m * pairs.len(),
                    on_result,
                    cancel,
                )
            })
            .collect()
    };
    let results = on_threads(threads, work)?;
    Some(results.into_iter().flatten().collect())
}

/// The improved planner's run on `map` with `base`'s other parameters (all improvements on):
/// its metrics and its (β, γ) at each cycle.
pub fn fuzzy_weight_path(map: &Map, base: &Params) -> Result<(Metrics, Vec<(f64, f64)>), String> {
    let params = Params {
        improvements: crate::params::Improvements::ALL,
        ..base.clone()
    };
    let mut run =
        Run::new(map, params, FuzzySystem::paper()).map_err(|error| format!("invalid {error}"))?;
    let metrics = run.run_to_end();
    let path = run
        .trace()
        .iter()
        .map(|record| (record.weights.beta, record.weights.gamma))
        .collect();
    Ok((metrics, path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_give_the_typed_values() {
        let axis = Axis::parse("0:2:0.1").unwrap();
        assert_eq!(axis, Axis::PAPER);
        let values = axis.values();
        assert_eq!(values.len(), 21);
        assert_eq!(values[3], 0.3);
        assert_eq!(values[20], 2.0);
        assert_eq!(Axis::parse("0.5:0.5:1").unwrap().values(), vec![0.5]);
        assert_eq!(
            Axis::parse("0:1:0.3").unwrap().values(),
            vec![0.0, 0.3, 0.6, 0.9]
        );
        for bad in [
            "0:2",
            "2:0:0.1",
            "-1:1:0.5",
            "0:1:0",
            "0:1:x",
            "0:1e9:0.001",
        ] {
            assert!(Axis::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn pairs_are_gamma_major_and_configs_are_the_original_planner() {
        let grid = SweepGrid::new(
            Axis::parse("0:1:0.5").unwrap(),
            Axis::parse("1:2:1").unwrap(),
        );
        assert_eq!(grid.len(), 6);
        assert_eq!(grid.pair(0), (0.0, 1.0));
        assert_eq!(grid.pair(4), (0.5, 2.0));
        let configs = grid.configs(&Params::paper_improved());
        assert_eq!(configs[4].params, Params::paper_original(0.5, 2.0));
    }
}
