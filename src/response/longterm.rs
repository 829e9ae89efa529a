//! Long-term extremes of a response over a scatter diagram of sea states and headings.
//!
//! # Definition
//! Cells i = (Hs, Tp, heading) with probabilities p_i (Σ p_i = 1) each give a short-term
//! peak distribution F_i ([`super::peaks`]) counted at the rate ν_i: the peak rate ν_p for
//! Rice's distribution, ν₀⁺ for Rayleigh (the two are consistent pairs; see `peaks`). The
//! long-term distribution of a peak picked at random over the life at sea is
//!
//! F_LT(x) = Σ p_i ν_i F_i(x) / Σ p_i ν_i,
//!
//! the number of peaks in T years at sea N(T) = T · 365.25 · 86,400 s · Σ p_i ν_i, and the
//! return value x_N of a return period T_R (calendar years, of which the share
//! `operational_fraction` is spent in the scatter's conditions) solves
//! 1 − F_LT(x_N) = 1/N(T_R · fraction): the level exceeded once on average in T_R.
//! It is found on ln(1 − F_LT) (smooth, ≈ −x²/2σ² far out) by Illinois' method inside a
//! bracket that always holds: below, the smallest cell mean, where every cell's
//! exceedance is ≥ ½; above, max_i(μ_i + σ_i(√(2 ln 1.5N) + 1)), where every cell's is
//! < 1/N since P_Rice(peak > η) ≤ 1.5 e^{−η²/2}.
//!
//! A cell of zero probability is not evaluated (its moments are not read); a cell whose
//! moments are all zero (no response: e.g. Hs = 0) has no peaks and drops out of the sums.

mod distribution;
pub mod report;

pub use distribution::LongTermDistribution;

use super::extremes::MaxOf;
use super::peaks::PeakModel;
use crate::excitation::sea_state::ScatterDiagram;
use serde::{Deserialize, Serialize};

/// Seconds in a (Julian) year of 365.25 days.
pub const SECONDS_PER_YEAR: f64 = 365.25 * 86_400.0;

/// The return periods reported when none are given (years).
pub const DEFAULT_RETURN_PERIODS_YEARS: [f64; 2] = [20.0, 100.0];

/// Errors of the long-term and fatigue computations; each names the cell, the output or
/// the quantity at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LongTermError {
    /// A cell's data are unusable (1-based index in the cell set's order).
    #[error("cell {index} (Hs {hs_m} m, Tp {tp_s} s, heading {heading_deg}°): {detail}")]
    Cell {
        /// 1-based cell number.
        index: usize,
        hs_m: f64,
        tp_s: f64,
        heading_deg: f64,
        detail: String,
    },
    /// Probabilities of cells or headings.
    #[error("probabilities: {0}")]
    Probability(String),
    /// Design life, operational fraction or return periods.
    #[error("exposure: {0}")]
    Exposure(String),
    /// An S-N curve.
    #[error("S-N curve: {0}")]
    SnCurve(String),
    /// A fatigue request (SCF, thickness, method).
    #[error("fatigue: {0}")]
    Fatigue(String),
    /// An error in the computation of one output.
    #[error("output '{output}': {source}")]
    Output {
        output: String,
        #[source]
        source: Box<LongTermError>,
    },
    /// Other invalid arguments.
    #[error("{0}")]
    Invalid(String),
}

impl LongTermError {
    /// This error, for output `name`.
    #[must_use]
    pub fn for_output(self, name: &str) -> Self {
        Self::Output { output: name.to_string(), source: Box::new(self) }
    }
}

/// One cell of the long-term set: a sea state at a heading, with its probability.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Significant wave height (m).
    pub hs_m: f64,
    /// Peak period (s).
    pub tp_s: f64,
    /// Wave heading (degrees).
    pub heading_deg: f64,
    /// Probability of the cell (normalised over the set).
    pub probability: f64,
}

/// Headings and their probabilities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeadingDistribution {
    /// Headings (degrees).
    pub headings_deg: Vec<f64>,
    /// Probability of each heading.
    pub probability: Vec<f64>,
}

impl HeadingDistribution {
    /// Equal probabilities for `headings_deg`.
    pub fn uniform(headings_deg: Vec<f64>) -> Self {
        let n = headings_deg.len().max(1) as f64;
        let probability = vec![1.0 / n; headings_deg.len()];
        Self { headings_deg, probability }
    }
}

/// The shape of a set built from a scatter diagram: cells are heading-major, then Hs rows,
/// then Tp columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CellLayout {
    pub headings: usize,
    pub hs: usize,
    pub tp: usize,
}

/// The cells of a long-term set, with probabilities normalised to sum 1.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSet {
    /// The cells.
    pub cells: Vec<Cell>,
    /// Present when built from a scatter diagram.
    pub layout: Option<CellLayout>,
    /// What was normalised (for the user to see).
    pub warnings: Vec<String>,
}

/// |Σp − 1| above this is reported and normalised.
const SUM_TOLERANCE: f64 = 1e-9;

fn cell_error(index: usize, c: &Cell, detail: String) -> LongTermError {
    LongTermError::Cell { index: index + 1, hs_m: c.hs_m, tp_s: c.tp_s, heading_deg: c.heading_deg, detail }
}

/// Normalises non-negative probabilities: an error when they sum to zero, a warning when
/// the sum differs from 1.
fn normalise(p: &mut [f64], what: &str, warnings: &mut Vec<String>) -> Result<(), LongTermError> {
    let sum: f64 = p.iter().sum();
    if sum <= 0.0 {
        return Err(LongTermError::Probability(format!("the {what} probabilities sum to zero")));
    }
    if (sum - 1.0).abs() > SUM_TOLERANCE {
        warnings.push(format!("the {what} probabilities sum to {sum}, not 1: normalised"));
    }
    for x in p.iter_mut() {
        *x /= sum;
    }
    Ok(())
}

impl CellSet {
    /// A set from explicit cells (probabilities checked and normalised).
    pub fn new(mut cells: Vec<Cell>) -> Result<Self, LongTermError> {
        if cells.is_empty() {
            return Err(LongTermError::Probability("the long-term set has no cells".into()));
        }
        for (i, c) in cells.iter().enumerate() {
            if !(c.hs_m.is_finite() && c.hs_m >= 0.0) {
                return Err(cell_error(i, c, format!("Hs {} m must be finite and ≥ 0", c.hs_m)));
            }
            if !(c.tp_s.is_finite() && c.tp_s > 0.0) {
                return Err(cell_error(i, c, format!("Tp {} s must be finite and > 0", c.tp_s)));
            }
            if !c.heading_deg.is_finite() {
                return Err(cell_error(i, c, "the heading is not finite".into()));
            }
            if !c.probability.is_finite() {
                return Err(cell_error(i, c, format!("probability {} is not finite", c.probability)));
            }
            if c.probability < 0.0 {
                return Err(cell_error(i, c, format!("probability {} is negative", c.probability)));
            }
        }
        let mut warnings = Vec::new();
        let mut p: Vec<f64> = cells.iter().map(|c| c.probability).collect();
        normalise(&mut p, "cell", &mut warnings)?;
        for (c, q) in cells.iter_mut().zip(p) {
            c.probability = q;
        }
        Ok(Self { cells, layout: None, warnings })
    }

    /// The cells of a scatter diagram (normalised on load) at every heading of `headings`:
    /// p = p(Hs, Tp) · p(heading), heading-major.
    pub fn from_scatter(
        scatter: &ScatterDiagram,
        headings: &HeadingDistribution,
    ) -> Result<Self, LongTermError> {
        let h = &headings.headings_deg;
        if h.is_empty() {
            return Err(LongTermError::Probability("no headings given".into()));
        }
        if headings.probability.len() != h.len() {
            return Err(LongTermError::Probability(format!(
                "{} heading probabilities for {} headings",
                headings.probability.len(),
                h.len()
            )));
        }
        for (i, (&d, &p)) in h.iter().zip(&headings.probability).enumerate() {
            if !d.is_finite() {
                return Err(LongTermError::Probability(format!("heading {} is not finite", i + 1)));
            }
            if h[..i].contains(&d) {
                return Err(LongTermError::Probability(format!("heading {d}° is listed twice")));
            }
            if !(p.is_finite() && p >= 0.0) {
                return Err(LongTermError::Probability(format!(
                    "heading {d}°: probability {p} must be finite and ≥ 0"
                )));
            }
        }
        let mut warnings = Vec::new();
        let mut ph = headings.probability.clone();
        normalise(&mut ph, "heading", &mut warnings)?;
        let mut cells = Vec::with_capacity(h.len() * scatter.hs_m.len() * scatter.tp_s.len());
        for (&heading_deg, &p_h) in h.iter().zip(&ph) {
            for (&hs_m, row) in scatter.hs_m.iter().zip(&scatter.probability) {
                for (&tp_s, &p) in scatter.tp_s.iter().zip(row) {
                    cells.push(Cell { hs_m, tp_s, heading_deg, probability: p * p_h });
                }
            }
        }
        warnings.extend(scatter.normalised.iter().cloned());
        let mut set = Self::new(cells)?;
        set.warnings.splice(0..0, warnings);
        set.layout = Some(CellLayout { headings: h.len(), hs: scatter.hs_m.len(), tp: scatter.tp_s.len() });
        Ok(set)
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether the set is empty (never, once built).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Per-cell values as rows per heading (the scatter layout), or one row.
    pub fn by_heading(&self, per_cell: &[f64]) -> Vec<Vec<f64>> {
        match self.layout {
            Some(l) if l.headings > 0 && per_cell.len() == l.headings * l.hs * l.tp => {
                per_cell.chunks(l.hs * l.tp).map(<[f64]>::to_vec).collect()
            }
            _ => vec![per_cell.to_vec()],
        }
    }
}

/// The exposure: design life and the share of it spent in the set's conditions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Exposure {
    /// Design (calendar) life (years).
    pub design_life_years: f64,
    /// Share of calendar time in the scatter's conditions, in (0, 1].
    pub operational_fraction: f64,
}

impl Default for Exposure {
    fn default() -> Self {
        Self { design_life_years: 20.0, operational_fraction: 1.0 }
    }
}

impl Exposure {
    /// Checks the figures.
    pub fn validate(&self) -> Result<(), LongTermError> {
        let f = self.operational_fraction;
        if !(f.is_finite() && f > 0.0 && f <= 1.0) {
            return Err(LongTermError::Exposure(format!("operational fraction {f} must lie in (0, 1]")));
        }
        let l = self.design_life_years;
        if !(l.is_finite() && l > 0.0) {
            return Err(LongTermError::Exposure(format!("design life {l} years must be finite and > 0")));
        }
        Ok(())
    }

    /// Years at sea over the design life (design life × operational fraction).
    pub fn years_at_sea(&self) -> f64 {
        self.design_life_years * self.operational_fraction
    }
}

/// Options of a long-term evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LongTermOptions {
    /// Short-term peak distribution.
    pub peak_model: PeakModel,
    /// Peaks of y or of |y|.
    pub max_of: MaxOf,
    /// Design life and operational fraction.
    pub exposure: Exposure,
    /// Return periods (calendar years).
    pub return_periods_years: Vec<f64>,
    /// Points of the exceedance curve.
    pub curve_points: usize,
}

impl Default for LongTermOptions {
    fn default() -> Self {
        Self {
            peak_model: PeakModel::Rice,
            max_of: MaxOf::Y,
            exposure: Exposure::default(),
            return_periods_years: DEFAULT_RETURN_PERIODS_YEARS.to_vec(),
            curve_points: 41,
        }
    }
}

impl LongTermOptions {
    /// Checks exposure, return periods and curve size.
    pub fn validate(&self) -> Result<(), LongTermError> {
        self.exposure.validate()?;
        for &t in &self.return_periods_years {
            if !(t.is_finite() && t > 0.0) {
                return Err(LongTermError::Exposure(format!(
                    "return period {t} years must be finite and > 0"
                )));
            }
        }
        if self.curve_points < 2 {
            return Err(LongTermError::Invalid(format!(
                "the exceedance curve needs at least 2 points, got {}",
                self.curve_points
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(hs: f64, tp: f64, p: f64) -> Cell {
        Cell { hs_m: hs, tp_s: tp, heading_deg: 180.0, probability: p }
    }

    #[test]
    fn probabilities_are_checked_and_normalised() {
        let s = CellSet::new(vec![cell(1.0, 5.0, 0.3), cell(2.0, 7.0, 0.5)]).expect("valid");
        assert_eq!(s.warnings, vec!["the cell probabilities sum to 0.8, not 1: normalised".to_string()]);
        assert!((s.cells[0].probability - 0.375).abs() < 1e-15);
        assert_eq!(
            CellSet::new(vec![cell(1.0, 5.0, 0.0)]).unwrap_err().to_string(),
            "probabilities: the cell probabilities sum to zero"
        );
        assert_eq!(
            CellSet::new(vec![cell(1.0, 5.0, 0.5), cell(2.0, 7.0, -0.1)]).unwrap_err().to_string(),
            "cell 2 (Hs 2 m, Tp 7 s, heading 180°): probability -0.1 is negative"
        );
        assert_eq!(
            CellSet::new(vec![cell(1.0, 5.0, f64::NAN)]).unwrap_err().to_string(),
            "cell 1 (Hs 1 m, Tp 5 s, heading 180°): probability NaN is not finite"
        );
        assert_eq!(
            CellSet::new(vec![cell(1.0, 0.0, 1.0)]).unwrap_err().to_string(),
            "cell 1 (Hs 1 m, Tp 0 s, heading 180°): Tp 0 s must be finite and > 0"
        );
        assert_eq!(
            CellSet::new(vec![]).unwrap_err().to_string(),
            "probabilities: the long-term set has no cells"
        );
        let exact = CellSet::new(vec![cell(1.0, 5.0, 0.1); 10]).expect("valid");
        assert!(exact.warnings.is_empty(), "0.1 × 10 is 1 within round-off");
    }

    #[test]
    fn exposure_errors() {
        let e = |life: f64, f: f64| Exposure { design_life_years: life, operational_fraction: f }.validate();
        assert_eq!(
            e(-20.0, 0.5).unwrap_err().to_string(),
            "exposure: design life -20 years must be finite and > 0"
        );
        assert_eq!(
            e(f64::INFINITY, 0.5).unwrap_err().to_string(),
            "exposure: design life inf years must be finite and > 0"
        );
        assert_eq!(
            e(20.0, 0.0).unwrap_err().to_string(),
            "exposure: operational fraction 0 must lie in (0, 1]"
        );
        assert_eq!(
            e(20.0, 1.5).unwrap_err().to_string(),
            "exposure: operational fraction 1.5 must lie in (0, 1]"
        );
        let o = LongTermOptions { return_periods_years: vec![20.0, -1.0], ..LongTermOptions::default() };
        assert_eq!(
            o.validate().unwrap_err().to_string(),
            "exposure: return period -1 years must be finite and > 0"
        );
        let o = LongTermOptions { curve_points: 1, ..LongTermOptions::default() };
        assert_eq!(
            o.validate().unwrap_err().to_string(),
            "the exceedance curve needs at least 2 points, got 1"
        );
    }
}
