//! Bad input at the solid-element level (issue #18, VERIFICATION B7, B8): wrong node count,
//! inverted and degenerate elements (the element and the integration point named, never
//! reordered), material constants, the wrong kind of section, initial stress, non-finite
//! coordinates. Each asserts the exact message, with the `file:line:col: entity:` prefix
//! of the model built by hand (`test.inp`, element lines 1000 + index, material line 1).

use deckspec::element::{element_matrices, solid_stress_operator};
use deckspec::model::{ElementType, Property, SectionShape};

use crate::common::solid::{Builder, STEEL, reference_nodes};

/// One element of `kind` on its reference nodes scaled to 0.1 m.
fn one(kind: ElementType) -> Builder {
    let mut b = Builder::new(&STEEL);
    let xyz: Vec<[f64; 3]> =
        reference_nodes(kind).iter().map(|x| [0.1 * x[0], 0.1 * x[1], 0.1 * x[2]]).collect();
    b.element_at(kind, &xyz);
    b
}

fn error(b: &Builder) -> String {
    element_matrices(&b.model, 0).expect_err("an error").to_string()
}

#[test]
fn wrong_node_count_is_an_error_naming_the_element() {
    let mut b = one(ElementType::C3D8);
    b.model.elements[0].nodes.pop();
    assert_eq!(error(&b), "test.inp:1000:1: element 1: C3D8 takes 8 node(s), got 7");
    let mut b = one(ElementType::C3D10);
    b.model.elements[0].kind = ElementType::C3D20;
    assert_eq!(error(&b), "test.inp:1000:1: element 1: C3D20 takes 20 node(s), got 10");
}

#[test]
fn an_inverted_element_names_the_first_integration_point_with_a_negative_jacobian() {
    // The faces 1-2-3-4 and 5-6-7-8 swapped: a mirror image, det J < 0 everywhere; the
    // cube of side 0.2 m has det J = ±0.1³ = ±1e-3 m³ at every point.
    let mut b = one(ElementType::C3D8);
    b.model.elements[0].nodes.rotate_left(4);
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: non-positive Jacobian determinant det J = -1.000e-3 m³ at \
         integration point 1 of 8 (ξ, η, ζ) = (-0.5774, -0.5774, -0.5774): the element is inverted \
         or its nodes are out of order (nodes 1-2-3-4 must run counter-clockwise seen from the face \
         5-6-7-8); deckspec never reorders nodes, fix the connectivity"
    );
    // Node 7 (at (0.1, 0.1, 0.1)) pushed through the element to (−0.05, −0.05, −0.05): det J
    // is negative at the point next to it only (point 8, (+, +, +): −3.995e-4 m³; the other
    // seven stay between 2.8e-4 and 9.0e-4 m³).
    let mut b = one(ElementType::C3D8);
    b.model.nodes[6].xyz = [-0.05, -0.05, -0.05];
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: non-positive Jacobian determinant det J = -3.995e-4 m³ at \
         integration point 8 of 8 (ξ, η, ζ) = (0.5774, 0.5774, 0.5774): the element is inverted or \
         its nodes are out of order (nodes 1-2-3-4 must run counter-clockwise seen from the face \
         5-6-7-8); deckspec never reorders nodes, fix the connectivity"
    );
    // A tetrahedron with 2 and 3 swapped: node 4 on the wrong side of 1-2-3.
    let mut b = one(ElementType::C3D10);
    b.model.elements[0].nodes.swap(1, 2);
    b.model.elements[0].nodes.swap(4, 6); // mid-edge 1-2 ↔ 3-1 (5 ↔ 7)
    b.model.elements[0].nodes.swap(8, 9); // 2-4 ↔ 3-4 (9 ↔ 10)
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: non-positive Jacobian determinant det J = -1.000e-3 m³ at \
         integration point 1 of 4 (ξ, η, ζ) = (0.1382, 0.1382, 0.1382): the element is inverted or its \
         nodes are out of order (nodes 1-2-3 must run counter-clockwise seen from node 4); deckspec \
         never reorders nodes, fix the connectivity"
    );
    // A wedge upside down.
    let mut b = one(ElementType::C3D6);
    b.model.elements[0].nodes.rotate_left(3);
    let msg = error(&b);
    assert!(msg.contains("(nodes 1-2-3 must run counter-clockwise seen from the face 4-5-6)"), "{msg}");
    // The reduced and incompatible hexahedra check the same eight points.
    for kind in [ElementType::C3D8R, ElementType::C3D8I] {
        let mut b = one(kind);
        b.model.elements[0].nodes.rotate_left(4);
        assert!(
            error(&b).contains("at integration point 1 of 8 (ξ, η, ζ) = (-0.5774, -0.5774, -0.5774)"),
            "{kind:?}"
        );
    }
}

#[test]
fn a_flat_element_is_degenerate() {
    // A tetrahedron with node 4 in the plane of 1-2-3: det J = 0 at its single stiffness
    // point; the tolerance is 1e-10 × (extent 0.1·√2 m)³ / (1/6).
    let mut b = one(ElementType::C3D4);
    b.model.nodes[3].xyz = [0.05, 0.05, 0.0];
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: degenerate element: Jacobian determinant det J = 0.000e0 m³ at \
         integration point 1 of 1 (ξ, η, ζ) = (0.2500, 0.2500, 0.2500) is below 1.697e-12 m³ \
         (coincident, collinear or coplanar nodes)"
    );
}

#[test]
fn material_constants_are_checked_with_the_material_named() {
    let mut b = one(ElementType::C3D8);
    b.model.materials[0].young = Some(-1.0);
    assert_eq!(
        error(&b),
        "test.inp:1:1: material STEEL: Young's modulus E = -1 Pa must be finite and > 0 (needed by element 1 (C3D8))"
    );
    let mut b = one(ElementType::C3D10);
    b.model.materials[0].poisson = Some(0.5);
    assert_eq!(
        error(&b),
        "test.inp:1:1: material STEEL: Poisson's ratio ν = 0.5 must be finite and in (−1, 0.5) (needed by element 1 (C3D10))"
    );
    let mut b = one(ElementType::C3D4);
    b.model.materials[0].density = None;
    assert_eq!(
        error(&b),
        "test.inp:1:1: material STEEL: no density ρ (*DENSITY), needed by element 1 (C3D4)"
    );
    let mut b = one(ElementType::C3D20R);
    b.model.materials[0].density = Some(f64::NAN);
    assert_eq!(
        error(&b),
        "test.inp:1:1: material STEEL: density ρ = NaN kg/m³ must be finite and > 0 (needed by element 1 (C3D20R))"
    );
    // ν = 0 is valid
    let mut b = one(ElementType::C3D15);
    b.model.materials[0].poisson = Some(0.0);
    assert!(element_matrices(&b.model, 0).is_ok());
}

#[test]
fn a_solid_needs_a_solid_section_and_a_shell_or_truss_refuses_one() {
    let mut b = one(ElementType::C3D8);
    b.model.properties[0] = Property::Shell {
        material: 0,
        thickness: 0.01,
        offset: 0.0,
        nodal_thickness: false,
        loc: crate::common::solid::loc(2),
    };
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: C3D8 needs a *SOLID SECTION (material only), but its property is a *SHELL SECTION"
    );
    let mut b = one(ElementType::C3D10);
    b.model.properties[0] =
        Property::Truss { material: 0, area: 1e-4, cable: false, loc: crate::common::solid::loc(2) };
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: C3D10 needs a *SOLID SECTION (material only), but its property is a \
         *SOLID SECTION (truss)"
    );
    let mut b = one(ElementType::C3D4);
    b.model.elements[0].property = None;
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: no section or property assigned (C3D4 needs a *SOLID SECTION (material only))"
    );
    // the reverse: a shell and a truss given the solid's property
    let mut b = Builder::new(&STEEL);
    b.element_at(ElementType::S4, &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]);
    b.element_at(ElementType::T3D2, &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: S4 needs a *SHELL SECTION, but its property is a *SOLID SECTION of \
         solid elements (no area)"
    );
    assert_eq!(
        element_matrices(&b.model, 1).expect_err("error").to_string(),
        "test.inp:1001:1: element 2: T3D2 needs a *SOLID SECTION with an area, but its property is a \
         *SOLID SECTION of solid elements (no area)"
    );
    // and a beam section on a solid
    let mut b = one(ElementType::C3D20);
    b.model.properties[0] = Property::Beam {
        material: 0,
        shape: SectionShape::Rect { a: 0.1, b: 0.1 },
        n1: [0.0, 0.0, 1.0],
        loc: crate::common::solid::loc(2),
    };
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: C3D20 needs a *SOLID SECTION (material only), but its property is a *BEAM SECTION"
    );
}

#[test]
fn an_initial_stress_on_a_solid_is_refused() {
    let mut b = one(ElementType::C3D8R);
    b.model.elements[0].prestress = Some(1e6);
    assert_eq!(
        error(&b),
        "test.inp:1000:1: element 1: initial stress σ₀ = 1000000 Pa on a C3D8R element is not implemented \
         (its geometric stiffness would change K); remove the *INITIAL CONDITIONS, TYPE=STRESS entry"
    );
    assert!(deckspec::element::element_warnings(&b.model, 0).is_empty());
}

#[test]
fn non_finite_coordinates_and_stresses_of_a_non_solid_are_errors() {
    let mut b = one(ElementType::C3D6);
    b.model.nodes[2].xyz[1] = f64::INFINITY;
    assert_eq!(error(&b), "test.inp:1000:1: element 1: node 3 has non-finite coordinates");
    let mut b = Builder::new(&STEEL);
    b.element_at(ElementType::T3D2, &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
    assert_eq!(
        solid_stress_operator(&b.model, 0).expect_err("error").to_string(),
        "test.inp:1000:1: element 1: solid stresses need a solid element, not T3D2"
    );
}
