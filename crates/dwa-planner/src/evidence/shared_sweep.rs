//! A weight sweep that shares work between pairs.
//!
//! Every pair of a sweep starts from the same state, and a cycle's window, rollouts and
//! terms do not depend on the weights: only the final scoring does. So the pairs are
//! followed as groups that are still in the same state: each cycle is evaluated once per
//! group, every pair of the group picks its candidate from that one evaluation, and the
//! group splits where pairs pick differently (each part continuing from a copy of the run).
//! A pair's result is the one its own run would give, bit for bit: it executes the same
//! commands from the same states.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use super::batch::{ItemResult, OnResult};
use crate::field::DistanceField;
use crate::fuzzy::FuzzySystem;
use crate::map::Map;
use crate::params::Params;
use crate::run::Run;

/// What every group of one sweep shares.
struct Shared<'a> {
    pairs: &'a [(f64, f64)],
    results: Mutex<Vec<Option<ItemResult>>>,
    /// Position of this map's first pair in the whole sweep (for `on_result`).
    offset: usize,
    on_result: &'a OnResult<'a>,
    cancel: &'a AtomicBool,
}

impl Shared<'_> {
    fn finish(&self, members: &[usize], result: ItemResult) {
        if let Ok(mut results) = self.results.lock() {
            for &m in members {
                results[m] = Some(result.clone());
            }
        }
        for &m in members {
            (self.on_result)(self.offset + m, &result);
        }
    }
}

/// The results of `params` (fixed weights, no guidance) with each `(β, γ)` of `pairs` on
/// `map`, in the order of `pairs`, computed on the current rayon pool; `None` when
/// cancelled. `on_result(offset + i, result)` is called as pair `i` finishes.
pub fn shared_sweep(
    map: &Map,
    field: &DistanceField,
    params: &Params,
    pairs: &[(f64, f64)],
    offset: usize,
    on_result: &OnResult<'_>,
    cancel: &AtomicBool,
) -> Option<Vec<ItemResult>> {
    let Some(&(beta, gamma)) = pairs.first() else {
        return Some(Vec::new());
    };
    let first = Params {
        beta,
        gamma,
        ..params.clone()
    };
    let start = Run::with_world_field(
        map.grid.clone(),
        field.clone(),
        map.start,
        map.goal,
        first,
        FuzzySystem::paper(),
    );
    let mut run = match start.and_then(|mut run| run.set_movers(map.movers.clone()).map(|()| run)) {
        Ok(run) => run,
        Err(error) => {
            let failed = Err(format!("invalid {error}"));
            (0..pairs.len()).for_each(|i| on_result(offset + i, &failed));
            return Some(vec![failed; pairs.len()]);
        }
    };
    run.set_reuse_evaluation(true);
    // Only the metrics are wanted; copies made where the group splits stay small too.
    run.set_record_trace(false);
    let shared = Shared {
        pairs,
        results: Mutex::new(vec![None; pairs.len()]),
        offset,
        on_result,
        cancel,
    };
    let members: Vec<usize> = (0..pairs.len()).collect();
    rayon::scope(|scope| follow(scope, run, members, &shared));
    if cancel.load(Ordering::Relaxed) {
        return None;
    }
    let results = shared.results.into_inner().ok()?;
    results.into_iter().collect()
}

/// Runs the group `members`, all in the state of `run`, to the end, splitting it where its
/// pairs choose differently; the parts after a split run as tasks of `scope`.
fn follow<'s>(
    scope: &rayon::Scope<'s>,
    mut run: Run,
    mut members: Vec<usize>,
    shared: &'s Shared<'s>,
) {
    let mut pairs = Vec::new();
    let mut choices = Vec::new();
    loop {
        if shared.cancel.load(Ordering::Relaxed) {
            return;
        }
        if run.outcome().is_some() {
            shared.finish(&members, Ok(run.metrics()));
            return;
        }
        if members.len() > 1 {
            pairs.clear();
            pairs.extend(members.iter().map(|&m| shared.pairs[m]));
            // Where this cycle cannot be shared (the run ends at its start, or the cycle
            // depends on more than the state), every pair goes on alone.
            let parts = if run.next_choices(&pairs, &mut choices) {
                split_by_choice(&members, &choices)
            } else {
                members.iter().map(|&m| vec![m]).collect()
            };
            let mut parts = parts.into_iter();
            members = parts.next().unwrap_or_default();
            for part in parts {
                let mut copy = run.clone();
                let (b, g) = shared.pairs[part[0]];
                copy.set_fixed_weights(b, g);
                scope.spawn(move |scope| follow(scope, copy, part, shared));
            }
        }
        // The group moves on together, under the weights of any of its pairs.
        let (beta, gamma) = shared.pairs[members[0]];
        run.set_fixed_weights(beta, gamma);
        run.step();
    }
}

/// The members grouped by the candidate they chose, the groups in the order of their first
/// member.
fn split_by_choice(members: &[usize], choices: &[Option<usize>]) -> Vec<Vec<usize>> {
    let mut parts: Vec<(Option<usize>, Vec<usize>)> = Vec::new();
    for (&member, &choice) in members.iter().zip(choices) {
        match parts.iter_mut().find(|(c, _)| *c == choice) {
            Some((_, part)) => part.push(member),
            None => parts.push((choice, vec![member])),
        }
    }
    parts.into_iter().map(|(_, part)| part).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_split_by_choice_in_order_of_first_appearance() {
        let parts = split_by_choice(&[4, 5, 6, 7], &[Some(2), None, Some(2), Some(9)]);
        assert_eq!(parts, vec![vec![4, 6], vec![5], vec![7]]);
    }
}
