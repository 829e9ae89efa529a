//! What the engine answers for an output: moments, bulk extremes, the mean, the response PSD
//! curve and the quasi-static RMS, all quadratic forms on the modal moment matrices Λₙ the
//! engine integrated once (see the parent module for the transfer and the integrals).

use super::{BASE_ORDERS, BulkExtremes, PsdEngine};
use crate::modal::OutputCoefficients;
use crate::response::ResponseError;
use crate::response::frf::{h, i_omega_pow};
use crate::response::stats::Moments;
use num_complex::Complex64;
use rayon::prelude::*;

impl PsdEngine {
    /// The modal moment matrix Λ_p (V×V row-major), if computed.
    pub fn lambda(&self, p: usize) -> Option<&[f64]> {
        self.ints.lambda.get(p).and_then(|x| x.as_deref())
    }

    /// Excitation moment matrix Σ_m = ∫ ω^m Re S dω (m ≤ 4).
    pub fn excitation_moment(&self, m: usize) -> [[f64; 6]; 6] {
        self.ints.sigma_exc[m]
    }

    /// The covariance of the base accelerations the engine applies, Σ₀ = ∫ Re S dω over its
    /// integration range (the table's, or wider with coverage = clamp).
    pub fn applied_covariance(&self) -> [[f64; 6]; 6] {
        self.ints.sigma_exc[0]
    }

    fn quad(&self, c: &[f64], p: usize) -> Result<f64, ResponseError> {
        let v = self.modes();
        let lam = self.lambda(p).ok_or_else(|| {
            ResponseError::Invalid(format!(
                "moment matrix Λ{p} was not computed (the engine was built for other outputs)"
            ))
        })?;
        let mut s = 0.0;
        for r in 0..v {
            if c[r] == 0.0 {
                continue;
            }
            let row = &lam[r * v..r * v + v];
            let mut t = 0.0;
            for q in 0..v {
                t += row[q] * c[q];
            }
            s += c[r] * t;
        }
        Ok(s)
    }

    fn check_output(&self, o: &OutputCoefficients) -> Result<(), ResponseError> {
        if o.modal.len() != self.modes() {
            return Err(ResponseError::Basis(format!(
                "output '{}': {} modal coefficients for {} modes",
                o.name,
                o.modal.len(),
                self.modes()
            )));
        }
        if o.derivative != 0 && o.derivative != 2 {
            return Err(ResponseError::Basis(format!(
                "output '{}': derivative order {} (only 0 and 2 are supported)",
                o.name, o.derivative
            )));
        }
        Ok(())
    }

    /// Spectral moments λ₀, λ₁, λ₂, λ₄ of one output.
    pub fn moments(&self, o: &OutputCoefficients) -> Result<Moments, ResponseError> {
        self.check_output(o)?;
        let n2 = 2 * o.derivative as usize;
        let mut m = [0.0; 4];
        let has_direct = o.direct.iter().any(|&d| d != 0.0);
        for (i, p) in BASE_ORDERS.into_iter().enumerate() {
            let mut val = self.quad(&o.modal, p + n2)?;
            if has_direct {
                let e = self.ints.direct[(o.derivative / 2) as usize][p].as_ref().ok_or_else(|| {
                    ResponseError::Invalid(format!(
                        "output '{}': direct-term integrals were not computed (build the engine with this output)",
                        o.name
                    ))
                })?;
                let mut cross = 0.0;
                for (rho, &c) in o.modal.iter().enumerate() {
                    let mut t = Complex64::new(0.0, 0.0);
                    for bb in 0..6 {
                        t += e[rho][bb] * o.direct[bb];
                    }
                    cross += c * t.re;
                }
                let sig = &self.ints.sigma_exc[p];
                let mut dsd = 0.0;
                for a in 0..6 {
                    for bb in 0..6 {
                        dsd += o.direct[a] * sig[a][bb] * o.direct[bb];
                    }
                }
                val += -2.0 * cross + dsd;
            }
            m[i] = val;
        }
        Ok(Moments { m0: m[0], m1: m[1], m2: m[2], m4: m[3] })
    }

    /// Moments of many outputs (in parallel). Relative outputs (n = 0, no direct terms) take
    /// the fast path: one sweep over the packed upper triangles of Λ₀, Λ₁, Λ₂, Λ₄ at once.
    pub fn moments_many(&self, outputs: &[OutputCoefficients]) -> Result<Vec<Moments>, ResponseError> {
        let v = self.modes();
        outputs
            .par_iter()
            .map(|o| {
                if o.derivative != 0 || o.direct.iter().any(|&d| d != 0.0) || o.modal.len() != v {
                    return self.moments(o);
                }
                let mut m = [0.0; 4];
                let mut offset = 0;
                for (q, &cq) in o.modal.iter().enumerate() {
                    let col = &self.stacked[offset..offset + 4 * (q + 1)];
                    offset += 4 * (q + 1);
                    let mut acc = [0.0; 4];
                    for (k, &cr) in col.chunks_exact(4).zip(&o.modal[..=q]) {
                        for i in 0..4 {
                            acc[i] += k[i] * cr;
                        }
                    }
                    for i in 0..4 {
                        m[i] += cq * acc[i];
                    }
                }
                Ok(Moments { m0: m[0], m1: m[1], m2: m[2], m4: m[3] })
            })
            .collect()
    }

    /// σ, ν₀⁺ and Davenport extremes over `duration_s` for many outputs, in parallel, as
    /// compact records (`None` = not applicable; [`super::summarize`] gives the reasons).
    pub fn extremes_many(
        &self,
        outputs: &[OutputCoefficients],
        duration_s: f64,
        max_of: crate::response::extremes::MaxOf,
    ) -> Result<Vec<BulkExtremes>, ResponseError> {
        let moments = self.moments_many(outputs)?;
        Ok(outputs
            .par_iter()
            .zip(moments.par_iter())
            .map(|(o, m)| {
                let rms = m.m0.max(0.0).sqrt();
                let nu0 =
                    (m.m0 > 0.0 && m.m2 > 0.0).then(|| (m.m2 / m.m0).sqrt() / (2.0 * std::f64::consts::PI));
                let pf = nu0.and_then(|n| {
                    crate::response::extremes::davenport_peak_factor(max_of.crossings(n, duration_s)).ok()
                });
                let mean = self.mean(o);
                let base = match max_of {
                    crate::response::extremes::MaxOf::Y => mean,
                    crate::response::extremes::MaxOf::AbsY => mean.abs(),
                };
                BulkExtremes {
                    rms,
                    mean,
                    nu0_hz: nu0,
                    peak_factor: pf.map(|p| p.0),
                    peak_factor_std: pf.map(|p| p.1),
                    expected_max: pf.map(|p| base + rms * p.0),
                }
            })
            .collect())
    }

    /// Mean response E[y] (P 29): Σ_ρ c_ρ E[x_ρ⁽ⁿ⁾] + d·E[ü_b] with E[x_ρ] = −Σ_k Γ_ρk E[ü_b,k]/ω_ρ²
    /// (E[ẍ_ρ] = 0).
    pub fn mean(&self, o: &OutputCoefficients) -> f64 {
        mean_response(&self.omega_modes, &self.participation, &self.mean_exc, o)
    }

    /// Response PSD S_y(ω) at the grid nodes (one-sided, per rad/s): Σ_k |Σ_a T_ya L_ak|².
    pub fn response_psd(&self, o: &OutputCoefficients) -> Result<Vec<f64>, ResponseError> {
        self.check_output(o)?;
        let v = self.modes();
        let mut out = Vec::with_capacity(self.grid.len());
        for (j, &w) in self.grid.omega.iter().enumerate() {
            let r = self.rank[j];
            let pw = i_omega_pow(w, o.derivative);
            let mut t = [Complex64::new(0.0, 0.0); 6];
            for (rho, &c) in o.modal.iter().enumerate() {
                if c == 0.0 {
                    continue;
                }
                let f = -(h(self.omega_modes[rho], self.xi[rho], w) * pw * c);
                let base = (j * v + rho) * 6;
                for k in 0..r {
                    t[k] += f * self.b[base + k];
                }
            }
            let lj = &self.l[j];
            let mut s = 0.0;
            for k in 0..r {
                let mut tk = t[k];
                for a in 0..6 {
                    tk += lj[k][a] * o.direct[a];
                }
                s += tk.norm_sqr();
            }
            out.push(s);
        }
        Ok(out)
    }

    /// σ of the quasi-static response (stiffness term only: x_ρ = −Σ_k Γ_ρk ü_b,k/ω_ρ²), with
    /// the output's derivative order and direct terms (METHOD §6).
    pub fn quasi_static_rms(&self, o: &OutputCoefficients) -> f64 {
        let mut p = [0.0; 6];
        for (rho, &c) in o.modal.iter().enumerate() {
            let w2 = self.omega_modes[rho].powi(2);
            for k in 0..6 {
                p[k] += c * self.participation[rho][k] / w2;
            }
        }
        let form = |x: &[f64; 6], m: usize, y: &[f64; 6]| {
            let s = &self.ints.sigma_exc[m];
            let mut acc = 0.0;
            for a in 0..6 {
                for bb in 0..6 {
                    acc += x[a] * s[a][bb] * y[bb];
                }
            }
            acc
        };
        let d = &o.direct;
        let var = if o.derivative == 0 {
            let q: [f64; 6] = std::array::from_fn(|k| d[k] - p[k]);
            form(&q, 0, &q)
        } else {
            // T_a = ω² p_a + d_a
            form(&p, 4, &p) + 2.0 * form(&p, 2, d) + form(d, 0, d)
        };
        var.max(0.0).sqrt()
    }
}

/// Mean response E[y] of [`PsdEngine::mean`] for modes `omega_modes` (rad/s) with
/// participation factors `participation` under the mean base acceleration `mean_exc`: it
/// does not depend on the spectrum.
pub fn mean_response(
    omega_modes: &[f64],
    participation: &[[f64; 6]],
    mean_exc: &[f64; 6],
    o: &OutputCoefficients,
) -> f64 {
    let mut y: f64 = (0..6).map(|k| o.direct[k] * mean_exc[k]).sum();
    if o.derivative == 0 {
        for (rho, &c) in o.modal.iter().enumerate() {
            let g = &participation[rho];
            let f: f64 = (0..6).map(|k| g[k] * mean_exc[k]).sum();
            y -= c * f / omega_modes[rho].powi(2);
        }
    }
    y
}
