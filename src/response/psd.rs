//! The power-spectral (random vibration) method (METHOD §4, P 27–39): modal cross-spectra,
//! the modal moment matrices Λₙ, output moments as quadratic forms, response PSD curves and
//! the mean response.
//!
//! # Transfer and moments
//! An output y = Σ_ρ c_ρ x_ρ⁽ⁿ⁾ + Σ_k d_k ü_b,k has the transfer (see [`super::frf`])
//! T_yk(ω) = Σ_ρ c_ρ (iω)ⁿ (−Γ_ρk) H_ρ(ω) + d_k and S_y = T S Tᴴ with S_ab = E[A_a A_b*].
//! Factor S(ω) = L Lᴴ (L 6×r, r ≤ 6 the rank, see [`super::grid::factor_psd`]) and let
//! B_ρk = Σ_a Γ_ρa L_ak, U_ρk = H_ρ B_ρk. The modal cross-spectrum is
//! S_xρxσ = E[X_ρ X_σ*] = Σ_k U_ρk U_σk* and, since |(iω)ⁿ|² = ω²ⁿ,
//!
//! λ_m(y) = ∫ω^m S_y dω = cᵀ Λ_{m+2n} c − 2 Σ_ρ c_ρ Re Σ_b E⁽ⁿ⁾_m[ρ,b] d_b + dᵀ Σ_m d,
//!
//! with Λ_p[ρ,σ] = Re ∫ ω^p S_xρxσ dω (p = 0, 1, 2, 4 and, for acceleration outputs,
//! 4, 5, 6, 8), E⁽ⁿ⁾_m[ρ,b] = ∫ ω^m (iω)ⁿ H_ρ (ΓS)_ρb dω and Σ_m = ∫ ω^m Re S dω. Relative
//! (n = 0, d = 0) outputs take the pure cᵀΛc path. All integrals use the weights of the grid
//! of [`super::grid`] (composite Simpson, segments ending at the excitation table's rows) on
//! the interpolant [`DeckPsd::at`]: Σ₀ = [`PsdEngine::applied_covariance`] is the excitation
//! applied, equal to the table's own integral ([`DeckPsd::covariance`]) to quadrature
//! accuracy inside the table (exactly for a linear table), larger with coverage = clamp.
//!
//! METHOD §4 writes S_xρxσ = H_ρ* H_σ ΣΣ Γ_ρa Γ_σb S_ab; with §2's S_ab = A_a A_b* S_η that
//! is the conjugate ordering (it equals E[X_ρ* X_σ]), and Re Σ c_ρ c_σ S_xρxσ then uses S_ba
//! in place of S_ab: the result differs whenever cross-spectra between directions are
//! complex. We use the ordering consistent with §2 (checked in the tests against |Σ T_a A_a|²).

mod outputs;
pub mod weights;

pub use outputs::mean_response;

use super::frf::{h, i_omega_pow};
use super::grid::{
    CoveragePolicy, FrequencyGrid, GridOptions, ModeCoverage, build_grid, check_deck, coverage_error,
    coverage_report, deck_matrix_at, factor_psd, integration_range,
};
use super::{ResponseError, check_basis, check_rigid_body};
use crate::excitation::base::DeckPsd;
use crate::modal::{ModalBasis, OutputCoefficients};
use num_complex::Complex64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Options of the PSD engine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PsdOptions {
    /// Integration grid.
    pub grid: GridOptions,
    /// Recompute on a grid with every interval halved and report the change.
    pub check_convergence: bool,
    /// Largest acceptable relative change of a modal variance Λ₀[ρ,ρ] or Λ₂[ρ,ρ] on refinement.
    pub convergence_tol: f64,
}

impl Default for PsdOptions {
    fn default() -> Self {
        Self { grid: GridOptions::default(), check_convergence: true, convergence_tol: 1e-3 }
    }
}

/// Compact per-output statistics for bulk evaluation (`None`: not applicable — zero variance,
/// or fewer than one expected crossing).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BulkExtremes {
    /// σ_y.
    pub rms: f64,
    /// E[y].
    pub mean: f64,
    /// ν₀⁺ (Hz).
    pub nu0_hz: Option<f64>,
    /// Davenport E[r_max].
    pub peak_factor: Option<f64>,
    /// Davenport σ of r_max.
    pub peak_factor_std: Option<f64>,
    /// E[y] + σ E[r_max] (|E[y]| for the maximum of |y|).
    pub expected_max: Option<f64>,
}

/// Result of refining the grid once.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvergenceReport {
    /// Largest relative change of Λ₀[ρ,ρ] or Λ₂[ρ,ρ] over the excited modes.
    pub max_rel_change: f64,
    /// The mode (1-based) where it occurs.
    pub worst_mode: usize,
    /// `max_rel_change ≤ tol`.
    pub converged: bool,
    /// The tolerance used.
    pub tol: f64,
}

const MAX_ORDER: usize = 8;
const BASE_ORDERS: [usize; 4] = [0, 1, 2, 4];

/// Everything computed on one grid.
#[derive(Debug, Clone)]
struct Integrals {
    /// Λ_p (V×V row-major), for the orders needed.
    lambda: Vec<Option<Vec<f64>>>,
    /// E⁽ⁿ⁾_m (V×6), keyed by [n][m] for n ∈ {0, 2} (index n/2) and m ∈ {0,1,2,4}.
    direct: [[Option<Vec<[Complex64; 6]>>; 5]; 2],
    /// Σ_m = ∫ω^m Re S dω for m = 0..=4.
    sigma_exc: [[[f64; 6]; 6]; 5],
}

/// The PSD engine for one (modal basis, excitation, damping).
#[derive(Debug, Clone)]
pub struct PsdEngine {
    /// Damping ratio per mode.
    pub xi: Vec<f64>,
    /// Integration grid.
    pub grid: FrequencyGrid,
    /// Per-mode coverage of the excitation table.
    pub coverage: Vec<ModeCoverage>,
    /// Grid convergence (when asked for).
    pub convergence: Option<ConvergenceReport>,
    /// The coverage policy the grid was built and the deck PSD sampled with (a time-domain
    /// check of the same response uses it too).
    pub policy: CoveragePolicy,
    omega_modes: Vec<f64>,
    participation: Vec<[f64; 6]>,
    mean_exc: [f64; 6],
    /// Rank r_j of S at each grid node.
    rank: Vec<usize>,
    /// Columns of L at each node: `l[j][k][a]` = L_ak.
    l: Vec<[[Complex64; 6]; 6]>,
    /// B_ρk at each node, flat: `b[(j*V + ρ)*6 + k]`.
    b: Vec<Complex64>,
    ints: Integrals,
    /// Λ₀, Λ₁, Λ₂, Λ₄ packed (upper triangle, off-diagonals doubled) and interleaved for the
    /// relative-output fast path.
    stacked: Vec<f64>,
}

/// The diagonals Λ₀[ρ,ρ] and Λ₂[ρ,ρ] of the modal moment matrices on `grid`, term for term
/// as [`PsdEngine`] integrates them (Λ_p[ρ,ρ] = Σ_j w_j ω_j^p |H_ρ(ω_j)|² Σ_k |B_ρk(ω_j)|²,
/// B = Lᴴ-factor columns times the participation Γ_ρ): what the grid-convergence check needs.
fn modal_variance_diagonals(
    basis: &ModalBasis,
    deck: &DeckPsd,
    xi: &[f64],
    grid: &FrequencyGrid,
    policy: CoveragePolicy,
) -> Result<[Vec<f64>; 2], ResponseError> {
    let v = basis.len();
    let threads = rayon::current_num_threads().max(1);
    let chunk = grid.len().div_ceil(threads * 4).max(16);
    let idx: Vec<usize> = (0..grid.len()).collect();
    idx.par_chunks(chunk)
        .map(|js| {
            let mut acc = [vec![0.0; v], vec![0.0; v]];
            for &j in js {
                let w = grid.omega[j];
                let cols = factor_psd(&deck_matrix_at(deck, w, policy), w)?;
                if cols.is_empty() {
                    continue;
                }
                let wj = grid.weight[j];
                let f = [wj, wj * w * w];
                for rho in 0..v {
                    let g = &basis.participation[rho];
                    let hr = h(basis.omega[rho], xi[rho], w);
                    let mut q = 0.0;
                    for c in &cols {
                        let mut b = Complex64::new(0.0, 0.0);
                        for a in 0..6 {
                            b += c[a] * g[a];
                        }
                        q += (hr * b).norm_sqr();
                    }
                    acc[0][rho] += f[0] * q;
                    acc[1][rho] += f[1] * q;
                }
            }
            Ok(acc)
        })
        .try_reduce(
            || [vec![0.0; v], vec![0.0; v]],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(&b) {
                    for (p, q) in x.iter_mut().zip(y) {
                        *p += q;
                    }
                }
                Ok(a)
            },
        )
}

/// Directions that carry excitation (a non-zero auto-spectrum anywhere, or a mean).
pub fn excited_directions(deck: &DeckPsd) -> [bool; 6] {
    let mut e = [false; 6];
    for k in 0..6 {
        e[k] = deck.mean[k] != 0.0 || deck.s.iter().any(|m| m[k][k].re > 0.0);
    }
    e
}

/// Modes that participate in an excited direction.
pub fn excited_modes(basis: &ModalBasis, dirs: &[bool; 6]) -> Vec<bool> {
    basis.participation.iter().map(|g| (0..6).any(|k| dirs[k] && g[k] != 0.0)).collect()
}

fn needed_orders(outputs: &[OutputCoefficients]) -> [bool; MAX_ORDER + 1] {
    let mut need = [false; MAX_ORDER + 1];
    for m in BASE_ORDERS {
        need[m] = true;
    }
    if outputs.iter().any(|o| o.derivative == 2) {
        for m in BASE_ORDERS {
            need[m + 4] = true;
        }
    }
    need
}

/// The largest relative change of Λ₀[ρ,ρ] and Λ₂[ρ,ρ] over the excited modes between a grid
/// (`coarse`) and its refinement (`fine`), against `tol`.
fn convergence_report(
    coarse: &[Vec<f64>; 2],
    fine: &[Vec<f64>; 2],
    exc_modes: &[bool],
    tol: f64,
) -> ConvergenceReport {
    let (mut worst, mut worst_mode) = (0.0_f64, 0);
    for (a, b) in coarse.iter().zip(fine) {
        for (r, (&x, &y)) in a.iter().zip(b).enumerate() {
            if exc_modes[r] && y > 0.0 {
                let c = ((x - y) / y).abs();
                if c > worst {
                    worst = c;
                    worst_mode = r + 1;
                }
            }
        }
    }
    ConvergenceReport { max_rel_change: worst, worst_mode, converged: worst <= tol, tol }
}

/// The checks of [`PsdEngine::new`] (basis, deck table, damping, rigid-body modes, coverage)
/// and the integration grid it builds for them, with the per-mode coverage. The grid depends
/// on the deck only through its frequencies and its excited directions: deck PSDs on the same
/// table share it ([`weights`]).
pub fn integration_grid(
    basis: &ModalBasis,
    deck: &DeckPsd,
    xi: &[f64],
    opts: &GridOptions,
) -> Result<(FrequencyGrid, Vec<ModeCoverage>), ResponseError> {
    check_basis(basis)?;
    check_deck(deck)?;
    if xi.len() != basis.len() {
        return Err(ResponseError::Damping(format!("{} damping ratios for {} modes", xi.len(), basis.len())));
    }
    if let Some((i, x)) = xi.iter().enumerate().find(|(_, x)| !(x.is_finite() && **x > 0.0 && **x < 1.0)) {
        return Err(ResponseError::Damping(format!("mode {}: damping ratio {x} is not in (0, 1)", i + 1)));
    }
    let dirs = excited_directions(deck);
    check_rigid_body(basis, &dirs)?;
    let exc_modes = excited_modes(basis, &dirs);
    let coverage = coverage_report(&basis.omega, &exc_modes, &deck.omega);
    if opts.coverage == CoveragePolicy::Error {
        coverage_error(&coverage, &deck.omega)?;
    }
    let range = integration_range(&basis.omega, &exc_modes, &deck.omega, opts.coverage);
    let grid = build_grid(&basis.omega, xi, &deck.omega, range, opts)?;
    Ok((grid, coverage))
}

/// The grid-convergence check of [`PsdEngine::new`] for `deck` on `grid` (the grid
/// [`integration_grid`] gives for a table of the same frequencies), without the engine:
/// Λ₀[ρ,ρ] and Λ₂[ρ,ρ] on the grid and on its refinement, O(n V) each. The diagonals equal
/// the engine's to rounding (test `convergence_check_diagonals_equal_the_full_engine`), so
/// the report is the engine's.
pub fn grid_convergence(
    basis: &ModalBasis,
    deck: &DeckPsd,
    xi: &[f64],
    grid: &FrequencyGrid,
    opts: &PsdOptions,
) -> Result<ConvergenceReport, ResponseError> {
    let policy = opts.grid.coverage;
    let coarse = modal_variance_diagonals(basis, deck, xi, grid, policy)?;
    let fine = modal_variance_diagonals(basis, deck, xi, &grid.refined(), policy)?;
    let exc_modes = excited_modes(basis, &excited_directions(deck));
    Ok(convergence_report(&coarse, &fine, &exc_modes, opts.convergence_tol))
}

impl PsdEngine {
    /// Builds the grid, checks coverage and computes every moment matrix.
    pub fn new(
        basis: &ModalBasis,
        deck: &DeckPsd,
        xi: &[f64],
        opts: &PsdOptions,
    ) -> Result<Self, ResponseError> {
        let (grid, coverage) = integration_grid(basis, deck, xi, &opts.grid)?;
        let mut engine = Self::on_grid(basis, deck, xi, grid, opts.grid.coverage, coverage)?;
        if opts.check_convergence {
            // The check compares only the diagonals Λ₀[ρ,ρ] and Λ₂[ρ,ρ]: compute just those
            // on the refined grid (O(n V) instead of the full engine's O(n V²) per order).
            let fine = modal_variance_diagonals(basis, deck, xi, &engine.grid.refined(), opts.grid.coverage)?;
            let v = basis.len();
            let diag = |p: usize| -> Vec<f64> {
                engine.ints.lambda[p]
                    .as_ref()
                    .map_or_else(Vec::new, |a| (0..v).map(|r| a[r * v + r]).collect())
            };
            let coarse = [diag(0), diag(2)];
            let exc_modes = excited_modes(basis, &excited_directions(deck));
            engine.convergence = Some(convergence_report(&coarse, &fine, &exc_modes, opts.convergence_tol));
        }
        Ok(engine)
    }

    fn on_grid(
        basis: &ModalBasis,
        deck: &DeckPsd,
        xi: &[f64],
        grid: FrequencyGrid,
        policy: CoveragePolicy,
        coverage: Vec<ModeCoverage>,
    ) -> Result<Self, ResponseError> {
        let v = basis.len();
        let n = grid.len();
        let mut rank = Vec::with_capacity(n);
        let mut l = Vec::with_capacity(n);
        let mut b = vec![Complex64::new(0.0, 0.0); n * v * 6];
        for (j, &w) in grid.omega.iter().enumerate() {
            let s = deck_matrix_at(deck, w, policy);
            let cols = factor_psd(&s, w)?;
            let mut lj = [[Complex64::new(0.0, 0.0); 6]; 6];
            for (k, c) in cols.iter().enumerate() {
                lj[k] = *c;
            }
            for rho in 0..v {
                let g = &basis.participation[rho];
                for k in 0..cols.len() {
                    let mut acc = Complex64::new(0.0, 0.0);
                    for a in 0..6 {
                        acc += lj[k][a] * g[a];
                    }
                    b[(j * v + rho) * 6 + k] = acc;
                }
            }
            rank.push(cols.len());
            l.push(lj);
        }
        let mut engine = Self {
            xi: xi.to_vec(),
            grid,
            coverage,
            convergence: None,
            policy,
            omega_modes: basis.omega.clone(),
            participation: basis.participation.clone(),
            mean_exc: deck.mean,
            rank,
            l,
            b,
            ints: Integrals {
                lambda: vec![None; MAX_ORDER + 1],
                direct: Default::default(),
                sigma_exc: [[[0.0; 6]; 6]; 5],
            },
            stacked: Vec::new(),
        };
        engine.ints = engine.integrate(&basis.outputs);
        // Packed upper triangle, column by column (r ≤ q), off-diagonals doubled, the four
        // orders interleaved: cᵀΛc = Σ_q c_q Σ_{r≤q} K[q,r] c_r.
        let v = engine.modes();
        let mut stacked = Vec::with_capacity(v * (v + 1) / 2 * 4);
        for q in 0..v {
            for r in 0..=q {
                for p in BASE_ORDERS {
                    let lam = engine.ints.lambda[p].as_ref().map_or(0.0, |l| l[r * v + q]);
                    stacked.push(if r == q { lam } else { 2.0 * lam });
                }
            }
        }
        engine.stacked = stacked;
        Ok(engine)
    }

    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.omega_modes.len()
    }

    fn integrate(&self, outputs: &[OutputCoefficients]) -> Integrals {
        let v = self.modes();
        let need = needed_orders(outputs);
        let orders: Vec<usize> = (0..=MAX_ORDER).filter(|&m| need[m]).collect();
        let n = self.grid.len();
        let threads = rayon::current_num_threads().max(1);
        let chunk = n.div_ceil(threads * 4).max(16);
        let idx: Vec<usize> = (0..n).collect();
        let partial = idx
            .par_chunks(chunk)
            .map(|js| {
                let mut acc = vec![vec![0.0; v * v]; orders.len()];
                let mut ur = vec![0.0; 6 * v];
                let mut ui = vec![0.0; 6 * v];
                let mut q = vec![0.0; v];
                for &j in js {
                    let w = self.grid.omega[j];
                    let r = self.rank[j];
                    if r == 0 {
                        continue;
                    }
                    for rho in 0..v {
                        let hr = h(self.omega_modes[rho], self.xi[rho], w);
                        for k in 0..r {
                            let u = hr * self.b[(j * v + rho) * 6 + k];
                            ur[k * v + rho] = u.re;
                            ui[k * v + rho] = u.im;
                        }
                    }
                    let wj = self.grid.weight[j];
                    let f: Vec<f64> = orders.iter().map(|&m| wj * w.powi(m as i32)).collect();
                    for rho in 0..v {
                        q.fill(0.0);
                        for k in 0..r {
                            let (a, bb) = (ur[k * v + rho], ui[k * v + rho]);
                            let (rr, ii) = (&ur[k * v..k * v + v], &ui[k * v..k * v + v]);
                            for s in 0..v {
                                q[s] += a * rr[s] + bb * ii[s];
                            }
                        }
                        for (o, fm) in f.iter().enumerate() {
                            let row = &mut acc[o][rho * v..rho * v + v];
                            for s in 0..v {
                                row[s] += fm * q[s];
                            }
                        }
                    }
                }
                acc
            })
            .reduce(
                || vec![vec![0.0; v * v]; orders.len()],
                |mut a, b| {
                    for (x, y) in a.iter_mut().zip(&b) {
                        for (p, q) in x.iter_mut().zip(y) {
                            *p += q;
                        }
                    }
                    a
                },
            );
        let mut lambda = vec![None; MAX_ORDER + 1];
        for (o, m) in orders.iter().enumerate() {
            lambda[*m] = Some(partial[o].clone());
        }
        // Excitation moments and direct-term vectors (cheap: serial).
        let mut sigma_exc = [[[0.0; 6]; 6]; 5];
        let mut direct: [[Option<Vec<[Complex64; 6]>>; 5]; 2] = Default::default();
        let mut want_direct = [false; 2];
        for o in outputs {
            if o.direct.iter().any(|&d| d != 0.0) {
                want_direct[(o.derivative / 2) as usize] = true;
            }
        }
        for (ni, &wanted) in want_direct.iter().enumerate() {
            if wanted {
                for m in BASE_ORDERS {
                    direct[ni][m] = Some(vec![[Complex64::new(0.0, 0.0); 6]; v]);
                }
            }
        }
        for j in 0..n {
            let w = self.grid.omega[j];
            let wj = self.grid.weight[j];
            let r = self.rank[j];
            let lj = &self.l[j];
            let mut re_s = [[0.0; 6]; 6];
            for a in 0..6 {
                for bb in 0..6 {
                    re_s[a][bb] = (0..r).map(|k| (lj[k][a] * lj[k][bb].conj()).re).sum();
                }
            }
            for m in 0..5 {
                let f = wj * w.powi(m as i32);
                for a in 0..6 {
                    for bb in 0..6 {
                        sigma_exc[m][a][bb] += f * re_s[a][bb];
                    }
                }
            }
            for ni in 0..2 {
                if !want_direct[ni] {
                    continue;
                }
                let pw = i_omega_pow(w, (2 * ni) as u8);
                for rho in 0..v {
                    let hr = h(self.omega_modes[rho], self.xi[rho], w) * pw;
                    // (ΓS)_ρb = Σ_k B_ρk conj(L_bk)
                    let mut gs = [Complex64::new(0.0, 0.0); 6];
                    for k in 0..r {
                        let bk = self.b[(j * v + rho) * 6 + k];
                        for bb in 0..6 {
                            gs[bb] += bk * lj[k][bb].conj();
                        }
                    }
                    for m in BASE_ORDERS {
                        let f = wj * w.powi(m as i32);
                        if let Some(e) = direct[ni][m].as_mut() {
                            for bb in 0..6 {
                                e[rho][bb] += hr * gs[bb] * f;
                            }
                        }
                    }
                }
            }
        }
        Integrals { lambda, direct, sigma_exc }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::Quantity;

    /// Three modes, two correlated excited directions (rank-2 deck PSD with a complex
    /// cross-spectrum): the diagonal-only integrals of the convergence check equal the full
    /// engine's Λ₀, Λ₂ diagonals on the same refined grid to rounding (1e-12 relative: the
    /// same terms, summed in another association), so the check is exactly as strict as
    /// the full refinement it replaces.
    #[test]
    fn convergence_check_diagonals_equal_the_full_engine() {
        let basis = ModalBasis {
            omega: vec![2.0, 5.0, 11.0],
            participation: vec![
                [0.8, 0.0, 0.3, 0.0, 0.1, 0.0],
                [0.2, 0.0, -0.9, 0.0, 0.0, 0.0],
                [-0.4, 0.0, 0.5, 0.0, 0.2, 0.0],
            ],
            total_mass: [1.0; 6],
            reference_point: [0.0; 3],
            outputs: vec![OutputCoefficients {
                name: "y".into(),
                quantity: Quantity::Displacement,
                derivative: 0,
                modal: vec![1.0, -0.5, 0.25],
                direct: [0.0; 6],
            }],
        };
        let omega: Vec<f64> = (0..400).map(|i| 0.05 * f64::from(i)).collect();
        let s = omega
            .iter()
            .map(|&w| {
                let mut m = [[Complex64::new(0.0, 0.0); 6]; 6];
                let (sx, sz) = (0.3 / (1.0 + w * w), 0.2 * (-0.1 * w).exp());
                let c = Complex64::from_polar(0.6 * (sx * sz).sqrt(), 0.3 * w);
                m[0][0] = Complex64::new(sx, 0.0);
                m[2][2] = Complex64::new(sz, 0.0);
                m[0][2] = c;
                m[2][0] = c.conj();
                m
            })
            .collect();
        let deck = DeckPsd { omega, s, mean: [0.0; 6], interpolation: Default::default() };
        let xi = [0.02, 0.03, 0.05];
        let opts = PsdOptions {
            grid: GridOptions { coverage: CoveragePolicy::Zero, ..GridOptions::default() },
            ..PsdOptions::default()
        };
        let engine = PsdEngine::new(&basis, &deck, &xi, &opts).expect("engine");
        let fine_grid = engine.grid.refined();
        let full = PsdEngine::on_grid(
            &basis,
            &deck,
            &xi,
            fine_grid.clone(),
            CoveragePolicy::Zero,
            engine.coverage.clone(),
        )
        .expect("full fine engine");
        let diag = modal_variance_diagonals(&basis, &deck, &xi, &fine_grid, CoveragePolicy::Zero)
            .expect("diagonals");
        for (k, p) in [0, 2].into_iter().enumerate() {
            let lam = full.ints.lambda[p].as_ref().expect("order computed");
            for r in 0..3 {
                let (a, b) = (lam[r * 3 + r], diag[k][r]);
                assert!(a > 0.0 && ((a - b) / a).abs() < 1e-12, "Λ{p}[{r},{r}]: full {a}, diagonal {b}");
            }
        }
        let c = engine.convergence.as_ref().expect("report");
        assert!(c.max_rel_change > 0.0 && c.worst_mode >= 1);
    }
}
