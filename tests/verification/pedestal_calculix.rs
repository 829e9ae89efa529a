//! Issue #18's benchmark model, the crane pedestal with flange (`generate::pedestal`), against
//! CalculiX on the same deck, so that the model `benches/solid.rs` times is known to be right.
//!
//! Model: `Pedestal::coarse()`: the bench's pedestal (steel, outer Ø 2.0 m, wall 40 mm, 4.0 m
//! high, flange ring Ø 2.4 m × 100 mm at the top, clamped at the base) on a coarse mesh: 1
//! cell across the wall, 1 across the overhang, 24 around, 6 up the wall, 1 through the flange;
//! 1,152 C3D10, 2,448 nodes, 6,912 free DOFs. Its deck, `Step::Frequency(30)`, is 221,990
//! bytes (not committed: the first test checks that the generator still writes exactly that
//! text, by its length and 64-bit FNV-1a hash, so the numbers below belong to it).
//!
//! CalculiX numbers: CalculiX 2.20 (Debian package calculix-ccx 2.20-1). The deck was
//! written by `DECKSPEC_SOLID_CELLS=1,1,24,6,1 DECKSPEC_SOLID_RUNS=1
//! DECKSPEC_SOLID_WRITE=pedestal_coarse.inp cargo bench --bench solid`, then
//! `OMP_NUM_THREADS=1 ccx -i pedestal_coarse` (4.2 s); the frequencies are the CYCLES/TIME
//! column of the `.dat` file's EIGENVALUE OUTPUT (7 significant digits).
//!
//! Findings: all 30 frequencies agree to ccx's 7 digits (deckspec's C3D10 is CalculiX's,
//! `solid_calculix.rs`). Modes come in pairs (the mesh has the symmetry of a 24-gon); modes
//! 1–2 (78.08 Hz) carry the largest rotational participation (ccx: 244.6 about x/y), the
//! pedestal bending with its wall ovalling, a short thin shell (L/D = 2, R/t = 25), not a
//! beam. On the bench mesh (90 around, 27 up) f1 is 77.22 Hz, 1.1 % lower.

use deckspec::generate::pedestal::Pedestal;
use deckspec::generate::solid_block::Step;

use crate::common::{frequencies, solve};

/// CalculiX 2.20's 30 frequencies (Hz) of the coarse pedestal's deck.
const CCX: [f64; 30] = [
    78.07894, 78.07894, 88.54391, 88.54391, 122.8545, 122.8545, 170.773, 176.0618, 176.0618, 186.0509,
    186.0509, 233.7039, 233.7039, 269.8521, 269.8521, 282.4054, 285.1814, 285.1814, 285.3966, 285.3966,
    349.8375, 349.8375, 353.5731, 353.5731, 374.6251, 374.6251, 415.344, 415.344, 458.7192, 458.7192,
];

/// ccx prints 7 significant digits (a rounding of ≤ 5e-7 relative at the leading digit 1);
/// deckspec's eigenpairs are converged to 1e-10: agreement to 1e-6 means the same numbers.
const SAME: f64 = 1e-6;

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

fn deck() -> String {
    Pedestal::coarse().build("pedestal_coarse.inp", Step::Frequency(30)).expect("pedestal").0
}

#[test]
fn the_coarse_pedestal_deck_is_the_one_calculix_solved() {
    let text = deck();
    assert_eq!((text.len(), fnv1a(text.as_bytes())), (221_990, 0x77b0_0bd1_90e5_c634));
}

#[test]
fn the_coarse_pedestal_read_from_its_deck_gives_calculix_frequencies() {
    let a = solve(&deck(), 30);
    let got = frequencies(&a);
    assert_eq!(got.len(), 30);
    let rel: Vec<f64> = got.iter().zip(CCX).map(|(g, w)| g / w - 1.0).collect();
    assert!(rel.iter().all(|r| r.abs() <= SAME), "{got:?}, relative {rel:?}");
    // no spurious zero modes, and the base is clamped: nothing rigid
    assert_eq!(a.modes.rigid, 0);
}
