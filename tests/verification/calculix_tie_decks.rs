//! CalculiX's test decks with a `*TIE` (`../shared/reference-decks/calculix/`, verbatim from
//! github.com/Dhondtguido/CalculiX at the commit in its MANIFEST): what deckspec makes of
//! each, now that `*TIE` is read (issue #17).
//!
//! Of the 23 decks with a `*TIE`, 22 tie with `CYCLIC SYMMETRY` (and `MULTISTAGE`): cyclic
//! symmetric models, not implemented, refused with that said (the 8 with a `*TRANSFORM` read it now: see
//! `calculix_transform_decks.rs`); beamptied7 — the one plain tie — ties two C3D20R beam segments
//! face to face (S3 faces of one, S5 of the other: 8-node quadratic faces) but reaches its
//! frequency step through an NLGEOM static step (prestress of solids, not implemented:
//! refused). So no deck is compared to its own `.dat.ref`; beamptied7 is compared with its
//! NLGEOM step taken out (in memory, the file untouched) against CalculiX 2.20 run on the
//! very same edited text (the commands are in the test).

use deckspec::eigen::EigenOptions;
use deckspec::input::{parse_inp_str, read_inp};
use deckspec::modes::{ModalOptions, analyse};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference-decks/calculix");

fn deck(name: &str) -> String {
    std::fs::read_to_string(format!("{DIR}/{name}.inp"))
        .unwrap_or_else(|e| panic!("{DIR}/{name}.inp: {e} (the reference decks must be beside the project)"))
}

/// beamptied7 without its NLGEOM static step (`*STEP,NLGEOM` … the first `*END STEP`
/// removed, `*STEP,PERTURBATION` made `*STEP`), against `ccx -i bp7` (CalculiX 2.20) on the
/// same edited deck, written by
/// `python3 -c "s=open('beamptied7.inp').read(); i=s.index('*STEP,NLGEOM');
/// j=s.index('*END STEP',i)+10; open('bp7.inp','w').write((s[:i]+s[j:]).replace('*STEP,PERTURBATION','*STEP'))"`:
/// the CYCLES/TIME column of bp7.dat. ccx reports no tie warning: every slave node lies on
/// the master faces. Measured: 3.4e-7 at most over the ten modes (the reference's 7 digits).
/// Tolerance 2e-6, as the solid decks (`calculix_solid_decks.rs`): C3D20R is CalculiX's
/// element, so what is left is the 7-digit rounding and the solvers' residuals; the tie of
/// the quadratic faces (each slave node on a Quad8 master face, its eight shape functions)
/// is exact in both, so a difference there would show at the size of the interface's
/// flexibility (a missing tie leaves the free segment a rigid body).
#[test]
fn beamptied7_without_its_nlgeom_step_gives_calculix_frequencies() {
    let text = deck("beamptied7");
    let i = text.find("*STEP,NLGEOM").expect("NLGEOM step");
    let j = i + text[i..].find("*END STEP").expect("end of step") + "*END STEP\n".len();
    let edited = format!("{}{}", &text[..i], &text[j..]).replace("*STEP,PERTURBATION", "*STEP");
    let model = parse_inp_str(&edited, "bp7.inp").unwrap_or_else(|e| panic!("{e}"));
    let ties = model.equations.iter().filter(|e| e.keyword == "*TIE T1").count();
    assert!(ties > 0, "the tie made equations");
    assert!(
        model.warnings.iter().all(|w| !w.entity.as_deref().is_some_and(|e| e.starts_with("*TIE"))),
        "{:?}",
        model.warnings
    );
    let ccx =
        [77521.76, 105174.2, 176350.0, 193395.9, 244739.4, 327459.7, 342813.5, 353730.9, 413257.8, 515599.8];
    let opts = ModalOptions { eigen: EigenOptions { modes: 10, ..EigenOptions::default() }, reference: None };
    let a = analyse(&model, &opts).expect("modes");
    for (k, want) in ccx.iter().enumerate() {
        let got = a.frequency_hz(k);
        assert!((got / want - 1.0).abs() < 2e-6, "mode {}: {got} Hz vs ccx {want} Hz", k + 1);
    }
}

/// Every CalculiX deck with a `*TIE`, unedited, is refused for what it needs beyond the tie
/// (cyclic symmetry, an NLGEOM prestress step), each with its reason.
#[test]
fn the_other_calculix_tie_decks_are_refused_for_what_they_need_beyond_the_tie() {
    let cyclic = "CYCLIC SYMMETRY is not supported yet";
    let cases: [(&str, &str); 23] = [
        ("beamptied7", "a geometrically nonlinear (NLGEOM) static step before the frequency step"),
        ("fullseg", cyclic),
        ("segdyn", cyclic),
        ("segment", cyclic),
        ("segmentbeam", cyclic),
        ("segmentface", cyclic),
        ("segmentmass", cyclic),
        ("segmentnum", cyclic),
        ("segmentsuper", cyclic),
        ("segmenttemp", cyclic),
        ("segmenttet", cyclic),
        ("segmenttetsms", cyclic),
        ("segststate", cyclic),
        ("sens_freq_disp_cyc_explicit", cyclic),
        ("sens_freq_disp_cyc_implicit", cyclic),
        ("multistage", cyclic),
        ("multistage_radial", cyclic),
        ("ringfcontact1", cyclic),
        ("ringfcontact2", cyclic),
        ("ringfcontact3", cyclic),
        ("ringfcontact4", cyclic),
        ("ringfcontact5", cyclic),
        ("segmentbeam2", cyclic),
    ];
    for (name, why) in cases {
        assert!(deck(name).to_uppercase().contains("*TIE"), "{name} has a *TIE");
        let path = format!("{DIR}/{name}.inp");
        let e =
            read_inp(std::path::Path::new(&path)).err().unwrap_or_else(|| panic!("{name} must be refused"));
        assert!(e.to_string().contains(why), "{name}: {e}");
    }
}
