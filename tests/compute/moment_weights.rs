//! Moment weights (`response::psd::weights`): an output's spectral moments as a dot product of
//! per-wave-node weights with the wave spectrum equal the PSD engine's moments on the deck PSD
//! the deposit builds from that spectrum; the deposit as a linear map equals the deposit; the
//! engine-free grid-convergence check equals the engine's.

use deckspec::excitation::deck::{
    DeckKernel, DeckOptions, DeckRequest, Vessel, deck_psd_from_kernels, table_from_terms, wave_range,
};
use deckspec::excitation::parametric_vessel::{ParametricVessel, RollSpec};
use deckspec::excitation::wave::WaveSpectrum;
use deckspec::modal::{ModalBasis, OutputCoefficients, Quantity};
use deckspec::response::grid::{CoveragePolicy, GridOptions};
use deckspec::response::psd::weights::MomentWeights;
use deckspec::response::psd::{PsdEngine, PsdOptions, grid_convergence, integration_grid};

/// Four modes inside and above the wave band, participating in all six directions, with a
/// relative displacement, an absolute acceleration (derivative 2 with direct terms) and a
/// force with direct terms (as base forces have).
fn basis() -> ModalBasis {
    let out = |name: &str, quantity, derivative, modal: Vec<f64>, direct| OutputCoefficients {
        name: name.into(),
        quantity,
        derivative,
        modal,
        direct,
    };
    ModalBasis {
        omega: vec![0.9, 1.7, 3.2, 6.5],
        participation: vec![
            [0.8, 0.1, 0.3, 0.05, 0.1, 0.02],
            [0.2, -0.7, -0.9, 0.3, 0.0, 0.1],
            [-0.4, 0.6, 0.5, -0.2, 0.2, 0.0],
            [0.1, 0.2, -0.3, 0.4, -0.3, 0.2],
        ],
        total_mass: [1.0; 6],
        reference_point: [0.0; 3],
        outputs: vec![
            out("y", Quantity::Displacement, 0, vec![1.0, -0.5, 0.25, 0.1], [0.0; 6]),
            out("a", Quantity::Acceleration, 2, vec![0.3, 0.8, -0.2, 0.5], [1.0, 0.0, 0.2, 0.0, 0.0, 0.0]),
            out("f", Quantity::Force, 0, vec![2.0, 1.0, -1.5, 0.7], [0.5, -0.3, 0.0, 0.1, 0.0, 0.2]),
        ],
    }
}

/// `got` against `want` for every output and moment: relative `tol`.
fn agree(
    got: &[deckspec::response::stats::Moments],
    want: &[deckspec::response::stats::Moments],
    tol: f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    for (g, w) in got.iter().zip(want) {
        for (a, b) in [(g.m0, w.m0), (g.m1, w.m1), (g.m2, w.m2), (g.m4, w.m4)] {
            let rel = (a - b).abs() / b.abs();
            assert!(b > 0.0 && rel <= tol, "{a} vs {b}: {rel:.2e}");
            worst = worst.max(rel);
        }
    }
    worst
}

/// Beam seas at rest, following seas at 12 kn (negative encounter frequencies and the fold
/// of the encounter map, where the deposit conjugates), head seas at 12 kn; zero and clamp
/// coverage (clamp applies the end rows beyond the table). For each: the weights' moments
/// equal `PsdEngine::moments_many` on the deck PSD of `deck_psd_from_kernels`, the table of
/// `table_from_terms` equals that deck PSD, the applied and table variances equal the
/// engine's Σ₀ diagonal and `DeckPsd::variance`, and `grid_convergence` equals the engine's
/// report. Tolerance 1e-8 relative: the same terms summed in another association (rounding,
/// ≈ 1e-13), except that the engine's Cholesky drops every pivot below 1e-12 of the node's
/// largest auto-spectrum, also a true remainder of a rank-two node (following seas, the
/// fold): that changes a direction whose auto-spectrum is 1e-4 of the largest (a rotation in
/// rad/s² beside a translation in m/s²) by up to 1e-8 relative, and a direction's
/// variance by up to 1e-12 of the sum of all six (the applied variances are checked against
/// that). The weights keep those remainders. Measured: the moments 7.2e-12 (the worst output
/// and moment of the six cases); pitch in beam seas, 1e-6 of the heave, 3.4e-8.
#[test]
fn weights_give_the_engine_moments_to_rounding() {
    let basis = basis();
    let xi = [0.02, 0.03, 0.02, 0.05];
    let vessel = Vessel::Parametric(
        ParametricVessel::new(120.0, 20.0, 7.5, 0.7, RollSpec::Gm(1.5), 0.05).expect("vessel"),
    );
    let spectrum = WaveSpectrum::jonswap(3.0, 8.0, Some(3.3)).expect("spectrum");
    let other = WaveSpectrum::jonswap(5.0, 11.0, None).expect("spectrum");
    let (mut worst, mut worst_var): (f64, f64) = (0.0, 0.0);
    for (heading_deg, speed_m_s) in [(90.0_f64, 0.0), (30.0, 6.17), (180.0, 6.17)] {
        for policy in [CoveragePolicy::Zero, CoveragePolicy::Clamp] {
            let options = DeckOptions::default();
            let range = wave_range(&spectrum, &vessel, &options).expect("range");
            let request = DeckRequest {
                heading_rad: heading_deg.to_radians(),
                speed_m_s,
                point_m: [20.0, -6.0, 12.0],
                spreading: None,
            };
            let kernel = DeckKernel::new(
                &vessel,
                request.heading_rad,
                speed_m_s,
                request.point_m,
                range,
                options.n_wave,
            )
            .expect("kernel");
            let kernels = [(kernel, 1.0)];
            let grid_options = GridOptions { coverage: policy, ..GridOptions::default() };
            let opts = PsdOptions { grid: grid_options.clone(), ..PsdOptions::default() };
            let (deck, _) =
                deck_psd_from_kernels(&spectrum, &kernels, range, &request, &options).expect("deck");
            let (grid, _) = integration_grid(&basis, &deck, &xi, &grid_options).expect("grid");
            let n = deck.omega.len();
            let h = deck.omega[1];
            let k = &kernels[0].0;
            let terms = k.deposit_terms(1.0, h, n, 0);
            let weights = MomentWeights::new(
                &basis,
                &xi,
                &basis.outputs,
                &deck.omega,
                &terms,
                k.omega.len(),
                &grid,
                policy,
            )
            .expect("weights");
            // The same weights serve every spectrum on this kernel (linearity).
            for s in [&spectrum, &other] {
                let (deck, _) = deck_psd_from_kernels(s, &kernels, range, &request, &options).expect("deck");
                let values: Vec<f64> = k.omega.iter().map(|&w| s.density(w)).collect();
                let table = table_from_terms(&terms, &values, h, n, deck.mean);
                let top = deck.s.iter().map(|m| m[2][2].re.max(m[1][1].re)).fold(0.0, f64::max);
                for (a, b) in table.s.iter().zip(&deck.s) {
                    for p in 0..6 {
                        for q in 0..6 {
                            assert!((a[p][q] - b[p][q]).norm() <= 1e-12 * top, "table [{p}][{q}]");
                        }
                    }
                }
                let engine = PsdEngine::new(&basis, &deck, &xi, &opts).expect("engine");
                assert_eq!(engine.grid, grid, "the grid depends on the table's frequencies only");
                let want = engine.moments_many(&basis.outputs).expect("moments");
                let got = weights.moments(&values).expect("weights' moments");
                worst = worst.max(agree(&got, &want, 1e-8));
                let (applied, own) = weights.variances(&values).expect("variances");
                let sigma = engine.applied_covariance();
                // The pivots the engine drops are below 1e-12 of the node's largest auto-spectrum:
                // integrated, below 1e-12 of the sum of the six variances (10× margin), which
                // matters for the weak directions (pitch in beam seas).
                let floor = 1e-11 * (0..6).map(|d| sigma[d][d]).sum::<f64>();
                for d in 0..6 {
                    let (a, b) = (applied[d], sigma[d][d]);
                    assert!((a - b).abs() <= 1e-10 * b + floor, "applied {d}: {a} vs {b}");
                    if b > 1e3 * floor {
                        worst_var = worst_var.max((a - b).abs() / b);
                    }
                    let (a, b) = (own[d], deck.variance(d));
                    assert!((a - b).abs() <= 1e-10 * b.abs().max(1e-300), "table {d}: {a} vs {b}");
                }
                let mine = grid_convergence(&basis, &deck, &xi, &grid, &opts).expect("check");
                let theirs = engine.convergence.as_ref().expect("engine's check");
                assert_eq!((mine.worst_mode, mine.converged), (theirs.worst_mode, theirs.converged));
                // The diagonals agree to 1e-12 relative, so their relative changes to 1e-12 absolute.
                assert!(
                    (mine.max_rel_change - theirs.max_rel_change).abs() <= 1e-10,
                    "{mine:?} vs {theirs:?}"
                );
            }
        }
    }
    eprintln!("moment weights against the engine: moments {worst:.2e}, applied variances {worst_var:.2e}");
}
