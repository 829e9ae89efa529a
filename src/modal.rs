//! The modal basis: the plain data the spectral engine needs, and nothing more.
//!
//! A [`ModalBasis`] holds, for V modes, the circular frequencies, the participation factors
//! for the six base directions, and the modal coefficients of each output quantity. It is
//! built from deckspec's own FE solve (`crate::eigen`) or from modes computed by another FE
//! code (frequencies, participation factors and output coefficients are all such a code
//! prints), so the response engine never depends on how the modes were found.
//!
//! Conventions (METHOD §1): modes are mass-normalised (φᵀMφ = 1); the modal equations read
//! ẍ_ρ + 2ξ_ρω_ρẋ_ρ + ω_ρ²x_ρ = −Σ_k Γ_ρk ü_b,k with ü_b the six base accelerations
//! (x y z in m/s², rx ry rz in rad/s²) at the base reference point; an output is
//! y = Σ_ρ c_ρ x_ρ⁽ⁿ⁾ + Σ_k d_k ü_b,k, where x⁽ⁿ⁾ is the n-th time derivative of the modal
//! coordinate (n = 0 for displacement-like quantities, 2 for absolute accelerations).

use serde::{Deserialize, Serialize};

/// Modal data for the spectral engine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModalBasis {
    /// Circular natural frequencies ω_ρ (rad/s), ascending; rigid-body modes excluded.
    pub omega: Vec<f64>,
    /// Participation factors Γ_ρk = φ_ρᵀ M R_k for k = x y z rx ry rz (units: kg^½ for
    /// translations, kg^½·m for rotations, with mass-normalised φ). One row per mode.
    pub participation: Vec<[f64; 6]>,
    /// Rigid-body mass of the structure per base direction: R_kᵀ M R_k (kg for x y z, kg·m²
    /// about the base reference point for rx ry rz). Effective-mass fractions divide by it.
    pub total_mass: [f64; 6],
    /// Base reference point (m, global axes): rotations of the base are about this point.
    pub reference_point: [f64; 3],
    /// The outputs whose responses are wanted.
    pub outputs: Vec<OutputCoefficients>,
}

/// One value per base direction, named as in the files and the JSON: x, y, z (translations)
/// and rx, ry, rz (rotations about the base reference point). Units by use: participation
/// factors (kg^½, kg^½·m), total masses (kg, kg·m²), base accelerations (m/s², rad/s²).
/// Read with unknown fields refused (a misspelt direction in a basis file is an error).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Directions {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub rx: f64,
    pub ry: f64,
    pub rz: f64,
}

impl Directions {
    /// From an `[x, y, z, rx, ry, rz]` array.
    pub fn from_array(v: [f64; 6]) -> Self {
        Self { x: v[0], y: v[1], z: v[2], rx: v[3], ry: v[4], rz: v[5] }
    }

    /// As an `[x, y, z, rx, ry, rz]` array.
    pub fn to_array(self) -> [f64; 6] {
        [self.x, self.y, self.z, self.rx, self.ry, self.rz]
    }
}

/// Directions whose effective-mass sum below this fraction of the total draws a warning.
pub const MASS_FRACTION_WARNING: f64 = 0.9;

/// Σ_ρ Γ_ρk² above the total mass M_k in direction `direction` (0..6 = x y z rx ry rz):
/// the modes and the total mass do not belong together.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassExcess {
    pub direction: usize,
    pub sum: f64,
    pub total: f64,
}

/// The effective-mass checks every modal basis passes, whether its modes were solved here,
/// loaded from the mode cache or imported from another code (VERIFICATION B5): in each
/// direction Σ_ρ Γ_ρk² ≤ M_k (1 + `slack`) + 10⁻¹² × the largest translational mass, else
/// the first direction that exceeds it; and for the translations a warning when the modes
/// capture less than [`MASS_FRACTION_WARNING`] of the mass (the base forces of a truncated
/// basis miss the rest). `slack`: the relative excess tolerated (rounding of the inputs).
pub fn effective_mass_check(
    participation: &[[f64; 6]],
    total_mass: &[f64; 6],
    slack: f64,
) -> Result<Vec<String>, MassExcess> {
    let scale = total_mass[..3].iter().fold(0.0, |a: f64, &b| a.max(b));
    let mut warnings = Vec::new();
    for (k, &total) in total_mass.iter().enumerate() {
        let sum: f64 = participation.iter().map(|g| g[k] * g[k]).sum();
        if sum > total * (1.0 + slack) + 1e-12 * scale {
            return Err(MassExcess { direction: k, sum, total });
        }
        if k < 3 && total > 0.0 && sum < MASS_FRACTION_WARNING * total {
            warnings.push(format!(
                "direction {}: the {} modes capture {:.1} % of the mass (< {:.0} %); take more modes",
                crate::model::Dof::ALL[k].key(),
                participation.len(),
                100.0 * sum / total,
                100.0 * MASS_FRACTION_WARNING
            ));
        }
    }
    Ok(warnings)
}

/// What kind of physical quantity an output is (for units and labels).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Relative translation (m).
    Displacement,
    /// Relative rotation (rad).
    Rotation,
    /// Absolute translational acceleration (m/s²).
    Acceleration,
    /// Force (N): section force or support reaction.
    Force,
    /// Moment (N·m).
    Moment,
    /// Stress (Pa).
    Stress,
}

impl Quantity {
    /// SI unit of the quantity.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Displacement => "m",
            Quantity::Rotation => "rad",
            Quantity::Acceleration => "m/s²",
            Quantity::Force => "N",
            Quantity::Moment => "N·m",
            Quantity::Stress => "Pa",
        }
    }
}

/// One output quantity's linear map from the modal coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputCoefficients {
    /// Name shown in tables and plots, e.g. `node 2031 uz`.
    pub name: String,
    pub quantity: Quantity,
    /// Time-derivative order n of the modal coordinate the coefficients multiply (0 or 2).
    pub derivative: u8,
    /// Modal coefficients c_ρ, one per mode (same order as [`ModalBasis::omega`]).
    pub modal: Vec<f64>,
    /// Direct coefficients d_k on the base accelerations (the rigid-body part of absolute
    /// accelerations); zero for relative quantities.
    pub direct: [f64; 6],
}

impl ModalBasis {
    /// Number of modes V.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// True when there are no modes.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Effective modal mass Γ_ρk² of mode `rho` in direction `k`.
    pub fn effective_mass(&self, rho: usize, k: usize) -> f64 {
        self.participation[rho][k].powi(2)
    }

    /// Effective-mass fraction of mode `rho` in direction `k` (0 when the direction has no
    /// rigid-body mass).
    pub fn effective_mass_fraction(&self, rho: usize, k: usize) -> f64 {
        if self.total_mass[k] > 0.0 { self.effective_mass(rho, k) / self.total_mass[k] } else { 0.0 }
    }
}

pub mod imported;

pub use imported::{ImportedModes, OutputRequest, ParticipationSource, Requested};
