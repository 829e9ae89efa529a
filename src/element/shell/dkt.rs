//! Bending of the Discrete Kirchhoff Triangle (DKT; Batoz, Bathe and Ho 1980, "A study of
//! three-node triangular plate bending elements", IJNME 15, 1771–1812; explicit form of
//! Batoz 1982).
//!
//! The normal's rotations β_x, β_y are quadratic over the triangle, with the Kirchhoff
//! constraint (no transverse shear) imposed at the corners and, along each edge, at its
//! midpoint, and the normal rotation linear along each edge. Nodal DOFs per corner are
//! (w, θx, θy) with θx = ∂w/∂y and θy = −∂w/∂x, i.e. β_x = θy and β_y = −θx: the local
//! rotation components of the shell. The curvatures κ = (β_x,x, β_y,y, β_x,y + β_y,x) are
//! linear; a 3-point rule integrates the stiffness exactly. DKT passes the constant-
//! curvature patch test on any triangle and, having no shear energy, cannot lock.

use nalgebra::SMatrix;

/// The curvature operator B (3 × 9, rows κx, κy, κxy; columns (w, θx, θy) of corners 1–3) at
/// the area coordinates (ξ, η) = (L2, L3) of the triangle with corners `p` (local x, y).
pub(super) fn curvature(p: &[[f64; 2]; 3], xi: f64, eta: f64) -> SMatrix<f64, 3, 9> {
    let d = |i: usize, j: usize| (p[i][0] - p[j][0], p[i][1] - p[j][1]);
    // edges k = 4, 5, 6 (index 0, 1, 2) are the sides 23, 31, 12
    let edges = [d(1, 2), d(2, 0), d(0, 1)];
    let (mut pk, mut qk, mut tk, mut rk) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for (k, &(x, y)) in edges.iter().enumerate() {
        let l2 = x * x + y * y;
        pk[k] = -6.0 * x / l2;
        qk[k] = 3.0 * x * y / l2;
        tk[k] = -6.0 * y / l2;
        rk[k] = 3.0 * y * y / l2;
    }
    let [p4, p5, p6] = pk;
    let [q4, q5, q6] = qk;
    let [t4, t5, t6] = tk;
    let [r4, r5, r6] = rk;
    let (a, b) = (1.0 - 2.0 * xi, 1.0 - 2.0 * eta);
    let hx_xi = [
        p6 * a + (p5 - p6) * eta,
        q6 * a - (q5 + q6) * eta,
        -4.0 + 6.0 * (xi + eta) + r6 * a - eta * (r5 + r6),
        -p6 * a + eta * (p4 + p6),
        q6 * a - eta * (q6 - q4),
        -2.0 + 6.0 * xi + r6 * a + eta * (r4 - r6),
        -eta * (p5 + p4),
        eta * (q4 - q5),
        -eta * (r5 - r4),
    ];
    let hy_xi = [
        t6 * a + eta * (t5 - t6),
        1.0 + r6 * a - eta * (r5 + r6),
        -q6 * a + eta * (q5 + q6),
        -t6 * a + eta * (t4 + t6),
        -1.0 + r6 * a + eta * (r4 - r6),
        -q6 * a - eta * (q4 - q6),
        -eta * (t5 + t4),
        eta * (r4 - r5),
        -eta * (q4 - q5),
    ];
    let hx_eta = [
        -p5 * b - xi * (p6 - p5),
        q5 * b - xi * (q5 + q6),
        -4.0 + 6.0 * (xi + eta) + r5 * b - xi * (r5 + r6),
        xi * (p4 + p6),
        xi * (q4 - q6),
        -xi * (r6 - r4),
        p5 * b - xi * (p4 + p5),
        q5 * b + xi * (q4 - q5),
        -2.0 + 6.0 * eta + r5 * b + xi * (r4 - r5),
    ];
    let hy_eta = [
        -t5 * b - xi * (t6 - t5),
        1.0 + r5 * b - xi * (r5 + r6),
        -q5 * b + xi * (q5 + q6),
        xi * (t4 + t6),
        xi * (r4 - r6),
        -xi * (q4 - q6),
        t5 * b - xi * (t4 + t5),
        -1.0 + r5 * b + xi * (r4 - r5),
        -q5 * b - xi * (q4 - q5),
    ];
    let (x31, y31) = d(2, 0);
    let (x12, y12) = d(0, 1);
    let two_area = x31 * y12 - x12 * y31;
    let mut bm = SMatrix::<f64, 3, 9>::zeros();
    for c in 0..9 {
        bm[(0, c)] = (y31 * hx_xi[c] + y12 * hx_eta[c]) / two_area;
        bm[(1, c)] = (-x31 * hy_xi[c] - x12 * hy_eta[c]) / two_area;
        bm[(2, c)] = (-x31 * hx_xi[c] - x12 * hx_eta[c] + y31 * hy_xi[c] + y12 * hy_eta[c]) / two_area;
    }
    bm
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nodal (w, θx, θy) of w(x, y) with gradient g(x, y): θx = w,y, θy = −w,x.
    fn nodal(p: &[[f64; 2]; 3], w: impl Fn(f64, f64) -> (f64, f64, f64)) -> SMatrix<f64, 9, 1> {
        let mut u = SMatrix::<f64, 9, 1>::zeros();
        for (i, q) in p.iter().enumerate() {
            let (v, wx, wy) = w(q[0], q[1]);
            u[3 * i] = v;
            u[3 * i + 1] = wy;
            u[3 * i + 2] = -wx;
        }
        u
    }

    #[test]
    fn reproduces_rigid_motions_and_constant_curvatures_on_a_distorted_triangle() {
        // Kirchhoff curvatures of w: κ = (−w,xx, −w,yy, −2w,xy). A quadratic w is reproduced
        // exactly at every point (the patch test), a linear one gives none; 1e-12 is rounding
        // of O(10) coefficients.
        let p = [[0.3, -0.2], [2.1, 0.4], [0.9, 1.7]];
        type Field = fn(f64, f64) -> (f64, f64, f64);
        let cases: [(Field, [f64; 3]); 4] = [
            (|x, y| (1.0 + 2.0 * x - 3.0 * y, 2.0, -3.0), [0.0, 0.0, 0.0]),
            (|x, _| (0.5 * x * x, x, 0.0), [-1.0, 0.0, 0.0]),
            (|_, y| (0.5 * y * y, 0.0, y), [0.0, -1.0, 0.0]),
            (|x, y| (x * y, y, x), [0.0, 0.0, -2.0]),
        ];
        for (w, want) in cases {
            let u = nodal(&p, w);
            for (xi, eta) in [(1.0 / 6.0, 1.0 / 6.0), (2.0 / 3.0, 1.0 / 6.0), (0.2, 0.7), (0.0, 0.0)] {
                let k = curvature(&p, xi, eta) * u;
                for r in 0..3 {
                    assert!((k[r] - want[r]).abs() < 1e-12, "κ{r} at ({xi}, {eta}): {} vs {}", k[r], want[r]);
                }
            }
        }
    }
}
