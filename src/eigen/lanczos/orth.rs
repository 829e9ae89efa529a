//! M-orthogonalisation of new Lanczos blocks against the basis (block classical
//! Gram–Schmidt with the DGKS second pass, Cholesky QR twice within a block) and the basis
//! storage it fills.

use faer::linalg::matmul::matmul;
use faer::prelude::IntoConst;
use faer::sparse::SparseColMat;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rand::RngExt;

use crate::assembly::sym_upper_mul_block;

/// A block column keeps at least this fraction of its M-norm through one Gram–Schmidt pass,
/// or it gets a second (Daniel, Gragg, Kaufman and Stewart 1976). A pass leaves the column
/// orthogonal to the basis up to (δ + ε)/ratio, δ the basis's own defect, so skipped passes
/// compound: with 1/√2 the defect at most grows by √2 per skip and stays at working
/// precision. (A bolder 10⁻² let it compound to the point of doubling the Lanczos steps on
/// the bench models.)
const REORTH_RATIO: f64 = std::f64::consts::FRAC_1_SQRT_2;

pub(super) struct Basis {
    pub(super) v: Mat<f64>,
    pub(super) mv: Mat<f64>,
    /// W = Op V for the columns whose operator image is known.
    pub(super) w: Mat<f64>,
    pub(super) len: usize,
}

impl Basis {
    /// An empty basis with room for `cap` columns, allocated but not touched: the columns
    /// are zeroed as the basis grows into them (most solves stop well short of `cap`).
    pub(super) fn with_capacity(n: usize, cap: usize) -> Self {
        let empty = || {
            let mut m = Mat::<f64>::with_capacity(n, cap);
            m.resize_with(n, 0, |_, _| 0.0);
            m
        };
        Self { v: empty(), mv: empty(), w: empty(), len: 0 }
    }

    /// Makes columns up to `cols` available.
    pub(super) fn grow(&mut self, cols: usize) {
        if self.v.ncols() < cols {
            let n = self.v.nrows();
            for m in [&mut self.v, &mut self.mv, &mut self.w] {
                m.resize_with(n, cols, |_, _| 0.0);
            }
        }
    }
}

/// dst ← a·b (single-threaded faer gemm into an existing buffer).
pub(super) fn gemm(dst: MatMut<'_, f64>, a: MatRef<'_, f64>, b: MatRef<'_, f64>) {
    matmul(dst, Accum::Replace, a, b, 1.0, Par::Seq);
}

/// dst ← dst − a·b (single-threaded).
pub(super) fn gemm_sub(dst: MatMut<'_, f64>, a: MatRef<'_, f64>, b: MatRef<'_, f64>) {
    matmul(dst, Accum::Add, a, b, -1.0, Par::Seq);
}

/// Work buffers of the orthogonalisation, allocated once per solve.
pub(super) struct Scratch {
    /// The block being orthogonalised (n × b).
    x: Mat<f64>,
    /// Its M image (n × b).
    mx: Mat<f64>,
    /// Coefficients against the basis, transposed (b × cap).
    coef_t: Mat<f64>,
    /// Blocks that needed a second Gram–Schmidt pass.
    pub(super) second_passes: usize,
}

impl Scratch {
    pub(super) fn new(n: usize, b: usize, cap: usize) -> Self {
        Self { x: Mat::zeros(n, b), mx: Mat::zeros(n, b), coef_t: Mat::zeros(b, cap), second_passes: 0 }
    }
}

/// What [`append_orthonormal`] appended.
pub(super) struct Appended {
    /// Columns appended.
    pub(super) added: usize,
    /// Gram matrix XᵀMX of the block after its orthogonalisation against the basis (before
    /// its normalisation), when the whole block went in at the first attempt.
    pub(super) gram: Option<Mat<f64>>,
    /// (MV)ᵀ·block against the basis as it was before the call (block.ncols() × len): the
    /// sum of all passes' coefficients. When `block` is the Op image of basis columns, these
    /// are their columns of H.
    pub(super) coef: Mat<f64>,
}

/// M-orthonormalises up to `take` columns of `block` against the basis and each other and
/// appends them; columns that vanish (the Krylov space is exhausted in that direction) are
/// replaced by random directions.
///
/// Orthogonalisation against the basis is block classical Gram–Schmidt (two matrix–matrix
/// products per pass), with a second pass when a pass cancelled most of a column
/// ([`REORTH_RATIO`], the criterion of Daniel, Gragg, Kaufman and Stewart 1976). When
/// `block` is the Op image of the last basis columns, `local_from` names where the blocks
/// it couples to in the Lanczos recurrence begin (the last two): a first pass against those
/// few columns removes the bulk of the block, so that the pass against the whole basis
/// cancels little and, by the same criterion, seldom needs repeating; this is classical
/// Gram–Schmidt twice at little more than the cost of once. The block's M image is formed
/// once (one pass over M) and updated alongside a repeated pass; within the block, Cholesky
/// QR twice, or modified Gram–Schmidt (twice) when the block is nearly dependent.
pub(super) fn append_orthonormal(
    mass: &SparseColMat<usize, f64>,
    basis: &mut Basis,
    block: &Mat<f64>,
    local_from: Option<usize>,
    take: usize,
    scratch: &mut Scratch,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Appended {
    basis.grow(basis.len + take);
    let len0 = basis.len;
    let mut out = Appended { added: 0, gram: None, coef: Mat::zeros(block.ncols(), len0) };
    for attempt in 0..4 {
        if out.added >= take {
            break;
        }
        // The first attempt takes the whole block through the passes (its coefficients are
        // H's columns) and appends `take` of it.
        let w = if attempt == 0 { block.ncols() } else { take - out.added };
        let Scratch { x, mx, coef_t, second_passes } = scratch;
        let (mut x, mut mx) = (x.subcols_mut(0, w), mx.subcols_mut(0, w));
        if attempt == 0 {
            x.copy_from(block);
        } else {
            // replace what was dependent by random directions
            for c in 0..w {
                for v in x.as_mut().col_mut(c).iter_mut() {
                    *v = rng.random::<f64>() - 0.5;
                }
            }
        }
        let norm0: Vec<f64> = (0..w).map(|c| norm(x.as_ref().col(c))).collect();
        let len = basis.len;
        if len > 0 {
            let local = local_from.filter(|&s| attempt == 0 && s < len);
            if let Some(s) = local {
                let lc = project_out(x.as_mut(), basis, s..len, coef_t.as_mut());
                let mut total = out.coef.subcols_mut(s, len - s);
                total += lc;
            }
            let ct = project_out(x.as_mut(), basis, 0..len, coef_t.as_mut());
            if attempt == 0 {
                out.coef += ct;
            }
            sym_upper_mul_block(mass, x.as_ref(), mx.as_mut());
            // One pass leaves x' = x − V C orthogonal to the basis up to about ε‖x‖_M/‖x'‖_M
            // (‖x‖²_M = ‖C‖² + ‖x'‖²_M); a second pass is needed only where the pass
            // cancelled most of x.
            let cancelled = (0..w).any(|c| {
                let xc = x.as_ref().col(c).try_as_col_major().map(faer::col::generic::Col::as_slice);
                let mc = mx.as_ref().col(c).try_as_col_major().map(faer::col::generic::Col::as_slice);
                let kept = match (xc, mc) {
                    (Some(xc), Some(mc)) => dot(xc, mc).max(0.0),
                    _ => 0.0,
                };
                let removed: f64 = ct.row(c).iter().map(|v| v * v).sum();
                // written to count NaN as cancelled
                kept.partial_cmp(&(REORTH_RATIO * REORTH_RATIO * (kept + removed)))
                    != Some(std::cmp::Ordering::Greater)
            });
            if cancelled {
                *second_passes += 1;
                let ct = project_out(x.as_mut(), basis, 0..len, coef_t.as_mut());
                gemm_sub(mx.as_mut(), basis.mv.subcols(0, len), ct.transpose());
                if attempt == 0 {
                    out.coef += ct;
                }
            }
        } else {
            sym_upper_mul_block(mass, x.as_ref(), mx.as_mut());
        }
        let w = w.min(take - out.added);
        let (x, mx) = (x.subcols_mut(0, w), mx.subcols_mut(0, w));
        let start = basis.len;
        if let Some(g) = chol_qr2(x.as_ref(), mx.as_ref(), &norm0[..w], basis, start) {
            basis.len += w;
            out.added += w;
            if attempt == 0 && w == block.ncols() {
                out.gram = Some(g);
            }
            continue;
        }
        let (mut x, mut mx) = (x, mx);
        for c in 0..w {
            if out.added >= take || norm0[c] == 0.0 {
                continue;
            }
            let j = basis.len;
            let (col, mcol) =
                (x.as_mut().col_mut(c).try_as_col_major_mut(), mx.as_mut().col_mut(c).try_as_col_major_mut());
            let (Some(col), Some(mcol)) = (col, mcol) else { continue };
            let (col, mcol) = (col.as_slice_mut(), mcol.as_slice_mut());
            // against the columns appended in this call (already M-orthonormal), twice
            for _ in 0..2 {
                for p in start..j {
                    let (vp, mvp) = (basis.v.col_as_slice(p), basis.mv.col_as_slice(p));
                    let cp = dot(mvp, col);
                    for (d, s) in col.iter_mut().zip(vp) {
                        *d -= cp * s;
                    }
                    for (d, s) in mcol.iter_mut().zip(mvp) {
                        *d -= cp * s;
                    }
                }
            }
            if dot(col, col).sqrt() <= 1e-8 * norm0[c] {
                continue; // dependent
            }
            let norm = dot(col, mcol).max(0.0).sqrt();
            if norm == 0.0 || !norm.is_finite() {
                continue;
            }
            let inv = 1.0 / norm;
            for (d, s) in basis.v.col_as_slice_mut(j).iter_mut().zip(col.iter()) {
                *d = s * inv;
            }
            for (d, s) in basis.mv.col_as_slice_mut(j).iter_mut().zip(mcol.iter()) {
                *d = s * inv;
            }
            basis.len += 1;
            out.added += 1;
        }
    }
    out
}

/// One classical Gram–Schmidt pass of `x` against the basis columns `cols`:
/// C = xᵀ(MV)_cols into the leading part of `scratch` (x.ncols() × |cols|), x ← x − V_cols Cᵀ.
/// Returns C.
fn project_out<'s>(
    mut x: MatMut<'_, f64>,
    basis: &Basis,
    cols: std::ops::Range<usize>,
    scratch: MatMut<'s, f64>,
) -> MatRef<'s, f64> {
    let (from, count) = (cols.start, cols.len());
    let mut c = scratch.submatrix_mut(0, 0, x.ncols(), count);
    gemm(c.as_mut(), x.as_ref().transpose(), basis.mv.subcols(from, count));
    gemm_sub(x.as_mut(), basis.v.subcols(from, count), c.as_ref().transpose());
    c.into_const()
}

/// M-orthonormal basis of a well-conditioned block by Cholesky QR, twice (CholQR2):
/// G = XᵀMX = LLᵀ, X ← XL⁻ᵀ (and MX alongside), written into the basis columns from
/// `start` (the basis length is left to the caller). Returns the first Gram matrix G.
/// `None` when a column lost more than 1 − 10⁻⁶ of its norm to the basis or the block is
/// too ill-conditioned for its Gram matrix (pivot ratio below 10⁻⁶); the caller then falls
/// back to modified Gram–Schmidt on the unchanged X, MX.
fn chol_qr2(
    x: MatRef<'_, f64>,
    mx: MatRef<'_, f64>,
    norm0: &[f64],
    basis: &mut Basis,
    start: usize,
) -> Option<Mat<f64>> {
    let k = x.ncols();
    // written to fail on NaN as well
    if !(0..k).all(|c| norm(x.col(c)) > 1e-6 * norm0[c]) {
        return None;
    }
    let first = x.transpose() * mx;
    let mut gram = None;
    for pass in 0..2 {
        let g = if pass == 0 {
            first.clone()
        } else {
            basis.v.subcols(start, k).transpose() * basis.mv.subcols(start, k)
        };
        let gs = nalgebra::DMatrix::from_fn(k, k, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
        let l = nalgebra::Cholesky::new(gs)?.l();
        let d = l.diagonal();
        if pass == 0 && d.min().partial_cmp(&(1e-6 * d.max())) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        let linv = l.solve_lower_triangular(&nalgebra::DMatrix::identity(k, k))?;
        let linv_t = Mat::<f64>::from_fn(k, k, |i, j| linv[(j, i)]);
        if pass == 0 {
            gemm(basis.v.subcols_mut(start, k), x, linv_t.as_ref());
            gemm(basis.mv.subcols_mut(start, k), mx, linv_t.as_ref());
        } else {
            let (q, mq) = (basis.v.subcols(start, k).to_owned(), basis.mv.subcols(start, k).to_owned());
            gemm(basis.v.subcols_mut(start, k), q.as_ref(), linv_t.as_ref());
            gemm(basis.mv.subcols_mut(start, k), mq.as_ref(), linv_t.as_ref());
        }
        gram.get_or_insert(first.clone());
    }
    let finite = (start..start + k)
        .all(|j| basis.v.col_as_slice(j).iter().chain(basis.mv.col_as_slice(j)).all(|v| v.is_finite()));
    finite.then_some(first)
}

/// Euclidean norm without faer's overflow-safe scaling (the vectors here are of order one).
fn norm(c: faer::ColRef<'_, f64>) -> f64 {
    c.iter().map(|v| v * v).sum::<f64>().sqrt()
}

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;
    use rand::SeedableRng;

    /// A diagonal mass matrix (upper storage) with entries spread over two decades.
    fn diagonal_mass(n: usize) -> SparseColMat<usize, f64> {
        let t: Vec<_> =
            (0..n).map(|i| Triplet::new(i, i, 1.0 + 99.0 * ((i * 37) % n) as f64 / n as f64)).collect();
        SparseColMat::try_new_from_triplets(n, n, &t).expect("diagonal")
    }

    /// max |(MV)ᵀV − I| over the basis.
    fn defect(basis: &Basis) -> f64 {
        let len = basis.len;
        let g = basis.mv.subcols(0, len).transpose() * basis.v.subcols(0, len);
        let mut d: f64 = 0.0;
        for i in 0..len {
            for j in 0..len {
                d = d.max((g[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs());
            }
        }
        d
    }

    #[test]
    fn a_nearly_dependent_block_gets_a_second_pass_and_leaves_the_basis_orthonormal() {
        let (n, b) = (300, 4);
        let mass = diagonal_mass(n);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut basis = Basis::with_capacity(n, 24);
        let mut scratch = Scratch::new(n, 12, 24);
        let random = |rng: &mut rand_chacha::ChaCha8Rng, k: usize| {
            Mat::<f64>::from_fn(n, k, |_, _| rng.random::<f64>() - 0.5)
        };
        // An M-orthonormal basis of 12 columns (one call on the empty basis: Cholesky QR).
        let start = random(&mut rng, 12);
        let added = append_orthonormal(&mass, &mut basis, &start, None, 12, &mut scratch, &mut rng).added;
        assert_eq!(added, 12);
        assert!(defect(&basis) < 1e-14, "{}", defect(&basis));
        // A well separated block: one pass suffices (the pass keeps most of each column).
        let fresh = random(&mut rng, b);
        append_orthonormal(&mass, &mut basis, &fresh, None, b, &mut scratch, &mut rng);
        assert_eq!(scratch.second_passes, 0);
        // A block within 1e-7 of the basis's span: the first pass cancels all but 1e-7 of it,
        // leaving it orthogonal only to about ε/1e-7 (1.7e-10 measured with the second pass
        // switched off); the second pass (DGKS) brings that back to rounding, so 1e-13 tells
        // the two apart.
        let c = random(&mut rng, b);
        let mut near =
            basis.v.subcols(0, basis.len).to_owned() * Mat::<f64>::from_fn(basis.len, b, |i, j| c[(i, j)]);
        near += random(&mut rng, b) * 1e-7;
        let appended = append_orthonormal(&mass, &mut basis, &near, None, b, &mut scratch, &mut rng);
        assert_eq!(appended.added, b);
        assert_eq!(scratch.second_passes, 1);
        assert!(defect(&basis) < 1e-13, "defect {:e}", defect(&basis));
        // The coefficients returned are the block's projection on the old basis: C ≈ (MV)ᵀ·block
        // (the two passes' sum), to the rounding of the block's size.
        let old = basis.len - b;
        let direct = near.transpose() * basis.mv.subcols(0, old);
        for i in 0..b {
            for j in 0..old {
                assert!((appended.coef[(i, j)] - direct[(i, j)]).abs() < 1e-12, "C[{i},{j}]");
            }
        }
    }
}
