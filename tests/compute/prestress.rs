//! Prestressed modes (issue #19): the linear static solve, the stress stiffness of its state
//! and the modes of K + K_σ, against closed forms; equilibrium of the reactions; the
//! refusals (buckling, a cable in compression) with their exact messages.

use deckspec::element::ElementStress;
use deckspec::input::parse_inp_str;
use deckspec::model::{Dof, ElementType, LoadCase, Model, Property};
use deckspec::modes::{ModalOptions, analyse_prestressed};
use std::f64::consts::PI;
use std::fmt::Write as _;

const E: f64 = 2.1e11;
const RHO: f64 = 7850.0;
const G: f64 = 9.80665;

fn opts(modes: usize) -> ModalOptions {
    let mut o = ModalOptions::default();
    o.eigen.modes = modes;
    o
}

/// A pinned–pinned column along z, length `l`, `n` elements of `kind` (B33, B31, or B32/B32R
/// with midside nodes), RECT 0.1 × 0.05 (weak-axis I = 0.1·0.05³/12); base held in x y z and
/// torsion, top held in x y (free to shorten). The quadratic beams are made from a B31 deck
/// of 2n elements (this branch's reader does not read B32 yet): every two B31 become one
/// B32 over their three nodes, same section and material.
fn column(kind: &str, n: usize, l: f64) -> Model {
    let quadratic = kind.starts_with("B32");
    let (segments, read_as) = if quadratic { (2 * n, "B31") } else { (n, kind) };
    let nodes = segments + 1;
    let mut s = String::from("*NODE\n");
    for i in 0..nodes {
        writeln!(s, "{}, 0, 0, {}", i + 1, l * i as f64 / segments as f64).expect("writing to a String");
    }
    writeln!(s, "*ELEMENT, TYPE={read_as}, ELSET=COL").expect("writing to a String");
    for e in 0..segments {
        writeln!(s, "{}, {}, {}", e + 1, e + 1, e + 2).expect("writing to a String");
    }
    write!(
        s,
        "*MATERIAL, NAME=STEEL\n*ELASTIC\n{E}, 0.3\n*DENSITY\n{RHO}\n\
         *BEAM SECTION, ELSET=COL, MATERIAL=STEEL, SECTION=RECT\n0.1, 0.05\n1, 0, 0\n\
         *BOUNDARY\n1, 1, 3\n1, 6, 6\n{nodes}, 1, 2\n*STEP\n*FREQUENCY\n4\n*END STEP\n"
    )
    .expect("writing to a String");
    let mut model = parse_inp_str(&s, "column.inp").expect("column deck");
    if quadratic {
        let kind = if kind == "B32" { ElementType::B32 } else { ElementType::B32R };
        model.elements.truncate(n);
        for (e, el) in model.elements.iter_mut().enumerate() {
            el.kind = kind;
            el.nodes = vec![2 * e, 2 * e + 1, 2 * e + 2];
        }
    }
    model
}

const AREA: f64 = 0.1 * 0.05;
const I_WEAK: f64 = 0.1 * 0.05 * 0.05 * 0.05 / 12.0;

fn euler_load(l: f64) -> f64 {
    PI * PI * E * I_WEAK / (l * l)
}

fn euler_f0(l: f64) -> f64 {
    (PI / l).powi(2) * (E * I_WEAK / (RHO * AREA)).sqrt() / (2.0 * PI)
}

/// f1² of the column under the axial force `p` (N, compression positive) on its top node.
fn column_f1(kind: &str, n: usize, l: f64, p: f64) -> (f64, Vec<ElementStress>) {
    let model = column(kind, n, l);
    let top = model.nodes.len() - 1;
    let case = LoadCase::new("column").with_nodal(top, Dof::Uz, -p);
    let (modal, state) = analyse_prestressed(&model, &case, &opts(2)).expect("prestressed modes");
    (modal.frequency_hz(0), state.element_stress)
}

#[test]
fn euler_column_frequency_falls_and_rises_with_the_axial_load_as_the_closed_form() {
    // Closed form (pinned–pinned Euler–Bernoulli column, the buckling shape is the first mode
    // shape): f² = f0² (1 − P/P_cr). 20 B33 elements on L = 5 m: the Hermite beam with its
    // consistent mass and consistent geometric stiffness converges as h⁴, the measured
    // deviation is 0.6–3.4e-6 at these loads (printed); the brief's tolerance 0.5 % on f² is
    // kept as the bound, which a wrong K_σ (a factor, a sign, a missing term) breaks by far.
    let l = 5.0;
    let (pcr, f0) = (euler_load(l), euler_f0(l));
    for ratio in [0.25, 0.5, 0.75, -0.5] {
        let (f, stress) = column_f1("B33", 20, l, ratio * pcr);
        let exact = f0 * f0 * (1.0 - ratio);
        let dev = (f * f - exact) / exact;
        eprintln!("B33 × 20, P = {ratio} P_cr: f1 = {f:.6} Hz, f² deviation {dev:.3e}");
        assert!(dev.abs() < 5e-3, "P = {ratio} P_cr: f1 = {f} Hz, f² off by {dev:e}");
        // the static axial force is the applied one in every element (statically determinate)
        for s in &stress {
            let ElementStress::Axial(n) = s else { panic!("B33 gives an axial force, not {s:?}") };
            assert!((n + ratio * pcr).abs() < 1e-9 * pcr, "N = {n}");
        }
    }
}

#[test]
fn quadratic_and_timoshenko_beams_take_the_same_stress_stiffness() {
    // B31 (20 elements) and B32 (10 elements): the closed form is Euler–Bernoulli's; shear
    // flexibility at L/h = 100 lowers f0 and P_cr by O((h/L)²·E/G) ≈ 3e-4 (Timoshenko), so
    // 0.5 % on f² at P = 0.5 P_cr holds with room; a missing or doubled K_σ is off by 50 %.
    let l = 5.0;
    let (pcr, f0) = (euler_load(l), euler_f0(l));
    for (kind, n) in [("B31", 20), ("B32", 10), ("B32R", 10)] {
        let (f, stress) = column_f1(kind, n, l, 0.5 * pcr);
        let exact = 0.5 * f0 * f0;
        let dev = (f * f - exact) / exact;
        eprintln!("{kind} × {n}, P = 0.5 P_cr: f1 = {f:.6} Hz, f² deviation {dev:.3e}");
        assert!(dev.abs() < 5e-3, "{kind}: f1 = {f} Hz, f² off by {dev:e}");
        for s in &stress {
            let forces: Vec<f64> = match s {
                ElementStress::Axial(n) => vec![*n],
                ElementStress::Axial3(n) => n.to_vec(),
                other => panic!("a beam gives an axial force, not {other:?}"),
            };
            for n in forces {
                assert!((n + 0.5 * pcr).abs() < 1e-8 * pcr, "{kind}: N = {n}");
            }
        }
    }
}

#[test]
fn a_column_beyond_its_euler_load_is_refused_with_the_buckling_factor() {
    // P = 1.25 P_cr: the loads buckle the column at 1/1.25 = 0.8 of their value; the discrete
    // P_cr of 20 B33 elements is above Euler's by < 1e-6, so the 4-digit estimate is 0.8000.
    let l = 5.0;
    let model = column("B33", 20, l);
    let top = model.nodes.len() - 1;
    let case = LoadCase::new("column").with_nodal(top, Dof::Uz, -1.25 * euler_load(l));
    let err = analyse_prestressed(&model, &case, &opts(2)).expect_err("must be refused").to_string();
    assert_eq!(
        err,
        "load case `column`: K + K_σ is not positive definite, the preload is beyond a buckling load: \
         lowest buckling factor estimate 0.8000 (the loads times 0.8000 make K + K_σ singular); no modes \
         are computed about an unstable state"
    );
}

/// A point mass `m` on a vertical cable of length `l` hanging from node 1 at the origin; with
/// `cable` its section is a cable (`*NO COMPRESSION`, set on the model: this branch's reader
/// refuses a cable without an initial stress, which the static state now gives).
fn hanging_mass(cable: bool) -> Model {
    let s = "*NODE\n1, 0, 0, 0\n2, 0, 0, -10\n*ELEMENT, TYPE=T3D2, ELSET=C\n1, 1, 2\n\
         *ELEMENT, TYPE=MASS, ELSET=M\n2, 2\n\
         *MATERIAL, NAME=ROPE\n*ELASTIC\n2e11, 0.3\n*DENSITY\n1e-3\n\
         *SOLID SECTION, ELSET=C, MATERIAL=ROPE\n1e-4\n*MASS, ELSET=M\n1000\n\
         *BOUNDARY\n1, 1, 3\n*STEP\n*FREQUENCY\n3\n*END STEP\n";
    let mut model = parse_inp_str(s, "pendulum.inp").expect("pendulum deck");
    if cable {
        for p in &mut model.properties {
            if let Property::Truss { cable, .. } = p {
                *cable = true;
            }
        }
    }
    model
}

#[test]
fn a_mass_hanging_on_a_cable_under_gravity_swings_as_a_pendulum() {
    // Closed forms: the two pendulum modes √(g/L)/2π (lateral stiffness T/L, T = m g) and
    // the axial mode √(EA/(L m))/2π. The cable's own mass (1e-6 kg against 1000 kg) and its
    // weight in T shift them by ~1e-9; the solver's residual tolerance is 1e-10: asserted to
    // 1e-6 (the brief's bound 0.1 % is far looser). The cable carries no initial stress: its
    // tension comes from the static state alone.
    let (l, m, ea) = (10.0, 1000.0, 2e11 * 1e-4);
    for cable in [false, true] {
        let model = hanging_mass(cable);
        let case = LoadCase::new("gravity").with_gravity([0.0, 0.0, -G]);
        let (modal, state) = analyse_prestressed(&model, &case, &opts(3)).expect("prestressed modes");
        let pendulum = (G / l).sqrt() / (2.0 * PI);
        let axial = (ea / (l * m)).sqrt() / (2.0 * PI);
        let got: Vec<f64> = (0..3).map(|i| modal.frequency_hz(i)).collect();
        eprintln!("pendulum (cable {cable}): {got:?} against {pendulum}, {pendulum}, {axial}");
        for (f, exact) in got.iter().zip([pendulum, pendulum, axial]) {
            assert!((f - exact).abs() < 1e-6 * exact, "f = {f} Hz, closed form {exact} Hz");
        }
        // equilibrium: the support carries the weight, m g + the cable's ρ A L g
        let weight = (m + 1e-3 * 1e-4 * l) * G;
        let rz: f64 = state.reactions.iter().filter(|r| r.dof == Dof::Uz).map(|r| r.value).sum();
        assert!((rz - weight).abs() < 1e-9 * weight, "R_z = {rz} N, weight {weight} N");
        for r in state.reactions.iter().filter(|r| r.dof != Dof::Uz) {
            assert!(r.value.abs() < 1e-9 * weight, "{r:?}");
        }
        // the static stretch m g L/(EA) (plus half the cable's own weight)
        let uz = state.displacements[1][2];
        assert!((uz + m * G * l / ea).abs() < 1e-6 * m * G * l / ea, "u_z = {uz} m");
    }
}

#[test]
fn a_cable_the_loads_compress_is_refused_with_its_force() {
    let model = hanging_mass(true);
    let case = LoadCase::new("up").with_gravity([0.0, 0.0, G]);
    let err = analyse_prestressed(&model, &case, &opts(3)).expect_err("must be refused").to_string();
    assert_eq!(
        err,
        "pendulum.inp:5:1: element 1: cable (*NO COMPRESSION) in compression in load case `up`: \
         T = -9.806650e3 N (initial 0.000000e0 N, static -9.806650e3 N); a cable needs T > 0"
    );
}

/// A truss string of `n` T3D2 along x, length `l` (m), A = 1e-4 m², E = 2e11 Pa, both ends
/// held in x y z.
fn string_model(n: usize, l: f64) -> Model {
    let mut s = String::from("*NODE\n");
    for i in 0..=n {
        writeln!(s, "{}, {}, 0, 0", i + 1, l * i as f64 / n as f64).expect("writing to a String");
    }
    s.push_str("*ELEMENT, TYPE=T3D2, ELSET=S\n");
    for e in 0..n {
        writeln!(s, "{}, {}, {}", e + 1, e + 1, e + 2).expect("writing to a String");
    }
    write!(
        s,
        "*MATERIAL, NAME=W\n*ELASTIC\n2e11, 0.3\n*DENSITY\n{RHO}\n*SOLID SECTION, ELSET=S, MATERIAL=W\n1e-4\n\
         *BOUNDARY\n1, 1, 3\n{}, 1, 3\n*STEP\n*FREQUENCY\n4\n*END STEP\n",
        n + 1
    )
    .expect("writing to a String");
    parse_inp_str(&s, "string.inp").expect("string deck")
}

#[test]
fn a_static_state_that_moves_a_node_by_more_than_a_hundredth_of_the_model_is_a_warning() {
    // The string of the test above, its end moved by 5 mm (0.05 % of its 10 m): no warning.
    // Moved by 0.2 m (2 %): the linear theory of the prestressed modes is stretched, and the
    // warning names the node and the two lengths (exact text).
    let model = string_model(40, 10.0);
    let about = |w: &&deckspec::model::Diagnostic| w.message.contains("static state");
    let case = LoadCase::new("stretch").with_prescribed(40, Dof::Ux, 0.005);
    let (modal, _) = analyse_prestressed(&model, &case, &opts(4)).expect("prestressed modes");
    assert!(!modal.warnings.iter().any(|w| about(&w)), "{:?}", modal.warnings);
    let case = LoadCase::new("stretch").with_prescribed(40, Dof::Ux, 0.2);
    let (modal, _) = analyse_prestressed(&model, &case, &opts(4)).expect("prestressed modes");
    let w: Vec<String> = modal.warnings.iter().filter(about).map(ToString::to_string).collect();
    assert_eq!(
        w,
        [
            "warning: node 41: the static state of load case `stretch` moves this node by 2.0000e-1 m, 2.0 % of \
          the model's size (1.0000e1 m): the prestressed modes use K + K_σ about the undeformed shape (small \
          displacements), which holds only for displacements small against the model; a geometrically \
          nonlinear static step (NLGEOM, not read) or a code that adds the static displacements' stiffness \
          (CalculiX) gives other frequencies here"
        ]
    );
}

#[test]
fn a_string_tensioned_by_moving_its_end_has_the_string_modes() {
    // A truss string of 40 elements along x, L = 10 m, EA = 2e7 N, both ends held; the end
    // is moved by δ = 5 mm: T = EA δ/L = 1e4 N, f_n = n/(2L) √(T/μ), μ = ρA. The consistent
    // mass of linear elements raises ω_n² by (n π h/L)²/12 relative: 5e-4 for n = 1 and 2e-3
    // for n = 2 on ω², half of that on f; asserted to 0.1 % for n = 1 and 0.2 % for n = 2.
    let (n, l) = (40, 10.0);
    let model = string_model(n, l);
    let case = LoadCase::new("stretch").with_prescribed(n, Dof::Ux, 0.005);
    let (modal, state) = analyse_prestressed(&model, &case, &opts(4)).expect("prestressed modes");
    let t = 2e7 * 0.005 / l;
    let c = (t / (RHO * 1e-4)).sqrt();
    let got: Vec<f64> = (0..4).map(|i| modal.frequency_hz(i)).collect();
    eprintln!("string: {got:?}, f1 = {}", c / (2.0 * l));
    for (i, f) in got.iter().enumerate() {
        let order = 1 + i / 2;
        let exact = order as f64 * c / (2.0 * l);
        let tol = if order == 1 { 1e-3 } else { 2e-3 };
        assert!((f - exact).abs() < tol * exact, "mode {i}: f = {f} Hz, closed form {exact} Hz");
    }
    for s in &state.element_stress {
        let ElementStress::Axial(force) = s else { panic!("a truss gives an axial force") };
        assert!((force - t).abs() < 1e-9 * t, "T = {force} N");
    }
    let rx: Vec<f64> = state.reactions.iter().filter(|r| r.dof == Dof::Ux).map(|r| r.value).collect();
    assert_eq!(rx.len(), 2);
    assert!((rx[0] + t).abs() < 1e-9 * t && (rx[1] - t).abs() < 1e-9 * t, "{rx:?}");
}

#[test]
fn a_prescribed_value_on_a_free_dof_and_a_load_nothing_elastic_carries_are_refused() {
    let model = hanging_mass(false);
    let case = LoadCase::new("bad").with_prescribed(1, Dof::Ux, 0.01);
    let err = analyse_prestressed(&model, &case, &opts(3)).expect_err("must be refused").to_string();
    assert_eq!(
        err,
        "pendulum.inp:3:1: node 2: load case `bad`: a prescribed ux = 0.01 needs a supported DOF \
         (*BOUNDARY), and node 2 ux is not one"
    );
    let case = LoadCase::new("side").with_gravity([0.0, 0.0, -G]).with_nodal(1, Dof::Ux, 10.0);
    let err = analyse_prestressed(&model, &case, &opts(3)).expect_err("must be refused").to_string();
    assert_eq!(
        err,
        "pendulum.inp:3:1: node 2: load case `side`: node 2 ux carries a load (1e1) but has no elastic \
         stiffness (only the tension of trusses or cables holds it); linear statics cannot carry it: add \
         bracing or move the load"
    );
}

/// A simply supported square plate a = b = 1 m, h = 10 mm, `n` × `n` S4 elements in the
/// x-y plane: w = 0 on all edges, ux = 0 on x = 0, uy = 0 at the origin (free to expand
/// sideways), and the uniform compression `nx` (N/m) on the edge x = a as consistent nodal
/// forces.
fn plate(n: usize, nx: f64, triangles: bool) -> (Model, LoadCase) {
    let mut s = String::from("*NODE\n");
    let id = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..=n {
        for i in 0..=n {
            writeln!(s, "{}, {}, {}, 0", id(i, j), i as f64 / n as f64, j as f64 / n as f64)
                .expect("writing to a String");
        }
    }
    s.push_str(if triangles { "*ELEMENT, TYPE=S3, ELSET=P\n" } else { "*ELEMENT, TYPE=S4, ELSET=P\n" });
    for j in 0..n {
        for i in 0..n {
            if triangles {
                let k = 2 * (j * n + i);
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                writeln!(s, "{}, {a}, {b}, {c}\n{}, {a}, {c}, {d}", k + 1, k + 2)
                    .expect("writing to a String");
                continue;
            }
            writeln!(
                s,
                "{}, {}, {}, {}, {}",
                j * n + i + 1,
                id(i, j),
                id(i + 1, j),
                id(i + 1, j + 1),
                id(i, j + 1)
            )
            .expect("writing to a String");
        }
    }
    write!(s, "*MATERIAL, NAME=STEEL\n*ELASTIC\n{E}, 0.3\n*DENSITY\n{RHO}\n*SHELL SECTION, ELSET=P, MATERIAL=STEEL\n0.01\n*BOUNDARY\n")
        .expect("writing to a String");
    for j in 0..=n {
        for i in 0..=n {
            if i == 0 || j == 0 || i == n || j == n {
                writeln!(s, "{}, 3, 3", id(i, j)).expect("writing to a String");
            }
            if i == 0 {
                writeln!(s, "{}, 1, 1", id(i, j)).expect("writing to a String");
            }
        }
    }
    s.push_str("1, 2, 2\n*STEP\n*FREQUENCY\n2\n*END STEP\n");
    let model = parse_inp_str(&s, "plate.inp").expect("plate deck");
    let mut case = LoadCase::new("edge compression");
    for j in 0..=n {
        let share = if j == 0 || j == n { 0.5 } else { 1.0 };
        case = case.with_nodal(id(n, j) - 1, Dof::Ux, -nx * share / n as f64);
    }
    (model, case)
}

#[test]
fn a_simply_supported_plate_under_in_plane_compression_softens_as_the_closed_form() {
    // Closed form (Kirchhoff plate, simply supported, uniform Nx; the (1,1) mode is both the
    // buckling and the vibration shape): ω₁₁² = π⁴D(2/a²)²/(ρh) − Nx π²/(a² ρh), so
    // f² = f0²(1 − Nx/N_cr), N_cr = 4π²D/a² for a = b. The membrane state is uniform (the
    // S4 membrane passes the patch test: Nxx = −Nx to 1e-9, Nyy = Nxy = 0). Convergence study
    // (measured): on 12 × 12 S4 f² is off the closed form by +1.35e-2 / +1.62e-2 / +2.15e-2 at
    // Nx = 0 / 0.25 / 0.5 N_cr and f²/f0² of the mesh off 1 − Nx/N_cr by +2.6e-3 / +7.8e-3;
    // on 24 × 24 by +8.4e-4 / +7.0e-4 / +4.2e-4 and −1.4e-4 / −4.2e-4. Asserted on 24 × 24 to
    // 2e-3 for both (the mesh error, with margin); a missing K_σ is off by 100 % at
    // Nx = 0.5 N_cr, a wrong sign by 200 %.
    let n = 24;
    let (h, nu) = (0.01, 0.3);
    let d = E * h * h * h / (12.0 * (1.0 - nu * nu));
    let f0 = PI * PI * 2.0 * (d / (RHO * h)).sqrt() / (2.0 * PI);
    let ncr = 4.0 * PI * PI * d;
    // 4 modes: (1,1), the pair (2,1)/(1,2) (equal when unloaded) and (2,2), not cut in a pair
    let mut f0_mesh = f64::NAN;
    for ratio in [0.0, 0.25, 0.5] {
        let (model, case) = plate(n, ratio * ncr, false);
        let (modal, state) = analyse_prestressed(&model, &case, &opts(4)).expect("prestressed modes");
        let f = modal.frequency_hz(0);
        if ratio == 0.0 {
            f0_mesh = f;
        }
        let dev = (f * f - f0 * f0 * (1.0 - ratio)) / (f0 * f0 * (1.0 - ratio));
        let ratio_dev = (f * f / (f0_mesh * f0_mesh) - (1.0 - ratio)) / (1.0 - ratio);
        eprintln!(
            "S4 {n} × {n}, Nx = {ratio} N_cr: f1 = {f:.5} Hz, f² against the closed form {dev:.3e}, \
             f²/f0² of the mesh against 1 − Nx/N_cr {ratio_dev:.3e}"
        );
        assert!(dev.abs() < 2e-3, "Nx = {ratio} N_cr: f1 = {f} Hz, f² off by {dev:e}");
        assert!(ratio_dev.abs() < 2e-3, "Nx = {ratio} N_cr: f²/f0² off by {ratio_dev:e}");
        for s in &state.element_stress {
            let ElementStress::Membrane(res) = s else {
                panic!("an S4 gives membrane resultants, not {s:?}")
            };
            for r in res {
                assert!((r[0] + ratio * ncr).abs() <= 1e-9 * ncr, "Nxx = {}", r[0]);
                assert!(r[1].abs() <= 1e-9 * ncr && r[2].abs() <= 1e-9 * ncr, "{r:?}");
            }
        }
    }
}

#[test]
fn the_triangle_shell_takes_the_same_membrane_stress_stiffness() {
    // The plate above on 24 × 24 × 2 S3 (DKT bending, constant-strain membrane): the same
    // closed form; the membrane state is uniform (constant strain, exact), so only the
    // bending and the linear-w stress stiffness discretisation differ. Measured: f² off the
    // closed form by +3.9e-3 (unloaded) and +3.8e-3 (Nx = 0.5 N_cr), f²/f0² of the mesh off
    // 1 − Nx/N_cr by −1.8e-4; asserted to 6e-3 and 1e-3. The resultants are in each
    // triangle's own frame (e1 along its first edge, the diagonal for half of them): the
    // invariants are checked, Nxx + Nyy = −Nx and Nxx·Nyy − Nxy² = 0 (uniaxial).
    let n = 24;
    let (h, nu) = (0.01, 0.3);
    let d = E * h * h * h / (12.0 * (1.0 - nu * nu));
    let f0 = PI * PI * 2.0 * (d / (RHO * h)).sqrt() / (2.0 * PI);
    let ncr = 4.0 * PI * PI * d;
    let mut f0_mesh = f64::NAN;
    for ratio in [0.0, 0.5] {
        let (model, case) = plate(n, ratio * ncr, true);
        let (modal, state) = analyse_prestressed(&model, &case, &opts(4)).expect("prestressed modes");
        let f = modal.frequency_hz(0);
        if ratio == 0.0 {
            f0_mesh = f;
        }
        let dev = (f * f - f0 * f0 * (1.0 - ratio)) / (f0 * f0 * (1.0 - ratio));
        let ratio_dev = (f * f / (f0_mesh * f0_mesh) - (1.0 - ratio)) / (1.0 - ratio);
        eprintln!(
            "S3 {n} × {n} × 2, Nx = {ratio} N_cr: f1 = {f:.5} Hz, f² against the closed form {dev:.3e}, \
             f²/f0² of the mesh against 1 − Nx/N_cr {ratio_dev:.3e}"
        );
        assert!(dev.abs() < 6e-3, "Nx = {ratio} N_cr: f1 = {f} Hz, f² off by {dev:e}");
        assert!(ratio_dev.abs() < 1e-3, "Nx = {ratio} N_cr: f²/f0² off by {ratio_dev:e}");
        for s in &state.element_stress {
            let ElementStress::Membrane(res) = s else {
                panic!("an S3 gives membrane resultants, not {s:?}")
            };
            assert_eq!(res.len(), 1);
            let [nxx, nyy, nxy] = res[0];
            assert!((nxx + nyy + ratio * ncr).abs() <= 1e-9 * ncr, "{:?}", res[0]);
            assert!((nxx * nyy - nxy * nxy).abs() <= 1e-9 * ncr * ncr, "{:?}", res[0]);
        }
    }
}

#[test]
fn loaded_offset_shells_are_refused() {
    let (mut model, case) = plate(4, 1e3, false);
    for p in &mut model.properties {
        if let Property::Shell { offset, .. } = p {
            *offset = 0.5;
        }
    }
    let err = analyse_prestressed(&model, &case, &opts(2)).expect_err("must be refused").to_string();
    assert_eq!(
        err,
        "plate.inp:28:1: element 1: the static state strains this S4 shell with a *SHELL SECTION OFFSET of \
         0.5: the stress stiffness of offset shells is not verified yet and is refused"
    );
    // an S8R plate with an offset: refused the same way
    let (mut model, case) = plate8(2, 1e3, "S8R");
    for p in &mut model.properties {
        if let Property::Shell { offset, .. } = p {
            *offset = 0.5;
        }
    }
    let err = analyse_prestressed(&model, &case, &opts(2)).expect_err("must be refused").to_string();
    assert_eq!(
        err,
        "plate8.inp:24:1: element 1: the static state strains this S8R shell with a *SHELL SECTION OFFSET of \
         0.5: the stress stiffness of offset shells is not verified yet and is refused"
    );
}

/// The plate of [`plate`] on `n` × `n` 8-node shells (`kind` S8R or S8), the edge load as
/// the consistent nodal forces of the quadratic edges (1/6, 4/6, 1/6 of each element's share).
fn plate8(n: usize, nx: f64, kind: &str) -> (Model, LoadCase) {
    let m = 2 * n;
    let id = |i: usize, j: usize| j * (m + 1) + i + 1;
    let mut s = String::from("*NODE\n");
    for j in 0..=m {
        for i in 0..=m {
            if i % 2 == 1 && j % 2 == 1 {
                continue;
            }
            writeln!(s, "{}, {}, {}, 0", id(i, j), i as f64 / m as f64, j as f64 / m as f64)
                .expect("writing to a String");
        }
    }
    writeln!(s, "*ELEMENT, TYPE={kind}, ELSET=P").expect("writing to a String");
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (2 * i, 2 * j);
            writeln!(
                s,
                "{}, {}, {}, {}, {}, {}, {}, {}, {}",
                j * n + i + 1,
                id(x, y),
                id(x + 2, y),
                id(x + 2, y + 2),
                id(x, y + 2),
                id(x + 1, y),
                id(x + 2, y + 1),
                id(x + 1, y + 2),
                id(x, y + 1)
            )
            .expect("writing to a String");
        }
    }
    write!(s, "*MATERIAL, NAME=STEEL\n*ELASTIC\n{E}, 0.3\n*DENSITY\n{RHO}\n*SHELL SECTION, ELSET=P, MATERIAL=STEEL\n0.01\n*BOUNDARY\n")
        .expect("writing to a String");
    for j in 0..=m {
        for i in 0..=m {
            if i % 2 == 1 && j % 2 == 1 {
                continue;
            }
            if i == 0 || j == 0 || i == m || j == m {
                writeln!(s, "{}, 3, 3", id(i, j)).expect("writing to a String");
            }
            // the hard simple support of a Reissner–Mindlin plate: the rotation about the
            // edge's normal in the plane held too (the soft one has a boundary layer that
            // lowers f² by O(h/a), 1e-2 here: measured −1.1e-2 unloaded on 8 × 8, −9.6e-3 on
            // 12 × 12)
            if i == 0 || i == m {
                writeln!(s, "{}, 4, 4", id(i, j)).expect("writing to a String");
            }
            if j == 0 || j == m {
                writeln!(s, "{}, 5, 5", id(i, j)).expect("writing to a String");
            }
            if i == 0 {
                writeln!(s, "{}, 1, 1", id(i, j)).expect("writing to a String");
            }
        }
    }
    s.push_str("1, 2, 2\n*STEP\n*FREQUENCY\n2\n*END STEP\n");
    let model = parse_inp_str(&s, "plate8.inp").expect("plate deck");
    let index = |id: usize| model.nodes.iter().position(|p| p.id.0 == id as u64).expect("node");
    let mut case = LoadCase::new("edge compression");
    for j in 0..=m {
        // a corner node of the edge takes 1/6 of each element edge it ends, a midside 4/6
        let share = if j % 2 == 1 {
            4.0 / 6.0
        } else if j == 0 || j == m {
            1.0 / 6.0
        } else {
            2.0 / 6.0
        };
        case = case.with_nodal(index(id(m, j)), Dof::Ux, -nx * share / n as f64);
    }
    (model, case)
}

#[test]
fn a_simply_supported_s8r_plate_under_in_plane_compression_softens_as_the_closed_form() {
    // The plate of the S4 test above on 12 × 12 S8R with the hard simple support (see
    // `plate8`): the Kirchhoff closed form f² = f0²(1 − Nx/N_cr), N_cr = 4π²D/a², and the
    // membrane state uniform (the consistent edge load and the serendipity membrane pass the
    // patch test: Nxx = −Nx, Nyy = Nxy = 0 at every point). S8R is a Reissner–Mindlin plate:
    // to first order in k²h² (k² = 2π²/a², the (1,1) mode) the shear flexibility lowers N_cr
    // by δ = k²h²/(6κ(1 − ν)) = 5.6e-4 (κ = 5/6) and ω² by k²h²(1/12 + 1/(6κ(1 − ν))) =
    // 7.3e-4, so f²/f0² of the mesh is (1 − r/(1 − δ)) for r = Nx/N_cr: off 1 − r by
    // −rδ/(1 − r). Measured (12 × 12): f² against Kirchhoff −7.1e-4 / −9.0e-4 / −1.26e-3 at
    // r = 0 / 0.25 / 0.5 (asserted < 1.5e-3), f²/f0² against 1 − r −1.83e-4 / −5.49e-4,
    // against the Mindlin prediction +5e-6 / +1.5e-5 (asserted to 5e-5: the mesh error; on
    // 8 × 8 +3.8e-5 / +1.15e-4). A missing K_σ is off by 100 % at r = 0.5.
    let n = 12;
    let (h, nu) = (0.01, 0.3);
    let d = E * h * h * h / (12.0 * (1.0 - nu * nu));
    let f0 = PI * PI * 2.0 * (d / (RHO * h)).sqrt() / (2.0 * PI);
    let ncr = 4.0 * PI * PI * d;
    let delta = 2.0 * PI * PI * h * h / (6.0 * (5.0 / 6.0) * (1.0 - nu));
    let mut f0_mesh = f64::NAN;
    for ratio in [0.0, 0.25, 0.5] {
        let (model, case) = plate8(n, ratio * ncr, "S8R");
        let (modal, state) = analyse_prestressed(&model, &case, &opts(4)).expect("prestressed modes");
        let f = modal.frequency_hz(0);
        if ratio == 0.0 {
            f0_mesh = f;
        }
        let dev = (f * f - f0 * f0 * (1.0 - ratio)) / (f0 * f0 * (1.0 - ratio));
        let ratio_dev = (f * f / (f0_mesh * f0_mesh) - (1.0 - ratio)) / (1.0 - ratio);
        let mindlin = -ratio * delta / (1.0 - ratio);
        eprintln!(
            "S8R {n} × {n}, Nx = {ratio} N_cr: f1 = {f:.5} Hz, f² against the closed form {dev:.3e}, \
             f²/f0² of the mesh against 1 − Nx/N_cr {ratio_dev:.3e} (Mindlin {mindlin:.3e})"
        );
        assert!(dev.abs() < 1.5e-3, "Nx = {ratio} N_cr: f1 = {f} Hz, f² off by {dev:e}");
        assert!((ratio_dev - mindlin).abs() < 5e-5, "Nx = {ratio} N_cr: f²/f0² off by {ratio_dev:e}");
        for s in state.element_stress.iter().filter(|_| ratio > 0.0) {
            let ElementStress::Membrane(res) = s else {
                panic!("an S8R gives membrane resultants, not {s:?}")
            };
            assert_eq!(res.len(), 4, "2 × 2 points");
            for r in res {
                assert!((r[0] + ratio * ncr).abs() <= 1e-9 * ncr, "Nxx = {}", r[0]);
                assert!(r[1].abs() <= 1e-9 * ncr && r[2].abs() <= 1e-9 * ncr, "{r:?}");
            }
        }
    }
}

#[test]
fn a_loaded_solid_runs_and_a_loaded_nastran_bar_is_refused_by_name() {
    // a C3D8 cube on its base under gravity: its stress stiffness now enters (issue #19), and
    // the base reactions carry its weight ρ g V (V = 1 m³) to rounding
    let deck = "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0,0,1\n6,1,0,1\n7,1,1,1\n8,0,1,1\n\
                *ELEMENT, TYPE=C3D8, ELSET=CUBE\n1, 1, 2, 3, 4, 5, 6, 7, 8\n\
                *MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n\
                *SOLID SECTION, ELSET=CUBE, MATERIAL=STEEL\n\
                *BOUNDARY\n1, 1, 3\n2, 1, 3\n3, 1, 3\n4, 1, 3\n*STEP\n*FREQUENCY\n2\n*END STEP\n";
    let model = parse_inp_str(deck, "cube.inp").expect("cube deck");
    let case = LoadCase::new("self-weight").with_gravity([0.0, 0.0, -G]);
    let (_, state) = analyse_prestressed(&model, &case, &opts(2)).expect("a loaded solid now runs");
    let rz: f64 = state.reactions.iter().filter(|r| r.dof == Dof::Uz).map(|r| r.value).sum();
    assert!((rz - RHO * G).abs() <= 1e-9 * RHO * G, "ΣRz {rz} against ρgV {}", RHO * G);
    assert!(matches!(&state.element_stress[0], ElementStress::Solid(points) if points.len() == 8));
    // a moment on a node only the solid reaches: it has no rotations, the load would be lost
    let case = LoadCase::new("twist").with_nodal(6, Dof::Rx, 5.0);
    let err = deckspec::statics::solve_static(&model, &case, model.size()).expect_err("refused").to_string();
    assert_eq!(
        err,
        "cube.inp:8:1: node 7: load case `twist`: the load rx = 5 acts on a DOF node 7 does not have (only solid \
         elements reach it, and they carry no rotations)"
    );
    // a Nastran CBAR cantilever under a tip load: its bar formulation has no stress stiffness yet
    let mut bdf = String::from(
        "SOL 103\nCEND\nSPC = 1\nBEGIN BULK\nMAT1,1,2.1+11,,.3,7850.\nPBAR,1,1,.01,1.-5,1.-5,2.-5\n",
    );
    for i in 0..=2 {
        writeln!(bdf, "GRID,{},,{}.,0.,0.", i + 1, i).expect("writing to a String");
    }
    for i in 0..2 {
        writeln!(bdf, "CBAR,{},1,{},{},0.,1.,0.", i + 1, i + 1, i + 2).expect("writing to a String");
    }
    bdf.push_str("SPC1,1,123456,1\n");
    let model = deckspec::input::parse_bdf_str(&bdf, "bar.bdf").expect("bar deck");
    let case = LoadCase::new("tip").with_nodal(2, Dof::Uz, -1e3);
    let err = analyse_prestressed(&model, &case, &opts(2)).expect_err("must be refused").to_string();
    assert_eq!(
        err,
        "bar.bdf:10:1: element 1: the static state strains this CBAR element, and the stress stiffness of \
         Nastran CBAR elements is not implemented yet: prestressed modes of models whose CBAR elements carry \
         load are refused"
    );
}

/// The modes `deckspec::modes::analyse` gives a model read with a preload step, and those of
/// the same model without it but with `case` given through the API: the reader hookup must
/// give the same numbers (same static state, same K + K_σ).
fn reader_and_api_agree(
    deck: &str,
    case: &LoadCase,
    modes: usize,
) -> (Vec<f64>, deckspec::statics::StaticState) {
    let model = parse_inp_str(deck, "preload.inp").expect("preload deck");
    let read = model.preload.clone().expect("the deck's static step is the preload");
    assert_eq!(read.key(), case.key(), "the reader's load case {read:?}");
    let via_reader = deckspec::modes::analyse(&model, &opts(modes)).expect("prestressed modes");
    let mut bare = model.clone();
    bare.preload = None;
    let (via_api, state) = analyse_prestressed(&bare, case, &opts(modes)).expect("prestressed modes");
    let f: Vec<f64> = (0..modes).map(|i| via_reader.frequency_hz(i)).collect();
    for (i, fi) in f.iter().enumerate() {
        assert!(
            (fi / via_api.frequency_hz(i) - 1.0).abs() < 1e-12,
            "mode {i}: {fi} vs {}",
            via_api.frequency_hz(i)
        );
    }
    (f, state)
}

#[test]
fn a_perturbation_step_after_a_static_step_reads_cload_grav_and_prescribed_values() {
    // A 10 kg lamp 1 m below its support on a cable, tensioned by *DLOAD GRAV on the lamp's
    // element set only: T = 10 · 9.81 = 98.1 N, and the reactions carry exactly that.
    let lamp = "*NODE\n1, 0, 0, 0\n2, 0, 0, -1\n*ELEMENT, TYPE=T3D2, ELSET=ROPE\n1, 1, 2\n\
                *ELEMENT, TYPE=MASS, ELSET=LAMP\n2, 2\n*MATERIAL, NAME=ROPE\n*ELASTIC\n1e11, 0.3\n*DENSITY\n8000\n\
                *NO COMPRESSION\n*SOLID SECTION, ELSET=ROPE, MATERIAL=ROPE\n1e-4\n*MASS, ELSET=LAMP\n10.\n\
                *BOUNDARY\n1, 1, 6\n2, 4, 6\n*STEP\n*STATIC\n*DLOAD\nLAMP, GRAV, 9.81, 0, 0, -1\n*END STEP\n\
                *STEP, PERTURBATION\n*FREQUENCY\n3\n*END STEP\n";
    let mut case = LoadCase::new("step at preload.inp:21:1");
    case.gravity.push(deckspec::model::GravityLoad {
        acceleration: [0.0, 0.0, -9.81],
        elements: Some(vec![1]),
        loc: None,
    });
    let (_, state) = reader_and_api_agree(lamp, &case, 3);
    let ElementStress::Axial(t) = state.element_stress[0] else {
        panic!("rope stress {:?}", state.element_stress[0])
    };
    // 98.1 N from equilibrium alone (a statically determinate rope): to rounding
    assert!((t / 98.1 - 1.0).abs() < 1e-9, "T = {t}");
    let rz: f64 = state.reactions.iter().filter(|r| r.dof == Dof::Uz).map(|r| r.value).sum();
    assert!((rz / 98.1 - 1.0).abs() < 1e-9, "reaction {rz}");

    // The ccx column with a tip load on a node set, gravity on the whole model (blank element
    // field, the direction normalised: (0, 0, −2) is −z), a prescribed base rotation and a
    // named step.
    let col = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/inp/ccx/col_ref.inp"))
        .expect("col_ref.inp");
    let at = col.find("*STEP").expect("a step");
    let deck = format!(
        "{}*NSET, NSET=TIP\n11\n*STEP, NAME=PRE\n*STATIC\n*CLOAD\nTIP, 3, -2000.\n*DLOAD\n, GRAV, 9.81, 0, 0, -2\n\
         *BOUNDARY\n1, 5, 5, 0.001\n*END STEP\n*STEP, PERTURBATION\n*FREQUENCY\n3\n*END STEP\n",
        &col[..at]
    );
    let case = LoadCase::new("PRE")
        .with_nodal(10, Dof::Uz, -2000.0)
        .with_gravity([0.0, 0.0, -9.81])
        .with_prescribed(0, Dof::Ry, 0.001);
    let (f, state) = reader_and_api_agree(&deck, &case, 3);
    assert_eq!(state.case, "PRE");
    // compressed: softer than the unloaded 16.7 Hz
    assert!(f[0] < 16.7, "f1 {}", f[0]);
}

#[test]
fn an_untensioned_cable_is_read_and_refused_where_its_tension_is_known() {
    // The reader no longer refuses a *NO COMPRESSION cable without *INITIAL CONDITIONS (a
    // preload may tension it, the deck's or a project's `[model] preload`): without one the
    // modal analysis refuses it, with one the static state must tension it.
    let deck = "*NODE\n1, 0, 0, 0\n2, 0, 0, -10\n*ELEMENT, TYPE=T3D2, ELSET=ROPE\n1, 1, 2\n\
                *ELEMENT, TYPE=MASS, ELSET=HOOK\n2, 2\n\
                *MATERIAL, NAME=ROPE\n*ELASTIC\n2e11, 0.3\n*DENSITY\n1e-3\n*NO COMPRESSION\n\
                *SOLID SECTION, ELSET=ROPE, MATERIAL=ROPE\n1e-4\n*MASS, ELSET=HOOK\n1000\n\
                *BOUNDARY\n1, 1, 3\n*STEP\n*FREQUENCY\n3\n*END STEP\n";
    let model = parse_inp_str(deck, "cable.inp").expect("an untensioned cable is read");
    let err = deckspec::modes::analyse(&model, &opts(3)).expect_err("no preload: refused").to_string();
    assert_eq!(
        err,
        "cable.inp:5:1: element 1: cable without pretension (T = 0 N); a cable needs T > 0 in a modal step"
    );
    // hanging under gravity: tensioned, a pendulum √(g/L)/2π
    let case = LoadCase::new("preload").with_gravity([0.0, 0.0, -G]);
    let (modal, _) = analyse_prestressed(&model, &case, &opts(3)).expect("tensioned by gravity");
    let pendulum = (G / 10.0).sqrt() / (2.0 * PI);
    assert!((modal.frequency_hz(0) / pendulum - 1.0).abs() < 1e-6, "f1 {}", modal.frequency_hz(0));
    // gravity upwards: the cable ends in compression, refused with its force
    let case = LoadCase::new("preload").with_gravity([0.0, 0.0, G]);
    let err = analyse_prestressed(&model, &case, &opts(3)).expect_err("compressed").to_string();
    assert_eq!(
        err,
        "cable.inp:5:1: element 1: cable (*NO COMPRESSION) in compression in load case `preload`: T = -9.806650e3 \
         N (initial 0.000000e0 N, static -9.806650e3 N); a cable needs T > 0"
    );
}

/// The modes' own solve of K + K_σ decides the stability check where it can
/// (`statics::proves_definite`): a 60-element column (360 free DOFs, the sparse path above
/// the dense solver's 240) at 0.5 P_cr, proven by the solve's Sturm check and with the
/// closed-form frequency; at 1.25 P_cr (the Cholesky of K + K_σ − σM fails) and at 1.0005 P_cr
/// (λ₁ = −4e-4 λ₁,unloaded, above the shift: the Cholesky succeeds and the solve returns a
/// negative eigenvalue) refused by the explicit check with its exact message.
#[test]
fn on_the_sparse_path_the_eigen_solve_proves_stability_and_an_unstable_state_is_still_refused() {
    use deckspec::assembly::Topology;
    use deckspec::statics::{prestress_unchecked, proves_definite};
    let l = 5.0;
    let (pcr, f0) = (euler_load(l), euler_f0(l));
    let model = column("B33", 60, l);
    let top = model.nodes.len() - 1;
    let at = |ratio: f64| LoadCase::new("column").with_nodal(top, Dof::Uz, -ratio * pcr);
    // the solve as the modal analysis makes it, on the prestressed system of `ratio`
    let solve = |ratio: f64, sturm: bool| {
        let p = prestress_unchecked(&model, &at(ratio), model.size()).expect("static state");
        let (topology, _) = Topology::new(&model, &p.elems).expect("topology");
        let sys = topology.assemble_values(&p.elems).expect("assembly");
        assert!(sys.n() > opts(2).eigen.dense_limit, "{} DOFs: the sparse path", sys.n());
        let mut o = opts(2).eigen;
        o.sturm_check = sturm;
        let solved = deckspec::eigen::solve_with(&sys, &o, p.symbolic.as_ref());
        (proves_definite(&solved, &o), solved)
    };
    let (proven, solved) = solve(0.5, true);
    assert!(proven, "{:?}", solved.map(|m| m.lambda));
    // a Sturm check switched off proves nothing
    assert!(!solve(0.5, false).0);
    // the closed form as in the 20-element test (h⁴ convergence: closer still), bound 0.5 %
    let (modal, _) = analyse_prestressed(&model, &at(0.5), &opts(2)).expect("prestressed modes");
    let dev = (modal.frequency_hz(0).powi(2) - 0.5 * f0 * f0) / (0.5 * f0 * f0);
    assert!(dev.abs() < 5e-3, "f² off by {dev:e}");

    let (proven, solved) = solve(1.0005, true);
    assert!(!proven);
    if let Ok(m) = &solved {
        assert!(m.lambda[0] < 0.0, "λ₁ = {}", m.lambda[0]);
    }
    for (ratio, factor) in [(1.25, "0.8000"), (1.0005, "0.9995")] {
        let err = analyse_prestressed(&model, &at(ratio), &opts(2)).expect_err("must be refused").to_string();
        assert_eq!(
            err,
            format!(
                "load case `column`: K + K_σ is not positive definite, the preload is beyond a buckling load: \
                 lowest buckling factor estimate {factor} (the loads times {factor} make K + K_σ singular); \
                 no modes are computed about an unstable state"
            )
        );
    }
}
