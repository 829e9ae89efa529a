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
pub mod error;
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
pub use error::{AnalysisFault, Context, ExcitationFault, IoError, OutputFault, ProjectError, SyntaxError};
pub use file::{Project, load};
pub use live::{Live, LiveEvent, LiveOptions};
pub use pipeline::Pipeline;
pub use result::RunResult;
pub use stage::StageCounters;
