//! The response stage: PSD or response-spectrum results of every output in one case, their
//! overlap with the excitation and the critical-outputs ranking.

use std::sync::Arc;

use serde::Serialize;

use super::excitation::{Excitation, ExcitationResult, ExcitationSummary};
use crate::excitation::base::DeckPsd;
use crate::modal::ModalBasis;
use crate::project::file::{CaseSpec, Project};
use crate::project::{AnalysisFault, ProjectError};
use crate::response::critical::{self, CriticalInput, CriticalRanking, CriticalValue};
use crate::response::extremes::{DavenportResult, MaxOf};
use crate::response::grid::GridOptions;
use crate::response::psd::{PsdEngine, PsdOptions};
use crate::response::rsm::{self, DirectionRule, RsmSpectrum, RsmVariant};
use crate::response::{OutputResponse, RsmResult, RsmSummary, Stat, overlap, summarize};

/// Everything computed for one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    pub name: String,
    pub excitation: ExcitationSummary,
    /// Overlap of the structure's and the excitation's densities (all directions, %).
    pub overlap_percent: Stat,
    pub outputs: Vec<OutputResponse>,
    /// The outputs ranked by how critical they are (criterion in `critical.criterion`).
    pub critical: CriticalRanking,
    pub warnings: Vec<String>,
}

const PSD_NO_RSM: &str = "PSD case: the response-spectrum method needs an amplitude or design spectrum; σ and the \
                          Davenport extremes are the results here";
const RSM_NO_PSD: &str = "response-spectrum case: no PSD, so no σ, ν₀⁺ or Davenport extremes";

/// What the response stage computes for one case: the reported result and, for a PSD case,
/// the PSD engine its numbers came from (kept in [`crate::project::result::Artefacts`] so
/// the figures, the workbench and `deckspec export` read that engine instead of building
/// another).
#[derive(Debug, Clone)]
pub struct CaseOutcome {
    pub result: CaseResult,
    /// The engine on the response stage's integration grid (`PsdEngine::grid`: the
    /// project's coverage policy; the convergence check's refined grid is only compared
    /// against, never reported from); `None` for response-spectrum cases.
    pub engine: Option<Arc<PsdEngine>>,
}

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
/// the structure/excitation overlap, warnings (grid convergence) and the engine they came
/// from.
pub fn psd_outputs(
    project: &Project,
    basis: &ModalBasis,
    xi: &[f64],
    deck: &DeckPsd,
    duration_s: f64,
    what: PsdPoint,
) -> Result<(Vec<OutputResponse>, Stat, Vec<String>, PsdEngine), crate::response::ResponseError> {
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
        let rsm = RsmResult::NotApplicable { not_applicable: PSD_NO_RSM.into() };
        outs.push(summarize(&engine, o, duration_s, MaxOf::AbsY, rsm, ov)?);
    }
    Ok((outs, total, warnings, engine))
}

/// The damping ratio of each mode of `basis` under the project's `[damping]` (computed once
/// per run: the response of every case, the sweeps and `Artefacts::xi` share it).
pub fn damping_ratios(project: &Project, basis: &ModalBasis) -> Result<Vec<f64>, ProjectError> {
    project
        .damping
        .ratios(&basis.omega)
        .map_err(|e| ProjectError::analysis(e).within(format!("{}: [damping]", project.file.display())))
}

/// Response stage: the results of one case from the basis, its excitation, the limit of each
/// basis output (from [`super::basis::basis_stage`]; an empty slice means no limits) and the
/// damping ratios `xi` of the basis's modes (from [`damping_ratios`]).
pub fn response_stage(
    project: &Project,
    case: &CaseSpec,
    basis: &ModalBasis,
    exc: &ExcitationResult,
    limits: &[Option<f64>],
    xi: &[f64],
) -> Result<CaseOutcome, ProjectError> {
    if xi.len() != basis.len() {
        return Err(ProjectError::analysis(format!(
            "case \"{}\": {} damping ratios for {} modes",
            case.name,
            xi.len(),
            basis.len()
        )));
    }
    if !limits.is_empty() && limits.len() != basis.outputs.len() {
        return Err(ProjectError::analysis(format!(
            "case \"{}\": {} output limits for {} outputs",
            case.name,
            limits.len(),
            basis.outputs.len()
        )));
    }
    let analysis = |e: AnalysisFault| ProjectError::analysis(e).within(format!("case \"{}\"", case.name));
    let mut warnings = exc.summary.warnings.clone();
    let coverage = project.coverage;
    let (outputs, overlap_percent, engine) = match &exc.excitation {
        Excitation::Psd(deck) => {
            let duration_s = exc.summary.duration_h.unwrap_or(0.0) * 3600.0;
            let (outs, total, w, engine) = psd_outputs(project, basis, xi, deck, duration_s, PsdPoint::CASE)
                .map_err(|e| analysis(e.into()))?;
            warnings.extend(w);
            (outs, total, Some(Arc::new(engine)))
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
                .map_err(|e| analysis(e.into()))?;
            let na = || Stat::na(RSM_NO_PSD);
            let rigid = rsm::rigid_term(basis, xi, spectrum);
            let mut outs = Vec::new();
            for o in &basis.outputs {
                let r = rsm::combine_with_rigid(basis, xi, &maxima, o, DirectionRule::Srss, Some(&rigid))
                    .map_err(|e| analysis(e.into()))?;
                for w in r.warnings {
                    let w = format!("{}: {w}", o.name);
                    if !warnings.contains(&w) {
                        warnings.push(w);
                    }
                }
                outs.push(OutputResponse {
                    name: o.name.clone(),
                    unit: o.quantity.unit(),
                    rms: na(),
                    mean: na(),
                    nu0_hz: na(),
                    peak_rate_hz: na(),
                    irregularity: na(),
                    vanmarcke_delta: na(),
                    davenport: DavenportResult::not_applicable(MaxOf::AbsY, RSM_NO_PSD),
                    rsm: RsmResult::Value(RsmSummary {
                        srss: r.combined.srss,
                        cqc: r.combined.cqc,
                        abs: r.combined.abs,
                    }),
                    overlap_percent: Stat::na("response-spectrum case: the overlap needs a PSD"),
                    dynamic_amplification: na(),
                });
            }
            (outs, Stat::na("response-spectrum case: the overlap needs a PSD"), None)
        }
    };
    let critical = critical_ranking(&outputs, limits, matches!(exc.excitation, Excitation::Psd(_)));
    let result = CaseResult {
        name: case.name.clone(),
        excitation: exc.summary.clone(),
        overlap_percent,
        outputs,
        critical,
        warnings,
    };
    Ok(CaseOutcome { result, engine })
}

/// The critical-outputs ranking of a case's outputs (`crate::response::critical`).
fn critical_ranking(outputs: &[OutputResponse], limits: &[Option<f64>], psd: bool) -> CriticalRanking {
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
                    RsmResult::Value(r) => Ok(r.cqc),
                    RsmResult::NotApplicable { not_applicable } => Err(not_applicable.clone()),
                }
            },
            limit: limits.get(i).copied().flatten(),
        })
        .collect();
    critical::rank(&items, if psd { CriticalValue::DavenportExpectedMax } else { CriticalValue::RsmCqc })
}
