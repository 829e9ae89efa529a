//! The quality of eigenpairs: residuals against K and M (with the rounding floor of Kφ),
//! M-orthogonality, the numerically-zero (rigid-body) decision and the residual rule a
//! returned pair must meet.

use super::{EigenError, FLOOR_TOL, ModeSet};
use crate::assembly::{SystemMatrices, sym_upper_abs_mul_block, sym_upper_diagonal, sym_upper_mul_block};

/// Largest relative residual ‖Kφ − λMφ‖ / max(‖Kφ‖, |λ|‖Mφ‖) a returned eigenpair may have
/// ([`ModeSet::residual`]). Converged pairs sit far below it (≤ 1e-9 on the sample cranes,
/// ≈ 1e-11 on the tutorial mast); at this limit the eigenvalue error is of order 1e-12
/// relative (second order in the residual for a symmetric pencil) and the shape error 1e-6.
/// A pair above it is kept only up to [`RESIDUAL_MAX`], with a note naming it.
pub const RESIDUAL_LIMIT: f64 = 1e-6;

/// Largest residual a returned pair may have at all; above it (or non-finite) is an error,
/// never a result. Between [`RESIDUAL_LIMIT`] and this the pair stopped at the rounding floor
/// of the shift-inverted solves (the flexible modes of a free solid with its six rigid-body
/// modes, ≈ 1.7e-6 on the free bars of `tests/verification/solid_convergence.rs`): its
/// eigenvalue error, second order in the residual, is ≲ 1e-8 relative, and the run says so
/// in a note. A wrong pair (the 1e308 rotary inertia: 1.0; a forged cache: 0.17) is far above.
pub const RESIDUAL_MAX: f64 = 1e-4;

/// The first DOF at which `a` (upper triangle) holds a non-finite value.
pub fn first_non_finite(a: &faer::sparse::SparseColMat<usize, f64>) -> Option<usize> {
    let col_ptr = a.symbolic().col_ptr();
    (0..a.ncols()).find(|&j| (col_ptr[j]..col_ptr[j + 1]).any(|p| !a.val()[p].is_finite()))
}

/// Checks the residuals of `modes`: the first one above [`RESIDUAL_MAX`] (or non-finite) is
/// an error; those between [`RESIDUAL_LIMIT`] and it are named in one note of `modes.notes`.
pub fn check_residuals(modes: &mut ModeSet) -> Result<(), EigenError> {
    let mut above = Vec::new();
    for (j, &r) in modes.residual.iter().enumerate() {
        let f_hz = modes.omega(j) / (2.0 * std::f64::consts::PI);
        if r.is_nan() || r > RESIDUAL_MAX {
            return Err(EigenError::Residual { mode: j + 1, f_hz, residual: r, limit: RESIDUAL_MAX });
        }
        if r > RESIDUAL_LIMIT {
            above.push(format!("mode {} ({f_hz:.6} Hz) {r:.1e}", j + 1));
        }
    }
    if !above.is_empty() {
        modes.notes.push(format!(
            "{} mode(s) above the residual target {RESIDUAL_LIMIT:.0e}, accepted up to {RESIDUAL_MAX:.0e} \
             (stopped at the rounding floor of the solves; eigenvalue error ≈ residual²): {}",
            above.len(),
            above.join(", ")
        ));
    }
    Ok(())
}

/// ‖x‖₂ without overflow or underflow on the way (scaled by the largest magnitude), NaN when
/// an entry is NaN.
fn norm(x: impl Iterator<Item = f64> + Clone) -> f64 {
    let top = x.clone().fold(0.0f64, |a, v| if v.is_nan() || a.is_nan() { f64::NAN } else { a.max(v.abs()) });
    if top == 0.0 || !top.is_finite() {
        return top;
    }
    top * x.map(|v| (v / top).powi(2)).sum::<f64>().sqrt()
}

/// Whether each pair is zero to the accuracy of the solve: a rigid-body or mechanism mode.
/// Its eigenvalue is then rounding: that of the products with K, about ε·D with
/// D = Σᵢ Kᵢᵢφᵢ² the stiffness the mode's own DOFs carry, and that of the shift-invert solve,
/// about |σ| times the Ritz residual (≤ [`FLOOR_TOL`]). A pair is zero when
/// |λ| ≤ 1e-12·D + 100·|σ|·FLOOR_TOL: four orders above the rounding of D (rigid modes of
/// the sample cranes sit at |λ| ≈ 1e-17·D), and far below any elastic mode (≥ 1e-8·D on
/// the cranes' shells, whose in-plane stiffness dominates D). The scale is the mode's own,
/// never the model's stiffest element: a light, stiff bracket elsewhere changes nothing.
/// The model-level decision adds the rigid-body content of each mode
/// (`crate::modes`, from the free parts of the model).
pub fn numerically_zero(lambda: &[f64], phi: &faer::Mat<f64>, k_diagonal: &[f64], shift: f64) -> Vec<bool> {
    (0..lambda.len())
        .map(|j| {
            let d: f64 = phi.col_as_slice(j).iter().zip(k_diagonal).map(|(p, k)| k * p * p).sum();
            lambda[j].abs() <= 1e-12 * d + 100.0 * shift.abs() * FLOOR_TOL
        })
        .collect()
}

/// Per-mode residuals ‖Kφ − λMφ‖ / max(‖Kφ‖, |λ|‖Mφ‖, 1e-6·(‖|K||φ|‖ + |λ|‖|M||φ|‖)) (one
/// product with K, M, |K| and |M| per mode; norms scaled, so large but finite matrices give
/// a finite residual) and the M-norms φᵀMφ, with the products Mφ.
///
/// The third term is the floor of what a residual can show. Kφ of a low mode is a sum with
/// heavy cancellation: computed, it carries a rounding error of about ε·‖|K||φ|‖ whatever the
/// accuracy of φ. Where the cancellation exceeds 10⁶ (rigid-body modes; the lowest modes of
/// a stiff solid model with λ_max/λ₁ ≈ 6e11, CalculiX's `dloadlin20f`), the plain relative
/// residual is that rounding, 1e-5 and above, for modes exact to the printed digits. Against
/// the floor term, a residual at [`RESIDUAL_LIMIT`] still means ‖Kφ − λMφ‖ ≤ 1e-12·(‖|K||φ|‖ +
/// |λ|‖|M||φ|‖): φ, λ are the exact eigenpair of a pencil within 1e-12 of (K, M) entry by
/// entry. Modes without that cancellation (every mode of the sample cranes) are measured as
/// before; a wrong pair (residual ≈ 1, the 1e308 rotary inertia) has no cancellation and
/// fails either way.
pub fn residuals(
    sys: &SystemMatrices,
    lambda: &[f64],
    phi: &faer::Mat<f64>,
) -> (Vec<f64>, Vec<f64>, faer::Mat<f64>) {
    let n = sys.n();
    let v = lambda.len();
    // Kφ, Mφ and the rounding scales |K||φ|, |M||φ|: four independent products, two at a time
    // on the two cores (each product is the same whichever thread computes it).
    let phi_abs = faer::Mat::<f64>::from_fn(n, v, |i, j| phi[(i, j)].abs());
    let product = |a: &faer::sparse::SparseColMat<usize, f64>, x: faer::MatRef<'_, f64>, abs: bool| {
        let mut y = faer::Mat::<f64>::zeros(n, v);
        if abs {
            sym_upper_abs_mul_block(a, x, y.as_mut());
        } else {
            sym_upper_mul_block(a, x, y.as_mut());
        }
        y
    };
    let ((kphi, mphi), (kabs, mabs)) = rayon::join(
        || rayon::join(|| product(&sys.k, phi.as_ref(), false), || product(&sys.m, phi.as_ref(), false)),
        || {
            rayon::join(
                || product(&sys.k, phi_abs.as_ref(), true),
                || product(&sys.m, phi_abs.as_ref(), true),
            )
        },
    );
    let mut residual = Vec::with_capacity(v);
    let mut m_norm = Vec::with_capacity(v);
    for j in 0..v {
        let (kj, mj) = (kphi.col_as_slice(j), mphi.col_as_slice(j));
        let num = norm(kj.iter().zip(mj).map(|(k, m)| k - lambda[j] * m));
        let knorm = norm(kj.iter().copied());
        let mnorm = norm(mj.iter().copied()) * lambda[j].abs().max(1.0);
        let floor = 1e-6
            * (norm(kabs.col_as_slice(j).iter().copied())
                + lambda[j].abs() * norm(mabs.col_as_slice(j).iter().copied()));
        residual.push(num / knorm.max(mnorm).max(floor).max(f64::MIN_POSITIVE));
        m_norm.push(phi.col_as_slice(j).iter().zip(mj).map(|(p, m)| p * m).sum());
    }
    (residual, m_norm, mphi)
}

/// [`residuals`], the M-orthogonality error max |φᵀMφ − I| and [`numerically_zero`].
pub fn quality(
    sys: &SystemMatrices,
    lambda: &[f64],
    phi: &faer::Mat<f64>,
    shift: f64,
) -> (Vec<f64>, f64, Vec<bool>) {
    let v = lambda.len();
    let (residual, _, mphi) = residuals(sys, lambda, phi);
    let g = phi.transpose() * &mphi;
    let mut err: f64 = 0.0;
    for i in 0..v {
        for j in 0..v {
            let target = if i == j { 1.0 } else { 0.0 };
            let e = (g[(i, j)] - target).abs();
            err = if e.is_nan() || err.is_nan() { f64::NAN } else { err.max(e) };
        }
    }
    let zero = numerically_zero(lambda, phi, &sym_upper_diagonal(&sys.k), shift);
    (residual, err, zero)
}
