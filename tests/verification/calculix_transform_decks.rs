//! CalculiX's test decks with a `*TRANSFORM` (`../shared/reference-decks/calculix/`,
//! verbatim from github.com/Dhondtguido/CalculiX at the commit in its MANIFEST): multistage,
//! multistage_radial, ringfcontact1–5 and segmentbeam2. Now that `*TRANSFORM` is read
//! (issue #17 item 3) each reads past it and is refused for its cyclic symmetry (a `*TIE,
//! CYCLIC SYMMETRY`, not implemented), so none is compared to its `.dat.ref`. segmentbeam2
//! with its cyclic symmetry taken out (in memory) reads whole, its cylindrical support of
//! the beam node's radial rotation turned into a global constraint.

use deckspec::input::{parse_inp_str, read_inp};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference-decks/calculix");

fn deck(name: &str) -> String {
    std::fs::read_to_string(format!("{DIR}/{name}.inp"))
        .unwrap_or_else(|e| panic!("{DIR}/{name}.inp: {e} (the reference decks must be beside the project)"))
}

#[test]
fn the_calculix_transform_decks_read_past_the_transform_and_are_refused_for_cyclic_symmetry() {
    let names = [
        "multistage",
        "multistage_radial",
        "ringfcontact1",
        "ringfcontact2",
        "ringfcontact3",
        "ringfcontact4",
        "ringfcontact5",
        "segmentbeam2",
    ];
    for name in names {
        assert!(deck(name).to_uppercase().contains("*TRANSFORM"), "{name} has a *TRANSFORM");
        let path = format!("{DIR}/{name}.inp");
        let e =
            read_inp(std::path::Path::new(&path)).err().unwrap_or_else(|| panic!("{name} must be refused"));
        let e = e.to_string();
        assert!(e.contains("*TIE: CYCLIC SYMMETRY is not supported yet"), "{name}: {e}");
        assert!(!e.contains("TRANSFORM"), "{name}: {e}");
    }
}

#[test]
fn segmentbeam2_without_its_cyclic_symmetry_reads_its_cylindrical_support() {
    // segmentbeam2 holds beam node 366 against rotation about its radial direction
    // (`*TRANSFORM,TYPE=C,NSET=N1` about the x axis, `*BOUNDARY` 366, 4, 4). Taken out: the
    // cyclic *TIE, *CYCLIC SYMMETRY MODEL and *SELECT CYCLIC SYMMETRY MODES lines.
    let mut text = String::new();
    let mut skip_data = false;
    for l in deck("segmentbeam2").lines() {
        let u = l.to_uppercase();
        if skip_data && !u.starts_with('*') {
            continue;
        }
        skip_data = u.starts_with("*TIE") || u.starts_with("*CYCLIC SYMMETRY MODEL");
        if skip_data || u.starts_with("*SELECT CYCLIC SYMMETRY MODES") {
            continue;
        }
        text.push_str(l);
        text.push('\n');
    }
    let m = parse_inp_str(&text, "segmentbeam2-edited.inp").unwrap_or_else(|e| panic!("{e}"));
    let n = m.node_index(366).expect("node 366");
    let p = m.nodes[n].xyz;
    // Radial direction about the x axis: (0, y, z)/r; a rotation about it is held.
    let r = (p[1] * p[1] + p[2] * p[2]).sqrt();
    let radial = [0.0, p[1] / r, p[2] / r];
    let held: Vec<_> = m.supports.iter().filter(|s| s.node == n).flat_map(|s| s.dofs.clone()).collect();
    let eqs: Vec<_> = m.equations.iter().filter(|q| q.terms.iter().any(|t| t.0 == n)).collect();
    match (held.as_slice(), eqs.as_slice()) {
        // The radial direction along a global axis: a plain support of that rotation.
        ([d], []) => assert!((radial[d.index() - 3].abs() - 1.0).abs() < 1e-12, "{d:?} vs {radial:?}"),
        // Else one equation Σ radial_j θ_j = 0 (scaled by its pivot).
        ([], [q]) => {
            let c0 = q.terms[0].2 / radial[q.terms[0].1.index() - 3];
            for t in &q.terms {
                assert!((t.2 - c0 * radial[t.1.index() - 3]).abs() < 1e-12, "{:?}", q.terms);
            }
        }
        other => panic!("unexpected constraint of node 366: {other:?}"),
    }
}
