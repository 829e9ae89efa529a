//! The sweep stage: a `[[sweep]]`'s sea states (an Hs × Tp or Tp × heading grid, or the
//! cells of a scatter diagram) run over a sea case's vessel, crane position, speed, duration
//! and spectrum family, on the modal basis of the run.
//!
//! Each point is the case itself with the swept values put in (Hs and Tp, or Tp and the
//! heading) and goes through the same excitation and response stage functions as a case, so a
//! sweep point equals the same sea state run as a `[[case]]` (to round-off: the same
//! operations in the same order). A JONSWAP case's explicit `gamma` is kept at every point;
//! without one each point takes the default γ(Hs, Tp). Points run in parallel (rayon).
//!
//! Results are matrices over the two axes (`values[i][j]` at `rows.values[i]`,
//! `columns.values[j]`): the structure/excitation overlap (%), and per `[[output]]` and unit
//! the worst Davenport expected maximum over its components, and per component. A cell
//! is `None` (JSON `null`) where a statistic does not apply or a scatter cell has probability
//! 0 (not run).

use std::path::PathBuf;

use rayon::prelude::*;
use serde::Serialize;

use super::ProjectError;
use super::file::{CaseKind, CaseSpec, Project, SweepGrid, SweepSpec};
use super::pipeline::{excitation_stage, response_stage_with_limits};
use crate::excitation::sea_state::ScatterDiagram;
use crate::modal::ModalBasis;

/// One axis of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepAxis {
    /// `hs_m`, `tp_s` or `heading_deg` (the name carries the unit).
    pub name: &'static str,
    pub values: Vec<f64>,
}

/// One quantity over the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepMatrix {
    /// The `[[output]]` name (worst over its components) or the component name.
    pub name: String,
    /// Unit of the values (`m`, `m/s²`, `N`, …).
    pub unit: String,
    /// `values[i][j]` at rows i, columns j; `None` where not applicable or not run.
    pub values: Vec<Vec<Option<f64>>>,
}

/// The design point of a sweep: the swept case's own values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignPoint {
    /// The case's value on the row axis.
    pub row_value: f64,
    /// The case's value on the column axis.
    pub column_value: f64,
    /// `[i, j]` of the cell holding it, if it lies on the grid (within 1e-9 relative).
    pub index: Option<[usize; 2]>,
}

/// The result of one `[[sweep]]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepResult {
    pub name: String,
    /// The swept case.
    pub case: String,
    /// `hs_tp`, `tp_heading` or `scatter`.
    pub kind: &'static str,
    pub rows: SweepAxis,
    pub columns: SweepAxis,
    pub design: DesignPoint,
    /// Probability of each cell (scatter diagrams, sums to 1), else `None`.
    pub probability: Option<Vec<Vec<f64>>>,
    /// Sea states run.
    pub points: usize,
    /// Structure/excitation overlap (all directions, %).
    pub overlap_percent: Vec<Vec<Option<f64>>>,
    /// Per `[[output]]` and unit: the largest expected maximum over its components of that
    /// unit (a `base_force` output gives one matrix in N and one in N·m).
    pub worst_expected_max: Vec<SweepMatrix>,
    /// Per output component (as in a case's `outputs`): the expected maximum.
    pub expected_max: Vec<SweepMatrix>,
    /// Distinct warnings of the points (each with the number of points it came from).
    pub warnings: Vec<String>,
}

fn on_axis(values: &[f64], x: f64) -> Option<usize> {
    values.iter().position(|v| (v - x).abs() <= 1e-9 * v.abs().max(x.abs()).max(1.0))
}

/// Index of the `[[output]]` a basis output belongs to: the longest output name that the
/// component's name starts with, followed by a space.
fn owner(project: &Project, component: &str) -> Option<usize> {
    project
        .outputs
        .iter()
        .enumerate()
        .filter(|(_, o)| component.strip_prefix(o.name.as_str()).is_some_and(|r| r.starts_with(' ')))
        .max_by_key(|(_, o)| o.name.len())
        .map(|(i, _)| i)
}

/// Sweep stage: runs every sea state of `spec` over `case` (a sea case) on `basis`. `files`
/// are the case's file texts (as for [`excitation_stage`]); `scatter` the scatter-diagram
/// file text for `SweepGrid::Scatter`.
pub fn sweep_stage(
    project: &Project,
    spec: &SweepSpec,
    case: &CaseSpec,
    files: &[(PathBuf, String)],
    scatter: Option<&(PathBuf, String)>,
    basis: &ModalBasis,
    xi: &[f64],
) -> Result<SweepResult, ProjectError> {
    let head = format!("{}: [[sweep]] \"{}\"", project.at(spec.loc), spec.name);
    let CaseKind::Sea { sea, heading_deg, .. } = &case.kind else {
        return Err(ProjectError::Input(format!("{head}: case \"{}\" is not a sea case", case.name)));
    };
    // (rows, columns, probability, design point, kind)
    let (rows, columns, probability, design, kind) = match &spec.grid {
        SweepGrid::HsTp { hs_m, tp_s } => (
            SweepAxis { name: "hs_m", values: hs_m.clone() },
            SweepAxis { name: "tp_s", values: tp_s.clone() },
            None,
            (sea.hs, sea.tp),
            "hs_tp",
        ),
        SweepGrid::TpHeading { tp_s, heading_deg: h } => (
            SweepAxis { name: "tp_s", values: tp_s.clone() },
            SweepAxis { name: "heading_deg", values: h.clone() },
            None,
            (sea.tp, *heading_deg),
            "tp_heading",
        ),
        SweepGrid::Scatter { .. } => {
            let (path, text) = scatter.ok_or_else(|| {
                ProjectError::Input(format!("{head}: the scatter-diagram file was not read"))
            })?;
            let d = ScatterDiagram::parse(&path.display().to_string(), text)
                .map_err(|e| ProjectError::Input(e.to_string()))?;
            (
                SweepAxis { name: "hs_m", values: d.hs_m.clone() },
                SweepAxis { name: "tp_s", values: d.tp_s.clone() },
                Some(d.probability),
                (sea.hs, sea.tp),
                "scatter",
            )
        }
    };
    let (nr, nc) = (rows.values.len(), columns.values.len());
    let cells: Vec<(usize, usize)> = (0..nr)
        .flat_map(|i| (0..nc).map(move |j| (i, j)))
        .filter(|&(i, j)| probability.as_ref().is_none_or(|p| p[i][j] > 0.0))
        .collect();
    let point_case = |i: usize, j: usize| -> CaseSpec {
        let mut c = case.clone();
        if let CaseKind::Sea { sea, heading_deg, .. } = &mut c.kind {
            let (r, k) = (rows.values[i], columns.values[j]);
            if kind == "tp_heading" {
                sea.tp = r;
                *heading_deg = k;
            } else {
                sea.hs = r;
                sea.tp = k;
            }
        }
        c
    };
    let results = cells
        .par_iter()
        .map(|&(i, j)| {
            let c = point_case(i, j);
            let at = |e: ProjectError| {
                let msg = format!(
                    "{head}: sea state {} = {}, {} = {}: {e}",
                    rows.name, rows.values[i], columns.name, columns.values[j]
                );
                match e {
                    ProjectError::Input(_) => ProjectError::Input(msg),
                    ProjectError::Analysis(_) => ProjectError::Analysis(msg),
                }
            };
            let exc = excitation_stage(project, &c, files).map_err(at)?;
            let r = response_stage_with_limits(project, &c, basis, &exc, &[], xi).map_err(at)?;
            Ok(((i, j), r))
        })
        .collect::<Result<Vec<_>, ProjectError>>()?;

    let empty = || vec![vec![None; nc]; nr];
    let mut overlap = empty();
    let mut components: Vec<SweepMatrix> = Vec::new();
    // Worst per ([[output]], unit): a base_force output has N and N·m components.
    let mut worst: Vec<(usize, SweepMatrix)> = Vec::new();
    let mut warnings: Vec<(String, usize)> = Vec::new();
    for ((i, j), r) in &results {
        overlap[*i][*j] = r.overlap_percent.value();
        for (k, o) in r.outputs.iter().enumerate() {
            if components.len() <= k {
                components.push(SweepMatrix {
                    name: o.name.clone(),
                    unit: o.unit.to_string(),
                    values: empty(),
                });
            }
            let v = o.davenport.expected_max.value();
            components[k].values[*i][*j] = v;
            let Some(n) = owner(project, &o.name) else { continue };
            let w = if let Some(p) = worst.iter().position(|(m, w)| *m == n && w.unit == o.unit) {
                &mut worst[p].1
            } else {
                let name = project.outputs[n].name.clone();
                worst.push((n, SweepMatrix { name, unit: o.unit.to_string(), values: empty() }));
                &mut worst.last_mut().expect("just pushed").1
            };
            if let Some(v) = v {
                let cell = &mut w.values[*i][*j];
                *cell = Some(cell.map_or(v, |c: f64| c.max(v)));
            }
        }
        for w in &r.warnings {
            match warnings.iter_mut().find(|(x, _)| x == w) {
                Some((_, n)) => *n += 1,
                None => warnings.push((w.clone(), 1)),
            }
        }
    }
    let design_index =
        on_axis(&rows.values, design.0).zip(on_axis(&columns.values, design.1)).map(|(i, j)| [i, j]);
    Ok(SweepResult {
        name: spec.name.clone(),
        case: case.name.clone(),
        kind,
        design: DesignPoint { row_value: design.0, column_value: design.1, index: design_index },
        rows,
        columns,
        probability,
        points: results.len(),
        overlap_percent: overlap,
        worst_expected_max: {
            worst.sort_by_key(|(n, _)| *n);
            worst.into_iter().map(|(_, w)| w).collect()
        },
        expected_max: components,
        warnings: warnings
            .into_iter()
            .map(|(w, n)| format!("{w} ({n} of {} sea states)", results.len()))
            .collect(),
    })
}
