//! S6: the 6-node quadratic triangular shell (thick, Reissner–Mindlin), curved, on the
//! degenerated-solid kernel ([`super::degenerated`]).
//!
//! Node order (Abaqus/CalculiX): corners 1–3 counter-clockwise about the normal, then the
//! midside nodes 4 (edge 1–2), 5 (2–3), 6 (3–1). Natural coordinates r, s with
//! L₁ = 1 − r − s, L₂ = r, L₃ = s.
//!
//! Integration: membrane, bending and transverse shear with the 3-point interior rule of
//! degree 2 (Strang & Fix), the drilling penalty and the consistent mass with the 6-point
//! rule of degree 4 (Dunavant 1985). The 3-point rule has exactly enough points for the
//! element's 30 deformation modes (5 strains × 3 points × 2 through the thickness, and 15
//! plate + 9 membrane modes at a point pair), so a free element has exactly six zero
//! eigenvalues (tested), and it relieves the shear locking of the full rule.
//!
//! Mass: consistent, or HRZ-lumped with `mass = "lumped"` (the row sum of this element
//! would give its corners no mass).

use super::degenerated::{Curved, Rule, Shape, lump_hrz};
use super::{ShellError, ShellMaterial, validate_section};
use crate::element::ElementMatrices;

/// Natural coordinates (r, s) of the six nodes.
pub const NODES: [(f64, f64); 6] = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.0), (0.5, 0.5), (0.0, 0.5)];

/// Interior 3-point rule of degree 2; weights sum to ½ (the reference triangle's area).
const TRI3: [(f64, f64, f64); 3] =
    [(1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0), (2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0), (1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0)];

/// Dunavant's 6-point rule of degree 4 (IJNME 21, 1985), weights sum to ½.
const TRI6: [(f64, f64, f64); 6] = crate::element::solid::faces::TRI_RULE_6;

/// Quadratic triangle shape functions and derivatives at (r, s).
fn shape(r: f64, s: f64) -> Shape {
    let l1 = 1.0 - r - s;
    let n = vec![
        l1 * (2.0 * l1 - 1.0),
        r * (2.0 * r - 1.0),
        s * (2.0 * s - 1.0),
        4.0 * l1 * r,
        4.0 * r * s,
        4.0 * s * l1,
    ];
    let dxi = vec![-(4.0 * l1 - 1.0), 4.0 * r - 1.0, 0.0, 4.0 * (l1 - r), 4.0 * s, -4.0 * s];
    let deta = vec![-(4.0 * l1 - 1.0), 0.0, 4.0 * s - 1.0, -4.0 * r, 4.0 * r, 4.0 * (l1 - s)];
    Shape { n, dxi, deta }
}

fn element<'a>(
    xyz: &[[f64; 3]; 6],
    h: &[f64; 6],
    offset: f64,
    mat: &'a ShellMaterial,
) -> Result<Curved<'a>, ShellError> {
    for &t in h {
        validate_section(t, offset, mat)?;
    }
    Curved::new(xyz, &NODES, shape, h, offset, mat, &TRI6)
}

/// S6 stiffness and consistent mass in global axes (36 × 36), nodes on the reference surface
/// offset as in `*SHELL SECTION, OFFSET`.
pub fn tri6_offset(
    xyz: &[[f64; 3]; 6],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
) -> Result<ElementMatrices, ShellError> {
    let el = element(xyz, &[h; 6], offset, mat)?;
    let rule: &Rule = &TRI3;
    let k = el.stiffness(rule, &TRI6)?;
    let m = el.mass(&TRI6)?;
    Ok(ElementMatrices { k, m })
}

/// [`tri6_offset`] with a thickness per node (`*SHELL SECTION, NODAL THICKNESS`), h(r, s) =
/// Σ Nᵢ hᵢ; HRZ-lumped mass with `lumped`. Equal to [`tri6_offset`] when all hᵢ are equal.
pub fn tri6_nodal(
    xyz: &[[f64; 3]; 6],
    h: &[f64; 6],
    offset: f64,
    mat: &ShellMaterial,
    lumped: bool,
) -> Result<ElementMatrices, ShellError> {
    let el = element(xyz, h, offset, mat)?;
    let k = el.stiffness(&TRI3, &TRI6)?;
    let m = el.mass(&TRI6)?;
    Ok(ElementMatrices { k, m: if lumped { lump_hrz(&m) } else { m } })
}

/// [`tri6_offset`] with HRZ-lumped mass.
pub fn tri6_lumped(
    xyz: &[[f64; 3]; 6],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
) -> Result<ElementMatrices, ShellError> {
    let mut em = tri6_offset(xyz, h, offset, mat)?;
    em.m = lump_hrz(&em.m);
    Ok(em)
}

/// Stress operator (9 × 36) at the centroid r = s = 1/3, rows (bottom, mid, top) × (σ₁₁,
/// σ₂₂, τ₁₂) in the lamina frame there: e₃ the surface normal, e₁ along ∂x/∂r (side 1–2 for a
/// straight-sided triangle), e₂ = e₃ × e₁.
pub fn tri6_stress_operator(
    xyz: &[[f64; 3]; 6],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
) -> Result<nalgebra::DMatrix<f64>, ShellError> {
    element(xyz, &[h; 6], offset, mat)?.stress_operator(1.0 / 3.0, 1.0 / 3.0)
}

/// The lamina frame (columns e₁, e₂, e₃) at the centroid, as used by the stress operator.
pub fn tri6_frame(
    xyz: &[[f64; 3]; 6],
    h: f64,
    offset: f64,
    mat: &ShellMaterial,
) -> Result<nalgebra::Matrix3<f64>, ShellError> {
    element(xyz, &[h; 6], offset, mat)?.frame(1.0 / 3.0, 1.0 / 3.0)
}
