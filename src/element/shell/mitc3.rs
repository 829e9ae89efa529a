//! MITC3 flat triangle (Lee & Bathe 2004) in its local frame: constant-strain membrane,
//! linear Reissner–Mindlin bending with the MITC3 assumed transverse shear field, drilling
//! penalty and consistent mass (3-point rule, exact for the quadratic integrands).
//!
//! Natural coordinates r, s (N1 = 1 − r − s, N2 = r, N3 = s). Covariant shear strains
//! e_r = w,r + β·x,r and e_s = w,s + β·x,s (β = (θy, −θx)) are tied at the edge midpoints:
//! e_r at (½, 0), e_s at (0, ½) and the tangential e_q = e_s − e_r at (½, ½). The assumed
//! field ẽ_r = e_r⁽¹⁾ + c s, ẽ_s = e_s⁽²⁾ − c r with c = (e_s⁽²⁾ − e_r⁽¹⁾) − (e_s⁽³⁾ − e_r⁽³⁾)
//! reproduces the tangential shear of each edge (constant along it), which is what removes
//! shear locking while keeping the element's behaviour independent of node numbering.

use nalgebra::{DMatrix, Matrix2, SMatrix, SVector};

use super::frame::LocalFrame;
use super::{DRILL_ALPHA, SHEAR_FACTOR, ShellMaterial, fill_node_b, plane_stress};

type Row18 = SVector<f64, 18>;

/// Interior 3-point rule on the reference triangle (degree 2), weights sum to ½.
const PTS: [(f64, f64); 3] = [(1.0 / 6.0, 1.0 / 6.0), (2.0 / 3.0, 1.0 / 6.0), (1.0 / 6.0, 2.0 / 3.0)];

fn shape(r: f64, s: f64) -> [f64; 3] {
    [1.0 - r - s, r, s]
}

/// Covariant shear along r (or s) at (r, s) as a row over the 18 local DOFs.
fn covariant_shear(j: &Matrix2<f64>, r: f64, s: f64, along_r: bool) -> Row18 {
    let n = shape(r, s);
    let (dn, xa, ya) = if along_r {
        ([-1.0, 1.0, 0.0], j[(0, 0)], j[(0, 1)])
    } else {
        ([-1.0, 0.0, 1.0], j[(1, 0)], j[(1, 1)])
    };
    let mut row = Row18::zeros();
    for i in 0..3 {
        row[6 * i + 2] = dn[i];
        row[6 * i + 3] = -n[i] * ya;
        row[6 * i + 4] = n[i] * xa;
    }
    row
}

/// Local stiffness and mass (18 × 18). The frame guarantees a positive area.
pub(super) fn local_matrices(
    frame: &LocalFrame,
    h: f64,
    mat: &ShellMaterial,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let p = &frame.xy;
    let j = Matrix2::new(p[1][0] - p[0][0], p[1][1] - p[0][1], p[2][0] - p[0][0], p[2][1] - p[0][1]);
    let det = j.determinant(); // = 2·area > 0 (counter-clockwise about the frame normal)
    let jinv = Matrix2::new(j[(1, 1)], -j[(0, 1)], -j[(1, 0)], j[(0, 0)]) / det;
    let dnr = [-1.0, 1.0, 0.0];
    let dns = [-1.0, 0.0, 1.0];
    let mut dx = [0.0; 3];
    let mut dy = [0.0; 3];
    for i in 0..3 {
        dx[i] = jinv[(0, 0)] * dnr[i] + jinv[(0, 1)] * dns[i];
        dy[i] = jinv[(1, 0)] * dnr[i] + jinv[(1, 1)] * dns[i];
    }
    let dm = plane_stress(h, mat);
    let db = plane_stress(h * h * h / 12.0, mat);
    let gmod = mat.shear_modulus();
    let ds = SHEAR_FACTOR * gmod * h;
    let kd = DRILL_ALPHA * gmod * h;
    let rho_h = mat.density * h;
    let rho_i = mat.density * h * h * h / 12.0;
    let area = 0.5 * det;

    let mut bm = SMatrix::<f64, 3, 18>::zeros();
    let mut bb = SMatrix::<f64, 3, 18>::zeros();
    for i in 0..3 {
        let o = 6 * i;
        bm[(0, o)] = dx[i];
        bm[(1, o + 1)] = dy[i];
        bm[(2, o)] = dy[i];
        bm[(2, o + 1)] = dx[i];
        bb[(0, o + 4)] = dx[i];
        bb[(1, o + 3)] = -dy[i];
        bb[(2, o + 4)] = dy[i];
        bb[(2, o + 3)] = -dx[i];
    }
    let mut k = area * (bm.transpose() * dm * bm + bb.transpose() * db * bb);

    // Tying points.
    let er1 = covariant_shear(&j, 0.5, 0.0, true);
    let es2 = covariant_shear(&j, 0.0, 0.5, false);
    let eq3 = covariant_shear(&j, 0.5, 0.5, false) - covariant_shear(&j, 0.5, 0.5, true);
    let c = (es2 - er1) - eq3;

    let mut m = SMatrix::<f64, 18, 18>::zeros();
    let w = det / 6.0; // quadrature weight × det J
    for (r, s) in PTS {
        let n = shape(r, s);
        let er = er1 + s * c;
        let es = es2 - r * c;
        let mut bs = SMatrix::<f64, 2, 18>::zeros();
        for col in 0..18 {
            bs[(0, col)] = jinv[(0, 0)] * er[col] + jinv[(0, 1)] * es[col];
            bs[(1, col)] = jinv[(1, 0)] * er[col] + jinv[(1, 1)] * es[col];
        }
        let mut bd = SMatrix::<f64, 1, 18>::zeros();
        for i in 0..3 {
            bd[(0, 6 * i + 5)] = n[i];
            bd[(0, 6 * i)] = 0.5 * dy[i];
            bd[(0, 6 * i + 1)] = -0.5 * dx[i];
        }
        k += (w * ds) * (bs.transpose() * bs) + (w * kd) * (bd.transpose() * bd);
        for a in 0..3 {
            for b in 0..3 {
                let nn = w * n[a] * n[b];
                for d in 0..3 {
                    m[(6 * a + d, 6 * b + d)] += nn * rho_h;
                    m[(6 * a + 3 + d, 6 * b + 3 + d)] += nn * rho_i;
                }
            }
        }
    }
    (DMatrix::from_iterator(18, 18, k.iter().copied()), DMatrix::from_iterator(18, 18, m.iter().copied()))
}

/// Membrane strain and curvature operators (constant over the triangle), rows
/// (εx, εy, γxy) and (κx, κy, κxy) over the 18 local DOFs (for stress recovery).
pub(super) fn strain(frame: &LocalFrame) -> (SMatrix<f64, 3, 18>, SMatrix<f64, 3, 18>) {
    let p = &frame.xy;
    let j = Matrix2::new(p[1][0] - p[0][0], p[1][1] - p[0][1], p[2][0] - p[0][0], p[2][1] - p[0][1]);
    let det = j.determinant();
    let jinv = Matrix2::new(j[(1, 1)], -j[(0, 1)], -j[(1, 0)], j[(0, 0)]) / det;
    let dnr = [-1.0, 1.0, 0.0];
    let dns = [-1.0, 0.0, 1.0];
    let mut bm = SMatrix::<f64, 3, 18>::zeros();
    let mut bb = SMatrix::<f64, 3, 18>::zeros();
    for i in 0..3 {
        let dx = jinv[(0, 0)] * dnr[i] + jinv[(0, 1)] * dns[i];
        let dy = jinv[(1, 0)] * dnr[i] + jinv[(1, 1)] * dns[i];
        fill_node_b(&mut bm, &mut bb, i, dx, dy);
    }
    (bm, bb)
}
