//! Sparse Cholesky of K − σM with one symbolic analysis shared by the LLᵀ factor of the
//! Lanczos operator and the LDLᵀ inertia count (same pattern, other values).
//!
//! The assembled pattern holds whole 6 × 6 node blocks; members along the global axes leave
//! most of those entries exactly zero in both K and M (three quarters on a lattice mast).
//! The analysis runs on the compressed pattern (entries nonzero in K or M, and the
//! diagonal), which is exact for K − τM at any τ and shrinks the factor's fill.
//!
//! The fill-reducing ordering is the better (fewer stored factor entries) of faer's AMD and
//! the model's own DOF numbering: generated and level-wise numbered masts are banded, and a
//! band profile then beats AMD's wide separators. The symbolic counts are cheap next to a
//! numeric factorisation.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

use super::EigenError;
use crate::assembly::SystemMatrices;

/// The symbolic analysis of the compressed shared pattern of K and M (upper triangles).
pub(super) struct Symbolic {
    pub(super) inner: SymbolicCholesky<usize>,
    /// Compressed pattern: the kept entries of the shared pattern.
    pattern: SymbolicSparseColMat<usize>,
    /// Position in the shared pattern of each kept entry.
    keep: Vec<usize>,
}

impl Symbolic {
    /// Analyses the nonzero pattern of K and M, keeping the ordering with the smaller factor.
    pub(super) fn new(sys: &SystemMatrices) -> Result<Self, EigenError> {
        let faer_err = |e: faer::sparse::FaerError| EigenError::Faer(format!("{e:?}"));
        let n = sys.n();
        let col_ptr = sys.k.symbolic().col_ptr();
        let row_idx = sys.k.symbolic().row_idx();
        let (kv, mv) = (sys.k.val(), sys.m.val());
        let mut new_ptr = Vec::with_capacity(n + 1);
        let mut new_rows = Vec::new();
        let mut keep = Vec::new();
        new_ptr.push(0);
        for j in 0..n {
            for p in col_ptr[j]..col_ptr[j + 1] {
                if row_idx[p] == j || kv[p] != 0.0 || mv[p] != 0.0 {
                    new_rows.push(row_idx[p]);
                    keep.push(p);
                }
            }
            new_ptr.push(new_rows.len());
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, new_ptr, None, new_rows);
        let analyse = |ordering| {
            factorize_symbolic_cholesky(
                pattern.as_ref(),
                Side::Upper,
                ordering,
                CholeskySymbolicParams::default(),
            )
            .map_err(faer_err)
        };
        let amd = analyse(SymmetricOrdering::Amd)?;
        let natural = analyse(SymmetricOrdering::Identity)?;
        let inner = if natural.len_val() < amd.len_val() { natural } else { amd };
        Ok(Self { inner, pattern, keep })
    }

    /// Stored entries of the factor (dense supernode blocks included).
    pub(super) fn len_val(&self) -> usize {
        self.inner.len_val()
    }

    /// A = K − s·M on the compressed pattern.
    pub(super) fn shifted(&self, sys: &SystemMatrices, s: f64) -> SparseColMat<usize, f64> {
        let (kv, mv) = (sys.k.val(), sys.m.val());
        let val = self.keep.iter().map(|&p| kv[p] - s * mv[p]).collect();
        SparseColMat::new(self.pattern.clone(), val)
    }

    /// M on the compressed pattern.
    pub(super) fn mass(&self, sys: &SystemMatrices) -> SparseColMat<usize, f64> {
        let mv = sys.m.val();
        SparseColMat::new(self.pattern.clone(), self.keep.iter().map(|&p| mv[p]).collect())
    }
}

/// Numeric LLᵀ factor of K − σM with its solve workspace.
pub(super) struct Factor<'a> {
    symbolic: &'a Symbolic,
    values: Vec<f64>,
    mem: MemBuffer,
    cols: usize,
}

impl<'a> Factor<'a> {
    /// Factorises K − σM; a non-positive pivot means the shifted matrix is not definite.
    pub(super) fn new(sys: &SystemMatrices, symbolic: &'a Symbolic, shift: f64) -> Result<Self, EigenError> {
        let a = symbolic.shifted(sys, shift);
        let sym = &symbolic.inner;
        // sequential: Par::rayon(2) was 1.7× slower on 2 cores for these factors
        let par = Par::Seq;
        let mut values = vec![0.0f64; sym.len_val()];
        let mut mem = MemBuffer::try_new(sym.factorize_numeric_llt_scratch::<f64>(par, Default::default()))
            .map_err(|_| EigenError::Faer("out of memory in the factorisation".into()))?;
        sym.factorize_numeric_llt(
            &mut values,
            a.as_ref(),
            Side::Upper,
            Default::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|_| EigenError::NotPositiveDefinite { shift })?;
        Ok(Self { symbolic, values, mem: MemBuffer::new(faer::dyn_stack::StackReq::empty()), cols: 0 })
    }

    /// rhs ← (K − σM)⁻¹ rhs.
    ///
    /// Sequential: faer's parallel triangular solve was 2–3× slower on 2 cores (its tasks
    /// are supernodes, too small to split), and so was splitting the block's columns over
    /// two threads (they contend for the factor's memory traffic, and rayon's idle workers
    /// spin against the main thread).
    pub(super) fn solve_in_place(&mut self, rhs: MatMut<'_, f64>) -> Result<(), EigenError> {
        let sym = &self.symbolic.inner;
        if rhs.ncols() > self.cols {
            self.mem = MemBuffer::try_new(sym.solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq))
                .map_err(|_| EigenError::Faer("out of memory in the triangular solves".into()))?;
            self.cols = rhs.ncols();
        }
        LltRef::new(sym, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    /// A spring chain k = 1 (fixed at one end, n DOFs: tridiagonal 2, −1; last diagonal 1)
    /// with unit lumped masses, on a pattern padded with explicit zeros in every upper entry
    /// of the first three columns, as the assembly's node blocks leave them.
    fn chain(n: usize) -> SystemMatrices {
        let mut kt = Vec::new();
        let mut mt = Vec::new();
        for j in 0..n {
            for i in 0..=j {
                let k = if i == j {
                    if j + 1 == n { 1.0 } else { 2.0 }
                } else if i + 1 == j {
                    -1.0
                } else if j < 3 {
                    0.0
                } else {
                    continue;
                };
                kt.push(Triplet::new(i, j, k));
                mt.push(Triplet::new(i, j, if i == j { 1.0 } else { 0.0 }));
            }
        }
        SystemMatrices {
            k: SparseColMat::try_new_from_triplets(n, n, &kt).unwrap(),
            m: SparseColMat::try_new_from_triplets(n, n, &mt).unwrap(),
        }
    }

    #[test]
    fn compressed_factor_solves_the_chain_and_counts_its_inertia() {
        let n = 40;
        let sys = chain(n);
        let symbolic = Symbolic::new(&sys).unwrap();
        // the explicit zeros are gone: n diagonal + (n − 1) off-diagonal entries
        assert_eq!(symbolic.pattern.row_idx().len(), 2 * n - 1);
        // a tridiagonal matrix in its natural order has no fill: L has 2n − 1 entries
        // (simplicial storage; supernodal blocks could only be larger)
        assert!(symbolic.len_val() >= 2 * n - 1);
        // K x = e_n: the chain's flexibility, x_i = i + 1 (exact in floating point up to
        // rounding of an O(n) recurrence, hence 1e-12 relative)
        let mut f = Factor::new(&sys, &symbolic, 0.0).unwrap();
        let mut rhs = faer::Mat::<f64>::zeros(n, 1);
        rhs[(n - 1, 0)] = 1.0;
        f.solve_in_place(rhs.as_mut()).unwrap();
        for i in 0..n {
            assert!((rhs[(i, 0)] - (i + 1) as f64).abs() < 1e-12 * n as f64, "x[{i}] = {}", rhs[(i, 0)]);
        }
        // eigenvalues λ_j = 4 sin²((2j − 1)π / (2(2n + 1))); below τ between λ_3 and λ_4
        // there are exactly three (shared symbolic analysis, LDLᵀ of K − τM)
        let lam = |j: usize| {
            4.0 * (((2 * j - 1) as f64 * std::f64::consts::PI) / (2.0 * (2 * n + 1) as f64)).sin().powi(2)
        };
        let tau = 0.5 * (lam(3) + lam(4));
        assert_eq!(super::super::sturm::count_below(&sys, &symbolic, tau).unwrap(), Some(3));
        // a shift above λ_1 makes K − σM indefinite: the LLᵀ reports it
        assert!(matches!(
            Factor::new(&sys, &symbolic, 2.0 * lam(1)),
            Err(EigenError::NotPositiveDefinite { .. })
        ));
    }
}
