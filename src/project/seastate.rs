//! The sea-state evaluator shared by the sweep stage ([`super::sweep`]) and the long-term
//! stage ([`super::longterm`]): many sea states of one sea case (its vessel, crane position,
//! speed and spectrum family, with Hs, Tp and the heading put in) on one modal basis and
//! damping, giving each state's response moments λ₀, λ₁, λ₂, λ₄ and mean per output, its
//! warnings and, when asked, its structure/excitation overlap.
//!
//! # One table per heading, moments as dot products
//! The deck PSD is linear in the wave spectrum: for one heading, speed and vessel the
//! deck-motion kernel maps the spectrum's values at the wave nodes to the deck table's rows
//! linearly, the engine interpolates the rows linearly, and a moment is a linear functional
//! of the interpolant on the integration grid. So the states of one heading share
//! - **one wave range**: the union of their own ranges (each the spectrum's support
//!   0.3–20 ωp cut to the RAO range), on a wave grid no coarser than the finest of their own
//!   grids (`n_wave` = 2,000 points over the narrowest range): every state is resolved at
//!   least as finely as in its own run, and the range covers each state's own;
//! - **one deck kernel and encounter table**: the union range's kernel on as many
//!   encounter rows as wave nodes (as a case does);
//! - **one integration grid**: the engine's grid for that table (its rows, the background
//!   and a peak cluster per mode; it depends on the table's frequencies only);
//! - **one set of moment weights** per output ([`MomentWeights`]): each state then costs one
//!   dot product of its spectrum values with the weights per output and moment.
//!
//! The moments equal those of [`PsdEngine`] on the state's deck PSD on the shared table to
//! rounding (tested to 1e-10). They differ from a state's own run (its own range and table)
//! by the discretisation change only, within the engine's grid-convergence tolerance
//! (tested on b570). The mean does not depend on the spectrum.
//!
//! # What a state still does itself
//! Its spectrum values at the wave nodes; its warnings (the parametric vessel's validity,
//! the wave variance outside the RAO range, coverage = clamp); at the **corner** states (the
//! callers name them: the extremes of their two axes per heading, see [`super::sweep`]) the
//! engine's grid-convergence check on the shared grid with its own deck PSD; and, for a
//! sweep, the overlap, which is not linear in the spectrum (a minimum of two normalised
//! densities), on its deck PSD on the shared table.

use rayon::prelude::*;

use super::file::{CaseKind, CaseSpec, Project};
use super::stage::excitation::{
    case_vessel, sea_kernel_on, sea_request, sea_spectrum, vessel_warnings, wave_fraction_warning,
};
use super::stage::response::clamp_warnings;
use super::{ExcitationFault, ProjectError};
use crate::excitation::base::G;
use crate::excitation::deck::{
    DeckKernel, DeckOptions, DeckRequest, DepositTerm, support_variance, table_from_terms, wave_range,
};
use crate::excitation::wave::WaveSpectrum;
use crate::modal::ModalBasis;
use crate::response::Stat;
use crate::response::grid::{FrequencyGrid, GridOptions};
use crate::response::overlap::structure_overlap;
use crate::response::psd::weights::MomentWeights;
use crate::response::psd::{PsdOptions, grid_convergence, integration_grid, mean_response};
use crate::response::stats::Moments;

#[cfg(doc)]
use crate::response::psd::PsdEngine;

/// Largest wave grid of one heading, in multiples of a case's 2,000 points (a heading whose
/// states' ranges differ more than this is resolved at the cap, with a warning).
const MAX_GRID_FACTOR: usize = 8;

/// What the evaluator computes besides the moments.
#[derive(Debug, Clone, Copy)]
pub struct Want<'a> {
    /// Indices (into the states) of the corner states: the grid-convergence check.
    pub corners: &'a [usize],
    /// The structure/excitation overlap of every state.
    pub overlap: bool,
}

/// One state's results.
#[derive(Debug, Clone)]
pub struct StateOutcome {
    /// λ₀, λ₁, λ₂, λ₄ per basis output.
    pub moments: Vec<Moments>,
    /// Mean per basis output.
    pub mean: Vec<f64>,
    /// Structure/excitation overlap (all directions, %), when asked.
    pub overlap_percent: Option<Stat>,
    pub warnings: Vec<String>,
}

/// The results of all states (in the order given) and what was shared.
#[derive(Debug, Clone)]
pub struct SeaStateRun {
    pub states: Vec<StateOutcome>,
    /// Deck kernels built: one per heading.
    pub deck_kernels: usize,
}

impl SeaStateRun {
    /// The states' distinct warnings, in the order they first appear, each followed by the
    /// number of states it came from: `"… (n of N sea states)"`.
    pub fn counted_warnings(&self) -> Vec<String> {
        let mut counted: Vec<(&str, usize)> = Vec::new();
        for w in self.states.iter().flat_map(|s| &s.warnings) {
            match counted.iter_mut().find(|(x, _)| x == w) {
                Some((_, n)) => *n += 1,
                None => counted.push((w, 1)),
            }
        }
        counted.into_iter().map(|(w, n)| format!("{w} ({n} of {} sea states)", self.states.len())).collect()
    }
}

struct Prepared {
    case: CaseSpec,
    spectrum: WaveSpectrum,
    request: DeckRequest,
    range: (f64, f64),
}

/// The shared table of one heading.
struct Heading {
    /// The kernel (one long-crested direction, weight 1).
    kernels: [(DeckKernel, f64); 1],
    /// Its deposit, rows, row spacing and mean: a state's deck PSD on the shared table.
    terms: Vec<DepositTerm>,
    rows: usize,
    h: f64,
    mean_exc: [f64; 6],
    grid: FrequencyGrid,
    weights: MomentWeights,
    mean: Vec<f64>,
    warnings: Vec<String>,
}

/// The spectrum at the wave nodes `omega`, zero outside `range`.
fn masked(spectrum: &WaveSpectrum, (lo, hi): (f64, f64), omega: &[f64]) -> Vec<f64> {
    omega.iter().map(|&w| if w >= lo && w <= hi { spectrum.density(w) } else { 0.0 }).collect()
}

/// The case `case` with Hs, Tp and the heading of a sea state put in (the other fields kept;
/// a JONSWAP case's explicit γ too).
pub fn state_case(case: &CaseSpec, hs_m: f64, tp_s: f64, heading: f64) -> CaseSpec {
    let mut c = case.clone();
    if let CaseKind::Sea { sea, heading_deg, .. } = &mut c.kind {
        sea.hs = hs_m;
        sea.tp = tp_s;
        *heading_deg = heading;
    }
    c
}

/// Evaluates the sea states `states` (each `case` with its Hs, Tp and heading put in:
/// [`state_case`]) of the sea case `case` (`files`: its file texts) on `basis` with damping
/// `xi`. `at(i, e)` puts state i's name on an error.
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    project: &Project,
    case: &CaseSpec,
    files: &[(std::path::PathBuf, String)],
    states: &[CaseSpec],
    basis: &ModalBasis,
    xi: &[f64],
    want: Want<'_>,
    at: &(dyn Fn(usize, ProjectError) -> ProjectError + Sync),
) -> Result<SeaStateRun, ProjectError> {
    let case_err = |c: &CaseSpec, e: ExcitationFault| {
        ProjectError::excitation(e).within(format!("{}: [[case]] \"{}\"", project.at(c.loc), c.name))
    };
    let vessel = case_vessel(project, case, files)?;
    let defaults = DeckOptions::default();
    let prepared = states
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let CaseKind::Sea { sea, .. } = &c.kind else {
                return Err(at(i, ProjectError::excitation("not a sea case")));
            };
            let spectrum = sea_spectrum(sea).map_err(|e| at(i, case_err(c, e.into())))?;
            let request = sea_request(c).ok_or_else(|| at(i, ProjectError::excitation("not a sea case")))?;
            let range =
                wave_range(&spectrum, &vessel, &defaults).map_err(|e| at(i, case_err(c, e.into())))?;
            Ok(Prepared { case: c.clone(), spectrum, request, range })
        })
        .collect::<Result<Vec<_>, ProjectError>>()?;
    // Group by heading (speed and crane position are the case's).
    let mut heading_of = Vec::with_capacity(prepared.len());
    let mut members: Vec<Vec<usize>> = Vec::new();
    let mut keys: Vec<u64> = Vec::new();
    for (n, p) in prepared.iter().enumerate() {
        let key = p.request.heading_rad.to_bits();
        let g = keys.iter().position(|&k| k == key).unwrap_or_else(|| {
            keys.push(key);
            members.push(Vec::new());
            keys.len() - 1
        });
        members[g].push(n);
        heading_of.push(g);
    }
    let grid_options = GridOptions { coverage: project.coverage, ..GridOptions::default() };
    let psd_options = PsdOptions { grid: grid_options.clone(), ..PsdOptions::default() };
    let headings = members
        .par_iter()
        .map(|m| {
            let first = &prepared[m[0]];
            let lo = m.iter().map(|&i| prepared[i].range.0).fold(f64::INFINITY, f64::min);
            let hi = m.iter().map(|&i| prepared[i].range.1).fold(f64::NEG_INFINITY, f64::max);
            let finest = m
                .iter()
                .map(|&i| (prepared[i].range.1 - prepared[i].range.0) / (defaults.n_wave - 1) as f64)
                .fold(f64::INFINITY, f64::min);
            // (1e-9: a heading of one range gets exactly the case's n_wave nodes.)
            let wanted = ((hi - lo) / finest - 1e-9).ceil() as usize + 1;
            let cap = MAX_GRID_FACTOR * defaults.n_wave;
            let mut warnings = Vec::new();
            if wanted > cap {
                warnings.push(format!(
                    "heading {:.1}°: the sea states' wave ranges ({lo:.4}–{hi:.4} rad/s) need {wanted} wave \
                     nodes to resolve the narrowest as its own case does; {cap} are used",
                    first.request.heading_rad.to_degrees()
                ));
            }
            let n = wanted.clamp(defaults.n_wave, cap);
            let kernel = sea_kernel_on(project, &first.case, &vessel, &first.request, (lo, hi), n)
                .map_err(|e| at(m[0], e))?;
            let kernels = [(kernel, 1.0)];
            let kernel = &kernels[0].0;
            // The encounter table as a case builds it: as many rows as wave nodes up to the
            // largest |ω_e|, and the static mean of the default options (no heel or trim).
            let h = kernel.omega_e_max() / (n - 1) as f64;
            let terms = kernel.deposit_terms(1.0, h, n, 0);
            let mean_exc = [-G * defaults.trim_rad.sin(), G * defaults.heel_rad.sin(), 0.0, 0.0, 0.0, 0.0];
            let values = masked(&first.spectrum, first.range, &kernel.omega);
            let deck = table_from_terms(&terms, &values, h, n, mean_exc);
            let analysis = |e: crate::response::ResponseError| {
                at(m[0], ProjectError::analysis(e).within(format!("case \"{}\"", first.case.name)))
            };
            let (grid, _) = integration_grid(basis, &deck, xi, &grid_options).map_err(analysis)?;
            let weights = MomentWeights::new(
                basis,
                xi,
                &basis.outputs,
                &deck.omega,
                &terms,
                kernel.omega.len(),
                &grid,
                grid_options.coverage,
            )
            .map_err(analysis)?;
            let mean = basis
                .outputs
                .iter()
                .map(|o| mean_response(&basis.omega, &basis.participation, &deck.mean, o))
                .collect();
            Ok(Heading { kernels, terms, rows: n, h, mean_exc, grid, weights, mean, warnings })
        })
        .collect::<Result<Vec<_>, ProjectError>>()?;

    let outcomes = prepared
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let hd = &headings[heading_of[i]];
            // The spectrum on the shared nodes, zero outside the state's own range (its own run
            // integrates that range; below 0.3 ωp the density underflows to subnormals).
            let s = masked(&p.spectrum, p.range, &hd.kernels[0].0.omega);
            let analysis = |e: crate::response::ResponseError| {
                at(i, ProjectError::analysis(e).within(format!("case \"{}\"", p.case.name)))
            };
            let moments = hd.weights.moments(&s).map_err(analysis)?;
            let CaseKind::Sea { sea, .. } = &p.case.kind else {
                return Err(at(i, ProjectError::excitation("not a sea case")));
            };
            let mut warnings = vessel_warnings(&vessel, &p.request, sea.tp);
            // The wave variance inside the RAO range, as a case computes it: all of it when
            // the state's own range is its spectrum's support.
            if p.spectrum.support() != p.range {
                let inside: f64 = hd.kernels[0]
                    .0
                    .omega
                    .windows(2)
                    .zip(s.windows(2))
                    .map(|(w, d)| 0.5 * (w[1] - w[0]) * (d[0] + d[1]))
                    .sum();
                let total = support_variance(&p.spectrum);
                let fraction = if total > 0.0 { (inside / total).min(1.0) } else { 0.0 };
                warnings.extend(wave_fraction_warning(p.range, fraction));
            }
            let corner = want.corners.contains(&i);
            let deck = if corner || want.overlap {
                Some(table_from_terms(&hd.terms, &s, hd.h, hd.rows, hd.mean_exc))
            } else {
                None
            };
            if let (true, Some(deck)) = (corner, &deck) {
                let c = grid_convergence(basis, deck, xi, &hd.grid, &psd_options).map_err(analysis)?;
                if !c.converged {
                    warnings.push(format!(
                        "PSD grid not converged: mode {} changes by {:.2e} on refinement (tolerance {:.0e})",
                        c.worst_mode, c.max_rel_change, c.tol
                    ));
                }
            }
            let (applied, table) = hd.weights.variances(&s).map_err(analysis)?;
            warnings.extend(clamp_warnings(applied, table, &hd.grid));
            let overlap_percent = match (&deck, want.overlap) {
                (Some(deck), true) => {
                    Some(structure_overlap(basis, xi, deck, None).map_err(analysis)?.total_percent)
                }
                _ => None,
            };
            warnings.extend(hd.warnings.iter().cloned());
            Ok(StateOutcome { moments, mean: hd.mean.clone(), overlap_percent, warnings })
        })
        .collect::<Result<Vec<_>, ProjectError>>()?;
    Ok(SeaStateRun { states: outcomes, deck_kernels: headings.len() })
}
