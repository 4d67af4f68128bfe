//! # dwa-studio
//!
//! The app package: the command line (`cli`), and — added by their owners — the GPU renderer,
//! the interactive app, the map editor and the UI panels. The planner itself lives in the
//! `dwa-planner` crate and knows nothing of any of these.

pub mod app;
pub mod cli;
pub mod editor;
pub mod render;
pub mod ui;
