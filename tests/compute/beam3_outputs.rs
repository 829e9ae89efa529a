//! B32/B32R section forces as outputs (`outputs::element_forces`, issue #18 item 3): 18 per
//! element, end 1, end 2 (ordered as a B31's twelve) and the middle node, checked per mode
//! against equilibrium on a 10 m cantilever (4 B32 elements along z, RECT 0.1 × 0.2 m, n1 =
//! x) carrying a 1000 kg tip mass on a nearly massless beam (ρ = 1e-3 kg/m³: the beam's
//! 2e-4 kg is 2e-7 of the mass). Then the only load of a mode is the tip's inertia force
//! F = ω² m u_tip: the section forces at a cut are F and the moment L_arm t × F, linear along
//! each element, so the middle node's are the mean of the ends'.

use std::fmt::Write;

use deckspec::eigen::EigenOptions;
use deckspec::input::parse_inp_str;
use deckspec::model::Dof;
use deckspec::modes::{ModalOptions, analyse};
use deckspec::outputs::{element_forces, reactions};

fn cantilever(kind: &str) -> String {
    let mut t = String::from("*NODE\n");
    for i in 0..9 {
        writeln!(t, "{}, 0, 0, {}", i + 1, 1.25 * i as f64).expect("string");
    }
    writeln!(t, "*ELEMENT, TYPE={kind}, ELSET=B\n1, 1, 2, 3\n2, 3, 4, 5\n3, 5, 6, 7\n4, 7, 8, 9")
        .expect("string");
    t += "*ELEMENT, TYPE=MASS, ELSET=TIP\n5, 9\n*MASS, ELSET=TIP\n1000\n";
    t += "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n1e-3\n";
    t += "*BEAM SECTION, ELSET=B, MATERIAL=STEEL, SECTION=RECT\n0.1, 0.2\n1, 0, 0\n";
    t += "*BOUNDARY\n1, 1, 6\n*STEP\n*FREQUENCY\n4\n*END STEP\n";
    t
}

#[test]
fn b32_section_forces_balance_the_tip_inertia_and_the_reaction() {
    for kind in ["B32", "B32R"] {
        let model = parse_inp_str(&cantilever(kind), "c.inp").expect("deck");
        let opts = ModalOptions { eigen: EigenOptions { modes: 4, ..Default::default() }, reference: None };
        let a = analyse(&model, &opts).expect("modes");
        let f: Vec<Vec<_>> = (0..4).map(|e| element_forces(&model, &a, e).expect("forces")).collect();
        assert_eq!(f[0].len(), 18);
        let names: Vec<&str> = f[0].iter().map(|o| o.name.as_str()).collect();
        assert_eq!(&names[..3], ["element 1 end1 N", "element 1 end1 V1", "element 1 end1 V2"]);
        assert_eq!(names[6], "element 1 end2 N");
        assert_eq!(names[17], "element 1 mid M2");
        let r = reactions(&model, &a).expect("reactions");
        let reaction = |name: &str, rho: usize| r.iter().find(|o| o.name == name).expect(name).modal[rho];
        let tip = model.nodes.iter().position(|n| n.id.0 == 9).expect("tip");
        // the tip mass has three translations: modes 1–3 are its (bending along n1 and n2, axial);
        // mode 4 lives on the beam's own (tiny) inertia, where the tip is no longer the load
        for rho in 0..3 {
            let w2 = a.modes.lambda[rho];
            let u = |d: Dof| a.topology.free_index(tip, d).map_or(0.0, |i| a.modes.phi[(i, rho)]);
            let (fx, fy, fz) = (w2 * 1000.0 * u(Dof::Ux), w2 * 1000.0 * u(Dof::Uy), w2 * 1000.0 * u(Dof::Uz));
            let scale = fx.abs().max(fy.abs()).max(fz.abs()) * 10.0;
            // the root: minus the reaction (frame t = z, n1 = x, n2 = y), to rounding
            for (name, c) in [("node 1 ux reaction", 1), ("node 1 uy reaction", 2), ("node 1 ry reaction", 5)]
            {
                let (se, re) = (f[0][c].modal[rho], reaction(name, rho));
                assert!((se + re).abs() <= 1e-9 * scale, "{kind} mode {}: {name} {se} vs {re}", rho + 1);
            }
            for (e, fe) in f.iter().enumerate() {
                for (slot, z) in
                    [(0usize, 2.5 * e as f64), (1, 2.5 * (e + 1) as f64), (2, 2.5 * e as f64 + 1.25)]
                {
                    let arm = 10.0 - z;
                    // N = Fz, V1 = Fx, V2 = Fy, M1 = −arm·Fy, M2 = +arm·Fx (the moment (10 − z) t × F
                    // of the tip's force about the cut): the beam's own inertia, 2e-7 of the
                    // tip mass, bounds the difference (1e-6 of the root moment)
                    let want = [(0, fz), (1, fx), (2, fy), (4, -arm * fy), (5, arm * fx)];
                    for (c, w) in want {
                        let got = fe[6 * slot + c].modal[rho];
                        assert!(
                            (got - w).abs() <= 1e-6 * scale,
                            "{kind} mode {} {}: {got} vs {w}",
                            rho + 1,
                            fe[6 * slot + c].name
                        );
                    }
                }
            }
        }
    }
}
