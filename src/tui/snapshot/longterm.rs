//! The Long-term screen's figures: per `[[long_term]]` set, the outputs in ranking order
//! (fatigue outputs by utilisation first, then the others), each output's exceedance curve
//! with its return levels (log10 of the probability, ready for the chart), and each fatigue
//! output's damage per cell as heat-map layers (summed over the headings, then one per
//! heading). Everything comes from the report layer's data ([`crate::report::longterm`]), the
//! data the PNG export draws.

use crate::plot::longterm::{DamageGrid, ExceedanceCurve};
use crate::plot::sweep::GridAxis;
use crate::project::longterm::LongTermResult;
use crate::report::longterm::{FatigueRow, damage_grid, exceedance_curve, fatigue_rows};
use crate::tui::format::log_bounds;
use crate::tui::snapshot::sweep::{AxisView, SweepLayer};

/// One output of a set as the screen shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct LongTermOutput {
    pub name: String,
    pub unit: String,
    /// (return period in years, value).
    pub return_values: Vec<(f64, f64)>,
    /// Its row of the fatigue ranking, when it has a fatigue request.
    pub fatigue: Option<FatigueRow>,
    /// The curve as the report layer gives it.
    pub curve: ExceedanceCurve,
    /// (x, log10 P) of the points with P > 0.
    pub log_points: Vec<(f64, f64)>,
    /// The chart's x bounds and log10 P bounds (whole decades).
    pub x_bounds: (f64, f64),
    pub y_bounds: (f64, f64),
    /// Per return level: its vertical and horizontal marker lines ((x, log10 P) pairs).
    pub markers: Vec<[(f64, f64); 3]>,
    /// Damage per cell (fatigue outputs).
    pub damage: Option<DamageView>,
}

/// The damage heat maps of one fatigue output.
#[derive(Debug, Clone, PartialEq)]
pub struct DamageView {
    pub grid: DamageGrid,
    /// Hs (rows, increasing upwards) and Tp (columns).
    pub rows: AxisView,
    pub columns: AxisView,
    /// Layer 0: summed over the headings; layer 1 + h: heading h.
    pub layers: Vec<SweepLayer>,
    /// Damage per heading.
    pub heading_totals: Vec<f64>,
    pub total: f64,
}

/// One `[[long_term]]` set.
#[derive(Debug, Clone, PartialEq)]
pub struct LongTermView {
    pub name: String,
    pub case: String,
    pub cells: usize,
    pub sea_states: usize,
    pub exposure_years: f64,
    pub design_life_years: f64,
    pub headings_deg: Vec<f64>,
    pub heading_probability: Vec<f64>,
    /// The set's return periods (years), from its first output.
    pub return_periods: Vec<f64>,
    pub outputs: Vec<LongTermOutput>,
    /// Output indices in display order: the fatigue ranking, then the others in set order.
    pub order: Vec<usize>,
    pub warnings: Vec<String>,
}

impl LongTermView {
    /// The view of one set; an output whose curve or damage the report layer refuses is
    /// shown without it.
    pub fn new(lt: &LongTermResult) -> Self {
        let ranking = fatigue_rows(lt);
        let mut order: Vec<usize> = ranking.iter().map(|r| r.output).collect();
        let rest: Vec<usize> = (0..lt.report.outputs.len()).filter(|i| !order.contains(i)).collect();
        order.extend(rest);
        let outputs = lt
            .report
            .outputs
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let curve = exceedance_curve(lt, i).unwrap_or_else(|_| ExceedanceCurve {
                    output: o.name.clone(),
                    unit: o.unit.clone(),
                    points: Vec::new(),
                    levels: Vec::new(),
                    exposure_years: lt.report.exposure_years,
                });
                let log_points: Vec<(f64, f64)> =
                    curve.points.iter().filter(|p| p[1] > 0.0).map(|p| (p[0], p[1].log10())).collect();
                let x_bounds = match (curve.points.first(), curve.points.last()) {
                    (Some(a), Some(b)) if b[0] > a[0] => (a[0], b[0]),
                    _ => (0.0, 1.0),
                };
                let lo = log_points.iter().map(|p| p.1).fold(0.0, f64::min).max(-14.0);
                let y_bounds = log_bounds(lo, 0.0);
                let markers = curve
                    .levels
                    .iter()
                    .map(|l| {
                        let p = l.probability.map_or(y_bounds.0, |p| p.log10().max(y_bounds.0));
                        [(l.value, y_bounds.0), (l.value, p), (x_bounds.0, p)]
                    })
                    .collect();
                LongTermOutput {
                    name: o.name.clone(),
                    unit: o.unit.clone(),
                    return_values: o.return_values.iter().map(|r| (r.return_period_years, r.value)).collect(),
                    fatigue: ranking.iter().find(|r| r.output == i).cloned(),
                    curve,
                    log_points,
                    x_bounds,
                    y_bounds,
                    markers,
                    damage: damage_grid(lt, i).ok().map(DamageView::new),
                }
            })
            .collect();
        LongTermView {
            name: lt.report.name.clone(),
            case: lt.case.clone(),
            cells: lt.report.cells,
            sea_states: lt.sea_states,
            exposure_years: lt.report.exposure_years,
            design_life_years: lt.design_life_years,
            headings_deg: lt.headings_deg.clone(),
            heading_probability: lt.heading_probability.clone(),
            return_periods: lt
                .report
                .outputs
                .first()
                .map(|o| o.return_values.iter().map(|r| r.return_period_years).collect())
                .unwrap_or_default(),
            outputs,
            order,
            warnings: lt.warnings.clone(),
        }
    }

    /// The output shown in display row `row`.
    pub fn output_at(&self, row: usize) -> Option<&LongTermOutput> {
        self.order.get(row).and_then(|&i| self.outputs.get(i))
    }
}

impl DamageView {
    fn new(grid: DamageGrid) -> Self {
        let axis =
            |q: &str, u: &str, v: &[f64]| GridAxis { quantity: q.into(), unit: u.into(), values: v.to_vec() };
        let rows = AxisView::of_grid("Hs", &axis("significant wave height Hs", "m", &grid.hs_m));
        let columns = AxisView::of_grid("Tp", &axis("peak period Tp", "s", &grid.tp_s));
        let wrap = |m: Vec<Vec<f64>>| -> Vec<Vec<Option<f64>>> {
            m.into_iter().map(|r| r.into_iter().map(Some).collect()).collect()
        };
        let mut layers = vec![SweepLayer::new("damage".into(), "", &wrap(grid.cells(None)))];
        for h in 0..grid.headings_deg.len() {
            layers.push(SweepLayer::new("damage".into(), "", &wrap(grid.cells(Some(h)))));
        }
        let heading_totals = grid.heading_totals();
        let total = grid.total();
        DamageView { grid, rows, columns, layers, heading_totals, total }
    }

    /// The layer of heading `heading` (`None`: summed).
    pub fn layer(&self, heading: Option<usize>) -> &SweepLayer {
        heading.and_then(|h| self.layers.get(h + 1)).unwrap_or(&self.layers[0])
    }
}
