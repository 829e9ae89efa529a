//! The on-disk cache of the `[[sweep]]` and `[[long_term]]` results
//! (`<project>/.deckspec/sweep-<key>.bin`, `longterm-<key>.bin`), beside the mode cache and
//! with its habits: a format version in the file and in the key, a blake3 checksum of the
//! payload, an atomic write (temporary file + rename), old entries pruned, and a file that
//! is unreadable, truncated, of another version or fails its checksum is a miss (with a
//! notice, as the mode cache gives one) and is rebuilt.
//!
//! # Why the results and not the deck kernels
//! A result is what the stage returns: a few matrices (a sweep) or return values, curves and
//! damage tables (a set), tens of kilobytes, loaded in well under a millisecond, and
//! nothing is left to compute after a hit. The per-heading artefacts of the evaluator
//! (kernels, integration grids, moment weights) are megabytes per heading, and a hit would
//! still evaluate every sea state; they also depend on the same inputs, so they would not
//! be reused more often.
//!
//! # The key
//! The in-memory key the pipeline already uses (the modal basis key, i.e. the model files'
//! content, the modal settings, the mode cache's format and formulation and the outputs;
//! the sweep's or set's spec with its S-N curves; the swept case's spec, name and file
//! texts (sea, vessel/RAO); the scatter file's text; the damping and the coverage policy),
//! hashed again with [`key_salt`]: this format and [`RESULTS_FORMULATION`], so a build
//! whose sweep or long-term numbers differ never reads an older build's results.
//!
//! Every `f64` is stored as its bits ([`super::wire`]): a loaded result is the computed one
//! bit for bit.

use std::path::{Path, PathBuf};

use super::wire::{Reader, Wire, get_named, get_static, put_named};
use super::{CacheMiss, read_framed, write_framed};
use crate::project::ProjectError;
use crate::project::longterm::{FatigueUtilisation, LongTermResult};
use crate::project::sweep::{DesignPoint, SweepAxis, SweepMatrix, SweepResult};
use crate::response::fatigue::damage::MethodValues;
use crate::response::longterm::report::{
    FatigueReport, LongTermOutputReport, LongTermSetReport, ReturnValue,
};

/// Format version of the result files: bump when their layout changes.
pub const RESULTS_VERSION: u32 = 1;

/// Formulation version of the sweep and long-term stages: bump with every change that
/// alters their numbers or words for the same inputs (the sea-state evaluator, the grid
/// options, the statistics, the warnings). It enters the key ([`key_salt`]).
pub const RESULTS_FORMULATION: u32 = 1;

/// Result files kept per kind beyond those of the run's own sweeps or sets.
pub const RESULTS_SPARE: usize = 4;

/// What a result-cache key holds besides the stage's inputs.
pub fn key_salt() -> String {
    format!("results-cache/{RESULTS_VERSION} results-formulation/{RESULTS_FORMULATION} {}", super::key_salt())
}

/// The kinds of result file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A `[[sweep]]`'s [`SweepResult`].
    Sweep,
    /// A `[[long_term]]` set's [`LongTermResult`].
    LongTerm,
}

impl Kind {
    fn prefix(self) -> &'static str {
        match self {
            Kind::Sweep => "sweep-",
            Kind::LongTerm => "longterm-",
        }
    }
    fn magic(self) -> [u8; 8] {
        match self {
            Kind::Sweep => *b"DSSWEEP\0",
            Kind::LongTerm => *b"DSLTERM\0",
        }
    }
    /// The cache's name in messages.
    pub fn what(self) -> &'static str {
        match self {
            Kind::Sweep => "sweep cache",
            Kind::LongTerm => "long-term cache",
        }
    }
}

/// The disk key of a result whose in-memory key is `key`.
pub fn disk_key(key: &str) -> String {
    crate::project::key::hash_parts(&[key.as_bytes(), key_salt().as_bytes()])
}

/// Path of the result file of `kind` for the disk key `key` in `dir`.
pub fn path(dir: &Path, kind: Kind, key: &str) -> PathBuf {
    dir.join(format!("{}{key}.bin", kind.prefix()))
}

fn store<T: Wire>(dir: &Path, kind: Kind, key: &str, value: &T) -> std::io::Result<()> {
    let mut payload = Vec::new();
    value.put(&mut payload);
    write_framed(dir, &path(dir, kind, key), kind.magic(), RESULTS_VERSION, key, &payload)
}

fn load<T: Wire>(dir: &Path, kind: Kind, key: &str) -> Result<T, CacheMiss> {
    let payload = read_framed(&path(dir, kind, key), kind.magic(), RESULTS_VERSION, key, kind.what())?;
    let mut r = Reader::new(&payload);
    let v = T::get(&mut r)?;
    r.finish()?;
    Ok(v)
}

/// Writes a sweep result under the disk key `key`.
pub fn store_sweep(dir: &Path, key: &str, r: &SweepResult) -> std::io::Result<()> {
    store(dir, Kind::Sweep, key, r)
}

/// Loads the sweep result of the disk key `key`.
pub fn load_sweep(dir: &Path, key: &str) -> Result<SweepResult, CacheMiss> {
    load(dir, Kind::Sweep, key)
}

/// Writes a long-term result under the disk key `key`.
pub fn store_long_term(dir: &Path, key: &str, r: &LongTermResult) -> std::io::Result<()> {
    store(dir, Kind::LongTerm, key, r)
}

/// Loads the long-term result of the disk key `key`.
pub fn load_long_term(dir: &Path, key: &str) -> Result<LongTermResult, CacheMiss> {
    load(dir, Kind::LongTerm, key)
}

/// Removes all but the `keep` most recently used result files of `kind` in `dir` (a hit
/// refreshes its file's time, so the files of the sweeps in use stay). Returns how many were
/// removed; errors on single files are skipped (a stale file only takes disk space).
pub fn prune(dir: &Path, kind: Kind, keep: usize) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    let mut files: Vec<(std::time::SystemTime, PathBuf)> = entries
        .filter_map(Result::ok)
        .filter(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with(kind.prefix()) && name.ends_with(".bin")
        })
        .filter_map(|e| Some((e.metadata().ok()?.modified().ok()?, e.path())))
        .collect();
    files.sort_by_key(|f| std::cmp::Reverse(f.0));
    files.iter().skip(keep).filter(|(_, p)| std::fs::remove_file(p).is_ok()).count()
}

/// A stage's result through the disk cache `dir` (`None`: no disk cache): loaded when the
/// file of `key` (the in-memory key) is there and sound, else `compute`d, stored and the
/// files of `kind` pruned to `keep`. A file that is there but unusable gives a notice (as
/// the mode cache does) and is rebuilt; a failed write gives a notice and the run goes on.
/// Returns the result and whether it was computed.
pub(in crate::project) fn through<T: Wire>(
    dir: Option<&Path>,
    kind: Kind,
    key: &str,
    keep: usize,
    notices: &mut Vec<String>,
    compute: impl FnOnce() -> Result<T, ProjectError>,
) -> Result<(T, bool), ProjectError> {
    let Some(dir) = dir else { return compute().map(|r| (r, true)) };
    let key = disk_key(key);
    match load::<T>(dir, kind, &key) {
        Ok(r) => {
            // The time of use, for the pruning; failing to set it only risks an early prune.
            if let Ok(f) = std::fs::File::options().append(true).open(path(dir, kind, &key)) {
                let _ = f.set_modified(std::time::SystemTime::now());
            }
            return Ok((r, false));
        }
        Err(CacheMiss::Absent) => {}
        Err(CacheMiss::Corrupt(why)) => {
            notices.push(format!(
                "{} {} unusable ({why}): rebuilt",
                kind.what(),
                path(dir, kind, &key).display()
            ));
        }
    }
    let r = compute()?;
    if let Err(e) = store(dir, kind, &key, &r) {
        notices.push(format!("could not write the {} in {}: {e}", kind.what(), dir.display()));
    }
    prune(dir, kind, keep);
    Ok((r, true))
}

// ---------------------------------------------------------------- layouts
//
// Each struct is taken apart with every field named (no `..`): a field added to a result
// type does not compile here until it is stored (and `RESULTS_VERSION` bumped).

impl Wire for SweepAxis {
    fn put(&self, b: &mut Vec<u8>) {
        let SweepAxis { name, values } = self;
        name.to_string().put(b);
        values.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(SweepAxis { name: get_static(r, &["hs_m", "tp_s", "heading_deg"])?, values: Wire::get(r)? })
    }
}

impl Wire for SweepMatrix {
    fn put(&self, b: &mut Vec<u8>) {
        let SweepMatrix { name, unit, values } = self;
        name.put(b);
        unit.put(b);
        values.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(SweepMatrix { name: Wire::get(r)?, unit: Wire::get(r)?, values: Wire::get(r)? })
    }
}

impl Wire for DesignPoint {
    fn put(&self, b: &mut Vec<u8>) {
        let DesignPoint { row_value, column_value, index } = self;
        row_value.put(b);
        column_value.put(b);
        index.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(DesignPoint { row_value: Wire::get(r)?, column_value: Wire::get(r)?, index: Wire::get(r)? })
    }
}

impl Wire for SweepResult {
    fn put(&self, b: &mut Vec<u8>) {
        let SweepResult {
            name,
            case,
            kind,
            rows,
            columns,
            design,
            probability,
            points,
            deck_kernels,
            convergence_checks,
            overlap_percent,
            worst_expected_max,
            expected_max,
            warnings,
        } = self;
        name.put(b);
        case.put(b);
        kind.to_string().put(b);
        rows.put(b);
        columns.put(b);
        design.put(b);
        probability.put(b);
        points.put(b);
        deck_kernels.put(b);
        convergence_checks.put(b);
        overlap_percent.put(b);
        worst_expected_max.put(b);
        expected_max.put(b);
        warnings.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(SweepResult {
            name: Wire::get(r)?,
            case: Wire::get(r)?,
            kind: get_static(r, &["hs_tp", "tp_heading", "scatter"])?,
            rows: Wire::get(r)?,
            columns: Wire::get(r)?,
            design: Wire::get(r)?,
            probability: Wire::get(r)?,
            points: Wire::get(r)?,
            deck_kernels: Wire::get(r)?,
            convergence_checks: Wire::get(r)?,
            overlap_percent: Wire::get(r)?,
            worst_expected_max: Wire::get(r)?,
            expected_max: Wire::get(r)?,
            warnings: Wire::get(r)?,
        })
    }
}

impl Wire for ReturnValue {
    fn put(&self, b: &mut Vec<u8>) {
        let ReturnValue { return_period_years, value } = self;
        return_period_years.put(b);
        value.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(ReturnValue { return_period_years: Wire::get(r)?, value: Wire::get(r)? })
    }
}

impl Wire for MethodValues {
    fn put(&self, b: &mut Vec<u8>) {
        let MethodValues { narrow_band, wirsching_light, dirlik, benasciutti_tovo, zhao_baker } = self;
        for x in [narrow_band, wirsching_light, dirlik, benasciutti_tovo, zhao_baker] {
            x.put(b);
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(MethodValues {
            narrow_band: Wire::get(r)?,
            wirsching_light: Wire::get(r)?,
            dirlik: Wire::get(r)?,
            benasciutti_tovo: Wire::get(r)?,
            zhao_baker: Wire::get(r)?,
        })
    }
}

impl Wire for FatigueReport {
    fn put(&self, b: &mut Vec<u8>) {
        let FatigueReport {
            sn_curve,
            scf,
            method,
            damage,
            life_years,
            equivalent_stress_range_pa,
            methods,
            per_cell,
        } = self;
        sn_curve.put(b);
        scf.put(b);
        put_named(method, b);
        damage.put(b);
        life_years.put(b);
        equivalent_stress_range_pa.put(b);
        methods.put(b);
        per_cell.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(FatigueReport {
            sn_curve: Wire::get(r)?,
            scf: Wire::get(r)?,
            method: get_named(r)?,
            damage: Wire::get(r)?,
            life_years: Wire::get(r)?,
            equivalent_stress_range_pa: Wire::get(r)?,
            methods: Wire::get(r)?,
            per_cell: Wire::get(r)?,
        })
    }
}

impl Wire for LongTermOutputReport {
    fn put(&self, b: &mut Vec<u8>) {
        let LongTermOutputReport { name, unit, return_values, exceedance, fatigue } = self;
        name.put(b);
        unit.put(b);
        return_values.put(b);
        exceedance.put(b);
        fatigue.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(LongTermOutputReport {
            name: Wire::get(r)?,
            unit: Wire::get(r)?,
            return_values: Wire::get(r)?,
            exceedance: Wire::get(r)?,
            fatigue: Wire::get(r)?,
        })
    }
}

impl Wire for LongTermSetReport {
    fn put(&self, b: &mut Vec<u8>) {
        let LongTermSetReport { name, cells, exposure_years, outputs } = self;
        name.put(b);
        cells.put(b);
        exposure_years.put(b);
        outputs.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(LongTermSetReport {
            name: Wire::get(r)?,
            cells: Wire::get(r)?,
            exposure_years: Wire::get(r)?,
            outputs: Wire::get(r)?,
        })
    }
}

impl Wire for FatigueUtilisation {
    fn put(&self, b: &mut Vec<u8>) {
        let FatigueUtilisation { output, damage, design_fatigue_factor, utilisation } = self;
        output.put(b);
        damage.put(b);
        design_fatigue_factor.put(b);
        utilisation.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(FatigueUtilisation {
            output: Wire::get(r)?,
            damage: Wire::get(r)?,
            design_fatigue_factor: Wire::get(r)?,
            utilisation: Wire::get(r)?,
        })
    }
}

impl Wire for LongTermResult {
    fn put(&self, b: &mut Vec<u8>) {
        let LongTermResult {
            report,
            case,
            design_life_years,
            operational_fraction,
            headings_deg,
            heading_probability,
            hs_m,
            tp_s,
            peak_model,
            max_of,
            sea_states,
            deck_kernels,
            fatigue_ranking,
            warnings,
        } = self;
        report.put(b);
        case.put(b);
        design_life_years.put(b);
        operational_fraction.put(b);
        headings_deg.put(b);
        heading_probability.put(b);
        hs_m.put(b);
        tp_s.put(b);
        put_named(peak_model, b);
        put_named(max_of, b);
        sea_states.put(b);
        deck_kernels.put(b);
        fatigue_ranking.put(b);
        warnings.put(b);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, CacheMiss> {
        Ok(LongTermResult {
            report: Wire::get(r)?,
            case: Wire::get(r)?,
            design_life_years: Wire::get(r)?,
            operational_fraction: Wire::get(r)?,
            headings_deg: Wire::get(r)?,
            heading_probability: Wire::get(r)?,
            hs_m: Wire::get(r)?,
            tp_s: Wire::get(r)?,
            peak_model: get_named(r)?,
            max_of: get_named(r)?,
            sea_states: Wire::get(r)?,
            deck_kernels: Wire::get(r)?,
            fatigue_ranking: Wire::get(r)?,
            warnings: Wire::get(r)?,
        })
    }
}
