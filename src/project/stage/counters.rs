//! What a run counts and times per stage (cache hits do not count).

use serde::Serialize;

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
