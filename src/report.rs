//! The report layer: the figures of issue 8 built from a run's results, between `project`
//! and the drawing front ends (`export`, `tui`). Each builder reads a
//! [`crate::project::RunResult`] through a [`FigureContext`], computes with the response
//! engine (`response::overlap`, `psd`, `extremes`, `stats`) and returns a pure
//! [`crate::plot::Figure`]; they run on a worker thread, drawing them never computes.
//!
//! Units on axes follow METHOD §0: frequency f = ω/2π in Hz, one-sided densities per Hz
//! (G(f) = 2π S(ω), a unit-area density p(f) = 2π p(ω)).
//!
//! Arrows: `report` uses `project`, `response`, `modal`, `excitation` and `plot`; `plot`
//! uses none of them.

mod context;
mod extremes;
pub mod longterm;
mod modal;
mod overlap;
mod psd;
mod sweep;

pub use context::FigureContext;
pub use extremes::{MC_SAMPLES_PER_PERIOD, extremes, monte_carlo};
pub use longterm::long_term_figures;
pub use modal::{
    MODE_SHAPE_AMPLITUDE, ShapeGeometry, View, element_edges, imported_geometry, modal_mass, mode_shape,
};
pub use overlap::{OverlapCurves, overlap, overlap_curves};
pub use psd::{NEGLIGIBLE, deck_psd, outputs_by_unit, response_psd};
pub use sweep::{sweep_figures, sweep_grid};

use crate::plot::build::slug;
use crate::plot::{Figure, PlotError, Scale};

/// Modes drawn by [`all_figures`].
pub const MODE_SHAPES_DRAWN: usize = 3;

/// Every figure `deckspec export` writes for the run (or for case `case` only): the modal
/// mass chart, the first [`MODE_SHAPES_DRAWN`] mode shapes (isometric), and per case the
/// overlap (linear and log frequency), deck PSD, response PSDs (one figure per output unit)
/// and the extremes of the output with the largest σ of each unit, with a Monte Carlo sample
/// of `mc_records` records (seed 1) when that is > 0. Returns (file stem, figure or why not).
pub fn all_figures(
    cx: &FigureContext,
    case: Option<usize>,
    mc_records: usize,
) -> Vec<(String, Result<Figure, PlotError>)> {
    let mut out = vec![("modal-mass".to_string(), modal_mass(cx))];
    let a = &cx.run.artefacts;
    let modes = a.modes.len();
    for m in 0..modes.min(MODE_SHAPES_DRAWN) {
        out.push((format!("mode-shape-{}", m + 1), mode_shape(cx, m, View::Iso)));
    }
    let cases: Vec<usize> = match case {
        Some(c) => vec![c],
        None => (0..cx.run.cases.len()).collect(),
    };
    let groups = outputs_by_unit(cx.run);
    for c in cases {
        let Ok(cr) = cx.case(c) else {
            out.push((format!("case-{c}"), Err(PlotError::Invalid(format!("case index {c} out of range")))));
            continue;
        };
        let cs = slug(&cr.name);
        out.push((format!("{cs}-overlap"), overlap(cx, c, None, Scale::Linear)));
        out.push((format!("{cs}-overlap-log"), overlap(cx, c, None, Scale::Log10)));
        out.push((format!("{cs}-deck-psd"), deck_psd(cx, c)));
        let largest: Vec<Option<usize>> = groups
            .iter()
            .map(|(_, outs)| {
                outs.iter()
                    .copied()
                    .filter_map(|i| cr.outputs.get(i).and_then(|r| r.rms.value()).map(|s| (i, s)))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(i, _)| i)
            })
            .collect();
        let picked: Vec<usize> = largest.iter().flatten().copied().collect();
        let mc = if mc_records > 0 && !picked.is_empty() {
            Some(monte_carlo(cx, c, &picked, mc_records, 1))
        } else {
            None
        };
        for ((unit, outs), pick) in groups.iter().zip(&largest) {
            out.push((
                format!("{cs}-response-psd-{}", slug(&unit.replace('²', "2"))),
                response_psd(cx, c, outs),
            ));
            if let Some(i) = *pick {
                let stem = format!("{cs}-extremes-{}", slug(&cr.outputs[i].name));
                let fig = match &mc {
                    Some(Err(e)) => Err(e.clone()),
                    Some(Ok(r)) => {
                        extremes(cx, c, i, r.outputs.iter().find(|o| o.name == cr.outputs[i].name))
                    }
                    None => extremes(cx, c, i, None),
                };
                out.push((stem, fig));
            }
        }
    }
    out
}
