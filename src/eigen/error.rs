//! The errors of the eigen solve and the progress events it reports.

use super::memory::{self, MemoryEstimate};

/// Errors of the eigen solve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EigenError {
    #[error(
        "K − σM is not positive definite (σ = {shift:e}); the model has a negative-stiffness DOF (compressive pretension beyond buckling?)"
    )]
    NotPositiveDefinite { shift: f64 },
    #[error("the eigen solver did not converge: {converged} of {wanted} modes after {restarts} restarts")]
    NoConvergence { converged: usize, wanted: usize, restarts: usize },
    #[error(
        "the eigen solver missed modes: {found} modes returned below {limit_hz:.6} Hz, but K − τM has {count} negative pivots"
    )]
    MissedModes { found: usize, count: usize, limit_hz: f64 },
    #[error("no mode requested")]
    NoModes,
    #[error(
        "the Lanczos residual tolerance {tol:e} is not in (0, 1e-4]: give a positive value such as 1e-10 (the \
         default) or 1e-8"
    )]
    Tolerance { tol: f64 },
    #[error("no mode in the frequency band {band} (*FREQUENCY): {below} mode(s) lie below it and none in it")]
    EmptyBand { band: String, below: usize },
    #[error("the Sturm count at the band bound {limit_hz:.6} Hz could not be made (LDLᵀ pivot breakdown)")]
    BandCount { limit_hz: f64 },
    #[error(
        "the model has no mass: no DOF carries any (no *DENSITY reaches an element and there is no *MASS); nothing to solve"
    )]
    NoMass,
    #[error(
        "mode {mode} ({f_hz:.6} Hz) fails the residual check: ‖Kφ − λMφ‖ / ‖Kφ‖ = {residual:.1e} > {limit:.0e}: \
         the eigenpairs are not accurate in double precision (K or M spans too many decades: look for \
         extreme input values such as 1e308)"
    )]
    Residual { mode: usize, f_hz: f64, residual: f64, limit: f64 },
    #[error(
        "the assembled {matrix} holds a non-finite value (free DOF {dof}): an input value near the limit of \
         double precision (such as 1e308) overflowed"
    )]
    NonFinite { matrix: &'static str, dof: usize },
    #[error(
        "the eigen solve needs up to {} (Cholesky factor of K − σM: {} entries, {}; Lanczos basis for {modes} \
         modes: {}; matrices: {}), more than the {} available ({limited_by}): solve fewer modes, use a coarser \
         model or free memory",
        memory::bytes_text(estimate.total_bytes),
        estimate.factor_entries,
        memory::bytes_text(estimate.factor_bytes),
        memory::bytes_text(estimate.basis_bytes),
        memory::bytes_text(estimate.matrices_bytes),
        memory::bytes_text(*available)
    )]
    Memory { estimate: MemoryEstimate, modes: usize, available: u64, limited_by: String },
    #[error(
        "{} is {value:?}: give the memory limit of a solve in bytes (such as 4000000000)",
        memory::LIMIT_VARIABLE
    )]
    MemoryLimitVariable { value: String },
    #[error("{0}")]
    Faer(String),
}

/// What a sparse eigen solve reports while it runs ([`super::solve_with_progress`]); its `Display`
/// is the line shown to the user.
#[derive(Debug, Clone, PartialEq)]
pub enum EigenProgress {
    /// Before the numeric factorisation: the estimate from the symbolic factor, and what is
    /// available (bytes and where the figure comes from) when known.
    Estimate { estimate: MemoryEstimate, modes: usize, available: Option<(u64, String)> },
    /// K − σM factorised.
    Factorised { seconds: f64 },
    /// A Lanczos block solved: blocks so far, basis vectors, pairs converged at the last
    /// check, pairs wanted.
    Block { blocks: usize, basis: usize, converged: usize, wanted: usize },
    /// A thick restart of the Krylov basis.
    Restart { restarts: usize, converged: usize, wanted: usize },
    /// The Sturm check (one more factorisation) starts.
    SturmCheck,
}

impl std::fmt::Display for EigenProgress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use memory::bytes_text;
        match self {
            Self::Estimate { estimate: e, modes, available } => {
                write!(
                    f,
                    "memory estimate for {modes} modes: {} (Cholesky factor {} entries, {}; Lanczos basis {}; \
                     matrices {})",
                    bytes_text(e.total_bytes),
                    e.factor_entries,
                    bytes_text(e.factor_bytes),
                    bytes_text(e.basis_bytes),
                    bytes_text(e.matrices_bytes)
                )?;
                if let Some((b, source)) = available {
                    write!(f, " of {} available ({source})", bytes_text(*b))?;
                }
                Ok(())
            }
            Self::Factorised { seconds } => write!(f, "K − σM factorised in {seconds:.1} s"),
            Self::Block { blocks, basis, converged, wanted } => write!(
                f,
                "Lanczos: {blocks} block(s), {basis} basis vectors, {converged} of {wanted} pairs converged"
            ),
            Self::Restart { restarts, converged, wanted } => {
                write!(f, "Lanczos: restart {restarts}, {converged} of {wanted} pairs converged")
            }
            Self::SturmCheck => f.write_str("Sturm check of missed modes (one more factorisation)"),
        }
    }
}
