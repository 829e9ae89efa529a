//! Benchmark of the project pipeline (release) on the larger sample crane,
//! `projects/b570-crane` (shells + beams, 22,260 free DOFs, 30 modes, two sea cases), copied
//! to a temporary folder. Its `[[sweep]]` tables, if the project has any, are left out of the
//! timed edits (they are the sweep bench's subject) and timed once on their own.
//!
//! Prints: the cold run (eigen solve + cache store); a reopened project with a warm mode cache
//! (fresh pipeline, modes from `.deckspec/`) with where its time goes; a damping edit on disk →
//! new results on a warm pipeline, in process and as `Done` from `Live` (the watcher's path,
//! without the debounce interval; target < 100 ms); a density edit (symbolic analysis reused);
//! and the `deckspec run` process with a warm mode cache (target < 0.5 s) when
//! `target/release/deckspec` is built.
//!
//! Run: `cargo bench --bench project` (and `cargo build --release` first for the process line).

use std::path::Path;
use std::time::Instant;

use deckspec::input::Preread;
use deckspec::project::result::ModesSource;
use deckspec::project::stage::excitation::case_files;
use deckspec::project::stage::{
    analysis_from_modes, basis_stage, damping_ratios, excitation_stage, parse_stage, response_stage,
};
use deckspec::project::{Pipeline, cache, load};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Median of 5 runs of `f`, in ms.
fn time_ms(f: &mut dyn FnMut()) -> f64 {
    let mut v = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        f();
        v.push(1e3 * t.elapsed().as_secs_f64());
    }
    median(v)
}

/// `text` without its `[[sweep]]` tables (each runs to the next table header).
fn without_sweeps(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            skipping = t.starts_with("[[sweep]]");
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

const DAMPING: &str = "rayleigh = { fit = [[1.0, 0.02], [30.0, 0.02]] }";

fn with_damping(text: &str, xi: f64) -> anyhow::Result<String> {
    anyhow::ensure!(text.contains(DAMPING), "the b570 project's damping line changed: update the bench");
    Ok(text.replacen(DAMPING, &format!("constant = {xi}"), 1))
}

fn main() -> anyhow::Result<()> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/b570-crane");
    let tmp = tempfile::tempdir()?;
    let dir = tmp.path();
    for e in std::fs::read_dir(&src)? {
        let e = e?;
        if e.file_type()?.is_file() {
            std::fs::copy(e.path(), dir.join(e.file_name()))?;
        }
    }
    let full_text = std::fs::read_to_string(src.join("project.toml"))?;
    let sweeps_in_project = full_text.lines().filter(|l| l.trim_start().starts_with("[[sweep]]")).count();
    let base = without_sweeps(&full_text);
    std::fs::write(dir.join("project.toml"), &base)?;

    let t = Instant::now();
    let mut cold = Pipeline::new();
    let r = cold.run(&load(dir)?, None)?;
    let cold_s = t.elapsed().as_secs_f64();
    println!(
        "b570 crane project: {} nodes, {} elements, {} free DOFs, {} modes, f1 = {:.3} Hz, {} outputs, {} cases{}",
        r.model.nodes,
        r.model.elements,
        r.model.free_dofs,
        r.model.modes,
        r.modes[0].f_hz,
        r.artefacts.basis.outputs.len(),
        r.cases.len(),
        if sweeps_in_project > 0 {
            format!(" ({sweeps_in_project} [[sweep]] left out of the timed edits)")
        } else {
            String::new()
        }
    );
    println!(
        "cold run (solve + store cache): {cold_s:.3} s  [parse {:.3}, modes {:.3}, outputs {:.3}, excitation {:.3}, response {:.3}]",
        r.timings.parse_s, r.timings.modes_s, r.timings.basis_s, r.timings.excitation_s, r.timings.response_s
    );

    // Reopened: a fresh pipeline, modes from the disk cache.
    let mut warm = Vec::new();
    let mut last = None;
    for _ in 0..5 {
        let t = Instant::now();
        let mut p = Pipeline::new();
        let r = p.run(&load(dir)?, None)?;
        warm.push(t.elapsed().as_secs_f64());
        anyhow::ensure!(r.model.modes_source == ModesSource::DiskCache, "modes from the disk cache");
        last = Some(r);
    }
    let r = last.expect("five runs");
    println!(
        "reopened, warm mode cache (fresh pipeline, in process): median {:.3} s, min {:.3} s  [parse {:.3}, modes {:.3}, outputs {:.3}, excitation {:.3}, response {:.3}]",
        median(warm.clone()),
        min(&warm),
        r.timings.parse_s,
        r.timings.modes_s,
        r.timings.basis_s,
        r.timings.excitation_s,
        r.timings.response_s
    );
    // Where the warm start's time goes, stage function by stage function.
    {
        let project = load(dir)?;
        let t_load = time_ms(&mut || drop(load(dir)));
        let t_parse = time_ms(&mut || drop(parse_stage(&project.model.file, Preread::default())));
        let model = parse_stage(&project.model.file, Preread::default()).model?;
        let key = std::fs::read_dir(dir.join(".deckspec"))?
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .find_map(|n| n.strip_prefix("modes-").and_then(|k| k.strip_suffix(".bin")).map(str::to_string))
            .ok_or_else(|| anyhow::anyhow!("no mode cache file"))?;
        let cache_dir = dir.join(".deckspec");
        let t_decode = time_ms(&mut || drop(cache::load(&cache_dir, &key)));
        let modes = cache::load(&cache_dir, &key).map_err(|e| anyhow::anyhow!("{e:?}"))?;
        let t_around = time_ms(&mut || drop(analysis_from_modes(&project, &model, modes.clone())));
        let analysis = analysis_from_modes(&project, &model, modes)?;
        let t_basis = time_ms(&mut || drop(basis_stage(&project, &model, &analysis)));
        let (basis, limits) = basis_stage(&project, &model, &analysis)?;
        let xi = damping_ratios(&project, &basis)?;
        let files: Vec<_> = project.cases.iter().map(case_files).collect::<Result<_, _>>()?;
        let t_exc = time_ms(&mut || {
            for (c, f) in project.cases.iter().zip(&files) {
                drop(excitation_stage(&project, c, f));
            }
        });
        let excs: Vec<_> = project
            .cases
            .iter()
            .zip(&files)
            .map(|(c, f)| excitation_stage(&project, c, f))
            .collect::<Result<_, _>>()?;
        let t_resp = time_ms(&mut || {
            for (c, e) in project.cases.iter().zip(&excs) {
                drop(response_stage(&project, c, &basis, e, &limits, &xi));
            }
        });
        let t_json = time_ms(&mut || drop(serde_json::to_string_pretty(&r)));
        println!(
            "  warm start parts (ms, median of 5): load project.toml {t_load:.1}, parse .inp {t_parse:.1}, \
             decode mode cache {t_decode:.1}, elements + assembly + participation around the cached modes \
             {t_around:.1}, output coefficients {t_basis:.1}, excitation (all cases) {t_exc:.1}, response \
             (all cases) {t_resp:.1}, JSON {t_json:.1}"
        );
    }

    // Damping edits on a warm pipeline, in process.
    let mut p = Pipeline::new();
    p.run(&load(dir)?, None)?;
    let mut edits = Vec::new();
    for i in 0..7 {
        let xi = 0.02 + 0.005 * f64::from(i + 1);
        std::fs::write(dir.join("project.toml"), with_damping(&base, xi)?)?;
        let t = Instant::now();
        let r = p.run(&load(dir)?, None)?;
        edits.push(t.elapsed().as_secs_f64());
        anyhow::ensure!((r.modes[0].xi - xi).abs() < 1e-15, "the edit took effect");
    }
    anyhow::ensure!(
        p.counters.modes_solved + p.counters.modes_loaded == 1,
        "a damping edit never touches the modes"
    );
    println!(
        "damping edit → new results (warm pipeline, in process): median {:.1} ms, min {:.1} ms (target < 100 ms)",
        1e3 * median(edits.clone()),
        1e3 * min(&edits)
    );

    // The watcher's path: a damping edit on disk → `Done` from a live set (worker thread,
    // fingerprint, project load, pipeline), requested directly so the debounce is excluded.
    {
        use deckspec::project::{Live, LiveEvent, LiveOptions};
        std::fs::write(dir.join("project.toml"), &base)?;
        let (tx, rx) = std::sync::mpsc::channel();
        let live = Live::start_with(vec![dir.to_path_buf()], LiveOptions::default(), |_, r| r, tx);
        let wait_done = || loop {
            match rx.recv_timeout(std::time::Duration::from_secs(120)) {
                Ok(LiveEvent::Done { result, .. }) => return Ok(result),
                Ok(LiveEvent::Failed { error, .. }) => anyhow::bail!("live run failed: {error}"),
                Ok(_) => {}
                Err(e) => anyhow::bail!("no live result: {e}"),
            }
        };
        wait_done()?;
        let mut live_edits = Vec::new();
        for i in 0..9 {
            let xi = 0.03 + 0.004 * f64::from(i + 1);
            std::fs::write(dir.join("project.toml"), with_damping(&base, xi)?)?;
            let t = Instant::now();
            live.request(dir);
            let r = wait_done()?;
            live_edits.push(t.elapsed().as_secs_f64());
            anyhow::ensure!((r.modes[0].xi - xi).abs() < 1e-15, "the edit took effect");
        }
        println!(
            "damping edit on disk → Done from Live (worker thread, excluding the debounce): median {:.1} ms, min {:.1} ms, max {:.1} ms (target < 100 ms)",
            1e3 * median(live_edits.clone()),
            1e3 * min(&live_edits),
            1e3 * live_edits.iter().copied().fold(0.0, f64::max)
        );
    }

    // A density edit: assembly, numeric factorisation and Lanczos again; the symbolic
    // analysis is kept.
    {
        std::fs::write(dir.join("project.toml"), &base)?;
        let mut p = Pipeline::new();
        p.disk_cache = false;
        p.run(&load(dir)?, None)?;
        let inp = dir.join("crane.inp");
        let text = std::fs::read_to_string(&inp)?;
        let at = text.find("*DENSITY").ok_or_else(|| anyhow::anyhow!("no *DENSITY in crane.inp"))?;
        let line_end = at + text[at..].find('\n').unwrap_or(0) + 1;
        let value_end = line_end + text[line_end..].find(['\n', ',']).unwrap_or(0);
        let rho: f64 = text[line_end..value_end].trim().parse()?;
        let edited = format!("{}{}{}", &text[..line_end], rho * 1.02, &text[value_end..]);
        std::fs::write(&inp, edited)?;
        let t = Instant::now();
        let r = p.run(&load(dir)?, None)?;
        let s = t.elapsed().as_secs_f64();
        let c = p.counters;
        anyhow::ensure!((c.symbolic, c.numeric_factor) == (1, 2), "the symbolic analysis was reused: {c:?}");
        println!(
            "density edit (+2 % on the first material) → new results: {s:.3} s [modes {:.3}], symbolic analyses {} for {} numeric factorisations",
            r.timings.modes_s, c.symbolic, c.numeric_factor
        );
        std::fs::write(&inp, text)?;
    }

    if sweeps_in_project > 0 {
        std::fs::write(dir.join("project.toml"), &full_text)?;
        let mut p = Pipeline::new();
        let r = p.run(&load(dir)?, None)?;
        println!(
            "with the project's {} sweep(s) ({} sea states): sweep stage {:.3} s",
            r.sweeps.len(),
            r.sweeps.iter().map(|s| s.points).sum::<usize>(),
            r.timings.sweep_s
        );
        std::fs::write(dir.join("project.toml"), &base)?;
    }

    // Cold start of the `deckspec run` binary with a warm mode cache (process start to exit).
    let exe = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/release/deckspec");
    if exe.exists() {
        for (label, format) in [("table", "table"), ("JSON", "json")] {
            let mut v = Vec::new();
            for _ in 0..7 {
                let t = Instant::now();
                let out =
                    std::process::Command::new(&exe).args(["run", "--format", format]).arg(dir).output()?;
                v.push(t.elapsed().as_secs_f64());
                anyhow::ensure!(out.status.success(), "deckspec run failed");
            }
            println!(
                "`deckspec run --format {format}` process, warm mode cache ({label}): median {:.3} s, min {:.3} s (target < 0.5 s)",
                median(v.clone()),
                min(&v)
            );
        }
        println!("  (the folder for a whole-process timing tool: {})", dir.display());
        if std::env::var_os("DECKSPEC_BENCH_HOLD").is_some() {
            println!("  holding the folder until Enter");
            let mut s = String::new();
            std::io::stdin().read_line(&mut s)?;
        }
    } else {
        println!("(build target/release/deckspec to time the `deckspec run` process)");
    }
    Ok(())
}
