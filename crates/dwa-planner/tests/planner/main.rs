//! Integration tests of the planner: window, kinematics, costs, the fast cycle against the
//! naive reference, properties, runs, guided navigation, movers (paths, shape queries, the map
//! format, runs), the experiment and paper tables, the distance field's digests, map formats
//! and their parsers under mutation, reliability, and the crate's layering. One test binary (the allocation-counting tests have their own).

mod architecture;
mod common;
mod cost_terms;
mod experiment;
mod field_identity;
mod formats;
mod guided;
mod kinematics;
mod movers_format;
mod movers_kinematics;
mod movers_runs;
mod naive_agreement;
mod paper_tables;
mod parser_mutation;
mod properties;
mod reliability;
mod runs;
mod sweeps;
mod window_lattice;
