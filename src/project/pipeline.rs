//! The staged recompute pipeline of a project: parse → modes → (outputs) → excitation per
//! case → response per case. Each stage is a pure function of its inputs; [`Pipeline`] keys
//! every stage's result by a blake3 hash of exactly those inputs, so an edit reruns only the
//! stages it reaches (a damping edit never re-solves the modes), and results are whole
//! values (`Arc`s) that a worker thread can hand over as they are. The modes are also kept
//! on disk (`<project>/.deckspec/`, see [`super::cache`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::ProjectError;
use super::cache;
use super::file::{
    CaseKind, CaseSpec, OutputQuantity, OutputSpec, OutputTarget, Project, SectionComponent, SpectrumName,
    VesselSpec,
};
use super::longterm::{LongTermResult, long_term_sets};
use super::sweep::{SweepResult, sweep_stage};
pub use super::worker::{Cancel, RunStop};
use crate::assembly::Topology;
use crate::eigen::{EigenOptions, ModeSet};
use crate::excitation::base::{AmplitudeSpectrum, DeckPsd, DesignSpectrum};
use crate::excitation::deck::{
    DeckKernel, DeckOptions, DeckRequest, Vessel, deck_psd_from_kernels, wave_range,
};
use crate::excitation::parametric_vessel::{ParametricVessel, RollSpec};
use crate::excitation::rao::RaoTable;
use crate::excitation::tables::{
    LoadReport, parse_amplitude_spectrum, parse_deck_psd, parse_design_spectrum,
};
use crate::excitation::wave::WaveSpectrum;
use crate::modal::{ModalBasis, OutputCoefficients};
use crate::model::{Model, NodeIdx};
use crate::modes::{ModalAnalysis, ModalOptions, Timing};
use crate::response::critical::{self, CriticalInput, CriticalRanking, CriticalValue};
use crate::response::extremes::MaxOf;
use crate::response::grid::GridOptions;
use crate::response::psd::{PsdEngine, PsdOptions};
use crate::response::rsm::{self, DirectionRule, RsmSpectrum, RsmVariant};
use crate::response::{RsmSummary, Stat, overlap, summarize};

/// JSON schema name of a run result.
pub const RUN_SCHEMA: &str = "deckspec.run/1";

/// A hex blake3 hash of length-prefixed parts.
pub fn hash_parts(parts: &[&[u8]]) -> String {
    let mut h = blake3::Hasher::new();
    for p in parts {
        h.update(&(p.len() as u64).to_le_bytes());
        h.update(p);
    }
    h.finalize().to_hex().to_string()
}

fn json_bytes<T: Serialize>(v: &T) -> Vec<u8> {
    // The spec types serialise infallibly (plain structs, enums, numbers and strings).
    serde_json::to_vec(v).unwrap_or_default()
}

/// How many times each stage actually ran (cache hits do not count).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct StageCounters {
    pub parse: usize,
    /// Eigen solves.
    pub modes_solved: usize,
    /// Modes taken from the on-disk cache.
    pub modes_loaded: usize,
    /// Assemblies of K and M (for a solve, or around cached modes).
    pub assembly: usize,
    /// Symbolic Cholesky analyses (ordering and symbolic factor of the compressed pattern);
    /// an eigen solve on the same pattern as the last one (a density edit) reuses it.
    pub symbolic: usize,
    /// Numeric factorisations of K − σM (one per sparse eigen solve; dense solves have none).
    pub numeric_factor: usize,
    /// Output-coefficient (modal basis) builds.
    pub basis: usize,
    pub excitation: usize,
    pub response: usize,
    /// `[[sweep]]` stage runs (one per sweep recomputed).
    pub sweep: usize,
    /// `[[long_term]]` stage runs (one per set recomputed).
    pub long_term: usize,
}

/// Wall-clock seconds per stage of one run (0 for a cache hit).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StageTimings {
    pub parse_s: f64,
    pub modes_s: f64,
    pub basis_s: f64,
    pub excitation_s: f64,
    pub response_s: f64,
    /// All `[[sweep]]`s recomputed in this run.
    pub sweep_s: f64,
    /// All `[[long_term]]` sets recomputed in this run.
    pub long_term_s: f64,
}

// ---------------------------------------------------------------- parse stage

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

/// The parse key of the files a parse read: their names and the digests of their bytes.
fn parse_key(files: &[crate::input::SourceFile]) -> String {
    let parts: Vec<&[u8]> =
        files.iter().flat_map(|f| [f.shown.as_bytes(), f.digest.as_bytes().as_slice()]).collect();
    hash_parts(&parts)
}

/// Parse stage: the model.
pub fn parse_stage(path: &Path) -> Result<Model, ProjectError> {
    crate::input::read_model(path).map_err(|e| ProjectError::Input(e.to_string()))
}

/// Checks the project against the model: base set, output nodes and sets. Returns warnings.
pub fn validate(project: &Project, model: &Model) -> Result<Vec<String>, ProjectError> {
    let m = &project.model;
    let Some(base) = model.node_set(&m.base) else {
        return Err(ProjectError::Input(format!(
            "{}: [model] base: node set \"{}\" is not in {} (sets: {})",
            project.at(m.loc),
            m.base,
            m.file.display(),
            model.nsets.keys().cloned().collect::<Vec<_>>().join(", ")
        )));
    };
    let mut warnings = Vec::new();
    if !base.iter().any(|n| model.supports.iter().any(|s| s.node == *n)) {
        return Err(ProjectError::Input(format!(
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
    super::preload::load_case(project, model)?;
    for o in &project.outputs {
        match &o.target {
            OutputTarget::Node(id) => {
                if model.node_index(*id).is_none() {
                    return Err(ProjectError::Input(format!(
                        "{}: [[output]] \"{}\": node {id} is not in the model",
                        project.at(o.loc),
                        o.name
                    )));
                }
            }
            OutputTarget::Nset(s) => {
                if model.node_set(s).is_none_or(|v| v.is_empty()) {
                    return Err(ProjectError::Input(format!(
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
    let at =
        |msg: String| ProjectError::Input(format!("{}: [[output]] \"{}\": {msg}", project.at(o.loc), o.name));
    let elements = output_elements(model, o).map_err(at)?;
    for &e in &elements {
        check(&model.elements[e]).map_err(at)?;
    }
    Ok(elements)
}

/// The elements of a `section_force` output, checked: they exist, and are beams or trusses
/// (a truss has only the axial force `n`).
pub fn section_force_elements(
    project: &Project,
    model: &Model,
    o: &OutputSpec,
) -> Result<Vec<crate::model::ElemIdx>, ProjectError> {
    use crate::model::ElementType;
    checked_output_elements(project, model, o, |el| match el.kind {
        ElementType::B31 | ElementType::B33 => Ok(()),
        ElementType::T3D2 => {
            if o.components_given && o.components.iter().any(|c| *c != SectionComponent::N) {
                Err(format!(
                    "element {} is a truss (T3D2): it carries only the axial force, component = \"n\"",
                    el.id.0
                ))
            } else {
                Ok(())
            }
        }
        other => Err(format!(
            "element {} is {}: section forces are available for beams (B31, B33) and trusses (T3D2); \
             shell results are stresses",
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
            ProjectError::Input(format!("{}: [[output]] \"{}\": {msg}", project.at(o.loc), o.name))
        })?;
    }
    Ok(elements)
}

fn beam_point(project: &Project, o: &OutputSpec) -> Result<[f64; 2], ProjectError> {
    o.point_m.ok_or_else(|| {
        ProjectError::Input(format!(
            "{}: [[output]] \"{}\": beam_stress without a point",
            project.at(o.loc),
            o.name
        ))
    })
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
            ProjectError::Input(format!("{}: [[output]] \"{}\": {err}", project.at(o.loc), o.name))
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
            ProjectError::Input(format!("{}: [[output]] \"{}\": {err}", project.at(o.loc), o.name))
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

// ---------------------------------------------------------------- modes stage

/// Base reference point: the given `base_point`, else [`crate::modes::base_centroid`], the
/// centroid of the supported nodes — the one default of `deckspec run`, `watch`, the
/// workbench and `deckspec modes` (all supports move with the deck, and the base force and
/// moment sum the reactions of all of them, so the base set does not enter it).
pub fn reference_point(project: &Project, model: &Model) -> [f64; 3] {
    project.model.base_point_m.unwrap_or_else(|| crate::modes::base_centroid(model))
}

fn modal_options(project: &Project, model: &Model) -> ModalOptions {
    ModalOptions {
        // A Nastran EIGRL lower bound V1 (the model's window) is solved as a band.
        eigen: EigenOptions {
            modes: project.model.modes,
            band: crate::modes::window_band(model),
            ..EigenOptions::default()
        },
        reference: Some(reference_point(project, model)),
    }
}

/// The model as the project solves it: its mass formulation, and `[model] preload` as the
/// model's load case (the deck's own preload, if any, stays).
fn with_mass(project: &Project, model: &Model) -> Result<Model, ProjectError> {
    let mut m = model.clone();
    m.mass_formulation = project.model.mass;
    if let Some(case) = super::preload::load_case(project, model)? {
        m.preload = Some(case);
    }
    Ok(m)
}

/// Modes stage (solve): the modal analysis of the model with the project's mass and base.
pub fn modes_stage(project: &Project, model: &Model) -> Result<ModalAnalysis, ProjectError> {
    let model = with_mass(project, model)?;
    crate::modes::analyse(&model, &modal_options(project, &model))
        .map_err(|e| ProjectError::Analysis(e.to_string()))
}

/// Element matrices of every element of `model` (in parallel); with a [`Model::preload`],
/// those of the prestressed system about its static state ([`crate::statics::prestress`]).
fn all_element_matrices(model: &Model) -> Result<Vec<crate::element::ElementMatrices>, ProjectError> {
    Ok(solved_system(model)?.0)
}

/// [`all_element_matrices`] and the model the modal analysis takes them with: `model`
/// itself, or with a preload [`crate::statics::held_by_tension`] (its tensioned trusses hold
/// their nodes for the rigid-body decision).
fn solved_system(
    model: &Model,
) -> Result<(Vec<crate::element::ElementMatrices>, std::borrow::Cow<'_, Model>), ProjectError> {
    use rayon::prelude::*;
    let size = model.size();
    if let Some(case) = &model.preload {
        return match crate::statics::prestress(model, case, size) {
            Ok((state, elems)) => {
                Ok((elems, std::borrow::Cow::Owned(crate::statics::held_by_tension(model, &state))))
            }
            Err(crate::statics::StaticsError::Model(e)) => Err(ProjectError::Input(e.to_string())),
            Err(e) => Err(ProjectError::Analysis(e.to_string())),
        };
    }
    (0..model.elements.len())
        .into_par_iter()
        .map(|e| crate::element::element_matrices_in(model, e, size))
        .collect::<Result<Vec<_>, _>>()
        .map(|elems| (elems, std::borrow::Cow::Borrowed(model)))
        .map_err(|e| ProjectError::Input(e.to_string()))
}

/// [`modes_stage`] reusing `symbolic` (the pipeline's kept symbolic factorisation) when it
/// serves the assembled matrices (same pattern, `eigen::Symbolic::serves`), else analysing
/// afresh and keeping that; the counters say what ran. The same modes as [`modes_stage`] to
/// rounding (a reused analysis may order the elimination differently).
fn modes_stage_reusing(
    project: &Project,
    model: &Model,
    symbolic: &mut Option<crate::eigen::Symbolic>,
    counters: &mut StageCounters,
    say: &dyn Fn(&str),
) -> Result<ModalAnalysis, ProjectError> {
    use crate::eigen;
    let model = with_mass(project, model)?;
    let opts = modal_options(project, &model);
    let t0 = Instant::now();
    let (elems, model) = solved_system(&model)?;
    let timing = Timing { elements: t0.elapsed().as_secs_f64(), ..Timing::default() };
    let solve = |system: &crate::assembly::SystemMatrices| {
        counters.assembly += 1;
        if !eigen::needs_symbolic(system, &opts.eigen) {
            return eigen::solve(system, &opts.eigen);
        }
        if symbolic.as_ref().is_none_or(|s| !s.serves(system)) {
            *symbolic = None;
            *symbolic = Some(eigen::Symbolic::new(system)?);
            counters.symbolic += 1;
        }
        counters.numeric_factor += 1;
        eigen::solve_with_progress(system, &opts.eigen, symbolic.as_ref(), &crate::modes::eigen_lines(say))
    };
    let mut analysis = ModalAnalysis::from_elements_with(&model, &elems, &opts, timing, solve)
        .map_err(|e| ProjectError::Analysis(e.to_string()))?;
    // The warnings in the order of `crate::modes::analyse`.
    let mut warnings = model.warnings.clone();
    warnings.extend((0..model.elements.len()).flat_map(|e| crate::element::element_warnings(&model, e)));
    warnings.extend(crate::element::model_warnings(&model));
    warnings.append(&mut analysis.warnings);
    analysis.warnings = warnings;
    Ok(analysis)
}

/// Modes stage (from cached eigenpairs): assembly around given modes, which must satisfy
/// K and M as assembled now — each mode's residual ‖Kφ − λMφ‖ is recomputed (one product with
/// K and one with M per mode) and held to `eigen::RESIDUAL_LIMIT`, its M-norm to 1 — then the
/// one constructor of a fresh solve ([`ModalAnalysis::from_modes`]: participation, rigid-body
/// modes, Σ m_eff ≤ M, mass-capture warnings). An error means the cache entry cannot be
/// trusted (the caller re-solves).
pub fn analysis_from_modes(
    project: &Project,
    model: &Model,
    mut modes: ModeSet,
) -> Result<ModalAnalysis, ProjectError> {
    let model = with_mass(project, model)?;
    let t0 = Instant::now();
    let (elems, model) = solved_system(&model)?;
    let (topology, warnings) =
        Topology::new(&model, &elems).map_err(|e| ProjectError::Input(e.to_string()))?;
    let system = topology.assemble_values(&elems).map_err(|e| ProjectError::Input(e.to_string()))?;
    crate::modes::check_finite(&model, &topology, &system).map_err(|e| ProjectError::Input(e.to_string()))?;
    let n = system.n();
    if modes.phi.nrows() != n || modes.lambda.len() != modes.phi.ncols() {
        return Err(ProjectError::Analysis(format!(
            "cached modes have {} DOFs, the model {n}: cache entry is stale",
            modes.phi.nrows()
        )));
    }
    let (residual, m_norm, _) = crate::eigen::residuals(&system, &modes.lambda, &modes.phi);
    modes.residual = residual;
    crate::eigen::check_residuals(&mut modes).map_err(|e| ProjectError::Analysis(e.to_string()))?;
    if let Some((j, g)) = m_norm.iter().enumerate().find(|(_, g)| g.is_nan() || (**g - 1.0).abs() > 1e-6) {
        return Err(ProjectError::Analysis(format!(
            "mode {}: φᵀMφ = {g:.6e}, not 1 (not mass-normalised)",
            j + 1
        )));
    }
    let reference = reference_point(project, &model);
    let timing = Timing { assemble: t0.elapsed().as_secs_f64(), ..Timing::default() };
    let mut analysis =
        ModalAnalysis::from_modes(&model, topology, system, modes, reference, warnings, timing)
            .map_err(|e| ProjectError::Analysis(e.to_string()))?;
    let mut all = model.warnings.clone();
    all.extend((0..model.elements.len()).flat_map(|e| crate::element::element_warnings(&model, e)));
    all.extend(crate::element::model_warnings(&model));
    all.append(&mut analysis.warnings);
    analysis.warnings = all;
    Ok(analysis)
}

// ---------------------------------------------------------------- basis stage

/// The output coefficients of every `[[output]]` and the modal basis (flexible modes).
pub fn basis_stage(
    project: &Project,
    model: &Model,
    analysis: &ModalAnalysis,
) -> Result<ModalBasis, ProjectError> {
    basis_stage_with_limits(project, model, analysis).map(|(b, _)| b)
}

/// [`basis_stage`], and the `limit` of the `[[output]]` behind each output of the basis (same
/// order as `ModalBasis::outputs`), for the critical-outputs ranking.
pub fn basis_stage_with_limits(
    project: &Project,
    model: &Model,
    analysis: &ModalAnalysis,
) -> Result<(ModalBasis, Vec<Option<f64>>), ProjectError> {
    let input = |e: crate::model::ModelError| ProjectError::Input(e.to_string());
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
                                return Err(ProjectError::Input(format!(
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
    let basis = analysis.basis(outs).map_err(|e| ProjectError::Analysis(e.to_string()))?;
    Ok((basis, limits))
}

/// The section-force outputs of one `[[output]]`: per element, per end, per component, named
/// `<name> end1 My` (one element) or `<name> element 12 end1 My` (a set); a truss gives its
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
            ProjectError::Input(format!("{}: [[output]] \"{}\": {err}", project.at(o.loc), o.name))
        })?;
        let id = model.elements[e].id.0;
        let prefix = if several { format!("{} element {id}", o.name) } else { o.name.clone() };
        if all.len() == 1 {
            // truss: the axial force, constant along the element
            if o.components.contains(&SectionComponent::N) {
                let mut c = all.into_iter().next().ok_or_else(|| {
                    ProjectError::Analysis(format!("element {id}: no axial force coefficients"))
                })?;
                c.name = format!("{prefix} N");
                out.push(c);
            }
            continue;
        }
        for &end in &o.ends {
            for &comp in &o.components {
                let mut c = all[6 * (usize::from(end) - 1) + comp.index()].clone();
                c.name = format!("{prefix} end{end} {}", comp.label());
                out.push(c);
            }
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------- excitation stage

/// One value per base direction (translations m/s², rotations rad/s²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Directions {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub rx: f64,
    pub ry: f64,
    pub rz: f64,
}

impl Directions {
    /// From an `[x, y, z, rx, ry, rz]` array.
    pub fn from_array(v: [f64; 6]) -> Self {
        Self { x: v[0], y: v[1], z: v[2], rx: v[3], ry: v[4], rz: v[5] }
    }

    /// As an `[x, y, z, rx, ry, rz]` array.
    pub fn to_array(self) -> [f64; 6] {
        [self.x, self.y, self.z, self.rx, self.ry, self.rz]
    }
}

/// Summary of a case's excitation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExcitationSummary {
    /// `sea`, `deck_psd`, `amplitude_spectrum` or `design_spectrum`.
    pub kind: &'static str,
    /// RMS base acceleration per direction (m/s², rad/s²) for PSD cases.
    pub rms: Option<Directions>,
    /// Largest amplitude (m/s², rad/s²) of an amplitude spectrum, or the largest Sa × direction
    /// scale of a design spectrum, per direction.
    pub peak: Option<Directions>,
    /// Frequency range of the table (rad/s).
    pub omega_range_rad_s: (f64, f64),
    /// Duration for the extremes (h), PSD cases.
    pub duration_h: Option<f64>,
    /// Sea-state figures of the wave spectrum (sea cases): Hs, Tp, Tz.
    pub sea: Option<crate::excitation::wave::SeaStateSummary>,
    /// What the file readers loaded.
    pub loads: Vec<LoadReport>,
    /// Warnings (validity of a parametric vessel, variance outside the RAO range, …).
    pub warnings: Vec<String>,
}

/// The base excitation of one case.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    Psd(DeckPsd),
    Amplitude(AmplitudeSpectrum),
    Design(DesignSpectrum),
}

/// Excitation stage output.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationResult {
    pub excitation: Excitation,
    pub summary: ExcitationSummary,
}

fn show(path: &Path) -> String {
    path.display().to_string()
}

/// A project-level file (spectrum, RAO, scatter table), refused unless it is a regular file
/// (checked again here: it may have been replaced since the project was loaded).
fn read(path: &Path) -> Result<String, ProjectError> {
    if let Err(why) = super::file::regular_file(path) {
        return Err(ProjectError::Input(format!("{}: cannot read: file {why}", path.display())));
    }
    std::fs::read_to_string(path)
        .map_err(|e| ProjectError::Input(format!("{}: cannot read: {e}", path.display())))
}

/// Texts of the files a case refers to (for its hash and its parse).
pub fn case_files(case: &CaseSpec) -> Result<Vec<(PathBuf, String)>, ProjectError> {
    let path = match &case.kind {
        CaseKind::Sea { vessel: VesselSpec::Rao(p), .. }
        | CaseKind::DeckPsd { file: p, .. }
        | CaseKind::Amplitude { file: p }
        | CaseKind::Design { file: p } => p,
        CaseKind::Sea { .. } => return Ok(Vec::new()),
    };
    Ok(vec![(path.clone(), read(path)?)])
}

fn peaks(rows: &[[f64; 6]]) -> [f64; 6] {
    std::array::from_fn(|k| rows.iter().map(|r| r[k]).fold(0.0, f64::max))
}

/// The wave spectrum of a sea state.
pub fn sea_spectrum(sea: &super::file::SeaSpec) -> Result<WaveSpectrum, crate::excitation::ExcitationError> {
    match sea.spectrum {
        SpectrumName::Jonswap => WaveSpectrum::jonswap(sea.hs, sea.tp, sea.gamma),
        SpectrumName::Pm => WaveSpectrum::pierson_moskowitz(sea.hs, sea.tp),
        SpectrumName::Torsethaugen => WaveSpectrum::torsethaugen(sea.hs, sea.tp),
    }
}

/// The vessel of a sea case: its RAO table (from `files`, the case's file texts) or its
/// parametric description.
pub fn case_vessel(
    project: &Project,
    case: &CaseSpec,
    files: &[(PathBuf, String)],
) -> Result<Vessel, ProjectError> {
    let case_err = |e: &dyn std::fmt::Display| {
        ProjectError::Input(format!("{}: [[case]] \"{}\": {e}", project.at(case.loc), case.name))
    };
    let CaseKind::Sea { vessel, .. } = &case.kind else { return Err(case_err(&"not a sea case")) };
    match vessel {
        VesselSpec::Rao(_) => {
            let (name, t) = files.first().ok_or_else(|| case_err(&"RAO file not read"))?;
            Ok(Vessel::Table(
                RaoTable::parse(&show(name), t).map_err(|e| ProjectError::Input(e.to_string()))?,
            ))
        }
        VesselSpec::Parametric(p) => {
            let roll = match (p.gm_m, p.roll_period_s) {
                (Some(gm), _) => RollSpec::Gm(gm),
                (None, Some(t)) => RollSpec::PeriodS(t),
                (None, None) => return Err(case_err(&"vessel: give gm_m or roll_period_s")),
            };
            let v = ParametricVessel::new(
                p.length_m,
                p.beam_m,
                p.draught_m,
                p.block_coefficient,
                roll,
                p.roll_damping,
            )
            .map_err(|e| case_err(&format!("vessel: {e}")))?;
            Ok(Vessel::Parametric(v))
        }
    }
}

/// The deck request of a sea case (heading, speed, crane position); `None` for other kinds.
pub fn sea_request(case: &CaseSpec) -> Option<DeckRequest> {
    let CaseKind::Sea { crane_position_m, heading_deg, speed_kn, .. } = &case.kind else { return None };
    Some(DeckRequest {
        heading_rad: heading_deg.to_radians(),
        speed_m_s: speed_kn * super::file::KNOT_M_S,
        point_m: *crane_position_m,
        spreading: None,
    })
}

/// A deck kernel with its direction weight.
pub type WeightedKernel = (DeckKernel, f64);

/// The deck kernel of a sea case (one long-crested direction, weight 1) on the wave range of
/// `spectrum` and `vessel`, and that range; the request is checked as `deck_psd` checks it.
pub fn sea_kernel(
    project: &Project,
    case: &CaseSpec,
    spectrum: &WaveSpectrum,
    vessel: &Vessel,
    request: &DeckRequest,
) -> Result<(WeightedKernel, (f64, f64)), ProjectError> {
    let case_err = |e: &dyn std::fmt::Display| {
        ProjectError::Input(format!("{}: [[case]] \"{}\": {e}", project.at(case.loc), case.name))
    };
    let options = DeckOptions::default();
    let range = wave_range(spectrum, vessel, &options).map_err(|e| case_err(&e))?;
    let kernel = sea_kernel_on(project, case, vessel, request, range, options.n_wave)?;
    Ok(((kernel, 1.0), range))
}

/// The deck kernel of a sea case's request on the wave range `range` with `n` wave nodes (a
/// range shared by several sea states of one heading: [`super::seastate`]); the request is
/// checked as [`sea_kernel`] checks it.
pub fn sea_kernel_on(
    project: &Project,
    case: &CaseSpec,
    vessel: &Vessel,
    request: &DeckRequest,
    range: (f64, f64),
    n: usize,
) -> Result<DeckKernel, ProjectError> {
    let case_err = |e: &dyn std::fmt::Display| {
        ProjectError::Input(format!("{}: [[case]] \"{}\": {e}", project.at(case.loc), case.name))
    };
    if !(request.speed_m_s.is_finite() && request.speed_m_s >= 0.0) {
        return Err(case_err(&format!("ship speed must be finite and ≥ 0 (got {})", request.speed_m_s)));
    }
    if !request.heading_rad.is_finite() || request.point_m.iter().any(|p| !p.is_finite()) {
        return Err(case_err(&"heading and deck point must be finite"));
    }
    DeckKernel::new(vessel, request.heading_rad, request.speed_m_s, request.point_m, range, n)
        .map_err(|e| case_err(&e))
}

/// A sea state's warnings that do not depend on the response: the parametric vessel's
/// validity for the speed, the peak period `tp_s` and the heading.
pub fn vessel_warnings(vessel: &Vessel, request: &DeckRequest, tp_s: f64) -> Vec<String> {
    let Vessel::Parametric(v) = vessel else { return Vec::new() };
    v.validity_warnings(request.speed_m_s)
        .into_iter()
        .chain(v.wave_validity_warning(tp_s, request.heading_rad))
        .map(|w| format!("parametric vessel outside its validity range: {w}"))
        .collect()
}

/// The warning for a wave variance fraction below 99 % inside the RAO range.
pub fn wave_fraction_warning(report_range: (f64, f64), fraction: f64) -> Option<String> {
    (fraction < 0.99).then(|| {
        format!(
            "the vessel's RAO range {:.3}–{:.3} rad/s holds only {:.1} % of the wave variance",
            report_range.0,
            report_range.1,
            100.0 * fraction
        )
    })
}

/// The deck PSD of a sea case on deck kernels built for its request and wave range (shared by
/// the points of a sweep with the same heading, speed and range), with the case's warnings:
/// the parametric vessel's validity and the wave variance outside the RAO range.
pub fn sea_deck_psd(
    project: &Project,
    case: &CaseSpec,
    spectrum: &WaveSpectrum,
    vessel: &Vessel,
    request: &DeckRequest,
    kernels: &[(DeckKernel, f64)],
    range: (f64, f64),
) -> Result<(DeckPsd, crate::excitation::deck::DeckReport, Vec<String>), ProjectError> {
    let case_err = |e: &dyn std::fmt::Display| {
        ProjectError::Input(format!("{}: [[case]] \"{}\": {e}", project.at(case.loc), case.name))
    };
    let CaseKind::Sea { sea, .. } = &case.kind else { return Err(case_err(&"not a sea case")) };
    let mut warnings = vessel_warnings(vessel, request, sea.tp);
    let (psd, report) = deck_psd_from_kernels(spectrum, kernels, range, request, &DeckOptions::default())
        .map_err(|e| case_err(&e))?;
    warnings.extend(wave_fraction_warning(report.omega_wave_range, report.wave_variance_fraction));
    Ok((psd, report, warnings))
}

/// Excitation stage: the case's base excitation from its specification and file texts.
pub fn excitation_stage(
    project: &Project,
    case: &CaseSpec,
    files: &[(PathBuf, String)],
) -> Result<ExcitationResult, ProjectError> {
    let input = |e: &dyn std::fmt::Display| ProjectError::Input(e.to_string());
    let case_err = |e: &dyn std::fmt::Display| {
        ProjectError::Input(format!("{}: [[case]] \"{}\": {e}", project.at(case.loc), case.name))
    };
    let text = || files.first().map(|(p, t)| (show(p), t.as_str()));
    let mut warnings = Vec::new();
    let summary =
        |kind, rms: Option<[f64; 6]>, peak: Option<[f64; 6]>, range, duration_h, sea, loads, warnings| {
            ExcitationSummary {
                kind,
                rms: rms.map(Directions::from_array),
                peak: peak.map(Directions::from_array),
                omega_range_rad_s: range,
                duration_h,
                sea,
                loads,
                warnings,
            }
        };
    match &case.kind {
        CaseKind::Sea { sea, duration_h, .. } => {
            let spectrum = sea_spectrum(sea).map_err(|e| case_err(&e))?;
            let vessel = case_vessel(project, case, files)?;
            let request = sea_request(case).ok_or_else(|| case_err(&"not a sea case"))?;
            let (kernel, range) = sea_kernel(project, case, &spectrum, &vessel, &request)?;
            let (psd, report, w) =
                sea_deck_psd(project, case, &spectrum, &vessel, &request, &[kernel], range)?;
            warnings.extend(w);
            let range = (psd.omega[0], psd.omega[psd.omega.len() - 1]);
            Ok(ExcitationResult {
                excitation: Excitation::Psd(psd),
                summary: summary(
                    "sea",
                    Some(report.rms),
                    None,
                    range,
                    Some(*duration_h),
                    Some(spectrum.summary()),
                    Vec::new(),
                    warnings,
                ),
            })
        }
        CaseKind::DeckPsd { duration_h, .. } => {
            let (name, t) = text().ok_or_else(|| case_err(&"deck PSD file not read"))?;
            let (psd, load) = parse_deck_psd(&name, t).map_err(|e| input(&e))?;
            let rms = std::array::from_fn(|k| psd.variance(k).max(0.0).sqrt());
            let range = (psd.omega[0], psd.omega[psd.omega.len() - 1]);
            Ok(ExcitationResult {
                excitation: Excitation::Psd(psd),
                summary: summary(
                    "deck_psd",
                    Some(rms),
                    None,
                    range,
                    Some(*duration_h),
                    None,
                    vec![load],
                    warnings,
                ),
            })
        }
        CaseKind::Amplitude { .. } => {
            let (name, t) = text().ok_or_else(|| case_err(&"amplitude spectrum not read"))?;
            let (a, load) = parse_amplitude_spectrum(&name, t).map_err(|e| input(&e))?;
            let range = (a.omega[0], a.omega[a.omega.len() - 1]);
            let peak = peaks(&a.amplitude);
            Ok(ExcitationResult {
                excitation: Excitation::Amplitude(a),
                summary: summary(
                    "amplitude_spectrum",
                    None,
                    Some(peak),
                    range,
                    None,
                    None,
                    vec![load],
                    warnings,
                ),
            })
        }
        CaseKind::Design { .. } => {
            let (name, t) = text().ok_or_else(|| case_err(&"design spectrum not read"))?;
            let (d, load) = parse_design_spectrum(&name, t).map_err(|e| input(&e))?;
            let top = d.sa.iter().flatten().copied().fold(0.0, f64::max);
            let peak = std::array::from_fn(|k| top * d.direction_scale[k]);
            let tp = &d.period_s;
            let range = (2.0 * std::f64::consts::PI / tp[tp.len() - 1], 2.0 * std::f64::consts::PI / tp[0]);
            Ok(ExcitationResult {
                excitation: Excitation::Design(d),
                summary: summary(
                    "design_spectrum",
                    None,
                    Some(peak),
                    range,
                    None,
                    None,
                    vec![load],
                    warnings,
                ),
            })
        }
    }
}

// ---------------------------------------------------------------- response stage

/// Davenport figures as reported by `deckspec run`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DavenportReport {
    pub max_of: MaxOf,
    pub peak_factor: Stat,
    pub peak_factor_std: Stat,
    pub expected_max: Stat,
}

/// RSM figures, or why there are none.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RsmReport {
    Value(RsmSummary),
    NotApplicable { not_applicable: String },
}

/// One output's results in one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputReport {
    pub name: String,
    pub unit: &'static str,
    pub rms: Stat,
    pub mean: Stat,
    pub nu0_hz: Stat,
    pub davenport: DavenportReport,
    pub rsm: RsmReport,
    pub overlap_percent: Stat,
}

/// One mode as reported per case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeReport {
    pub mode: usize,
    pub f_hz: f64,
    pub xi: f64,
}

/// Everything computed for one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    pub name: String,
    pub excitation: ExcitationSummary,
    pub modes: Vec<ModeReport>,
    /// Overlap of the structure's and the excitation's densities (all directions, %).
    pub overlap_percent: Stat,
    pub outputs: Vec<OutputReport>,
    /// The outputs ranked by how critical they are (criterion in `critical.criterion`).
    pub critical: CriticalRanking,
    pub warnings: Vec<String>,
}

const PSD_NO_RSM: &str = "PSD case: the response-spectrum method needs an amplitude or design spectrum; σ and the \
                          Davenport extremes are the results here";
const RSM_NO_PSD: &str = "response-spectrum case: no PSD, so no σ, ν₀⁺ or Davenport extremes";

/// What a PSD evaluation computes besides σ, ν₀⁺ and the Davenport extremes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PsdPoint {
    /// Refine the integration grid once and warn when a modal variance changes by more than
    /// the tolerance (`PsdOptions::check_convergence`).
    pub check_convergence: bool,
    /// Each output's overlap with the excitation (per output; the structure's overlap is
    /// always computed).
    pub output_overlaps: bool,
}

impl PsdPoint {
    /// A `[[case]]`: everything.
    pub const CASE: Self = Self { check_convergence: true, output_overlaps: true };
}

/// The warnings of coverage = clamp: per direction, the variance `applied` on `grid` against
/// the excitation table's own `table` variance.
pub fn clamp_warnings(
    applied: [f64; 6],
    table: [f64; 6],
    grid: &crate::response::grid::FrequencyGrid,
) -> Vec<String> {
    (0..6)
        .filter(|&k| table[k] > 0.0 && applied[k] > table[k] * (1.0 + 1e-3))
        .map(|k| {
            format!(
                "coverage = clamp: direction {} receives {:.2} % more variance than the excitation table \
                 holds (its end values extended to {:.4}–{:.4} rad/s); the RMS shown is the table's",
                crate::response::DIRECTIONS[k],
                100.0 * (applied[k] / table[k] - 1.0),
                grid.omega[0],
                grid.omega[grid.len() - 1]
            )
        })
        .collect()
}

/// The PSD results of every output of `basis` under the deck PSD `deck`: the output reports,
/// the structure/excitation overlap and warnings (grid convergence).
pub fn psd_outputs(
    project: &Project,
    basis: &ModalBasis,
    xi: &[f64],
    deck: &DeckPsd,
    duration_s: f64,
    what: PsdPoint,
) -> Result<(Vec<OutputReport>, Stat, Vec<String>), crate::response::ResponseError> {
    let mut warnings = Vec::new();
    let opts = PsdOptions {
        grid: GridOptions { coverage: project.coverage, ..GridOptions::default() },
        check_convergence: what.check_convergence,
        ..PsdOptions::default()
    };
    let engine = PsdEngine::new(basis, deck, xi, &opts)?;
    if let Some(c) = &engine.convergence {
        if !c.converged {
            warnings.push(format!(
                "PSD grid not converged: mode {} changes by {:.2e} on refinement (tolerance {:.0e})",
                c.worst_mode, c.max_rel_change, c.tol
            ));
        }
    }
    // The reported RMS is the table's integral; coverage = clamp applies more (its end rows
    // extended beyond the table): say how much, per direction.
    let applied = engine.applied_covariance();
    warnings.extend(clamp_warnings(
        std::array::from_fn(|k| applied[k][k]),
        std::array::from_fn(|k| deck.variance(k)),
        &engine.grid,
    ));
    let total = overlap::structure_overlap(basis, xi, deck, None)?.total_percent;
    let overlaps = if what.output_overlaps {
        let grid = overlap::overlap_grid(basis, xi, deck)?;
        overlap::output_overlaps(basis, xi, &basis.outputs, deck, &grid, None)?
    } else {
        vec![Stat::na("not computed for sweep points"); basis.outputs.len()]
    };
    let mut outs = Vec::with_capacity(basis.outputs.len());
    for (o, ov) in basis.outputs.iter().zip(overlaps) {
        let r = summarize(&engine, o, duration_s, MaxOf::AbsY, None, ov)?;
        outs.push(OutputReport {
            name: r.name,
            unit: r.unit,
            rms: Stat::finite_or(r.rms, "non-finite σ"),
            mean: Stat::finite_or(r.mean, "non-finite mean"),
            nu0_hz: r.nu0_hz,
            davenport: DavenportReport {
                max_of: r.davenport.max_of,
                peak_factor: r.davenport.peak_factor,
                peak_factor_std: r.davenport.peak_factor_std,
                expected_max: r.davenport.expected_max,
            },
            rsm: RsmReport::NotApplicable { not_applicable: PSD_NO_RSM.into() },
            overlap_percent: r.overlap_percent,
        });
    }
    Ok((outs, total, warnings))
}

/// Response stage: results of one case from the basis, damping and excitation. The
/// critical-outputs ranking here has no limits (a warning says so when the project gives
/// some): [`Pipeline::run`] uses [`response_stage_with_limits`].
pub fn response_stage(
    project: &Project,
    case: &CaseSpec,
    basis: &ModalBasis,
    exc: &ExcitationResult,
) -> Result<CaseResult, ProjectError> {
    let xi = damping_ratios(project, basis)?;
    let mut r = response_stage_with_limits(project, case, basis, exc, &[], &xi)?;
    if project.outputs.iter().any(|o| o.limit.is_some()) {
        r.warnings.push("critical outputs ranked without the [[output]] limits".into());
    }
    Ok(r)
}

/// The damping ratio of each mode of `basis` under the project's `[damping]` (computed once
/// per run: the response of every case, the sweeps and [`Artefacts::xi`] share it).
pub fn damping_ratios(project: &Project, basis: &ModalBasis) -> Result<Vec<f64>, ProjectError> {
    project
        .damping
        .ratios(&basis.omega)
        .map_err(|e| ProjectError::Analysis(format!("{}: [damping]: {e}", project.file.display())))
}

/// [`response_stage`] with the limit of each basis output (from [`basis_stage_with_limits`];
/// an empty slice means no limits) and the damping ratios `xi` of the basis's modes (from
/// [`damping_ratios`]).
pub fn response_stage_with_limits(
    project: &Project,
    case: &CaseSpec,
    basis: &ModalBasis,
    exc: &ExcitationResult,
    limits: &[Option<f64>],
    xi: &[f64],
) -> Result<CaseResult, ProjectError> {
    if xi.len() != basis.len() {
        return Err(ProjectError::Analysis(format!(
            "case \"{}\": {} damping ratios for {} modes",
            case.name,
            xi.len(),
            basis.len()
        )));
    }
    if !limits.is_empty() && limits.len() != basis.outputs.len() {
        return Err(ProjectError::Analysis(format!(
            "case \"{}\": {} output limits for {} outputs",
            case.name,
            limits.len(),
            basis.outputs.len()
        )));
    }
    let analysis = |e: &dyn std::fmt::Display| ProjectError::Analysis(format!("case \"{}\": {e}", case.name));
    let modes = basis
        .omega
        .iter()
        .zip(xi)
        .enumerate()
        .map(|(i, (w, x))| ModeReport { mode: i + 1, f_hz: w / (2.0 * std::f64::consts::PI), xi: *x })
        .collect();
    let mut warnings = exc.summary.warnings.clone();
    let coverage = project.coverage;
    let (outputs, overlap_percent) = match &exc.excitation {
        Excitation::Psd(deck) => {
            let duration_s = exc.summary.duration_h.unwrap_or(0.0) * 3600.0;
            let (outs, total, w) = psd_outputs(project, basis, xi, deck, duration_s, PsdPoint::CASE)
                .map_err(|e| analysis(&e))?;
            warnings.extend(w);
            (outs, total)
        }
        Excitation::Amplitude(_) | Excitation::Design(_) => {
            let spectrum = match &exc.excitation {
                Excitation::Amplitude(a) => RsmSpectrum::Amplitude(a),
                Excitation::Design(d) => RsmSpectrum::Design(d),
                Excitation::Psd(_) => unreachable!("matched above"),
            };
            if let Excitation::Amplitude(a) = &exc.excitation {
                warnings.extend(rsm::band_warning(basis, a));
            }
            let maxima = rsm::modal_maxima(basis, xi, spectrum, RsmVariant::Peak, coverage)
                .map_err(|e| analysis(&e))?;
            let na = || Stat::na(RSM_NO_PSD);
            let rigid = rsm::rigid_term(basis, xi, spectrum);
            let mut outs = Vec::new();
            for o in &basis.outputs {
                let r = rsm::combine_with_rigid(basis, xi, &maxima, o, DirectionRule::Srss, Some(&rigid))
                    .map_err(|e| analysis(&e))?;
                for w in r.warnings {
                    let w = format!("{}: {w}", o.name);
                    if !warnings.contains(&w) {
                        warnings.push(w);
                    }
                }
                outs.push(OutputReport {
                    name: o.name.clone(),
                    unit: o.quantity.unit(),
                    rms: na(),
                    mean: na(),
                    nu0_hz: na(),
                    davenport: DavenportReport {
                        max_of: MaxOf::AbsY,
                        peak_factor: na(),
                        peak_factor_std: na(),
                        expected_max: na(),
                    },
                    rsm: RsmReport::Value(RsmSummary {
                        srss: r.combined.srss,
                        cqc: r.combined.cqc,
                        abs: r.combined.abs,
                    }),
                    overlap_percent: Stat::na("response-spectrum case: the overlap needs a PSD"),
                });
            }
            (outs, Stat::na("response-spectrum case: the overlap needs a PSD"))
        }
    };
    let critical = critical_ranking(&outputs, limits, matches!(exc.excitation, Excitation::Psd(_)));
    Ok(CaseResult {
        name: case.name.clone(),
        excitation: exc.summary.clone(),
        modes,
        overlap_percent,
        outputs,
        critical,
        warnings,
    })
}

/// The critical-outputs ranking of a case's outputs (`crate::response::critical`).
fn critical_ranking(outputs: &[OutputReport], limits: &[Option<f64>], psd: bool) -> CriticalRanking {
    let why = |s: &Stat| match s {
        Stat::Value(v) => Ok(*v),
        Stat::NotApplicable { not_applicable } => Err(not_applicable.clone()),
    };
    let items: Vec<CriticalInput> = outputs
        .iter()
        .enumerate()
        .map(|(i, o)| CriticalInput {
            name: o.name.clone(),
            unit: o.unit,
            value: if psd {
                why(&o.davenport.expected_max)
            } else {
                match &o.rsm {
                    RsmReport::Value(r) => Ok(r.cqc),
                    RsmReport::NotApplicable { not_applicable } => Err(not_applicable.clone()),
                }
            },
            limit: limits.get(i).copied().flatten(),
        })
        .collect();
    critical::rank(&items, if psd { CriticalValue::DavenportExpectedMax } else { CriticalValue::RsmCqc })
}

// ---------------------------------------------------------------- the pipeline

/// Where the modes of a run came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModesSource {
    Solved,
    DiskCache,
    Memory,
    /// Read from `[model] basis = "FILE"` (`ModelSummary::modes_from` says where from).
    Imported,
}

/// The model part of a run result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    pub file: String,
    pub nodes: usize,
    pub elements: usize,
    pub free_dofs: usize,
    pub modes: usize,
    pub modes_source: ModesSource,
    pub reference_point_m: [f64; 3],
    pub total_mass_kg: f64,
    /// Imported modes: the file, its format, code and date, the participation factors' source.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes_from: Option<super::imported::ModesFrom>,
}

/// The whole result of a run (`deckspec run --format json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    pub schema: &'static str,
    pub project: String,
    pub model: ModelSummary,
    #[serde(serialize_with = "serialize_arcs")]
    pub cases: Vec<Arc<CaseResult>>,
    /// Model and project diagnostics, each starting `note:` or `warning:`.
    pub warnings: Vec<String>,
    /// Notices (cache rebuilt, …).
    pub notices: Vec<String>,
    pub timings: StageTimings,
    pub counters: StageCounters,
    /// The `[[sweep]]` results (all sweeps, or those over the case of `--case`).
    #[serde(serialize_with = "serialize_sweeps")]
    pub sweeps: Vec<Arc<SweepResult>>,
    /// The `[[long_term]]` results (all sets, or those over the case of `--case`).
    #[serde(serialize_with = "serialize_long_terms")]
    pub long_term: Vec<Arc<LongTermResult>>,
    /// What the numbers were computed from (for figures and the workbench; not serialised).
    #[serde(skip)]
    pub artefacts: Artefacts,
}

/// The computed artefacts behind a [`RunResult`]: shared, immutable stage results that the
/// figure builders and the workbench read (curves are derived from these, never recomputed
/// from files).
#[derive(Debug, Clone)]
pub struct Artefacts {
    pub model: Arc<Model>,
    pub analysis: Arc<ModalAnalysis>,
    /// Flexible modes and the `[[output]]` coefficients.
    pub basis: Arc<ModalBasis>,
    /// The excitation of each case of [`RunResult::cases`], in the same order.
    pub excitations: Vec<Arc<ExcitationResult>>,
    /// Damping ratio of each mode of `basis`.
    pub xi: Vec<f64>,
    /// Imported modes (`[model] basis`): the file's modes with its node table (the
    /// workbench and the mode-shape figures draw them; `analysis` has no modes then).
    pub imported: Option<Arc<crate::modal::ImportedModes>>,
}

/// Two artefact sets are equal when they give the same numbers: same basis, damping and
/// excitations (the model and assembly are behind the basis).
impl PartialEq for Artefacts {
    fn eq(&self, other: &Self) -> bool {
        self.basis == other.basis && self.xi == other.xi && self.excitations == other.excitations
    }
}

fn serialize_sweeps<S: serde::Serializer>(v: &[Arc<SweepResult>], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|c| &**c))
}

fn serialize_long_terms<S: serde::Serializer>(v: &[Arc<LongTermResult>], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|c| &**c))
}

fn serialize_arcs<S: serde::Serializer>(v: &[Arc<CaseResult>], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|c| &**c))
}

/// Mode-cache files kept per project (the most recent ones).
pub const CACHE_KEEP: usize = 4;

/// A progress callback.
pub type Progress = Box<dyn Fn(&str) + Send>;

/// What [`Pipeline::check`] found in a valid project.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Warnings, one line each (`file:line:col: warning: …`).
    pub warnings: Vec<String>,
    /// The mesh quality of the model's shells; `None` without shells.
    pub mesh_quality: Option<crate::element::MeshQuality>,
}

/// The pipeline with its per-stage caches (each keyed by the hash of the stage's inputs).
#[derive(Default)]
pub struct Pipeline {
    /// The last parse: the model path, the files read (with digests), key and model.
    parse: Option<(PathBuf, Vec<crate::input::SourceFile>, String, Arc<Model>)>,
    /// The files of the last parse, successful or not.
    model_files: ModelFiles,
    modes: Option<(String, Arc<ModalAnalysis>, ModesSource)>,
    basis: Option<(String, Arc<ModalBasis>)>,
    /// The `limit` of each output of `basis` (same key).
    limits: Option<(String, Arc<Vec<Option<f64>>>)>,
    excitation: HashMap<String, Arc<ExcitationResult>>,
    response: HashMap<String, Arc<CaseResult>>,
    sweeps: HashMap<String, Arc<SweepResult>>,
    long_terms: HashMap<String, Arc<LongTermResult>>,
    /// The symbolic factorisation of the last eigen solve, kept for the next solve on the same
    /// sparsity pattern (`crate::eigen::Symbolic::serves`): a density edit re-assembles and
    /// refactorises numerically, but does not analyse again. Memory only.
    symbolic: Option<crate::eigen::Symbolic>,
    /// Stage run counts since creation.
    pub counters: StageCounters,
    /// Use the on-disk mode cache in `<project>/.deckspec/` (default true).
    pub disk_cache: bool,
    /// Progress messages (stderr in the CLI).
    pub progress: Option<Progress>,
    /// The import stage of `[model] basis = "FILE"` projects.
    pub imported: super::imported::ImportCache,
}

impl Pipeline {
    /// A pipeline with empty caches, using the disk cache.
    pub fn new() -> Self {
        Self { disk_cache: true, ..Self::default() }
    }

    /// The files the model's reader opened in the last parse (or that the last cached parse
    /// read), successful or not: what a watcher watches.
    pub fn model_files(&self) -> &ModelFiles {
        &self.model_files
    }

    fn say(&self, msg: &str) {
        if let Some(p) = &self.progress {
            p(msg);
        }
    }

    /// The import stage of a `[model] basis` project (`None` for a model deckspec solves).
    fn import(&mut self, project: &Project) -> Result<Option<super::imported::ImportedFront>, ProjectError> {
        let Some(spec) = &project.model.basis else { return Ok(None) };
        let progress = &self.progress;
        let say = |m: &str| {
            if let Some(p) = progress {
                p(m);
            }
        };
        let f = self.imported.front(project, spec, &say, &mut self.counters.parse);
        self.model_files = match &f {
            Ok(f) => f.files.clone(),
            Err(_) => ModelFiles {
                files: Vec::new(),
                unreadable: project.referenced_files().into_iter().take(1).collect(),
            },
        };
        f.map(Some)
    }

    /// Parse stage (cached) and validation; returns the model, its hash and warnings.
    fn parsed(
        &mut self,
        project: &Project,
        t: &mut StageTimings,
    ) -> Result<(Arc<Model>, String, Vec<String>), ProjectError> {
        let path = &project.model.file;
        // The cached parse serves while every file it read holds the bytes it parsed; the
        // bytes read for that check are handed to the reader, so no file is read twice.
        let mut preread = crate::input::Preread::default();
        if let Some((p, files, key, m)) = &self.parse {
            if p == path {
                let (same, pre) = crate::input::Preread::check(files);
                if same {
                    let (key, m) = (key.clone(), Arc::clone(m));
                    self.model_files = ModelFiles { files: files.clone(), unreadable: Vec::new() };
                    let mut warnings: Vec<String> = m.warnings.iter().map(ToString::to_string).collect();
                    warnings.extend(validate(project, &m)?);
                    return Ok((m, key, warnings));
                }
                preread = pre;
            }
        }
        self.say(&format!("parsing {}", path.display()));
        let t0 = Instant::now();
        let read = crate::input::read_model_with(path, preread);
        self.model_files = ModelFiles { files: read.files.clone(), unreadable: read.unreadable.clone() };
        let m = Arc::new(read.model.map_err(|e| ProjectError::Input(e.to_string()))?);
        t.parse_s = t0.elapsed().as_secs_f64();
        self.counters.parse += 1;
        let key = parse_key(&read.files);
        self.parse = Some((path.clone(), read.files, key.clone(), Arc::clone(&m)));
        let model = m;
        let mut warnings: Vec<String> = model.warnings.iter().map(ToString::to_string).collect();
        warnings.extend(validate(project, &model)?);
        Ok((model, key, warnings))
    }

    fn excitations(
        &mut self,
        project: &Project,
        cases: &[&CaseSpec],
        t: &mut StageTimings,
    ) -> Result<Vec<(String, Arc<ExcitationResult>)>, ProjectError> {
        let mut out = Vec::new();
        for case in cases {
            let files = case_files(case)?;
            let spec = json_bytes(&case.kind);
            let mut parts: Vec<&[u8]> = vec![&spec];
            for (_, text) in &files {
                parts.push(text.as_bytes());
            }
            let key = hash_parts(&parts);
            let exc = if let Some(e) = self.excitation.get(&key) {
                Arc::clone(e)
            } else {
                self.say(&format!("excitation: case \"{}\"", case.name));
                let t0 = Instant::now();
                let e = Arc::new(excitation_stage(project, case, &files)?);
                t.excitation_s += t0.elapsed().as_secs_f64();
                self.counters.excitation += 1;
                self.excitation.insert(key.clone(), Arc::clone(&e));
                e
            };
            out.push((key, exc));
        }
        Ok(out)
    }

    fn select<'p>(project: &'p Project, case: Option<&str>) -> Result<Vec<&'p CaseSpec>, ProjectError> {
        match case {
            None => Ok(project.cases.iter().collect()),
            Some(name) => match project.cases.iter().find(|c| c.name == name) {
                Some(c) => Ok(vec![c]),
                None => Err(ProjectError::Input(format!(
                    "no case named \"{name}\" in {} (cases: {})",
                    project.file.display(),
                    project.cases.iter().map(|c| format!("\"{}\"", c.name)).collect::<Vec<_>>().join(", ")
                ))),
            },
        }
    }

    /// `deckspec check`: parse and validate everything without solving; returns warnings.
    pub fn check(&mut self, project: &Project) -> Result<CheckReport, ProjectError> {
        let mut t = StageTimings::default();
        let (mut warnings, mesh_quality) = if let Some(f) = self.import(project)? {
            // imported modes: the import's checks and the outputs the file must supply
            super::imported::basis_stage(project, &f)?;
            (f.analysis.warnings.iter().map(ToString::to_string).collect(), None)
        } else {
            let (model, _, mut warnings) = self.parsed(project, &mut t)?;
            // The shells' mesh quality (VERIFICATION B7), as a run would meet it: an error stops.
            let quality: Vec<crate::model::Diagnostic> =
                (0..model.elements.len()).flat_map(|e| crate::element::element_warnings(&model, e)).collect();
            if let Some(error) = quality.iter().find(|d| d.severity == crate::model::Severity::Error) {
                return Err(ProjectError::Input(error.to_string()));
            }
            warnings.extend(quality.iter().map(ToString::to_string));
            warnings.extend(crate::element::model_warnings(&model).iter().map(ToString::to_string));
            (warnings, crate::element::mesh_quality(&model))
        };
        let cases = Self::select(project, None)?;
        for (case, (_, e)) in cases.iter().zip(self.excitations(project, &cases, &mut t)?) {
            warnings
                .extend(e.summary.warnings.iter().map(|w| format!("warning: case \"{}\": {w}", case.name)));
        }
        // Scatter diagrams of the sweeps are read and checked too.
        for spec in &project.sweeps {
            if let super::file::SweepGrid::Scatter { file } = &spec.grid {
                crate::excitation::sea_state::ScatterDiagram::parse(&show(file), &read(file)?)
                    .map_err(|e| ProjectError::Input(e.to_string()))?;
            }
        }
        for spec in &project.long_terms {
            let d = crate::excitation::sea_state::ScatterDiagram::parse(
                &show(&spec.scatter),
                &read(&spec.scatter)?,
            )
            .map_err(|e| ProjectError::Input(e.to_string()))?;
            warnings.extend(spec.warnings.iter().cloned());
            // the same words as the run's (`CellSet::from_scatter` carries them there)
            warnings.extend(d.normalised.map(|m| format!("warning: [[long_term]] \"{}\": {m}", spec.name)));
        }
        Ok(CheckReport { warnings, mesh_quality })
    }

    fn modal(
        &mut self,
        project: &Project,
        model: &Model,
        parse_key: &str,
        notices: &mut Vec<String>,
        t: &mut StageTimings,
    ) -> Result<(Arc<ModalAnalysis>, String, ModesSource), ProjectError> {
        let m = &project.model;
        // The preload enters only when given, so the keys of projects without one stay as they were.
        let spec = match &m.preload {
            None => json_bytes(&(m.modes, m.mass, &m.base, m.base_point_m)),
            Some(p) => json_bytes(&(m.modes, m.mass, &m.base, m.base_point_m, p)),
        };
        // The cache's format and the formulation it was solved with are part of the key: a
        // build with a corrected element never reads the modes of an older one.
        let key = hash_parts(&[parse_key.as_bytes(), &spec, cache::key_salt().as_bytes()]);
        if let Some((k, a, _)) = &self.modes {
            if *k == key {
                return Ok((Arc::clone(a), key, ModesSource::Memory));
            }
        }
        let dir = project.dir.join(".deckspec");
        let t0 = Instant::now();
        let mut loaded = None;
        if self.disk_cache {
            match cache::load(&dir, &key) {
                Ok(modes) => loaded = Some(modes),
                Err(cache::CacheMiss::Absent) => {}
                Err(cache::CacheMiss::Corrupt(why)) => {
                    let n = format!(
                        "mode cache {} unusable ({why}): rebuilt",
                        cache::cache_path(&dir, &key).display()
                    );
                    self.say(&n);
                    notices.push(n);
                }
            }
        }
        let (analysis, source) = match loaded.map(|modes| analysis_from_modes(project, model, modes)) {
            Some(Ok(a)) => {
                self.counters.modes_loaded += 1;
                self.counters.assembly += 1;
                (a, ModesSource::DiskCache)
            }
            other => {
                if let Some(Err(e)) = other {
                    let n = format!(
                        "mode cache {} failed its check against K and M ({e}): discarded, modes solved afresh",
                        cache::cache_path(&dir, &key).display()
                    );
                    self.say(&n);
                    notices.push(n);
                }
                self.say(&format!("solving {} modes", m.modes));
                let progress = self.progress.take();
                let say = |m: &str| {
                    if let Some(p) = &progress {
                        p(m);
                    }
                };
                let a = modes_stage_reusing(project, model, &mut self.symbolic, &mut self.counters, &say);
                self.progress = progress;
                let a = a?;
                self.counters.modes_solved += 1;
                if self.disk_cache {
                    if let Err(e) = cache::store(&dir, &key, &a.modes) {
                        notices.push(format!("could not write the mode cache in {}: {e}", dir.display()));
                    }
                    cache::prune(&dir, CACHE_KEEP);
                }
                (a, ModesSource::Solved)
            }
        };
        t.modes_s = t0.elapsed().as_secs_f64();
        let a = Arc::new(analysis);
        self.modes = Some((key.clone(), Arc::clone(&a), source));
        Ok((a, key, source))
    }

    /// Runs the project (all cases, or the one named), reusing every stage whose inputs are
    /// unchanged since the last run.
    pub fn run(&mut self, project: &Project, case: Option<&str>) -> Result<RunResult, ProjectError> {
        self.run_cancellable(project, case, &Cancel::never()).map_err(|s| match s {
            RunStop::Failed(e) => e,
            // `Cancel::never` cannot fire; kept total rather than panicking.
            RunStop::Cancelled => ProjectError::Analysis("run cancelled".into()),
        })
    }

    /// [`Pipeline::run`] that gives up at the next stage boundary (or the next case of the
    /// response loop) once `cancel` fires. Stages finished before that stay cached, so the
    /// superseding run reuses them. The eigen solve itself is not interrupted: its result
    /// is cached (memory and disk) and is what a superseding damping or sea edit needs.
    pub fn run_cancellable(
        &mut self,
        project: &Project,
        case: Option<&str>,
        cancel: &Cancel,
    ) -> Result<RunResult, RunStop> {
        let mut t = StageTimings::default();
        let mut notices = Vec::new();
        let cases = Self::select(project, case)?;
        cancel.check()?;
        let t0 = Instant::now();
        let imported = self.import(project)?;
        let (model, parse_key, mut warnings) = match &imported {
            Some(f) => {
                t.modes_s = t0.elapsed().as_secs_f64();
                (Arc::clone(&f.model), f.key.clone(), Vec::new())
            }
            None => self.parsed(project, &mut t)?,
        };
        cancel.check()?;
        let excitations = self.excitations(project, &cases, &mut t)?;
        cancel.check()?;
        let (analysis, modes_key, source) = match &imported {
            Some(f) => (Arc::clone(&f.analysis), f.key.clone(), ModesSource::Imported),
            None => self.modal(project, &model, &parse_key, &mut notices, &mut t)?,
        };
        cancel.check()?;
        warnings.extend(analysis.warnings.iter().map(ToString::to_string));

        let outputs = json_bytes(&project.outputs);
        let basis_key = hash_parts(&[modes_key.as_bytes(), &outputs]);
        let (basis, limits) = match (&self.basis, &self.limits) {
            (Some((k, b)), Some((kl, l))) if *k == basis_key && *kl == basis_key => {
                (Arc::clone(b), Arc::clone(l))
            }
            _ => {
                let t0 = Instant::now();
                let (b, l) = match &imported {
                    Some(f) => super::imported::basis_stage(project, f)?,
                    None => basis_stage_with_limits(project, &model, &analysis)?,
                };
                let (b, l) = (Arc::new(b), Arc::new(l));
                t.basis_s = t0.elapsed().as_secs_f64();
                self.counters.basis += 1;
                self.basis = Some((basis_key.clone(), Arc::clone(&b)));
                self.limits = Some((basis_key.clone(), Arc::clone(&l)));
                (b, l)
            }
        };

        let damping = json_bytes(&project.damping);
        let coverage = json_bytes(&project.coverage);
        // Once per run: every case, the sweeps and the artefacts use these ratios.
        let xi = damping_ratios(project, &basis)?;
        // The cases missing from the cache run in parallel (they are independent; the PSD
        // engine's own parallel parts leave serial stretches, e.g. the grid sampling of the
        // deck PSD, that a second case fills). Cancellation is checked before them.
        let used: Vec<String> = cases
            .iter()
            .zip(&excitations)
            .map(|(case, (exc_key, _))| {
                hash_parts(&[
                    basis_key.as_bytes(),
                    exc_key.as_bytes(),
                    &damping,
                    &coverage,
                    case.name.as_bytes(),
                ])
            })
            .collect();
        cancel.check()?;
        let todo: Vec<usize> = (0..cases.len()).filter(|&i| !self.response.contains_key(&used[i])).collect();
        for &i in &todo {
            self.say(&format!("response: case \"{}\"", cases[i].name));
        }
        let t0 = Instant::now();
        let computed = {
            use rayon::prelude::*;
            todo.par_iter()
                .map(|&i| {
                    response_stage_with_limits(project, cases[i], &basis, &excitations[i].1, &limits, &xi)
                        .map(|r| (i, Arc::new(r)))
                })
                .collect::<Vec<_>>()
                .into_iter()
                // The first failing case in the project's order, as a serial loop would report.
                .collect::<Result<Vec<_>, ProjectError>>()?
        };
        if !todo.is_empty() {
            t.response_s += t0.elapsed().as_secs_f64();
        }
        for (i, r) in computed {
            self.counters.response += 1;
            self.response.insert(used[i].clone(), r);
        }
        let results: Vec<Arc<CaseResult>> = used
            .iter()
            .map(|k| {
                self.response
                    .get(k)
                    .map(Arc::clone)
                    .ok_or_else(|| ProjectError::Analysis("response missing from the cache".into()))
            })
            .collect::<Result<_, _>>()?;
        // Sweeps over the run's cases: keyed by the basis, the sweep, the swept case's spec and
        // files, the scatter file, damping and coverage (a damping edit reruns them on the
        // same basis; a sea-state edit of another case does not).
        let mut sweeps = Vec::new();
        let mut sweep_keys = Vec::new();
        for spec in project.sweeps.iter().filter(|s| case.is_none_or(|c| c == s.case)) {
            let Some(swept) = project.cases.iter().find(|c| c.name == spec.case) else {
                return Err(ProjectError::Input(format!(
                    "{}: [[sweep]] \"{}\": no case \"{}\"",
                    project.at(spec.loc),
                    spec.name,
                    spec.case
                ))
                .into());
            };
            let files = case_files(swept)?;
            let scatter = match &spec.grid {
                super::file::SweepGrid::Scatter { file } => Some((file.clone(), read(file)?)),
                _ => None,
            };
            let spec_bytes = json_bytes(spec);
            let case_bytes = json_bytes(&swept.kind);
            let mut parts: Vec<&[u8]> = vec![
                basis_key.as_bytes(),
                &spec_bytes,
                &case_bytes,
                &damping,
                &coverage,
                swept.name.as_bytes(),
            ];
            for (_, text) in files.iter().chain(scatter.iter()) {
                parts.push(text.as_bytes());
            }
            let key = hash_parts(&parts);
            cancel.check()?;
            let r = if let Some(r) = self.sweeps.get(&key) {
                Arc::clone(r)
            } else {
                let t0 = Instant::now();
                let (r, computed) =
                    super::sweep::through_disk(self.disk_cache, project, &key, &mut notices, || {
                        self.say(&format!("sweep \"{}\" over case \"{}\"", spec.name, spec.case));
                        sweep_stage(project, spec, swept, &files, scatter.as_ref(), &basis, &xi)
                    })?;
                let r = Arc::new(r);
                if computed {
                    t.sweep_s += t0.elapsed().as_secs_f64();
                    self.counters.sweep += 1;
                }
                self.sweeps.insert(key.clone(), Arc::clone(&r));
                r
            };
            sweep_keys.push(key);
            sweeps.push(r);
        }
        self.sweeps.retain(|k, _| sweep_keys.contains(k));
        let progress = self.progress.take();
        let say = |m: &str| {
            if let Some(p) = &progress {
                p(m);
            }
        };
        let lt = long_term_sets(
            &mut self.long_terms,
            project,
            case,
            &basis_key,
            &basis,
            &xi,
            &say,
            cancel,
            (self.disk_cache, &mut notices),
        );
        self.progress = progress;
        let (long_term, computed, seconds) = lt?;
        self.counters.long_term += computed;
        t.long_term_s += seconds;

        // Keep only what this run used (a watcher's edits would otherwise pile up).
        self.response.retain(|k, _| used.contains(k));
        let exc_keys: Vec<&String> = excitations.iter().map(|(k, _)| k).collect();
        self.excitation.retain(|k, _| exc_keys.contains(&k));

        Ok(RunResult {
            schema: RUN_SCHEMA,
            project: project.dir.display().to_string(),
            model: ModelSummary {
                file: project.model.file.display().to_string(),
                nodes: match &imported {
                    Some(f) => f.modes.nodes.as_ref().map_or(0, crate::modal::imported::NodeTable::len),
                    None => model.nodes.len(),
                },
                elements: model.elements.len(),
                free_dofs: analysis.system.n(),
                modes: basis.len(),
                modes_source: source,
                reference_point_m: analysis.reference,
                total_mass_kg: analysis.total_mass[0].max(analysis.total_mass[1]).max(analysis.total_mass[2]),
                modes_from: imported.as_ref().map(|f| f.from.clone()),
            },
            cases: results,
            warnings,
            notices,
            timings: t,
            counters: self.counters,
            sweeps,
            long_term,
            artefacts: Artefacts {
                xi,
                model,
                analysis,
                basis,
                excitations: excitations.into_iter().map(|(_, e)| e).collect(),
                imported: imported.as_ref().map(|f| Arc::clone(&f.modes)),
            },
        })
    }
}
