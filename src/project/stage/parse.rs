//! The parse stage: the model the project names, read once, and the checks of the project
//! against it (base set, output nodes, sets and elements). The output element selection
//! lives here; the basis stage builds the outputs' coefficients on it.

use std::path::{Path, PathBuf};

use crate::input::Preread;
use crate::model::{Dof, LoadCase, Model, NodalLoad};
use crate::project::ProjectError;
use crate::project::file::{
    OutputQuantity, OutputSpec, OutputTarget, PRELOAD_CASE, PreloadTarget, Project, SectionComponent,
};

/// The files the model's reader opened in the last parse, on success and on failure (so a
/// watcher also watches a broken include, and one that could not be opened): the one list
/// that keys the parse, feeds the watcher and was parsed, each file read once per run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelFiles {
    /// Every file opened, in order, with the digest of the bytes parsed.
    pub files: Vec<crate::input::SourceFile>,
    /// Files it tried and could not open or read.
    pub unreadable: Vec<PathBuf>,
}

/// Parse stage: the model at `path` as its reader reads it (the bytes `preread` holds are not
/// read again), with the files the reader opened or tried to open.
pub fn parse_stage(path: &Path, preread: Preread) -> Parsed {
    let read = crate::input::read_model_with(path, preread);
    Parsed {
        model: read.model.map_err(ProjectError::from),
        files: ModelFiles { files: read.files, unreadable: read.unreadable },
    }
}

/// What the parse stage read: the model (or why not) and its files.
#[derive(Debug)]
pub struct Parsed {
    pub model: Result<Model, ProjectError>,
    pub files: ModelFiles,
}

/// Checks the project against the model: base set, output nodes and sets. Returns warnings.
pub fn validate(project: &Project, model: &Model) -> Result<Vec<String>, ProjectError> {
    let m = &project.model;
    let Some(base) = model.node_set(&m.base) else {
        return Err(ProjectError::project_file(format!(
            "{}: [model] base: node set \"{}\" is not in {} (sets: {})",
            project.at(m.loc),
            m.base,
            m.file.display(),
            model.nsets.keys().cloned().collect::<Vec<_>>().join(", ")
        )));
    };
    // A base node held in local axes (*TRANSFORM) is held by equations, not supports: its
    // reactions would be missing from the base force and the base-point centroid.
    if let Some(eq) = model
        .equations
        .iter()
        .find(|e| e.keyword == "*BOUNDARY" && e.terms.iter().any(|(n, _, _)| base.contains(n)))
    {
        let node = eq.terms.iter().find(|(n, _, _)| base.contains(n)).map_or(0, |t| model.nodes[t.0].id.0);
        return Err(ProjectError::project_file(format!(
            "{}: [model] base: node {node} of set \"{}\" is held in local axes (*BOUNDARY at {} on a \
             *TRANSFORM node); the base motion and the base force need base supports in global axes",
            project.at(m.loc),
            m.base,
            eq.loc
        )));
    }
    let mut warnings = Vec::new();
    if !base.iter().any(|n| model.supports.iter().any(|s| s.node == *n)) {
        return Err(ProjectError::project_file(format!(
            "{}: [model] base: no node of set \"{}\" is supported; the base must be fixed to the deck",
            project.at(m.loc),
            m.base
        )));
    }
    let unsupported: Vec<String> = base
        .iter()
        .filter(|n| !model.supports.iter().any(|s| s.node == **n))
        .map(|n| model.nodes[*n].id.0.to_string())
        .collect();
    if !unsupported.is_empty() {
        let c = crate::modes::base_centroid(model);
        warnings.push(format!(
            "warning: base set \"{}\" holds nodes without a support (nodes {}): they are free, not part of \
             the base; the base reference point is {}",
            m.base,
            unsupported.join(", "),
            match m.base_point_m {
                Some(p) => format!("the given base_point ({}, {}, {}) m", p[0], p[1], p[2]),
                None => format!("the centroid of the supported nodes ({}, {}, {}) m", c[0], c[1], c[2]),
            }
        ));
    }
    let outside: Vec<String> = model
        .supports
        .iter()
        .filter(|s| !base.contains(&s.node))
        .map(|s| model.nodes[s.node].id.0.to_string())
        .collect();
    if !outside.is_empty() {
        warnings.push(format!(
            "warning: supports outside the base set \"{}\" (nodes {}) move with the deck as well",
            m.base,
            outside.join(", ")
        ));
    }
    if let Some(band) = model.frequency_band {
        // The deck's band belongs to `deckspec modes`; base excitation needs the lowest modes
        // (a basis from a lower bound would miss the mass below it), so the project solves
        // `[model] modes` from 0 Hz. Say so rather than drop the line silently.
        warnings.push(format!(
            "note: {}: the *FREQUENCY band ({}) is not used by a project: a base-excitation basis needs the \
             lowest modes, so the {} lowest are solved ([model] modes in project.toml)",
            m.file.display(),
            band.upper_hz.map_or_else(
                || format!("{} Hz and above", band.lower_hz),
                |u| format!("{}–{u} Hz", band.lower_hz)
            ),
            m.modes
        ));
    }
    load_case(project, model)?;
    warnings.extend(local_axes_notes(project, model));
    for o in &project.outputs {
        match &o.target {
            OutputTarget::Node(id) => {
                if model.node_index(*id).is_none() {
                    return Err(ProjectError::output(format!(
                        "{}: [[output]] \"{}\": node {id} is not in the model",
                        project.at(o.loc),
                        o.name
                    )));
                }
            }
            OutputTarget::Nset(s) => {
                if model.node_set(s).is_none_or(|v| v.is_empty()) {
                    return Err(ProjectError::output(format!(
                        "{}: [[output]] \"{}\": node set \"{s}\" is not in the model (or empty)",
                        project.at(o.loc),
                        o.name
                    )));
                }
            }
            OutputTarget::Base => {}
            OutputTarget::Element(_) | OutputTarget::Elset(_) => {
                if o.quantity == OutputQuantity::ShellStress {
                    shell_stress_elements(project, model, o)?;
                } else if o.quantity == OutputQuantity::BeamStress {
                    beam_stress_elements(project, model, o)?;
                } else {
                    section_force_elements(project, model, o)?;
                }
            }
        }
    }
    Ok(warnings)
}

/// A note for every node output (`dof = "ux"` …) on a node with local axes (`*TRANSFORM`):
/// its supports and loads were read in the local axes, but the output is in global axes.
/// One note per output, naming the first such node, the output and the transform.
fn local_axes_notes(project: &Project, model: &Model) -> Vec<String> {
    let mut notes = Vec::new();
    if model.local_axes.is_empty() {
        return notes;
    }
    for o in project.outputs.iter().filter(|o| !o.dofs.is_empty()) {
        let nodes: Vec<crate::model::NodeIdx> = match &o.target {
            OutputTarget::Node(id) => model.node_index(*id).into_iter().collect(),
            OutputTarget::Nset(s) => model.node_set(s).map(|v| v.to_vec()).unwrap_or_default(),
            _ => continue,
        };
        let local: Vec<_> = nodes.iter().filter_map(|n| model.local_axes.get(n).map(|t| (*n, t))).collect();
        let Some(&(n, transform)) = local.first() else { continue };
        let more = match local.len() {
            1 => String::new(),
            k => format!(" (and {} more of its nodes)", k - 1),
        };
        notes.push(format!(
            "note: {}: [[output]] \"{}\": {}{more} has local axes ({transform}); the output's DOFs ({}) are \
             in global axes, not the local ones",
            project.at(o.loc),
            o.name,
            model.node_name(model.nodes[n].id),
            o.dofs.iter().map(|d| d.key()).collect::<Vec<_>>().join(", ")
        ));
    }
    notes
}

/// The elements an `element` / `elset` output names (empty for node targets); the error
/// message without its position.
fn output_elements(model: &Model, o: &OutputSpec) -> Result<Vec<crate::model::ElemIdx>, String> {
    match &o.target {
        OutputTarget::Element(id) => match model.elements.iter().position(|e| e.id.0 == *id) {
            Some(e) => Ok(vec![e]),
            None => Err(format!("element {id} is not in the model")),
        },
        OutputTarget::Elset(s) => match model.elsets.get(&s.to_uppercase()) {
            Some(v) if !v.is_empty() => Ok(v.clone()),
            _ => Err(format!(
                "element set \"{s}\" is not in the model (or empty); sets: {}",
                model.elsets.keys().cloned().collect::<Vec<_>>().join(", ")
            )),
        },
        _ => Ok(Vec::new()),
    }
}

/// The elements of an element output, each passed by `check` (its message is prefixed with
/// the output's place and name).
fn checked_output_elements(
    project: &Project,
    model: &Model,
    o: &OutputSpec,
    check: impl Fn(&crate::model::Element) -> Result<(), String>,
) -> Result<Vec<crate::model::ElemIdx>, ProjectError> {
    let at = |msg: String| {
        ProjectError::output(msg).within(format!("{}: [[output]] \"{}\"", project.at(o.loc), o.name))
    };
    let elements = output_elements(model, o).map_err(at)?;
    for &e in &elements {
        check(&model.elements[e]).map_err(at)?;
    }
    Ok(elements)
}

/// The elements of a `section_force` output, checked: they exist, and are beams or trusses
/// (a truss has only the axial force `n`); `end = "mid"` only on three-node beams (B32,
/// B32R), whose middle node it names.
pub fn section_force_elements(
    project: &Project,
    model: &Model,
    o: &OutputSpec,
) -> Result<Vec<crate::model::ElemIdx>, ProjectError> {
    use crate::model::ElementType;
    let no_middle = |el: &crate::model::Element| {
        format!(
            "element {} is {}: it has no middle node; end = \"mid\" applies to three-node beams (B32, B32R), \
             end = 1 or 2 to its ends",
            el.id.0,
            el.kind.name()
        )
    };
    checked_output_elements(project, model, o, |el| match el.kind {
        ElementType::B31 | ElementType::B33 if o.mid => Err(no_middle(el)),
        ElementType::B31 | ElementType::B33 | ElementType::B32 | ElementType::B32R => Ok(()),
        ElementType::T3D2 => {
            if o.components_given && o.components.iter().any(|c| *c != SectionComponent::N) {
                Err(format!(
                    "element {} is a truss (T3D2): it carries only the axial force, component = \"n\"",
                    el.id.0
                ))
            } else if o.mid {
                Err(no_middle(el))
            } else {
                Ok(())
            }
        }
        other => Err(format!(
            "element {} is {}: section forces are available for beams (B31, B33, B32, B32R) and trusses \
             (T3D2); shell results are stresses",
            el.id.0,
            other.name()
        )),
    })
}

/// The elements of a `beam_stress` output, checked: they exist, are two-node beams with a
/// `*BEAM SECTION` or `*BEAM GENERAL SECTION`, and the point lies in each one's section
/// ([`crate::outputs::beam_stress_section`]).
pub fn beam_stress_elements(
    project: &Project,
    model: &Model,
    o: &OutputSpec,
) -> Result<Vec<crate::model::ElemIdx>, ProjectError> {
    let point = beam_point(project, o)?;
    let elements = checked_output_elements(project, model, o, |_| Ok(()))?;
    for &e in &elements {
        crate::outputs::beam_stress_section(model, e, point).map_err(|msg| {
            ProjectError::output(msg).within(format!("{}: [[output]] \"{}\"", project.at(o.loc), o.name))
        })?;
    }
    Ok(elements)
}

pub(super) fn beam_point(project: &Project, o: &OutputSpec) -> Result<[f64; 2], ProjectError> {
    o.point_m.ok_or_else(|| {
        ProjectError::output(format!(
            "{}: [[output]] \"{}\": beam_stress without a point",
            project.at(o.loc),
            o.name
        ))
    })
}

/// The elements of a `shell_stress` output, checked: they exist and are shells.
pub fn shell_stress_elements(
    project: &Project,
    model: &Model,
    o: &OutputSpec,
) -> Result<Vec<crate::model::ElemIdx>, ProjectError> {
    use crate::model::ElementType;
    checked_output_elements(project, model, o, |el| {
        if matches!(el.kind, ElementType::S4 | ElementType::S4R | ElementType::S3) {
            Ok(())
        } else {
            Err(format!(
                "element {} is {}: shell stresses are available for shells (S4, S4R, S3); beams and \
                 trusses give section forces (quantity = \"section_force\")",
                el.id.0,
                el.kind.name()
            ))
        }
    })
}

/// The load case of the project's `[model] preload` on `model` (`None` without one), its
/// nodes resolved: an error at `project.toml:line:col` for a node or node set the model
/// does not have, and for a deck that states its own preload.
pub fn load_case(project: &Project, model: &Model) -> Result<Option<LoadCase>, ProjectError> {
    let Some(p) = &project.model.preload else { return Ok(None) };
    if let Some(own) = &model.preload {
        return Err(ProjectError::project_file(format!(
            "{}: [model] preload: {} states its own preload (load case `{}`: a linear *STATIC step followed by \
             *STEP, PERTURBATION); give the loads in one place: remove [model] preload or the deck's static step",
            project.at(p.loc),
            project.model.file.display(),
            own.name
        )));
    }
    let mut case = LoadCase::new(PRELOAD_CASE);
    if let Some(g) = p.gravity {
        case = case.with_gravity(g);
    }
    for (i, l) in p.loads.iter().enumerate() {
        let nodes: Vec<usize> = match &l.target {
            PreloadTarget::Node(id) => match model.node_index(*id) {
                Some(n) => vec![n],
                None => {
                    return Err(ProjectError::project_file(format!(
                        "{}: [model] preload loads[{i}]: node {id} is not in the model",
                        project.at(l.loc)
                    )));
                }
            },
            PreloadTarget::Nset(s) => match model.node_set(s) {
                Some(v) if !v.is_empty() => v.into_owned(),
                _ => {
                    return Err(ProjectError::project_file(format!(
                        "{}: [model] preload loads[{i}]: node set \"{s}\" is not in the model (or empty)",
                        project.at(l.loc)
                    )));
                }
            },
        };
        for n in nodes {
            for (k, v) in l.force.iter().chain(&l.moment).enumerate() {
                if *v != 0.0 {
                    case.nodal.push(NodalLoad { node: n, dof: Dof::ALL[k], value: *v, loc: None });
                }
            }
        }
    }
    Ok(Some(case))
}
