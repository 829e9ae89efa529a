//! Issue #19: the stress (geometric) stiffness of a static state. The stress resultants of an
//! element ([`ElementStress`]) from its initial stress or a static solution, and their K_σ.

use nalgebra::DMatrix;

use super::beam::BeamTheory;
use super::build::truss_element;
use super::inputs::{beam_parts, beam3_of, shell_section, solid_input, truss_parts};
use super::transform::element_error;
use super::{ElementMatrices, beam, element_matrices_in, shell, to_dynamic, transform, truss};
use crate::model::{ElemIdx, Element, ElementType, MassFormulation, Model, ModelError, Property};

mod shell8;
mod solid;

/// The stress resultants an element's stress stiffness is made of.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum ElementStress {
    /// No stress stiffness: point masses and springs (and an element the static state does
    /// not strain).
    None,
    /// Axial force (N, tension positive), constant along the element: T3D2, B31, B33.
    Axial(f64),
    /// Axial force (N, tension positive) at the three Gauss points ξ = −√⅗, 0, √⅗ of a
    /// B32/B32R.
    Axial3([f64; 3]),
    /// Membrane stress resultants (Nxx, Nyy, Nxy) (N/m, tension positive) of an S4/S4R at its
    /// 2 × 2 Gauss points ((−,−), (+,−), (+,+), (−,+) at ±1/√3) or of an S3 (one, constant),
    /// in the element frame (e1, e2 of `shell::quad_frame` / `shell::tri_frame`); of an S8/S8R/S6
    /// at the points of its in-plane stiffness rule (3 × 3, 2 × 2, 3), in each point's lamina
    /// frame (`prestress::shell8`).
    Membrane(Vec<[f64; 3]>),
    /// Cauchy stress (σxx, σyy, σzz, τxy, τxz, τyz) (Pa, global axes) of a solid at the points
    /// of its stiffness rule (the mean stress, one value, for C3D8R; `prestress::solid`).
    Solid(Vec<[f64; 6]>),
}

/// [`element_matrices_in`] without the requirement that a cable (`*NO COMPRESSION`) carry an
/// initial tension: for a prestressed analysis, whose caller checks the cable's total tension
/// (initial plus static, [`initial_stress`] + [`static_stress`]) instead.
pub fn element_matrices_preloaded(
    model: &Model,
    e: ElemIdx,
    size: f64,
) -> Result<ElementMatrices, ModelError> {
    match model.elements.get(e).map(|el| el.kind) {
        Some(ElementType::T3D2) => {
            truss_element(model, e, model.mass_formulation == MassFormulation::Lumped, size, false)
        }
        _ => element_matrices_in(model, e, size),
    }
}

/// True when element `e` is a cable (a T3D2 with `*NO COMPRESSION`).
pub fn is_cable(model: &Model, e: ElemIdx) -> bool {
    let Some(el) = model.elements.get(e) else { return false };
    el.kind == ElementType::T3D2
        && matches!(
            el.property.and_then(|p| model.properties.get(p)),
            Some(Property::Truss { cable: true, .. })
        )
}

/// The stress state of `*INITIAL CONDITIONS, TYPE=STRESS` on element `e` (N = σ₀·A on trusses
/// and beams), the part [`element_matrices`](super::element_matrices) already includes in K.
pub fn initial_stress(model: &Model, e: ElemIdx, size: f64) -> Result<ElementStress, ModelError> {
    let el = model
        .elements
        .get(e)
        .ok_or_else(|| ModelError::new(None, None, format!("element index {e} is out of range")))?;
    if el.prestress.is_none_or(|s| s == 0.0) {
        return Ok(ElementStress::None);
    }
    Ok(match el.kind {
        ElementType::T3D2 => ElementStress::Axial(truss_parts(model, e, size)?.tension),
        ElementType::B31 | ElementType::B33 => {
            let (_, sec, _, sigma) = beam_parts(model, e, size)?;
            ElementStress::Axial(sigma * sec.area)
        }
        ElementType::B32 | ElementType::B32R => ElementStress::Axial3([beam3_of(model, e)?.2; 3]),
        _ => ElementStress::None,
    })
}

/// The stress resultants of element `e` in the linear static state whose displacements at
/// the element's nodes are `u` (6 per node, global axes, m and rad; the initial stress not
/// included): the axial force EA·ε of trusses and two-node beams (of the centroidal line),
/// at the Gauss points of B32/B32R, the membrane resultants of S4/S4R/S3 at their points,
/// the stress of solids at the points of their stiffness rule (`prestress::solid`).
/// the membrane resultants of S8/S8R/S6 at the points of their in-plane stiffness rule
/// (`prestress::shell8`). Point masses and springs have none. A loaded offset shell is
/// refused (not verified yet).
pub fn static_stress(model: &Model, e: ElemIdx, u: &[f64], size: f64) -> Result<ElementStress, ModelError> {
    let el = model
        .elements
        .get(e)
        .ok_or_else(|| ModelError::new(None, None, format!("element index {e} is out of range")))?;
    let dofs = if el.kind.is_solid() { 3 } else { 6 };
    if u.len() != dofs * el.nodes.len() {
        return Err(element_error(
            el,
            format!("static state of {} DOFs for {} nodes", u.len(), el.nodes.len()),
        ));
    }
    let strained = u.iter().any(|v| *v != 0.0);
    // Nastran cards carry their own formulation: masses and scalar springs (a matrix) have no
    // stress stiffness; bars and plates have one that is not implemented.
    match el.property.and_then(|p| model.properties.get(p)) {
        Some(Property::Bar(p)) if strained => return Err(not_prestressable(el, &p.card)),
        Some(Property::Plate(p)) if strained => return Err(not_prestressable(el, &p.card)),
        Some(Property::Matrix(_) | Property::Bar(_) | Property::Plate(_)) => return Ok(ElementStress::None),
        _ => {}
    }
    Ok(match el.kind {
        ElementType::T3D2 => {
            let p = truss_parts(model, e, size)?;
            ElementStress::Axial(truss::truss_axial_force(&p.axis.t, p.axis.length, p.ea, u))
        }
        ElementType::B31 | ElementType::B33 => {
            let (mat, sec, frame, _) = beam_parts(model, e, size)?;
            ElementStress::Axial(beam::beam_axial_force(mat.young, &sec, &frame, u))
        }
        ElementType::B32 | ElementType::B32R => ElementStress::Axial3(beam3_of(model, e)?.1.axial_forces(u)),
        ElementType::Mass | ElementType::Spring1 | ElementType::Spring2 | ElementType::SpringA => {
            ElementStress::None
        }
        ElementType::C3D4
        | ElementType::C3D6
        | ElementType::C3D8
        | ElementType::C3D8I
        | ElementType::C3D8R
        | ElementType::C3D10
        | ElementType::C3D15
        | ElementType::C3D20
        | ElementType::C3D20R => {
            if !strained {
                return Ok(ElementStress::None);
            }
            let (el, xyz, mat) = solid_input(model, e)?;
            ElementStress::Solid(
                solid::point_stresses(el.kind, &xyz, &mat, u)
                    .map_err(|err| element_error(el, err.to_string()))?,
            )
        }
        ElementType::S4 | ElementType::S4R | ElementType::S3 => {
            let (el, xyz) = transform::element_nodes(model, e)?;
            let (thickness, offset, mat) = shell_section(model, el)?;
            if offset != 0.0 && strained {
                return Err(offset_refused(el, offset));
            }
            let p = |i: usize| [xyz[i].x, xyz[i].y, xyz[i].z];
            let result = if el.kind == ElementType::S3 {
                shell::tri3_membrane_resultants(&[p(0), p(1), p(2)], thickness, offset, &mat, u)
            } else {
                shell::quad4_membrane_resultants(&[p(0), p(1), p(2), p(3)], thickness, offset, &mat, u)
            };
            ElementStress::Membrane(result.map_err(|err| element_error(el, err.to_string()))?)
        }
        ElementType::S8R | ElementType::S8 | ElementType::S6 => {
            if !strained {
                return Ok(ElementStress::None);
            }
            let (el, xyz) = transform::element_nodes(model, e)?;
            let (thickness, offset, mat) = shell_section(model, el)?;
            if offset != 0.0 {
                return Err(offset_refused(el, offset));
            }
            let xyz: Vec<[f64; 3]> = xyz.iter().map(|p| [p.x, p.y, p.z]).collect();
            ElementStress::Membrane(
                shell8::membrane_resultants(el.kind, &xyz, thickness, &mat, u)
                    .map_err(|err| element_error(el, err))?,
            )
        }
    })
}

/// The refusal of a loaded offset shell (see [`static_stress`]).
fn offset_refused(el: &Element, offset: f64) -> ModelError {
    element_error(
        el,
        format!(
            "the static state strains this {} shell with a *SHELL SECTION OFFSET of {offset}: the stress \
             stiffness of offset shells is not verified yet and is refused",
            el.kind.name()
        ),
    )
}

/// The refusal of a loaded Nastran bar or plate (see [`static_stress`]).
fn not_prestressable(el: &Element, card: &str) -> ModelError {
    element_error(
        el,
        format!(
            "the static state strains this {card} element, and the stress stiffness of Nastran {card} \
             elements is not implemented yet: prestressed modes of models whose {card} elements carry \
             load are refused"
        ),
    )
}

/// The stress (geometric) stiffness K_σ (6n × 6n, global; 3n × 3n for solids) of element `e` carrying the
/// stress state `s`: trusses (N/L)(I − t tᵀ) on the translations ([`truss::truss_geometric`]);
/// two-node beams the consistent N ∫ v'² dx of their own shape functions plus the Wagner
/// torsion term N·Ip/(A·L) ([`beam::beam_geometric_global`]); B32/B32R the same form at their
/// Gauss points ([`beam3::Beam3::geometric`](super::beam3::Beam3::geometric)); S4/S4R/S3 shells the membrane form
/// ∫ Σ N_αβ (∂u/∂x_α)·(∂u/∂x_β) dA over all three displacement components of the flat
/// element (bilinear / linear interpolation; the rotations do not enter); solids
/// δ_ij ∫ ∇N_aᵀ σ ∇N_b dV with their stiffness rule (`prestress::solid`); S8/S8R/S6 the
/// membrane form on the curved mid-surface (`prestress::shell8`). For beams only the
/// axial force enters: end moments and
/// shear forces of the static state do not (the usual first-order stress stiffness of
/// frames, exact for columns and cables, an approximation for beams bent by the preload).
pub fn stress_stiffness(
    model: &Model,
    e: ElemIdx,
    s: &ElementStress,
    size: f64,
) -> Result<DMatrix<f64>, ModelError> {
    let el = model
        .elements
        .get(e)
        .ok_or_else(|| ModelError::new(None, None, format!("element index {e} is out of range")))?;
    let n = if el.kind.is_solid() { 3 } else { 6 } * el.nodes.len();
    Ok(match (el.kind, s) {
        (_, ElementStress::None) => DMatrix::zeros(n, n),
        (ElementType::T3D2, ElementStress::Axial(force)) => {
            let p = truss_parts(model, e, size)?;
            to_dynamic(&truss::truss_geometric(&p.axis.t, p.axis.length, *force))
        }
        (ElementType::B31 | ElementType::B33, ElementStress::Axial(force)) => {
            let theory =
                if el.kind == ElementType::B31 { BeamTheory::Timoshenko } else { BeamTheory::EulerBernoulli };
            let (mat, sec, frame, _) = beam_parts(model, e, size)?;
            to_dynamic(&beam::beam_geometric_global(&mat, &sec, &frame, theory, *force))
        }
        (ElementType::B32 | ElementType::B32R, ElementStress::Axial3(forces)) => {
            beam3_of(model, e)?.1.geometric(forces)
        }
        (ElementType::S4 | ElementType::S4R | ElementType::S3, ElementStress::Membrane(res)) => {
            let (el, xyz) = transform::element_nodes(model, e)?;
            let (thickness, offset, mat) = shell_section(model, el)?;
            let p = |i: usize| [xyz[i].x, xyz[i].y, xyz[i].z];
            let result = if el.kind == ElementType::S3 {
                shell::tri3_stress_stiffness(&[p(0), p(1), p(2)], thickness, offset, &mat, res)
            } else {
                shell::quad4_stress_stiffness(&[p(0), p(1), p(2), p(3)], thickness, offset, &mat, res)
            };
            result.map_err(|err| element_error(el, err.to_string()))?
        }
        (ElementType::S8R | ElementType::S8 | ElementType::S6, ElementStress::Membrane(res)) => {
            let (el, xyz) = transform::element_nodes(model, e)?;
            let xyz: Vec<[f64; 3]> = xyz.iter().map(|p| [p.x, p.y, p.z]).collect();
            shell8::geometric(el.kind, &xyz, res).map_err(|err| element_error(el, err))?
        }
        (kind, ElementStress::Solid(stresses)) if kind.is_solid() => {
            let (el, xyz, _) = solid_input(model, e)?;
            solid::geometric(el.kind, &xyz, stresses).map_err(|err| element_error(el, err.to_string()))?
        }
        (kind, s) => {
            return Err(element_error(
                el,
                format!("no stress stiffness of a {} for the stress state {s:?}", kind.name()),
            ));
        }
    })
}
