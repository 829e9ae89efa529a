//! Helpers shared by the verification tests: `.inp` text to solved modes.

use deckspec::eigen::EigenOptions;
use deckspec::input::parse_inp_str;
use deckspec::modes::{ModalAnalysis, ModalOptions, analyse};

/// The `modes` lowest modes of the model in `text` (reader → elements → assembly → eigen
/// solver → modal quantities), default solver options.
pub fn solve(text: &str, modes: usize) -> ModalAnalysis {
    let model = parse_inp_str(text, "test.inp").expect("model parses");
    let opts = ModalOptions { eigen: EigenOptions { modes, ..EigenOptions::default() }, reference: None };
    analyse(&model, &opts).expect("modal analysis")
}

/// Natural frequencies (Hz) of the solved modes, ascending.
pub fn frequencies(a: &ModalAnalysis) -> Vec<f64> {
    (0..a.modes.len()).map(|i| a.frequency_hz(i)).collect()
}

/// Solid-element helpers (builder, dense assembly, distorted elements).
#[path = "../support/solid.rs"]
pub mod solid;

/// The CYCLES/TIME column of the first EIGENVALUE OUTPUT table of a ccx `.dat` file.
pub fn reference_hz(dat: &str) -> Vec<f64> {
    let mut lines = dat.lines().skip_while(|l| !l.contains("E I G E N V A L U E   O U T P U T")).skip(1);
    let mut out = Vec::new();
    for l in lines.by_ref() {
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() == 5 && f[0].parse::<usize>().is_ok() {
            out.push(f[3].parse::<f64>().expect("CYCLES/TIME"));
        } else if !out.is_empty() {
            break;
        }
    }
    out
}
