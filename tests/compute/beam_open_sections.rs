//! The warning for open thin-walled beam sections (issue #18): deckspec's beams carry torsion
//! by Saint-Venant's GJ alone, so an open section whose warping is held is too soft in
//! torsion (CalculiX's `uprofile`: 39.0 Hz against Vlasov's 37–46 Hz,
//! tests/verification/calculix_solid_decks.rs). The numbers are what the input says, so it is
//! a warning, once per `*BEAM SECTION` line that assigns an open section to beams: an
//! I-section, or a BOX whose closed cell carries less torsion than its walls (a channel
//! written as a box). Closed and solid sections, GENERAL sections and empty sets get none.

use deckspec::element::section::open_thin_walled;
use deckspec::input::parse_inp_str;
use deckspec::model::SectionShape;

/// A 2 m beam of two B31 along z in set A and one in set B, with the sections `sections`.
fn deck(sections: &str) -> String {
    format!(
        "*NODE\n1, 0, 0, 0\n2, 0, 0, 1\n3, 0, 0, 2\n4, 0, 0, 3\n\
         *ELEMENT, TYPE=B31, ELSET=A\n1, 1, 2\n2, 2, 3\n*ELEMENT, TYPE=B31, ELSET=B\n3, 3, 4\n*ELSET, ELSET=EMPTY\n\
         *MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n{sections}*BOUNDARY\n1, 1, 6\n"
    )
}

fn warnings(sections: &str) -> Vec<String> {
    let model = parse_inp_str(&deck(sections), "open.inp").expect("deck");
    model.warnings.iter().map(ToString::to_string).collect()
}

const TAIL: &str = " is an open thin-walled section: the beams carry torsion by Saint-Venant's GJ alone, \
    without warping (Vlasov) or the shear centre's offset, which underestimates the torsional stiffness of an \
    open section where its warping is held (CalculiX's U-profile cantilever: torsion mode 39.0 Hz \
    Saint-Venant, 37–46 Hz by Vlasov's theory); where these members' torsion matters, model them with \
    shells (S4, S8R)";

#[test]
fn an_i_section_and_a_channel_written_as_a_box_are_warned_once_per_section_line() {
    let i =
        "*BEAM SECTION, ELSET=A, MATERIAL=STEEL, SECTION=I\n0.1, 0.2, 0.1, 0.1, 0.01, 0.01, 0.006\n1, 0, 0\n";
    // uprofile's U (25 × 50 mm, 3 mm walls) in metres, the wall t1 nearly absent
    let u = "*BEAM SECTION, ELSET=B, MATERIAL=STEEL, SECTION=BOX\n0.025, 0.05, 1e-7, 0.003, 0.003, 0.003\n1, 0, 0\n";
    assert_eq!(
        warnings(&format!("{i}{u}")),
        [
            format!("open.inp:17:1: warning: *BEAM SECTION ELSET=A: SECTION=I{TAIL}"),
            format!(
                "open.inp:20:1: warning: *BEAM SECTION ELSET=B: SECTION=BOX with wall t1 = 0.0000001 (its closed \
                 cell carries less torsion than its walls' open Σ s t³/3: a channel written as a box){TAIL}"
            ),
        ]
    );
}

#[test]
fn closed_solid_general_sections_and_empty_sets_are_not_warned() {
    for s in [
        "*BEAM SECTION, ELSET=A, MATERIAL=STEEL, SECTION=RECT\n0.15, 0.015\n1, 0, 0\n",
        "*BEAM SECTION, ELSET=A, MATERIAL=STEEL, SECTION=CIRC\n0.05\n1, 0, 0\n",
        "*BEAM SECTION, ELSET=A, MATERIAL=STEEL, SECTION=PIPE\n0.2, 0.01\n1, 0, 0\n",
        "*BEAM SECTION, ELSET=A, MATERIAL=STEEL, SECTION=BOX\n0.07, 0.05, 0.003, 0.003, 0.003, 0.003\n1, 0, 0\n",
        "*BEAM GENERAL SECTION, ELSET=A, MATERIAL=STEEL\n0.01, 1e-4, 0, 4e-5, 1e-6\n1, 0, 0\n",
    ] {
        let w = warnings(&format!("{s}{}", s.replace("ELSET=A", "ELSET=B")));
        assert!(w.is_empty(), "{s}: {w:?}");
    }
    let i = "*BEAM SECTION, ELSET=EMPTY, MATERIAL=STEEL, SECTION=I\n0.1, 0.2, 0.1, 0.1, 0.01, 0.01, 0.006\n1, 0, 0\n";
    let rect = "*BEAM SECTION, ELSET=A, MATERIAL=STEEL, SECTION=RECT\n0.1, 0.1\n1, 0, 0\n\
                *BEAM SECTION, ELSET=B, MATERIAL=STEEL, SECTION=RECT\n0.1, 0.1\n1, 0, 0\n";
    // the empty set has its own warning, not this one
    assert_eq!(
        warnings(&format!("{rect}{i}")),
        ["open.inp:23:1: warning: *BEAM SECTION ELSET=EMPTY: element set EMPTY is empty"]
    );
}

#[test]
fn a_box_is_open_when_its_bredt_term_is_below_its_walls_open_sum() {
    // 25 × 50 mm, walls 3 mm but t1: the Bredt term 4A²/Σs/t against Σ s t³/3 (mid-lines
    // 23.5 − t1/2 … and 47 mm). At t1 = 1e-4 mm (uprofile) the cell gives 10.4 mm⁴, the walls
    // 846 mm⁴: open. Crossover where 4 A_m² t1/b_m ≈ Σ s t³/3, t1 ≈ 846/(4·1104²/47) ≈ 8e-3 mm;
    // from t1 = 0.1 mm on the cell dominates (Bredt 103,000 mm⁴): closed.
    let shape = |t1: f64| SectionShape::Box { a: 25.0, b: 50.0, t: [t1, 3.0, 3.0, 3.0] };
    assert!(open_thin_walled(&shape(1e-4)).is_some());
    assert!(open_thin_walled(&shape(1e-3)).is_some());
    assert!(open_thin_walled(&shape(0.1)).is_none());
    assert!(open_thin_walled(&shape(3.0)).is_none());
}
