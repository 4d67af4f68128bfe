//! # dwa-planner
//!
//! The Dynamic Window Approach of Fox et al. and the improved, fuzzy-weighted DWA of
//! "A Local Path Planning Algorithm for Robots Based on Improved DWA", as pure data in, data
//! out. The paper's figures and tables are reproduced by the tests; what the paper leaves
//! open (units, the footprint, the normalisation) is fixed by [`Params`].
//!
//! # Code map
//! From the bottom layer up; a module uses only modules above it in this list
//! (`crates/dwa-planner/tests/planner/architecture.rs` checks that no two top-level modules import each other):
//!
//! - [`grid`]: the occupancy grid. [`random`]: seeded numbers and random grids.
//! - [`geometry`]: exact point–square, point–border and polygon–square distances.
//! - [`robot`]: pose, twist, the unicycle rollout and the footprint shape.
//! - [`params`], [`cost`], [`window`]: parameters, cost terms, the dynamic window.
//! - [`fuzzy`]: the fuzzy weight controller.
//! - [`field`]: the exact distance field. [`footprint`]: the exact clearance of a polygon.
//! - [`movers`]: moving obstacles: their path kinematics, robot–mover clearance (parry2d),
//!   and what the planner knows of them (sensor range, static or predicted).
//! - [`map`]: a map and its validation. [`io`]: map files (RON, ROS, MovingAI, PNG).
//! - [`generate`]: generated map sets (random blocks, offices, mazes, corridors).
//! - [`naive`]: the slow reference the tests and benchmarks hold the fast paths to.
//! - [`planner`]: one planning cycle. [`run`]: a simulated run, its metrics, the trace CSV and
//!   the paper's experiment.
//! - [`preset`]: which planner, with which fixed weights, as parameters.
//! - [`evidence`]: batches over many maps and configurations, their summaries, weight sweeps.
//! - [`bench`]: the timing figures.
//!
//! Architecture invariant: this crate knows nothing of GPUs, windows or UI.

// The planner's public API is documented. (Not in the workspace lint table: that table
// applies to every package alike; `unsafe_code` is denied there.)
#![warn(missing_docs)]

pub mod bench;
#[allow(unsafe_code)]
mod cell_buffer;
pub mod cost;
pub mod evidence;
pub mod field;
pub mod footprint;
pub mod fuzzy;
pub mod generate;
pub mod geometry;
pub mod grid;
pub mod guide;
pub mod io;
pub mod map;
pub mod movers;
pub mod naive;
pub mod params;
pub mod planner;
pub mod preset;
pub mod random;
pub mod robot;
pub mod run;
pub mod window;

/// The map file formats under their earlier name: [`io`].
pub use io as formats;
/// The paper's experiment, also at the crate root: [`run::experiment`].
pub use run::experiment;

pub use cost::Weights;
pub use experiment::{try_experiment, ExperimentRow, IMPROVED_LABEL, PAPER_PAIRS};
pub use field::DistanceField;
pub use fuzzy::{
    FuzzyController, FuzzyError, FuzzyOutput, FuzzyRule, FuzzySet, FuzzySystem, FuzzyVariable,
    OutputId, VarId,
};
pub use grid::{CellRect, Grid};
pub use io::{builtin_map1, load_map, map_to_ron_string, parse_map_ron, save_map};
pub use map::{validate_map, Map, MapError};
pub use movers::{Mover, MoverShape, PathMode, TrackedMover};
pub use params::{Improvements, MoverPlanning, Normalization, ParamError, Params};
pub use planner::{Candidate, CycleRecord, Decision, Guidance, PlanRequest, Planner, World};
pub use robot::{Footprint, FootprintShape, Horizon, Pose, Twist};
pub use run::trace_csv::write_trace_csv;
pub use run::{Metrics, Outcome, Run};
pub use window::Window;
