//! Number formatting and axis labels, shared by the snapshot (which fixes the axes once) and
//! the screens (which print them). A leaf: it imports nothing from the rest of the workbench.

use ratatui::text::Span;

use crate::response::Stat;

/// A number with about four significant digits, scientific outside 1e-3..1e5.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else if a >= 100.0 {
        format!("{v:.1}")
    } else if a >= 1.0 {
        format!("{v:.3}")
    } else {
        format!("{v:.4}")
    }
}

/// A statistic, or `n/a`.
pub fn stat(s: &Stat) -> String {
    s.value().map_or_else(|| "n/a".into(), num)
}

/// A percentage with one decimal, or `n/a`.
pub fn pct(s: &Stat) -> String {
    s.value().map_or_else(|| "n/a".into(), |v| format!("{v:.1} %"))
}

/// Bounds of a log10 axis around `lo..hi` (log10 values): whole decades, widened downwards
/// so that at most five equal steps of whole decades span them (see [`log_labels`]).
pub fn log_bounds(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.floor(), hi.ceil().max(lo.floor() + 1.0));
    let span = hi - lo;
    let step = (span / 5.0).ceil();
    (hi - step * (span / step).ceil(), hi)
}

/// Labels for a log10 axis. ratatui spreads the labels evenly along the axis, so they sit at
/// lo + k·(hi − lo)/n: on bounds from [`log_bounds`] every label is a whole decade (`1e-3`,
/// `0.01`, `1`, `100`); other bounds get their two ends only.
pub fn log_labels(lo: f64, hi: f64) -> Vec<Span<'static>> {
    let span = hi - lo;
    let whole = (lo - lo.round()).abs() < 1e-9 && (hi - hi.round()).abs() < 1e-9 && span >= 0.5;
    let n = if whole {
        let s = span.round() as i64;
        (1..=5).rev().find(|d| s % d == 0).unwrap_or(1)
    } else {
        1
    };
    (0..=n).map(|k| Span::raw(decade(lo + span * k as f64 / n as f64))).collect()
}

/// 10^x as a label: whole decades as `0.01` … `1000` or `1e-5`; others with four digits.
fn decade(x: f64) -> String {
    if (x - x.round()).abs() < 1e-9 {
        let e = x.round() as i32;
        match e {
            0..=3 => format!("{}", 10i64.pow(e as u32)),
            -2..=-1 => format!("{}", 10f64.powi(e)),
            _ => format!("1e{e}"),
        }
    } else {
        num(10f64.powf(x))
    }
}

/// Three labels for a linear axis.
pub fn lin_labels(lo: f64, hi: f64) -> Vec<Span<'static>> {
    vec![Span::raw(num(lo)), Span::raw(num(0.5 * (lo + hi))), Span::raw(num(hi))]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(lo: f64, hi: f64) -> Vec<String> {
        log_labels(lo, hi).into_iter().map(|s| s.content.into_owned()).collect()
    }

    #[test]
    fn log_labels_are_evenly_spaced_decades() {
        assert_eq!(log_bounds(-1.3, 2.2), (-2.0, 3.0));
        assert_eq!(labels(-2.0, 3.0), ["0.01", "0.1", "1", "10", "100", "1000"]);
        // 13 decades: widened to 15, in five steps of three.
        assert_eq!(log_bounds(-14.5, -2.1), (-17.0, -2.0));
        assert_eq!(labels(-17.0, -2.0), ["1e-17", "1e-14", "1e-11", "1e-8", "1e-5", "0.01"]);
        // Seven decades: widened to eight, four steps of two.
        assert_eq!(log_bounds(0.0, 7.0), (-1.0, 7.0));
        assert_eq!(labels(-1.0, 7.0), ["0.1", "10", "1000", "1e5", "1e7"]);
        assert_eq!(labels(0.1, 0.9), ["1.259", "7.943"]);
    }
}
