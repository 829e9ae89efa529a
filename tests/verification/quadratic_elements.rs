//! Published frequency benchmarks of the quadratic shells S8R, S8, S6 and the quadratic beams
//! B32/B32R (issue #18), through the library (models built in Rust: the `.inp` reader does
//! not know these types yet) and the sparse eigen solver.
//!
//! Sources: NAFEMS, *Selected Benchmarks for Natural Frequency Analysis* (R0015, 1987; also
//! "The Standard NAFEMS Benchmarks", TNSB Rev. 3, 1990): FV12 free thin square plate, FV22
//! clamped thick rhombic plate. Timoshenko (1921) beam theory for the simply supported beam
//! (closed form, see [`timoshenko_ss`]). Peer numbers from CalculiX 2.20 (`ccx`), which
//! expands shells into 20-node bricks (S8R → C3D20R, S8 → C3D20, one brick through the
//! thickness): a different formulation, compared where it helps decide.

use std::f64::consts::PI;
use std::sync::Arc;

use deckspec::eigen::EigenOptions;
use deckspec::model::{
    Dof, Element, ElementId, ElementType, Material, Model, Node, NodeId, Property, SectionShape, SourceLoc,
    Support,
};
use deckspec::modes::{ModalOptions, analyse};

fn loc(line: usize) -> SourceLoc {
    SourceLoc::new(&Arc::from("model.inp"), line, 1)
}

fn steel(young: f64, poisson: f64, density: f64) -> Model {
    Model {
        materials: vec![Material {
            name: "STEEL".into(),
            young: Some(young),
            poisson: Some(poisson),
            density: Some(density),
            loc: loc(1),
        }],
        ..Model::default()
    }
}

fn add_node(m: &mut Model, xyz: [f64; 3]) -> usize {
    let id = m.nodes.len() as u64 + 1;
    m.nodes.push(Node { id: NodeId(id), xyz, loc: loc(10) });
    m.nodes.len() - 1
}

fn add_element(m: &mut Model, kind: ElementType, nodes: Vec<usize>) {
    let id = m.elements.len() as u64 + 1;
    m.elements.push(Element {
        id: ElementId(id),
        kind,
        nodes,
        property: Some(0),
        prestress: None,
        loc: loc(100),
    });
}

fn support(m: &mut Model, node: usize, dofs: &[Dof]) {
    m.supports.push(Support { node, dofs: dofs.to_vec(), loc: loc(5) });
}

fn frequencies(m: &Model, count: usize) -> Vec<f64> {
    let opts =
        ModalOptions { eigen: EigenOptions { modes: count, ..EigenOptions::default() }, reference: None };
    let a = analyse(m, &opts).expect("modal analysis");
    (0..a.modes.len()).map(|i| a.frequency_hz(i)).collect()
}

/// An n × n plate (side a, skew angle between the sides, thickness h) of S8R/S8 or S6 (each
/// parallelogram cut along its short diagonal, or alternating diagonals on a square), steel
/// of NAFEMS (E 200 GPa, ν 0.3, ρ 8000). In-plane DOFs (ux, uy, rz) held at every node, as
/// NAFEMS prescribes; `clamped` holds uz, rx, ry on the boundary.
fn plate(kind: ElementType, n: usize, a: f64, skew_deg: f64, h: f64, clamped: bool) -> Model {
    let mut m = steel(200e9, 0.3, 8000.0);
    m.properties.push(Property::Shell {
        material: 0,
        thickness: h,
        offset: 0.0,
        nodal_thickness: false,
        loc: loc(2),
    });
    let g = 2 * n + 1;
    let sk = skew_deg.to_radians();
    let tri = kind == ElementType::S6;
    let mut index = vec![usize::MAX; g * g];
    for j in 0..g {
        for i in 0..g {
            if !tri && i % 2 == 1 && j % 2 == 1 {
                continue; // no centre node in an 8-node element
            }
            let (u, v) = (a * i as f64 / (g - 1) as f64, a * j as f64 / (g - 1) as f64);
            let node = add_node(&mut m, [u + v * sk.cos(), v * sk.sin(), 0.0]);
            index[i + g * j] = node;
            let edge = i == 0 || j == 0 || i == g - 1 || j == g - 1;
            if clamped && edge {
                support(&mut m, node, &Dof::ALL);
            } else {
                support(&mut m, node, &[Dof::Ux, Dof::Uy, Dof::Rz]);
            }
        }
    }
    let id = |i: usize, j: usize| index[i + g * j];
    for j in 0..n {
        for i in 0..n {
            let (a0, b0) = (2 * i, 2 * j);
            let c = |di: usize, dj: usize| id(a0 + di, b0 + dj);
            if tri {
                let short = skew_deg != 90.0 || (i + j) % 2 == 1;
                let tris = if short {
                    [
                        [c(0, 0), c(2, 0), c(0, 2), c(1, 0), c(1, 1), c(0, 1)],
                        [c(2, 0), c(2, 2), c(0, 2), c(2, 1), c(1, 2), c(1, 1)],
                    ]
                } else {
                    [
                        [c(0, 0), c(2, 0), c(2, 2), c(1, 0), c(2, 1), c(1, 1)],
                        [c(0, 0), c(2, 2), c(0, 2), c(1, 1), c(1, 2), c(0, 1)],
                    ]
                };
                for t in tris {
                    add_element(&mut m, kind, t.to_vec());
                }
            } else {
                add_element(
                    &mut m,
                    kind,
                    vec![c(0, 0), c(2, 0), c(2, 2), c(0, 2), c(1, 0), c(2, 1), c(1, 2), c(0, 1)],
                );
            }
        }
    }
    m
}

fn report(label: &str, got: &[f64], reference: &[f64]) -> Vec<f64> {
    let err: Vec<f64> = got.iter().zip(reference).map(|(g, r)| g / r - 1.0).collect();
    let pct: Vec<String> = err.iter().map(|e| format!("{:+.2} %", 100.0 * e)).collect();
    eprintln!("{label}: {got:.4?} Hz ({})", pct.join(", "));
    err
}

#[test]
fn nafems_fv12_free_thin_square_plate() {
    // FV12: 10 × 10 m, t = 0.05 m, free; modes 4–9 (after the three rigid plate modes):
    // 1.622, 2.360, 2.922, 4.233, 4.233, 7.416 Hz. 8 × 8 elements (NAFEMS' coarse mesh).
    // Measured errors: S8R −0.12, −0.01, +0.03, −1.24, −1.24, −0.64 %; S8 +0.24, +0.61, +1.02,
    // −0.28, −0.28, +2.27 % (full integration at a/h = 200: mild shear locking); S6 (128
    // triangles) +0.36, +0.25, +0.39, +1.17, +1.17, +0.43 %. The 4.233 pair is the outlier:
    // every element converges to about 4.19 Hz (S8R 16 × 16: −1.20 %, S8 16 × 16: −0.90 %,
    // S6 16 × 16: −0.70 %) and CalculiX's S8R on the same 8 × 8 mesh gives 1.6204, 2.3599,
    // 2.9231, 4.1814 (×2), 7.3746 Hz (CalculiX 2.20, `ccx fv12` on a deck of these nodes and
    // `*ELEMENT, TYPE=S8R`, `*ELASTIC 2e11, 0.3`, `*DENSITY 8000`, `*SHELL SECTION 0.05`,
    // `*BOUNDARY NALL, 1, 2` and `NALL, 6, 6`, `*FREQUENCY 12`), within 0.1 % of
    // deckspec's S8R on all six: the published pair looks ~1 % high. Asserted: within 1.5 %
    // for S8R and S6 on all six, 2.5 % for S8, and S8R within 0.2 % of CalculiX.
    let reference = [1.622, 2.360, 2.922, 4.233, 4.233, 7.416];
    let ccx_s8r = [1.620352, 2.359912, 2.923100, 4.181386, 4.181386, 7.374597];
    for (kind, tol) in [(ElementType::S8R, 0.015), (ElementType::S8, 0.025), (ElementType::S6, 0.015)] {
        // 10 modes: the ninth is one of a pair (7.37 Hz ×2), which the Sturm check wants whole
        let f = frequencies(&plate(kind, 8, 10.0, 90.0, 0.05, false), 10);
        assert!(f[2] < 1e-3 * f[3], "{kind:?}: three rigid plate modes {:?}", &f[..4]);
        let err = report(&format!("FV12 {kind:?} 8 × 8"), &f[3..9], &reference);
        assert!(err.iter().all(|e| e.abs() < tol), "{kind:?}: {err:?}");
        if kind == ElementType::S8R {
            let err = report("FV12 S8R vs CalculiX S8R", &f[3..9], &ccx_s8r);
            assert!(err.iter().all(|e| e.abs() < 2e-3), "{err:?}");
        }
    }
}

#[test]
fn nafems_fv22_clamped_thick_rhombic_plate() {
    // FV22: rhombus of 10 m sides at 45°, t = 1.0 m (thick), clamped edges; 133.95, 201.41,
    // 265.81, 283.68, 334.45 Hz (NAFEMS; the sixth has no closed form and is left out).
    // 8 × 8 elements. Measured: S8R −0.28, +0.45, +0.87, −0.66, +1.27 %; S8 +0.01, +1.05,
    // +1.87, −0.32, +2.80 %; S6 (each rhombus cut along its short diagonal) −0.31, +0.47,
    // +0.79, −0.77, +1.08 %. CalculiX on the same mesh (`ccx fv22_S8R`, `ccx fv22_S8`: the
    // FV12 deck's cards with the skewed nodes, `*SHELL SECTION 1.0`, the boundary node set
    // also held in DOFs 3–5, `*FREQUENCY 6`; S8R → C3D20R: 139.30, 212.08, 281.86, 296.16,
    // 357.41 Hz; S8 → C3D20: 139.83, 213.53, 284.83, 297.26, 362.77 Hz) is 4–7 %
    // high: one 20-node brick through a thickness of a tenth of the span is 3-D elasticity
    // without the plate's shear correction, the formulation difference the reference-deck
    // notes warn of; the NAFEMS values are for a thick (Mindlin) plate, which deckspec's
    // shells are. Asserted: 2 % for S8R and S6, 3.5 % for S8.
    let reference = [133.95, 201.41, 265.81, 283.68, 334.45];
    for (kind, tol) in [(ElementType::S8R, 0.02), (ElementType::S8, 0.035), (ElementType::S6, 0.02)] {
        let f = frequencies(&plate(kind, 8, 10.0, 45.0, 1.0, true), 5);
        let err = report(&format!("FV22 {kind:?} 8 × 8"), &f, &reference);
        assert!(err.iter().all(|e| e.abs() < tol), "{kind:?}: {err:?}");
    }
}

/// Lowest ω (rad/s) of mode n of a simply supported Timoshenko beam (Timoshenko 1921; e.g.
/// Han, Benaroya & Wei 1999, J. Sound Vib. 225): with w = W sin αx, ψ = Ψ cos αx, α = nπ/L,
/// det [[κGAα² − ρAω², −κGAα], [−κGAα, EIα² + κGA − ρIω²]] = 0, a quadratic in ω².
/// `mat` = (E, G, ρ), `sec` = (A, I, κ).
fn timoshenko_ss(n: usize, l: f64, mat: (f64, f64, f64), sec: (f64, f64, f64)) -> f64 {
    let ((e, g, rho), (area, inertia, kappa)) = (mat, sec);
    let al = n as f64 * PI / l;
    let (ka, ei) = (kappa * g * area, e * inertia);
    let a = rho * area * rho * inertia;
    let b = -(rho * area * (ei * al * al + ka) + rho * inertia * ka * al * al);
    let c = ka * ei * al.powi(4);
    ((-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)).sqrt()
}

#[test]
fn b32_simply_supported_timoshenko_beam() {
    // L = 1 m, 0.1 × 0.1 m steel (E 200 GPa, ν 0.3, ρ 8000; L/h = 10: shear and rotary inertia
    // lower the first frequency by ~2 % from Euler–Bernoulli), Cowper's κ = 10(1+ν)/(12+11ν).
    // Bending in x–z only (uy, rx, rz and the axial ux held). Modes 1–4 against the closed
    // form (223.053, 852.898, 1798.320, 2962.987 Hz): measured with 4 elements +0.08, +1.05,
    // +4.49, +8.05 %, with 8 elements +0.005, +0.07, +0.32, +0.90 % (B32 and B32R identical).
    // Asserted with 8 elements: 0.05 % for the first, 0.1 % for the second, 1 % for modes
    // 3–4, all above (consistent mass: upper bounds), and the worst error falling by more
    // than 6× from 4 to 8 elements (measured 9×; h⁴ asymptotically).
    let (l, h) = (1.0, 0.1);
    let (e, nu, rho) = (200e9, 0.3, 8000.0);
    let g = e / (2.0 * (1.0 + nu));
    let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    let exact: Vec<f64> = (1..=4)
        .map(|n| timoshenko_ss(n, l, (e, g, rho), (h * h, h.powi(4) / 12.0, kappa)) / (2.0 * PI))
        .collect();
    let eb = PI * PI / (2.0 * PI * l * l) * (e * h * h / (12.0 * rho)).sqrt();
    eprintln!("Timoshenko SS beam: {exact:.3?} Hz (Euler–Bernoulli f1 {eb:.3} Hz)");
    let mut worst = Vec::new();
    for kind in [ElementType::B32R, ElementType::B32] {
        for n in [4, 8] {
            let mut m = steel(e, nu, rho);
            m.properties.push(Property::Beam {
                material: 0,
                shape: SectionShape::Rect { a: h, b: h },
                n1: [0.0, 1.0, 0.0],
                loc: loc(3),
            });
            for k in 0..=2 * n {
                let node = add_node(&mut m, [l * k as f64 / (2 * n) as f64, 0.0, 0.0]);
                let mut dofs = vec![Dof::Ux, Dof::Uy, Dof::Rx, Dof::Rz];
                if k == 0 || k == 2 * n {
                    dofs.push(Dof::Uz);
                }
                support(&mut m, node, &dofs);
            }
            for el in 0..n {
                add_element(&mut m, kind, vec![2 * el, 2 * el + 1, 2 * el + 2]);
            }
            let f = frequencies(&m, 4);
            let err = report(&format!("{kind:?} SS beam, {n} elements"), &f, &exact);
            worst.push(err.iter().fold(0.0_f64, |w, x| w.max(x.abs())));
            if n == 8 {
                assert!(err[0].abs() < 5e-4 && err[1].abs() < 1e-3, "{kind:?}: {err:?}");
                assert!(err[2].abs() < 1e-2 && err[3].abs() < 1e-2, "{kind:?}: {err:?}");
                assert!(
                    err.iter().all(|x| *x > 0.0),
                    "{kind:?}: consistent mass gives upper bounds: {err:?}"
                );
            }
        }
    }
    assert!(worst[0] / worst[1] > 6.0 && worst[2] / worst[3] > 6.0, "convergence {worst:?}");
}
