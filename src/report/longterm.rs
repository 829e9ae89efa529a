//! The long-term figures of issue #23 from a run's `[[long_term]]` sets
//! ([`crate::project::longterm::LongTermResult`]): the exceedance curve of an output with its
//! return levels ([`exceedance_curve`]), the fatigue damage per scatter cell and heading
//! ([`damage_grid`]) and the fatigue utilisation ranking ([`fatigue_rows`]), as the plain
//! data of `crate::plot::longterm` that both the PNG export and the workbench draw; and the
//! figures `deckspec export` writes for them ([`long_term_figures`]).
//!
//! Nothing here is computed anew: the curve, the return values, the damages and the ranking
//! are the set's own numbers, reshaped. The one derived number is each return level's
//! probability per peak, read off the set's curve by log-linear interpolation
//! ([`crate::plot::longterm::probability_at`]) to place the level's horizontal marker.

use super::context::FigureContext;
use crate::plot::build::slug;
use crate::plot::longterm::{
    DamageGrid, ExceedanceCurve, RankingEntry, ReturnLevel, damage_plot, exceedance_plot, heading_label,
    probability_at, ranking_plot,
};
use crate::plot::{Figure, PlotError};
use crate::project::longterm::LongTermResult;

/// The exceedance curve of output `output` (index into the set's outputs) of set `lt`.
pub fn exceedance_curve(lt: &LongTermResult, output: usize) -> Result<ExceedanceCurve, PlotError> {
    let o = lt.report.outputs.get(output).ok_or_else(|| {
        PlotError::Invalid(format!(
            "long-term set \"{}\": output index {output} of {}",
            lt.report.name,
            lt.report.outputs.len()
        ))
    })?;
    if o.exceedance.is_empty() {
        return Err(PlotError::NotApplicable(format!(
            "exceedance of {}: it does not move in any sea state (its return values are its mean)",
            o.name
        )));
    }
    let levels = o
        .return_values
        .iter()
        .map(|r| ReturnLevel {
            return_period_years: r.return_period_years,
            value: r.value,
            probability: probability_at(&o.exceedance, r.value),
        })
        .collect();
    Ok(ExceedanceCurve {
        output: o.name.clone(),
        unit: o.unit.clone(),
        points: o.exceedance.clone(),
        levels,
        exposure_years: lt.report.exposure_years,
    })
}

/// The fatigue damage per cell of output `output` of set `lt`: the set's `per_cell` rows (one
/// per heading, Hs-major over the scatter's Hs × Tp) as matrices. Not applicable to an
/// output without a fatigue request.
pub fn damage_grid(lt: &LongTermResult, output: usize) -> Result<DamageGrid, PlotError> {
    let name = &lt.report.name;
    let o = lt.report.outputs.get(output).ok_or_else(|| {
        PlotError::Invalid(format!(
            "long-term set \"{name}\": output index {output} of {}",
            lt.report.outputs.len()
        ))
    })?;
    let Some(f) = &o.fatigue else {
        return Err(PlotError::NotApplicable(format!(
            "long-term set \"{name}\": {} has no fatigue request ([[long_term.fatigue]])",
            o.name
        )));
    };
    let (nh, ni, nj) = (lt.headings_deg.len(), lt.hs_m.len(), lt.tp_s.len());
    if f.per_cell.len() != nh || f.per_cell.iter().any(|r| r.len() != ni * nj) {
        return Err(PlotError::Invalid(format!(
            "long-term set \"{name}\": the damage per cell of {} is not {nh} heading(s) × {ni} Hs × {nj} Tp",
            o.name
        )));
    }
    let per_heading = f.per_cell.iter().map(|row| row.chunks(nj).map(<[f64]>::to_vec).collect()).collect();
    Ok(DamageGrid {
        output: o.name.clone(),
        hs_m: lt.hs_m.clone(),
        tp_s: lt.tp_s.clone(),
        headings_deg: lt.headings_deg.clone(),
        per_heading,
        method: f.method.key().to_string(),
    })
}

/// One row of the fatigue ranking of a set.
#[derive(Debug, Clone, PartialEq)]
pub struct FatigueRow {
    /// 1-based rank (largest utilisation first).
    pub rank: usize,
    /// Index of the output in the set's outputs.
    pub output: usize,
    pub name: String,
    /// Damage over the design life (reported method).
    pub damage: f64,
    pub design_fatigue_factor: f64,
    /// DFF × damage.
    pub utilisation: f64,
    /// Fatigue life (calendar years), `None` for zero damage.
    pub life_years: Option<f64>,
    /// Utilisation ≥ 1: the output fails.
    pub fails: bool,
}

/// The set's fatigue ranking (its own order: utilisation, largest first) with each output's
/// index and fatigue life.
pub fn fatigue_rows(lt: &LongTermResult) -> Vec<FatigueRow> {
    lt.fatigue_ranking
        .iter()
        .enumerate()
        .filter_map(|(k, u)| {
            let i = lt.report.outputs.iter().position(|o| o.name == u.output)?;
            let life = lt.report.outputs[i].fatigue.as_ref().and_then(|f| f.life_years);
            Some(FatigueRow {
                rank: k + 1,
                output: i,
                name: u.output.clone(),
                damage: u.damage,
                design_fatigue_factor: u.design_fatigue_factor,
                utilisation: u.utilisation,
                life_years: life,
                fails: u.utilisation >= 1.0,
            })
        })
        .collect()
}

/// The ranking as the figure's entries.
pub fn ranking_entries(lt: &LongTermResult) -> Vec<RankingEntry> {
    lt.fatigue_ranking
        .iter()
        .map(|u| RankingEntry { output: u.output.clone(), utilisation: u.utilisation })
        .collect()
}

/// The exceedance figure of output `output` of set `lt`.
pub fn exceedance_figure(
    cx: &FigureContext,
    lt: &LongTermResult,
    output: usize,
) -> Result<Figure, PlotError> {
    let c = exceedance_curve(lt, output)?;
    let title = format!("Long-term exceedance of {} (set \"{}\")", c.output, lt.report.name);
    exceedance_plot(&c, &cx.run.project, Some(&lt.case), &title, &cx.date)
}

/// The damage heat map of output `output` of set `lt` at heading `heading` (or summed).
pub fn damage_figure(
    cx: &FigureContext,
    lt: &LongTermResult,
    output: usize,
    heading: Option<usize>,
) -> Result<Figure, PlotError> {
    let g = damage_grid(lt, output)?;
    let title = format!(
        "Fatigue damage of {} per sea state, {} (set \"{}\")",
        g.output,
        heading_label(&g, heading),
        lt.report.name
    );
    damage_plot(&g, heading, &cx.run.project, Some(&lt.case), &title, &cx.date)
}

/// The fatigue ranking figure of set `lt`.
pub fn ranking_figure(cx: &FigureContext, lt: &LongTermResult) -> Result<Figure, PlotError> {
    let title = format!("Fatigue utilisation DFF × damage (set \"{}\")", lt.report.name);
    ranking_plot(&ranking_entries(lt), &cx.run.project, Some(&lt.case), &title, &cx.date)
}

/// The long-term figures of a run, per `[[long_term]]` set: the exceedance of every output
/// (`longterm-<set>-exceedance-<output>`), and for a set with fatigue requests the damage
/// heat map of its most utilised output summed over the headings (`longterm-<set>-damage`)
/// and the ranking (`longterm-<set>-fatigue-ranking`).
pub fn long_term_figures(cx: &FigureContext) -> Vec<(String, Result<Figure, PlotError>)> {
    let mut out = Vec::new();
    for lt in &cx.run.long_term {
        let stem = format!("longterm-{}", slug(&lt.report.name));
        for (i, o) in lt.report.outputs.iter().enumerate() {
            out.push((format!("{stem}-exceedance-{}", slug(&o.name)), exceedance_figure(cx, lt, i)));
        }
        match fatigue_rows(lt).first() {
            Some(top) => {
                out.push((format!("{stem}-damage"), damage_figure(cx, lt, top.output, None)));
                out.push((format!("{stem}-fatigue-ranking"), ranking_figure(cx, lt)));
            }
            None => out.push((
                format!("{stem}-damage"),
                Err(PlotError::NotApplicable(format!(
                    "long-term set \"{}\" has no fatigue request ([[long_term.fatigue]])",
                    lt.report.name
                ))),
            )),
        }
    }
    out
}
