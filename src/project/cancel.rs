//! Cancellation of a project run: a cheap token the pure pipeline checks at its stage
//! boundaries, and why a cancellable run ended without a result. No threads here: the
//! live worker ([`super::live`]) owns the generation counters that fire the tokens.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use super::ProjectError;

/// A cancellation token: fires once the generation it watches moves past the value it was
/// made with. Cloning is cheap; checking is one atomic load.
#[derive(Debug, Clone)]
pub struct Cancel {
    generation: Option<Arc<AtomicU64>>,
    mine: u64,
}

impl Cancel {
    /// A token that never fires (plain [`super::Pipeline::run`]).
    pub fn never() -> Self {
        Self { generation: None, mine: 0 }
    }

    /// A token for the current value of `generation`; it fires when that value changes.
    pub fn new(generation: Arc<AtomicU64>) -> Self {
        let mine = generation.load(Ordering::SeqCst);
        Self { generation: Some(generation), mine }
    }

    /// Whether a newer request has superseded this run.
    pub fn is_cancelled(&self) -> bool {
        self.generation.as_ref().is_some_and(|g| g.load(Ordering::SeqCst) != self.mine)
    }

    /// `Err(RunStop::Cancelled)` once cancelled (for `?` at stage boundaries and in loops).
    pub fn check(&self) -> Result<(), RunStop> {
        if self.is_cancelled() { Err(RunStop::Cancelled) } else { Ok(()) }
    }
}

/// Why a cancellable run ended without a result.
#[derive(Debug, Clone, PartialEq)]
pub enum RunStop {
    /// A newer request superseded the run.
    Cancelled,
    /// The run failed (input or analysis error).
    Failed(ProjectError),
}

impl From<ProjectError> for RunStop {
    fn from(e: ProjectError) -> Self {
        RunStop::Failed(e)
    }
}

impl std::fmt::Display for RunStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunStop::Cancelled => f.write_str("run cancelled (superseded by a newer request)"),
            RunStop::Failed(e) => e.fmt(f),
        }
    }
}
