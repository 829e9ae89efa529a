"""Timoshenko cantilever frequencies (Hz) for boxprofile and simplebeampipe3
(tests/verification/calculix_solid_decks.rs), by a converged finite-element solution
independent of deckspec: 2-node elements with linear w and theta, one-point (reduced) shear
integration, consistent translational (rho A) and rotary (rho I) mass; 4000 and 8000
elements and the Richardson extrapolation of their O(h^2) error (the two differ by < 3.3e-7).
Shear areas as deckspec's sections give them (BOX: the walls parallel to the shear; PIPE:
Cowper's hollow circle). Also the Saint-Venant torsion closed forms f = sqrt(G J / (rho Ip)) / (4 L).

Run: python3 tests/data/oracles/timoshenko_cantilever.py   (numpy, scipy 1.17)
Output:
  box bending along n2 (I11): [ 33.25784476 200.09738979 528.53172879]
  box bending along n1 (I22): [ 43.32311147 258.3134765  674.95184093]
  box torsion, Bredt J: 388.84141703239385
  box torsion, warping w = k x y only: 447.0653183156412
  pipe bending: [ 14882.02458252  92846.80131384 258123.89545875]
"""
import math

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla


def freqs(E, G, rho, A, I, kA, L, n, k=3):
    h = L / n
    N = 2 * (n + 1)
    rows, cols, kv, mv = [], [], [], []
    Kb = E * I / h * np.array([[0, 0, 0, 0], [0, 1, 0, -1], [0, 0, 0, 0], [0, -1, 0, 1]], float)
    B = np.array([-1 / h, -0.5, 1 / h, -0.5])  # gamma = w' - theta at the midpoint
    K = Kb + kA * G * h * np.outer(B, B)
    M = np.zeros((4, 4))
    M[np.ix_([0, 2], [0, 2])] = rho * A * h / 6 * np.array([[2, 1], [1, 2]])
    M[np.ix_([1, 3], [1, 3])] = rho * I * h / 6 * np.array([[2, 1], [1, 2]])
    for e in range(n):
        d = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]  # w1, th1, w2, th2
        for a in range(4):
            for b in range(4):
                rows.append(d[a])
                cols.append(d[b])
                kv.append(K[a, b])
                mv.append(M[a, b])
    Kg = sp.csc_matrix((kv, (rows, cols)), shape=(N, N))
    Mg = sp.csc_matrix((mv, (rows, cols)), shape=(N, N))
    free = np.arange(2, N)  # clamped at node 0
    w2 = sla.eigsh(Kg[free][:, free], k=k, M=Mg[free][:, free], sigma=0, which="LM", return_eigenvectors=False)
    return np.sort(np.sqrt(w2)) / (2 * math.pi)


def converged(*a):
    f1, f2 = freqs(*a, n=4000), freqs(*a, n=8000)
    return f2 + (f2 - f1) / 3


nu = 0.3
# boxprofile: BOX 70 x 50 mm, walls 3 mm, L = 1000 mm, E = 70000 MPa, rho = 7.85e-9 t/mm^3
E, rho, L, a, b, t = 70000.0, 7.85e-9, 1000.0, 70.0, 50.0, 3.0
G = E / (2 * (1 + nu))
A = a * b - (a - 2 * t) * (b - 2 * t)
I11 = (a * b**3 - (a - 2 * t) * (b - 2 * t) ** 3) / 12
I22 = (b * a**3 - (b - 2 * t) * (a - 2 * t) ** 3) / 12
print("box bending along n2 (I11):", converged(E, G, rho, A, I11, 2 * t * (b - 2 * t), L))
print("box bending along n1 (I22):", converged(E, G, rho, A, I22, 2 * t * (a - 2 * t), L))
am, bm = a - t, b - t
J = 4 * (am * bm) ** 2 / (2 * bm / t + 2 * am / t) + (2 * bm + 2 * am) * t**3 / 3
Ip = I11 + I22
print("box torsion, Bredt J:", math.sqrt(G * J / (rho * Ip)) / (4 * L))
Jq = 4 * I11 * I22 / (I11 + I22)
print("box torsion, warping w = k x y only:", math.sqrt(G * Jq / (rho * Ip)) / (4 * L))
# simplebeampipe3: PIPE r = 0.11, t = 0.01, L = 10, E = 1e7, rho = 7.8e-9
E, rho, L, r, t = 1e7, 7.8e-9, 10.0, 0.11, 0.01
G = E / (2 * (1 + nu))
ri = r - t
A, I, m = math.pi * (r * r - ri * ri), math.pi * (r**4 - ri**4) / 4, ri / r
kappa = 6 * (1 + nu) * (1 + m * m) ** 2 / ((7 + 6 * nu) * (1 + m * m) ** 2 + (20 + 12 * nu) * m * m)
print("pipe bending:", converged(E, G, rho, A, I, kappa * A, L))
