//! The long-term distribution of one output's peaks over a set of sea-state cells: its
//! exceedance, density, return values and the exceedance curve (method: the parent module).

use super::{CellSet, Exposure, LongTermError, SECONDS_PER_YEAR, cell_error};
use crate::response::extremes::MaxOf;
use crate::response::peaks::{PeakDistribution, PeakModel};
use crate::response::stats::Moments;

/// The long-term distribution of the peaks of one output.
#[derive(Debug, Clone, PartialEq)]
pub struct LongTermDistribution {
    /// Short-term distribution of every evaluated cell.
    pub peaks: Vec<PeakDistribution>,
    /// Index in the cell set of each entry of `peaks`.
    pub cell_index: Vec<usize>,
    /// p_i ν_i / Σ p_j ν_j of each entry of `peaks`.
    pub weight: Vec<f64>,
    /// Σ p_i ν_i: mean rate of counted peaks at sea (Hz).
    pub peak_rate_hz: f64,
    /// Peaks of y or of |y|.
    pub max_of: MaxOf,
}

impl LongTermDistribution {
    /// The distribution over `cells` from each cell's moments (and means, default 0).
    pub fn new(
        cells: &CellSet,
        moments: &[Moments],
        means: Option<&[f64]>,
        model: PeakModel,
        max_of: MaxOf,
    ) -> Result<Self, LongTermError> {
        if moments.len() != cells.len() {
            return Err(LongTermError::Invalid(format!(
                "{} moment sets for {} cells",
                moments.len(),
                cells.len()
            )));
        }
        if let Some(mu) = means {
            if mu.len() != cells.len() {
                return Err(LongTermError::Invalid(format!("{} means for {} cells", mu.len(), cells.len())));
            }
        }
        let mut peaks = Vec::new();
        let mut cell_index = Vec::new();
        let mut weight = Vec::new();
        for (i, (c, m)) in cells.cells.iter().zip(moments).enumerate() {
            if c.probability == 0.0 {
                continue;
            }
            if m.m0 == 0.0 && m.m1 == 0.0 && m.m2 == 0.0 && m.m4 == 0.0 {
                continue;
            }
            let mean = means.map_or(0.0, |mu| mu[i]);
            let d = PeakDistribution::new(m, mean, model, max_of).map_err(|e| cell_error(i, c, e))?;
            weight.push(c.probability * d.rate_hz);
            peaks.push(d);
            cell_index.push(i);
        }
        let total: f64 = weight.iter().sum();
        if peaks.is_empty() || total.is_nan() || total <= 0.0 {
            return Err(LongTermError::Invalid(
                "no cell of non-zero probability has a response (every variance is zero)".into(),
            ));
        }
        for w in &mut weight {
            *w /= total;
        }
        Ok(Self { peaks, cell_index, weight, peak_rate_hz: total, max_of })
    }

    /// P(peak > x) = 1 − F_LT(x).
    pub fn exceedance(&self, x: f64) -> f64 {
        self.exceedance_density(x).0
    }

    /// (P(peak > x), density at x) in one pass over the cells.
    pub fn exceedance_density(&self, x: f64) -> (f64, f64) {
        let (mut q, mut f) = (0.0, 0.0);
        for (d, w) in self.peaks.iter().zip(&self.weight) {
            let (a, b) = d.exceedance_density(x);
            q += w * a;
            f += w * b;
        }
        (q, f)
    }

    /// F_LT(x).
    pub fn cdf(&self, x: f64) -> f64 {
        1.0 - self.exceedance(x)
    }

    /// Long-term peak density at x.
    pub fn density(&self, x: f64) -> f64 {
        self.exceedance_density(x).1
    }

    /// Expected number of counted peaks in `years_at_sea`.
    pub fn peaks_in_years(&self, years_at_sea: f64) -> f64 {
        self.peak_rate_hz * years_at_sea * SECONDS_PER_YEAR
    }

    /// Lower end of every bracket: the smallest cell mean (y), or 0 (|y|).
    fn lower_bound(&self) -> f64 {
        match self.max_of {
            MaxOf::Y => self.peaks.iter().map(|d| d.mean).fold(f64::INFINITY, f64::min),
            MaxOf::AbsY => 0.0,
        }
    }

    /// The level x with P(peak > x) = 1/n: exceeded once on average among n peaks.
    pub fn level_for_peaks(&self, n: f64) -> Result<f64, LongTermError> {
        if !(n.is_finite() && n > 1.0) {
            return Err(LongTermError::Exposure(format!(
                "{n:.3} peaks expected: more than one is needed for a return value"
            )));
        }
        let lo = self.lower_bound();
        let eta = (2.0 * (1.5 * n).ln()).sqrt() + 1.0;
        let hi = self
            .peaks
            .iter()
            .map(|d| {
                let base = match self.max_of {
                    MaxOf::Y => d.mean,
                    MaxOf::AbsY => d.mean.abs(),
                };
                base + d.sigma * eta
            })
            .fold(f64::NEG_INFINITY, f64::max);
        let ln_n = n.ln();
        let (q_lo, _) = self.exceedance_density(lo);
        if q_lo.ln() + ln_n <= 0.0 {
            return Err(LongTermError::Exposure(format!(
                "{n:.3} peaks expected: too few for a level above the lowest mean ({lo:e})"
            )));
        }
        // Newton on g = ln Q + ln N (g′ = −p/Q) from the upper end: g is concave wherever
        // the tail is Gaussian-like, so the iterates decrease monotonically to the root;
        // a step that leaves the bracket, or a failure to shrink it, falls back to bisection.
        let scale = hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE);
        // To a few ulps of the bracket: the exceedance curve's levels scale with this root,
        // and far out its probabilities move by x²/σ² (≈ 50 at 1e-11) times its error — a
        // tolerance of 1e-12 let the b570 curve's tail differ by 4e-11 between two runs on
        // bases equal to an ulp (tests/app/project_basis.rs). Bisection needs ≤ 50 halvings.
        let tol = 1e-15 * scale;
        let (mut a, mut b) = (lo, hi);
        let mut x = hi;
        for _ in 0..100 {
            let (q, f) = self.exceedance_density(x);
            let g = q.ln() + ln_n;
            if g > 0.0 {
                a = x;
            } else {
                b = x;
            }
            let newton = if q > 0.0 && f > 0.0 { x + g * q / f } else { f64::NAN };
            let next = if newton.is_finite() && newton > a && newton < b { newton } else { 0.5 * (a + b) };
            if (next - x).abs() <= tol || b - a <= tol {
                return Ok(next);
            }
            x = next;
        }
        Err(LongTermError::Invalid(format!("no level with exceedance 1/{n:e} in [{lo:e}, {hi:e}]")))
    }

    /// The return value of `return_period_years` (calendar years; `exposure`'s operational
    /// fraction of them at sea).
    pub fn return_value(&self, return_period_years: f64, exposure: &Exposure) -> Result<f64, LongTermError> {
        if !(return_period_years.is_finite() && return_period_years > 0.0) {
            return Err(LongTermError::Exposure(format!(
                "return period {return_period_years} years must be finite and > 0"
            )));
        }
        exposure.validate()?;
        self.level_for_peaks(self.peaks_in_years(return_period_years * exposure.operational_fraction))
    }

    /// The exceedance curve: `points` levels evenly spaced on [x_lo, x_hi] with P(peak > x).
    pub fn exceedance_curve(&self, x_lo: f64, x_hi: f64, points: usize) -> Vec<[f64; 2]> {
        let n = points.max(2);
        (0..n)
            .map(|k| {
                let x = x_lo + (x_hi - x_lo) * k as f64 / (n - 1) as f64;
                [x, self.exceedance(x)]
            })
            .collect()
    }

    /// The default range of the exceedance curve: from min(0, lowest mean) (0 for |y|) to the
    /// level exceeded once in 100 × `n_max` peaks.
    pub fn curve_range(&self, n_max: f64) -> Result<(f64, f64), LongTermError> {
        let lo = self.lower_bound().min(0.0);
        Ok((lo, self.level_for_peaks(100.0 * n_max.max(2.0))?))
    }

    /// The most probable largest peak of each cell in `duration_s` (cell-set order; `None`
    /// for cells not evaluated or with fewer than one expected peak).
    pub fn most_probable_maxima(&self, cells: usize, duration_s: f64) -> Vec<Option<f64>> {
        let mut out = vec![None; cells];
        for (d, &i) in self.peaks.iter().zip(&self.cell_index) {
            if i < cells {
                out[i] = d.most_probable_max(duration_s).ok();
            }
        }
        out
    }
}
