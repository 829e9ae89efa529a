//! `*TRANSFORM, NSET=, TYPE=R|C` (issue #17 item 3): local node axes (CalculiX's
//! `transformatrix.f`). Supports in local axes equal the same model with the equivalent
//! `*EQUATION`s written in global axes; a ring supported in cylindrical axes against the
//! ring's closed forms; every refusal with its exact message.

use crate::common::modal;
use deckspec::input::parse_inp_str;
use deckspec::model::Model;
use deckspec::modes::{ModalOptions, analyse};
use std::fmt::Write as _;

fn model(text: &str) -> Model {
    parse_inp_str(text, "tr.inp").unwrap_or_else(|e| panic!("{e}"))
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

fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|c| c / l)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// CalculiX's rectangular axes from the data line's a and b: x along a, y in the a–b plane.
fn rect_axes(a: [f64; 3], b: [f64; 3]) -> [[f64; 3]; 3] {
    let x = unit(a);
    let d = dot(b, x);
    let y = unit([b[0] - d * x[0], b[1] - d * x[1], b[2] - d * x[2]]);
    [x, y, cross(x, y)]
}

const A: [f64; 3] = [1.0, 2.0, 0.5];
const B: [f64; 3] = [-1.0, 0.3, 2.0];

/// A bent 3D cantilever (B31 PIPE), clamped at node 1; nodes 3, 5 and 7 carry the
/// constraints `extra` gives.
fn frame(extra: &str) -> String {
    let mut s = String::from("*NODE\n");
    for k in 0..=8 {
        let t = k as f64 * 0.25;
        writeln!(s, "{}, {}, {}, {}", k + 1, t, 0.3 * t * t, 0.1 * t).expect("write to a String");
    }
    s.push_str("*ELEMENT, TYPE=B31, ELSET=BEAMS\n");
    for k in 1..=8 {
        writeln!(s, "{k}, {k}, {}", k + 1).expect("write to a String");
    }
    s.push_str(
        "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
         *BEAM SECTION, ELSET=BEAMS, MATERIAL=STEEL, SECTION=PIPE\n0.05, 0.005\n0, 0, 1\n\
         *BOUNDARY\n1, ENCASTRE\n",
    );
    s.push_str(extra);
    s
}

/// The local model: node 3 supported in local 2; node 5 in local 1, 3 and 4 (a rotation);
/// node 7's local 1 tied to 0.5 × node 9's global uz by an `*EQUATION`.
fn local_constraints() -> String {
    format!(
        "*NSET, NSET=LOC\n3, 5, 7\n*TRANSFORM, NSET=LOC\n{}, {}, {}, {}, {}, {}\n\
         *BOUNDARY\n3, 2\n5, 1\n5, 3, 4\n*EQUATION\n2\n7, 1, 1.0, 9, 3, -0.5\n",
        A[0], A[1], A[2], B[0], B[1], B[2]
    )
}

/// The same constraints written by hand in global axes: each local support e·u = 0 as an
/// equation; node 5's two translation constraints in echelon form (the second without the
/// first's dependent ux, so that no cycle arises).
fn global_constraints() -> String {
    let e = rect_axes(A, B);
    let mut s = String::from("*EQUATION\n");
    let eq = |s: &mut String, node: u32, first: u32, c: [f64; 3]| {
        let terms: Vec<String> = (0..3)
            .filter(|&j| c[j] != 0.0)
            .map(|j| format!("{node}, {}, {:.17e}", first + j as u32, c[j]))
            .collect();
        writeln!(s, "{}\n{}", terms.len(), terms.join(", ")).expect("write to a String");
    };
    eq(&mut s, 3, 1, e[1]);
    eq(&mut s, 5, 1, e[0]);
    // e3 − (e3x/e1x) e1: no ux term.
    let f = e[2][0] / e[0][0];
    let r = [0.0, e[2][1] - f * e[0][1], e[2][2] - f * e[0][2]];
    let terms = format!("5, 2, {:.17e}, 5, 3, {:.17e}", r[1], r[2]);
    writeln!(s, "2\n{terms}").expect("write to a String");
    eq(&mut s, 5, 4, e[0]);
    let c = e[0];
    writeln!(s, "4\n7, 1, {:.17e}, 7, 2, {:.17e}, 7, 3, {:.17e}, 9, 3, -0.5", c[0], c[1], c[2])
        .expect("write to a String");
    s
}

#[test]
fn rectangular_local_supports_equal_the_global_equations() {
    let a = modal(&model(&frame(&local_constraints())), 8);
    let b = modal(&model(&frame(&global_constraints())), 8);
    // Both eliminate the same constraint subspace exactly (other dependent DOFs, other
    // elimination order): only round-off separates them, far under 1e-8 relative.
    let mut worst = 0.0_f64;
    for j in 0..8 {
        let (x, y) = (a.modes.lambda[j], b.modes.lambda[j]);
        worst = worst.max((x - y).abs() / y);
    }
    eprintln!("local vs global equations: worst relative difference in λ {worst:e}");
    assert!(worst < 1e-8, "worst relative difference in λ {worst:e}");
    // Control: the same supports read in global axes give other modes.
    let global_read = local_constraints().replace("*TRANSFORM, NSET=LOC\n1, 2, 0.5, -1, 0.3, 2\n", "");
    assert_ne!(global_read, local_constraints());
    let c = modal(&model(&frame(&global_read)), 8);
    let off =
        (0..8).map(|j| (c.modes.lambda[j] - b.modes.lambda[j]).abs() / b.modes.lambda[j]).fold(0.0, f64::max);
    eprintln!("read in global axes instead: {off:e}");
    assert!(off > 1e-3, "the transform must matter: {off:e}");
}

/// A circular ring (radius R, in the x-y plane) of `n` straight B31 (RECT b × h), every
/// node given cylindrical axes about z, supported in the local DOFs `dofs`.
fn ring(n: usize, h: f64, dofs: &str) -> String {
    let r = 1.0;
    let mut s = String::from("*NODE, NSET=RING\n");
    for k in 0..n {
        let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        writeln!(s, "{}, {:.17e}, {:.17e}, 0", k + 1, r * t.cos(), r * t.sin()).expect("write to a String");
    }
    s.push_str("*ELEMENT, TYPE=B31, ELSET=R\n");
    for k in 0..n {
        writeln!(s, "{}, {}, {}", k + 1, k + 1, (k + 1) % n + 1).expect("write to a String");
    }
    write!(
        s,
        "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
         *BEAM SECTION, ELSET=R, MATERIAL=STEEL, SECTION=RECT\n{h}, {h}\n0, 0, 1\n\
         *TRANSFORM, NSET=RING, TYPE=C\n0, 0, 0, 0, 0, 1\n*BOUNDARY\n{dofs}"
    )
    .expect("write to a String");
    s
}

#[test]
fn ring_supported_radially_keeps_its_rotation_and_has_the_tangential_closed_form() {
    // Radial (1), axial (3) and the out-of-plane rotations (4 radial, 5 tangential) held:
    // only u_θ(θ) and the in-plane rotation remain. The rigid rotation about the axis is
    // free (one zero mode). With u_r = 0 the strain is u_θ'/R and the curvature change
    // u_θ'/R² (Love), the rotation ψ = u_θ/R, so u_θ = cos nθ gives
    // ω² = n² (EA/R² + EI/R⁴) / (ρA R² (1 + I/(A R²))) · R² = n² E/(ρ R²) exactly, whether
    // or not the beam's rotary inertia is in the mass (without it: × (1 + I/(AR²)),
    // I/(AR²) = 8.3e-6 here). Each n is a pair (cos, sin).
    let n = 96;
    let m = model(&ring(n, 0.01, "RING, 1\nRING, 3, 5\n"));
    let a = modal(&m, 7);
    assert_eq!(a.modes.rigid, 1, "one zero mode: the rotation about the axis");
    assert!(a.modes.lambda[0].abs() < 1e-6 * a.modes.lambda[1]);
    let c2 = 2.1e11 / 7850.0;
    for (j, order) in [(1, 1.0), (2, 1.0), (3, 2.0), (4, 2.0), (5, 3.0), (6, 3.0)] {
        let expected = order * order * c2;
        let rel = (a.modes.lambda[j] - expected).abs() / expected;
        // Discretisation: linear u_θ on 96 straight chords, consistent mass: the error of
        // a linear element in a wave of k·h = 2πn/96 is ≈ (kh)²/12 in λ = 3.57e-4·n²
        // (measured: 3.56e-4, 1.43e-3, 3.21e-3 for n = 1, 2, 3, the n² law); bound
        // 3e-4·n² + 1e-3.
        let bound = 3e-4 * order * order + 1e-3;
        eprintln!("radially held ring, mode {j} (n = {order}): relative error {rel:e}");
        assert!(
            rel < bound,
            "mode {j} (n = {order}): λ {} vs {expected}: {rel:e} > {bound:e}",
            a.modes.lambda[j]
        );
    }
}

#[test]
fn ring_supported_tangentially_has_the_breathing_closed_form() {
    // Tangential (2), axial (3), out-of-plane rotations (4, 5) held: only the radial motion
    // w(θ) and the in-plane rotation remain; no zero mode. The breathing mode w = const has
    // strain w/R and ω² = E/(ρR²) (Love's curvature change −w''/R² adds nothing; the
    // (w + w'')/R² of other ring theories adds I/(AR²) = 2.1e-4 relative for h = 0.05 m).
    // Its neighbour is the n = 1 pair w = cos θ, sin θ, nearly as low (0.07 % here): the
    // breathing mode is the one of the three lowest that is not one of a pair.
    let n = 96;
    let a = modal(&model(&ring(n, 0.05, "RING, 2, 5\n")), 3);
    assert_eq!(a.modes.rigid, 0);
    let l = &a.modes.lambda;
    let single =
        (0..3).filter(|&j| (0..3).all(|k| k == j || (l[j] - l[k]).abs() > 1e-9 * l[j])).collect::<Vec<_>>();
    assert_eq!(single.len(), 1, "one non-degenerate mode among {l:?}");
    let expected = 2.1e11 / 7850.0;
    let rel = (l[single[0]] - expected).abs() / expected;
    // Measured 3.6e-4 (96 chords); bound 2e-3: the chord polygon's breathing mass and the
    // ring theories' 2.1e-4 spread, with margin.
    eprintln!("breathing mode: relative error {rel:e}");
    assert!(rel < 2e-3, "breathing λ {} vs {expected}: {rel:e}", l[single[0]]);
}

#[test]
fn preload_loads_in_local_axes_become_global_components() {
    // The tip's force along local 1 becomes its three global components; node 5's local
    // axes (x' = y, y' = −x, z' = z) lie along global ones, so its prescribed local 1 and 2
    // become uy = 0.001 and ux = −0.002, held by plain supports.
    let deck = frame(&format!(
        "*NSET, NSET=TIP\n9\n*TRANSFORM, NSET=TIP\n{}, {}, {}, {}, {}, {}\n\
         *NSET, NSET=N5\n5\n*TRANSFORM, NSET=N5, TYPE=R\n0, 1, 0, -1, 0, 0\n\
         *STEP\n*STATIC\n*CLOAD\n9, 1, 1000.\n*BOUNDARY\n5, 1, 1, 0.001\n5, 2, 2, 0.002\n*END STEP\n\
         *STEP, PERTURBATION\n*FREQUENCY\n3\n*END STEP\n",
        A[0], A[1], A[2], B[0], B[1], B[2]
    ));
    let m = model(&deck);
    let case = m.preload.as_ref().expect("a preload");
    let e = rect_axes(A, B);
    assert_eq!(case.nodal.len(), 3);
    for (j, l) in case.nodal.iter().enumerate() {
        assert_eq!((l.node, l.dof.index()), (8, j));
        assert!((l.value - 1000.0 * e[0][j]).abs() < 1e-12 * 1000.0, "{j}: {}", l.value);
    }
    let p: Vec<(usize, usize, f64)> =
        case.prescribed.iter().map(|p| (p.node, p.dof.index(), p.value)).collect();
    assert_eq!(p, vec![(4, 1, 0.001), (4, 0, -0.002)]);
    let s = m.supports.iter().find(|s| s.node == 4).expect("node 5 supported");
    assert_eq!(s.dofs.iter().map(|d| d.index()).collect::<Vec<_>>(), vec![0, 1]);
    assert!(m.equations.iter().all(|q| q.terms.iter().all(|t| t.0 != 4)));
    // The warning says the outputs stay global.
    assert!(m.warnings.iter().any(|w| w.to_string().contains("node set TIP (1 node) has local axes")));
}

fn refused(extra: &str) -> String {
    err(&frame(extra))
}

#[test]
fn transform_refusals_have_exact_messages() {
    let line = "1, 2, 0.5, -1, 0.3, 2";
    let cases: Vec<(String, &str)> = vec![
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORM, NSET=S, TYPE=S\n{line}\n"),
            "bad.inp:32:26: *TRANSFORM: TYPE=S is not supported (read: R, rectangular; C, cylindrical)",
        ),
        (
            "*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n".into(),
            "bad.inp:32:1: *TRANSFORM: missing data line (the coordinates of the points a and b)",
        ),
        (
            "*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n1, 2, 0.5, -1, 0.3\n".into(),
            "bad.inp:33:1: *TRANSFORM: the data line gives 5 of the 6 coordinates of the points a and b",
        ),
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n{line}\n1, 0, 0, 0, 1, 0\n"),
            "bad.inp:34:1: *TRANSFORM: unexpected data line: *TRANSFORM takes 1 data line",
        ),
        (
            "*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n1, 2, 0, 2, 4, 0\n".into(),
            "bad.inp:33:1: *TRANSFORM: the point a is the origin, or b lies on the line \
             through the origin and a: they do not define a local x axis and an x-y plane",
        ),
        (
            "*NSET, NSET=S\n3\n*TRANSFORM, NSET=S, TYPE=C\n1, 1, 1, 1, 1, 1\n".into(),
            "bad.inp:33:1: *TRANSFORM: TYPE=C: the points a and b coincide, so they do not \
             define the cylinder's axis",
        ),
        (
            "*NSET, NSET=S\n1\n*TRANSFORM, NSET=S, TYPE=C\n0, 0, 0, 1, 0, 0\n".into(),
            "bad.inp:33:1: node 1: lies on the axis of the cylindrical *TRANSFORM: its radial \
             direction is not defined (take it out of the set, or give it a rectangular \
             *TRANSFORM)",
        ),
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n{line}\n*TRANSFORM, NSET=S\n{line}\n"),
            "bad.inp:34:1: node 3: has a second *TRANSFORM (the first at bad.inp:32:1); give \
             each node one",
        ),
        (
            format!("*TRANSFORM, NSET=NOPE\n{line}\n"),
            "bad.inp:30:18: *TRANSFORM: node set NOPE is not defined",
        ),
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORM, NSET=S, SYSTEM=R\n{line}\n"),
            "bad.inp:32:21: *TRANSFORM: parameter SYSTEM is not read by deckspec; it is \
             refused, as ignoring it could change the results",
        ),
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORMF, NSET=S\n{line}\n"),
            "bad.inp:32:1: *TRANSFORMF: not supported yet; ignoring it would change the results",
        ),
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n{line}\n*RIGID BODY, NSET=S, REF NODE=4\n"),
            "bad.inp:34:1: *RIGID BODY: node 3 has local axes (*TRANSFORM at bad.inp:32:1), \
             which *RIGID BODY does not read in deckspec; only *BOUNDARY, *EQUATION and the \
             preload's *CLOAD and *BOUNDARY act in local axes",
        ),
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n{line}\n*MPC\nBEAM, 4, 3\n"),
            "bad.inp:35:1: *MPC BEAM: node 3 has local axes (*TRANSFORM at bad.inp:32:1), \
             which *MPC BEAM does not read in deckspec; only *BOUNDARY, *EQUATION and the \
             preload's *CLOAD and *BOUNDARY act in local axes",
        ),
        (
            format!("*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n{line}\n*EQUATION\n2\n3, 1, 1.0, 3, 1, -1.0\n"),
            "bad.inp:35:1: *EQUATION: the terms of the first node (node 3) cancel in global \
             axes: it has no DOF left to eliminate",
        ),
        (
            format!(
                "*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n{line}\n*ELEMENT, TYPE=SPRING1, ELSET=SP\n20, 3\n\
                 *SPRING, ELSET=SP\n1\n1000.\n"
            ),
            "bad.inp:35:1: element 20: node 3 has local axes (*TRANSFORM at bad.inp:32:1), \
             which a SPRING1 element (a spring on given DOFs) does not read in deckspec; only \
             *BOUNDARY, *EQUATION and the preload's *CLOAD and *BOUNDARY act in local axes",
        ),
        (
            format!(
                "*NSET, NSET=S\n3\n*TRANSFORM, NSET=S\n{line}\n*STEP\n*STATIC\n*BOUNDARY\n3, 1, 1, 0.001\n\
                 *END STEP\n*STEP, PERTURBATION\n*FREQUENCY\n3\n*END STEP\n"
            ),
            "bad.inp:37:10: *BOUNDARY: node 3: a non-zero prescribed value in local direction \
             1 of its *TRANSFORM (at bad.inp:32:1) is not supported: that direction is along \
             no global axis, and deckspec's prescribed displacements hold one global DOF; \
             write the value in global axes or give the node axes along this direction",
        ),
    ];
    for (extra, want) in &cases {
        let got = refused(extra);
        assert_eq!(&got, want, "for\n{extra}");
    }
}
