//! What every figure builder reads: the run and the date printed in titles; the lookups of
//! a case, its deck PSD, its PSD engine and an output that name what is missing.

use crate::excitation::base::DeckPsd;
use crate::modal::OutputCoefficients;
use crate::plot::{Figure, FigureKind, Panel, PlotError};
use crate::project::RunResult;
use crate::project::stage::excitation::Excitation;
use crate::project::stage::response::CaseResult;
use crate::response::psd::PsdEngine;
use crate::response::{DIRECTIONS, ResponseError};

/// What every builder reads: the run (with the artefacts behind its numbers) and the date
/// printed in titles.
#[derive(Debug, Clone)]
pub struct FigureContext<'a> {
    pub run: &'a RunResult,
    /// YYYY-MM-DD.
    pub date: String,
}

impl<'a> FigureContext<'a> {
    /// A context for `run`, dated today (UTC).
    pub fn new(run: &'a RunResult) -> Self {
        Self { run, date: crate::plot::today_utc() }
    }

    pub(super) fn figure(
        &self,
        kind: FigureKind,
        title: impl Into<String>,
        case: Option<&str>,
        panels: Vec<Panel>,
    ) -> Figure {
        Figure {
            kind,
            title: title.into(),
            project: self.run.project.clone(),
            case: case.map(str::to_string),
            date: self.date.clone(),
            panels,
        }
    }

    pub(super) fn case(&self, case: usize) -> Result<&'a CaseResult, PlotError> {
        self.run.cases.get(case).map(|c| &**c).ok_or_else(|| {
            PlotError::Invalid(format!("case index {case}: the run has {} case(s)", self.run.cases.len()))
        })
    }

    /// The case result and its deck PSD, or "not applicable" for response-spectrum cases.
    pub(super) fn psd_case(
        &self,
        case: usize,
        what: &str,
    ) -> Result<(&'a CaseResult, &'a DeckPsd), PlotError> {
        let cr = self.case(case)?;
        let exc = self.run.artefacts.excitations.get(case).ok_or_else(|| {
            PlotError::Invalid(format!("case \"{}\": the run carries no excitation for it", cr.name))
        })?;
        match &exc.excitation {
            Excitation::Psd(d) => Ok((cr, d)),
            Excitation::Amplitude(_) | Excitation::Design(_) => Err(PlotError::NotApplicable(format!(
                "case \"{}\" is a response-spectrum case ({}): {what} needs a PSD excitation",
                cr.name, exc.summary.kind
            ))),
        }
    }

    pub(super) fn output(&self, output: usize) -> Result<&'a OutputCoefficients, PlotError> {
        let outs = &self.run.artefacts.basis.outputs;
        outs.get(output).ok_or_else(|| {
            PlotError::Invalid(format!("output index {output}: the run has {} output(s)", outs.len()))
        })
    }

    /// The PSD engine the response stage built for PSD case `case` and reported its numbers
    /// from (`Artefacts::engines`: its integration grid, the project's coverage policy; the
    /// convergence check's refined grid was only compared against). The workbench draws its
    /// curves from it too.
    pub fn engine(&self, case: usize) -> Result<&'a PsdEngine, PlotError> {
        let cr = self.case(case)?;
        self.run.artefacts.engines.get(case).and_then(Option::as_deref).ok_or_else(|| {
            PlotError::Invalid(format!("case \"{}\": the run carries no PSD engine for it", cr.name))
        })
    }
}

#[allow(clippy::needless_pass_by_value)] // a `map_err` adapter
pub(super) fn engine_err(e: ResponseError) -> PlotError {
    PlotError::Engine(e.to_string())
}

pub(super) fn direction_name(direction: Option<usize>) -> &'static str {
    direction.map_or("all directions", |k| DIRECTIONS[k])
}
