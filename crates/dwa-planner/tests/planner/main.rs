//! Integration tests of the planner core: window, kinematics, costs, the fast cycle against
//! the naive reference, properties, runs and the experiment table. One test binary.

mod common;
mod cost_terms;
mod experiment;
mod guided;
mod kinematics;
mod naive_agreement;
mod properties;
mod runs;
mod window_lattice;
