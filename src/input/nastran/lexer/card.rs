//! Bulk-data lines into cards: small, large and free fields, continuations, tabs, each data
//! field with the file, line and column it starts at (the rules are in the parent module).

#[cfg(test)]
use std::path::PathBuf;
use std::sync::Arc;

#[cfg(test)]
use super::Reader;
use super::{Line, loc};
use crate::model::ModelError;

/// A data field of a card: its text (trimmed, case kept) and where it starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FieldRef {
    start: u32,
    end: u32,
    pub line: u32,
    pub col: u32,
}

/// A bulk data card: name and data fields in QRG order (continuation markers dropped).
#[derive(Debug, Clone)]
pub(crate) struct Card {
    /// Upper case, without the large-field `*`.
    pub name: String,
    pub file: u32,
    pub line: u32,
    /// Column of the name (1-based).
    pub col: u32,
    text: String,
    fields: Vec<FieldRef>,
}

impl Card {
    /// Number of data fields (including trailing blank ones of the last line).
    pub fn len(&self) -> usize {
        self.fields.len()
    }

    /// The text of data field `i` (0-based: QRG field 2 is 0), trimmed; empty when blank
    /// or beyond the card.
    pub fn text(&self, i: usize) -> &str {
        self.fields.get(i).map_or("", |f| &self.text[f.start as usize..f.end as usize])
    }

    /// Line and column of data field `i` (beyond the card: the card's last field, or the
    /// card's name).
    pub fn pos(&self, i: usize) -> (u32, u32) {
        match self.fields.get(i).or(self.fields.last()) {
            Some(f) => (f.line, f.col),
            None => (self.line, self.col),
        }
    }

    /// Index of the last non-blank data field + 1.
    pub fn used(&self) -> usize {
        (0..self.fields.len()).rev().find(|&i| !self.text(i).is_empty()).map_or(0, |i| i + 1)
    }
}

/// Builds cards from bulk-data lines.
#[derive(Default)]
pub(crate) struct CardBuilder {
    current: Option<Card>,
}

/// What a bulk line was.
pub(crate) enum Pushed {
    /// The line started a new card; the card before it (if any) is complete.
    New(Option<Card>),
    /// The line continued the current card (or was blank).
    Continued,
}

/// Splits `s` at `,` into trimmed items with their 0-based start columns (in chars).
fn free_items(s: &str) -> Vec<(usize, &str)> {
    let ascii = s.is_ascii();
    let mut out = Vec::with_capacity(10);
    let mut start = 0usize;
    for piece in s.split(',') {
        let lead = piece.len() - piece.trim_start().len();
        let col = if ascii { start + lead } else { s[..start + lead].chars().count() };
        out.push((col, piece.trim_matches(|c: char| c == ' ' || c == '\t')));
        start += piece.len() + 1;
    }
    out
}

/// Expands tabs to the next multiple of 8 columns (a fixed-field line).
fn expand_tabs(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 16);
    let mut col = 0usize;
    for c in s.chars() {
        if c == '\t' {
            let next = (col / 8 + 1) * 8;
            out.extend(std::iter::repeat_n(' ', next - col));
            col = next;
        } else {
            out.push(c);
            col += 1;
        }
    }
    out
}

/// The chars `from..to` of `s` (by char position), as a sub-slice.
fn char_slice(s: &str, from: usize, to: usize) -> &str {
    if s.is_ascii() {
        let n = s.len();
        return &s[from.min(n)..to.min(n)];
    }
    let mut idx = s.char_indices().map(|(i, _)| i).chain(std::iter::once(s.len()));
    let a = idx.clone().nth(from).unwrap_or(s.len());
    let b = idx.nth(to).unwrap_or(s.len()).max(a);
    &s[a..b]
}

/// The error of a bulk line.
pub(crate) fn line_error(files: &[Arc<str>], line: &Line, col: u32, msg: impl Into<String>) -> ModelError {
    ModelError::new(Some(&loc(files, line.file, line.no, col)), None, msg)
}

/// True for a valid card name: a letter, then letters, digits or `_`.
fn valid_name(name: &str) -> bool {
    let mut c = name.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic()) && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

impl CardBuilder {
    /// Adds one bulk line (comment already stripped).
    pub fn push(&mut self, files: &[Arc<str>], line: &Line) -> Result<Pushed, ModelError> {
        let raw = line.text.as_str();
        if raw.trim().is_empty() {
            return Ok(Pushed::Continued);
        }
        let free = raw.contains(',');
        let expanded;
        let s = if !free && raw.contains('\t') {
            expanded = expand_tabs(raw);
            expanded.as_str()
        } else {
            raw
        };
        // (column, text) of the data fields; the name or marker field apart
        let mut items: [(usize, &str); 8] = [(0, ""); 8];
        let mut n_items = 0;
        let first: &str;
        let first_col: usize;
        let large_line: bool;
        if free {
            let parts = free_items(raw);
            first_col = parts[0].0;
            first = parts[0].1;
            large_line = first.ends_with('*') || first.starts_with('*');
            let max = if large_line { 5 } else { 9 };
            if parts.len() > max + 1 {
                return Err(line_error(
                    files,
                    line,
                    parts[max + 1].0 as u32 + 1,
                    format!(
                        "free-field line with {} fields: at most {} (the name or continuation marker, {} data \
                         fields, the continuation field); put the rest on a continuation line",
                        parts.len(),
                        max + 1,
                        max - 1
                    ),
                ));
            }
            // the last item of a full line is the continuation field: dropped
            for &(col, t) in parts.iter().skip(1).take(max - 1) {
                items[n_items] = (col, t);
                n_items += 1;
            }
        } else {
            let head = char_slice(s, 0, 8);
            first_col = head.len() - head.trim_start().len();
            first = head.trim();
            large_line = first.ends_with('*') || first.starts_with('*');
            let (count, width) = if large_line { (4, 16) } else { (8, 8) };
            for k in 0..count {
                let a = 8 + width * k;
                let t = char_slice(s, a, a + width);
                let lead = t.len() - t.trim_start().len();
                items[n_items] = (a + lead, t.trim());
                n_items += 1;
            }
        }
        let per_line = if large_line { 4 } else { 8 };
        while n_items < per_line {
            let col = if n_items == 0 { 8 } else { items[n_items - 1].0 + 1 };
            items[n_items] = (col, "");
            n_items += 1;
        }
        let items = &items[..n_items];
        let continuation = first.is_empty() || first.starts_with('+') || first.starts_with('*');
        if continuation {
            let Some(card) = self.current.as_mut() else {
                return Err(line_error(
                    files,
                    line,
                    first_col as u32 + 1,
                    "continuation line without a card before it (a blank first field or a '+'/'*' marker \
                     continues the card above)",
                ));
            };
            for &(col, t) in items {
                add_field(card, line, col, t);
            }
            return Ok(Pushed::Continued);
        }
        let name = first.trim_end_matches('*').to_ascii_uppercase();
        if !valid_name(&name) {
            return Err(line_error(
                files,
                line,
                first_col as u32 + 1,
                format!("'{first}' is not a bulk data card name (a letter, then letters or digits)"),
            ));
        }
        let mut card = Card {
            name,
            file: line.file,
            line: line.no,
            col: first_col as u32 + 1,
            text: String::with_capacity(64),
            fields: Vec::with_capacity(per_line),
        };
        for &(col, t) in items {
            add_field(&mut card, line, col, t);
        }
        Ok(Pushed::New(self.current.replace(card)))
    }

    /// True when the card being built is called `name`.
    pub fn current_is(&self, name: &str) -> bool {
        self.current.as_ref().is_some_and(|c| c.name == name)
    }

    /// The card being built, which is complete once the input ends.
    pub fn finish(&mut self) -> Option<Card> {
        self.current.take()
    }
}

fn add_field(card: &mut Card, line: &Line, col: usize, t: &str) {
    let start = card.text.len() as u32;
    card.text.push_str(t);
    card.fields.push(FieldRef { start, end: card.text.len() as u32, line: line.no, col: col as u32 + 1 });
}

/// Test-only and internal helper: all cards of bulk text (no sections, no includes).
#[cfg(test)]
pub(crate) fn cards_of(text: &str) -> Result<Vec<Card>, ModelError> {
    let mut reader = Reader::new(text.to_string(), "t.bdf", PathBuf::new());
    let mut b = CardBuilder::default();
    let mut out = Vec::new();
    let mut line = Line { file: 0, no: 0, text: String::new() };
    while reader.next_line(&mut line)? {
        if let Pushed::New(Some(c)) = b.push(&reader.files, &line)? {
            out.push(c);
        }
    }
    out.extend(b.finish());
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(c: &Card) -> Vec<&str> {
        (0..c.used()).map(|i| c.text(i)).collect()
    }

    #[test]
    fn small_large_and_free_fields_give_the_same_card() {
        let small = "GRID           2       0     1.0    -2.0     3.0       0     136\n";
        let large = "GRID*                  2               0             1.0            -2.0\n\
                     *                    3.0               0             136\n";
        let free = "GRID,2,0,1.0,-2.0,3.0,0,136\n";
        let free_large = "GRID*,2,0,1.0,-2.0\n*,3.0,0,136\n";
        for t in [small, large, free, free_large] {
            let cards = cards_of(t).expect("parses");
            assert_eq!(cards.len(), 1, "{t}");
            assert_eq!(cards[0].name, "GRID");
            assert_eq!(texts(&cards[0]), ["2", "0", "1.0", "-2.0", "3.0", "0", "136"], "{t}");
        }
    }

    #[test]
    fn continuations_with_and_without_markers_fill_fields_10_on() {
        let t = "CORD2R  1               .0      .0      .0      .0      .0      1.      +C1\n\
                 +C1     .96593  -.25882 .0\n\
                 $ comment between cards\n\
                 CONM2         21      11       02.5900-3     0.0     0.0     0.0        +\n\
                 \x20       2.5900-3     0.02.5900-3\n\
                 PCOMP,6\n,1,0.1\n";
        let cards = cards_of(t).expect("parses");
        assert_eq!(cards.len(), 3);
        assert_eq!(cards[0].text(8), ".96593");
        assert_eq!(cards[0].text(9), "-.25882");
        assert_eq!(cards[1].text(3), "2.5900-3");
        assert_eq!(cards[1].text(8), "2.5900-3");
        assert_eq!(cards[1].text(9), "0.0");
        assert_eq!(cards[1].text(10), "2.5900-3");
        // free field: the parent line pads to 8 data fields
        assert_eq!(cards[2].text(8), "1");
        assert_eq!(cards[2].text(9), "0.1");
        // positions: line and column of a field
        assert_eq!(cards[1].pos(8), (5, 9));
    }

    #[test]
    fn tabs_advance_to_the_next_field() {
        let t = "FLFACT  3       4774.30\t4815.56\t4856.29\n";
        let c = cards_of(t).expect("parses");
        assert_eq!(texts(&c[0]), ["3", "4774.30", "4815.56", "4856.29"]);
    }

    #[test]
    fn a_continuation_without_a_parent_is_an_error() {
        let e = cards_of("+C1     1.0\n").expect_err("orphan");
        assert_eq!(
            e.to_string(),
            "t.bdf:1:1: continuation line without a card before it (a blank first field or a '+'/'*' \
             marker continues the card above)"
        );
        let e = cards_of("GRID,1,,0.,0.,0.,,,,,,\n").expect_err("long line");
        assert_eq!(
            e.to_string(),
            "t.bdf:1:22: free-field line with 12 fields: at most 10 (the name or continuation marker, 8 \
             data fields, the continuation field); put the rest on a continuation line"
        );
        let e = cards_of("1GRID   1\n").expect_err("name");
        assert_eq!(
            e.to_string(),
            "t.bdf:1:1: '1GRID' is not a bulk data card name (a letter, then letters or digits)"
        );
    }

    #[test]
    fn non_ascii_text_does_not_split_characters() {
        let c = cards_of("GRID    1       0       1.0é     2.0\n").expect("parses");
        assert_eq!(c[0].text(2), "1.0é");
        assert_eq!(c[0].text(3), "2.0");
    }
}
