//! The shared sea-state evaluator (`project::seastate`): its moments against each sea state
//! run on its own (its own wave range, deck kernel, encounter table and PSD engine, as a
//! `[[case]]` runs it), over Tp from 4 to 16 s, beam and bow-quartering seas at rest and
//! following seas at 12 kn.

use std::path::Path;

use deckspec::project::file::CaseKind;
use deckspec::project::seastate::{Want, evaluate, state_case};
use deckspec::project::stage::excitation::{
    case_files, case_vessel, sea_deck_psd, sea_kernel, sea_request, sea_spectrum,
};
use deckspec::project::{Pipeline, ProjectError, load};
use deckspec::response::grid::GridOptions;
use deckspec::response::psd::{PsdEngine, PsdOptions};
use deckspec::response::stats::Moments;

/// One moment of a [`Moments`].
type Order = fn(&Moments) -> f64;

/// Each state's λ₀, λ₁, λ₂, λ₄ and mean from the evaluator (its heading's shared wave grid,
/// the union of the states' ranges at least as fine as each one's own, and one table and
/// integration grid per heading) against the state's own run. The two are discretisations of
/// the same integrals; tolerance 1e-3 relative, the engine's grid-convergence tolerance
/// (`PsdOptions::convergence_tol`, within which it accepts a grid as converged) — on the
/// outputs' moments that carry response (above 1e-10 of the largest of their unit: a surge in
/// beam seas is cos 90° ≈ 6e-17 of the sway on either side). Measured: 1.4e-4 at worst.
#[test]
fn shared_tables_give_each_sea_states_own_moments() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
    let mut project = load(&dir).expect("tutorial loads");
    project.sweeps.clear();
    project.long_terms.clear();
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&project, Some("design sea, beam")).expect("run");
    let (basis, xi) = (&r.artefacts.basis, &r.artefacts.xi);
    let mut worst: f64 = 0.0;
    for (heading, speed_kn) in [(90.0, 0.0), (150.0, 0.0), (30.0, 12.0)] {
        let mut case = project.cases.iter().find(|c| c.name == "design sea, beam").expect("case").clone();
        if let CaseKind::Sea { speed_kn: s, .. } = &mut case.kind {
            *s = speed_kn;
        }
        let files = case_files(&case).expect("files");
        let grid = [(1.0, 4.0), (3.0, 6.0), (5.0, 9.0), (7.0, 12.0), (4.0, 16.0)];
        let states: Vec<_> = grid.iter().map(|&(hs, tp)| state_case(&case, hs, tp, heading)).collect();
        let at = |_: usize, e: ProjectError| e;
        let run = evaluate(
            &project,
            &case,
            &files,
            &states,
            basis,
            xi,
            Want { corners: &[0, 4], overlap: false },
            &at,
        )
        .expect("evaluate");
        assert_eq!(run.deck_kernels, 1, "one kernel for the heading");
        let vessel = case_vessel(&project, &case, &files).expect("vessel");
        let opts = PsdOptions {
            grid: GridOptions { coverage: project.coverage, ..GridOptions::default() },
            check_convergence: false,
            ..PsdOptions::default()
        };
        for (c, got) in states.iter().zip(&run.states) {
            let CaseKind::Sea { sea, .. } = &c.kind else { unreachable!("a sea case") };
            let spectrum = sea_spectrum(sea).expect("spectrum");
            let request = sea_request(c).expect("request");
            let (kernel, range) = sea_kernel(&project, c, &spectrum, &vessel, &request).expect("kernel");
            let (deck, _, _) =
                sea_deck_psd(&project, c, &spectrum, &vessel, &request, &[kernel], range).expect("deck");
            let engine = PsdEngine::new(basis, &deck, xi, &opts).expect("engine");
            let want = engine.moments_many(&basis.outputs).expect("moments");
            let scale = |k: usize, m: Order| {
                let unit = basis.outputs[k].quantity.unit();
                (0..basis.outputs.len())
                    .filter(|&q| basis.outputs[q].quantity.unit() == unit)
                    .map(|q| m(&want[q]))
                    .fold(0.0, f64::max)
            };
            for k in 0..basis.outputs.len() {
                let name = &basis.outputs[k].name;
                assert_eq!(got.mean[k], engine.mean(&basis.outputs[k]), "{name}: mean");
                let orders: [(&str, Order); 4] =
                    [("λ0", |m| m.m0), ("λ1", |m| m.m1), ("λ2", |m| m.m2), ("λ4", |m| m.m4)];
                for (label, m) in orders {
                    let (a, b) = (m(&got.moments[k]), m(&want[k]));
                    if b.abs().max(a.abs()) <= 1e-10 * scale(k, m) {
                        continue;
                    }
                    let rel = (a - b).abs() / b.abs();
                    assert!(
                        rel <= 1e-3,
                        "heading {heading}°, {speed_kn} kn, Hs {} Tp {}: {name} {label}: {a} vs {b}",
                        sea.hs,
                        sea.tp
                    );
                    worst = worst.max(rel);
                }
            }
        }
    }
    eprintln!("shared tables against each sea state's own run: worst relative difference {worst:.2e}");
    assert!(worst > 0.0, "the discretisations differ: the comparison must see it");
}
