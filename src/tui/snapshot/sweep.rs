//! The Sweep screen's figures: each `[[sweep]]` result as heat-map layers (overlap %, and the
//! worst expected maximum per `[[output]]` and unit), each cell's value, shade level and text
//! fixed once here so that drawing only places them.

use crate::plot::SweepGrid;
use crate::plot::sweep::GridAxis;
use crate::project::sweep::{DesignPoint, SweepAxis, SweepResult};
use crate::tui::format::num;

/// Shade levels of the heat map (the legend's rows).
pub const SWEEP_LEVELS: usize = 5;

/// One axis of a sweep as shown.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisView {
    /// `Hs`, `Tp`, `heading`.
    pub label: &'static str,
    /// `m`, `s`, `°`.
    pub unit: &'static str,
    /// The quantity for figure axes (`significant wave height Hs`, …).
    pub quantity: &'static str,
    pub values: Vec<f64>,
    /// Tick labels (one per value, without the unit).
    pub ticks: Vec<String>,
}

impl AxisView {
    fn new(a: &SweepAxis) -> Self {
        let (label, unit, quantity) = match a.name {
            "hs_m" => ("Hs", "m", "significant wave height Hs"),
            "tp_s" => ("Tp", "s", "peak period Tp"),
            "heading_deg" => ("heading", "°", "wave heading"),
            _ => ("value", "", "value"),
        };
        AxisView {
            label,
            unit,
            quantity,
            values: a.values.clone(),
            ticks: a.values.iter().map(|&v| tick(v)).collect(),
        }
    }

    /// The axis `label` of a plot grid axis (`Hs`, `Tp`: the unit and quantity as given).
    pub(crate) fn of_grid(label: &'static str, a: &GridAxis) -> Self {
        let (unit, quantity) = match label {
            "Hs" => ("m", "significant wave height Hs"),
            "Tp" => ("s", "peak period Tp"),
            _ => ("", "value"),
        };
        AxisView {
            label,
            unit,
            quantity,
            values: a.values.clone(),
            ticks: a.values.iter().map(|&v| tick(v)).collect(),
        }
    }

    /// `Hs 3.0 m`, `heading 90°`.
    pub fn show(&self, v: f64) -> String {
        if self.unit == "°" {
            format!("{} {}°", self.label, tick(v))
        } else {
            format!("{} {} {}", self.label, tick(v), self.unit)
        }
    }
}

/// Short axis values: `3`, `2.5`, `0.25`.
fn tick(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// One quantity over a sweep, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepLayer {
    /// `overlap`, `E[max] lamp displacement`.
    pub name: String,
    /// `%`, `m`, `N`, …
    pub unit: String,
    /// `values[i][j]` at row i, column j (as in [`SweepResult`]); `None`: no result.
    pub values: Vec<Vec<Option<f64>>>,
    /// Shade level (0 ..= [`SWEEP_LEVELS`] − 1) of each cell.
    pub level: Vec<Vec<Option<u8>>>,
    /// Each cell's value as shown in the cell (`—` without a result).
    pub text: Vec<Vec<String>>,
    /// Smallest and largest value over the cells with a result.
    pub range: Option<(f64, f64)>,
    /// The cell of the largest value.
    pub max_at: Option<[usize; 2]>,
    /// Lower bound of each level (level k covers `bounds[k] ..= bounds[k + 1]`).
    pub bounds: Vec<f64>,
}

impl SweepLayer {
    pub(crate) fn new(name: String, unit: &str, values: &[Vec<Option<f64>>]) -> Self {
        let mut range: Option<(f64, f64)> = None;
        let mut max_at = None;
        for (i, row) in values.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let Some(v) = v.filter(|v| v.is_finite()) else { continue };
                if range.is_none_or(|r| v > r.1) {
                    max_at = Some([i, j]);
                }
                range = Some(range.map_or((v, v), |(a, b)| (a.min(v), b.max(v))));
            }
        }
        let n = SWEEP_LEVELS;
        let (lo, hi) = range.unwrap_or((0.0, 1.0));
        let span = hi - lo;
        let level_of = |v: f64| -> u8 {
            if span <= 0.0 {
                // One value everywhere: the middle shade.
                return (n / 2) as u8;
            }
            (((v - lo) / span * n as f64).floor() as usize).min(n - 1) as u8
        };
        let level = values
            .iter()
            .map(|row| row.iter().map(|v| v.filter(|v| v.is_finite()).map(level_of)).collect())
            .collect();
        let text = values
            .iter()
            .map(|row| {
                row.iter().map(|v| v.filter(|v| v.is_finite()).map_or_else(|| "—".into(), num)).collect()
            })
            .collect();
        let bounds = (0..=n).map(|k| lo + span * k as f64 / n as f64).collect();
        SweepLayer {
            name,
            unit: unit.to_string(),
            values: values.to_vec(),
            level,
            text,
            range,
            max_at,
            bounds,
        }
    }

    /// The value of a cell.
    pub fn at(&self, cell: [usize; 2]) -> Option<f64> {
        self.values.get(cell[0]).and_then(|r| r.get(cell[1])).copied().flatten()
    }

    /// `overlap [%]`.
    pub fn title(&self) -> String {
        format!("{} [{}]", self.name, self.unit)
    }
}

/// One `[[sweep]]` as the Sweep screen shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepView {
    pub name: String,
    /// The swept case.
    pub case: String,
    /// `hs_tp`, `tp_heading`, `scatter`.
    pub kind: &'static str,
    /// The map's vertical axis (`SweepResult::rows`, increasing upwards).
    pub rows: AxisView,
    /// The map's horizontal axis (`SweepResult::columns`).
    pub columns: AxisView,
    /// The design sea state: the case's own values (and its cell when on the grid).
    pub design: DesignPoint,
    /// Scatter-diagram cell probabilities.
    pub probability: Option<Vec<Vec<f64>>>,
    /// Sea states run.
    pub points: usize,
    /// Overlap first, then the worst expected maximum per `[[output]]` and unit.
    pub layers: Vec<SweepLayer>,
    pub warnings: Vec<String>,
}

/// The heat-map layers of a sweep result: overlap %, then the worst expected maximum per
/// `[[output]]` and unit (shared by the screen and the PNG export).
pub fn layers(r: &SweepResult) -> Vec<SweepLayer> {
    let mut v = vec![SweepLayer::new("overlap".into(), "%", &r.overlap_percent)];
    v.extend(
        r.worst_expected_max
            .iter()
            .map(|m| SweepLayer::new(format!("E[max] {}", m.name), &m.unit, &m.values)),
    );
    v
}

impl SweepView {
    /// The view of one sweep result.
    pub fn new(r: &SweepResult) -> Self {
        SweepView {
            name: r.name.clone(),
            case: r.case.clone(),
            kind: r.kind,
            rows: AxisView::new(&r.rows),
            columns: AxisView::new(&r.columns),
            design: r.design,
            probability: r.probability.clone(),
            points: r.points,
            layers: layers(r),
            warnings: r.warnings.clone(),
        }
    }

    /// The cell shown first: the design cell when on the grid, else the first cell.
    pub fn home(&self) -> [usize; 2] {
        self.design.index.unwrap_or([0, 0])
    }

    /// The layer `layer` as a plot grid (x = columns, y = rows; NaN without a result) for the
    /// PNG heat map.
    pub fn grid(&self, layer: usize) -> Option<SweepGrid> {
        let l = self.layers.get(layer)?;
        let axis = |a: &AxisView| GridAxis {
            quantity: a.quantity.into(),
            unit: a.unit.into(),
            values: a.values.clone(),
        };
        Some(SweepGrid {
            x: axis(&self.columns),
            y: axis(&self.rows),
            // `E[max]` (the output is in the figure's title): the colour bar's label stays short.
            z_quantity: l.name.split(' ').next().unwrap_or("value").to_string(),
            z_unit: l.unit.clone(),
            z: l.values.iter().map(|r| r.iter().map(|v| v.unwrap_or(f64::NAN)).collect()).collect(),
            design: Some((self.design.column_value, self.design.row_value)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_split_the_range_in_equal_parts() {
        let l = SweepLayer::new(
            "overlap".into(),
            "%",
            &[vec![Some(0.0), Some(1.0), None], vec![Some(4.9), Some(5.0), Some(2.5)]],
        );
        assert_eq!(l.range, Some((0.0, 5.0)));
        assert_eq!(l.max_at, Some([1, 1]));
        // Width 1 per level: 0 → 0, 1 → 1, 2.5 → 2, 4.9 → 4, 5 (the top) → 4.
        assert_eq!(l.level, vec![vec![Some(0), Some(1), None], vec![Some(4), Some(4), Some(2)]]);
        assert_eq!(l.bounds, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(l.text[0][2], "—");
        let flat = SweepLayer::new("x".into(), "m", &[vec![Some(2.0), Some(2.0)]]);
        assert_eq!(flat.level, vec![vec![Some(2), Some(2)]]);
        let none = SweepLayer::new("x".into(), "m", &[vec![None]]);
        assert_eq!((none.range, none.max_at), (None, None));
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(3.0), "3");
        assert_eq!(tick(2.5), "2.5");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(-0.0), "0");
    }
}
