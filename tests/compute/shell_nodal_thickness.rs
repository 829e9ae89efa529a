//! `*SHELL SECTION, NODAL THICKNESS` with `*NODAL THICKNESS` on S8, S8R and S6 (issue #18):
//! the thickness hᵢ at each node interpolated over the element, h(ξ, η) = Σ Nᵢ hᵢ, in the
//! degenerated-shell kernel (CalculiX's expansion of such a shell into bricks has the same
//! geometry, nodes at xᵢ ± hᵢ/2 nᵢ). Checked: equal nodal thicknesses are the section's
//! thickness exactly; the mass of a tapered element is ρ∫h dA; the reader's and the
//! elements' refusals, each with its exact message. CalculiX's decks shellf and shellf2 and a
//! mesh-convergence study against ccx are in `tests/verification/calculix_solid_decks.rs`.

use deckspec::element::element_matrices;
use deckspec::element::shell::ShellMaterial;
use deckspec::element::shell::quad8::{quad8_nodal, quad8_offset};
use deckspec::element::shell::tri6::{tri6_nodal, tri6_offset};
use deckspec::input::parse_inp_str;

const STEEL: ShellMaterial = ShellMaterial { young: 2.1e11, poisson: 0.3, density: 7850.0 };

/// A 2 × 1 m S8 element, slightly curved (midside node 6 lifted) so that every term counts.
const QUAD: [[f64; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [2.0, 0.0, 0.0],
    [2.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 0.0, 0.0],
    [2.0, 0.5, 0.05],
    [1.0, 1.0, 0.0],
    [0.0, 0.5, 0.0],
];

const TRI: [[f64; 3]; 6] =
    [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.5, 0.04], [0.0, 0.5, 0.0]];

#[test]
fn equal_nodal_thicknesses_are_the_sections_thickness_exactly() {
    for reduced in [false, true] {
        for offset in [0.0, 0.5] {
            let a = quad8_offset(&QUAD, 0.02, offset, &STEEL, reduced).expect("section");
            let b = quad8_nodal(&QUAD, &[0.02; 8], offset, &STEEL, reduced, false).expect("nodal");
            // the same arithmetic: bit for bit
            assert_eq!(a.k, b.k, "S8 reduced {reduced} offset {offset}");
            assert_eq!(a.m, b.m, "S8 reduced {reduced} offset {offset}");
        }
    }
    let a = tri6_offset(&TRI, 0.02, 0.0, &STEEL).expect("section");
    let b = tri6_nodal(&TRI, &[0.02; 6], 0.0, &STEEL, false).expect("nodal");
    assert_eq!((a.k, a.m), (b.k, b.m));
}

/// Σ_ab M[6a + d, 6b + d]: the mass a rigid translation along d carries.
fn translational_mass(m: &nalgebra::DMatrix<f64>, d: usize) -> f64 {
    let n = m.nrows() / 6;
    (0..n).flat_map(|a| (0..n).map(move |b| m[(6 * a + d, 6 * b + d)])).sum()
}

#[test]
fn a_tapered_element_carries_rho_times_its_volume() {
    // Flat 2 × 1 m quad, h = 0.01 + 0.01·x (0.01 m at x = 0, 0.03 m at x = 2): a linear field,
    // which the serendipity functions reproduce, so ∫h dA = 1 m · ∫₀² (0.01 + 0.01 x) dx =
    // 0.04 m³ exactly, and the 3 × 3 rule integrates ρ h det X exactly (det X constant):
    // mass 7850 × 0.04 = 314 kg; to rounding (1e-12 relative).
    let mut flat = QUAD;
    flat[5][2] = 0.0;
    let h: [f64; 8] = std::array::from_fn(|i| 0.01 + 0.01 * flat[i][0]);
    for reduced in [false, true] {
        let em = quad8_nodal(&flat, &h, 0.0, &STEEL, reduced, false).expect("nodal");
        for d in 0..3 {
            let m = translational_mass(&em.m, d);
            assert!((m - 314.0).abs() <= 1e-12 * 314.0, "S8 reduced {reduced}, direction {d}: {m} kg");
        }
        // HRZ lumping keeps each direction's total
        let lumped = quad8_nodal(&flat, &h, 0.0, &STEEL, reduced, true).expect("lumped");
        assert!((translational_mass(&lumped.m, 2) - 314.0).abs() <= 1e-12 * 314.0);
    }
    // S6 on the triangle (0,0)-(2,0)-(0,1), h = 0.01 + 0.01 x: ∫h dA = 0.01 × 1 + 0.01 × ∫x dA
    // = 0.01 + 0.01 × (1 × 2/3) = 0.0166… m³; the 6-point rule is exact for this quadratic.
    let mut flat = TRI;
    flat[4][2] = 0.0;
    let h: [f64; 6] = std::array::from_fn(|i| 0.01 + 0.01 * flat[i][0]);
    let em = tri6_nodal(&flat, &h, 0.0, &STEEL, false).expect("nodal");
    let want = 7850.0 * (0.01 + 0.01 * 2.0 / 3.0);
    let m = translational_mass(&em.m, 0);
    assert!((m - want).abs() <= 1e-12 * want, "S6: {m} kg, want {want}");
}

#[test]
fn a_thicker_element_is_stiffer_in_bending_and_not_a_uniform_one() {
    // Nodal thicknesses 0.01 … 0.03 give neither the stiffness of 0.01 nor that of 0.03:
    // the bending block (rotations) lies strictly between (trace as a measure).
    let rot_trace = |k: &nalgebra::DMatrix<f64>| (0..8).map(|a| k[(6 * a + 3, 6 * a + 3)]).sum::<f64>();
    let h: [f64; 8] = std::array::from_fn(|i| 0.01 + 0.01 * QUAD[i][0]);
    let mid = rot_trace(&quad8_nodal(&QUAD, &h, 0.0, &STEEL, false, false).expect("nodal").k);
    let thin = rot_trace(&quad8_offset(&QUAD, 0.01, 0.0, &STEEL, false).expect("thin").k);
    let thick = rot_trace(&quad8_offset(&QUAD, 0.03, 0.0, &STEEL, false).expect("thick").k);
    assert!(thin < mid && mid < thick, "{thin} {mid} {thick}");
}

/// One S8 element (nodes 1 … 8 of a 2 × 1 m plate) with `section` and `extra` lines.
fn deck(kind: &str, section: &str, extra: &str) -> String {
    let nodes = match kind {
        "S4" => "1, 0, 0, 0\n2, 2, 0, 0\n3, 2, 1, 0\n4, 0, 1, 0\n",
        _ => {
            "1, 0, 0, 0\n2, 2, 0, 0\n3, 2, 1, 0\n4, 0, 1, 0\n5, 1, 0, 0\n6, 2, 0.5, 0\n7, 1, 1, 0\n8, 0, 0.5, 0\n"
        }
    };
    let record = if kind == "S4" { "1, 1, 2, 3, 4" } else { "1, 1, 2, 3, 4, 5, 6, 7, 8" };
    format!(
        "*NODE, NSET=ALL\n{nodes}*ELEMENT, TYPE={kind}, ELSET=P\n{record}\n*MATERIAL, NAME=STEEL\n*ELASTIC\n\
         2.1e11, 0.3\n*DENSITY\n7850\n{section}\n0.02\n{extra}*BOUNDARY\n1, 1, 6\n4, 1, 6\n"
    )
}

const NODAL: &str = "*SHELL SECTION, ELSET=P, MATERIAL=STEEL, NODAL THICKNESS";

#[test]
fn nodal_thickness_reads_nodes_and_sets_and_the_element_uses_it() {
    let text =
        deck("S8", NODAL, "*NODAL THICKNESS\nALL, 0.01\n2, 0.03\n3, 0.03\n6, 0.03\n5, 0.02\n7, 0.02\n");
    let m = parse_inp_str(&text, "t.inp").expect("reads");
    let h: Vec<f64> = (0..8).map(|n| m.nodal_thickness[&n]).collect();
    // a later line replaces an earlier one, as CalculiX (nodes 2, 3, 5, 6, 7 after the set)
    assert_eq!(h, [0.01, 0.03, 0.03, 0.01, 0.02, 0.03, 0.02, 0.01]);
    let em = element_matrices(&m, 0).expect("element");
    let xyz: [[f64; 3]; 8] = std::array::from_fn(|i| m.nodes[i].xyz);
    let want = quad8_nodal(&xyz, &std::array::from_fn(|i| h[i]), 0.0, &STEEL, false, false).expect("kernel");
    assert_eq!((em.k, em.m), (want.k, want.m));
}

fn element_error(text: &str) -> String {
    let m = parse_inp_str(text, "t.inp").expect("reads");
    element_matrices(&m, 0).expect_err("refused").to_string()
}

fn read_error(text: &str) -> String {
    parse_inp_str(text, "t.inp").expect_err("refused").to_string()
}

#[test]
fn a_node_without_a_thickness_is_an_error_naming_it() {
    let text = deck(
        "S8",
        NODAL,
        "*NODAL THICKNESS\n1, 0.01\n2, 0.01\n3, 0.01\n4, 0.01\n5, 0.01\n6, 0.01\n8, 0.01\n",
    );
    assert_eq!(
        element_error(&text),
        "t.inp:11:1: element 1: node 7 has no *NODAL THICKNESS, which the *SHELL SECTION, NODAL THICKNESS at \
         t.inp:17:1 needs at every node of its elements"
    );
}

#[test]
fn bad_nodal_thickness_lines_are_errors_at_the_field() {
    assert_eq!(
        read_error(&deck("S8", NODAL, "*NODAL THICKNESS\nALL, 0\n")),
        "t.inp:20:6: *NODAL THICKNESS: thickness = 0 must be > 0"
    );
    assert_eq!(
        read_error(&deck("S8", NODAL, "*NODAL THICKNESS\nALL, -0.01\n")),
        "t.inp:20:6: *NODAL THICKNESS: thickness = -0.01 must be > 0"
    );
    assert_eq!(
        read_error(&deck("S8", NODAL, "*NODAL THICKNESS\nALL\n")),
        "t.inp:20:1: *NODAL THICKNESS: missing thickness"
    );
    assert_eq!(
        read_error(&deck("S8", NODAL, "*NODAL THICKNESS\nALL, 0.01, 0.02\n")),
        "t.inp:20:12: *NODAL THICKNESS: unexpected field '0.02': the line takes the node or node set and the \
         shell's thickness (CalculiX's second thickness is for plane elements and beams, which deckspec does not \
         give a nodal thickness) only"
    );
    assert_eq!(
        read_error(&deck("S8", NODAL, "*NODAL THICKNESS\n99, 0.01\n")),
        "t.inp:20:1: *NODAL THICKNESS: node 99 is not defined"
    );
    assert_eq!(
        read_error(&deck("S8", NODAL, "*NODAL THICKNESS\nNONE, 0.01\n")),
        "t.inp:20:1: *NODAL THICKNESS: node set NONE is not defined"
    );
}

#[test]
fn nodal_thickness_on_s4_is_refused() {
    let text = deck("S4", NODAL, "*NODAL THICKNESS\nALL, 0.01\n");
    assert_eq!(
        element_error(&text),
        "t.inp:7:1: element 1: the thickness per node of *SHELL SECTION, NODAL THICKNESS (t.inp:13:1) is read \
         only for the stiffness and mass of S8, S8R and S6 elements, not on S4 elements"
    );
}
