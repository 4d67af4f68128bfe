//! # dwa-planner
//!
//! The Dynamic Window Approach of Fox et al. and the improved, fuzzy-weighted DWA of
//! "A Local Path Planning Algorithm for Robots Based on Improved DWA", as pure data in, data
//! out. Units and every choice the paper leaves open follow the project's SPEC.
//!
//! Architecture invariant: this crate knows nothing of GPUs, windows or UI.

pub mod bench;
mod cell_buffer;
pub mod cost;
pub mod experiment;
pub mod field;
pub mod footprint;
pub mod formats;
pub mod fuzzy;
pub mod grid;
pub mod guide;
pub mod map;
pub mod naive;
pub mod params;
pub mod planner;
pub mod robot;
pub mod run;
pub mod window;

pub use cost::Weights;
pub use experiment::{experiment, try_experiment, ExperimentRow, PAPER_PAIRS};
pub use field::DistanceField;
pub use footprint::{Footprint, FootprintShape};
pub use fuzzy::{
    FuzzyController, FuzzyError, FuzzyOutput, FuzzyRule, FuzzySet, FuzzySystem, FuzzyVariable,
    OutputId, VarId,
};
pub use grid::{CellRect, Grid};
pub use map::{
    builtin_map1, load_map, map_to_ron_string, parse_map_ron, save_map, validate_map, Map, MapError,
};
pub use params::{Improvements, Normalization, ParamError, Params};
pub use planner::{Candidate, CycleRecord, Decision, Guidance, PlanRequest, Planner};
pub use robot::{Pose, Twist};
pub use run::{Metrics, Outcome, Run};
pub use window::Window;
