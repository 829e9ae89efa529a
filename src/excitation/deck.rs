//! Deck-point base excitation: the 6×6 cross-spectral matrix of the base accelerations at the
//! crane foot from a wave spectrum and the vessel's RAOs, for a heading and a ship speed,
//! long-crested or with cos-2s spreading, on an encounter-frequency grid ([`DeckPsd`]).
//!
//! Kinematics (small angles, ship axes x forward, y port, z up; r = P − reference point):
//!   u_P = u + Θ × r:  u_xP = u_x − yψ + zθ,  u_yP = u_y + xψ − zφ,  u_zP = u_z − xθ + yφ.
//! Felt (specific-force) acceleration in ship axes, f = a − g_vec with g_vec = (0, 0, −g) in
//! earth axes; the earth vertical seen from the tilted ship is e_z ≈ (−θ, φ, 1), so
//!   A_x = −ω_e² u_xP − g θ,  A_y = −ω_e² u_yP + g φ,  A_z = −ω_e² u_zP,
//! and the rotational accelerations −ω_e² (φ, θ, ψ). This confirms METHOD §2 (check: a
//! positive roll lifts the port side, the deck slopes down to starboard, gravity pulls loads to
//! −y, which the structure feels as the base accelerating by +gφ in y).
//!
//! Cross-spectra: with complex amplitudes A_a per unit wave amplitude (e^{+iω_e t}),
//! S_ab(ω_e) = A_a A_b* S_η, conjugated where ω_e < 0 (overtaking following waves), so a
//! consumer forming modal cross-spectra from x_ρ = H_ρ Σ_a Γ_ρa A_a must use
//! H_ρ H_σ* Σ Γ_ρa Γ_σb S_ab.
//!
//! Grid strategy: the variance-conserving deposit of [`super::encounter`] onto a uniform
//! |ω_e| grid from 0 to the largest |ω_e| reached (default `n_wave` points), so
//! [`DeckPsd::variance`] equals the wave-frequency integral of |A|² S_η exactly.
//!
//! The rows are control-volume averages, so the table carries
//! [`Interpolation::Linear`]: the integral of its interpolant is its trapezoid sum, the
//! variance deposited, cell by cell. In following seas the density piles up below the fold
//! ω_e* = g/(4U cos β) (an integrable 1/√ singularity averaged over the fold's cell) and drops
//! to the far branch's level (orders of magnitude lower) in the next row; a log–log
//! interpolant across that cell integrates to a small fraction of the cell's variance (2.4 %
//! of the x variance was lost at 45°, 12 kn), a linear one to all of it.

use super::base::{DeckPsd, ExcitationError, G, Interpolation};
use super::encounter::{encounter_omega, fold_points, for_each_overlap, node_weights, wave_grid};
use super::parametric_vessel::ParametricVessel;
use super::rao::RaoTable;
use super::spreading::Cos2s;
use super::wave::WaveSpectrum;
use num_complex::Complex64;

/// Source of vessel motion RAOs.
#[derive(Debug, Clone, PartialEq)]
pub enum Vessel {
    /// A tabulated RAO set.
    Table(RaoTable),
    /// Closed-form RAOs from main dimensions.
    Parametric(ParametricVessel),
}

impl Vessel {
    /// Complex motion RAOs at the reference point.
    pub fn rao(
        &self,
        heading_rad: f64,
        omega: f64,
        speed_m_s: f64,
    ) -> Result<[Complex64; 6], ExcitationError> {
        match self {
            Self::Table(t) => t.at(heading_rad, omega),
            Self::Parametric(p) => Ok(p.rao(heading_rad, omega, speed_m_s)),
        }
    }

    /// Wave-frequency range (rad/s) of the RAOs.
    pub fn omega_range(&self) -> (f64, f64) {
        match self {
            Self::Table(t) => t.omega_range(),
            Self::Parametric(p) => p.omega_range,
        }
    }

    /// Motion reference point (m); deck points are given in the same coordinates.
    pub fn reference_point(&self) -> [f64; 3] {
        match self {
            Self::Table(t) => t.reference_point,
            Self::Parametric(_) => [0.0; 3],
        }
    }
}

/// Base accelerations (x y z rx ry rz) at lever arm `r` (m) from the reference point, per unit
/// wave amplitude, for motion RAOs `m` at encounter frequency ω_e (module docs).
pub fn acceleration_transfer(m: &[Complex64; 6], r: [f64; 3], omega_e: f64) -> [Complex64; 6] {
    let [x, y, z] = r;
    let (phi, theta, psi) = (m[3], m[4], m[5]);
    let ux = m[0] - psi * y + theta * z;
    let uy = m[1] + psi * x - phi * z;
    let uz = m[2] - theta * x + phi * y;
    let w2 = omega_e * omega_e;
    [ux * -w2 - theta * G, uy * -w2 + phi * G, uz * -w2, phi * -w2, theta * -w2, psi * -w2]
}

/// What to build.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckRequest {
    /// Mean wave heading β (rad; 0 following, π head seas).
    pub heading_rad: f64,
    /// Ship speed U (m/s, ≥ 0).
    pub speed_m_s: f64,
    /// Deck point (crane foot) in the RAO reference point's coordinates (m).
    pub point_m: [f64; 3],
    /// Directional spreading about the mean heading; `None` for long-crested seas.
    pub spreading: Option<Cos2s>,
}

/// Grid and static options.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckOptions {
    /// Points of the wave-frequency integration grid.
    pub n_wave: usize,
    /// Points of the output ω_e grid (default `n_wave`).
    pub n_encounter: Option<usize>,
    /// Wave-frequency range (rad/s); default: the spectrum's support cut to the RAO range.
    pub omega_wave_range: Option<(f64, f64)>,
    /// Upper end of the ω_e grid; default the largest |ω_e| reached. Must not exceed it.
    pub omega_e_max: Option<f64>,
    /// Mean heel φ₀ (rad): static mean A_y = g φ₀.
    pub heel_rad: f64,
    /// Mean trim θ₀ (rad, bow down positive): static mean A_x = −g θ₀.
    pub trim_rad: f64,
}

impl Default for DeckOptions {
    fn default() -> Self {
        Self {
            n_wave: 2000,
            n_encounter: None,
            omega_wave_range: None,
            omega_e_max: None,
            heel_rad: 0.0,
            trim_rad: 0.0,
        }
    }
}

/// Diagnostics of a deck-excitation build.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DeckReport {
    /// Wave-frequency range integrated (rad/s).
    pub omega_wave_range: (f64, f64),
    /// Fraction of the wave spectrum's λ₀ inside that range (a table narrower than the
    /// spectrum loses the rest; shown so it is not silent).
    pub wave_variance_fraction: f64,
    /// Upper end of the ω_e grid (rad/s).
    pub omega_e_max: f64,
    /// Fold of the encounter map ω* (rad/s) and its ω_e, when inside the range.
    pub fold: Option<(f64, f64)>,
    /// RMS per direction (m/s², rad/s²).
    pub rms: [f64; 6],
    /// Number of wave directions used.
    pub n_directions: usize,
}

/// Acceleration transfer functions for one heading and speed on a wave grid.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckKernel {
    /// Wave heading (rad).
    pub heading_rad: f64,
    /// Wave grid (rad/s), fold and zero of the encounter map inserted.
    pub omega: Vec<f64>,
    /// Signed encounter frequency per node.
    pub omega_e: Vec<f64>,
    /// Base-acceleration transfer per node (per unit wave amplitude).
    pub accel: Vec<[Complex64; 6]>,
}

impl DeckKernel {
    /// Samples the vessel's RAOs on [lo, hi] (n points) and forms the deck-point transfer.
    pub fn new(
        vessel: &Vessel,
        heading_rad: f64,
        speed_m_s: f64,
        point_m: [f64; 3],
        (lo, hi): (f64, f64),
        n: usize,
    ) -> Result<Self, ExcitationError> {
        let rp = vessel.reference_point();
        let r = [point_m[0] - rp[0], point_m[1] - rp[1], point_m[2] - rp[2]];
        let omega = wave_grid(lo, hi, n, speed_m_s, heading_rad);
        let mut omega_e = Vec::with_capacity(omega.len());
        let mut accel = Vec::with_capacity(omega.len());
        for &w in &omega {
            let we = encounter_omega(w, speed_m_s, heading_rad);
            let m = vessel.rao(heading_rad, w, speed_m_s)?;
            omega_e.push(we);
            accel.push(acceleration_transfer(&m, r, we));
        }
        Ok(Self { heading_rad, omega, omega_e, accel })
    }

    /// Largest |ω_e| on the grid.
    pub fn omega_e_max(&self) -> f64 {
        self.omega_e.iter().fold(0.0_f64, |m, w| m.max(w.abs()))
    }

    /// Variances of the six base accelerations, Σ over cells of the trapezoidal integral of
    /// |A_k|² S_η: what [`DeckPsd::variance`] of the deposited matrix returns (the deposit
    /// conserves variance), without building the matrix.
    pub fn variances(&self, spectrum: &WaveSpectrum) -> [f64; 6] {
        let mut var = [0.0; 6];
        let mut prev: Option<(f64, [f64; 6])> = None;
        for (&w, a) in self.omega.iter().zip(&self.accel) {
            let s = spectrum.density(w);
            let cur: [f64; 6] = std::array::from_fn(|k| a[k].norm_sqr() * s);
            if let Some((w0, p)) = prev {
                for k in 0..6 {
                    var[k] += 0.5 * (w - w0) * (p[k] + cur[k]);
                }
            }
            prev = Some((w, cur));
        }
        var
    }

    /// Deposits `weight` × the cross-spectral contributions of `spectrum` into `acc` (upper
    /// triangles, 21 entries per node) on the uniform grid {k h, k < n}. Returns the
    /// trapezoidal integral of S_η over the kernel's wave grid (unweighted).
    pub fn deposit(&self, spectrum: &WaveSpectrum, weight: f64, h: f64, acc: &mut [[Complex64; 21]]) -> f64 {
        let n = acc.len();
        let dens: Vec<f64> = self.omega.iter().map(|&w| spectrum.density(w)).collect();
        let v: Vec<[Complex64; 6]> = dens
            .iter()
            .zip(&self.accel)
            .map(|(&d, a)| {
                let s = (d * weight).sqrt();
                std::array::from_fn(|k| a[k] * s)
            })
            .collect();
        let mut m0 = 0.0;
        for i in 0..self.omega.len() - 1 {
            let half = 0.5 * (self.omega[i + 1] - self.omega[i]);
            m0 += half * (dens[i] + dens[i + 1]);
            let (e0, e1) = (self.omega_e[i], self.omega_e[i + 1]);
            let negative = e0 + e1 < 0.0;
            let (p, q) = (&v[i], &v[i + 1]);
            let mut cell = [Complex64::new(0.0, 0.0); 21];
            let mut idx = 0;
            for a in 0..6 {
                for b in a..6 {
                    let c = (p[a] * p[b].conj() + q[a] * q[b].conj()) * half;
                    cell[idx] = if negative { c.conj() } else { c };
                    idx += 1;
                }
            }
            let (x0, x1) = (e0.abs(), e1.abs());
            for_each_overlap(x0.min(x1), x0.max(x1), h, n, |k, f| {
                for (t, c) in acc[k].iter_mut().zip(&cell) {
                    *t += c * f;
                }
            });
        }
        m0
    }
}

/// One rank-1 term of a deposit (see [`DeckKernel::deposit_terms`]): wave node `node`'s
/// spectral density S_η contributes `coef` · S_η · v vᴴ to row `row` of the deck table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepositTerm {
    /// Index of the wave node (into the kernel's `omega`, plus the caller's offset).
    pub node: usize,
    /// Row of the uniform encounter-frequency table.
    pub row: usize,
    /// Non-negative coefficient: half the wave cell × the fraction deposited in the row / the
    /// row's trapezoid weight × the direction weight.
    pub coef: f64,
    /// The node's transfer A (conjugated in a cell of negative encounter frequency).
    pub v: [Complex64; 6],
}

impl DeckKernel {
    /// The deposit as a linear map: the table that [`Self::deposit`] and [`finish`] build from
    /// a spectrum S_η is S_row = Σ over the terms of that row of coef · S_η(ω_node) · v vᴴ
    /// (each wave cell adds ½Δω (S_η,i A_i A_iᴴ + S_η,i+1 A_i+1 A_i+1ᴴ), conjugated when its
    /// encounter frequency is negative, split over the rows it overlaps; `finish` divides by
    /// the row's trapezoid weight). The same cells, fractions and conjugations as `deposit`, for
    /// a table of `n` rows spaced `h` (tested equal to it to rounding). `offset` is added to
    /// the node indices (several kernels in one vector of spectrum values).
    pub fn deposit_terms(&self, weight: f64, h: f64, n: usize, offset: usize) -> Vec<DepositTerm> {
        let wts = super::encounter::node_weights(h, n);
        let mut out = Vec::with_capacity(4 * self.omega.len());
        for i in 0..self.omega.len() - 1 {
            let half = 0.5 * (self.omega[i + 1] - self.omega[i]);
            let (e0, e1) = (self.omega_e[i], self.omega_e[i + 1]);
            let negative = e0 + e1 < 0.0;
            let vec_of = |a: &[Complex64; 6]| -> [Complex64; 6] {
                if negative { std::array::from_fn(|k| a[k].conj()) } else { *a }
            };
            let (p, q) = (vec_of(&self.accel[i]), vec_of(&self.accel[i + 1]));
            let (x0, x1) = (e0.abs(), e1.abs());
            for_each_overlap(x0.min(x1), x0.max(x1), h, n, |k, f| {
                let coef = weight * half * f / wts[k];
                out.push(DepositTerm { node: offset + i, row: k, coef, v: p });
                out.push(DepositTerm { node: offset + i + 1, row: k, coef, v: q });
            });
        }
        out
    }
}

/// The deck table of `n` rows spaced `h` that the deposit `terms` give for the spectrum values
/// `values` (indexed by the terms' nodes): S_row = Σ coef · value · v vᴴ, the linear law, mean
/// `mean`. With the values S_η(ω_node) of a kernel's nodes this is [`DeckKernel::deposit`]
/// followed by [`finish`] (the same sums, associated per term).
pub fn table_from_terms(terms: &[DepositTerm], values: &[f64], h: f64, n: usize, mean: [f64; 6]) -> DeckPsd {
    let mut s = vec![[[Complex64::new(0.0, 0.0); 6]; 6]; n];
    for t in terms {
        let x = values.get(t.node).copied().unwrap_or(0.0) * t.coef;
        if x == 0.0 || t.row >= n {
            continue;
        }
        let m = &mut s[t.row];
        for a in 0..6 {
            for b in a..6 {
                m[a][b] += t.v[a] * t.v[b].conj() * x;
            }
        }
    }
    for m in &mut s {
        for a in 0..6 {
            m[a][a].im = 0.0;
            for b in a + 1..6 {
                m[b][a] = m[a][b].conj();
            }
        }
    }
    let omega = (0..n).map(|k| k as f64 * h).collect();
    DeckPsd { omega, s, mean, interpolation: Interpolation::Linear }
}

/// The variance of `spectrum` over its whole support ([`WaveSpectrum::support`]) by the
/// 2,000-point trapezoid: the denominator of [`DeckReport::wave_variance_fraction`].
pub fn support_variance(spectrum: &WaveSpectrum) -> f64 {
    let (slo, shi) = spectrum.support();
    let n = 2000;
    let hh = (shi - slo) / n as f64;
    (0..=n)
        .map(|i| (if i == 0 || i == n { 0.5 } else { 1.0 }) * hh * spectrum.density(slo + i as f64 * hh))
        .sum::<f64>()
}

/// Assembles a [`DeckPsd`] from accumulated upper triangles on the uniform grid (control-volume
/// averages: [`Interpolation::Linear`], module docs).
pub fn finish(acc: &[[Complex64; 21]], h: f64, mean: [f64; 6]) -> DeckPsd {
    let n = acc.len();
    let wts = node_weights(h, n);
    let omega = (0..n).map(|k| k as f64 * h).collect();
    let s = acc
        .iter()
        .zip(&wts)
        .map(|(u, w)| {
            let mut m = [[Complex64::new(0.0, 0.0); 6]; 6];
            let mut idx = 0;
            for a in 0..6 {
                for b in a..6 {
                    let v = u[idx] / w;
                    m[a][b] = v;
                    m[b][a] = v.conj();
                    idx += 1;
                }
                m[a][a].im = 0.0;
            }
            m
        })
        .collect();
    DeckPsd { omega, s, mean, interpolation: Interpolation::Linear }
}

/// The wave-frequency range for `spectrum` and `vessel` under `options`.
pub fn wave_range(
    spectrum: &WaveSpectrum,
    vessel: &Vessel,
    options: &DeckOptions,
) -> Result<(f64, f64), ExcitationError> {
    let (vlo, vhi) = vessel.omega_range();
    let (lo, hi) = if let Some((lo, hi)) = options.omega_wave_range {
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
            return Err(ExcitationError::Invalid(format!("wave-frequency range [{lo}, {hi}] is not valid")));
        }
        if lo < vlo - 1e-12 || hi > vhi + 1e-12 {
            return Err(ExcitationError::Invalid(format!(
                "wave-frequency range [{lo}, {hi}] rad/s exceeds the RAO range [{vlo}, {vhi}] rad/s"
            )));
        }
        (lo, hi)
    } else {
        let (slo, shi) = spectrum.support();
        (slo.max(vlo), shi.min(vhi))
    };
    if hi <= lo {
        return Err(ExcitationError::Invalid(format!(
            "the wave spectrum's range does not overlap the RAO range [{vlo}, {vhi}] rad/s"
        )));
    }
    Ok((lo, hi))
}

/// The deck cross-spectral matrix for one sea state (module docs for the method).
pub fn deck_psd(
    spectrum: &WaveSpectrum,
    vessel: &Vessel,
    request: &DeckRequest,
    options: &DeckOptions,
) -> Result<(DeckPsd, DeckReport), ExcitationError> {
    if !(request.speed_m_s.is_finite() && request.speed_m_s >= 0.0) {
        return Err(ExcitationError::Invalid(format!(
            "ship speed must be finite and ≥ 0 (got {})",
            request.speed_m_s
        )));
    }
    if !request.heading_rad.is_finite() || request.point_m.iter().any(|p| !p.is_finite()) {
        return Err(ExcitationError::Invalid("heading and deck point must be finite".into()));
    }
    let range = wave_range(spectrum, vessel, options)?;
    let dirs = match &request.spreading {
        None => vec![(0.0, 1.0)],
        Some(s) => s.directions(),
    };
    let kernels = dirs
        .iter()
        .map(|(d, w)| {
            let k = DeckKernel::new(
                vessel,
                request.heading_rad + d,
                request.speed_m_s,
                request.point_m,
                range,
                options.n_wave,
            )?;
            Ok((k, *w))
        })
        .collect::<Result<Vec<_>, ExcitationError>>()?;
    deck_psd_from_kernels(spectrum, &kernels, range, request, options)
}

/// [`deck_psd`] from kernels already built for `request` (one per wave direction with its
/// weight, on the wave range `range` = [`wave_range`] of `spectrum`): what a sweep over sea
/// states of one heading and speed shares between its points. The same operations as
/// [`deck_psd`], so the same result to the last bit.
pub fn deck_psd_from_kernels(
    spectrum: &WaveSpectrum,
    kernels: &[(DeckKernel, f64)],
    range: (f64, f64),
    request: &DeckRequest,
    options: &DeckOptions,
) -> Result<(DeckPsd, DeckReport), ExcitationError> {
    let reach = kernels.iter().fold(0.0_f64, |m, (k, _)| m.max(k.omega_e_max()));
    let emax = match options.omega_e_max {
        None => reach,
        Some(e) if e.is_finite() && e > 0.0 && e <= reach * (1.0 + 1e-12) => e,
        Some(e) => {
            return Err(ExcitationError::Invalid(format!(
                "requested encounter frequency {e} rad/s is beyond the {reach:.6} rad/s reached at speed {} m/s, heading {:.1}° from the RAO range [{}, {}] rad/s",
                request.speed_m_s,
                request.heading_rad.to_degrees(),
                range.0,
                range.1
            )));
        }
    };
    let n_e = options.n_encounter.unwrap_or(options.n_wave).max(2);
    let h = emax / (n_e - 1) as f64;
    let mut acc = vec![[Complex64::new(0.0, 0.0); 21]; n_e];
    let mut inside = 0.0;
    for (k, w) in kernels {
        inside = k.deposit(spectrum, *w, h, &mut acc);
    }
    let mean = [-G * options.trim_rad.sin(), G * options.heel_rad.sin(), 0.0, 0.0, 0.0, 0.0];
    let psd = finish(&acc, h, mean);
    let rms = std::array::from_fn(|k| psd.variance(k).sqrt());
    // The spectrum's variance over its whole support (2,000-point trapezoid), for the covered
    // fraction; `inside` is the same integral on the kernel's grid.
    let (slo, shi) = spectrum.support();
    let total = if (slo, shi) == range { inside } else { support_variance(spectrum) };
    let fold = fold_points(request.speed_m_s, request.heading_rad)
        .filter(|(f, _)| *f > range.0 && *f < range.1)
        .map(|(f, _)| (f, encounter_omega(f, request.speed_m_s, request.heading_rad)));
    let report = DeckReport {
        omega_wave_range: range,
        wave_variance_fraction: if total > 0.0 { (inside / total).min(1.0) } else { 0.0 },
        omega_e_max: emax,
        fold,
        rms,
        n_directions: kernels.len(),
    };
    Ok((psd, report))
}
