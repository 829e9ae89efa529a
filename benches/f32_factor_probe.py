"""Issue #21 lever 2 probe: how accurate a single-precision factor of K - sigma*M is for the
Lanczos block solves (scipy's SuperLU in float32 against float64, symmetric mode, no pivoting).

Usage: python3 f32_factor_probe.py DIR SIGMA
DIR holds deckspec's K.mtx and M.mtx (`deckspec modes MODEL.inp --export-mtx DIR`); SIGMA is
deckspec's shift (-1 for the b570 crane). Prints the relative M-norm error of one f32 solve of
M*v (4 random columns), after one f64 iterative-refinement step, and on the lowest mode.
Numbers for b570 in assets/manual/solver.md."""
import sys

import numpy as np
import scipy.io
import scipy.sparse.linalg as sla
d, sigma = sys.argv[1], float(sys.argv[2])
K = scipy.io.mmread(f"{d}/K.mtx").tocsc(); M = scipy.io.mmread(f"{d}/M.mtx").tocsc()
A = (K - sigma * M).tocsc()
opts = dict(permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options=dict(SymmetricMode=True))
f64 = sla.splu(A, **opts)
f32 = sla.splu(A.astype(np.float32), **opts)
rng = np.random.default_rng(1)
n = A.shape[0]
V = rng.standard_normal((n, 4))
B = M @ V
X = f64.solve(B)
X32 = f32.solve(B.astype(np.float32)).astype(np.float64)
mn = lambda Y: np.sqrt(np.einsum("ij,ij->j", Y, M @ Y))
print("diag ratio K/M max/min:", *(lambda r: (r.max(), r.min()))((K.diagonal() / np.where(M.diagonal() > 0, M.diagonal(), np.nan))[M.diagonal() > 0]))
print("relative M-norm error of one f32 solve (4 columns):", mn(X32 - X) / mn(X))
# the same after one step of iterative refinement in f64 (residual in f64, correction with the f32 factor)
R = B - A @ X32
X32r = X32 + f32.solve(R.astype(np.float32)).astype(np.float64)
print("after one f64 refinement step:", mn(X32r - X) / mn(X))
# on a converged low mode: x = phi_1 direction, via a few f64 inverse iterations
Y = X[:, :1]
for _ in range(30):
    Y = f64.solve(M @ Y); Y /= mn(Y)
Z64 = f64.solve(M @ Y); Z32 = f32.solve((M @ Y).astype(np.float32)).astype(np.float64)
print("relative M-norm error of an f32 solve on the lowest mode:", mn(Z32 - Z64) / mn(Z64))
