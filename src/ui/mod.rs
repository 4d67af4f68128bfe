//! The app's panels, each a function (or a small struct with its own view state) of plain
//! inputs — planner data in, egui widgets out. They hold no app state and know nothing of
//! wgpu; the app shell (`crate::app`) lays them out and owns the data they show.
//!
//! Colours are shared through [`palette`]: β, γ, θ (and α) have one colour everywhere.

pub mod candidate_colours;
pub mod candidate_inspector;
pub mod fuzzy_editor;
pub mod fuzzy_panel;
pub mod fuzzy_views;
pub mod help;
pub mod metrics_panel;
pub mod palette;
pub mod params_panel;
pub mod plots;
pub mod sweep_view;
pub mod timeline;
pub mod velocity_space;
pub mod widgets;

pub use candidate_colours::{colour_by_ui, ColourBy};
pub use candidate_inspector::candidate_inspector_ui;
pub use fuzzy_editor::{load_fuzzy_file, save_fuzzy_file, FuzzyEditor, FuzzyEditorAction};
pub use fuzzy_panel::{fuzzy_gauges_ui, rules_ui};
pub use fuzzy_views::FuzzyViews;
pub use metrics_panel::{metrics_table_ui, metrics_ui};
pub use params_panel::params_ui;
pub use plots::{compare_plots_ui, plots_ui};
pub use sweep_view::{sweep_heat_map_ui, sweep_legend_ui, SweepPicture};
pub use timeline::{shown_cycle, timeline_ui};
pub use velocity_space::{velocity_space_ui, VelocitySpaceResponse};
