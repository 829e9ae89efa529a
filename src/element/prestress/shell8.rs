//! The membrane stress stiffness of the quadratic shells S8, S8R and S6 (issue #19), as for
//! S4/S4R/S3: the membrane stress resultants N_αβ (N/m) of the static state at the points of
//! the element's own in-plane stiffness rule (S8 3 × 3, S8R 2 × 2, S6 the interior 3-point
//! rule, as `shell::quad8` and `shell::tri6` integrate K), and
//!
//! K_σ,ai,bj = δ_ij ∫ Σ_αβ N_αβ ∂N_a/∂s_α ∂N_b/∂s_β dA
//!
//! on the three translations of the nodes (the rotations do not enter), s_α the arc lengths
//! along the lamina frame's e₁, e₂ on the mid-surface.
//!
//! The resultants: with the nodes on the mid-surface (no `*SHELL SECTION, OFFSET`: an offset
//! shell the static state strains is refused, as S4), the degenerated-solid shell's
//! mid-surface displacement is Σ N_a u_a (the director terms vanish at ζ = 0), and its
//! in-plane strains there are those of that field along the surface (e₁, e₂ tangent, so the
//! ζ column of the inverse Jacobian does not enter). N = h C ε_mid with the plane-stress C:
//! the 2-point thickness rule of the element gives the same resultant for a flat element
//! (the strain is linear in ζ) and differs by O(h/R) on a curved one. The lamina frame at
//! each point is e₃ = x_ξ × x_η / |·|, e₁ = x_ξ / |x_ξ|, e₂ = e₃ × e₁ (the shells' own
//! convention; the resultants are reported in it).
//!
//! The shape functions are the serendipity quadrilateral and the quadratic triangle of
//! `solid::faces` (same node order and natural coordinates as S8 and S6).

use nalgebra::{DMatrix, Matrix2, Vector3};

use crate::element::shell::ShellMaterial;
use crate::element::solid::faces::FaceShape;
use crate::model::ElementType;

const G2: f64 = 0.577_350_269_189_625_8; // 1/√3
const G3: f64 = 0.774_596_669_241_483_4; // √(3/5)

/// An in-plane quadrature rule: (ξ, η, weight).
type Rule = Vec<(f64, f64, f64)>;

/// The in-plane stiffness rule of each type and its shape.
fn rule(kind: ElementType) -> Option<(FaceShape, Rule)> {
    match kind {
        ElementType::S8R => {
            Some((FaceShape::Quad8, vec![(-G2, -G2, 1.0), (G2, -G2, 1.0), (G2, G2, 1.0), (-G2, G2, 1.0)]))
        }
        ElementType::S8 => {
            let p = [(-G3, 5.0 / 9.0), (0.0, 8.0 / 9.0), (G3, 5.0 / 9.0)];
            Some((
                FaceShape::Quad8,
                (0..9).map(|k| (p[k % 3].0, p[k / 3].0, p[k % 3].1 * p[k / 3].1)).collect(),
            ))
        }
        ElementType::S6 => {
            let (a, b, w) = (1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0);
            Some((FaceShape::Tri6, vec![(a, a, w), (b, a, w), (a, b, w)]))
        }
        _ => None,
    }
}

/// At one point: dA weight (w |x_ξ × x_η|), the lamina frame (e₁, e₂) and ∂N_a/∂s_α.
struct Point {
    weight: f64,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    g: Vec<[f64; 2]>,
}

fn points(kind: ElementType, xyz: &[[f64; 3]]) -> Result<Vec<Point>, String> {
    let Some((shape, rule)) = rule(kind) else {
        return Err(format!("{} is not a quadratic shell", kind.name()));
    };
    let n = shape.node_count();
    if xyz.len() != n {
        return Err(format!("{} takes {n} nodes, got {}", kind.name(), xyz.len()));
    }
    let h = xyz
        .iter()
        .flat_map(|p| xyz.iter().map(move |q| (Vector3::from(*p) - Vector3::from(*q)).norm()))
        .fold(0.0, f64::max);
    rule.iter()
        .enumerate()
        .map(|(k, &(xi, eta, w))| {
            let s = shape.eval(xi, eta);
            let mut dx = [Vector3::zeros(); 2];
            for a in 0..n {
                for (d, v) in dx.iter_mut().enumerate() {
                    *v += s.dn[a][d] * Vector3::from(xyz[a]);
                }
            }
            let normal = dx[0].cross(&dx[1]);
            let area = normal.norm();
            // written to catch NaN too
            if area.partial_cmp(&(1e-12 * h * h)) != Some(std::cmp::Ordering::Greater) {
                return Err(format!(
                    "the surface is degenerate at its integration point {} of {}",
                    k + 1,
                    rule.len()
                ));
            }
            let e3 = normal / area;
            let e1 = dx[0].normalize();
            let e2 = e3.cross(&e1);
            // (ds₁, ds₂) = J (dξ, dη); ∂N/∂s = J⁻ᵀ ∂N/∂ξ
            let j = Matrix2::new(e1.dot(&dx[0]), e1.dot(&dx[1]), e2.dot(&dx[0]), e2.dot(&dx[1]));
            let inv_t = j
                .try_inverse()
                .ok_or_else(|| format!("the surface is degenerate at its integration point {}", k + 1))?
                .transpose();
            let g = (0..n)
                .map(|a| {
                    let v = inv_t * nalgebra::Vector2::new(s.dn[a][0], s.dn[a][1]);
                    [v[0], v[1]]
                })
                .collect();
            Ok(Point { weight: w * area, e1, e2, g })
        })
        .collect()
}

/// The membrane resultants (Nxx, Nyy, Nxy) (N/m, lamina frame of each point) of an S8, S8R
/// or S6 of thickness `h` at the points of its stiffness rule, from its 6n global DOFs `u`
/// (m, rad; only the translations enter).
pub fn membrane_resultants(
    kind: ElementType,
    xyz: &[[f64; 3]],
    h: f64,
    mat: &ShellMaterial,
    u: &[f64],
) -> Result<Vec<[f64; 3]>, String> {
    let pts = points(kind, xyz)?;
    if u.len() != 6 * xyz.len() {
        return Err(format!("static state of {} DOFs for {} nodes", u.len(), xyz.len()));
    }
    let c = mat.young / (1.0 - mat.poisson * mat.poisson);
    Ok(pts
        .iter()
        .map(|p| {
            // ∂u/∂s_α of the mid-surface translation field
            let mut du = [Vector3::zeros(); 2];
            for (a, ga) in p.g.iter().enumerate() {
                let ua = Vector3::new(u[6 * a], u[6 * a + 1], u[6 * a + 2]);
                du[0] += ga[0] * ua;
                du[1] += ga[1] * ua;
            }
            let (e11, e22) = (p.e1.dot(&du[0]), p.e2.dot(&du[1]));
            let g12 = p.e1.dot(&du[1]) + p.e2.dot(&du[0]);
            let nu = mat.poisson;
            [h * c * (e11 + nu * e22), h * c * (nu * e11 + e22), h * c * 0.5 * (1.0 - nu) * g12]
        })
        .collect())
}

/// The membrane stress stiffness (6n × 6n, global, translations only) of an S8, S8R or S6
/// carrying the resultants `res` of [`membrane_resultants`].
pub fn geometric(kind: ElementType, xyz: &[[f64; 3]], res: &[[f64; 3]]) -> Result<DMatrix<f64>, String> {
    let pts = points(kind, xyz)?;
    let n = xyz.len();
    let mut k = DMatrix::zeros(6 * n, 6 * n);
    for (p, r) in pts.iter().zip(res) {
        let [nxx, nyy, nxy] = *r;
        for (b, gb) in p.g.iter().enumerate() {
            let sb = [nxx * gb[0] + nxy * gb[1], nxy * gb[0] + nyy * gb[1]];
            for (a, ga) in p.g.iter().enumerate() {
                let v = p.weight * (ga[0] * sb[0] + ga[1] * sb[1]);
                for d in 0..3 {
                    k[(6 * a + d, 6 * b + d)] += v;
                }
            }
        }
    }
    Ok(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    const STEEL: ShellMaterial = ShellMaterial { young: 210e9, poisson: 0.3, density: 7850.0 };

    /// An inclined, distorted flat element of each type (midside nodes at the edge middles).
    fn element(kind: ElementType) -> Vec<[f64; 3]> {
        let shape = if kind == ElementType::S6 { FaceShape::Tri6 } else { FaceShape::Quad8 };
        let corners: Vec<[f64; 2]> = if kind == ElementType::S6 {
            vec![[0.0, 0.0], [1.2, 0.1], [0.3, 0.9]]
        } else {
            vec![[0.0, 0.0], [1.1, 0.1], [1.3, 0.9], [-0.1, 1.0]]
        };
        let nc = corners.len();
        let mut pts2: Vec<[f64; 2]> = corners.clone();
        for k in 0..nc {
            let (a, b) = (corners[k], corners[(k + 1) % nc]);
            pts2.push([f64::midpoint(a[0], b[0]), f64::midpoint(a[1], b[1])]);
        }
        assert_eq!(pts2.len(), shape.node_count());
        // the plane through the origin spanned by (1, 0, 0.3) and (0, 0.8, 0.6)
        pts2.iter().map(|p| [p[0], 0.8 * p[1], 0.3 * p[0] + 0.6 * p[1]]).collect()
    }

    /// A homogeneous in-plane strain (u = A x with A mapping the plane into itself) gives the
    /// same resultants at every point, and h C ε in the frame; uᵀK_σu of a field linear in x
    /// is A-independent of the rule: ∫ N : (∇u)ᵀ∇u dA exactly.
    #[test]
    fn a_homogeneous_membrane_state_gives_its_resultants_and_the_exact_energy() {
        for kind in [ElementType::S8R, ElementType::S8, ElementType::S6] {
            let xyz = element(kind);
            let t1 = Vector3::new(1.0, 0.0, 0.3).normalize();
            let nrm = Vector3::new(1.0, 0.0, 0.3).cross(&Vector3::new(0.0, 0.8, 0.6)).normalize();
            let t2 = nrm.cross(&t1);
            // uniaxial strain ε along t1: u = ε (t1·x) t1
            let eps = 1e-4;
            let u: Vec<f64> = xyz
                .iter()
                .flat_map(|p| {
                    let v = eps * t1.dot(&Vector3::from(*p)) * t1;
                    [v[0], v[1], v[2], 0.0, 0.0, 0.0]
                })
                .collect();
            let h = 0.01;
            let res = membrane_resultants(kind, &xyz, h, &STEEL, &u).expect("resultants");
            let c = STEEL.young / (1.0 - 0.09);
            for (p, r) in points(kind, &xyz).expect("points").iter().zip(&res) {
                // N = h C ε with ε = eps t1 t1ᵀ written in the point's frame
                let (a, b) = (p.e1.dot(&t1), p.e2.dot(&t1));
                let (e11, e22, g12) = (eps * a * a, eps * b * b, 2.0 * eps * a * b);
                let want = [h * c * (e11 + 0.3 * e22), h * c * (0.3 * e11 + e22), h * c * 0.35 * g12];
                for k in 0..3 {
                    assert!((r[k] - want[k]).abs() <= 1e-9 * h * c * eps, "{kind:?}: {r:?} vs {want:?}");
                }
            }
            // energy of the out-of-plane linear field w = (t2·x) nrm under that state:
            // ∫ N_αβ ∂w/∂s_α · ∂w/∂s_β dA = N(t2, t2) · area
            let k = geometric(kind, &xyz, &res).expect("K_σ");
            let v = nalgebra::DVector::from_iterator(
                6 * xyz.len(),
                xyz.iter().flat_map(|p| {
                    let w = t2.dot(&Vector3::from(*p)) * nrm;
                    [w[0], w[1], w[2], 0.0, 0.0, 0.0]
                }),
            );
            let area: f64 = points(kind, &xyz).expect("points").iter().map(|p| p.weight).sum();
            // N along t2 (plane stress, uniaxial strain along t1): h C ν ε
            let want = h * c * 0.3 * eps * area;
            let got = (v.transpose() * &k * &v)[0];
            assert!((got - want).abs() <= 1e-9 * want.abs(), "{kind:?}: {got} vs {want}");
        }
    }
}
