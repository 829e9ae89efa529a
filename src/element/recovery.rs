//! Output recovery operators on an element's nodal displacements: shell and solid stresses
//! at the centroid, the three-point section forces of B32/B32R.

use nalgebra::DMatrix;

use super::inputs::{beam3_of, shell_section, solid_input};
use super::transform::element_error;
use super::{shell, solid, transform};
use crate::model::{ElemIdx, ElementType, Model, ModelError};

/// The stress operator of shell element `e` (see [`shell::stress`]): S (9 × 6n) with rows
/// (bottom, mid, top) × (σxx, σyy, τxy) at the centroid in the element frame, σ = S u_e.
pub fn shell_stress_operator(model: &Model, e: ElemIdx) -> Result<DMatrix<f64>, ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    if matches!(el.kind, ElementType::S8R | ElementType::S8 | ElementType::S6) {
        return quadratic_shell_stress_operator(model, e);
    }
    if !matches!(el.kind, ElementType::S3 | ElementType::S4 | ElementType::S4R) {
        return Err(element_error(
            el,
            format!("shell stresses need a shell element, not {}", el.kind.name()),
        ));
    }
    let (thickness, offset, mat) = shell_section(model, el)?;
    let p = |i: usize| [xyz[i].x, xyz[i].y, xyz[i].z];
    let result = if el.kind == ElementType::S3 {
        shell::tri3_stress_operator(&[p(0), p(1), p(2)], thickness, offset, &mat)
    } else {
        shell::quad4_stress_operator(&[p(0), p(1), p(2), p(3)], thickness, offset, &mat)
    };
    result.map_err(|err| element_error(el, err.to_string()))
}

/// The stress operator of solid element `e` (see [`solid::stress_operator`]): S (6 × 3n),
/// (σxx, σyy, σzz, τxy, τxz, τyz) at the centroid in global axes (Pa) = S u_e, u_e the
/// element's nodal displacements (3 per node, m).
pub fn solid_stress_operator(model: &Model, e: ElemIdx) -> Result<DMatrix<f64>, ModelError> {
    let (el, _) = transform::element_nodes(model, e)?;
    if !el.kind.is_solid() {
        return Err(element_error(
            el,
            format!("solid stresses need a solid element, not {}", el.kind.name()),
        ));
    }
    let (el, xyz, mat) = solid_input(model, e)?;
    solid::stress_operator(el.kind, &xyz, &mat).map_err(|err| element_error(el, err.to_string()))
}

/// The stress operator of an S8R/S8/S6 element (9 × 6n, see [`shell_stress_operator`]): at
/// the centroid, in the lamina frame there (`shell::quad8::quad8_stress_operator`).
fn quadratic_shell_stress_operator(model: &Model, e: ElemIdx) -> Result<DMatrix<f64>, ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    let (thickness, offset, mat) = shell_section(model, el)?;
    let p: Vec<[f64; 3]> = xyz.iter().map(|v| [v.x, v.y, v.z]).collect();
    let result = if el.kind == ElementType::S6 {
        shell::tri6::tri6_stress_operator(&std::array::from_fn(|i| p[i]), thickness, offset, &mat)
    } else {
        shell::quad8::quad8_stress_operator(&std::array::from_fn(|i| p[i]), thickness, offset, &mat)
    };
    result.map_err(|err| element_error(el, err.to_string()))
}

/// Section forces of a B32/B32R element as an 18 × 18 operator on its global DOFs (nodes in
/// element order): rows (N, V1, V2, T, M1, M2) at end 1, the middle node and end 2, in the
/// frame (t, n1, n2) of the given orientation vector at each point; see
/// [`beam3::Beam3::section_force_operator`](super::beam3::Beam3::section_force_operator). (N, m and N·m per m and rad.)
pub fn beam3_section_force_operator(model: &Model, e: ElemIdx) -> Result<DMatrix<f64>, ModelError> {
    let el = model
        .elements
        .get(e)
        .ok_or_else(|| ModelError::new(None, None, format!("element index {e} is out of range")))?;
    if !matches!(el.kind, ElementType::B32 | ElementType::B32R) {
        return Err(element_error(
            el,
            format!("the three-point section forces are for B32/B32R beams, not for {}", el.kind.name()),
        ));
    }
    let (_, b, _) = beam3_of(model, e)?;
    Ok(b.section_force_operator())
}
