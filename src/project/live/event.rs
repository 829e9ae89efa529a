//! The events a live project set sends (see [`super`] for their sequence).

use std::path::PathBuf;
use std::sync::Arc;

use crate::project::stage::StageTimings;

/// What a live project reports.
#[derive(Debug)]
pub enum LiveEvent<S> {
    /// A run started or entered a stage (`stage` is a short human-readable text).
    Computing { project: PathBuf, stage: String },
    /// A run finished: the consumer's result (`finish` applied to the [`RunResult`]), the
    /// stage timings of the run, and the seconds from the run's start (fingerprint, project
    /// load, pipeline and `finish`) to this result.
    Done { project: PathBuf, result: Arc<S>, timings: StageTimings, elapsed_s: f64 },
    /// A run failed, by cause (its message names `file:line:col` where known). Keep the last
    /// results.
    Failed { project: PathBuf, error: crate::project::ProjectError },
    /// Information: polling fallback, a folder that cannot be watched, … (`project` is
    /// `None` when it concerns the watcher as a whole).
    Notice { project: Option<PathBuf>, message: String },
}
