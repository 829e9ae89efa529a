//! Sea-state sets for sweeps: a full grid of (Hs, Tp, heading, speed) and a scatter diagram
//! (Hs × Tp table of probabilities) read from CSV.

use super::base::ExcitationError;
use super::tables::{Table, TableError, read_text};
use std::path::Path;

/// One sea state with its operating condition.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SeaState {
    /// Significant wave height (m).
    pub hs_m: f64,
    /// Peak period (s).
    pub tp_s: f64,
    /// Wave heading β (deg; 0 following, 180 head seas).
    pub heading_deg: f64,
    /// Ship speed (m/s).
    pub speed_m_s: f64,
    /// Probability of occurrence (1 for grid points).
    pub probability: f64,
}

/// Parses `start:step:stop` (inclusive, within step/1e6) or a comma list `a,b,c`.
pub fn parse_values(name: &str, text: &str) -> Result<Vec<f64>, ExcitationError> {
    let bad = |m: String| ExcitationError::Invalid(format!("{name}: {m}"));
    let num = |s: &str| -> Result<f64, ExcitationError> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("'{}' is not a finite number", s.trim())))
    };
    let parts: Vec<&str> = text.split(':').collect();
    let v = match parts.len() {
        1 => text.split(',').map(num).collect::<Result<Vec<_>, _>>()?,
        3 => {
            let (a, s, b) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
            if s <= 0.0 || b < a {
                return Err(bad(format!("range '{text}' needs step > 0 and stop ≥ start")));
            }
            let n = ((b - a) / s + 1e-6).floor() as usize + 1;
            if n > 100_000 {
                return Err(bad(format!("range '{text}' has more than 100000 values")));
            }
            (0..n).map(|i| a + s * i as f64).collect()
        }
        _ => return Err(bad(format!("'{text}' is neither start:step:stop nor a comma list"))),
    };
    if v.is_empty() {
        return Err(bad("no values".into()));
    }
    Ok(v)
}

/// The full grid Hs × Tp × heading × speed (Hs slowest), probability 1 each. Hs, Tp > 0,
/// speed ≥ 0.
pub fn grid(
    hs_m: &[f64],
    tp_s: &[f64],
    heading_deg: &[f64],
    speed_m_s: &[f64],
) -> Result<Vec<SeaState>, ExcitationError> {
    for (name, v, strict) in [("Hs", hs_m, true), ("Tp", tp_s, true), ("speed", speed_m_s, false)] {
        if let Some(x) = v.iter().find(|x| !x.is_finite() || **x < 0.0 || (strict && **x == 0.0)) {
            return Err(ExcitationError::Invalid(format!("sea-state grid: {name} value {x} is not valid")));
        }
    }
    if heading_deg.iter().any(|h| !h.is_finite()) {
        return Err(ExcitationError::Invalid("sea-state grid: non-finite heading".into()));
    }
    let mut out = Vec::with_capacity(hs_m.len() * tp_s.len() * heading_deg.len() * speed_m_s.len());
    for &hs in hs_m {
        for &tp in tp_s {
            for &h in heading_deg {
                for &u in speed_m_s {
                    out.push(SeaState { hs_m: hs, tp_s: tp, heading_deg: h, speed_m_s: u, probability: 1.0 });
                }
            }
        }
    }
    Ok(out)
}

/// Relative difference of a probability or percent table's sum from 1 (100) taken as
/// round-off, normalised without a word.
const SUM_ROUND_OFF: f64 = 1e-9;

/// A scatter diagram: probabilities of (Hs, Tp) cells, normalised to sum 1 on load.
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterDiagram {
    /// Hs class values (m), strictly increasing.
    pub hs_m: Vec<f64>,
    /// Tp class values (s), strictly increasing.
    pub tp_s: Vec<f64>,
    /// `probability[i][j]` for hs_m[i], tp_s[j]; sums to 1.
    pub probability: Vec<Vec<f64>>,
    /// Sum of the raw table values before normalisation.
    pub raw_sum: f64,
    /// For a probability or percent table whose sum is within the 1 % tolerance but not
    /// 1 (100 %) to round-off: what was normalised, `FILE: the values sum to S, not 1:
    /// normalised`, for the caller to report as a warning. `None` for count tables and for
    /// sums within 1e-9 (relative) of 1 or 100.
    pub normalised: Option<String>,
}

impl ScatterDiagram {
    /// Parses a scatter diagram. Header `values` = probability | percent | count (required).
    /// Column-name row: `hs_m` then the Tp class values (s); each row: Hs (m) then the values
    /// (≥ 0). Percent and probability tables must sum to 100 % / 1 within 1 %; all are
    /// normalised to sum 1 (a percent or probability table that needed it says so in
    /// [`Self::normalised`]).
    pub fn parse(file: &str, text: &str) -> Result<Self, TableError> {
        let t = Table::parse(file, text, &["values"])?;
        let e = t.require("values", "probability, percent or count")?;
        let expect = match e.value.as_str() {
            "probability" => Some(1.0),
            "percent" => Some(100.0),
            "count" => None,
            v => return Err(t.header_error(e, format!("values '{v}' is not probability, percent or count"))),
        };
        if t.columns[0] != "hs_m" {
            return Err(t.columns_error(format!("first column must be hs_m, found '{}'", t.columns[0])));
        }
        let mut tp_s = Vec::new();
        for (c, name) in t.columns.iter().enumerate().skip(1) {
            match name.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 && tp_s.last().is_none_or(|&p| v > p) => tp_s.push(v),
                _ => {
                    return Err(t.columns_error(format!(
                        "column {} '{name}' is not a Tp value (s) > 0 greater than the previous",
                        c + 1
                    )));
                }
            }
        }
        if tp_s.is_empty() {
            return Err(t.columns_error("no Tp columns".into()));
        }
        t.check_nonnegative(0, true)?;
        t.check_increasing(0)?;
        for c in 1..t.columns.len() {
            t.check_nonnegative(c, false)?;
        }
        let hs_m: Vec<f64> = t.rows.iter().map(|r| r.values[0]).collect();
        let raw: Vec<Vec<f64>> = t.rows.iter().map(|r| r.values[1..].to_vec()).collect();
        let raw_sum: f64 = raw.iter().flatten().sum();
        if !raw_sum.is_finite() {
            return Err(TableError::File {
                file: file.into(),
                message: format!("the values sum to {raw_sum} (not a finite number)"),
            });
        }
        if raw_sum <= 0.0 {
            return Err(TableError::File {
                file: file.into(),
                message: "all scatter-diagram values are zero".into(),
            });
        }
        let mut normalised = None;
        if let Some(x) = expect {
            if (raw_sum - x).abs() > 0.01 * x {
                return Err(TableError::File {
                    file: file.into(),
                    message: format!("values sum to {raw_sum}, expected {x} (within 1 %)"),
                });
            }
            // Round-off of a sum of a few hundred printed values is ~1e-14; a table printed
            // to a few digits is off by ≥ 1e-6. Only the latter is news for the user.
            if (raw_sum - x).abs() > SUM_ROUND_OFF * x {
                normalised = Some(format!(
                    "{file}: the {} values sum to {raw_sum}, not {x}: normalised (within the 1 % tolerance)",
                    e.value
                ));
            }
        }
        let probability = raw.iter().map(|r| r.iter().map(|v| v / raw_sum).collect()).collect();
        Ok(Self { hs_m, tp_s, probability, raw_sum, normalised })
    }

    /// Reads a scatter-diagram file.
    pub fn read(path: &Path) -> Result<Self, TableError> {
        Self::parse(&path.display().to_string(), &read_text(path)?)
    }

    /// The cells with probability > 0 as sea states at `heading_deg`, `speed_m_s`.
    pub fn sea_states(&self, heading_deg: f64, speed_m_s: f64) -> Vec<SeaState> {
        let mut out = Vec::new();
        for (i, &hs) in self.hs_m.iter().enumerate() {
            for (j, &tp) in self.tp_s.iter().enumerate() {
                let p = self.probability[i][j];
                if p > 0.0 {
                    out.push(SeaState { hs_m: hs, tp_s: tp, heading_deg, speed_m_s, probability: p });
                }
            }
        }
        out
    }
}
