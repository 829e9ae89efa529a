//! Benchmark of issue #19 (release): the prestressed modes (linear static solve under
//! self-weight, the stress stiffness of its state, the buckling check, the modes of K + K_σ)
//! against the modes alone, on the sample b570 crane (30 modes, the project's mass
//! formulation; medians and minima of `DECKSPEC_PRESTRESS_RUNS`, default 3).
//!
//! b570, not b577: under gravity b577's static K is singular (its luffing ropes are chains of
//! inclined T3D2 whose inner nodes nothing elastic holds across the rope, `prestress.md`), so
//! its prestressed modes cannot be computed by linear statics. b570 (beams, shells, point
//! masses) carries its self-weight, and it is the larger of the two models that can; the
//! tutorial mast is a small model where fixed costs dominate.
//!
//! Run: `cargo bench --bench prestress`.

use std::time::Instant;

use deckspec::input::Preread;
use deckspec::model::LoadCase;
use deckspec::modes::{ModalOptions, analyse, analyse_prestressed};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn minimum(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn main() -> anyhow::Result<()> {
    let runs = std::env::var("DECKSPEC_PRESTRESS_RUNS")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(3)
        .max(1);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/projects/b570-crane");
    let project = deckspec::project::load(std::path::Path::new(dir))?;
    let mut model = deckspec::project::stage::parse_stage(&project.model.file, Preread::default()).model?;
    model.mass_formulation = project.model.mass;
    let mut opts = ModalOptions::default();
    opts.eigen.modes = 30;
    let case = LoadCase::new("self-weight").with_gravity([0.0, 0.0, -9.80665]);
    let (mut plain, mut pre, mut statics) = (vec![], vec![], vec![]);
    let (mut f_plain, mut f_pre, mut n) = (0.0, 0.0, 0);
    for _ in 0..runs {
        let t = Instant::now();
        let a = analyse(&model, &opts)?;
        plain.push(t.elapsed().as_secs_f64());
        f_plain = a.frequency_hz(0);
        n = a.system.n();
        let t = Instant::now();
        let (b, _) = analyse_prestressed(&model, &case, &opts)?;
        pre.push(t.elapsed().as_secs_f64());
        // the static solve, K_σ and the stability check (the prestressed run's element stage)
        statics.push(b.timing.elements);
        f_pre = b.frequency_hz(0);
    }
    // where the extra time goes: the static solve alone (element matrices, DOF numbering,
    // assembly, symbolic analysis and Cholesky of K) and the whole prestress stage (that plus
    // K_σ and the stability check's own numbering, assembly, symbolic analysis and LDLᵀ)
    let (mut solve, mut whole) = (vec![], vec![]);
    for _ in 0..runs {
        let t = Instant::now();
        deckspec::statics::solve_static(&model, &case, model.size())?;
        solve.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        deckspec::statics::prestress(&model, &case, model.size())?;
        whole.push(t.elapsed().as_secs_f64());
    }
    println!(
        "b570: static solve alone {:.3} / {:.3} s, static solve + K_σ + stability check {:.3} / {:.3} s (min / median)",
        minimum(&solve),
        median(solve.clone()),
        minimum(&whole),
        median(whole.clone())
    );
    let (mp, mq) = (median(plain.clone()), median(pre.clone()));
    println!(
        "b570 under self-weight, {n} free DOFs, 30 modes, {runs} runs (min / median): modes alone {:.3} / {:.3} s, \
         prestressed {:.3} / {:.3} s (static state + K_σ + stability {:.3} / {:.3} s): {:+.1} % (median); \
         f1 {f_plain:.6} Hz unloaded, {f_pre:.6} Hz prestressed",
        minimum(&plain),
        mp,
        minimum(&pre),
        mq,
        minimum(&statics),
        median(statics.clone()),
        100.0 * (mq / mp - 1.0),
    );
    Ok(())
}
