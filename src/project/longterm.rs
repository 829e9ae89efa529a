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

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use super::ProjectError;
use super::cancel::{Cancel, RunStop};
use super::file::{CaseKind, CaseSpec, Ctx, Loc, OutputQuantity, OutputSpec, Project};
use super::key::hash_parts;
use super::stage::excitation::case_files;
use crate::excitation::sea_state::ScatterDiagram;
use crate::modal::ModalBasis;
use crate::response::extremes::MaxOf;
use crate::response::fatigue::FatigueSpec;
use crate::response::fatigue::damage::{DamageMethod, ZhaoBakerVariant};
use crate::response::fatigue::sn::{Environment, SnCurve};
use crate::response::longterm::report::{FatigueInput, LongTermSetReport, OutputInput, evaluate_set};
use crate::response::longterm::{
    CellSet, DEFAULT_RETURN_PERIODS_YEARS, Exposure, HeadingDistribution, LongTermOptions,
};
use crate::response::peaks::PeakModel;
use crate::response::stats::Moments;

/// Largest number of cells (headings × Hs × Tp) of one set.
pub const LONG_TERM_MAX_CELLS: usize = 20_000;

/// A fatigue request of one `[[output]]` (all its components).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FatigueRequest {
    /// The `[[output]]` name.
    pub output: String,
    /// The S-N curve.
    pub curve: SnCurve,
    /// Stress concentration factor.
    pub scf: f64,
    /// Thickness for the thickness correction (m).
    pub thickness_m: Option<f64>,
    /// Reported method.
    pub method: DamageMethod,
    /// Design fatigue factor: allowable damage 1/DFF.
    pub design_fatigue_factor: f64,
    #[serde(skip)]
    pub loc: Loc,
}

/// One validated `[[long_term]]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LongTermSpec {
    pub name: String,
    /// The sea case (its name).
    pub case: String,
    /// The scatter-diagram CSV.
    pub scatter: PathBuf,
    /// Headings and their probabilities (normalised).
    pub headings: HeadingDistribution,
    /// Design life and operational fraction.
    pub exposure: Exposure,
    /// Return periods (calendar years).
    pub return_periods_years: Vec<f64>,
    /// Fatigue requests.
    pub fatigue: Vec<FatigueRequest>,
    /// What was normalised (`file:line:col: warning: …`).
    #[serde(skip)]
    pub warnings: Vec<String>,
    #[serde(skip)]
    pub loc: Loc,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLongTerm {
    name: String,
    case: Spanned<String>,
    scatter: Spanned<String>,
    headings_deg: Option<Spanned<Vec<f64>>>,
    heading_probability: Option<Spanned<Vec<f64>>>,
    design_life_years: Option<Spanned<f64>>,
    operational_fraction: Option<Spanned<f64>>,
    return_periods_years: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    fatigue: Vec<Spanned<RawFatigue>>,
}

/// A `[[sn_curve]]` as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSnCurve {
    name: Spanned<String>,
    m1: Spanned<f64>,
    log_a1: Spanned<f64>,
    n_knee: Option<Spanned<f64>>,
    m2: Option<Spanned<f64>>,
    log_a2: Option<Spanned<f64>>,
    thickness_exponent: Option<Spanned<f64>>,
    reference_thickness_mm: Option<Spanned<f64>>,
}

/// Validates the `[[sn_curve]]` tables: a name that is not a DNV-RP-C203 detail category
/// (compared without case: `d` would read as `D`) nor another user curve's; m₁ (and m₂)
/// finite and > 0; a knee needs m₂ and m₂ a knee; a given log ā₂ continuous with the first
/// segment at the knee to the rounding of logs printed to three decimals
/// ([`crate::response::fatigue::sn::knee_tolerance`]), else it is derived by continuity.
pub(super) fn sn_curves(cx: &Ctx, raw: &[Spanned<RawSnCurve>]) -> Result<Vec<SnCurve>, ProjectError> {
    use crate::response::fatigue::sn::{DNV_AIR, DNV_T_REF_M};
    let mut out: Vec<SnCurve> = Vec::new();
    for t in raw {
        let r = t.get_ref();
        let name = r.name.get_ref();
        let head = format!("[[sn_curve]] \"{name}\"");
        if name.trim().is_empty() {
            return Err(cx.err_at(&r.name.span(), "[[sn_curve]]: name is empty"));
        }
        if let Some(b) = DNV_AIR.iter().find(|b| b.name.eq_ignore_ascii_case(name)) {
            return Err(cx.err_at(
                &r.name.span(),
                format!(
                    "{head}: the name is the DNV-RP-C203 curve {} (built in, with environment = …): choose \
                     another name",
                    b.name
                ),
            ));
        }
        if out.iter().any(|c| c.name == *name) {
            return Err(cx.err_at(&r.name.span(), format!("{head}: duplicate S-N curve name")));
        }
        let positive = |v: &Spanned<f64>, key: &str, what: &str| -> Result<f64, ProjectError> {
            let x = *v.get_ref();
            if x.is_finite() && x > 0.0 {
                Ok(x)
            } else {
                Err(cx.err_at(&v.span(), format!("{head}: {key} = {x}: {what} must be finite and > 0")))
            }
        };
        let m1 = positive(&r.m1, "m1", "the slope")?;
        let log_a1 = *r.log_a1.get_ref();
        if !log_a1.is_finite() {
            return Err(cx.err_at(&r.log_a1.span(), format!("{head}: log_a1 = {log_a1} is not finite")));
        }
        let knee = match (&r.n_knee, &r.m2) {
            (None, None) => None,
            (Some(n), Some(m2)) => {
                let n_knee = *n.get_ref();
                if !(n_knee.is_finite() && n_knee > 1.0) {
                    return Err(cx.err_at(
                        &n.span(),
                        format!("{head}: n_knee = {n_knee}: the cycles at the knee must be finite and > 1"),
                    ));
                }
                Some((n_knee, positive(m2, "m2", "the second slope")?))
            }
            (Some(n), None) => {
                return Err(cx.err_at(
                    &n.span(),
                    format!("{head}: n_knee without m2: give the slope beyond the knee"),
                ));
            }
            (None, Some(m2)) => {
                return Err(cx.err_at(
                    &m2.span(),
                    format!(
                        "{head}: m2 without n_knee: give the cycles at the knee (DNV-RP-C203: 1e7 in air, 1e6 in \
                         seawater with cathodic protection)"
                    ),
                ));
            }
        };
        let k = match &r.thickness_exponent {
            None => 0.0,
            Some(v) => {
                let x = *v.get_ref();
                if !(x.is_finite() && x >= 0.0) {
                    return Err(cx.err_at(
                        &v.span(),
                        format!("{head}: thickness_exponent = {x}: the exponent k must be finite and ≥ 0"),
                    ));
                }
                x
            }
        };
        let t_ref_m = match &r.reference_thickness_mm {
            None => DNV_T_REF_M,
            Some(v) => positive(v, "reference_thickness_mm", "the reference thickness (mm)")? * 1e-3,
        };
        let at_table =
            |e: crate::response::longterm::LongTermError| cx.err_at(&t.span(), format!("{head}: {e}"));
        let mut curve = SnCurve::user(name, m1, log_a1, knee, k, t_ref_m).map_err(at_table)?;
        if let Some(a2) = &r.log_a2 {
            if knee.is_none() {
                return Err(cx.err_at(
                    &a2.span(),
                    format!("{head}: log_a2 without n_knee and m2: a one-slope curve has log_a1 only"),
                ));
            }
            curve = curve
                .with_log_a2(*a2.get_ref())
                .map_err(|e| cx.err_at(&a2.span(), format!("{head}: log_a2: {e}")))?;
        }
        out.push(curve);
    }
    Ok(out)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFatigue {
    output: Spanned<String>,
    sn_curve: Spanned<String>,
    environment: Option<Spanned<Environment>>,
    scf: Option<Spanned<f64>>,
    thickness_mm: Option<Spanned<f64>>,
    method: Option<DamageMethod>,
    design_fatigue_factor: Option<Spanned<f64>>,
}

/// The project-file spelling of a quantity.
fn quantity_key(q: OutputQuantity) -> &'static str {
    match q {
        OutputQuantity::Displacement => "displacement",
        OutputQuantity::Rotation => "rotation",
        OutputQuantity::Acceleration => "acceleration",
        OutputQuantity::Reaction => "reaction",
        OutputQuantity::BaseForce => "base_force",
        OutputQuantity::SectionForce => "section_force",
        OutputQuantity::ShellStress => "shell_stress",
        OutputQuantity::BeamStress => "beam_stress",
    }
}

/// Validates one `[[long_term]]` against the project's cases and outputs.
pub(super) fn spec(
    cx: &Ctx,
    l: &Spanned<RawLongTerm>,
    cases: &[CaseSpec],
    outputs: &[OutputSpec],
    user_curves: &[SnCurve],
) -> Result<LongTermSpec, ProjectError> {
    let span = l.span();
    let r = l.get_ref();
    let head = format!("[[long_term]] \"{}\"", r.name);
    let case_name = r.case.get_ref();
    let case = cx.case_named(&head, &r.case, cases)?;
    let CaseKind::Sea { heading_deg, .. } = &case.kind else {
        return Err(cx.err_at(
            &r.case.span(),
            format!("{head}: case \"{case_name}\" is not a sea case (sea + vessel): no sea states to vary"),
        ));
    };
    let scatter = cx.existing(&format!("{head} scatter"), &r.scatter)?;

    let headings_deg = match &r.headings_deg {
        None => vec![*heading_deg],
        Some(h) => {
            let v = h.get_ref();
            let err = |m: String| cx.err_at(&h.span(), format!("{head}: headings_deg: {m}"));
            if v.is_empty() {
                return Err(err("no headings".into()));
            }
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(err(format!("heading {x} is not finite")));
            }
            if let Some((i, x)) = v.iter().enumerate().find(|(i, x)| v[..*i].contains(x)) {
                return Err(err(format!("heading {x}° is listed twice (entry {})", i + 1)));
            }
            v.clone()
        }
    };
    let mut warnings = Vec::new();
    let headings = match &r.heading_probability {
        None => HeadingDistribution::uniform(headings_deg),
        Some(p) => {
            let v = p.get_ref();
            let err = |m: String| cx.err_at(&p.span(), format!("{head}: heading_probability: {m}"));
            if v.len() != headings_deg.len() {
                return Err(err(format!(
                    "{} probabilities for {} headings (headings_deg)",
                    v.len(),
                    headings_deg.len()
                )));
            }
            if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                return Err(err(format!("probability {x} must be finite and ≥ 0")));
            }
            let sum: f64 = v.iter().sum();
            if sum <= 0.0 {
                return Err(err("the probabilities sum to zero".into()));
            }
            if (sum - 1.0).abs() > 1e-9 {
                let l = cx.loc(&p.span());
                warnings.push(format!(
                    "{}:{}:{}: warning: {head}: heading_probability sums to {sum}, not 1: normalised",
                    cx.file.display(),
                    l.line,
                    l.col
                ));
            }
            HeadingDistribution { headings_deg, probability: v.iter().map(|x| x / sum).collect() }
        }
    };

    let mut exposure = Exposure::default();
    if let Some(d) = &r.design_life_years {
        let x = *d.get_ref();
        if !(x.is_finite() && x > 0.0) {
            return Err(cx.err_at(
                &d.span(),
                format!("{head}: design_life_years = {x}: the design life must be finite and > 0 (years)"),
            ));
        }
        exposure.design_life_years = x;
    }
    if let Some(f) = &r.operational_fraction {
        let x = *f.get_ref();
        if !(x.is_finite() && x > 0.0 && x <= 1.0) {
            return Err(cx.err_at(
                &f.span(),
                format!(
                    "{head}: operational_fraction = {x}: the share of the life at sea in these conditions \
                     must lie in (0, 1]"
                ),
            ));
        }
        exposure.operational_fraction = x;
    }
    let return_periods_years = match &r.return_periods_years {
        None => DEFAULT_RETURN_PERIODS_YEARS.to_vec(),
        Some(t) => {
            let v = t.get_ref();
            if v.is_empty() {
                return Err(cx.err_at(&t.span(), format!("{head}: return_periods_years: no values")));
            }
            if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(cx.err_at(
                    &t.span(),
                    format!("{head}: return_periods_years: {x} must be finite and > 0 (years)"),
                ));
            }
            v.clone()
        }
    };

    let mut fatigue: Vec<FatigueRequest> = Vec::new();
    for f in &r.fatigue {
        let raw = f.get_ref();
        let name = raw.output.get_ref();
        let fhead = format!("{head} fatigue \"{name}\"");
        let Some(out) = outputs.iter().find(|o| o.name == *name) else {
            return Err(cx.err_at(
                &raw.output.span(),
                format!(
                    "{fhead}: no [[output]] named \"{name}\" (outputs: {})",
                    outputs.iter().map(|o| format!("\"{}\"", o.name)).collect::<Vec<_>>().join(", ")
                ),
            ));
        };
        if !matches!(out.quantity, OutputQuantity::ShellStress | OutputQuantity::BeamStress) {
            return Err(cx.err_at(
                &raw.output.span(),
                format!(
                    "{fhead}: output \"{name}\" is quantity = \"{}\", not a stress: fatigue needs a stress \
                     output (quantity = \"shell_stress\" or \"beam_stress\", Pa)",
                    quantity_key(out.quantity)
                ),
            ));
        }
        if fatigue.iter().any(|q| q.output == *name) {
            return Err(cx.err_at(&f.span(), format!("{fhead}: fatigue of this output is asked twice")));
        }
        let curve_name = raw.sn_curve.get_ref();
        let curve = if let Some(u) = user_curves.iter().find(|c| c.name == *curve_name) {
            if let Some(env) = &raw.environment {
                return Err(cx.err_at(
                    &env.span(),
                    format!(
                        "{fhead}: environment applies to the DNV-RP-C203 curves; \"{curve_name}\" is a \
                         [[sn_curve]] (its m and log a are for its own environment)"
                    ),
                ));
            }
            u.clone()
        } else {
            let env = raw.environment.as_ref().map_or(Environment::Air, |e| *e.get_ref());
            SnCurve::dnv(curve_name, env).map_err(|e| {
                let also = if user_curves.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", or a [[sn_curve]]: {}",
                        user_curves.iter().map(|c| format!("\"{}\"", c.name)).collect::<Vec<_>>().join(", ")
                    )
                };
                cx.err_at(&raw.sn_curve.span(), format!("{fhead}: sn_curve: {e}{also}"))
            })?
        };
        let positive =
            |v: &Option<Spanned<f64>>, key: &str, what: &str| -> Result<Option<f64>, ProjectError> {
                match v {
                    None => Ok(None),
                    Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => Ok(Some(*s.get_ref())),
                    Some(s) => Err(cx.err_at(
                        &s.span(),
                        format!("{fhead}: {key} = {}: {what} must be finite and > 0", s.get_ref()),
                    )),
                }
            };
        let scf = positive(&raw.scf, "scf", "the stress concentration factor")?.unwrap_or(1.0);
        let thickness_m =
            positive(&raw.thickness_mm, "thickness_mm", "the thickness (mm)")?.map(|t| t * 1e-3);
        let dff = positive(&raw.design_fatigue_factor, "design_fatigue_factor", "the design fatigue factor")?
            .unwrap_or(1.0);
        fatigue.push(FatigueRequest {
            output: name.clone(),
            curve,
            scf,
            thickness_m,
            method: raw.method.unwrap_or_default(),
            design_fatigue_factor: dff,
            loc: cx.loc(&f.span()),
        });
    }
    Ok(LongTermSpec {
        name: r.name.clone(),
        case: case_name.clone(),
        scatter,
        headings,
        exposure,
        return_periods_years,
        fatigue,
        warnings,
        loc: cx.loc(&span),
    })
}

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
        return Err(ProjectError::Input(format!("{head}: case \"{}\" is not a sea case", case.name)));
    };
    let (path, text) = scatter;
    let diagram = ScatterDiagram::parse(&path.display().to_string(), text)
        .map_err(|e| ProjectError::Input(e.to_string()))?;
    let mut warnings = spec.warnings.clone();
    let cells = CellSet::from_scatter(&diagram, &spec.headings)
        .map_err(|e| ProjectError::Input(format!("{head}: {e}")))?;
    if cells.len() > LONG_TERM_MAX_CELLS {
        return Err(ProjectError::Input(format!(
            "{head}: {} cells (headings × Hs × Tp), more than {LONG_TERM_MAX_CELLS}",
            cells.len()
        )));
    }
    warnings.extend(cells.warnings.iter().map(|w| format!("warning: [[long_term]] \"{}\": {w}", spec.name)));

    let at = |i: usize, e: String| {
        let c = &cells.cells[i];
        format!("{head}: sea state Hs = {} m, Tp = {} s, heading = {}°: {e}", c.hs_m, c.tp_s, c.heading_deg)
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
    let wrap = |n: usize, e: ProjectError| e.reworded(at(run_cells[n], e.to_string()));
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
    let mut cell_warnings: Vec<(String, usize)> = Vec::new();
    for (&c, s) in run_cells.iter().zip(&run.states) {
        for k in 0..n_out {
            moments[k][c] = s.moments[k];
            means[k][c] = s.mean[k];
        }
        for x in &s.warnings {
            match cell_warnings.iter_mut().find(|(y, _)| y == x) {
                Some((_, n)) => *n += 1,
                None => cell_warnings.push((x.clone(), 1)),
            }
        }
    }
    warnings.extend(cell_warnings.into_iter().map(|(w, n)| {
        format!("warning: [[long_term]] \"{}\": {w} ({n} of {} sea states)", spec.name, sea_states)
    }));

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
        .map_err(|e| ProjectError::Analysis(format!("{head}: {e}")))?;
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
/// cache `cache` when its key is there. The key: the basis, the set's spec, the case's
/// spec, name and files, the scatter file, the damping and the coverage policy — a damping
/// edit re-evaluates every set on the same modes; an edit of another case does not.
/// Returns the results, the number of sets computed and the seconds spent.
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
) -> Result<(Vec<Arc<LongTermResult>>, usize, f64), RunStop> {
    let damping = serde_json::to_vec(&project.damping).unwrap_or_default();
    let coverage = serde_json::to_vec(&project.coverage).unwrap_or_default();
    let mut out = Vec::new();
    let mut keys = Vec::new();
    let (mut computed, mut seconds) = (0, 0.0);
    for spec in project.long_terms.iter().filter(|s| case.is_none_or(|c| c == s.case)) {
        let Some(sea_case) = project.cases.iter().find(|c| c.name == spec.case) else {
            return Err(ProjectError::Input(format!(
                "{}: [[long_term]] \"{}\": no case \"{}\"",
                project.at(spec.loc),
                spec.name,
                spec.case
            ))
            .into());
        };
        let files = case_files(sea_case)?;
        let scatter_text = std::fs::read_to_string(&spec.scatter)
            .map_err(|e| ProjectError::Input(format!("{}: cannot read: {e}", spec.scatter.display())))?;
        let spec_bytes = serde_json::to_vec(spec).unwrap_or_default();
        let case_bytes = serde_json::to_vec(&sea_case.kind).unwrap_or_default();
        let mut parts: Vec<&[u8]> = vec![
            basis_key.as_bytes(),
            &spec_bytes,
            &case_bytes,
            &damping,
            &coverage,
            sea_case.name.as_bytes(),
            scatter_text.as_bytes(),
        ];
        for (_, text) in &files {
            parts.push(text.as_bytes());
        }
        let key = hash_parts(&parts);
        cancel.check()?;
        let r = if let Some(r) = cache.get(&key) {
            Arc::clone(r)
        } else {
            say(&format!("long-term \"{}\" over case \"{}\"", spec.name, spec.case));
            let t0 = Instant::now();
            let scatter = (spec.scatter.clone(), scatter_text);
            let r = Arc::new(long_term_stage(project, spec, sea_case, &files, &scatter, basis, xi)?);
            seconds += t0.elapsed().as_secs_f64();
            computed += 1;
            cache.insert(key.clone(), Arc::clone(&r));
            r
        };
        keys.push(key);
        out.push(r);
    }
    cache.retain(|k, _| keys.contains(k));
    Ok((out, computed, seconds))
}
