//! Rigid links and joints (`*RIGID BODY`, `*MPC` BEAM/TIE/PIN) eliminated by the
//! master–slave transformation: closed forms for rigid-body mass properties and for a
//! cantilever carrying an offset mass on a rigid arm, equality with the merged-node model,
//! recovery of dependent DOFs, and every error with its exact message.

use crate::common::modal;
use deckspec::input::parse_inp_str;
use deckspec::model::{Dof, Model};
use deckspec::modes::{ModalOptions, analyse};
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::fmt::Write as _;

fn model(text: &str) -> Model {
    parse_inp_str(text, "links.inp").expect("deck parses")
}

fn err(text: &str) -> String {
    match parse_inp_str(text, "bad.inp") {
        Ok(m) => {
            let mut opts = ModalOptions::default();
            opts.eigen.modes = 4;
            analyse(&m, &opts).expect_err("must fail").to_string()
        }
        Err(e) => e.to_string(),
    }
}

/// Generalised symmetric eigenvalues of K v = λ M v (M positive definite), ascending.
fn gen_eigenvalues(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().expect("M positive definite").l();
    let li = l.clone().try_inverse().expect("L invertible");
    let a = &li * k * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut ev: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    ev
}

fn skew(r: Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

const SPRINGS: [f64; 6] = [1.0e6, 2.0e6, 3.0e6, 4.0e6, 5.0e6, 6.0e6];

/// A rigid body of three point masses (one with rotary inertia) tied to REF NODE 1 at the
/// origin, which sits on six grounded springs (one per DOF).
fn spring_body_deck() -> String {
    let mut s = String::from(
        "*NODE\n1, 0, 0, 0\n2, 2, 0, 0\n3, 0, 1.5, -1\n4, 1, 1, 1\n\
         *NSET, NSET=BODY\n2, 3, 4\n\
         *ELEMENT, TYPE=MASS, ELSET=M2\n12, 2\n*ELEMENT, TYPE=MASS, ELSET=M3\n13, 3\n\
         *ELEMENT, TYPE=MASS, ELSET=M4\n14, 4\n\
         *MASS, ELSET=M2\n100.\n*ROTARY INERTIA, ELSET=M2\n3., 4., 5.\n\
         *MASS, ELSET=M3\n50.\n*MASS, ELSET=M4\n20.\n",
    );
    for (d, k) in SPRINGS.iter().enumerate() {
        let _ = write!(
            s,
            "*ELEMENT, TYPE=SPRING1, ELSET=K{d}\n{}, 1\n*SPRING, ELSET=K{d}\n{}\n{k:e}\n",
            21 + d,
            d + 1
        );
    }
    s.push_str("*RIGID BODY, NSET=BODY, REF NODE=1\n");
    s
}

/// Rigid-body mass matrix about the origin of point masses m_i at r_i with central inertia
/// J_i (textbook form: M_tt = Σm I, M_tr = −Σ m [r]×, M_rr = Σ J + m (r·r I − r rᵀ)).
fn rigid_mass_matrix(parts: &[(f64, Vector3<f64>, Matrix3<f64>)]) -> DMatrix<f64> {
    let mut mm = DMatrix::zeros(6, 6);
    for (m, r, j) in parts {
        let tr = -skew(*r) * *m;
        let rr = j + (Matrix3::identity() * r.dot(r) - r * r.transpose()) * *m;
        for a in 0..3 {
            mm[(a, a)] += m;
            for b in 0..3 {
                mm[(a, 3 + b)] += tr[(a, b)];
                mm[(3 + b, a)] += tr[(a, b)];
                mm[(3 + a, 3 + b)] += rr[(a, b)];
            }
        }
    }
    mm
}

#[test]
fn rigid_body_on_springs_has_the_rigid_body_mass_properties() {
    let m = model(&spring_body_deck());
    assert_eq!(m.links.len(), 1);
    let a = modal(&m, 6);
    assert_eq!(a.topology.n_free(), 6, "only the REF NODE's six DOFs remain");
    let parts = [
        (100.0, Vector3::new(2.0, 0.0, 0.0), Matrix3::from_diagonal(&Vector3::new(3.0, 4.0, 5.0))),
        (50.0, Vector3::new(0.0, 1.5, -1.0), Matrix3::zeros()),
        (20.0, Vector3::new(1.0, 1.0, 1.0), Matrix3::zeros()),
    ];
    let mrb = rigid_mass_matrix(&parts);
    // Total mass per base direction = diagonal of the rigid-body mass matrix about the
    // reference point (the origin: no supports). Round-off tolerance: sums of a few products.
    for k in 0..6 {
        let rel = (a.total_mass[k] - mrb[(k, k)]).abs() / mrb[(k, k)];
        assert!(rel < 1e-13, "direction {k}: {} vs {}", a.total_mass[k], mrb[(k, k)]);
    }
    // All six modes: the effective masses sum to the total in every direction (completeness).
    for k in 0..6 {
        let sum: f64 = a.participation.iter().map(|g| g[k] * g[k]).sum();
        assert!((sum - mrb[(k, k)]).abs() < 1e-9 * mrb[(k, k)], "direction {k}: Σ m_eff {sum}");
    }
    // Frequencies: K v = ω² M_rb v with K = diag(springs).
    let kk = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&SPRINGS));
    let expected = gen_eigenvalues(&kk, &mrb);
    for (i, lam) in expected.iter().enumerate() {
        let got = a.modes.lambda[i];
        assert!((got - lam).abs() < 1e-9 * lam, "mode {i}: λ {got} vs {lam}");
    }
    // Recovery: node 4 follows u1 + θ1 × r4 in every mode.
    let dofs = &a.topology.dofs;
    let n1 = m.node_index(1).expect("node 1");
    let n4 = m.node_index(4).expect("node 4");
    for j in 0..6 {
        let phi = a.modes.phi.col_as_slice(j);
        let u1 = Vector3::new(
            dofs.value(n1, Dof::Ux, phi),
            dofs.value(n1, Dof::Uy, phi),
            dofs.value(n1, Dof::Uz, phi),
        );
        let t1 = Vector3::new(
            dofs.value(n1, Dof::Rx, phi),
            dofs.value(n1, Dof::Ry, phi),
            dofs.value(n1, Dof::Rz, phi),
        );
        let u4 = Vector3::new(
            dofs.value(n4, Dof::Ux, phi),
            dofs.value(n4, Dof::Uy, phi),
            dofs.value(n4, Dof::Uz, phi),
        );
        let expect = u1 + t1.cross(&Vector3::new(1.0, 1.0, 1.0));
        assert!((u4 - expect).norm() < 1e-14 * (1.0 + expect.norm()), "mode {j}");
        assert_eq!(dofs.value(n4, Dof::Rz, phi), t1.z);
    }
}

const L: f64 = 2.0;
const ARM: f64 = 0.5;
const R: f64 = 0.05;
const E: f64 = 2.1e11;
const NU: f64 = 0.3;
const MASS: f64 = 500.0;
const J11: f64 = 10.0;
const J22: f64 = 20.0;

/// A (practically massless) cantilever along x, clamped at node 1, with a rigid arm from its
/// tip node 2 to node 3 at x = L + ARM carrying a point mass with rotary inertia. `link`
/// gives the arm.
fn cantilever_deck(link: &str) -> String {
    format!(
        "*NODE\n1, 0, 0, 0\n2, {L}, 0, 0\n3, {x3}, 0, 0\n4, 9, 9, 9\n\
         *ELEMENT, TYPE=B33, ELSET=BEAM\n1, 1, 2\n\
         *ELEMENT, TYPE=MASS, ELSET=TIPMASS\n2, 3\n\
         *MATERIAL, NAME=STEEL\n*ELASTIC\n{E:e}, {NU}\n\
         ** density 1e-6 kg/m³: the beam's mass (1.6e-8 kg) is 3e-11 of the tip mass\n\
         *DENSITY\n1e-6\n\
         *BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=CIRC\n{R}\n\
         *MASS, ELSET=TIPMASS\n{MASS}\n*ROTARY INERTIA, ELSET=TIPMASS\n{J11}, {J22}, {J22}\n\
         *NSET, NSET=ARM\n3\n{link}\
         *BOUNDARY\n1, ENCASTRE\n",
        x3 = L + ARM
    )
}

/// The six frequencies² of the cantilever with the offset mass: bending (twice, both
/// planes) from the 2-DOF tip system (w, φ = w'), K = EI/L³ [[12, −6L], [−6L, 4L²]]
/// (the exact static tip stiffness of an Euler–Bernoulli cantilever), kinetic energy
/// ½ m (w + e φ)² + ½ J22 φ²; axial EA/(L m); torsion GJ/(L J11).
fn cantilever_expected() -> Vec<f64> {
    let i = std::f64::consts::PI * R.powi(4) / 4.0;
    let ei = E * i;
    let k = DMatrix::from_row_slice(2, 2, &[12.0, -6.0 * L, -6.0 * L, 4.0 * L * L]) * (ei / L.powi(3));
    let m = DMatrix::from_row_slice(2, 2, &[MASS, MASS * ARM, MASS * ARM, MASS * ARM * ARM + J22]);
    let bend = gen_eigenvalues(&k, &m);
    let area = std::f64::consts::PI * R * R;
    let g = E / (2.0 * (1.0 + NU));
    let mut all = vec![bend[0], bend[0], bend[1], bend[1], E * area / (L * MASS), g * 2.0 * i / (L * J11)];
    all.sort_by(f64::total_cmp);
    all
}

#[test]
fn cantilever_with_a_rigid_arm_matches_the_closed_form() {
    let expected = cantilever_expected();
    for link in [
        "*RIGID BODY, NSET=ARM, REF NODE=2\n",
        "*RIGID BODY, ELSET=TIPMASS, REF NODE=2\n",
        "*RIGID BODY, NSET=ARM, REF NODE=2, ROT NODE=4\n",
        "*MPC\nBEAM, 3, 2\n",
    ] {
        let a = modal(&model(&cantilever_deck(link)), 6);
        // The beam's own mass (3e-11 of the tip mass) is the only departure from the closed form.
        for (j, lam) in expected.iter().enumerate() {
            let got = a.modes.lambda[j];
            assert!((got - lam).abs() < 1e-8 * lam, "{link}: mode {j}: λ {got} vs {lam}");
        }
    }
}

#[test]
fn pin_leaves_the_rotations_free() {
    // A PIN carries no moment: the mass's rotary inertia would be a mechanism, so here the
    // mass has none and its rotations (no stiffness, no mass) are eliminated. Bending
    // ω² = 3EI/(m L³) (tip mass on a massless cantilever), axial EA/(L m).
    let deck = format!(
        "*NODE\n1, 0, 0, 0\n2, {L}, 0, 0\n3, {L}, 0, 0\n*ELEMENT, TYPE=B33, ELSET=BEAM\n1, 1, 2\n\
         *ELEMENT, TYPE=MASS, ELSET=TIPMASS\n2, 3\n*MATERIAL, NAME=STEEL\n*ELASTIC\n{E:e}, {NU}\n\
         *DENSITY\n1e-6\n*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=CIRC\n{R}\n\
         *MASS, ELSET=TIPMASS\n{MASS}\n*MPC\nPIN, 3, 2\n*BOUNDARY\n1, ENCASTRE\n"
    );
    let a = modal(&model(&deck), 3);
    let i = std::f64::consts::PI * R.powi(4) / 4.0;
    let bend = 3.0 * E * i / (MASS * L.powi(3));
    let axial = E * std::f64::consts::PI * R * R / (L * MASS);
    for (j, lam) in [bend, bend, axial].iter().enumerate() {
        let got = a.modes.lambda[j];
        assert!((got - lam).abs() < 1e-8 * lam, "mode {j}: λ {got} vs {lam}");
    }
}

#[test]
fn mpc_beam_between_two_beams_equals_the_merged_node_model() {
    let head = "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 0, 0\n4, 1.3, 1, 0.5\n";
    let tail = "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
                *BEAM SECTION, ELSET=BEAMS, MATERIAL=STEEL, SECTION=RECT\n0.05, 0.08\n0, 0, 1\n\
                *BOUNDARY\n1, ENCASTRE\n";
    let merged = model(&format!("{head}*ELEMENT, TYPE=B31, ELSET=BEAMS\n1, 1, 2\n2, 2, 4\n{tail}"));
    let linked =
        model(&format!("{head}*ELEMENT, TYPE=B31, ELSET=BEAMS\n1, 1, 2\n2, 3, 4\n*MPC\nBEAM, 3, 2\n{tail}"));
    let (a, b) = (modal(&merged, 8), modal(&linked, 8));
    assert_eq!(b.topology.n_free(), a.topology.n_free());
    // T is a 0/1 matrix here (coincident nodes): K' and M' equal the merged ones to
    // round-off, and so do the eigenpairs.
    for j in 0..8 {
        let (x, y) = (a.modes.lambda[j], b.modes.lambda[j]);
        assert!((x - y).abs() < 1e-10 * x, "mode {j}: {x} vs {y}");
    }
    let n4a = merged.node_index(4).expect("node 4");
    let n4b = linked.node_index(4).expect("node 4");
    let n3b = linked.node_index(3).expect("node 3");
    let n2b = linked.node_index(2).expect("node 2");
    for j in 0..4 {
        let pa = a.modes.phi.col_as_slice(j);
        let pb = b.modes.phi.col_as_slice(j);
        for d in Dof::ALL {
            let x = a.topology.dofs.value(n4a, d, pa);
            let y = b.topology.dofs.value(n4b, d, pb);
            assert!((x.abs() - y.abs()).abs() < 1e-8 * (1.0 + x.abs()), "mode {j} {d:?}: {x} vs {y}");
            // the dependent node 3 moves with node 2
            assert_eq!(b.topology.dofs.value(n3b, d, pb), b.topology.dofs.value(n2b, d, pb));
        }
    }
    // The reaction at the clamp is the same: it goes through the link.
    let ra = deckspec::outputs::reactions(&merged, &a).expect("reactions");
    let rb = deckspec::outputs::reactions(&linked, &b).expect("reactions");
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!(x.name, y.name);
        for (p, q) in x.modal.iter().zip(&y.modal) {
            assert!((p.abs() - q.abs()).abs() < 1e-6 * (1.0 + p.abs()), "{}: {p} vs {q}", x.name);
        }
    }
}

#[test]
fn outputs_of_a_dependent_node_and_the_supported_master_reaction() {
    // The REF NODE of the rigid arm is node 2; the nodal output at the dependent node 3 is
    // recovered as uz3 = uz2 − e θy2, and the clamp reaction balances the tip inertia.
    let m = model(&cantilever_deck("*RIGID BODY, NSET=ARM, REF NODE=2\n"));
    let a = modal(&m, 6);
    let n2 = m.node_index(2).expect("node 2");
    let n3 = m.node_index(3).expect("node 3");
    let uz3 = deckspec::outputs::nodal(&m, &a, n3, Dof::Uz, false).expect("output");
    let uz2 = deckspec::outputs::nodal(&m, &a, n2, Dof::Uz, false).expect("output");
    let ry2 = deckspec::outputs::nodal(&m, &a, n2, Dof::Ry, false).expect("output");
    for j in 0..6 {
        let expect = uz2.modal[j] - ARM * ry2.modal[j];
        assert!((uz3.modal[j] - expect).abs() < 1e-14 * (1.0 + expect.abs()), "mode {j}");
    }
    // Base shear per mode: Σ reactions = −Γ ω² (to the beam's negligible mass, 3e-11).
    let reactions = deckspec::outputs::reactions(&m, &a).expect("reactions");
    let fz = reactions.iter().find(|o| o.name == "base Fz").expect("base Fz");
    for j in 0..6 {
        let expect = -a.participation[j][2] * a.modes.lambda[j];
        let scale = a.participation[j][2].abs().max(1e-3) * a.modes.lambda[j];
        assert!((fz.modal[j] - expect).abs() < 1e-7 * scale, "mode {j}: {} vs {expect}", fz.modal[j]);
    }
}

const BODY: &str = "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 2, 0, 0\n4, 3, 0, 0\n5, 4, 4, 4\n\
                    *ELEMENT, TYPE=B31, ELSET=BEAMS\n1, 1, 2\n2, 2, 3\n3, 3, 4\n\
                    *MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
                    *BEAM SECTION, ELSET=BEAMS, MATERIAL=STEEL, SECTION=CIRC\n0.05\n\
                    *NSET, NSET=TIP\n3, 4\n";

#[test]
fn bad_links_are_reported_with_line_and_node() {
    let cases: Vec<(String, &str)> = vec![
        (
            format!("{BODY}*RIGID BODY, NSET=TIP\n"),
            "bad.inp:20:1: *RIGID BODY: missing required parameter REF NODE= (deckspec does not generate a \
             reference node: give the node whose translations and rotations the body follows)",
        ),
        (
            format!("{BODY}*RIGID BODY, REF NODE=2\n"),
            "bad.inp:20:1: *RIGID BODY: missing required parameter NSET= (or ELSET=): the nodes of the rigid body",
        ),
        (
            format!("{BODY}*RIGID BODY, NSET=TOP, REF NODE=2\n"),
            "bad.inp:20:19: *RIGID BODY: node set TOP is not defined",
        ),
        (
            format!("{BODY}*RIGID BODY, NSET=TIP, REF NODE=9\n"),
            "bad.inp:20:33: *RIGID BODY: REF NODE 9 is not defined",
        ),
        (
            format!("{BODY}*RIGID BODY, NSET=TIP, REF NODE=2, ROT NODE=3\n"),
            "bad.inp:20:1: *RIGID BODY node 3: a ROT NODE stands for the rotations of the body and must belong \
             to no element",
        ),
        (
            format!("{BODY}*MPC\nHINGE, 3, 2\n"),
            "bad.inp:21:1: *MPC: MPC type HINGE is not supported (supported: BEAM, TIE, PIN)",
        ),
        (format!("{BODY}*MPC\nBEAM, 3, 99\n"), "bad.inp:21:10: *MPC BEAM: node 99 is not defined"),
        (
            format!("{BODY}*MPC\nBEAM, 3\n"),
            "bad.inp:21:1: *MPC BEAM: expected the type, the dependent node (or node set) and the master node",
        ),
        (
            format!("{BODY}*MPC\nBEAM, 3, 2, 1\n"),
            "bad.inp:21:13: *MPC BEAM: BEAM links two nodes: unexpected entry '1' after the master node",
        ),
        (
            format!("{BODY}*MPC\nBEAM, TIP, 2\n*MPC\nTIE, 4, 1\n"),
            "bad.inp:23:1: *MPC TIE node 4: already depends on node 2 through the *MPC BEAM at bad.inp:21:1",
        ),
        (
            // chain: 4 → 3 → 2
            format!("{BODY}*MPC\nBEAM, 4, 3\nBEAM, 3, 2\n"),
            "bad.inp:21:1: *MPC BEAM node 3: is the master of this link but depends itself on node 2 through \
             the *MPC BEAM at bad.inp:22:1: chained links are not supported; tie both to the same master",
        ),
        (
            // cycle: 2 → 3 → 2
            format!("{BODY}*MPC\nBEAM, 2, 3\nBEAM, 3, 2\n"),
            "bad.inp:21:1: *MPC BEAM node 3: is the master of this link but depends itself on node 2 through \
             the *MPC BEAM at bad.inp:22:1: chained links are not supported; tie both to the same master",
        ),
        (
            format!("{BODY}*RIGID BODY, NSET=TIP, REF NODE=2\n*BOUNDARY\n1, ENCASTRE\n4, 1, 3\n"),
            "bad.inp:23:1: node 4: DOF ux is supported but depends on node 2 through the *RIGID BODY at \
             bad.inp:20:1; a dependent DOF cannot be supported: support the master instead",
        ),
        (
            format!("{BODY}*RIGID BODY, NSET=TIP, REF NODE=2, ROT NODE=5\n*BOUNDARY\n2, 4\n"),
            "bad.inp:22:1: node 2: DOF rx is supported but takes its rotations from ROT NODE 5 through the \
             *RIGID BODY at bad.inp:20:1; a dependent DOF cannot be supported: support the master instead",
        ),
        (
            format!("{BODY}*NSET, NSET=TWO\n1, 2\n*MPC\nBEAM, 3, TWO\n"),
            "bad.inp:23:10: *MPC BEAM: the master must be one node; this set has 2 nodes",
        ),
        (
            format!("{BODY}*MPC\nTIE, 2, 2\n"),
            "bad.inp:21:1: *MPC TIE: the dependent node is the master node itself",
        ),
        (
            format!("{BODY}*NSET, NSET=ONE\n2\n*RIGID BODY, NSET=ONE, REF NODE=2\n"),
            "bad.inp:22:19: *RIGID BODY: node set ONE has no node other than the REF NODE",
        ),
    ];
    let mut wrong = Vec::new();
    for (deck, msg) in &cases {
        let got = err(deck);
        if got != *msg {
            wrong.push(format!("got:  {got}\nwant: {msg}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n\n"));
}

#[test]
fn a_supported_master_and_a_pin_rotation_are_accepted() {
    // Supporting the REF NODE fixes the body; a PIN's dependent rotations are its own.
    let deck = format!("{BODY}*RIGID BODY, NSET=TIP, REF NODE=2\n*BOUNDARY\n1, ENCASTRE\n2, 1, 6\n");
    let m = model(&deck);
    assert!(deckspec::assembly::dependencies(&m).is_ok());
    let deck = format!("{BODY}*MPC\nPIN, 4, 3\n*BOUNDARY\n1, ENCASTRE\n4, 4, 6\n");
    let a = modal(&model(&deck), 4);
    assert!(a.modes.lambda[0] > 0.0);
}
