//! The framing shared by every cache file: magic, format version, key, blake3 hash of the
//! payload, payload; written atomically.

use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};

use super::wire::{CacheMiss, Reader};

/// Writes the cache file `path` (in `dir`) atomically (temp file + rename): `magic`, the
/// format `version`, the `key`, the blake3 hash of `payload`, `payload`.
pub(super) fn write_framed(
    dir: &Path,
    path: &Path,
    magic: [u8; 8],
    version: u32,
    key: &str,
    payload: &[u8],
) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut file = Vec::with_capacity(payload.len() + 80);
    file.extend_from_slice(&magic);
    file.extend_from_slice(&version.to_le_bytes());
    file.extend_from_slice(key.as_bytes());
    file.extend_from_slice(blake3::hash(payload).as_bytes());
    file.extend_from_slice(payload);
    // A per-process temporary name: two runs storing the same key at once must not write
    // into one temporary file (the loser's rename would publish a torn file).
    let stem = path.file_stem().map_or_else(|| key.to_string(), |s| s.to_string_lossy().into_owned());
    let tmp = dir.join(format!("{stem}.{}.tmp", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(&file)?;
        f.sync_all()?;
    }
    std::fs::rename(tmp, path)
}

/// Reads a cache file written by [`write_framed`] and returns its payload, after checking
/// the magic (`what` names the kind of cache in the message), the version, the key and the
/// payload hash.
pub(super) fn read_framed(
    path: &Path,
    magic: [u8; 8],
    version: u32,
    key: &str,
    what: &str,
) -> Result<Vec<u8>, CacheMiss> {
    let mut bytes = Vec::new();
    match std::fs::File::open(path) {
        Ok(mut f) => {
            f.read_to_end(&mut bytes).map_err(|e| CacheMiss::Corrupt(format!("{}: {e}", path.display())))?;
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(CacheMiss::Absent),
        Err(e) => return Err(CacheMiss::Corrupt(format!("{}: {e}", path.display()))),
    }
    let mut r = Reader::new(&bytes);
    if r.take(8)? != magic.as_slice() {
        return Err(CacheMiss::Corrupt(format!("not a deckspec {what}")));
    }
    let found = r.u32()?;
    if found != version {
        return Err(CacheMiss::Corrupt(format!("cache version {found}, expected {version}")));
    }
    if r.take(key.len())? != key.as_bytes() {
        return Err(CacheMiss::Corrupt("key mismatch".into()));
    }
    let stored_hash = r.take(32)?.to_vec();
    let payload = bytes.split_off(r.position());
    if blake3::hash(&payload).as_bytes()[..] != stored_hash[..] {
        return Err(CacheMiss::Corrupt("checksum mismatch".into()));
    }
    Ok(payload)
}

/// Removes all but the `keep` most recently modified `{prefix}*.bin` files in `dir` (the mode
/// cache and the result cache prune through this). Returns how many were removed; errors on
/// single files are skipped (a stale file only takes disk space).
pub(super) fn prune_files(dir: &Path, prefix: &str, keep: usize) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    let mut files: Vec<(std::time::SystemTime, PathBuf)> = entries
        .filter_map(Result::ok)
        .filter(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with(prefix) && name.ends_with(".bin")
        })
        .filter_map(|e| Some((e.metadata().ok()?.modified().ok()?, e.path())))
        .collect();
    files.sort_by_key(|f| std::cmp::Reverse(f.0));
    files.iter().skip(keep).filter(|(_, p)| std::fs::remove_file(p).is_ok()).count()
}
