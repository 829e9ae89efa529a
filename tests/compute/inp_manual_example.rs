//! The worked example of a two-part deck with a coupling in the manual
//! (`assets/manual/inp.md`, between the markers `<!-- example: two-part deck -->` and
//! `<!-- end example -->`), read from the manual itself so that the manual cannot drift
//! from what the reader does (issue #17 item 7): it reads, solves, and equals the same model
//! written flat with the jib's root node merged into the mast's top node.

use deckspec::input::parse_inp_str;
use deckspec::modes::{ModalOptions, analyse};

const MANUAL: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/manual/inp.md"));

/// The deck between the markers, without its code fence.
fn example() -> String {
    let start = MANUAL.find("<!-- example: two-part deck -->").expect("start marker in inp.md");
    let end = MANUAL.find("<!-- end example -->").expect("end marker in inp.md");
    let block = &MANUAL[start..end];
    let open = block.find("```text\n").expect("a ```text fence") + "```text\n".len();
    let close = block[open..].find("```").expect("a closing fence") + open;
    block[open..close].to_string()
}

/// The same model flat: mast nodes 1..5, jib nodes 5 (the mast top, merged), 12, 13, 14.
const FLAT: &str = "*HEADING\nflat\n*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n\
*NODE\n1, 0, 0, 0\n2, 0, 0, 0.5\n3, 0, 0, 1\n4, 0, 0, 1.5\n5, 0, 0, 2\n12, 0.5, 0, 2\n13, 1, 0, 2\n14, 1.5, 0, 2\n\
*ELEMENT, TYPE=B31, ELSET=TUBE\n1, 1, 2\n2, 2, 3\n3, 3, 4\n4, 4, 5\n\
*ELEMENT, TYPE=B31, ELSET=ARM\n11, 5, 12\n12, 12, 13\n13, 13, 14\n*ELEMENT, TYPE=MASS, ELSET=HOOK\n19, 14\n\
*BEAM SECTION, ELSET=TUBE, MATERIAL=STEEL, SECTION=PIPE\n0.06, 0.005\n1, 0, 0\n\
*BEAM SECTION, ELSET=ARM, MATERIAL=STEEL, SECTION=RECT\n0.05, 0.08\n0, 0, 1\n*MASS, ELSET=HOOK\n100.\n\
*BOUNDARY\n1, ENCASTRE\n*STEP\n*FREQUENCY\n6\n*END STEP\n";

/// The coupling of coincident nodes on all six DOFs is u_s = u_r, θ_s = θ_r: the merged
/// node, eliminated exactly, so the frequencies agree to rounding (bound 1e-8 relative over
/// six modes); and the coupling is there (one equation per DOF, 6), the reader's
/// coincident-node warning names the two nodes.
#[test]
fn the_manual_two_part_example_reads_and_equals_the_flat_model() {
    let text = example();
    let m = parse_inp_str(&text, "inp.md").unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(m.equations.len(), 6);
    assert!(m.warnings.iter().any(|w| w.to_string().contains("coincides with")), "{:?}", m.warnings);
    let flat = parse_inp_str(FLAT, "flat.inp").unwrap_or_else(|e| panic!("{e}"));
    let mut opts = ModalOptions::default();
    opts.eigen.modes = 6;
    let a = analyse(&m, &opts).expect("example solves");
    let b = analyse(&flat, &opts).expect("flat solves");
    for i in 0..6 {
        let (x, y) = (a.frequency_hz(i), b.frequency_hz(i));
        assert!(x > 0.5, "mode {}: {x} Hz", i + 1);
        assert!((x - y).abs() < 1e-8 * y, "mode {}: example {x} Hz, flat {y} Hz", i + 1);
    }
}
