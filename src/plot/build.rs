//! Pure figure-building helpers shared by the report layer's builders (`crate::report`):
//! number formatting, axis ranges, line series split for log axes, file-name slugs. They
//! take plain numbers and [`Axis`] values, never a run or an engine.
//!
//! Units follow METHOD §0: frequency f = ω/2π in Hz.

use std::f64::consts::PI;

use super::{Annotation, AnnotationKind, Axis, Dash, Rgb, Scale, Series, SeriesKind, runs_for_axes};

/// f = ω/2π (Hz).
pub fn hz(omega: f64) -> f64 {
    omega / (2.0 * PI)
}

/// Number with 3 significant digits (plain or scientific, whichever reads better).
pub fn sig3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

/// A short number for labels: whole numbers without decimals (`20`, `100`, `180`), others
/// with 3 significant digits and no trailing zeros (`0.5`, `2.25`).
pub fn short(v: f64) -> String {
    if v.is_finite() && v == v.round() && v.abs() < 1e15 {
        return format!("{v:.0}");
    }
    let s = sig3(v);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// An axis over [min, max].
pub fn axis(quantity: &str, unit: &str, scale: Scale, min: f64, max: f64) -> Axis {
    Axis { quantity: quantity.to_string(), unit: unit.to_string(), scale, min, max }
}

/// A log range covering the positive values of `values`: from max(min value, peak/10^decades)
/// to the peak, widened to whole decades.
pub fn log_range(values: impl Iterator<Item = f64>, decades: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if hi <= 0.0 {
        return None;
    }
    let lo = lo.max(hi * 10f64.powf(-decades));
    Some((10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil())))
}

/// A linear range [0 or min, max] with 5 % head room.
pub fn lin_range(values: impl Iterator<Item = f64>, from_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !hi.is_finite() {
        return (0.0, 1.0);
    }
    if from_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
    (if from_zero && lo >= 0.0 { 0.0 } else { lo - 0.05 * span }, hi + 0.05 * span)
}

/// A line series through `points`, split for the axes; counts what could not be shown
/// (outside the x range, or not showable on a log y axis).
pub fn line(
    label: String,
    colour: Rgb,
    points: &[[f64; 2]],
    x: &Axis,
    y: &Axis,
    dash: Dash,
    dropped: &mut usize,
) -> Series {
    let inside: Vec<[f64; 2]> = points
        .iter()
        .copied()
        .filter(|p| p[0] >= x.min - 1e-12 * x.min.abs() && p[0] <= x.max * (1.0 + 1e-12))
        .collect();
    let (runs, d) = runs_for_axes(&inside, x, y);
    *dropped += d + (points.len() - inside.len());
    Series { label, colour, kind: SeriesKind::Line { runs, dash, width: 2 } }
}

/// The note saying how many points a log axis could not show (none when all were shown).
pub fn clipped_note(dropped: usize, y: &Axis) -> Option<Annotation> {
    (dropped > 0).then(|| {
        Annotation::note(
            AnnotationKind::Clipped,
            format!("{dropped} point(s) ≤ {} {} (log axis floor) not drawn", sig3(y.min), y.unit),
        )
    })
}

/// The smallest f at which the cumulative trapezoidal area of `p` over `f` reaches `q` of its
/// total.
pub fn quantile(f: &[f64], p: &[f64], q: f64) -> f64 {
    let total: f64 = f.windows(2).zip(p.windows(2)).map(|(a, b)| 0.5 * (a[1] - a[0]) * (b[0] + b[1])).sum();
    let mut acc = 0.0;
    for i in 1..f.len() {
        acc += 0.5 * (f[i] - f[i - 1]) * (p[i] + p[i - 1]);
        if acc >= q * total {
            return f[i];
        }
    }
    f[f.len() - 1]
}

/// "m" → "m²", "m/s²" → "(m/s²)²", "N·m" → "(N·m)²".
pub fn squared(unit: &str) -> String {
    if unit.chars().all(char::is_alphabetic) { format!("{unit}²") } else { format!("({unit})²") }
}

/// A lower-case file-name slug: letters and digits kept, runs of anything else → '-'.
pub fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    while out.ends_with('-') {
        out.pop();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_and_numbers() {
        assert_eq!(slug("design sea, beam"), "design-sea-beam");
        assert_eq!(slug("m/s2"), "m-s2");
        assert_eq!(sig3(0.012345), "0.0123");
        assert_eq!(sig3(123.45), "123");
        assert_eq!(sig3(1.5), "1.50");
        assert_eq!(sig3(2.5e-7), "2.50e-7");
        assert_eq!(
            (short(100.0), short(180.0), short(0.5), short(2.25)),
            ("100".into(), "180".into(), "0.5".into(), "2.25".into())
        );
    }

    #[test]
    fn quantile_of_a_uniform_density() {
        let f: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
        let p = vec![1.0; f.len()];
        assert!((quantile(&f, &p, 0.5) - 0.5).abs() < 0.011);
    }

    #[test]
    fn log_range_whole_decades_with_floor() {
        let (lo, hi) = log_range([3e-12, 2e-3, 0.0, -1.0, 4.0].into_iter(), 3.0).expect("positive values");
        assert_eq!((lo, hi), (1e-3, 10.0));
    }
}
