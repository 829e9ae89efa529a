//! Pressure loads of the static state (issue #19): `*DLOAD` P on shells and P1 … P6 on solid
//! faces as consistent nodal forces f_a = p ∫ N_a (x_ξ × x_η) dξ dη. The resultant (through
//! the reactions: Σ R + Σ f = 0) against p times the face's vector area on flat inclined faces
//! of every solid type and on a curved S8R and C3D20 face, a static displacement against
//! CalculiX, and the refusals with their exact messages.

use std::fmt::Write as _;

use deckspec::element::solid::faces;
use deckspec::element::solid::shape::{HEX_NODES, TET_NODES, WEDGE_NODES};
use deckspec::input::parse_inp_str;
use deckspec::model::{Dof, ElementType, LoadCase, LoadFace, Model, PressureLoad};
use deckspec::statics::solve_static;

/// A rotation (about (1, 2, 3)/√14 by 0.7 rad) and a shift: the faces are inclined.
fn place(p: [f64; 3]) -> [f64; 3] {
    let k = [1.0 / 14f64.sqrt(), 2.0 / 14f64.sqrt(), 3.0 / 14f64.sqrt()];
    let (s, c) = 0.7f64.sin_cos();
    let kxp = [k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0]];
    let kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
    std::array::from_fn(|i| p[i] * c + kxp[i] * s + k[i] * kp * (1.0 - c) + [0.3, -0.2, 1.5][i])
}

fn rotate(v: [f64; 3]) -> [f64; 3] {
    let o = place([0.0; 3]);
    let q = place(v);
    std::array::from_fn(|i| q[i] - o[i])
}

/// One element of `kind` on the nodes `xyz`, held at the nodes `held` (1-based; x y z for
/// solids, all six DOFs for shells), with the section keyword `section`.
fn one_element(kind: ElementType, xyz: &[[f64; 3]], held: &[usize], section: &str) -> Model {
    let mut s = String::from("*NODE\n");
    for (i, p) in xyz.iter().enumerate() {
        writeln!(s, "{}, {:e}, {:e}, {:e}", i + 1, p[0], p[1], p[2]).expect("writing to a String");
    }
    writeln!(s, "*ELEMENT, TYPE={}, ELSET=E", kind.name()).expect("writing to a String");
    let ids: Vec<String> = (1..=xyz.len()).map(|i| i.to_string()).collect();
    if ids.len() > 15 {
        writeln!(s, "1, {},\n{}", ids[..15].join(", "), ids[15..].join(", ")).expect("writing to a String");
    } else {
        writeln!(s, "1, {}", ids.join(", ")).expect("writing to a String");
    }
    write!(s, "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n{section}\n*BOUNDARY\n")
        .expect("writing to a String");
    let last = if kind.is_solid() { 3 } else { 6 };
    for n in held {
        writeln!(s, "{n}, 1, {last}").expect("writing to a String");
    }
    parse_inp_str(&s, "one.inp").expect("one-element deck")
}

/// Σ of the reactions' forces of the static state of `case`.
fn reaction_sum(model: &Model, case: &LoadCase) -> [f64; 3] {
    let state = solve_static(model, case, model.size()).expect("static state");
    let mut r = [0.0; 3];
    for x in &state.reactions {
        if let Some(k) = [Dof::Ux, Dof::Uy, Dof::Uz].iter().position(|d| *d == x.dof) {
            r[k] += x.value;
        }
    }
    r
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[test]
fn the_resultant_of_a_pressure_on_every_face_of_every_solid_is_p_times_its_inward_area() {
    // Flat faces (the reference element of each type, sheared, rotated and shifted): the
    // vector area of face Sn from its corners, ½ (x₂ − x₁) × (x₃ − x₁) for a triangle and
    // ½ (x₃ − x₁) × (x₄ − x₂) for a quadrilateral in the face's node order (the right-hand
    // normal points into the element, `solid::faces`); a positive pressure pushes into the
    // element, so Σ f = p A n_in and Σ R = −p A n_in. The rules are exact for flat faces:
    // tolerance 1e-9 of p·A (rounding, and the static solve's residual).
    let p = 2.5e5;
    for kind in deckspec::element::solid::TYPES {
        let nat: Vec<[f64; 3]> = match kind {
            ElementType::C3D4 => TET_NODES[..4].to_vec(),
            ElementType::C3D10 => TET_NODES.to_vec(),
            ElementType::C3D6 => WEDGE_NODES[..6].to_vec(),
            ElementType::C3D15 => WEDGE_NODES.to_vec(),
            ElementType::C3D8 | ElementType::C3D8I | ElementType::C3D8R => HEX_NODES[..8].to_vec(),
            _ => HEX_NODES.to_vec(),
        };
        let xyz: Vec<[f64; 3]> = nat
            .iter()
            .map(|q| place([0.6 * q[0] + 0.1 * q[1], 0.4 * q[1] + 0.05 * q[2], 0.5 * q[2] + 0.02 * q[0]]))
            .collect();
        let held: Vec<usize> = (1..xyz.len()).collect();
        let model = one_element(kind, &xyz, &held, "*SOLID SECTION, ELSET=E, MATERIAL=STEEL");
        let all = faces::faces(kind).expect("a solid has faces");
        for (k, (nodes, shape)) in all.iter().enumerate() {
            let c: Vec<[f64; 3]> = nodes.iter().map(|&a| xyz[a]).collect();
            let area = if shape.is_triangle() {
                cross(sub(c[1], c[0]), sub(c[2], c[0]))
            } else {
                cross(sub(c[2], c[0]), sub(c[3], c[1]))
            };
            let want: [f64; 3] = std::array::from_fn(|i| -p * 0.5 * area[i]);
            let mut case = LoadCase::new("face");
            case.pressure.push(PressureLoad {
                element: 0,
                face: LoadFace::Solid(u8::try_from(k + 1).expect("face")),
                pressure: p,
                loc: None,
            });
            let got = reaction_sum(&model, &case);
            let scale = p * (0.25 * (area[0] * area[0] + area[1] * area[1] + area[2] * area[2])).sqrt();
            for i in 0..3 {
                assert!(
                    (got[i] - want[i]).abs() <= 1e-9 * scale,
                    "{kind:?} S{}: ΣR {got:?} against {want:?}",
                    k + 1
                );
            }
        }
    }
}

#[test]
fn the_resultant_on_a_curved_face_is_p_times_its_projected_area() {
    // A unit square whose four edge midpoints are raised by 0.1 (curved quadratic edges and
    // surface), rotated: the vector area ∫ n dA = ½ ∮ x × dx depends on the boundary only,
    // whose projection on the square's plane is the unit square, and whose bulge is the same on
    // all four edges: ∫ n dA = R ẑ · 1 exactly (by symmetry no in-plane part). The 3 × 3 rule
    // integrates the quadratic face exactly (degree ≤ 5 per direction): tolerance 1e-9 p.
    let p = 1.0e4;
    // S8R, nodes counter-clockwise seen from +z: P > 0 pushes along +n (as CalculiX): Σ f = p R ẑ
    let q8 = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 0.0, 0.1],
        [1.0, 0.5, 0.1],
        [0.5, 1.0, 0.1],
        [0.0, 0.5, 0.1],
    ];
    let xyz: Vec<[f64; 3]> = q8.iter().map(|q| place(*q)).collect();
    let model =
        one_element(ElementType::S8R, &xyz, &[1, 2, 5], "*SHELL SECTION, ELSET=E, MATERIAL=STEEL\n0.01");
    let case = LoadCase::new("lid").with_shell_pressure(0, p);
    let got = reaction_sum(&model, &case);
    let z = rotate([0.0, 0.0, 1.0]);
    for i in 0..3 {
        assert!((got[i] + p * z[i]).abs() <= 1e-9 * p, "S8R: ΣR {got:?} against {:?}", z.map(|v| -p * v));
    }
    // C3D20 unit cube with the same bulge on its top face S2 (nodes 5–8, 13–16 raised):
    // a positive P2 pushes into the element, −ẑ: Σ R = +p R ẑ
    let cube: Vec<[f64; 3]> = HEX_NODES
        .iter()
        .enumerate()
        .map(|(a, c)| {
            let (x, y, zz) = (0.5 * c[0] + 0.5, 0.5 * c[1] + 0.5, 0.5 * c[2] + 0.5);
            place([x, y, if (12..16).contains(&a) { zz + 0.1 } else { zz }])
        })
        .collect();
    // the bottom face's nodes held
    let held: Vec<usize> = (0..20).filter(|&a| HEX_NODES[a][2] == -1.0).map(|a| a + 1).collect();
    let model = one_element(ElementType::C3D20, &cube, &held, "*SOLID SECTION, ELSET=E, MATERIAL=STEEL");
    let mut case = LoadCase::new("top");
    case.pressure.push(PressureLoad { element: 0, face: LoadFace::Solid(2), pressure: p, loc: None });
    let got = reaction_sum(&model, &case);
    for i in 0..3 {
        assert!((got[i] - p * z[i]).abs() <= 1e-9 * p, "C3D20: ΣR {got:?} against {:?}", z.map(|v| p * v));
    }
}

/// A deck with a static step carrying `load` (data lines of one `*DLOAD`) before a
/// PERTURBATION frequency step, on `mesh` (nodes, elements, material, section, supports).
fn deck(mesh: &str, load: &str) -> String {
    format!(
        "{mesh}*STEP\n*STATIC\n*DLOAD\n{load}\n*END STEP\n*STEP, PERTURBATION\n*FREQUENCY\n2\n*END STEP\n"
    )
}

const CUBE: &str = "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0,0,1\n6,1,0,1\n7,1,1,1\n8,0,1,1\n\
                    *ELEMENT, TYPE=C3D8, ELSET=E\n1,1,2,3,4,5,6,7,8\n\
                    *MATERIAL,NAME=S\n*ELASTIC\n2.1e11,0.3\n*DENSITY\n7850\n*SOLID SECTION,ELSET=E,MATERIAL=S\n\
                    *BOUNDARY\n1,1,3\n2,1,3\n3,1,3\n4,1,3\n";

#[test]
fn a_pressed_cube_moves_as_in_calculix() {
    // ccx 2.20 on the same deck with `*DLOAD` `1,P2,1e6` in a `*STATIC` step and `*NODE PRINT`
    // U (`ccx -i cube`): nodes 5–8 move by (∓9.285714e-7, ∓9.285714e-7, −4.333333e-6) m.
    // deckspec's C3D8 is CalculiX's (same rule, same consistent load): the reference's 7 digits.
    let model = parse_inp_str(&deck(CUBE, "1, P2, 1e6"), "cube.inp").expect("cube deck");
    let case = model.preload.clone().expect("the static step is the preload");
    assert_eq!(case.pressure.len(), 1);
    let state = solve_static(&model, &case, model.size()).expect("static state");
    let want = [
        [-9.285714e-7, -9.285714e-7, -4.333333e-6],
        [9.285714e-7, -9.285714e-7, -4.333333e-6],
        [9.285714e-7, 9.285714e-7, -4.333333e-6],
        [-9.285714e-7, 9.285714e-7, -4.333333e-6],
    ];
    for (k, w) in want.iter().enumerate() {
        let u = state.displacements[4 + k];
        for i in 0..3 {
            assert!(
                (u[i] - w[i]).abs() <= 1e-6 * w[i].abs(),
                "node {}: {:?} against ccx {w:?}",
                5 + k,
                &u[..3]
            );
        }
    }
}

const STRIP: &str = "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,2,0,0\n6,2,1,0\n\
                     *ELEMENT, TYPE=S4, ELSET=E\n1,1,2,3,4\n2,2,5,6,3\n\
                     *MATERIAL,NAME=S\n*ELASTIC\n2.1e11,0.3\n*DENSITY\n7850\n*SHELL SECTION,ELSET=E,MATERIAL=S\n0.01\n\
                     *BOUNDARY\n1,1,6\n4,1,6\n";

/// A clamped strip 2 m × 1 m, h = 10 mm, of `n` S4 along its length, in cylindrical bending
/// (uy and rx held everywhere, as for a strip of an infinitely wide plate).
fn strip(n: usize) -> String {
    let mut s = String::from("*NODE\n");
    for i in 0..=n {
        let x = 2.0 * i as f64 / n as f64;
        writeln!(s, "{}, {x:e}, 0, 0\n{}, {x:e}, 1, 0", 2 * i + 1, 2 * i + 2).expect("writing to a String");
    }
    s.push_str("*ELEMENT, TYPE=S4, ELSET=E\n");
    for e in 0..n {
        let (a, b) = (2 * e + 1, 2 * e + 3);
        writeln!(s, "{}, {a}, {b}, {}, {}", e + 1, b + 1, a + 1).expect("writing to a String");
    }
    s.push_str("*MATERIAL,NAME=S\n*ELASTIC\n2.1e11,0.3\n*DENSITY\n7850\n*SHELL SECTION,ELSET=E,MATERIAL=S\n0.01\n*BOUNDARY\n1,1,6\n2,1,6\n");
    for k in 3..=2 * n + 2 {
        writeln!(s, "{k}, 2, 2\n{k}, 4, 4").expect("writing to a String");
    }
    s
}

#[test]
fn a_pressed_shell_strip_bends_up_as_in_calculix_and_as_the_closed_form() {
    // The sign: ccx 2.20 on STRIP (two S4, clamped at x = 0, free sides) with `*DLOAD`
    // `E,P,1e3` (`ccx -i plate`) lifts the free end by +1.040204e-1 m: a positive P pushes
    // along the right-hand normal of the node order (+z here). deckspec, same deck: +1.0916e-1
    // (two bilinear elements with the corner loads q A/4 consistent with their bilinear w:
    // the mesh error; an exact beam under those nodal loads gives 0.1127).
    let model = parse_inp_str(&deck(STRIP, "E, P, 1e3"), "strip.inp").expect("strip deck");
    let case = model.preload.clone().expect("the static step is the preload");
    assert_eq!(case.pressure.len(), 2);
    let state = solve_static(&model, &case, model.size()).expect("static state");
    for n in [4, 5] {
        let w = state.displacements[n][2];
        assert!(w > 0.1 && w < 0.115, "node {}: w = {w}", n + 1);
    }
    // The value: the strip in cylindrical bending, w(L) = qL⁴/(8D) (Kirchhoff; the shear
    // flexibility adds qL²/(2κGh) = 3e-5 relative), D = Eh³/(12(1 − ν²)).
    let d = 2.1e11 * 1e-6 / (12.0 * (1.0 - 0.09));
    let want = 1e3 * 16.0 / (8.0 * d);
    for n in [8, 16] {
        let model = parse_inp_str(&deck(&strip(n), "E, P, 1e3"), "strip.inp").expect("strip deck");
        let case = model.preload.clone().expect("the static step is the preload");
        let state = solve_static(&model, &case, model.size()).expect("static state");
        let w = state.displacements[2 * n][2];
        // measured +2.857e-5 against qL⁴/(8D) on 8 and on 16 elements: the shear term
        // (MITC4 with the corner loads is exact for the polynomial strip here); to 1e-6
        let shear = 1e3 * 4.0 / (2.0 * (5.0 / 6.0) * (2.1e11 / 2.6) * 0.01) / want;
        println!("{n} S4: w(L) = {w:e} m, closed form {want:e}, {:+.3e}", w / want - 1.0);
        assert!((w / want - 1.0 - shear).abs() < 1e-6, "{n} S4: w(L) = {w}, {:+.3e}", w / want - 1.0);
    }
}

#[test]
fn pressures_the_element_cannot_take_are_refused_at_their_type_field() {
    let refused =
        |mesh: &str, load: &str| parse_inp_str(&deck(mesh, load), "p.inp").expect_err("refused").to_string();
    assert_eq!(
        refused(CUBE, "1, P7, 1e6"),
        "p.inp:26:4: *DLOAD: load type P7 is not implemented in the static solve of a preload (read: GRAV, P on \
         shells, P1 … P6 on solid faces); ignoring it would change the prestressed modes"
    );
    assert_eq!(
        refused(CUBE, "1, P1NU, 1e6"),
        "p.inp:26:4: *DLOAD: load type P1NU is not implemented in the static solve of a preload (read: GRAV, P on \
         shells, P1 … P6 on solid faces); ignoring it would change the prestressed modes"
    );
    assert_eq!(
        refused(STRIP, "E, EDNOR1, 1e3"),
        "p.inp:24:4: *DLOAD: load type EDNOR1 is not implemented in the static solve of a preload (read: GRAV, P \
         on shells, P1 … P6 on solid faces); ignoring it would change the prestressed modes"
    );
    assert_eq!(
        refused(CUBE, "1, P, 1e6"),
        "p.inp:26:4: *DLOAD: load type P is the pressure on a shell (S3, S4, S4R, S6, S8, S8R), and element 1 is a \
         C3D8 (the faces of a solid take P1 … P6)"
    );
    assert_eq!(
        refused(STRIP, "E, P2, 1e3"),
        "p.inp:24:4: *DLOAD: load type P2 is a pressure on a face of a solid element, and element 1 is a S4 (a \
         shell's pressure is P)"
    );
    let tet = "*NODE\n1,0,0,0\n2,1,0,0\n3,0,1,0\n4,0,0,1\n*ELEMENT, TYPE=C3D4, ELSET=E\n1,1,2,3,4\n\
               *MATERIAL,NAME=S\n*ELASTIC\n2.1e11,0.3\n*DENSITY\n7850\n*SOLID SECTION,ELSET=E,MATERIAL=S\n\
               *BOUNDARY\n1,1,3\n2,1,3\n3,1,3\n";
    assert_eq!(
        refused(tet, "E, P5, 1e3"),
        "p.inp:21:4: *DLOAD: element 1 is a C3D4 and has no face 5 (load type P5): its faces are 1 … 4"
    );
    assert_eq!(refused(CUBE, "1, P2"), "p.inp:26:1: *DLOAD: missing pressure value");
    assert_eq!(refused(CUBE, "9, P2, 1e6"), "p.inp:26:1: *DLOAD: element 9 is not defined");
}
