//! Long-term extremes and fatigue through the API the pipeline calls: a single cell reduces
//! to the short-term distribution exactly, scatter × heading cell sets, the fatigue sums
//! (Miner, life, equivalent range, per-cell shares), every error message, and the JSON
//! report with its fixed field names (round trip).

use deckspec::excitation::sea_state::ScatterDiagram;
use deckspec::response::extremes::MaxOf;
use deckspec::response::fatigue::damage::{DamageMethod, ZhaoBakerVariant, damage_rates};
use deckspec::response::fatigue::sn::{Environment, SnCurve};
use deckspec::response::fatigue::{FatigueSpec, fatigue_over_cells};
use deckspec::response::longterm::report::{
    FatigueInput, LongTermSetReport, OutputInput, evaluate_output, evaluate_set,
};
use deckspec::response::longterm::{
    Cell, CellSet, Exposure, HeadingDistribution, LongTermDistribution, LongTermOptions, SECONDS_PER_YEAR,
};
use deckspec::response::peaks::{PeakDistribution, PeakModel};
use deckspec::response::stats::Moments;
use std::f64::consts::PI;

const SCATTER: &str = include_str!("../../assets/examples/scatter.csv");

fn moments(sigma: f64, nu0_hz: f64, alpha1: f64, alpha2: f64) -> Moments {
    let m0 = sigma * sigma;
    let m2 = m0 * (2.0 * PI * nu0_hz).powi(2);
    Moments { m0, m1: alpha1 * (m0 * m2).sqrt(), m2, m4: (m2 / alpha2).powi(2) / m0 }
}

fn one_cell() -> CellSet {
    CellSet::new(vec![Cell { hs_m: 3.0, tp_s: 9.0, heading_deg: 180.0, probability: 1.0 }]).expect("valid")
}

/// One cell: F_LT is F_1 exactly (the weight is 1: the same numbers bit for bit), and the return value is the short-term
/// level with P = 1/N: for Rayleigh with zero mean, x_N = σ√(2 ln N) (to 1e-12 relative:
/// the root finder's tolerance), N = ν₀⁺ T_R (fraction 0.6).
#[test]
fn single_cell_reduces_to_the_short_term_distribution() {
    let cells = one_cell();
    let m = moments(20e6, 0.2, 0.9, 0.7);
    for model in [PeakModel::Rice, PeakModel::Rayleigh] {
        for max_of in [MaxOf::Y, MaxOf::AbsY] {
            let lt = LongTermDistribution::new(&cells, &[m], Some(&[3e6]), model, max_of).expect("valid");
            let st = PeakDistribution::new(&m, 3e6, model, max_of).expect("valid");
            for k in -20..=120 {
                let x = k as f64 * 1e6;
                assert_eq!(lt.exceedance(x), st.exceedance_density(x).0, "{model:?} {max_of:?} x = {x}");
                // the unfused formula divides by σ where the fused one multiplies by 1/σ: η
                // differs in the last bit, e^{−η²/2} by η²·ulp (< 1e-12 here)
                let q = st.exceedance(x);
                assert!(
                    q < 1e-300 || (lt.exceedance(x) / q - 1.0).abs() < 1e-12,
                    "{x}: {} vs {q}",
                    lt.exceedance(x)
                );
            }
            assert_eq!(lt.peak_rate_hz, st.rate_hz);
        }
    }
    let lt = LongTermDistribution::new(&cells, &[m], None, PeakModel::Rayleigh, MaxOf::Y).expect("valid");
    let exposure = Exposure { design_life_years: 25.0, operational_fraction: 0.6 };
    for years in [1.0, 20.0, 100.0] {
        let n = 0.2 * years * 0.6 * SECONDS_PER_YEAR;
        let x = lt.return_value(years, &exposure).expect("return value");
        let closed = 20e6 * (2.0 * n.ln()).sqrt();
        assert!((x / closed - 1.0).abs() < 1e-12, "{years} years: {x} vs {closed}");
    }
    // Rice: the level has exceedance 1/N per peak, N at the peak rate
    let lt = LongTermDistribution::new(&cells, &[m], None, PeakModel::Rice, MaxOf::Y).expect("valid");
    let x = lt.return_value(20.0, &exposure).expect("return value");
    let n = lt.peaks_in_years(20.0 * 0.6);
    assert!((lt.exceedance(x) * n - 1.0).abs() < 1e-9);
    let mpm = lt.most_probable_maxima(1, 3.0 * 3600.0);
    assert!(mpm[0].expect("mode") > 3.0 * 20e6);
}

/// The example scatter diagram × 8 headings: 200 cells of which 182 carry probability
/// (zeros kept for the heat map), heading-major layout, probabilities summing to 1, a
/// warning when the heading probabilities do not, and the per-cell rows per heading.
#[test]
fn scatter_times_headings() {
    let scatter = ScatterDiagram::parse("scatter.csv", SCATTER).expect("example parses");
    let headings: Vec<f64> = (0..8).map(|k| 45.0 * k as f64).collect();
    let set =
        CellSet::from_scatter(&scatter, &HeadingDistribution::uniform(headings.clone())).expect("valid");
    assert_eq!(set.len(), 8 * 25);
    assert!(set.warnings.is_empty());
    let sum: f64 = set.cells.iter().map(|c| c.probability).sum();
    assert!((sum - 1.0).abs() < 1e-14);
    assert_eq!((set.cells[25].heading_deg, set.cells[25].hs_m, set.cells[25].tp_s), (45.0, 1.0, 5.0));
    assert_eq!((set.cells[26].hs_m, set.cells[26].tp_s), (1.0, 7.0));
    let rows = set.by_heading(&(0..200).map(f64::from).collect::<Vec<_>>());
    assert_eq!((rows.len(), rows[1][0]), (8, 25.0));
    let weighted =
        HeadingDistribution { headings_deg: vec![0.0, 90.0, 180.0], probability: vec![0.2, 0.2, 0.5] };
    let set = CellSet::from_scatter(&scatter, &weighted).expect("valid");
    assert_eq!(set.warnings, vec!["the heading probabilities sum to 0.9, not 1: normalised".to_string()]);
    let err = |h: HeadingDistribution| CellSet::from_scatter(&scatter, &h).unwrap_err().to_string();
    assert_eq!(
        err(HeadingDistribution { headings_deg: vec![0.0, 90.0], probability: vec![0.0, 0.0] }),
        "probabilities: the heading probabilities sum to zero"
    );
    assert_eq!(
        err(HeadingDistribution { headings_deg: vec![0.0, 0.0], probability: vec![0.5, 0.5] }),
        "probabilities: heading 0° is listed twice"
    );
    assert_eq!(
        err(HeadingDistribution { headings_deg: vec![0.0, 90.0], probability: vec![1.0] }),
        "probabilities: 1 heading probabilities for 2 headings"
    );
    assert_eq!(
        err(HeadingDistribution { headings_deg: vec![0.0], probability: vec![-1.0] }),
        "probabilities: heading 0°: probability -1 must be finite and ≥ 0"
    );
    assert_eq!(err(HeadingDistribution::uniform(vec![])), "probabilities: no headings given");
}

fn three_cells() -> (CellSet, Vec<Moments>) {
    let cells = CellSet::new(vec![
        Cell { hs_m: 1.0, tp_s: 6.0, heading_deg: 0.0, probability: 0.5 },
        Cell { hs_m: 3.0, tp_s: 9.0, heading_deg: 0.0, probability: 0.3 },
        Cell { hs_m: 5.0, tp_s: 11.0, heading_deg: 0.0, probability: 0.2 },
    ])
    .expect("valid");
    let m = vec![moments(5e6, 0.3, 0.9, 0.7), moments(12e6, 0.25, 0.85, 0.6), moments(25e6, 0.2, 0.8, 0.5)];
    (cells, m)
}

/// Miner over cells: D = T Σ p_i d_i (T = life × fraction in seconds) with the per-cell
/// rates of `damage_rates`, the shares summing to D, life = design life/D, and for a
/// one-slope curve the equivalent range (ā D/n₀)^{1/m}/c_t with SCF^m scaling (1e-12).
#[test]
fn fatigue_sums_over_cells() {
    let (cells, m) = three_cells();
    let exposure = Exposure { design_life_years: 25.0, operational_fraction: 0.7 };
    let t = 25.0 * 0.7 * SECONDS_PER_YEAR;
    let curve = SnCurve::dnv("F", Environment::SeawaterCp).expect("F");
    let mut spec = FatigueSpec::new(curve.clone());
    spec.scf = 1.4;
    spec.thickness_m = Some(0.04);
    let o = fatigue_over_cells(&cells, &m, None, &spec, &exposure).expect("valid");
    let c = 1.4 * (0.04f64 / 0.025).powf(0.25);
    let mut expect = 0.0;
    for (cell, mm) in cells.cells.iter().zip(&m) {
        expect += t
            * cell.probability
            * damage_rates(mm, None, &curve, c, ZhaoBakerVariant::Alpha2).expect("ok").dirlik;
    }
    assert!((o.damage / expect - 1.0).abs() < 1e-12);
    assert_eq!(o.method, DamageMethod::Dirlik);
    assert!((o.per_cell.iter().sum::<f64>() / o.damage - 1.0).abs() < 1e-12);
    assert!((o.life_years.expect("damage > 0") * o.damage - 25.0).abs() < 1e-9);
    assert_eq!(o.methods.dirlik, o.damage);
    // one slope: Δσ_eq = (ā D / n₀)^{1/m} / c_t, and D ∝ SCF³
    let one = SnCurve::user("m3", 3.0, 12.0, None, 0.2, 0.025).expect("valid");
    let mut s1 = FatigueSpec::new(one);
    s1.method = DamageMethod::NarrowBand;
    s1.thickness_m = Some(0.05);
    let a = fatigue_over_cells(&cells, &m, None, &s1, &exposure).expect("valid");
    let ct = 2f64.powf(0.2);
    let eq = (1e12 * a.damage / a.cycles).cbrt() / ct * 1e6;
    assert!(
        (a.equivalent_stress_range_pa / eq - 1.0).abs() < 1e-12,
        "{} vs {eq}",
        a.equivalent_stress_range_pa
    );
    s1.scf = 2.0;
    let b = fatigue_over_cells(&cells, &m, None, &s1, &exposure).expect("valid");
    assert!((b.damage / a.damage - 8.0).abs() < 1e-9);
    assert!((b.equivalent_stress_range_pa / a.equivalent_stress_range_pa - 2.0).abs() < 1e-12);
}

#[test]
fn error_messages() {
    let (cells, mut m) = three_cells();
    let opts = LongTermOptions::default();
    let input = |m: &'static [Moments]| OutputInput {
        name: "weld 7",
        unit: "Pa",
        moments: m,
        means: None,
        fatigue: None,
    };
    m[1].m2 = -1.0;
    let leaked: &'static [Moments] = Box::leak(m.into_boxed_slice());
    assert_eq!(
        evaluate_output(&cells, &input(leaked), &opts).unwrap_err().to_string(),
        "output 'weld 7': cell 2 (Hs 3 m, Tp 9 s, heading 0°): negative spectral moment λ₂ = -1e0"
    );
    let (_, good) = three_cells();
    let good: &'static [Moments] = Box::leak(good.into_boxed_slice());
    assert_eq!(
        evaluate_output(&cells, &input(&good[..2]), &opts).unwrap_err().to_string(),
        "output 'weld 7': 2 moment sets for 3 cells"
    );
    let spec = FatigueSpec::new(SnCurve::dnv("D", Environment::Air).expect("D"));
    let with_fatigue = OutputInput {
        name: "crane tip uz",
        unit: "m",
        moments: good,
        means: None,
        fatigue: Some(FatigueInput { spec: &spec, fractional: None }),
    };
    assert_eq!(
        evaluate_output(&cells, &with_fatigue, &opts).unwrap_err().to_string(),
        "output 'crane tip uz': fatigue: fatigue needs a stress output (Pa); this one is in m"
    );
    let mut bad = spec.clone();
    bad.scf = -1.0;
    let fi = OutputInput {
        unit: "Pa",
        fatigue: Some(FatigueInput { spec: &bad, fractional: None }),
        ..with_fatigue
    };
    assert_eq!(
        evaluate_output(&cells, &fi, &opts).unwrap_err().to_string(),
        "output 'crane tip uz': fatigue: stress concentration factor -1 must be finite and > 0"
    );
    bad.scf = 1.0;
    bad.thickness_m = Some(f64::NAN);
    let fi = OutputInput {
        unit: "Pa",
        fatigue: Some(FatigueInput { spec: &bad, fractional: None }),
        ..with_fatigue
    };
    assert_eq!(
        evaluate_output(&cells, &fi, &opts).unwrap_err().to_string(),
        "output 'crane tip uz': fatigue: thickness NaN m must be finite and > 0"
    );
    let neg = LongTermOptions {
        exposure: Exposure { design_life_years: -5.0, operational_fraction: 1.0 },
        ..opts.clone()
    };
    assert_eq!(
        evaluate_output(&cells, &input(good), &neg).unwrap_err().to_string(),
        "exposure: design life -5 years must be finite and > 0"
    );
    let zero = vec![Moments::default(); 3];
    let zero: &'static [Moments] = Box::leak(zero.into_boxed_slice());
    // An output no cell moves (every moment zero) is not an error: it stays at its mean, so
    // every return level is the largest |mean| of the cells (exact), there is no curve, and
    // its fatigue damage is 0 with no life.
    let r = evaluate_output(&cells, &input(zero), &opts).expect("a still output");
    assert!(r.exceedance.is_empty());
    assert!(r.return_values.iter().all(|v| v.value == 0.0), "{:?}", r.return_values);
    let means: &'static [f64] = Box::leak(vec![0.5, -2.0, 1.0].into_boxed_slice());
    let abs = LongTermOptions { max_of: MaxOf::AbsY, ..opts.clone() };
    let still = OutputInput {
        means: Some(means),
        fatigue: Some(FatigueInput { spec: &spec, fractional: None }),
        ..input(zero)
    };
    let r = evaluate_output(&cells, &still, &abs).expect("a still output");
    assert_eq!(r.return_values.len(), abs.return_periods_years.len());
    assert!(r.return_values.iter().all(|v| v.value == 2.0), "{:?}", r.return_values);
    let f = r.fatigue.expect("fatigue asked for");
    assert_eq!((f.damage, f.life_years, f.equivalent_stress_range_pa), (0.0, None, 0.0));
    let y = LongTermOptions { max_of: MaxOf::Y, ..opts.clone() };
    let r = evaluate_output(&cells, &OutputInput { fatigue: None, ..still }, &y).expect("a still output");
    assert!(r.return_values.iter().all(|v| v.value == 1.0), "{:?}", r.return_values);
    let lt =
        LongTermDistribution::new(&one_cell(), &good[..1], None, PeakModel::Rice, MaxOf::Y).expect("valid");
    assert_eq!(
        lt.level_for_peaks(0.5).unwrap_err().to_string(),
        "exposure: 0.500 peaks expected: more than one is needed for a return value"
    );
}

fn close(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value as V;
    match (a, b) {
        (V::Number(x), V::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
            x == y || ((x - y) / x).abs() < 1e-15
        }
        (V::Array(x), V::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(p, q)| close(p, q)),
        (V::Object(x), V::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, p)| y.get(k).is_some_and(|q| close(p, q)))
        }
        _ => a == b,
    }
}

/// The report of a set serialises with exactly the field names of issue #23 and reads back
/// equal to the last ulp (serde round trip); `fatigue` is null for an output without it.
#[test]
fn json_report_round_trip_and_field_names() {
    let (cells, m) = three_cells();
    let spec = FatigueSpec::new(SnCurve::dnv("E", Environment::Air).expect("E"));
    let inputs = [
        OutputInput {
            name: "weld 7",
            unit: "Pa",
            moments: &m,
            means: None,
            fatigue: Some(FatigueInput { spec: &spec, fractional: None }),
        },
        OutputInput { name: "weld 8", unit: "Pa", moments: &m, means: None, fatigue: None },
    ];
    let opts = LongTermOptions::default();
    let report = evaluate_set("north atlantic", &cells, &inputs, &opts).expect("valid");
    let text = serde_json::to_string_pretty(&report).expect("serialises");
    let back: LongTermSetReport = serde_json::from_str(&text).expect("reads back");
    // serde_json prints the shortest round-trip form but parses with ≤ 1 ulp error (without
    // its float_roundtrip feature): compare the reread report's JSON value by value, 1e-15.
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let w = serde_json::to_value(&back).expect("value");
    assert!(close(&v, &w), "round trip changed the report");
    assert_eq!(back.outputs[0].fatigue.as_ref().expect("fatigue").per_cell.len(), 1);
    let keys = |o: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = o.as_object().expect("object").keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&v), ["cells", "exposure_years", "name", "outputs"]);
    assert_eq!(v["cells"], 3);
    assert_eq!(v["exposure_years"], 20.0);
    let o = &v["outputs"][0];
    assert_eq!(keys(o), ["exceedance", "fatigue", "name", "return_values", "unit"]);
    assert_eq!(keys(&o["return_values"][0]), ["return_period_years", "value"]);
    assert_eq!(o["return_values"][1]["return_period_years"], 100.0);
    assert_eq!(o["exceedance"][0].as_array().expect("pair").len(), 2);
    assert_eq!(o["exceedance"].as_array().expect("curve").len(), 41);
    let f = &o["fatigue"];
    assert_eq!(
        keys(f),
        [
            "damage",
            "equivalent_stress_range_pa",
            "life_years",
            "method",
            "methods",
            "per_cell",
            "scf",
            "sn_curve"
        ]
    );
    assert_eq!(f["method"], "dirlik");
    assert_eq!(f["sn_curve"], "DNV-RP-C203 E (in air)");
    assert_eq!(
        keys(&f["methods"]),
        ["benasciutti_tovo", "dirlik", "narrow_band", "wirsching_light", "zhao_baker"]
    );
    assert_eq!(f["per_cell"].as_array().expect("rows").len(), 1);
    assert_eq!(f["per_cell"][0].as_array().expect("row").len(), 3);
    assert!(v["outputs"][1]["fatigue"].is_null());
    // the return values increase with the period and the curve falls
    let r = &report.outputs[0].return_values;
    assert!(r[1].value > r[0].value && r[0].value > 0.0);
    let e = &report.outputs[0].exceedance;
    assert!(e.windows(2).all(|w| w[1][1] <= w[0][1]) && e[0][1] > 0.5 && e[40][1] < 1e-9);
}
