//! Helpers shared by the test modules.

pub mod app;
pub mod gpu;
