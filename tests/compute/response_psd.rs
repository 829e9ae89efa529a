//! Verification of the spectral response engine: VERIFICATION A6–A8, CQC vs the exact
//! (non-modal) PSD response, mean response vs statics, overlap, damping and bad inputs.

use deckspec::excitation::base::{DeckPsd, DesignSpectrum, Interpolation};
use deckspec::modal::{ModalBasis, OutputCoefficients, Quantity};
use deckspec::response::damping::{Damping, rayleigh_fit};
use deckspec::response::extremes::{
    MaxOf, davenport, davenport_cdf, davenport_fractile, davenport_most_probable, davenport_peak_factor,
    vanmarcke_peak_factor,
};
use deckspec::response::frf::{h, output_psd_from_transfer, output_transfer};
use deckspec::response::grid::{CoveragePolicy, FrequencyGrid, GridOptions};
use deckspec::response::overlap::{overlap_coefficient, structure_overlap};
use deckspec::response::psd::{PsdEngine, PsdOptions};
use deckspec::response::rsm::{
    DirectionRule, RsmSpectrum, RsmVariant, combine, cqc_coefficient, modal_maxima,
};
use deckspec::response::stats::SpectralStats;
use deckspec::response::{ResponseError, Stat};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use num_complex::Complex64;
use std::f64::consts::PI;

const G: f64 = 9.80665;

fn out(name: &str, derivative: u8, modal: Vec<f64>, direct: [f64; 6]) -> OutputCoefficients {
    let quantity = if derivative == 2 { Quantity::Acceleration } else { Quantity::Displacement };
    OutputCoefficients { name: name.into(), quantity, derivative, modal, direct }
}

/// SDOF of unit mass on a base moving in z: Γ = 1 (φ = 1, M R = 1).
fn sdof(omega: f64) -> ModalBasis {
    ModalBasis {
        omega: vec![omega],
        participation: vec![[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]],
        total_mass: [1.0; 6],
        reference_point: [0.0; 3],
        outputs: vec![
            out("z rel", 0, vec![1.0], [0.0; 6]),
            out("z abs acc", 2, vec![1.0], [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
        ],
    }
}

fn white_z(omega: &[f64], s_per_rad: f64) -> DeckPsd {
    let auto: Vec<[f64; 6]> = omega.iter().map(|_| [0.0, 0.0, s_per_rad, 0.0, 0.0, 0.0]).collect();
    DeckPsd::from_auto(omega.to_vec(), &auto).expect("valid white-noise table")
}

/// Modal basis of a dense (M, K) system with base influence r (direction x).
fn dense_basis(m: &DMatrix<f64>, k: &DMatrix<f64>, r: &DVector<f64>) -> (ModalBasis, DMatrix<f64>) {
    let n = m.nrows();
    let mh = DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 / m[(i, i)].sqrt() } else { 0.0 });
    let a = &mh * k * &mh;
    let eig = SymmetricEigen::new(a);
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let phi = DMatrix::from_fn(n, n, |i, j| (&mh * eig.eigenvectors.column(idx[j]))[i]);
    let omega: Vec<f64> = idx.iter().map(|&i| eig.eigenvalues[i].sqrt()).collect();
    let mr = m * r;
    let participation = (0..n).map(|j| [phi.column(j).dot(&mr), 0.0, 0.0, 0.0, 0.0, 0.0]).collect();
    let outputs =
        (0..n).map(|i| out(&format!("u{i}"), 0, phi.row(i).iter().copied().collect(), [0.0; 6])).collect();
    let tm = r.dot(&mr);
    (
        ModalBasis {
            omega,
            participation,
            total_mass: [tm, 0.0, 0.0, 0.0, 0.0, 0.0],
            reference_point: [0.0; 3],
            outputs,
        },
        phi,
    )
}

// ---------- A6 ----------

#[test]
fn a6_sdof_white_noise_every_unit_convention() {
    let fn_hz = 10.0;
    let w0 = 2.0 * PI * fn_hz;
    let xi = 0.05;
    let g0 = 0.01 * G * G; // (m/s²)²/Hz, one-sided
    let basis = sdof(w0);
    // Table up to 100 ω₀: the missing tail ∫ S/ω⁴ is (4ξ/3π)(1/100)³ ≈ 2e-8 of σ².
    let f_hz = [0.0, 1.0, 5.0, 10.0, 20.0, 1000.0];
    // (a) one-sided per Hz → per rad/s: S(ω) = G(f)/2π.
    let per_hz = white_z(&f_hz.map(|f| 2.0 * PI * f), g0 / (2.0 * PI));
    // (b) one-sided per rad/s, given directly.
    let s1 = g0 / (2.0 * PI);
    let per_rad = white_z(&f_hz.map(|f| 2.0 * PI * f), s1);
    // (c) two-sided per rad/s S₂ = S₁/2, folded onto ω ≥ 0 by doubling.
    let s2 = s1 / 2.0;
    let two_sided = white_z(&f_hz.map(|f| 2.0 * PI * f), 2.0 * s2);
    let exact = (g0 / (8.0 * xi * w0.powi(3))).sqrt();
    for deck in [per_hz, per_rad, two_sided] {
        let e = PsdEngine::new(&basis, &deck, &[xi], &PsdOptions::default()).unwrap();
        let m = e.moments(&basis.outputs[0]).unwrap();
        let sigma = m.m0.sqrt();
        // Reference 3.1133 mm given to 5 digits: ±5e-5 mm.
        eprintln!("A6: σ_z = {:.6} mm, rel. error {:.2e}", sigma * 1e3, sigma / exact - 1.0);
        assert!((sigma * 1e3 - 3.1133).abs() < 5e-5, "σ_z = {} mm", sigma * 1e3);
        // The grid quadrature against the closed form: 1e-5 relative (tan-clustered trapezoid).
        assert!((sigma / exact - 1.0).abs() < 1e-5, "σ_z/exact = {}", sigma / exact);
        // Miles: ω₀²σ_z = √(π/2 fn Q G₀) = 1.2533 g (exactly, for this model).
        assert!((w0 * w0 * sigma / G - 1.2533).abs() < 5e-5);
        // Absolute acceleration = −2ξω₀ż − ω₀²z: σ² = ω₀⁴σ_z²(1 + 4ξ²) (direct-term path);
        // tail beyond the table 16ξ³/(100π) ≈ 6e-6 relative in σ².
        let ma = e.moments(&basis.outputs[1]).unwrap();
        let sa = ma.m0.sqrt();
        let sa_exact = w0 * w0 * exact * (1.0 + 4.0 * xi * xi).sqrt();
        assert!((sa / sa_exact - 1.0).abs() < 1e-5, "σ_abs/exact = {}", sa / sa_exact);
        let conv = e.convergence.clone().unwrap();
        assert!(conv.converged, "{conv:?}");
        // ν₀⁺ of the relative displacement of a lightly damped SDOF under white noise: exactly
        // f_n for the infinite band (λ₂/λ₀ = ω₀²); the tail of ω²|H|² adds (4ξ/π)(ω₀/W) ≈ 6e-4.
        let st = SpectralStats::from_moments(&m);
        let nu = st.nu0_hz.value().unwrap();
        assert!((nu / fn_hz - 1.0).abs() < 2e-3, "ν₀ = {nu}");
    }
}

// ---------- A7 ----------

#[test]
fn a7_cqc_coefficients() {
    let r = [0.5, 0.8, 0.9, 0.95, 1.0];
    let ref05 = [0.01849, 0.16563, 0.47303, 0.79141, 1.0];
    let ref02 = [0.00301, 0.03082, 0.12570, 0.37799, 1.0];
    for i in 0..5 {
        // The references are rounded to 5 decimals: 1e-4 abs (the tolerance).
        assert!((cqc_coefficient(0.05, 0.05, r[i]) - ref05[i]).abs() < 1e-4, "ξ=0.05 r={}", r[i]);
        assert!((cqc_coefficient(0.02, 0.02, r[i]) - ref02[i]).abs() < 1e-4, "ξ=0.02 r={}", r[i]);
    }
    // Symmetric in the pair for equal damping: ρ(r) = ρ(1/r).
    assert!((cqc_coefficient(0.05, 0.05, 0.8) - cqc_coefficient(0.05, 0.05, 1.25)).abs() < 1e-14);
}

// ---------- A8 ----------

#[test]
fn a8_davenport_table() {
    let table = [(10.0, 2.415, 0.598), (100.0, 3.225, 0.423), (1000.0, 3.872, 0.345), (1e4, 4.426, 0.299)];
    for (n, e, s) in table {
        let (pe, ps) = davenport_peak_factor(n).unwrap();
        // The table is rounded to 3 decimals: 5e-4 abs.
        assert!((pe - e).abs() < 5e-4, "νT={n}: {pe}");
        assert!((ps - s).abs() < 5e-4, "νT={n}: {ps}");
    }
    // Fractile inverts the CDF; the mode is where the PDF peaks.
    let r90 = davenport_fractile(1000.0, 0.9).unwrap();
    assert!((davenport_cdf(r90, 1000.0) - 0.9).abs() < 1e-12);
    let mp = davenport_most_probable(1000.0).unwrap();
    let pdf = |r: f64| deckspec::response::extremes::davenport_pdf(r, 1000.0);
    assert!(pdf(mp) > pdf(mp - 1e-3) && pdf(mp) > pdf(mp + 1e-3));
    // Vanmarcke with δ → 1 tends to Davenport (within the asymptotic formula's own error, ~1 %).
    let (vm, _) = vanmarcke_peak_factor(1000.0, 1.0).unwrap();
    assert!((vm / 3.872 - 1.0).abs() < 0.02, "{vm}");
    // A narrow band lowers the factor.
    let (vn, _) = vanmarcke_peak_factor(1000.0, 0.1).unwrap();
    assert!(vn < vm);
}

#[test]
fn peak_statistics_refused_below_one_crossing() {
    let d = davenport(0.0, 1.0, &Stat::Value(0.001), Some(&Stat::Value(0.3)), 500.0, MaxOf::Y);
    assert_eq!(
        d.peak_factor,
        Stat::na(
            "fewer than one expected crossing in the duration (νT = 0.500): peak statistics are meaningless"
        )
    );
    assert_eq!(d.crossings, Stat::Value(0.5));
    let json = serde_json::to_string(&d.expected_max).unwrap();
    assert!(json.starts_with("{\"not_applicable\":"), "{json}");
    // |y| doubles the crossings.
    let d2 = davenport(0.0, 1.0, &Stat::Value(1.0), None, 500.0, MaxOf::AbsY);
    assert_eq!(d2.crossings, Stat::Value(1000.0));
}

// ---------- CQC / SRSS vs exact ----------

/// Primary (m₁ = 1, k₁ = 1) with a tuned secondary (μ = m₂/m₁): two close modes.
fn tuned_pair(mu: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, mu]);
    let k = DMatrix::from_row_slice(2, 2, &[1.0 + mu, -mu, -mu, mu]);
    (m, k)
}

#[test]
fn cqc_equals_exact_psd_sigma_for_close_modes_under_white_noise() {
    let (m, k) = tuned_pair(0.0025);
    let r = DVector::from_element(2, 1.0);
    let (basis, _phi) = dense_basis(&m, &k, &r);
    let ratio = basis.omega[0] / basis.omega[1];
    assert!(ratio > 0.93, "modes should be close: {ratio}");
    // Rayleigh damping ξ = 0.02 at both modes: classical, so modal decoupling is exact.
    let (f1, f2) = (basis.omega[0] / (2.0 * PI), basis.omega[1] / (2.0 * PI));
    let (a, b) = rayleigh_fit(f1, 0.02, f2, 0.02).unwrap();
    let xi = Damping::Rayleigh { a, b }.ratios(&basis.omega).unwrap();
    let c = &m * a + &k * b;
    let s0 = 0.3;
    let wmax = 200.0;
    let deck = {
        let w = vec![0.0, 0.5, 1.0, 2.0, wmax];
        let auto: Vec<[f64; 6]> = w.iter().map(|_| [s0, 0.0, 0.0, 0.0, 0.0, 0.0]).collect();
        DeckPsd::from_auto(w, &auto).unwrap()
    };
    // Exact σ² of u₁ from the full FRF (K − ω²M + iωC)⁻¹(−MR): composite Simpson on
    // [0, 200] with 400 000 intervals, 2 000 of them per half-power bandwidth (2ξω ≈ 0.04):
    // Simpson's error there is far below 1e-8 relative.
    let nint = 400_000;
    let hstep = wmax / nint as f64;
    let mr = &m * &r;
    let mut var_exact = [0.0; 2];
    for i in 0..=nint {
        let w = i as f64 * hstep;
        let wt = if i == 0 || i == nint {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let a11 = Complex64::new(k[(0, 0)] - w * w * m[(0, 0)], w * c[(0, 0)]);
        let a12 = Complex64::new(k[(0, 1)], w * c[(0, 1)]);
        let a22 = Complex64::new(k[(1, 1)] - w * w * m[(1, 1)], w * c[(1, 1)]);
        let det = a11 * a22 - a12 * a12;
        let (f1v, f2v) = (-mr[0], -mr[1]);
        let u1 = (a22 * f1v - a12 * f2v) / det;
        let u2 = (a11 * f2v - a12 * f1v) / det;
        var_exact[0] += wt * u1.norm_sqr() * s0;
        var_exact[1] += wt * u2.norm_sqr() * s0;
    }
    let sig_exact: Vec<f64> = var_exact.iter().map(|v| (v * hstep / 3.0).sqrt()).collect();
    // PSD engine (all cross terms kept) must match the exact σ: grid quadrature 1e-4.
    let e = PsdEngine::new(&basis, &deck, &xi, &PsdOptions::default()).unwrap();
    // CQC with modal "maxima" = modal σ under infinite-band white noise, Γ_ρ√(πS₀/(4ξω³)):
    // Der Kiureghian's coefficient is the exact white-noise correlation, so CQC is exact up
    // to the table's finite band (tail ∫_W^∞ S/ω⁴ ≈ 1e-7 relative).
    let maxima: Vec<[f64; 6]> = (0..2)
        .map(|j| {
            let s = (PI * s0 / (4.0 * xi[j] * basis.omega[j].powi(3))).sqrt();
            [basis.participation[j][0] * s, 0.0, 0.0, 0.0, 0.0, 0.0]
        })
        .collect();
    for i in 0..2 {
        let o = &basis.outputs[i];
        let psd_sigma = e.moments(o).unwrap().m0.sqrt();
        eprintln!(
            "2-DOF u{i}: exact {} PSD {psd_sigma} CQC {} SRSS {}",
            sig_exact[i],
            combine(&basis, &xi, &maxima, o, DirectionRule::Srss).unwrap().combined.cqc,
            combine(&basis, &xi, &maxima, o, DirectionRule::Srss).unwrap().combined.srss
        );
        assert!((psd_sigma / sig_exact[i] - 1.0).abs() < 1e-4, "PSD {psd_sigma} vs exact {}", sig_exact[i]);
        let rs = combine(&basis, &xi, &maxima, o, DirectionRule::Srss).unwrap();
        assert!(
            (rs.combined.cqc / sig_exact[i] - 1.0).abs() < 1e-4,
            "CQC {} vs {}",
            rs.combined.cqc,
            sig_exact[i]
        );
        // SRSS is visibly wrong here, and warned about.
        assert!((rs.combined.srss / sig_exact[i] - 1.0).abs() > 0.05);
        assert_eq!(
            rs.warnings,
            vec![format!(
                "modes 1 and 2 are closely spaced (ω ratio {ratio:.3} > 0.9): SRSS is unreliable, use CQC"
            )]
        );
    }
}

#[test]
fn srss_equals_cqc_for_well_separated_modes() {
    // 3-storey shear building (m = 1000 kg, k = 1e6 N/m): frequency ratios ≤ 0.36.
    let n = 3;
    let m = DMatrix::from_diagonal_element(n, n, 1000.0);
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        k[(i, i)] += 1e6;
        if i + 1 < n {
            k[(i, i)] += 1e6;
            k[(i, i + 1)] -= 1e6;
            k[(i + 1, i)] -= 1e6;
        }
    }
    let (basis, _) = dense_basis(&m, &k, &DVector::from_element(n, 1.0));
    let xi = vec![0.05; n];
    let spec = DesignSpectrum {
        period_s: vec![0.01, 10.0],
        damping: vec![0.05],
        sa: vec![vec![2.0, 2.0]],
        direction_scale: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    };
    let mx = modal_maxima(&basis, &xi, RsmSpectrum::Design(&spec), RsmVariant::Peak, CoveragePolicy::Error)
        .unwrap();
    for o in &basis.outputs {
        let r = combine(&basis, &xi, &mx, o, DirectionRule::Srss).unwrap();
        // Largest cross coefficient ρ(0.36) ≈ 0.005: CQC and SRSS within 1 %.
        assert!((r.combined.cqc / r.combined.srss - 1.0).abs() < 0.01, "{:?}", r.combined);
        assert!(r.combined.abs >= r.combined.cqc);
        assert!(r.warnings.is_empty());
    }
    // 100/30/30 with a single excited direction equals that direction's value.
    let r = combine(&basis, &xi, &mx, &basis.outputs[2], DirectionRule::Percent100_30_30).unwrap();
    assert!((r.combined.srss - r.per_direction[0].srss).abs() < 1e-15);
}

// ---------- mean ----------

#[test]
fn mean_response_equals_static_solution_with_all_modes() {
    let n = 4;
    let m = DMatrix::from_fn(n, n, |i, j| if i == j { 1000.0 + 100.0 * i as f64 } else { 0.0 });
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        let ki = 1e6 * (1.0 + 0.2 * i as f64);
        k[(i, i)] += ki;
        if i > 0 {
            k[(i - 1, i - 1)] += ki;
            k[(i - 1, i)] -= ki;
            k[(i, i - 1)] -= ki;
        }
    }
    let r = DVector::from_element(n, 1.0);
    let (basis, _) = dense_basis(&m, &k, &r);
    let amean = 0.3 * G; // e.g. gravity's component from a heel
    let mut deck = {
        let w = vec![0.1, 1000.0];
        DeckPsd::from_auto(w, &[[1e-6, 0.0, 0.0, 0.0, 0.0, 0.0], [1e-6, 0.0, 0.0, 0.0, 0.0, 0.0]]).unwrap()
    };
    deck.mean = [amean, 0.0, 0.0, 0.0, 0.0, 0.0];
    let e = PsdEngine::new(
        &basis,
        &deck,
        &[0.05; 4],
        &PsdOptions { check_convergence: false, ..Default::default() },
    )
    .unwrap();
    let stat = -k.clone().lu().solve(&(&m * &r * amean)).unwrap();
    for i in 0..n {
        let mu = e.mean(&basis.outputs[i]);
        // Modal sum of n exact terms: round-off only.
        assert!((mu / stat[i] - 1.0).abs() < 1e-10, "{mu} vs {}", stat[i]);
    }
}

// ---------- cross-spectrum convention ----------

#[test]
fn complex_cross_spectra_follow_s_ab_equals_a_a_conj_b() {
    // Two modes, x and y excitation with a 90° phase: S = A Aᴴ S_η with A = (1, i·0.7).
    let basis = ModalBasis {
        omega: vec![5.0, 7.0],
        participation: vec![[1.0, 0.4, 0.0, 0.0, 0.0, 0.0], [-0.3, 1.2, 0.0, 0.0, 0.0, 0.0]],
        total_mass: [2.0; 6],
        reference_point: [0.0; 3],
        outputs: vec![
            out("d", 0, vec![1.0, 0.8], [0.0; 6]),
            out("acc", 2, vec![0.5, -1.0], [1.0, 0.3, 0.0, 0.0, 0.0, 0.0]),
        ],
    };
    let amp = [Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.7)];
    let w: Vec<f64> = vec![0.5, 3.0, 6.0, 9.0, 40.0];
    let s: Vec<[[Complex64; 6]; 6]> = w
        .iter()
        .map(|_| {
            let mut m = [[Complex64::new(0.0, 0.0); 6]; 6];
            for a in 0..2 {
                for b in 0..2 {
                    m[a][b] = amp[a] * amp[b].conj() * 0.2;
                }
            }
            m
        })
        .collect();
    let deck = DeckPsd { omega: w, s, mean: [0.0; 6], interpolation: Interpolation::LogLog };
    let xi = [0.03, 0.04];
    let e =
        PsdEngine::new(&basis, &deck, &xi, &PsdOptions { check_convergence: false, ..Default::default() })
            .unwrap();
    for o in &basis.outputs {
        let curve = e.response_psd(o).unwrap();
        for (j, &wj) in e.grid.omega.iter().enumerate() {
            let t = output_transfer(&basis, o, &xi, wj);
            let y: Complex64 = (0..2).map(|a| t[a] * amp[a]).sum();
            let direct = y.norm_sqr() * 0.2;
            let mat = output_psd_from_transfer(&t, &deck.s[0]);
            assert!((curve[j] - direct).abs() <= 1e-10 * direct.max(1e-30), "ω={wj}");
            assert!((mat - direct).abs() <= 1e-10 * direct.max(1e-30));
        }
        // λ₀ from Λ (and E, Σ for the direct term) equals the trapezoid of the curve.
        let lam0 = e.moments(o).unwrap().m0;
        let trap: f64 = curve.iter().zip(&e.grid.weight).map(|(s, w)| s * w).sum();
        assert!((lam0 / trap - 1.0).abs() < 1e-10, "{lam0} vs {trap}");
    }
    // The transposed ordering (METHOD §4 literally, H*_ρH_σ with S_ab) gives another answer.
    let o = &basis.outputs[0];
    let wj = 6.0;
    let g = |r: usize, a: usize| basis.participation[r][a];
    let hh: Vec<Complex64> = (0..2).map(|r| h(basis.omega[r], xi[r], wj)).collect();
    let mut lit = 0.0;
    let mut ours = 0.0;
    for r in 0..2 {
        for q in 0..2 {
            for a in 0..2 {
                for b in 0..2 {
                    let sab = deck.s[0][a][b];
                    lit += o.modal[r] * o.modal[q] * (hh[r].conj() * hh[q] * g(r, a) * g(q, b) * sab).re;
                    ours += o.modal[r] * o.modal[q] * (hh[r] * hh[q].conj() * g(r, a) * g(q, b) * sab).re;
                }
            }
        }
    }
    let t = output_transfer(&basis, o, &xi, wj);
    let exact = output_psd_from_transfer(&t, &deck.s[0]);
    assert!((ours - exact).abs() < 1e-12 * exact);
    assert!((lit - exact).abs() > 1e-3 * exact, "literal METHOD form should differ: {lit} vs {exact}");
}

// ---------- overlap ----------

#[test]
fn overlap_coefficient_of_two_gaussians() {
    // OVL of N(μ₁, s²), N(μ₂, s²) = 2Φ(−|μ₁ − μ₂|/2s); for Δ = 2s: 2Φ(−1) = 0.317310508.
    let nodes: Vec<f64> = (0..=20000).map(|i| i as f64 * 1e-3).collect();
    let g = FrequencyGrid::from_nodes(nodes);
    let gauss = |mu: f64| -> Vec<f64> {
        g.omega.iter().map(|&x| (-(x - mu).powi(2) / 2.0).exp() / (2.0 * PI).sqrt()).collect()
    };
    let o = overlap_coefficient(&g, &gauss(9.0), &gauss(11.0));
    // Trapezoid with h = 1e-3 on the kinked min: error O(h²) ≈ 1e-6.
    assert!((o - 0.317_310_508).abs() < 1e-5, "{o}");
}

#[test]
fn overlap_is_100_percent_for_identical_and_tiny_for_disjoint_densities() {
    let w0 = 10.0;
    let xi = 0.05;
    let basis = sdof(w0);
    // Excitation shaped exactly like |H|² on a dense table 0.01ω₀ … 100ω₀ (missing tails ≈ 3e-7).
    let w: Vec<f64> = (0..=4000).map(|i| 0.1 * (1e4_f64).powf(i as f64 / 4000.0)).collect();
    let auto: Vec<[f64; 6]> =
        w.iter().map(|&x| [0.0, 0.0, deckspec::response::frf::h_abs2(w0, xi, x), 0.0, 0.0, 0.0]).collect();
    let deck = DeckPsd::from_auto(w, &auto).unwrap();
    let r = structure_overlap(&basis, &[xi], &deck, Some(2)).unwrap();
    let o = r.total_percent.value().unwrap();
    // Log–log interpolation of the table between nodes: ≲ 0.1 % of area.
    assert!((o - 100.0).abs() < 0.1, "identical: {o} %");
    // A band far above the mode (200–400 rad/s vs ω₀ = 10): there p_s ≈ 4ξω₀³/(πω⁴), whose
    // area over the band is ≈ 2e-6 (2e-4 %). (Below resonance p_s is flat, 4ξ/(πω₀) per rad/s,
    // so a band must be narrow there to be "disjoint".)
    let wb = vec![200.0, 300.0, 400.0];
    let deck2 = DeckPsd::from_auto(wb, &[[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]; 3]).unwrap();
    let r2 = structure_overlap(&basis, &[xi], &deck2, Some(2)).unwrap();
    let o2 = r2.total_percent.value().unwrap();
    assert!(o2 < 0.1, "disjoint: {o2} %");
    assert_eq!(r2.per_mode_percent.len(), 1);
}

#[test]
fn dynamic_amplification_tends_to_one_below_resonance() {
    let basis = sdof(50.0);
    let w = vec![0.5, 1.0, 1.5];
    let deck = DeckPsd::from_auto(w, &[[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]; 3]).unwrap();
    let opts = PsdOptions {
        grid: GridOptions { coverage: CoveragePolicy::Zero, ..Default::default() },
        ..Default::default()
    };
    let e = PsdEngine::new(&basis, &deck, &[0.02], &opts).unwrap();
    let da =
        deckspec::response::overlap::dynamic_amplification(&e, &basis.outputs[0]).unwrap().value().unwrap();
    // |H(ω)|ω₀² = 1/(1 − (ω/ω₀)²) ≈ 1 + (1.5/50)² at most: within 1e-3 of 1.
    assert!((da - 1.0).abs() < 1e-3 && da > 1.0, "{da}");
}

// ---------- damping ----------

#[test]
fn rayleigh_fit_with_unequal_ratios_reproduces_both_points() {
    let (a, b) = rayleigh_fit(1.0, 0.02, 10.0, 0.05).unwrap();
    let w = [2.0 * PI, 20.0 * PI];
    let xi = Damping::Rayleigh { a, b }.ratios(&w).unwrap();
    assert!((xi[0] - 0.02).abs() < 1e-14 && (xi[1] - 0.05).abs() < 1e-14);
    // Equal ξ: METHOD's closed form.
    let (a2, b2) = rayleigh_fit(1.0, 0.05, 10.0, 0.05).unwrap();
    assert!((a2 - 2.0 * 0.05 * w[0] * w[1] / (w[0] + w[1])).abs() < 1e-12);
    assert!((b2 - 2.0 * 0.05 / (w[0] + w[1])).abs() < 1e-15);
}

#[test]
fn damping_errors_name_the_mode() {
    let w = [2.0 * PI, 4.0 * PI];
    assert_eq!(
        Damping::PerMode(vec![0.02, 0.0]).ratios(&w).unwrap_err().to_string(),
        "damping: mode 2 (2.0000 Hz): damping ratio 0 is not in (0, 1)"
    );
    assert_eq!(
        Damping::Constant(f64::NAN).ratios(&w).unwrap_err().to_string(),
        "damping: mode 1 (1.0000 Hz): damping ratio NaN is not in (0, 1)"
    );
    // Rayleigh with a negative a can give ξ ≤ 0 at low frequency.
    assert_eq!(
        Damping::Rayleigh { a: -1.0, b: 0.0 }.ratios(&w).unwrap_err().to_string(),
        "damping: mode 1 (1.0000 Hz): damping ratio -0.07957747154594767 is not in (0, 1)"
    );
    assert_eq!(
        rayleigh_fit(2.0, 0.05, 2.0, 0.03).unwrap_err().to_string(),
        "damping: Rayleigh fit: the two frequencies must differ (both 2 Hz)"
    );
    assert_eq!(
        Damping::PerMode(vec![0.02]).ratios(&w).unwrap_err().to_string(),
        "damping: 1 per-mode ratios for 2 modes"
    );
}

// ---------- bad inputs ----------

#[test]
fn excitation_not_covering_a_mode_is_an_error_unless_clamped_or_zeroed() {
    let basis = sdof(100.0);
    let deck = white_z(&[1.0, 10.0, 50.0], 1.0);
    let err = PsdEngine::new(&basis, &deck, &[0.05], &PsdOptions::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "excitation does not cover mode(s) 1 (15.9155 Hz): the excitation table spans 1.0000–50.0000 rad/s \
         (0.1592–7.9577 Hz); extend it, or choose coverage = clamp or zero"
    );
    let clamp = PsdOptions {
        grid: GridOptions { coverage: CoveragePolicy::Clamp, ..Default::default() },
        ..Default::default()
    };
    let e = PsdEngine::new(&basis, &deck, &[0.05], &clamp).unwrap();
    assert!(!e.coverage[0].covered && e.coverage[0].excited);
    // Clamped white noise over [1, 200] rad/s ≈ the infinite-band SDOF value: the missing
    // tails are ≈ (4ξ/3π)(1/2)³·… ≈ 0.3 % of σ².
    let s = e.moments(&basis.outputs[0]).unwrap().m0.sqrt();
    let exact = (PI * 1.0 / (4.0 * 0.05 * 100f64.powi(3))).sqrt();
    assert!((s / exact - 1.0).abs() < 5e-3, "{}", s / exact);
}

#[test]
fn excited_rigid_body_mode_is_refused() {
    let mut basis = sdof(10.0);
    basis.omega = vec![0.0, 10.0];
    basis.participation = vec![[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]];
    for o in &mut basis.outputs {
        o.modal = vec![1.0, 1.0];
    }
    let deck = white_z(&[1.0, 100.0], 1.0);
    let err = PsdEngine::new(&basis, &deck, &[0.05, 0.05], &PsdOptions::default()).unwrap_err();
    assert_eq!(
        err,
        ResponseError::Basis(
            "mode 1: rigid-body mode (ω = 0.000e0 rad/s) participates in excited direction z; base excitation \
             of a free structure is refused"
                .into()
        )
    );
}

#[test]
fn negative_psd_and_bad_outputs_are_errors() {
    let basis = sdof(10.0);
    let mut deck = white_z(&[1.0, 100.0], 1.0);
    deck.s[1][2][2] = Complex64::new(-1.0, 0.0);
    assert_eq!(
        PsdEngine::new(&basis, &deck, &[0.05], &PsdOptions::default()).unwrap_err().to_string(),
        "excitation: deck PSD row 2 (ω = 100 rad/s): negative auto-spectrum -1 in direction z"
    );
    let mut b2 = sdof(10.0);
    b2.outputs[0].modal = vec![1.0, 2.0];
    assert_eq!(
        PsdEngine::new(&b2, &white_z(&[1.0, 100.0], 1.0), &[0.05], &PsdOptions::default())
            .unwrap_err()
            .to_string(),
        "modal basis: output 'z rel': 2 modal coefficients for 1 modes"
    );
}

#[test]
fn zero_variance_statistics_are_not_applicable() {
    let st = SpectralStats::from_moments(&deckspec::response::stats::Moments::default());
    assert!(st.rms.abs() < f64::MIN_POSITIVE);
    assert_eq!(st.nu0_hz, Stat::na("zero response variance"));
}

#[test]
fn summary_serialises_with_the_run_field_names() {
    let basis = sdof(2.0 * PI);
    let deck = white_z(&[0.1, 100.0], 0.01);
    let e = PsdEngine::new(&basis, &deck, &[0.05], &PsdOptions::default()).unwrap();
    let s = deckspec::response::summarize(
        &e,
        &basis.outputs[0],
        1000.0,
        MaxOf::Y,
        deckspec::response::RsmResult::Value(deckspec::response::RsmSummary {
            srss: 1.0,
            cqc: 1.0,
            abs: 1.0,
        }),
        Stat::Value(3.0),
    )
    .unwrap();
    let v: serde_json::Value = serde_json::to_value(&s).unwrap();
    for key in ["rms", "mean", "nu0_hz", "davenport", "rsm", "overlap_percent"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["peak_factor", "peak_factor_std", "expected_max"] {
        assert!(v["davenport"][key].is_number(), "davenport.{key}: {}", v["davenport"][key]);
    }
    for key in ["srss", "cqc", "abs"] {
        assert!(v["rsm"][key].is_number());
    }
    // The one result type carries more than the run's JSON shows: the rest is skipped, so
    // the JSON keeps its shape exactly.
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut k = v.as_object().expect("an object").keys().cloned().collect::<Vec<_>>();
        k.sort_unstable();
        k
    };
    let mut want = ["name", "unit", "rms", "mean", "nu0_hz", "davenport", "rsm", "overlap_percent"];
    want.sort_unstable();
    assert_eq!(keys(&v), want);
    let mut want = ["max_of", "peak_factor", "peak_factor_std", "expected_max"];
    want.sort_unstable();
    assert_eq!(keys(&v["davenport"]), want);
    // Vanmarcke's expected maximum from the kept figures: E[y] + σ k_V (max of y, not |y|),
    // k_V from δ and n = ν₀⁺T directly; the same arithmetic, so equal to the last bit.
    let (sigma, mean) = (s.rms.value().unwrap(), s.mean.value().unwrap());
    let n = s.nu0_hz.value().unwrap() * 1000.0;
    let (kv, _) = vanmarcke_peak_factor(n, s.vanmarcke_delta.value().unwrap()).unwrap();
    assert_eq!(s.vanmarcke_expected_max(), Stat::Value(mean + sigma * kv));
    assert_eq!(s.davenport.vanmarcke_peak_factor, Stat::Value(kv));
}

// ---------- grid ----------

#[test]
fn grid_is_graded_and_simpson_weights_are_positive_and_exact_for_quadratics() {
    let basis = sdof(2.0 * PI * 3.0);
    let deck = white_z(&[0.1, 1.0, 30.0, 2000.0], 1.0);
    let e = PsdEngine::new(&basis, &deck, &[0.01], &PsdOptions::default()).unwrap();
    let g = &e.grid;
    for w in g.omega.windows(3) {
        let r = (w[2] - w[1]) / (w[1] - w[0]);
        // Grading limit 1.5 (a halved remainder can give up to 2 at most).
        assert!((0.49..=2.01).contains(&r), "interval ratio {r}");
    }
    assert!(g.weight.iter().all(|&w| w > 0.0));
    // ∫ ω² over the range by the weights: exact for quadratics up to round-off.
    let (lo, hi) = (g.omega[0], g.omega[g.len() - 1]);
    let num: f64 = g.omega.iter().zip(&g.weight).map(|(x, w)| w * x * x).sum();
    let exact = (hi.powi(3) - lo.powi(3)) / 3.0;
    // The trailing trapezoid (odd interval count) is exact only to O(h³) there.
    assert!((num / exact - 1.0).abs() < 1e-6, "{}", num / exact);
}

// ---------- RSM from amplitude spectra ----------

#[test]
fn rsm_amplitude_spectrum_variants_and_warnings() {
    use deckspec::excitation::base::AmplitudeSpectrum;
    let w0 = 20.0;
    let xi = 0.05;
    let basis = sdof(w0);
    // Flat A = 0.5 m/s² on 1–40 rad/s.
    let spec = AmplitudeSpectrum {
        omega: vec![1.0, 10.0, 40.0],
        amplitude: vec![[0.0, 0.0, 0.5, 0.0, 0.0, 0.0]; 3],
    };
    let pk =
        modal_maxima(&basis, &[xi], RsmSpectrum::Amplitude(&spec), RsmVariant::Peak, CoveragePolicy::Error)
            .unwrap();
    // P 25: Γ A(ω₀)/(2ξω₀²).
    assert!((pk[0][2] - 0.5 / (2.0 * xi * w0 * w0)).abs() < 1e-15);
    let env = modal_maxima(
        &basis,
        &[xi],
        RsmSpectrum::Amplitude(&spec),
        RsmVariant::Envelope,
        CoveragePolicy::Error,
    )
    .unwrap();
    // max|H| = 1/(2ξ√(1−ξ²)ω₀²) at ω₀√(1−2ξ²), inside the table: envelope ≥ peak by ≤ 0.13 %.
    assert!(env[0][2] >= pk[0][2] && env[0][2] / pk[0][2] - 1.0 < 1.5e-3);
    let qs = modal_maxima(
        &basis,
        &[xi],
        RsmSpectrum::Amplitude(&spec),
        RsmVariant::QuasiStatic,
        CoveragePolicy::Error,
    )
    .unwrap();
    assert!((qs[0][2] - 0.5 / (w0 * w0)).abs() < 1e-15);
    // A mode above the band: coverage error, then the band warning.
    let high = sdof(100.0);
    assert_eq!(
        modal_maxima(&high, &[xi], RsmSpectrum::Amplitude(&spec), RsmVariant::Peak, CoveragePolicy::Error)
            .unwrap_err()
            .to_string(),
        "excitation does not cover mode(s) 1: the amplitude spectrum spans 1.0000–40.0000 rad/s; extend the \
         table, or choose coverage = clamp or zero"
    );
    let band = AmplitudeSpectrum {
        omega: vec![0.3, 1.0, 200.0],
        amplitude: vec![
            [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1e-4, 0.0, 0.0, 0.0],
        ],
    };
    let w = deckspec::response::rsm::band_warning(&high, &band).unwrap();
    assert!(w.starts_with("mode(s) 1 lie outside the excitation band"), "{w}");
}

#[test]
fn hundred_thirty_thirty_over_two_directions() {
    let mut basis = sdof(10.0);
    basis.participation = vec![[1.0, 0.5, 0.0, 0.0, 0.0, 0.0]];
    let spec = DesignSpectrum {
        period_s: vec![0.01, 10.0],
        damping: vec![0.02, 0.05],
        sa: vec![vec![3.0, 3.0], vec![2.0, 2.0]],
        direction_scale: [1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
    };
    let mx =
        modal_maxima(&basis, &[0.05], RsmSpectrum::Design(&spec), RsmVariant::Peak, CoveragePolicy::Error)
            .unwrap();
    let (rx, ry) = (2.0 / 100.0, 0.5 * 2.0 / 100.0);
    let r = combine(&basis, &[0.05], &mx, &basis.outputs[0], DirectionRule::Percent100_30_30).unwrap();
    assert!((r.combined.srss - (rx + 0.3 * ry)).abs() < 1e-15);
    let s = combine(&basis, &[0.05], &mx, &basis.outputs[0], DirectionRule::Srss).unwrap();
    assert!((s.combined.cqc - (rx * rx + ry * ry).sqrt()).abs() < 1e-15);
}

#[test]
fn output_overlap_of_a_sdof_equals_its_mode_overlap() {
    let basis = sdof(10.0);
    let w: Vec<f64> = (0..=60).map(|i| 2.0 + 0.2 * i as f64).collect();
    let auto: Vec<[f64; 6]> =
        w.iter().map(|&x| [0.0, 0.0, (-(x - 8.0).powi(2)).exp(), 0.0, 0.0, 0.0]).collect();
    let deck = DeckPsd::from_auto(w, &auto).unwrap();
    let xi = [0.05];
    let s = structure_overlap(&basis, &xi, &deck, Some(2)).unwrap();
    let g = deckspec::response::overlap::overlap_grid(&basis, &xi, &deck).unwrap();
    let o = deckspec::response::overlap::output_overlap(&basis, &xi, &basis.outputs[0], &deck, &g, Some(2))
        .unwrap();
    // Same density, same grid: equal to round-off.
    let (a, b) = (o.value().unwrap(), s.per_mode_percent[0].value().unwrap());
    assert!((a - b).abs() < 1e-9 && (a - s.total_percent.value().unwrap()).abs() < 1e-9, "{a} vs {b}");
    assert!(a > 1.0 && a < 100.0);
    let acc =
        deckspec::response::overlap::output_overlap(&basis, &xi, &basis.outputs[1], &deck, &g, None).unwrap();
    assert_eq!(acc, Stat::na("acceleration output: its white-noise response density has infinite area"));
}

#[test]
fn fast_path_moments_equal_the_general_quadratic_forms() {
    let (m, k) = tuned_pair(0.01);
    let (basis, _) = dense_basis(&m, &k, &DVector::from_element(2, 1.0));
    let deck = white_z(&[0.01, 0.5, 1.0, 5.0], 1.0);
    let mut deck = deck;
    for row in &mut deck.s {
        row[0][0] = Complex64::new(0.7, 0.0);
    }
    let e = PsdEngine::new(&basis, &deck, &[0.02, 0.03], &PsdOptions::default()).unwrap();
    let many = e.moments_many(&basis.outputs).unwrap();
    for (o, f) in basis.outputs.iter().zip(&many) {
        let g = e.moments(o).unwrap();
        for (a, b) in [(f.m0, g.m0), (f.m1, g.m1), (f.m2, g.m2), (f.m4, g.m4)] {
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
        }
    }
}

#[test]
fn coherent_cross_spectra_stay_positive_semidefinite_between_table_points() {
    use deckspec::response::grid::{deck_matrix_at, factor_psd};
    // Fully coherent x–y excitation whose level drops 1e4 between 1 and 10 rad/s.
    let mk = |v: f64| {
        let mut m = [[Complex64::new(0.0, 0.0); 6]; 6];
        for a in 0..2 {
            for b in 0..2 {
                m[a][b] = Complex64::new(v, 0.0);
            }
        }
        m
    };
    let deck = DeckPsd {
        omega: vec![1.0, 10.0],
        s: vec![mk(1.0), mk(1e-4)],
        mean: [0.0; 6],
        interpolation: Interpolation::LogLog,
    };
    // Autos log–log (≈ 1.1e-3 at 5.5 rad/s) beside a cross term interpolated linearly (≈ 0.5):
    // |S_xy|² ≫ S_xx S_yy, not a covariance. (This is the law DeckPsd::at does not use.)
    let t = (5.5 - 1.0) / 9.0;
    let auto = (5.5_f64.ln() / 10.0_f64.ln() * 1e-4_f64.ln()).exp();
    let mut raw = mk(0.0);
    raw[0][0] = Complex64::new(auto, 0.0);
    raw[1][1] = Complex64::new(auto, 0.0);
    raw[0][1] = Complex64::new(1.0 - t + 1e-4 * t, 0.0);
    raw[1][0] = raw[0][1];
    assert!(raw[0][1].norm_sqr() > 1e4 * raw[0][0].re * raw[1][1].re);
    assert_eq!(
        factor_psd(&raw, 5.5).unwrap_err().to_string(),
        format!(
            "excitation: deck PSD at ω = 5.5 rad/s is not positive semi-definite (pivot {:.3e} in direction y)",
            raw[1][1].re - raw[0][1].norm_sqr() / raw[0][0].re
        )
    );
    // DeckPsd::at (the engine's law) interpolates the coherency: the coherent pair stays
    // coherent, rank 1, with the log–log autos.
    let ours = deck_matrix_at(&deck, 5.5, CoveragePolicy::Error);
    assert_eq!(Some(ours), deck.at(5.5));
    assert!((ours[0][0].re - auto).abs() < 1e-15 && (ours[0][1].re - auto).abs() < 1e-15);
    assert_eq!(factor_psd(&ours, 5.5).unwrap().len(), 1);
}

#[test]
fn convergence_check_flags_a_coarse_grid() {
    let basis = sdof(2.0 * PI * 5.0);
    let deck = white_z(&[0.1, 1000.0], 1.0);
    let coarse = PsdOptions {
        grid: GridOptions {
            points_per_mode: 3,
            background_points: 4,
            half_width_bandwidths: 2.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let e = PsdEngine::new(&basis, &deck, &[0.005], &coarse).unwrap();
    let c = e.convergence.unwrap();
    assert!(!c.converged && c.max_rel_change > 1e-3 && c.worst_mode == 1, "{c:?}");
    let fine = PsdEngine::new(&basis, &deck, &[0.005], &PsdOptions::default()).unwrap();
    assert!(fine.convergence.unwrap().converged);
}

#[test]
fn bulk_extremes_agree_with_the_full_summary() {
    let basis = sdof(2.0 * PI);
    let deck = white_z(&[0.1, 100.0], 0.01);
    let e = PsdEngine::new(&basis, &deck, &[0.05], &PsdOptions::default()).unwrap();
    let bulk = e.extremes_many(&basis.outputs[..1], 1000.0, MaxOf::AbsY).unwrap();
    let no_rsm = deckspec::response::RsmResult::NotApplicable { not_applicable: "none".into() };
    let full =
        deckspec::response::summarize(&e, &basis.outputs[0], 1000.0, MaxOf::AbsY, no_rsm, Stat::na("none"))
            .unwrap();
    assert!((bulk[0].rms - full.rms.value().unwrap()).abs() < 1e-15);
    assert_eq!(bulk[0].nu0_hz, full.nu0_hz.value());
    assert_eq!(bulk[0].expected_max, full.davenport.expected_max.value());
    // Too short a duration: not applicable in both forms.
    let short = e.extremes_many(&basis.outputs[..1], 0.1, MaxOf::Y).unwrap();
    assert_eq!(short[0].peak_factor, None);
}
