//! `deckspec run <project>` (the whole analysis, headless, as a table or JSON) and
//! `deckspec check <project>` (parse and validate everything). Exit codes: 0 ok, 1 analysis
//! error, 2 usage/input error.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use deckspec::project::longterm::LongTermResult;
use deckspec::project::result::ModeReport;
use deckspec::project::result::RunResult;
use deckspec::project::stage::response::CaseResult;
use deckspec::project::sweep::SweepResult;
use deckspec::project::{Pipeline, ProjectError};
use deckspec::response::RsmResult;
use deckspec::response::critical::CriticalValue;
use deckspec::response::{DIRECTIONS, Stat};

use super::modes::Format;
use deckspec::project::text::printable_lines;

/// Arguments of `deckspec run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The project folder (holding project.toml).
    pub project: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Run only the case with this name.
    #[arg(long)]
    pub case: Option<String>,
}

/// Arguments of `deckspec check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The project folder (holding project.toml).
    pub project: PathBuf,
}

fn fail(e: &ProjectError) -> ExitCode {
    eprintln!("error: {}", printable_lines(&e.to_string()));
    ExitCode::from(e.exit_code())
}

/// Runs `deckspec run`.
pub fn run(args: &RunArgs) -> ExitCode {
    match run_inner(&args.project, args.case.as_deref()) {
        Ok(r) => {
            match args.format {
                Format::Table => print!("{}", printable_lines(&table(&r))),
                Format::Json => match serde_json::to_string_pretty(&r) {
                    Ok(s) => println!("{s}"),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(1);
                    }
                },
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

fn run_inner(dir: &Path, case: Option<&str>) -> Result<RunResult, ProjectError> {
    let project = deckspec::project::load(dir)?;
    let mut p = Pipeline::new();
    p.progress = Some(Box::new(|m| eprintln!("· {}", printable_lines(m))));
    let r = p.run(&project, case)?;
    for n in &r.notices {
        eprintln!("notice: {}", printable_lines(n));
    }
    Ok(r)
}

/// Runs `deckspec check`.
pub fn check(args: &CheckArgs) -> ExitCode {
    let result = deckspec::project::load(&args.project).and_then(|project| {
        let mut p = Pipeline::new();
        p.check(&project).map(|w| (project, w))
    });
    match result {
        Ok((project, report)) => {
            for w in &report.warnings {
                println!("{}", printable_lines(w));
            }
            if let Some(q) = &report.mesh_quality {
                println!("{q}");
            }
            println!(
                "{}: ok ({} case(s), {} output(s), {} warning(s))",
                project.file.display(),
                project.cases.len(),
                project.outputs.len(),
                report.warnings.len()
            );
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

fn stat(s: &Stat, prec: usize) -> String {
    match s.value() {
        Some(v) => format!("{v:.prec$e}"),
        None => "—".to_string(),
    }
}

fn case_table(out: &mut String, c: &CaseResult, modes: &[ModeReport]) {
    let _ = writeln!(out, "\ncase \"{}\" ({})", c.name, c.excitation.kind);
    if let Some(s) = &c.excitation.sea {
        let _ = writeln!(out, "  sea state: Hs {:.3} m, Tp {:.3} s, Tz {:.3} s", s.hs_m, s.tp_s, s.tz_s);
    }
    let (label, values) = match (c.excitation.rms, c.excitation.peak) {
        (Some(r), _) => ("RMS base acceleration", r.to_array()),
        (None, Some(p)) => ("peak base acceleration", p.to_array()),
        (None, None) => ("", [0.0; 6]),
    };
    if !label.is_empty() {
        let parts: Vec<String> = DIRECTIONS
            .iter()
            .zip(values)
            .map(|(d, v)| format!("{d} {v:.4e}{}", if d.starts_with('r') { " rad/s²" } else { " m/s²" }))
            .collect();
        let _ = writeln!(out, "  {label}: {}", parts.join(", "));
    }
    if let Some(d) = c.excitation.duration_h {
        let _ = writeln!(out, "  duration {d} h");
    }
    let _ = writeln!(out, "  overlap structure/excitation: {} %", stat(&c.overlap_percent, 3));
    let _ = writeln!(out, "  {:>4} {:>10} {:>8}", "mode", "f (Hz)", "ξ");
    for m in modes {
        let _ = writeln!(out, "  {:>4} {:>10.4} {:>8.4}", m.mode, m.f_hz, m.xi);
    }
    let w = c
        .outputs
        .iter()
        .map(|o| o.name.chars().count() + o.unit.chars().count() + 3)
        .max()
        .unwrap_or(6)
        .max(12);
    let _ = writeln!(
        out,
        "  {:<w$} {:>11} {:>11} {:>9} {:>7} {:>6} {:>11} {:>11} {:>11} {:>11} {:>9}",
        "output [unit]",
        "σ",
        "mean",
        "ν₀⁺ (Hz)",
        "k_peak",
        "σ_k",
        "E[max|y|]",
        "RSM SRSS",
        "RSM CQC",
        "RSM ABS",
        "overlap %"
    );
    for o in &c.outputs {
        let (srss, cqc, abs) = match &o.rsm {
            RsmResult::Value(r) => {
                (format!("{:.4e}", r.srss), format!("{:.4e}", r.cqc), format!("{:.4e}", r.abs))
            }
            RsmResult::NotApplicable { .. } => ("—".into(), "—".into(), "—".into()),
        };
        let f = |s: &Stat, p: usize| s.value().map_or_else(|| "—".to_string(), |v| format!("{v:.p$}"));
        let _ = writeln!(
            out,
            "  {:<w$} {:>11} {:>11} {:>9} {:>7} {:>6} {:>11} {:>11} {:>11} {:>11} {:>9}",
            format!("{} [{}]", o.name, o.unit),
            stat(&o.rms, 4),
            stat(&o.mean, 3),
            f(&o.nu0_hz, 4),
            f(&o.davenport.peak_factor, 3),
            f(&o.davenport.peak_factor_std, 3),
            stat(&o.davenport.expected_max, 4),
            srss,
            cqc,
            abs,
            f(&o.overlap_percent, 2),
        );
    }
    critical_table(out, c);
    for wmsg in &c.warnings {
        let _ = writeln!(out, "  warning: {wmsg}");
    }
}

/// Rows of the critical-outputs ranking shown in the table (the JSON holds all).
const CRITICAL_ROWS: usize = 10;

fn critical_table(out: &mut String, c: &CaseResult) {
    let r = &c.critical;
    let value = match r.value {
        CriticalValue::DavenportExpectedMax => "E[max|y|]",
        CriticalValue::RsmCqc => "RSM CQC",
    };
    let _ = writeln!(
        out,
        "  critical outputs (by {value}; with a limit: utilisation; else share of the unit's largest)"
    );
    let w = r
        .entries
        .iter()
        .map(|e| e.output.chars().count() + e.unit.chars().count() + 3)
        .max()
        .unwrap_or(6)
        .max(13);
    let _ = writeln!(
        out,
        "  {:>4} {:<w$} {:>11} {:>11} {:>11} {:>7}",
        "rank", "output [unit]", value, "limit", "utilisation", "share"
    );
    let num = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| format!("{v:.4e}"));
    for e in r.entries.iter().take(CRITICAL_ROWS) {
        let _ = writeln!(
            out,
            "  {:>4} {:<w$} {:>11} {:>11} {:>11} {:>7}",
            e.rank,
            format!("{} [{}]", e.output, e.unit),
            num(e.value),
            num(e.limit),
            e.utilisation.map_or_else(|| "—".to_string(), |u| format!("{u:.3}")),
            e.share_of_unit_max.map_or_else(|| "—".to_string(), |u| format!("{u:.3}")),
        );
    }
    if r.entries.len() > CRITICAL_ROWS {
        let _ = writeln!(out, "  … {} more (--format json lists all)", r.entries.len() - CRITICAL_ROWS);
    }
}

/// One matrix of a sweep: rows × columns, the design cell marked with `*`.
fn sweep_matrix(
    out: &mut String,
    s: &SweepResult,
    title: &str,
    values: &[Vec<Option<f64>>],
    fmt: fn(f64) -> String,
) {
    let _ = writeln!(out, "  {title}");
    let _ = write!(out, "  {:>12}", format!("{} \\ {}", s.rows.name, s.columns.name));
    for c in &s.columns.values {
        let _ = write!(out, " {c:>10}");
    }
    let _ = writeln!(out);
    for (i, row) in values.iter().enumerate() {
        let _ = write!(out, "  {:>12}", s.rows.values[i]);
        for (j, v) in row.iter().enumerate() {
            let mark = if s.design.index == Some([i, j]) { "*" } else { " " };
            let cell = v.map_or_else(|| "—".to_string(), fmt);
            let _ = write!(out, " {cell:>9}{mark}");
        }
        let _ = writeln!(out);
    }
}

fn sweep_table(out: &mut String, s: &SweepResult) {
    let _ = writeln!(
        out,
        "\nsweep \"{}\" over case \"{}\" ({}, {} sea states; * = the case's own sea state{})",
        s.name,
        s.case,
        s.kind,
        s.points,
        if s.design.index.is_some() { "" } else { ", not on the grid" }
    );
    if let Some(p) = &s.probability {
        let p: Vec<Vec<Option<f64>>> = p.iter().map(|r| r.iter().map(|v| Some(*v)).collect()).collect();
        sweep_matrix(out, s, "probability", &p, |v| format!("{v:.4}"));
    }
    sweep_matrix(out, s, "overlap structure/excitation (%)", &s.overlap_percent, |v| format!("{v:.3}"));
    for m in &s.worst_expected_max {
        sweep_matrix(out, s, &format!("{}: worst E[max|y|] [{}]", m.name, m.unit), &m.values, |v| {
            format!("{v:.3e}")
        });
    }
    for w in &s.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
}

fn long_term_table(out: &mut String, l: &LongTermResult) {
    let r = &l.report;
    let headings: Vec<String> =
        l.headings_deg.iter().zip(&l.heading_probability).map(|(h, p)| format!("{h}° ({p:.3})")).collect();
    let _ = writeln!(
        out,
        "\nlong-term \"{}\" over case \"{}\" ({} cells: {} headings × {} Hs × {} Tp, {} sea states run)",
        r.name,
        l.case,
        r.cells,
        l.headings_deg.len(),
        l.hs_m.len(),
        l.tp_s.len(),
        l.sea_states
    );
    let _ = writeln!(out, "  headings (probability): {}", headings.join(", "));
    let _ = writeln!(
        out,
        "  exposure: design life {} years × operational fraction {} = {:.3} years at sea; peaks of |y| by Rice's \
         distribution",
        l.design_life_years, l.operational_fraction, r.exposure_years
    );
    let periods: Vec<f64> = r
        .outputs
        .first()
        .map(|o| o.return_values.iter().map(|v| v.return_period_years).collect())
        .unwrap_or_default();
    let w = r
        .outputs
        .iter()
        .map(|o| o.name.chars().count() + o.unit.chars().count() + 3)
        .max()
        .unwrap_or(6)
        .max(6);
    let _ = write!(out, "  {:<w$}", "output");
    for t in &periods {
        let _ = write!(out, " {:>12}", format!("{t} y value"));
    }
    let _ = writeln!(out);
    for o in &r.outputs {
        let _ = write!(out, "  {:<w$}", format!("{} [{}]", o.name, o.unit));
        for v in &o.return_values {
            let _ = write!(out, " {:>12.4e}", v.value);
        }
        let _ = writeln!(out);
    }
    let fatigue: Vec<_> = r.outputs.iter().filter_map(|o| o.fatigue.as_ref().map(|f| (o, f))).collect();
    if !fatigue.is_empty() {
        let _ = writeln!(
            out,
            "  fatigue over the design life (Palmgren–Miner; utilisation = DFF × damage, ranked in the JSON):"
        );
        let _ = writeln!(
            out,
            "  {:<w$} {:>24} {:>5} {:>16} {:>11} {:>11} {:>13} {:>4} {:>11}",
            "output", "S-N curve", "SCF", "method", "damage", "life (y)", "Δσ_eq (MPa)", "DFF", "utilisation"
        );
        for (o, f) in fatigue {
            let dff = l
                .fatigue_ranking
                .iter()
                .find(|u| u.output == o.name)
                .map_or(1.0, |u| u.design_fatigue_factor);
            let life = f.life_years.map_or_else(|| "∞".to_string(), |y| format!("{y:.4e}"));
            let curve = f.sn_curve.strip_prefix("DNV-RP-C203 ").unwrap_or(&f.sn_curve);
            let _ = writeln!(
                out,
                "  {:<w$} {:>24} {:>5} {:>16} {:>11.4e} {:>11} {:>13.3} {:>4} {:>11.4e}",
                o.name,
                curve,
                f.scf,
                f.method.key(),
                f.damage,
                life,
                f.equivalent_stress_range_pa * 1e-6,
                dff,
                f.damage * dff
            );
        }
    }
    for w in &l.warnings {
        let _ = writeln!(out, "  {w}");
    }
}

/// The aligned table of a run.
pub fn table(r: &RunResult) -> String {
    let mut out = String::new();
    let m = &r.model;
    let _ = writeln!(
        out,
        "project {}\nmodel {}: {} nodes, {} elements, {} free DOFs, {} modes ({}), mass {:.1} kg",
        r.project,
        m.file,
        m.nodes,
        m.elements,
        m.free_dofs,
        m.modes,
        match m.modes_source {
            deckspec::project::result::ModesSource::Solved => "solved",
            deckspec::project::result::ModesSource::DiskCache => "from the cache",
            deckspec::project::result::ModesSource::Memory => "in memory",
            deckspec::project::result::ModesSource::Imported => "imported",
        },
        m.total_mass_kg
    );
    if let Some(from) = &m.modes_from {
        let _ = writeln!(out, "{}", from.line());
    }
    for w in &r.warnings {
        let _ = writeln!(out, "{w}");
    }
    for c in &r.cases {
        case_table(&mut out, c, &r.modes);
    }
    for s in &r.sweeps {
        sweep_table(&mut out, s);
    }
    for l in &r.long_term {
        long_term_table(&mut out, l);
    }
    let t = &r.timings;
    let _ = writeln!(
        out,
        "\nstage times (s): parse {:.3}, modes {:.3}, outputs {:.3}, excitation {:.3}, response {:.3}{}{}",
        t.parse_s,
        t.modes_s,
        t.basis_s,
        t.excitation_s,
        t.response_s,
        if r.sweeps.is_empty() { String::new() } else { format!(", sweeps {:.3}", t.sweep_s) },
        if r.long_term.is_empty() { String::new() } else { format!(", long-term {:.3}", t.long_term_s) }
    );
    out
}
