//! Application-layer tests: the project pipeline and its caches, sweeps, section forces and
//! shell stresses through projects, figures and export, the workbench's screens (insta
//! snapshots), the library-level watcher, and the sample projects.

mod common;

mod base_point;
mod eigen_tolerance;
mod export;
mod local_axes_outputs;
mod mode_cache_trust;
mod model_files;
mod nastran_project;
mod project_basis;
mod project_errors;
mod project_file_strict;
mod project_long_term;
mod project_pipeline;
mod project_preload;
mod project_section_forces;
mod project_shell_stress;
mod project_sweep;
mod results_cache;
mod sample_projects;
mod sea_state;
mod tui;
mod watch;
