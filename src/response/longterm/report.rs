//! The results of a long-term set as serialised in the run JSON (field names fixed by
//! issue #23), and the evaluation of a set's outputs: the API the project pipeline calls
//! with each output's moments per cell.
//!
//! ```json
//! { "name", "cells", "exposure_years",
//!   "outputs": [ { "name", "unit",
//!                  "return_values": [ { "return_period_years", "value" } ],
//!                  "exceedance": [ [x, probability], … ],
//!                  "fatigue": null | { "sn_curve", "scf", "method", "damage", "life_years",
//!                                      "equivalent_stress_range_pa",
//!                                      "methods": { "narrow_band", "wirsching_light", "dirlik",
//!                                                   "benasciutti_tovo", "zhao_baker" },
//!                                      "per_cell": [ [damage] ] } } ] }
//! ```
//! `cells` counts every cell of the set (headings × Hs × Tp, zero probabilities included);
//! `exposure_years` is the time at sea over the design life (design life × operational
//! fraction); `exceedance` is P(peak > x) per counted peak ([`super::LongTermDistribution`]);
//! `damage` and `methods` are damages over that exposure; `life_years` is calendar years
//! (`null` when the damage is zero); `per_cell` holds each cell's damage (reported method)
//! as one row per heading of the (Hs × Tp) cells, row-major over Hs then Tp, or one row
//! for a set not built from a scatter diagram.

use super::{CellSet, LongTermDistribution, LongTermError, LongTermOptions};
use crate::response::extremes::MaxOf;
use crate::response::fatigue::damage::{DamageMethod, FractionalMoments, MethodValues};
use crate::response::fatigue::{FatigueSpec, fatigue_over_cells};
use crate::response::stats::Moments;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One long-term set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LongTermSetReport {
    /// Name of the set.
    pub name: String,
    /// Number of cells (headings × Hs × Tp).
    pub cells: usize,
    /// Years at sea over the design life.
    pub exposure_years: f64,
    /// Per output.
    pub outputs: Vec<LongTermOutputReport>,
}

/// One output of a set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LongTermOutputReport {
    /// Output name.
    pub name: String,
    /// SI unit of the output.
    pub unit: String,
    /// Return values.
    pub return_values: Vec<ReturnValue>,
    /// (x, P(peak > x)) pairs.
    pub exceedance: Vec<[f64; 2]>,
    /// Fatigue, for stress outputs that asked for it.
    pub fatigue: Option<FatigueReport>,
}

/// A return value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReturnValue {
    /// Return period (calendar years).
    pub return_period_years: f64,
    /// The level exceeded once on average in that period (output units).
    pub value: f64,
}

/// Fatigue of one output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FatigueReport {
    /// Curve name.
    pub sn_curve: String,
    /// Stress concentration factor.
    pub scf: f64,
    /// Reported method.
    pub method: DamageMethod,
    /// Damage over the exposure (reported method).
    pub damage: f64,
    /// Fatigue life (calendar years); `None` (null) for zero damage.
    pub life_years: Option<f64>,
    /// Equivalent hot-spot stress range over the zero up-crossings (Pa).
    pub equivalent_stress_range_pa: f64,
    /// Damage by every method.
    pub methods: MethodValues,
    /// Damage per cell, one row per heading.
    pub per_cell: Vec<Vec<f64>>,
}

/// Fatigue request of one output.
#[derive(Debug, Clone, Copy)]
pub struct FatigueInput<'a> {
    /// Curve, SCF, thickness, method.
    pub spec: &'a FatigueSpec,
    /// λ₀.₇₅, λ₁.₅ per cell (Zhao–Baker's α₀.₇₅ variant only).
    pub fractional: Option<&'a [FractionalMoments]>,
}

/// One output's data over the cells of a set.
#[derive(Debug, Clone, Copy)]
pub struct OutputInput<'a> {
    /// Output name.
    pub name: &'a str,
    /// SI unit (`Pa` for stresses).
    pub unit: &'a str,
    /// λ₀, λ₁, λ₂, λ₄ per cell (cell-set order).
    pub moments: &'a [Moments],
    /// Mean response per cell (default 0).
    pub means: Option<&'a [f64]>,
    /// Fatigue, if requested (stress outputs only).
    pub fatigue: Option<FatigueInput<'a>>,
}

/// Long-term extremes (and fatigue) of one output.
pub fn evaluate_output(
    cells: &CellSet,
    input: &OutputInput,
    opts: &LongTermOptions,
) -> Result<LongTermOutputReport, LongTermError> {
    opts.validate()?;
    let inner = || -> Result<LongTermOutputReport, LongTermError> {
        // No cell moves the output: it stays at its mean in every sea state, so every
        // return level is the largest mean and there are no peaks to draw a curve of.
        let (return_values, exceedance) = if let Some(level) = static_level(cells, input, opts)? {
            (
                opts.return_periods_years
                    .iter()
                    .map(|&t| ReturnValue { return_period_years: t, value: level })
                    .collect(),
                Vec::new(),
            )
        } else {
            let dist =
                LongTermDistribution::new(cells, input.moments, input.means, opts.peak_model, opts.max_of)?;
            let return_values = opts
                .return_periods_years
                .iter()
                .map(|&t| {
                    Ok(ReturnValue { return_period_years: t, value: dist.return_value(t, &opts.exposure)? })
                })
                .collect::<Result<Vec<_>, LongTermError>>()?;
            let longest =
                opts.return_periods_years.iter().copied().fold(opts.exposure.design_life_years, f64::max);
            let (lo, hi) =
                dist.curve_range(dist.peaks_in_years(longest * opts.exposure.operational_fraction))?;
            (return_values, dist.exceedance_curve(lo, hi, opts.curve_points))
        };
        let fatigue = match input.fatigue {
            None => None,
            Some(f) => {
                if input.unit != "Pa" {
                    return Err(LongTermError::Fatigue(format!(
                        "fatigue needs a stress output (Pa); this one is in {}",
                        input.unit
                    )));
                }
                let o = fatigue_over_cells(cells, input.moments, f.fractional, f.spec, &opts.exposure)?;
                Some(FatigueReport {
                    sn_curve: f.spec.curve.name.clone(),
                    scf: f.spec.scf,
                    method: o.method,
                    damage: o.damage,
                    life_years: o.life_years,
                    equivalent_stress_range_pa: o.equivalent_stress_range_pa,
                    methods: o.methods,
                    per_cell: cells.by_heading(&o.per_cell),
                })
            }
        };
        Ok(LongTermOutputReport {
            name: input.name.to_string(),
            unit: input.unit.to_string(),
            return_values,
            exceedance,
            fatigue,
        })
    };
    inner().map_err(|e| e.for_output(input.name))
}

/// The level of an output that no cell of non-zero probability moves (every moment zero):
/// the largest mean over those cells (of |y| when the peaks are of |y|), or `None` when some
/// cell has a response. A set whose cells all have zero probability is an error.
pub fn static_level(
    cells: &CellSet,
    input: &OutputInput,
    opts: &LongTermOptions,
) -> Result<Option<f64>, LongTermError> {
    if input.moments.len() != cells.len() || input.means.is_some_and(|m| m.len() != cells.len()) {
        return Ok(None); // the distribution reports the mismatch
    }
    let live: Vec<usize> = (0..cells.len()).filter(|&i| cells.cells[i].probability > 0.0).collect();
    if live.is_empty() {
        return Err(LongTermError::Invalid("no cell has a non-zero probability".into()));
    }
    let still = |m: &Moments| m.m0 == 0.0 && m.m1 == 0.0 && m.m2 == 0.0 && m.m4 == 0.0;
    if !live.iter().all(|&i| still(&input.moments[i])) {
        return Ok(None);
    }
    let mean = |i: usize| input.means.map_or(0.0, |m| m[i]);
    let level = match opts.max_of {
        MaxOf::Y => live.iter().map(|&i| mean(i)).fold(f64::NEG_INFINITY, f64::max),
        MaxOf::AbsY => live.iter().map(|&i| mean(i).abs()).fold(0.0, f64::max),
    };
    Ok(Some(level))
}

/// Every output of a set (in parallel over outputs).
pub fn evaluate_set(
    name: &str,
    cells: &CellSet,
    inputs: &[OutputInput],
    opts: &LongTermOptions,
) -> Result<LongTermSetReport, LongTermError> {
    opts.validate()?;
    let outputs =
        inputs.par_iter().map(|i| evaluate_output(cells, i, opts)).collect::<Result<Vec<_>, _>>()?;
    Ok(LongTermSetReport {
        name: name.to_string(),
        cells: cells.len(),
        exposure_years: opts.exposure.years_at_sea(),
        outputs,
    })
}
