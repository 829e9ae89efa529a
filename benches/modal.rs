//! Benchmark of the modal core (release): a generated ~20,000-DOF beam/truss lattice mast,
//! its 30 lowest modes; assemble, factor and solve times, residuals, and scipy's eigsh on
//! the same K and M for a ratio (when python3 with scipy is available).
//!
//! Run: `cargo bench --bench modal`.

#[path = "common/scipy.rs"]
mod scipy;

use std::time::Instant;

use deckspec::eigen::EigenOptions;
use deckspec::generate::lattice::LatticeMast;
use deckspec::modes::{ModalOptions, analyse};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> anyhow::Result<()> {
    // DECKSPEC_MODAL_GRID=4 or 5 runs one variant only.
    let only: Option<usize> = std::env::var("DECKSPEC_MODAL_GRID").ok().and_then(|s| s.parse().ok());
    let runs: usize = std::env::var("DECKSPEC_MODAL_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(5);
    let variants = [
        ("4x4 grid, 0.5 m bays (default with_dofs)", LatticeMast::with_dofs(20_000)),
        ("5x5 grid, 0.75 m bays (wide separators)", LatticeMast::with_grid_dofs(5, 0.75, 20_000)),
    ];
    for (label, mast) in variants {
        if only.is_some_and(|g| g != mast.nx) {
            continue;
        }
        println!("== {label}");
        run(&mast, runs.max(1))?;
    }
    Ok(())
}

fn run(mast: &LatticeMast, runs: usize) -> anyhow::Result<()> {
    let text = mast.to_inp();
    let t0 = Instant::now();
    let model = deckspec::input::parse_inp_str(&text, "lattice.inp")?;
    let parse_s = t0.elapsed().as_secs_f64();
    // DECKSPEC_MODAL_BLOCK / DECKSPEC_MODAL_SUBSPACE / DECKSPEC_MODAL_TOL / DECKSPEC_MODAL_SHIFT
    // override the Lanczos block, subspace, tolerance and shift σ (rad²/s², negative).
    let env = |name: &str| std::env::var(name).ok().and_then(|s| s.parse::<usize>().ok());
    let defaults = EigenOptions::default();
    let eigen = EigenOptions {
        modes: 30,
        block: env("DECKSPEC_MODAL_BLOCK").unwrap_or(defaults.block),
        subspace: env("DECKSPEC_MODAL_SUBSPACE").or(defaults.subspace),
        tol: std::env::var("DECKSPEC_MODAL_TOL").ok().and_then(|s| s.parse().ok()).unwrap_or(defaults.tol),
        shift: std::env::var("DECKSPEC_MODAL_SHIFT").ok().and_then(|s| s.parse().ok()).or(defaults.shift),
        ..defaults
    };
    let opts = ModalOptions { eigen, reference: None };
    let (mut totals, mut factor, mut solve, mut sturm, mut eig, mut op) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let (mut orth, mut ritz) = (vec![], vec![]);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let a = analyse(&model, &opts)?;
        totals.push(t.elapsed().as_secs_f64());
        factor.push(a.timing.factor);
        solve.push(a.timing.solve);
        sturm.push(a.timing.sturm);
        op.push(a.modes.stats.op_s);
        orth.push(a.modes.stats.orth_s);
        ritz.push(a.modes.stats.ritz_s);
        eig.push(a.timing.factor + a.timing.solve);
        last = Some(a);
    }
    let a = last.ok_or_else(|| anyhow::anyhow!("no run"))?;
    let n = a.system.n();
    println!(
        "lattice mast {}x{}x{} levels: {} nodes, {} elements, {} free DOFs, nnz(K upper) {}, nnz(L) {}",
        mast.nx,
        mast.ny,
        mast.levels,
        model.nodes.len(),
        model.elements.len(),
        n,
        a.system.k.val().len(),
        a.modes.stats.nnz_l
    );
    println!("parse {parse_s:.3} s");
    println!(
        "medians over {runs} runs: factor {:.3} s, Lanczos {:.3} s (block solves {:.3} s, orthogonalisation {:.3} s, Rayleigh–Ritz and restarts {:.3} s), Sturm check {:.3} s (separate); {} block solves ({} with a second Gram–Schmidt pass), {} restarts",
        median(factor),
        median(solve),
        median(op),
        median(orth),
        median(ritz),
        median(sturm),
        a.modes.stats.block_solves,
        a.modes.stats.second_passes,
        a.modes.stats.restarts
    );
    let total = median(totals.clone());
    println!(
        "30 modes, whole analysis (elements → modes, Sturm check included): median {total:.3} s (min {:.3}, max {:.3})",
        totals.iter().copied().fold(f64::INFINITY, f64::min),
        totals.iter().copied().fold(0.0, f64::max)
    );
    let eig_only = median(eig);
    println!("eigen solve alone (factor + Lanczos): median {eig_only:.3} s (target < 0.5 s)");
    if std::env::var("DECKSPEC_MODAL_VERBOSE").is_ok() {
        let r: Vec<String> = a.modes.residual.iter().map(|r| format!("{r:.0e}")).collect();
        println!("residuals per mode: {}", r.join(" "));
    }
    println!(
        "max residual ‖Kφ−λMφ‖/‖Kφ‖ = {:.2e}, max |ΦᵀMΦ − I| = {:.2e}, f1 = {:.5} Hz, f30 = {:.5} Hz",
        a.modes.residual.iter().copied().fold(0.0, f64::max),
        a.modes.m_orthogonality,
        a.frequency_hz(0),
        a.frequency_hz(a.modes.len() - 1)
    );

    // scipy on the same matrices (DECKSPEC_MODAL_SCIPY=0 skips it)
    scipy::compare(&a, eig_only, "DECKSPEC_MODAL_SCIPY")
}
