//! `[[sweep]]`s: a sweep point equals the same sea state run as a case, the design point is
//! marked, scatter diagrams skip empty cells, a damping edit reruns the sweep on the same
//! modes and basis, and bad sweep tables are errors with file:line:col.

use std::path::{Path, PathBuf};

use deckspec::project::file::parse;
use deckspec::project::{Pipeline, RunResult, load};

/// The tutorial project in a temporary folder, with `extra` appended to its project.toml.
fn tutorial_with(extra: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
    std::fs::copy(src.join("mast.inp"), tmp.path().join("mast.inp")).expect("copy model");
    let text = std::fs::read_to_string(src.join("project.toml")).expect("read tutorial");
    std::fs::write(tmp.path().join("project.toml"), format!("{text}\n{extra}")).expect("write project");
    let dir = tmp.path().to_path_buf();
    (tmp, dir)
}

const POINT_CASE: &str = r#"
[[case]]
name = "point"
sea = { spectrum = "jonswap", hs = 3.0, tp = 7.0 }
vessel = { length_m = 120.0, beam_m = 20.0, draught_m = 7.5, block_coefficient = 0.7, gm_m = 1.5, roll_damping = 0.05 }
crane_position = [20.0, -6.0, 12.0]
heading_deg = 60
speed_kn = 0
duration_h = 3
"#;

fn case<'a>(r: &'a RunResult, name: &str) -> &'a deckspec::project::stage::response::CaseResult {
    r.cases.iter().find(|c| c.name == name).map(AsRef::as_ref).expect("case in the run")
}

/// Agreement of a sweep point with its sea state run as a case. The point runs on its
/// heading's shared wave grid and encounter table (`deckspec::project::seastate`: the union of
/// the points' wave ranges, at least as fine as each point's own grid), the case on its own
/// range: two discretisations of the same integrals. Tolerance 1e-3 relative: the engine's
/// grid-convergence tolerance (`PsdOptions::convergence_tol`), within which it takes a grid
/// as converged. Measured here: at most 2.3e-5 (the overlap), the expected maxima 1.1e-8.
fn close(a: f64, b: f64) -> bool {
    let rel = (a - b).abs() / a.abs().max(b.abs());
    rel <= 1e-3
}

/// Both applicable and close, or both not; a statistic applicable on one side only, or not
/// close, only where it is zero to rounding: below 1e-10 of `scale`, the largest value of the
/// outputs of its unit. A surge in beam seas (cos 90° ≈ 6e-17) gives σ ≈ 1e-16 of the sway,
/// which one side rounds to a non-positive λ₀ (not applicable) and the other keeps.
fn both_or_negligible(name: &str, a: Option<f64>, b: Option<f64>, scale: f64) {
    let tiny = |v: f64| v.abs() < 1e-10 * scale;
    match (a, b) {
        (Some(v), Some(w)) => assert!(close(v, w) || (tiny(v) && tiny(w)), "{name}: {v} vs {w}"),
        (None, None) => {}
        (Some(v), None) | (None, Some(v)) => assert!(tiny(v), "{name}: {a:?} vs {b:?}"),
    }
}

/// The largest expected maximum of the case's outputs in `unit`.
fn unit_scale(c: &deckspec::project::stage::response::CaseResult, unit: &str) -> f64 {
    c.outputs
        .iter()
        .filter(|o| o.unit == unit)
        .filter_map(|o| o.davenport.expected_max.value())
        .fold(0.0, f64::max)
}

#[test]
fn sweep_point_equals_the_case_and_damping_edit_reruns_only_the_sweep() {
    let extra = format!(
        "{POINT_CASE}
[[sweep]]
name = \"hs-tp\"
case = \"design sea, beam\"
hs = [3.0, 5.0]
tp = \"7:2:9\"

[[sweep]]
name = \"tp-heading\"
case = \"design sea, beam\"
tp = [7.0, 9.0]
heading_deg = [60, 90]
"
    );
    let (_tmp, dir) = tutorial_with(&extra);
    let mut project = load(&dir).expect("project loads");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&project, Some("design sea, beam")).expect("run");
    assert_eq!(r.sweeps.len(), 2);
    let s = &r.sweeps[0];
    assert_eq!((s.rows.name, s.columns.name), ("hs_m", "tp_s"));
    assert_eq!((s.rows.values.clone(), s.columns.values.clone()), (vec![3.0, 5.0], vec![7.0, 9.0]));
    assert_eq!(s.points, 4);
    // The design case is Hs 5 m, Tp 9 s: cell [1, 1].
    assert_eq!(s.design.index, Some([1, 1]));
    let design = case(&r, "design sea, beam");
    let check = |s: &deckspec::project::sweep::SweepResult,
                 i: usize,
                 j: usize,
                 c: &deckspec::project::stage::response::CaseResult| {
        let ov = s.overlap_percent[i][j].expect("overlap");
        assert!(close(ov, c.overlap_percent.value().expect("case overlap")), "overlap {ov}");
        assert_eq!(s.expected_max.len(), c.outputs.len());
        for (m, o) in s.expected_max.iter().zip(&c.outputs) {
            assert_eq!(m.name, o.name);
            // Both applicable or both not (e.g. surge at the mast top in a beam sea: σ = 0).
            both_or_negligible(
                &m.name,
                m.values[i][j],
                o.davenport.expected_max.value(),
                unit_scale(c, o.unit),
            );
        }
        // Worst per [[output]] and unit: the largest of its components of that unit.
        let names: Vec<(&str, &str)> =
            s.worst_expected_max.iter().map(|w| (w.name.as_str(), w.unit.as_str())).collect();
        assert_eq!(
            names,
            [("lamp displacement", "m"), ("lamp acceleration", "m/s²"), ("base", "N"), ("base", "N·m")]
        );
        for w in &s.worst_expected_max {
            let want = c
                .outputs
                .iter()
                .filter(|o| o.name.starts_with(&format!("{} ", w.name)) && o.unit == w.unit)
                .filter_map(|o| o.davenport.expected_max.value())
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(close(w.values[i][j].expect("worst"), want), "{}", w.name);
        }
    };
    check(s, 1, 1, design);
    // Tp × heading at the case's Hs = 5 m: (Tp 9, 90°) is the design case again; the
    // "point" case is Hs 3, which is not on this sweep, but (3, 7) at 60° is on neither: use
    // the hs-tp sweep's heading 90 for the design check and compare 60° via the point case
    // with Hs edited below.
    let t = &r.sweeps[1];
    assert_eq!((t.rows.name, t.columns.name), ("tp_s", "heading_deg"));
    assert_eq!(t.design.index, Some([1, 1]));
    check(t, 1, 1, design);

    // The "point" case at Hs 5 (Tp 7, 60°) equals the tp-heading sweep's cell [0, 0].
    let text = std::fs::read_to_string(dir.join("project.toml")).expect("read");
    std::fs::write(dir.join("project.toml"), text.replace("hs = 3.0, tp = 7.0", "hs = 5.0, tp = 7.0"))
        .expect("write");
    project = load(&dir).expect("edited project loads");
    let before = p.counters;
    let r2 = p.run(&project, None).expect("run 2");
    check(&r2.sweeps[1], 0, 0, case(&r2, "point"));
    // A case edit that is not the swept case: sweeps cached.
    assert_eq!(p.counters.sweep, before.sweep);

    // Damping edit: both sweeps rerun on the same modes and basis.
    project.damping = deckspec::response::damping::Damping::Constant(0.03);
    let before = p.counters;
    let r3 = p.run(&project, Some("design sea, beam")).expect("run 3");
    assert_eq!(p.counters.sweep, before.sweep + 2);
    assert_eq!((p.counters.modes_solved, p.counters.basis), (before.modes_solved, before.basis));
    check(&r3.sweeps[0], 1, 1, case(&r3, "design sea, beam"));
    assert!(r3.timings.sweep_s > 0.0);
    // Unchanged rerun: nothing recomputed.
    let before = p.counters;
    let _ = p.run(&project, Some("design sea, beam")).expect("run 4");
    assert_eq!(p.counters.sweep, before.sweep);

    // --case of another case: no sweeps; of the swept case: both.
    assert!(p.run(&project, Some("point")).expect("run point").sweeps.is_empty());
    assert_eq!(p.run(&project, Some("design sea, beam")).expect("run design").sweeps.len(), 2);

    // JSON: the run schema keeps its name; sweeps are an added field.
    let v = serde_json::to_value(&r3).expect("json");
    assert_eq!(v["schema"], "deckspec.run/2");
    let j = &v["sweeps"][0];
    assert_eq!(j["kind"], "hs_tp");
    assert_eq!(j["rows"]["name"], "hs_m");
    assert_eq!(j["design"]["index"], serde_json::json!([1, 1]));
    assert!(j["overlap_percent"][0][0].is_f64());
    assert_eq!(j["worst_expected_max"][0]["name"], "lamp displacement");
    assert_eq!(j["worst_expected_max"][0]["unit"], "m");
}

#[test]
fn scatter_sweep_skips_empty_cells() {
    let (_tmp, dir) = tutorial_with(
        "[[sweep]]\nname = \"scatter\"\ncase = \"design sea, beam\"\nscatter = \"scatter.csv\"\n",
    );
    std::fs::write(dir.join("scatter.csv"), "# values = percent\nhs_m,7,9\n3,25,0\n5,25,50\n")
        .expect("write scatter");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).expect("loads"), Some("design sea, beam")).expect("run");
    let s = &r.sweeps[0];
    assert_eq!(s.kind, "scatter");
    assert_eq!(s.points, 3);
    assert_eq!(s.probability, Some(vec![vec![0.25, 0.0], vec![0.25, 0.5]]));
    assert_eq!(s.overlap_percent[0][1], None, "probability-0 cell not run");
    assert!(s.overlap_percent[1][0].is_some());
    assert_eq!(s.design.index, Some([1, 1]));
    // The scatter file's text is part of the key: editing it reruns the sweep.
    let n = p.counters.sweep;
    std::fs::write(dir.join("scatter.csv"), "# values = percent\nhs_m,7,9\n3,50,0\n5,0,50\n")
        .expect("rewrite");
    let r = p.run(&load(&dir).expect("loads"), Some("design sea, beam")).expect("run");
    assert_eq!(p.counters.sweep, n + 1);
    assert_eq!(r.sweeps[0].points, 2);
    // A bad scatter file: its own file and row in the message.
    std::fs::write(dir.join("scatter.csv"), "# values = percent\nhs_m,7,9\n3,50,x\n5,0,50\n")
        .expect("rewrite");
    let e = p.run(&load(&dir).expect("loads"), Some("design sea, beam")).expect_err("bad scatter");
    assert!(e.to_string().contains("scatter.csv"), "{e}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn bad_sweeps_are_errors_with_positions() {
    let (_tmp, dir) = tutorial_with("");
    let base = std::fs::read_to_string(dir.join("project.toml")).expect("read");
    let file = dir.join("project.toml");
    let cases: &[(&str, &str, &str)] = &[
        (
            "[[sweep]]\nname = \"s\"\ncase = \"design sea, beam\"\nhs = [1.0]\ntp = [5.0]\nheadings = [0]\n",
            "headings",
            "unknown key \"headings\" in [[sweep]]",
        ),
        (
            "[[sweep]]\nname = \"s\"\ncase = \"nope\"\nhs = [1.0]\ntp = [5.0]\n",
            "\"nope\"",
            "[[sweep]] \"s\": case: no [[case]] named \"nope\" (cases: \"design sea, beam\", \"short-period sea, beam\")",
        ),
        (
            "[[sweep]]\nname = \"s\"\ncase = \"design sea, beam\"\nhs = [2.0, 1.0]\ntp = [5.0]\n",
            "[2.0, 1.0]",
            "[[sweep]] \"s\" hs: values must increase strictly (2 then 1)",
        ),
        (
            "[[sweep]]\nname = \"s\"\ncase = \"design sea, beam\"\nhs = [1.0]\ntp = [0.0, 5.0]\n",
            "[0.0, 5.0]",
            "[[sweep]] \"s\" tp: value 0 s must be finite and > 0",
        ),
        (
            "[[sweep]]\nname = \"s\"\ncase = \"design sea, beam\"\nhs = [1.0]\ntp = \"5:0:9\"\n",
            "\"5:0:9\"",
            "[[sweep]] \"s\" tp: range '5:0:9' needs step > 0 and stop ≥ start",
        ),
        (
            "[[sweep]]\nname = \"s\"\ncase = \"design sea, beam\"\nhs = [1.0]\ntp = [\"a\"]\n",
            "[\"a\"]",
            "[[sweep]] \"s\" tp: element 1 is a string, expected a number (s)",
        ),
        (
            "[[sweep]]\nname = \"s\"\ncase = \"design sea, beam\"\nhs = [1.0]\n",
            "[[sweep]]",
            "[[sweep]] \"s\": give hs and tp (an Hs × Tp grid), tp and heading_deg (a Tp × heading grid), or scatter",
        ),
        (
            "[[sweep]]\nname = \"s\"\ncase = \"design sea, beam\"\nscatter = \"none.csv\"\n",
            "\"none.csv\"",
            "[[sweep]] \"s\" scatter: file \"none.csv\" not found",
        ),
    ];
    for (extra, needle, message) in cases {
        let text = format!("{base}\n{extra}");
        let e = parse(&dir, &file, &text).expect_err("bad sweep refused").to_string();
        // Positions are counted in the whole file: shift the needle's line by the base.
        let off = base.len() + text[base.len()..].find(needle).expect("needle");
        let before = &text[..off];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        let prefix = format!("{}:{line}:{col}: ", file.display());
        if *needle == "[[sweep]]" {
            // A whole-table error: the table's own position.
            assert!(e.starts_with(&format!("{}:{line}:", file.display())), "{e}\n  expected line {line}");
            assert!(e.contains(message), "{e}\n  expected {message}");
        } else {
            assert!(e.starts_with(&prefix), "{e}\n  expected prefix {prefix}");
            assert!(e[prefix.len()..].starts_with(message), "{e}\n  expected {message}");
        }
    }
    // A response-spectrum case cannot be swept.
    let text = format!(
        "{base}\n[[case]]\nname = \"rsm\"\ndesign_spectrum = \"mast.inp\"\n[[sweep]]\nname = \"s\"\ncase = \"rsm\"\nhs = [1.0]\ntp = [5.0]\n"
    );
    let e = parse(&dir, &file, &text).expect_err("rsm sweep refused").to_string();
    assert!(
        e.contains("[[sweep]] \"s\": case \"rsm\" is not a sea case (sea + vessel): nothing to sweep"),
        "{e}"
    );
}

/// Every point of an Hs × Tp sweep against the same sea state run directly as a `[[case]]`
/// (its own deck kernel, convergence check and output overlaps): the shared kernel, table and
/// moment weights (one per heading) change the numbers by less than the tolerance of
/// [`close`]. The direct runs share one pipeline (the tutorial's modes solved once, each sea
/// state's case stage run afresh since its key changes) and leave the sweep out (it does not
/// enter a case's numbers).
#[test]
fn every_sweep_point_equals_its_direct_run() {
    let hs = [2.0, 5.0];
    let tp = [6.0, 9.0, 12.0];
    let (_tmp, dir) = tutorial_with(
        "[[sweep]]\nname = \"grid\"\ncase = \"design sea, beam\"\nhs = [2.0, 5.0]\ntp = [6.0, 9.0, 12.0]\n",
    );
    let base = std::fs::read_to_string(dir.join("project.toml")).expect("read");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).expect("loads"), Some("design sea, beam")).expect("run");
    let s = &r.sweeps[0];
    assert_eq!(s.points, 6);
    assert_eq!(s.deck_kernels, 1, "one deck kernel per heading");
    assert_eq!(s.convergence_checks, 4, "the four corners");
    let mut q = Pipeline::new();
    q.disk_cache = false;
    for (i, h) in hs.iter().enumerate() {
        for (j, t) in tp.iter().enumerate() {
            let from = "sea = { spectrum = \"jonswap\", hs = 5.0, tp = 9.0 }";
            assert!(base.contains(from), "the tutorial's design sea changed");
            let text =
                base.replacen(from, &format!("sea = {{ spectrum = \"jonswap\", hs = {h}, tp = {t} }}"), 1);
            std::fs::write(dir.join("project.toml"), text).expect("write");
            let mut direct = load(&dir).expect("loads");
            direct.sweeps.clear();
            let d = q.run(&direct, Some("design sea, beam")).expect("direct run");
            let c = &d.cases[0];
            let ov = s.overlap_percent[i][j].expect("overlap");
            assert!(close(ov, c.overlap_percent.value().expect("overlap")), "Hs {h} Tp {t}: overlap {ov}");
            for (m, o) in s.expected_max.iter().zip(&c.outputs) {
                both_or_negligible(
                    &format!("Hs {h} Tp {t} {}", m.name),
                    m.values[i][j],
                    o.davenport.expected_max.value(),
                    unit_scale(c, o.unit),
                );
            }
        }
    }
    // A Tp × heading sweep shares one kernel per heading.
    std::fs::write(
        dir.join("project.toml"),
        format!("{base}\n[[sweep]]\nname = \"th\"\ncase = \"design sea, beam\"\ntp = [7.0, 9.0]\nheading_deg = [60, 90]\n"),
    )
    .expect("write");
    let r = p.run(&load(&dir).expect("loads"), Some("design sea, beam")).expect("run");
    let th = r.sweeps.iter().find(|s| s.name == "th").expect("th sweep");
    assert_eq!((th.points, th.deck_kernels), (4, 2));
}
