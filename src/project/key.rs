//! Content keys: every cached stage result is keyed by a blake3 hash of exactly the inputs
//! it was computed from (see [`super::pipeline`]).

use serde::Serialize;

/// A hex blake3 hash of length-prefixed parts.
pub fn hash_parts(parts: &[&[u8]]) -> String {
    let mut h = blake3::Hasher::new();
    for p in parts {
        h.update(&(p.len() as u64).to_le_bytes());
        h.update(p);
    }
    h.finalize().to_hex().to_string()
}

/// The JSON bytes of a spec value, as its key hashes them.
pub(super) fn json_bytes<T: Serialize>(v: &T) -> Vec<u8> {
    // The spec types serialise infallibly (plain structs, enums, numbers and strings).
    serde_json::to_vec(v).unwrap_or_default()
}

/// The parse key of the files a parse read: their names and the digests of their bytes.
pub(super) fn parse_key(files: &[crate::input::SourceFile]) -> String {
    let parts: Vec<&[u8]> =
        files.iter().flat_map(|f| [f.shown.as_bytes(), f.digest.as_bytes().as_slice()]).collect();
    hash_parts(&parts)
}
