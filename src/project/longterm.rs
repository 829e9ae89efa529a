//! The long-term stage: a `[[long_term]]` set runs a sea case's vessel, crane position,
//! speed and spectrum family over every cell (Hs, Tp, heading) of a scatter diagram at the
//! given headings, and integrates the cells' short-term statistics into return values, an
//! exceedance curve and, for the stress outputs asked for, the spectral fatigue damage
//! (`crate::response::longterm`, `assets/manual/long-term-fatigue.md`).
//!
//! ```toml
//! [[long_term]]
//! name = "North Atlantic"
//! case = "design sea, beam"          # a sea case: vessel, crane position, speed, spectrum
//! scatter = "scatter.csv"            # the scatter-diagram CSV (probability | percent | count)
//! headings_deg = [0, 90, 180, 270]   # default: the case's heading
//! heading_probability = [0.25, 0.25, 0.25, 0.25]   # default: uniform
//! design_life_years = 20             # default 20
//! operational_fraction = 0.7         # share of the life at sea in these conditions (default 1)
//! return_periods_years = [20, 100]   # default [20, 100]
//! [[long_term.fatigue]]
//! output = "pedestal weld"           # a [[output]] of quantity = "shell_stress" or "beam_stress"
//! sn_curve = "D"                     # DNV-RP-C203 curve
//! environment = "air"                # air | seawater_cp | free_corrosion (default air)
//! scf = 1.5                          # default 1
//! thickness_mm = 30                  # optional thickness correction
//! method = "dirlik"                  # reported method (all five are computed)
//! design_fatigue_factor = 2          # default 1: utilisation = DFF × damage
//!
//! [[sn_curve]]                       # a user-defined S-N curve, named in sn_curve = "…"
//! name = "my-D"
//! m1 = 3                             # slope up to the knee (everywhere for one slope)
//! log_a1 = 12.164                    # log₁₀ ā₁, Δσ in MPa
//! n_knee = 1e7                       # optional: cycles at the knee, then m2 is required
//! m2 = 5
//! log_a2 = 15.606                    # optional: derived by continuity at the knee if absent
//! thickness_exponent = 0.2           # default 0 (no thickness correction)
//! reference_thickness_mm = 25        # default 25
//! ```
//!
//! Each cell is the case itself with Hs, Tp and the heading put in, evaluated by the
//! sea-state evaluator shared with the sweeps ([`super::seastate`]): one deck kernel,
//! encounter table, integration grid and set of moment weights per heading, each cell one
//! dot product of its spectrum with the weights per output and moment. Its moments are those
//! of the same sea state as a `[[case]]` within the engine's grid-convergence tolerance (a
//! second discretisation of the same integrals, at least as fine; tested to 1e-3); a
//! one-cell set is the case's own discretisation, equal to rounding. The grid-convergence
//! check runs at the corner cells of each heading on the shared grid (why that suffices:
//! [`super::sweep`]). A cell of
//! probability 0 is not run. Peaks are counted with Rice's distribution of the maxima of |y|
//! (both signs, at twice the peak rate), as the cases report E[max |y|].

pub use super::file::{FatigueRequest, LongTermSpec};

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::ProjectError;
use super::cache::results::Kind;
use super::cancel::{Cancel, RunStop};
use super::file::{CaseKind, CaseSpec, Project};
use super::key::hash_parts;
use super::stage::excitation::case_files;
use crate::excitation::sea_state::ScatterDiagram;
use crate::modal::ModalBasis;
use crate::response::extremes::MaxOf;
use crate::response::fatigue::FatigueSpec;
use crate::response::fatigue::damage::ZhaoBakerVariant;
use crate::response::longterm::report::{FatigueInput, LongTermSetReport, OutputInput, evaluate_set};
use crate::response::longterm::{CellSet, LongTermOptions};
use crate::response::peaks::PeakModel;
use crate::response::stats::Moments;

/// Largest number of cells (headings × Hs × Tp) of one set.
pub const LONG_TERM_MAX_CELLS: usize = 20_000;

// ---------------------------------------------------------------- the stage

/// The fatigue utilisation of one output component: DFF × damage over the design life.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FatigueUtilisation {
    /// Output component.
    pub output: String,
    /// Damage over the design life (reported method).
    pub damage: f64,
    /// Design fatigue factor.
    pub design_fatigue_factor: f64,
    /// damage × DFF (≤ 1 passes).
    pub utilisation: f64,
}

/// The result of one `[[long_term]]`: the set report (the issue's JSON names: `name`,
/// `cells`, `exposure_years`, `outputs`) and what it was computed from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LongTermResult {
    #[serde(flatten)]
    pub report: LongTermSetReport,
    /// The sea case varied.
    pub case: String,
    /// Design (calendar) life (years).
    pub design_life_years: f64,
    /// Share of the life at sea in these conditions.
    pub operational_fraction: f64,
    /// Headings and their (normalised) probabilities.
    pub headings_deg: Vec<f64>,
    pub heading_probability: Vec<f64>,
    /// The scatter diagram's Hs (m) and Tp (s) classes (`per_cell` rows are Hs-major).
    pub hs_m: Vec<f64>,
    pub tp_s: Vec<f64>,
    /// Short-term peak model and which peaks (`rice`, `abs_y`).
    pub peak_model: PeakModel,
    pub max_of: MaxOf,
    /// Sea states run (cells of non-zero probability).
    pub sea_states: usize,
    /// Deck-motion kernels built (one per heading).
    pub deck_kernels: usize,
    /// The fatigue outputs ranked by utilisation, largest first.
    pub fatigue_ranking: Vec<FatigueUtilisation>,
    /// Normalisations and the cells' distinct warnings.
    pub warnings: Vec<String>,
}

/// Long-term stage: every cell of `spec`'s scatter diagram × headings over `case` on `basis`
/// with damping ratios `xi`. `files` are the case's file texts, `scatter` the scatter file's.
pub fn long_term_stage(
    project: &Project,
    spec: &LongTermSpec,
    case: &CaseSpec,
    files: &[(PathBuf, String)],
    scatter: &(PathBuf, String),
    basis: &ModalBasis,
    xi: &[f64],
) -> Result<LongTermResult, ProjectError> {
    let head = format!("{}: [[long_term]] \"{}\"", project.at(spec.loc), spec.name);
    let CaseKind::Sea { duration_h: _, .. } = &case.kind else {
        return Err(ProjectError::project_file(format!("{head}: case \"{}\" is not a sea case", case.name)));
    };
    let (path, text) = scatter;
    let diagram =
        ScatterDiagram::parse(&path.display().to_string(), text).map_err(ProjectError::excitation)?;
    let mut warnings = spec.warnings.clone();
    let cells = CellSet::from_scatter(&diagram, &spec.headings)
        .map_err(|e| ProjectError::excitation(e).within(head.clone()))?;
    if cells.len() > LONG_TERM_MAX_CELLS {
        return Err(ProjectError::excitation(format!(
            "{head}: {} cells (headings × Hs × Tp), more than {LONG_TERM_MAX_CELLS}",
            cells.len()
        )));
    }
    warnings.extend(cells.warnings.iter().map(|w| format!("warning: [[long_term]] \"{}\": {w}", spec.name)));

    let at = |i: usize| {
        let c = &cells.cells[i];
        format!("{head}: sea state Hs = {} m, Tp = {} s, heading = {}°", c.hs_m, c.tp_s, c.heading_deg)
    };
    let run_cells: Vec<usize> = (0..cells.len()).filter(|&i| cells.cells[i].probability > 0.0).collect();
    let states: Vec<CaseSpec> = run_cells
        .iter()
        .map(|&i| {
            let c = &cells.cells[i];
            super::seastate::state_case(case, c.hs_m, c.tp_s, c.heading_deg)
        })
        .collect();
    // Grid-convergence check at the corners (Hs and Tp extremes among the cells run) of each
    // heading.
    let corner: Vec<usize> = {
        let mut out = Vec::new();
        if let Some(l) = cells.layout {
            for h in 0..l.headings {
                let run: Vec<(usize, usize)> = run_cells
                    .iter()
                    .filter(|&&c| c / (l.hs * l.tp) == h)
                    .map(|&c| ((c % (l.hs * l.tp)) / l.tp, c % l.tp))
                    .collect();
                for (i, j) in super::sweep::corners(&run) {
                    let c = h * l.hs * l.tp + i * l.tp + j;
                    out.extend(run_cells.iter().position(|&x| x == c));
                }
            }
        }
        out
    };
    let wrap = |n: usize, e: ProjectError| e.within(at(run_cells[n]));
    let run = super::seastate::evaluate(
        project,
        case,
        files,
        &states,
        basis,
        xi,
        super::seastate::Want { corners: &corner, overlap: false },
        &wrap,
    )?;
    let sea_states = run.states.len();

    let n_out = basis.outputs.len();
    let mut moments = vec![vec![Moments::default(); cells.len()]; n_out];
    let mut means = vec![vec![0.0; cells.len()]; n_out];
    for (&c, s) in run_cells.iter().zip(&run.states) {
        for k in 0..n_out {
            moments[k][c] = s.moments[k];
            means[k][c] = s.mean[k];
        }
    }
    warnings.extend(
        run.counted_warnings().into_iter().map(|w| format!("warning: [[long_term]] \"{}\": {w}", spec.name)),
    );

    let fatigue_specs: Vec<(usize, FatigueSpec, f64)> = spec
        .fatigue
        .iter()
        .filter_map(|f| {
            let n = project.outputs.iter().position(|o| o.name == f.output)?;
            let s = FatigueSpec {
                curve: f.curve.clone(),
                scf: f.scf,
                thickness_m: f.thickness_m,
                method: f.method,
                zhao_baker: ZhaoBakerVariant::Alpha2,
            };
            Some((n, s, f.design_fatigue_factor))
        })
        .collect();
    let fatigue_of = |name: &str| {
        let n = super::sweep::owner(project, name)?;
        fatigue_specs.iter().find(|(m, _, _)| *m == n)
    };
    let inputs: Vec<OutputInput> = basis
        .outputs
        .iter()
        .enumerate()
        .map(|(k, o)| OutputInput {
            name: &o.name,
            unit: o.quantity.unit(),
            moments: &moments[k],
            means: Some(&means[k]),
            fatigue: fatigue_of(&o.name).map(|(_, s, _)| FatigueInput { spec: s, fractional: None }),
        })
        .collect();
    let lt = LongTermOptions {
        peak_model: PeakModel::Rice,
        max_of: MaxOf::AbsY,
        exposure: spec.exposure,
        return_periods_years: spec.return_periods_years.clone(),
        ..LongTermOptions::default()
    };
    let report = evaluate_set(&spec.name, &cells, &inputs, &lt)
        .map_err(|e| ProjectError::analysis(e).within(head.clone()))?;
    warnings.extend(report.outputs.iter().filter(|o| o.exceedance.is_empty()).map(|o| {
        format!(
            "warning: [[long_term]] \"{}\": output \"{}\" does not move in any sea state (every spectral moment is zero): its return values are its mean, its fatigue damage 0",
            spec.name, o.name
        )
    }));
    let mut fatigue_ranking: Vec<FatigueUtilisation> = report
        .outputs
        .iter()
        .filter_map(|o| {
            let f = o.fatigue.as_ref()?;
            let dff = fatigue_of(&o.name).map_or(1.0, |(_, _, d)| *d);
            Some(FatigueUtilisation {
                output: o.name.clone(),
                damage: f.damage,
                design_fatigue_factor: dff,
                utilisation: f.damage * dff,
            })
        })
        .collect();
    fatigue_ranking.sort_by(|a, b| b.utilisation.total_cmp(&a.utilisation));
    Ok(LongTermResult {
        report,
        case: case.name.clone(),
        design_life_years: spec.exposure.design_life_years,
        operational_fraction: spec.exposure.operational_fraction,
        headings_deg: spec.headings.headings_deg.clone(),
        heading_probability: spec.headings.probability.clone(),
        hs_m: diagram.hs_m,
        tp_s: diagram.tp_s,
        peak_model: lt.peak_model,
        max_of: lt.max_of,
        sea_states,
        deck_kernels: run.deck_kernels,
        fatigue_ranking,
        warnings,
    })
}

/// The `[[long_term]]` sets of a run (all, or those over the case `case`), each from the
/// cache `cache` when its key is there, else from the project's disk cache
/// (`<project>/.deckspec/longterm-*.bin`, [`super::cache::results`]) when `disk.0`, else
/// computed (and stored there). The key: the basis, the set's spec (with its S-N curves and
/// the words of its normalisation warnings, which carry their project.toml line), the
/// case's spec, name and files, the scatter file, the damping and the coverage policy — a
/// damping edit re-evaluates every set on the same modes; an edit of another case does not.
/// A disk-cache file that cannot be used adds a notice to `disk.1`. Returns the results, the
/// number of sets computed and the seconds spent.
#[allow(clippy::too_many_arguments)]
pub(super) fn long_term_sets(
    cache: &mut HashMap<String, Arc<LongTermResult>>,
    project: &Project,
    case: Option<&str>,
    basis_key: &str,
    basis: &ModalBasis,
    xi: &[f64],
    say: &dyn Fn(&str),
    cancel: &Cancel,
    disk: (bool, &mut Vec<String>),
) -> Result<(Vec<Arc<LongTermResult>>, usize, f64), RunStop> {
    let (disk, notices) = disk;
    let dir = disk.then(|| project.dir.join(".deckspec"));
    let keep = project.long_terms.len() + super::cache::results::RESULTS_SPARE;
    let damping = serde_json::to_vec(&project.damping).unwrap_or_default();
    let coverage = serde_json::to_vec(&project.coverage).unwrap_or_default();
    let mut out = Vec::new();
    let mut keys = Vec::new();
    let (mut computed, mut seconds) = (0, 0.0);
    for spec in project.long_terms.iter().filter(|s| case.is_none_or(|c| c == s.case)) {
        let Some(sea_case) = project.cases.iter().find(|c| c.name == spec.case) else {
            return Err(ProjectError::project_file(format!(
                "{}: [[long_term]] \"{}\": no case \"{}\"",
                project.at(spec.loc),
                spec.name,
                spec.case
            ))
            .into());
        };
        let files = case_files(sea_case)?;
        let scatter_text = std::fs::read_to_string(&spec.scatter)
            .map_err(|e| ProjectError::io(&spec.scatter, "cannot read", e))?;
        let spec_bytes = serde_json::to_vec(spec).unwrap_or_default();
        let case_bytes = serde_json::to_vec(&sea_case.kind).unwrap_or_default();
        let spec_warnings = spec.warnings.join("\n");
        let mut parts: Vec<&[u8]> = vec![
            basis_key.as_bytes(),
            &spec_bytes,
            &case_bytes,
            &damping,
            &coverage,
            sea_case.name.as_bytes(),
            scatter_text.as_bytes(),
            spec_warnings.as_bytes(),
        ];
        for (_, text) in &files {
            parts.push(text.as_bytes());
        }
        let key = hash_parts(&parts);
        cancel.check()?;
        let r = if let Some(r) = cache.get(&key) {
            Arc::clone(r)
        } else {
            let t0 = Instant::now();
            let (r, fresh) =
                super::cache::results::through(dir.as_deref(), Kind::LongTerm, &key, keep, notices, || {
                    say(&format!("long-term \"{}\" over case \"{}\"", spec.name, spec.case));
                    let scatter = (spec.scatter.clone(), scatter_text.clone());
                    long_term_stage(project, spec, sea_case, &files, &scatter, basis, xi)
                })?;
            if fresh {
                seconds += t0.elapsed().as_secs_f64();
                computed += 1;
            }
            let r = Arc::new(r);
            cache.insert(key.clone(), Arc::clone(&r));
            r
        };
        keys.push(key);
        out.push(r);
    }
    cache.retain(|k, _| keys.contains(k));
    Ok((out, computed, seconds))
}
