//! The excitation stage: a case's base excitation from its specification and file texts (a
//! sea state on a vessel, a deck PSD, an amplitude or design spectrum), and the sea-case
//! helpers (spectrum, vessel, deck kernels, warnings) the sweeps and long-term sets share.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::excitation::base::{AmplitudeSpectrum, DeckPsd, DesignSpectrum};
use crate::excitation::deck::{
    DeckKernel, DeckOptions, DeckRequest, Vessel, deck_psd_from_kernels, wave_range,
};
use crate::excitation::parametric_vessel::{ParametricVessel, RollSpec};
use crate::excitation::rao::RaoTable;
use crate::excitation::tables::{
    LoadReport, parse_amplitude_spectrum, parse_deck_psd, parse_design_spectrum,
};
use crate::excitation::wave::WaveSpectrum;
use crate::modal::Directions;
use crate::project::file::{CaseKind, CaseSpec, Project, SpectrumName, VesselSpec};
use crate::project::{ExcitationFault, ProjectError};

/// Summary of a case's excitation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExcitationSummary {
    /// `sea`, `deck_psd`, `amplitude_spectrum` or `design_spectrum`.
    pub kind: &'static str,
    /// RMS base acceleration per direction (m/s², rad/s²) for PSD cases.
    pub rms: Option<Directions>,
    /// Largest amplitude (m/s², rad/s²) of an amplitude spectrum, or the largest Sa × direction
    /// scale of a design spectrum, per direction.
    pub peak: Option<Directions>,
    /// Frequency range of the table (rad/s).
    pub omega_range_rad_s: (f64, f64),
    /// Duration for the extremes (h), PSD cases.
    pub duration_h: Option<f64>,
    /// Sea-state figures of the wave spectrum (sea cases): Hs, Tp, Tz.
    pub sea: Option<crate::excitation::wave::SeaStateSummary>,
    /// What the file readers loaded.
    pub loads: Vec<LoadReport>,
    /// Warnings (validity of a parametric vessel, variance outside the RAO range, …).
    pub warnings: Vec<String>,
}

/// The base excitation of one case.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    Psd(DeckPsd),
    Amplitude(AmplitudeSpectrum),
    Design(DesignSpectrum),
}

/// Excitation stage output.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationResult {
    pub excitation: Excitation,
    pub summary: ExcitationSummary,
}

pub(crate) fn show(path: &Path) -> String {
    path.display().to_string()
}

/// A project-level file (spectrum, RAO, scatter table), refused unless it is a regular file
/// (checked again here: it may have been replaced since the project was loaded).
pub(crate) fn read(path: &Path) -> Result<String, ProjectError> {
    if let Err(why) = crate::project::file::regular_file(path) {
        let why = std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("file {why}"));
        return Err(ProjectError::io(path, "cannot read", why));
    }
    std::fs::read_to_string(path).map_err(|e| ProjectError::io(path, "cannot read", e))
}

/// Texts of the files a case refers to (for its hash and its parse).
pub fn case_files(case: &CaseSpec) -> Result<Vec<(PathBuf, String)>, ProjectError> {
    let path = match &case.kind {
        CaseKind::Sea { vessel: VesselSpec::Rao(p), .. }
        | CaseKind::DeckPsd { file: p, .. }
        | CaseKind::Amplitude { file: p }
        | CaseKind::Design { file: p } => p,
        CaseKind::Sea { .. } => return Ok(Vec::new()),
    };
    Ok(vec![(path.clone(), read(path)?)])
}

fn peaks(rows: &[[f64; 6]]) -> [f64; 6] {
    std::array::from_fn(|k| rows.iter().map(|r| r[k]).fold(0.0, f64::max))
}

/// The wave spectrum of a sea state.
pub fn sea_spectrum(
    sea: &crate::project::file::SeaSpec,
) -> Result<WaveSpectrum, crate::excitation::ExcitationError> {
    match sea.spectrum {
        SpectrumName::Jonswap => WaveSpectrum::jonswap(sea.hs, sea.tp, sea.gamma),
        SpectrumName::Pm => WaveSpectrum::pierson_moskowitz(sea.hs, sea.tp),
        SpectrumName::Torsethaugen => WaveSpectrum::torsethaugen(sea.hs, sea.tp),
    }
}

/// The vessel of a sea case: its RAO table (from `files`, the case's file texts) or its
/// parametric description.
pub fn case_vessel(
    project: &Project,
    case: &CaseSpec,
    files: &[(PathBuf, String)],
) -> Result<Vessel, ProjectError> {
    let head = format!("{}: [[case]] \"{}\"", project.at(case.loc), case.name);
    let case_err = |e: ExcitationFault| ProjectError::excitation(e).within(head.clone());
    let CaseKind::Sea { vessel, .. } = &case.kind else { return Err(case_err("not a sea case".into())) };
    match vessel {
        VesselSpec::Rao(_) => {
            let (name, t) = files.first().ok_or_else(|| case_err("RAO file not read".into()))?;
            Ok(Vessel::Table(RaoTable::parse(&show(name), t).map_err(ProjectError::excitation)?))
        }
        VesselSpec::Parametric(p) => {
            let roll = match (p.gm_m, p.roll_period_s) {
                (Some(gm), _) => RollSpec::Gm(gm),
                (None, Some(t)) => RollSpec::PeriodS(t),
                (None, None) => return Err(case_err("vessel: give gm_m or roll_period_s".into())),
            };
            let v = ParametricVessel::new(
                p.length_m,
                p.beam_m,
                p.draught_m,
                p.block_coefficient,
                roll,
                p.roll_damping,
            )
            .map_err(|e| ProjectError::excitation(e).within("vessel").within(head.clone()))?;
            Ok(Vessel::Parametric(v))
        }
    }
}

/// The deck request of a sea case (heading, speed, crane position); `None` for other kinds.
pub fn sea_request(case: &CaseSpec) -> Option<DeckRequest> {
    let CaseKind::Sea { crane_position_m, heading_deg, speed_kn, .. } = &case.kind else { return None };
    Some(DeckRequest {
        heading_rad: heading_deg.to_radians(),
        speed_m_s: speed_kn * crate::project::file::KNOT_M_S,
        point_m: *crane_position_m,
        spreading: None,
    })
}

/// A deck kernel with its direction weight.
pub type WeightedKernel = (DeckKernel, f64);

/// The deck kernel of a sea case (one long-crested direction, weight 1) on the wave range of
/// `spectrum` and `vessel`, and that range; the request is checked as `deck_psd` checks it.
pub fn sea_kernel(
    project: &Project,
    case: &CaseSpec,
    spectrum: &WaveSpectrum,
    vessel: &Vessel,
    request: &DeckRequest,
) -> Result<(WeightedKernel, (f64, f64)), ProjectError> {
    let case_err = |e: ExcitationFault| {
        ProjectError::excitation(e).within(format!("{}: [[case]] \"{}\"", project.at(case.loc), case.name))
    };
    let options = DeckOptions::default();
    let range = wave_range(spectrum, vessel, &options).map_err(|e| case_err(e.into()))?;
    let kernel = sea_kernel_on(project, case, vessel, request, range, options.n_wave)?;
    Ok(((kernel, 1.0), range))
}

/// The deck kernel of a sea case's request on the wave range `range` with `n` wave nodes (a
/// range shared by several sea states of one heading: [`crate::project::seastate`]); the request is
/// checked as [`sea_kernel`] checks it.
pub fn sea_kernel_on(
    project: &Project,
    case: &CaseSpec,
    vessel: &Vessel,
    request: &DeckRequest,
    range: (f64, f64),
    n: usize,
) -> Result<DeckKernel, ProjectError> {
    let case_err = |e: ExcitationFault| {
        ProjectError::excitation(e).within(format!("{}: [[case]] \"{}\"", project.at(case.loc), case.name))
    };
    if !(request.speed_m_s.is_finite() && request.speed_m_s >= 0.0) {
        return Err(case_err(
            format!("ship speed must be finite and ≥ 0 (got {})", request.speed_m_s).into(),
        ));
    }
    if !request.heading_rad.is_finite() || request.point_m.iter().any(|p| !p.is_finite()) {
        return Err(case_err("heading and deck point must be finite".into()));
    }
    DeckKernel::new(vessel, request.heading_rad, request.speed_m_s, request.point_m, range, n)
        .map_err(|e| case_err(e.into()))
}

/// A sea state's warnings that do not depend on the response: the parametric vessel's
/// validity for the speed, the peak period `tp_s` and the heading.
pub fn vessel_warnings(vessel: &Vessel, request: &DeckRequest, tp_s: f64) -> Vec<String> {
    let Vessel::Parametric(v) = vessel else { return Vec::new() };
    v.validity_warnings(request.speed_m_s)
        .into_iter()
        .chain(v.wave_validity_warning(tp_s, request.heading_rad))
        .map(|w| format!("parametric vessel outside its validity range: {w}"))
        .collect()
}

/// The warning for a wave variance fraction below 99 % inside the RAO range.
pub fn wave_fraction_warning(report_range: (f64, f64), fraction: f64) -> Option<String> {
    (fraction < 0.99).then(|| {
        format!(
            "the vessel's RAO range {:.3}–{:.3} rad/s holds only {:.1} % of the wave variance",
            report_range.0,
            report_range.1,
            100.0 * fraction
        )
    })
}

/// The deck PSD of a sea case on deck kernels built for its request and wave range (shared by
/// the points of a sweep with the same heading, speed and range), with the case's warnings:
/// the parametric vessel's validity and the wave variance outside the RAO range.
pub fn sea_deck_psd(
    project: &Project,
    case: &CaseSpec,
    spectrum: &WaveSpectrum,
    vessel: &Vessel,
    request: &DeckRequest,
    kernels: &[(DeckKernel, f64)],
    range: (f64, f64),
) -> Result<(DeckPsd, crate::excitation::deck::DeckReport, Vec<String>), ProjectError> {
    let case_err = |e: ExcitationFault| {
        ProjectError::excitation(e).within(format!("{}: [[case]] \"{}\"", project.at(case.loc), case.name))
    };
    let CaseKind::Sea { sea, .. } = &case.kind else { return Err(case_err("not a sea case".into())) };
    let mut warnings = vessel_warnings(vessel, request, sea.tp);
    let (psd, report) = deck_psd_from_kernels(spectrum, kernels, range, request, &DeckOptions::default())
        .map_err(|e| case_err(e.into()))?;
    warnings.extend(wave_fraction_warning(report.omega_wave_range, report.wave_variance_fraction));
    Ok((psd, report, warnings))
}

/// Excitation stage: the case's base excitation from its specification and file texts.
pub fn excitation_stage(
    project: &Project,
    case: &CaseSpec,
    files: &[(PathBuf, String)],
) -> Result<ExcitationResult, ProjectError> {
    let input = |e: ExcitationFault| ProjectError::excitation(e);
    let case_err = |e: ExcitationFault| {
        ProjectError::excitation(e).within(format!("{}: [[case]] \"{}\"", project.at(case.loc), case.name))
    };
    let text = || files.first().map(|(p, t)| (show(p), t.as_str()));
    let mut warnings = Vec::new();
    let summary =
        |kind, rms: Option<[f64; 6]>, peak: Option<[f64; 6]>, range, duration_h, sea, loads, warnings| {
            ExcitationSummary {
                kind,
                rms: rms.map(Directions::from_array),
                peak: peak.map(Directions::from_array),
                omega_range_rad_s: range,
                duration_h,
                sea,
                loads,
                warnings,
            }
        };
    match &case.kind {
        CaseKind::Sea { sea, duration_h, .. } => {
            let spectrum = sea_spectrum(sea).map_err(|e| case_err(e.into()))?;
            let vessel = case_vessel(project, case, files)?;
            let request = sea_request(case).ok_or_else(|| case_err("not a sea case".into()))?;
            let (kernel, range) = sea_kernel(project, case, &spectrum, &vessel, &request)?;
            let (psd, report, w) =
                sea_deck_psd(project, case, &spectrum, &vessel, &request, &[kernel], range)?;
            warnings.extend(w);
            let range = (psd.omega[0], psd.omega[psd.omega.len() - 1]);
            Ok(ExcitationResult {
                excitation: Excitation::Psd(psd),
                summary: summary(
                    "sea",
                    Some(report.rms),
                    None,
                    range,
                    Some(*duration_h),
                    Some(spectrum.summary()),
                    Vec::new(),
                    warnings,
                ),
            })
        }
        CaseKind::DeckPsd { duration_h, .. } => {
            let (name, t) = text().ok_or_else(|| case_err("deck PSD file not read".into()))?;
            let (psd, load) = parse_deck_psd(&name, t).map_err(|e| input(e.into()))?;
            let rms = std::array::from_fn(|k| psd.variance(k).max(0.0).sqrt());
            let range = (psd.omega[0], psd.omega[psd.omega.len() - 1]);
            Ok(ExcitationResult {
                excitation: Excitation::Psd(psd),
                summary: summary(
                    "deck_psd",
                    Some(rms),
                    None,
                    range,
                    Some(*duration_h),
                    None,
                    vec![load],
                    warnings,
                ),
            })
        }
        CaseKind::Amplitude { .. } => {
            let (name, t) = text().ok_or_else(|| case_err("amplitude spectrum not read".into()))?;
            let (a, load) = parse_amplitude_spectrum(&name, t).map_err(|e| input(e.into()))?;
            let range = (a.omega[0], a.omega[a.omega.len() - 1]);
            let peak = peaks(&a.amplitude);
            Ok(ExcitationResult {
                excitation: Excitation::Amplitude(a),
                summary: summary(
                    "amplitude_spectrum",
                    None,
                    Some(peak),
                    range,
                    None,
                    None,
                    vec![load],
                    warnings,
                ),
            })
        }
        CaseKind::Design { .. } => {
            let (name, t) = text().ok_or_else(|| case_err("design spectrum not read".into()))?;
            let (d, load) = parse_design_spectrum(&name, t).map_err(|e| input(e.into()))?;
            let top = d.sa.iter().flatten().copied().fold(0.0, f64::max);
            let peak = std::array::from_fn(|k| top * d.direction_scale[k]);
            let tp = &d.period_s;
            let range = (2.0 * std::f64::consts::PI / tp[tp.len() - 1], 2.0 * std::f64::consts::PI / tp[0]);
            Ok(ExcitationResult {
                excitation: Excitation::Design(d),
                summary: summary(
                    "design_spectrum",
                    None,
                    Some(peak),
                    range,
                    None,
                    None,
                    vec![load],
                    warnings,
                ),
            })
        }
    }
}
