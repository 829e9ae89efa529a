//! The immutable per-project snapshot the draw path reads: every number and curve a screen
//! shows, derived once from a [`RunResult`] (and the project file's editable values) when a
//! result arrives. Drawing never computes anything beyond placing these on the screen.

use std::sync::Arc;

use crate::project::file::{CaseKind, Project};
use crate::project::result::RunResult;
use crate::project::stage::excitation::Excitation;
use crate::project::stage::{StageCounters, StageTimings};
use crate::report::FigureContext;
use crate::response::Stat;
use crate::response::critical::CriticalEntry;

mod curves;
pub mod longterm;
mod structure;
pub mod sweep;
pub use longterm::LongTermView;
pub use sweep::SweepView;

use curves::{curves, damping_text, psd_curve};
use structure::{mode_rows, model_view};

/// The wireframe of the model and its mode shapes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Wireframe {
    /// Node coordinates (m).
    pub nodes: Vec<[f64; 3]>,
    /// Node pairs joined by an element edge (deduplicated).
    pub edges: Vec<(usize, usize)>,
    /// Point masses and grounded springs (node indices).
    pub points: Vec<usize>,
    /// Per mode: the nodal translations scaled so the largest is 1.
    pub shapes: Vec<Vec<[f64; 3]>>,
    /// Centre of the bounding box (m).
    pub center: [f64; 3],
    /// Largest extent of the bounding box (m), at least 1 mm.
    pub size: f64,
    /// Imported modes: what is drawn and what is not (no coordinates, no connectivity).
    pub notes: Vec<String>,
}

/// The Model screen's figures.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelView {
    pub file: String,
    pub nodes: usize,
    /// (element type, count), in type order.
    pub elements: Vec<(&'static str, usize)>,
    pub free_dofs: usize,
    /// Rigid-body mass per direction (kg; kg·m² for rotations) about the reference point.
    pub total_mass: [f64; 6],
    pub reference_point_m: [f64; 3],
    /// Supported nodes and fixed DOFs.
    pub supported_nodes: usize,
    pub fixed_dofs: usize,
    /// Model diagnostics (quality checks), `note:`/`warning:` first.
    pub warnings: Vec<String>,
    pub wire: Wireframe,
    /// Where imported modes came from (`[model] basis`); `None` for modes deckspec solved.
    pub modes_from: Option<crate::project::imported::ModesFrom>,
    /// The static state the modes are taken about (a preload); `None` without one.
    pub static_state: Option<crate::statics::StaticSummary>,
}

/// One row of the Modes table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeRow {
    /// 1-based mode number.
    pub number: usize,
    pub f_hz: f64,
    pub period_s: f64,
    pub xi: f64,
    /// Participation factors Γ (√kg, √(kg·m²)).
    pub gamma: [f64; 6],
    /// Effective-mass fractions per direction.
    pub meff: [f64; 6],
    /// Cumulative effective-mass fractions (in mode-number order).
    pub cumulative: [f64; 6],
}

/// A chart series in both axis forms: x = f (Hz) and x = log10 f.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    pub lin: Vec<(f64, f64)>,
    pub log: Vec<(f64, f64)>,
}

impl Series {
    fn new(f_hz: &[f64], y: &[f64]) -> Self {
        Series {
            lin: f_hz.iter().zip(y).map(|(&f, &v)| (f, v)).collect(),
            log: f_hz.iter().zip(y).filter(|(f, _)| **f > 0.0).map(|(&f, &v)| (f.log10(), v)).collect(),
        }
    }

    /// The points for a log or linear frequency axis.
    pub fn points(&self, log_axis: bool) -> &[(f64, f64)] {
        if log_axis { &self.log } else { &self.lin }
    }
}

/// The Spectra screen's densities for one excitation direction (unit area per Hz).
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionCurves {
    /// `all`, `x`, `y`, `z`.
    pub direction: &'static str,
    pub excitation: Series,
    pub structure: Series,
    /// min(p_s, p_e): the common area.
    pub common: Series,
    pub overlap_percent: Stat,
    pub y_max: f64,
}

/// Densities of one PSD case on the overlap grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Frequency range shown (Hz): figure 1's log-axis range (99.8 % of each density's area),
    /// over the directions.
    pub f_range_hz: (f64, f64),
    /// The frequency axis bounds: (log10 f) for a log axis, (f from 0, Hz) for a linear one.
    pub x_log: (f64, f64),
    pub x_lin: (f64, f64),
    /// Directions with variance (all first).
    pub directions: Vec<DirectionCurves>,
    /// Each mode's |H|² density (unit area per Hz), for the Modes side chart.
    pub mode_density: Vec<Series>,
    pub mode_y_max: Vec<f64>,
    /// Each mode's overlap with the excitation (all directions, %).
    pub mode_overlap: Vec<Stat>,
}

impl CaseView {
    /// The output shown in row `row` of the critical-outputs table (an index into `outputs`).
    pub fn output_at(&self, row: usize) -> usize {
        self.critical.get(row).map_or(row, |e| e.index)
    }
}

impl Curves {
    /// The frequency axis bounds for a log (log10 f) or linear (Hz) axis.
    pub fn x_bounds(&self, log_axis: bool) -> (f64, f64) {
        if log_axis { self.x_log } else { self.x_lin }
    }
}

/// An output's PSD, log–log: (log10 f, log10 G) with G per Hz.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PsdCurve {
    pub points: Vec<(f64, f64)>,
    /// Axis bounds of log10 f and log10 G: whole decades ([`log_bounds`]).
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
}

/// One output's results in one case.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputView {
    pub report: crate::response::OutputResponse,
    /// Vanmarcke's bandwidth-corrected expected maximum (output units).
    pub vanmarcke_max: Stat,
    /// Vanmarcke's δ.
    pub vanmarcke_delta: Stat,
    pub psd: Option<PsdCurve>,
}

/// The sea-state values of a case that the keyboard can change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaValues {
    pub hs_m: f64,
    pub tp_s: f64,
    /// γ as given (`None`: the default from Tp/√Hs).
    pub gamma: Option<f64>,
    pub heading_deg: f64,
    pub speed_kn: f64,
    pub duration_h: f64,
}

/// One case's results.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseView {
    pub name: String,
    /// `sea`, `deck_psd`, `amplitude_spectrum`, `design_spectrum`.
    pub kind: &'static str,
    pub overlap_percent: Stat,
    pub mode_overlap: Vec<Stat>,
    pub outputs: Vec<OutputView>,
    /// The critical-outputs ranking (`response::critical`): most critical first.
    pub critical: Vec<CriticalEntry>,
    /// What the ranking ranks, in words.
    pub criterion: String,
    /// What the ranking ranks.
    pub ranked: crate::response::critical::CriticalValue,
    pub warnings: Vec<String>,
    pub curves: Option<Curves>,
    /// Editable sea-state values (sea cases).
    pub sea: Option<SeaValues>,
    /// Duration of the extremes (h), PSD cases.
    pub duration_h: Option<f64>,
    /// Hs, Tp, Tz of the wave spectrum as computed (m, s, s).
    pub sea_summary: Option<(f64, f64, f64)>,
}

/// Everything the screens show about one project's last result.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectSnapshot {
    pub project: String,
    pub model: ModelView,
    pub modes: Vec<ModeRow>,
    pub cases: Vec<CaseView>,
    /// Model and project diagnostics.
    pub warnings: Vec<String>,
    pub notices: Vec<String>,
    pub timings: StageTimings,
    pub counters: StageCounters,
    /// The damping as written in project.toml, e.g. `Rayleigh fit ξ 2.00 % @ 1 Hz, 2.00 % @ 20 Hz`.
    pub damping: String,
    /// A representative ratio for keyboard edits: the first fit ratio, the constant ratio, or
    /// mode 1's ratio.
    pub damping_xi: f64,
    /// The `[[sweep]]` results as heat-map layers (Sweep screen).
    pub sweeps: Vec<SweepView>,
    /// The `[[long_term]]` sets (Long-term screen).
    pub long_terms: Vec<LongTermView>,
    /// The run and project behind the snapshot, for PNG export (off the draw path).
    pub source: Option<Arc<ExportSource>>,
}

/// What the figure builders need: the run result and the project it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportSource {
    pub project: Project,
    pub run: RunResult,
}

impl ProjectSnapshot {
    /// Derives every screen's figures from a run result. `project` (the parsed file the run
    /// came from) supplies the damping text and the editable sea-state values.
    pub fn build(result: &RunResult, project: Option<&Project>) -> Self {
        let a = &result.artefacts;
        let cx = FigureContext { run: result, date: String::new() };
        let mut cases = Vec::new();
        for (i, case) in result.cases.iter().enumerate() {
            let spec = project.and_then(|p| p.cases.iter().find(|c| c.name == case.name));
            let sea = spec.and_then(|c| match &c.kind {
                CaseKind::Sea { sea, heading_deg, speed_kn, duration_h, .. } => Some(SeaValues {
                    hs_m: sea.hs,
                    tp_s: sea.tp,
                    gamma: sea.gamma,
                    heading_deg: *heading_deg,
                    speed_kn: *speed_kn,
                    duration_h: *duration_h,
                }),
                _ => None,
            });
            let mut outputs: Vec<OutputView> = case
                .outputs
                .iter()
                .map(|o| OutputView {
                    report: o.clone(),
                    vanmarcke_max: Stat::na("response-spectrum case"),
                    vanmarcke_delta: Stat::na("response-spectrum case"),
                    psd: None,
                })
                .collect();
            let mut mode_overlap =
                vec![Stat::na("response-spectrum case: the overlap needs a PSD"); a.basis.len()];
            let mut curve = None;
            let mut warnings = case.warnings.clone();
            if let Some(exc) = a.excitations.get(i) {
                if let Excitation::Psd(_) = &exc.excitation {
                    match curves(&cx, i) {
                        Ok(c) => {
                            mode_overlap.clone_from(&c.mode_overlap);
                            curve = Some(c);
                        }
                        Err(e) => warnings.push(format!("workbench: densities not drawn: {e}")),
                    }
                    match cx.engine(i) {
                        Ok(engine) => {
                            for (view, o) in outputs.iter_mut().zip(&a.basis.outputs) {
                                if let Ok(s) = engine.response_psd(o) {
                                    view.psd = psd_curve(&engine.grid.omega, &s);
                                }
                                // Vanmarcke's figures as the response stage computed them.
                                view.vanmarcke_delta = view.report.vanmarcke_delta.clone();
                                view.vanmarcke_max = view.report.vanmarcke_expected_max();
                            }
                        }
                        Err(e) => warnings.push(format!("workbench: PSD curves not drawn: {e}")),
                    }
                }
            }
            cases.push(CaseView {
                name: case.name.clone(),
                kind: case.excitation.kind,
                overlap_percent: case.overlap_percent.clone(),
                mode_overlap,
                outputs,
                critical: case.critical.entries.clone(),
                criterion: case.critical.criterion.clone(),
                ranked: case.critical.value,
                warnings,
                curves: curve,
                sea,
                duration_h: case.excitation.duration_h,
                sea_summary: case.excitation.sea.as_ref().map(|s| (s.hs_m, s.tp_s, s.tz_s)),
            });
        }
        let mode1 = a.xi.first().copied().unwrap_or(f64::NAN);
        let (damping, damping_xi) = project.map_or_else(
            || ("(project file not given)".to_string(), mode1),
            |p| damping_text(&p.damping, mode1),
        );
        ProjectSnapshot {
            project: result.project.clone(),
            model: model_view(result),
            modes: mode_rows(result),
            cases,
            warnings: result.warnings.clone(),
            notices: result.notices.clone(),
            timings: result.timings,
            counters: result.counters,
            damping,
            damping_xi,
            sweeps: result.sweeps.iter().map(|r| SweepView::new(r)).collect(),
            long_terms: result.long_term.iter().map(|r| LongTermView::new(r)).collect(),
            source: None,
        }
    }

    /// [`ProjectSnapshot::build`] keeping the run for export (the `finish` step of
    /// [`crate::project::Live`], on the worker thread).
    pub fn from_run(project: &Project, run: RunResult) -> Self {
        let mut s = Self::build(&run, Some(project));
        s.source = Some(Arc::new(ExportSource { project: project.clone(), run }));
        s
    }

    /// Headline: first natural frequency (Hz).
    pub fn first_frequency_hz(&self) -> Option<f64> {
        self.modes.first().map(|m| m.f_hz)
    }

    /// Headline: the largest overlap over the cases (%).
    pub fn max_overlap_percent(&self) -> Option<f64> {
        self.cases.iter().filter_map(|c| c.overlap_percent.value()).reduce(f64::max)
    }

    /// Headline: the worst expected maximum over the cases
    /// ([`crate::project::headline::worst_expected_max`], as `deckspec watch` reports it).
    pub fn worst_expected_max(&self) -> Option<crate::project::headline::WorstMax> {
        crate::project::headline::worst_expected_max(
            self.cases.iter().map(|c| (c.name.as_str(), c.ranked, c.critical.as_slice())),
        )
    }
}
