//! The stress stiffness of the solids (issue #19): the Cauchy stress of the static state at
//! the integration points of each element's **stiffness rule**, and
//!
//! K_σ,ai,bj = δ_ij ∫ (∇N_a)ᵀ σ ∇N_b dV
//!
//! (the initial-stress matrix of the Green–Lagrange strain's quadratic part, e.g. Bathe,
//! *Finite Element Procedures*, §6.3.2; the same on all three displacement components),
//! integrated with that rule, so that K + K_σ has the element's own integration (a K_σ with
//! more points than K would stiffen or soften modes that K does not see, one with fewer could
//! leave zero-energy modes of K_σ that K has not either).
//!
//! The rules (as the element files give them for K): C3D4 1 point, C3D6 2, C3D8 2 × 2 × 2,
//! C3D10 4, C3D15 9, C3D20 3 × 3 × 3, C3D20R 2 × 2 × 2. Two have their own:
//! - **C3D8R** (uniform strain, Flanagan–Belytschko): its strain and stress are the volume
//!   means ε̄ = B̄u, σ̄ = D ε̄; K_σ = V (b̄_a · σ̄ b̄_b) I₃ with the mean derivatives b̄_a, the
//!   consistent linearisation of the uniform-strain element (one point). A 2 × 2 × 2 K_σ
//!   would give the hourglass modes a geometric stiffness that only the weak hourglass
//!   control (c = 0.0005 E) resists: a compressive stress above about 5e-4 E would make
//!   them spurious buckling modes. The one-point K_σ leaves them alone.
//! - **C3D8I** (incompatible modes): the stress at the 2 × 2 × 2 points is the element's, the
//!   trilinear field plus the incompatible modes recovered from their static condensation
//!   (α = −K_ii⁻¹ K_ic u, with Taylor's det J₀/det J factor as in `solid::c3d8i`), so a
//!   bending preload gives the bending stress that the element represents exactly; K_σ is
//!   formed on the 8 nodal shape functions only. The incompatible modes are internal and
//!   condensed from the elastic K; their geometric terms are left out, so that the
//!   condensation does not depend on the preload (CalculiX, which keeps the modes as three
//!   extra nodes, includes them: the difference is of the order of the bubble's share of a
//!   mode, small for a mesh that resolves the mode).

use nalgebra::{DMatrix, Matrix3};

use crate::element::solid::gauss::{self, Point};
use crate::element::solid::shape::{self, Shape};
use crate::element::solid::{
    Family, HEX, SolidError, SolidMaterial, TET, WEDGE, add_stiffness, check_coords, check_det,
    det_tolerance, global_derivatives, jacobian, stress_from_derivatives, validate,
};
use crate::model::ElementType;

/// Voigt stress (σxx, σyy, σzz, τxy, τxz, τyz) (Pa) as the symmetric tensor.
fn tensor(s: &[f64; 6]) -> Matrix3<f64> {
    Matrix3::new(s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2])
}

fn nodes<const N: usize>(kind: ElementType, xyz: &[[f64; 3]]) -> Result<&[[f64; 3]; N], SolidError> {
    xyz.try_into().map_err(|_| SolidError::NodeCount { kind: kind.name(), want: N, got: xyz.len() })
}

/// w_p det J_p and the global derivatives ∂N_a/∂x at one integration point.
type Weighted<const N: usize> = (f64, [[f64; 3]; N]);

/// w_p det J_p and the global derivatives at every point of `rule`, det J checked.
fn points<const N: usize>(
    xyz: &[[f64; 3]; N],
    shape: fn([f64; 3]) -> Shape<N>,
    rule: &[Point],
    family: &Family,
) -> Result<Vec<Weighted<N>>, SolidError> {
    let tol = det_tolerance(check_coords(xyz)?, family);
    rule.iter()
        .enumerate()
        .map(|(p, pt)| {
            let s = shape(pt.xi);
            let j = jacobian(xyz, &s.dn);
            let det = j.determinant();
            check_det(det, tol, "", p, rule, family)?;
            Ok((pt.weight * det, global_derivatives(&j, &s.dn)))
        })
        .collect()
}

/// σ = D B u at each derivative set.
fn stresses_at(gs: &[&[[f64; 3]]], mat: &SolidMaterial, u: &[f64]) -> Vec<[f64; 6]> {
    let u = nalgebra::DVector::from_column_slice(u);
    gs.iter()
        .map(|g| {
            let s = stress_from_derivatives(g, mat) * &u;
            std::array::from_fn(|r| s[r])
        })
        .collect()
}

/// K_σ += w (g_a · σ g_b) on every direction.
fn add_geometric(k: &mut DMatrix<f64>, g: &[[f64; 3]], w: f64, sigma: &Matrix3<f64>) {
    for (b, gb) in g.iter().enumerate() {
        let sb = sigma * nalgebra::Vector3::from(*gb);
        for (a, ga) in g.iter().enumerate() {
            let v = w * (ga[0] * sb[0] + ga[1] * sb[1] + ga[2] * sb[2]);
            for d in 0..3 {
                k[(3 * a + d, 3 * b + d)] += v;
            }
        }
    }
}

fn iso_stresses<const N: usize>(
    xyz: &[[f64; 3]; N],
    shape: fn([f64; 3]) -> Shape<N>,
    rule: &[Point],
    family: &Family,
    mat: &SolidMaterial,
    u: &[f64],
) -> Result<Vec<[f64; 6]>, SolidError> {
    let pts = points(xyz, shape, rule, family)?;
    let gs: Vec<&[[f64; 3]]> = pts.iter().map(|(_, g)| &g[..]).collect();
    Ok(stresses_at(&gs, mat, u))
}

fn iso_geometric<const N: usize>(
    xyz: &[[f64; 3]; N],
    shape: fn([f64; 3]) -> Shape<N>,
    rule: &[Point],
    family: &Family,
    stresses: &[[f64; 6]],
) -> Result<DMatrix<f64>, SolidError> {
    let pts = points(xyz, shape, rule, family)?;
    let mut k = DMatrix::zeros(3 * N, 3 * N);
    for ((w, g), s) in pts.iter().zip(stresses) {
        add_geometric(&mut k, g, *w, &tensor(s));
    }
    Ok(k)
}

/// C3D8I's derivative sets at the 2 × 2 × 2 points: the 8 nodal ones and the 3 incompatible
/// modes' (Taylor's form, as `solid::c3d8i`), with w det J.
fn incompatible_points(xyz: &[[f64; 3]; 8]) -> Result<Vec<Weighted<11>>, SolidError> {
    let pts = points(xyz, shape::hex8, &gauss::HEX2, &HEX)?;
    let j0 = jacobian(xyz, &shape::hex8([0.0; 3]).dn);
    let det0 = j0.determinant();
    let inv0 = j0.try_inverse().unwrap_or_else(Matrix3::zeros);
    Ok(pts
        .iter()
        .zip(gauss::HEX2.iter())
        .map(|((w, g), pt)| {
            let det = w / pt.weight;
            let mut all = [[0.0; 3]; 11];
            all[..8].copy_from_slice(g);
            for k in 0..3 {
                let f = det0 / det * (-2.0 * pt.xi[k]);
                all[8 + k] = [f * inv0[(k, 0)], f * inv0[(k, 1)], f * inv0[(k, 2)]];
            }
            (*w, all)
        })
        .collect())
}

/// C3D8I's stresses at its 2 × 2 × 2 points, the incompatible modes condensed.
fn c3d8i_stresses(xyz: &[[f64; 3]; 8], mat: &SolidMaterial, u: &[f64]) -> Result<Vec<[f64; 6]>, SolidError> {
    let pts = incompatible_points(xyz)?;
    let (lambda, mu) = mat.lame();
    let mut full = DMatrix::zeros(33, 33);
    for (w, all) in &pts {
        add_stiffness(full.as_mut_slice(), 33, all, *w, lambda, mu);
    }
    let kii = full.view((24, 24), (9, 9)).clone_owned();
    let kic = full.view((24, 0), (9, 24)).clone_owned();
    let uc = nalgebra::DVector::from_column_slice(u);
    let Some(chol) = kii.cholesky() else {
        // an element this degenerate fails its own stiffness first (`solid::c3d8i`)
        let det0 = jacobian(xyz, &shape::hex8([0.0; 3]).dn).determinant();
        return Err(SolidError::Degenerate {
            det: det0,
            tol: det_tolerance(check_coords(xyz)?, &HEX),
            rule: "the centre as ",
            point: 1,
            points: 1,
            xi: [0.0; 3],
        });
    };
    let alpha = -chol.solve(&(kic * &uc));
    let mut ufull = vec![0.0; 33];
    ufull[..24].copy_from_slice(u);
    for (i, a) in alpha.iter().enumerate() {
        ufull[24 + i] = *a;
    }
    let gs: Vec<&[[f64; 3]]> = pts.iter().map(|(_, g)| &g[..]).collect();
    Ok(stresses_at(&gs, mat, &ufull))
}

/// The stress (σxx σyy σzz τxy τxz τyz, Pa, global axes) at each point of the stiffness rule of
/// a solid of type `kind` (see the module docs; one value, the mean, for C3D8R) from its 3n
/// nodal displacements `u` (m).
pub fn point_stresses(
    kind: ElementType,
    xyz: &[[f64; 3]],
    mat: &SolidMaterial,
    u: &[f64],
) -> Result<Vec<[f64; 6]>, SolidError> {
    validate(mat)?;
    if u.len() != 3 * xyz.len() {
        return Err(SolidError::NodeCount { kind: kind.name(), want: u.len() / 3, got: xyz.len() });
    }
    match kind {
        ElementType::C3D4 => iso_stresses(nodes::<4>(kind, xyz)?, shape::tet4, &gauss::TET1, &TET, mat, u),
        ElementType::C3D6 => {
            iso_stresses(nodes::<6>(kind, xyz)?, shape::wedge6, &gauss::WEDGE2, &WEDGE, mat, u)
        }
        ElementType::C3D8 => iso_stresses(nodes::<8>(kind, xyz)?, shape::hex8, &gauss::HEX2, &HEX, mat, u),
        ElementType::C3D8I => c3d8i_stresses(nodes::<8>(kind, xyz)?, mat, u),
        ElementType::C3D8R => {
            let (b, _) = crate::element::solid::c3d8r::mean_derivatives(nodes::<8>(kind, xyz)?)?;
            Ok(stresses_at(&[&b[..]], mat, u))
        }
        ElementType::C3D10 => iso_stresses(nodes::<10>(kind, xyz)?, shape::tet10, &gauss::TET4, &TET, mat, u),
        ElementType::C3D15 => {
            iso_stresses(nodes::<15>(kind, xyz)?, shape::wedge15, &gauss::WEDGE9, &WEDGE, mat, u)
        }
        ElementType::C3D20 => iso_stresses(nodes::<20>(kind, xyz)?, shape::hex20, &gauss::HEX3, &HEX, mat, u),
        ElementType::C3D20R => {
            iso_stresses(nodes::<20>(kind, xyz)?, shape::hex20, &gauss::HEX2, &HEX, mat, u)
        }
        _ => Err(SolidError::NodeCount { kind: kind.name(), want: kind.node_count(), got: xyz.len() }),
    }
}

/// The stress stiffness K_σ (3n × 3n, global) of a solid of type `kind` carrying the point
/// stresses `stresses` of [`point_stresses`] (see the module docs).
pub fn geometric(
    kind: ElementType,
    xyz: &[[f64; 3]],
    stresses: &[[f64; 6]],
) -> Result<DMatrix<f64>, SolidError> {
    match kind {
        ElementType::C3D4 => iso_geometric(nodes::<4>(kind, xyz)?, shape::tet4, &gauss::TET1, &TET, stresses),
        ElementType::C3D6 => {
            iso_geometric(nodes::<6>(kind, xyz)?, shape::wedge6, &gauss::WEDGE2, &WEDGE, stresses)
        }
        ElementType::C3D8 | ElementType::C3D8I => {
            iso_geometric(nodes::<8>(kind, xyz)?, shape::hex8, &gauss::HEX2, &HEX, stresses)
        }
        ElementType::C3D8R => {
            let (b, volume) = crate::element::solid::c3d8r::mean_derivatives(nodes::<8>(kind, xyz)?)?;
            let mut k = DMatrix::zeros(24, 24);
            if let Some(s) = stresses.first() {
                add_geometric(&mut k, &b, volume, &tensor(s));
            }
            Ok(k)
        }
        ElementType::C3D10 => {
            iso_geometric(nodes::<10>(kind, xyz)?, shape::tet10, &gauss::TET4, &TET, stresses)
        }
        ElementType::C3D15 => {
            iso_geometric(nodes::<15>(kind, xyz)?, shape::wedge15, &gauss::WEDGE9, &WEDGE, stresses)
        }
        ElementType::C3D20 => {
            iso_geometric(nodes::<20>(kind, xyz)?, shape::hex20, &gauss::HEX3, &HEX, stresses)
        }
        ElementType::C3D20R => {
            iso_geometric(nodes::<20>(kind, xyz)?, shape::hex20, &gauss::HEX2, &HEX, stresses)
        }
        _ => Err(SolidError::NodeCount { kind: kind.name(), want: kind.node_count(), got: xyz.len() }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STEEL: SolidMaterial = SolidMaterial { young: 210e9, poisson: 0.3, density: 7850.0 };

    /// Natural node coordinates of each type, scaled and sheared into a general element.
    fn element(kind: ElementType) -> Vec<[f64; 3]> {
        let nat: Vec<[f64; 3]> = match kind {
            ElementType::C3D4 => shape::TET_NODES[..4].to_vec(),
            ElementType::C3D10 => shape::TET_NODES.to_vec(),
            ElementType::C3D6 => shape::WEDGE_NODES[..6].to_vec(),
            ElementType::C3D15 => shape::WEDGE_NODES.to_vec(),
            ElementType::C3D8 | ElementType::C3D8I | ElementType::C3D8R => shape::HEX_NODES[..8].to_vec(),
            _ => shape::HEX_NODES.to_vec(),
        };
        nat.iter()
            .map(|p| {
                [0.6 * p[0] + 0.1 * p[1] + 0.05 * p[2], 0.4 * p[1] + 0.08 * p[2], 0.5 * p[2] + 0.02 * p[0]]
            })
            .collect()
    }

    /// A uniform stress σ gives, for any displacement field that is linear in x (u = A x), the
    /// energy uᵀ K_σ u = V tr(A σ Aᵀ) = V Σ_i (A σ Aᵀ)_ii exactly (∇u = A constant): every
    /// rule integrates a constant, so this holds to rounding for all nine types.
    #[test]
    fn a_uniform_stress_gives_the_exact_energy_of_linear_fields() {
        let sigma = [3.0e6, -2.0e6, 1.0e6, 0.5e6, -0.7e6, 0.9e6];
        let a = Matrix3::new(0.3, -0.1, 0.2, 0.05, 0.4, -0.3, 0.1, 0.2, -0.25);
        for kind in solid_types() {
            let xyz = element(kind);
            let n = xyz.len();
            let npts = point_stresses(kind, &xyz, &STEEL, &vec![0.0; 3 * n]).expect("points").len();
            let k = geometric(kind, &xyz, &vec![sigma; npts]).expect("K_σ");
            let u = nalgebra::DVector::from_iterator(
                3 * n,
                xyz.iter().flat_map(|p| {
                    let v = a * nalgebra::Vector3::from(*p);
                    [v[0], v[1], v[2]]
                }),
            );
            // V = Σ M / 3 of the consistent mass with ρ = 1 (each direction holds ρV)
            let unit = SolidMaterial { density: 1.0, ..STEEL };
            let volume =
                crate::element::solid::solid_matrices(kind, &xyz, &unit, false).expect("M").m.sum() / 3.0;
            let want = volume * (a * tensor(&sigma) * a.transpose()).trace();
            let got = (u.transpose() * &k * &u)[0];
            assert!((got - want).abs() <= 1e-10 * want.abs(), "{kind:?}: {got} vs {want}");
            // and K_σ is symmetric
            assert!((&k - k.transpose()).amax() <= 1e-12 * k.amax(), "{kind:?} symmetric");
        }
    }

    /// The point stresses of a homogeneous strain state (u = ε x) are D ε at every point of
    /// every type (the patch test of the stress recovery; C3D8I's incompatible modes stay at
    /// zero for it, Taylor's form).
    #[test]
    fn a_homogeneous_strain_gives_its_stress_at_every_point() {
        let eps = Matrix3::new(1e-4, 2e-5, -1e-5, 2e-5, -3e-5, 4e-5, -1e-5, 4e-5, 6e-5);
        let (lambda, mu) = STEEL.lame();
        let want = lambda * eps.trace() * Matrix3::identity() + 2.0 * mu * eps;
        for kind in solid_types() {
            let xyz = element(kind);
            let u: Vec<f64> = xyz
                .iter()
                .flat_map(|p| {
                    let v = eps * nalgebra::Vector3::from(*p);
                    [v[0], v[1], v[2]]
                })
                .collect();
            for s in point_stresses(kind, &xyz, &STEEL, &u).expect("stresses") {
                let got = tensor(&s);
                assert!((got - want).amax() <= 1e-9 * want.amax(), "{kind:?}: {got} vs {want}");
            }
        }
    }

    fn solid_types() -> [ElementType; 9] {
        crate::element::solid::TYPES
    }
}
