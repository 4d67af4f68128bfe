//! Evidence at scale: batches of runs over many maps and configurations, their summaries
//! with confidence intervals, and sweeps of the fixed weights.

pub mod batch;
pub mod configs;
pub mod shard;
pub mod shared_sweep;
pub mod summary;
pub mod sweep;
pub mod wilson;
