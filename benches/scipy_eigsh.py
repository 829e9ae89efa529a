"""Reference timing: scipy.sparse.linalg.eigsh in shift-invert mode on deckspec's K and M.

Usage: python3 scipy_eigsh.py DIR NMODES SIGMA [RUNS]  (DIR holds K.mtx and M.mtx)
Prints one JSON line: the median time of eigsh alone over RUNS runs (default 3;
factorisation included, file reading not), every run's time, and the lowest frequencies
in Hz. The median, like deckspec's side of the ratio, keeps one slow moment of a shared
machine from deciding it.
"""
import json
import sys
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg as sla

d, k, sigma = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
runs = int(sys.argv[4]) if len(sys.argv) > 4 else 3
K = scipy.io.mmread(f"{d}/K.mtx").tocsc()
M = scipy.io.mmread(f"{d}/M.mtx").tocsc()
times = []
for _ in range(max(runs, 1)):
    t0 = time.perf_counter()
    vals, vecs = sla.eigsh(K, k=k, M=M, sigma=sigma, which="LM")
    times.append(time.perf_counter() - t0)
t = float(np.median(times))
order = np.argsort(vals)
f = np.sqrt(np.maximum(vals[order], 0.0)) / (2 * np.pi)
# relative residuals ||K phi - lambda M phi|| / ||K phi||, as deckspec reports them (mmread
# expands the symmetric files to full matrices)
Kf, Mf = K, M
res = []
for j in order:
    x = vecs[:, j]
    kx, mx = Kf @ x, Mf @ x
    res.append(float(np.linalg.norm(kx - vals[j] * mx) / max(np.linalg.norm(kx), abs(vals[j]) * np.linalg.norm(mx))))
print(json.dumps({"seconds": t, "runs_s": times, "frequencies_hz": f.tolist(), "max_residual": max(res)}))
