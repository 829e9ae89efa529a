//! `*SHELL SECTION, NODAL THICKNESS` against CalculiX (issue #18): shellf and shellf2 (the
//! same 1 × 1 mm S8 cantilever plate, clamped at x = 0, thickness 0.01 … 0.03 mm at the nodes
//! of its 2 × 2 elements; E = 210000 MPa, ν = 0.3, ρ = 7.8e-9 t/mm³), and a mesh-convergence
//! study of the same plate.
//!
//! CalculiX expands an S8 into a C3D20 brick through the thickness (its nodes at xᵢ ± hᵢ/2
//! nᵢ, the geometry deckspec's degenerated S8 interpolates too), deckspec integrates a
//! Reissner–Mindlin shell; on the decks' 2 × 2 mesh both lock in shear (a/h ≈ 50, full 3 × 3
//! integration) and differently: deckspec is −0.06 % (the in-plane mode 6) … −8.3 % lower.
//! The same holds with a uniform thickness (the deck with 0.02 mm and no NODAL THICKNESS:
//! −4.9, −1.7, −3.2, −2.5, −2.0 % on f1 … f5, `ccx` against `deckspec modes` on it), so the
//! difference is the S8 formulation, not the thickness field. The study settles it:
//! `tests/data/calculix/shellf_refined_N.inp` (N × N S8, written by `shellf_refined.py`,
//! the thickness at each node sampled from shellf's own field, so every mesh carries the same
//! thickness field) converge in both codes, and towards each other: the f1 difference is
//! −3.5, −3.2, −2.5, −1.7 % at N = 2, 4, 8, 16 and −1.0 % at N = 32 (ccx 10042.2 Hz,
//! deckspec 9940.19 Hz; not committed, 1.4 MB), modes 2–8 at N = 32 within 0.6 %. A thickness
//! field read wrongly moves f1 far more: the plate 0.02 mm thick throughout has f1 = 17343 Hz
//! at N = 16 (+73 %), 0.01 mm would have about half that (f ∝ h: −14 %).
//!
//! CalculiX numbers: CalculiX 2.20 (Debian package calculix-ccx 2.20-1), `ccx -i
//! shellf_refined_N` in a scratch copy, the CYCLES/TIME column of the `.dat` EIGENVALUE OUTPUT;
//! for shellf/shellf2 the committed `.dat.ref` (the same as ccx 2.20 prints).

use std::path::Path;

use deckspec::eigen::EigenOptions;
use deckspec::input::read_inp;
use deckspec::modes::{ModalOptions, analyse};

use crate::common::reference_hz;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference-decks/calculix");

fn frequencies(path: &str, modes: usize) -> Vec<f64> {
    let model = read_inp(Path::new(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
    let opts = ModalOptions { eigen: EigenOptions { modes, ..EigenOptions::default() }, reference: None };
    let a = analyse(&model, &opts).unwrap_or_else(|e| panic!("{path}: {e}"));
    (0..modes).map(|i| a.frequency_hz(i)).collect()
}

#[test]
fn shellf_and_shellf2_differ_from_calculix_by_the_s8_formulation_measured() {
    assert!(Path::new(DIR).is_dir(), "{DIR} is missing (the reference decks must be beside the project)");
    // deckspec / ccx − 1, measured 2026-12-21 (the two decks differ only in their loads)
    let measured = [
        -3.49e-2, -1.983e-2, -2.372e-2, -3.425e-2, -3.003e-2, -6.27e-4, -3.234e-2, -6.663e-2, -8.297e-2,
        -7.954e-2,
    ];
    for name in ["shellf", "shellf2"] {
        let want = reference_hz(&std::fs::read_to_string(format!("{DIR}/{name}.dat.ref")).expect("dat.ref"));
        assert_eq!(want.len(), 10, "{name}");
        let got = frequencies(&format!("{DIR}/{name}.inp"), 10);
        for (i, ((g, w), m)) in got.iter().zip(&want).zip(measured).enumerate() {
            // the measured difference to 3 digits, and the reference's 7-digit rounding
            let r = g / w - 1.0;
            assert!((r - m).abs() <= 0.005 * m.abs() + 1e-6, "{name} mode {}: {r:.4e}", i + 1);
        }
    }
}

#[test]
fn refined_meshes_of_shellf_converge_towards_calculix() {
    // ccx 2.20 f1 … f5 (Hz) of tests/data/calculix/shellf_refined_N.inp
    let ccx: [(usize, [f64; 5]); 3] = [
        (4, [12843.28, 47382.72, 137253.8, 174028.3, 192888.2]),
        (8, [10833.90, 41886.83, 116177.0, 159730.3, 168928.7]),
        (16, [10222.12, 40110.91, 110070.0, 156345.1, 162193.3]),
    ];
    let mut previous = f64::INFINITY;
    for (n, want) in ccx {
        let path = format!("{}/tests/data/calculix/shellf_refined_{n}.inp", env!("CARGO_MANIFEST_DIR"));
        let got = frequencies(&path, 5);
        let rel: Vec<f64> = got.iter().zip(want).map(|(g, w)| g / w - 1.0).collect();
        // f1's gap closes with the mesh (measured −3.16, −2.49, −1.72 %); every mode is
        // below ccx (deckspec's shell locks less than ccx's brick) by less than f1's gap
        // at N = 4 (3.2 %)
        assert!(rel[0].abs() < previous, "N = {n}: {rel:?}");
        previous = rel[0].abs();
        assert!(rel.iter().all(|&r| (-0.033..0.0).contains(&r)), "N = {n}: {rel:?}");
    }
    assert!(previous < 0.018, "N = 16: f1 {previous:.3e}");
}
