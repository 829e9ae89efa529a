//! The stress stiffness of the solids (issue #19): a pinned–pinned C3D20R column under axial
//! compression and tension against f² = f0²(1 ∓ P/P_cr), with the column's own unloaded f0
//! and its own buckling load P_cr from the same mesh (the load factor at which K + λK_σ turns
//! singular, `statics::StaticsError::Buckling`, found by bisection on the LDLᵀ inertia to
//! 1e-7 relative), and that P_cr against Euler's π²EI/L². The CalculiX decks with solids
//! under a preload are in `tests/verification/calculix_prestress_decks.rs`.

use std::fmt::Write as _;

use deckspec::element::solid::shape::HEX_NODES;
use deckspec::input::parse_inp_str;
use deckspec::model::{Dof, LoadCase, Model};
use deckspec::modes::{AnalysisError, ModalOptions, analyse_prestressed};
use deckspec::statics::StaticsError;

const E: f64 = 2.1e11;
const RHO: f64 = 7850.0;
const L: f64 = 2.0;
const H: f64 = 0.05;
/// Elements across x (2, so that a node line runs through the centre), y, and along z.
const NX: usize = 2;
const NY: usize = 1;
const NZ: usize = 20;

fn node_id(i: usize, j: usize, k: usize) -> usize {
    1 + i + (2 * NX + 1) * (j + (2 * NY + 1) * k)
}

/// The column along z, square H × H, C3D20R `NX × NY × NZ`; the bottom centre line x = 0
/// (a line of nodes along y) held in x y z, the top one in x y: pinned for bending in the x-z
/// plane (the lowest mode and buckling shape), and the axial force enters along the top line.
fn column() -> Model {
    let mut s = String::from("*NODE\n");
    for k in 0..=2 * NZ {
        for j in 0..=2 * NY {
            for i in 0..=2 * NX {
                if i % 2 + j % 2 + k % 2 > 1 {
                    continue;
                }
                let x = H * (i as f64 / (2 * NX) as f64 - 0.5);
                let y = H * (j as f64 / (2 * NY) as f64 - 0.5);
                let z = L * k as f64 / (2 * NZ) as f64;
                writeln!(s, "{}, {x:e}, {y:e}, {z:e}", node_id(i, j, k)).expect("writing to a String");
            }
        }
    }
    s.push_str("*ELEMENT, TYPE=C3D20R, ELSET=COL\n");
    let mut e = 0;
    for ez in 0..NZ {
        for ey in 0..NY {
            for ex in 0..NX {
                e += 1;
                let ids: Vec<String> = HEX_NODES
                    .iter()
                    .map(|c| {
                        let o = |v: f64| (v + 1.0) as usize;
                        node_id(2 * ex + o(c[0]), 2 * ey + o(c[1]), 2 * ez + o(c[2])).to_string()
                    })
                    .collect();
                // 20 node ids: 15 on the first line, the rest on a continuation line
                writeln!(s, "{e}, {},\n{}", ids[..15].join(", "), ids[15..].join(", ")).expect("writing");
            }
        }
    }
    write!(s, "*MATERIAL, NAME=STEEL\n*ELASTIC\n{E}, 0.3\n*DENSITY\n{RHO}\n*SOLID SECTION, ELSET=COL, MATERIAL=STEEL\n*BOUNDARY\n")
        .expect("writing to a String");
    for j in 0..=2 * NY {
        writeln!(s, "{}, 1, 3", node_id(NX, j, 0)).expect("writing to a String");
        writeln!(s, "{}, 1, 2", node_id(NX, j, 2 * NZ)).expect("writing to a String");
    }
    parse_inp_str(&s, "solid_column.inp").expect("column deck")
}

/// The axial force `p` (N, compression positive) on the top centre line: the consistent
/// nodal shares of a uniform line load on one quadratic edge, 1/6, 4/6, 1/6.
fn axial(model: &Model, p: f64) -> LoadCase {
    let index = |id: usize| model.nodes.iter().position(|n| n.id.0 == id as u64).expect("node");
    let mut case = LoadCase::new("axial");
    for (j, share) in [(0, 1.0 / 6.0), (1, 4.0 / 6.0), (2, 1.0 / 6.0)] {
        case = case.with_nodal(index(node_id(NX, j, 2 * NZ)), Dof::Uz, -p * share);
    }
    case
}

fn f1(model: &Model, p: f64) -> f64 {
    let mut opts = ModalOptions::default();
    opts.eigen.modes = 2;
    let (modal, _) = analyse_prestressed(model, &axial(model, p), &opts).expect("prestressed modes");
    modal.frequency_hz(0)
}

#[test]
fn a_solid_column_softens_under_compression_and_stiffens_under_tension_as_the_closed_form() {
    let model = column();
    let f0 = f1(&model, 0.0);
    // the mesh's own buckling load: the refusal of a load above it names the factor
    let p_big = 2.0 * std::f64::consts::PI.powi(2) * E * H.powi(4) / 12.0 / (L * L);
    let mut opts = ModalOptions::default();
    opts.eigen.modes = 2;
    let factor = match analyse_prestressed(&model, &axial(&model, p_big), &opts) {
        Err(AnalysisError::Statics(StaticsError::Buckling { factor, .. })) => factor,
        other => panic!("twice the Euler load must be refused as buckling, got {other:?}"),
    };
    let p_cr = factor * p_big;
    // the Euler load π²EI/L² of the same column: the mesh's is below it by the shear
    // flexibility (π²EI/(L²κGA) = 1.6e-3 for L/H = 40) and the C3D20R's discretisation;
    // measured −2.06e-3 (f0 29.2864 Hz, P_cr 269 315 N)
    let euler = p_big / 2.0;
    println!("f0 {f0} Hz, P_cr {p_cr} N (Euler {euler} N, {:+.3e})", p_cr / euler - 1.0);
    assert!((p_cr / euler - 1.0).abs() < 5e-3, "P_cr {p_cr} against Euler {euler}");
    for ratio in [0.25, 0.5, 0.75] {
        for sign in [1.0, -1.0] {
            let f = f1(&model, sign * ratio * p_cr);
            let want = f0 * f0 * (1.0 - sign * ratio);
            let rel = (f * f - want) / want;
            println!("P = {:+} P_cr: f1 {f} Hz, f² against f0²(1 ∓ P/P_cr) {rel:+.3e}", sign * ratio);
            // Measured ≤ 1.4e-8. The relation is exact for this mesh, not only for an
            // Euler–Bernoulli column: the column is a row of identical elements between two
            // equal pinned ends, so the discrete vibration and buckling shapes are the same
            // discrete sine (shear, rotary inertia and the end zones change f0 and P_cr, not
            // the shape). What remains is the bisection's resolution of P_cr (1e-7 relative,
            // × ratio/(1 − ratio) ≤ 3 in f²) and the eigensolver's residual: tolerance 1e-6.
            assert!(rel.abs() < 1e-6, "P = {} P_cr: {rel:+.3e}", sign * ratio);
        }
    }
}
