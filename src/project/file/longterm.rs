//! The `[[long_term]]` and `[[sn_curve]]` tables of `project.toml`, validated against the
//! project's cases and outputs (the table layout: [`super`]).

use serde::Deserialize;
use toml::Spanned;

use super::ctx::Ctx;
use super::spec::{CaseKind, CaseSpec, FatigueRequest, LongTermSpec, OutputQuantity, OutputSpec};
use crate::project::ProjectError;
use crate::response::fatigue::damage::DamageMethod;
use crate::response::fatigue::sn::{Environment, SnCurve};
use crate::response::longterm::{DEFAULT_RETURN_PERIODS_YEARS, Exposure, HeadingDistribution};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(in crate::project) struct RawLongTerm {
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
pub(in crate::project) struct RawSnCurve {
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
pub(in crate::project) fn sn_curves(
    cx: &Ctx,
    raw: &[Spanned<RawSnCurve>],
) -> Result<Vec<SnCurve>, ProjectError> {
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
pub(in crate::project) fn spec(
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
