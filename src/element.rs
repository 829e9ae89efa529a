//! Element matrices: one element kind per file, the coordinate transform on its own.
//!
//! Every element returns its stiffness and mass in **global** axes, with 6 DOFs per node
//! (ux uy uz rx ry rz) for each of its nodes in order, so assembly needs to know nothing
//! about element kinds. Stiffness includes the geometric stiffness of any pretension
//! (the modal step is taken about the pretensioned state).
//!
//! Entry point: [`element_matrices`] (dispatch on the element type; a new kind is one more
//! match arm and one more file), [`element_warnings`] per element and [`model_warnings`] once
//! per model; for prestressed modes (issue #19) [`static_stress`] and [`stress_stiffness`]
//! (the stress state of a static solution and its K_σ, see `crate::statics`). Files:
//! `transform` (frame and 12 × 12 rotation), `section` (cross-section properties), `beam`
//! (B31/B33), `beam3` (B32/B32R), `truss` (T3D2 with pretension),
//! `point_mass` (MASS), `spring` (SPRING1/SPRING2), `spring_axial` (SPRINGA), `shell` (S4/S4R
//! MITC4, S3 DKT, and `shell::quad8` S8/S8R, `shell::tri6` S6), `drilling` (beam ends held
//! only by shell drilling stiffness) and `solid` (C3D4, C3D6, C3D8, C3D8I, C3D8R, C3D10,
//! C3D15, C3D20, C3D20R). The glue between the model and those kernels is split by concern:
//! `inputs` (the checked property, material, section and initial stress of an element),
//! `build` (each kind's matrices from its inputs, called by the dispatch here), `quality`
//! (shell mesh quality), `recovery` (stress and section-force operators) and `prestress`
//! (issue #19). The user-facing tables: `assets/manual/elements-shell-beam.md` and
//! `assets/manual/elements-solid.md`.
//!
//! Solid elements carry no rotations: their matrices have **3 DOFs per node** (ux uy uz),
//! 3n × 3n for n nodes, and the assembly tells the two layouts apart by the size
//! ([`ElementMatrices::dofs_per_node`]).

use nalgebra::DMatrix;

/// Stiffness and mass of one element in global axes, 6 DOFs per node (ux uy uz rx ry rz),
/// or 3 (ux uy uz) for solid elements.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementMatrices {
    /// Stiffness (N/m, N, N·m/rad blocks), size 6n × 6n (3n × 3n for solids).
    pub k: DMatrix<f64>,
    /// Mass (kg, kg·m, kg·m² blocks), size 6n × 6n (3n × 3n for solids).
    pub m: DMatrix<f64>,
}

impl ElementMatrices {
    /// DOFs per node of an element with `nodes` nodes: 3 (translations only, the solids)
    /// when the matrices are 3n × 3n, else 6.
    pub fn dofs_per_node(&self, nodes: usize) -> usize {
        if nodes > 0 && self.k.nrows() == 3 * nodes { 3 } else { 6 }
    }
}

pub mod bar;
pub mod beam;
pub mod beam3;
mod build;
pub mod drilling;
mod inputs;
pub mod matrix;
pub mod plate;
pub mod point_mass;
mod prestress;
mod quality;
mod recovery;
pub mod section;
pub mod shell;
pub mod solid;
pub mod spring;
pub mod spring_axial;
pub mod transform;
pub mod truss;

pub use prestress::{
    ElementStress, element_matrices_preloaded, initial_stress, is_cable, static_stress, stress_stiffness,
};
pub use quality::{MeshQuality, QualityExtreme, mesh_quality};
pub use recovery::{beam3_section_force_operator, shell_stress_operator, solid_stress_operator};

use crate::model::{Diagnostic, ElemIdx, ElementType, MassFormulation, Model, ModelError, Property};
use beam::BeamTheory;
use build::{
    bar_element, beam_element, beam3_element, mass_element, matrix_element, plate_element,
    quadratic_shell_element, shell_element, solid_element, spring_element, springa_element, truss_element,
};
use quality::shell_quality;

/// Stiffness and mass of element `e` of `model` in global axes (6 DOFs per node, nodes in
/// element order), with the model's mass formulation. Dispatches on the element type; the
/// property must be of the matching kind.
pub fn element_matrices(model: &Model, e: ElemIdx) -> Result<ElementMatrices, ModelError> {
    element_matrices_in(model, e, model.size())
}

/// [`element_matrices`] with the model's length scale ([`Model::size`], the reference of the
/// zero-length check) computed once by the caller: the loops over all elements use this, as
/// the bounding box is a pass over every node.
pub fn element_matrices_in(model: &Model, e: ElemIdx, size: f64) -> Result<ElementMatrices, ModelError> {
    let el = model
        .elements
        .get(e)
        .ok_or_else(|| ModelError::new(None, None, format!("element index {e} is out of range")))?;
    // Properties that carry their own formulation (Nastran cards) decide before the type.
    match el.property.and_then(|p| model.properties.get(p)) {
        Some(Property::Matrix(p)) => return matrix_element(model, e, p),
        Some(Property::Bar(p)) => return bar_element(model, e, p, size),
        Some(Property::Plate(p)) => return plate_element(model, e, p),
        _ => {}
    }
    let lumped = model.mass_formulation == MassFormulation::Lumped;
    match el.kind {
        ElementType::B31 => beam_element(model, e, BeamTheory::Timoshenko, lumped, size),
        ElementType::B33 => beam_element(model, e, BeamTheory::EulerBernoulli, lumped, size),
        ElementType::T3D2 => truss_element(model, e, lumped, size, true),
        ElementType::Mass => mass_element(model, e),
        ElementType::Spring1 | ElementType::Spring2 => spring_element(model, e),
        ElementType::S4 | ElementType::S4R | ElementType::S3 => shell_element(model, e, lumped),
        ElementType::C3D4
        | ElementType::C3D6
        | ElementType::C3D8
        | ElementType::C3D8I
        | ElementType::C3D8R
        | ElementType::C3D10
        | ElementType::C3D15
        | ElementType::C3D20
        | ElementType::C3D20R => solid_element(model, e, lumped),
        ElementType::S8R | ElementType::S8 | ElementType::S6 => quadratic_shell_element(model, e, lumped),
        ElementType::B32 | ElementType::B32R => beam3_element(model, e, lumped),
        ElementType::SpringA => springa_element(model, e, size),
    }
}

/// Warnings about an element whose matrices are valid but probably not what was meant
/// (compressive prestress in a truss, initial stress on a mass or spring where it has no
/// effect; beams take it as an axial force N = σ₀·A with its geometric stiffness). Call it beside
/// [`element_matrices`] and add the result to the model's warnings.
pub fn element_warnings(model: &Model, e: ElemIdx) -> Vec<Diagnostic> {
    let Some(el) = model.elements.get(e) else { return Vec::new() };
    if el.kind.is_solid() {
        // initial stress on a solid is an error in `element_matrices`; nothing to warn about
        return Vec::new();
    }
    if matches!(el.kind, ElementType::S4 | ElementType::S4R | ElementType::S3) {
        return shell_quality(model, el).map(|r| r.diagnostics(Some(&el.loc), el.id)).unwrap_or_default();
    }
    let Some(sigma) = el.prestress.filter(|s| *s != 0.0) else { return Vec::new() };
    let warn = |msg: String| vec![Diagnostic::warning(Some(&el.loc), Some(el.id.to_string()), msg)];
    match (el.kind, el.property.and_then(|p| model.properties.get(p))) {
        (ElementType::T3D2, Some(Property::Truss { area, cable: false, .. })) if sigma < 0.0 => {
            warn(format!(
                "compressive prestress (T = {} N) gives a negative lateral geometric stiffness T/L; \
             the matrices are used as they are",
                sigma * area
            ))
        }
        (
            ElementType::T3D2 | ElementType::B31 | ElementType::B33 | ElementType::B32 | ElementType::B32R,
            _,
        ) => Vec::new(),
        (kind, _) => warn(format!(
            "initial stress σ₀ = {sigma} Pa on a {} element is ignored (it has no axial force)",
            kind.name()
        )),
    }
}

/// Warnings about the model as a whole (not one element): beam ends whose rotation about a
/// shell's normal is held only by the shells' drilling penalty ([`drilling`]). Call it once
/// per model beside [`element_warnings`].
pub fn model_warnings(model: &Model) -> Vec<Diagnostic> {
    drilling::drilling_only_beam_ends(model)
}

fn to_dynamic(a: &transform::Mat12) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_column_slice(12, 12, a.as_slice())
}
