//! `project.toml` read strictly (issue #15, findings 16 and 21): fixed-length arrays of the
//! wrong length are errors at their line:col (never cut short), a table without `name` is
//! blamed by its own header, and a referenced "file" that is a folder or a device is named for
//! what it is, not reported as missing.

use std::path::Path;

use crate::common::tutorial_copy;

/// The error of the tutorial's `project.toml` with `from` replaced by `to`, the file's path
/// shown as `P`.
fn err(dir: &Path, from: &str, to: &str) -> String {
    let file = dir.join("project.toml");
    let text = std::fs::read_to_string(&file).expect("read");
    assert!(text.contains(from), "{from:?} not in project.toml");
    let bad = text.replacen(from, to, 1);
    match deckspec::project::file::parse(dir, &file, &bad) {
        Err(e) if e.exit_code() == 2 => e.to_string().replace(&file.display().to_string(), "P"),
        other => panic!("expected an input error, got {other:?}"),
    }
}

/// 1-based line of the first line of the tutorial's `project.toml` that starts with `start`.
fn line_of(dir: &Path, start: &str) -> usize {
    let text = std::fs::read_to_string(dir.join("project.toml")).expect("read");
    text.lines().position(|l| l.starts_with(start)).expect("line") + 1
}

#[test]
fn arrays_of_the_wrong_length_are_errors_at_their_position() {
    let (_tmp, dir) = tutorial_copy();
    let fit = "rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02]] }";
    // The b5df244 reader took the first two pairs and the first three numbers silently.
    assert_eq!(
        err(&dir, fit, "rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02], [1.0, 0.02, 0.9]] }"),
        "P:12:20: [damping] rayleigh fit: expected 2 pairs [[f1_hz, xi1], [f2_hz, xi2]], found 3"
    );
    assert_eq!(
        err(&dir, fit, "rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02, 0.9]] }"),
        "P:12:34: [damping] rayleigh fit: pair 2: expected 2 numbers [f_hz, xi], found 3"
    );
    assert_eq!(
        err(&dir, fit, "rayleigh = { fit = [[1.0], [20.0, 0.02]] }"),
        "P:12:21: [damping] rayleigh fit: pair 1: expected 2 numbers [f_hz, xi], found 1"
    );
    assert_eq!(
        err(&dir, fit, "rayleigh = { fit = [[1.0, 0.02]] }"),
        "P:12:20: [damping] rayleigh fit: expected 2 pairs [[f1_hz, xi1], [f2_hz, xi2]], found 1"
    );
    let crane = line_of(&dir, "crane_position");
    assert_eq!(
        err(&dir, "crane_position = [20.0, -6.0, 12.0]", "crane_position = [20.0, -6.0, 12.0, 4.0]"),
        format!(
            "P:{crane}:18: [[case]] \"design sea, beam\": crane_position: expected 3 numbers [x, y, z] (m), found 4"
        )
    );
    assert_eq!(
        err(&dir, "crane_position = [20.0, -6.0, 12.0]", "crane_position = [20.0, -6.0]"),
        format!(
            "P:{crane}:18: [[case]] \"design sea, beam\": crane_position: expected 3 numbers [x, y, z] (m), found 2"
        )
    );
    assert_eq!(
        err(&dir, "mass = \"consistent\"", "mass = \"consistent\"\nbase_point = [0.0, 0.0, 0.0, 1.0]"),
        "P:9:14: [model] base_point: expected 3 numbers [x, y, z] (m), found 4"
    );
    assert_eq!(
        err(&dir, "mass = \"consistent\"", "mass = \"consistent\"\nbase_point = []"),
        "P:9:14: [model] base_point: expected 3 numbers [x, y, z] (m), found 0"
    );
    // The right lengths still read (integers as numbers too).
    let file = dir.join("project.toml");
    let text = std::fs::read_to_string(&file).expect("read");
    let good = text.replacen("mass = \"consistent\"", "mass = \"consistent\"\nbase_point = [0, 0, 1]", 1);
    let p = deckspec::project::file::parse(&dir, &file, &good).expect("valid");
    assert_eq!(p.model.base_point_m, Some([0.0, 0.0, 1.0]));
}

#[test]
fn a_table_without_name_is_blamed_by_its_own_header() {
    let (_tmp, dir) = tutorial_copy();
    // The first [[case]] and the first [[output]]: b5df244 named the table above them
    // ("missing key "name" in [options]", "… in [[case]]").
    let case = line_of(&dir, "[[case]]");
    assert_eq!(
        err(&dir, "[[case]]\nname = \"design sea, beam\"\n", "[[case]]\n"),
        format!("P:{case}:1: missing key \"name\" in [[case]]")
    );
    let output = line_of(&dir, "[[output]]");
    assert_eq!(
        err(&dir, "[[output]]\nname = \"lamp displacement\"\n", "[[output]]\n"),
        format!("P:{output}:1: missing key \"name\" in [[output]]")
    );
    // A header with a comment holding a bracket keeps its own name.
    assert_eq!(
        err(&dir, "[[output]]\nname = \"lamp displacement\"\n", "[[output]]   # lamp [node 13]\n"),
        format!("P:{output}:1: missing key \"name\" in [[output]]")
    );
}

#[cfg(unix)]
#[test]
fn a_folder_or_a_device_named_as_a_file_is_called_what_it_is() {
    let (_tmp, dir) = tutorial_copy();
    assert_eq!(
        err(&dir, "file = \"mast.inp\"", "file = \".\""),
        format!("P:5:8: [model] file: file \".\" is a folder, not a file ({})", dir.join(".").display())
    );
    assert_eq!(
        err(&dir, "file = \"mast.inp\"", "file = \"/dev/zero\""),
        "P:5:8: [model] file: file \"/dev/zero\" is not a regular file (a character device) (/dev/zero)"
    );
    std::os::unix::fs::symlink(dir.join("gone.csv"), dir.join("link.csv")).expect("symlink");
    std::fs::write(dir.join("psd.csv"), "x").expect("write");
    let sea = "sea = { spectrum = \"jonswap\", hs = 5.0, tp = 9.0 }";
    let vessel_line = line_of(&dir, "vessel");
    let vessel = |to: &str| {
        let file = dir.join("project.toml");
        let text = std::fs::read_to_string(&file).expect("read");
        let start = text.find("vessel = {").expect("vessel");
        let end = start + text[start..].find('\n').expect("eol");
        let bad = format!("{}vessel = \"{to}\"{}", &text[..start], &text[end..]);
        match deckspec::project::file::parse(&dir, &file, &bad) {
            Err(e) if e.exit_code() == 2 => e.to_string().replace(&file.display().to_string(), "P"),
            other => panic!("expected an input error, got {other:?}"),
        }
    };
    assert!(std::fs::read_to_string(dir.join("project.toml")).expect("read").contains(sea));
    assert_eq!(
        vessel("/dev/null"),
        format!(
            "P:{vessel_line}:10: [[case]] \"design sea, beam\" vessel: file \"/dev/null\" is not a regular file \
             (a character device) (/dev/null)"
        )
    );
    assert_eq!(
        vessel("link.csv"),
        format!(
            "P:{vessel_line}:10: [[case]] \"design sea, beam\" vessel: file \"link.csv\" not found (a symbolic \
             link to a missing file) ({})",
            dir.join("link.csv").display()
        )
    );
    assert_eq!(
        vessel(""),
        format!(
            "P:{vessel_line}:10: [[case]] \"design sea, beam\" vessel: file \"\" is a folder, not a file ({})",
            dir.join("").display()
        )
    );
}
