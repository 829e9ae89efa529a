//! The stages of a project run, one pure function each — the one [`super::Pipeline`] calls
//! and the tests call: [`parse`] (the model and the project↔model checks), [`modes`], [`basis`]
//! (output selection and coefficients), [`excitation`] (per case, with the sea-case helpers)
//! and [`response`] (per case). No caches and no I/O beyond reading the inputs they name;
//! the pipeline keys and keeps their results.

use serde::Serialize;

pub mod basis;
pub mod excitation;
pub mod modes;
pub mod parse;
pub mod response;

pub use basis::basis_stage;
pub use excitation::excitation_stage;
pub use modes::{analysis_from_modes, modes_stage};
pub use parse::{parse_stage, validate};
pub use response::{damping_ratios, response_stage};

/// How many times each stage actually ran (cache hits do not count).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct StageCounters {
    pub parse: usize,
    /// Eigen solves.
    pub modes_solved: usize,
    /// Modes taken from the on-disk cache.
    pub modes_loaded: usize,
    /// Assemblies of K and M (for a solve, or around cached modes).
    pub assembly: usize,
    /// Symbolic Cholesky analyses (ordering and symbolic factor of the compressed pattern);
    /// an eigen solve on the same pattern as the last one (a density edit) reuses it.
    pub symbolic: usize,
    /// Numeric factorisations of K − σM (one per sparse eigen solve; dense solves have none).
    pub numeric_factor: usize,
    /// Output-coefficient (modal basis) builds.
    pub basis: usize,
    pub excitation: usize,
    pub response: usize,
    /// `[[sweep]]` stage runs (one per sweep recomputed).
    pub sweep: usize,
    /// `[[long_term]]` stage runs (one per set recomputed).
    pub long_term: usize,
}

/// Wall-clock seconds per stage of one run (0 for a cache hit).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StageTimings {
    pub parse_s: f64,
    pub modes_s: f64,
    pub basis_s: f64,
    pub excitation_s: f64,
    pub response_s: f64,
    /// All `[[sweep]]`s recomputed in this run.
    pub sweep_s: f64,
    /// All `[[long_term]]` sets recomputed in this run.
    pub long_term_s: f64,
}
