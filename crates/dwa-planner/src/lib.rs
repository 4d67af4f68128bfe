//! # dwa-planner
//!
//! The Dynamic Window Approach of Fox et al. and the improved, fuzzy-weighted DWA of
//! "A Local Path Planning Algorithm for Robots Based on Improved DWA", as pure data in, data
//! out. Units and every choice the paper leaves open follow the project's SPEC.
//!
//! Architecture invariant: this crate knows nothing of GPUs, windows or UI.

pub mod field;
pub mod grid;
pub mod naive;
pub mod params;
pub mod robot;

pub use field::DistanceField;
pub use grid::{CellRect, Grid};
pub use params::{Improvements, Normalization, ParamError, Params};
pub use robot::{Pose, Twist};
