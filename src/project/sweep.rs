//! The sweep stage: a `[[sweep]]`'s sea states (an Hs × Tp or Tp × heading grid, or the
//! cells of a scatter diagram) run over a sea case's vessel, crane position, speed, duration
//! and spectrum family, on the modal basis and damping of the run.
//!
//! Each point is the case itself with the swept values put in (Hs and Tp, or Tp and the
//! heading), evaluated by the sea-state evaluator shared with the long-term stage
//! ([`super::seastate`]): one wave range, deck kernel, encounter table, integration grid and
//! set of moment weights per heading, each point's moments one dot product of its spectrum
//! with the weights. The numbers are those of the same sea state run as a `[[case]]` within
//! the engine's grid-convergence tolerance (the shared table is a second discretisation of
//! the same integrals, at least as fine; tested to 1e-3, measured ≤ 2.3e-5). What a point
//! does not redo:
//! - **the vessel** (an RAO table is parsed once);
//! - **the deck-motion kernel, table, grid and weights**: one per heading;
//! - **the per-output overlaps** (a sweep reports the structure's overlap only, on the
//!   point's deck PSD on the shared table);
//! - **the grid-convergence check** except at the sweep's corner sea states. Why that
//!   suffices: the integration grid is the shared table's rows, a background and one peak
//!   cluster per mode. The clusters depend on the modes and damping only, the same at every
//!   point, and the table spans every point's own range at least as finely as the point's
//!   own run would. What changes over a sweep is where the spectrum sits relative to the
//!   modes, and that is most extreme at the corners (shortest and longest Tp, lowest and
//!   highest Hs or heading); a corner that does not converge on the shared grid warns as a
//!   case does. The check never changes a value, only whether the warning is given.
//!
//! A JONSWAP case's explicit `gamma` is kept at every point; without one each point takes the
//! default γ(Hs, Tp). Points run in parallel (rayon).
//!
//! Results are matrices over the two axes (`values[i][j]` at `rows.values[i]`,
//! `columns.values[j]`): the structure/excitation overlap (%), and per `[[output]]` and unit
//! the worst Davenport expected maximum over its components, and per component. A cell
//! is `None` (JSON `null`) where a statistic does not apply or a scatter cell has probability
//! 0 (not run).

use std::path::PathBuf;

use serde::Serialize;

use super::ProjectError;
use super::file::{CaseKind, CaseSpec, Project, SweepGrid, SweepSpec};
use crate::excitation::sea_state::ScatterDiagram;
use crate::modal::ModalBasis;
use crate::response::Stat;
use crate::response::extremes::{MaxOf, davenport};
use crate::response::stats::SpectralStats;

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
    /// Deck-motion kernels built: one per heading, shared by its points (an Hs × Tp sweep
    /// builds one).
    pub deck_kernels: usize,
    /// Sea states at which the PSD grid convergence was checked (the corners).
    pub convergence_checks: usize,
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
pub(super) fn owner(project: &Project, component: &str) -> Option<usize> {
    project
        .outputs
        .iter()
        .enumerate()
        .filter(|(_, o)| component.strip_prefix(o.name.as_str()).is_some_and(|r| r.starts_with(' ')))
        .max_by_key(|(_, o)| o.name.len())
        .map(|(i, _)| i)
}

/// What a sweep keeps of one sea state.
struct PointResult {
    overlap_percent: Stat,
    /// Davenport expected maximum of |y| per basis output.
    expected_max: Vec<Option<f64>>,
}

/// The corner cells of the cells run: (first row, last row) × (first column, last column)
/// among them; when a corner is not run (a scatter cell of probability 0), the run cell of that
/// row extreme closest to the column extreme.
pub(super) fn corners(cells: &[(usize, usize)]) -> Vec<(usize, usize)> {
    let (Some(imin), Some(imax)) = (cells.iter().map(|c| c.0).min(), cells.iter().map(|c| c.0).max()) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for i in [imin, imax] {
        let row: Vec<usize> = cells.iter().filter(|c| c.0 == i).map(|c| c.1).collect();
        for j in [row.iter().min(), row.iter().max()].into_iter().flatten() {
            if !out.contains(&(i, *j)) {
                out.push((i, *j));
            }
        }
    }
    out
}

/// A sweep's result through the project's disk cache (`<project>/.deckspec/sweep-*.bin`,
/// [`super::cache::results`]) when `disk`: loaded for the in-memory key `key` (which holds
/// everything the result depends on: see the pipeline), else `compute`d and stored; the
/// files beyond the project's sweeps and [`RESULTS_SPARE`] are pruned. Returns the result and
/// whether it was computed.
///
/// [`RESULTS_SPARE`]: super::cache::results::RESULTS_SPARE
pub(super) fn through_disk(
    disk: bool,
    project: &Project,
    key: &str,
    notices: &mut Vec<String>,
    compute: impl FnOnce() -> Result<SweepResult, ProjectError>,
) -> Result<(SweepResult, bool), ProjectError> {
    use super::cache::results::{self, Kind, RESULTS_SPARE};
    let dir = disk.then(|| project.dir.join(".deckspec"));
    results::through(dir.as_deref(), Kind::Sweep, key, project.sweeps.len() + RESULTS_SPARE, notices, compute)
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
        return Err(ProjectError::project_file(format!("{head}: case \"{}\" is not a sea case", case.name)));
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
                ProjectError::excitation(format!("{head}: the scatter-diagram file was not read"))
            })?;
            let d =
                ScatterDiagram::parse(&path.display().to_string(), text).map_err(ProjectError::excitation)?;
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
        let (r, k) = (rows.values[i], columns.values[j]);
        let (hs, tp, h) = if kind == "tp_heading" { (sea.hs, r, k) } else { (r, k, *heading_deg) };
        super::seastate::state_case(case, hs, tp, h)
    };
    let at = |n: usize, e: ProjectError| {
        let (i, j) = cells[n];
        e.within(format!(
            "{head}: sea state {} = {}, {} = {}",
            rows.name, rows.values[i], columns.name, columns.values[j]
        ))
    };
    let states: Vec<CaseSpec> = cells.iter().map(|&(i, j)| point_case(i, j)).collect();
    // The grid-convergence check runs at the sweep's corner sea states only (see the module
    // docs for why that suffices).
    let corner = corners(&cells);
    let corner_index: Vec<usize> = corner.iter().filter_map(|c| cells.iter().position(|x| x == c)).collect();
    let duration_s = match &case.kind {
        CaseKind::Sea { duration_h, .. } => duration_h * 3600.0,
        _ => 0.0,
    };
    let run = super::seastate::evaluate(
        project,
        case,
        files,
        &states,
        basis,
        xi,
        super::seastate::Want { corners: &corner_index, overlap: true },
        &at,
    )?;
    let warnings = run.counted_warnings();
    let results: Vec<((usize, usize), PointResult)> = cells
        .iter()
        .zip(run.states)
        .map(|(&c, st)| {
            let expected_max = st
                .moments
                .iter()
                .zip(&st.mean)
                .map(|(m, &mean)| {
                    let s = SpectralStats::from_moments(m);
                    davenport(mean, s.rms, &s.nu0_hz, Some(&s.vanmarcke_delta), duration_s, MaxOf::AbsY)
                        .expected_max
                        .value()
                })
                .collect();
            let overlap = st.overlap_percent.unwrap_or_else(|| Stat::na("not computed"));
            (c, PointResult { overlap_percent: overlap, expected_max })
        })
        .collect();
    let kernels_built = run.deck_kernels;

    let empty = || vec![vec![None; nc]; nr];
    let mut overlap = empty();
    let mut components: Vec<SweepMatrix> = Vec::new();
    // Worst per ([[output]], unit): a base_force output has N and N·m components.
    let mut worst: Vec<(usize, SweepMatrix)> = Vec::new();
    for ((i, j), r) in &results {
        overlap[*i][*j] = r.overlap_percent.value();
        for (k, (o, &v)) in basis.outputs.iter().zip(&r.expected_max).enumerate() {
            let unit = o.quantity.unit();
            if components.len() <= k {
                components.push(SweepMatrix {
                    name: o.name.clone(),
                    unit: unit.to_string(),
                    values: empty(),
                });
            }
            components[k].values[*i][*j] = v;
            let Some(n) = owner(project, &o.name) else { continue };
            let w = if let Some(p) = worst.iter().position(|(m, w)| *m == n && w.unit == unit) {
                &mut worst[p].1
            } else {
                let name = project.outputs[n].name.clone();
                worst.push((n, SweepMatrix { name, unit: unit.to_string(), values: empty() }));
                &mut worst.last_mut().expect("just pushed").1
            };
            if let Some(v) = v {
                let cell = &mut w.values[*i][*j];
                *cell = Some(cell.map_or(v, |c: f64| c.max(v)));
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
        deck_kernels: kernels_built,
        convergence_checks: corner.len(),
        overlap_percent: overlap,
        worst_expected_max: {
            worst.sort_by_key(|(n, _)| *n);
            worst.into_iter().map(|(_, w)| w).collect()
        },
        expected_max: components,
        warnings,
    })
}
