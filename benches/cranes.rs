//! Benchmark of the sample cranes (release): for `projects/b570-crane` and
//! `projects/b577-crane`, the cold modal solve (parse, elements, assembly, factorisation,
//! Lanczos, Sturm check; no mode cache), the full project run with a warm mode cache (a
//! fresh pipeline reopening the project: modes from `.deckspec/`, reassembly for the
//! participation factors, every case's excitation and response) without the `[[sweep]]`s
//! (medians of 3), and once with them (the sweep stage's time and its cost per sea state).
//!
//! First, the eigen solve alone on each crane's K and M (`deckspec::modes::analyse` with the
//! project's mass formulation, 30 modes, medians and minima of `DECKSPEC_CRANES_RUNS`, default 3),
//! with scipy's `eigsh` on the same matrices in the same run for the ratio (skipped with
//! `DECKSPEC_CRANES_SCIPY=0`); `DECKSPEC_CRANES_OVERLAP=0` makes the Sturm check after the
//! Lanczos run, `DECKSPEC_CRANES_SUBSPACE` / `DECKSPEC_CRANES_EXTRA` set the Krylov subspace and
//! the pairs kept at a restart beyond the wanted ones (issue #21's A/B runs);
//! `DECKSPEC_CRANES_SOLVER_ONLY=1` stops there.
//!
//! Run: `cargo bench --bench cranes`.

#[path = "common/scipy.rs"]
mod scipy;

use std::path::Path;
use std::time::Instant;

use deckspec::input::Preread;
use deckspec::project::{Pipeline, StageCounters, load};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn minimum(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The eigen solve alone on the project's model, with issue #21's options from the environment.
fn solver(name: &str, project: &deckspec::project::Project) -> anyhow::Result<()> {
    use deckspec::eigen::EigenOptions;
    let env = |k: &str| std::env::var(k).ok().and_then(|s| s.parse::<usize>().ok());
    let runs = env("DECKSPEC_CRANES_RUNS").unwrap_or(3).max(1);
    let mut model = deckspec::project::stage::parse_stage(&project.model.file, Preread::default()).model?;
    model.mass_formulation = project.model.mass;
    let defaults = EigenOptions::default();
    let eigen = EigenOptions {
        modes: 30,
        subspace: env("DECKSPEC_CRANES_SUBSPACE").or(defaults.subspace),
        restart_extra: env("DECKSPEC_CRANES_EXTRA").or(defaults.restart_extra),
        sturm_overlap: std::env::var("DECKSPEC_CRANES_OVERLAP").map_or(defaults.sturm_overlap, |v| v != "0"),
        ..defaults
    };
    let opts = deckspec::modes::ModalOptions { eigen: eigen.clone(), reference: None };
    let (mut total, mut eig, mut lanczos, mut sturm) = (vec![], vec![], vec![], vec![]);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let a = deckspec::modes::analyse(&model, &opts)?;
        total.push(t.elapsed().as_secs_f64());
        eig.push(a.timing.factor + a.timing.solve);
        lanczos.push(a.timing.solve);
        sturm.push(a.timing.sturm);
        last = Some(a);
    }
    let a = last.ok_or_else(|| anyhow::anyhow!("no run"))?;
    let s = a.modes.stats;
    println!(
        "{name}: eigen solve alone, {} free DOFs, 30 modes, {runs} runs (min / median): whole analysis {:.3} / {:.3} s, \
         factor + Lanczos {:.3} / {:.3} s, Lanczos {:.3} / {:.3} s, Sturm check waited for {:.3} / {:.3} s; {} block \
         solves of {} ({} vectors), {} restarts; subspace {:?}, restart extra {:?}, Sturm overlap {} (decided ahead: {}); \
         max residual {:.2e}",
        a.system.n(),
        minimum(&total),
        median(total.clone()),
        minimum(&eig),
        median(eig.clone()),
        minimum(&lanczos),
        median(lanczos),
        minimum(&sturm),
        median(sturm),
        s.block_solves,
        eigen.block_for(s.nnz_l),
        s.block_solves * eigen.block_for(s.nnz_l),
        s.restarts,
        eigen.subspace,
        eigen.restart_extra,
        eigen.sturm_overlap,
        s.sturm_ahead,
        a.modes.residual.iter().copied().fold(0.0, f64::max)
    );
    scipy::compare(&a, median(eig), "DECKSPEC_CRANES_SCIPY")
}

fn main() -> anyhow::Result<()> {
    let solver_only = std::env::var("DECKSPEC_CRANES_SOLVER_ONLY").is_ok_and(|v| v == "1");
    for name in ["b570-crane", "b577-crane"] {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects").join(name);
        let tmp = tempfile::tempdir()?;
        for f in std::fs::read_dir(&src)? {
            let f = f?.path();
            if f.is_file() {
                std::fs::copy(&f, tmp.path().join(f.file_name().unwrap_or_default()))?;
            }
        }
        let project = load(tmp.path())?;
        solver(name, &project)?;
        if solver_only {
            continue;
        }

        // Cold modal solve, without the disk cache.
        let mut cold = Vec::new();
        let mut split = None;
        for _ in 0..3 {
            let t = Instant::now();
            let model =
                deckspec::project::stage::parse_stage(&project.model.file, Preread::default()).model?;
            let a = deckspec::project::stage::modes_stage(
                &project,
                &model,
                &mut None,
                &mut StageCounters::default(),
                &|_| {},
            )?;
            cold.push(t.elapsed().as_secs_f64());
            split = Some((a.system.n(), a.modes.len(), a.timing, a.frequency_hz(0), a.modes.stats));
        }
        if let Some((n, modes, t, f1, stats)) = split {
            println!(
                "{name}: {n} free DOFs, {modes} modes, f1 = {f1:.3} Hz; cold modal solve median {:.3} s \
                 [elements {:.3}, assemble {:.3}, factor {:.3}, Lanczos {:.3}, Sturm {:.3}]; {} block solves, \
                 {} restarts (default tolerance {:.0e})",
                median(cold),
                t.elements,
                t.assemble,
                t.factor,
                t.solve,
                t.sturm,
                stats.block_solves,
                stats.restarts,
                deckspec::eigen::EigenOptions::default().tol
            );
        }

        // Full run: first one fills the cache, then reopen with a warm cache.
        let without_sweeps = || -> anyhow::Result<deckspec::project::Project> {
            let mut p = load(tmp.path())?;
            p.sweeps.clear();
            Ok(p)
        };
        Pipeline::new().run(&without_sweeps()?, None)?;
        let mut warm = Vec::new();
        let mut stages = None;
        for _ in 0..3 {
            let t = Instant::now();
            let mut p = Pipeline::new();
            let r = p.run(&without_sweeps()?, None)?;
            warm.push(t.elapsed().as_secs_f64());
            assert_eq!(p.counters.modes_loaded, 1, "the warm run must load the modes");
            stages = Some(r.timings);
        }
        if let Some(s) = stages {
            println!(
                "{name}: full run with warm mode cache median {:.3} s [parse {:.3}, modes {:.3}, basis {:.3}, \
                 excitation {:.3}, response {:.3}]",
                median(warm),
                s.parse_s,
                s.modes_s,
                s.basis_s,
                s.excitation_s,
                s.response_s
            );
        }
        let t = Instant::now();
        let r = Pipeline::new().run(&load(tmp.path())?, None)?;
        let total = t.elapsed().as_secs_f64();
        let points: usize = r.sweeps.iter().map(|s| s.points).sum();
        println!(
            "{name}: full run with warm mode cache and its {} sweeps ({points} sea states): {total:.3} s, \
             sweep stage {:.3} s ({:.3} s per sea state)",
            r.sweeps.len(),
            r.timings.sweep_s,
            r.timings.sweep_s / points.max(1) as f64
        );
    }
    Ok(())
}
