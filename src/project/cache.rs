//! The on-disk caches of a project (`<project>/.deckspec/`): the mode cache (eigenpairs
//! keyed by the blake3 hash of everything they depend on, versioned, and verified by a hash
//! of their own payload, so a stale or corrupted file is detected and rebuilt, never used)
//! and, with the same framing ([`framed`]), the sweep and long-term
//! results ([`results`]).

use std::path::{Path, PathBuf};

use crate::eigen::{EigenStats, ModeSet};

pub mod codec;
mod framed;
pub mod results;
mod wire;

use framed::{read_framed, write_framed};
pub use wire::CacheMiss;
use wire::Reader;

/// Format version: bump when the layout or the meaning of the cached values changes.
pub const CACHE_VERSION: u32 = 2;

/// Formulation version: bump with every change that alters K, M or the modes of a model
/// (an element, the assembly, a section property, the solver's normalisation). It enters the
/// cache key ([`key_salt`]) with [`CACHE_VERSION`] and the package version, so an upgraded
/// build never reuses the modes of an older formulation. (Loaded modes are also checked
/// against K and M as assembled now: `super::stage::modes::analysis_from_modes`.)
pub const FORMULATION_VERSION: u32 = 1;

/// What a mode-cache key holds besides the model and the modal settings: the format, the
/// formulation and the package version, e.g. `modes-cache/2 formulation/1 deckspec/0.1.0`.
pub fn key_salt() -> String {
    format!(
        "modes-cache/{CACHE_VERSION} formulation/{FORMULATION_VERSION} deckspec/{}",
        env!("CARGO_PKG_VERSION")
    )
}
const MAGIC: &[u8; 8] = b"DSMODES\0";

/// Path of the cache file for `key` (a hex blake3 hash) inside `dir`.
pub fn cache_path(dir: &Path, key: &str) -> PathBuf {
    dir.join(format!("modes-{key}.bin"))
}

fn put_f64s(buf: &mut Vec<u8>, v: &[f64]) {
    for x in v {
        buf.extend_from_slice(&x.to_le_bytes());
    }
}

/// Writes the modes for `key` atomically (temp file + rename).
pub fn store(dir: &Path, key: &str, modes: &ModeSet) -> std::io::Result<()> {
    let n = modes.phi.nrows();
    let v = modes.phi.ncols();
    let mut payload = Vec::with_capacity(8 * (n * v + 3 * v + 8));
    payload.extend_from_slice(&(n as u64).to_le_bytes());
    payload.extend_from_slice(&(v as u64).to_le_bytes());
    payload.extend_from_slice(&(modes.rigid as u64).to_le_bytes());
    put_f64s(&mut payload, &[modes.m_orthogonality, modes.stats.shift]);
    put_f64s(&mut payload, &modes.lambda);
    put_f64s(&mut payload, &modes.residual);
    for j in 0..v {
        put_f64s(&mut payload, modes.phi.col_as_slice(j));
    }
    write_framed(dir, &cache_path(dir, key), *MAGIC, CACHE_VERSION, key, &payload)
}

/// Loads the modes for `key`, checking magic, version, key and payload hash.
pub fn load(dir: &Path, key: &str) -> Result<ModeSet, CacheMiss> {
    let payload = read_framed(&cache_path(dir, key), *MAGIC, CACHE_VERSION, key, "mode cache")?;
    let mut r = Reader::new(&payload);
    let n = r.u64()? as usize;
    let v = r.u64()? as usize;
    // Stored for the format's sake; which modes are rigid is decided again from the model.
    let rigid = r.u64()? as usize;
    let head = r.f64s(2)?;
    let lambda = r.f64s(v)?;
    let residual = r.f64s(v)?;
    let mut phi = faer::Mat::<f64>::zeros(n, v);
    for j in 0..v {
        let col = r.f64s(n)?;
        phi.col_as_slice_mut(j).copy_from_slice(&col);
    }
    r.finish()?;
    Ok(ModeSet {
        lambda,
        phi,
        residual,
        m_orthogonality: head[0],
        rigid,
        notes: vec!["modes loaded from the project's cache".into()],
        stats: EigenStats { shift: head[1], ..EigenStats::default() },
    })
}

/// Removes all but the `keep` most recently written mode-cache files in `dir` (each model
/// edit leaves a file under a new key). Returns how many were removed; I/O errors on single
/// files are skipped (a stale file is harmless, only disk space).
pub fn prune(dir: &Path, keep: usize) -> usize {
    framed::prune_files(dir, "modes-", keep)
}
