//! Overlap of the structure's and the excitation's spectral densities (METHOD §6): the
//! overlapping coefficient O = ∫ min(p₁, p₂) dω of two unit-area densities, in total per
//! direction, per mode and per output, and the dynamic amplification σ_y/σ_y,quasi-static.
//!
//! # All directions at once
//! Adding the six auto-spectra (the trace) adds (m/s²)² to (rad/s²)²: the answer then depends
//! on the units (a jib crane in beam seas gave 11.28 % with rotations in rad, 22.10 % in mrad).
//! What has one unit for all six directions is the forcing of a mode: the modal equation
//! ẍ_ρ + 2ξ_ρω_ρẋ_ρ + ω_ρ²x_ρ = −Σ_k Γ_ρk ü_b,k (METHOD §1) makes every term Γ_ρk ü_b,k a
//! modal acceleration, whatever the units of direction k (Γ_ρk carries the inverse of them).
//! So, over the excited directions D (S and Γ restricted to D):
//! - excitation density: the modal forcing spectra summed over the modes,
//!   p_e(ω) ∝ Σ_ρ Γ_ρᵀ Re S(ω) Γ_ρ = Σ_ab G_ab Re S_ab(ω), G = Σ_ρ Γ_ρ Γ_ρᵀ;
//! - structure density: the displacement response density without modal cross terms under a
//!   white base acceleration whose 6×6 covariance is that of the deck, Σ₀ = ∫ Re S dω:
//!   p_s(ω) ∝ Σ_ρ Q_ρ |H_ρ(ω)|², Q_ρ = Γ_ρᵀ Σ₀ Γ_ρ (mode ρ's forcing variance);
//! - per output: p_y(ω) ∝ Re Σ_ρσ c_ρ c_σ (Γ_ρᵀ Σ₀ Γ_σ) H_ρ H_σ* under the same white
//!   excitation, its area Σ_ρσ c_ρ c_σ (Γ_ρᵀ Σ₀ Γ_σ) r_ρσ √(I_ρ I_σ) exact;
//! - per mode: p_ρ = |H_ρ|²/I_ρ against the same p_e.
//!
//! A change of units multiplies every Γ_ρk ü_b,k by one factor, which the normalisation to
//! unit area removes: the overlap is dimensionless. With one excited direction k, G and Σ₀
//! are multiples of e_k e_kᵀ and the definitions are the per-direction ones (p_e = S_kk/∫S_kk,
//! Q_ρ ∝ Γ_ρk²). Cross-spectra between directions enter (they are part of the modal forcing).

use super::frf::{h, h_abs2, h_abs2_integral};
use super::grid::{CoveragePolicy, FrequencyGrid, GridOptions, build_grid, check_deck, deck_matrix_at};
use super::psd::PsdEngine;
use super::rsm::cqc_coefficient;
use super::{DIRECTIONS, ResponseError, Stat, check_basis};
use crate::excitation::base::DeckPsd;
use crate::modal::{ModalBasis, OutputCoefficients};
use num_complex::Complex64;
use serde::Serialize;

/// ∫ min(p₁, p₂) dω by the trapezoidal rule on `grid` (a fraction, 1 = identical).
pub fn overlap_coefficient(grid: &FrequencyGrid, p1: &[f64], p2: &[f64]) -> f64 {
    grid.weight.iter().zip(p1.iter().zip(p2)).map(|(w, (a, b))| w * a.min(*b)).sum()
}

/// Overlap results for one direction (or all directions).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OverlapResult {
    /// `x` … `rz`, or `all` (trace of the cross-spectral matrix).
    pub direction: String,
    /// O with the structure density p_s, in percent.
    pub total_percent: Stat,
    /// O_ρ with each mode's density p_ρ, in percent.
    pub per_mode_percent: Vec<Stat>,
}

fn directions(deck: &DeckPsd, direction: Option<usize>) -> Result<Vec<usize>, ResponseError> {
    match direction {
        Some(k) if k < 6 => Ok(vec![k]),
        Some(k) => Err(ResponseError::Invalid(format!("overlap: direction index {k} is not in 0..6"))),
        None => Ok((0..6).filter(|&k| deck.s.iter().any(|m| m[k][k].re > 0.0)).collect()),
    }
}

/// The weights of an overlap (module docs): the excitation metric G (p_e ∝ Σ G_ab Re S_ab)
/// and the covariance W of the white reference excitation (Q_ρ = Γ_ρᵀ W Γ_ρ). One direction
/// k: G = W = e_k e_kᵀ (the per-direction definitions exactly); all directions: G = Σ_ρ Γ_ρΓ_ρᵀ
/// and W = Σ₀, both restricted to the excited directions.
#[derive(Debug, Clone, PartialEq)]
pub struct OverlapWeights {
    /// Directions taken into account.
    pub directions: Vec<usize>,
    /// Excitation metric G.
    pub excitation: [[f64; 6]; 6],
    /// Covariance W of the white reference excitation.
    pub white: [[f64; 6]; 6],
}

impl OverlapWeights {
    /// The weights for `direction` (`None`: all excited directions).
    pub fn new(basis: &ModalBasis, deck: &DeckPsd, direction: Option<usize>) -> Result<Self, ResponseError> {
        let dirs = directions(deck, direction)?;
        let mut g = [[0.0; 6]; 6];
        let mut w = [[0.0; 6]; 6];
        if let Some(k) = direction {
            g[k][k] = 1.0;
            w[k][k] = 1.0;
        } else {
            let cov = deck.covariance();
            for &a in &dirs {
                for &b in &dirs {
                    g[a][b] = basis.participation.iter().map(|p| p[a] * p[b]).sum();
                    w[a][b] = cov[a][b];
                }
            }
        }
        Ok(Self { directions: dirs, excitation: g, white: w })
    }

    /// Γ_ρᵀ W Γ_σ.
    fn white_form(&self, a: &[f64; 6], b: &[f64; 6]) -> f64 {
        let mut s = 0.0;
        for &p in &self.directions {
            for &q in &self.directions {
                s += a[p] * self.white[p][q] * b[q];
            }
        }
        s
    }

    /// Σ_ab G_ab Re S_ab.
    fn excitation_form(&self, m: &[[Complex64; 6]; 6]) -> f64 {
        let mut s = 0.0;
        for &p in &self.directions {
            for &q in &self.directions {
                s += self.excitation[p][q] * m[p][q].re;
            }
        }
        s
    }

    /// True when no mode is forced (all directions) or the direction has no weight.
    fn is_zero(&self) -> bool {
        self.excitation.iter().flatten().all(|&x| x == 0.0)
    }
}

/// The grid used for overlaps: table range, every mode's peak cluster (zero outside).
pub fn overlap_grid(basis: &ModalBasis, xi: &[f64], deck: &DeckPsd) -> Result<FrequencyGrid, ResponseError> {
    let opts = GridOptions { coverage: CoveragePolicy::Zero, points_per_mode: 96, ..GridOptions::default() };
    let range = (deck.omega[0], deck.omega[deck.omega.len() - 1]);
    build_grid(&basis.omega, xi, &deck.omega, range, &opts)
}

fn no_variance(direction: Option<usize>) -> ResponseError {
    ResponseError::Excitation(format!(
        "overlap: the excitation has no variance in direction {}",
        direction.map_or("all", |k| DIRECTIONS[k])
    ))
}

const NOT_FORCED: &str = "no mode participates in the excited directions";

/// Unit-area excitation density p_e on `grid` for one direction or all (module docs), or an
/// error when the excitation has no variance there (or, for all directions, no mode is
/// forced by it).
pub fn excitation_density(
    basis: &ModalBasis,
    deck: &DeckPsd,
    grid: &FrequencyGrid,
    direction: Option<usize>,
) -> Result<Vec<f64>, ResponseError> {
    let wts = OverlapWeights::new(basis, deck, direction)?;
    if wts.directions.is_empty() {
        return Err(no_variance(direction));
    }
    if wts.is_zero() {
        return Err(ResponseError::Excitation(format!("overlap: {NOT_FORCED}")));
    }
    excitation_density_with(&wts, deck, grid).ok_or_else(|| no_variance(direction))
}

fn excitation_density_with(wts: &OverlapWeights, deck: &DeckPsd, grid: &FrequencyGrid) -> Option<Vec<f64>> {
    let raw: Vec<f64> = grid
        .omega
        .iter()
        .map(|&w| wts.excitation_form(&deck_matrix_at(deck, w, CoveragePolicy::Zero)).max(0.0))
        .collect();
    let area: f64 = raw.iter().zip(&grid.weight).map(|(a, w)| a * w).sum();
    if area.is_nan() || area <= 0.0 {
        return None;
    }
    Some(raw.into_iter().map(|a| a / area).collect())
}

/// Unit-area structure density p_s(ω) = Σ_ρ Q_ρ|H_ρ(ω)|² / Σ_ρ Q_ρ I_ρ at the nodes of `grid`
/// (METHOD §6; Q_ρ = Γ_ρk² for one direction, Γ_ρᵀΣ₀Γ_ρ for all: module docs), or `None`
/// when no mode participates.
pub fn structure_density(
    basis: &ModalBasis,
    xi: &[f64],
    deck: &DeckPsd,
    grid: &FrequencyGrid,
    direction: Option<usize>,
) -> Result<Option<Vec<f64>>, ResponseError> {
    let wts = OverlapWeights::new(basis, deck, direction)?;
    Ok(structure_density_with(&wts, basis, xi, grid))
}

fn structure_density_with(
    wts: &OverlapWeights,
    basis: &ModalBasis,
    xi: &[f64],
    grid: &FrequencyGrid,
) -> Option<Vec<f64>> {
    let v = basis.len();
    let q: Vec<f64> = basis.participation.iter().map(|g| wts.white_form(g, g).max(0.0)).collect();
    let area: f64 = (0..v).map(|r| q[r] * h_abs2_integral(basis.omega[r], xi[r])).sum();
    if area.is_nan() || area <= 0.0 {
        return None;
    }
    Some(
        grid.omega
            .iter()
            .map(|&w| (0..v).map(|r| q[r] * h_abs2(basis.omega[r], xi[r], w)).sum::<f64>() / area)
            .collect(),
    )
}

/// Total and per-mode overlap for one direction (`None`: all excited directions, trace).
pub fn structure_overlap(
    basis: &ModalBasis,
    xi: &[f64],
    deck: &DeckPsd,
    direction: Option<usize>,
) -> Result<OverlapResult, ResponseError> {
    check_basis(basis)?;
    check_deck(deck)?;
    if xi.len() != basis.len() {
        return Err(ResponseError::Damping(format!("{} damping ratios for {} modes", xi.len(), basis.len())));
    }
    let grid = overlap_grid(basis, xi, deck)?;
    let wts = OverlapWeights::new(basis, deck, direction)?;
    let name = direction.map_or_else(|| "all".to_string(), |k| DIRECTIONS[k].to_string());
    let v = basis.len();
    if wts.directions.is_empty() {
        return Err(no_variance(direction));
    }
    if wts.is_zero() {
        return Ok(OverlapResult {
            direction: name,
            total_percent: Stat::na(NOT_FORCED),
            per_mode_percent: vec![Stat::na(NOT_FORCED); v],
        });
    }
    let pe = excitation_density_with(&wts, deck, &grid).ok_or_else(|| no_variance(direction))?;
    let integ: Vec<f64> = (0..v).map(|r| h_abs2_integral(basis.omega[r], xi[r])).collect();
    let total = match structure_density_with(&wts, basis, xi, &grid) {
        Some(ps) => Stat::Value(100.0 * overlap_coefficient(&grid, &ps, &pe)),
        None => Stat::na("no mode participates in this direction"),
    };
    let per_mode = (0..v)
        .map(|r| {
            let pr: Vec<f64> =
                grid.omega.iter().map(|&w| h_abs2(basis.omega[r], xi[r], w) / integ[r]).collect();
            Stat::Value(100.0 * overlap_coefficient(&grid, &pr, &pe))
        })
        .collect();
    Ok(OverlapResult { direction: name, total_percent: total, per_mode_percent: per_mode })
}

/// Overlap of one output's white-noise response shape with the excitation density, in
/// percent: p_y ∝ Re Σ_ρσ c_ρ c_σ (Γ_ρᵀ W Γ_σ) H_ρ H_σ* (W = e_k e_kᵀ for one direction, Σ₀ for
/// all: module docs). Its area is exact: ∫Re(H_ρH_σ*)dω = r_ρσ√(I_ρI_σ) with r_ρσ the CQC
/// coefficient (Der Kiureghian's white-noise correlation). Not applicable to acceleration
/// outputs (their white-noise PSD tends to a constant: infinite area).
pub fn output_overlap(
    basis: &ModalBasis,
    xi: &[f64],
    output: &OutputCoefficients,
    deck: &DeckPsd,
    grid: &FrequencyGrid,
    direction: Option<usize>,
) -> Result<Stat, ResponseError> {
    let mut v = output_overlaps(basis, xi, std::slice::from_ref(output), deck, grid, direction)?;
    Ok(v.pop().unwrap_or_else(|| Stat::na("no output")))
}

/// [`output_overlap`] of several outputs on one grid: the excitation density and the modal
/// transfer functions H_ρ(ω_j) are sampled once for all of them (term for term the same
/// values as one call per output).
pub fn output_overlaps(
    basis: &ModalBasis,
    xi: &[f64],
    outputs: &[OutputCoefficients],
    deck: &DeckPsd,
    grid: &FrequencyGrid,
    direction: Option<usize>,
) -> Result<Vec<Stat>, ResponseError> {
    if outputs.iter().all(|o| o.derivative != 0) {
        return Ok(outputs.iter().map(|_| acceleration_na()).collect());
    }
    let wts = OverlapWeights::new(basis, deck, direction)?;
    if wts.directions.is_empty() {
        return Err(no_variance(direction));
    }
    if wts.is_zero() {
        return Ok(outputs
            .iter()
            .map(|o| if o.derivative != 0 { acceleration_na() } else { Stat::na(NOT_FORCED) })
            .collect());
    }
    let pe = excitation_density_with(&wts, deck, grid).ok_or_else(|| no_variance(direction))?;
    let v = basis.len();
    let integ: Vec<f64> = (0..v).map(|r| h_abs2_integral(basis.omega[r], xi[r])).collect();
    // H_ρ(ω_j) mode by mode, real and imaginary parts apart (structure of arrays), so that
    // the loops below run along the grid, where the compiler vectorises them. Each grid point
    // still sees the same operations in the same order as a point-by-point loop
    // (Σ_ρ in ascending ρ, then Σ_a Σ_b), so every figure is the same to the bit.
    let n = grid.len();
    let mut h_re = vec![0.0; v * n];
    let mut h_im = vec![0.0; v * n];
    for r in 0..v {
        for (j, &w) in grid.omega.iter().enumerate() {
            let z = h(basis.omega[r], xi[r], w);
            h_re[r * n + j] = z.re;
            h_im[r * n + j] = z.im;
        }
    }
    // K_ρσ = Γ_ρᵀ W Γ_σ (symmetric).
    let k: Vec<f64> = (0..v)
        .flat_map(|r| (0..v).map(move |q| (r, q)))
        .map(|(r, q)| wts.white_form(&basis.participation[r], &basis.participation[q]))
        .collect();
    let dirs = &wts.directions;
    // First the outputs that have a density (a displacement-type output that responds to the
    // excited directions), with the area of their white-noise density.
    let mut out: Vec<Stat> = Vec::with_capacity(outputs.len());
    let mut active: Vec<(usize, f64)> = Vec::new();
    for (oi, output) in outputs.iter().enumerate() {
        if output.derivative != 0 {
            out.push(acceleration_na());
            continue;
        }
        let c = &output.modal;
        let mut area = 0.0;
        for i in 0..v {
            for j in 0..v {
                let kij = c[i] * c[j] * k[i * v + j];
                if kij != 0.0 {
                    let r = basis.omega[j] / basis.omega[i];
                    area += kij * cqc_coefficient(xi[i], xi[j], r) * (integ[i] * integ[j]).sqrt();
                }
            }
        }
        if area.is_nan() || area <= 0.0 {
            out.push(Stat::na("the output does not respond to the excited directions"));
            continue;
        }
        out.push(Stat::Value(f64::NAN)); // set below from its density
        active.push((oi, area));
    }
    // Their densities, a tile of grid points at a time for all of them (the tile of H stays in
    // cache): T_a(ω_j) = Σ_ρ c_ρ Γ_ρa H_ρ(ω_j), ρ ascending; p_y ∝ Re(Tᵀ W T̄).
    const TILE: usize = 512;
    let nd = dirs.len();
    let mut pys = vec![vec![0.0; n]; active.len()];
    let (mut t_re, mut t_im) = (vec![0.0; nd * TILE], vec![0.0; nd * TILE]);
    for start in (0..n).step_by(TILE) {
        let m = TILE.min(n - start);
        for (&(oi, _), py) in active.iter().zip(&mut pys) {
            let c = &outputs[oi].modal;
            t_re.fill(0.0);
            t_im.fill(0.0);
            for r in 0..v {
                if c[r] == 0.0 {
                    continue;
                }
                let hr = &h_re[r * n + start..r * n + start + m];
                let hi = &h_im[r * n + start..r * n + start + m];
                for (ai, &a) in dirs.iter().enumerate() {
                    let g = c[r] * basis.participation[r][a];
                    let tr = &mut t_re[ai * TILE..ai * TILE + m];
                    let ti = &mut t_im[ai * TILE..ai * TILE + m];
                    for j in 0..m {
                        tr[j] += hr[j] * g;
                        ti[j] += hi[j] * g;
                    }
                }
            }
            let py = &mut py[start..start + m];
            for (ai, &a) in dirs.iter().enumerate() {
                for (bi, &b) in dirs.iter().enumerate() {
                    let wab = wts.white[a][b];
                    let (ar, aim) = (&t_re[ai * TILE..ai * TILE + m], &t_im[ai * TILE..ai * TILE + m]);
                    let (br, bim) = (&t_re[bi * TILE..bi * TILE + m], &t_im[bi * TILE..bi * TILE + m]);
                    for j in 0..m {
                        // Re(t_a · conj(t_b)), written as num_complex multiplies by the conjugate.
                        py[j] += wab * (ar[j] * br[j] - aim[j] * -bim[j]);
                    }
                }
            }
        }
    }
    for (&(oi, area), mut py) in active.iter().zip(pys) {
        for p in &mut py {
            *p = p.max(0.0) / area;
        }
        out[oi] = Stat::Value(100.0 * overlap_coefficient(grid, &py, &pe));
    }
    Ok(out)
}

fn acceleration_na() -> Stat {
    Stat::na("acceleration output: its white-noise response density has infinite area")
}

/// Dynamic amplification σ_y/σ_y,quasi-static (METHOD §6): ≈ 1 when the structure follows the
/// deck rigidly.
pub fn dynamic_amplification(engine: &PsdEngine, output: &OutputCoefficients) -> Result<Stat, ResponseError> {
    let m = engine.moments(output)?;
    let qs = engine.quasi_static_rms(output);
    if qs <= 0.0 {
        return Ok(Stat::na("zero quasi-static response"));
    }
    Ok(Stat::finite_or(m.m0.max(0.0).sqrt() / qs, "non-finite ratio"))
}
