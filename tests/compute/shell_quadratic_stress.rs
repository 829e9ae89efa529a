//! `shell_stress` on S8 and S8R (issue #18 item 3), as on S4: σxx, σyy, τxy at the
//! element centroid on the bottom, mid and top surfaces, in the lamina frame (e₃ the normal
//! of the counter-clockwise node order, e₁ along ∂x/∂ξ), Pa. Checked per mode against
//! equilibrium on a plate strip 1 × 0.1 × 0.01 m along x, clamped at x = 0, nearly massless
//! (ρ = 1e-3 kg/m³) with 100 kg on each of its three tip nodes: in the bending mode along z
//! the only load is the tip's inertia force F = ω² Σ mᵢ wᵢ, the moment at a cut x is
//! M = F (1 − x), and σxx = ∓6M/(b h²) on the top and bottom surfaces (top in compression
//! when the tip moves up), zero at mid-surface.
//!
//! Tolerance 1 % of the root stress 6|F|/(b h²): measured ≤ 0.31 % (S8 element 2, S8R
//! element 3); the rest is the plate's departure from beam theory (the Poisson
//! redistribution across the free-edged width) that one element across resolves only
//! roughly. A sign or frame error would be 200 %, a lost factor 2 50 %; the mid-surface
//! stress is zero to 1e-6 (no membrane force in this mode).
//!
//! S6 is checked in `shell_s6_stress.rs`: exact on a constant strain and curvature state,
//! and converging to beam theory on refinements of this strip (3.6 % on one triangle across,
//! 0.95 % on four).

use std::fmt::Write;

use deckspec::eigen::EigenOptions;
use deckspec::input::parse_inp_str;
use deckspec::model::Dof;
use deckspec::modes::{ModalOptions, analyse};
use deckspec::outputs::shell_stresses;

/// The strip as S8/S8R (4 elements along x), nodes on a 9 × 3 grid.
fn strip(kind: &str) -> String {
    let id = |i: usize, j: usize| 3 * i + j + 1;
    let mut t = String::from("*NODE, NSET=ALL\n");
    for i in 0..9 {
        for j in 0..3 {
            writeln!(t, "{}, {}, {}, 0", id(i, j), 0.125 * i as f64, 0.05 * j as f64).expect("string");
        }
    }
    writeln!(t, "*ELEMENT, TYPE={kind}, ELSET=P").expect("string");
    for e in 0..4 {
        let i = 2 * e;
        writeln!(
            t,
            "{}, {}, {}, {}, {}, {}, {}, {}, {}",
            e + 1,
            id(i, 0),
            id(i + 2, 0),
            id(i + 2, 2),
            id(i, 2),
            id(i + 1, 0),
            id(i + 2, 1),
            id(i + 1, 2),
            id(i, 1)
        )
        .expect("string");
    }
    t += "*ELEMENT, TYPE=MASS, ELSET=TIP\n101, 25\n102, 26\n103, 27\n*MASS, ELSET=TIP\n100\n";
    t += "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n1e-3\n";
    t += "*SHELL SECTION, ELSET=P, MATERIAL=STEEL\n0.01\n*BOUNDARY\n1, 1, 6\n2, 1, 6\n3, 1, 6\n";
    t += "*STEP\n*FREQUENCY\n1\n*END STEP\n";
    t
}

#[test]
fn quadratic_shell_stresses_balance_the_tip_inertia() {
    for kind in ["S8", "S8R"] {
        let model = parse_inp_str(&strip(kind), "s.inp").expect("deck");
        let opts = ModalOptions { eigen: EigenOptions { modes: 1, ..Default::default() }, reference: None };
        let a = analyse(&model, &opts).expect("modes");
        let w2 = a.modes.lambda[0];
        let f: f64 = [25u64, 26, 27]
            .iter()
            .map(|&id| {
                let n = model.nodes.iter().position(|x| x.id.0 == id).expect("tip node");
                let i = a.topology.free_index(n, Dof::Uz).expect("free uz");
                w2 * 100.0 * a.modes.phi[(i, 0)]
            })
            .sum();
        for e in 0..4 {
            let s = shell_stresses(&model, &a, e).expect("stresses");
            assert_eq!(s.len(), 9);
            assert_eq!(s[6].name, format!("element {} top sxx", e + 1));
            let xc: f64 = {
                let el = &model.elements[e];
                el.nodes[..4].iter().map(|&n| model.nodes[n].xyz[0]).sum::<f64>() / 4.0
            };
            let sigma = 6.0 * f * (1.0 - xc) / (0.1 * 0.01 * 0.01);
            let root = 6.0 * f.abs() / (0.1 * 0.01 * 0.01);
            let (bottom, mid, top) = (s[0].modal[0], s[3].modal[0], s[6].modal[0]);
            println!(
                "{kind} element {}: top {top:.6e} want {:.6e} bottom {bottom:.6e} mid {mid:.3e}",
                e + 1,
                -sigma
            );
            assert!((top + sigma).abs() <= 0.01 * root, "{kind} element {}: top {top} vs {}", e + 1, -sigma);
            assert!((bottom - sigma).abs() <= 0.01 * root, "{kind} element {}: bottom {bottom}", e + 1);
            assert!(mid.abs() <= 1e-6 * root, "{kind} element {}: mid {mid}", e + 1);
        }
    }
}
