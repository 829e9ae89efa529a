//! Figures 2 and 3: the deck acceleration PSD per direction and the response PSDs of the
//! outputs (log–log, one-sided per Hz: G(f) = 2π S(ω)).

use std::f64::consts::PI;

use super::context::{FigureContext, engine_err};
use crate::plot::build::{axis, clipped_note, hz, line, log_range, sig3, squared};
use crate::plot::{Annotation, AnnotationKind, Dash, Figure, FigureKind, Panel, PlotError, Scale, palette};
use crate::project::RunResult;
use crate::response::DIRECTIONS;

/// RMS below this fraction of the largest in its group (translations or rotations) counts as
/// round-off: named on the figure, not drawn.
pub const NEGLIGIBLE: f64 = 1e-6;

/// Figure 2: the deck acceleration PSD of each excited direction (log–log, per Hz), with its
/// RMS in the legend; translations and rotations in separate panels.
pub fn deck_psd(cx: &FigureContext, case: usize) -> Result<Figure, PlotError> {
    let (cr, deck) = cx.psd_case(case, "the deck PSD figure")?;
    let f: Vec<f64> = deck.omega.iter().map(|&w| hz(w)).collect();
    let mut panels = Vec::new();
    for (dirs, title, unit, rms_unit) in
        [(0..3, "translations", "(m/s²)²/Hz", "m/s²"), (3..6, "rotations", "(rad/s²)²/Hz", "rad/s²")]
    {
        let rms_of = |k: usize| deck.variance(k).max(0.0).sqrt();
        let largest = dirs.clone().map(rms_of).fold(0.0, f64::max);
        // Directions whose RMS is round-off next to the largest one (a beam sea's surge on
        // a symmetric hull) are named, not drawn.
        let (excited, negligible): (Vec<usize>, Vec<usize>) =
            dirs.filter(|&k| rms_of(k) > 0.0).partition(|&k| rms_of(k) > NEGLIGIBLE * largest);
        if excited.is_empty() {
            continue;
        }
        let g = |k: usize| -> Vec<f64> { deck.s.iter().map(|m| 2.0 * PI * m[k][k].re).collect() };
        let Some((y_lo, y_hi)) = log_range(excited.iter().flat_map(|&k| g(k)), 8.0) else { continue };
        let shown: Vec<f64> =
            (0..f.len()).filter(|&i| excited.iter().any(|&k| g(k)[i] >= y_lo)).map(|i| f[i]).collect();
        let Some((x_lo, x_hi)) = log_range(shown.into_iter(), 12.0) else { continue };
        let x = axis("frequency", "Hz", Scale::Log10, x_lo, x_hi);
        let y = axis("acceleration PSD", unit, Scale::Log10, y_lo, y_hi);
        let mut dropped = 0;
        let mut series = Vec::new();
        let mut annotations = Vec::new();
        for &k in &negligible {
            annotations.push(Annotation::value(
                AnnotationKind::Sigma,
                rms_of(k),
                rms_unit,
                format!("{}: RMS {} {rms_unit}, negligible (not drawn)", DIRECTIONS[k], sig3(rms_of(k))),
            ));
        }
        for (i, &k) in excited.iter().enumerate() {
            let rms = deck.variance(k).max(0.0).sqrt();
            let pts: Vec<[f64; 2]> = f.iter().zip(g(k)).map(|(a, b)| [*a, b]).collect();
            series.push(line(
                format!("{}: RMS {} {rms_unit}", DIRECTIONS[k], sig3(rms)),
                palette::series(i),
                &pts,
                &x,
                &y,
                Dash::Solid,
                &mut dropped,
            ));
            annotations.push(
                Annotation::value(
                    AnnotationKind::Sigma,
                    rms,
                    rms_unit,
                    format!("RMS {} = {} {rms_unit}", DIRECTIONS[k], sig3(rms)),
                )
                .repeated_in_legend(),
            );
        }
        annotations.extend(clipped_note(dropped, &y));
        panels.push(Panel {
            title: title.into(),
            x,
            y,
            series,
            annotations,
            equal_aspect: false,
            colour_bar: None,
        });
    }
    if panels.is_empty() {
        return Err(PlotError::NotApplicable(format!("case \"{}\": no direction is excited", cr.name)));
    }
    if let Some(sea) = &cx.run.artefacts.excitations[case].summary.sea {
        panels[0].annotations.push(Annotation::note(
            AnnotationKind::Note,
            format!("sea: Hs {} m, Tp {} s", sig3(sea.hs_m), sig3(sea.tp_s)),
        ));
    }
    Ok(cx.figure(FigureKind::DeckPsd, "Deck acceleration PSD per direction", Some(&cr.name), panels))
}

// ------------------------------------------------------------------ 3. response PSD

/// The distinct units of the outputs, in first-seen order, with the outputs of each.
pub fn outputs_by_unit(run: &RunResult) -> Vec<(&'static str, Vec<usize>)> {
    let mut groups: Vec<(&'static str, Vec<usize>)> = Vec::new();
    for (i, o) in run.artefacts.basis.outputs.iter().enumerate() {
        let u = o.quantity.unit();
        match groups.iter_mut().find(|(g, _)| *g == u) {
            Some((_, v)) => v.push(i),
            None => groups.push((u, vec![i])),
        }
    }
    groups
}

/// One unit's curves: (unit, [(output index, G(f) per Hz)]).
type UnitCurves = (&'static str, Vec<(usize, Vec<f64>)>);

/// Figure 3: response PSDs (log–log, per Hz) of the outputs `outputs` (indices into
/// `run.artefacts.basis.outputs`), σ and ν₀⁺ in the legend; one panel per unit.
pub fn response_psd(cx: &FigureContext, case: usize, outputs: &[usize]) -> Result<Figure, PlotError> {
    let (cr, _) = cx.psd_case(case, "the response PSD figure")?;
    if outputs.is_empty() {
        return Err(PlotError::Invalid("response PSD figure: no output selected".into()));
    }
    let engine = cx.engine(case)?;
    let f: Vec<f64> = engine.grid.omega.iter().map(|&w| hz(w)).collect();
    let mut groups: Vec<UnitCurves> = Vec::new();
    for &i in outputs {
        let o = cx.output(i)?;
        let g: Vec<f64> = engine.response_psd(o).map_err(engine_err)?.iter().map(|s| 2.0 * PI * s).collect();
        let u = o.quantity.unit();
        match groups.iter_mut().find(|(gu, _)| *gu == u) {
            Some((_, v)) => v.push((i, g)),
            None => groups.push((u, vec![(i, g)])),
        }
    }
    let mut panels = Vec::new();
    for (unit, curves) in groups {
        let Some((y_lo, y_hi)) = log_range(curves.iter().flat_map(|(_, g)| g.iter().copied()), 8.0) else {
            continue;
        };
        // Frequency range: where the curves are within the y range, to whole decades.
        let shown = |i: usize| curves.iter().any(|(_, g)| g[i] >= y_lo);
        let fs: Vec<f64> = (0..f.len()).filter(|&i| shown(i)).map(|i| f[i]).collect();
        let Some((x_lo, x_hi)) = log_range(fs.iter().copied(), 12.0) else { continue };
        let x = axis("frequency", "Hz", Scale::Log10, x_lo, x_hi);
        let y = axis("response PSD", &format!("{}/Hz", squared(unit)), Scale::Log10, y_lo, y_hi);
        let mut dropped = 0;
        let mut series = Vec::new();
        let mut annotations = Vec::new();
        for (n, (i, g)) in curves.iter().enumerate() {
            let rep = &cr.outputs[*i];
            let sigma = rep.rms.value();
            let nu0 = rep.nu0_hz.value();
            let label = format!(
                "{}: σ = {} {unit}, ν₀⁺ = {}",
                rep.name,
                sigma.map_or_else(|| "n/a".into(), sig3),
                nu0.map_or_else(|| "n/a".into(), |v| format!("{} Hz", sig3(v)))
            );
            let pts: Vec<[f64; 2]> = f.iter().zip(g).map(|(a, b)| [*a, *b]).collect();
            series.push(line(label, palette::series(n), &pts, &x, &y, Dash::Solid, &mut dropped));
            if let Some(s) = sigma {
                annotations.push(
                    Annotation::value(
                        AnnotationKind::Sigma,
                        s,
                        unit,
                        format!("σ {} = {} {unit}", rep.name, sig3(s)),
                    )
                    .repeated_in_legend(),
                );
            }
            if let Some(v) = nu0 {
                annotations.push(
                    Annotation::value(
                        AnnotationKind::Nu0,
                        v,
                        "Hz",
                        format!("ν₀⁺ {} = {} Hz", rep.name, sig3(v)),
                    )
                    .repeated_in_legend(),
                );
            }
        }
        annotations.extend(clipped_note(dropped, &y));
        panels.push(Panel {
            title: String::new(),
            x,
            y,
            series,
            annotations,
            equal_aspect: false,
            colour_bar: None,
        });
    }
    if panels.is_empty() {
        return Err(PlotError::NotApplicable(format!(
            "case \"{}\": the selected outputs have no response",
            cr.name
        )));
    }
    Ok(cx.figure(FigureKind::ResponsePsd, "Response PSD", Some(&cr.name), panels))
}
