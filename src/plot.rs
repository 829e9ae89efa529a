//! Backend-neutral plot descriptions: what a figure shows, as plain data, already computed.
//!
//! A [`Figure`] is built once (on a worker thread) by a figure builder of the report layer
//! (`crate::report`) from a run's results; the PNG/SVG exporter (`src/export/`, plotters) and
//! the TUI (ratatui) both only *draw* it, so a report figure and its screen never disagree.
//! This module is pure data and drawing helpers: it refers to no drawing library, no project
//! and no response engine.
//!
//! Conventions (METHOD §0): frequencies on axes in Hz, densities one-sided per Hz, SI units
//! named on every axis. Data is in axis units (not pixels); an axis says whether it is
//! linear or log₁₀. Values a log axis cannot show (≤ 0, or below the axis floor) are never
//! silently dropped: the builder breaks the line there and adds a [`Annotation`] of kind
//! [`AnnotationKind::Clipped`] saying how many points were not drawn and why.

pub mod build;
pub mod longterm;
pub mod sweep;

pub use sweep::SweepGrid;

use serde::Serialize;

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// The Okabe–Ito colour-blind-safe palette (Okabe & Ito 2008), in the order series use it.
pub mod palette {
    use super::Rgb;
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    pub const ORANGE: Rgb = Rgb(230, 159, 0);
    pub const SKY_BLUE: Rgb = Rgb(86, 180, 233);
    pub const BLUISH_GREEN: Rgb = Rgb(0, 158, 115);
    pub const YELLOW: Rgb = Rgb(240, 228, 66);
    pub const BLUE: Rgb = Rgb(0, 114, 178);
    pub const VERMILLION: Rgb = Rgb(213, 94, 0);
    pub const REDDISH_PURPLE: Rgb = Rgb(204, 121, 167);
    /// Undeformed structure, grid lines, notes.
    pub const GREY: Rgb = Rgb(150, 150, 150);
    /// Series colours in order (yellow last: weak on white).
    pub const SERIES: [Rgb; 7] = [BLUE, VERMILLION, BLUISH_GREEN, REDDISH_PURPLE, ORANGE, SKY_BLUE, BLACK];

    /// Colour of series number `i` (cycles).
    pub fn series(i: usize) -> Rgb {
        SERIES[i % SERIES.len()]
    }
}

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    Linear,
    /// Base-10 logarithmic; the range is strictly positive.
    Log10,
}

/// One axis: what it shows, in which unit, on which scale, over which range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Quantity, e.g. "frequency", "acceleration PSD", "effective mass".
    pub quantity: String,
    /// SI unit as printed, e.g. "Hz", "(m/s²)²/Hz", "%", "m"; empty for dimensionless.
    pub unit: String,
    pub scale: Scale,
    /// Shown range (min < max; both > 0 on a log axis).
    pub min: f64,
    pub max: f64,
}

impl Axis {
    /// The label as printed: "quantity (unit)", or the quantity alone without a unit.
    pub fn label(&self) -> String {
        if self.unit.is_empty() {
            self.quantity.clone()
        } else {
            format!("{} ({})", self.quantity, self.unit)
        }
    }

    /// Fraction 0..1 of the way from `min` to `max` of value `v` on this axis' scale (the
    /// pixel mapping both backends use; values outside give < 0 or > 1).
    pub fn fraction(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.min) / (self.max - self.min),
            Scale::Log10 => (v.log10() - self.min.log10()) / (self.max.log10() - self.min.log10()),
        }
    }
}

/// Line pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
}

/// An axis-aligned rectangle in data units (a bar or a histogram bin).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bar {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

/// One heat-map cell with its colour already mapped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cell {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    /// The value (in the colour bar's unit); NaN for "no result" (drawn hatched/grey).
    pub z: f64,
    pub colour: Rgb,
}

/// Marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Marker {
    Circle,
    Cross,
    /// A large ring: the marked design point of a sweep.
    Ring,
}

/// What a series draws.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SeriesKind {
    /// A polyline in one or more unbroken runs (a run ends where a log axis could not show a
    /// point).
    Line { runs: Vec<Vec<[f64; 2]>>, dash: Dash, width: u32 },
    /// The area between `lower` and `upper` over `x` (same lengths), filled with the series
    /// colour at `opacity` (0..1).
    Band { x: Vec<f64>, lower: Vec<f64>, upper: Vec<f64>, opacity: f64 },
    /// Filled rectangles (bar charts, histograms).
    Bars { bars: Vec<Bar>, opacity: f64 },
    /// Heat-map cells.
    Cells { cells: Vec<Cell> },
    /// Unconnected line segments (wireframes), each `[[x0, y0], [x1, y1]]`.
    Segments { segments: Vec<[[f64; 2]; 2]>, dash: Dash, width: u32 },
    /// Vertical lines across the panel at these x (mode frequencies, expected maximum).
    VLines { x: Vec<f64>, dash: Dash },
    /// Point markers.
    Points { points: Vec<[f64; 2]>, marker: Marker, size: u32 },
}

/// A series: drawn data with its legend label and colour.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Legend text; empty: not in the legend.
    pub label: String,
    pub colour: Rgb,
    pub kind: SeriesKind,
}

/// What an annotation reports (so a screen can pick, style or abbreviate them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AnnotationKind {
    /// Overlap of structure and excitation densities (%).
    Overlap,
    /// σ of a response or RMS of an excitation (in its unit).
    Sigma,
    /// Zero up-crossing rate ν₀⁺ (Hz).
    Nu0,
    /// Expected maximum or peak factor.
    Extreme,
    /// Points a log axis could not show, or values outside the shown range.
    Clipped,
    /// Anything else worth saying on the figure (view, scale factor, "not applicable").
    Note,
}

/// A line of text on a panel (drawn in a box at the panel's top right, in order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Annotation {
    pub kind: AnnotationKind,
    /// The number it reports, in `unit`, when it reports one.
    pub value: Option<f64>,
    pub unit: String,
    /// The full text, ready to print (e.g. "overlap 3.1 %", "σ = 0.012 m, ν₀⁺ = 1.71 Hz").
    pub text: String,
    /// A series label already says this (the PNG then leaves it out; a screen may too).
    pub in_legend: bool,
}

impl Annotation {
    /// A note without a value.
    pub fn note(kind: AnnotationKind, text: impl Into<String>) -> Self {
        Self { kind, value: None, unit: String::new(), text: text.into(), in_legend: false }
    }

    /// An annotation reporting `value` in `unit`.
    pub fn value(kind: AnnotationKind, value: f64, unit: &str, text: impl Into<String>) -> Self {
        Self { kind, value: Some(value), unit: unit.to_string(), text: text.into(), in_legend: false }
    }

    /// Marks the annotation as repeating a series label.
    #[must_use]
    pub fn repeated_in_legend(mut self) -> Self {
        self.in_legend = true;
        self
    }
}

/// A colour bar (heat maps): the value range and the colour ramp, low to high.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColourBar {
    pub quantity: String,
    pub unit: String,
    pub min: f64,
    pub max: f64,
    /// Evenly spaced colours from `min` to `max`.
    pub ramp: Vec<Rgb>,
}

/// One plotting area with its axes and series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Panel {
    /// Panel heading (may be empty).
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    /// Drawn in order (first underneath).
    pub series: Vec<Series>,
    pub annotations: Vec<Annotation>,
    /// Keep one data unit the same length on x and y (wireframes).
    pub equal_aspect: bool,
    pub colour_bar: Option<ColourBar>,
}

/// The seven figure kinds of issue 8 and the three long-term figures of issue #23.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureKind {
    /// Excitation vs structure density, common area shaded (linear or log frequency axis).
    Overlap,
    /// Deck acceleration PSD per direction (log–log).
    DeckPsd,
    /// Response PSD of selected outputs (log–log).
    ResponsePsd,
    /// Effective-mass fractions per mode and direction, with the cumulative line.
    ModalMass,
    /// Extreme-value distribution of one output.
    Extremes,
    /// Heat map over a sweep grid.
    SweepMap,
    /// Undeformed and deformed wireframe of one mode.
    ModeShape,
    /// Long-term exceedance probability per peak of one output, return levels marked.
    Exceedance,
    /// Fatigue damage per scatter cell (heat map) and per heading (bars).
    FatigueDamage,
    /// Fatigue utilisation DFF × damage of the outputs, ranked.
    FatigueRanking,
}

impl FigureKind {
    /// Short file-name stem.
    pub fn stem(self) -> &'static str {
        match self {
            FigureKind::Overlap => "overlap",
            FigureKind::DeckPsd => "deck-psd",
            FigureKind::ResponsePsd => "response-psd",
            FigureKind::ModalMass => "modal-mass",
            FigureKind::Extremes => "extremes",
            FigureKind::SweepMap => "sweep",
            FigureKind::ModeShape => "mode-shape",
            FigureKind::Exceedance => "exceedance",
            FigureKind::FatigueDamage => "damage",
            FigureKind::FatigueRanking => "fatigue-ranking",
        }
    }
}

/// A complete figure: a title block and one or more panels (laid out side by side).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    pub kind: FigureKind,
    /// Main title, e.g. "Overlap of structure and excitation densities".
    pub title: String,
    /// Project name.
    pub project: String,
    /// Case name, when the figure is about one case.
    pub case: Option<String>,
    /// Date of the figure (YYYY-MM-DD, UTC).
    pub date: String,
    pub panels: Vec<Panel>,
}

impl Figure {
    /// The subtitle line: "project · case · date".
    pub fn subtitle(&self) -> String {
        let mut s = self.project.clone();
        if let Some(c) = &self.case {
            s.push_str(" · ");
            s.push_str(c);
        }
        s.push_str(" · ");
        s.push_str(&self.date);
        s
    }
}

/// Why a figure could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The figure does not apply (e.g. a deck PSD figure for a response-spectrum case).
    #[error("not applicable: {0}")]
    NotApplicable(String),
    /// A bad request (case, output or mode index out of range, bad grid).
    #[error("{0}")]
    Invalid(String),
    /// The response engine refused the data.
    #[error("{0}")]
    Engine(String),
}

/// Today's date (UTC) as YYYY-MM-DD, from the system clock (civil-from-days, H. Hinnant's
/// algorithm; no time-zone database needed).
pub fn today_utc() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    date_from_unix_days((secs / 86_400) as i64)
}

/// The civil date (YYYY-MM-DD) of day `z` since 1970-01-01.
pub fn date_from_unix_days(z: i64) -> String {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// Splits points into runs a log axis can show: points with a non-finite coordinate, or one
/// ≤ 0 (log axis) or below `floor` on y, end a run. Returns the runs and how many points
/// were left out.
pub fn runs_for_axes(points: &[[f64; 2]], x: &Axis, y: &Axis) -> (Vec<Vec<[f64; 2]>>, usize) {
    let ok = |v: f64, a: &Axis| {
        v.is_finite() && (a.scale == Scale::Linear || (v > 0.0 && v >= a.min * (1.0 - 1e-12)))
    };
    let mut runs = Vec::new();
    let mut cur: Vec<[f64; 2]> = Vec::new();
    let mut dropped = 0;
    for p in points {
        if ok(p[0], x) && ok(p[1], y) {
            cur.push(*p);
        } else {
            dropped += 1;
            if !cur.is_empty() {
                runs.push(std::mem::take(&mut cur));
            }
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    (runs, dropped)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates() {
        assert_eq!(date_from_unix_days(0), "1970-01-01");
        // 2000-03-01 is day 11017; 2024-02-29 is day 19782 (leap day).
        assert_eq!(date_from_unix_days(11_017), "2000-03-01");
        assert_eq!(date_from_unix_days(19_782), "2024-02-29");
        assert_eq!(date_from_unix_days(-1), "1969-12-31");
    }

    #[test]
    fn log_runs_break_at_non_positive_values() {
        let ax = |scale, min| Axis { quantity: "q".into(), unit: String::new(), scale, min, max: 10.0 };
        let pts = [[1.0, 1.0], [2.0, 0.0], [3.0, 2.0], [4.0, 3.0], [5.0, -1.0], [6.0, 1e-9]];
        let (runs, dropped) = runs_for_axes(&pts, &ax(Scale::Linear, 0.1), &ax(Scale::Log10, 1e-3));
        assert_eq!(dropped, 3);
        assert_eq!(runs, vec![vec![[1.0, 1.0]], vec![[3.0, 2.0], [4.0, 3.0]]]);
        let (runs, dropped) = runs_for_axes(&pts, &ax(Scale::Linear, 0.1), &ax(Scale::Linear, -2.0));
        assert_eq!((runs.len(), dropped), (1, 0));
    }

    #[test]
    fn axis_fraction_log_and_linear() {
        let a = Axis { quantity: "f".into(), unit: "Hz".into(), scale: Scale::Log10, min: 0.1, max: 10.0 };
        assert!((a.fraction(1.0) - 0.5).abs() < 1e-12);
        assert_eq!(a.label(), "f (Hz)");
        let b = Axis { scale: Scale::Linear, ..a };
        assert!((b.fraction(5.05) - 0.5).abs() < 1e-12);
    }
}
