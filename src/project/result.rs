//! The result of a project run (`deckspec run --format json`, schema [`RUN_SCHEMA`]) and of
//! a check, with the artefacts behind the numbers that figures and the workbench read.

use std::sync::Arc;

use serde::Serialize;

use super::longterm::LongTermResult;
use super::stage::excitation::ExcitationResult;
use super::stage::response::CaseResult;
use super::stage::{StageCounters, StageTimings};
use super::sweep::SweepResult;
use crate::modal::ModalBasis;
use crate::model::Model;
use crate::modes::ModalAnalysis;

/// JSON schema name of a run result. `/2`: the mode table is one top-level `modes`, no
/// longer repeated in every case (`/1` had `cases[].modes`, the same table in each).
pub const RUN_SCHEMA: &str = "deckspec.run/2";

/// One row of the run's mode table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeReport {
    /// 1-based mode number of the basis.
    pub mode: usize,
    pub f_hz: f64,
    /// Damping ratio: from the project's `[damping]`, one per mode, the same in every case
    /// (the response of each case, the sweeps and the long-term sets use this one table).
    pub xi: f64,
}

impl ModeReport {
    /// The mode table of `basis` with the damping ratios `xi` (one per mode).
    pub fn table(basis: &ModalBasis, xi: &[f64]) -> Vec<Self> {
        basis
            .omega
            .iter()
            .zip(xi)
            .enumerate()
            .map(|(i, (w, x))| Self { mode: i + 1, f_hz: w / (2.0 * std::f64::consts::PI), xi: *x })
            .collect()
    }
}

/// Where the modes of a run came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModesSource {
    Solved,
    DiskCache,
    Memory,
    /// Read from `[model] basis = "FILE"` (`ModelSummary::modes_from` says where from).
    Imported,
}

/// The model part of a run result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    pub file: String,
    pub nodes: usize,
    pub elements: usize,
    pub free_dofs: usize,
    pub modes: usize,
    pub modes_source: ModesSource,
    pub reference_point_m: [f64; 3],
    pub total_mass_kg: f64,
    /// Imported modes: the file, its format, code and date, the participation factors' source.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes_from: Option<super::imported::ModesFrom>,
    /// The static state of `[model] preload` (or of the deck's own preload step) that the
    /// modes are taken about: load case, largest displacement and its node, the reactions'
    /// force sum (issue #19). Omitted without a preload.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_state: Option<crate::statics::StaticSummary>,
}

/// The whole result of a run (`deckspec run --format json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    pub schema: &'static str,
    pub project: String,
    pub model: ModelSummary,
    /// The modes of the basis with their damping ratios, one table for all cases.
    pub modes: Vec<ModeReport>,
    #[serde(serialize_with = "serialize_arcs")]
    pub cases: Vec<Arc<CaseResult>>,
    /// Model and project diagnostics, each starting `note:` or `warning:`.
    pub warnings: Vec<String>,
    /// Notices (cache rebuilt, …).
    pub notices: Vec<String>,
    pub timings: StageTimings,
    pub counters: StageCounters,
    /// The `[[sweep]]` results (all sweeps, or those over the case of `--case`).
    #[serde(serialize_with = "serialize_sweeps")]
    pub sweeps: Vec<Arc<SweepResult>>,
    /// The `[[long_term]]` results (all sets, or those over the case of `--case`).
    #[serde(serialize_with = "serialize_long_terms")]
    pub long_term: Vec<Arc<LongTermResult>>,
    /// What the numbers were computed from (for figures and the workbench; not serialised).
    #[serde(skip)]
    pub artefacts: Artefacts,
}

/// The modes behind a run's basis.
#[derive(Debug, Clone)]
pub enum ModesArtefact {
    /// Solved here or loaded from the mode cache (and checked against K and M): the modal
    /// analysis with its assembly (K, M, the DOF map) and mode shapes.
    Solved(Arc<ModalAnalysis>),
    /// Read from another code's file (`[model] basis`): the file's modes with its node table.
    /// No assembly stands behind them.
    Imported(Arc<crate::modal::ImportedModes>),
}

impl ModesArtefact {
    /// Number of modes (imported: the flexible modes kept).
    pub fn len(&self) -> usize {
        match self {
            Self::Solved(a) => a.modes.len(),
            Self::Imported(m) => m.len(),
        }
    }

    /// True without modes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The modal analysis, for modes deckspec solved.
    pub fn solved(&self) -> Option<&ModalAnalysis> {
        match self {
            Self::Solved(a) => Some(a),
            Self::Imported(_) => None,
        }
    }

    /// The imported modes.
    pub fn imported(&self) -> Option<&crate::modal::ImportedModes> {
        match self {
            Self::Solved(_) => None,
            Self::Imported(m) => Some(m),
        }
    }

    /// The warnings and notes of the modes' source: the model's, the assembly's and the
    /// solve's, or the import's.
    pub fn warnings(&self) -> Vec<String> {
        match self {
            Self::Solved(a) => a.warnings.iter().map(ToString::to_string).collect(),
            Self::Imported(m) => m.messages(),
        }
    }

    /// Free DOFs of the assembled system (0 for imported modes: none was assembled).
    pub fn free_dofs(&self) -> usize {
        self.solved().map_or(0, |a| a.system.n())
    }

    /// Supported (fixed) DOFs of the assembled system (0 for imported modes).
    pub fn supported_dofs(&self) -> usize {
        self.solved().map_or(0, |a| a.topology.dofs.supported.len())
    }
}

/// The computed artefacts behind a [`RunResult`]: shared, immutable stage results that the
/// figure builders and the workbench read (curves are derived from these, never recomputed
/// from files).
#[derive(Debug, Clone)]
pub struct Artefacts {
    /// The model solved, or the one named beside imported modes (empty without one).
    pub model: Arc<Model>,
    /// The modes: solved (with their analysis) or imported (with the file's node table).
    pub modes: ModesArtefact,
    /// Flexible modes and the `[[output]]` coefficients.
    pub basis: Arc<ModalBasis>,
    /// The excitation of each case of [`RunResult::cases`], in the same order.
    pub excitations: Vec<Arc<ExcitationResult>>,
    /// The PSD engine of each case of [`RunResult::cases`], in the same order: the one the
    /// response stage built and reported from (its grid, the project's coverage policy);
    /// `None` for a response-spectrum case. Figures, the workbench and `deckspec export`
    /// read these; nothing rebuilds them.
    pub engines: Vec<Option<Arc<crate::response::psd::PsdEngine>>>,
    /// Damping ratio of each mode of `basis`.
    pub xi: Vec<f64>,
}

/// Two artefact sets are equal when they give the same numbers: same basis, damping and
/// excitations (the model and assembly are behind the basis; the engines are computed from
/// these and the coverage policy, and their numbers are in the cases).
impl PartialEq for Artefacts {
    fn eq(&self, other: &Self) -> bool {
        self.basis == other.basis && self.xi == other.xi && self.excitations == other.excitations
    }
}

fn serialize_sweeps<S: serde::Serializer>(v: &[Arc<SweepResult>], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|c| &**c))
}

fn serialize_long_terms<S: serde::Serializer>(v: &[Arc<LongTermResult>], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|c| &**c))
}

fn serialize_arcs<S: serde::Serializer>(v: &[Arc<CaseResult>], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|c| &**c))
}

/// What [`super::Pipeline::check`] found in a valid project.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Warnings, one line each (`file:line:col: warning: …`).
    pub warnings: Vec<String>,
    /// The mesh quality of the model's shells; `None` without shells.
    pub mesh_quality: Option<crate::element::MeshQuality>,
}
