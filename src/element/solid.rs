//! Solid (3-D continuum) elements: the isoparametric kernel they share, isotropic linear
//! elasticity, the Jacobian checks, mass lumping and the stress operator.
//!
//! One element type per file: C3D4, C3D6, C3D8, C3D8I, C3D8R, C3D10, C3D15, C3D20, C3D20R
//! (the Abaqus/CalculiX names and node orders, `shape`); the integration rules are in
//! `gauss`. Each file says its formulation, its stiffness and mass integration and its
//! lumping. The kernels are pure functions of node coordinates and material; they return
//! [`ElementMatrices`] with **3 DOFs per node** (ux uy uz, node by node), which the assembly
//! recognises by the size (3n rows for n nodes): a solid gives its nodes no rotations.
//!
//! Conventions shared by all:
//! - small strain, isotropic: σ = λ tr(ε) I + 2μ ε, λ = Eν/((1 + ν)(1 − 2ν)), μ = E/(2(1 + ν));
//!   K_ab,ij = ∫ λ ∂_i N_a ∂_j N_b + μ (δ_ij ∇N_a·∇N_b + ∂_j N_a ∂_i N_b) dV;
//! - consistent mass M_ab,ij = δ_ij ∫ ρ N_a N_b dV, integrated with the rule the element
//!   file names (CalculiX integrates the mass with the stiffness rule; where deckspec
//!   differs, the file says why);
//! - lumped mass ([`Lumping`]): row sums for the linear elements (all positive), HRZ
//!   (Hinton, Rock & Zienkiewicz 1976: the consistent diagonal scaled to the element mass)
//!   for the quadratic ones, whose row sums are zero or negative at the corners; both keep
//!   the element mass ρV exactly;
//! - every integration point must have det J > 0: an inverted element or nodes out of order
//!   is an error naming the point, never reordered silently (VERIFICATION B7);
//! - stresses: the six components σxx σyy σzz τxy τxz τyz (Pa, global axes, the CalculiX
//!   order S11 S22 S33 S12 S13 S23) at the element centroid, [`stress_operator`].

pub mod faces;
pub mod gauss;
pub mod shape;

pub mod c3d10;
pub mod c3d15;
pub mod c3d20;
pub mod c3d20r;
pub mod c3d4;
pub mod c3d6;
pub mod c3d8;
pub mod c3d8i;
pub mod c3d8r;

use nalgebra::{DMatrix, Matrix3};

use crate::element::ElementMatrices;
use crate::model::ElementType;
use gauss::Point;
use shape::Shape;

/// Isotropic linear elastic material of a solid (`*ELASTIC` with `*DENSITY`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolidMaterial {
    /// Young's modulus E (Pa).
    pub young: f64,
    /// Poisson's ratio ν (−), in (−1, 0.5).
    pub poisson: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
}

impl SolidMaterial {
    /// Lamé constants (λ, μ) (Pa).
    pub fn lame(&self) -> (f64, f64) {
        let (e, nu) = (self.young, self.poisson);
        (e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)))
    }
}

/// Why a solid element's matrices could not be formed. Messages name no element: the caller
/// prefixes `file:line:col: element N: ` (see [`crate::model::ModelError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolidError {
    #[error("Young's modulus must be positive and finite, got {0} Pa")]
    Young(f64),
    #[error("Poisson's ratio must lie in the open interval (-1, 0.5), got {0}")]
    Poisson(f64),
    #[error("density must be positive and finite, got {0} kg/m³ (a solid needs mass for a modal analysis)")]
    Density(f64),
    /// A node coordinate is NaN or infinite.
    #[error("coordinates of its node {0} (1-based position in the element) are not finite")]
    NonFiniteCoordinate(usize),
    /// The element is not of the solid type that was asked for, or has the wrong node count.
    #[error("{kind} takes {want} nodes, got {got}")]
    NodeCount { kind: &'static str, want: usize, got: usize },
    /// det J ≤ 0 at an integration point: inverted element or nodes out of order.
    #[error(
        "non-positive Jacobian determinant det J = {det:.3e} m³ at {rule}integration point {point} of {points} \
         (ξ, η, ζ) = ({:.4}, {:.4}, {:.4}): the element is inverted or its nodes are out of order \
         ({hint}); deckspec never reorders nodes, fix the connectivity",
        xi[0], xi[1], xi[2]
    )]
    NonPositiveJacobian {
        det: f64,
        rule: &'static str,
        point: usize,
        points: usize,
        xi: [f64; 3],
        hint: &'static str,
    },
    /// |det J| below the tolerance at an integration point: coincident or collinear nodes.
    #[error(
        "degenerate element: Jacobian determinant det J = {det:.3e} m³ at {rule}integration point {point} of \
         {points} (ξ, η, ζ) = ({:.4}, {:.4}, {:.4}) is below {tol:.3e} m³ (coincident, collinear or \
         coplanar nodes)",
        xi[0], xi[1], xi[2]
    )]
    Degenerate { det: f64, tol: f64, rule: &'static str, point: usize, points: usize, xi: [f64; 3] },
}

/// Validates the material constants (VERIFICATION B8). ν = 0 is valid.
pub fn validate(mat: &SolidMaterial) -> Result<(), SolidError> {
    if !(mat.young.is_finite() && mat.young > 0.0) {
        return Err(SolidError::Young(mat.young));
    }
    if !(mat.poisson.is_finite() && mat.poisson > -1.0 && mat.poisson < 0.5) {
        return Err(SolidError::Poisson(mat.poisson));
    }
    if !(mat.density.is_finite() && mat.density > 0.0) {
        return Err(SolidError::Density(mat.density));
    }
    Ok(())
}

/// How a lumped (diagonal) mass is formed from the consistent one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Lumping {
    /// m_a = Σ_b M_ab (= ∫ρN_a dV): positive for the linear elements.
    RowSum,
    /// Hinton–Rock–Zienkiewicz: m_a = M_aa · (ρV / Σ_b M_bb), positive for any element.
    Hrz,
}

/// Relative size (to the element's extent cubed per unit reference volume) below which
/// |det J| counts as zero: a sliver with a Jacobian ratio of 1e-6 is still valid, a flat one
/// (rounding-level volume) is not.
pub const DEGENERATE_REL_TOL: f64 = 1e-10;

/// The reference element of a family, for the Jacobian checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Family {
    /// Volume of the reference element in natural coordinates.
    pub v_ref: f64,
    /// Which node order gives det J > 0, for the error message.
    pub hint: &'static str,
    /// Natural coordinates of the centroid.
    pub centroid: [f64; 3],
}

pub(crate) const HEX: Family = Family {
    v_ref: 8.0,
    hint: "nodes 1-2-3-4 must run counter-clockwise seen from the face 5-6-7-8",
    centroid: [0.0; 3],
};
pub(crate) const TET: Family = Family {
    v_ref: 1.0 / 6.0,
    hint: "nodes 1-2-3 must run counter-clockwise seen from node 4",
    centroid: [0.25; 3],
};
pub(crate) const WEDGE: Family = Family {
    v_ref: 1.0,
    hint: "nodes 1-2-3 must run counter-clockwise seen from the face 4-5-6",
    centroid: [1.0 / 3.0, 1.0 / 3.0, 0.0],
};

/// Coordinates checked for finiteness; the element's extent h (bounding-box diagonal).
pub(crate) fn check_coords(xyz: &[[f64; 3]]) -> Result<f64, SolidError> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (i, p) in xyz.iter().enumerate() {
        if p.iter().any(|c| !c.is_finite()) {
            return Err(SolidError::NonFiniteCoordinate(i + 1));
        }
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    Ok((0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt())
}

/// The Jacobian J_ij = ∂x_i/∂ξ_j from the nodes and the natural derivatives.
pub(crate) fn jacobian<const N: usize>(xyz: &[[f64; 3]; N], dn: &[[f64; 3]; N]) -> Matrix3<f64> {
    let mut j = Matrix3::zeros();
    for (x, d) in xyz.iter().zip(dn) {
        for r in 0..3 {
            for c in 0..3 {
                j[(r, c)] += x[r] * d[c];
            }
        }
    }
    j
}

/// Checks det J at one point of a rule; `rule` is "" or "mass " (which rule the point is of).
pub(crate) fn check_det(
    det: f64,
    tol: f64,
    rule: &'static str,
    k: usize,
    points: &[Point],
    family: &Family,
) -> Result<(), SolidError> {
    let (point, n, xi) = (k + 1, points.len(), points[k].xi);
    // written to catch NaN too
    if det.abs().partial_cmp(&tol) != Some(std::cmp::Ordering::Greater) {
        return Err(SolidError::Degenerate { det, tol, rule, point, points: n, xi });
    }
    if det < 0.0 {
        return Err(SolidError::NonPositiveJacobian { det, rule, point, points: n, xi, hint: family.hint });
    }
    Ok(())
}

/// The tolerance of [`check_det`] for an element of extent `h`.
pub(crate) fn det_tolerance(h: f64, family: &Family) -> f64 {
    DEGENERATE_REL_TOL * h.powi(3) / family.v_ref
}

/// det J and the global derivatives ∂N_a/∂x_k = Σ_j (J⁻¹)_jk ∂N_a/∂ξ_j at a point (det J
/// checked by the caller first: J is inverted only when det J > 0).
pub(crate) fn global_derivatives<const N: usize>(j: &Matrix3<f64>, dn: &[[f64; 3]; N]) -> [[f64; 3]; N] {
    let inv = j.try_inverse().unwrap_or_else(Matrix3::zeros);
    let mut g = [[0.0; 3]; N];
    for (ga, d) in g.iter_mut().zip(dn) {
        for k in 0..3 {
            ga[k] = inv[(0, k)] * d[0] + inv[(1, k)] * d[1] + inv[(2, k)] * d[2];
        }
    }
    g
}

/// Adds factor · (isotropic stiffness of the derivative set `g`) to K (3n × 3n, column-major
/// slice of order `n3`): K_ai,bj += f (λ g_ai g_bj + μ (δ_ij g_a·g_b + g_aj g_bi)).
pub(crate) fn add_stiffness(k: &mut [f64], n3: usize, g: &[[f64; 3]], factor: f64, lambda: f64, mu: f64) {
    let (fl, fm) = (factor * lambda, factor * mu);
    for (b, gb) in g.iter().enumerate() {
        for (a, ga) in g.iter().enumerate() {
            let dot = fm * (ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2]);
            for j in 0..3 {
                let col = (3 * b + j) * n3 + 3 * a;
                for i in 0..3 {
                    let mut v = fl * ga[i] * gb[j] + fm * ga[j] * gb[i];
                    if i == j {
                        v += dot;
                    }
                    k[col + i] += v;
                }
            }
        }
    }
}

/// Stiffness (3n × 3n) and scalar consistent mass m_ab = ∫ρ N_a N_b dV (n × n) of an
/// isoparametric element, every point of both rules checked for det J > 0.
pub(crate) fn isoparametric<const N: usize>(
    xyz: &[[f64; 3]; N],
    shape: fn([f64; 3]) -> Shape<N>,
    stiffness_rule: &[Point],
    mass_rule: &[Point],
    family: &Family,
    mat: &SolidMaterial,
) -> Result<(DMatrix<f64>, DMatrix<f64>), SolidError> {
    validate(mat)?;
    let h = check_coords(xyz)?;
    let tol = det_tolerance(h, family);
    let (lambda, mu) = mat.lame();
    let n3 = 3 * N;
    let mut k = DMatrix::zeros(n3, n3);
    for (p, pt) in stiffness_rule.iter().enumerate() {
        let s = shape(pt.xi);
        let j = jacobian(xyz, &s.dn);
        let det = j.determinant();
        check_det(det, tol, "", p, stiffness_rule, family)?;
        let g = global_derivatives(&j, &s.dn);
        add_stiffness(k.as_mut_slice(), n3, &g, pt.weight * det, lambda, mu);
    }
    let m =
        scalar_mass(xyz, shape, mass_rule, family, mat.density, tol, same_rule(stiffness_rule, mass_rule))?;
    Ok((symmetrised(k), m))
}

fn same_rule(a: &[Point], b: &[Point]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(p, q)| p == q)
}

/// m_ab = Σ_p w_p det J_p ρ N_a N_b (n × n), det J checked unless `checked` already.
pub(crate) fn scalar_mass<const N: usize>(
    xyz: &[[f64; 3]; N],
    shape: fn([f64; 3]) -> Shape<N>,
    rule: &[Point],
    family: &Family,
    density: f64,
    tol: f64,
    checked: bool,
) -> Result<DMatrix<f64>, SolidError> {
    let mut m = DMatrix::zeros(N, N);
    for (p, pt) in rule.iter().enumerate() {
        let s = shape(pt.xi);
        let det = jacobian(xyz, &s.dn).determinant();
        if !checked {
            check_det(det, tol, "mass ", p, rule, family)?;
        }
        let f = density * pt.weight * det;
        for b in 0..N {
            let fb = f * s.n[b];
            for a in 0..=b {
                let v = fb * s.n[a];
                m[(a, b)] += v;
                if a != b {
                    m[(b, a)] += v;
                }
            }
        }
    }
    Ok(m)
}

/// (A + Aᵀ)/2 against rounding.
pub(crate) fn symmetrised(a: DMatrix<f64>) -> DMatrix<f64> {
    let t = a.transpose();
    (a + t) * 0.5
}

/// The 3n × 3n mass from the scalar one: consistent (m_ab on each direction) or lumped.
pub(crate) fn expand_mass(m: &DMatrix<f64>, lumped: Option<Lumping>) -> DMatrix<f64> {
    let n = m.nrows();
    match lumped {
        None => {
            let mut full = DMatrix::zeros(3 * n, 3 * n);
            for b in 0..n {
                for a in 0..n {
                    for d in 0..3 {
                        full[(3 * a + d, 3 * b + d)] = m[(a, b)];
                    }
                }
            }
            full
        }
        Some(how) => {
            let diag = lump(m, how);
            DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
                3 * n,
                diag.iter().flat_map(|&v| [v, v, v]),
            ))
        }
    }
}

/// The lumped nodal masses of a scalar consistent mass (see [`Lumping`]); both sum to
/// Σ_ab m_ab, the element mass.
pub fn lump(m: &DMatrix<f64>, how: Lumping) -> Vec<f64> {
    let n = m.nrows();
    match how {
        Lumping::RowSum => (0..n).map(|a| m.row(a).sum()).collect(),
        Lumping::Hrz => {
            let total = m.sum();
            let trace = m.trace();
            (0..n).map(|a| m[(a, a)] * total / trace).collect()
        }
    }
}

/// The strain–displacement rows of one node: ε = (εxx, εyy, εzz, γxy, γxz, γyz) = B u.
fn node_b(g: &[f64; 3]) -> [[f64; 3]; 6] {
    let [x, y, z] = *g;
    [[x, 0.0, 0.0], [0.0, y, 0.0], [0.0, 0.0, z], [y, x, 0.0], [z, 0.0, x], [0.0, z, y]]
}

/// σ = D B u: the 6 × 3n stress operator from the global derivatives `g`.
pub(crate) fn stress_from_derivatives(g: &[[f64; 3]], mat: &SolidMaterial) -> DMatrix<f64> {
    let (lambda, mu) = mat.lame();
    let mut s = DMatrix::zeros(6, 3 * g.len());
    for (a, ga) in g.iter().enumerate() {
        let b = node_b(ga);
        for c in 0..3 {
            let col = 3 * a + c;
            let e: [f64; 6] = std::array::from_fn(|r| b[r][c]);
            let tr = e[0] + e[1] + e[2];
            for r in 0..3 {
                s[(r, col)] = lambda * tr + 2.0 * mu * e[r];
            }
            for r in 3..6 {
                s[(r, col)] = mu * e[r];
            }
        }
    }
    s
}

/// The stress operator at the centroid of an isoparametric element (det J checked there).
pub(crate) fn centroid_stress<const N: usize>(
    xyz: &[[f64; 3]; N],
    shape: fn([f64; 3]) -> Shape<N>,
    family: &Family,
    mat: &SolidMaterial,
) -> Result<DMatrix<f64>, SolidError> {
    validate(mat)?;
    let h = check_coords(xyz)?;
    let point = [Point { xi: family.centroid, weight: family.v_ref }];
    let s = shape(family.centroid);
    let j = jacobian(xyz, &s.dn);
    check_det(j.determinant(), det_tolerance(h, family), "the centroid as ", 0, &point, family)?;
    Ok(stress_from_derivatives(&global_derivatives(&j, &s.dn), mat))
}

/// The solid element types, in the order of the files.
pub const TYPES: [ElementType; 9] = [
    ElementType::C3D4,
    ElementType::C3D6,
    ElementType::C3D8,
    ElementType::C3D8I,
    ElementType::C3D8R,
    ElementType::C3D10,
    ElementType::C3D15,
    ElementType::C3D20,
    ElementType::C3D20R,
];

fn nodes<const N: usize>(kind: ElementType, xyz: &[[f64; 3]]) -> Result<&[[f64; 3]; N], SolidError> {
    xyz.try_into().map_err(|_| SolidError::NodeCount { kind: kind.name(), want: N, got: xyz.len() })
}

fn not_solid(kind: ElementType, xyz: &[[f64; 3]]) -> SolidError {
    SolidError::NodeCount { kind: kind.name(), want: kind.node_count(), got: xyz.len() }
}

/// Stiffness and mass (consistent, or lumped when `lumped`) of a solid element of type
/// `kind` with nodes `xyz` (global coordinates, m), 3 DOFs per node.
pub fn solid_matrices(
    kind: ElementType,
    xyz: &[[f64; 3]],
    mat: &SolidMaterial,
    lumped: bool,
) -> Result<ElementMatrices, SolidError> {
    match kind {
        ElementType::C3D4 => c3d4::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D6 => c3d6::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D8 => c3d8::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D8I => c3d8i::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D8R => c3d8r::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D10 => c3d10::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D15 => c3d15::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D20 => c3d20::matrices(nodes(kind, xyz)?, mat, lumped),
        ElementType::C3D20R => c3d20r::matrices(nodes(kind, xyz)?, mat, lumped),
        _ => Err(not_solid(kind, xyz)),
    }
}

/// The stress operator S (6 × 3n) of a solid element: (σxx, σyy, σzz, τxy, τxz, τyz) at the
/// centroid (Pa, global axes) = S u, u the element's 3n nodal displacements (m).
pub fn stress_operator(
    kind: ElementType,
    xyz: &[[f64; 3]],
    mat: &SolidMaterial,
) -> Result<DMatrix<f64>, SolidError> {
    match kind {
        ElementType::C3D4 => c3d4::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D6 => c3d6::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D8 => c3d8::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D8I => c3d8i::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D8R => c3d8r::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D10 => c3d10::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D15 => c3d15::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D20 => c3d20::stress_operator(nodes(kind, xyz)?, mat),
        ElementType::C3D20R => c3d20r::stress_operator(nodes(kind, xyz)?, mat),
        _ => Err(not_solid(kind, xyz)),
    }
}

/// Names of the stress components, in output order (Pa, global axes).
pub const STRESS_COMPONENTS: [&str; 6] = ["sxx", "syy", "szz", "sxy", "sxz", "syz"];

/// The edges of a solid element as pairs of positions in its node list (for wireframes),
/// quadratic edges split at their mid-edge node; empty for other element types.
pub fn edges(kind: ElementType) -> Vec<[usize; 2]> {
    const HEX: [[usize; 2]; 12] =
        [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [0, 4], [1, 5], [2, 6], [3, 7]];
    const WEDGE: [[usize; 2]; 9] = [[0, 1], [1, 2], [2, 0], [3, 4], [4, 5], [5, 3], [0, 3], [1, 4], [2, 5]];
    // the mid-edge nodes are numbered in the order of these corner edges
    let split = |corner: &[[usize; 2]], first_mid: usize| -> Vec<[usize; 2]> {
        corner.iter().enumerate().flat_map(|(k, &[a, b])| [[a, first_mid + k], [first_mid + k, b]]).collect()
    };
    match kind {
        ElementType::C3D4 => shape::TET_EDGES.to_vec(),
        ElementType::C3D10 => split(&shape::TET_EDGES, 4),
        ElementType::C3D6 => WEDGE.to_vec(),
        ElementType::C3D15 => split(&WEDGE, 6),
        ElementType::C3D8 | ElementType::C3D8I | ElementType::C3D8R => HEX.to_vec(),
        ElementType::C3D20 | ElementType::C3D20R => split(&HEX, 8),
        _ => Vec::new(),
    }
}
