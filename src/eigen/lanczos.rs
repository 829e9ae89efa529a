//! Thick-restart block Lanczos on Op = (K − σM)⁻¹M in the M-inner product.

use faer::sparse::SparseColMat;
use faer::{Mat, MatRef, Par};
use rand::{RngExt, SeedableRng};
use std::time::Instant;

mod orth;

use orth::{Appended, Basis, Scratch, append_orthonormal, dot, gemm};

use super::factor::{Factor, Symbolic};
use super::{EigenError, EigenOptions, EigenProgress};
use crate::assembly::{SystemMatrices, sym_upper_mul_block};

/// Timings and counts of one solve.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct EigenStats {
    /// Symbolic + numeric factorisation of K − σM (s).
    pub factor_s: f64,
    /// Lanczos iterations and Rayleigh–Ritz (s).
    pub solve_s: f64,
    /// Sturm (inertia) check (s): the time the solve waited for it after the Lanczos run
    /// (near zero when it was made ahead, [`Self::sturm_ahead`]).
    pub sturm_s: f64,
    /// Block solves with the factor.
    pub block_solves: usize,
    /// Restarts of the Krylov basis.
    pub restarts: usize,
    /// Shift σ used (rad²/s²).
    pub shift: f64,
    /// Time spent in the block solves with the factor, part of `solve_s` (s).
    pub op_s: f64,
    /// Blocks that needed a second Gram–Schmidt pass against the basis.
    pub second_passes: usize,
    /// Time spent M-orthogonalising new blocks against the basis (products with M
    /// included), part of `solve_s` (s).
    pub orth_s: f64,
    /// Time spent in Rayleigh–Ritz steps, Ritz vectors, residuals and restarts, part of
    /// `solve_s` (s).
    pub ritz_s: f64,
    /// Stored entries of the Cholesky factor (dense supernode blocks included).
    pub nnz_l: usize,
    /// The fill-reducing ordering of the factor (`None`: the dense solver, no factor).
    pub ordering: Option<super::factor::Ordering>,
    /// Largest relative Ritz residual accepted at the rounding floor (see [`FLOOR_TOL`]), when
    /// some pairs could not reach the tolerance; `None` when all met it.
    pub floor_residual: Option<f64>,
    /// The band of wanted eigenvalues and what it left out, when the solve had one.
    pub band: Option<super::BandReport>,
    /// Whether the Sturm count made on a second thread during the Lanczos run decided the
    /// check ([`EigenOptions::sturm_overlap`]); `false` when it was made after the run.
    pub sturm_ahead: bool,
    /// Whether the Sturm check of missed modes was made and passed (`false`: switched off,
    /// a pivot breakdown, or the dense solver). Not in the JSON: the notes say it to the user.
    #[serde(skip)]
    pub sturm_made: bool,
}

/// Ritz residuals ‖Op u − θu‖ / (|θ|‖u‖) are computed explicitly, so they cannot fall below
/// the rounding of the solves with the factor (about ε·κ of the shifted operator). On stiff
/// shell models (diagonal ratios K/M ≈ 1e12) that floor sits just above the default 1e-10.
/// A pair whose residual is at most this and did not improve tenfold over the last restart
/// has reached the floor and is accepted: its eigenvalue error is second order in the
/// residual (|δλ|/λ ≲ (‖r‖/gap)², i.e. ≈ 1e-16 here) and its shape error first order (≈ 1e-8).
pub const FLOOR_TOL: f64 = 1e-8;

/// The highest wanted Ritz pair is taken as known for the Sturm check made ahead
/// ([`EigenOptions::sturm_overlap`]) once its residual estimate is at most this (relative):
/// its eigenvalue is then within about (1e-7)²·θ/gap of the final one, inside the check's 1e-6
/// margin even for a nearly double pair, and a Ritz value of the growing (or thickly
/// restarted) basis only falls towards the eigenvalue, so the τ made from it is never below
/// the final one up to rounding (for which the caller leaves room).
const STURM_AHEAD_RESIDUAL: f64 = 1e-7;

/// Lowest `nev` eigenpairs by shift-invert block Lanczos.
///
/// The basis grows block by block. After each new block the Ritz pairs of the basis
/// without it are tested cheaply: with full reorthogonalisation, Op V = V H + Z Eᵀ, where Z
/// is the part of the last block's image outside the basis (the new block before its
/// normalisation), so the M-norm of the residual of a Ritz pair (θ, y) is
/// ‖Z y_last‖_M = (y_lastᵀ G y_last)^½ with G = ZᵀMZ the new block's Gram matrix. Only when
/// these estimates all meet the tolerance are the residuals computed explicitly; the
/// explicit ones decide. A full basis restarts thickly. `top_known` is called (once) with the
/// Ritz value λ of the highest wanted pair when its residual estimate first falls below
/// [`STURM_AHEAD_RESIDUAL`]; while `second_core_busy` is set (the count that call started is
/// running), the block solves keep to this thread.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve(
    sys: &SystemMatrices,
    symbolic: &Symbolic,
    shift: f64,
    nev: usize,
    opts: &EigenOptions,
    progress: &dyn Fn(&EigenProgress),
    top_known: &mut dyn FnMut(f64),
    second_core_busy: &std::sync::atomic::AtomicBool,
) -> Result<(Vec<f64>, Mat<f64>, EigenStats), EigenError> {
    faer::set_global_parallelism(Par::Seq);
    let opts = &opts.resolved(symbolic.len_val());
    let n = sys.n();
    let b = opts.block.max(2);
    let t0 = Instant::now();
    let mut llt = Factor::new(sys, symbolic, shift)?;
    progress(&EigenProgress::Factorised { seconds: t0.elapsed().as_secs_f64() });
    let mut stats = EigenStats {
        factor_s: t0.elapsed().as_secs_f64(),
        shift,
        nnz_l: symbolic.len_val(),
        ordering: Some(symbolic.ordering()),
        ..EigenStats::default()
    };
    let t1 = Instant::now();
    // M without the pattern's structural zeros (a quarter of the shared pattern on masts).
    let mass = symbolic.mass(sys);

    // Basis capacity: enough room for the wanted pairs plus a few blocks of search space.
    let mut cap = opts.subspace.unwrap_or(default_subspace(nev, b, n)).max(nev + 2 * b).min(n);
    // A basis that is full when the last wanted pairs are a little short of the tolerance
    // grows by up to four blocks instead of restarting (a restart throws away most of it).
    let (cap_limit, _) = workspace(n, nev, opts);
    let mut basis = Basis::with_capacity(n, cap_limit);
    let mut scratch = Scratch::new(n, b, cap_limit);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed_dec5);
    let random = Mat::<f64>::from_fn(n, b, |_, _| rng.random::<f64>() - 0.5);
    // Start from Op·random so that the basis lies in range(Op), where M is definite.
    let mut block = Mat::<f64>::zeros(n, b);
    sym_upper_mul_block(&mass, random.as_ref(), block.as_mut());
    llt.solve_in_place(block.as_mut())?;
    let mut start_block = Mat::<f64>::zeros(n, b);
    sym_upper_mul_block(&mass, block.as_ref(), start_block.as_mut());
    let mut block = start_block;
    let max_restarts = 60;
    // Projected operator H = Vᵀ M Op V = (MV)ᵀ W, filled block column by block column as the
    // images W are orthogonalised (their coefficients against the basis are H's entries) and
    // mirrored: Op is M-self-adjoint, so H is symmetric.
    let mut h = Mat::<f64>::zeros(cap_limit, cap_limit);
    // The basis columns (start, count) whose Op image `block` is, when it is one.
    let mut image_of: Option<(usize, usize)> = None;
    // Relative Ritz residuals of the wanted pairs at the previous explicit check.
    let mut previous_ratios: Vec<f64> = Vec::new();
    // Ritz vectors of the wanted pairs and the restart block, their M and Op images.
    let kr_max = (nev + restart_extra(opts)).min(cap);
    let mut ritz =
        RitzWork { u: Mat::zeros(n, kr_max), mu: Mat::zeros(n, kr_max), wu: Mat::zeros(n, kr_max) };
    // Basis length below which no explicit check is repeated after one that failed.
    let mut next_explicit = 0;
    // Pairs found converged by the last explicit check (for the progress reports).
    let mut converged_so_far = 0;
    // Whether `top_known` was called.
    let mut top_told = false;
    loop {
        // Expand: orthogonalise `block`, append it, apply Op to it.
        while basis.len < cap {
            let take = b.min(cap - basis.len);
            let prev = basis.len;
            let image = image_of.take();
            let to = Instant::now();
            // the image of block j couples to blocks j − 1 and j in the recurrence
            let local_from = image.map(|(s, _)| s.saturating_sub(b));
            let Appended { added, gram, coef } =
                append_orthonormal(&mass, &mut basis, &block, local_from, take, &mut scratch, &mut rng);
            stats.orth_s += to.elapsed().as_secs_f64();
            if let Some((s, _)) = image {
                set_h_columns(&mut h, s, coef.as_ref());
            }
            if added == 0 {
                break; // the whole space is spanned
            }
            // Cheap test of the basis before this block (see above), then the explicit one.
            if let Some(g) = gram.filter(|_| image.is_some() && prev >= nev + b && prev >= next_explicit) {
                let tr = Instant::now();
                let rr = rayleigh_ritz(&h, prev);
                let last = prev - block.ncols();
                let estimate = |j: usize| {
                    let y = |i: usize| rr.vectors[(last + i, j)];
                    let mut q = 0.0;
                    for i in 0..g.nrows() {
                        for k in 0..g.ncols() {
                            q += y(i) * g[(i, k)] * y(k);
                        }
                    }
                    q.max(0.0).sqrt()
                };
                if !top_told && estimate(nev - 1) <= STURM_AHEAD_RESIDUAL * rr.theta[nev - 1].abs() {
                    top_told = true;
                    top_known(shift + 1.0 / rr.theta[nev - 1]);
                }
                let estimates_pass = (0..nev).all(|j| estimate(j) <= opts.tol * rr.theta[j].abs());
                let outcome = estimates_pass.then(|| {
                    explicit_check(
                        &mass,
                        &basis,
                        &rr,
                        prev,
                        nev,
                        kr_max,
                        opts,
                        &mut ritz,
                        &mut previous_ratios,
                    )
                });
                stats.ritz_s += tr.elapsed().as_secs_f64();
                match outcome {
                    Some(Check::Converged { floor }) => {
                        stats.second_passes = scratch.second_passes;
                        return Ok(finish(&mass, &rr, nev, shift, floor, &ritz, stats, t1));
                    }
                    Some(Check::NotYet { converged, .. }) => {
                        next_explicit = prev + 2 * b;
                        converged_so_far = converged;
                    }
                    None => {}
                }
            }
            let start = basis.len - added;
            // Op V = (K − σM)⁻¹ (M V), with M V already stored beside V
            let mut z = basis.mv.subcols(start, added).to_owned();
            let ts = Instant::now();
            llt.hold_split(second_core_busy.load(std::sync::atomic::Ordering::Relaxed));
            llt.solve_in_place(z.as_mut())?;
            stats.op_s += ts.elapsed().as_secs_f64();
            stats.block_solves += 1;
            progress(&EigenProgress::Block {
                blocks: stats.block_solves,
                basis: basis.len,
                converged: converged_so_far,
                wanted: nev,
            });
            basis.w.subcols_mut(start, added).copy_from(&z);
            image_of = Some((start, added));
            block = z;
        }
        let tr = Instant::now();
        // Rayleigh–Ritz on the whole basis, with explicit residuals.
        let m = basis.len;
        if let Some((s, k)) = image_of {
            // the last block's columns of H, which no append has filled yet
            let mut hrow = Mat::<f64>::zeros(k, m);
            gemm(hrow.as_mut(), block.transpose(), basis.mv.subcols(0, m));
            set_h_columns(&mut h, s, hrow.as_ref());
        }
        let rr = rayleigh_ritz(&h, m);
        let check = explicit_check(&mass, &basis, &rr, m, nev, kr_max, opts, &mut ritz, &mut previous_ratios);
        let converged = match check {
            Check::Converged { floor } => {
                stats.ritz_s += tr.elapsed().as_secs_f64();
                stats.second_passes = scratch.second_passes;
                return Ok(finish(&mass, &rr, nev, shift, floor, &ritz, stats, t1));
            }
            Check::NotYet { converged, worst } => {
                if basis.len == cap && cap < cap_limit && worst <= 1e3 * opts.tol {
                    cap = (cap + 2 * b).min(cap_limit);
                    stats.ritz_s += tr.elapsed().as_secs_f64();
                    continue; // `block` and `image_of` still hold the last image
                }
                converged
            }
        };
        if stats.restarts >= max_restarts {
            return Err(EigenError::NoConvergence { converged, wanted: nev, restarts: stats.restarts });
        }
        stats.restarts += 1;
        converged_so_far = converged;
        progress(&EigenProgress::Restart { restarts: stats.restarts, converged, wanted: nev });
        next_explicit = 0;
        image_of = None;
        // Thick restart: keep the best `keep` Ritz vectors with their M images (MV·Y) and exact
        // Op images (θu + r), and continue the Krylov space from the residual block of the
        // first unconverged ones.
        let kr = kr_max.min(m);
        let keep = (nev + restart_extra(opts)).min(m - b);
        let y = rr.selected(keep);
        gemm(ritz.mu.subcols_mut(0, keep), basis.mv.subcols(0, m), y);
        let r = &ritz.wu;
        let mut next = Mat::<f64>::zeros(n, b);
        for c in 0..b {
            let j = (converged + c).min(kr - 1);
            next.col_mut(c).copy_from(r.col(j));
        }
        basis.v.subcols_mut(0, keep).copy_from(ritz.u.subcols(0, keep));
        basis.mv.subcols_mut(0, keep).copy_from(ritz.mu.subcols(0, keep));
        for j in 0..keep {
            let t = rr.theta[j];
            let (ws, us, rs) = (basis.w.col_as_slice_mut(j), ritz.u.col_as_slice(j), r.col_as_slice(j));
            for ((wi, ui), ri) in ws.iter_mut().zip(us).zip(rs) {
                *wi = t * ui + ri;
            }
        }
        basis.len = keep;
        // H of the kept Ritz vectors: diag(θ) up to rounding; the projection keeps it exact.
        let hm = Mat::<f64>::from_fn(m, m, |i, j| h[(i, j)]);
        let hk = y.transpose() * &hm * y;
        for i in 0..keep {
            for j in 0..keep {
                h[(i, j)] = 0.5 * (hk[(i, j)] + hk[(j, i)]);
            }
        }
        stats.ritz_s += tr.elapsed().as_secs_f64();
        block = next;
    }
}

/// H's columns `s..s + c.nrows()` (and, mirrored, its rows) from the coefficients c
/// (c.nrows() × rows) of those columns' Op images against the first c.ncols() basis columns.
fn set_h_columns(h: &mut Mat<f64>, s: usize, c: MatRef<'_, f64>) {
    for j in 0..c.nrows() {
        for i in 0..c.ncols() {
            h[(i, s + j)] = c[(j, i)];
            h[(s + j, i)] = c[(j, i)];
        }
    }
}

/// Ritz vectors of the wanted pairs and the restart block (`u`), their M images (`mu`, at
/// restarts) and their Op images turned into residuals (`wu`).
struct RitzWork {
    u: Mat<f64>,
    mu: Mat<f64>,
    wu: Mat<f64>,
}

/// Eigen-decomposition of the leading m × m block of H, Ritz values in descending order.
struct RayleighRitz {
    /// θ, descending.
    theta: Vec<f64>,
    /// Eigenvectors in the same order.
    vectors: Mat<f64>,
}

impl RayleighRitz {
    /// The first `k` eigenvectors (m × k), in descending θ.
    fn selected(&self, k: usize) -> MatRef<'_, f64> {
        self.vectors.subcols(0, k)
    }
}

/// faer's dense self-adjoint eigen solver (2.5× nalgebra's at m ≈ 140); nalgebra's when
/// faer's reports no convergence.
fn rayleigh_ritz(h: &Mat<f64>, m: usize) -> RayleighRitz {
    let hs = Mat::<f64>::from_fn(m, m, |i, j| 0.5 * (h[(i, j)] + h[(j, i)]));
    if let Ok(eig) = hs.self_adjoint_eigen(faer::Side::Lower) {
        // ascending → descending
        let s = eig.S().column_vector();
        let u = eig.U();
        let theta = (0..m).map(|j| s[m - 1 - j]).collect();
        let vectors = Mat::<f64>::from_fn(m, m, |i, j| u[(i, m - 1 - j)]);
        return RayleighRitz { theta, vectors };
    }
    let hn = nalgebra::DMatrix::from_fn(m, m, |i, j| hs[(i, j)]);
    let eig = nalgebra::SymmetricEigen::new(hn);
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let theta = order.iter().map(|&j| eig.eigenvalues[j]).collect();
    let vectors = Mat::<f64>::from_fn(m, m, |i, j| eig.eigenvectors[(i, order[j])]);
    RayleighRitz { theta, vectors }
}

enum Check {
    /// All wanted pairs met the tolerance (or the rounding floor, the largest such residual).
    Converged { floor: Option<f64> },
    /// The leading `converged` pairs did; `worst` is the largest relative residual of the
    /// wanted pairs.
    NotYet { converged: usize, worst: f64 },
}

/// Ritz vectors u = V y of the first m basis columns and explicit residuals
/// r = Op u − θu (into `ritz.wu`), relative in the M-norm: ‖r‖_M / |θ| (u is
/// M-normalised). The M-norm is the one in which Op is self-adjoint and the cheap estimates
/// are made; a Euclidean ratio would weight the nearly massless rotations of shell models
/// like their translations and sit an order of magnitude higher on their rounding.
#[allow(clippy::too_many_arguments)]
fn explicit_check(
    mass: &SparseColMat<usize, f64>,
    basis: &Basis,
    rr: &RayleighRitz,
    m: usize,
    nev: usize,
    kr_max: usize,
    opts: &EigenOptions,
    ritz: &mut RitzWork,
    previous_ratios: &mut Vec<f64>,
) -> Check {
    let kr = kr_max.min(m);
    let y = rr.selected(kr);
    gemm(ritz.u.subcols_mut(0, kr), basis.v.subcols(0, m), y);
    gemm(ritz.wu.subcols_mut(0, kr), basis.w.subcols(0, m), y);
    for j in 0..kr {
        let t = rr.theta[j];
        for (ri, ui) in ritz.wu.col_as_slice_mut(j).iter_mut().zip(ritz.u.col_as_slice(j)) {
            *ri -= t * ui;
        }
    }
    let mut converged = 0;
    let mut floor: Option<f64> = None;
    let nr = nev.min(kr);
    let mut mr = Mat::<f64>::zeros(ritz.wu.nrows(), nr);
    sym_upper_mul_block(mass, ritz.wu.subcols(0, nr), mr.as_mut());
    let ratios: Vec<f64> = (0..nr)
        .map(|j| {
            let (r, mrj) = (ritz.wu.col_as_slice(j), mr.col_as_slice(j));
            dot(r, mrj).max(0.0).sqrt() / rr.theta[j].abs().max(f64::MIN_POSITIVE)
        })
        .collect();
    for (j, &ratio) in ratios.iter().enumerate() {
        let stalled = ratio <= FLOOR_TOL.max(opts.tol)
            && previous_ratios.get(j).is_some_and(|&p: &f64| ratio > 0.1 * p);
        if ratio <= opts.tol {
            converged += 1;
        } else if stalled {
            converged += 1;
            floor = Some(floor.map_or(ratio, |f: f64| f.max(ratio)));
        } else {
            break;
        }
    }
    // NaN counts as the worst
    let worst = ratios.iter().fold(0.0f64, |w, &r| if r.is_nan() { f64::INFINITY } else { w.max(r) });
    *previous_ratios = ratios;
    if converged >= nev { Check::Converged { floor } } else { Check::NotYet { converged, worst } }
}

/// Eigenvalues λ = σ + 1/θ and purified, M-orthonormal modes of a converged check.
#[allow(clippy::too_many_arguments)]
fn finish(
    mass: &SparseColMat<usize, f64>,
    rr: &RayleighRitz,
    nev: usize,
    shift: f64,
    floor: Option<f64>,
    ritz: &RitzWork,
    mut stats: EigenStats,
    t1: Instant,
) -> (Vec<f64>, Mat<f64>, EigenStats) {
    let n = ritz.u.nrows();
    let lambda: Vec<f64> = rr.theta[..nev].iter().map(|t| shift + 1.0 / t).collect();
    // Purification (Ericsson & Ruhe 1980): φ = Op u / θ = u + r/θ. One more pass of
    // Op damps the components along the stiff modes that rounding leaves in u (they
    // dominate ‖Kφ − λMφ‖ when K spans many decades, as on beam lattices). r is
    // M-orthogonal to the basis up to the rounding of the solves, so a Cholesky
    // M-orthonormalisation of the φ (G = ΦᵀMΦ = LLᵀ, Φ ← ΦL⁻ᵀ) moves them only by
    // that rounding.
    let (u, r) = (&ritz.u, &ritz.wu);
    let phi0 = Mat::<f64>::from_fn(n, nev, |i, j| u[(i, j)] + r[(i, j)] / rr.theta[j]);
    let phi = m_orthonormalise(mass, phi0.as_ref()).unwrap_or_else(|| u.subcols(0, nev).to_owned());
    stats.floor_residual = floor;
    stats.solve_s = t1.elapsed().as_secs_f64();
    (lambda, phi, stats)
}

/// Φ L⁻ᵀ with ΦᵀMΦ = LLᵀ; `None` when the Gram matrix is not numerically definite.
fn m_orthonormalise(mass: &SparseColMat<usize, f64>, phi: MatRef<'_, f64>) -> Option<Mat<f64>> {
    let (n, k) = (phi.nrows(), phi.ncols());
    let mut mphi = Mat::<f64>::zeros(n, k);
    sym_upper_mul_block(mass, phi, mphi.as_mut());
    let g = phi.transpose() * &mphi;
    let gs = nalgebra::DMatrix::from_fn(k, k, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
    let l = nalgebra::Cholesky::new(gs)?.l();
    let linv = l.solve_lower_triangular(&nalgebra::DMatrix::identity(k, k))?;
    let linv_t = Mat::<f64>::from_fn(k, k, |i, j| linv[(j, i)]);
    let mut out = Mat::<f64>::zeros(n, k);
    gemm(out.as_mut(), phi, linv_t.as_ref());
    (0..k).all(|j| out.col_as_slice(j).iter().all(|v| v.is_finite())).then_some(out)
}

/// Default Krylov subspace size for `nev` wanted pairs in blocks of `b` on `n` DOFs.
///
/// Convergence is tested after every block, so a roomy basis costs nothing until it is used;
/// 30 modes of the 20,000-DOF bench models converge with 110–140 vectors. The three
/// n × cap arrays (V, MV, Op V) are held below about 1.5 GB.
pub(super) fn default_subspace(nev: usize, b: usize, n: usize) -> usize {
    let room = (6 * nev + 4 * b).max(nev + 8 * b);
    room.min(max_columns(n).max(nev + 2 * b))
}

/// The largest basis (columns) and Ritz work width [`solve`] allocates for `nev` pairs of an
/// order-`n` problem: what the memory estimate counts (`super::memory`).
pub(super) fn workspace(n: usize, nev: usize, opts: &EigenOptions) -> (usize, usize) {
    let b = opts.block.max(2);
    let cap = opts.subspace.unwrap_or(default_subspace(nev, b, n)).max(nev + 2 * b).min(n);
    let cap_limit = (cap + 4 * b).min(max_columns(n).max(cap)).min(n);
    (cap_limit, (nev + restart_extra(opts)).min(cap))
}

/// Ritz pairs kept at a thick restart beyond the wanted ones ([`EigenOptions::restart_extra`]):
/// one block by default.
fn restart_extra(opts: &EigenOptions) -> usize {
    opts.restart_extra.unwrap_or(opts.block.max(2))
}

/// Basis columns that keep the three n × cap arrays (V, MV, Op V) below about 1.5 GB.
fn max_columns(n: usize) -> usize {
    (1.5e9 / (24.0 * n.max(1) as f64)) as usize
}
