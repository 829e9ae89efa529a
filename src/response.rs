//! The spectral response engine: damping, response-spectrum and PSD methods, extremes,
//! overlap of structure and excitation spectra, and the time-domain check.
//!
//! Everything here works from a [`crate::modal::ModalBasis`] and never touches K or M.
//!
//! Pipeline (METHOD §1, §3–§6): [`damping::Damping`] → per-mode ξ; [`psd::PsdEngine`] builds
//! the integration grid ([`grid`]), the modal moment matrices Λₙ once per (excitation,
//! damping), then every output's moments as quadratic forms; [`stats`] and [`extremes`] turn
//! moments into σ, ν₀⁺ and peak factors; [`rsm`] is the response-spectrum method; [`overlap`]
//! the structure/excitation overlap; [`timedomain`] the seeded Monte Carlo check; [`critical`]
//! ranks the outputs of a case. Over a scatter diagram: [`peaks`] gives each sea state's
//! short-term peak distribution (Rice, Rayleigh), [`longterm`] the long-term distribution and
//! return values, [`fatigue`] the spectral fatigue damage (DNV-RP-C203 S-N curves, five
//! methods, rainflow for the time-domain check); [`special`] holds their special functions.

pub mod critical;
pub mod damping;
pub mod extremes;
pub mod fatigue;
pub mod frf;
pub mod grid;
pub mod longterm;
pub mod overlap;
pub mod peaks;
pub mod psd;
pub mod rsm;
pub mod special;
pub mod stats;
pub mod timedomain;

use serde::Serialize;

/// Errors of the response engine. Every message names the mode, output or frequency at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResponseError {
    /// A damping specification is unusable.
    #[error("damping: {0}")]
    Damping(String),
    /// The modal basis is malformed (lengths, non-finite values, rigid-body modes).
    #[error("modal basis: {0}")]
    Basis(String),
    /// The excitation does not cover the modal frequencies (see the coverage report).
    #[error("excitation does not cover mode(s) {modes}: {detail}")]
    Coverage { modes: String, detail: String },
    /// The excitation is malformed.
    #[error("excitation: {0}")]
    Excitation(String),
    /// Other invalid arguments (options, durations, indices).
    #[error("{0}")]
    Invalid(String),
}

/// A statistic that is either a finite number or explicitly not applicable, with the reason.
/// Serialises as a bare number, or as `{"not_applicable": "<reason>"}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Stat {
    /// A finite value.
    Value(f64),
    /// The statistic is meaningless here; the reason says why.
    NotApplicable {
        /// Why the statistic is not given.
        not_applicable: String,
    },
}

impl Stat {
    /// A value, or "not applicable" with `reason` when `v` is not finite.
    pub fn finite_or(v: f64, reason: &str) -> Self {
        if v.is_finite() { Stat::Value(v) } else { Stat::na(reason) }
    }

    /// Not applicable, with a reason.
    pub fn na(reason: impl Into<String>) -> Self {
        Stat::NotApplicable { not_applicable: reason.into() }
    }

    /// The value, if applicable.
    pub fn value(&self) -> Option<f64> {
        match self {
            Stat::Value(v) => Some(*v),
            Stat::NotApplicable { .. } => None,
        }
    }
}

/// Names of the six base directions, in the order of every `[_; 6]` array.
pub const DIRECTIONS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Checks a modal basis is internally consistent and finite.
pub fn check_basis(basis: &crate::modal::ModalBasis) -> Result<(), ResponseError> {
    let v = basis.len();
    if v == 0 {
        return Err(ResponseError::Basis("no modes".into()));
    }
    if basis.participation.len() != v {
        return Err(ResponseError::Basis(format!(
            "{} participation rows for {v} modes",
            basis.participation.len()
        )));
    }
    for (i, (&w, g)) in basis.omega.iter().zip(&basis.participation).enumerate() {
        if !w.is_finite() || w < 0.0 {
            return Err(ResponseError::Basis(format!(
                "mode {}: frequency {w} rad/s is not finite and ≥ 0",
                i + 1
            )));
        }
        if g.iter().any(|x| !x.is_finite()) {
            return Err(ResponseError::Basis(format!("mode {}: non-finite participation factor", i + 1)));
        }
    }
    for o in &basis.outputs {
        if o.modal.len() != v {
            return Err(ResponseError::Basis(format!(
                "output '{}': {} modal coefficients for {v} modes",
                o.name,
                o.modal.len()
            )));
        }
        if o.modal.iter().chain(&o.direct).any(|x| !x.is_finite()) {
            return Err(ResponseError::Basis(format!("output '{}': non-finite coefficient", o.name)));
        }
        if o.derivative != 0 && o.derivative != 2 {
            return Err(ResponseError::Basis(format!(
                "output '{}': derivative order {} (only 0 and 2 are supported)",
                o.name, o.derivative
            )));
        }
    }
    Ok(())
}

/// Relative threshold below which a modal frequency counts as a rigid-body mode.
pub const RIGID_BODY_RELATIVE: f64 = 1e-6;

/// Errors when a rigid-body mode (ω ≈ 0) is excited: `excited[k]` says whether direction k
/// carries any excitation.
pub fn check_rigid_body(basis: &crate::modal::ModalBasis, excited: &[bool; 6]) -> Result<(), ResponseError> {
    let wmax = basis.omega.iter().copied().fold(0.0, f64::max);
    for (i, (&w, g)) in basis.omega.iter().zip(&basis.participation).enumerate() {
        if w <= RIGID_BODY_RELATIVE * wmax || w == 0.0 {
            if let Some(k) = (0..6).find(|&k| excited[k] && g[k] != 0.0) {
                return Err(ResponseError::Basis(format!(
                    "mode {}: rigid-body mode (ω = {w:.3e} rad/s) participates in excited direction {}; \
                     base excitation of a free structure is refused",
                    i + 1,
                    DIRECTIONS[k]
                )));
            }
        }
    }
    Ok(())
}

/// Response-spectrum figures of one output, as reported per output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RsmSummary {
    pub srss: f64,
    pub cqc: f64,
    pub abs: f64,
}

/// The response-spectrum figures of one output, or why there are none (a PSD case).
/// Serialises as `{"srss", "cqc", "abs"}` or `{"not_applicable": "<reason>"}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RsmResult {
    Value(RsmSummary),
    NotApplicable { not_applicable: String },
}

/// Everything computed for one output in one case: the result, and (the fields not skipped)
/// the per-output JSON of `deckspec run`. PSD cases fill σ, ν₀⁺ and the extremes; a
/// response-spectrum case fills `rsm` and says for the others why not.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputResponse {
    /// Output name.
    pub name: String,
    /// SI unit of the output.
    pub unit: &'static str,
    /// σ_y (PSD method).
    pub rms: Stat,
    /// E[y] (static response to the mean base acceleration).
    pub mean: Stat,
    /// ν₀⁺ (Hz).
    pub nu0_hz: Stat,
    /// Rate of peaks (Hz). Not in the run's JSON.
    #[serde(skip)]
    pub peak_rate_hz: Stat,
    /// Irregularity factor. Not in the run's JSON.
    #[serde(skip)]
    pub irregularity: Stat,
    /// Vanmarcke's δ. Not in the run's JSON (the workbench shows it).
    #[serde(skip)]
    pub vanmarcke_delta: Stat,
    /// Davenport extremes over the duration.
    pub davenport: extremes::DavenportResult,
    /// Response-spectrum method, when a spectrum was given.
    pub rsm: RsmResult,
    /// Overlap of the output's white-noise response density with the excitation (%).
    pub overlap_percent: Stat,
    /// σ_y / σ_y,quasi-static. Not in the run's JSON.
    #[serde(skip)]
    pub dynamic_amplification: Stat,
}

impl OutputResponse {
    /// Vanmarcke's bandwidth-corrected expected maximum in output units: the Davenport
    /// base (E[y], or |E[y]| for |y|) + σ_y times Vanmarcke's peak factor.
    pub fn vanmarcke_expected_max(&self) -> Stat {
        let base = match (self.davenport.max_of, self.mean.value()) {
            (_, None) => return Stat::na("no mean"),
            (extremes::MaxOf::Y, Some(m)) => m,
            (extremes::MaxOf::AbsY, Some(m)) => m.abs(),
        };
        match (self.davenport.vanmarcke_peak_factor.value(), self.rms.value()) {
            (Some(pf), Some(rms)) => Stat::Value(base + rms * pf),
            (None, _) => self.davenport.vanmarcke_peak_factor.clone(),
            (Some(_), None) => self.rms.clone(),
        }
    }
}

/// Assembles the per-output report from the PSD engine (RSM and overlap supplied by the caller,
/// since they need their own inputs).
pub fn summarize(
    engine: &psd::PsdEngine,
    output: &crate::modal::OutputCoefficients,
    duration_s: f64,
    max_of: extremes::MaxOf,
    rsm: RsmResult,
    overlap_percent: Stat,
) -> Result<OutputResponse, ResponseError> {
    let m = engine.moments(output)?;
    let st = stats::SpectralStats::from_moments(&m);
    let mean = engine.mean(output);
    let dav = extremes::davenport(mean, st.rms, &st.nu0_hz, Some(&st.vanmarcke_delta), duration_s, max_of);
    let da = overlap::dynamic_amplification(engine, output)?;
    Ok(OutputResponse {
        name: output.name.clone(),
        unit: output.quantity.unit(),
        rms: Stat::finite_or(st.rms, "non-finite σ"),
        mean: Stat::finite_or(mean, "non-finite mean"),
        nu0_hz: st.nu0_hz,
        peak_rate_hz: st.peak_rate_hz,
        irregularity: st.irregularity,
        vanmarcke_delta: st.vanmarcke_delta,
        davenport: dav,
        rsm,
        overlap_percent,
        dynamic_amplification: da,
    })
}
