//! The sparse eigen solver on systems with closed-form spectra (VERIFICATION A4, B1, B3,
//! B16, B18), built from hand-made element matrices so that only assembly and the solver
//! are under test.

use deckspec::assembly::Topology;
use deckspec::eigen::{self, EigenOptions};
use deckspec::element::ElementMatrices;
use deckspec::model::{Dof, Element, ElementId, ElementType, Model, Node, NodeId, SourceLoc, Support};
use nalgebra::DMatrix;

/// A chain of `n` storeys along x: node 0 is the base, node i carries mass m on ux,
/// springs k between consecutive nodes (ux only). With `free_base`, node 0 is not supported
/// and carries mass too.
fn chain(n: usize, m: f64, k: f64, free_base: bool) -> (Model, Vec<ElementMatrices>) {
    let mut model = Model::default();
    for i in 0..=n {
        model.nodes.push(Node {
            id: NodeId(i as u64 + 1),
            xyz: [0.0, 0.0, i as f64],
            loc: SourceLoc::default(),
        });
    }
    let mut mats = Vec::new();
    let mut id = 1;
    for i in 0..n {
        model.elements.push(Element {
            id: ElementId(id),
            kind: ElementType::Spring2,
            nodes: vec![i, i + 1],
            property: None,
            prestress: None,
            loc: SourceLoc::default(),
        });
        id += 1;
        let mut kk = DMatrix::zeros(12, 12);
        kk[(0, 0)] = k;
        kk[(6, 6)] = k;
        kk[(0, 6)] = -k;
        kk[(6, 0)] = -k;
        mats.push(ElementMatrices { k: kk, m: DMatrix::zeros(12, 12) });
    }
    let first_mass = usize::from(!free_base);
    for i in first_mass..=n {
        model.elements.push(Element {
            id: ElementId(id),
            kind: ElementType::Mass,
            nodes: vec![i],
            property: None,
            prestress: None,
            loc: SourceLoc::default(),
        });
        id += 1;
        let mut mm = DMatrix::zeros(6, 6);
        mm[(0, 0)] = m;
        mats.push(ElementMatrices { k: DMatrix::zeros(6, 6), m: mm });
    }
    if !free_base {
        model.supports.push(Support { node: 0, dofs: Dof::ALL.to_vec(), loc: SourceLoc::default() });
    }
    (model, mats)
}

fn shear_building_hz(n: usize, m: f64, k: f64, j: usize) -> f64 {
    let theta = (2 * j - 1) as f64 * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64);
    2.0 * (k / m).sqrt() * theta.sin() / (2.0 * std::f64::consts::PI)
}

fn solve(model: &Model, mats: &[ElementMatrices], opts: &EigenOptions) -> eigen::ModeSet {
    let (topo, _) = Topology::new(model, mats).expect("topology");
    let sys = topo.assemble_values(mats).expect("assembly");
    eigen::solve(&sys, opts).expect("eigen solve")
}

#[test]
fn shear_building_five_storeys_dense() {
    // VERIFICATION A4: 1.43252, 4.18150, 6.59172, 8.46793, 9.65811 Hz; exact closed form,
    // so the only error is rounding: 1e-9 relative.
    let (model, mats) = chain(5, 1000.0, 1e6, false);
    let modes = solve(&model, &mats, &EigenOptions { modes: 5, ..EigenOptions::default() });
    let published = [1.43252, 4.18150, 6.59172, 8.46793, 9.65811];
    for j in 0..5 {
        let f = modes.omega(j) / (2.0 * std::f64::consts::PI);
        let exact = shear_building_hz(5, 1000.0, 1e6, j + 1);
        assert!((f - exact).abs() <= 1e-9 * exact, "mode {}: {f} vs {exact}", j + 1);
        // the published 6-digit values agree to their rounding
        assert!((f - published[j]).abs() < 6e-6, "mode {}: {f} vs {}", j + 1, published[j]);
    }
    assert!(modes.m_orthogonality < 1e-12);
}

#[test]
fn shear_building_lanczos_matches_closed_form() {
    // 400 storeys: large enough for the sparse path; the 30 lowest to 1e-9 relative
    // (Lanczos residual tolerance 1e-10 on θ gives eigenvalue errors ~ tol², far below).
    let n = 400;
    let (model, mats) = chain(n, 1000.0, 1e6, false);
    let modes = solve(&model, &mats, &EigenOptions { modes: 30, dense_limit: 0, ..EigenOptions::default() });
    assert_eq!(modes.len(), 30);
    for j in 0..30 {
        let f = modes.omega(j) / (2.0 * std::f64::consts::PI);
        let exact = shear_building_hz(n, 1000.0, 1e6, j + 1);
        assert!((f - exact).abs() <= 1e-9 * exact, "mode {}: {f} vs {exact}", j + 1);
        assert!(modes.residual[j] < 1e-8, "mode {} residual {}", j + 1, modes.residual[j]);
    }
    assert!(modes.m_orthogonality < 1e-10, "{}", modes.m_orthogonality);
}

#[test]
fn lanczos_with_restarts_and_with_early_stop_keeps_the_closed_form() {
    // The same 400-storey chain through the solver's two ends: a basis of only 46 columns
    // (30 + 4 blocks of the default 4) must restart thickly (and may grow by blocks first),
    // the default basis is stopped by the per-block convergence test before it is full. Both
    // to 1e-9 (see above).
    let n = 400;
    let (model, mats) = chain(n, 1000.0, 1e6, false);
    for subspace in [Some(46), None] {
        let opts = EigenOptions { modes: 30, dense_limit: 0, subspace, ..EigenOptions::default() };
        let modes = solve(&model, &mats, &opts);
        for j in 0..30 {
            let f = modes.omega(j) / (2.0 * std::f64::consts::PI);
            let exact = shear_building_hz(n, 1000.0, 1e6, j + 1);
            assert!((f - exact).abs() <= 1e-9 * exact, "{subspace:?}: mode {}: {f} vs {exact}", j + 1);
        }
        let s = modes.stats;
        if subspace.is_some() {
            assert!(s.restarts > 0, "a 46-column basis cannot hold 30 converged modes: {s:?}");
        } else {
            // default basis max(6·30 + 4·b, 30 + 8·b) columns
            let b = opts.block_for(s.nnz_l);
            assert_eq!(b, 4, "the automatic block of a small factor");
            let full = (6 * 30 + 4 * b).max(30 + 8 * b);
            assert_eq!(s.restarts, 0, "{s:?}");
            assert!(s.block_solves * b < full, "stopped only when full: {s:?}");
        }
    }
}

#[test]
fn a_basis_that_spans_the_whole_space_keeps_the_closed_form() {
    // 36 storeys, 34 modes wanted by Lanczos: the basis grows to all 36 DOFs (the Krylov
    // space is exhausted and the solve ends on the whole space); the modes still meet the
    // closed form to 1e-9 (see above) and stay M-orthonormal.
    let n = 36;
    let (model, mats) = chain(n, 1000.0, 1e6, false);
    let modes = solve(&model, &mats, &EigenOptions { modes: 34, dense_limit: 0, ..EigenOptions::default() });
    for j in 0..34 {
        let f = modes.omega(j) / (2.0 * std::f64::consts::PI);
        let exact = shear_building_hz(n, 1000.0, 1e6, j + 1);
        assert!((f - exact).abs() <= 1e-9 * exact, "mode {}: {f} vs {exact}", j + 1);
    }
    assert!(modes.m_orthogonality < 1e-10, "{}", modes.m_orthogonality);
}

#[test]
fn an_unreachable_tolerance_stops_at_the_rounding_floor_with_a_note() {
    // A residual tolerance of 1e-20 lies below the rounding of the solves with the factor
    // (explicit residuals cannot fall below ≈ ε·κ). The pairs that stop improving tenfold
    // between explicit checks at or below the floor limit (1e-8) are accepted: the solve
    // ends, says so, and the eigenvalues keep the closed form to 1e-9 (errors second order
    // in a residual ≤ 1e-8).
    let n = 400;
    let (model, mats) = chain(n, 1000.0, 1e6, false);
    let opts = EigenOptions { modes: 10, dense_limit: 0, tol: 1e-20, ..EigenOptions::default() };
    let modes = solve(&model, &mats, &opts);
    let floor = modes.stats.floor_residual.expect("pairs accepted at the rounding floor");
    assert!(floor > 1e-20 && floor <= eigen::FLOOR_TOL, "floor residual {floor:e}");
    assert!(
        modes.notes.iter().any(|m| m.contains("rounding floor") && m.contains("tolerance 1e-20")),
        "{:?}",
        modes.notes
    );
    for j in 0..10 {
        let f = modes.omega(j) / (2.0 * std::f64::consts::PI);
        let exact = shear_building_hz(n, 1000.0, 1e6, j + 1);
        assert!((f - exact).abs() <= 1e-9 * exact, "mode {}: {f} vs {exact}", j + 1);
    }
}

#[test]
fn seven_fold_repeated_eigenvalue_comes_out_seven_times() {
    // VERIFICATION B16: seven identical, uncoupled oscillators (each a 1-storey building on
    // the same base) plus a long chain so that the sparse path is taken. ω² = k/m = 10 (between the chain's 5th and 6th).
    let (mut model, mut mats) = chain(300, 1000.0, 1e6, false);
    let base = 0;
    for r in 0..7 {
        let idx = model.nodes.len();
        model.nodes.push(Node {
            id: NodeId(10_000 + r),
            xyz: [1.0 + r as f64, 0.0, 0.0],
            loc: SourceLoc::default(),
        });
        model.elements.push(Element {
            id: ElementId(10_000 + r),
            kind: ElementType::Spring2,
            nodes: vec![base, idx],
            property: None,
            prestress: None,
            loc: SourceLoc::default(),
        });
        let mut kk = DMatrix::zeros(12, 12);
        kk[(0, 0)] = 10.0;
        kk[(6, 6)] = 10.0;
        kk[(0, 6)] = -10.0;
        kk[(6, 0)] = -10.0;
        let mut mm = DMatrix::zeros(12, 12);
        mm[(6, 6)] = 1.0;
        mats.push(ElementMatrices { k: kk, m: mm });
    }
    let modes = solve(&model, &mats, &EigenOptions { modes: 40, dense_limit: 0, ..EigenOptions::default() });
    let count = modes.lambda.iter().filter(|&&l| (l - 10.0).abs() < 1e-8 * 10.0).count();
    assert_eq!(count, 7, "eigenvalues: {:?}", modes.lambda);
}

#[test]
fn free_chain_has_one_rigid_body_mode() {
    // VERIFICATION B1: unsupported, the chain has one rigid-body mode (ω = 0) in x.
    let (model, mats) = chain(300, 1000.0, 1e6, true);
    let modes = solve(&model, &mats, &EigenOptions { modes: 5, dense_limit: 0, ..EigenOptions::default() });
    assert_eq!(modes.rigid, 1, "{:?}", modes.lambda);
    // free–free chain of N + 1 equal masses: λ_j = 4(k/m) sin²(jπ / (2(N + 1)))
    for j in 1..5 {
        let exact = 4.0 * 1e3 * (j as f64 * std::f64::consts::PI / (2.0 * 301.0)).sin().powi(2);
        assert!((modes.lambda[j] - exact).abs() <= 1e-9 * exact, "{} vs {exact}", modes.lambda[j]);
    }
}

#[test]
fn more_modes_than_mass_dofs_are_capped() {
    // VERIFICATION B18/B3: 5 mass-carrying DOFs, 8 modes asked for.
    let (model, mats) = chain(5, 1000.0, 1e6, false);
    let modes = solve(&model, &mats, &EigenOptions { modes: 8, ..EigenOptions::default() });
    assert_eq!(modes.len(), 5);
    assert_eq!(modes.notes[0], "8 modes requested but the model has only 5 DOFs with mass: solving 5");
}
