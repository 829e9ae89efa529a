//! Beam stresses (`crate::outputs::beam_stresses`): the nominal axial stress at a section
//! point from an element end's section forces and the section's A, I.
//!
//! - a two-element B33 cantilever (RECT 0.1 × 0.2 m) loaded at its tip, the static response
//!   by modal superposition over all its modes, against σ = N/A and σ = M c / I;
//! - per mode, the output equals the hand combination N/A + M_y z/I_yy − M_z y/I_zz of the
//!   section-force outputs;
//! - for an I-section with unequal flanges (centroid off the node line) and a general section
//!   with I12 ≠ 0, the linear stress field the output describes has, over the section, the
//!   resultants N, M_y, M_z of the section forces (what the stress must satisfy);
//! - the refusals, with their exact messages.

use deckspec::eigen::EigenOptions;
use deckspec::input::inp::parse_inp_str;
use deckspec::model::{Dof, Model};
use deckspec::modes::{ModalAnalysis, ModalOptions, analyse};
use deckspec::outputs::{beam_stress_section, beam_stresses, element_forces, nodal};

/// A cantilever along x from node 1 (clamped) to node 3, L = 2 m, two B33 elements; n1 = y,
/// so t = x, n1 = y, n2 = t × n1 = z. RECT a = 0.1 m along n1, b = 0.2 m along n2.
const CANTILEVER: &str = "\
*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 2, 0, 0
*ELEMENT, TYPE=B33, ELSET=BEAM
1, 1, 2
2, 2, 3
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850.
*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT
0.1, 0.2
0., 1., 0.
*BOUNDARY
1, 1, 6
";

const A: f64 = 0.1 * 0.2;
const I11: f64 = 0.1 * 0.2 * 0.2 * 0.2 / 12.0; // ∫z² dA, bending about n1
const I22: f64 = 0.2 * 0.1 * 0.1 * 0.1 / 12.0; // ∫y² dA, bending about n2

fn solve(text: &str, modes: usize) -> (Model, ModalAnalysis) {
    let model = parse_inp_str(text, "test.inp").expect("model");
    let a = analyse(
        &model,
        &ModalOptions { eigen: EigenOptions { modes, ..Default::default() }, reference: None },
    )
    .expect("modes");
    (model, a)
}

/// The static value of an output with modal coefficients `c` under the force `p` on DOF
/// `dof` of node `node`: y = Σ_ρ c_ρ φ_ρ,dof p / ω_ρ² over all modes (K⁻¹ = Σ φφᵀ/λ).
fn static_value(model: &Model, a: &ModalAnalysis, c: &[f64], node: u64, dof: Dof, p: f64) -> f64 {
    let n = model.node_index(node).expect("node");
    let phi = nodal(model, a, n, dof, false).expect("nodal").modal;
    (0..a.modes.len()).map(|r| c[r] * phi[r] * p / a.modes.lambda[r]).sum()
}

#[test]
fn cantilever_tip_loads_give_the_closed_form_stresses() {
    // 12 free DOFs, all 12 modes (dense solve): the modal sum is the static solution.
    let (model, a) = solve(CANTILEVER, 12);
    assert_eq!(a.modes.len(), 12);
    let p = 1.0e4;
    let at = |e: usize, point: [f64; 2]| beam_stresses(&model, &a, e, point).expect("beam stress");
    // Tip force +P z: the beam bends up, its top fibre (z = +b/2) is compressed, M = P (L − x):
    // σ = −P (L − x) c / I11 at x = 0 (element 1 end 1), 1 (end 2 of element 1, end 1 of
    // element 2) and at the tip (0).
    let top = [at(0, [0.0, 0.1]), at(1, [0.0, 0.1])];
    assert_eq!(top[0][0].name, "element 1 end1 sxx");
    assert_eq!(top[1][1].name, "element 2 end2 sxx");
    let scale = p * 2.0 * 0.1 / I11; // the root stress, 1.5e7 Pa
    let cases = [
        (&top[0][0], -p * 2.0 * 0.1 / I11),
        (&top[0][1], -p * 0.1 / I11),
        (&top[1][0], -p * 0.1 / I11),
        (&top[1][1], 0.0),
    ];
    for (c, want) in cases {
        let got = static_value(&model, &a, &c.modal, 3, Dof::Uz, p);
        // A modal sum over 12 dense eigenpairs: measured within 3e-15 of the root stress;
        // 1e-12 leaves room for another eigen path (the λ span several decades).
        assert!((got - want).abs() <= 1e-12 * scale, "{}: {got} vs {want}", c.name);
    }
    // The same force seen at the neutral axis in y (z = 0): no bending stress.
    let side = at(0, [0.05, 0.0]);
    let got = static_value(&model, &a, &side[0].modal, 3, Dof::Uz, p);
    assert!(got.abs() <= 1e-12 * scale, "{got}");
    // Tip force +P y: the beam bends towards +y, the fibre at y = +a/2 is compressed:
    // σ = −P L (a/2)/I22 at the root; M_z enters with its minus sign.
    let got = static_value(&model, &a, &side[0].modal, 3, Dof::Uy, p);
    let want = -p * 2.0 * 0.05 / I22;
    assert!((got - want).abs() <= 1e-12 * want.abs(), "{got} vs {want}");
    // Tip force +P x: σ = P/A at every point of every section.
    for (e, point) in [(0, [0.05, 0.1]), (1, [-0.05, -0.1]), (0, [0.0, 0.0])] {
        for c in at(e, point) {
            let got = static_value(&model, &a, &c.modal, 3, Dof::Ux, p);
            assert!((got - p / A).abs() <= 1e-12 * (p / A), "{} at {point:?}: {got} vs {}", c.name, p / A);
        }
    }
}

#[test]
fn beam_stress_is_the_combination_of_the_section_forces() {
    let (model, a) = solve(CANTILEVER, 12);
    for e in 0..2 {
        let f = element_forces(&model, &a, e).expect("forces");
        for point in [[0.05, 0.1], [-0.03, 0.02], [0.0, -0.1]] {
            let s = beam_stresses(&model, &a, e, point).expect("beam stress");
            let [y, z] = point;
            for end in 0..2 {
                let (n, my, mz) = (&f[6 * end].modal, &f[6 * end + 4].modal, &f[6 * end + 5].modal);
                for r in 0..a.modes.len() {
                    let terms = [n[r] / A, my[r] * z / I11, -mz[r] * y / I22];
                    let want: f64 = terms.iter().sum();
                    let scale = terms.iter().fold(0.0f64, |m, t| m.max(t.abs()));
                    // the same three products summed: 1e-12 of the largest term
                    assert!(
                        (s[end].modal[r] - want).abs() <= 1e-12 * scale,
                        "element {} end {} mode {}: {} vs {want}",
                        e + 1,
                        end + 1,
                        r + 1,
                        s[end].modal[r]
                    );
                }
            }
        }
    }
}

/// Two cantilevers along x: elements 1–2 an I-section with unequal flanges whose node line
/// is l = 0.1 m above the bottom face (centroid off it), elements 3–4 a general section with
/// I12 ≠ 0 (principal axes turned from n1, n2). n1 = y for both.
const UNSYMMETRIC: &str = "\
*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 2, 0, 0
4, 0, 5, 0
5, 1, 5, 0
6, 2, 5, 0
*ELEMENT, TYPE=B33, ELSET=IBEAM
1, 1, 2
2, 2, 3
*ELEMENT, TYPE=B31, ELSET=GBEAM
3, 4, 5
4, 5, 6
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850.
*BEAM SECTION, ELSET=IBEAM, MATERIAL=STEEL, SECTION=I
0.1, 0.3, 0.2, 0.1, 0.02, 0.015, 0.01
0., 1., 0.
*BEAM GENERAL SECTION, ELSET=GBEAM, MATERIAL=STEEL
0.01, 1.0e-4, 3.0e-5, 4.0e-5, 1.0e-4
0., 1., 0.
*BOUNDARY
1, 1, 6
4, 1, 6
";

#[test]
fn the_stress_field_has_the_section_forces_as_resultants() {
    use deckspec::element::section::section_props;
    use deckspec::model::Property;
    let (model, a) = solve(UNSYMMETRIC, 24);
    let mut centroid_off = false;
    let mut product = false;
    for e in 0..4 {
        let el = &model.elements[e];
        let Some(Property::Beam { shape, .. }) = el.property.and_then(|p| model.properties.get(p)) else {
            panic!("a beam section")
        };
        let sec = section_props(shape, 0.3).expect("section");
        centroid_off |= sec.centroid[1].abs() > 1e-3;
        product |= sec.i12 != 0.0;
        // σ = α + β y + γ z from three points (exact: the output is linear in the point)
        let (h, p0, p1, p2) = (0.05, [0.0, 0.0], [0.05, 0.0], [0.0, 0.05]);
        let s: Vec<_> =
            [p0, p1, p2].iter().map(|&p| beam_stresses(&model, &a, e, p).expect("stress")).collect();
        let f = element_forces(&model, &a, e).expect("forces");
        let [c1, c2] = sec.centroid;
        // moments of area about the node line
        let (sy, sz) = (sec.area * c1, sec.area * c2);
        let iyy = sec.i22 + sec.area * c1 * c1; // ∫y²
        let izz = sec.i11 + sec.area * c2 * c2; // ∫z²
        let iyz = sec.i12 + sec.area * c1 * c2; // ∫yz
        for end in 0..2 {
            for r in 0..a.modes.len() {
                let alpha = s[0][end].modal[r];
                let beta = (s[1][end].modal[r] - alpha) / h;
                let gamma = (s[2][end].modal[r] - alpha) / h;
                let n = alpha * sec.area + beta * sy + gamma * sz;
                let m1 = alpha * sz + beta * iyz + gamma * izz; // ∫σ z dA
                let m2 = -(alpha * sy + beta * iyy + gamma * iyz); // −∫σ y dA
                let (fn_, fm1, fm2) = (f[6 * end].modal[r], f[6 * end + 4].modal[r], f[6 * end + 5].modal[r]);
                // Scale: the force and moments of the mode at this end (moments over 0.1 m).
                // Measured within 5e-16; the differences over h = 0.05 m may cost a digit or
                // two elsewhere: 1e-12.
                let scale = fn_.abs().max(fm1.abs() / 0.1).max(fm2.abs() / 0.1);
                for (what, got, want) in
                    [("N", n, fn_), ("My", m1 / 0.1, fm1 / 0.1), ("Mz", m2 / 0.1, fm2 / 0.1)]
                {
                    assert!(
                        (got - want).abs() <= 1e-12 * scale,
                        "element {} end {} mode {} {what}: {got} vs {want}",
                        e + 1,
                        end + 1,
                        r + 1
                    );
                }
            }
        }
    }
    assert!(centroid_off && product, "both special cases are exercised");
}

#[test]
fn beam_stress_refusals() {
    let text = "\
*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 1, 1, 0
4, 0, 1, 0
5, 2, 0, 0
*ELEMENT, TYPE=B33, ELSET=PIPE
1, 1, 2
*ELEMENT, TYPE=T3D2, ELSET=ROD
2, 2, 3
*ELEMENT, TYPE=S4, ELSET=PLATE
3, 1, 2, 3, 4
*ELEMENT, TYPE=B33, ELSET=IBEAM
4, 2, 5
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850.
*BEAM SECTION, ELSET=PIPE, MATERIAL=STEEL, SECTION=PIPE
0.05, 0.005
0., 1., 0.
*BEAM SECTION, ELSET=IBEAM, MATERIAL=STEEL, SECTION=I
0.1, 0.3, 0.2, 0.1, 0.02, 0.015, 0.01
0., 1., 0.
*SOLID SECTION, ELSET=ROD, MATERIAL=STEEL
1e-4
*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL
0.01
*BOUNDARY
1, 1, 6
";
    let model = parse_inp_str(text, "test.inp").expect("model");
    assert!(beam_stress_section(&model, 0, [0.03, -0.04]).is_ok(), "on the pipe's outer surface");
    assert_eq!(
        beam_stress_section(&model, 0, [0.04, 0.04]).unwrap_err(),
        "point [y, z] = [0.04, 0.04] m lies outside the PIPE section of element 1 (y² + z² ≤ r², r = 0.05 m); y \
         is along n1, z along n2, from the node line, in metres"
    );
    assert_eq!(
        beam_stress_section(&model, 1, [0.0, 0.0]).unwrap_err(),
        "element 2 is a truss (T3D2): it has no bending section (I); its axial force is quantity = \
         \"section_force\", component = \"n\""
    );
    assert_eq!(
        beam_stress_section(&model, 2, [0.0, 0.0]).unwrap_err(),
        "element 3 is S4: beam stresses are available for two-node beams (B31, B33) with a *BEAM SECTION or \
         *BEAM GENERAL SECTION"
    );
    // I: l = 0.1 above the bottom face, h = 0.3: −0.1 ≤ z ≤ 0.2; |y| ≤ 0.1.
    assert!(beam_stress_section(&model, 3, [0.1, 0.2]).is_ok());
    assert!(beam_stress_section(&model, 3, [-0.1, -0.1]).is_ok());
    assert_eq!(
        beam_stress_section(&model, 3, [0.0, -0.15]).unwrap_err(),
        "point [y, z] = [0, -0.15] m lies outside the I section of element 4 (|y| ≤ max(b1, b2)/2 = 0.1 m, −l ≤ \
         z ≤ h − l: -0.1 ≤ z ≤ 0.2 m); y is along n1, z along n2, from the node line, in metres"
    );
    // A Nastran CBAR/PBAR: its section constants, not a *BEAM SECTION.
    let bar = deckspec::input::parse_bdf_str(
        "BEGIN BULK\nMAT1,1,2.1+11,,.3,7850.\nPBAR,1,1,.0314,7.85-5,7.85-5,1.57-4\nGRID,1,,0.,0.,0.\n\
         GRID,2,,1.,0.,0.\nCBAR,1,1,1,2,0.,1.,0.\n",
        "t.bdf",
    )
    .expect("bdf");
    assert_eq!(
        beam_stress_section(&bar, 0, [0.0, 0.0]).unwrap_err(),
        "element 1 has a Nastran bar or beam property: beam_stress reads the A and I of a *BEAM SECTION or \
         *BEAM GENERAL SECTION only; ask for its section forces (quantity = \"section_force\")"
    );
    // through the modal outputs: the same sentence, with the element's place
    let (model, a) = solve(text, 6);
    let e = beam_stresses(&model, &a, 1, [0.0, 0.0]).unwrap_err().to_string();
    assert!(e.ends_with("its axial force is quantity = \"section_force\", component = \"n\""), "{e}");
}
