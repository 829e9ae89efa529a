//! Figure 5: the distribution of the largest |y| over a case's duration (Davenport,
//! Vanmarcke and, when run, the seeded Monte Carlo sample of record maxima).

use super::context::{FigureContext, engine_err};
use crate::plot::build::{axis, hz, line, sig3};
use crate::plot::{
    Annotation, AnnotationKind, Bar, Dash, Figure, FigureKind, Panel, PlotError, Scale, Series, SeriesKind,
    palette,
};
use crate::response::extremes::{self, MaxOf};
use crate::response::stats::SpectralStats;
use crate::response::timedomain::{McOutput, MonteCarloOptions, MonteCarloResult};

/// Figure 5: the distribution of the largest |y| of output `output` over the case duration:
/// Davenport's PDF and CDF (P 44–46), Vanmarcke's (bandwidth-corrected) and, when given, the
/// Monte Carlo sample of record maxima (histogram and empirical CDF).
pub fn extremes(
    cx: &FigureContext,
    case: usize,
    output: usize,
    monte_carlo: Option<&McOutput>,
) -> Result<Figure, PlotError> {
    let (cr, _) = cx.psd_case(case, "the extreme-value figure")?;
    let o = cx.output(output)?;
    let rep = &cr.outputs[output];
    let engine = cx.engine(case)?;
    let st = SpectralStats::from_moments(&engine.moments(o).map_err(engine_err)?);
    let mean = engine.mean(o);
    let duration_s = cx.run.artefacts.excitations[case].summary.duration_h.unwrap_or(0.0) * 3600.0;
    let nu0 = st.nu0_hz.value().ok_or_else(|| PlotError::NotApplicable(format!("{}: no ν₀⁺", o.name)))?;
    let max_of = MaxOf::AbsY;
    let n = max_of.crossings(nu0, duration_s);
    let r_mp = extremes::davenport_most_probable(n).map_err(PlotError::NotApplicable)?;
    let (pf, _) = extremes::davenport_peak_factor(n).map_err(PlotError::NotApplicable)?;
    let delta = st.vanmarcke_delta.value();
    let sigma = st.rms;
    let base = mean.abs();
    let unit = o.quantity.unit();
    let y_of = |r: f64| base + sigma * r;

    // Davenport's σ of the peak factor is π/√(6κ) ≈ 0.3–0.5 here: ±2 around the mode holds
    // the distribution (Vanmarcke's sits slightly lower).
    let (r_lo, r_hi) = ((r_mp - 2.0).max(0.0), r_mp + 2.0);
    let mut y_lo = y_of(r_lo);
    let mut y_hi = y_of(r_hi);
    if let Some(mc) = monte_carlo {
        for &m in &mc.maxima {
            y_lo = y_lo.min(m);
            y_hi = y_hi.max(m);
        }
    }
    let m = 400;
    let rs: Vec<f64> = (0..=m).map(|i| r_lo + (r_hi - r_lo) * i as f64 / m as f64).collect();
    let dav_pdf: Vec<[f64; 2]> =
        rs.iter().map(|&r| [y_of(r), extremes::davenport_pdf(r, n) / sigma]).collect();
    let dav_cdf: Vec<[f64; 2]> = rs.iter().map(|&r| [y_of(r), extremes::davenport_cdf(r, n)]).collect();
    // Vanmarcke's PDF: central difference of his CDF (step 1e-4 in r; the CDF is smooth, the
    // truncation error ~h² F''' is far below the line width).
    let h = 1e-4;
    let van = delta.map(|d| {
        let pdf: Vec<[f64; 2]> = rs
            .iter()
            .map(|&r| {
                let p = (extremes::vanmarcke_cdf(r + h, n, d)
                    - extremes::vanmarcke_cdf((r - h).max(0.0), n, d))
                    / (r + h - (r - h).max(0.0));
                [y_of(r), p / sigma]
            })
            .collect();
        let cdf: Vec<[f64; 2]> = rs.iter().map(|&r| [y_of(r), extremes::vanmarcke_cdf(r, n, d)]).collect();
        (d, pdf, cdf)
    });
    let mut hist = None;
    if let Some(mc) = monte_carlo.filter(|mc| mc.maxima.len() >= 2) {
        let k = ((mc.maxima.len() as f64).sqrt().ceil() as usize).clamp(5, 40);
        let (lo, hi) =
            mc.maxima.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let w = ((hi - lo) / k as f64).max(f64::MIN_POSITIVE);
        let mut counts = vec![0usize; k];
        for &v in &mc.maxima {
            counts[(((v - lo) / w) as usize).min(k - 1)] += 1;
        }
        let total = mc.maxima.len() as f64;
        let bars: Vec<Bar> = counts
            .iter()
            .enumerate()
            .map(|(i, &c)| Bar {
                x0: lo + i as f64 * w,
                x1: lo + (i + 1) as f64 * w,
                y0: 0.0,
                y1: c as f64 / (total * w),
            })
            .collect();
        let mut sorted = mc.maxima.clone();
        sorted.sort_by(f64::total_cmp);
        let mut ecdf = Vec::with_capacity(2 * sorted.len());
        for (i, &v) in sorted.iter().enumerate() {
            ecdf.push([v, i as f64 / total]);
            ecdf.push([v, (i + 1) as f64 / total]);
        }
        hist = Some((bars, ecdf, mc.maxima.len(), mc.max_mean));
    }
    let pdf_max = dav_pdf
        .iter()
        .chain(van.iter().flat_map(|(_, p, _)| p))
        .map(|p| p[1])
        .chain(hist.iter().flat_map(|(b, _, _, _)| b.iter().map(|b| b.y1)))
        .fold(0.0, f64::max);
    let x = axis(&format!("largest |y| in {} h", sig3(duration_s / 3600.0)), unit, Scale::Linear, y_lo, y_hi);
    let y_pdf = axis("probability density", &format!("1/{unit}"), Scale::Linear, 0.0, 1.08 * pdf_max);
    let y_cdf = axis("probability of non-exceedance", "", Scale::Linear, 0.0, 1.02);
    let mut dropped = 0;
    let mut pdf_series = Vec::new();
    let mut cdf_series = Vec::new();
    if let Some((bars, ecdf, count, _)) = &hist {
        pdf_series.push(Series {
            label: format!("Monte Carlo ({count} records)"),
            colour: palette::SKY_BLUE,
            kind: SeriesKind::Bars { bars: bars.clone(), opacity: 0.6 },
        });
        cdf_series.push(line(
            format!("Monte Carlo ({count} records)"),
            palette::SKY_BLUE,
            ecdf,
            &x,
            &y_cdf,
            Dash::Solid,
            &mut dropped,
        ));
    }
    pdf_series.push(line("Davenport".into(), palette::BLUE, &dav_pdf, &x, &y_pdf, Dash::Solid, &mut dropped));
    cdf_series.push(line("Davenport".into(), palette::BLUE, &dav_cdf, &x, &y_cdf, Dash::Solid, &mut dropped));
    if let Some((d, pdf, cdf)) = &van {
        let label = format!("Vanmarcke (δ = {d:.3})");
        pdf_series.push(line(
            label.clone(),
            palette::VERMILLION,
            pdf,
            &x,
            &y_pdf,
            Dash::Dashed,
            &mut dropped,
        ));
        cdf_series.push(line(label, palette::VERMILLION, cdf, &x, &y_cdf, Dash::Dashed, &mut dropped));
    }
    let e_max = y_of(pf);
    let mut marks = vec![e_max];
    if let Some((_, _, _, mc_mean)) = &hist {
        marks.push(*mc_mean);
    }
    pdf_series.push(Series {
        label: "E[max] (Davenport)".into(),
        colour: palette::BLACK,
        kind: SeriesKind::VLines { x: vec![e_max], dash: Dash::Dotted },
    });
    let mut annotations = vec![
        Annotation::value(
            AnnotationKind::Sigma,
            sigma,
            unit,
            format!("σ = {} {unit}, |E[y]| = {} {unit}", sig3(sigma), sig3(base)),
        ),
        Annotation::value(
            AnnotationKind::Nu0,
            nu0,
            "Hz",
            format!("ν₀⁺ = {} Hz, n = 2ν₀⁺T = {}", sig3(nu0), sig3(n)),
        ),
        Annotation::value(
            AnnotationKind::Extreme,
            e_max,
            unit,
            format!("E[max |y|] = {} {unit} (peak factor {pf:.3})", sig3(e_max)),
        ),
    ];
    if let Some((_, _, count, mc_mean)) = &hist {
        annotations.push(Annotation::value(
            AnnotationKind::Extreme,
            *mc_mean,
            unit,
            format!("Monte Carlo mean of {count} maxima = {} {unit}", sig3(*mc_mean)),
        ));
    } else {
        annotations.push(Annotation::note(
            AnnotationKind::Note,
            "no Monte Carlo run (deckspec export --monte-carlo N)",
        ));
    }
    let _ = rep;
    let pdf_panel = Panel {
        title: "PDF".into(),
        x: x.clone(),
        y: y_pdf,
        series: pdf_series,
        annotations,
        equal_aspect: false,
        colour_bar: None,
    };
    let cdf_panel = Panel {
        title: "CDF".into(),
        x,
        y: y_cdf,
        series: cdf_series,
        annotations: Vec::new(),
        equal_aspect: false,
        colour_bar: None,
    };
    Ok(cx.figure(
        FigureKind::Extremes,
        format!("Distribution of the largest |{}|", o.name),
        Some(&cr.name),
        vec![pdf_panel, cdf_panel],
    ))
}

/// Monte Carlo time step: 1/([`MC_SAMPLES_PER_PERIOD`] f_max) of the excitation table's top
/// frequency, so a sampled record maximum is within 1 − cos(π/20) ≈ 1.2 % of the true peak.
pub const MC_SAMPLES_PER_PERIOD: f64 = 20.0;

/// The seeded Monte Carlo check (`response::timedomain`) of case `case` for `outputs`:
/// `realisations` records of the case duration, maxima of |y|.
pub fn monte_carlo(
    cx: &FigureContext,
    case: usize,
    outputs: &[usize],
    realisations: usize,
    seed: u64,
) -> Result<MonteCarloResult, PlotError> {
    let (cr, deck) = cx.psd_case(case, "the Monte Carlo check")?;
    let duration_s = cx.run.artefacts.excitations[case].summary.duration_h.unwrap_or(0.0) * 3600.0;
    let f_top = hz(deck.omega[deck.omega.len() - 1]);
    let opts = MonteCarloOptions {
        realisations,
        duration_s,
        max_dt_s: 1.0 / (MC_SAMPLES_PER_PERIOD * f_top),
        seed,
        max_of: MaxOf::AbsY,
        // The policy the case's PSD engine (and so its reported σ) used.
        coverage: cx.engine(case)?.policy,
    };
    crate::response::timedomain::monte_carlo(
        &cx.run.artefacts.basis,
        deck,
        &cx.run.artefacts.xi,
        outputs,
        &opts,
    )
    .map_err(|e| PlotError::Engine(format!("case \"{}\": Monte Carlo: {e}", cr.name)))
}
