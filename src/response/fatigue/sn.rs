//! S-N curves: the DNV-RP-C203 design curves (in air, seawater with cathodic protection,
//! free corrosion) and user-defined one- or two-slope curves.
//!
//! A curve gives the number of constant-amplitude cycles to failure of a stress **range** Δσ:
//! log₁₀ N = log₁₀ ā₁ − m₁ log₁₀(Δσ·c) for N ≤ N_knee and log₁₀ ā₂ − m₂ log₁₀(Δσ·c) beyond,
//! Δσ in MPa (the tables' unit; the engine's stresses are Pa and converted here), with the
//! thickness correction c = max(1, t/t_ref)^k (DNV-RP-C203 Sec. 2.4). The knee range S_q is
//! where the first segment reaches N_knee; below it the second slope holds without a cut-off
//! (the tables' "fatigue limit" is the range at 10⁷ cycles, reported, not a threshold: under
//! variable-amplitude loading the RP's curves continue with the second slope).
//!
//! # The tables
//! DNV-RP-C203 *Fatigue design of offshore steel structures*, edition April 2016 (the
//! amendments of 2019 and the 2021 edition kept these tables): Table 2-1 (in air, knee at
//! N = 10⁷), Table 2-2 (seawater with cathodic protection, knee at N = 10⁶, the same
//! log ā₂ as in air) and Table 2-4 (free corrosion, one slope m = 3). Thickness exponents k
//! as tabulated; reference thickness 25 mm (welded connections other than tubular joints;
//! the tubular T curve with 16 mm is not included). Transcribed from the RP and checked
//! value by value against two independent transcriptions of the 2016 tables (the fatpack
//! example "Defining DNVGL RP-C203 endurance curves" and a qats-based curve module); the
//! knee continuity and fatigue-limit columns are tested for every curve. The October 2024
//! edition changed B1–C2 (knee at 5·10⁶, m₁ = 3.5 for C–C2); it is not implemented.

use crate::response::longterm::LongTermError;
use serde::{Deserialize, Serialize};

/// The environment of a DNV-RP-C203 curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Environment {
    /// Table 2-1, in air (knee at 10⁷ cycles).
    Air,
    /// Table 2-2, seawater with cathodic protection (knee at 10⁶ cycles).
    SeawaterCp,
    /// Table 2-4, seawater, free corrosion (one slope).
    FreeCorrosion,
}

impl Environment {
    /// Short label used in curve names.
    pub fn label(self) -> &'static str {
        match self {
            Self::Air => "in air",
            Self::SeawaterCp => "seawater with cathodic protection",
            Self::FreeCorrosion => "free corrosion",
        }
    }

    /// The project-file spelling (`air`, `seawater_cp`, `free_corrosion`).
    pub fn key(self) -> &'static str {
        match self {
            Self::Air => "air",
            Self::SeawaterCp => "seawater_cp",
            Self::FreeCorrosion => "free_corrosion",
        }
    }

    /// N at the knee (None: one slope).
    pub fn knee_cycles(self) -> Option<f64> {
        match self {
            Self::Air => Some(1e7),
            Self::SeawaterCp => Some(1e6),
            Self::FreeCorrosion => None,
        }
    }
}

/// One row of a DNV-RP-C203 table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DnvRow {
    /// Detail category.
    pub name: &'static str,
    /// m₁.
    pub m1: f64,
    /// log₁₀ ā₁ (Δσ in MPa).
    pub log_a1: f64,
    /// log₁₀ ā₂ for m₂ = 5 beyond the knee (NaN for free corrosion).
    pub log_a2: f64,
    /// Tabulated fatigue limit: the range at 10⁷ cycles (MPa; NaN for free corrosion).
    pub fatigue_limit_mpa: f64,
    /// Thickness exponent k.
    pub k: f64,
}

const fn row(
    name: &'static str,
    m1: f64,
    log_a1: f64,
    log_a2: f64,
    fatigue_limit_mpa: f64,
    k: f64,
) -> DnvRow {
    DnvRow { name, m1, log_a1, log_a2, fatigue_limit_mpa, k }
}

/// The slope beyond the knee in Tables 2-1 and 2-2.
pub const DNV_M2: f64 = 5.0;
/// Reference thickness (m) of DNV-RP-C203 for welded connections other than tubular joints.
pub const DNV_T_REF_M: f64 = 0.025;

/// DNV-RP-C203 (2016) Table 2-1, S-N curves in air.
#[rustfmt::skip]
pub const DNV_AIR: [DnvRow; 14] = [
    row("B1", 4.0, 15.117, 17.146, 106.97, 0.00),
    row("B2", 4.0, 14.885, 16.856,  93.59, 0.00),
    row("C",  3.0, 12.592, 16.320,  73.10, 0.05),
    row("C1", 3.0, 12.449, 16.081,  65.50, 0.10),
    row("C2", 3.0, 12.301, 15.835,  58.48, 0.15),
    row("D",  3.0, 12.164, 15.606,  52.63, 0.20),
    row("E",  3.0, 12.010, 15.350,  46.78, 0.20),
    row("F",  3.0, 11.855, 15.091,  41.52, 0.25),
    row("F1", 3.0, 11.699, 14.832,  36.84, 0.25),
    row("F3", 3.0, 11.546, 14.576,  32.75, 0.25),
    row("G",  3.0, 11.398, 14.330,  29.24, 0.25),
    row("W1", 3.0, 11.261, 14.101,  26.32, 0.25),
    row("W2", 3.0, 11.107, 13.845,  23.39, 0.25),
    row("W3", 3.0, 10.970, 13.617,  21.05, 0.25),
];

/// DNV-RP-C203 (2016) Table 2-2, S-N curves in seawater with cathodic protection.
#[rustfmt::skip]
pub const DNV_SEAWATER_CP: [DnvRow; 14] = [
    row("B1", 4.0, 14.917, 17.146, 106.97, 0.00),
    row("B2", 4.0, 14.685, 16.856,  93.59, 0.00),
    row("C",  3.0, 12.192, 16.320,  73.10, 0.05),
    row("C1", 3.0, 12.049, 16.081,  65.50, 0.10),
    row("C2", 3.0, 11.901, 15.835,  58.48, 0.15),
    row("D",  3.0, 11.764, 15.606,  52.63, 0.20),
    row("E",  3.0, 11.610, 15.350,  46.78, 0.20),
    row("F",  3.0, 11.455, 15.091,  41.52, 0.25),
    row("F1", 3.0, 11.299, 14.832,  36.84, 0.25),
    row("F3", 3.0, 11.146, 14.576,  32.75, 0.25),
    row("G",  3.0, 10.998, 14.330,  29.24, 0.25),
    row("W1", 3.0, 10.861, 14.101,  26.32, 0.25),
    row("W2", 3.0, 10.707, 13.845,  23.39, 0.25),
    row("W3", 3.0, 10.570, 13.617,  21.05, 0.25),
];

/// DNV-RP-C203 (2016) Table 2-4, S-N curves in seawater for free corrosion (m = 3).
#[rustfmt::skip]
pub const DNV_FREE_CORROSION: [DnvRow; 14] = [
    row("B1", 3.0, 12.436, f64::NAN, f64::NAN, 0.00),
    row("B2", 3.0, 12.262, f64::NAN, f64::NAN, 0.00),
    row("C",  3.0, 12.115, f64::NAN, f64::NAN, 0.15),
    row("C1", 3.0, 11.972, f64::NAN, f64::NAN, 0.15),
    row("C2", 3.0, 11.824, f64::NAN, f64::NAN, 0.15),
    row("D",  3.0, 11.687, f64::NAN, f64::NAN, 0.20),
    row("E",  3.0, 11.533, f64::NAN, f64::NAN, 0.20),
    row("F",  3.0, 11.378, f64::NAN, f64::NAN, 0.25),
    row("F1", 3.0, 11.222, f64::NAN, f64::NAN, 0.25),
    row("F3", 3.0, 11.068, f64::NAN, f64::NAN, 0.25),
    row("G",  3.0, 10.921, f64::NAN, f64::NAN, 0.25),
    row("W1", 3.0, 10.784, f64::NAN, f64::NAN, 0.25),
    row("W2", 3.0, 10.630, f64::NAN, f64::NAN, 0.25),
    row("W3", 3.0, 10.493, f64::NAN, f64::NAN, 0.25),
];

/// The table of an environment.
pub fn dnv_table(env: Environment) -> &'static [DnvRow; 14] {
    match env {
        Environment::Air => &DNV_AIR,
        Environment::SeawaterCp => &DNV_SEAWATER_CP,
        Environment::FreeCorrosion => &DNV_FREE_CORROSION,
    }
}

/// The segment beyond the knee.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SecondSlope {
    /// m₂.
    pub m2: f64,
    /// log₁₀ ā₂ (Δσ in MPa).
    pub log_a2: f64,
    /// N at the knee.
    pub n_knee: f64,
}

/// An S-N curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SnCurve {
    /// Name as reported, e.g. `DNV-RP-C203 D (in air)`.
    pub name: String,
    /// m₁ (N ≤ N_knee, or everywhere for one slope).
    pub m1: f64,
    /// log₁₀ ā₁ (Δσ in MPa).
    pub log_a1: f64,
    /// The second segment, if any.
    pub second: Option<SecondSlope>,
    /// The range at 10⁷ cycles as tabulated (MPa), when the source gives one.
    pub fatigue_limit_mpa: Option<f64>,
    /// Thickness exponent k.
    pub thickness_exponent: f64,
    /// Reference thickness t_ref (m).
    pub t_ref_m: f64,
}

/// Half a unit in the third decimal: the rounding of a log₁₀ ā printed to three decimals,
/// as the DNV-RP-C203 tables print them.
pub const LOG_A_ROUNDING: f64 = 0.0005;

/// log₁₀ ā₂ of the segment of slope `m2` that meets the first segment (`m1`, `log_a1`) at
/// `n_knee` cycles: log ā₂ = log N_knee + m₂ (log ā₁ − log N_knee)/m₁ (DNV-RP-C203 derives
/// its second intercepts this way).
pub fn continuous_log_a2(m1: f64, log_a1: f64, n_knee: f64, m2: f64) -> f64 {
    let ln = n_knee.log10();
    ln + m2 * (log_a1 - ln) / m1
}

/// How far a given log ā₂ may lie from [`continuous_log_a2`] when both intercepts are printed
/// to three decimals: the given one carries ±[`LOG_A_ROUNDING`], the derived one m₂/m₁ times
/// the rounding of log ā₁, so (1 + m₂/m₁)·0.0005 (0.00133 for m₁ = 3, m₂ = 5).
pub fn knee_tolerance(m1: f64, m2: f64) -> f64 {
    (1.0 + m2 / m1) * LOG_A_ROUNDING
}

fn curve_error(msg: String) -> LongTermError {
    LongTermError::SnCurve(msg)
}

impl SnCurve {
    /// A DNV-RP-C203 (2016) curve by its detail category (`B1` … `W3`, as printed).
    pub fn dnv(category: &str, env: Environment) -> Result<Self, LongTermError> {
        let table = dnv_table(env);
        let r = table.iter().find(|r| r.name == category).ok_or_else(|| {
            let names: Vec<&str> = table.iter().map(|r| r.name).collect();
            curve_error(format!(
                "'{category}' is not a DNV-RP-C203 curve ({}); expected one of {}",
                env.label(),
                names.join(", ")
            ))
        })?;
        let second = env.knee_cycles().map(|n_knee| SecondSlope { m2: DNV_M2, log_a2: r.log_a2, n_knee });
        Ok(Self {
            name: format!("DNV-RP-C203 {} ({})", r.name, env.label()),
            m1: r.m1,
            log_a1: r.log_a1,
            second,
            fatigue_limit_mpa: r.fatigue_limit_mpa.is_finite().then_some(r.fatigue_limit_mpa),
            thickness_exponent: r.k,
            t_ref_m: DNV_T_REF_M,
        })
    }

    /// A user curve: slope `m1` and intercept `log_a1` (Δσ in MPa), optionally a second
    /// slope `m2` beyond `n_knee` cycles (its intercept follows from continuity:
    /// log ā₂ = log N_knee + m₂ (log ā₁ − log N_knee)/m₁), thickness exponent and reference
    /// thickness (m).
    pub fn user(
        name: &str,
        m1: f64,
        log_a1: f64,
        knee: Option<(f64, f64)>,
        thickness_exponent: f64,
        t_ref_m: f64,
    ) -> Result<Self, LongTermError> {
        let head = format!("user curve '{name}'");
        if !(m1.is_finite() && m1 > 0.0) {
            return Err(curve_error(format!("{head}: slope m = {m1} must be finite and > 0")));
        }
        if !log_a1.is_finite() {
            return Err(curve_error(format!("{head}: log a = {log_a1} is not finite")));
        }
        if !(thickness_exponent.is_finite() && thickness_exponent >= 0.0) {
            return Err(curve_error(format!(
                "{head}: thickness exponent k = {thickness_exponent} must be finite and ≥ 0"
            )));
        }
        if !(t_ref_m.is_finite() && t_ref_m > 0.0) {
            return Err(curve_error(format!(
                "{head}: reference thickness {t_ref_m} m must be finite and > 0"
            )));
        }
        let second = match knee {
            None => None,
            Some((n_knee, m2)) => {
                if !(n_knee.is_finite() && n_knee > 1.0) {
                    return Err(curve_error(format!(
                        "{head}: N at the knee = {n_knee} must be finite and > 1"
                    )));
                }
                if !(m2.is_finite() && m2 > 0.0) {
                    return Err(curve_error(format!(
                        "{head}: second slope m₂ = {m2} must be finite and > 0"
                    )));
                }
                Some(SecondSlope { m2, log_a2: continuous_log_a2(m1, log_a1, n_knee, m2), n_knee })
            }
        };
        Ok(Self {
            name: name.to_string(),
            m1,
            log_a1,
            second,
            fatigue_limit_mpa: None,
            thickness_exponent,
            t_ref_m,
        })
    }

    /// The curve with its second intercept log ā₂ as given (Δσ in MPa) instead of the one
    /// derived by continuity, as the RP's tables give it: it must be finite and within
    /// [`knee_tolerance`] of the continuous one, i.e. the two segments meet at the knee to the
    /// rounding of logs printed to three decimals. Evaluation then uses the given log ā₂
    /// below the knee range of the first segment, as for the built-in curves.
    pub fn with_log_a2(mut self, log_a2: f64) -> Result<Self, LongTermError> {
        let head = format!("user curve '{}'", self.name);
        let Some(second) = self.second.as_mut() else {
            return Err(curve_error(format!("{head}: log a₂ = {log_a2} given for a one-slope curve")));
        };
        if !log_a2.is_finite() {
            return Err(curve_error(format!("{head}: log a₂ = {log_a2} is not finite")));
        }
        let derived = continuous_log_a2(self.m1, self.log_a1, second.n_knee, second.m2);
        let tol = knee_tolerance(self.m1, second.m2);
        if (log_a2 - derived).abs() > tol {
            return Err(curve_error(format!(
                "{head}: log a₂ = {log_a2} leaves a step at the knee N = {:e}: continuity with m₁ = {}, \
                 log a₁ = {} gives log a₂ = {derived:.4} (difference {:.4}, more than {tol:.5}, the rounding \
                 of logs printed to three decimals)",
                second.n_knee,
                self.m1,
                self.log_a1,
                (log_a2 - derived).abs()
            )));
        }
        second.log_a2 = log_a2;
        Ok(self)
    }

    /// The knee range S_q (MPa, without thickness correction) where the first segment
    /// reaches N_knee; `None` for one slope.
    pub fn knee_range_mpa(&self) -> Option<f64> {
        self.second.map(|s| 10f64.powf((self.log_a1 - s.n_knee.log10()) / self.m1))
    }

    /// Thickness factor c = max(1, t/t_ref)^k (1 without a thickness).
    pub fn thickness_factor(&self, thickness_m: Option<f64>) -> f64 {
        thickness_m.map_or(1.0, |t| (t / self.t_ref_m).max(1.0).powf(self.thickness_exponent))
    }

    /// Cycles to failure N of the range `range_mpa` (already thickness-corrected).
    pub fn cycles_mpa(&self, range_mpa: f64) -> f64 {
        let l = range_mpa.log10();
        match (self.second, self.knee_range_mpa()) {
            (Some(s), Some(q)) if range_mpa < q => 10f64.powf(s.log_a2 - s.m2 * l),
            _ => 10f64.powf(self.log_a1 - self.m1 * l),
        }
    }

    /// The range (MPa, thickness-corrected) with N cycles to failure: the inverse of
    /// [`Self::cycles_mpa`].
    pub fn range_for_cycles_mpa(&self, n: f64) -> f64 {
        let ln = n.log10();
        match self.second {
            Some(s) if n > s.n_knee => 10f64.powf((s.log_a2 - ln) / s.m2),
            _ => 10f64.powf((self.log_a1 - ln) / self.m1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every table row is continuous at its knee to the tables' rounding: log ā₂ derived
    /// from (m₁, log ā₁) at N_knee agrees with the printed one within 0.0014 (each printed
    /// log is rounded to ±0.0005, the derived one carries (1 + m₂/m₁)·0.0005 ≤ 0.00134), and
    /// the printed fatigue limit is the range at 10⁷ cycles within 0.05 % (0.01 MPa printing
    /// plus 0.0005 in log ā over m, ≤ 0.04 %).
    #[test]
    fn tables_are_continuous_at_the_knee_and_match_their_fatigue_limits() {
        for env in [Environment::Air, Environment::SeawaterCp] {
            let n_knee = env.knee_cycles().expect("two slopes");
            for r in dnv_table(env) {
                let ln = n_knee.log10();
                let derived = ln + DNV_M2 * (r.log_a1 - ln) / r.m1;
                assert!(
                    (derived - r.log_a2).abs() < 0.0014,
                    "{} {}: log a2 {derived} vs {}",
                    r.name,
                    env.key(),
                    r.log_a2
                );
                // 10⁷ lies on segment 1 in air (knee 10⁷) and on segment 2 with CP (knee 10⁶).
                let fl = match env {
                    Environment::Air => 10f64.powf((r.log_a1 - 7.0) / r.m1),
                    _ => 10f64.powf((r.log_a2 - 7.0) / DNV_M2),
                };
                assert!(
                    (fl / r.fatigue_limit_mpa - 1.0).abs() < 5e-4,
                    "{} {}: {fl} vs {}",
                    r.name,
                    env.key(),
                    r.fatigue_limit_mpa
                );
            }
        }
        // In air and with CP the second segments coincide (the RP's design), the first ones
        // differ by 0.4 in log ā (B1, B2: 0.2), i.e. a factor 2.5 on life (1.6).
        for (a, c) in DNV_AIR.iter().zip(&DNV_SEAWATER_CP) {
            assert_eq!((a.name, a.log_a2, a.k), (c.name, c.log_a2, c.k));
            let d = if a.m1 == 4.0 { 0.2 } else { 0.4 };
            assert!((a.log_a1 - c.log_a1 - d).abs() < 1e-9, "{}", a.name);
        }
        // Free corrosion is 1/3 of the in-air life of the first segment (log 3 = 0.477) for C … W3.
        for (a, f) in DNV_AIR.iter().zip(&DNV_FREE_CORROSION).skip(2) {
            assert!((a.log_a1 - f.log_a1 - 0.477).abs() < 0.0015, "{}", a.name);
        }
    }

    #[test]
    fn curve_evaluation_and_inverse() {
        let d = SnCurve::dnv("D", Environment::Air).expect("D exists");
        assert_eq!(d.name, "DNV-RP-C203 D (in air)");
        let q = d.knee_range_mpa().expect("two slopes");
        assert!((q - 52.63).abs() < 0.03, "{q}");
        for s in [20.0, 52.0, 53.0, 100.0, 300.0] {
            let n = d.cycles_mpa(s);
            assert!((d.range_for_cycles_mpa(n) / s - 1.0).abs() < 1e-12, "S = {s}");
        }
        assert!((d.cycles_mpa(100.0).log10() - (12.164 - 6.0)).abs() < 1e-12);
        assert!((d.cycles_mpa(30.0).log10() - (15.606 - 5.0 * 30f64.log10())).abs() < 1e-12);
        // thickness: 50 mm with k = 0.2 → 2^0.2; thinner than t_ref → 1
        assert!((d.thickness_factor(Some(0.05)) - 2f64.powf(0.2)).abs() < 1e-15);
        assert_eq!(d.thickness_factor(Some(0.01)), 1.0);
        let u = SnCurve::user("mine", 3.0, 12.164, Some((1e7, 5.0)), 0.2, 0.025).expect("valid");
        assert!((u.second.expect("knee").log_a2 - 15.6067).abs() < 1e-4);
    }

    /// Every row of Tables 2-1 and 2-2 can be given as a user curve with both intercepts as
    /// printed: the continuity check accepts them all, and the curve is the built-in one but
    /// for its name and tabulated fatigue limit.
    #[test]
    fn every_table_row_passes_the_knee_check_as_a_user_curve() {
        for env in [Environment::Air, Environment::SeawaterCp] {
            let n_knee = env.knee_cycles().expect("two slopes");
            for r in dnv_table(env) {
                let u = SnCurve::user(r.name, r.m1, r.log_a1, Some((n_knee, DNV_M2)), r.k, DNV_T_REF_M)
                    .and_then(|u| u.with_log_a2(r.log_a2))
                    .unwrap_or_else(|e| panic!("{} {}: {e}", r.name, env.key()));
                let d = SnCurve::dnv(r.name, env).expect("built in");
                assert_eq!(SnCurve { name: d.name.clone(), fatigue_limit_mpa: d.fatigue_limit_mpa, ..u }, d);
            }
        }
    }

    #[test]
    fn curve_errors() {
        assert_eq!(
            SnCurve::dnv("X", Environment::Air).unwrap_err().to_string(),
            "S-N curve: 'X' is not a DNV-RP-C203 curve (in air); expected one of B1, B2, C, C1, C2, D, E, F, F1, F3, G, W1, W2, W3"
        );
        assert_eq!(
            SnCurve::user("u", -3.0, 12.0, None, 0.0, 0.025).unwrap_err().to_string(),
            "S-N curve: user curve 'u': slope m = -3 must be finite and > 0"
        );
        assert_eq!(
            SnCurve::user("u", 3.0, f64::NAN, None, 0.0, 0.025).unwrap_err().to_string(),
            "S-N curve: user curve 'u': log a = NaN is not finite"
        );
        assert_eq!(
            SnCurve::user("u", 3.0, 12.0, Some((0.5, 5.0)), 0.0, 0.025).unwrap_err().to_string(),
            "S-N curve: user curve 'u': N at the knee = 0.5 must be finite and > 1"
        );
        assert_eq!(
            SnCurve::user("u", 3.0, 12.0, Some((1e7, 0.0)), 0.0, 0.025).unwrap_err().to_string(),
            "S-N curve: user curve 'u': second slope m₂ = 0 must be finite and > 0"
        );
        assert_eq!(
            SnCurve::user("u", 3.0, 12.0, None, -0.1, 0.025).unwrap_err().to_string(),
            "S-N curve: user curve 'u': thickness exponent k = -0.1 must be finite and ≥ 0"
        );
        let d = SnCurve::user("u", 3.0, 12.164, Some((1e7, 5.0)), 0.2, 0.025).expect("valid");
        assert_eq!(
            d.clone().with_log_a2(15.7).unwrap_err().to_string(),
            "S-N curve: user curve 'u': log a₂ = 15.7 leaves a step at the knee N = 1e7: continuity with m₁ = 3, \
             log a₁ = 12.164 gives log a₂ = 15.6067 (difference 0.0933, more than 0.00133, the rounding of \
             logs printed to three decimals)"
        );
        assert_eq!(
            d.with_log_a2(f64::INFINITY).unwrap_err().to_string(),
            "S-N curve: user curve 'u': log a₂ = inf is not finite"
        );
        assert_eq!(
            SnCurve::user("u", 3.0, 12.0, None, 0.0, 0.025)
                .and_then(|u| u.with_log_a2(15.0))
                .unwrap_err()
                .to_string(),
            "S-N curve: user curve 'u': log a₂ = 15 given for a one-slope curve"
        );
        assert_eq!(
            SnCurve::user("u", 3.0, 12.0, None, 0.1, 0.0).unwrap_err().to_string(),
            "S-N curve: user curve 'u': reference thickness 0 m must be finite and > 0"
        );
    }
}
