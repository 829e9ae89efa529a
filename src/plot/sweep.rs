//! A plain grid of results over two swept parameters (Hs × Tp, Tp × heading, …) for the sweep
//! heat map, and its construction from a project `[[sweep]]` result
//! ([`SweepGrid::from_sweep`]).

use super::PlotError;
use crate::project::sweep::{SweepAxis, SweepResult};
use serde::Serialize;

/// One swept parameter: its name, unit and the values (strictly increasing).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridAxis {
    /// e.g. "Tp", "Hs", "heading".
    pub quantity: String,
    /// e.g. "s", "m", "°".
    pub unit: String,
    pub values: Vec<f64>,
}

/// Results `z[iy][ix]` at (`x.values[ix]`, `y.values[iy]`); NaN where a point has no result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepGrid {
    pub x: GridAxis,
    pub y: GridAxis,
    /// What z is, e.g. "overlap" or "expected maximum lamp displacement".
    pub z_quantity: String,
    /// Its unit, e.g. "%" or "m".
    pub z_unit: String,
    pub z: Vec<Vec<f64>>,
    /// The design point (x, y) to mark, if any.
    pub design: Option<(f64, f64)>,
}

impl SweepGrid {
    /// Checks the shapes: both axes non-empty, finite and strictly increasing, `z` of
    /// `y.values.len()` rows of `x.values.len()` values.
    pub fn check(&self) -> Result<(), PlotError> {
        for a in [&self.x, &self.y] {
            if a.values.is_empty() {
                return Err(PlotError::Invalid(format!("sweep grid: no {} values", a.quantity)));
            }
            if a.values.iter().any(|v| !v.is_finite()) || a.values.windows(2).any(|w| w[1] <= w[0]) {
                return Err(PlotError::Invalid(format!(
                    "sweep grid: {} values must be finite and strictly increasing",
                    a.quantity
                )));
            }
        }
        if self.z.len() != self.y.values.len() {
            return Err(PlotError::Invalid(format!(
                "sweep grid: {} rows of z for {} {} values",
                self.z.len(),
                self.y.values.len(),
                self.y.quantity
            )));
        }
        if let Some((i, r)) = self.z.iter().enumerate().find(|(_, r)| r.len() != self.x.values.len()) {
            return Err(PlotError::Invalid(format!(
                "sweep grid: row {i} of z has {} values for {} {} values",
                r.len(),
                self.x.values.len(),
                self.x.quantity
            )));
        }
        Ok(())
    }
}

/// Quantity and unit of a project sweep axis (`hs_m`, `tp_s`, `heading_deg`) on a figure.
fn axis_of(a: &SweepAxis) -> GridAxis {
    let (quantity, unit) = match a.name {
        "hs_m" => ("significant wave height Hs", "m"),
        "tp_s" => ("peak period Tp", "s"),
        "heading_deg" => ("wave heading", "°"),
        other => (other, ""),
    };
    GridAxis { quantity: quantity.into(), unit: unit.into(), values: a.values.clone() }
}

impl SweepGrid {
    /// One matrix of a project sweep (`values[i][j]` at `sweep.rows.values[i]`,
    /// `sweep.columns.values[j]`, e.g. [`SweepResult::overlap_percent`]) as a grid with the
    /// peak period Tp on the horizontal axis in every kind of sweep: a Tp × heading sweep
    /// (Tp along its rows) is transposed, an Hs × Tp or scatter sweep is not. Cells without
    /// a value (`None`: not applicable, or a scatter cell of probability 0) become NaN; the
    /// sweep's design point (the case's own values) is marked.
    pub fn from_sweep(
        sweep: &SweepResult,
        values: &[Vec<Option<f64>>],
        z_quantity: &str,
        z_unit: &str,
    ) -> Result<Self, PlotError> {
        let (nr, nc) = (sweep.rows.values.len(), sweep.columns.values.len());
        if values.len() != nr || values.iter().any(|r| r.len() != nc) {
            return Err(PlotError::Invalid(format!(
                "sweep \"{}\": {z_quantity} is not a {nr} × {nc} matrix",
                sweep.name
            )));
        }
        let at = |i: usize, j: usize| values[i][j].unwrap_or(f64::NAN);
        let (rows, columns) = (axis_of(&sweep.rows), axis_of(&sweep.columns));
        let (x, y, z, design) = if sweep.rows.name == "tp_s" {
            let z = (0..nc).map(|j| (0..nr).map(|i| at(i, j)).collect()).collect();
            (rows, columns, z, (sweep.design.row_value, sweep.design.column_value))
        } else {
            let z = (0..nr).map(|i| (0..nc).map(|j| at(i, j)).collect()).collect();
            (columns, rows, z, (sweep.design.column_value, sweep.design.row_value))
        };
        // Mark the design point only where the map can show it (inside the cells' span).
        let inside = |a: &GridAxis, v: f64| {
            let e = cell_edges(&a.values);
            e[0] <= v && v <= e[e.len() - 1]
        };
        let design = (inside(&x, design.0) && inside(&y, design.1)).then_some(design);
        let grid = Self { x, y, z_quantity: z_quantity.into(), z_unit: z_unit.into(), z, design };
        grid.check()?;
        Ok(grid)
    }
}

/// Cell edges around increasing centres: midpoints inside, half a spacing outside (one value:
/// ± 5 % of it, or ± 0.5 when it is 0).
pub fn cell_edges(v: &[f64]) -> Vec<f64> {
    if v.len() == 1 {
        let h = if v[0] == 0.0 { 0.5 } else { 0.05 * v[0].abs() };
        return vec![v[0] - h, v[0] + h];
    }
    let n = v.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(v[0] - 0.5 * (v[1] - v[0]));
    for w in v.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tp_heading_sweep(design: (f64, f64)) -> SweepResult {
        use crate::project::sweep::DesignPoint;
        SweepResult {
            name: "s".into(),
            case: "c".into(),
            kind: "tp_heading",
            rows: SweepAxis { name: "tp_s", values: vec![1.0, 2.0, 3.0] },
            columns: SweepAxis { name: "heading_deg", values: vec![90.0, 180.0] },
            design: DesignPoint { row_value: design.0, column_value: design.1, index: None },
            probability: None,
            points: 6,
            overlap_percent: vec![
                vec![Some(1.0), Some(2.0)],
                vec![Some(3.0), None],
                vec![Some(5.0), Some(6.0)],
            ],
            worst_expected_max: Vec::new(),
            expected_max: Vec::new(),
            warnings: Vec::new(),
            deck_kernels: 0,
            convergence_checks: 0,
        }
    }

    #[test]
    fn a_tp_heading_sweep_is_transposed_and_an_off_map_design_not_marked() {
        let sw = tp_heading_sweep((2.0, 180.0));
        let g = SweepGrid::from_sweep(&sw, &sw.overlap_percent, "overlap", "%").expect("grid");
        assert_eq!((g.x.quantity.as_str(), g.y.quantity.as_str()), ("peak period Tp", "wave heading"));
        // z[iy][ix] at (Tp[ix], heading[iy]) = values[ix][iy].
        assert_eq!(g.z[0], vec![1.0, 3.0, 5.0]);
        assert_eq!(g.z[1][0], 2.0);
        assert!(g.z[1][1].is_nan());
        assert_eq!(g.design, Some((2.0, 180.0)));
        // Heading edges run 45°..225°: a following-sea design point is off the map.
        let off = tp_heading_sweep((2.0, 0.0));
        assert_eq!(SweepGrid::from_sweep(&off, &off.overlap_percent, "o", "%").expect("grid").design, None);
        let short = vec![vec![Some(1.0)]];
        let e = SweepGrid::from_sweep(&sw, &short, "overlap", "%").expect_err("shape");
        assert!(e.to_string().contains("not a 3 × 2 matrix"), "{e}");
    }

    #[test]
    fn edges_bracket_centres() {
        assert_eq!(cell_edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(cell_edges(&[10.0]), vec![9.5, 10.5]);
    }

    #[test]
    fn shape_errors_name_the_axis() {
        let ax = |q: &str, v: Vec<f64>| GridAxis { quantity: q.into(), unit: "s".into(), values: v };
        let mut g = SweepGrid {
            x: ax("Tp", vec![1.0, 2.0]),
            y: ax("Hs", vec![1.0]),
            z_quantity: "overlap".into(),
            z_unit: "%".into(),
            z: vec![vec![1.0, 2.0]],
            design: None,
        };
        assert!(g.check().is_ok());
        g.z[0].pop();
        assert!(g.check().expect_err("short row").to_string().contains("row 0"));
        g.x.values = vec![2.0, 1.0];
        assert!(g.check().expect_err("decreasing").to_string().contains("Tp"));
    }
}
