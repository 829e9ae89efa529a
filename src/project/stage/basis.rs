//! The basis stage: the coefficients of every `[[output]]` (nodal, reactions, base forces,
//! section forces, beam and shell stresses) on the elements the parse stage selected, and
//! the modal basis the response engines take.

use super::modes::{all_element_matrices, with_mass};
use super::parse::{beam_point, beam_stress_elements, section_force_elements, shell_stress_elements};
use crate::modal::{ModalBasis, OutputCoefficients};
use crate::model::{Model, NodeIdx};
use crate::modes::ModalAnalysis;
use crate::project::ProjectError;
use crate::project::file::{OutputQuantity, OutputSpec, OutputTarget, Project, SectionComponent};

/// Basis stage: the output coefficients of every `[[output]]` and the modal basis (flexible
/// modes), and the `limit` of the `[[output]]` behind each output of the basis (same order
/// as `ModalBasis::outputs`), for the critical-outputs ranking.
pub fn basis_stage(
    project: &Project,
    model: &Model,
    analysis: &ModalAnalysis,
) -> Result<(ModalBasis, Vec<Option<f64>>), ProjectError> {
    let input = |e: crate::model::ModelError| ProjectError::output(e);
    let mut reactions: Option<Vec<OutputCoefficients>> = None;
    let mut outs = Vec::new();
    let mut limits = Vec::new();
    for o in &project.outputs {
        if o.quantity == OutputQuantity::SectionForce {
            outs.extend(section_force_outputs(project, model, analysis, o)?);
            limits.resize(outs.len(), o.limit);
            continue;
        }
        if o.quantity == OutputQuantity::ShellStress {
            outs.extend(shell_stress_outputs(project, model, analysis, o)?);
            limits.resize(outs.len(), o.limit);
            continue;
        }
        if o.quantity == OutputQuantity::BeamStress {
            outs.extend(beam_stress_outputs(project, model, analysis, o)?);
            limits.resize(outs.len(), o.limit);
            continue;
        }
        let nodes: Vec<NodeIdx> = match &o.target {
            OutputTarget::Node(id) => model.node_index(*id).into_iter().collect(),
            OutputTarget::Nset(s) => model.node_set(s).map(std::borrow::Cow::into_owned).unwrap_or_default(),
            OutputTarget::Base | OutputTarget::Element(_) | OutputTarget::Elset(_) => Vec::new(),
        };
        let several = nodes.len() > 1;
        let label = |node: NodeIdx, dof: crate::model::Dof| {
            let d = crate::assembly::dof_name(dof);
            if several {
                format!("{} node {} {d}", o.name, model.nodes[node].id.0)
            } else {
                format!("{} {d}", o.name)
            }
        };
        match o.quantity {
            OutputQuantity::Displacement | OutputQuantity::Rotation | OutputQuantity::Acceleration => {
                for &n in &nodes {
                    for &d in &o.dofs {
                        let mut c = crate::outputs::nodal(
                            model,
                            analysis,
                            n,
                            d,
                            o.quantity == OutputQuantity::Acceleration,
                        )
                        .map_err(input)?;
                        c.name = label(n, d);
                        outs.push(c);
                    }
                }
            }
            OutputQuantity::Reaction | OutputQuantity::BaseForce => {
                if reactions.is_none() {
                    // a prestressed model's reactions take the K + K_σ its modes were solved with
                    let prepared = with_mass(project, model)?;
                    let elems =
                        prepared.preload.is_some().then(|| all_element_matrices(&prepared)).transpose()?;
                    reactions = Some(
                        crate::outputs::reactions_with(model, analysis, elems.as_deref()).map_err(input)?,
                    );
                }
                let all = reactions.as_deref().unwrap_or_default();
                if o.quantity == OutputQuantity::BaseForce {
                    for &d in &o.dofs {
                        let want = format!("base {}", ["Fx", "Fy", "Fz", "Mx", "My", "Mz"][d.index()]);
                        if let Some(c) = all.iter().find(|c| c.name == want) {
                            let mut c = c.clone();
                            c.name = format!("{} {}", o.name, &want[5..]);
                            outs.push(c);
                        }
                    }
                } else {
                    for &n in &nodes {
                        for &d in &o.dofs {
                            let want = format!(
                                "node {} {} reaction",
                                model.nodes[n].id.0,
                                crate::assembly::dof_name(d)
                            );
                            let Some(c) = all.iter().find(|c| c.name == want) else {
                                return Err(ProjectError::output(format!(
                                    "{}: [[output]] \"{}\": node {} {} is not a supported DOF (no reaction)",
                                    project.at(o.loc),
                                    o.name,
                                    model.nodes[n].id.0,
                                    crate::assembly::dof_name(d)
                                )));
                            };
                            let mut c = c.clone();
                            c.name = label(n, d);
                            outs.push(c);
                        }
                    }
                }
            }
            OutputQuantity::SectionForce | OutputQuantity::ShellStress | OutputQuantity::BeamStress => {}
        }
        limits.resize(outs.len(), o.limit);
    }
    let basis = analysis.basis(outs).map_err(ProjectError::analysis)?;
    Ok((basis, limits))
}

/// The section-force outputs of one `[[output]]`: per element, per end, per component, named
/// `<name> end1 My` (one element) or `<name> element 12 end1 My` (a set), `<name> mid My` for
/// the middle node of a B32/B32R (`end = "mid"`); a truss gives its
/// axial force once, `<name> N` / `<name> element 12 N`.
fn section_force_outputs(
    project: &Project,
    model: &Model,
    analysis: &ModalAnalysis,
    o: &OutputSpec,
) -> Result<Vec<OutputCoefficients>, ProjectError> {
    let elements = section_force_elements(project, model, o)?;
    let several = elements.len() > 1;
    let mut out = Vec::new();
    for e in elements {
        let all = crate::outputs::element_forces(model, analysis, e).map_err(|err| {
            ProjectError::output(err).within(format!("{}: [[output]] \"{}\"", project.at(o.loc), o.name))
        })?;
        let id = model.elements[e].id.0;
        let prefix = if several { format!("{} element {id}", o.name) } else { o.name.clone() };
        if all.len() == 1 {
            // truss: the axial force, constant along the element
            if o.components.contains(&SectionComponent::N) {
                let mut c = all.into_iter().next().ok_or_else(|| {
                    ProjectError::analysis(format!("element {id}: no axial force coefficients"))
                })?;
                c.name = format!("{prefix} N");
                out.push(c);
            }
            continue;
        }
        // a B32/B32R gives end1, end2 and then mid (crate::outputs::element_forces); the parse
        // stage allows `end = "mid"` on those only
        let points = o.ends.iter().map(|&end| (6 * (usize::from(end) - 1), format!("end{end}")));
        let mid = (o.mid && all.len() == 18).then(|| (12, "mid".to_string()));
        for (first, label) in points.chain(mid) {
            for &comp in &o.components {
                let mut c = all[first + comp.index()].clone();
                c.name = format!("{prefix} {label} {}", comp.label());
                out.push(c);
            }
        }
    }
    Ok(out)
}

/// The beam-stress outputs of one `[[output]]`: per element, per end, the nominal axial
/// stress at the point, named `<name> end1 sxx` (one element) or `<name> element 12 end1
/// sxx` (a set).
fn beam_stress_outputs(
    project: &Project,
    model: &Model,
    analysis: &ModalAnalysis,
    o: &OutputSpec,
) -> Result<Vec<OutputCoefficients>, ProjectError> {
    let point = beam_point(project, o)?;
    let elements = beam_stress_elements(project, model, o)?;
    let several = elements.len() > 1;
    let mut out = Vec::new();
    for e in elements {
        let id = model.elements[e].id.0;
        let both = crate::outputs::beam_stresses(model, analysis, e, point).map_err(|err| {
            ProjectError::output(err).within(format!("{}: [[output]] \"{}\"", project.at(o.loc), o.name))
        })?;
        let prefix = if several { format!("{} element {id}", o.name) } else { o.name.clone() };
        for &end in &o.ends {
            let mut c = both[usize::from(end) - 1].clone();
            c.name = format!("{prefix} end{end} sxx");
            out.push(c);
        }
    }
    Ok(out)
}

/// The shell-stress outputs of one `[[output]]`: per element the nine centroid stresses, named
/// `<name> top sxx` (one element) or `<name> element 12 top sxx` (a set).
fn shell_stress_outputs(
    project: &Project,
    model: &Model,
    analysis: &ModalAnalysis,
    o: &OutputSpec,
) -> Result<Vec<OutputCoefficients>, ProjectError> {
    let elements = shell_stress_elements(project, model, o)?;
    let several = elements.len() > 1;
    let mut out = Vec::new();
    for e in elements {
        let id = model.elements[e].id.0;
        let all = crate::outputs::shell_stresses(model, analysis, e).map_err(|err| {
            ProjectError::output(err).within(format!("{}: [[output]] \"{}\"", project.at(o.loc), o.name))
        })?;
        let prefix = if several { format!("{} element {id}", o.name) } else { o.name.clone() };
        let from = format!("element {id} ");
        for mut c in all {
            let tail = c.name.strip_prefix(&from).unwrap_or(&c.name).to_string();
            c.name = format!("{prefix} {tail}");
            out.push(c);
        }
    }
    Ok(out)
}
