//! `*PART`/`*ASSEMBLY`/`*INSTANCE` (issue #17 item 1): a two-part deck (a mast part instanced
//! twice, one copy translated and rotated, and a beam part joined by `*EQUATION`, `*RIGID
//! BODY` and a `*COUPLING`) equal to the same model flattened by hand; an instance rotated
//! 90° about z equal to the hand-rotated geometry, with mode shapes rotated as R φ; a deck
//! written the way Abaqus/CAE writes it; the names shown for copied nodes and sets; and the
//! exact message of every refusal.

use crate::common::modal;
use deckspec::input::parse_inp_str;
use deckspec::model::{Dof, Model};
use deckspec::modes::ModalAnalysis;
use std::fmt::Write as _;

fn model(text: &str) -> Model {
    parse_inp_str(text, "p.inp").unwrap_or_else(|e| panic!("{e}"))
}

fn err(text: &str) -> String {
    match parse_inp_str(text, "bad.inp") {
        Ok(_) => panic!("must be refused"),
        Err(e) => e.to_string(),
    }
}

const MATERIAL: &str = "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n";

/// The mast part: a vertical 2 m cantilever of four B31 (RECT 0.08 × 0.05, n1 = x), nodes
/// 1..5 from the base up; sets BASE (node 1), TOP (node 5), ALL (the elements).
const MAST_PART: &str = "*PART, NAME=Mast\n*NODE\n1, 0, 0, 0\n2, 0, 0, 0.5\n3, 0, 0, 1\n4, 0, 0, 1.5\n5, 0, 0, 2\n\
*ELEMENT, TYPE=B31, ELSET=ALL\n1, 1, 2\n2, 2, 3\n3, 3, 4\n4, 4, 5\n\
*NSET, NSET=BASE\n1\n*NSET, NSET=TOP\n5\n\
*BEAM SECTION, ELSET=ALL, MATERIAL=STEEL, SECTION=RECT\n0.08, 0.05\n1, 0, 0\n*END PART\n";

/// The beam part: a 2 m beam along x of four B31 (PIPE), nodes 1..5, a 50 kg mass on its
/// middle node 3 (set MID).
const BEAM_PART: &str = "*Part, name=Beam\n*Node\n1, 0, 0, 0\n2, 0.5, 0, 0\n3, 1, 0, 0\n4, 1.5, 0, 0\n5, 2, 0, 0\n\
*Element, type=B31, elset=B\n1, 1, 2\n2, 2, 3\n3, 3, 4\n4, 4, 5\n\
*Element, type=MASS, elset=PM\n9, 3\n*Nset, nset=MID\n3\n*Nset, nset=ENDS\n1, 5\n\
*Beam Section, elset=B, material=Steel, section=PIPE\n0.04, 0.004\n0, 0, 1\n*Mass, elset=PM\n50.\n*End Part\n";

/// The assembly: Mast-1 at the origin, Mast-2 translated to x = 2 and turned 90° about its
/// own axis (so its n1 is y), Beam-1 on the mast tops (z = 2); an assembly-level reference
/// node 1 (at 1, 0, 2.5) carrying 20 kg, coupled kinematically to the beam's middle node;
/// Beam-1.1 tied to Mast-1.5 by six equations, Beam-1.5 to Mast-2.5 by a rigid body; both
/// bases clamped, one through an `INSTANCE=` set, one through `Mast-2.Base`.
const ASSEMBLY: &str = "*ASSEMBLY, NAME=A\n*INSTANCE, NAME=Mast-1, PART=Mast\n*END INSTANCE\n\
*INSTANCE, NAME=Mast-2, PART=MAST\n2, 0, 0\n2, 0, 0, 2, 0, 1, 90\n*END INSTANCE\n\
*Instance, name=Beam-1, part=Beam\n0, 0, 2\n*End Instance\n\
*NODE\n1, 1, 0, 2.5\n*ELEMENT, TYPE=MASS, ELSET=RM\n1, 1\n*MASS, ELSET=RM\n20.\n\
*NSET, NSET=BASE1, INSTANCE=Mast-1\nBASE\n\
*EQUATION\n2\nBeam-1.1, 1, 1., Mast-1.5, 1, -1.\n2\nBeam-1.1, 2, 1., Mast-1.5, 2, -1.\n\
2\nBeam-1.1, 3, 1., Mast-1.5, 3, -1.\n2\nBeam-1.1, 4, 1., Mast-1.5, 4, -1.\n\
2\nBeam-1.1, 5, 1., Mast-1.5, 5, -1.\n2\nBeam-1.1, 6, 1., Mast-1.5, 6, -1.\n\
*NSET, NSET=E2\nBeam-1.5\n*RIGID BODY, NSET=E2, REF NODE=Mast-2.5\n\
*SURFACE, NAME=S, TYPE=NODE\nBeam-1.MID\n*COUPLING, REF NODE=1, SURFACE=S\n*KINEMATIC\n\
*END ASSEMBLY\n";

const STEP: &str = "*BOUNDARY\nBASE1, ENCASTRE\nMast-2.Base, 1, 6\n*STEP\n*FREQUENCY\n8\n*END STEP\n";

/// The same model flattened by hand: Mast-1 nodes 101..105, Mast-2 201..205 (at x = 2, n1 =
/// y), Beam-1 301..305 (z = 2), elements likewise.
fn flat() -> String {
    let mut s = String::from("*NODE\n1, 1, 0, 2.5\n");
    for k in 0..5 {
        let z = 0.5 * k as f64;
        let _ = writeln!(s, "{}, 0, 0, {z}\n{}, 2, 0, {z}\n{}, {z}, 0, 2", 101 + k, 201 + k, 301 + k);
    }
    s += "*ELEMENT, TYPE=B31, ELSET=M1\n";
    for k in 0..4 {
        let _ = writeln!(s, "{}, {}, {}", 101 + k, 101 + k, 102 + k);
    }
    s += "*ELEMENT, TYPE=B31, ELSET=M2\n";
    for k in 0..4 {
        let _ = writeln!(s, "{}, {}, {}", 201 + k, 201 + k, 202 + k);
    }
    s += "*ELEMENT, TYPE=B31, ELSET=B\n";
    for k in 0..4 {
        let _ = writeln!(s, "{}, {}, {}", 301 + k, 301 + k, 302 + k);
    }
    s += "*ELEMENT, TYPE=MASS, ELSET=PM\n309, 303\n*ELEMENT, TYPE=MASS, ELSET=RM\n1, 1\n";
    s += MATERIAL;
    s += "*BEAM SECTION, ELSET=M1, MATERIAL=STEEL, SECTION=RECT\n0.08, 0.05\n1, 0, 0\n\
          *BEAM SECTION, ELSET=M2, MATERIAL=STEEL, SECTION=RECT\n0.08, 0.05\n0, 1, 0\n\
          *BEAM SECTION, ELSET=B, MATERIAL=STEEL, SECTION=PIPE\n0.04, 0.004\n0, 0, 1\n\
          *MASS, ELSET=PM\n50.\n*MASS, ELSET=RM\n20.\n*EQUATION\n";
    for d in 1..=6 {
        let _ = writeln!(s, "2\n301, {d}, 1., 105, {d}, -1.");
    }
    s += "*RIGID BODY, NSET=E2, REF NODE=205\n*NSET, NSET=E2\n305\n\
          *SURFACE, NAME=S, TYPE=NODE\n303\n*COUPLING, REF NODE=1, SURFACE=S\n*KINEMATIC\n\
          *BOUNDARY\n101, ENCASTRE\n201, 1, 6\n*STEP\n*FREQUENCY\n8\n*END STEP\n";
    s
}

fn two_part_deck() -> String {
    format!("{MAST_PART}{BEAM_PART}{ASSEMBLY}{MATERIAL}{STEP}")
}

#[test]
fn two_part_deck_equals_the_model_flattened_by_hand() {
    let parts = model(&two_part_deck());
    let hand = model(&flat());
    assert_eq!(parts.nodes.len(), hand.nodes.len());
    assert_eq!(parts.elements.len(), hand.elements.len());
    assert_eq!(parts.equations.len(), hand.equations.len());
    let (a, b) = (modal(&parts, 8), modal(&hand, 8));
    assert_eq!(a.topology.n_free(), b.topology.n_free());
    // Both decks hold the same elements on the same nodes with the same constraints; the
    // reader's copy differs from the hand-written one only by the rounding of the rotated
    // n1 (cos 90° = 6e-17) and the internal node order, so the eigenvalues agree to rounding
    // amplified by the solver: measured worst 2.4e-13 over the 8 modes. 1e-8 is the issue's
    // bound (it leaves room for the solver's convergence, which depends on the DOF order).
    let mut worst = 0.0f64;
    for j in 0..8 {
        let (x, y) = (a.modes.lambda[j], b.modes.lambda[j]);
        worst = worst.max((x - y).abs() / y);
        assert!((x - y).abs() < 1e-8 * y, "mode {j}: λ {x} (parts) vs {y} (by hand)");
    }
    eprintln!("two-part deck vs flattened by hand: worst relative λ difference {worst:.2e}");
    // Sanity: the masts' n1 matters (mast 2 turned); with n1 = x on both the result differs.
    let unturned = flat().replace("0.08, 0.05\n0, 1, 0", "0.08, 0.05\n1, 0, 0");
    let c = modal(&model(&unturned), 8);
    let differs = (0..8).any(|j| (c.modes.lambda[j] - b.modes.lambda[j]).abs() > 1e-6 * b.modes.lambda[j]);
    assert!(differs, "the turned mast's section orientation must change the modes");
}

#[test]
fn copied_nodes_keep_their_instance_names_and_lines() {
    let m = model(&two_part_deck());
    // Internal ids: instance k adds k·10 (every id of the deck is below 10).
    let n = m.node_index(25).expect("Mast-2.5 is internal node 25");
    assert_eq!(m.node_name(m.nodes[n].id), "node Mast-2.5");
    assert_eq!(m.nodes[n].xyz, [2.0, 0.0, 2.0]);
    assert_eq!(m.nodes[n].loc.to_string(), "p.inp:7:1", "the line of node 5 in the part");
    let e = m.elements.iter().find(|e| e.id.0 == 39).expect("Beam-1.9");
    assert_eq!(m.element_name(e.id), "element Beam-1.9");
    assert_eq!(m.node_name(m.nodes[m.node_index(1).expect("node 1")].id), "node 1");
    // Sets of parts are INSTANCE.SET; a project's base = "Mast-2.Base" finds it.
    assert_eq!(m.node_set("Mast-2.Base").as_deref(), Some(&[m.node_index(21).expect("21")][..]));
    assert!(m.nsets.contains_key("MAST-1.TOP") && m.elsets.contains_key("BEAM-1.B"));
    assert_eq!(m.nsets["BASE1"], vec![m.node_index(11).expect("11")]);
}

/// An L-shaped cantilever part (3 m along x, then 1.5 m up z; RECT 0.1 × 0.06 with n1 = z on
/// the arm and x on the post) with a 30 kg mass at its tip, clamped at node 1.
fn l_part(nodes: &[[f64; 3]; 6], n1_arm: [f64; 3], n1_post: [f64; 3]) -> String {
    let mut s = String::from("*NODE\n");
    for (i, p) in nodes.iter().enumerate() {
        let _ = writeln!(s, "{}, {:.17e}, {:.17e}, {:.17e}", i + 1, p[0], p[1], p[2]);
    }
    let _ = write!(
        s,
        "*ELEMENT, TYPE=B31, ELSET=ARM\n1, 1, 2\n2, 2, 3\n3, 3, 4\n*ELEMENT, TYPE=B31, ELSET=POST\n4, 4, 5\n5, 5, 6\n\
         *ELEMENT, TYPE=MASS, ELSET=TIP\n9, 6\n*NSET, NSET=ROOT\n1\n\
         *BEAM SECTION, ELSET=ARM, MATERIAL=STEEL, SECTION=RECT\n0.1, 0.06\n{:.17e}, {:.17e}, {:.17e}\n\
         *BEAM SECTION, ELSET=POST, MATERIAL=STEEL, SECTION=RECT\n0.1, 0.06\n{:.17e}, {:.17e}, {:.17e}\n\
         *MASS, ELSET=TIP\n30.\n",
        n1_arm[0], n1_arm[1], n1_arm[2], n1_post[0], n1_post[1], n1_post[2]
    );
    s
}

const L_NODES: [[f64; 3]; 6] =
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0], [3.0, 0.0, 0.75], [3.0, 0.0, 1.5]];
const L_STEP: &str = "*STEP\n*FREQUENCY\n6\n*END STEP\n";

#[test]
fn an_instance_rotated_about_z_equals_the_geometry_rotated_by_hand() {
    // Translation (0.5, 0.2, 0), then 90° about the vertical axis through a = (1, 0, 0):
    // x' = a + Rz (x + t − a), Rz(90°) = [[0, −1, 0], [1, 0, 0], [0, 0, 1]].
    let t = [0.5, 0.2, 0.0];
    let a = [1.0, 0.0, 0.0];
    let rz = |v: [f64; 3]| [-v[1], v[0], v[2]];
    let by_hand: [[f64; 3]; 6] = std::array::from_fn(|i| {
        let p = L_NODES[i];
        let d = rz([p[0] + t[0] - a[0], p[1] + t[1] - a[1], p[2] + t[2] - a[2]]);
        [a[0] + d[0], a[1] + d[1], a[2] + d[2]]
    });
    let parts = format!(
        "*PART, NAME=L\n{}*END PART\n*ASSEMBLY, NAME=A\n*INSTANCE, NAME=L-1, PART=L\n0.5, 0.2, 0\n\
         1, 0, 0, 1, 0, 1, 90\n*END INSTANCE\n*END ASSEMBLY\n{MATERIAL}*BOUNDARY\nL-1.ROOT, ENCASTRE\n{L_STEP}",
        l_part(&L_NODES, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    );
    let rotated = format!(
        "{}{MATERIAL}*BOUNDARY\nROOT, ENCASTRE\n{L_STEP}",
        l_part(&by_hand, [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
    );
    let plain = format!(
        "{}{MATERIAL}*BOUNDARY\nROOT, ENCASTRE\n{L_STEP}",
        l_part(&L_NODES, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    );
    let (mp, mr, m0) = (model(&parts), model(&rotated), model(&plain));
    for (i, p) in by_hand.iter().enumerate() {
        let q = mp.nodes[i].xyz;
        assert!((0..3).all(|k| (q[k] - p[k]).abs() < 1e-15), "node {}: {q:?} vs {p:?}", i + 1);
    }
    let (ap, ar, a0) = (modal(&mp, 6), modal(&mr, 6), modal(&m0, 6));
    let mut worst_l = 0.0f64;
    for j in 0..6 {
        let (x, y, z) = (ap.modes.lambda[j], ar.modes.lambda[j], a0.modes.lambda[j]);
        // Same elements in rotated axes: equal to rounding of the rotated coordinates (1e-16
        // relative) amplified by the solver (measured worst 7.1e-15); 1e-8 is the bound.
        assert!((x - y).abs() < 1e-8 * y, "mode {j}: λ {x} (instance) vs {y} (rotated by hand)");
        assert!((x - z).abs() < 1e-8 * z, "mode {j}: λ {x} (instance) vs {z} (not rotated)");
        worst_l = worst_l.max((x - y).abs() / y).max((x - z).abs() / z);
    }
    eprintln!("rotated instance: worst relative λ difference {worst_l:.2e}");
    // Mode shapes: at every node, the instance's φ equals the hand-rotated model's and
    // Rz φ₀ of the unrotated one, translations and rotations (mass-normalised modes, equal up
    // to sign). All three solve similar pencils (K, M rotated by an exact permutation with
    // signs, up to rounding of the coordinates) with distinct eigenvalues, so the vectors agree
    // to rounding amplified by 1/gap: measured worst 6.2e-14 of the largest component (mode 5).
    // 1e-10 keeps a margin; a wrong rotation (Rᵀ instead of R, or none) moves components by
    // O(1) of the largest.
    let gaps = (1..6).map(|j| a0.modes.lambda[j] / a0.modes.lambda[j - 1]).fold(f64::INFINITY, f64::min);
    assert!(gaps > 1.2, "modes must be separated for the shape test (gap {gaps})");
    let get = |an: &ModalAnalysis, phi: &[f64], m: &Model, id: u64, d: [Dof; 3]| -> [f64; 3] {
        let n = m.node_index(id).expect("node");
        d.map(|d| an.topology.dofs.value(n, d, phi))
    };
    // max |φ − s·ψ| / max |ψ| over every node and DOF, s = ±1 the sign of φ/ψ at ψ's largest
    // component (mass-normalised modes are equal up to sign).
    let compare = |phi: &dyn Fn(u64, [Dof; 3]) -> [f64; 3], psi: &dyn Fn(u64, [Dof; 3]) -> [f64; 3]| {
        let mut pairs: Vec<(f64, f64)> = Vec::new();
        for id in 1..=6u64 {
            for d in [[Dof::Ux, Dof::Uy, Dof::Uz], [Dof::Rx, Dof::Ry, Dof::Rz]] {
                let (u, v) = (phi(id, d), psi(id, d));
                pairs.extend((0..3).map(|k| (u[k], v[k])));
            }
        }
        let (u0, v0) = pairs
            .iter()
            .copied()
            .fold((0.0f64, 0.0f64), |a: (f64, f64), p| if p.1.abs() > a.1.abs() { p } else { a });
        let sign = (u0 / v0).signum();
        let worst = pairs.iter().map(|(u, v)| (u - sign * v).abs()).fold(0.0, f64::max);
        worst / v0.abs()
    };
    for j in 0..6 {
        let (pp, pr, p0) =
            (ap.modes.phi.col_as_slice(j), ar.modes.phi.col_as_slice(j), a0.modes.phi.col_as_slice(j));
        let inst = |id: u64, d: [Dof; 3]| get(&ap, pp, &mp, id + 10, d);
        let hand = |id: u64, d: [Dof; 3]| get(&ar, pr, &mr, id, d);
        let plain = |id: u64, d: [Dof; 3]| rz(get(&a0, p0, &m0, id, d));
        let (e_hand, e_plain) = (compare(&inst, &hand), compare(&inst, &plain));
        eprintln!(
            "rotated instance, mode {j}: |φ − φ_hand| {e_hand:.2e}, |φ − Rφ₀| {e_plain:.2e} of max |φ|"
        );
        assert!(e_hand < 1e-10, "mode {j}: |φ − φ_hand| = {e_hand:e} of the largest component");
        assert!(e_plain < 1e-10, "mode {j}: |φ − Rφ₀| = {e_plain:e} of the largest component");
    }
}

/// The deck as Abaqus/CAE writes it: `*Heading`, `** PARTS`, mixed case, `generate` sets,
/// `temperature=GRADIENTS`-free sections, `*Assembly, name=Assembly`, an `*Nset` with
/// `instance=`, model data after `*End Assembly`, a `*Step` with CAE's parameters.
const CAE_DECK: &str = "*Heading
** Job name: mast Model name: Model-1
** Generated by: Abaqus/CAE 2022
*Preprint, echo=NO, model=NO, history=NO, contact=NO
**
** PARTS
**
*Part, name=Mast
*Node
      1,           0.,           0.,           0.
      2,           0.,           0.,          0.5
      3,           0.,           0.,           1.
      4,           0.,           0.,          1.5
      5,           0.,           0.,           2.
*Element, type=B31
1, 1, 2
2, 2, 3
3, 3, 4
4, 4, 5
*Nset, nset=Set-1, generate
 1,  5,  1
*Elset, elset=Set-1, generate
 1,  4,  1
** Section: Section-1  Profile: Profile-1
*Beam Section, elset=Set-1, material=Steel, section=PIPE
0.05, 0.005
1.,0.,0.
*End Part
**
**
** ASSEMBLY
**
*Assembly, name=Assembly
**
*Instance, name=Mast-1, part=Mast
*End Instance
**
*Nset, nset=Base, instance=Mast-1
 1,
*End Assembly
**
** MATERIALS
**
*Material, name=Steel
*Density
7850.,
*Elastic
2.1e+11, 0.3
** ----------------------------------------------------------------
**
** STEP: Step-1
**
*Step, name=Step-1, nlgeom=NO, perturbation
*Frequency, eigensolver=Lanczos, sim=NO, acoustic coupling=on, normalization=displacement
4, , , , ,
**
** BOUNDARY CONDITIONS
**
** Name: BC-1 Type: Symmetry/Antisymmetry/Encastre
*Boundary
Base, ENCASTRE
**
** OUTPUT REQUESTS
**
*Restart, write, frequency=0
**
** FIELD OUTPUT: F-Output-1
**
*Output, field, variable=PRELOAD
*End Step
";

#[test]
fn a_deck_written_as_abaqus_cae_writes_it_reads_and_equals_the_flat_mast() {
    let cae = model(CAE_DECK);
    let flat = "*NODE\n1, 0, 0, 0\n2, 0, 0, 0.5\n3, 0, 0, 1\n4, 0, 0, 1.5\n5, 0, 0, 2\n\
                *ELEMENT, TYPE=B31, ELSET=E\n1, 1, 2\n2, 2, 3\n3, 3, 4\n4, 4, 5\n\
                *MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
                *BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=PIPE\n0.05, 0.005\n1, 0, 0\n\
                *BOUNDARY\n1, ENCASTRE\n*STEP\n*FREQUENCY\n4\n*END STEP\n";
    let flat = model(flat);
    assert_eq!(cae.modes_requested, Some(4));
    assert!(cae.nsets.contains_key("BASE") && cae.nsets.contains_key("MAST-1.SET-1"));
    let (a, b) = (modal(&cae, 4), modal(&flat, 4));
    for j in 0..4 {
        // Identical element matrices (one instance, no transform): 1e-8 is the bound.
        let (x, y) = (a.modes.lambda[j], b.modes.lambda[j]);
        assert!((x - y).abs() < 1e-8 * y, "mode {j}: λ {x} vs {y}");
    }
}

const M5: &str = "*PART, NAME=M\n*NODE\n1, 0, 0, 0\n2, 0, 0, 1\n*ELEMENT, TYPE=B31, ELSET=E\n1, 1, 2\n\
*BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=CIRC\n0.05\n1, 0, 0\n*END PART\n";

fn with_assembly(asm: &str) -> String {
    format!(
        "{M5}*ASSEMBLY, NAME=A\n*INSTANCE, NAME=M-1, PART=M\n*END INSTANCE\n{asm}*END ASSEMBLY\n{MATERIAL}"
    )
}

#[test]
fn refusals_name_the_file_line_and_what_is_wrong() {
    let cases: Vec<(String, &str)> = vec![
        (
            format!(
                "{M5}*ASSEMBLY\n*INSTANCE, NAME=X-1, PART=Mastx\n*END INSTANCE\n*END ASSEMBLY\n{MATERIAL}"
            ),
            "bad.inp:12:27: *INSTANCE: instance X-1: part MASTX is not defined (parts: M)",
        ),
        (
            with_assembly("*BOUNDARY\nM-1.99, 1, 6\n"),
            "bad.inp:15:1: *BOUNDARY: node 99 is not defined in part M (instance M-1)",
        ),
        (
            with_assembly("*NSET, NSET=B, INSTANCE=M-1\n7\n"),
            "bad.inp:15:1: node set B: node 7 is not defined in part M (instance M-1)",
        ),
        (
            with_assembly("*NSET, NSET=B, INSTANCE=M-2\n1\n"),
            "bad.inp:14:25: node set B: INSTANCE=M-2: no *INSTANCE of that name",
        ),
        (
            with_assembly("*BOUNDARY\nM-1.NOSUCH, 1, 6\n"),
            "bad.inp:15:1: *BOUNDARY: node set M-1.NOSUCH is not defined",
        ),
        (
            with_assembly("*RIGID BODY, NSET=M-1.E, REF NODE=M-1.3\n"),
            "bad.inp:14:35: *RIGID BODY: node 3 is not defined in part M (instance M-1)",
        ),
        (
            "*PART, NAME=A\n*PART, NAME=B\n".to_string(),
            "bad.inp:2:1: *PART: nested *PART: part A (at bad.inp:1:1) has no *END PART before this line; \
             parts cannot hold parts",
        ),
        (
            format!("{M5}*INSTANCE, NAME=M-1, PART=M\n"),
            "bad.inp:11:1: *INSTANCE: an *INSTANCE must be inside *ASSEMBLY .. *END ASSEMBLY",
        ),
        (
            "*PART, NAME=A\n*NODE\n1, 0, 0, 0\n*BOUNDARY\n1, 1, 6\n".to_string(),
            "bad.inp:4:1: *BOUNDARY: not read inside a *PART (part A at bad.inp:1:1): deckspec reads nodes, \
             elements, sets, sections, masses, springs and node surfaces in a part; write it after *END PART \
             (at assembly level, with instance-qualified names such as Mast-1.Base)",
        ),
        (
            "*PART, NAME=A\n*MATERIAL, NAME=S\n".to_string(),
            "bad.inp:2:1: *MATERIAL: not read inside a *PART (part A at bad.inp:1:1): deckspec reads nodes, \
             elements, sets, sections, masses, springs and node surfaces in a part; write it after *END PART \
             (at assembly level, with instance-qualified names such as Mast-1.Base)",
        ),
        (
            "*PART, NAME=A\n*NODE\n1, 0, 0, 0\n".to_string(),
            "bad.inp:1:1: *PART: part A has no *END PART before the end of the input",
        ),
        (
            format!("{M5}*ASSEMBLY\n*INSTANCE, NAME=M-1, PART=M\n*NODE\n"),
            "bad.inp:13:1: *NODE: inside *INSTANCE M-1 (at bad.inp:12:1) only its translation and rotation \
             lines are read: a mesh or other data written inside an instance is not supported; end it with \
             *END INSTANCE and put the mesh in a *PART",
        ),
        (
            format!("{M5}*ASSEMBLY\n*INSTANCE, NAME=M-1, PART=M\n1, 0, 0\n0, 0, 0, 0, 0, 1, 90\n1, 2\n"),
            "bad.inp:15:1: *INSTANCE: an *INSTANCE takes two data lines at most (the translation, then the \
             rotation)",
        ),
        (
            format!("{M5}*ASSEMBLY\n*INSTANCE, NAME=M-1, PART=M\n0, 0, 0\n1, 1, 1, 1, 1, 1, 45\n"),
            "bad.inp:14:1: *INSTANCE: the rotation axis points a and b coincide: the axis has no direction",
        ),
        (
            format!("{M5}*ASSEMBLY\n*INSTANCE, NAME=M-1, PART=M\n*END INSTANCE\n"),
            "bad.inp:11:1: *ASSEMBLY: has no *END ASSEMBLY before the end of the input",
        ),
        ("*END PART\n".to_string(), "bad.inp:1:1: *END PART: no *PART to end"),
        ("*END INSTANCE\n".to_string(), "bad.inp:1:1: *END INSTANCE: no *INSTANCE to end"),
        (
            format!("{M5}*ASSEMBLY\n*PART, NAME=Q\n"),
            "bad.inp:12:1: *PART: a *PART cannot be defined inside the *ASSEMBLY (at bad.inp:11:1): define it \
             before",
        ),
        (format!("{M5}*PART, NAME=m\n"), "bad.inp:11:13: *PART: part m defined twice; first at bad.inp:1:1"),
        (
            "*PART, NAME=A\n*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=B31\n1, 1, 2\n*END PART\n*ASSEMBLY\n\
             *INSTANCE, NAME=A-1, PART=A\n*END INSTANCE\n*END ASSEMBLY\n"
                .to_string(),
            "bad.inp:5:7: element A-1.1: node 2 is not defined in part A (instance A-1)",
        ),
        (
            "*PART, NAME=A\n*NSET, NSET=S, INSTANCE=A-1\n".to_string(),
            "bad.inp:2:25: *NSET: INSTANCE= names an instance of the assembly; inside part A (at bad.inp:1:1) \
             the members are the part's own",
        ),
    ];
    for (deck, want) in cases {
        assert_eq!(err(&deck), want, "deck:\n{deck}");
    }
}

#[test]
fn a_rotated_instance_refuses_part_springs_and_anisotropic_rotary_inertia() {
    let part = |extra: &str| {
        format!(
            "*PART, NAME=P\n*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n*ELEMENT, TYPE=B31, ELSET=E\n1, 1, 2\n\
             *ELEMENT, TYPE=MASS, ELSET=PM\n5, 2\n*ELEMENT, TYPE=SPRING1, ELSET=K\n6, 2\n\
             *BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=CIRC\n0.05\n0, 0, 1\n*MASS, ELSET=PM\n1.\n\
             {extra}*END PART\n*ASSEMBLY\n*INSTANCE, NAME=P-1, PART=P\n0, 0, 0\n0, 0, 0, 0, 0, 1, 30\n\
             *END INSTANCE\n*END ASSEMBLY\n{MATERIAL}"
        )
    };
    assert_eq!(
        err(&part("*SPRING, ELSET=K\n2\n1e6\n*ROTARY INERTIA, ELSET=PM\n1, 1, 1\n")),
        "bad.inp:16:1: *SPRING: instance P-1 is rotated: a spring of part P acting on given DOFs is not read \
         there (its directions would be ambiguous); define it at assembly level"
    );
    assert_eq!(
        err(&part("*SPRING, ELSET=K\n2\n1e6\n*ROTARY INERTIA, ELSET=PM\n1, 2, 1\n")),
        "bad.inp:19:1: *ROTARY INERTIA: instance P-1 is rotated: a rotary inertia of part P other than I11 = \
         I22 = I33 with no products is not read there (its axes would be ambiguous); define it at assembly \
         level"
    );
}

#[test]
fn a_part_without_instance_is_not_in_the_model_and_says_so() {
    let deck = format!(
        "{M5}*PART, NAME=Unused\n*NODE\n1, 5, 5, 5\n*END PART\n*ASSEMBLY\n*INSTANCE, NAME=M-1, PART=M\n\
         *END INSTANCE\n*END ASSEMBLY\n{MATERIAL}*BOUNDARY\nM-1.1, 1, 6\n"
    );
    let m = model(&deck);
    assert_eq!(m.nodes.len(), 2);
    let w: Vec<String> = m.warnings.iter().map(ToString::to_string).collect();
    assert!(
        w.contains(
            &"p.inp:11:1: warning: part Unused: has no *INSTANCE: it is not in the model (as in Abaqus)"
                .to_string()
        ),
        "{w:?}"
    );
}
