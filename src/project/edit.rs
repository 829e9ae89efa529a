//! Write-back of interactive edits to `project.toml`, keeping the engineer's comments, key
//! order and layout (`toml_edit` works on the file's own syntax tree, so only the edited
//! values change).
//!
//! Every edit:
//! 1. reads the current file text (the *previous* text, returned for undo),
//! 2. changes only the edited values in the document (each new value keeps the old value's
//!    surrounding whitespace and trailing comment),
//! 3. re-parses the new text with [`super::file::parse`] and refuses the edit with that
//!    message if it does not load (a file that does not load is never written),
//! 4. writes it atomically: a temporary file in the same folder, flushed, then renamed over
//!    `project.toml` (a watcher never sees a half-written file).
//!
//! Undo is [`restore`] with the previous text of an [`Edit`]: it writes those bytes back
//! exactly.

use std::io::Write;
use std::path::{Path, PathBuf};

use toml_edit::{DocumentMut, Item, TableLike, Value};

use super::ProjectError;
use super::file;

/// The result of an applied edit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    /// `project.toml` as it was before the edit (give it to [`restore`] to undo).
    pub previous: String,
    /// `project.toml` as written.
    pub text: String,
}

/// A new `[damping]` model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DampingEdit {
    /// `rayleigh = { fit = [[f1_hz, xi1], [f2_hz, xi2]] }` (frequencies in Hz, ratios).
    RayleighFit { f1_hz: f64, xi1: f64, f2_hz: f64, xi2: f64 },
    /// `rayleigh = { a = .., b = .. }` (a in 1/s, b in s).
    Rayleigh { a: f64, b: f64 },
    /// `constant = ξ`.
    Constant(f64),
}

/// One sea-state field of a `[[case]]` (sea cases).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CaseField {
    /// `sea.hs`, significant wave height (m).
    Hs(f64),
    /// `sea.tp`, peak period (s).
    Tp(f64),
    /// `sea.gamma`, JONSWAP peak enhancement; `None` removes the key (default from Tp/√Hs).
    Gamma(Option<f64>),
    /// `heading_deg` (deg).
    HeadingDeg(f64),
    /// `speed_kn` (kn).
    SpeedKn(f64),
    /// `duration_h` (h).
    DurationH(f64),
}

impl CaseField {
    /// The key as written in the file (`sea.hs`, `heading_deg`, …).
    pub fn key(self) -> &'static str {
        match self {
            CaseField::Hs(_) => "sea.hs",
            CaseField::Tp(_) => "sea.tp",
            CaseField::Gamma(_) => "sea.gamma",
            CaseField::HeadingDeg(_) => "heading_deg",
            CaseField::SpeedKn(_) => "speed_kn",
            CaseField::DurationH(_) => "duration_h",
        }
    }
}

fn project_file(dir: &Path) -> PathBuf {
    dir.join("project.toml")
}

fn read(file: &Path) -> Result<String, ProjectError> {
    std::fs::read_to_string(file).map_err(|e| ProjectError::io(file, "cannot read", e))
}

fn document(file: &Path, text: &str) -> Result<DocumentMut, ProjectError> {
    text.parse::<DocumentMut>().map_err(|e| {
        let (line, col) = e.span().map_or((1, 1), |s| {
            let before = &text[..s.start.min(text.len())];
            (
                before.matches('\n').count() + 1,
                before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
            )
        });
        ProjectError::project_file(format!("{}:{line}:{col}: {}", file.display(), e.message()))
    })
}

/// A TOML number: an integer when the old value was one and the new value is integral
/// (so `heading_deg = 90` stays an integer), else a float.
fn number(x: f64, like: Option<&Value>) -> Value {
    if like.is_some_and(Value::is_integer) && x.fract() == 0.0 && x.abs() < 9.0e15 {
        Value::from(x as i64)
    } else {
        Value::from(x)
    }
}

/// Sets `key` in `table` to `value`, keeping the old value's decor (spacing, trailing
/// comment) and the key's position; a new key is appended.
fn set_value(table: &mut dyn TableLike, key: &str, value: Value) {
    let mut value = value;
    if let Some(old) = table.get(key).and_then(Item::as_value) {
        *value.decor_mut() = old.decor().clone();
    }
    match table.get_mut(key) {
        Some(item @ Item::Value(_)) => *item = Item::Value(value),
        Some(item) => {
            // A sub-table replaced by a value: the value goes where the table was.
            *item = Item::Value(value);
        }
        None => {
            // Appending to `{ a = 1, b = 2 }`: the last value's trailing space goes after the
            // new one (`b = 2, c = 3 }`, not `b = 2 , c = 3}`).
            let last_suffix = table.iter_mut().last().and_then(|(_, item)| {
                let v = item.as_value_mut()?;
                let s = v.decor().suffix().and_then(|r| r.as_str()).map(str::to_string)?;
                (!s.is_empty() && s.trim().is_empty()).then(|| {
                    v.decor_mut().set_suffix("");
                    s
                })
            });
            if let Some(s) = last_suffix {
                value.decor_mut().set_suffix(s);
            }
            table.insert(key, Item::Value(value));
        }
    }
}

/// Replaces the damping model key `old` by `new` = `value`, keeping `old`'s comments above
/// it and after it (the engineer's notes stay where they were).
fn replace_key(table: &mut dyn TableLike, old: &str, new: &str, value: Value) {
    let key_decor = table.key(old).map(|k| k.leaf_decor().clone());
    let mut value = value;
    if let Some(v) = table.get(old).and_then(Item::as_value) {
        *value.decor_mut() = v.decor().clone();
    }
    table.remove(old);
    table.insert(new, Item::Value(value));
    if let (Some(d), Some(mut k)) = (key_decor, table.key_mut(new)) {
        *k.leaf_decor_mut() = d;
    }
}

fn set_number(table: &mut dyn TableLike, key: &str, x: f64) {
    let v = number(x, table.get(key).and_then(Item::as_value));
    set_value(table, key, v);
}

fn not_finite(what: &str, x: f64) -> Option<ProjectError> {
    (!x.is_finite())
        .then(|| ProjectError::project_file(format!("refused: {what} = {x} is not a finite number")))
}

/// The new text of `text` with `[damping]` set to `edit` (not validated).
pub fn damping_text(file: &Path, text: &str, edit: &DampingEdit) -> Result<String, ProjectError> {
    let values: Vec<(&str, f64)> = match *edit {
        DampingEdit::RayleighFit { f1_hz, xi1, f2_hz, xi2 } => {
            vec![("f1_hz", f1_hz), ("xi1", xi1), ("f2_hz", f2_hz), ("xi2", xi2)]
        }
        DampingEdit::Rayleigh { a, b } => vec![("a", a), ("b", b)],
        DampingEdit::Constant(x) => vec![("constant", x)],
    };
    if let Some(e) = values.iter().find_map(|(k, x)| not_finite(&format!("[damping] {k}"), *x)) {
        return Err(e);
    }
    let mut doc = document(file, text)?;
    let Some(damping) = doc.get_mut("damping").and_then(Item::as_table_like_mut) else {
        return Err(ProjectError::project_file(format!(
            "{}: refused: no [damping] table to edit",
            file.display()
        )));
    };
    // Exactly one model may be given: the old one (if another) makes way for the new one,
    // which takes its place and comments.
    let keep = if matches!(edit, DampingEdit::Constant(_)) { "constant" } else { "rayleigh" };
    let placeholder = || Value::InlineTable(toml_edit::InlineTable::new());
    for other in ["rayleigh", "constant", "per_mode"] {
        if other != keep && damping.contains_key(other) {
            if damping.contains_key(keep) {
                damping.remove(other);
            } else {
                replace_key(damping, other, keep, placeholder());
            }
        }
    }
    match *edit {
        DampingEdit::Constant(x) => set_number(damping, "constant", x),
        DampingEdit::RayleighFit { f1_hz, xi1, f2_hz, xi2 } => {
            let mut fit = toml_edit::Array::new();
            for (f, x) in [(f1_hz, xi1), (f2_hz, xi2)] {
                let mut pair = toml_edit::Array::new();
                pair.push(f);
                pair.push(x);
                fit.push(pair);
            }
            rayleigh_table(damping, &["a", "b"], "fit", Value::Array(fit));
        }
        DampingEdit::Rayleigh { a, b } => {
            rayleigh_table(damping, &["fit"], "a", Value::from(a));
            if let Some(r) = damping.get_mut("rayleigh").and_then(Item::as_table_like_mut) {
                set_value(r, "b", Value::from(b));
            }
        }
    }
    Ok(doc.to_string())
}

/// Sets `key` of the `rayleigh` table (inline or not) to `value`, dropping `drop` keys; a
/// missing `rayleigh` becomes `rayleigh = { key = value }`.
fn rayleigh_table(damping: &mut dyn TableLike, drop: &[&str], key: &str, value: Value) {
    if let Some(r) = damping.get_mut("rayleigh").and_then(Item::as_table_like_mut) {
        for d in drop {
            r.remove(d);
        }
        set_value(r, key, value);
        return;
    }
    let mut t = toml_edit::InlineTable::new();
    t.insert(key, value);
    damping.remove("rayleigh");
    damping.insert("rayleigh", Item::Value(Value::InlineTable(t)));
}

/// The new text of `text` with the fields of `[[case]]` `case` set (not validated).
pub fn case_text(file: &Path, text: &str, case: &str, fields: &[CaseField]) -> Result<String, ProjectError> {
    for f in fields {
        let x = match *f {
            CaseField::Hs(x)
            | CaseField::Tp(x)
            | CaseField::HeadingDeg(x)
            | CaseField::SpeedKn(x)
            | CaseField::DurationH(x)
            | CaseField::Gamma(Some(x)) => x,
            CaseField::Gamma(None) => 0.0,
        };
        if let Some(e) = not_finite(&format!("[[case]] \"{case}\" {}", f.key()), x) {
            return Err(e);
        }
    }
    let mut doc = document(file, text)?;
    let names = || -> Vec<String> {
        text.parse::<DocumentMut>()
            .ok()
            .and_then(|d| {
                d.get("case").and_then(Item::as_array_of_tables).map(|a| {
                    a.iter()
                        .filter_map(|t| t.get("name").and_then(Item::as_str).map(|s| format!("\"{s}\"")))
                        .collect()
                })
            })
            .unwrap_or_default()
    };
    let table = doc
        .get_mut("case")
        .and_then(Item::as_array_of_tables_mut)
        .and_then(|a| a.iter_mut().find(|t| t.get("name").and_then(Item::as_str) == Some(case)));
    let Some(table) = table else {
        return Err(ProjectError::project_file(format!(
            "{}: refused: no [[case]] named \"{case}\" (cases: {})",
            file.display(),
            names().join(", ")
        )));
    };
    for f in fields {
        match *f {
            CaseField::HeadingDeg(x) => set_number(table, "heading_deg", x),
            CaseField::SpeedKn(x) => set_number(table, "speed_kn", x),
            CaseField::DurationH(x) => set_number(table, "duration_h", x),
            CaseField::Hs(_) | CaseField::Tp(_) | CaseField::Gamma(_) => {
                let Some(sea) = table.get_mut("sea").and_then(Item::as_table_like_mut) else {
                    return Err(ProjectError::project_file(format!(
                        "{}: refused: [[case]] \"{case}\" has no sea table ({} applies to sea cases)",
                        file.display(),
                        f.key()
                    )));
                };
                match *f {
                    CaseField::Hs(x) => set_number(sea, "hs", x),
                    CaseField::Tp(x) => set_number(sea, "tp", x),
                    CaseField::Gamma(Some(x)) => set_number(sea, "gamma", x),
                    _ => {
                        sea.remove("gamma");
                    }
                }
            }
        }
    }
    Ok(doc.to_string())
}

/// Refuses `text` unless it loads as the project in `dir`.
fn validate(dir: &Path, file: &Path, text: &str) -> Result<(), ProjectError> {
    file::parse(dir, file, text).map(drop).map_err(|e| e.within("refused, the edited file would not load"))
}

/// Writes `text` to `file` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(file: &Path, text: &str) -> Result<(), ProjectError> {
    let io = |e: std::io::Error, what: &'static str| ProjectError::io(file, what, e);
    let name = file.file_name().map_or_else(|| "project.toml".into(), |n| n.to_string_lossy().into_owned());
    let tmp = file.with_file_name(format!(".{name}.deckspec-edit-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(|e| io(e, "cannot create the temporary file"))?;
        f.write_all(text.as_bytes()).map_err(|e| io(e, "cannot write the temporary file"))?;
        f.sync_all().map_err(|e| io(e, "cannot flush the temporary file"))?;
        // Keep the file's permissions.
        if let Ok(meta) = std::fs::metadata(file) {
            std::fs::set_permissions(&tmp, meta.permissions())
                .map_err(|e| io(e, "cannot set permissions"))?;
        }
        std::fs::rename(&tmp, file).map_err(|e| io(e, "cannot replace the file"))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn apply(
    dir: &Path,
    change: impl FnOnce(&Path, &str) -> Result<String, ProjectError>,
) -> Result<Edit, ProjectError> {
    let file = project_file(dir);
    let previous = read(&file)?;
    let text = change(&file, &previous)?;
    validate(dir, &file, &text)?;
    if text != previous {
        write_atomic(&file, &text)?;
    }
    Ok(Edit { previous, text })
}

/// Sets the `[damping]` of the project in `dir` and writes `project.toml` (validated,
/// atomic). Returns the previous text for undo.
pub fn set_damping(dir: &Path, edit: &DampingEdit) -> Result<Edit, ProjectError> {
    apply(dir, |file, text| damping_text(file, text, edit))
}

/// Sets sea-state fields of the `[[case]]` named `case` of the project in `dir` and writes
/// `project.toml` (validated, atomic; all fields or none). Returns the previous text.
pub fn set_case(dir: &Path, case: &str, fields: &[CaseField]) -> Result<Edit, ProjectError> {
    apply(dir, |file, text| case_text(file, text, case, fields))
}

/// Undo: writes `previous` (an [`Edit::previous`]) back byte-for-byte, if it still loads.
pub fn restore(dir: &Path, previous: &str) -> Result<(), ProjectError> {
    let file = project_file(dir);
    validate(dir, &file, previous)?;
    write_atomic(&file, previous)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"# a project
[model]
file = "mast.inp"   # the model
modes = 4
base = "DECK"

[damping]
# fitted pair
rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02]] }   # keep me

[[case]]
name = "a"
sea = { spectrum = "jonswap", hs = 5.0, tp = 9.0 }  # design
vessel = { length_m = 120.0, beam_m = 20.0, draught_m = 7.5, block_coefficient = 0.7, gm_m = 1.5 }
crane_position = [20.0, -6.0, 12.0]
heading_deg = 90   # beam
speed_kn = 0
duration_h = 3

[[case]]
name = "b"
sea = { spectrum = "pm", hs = 1.0, tp = 4.0 }
vessel = { length_m = 120.0, beam_m = 20.0, draught_m = 7.5, block_coefficient = 0.7, gm_m = 1.5 }
crane_position = [20.0, -6.0, 12.0]
heading_deg = 0
duration_h = 3

[[output]]
name = "tip"
node = 2
quantity = "displacement"
"#;

    fn project() -> tempfile::TempDir {
        let d = tempfile::tempdir().expect("temp dir");
        std::fs::write(d.path().join("mast.inp"), "*NODE\n1, 0, 0, 0\n").expect("write model");
        std::fs::write(d.path().join("project.toml"), TEXT).expect("write project");
        d
    }

    fn current(d: &tempfile::TempDir) -> String {
        std::fs::read_to_string(d.path().join("project.toml")).expect("read back")
    }

    /// Lines of `a` and `b` that differ (both must have the same line count).
    fn changed_lines(a: &str, b: &str) -> Vec<(String, String)> {
        assert_eq!(a.lines().count(), b.lines().count(), "line count changed:\n{b}");
        a.lines().zip(b.lines()).filter(|(x, y)| x != y).map(|(x, y)| (x.into(), y.into())).collect()
    }

    #[test]
    fn sea_fields_change_only_their_values() {
        let d = project();
        let e = set_case(
            d.path(),
            "a",
            &[CaseField::Hs(6.5), CaseField::Tp(10.0), CaseField::HeadingDeg(45.0), CaseField::SpeedKn(4.5)],
        )
        .expect("edit applies");
        assert_eq!(e.previous, TEXT);
        assert_eq!(current(&d), e.text);
        let diff = changed_lines(TEXT, &e.text);
        assert_eq!(
            diff,
            vec![
                (
                    "sea = { spectrum = \"jonswap\", hs = 5.0, tp = 9.0 }  # design".to_string(),
                    "sea = { spectrum = \"jonswap\", hs = 6.5, tp = 10.0 }  # design".to_string()
                ),
                ("heading_deg = 90   # beam".into(), "heading_deg = 45   # beam".into()),
                ("speed_kn = 0".into(), "speed_kn = 4.5".into()),
            ]
        );
        let p = file::parse(d.path(), &d.path().join("project.toml"), &e.text).expect("loads");
        let file::CaseKind::Sea { sea, heading_deg, speed_kn, .. } = &p.cases[0].kind else {
            panic!("sea case expected");
        };
        assert_eq!((sea.hs, sea.tp, *heading_deg, *speed_kn), (6.5, 10.0, 45.0, 4.5));
        // Case "b" untouched.
        let file::CaseKind::Sea { sea, .. } = &p.cases[1].kind else { panic!("sea case expected") };
        assert_eq!((sea.hs, sea.tp), (1.0, 4.0));
    }

    #[test]
    fn gamma_is_added_and_removed() {
        let d = project();
        let e = set_case(d.path(), "a", &[CaseField::Gamma(Some(2.5))]).expect("gamma added");
        assert!(
            e.text.contains("sea = { spectrum = \"jonswap\", hs = 5.0, tp = 9.0, gamma = 2.5 }  # design")
        );
        let e2 = set_case(d.path(), "a", &[CaseField::Gamma(None)]).expect("gamma removed");
        assert!(!e2.text.contains("gamma"));
        // Gamma on a PM case does not load: refused, file unchanged.
        let before = current(&d);
        let err = set_case(d.path(), "b", &[CaseField::Gamma(Some(2.0))]).expect_err("refused");
        assert!(err.to_string().contains("gamma applies to spectrum = \"jonswap\" only"), "{err}");
        assert_eq!(current(&d), before);
    }

    #[test]
    fn damping_forms_keep_comments() {
        let d = project();
        let e = set_damping(
            d.path(),
            &DampingEdit::RayleighFit { f1_hz: 0.5, xi1: 0.03, f2_hz: 10.0, xi2: 0.02 },
        )
        .expect("fit edit");
        let diff = changed_lines(TEXT, &e.text);
        assert_eq!(diff.len(), 1, "{diff:?}");
        assert_eq!(diff[0].1, "rayleigh = { fit = [[0.5, 0.03], [10.0, 0.02]] }   # keep me");
        let e = set_damping(d.path(), &DampingEdit::Rayleigh { a: 0.1, b: 0.002 }).expect("a/b edit");
        assert!(e.text.contains("rayleigh = { a = 0.1, b = 0.002 }   # keep me"), "{}", e.text);
        let e = set_damping(d.path(), &DampingEdit::Constant(0.015)).expect("constant edit");
        assert!(e.text.contains("# fitted pair\nconstant = 0.015   # keep me\n"), "{}", e.text);
        assert!(!e.text.contains("rayleigh"));
        let p = file::parse(d.path(), &d.path().join("project.toml"), &e.text).expect("loads");
        assert_eq!(p.damping, crate::response::damping::Damping::Constant(0.015));
        // And back to a fit from a constant.
        let e = set_damping(
            d.path(),
            &DampingEdit::RayleighFit { f1_hz: 1.0, xi1: 0.02, f2_hz: 20.0, xi2: 0.02 },
        )
        .expect("fit again");
        let p = file::parse(d.path(), &d.path().join("project.toml"), &e.text).expect("loads");
        assert_eq!(
            p.damping,
            crate::response::damping::Damping::RayleighFit { f1_hz: 1.0, xi1: 0.02, f2_hz: 20.0, xi2: 0.02 }
        );
        // Everything but [damping] is as it was.
        let tail = |s: &str| s[s.find("[[case]]").expect("cases")..].to_string();
        assert_eq!(tail(&e.text), tail(TEXT));
        assert!(e.text.starts_with("# a project\n[model]\nfile = \"mast.inp\"   # the model\n"));
    }

    #[test]
    fn undo_restores_bytes() {
        let d = project();
        let e1 = set_case(d.path(), "b", &[CaseField::Hs(2.0), CaseField::DurationH(1.5)]).expect("edit 1");
        let e2 = set_damping(d.path(), &DampingEdit::Constant(0.05)).expect("edit 2");
        restore(d.path(), &e2.previous).expect("undo 2");
        assert_eq!(current(&d), e1.text);
        restore(d.path(), &e1.previous).expect("undo 1");
        assert_eq!(current(&d).as_bytes(), TEXT.as_bytes());
        // No temporary file left behind.
        let names: Vec<_> = std::fs::read_dir(d.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn invalid_values_are_refused_with_a_message() {
        let d = project();
        let cases: Vec<(Result<Edit, ProjectError>, &str)> = vec![
            (
                set_case(d.path(), "a", &[CaseField::Hs(-1.0)]),
                "hs = -1 m and tp = 9 s must be finite and > 0",
            ),
            (set_case(d.path(), "a", &[CaseField::Tp(f64::NAN)]), "sea.tp = NaN is not a finite number"),
            (set_case(d.path(), "a", &[CaseField::SpeedKn(-3.0)]), "speed_kn (≥ 0)"),
            (set_case(d.path(), "a", &[CaseField::DurationH(0.0)]), "duration_h = 0 must be finite and > 0"),
            (
                set_case(d.path(), "zz", &[CaseField::Hs(1.0)]),
                "no [[case]] named \"zz\" (cases: \"a\", \"b\")",
            ),
            (set_damping(d.path(), &DampingEdit::Constant(1.5)), "the ratio must lie in (0, 1)"),
            (
                set_damping(
                    d.path(),
                    &DampingEdit::RayleighFit { f1_hz: 0.0, xi1: 0.02, f2_hz: 1.0, xi2: 0.02 },
                ),
                "f1_hz = 0 must be finite and > 0",
            ),
        ];
        for (r, want) in cases {
            let e = r.expect_err("refused");
            assert!(e.to_string().contains(want), "{e} does not contain {want}");
            assert!(e.to_string().contains("refused"), "{e}");
        }
        assert_eq!(current(&d), TEXT, "a refused edit never writes");
    }

    #[test]
    fn sea_as_a_sub_table_and_a_broken_file() {
        let d = project();
        let text = TEXT
            .replacen("sea = { spectrum = \"jonswap\", hs = 5.0, tp = 9.0 }  # design\n", "", 1)
            .replacen(
                "duration_h = 3\n",
                "duration_h = 3\n[case.sea]  # as a table\nspectrum = \"jonswap\"\nhs = 5.0 # m\ntp = 9.0\n",
                1,
            );
        std::fs::write(d.path().join("project.toml"), &text).expect("write");
        let e = set_case(d.path(), "a", &[CaseField::Hs(3.0)]).expect("sub-table edit");
        assert!(e.text.contains("hs = 3.0 # m\n"), "{}", e.text);
        std::fs::write(d.path().join("project.toml"), "[model\n").expect("write broken");
        let err = set_case(d.path(), "a", &[CaseField::Hs(3.0)]).expect_err("broken file");
        assert!(err.to_string().contains("project.toml:1:"), "{err}");
    }
}
