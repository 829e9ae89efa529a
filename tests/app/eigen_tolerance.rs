//! The Lanczos residual tolerance by need (issue #21, lever 1): every number a `deckspec run`
//! prints must stay within 1e-6 relative of what the strict 1e-10 gives.
//!
//! How a run at another tolerance is made without a project key for it: the project runs once
//! (filling its mode cache), then the modes are solved by the library exactly as the modes
//! stage solves them (`[model] modes`, the mass formulation, the model's `*FREQUENCY` window)
//! but at the tolerance under study, written into the cache under the run's key, and a fresh
//! pipeline runs the project on them (`modes_loaded == 1` is asserted). Both tolerances take
//! that same path, so nothing but the tolerance differs.
//!
//! The fast test is a 0.1 %-sensitive case: a cantilever whose two bending modes lie 0.1 %
//! apart, under a design spectrum in x and y, with CQC (the case where the shapes within the
//! near-degenerate pair are least determined: their error is ≈ residual / gap). The sample
//! cranes (20k-DOF solves, minutes in the dev profile) are the `#[ignore]`d study, run by
//! `cargo test --test app eigen_tolerance -- --ignored --nocapture`; its printed table is
//! quoted in `assets/manual/solver.md`. The tutorial mast (72 DOFs) is solved densely, where
//! the tolerance plays no part.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use deckspec::eigen::EigenOptions;
use deckspec::input::Preread;
use deckspec::modes::{ModalOptions, analyse, window_band};
use deckspec::project::{Pipeline, cache, load};

/// The run's JSON with the modes solved at `tol`, and the Lanczos block solves they took.
fn run_at(dir: &Path, tol: f64, sweeps: bool) -> (serde_json::Value, usize, f64) {
    let strip = |mut p: deckspec::project::Project| {
        // the long-term sets: minutes in the dev profile (not compared here)
        p.long_terms.clear();
        if !sweeps {
            p.sweeps.clear();
        }
        p
    };
    let project = strip(load(dir).expect("project loads"));
    let cache_dir = dir.join(".deckspec");
    if !cache_dir.exists() {
        Pipeline::new().run(&project, None).expect("first run");
    }
    let files: Vec<PathBuf> = std::fs::read_dir(&cache_dir)
        .expect("cache dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "bin"))
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let stem = files[0].file_stem().and_then(|s| s.to_str()).expect("name");
    let key = stem.strip_prefix("modes-").expect("modes- prefix").to_string();
    assert!(project.model.preload.is_none(), "a preload would enter the modes here too");
    let mut model =
        deckspec::project::stage::parse_stage(&project.model.file, Preread::default()).model.expect("parse");
    model.mass_formulation = project.model.mass;
    let eigen = EigenOptions {
        modes: project.model.modes,
        band: window_band(&model),
        tol,
        ..EigenOptions::default()
    };
    let a = analyse(&model, &ModalOptions { eigen, reference: None }).expect("modes");
    let residual = a.modes.residual.iter().copied().fold(0.0, f64::max);
    cache::store(&cache_dir, &key, &a.modes).expect("store");
    let mut pipeline = Pipeline::new();
    let r = pipeline.run(&project, None).expect("run on the cached modes");
    assert_eq!(pipeline.counters.modes_loaded, 1, "the run must use the modes written");
    let mut v = serde_json::to_value(&r).expect("json");
    by_name(&mut v);
    (v, a.modes.stats.block_solves, residual)
}

/// Sorts every array of ranked objects (those naming an `output`) by their string fields:
/// two outputs within 1e-9 of each other (the jib tip's uy in both of b570's sea states) may
/// swap places in the critical ranking between tolerances; their figures are compared by name
/// and their `rank` left out.
fn by_name(v: &mut serde_json::Value) {
    use serde_json::Value;
    match v {
        Value::Array(a) => {
            a.iter_mut().for_each(by_name);
            if !a.is_empty() && a.iter().all(|x| x.get("output").is_some_and(Value::is_string)) {
                let key = |x: &Value| {
                    x.as_object()
                        .map(|m| m.values().filter_map(Value::as_str).collect::<Vec<_>>().join("\u{1}"))
                        .unwrap_or_default()
                };
                a.sort_by_key(key);
                // the place in the ranking is what such a tie changes; the figures stay compared
                a.iter_mut().filter_map(Value::as_object_mut).for_each(|m| {
                    m.remove("rank");
                });
            }
        }
        Value::Object(m) => m.values_mut().for_each(by_name),
        _ => {}
    }
}

/// Largest magnitude of each number's pattern: its path with the array indices dropped and
/// the `unit` of the nearest enclosing object that names one (so a base moment's σ is scaled
/// by the largest σ in N·m of the run, not by a displacement's).
fn scales(
    v: &serde_json::Value,
    pattern: &str,
    unit: &str,
    out: &mut std::collections::HashMap<String, f64>,
) {
    use serde_json::Value;
    match v {
        Value::Number(x) => {
            let e = out.entry(format!("{pattern} [{unit}]")).or_insert(0.0);
            *e = e.max(x.as_f64().expect("f64").abs());
        }
        Value::Array(a) => a.iter().for_each(|x| scales(x, &format!("{pattern}[]"), unit, out)),
        Value::Object(m) => {
            let unit = m.get("unit").and_then(Value::as_str).unwrap_or(unit);
            m.iter().for_each(|(k, x)| scales(x, &format!("{pattern}.{k}"), unit, out));
        }
        _ => {}
    }
}

/// Walks `a` and `b` (same structure, strings and booleans equal) and returns the largest
/// difference of their numbers relative to max(|a|, |b|, 1e-9·S), S the largest magnitude of
/// the same figure and unit in the run ([`scales`]): figures that are zero by symmetry (a
/// mast's base Fx in a beam sea, σ 1e-12 N against kN) are rounding in both runs and are held
/// to 1e-6 of 1e-9 of their largest sibling, not to their own size.
fn worst(
    a: &serde_json::Value,
    b: &serde_json::Value,
    path: (&str, &str),
    unit: &str,
    s: &std::collections::HashMap<String, f64>,
    out: &mut (f64, String, usize),
) {
    use serde_json::Value;
    let (at, pattern) = path;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().expect("f64"), y.as_f64().expect("f64"));
            let big = s.get(&format!("{pattern} [{unit}]")).copied().unwrap_or(0.0);
            let scale = x.abs().max(y.abs()).max(1e-9 * big);
            let rel = if scale == 0.0 { 0.0 } else { (x - y).abs() / scale };
            out.2 += 1;
            if rel > out.0 {
                *out = (rel, format!("{at}: {x:e} vs {y:e}"), out.2);
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: lengths: {a} vs {b}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                worst(p, q, (&format!("{at}[{i}]"), &format!("{pattern}[]")), unit, s, out);
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let kx: Vec<&String> = x.keys().collect();
            let ky: Vec<&String> = y.keys().collect();
            assert_eq!(kx, ky, "{at}: keys");
            let unit = x.get("unit").and_then(Value::as_str).unwrap_or(unit);
            for (k, p) in x {
                worst(p, &y[k], (&format!("{at}.{k}"), &format!("{pattern}.{k}")), unit, s, out);
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// Every figure of the run (cases, sweeps, the modes and masses) at `tol` against 1e-10;
/// warnings equal. Returns (largest relative difference, where, numbers, blocks at 1e-10,
/// blocks at `tol`, largest K-residual at `tol`).
fn compare(dir: &Path, tols: &[f64], sweeps: bool) -> Vec<(f64, f64, String, usize, usize, usize, f64)> {
    let (reference, ref_blocks, _) = run_at(dir, 1e-10, sweeps);
    let mut rows = Vec::new();
    for &tol in tols {
        let (b, blocks, residual) = run_at(dir, tol, sweeps);
        let mut s = std::collections::HashMap::new();
        let mut out = (0.0, String::new(), 0);
        for key in ["cases", "sweeps"] {
            scales(&reference[key], key, "", &mut s);
        }
        for key in ["modes", "total_mass_kg"] {
            scales(&reference["model"][key], key, "", &mut s);
        }
        for key in ["cases", "sweeps"] {
            worst(&reference[key], &b[key], (key, key), "", &s, &mut out);
        }
        if reference["warnings"] != b["warnings"] {
            // a worse-than-target K-residual note: counted as a change of the run
            out = (f64::INFINITY, format!("warnings: {}", b["warnings"]), out.2);
        }
        for key in ["modes", "total_mass_kg"] {
            worst(&reference["model"][key], &b["model"][key], (key, key), "", &s, &mut out);
        }
        rows.push((tol, out.0, out.1, out.2, ref_blocks, blocks, residual));
    }
    rows
}

fn print(name: &str, rows: &[(f64, f64, String, usize, usize, usize, f64)]) {
    for (tol, w, at, n, rb, b, r) in rows {
        println!(
            "{name}: tol {tol:.0e}: {n} numbers, worst relative change vs 1e-10 {w:.2e} ({at}); \
             block solves {b} (1e-10: {rb}); largest residual ‖Kφ − λMφ‖/‖Kφ‖ {r:.1e}"
        );
    }
}

/// A 0.1 %-sensitive case: a vertical cantilever of 50 B33 elements (306 DOFs, above the dense
/// limit of 240, so Lanczos solves it) whose bending stiffnesses about its two axes differ by
/// 0.2 %, so that its bending modes come in pairs 0.1 % apart, with a 200 kg tip mass; a
/// design spectrum acts in x and y at once, and the outputs (tip accelerations, the base
/// moments, a section force) combine the pairs by SRSS, CQC (ρ ≈ 0.9998 at 5 % damping for
/// a 0.1 % gap) and ABS.
fn close_modes_project() -> tempfile::TempDir {
    let mut inp = String::from("** 0.1 %-sensitive cantilever (test model)\n*NODE, NSET=ALL\n");
    for i in 0..=50 {
        let _ = writeln!(inp, "{}, 0, 0, {}", i + 1, 0.2 * f64::from(i));
    }
    inp.push_str("*NSET, NSET=DECK\n1\n*ELEMENT, TYPE=B33, ELSET=BEAM\n");
    for i in 1..=50 {
        let _ = writeln!(inp, "{i}, {i}, {}", i + 1);
    }
    inp.push_str(
        "*ELEMENT, TYPE=MASS, ELSET=TIP\n100, 51\n*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
         *BEAM GENERAL SECTION, ELSET=BEAM, MATERIAL=STEEL\n0.01, 4.0e-5, 0., 4.008e-5, 8.0e-5\n1., 0., 0.\n\
         *MASS, ELSET=TIP\n200.\n*BOUNDARY\nDECK, ENCASTRE\n",
    );
    let spectrum = "# quantity_unit = m_s-2\n# direction_scale = 1, 0.6, 0, 0, 0, 0\nperiod_s,xi_0.05\n\
                    0.001,1.0\n0.01,1.0\n0.1,4.0\n1.0,3.0\n5.0,1.0\n20.0,0.5\n";
    let toml = r#"[model]
file = "beam.inp"
modes = 12
base = "DECK"

[damping]
constant = 0.05

[[case]]
name = "design"
design_spectrum = "sa.csv"

[[output]]
name = "tip x"
node = 51
quantity = "acceleration"
dof = "ux"

[[output]]
name = "tip y"
node = 51
quantity = "displacement"
dof = "uy"

[[output]]
name = "base"
quantity = "base_force"

[[output]]
name = "root"
element = 1
end = 1
quantity = "section_force"
component = "mz"
"#;
    let tmp = tempfile::tempdir().expect("temp dir");
    std::fs::write(tmp.path().join("beam.inp"), inp).expect("write inp");
    std::fs::write(tmp.path().join("sa.csv"), spectrum).expect("write spectrum");
    std::fs::write(tmp.path().join("project.toml"), toml).expect("write project");
    tmp
}

/// The candidate tolerance 1e-8 leaves every figure of the 0.1 %-sensitive case within 1e-6
/// of what 1e-10 gives (measured 3.1e-7, on an SRSS of 2.7e-8 that is 1e-9 of its unit's
/// largest), with fewer or as many block solves (measured 11 against 13), and the same notes.
#[test]
fn the_candidate_tolerance_leaves_a_close_mode_cqc_case_unchanged_to_1e_6() {
    let tmp = close_modes_project();
    let tol = deckspec::eigen::CANDIDATE_TOL;
    let rows = compare(tmp.path(), &[tol], false);
    print("0.1 % case", &rows);
    let (_, w, at, n, rb, b, _) = &rows[0];
    assert!(*n > 50, "{n} numbers");
    assert!(*w < 1e-6, "worst {w:e} at {at}");
    assert!(b <= rb, "{b} blocks vs {rb}");
}

fn copy_sample(name: &str) -> tempfile::TempDir {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects").join(name);
    let tmp = tempfile::tempdir().expect("temp dir");
    for f in std::fs::read_dir(&src).expect("sample") {
        let f = f.expect("entry").path();
        if f.is_file() {
            std::fs::copy(&f, tmp.path().join(f.file_name().expect("name"))).expect("copy");
        }
    }
    tmp
}

/// The study on the sample cranes (cases and sweeps; the long-term sets are not compared, see
/// the module comment): the default, and the tolerances around it.
#[test]
#[ignore = "the tolerance study: 20k-DOF solves, minutes in the dev profile"]
fn tolerance_study_on_the_sample_cranes() {
    let default = deckspec::eigen::CANDIDATE_TOL;
    for name in ["b570-crane", "b577-crane"] {
        let tmp = copy_sample(name);
        let rows = compare(tmp.path(), &[1e-9, default, 1e-7, 1e-6, 1e-5], true);
        print(name, &rows);
    }
    let tmp = close_modes_project();
    print("0.1 % case", &compare(tmp.path(), &[1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4], false));
}
