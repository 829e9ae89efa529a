//! Unit tests of the eigen solver beside its code (`crate::eigen`).

use super::*;
use faer::sparse::{SparseColMat, Triplet};

/// K = diag(1, 2, …, n), M = I: eigenvalues 1, 2, 3, ….
fn diagonal_system(n: usize) -> SystemMatrices {
    let k: Vec<_> = (0..n).map(|i| Triplet::new(i, i, (i + 1) as f64)).collect();
    let m: Vec<_> = (0..n).map(|i| Triplet::new(i, i, 1.0)).collect();
    SystemMatrices {
        k: SparseColMat::try_new_from_triplets(n, n, &k).expect("K"),
        m: SparseColMat::try_new_from_triplets(n, n, &m).expect("M"),
    }
}

#[test]
fn the_automatic_block_is_wide_only_on_a_large_factor() {
    let auto = EigenOptions::default();
    assert_eq!(auto.block, 0);
    assert_eq!(auto.block_for(LARGE_FACTOR - 1), 4);
    assert_eq!(auto.block_for(LARGE_FACTOR), WIDE_BLOCK);
    // a block given is kept on any factor (at least 2, for repeated eigenvalues)
    for (given, used) in [(4, 4), (8, 8), (1, 2)] {
        let opts = EigenOptions { block: given, ..EigenOptions::default() };
        assert_eq!(opts.block_for(LARGE_FACTOR), used);
        assert_eq!(opts.block_for(10), used);
    }
    assert_eq!(auto.resolved(LARGE_FACTOR).block, WIDE_BLOCK);
}

#[test]
fn blocks_of_twelve_give_the_frequencies_of_blocks_of_four() {
    // The wide block of large factors on a small C3D10 column (6 × 2 × 2 cells, 900 free
    // DOFs, sparse path): the same 12 eigenvalues to 1e-11 relative. Both runs hold the
    // Ritz residuals to 1e-10 and the eigenvalue error is second order in them (≈ 1e-20,
    // plus the rounding of the solves, ≈ 1e-13 here), so 1e-11 leaves room only for
    // rounding; measured 1.1e-14, with 17 block solves of 4 against 12 of 12.
    let sys = crate::eigen::c3d10_column([0.6, 0.2, 0.2], [6, 2, 2]);
    assert_eq!(sys.n(), 900);
    let solve_with_block =
        |block| solve(&sys, &EigenOptions { modes: 12, block, ..EigenOptions::default() }).expect("modes");
    let (four, twelve) = (solve_with_block(4), solve_with_block(WIDE_BLOCK));
    let auto = solve_with_block(0);
    assert_eq!(auto.lambda, four.lambda, "the automatic block on a small factor is 4");
    let worst = four.lambda.iter().zip(&twelve.lambda).map(|(a, b)| ((a - b) / a).abs()).fold(0.0, f64::max);
    assert!(worst <= 1e-11, "blocks of 4 and 12 differ by {worst:e}");
    assert!(twelve.stats.block_solves < four.stats.block_solves);
}

#[test]
fn a_tolerance_out_of_range_is_refused() {
    let sys = diagonal_system(4);
    for tol in [0.0, -1e-8, 1e-3, f64::NAN] {
        let err = solve(&sys, &EigenOptions { tol, ..EigenOptions::default() }).expect_err("refused");
        assert_eq!(
            err.to_string(),
            format!(
                "the Lanczos residual tolerance {tol:e} is not in (0, 1e-4]: give a positive value such as \
                 1e-10 (the default) or 1e-8"
            )
        );
    }
    assert!(solve(&sys, &EigenOptions { modes: 2, tol: 1e-4, ..EigenOptions::default() }).is_ok());
}

#[test]
fn the_sturm_check_finds_a_missed_eigenvalue() {
    let sys = diagonal_system(300);
    let symbolic = Symbolic::new(&sys).expect("analysis");
    // All of 1, 2, 3, 4 returned: nothing missed.
    assert_eq!(no_mode_missed(&sys, &symbolic, &[1.0, 2.0, 3.0, 4.0], 1e-9, None), Ok((true, false)));
    // 3 left out: K − τM (τ = 4 + 4e-6 + 1e-9) has 4 negative pivots for 3 modes returned;
    // the limit √τ/2π = 0.318310 Hz.
    let err = no_mode_missed(&sys, &symbolic, &[1.0, 2.0, 4.0], 1e-9, None).expect_err("missed");
    assert_eq!(
        err.to_string(),
        "the eigen solver missed modes: 3 modes returned below 0.318310 Hz, but K − τM has 4 negative pivots"
    );
}

#[test]
fn a_count_made_ahead_decides_only_what_it_proves() {
    let sys = diagonal_system(300);
    let symbolic = Symbolic::new(&sys).expect("analysis");
    let lambda = [1.0, 2.0, 3.0, 4.0];
    let tau = sturm_tau(4.0, 1e-9);
    // A count of 4 at a τₑ at or above τ: at most 4 below τ, decided without a factorisation.
    assert_eq!(no_mode_missed(&sys, &symbolic, &lambda, 1e-9, Some((tau, 4))), Ok((true, true)));
    assert_eq!(no_mode_missed(&sys, &symbolic, &lambda, 1e-9, Some((4.5, 4))), Ok((true, true)));
    // τₑ below τ proves nothing about (τₑ, τ): counted again at τ (4, made, not ahead).
    assert_eq!(no_mode_missed(&sys, &symbolic, &lambda, 1e-9, Some((3.999, 3))), Ok((true, false)));
    // More below τₑ than returned (here 5 below 5.5, an eigenvalue between τ and τₑ): only
    // the count at τ can tell, and it holds.
    assert_eq!(no_mode_missed(&sys, &symbolic, &lambda, 1e-9, Some((5.5, 5))), Ok((true, false)));
    // With 3 left out, a count ahead above the returned number does not hide the miss: the
    // same message as without it.
    let err = no_mode_missed(&sys, &symbolic, &[1.0, 2.0, 4.0], 1e-9, Some((tau, 4))).expect_err("missed");
    assert_eq!(
        err.to_string(),
        "the eigen solver missed modes: 3 modes returned below 0.318310 Hz, but K − τM has 4 negative pivots"
    );
}

#[test]
fn the_sturm_check_made_ahead_leaves_the_modes_bit_for_bit_and_decides_the_check() {
    // 400 DOFs (sparse path, below the 4,000 of the two-thread block solves), eigenvalues
    // 1..400: the count at the τ of the highest Ritz value, made on a second thread during
    // the run, decides the check; the modes are the same to the last bit as with the check
    // made after the run (the overlap only moves the inertia count in time).
    let sys = diagonal_system(400);
    let base = EigenOptions { modes: 12, memory_limit: MemoryLimit::Off, ..EigenOptions::default() };
    let ahead = solve(&sys, &EigenOptions { sturm_overlap: true, ..base.clone() }).expect("overlapped");
    let after = solve(&sys, &EigenOptions { sturm_overlap: false, ..base }).expect("sequential");
    assert_eq!(ahead.lambda, after.lambda);
    assert_eq!(ahead.phi, after.phi);
    assert_eq!(ahead.stats.block_solves, after.stats.block_solves);
    assert!(!after.stats.sturm_ahead);
    let two_cores = std::thread::available_parallelism().is_ok_and(|p| p.get() >= 2);
    assert_eq!(ahead.stats.sturm_ahead, two_cores);
    for (j, l) in ahead.lambda.iter().enumerate() {
        assert!((l - (j + 1) as f64).abs() <= 1e-9 * (j + 1) as f64, "{j}: {l}");
    }
}
