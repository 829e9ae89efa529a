//! The long-term figures of issue #23 as plain data and their plot descriptions: the
//! long-term exceedance curve of one output with its return levels marked
//! ([`exceedance_plot`]), the fatigue damage per scatter cell over Hs × Tp with the damage
//! per heading beside it ([`damage_plot`]), and the fatigue utilisation ranking
//! ([`ranking_plot`]). The data ([`ExceedanceCurve`], [`DamageGrid`], [`RankingEntry`]) is
//! built by the report layer (`crate::report::longterm`) from a run's long-term sets; the
//! workbench draws the same data on the terminal.

use super::build::{axis, clipped_note, line, log_range, short, sig3};
use super::sweep::{GridAxis, SweepGrid, sweep_map};
use super::{
    Annotation, AnnotationKind, Bar, Dash, Figure, FigureKind, Marker, Panel, PlotError, Scale, Series,
    SeriesKind, palette,
};
use serde::Serialize;

/// Decades of exceedance probability shown below 1 at most (the curve runs to P ≈ 1e-12).
pub const EXCEEDANCE_DECADES: f64 = 14.0;

/// A return level on the exceedance curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReturnLevel {
    /// Return period (calendar years).
    pub return_period_years: f64,
    /// The level (output units).
    pub value: f64,
    /// The exceedance probability per peak at that level, read off the curve (log-linear
    /// interpolation between its points); `None` when the level lies outside the curve.
    pub probability: Option<f64>,
}

/// The long-term exceedance curve of one output: P(peak > x) per counted peak.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExceedanceCurve {
    /// Output component name.
    pub output: String,
    /// Its SI unit.
    pub unit: String,
    /// (x, P(peak > x)), x increasing.
    pub points: Vec<[f64; 2]>,
    /// The return levels.
    pub levels: Vec<ReturnLevel>,
    /// Years at sea over the design life.
    pub exposure_years: f64,
}

/// The exceedance per peak at `x` on the piecewise log-linear curve through `points` (x
/// increasing, P > 0 where interpolated); `None` outside the curve or across a P ≤ 0.
pub fn probability_at(points: &[[f64; 2]], x: f64) -> Option<f64> {
    let k = points.windows(2).position(|w| w[0][0] <= x && x <= w[1][0])?;
    let ([x0, p0], [x1, p1]) = (points[k], points[k + 1]);
    if x1 <= x0 {
        return (p0 > 0.0).then_some(p0);
    }
    if p0 <= 0.0 || p1 <= 0.0 {
        return None;
    }
    let t = (x - x0) / (x1 - x0);
    Some(10f64.powf(p0.log10() + t * (p1.log10() - p0.log10())))
}

impl ExceedanceCurve {
    /// Checks the curve: at least two points, finite, x increasing, 0 ≤ P ≤ 1.
    pub fn check(&self) -> Result<(), PlotError> {
        if self.points.len() < 2 {
            return Err(PlotError::Invalid(format!("exceedance of {}: fewer than two points", self.output)));
        }
        if self.points.iter().any(|p| !(p[0].is_finite() && p[1].is_finite() && (0.0..=1.0).contains(&p[1])))
        {
            return Err(PlotError::Invalid(format!(
                "exceedance of {}: a point is not finite or its probability is outside 0..1",
                self.output
            )));
        }
        if self.points.windows(2).any(|w| w[1][0] <= w[0][0]) {
            return Err(PlotError::Invalid(format!("exceedance of {}: x does not increase", self.output)));
        }
        Ok(())
    }

    /// The probability range shown (log10 axis): whole decades over the positive
    /// probabilities, at most [`EXCEEDANCE_DECADES`] below the largest.
    pub fn p_range(&self) -> Option<(f64, f64)> {
        log_range(self.points.iter().map(|p| p[1]), EXCEEDANCE_DECADES)
    }

    /// The x range: the curve's.
    pub fn x_range(&self) -> (f64, f64) {
        (self.points[0][0], self.points[self.points.len() - 1][0])
    }
}

/// The return period as printed: `20-year`, `0.5-year`.
pub fn period_label(t: f64) -> String {
    format!("{}-year", short(t))
}

/// Issue #23 (a): the exceedance probability per peak of one output on a log10 axis over the
/// response value, each return level marked by a vertical line at its value and a horizontal
/// line at its probability, labelled with its return period.
pub fn exceedance_plot(
    c: &ExceedanceCurve,
    project: &str,
    case: Option<&str>,
    title: &str,
    date: &str,
) -> Result<Figure, PlotError> {
    c.check()?;
    let Some((p_lo, p_hi)) = c.p_range() else {
        return Err(PlotError::NotApplicable(format!("exceedance of {}: no probability above 0", c.output)));
    };
    let (x_lo, x_hi) = c.x_range();
    let x = axis(&format!("peak of {}", c.output), &c.unit, Scale::Linear, x_lo, x_hi);
    let y = axis("exceedance probability per peak", "", Scale::Log10, p_lo, p_hi.min(1.0).max(p_lo * 10.0));
    let mut dropped = 0;
    let mut series = vec![line(
        "P(peak > x), long-term".into(),
        palette::BLUE,
        &c.points,
        &x,
        &y,
        Dash::Solid,
        &mut dropped,
    )];
    let mut annotations = vec![Annotation::value(
        AnnotationKind::Note,
        c.exposure_years,
        "years",
        format!("{} years at sea over the design life", sig3(c.exposure_years)),
    )];
    for (i, l) in c.levels.iter().enumerate() {
        let colour = palette::series(i + 1);
        let name = period_label(l.return_period_years);
        series.push(Series {
            label: format!("{name} return level {} {}", sig3(l.value), c.unit),
            colour,
            kind: SeriesKind::VLines { x: vec![l.value], dash: Dash::Dashed },
        });
        match l.probability {
            Some(p) if p >= y.min => {
                series.push(Series {
                    label: String::new(),
                    colour,
                    kind: SeriesKind::Line {
                        runs: vec![vec![[x_lo, p], [l.value, p]]],
                        dash: Dash::Dotted,
                        width: 1,
                    },
                });
                series.push(Series {
                    label: String::new(),
                    colour,
                    kind: SeriesKind::Points { points: vec![[l.value, p]], marker: Marker::Circle, size: 5 },
                });
            }
            _ => {}
        }
        let at = l.probability.map_or_else(String::new, |p| format!(" (P = {} per peak)", sig3(p)));
        annotations.push(
            Annotation::value(
                AnnotationKind::Extreme,
                l.value,
                &c.unit,
                format!("{name}: {} {}{at}", sig3(l.value), c.unit),
            )
            .repeated_in_legend(),
        );
    }
    annotations.extend(clipped_note(dropped, &y));
    let panel =
        Panel { title: String::new(), x, y, series, annotations, equal_aspect: false, colour_bar: None };
    Ok(Figure {
        kind: FigureKind::Exceedance,
        title: title.to_string(),
        project: project.to_string(),
        case: case.map(str::to_string),
        date: date.to_string(),
        panels: vec![panel],
    })
}

/// The fatigue damage of one output per cell of a long-term set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamageGrid {
    /// Output component name.
    pub output: String,
    /// The scatter diagram's Hs classes (m), increasing.
    pub hs_m: Vec<f64>,
    /// Its Tp classes (s), increasing.
    pub tp_s: Vec<f64>,
    /// The headings (degrees).
    pub headings_deg: Vec<f64>,
    /// `per_heading[h][i][j]`: the damage at heading h, Hs i, Tp j over the exposure.
    pub per_heading: Vec<Vec<Vec<f64>>>,
    /// The damage method (`dirlik`, …).
    pub method: String,
}

impl DamageGrid {
    /// Checks the shapes: a `hs_m.len()` × `tp_s.len()` matrix per heading.
    pub fn check(&self) -> Result<(), PlotError> {
        if self.hs_m.is_empty() || self.tp_s.is_empty() || self.headings_deg.is_empty() {
            return Err(PlotError::Invalid(format!("damage of {}: no cells", self.output)));
        }
        if self.per_heading.len() != self.headings_deg.len()
            || self
                .per_heading
                .iter()
                .any(|m| m.len() != self.hs_m.len() || m.iter().any(|r| r.len() != self.tp_s.len()))
        {
            return Err(PlotError::Invalid(format!(
                "damage of {}: not {} heading(s) × {} Hs × {} Tp values",
                self.output,
                self.headings_deg.len(),
                self.hs_m.len(),
                self.tp_s.len()
            )));
        }
        Ok(())
    }

    /// The damage per (Hs, Tp) cell at heading `heading`, or summed over the headings.
    pub fn cells(&self, heading: Option<usize>) -> Vec<Vec<f64>> {
        match heading.and_then(|h| self.per_heading.get(h)) {
            Some(m) => m.clone(),
            None => (0..self.hs_m.len())
                .map(|i| {
                    (0..self.tp_s.len()).map(|j| self.per_heading.iter().map(|m| m[i][j]).sum()).collect()
                })
                .collect(),
        }
    }

    /// The damage at each heading (summed over its cells).
    pub fn heading_totals(&self) -> Vec<f64> {
        self.per_heading.iter().map(|m| m.iter().flatten().sum()).collect()
    }

    /// The whole damage.
    pub fn total(&self) -> f64 {
        self.heading_totals().iter().sum()
    }
}

/// `heading 60°`, or `all headings`.
pub fn heading_label(g: &DamageGrid, heading: Option<usize>) -> String {
    match heading.and_then(|h| g.headings_deg.get(h)) {
        Some(d) => format!("heading {}°", short(*d)),
        None => "all headings".into(),
    }
}

/// Issue #23 (b): the damage per cell as a heat map over Tp (x) and Hs (y) at heading
/// `heading` or summed over the headings, with its colour bar; beside it the damage per
/// heading as bars (the selected heading in vermillion).
pub fn damage_plot(
    g: &DamageGrid,
    heading: Option<usize>,
    project: &str,
    case: Option<&str>,
    title: &str,
    date: &str,
) -> Result<Figure, PlotError> {
    g.check()?;
    let grid = SweepGrid {
        x: GridAxis { quantity: "peak period Tp".into(), unit: "s".into(), values: g.tp_s.clone() },
        y: GridAxis {
            quantity: "significant wave height Hs".into(),
            unit: "m".into(),
            values: g.hs_m.clone(),
        },
        z_quantity: format!("damage ({})", g.method),
        z_unit: String::new(),
        z: g.cells(heading),
        design: None,
    };
    let mut fig = sweep_map(&grid, project, case, title, date)?;
    fig.kind = FigureKind::FatigueDamage;
    let here: f64 = grid.z.iter().flatten().sum();
    fig.panels[0].title = format!("per cell, {}", heading_label(g, heading));
    fig.panels[0].annotations.push(Annotation::value(
        AnnotationKind::Note,
        here,
        "",
        format!("damage over these cells {}", sig3(here)),
    ));

    let totals = g.heading_totals();
    let h = &g.headings_deg;
    let gap = h.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
    let half = if gap.is_finite() { 0.35 * gap } else { 10.0 };
    let (lo, hi) = h.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &d| (a.min(d), b.max(d)));
    let top = totals.iter().copied().fold(0.0, f64::max);
    let x = axis("wave heading", "°", Scale::Linear, lo - 2.0 * half, hi + 2.0 * half);
    let y = axis("damage", "", Scale::Linear, 0.0, if top > 0.0 { 1.05 * top } else { 1.0 });
    let bars = |pick: bool| -> Vec<Bar> {
        h.iter()
            .zip(&totals)
            .enumerate()
            .filter(|(k, _)| (heading == Some(*k)) == pick)
            .map(|(_, (&d, &t))| Bar { x0: d - half, x1: d + half, y0: 0.0, y1: t })
            .collect()
    };
    let mut series = vec![Series {
        label: "per heading".into(),
        colour: palette::BLUE,
        kind: SeriesKind::Bars { bars: bars(false), opacity: 0.8 },
    }];
    if heading.is_some() {
        series.push(Series {
            label: heading_label(g, heading),
            colour: palette::VERMILLION,
            kind: SeriesKind::Bars { bars: bars(true), opacity: 0.9 },
        });
    }
    let total = g.total();
    let annotations = vec![Annotation::value(
        AnnotationKind::Note,
        total,
        "",
        format!("damage over all cells {} ({})", sig3(total), g.method),
    )];
    fig.panels.push(Panel {
        title: "per heading".into(),
        x,
        y,
        series,
        annotations,
        equal_aspect: false,
        colour_bar: None,
    });
    Ok(fig)
}

/// One row of the fatigue ranking.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankingEntry {
    /// Output component name.
    pub output: String,
    /// Design fatigue factor × damage over the design life (≥ 1 fails).
    pub utilisation: f64,
}

/// Rows named on the ranking figure.
pub const RANKING_NAMED: usize = 8;

/// Issue #23 (c): the fatigue utilisation DFF × D of each output in ranking order as bars
/// (vermillion where ≥ 1), the allowable level 1 dashed, and the first [`RANKING_NAMED`]
/// outputs named.
pub fn ranking_plot(
    entries: &[RankingEntry],
    project: &str,
    case: Option<&str>,
    title: &str,
    date: &str,
) -> Result<Figure, PlotError> {
    if entries.is_empty() {
        return Err(PlotError::NotApplicable("no output has a fatigue request".into()));
    }
    if let Some(e) = entries.iter().find(|e| !(e.utilisation.is_finite() && e.utilisation >= 0.0)) {
        return Err(PlotError::Invalid(format!("fatigue utilisation of {}: {}", e.output, e.utilisation)));
    }
    let n = entries.len() as f64;
    let top = entries.iter().map(|e| e.utilisation).fold(1.0, f64::max);
    let x = axis("rank", "", Scale::Linear, 0.4, n + 0.6);
    let y = axis("fatigue utilisation DFF × damage", "", Scale::Linear, 0.0, 1.1 * top);
    let bars = |fail: bool| -> Vec<Bar> {
        entries
            .iter()
            .enumerate()
            .filter(|(_, e)| (e.utilisation >= 1.0) == fail)
            .map(|(k, e)| Bar { x0: k as f64 + 0.6, x1: k as f64 + 1.4, y0: 0.0, y1: e.utilisation })
            .collect()
    };
    let mut series = Vec::new();
    let (pass, fail) = (bars(false), bars(true));
    if !pass.is_empty() {
        series.push(Series {
            label: "utilisation < 1".into(),
            colour: palette::BLUE,
            kind: SeriesKind::Bars { bars: pass, opacity: 0.8 },
        });
    }
    if !fail.is_empty() {
        series.push(Series {
            label: "utilisation ≥ 1 (fails)".into(),
            colour: palette::VERMILLION,
            kind: SeriesKind::Bars { bars: fail, opacity: 0.9 },
        });
    }
    series.push(Series {
        label: "allowable (DFF × damage = 1)".into(),
        colour: palette::BLACK,
        kind: SeriesKind::Line { runs: vec![vec![[x.min, 1.0], [x.max, 1.0]]], dash: Dash::Dashed, width: 2 },
    });
    let mut annotations: Vec<Annotation> = entries
        .iter()
        .take(RANKING_NAMED)
        .enumerate()
        .map(|(k, e)| {
            Annotation::value(
                AnnotationKind::Note,
                e.utilisation,
                "",
                format!(
                    "{}. {}: {}{}",
                    k + 1,
                    e.output,
                    sig3(e.utilisation),
                    if e.utilisation >= 1.0 { " (fails)" } else { "" }
                ),
            )
        })
        .collect();
    if entries.len() > RANKING_NAMED {
        annotations.push(Annotation::note(
            AnnotationKind::Note,
            format!("… {} more", entries.len() - RANKING_NAMED),
        ));
    }
    let panel =
        Panel { title: String::new(), x, y, series, annotations, equal_aspect: false, colour_bar: None };
    Ok(Figure {
        kind: FigureKind::FatigueRanking,
        title: title.to_string(),
        project: project.to_string(),
        case: case.map(str::to_string),
        date: date.to_string(),
        panels: vec![panel],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve() -> ExceedanceCurve {
        // P = 10^(−x): log-linear, so the interpolation is exact.
        let points = (0..=10).map(|k| [k as f64, 10f64.powi(-k)]).collect();
        ExceedanceCurve {
            output: "tip uz".into(),
            unit: "m".into(),
            points,
            levels: vec![ReturnLevel { return_period_years: 20.0, value: 6.5, probability: None }],
            exposure_years: 20.0,
        }
    }

    #[test]
    fn probability_is_read_off_the_log_linear_curve() {
        let c = curve();
        // 10^(−6.5) exactly up to the rounding of log10 and powf (1e-12 relative).
        let p = probability_at(&c.points, 6.5).expect("inside");
        assert!((p / 10f64.powf(-6.5) - 1.0).abs() < 1e-12, "{p}");
        assert_eq!(probability_at(&c.points, 11.0), None);
        assert_eq!(probability_at(&[[0.0, 1.0], [1.0, 0.0]], 0.5), None);
    }

    #[test]
    fn exceedance_marks_each_return_level() {
        let mut c = curve();
        c.levels[0].probability = probability_at(&c.points, 6.5);
        let fig = exceedance_plot(&c, "p", Some("sea"), "t", "2026-01-01").expect("figure");
        let panel = &fig.panels[0];
        assert_eq!((panel.y.scale, panel.y.min, panel.y.max), (Scale::Log10, 1e-10, 1.0));
        assert_eq!(panel.x.label(), "peak of tip uz (m)");
        let SeriesKind::VLines { x, .. } = &panel.series[1].kind else { panic!("no vertical marker") };
        assert_eq!(x, &vec![6.5]);
        assert_eq!(panel.series[1].label, "20-year return level 6.50 m");
        let SeriesKind::Line { runs, .. } = &panel.series[2].kind else { panic!("no horizontal marker") };
        assert_eq!(runs[0][1][0], 6.5);
        c.points[3][0] = 1.0;
        assert!(
            exceedance_plot(&c, "p", None, "t", "d")
                .expect_err("x decreasing")
                .to_string()
                .contains("x does not increase")
        );
    }

    fn grid() -> DamageGrid {
        DamageGrid {
            output: "root".into(),
            hs_m: vec![1.0, 3.0],
            tp_s: vec![5.0, 7.0, 9.0],
            headings_deg: vec![60.0, 180.0],
            per_heading: vec![
                vec![vec![1.0, 2.0, 0.0], vec![3.0, 4.0, 5.0]],
                vec![vec![0.5, 0.0, 0.0], vec![0.0, 1.0, 0.0]],
            ],
            method: "dirlik".into(),
        }
    }

    #[test]
    fn damage_sums_over_headings_and_draws_both_panels() {
        let g = grid();
        assert_eq!(g.cells(None), vec![vec![1.5, 2.0, 0.0], vec![3.0, 5.0, 5.0]]);
        assert_eq!(g.cells(Some(1)), g.per_heading[1]);
        assert_eq!(g.heading_totals(), vec![15.0, 1.5]);
        let fig = damage_plot(&g, Some(0), "p", None, "t", "d").expect("figure");
        assert_eq!(fig.kind, FigureKind::FatigueDamage);
        assert_eq!(fig.panels.len(), 2);
        let SeriesKind::Cells { cells } = &fig.panels[0].series[0].kind else { panic!("no cells") };
        assert_eq!(cells.len(), 6);
        assert!(cells.iter().any(|c| c.z == 5.0 && c.x0 < 9.0 && 9.0 < c.x1 && c.y0 < 3.0 && 3.0 < c.y1));
        let SeriesKind::Bars { bars, .. } = &fig.panels[1].series[1].kind else { panic!("selected heading") };
        assert_eq!((bars.len(), bars[0].y1), (1, 15.0));
        let mut bad = g.clone();
        bad.per_heading.pop();
        assert!(
            damage_plot(&bad, None, "p", None, "t", "d")
                .expect_err("shape")
                .to_string()
                .contains("2 heading(s) × 2 Hs × 3 Tp")
        );
    }

    #[test]
    fn ranking_flags_utilisation_of_one_and_more() {
        let e = |o: &str, u| RankingEntry { output: o.into(), utilisation: u };
        let fig =
            ranking_plot(&[e("a", 1.5), e("b", 1.0), e("c", 0.2)], "p", None, "t", "d").expect("figure");
        let p = &fig.panels[0];
        let SeriesKind::Bars { bars, .. } = &p.series[1].kind else { panic!("failing bars") };
        assert_eq!(bars.len(), 2, "1.5 and 1.0 fail");
        assert_eq!(p.annotations[0].text, "1. a: 1.50 (fails)");
        assert_eq!(p.annotations[2].text, "3. c: 0.200");
        assert!(matches!(ranking_plot(&[], "p", None, "t", "d"), Err(PlotError::NotApplicable(_))));
    }
}
