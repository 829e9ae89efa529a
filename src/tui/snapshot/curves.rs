//! The Spectra and Response screens' curves: figure 1's densities per direction with each
//! mode's |H|² density, the response PSD of an output, and the damping line.

use std::f64::consts::PI;

use super::{Curves, DirectionCurves, PsdCurve, Series};
use crate::plot::{PlotError, Scale};
use crate::report::{self, FigureContext};
use crate::response::damping::Damping;
use crate::response::frf::{h_abs2, h_abs2_integral};
use crate::tui::format::log_bounds;

const DIRECTION_NAMES: [&str; 4] = ["all", "x", "y", "z"];

/// The Spectra and Modes curves of PSD case `case`: figure 1's densities
/// ([`report::overlap_curves`], the curves the PNG export draws) for all directions and each
/// excited translation, and each mode's |H|² density on the same grid.
pub(super) fn curves(cx: &FigureContext, case: usize) -> Result<Curves, PlotError> {
    let basis = &cx.run.artefacts.basis;
    let xi = &cx.run.artefacts.xi;
    let mut directions = Vec::new();
    let mut grid = None;
    let mut range = (f64::INFINITY, 0.0f64);
    for (slot, dir) in [None, Some(0), Some(1), Some(2)].into_iter().enumerate() {
        let c = match report::overlap_curves(cx, case, dir) {
            Ok(c) => c,
            // A translation without excitation or without participating modes is left out.
            Err(_) if dir.is_some() => continue,
            Err(e) => return Err(e),
        };
        let (lo, hi, _) = c.range(Scale::Log10);
        range = (range.0.min(lo), range.1.max(hi));
        let y_max = c
            .f_hz
            .iter()
            .zip(c.pe.iter().zip(&c.ps))
            .filter(|(f, _)| (lo..=hi).contains(*f))
            .map(|(_, (a, b))| a.max(*b))
            .fold(0.0, f64::max);
        directions.push(DirectionCurves {
            direction: DIRECTION_NAMES[slot],
            excitation: Series::new(&c.f_hz, &c.pe),
            structure: Series::new(&c.f_hz, &c.ps),
            common: Series::new(&c.f_hz, &c.common),
            overlap_percent: c.result.total_percent.clone(),
            y_max,
        });
        if grid.is_none() {
            grid = Some((c.omega, c.f_hz, c.result.per_mode_percent));
        }
    }
    let Some((omega, f_hz, per_mode)) = grid else {
        return Err(PlotError::NotApplicable("no direction has a density".into()));
    };
    let mut mode_density = Vec::new();
    let mut mode_y_max = Vec::new();
    for r in 0..basis.len() {
        let integ = h_abs2_integral(basis.omega[r], xi[r]);
        let p: Vec<f64> =
            omega.iter().map(|&w| 2.0 * PI * h_abs2(basis.omega[r], xi[r], w) / integ).collect();
        mode_y_max.push(p.iter().copied().fold(0.0, f64::max));
        mode_density.push(Series::new(&f_hz, &p));
    }
    Ok(Curves {
        f_range_hz: range,
        x_log: log_bounds(range.0.max(1e-6).log10(), range.1.max(1e-6).log10()),
        x_lin: (0.0, range.1),
        directions,
        mode_density,
        mode_y_max,
        mode_overlap: per_mode,
    })
}

pub(super) fn psd_curve(omega: &[f64], s: &[f64]) -> Option<PsdCurve> {
    let top = s.iter().copied().fold(0.0, f64::max);
    if top <= 0.0 || !top.is_finite() {
        return None;
    }
    // Twelve decades below the peak are enough to see every mode's peak; the frequency axis
    // covers where the PSD is above that floor (one grid point beyond on each side).
    let floor = top * 1e-12;
    let above: Vec<usize> = (0..s.len()).filter(|&i| omega[i] > 0.0 && s[i] > floor).collect();
    let (first, last) = (*above.first()?, *above.last()?);
    let first = (first.saturating_sub(1)..=first).find(|&i| omega[i] > 0.0).unwrap_or(first);
    let last = (last + 1).min(s.len() - 1);
    let points: Vec<(f64, f64)> = (first..=last)
        .map(|i| ((omega[i] / (2.0 * PI)).log10(), (2.0 * PI * s[i].max(floor)).log10()))
        .collect();
    let (x0, x1) = (points.first()?.0, points.last()?.0);
    let (y0, y1) =
        points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    Some(PsdCurve { points, x_range: log_bounds(x0, x1), y_range: log_bounds(y0, y1) })
}

pub(super) fn damping_text(d: &Damping, mode1_xi: f64) -> (String, f64) {
    match d {
        Damping::Rayleigh { a, b } => (format!("Rayleigh a = {a:.4} 1/s, b = {b:.3e} s"), mode1_xi),
        Damping::RayleighFit { f1_hz, xi1, f2_hz, xi2 } => (
            format!("Rayleigh fit ξ {:.2} % @ {f1_hz} Hz, {:.2} % @ {f2_hz} Hz", 100.0 * xi1, 100.0 * xi2),
            *xi1,
        ),
        Damping::Constant(x) => (format!("constant ξ {:.2} %", 100.0 * x), *x),
        Damping::PerMode(v) => (format!("per mode ({} ratios)", v.len()), mode1_xi),
    }
}
