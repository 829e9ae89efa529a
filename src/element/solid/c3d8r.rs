//! C3D8R: 8-node hexahedron, reduced (one-point) integration with hourglass control.
//!
//! - Formulation: the uniform-strain hexahedron of Flanagan & Belytschko (1981, "A uniform
//!   strain hexahedron and quadrilateral with orthogonal hourglass control", IJNME 17,
//!   679–706), as CalculiX implements C3D8R (`shape8hr.f`, `hgstiffness.f`): the strain is
//!   the volume average ε̄ = B̄u, b_a = (1/V)∫∂N_a/∂x dV (integrated exactly at 2 × 2 × 2
//!   points), K_0 = V B̄ᵀ D B̄ (rank 6: the constant-strain states; the patch test is exact on
//!   any hexahedron).
//! - Hourglass control: Flanagan–Belytschko **stiffness** form. The four hourglass vectors
//!   γ_α = Γ_α − B̄ (xᵀΓ_α) (Γ_α the base vectors ηζ, ξζ, ξη, ξηζ at the nodes, γ_α
//!   orthogonal to every linear field) get K_hg = κ Σ_α γ_α γ_αᵀ in each direction with
//!   κ = c·E·V·Σ_a |b_a|², c = [`HOURGLASS_COEFFICIENT`] = 0.0005, CalculiX's value. It
//!   removes all 12 hourglass modes (a free element has exactly 6 zero eigenvalues; without
//!   the control 18, test `solid_element::c3d8r_hourglass_control_removes_the_12_hourglass_modes`).
//!   The control is weak by design: with one element through a thickness in bending the
//!   hourglass stiffness is all there is, so mesh bending members with ≥ 4 elements
//!   through the thickness (as for Abaqus' C3D8R).
//! - Mass: consistent with 2 × 2 × 2 points (as C3D8). CalculiX integrates it at the single
//!   centre point, N_a = 1/8: ρV/64 in every entry, rank 1 per direction, so a C3D8R mesh
//!   (more nodes than elements) has a singular mass matrix there; deckspec does not follow
//!   that, and its C3D8R frequencies differ from CalculiX's by the mass alone (the
//!   stiffness is CalculiX's: the static comparison in `tests/verification/solid_calculix.rs`).
//! - Lumped: row sums.
//! - Stress: the uniform (mean) stress D B̄ u.

use nalgebra::DMatrix;

use super::{
    HEX, Lumping, SolidError, SolidMaterial, add_stiffness, check_coords, check_det, det_tolerance,
    expand_mass, gauss, global_derivatives, jacobian, scalar_mass, shape, stress_from_derivatives,
    symmetrised, validate,
};
use crate::element::ElementMatrices;

/// How `--lumped` lumps this element's mass.
pub const LUMPING: Lumping = Lumping::RowSum;

/// Flanagan–Belytschko stiffness hourglass coefficient c in κ = c·E·V·Σ|b_a|² (CalculiX's
/// `shape8hr.f`: 0.0005).
pub const HOURGLASS_COEFFICIENT: f64 = 0.0005;

/// The mean derivatives b_a (8 × 3) and the volume V, every 2 × 2 × 2 point checked (also
/// the uniform-strain stress stiffness, `element::prestress::solid`).
pub(crate) fn mean_derivatives(xyz: &[[f64; 3]; 8]) -> Result<([[f64; 3]; 8], f64), SolidError> {
    let tol = det_tolerance(check_coords(xyz)?, &HEX);
    let mut b = [[0.0; 3]; 8];
    let mut volume = 0.0;
    let rule = &*gauss::HEX2;
    for (p, pt) in rule.iter().enumerate() {
        let s = shape::hex8(pt.xi);
        let j = jacobian(xyz, &s.dn);
        let det = j.determinant();
        check_det(det, tol, "", p, rule, &HEX)?;
        let g = global_derivatives(&j, &s.dn);
        let w = pt.weight * det;
        volume += w;
        for a in 0..8 {
            for k in 0..3 {
                b[a][k] += w * g[a][k];
            }
        }
    }
    for ba in &mut b {
        for v in ba.iter_mut() {
            *v /= volume;
        }
    }
    Ok((b, volume))
}

/// Stiffness and mass (3 DOFs per node) with CalculiX's hourglass coefficient.
pub fn matrices(
    xyz: &[[f64; 3]; 8],
    mat: &SolidMaterial,
    lumped: bool,
) -> Result<ElementMatrices, SolidError> {
    matrices_with_hourglass(xyz, mat, lumped, HOURGLASS_COEFFICIENT)
}

/// [`matrices`] with the hourglass coefficient c given (0 = none: the bare one-point
/// element, for the tests that show what the control removes).
pub fn matrices_with_hourglass(
    xyz: &[[f64; 3]; 8],
    mat: &SolidMaterial,
    lumped: bool,
    coefficient: f64,
) -> Result<ElementMatrices, SolidError> {
    validate(mat)?;
    let (b, volume) = mean_derivatives(xyz)?;
    let (lambda, mu) = mat.lame();
    let mut k = DMatrix::zeros(24, 24);
    add_stiffness(k.as_mut_slice(), 24, &b, volume, lambda, mu);
    // hourglass base vectors at the nodes: ηζ, ξζ, ξη, ξηζ
    let base: [[f64; 8]; 4] = std::array::from_fn(|alpha| {
        std::array::from_fn(|a| {
            let c = shape::HEX_NODES[a];
            [c[1] * c[2], c[0] * c[2], c[0] * c[1], c[0] * c[1] * c[2]][alpha]
        })
    });
    let mut gamma = [[0.0; 8]; 4];
    for (alpha, g) in base.iter().enumerate() {
        // xᵀΓ_α: the linear part of Γ_α's nodal values
        let xg: [f64; 3] = std::array::from_fn(|i| (0..8).map(|c| xyz[c][i] * g[c]).sum());
        for a in 0..8 {
            gamma[alpha][a] = g[a] - (b[a][0] * xg[0] + b[a][1] * xg[1] + b[a][2] * xg[2]);
        }
    }
    let b2: f64 = b.iter().flat_map(|r| r.iter()).map(|v| v * v).sum();
    let kappa = coefficient * mat.young * volume * b2;
    for bn in 0..8 {
        for a in 0..8 {
            let v: f64 = kappa * gamma.iter().map(|g| g[a] * g[bn]).sum::<f64>();
            for d in 0..3 {
                k[(3 * a + d, 3 * bn + d)] += v;
            }
        }
    }
    let tol = det_tolerance(check_coords(xyz)?, &HEX);
    let m = scalar_mass(xyz, shape::hex8, &gauss::HEX2, &HEX, mat.density, tol, true)?;
    Ok(ElementMatrices { k: symmetrised(k), m: expand_mass(&m, lumped.then_some(LUMPING)) })
}

/// Stress operator of the uniform strain (6 × 24).
pub fn stress_operator(xyz: &[[f64; 3]; 8], mat: &SolidMaterial) -> Result<DMatrix<f64>, SolidError> {
    validate(mat)?;
    let (b, _) = mean_derivatives(xyz)?;
    Ok(stress_from_derivatives(&b, mat))
}
