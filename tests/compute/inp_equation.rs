//! `*EQUATION` (issue #17 item 2): linear constraint equations read from an .inp deck and
//! eliminated exactly (the first term dependent): equal to the merged-node model, the lever
//! closed form, node sets as terms (Abaqus semantics), and every refusal with its message.

use crate::common::modal;
use deckspec::input::parse_inp_str;
use deckspec::model::Model;
use deckspec::modes::{ModalAnalysis, ModalOptions, analyse};
use std::fmt::Write as _;

fn model(text: &str) -> Model {
    parse_inp_str(text, "eq.inp").expect("deck parses")
}

fn err(text: &str) -> String {
    match parse_inp_str(text, "bad.inp") {
        Ok(m) => {
            let mut opts = ModalOptions::default();
            opts.eigen.modes = 2;
            analyse(&m, &opts).expect_err("must fail").to_string()
        }
        Err(e) => e.to_string(),
    }
}

const TAIL: &str = "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
                    *BEAM SECTION, ELSET=BEAMS, MATERIAL=STEEL, SECTION=RECT\n0.05, 0.08\n0, 0, 1\n\
                    *BOUNDARY\n1, ENCASTRE\n101, ENCASTRE\n";

/// Two bent cantilevers (nodes 1–4 and 101–104), each in two beams meeting at a point.
fn frames(split: bool) -> String {
    let nodes = "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 0, 0\n4, 1.3, 1, 0.5\n\
                 101, 0, 2, 0\n102, 0.8, 2, 0.1\n103, 0.8, 2, 0.1\n104, 1.1, 2.7, 0.9\n";
    let elements = if split {
        "*ELEMENT, TYPE=B31, ELSET=BEAMS\n1, 1, 2\n2, 3, 4\n11, 101, 102\n12, 103, 104\n"
    } else {
        "*ELEMENT, TYPE=B31, ELSET=BEAMS\n1, 1, 2\n2, 2, 4\n11, 101, 102\n12, 102, 104\n"
    };
    format!("{nodes}{elements}")
}

fn assert_same(a: &ModalAnalysis, b: &ModalAnalysis, n: usize, what: &str) {
    assert_eq!(a.topology.n_free(), b.topology.n_free(), "{what}: free DOFs");
    // T is a 0/±1 matrix (coincident nodes): K' and M' equal the merged ones to round-off,
    // and so do the eigenvalues; 1e-8 relative (the bound) leaves the eigensolver's
    // residual room.
    for j in 0..n {
        let (x, y) = (a.modes.lambda[j], b.modes.lambda[j]);
        assert!((x - y).abs() < 1e-8 * x, "{what}: mode {j}: {x} vs {y}");
    }
}

#[test]
fn equations_joining_two_beams_equal_the_merged_node_model() {
    let merged = modal(&model(&format!("{}{TAIL}", frames(false))), 10);
    // Six equations per joint, each on two lines and two terms: u(3) − u(2) = 0. The
    // coefficients −1, 1 (dependent 3) and 2.5, −2.5 (scaled) must give the same.
    let mut eqs = String::from("*EQUATION\n");
    for d in 1..=6 {
        let _ = write!(eqs, "2\n3, {d}, -1.0\n2, {d}, 1.0\n2\n103, {d}, 2.5, 102, {d}, -2.5\n");
    }
    let linked = model(&format!("{}{eqs}{TAIL}", frames(true)));
    assert_eq!(linked.equations.len(), 12);
    assert_same(&merged, &modal(&linked, 10), 10, "node equations");
    // The same with the *MPC BEAM of the rigid links.
    let mpc = model(&format!("{}*MPC\nBEAM, 3, 2\nBEAM, 103, 102\n{TAIL}", frames(true)));
    assert_same(&merged, &modal(&mpc, 10), 10, "*MPC BEAM");
}

#[test]
fn node_sets_as_terms_write_one_equation_per_node_in_label_order() {
    // Abaqus: sets of more than one node must be of one size n; n equations, the k-th with
    // the k-th node of each set in ascending label (A is written 103, 3 and still pairs 3
    // with 2). The one-node set ONE and the single node 2 enter every equation; with
    // coefficient 0 on them they change nothing, so the joints must equal the merged model.
    let merged = modal(&model(&format!("{}{TAIL}", frames(false))), 10);
    let mut eqs =
        String::from("*NSET, NSET=A\n103, 3\n*NSET, NSET=B\n2, 102\n*NSET, NSET=ONE\n4\n*EQUATION\n");
    for d in 1..=6 {
        let _ = write!(eqs, "4\nA, {d}, 1.0, B, {d}, -1.0, ONE, {d}, 0.0, 2, {d}, 0.0\n");
    }
    let linked = model(&format!("{}{eqs}{TAIL}", frames(true)));
    assert_eq!(linked.equations.len(), 12, "two equations per data block");
    assert_same(&merged, &modal(&linked, 10), 10, "set equations");
}

/// A lever: masses ma (node 1) and mb (node 2) on the x axis, springs ka and kb to ground,
/// u1 − 2 u2 = 0 (the coefficients 1, −2). Every other DOF is held.
fn lever(equation: &str) -> String {
    format!(
        "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n\
         *ELEMENT, TYPE=MASS, ELSET=MA\n1, 1\n*ELEMENT, TYPE=MASS, ELSET=MB\n2, 2\n\
         *ELEMENT, TYPE=SPRING1, ELSET=KA\n3, 1\n*ELEMENT, TYPE=SPRING1, ELSET=KB\n4, 2\n\
         *MASS, ELSET=MA\n30.\n*MASS, ELSET=MB\n50.\n\
         *SPRING, ELSET=KA\n1\n2.0e5\n*SPRING, ELSET=KB\n1\n7.0e5\n\
         *BOUNDARY\n1, 2, 6\n2, 2, 6\n{equation}"
    )
}

#[test]
fn lever_equation_has_the_closed_form_frequency() {
    // u1 = 2 u2: T = ½ (mb + 4 ma) u̇2², V = ½ (kb + 4 ka) u2², so
    // ω² = (kb + 4 ka)/(mb + 4 ma) = 1.5e6/170 exactly; one DOF is left. 1e-12 relative:
    // one division and a 1×1 eigenproblem.
    let m = model(&lever("*EQUATION\n2\n1, 1, 1.0, 2, 1, -2.0\n"));
    let a = modal(&m, 1);
    assert_eq!(a.topology.n_free(), 1);
    let expected = 1.5e6 / 170.0;
    let got = a.modes.lambda[0];
    assert!((got - expected).abs() < 1e-12 * expected, "ω² {got} vs {expected}");
    // The same lever with node 2 dependent: 2 u2 − u1 = 0, written over two lines.
    let b = modal(&model(&lever("*EQUATION\n2\n2, 1, 2.0\n1, 1, -1.0\n")), 1);
    assert!((b.modes.lambda[0] - expected).abs() < 1e-12 * expected);
}

#[test]
fn equation_refusals_name_the_line() {
    let cases: [(&str, &str); 10] = [
        // the dependent DOF is supported
        (
            "*EQUATION\n2\n1, 2, 1.0, 2, 1, -2.0\n",
            "bad.inp:26:1: *EQUATION: node 1 uy is the dependent DOF of this constraint and is also supported; a dependent DOF cannot be supported (Nastran: an m-set DOF in the s-set)",
        ),
        // the same DOF dependent twice
        (
            "*EQUATION\n2\n1, 1, 1.0, 2, 1, -2.0\n2\n1, 1, 1.0, 2, 1, -3.0\n",
            "bad.inp:28:1: *EQUATION: node 1 ux is already the dependent DOF of *EQUATION at bad.inp:26:1; a DOF can be eliminated once only",
        ),
        // a cycle: u1 = 2 u2, u2 = u1
        (
            "*EQUATION\n2\n1, 1, 1.0, 2, 1, -2.0\n2\n2, 1, 1.0, 1, 1, -1.0\n",
            "bad.inp:26:1: *EQUATION: the constraints form a cycle: node 1 ux depends, through other constraints, on itself",
        ),
        // too few terms before the next keyword
        (
            "*EQUATION\n3\n1, 1, 1.0, 2, 1, -2.0\n*NSET, NSET=X\n1\n",
            "bad.inp:26:1: *EQUATION: the equation declares 3 terms but 2 are given before the next keyword",
        ),
        // one term too many
        (
            "*EQUATION\n1\n1, 1, 1.0, 2, 1, -2.0\n",
            "bad.inp:27:12: *EQUATION: the equation at bad.inp:26:1 declares 1 term: this one is one too many",
        ),
        // a term cut short
        (
            "*EQUATION\n2\n1, 1, 1.0, 2, 1\n",
            "bad.inp:27:1: *EQUATION: 5 fields on this line: each term is a node (or node set), a DOF and a coefficient",
        ),
        // five terms on a line
        (
            "*EQUATION\n5\n1, 1, 1.0, 2, 1, -2.0, 1, 1, 0, 2, 1, 0, 1, 1, 0\n",
            "bad.inp:27:42: *EQUATION: at most four terms per line (as Abaqus and CalculiX read them): continue on the next line",
        ),
        // the dependent's coefficient is zero
        (
            "*EQUATION\n2\n1, 1, 0.0, 2, 1, -2.0\n",
            "bad.inp:27:7: *EQUATION: the first term's coefficient is 0: the first term is the dependent DOF, eliminated by this equation",
        ),
        // sets of different sizes
        (
            "*NODE\n3, 2, 0, 0\n*NSET, NSET=P\n1, 2\n*NSET, NSET=Q\n1, 2, 3\n*EQUATION\n2\nP, 1, 1.0, Q, 1, -2.0\n",
            "bad.inp:33:12: *EQUATION: node set Q has 3 nodes but node set P of the same equation has 2: the sets of an equation must have the same number of nodes (or one node)",
        ),
        // an UNSORTED set: Abaqus pairs its nodes in the written order, deckspec would sort them
        (
            "*NODE\n3, 2, 0, 0\n*NSET, NSET=P, UNSORTED\n2, 1\n*NSET, NSET=Q\n1, 3\n*EQUATION\n2\nP, 1, 1.0, Q, 1, -2.0\n",
            "bad.inp:33:1: *EQUATION: node set P is declared UNSORTED: Abaqus pairs the nodes of such a set in the order written, deckspec only in ascending label order; write the equations node by node, or drop UNSORTED if the labels already ascend in the pairing wanted",
        ),
    ];
    let mut bad = Vec::new();
    for (eq, want) in cases {
        let got = err(&lever(eq));
        if got != want {
            bad.push(format!("{eq:?}\n  got:  {got:?}\n  want: {want:?}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
