//! Each element kind's stiffness and mass: its checked inputs ([`super::inputs`]) into its
//! kernel (one file per element beside this one), in global axes. [`super::element_matrices_in`]
//! dispatches here.

use super::beam::BeamTheory;
use super::inputs::{
    Constant, TrussParts, beam_parts, beam3_of, nastran_constant, property, shell_section,
    shell_section_nodal, solid_input, truss_parts, wrong_property,
};
use super::quality::shell_quality;
use super::transform::element_error;
use super::{
    ElementMatrices, bar, beam, matrix, plate, point_mass, shell, solid, spring, spring_axial, to_dynamic,
    transform, truss,
};
use crate::model::{
    BarProperty, ElemIdx, ElementType, MatrixProperty, Model, ModelError, PlateProperty, Property, Severity,
};

pub(super) fn beam_element(
    model: &Model,
    e: ElemIdx,
    theory: BeamTheory,
    lumped: bool,
    size: f64,
) -> Result<ElementMatrices, ModelError> {
    let (mat, sec, frame, sigma) = beam_parts(model, e, size)?;
    let (k, m) = beam::beam_global(&mat, &sec, &frame, theory, lumped, sigma * sec.area);
    Ok(ElementMatrices { k: to_dynamic(&k), m: to_dynamic(&m) })
}

/// S4/S4R (MITC4) and S3 (DKT triangle) flat shells with their `*SHELL SECTION`.
pub(super) fn shell_element(model: &Model, e: ElemIdx, lumped: bool) -> Result<ElementMatrices, ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    let (thickness, offset, mat) = shell_section(model, el)?;
    let p = |i: usize| [xyz[i].x, xyz[i].y, xyz[i].z];
    let result = if el.kind == ElementType::S3 {
        shell::tri3_offset(&[p(0), p(1), p(2)], thickness, offset, &mat)
    } else {
        shell::quad4_offset(&[p(0), p(1), p(2), p(3)], thickness, offset, &mat)
    };
    let mut em = result.map_err(|err| element_error(el, err.to_string()))?;
    // A quality check past its error limit (aspect, skew, interior angles) stops the run like
    // the geometric errors of the element itself (VERIFICATION B7).
    if let Some(report) = shell_quality(model, el) {
        if let Some(issue) = report.issues.iter().find(|i| i.severity == Severity::Error) {
            return Err(element_error(el, issue.message.clone()));
        }
    }
    if lumped {
        shell::lump_mass(&mut em);
    }
    Ok(em)
}

pub(super) fn matrix_element(
    model: &Model,
    e: ElemIdx,
    p: &MatrixProperty,
) -> Result<ElementMatrices, ModelError> {
    let (el, _) = transform::element_nodes(model, e)?;
    matrix::matrices(p, el.nodes.len())
        .map_err(|msg| ModelError::new(Some(&p.loc), Some(format!("{} {}", p.card, el.id.0)), msg))
}

pub(super) fn bar_element(
    model: &Model,
    e: ElemIdx,
    p: &BarProperty,
    size: f64,
) -> Result<ElementMatrices, ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    let mat = bar::BarMaterial {
        young: nastran_constant(model, el, p.material, Constant::Young)?,
        shear_modulus: p.shear_modulus,
        density: nastran_constant(model, el, p.material, Constant::Density)?,
    };
    let at = |i: usize| [xyz[i].x, xyz[i].y, xyz[i].z];
    let (k, m) = bar::bar_matrices(p, &mat, at(0), at(1), size)
        .map_err(|msg| ModelError::new(Some(&p.loc), Some(format!("{} {}", p.card, el.id.0)), msg))?;
    Ok(ElementMatrices { k: to_dynamic(&k), m: to_dynamic(&m) })
}

pub(super) fn plate_element(
    model: &Model,
    e: ElemIdx,
    p: &PlateProperty,
) -> Result<ElementMatrices, ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    let young = nastran_constant(model, el, p.material, Constant::Young)?;
    let poisson = nastran_constant(model, el, p.material, Constant::Poisson)?;
    let density = nastran_constant(model, el, p.material, Constant::Density)?;
    let mat =
        plate::PlateMaterial { young, poisson, shear_modulus: young / (2.0 * (1.0 + poisson)), density };
    if let Some(report) = shell_quality(model, el) {
        if let Some(issue) = report.issues.iter().find(|i| i.severity == Severity::Error) {
            return Err(element_error(el, issue.message.clone()));
        }
    }
    let pts: Vec<[f64; 3]> = xyz.iter().map(|v| [v.x, v.y, v.z]).collect();
    plate::plate_matrices(p, &mat, &pts).map_err(|msg| element_error(el, format!("{}: {msg}", p.card)))
}

/// A solid element (`solid`), 3 DOFs per node.
pub(super) fn solid_element(model: &Model, e: ElemIdx, lumped: bool) -> Result<ElementMatrices, ModelError> {
    let (el, xyz, mat) = solid_input(model, e)?;
    solid::solid_matrices(el.kind, &xyz, &mat, lumped).map_err(|err| element_error(el, err.to_string()))
}

pub(super) fn truss_element(
    model: &Model,
    e: ElemIdx,
    lumped: bool,
    size: f64,
    check_cable: bool,
) -> Result<ElementMatrices, ModelError> {
    let el = &model.elements[e];
    let TrussParts { axis, ea, mass_per_length, tension, cable } = truss_parts(model, e, size)?;
    if check_cable && cable && tension <= 0.0 {
        return Err(element_error(
            el,
            format!("cable without pretension (T = {tension} N); a cable needs T > 0 in a modal step"),
        ));
    }
    let k = truss::truss_stiffness(&axis.t, axis.length, ea, tension);
    let m = truss::truss_mass(mass_per_length * axis.length, lumped);
    Ok(ElementMatrices { k: to_dynamic(&k), m: to_dynamic(&m) })
}

pub(super) fn mass_element(model: &Model, e: ElemIdx) -> Result<ElementMatrices, ModelError> {
    let (el, _) = transform::element_nodes(model, e)?;
    let (mass, rotary, loc) = match property(model, el, "a *MASS")? {
        Property::Mass { mass, rotary, loc } => (*mass, *rotary, loc),
        other => return Err(wrong_property(el, "a *MASS", other)),
    };
    let m = point_mass::point_mass_matrix(mass, rotary)
        .map_err(|msg| ModelError::new(Some(loc), Some(format!("mass of {}", el.id)), msg))?;
    Ok(ElementMatrices {
        k: nalgebra::DMatrix::zeros(6, 6),
        m: nalgebra::DMatrix::from_column_slice(6, 6, m.as_slice()),
    })
}

pub(super) fn spring_element(model: &Model, e: ElemIdx) -> Result<ElementMatrices, ModelError> {
    let (el, _) = transform::element_nodes(model, e)?;
    let (dof1, dof2, stiffness, loc) = match property(model, el, "a *SPRING")? {
        Property::Spring { dof1, dof2, stiffness, loc } => (*dof1, *dof2, *stiffness, loc),
        other => return Err(wrong_property(el, "a *SPRING", other)),
    };
    let k = spring::check_stiffness(stiffness)
        .map_err(|msg| ModelError::new(Some(loc), Some(format!("spring of {}", el.id)), msg))?;
    let kmat = if el.kind == ElementType::Spring1 {
        spring::spring1_stiffness(dof1, k)
    } else {
        let dof2 = dof2.ok_or_else(|| {
            ModelError::new(
                Some(loc),
                Some(format!("spring of {}", el.id)),
                "SPRING2 needs a DOF at each node (the second DOF is missing)",
            )
        })?;
        spring::spring2_stiffness(dof1, dof2, k)
    };
    let n = kmat.nrows();
    Ok(ElementMatrices { k: kmat, m: nalgebra::DMatrix::zeros(n, n) })
}

/// S8R/S8 (8-node) and S6 (6-node) curved shells with their `*SHELL SECTION`
/// (`shell::quad8`, `shell::tri6`); lumped mass is HRZ (the row sum fails for them).
pub(super) fn quadratic_shell_element(
    model: &Model,
    e: ElemIdx,
    lumped: bool,
) -> Result<ElementMatrices, ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    let (thickness, offset, mat, nodal) = shell_section_nodal(model, el)?;
    let p: Vec<[f64; 3]> = xyz.iter().map(|v| [v.x, v.y, v.z]).collect();
    if let Some(h) = nodal {
        let result = if el.kind == ElementType::S6 {
            let x: [[f64; 3]; 6] = std::array::from_fn(|i| p[i]);
            shell::tri6::tri6_nodal(&x, &std::array::from_fn(|i| h[i]), offset, &mat, lumped)
        } else {
            let x: [[f64; 3]; 8] = std::array::from_fn(|i| p[i]);
            let reduced = el.kind == ElementType::S8R;
            shell::quad8::quad8_nodal(&x, &std::array::from_fn(|i| h[i]), offset, &mat, reduced, lumped)
        };
        return result.map_err(|err| element_error(el, err.to_string()));
    }
    let result = if el.kind == ElementType::S6 {
        let x: [[f64; 3]; 6] = std::array::from_fn(|i| p[i]);
        if lumped {
            shell::tri6::tri6_lumped(&x, thickness, offset, &mat)
        } else {
            shell::tri6::tri6_offset(&x, thickness, offset, &mat)
        }
    } else {
        let x: [[f64; 3]; 8] = std::array::from_fn(|i| p[i]);
        let reduced = el.kind == ElementType::S8R;
        if lumped {
            shell::quad8::quad8_lumped(&x, thickness, offset, &mat, reduced)
        } else {
            shell::quad8::quad8_offset(&x, thickness, offset, &mat, reduced)
        }
    };
    result.map_err(|err| element_error(el, err.to_string()))
}

/// B32 and B32R quadratic Timoshenko beams (both with the 2-point stiffness: see `beam3`).
pub(super) fn beam3_element(model: &Model, e: ElemIdx, lumped: bool) -> Result<ElementMatrices, ModelError> {
    let (_, b, axial_n) = beam3_of(model, e)?;
    Ok(ElementMatrices { k: b.stiffness(true, axial_n), m: b.mass(lumped) })
}

/// SPRINGA: axial spring along the line between its nodes (`spring_axial`).
pub(super) fn springa_element(model: &Model, e: ElemIdx, size: f64) -> Result<ElementMatrices, ModelError> {
    let el = &model.elements[e];
    let (stiffness, loc) = match property(model, el, "a *SPRING")? {
        Property::AxialSpring { stiffness, loc } => (*stiffness, loc),
        other => return Err(wrong_property(el, "a *SPRING", other)),
    };
    let k = spring::check_stiffness(stiffness)
        .map_err(|msg| ModelError::new(Some(loc), Some(format!("spring of {}", el.id)), msg))?;
    // The direction is the line between the nodes: coincident nodes have none.
    let axis = transform::element_axis_in(model, e, size)?;
    let kmat = spring_axial::springa_stiffness(&axis.t, k);
    Ok(ElementMatrices { k: kmat, m: nalgebra::DMatrix::zeros(12, 12) })
}
