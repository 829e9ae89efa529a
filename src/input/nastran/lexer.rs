//! Turns Nastran input text into lines (with `INCLUDE` expanded, here) and bulk-data lines
//! into cards (`lexer/card`): small field (8 columns), large field (`NAME*`, 16 columns, `*` continuations), free
//! field (commas), continuations with and without `+` markers, `$` comments, tabs.
//!
//! Every card keeps, for each of its data fields, the file, line and column it came from, so
//! later stages can name `file:line:col`, the card and the field in their messages.
//!
//! Rules (MSC/NX Quick Reference Guide, "Bulk Data Entry Formats"):
//! - `$` starts a comment, to the end of the line; blank lines are skipped.
//! - A line whose first field is blank, or starts with `+` (or `*` for a large-field
//!   continuation), continues the card above it; the marker itself is not checked against
//!   field 10 of the parent (Nastran requires the continuation to follow its parent and so
//!   does this reader). A continuation with no card above it is an error.
//! - Each physical line holds 8 data fields (small field: columns 9–72, or the commas of a
//!   free-field line) or 4 (large field: columns 9–72 in 16-column fields); field 10
//!   (columns 73–80) is the continuation marker and is ignored, as is anything past column
//!   80. Short lines are padded with blank fields, so data field k of a card is always QRG
//!   field (k mod 8) + 2 of continuation k div 8.
//! - A line containing a comma is free field; a tab in a fixed-field line advances to the
//!   next multiple of 8 columns (tabs in a free-field line are white space).
//! - `INCLUDE 'path'` (any case; the quoted path may continue over several lines, the
//!   pieces trimmed and joined; unquoted paths are taken as one word) is read in place,
//!   relative to the directory of the including file. Nesting deeper than
//!   [`MAX_INCLUDE_DEPTH`] (an include cycle) is an error.
//! - Every file opened is recorded ([`SourceFile`]: path, canonical path, blake3 of the bytes
//!   parsed), and every file that could not be read, on success and on failure: the list a
//!   project keys its parse cache on and its watcher watches. Only regular files are read
//!   (a FIFO would block). Bytes that are not UTF-8 are read as U+FFFD (comments written in
//!   Latin-1 are common in FEMAP decks; such a character in a data field is refused there).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::input::{Preread, ReadError, SourceFile, read_regular};
use crate::model::{ModelError, SourceLoc};

mod card;

pub(crate) use card::{Card, CardBuilder, Pushed};

/// Deepest nesting of `INCLUDE` files: deeper is taken as a cycle.
pub const MAX_INCLUDE_DEPTH: usize = 40;

/// One line of input with its origin: comment removed, not yet split into fields.
#[derive(Debug, Clone)]
pub(crate) struct Line {
    /// Index into [`Reader::files`].
    pub file: u32,
    /// 1-based line number.
    pub no: u32,
    pub text: String,
}

struct OpenFile {
    file: u32,
    dir: PathBuf,
    text: String,
    pos: usize,
    no: u32,
}

/// Reads lines from the main file and its includes, in order.
pub(crate) struct Reader {
    /// File names as shown in messages.
    pub files: Vec<Arc<str>>,
    stack: Vec<OpenFile>,
    /// Every file opened, in order, with the digest of its bytes.
    pub opened: Vec<SourceFile>,
    /// Files that could not be opened or read.
    pub unreadable: Vec<PathBuf>,
    preread: Preread,
}

/// The text of a file's bytes (invalid UTF-8 as U+FFFD), without a byte-order mark.
fn text_of(bytes: Vec<u8>) -> String {
    let mut text =
        String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned());
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    text
}

/// Where `INCLUDE` paths of in-memory text are resolved.
pub(crate) fn loc(files: &[Arc<str>], file: u32, line: u32, col: u32) -> SourceLoc {
    SourceLoc {
        file: files.get(file as usize).cloned().unwrap_or_else(|| Arc::from("?")),
        line: line as usize,
        col: col as usize,
    }
}

/// Strips a `$` comment and a trailing carriage return.
fn strip_comment(raw: &str) -> &str {
    let s = raw.strip_suffix('\r').unwrap_or(raw);
    match s.find('$') {
        Some(i) => &s[..i],
        None => s,
    }
}

/// True if the first word of `line` (after leading blanks) is `INCLUDE` (any case).
fn is_include(line: &str) -> bool {
    let t = line.trim_start();
    t.len() >= 7
        && t.as_bytes()[..7].eq_ignore_ascii_case(b"INCLUDE")
        && t[7..].chars().next().is_none_or(|c| c == ' ' || c == '\'' || c == '"' || c == '\t' || c == ',')
}

impl Reader {
    /// A reader of `text`, named `name` in messages; includes are looked up in `dir`.
    pub fn new(text: String, name: &str, dir: PathBuf) -> Self {
        let files = vec![Arc::from(name)];
        Self {
            files,
            stack: vec![OpenFile { file: 0, dir, text, pos: 0, no: 0 }],
            opened: Vec::new(),
            unreadable: Vec::new(),
            preread: Preread::default(),
        }
    }

    /// A reader of the file at `path` (named as given in messages), taking its bytes and
    /// those of its includes from `preread` where they were read ahead. On an error the
    /// reader is empty and the path is in [`Self::unreadable`].
    pub fn open(path: &Path, mut preread: Preread) -> (Self, Result<(), ModelError>) {
        let shown = path.display().to_string();
        let dir = path.parent().map_or_else(PathBuf::new, Path::to_path_buf);
        let bytes: Result<Vec<u8>, ReadError> = preread.take(path).map_or_else(|| read_regular(path), Ok);
        let mut reader = Self::new(String::new(), &shown, dir);
        reader.preread = preread;
        match bytes {
            Ok(bytes) => {
                reader.record(path, shown, &bytes);
                reader.stack[0].text = text_of(bytes);
                (reader, Ok(()))
            }
            Err(e) => {
                reader.unreadable.push(path.to_path_buf());
                reader.stack.clear();
                (reader, Err(ModelError::new(None, None, format!("cannot read {shown}: {e}"))))
            }
        }
    }

    /// Records a file opened and the digest of its bytes.
    fn record(&mut self, path: &Path, shown: String, bytes: &[u8]) {
        let canonical = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        self.opened.push(SourceFile {
            path: path.to_path_buf(),
            shown,
            canonical,
            digest: blake3::hash(bytes),
        });
    }

    /// The text of the main file (while it is still open).
    pub fn main_text(&self) -> Option<&str> {
        self.stack.first().map(|f| f.text.as_str())
    }

    /// The location of a line and column in a file of this reader.
    pub fn loc(&self, file: u32, line: u32, col: u32) -> SourceLoc {
        loc(&self.files, file, line, col)
    }

    /// The next raw line of the innermost open file (comment stripped), or `None` at its end.
    fn raw_line(&mut self) -> Option<(u32, u32, String)> {
        let f = self.stack.last_mut()?;
        if f.pos >= f.text.len() {
            return None;
        }
        let rest = &f.text[f.pos..];
        let (line, adv) = match rest.find('\n') {
            Some(i) => (&rest[..i], i + 1),
            None => (rest, rest.len()),
        };
        f.no += 1;
        let out = strip_comment(line).to_string();
        f.pos += adv;
        Some((f.file, f.no, out))
    }

    /// The next raw line of the innermost open file into `buf` (comment stripped); `None`
    /// at its end.
    fn raw_line_into(&mut self, buf: &mut String) -> Option<(u32, u32)> {
        let f = self.stack.last_mut()?;
        if f.pos >= f.text.len() {
            return None;
        }
        let rest = &f.text[f.pos..];
        let (line, adv) = match rest.find('\n') {
            Some(i) => (&rest[..i], i + 1),
            None => (rest, rest.len()),
        };
        f.no += 1;
        buf.clear();
        buf.push_str(strip_comment(line));
        f.pos += adv;
        Some((f.file, f.no))
    }

    /// The next line of input into `line` (its buffer reused), with `INCLUDE` statements
    /// replaced by the included lines; `false` at the end of the input.
    pub fn next_line(&mut self, line: &mut Line) -> Result<bool, ModelError> {
        loop {
            let Some((file, no)) = self.raw_line_into(&mut line.text) else {
                if self.stack.len() <= 1 {
                    return Ok(false);
                }
                self.stack.pop();
                continue;
            };
            if is_include(&line.text) {
                let text = std::mem::take(&mut line.text);
                self.include(file, no, &text)?;
                line.text = text;
                continue;
            }
            line.file = file;
            line.no = no;
            return Ok(true);
        }
    }

    /// Opens the file of an `INCLUDE` statement that starts on line `no` with `text`.
    fn include(&mut self, file: u32, no: u32, text: &str) -> Result<(), ModelError> {
        let start = text.find(|c: char| c.eq_ignore_ascii_case(&'i')).unwrap_or(0);
        let at = self.loc(file, no, start as u32 + 1);
        let rest = text.trim_start()[7..].trim_start_matches([' ', '\t', ',']);
        let path = if let Some(q) = rest.chars().next().filter(|c| *c == '\'' || *c == '"') {
            let mut path = String::new();
            let mut piece = rest[1..].to_string();
            loop {
                if let Some(end) = piece.find(q) {
                    path.push_str(piece[..end].trim());
                    break;
                }
                path.push_str(piece.trim());
                match self.raw_line() {
                    Some((_, _, next)) => piece = next,
                    None => {
                        return Err(ModelError::new(
                            Some(&at),
                            Some("INCLUDE".into()),
                            format!("the quoted path is not closed (missing {q} before the end of the file)"),
                        ));
                    }
                }
            }
            path
        } else {
            let word = rest.split_whitespace().next().unwrap_or("");
            word.to_string()
        };
        if path.is_empty() {
            return Err(ModelError::new(Some(&at), Some("INCLUDE".into()), "no file name given"));
        }
        if self.stack.len() > MAX_INCLUDE_DEPTH {
            return Err(ModelError::new(
                Some(&at),
                Some("INCLUDE".into()),
                format!("'{path}': includes nested deeper than {MAX_INCLUDE_DEPTH} (an INCLUDE cycle?)"),
            ));
        }
        let dir = self.stack.last().map(|f| f.dir.clone()).unwrap_or_default();
        let full = if Path::new(&path).is_absolute() { PathBuf::from(&path) } else { dir.join(&path) };
        let bytes = match self.preread.take(&full).map_or_else(|| read_regular(&full), Ok) {
            Ok(b) => b,
            Err(e) => {
                self.unreadable.push(full.clone());
                return Err(ModelError::new(
                    Some(&at),
                    Some("INCLUDE".into()),
                    format!("cannot read '{path}' ({}): {e}", full.display()),
                ));
            }
        };
        let shown = full.display().to_string();
        self.record(&full, shown.clone(), &bytes);
        let body = text_of(bytes);
        let idx = self.files.len() as u32;
        self.files.push(Arc::from(shown.as_str()));
        let new_dir = full.parent().map_or_else(PathBuf::new, Path::to_path_buf);
        self.stack.push(OpenFile { file: idx, dir: new_dir, text: body, pos: 0, no: 0 });
        Ok(())
    }
}
