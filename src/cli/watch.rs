//! `deckspec watch <project>`: headless watch mode. Recomputes on every change of the
//! project's files and prints one line per run (table) or one JSON object per line (json);
//! an error is printed with its `file:line:col` and the previous results are kept (marked
//! stale). Progress goes to stderr. Ctrl-C (or SIGTERM) ends it with exit code 0.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use deckspec::project::headline::{WorstMax, worst_expected_max};
use deckspec::project::live::watch::WatchOptions;
use deckspec::project::result::RunResult;
use deckspec::project::stage::StageTimings;
use deckspec::project::{Live, LiveEvent, LiveOptions, Project};
use serde::Serialize;

use super::modes::Format;
use deckspec::project::text::printable_lines;

/// Arguments of `deckspec watch`.
#[derive(Debug, clap::Args)]
pub struct WatchArgs {
    /// The project folder (holding project.toml).
    pub project: PathBuf,
    /// Output format: one line per run, or one JSON object per line.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Quiet period after the last change before recomputing (ms).
    #[arg(long, default_value_t = 200)]
    pub debounce_ms: u64,
    /// Poll the files instead of using file-system events (network file systems).
    #[arg(long)]
    pub poll: bool,
    /// Polling period (ms), when polling.
    #[arg(long, default_value_t = 1000)]
    pub poll_ms: u64,
}

/// JSON schema name of a `deckspec watch --format json` line.
pub const WATCH_SCHEMA: &str = "deckspec.watch/1";

/// What one run line says.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct Summary {
    first_frequency_hz: Option<f64>,
    /// Largest structure/excitation overlap over the cases (%), with the case.
    overlap_percent: Option<(f64, String)>,
    /// The worst expected maximum over the cases (`deckspec::project::headline`).
    worst_expected_max: Option<WorstMax>,
    modes_source: deckspec::project::result::ModesSource,
    cases: usize,
    warnings: usize,
    notices: Vec<String>,
}

fn summarize(r: &RunResult) -> Summary {
    let first_frequency_hz = r.modes.first().map(|m| m.f_hz);
    let overlap_percent = r
        .cases
        .iter()
        .filter_map(|c| c.overlap_percent.value().map(|v| (v, c.name.clone())))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let worst = worst_expected_max(
        r.cases.iter().map(|c| (c.name.as_str(), c.critical.value, &c.critical.entries[..])),
    );
    Summary {
        first_frequency_hz,
        overlap_percent,
        worst_expected_max: worst,
        modes_source: r.model.modes_source,
        cases: r.cases.len(),
        warnings: r.warnings.len() + r.cases.iter().map(|c| c.warnings.len()).sum::<usize>(),
        notices: r.notices.clone(),
    }
}

fn clock() -> String {
    let s = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs()) % 86_400;
    format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

fn timings_text(t: &StageTimings, total_s: f64) -> String {
    format!(
        "parse {:.1} ms, modes {:.1} ms, excitation {:.1} ms, response {:.1} ms, total {:.1} ms",
        1e3 * t.parse_s,
        1e3 * t.modes_s,
        1e3 * t.excitation_s,
        1e3 * t.response_s,
        1e3 * total_s
    )
}

fn line(run: usize, s: &Summary, t: &StageTimings, elapsed_s: f64) -> String {
    let f1 = s.first_frequency_hz.map_or_else(|| "—".into(), |f| format!("{f:.4} Hz"));
    let ov = s.overlap_percent.as_ref().map_or_else(|| "—".into(), |(v, c)| format!("{v:.3} % (\"{c}\")"));
    let wm = s.worst_expected_max.as_ref().map_or_else(
        || "—".into(),
        |w| {
            let u = w.utilisation.map_or_else(String::new, |u| format!(", utilisation {u:.3}"));
            format!("{} {:.4e} {} (\"{}\", {}{u})", w.output, w.value, w.unit, w.case, w.method)
        },
    );
    let modes = serde_json::to_value(s.modes_source)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    format!(
        "[{}] run {run} ok: f1 {f1} | overlap {ov} | worst E[max] {wm} | modes {modes} | {} | {} warning(s)",
        clock(),
        timings_text(t, elapsed_s),
        s.warnings
    )
}

#[derive(Serialize)]
struct JsonLine<'a> {
    schema: &'static str,
    run: usize,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    summary: Option<&'a Summary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    timings: Option<&'a StageTimings>,
    #[serde(skip_serializing_if = "Option::is_none")]
    elapsed_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<&'a str>,
    /// A failed run: whether earlier results exist (they stay valid for the earlier inputs).
    #[serde(skip_serializing_if = "Option::is_none")]
    previous_results_kept: Option<bool>,
}

fn print_json(v: &JsonLine<'_>) {
    if let Ok(s) = serde_json::to_string(v) {
        println!("{s}");
    }
}

/// Runs `deckspec watch` until Ctrl-C.
pub fn run(args: &WatchArgs) -> ExitCode {
    if !args.project.is_dir() {
        eprintln!(
            "error: {}: not a folder (give the project folder holding project.toml)",
            args.project.display()
        );
        return ExitCode::from(2);
    }
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        if let Err(e) = signal_hook::flag::register(sig, Arc::clone(&stop)) {
            eprintln!("warning: cannot handle signal {sig}: {e}");
        }
    }
    let opts = LiveOptions {
        watch: WatchOptions {
            debounce: Duration::from_millis(args.debounce_ms),
            poll: args.poll,
            poll_interval: Duration::from_millis(args.poll_ms.max(10)),
        },
        disk_cache: true,
    };
    let (tx, rx) = mpsc::channel();
    let live =
        Live::start_with(vec![args.project.clone()], opts, |_: &Project, r: RunResult| summarize(&r), tx);
    eprintln!(
        "watching {} (debounce {} ms{}); Ctrl-C to stop",
        args.project.display(),
        args.debounce_ms,
        if args.poll { ", polling" } else { "" }
    );
    let mut runs = 0usize;
    let mut last_good: Option<Arc<Summary>> = None;
    while !stop.load(Ordering::SeqCst) {
        let event = match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(e) => e,
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => break,
        };
        match event {
            LiveEvent::Computing { stage, .. } => eprintln!("· {}", printable_lines(&stage)),
            LiveEvent::Notice { message, .. } => eprintln!("notice: {}", printable_lines(&message)),
            LiveEvent::Done { result, timings, elapsed_s, .. } => {
                runs += 1;
                for n in &result.notices {
                    eprintln!("notice: {}", printable_lines(n));
                }
                match args.format {
                    Format::Table => {
                        println!("{}", printable_lines(&line(runs, &result, &timings, elapsed_s)));
                    }
                    Format::Json => print_json(&JsonLine {
                        schema: WATCH_SCHEMA,
                        run: runs,
                        status: "ok",
                        summary: Some(&result),
                        timings: Some(&timings),
                        elapsed_s: Some(elapsed_s),
                        error: None,
                        previous_results_kept: None,
                    }),
                }
                last_good = Some(result);
            }
            LiveEvent::Failed { error, .. } => {
                let error = error.to_string();
                runs += 1;
                match args.format {
                    Format::Table => {
                        println!("[{}] run {runs} failed: {}", clock(), printable_lines(&error));
                        if last_good.is_some() {
                            println!(
                                "  (previous results kept, now stale: they belong to the last good inputs)"
                            );
                        }
                    }
                    Format::Json => print_json(&JsonLine {
                        schema: WATCH_SCHEMA,
                        run: runs,
                        status: "failed",
                        summary: None,
                        timings: None,
                        elapsed_s: None,
                        error: Some(&error),
                        previous_results_kept: Some(last_good.is_some()),
                    }),
                }
            }
        }
    }
    eprintln!("stopping");
    // A running eigen solve is not interruptible; do not wait for it (the mode cache is
    // written atomically, so nothing is left half-written).
    live.detach();
    ExitCode::SUCCESS
}
