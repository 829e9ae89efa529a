//! The layouts of the cached result types ([`super::results`]'s files): each struct is
//! written field by field in the [`super::wire`] encoding. Kept apart from the generic cache
//! (`results`) so that the stages whose results are cached (`sweep`, `longterm`) import the
//! cache and the cache does not import them: only this file knows both.

use std::path::Path;

use super::results::{Kind, load, store};
use super::wire::{CacheMiss, Reader, Wire, get_named, get_static, put_named};
use crate::project::longterm::{FatigueUtilisation, LongTermResult};
use crate::project::sweep::{DesignPoint, SweepAxis, SweepMatrix, SweepResult};
use crate::response::fatigue::damage::MethodValues;
use crate::response::longterm::report::{
    FatigueReport, LongTermOutputReport, LongTermSetReport, ReturnValue,
};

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
