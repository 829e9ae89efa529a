//! `deckspec run` and `deckspec check` through the real binary: the tutorial project (JSON keys,
//! sane numbers, one σ against an independent quadrature), the fixture projects under
//! tests/data/projects/valid, and the golden invalid projects (exact error text, exit code).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use num_complex::Complex64;
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary in the package root (so paths in messages are relative to it).
fn deckspec(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_deckspec")).args(args).current_dir(root()).output().expect("binary runs")
}

fn json_run(args: &[&str]) -> Value {
    let out = deckspec(args);
    assert!(out.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn output<'a>(case: &'a Value, name: &str) -> &'a Value {
    case["outputs"]
        .as_array()
        .expect("outputs array")
        .iter()
        .find(|o| o["name"] == name)
        .unwrap_or_else(|| panic!("no output {name}"))
}

#[test]
fn tutorial_json_has_every_key_and_sane_numbers() {
    let v = json_run(&["run", "projects/tutorial-mast", "--format", "json"]);
    assert_eq!(v["schema"], "deckspec.run/2");
    for k in ["parse_s", "modes_s", "basis_s", "excitation_s", "response_s"] {
        assert!(v["timings"][k].as_f64().unwrap() >= 0.0, "timing {k}");
    }
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[0]["name"], "design sea, beam");
    let c = &cases[0];
    // Beam sea on a parametric vessel: sway (via roll) and heave excite, surge does not.
    let rms = &c["excitation"]["rms"];
    assert!(rms["y"].as_f64().unwrap() > 0.1 && rms["z"].as_f64().unwrap() > 0.1, "{rms:?}");
    assert!(rms["x"].as_f64().unwrap() < 1e-10);
    assert!(rms["rx"].as_f64().unwrap() > 0.0, "roll in a beam sea");
    // The warnings are the same whether the modes were solved or loaded from the cache.
    let warnings: Vec<&str> = v["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(warnings.iter().any(|w| w.contains("direction z: the 10 modes capture")), "{warnings:?}");
    // deckspec.run/2: one mode table for the run, none in the cases.
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 10);
    assert_eq!(v["model"]["modes"], 10);
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["mode"], i + 1);
    }
    assert!(cases.iter().all(|c| c.get("modes").is_none()), "a case repeats the mode table");
    // The first bending pair of the mast: 1.666 Hz (tests/modes_mast pins it against theory).
    let f1 = modes[0]["f_hz"].as_f64().unwrap();
    assert!((f1 - 1.666).abs() < 0.01, "f1 = {f1}");
    assert!((modes[0]["xi"].as_f64().unwrap() - 0.02).abs() < 0.01);
    assert!(c["overlap_percent"].as_f64().is_some());
    let lamp = output(c, "lamp displacement uy");
    assert_eq!(lamp["unit"], "m");
    let sigma = lamp["rms"].as_f64().unwrap();
    // A wave-band excitation far below the 1.67 Hz mode: the lamp follows the deck nearly
    // quasi-statically; centimetres, not metres nor microns.
    assert!(sigma > 1e-3 && sigma < 0.1, "σ = {sigma}");
    for k in ["peak_factor", "peak_factor_std", "expected_max"] {
        assert!(lamp["davenport"][k].as_f64().is_some(), "davenport.{k}");
    }
    let pf = lamp["davenport"]["peak_factor"].as_f64().unwrap();
    assert!(pf > 3.0 && pf < 5.0, "peak factor {pf}");
    assert!(lamp["nu0_hz"].as_f64().unwrap() > 0.0);
    assert!(lamp["mean"].as_f64().is_some());
    assert!(lamp["rsm"]["not_applicable"].as_str().unwrap().contains("PSD case"));
    assert!(lamp["overlap_percent"].as_f64().is_some());
    // Base totals: Fy balances the lamp's and the mast's inertia: of order m·σ_a ~ 1.6 t × 1 m/s².
    let fy = output(c, "base Fy")["rms"].as_f64().unwrap();
    assert!(fy > 500.0 && fy < 5000.0, "Fy = {fy}");
    let acc = output(c, "lamp acceleration uz");
    assert_eq!(acc["unit"], "m/s²");
    assert!(acc["overlap_percent"]["not_applicable"].is_string());
}

/// σ of the lamp's sway from the modal basis by direct quadrature, independent of the PSD
/// engine: S_y = Σ_ab T_a S_ab T_b* with T_a = Σ_ρ c_ρ (−Γ_ρa) H_ρ on the deck PSD's own
/// nodes (trapezoid). The modes (≥ 1.67 Hz = 10.5 rad/s) lie above the table (≤ 4 rad/s), so
/// the transfer is smooth on the 2000-point uniform table; a sea case's deck table is linear
/// between its rows (`Interpolation::Linear`, the law whose integral is the trapezoid), so the
/// trapezoid and the engine's grid differ only by the transfer's variation within a row
/// interval: measured 6.3e-9 (it was ~1e-4 with the log–log law); 1e-6 bounds it.
#[test]
fn tutorial_sigma_matches_direct_quadrature() {
    use deckspec::excitation::deck::{DeckOptions, DeckRequest, Vessel, deck_psd};
    use deckspec::excitation::parametric_vessel::{ParametricVessel, RollSpec};
    use deckspec::excitation::wave::WaveSpectrum;
    use deckspec::response::damping::Damping;

    let v = json_run(&["run", "projects/tutorial-mast", "--format", "json", "--case", "design sea, beam"]);
    assert_eq!(v["cases"].as_array().unwrap().len(), 1);
    let sigma_run = output(&v["cases"][0], "lamp displacement uy")["rms"].as_f64().unwrap();

    let model = deckspec::input::read_inp(&root().join("projects/tutorial-mast/mast.inp")).unwrap();
    let opts = deckspec::modes::ModalOptions {
        eigen: deckspec::eigen::EigenOptions { modes: 10, ..Default::default() },
        reference: Some([0.0; 3]),
    };
    let a = deckspec::modes::analyse(&model, &opts).unwrap();
    let node = model.node_index(13).unwrap();
    let out = deckspec::outputs::nodal(&model, &a, node, deckspec::model::Dof::Uy, false).unwrap();
    let basis = a.basis(vec![out]).unwrap();
    let xi =
        Damping::RayleighFit { f1_hz: 1.0, xi1: 0.02, f2_hz: 20.0, xi2: 0.02 }.ratios(&basis.omega).unwrap();
    let vessel =
        Vessel::Parametric(ParametricVessel::new(120.0, 20.0, 7.5, 0.7, RollSpec::Gm(1.5), 0.05).unwrap());
    let req = DeckRequest {
        heading_rad: 90f64.to_radians(),
        speed_m_s: 0.0,
        point_m: [20.0, -6.0, 12.0],
        spreading: None,
    };
    let (psd, _) =
        deck_psd(&WaveSpectrum::jonswap(5.0, 9.0, None).unwrap(), &vessel, &req, &DeckOptions::default())
            .unwrap();
    let c = &basis.outputs[0].modal;
    let sy: Vec<f64> = psd
        .omega
        .iter()
        .zip(&psd.s)
        .map(|(&w, s)| {
            let t: Vec<Complex64> = (0..6)
                .map(|k| {
                    (0..basis.len())
                        .map(|r| {
                            let h = 1.0
                                / Complex64::new(
                                    basis.omega[r].powi(2) - w * w,
                                    2.0 * xi[r] * basis.omega[r] * w,
                                );
                            h * (-c[r] * basis.participation[r][k])
                        })
                        .sum()
                })
                .collect();
            let mut acc = Complex64::new(0.0, 0.0);
            for p in 0..6 {
                for q in 0..6 {
                    acc += t[p] * s[p][q] * t[q].conj();
                }
            }
            acc.re
        })
        .collect();
    let var: f64 =
        psd.omega.windows(2).zip(sy.windows(2)).map(|(w, s)| 0.5 * (w[1] - w[0]) * (s[0] + s[1])).sum();
    let sigma_direct = var.sqrt();
    let rel = (sigma_run / sigma_direct - 1.0).abs();
    println!("σ lamp uy: run {sigma_run:.6e} m, direct quadrature {sigma_direct:.6e} m, rel. diff {rel:.2e}");
    assert!(rel < 1e-6, "run {sigma_run} vs direct {sigma_direct}");
}

#[test]
fn table_output_and_default_command() {
    let out = deckspec(&["run", "projects/tutorial-mast"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "case \"design sea, beam\"",
        "f (Hz)",
        "lamp displacement uy [m]",
        "base Fy [N]",
        "stage times (s)",
        "critical outputs (by E[max|y|]",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("· response: case \"design sea, beam\""), "progress on stderr: {err}");
    // No arguments: the tutorial project's table.
    let out = deckspec(&[]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("case \"short-period sea, beam\""));
}

#[test]
fn psd_amplitude_and_design_cases() {
    let v = json_run(&["run", "tests/data/projects/valid/psd-rsm", "--format", "json"]);
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    let psd = output(&cases[0], "top uy");
    assert!(psd["rms"].as_f64().unwrap() > 0.0);
    assert!(psd["rsm"]["not_applicable"].is_string());
    let reaction = output(&cases[0], "deck reaction ux");
    assert_eq!(reaction["unit"], "N");
    let design = output(&cases[2], "top uy");
    assert!(design["rms"]["not_applicable"].as_str().unwrap().contains("response-spectrum case"));
    let (srss, cqc, abs) = (
        design["rsm"]["srss"].as_f64().unwrap(),
        design["rsm"]["cqc"].as_f64().unwrap(),
        design["rsm"]["abs"].as_f64().unwrap(),
    );
    assert!(srss > 0.0 && srss <= abs * (1.0 + 1e-12) && cqc <= abs * (1.0 + 1e-12), "{srss} {cqc} {abs}");
    assert_eq!(cases[2]["excitation"]["kind"], "design_spectrum");
    // every case ranks all its outputs
    for c in cases {
        assert_eq!(
            c["critical"]["entries"].as_array().unwrap().len(),
            c["outputs"].as_array().unwrap().len()
        );
    }
    assert_eq!(cases[2]["critical"]["value"], "rsm_cqc");
    assert_eq!(cases[0]["critical"]["value"], "davenport_expected_max");
    assert!(cases[1]["excitation"]["peak"]["z"].as_f64().unwrap() > 0.0);
    // Sea state on an RAO table, quartering seas at 5 kn: every translation excited.
    let rao = &cases[3];
    assert_eq!(rao["excitation"]["kind"], "sea");
    for d in ["x", "y", "z"] {
        assert!(rao["excitation"]["rms"][d].as_f64().unwrap() > 1e-3, "{d}: {}", rao["excitation"]["rms"]);
    }
    let hs = rao["excitation"]["sea"]["hs_m"].as_f64().unwrap();
    assert!((hs - 3.0).abs() < 0.05, "Hs {hs}");
    assert!(output(rao, "top uy")["rms"].as_f64().unwrap() > 0.0);
}

#[test]
fn check_accepts_valid_projects() {
    for p in ["projects/tutorial-mast", "tests/data/projects/valid/psd-rsm"] {
        let out = deckspec(&["check", p]);
        assert!(out.status.success(), "{p}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).contains(": ok ("));
    }
}

/// Each golden project's `check` and `run` print exactly `expected_stderr.txt` as the error
/// and exit with `expected_exit_code`.
#[test]
fn invalid_golden_projects() {
    let dir = root().join("tests/data/projects/invalid");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["bad-table", "bad-unit", "missing-file", "unknown-key"]);
    for name in names {
        let p = Path::new("tests/data/projects/invalid").join(&name);
        let expected = std::fs::read_to_string(dir.join(&name).join("expected_stderr.txt")).unwrap();
        let code: i32 = std::fs::read_to_string(dir.join(&name).join("expected_exit_code"))
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        let out = deckspec(&["check", p.to_str().unwrap()]);
        assert_eq!(String::from_utf8_lossy(&out.stderr), expected, "check {name}");
        assert_eq!(out.status.code(), Some(code), "check {name}");
        let out = deckspec(&["run", p.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().last().unwrap_or("");
        assert_eq!(format!("{last}\n"), expected, "run {name}");
        assert_eq!(out.status.code(), Some(code), "run {name}");
    }
}

#[test]
fn golden_messages_name_file_line_and_key() {
    // The texts themselves, so a regression in the golden files is visible here too.
    let read = |n: &str| {
        std::fs::read_to_string(
            root().join("tests/data/projects/invalid").join(n).join("expected_stderr.txt"),
        )
        .unwrap()
    };
    assert_eq!(
        read("unknown-key"),
        "error: tests/data/projects/invalid/unknown-key/project.toml:15:1: unknown key \"hz\" in [[case]] (expected one of \
         name, sea, vessel, crane_position, heading_deg, speed_kn, duration_h, deck_psd, amplitude_spectrum, \
         design_spectrum)\n"
    );
    assert_eq!(
        read("missing-file"),
        "error: tests/data/projects/invalid/missing-file/project.toml:11:12: [[case]] \"given psd\" deck_psd: file \
         \"no_such_psd.csv\" not found (tests/data/projects/invalid/missing-file/no_such_psd.csv)\n"
    );
    assert_eq!(
        read("bad-table"),
        "error: tests/data/projects/invalid/bad-table/psd.csv:7: column 1 (frequency): 0.2 is not greater than 0.3 on \
         line 6 (values must increase strictly)\n"
    );
    assert_eq!(
        read("bad-unit"),
        "error: tests/data/projects/invalid/bad-unit/psd.csv:1: frequency_unit 'khz' is not hz or rad_s\n"
    );
}

#[test]
fn exit_codes_for_usage_and_analysis_errors() {
    let out = deckspec(&["run", "tests/data/projects/no-such-project"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .starts_with("error: tests/data/projects/no-such-project/project.toml: cannot read:")
    );
    let out = deckspec(&["run", "projects/tutorial-mast", "--case", "storm"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: no case named \"storm\" in projects/tutorial-mast/project.toml (cases: \"design sea, beam\", \
         \"short-period sea, beam\")\n"
    );
    let out = deckspec(&["run", "--format", "xml", "projects/tutorial-mast"]);
    assert_eq!(out.status.code(), Some(2), "clap usage error");
    let out = deckspec(&["run", "tests/data/projects/valid/coverage-error"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.lines()
            .last()
            .unwrap()
            .starts_with("error: case \"deck psd\": excitation does not cover mode(s) 1 (1.6661 Hz)"),
        "{err}"
    );
}
