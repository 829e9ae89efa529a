//! CalculiX's own decks with a linear `*STATIC` step on solids followed by `*STEP,
//! PERTURBATION` and `*FREQUENCY` (issue #19: the modes about the loaded state, K + K_σ with
//! M), read from `../shared/reference-decks/calculix/` and compared to the CYCLES/TIME
//! column of the first EIGENVALUE OUTPUT table of their `.dat.ref` or, for variants of them,
//! to the installed CalculiX 2.20 (`ccx -i NAME`, the variant decks made as the functions
//! below make them; the numbers are in the tests).
//!
//! Both decks are a C3D20R cantilever 1 × 1.5 × 8 mm (E = 210 000 MPa, 8 elements), and on
//! both the unloaded modes of deckspec and ccx agree to 1e-9 (same C3D20R). Loaded, they do
//! not agree to the reference's digits, and the difference is a difference of theory:
//! deckspec's prestressed stiffness is the first-order K + K_σ about the undeformed
//! geometry (the stress of the linear static state in K_σ, nothing else); CalculiX's
//! perturbation stiffness after a static step also depends on the static displacements
//! themselves (the measured differences grow with the strain and the deflection of the
//! static state as the initial-displacement terms do, shown below). Both are the same as the
//! static state's displacements go to zero at a fixed ratio of the load to the buckling load.
//!
//! - **beamf2** (axial compression on the free end, "the lowest frequency is nearly zero,
//!   i.e. the buckling load is reached"): ccx's f1 is 705 Hz, 0.27 % below its buckling load
//!   (extrapolated from its f1² at 0.9 and 1.0 times the load); deckspec's buckling load is
//!   0.27 % lower, and the deck's load exceeds it by 1e-5: deckspec refuses the deck as
//!   beyond a buckling load (factor 1.0000). The drop of f1² with the load, 1 − f1²/f0², is
//!   0.23 % (at half the load) to 0.28 % (at 0.9) larger in deckspec than in ccx; on the same
//!   column twice as long (load / 4: the same fraction of its buckling load, a quarter of the
//!   axial strain, which is 3.2e-3 at the deck's load) 0.053 % to 0.058 %: the difference
//!   scales with the strain (ratio 4.3 to 4.8 for the expected 4), an O(ε) effect of the
//!   static displacements, not a difference in K_σ.
//! - **beamf3** (a lateral tip load of 500 N on one node): the linear static tip deflection is
//!   PL³/(3EI) = 1.45 mm, 18 % of the span (tip rotation ≈ 0.27 rad): far outside the first-order
//!   theory. The frequencies differ by up to 5.0 % (mode 3). At a tenth of the load the worst
//!   difference is 7.9e-4: the difference falls as the square of the load (the bending
//!   preload's first-order effect on these modes cancels by the antisymmetry of the bending
//!   stress; what remains is quadratic in the load, and the two theories' quadratic terms
//!   differ).

use crate::common::reference_hz;
use std::fmt::Write as _;
use std::path::Path;

use deckspec::eigen::EigenOptions;
use deckspec::input::{parse_inp_str, read_inp};
use deckspec::modes::{ModalOptions, analyse};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference-decks/calculix");

/// deckspec's and ccx's frequencies (Hz) of deck `name`.
fn frequencies(name: &str) -> (Vec<f64>, Vec<f64>) {
    assert!(Path::new(DIR).is_dir(), "{DIR} is missing (the reference decks must be beside the project)");
    let dat = std::fs::read_to_string(format!("{DIR}/{name}.dat.ref")).expect("dat.ref");
    let want = reference_hz(&dat);
    assert!(!want.is_empty(), "{name}: no eigenvalue table in the reference");
    let model = read_inp(Path::new(&format!("{DIR}/{name}.inp"))).expect("deck reads");
    assert!(model.preload.is_some(), "{name}: the static step is the preload of the frequency step");
    let modes = model.modes_requested.unwrap_or(want.len());
    let opts = ModalOptions { eigen: EigenOptions { modes, ..EigenOptions::default() }, reference: None };
    let a = analyse(&model, &opts).expect("prestressed modes");
    let got: Vec<f64> = (0..a.modes.len()).map(|i| a.frequency_hz(i)).collect();
    (got, want)
}

/// deckspec's frequencies (Hz) of a deck text.
fn frequencies_of(text: &str, modes: usize) -> Result<Vec<f64>, String> {
    let model = parse_inp_str(text, "variant.inp").map_err(|e| e.to_string())?;
    let opts = ModalOptions { eigen: EigenOptions { modes, ..EigenOptions::default() }, reference: None };
    let a = analyse(&model, &opts).map_err(|e| e.to_string())?;
    Ok((0..a.modes.len()).map(|i| a.frequency_hz(i)).collect())
}

/// beamf2 with its tip load scaled by `load` and its length by `stretch` (z of every node).
fn beamf2_variant(load: f64, stretch: f64) -> String {
    let text = std::fs::read_to_string(format!("{DIR}/beamf2.inp")).expect("beamf2");
    let mut out = String::new();
    let mut in_nodes = false;
    for l in text.lines() {
        if l.starts_with('*') {
            in_nodes = l.to_ascii_uppercase().starts_with("*NODE");
            out.push_str(l);
        } else if l == "LAST,3,-48.155" {
            write!(out, "LAST,3,{:e}", -48.155 * load / (stretch * stretch)).expect("writing to a String");
        } else if in_nodes {
            let f: Vec<&str> = l.split(',').collect();
            let z: f64 = f[3].trim().parse().expect("z");
            write!(out, "{},{},{},{:e}", f[0], f[1], f[2], z * stretch).expect("writing to a String");
        } else {
            out.push_str(l);
        }
        out.push('\n');
    }
    out
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b) / b
}

#[test]
fn beamf2_is_refused_as_beyond_its_buckling_load_by_the_first_order_theory() {
    assert!(Path::new(DIR).is_dir(), "{DIR} is missing (the reference decks must be beside the project)");
    let model = read_inp(Path::new(&format!("{DIR}/beamf2.inp"))).expect("beamf2 reads");
    assert!(model.preload.is_some(), "the static step is the preload of the frequency step");
    let opts = ModalOptions { eigen: EigenOptions { modes: 10, ..EigenOptions::default() }, reference: None };
    let err = analyse(&model, &opts).expect_err("beyond the buckling load").to_string();
    assert_eq!(
        err,
        format!(
            "load case `step at {DIR}/beamf2.inp:375:1`: K + K_σ is not positive definite, the preload is \
             beyond a buckling load: lowest buckling factor estimate 1.0000 (the loads times 1.0000 make K + \
             K_σ singular); no modes are computed about an unstable state"
        )
    );
}

#[test]
fn beamf2_at_part_of_its_load_differs_from_ccx_by_the_axial_strain() {
    // ccx 2.20 on the variants (`ccx -i b2`; f1, f2 in Hz from the .dat): (load, stretch) →
    // unloaded f1, loaded f1
    let ccx = [
        (0.5, 1.0, 1.309603e4, 9.466932e3),
        (0.9, 1.0, 1.309603e4, 4.359296e3),
        (0.5, 2.0, 3.289582e3, 2.379012e3),
        (0.9, 2.0, 3.289582e3, 1.107916e3),
    ];
    let mut excess = Vec::new();
    for (load, stretch, f0_ccx, f_ccx) in ccx {
        let f0 = frequencies_of(&beamf2_variant(0.0, stretch), 2).expect("unloaded")[0];
        let f = frequencies_of(&beamf2_variant(load, stretch), 2).expect("loaded")[0];
        // the unloaded mesh is CalculiX's C3D20R: the reference's 7 digits (≤ 5e-7)
        assert!(relative(f0, f0_ccx).abs() < 1e-6, "unloaded f1 {f0} against ccx {f0_ccx}");
        let drop = 1.0 - (f / f0).powi(2);
        let drop_ccx = 1.0 - (f_ccx / f0_ccx).powi(2);
        let d = relative(drop, drop_ccx);
        println!("load {load} stretch {stretch}: f1 {f} Hz (ccx {f_ccx}), drop of f1² {d:+.3e} against ccx");
        excess.push(d);
    }
    // measured +2.30e-3, +2.77e-3 (the deck's length), +5.33e-4, +5.73e-4 (twice as long):
    // positive and below the axial strain at the buckling load, ε_cr ≈ 3.2e-3 / stretch² (the
    // deck's load, 21 × 48.155 N on 1.5 mm², is σ = 674 MPa, ε = 3.2e-3)
    for (d, (_, stretch, ..)) in excess.iter().zip(ccx) {
        let strain = 3.2e-3 / (stretch * stretch);
        assert!(*d > 0.0 && *d < strain, "drop excess {d:+.3e} against the strain {strain:.2e}");
    }
    // and it scales as the strain: 1/stretch² at the same fraction of the buckling load
    for k in 0..2 {
        let ratio = excess[k] / excess[k + 2];
        assert!((3.5..5.5).contains(&ratio), "load {}: ratio {ratio} for 4", ccx[k].0);
    }
}

#[test]
fn beamf3_agrees_with_ccx_as_its_deflection_goes_to_zero() {
    let (got, want) = frequencies("beamf3");
    assert_eq!(got.len(), want.len(), "beamf3: modes");
    // at the deck's load (tip deflection 18 % of the span): measured relative differences
    // +2.2e-3, −8.4e-3, −5.0e-2, +3.3e-2, +1.8e-3, −2.0e-2, −8.6e-3, −2.0e-2, −3.7e-3, −7.0e-3
    let worst = got.iter().zip(&want).map(|(g, w)| relative(*g, *w).abs()).fold(0.0, f64::max);
    println!("beamf3 at the deck's load: worst {worst:.3e}");
    assert!(worst < 5.5e-2, "beamf3: worst {worst:.3e}");
    // ccx 2.20 at a tenth of the load (`100,2,50.`): the first 10 frequencies (Hz)
    let ccx = [
        1.309182e4, 1.932111e4, 7.681853e4, 8.697192e4, 1.059603e5, 1.630343e5, 1.976428e5, 2.562121e5,
        2.611609e5, 3.518626e5,
    ];
    let text = std::fs::read_to_string(format!("{DIR}/beamf3.inp")).expect("beamf3");
    assert!(text.contains("\n100,2,500.\n"), "beamf3's tip load");
    let got =
        frequencies_of(&text.replace("\n100,2,500.\n", "\n100,2,50.\n"), 10).expect("a tenth of the load");
    let worst = got.iter().zip(&ccx).map(|(g, w)| relative(*g, *w).abs()).fold(0.0, f64::max);
    println!("beamf3 at a tenth of the load: worst {worst:.3e}");
    // measured 7.9e-4 (mode 3; 1/63 of the deck load's 5.0e-2: falls as the load squared, as
    // both theories' shifts do, their quadratic coefficients differing)
    assert!(worst < 1e-3, "beamf3 at a tenth of the load: worst {worst:.3e}");
}
