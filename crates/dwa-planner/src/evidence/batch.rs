//! Many runs at once: every map under every configuration, on a pool of threads.
//!
//! Work is split by map: a map is read once, its distance field built once, and its
//! configurations then run in parallel with the other maps'. Every run is deterministic and
//! its result lands at its own position, so the results do not depend on the thread count.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::configs::NamedConfig;
use super::shard::Shard;
use crate::field::DistanceField;
use crate::fuzzy::FuzzySystem;
use crate::map::Map;
use crate::run::{Metrics, Run};

/// One run of a batch: a map and a configuration, by their positions in their lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BatchItem {
    /// Position in the list of maps.
    pub map: usize,
    /// Position in the list of configurations.
    pub config: usize,
}

/// The runs of a batch in their order (map by map, each map's configurations in order), or
/// the `shard`'s slice of them.
pub fn batch_items(maps: usize, configs: usize, shard: Shard) -> Vec<BatchItem> {
    let range = shard.range(maps * configs);
    range
        .map(|i| BatchItem {
            map: i / configs,
            config: i % configs,
        })
        .collect()
}

/// What one run gave: its final metrics, or why it could not run (the map could not be read,
/// or the parameters do not fit it).
pub type ItemResult = Result<Metrics, String>;

/// Called with each finished item's position and result.
pub type OnResult<'a> = dyn Fn(usize, &ItemResult) + Sync + 'a;

/// Runs `items` on `threads` threads (0: all cores). `load_map(i)` reads map `i` (called once
/// per map that has items). `on_result(i, result)` is called once per finished item `i` (its
/// position in `items`), from any thread, as soon as it is known (for progress bars and
/// results shown as they come). Results are in the order of `items`.
///
/// `cancel` stops the batch early: items not yet started are left out and `None` is
/// returned.
pub fn run_batch(
    items: &[BatchItem],
    configs: &[NamedConfig],
    threads: usize,
    load_map: &(dyn Fn(usize) -> Result<Map, String> + Sync),
    on_result: &OnResult<'_>,
    cancel: &AtomicBool,
) -> Option<Vec<ItemResult>> {
    // Consecutive items of one map form a group; each group loads its map once.
    let mut groups: Vec<(usize, &[BatchItem])> = Vec::new();
    let mut rest = items;
    let mut offset = 0;
    while let Some(first) = rest.first() {
        let len = rest.iter().take_while(|item| item.map == first.map).count();
        let (group, tail) = rest.split_at(len);
        groups.push((offset, group));
        offset += len;
        rest = tail;
    }
    let work = || -> Vec<Vec<ItemResult>> {
        groups
            .par_iter()
            .map(|&(offset, group)| run_group(offset, group, configs, load_map, on_result, cancel))
            .collect()
    };
    let results = on_threads(threads, work);
    if cancel.load(Ordering::Relaxed) {
        return None;
    }
    Some(results.into_iter().flatten().collect())
}

/// Runs `work` on a pool of `threads` threads (0: all cores); should no new pool start, on
/// rayon's global one.
pub(super) fn on_threads<R: Send>(threads: usize, work: impl FnOnce() -> R + Send) -> R {
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(work),
        Err(_) => work(),
    }
}

/// The runs of one map, items `offset..` of the batch.
fn run_group(
    offset: usize,
    group: &[BatchItem],
    configs: &[NamedConfig],
    load_map: &(dyn Fn(usize) -> Result<Map, String> + Sync),
    on_result: &OnResult<'_>,
    cancel: &AtomicBool,
) -> Vec<ItemResult> {
    let Some(first) = group.first() else {
        return Vec::new();
    };
    if cancel.load(Ordering::Relaxed) {
        return Vec::new();
    }
    let map = match load_map(first.map) {
        Ok(map) => map,
        Err(message) => {
            let failed = Err(message);
            (0..group.len()).for_each(|i| on_result(offset + i, &failed));
            return vec![failed; group.len()];
        }
    };
    let field = DistanceField::new(&map.grid);
    let fuzzy = FuzzySystem::paper();
    group
        .par_iter()
        .enumerate()
        .map(|(i, item)| {
            if cancel.load(Ordering::Relaxed) {
                return Err("cancelled".to_string());
            }
            let config = &configs[item.config];
            let result = run_one(&map, &field, config, &fuzzy, cancel);
            on_result(offset + i, &result);
            result
        })
        .collect()
}

/// One run to its end (or until `cancel`).
pub fn run_one(
    map: &Map,
    field: &DistanceField,
    config: &NamedConfig,
    fuzzy: &FuzzySystem,
    cancel: &AtomicBool,
) -> ItemResult {
    let mut run = Run::with_world_field(
        map.grid.clone(),
        field.clone(),
        map.start,
        map.goal,
        config.params.clone(),
        fuzzy.clone(),
    )
    .map_err(|error| format!("invalid {error}"))?;
    run.set_movers(map.movers.clone())
        .map_err(|error| format!("invalid {error}"))?;
    run.set_record_trace(false);
    // Checking the flag every cycle costs nothing next to a cycle, and lets a long run stop.
    while run.step().is_none() {
        if cancel.load(Ordering::Relaxed) {
            return Err("cancelled".to_string());
        }
    }
    Ok(run.metrics())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_are_map_major_and_shards_concatenate_to_the_whole() {
        let all = batch_items(3, 2, Shard::ALL);
        assert_eq!(all.len(), 6);
        assert_eq!(all[1], BatchItem { map: 0, config: 1 });
        assert_eq!(all[2], BatchItem { map: 1, config: 0 });
        let mut joined = Vec::new();
        for index in 1..=4 {
            joined.extend(batch_items(3, 2, Shard { index, count: 4 }));
        }
        assert_eq!(joined, all);
    }
}
