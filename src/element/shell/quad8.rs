//! S8 and S8R: the 8-node serendipity shell (thick, Reissner–Mindlin), curved, on the
//! degenerated-solid kernel ([`super::degenerated`]).
//!
//! Node order (Abaqus/CalculiX): corners 1–4 counter-clockwise about the normal, then the
//! midside nodes 5 (edge 1–2), 6 (2–3), 7 (3–4), 8 (4–1).
//!
//! - S8: full 3 × 3 Gauss integration of everything. Exact for the element's polynomial
//!   energy on a parallelogram; it shear-locks in thin shells (transverse shear sampled at 9
//!   points per element is more constraint than an 8-node field can meet at a/h ≫ 10), so it
//!   is meant, as its name in CalculiX says, for thick shells.
//! - S8R: 2 × 2 (reduced) integration of membrane, bending and shear; drilling penalty and
//!   mass with 3 × 3. The reduced rule relieves the shear locking. The 2 × 2 rule leaves the
//!   serendipity element two mechanisms: a single free flat S8R has a seventh zero
//!   eigenvalue (w with the rotations) and an eighth held only by the drilling penalty
//!   (4e-11 of the largest: the membrane hourglass); curvature couples them (one
//!   near-zero, 5e-10, on a curved element). Neither propagates between elements that
//!   share an edge (non-communicable: Zienkiewicz & Taylor, *The Finite Element Method*,
//!   vol. 2): free meshes of two or more elements have exactly six zero modes, a single
//!   element with one edge clamped none (tested). No hourglass stabilisation is added.
//!
//! Both pass the membrane patch test on distorted meshes and the bending (constant
//! curvature) patch test on parallelograms. On strongly distorted (non-affine) quads they do
//! not reproduce constant curvature exactly: the serendipity space then lacks x² (Lee &
//! Bathe 1993, IJNME 36), and the shear constraint stiffens the patch (MacNeal–Harder patch
//! at h/L = 0.04: 2.9 % for S8, 7.7 % for S8R; tested). Keep S8/S8R elements close to
//! parallelograms, or use S6/S4 where the mesh is distorted.
//!
//! Mass: consistent (3 × 3), or HRZ-lumped with `mass = "lumped"`.

use super::degenerated::{Curved, G2, Rule, Shape, lump_hrz};
use super::{ShellError, ShellMaterial, validate_section};
use crate::element::ElementMatrices;

/// Natural coordinates of the eight nodes.
pub const NODES: [(f64, f64); 8] =
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0), (0.0, -1.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)];

const G3: f64 = 0.774_596_669_241_483_4; // √(3/5)

/// 2 × 2 Gauss rule.
const GAUSS2: [(f64, f64, f64); 4] = [(-G2, -G2, 1.0), (G2, -G2, 1.0), (G2, G2, 1.0), (-G2, G2, 1.0)];

/// 3 × 3 Gauss rule (weights 5/9, 8/9).
const GAUSS3: [(f64, f64, f64); 9] = {
    const P: [(f64, f64); 3] = [(-G3, 5.0 / 9.0), (0.0, 8.0 / 9.0), (G3, 5.0 / 9.0)];
    let mut r = [(0.0, 0.0, 0.0); 9];
    let mut k = 0;
    while k < 9 {
        let (a, wa) = P[k % 3];
        let (b, wb) = P[k / 3];
        r[k] = (a, b, wa * wb);
        k += 1;
    }
    r
};

/// Serendipity shape functions and derivatives at (ξ, η).
fn shape(xi: f64, eta: f64) -> Shape {
    let mut n = vec![0.0; 8];
    let mut dxi = vec![0.0; 8];
    let mut deta = vec![0.0; 8];
    for (i, &(a, b)) in NODES.iter().enumerate() {
        if i < 4 {
            n[i] = 0.25 * (1.0 + xi * a) * (1.0 + eta * b) * (xi * a + eta * b - 1.0);
            dxi[i] = 0.25 * a * (1.0 + eta * b) * (2.0 * xi * a + eta * b);
            deta[i] = 0.25 * b * (1.0 + xi * a) * (xi * a + 2.0 * eta * b);
        } else if a == 0.0 {
            n[i] = 0.5 * (1.0 - xi * xi) * (1.0 + eta * b);
            dxi[i] = -xi * (1.0 + eta * b);
            deta[i] = 0.5 * b * (1.0 - xi * xi);
        } else {
            n[i] = 0.5 * (1.0 + xi * a) * (1.0 - eta * eta);
            dxi[i] = 0.5 * a * (1.0 - eta * eta);
            deta[i] = -eta * (1.0 + xi * a);
        }
    }
    Shape { n, dxi, deta }
}

fn element<'a>(
    xyz: &[[f64; 3]; 8],
    h: &[f64; 8],
    offset: f64,
    mat: &'a ShellMaterial,
) -> Result<Curved<'a>, ShellError> {
    for &t in h {
        validate_section(t, offset, mat)?;
    }
    Curved::new(xyz, &NODES, shape, h, offset, mat, &GAUSS3)
}

/// S8 (`reduced = false`) or S8R (`reduced = true`) stiffness and consistent mass in global
/// axes (48 × 48), nodes on the reference surface offset as in `*SHELL SECTION, OFFSET`.
pub fn quad8_offset(
    xyz: &[[f64; 3]; 8],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
    reduced: bool,
) -> Result<ElementMatrices, ShellError> {
    let el = element(xyz, &[h; 8], offset, mat)?;
    let rule: &Rule = if reduced { &GAUSS2 } else { &GAUSS3 };
    let k = el.stiffness(rule, &GAUSS3)?;
    let m = el.mass(&GAUSS3)?;
    Ok(ElementMatrices { k, m })
}

/// [`quad8_offset`] with a thickness per node (`*SHELL SECTION, NODAL THICKNESS`), h(ξ, η)
/// = Σ Nᵢ hᵢ; HRZ-lumped mass with `lumped`. Equal to [`quad8_offset`] when all hᵢ are equal.
pub fn quad8_nodal(
    xyz: &[[f64; 3]; 8],
    h: &[f64; 8],
    offset: f64,
    mat: &ShellMaterial,
    reduced: bool,
    lumped: bool,
) -> Result<ElementMatrices, ShellError> {
    let el = element(xyz, h, offset, mat)?;
    let rule: &Rule = if reduced { &GAUSS2 } else { &GAUSS3 };
    let k = el.stiffness(rule, &GAUSS3)?;
    let m = el.mass(&GAUSS3)?;
    Ok(ElementMatrices { k, m: if lumped { lump_hrz(&m) } else { m } })
}

/// [`quad8_offset`] with HRZ-lumped mass.
pub fn quad8_lumped(
    xyz: &[[f64; 3]; 8],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
    reduced: bool,
) -> Result<ElementMatrices, ShellError> {
    let mut em = quad8_offset(xyz, h, offset, mat, reduced)?;
    em.m = lump_hrz(&em.m);
    Ok(em)
}

/// Stress operator (9 × 48) at the centroid ξ = η = 0, rows (bottom, mid, top) × (σ₁₁, σ₂₂,
/// τ₁₂) in the lamina frame there: e₃ the surface normal, e₁ along ∂x/∂ξ (from the middle of
/// edge 4–8–1 towards edge 2–6–3), e₂ = e₃ × e₁. Stresses (Pa) = S u.
pub fn quad8_stress_operator(
    xyz: &[[f64; 3]; 8],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
) -> Result<nalgebra::DMatrix<f64>, ShellError> {
    element(xyz, &[h; 8], offset, mat)?.stress_operator(0.0, 0.0)
}

/// The lamina frame (columns e₁, e₂, e₃) at the centroid, as used by the stress operator.
pub fn quad8_frame(
    xyz: &[[f64; 3]; 8],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
) -> Result<nalgebra::Matrix3<f64>, ShellError> {
    element(xyz, &[h; 8], offset, mat)?.frame(0.0, 0.0)
}
