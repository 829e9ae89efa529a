//! The `.inp` reader on solid elements (issue #18): `*ELEMENT, TYPE=C3D…` with CalculiX's
//! continued records and `*SOLID SECTION` without a data line. The solid-block generator
//! writes a deck and builds the same `Model` by hand, so the reader's model must equal the
//! generator's for every solid type; the refusals are in `inp_errors` (golden decks).

use deckspec::eigen::EigenOptions;
use deckspec::generate::solid_block::{SolidBlock, Step};
use deckspec::input::parse_inp_str;
use deckspec::model::{ElementType, Property};
use deckspec::modes::{ModalOptions, analyse};

use deckspec::element::solid::TYPES;

#[test]
fn every_solid_type_reads_to_the_generators_model_and_modes() {
    for kind in TYPES {
        // two cells each way: a column one cell thick lets C3D20R's zero-energy mode of the
        // 2 × 2 × 2 rule through (K + M then factorises only by luck of the rounding)
        let block = SolidBlock::steel(kind, [0.4, 0.2, 0.2], [2, 2, 2]);
        let (text, built) = block.build("block.inp", Step::Frequency(4)).expect("block");
        if kind.node_count() > 15 {
            // the generator continues the 20-node records on a second line, as CalculiX does
            assert!(
                text.lines().any(|l| l.trim_end().ends_with(',')),
                "{}: no continued record",
                kind.name()
            );
        }
        let read = parse_inp_str(&text, "block.inp").unwrap_or_else(|e| panic!("{}: {e}", kind.name()));
        assert_eq!(read.nodes.len(), built.nodes.len());
        for (a, b) in read.nodes.iter().zip(&built.nodes) {
            assert_eq!(a.id, b.id);
            // the deck prints 13 significant digits
            for k in 0..3 {
                assert!((a.xyz[k] - b.xyz[k]).abs() <= 1e-12, "{}: node {} moved", kind.name(), a.id);
            }
        }
        assert_eq!(read.elements.len(), built.elements.len());
        for (a, b) in read.elements.iter().zip(&built.elements) {
            assert_eq!((a.id, a.kind, &a.nodes), (b.id, b.kind, &b.nodes), "{}", kind.name());
            let p = a.property.map(|p| &read.properties[p]);
            assert!(matches!(p, Some(Property::Solid { .. })), "{}: property {p:?}", kind.name());
        }
        assert_eq!(read.supports.len(), built.supports.len());
        assert_eq!(read.modes_requested, Some(4));
        assert!(read.warnings.is_empty(), "{}: {:?}", kind.name(), read.warnings);
        // and the same modes: identical matrices up to the printed coordinates' rounding
        // (1e-13 relative), so 1e-9 on the frequencies is far above the solver's own 1e-10
        // residual floor and still 1e4 below any element-formulation difference
        let opts =
            ModalOptions { eigen: EigenOptions { modes: 4, ..EigenOptions::default() }, reference: None };
        let fb = analyse(&built, &opts).unwrap_or_else(|e| panic!("{} built: {e}", kind.name()));
        let fa = analyse(&read, &opts).unwrap_or_else(|e| panic!("{} read: {e}", kind.name()));
        for i in 0..4 {
            let (x, y) = (fa.frequency_hz(i), fb.frequency_hz(i));
            assert!((x - y).abs() <= 1e-9 * y, "{} mode {}: read {x} Hz, built {y} Hz", kind.name(), i + 1);
        }
    }
}

#[test]
fn a_c3d10_record_continued_after_any_field_reads_like_one_line() {
    // CalculiX's segmenttet.inp breaks C3D10 records after the 7th node with a trailing
    // comma; the same element on one line must give the same model.
    let deck = |record: &str| {
        format!(
            "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 0, 1, 0\n4, 0, 0, 1\n5, 0.5, 0, 0\n6, 0.5, 0.5, 0\n7, 0, 0.5, 0\n\
             8, 0, 0, 0.5\n9, 0.5, 0, 0.5\n10, 0, 0.5, 0.5\n*ELEMENT, TYPE=C3D10, ELSET=T\n{record}\n\
             *MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n*SOLID SECTION, ELSET=T, MATERIAL=STEEL\n\
             *BOUNDARY\n1, 1, 3\n2, 2, 3\n3, 3\n*STEP\n*FREQUENCY\n3\n*END STEP\n"
        )
    };
    let one = parse_inp_str(&deck("1, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10"), "t.inp").expect("one line");
    let two = parse_inp_str(&deck("1, 1, 2, 3, 4, 5, 6, 7, \n8, 9, 10"), "t.inp").expect("two lines");
    assert_eq!(one.elements[0].nodes, two.elements[0].nodes);
    assert_eq!(one.elements[0].nodes.len(), 10);
    assert_eq!(one.elements[0].kind, ElementType::C3D10);
}

/// A block of two cubes (nodes 1 … 12) whose element records are `records`.
fn two_cubes(kind: &str, records: &str) -> String {
    format!(
        "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n5, 0, 0, 1\n6, 1, 0, 1\n7, 1, 1, 1\n8, 0, 1, 1\n\
         9, 2, 0, 0\n10, 2, 1, 0\n11, 2, 0, 1\n12, 2, 1, 1\n\
         *ELEMENT, TYPE={kind}, ELSET=B\n{records}\n\
         *MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n*SOLID SECTION, ELSET=B, MATERIAL=STEEL\n\
         *BOUNDARY\n1, 1, 3\n4, 1, 3\n5, 1, 3\n8, 1, 3\n*STEP\n*FREQUENCY\n3\n*END STEP\n"
    )
}

#[test]
fn solid_records_with_more_node_fields_read_the_first_ones_as_calculix_and_warn_once() {
    // CalculiX's beam_sens_freq_coord1, sens_modalstress, transition (C3D8) and dloadlinIf
    // (C3D8I) give 10 node fields on each record; ccx reads the first 8 (elements.f:479).
    let exact = "1, 1, 2, 3, 4, 5, 6, 7, 8\n2, 2, 9, 10, 3, 6, 11, 12, 7";
    for kind in ["C3D8", "C3D8I"] {
        let want = parse_inp_str(&two_cubes(kind, exact), "b.inp").expect("8 fields");
        assert!(want.warnings.is_empty(), "{:?}", want.warnings);
        // ten fields on a line, then a record continued past its 8th node (ccx cuts the
        // continuation line at the 8th node too: `if(nteller+n.gt.nope) n=nope-nteller`);
        // nodes 13 and 14 are not defined, and need not be: neither ccx nor deckspec reads them
        let long = "1, 1, 2, 3, 4, 5, 6, 7, 8, 13, 14\n2, 2, 9, 10, 3, 6, \n11, 12, 7, 14";
        let got = parse_inp_str(&two_cubes(kind, long), "b.inp").expect("10 fields");
        assert_eq!(
            got.elements.iter().map(|e| &e.nodes).collect::<Vec<_>>(),
            want.elements.iter().map(|e| &e.nodes).collect::<Vec<_>>(),
            "{kind}"
        );
        let w: Vec<String> = got.warnings.iter().map(ToString::to_string).collect();
        assert_eq!(
            w[0],
            format!(
                "b.inp:15:28: warning: element 1: fields 13, 14 after the 8 nodes of a {kind} record not \
                 read (1 more record of this block likewise): CalculiX reads the first 8 node fields of \
                 a solid record and ignores the rest (ccx 2.20 src/elements.f:479), so deckspec does \
                 too; the nodes named there are not part of the element"
            ),
            "{kind}"
        );
        assert_eq!(w.len(), 1, "{w:?}");
    }
}

#[test]
fn beam_and_shell_records_with_more_node_fields_stay_refused() {
    // An extra node on a beam record is its orientation node in Abaqus (ccx would drop it),
    // and a shell has no such field: both keep the exact count.
    let deck = "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n5, 0, 0, 1\n\
                *ELEMENT, TYPE=S4, ELSET=P\n1, 1, 2, 3, 4, 5\n";
    let e = parse_inp_str(deck, "p.inp").expect_err("refused").to_string();
    assert_eq!(e, "p.inp:8:1: element 1: type S4 takes 4 node(s), got 5");
    let deck = "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n*ELEMENT, TYPE=B31, ELSET=B\n1, 1, 2, 3\n";
    let e = parse_inp_str(deck, "b.inp").expect_err("refused").to_string();
    assert_eq!(e, "b.inp:6:1: element 1: type B31 takes 2 node(s), got 3");
}
