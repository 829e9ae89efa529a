//! Errors with positions: `file:line:col` of a span, the table in force there, serde's
//! messages in the project's words, and the context every table parser takes ([`Ctx`]).

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::Spanned;

use super::spec::{CaseSpec, Loc};
use crate::project::ProjectError;

pub(super) fn loc_of(text: &str, offset: usize) -> Loc {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Loc { line, col }
}

/// Whether a (trimmed) line is a table header, `[name]` or `[[name]]` with an optional
/// comment after it (not the continuation line of a multi-line array such as `[1.0, 0.02],`).
fn is_header(line: &str) -> bool {
    let inner = line.strip_prefix("[[").or_else(|| line.strip_prefix('['));
    let Some(inner) = inner else { return false };
    let Some(close) = inner.find(']') else { return false };
    let (key, rest) = inner.split_at(close);
    let rest = rest.trim_start_matches(']').trim_start();
    !key.trim().is_empty()
        && key.chars().all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '"' | '\'' | ' ' | '\t'))
        && (rest.is_empty() || rest.starts_with('#'))
}

/// The table header (`[model]`, `[[case]]`, …) in force at `offset`: the header on the line
/// of `offset` itself (a serde error about a whole table, e.g. a missing key, points at its
/// header), else the last one above it.
pub(super) fn table_at(text: &str, offset: usize) -> String {
    let offset = offset.min(text.len());
    let end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    text[..end].lines().rev().map(str::trim).find(|l| is_header(l)).map_or_else(
        || "the top level".to_string(),
        |l| {
            // `[[case]] # …]`: up to the brackets closing the header, not a bracket in the comment
            let close = l.find(']').map_or(l.len(), |i| i + l[i..].chars().take_while(|&c| c == ']').count());
            l[..close].to_string()
        },
    )
}

/// Rewrites serde's `unknown field `x`, expected one of …` as `unknown key "x" in [table] …`.
pub(super) fn rewrite_message(msg: &str, table: &str) -> String {
    let msg = msg.trim_end();
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        if let Some((key, tail)) = rest.split_once('`') {
            let expected = tail.trim_start_matches(',').trim().replace('`', "");
            return format!("unknown key \"{key}\" in {table} ({expected})");
        }
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        if let Some((key, _)) = rest.split_once('`') {
            return format!("missing key \"{key}\" in {table}");
        }
    }
    msg.to_string()
}

pub(in crate::project) struct Ctx<'a> {
    pub(in crate::project) file: &'a Path,
    pub(super) text: &'a str,
    pub(super) dir: &'a Path,
}

impl Ctx<'_> {
    /// The `[[case]]` named by `name` (of the table `head`), or an error at the name listing
    /// the cases there are.
    pub(in crate::project) fn case_named<'c>(
        &self,
        head: &str,
        name: &Spanned<String>,
        cases: &'c [CaseSpec],
    ) -> Result<&'c CaseSpec, ProjectError> {
        let n = name.get_ref();
        cases.iter().find(|c| c.name == *n).ok_or_else(|| {
            self.err_at(
                &name.span(),
                format!(
                    "{head}: case: no [[case]] named \"{n}\" (cases: {})",
                    cases.iter().map(|c| format!("\"{}\"", c.name)).collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    pub(in crate::project) fn err_at(
        &self,
        span: &Range<usize>,
        message: impl std::fmt::Display,
    ) -> ProjectError {
        let l = loc_of(self.text, span.start);
        ProjectError::project_file(format!("{}:{}:{}: {message}", self.file.display(), l.line, l.col))
    }

    pub(in crate::project) fn loc(&self, span: &Range<usize>) -> Loc {
        loc_of(self.text, span.start)
    }

    /// A fixed-length array of numbers: exactly `N` (a longer one is an error, never cut
    /// short), named `what` in the message, its form `form` (e.g. `[x, y, z] (m)`).
    pub(in crate::project) fn numbers<const N: usize>(
        &self,
        what: &str,
        form: &str,
        v: &Spanned<Vec<f64>>,
    ) -> Result<[f64; N], ProjectError> {
        let a = v.get_ref();
        <[f64; N]>::try_from(a.as_slice()).map_err(|_| {
            self.err_at(&v.span(), format!("{what}: expected {N} numbers {form}, found {}", a.len()))
        })
    }

    /// A referenced file: must exist and be a regular file (a symbolic link to one is fine).
    pub(in crate::project) fn existing(
        &self,
        key: &str,
        value: &Spanned<String>,
    ) -> Result<PathBuf, ProjectError> {
        let rel = value.get_ref();
        let path = self.dir.join(rel);
        match regular_file(&path) {
            Ok(()) => Ok(path),
            Err(why) => {
                Err(self.err_at(&value.span(), format!("{key}: file \"{rel}\" {why} ({})", path.display())))
            }
        }
    }
}

/// `Ok` when `path` is a regular file (after following symbolic links); else why not, as the
/// end of a sentence `file "x" …`: "not found", "is a folder, not a file", "is not a regular
/// file (a character device)", "cannot be examined (…)". A device, FIFO or socket is refused
/// here: reading `/dev/zero` would never end, a FIFO would block the run.
pub fn regular_file(path: &Path) -> Result<(), NotRegular> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) if m.is_dir() => Err(NotRegular::Folder),
        Ok(m) => Err(NotRegular::Special(file_kind(m.file_type()))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(path).is_ok() {
                Err(NotRegular::DanglingLink)
            } else {
                Err(NotRegular::NotFound)
            }
        }
        Err(e) => Err(NotRegular::Unexaminable { kind: e.kind(), message: e.to_string() }),
    }
}

/// Why a path is not a regular file deckspec reads, as the end of a sentence `file "x" …`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NotRegular {
    #[error("is a folder, not a file")]
    Folder,
    /// A device, FIFO or socket (what it is, in words).
    #[error("is not a regular file ({0})")]
    Special(&'static str),
    #[error("not found (a symbolic link to a missing file)")]
    DanglingLink,
    #[error("not found")]
    NotFound,
    /// `metadata` failed otherwise (the operating system's kind and text).
    #[error("cannot be examined ({message})")]
    Unexaminable { kind: std::io::ErrorKind, message: String },
}

/// What a non-regular file is, in words.
fn file_kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a named pipe (FIFO)";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    let _ = t;
    "a special file"
}

pub(super) fn finite_positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}
