//! Projects: a folder with a strict `project.toml` and the files it names, and the staged,
//! content-hashed recompute pipeline that turns them into results (`deckspec run`/`check`).
//!
//! [`file`] parses and validates the project file; [`pipeline`] holds the pure stage
//! functions and the [`pipeline::Pipeline`] with its per-stage caches; [`cache`] is the
//! on-disk mode cache in `<project>/.deckspec/`. [`live`] watches project folders
//! ([`watch`]) and runs them on a worker thread ([`worker`]), sending [`LiveEvent`]s.

pub mod cache;
pub mod cancel;
pub mod edit;
pub mod file;
pub mod headline;
pub mod imported;
pub mod key;
pub mod live;
pub mod longterm;
pub mod pipeline;
pub mod result;
pub mod seastate;
pub mod stage;
pub mod sweep;
pub mod text;

pub use cancel::{Cancel, RunStop};
pub use file::{Project, load};
pub use live::{Live, LiveEvent, LiveOptions};
pub use pipeline::Pipeline;
pub use result::RunResult;
pub use stage::StageCounters;

/// What stops a project run. The message is complete (with `file:line:col` where known).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProjectError {
    /// A bad project file, a missing or malformed input file, an output naming a node that
    /// does not exist, … (exit code 2).
    #[error("{0}")]
    Input(String),
    /// The analysis failed on valid input: eigen solve, coverage, rigid-body modes, … (exit
    /// code 1).
    #[error("{0}")]
    Analysis(String),
}

impl ProjectError {
    /// Process exit code: 2 for input errors, 1 for analysis errors.
    pub fn exit_code(&self) -> u8 {
        match self {
            ProjectError::Input(_) => 2,
            ProjectError::Analysis(_) => 1,
        }
    }

    /// The same kind of error (input or analysis) with another message.
    #[must_use]
    pub fn reworded(&self, message: String) -> ProjectError {
        match self {
            ProjectError::Input(_) => ProjectError::Input(message),
            ProjectError::Analysis(_) => ProjectError::Analysis(message),
        }
    }
}
