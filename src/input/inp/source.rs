//! The files a read opens: each read once, refused unless it is a regular file (a FIFO would
//! block, `/dev/zero` never ends, a directory is no text), checked as UTF-8 (a byte-order mark
//! is skipped; a bad byte is named by line, column and byte offset), and recorded with the
//! blake3 digest of exactly the bytes parsed. That record is what a caller hashes for a cache
//! key and watches for edits, so the key, the watcher and the parse see the same files.

use std::collections::HashMap;
use std::io::Read as _;
use std::path::{Path, PathBuf};

use crate::model::{ModelError, SourceLoc};

/// A file the reader opened.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceFile {
    /// The path as opened: the model path as given, an include's path joined to the folder
    /// of the file that includes it.
    pub path: PathBuf,
    /// The path as messages name it.
    pub shown: String,
    /// The path with every symbolic link resolved (what an edit of the file changes).
    pub canonical: PathBuf,
    /// blake3 of the bytes parsed.
    pub digest: blake3::Hash,
}

/// What a read of a deck gives: the model, or the error that stopped the read, and every
/// file opened on the way, in the order opened, whether the read succeeded or not.
#[derive(Debug, Clone)]
pub struct InpRead {
    pub model: Result<crate::model::Model, ModelError>,
    pub files: Vec<SourceFile>,
    /// Files the read tried and could not open or read (missing, unreadable, not a regular
    /// file): worth watching too, so that fixing them is seen.
    pub unreadable: Vec<PathBuf>,
}

/// Bytes read ahead of a parse (by a cache check), by the path as opened. The reader takes a
/// file's bytes from here when present instead of reading it again, so one run reads each
/// file once and parses exactly the bytes the check compared.
#[derive(Debug, Default)]
pub struct Preread {
    bytes: HashMap<PathBuf, Vec<u8>>,
}

impl Preread {
    /// Reads the files of an earlier read, in order, and compares each with its digest;
    /// stops at the first that differs or cannot be read. Returns whether all still hold the
    /// bytes that were parsed, and the bytes read (for [`super::read_inp_with`]).
    pub fn check(files: &[SourceFile]) -> (bool, Self) {
        let mut pre = Self::default();
        for f in files {
            let Ok(bytes) = read_regular(&f.path) else { return (false, pre) };
            let same = blake3::hash(&bytes) == f.digest;
            pre.bytes.insert(f.path.clone(), bytes);
            if !same {
                return (false, pre);
            }
        }
        (!files.is_empty(), pre)
    }

    /// The bytes of `path` if they were read ahead (each handed out once).
    pub(crate) fn take(&mut self, path: &Path) -> Option<Vec<u8>> {
        self.bytes.remove(path)
    }
}

/// Why a file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// The operating system's error (missing, permission denied, …).
    Io(std::io::Error),
    /// It exists but is no regular file; the text says what it is.
    NotRegular(&'static str),
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io(e) => e.fmt(f),
            Self::NotRegular(what) => write!(f, "it is {what}, not a regular file"),
        }
    }
}

impl ReadError {
    /// As an operating-system error, its text unchanged (a file that is no regular file is
    /// `InvalidInput`).
    pub fn into_io(self) -> std::io::Error {
        match self {
            Self::Io(e) => e,
            Self::NotRegular(_) => std::io::Error::new(std::io::ErrorKind::InvalidInput, self.to_string()),
        }
    }
}

/// What a file that is not a regular one is, for messages.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "a special file"
}

/// The bytes of a regular file (symbolic links followed). Anything else is refused before it
/// is opened: opening a FIFO blocks until a writer comes, a device may never end. The type
/// is checked again on the open handle, in case the path was replaced in between.
pub fn read_regular(path: &Path) -> Result<Vec<u8>, ReadError> {
    let meta = std::fs::metadata(path).map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(kind_of(&meta)));
    }
    let mut file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let meta = file.metadata().map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(kind_of(&meta)));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.read_to_end(&mut bytes).map_err(ReadError::Io)?;
    Ok(bytes)
}

/// The text of a file's bytes: UTF-8 after an optional byte-order mark. A byte that is not
/// UTF-8 is an error at its line and column, with its byte offset in the file.
pub(crate) fn decode(bytes: Vec<u8>, file: &std::sync::Arc<str>) -> Result<String, ModelError> {
    const BOM: &[u8] = b"\xEF\xBB\xBF";
    let skip = if bytes.starts_with(BOM) { BOM.len() } else { 0 };
    if bytes.starts_with(b"\xFF\xFE") || bytes.starts_with(b"\xFE\xFF") {
        let loc = SourceLoc::new(file, 1, 1);
        return Err(ModelError::at(
            &loc,
            "the file is UTF-16 (it starts with a UTF-16 byte-order mark); deckspec reads UTF-8 (or \
             ASCII): save it as UTF-8",
        ));
    }
    match String::from_utf8(bytes) {
        Ok(mut text) => {
            text.drain(..skip);
            Ok(text)
        }
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let bytes = e.as_bytes();
            let line_start = bytes[..at].iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let line = 1 + String::from_utf8_lossy(&bytes[..at]).matches('\n').count();
            // The bytes before `at` are valid UTF-8: count their characters for the column.
            let before = std::str::from_utf8(&bytes[line_start.max(if line == 1 { skip } else { 0 })..at])
                .map_or(0, |s| s.chars().count());
            let loc = SourceLoc::new(file, line, before + 1);
            Err(ModelError::at(
                &loc,
                format!(
                    "byte 0x{:02X} at byte offset {at} is not UTF-8; deckspec reads UTF-8 (or ASCII) \
                     text: save the file as UTF-8",
                    bytes[at]
                ),
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    fn f() -> Arc<str> {
        Arc::from("d.inp")
    }

    #[test]
    fn a_bom_is_skipped() {
        assert_eq!(decode(b"\xEF\xBB\xBF*NODE\n".to_vec(), &f()).ok().as_deref(), Some("*NODE\n"));
    }

    #[test]
    fn a_bad_byte_is_named_by_line_column_and_offset() {
        let e = decode(b"*NODE\n1, 0\xE9, 0\n".to_vec(), &f()).expect_err("Latin-1");
        assert_eq!(
            e.to_string(),
            "d.inp:2:5: byte 0xE9 at byte offset 10 is not UTF-8; deckspec reads UTF-8 (or ASCII) text: \
             save the file as UTF-8"
        );
        // After a BOM and a multi-byte character the column still counts characters.
        let e = decode(b"\xEF\xBB\xBF\xC3\xA9\xFF".to_vec(), &f()).expect_err("bad");
        assert!(e.to_string().starts_with("d.inp:1:2: byte 0xFF at byte offset 5 "), "{e}");
    }

    #[test]
    fn utf16_is_named() {
        let e = decode(b"\xFF\xFE*\x00".to_vec(), &f()).expect_err("UTF-16");
        assert!(e.to_string().starts_with("d.inp:1:1: the file is UTF-16"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn special_files_are_refused_without_opening_them() {
        let e = read_regular(Path::new("/dev/zero")).expect_err("device");
        assert_eq!(e.to_string(), "it is a character device, not a regular file");
        let e = read_regular(Path::new(".")).expect_err("directory");
        assert_eq!(e.to_string(), "it is a directory, not a regular file");
    }
}
