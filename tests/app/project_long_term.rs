//! `[[long_term]]` sets through the project pipeline: a one-cell scatter diagram gives the
//! short-term statistics of the same sea state run as a `[[case]]` exactly (the cell's
//! moments are the case's, bit for bit, and the long-term distribution of one cell is its
//! short-term one); the narrow-band damage equals Miles' closed form; the JSON carries the
//! names of issue #23; a damping edit re-evaluates the set on the same modes; bad
//! `[[long_term]]` tables are errors (or warnings) at project.toml:line:col.

use std::f64::consts::PI;
use std::path::PathBuf;

use deckspec::project::stage::excitation::Excitation;
use deckspec::project::{Pipeline, load};
use deckspec::response::extremes::MaxOf;
use deckspec::response::longterm::SECONDS_PER_YEAR;
use deckspec::response::peaks::{PeakDistribution, PeakModel};
use deckspec::response::psd::{PsdEngine, PsdOptions};

// A 1 m × 0.2 m steel strip, 10 mm thick, clamped along x = 0, 4 × 1 S4 elements, with a
// 20 kg tip mass and a beam post (the model of `project_shell_stress.rs`).
use crate::common::STRIP_INP as INP;

const SEA: &str = r#"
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
"#;

/// The strip project with `extra` after its case and outputs, and a scatter file
/// `scatter.csv` holding `scatter`.
fn project(extra: &str, scatter: &str) -> (tempfile::TempDir, PathBuf) {
    let toml = format!(
        "[model]\nfile = \"plate.inp\"\nmodes = 3\nbase = \"DECK\"\n\n[damping]\nconstant = 0.02\n\n\
         [options]\ncoverage = \"zero\"\n{SEA}\n{extra}"
    );
    let tmp = tempfile::tempdir().expect("temp dir");
    std::fs::write(tmp.path().join("plate.inp"), INP).expect("write inp");
    std::fs::write(tmp.path().join("scatter.csv"), scatter).expect("write scatter");
    std::fs::write(tmp.path().join("project.toml"), toml).expect("write project");
    let dir = tmp.path().to_path_buf();
    (tmp, dir)
}

/// One cell run: Hs 3 m, Tp 7 s (the case's sea state); the table format needs two rows, the
/// second has probability 0 (not run).
const ONE_CELL: &str = "# values = probability\nhs_m,7\n3,1\n4,0\n";

const ONE_CELL_SET: &str = r#"
[[long_term]]
name = "one cell"
case = "sea"
scatter = "scatter.csv"
headings_deg = [60]
design_life_years = 25
operational_fraction = 0.8
return_periods_years = [1, 25]

[[long_term.fatigue]]
output = "root"
sn_curve = "D"
environment = "free_corrosion"
scf = 2.0
method = "narrow_band"
design_fatigue_factor = 3
"#;

#[test]
fn a_one_cell_scatter_gives_the_short_term_statistics_exactly() {
    let (_tmp, dir) = project(ONE_CELL_SET, ONE_CELL);
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).expect("project loads"), None).expect("run");
    assert_eq!(r.long_term.len(), 1);
    let lt = &r.long_term[0];
    assert_eq!((lt.report.cells, lt.sea_states, lt.deck_kernels), (2, 1, 1));
    // 25 years × 0.8 at sea.
    assert!((lt.report.exposure_years - 20.0).abs() < 1e-12);
    // The case's moments: its deck PSD through the same engine (what the case's σ is from).
    let a = &r.artefacts;
    let Excitation::Psd(deck) = &a.excitations[0].excitation else { panic!("a PSD case") };
    let opts = PsdOptions {
        grid: deckspec::response::grid::GridOptions {
            coverage: deckspec::response::grid::CoveragePolicy::Zero,
            ..Default::default()
        },
        check_convergence: true,
        ..PsdOptions::default()
    };
    let engine = PsdEngine::new(&a.basis, deck, &a.xi, &opts).expect("engine");
    let case = &r.cases[0];
    let many = engine.moments_many(&a.basis.outputs).expect("moments");
    assert_eq!(lt.report.outputs.len(), a.basis.outputs.len());
    for (k, o) in lt.report.outputs.iter().enumerate() {
        let c = &a.basis.outputs[k];
        assert_eq!(o.name, c.name);
        // The case reports σ = √λ₀ of `moments` to the last bit; the long-term stage takes all
        // outputs' moments at once (`moments_many`, the batched sums: the same to ≈ 1 ulp).
        let single = engine.moments(c).expect("moments");
        let rms = case.outputs[k].rms.value().expect("σ");
        assert_eq!(rms, single.m0.sqrt(), "{}", o.name);
        let m = many[k];
        for (a, b) in [(m.m0, single.m0), (m.m1, single.m1), (m.m2, single.m2), (m.m4, single.m4)] {
            assert!((a - b).abs() <= 1e-13 * b.abs(), "{}: {a} vs {b}", o.name);
        }
        if m.m0 == 0.0 {
            continue;
        }
        // One cell: the long-term distribution is the cell's short-term one (Rice, |y|).
        let d = PeakDistribution::new(&m, engine.mean(c), PeakModel::Rice, MaxOf::AbsY).expect("peaks");
        for &[x, q] in &o.exceedance {
            // The stage's moments are the engine's to rounding (its moment weights: the same
            // terms in another association, `deckspec::project::seastate`; 1e-10 in
            // tests/app/sea_state.rs), which the exceedance amplifies by (x/σ)² at most ≈ 50
            // here: 1e-9 relative. (`exceedance_density` is the one-pass form the long-term
            // sums use; `exceedance` divides by σ where it multiplies by 1/σ.)
            let (a, b) = (d.exceedance_density(x).0, d.exceedance(x));
            assert!((q - a).abs() <= 1e-9 * a, "{}: P(peak > {x}) = {q} vs {a}", o.name);
            assert!((q - b).abs() <= 1e-9 * b + 1e-14, "{}: P(peak > {x}) = {q} vs {b}", o.name);
        }
        // Return values: exceeded once among the peaks of the return period at sea. The
        // root's tolerance is Newton's stopping rule (1e-12 relative in x, ≈ 1e-10 in P).
        for v in &o.return_values {
            let n = d.rate_hz * v.return_period_years * 0.8 * SECONDS_PER_YEAR;
            let q = d.exceedance(v.value);
            assert!((q * n - 1.0).abs() < 1e-9, "{}: {} y: P·N = {}", o.name, v.return_period_years, q * n);
        }
    }
    // Fatigue of the root's nine stresses; the displacement has none.
    let tip = lt.report.outputs.iter().find(|o| o.name == "tip uz").expect("tip");
    assert!(tip.fatigue.is_none());
    let root: Vec<_> = lt.report.outputs.iter().filter(|o| o.name.starts_with("root ")).collect();
    assert_eq!(root.len(), 9);
    // Narrow band on the one-slope free-corrosion D curve (m = 3, log ā = 11.687, Δσ in MPa):
    // D = T ν₀⁺ (2√2 σ_hs)^m Γ(1 + m/2) / ā with σ_hs = SCF σ in MPa (Miles 1954). Γ(2.5) =
    // 3√π/4. Tolerance 1e-10: the same closed form, different order of operations, on
    // moments equal to the engine's to rounding (D ∝ λ₀ λ₂^½: a few times their 1e-12).
    let t = 20.0 * SECONDS_PER_YEAR;
    let mut worst: f64 = 0.0;
    for o in &root {
        let k = a.basis.outputs.iter().position(|c| c.name == o.name).expect("component");
        let m = many[k];
        let f = o.fatigue.as_ref().expect("fatigue of a root stress");
        assert_eq!(f.sn_curve, "DNV-RP-C203 D (free corrosion)");
        assert_eq!(f.scf, 2.0);
        let sigma = 2.0 * m.m0.sqrt() * 1e-6;
        let nu0 = (m.m2 / m.m0).sqrt() / (2.0 * PI);
        let want = t * nu0 * (2.0 * 2f64.sqrt() * sigma).powi(3) * (0.75 * PI.sqrt()) / 10f64.powf(11.687);
        assert!(
            (f.methods.narrow_band - want).abs() <= 1e-10 * want,
            "{}: {} vs {want}",
            o.name,
            f.methods.narrow_band
        );
        assert_eq!(f.damage, f.methods.narrow_band, "the reported method");
        assert_eq!(f.per_cell, vec![vec![f.damage, 0.0]]);
        assert!((f.life_years.expect("damage > 0") - 25.0 / f.damage).abs() <= 1e-12 * 25.0 / f.damage);
        worst = worst.max(f.damage * 3.0);
    }
    // Ranked by DFF × damage, largest first.
    assert_eq!(lt.fatigue_ranking.len(), 9);
    assert_eq!(lt.fatigue_ranking[0].utilisation, worst);
    assert!(lt.fatigue_ranking.windows(2).all(|w| w[0].utilisation >= w[1].utilisation));
}

#[test]
fn run_json_has_the_issue_names_and_a_damping_edit_reevaluates_on_the_same_modes() {
    let scatter = "# values = percent\nhs_m,5,7,9\n1,20,10,0\n3,10,40,10\n5,0,5,5\n";
    let set = r#"
[[long_term]]
name = "two headings"
case = "sea"
scatter = "scatter.csv"
headings_deg = [60, 180]
heading_probability = [0.75, 0.25]

[[long_term.fatigue]]
output = "root"
sn_curve = "F"
"#;
    let (_tmp, dir) = project(set, scatter);
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).expect("project loads"), None).expect("run");
    let lt = &r.long_term[0];
    // 2 headings × 3 Hs × 3 Tp; the 2 × 2 empty cells are not run; one kernel per heading.
    assert_eq!((lt.report.cells, lt.sea_states, lt.deck_kernels), (18, 14, 2));
    let j = serde_json::to_value(&r).expect("json");
    let set = &j["long_term"][0];
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
        k.sort();
        k
    };
    for k in ["name", "cells", "exposure_years", "outputs"] {
        assert!(set.get(k).is_some(), "long_term has {k}: {:?}", keys(set));
    }
    assert_eq!(set["name"], "two headings");
    assert_eq!(set["cells"], 18);
    assert_eq!(set["exposure_years"], 20.0);
    let outs = set["outputs"].as_array().expect("outputs");
    let tip = outs.iter().find(|o| o["name"] == "tip uz").expect("tip");
    assert_eq!(keys(tip), ["exceedance", "fatigue", "name", "return_values", "unit"]);
    assert_eq!(tip["unit"], "m");
    assert!(tip["fatigue"].is_null());
    let rv = tip["return_values"].as_array().expect("return values");
    assert_eq!(rv.len(), 2);
    assert_eq!(keys(&rv[0]), ["return_period_years", "value"]);
    assert_eq!(
        (rv[0]["return_period_years"].as_f64(), rv[1]["return_period_years"].as_f64()),
        (Some(20.0), Some(100.0))
    );
    assert!(rv[1]["value"].as_f64() > rv[0]["value"].as_f64(), "the 100-year value is the larger");
    let ex = tip["exceedance"].as_array().expect("exceedance");
    assert_eq!(ex.len(), 41);
    assert!(ex.iter().all(|p| p.as_array().is_some_and(|p| p.len() == 2)));
    let root = outs.iter().find(|o| o["name"] == "root top sxx").expect("root");
    let f = &root["fatigue"];
    assert_eq!(
        keys(f),
        [
            "damage",
            "equivalent_stress_range_pa",
            "life_years",
            "method",
            "methods",
            "per_cell",
            "scf",
            "sn_curve"
        ]
    );
    assert_eq!(f["method"], "dirlik");
    assert_eq!(f["sn_curve"], "DNV-RP-C203 F (in air)");
    assert_eq!(
        keys(&f["methods"]),
        ["benasciutti_tovo", "dirlik", "narrow_band", "wirsching_light", "zhao_baker"]
    );
    let per_cell = f["per_cell"].as_array().expect("per cell");
    assert_eq!(per_cell.len(), 2, "one row per heading");
    assert!(per_cell.iter().all(|r| r.as_array().is_some_and(|r| r.len() == 9)));
    // The cells' damages add up to the damage (1e-12: a sum in another order).
    let total: f64 = per_cell
        .iter()
        .flat_map(|r| r.as_array().into_iter().flatten())
        .filter_map(serde_json::Value::as_f64)
        .sum();
    let d = f["damage"].as_f64().expect("damage");
    assert!((total - d).abs() <= 1e-12 * d, "{total} vs {d}");

    // No edit: nothing recomputed. A damping edit: the set again, on the same modes.
    let before = p.counters;
    p.run(&load(&dir).expect("project loads"), None).expect("rerun");
    assert_eq!(p.counters.long_term, before.long_term);
    let text = std::fs::read_to_string(dir.join("project.toml")).expect("read");
    std::fs::write(dir.join("project.toml"), text.replace("constant = 0.02", "constant = 0.04"))
        .expect("write");
    let r2 = p.run(&load(&dir).expect("edited project loads"), None).expect("run after the damping edit");
    assert_eq!(p.counters.long_term, before.long_term + 1);
    assert_eq!(p.counters.modes_solved, before.modes_solved, "no new eigen solve");
    let d2 = r2.long_term[0]
        .report
        .outputs
        .iter()
        .find(|o| o.name == "root top sxx")
        .and_then(|o| o.fatigue.as_ref())
        .expect("fatigue")
        .damage;
    assert!(d2 < d, "twice the damping, less damage: {d2} vs {d}");
}

/// The message of loading the strip project with `set` (and the scatter `scatter`), the
/// project file's path shown as `P`.
fn load_error(set: &str, scatter: &str) -> String {
    let (_tmp, dir) = project(set, scatter);
    let shown = dir.join("project.toml").display().to_string();
    match load(&dir) {
        Err(e) => e.to_string().replace(&shown, "P"),
        Ok(_) => panic!("the project loads"),
    }
}

const HEAD: &str = "[[long_term]]\nname = \"L\"\ncase = \"sea\"\nscatter = \"scatter.csv\"\n";

#[test]
fn bad_long_term_tables_are_errors_at_their_line() {
    // The set starts on line 32 of the project file.
    let three = "# values = probability\nhs_m,7\n1,0.5\n3,0.5\n";
    assert_eq!(
        load_error(&format!("{HEAD}headings_deg = [0, 90]\nheading_probability = [0, 0]\n"), three),
        "P:37:23: [[long_term]] \"L\": heading_probability: the probabilities sum to zero"
    );
    assert_eq!(
        load_error(&format!("{HEAD}headings_deg = [0, 90]\nheading_probability = [0.5]\n"), three),
        "P:37:23: [[long_term]] \"L\": heading_probability: 1 probabilities for 2 headings (headings_deg)"
    );
    assert_eq!(
        load_error(&format!("{HEAD}headings_deg = [0, 90]\nheading_probability = [0.5, -0.5]\n"), three),
        "P:37:23: [[long_term]] \"L\": heading_probability: probability -0.5 must be finite and ≥ 0"
    );
    assert_eq!(
        load_error(&format!("{HEAD}design_life_years = -20\n"), three),
        "P:36:21: [[long_term]] \"L\": design_life_years = -20: the design life must be finite and > 0 (years)"
    );
    assert_eq!(
        load_error(&format!("{HEAD}operational_fraction = 1.5\n"), three),
        "P:36:24: [[long_term]] \"L\": operational_fraction = 1.5: the share of the life at sea in these \
         conditions must lie in (0, 1]"
    );
    assert_eq!(
        load_error(&format!("{HEAD}\n[[long_term.fatigue]]\noutput = \"root\"\nsn_curve = \"X\"\n"), three),
        "P:39:12: [[long_term]] \"L\" fatigue \"root\": sn_curve: S-N curve: 'X' is not a DNV-RP-C203 curve \
         (in air); expected one of B1, B2, C, C1, C2, D, E, F, F1, F3, G, W1, W2, W3"
    );
    assert_eq!(
        load_error(&format!("{HEAD}\n[[long_term.fatigue]]\noutput = \"tip\"\nsn_curve = \"D\"\n"), three),
        "P:38:10: [[long_term]] \"L\" fatigue \"tip\": output \"tip\" is quantity = \"displacement\", not a \
         stress: fatigue needs a stress output (quantity = \"shell_stress\" or \"beam_stress\", Pa)"
    );
    assert_eq!(
        load_error(&format!("{HEAD}\n[[long_term.fatigue]]\noutput = \"weld\"\nsn_curve = \"D\"\n"), three),
        "P:38:10: [[long_term]] \"L\" fatigue \"weld\": no [[output]] named \"weld\" (outputs: \"root\", \"tip\")"
    );
    assert_eq!(
        load_error(
            &format!("{HEAD}\n[[long_term.fatigue]]\noutput = \"root\"\nsn_curve = \"D\"\nscf = 0\n"),
            three
        ),
        "P:40:7: [[long_term]] \"L\" fatigue \"root\": scf = 0: the stress concentration factor must be finite \
         and > 0"
    );
    assert_eq!(
        load_error("[[long_term]]\nname = \"L\"\ncase = \"nope\"\nscatter = \"scatter.csv\"\n", three),
        "P:34:8: [[long_term]] \"L\": case: no [[case]] named \"nope\" (cases: \"sea\")"
    );
    assert_eq!(
        load_error(&format!("{HEAD}headings = [0]\n"), three),
        "P:36:1: unknown key \"headings\" in [[long_term]] (expected one of name, case, scatter, headings_deg, \
         heading_probability, design_life_years, operational_fraction, return_periods_years, fatigue)"
    );
}

#[test]
fn probabilities_not_summing_to_one_are_normalised_with_a_warning() {
    let (_tmp, dir) = project(
        &format!("{HEAD}headings_deg = [0, 90]\nheading_probability = [0.3, 0.5]\n"),
        "# values = probability\nhs_m,7\n1,0.5\n3,0.5\n",
    );
    let shown = dir.join("project.toml").display().to_string();
    let p = load(&dir).expect("project loads");
    let l = &p.long_terms[0];
    assert_eq!(l.headings.probability, vec![0.3 / 0.8, 0.5 / 0.8]);
    let w: Vec<String> = l.warnings.iter().map(|w| w.replace(&shown, "P")).collect();
    assert_eq!(
        w,
        ["P:37:23: warning: [[long_term]] \"L\": heading_probability sums to 0.8, not 1: normalised"]
    );
    // `deckspec check` reports it.
    let report = Pipeline::new().check(&p).expect("check");
    assert!(report.warnings.iter().any(|x| x.replace(&shown, "P") == w[0]), "{:?}", report.warnings);
}

/// The moments of every basis output in the run's first case (its deck PSD through the
/// same engine, as in the one-cell test above: what a one-cell set's cell gives).
fn case_moments(r: &deckspec::project::RunResult) -> Vec<deckspec::response::stats::Moments> {
    let a = &r.artefacts;
    let Excitation::Psd(deck) = &a.excitations[0].excitation else { panic!("a PSD case") };
    let opts = PsdOptions {
        grid: deckspec::response::grid::GridOptions {
            coverage: deckspec::response::grid::CoveragePolicy::Zero,
            ..Default::default()
        },
        check_convergence: true,
        ..PsdOptions::default()
    };
    let engine = PsdEngine::new(&a.basis, deck, &a.xi, &opts).expect("engine");
    engine.moments_many(&a.basis.outputs).expect("moments")
}

/// The strip with an arm: a B31 of CIRC r = 0.02 m from the plate's tip corner (node 10) up
/// to node 12, 0.5 m above it, with 20 kg there (the post of `INP` is clamped at both ends
/// and carries nothing).
fn arm_project(extra: &str, scatter: &str) -> (tempfile::TempDir, PathBuf) {
    let (tmp, dir) = project(extra, scatter);
    let inp = INP
        .replace("11, 0, 0, 1.0\n", "11, 0, 0, 1.0\n12, 1.0, 0, 0.5\n")
        .replace("30, 10\n", "30, 10\n31, 12\n*ELEMENT, TYPE=B31, ELSET=ARM\n21, 10, 12\n")
        .replace(
            "*MASS, ELSET=TIP",
            "*BEAM SECTION, ELSET=ARM, MATERIAL=STEEL, SECTION=CIRC\n0.02\n1., 0., 0.\n*MASS, ELSET=TIP",
        );
    assert_eq!(inp.matches("21, 10, 12").count(), 1);
    std::fs::write(dir.join("plate.inp"), inp).expect("write inp");
    (tmp, dir)
}

/// The arm's nominal axial stress (t = z, n1 = x, n2 = y) at y = 0.02 m: its surface on the
/// +x side.
const POST_STRESS: &str = r#"
[[output]]
name = "post"
element = 21
quantity = "beam_stress"
point = [0.02, 0.0]
"#;

#[test]
fn a_user_curve_equal_to_a_built_in_one_gives_the_same_damage() {
    // DNV-RP-C203 D in air as printed: m = 3, log ā₁ = 12.164 to 10⁷ cycles, then m = 5 with
    // log ā₂ = 15.606 (given, within the knee's rounding), k = 0.2, t_ref = 25 mm.
    let curve = "[[sn_curve]]\nname = \"my-D\"\nm1 = 3\nlog_a1 = 12.164\nn_knee = 1e7\nm2 = 5\n\
                 log_a2 = 15.606\nthickness_exponent = 0.2\nreference_thickness_mm = 25\n";
    let set = |name: &str, sn: &str| {
        format!(
            "[[long_term]]\nname = \"{name}\"\ncase = \"sea\"\nscatter = \"scatter.csv\"\nheadings_deg = [0, 60, 120]\n\
             [[long_term.fatigue]]\noutput = \"root\"\nsn_curve = \"{sn}\"\nthickness_mm = 40\nscf = 1.3\n\
             [[long_term.fatigue]]\noutput = \"post\"\nsn_curve = \"{sn}\"\n"
        )
    };
    let scatter = "# values = probability\nhs_m,5,7,9\n1,0.2,0.1,0\n3,0.1,0.4,0.1\n5,0,0.05,0.05\n";
    let (_tmp, dir) = arm_project(
        &format!("{POST_STRESS}\n{curve}\n{}\n{}", set("built in", "D"), set("user", "my-D")),
        scatter,
    );
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).expect("project loads"), None).expect("run");
    let (dnv, user) = (&r.long_term[0].report, &r.long_term[1].report);
    let mut checked = 0;
    for (a, b) in dnv.outputs.iter().zip(&user.outputs) {
        assert_eq!(a.name, b.name);
        let (Some(fa), Some(fb)) = (&a.fatigue, &b.fatigue) else {
            assert!(a.fatigue.is_none() && b.fatigue.is_none(), "{}", a.name);
            continue;
        };
        assert_eq!(fa.sn_curve, "DNV-RP-C203 D (in air)");
        assert_eq!(fb.sn_curve, "my-D");
        // The same curve numbers, the same arithmetic: 1e-12 is the brief's bound (they are
        // equal to the bit in practice).
        let m = |f: &deckspec::response::longterm::report::FatigueReport| {
            [
                f.methods.narrow_band,
                f.methods.wirsching_light,
                f.methods.dirlik,
                f.methods.benasciutti_tovo,
                f.methods.zhao_baker,
                f.equivalent_stress_range_pa,
            ]
        };
        for (x, y) in m(fa).into_iter().zip(m(fb)) {
            assert!(x > 0.0 && (x - y).abs() <= 1e-12 * x, "{}: {x} vs {y}", a.name);
        }
        checked += 1;
    }
    // nine shell stresses of the root and the post's two ends
    assert_eq!(checked, 11);
}

#[test]
fn a_one_slope_user_curve_gives_miles_closed_form() {
    // m = 4, log ā = 13.2 (Δσ in MPa), k = 0.25 over t_ref = 20 mm, applied at 40 mm: the
    // hot-spot stress is SCF · 2^0.25 · σ. Narrow band (Miles 1954):
    // D = T ν₀⁺ (2√2 σ_hs)^m Γ(1 + m/2) / ā, Γ(3) = 2.
    let set = r#"
[[sn_curve]]
name = "m4"
m1 = 4
log_a1 = 13.2
thickness_exponent = 0.25
reference_thickness_mm = 20

[[long_term]]
name = "one cell"
case = "sea"
scatter = "scatter.csv"
headings_deg = [60]
design_life_years = 25
operational_fraction = 0.8

[[long_term.fatigue]]
output = "root"
sn_curve = "m4"
scf = 1.5
thickness_mm = 40
method = "narrow_band"

[[long_term.fatigue]]
output = "post"
sn_curve = "m4"
scf = 1.5
thickness_mm = 40
method = "narrow_band"
"#;
    let (_tmp, dir) = arm_project(&format!("{POST_STRESS}\n{set}"), ONE_CELL);
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).expect("project loads"), None).expect("run");
    let many = case_moments(&r);
    let lt = &r.long_term[0];
    let t = 20.0 * SECONDS_PER_YEAR;
    let mut checked = 0;
    for (k, o) in lt.report.outputs.iter().enumerate() {
        let Some(f) = &o.fatigue else { continue };
        assert_eq!(o.name, r.artefacts.basis.outputs[k].name);
        assert_eq!(f.sn_curve, "m4");
        let m = many[k];
        if m.m0 == 0.0 {
            continue;
        }
        let sigma = 1.5 * 2f64.powf(0.25) * m.m0.sqrt() * 1e-6;
        let nu0 = (m.m2 / m.m0).sqrt() / (2.0 * PI);
        let want = t * nu0 * (2.0 * 2f64.sqrt() * sigma).powi(4) * 2.0 / 10f64.powf(13.2);
        // the same closed form in another order of operations: 1e-12
        assert!((f.damage - want).abs() <= 1e-12 * want, "{}: {} vs {want}", o.name, f.damage);
        assert_eq!(f.damage, f.methods.narrow_band);
        checked += 1;
    }
    // the root's stresses with a non-zero σ (txy at mid-surface and the rest) and the post's
    // two ends
    assert!(checked >= 8, "{checked} outputs checked");
    assert!(lt.report.outputs.iter().any(|o| o.name == "post end1 sxx" && o.fatigue.is_some()));
    // A beam stress is a stress: Pa in the run's JSON, in the cases and in the set.
    let j = serde_json::to_value(&r).expect("json");
    let named = |v: &serde_json::Value, name: &str| -> serde_json::Value {
        v.as_array().expect("array").iter().find(|o| o["name"] == name).cloned().expect(name)
    };
    assert_eq!(named(&j["cases"][0]["outputs"], "post end2 sxx")["unit"], "Pa");
    assert_eq!(named(&j["long_term"][0]["outputs"], "post end1 sxx")["unit"], "Pa");
}

#[test]
fn bad_sn_curves_are_errors_at_their_line() {
    let three = "# values = probability\nhs_m,7\n1,0.5\n3,0.5\n";
    // [[sn_curve]] on line 32, its keys from line 33.
    let curve = |body: &str| format!("[[sn_curve]]\nname = \"u\"\n{body}");
    assert_eq!(
        load_error("[[sn_curve]]\nname = \"D\"\nm1 = 3\nlog_a1 = 12\n", three),
        "P:33:8: [[sn_curve]] \"D\": the name is the DNV-RP-C203 curve D (built in, with environment = …): \
         choose another name"
    );
    assert_eq!(
        load_error("[[sn_curve]]\nname = \"w1\"\nm1 = 3\nlog_a1 = 12\n", three),
        "P:33:8: [[sn_curve]] \"w1\": the name is the DNV-RP-C203 curve W1 (built in, with environment = …): \
         choose another name"
    );
    assert_eq!(
        load_error(&curve("m1 = 0\nlog_a1 = 12\n"), three),
        "P:34:6: [[sn_curve]] \"u\": m1 = 0: the slope must be finite and > 0"
    );
    assert_eq!(
        load_error(&curve("m1 = -3\nlog_a1 = 12\n"), three),
        "P:34:6: [[sn_curve]] \"u\": m1 = -3: the slope must be finite and > 0"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12.164\nn_knee = 1e7\nm2 = -5\n"), three),
        "P:37:6: [[sn_curve]] \"u\": m2 = -5: the second slope must be finite and > 0"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12.164\nn_knee = 1e7\nm2 = 5\nlog_a2 = 15.7\n"), three),
        "P:38:10: [[sn_curve]] \"u\": log_a2: S-N curve: user curve 'u': log a₂ = 15.7 leaves a step at the \
         knee N = 1e7: continuity with m₁ = 3, log a₁ = 12.164 gives log a₂ = 15.6067 (difference 0.0933, \
         more than 0.00133, the rounding of logs printed to three decimals)"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12.164\nn_knee = 1e7\n"), three),
        "P:36:10: [[sn_curve]] \"u\": n_knee without m2: give the slope beyond the knee"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12.164\nlog_a2 = 15.606\n"), three),
        "P:36:10: [[sn_curve]] \"u\": log_a2 without n_knee and m2: a one-slope curve has log_a1 only"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12\nthickness_exponent = -0.1\n"), three),
        "P:36:22: [[sn_curve]] \"u\": thickness_exponent = -0.1: the exponent k must be finite and ≥ 0"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12\nm2 = 5\n"), three),
        "P:36:6: [[sn_curve]] \"u\": m2 without n_knee: give the cycles at the knee (DNV-RP-C203: 1e7 in air, \
         1e6 in seawater with cathodic protection)"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = inf\n"), three),
        "P:35:10: [[sn_curve]] \"u\": log_a1 = inf is not finite"
    );
    assert_eq!(
        load_error("[[sn_curve]]\nname = \" \"\nm1 = 3\nlog_a1 = 12\n", three),
        "P:33:8: [[sn_curve]]: name is empty"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12\nn_knee = 0.5\nm2 = 5\n"), three),
        "P:36:10: [[sn_curve]] \"u\": n_knee = 0.5: the cycles at the knee must be finite and > 1"
    );
    assert_eq!(
        load_error(&curve("m1 = 3\nlog_a1 = 12\nreference_thickness_mm = 0\n"), three),
        "P:36:26: [[sn_curve]] \"u\": reference_thickness_mm = 0: the reference thickness (mm) must be finite \
         and > 0"
    );
    assert_eq!(
        load_error(&curve("m = 3\nlog_a1 = 12\n"), three),
        "P:34:1: unknown key \"m\" in [[sn_curve]] (expected one of name, m1, log_a1, n_knee, m2, log_a2, \
         thickness_exponent, reference_thickness_mm)"
    );
    assert_eq!(
        load_error(&format!("{}{}", curve("m1 = 3\nlog_a1 = 12\n"), curve("m1 = 4\nlog_a1 = 13\n")), three),
        "P:37:8: [[sn_curve]] \"u\": duplicate S-N curve name"
    );
    // Used from [[long_term.fatigue]]: an unknown name lists the user curves, and the
    // environment of the DNV tables does not apply to one.
    let set = |fatigue: &str| {
        format!(
            "{}\n{HEAD}\n[[long_term.fatigue]]\noutput = \"root\"\n{fatigue}",
            curve("m1 = 3\nlog_a1 = 12\n")
        )
    };
    assert_eq!(
        load_error(&set("sn_curve = \"v\"\n"), three),
        "P:44:12: [[long_term]] \"L\" fatigue \"root\": sn_curve: S-N curve: 'v' is not a DNV-RP-C203 curve \
         (in air); expected one of B1, B2, C, C1, C2, D, E, F, F1, F3, G, W1, W2, W3, or a [[sn_curve]]: \"u\""
    );
    assert_eq!(
        load_error(&set("sn_curve = \"u\"\nenvironment = \"seawater_cp\"\n"), three),
        "P:45:15: [[long_term]] \"L\" fatigue \"root\": environment applies to the DNV-RP-C203 curves; \"u\" is \
         a [[sn_curve]] (its m and log a are for its own environment)"
    );
}

#[test]
fn a_scatter_normalised_within_its_tolerance_is_a_warning() {
    // percent, summing to 99.5: within 1 %, normalised, and said so by the run and the check
    let (_tmp, dir) = project(ONE_CELL_SET, "# values = percent\nhs_m,7\n3,99.5\n4,0\n");
    let scatter = dir.join("scatter.csv").display().to_string();
    let want = "warning: [[long_term]] \"one cell\": S: the percent values sum to 99.5, not 100: normalised \
                (within the 1 % tolerance)";
    let p = load(&dir).expect("project loads");
    let mut pl = Pipeline::new();
    pl.disk_cache = false;
    let r = pl.run(&p, None).expect("run");
    let w: Vec<String> = r.long_term[0].warnings.iter().map(|w| w.replace(&scatter, "S")).collect();
    assert_eq!(w, [want]);
    let j = serde_json::to_value(&r).expect("json");
    let jw: Vec<String> = j["long_term"][0]["warnings"]
        .as_array()
        .expect("warnings")
        .iter()
        .filter_map(|w| w.as_str().map(|w| w.replace(&scatter, "S")))
        .collect();
    assert_eq!(jw, [want]);
    let check = Pipeline::new().check(&p).expect("check");
    assert!(check.warnings.iter().any(|x| x.replace(&scatter, "S") == want), "{:?}", check.warnings);
    // A sum that is 1 up to round-off (ten times 0.1 adds up to 0.9999999999999999 in floating
    // point) is not news.
    let (_tmp, dir) = project(
        ONE_CELL_SET,
        "# values = probability\nhs_m,5,6,7,8,9\n3,0.1,0.1,0.1,0.1,0.1\n4,0.1,0.1,0.1,0.1,0.1\n",
    );
    let d = deckspec::excitation::sea_state::ScatterDiagram::read(&dir.join("scatter.csv")).expect("parses");
    assert!(d.raw_sum != 1.0 && d.normalised.is_none(), "{}", d.raw_sum);
    let r = Pipeline::new().check(&load(&dir).expect("loads")).expect("check");
    assert!(r.warnings.iter().all(|w| !w.contains("normalised")), "{:?}", r.warnings);
}

#[test]
fn bad_beam_stress_outputs_are_errors_with_their_place() {
    let three = "# values = probability\nhs_m,7\n1,0.5\n3,0.5\n";
    // Load-time errors: the [[output]] table on line 32.
    let out = |body: &str| format!("[[output]]\nname = \"b\"\nquantity = \"beam_stress\"\n{body}");
    assert_eq!(
        load_error(&out("element = 20\n"), three),
        "P:32:1: [[output]] \"b\": beam_stress: give point = [y, z], the section point (m) along the section \
         axes n1, n2 from the beam's node line"
    );
    assert_eq!(
        load_error(&out("element = 20\npoint = [0.01, 0.0, 0.0]\n"), three),
        "P:32:1: [[output]] \"b\": point = [0.01, 0.0, 0.0]: expected two finite numbers [y, z] (m) along the \
         section axes n1, n2"
    );
    assert_eq!(
        load_error(&out("element = 20\npoint = [0.01, 0.0]\ncomponent = \"my\"\n"), three),
        "P:32:1: [[output]] \"b\": beam_stress takes element or elset, point and end (not node, nset, dof or \
         component): it gives the nominal axial stress at the section point"
    );
    assert_eq!(
        load_error(&out("point = [0.01, 0.0]\n"), three),
        "P:32:1: [[output]] \"b\": beam_stress: give exactly one of element (id) and elset"
    );
    assert_eq!(
        load_error(&out("element = 20\npoint = [0.01, 0.0]\nend = 3\n"), three),
        "P:32:1: [[output]] \"b\": end = 3: an element end is 1 or 2"
    );
    assert_eq!(
        load_error(
            "[[output]]\nname = \"b\"\nquantity = \"section_force\"\nelement = 20\npoint = [0, 0]\n",
            three
        ),
        "P:32:1: [[output]] \"b\": point applies to quantity = \"beam_stress\" only"
    );
    // Model errors, at the run's check of the outputs.
    let run_error = |body: &str| -> String {
        let (_tmp, dir) = project(&out(body), three);
        let shown = dir.join("project.toml").display().to_string();
        let p = load(&dir).expect("project loads");
        match Pipeline::new().check(&p) {
            Err(e) => e.to_string().replace(&shown, "P"),
            Ok(_) => panic!("no error for {body}"),
        }
    };
    assert_eq!(
        run_error("element = 1\npoint = [0, 0]\n"),
        "P:32:1: [[output]] \"b\": element 1 is S4: beam stresses are available for two-node beams (B31, B33) \
         with a *BEAM SECTION or *BEAM GENERAL SECTION"
    );
    assert_eq!(
        run_error("element = 30\npoint = [0, 0]\n"),
        "P:32:1: [[output]] \"b\": element 30 is MASS: beam stresses are available for two-node beams (B31, B33) \
         with a *BEAM SECTION or *BEAM GENERAL SECTION"
    );
    assert_eq!(
        run_error("element = 20\npoint = [50, 0]\n"),
        "P:32:1: [[output]] \"b\": point [y, z] = [50, 0] m lies outside the CIRC section of element 20 (y² + \
         z² ≤ r², r = 0.05 m); y is along n1, z along n2, from the node line, in metres"
    );
    assert_eq!(
        run_error("element = 99\npoint = [0, 0]\n"),
        "P:32:1: [[output]] \"b\": element 99 is not in the model"
    );
}

/// An output that no sea state moves (the displacement of a clamped node relative to the
/// deck) no longer fails the whole set: its return values are its mean (0 here, exactly), it
/// has no exceedance curve, and the set says so in a warning; the other outputs are as before.
#[test]
fn an_output_no_sea_state_moves_is_reported_still_with_a_warning() {
    let (_tmp, dir) = crate::common::long_term_strip();
    let toml = dir.join("project.toml");
    let text = std::fs::read_to_string(&toml).expect("read");
    let text = text.replace(
        "[[long_term]]",
        "[[output]]\nname = \"clamped\"\nnode = 1\nquantity = \"displacement\"\ndof = \"uz\"\n\n[[long_term]]",
    );
    std::fs::write(&toml, text).expect("write");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&load(&dir).expect("project loads"), None).expect("run");
    let lt = &r.long_term[0];
    let still = lt.report.outputs.iter().find(|o| o.name == "clamped uz").expect("the clamped output");
    assert!(still.exceedance.is_empty());
    assert!(still.return_values.iter().all(|v| v.value == 0.0), "{:?}", still.return_values);
    let k = lt.report.outputs.iter().position(|o| o.name == "clamped uz").expect("index");
    assert_eq!(
        deckspec::report::longterm::exceedance_curve(lt, k).map(|_| ()).unwrap_err().to_string(),
        "not applicable: exceedance of clamped uz: it does not move in any sea state (its return values are its mean)"
    );
    let tip = lt.report.outputs.iter().find(|o| o.name == "tip uz").expect("tip");
    assert!(!tip.exceedance.is_empty() && tip.return_values.iter().all(|v| v.value > 0.0));
    assert!(
        lt.warnings.contains(&"warning: [[long_term]] \"two headings\": output \"clamped uz\" does not move in any sea state (every spectral moment is zero): its return values are its mean, its fatigue damage 0".to_string()),
        "{:?}",
        lt.warnings
    );
}
