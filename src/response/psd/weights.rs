//! Moment weights: the response spectral moments as linear functionals of the wave spectrum.
//!
//! A deck table built by the deposit of [`crate::excitation::deck`] is linear in the wave
//! spectrum's node values s_e: S_row = Σ_terms coef · s_node · v vᴴ
//! ([`DeckKernel::deposit_terms`](crate::excitation::deck::DeckKernel::deposit_terms)). The
//! engine's interpolant is linear in the rows (linear law: (1 − t) S_i + t S_i+1; clamp: the
//! end row; zero outside otherwise), and an output's moment on the integration grid is
//! λ_m(y) = Σ_j w_j ω_j^m T_y(ω_j) S(ω_j) T_y(ω_j)ᴴ with T_y,a = Σ_ρ −c_ρ (iω)ⁿ H_ρ Γ_ρa + d_a
//! (the parent module's transfer; the engine evaluates the same sum through a factor
//! S = L Lᴴ). So, for a fixed table, grid, basis and damping,
//!
//! λ_m(y) = Σ_e s_e W_{y,m,e},  W_{y,m,e} = Σ_{terms of node e} coef Σ_j w_j ω_j^m ψ_row(ω_j) |T_y(ω_j)·v|²,
//!
//! ψ_row the interpolation weight of the row at ω_j. Built once, each sea state on the same
//! table costs one dot product per output and moment. The sums are the engine's terms in
//! another association: equal to rounding (the engine drops Cholesky pivots below 1e-12 of
//! the largest auto-spectrum, which changes a moment by less than that relatively). The
//! same weights give the excitation covariance the engine applies (Σ₀ diagonal, wider than
//! the table with coverage = clamp) and the table's own variances.

use super::BASE_ORDERS;
use crate::excitation::base::locate;
use crate::excitation::deck::DepositTerm;
use crate::modal::{ModalBasis, OutputCoefficients};
use crate::response::ResponseError;
use crate::response::frf::{h, i_omega_pow};
#[cfg(doc)]
use crate::response::grid::factor_psd;
use crate::response::grid::{CoveragePolicy, FrequencyGrid};
use crate::response::stats::Moments;
use num_complex::Complex64;
use rayon::prelude::*;

/// Per-output moment weights over the wave-spectrum node values of one deck table.
#[derive(Debug, Clone)]
pub struct MomentWeights {
    /// Number of spectrum values (wave nodes over all kernels).
    pub values: usize,
    /// Number of outputs.
    pub outputs: usize,
    /// `w[(e * outputs + y) * 4 + i]`: the weight of value e in output y's moment BASE_ORDERS[i].
    w: Vec<f64>,
    /// `d[e * 12 + k]`: value e's weight in the applied variance of direction k (k < 6) and in
    /// the table's variance (6 + k).
    d: Vec<f64>,
}

impl MomentWeights {
    /// The weights of `outputs` for the table of frequencies `table_omega` (linear law) that
    /// the deposit `terms` fill from `values` spectrum values, on the integration `grid` of
    /// that table (coverage `policy` outside it).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        basis: &ModalBasis,
        xi: &[f64],
        outputs: &[OutputCoefficients],
        table_omega: &[f64],
        terms: &[DepositTerm],
        values: usize,
        grid: &FrequencyGrid,
        policy: CoveragePolicy,
    ) -> Result<Self, ResponseError> {
        let v = basis.len();
        let nt = table_omega.len();
        if nt < 2 || xi.len() != v {
            return Err(ResponseError::Invalid(format!(
                "moment weights: {nt} table rows, {} damping ratios for {v} modes",
                xi.len()
            )));
        }
        if let Some(t) = terms.iter().find(|t| t.row >= nt || t.node >= values) {
            return Err(ResponseError::Invalid(format!(
                "moment weights: a deposit term (row {}, node {}) outside the table ({nt} rows) or values ({values})",
                t.row, t.node
            )));
        }
        for o in outputs {
            if o.modal.len() != v || (o.derivative != 0 && o.derivative != 2) {
                return Err(ResponseError::Basis(format!(
                    "output '{}': {} modal coefficients for {v} modes, derivative order {}",
                    o.name,
                    o.modal.len(),
                    o.derivative
                )));
            }
        }
        // Terms grouped by row. The engine's Cholesky ([`factor_psd`]) skips the leading
        // directions whose pivot is below 1e-12 of the largest auto-spectrum; on a rank-one
        // matrix v vᴴ that zeroes v's components before the first one above the floor (the
        // later ones are kept whatever their size). Each term does the same: a surge of
        // cos 90° ≈ 6e-17 in beam seas is zero to both.
        let mut by_row: Vec<DepositTerm> = terms
            .iter()
            .map(|t| {
                let top = t.v.iter().map(Complex64::norm_sqr).fold(0.0, f64::max);
                let mut t = *t;
                for x in &mut t.v {
                    if x.norm_sqr() > 1e-12 * top {
                        break;
                    }
                    *x = Complex64::new(0.0, 0.0);
                }
                t
            })
            .collect();
        by_row.sort_by_key(|t| t.row);
        let mut start = vec![0usize; nt + 1];
        for t in &by_row {
            start[t.row + 1] += 1;
        }
        for r in 0..nt {
            start[r + 1] += start[r];
        }
        // Trapezoid weights of the table (its variance is their sum of S_kk).
        let tw: Vec<f64> = (0..nt)
            .map(|k| {
                let l = if k > 0 { table_omega[k] - table_omega[k - 1] } else { 0.0 };
                let r = if k + 1 < nt { table_omega[k + 1] - table_omega[k] } else { 0.0 };
                0.5 * (l + r)
            })
            .collect();
        let no = outputs.len();
        let (lo, hi) = (table_omega[0], table_omega[nt - 1]);
        let threads = rayon::current_num_threads().max(1);
        let n = grid.len();
        let chunk = n.div_ceil(threads * 2).max(16);
        let idx: Vec<usize> = (0..n).collect();
        let zero = || (vec![0.0; values * no * 4], vec![0.0; values * 12]);
        let (mut w, mut d) = idx
            .par_chunks(chunk)
            .map(|js| {
                let (mut w, mut d) = zero();
                let mut g = vec![Complex64::new(0.0, 0.0); v * 6];
                let mut t = vec![[Complex64::new(0.0, 0.0); 6]; no];
                for &j in js {
                    let om = grid.omega[j];
                    let rows: [(usize, f64); 2] = if om < lo || om > hi {
                        match policy {
                            CoveragePolicy::Clamp => [(if om < lo { 0 } else { nt - 1 }, 1.0), (0, 0.0)],
                            _ => continue,
                        }
                    } else {
                        match locate(table_omega, om) {
                            Some((i, f)) => [(i, 1.0 - f), (i + 1, f)],
                            None => continue,
                        }
                    };
                    if rows.iter().all(|&(r, p)| p == 0.0 || start[r] == start[r + 1]) {
                        continue;
                    }
                    for rho in 0..v {
                        let hr = h(basis.omega[rho], xi[rho], om);
                        for a in 0..6 {
                            g[rho * 6 + a] = hr * basis.participation[rho][a];
                        }
                    }
                    for (o, ty) in outputs.iter().zip(t.iter_mut()) {
                        let mut acc = [Complex64::new(0.0, 0.0); 6];
                        for (rho, &c) in o.modal.iter().enumerate() {
                            if c == 0.0 {
                                continue;
                            }
                            for a in 0..6 {
                                acc[a] += g[rho * 6 + a] * c;
                            }
                        }
                        let pw = -i_omega_pow(om, o.derivative);
                        for a in 0..6 {
                            ty[a] = acc[a] * pw + o.direct[a];
                        }
                    }
                    let pows: [f64; 4] = BASE_ORDERS.map(|m| om.powi(m as i32));
                    let wj = grid.weight[j];
                    for (r, psi) in rows {
                        if psi == 0.0 {
                            continue;
                        }
                        for term in &by_row[start[r]..start[r + 1]] {
                            let base = wj * psi * term.coef;
                            let e = term.node;
                            let we = &mut w[e * no * 4..(e + 1) * no * 4];
                            for (y, ty) in t.iter().enumerate() {
                                let mut z = Complex64::new(0.0, 0.0);
                                for a in 0..6 {
                                    z += ty[a] * term.v[a];
                                }
                                let q = base * z.norm_sqr();
                                for i in 0..4 {
                                    we[y * 4 + i] += q * pows[i];
                                }
                            }
                            for a in 0..6 {
                                d[e * 12 + a] += base * term.v[a].norm_sqr();
                            }
                        }
                    }
                }
                (w, d)
            })
            .reduce(zero, |(mut w, mut d), (w2, d2)| {
                w.iter_mut().zip(&w2).for_each(|(a, b)| *a += b);
                d.iter_mut().zip(&d2).for_each(|(a, b)| *a += b);
                (w, d)
            });
        if w.is_empty() {
            w = vec![0.0; values * no * 4];
            d = vec![0.0; values * 12];
        }
        // The table's own variances from the terms as deposited (as `DeckPsd::variance` sums
        // the rows), the floor above not applied.
        for term in terms {
            for a in 0..6 {
                d[term.node * 12 + 6 + a] += tw[term.row] * term.coef * term.v[a].norm_sqr();
            }
        }
        Ok(Self { values, outputs: no, w, d })
    }

    fn check(&self, s: &[f64]) -> Result<(), ResponseError> {
        if s.len() == self.values {
            Ok(())
        } else {
            Err(ResponseError::Invalid(format!(
                "moment weights: {} spectrum values for weights over {}",
                s.len(),
                self.values
            )))
        }
    }

    /// λ₀, λ₁, λ₂, λ₄ of every output for the spectrum values `s` (one per wave node).
    pub fn moments(&self, s: &[f64]) -> Result<Vec<Moments>, ResponseError> {
        self.check(s)?;
        let no = self.outputs;
        let mut acc = vec![0.0; no * 4];
        for (e, &x) in s.iter().enumerate() {
            if x == 0.0 {
                continue;
            }
            for (a, &b) in acc.iter_mut().zip(&self.w[e * no * 4..(e + 1) * no * 4]) {
                *a += x * b;
            }
        }
        Ok(acc.chunks_exact(4).map(|m| Moments { m0: m[0], m1: m[1], m2: m[2], m4: m[3] }).collect())
    }

    /// The variances per direction the engine applies (the diagonal of
    /// [`super::PsdEngine::applied_covariance`]) and the table's own ([`DeckPsd::variance`](crate::excitation::base::DeckPsd::variance)).
    pub fn variances(&self, s: &[f64]) -> Result<([f64; 6], [f64; 6]), ResponseError> {
        self.check(s)?;
        let mut acc = [0.0; 12];
        for (e, &x) in s.iter().enumerate() {
            for (a, &b) in acc.iter_mut().zip(&self.d[e * 12..(e + 1) * 12]) {
                *a += x * b;
            }
        }
        Ok((std::array::from_fn(|k| acc[k]), std::array::from_fn(|k| acc[6 + k])))
    }
}
