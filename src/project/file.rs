//! The project file `project.toml`: strict parsing (unknown keys, wrong types and missing
//! files are errors with `file:line:col`) into a validated [`Project`] description.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use toml::Spanned;

use super::ProjectError;
use crate::model::{Dof, MassFormulation};
use crate::response::damping::Damping;
use crate::response::grid::CoveragePolicy;

/// Knots → m/s.
pub const KNOT_M_S: f64 = 1852.0 / 3600.0;

/// A position in `project.toml` (1-based), kept for messages; not part of any hash.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Loc {
    pub line: usize,
    pub col: usize,
}

/// The `[model]` table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSpec {
    /// The `.inp` file (resolved against the project folder); with `basis = "FILE"`, that
    /// modal result file (then [`ModelSpec::basis`] says so).
    pub file: PathBuf,
    /// `basis = "FILE"`: modes imported from a result file instead of solved (`file` is that
    /// file); `None` for `file = "…inp"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub basis: Option<BasisSpec>,
    /// Number of modes to solve.
    pub modes: usize,
    /// Node set on the deck: its supported nodes are the base.
    pub base: String,
    /// Base reference point (m); `None` = the centroid of the supported nodes
    /// ([`crate::modes::base_centroid`], as in `deckspec modes`).
    pub base_point_m: Option<[f64; 3]>,
    /// Mass formulation.
    pub mass: MassFormulation,
    /// `preload = { … }`: the static load case the modes are taken about
    /// ([`super::preload`]); `None`: the deck's own (if any).
    pub preload: Option<super::preload::PreloadSpec>,
    #[serde(skip)]
    pub loc: Loc,
}

/// `[model] basis = "FILE"`: how the imported modes are read (see `super::imported`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasisSpec {
    /// `units = …` for a `.frd`, `.f06` or `.pch` (they state none; `None`: SI, with a warning).
    pub units: Option<crate::input::modal::units::UnitsSpec>,
    /// `model = "….inp"`: the model the other code solved; its node and element sets and
    /// element types name the outputs, and for a `.frd`, `.f06` or `.pch` its mass gives the
    /// participation factors.
    pub model: Option<PathBuf>,
}

/// The wave spectrum of a sea case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpectrumName {
    Jonswap,
    Pm,
    Torsethaugen,
}

/// A sea state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeaSpec {
    /// Spectrum family.
    pub spectrum: SpectrumName,
    /// Significant wave height Hs (m).
    pub hs: f64,
    /// Peak period Tp (s).
    pub tp: f64,
    /// JONSWAP peak enhancement γ (default from Tp/√Hs).
    pub gamma: Option<f64>,
}

/// A parametric vessel table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParametricSpec {
    pub length_m: f64,
    pub beam_m: f64,
    pub draught_m: f64,
    pub block_coefficient: f64,
    pub gm_m: Option<f64>,
    pub roll_period_s: Option<f64>,
    /// Roll damping ratio ζ (default 0.05).
    #[serde(default = "default_roll_damping")]
    pub roll_damping: f64,
}

fn default_roll_damping() -> f64 {
    0.05
}

/// The vessel of a sea case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum VesselSpec {
    /// An RAO table (CSV).
    Rao(PathBuf),
    /// Main dimensions.
    Parametric(ParametricSpec),
}

/// What excites the deck in one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum CaseKind {
    /// Sea state + vessel → deck PSD.
    Sea {
        sea: SeaSpec,
        vessel: VesselSpec,
        crane_position_m: [f64; 3],
        heading_deg: f64,
        speed_kn: f64,
        duration_h: f64,
    },
    /// A given deck PSD file.
    DeckPsd { file: PathBuf, duration_h: f64 },
    /// A given acceleration amplitude spectrum (response-spectrum method).
    Amplitude { file: PathBuf },
    /// A given design response spectrum (response-spectrum method).
    Design { file: PathBuf },
}

/// One `[[case]]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseSpec {
    pub name: String,
    pub kind: CaseKind,
    #[serde(skip)]
    pub loc: Loc,
}

/// Quantity of an `[[output]]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputQuantity {
    /// Relative translation (m).
    Displacement,
    /// Relative rotation (rad).
    Rotation,
    /// Absolute acceleration (m/s², rad/s² for rotations).
    Acceleration,
    /// Support reaction at a base node (N, N·m).
    Reaction,
    /// Total base force and moment about the base point (N, N·m).
    BaseForce,
    /// Section force or moment of a beam or truss at an element end, in the element frame
    /// (N for n, vy, vz; N·m for t, my, mz).
    SectionForce,
    /// Membrane + bending stresses of a shell (S4, S4R, S3) at the element centroid: σxx, σyy,
    /// τxy on the bottom, mid and top surfaces in the element frame (Pa).
    ShellStress,
    /// Nominal axial stress of a two-node beam (B31, B33 with a `*BEAM SECTION` or `*BEAM
    /// GENERAL SECTION`) at a point (y, z) of its section at an element end, from the section
    /// forces and the section's A, I (Pa): σ = N/A + M_y z/I_yy − M_z y/I_zz about the
    /// centroid (`crate::outputs::beam_fibre_weights`).
    BeamStress,
}

/// A section-force component in the element frame (t along the axis from end 1 to end 2,
/// n1 = the section's 1-axis, n2 = t × n1): axial force (tension positive), the two shear
/// forces, torsion and the two bending moments. Forces on the positive face of a cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SectionComponent {
    /// Axial force along t (N).
    N,
    /// Shear force along n1 (N).
    Vy,
    /// Shear force along n2 (N).
    Vz,
    /// Torsion about t (N·m).
    T,
    /// Bending moment about n1 (N·m).
    My,
    /// Bending moment about n2 (N·m).
    Mz,
}

impl SectionComponent {
    /// All six, in the order of `crate::outputs::element_forces` (N, V1, V2, T, M1, M2).
    pub const ALL: [SectionComponent; 6] = [Self::N, Self::Vy, Self::Vz, Self::T, Self::My, Self::Mz];

    /// Position in [`Self::ALL`] (and in an element end's block of `element_forces`).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Label in output names: `N`, `Vy`, `Vz`, `T`, `My`, `Mz`.
    pub fn label(self) -> &'static str {
        ["N", "Vy", "Vz", "T", "My", "Mz"][self.index()]
    }
}

/// Where an output is taken.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum OutputTarget {
    /// A node by id.
    Node(u64),
    /// Every node of a node set.
    Nset(String),
    /// The base as a whole (`base_force`).
    Base,
    /// An element by id (`section_force`, `shell_stress`).
    Element(u64),
    /// Every element of an element set (`section_force`; the name as written).
    Elset(String),
}

/// One `[[output]]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputSpec {
    pub name: String,
    pub target: OutputTarget,
    pub quantity: OutputQuantity,
    /// The DOFs (components) wanted.
    pub dofs: Vec<Dof>,
    /// Section forces: the element ends wanted (1, 2); empty for other quantities.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub ends: Vec<u8>,
    /// Section forces: the components wanted; empty for other quantities.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub components: Vec<SectionComponent>,
    /// Section forces: the components were given explicitly (`component = …`), so a truss
    /// that cannot provide them is an error rather than reduced to its axial force.
    #[serde(skip)]
    pub components_given: bool,
    /// Beam stress: the point (y along n1, z along n2, m) of the section, from the node line.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point_m: Option<[f64; 2]>,
    /// Allowable value of every output of this entry, in its SI unit (m, rad, m/s², N, N·m):
    /// the critical-outputs ranking reports the expected maximum over it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<f64>,
    #[serde(skip)]
    pub loc: Loc,
}

/// The sea states of a `[[sweep]]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum SweepGrid {
    /// Hs (m) × Tp (s), at the case's heading.
    HsTp { hs_m: Vec<f64>, tp_s: Vec<f64> },
    /// Tp (s) × heading (deg), at the case's Hs.
    TpHeading { tp_s: Vec<f64>, heading_deg: Vec<f64> },
    /// The cells of a scatter-diagram CSV (Hs × Tp with probabilities), at the case's heading.
    Scatter { file: PathBuf },
}

/// One `[[sweep]]`: sea states run over a sea case's vessel, crane position, speed, duration
/// and spectrum family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSpec {
    pub name: String,
    /// The sea case swept (its name).
    pub case: String,
    pub grid: SweepGrid,
    #[serde(skip)]
    pub loc: Loc,
}

/// Largest number of sea states in one sweep.
pub const SWEEP_MAX_POINTS: usize = 10_000;

/// A whole, validated project.
#[derive(Debug, Clone, PartialEq)]
pub struct Project {
    /// The project folder.
    pub dir: PathBuf,
    /// `project.toml` as shown in messages.
    pub file: PathBuf,
    pub model: ModelSpec,
    pub damping: Damping,
    pub cases: Vec<CaseSpec>,
    pub outputs: Vec<OutputSpec>,
    pub coverage: CoveragePolicy,
    /// `[[sweep]]`s (none by default).
    pub sweeps: Vec<SweepSpec>,
    /// `[[long_term]]` sets (none by default; [`super::longterm`]).
    pub long_terms: Vec<super::longterm::LongTermSpec>,
}

impl Project {
    /// `project.toml:line:col` for messages.
    pub fn at(&self, loc: Loc) -> String {
        format!("{}:{}:{}", self.file.display(), loc.line, loc.col)
    }

    /// Every file the project refers to (model first), resolved against the project folder.
    pub fn referenced_files(&self) -> Vec<PathBuf> {
        let mut v = vec![self.model.file.clone()];
        if let Some(b) = &self.model.basis {
            v.extend(super::imported::companion_files(&self.model.file));
            v.extend(b.model.iter().cloned());
        }
        for c in &self.cases {
            match &c.kind {
                CaseKind::Sea { vessel: VesselSpec::Rao(p), .. }
                | CaseKind::DeckPsd { file: p, .. }
                | CaseKind::Amplitude { file: p }
                | CaseKind::Design { file: p } => v.push(p.clone()),
                CaseKind::Sea { .. } => {}
            }
        }
        for s in &self.sweeps {
            if let SweepGrid::Scatter { file } = &s.grid {
                v.push(file.clone());
            }
        }
        v.extend(self.long_terms.iter().map(|l| l.scatter.clone()));
        v
    }
}

// ---- raw (as written) ----

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProject {
    model: Spanned<RawModel>,
    damping: Spanned<RawDamping>,
    #[serde(rename = "case", default)]
    cases: Vec<Spanned<RawCase>>,
    #[serde(rename = "output", default)]
    outputs: Vec<Spanned<RawOutput>>,
    #[serde(default)]
    options: RawOptions,
    #[serde(rename = "sweep", default)]
    sweeps: Vec<Spanned<RawSweep>>,
    #[serde(rename = "long_term", default)]
    long_terms: Vec<Spanned<super::longterm::RawLongTerm>>,
    #[serde(rename = "sn_curve", default)]
    sn_curves: Vec<Spanned<super::longterm::RawSnCurve>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    name: String,
    case: Spanned<String>,
    hs: Option<Spanned<toml::Value>>,
    tp: Option<Spanned<toml::Value>>,
    heading_deg: Option<Spanned<toml::Value>>,
    scatter: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModel {
    file: Option<Spanned<String>>,
    basis: Option<Spanned<String>>,
    units: Option<Spanned<crate::input::modal::units::UnitsSpec>>,
    model: Option<Spanned<String>>,
    modes: Option<Spanned<usize>>,
    base: Option<String>,
    base_point: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    mass: MassFormulation,
    preload: Option<Spanned<super::preload::RawPreload>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRayleigh {
    fit: Option<Spanned<Vec<Spanned<Vec<f64>>>>>,
    a: Option<f64>,
    b: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDamping {
    rayleigh: Option<RawRayleigh>,
    constant: Option<f64>,
    per_mode: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: String,
    sea: Option<SeaSpec>,
    vessel: Option<Spanned<toml::Value>>,
    crane_position: Option<Spanned<Vec<f64>>>,
    heading_deg: Option<f64>,
    speed_kn: Option<f64>,
    duration_h: Option<f64>,
    deck_psd: Option<Spanned<String>>,
    amplitude_spectrum: Option<Spanned<String>>,
    design_spectrum: Option<Spanned<String>>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum DofName {
    Ux,
    Uy,
    Uz,
    Rx,
    Ry,
    Rz,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    name: String,
    node: Option<u64>,
    nset: Option<String>,
    element: Option<u64>,
    elset: Option<String>,
    quantity: OutputQuantity,
    dof: Option<DofName>,
    end: Option<u8>,
    component: Option<SectionComponent>,
    point: Option<Vec<f64>>,
    limit: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawOptions {
    coverage: Option<CoveragePolicy>,
}

// ---- errors with positions ----

fn loc_of(text: &str, offset: usize) -> Loc {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Loc { line, col }
}

/// Whether a (trimmed) line is a table header, `[name]` or `[[name]]` with an optional
/// comment after it (not the continuation line of a multi-line array such as `[1.0, 0.02],`).
fn is_header(line: &str) -> bool {
    let inner = line.strip_prefix("[[").or_else(|| line.strip_prefix('['));
    let Some(inner) = inner else { return false };
    let Some(close) = inner.find(']') else { return false };
    let (key, rest) = inner.split_at(close);
    let rest = rest.trim_start_matches(']').trim_start();
    !key.trim().is_empty()
        && key.chars().all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '"' | '\'' | ' ' | '\t'))
        && (rest.is_empty() || rest.starts_with('#'))
}

/// The table header (`[model]`, `[[case]]`, …) in force at `offset`: the header on the line
/// of `offset` itself (a serde error about a whole table, e.g. a missing key, points at its
/// header), else the last one above it.
fn table_at(text: &str, offset: usize) -> String {
    let offset = offset.min(text.len());
    let end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    text[..end].lines().rev().map(str::trim).find(|l| is_header(l)).map_or_else(
        || "the top level".to_string(),
        |l| {
            // `[[case]] # …]`: up to the brackets closing the header, not a bracket in the comment
            let close = l.find(']').map_or(l.len(), |i| i + l[i..].chars().take_while(|&c| c == ']').count());
            l[..close].to_string()
        },
    )
}

/// Rewrites serde's `unknown field `x`, expected one of …` as `unknown key "x" in [table] …`.
fn rewrite_message(msg: &str, table: &str) -> String {
    let msg = msg.trim_end();
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        if let Some((key, tail)) = rest.split_once('`') {
            let expected = tail.trim_start_matches(',').trim().replace('`', "");
            return format!("unknown key \"{key}\" in {table} ({expected})");
        }
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        if let Some((key, _)) = rest.split_once('`') {
            return format!("missing key \"{key}\" in {table}");
        }
    }
    msg.to_string()
}

pub(super) struct Ctx<'a> {
    pub(super) file: &'a Path,
    text: &'a str,
    dir: &'a Path,
}

impl Ctx<'_> {
    /// The `[[case]]` named by `name` (of the table `head`), or an error at the name listing
    /// the cases there are.
    pub(super) fn case_named<'c>(
        &self,
        head: &str,
        name: &Spanned<String>,
        cases: &'c [CaseSpec],
    ) -> Result<&'c CaseSpec, ProjectError> {
        let n = name.get_ref();
        cases.iter().find(|c| c.name == *n).ok_or_else(|| {
            self.err_at(
                &name.span(),
                format!(
                    "{head}: case: no [[case]] named \"{n}\" (cases: {})",
                    cases.iter().map(|c| format!("\"{}\"", c.name)).collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    pub(super) fn err_at(&self, span: &Range<usize>, message: impl std::fmt::Display) -> ProjectError {
        let l = loc_of(self.text, span.start);
        ProjectError::Input(format!("{}:{}:{}: {message}", self.file.display(), l.line, l.col))
    }

    pub(super) fn loc(&self, span: &Range<usize>) -> Loc {
        loc_of(self.text, span.start)
    }

    /// A fixed-length array of numbers: exactly `N` (a longer one is an error, never cut
    /// short), named `what` in the message, its form `form` (e.g. `[x, y, z] (m)`).
    fn numbers<const N: usize>(
        &self,
        what: &str,
        form: &str,
        v: &Spanned<Vec<f64>>,
    ) -> Result<[f64; N], ProjectError> {
        let a = v.get_ref();
        <[f64; N]>::try_from(a.as_slice()).map_err(|_| {
            self.err_at(&v.span(), format!("{what}: expected {N} numbers {form}, found {}", a.len()))
        })
    }

    /// A referenced file: must exist and be a regular file (a symbolic link to one is fine).
    pub(super) fn existing(&self, key: &str, value: &Spanned<String>) -> Result<PathBuf, ProjectError> {
        let rel = value.get_ref();
        let path = self.dir.join(rel);
        match regular_file(&path) {
            Ok(()) => Ok(path),
            Err(why) => {
                Err(self.err_at(&value.span(), format!("{key}: file \"{rel}\" {why} ({})", path.display())))
            }
        }
    }
}

/// `Ok` when `path` is a regular file (after following symbolic links); else why not, as the
/// end of a sentence `file "x" …`: "not found", "is a folder, not a file", "is not a regular
/// file (a character device)", "cannot be examined (…)". A device, FIFO or socket is refused
/// here: reading `/dev/zero` would never end, a FIFO would block the run.
pub fn regular_file(path: &Path) -> Result<(), String> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) if m.is_dir() => Err("is a folder, not a file".into()),
        Ok(m) => Err(format!("is not a regular file ({})", file_kind(m.file_type()))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(path).is_ok() {
                Err("not found (a symbolic link to a missing file)".into())
            } else {
                Err("not found".into())
            }
        }
        Err(e) => Err(format!("cannot be examined ({e})")),
    }
}

/// What a non-regular file is, in words.
fn file_kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a named pipe (FIFO)";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    let _ = t;
    "a special file"
}

fn finite_positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// Reads and validates `<dir>/project.toml`.
pub fn load(dir: &Path) -> Result<Project, ProjectError> {
    let file = dir.join("project.toml");
    let text = std::fs::read_to_string(&file)
        .map_err(|e| ProjectError::Input(format!("{}: cannot read: {e}", file.display())))?;
    parse(dir, &file, &text)
}

/// Parses project text `text` (shown as `file`; relative paths resolve against `dir`).
pub fn parse(dir: &Path, file: &Path, text: &str) -> Result<Project, ProjectError> {
    let raw: RawProject = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let l = loc_of(text, span.start);
        let table = table_at(text, span.start);
        ProjectError::Input(format!(
            "{}:{}:{}: {}",
            file.display(),
            l.line,
            l.col,
            rewrite_message(e.message(), &table)
        ))
    })?;
    let cx = Ctx { file, text, dir };

    let model_span = raw.model.span();
    let m = raw.model.into_inner();
    let (model_file, basis) = model_source(&cx, &model_span, &m)?;
    let modes = m.modes.as_ref().map_or(30, |n| *n.get_ref());
    if modes == 0 {
        return Err(cx.err_at(&model_span, "[model] modes must be at least 1"));
    }
    let base_point = match &m.base_point {
        Some(p) => {
            let p = cx.numbers::<3>("[model] base_point", "[x, y, z] (m)", p)?;
            if p.iter().any(|v| !v.is_finite()) {
                return Err(cx.err_at(&model_span, "[model] base_point must be three finite numbers (m)"));
            }
            Some(p)
        }
        None => None,
    };
    let preload = match &m.preload {
        Some(p) if basis.is_some() => {
            return Err(cx.err_at(
                &p.span(),
                "[model] preload applies to file = \"….inp\" only: imported modes (basis = \"FILE\") are taken as \
                 they are",
            ));
        }
        Some(p) => Some(super::preload::spec(&cx, p)?),
        None => None,
    };
    let model = ModelSpec {
        file: model_file,
        modes,
        base: m.base.unwrap_or_default(),
        basis,
        base_point_m: base_point,
        mass: m.mass,
        preload,
        loc: cx.loc(&model_span),
    };

    let damping = damping(&cx, &raw.damping)?;
    if let Damping::PerMode(v) = &damping {
        // with a basis file the number of modes is the file's (checked when it is read)
        if v.len() != modes && model.basis.is_none() {
            return Err(cx.err_at(
                &raw.damping.span(),
                format!("[damping] per_mode has {} ratios for modes = {modes}", v.len()),
            ));
        }
    }

    if raw.cases.is_empty() {
        return Err(ProjectError::Input(format!(
            "{}: no [[case]]: give at least one excitation case",
            file.display()
        )));
    }
    let mut cases: Vec<CaseSpec> = Vec::new();
    for c in &raw.cases {
        let case = case(&cx, c)?;
        if cases.iter().any(|o| o.name == case.name) {
            return Err(cx.err_at(&c.span(), format!("[[case]] \"{}\": duplicate case name", case.name)));
        }
        cases.push(case);
    }
    if raw.outputs.is_empty() {
        return Err(ProjectError::Input(format!(
            "{}: no [[output]]: name at least one output",
            file.display()
        )));
    }
    let mut outputs: Vec<OutputSpec> = Vec::new();
    for o in &raw.outputs {
        let out = output(&cx, o)?;
        if outputs.iter().any(|x| x.name == out.name) {
            return Err(cx.err_at(&o.span(), format!("[[output]] \"{}\": duplicate output name", out.name)));
        }
        outputs.push(out);
    }
    let mut sweeps: Vec<SweepSpec> = Vec::new();
    for s in &raw.sweeps {
        let sw = sweep(&cx, s, &cases)?;
        if sweeps.iter().any(|x| x.name == sw.name) {
            return Err(cx.err_at(&s.span(), format!("[[sweep]] \"{}\": duplicate sweep name", sw.name)));
        }
        sweeps.push(sw);
    }
    let sn_curves = super::longterm::sn_curves(&cx, &raw.sn_curves)?;
    let mut long_terms: Vec<super::longterm::LongTermSpec> = Vec::new();
    for l in &raw.long_terms {
        let spec = super::longterm::spec(&cx, l, &cases, &outputs, &sn_curves)?;
        if long_terms.iter().any(|x| x.name == spec.name) {
            return Err(
                cx.err_at(&l.span(), format!("[[long_term]] \"{}\": duplicate long-term name", spec.name))
            );
        }
        long_terms.push(spec);
    }
    Ok(Project {
        dir: dir.to_path_buf(),
        file: file.to_path_buf(),
        model,
        damping,
        cases,
        outputs,
        coverage: raw.options.coverage.unwrap_or_default(),
        sweeps,
        long_terms,
    })
}

/// The model file or the basis file of `[model]`: exactly one of `file` and `basis`; `units`
/// and `model` go with `basis` only, `modes` and `base` with `file` only (`base` required).
fn model_source(
    cx: &Ctx,
    span: &Range<usize>,
    m: &RawModel,
) -> Result<(PathBuf, Option<BasisSpec>), ProjectError> {
    let Some(b) = &m.basis else {
        let Some(f) = &m.file else {
            return Err(cx.err_at(
                span,
                "[model]: give file = \"….inp\" (a model deckspec solves) or basis = \"FILE\" (modes from \
                 deckspec.basis/1 JSON, a CalculiX .frd or a Nastran .f06/.pch)",
            ));
        };
        if let Some(u) = &m.units {
            return Err(cx.err_at(&u.span(), "[model] units applies to basis = \"FILE\" only"));
        }
        if let Some(x) = &m.model {
            return Err(cx.err_at(
                &x.span(),
                "[model] model applies to basis = \"FILE\" only (the model solved here is file = …)",
            ));
        }
        if m.base.is_none() {
            return Err(cx.err_at(span, "missing key \"base\" in [model]"));
        }
        return Ok((cx.existing("[model] file", f)?, None));
    };
    if let Some(f) = &m.file {
        return Err(cx.err_at(
            &f.span(),
            "[model]: give either file = \"….inp\" (deckspec solves the modes) or basis = \"FILE\" (imported \
             modes), not both",
        ));
    }
    if let Some(n) = &m.modes {
        return Err(cx.err_at(
            &n.span(),
            "[model] modes applies to file = \"….inp\" only: with basis = \"FILE\" the modes are the file's",
        ));
    }
    if m.base.is_some() {
        return Err(cx.err_at(
            span,
            "[model] base applies to file = \"….inp\" only: with basis = \"FILE\" the base reference point is \
             the file's (or base_point = [x, y, z])",
        ));
    }
    let path = cx.existing("[model] basis", b)?;
    let json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let units = match &m.units {
        Some(u) if json => {
            return Err(cx.err_at(
                &u.span(),
                "[model] units: a deckspec.basis/1 file states its own units (units = … is for .frd, .f06, .pch)",
            ));
        }
        Some(u) => {
            u.get_ref().resolve().map_err(|e| cx.err_at(&u.span(), format!("[model] units: {e}")))?;
            Some(u.get_ref().clone())
        }
        None => None,
    };
    let model = m.model.as_ref().map(|x| cx.existing("[model] model", x)).transpose()?;
    Ok((path, Some(BasisSpec { units, model })))
}

/// Values of a sweep axis: a TOML array of numbers or a `"start:step:stop"` string
/// (inclusive), strictly increasing, finite; `positive` for Hs and Tp.
fn sweep_values(
    cx: &Ctx,
    head: &str,
    key: &str,
    unit: &str,
    v: &Spanned<toml::Value>,
    positive: bool,
) -> Result<Vec<f64>, ProjectError> {
    let err = |m: String| cx.err_at(&v.span(), format!("{head} {key}: {m}"));
    let values: Vec<f64> = match v.get_ref() {
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .map(|(i, x)| match x {
                toml::Value::Float(f) => Ok(*f),
                toml::Value::Integer(n) => Ok(*n as f64),
                other => Err(err(format!(
                    "element {} is a {}, expected a number ({unit})",
                    i + 1,
                    other.type_str()
                ))),
            })
            .collect::<Result<_, _>>()?,
        toml::Value::String(r) => crate::excitation::sea_state::parse_values(key, r).map_err(|e| {
            let m = e.to_string();
            err(m.strip_prefix(&format!("{key}: ")).unwrap_or(&m).to_string())
        })?,
        other => {
            return Err(err(format!(
                "expected an array of numbers ({unit}) or a \"start:step:stop\" string, found a {}",
                other.type_str()
            )));
        }
    };
    if values.is_empty() {
        return Err(err("no values".into()));
    }
    if let Some(x) = values.iter().find(|x| !x.is_finite() || (positive && **x <= 0.0)) {
        let need = if positive { "finite and > 0" } else { "finite" };
        return Err(err(format!("value {x} {unit} must be {need}")));
    }
    if let Some((a, b)) = values.windows(2).map(|w| (w[0], w[1])).find(|(a, b)| b <= a) {
        return Err(err(format!("values must increase strictly ({a} then {b})")));
    }
    Ok(values)
}

fn sweep(cx: &Ctx, s: &Spanned<RawSweep>, cases: &[CaseSpec]) -> Result<SweepSpec, ProjectError> {
    let span = s.span();
    let r = s.get_ref();
    let head = format!("[[sweep]] \"{}\"", r.name);
    let case_name = r.case.get_ref();
    let case = cx.case_named(&head, &r.case, cases)?;
    if !matches!(case.kind, CaseKind::Sea { .. }) {
        return Err(cx.err_at(
            &r.case.span(),
            format!("{head}: case \"{case_name}\" is not a sea case (sea + vessel): nothing to sweep"),
        ));
    }
    let grid = match (&r.hs, &r.tp, &r.heading_deg, &r.scatter) {
        (Some(hs), Some(tp), None, None) => SweepGrid::HsTp {
            hs_m: sweep_values(cx, &head, "hs", "m", hs, true)?,
            tp_s: sweep_values(cx, &head, "tp", "s", tp, true)?,
        },
        (None, Some(tp), Some(h), None) => SweepGrid::TpHeading {
            tp_s: sweep_values(cx, &head, "tp", "s", tp, true)?,
            heading_deg: sweep_values(cx, &head, "heading_deg", "deg", h, false)?,
        },
        (None, None, None, Some(f)) => {
            SweepGrid::Scatter { file: cx.existing(&format!("{head} scatter"), f)? }
        }
        _ => {
            return Err(cx.err_at(
                &span,
                format!(
                    "{head}: give hs and tp (an Hs × Tp grid), tp and heading_deg (a Tp × heading grid), \
                     or scatter (a scatter-diagram CSV)"
                ),
            ));
        }
    };
    let n = match &grid {
        SweepGrid::HsTp { hs_m, tp_s } => hs_m.len() * tp_s.len(),
        SweepGrid::TpHeading { tp_s, heading_deg } => tp_s.len() * heading_deg.len(),
        SweepGrid::Scatter { .. } => 0,
    };
    if n > SWEEP_MAX_POINTS {
        return Err(cx.err_at(&span, format!("{head}: {n} sea states, more than {SWEEP_MAX_POINTS}")));
    }
    Ok(SweepSpec { name: r.name.clone(), case: case_name.clone(), grid, loc: cx.loc(&span) })
}

fn damping(cx: &Ctx, d: &Spanned<RawDamping>) -> Result<Damping, ProjectError> {
    let span = d.span();
    let r = d.get_ref();
    let given = usize::from(r.rayleigh.is_some())
        + usize::from(r.constant.is_some())
        + usize::from(r.per_mode.is_some());
    if given != 1 {
        return Err(cx.err_at(&span, "[damping]: give exactly one of rayleigh, constant, per_mode"));
    }
    if let Some(ray) = &r.rayleigh {
        let fit = match &ray.fit {
            Some(pairs) => {
                let form = "[[f1_hz, xi1], [f2_hz, xi2]]";
                let p = pairs.get_ref();
                if p.len() != 2 {
                    return Err(cx.err_at(
                        &pairs.span(),
                        format!("[damping] rayleigh fit: expected 2 pairs {form}, found {}", p.len()),
                    ));
                }
                let what = |i: usize| format!("[damping] rayleigh fit: pair {}", i + 1);
                Some([
                    cx.numbers::<2>(&what(0), "[f_hz, xi]", &p[0])?,
                    cx.numbers::<2>(&what(1), "[f_hz, xi]", &p[1])?,
                ])
            }
            None => None,
        };
        return match (fit, ray.a, ray.b) {
            (Some([[f1, x1], [f2, x2]]), None, None) => {
                crate::response::damping::rayleigh_fit(f1, x1, f2, x2).map_err(|e| cx.err_at(&span, e))?;
                Ok(Damping::RayleighFit { f1_hz: f1, xi1: x1, f2_hz: f2, xi2: x2 })
            }
            (None, Some(a), Some(b)) if a.is_finite() && b.is_finite() => Ok(Damping::Rayleigh { a, b }),
            _ => Err(cx.err_at(
                &span,
                "[damping] rayleigh: give either fit = [[f1_hz, xi1], [f2_hz, xi2]] or both a (1/s) and b (s), finite",
            )),
        };
    }
    if let Some(x) = r.constant {
        if !(x.is_finite() && x > 0.0 && x < 1.0) {
            return Err(cx.err_at(&span, format!("[damping] constant = {x}: the ratio must lie in (0, 1)")));
        }
        return Ok(Damping::Constant(x));
    }
    let v = r.per_mode.clone().unwrap_or_default();
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !(x.is_finite() && **x > 0.0 && **x < 1.0)) {
        return Err(cx.err_at(&span, format!("[damping] per_mode[{i}] = {x}: the ratio must lie in (0, 1)")));
    }
    Ok(Damping::PerMode(v))
}

fn case(cx: &Ctx, c: &Spanned<RawCase>) -> Result<CaseSpec, ProjectError> {
    let span = c.span();
    let r = c.get_ref();
    let head = format!("[[case]] \"{}\"", r.name);
    let err = |msg: String| cx.err_at(&span, format!("{head}: {msg}"));
    let forms = usize::from(r.sea.is_some())
        + usize::from(r.deck_psd.is_some())
        + usize::from(r.amplitude_spectrum.is_some())
        + usize::from(r.design_spectrum.is_some());
    if forms != 1 {
        return Err(err(
            "give exactly one of sea (with vessel), deck_psd, amplitude_spectrum, design_spectrum".into(),
        ));
    }
    let duration = |need: bool| -> Result<f64, ProjectError> {
        match r.duration_h {
            Some(d) if finite_positive(d) => Ok(d),
            Some(d) => Err(err(format!("duration_h = {d} must be finite and > 0"))),
            None if need => Err(err("missing key \"duration_h\" (hours, for the extremes)".into())),
            None => Ok(0.0),
        }
    };
    let sea_only = |present: bool, key: &str| -> Result<(), ProjectError> {
        if present && r.sea.is_none() { Err(err(format!("{key} applies to sea cases only"))) } else { Ok(()) }
    };
    sea_only(r.vessel.is_some(), "vessel")?;
    sea_only(r.crane_position.is_some(), "crane_position")?;
    sea_only(r.heading_deg.is_some(), "heading_deg")?;
    sea_only(r.speed_kn.is_some(), "speed_kn")?;
    let kind = if let Some(sea) = &r.sea {
        if !finite_positive(sea.hs) || !finite_positive(sea.tp) {
            return Err(err(format!("sea: hs = {} m and tp = {} s must be finite and > 0", sea.hs, sea.tp)));
        }
        if sea.gamma.is_some() && sea.spectrum != SpectrumName::Jonswap {
            return Err(err("sea: gamma applies to spectrum = \"jonswap\" only".into()));
        }
        let Some(v) = &r.vessel else {
            return Err(err("missing key \"vessel\" (RAO csv or parametric table)".into()));
        };
        let vessel = match v.get_ref() {
            toml::Value::String(s) => {
                VesselSpec::Rao(cx.existing(&format!("{head} vessel"), &Spanned::new(v.span(), s.clone()))?)
            }
            toml::Value::Table(t) => {
                let p: ParametricSpec =
                    toml::Value::Table(t.clone()).try_into().map_err(|e: toml::de::Error| {
                        cx.err_at(
                            &v.span(),
                            format!("{head} vessel: {}", rewrite_message(e.message(), "the vessel table")),
                        )
                    })?;
                if p.gm_m.is_some() == p.roll_period_s.is_some() {
                    return Err(cx.err_at(
                        &v.span(),
                        format!("{head} vessel: give exactly one of gm_m and roll_period_s"),
                    ));
                }
                VesselSpec::Parametric(p)
            }
            _ => {
                return Err(cx.err_at(
                    &v.span(),
                    format!("{head} vessel: expected an RAO file name or a parametric vessel table"),
                ));
            }
        };
        let Some(crane_position) = &r.crane_position else {
            return Err(err(
                "missing key \"crane_position\" ([x, y, z] m from the vessel's reference point)".into(),
            ));
        };
        let crane_position_m =
            cx.numbers::<3>(&format!("{head}: crane_position"), "[x, y, z] (m)", crane_position)?;
        let heading_deg = r.heading_deg.ok_or_else(|| err("missing key \"heading_deg\"".into()))?;
        let speed_kn = r.speed_kn.unwrap_or(0.0);
        if !(heading_deg.is_finite() && speed_kn.is_finite() && speed_kn >= 0.0)
            || crane_position_m.iter().any(|x| !x.is_finite())
        {
            return Err(err("heading_deg, speed_kn (≥ 0) and crane_position must be finite".into()));
        }
        CaseKind::Sea {
            sea: sea.clone(),
            vessel,
            crane_position_m,
            heading_deg,
            speed_kn,
            duration_h: duration(true)?,
        }
    } else if let Some(f) = &r.deck_psd {
        CaseKind::DeckPsd { file: cx.existing(&format!("{head} deck_psd"), f)?, duration_h: duration(true)? }
    } else if let Some(f) = &r.amplitude_spectrum {
        duration(false)?;
        CaseKind::Amplitude { file: cx.existing(&format!("{head} amplitude_spectrum"), f)? }
    } else {
        duration(false)?;
        let f = r.design_spectrum.as_ref().ok_or_else(|| err("no excitation".into()))?;
        CaseKind::Design { file: cx.existing(&format!("{head} design_spectrum"), f)? }
    };
    Ok(CaseSpec { name: r.name.clone(), kind, loc: cx.loc(&span) })
}

fn output(cx: &Ctx, o: &Spanned<RawOutput>) -> Result<OutputSpec, ProjectError> {
    let span = o.span();
    let r = o.get_ref();
    let err = |msg: &str| cx.err_at(&span, format!("[[output]] \"{}\": {msg}", r.name));
    if let Some(l) = r.limit {
        if !finite_positive(l) {
            return Err(err(&format!("limit = {l} must be finite and > 0 (in the output's SI unit)")));
        }
    }
    if r.point.is_some() && r.quantity != OutputQuantity::BeamStress {
        return Err(err("point applies to quantity = \"beam_stress\" only"));
    }
    if r.quantity == OutputQuantity::SectionForce {
        return section_force_output(r, err, cx.loc(&span));
    }
    if r.quantity == OutputQuantity::ShellStress {
        return shell_stress_output(r, err, cx.loc(&span));
    }
    if r.quantity == OutputQuantity::BeamStress {
        return beam_stress_output(r, err, cx.loc(&span));
    }
    if r.element.is_some() || r.elset.is_some() || r.end.is_some() || r.component.is_some() {
        return Err(err(
            "element and elset apply to quantity = \"section_force\", \"shell_stress\" or \"beam_stress\" \
             only; end to \"section_force\" and \"beam_stress\"; component to \"section_force\" only",
        ));
    }
    let target = match (r.node, &r.nset, r.quantity) {
        (None, None, OutputQuantity::BaseForce) => OutputTarget::Base,
        (_, _, OutputQuantity::BaseForce) => return Err(err("base_force takes neither node nor nset")),
        (Some(n), None, _) => OutputTarget::Node(n),
        (None, Some(s), _) => OutputTarget::Nset(s.clone()),
        _ => return Err(err("give exactly one of node (id) and nset")),
    };
    let dofs = match (r.dof, r.quantity) {
        (Some(d), OutputQuantity::Displacement) if (d as usize) >= 3 => {
            return Err(err("displacement takes dof ux, uy or uz (rotations: quantity = \"rotation\")"));
        }
        (Some(d), OutputQuantity::Rotation) if (d as usize) < 3 => {
            return Err(err("rotation takes dof rx, ry or rz"));
        }
        (Some(d), _) => vec![Dof::ALL[d as usize]],
        (None, OutputQuantity::Rotation) => Dof::ALL[3..].to_vec(),
        (None, OutputQuantity::BaseForce) => Dof::ALL.to_vec(),
        (None, _) => Dof::ALL[..3].to_vec(),
    };
    let rotations = dofs.iter().filter(|d| d.index() >= 3).count();
    if r.limit.is_some() && rotations > 0 && rotations < dofs.len() {
        return Err(err(
            "limit: the components of this output have different units (forces and moments); choose one \
             with dof = …, or give one [[output]] per unit",
        ));
    }
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: r.quantity,
        dofs,
        ends: Vec::new(),
        components: Vec::new(),
        components_given: false,
        point_m: None,
        limit: r.limit,
        loc: cx.loc(&span),
    })
}

/// `quantity = "shell_stress"`: element or elset; all nine components (σxx, σyy, τxy at the
/// bottom, mid and top surfaces), one unit (Pa), so a limit applies to each.
fn shell_stress_output(
    r: &RawOutput,
    err: impl Fn(&str) -> ProjectError,
    loc: Loc,
) -> Result<OutputSpec, ProjectError> {
    if r.node.is_some() || r.nset.is_some() || r.dof.is_some() || r.end.is_some() || r.component.is_some() {
        return Err(err(
            "shell_stress takes element or elset only (not node, nset, dof, end or component): it gives \
             sxx, syy, txy at the bottom, mid and top surfaces",
        ));
    }
    let target = match (r.element, &r.elset) {
        (Some(e), None) => OutputTarget::Element(e),
        (None, Some(s)) => OutputTarget::Elset(s.clone()),
        _ => return Err(err("shell_stress: give exactly one of element (id) and elset")),
    };
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: OutputQuantity::ShellStress,
        dofs: Vec::new(),
        ends: Vec::new(),
        components: Vec::new(),
        components_given: false,
        point_m: None,
        limit: r.limit,
        loc,
    })
}

/// `quantity = "beam_stress"`: element or elset, the section point `point = [y, z]` (m,
/// required), optional end (1 | 2, default both). One unit (Pa), so a limit applies to each.
fn beam_stress_output(
    r: &RawOutput,
    err: impl Fn(&str) -> ProjectError,
    loc: Loc,
) -> Result<OutputSpec, ProjectError> {
    if r.node.is_some() || r.nset.is_some() || r.dof.is_some() || r.component.is_some() {
        return Err(err(
            "beam_stress takes element or elset, point and end (not node, nset, dof or component): it gives \
             the nominal axial stress at the section point",
        ));
    }
    let target = match (r.element, &r.elset) {
        (Some(e), None) => OutputTarget::Element(e),
        (None, Some(s)) => OutputTarget::Elset(s.clone()),
        _ => return Err(err("beam_stress: give exactly one of element (id) and elset")),
    };
    let point = match r.point.as_deref() {
        None => {
            return Err(err(
                "beam_stress: give point = [y, z], the section point (m) along the section axes n1, n2 from \
                 the beam's node line",
            ));
        }
        Some(&[y, z]) if y.is_finite() && z.is_finite() => [y, z],
        Some(p) => {
            return Err(err(&format!(
                "point = {p:?}: expected two finite numbers [y, z] (m) along the section axes n1, n2"
            )));
        }
    };
    let ends = match r.end {
        None => vec![1, 2],
        Some(e @ (1 | 2)) => vec![e],
        Some(e) => return Err(err(&format!("end = {e}: an element end is 1 or 2"))),
    };
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: OutputQuantity::BeamStress,
        dofs: Vec::new(),
        ends,
        components: Vec::new(),
        components_given: false,
        point_m: Some(point),
        limit: r.limit,
        loc,
    })
}

/// `quantity = "section_force"`: element or elset, optional end (1 | 2, default both) and
/// component (default all six).
fn section_force_output(
    r: &RawOutput,
    err: impl Fn(&str) -> ProjectError,
    loc: Loc,
) -> Result<OutputSpec, ProjectError> {
    if r.node.is_some() || r.nset.is_some() || r.dof.is_some() {
        return Err(err(
            "section_force takes element or elset (not node, nset or dof); choose the component with \
             component = \"n\" | \"vy\" | \"vz\" | \"t\" | \"my\" | \"mz\"",
        ));
    }
    let target = match (r.element, &r.elset) {
        (Some(e), None) => OutputTarget::Element(e),
        (None, Some(s)) => OutputTarget::Elset(s.clone()),
        _ => return Err(err("section_force: give exactly one of element (id) and elset")),
    };
    let ends = match r.end {
        None => vec![1, 2],
        Some(e @ (1 | 2)) => vec![e],
        Some(e) => return Err(err(&format!("end = {e}: an element end is 1 or 2"))),
    };
    let components = r.component.map_or_else(|| SectionComponent::ALL.to_vec(), |c| vec![c]);
    if r.limit.is_some() && r.component.is_none() {
        return Err(err(
            "limit: the six section components have different units (N and N·m); choose one with \
             component = …",
        ));
    }
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: OutputQuantity::SectionForce,
        dofs: Vec::new(),
        ends,
        components,
        components_given: r.component.is_some(),
        point_m: None,
        limit: r.limit,
        loc,
    })
}
