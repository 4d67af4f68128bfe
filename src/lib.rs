//! # dwa-studio
//!
//! The app package: the command line (`cli`), the interactive app (`app`), the map editor
//! (`editor`) and the UI panels (`ui`). The planner lives in the `dwa-planner` crate and the
//! canvas renderer in `dwa-render`; neither knows anything of these.

pub mod app;
pub mod cli;
pub mod editor;
pub mod ui;
