//! Shell stresses as project outputs (`quantity = "shell_stress"`): the project's outputs are
//! the library's centroid stress operator (`outputs::shell_stresses`, verified against patch
//! tests and a plate closed form in tests/compute/shell_stress.rs) applied to the modes, named per
//! surface and component; a plate strip bending out of plane has, in its first mode, zero
//! mid-surface stress and opposite top and bottom stresses (pure bending); bad inputs name
//! the line and the element.

use std::path::PathBuf;

use deckspec::project::{Pipeline, load};

// A 1 m × 0.2 m steel strip, 10 mm thick, clamped along x = 0, 4 × 1 S4 elements, in the
// xy plane (bending about y, deflection along z), with a 20 kg tip mass; one beam beside it.
use crate::common::STRIP_INP as INP;

fn project(outputs: &str) -> (tempfile::TempDir, PathBuf) {
    let toml = format!(
        r#"[model]
file = "plate.inp"
modes = 3
base = "DECK"

[damping]
constant = 0.02

[[case]]
name = "design"
design_spectrum = "sa.csv"
{outputs}"#
    );
    let spectrum = "# quantity_unit = m_s-2\n# direction_scale = 0, 0, 1, 0, 0, 0\nperiod_s,xi_0.02\n0.001,1.0\n0.1,3.0\n10.0,3.0\n";
    let tmp = tempfile::tempdir().expect("temp dir");
    std::fs::write(tmp.path().join("plate.inp"), INP).expect("write inp");
    std::fs::write(tmp.path().join("sa.csv"), spectrum).expect("write spectrum");
    std::fs::write(tmp.path().join("project.toml"), toml).expect("write project");
    let dir = tmp.path().to_path_buf();
    (tmp, dir)
}

#[test]
fn shell_stress_outputs_are_the_stress_operator_on_the_modes() {
    let (_tmp, dir) = project(
        "[[output]]\nname = \"root\"\nelement = 1\nquantity = \"shell_stress\"\nlimit = 2.0e8\n\n\
         [[output]]\nname = \"strip\"\nelset = \"plate\"\nquantity = \"shell_stress\"\n",
    );
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).unwrap(), None).unwrap();
    let a = &r.artefacts;
    let names: Vec<&str> = a.basis.outputs.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names.len(), 9 + 4 * 9, "{names:?}");
    assert_eq!(names[0], "root bottom sxx");
    assert!(names.contains(&"strip element 3 top txy"), "{names:?}");
    // The same coefficients as the library operator on the flexible modes.
    let e = a.model.elements.iter().position(|e| e.id.0 == 1).unwrap();
    let analysis = a.modes.solved().expect("solved modes");
    let lib = deckspec::outputs::shell_stresses(&a.model, analysis, e).unwrap();
    for (k, l) in lib.iter().enumerate() {
        let o = &a.basis.outputs[k];
        assert_eq!(o.modal.len(), a.basis.len());
        for (j, c) in o.modal.iter().enumerate() {
            let want = l.modal[analysis.modes.rigid + j];
            assert!((c - want).abs() <= 1e-12 * want.abs().max(1.0), "{}: mode {j}: {c} vs {want}", o.name);
        }
    }
    // Mode 1 bends the strip out of its plane: σ(mid) = 0 and σ(top) = −σ(bottom) up to the
    // membrane part, which only in-plane motion gives (none here, to rounding).
    let by = |n: &str| &a.basis.outputs[names.iter().position(|x| *x == n).unwrap()].modal;
    let (bot, mid, top) = (by("root bottom sxx")[0], by("root mid sxx")[0], by("root top sxx")[0]);
    assert!(bot.abs() > 1e3, "root bending stress per unit modal coordinate {bot}");
    assert!(mid.abs() <= 1e-8 * bot.abs(), "mid {mid} vs bottom {bot}");
    assert!((top + bot).abs() <= 1e-8 * bot.abs(), "top {top} vs bottom {bot}");
    // Reported in Pa, ranked with the limit.
    let out = r.cases[0].outputs.iter().find(|o| o.name == "root bottom sxx").unwrap();
    assert_eq!(out.unit, "Pa");
}

#[test]
fn shell_stress_bad_inputs_name_line_and_element() {
    let err = |outputs: &str| {
        let (_tmp, dir) = project(outputs);
        let shown = dir.join("project.toml").display().to_string();
        match load(&dir) {
            Err(e) => e.to_string().replace(&shown, "P"),
            Ok(p) => Pipeline::new().run(&p, None).unwrap_err().to_string().replace(&shown, "P"),
        }
    };
    assert_eq!(
        err("[[output]]\nname = \"s\"\nelement = 20\nquantity = \"shell_stress\"\n"),
        "P:12:1: [[output]] \"s\": element 20 is B31: shell stresses are available for shells (S4, S4R, S3); \
         beams and trusses give section forces (quantity = \"section_force\")"
    );
    assert_eq!(
        err("[[output]]\nname = \"s\"\nelement = 99\nquantity = \"shell_stress\"\n"),
        "P:12:1: [[output]] \"s\": element 99 is not in the model"
    );
    assert_eq!(
        err("[[output]]\nname = \"s\"\nelement = 1\nend = 1\nquantity = \"shell_stress\"\n"),
        "P:12:1: [[output]] \"s\": shell_stress takes element or elset only (not node, nset, dof, end or \
         component): it gives sxx, syy, txy at the bottom, mid and top surfaces"
    );
}
