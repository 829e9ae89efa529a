//! Overlap of the structure's and the excitation's spectral densities (METHOD §6): the
//! overlapping coefficient O = ∫ min(p₁, p₂) dω of two unit-area densities, in total per
//! direction, per mode and per output, and the dynamic amplification σ_y/σ_y,quasi-static.

use super::frf::{h, h_abs2, h_abs2_integral};
use super::grid::{CoveragePolicy, FrequencyGrid, GridOptions, build_grid, check_deck, deck_matrix_at};
use super::psd::PsdEngine;
use super::rsm::cqc_coefficient;
use super::{DIRECTIONS, ResponseError, Stat, check_basis};
use crate::excitation::base::DeckPsd;
use crate::modal::{ModalBasis, OutputCoefficients};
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

/// The grid used for overlaps: table range, every mode's peak cluster (zero outside).
pub fn overlap_grid(basis: &ModalBasis, xi: &[f64], deck: &DeckPsd) -> Result<FrequencyGrid, ResponseError> {
    let opts = GridOptions { coverage: CoveragePolicy::Zero, points_per_mode: 96, ..GridOptions::default() };
    let range = (deck.omega[0], deck.omega[deck.omega.len() - 1]);
    build_grid(&basis.omega, xi, &deck.omega, range, &opts)
}

/// Unit-area excitation density p_e on `grid` (one direction or the trace), or an error when
/// the excitation has no variance there.
pub fn excitation_density(
    deck: &DeckPsd,
    grid: &FrequencyGrid,
    direction: Option<usize>,
) -> Result<Vec<f64>, ResponseError> {
    let dirs = directions(deck, direction)?;
    let raw: Vec<f64> = grid
        .omega
        .iter()
        .map(|&w| {
            let s = deck_matrix_at(deck, w, CoveragePolicy::Zero);
            dirs.iter().map(|&k| s[k][k].re).sum()
        })
        .collect();
    let area: f64 = raw.iter().zip(&grid.weight).map(|(a, w)| a * w).sum();
    if area <= 0.0 {
        return Err(ResponseError::Excitation(format!(
            "overlap: the excitation has no variance in direction {}",
            direction.map_or("all", |k| DIRECTIONS[k])
        )));
    }
    Ok(raw.into_iter().map(|a| a / area).collect())
}

/// Unit-area structure density p_s(ω) = Σ_ρ Γ_ρ²|H_ρ(ω)|² / Σ_ρ Γ_ρ² I_ρ at the nodes of
/// `grid` (METHOD §6; Γ² summed over the direction(s)), or `None` when no mode participates.
pub fn structure_density(
    basis: &ModalBasis,
    xi: &[f64],
    deck: &DeckPsd,
    grid: &FrequencyGrid,
    direction: Option<usize>,
) -> Result<Option<Vec<f64>>, ResponseError> {
    let dirs = directions(deck, direction)?;
    let v = basis.len();
    let gam2: Vec<f64> =
        (0..v).map(|r| dirs.iter().map(|&k| basis.participation[r][k].powi(2)).sum()).collect();
    let area: f64 = (0..v).map(|r| gam2[r] * h_abs2_integral(basis.omega[r], xi[r])).sum();
    if area <= 0.0 {
        return Ok(None);
    }
    Ok(Some(
        grid.omega
            .iter()
            .map(|&w| (0..v).map(|r| gam2[r] * h_abs2(basis.omega[r], xi[r], w)).sum::<f64>() / area)
            .collect(),
    ))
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
    let pe = excitation_density(deck, &grid, direction)?;
    let v = basis.len();
    let integ: Vec<f64> = (0..v).map(|r| h_abs2_integral(basis.omega[r], xi[r])).collect();
    let total = match structure_density(basis, xi, deck, &grid, direction)? {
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
    Ok(OverlapResult {
        direction: direction.map_or_else(|| "all".to_string(), |k| DIRECTIONS[k].to_string()),
        total_percent: total,
        per_mode_percent: per_mode,
    })
}

/// Overlap of one output's white-noise response shape p_y ∝ Σ_k |Σ_ρ c_ρ Γ_ρk H_ρ|² with the
/// excitation density, in percent. Its area is exact: ∫Re(H_ρH_σ*)dω = r_ρσ√(I_ρI_σ) with
/// r_ρσ the CQC coefficient (Der Kiureghian's white-noise correlation). Not applicable to
/// acceleration outputs (their white-noise PSD tends to a constant: infinite area).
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
    let dirs = directions(deck, direction)?;
    let pe = excitation_density(deck, grid, direction)?;
    let v = basis.len();
    let integ: Vec<f64> = (0..v).map(|r| h_abs2_integral(basis.omega[r], xi[r])).collect();
    let hs: Vec<Vec<num_complex::Complex64>> =
        grid.omega.iter().map(|&w| (0..v).map(|r| h(basis.omega[r], xi[r], w)).collect()).collect();
    let mut out = Vec::with_capacity(outputs.len());
    for output in outputs {
        if output.derivative != 0 {
            out.push(acceleration_na());
            continue;
        }
        let mut area = 0.0;
        for &k in &dirs {
            let a: Vec<f64> = (0..v).map(|r| output.modal[r] * basis.participation[r][k]).collect();
            for i in 0..v {
                for j in 0..v {
                    if a[i] != 0.0 && a[j] != 0.0 {
                        let r = basis.omega[j] / basis.omega[i];
                        area += a[i] * a[j] * cqc_coefficient(xi[i], xi[j], r) * (integ[i] * integ[j]).sqrt();
                    }
                }
            }
        }
        if area <= 0.0 {
            out.push(Stat::na("the output does not respond to the excited directions"));
            continue;
        }
        let py: Vec<f64> = hs
            .iter()
            .map(|hs| {
                dirs.iter()
                    .map(|&k| {
                        (0..v)
                            .map(|r| hs[r] * (output.modal[r] * basis.participation[r][k]))
                            .sum::<num_complex::Complex64>()
                            .norm_sqr()
                    })
                    .sum::<f64>()
                    / area
            })
            .collect();
        out.push(Stat::Value(100.0 * overlap_coefficient(grid, &py, &pe)));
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
