//! Helpers shared by the application-layer tests.

use std::path::{Path, PathBuf};

/// A copy of the tutorial project (`project.toml`, `mast.inp`) in a fresh temporary folder.
pub fn tutorial_copy() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
    for f in ["project.toml", "mast.inp"] {
        std::fs::copy(src.join(f), tmp.path().join(f)).expect("copy");
    }
    let dir = tmp.path().to_path_buf();
    (tmp, dir)
}

/// The strip model: a 1 m × 0.2 m steel strip, 10 mm thick, clamped along x = 0 (node set
/// DECK), 4 × 1 S4 elements, with a 20 kg tip mass and a beam post; shared by the long-term,
/// shell-stress and TUI tests.
pub const STRIP_INP: &str = "\
*NODE
1, 0, 0, 0
2, 0.25, 0, 0
3, 0.5, 0, 0
4, 0.75, 0, 0
5, 1.0, 0, 0
6, 0, 0.2, 0
7, 0.25, 0.2, 0
8, 0.5, 0.2, 0
9, 0.75, 0.2, 0
10, 1.0, 0.2, 0
11, 0, 0, 1.0
*NSET, NSET=DECK
1, 6, 11
*ELEMENT, TYPE=S4, ELSET=PLATE
1, 1, 2, 7, 6
2, 2, 3, 8, 7
3, 3, 4, 9, 8
4, 4, 5, 10, 9
*ELEMENT, TYPE=B31, ELSET=POST
20, 11, 1
*ELEMENT, TYPE=MASS, ELSET=TIP
30, 10
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850.
*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL
0.01
*BEAM SECTION, ELSET=POST, MATERIAL=STEEL, SECTION=CIRC
0.05
1., 0., 0.
*MASS, ELSET=TIP
20.
*BOUNDARY
DECK, ENCASTRE
";

/// A 1 m × 0.2 m steel strip, 10 mm thick, clamped along x = 0, 4 × 1 S4 elements, with a
/// 20 kg tip mass and a beam post ([`STRIP_INP`]), with one
/// `[[long_term]]` set over a 3 × 3 scatter diagram at two headings (18 cells, 14 of them
/// run) and fatigue of the root's shell stresses: a long-term project small enough for the
/// dev profile.
pub fn long_term_strip() -> (tempfile::TempDir, PathBuf) {
    const TOML: &str = r#"[model]
file = "plate.inp"
modes = 3
base = "DECK"

[damping]
constant = 0.02

[options]
coverage = "zero"

[[case]]
name = "sea"
sea = { spectrum = "jonswap", hs = 3.0, tp = 7.0 }
vessel = { length_m = 120.0, beam_m = 20.0, draught_m = 7.5, block_coefficient = 0.7, gm_m = 1.5, roll_damping = 0.05 }
crane_position = [20.0, -6.0, 12.0]
heading_deg = 60
speed_kn = 0
duration_h = 3

[[output]]
name = "root"
element = 1
quantity = "shell_stress"

[[output]]
name = "tip"
node = 10
quantity = "displacement"
dof = "uz"

[[long_term]]
name = "two headings"
case = "sea"
scatter = "scatter.csv"
headings_deg = [60, 180]
heading_probability = [0.75, 0.25]

[[long_term.fatigue]]
output = "root"
sn_curve = "F"
design_fatigue_factor = 3
"#;
    const SCATTER: &str = "# values = percent\nhs_m,5,7,9\n1,20,10,0\n3,10,40,10\n5,0,5,5\n";
    let tmp = tempfile::tempdir().expect("temp dir");
    for (f, text) in [("plate.inp", STRIP_INP), ("project.toml", TOML), ("scatter.csv", SCATTER)] {
        std::fs::write(tmp.path().join(f), text).expect("write the strip project");
    }
    let dir = tmp.path().to_path_buf();
    (tmp, dir)
}
