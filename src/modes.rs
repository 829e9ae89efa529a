//! Modal analysis of a model: element matrices → assembly → eigen solve → modal quantities
//! (frequencies, participation factors, effective masses and their fractions per base
//! direction, METHOD §1), with the checks of VERIFICATION B1, B5 and B18.

pub mod rigid;

use std::time::Instant;

use crate::assembly::{SystemMatrices, Topology, sym_upper_mul};
use crate::eigen::{self, EigenError, EigenOptions, ModeSet};
use crate::element::ElementMatrices;
use crate::modal::{ModalBasis, OutputCoefficients};
use crate::model::{Diagnostic, Model, ModelError};

/// Options of a modal analysis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModalOptions {
    pub eigen: EigenOptions,
    /// Base reference point (m); `None` = centroid of the supported nodes.
    pub reference: Option<[f64; 3]>,
}

/// What can stop a modal analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Eigen(#[from] EigenError),
    #[error("solver fault: {0}")]
    SolverFault(String),
    #[error("{0}")]
    Excitation(String),
    #[error(transparent)]
    Statics(#[from] crate::statics::StaticsError),
}

/// Wall-clock seconds of the stages.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Timing {
    pub elements: f64,
    pub assemble: f64,
    pub factor: f64,
    pub solve: f64,
    pub sturm: f64,
}

/// The result of a modal analysis.
#[derive(Debug, Clone)]
pub struct ModalAnalysis {
    pub topology: Topology,
    pub system: SystemMatrices,
    pub modes: ModeSet,
    /// Γ_ρk = φ_ρᵀ M R_k per mode (rigid modes included), k = x y z rx ry rz.
    pub participation: Vec<[f64; 6]>,
    /// R_kᵀ M R_k: mass (kg) per translation, mass moment of inertia (kg·m²) about the
    /// reference point per rotation, of the free DOFs.
    pub total_mass: [f64; 6],
    pub reference: [f64; 3],
    pub warnings: Vec<Diagnostic>,
    pub timing: Timing,
    /// The static state the modes are taken about (issue #19): `Some` for the prestressed
    /// modes of a load case ([`analyse_prestressed`], a project's `[model] preload`).
    pub static_state: Option<crate::statics::StaticState>,
}

pub use crate::modal::MASS_FRACTION_WARNING;

impl ModalAnalysis {
    /// Runs the analysis from already computed element matrices (`elems[i]` for
    /// `model.elements[i]`).
    pub fn from_elements(
        model: &Model,
        elems: &[ElementMatrices],
        opts: &ModalOptions,
        timing: Timing,
    ) -> Result<Self, AnalysisError> {
        Self::from_elements_with(model, elems, opts, timing, |system| eigen::solve(system, &opts.eigen))
    }

    /// [`Self::from_elements`] with the eigen solve supplied by the caller (the project
    /// pipeline passes one that reuses its kept symbolic factorisation,
    /// [`eigen::solve_with`]).
    pub fn from_elements_with(
        model: &Model,
        elems: &[ElementMatrices],
        opts: &ModalOptions,
        mut timing: Timing,
        solve: impl FnOnce(&SystemMatrices) -> Result<ModeSet, EigenError>,
    ) -> Result<Self, AnalysisError> {
        let t0 = Instant::now();
        let (topology, warnings) = Topology::new(model, elems)?;
        let system = topology.assemble_values(elems)?;
        check_finite(model, &topology, &system)?;
        timing.assemble = t0.elapsed().as_secs_f64();
        let modes = within_window(solve(&system)?, model.frequency_window_hz);
        timing.factor = modes.stats.factor_s;
        timing.solve = modes.stats.solve_s;
        timing.sturm = modes.stats.sturm_s;
        let reference = opts.reference.unwrap_or_else(|| base_centroid(model));
        Self::from_modes(model, topology, system, modes, reference, warnings, timing)
    }

    /// The one constructor of a modal analysis, for modes solved here or taken from a cache
    /// (or, later, imported): the assembled `topology` and `system` of `model` and eigenpairs
    /// of it. It attaches the participation factors Γ = φᵀMR and the rigid-body masses about
    /// `reference`, decides the rigid-body modes from the model ([`rigid`]) and runs every
    /// check: Σ m_eff ≤ total mass (a violation is a solver fault) and the mass-capture
    /// warnings. The residuals of `modes` are the caller's to have checked
    /// (`crate::eigen::check_residuals`; a solve does, a cache loader recomputes them).
    /// `warnings` (the assembly's) come first, then the modes' notes.
    pub fn from_modes(
        model: &Model,
        topology: Topology,
        system: SystemMatrices,
        mut modes: ModeSet,
        reference: [f64; 3],
        mut warnings: Vec<Diagnostic>,
        timing: Timing,
    ) -> Result<Self, AnalysisError> {
        let n = system.n();
        if modes.phi.nrows() != n
            || modes.lambda.len() != modes.phi.ncols()
            || modes.residual.len() != modes.lambda.len()
        {
            return Err(AnalysisError::SolverFault(format!(
                "{} modes of {} DOFs for a model of {n} free DOFs",
                modes.phi.ncols(),
                modes.phi.nrows()
            )));
        }
        for note in &modes.notes {
            warnings.push(Diagnostic::note(None, None, note.clone()));
        }
        let zero = crate::eigen::numerically_zero(
            &modes.lambda,
            &modes.phi,
            &crate::assembly::sym_upper_diagonal(&system.k),
            modes.stats.shift,
        );
        let content = rigid::rigid_content(model, &topology, &system, &modes);
        modes.rigid = rigid::count(&zero, &content);
        let r = topology.rigid_body_influence(model, reference);
        let mut mr = faer::Mat::<f64>::zeros(n, 6);
        for k in 0..6 {
            sym_upper_mul(&system.m, r.col_as_slice(k), mr.col_as_slice_mut(k));
        }
        let mut total_mass = [0.0; 6];
        for (k, t) in total_mass.iter_mut().enumerate() {
            *t = r.col_as_slice(k).iter().zip(mr.col_as_slice(k)).map(|(a, b)| a * b).sum();
        }
        let gamma = modes.phi.transpose() * &mr;
        let participation: Vec<[f64; 6]> =
            (0..modes.len()).map(|j| std::array::from_fn(|k| gamma[(j, k)])).collect();
        let analysis = Self {
            topology,
            system,
            modes,
            participation,
            total_mass,
            reference,
            warnings,
            timing,
            static_state: None,
        };
        analysis.check_effective_mass()
    }

    /// Σ m_eff ≤ total mass must hold (B5): a violation is a solver fault; less than 90 %
    /// in a translation draws a warning ([`crate::modal::effective_mass_check`], the check
    /// imported modes pass too).
    fn check_effective_mass(mut self) -> Result<Self, AnalysisError> {
        match crate::modal::effective_mass_check(&self.participation, &self.total_mass, 1e-8) {
            Err(e) => Err(AnalysisError::SolverFault(format!(
                "effective masses in direction {} sum to {:.6e}, more than the total {:.6e} (modes not M-orthonormal)",
                crate::model::Dof::ALL[e.direction].key(),
                e.sum,
                e.total
            ))),
            Ok(warnings) => {
                self.warnings.extend(warnings.into_iter().map(|w| Diagnostic::warning(None, None, w)));
                Ok(self)
            }
        }
    }

    /// Natural frequency of mode `i` (Hz).
    pub fn frequency_hz(&self, i: usize) -> f64 {
        self.modes.omega(i) / (2.0 * std::f64::consts::PI)
    }

    /// Effective-mass fraction Γ²/total of mode `i` in direction `k` (0 without mass).
    pub fn effective_mass_fraction(&self, i: usize, k: usize) -> f64 {
        let t = self.total_mass[k];
        if t > 0.0 { self.participation[i][k].powi(2) / t } else { 0.0 }
    }

    /// The modal basis for the spectral engine: flexible modes only (rigid-body modes are
    /// refused for base excitation, VERIFICATION B1).
    pub fn basis(&self, outputs: Vec<OutputCoefficients>) -> Result<ModalBasis, AnalysisError> {
        if let Some(b) = self.modes.stats.band.filter(|b| b.below > 0) {
            return Err(AnalysisError::Excitation(format!(
                "the modes are those of the *FREQUENCY band from {} Hz: the {} mode(s) below it are left \
                 out, and base excitation needs the lowest modes; remove the band's lower bound",
                b.lower_hz, b.below
            )));
        }
        if self.modes.rigid > 0 {
            return Err(AnalysisError::Excitation(format!(
                "the model has {} rigid-body or mechanism mode(s) (ω ≈ 0): base excitation of an \
                 unsupported model is refused; support the base node set",
                self.modes.rigid
            )));
        }
        Ok(ModalBasis {
            omega: (0..self.modes.len()).map(|i| self.modes.omega(i)).collect(),
            participation: self.participation.clone(),
            total_mass: self.total_mass,
            reference_point: self.reference,
            outputs,
        })
    }
}

/// The modes of `set` whose frequency lies in `window` (Hz, either bound optional; the
/// model's [`Model::frequency_window_hz`], Nastran EIGRL V1/V2), with a note saying what
/// was dropped.
fn within_window(mut set: ModeSet, window: [Option<f64>; 2]) -> ModeSet {
    if window == [None, None] {
        return set;
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    let lo = window[0].unwrap_or(f64::NEG_INFINITY);
    let hi = window[1].unwrap_or(f64::INFINITY);
    let keep: Vec<usize> = (0..set.len())
        .filter(|&i| {
            let f = set.omega(i) / two_pi;
            // a rigid-body mode (λ ≈ 0) is at 0 Hz
            let f = if i < set.rigid { 0.0 } else { f };
            f >= lo && f <= hi
        })
        .collect();
    if keep.len() == set.len() {
        // A band solve (V1 > 0, see [`window_band`]) counted the modes in the band exactly.
        if window[1].is_some() && set.stats.band.is_none() {
            set.notes.push(format!(
                "all {} modes solved lie in the frequency window {}: more may lie below its upper bound \
                 (ask for more modes)",
                set.len(),
                window_text(window)
            ));
        }
        return set;
    }
    let dropped = set.len() - keep.len();
    let n = set.phi.nrows();
    let phi = faer::Mat::<f64>::from_fn(n, keep.len(), |r, c| set.phi[(r, keep[c])]);
    let rigid = keep.iter().take_while(|&&i| i < set.rigid).count();
    set.notes.push(format!("{dropped} mode(s) outside the frequency window {} dropped", window_text(window)));
    ModeSet {
        lambda: keep.iter().map(|&i| set.lambda[i]).collect(),
        phi,
        residual: keep.iter().map(|&i| set.residual[i]).collect(),
        m_orthogonality: set.m_orthogonality,
        rigid,
        notes: set.notes,
        stats: set.stats,
    }
}

/// The eigen band a frequency window with a lower bound needs (Nastran EIGRL V1 > 0): the
/// modes below V1 must not count against the number asked for (ND), so the solve takes the
/// lowest ones at or above V1 (Sturm counts at the bounds) instead of dropping those below
/// from the lowest. `None` without a lower bound: then the lowest modes are the right ones
/// and the window only drops those above V2.
pub fn window_band(model: &Model) -> Option<eigen::Band> {
    let [lower, upper] = model.frequency_window_hz;
    lower.filter(|&v1| v1 > 0.0).map(|v1| eigen::Band::from_hz(v1, upper))
}

fn window_text(window: [Option<f64>; 2]) -> String {
    let b = |v: Option<f64>| v.map_or_else(|| "…".to_string(), |f| format!("{f} Hz"));
    format!("[{}, {}]", b(window[0]), b(window[1]))
}

/// K and M hold finite values only: an input near the limit of double precision (E or a mass
/// of 1e308) overflows in the element matrices; the error names the first node met.
pub fn check_finite(
    model: &Model,
    topology: &Topology,
    system: &SystemMatrices,
) -> Result<(), AnalysisError> {
    for (what, a) in [("stiffness matrix K", &system.k), ("mass matrix M", &system.m)] {
        if let Some(i) = crate::eigen::first_non_finite(a) {
            let owner = &topology.dofs.owners[i];
            let node = &model.nodes[owner.node];
            return Err(AnalysisError::Model(ModelError::new(
                Some(&node.loc),
                Some(node.id.to_string()),
                format!(
                    "the {what} holds a non-finite value (DOF {}): an input value near the limit of double \
                     precision (such as 1e308) overflowed in the element matrices",
                    crate::assembly::dof_name(owner.dof)
                ),
            )));
        }
    }
    Ok(())
}

/// The eigen solve's progress as lines for `say`: every event, except Lanczos blocks, which
/// come at most one a second (a 2,000-mode solve runs thousands of them).
pub fn eigen_lines(say: &dyn Fn(&str)) -> impl Fn(&eigen::EigenProgress) + '_ {
    let last = std::cell::Cell::new(None::<Instant>);
    move |p: &eigen::EigenProgress| {
        if matches!(p, eigen::EigenProgress::Block { .. }) {
            if last.get().is_some_and(|t: Instant| t.elapsed().as_secs_f64() < 1.0) {
                return;
            }
            last.set(Some(Instant::now()));
        }
        say(&p.to_string());
    }
}

/// Element matrices of every element (in parallel), then [`ModalAnalysis::from_elements`].
/// The model's `*FREQUENCY` band applies unless `opts` gives one.
pub fn analyse(model: &Model, opts: &ModalOptions) -> Result<ModalAnalysis, AnalysisError> {
    analyse_with_progress(model, opts, &|_| {})
}

/// [`analyse`] telling `say` what it does (a model with a [`Model::preload`] gives the modes
/// of [`analyse_prestressed`] about it): the stages (element matrices, assembly, the solve)
/// and the eigen solve's progress ([`eigen_lines`]: memory estimate, factorisation, Lanczos
/// blocks and converged pairs, Sturm check).
pub fn analyse_with_progress(
    model: &Model,
    opts: &ModalOptions,
    say: &dyn Fn(&str),
) -> Result<ModalAnalysis, AnalysisError> {
    use rayon::prelude::*;
    if let Some(case) = &model.preload {
        return Ok(analyse_prestressed_with_progress(model, case, opts, say)?.0);
    }
    let opts = &with_model_band(model, opts);
    say(&format!("element matrices of {} elements", model.elements.len()));
    let t0 = Instant::now();
    let size = model.size();
    let elems = (0..model.elements.len())
        .into_par_iter()
        .map(|e| crate::element::element_matrices_in(model, e, size))
        .collect::<Result<Vec<_>, _>>()?;
    let timing = Timing { elements: t0.elapsed().as_secs_f64(), ..Timing::default() };
    modes_of(model, &elems, opts, timing, say, None)
}

/// `opts` with the model's `*FREQUENCY` band (or its window's) unless `opts` gives one.
fn with_model_band(model: &Model, opts: &ModalOptions) -> ModalOptions {
    let mut opts = opts.clone();
    if opts.eigen.band.is_none() {
        opts.eigen.band = model
            .frequency_band
            .map(|b| eigen::Band::from_hz(b.lower_hz, b.upper_hz))
            .or_else(|| window_band(model));
    }
    opts
}

/// The prestressed system's part in [`modes_of`]: the static solve's symbolic analysis,
/// used where it serves the assembled K + K_σ and M, and whether the solve proved K + K_σ
/// positive definite ([`crate::statics::proves_definite`]; `unproven` is set to the
/// contrary once the solve has run).
struct Shared<'a> {
    symbolic: Option<&'a eigen::Symbolic>,
    unproven: &'a std::cell::Cell<bool>,
}

/// The modes of the element matrices `elems`, the model's and the elements' warnings ahead
/// of the analysis' own.
fn modes_of(
    model: &Model,
    elems: &[crate::element::ElementMatrices],
    opts: &ModalOptions,
    timing: Timing,
    say: &dyn Fn(&str),
    shared: Option<&Shared<'_>>,
) -> Result<ModalAnalysis, AnalysisError> {
    say("assembling K and M");
    let lines = eigen_lines(say);
    let mut analysis = ModalAnalysis::from_elements_with(model, elems, opts, timing, |system| {
        say(&format!("solving {} modes of {} free DOFs", opts.eigen.modes, system.n()));
        let symbolic = shared.and_then(|s| s.symbolic).filter(|s| s.serves(system));
        let solved = eigen::solve_with_progress(system, &opts.eigen, symbolic, &lines);
        if let Some(s) = shared {
            s.unproven.set(s.unproven.get() && !crate::statics::proves_definite(&solved, &opts.eigen));
        }
        solved
    })?;
    let mut warnings = model.warnings.clone();
    warnings.extend((0..model.elements.len()).flat_map(|e| crate::element::element_warnings(model, e)));
    warnings.extend(crate::element::model_warnings(model));
    warnings.append(&mut analysis.warnings);
    analysis.warnings = warnings;
    Ok(analysis)
}

/// Prestressed modes (issue #19): the linear static state of `case`
/// ([`crate::statics::prestress`]), then the modes of K + K_σ with M (the model's
/// `*FREQUENCY` band applies as in [`analyse`]). The static state comes back with the modes
/// (displacements, reactions, element forces). An empty load case gives the modes of
/// [`analyse`] (with cables allowed to take no initial tension only if the case tensions
/// them).
pub fn analyse_prestressed(
    model: &Model,
    case: &crate::model::LoadCase,
    opts: &ModalOptions,
) -> Result<(ModalAnalysis, crate::statics::StaticState), AnalysisError> {
    analyse_prestressed_with_progress(model, case, opts, &|_| {})
}

/// [`analyse_prestressed`] telling `say` what it does (as [`analyse_with_progress`]).
pub fn analyse_prestressed_with_progress(
    model: &Model,
    case: &crate::model::LoadCase,
    opts: &ModalOptions,
    say: &dyn Fn(&str),
) -> Result<(ModalAnalysis, crate::statics::StaticState), AnalysisError> {
    let opts = &with_model_band(model, opts);
    say(&format!("static state of load case `{}` and the stress stiffness", case.name));
    let t0 = Instant::now();
    let pre = crate::statics::prestress_unchecked(model, case, model.size())?;
    let timing = Timing { elements: t0.elapsed().as_secs_f64(), ..Timing::default() };
    let held = crate::statics::held_by_tension(model, &pre.state);
    // The stability check of `crate::statics::prestress`, made after the solve and only where
    // the solve did not prove K + K_σ positive definite (also where it did not run: an error
    // before it keeps the check's precedence); a state beyond buckling is refused whatever
    // the solve gave.
    let unproven = std::cell::Cell::new(pre.has_stress());
    let shared = Shared { symbolic: pre.symbolic.as_ref(), unproven: &unproven };
    let solved = modes_of(&held, &pre.elems, opts, timing, say, Some(&shared));
    if unproven.get() {
        say("stability check of K + K_σ (LDLᵀ inertia)");
        pre.check_stability(model)?;
    }
    let mut analysis = solved?;
    let state = pre.state;
    analysis.static_state = Some(state.clone());
    if let Some(w) = large_static_displacement(model, &state) {
        analysis.warnings.push(w);
    }
    Ok((analysis, state))
}

/// A static state whose largest displacement exceeds this fraction of the model's size is
/// outside the small-displacement theory of the prestressed modes.
pub const LARGE_STATIC_DISPLACEMENT: f64 = 0.01;

/// The warning of a static state that moves a node by more than
/// [`LARGE_STATIC_DISPLACEMENT`] of the model's size: K + K_σ is taken about the undeformed
/// shape (linear theory), which such a state is not close to. Measured on CalculiX's beamf3
/// (a tip load deflecting a solid cantilever by 18 % of its span): ccx, whose perturbation
/// stiffness also carries terms of the static displacements, differs by up to 5 %, a gap that
/// falls as the square of the load.
fn large_static_displacement(model: &Model, state: &crate::statics::StaticState) -> Option<Diagnostic> {
    let size = model.size();
    let (node, u) = state
        .displacements
        .iter()
        .enumerate()
        .map(|(i, d)| (i, (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()))
        .fold((None, 0.0), |best, (i, u)| if u > best.1 { (Some(i), u) } else { best });
    let node = node?;
    (size > 0.0 && u > LARGE_STATIC_DISPLACEMENT * size).then(|| {
        Diagnostic::warning(
            None,
            Some(model.nodes[node].id.to_string()),
            format!(
                "the static state of load case `{}` moves this node by {u:.4e} m, {:.1} % of the \
                 model's size ({size:.4e} m): the prestressed modes use K + K_σ about the undeformed \
                 shape (small displacements), which holds only for displacements small against the \
                 model; a geometrically nonlinear static step (NLGEOM, not read) or a code that adds \
                 the static displacements' stiffness (CalculiX) gives other frequencies here",
                state.case,
                100.0 * u / size
            ),
        )
    })
}

/// The default base reference point: the centroid of the supported nodes (every node with a
/// supported DOF, each counted once; the origin when nothing is supported). The one
/// definition for `deckspec modes` and for projects without `base_point` (all supports move
/// with the deck; the base force sums the reactions of all of them).
pub fn base_centroid(model: &Model) -> [f64; 3] {
    let mut c = [0.0; 3];
    let mut seen = std::collections::BTreeSet::new();
    for s in &model.supports {
        if seen.insert(s.node) {
            for k in 0..3 {
                c[k] += model.nodes[s.node].xyz[k];
            }
        }
    }
    if !seen.is_empty() {
        for v in &mut c {
            *v /= seen.len() as f64;
        }
    }
    c
}
