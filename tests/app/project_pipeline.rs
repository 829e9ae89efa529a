//! The project pipeline: stage counters show that an edit reruns only the stages it reaches
//! (damping → response only; sea state → that case's excitation and response), and the
//! on-disk mode cache is used on reopening and rebuilt with a notice when corrupt.

use std::path::{Path, PathBuf};

use deckspec::project::result::ModesSource;
use deckspec::project::{Pipeline, ProjectError, cache, load};

use crate::common::tutorial_copy;

fn edit(dir: &Path, from: &str, to: &str) {
    let p = dir.join("project.toml");
    let text = std::fs::read_to_string(&p).expect("read");
    assert!(text.contains(from), "{from:?} not in project.toml");
    std::fs::write(p, text.replacen(from, to, 1)).expect("write");
}

fn sigma(r: &deckspec::project::RunResult, case: usize, output: &str) -> f64 {
    r.cases[case].outputs.iter().find(|o| o.name == output).expect("output").rms.value().expect("σ")
}

#[test]
fn edits_rerun_only_the_stages_they_reach() {
    let (_tmp, dir) = tutorial_copy();
    let mut p = Pipeline::new();
    let r0 = p.run(&load(&dir).unwrap(), None).unwrap();
    let c = p.counters;
    assert_eq!(
        (c.parse, c.modes_solved, c.modes_loaded, c.basis, c.excitation, c.response),
        (1, 1, 0, 1, 2, 2)
    );
    assert_eq!(r0.model.modes_source, ModesSource::Solved);

    // Unchanged project: nothing reruns, the same result values come back.
    let r1 = p.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!(p.counters, c);
    assert_eq!(r1.cases, r0.cases);

    // Damping edit: responses only; the modes are neither solved nor loaded again.
    edit(&dir, "rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02]] }", "constant = 0.05");
    let r2 = p.run(&load(&dir).unwrap(), None).unwrap();
    let c2 = p.counters;
    assert_eq!(
        (c2.parse, c2.modes_solved, c2.modes_loaded, c2.basis, c2.excitation, c2.response),
        (1, 1, 0, 1, 2, 4)
    );
    assert_eq!(r2.model.modes_source, ModesSource::Memory);
    assert!(r2.modes.iter().all(|m| m.xi == 0.05));
    // More damping, less resonant response (the quasi-static part is unchanged: the
    // difference is small for this wave-band excitation, but it must go down).
    assert!(sigma(&r2, 0, "lamp displacement uy") < sigma(&r0, 0, "lamp displacement uy"));

    // Sea-state edits of the first case: that case's excitation and response only.
    edit(&dir, "spectrum = \"jonswap\", hs = 5.0", "spectrum = \"pm\", hs = 5.0");
    let r2b = p.run(&load(&dir).unwrap(), None).unwrap();
    let c2b = p.counters;
    assert_eq!((c2b.modes_solved, c2b.basis, c2b.excitation, c2b.response), (1, 1, 3, 5));
    edit(&dir, "hs = 5.0", "hs = 6.0");
    let r3 = p.run(&load(&dir).unwrap(), None).unwrap();
    let c3 = p.counters;
    assert_eq!((c3.modes_solved, c3.basis, c3.excitation, c3.response), (1, 1, 4, 6));
    // Pierson–Moskowitz scales with Hs² at fixed Tp (its frequency support depends on Tp
    // only, so the grids are identical): σ of a linear system scales by 6/5 to rounding.
    // (JONSWAP would not: its default γ depends on Tp/√Hs.)
    let ratio = sigma(&r3, 0, "lamp displacement uy") / sigma(&r2b, 0, "lamp displacement uy");
    assert!((ratio - 1.2).abs() < 1e-9, "ratio {ratio}");
    assert_eq!(r3.cases[1], r2.cases[1]);

    // Output edit: basis and responses, not the modes.
    edit(&dir, "quantity = \"base_force\"", "quantity = \"base_force\"\ndof = \"uy\"");
    let r4 = p.run(&load(&dir).unwrap(), None).unwrap();
    let c4 = p.counters;
    assert_eq!((c4.modes_solved, c4.basis, c4.excitation, c4.response), (1, 2, 4, 8));
    assert!(r4.cases[0].outputs.iter().any(|o| o.name == "base Fy"));
    assert!(!r4.cases[0].outputs.iter().any(|o| o.name == "base Fx"));

    // Model edit (lamp mass): parse and modes rerun.
    let inp = dir.join("mast.inp");
    let text = std::fs::read_to_string(&inp).unwrap();
    std::fs::write(&inp, text.replace("*MASS, ELSET=LAMP\n 500.", "*MASS, ELSET=LAMP\n 600.")).unwrap();
    let r5 = p.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!((p.counters.parse, p.counters.modes_solved), (2, 2));
    assert!(r5.modes[0].f_hz < r4.modes[0].f_hz, "a heavier lamp lowers f1");
}

#[test]
fn reopening_loads_modes_from_disk_and_corruption_is_rebuilt() {
    let (_tmp, dir) = tutorial_copy();
    let project = load(&dir).unwrap();
    let mut first = Pipeline::new();
    let r0 = first.run(&project, None).unwrap();
    assert_eq!(first.counters.modes_solved, 1);
    let files: Vec<PathBuf> =
        std::fs::read_dir(dir.join(".deckspec")).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let cache_file = &files[0];
    assert!(cache_file.file_name().unwrap().to_string_lossy().starts_with("modes-"));

    // A new pipeline (the project reopened): modes from the disk, identical results.
    let mut second = Pipeline::new();
    let r1 = second.run(&project, None).unwrap();
    assert_eq!((second.counters.modes_solved, second.counters.modes_loaded), (0, 1));
    assert_eq!(r1.model.modes_source, ModesSource::DiskCache);
    assert!(r1.notices.is_empty(), "{:?}", r1.notices);
    // The same warnings either way (the notes differ: how the modes were obtained).
    let warnings = |r: &deckspec::project::RunResult| -> Vec<String> {
        r.warnings.iter().filter(|w| w.starts_with("warning:")).cloned().collect()
    };
    assert!(!warnings(&r0).is_empty());
    assert_eq!(warnings(&r1), warnings(&r0));
    assert!(
        r1.warnings.iter().any(|w| w == "note: modes loaded from the project's cache"),
        "{:?}",
        r1.warnings
    );
    for (a, b) in r0.cases.iter().zip(&r1.cases) {
        for (x, y) in a.outputs.iter().zip(&b.outputs) {
            let (sx, sy) = (x.rms.value().unwrap(), y.rms.value().unwrap());
            // Same eigenpairs bit for bit; participation is recomputed by the same formula.
            assert!((sx - sy).abs() <= 1e-12 * sx.abs().max(1e-300), "{}: {sx} vs {sy}", x.name);
        }
    }

    // Flip one byte of the payload: checksum mismatch → rebuilt, with a notice.
    let mut bytes = std::fs::read(cache_file).unwrap();
    let n = bytes.len();
    bytes[n - 3] ^= 0x5a;
    std::fs::write(cache_file, &bytes).unwrap();
    let mut third = Pipeline::new();
    let r2 = third.run(&project, None).unwrap();
    assert_eq!((third.counters.modes_solved, third.counters.modes_loaded), (1, 0));
    assert_eq!(r2.notices.len(), 1);
    assert!(r2.notices[0].ends_with("unusable (checksum mismatch): rebuilt"), "{}", r2.notices[0]);
    // The rebuilt file is good again.
    let mut fourth = Pipeline::new();
    fourth.run(&project, None).unwrap();
    assert_eq!(fourth.counters.modes_loaded, 1);

    // Truncated file.
    std::fs::write(cache_file, &bytes[..40]).unwrap();
    let mut fifth = Pipeline::new();
    let r3 = fifth.run(&project, None).unwrap();
    assert_eq!(fifth.counters.modes_solved, 1);
    assert!(r3.notices[0].ends_with("unusable (truncated): rebuilt"), "{}", r3.notices[0]);

    // A disabled disk cache neither reads nor writes.
    let mut off = Pipeline::new();
    off.disk_cache = false;
    off.run(&project, None).unwrap();
    assert_eq!((off.counters.modes_solved, off.counters.modes_loaded), (1, 0));
}

#[test]
fn old_cache_files_are_pruned() {
    let (_tmp, dir) = tutorial_copy();
    let inp = dir.join("mast.inp");
    let text = std::fs::read_to_string(&inp).unwrap();
    let mut p = Pipeline::new();
    // Six lamp masses: six model versions, six solves, at most CACHE_KEEP files kept.
    for mass in 1..=6 {
        std::fs::write(
            &inp,
            text.replace("*MASS, ELSET=LAMP\n 500.", &format!("*MASS, ELSET=LAMP\n {mass}00.")),
        )
        .unwrap();
        p.run(&load(&dir).unwrap(), None).unwrap();
        // Distinct modification times on coarse-timestamp file systems.
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert_eq!(p.counters.modes_solved, 6);
    let files = std::fs::read_dir(dir.join(".deckspec")).unwrap().count();
    assert_eq!(files, deckspec::project::pipeline::CACHE_KEEP);
    // The newest is kept: the last model reopens from the disk.
    let mut q = Pipeline::new();
    q.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!(q.counters.modes_loaded, 1);
}

#[test]
fn cache_round_trip_and_rejections() {
    let tmp = tempfile::tempdir().unwrap();
    let model = deckspec::input::read_inp(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast/mast.inp"),
    )
    .unwrap();
    let opts = deckspec::modes::ModalOptions {
        eigen: deckspec::eigen::EigenOptions { modes: 4, ..Default::default() },
        reference: None,
    };
    let modes = deckspec::modes::analyse(&model, &opts).unwrap().modes;
    assert_eq!(cache::load(tmp.path(), "abc").err(), Some(cache::CacheMiss::Absent));
    cache::store(tmp.path(), "abc", &modes).unwrap();
    let back = cache::load(tmp.path(), "abc").unwrap();
    assert_eq!(back.lambda, modes.lambda);
    assert_eq!(back.residual, modes.residual);
    assert_eq!(back.rigid, modes.rigid);
    assert_eq!(back.phi, modes.phi);
    // Another key's file renamed into place: key mismatch.
    std::fs::rename(cache::cache_path(tmp.path(), "abc"), cache::cache_path(tmp.path(), "abd")).unwrap();
    assert_eq!(cache::load(tmp.path(), "abd").err(), Some(cache::CacheMiss::Corrupt("key mismatch".into())));
    // Another version.
    let p = cache::cache_path(tmp.path(), "abd");
    let mut bytes = std::fs::read(&p).unwrap();
    bytes[8..12].copy_from_slice(&99u32.to_le_bytes());
    std::fs::write(&p, &bytes).unwrap();
    assert_eq!(
        cache::load(tmp.path(), "abd").err(),
        Some(cache::CacheMiss::Corrupt(format!("cache version 99, expected {}", cache::CACHE_VERSION)))
    );
    std::fs::write(&p, b"hello").unwrap();
    assert_eq!(cache::load(tmp.path(), "abd").err(), Some(cache::CacheMiss::Corrupt("truncated".into())));
    std::fs::write(&p, b"NOTMODES and more bytes").unwrap();
    assert_eq!(
        cache::load(tmp.path(), "abd").err(),
        Some(cache::CacheMiss::Corrupt("not a deckspec mode cache".into()))
    );
}

#[test]
fn project_file_errors_name_line_and_column() {
    let (_tmp, dir) = tutorial_copy();
    let shown = dir.join("project.toml").display().to_string();
    let err = |from: &str, to: &str| {
        let text = std::fs::read_to_string(dir.join("project.toml")).unwrap();
        assert!(text.contains(from));
        let bad = text.replacen(from, to, 1);
        match deckspec::project::file::parse(&dir, &dir.join("project.toml"), &bad) {
            Err(e) if e.exit_code() == 2 => e.to_string().replace(&shown, "P"),
            other => panic!("expected an input error, got {other:?}"),
        }
    };
    assert_eq!(err("modes = 10", "modes = \"ten\""), "P:6:9: invalid type: string \"ten\", expected usize");
    assert_eq!(
        err("mass = \"consistent\"", "mass = \"heavy\""),
        "P:8:8: unknown variant `heavy`, expected `consistent` or `lumped`"
    );
    assert_eq!(
        err("coverage = \"zero\"", "coverage = \"ignore\""),
        "P:17:12: unknown variant `ignore`, expected one of `error`, `clamp`, `zero`"
    );
    assert_eq!(
        err("rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02]] }", "constant = 1.5"),
        "P:10:1: [damping] constant = 1.5: the ratio must lie in (0, 1)"
    );
    assert_eq!(
        err("rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02]] }", "per_mode = [0.02, 0.03]"),
        "P:10:1: [damping] per_mode has 2 ratios for modes = 10"
    );
    assert_eq!(
        err("rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02]] }", "rayleigh = { a = 0.1 }"),
        "P:10:1: [damping] rayleigh: give either fit = [[f1_hz, xi1], [f2_hz, xi2]] or both a (1/s) and b (s), finite"
    );
    assert_eq!(
        err("gm_m = 1.5, roll_damping", "gm_m = 1.5, roll_period_s = 9.0, roll_damping"),
        "P:22:10: [[case]] \"design sea, beam\" vessel: give exactly one of gm_m and roll_period_s"
    );
    assert_eq!(
        err("draught_m = 7.5", "draft_m = 7.5"),
        "P:22:10: [[case]] \"design sea, beam\" vessel: unknown key \"draft_m\" in the vessel table (expected one of \
         length_m, beam_m, draught_m, block_coefficient, gm_m, roll_period_s, roll_damping)"
    );
    assert_eq!(
        err("file = \"mast.inp\"", "file = \"crane.inp\""),
        format!("P:5:8: [model] file: file \"crane.inp\" not found ({})", dir.join("crane.inp").display())
    );
    assert_eq!(
        err(
            "node = 13\nquantity = \"displacement\"",
            "node = 13\nnset = \"TOP\"\nquantity = \"displacement\""
        ),
        format!(
            "P:{}:1: [[output]] \"lamp displacement\": give exactly one of node (id) and nset",
            lamp_output_line(&dir)
        )
    );
    assert_eq!(
        err("duration_h = 3", "duration_h = -3"),
        "P:19:1: [[case]] \"design sea, beam\": duration_h = -3 must be finite and > 0"
    );
}

/// Line of the `[[output]]` header of the tutorial's "lamp displacement" output (the
/// tutorial's comments may change; the position the error names must follow them).
fn lamp_output_line(dir: &std::path::Path) -> usize {
    let text = std::fs::read_to_string(dir.join("project.toml")).expect("tutorial project.toml");
    let lines: Vec<&str> = text.lines().collect();
    let name = lines.iter().position(|l| l.trim() == "name = \"lamp displacement\"").expect("lamp output");
    lines[..name].iter().rposition(|l| l.trim() == "[[output]]").expect("[[output]] header") + 1
}

/// A base node held in local axes (`*TRANSFORM`, a `*BOUNDARY` on a rotated direction) is held
/// by an equation, not a support: the base force would miss its reaction, so it is refused.
#[test]
fn a_base_node_held_in_local_axes_is_refused() {
    let (_tmp, dir) = tutorial_copy();
    let inp = dir.join("mast.inp");
    let text = std::fs::read_to_string(&inp).expect("mast.inp");
    let held = text.replace(
        "*BOUNDARY\n DECK, ENCASTRE\n",
        "*TRANSFORM, NSET=DECK, TYPE=R\n1, 1, 0, -1, 1, 0\n*BOUNDARY\n DECK, 1, 1\n DECK, 3, 6\n",
    );
    assert_ne!(held, text, "the tutorial's support line");
    std::fs::write(&inp, held).expect("write mast.inp");
    let e = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert_eq!(
        e.to_string().replace(&dir.join("project.toml").display().to_string(), "P"),
        format!(
            "P:4:1: [model] base: node 1 of set \"DECK\" is held in local axes (*BOUNDARY at {}:58:2 on a \
             *TRANSFORM node); the base motion and the base force need base supports in global axes",
            inp.display()
        )
    );
}

#[test]
fn model_validation_errors() {
    let (_tmp, dir) = tutorial_copy();
    let shown = dir.join("project.toml").display().to_string();
    let run = |from: &str, to: &str| {
        edit(&dir, from, to);
        let e = Pipeline::new().run(&load(&dir).unwrap(), None).unwrap_err();
        edit(&dir, to, from);
        assert_eq!(e.exit_code(), 2);
        e.to_string().replace(&shown, "P")
    };
    assert_eq!(
        run("base = \"DECK\"", "base = \"FOUNDATION\""),
        format!(
            "P:4:1: [model] base: node set \"FOUNDATION\" is not in {} (sets: ALLNODES, DECK, TOP)",
            dir.join("mast.inp").display()
        )
    );
    assert_eq!(
        run("base = \"DECK\"", "base = \"TOP\""),
        "P:4:1: [model] base: no node of set \"TOP\" is supported; the base must be fixed to the deck"
    );
    assert_eq!(
        run("node = 13", "node = 99"),
        format!(
            "P:{}:1: [[output]] \"lamp displacement\": node 99 is not in the model",
            lamp_output_line(&dir)
        )
    );
}

/// A small generated lattice mast project (594 free DOFs: above the dense-solver limit, so the
/// eigen solve takes the sparse path with its symbolic analysis).
fn lattice_project() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let mast = deckspec::generate::lattice::LatticeMast::with_grid_dofs(3, 1.0, 600);
    std::fs::write(tmp.path().join("mast.inp"), mast.to_inp()).expect("write model");
    let top = 1 + mast.nx / 2 + mast.nx * (mast.ny / 2 + mast.ny * mast.levels);
    std::fs::write(
        tmp.path().join("project.toml"),
        format!(
            r#"[model]
file = "mast.inp"
modes = 6
base = "DECK"

[damping]
constant = 0.02

[options]
coverage = "zero"

[[case]]
name = "beam sea"
sea = {{ spectrum = "jonswap", hs = 5.0, tp = 9.0 }}
vessel = {{ length_m = 120.0, beam_m = 20.0, draught_m = 7.5, block_coefficient = 0.7, gm_m = 1.5 }}
crane_position = [20.0, -6.0, 12.0]
heading_deg = 90
duration_h = 3

[[output]]
name = "top"
node = {top}
quantity = "displacement"
"#
        ),
    )
    .expect("write project");
    let dir = tmp.path().to_path_buf();
    (tmp, dir)
}

fn edit_model(dir: &Path, from: &str, to: &str) {
    let p = dir.join("mast.inp");
    let text = std::fs::read_to_string(&p).expect("read model");
    assert!(text.contains(from), "{from:?} not in mast.inp");
    std::fs::write(p, text.replacen(from, to, 1)).expect("write model");
}

/// A density edit re-assembles and refactorises numerically but reuses the symbolic
/// analysis (same sparsity pattern, same kept entries); a topology edit (other supports,
/// another DOF map) analyses again. The reused analysis gives exactly what a fresh one gives.
#[test]
fn density_edit_reuses_the_symbolic_factorisation_topology_edit_does_not() {
    let (_tmp, dir) = lattice_project();
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r0 = p.run(&load(&dir).unwrap(), None).unwrap();
    assert!(r0.model.free_dofs > 240, "sparse path: {} DOFs", r0.model.free_dofs);
    let c = p.counters;
    assert_eq!((c.parse, c.assembly, c.symbolic, c.numeric_factor, c.modes_solved), (1, 1, 1, 1, 1));

    // Density: parse, assembly, numeric factor and solve again; symbolic analysis not.
    edit_model(&dir, "*DENSITY\n7850.", "*DENSITY\n8100.");
    let r1 = p.run(&load(&dir).unwrap(), None).unwrap();
    let c = p.counters;
    assert_eq!((c.parse, c.assembly, c.symbolic, c.numeric_factor, c.modes_solved), (2, 2, 1, 2, 2));
    // Heavier steel, same stiffness: every frequency goes down (the top mass does not change,
    // so not by the full √(7850/8100)).
    for (a, b) in r1.modes.iter().zip(&r0.modes) {
        assert!(a.f_hz < b.f_hz && a.f_hz > b.f_hz * (7850.0f64 / 8100.0).sqrt() * (1.0 - 1e-9));
    }
    // A fresh pipeline (its own symbolic analysis) gives the same modes to rounding: the
    // reused analysis keeps a few entries that are now rounding residues of the assembly
    // (explicit zeros or below an ulp), so its elimination order may differ. Frequencies
    // to 1e-10 relative (eigenvalue errors are second order in the 1e-10 residuals).
    let mut fresh = Pipeline::new();
    fresh.disk_cache = false;
    let rf = fresh.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!(fresh.counters.symbolic, 1);
    for (a, b) in rf.modes.iter().zip(&r1.modes) {
        assert!((a.f_hz - b.f_hz).abs() <= 1e-10 * b.f_hz, "{} vs {}", a.f_hz, b.f_hz);
    }

    // The lumped top mass: values only, again no analysis.
    edit_model(&dir, "*MASS, ELSET=TOPMASS\n500", "*MASS, ELSET=TOPMASS\n800");
    p.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!((p.counters.symbolic, p.counters.numeric_factor), (1, 3));

    // Topology: pinned instead of encastré supports free the base rotations, so the DOF map
    // and the pattern change and the analysis reruns.
    edit_model(&dir, "DECK, ENCASTRE", "DECK, PINNED");
    let r3 = p.run(&load(&dir).unwrap(), None).unwrap();
    let c = p.counters;
    assert_eq!((c.assembly, c.symbolic, c.numeric_factor, c.modes_solved), (4, 2, 4, 4));
    assert!(r3.model.free_dofs > r1.model.free_dofs);
    // A damping edit touches none of it.
    edit(&dir, "constant = 0.02", "constant = 0.03");
    p.run(&load(&dir).unwrap(), None).unwrap();
    assert_eq!(p.counters.assembly, 4);
    assert_eq!((p.counters.symbolic, p.counters.numeric_factor), (2, 4));
}

/// The tutorial mast with one extra shell element 901 (a rectangle from x = 5 m to `x1`,
/// 1 m wide), inserted before *BOUNDARY; returns the element's line number in mast.inp.
fn add_shell(dir: &Path, x1: f64) -> usize {
    let p = dir.join("mast.inp");
    let text = std::fs::read_to_string(&p).expect("read");
    let at = text.find("*BOUNDARY").expect("*BOUNDARY");
    let block = format!(
        "*NODE\n901, 5, 0, 0\n902, {x1}, 0, 0\n903, {x1}, 1, 0\n904, 5, 1, 0\n\
         *ELEMENT, TYPE=S4, ELSET=PLATE\n901, 901, 902, 903, 904\n\
         *SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n"
    );
    // after the lines before *BOUNDARY: *NODE, four nodes, *ELEMENT, then the element
    let line = text[..at].lines().count() + 7;
    std::fs::write(&p, format!("{}{block}{}", &text[..at], &text[at..])).expect("write");
    line
}

#[test]
fn check_reports_mesh_quality_and_stops_at_a_quality_error() {
    // A 2000 m × 1 m quad: past the aspect-ratio error limit, `check` fails as a run would.
    let (_tmp, dir) = tutorial_copy();
    let line = add_shell(&dir, 2005.0);
    let project = load(&dir).expect("loads");
    let err = Pipeline::new().check(&project).expect_err("quality error");
    let want = format!(
        "{}:{line}:1: element 901: aspect ratio 2000.0 exceeds the error limit 1000",
        dir.join("mast.inp").display()
    );
    assert!(matches!(err, ProjectError::Model { .. }), "{err:?}");
    assert_eq!(err.to_string(), want);
    // A 6 m × 1 m quad only warns; the summary names it.
    let (_tmp, dir) = tutorial_copy();
    let line = add_shell(&dir, 11.0);
    let project = load(&dir).expect("loads");
    let report = Pipeline::new().check(&project).expect("valid");
    let warning = format!(
        "{}:{line}:1: warning: element 901: aspect ratio 6.00 exceeds the warning limit 5",
        dir.join("mast.inp").display()
    );
    assert!(report.warnings.contains(&warning), "{:?}", report.warnings);
    assert_eq!(
        report.mesh_quality.expect("one shell").to_string(),
        "mesh quality of 1 shell element(s): 1 with warnings, 0 with errors; worst warp 0.0000 (element 901), \
         aspect ratio 6.00 (element 901), skew 90.0° (element 901), smallest angle 90.0° (element 901), \
         largest angle 90.0° (element 901), Jacobian ratio 1.000 (element 901)"
    );
    // The tutorial itself has no shells, so no summary.
    let (_tmp, dir) = tutorial_copy();
    assert_eq!(Pipeline::new().check(&load(&dir).expect("loads")).expect("valid").mesh_quality, None);
}

/// coverage = clamp applies the table's end rows beyond the table, so the excitation applied
/// exceeds the table whose RMS the case reports: the run says by how much, per direction
/// (issue #15, finding 8: what is reported is what is applied).
#[test]
fn clamped_coverage_says_how_much_variance_it_adds() {
    use deckspec::excitation::base::DeckPsd;
    use deckspec::project::stage::excitation::Excitation;
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/deck_psd.csv");
    let case = "\n[[case]]\nname = \"given psd\"\ndeck_psd = \"deck_psd.csv\"\nduration_h = 1\n";
    let run = |coverage: &str| {
        let (_t, d) = tutorial_copy();
        std::fs::copy(&example, d.join("deck_psd.csv")).expect("copy");
        edit(&d, "coverage = \"zero\"", coverage);
        let text = std::fs::read_to_string(d.join("project.toml")).expect("read") + case;
        std::fs::write(d.join("project.toml"), text).expect("write");
        let mut p = Pipeline::new();
        p.disk_cache = false;
        p.run(&load(&d).unwrap(), None).unwrap()
    };
    let zero = run("coverage = \"zero\"");
    let c = zero.cases.iter().find(|c| c.name == "given psd").expect("case");
    assert!(!c.warnings.iter().any(|w| w.contains("coverage = clamp")), "{:?}", c.warnings);

    let clamp = run("coverage = \"clamp\"");
    let i = clamp.cases.iter().position(|c| c.name == "given psd").expect("case");
    let Excitation::Psd(deck) = &clamp.artefacts.excitations[i].excitation else { panic!("a PSD case") };
    let deck: &DeckPsd = deck;
    // The extension by the end rows is constant: variance S_first (ω_first − lo) +
    // S_last (hi − ω_last) on [lo, hi] = [min(table, ω_1/2), max(table, 2ω_max)] (all ten
    // modes are excited); the engine integrates constants exactly.
    let w = &clamp.artefacts.basis.omega;
    let n = deck.omega.len();
    let (lo, hi) = (deck.omega[0].min(0.5 * w[0]), deck.omega[n - 1].max(2.0 * w[w.len() - 1]));
    let warnings = &clamp.cases[i].warnings;
    for (k, name) in [(0, "x"), (1, "y"), (2, "z"), (3, "rx")] {
        let table = deck.variance(k);
        let added =
            deck.s[0][k][k].re * (deck.omega[0] - lo) + deck.s[n - 1][k][k].re * (hi - deck.omega[n - 1]);
        let pct = 100.0 * added / table;
        assert!(pct > 0.1, "{name}: the example ends at a level the clamp extends ({pct} %)");
        let head = format!("coverage = clamp: direction {name} receives ");
        let tail = format!(
            " % more variance than the excitation table holds (its end values extended to {lo:.4}–{hi:.4} \
             rad/s); the RMS shown is the table's"
        );
        let w =
            warnings.iter().find(|w| w.starts_with(&head)).unwrap_or_else(|| panic!("{name}: {warnings:#?}"));
        let (got, rest) = w[head.len()..].split_once(' ').expect("a number");
        assert_eq!(format!(" {rest}"), tail);
        // Printed to 0.01 %: the engine's sums (the table's range resolved by its own
        // background points, the constant extension exact) agree far below that.
        let got: f64 = got.parse().expect("a percentage");
        assert!((got - pct).abs() <= 0.005 + 1e-6 * pct, "{name}: {got} % vs {pct} %");
    }
}

/// The PSD engine the response stage built is the one the run keeps (#16 item 4): one per
/// PSD case and none for a response-spectrum case; it carries the stage's convergence check
/// (a figure-side rebuild had none); its σ is the reported σ to the bit; the figures read
/// that very engine; and a run served from the response cache hands back the same engine
/// (the same allocation), not a rebuilt one.
#[test]
fn the_response_stages_psd_engine_is_kept_and_read_by_the_figures() {
    use deckspec::project::stage::excitation::Excitation;
    use deckspec::response::Stat;
    use deckspec::response::stats::SpectralStats;
    let (_tmp, dir) = tutorial_copy();
    let project = load(&dir).unwrap();
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r0 = p.run(&project, None).unwrap();
    assert_eq!(r0.artefacts.engines.len(), r0.cases.len());
    let cx = deckspec::report::FigureContext::new(&r0);
    let mut psd_cases = 0;
    for (i, (c, e)) in r0.cases.iter().zip(&r0.artefacts.engines).enumerate() {
        let psd = matches!(r0.artefacts.excitations[i].excitation, Excitation::Psd(_));
        assert_eq!(e.is_some(), psd, "case {}", c.name);
        let Some(e) = e else { continue };
        psd_cases += 1;
        assert!(e.convergence.is_some(), "case {}: not the response stage's engine", c.name);
        assert_eq!(e.policy, project.coverage);
        let read = std::ptr::from_ref(cx.engine(i).expect("engine"));
        assert_eq!(read, std::sync::Arc::as_ptr(e), "case {}: the figures read another engine", c.name);
        for (o, rep) in r0.artefacts.basis.outputs.iter().zip(&c.outputs) {
            let st = SpectralStats::from_moments(&e.moments(o).expect("moments"));
            assert_eq!(rep.rms, Stat::Value(st.rms), "case {}, {}", c.name, o.name);
        }
    }
    assert!(psd_cases > 0, "the tutorial has PSD cases");
    let r1 = p.run(&project, None).unwrap();
    assert_eq!(p.counters.response, r0.counters.response, "the second run is served from the cache");
    for (a, b) in r0.artefacts.engines.iter().zip(&r1.artefacts.engines) {
        match (a, b) {
            (Some(a), Some(b)) => assert!(std::sync::Arc::ptr_eq(a, b), "engine rebuilt"),
            (None, None) => {}
            _ => panic!("engine present in one run only"),
        }
    }
}
