//! Element matrices: symmetry, rigid-body modes, total mass, invariance under rotation,
//! closed-form single-element checks, section properties, bad-input messages, and the
//! verification problems A1–A3 on a small dense assembly of the element matrices.

use std::f64::consts::PI;
use std::sync::Arc;

use deckspec::element::section::{
    SectionProps, cowper_hollow_circle, cowper_rect, rect_torsion, section_props,
};
use deckspec::element::{element_matrices, element_warnings};
use deckspec::model::{
    Dof, Element, ElementId, ElementType, MassFormulation, Material, Model, Node, NodeId, Property,
    SectionShape, SourceLoc,
};
use nalgebra::{DMatrix, DVector, Rotation3, SymmetricEigen, Vector3};
use proptest::prelude::*;

const E: f64 = 210e9;
const NU: f64 = 0.3;
const RHO: f64 = 7850.0;

fn loc(line: usize) -> SourceLoc {
    SourceLoc::new(&Arc::from("deck.inp"), line, 1)
}

fn steel() -> Material {
    Material { name: "STEEL".into(), young: Some(E), poisson: Some(NU), density: Some(RHO), loc: loc(5) }
}

fn node(id: u64, xyz: [f64; 3]) -> Node {
    Node { id: NodeId(id), xyz, loc: loc(id as usize) }
}

/// A model with the given nodes, one property, and one element (id 7) on all the nodes.
fn one_element(kind: ElementType, xyz: &[[f64; 3]], prop: Property, prestress: Option<f64>) -> Model {
    Model {
        nodes: xyz.iter().enumerate().map(|(i, p)| node(i as u64 + 1, *p)).collect(),
        elements: vec![Element {
            id: ElementId(7),
            kind,
            nodes: (0..xyz.len()).collect(),
            property: Some(0),
            prestress,
            loc: loc(20),
        }],
        materials: vec![steel()],
        properties: vec![prop],
        ..Model::default()
    }
}

fn beam_prop(shape: SectionShape, n1: [f64; 3]) -> Property {
    Property::Beam { material: 0, shape, n1, loc: loc(9) }
}

fn shapes() -> Vec<SectionShape> {
    vec![
        SectionShape::Rect { a: 0.1, b: 0.2 },
        SectionShape::Circ { r: 0.05 },
        SectionShape::Pipe { r: 0.1, t: 0.01 },
        // Unequal walls: centroid off the origin and I12 ≠ 0 (principal-axis turn + offset).
        SectionShape::Box { a: 0.3, b: 0.2, t: [0.01, 0.02, 0.015, 0.012] },
        // Origin 0.1 m above the bottom face, unequal flanges: offset centroid.
        SectionShape::I { l: 0.1, h: 0.3, b1: 0.15, b2: 0.1, t1: 0.012, t2: 0.01, t3: 0.008 },
        SectionShape::General { area: 0.01, i11: 2e-5, i12: 5e-6, i22: 1e-5, j: 1e-5 },
    ]
}

const P1: [f64; 3] = [1.0, -0.5, 2.0];
const P2: [f64; 3] = [2.3, 1.1, 0.4];
const N1: [f64; 3] = [0.3, 0.9, -0.2];

fn rel_asym(a: &DMatrix<f64>) -> f64 {
    (a - a.transpose()).norm() / a.norm()
}

/// Nodal vector of a rigid motion: translation `a` plus small rotation `theta` about `p`.
fn rigid(xyz: &[[f64; 3]], a: [f64; 3], theta: [f64; 3], p: [f64; 3]) -> DVector<f64> {
    let (a, th, p) = (Vector3::from(a), Vector3::from(theta), Vector3::from(p));
    let mut u = DVector::zeros(6 * xyz.len());
    for (i, x) in xyz.iter().enumerate() {
        let d = a + th.cross(&(Vector3::from(*x) - p));
        for k in 0..3 {
            u[6 * i + k] = d[k];
            u[6 * i + 3 + k] = th[k];
        }
    }
    u
}

fn unit(k: usize) -> [f64; 3] {
    let mut v = [0.0; 3];
    v[k] = 1.0;
    v
}

fn with_mass(mut model: Model, f: MassFormulation) -> Model {
    model.mass_formulation = f;
    model
}

/// Beam elements of both theories, every shape and both mass formulations at a skew
/// orientation: K and M symmetric to 1e-12 (they are symmetrised, so rounding only);
/// K u = 0 for the six rigid motions about an arbitrary point (‖Ku‖ ≤ 1e-11 ‖K‖‖u‖: the
/// products of O(1) rotations and offsets leave rounding of a few ulps of ‖K‖); and the
/// rigid translations carry the total mass ρAL.
#[test]
fn beams_symmetric_rigid_body_free_and_carry_total_mass() {
    for kind in [ElementType::B31, ElementType::B33] {
        for shape in shapes() {
            for f in [MassFormulation::Consistent, MassFormulation::Lumped] {
                let model = with_mass(one_element(kind, &[P1, P2], beam_prop(shape.clone(), N1), None), f);
                let em = element_matrices(&model, 0).expect("valid beam");
                let what = format!("{kind:?} {shape:?} {f:?}");
                assert!(rel_asym(&em.k) <= 1e-12 && rel_asym(&em.m) <= 1e-12, "{what}");
                for k in 0..3 {
                    for u in [
                        rigid(&[P1, P2], unit(k), [0.0; 3], [0.0; 3]),
                        rigid(&[P1, P2], [0.0; 3], unit(k), [5.0, -3.0, 2.0]),
                    ] {
                        let r = (&em.k * &u).norm() / (em.k.norm() * u.norm());
                        assert!(r <= 1e-11, "{what}: rigid mode residual {r:e}");
                    }
                }
                let area = section_props(&shape, NU).expect("valid").area;
                let length = (Vector3::from(P2) - Vector3::from(P1)).norm();
                for k in 0..3 {
                    let u = rigid(&[P1, P2], unit(k), [0.0; 3], [0.0; 3]);
                    let mass = u.dot(&(&em.m * &u));
                    // Sum of products of O(1) entries: rounding only.
                    assert!((mass / (RHO * area * length) - 1.0).abs() <= 1e-12, "{what}: mass {mass}");
                }
                // M positive semidefinite (lumped B33 leaves bending rotations massless).
                let min_eig = SymmetricEigen::new(em.m.clone()).eigenvalues.min();
                assert!(min_eig >= -1e-12 * em.m.norm(), "{what}: M eigenvalue {min_eig:e}");
            }
        }
    }
}

/// Consistent beam mass: a rigid rotation about the beam axis through the centroid (a
/// doubly symmetric section) carries ρ·Ip·L, the torsional inertia (not ρ·J).
#[test]
fn beam_torsional_inertia_is_polar_moment() {
    let shape = SectionShape::Rect { a: 0.1, b: 0.3 };
    let model = one_element(ElementType::B33, &[P1, P2], beam_prop(shape.clone(), N1), None);
    let em = element_matrices(&model, 0).expect("valid");
    let t = (Vector3::from(P2) - Vector3::from(P1)).normalize();
    let u = rigid(&[P1, P2], [0.0; 3], t.into(), P1);
    let sec = section_props(&shape, NU).expect("valid");
    let length = (Vector3::from(P2) - Vector3::from(P1)).norm();
    let ip = 0.1 * 0.3 * (0.1f64.powi(2) + 0.3f64.powi(2)) / 12.0;
    assert!((sec.polar_ip / ip - 1.0).abs() < 1e-14);
    let got = u.dot(&(&em.m * &u));
    assert!((got / (RHO * ip * length) - 1.0).abs() < 1e-12, "{got}");
}

fn truss_model(tension: f64, cable: bool, area: f64) -> Model {
    one_element(
        ElementType::T3D2,
        &[P1, P2],
        Property::Truss { material: 0, area, cable, loc: loc(9) },
        Some(tension / area),
    )
}

/// Trusses and cables: symmetric; translations and the rotation about the axis are exactly
/// zero-energy; a small rotation θ⊥ perpendicular to the axis gives uᵀKu = T L |θ⊥|² (the
/// geometric stiffness is not invariant under a linearised rotation, see truss.rs), and 0
/// without pretension; rotational DOFs have empty rows; total mass ρAL in every direction.
#[test]
fn truss_and_cable_rigid_modes_and_mass() {
    let area = 4e-4;
    let length = (Vector3::from(P2) - Vector3::from(P1)).norm();
    let t = (Vector3::from(P2) - Vector3::from(P1)) / length;
    for (tension, cable) in [(0.0, false), (5e4, false), (5e4, true), (-2e3, false)] {
        for f in [MassFormulation::Consistent, MassFormulation::Lumped] {
            let em = element_matrices(&with_mass(truss_model(tension, cable, area), f), 0).expect("valid");
            assert!(rel_asym(&em.k) <= 1e-12 && rel_asym(&em.m) <= 1e-12);
            let scale = em.k.norm();
            for k in 0..3 {
                let u = rigid(&[P1, P2], unit(k), [0.0; 3], [0.0; 3]);
                assert!((&em.k * &u).norm() <= 1e-12 * scale * u.norm());
                let mass = u.dot(&(&em.m * &u));
                assert!((mass / (RHO * area * length) - 1.0).abs() < 1e-12);
            }
            let u = rigid(&[P1, P2], [0.0; 3], t.into(), [5.0, -3.0, 2.0]);
            assert!((&em.k * &u).norm() <= 1e-12 * scale * u.norm());
            let theta = Vector3::new(0.2, -0.7, 0.4);
            let perp = theta - t * theta.dot(&t);
            let u = rigid(&[P1, P2], [0.0; 3], theta.into(), [5.0, -3.0, 2.0]);
            let energy = u.dot(&(&em.k * &u));
            let expect = tension * length * perp.norm_squared();
            // Cancellation of the large EA/L part leaves rounding of order 1e-15·EA·L|θ|².
            assert!((energy - expect).abs() <= 1e-9 * (E * area * length).max(1.0), "{energy} vs {expect}");
            for i in [3, 4, 5, 9, 10, 11] {
                assert!(em.k.row(i).iter().chain(em.m.row(i).iter()).all(|&v| v == 0.0));
            }
        }
    }
    // Lateral stiffness of the pretensioned wire: T/L.
    let em = element_matrices(&truss_model(5e4, true, area), 0).expect("valid");
    let n = Vector3::new(1.0, 0.0, 0.0).cross(&t).normalize();
    let mut u = DVector::zeros(12);
    for k in 0..3 {
        u[6 + k] = n[k];
    }
    assert!((u.dot(&(&em.k * &u)) / (5e4 / length) - 1.0).abs() < 1e-9);
    // Axial stiffness EA/L (+ nothing from T along the axis).
    for k in 0..3 {
        u[6 + k] = t[k];
    }
    assert!((u.dot(&(&em.k * &u)) / (E * area / length) - 1.0).abs() < 1e-12);
}

#[test]
fn compressive_truss_is_allowed_with_a_warning() {
    let model = truss_model(-2e3, false, 4e-4);
    assert!(element_matrices(&model, 0).is_ok());
    let w = element_warnings(&model, 0);
    assert_eq!(w.len(), 1);
    assert_eq!(
        w[0].to_string(),
        "deck.inp:20:1: warning: element 7: compressive prestress (T = -2000 N) gives a negative \
         lateral geometric stiffness T/L; the matrices are used as they are"
    );
    assert!(element_warnings(&truss_model(2e3, false, 4e-4), 0).is_empty());
}

#[test]
#[allow(clippy::float_cmp)] // entries are copied from the input: exact equality is the test
fn point_mass_and_springs() {
    let rot = [2.0, 3.0, 4.0, 0.5, -0.2, 0.1];
    let model = one_element(
        ElementType::Mass,
        &[P1],
        Property::Mass { mass: 250.0, rotary: Some(rot), loc: loc(9) },
        None,
    );
    let em = element_matrices(&model, 0).expect("valid");
    assert_eq!(em.k, DMatrix::zeros(6, 6));
    assert!(rel_asym(&em.m) == 0.0);
    for k in 0..3 {
        let u = rigid(&[P1], unit(k), [0.0; 3], [0.0; 3]);
        assert_eq!(u.dot(&(&em.m * &u)), 250.0);
    }
    assert_eq!(em.m[(3, 4)], 0.5);
    assert_eq!(em.m[(5, 3)], -0.2);
    assert_eq!(em.m[(4, 5)], 0.1);

    let s1 = one_element(
        ElementType::Spring1,
        &[P1],
        Property::Spring { dof1: Dof::Uz, dof2: None, stiffness: 3e5, loc: loc(9) },
        None,
    );
    let em = element_matrices(&s1, 0).expect("valid");
    // to ground on uz: the single entry K[2][2] = k, nothing else (so symmetric)
    let mut want = DMatrix::zeros(6, 6);
    want[(2, 2)] = 3e5;
    assert_eq!(em.k, want);
    assert!(rel_asym(&em.k) == 0.0);
    assert_eq!(em.m, DMatrix::zeros(6, 6));

    let s2 = one_element(
        ElementType::Spring2,
        &[P1, P2],
        Property::Spring { dof1: Dof::Uy, dof2: Some(Dof::Uy), stiffness: 3e5, loc: loc(9) },
        None,
    );
    let em = element_matrices(&s2, 0).expect("valid");
    assert_eq!(rel_asym(&em.k), 0.0);
    // A same-DOF spring between two nodes: all translations are zero-energy (rotations of
    // separated nodes are not: a SPRING2 acts in fixed global directions).
    for k in 0..3 {
        let u = rigid(&[P1, P2], unit(k), [0.0; 3], [0.0; 3]);
        assert_eq!((&em.k * &u).norm(), 0.0);
    }
    assert_eq!((em.k[(1, 1)], em.k[(7, 7)], em.k[(1, 7)], em.k[(7, 1)]), (3e5, 3e5, -3e5, -3e5));
    let s2x = one_element(
        ElementType::Spring2,
        &[P1, P2],
        Property::Spring { dof1: Dof::Ux, dof2: Some(Dof::Rz), stiffness: 2.0, loc: loc(9) },
        None,
    );
    let em = element_matrices(&s2x, 0).expect("valid");
    assert_eq!((em.k[(0, 0)], em.k[(11, 11)], em.k[(0, 11)], em.k.sum()), (2.0, 2.0, -2.0, 0.0));
}

fn sorted_eigs(a: &DMatrix<f64>) -> Vec<f64> {
    let mut v: Vec<f64> = SymmetricEigen::new(a.clone()).eigenvalues.iter().copied().collect();
    v.sort_by(f64::total_cmp);
    v
}

fn assert_same_spectrum(a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str) {
    let (ea, eb) = (sorted_eigs(a), sorted_eigs(b));
    let scale = ea.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (x, y) in ea.iter().zip(&eb) {
        assert!((x - y).abs() <= 1e-9 * scale, "{what}: {x} vs {y}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    /// Eigenvalues of K and M do not depend on the element's orientation: rotate the nodes
    /// and n1 together by a random rotation; the spectra agree to 1e-9 of the largest
    /// eigenvalue (a 12 × 12 eigen solve is accurate to ~1e-14 of the norm).
    #[test]
    fn spectra_invariant_under_rotation(
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in -PI..PI,
        which in 0usize..9,
        lumped in any::<bool>(),
    ) {
        prop_assume!(Vector3::from(axis).norm() > 1e-3);
        let rot = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::from(axis)), angle);
        let turn = |p: [f64; 3]| -> [f64; 3] { (rot * Vector3::from(p)).into() };
        let shapes = shapes();
        let make = |p1: [f64; 3], p2: [f64; 3], n1: [f64; 3]| -> Model {
            let m = match which {
                0..=5 => one_element(ElementType::B31, &[p1, p2], beam_prop(shapes[which].clone(), n1), None),
                6 => one_element(ElementType::B33, &[p1, p2], beam_prop(shapes[0].clone(), n1), None),
                7 => one_element(ElementType::T3D2, &[p1, p2],
                    Property::Truss { material: 0, area: 4e-4, cable: true, loc: loc(9) }, Some(1e8)),
                _ => one_element(ElementType::T3D2, &[p1, p2],
                    Property::Truss { material: 0, area: 4e-4, cable: false, loc: loc(9) }, None),
            };
            with_mass(m, if lumped { MassFormulation::Lumped } else { MassFormulation::Consistent })
        };
        let a = element_matrices(&make(P1, P2, N1), 0).expect("valid");
        let b = element_matrices(&make(turn(P1), turn(P2), turn(N1)), 0).expect("valid");
        assert_same_spectrum(&a.k, &b.k, "K");
        assert_same_spectrum(&a.m, &b.m, "M");
        // Rigid translations stay free of strain energy in the turned element (the
        // pretensioned cable included; its rotations are not, see truss.rs).
        let xyz = [turn(P1), turn(P2)];
        for k in 0..3 {
            let u = rigid(&xyz, unit(k), [0.0; 3], [0.0; 3]);
            prop_assert!((&b.k * &u).norm() <= 1e-11 * b.k.norm() * u.norm());
            if which <= 6 {
                let u = rigid(&xyz, [0.0; 3], unit(k), [1.0, 2.0, -3.0]);
                prop_assert!((&b.k * &u).norm() <= 1e-11 * b.k.norm() * u.norm());
            }
        }
    }
}

/// Beam along x, n1 = y: local 1 = y, local 2 = z.
fn x_beam(kind: ElementType, length: f64, shape: SectionShape) -> Model {
    one_element(kind, &[[0.0; 3], [length, 0.0, 0.0]], beam_prop(shape, [0.0, 1.0, 0.0]), None)
}

/// Tip displacements of a one-element cantilever (node 1 clamped) under the load `f` (six
/// components at node 2).
fn tip(model: &Model, f: [f64; 6]) -> DVector<f64> {
    let em = element_matrices(model, 0).expect("valid");
    let k22 = em.k.view((6, 6), (6, 6)).into_owned();
    k22.lu().solve(&DVector::from_row_slice(&f)).expect("clamped cantilever is stable")
}

/// One element reproduces the cantilever exactly: tip deflection PL³/3EI (+ PL/(κGA) for
/// Timoshenko) in both bending planes, twist TL/(GJ), extension PL/(EA). The element is
/// exact for end loads, so only the 6 × 6 solve's rounding remains (condition ~ (L/h)² ·
/// EA/GJ ≈ 1e5 here): 1e-10 relative.
#[test]
fn single_element_cantilever_closed_forms() {
    let (a, b, l) = (0.1, 0.2, 1.5);
    let shape = SectionShape::Rect { a, b };
    let sec = section_props(&shape, NU).expect("valid");
    let g = E / (2.0 * (1.0 + NU));
    let (area, kappa) = (a * b, cowper_rect(NU));
    let (i_y_defl, i_z_defl) = (b * a.powi(3) / 12.0, a * b.powi(3) / 12.0); // I22, I11
    let p = 1e4;
    for kind in [ElementType::B33, ElementType::B31] {
        let shear = if kind == ElementType::B31 { p * l / (kappa * g * area) } else { 0.0 };
        let m = x_beam(kind, l, shape.clone());
        let close = |got: f64, want: f64| (got / want - 1.0).abs() < 1e-10;
        let u = tip(&m, [0.0, p, 0.0, 0.0, 0.0, 0.0]);
        assert!(close(u[1], p * l.powi(3) / (3.0 * E * i_y_defl) + shear), "{kind:?} y: {}", u[1]);
        assert!(close(u[5], p * l * l / (2.0 * E * i_y_defl)), "{kind:?} rz: {}", u[5]);
        let u = tip(&m, [0.0, 0.0, p, 0.0, 0.0, 0.0]);
        assert!(close(u[2], p * l.powi(3) / (3.0 * E * i_z_defl) + shear), "{kind:?} z: {}", u[2]);
        assert!(close(u[4], -p * l * l / (2.0 * E * i_z_defl)), "{kind:?} ry: {}", u[4]);
        let u = tip(&m, [p, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(close(u[0], p * l / (E * area)));
        let u = tip(&m, [0.0, 0.0, 0.0, p, 0.0, 0.0]);
        assert!(close(u[3], p * l / (g * sec.torsion_j)));
        // Tip moment about z: rotation ML/EI, deflection ML²/2EI (no shear term).
        let u = tip(&m, [0.0, 0.0, 0.0, 0.0, 0.0, p]);
        assert!(close(u[5], p * l / (E * i_y_defl)) && close(u[1], p * l * l / (2.0 * E * i_y_defl)));
    }
}

/// Timoshenko → Euler–Bernoulli with slenderness: the tip-deflection ratio is exactly
/// 1 + 3EI/(κGAL²), and the stiffness matrices converge like 1/L².
#[test]
fn timoshenko_tends_to_euler_bernoulli() {
    let shape = SectionShape::Rect { a: 0.1, b: 0.1 };
    let (area, i) = (0.01, 1e-4 / 12.0);
    let g = E / (2.0 * (1.0 + NU));
    let mut last = f64::INFINITY;
    for l in [0.5, 5.0, 50.0] {
        let t = tip(&x_beam(ElementType::B31, l, shape.clone()), [0.0, 1.0, 0.0, 0.0, 0.0, 0.0])[1];
        let eb = tip(&x_beam(ElementType::B33, l, shape.clone()), [0.0, 1.0, 0.0, 0.0, 0.0, 0.0])[1];
        let excess = t / eb - 1.0;
        let want = 3.0 * E * i / (cowper_rect(NU) * g * area * l * l);
        assert!((excess / want - 1.0).abs() < 1e-8, "L = {l}: {excess} vs {want}");
        let kt = element_matrices(&x_beam(ElementType::B31, l, shape.clone()), 0).expect("valid").k;
        let ke = element_matrices(&x_beam(ElementType::B33, l, shape.clone()), 0).expect("valid").k;
        // Compare the bending blocks (uy, rz), scaled so that entries are comparable.
        let idx = [1, 5, 7, 11];
        let sc = [1.0, 1.0 / l, 1.0, 1.0 / l];
        let diff = idx
            .iter()
            .enumerate()
            .flat_map(|(a, &r)| idx.iter().enumerate().map(move |(b, &c)| (a, r, b, c)))
            .map(|(a, r, b, c)| ((kt[(r, c)] - ke[(r, c)]) * sc[a] * sc[b]).abs())
            .fold(0.0, f64::max);
        let rel = diff / (ke[(1, 1)]);
        assert!(rel < last * 0.02, "L = {l}: {rel}");
        last = rel;
    }
    // The difference is of the order of the shear parameter Φ at the slenderest beam.
    let phi = 12.0 * E * i / (cowper_rect(NU) * g * area * 50.0 * 50.0);
    assert!(last < phi, "{last} vs Φ = {phi}");
}

/// A GENERAL section with I12 ≠ 0 equals the principal section turned about the axis.
#[test]
fn general_section_product_of_inertia_is_a_principal_turn() {
    let (i11, i22, i12): (f64, f64, f64) = (2e-5, 1e-5, 5e-6);
    let alpha = 0.5 * (2.0 * i12).atan2(i22 - i11);
    let (s, c) = alpha.sin_cos();
    let p11 = i11 * c * c + i22 * s * s - 2.0 * i12 * s * c;
    let p22 = i11 * s * s + i22 * c * c + 2.0 * i12 * s * c;
    let general = SectionShape::General { area: 0.01, i11, i12, i22, j: 1e-5 };
    let prin = SectionShape::General { area: 0.01, i11: p11, i12: 0.0, i22: p22, j: 1e-5 };
    // n1 of the turned frame, for a beam along x with n1 = y: (0, cos α, sin α).
    for kind in [ElementType::B31, ElementType::B33] {
        let a = element_matrices(&x_beam(kind, 2.0, general.clone()), 0).expect("valid");
        let b = element_matrices(
            &one_element(kind, &[[0.0; 3], [2.0, 0.0, 0.0]], beam_prop(prin.clone(), [0.0, c, s]), None),
            0,
        )
        .expect("valid");
        assert!((&a.k - &b.k).norm() <= 1e-12 * a.k.norm() && (&a.m - &b.m).norm() <= 1e-12 * a.m.norm());
    }
}

/// Section properties by brute-force integration over a grid of square cells (0.5 mm):
/// every dimension is a multiple of 1 mm, so each cell is wholly in or out and the
/// midpoint rule is exact for A and the centroid and within h²/12 per cell for second
/// moments (relative error ~1e-5 here).
fn grid_props(
    inside: impl Fn(f64, f64) -> bool,
    lo: [f64; 2],
    hi: [f64; 2],
) -> (f64, [f64; 2], f64, f64, f64) {
    let h = 5e-4;
    let (n1, n2) = (((hi[0] - lo[0]) / h).round() as usize, ((hi[1] - lo[1]) / h).round() as usize);
    let (mut a, mut s1, mut s2, mut s11, mut s22, mut s12) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n1 {
        let x = lo[0] + (i as f64 + 0.5) * h;
        for j in 0..n2 {
            let y = lo[1] + (j as f64 + 0.5) * h;
            if inside(x, y) {
                a += h * h;
                s1 += h * h * x;
                s2 += h * h * y;
                s11 += h * h * y * y + h.powi(4) / 12.0;
                s22 += h * h * x * x + h.powi(4) / 12.0;
                s12 += h * h * x * y;
            }
        }
    }
    let (c1, c2) = (s1 / a, s2 / a);
    (a, [c1, c2], s11 - a * c2 * c2, s22 - a * c1 * c1, s12 - a * c1 * c2)
}

fn assert_grid(p: &SectionProps, g: (f64, [f64; 2], f64, f64, f64)) {
    let (a, c, i11, i22, i12) = g;
    let scale = p.i11.max(p.i22);
    assert!((p.area / a - 1.0).abs() < 1e-9, "{} vs {a}", p.area);
    assert!(
        (p.centroid[0] - c[0]).abs() < 1e-9 && (p.centroid[1] - c[1]).abs() < 1e-9,
        "{:?} vs {c:?}",
        p.centroid
    );
    // The cell-inertia correction h⁴/12 makes the grid sums exact up to rounding.
    for (x, y) in [(p.i11, i11), (p.i22, i22), (p.i12, i12)] {
        assert!((x - y).abs() < 1e-9 * scale, "{x} vs {y}");
    }
}

#[test]
fn section_properties_closed_forms() {
    // RECT: Saint-Venant J = β·p·q³ against the table of Timoshenko & Goodier (§109),
    // given to 3 digits: tolerance half a unit of the last digit.
    for (ratio, beta) in [
        (1.0, 0.141),
        (1.5, 0.196),
        (2.0, 0.229),
        (2.5, 0.249),
        (3.0, 0.263),
        (4.0, 0.281),
        (5.0, 0.291),
        (10.0, 0.312),
    ] {
        let (p, q) = (0.05 * ratio, 0.05);
        let got = rect_torsion(q, p) / (p * q.powi(3));
        assert!((got - beta).abs() <= 5e-4, "p/q = {ratio}: {got}");
    }
    assert!((rect_torsion(1.0, 1e4) / (1e4 / 3.0) - 1.0).abs() < 1e-4); // thin strip → pq³/3
    let r = section_props(&SectionShape::Rect { a: 0.1, b: 0.2 }, NU).expect("valid");
    assert!(
        (r.i11 / (0.1 * 0.008 / 12.0) - 1.0).abs() < 1e-14
            && (r.i22 / (0.2 * 0.001 / 12.0) - 1.0).abs() < 1e-14
    );
    assert!((r.shear_area_1 / (0.02 * 13.0 / 15.3) - 1.0).abs() < 1e-14);
    assert_grid(&r, grid_props(|x, y| x.abs() < 0.05 && y.abs() < 0.1, [-0.05, -0.1], [0.05, 0.1]));

    let c = section_props(&SectionShape::Circ { r: 0.05 }, NU).expect("valid");
    assert!((c.torsion_j / (PI * 0.05f64.powi(4) / 2.0) - 1.0).abs() < 1e-14);
    assert!((c.shear_area_1 / c.area - 7.8 / 8.8).abs() < 1e-14);

    // PIPE, thick wall: with mean radius r_m, A = 2π r_m t and I = π r_m t (r_m² + t²/4).
    let (ro, t) = (0.1, 0.03);
    let rm = ro - t / 2.0;
    let p = section_props(&SectionShape::Pipe { r: ro, t }, NU).expect("valid");
    assert!((p.area / (2.0 * PI * rm * t) - 1.0).abs() < 1e-13);
    assert!((p.i11 / (PI * rm * t * (rm * rm + t * t / 4.0)) - 1.0).abs() < 1e-13);
    assert!(
        (p.torsion_j / (2.0 * p.i11) - 1.0).abs() < 1e-14 && (p.polar_ip / p.torsion_j - 1.0).abs() < 1e-15
    );
    // Cowper: solid and thin-tube limits of the hollow-circle formula.
    assert!((cowper_hollow_circle(NU, 0.0) - 6.0 * 1.3 / 8.8).abs() < 1e-15);
    assert!((cowper_hollow_circle(NU, 1.0) - 2.0 * 1.3 / 4.9).abs() < 1e-15);

    // BOX with equal walls t: Bredt J = 2 t a_m² b_m² / (a_m + b_m) plus the walls' open
    // sum 2 (a_m + b_m) t³/3 (issue #15 finding 6; both limits in beam_sections.rs).
    let bx = section_props(&SectionShape::Box { a: 0.3, b: 0.2, t: [0.01; 4] }, NU).expect("valid");
    let (am, bm) = (0.29, 0.19);
    let bredt = 2.0 * 0.01 * am * am * bm * bm / (am + bm);
    let open = 2.0 * (am + bm) * 0.01f64.powi(3) / 3.0;
    assert!((bx.torsion_j / (bredt + open) - 1.0).abs() < 1e-13);
    assert!((bx.shear_area_2 / (2.0 * 0.01 * 0.18) - 1.0).abs() < 1e-13);
    // Unequal walls (t1 at +x1, t2 at +x2, t3 at −x1, t4 at −x2): centroid and inertias.
    let (a, b, w) = (0.3, 0.2, [0.01, 0.02, 0.015, 0.012]);
    let ub = section_props(&SectionShape::Box { a, b, t: w }, NU).expect("valid");
    let inside = |x: f64, y: f64| {
        let hole = x < a / 2.0 - w[0] && y < b / 2.0 - w[1] && x > -a / 2.0 + w[2] && y > -b / 2.0 + w[3];
        x.abs() < a / 2.0 && y.abs() < b / 2.0 && !hole
    };
    assert_grid(&ub, grid_props(inside, [-a / 2.0, -b / 2.0], [a / 2.0, b / 2.0]));
    assert!(ub.i12 != 0.0);

    // I-section, origin l above the bottom face. Hand-computed centroid for l = 0, h = 0.3,
    // b1 = 0.2, t1 = 0.02, b2 = 0.1, t2 = 0.01, web t3 = 0.01: parts (area, height)
    // (0.004, 0.01), (0.001, 0.295), (0.0027, 0.155) → x2c = 0.000 753 5/0.0077.
    let ish = SectionShape::I { l: 0.0, h: 0.3, b1: 0.2, b2: 0.1, t1: 0.02, t2: 0.01, t3: 0.01 };
    let ip = section_props(&ish, NU).expect("valid");
    assert!((ip.area - 0.0077).abs() < 1e-15);
    assert!((ip.centroid[1] - 0.000_753_5 / 0.0077).abs() < 1e-14 && ip.centroid[0] == 0.0);
    assert!(
        (ip.torsion_j - (0.2 * 0.02f64.powi(3) + 0.1 * 0.01f64.powi(3) + 0.27 * 0.01f64.powi(3)) / 3.0).abs()
            < 1e-18
    );
    let inside =
        |x: f64, y: f64| (y < 0.02 && x.abs() < 0.1) || (y > 0.29 && x.abs() < 0.05) || (x.abs() < 0.005);
    assert_grid(&ip, grid_props(inside, [-0.1, 0.0], [0.1, 0.3]));
    // Shifting the origin (l) moves the centroid and nothing else.
    let shifted = section_props(
        &SectionShape::I { l: 0.1, h: 0.3, b1: 0.2, b2: 0.1, t1: 0.02, t2: 0.01, t3: 0.01 },
        NU,
    )
    .expect("valid");
    assert!((shifted.centroid[1] - (ip.centroid[1] - 0.1)).abs() < 1e-15);
    assert!((shifted.i11 / ip.i11 - 1.0).abs() < 1e-12 && (shifted.i22 / ip.i22 - 1.0).abs() < 1e-15);
    // Symmetric I with the origin at mid-height: centroid at the origin.
    let sym = section_props(
        &SectionShape::I { l: 0.15, h: 0.3, b1: 0.1, b2: 0.1, t1: 0.01, t2: 0.01, t3: 0.006 },
        NU,
    )
    .expect("valid");
    assert!(sym.centroid[1].abs() < 1e-15);
}

fn err(model: &Model) -> String {
    element_matrices(model, 0).expect_err("bad input").to_string()
}

#[test]
fn bad_inputs_have_exact_messages() {
    let rect = || SectionShape::Rect { a: 0.1, b: 0.2 };
    // Zero length (coincident end nodes) relative to the model size.
    let mut m = one_element(ElementType::B31, &[P1, P1], beam_prop(rect(), N1), None);
    m.nodes.push(node(3, [10.0, 0.0, 0.0]));
    m.nodes[1].xyz[0] += 1e-9;
    let size = m.size();
    let length = m.nodes[1].xyz[0] - m.nodes[0].xyz[0];
    assert_eq!(
        err(&m),
        format!(
            "deck.inp:20:1: element 7: zero-length element: end nodes 1 and 2 coincide (length {:e} m, \
             tolerance {:e} m = 1e-9 × model size)",
            length,
            1e-9 * size
        )
    );
    // n1 parallel to the axis.
    let axis = [P2[0] - P1[0], P2[1] - P1[1], P2[2] - P1[2]];
    let m = one_element(ElementType::B33, &[P1, P2], beam_prop(rect(), axis.map(|v| -2.0 * v)), None);
    let t = (Vector3::from(P2) - Vector3::from(P1)).normalize();
    assert_eq!(
        err(&m),
        format!(
            "deck.inp:20:1: element 7: beam orientation n1 = ({}, {}, {}) is parallel to the element axis ({}, {}, {})",
            -2.0 * axis[0],
            -2.0 * axis[1],
            -2.0 * axis[2],
            t[0],
            t[1],
            t[2]
        )
    );
    // Cable without pretension, zero and compressive.
    assert_eq!(
        err(&truss_model(0.0, true, 1e-4)),
        "deck.inp:20:1: element 7: cable without pretension (T = 0 N); a cable needs T > 0 in a modal step"
    );
    let mut m = truss_model(0.0, true, 1e-4);
    m.elements[0].prestress = Some(-5e6);
    assert_eq!(
        err(&m),
        "deck.inp:20:1: element 7: cable without pretension (T = -500 N); a cable needs T > 0 in a modal step"
    );
    let mut m = truss_model(0.0, true, 1e-4);
    m.elements[0].prestress = None;
    assert!(err(&m).contains("cable without pretension (T = 0 N)"));
    // A plain truss without prestress is a valid bar.
    assert!(element_matrices(&truss_model(0.0, false, 1e-4), 0).is_ok());
    // Missing and invalid material constants name the material.
    let beam = || one_element(ElementType::B31, &[P1, P2], beam_prop(rect(), N1), None);
    let mut m = beam();
    m.materials[0].young = None;
    assert_eq!(
        err(&m),
        "deck.inp:5:1: material STEEL: no Young's modulus E (*ELASTIC), needed by element 7 (B31)"
    );
    let mut m = beam();
    m.materials[0].density = None;
    assert_eq!(err(&m), "deck.inp:5:1: material STEEL: no density ρ (*DENSITY), needed by element 7 (B31)");
    let mut m = beam();
    m.materials[0].poisson = None;
    assert_eq!(
        err(&m),
        "deck.inp:5:1: material STEEL: no Poisson's ratio ν (*ELASTIC), needed by element 7 (B31)"
    );
    let mut m = beam();
    m.materials[0].poisson = Some(0.5);
    assert_eq!(
        err(&m),
        "deck.inp:5:1: material STEEL: Poisson's ratio ν = 0.5 must be finite and in (−1, 0.5) (needed by element 7 (B31))"
    );
    let mut m = truss_model(1e3, false, 1e-4);
    m.materials[0].young = Some(f64::NAN);
    assert_eq!(
        err(&m),
        "deck.inp:5:1: material STEEL: Young's modulus E = NaN Pa must be finite and > 0 (needed by element 7 (T3D2))"
    );
    let mut m = truss_model(1e3, false, 1e-4);
    m.materials[0].density = Some(0.0);
    assert_eq!(
        err(&m),
        "deck.inp:5:1: material STEEL: density ρ = 0 kg/m³ must be finite and > 0 (needed by element 7 (T3D2))"
    );
    // A truss does not need ν.
    let mut m = truss_model(1e3, false, 1e-4);
    m.materials[0].poisson = None;
    assert!(element_matrices(&m, 0).is_ok());
    // ν = 0 is valid.
    let mut m = beam();
    m.materials[0].poisson = Some(0.0);
    assert!(element_matrices(&m, 0).is_ok());
    // Section dimensions name the section at its line.
    let sec =
        |shape: SectionShape| err(&one_element(ElementType::B31, &[P1, P2], beam_prop(shape, N1), None));
    assert_eq!(
        sec(SectionShape::Rect { a: 0.1, b: -0.2 }),
        "deck.inp:9:1: beam section RECT of element 7: b = -0.2 m must be finite and > 0"
    );
    assert_eq!(
        sec(SectionShape::Circ { r: f64::INFINITY }),
        "deck.inp:9:1: beam section CIRC of element 7: r = inf m must be finite and > 0"
    );
    assert_eq!(
        sec(SectionShape::Pipe { r: 0.1, t: 0.2 }),
        "deck.inp:9:1: beam section PIPE of element 7: wall thickness t = 0.2 m exceeds the outer radius r = 0.1 m"
    );
    assert_eq!(
        sec(SectionShape::Box { a: 0.1, b: 0.1, t: [0.05, 0.01, 0.05, 0.01] }),
        "deck.inp:9:1: beam section BOX of element 7: walls fill the box: t1 + t3 = 0.1 m must be < a = 0.1 m \
         and t2 + t4 = 0.02 m < b = 0.1 m"
    );
    assert_eq!(
        sec(SectionShape::Box { a: 0.1, b: 0.1, t: [0.01, 0.0, 0.01, 0.01] }),
        "deck.inp:9:1: beam section BOX of element 7: t2 = 0 m must be finite and > 0"
    );
    assert_eq!(
        sec(SectionShape::I { l: 0.0, h: 0.02, b1: 0.1, b2: 0.1, t1: 0.01, t2: 0.01, t3: 0.01 }),
        "deck.inp:9:1: beam section I of element 7: flanges t1 + t2 = 0.02 m must be thinner than h = 0.02 m"
    );
    assert_eq!(
        sec(SectionShape::I { l: f64::NAN, h: 0.2, b1: 0.1, b2: 0.1, t1: 0.01, t2: 0.01, t3: 0.01 }),
        "deck.inp:9:1: beam section I of element 7: offset l = NaN m must be finite"
    );
    assert_eq!(
        sec(SectionShape::General { area: 0.01, i11: 1e-5, i12: 1e-5, i22: 1e-5, j: 1e-5 }),
        "deck.inp:9:1: beam section GENERAL of element 7: I12 = 0.00001 m⁴ must be finite with I12² < I11·I22 \
         (positive definite inertia)"
    );
    assert_eq!(
        sec(SectionShape::General { area: 0.01, i11: 1e-5, i12: 0.0, i22: 1e-5, j: 0.0 }),
        "deck.inp:9:1: beam section GENERAL of element 7: J = 0 m⁴ must be finite and > 0"
    );
    assert_eq!(
        err(&truss_model(1e3, false, 0.0)),
        "deck.inp:9:1: truss section of element 7: area A = 0 m² must be finite and > 0"
    );
    // A shell through the dispatcher: a crossed (non-convex) quadrilateral is refused.
    let m = one_element(
        ElementType::S4,
        &[P1, P2, [0.0; 3], [1.0; 3]],
        Property::Shell { material: 0, thickness: 0.01, offset: 0.0, nodal_thickness: false, loc: loc(9) },
        None,
    );
    assert_eq!(
        err(&m),
        "deck.inp:20:1: element 7: non-positive Jacobian (det J = -3.098e-1 m² at corner node 4): the nodes \
         are out of order or the quadrilateral is not convex; deckspec never reorders nodes, fix the connectivity"
    );
    // Missing and mismatched properties.
    let mut m = beam();
    m.elements[0].property = None;
    assert_eq!(
        err(&m),
        "deck.inp:20:1: element 7: no section or property assigned (B31 needs a *BEAM SECTION)"
    );
    let mut m = truss_model(1e3, false, 1e-4);
    m.elements[0].kind = ElementType::B33;
    assert_eq!(
        err(&m),
        "deck.inp:20:1: element 7: B33 needs a *BEAM SECTION, but its property is a *SOLID SECTION (truss)"
    );
    // Masses and springs.
    let pm = |mass: f64, rotary| {
        one_element(ElementType::Mass, &[P1], Property::Mass { mass, rotary, loc: loc(9) }, None)
    };
    assert_eq!(
        err(&pm(-1.0, None)),
        "deck.inp:9:1: mass of element 7: point mass = -1 kg must be finite and ≥ 0"
    );
    assert_eq!(
        err(&pm(1.0, Some([1.0, 1.0, 1.0, 2.0, 0.0, 0.0]))),
        "deck.inp:9:1: mass of element 7: rotary inertia tensor is not positive semidefinite (smallest principal \
         moment -1e0 kg·m²)"
    );
    assert_eq!(
        err(&pm(0.0, None)),
        "deck.inp:9:1: mass of element 7: point mass has neither mass nor rotary inertia"
    );
    let sp = |kind, dof2, stiffness| {
        let xyz: &[[f64; 3]] = if kind == ElementType::Spring1 { &[P1] } else { &[P1, P2] };
        one_element(kind, xyz, Property::Spring { dof1: Dof::Ux, dof2, stiffness, loc: loc(9) }, None)
    };
    assert_eq!(
        err(&sp(ElementType::Spring1, None, -5.0)),
        "deck.inp:9:1: spring of element 7: spring stiffness = -5 must be finite and ≥ 0"
    );
    assert_eq!(
        err(&sp(ElementType::Spring2, None, 5.0)),
        "deck.inp:9:1: spring of element 7: SPRING2 needs a DOF at each node (the second DOF is missing)"
    );
    // Wrong node count.
    let mut m = beam();
    m.elements[0].nodes.truncate(1);
    assert_eq!(err(&m), "deck.inp:20:1: element 7: B31 takes 2 node(s), got 1");
}

// ---------- Verification problems on a small dense assembly ----------

/// Assembles the elements of `model` onto the DOFs chosen by `free(node, dof)`.
fn assemble(model: &Model, free: impl Fn(usize, usize) -> bool) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut map = vec![None; 6 * model.nodes.len()];
    let mut n = 0;
    for (g, slot) in map.iter_mut().enumerate() {
        if free(g / 6, g % 6) {
            *slot = Some(n);
            n += 1;
        }
    }
    let (mut k, mut m) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    for (e, el) in model.elements.iter().enumerate() {
        let em = element_matrices(model, e).expect("valid element");
        let dofs: Vec<usize> = el.nodes.iter().flat_map(|&nd| (0..6).map(move |d| 6 * nd + d)).collect();
        for (a, &ga) in dofs.iter().enumerate() {
            for (b, &gb) in dofs.iter().enumerate() {
                if let (Some(i), Some(j)) = (map[ga], map[gb]) {
                    k[(i, j)] += em.k[(a, b)];
                    m[(i, j)] += em.m[(a, b)];
                }
            }
        }
    }
    (k, m)
}

/// Natural frequencies (Hz, ascending) of K φ = ω² M φ via Cholesky of M and a symmetric
/// eigen solve of L⁻¹ K L⁻ᵀ.
fn frequencies_hz(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().expect("M positive definite").l();
    let li = l.try_inverse().expect("invertible");
    let a = &li * k * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut w2: Vec<f64> = SymmetricEigen::new(a).eigenvalues.iter().copied().collect();
    w2.sort_by(f64::total_cmp);
    w2.iter().map(|x| x.sqrt() / (2.0 * PI)).collect()
}

/// A line of `n` equal elements of `kind` from the origin along x (length `len`).
fn line_model(
    kind: ElementType,
    n: usize,
    len: f64,
    prop: Property,
    material: Material,
    prestress: Option<f64>,
) -> Model {
    Model {
        nodes: (0..=n).map(|i| node(i as u64 + 1, [len * i as f64 / n as f64, 0.0, 0.0])).collect(),
        elements: (0..n)
            .map(|i| Element {
                id: ElementId(i as u64 + 1),
                kind,
                nodes: vec![i, i + 1],
                property: Some(0),
                prestress,
                loc: loc(20 + i),
            })
            .collect(),
        materials: vec![material],
        properties: vec![prop],
        ..Model::default()
    }
}

fn a1_beam(kind: ElementType, n: usize) -> Model {
    let mat = Material {
        name: "S".into(),
        young: Some(200e9),
        poisson: Some(0.3),
        density: Some(8000.0),
        loc: loc(1),
    };
    line_model(kind, n, 10.0, beam_prop(SectionShape::Rect { a: 0.1, b: 0.1 }, [0.0, 1.0, 0.0]), mat, None)
}

/// VERIFICATION A1: cantilever, 20 B33 elements with consistent mass, bending in the x-y
/// plane (uy, rz): an upper bound on the Euler–Bernoulli frequencies, the fifth within
/// 0.02 %.
#[test]
fn a1_cantilever_twenty_elements() {
    let model = a1_beam(ElementType::B33, 20);
    let (k, m) = assemble(&model, |n, d| n > 0 && (d == 1 || d == 5));
    let f = frequencies_hz(&k, &m);
    let c = (200e9 * 1e-4 / 12.0 / (8000.0 * 0.01f64)).sqrt() / (2.0 * PI * 100.0);
    let reference = [0.80770, 5.06177, 14.17311, 27.77363, 45.91181];
    for (i, bl) in [1.875_104_07, 4.694_091_13, 7.854_757_44, 10.995_540_7, 14.137_168_4].iter().enumerate() {
        let exact = bl * bl * c;
        assert!((exact / reference[i] - 1.0).abs() < 1e-5);
        let err = f[i] / exact - 1.0;
        assert!(err > 0.0 && err < 2e-4, "mode {}: {} Hz vs {exact} Hz ({err:e})", i + 1, f[i]);
    }
}

/// VERIFICATION A2: simply supported beam, 20 B33 elements: upper bound within 0.03 %.
#[test]
fn a2_simply_supported_twenty_elements() {
    let model = a1_beam(ElementType::B33, 20);
    let (k, m) = assemble(&model, |n, d| d == 5 || (d == 1 && n > 0 && n < 20));
    let f = frequencies_hz(&k, &m);
    let base = PI / (2.0 * 100.0) * (200e9 * 1e-4 / 12.0 / 80.0f64).sqrt();
    let reference = [2.26725, 9.06900, 20.40524, 36.27599, 56.68123];
    for n in 1..=5 {
        let exact = (n * n) as f64 * base;
        assert!((exact / reference[n - 1] - 1.0).abs() < 1e-5);
        let err = f[n - 1] / exact - 1.0;
        assert!(err > 0.0 && err < 3e-4, "mode {n}: {err:e}");
    }
}

/// Lowest three frequencies (Hz) of a simply supported B31 beam of `nel` elements in the
/// x-y plane, and the exact Timoshenko-beam values from the frequency equation
/// (κGAk² − ρAω²)(EIk² + κGA − ρIω²) = (κGAk)², k = nπ/L.
fn timoshenko_ss(nel: usize, h: f64, len: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mat =
        Material { name: "S".into(), young: Some(E), poisson: Some(NU), density: Some(RHO), loc: loc(1) };
    let model = line_model(
        ElementType::B31,
        nel,
        len,
        beam_prop(SectionShape::Rect { a: h, b: h }, [0.0, 1.0, 0.0]),
        mat,
        None,
    );
    let (k, m) = assemble(&model, |n, d| d == 5 || (d == 1 && n > 0 && n < nel));
    let f = frequencies_hz(&k, &m);
    let (area, i) = (h * h, h.powi(4) / 12.0);
    let kga = cowper_rect(NU) * E / (2.0 * (1.0 + NU)) * area;
    let (mut exact, mut eb) = (Vec::new(), Vec::new());
    for n in 1..=3 {
        let kw = n as f64 * PI / len;
        let qa = RHO * area * RHO * i;
        let qb = RHO * area * (E * i * kw * kw + kga) + RHO * i * kga * kw * kw;
        let qc = kga * E * i * kw.powi(4);
        exact.push((2.0 * qc / (qb + (qb * qb - 4.0 * qa * qc).sqrt())).sqrt() / (2.0 * PI));
        eb.push(kw * kw * (E * i / (RHO * area)).sqrt() / (2.0 * PI));
    }
    (f[..3].to_vec(), exact, eb)
}

/// Timoshenko mass and stiffness together: a stocky simply supported beam (L/h = 5, ν =
/// 0.3) against the exact Timoshenko-beam theory. Consistent mass gives upper bounds. Once
/// the elements are shorter than the section is deep (Φ = 12EI/(κGAh²) ≫ 1) the
/// interdependent shape functions degrade towards linear ones and the error falls as h²
/// (measured: 20 → 40 elements divides it by 4.0); Richardson extrapolation of the 20- and
/// 40-element results must then land on the exact theory (1e-5: the next term, O(h⁴)).
#[test]
fn timoshenko_simply_supported_matches_exact_theory() {
    let (f20, exact, eb) = timoshenko_ss(20, 0.2, 1.0);
    let (f40, _, _) = timoshenko_ss(40, 0.2, 1.0);
    for n in 0..3 {
        let (e20, e40) = (f20[n] / exact[n] - 1.0, f40[n] / exact[n] - 1.0);
        assert!(e40 > 0.0 && e20 > e40 && e40 < 1e-3, "mode {}: {e20:e} {e40:e}", n + 1);
        assert!((e20 / e40 - 4.0).abs() < 0.2, "mode {}: rate {}", n + 1, e20 / e40);
        let extrapolated = (4.0 * f40[n] - f20[n]) / 3.0;
        assert!(
            (extrapolated / exact[n] - 1.0).abs() < 1e-5,
            "mode {}: {extrapolated} vs {}",
            n + 1,
            exact[n]
        );
        // Shear and rotary inertia matter here: Euler–Bernoulli would be far higher.
        assert!(exact[n] < 0.97 * eb[n]);
    }
}

/// VERIFICATION A3: taut string of 10 cable elements, T = 10 kN, μ = 1 kg/m, L = 10 m,
/// lateral DOFs only (uy of the inner nodes). The discrete answers are exact for the
/// consistent and the lumped mass: 1e-9 relative (9 × 9 eigen solve, rounding only).
#[test]
fn a3_taut_string_exact_discrete_frequencies() {
    let (nel, len, tension, mu) = (10, 10.0, 1e4, 1.0);
    let area = 1e-4;
    let mat = Material {
        name: "WIRE".into(),
        young: Some(2e11),
        poisson: None,
        density: Some(mu / area),
        loc: loc(1),
    };
    let prop = Property::Truss { material: 0, area, cable: true, loc: loc(2) };
    let h = len / nel as f64;
    for lumped in [false, true] {
        let mut model =
            line_model(ElementType::T3D2, nel, len, prop.clone(), mat.clone(), Some(tension / area));
        model.mass_formulation = if lumped { MassFormulation::Lumped } else { MassFormulation::Consistent };
        let (k, m) = assemble(&model, |n, d| d == 1 && n > 0 && n < nel);
        let f = frequencies_hz(&k, &m);
        let reference = if lumped {
            [4.97946, 9.83632, 14.45097, 18.70979, 22.50791]
        } else {
            [5.02059, 10.16520, 15.55942, 21.32632, 27.56644]
        };
        for n in 1..nel {
            let th = n as f64 * PI / nel as f64;
            let exact = if lumped {
                (tension / (mu * h * h)).sqrt() * (th / 2.0).sin() / PI
            } else {
                (6.0 * tension / (mu * h * h) * (1.0 - th.cos()) / (2.0 + th.cos())).sqrt() / (2.0 * PI)
            };
            assert!(
                (f[n - 1] / exact - 1.0).abs() < 1e-9,
                "lumped {lumped} mode {n}: {} vs {exact}",
                f[n - 1]
            );
            if n <= 5 {
                assert!((exact / reference[n - 1] - 1.0).abs() < 2e-6);
            }
        }
    }
}

/// A hook load on a wire swings as a pendulum: mass m under a wire of length L carrying
/// T = m g. With the wire's consistent mass ρAL/3 at the hook, ω² = (T/L)/(m + ρAL/3)
/// exactly (1e-9); the period tends to 2π√(L/g).
#[test]
fn hook_load_on_wire_is_a_pendulum() {
    let (len, mass, area, g) = (2.0, 1000.0, 1e-5, 9.80665);
    let tension = mass * g;
    let mut model = line_model(
        ElementType::T3D2,
        1,
        len,
        Property::Truss { material: 0, area, cable: true, loc: loc(2) },
        steel(),
        Some(tension / area),
    );
    model.nodes[1].xyz = [0.0, 0.0, -len];
    model.properties.push(Property::Mass { mass, rotary: None, loc: loc(3) });
    model.elements.push(Element {
        id: ElementId(2),
        kind: ElementType::Mass,
        nodes: vec![1],
        property: Some(1),
        prestress: None,
        loc: loc(30),
    });
    let (k, m) = assemble(&model, |n, d| n == 1 && d < 3);
    let f = frequencies_hz(&k, &m);
    let wire = RHO * area * len;
    let period = 2.0 * PI * ((mass + wire / 3.0) * len / tension).sqrt();
    assert!((1.0 / f[0] / period - 1.0).abs() < 1e-9 && (1.0 / f[1] / period - 1.0).abs() < 1e-9);
    let simple = 2.0 * PI * (len / g).sqrt();
    assert!((period / simple - 1.0).abs() < 1e-4);
}

/// Lumped beam mass (x-aligned, doubly symmetric section, so local = global): diagonal with
/// ρAL/2 on translations, ρ·Ip·L/2 on torsion, ρ·I·L/2 on the bending rotations for B31
/// and zero for B33 (no rotary inertia in Euler–Bernoulli theory: massless DOFs).
#[test]
fn lumped_beam_mass_is_diagonal_with_documented_rotary_terms() {
    let (a, b, l): (f64, f64, f64) = (0.1, 0.2, 1.5);
    let (area, i11, i22) = (a * b, a * b.powi(3) / 12.0, b * a.powi(3) / 12.0);
    for kind in [ElementType::B31, ElementType::B33] {
        let model = with_mass(x_beam(kind, l, SectionShape::Rect { a, b }), MassFormulation::Lumped);
        let m = element_matrices(&model, 0).expect("valid").m;
        let rot = if kind == ElementType::B31 { 1.0 } else { 0.0 };
        let want = [area, area, area, i11 + i22, rot * i11, rot * i22].map(|v| RHO * v * l / 2.0);
        for r in 0..12 {
            for c in 0..12 {
                let expect = if r == c { want[r % 6] } else { 0.0 };
                // Rotation to global axes is the identity here: rounding only.
                assert!(
                    (m[(r, c)] - expect).abs() <= 1e-14 * RHO * area * l,
                    "{kind:?} ({r}, {c}): {}",
                    m[(r, c)]
                );
            }
        }
    }
}

#[test]
fn more_bad_inputs_and_warnings() {
    let rect = SectionShape::Rect { a: 0.1, b: 0.2 };
    let mut m = one_element(ElementType::B31, &[P1, P2], beam_prop(rect.clone(), N1), None);
    m.nodes[1].xyz[2] = f64::NAN;
    assert_eq!(err(&m), "deck.inp:20:1: element 7: node 2 has non-finite coordinates");
    let m = one_element(ElementType::B31, &[P1, P2], beam_prop(rect.clone(), [0.0; 3]), None);
    assert_eq!(
        err(&m),
        "deck.inp:20:1: element 7: beam orientation n1 = (0, 0, 0) must be a finite non-zero vector"
    );
    let mut m = truss_model(1e3, false, 1e-4);
    m.elements[0].prestress = Some(f64::INFINITY);
    assert_eq!(err(&m), "deck.inp:20:1: element 7: initial stress σ₀ = inf Pa must be finite");
    let m = one_element(
        ElementType::Mass,
        &[P1],
        Property::Mass { mass: 1.0, rotary: None, loc: loc(9) },
        Some(1e6),
    );
    assert!(element_matrices(&m, 0).is_ok());
    let w = element_warnings(&m, 0);
    assert_eq!(w.len(), 1);
    assert_eq!(
        w[0].to_string(),
        "deck.inp:20:1: warning: element 7: initial stress σ₀ = 1000000 Pa on a MASS element is ignored \
         (it has no axial force)"
    );
    let mut m = one_element(ElementType::B33, &[P1, P2], beam_prop(rect, N1), Some(f64::NAN));
    assert_eq!(err(&m), "deck.inp:20:1: element 7: initial stress σ₀ = NaN Pa must be finite");
    m.elements[0].prestress = Some(-1e6);
    assert!(element_matrices(&m, 0).is_ok() && element_warnings(&m, 0).is_empty());
    assert!(element_matrices(&Model::default(), 3).is_err());
}

/// Prestressed beams (every shape, both theories): translations and the rotation about the
/// axis stay zero-energy, a rotation θ⊥ across the axis costs N·L·|θ⊥|² exactly as for the
/// truss (1e-9 of the elastic scale E·A·L|θ|²: the elastic part cancels to rounding).
#[test]
fn prestressed_beam_rigid_modes() {
    let sigma = 5e7;
    let length = (Vector3::from(P2) - Vector3::from(P1)).norm();
    let t = (Vector3::from(P2) - Vector3::from(P1)) / length;
    for kind in [ElementType::B31, ElementType::B33] {
        for shape in shapes() {
            let model = one_element(kind, &[P1, P2], beam_prop(shape.clone(), N1), Some(sigma));
            let em = element_matrices(&model, 0).expect("valid");
            assert!(rel_asym(&em.k) <= 1e-12);
            let area = section_props(&shape, NU).expect("valid").area;
            for k in 0..3 {
                let u = rigid(&[P1, P2], unit(k), [0.0; 3], [0.0; 3]);
                assert!((&em.k * &u).norm() <= 1e-11 * em.k.norm() * u.norm());
            }
            let theta = Vector3::new(0.2, -0.7, 0.4);
            let perp = theta - t * theta.dot(&t);
            let u = rigid(&[P1, P2], [0.0; 3], theta.into(), [5.0, -3.0, 2.0]);
            let energy = u.dot(&(&em.k * &u));
            let expect = sigma * area * length * perp.norm_squared();
            assert!(
                (energy - expect).abs() <= 1e-9 * E * area * length,
                "{kind:?} {shape:?}: {energy} vs {expect}"
            );
        }
    }
}

/// Stress stiffening: a simply supported Euler–Bernoulli beam under axial force N has
/// ω_n² = k²(EI k² + N)/(ρA), k = nπ/L, exactly. 20 B33 elements with consistent K_g:
/// within 3e-4 (the A2 discretisation error), for tension and for compression at half the
/// Euler load, and the error keeps the upper-bound sign.
#[test]
fn axially_loaded_simply_supported_beam() {
    let (len, nel) = (10.0, 20);
    let (area, i) = (0.01, 1e-4 / 12.0);
    let p_cr = PI * PI * 200e9 * i / (len * len);
    for force in [0.5 * p_cr, -0.5 * p_cr, 4.0 * p_cr] {
        let mut model = a1_beam(ElementType::B33, nel);
        for el in &mut model.elements {
            el.prestress = Some(force / area);
        }
        let (k, m) = assemble(&model, |n, d| d == 5 || (d == 1 && n > 0 && n < nel));
        let f = frequencies_hz(&k, &m);
        for n in 1..=5 {
            let kw = n as f64 * PI / len;
            let exact = (kw * kw * (200e9 * i * kw * kw + force) / (8000.0 * area)).sqrt() / (2.0 * PI);
            let err = f[n - 1] / exact - 1.0;
            assert!(err > 0.0 && err < 3e-4, "N = {force}: mode {n}: {err:e}");
        }
    }
}

/// Rigid offset of an I-section whose origin (the node line) is not at its centroid: an
/// axial tip force P on the node line is eccentric by c2 (the centroid height), so the
/// centroidal beam sees the moment M_y = −c2·P. Cantilever closed forms (both theories,
/// pure moment has no shear): tip rotation θy = −P c2 L/(E I11), node extension
/// PL/EA + P c2² L/(E I11), tip deflection w = P c2 L²/(2 E I11). 1e-10 as for the other
/// single-element cantilever checks.
#[test]
fn offset_section_eccentric_axial_load() {
    let shape = SectionShape::I { l: 0.05, h: 0.3, b1: 0.2, b2: 0.1, t1: 0.02, t2: 0.01, t3: 0.01 };
    let sec = section_props(&shape, NU).expect("valid");
    let (c2, l, p) = (sec.centroid[1], 2.0, 1e5);
    assert!(c2.abs() > 0.01);
    for kind in [ElementType::B33, ElementType::B31] {
        let u = tip(&x_beam(kind, l, shape.clone()), [p, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let ei = E * sec.i11;
        let close = |got: f64, want: f64| (got / want - 1.0).abs() < 1e-10;
        assert!(close(u[4], -p * c2 * l / ei), "{kind:?} θy {}", u[4]);
        assert!(close(u[0], p * l / (E * sec.area) + p * c2 * c2 * l / ei), "{kind:?} ux {}", u[0]);
        assert!(close(u[2], p * c2 * l * l / (2.0 * ei)), "{kind:?} uz {}", u[2]);
        assert!(u[1].abs() < 1e-12 * u[0].abs() && u[3].abs() < 1e-12 && u[5].abs() < 1e-12);
    }
}
