//! Extremes of a stationary Gaussian response over a duration T (METHOD §5): Davenport's
//! distribution of the largest peak factor (P 44–47), its most probable value and fractiles,
//! and Vanmarcke's bandwidth-corrected distribution.
//!
//! r = (y − E[y])/σ. "Maximum of y" counts up-crossings of +r (ν₀⁺T); "maximum of |y|"
//! counts crossings of ±r (2ν₀⁺T). Every result says which one it is.

use super::Stat;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Euler–Mascheroni constant γ_E.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Which maximum is meant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaxOf {
    /// The largest value of y (up-crossings of a positive level).
    #[default]
    Y,
    /// The largest value of |y| (crossings of ±level: twice as many).
    AbsY,
}

impl MaxOf {
    /// Expected number of crossings of the level r = 0 in T: ν₀⁺T or 2ν₀⁺T.
    pub fn crossings(self, nu0_hz: f64, duration_s: f64) -> f64 {
        match self {
            MaxOf::Y => nu0_hz * duration_s,
            MaxOf::AbsY => 2.0 * nu0_hz * duration_s,
        }
    }
}

/// Davenport's CDF of the largest peak factor: P(r) = exp(−n e^{−r²/2}), n = ν₀⁺T (P 44–45).
pub fn davenport_cdf(r: f64, n: f64) -> f64 {
    (-n * (-0.5 * r * r).exp()).exp()
}

/// Davenport's PDF p(r) = n r e^{−r²/2} P(r) (P 46).
pub fn davenport_pdf(r: f64, n: f64) -> f64 {
    n * r * (-0.5 * r * r).exp() * davenport_cdf(r, n)
}

/// Why peak statistics are refused for fewer than one expected crossing.
fn too_few(n: f64) -> String {
    format!("fewer than one expected crossing in the duration (νT = {n:.3}): peak statistics are meaningless")
}

/// Davenport's asymptotic mean and standard deviation of the peak factor (P 47):
/// κ = 2 ln n, E = √κ + γ_E/√κ, σ = π/√(6κ). Requires n > 1.
pub fn davenport_peak_factor(n: f64) -> Result<(f64, f64), String> {
    if !(n.is_finite() && n > 1.0) {
        return Err(too_few(n));
    }
    let kappa = 2.0 * n.ln();
    Ok((kappa.sqrt() + EULER_GAMMA / kappa.sqrt(), PI / (6.0 * kappa).sqrt()))
}

/// The most probable largest peak factor (mode of the Davenport PDF): the root s = r² of
/// f(s) = ln n − s/2 − ln(1 − 1/s) = 0 on s > 1. f decreases and is convex, so Newton's
/// method started left of the root (f > 0, at s = max(2 ln n, 1 + 1e-9)) converges
/// monotonically. Requires n > 1.
pub fn davenport_most_probable(n: f64) -> Result<f64, String> {
    if !(n.is_finite() && n > 1.0) {
        return Err(too_few(n));
    }
    let ln_n = n.ln();
    let mut s = (2.0 * ln_n).max(1.0 + 1e-9);
    for _ in 0..200 {
        let f = ln_n - 0.5 * s - (1.0 - 1.0 / s).ln();
        let df = -0.5 - 1.0 / (s * (s - 1.0));
        let next = s - f / df;
        if (next - s).abs() <= 1e-15 * s {
            s = next;
            break;
        }
        s = next;
    }
    Ok(s.sqrt())
}

/// The peak factor not exceeded with probability `p` (Davenport): r = √(2 ln(n/(−ln p))).
pub fn davenport_fractile(n: f64, p: f64) -> Result<f64, String> {
    if !(p > 0.0 && p < 1.0) {
        return Err(format!("fractile probability {p} must lie in (0, 1)"));
    }
    let q = n / -p.ln();
    if !(q.is_finite() && q > 1.0) {
        return Err(format!(
            "too few crossings (νT = {n:.3}) for the {:.1} % fractile to be positive",
            100.0 * p
        ));
    }
    Ok((2.0 * q.ln()).sqrt())
}

/// Vanmarcke's (1975) CDF of the largest peak factor with bandwidth δ (stationary start,
/// A = 1): P(r) = exp{−n (1 − exp(−√(π/2) δ^1.2 r)) / (e^{r²/2} − 1)}, n crossings of r = 0
/// (δ^1.2 is his empirical equivalent bandwidth). Tends to Davenport for δ → 1 and large r.
pub fn vanmarcke_cdf(r: f64, n: f64, delta: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    let de = delta.clamp(0.0, 1.0).powf(1.2);
    let num = -(-(PI / 2.0).sqrt() * de * r).exp_m1();
    let den = (0.5 * r * r).exp_m1();
    (-n * num / den).exp()
}

/// Mean and standard deviation of a peak factor from its CDF on r ≥ 0 (Simpson on
/// E[r] = ∫(1 − P) dr, E[r²] = ∫2r(1 − P) dr; the mass below 0 is neglected, it is
/// e^{−n} at most for Davenport and 0 for Vanmarcke).
pub fn moments_from_cdf(cdf: impl Fn(f64) -> f64, n: f64) -> (f64, f64) {
    let r_hi = (2.0 * (n.max(1.0) * 1e16).ln()).sqrt() + 1.0;
    let m = 4000;
    let h = r_hi / m as f64;
    let (mut e1, mut e2) = (0.0, 0.0);
    for i in 0..=m {
        let r = i as f64 * h;
        let wgt = if i == 0 || i == m {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let s = 1.0 - cdf(r);
        e1 += wgt * s;
        e2 += wgt * 2.0 * r * s;
    }
    e1 *= h / 3.0;
    e2 *= h / 3.0;
    (e1, (e2 - e1 * e1).max(0.0).sqrt())
}

/// Vanmarcke's mean and standard deviation of the peak factor (numerically from the CDF).
pub fn vanmarcke_peak_factor(n: f64, delta: f64) -> Result<(f64, f64), String> {
    if !(n.is_finite() && n > 1.0) {
        return Err(too_few(n));
    }
    // δ^1.2 once, not at each of the 4,001 quadrature points (same values as vanmarcke_cdf)
    let c = (PI / 2.0).sqrt() * delta.clamp(0.0, 1.0).powf(1.2);
    let cdf = |r: f64| {
        if r <= 0.0 {
            return 0.0;
        }
        let num = -(-c * r).exp_m1();
        let den = (0.5 * r * r).exp_m1();
        (-n * num / den).exp()
    };
    Ok(moments_from_cdf(cdf, n))
}

/// Peak factor of Vanmarcke's distribution not exceeded with probability `p` (bisection).
pub fn vanmarcke_fractile(n: f64, delta: f64, p: f64) -> Result<f64, String> {
    if !(p > 0.0 && p < 1.0) {
        return Err(format!("fractile probability {p} must lie in (0, 1)"));
    }
    if !(n.is_finite() && n > 1.0) {
        return Err(too_few(n));
    }
    let (mut a, mut b) = (1e-9, (2.0 * (n * 1e3).ln()).sqrt() + 5.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if vanmarcke_cdf(m, n, delta) < p { a = m } else { b = m }
    }
    Ok(0.5 * (a + b))
}

/// The Davenport extremes of one output (JSON names fixed by `deckspec run`; the fields
/// skipped are not in its JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DavenportResult {
    /// Which maximum the figures are for.
    pub max_of: MaxOf,
    /// Expected number of crossings n = ν₀⁺T (or 2ν₀⁺T for |y|).
    #[serde(skip)]
    pub crossings: Stat,
    /// E[r_max] (P 47).
    pub peak_factor: Stat,
    /// σ of r_max (P 47).
    pub peak_factor_std: Stat,
    /// E[y] + σ_y E[r_max] (output units); for |y|: |E[y]| + σ_y E[r_max].
    pub expected_max: Stat,
    /// Most probable maximum (mode of the PDF), output units.
    #[serde(skip)]
    pub most_probable_max: Stat,
    /// Vanmarcke's bandwidth-corrected E[r_max].
    #[serde(skip)]
    pub vanmarcke_peak_factor: Stat,
}

impl DavenportResult {
    /// Every figure not applicable, for `reason`.
    pub fn not_applicable(max_of: MaxOf, reason: &str) -> Self {
        Self {
            max_of,
            crossings: Stat::na(reason),
            peak_factor: Stat::na(reason),
            peak_factor_std: Stat::na(reason),
            expected_max: Stat::na(reason),
            most_probable_max: Stat::na(reason),
            vanmarcke_peak_factor: Stat::na(reason),
        }
    }
}

/// Davenport extremes of a response with mean `mean`, σ `rms`, ν₀⁺ over `duration_s`, and
/// Vanmarcke's factor from δ when `delta` is given (`None`: not computed, it costs a
/// numerical integration per output).
pub fn davenport(
    mean: f64,
    rms: f64,
    nu0_hz: &Stat,
    delta: Option<&Stat>,
    duration_s: f64,
    max_of: MaxOf,
) -> DavenportResult {
    let na = |r: &str| DavenportResult::not_applicable(max_of, r);
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return na(&format!("duration {duration_s} s must be finite and > 0"));
    }
    let Some(nu0) = nu0_hz.value() else { return na("no zero up-crossing rate") };
    let n = max_of.crossings(nu0, duration_s);
    let base = match max_of {
        MaxOf::Y => mean,
        MaxOf::AbsY => mean.abs(),
    };
    let (pf, sd) = match davenport_peak_factor(n) {
        Ok(v) => v,
        Err(e) => {
            let mut r = na(&e);
            r.crossings = Stat::Value(n);
            return r;
        }
    };
    let mp = davenport_most_probable(n).map_or_else(Stat::na, |r| Stat::Value(base + rms * r));
    let vm = match delta.map(Stat::value) {
        Some(Some(d)) => vanmarcke_peak_factor(n, d).map_or_else(Stat::na, |(m, _)| Stat::Value(m)),
        Some(None) => Stat::na("no bandwidth δ"),
        None => Stat::na("not requested"),
    };
    DavenportResult {
        max_of,
        crossings: Stat::Value(n),
        peak_factor: Stat::Value(pf),
        peak_factor_std: Stat::Value(sd),
        expected_max: Stat::Value(base + rms * pf),
        most_probable_max: mp,
        vanmarcke_peak_factor: vm,
    }
}
