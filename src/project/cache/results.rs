//! The on-disk cache of the `[[sweep]]` and `[[long_term]]` results
//! (`<project>/.deckspec/sweep-<key>.bin`, `longterm-<key>.bin`), beside the mode cache and
//! with its habits: a format version in the file and in the key, a blake3 checksum of the
//! payload, an atomic write (temporary file + rename), old entries pruned, and a file that
//! is unreadable, truncated, of another version or fails its checksum is a miss (with a
//! notice, as the mode cache gives one) and is rebuilt.
//!
//! # Why the results and not the deck kernels
//! A result is what the stage returns: a few matrices (a sweep) or return values, curves and
//! damage tables (a set), tens of kilobytes, loaded in well under a millisecond, and
//! nothing is left to compute after a hit. The per-heading artefacts of the evaluator
//! (kernels, integration grids, moment weights) are megabytes per heading, and a hit would
//! still evaluate every sea state; they also depend on the same inputs, so they would not
//! be reused more often.
//!
//! # The key
//! The in-memory key the pipeline already uses (the modal basis key, i.e. the model files'
//! content, the modal settings, the mode cache's format and formulation and the outputs;
//! the sweep's or set's spec with its S-N curves; the swept case's spec, name and file
//! texts (sea, vessel/RAO); the scatter file's text; the damping and the coverage policy),
//! hashed again with [`key_salt`]: this format and [`RESULTS_FORMULATION`], so a build
//! whose sweep or long-term numbers differ never reads an older build's results.
//!
//! Every `f64` is stored as its bits ([`super::wire`]): a loaded result is the computed one
//! bit for bit.

use std::path::{Path, PathBuf};

use super::framed::{read_framed, write_framed};
use super::wire::{CacheMiss, Reader, Wire};
use crate::project::ProjectError;

/// Format version of the result files: bump when their layout changes.
pub const RESULTS_VERSION: u32 = 1;

/// Formulation version of the sweep and long-term stages: bump with every change that
/// alters their numbers or words for the same inputs (the sea-state evaluator, the grid
/// options, the statistics, the warnings). It enters the key ([`key_salt`]).
pub const RESULTS_FORMULATION: u32 = 1;

/// Result files kept per kind beyond those of the run's own sweeps or sets.
pub const RESULTS_SPARE: usize = 4;

/// What a result-cache key holds besides the stage's inputs.
pub fn key_salt() -> String {
    format!("results-cache/{RESULTS_VERSION} results-formulation/{RESULTS_FORMULATION} {}", super::key_salt())
}

/// The kinds of result file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A `[[sweep]]`'s [`SweepResult`].
    Sweep,
    /// A `[[long_term]]` set's [`LongTermResult`].
    LongTerm,
}

impl Kind {
    fn prefix(self) -> &'static str {
        match self {
            Kind::Sweep => "sweep-",
            Kind::LongTerm => "longterm-",
        }
    }
    fn magic(self) -> [u8; 8] {
        match self {
            Kind::Sweep => *b"DSSWEEP\0",
            Kind::LongTerm => *b"DSLTERM\0",
        }
    }
    /// The cache's name in messages.
    pub fn what(self) -> &'static str {
        match self {
            Kind::Sweep => "sweep cache",
            Kind::LongTerm => "long-term cache",
        }
    }
}

/// The disk key of a result whose in-memory key is `key`.
pub fn disk_key(key: &str) -> String {
    crate::project::key::hash_parts(&[key.as_bytes(), key_salt().as_bytes()])
}

/// Path of the result file of `kind` for the disk key `key` in `dir`.
pub fn path(dir: &Path, kind: Kind, key: &str) -> PathBuf {
    dir.join(format!("{}{key}.bin", kind.prefix()))
}

pub(super) fn store<T: Wire>(dir: &Path, kind: Kind, key: &str, value: &T) -> std::io::Result<()> {
    let mut payload = Vec::new();
    value.put(&mut payload);
    write_framed(dir, &path(dir, kind, key), kind.magic(), RESULTS_VERSION, key, &payload)
}

pub(super) fn load<T: Wire>(dir: &Path, kind: Kind, key: &str) -> Result<T, CacheMiss> {
    let payload = read_framed(&path(dir, kind, key), kind.magic(), RESULTS_VERSION, key, kind.what())?;
    let mut r = Reader::new(&payload);
    let v = T::get(&mut r)?;
    r.finish()?;
    Ok(v)
}

/// Removes all but the `keep` most recently used result files of `kind` in `dir` (a hit
/// refreshes its file's time, so the files of the sweeps in use stay). Returns how many were
/// removed; errors on single files are skipped (a stale file only takes disk space).
pub fn prune(dir: &Path, kind: Kind, keep: usize) -> usize {
    super::framed::prune_files(dir, kind.prefix(), keep)
}

/// A stage's result through the disk cache `dir` (`None`: no disk cache): loaded when the
/// file of `key` (the in-memory key) is there and sound, else `compute`d, stored and the
/// files of `kind` pruned to `keep`. A file that is there but unusable gives a notice (as
/// the mode cache does) and is rebuilt; a failed write gives a notice and the run goes on.
/// Returns the result and whether it was computed.
pub(in crate::project) fn through<T: Wire>(
    dir: Option<&Path>,
    kind: Kind,
    key: &str,
    keep: usize,
    notices: &mut Vec<String>,
    compute: impl FnOnce() -> Result<T, ProjectError>,
) -> Result<(T, bool), ProjectError> {
    let Some(dir) = dir else { return compute().map(|r| (r, true)) };
    let key = disk_key(key);
    match load::<T>(dir, kind, &key) {
        Ok(r) => {
            // The time of use, for the pruning; failing to set it only risks an early prune.
            if let Ok(f) = std::fs::File::options().append(true).open(path(dir, kind, &key)) {
                let _ = f.set_modified(std::time::SystemTime::now());
            }
            return Ok((r, false));
        }
        Err(CacheMiss::Absent) => {}
        Err(CacheMiss::Corrupt(why)) => {
            notices.push(format!(
                "{} {} unusable ({why}): rebuilt",
                kind.what(),
                path(dir, kind, &key).display()
            ));
        }
    }
    let r = compute()?;
    if let Err(e) = store(dir, kind, &key, &r) {
        notices.push(format!("could not write the {} in {}: {e}", kind.what(), dir.display()));
    }
    prune(dir, kind, keep);
    Ok((r, true))
}
