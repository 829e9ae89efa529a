//! SPRINGA (issue #18 item 3): the axial spring's matrix, a mass on skew springs against
//! the closed form, and its errors through a model.

use crate::common::{max_abs, rigid_modes, sym_eigenvalues};
use crate::fe_build::{Builder, frequencies, loc};
use deckspec::element::element_matrices;
use deckspec::model::{Dof, ElementType, Property};
use std::f64::consts::PI;

#[test]
fn springa_matrix_acts_along_the_line_only() {
    // K = k [[t tᵀ, −t tᵀ], [−t tᵀ, t tᵀ]] on the translations: rank one, rigid motions
    // (translations and small rotations about any point) free of force; exact entries.
    let (p1, p2) = ([0.3, -0.2, 0.5], [1.3, 1.8, -1.5]);
    let mut b = Builder::new(2e11, 0.3, 7850.0);
    let s = b.property(Property::AxialSpring { stiffness: 4.5e6, loc: loc(7) });
    let (n1, n2) = (b.node(p1), b.node(p2));
    b.element(ElementType::SpringA, &[n1, n2], s);
    let em = element_matrices(&b.model, 0).expect("valid");
    let t = [1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0]; // (1, 2, −2)/3
    for a in 0..3 {
        for c in 0..3 {
            let v = 4.5e6 * t[a] * t[c];
            for (r, col, sign) in [(a, c, 1.0), (6 + a, 6 + c, 1.0), (a, 6 + c, -1.0), (6 + a, c, -1.0)] {
                assert!((em.k[(r, col)] - sign * v).abs() <= 1e-9 * 4.5e6, "K[{r}, {col}]");
            }
        }
    }
    for r in 0..12 {
        for c in 0..12 {
            if r % 6 >= 3 || c % 6 >= 3 {
                assert_eq!(em.k[(r, c)], 0.0, "rotations untouched");
            }
        }
    }
    let kmax = max_abs(&em.k);
    for r in rigid_modes(&[p1, p2], [0.1, 0.2, 0.3]) {
        assert!((&em.k * &r).amax() <= 1e-12 * kmax * r.amax());
    }
    let ev = sym_eigenvalues(&em.k);
    assert_eq!(ev.iter().filter(|v| v.abs() > 1e-9 * kmax).count(), 1, "rank one");
    assert!((ev[11] - 2.0 * 4.5e6).abs() < 1e-6 * 4.5e6, "the one eigenvalue is 2k");
    assert_eq!(em.m, nalgebra::DMatrix::zeros(12, 12), "no mass");
}

#[test]
fn mass_on_skew_springs_has_the_closed_form_frequencies() {
    // A 250 kg point mass held by three SPRINGAs from fixed points along (1, 1, 0)/√2,
    // (1, −1, 0)/√2 and z, k = 1e6, 4e6, 9e6 N/m: the modes are along the springs with
    // f = √(k/m)/2π exactly (the three directions are orthogonal). Relative 1e-9: the dense
    // eigen solve's round-off.
    let m = 250.0;
    let ks = [1e6, 4e6, 9e6];
    let dirs = [[1.0, 1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut b = Builder::new(2e11, 0.3, 7850.0);
    let centre = b.node([0.5, 0.2, 0.1]);
    let mass = b.property(Property::Mass { mass: m, rotary: None, loc: loc(8) });
    b.element(ElementType::Mass, &[centre], mass);
    for (k, d) in ks.iter().zip(dirs) {
        let n = b.node([0.5 - 1.3 * d[0], 0.2 - 1.3 * d[1], 0.1 - 1.3 * d[2]]);
        b.support(n, &Dof::ALL);
        let p = b.property(Property::AxialSpring { stiffness: *k, loc: loc(9) });
        b.element(ElementType::SpringA, &[n, centre], p);
    }
    let f = frequencies(&b.model, 3);
    for (got, k) in f.iter().zip(ks) {
        let want = (k / m).sqrt() / (2.0 * PI);
        assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
    }
}

#[test]
fn springa_errors_through_a_model() {
    let run = |p2: [f64; 3], prop: Property| -> String {
        let mut b = Builder::new(2e11, 0.3, 7850.0);
        let s = b.property(prop);
        let (n1, n2) = (b.node([1.0, 2.0, 3.0]), b.node(p2));
        b.node([11.0, 2.0, 3.0]); // model size 10 m
        b.element(ElementType::SpringA, &[n1, n2], s);
        element_matrices(&b.model, 0).expect_err("must fail").to_string()
    };
    let spring = |k: f64| Property::AxialSpring { stiffness: k, loc: loc(7) };
    assert_eq!(
        run([1.0, 2.0, 3.0], spring(1e5)),
        "model.inp:1001:1: element 1: zero-length element: end nodes 1 and 2 coincide (length 0e0 m, \
         tolerance 1e-8 m = 1e-9 × model size)"
    );
    assert_eq!(
        run([2.0, 2.0, 3.0], spring(-1.0)),
        "model.inp:7:1: spring of element 1: spring stiffness = -1 must be finite and ≥ 0"
    );
    assert_eq!(
        run(
            [2.0, 2.0, 3.0],
            Property::Shell {
                material: 0,
                thickness: 0.01,
                offset: 0.0,
                nodal_thickness: false,
                loc: loc(7)
            }
        ),
        "model.inp:1001:1: element 1: SPRINGA needs a *SPRING, but its property is a *SHELL SECTION"
    );
}
