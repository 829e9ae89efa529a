//! The checked inputs of the element kernels, read from the model: an element's property
//! (the refusal of a wrong one names both), its material constants (CalculiX and Nastran
//! rules), the beam, shell and solid sections, the truss parts, the initial stress σ₀.

use super::beam::BeamMaterial;
use super::transform::element_error;
use super::{beam3, section, shell, solid, transform};
use crate::model::{ElemIdx, Element, ElementType, MatIdx, Material, Model, ModelError, Property};

/// The element's property, which must exist.
pub(super) fn property<'a>(model: &'a Model, el: &Element, wants: &str) -> Result<&'a Property, ModelError> {
    el.property.and_then(|p| model.properties.get(p)).ok_or_else(|| {
        element_error(el, format!("no section or property assigned ({} needs {wants})", el.kind.name()))
    })
}

pub(super) fn wrong_property(el: &Element, wants: &str, got: &Property) -> ModelError {
    let got = match got {
        Property::Beam { .. } => "a *BEAM SECTION",
        Property::Truss { .. } => "a *SOLID SECTION (truss)",
        Property::Mass { .. } => "a *MASS",
        Property::Spring { .. } => "a *SPRING",
        Property::Shell { .. } => "a *SHELL SECTION",
        Property::Matrix(p) => {
            return element_error(
                el,
                format!("{} needs {wants}, but its property is a {}", el.kind.name(), p.card),
            );
        }
        Property::Bar(p) => {
            return element_error(
                el,
                format!("{} needs {wants}, but its property is a {}", el.kind.name(), p.card),
            );
        }
        Property::Plate(p) => {
            return element_error(
                el,
                format!("{} needs {wants}, but its property is a {}", el.kind.name(), p.card),
            );
        }
        Property::Solid { .. } => "a *SOLID SECTION of solid elements (no area)",
        Property::AxialSpring { .. } => "a *SPRING (axial)",
    };
    element_error(el, format!("{} needs {wants}, but its property is {got}", el.kind.name()))
}

/// One material constant an element needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Constant {
    Young,
    Poisson,
    Density,
}

/// A checked material constant: present, finite and in range; errors name the material.
pub(super) fn constant(model: &Model, el: &Element, mat: MatIdx, which: Constant) -> Result<f64, ModelError> {
    let m: &Material = model
        .materials
        .get(mat)
        .ok_or_else(|| element_error(el, format!("material index {mat} is out of range")))?;
    let (value, name, keyword, unit) = match which {
        Constant::Young => (m.young, "Young's modulus E", "*ELASTIC", "Pa"),
        Constant::Poisson => (m.poisson, "Poisson's ratio ν", "*ELASTIC", ""),
        Constant::Density => (m.density, "density ρ", "*DENSITY", "kg/m³"),
    };
    let err = |msg: String| ModelError::new(Some(&m.loc), Some(format!("material {}", m.name)), msg);
    let needed = format!("needed by {} ({})", el.id, el.kind.name());
    let v = value.ok_or_else(|| err(format!("no {name} ({keyword}), {needed}")))?;
    let ok = v.is_finite() && if which == Constant::Poisson { v > -1.0 && v < 0.5 } else { v > 0.0 };
    if !ok {
        let range = if which == Constant::Poisson { "in (−1, 0.5)" } else { "> 0" };
        let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
        return Err(err(format!("{name} = {v}{unit} must be finite and {range} ({needed})")));
    }
    Ok(v)
}

/// A two-node beam's material, section, frame and initial stress σ₀ (Pa), checked.
pub(super) fn beam_parts(
    model: &Model,
    e: ElemIdx,
    size: f64,
) -> Result<(BeamMaterial, section::SectionProps, transform::Frame, f64), ModelError> {
    let el = &model.elements[e];
    let (mat, sec, n1) = beam_section(model, el)?;
    let frame = transform::beam_frame_in(model, e, n1, size)?;
    Ok((mat, sec, frame, finite_prestress(el)?))
}

/// A beam's `*BEAM SECTION`: its material, the section's constants and the orientation n1 as
/// given, checked (B31, B33, B32, B32R).
pub(super) fn beam_section(
    model: &Model,
    el: &Element,
) -> Result<(BeamMaterial, section::SectionProps, [f64; 3]), ModelError> {
    let (material, shape, n1, loc) = match property(model, el, "a *BEAM SECTION")? {
        Property::Beam { material, shape, n1, loc } => (*material, shape, *n1, loc),
        other => return Err(wrong_property(el, "a *BEAM SECTION", other)),
    };
    let young = constant(model, el, material, Constant::Young)?;
    let nu = constant(model, el, material, Constant::Poisson)?;
    let density = constant(model, el, material, Constant::Density)?;
    let sec = section::section_props(shape, nu).map_err(|msg| {
        ModelError::new(
            Some(loc),
            Some(format!("beam section {} of {}", section::shape_name(shape), el.id)),
            msg,
        )
    })?;
    let mat = BeamMaterial { young, shear_modulus: young / (2.0 * (1.0 + nu)), density };
    Ok((mat, sec, n1))
}

/// The element's initial stress σ₀ (Pa, 0 without one), which must be finite.
pub(super) fn finite_prestress(el: &Element) -> Result<f64, ModelError> {
    let sigma = el.prestress.unwrap_or(0.0);
    if !sigma.is_finite() {
        return Err(element_error(el, format!("initial stress σ₀ = {sigma} Pa must be finite")));
    }
    Ok(sigma)
}

/// Thickness, offset and material constants of a shell's `*SHELL SECTION`. A section with
/// NODAL THICKNESS is refused here: only the stiffness and mass of the quadratic shells read
/// it ([`shell_section_nodal`]), and a caller of this one would use a uniform thickness.
pub(super) fn shell_section(
    model: &Model,
    el: &Element,
) -> Result<(f64, f64, shell::ShellMaterial), ModelError> {
    if let Some(Property::Shell { nodal_thickness: true, loc, .. }) =
        el.property.and_then(|p| model.properties.get(p))
    {
        let not = match el.kind {
            ElementType::S8 | ElementType::S8R | ElementType::S6 => {
                "not for shell stresses or the stress stiffness".to_string()
            }
            other => format!("not on {} elements", other.name()),
        };
        return Err(element_error(
            el,
            format!(
                "the thickness per node of *SHELL SECTION, NODAL THICKNESS ({loc}) is read only for the \
                 stiffness and mass of S8, S8R and S6 elements, {not}"
            ),
        ));
    }
    shell_section_nodal(model, el).map(|(t, o, m, _)| (t, o, m))
}

/// A `*SHELL SECTION` read for an element: thickness (m), offset, material, and the
/// thickness at each node (m) when the section says NODAL THICKNESS.
pub(super) type ShellSection = (f64, f64, shell::ShellMaterial, Option<Vec<f64>>);

/// [`shell_section`] with the thickness at each node of the element when the section says
/// NODAL THICKNESS (`*NODAL THICKNESS`, every node must have one): for S8, S8R and S6.
pub(super) fn shell_section_nodal(model: &Model, el: &Element) -> Result<ShellSection, ModelError> {
    let (material, thickness, offset, nodal, loc) = match property(model, el, "a *SHELL SECTION")? {
        Property::Shell { material, thickness, offset, nodal_thickness, loc } => {
            (*material, *thickness, *offset, *nodal_thickness, loc)
        }
        other => return Err(wrong_property(el, "a *SHELL SECTION", other)),
    };
    let nodal = if nodal {
        let h = el
            .nodes
            .iter()
            .map(|&n| {
                model.nodal_thickness.get(&n).copied().ok_or_else(|| {
                    let id = model.nodes.get(n).map_or_else(|| format!("index {n}"), |x| model.node_name(x.id));
                    element_error(
                        el,
                        format!(
                            "{id} has no *NODAL THICKNESS, which the *SHELL SECTION, NODAL THICKNESS at {loc} \
                             needs at every node of its elements"
                        ),
                    )
                })
            })
            .collect::<Result<Vec<f64>, ModelError>>()?;
        Some(h)
    } else {
        None
    };
    let mat = shell::ShellMaterial {
        young: constant(model, el, material, Constant::Young)?,
        poisson: constant(model, el, material, Constant::Poisson)?,
        density: constant(model, el, material, Constant::Density)?,
    };
    Ok((thickness, offset, mat, nodal))
}

/// A Nastran material's constant: present and finite (ρ blank is 0 there).
pub(super) fn nastran_constant(
    model: &Model,
    el: &Element,
    mat: MatIdx,
    which: Constant,
) -> Result<f64, ModelError> {
    let m: &Material = model
        .materials
        .get(mat)
        .ok_or_else(|| element_error(el, format!("material index {mat} is out of range")))?;
    let (value, name) = match which {
        Constant::Young => (m.young, "Young's modulus E"),
        Constant::Poisson => (m.poisson, "Poisson's ratio ν"),
        Constant::Density => (Some(m.density.unwrap_or(0.0)), "density ρ"),
    };
    let err = |msg: String| ModelError::new(Some(&m.loc), Some(format!("material {}", m.name)), msg);
    let v = value.ok_or_else(|| err(format!("no {name}, needed by {} ({})", el.id, el.kind.name())))?;
    if !v.is_finite() {
        return Err(err(format!("{name} = {v} must be finite")));
    }
    Ok(v)
}

/// The material of a solid's `*SOLID SECTION`, every constant checked (the errors name the
/// material and the element).
pub(super) fn solid_section(model: &Model, el: &Element) -> Result<solid::SolidMaterial, ModelError> {
    let wants = "a *SOLID SECTION (material only)";
    let material = match property(model, el, wants)? {
        Property::Solid { material, .. } => *material,
        other => return Err(wrong_property(el, wants, other)),
    };
    Ok(solid::SolidMaterial {
        young: constant(model, el, material, Constant::Young)?,
        poisson: constant(model, el, material, Constant::Poisson)?,
        density: constant(model, el, material, Constant::Density)?,
    })
}

/// The element, its node coordinates and material, with an initial stress refused: its
/// geometric stiffness (which CalculiX adds in a perturbation step) is not implemented
/// for solids, and ignoring it would change K silently.
pub(super) fn solid_input(
    model: &Model,
    e: ElemIdx,
) -> Result<(&Element, Vec<[f64; 3]>, solid::SolidMaterial), ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    if let Some(sigma) = el.prestress.filter(|s| *s != 0.0) {
        return Err(element_error(
            el,
            format!(
                "initial stress σ₀ = {sigma} Pa on a {} element is not implemented (its geometric \
                 stiffness would change K); remove the *INITIAL CONDITIONS, TYPE=STRESS entry",
                el.kind.name()
            ),
        ));
    }
    let mat = solid_section(model, el)?;
    Ok((el, xyz.iter().map(|p| [p.x, p.y, p.z]).collect(), mat))
}

/// A truss's axis, EA (N), density·area (kg/m), initial axial force σ₀A (N) and cable flag,
/// checked.
pub(super) struct TrussParts {
    pub(super) axis: transform::Axis,
    pub(super) ea: f64,
    pub(super) mass_per_length: f64,
    pub(super) tension: f64,
    pub(super) cable: bool,
}

pub(super) fn truss_parts(model: &Model, e: ElemIdx, size: f64) -> Result<TrussParts, ModelError> {
    let el = &model.elements[e];
    let (material, area, cable, loc) = match property(model, el, "a *SOLID SECTION with an area")? {
        Property::Truss { material, area, cable, loc } => (*material, *area, *cable, loc),
        other => return Err(wrong_property(el, "a *SOLID SECTION with an area", other)),
    };
    if !(area.is_finite() && area > 0.0) {
        return Err(ModelError::new(
            Some(loc),
            Some(format!("truss section of {}", el.id)),
            format!("area A = {area} m² must be finite and > 0"),
        ));
    }
    let young = constant(model, el, material, Constant::Young)?;
    let density = constant(model, el, material, Constant::Density)?;
    let sigma = finite_prestress(el)?;
    let axis = transform::element_axis_in(model, e, size)?;
    Ok(TrussParts { axis, ea: young * area, mass_per_length: density * area, tension: sigma * area, cable })
}

/// The prepared B32/B32R element of `e` with its `*BEAM SECTION` and material.
pub(super) fn beam3_of(model: &Model, e: ElemIdx) -> Result<(&Element, beam3::Beam3, f64), ModelError> {
    let (el, xyz) = transform::element_nodes(model, e)?;
    let (mat, sec, n1) = beam_section(model, el)?;
    let sigma = finite_prestress(el)?;
    let x: [[f64; 3]; 3] = std::array::from_fn(|i| [xyz[i].x, xyz[i].y, xyz[i].z]);
    let b = beam3::Beam3::new(&x, n1, &sec, mat).map_err(|msg| element_error(el, msg))?;
    Ok((el, b, sigma * sec.area))
}
