//! Unit systems of modal result files, converted to SI once, on load.
//!
//! A consistent system is fixed by its length and mass units (time is always seconds);
//! force, moment and stress follow from them (force = mass·length/s²). Presets: `SI`
//! (m, kg: N, Pa), `mm-t-s` (mm, tonne: N, MPa, N·mm), `in-lbf-s` (in, lbf·s²/in: lbf, psi).

use serde::{Deserialize, Serialize};

use crate::modal::Quantity;

/// A consistent unit system: factors from the file's units to SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// Metres per file length unit.
    pub length: f64,
    /// Kilograms per file mass unit.
    pub mass: f64,
    /// How the file (or the caller) named it, for messages.
    pub name: &'static str,
}

impl Units {
    /// The units the caller stated, or SI with a warning pushed to `diagnostics` naming `file`
    /// (`.frd`, `.f06` and `.pch` files do not state their units).
    pub(crate) fn stated_or_si(
        units: Option<Units>,
        file: &str,
        diagnostics: &mut Vec<crate::model::Diagnostic>,
    ) -> Units {
        units.unwrap_or_else(|| {
            diagnostics.push(crate::model::Diagnostic::warning(
                None,
                Some(file.to_string()),
                "units not stated: the file's numbers are taken as SI (m, kg, s); say which units the deck uses",
            ));
            Units::SI
        })
    }

    pub const SI: Units = Units { length: 1.0, mass: 1.0, name: "SI" };
    pub const MM_T_S: Units = Units { length: 1e-3, mass: 1e3, name: "mm-t-s" };
    /// Inch, lbf·s²/in (the "slinch"), second: force lbf, stress psi.
    pub const IN_LBF_S: Units =
        Units { length: 0.0254, mass: 4.448_221_615_260_5 / 0.0254, name: "in-lbf-s" };

    /// A preset by name (`SI`, `mm-t-s`, `in-lbf-s`; case-insensitive).
    pub fn preset(name: &str) -> Option<Units> {
        match name.to_ascii_lowercase().as_str() {
            "si" => Some(Self::SI),
            "mm-t-s" => Some(Self::MM_T_S),
            "in-lbf-s" => Some(Self::IN_LBF_S),
            _ => None,
        }
    }

    /// The system of a length and a mass unit by name.
    pub fn from_names(length: &str, mass: &str) -> Result<Units, UnitsError> {
        let l = match length {
            "m" => 1.0,
            "mm" => 1e-3,
            "cm" => 1e-2,
            "in" => 0.0254,
            "ft" => 0.3048,
            other => return Err(UnitsError::Length(other.to_string())),
        };
        let m = match mass {
            "kg" => 1.0,
            "t" => 1e3,
            "g" => 1e-3,
            "lbm" => 0.453_592_37,
            "slug" => 14.593_902_937_206_364,
            "lbf.s2/in" => 4.448_221_615_260_5 / 0.0254,
            other => return Err(UnitsError::Mass(other.to_string())),
        };
        Ok(Units { length: l, mass: m, name: "declared" })
    }

    /// Factor from the file's unit of `q` to SI.
    pub fn factor(self, q: Quantity) -> f64 {
        let (l, m) = (self.length, self.mass);
        match q {
            Quantity::Displacement | Quantity::Acceleration => l,
            Quantity::Rotation => 1.0,
            Quantity::Force => m * l,
            Quantity::Moment => m * l * l,
            Quantity::Stress => m / l,
        }
    }

    /// Factor of a participation factor L_k = φᵀ M R_k (φ in length): mass·length for
    /// translations, mass·length² for rotations.
    pub fn participation(self, k: usize) -> f64 {
        if k < 3 { self.mass * self.length } else { self.mass * self.length * self.length }
    }

    /// Factor of a total (rigid-body) mass: mass for translations, mass·length² for rotations.
    pub fn total_mass(self, k: usize) -> f64 {
        if k < 3 { self.mass } else { self.mass * self.length * self.length }
    }

    /// Factor of a generalized mass φᵀMφ (φ in length): mass·length².
    pub fn generalized_mass(self) -> f64 {
        self.mass * self.length * self.length
    }

    /// True for SI.
    pub fn is_si(self) -> bool {
        self.length == 1.0 && self.mass == 1.0
    }
}

/// A unit system deckspec does not know (the name as given).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UnitsError {
    #[error("unknown unit system \"{0}\" (SI, mm-t-s, in-lbf-s, or {{ length, mass, time }})")]
    System(String),
    #[error("time unit \"{0}\": only seconds (\"s\") are supported")]
    Time(String),
    #[error("unknown length unit \"{0}\" (m, mm, cm, in, ft)")]
    Length(String),
    #[error("unknown mass unit \"{0}\" (kg, t, g, lbm, slug, lbf.s2/in)")]
    Mass(String),
}

/// The `units` of a `deckspec.basis/1` file: a preset name or `{ length, mass, time }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum UnitsSpec {
    Preset(String),
    Declared(DeclaredUnits),
}

/// A declared unit system (time must be `s`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeclaredUnits {
    pub length: String,
    pub mass: String,
    pub time: String,
}

impl UnitsSpec {
    /// The conversion factors, or what is wrong with the declaration.
    pub fn resolve(&self) -> Result<Units, UnitsError> {
        match self {
            UnitsSpec::Preset(p) => Units::preset(p).ok_or_else(|| UnitsError::System(p.clone())),
            UnitsSpec::Declared(d) => {
                if d.time != "s" {
                    return Err(UnitsError::Time(d.time.clone()));
                }
                Units::from_names(&d.length, &d.mass)
            }
        }
    }
}
