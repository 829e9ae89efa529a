//! The modes stage: the modal analysis of the model as the project solves it (mass
//! formulation, preload, base reference point), solved, or rebuilt around cached modes after
//! their check against K and M as assembled now.

use std::time::Instant;

use super::counters::StageCounters;
use crate::assembly::Topology;
use crate::eigen::{EigenOptions, ModeSet};
use crate::model::Model;
use crate::modes::{ModalAnalysis, ModalOptions, Timing};
use crate::project::ProjectError;
use crate::project::file::Project;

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
pub(super) fn with_mass(project: &Project, model: &Model) -> Result<Model, ProjectError> {
    let mut m = model.clone();
    m.mass_formulation = project.model.mass;
    if let Some(case) = super::parse::load_case(project, model)? {
        m.preload = Some(case);
    }
    Ok(m)
}

/// Element matrices of every element of `model` (in parallel); with a [`Model::preload`],
/// those of the prestressed system about its static state ([`crate::statics::prestress`]).
pub(super) fn all_element_matrices(
    model: &Model,
) -> Result<Vec<crate::element::ElementMatrices>, ProjectError> {
    Ok(solved_system(model)?.0)
}

/// Element matrices, the model the modal analysis takes them with and the static state of
/// its preload (if any).
type SolvedSystem<'a> =
    (Vec<crate::element::ElementMatrices>, std::borrow::Cow<'a, Model>, Option<crate::statics::StaticState>);

/// [`all_element_matrices`] and the model the modal analysis takes them with: `model`
/// itself, or with a preload [`crate::statics::held_by_tension`] (its tensioned trusses hold
/// their nodes for the rigid-body decision).
fn solved_system(model: &Model) -> Result<SolvedSystem<'_>, ProjectError> {
    use rayon::prelude::*;
    let size = model.size();
    if let Some(case) = &model.preload {
        let (state, elems) = crate::statics::prestress(model, case, size).map_err(statics_error)?;
        let held = crate::statics::held_by_tension(model, &state);
        return Ok((elems, std::borrow::Cow::Owned(held), Some(state)));
    }
    (0..model.elements.len())
        .into_par_iter()
        .map(|e| crate::element::element_matrices_in(model, e, size))
        .collect::<Result<Vec<_>, _>>()
        .map(|elems| (elems, std::borrow::Cow::Borrowed(model), None))
        .map_err(ProjectError::from)
}

/// Modes stage (solve): the modal analysis of the model with the project's mass, preload and
/// base, reusing `symbolic` (the pipeline's kept symbolic factorisation; `None` for a first
/// solve) when it serves the assembled matrices (same pattern, `eigen::Symbolic::serves`),
/// else analysing afresh and keeping that; `counters` count what ran (assembly, symbolic
/// analysis, numeric factorisation) and `say` hears the solver's progress. A reused analysis
/// gives the same modes to rounding (it may order the elimination differently).
pub fn modes_stage(
    project: &Project,
    model: &Model,
    symbolic: &mut Option<crate::eigen::Symbolic>,
    counters: &mut StageCounters,
    say: &dyn Fn(&str),
) -> Result<ModalAnalysis, ProjectError> {
    use crate::eigen;
    let with = with_mass(project, model)?;
    let opts = modal_options(project, &with);
    let t0 = Instant::now();
    // With a preload: the prestressed system unchecked, its stability check after the solve
    // where the solve does not prove K + K_σ positive definite (as `crate::modes::analyse`
    // does; `crate::statics::proves_definite`), and its static solve's symbolic analysis
    // kept for the eigen solve where the pipeline's own does not serve.
    let mut pre = match &with.preload {
        Some(case) => {
            Some(crate::statics::prestress_unchecked(&with, case, with.size()).map_err(statics_error)?)
        }
        None => None,
    };
    let mut shared = pre.as_mut().and_then(|p| p.symbolic.take());
    let unproven = std::cell::Cell::new(pre.as_ref().is_some_and(crate::statics::Prestress::has_stress));
    let plain;
    let held;
    let (elems, model) = if let Some(p) = &pre {
        held = crate::statics::held_by_tension(&with, &p.state);
        (&p.elems[..], &held)
    } else {
        plain = solved_system(&with)?.0;
        (&plain[..], &with)
    };
    let timing = Timing { elements: t0.elapsed().as_secs_f64(), ..Timing::default() };
    let solve = |system: &crate::assembly::SystemMatrices| {
        counters.assembly += 1;
        let solved = if eigen::needs_symbolic(system, &opts.eigen) {
            if symbolic.as_ref().is_none_or(|s| !s.serves(system)) {
                *symbolic = None;
                // an analysis made for this solve either way: the static solve's or a new one
                *symbolic = Some(match shared.take().filter(|s| s.serves(system)) {
                    Some(s) => s,
                    None => eigen::Symbolic::new(system)?,
                });
                counters.symbolic += 1;
            }
            counters.numeric_factor += 1;
            eigen::solve_with_progress(
                system,
                &opts.eigen,
                symbolic.as_ref(),
                &crate::modes::eigen_lines(say),
            )
        } else {
            eigen::solve(system, &opts.eigen)
        };
        unproven.set(unproven.get() && !crate::statics::proves_definite(&solved, &opts.eigen));
        solved
    };
    let solved = ModalAnalysis::from_elements_with(model, elems, &opts, timing, solve);
    if let Some(p) = pre.as_ref().filter(|_| unproven.get()) {
        p.check_stability(&with).map_err(statics_error)?;
    }
    let mut analysis = solved.map_err(ProjectError::analysis)?;
    analysis.static_state = pre.map(|p| p.state);
    // The warnings in the order of `crate::modes::analyse`.
    let mut warnings = model.warnings.clone();
    warnings.extend((0..model.elements.len()).flat_map(|e| crate::element::element_warnings(model, e)));
    warnings.extend(crate::element::model_warnings(model));
    warnings.append(&mut analysis.warnings);
    analysis.warnings = warnings;
    Ok(analysis)
}

/// A statics error as the project reports it: a model error (bad input, exit code 2) as
/// such, the rest (a singular K, buckling) as an analysis error.
fn statics_error(e: crate::statics::StaticsError) -> ProjectError {
    match e {
        crate::statics::StaticsError::Model(e) => e.into(),
        e => ProjectError::analysis(e),
    }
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
    let (elems, model, state) = solved_system(&model)?;
    let (topology, warnings) = Topology::new(&model, &elems).map_err(ProjectError::from)?;
    let system = topology.assemble_values(&elems).map_err(ProjectError::from)?;
    crate::modes::check_finite(&model, &topology, &system).map_err(|e| match e {
        // the one error it returns: a bad input value that overflowed (exit code 2)
        crate::modes::AnalysisError::Model(m) => ProjectError::from(m),
        other => ProjectError::analysis(other),
    })?;
    let n = system.n();
    if modes.phi.nrows() != n || modes.lambda.len() != modes.phi.ncols() {
        return Err(ProjectError::analysis(format!(
            "cached modes have {} DOFs, the model {n}: cache entry is stale",
            modes.phi.nrows()
        )));
    }
    let (residual, m_norm, _) = crate::eigen::residuals(&system, &modes.lambda, &modes.phi);
    modes.residual = residual;
    crate::eigen::check_residuals(&mut modes).map_err(ProjectError::analysis)?;
    if let Some((j, g)) = m_norm.iter().enumerate().find(|(_, g)| g.is_nan() || (**g - 1.0).abs() > 1e-6) {
        return Err(ProjectError::analysis(format!(
            "mode {}: φᵀMφ = {g:.6e}, not 1 (not mass-normalised)",
            j + 1
        )));
    }
    let reference = reference_point(project, &model);
    let timing = Timing { assemble: t0.elapsed().as_secs_f64(), ..Timing::default() };
    let mut analysis =
        ModalAnalysis::from_modes(&model, topology, system, modes, reference, warnings, timing)
            .map_err(ProjectError::analysis)?;
    let mut all = model.warnings.clone();
    all.extend((0..model.elements.len()).flat_map(|e| crate::element::element_warnings(&model, e)));
    all.extend(crate::element::model_warnings(&model));
    all.append(&mut analysis.warnings);
    analysis.warnings = all;
    analysis.static_state = state;
    Ok(analysis)
}
