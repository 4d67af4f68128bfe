//! The integration tests of the `dwa-studio` package, in one test binary (one link of the GPU
//! and UI stack instead of one per file). One module per area; `common` holds the shared
//! helpers. Run one area with `cargo test --test it render::`.
//!
//! `tests/window.rs` (the real window under Xvfb) stays a binary of its own.

mod architecture;
mod candidate_colours;
mod cli;
mod common;
mod compare;
mod dependencies;
mod evidence;
mod export;
mod inspect;
mod large_maps;
mod movers_app;
mod movers_cli;
mod panels;
mod reliability_cli;
mod render;
mod shaders;
mod sweep_view;
mod ui;
mod unused_dependencies;
