//! Benchmark of issue #19 (release): the prestressed modes (linear static solve under
//! self-weight, the stress stiffness of its state, the modes of K + K_σ, whose solve proves
//! K + K_σ positive definite so that no separate buckling check runs) against the modes
//! alone, on the sample b570 crane (30 modes, the project's mass formulation; medians and
//! minima of `DECKSPEC_PRESTRESS_RUNS`, default 3). It also times the explicit stability
//! check (its own DOF numbering, assembly, symbolic analysis and LDLᵀ, what every prestressed
//! solve made before) and compares the frequencies with those of a solve that shares
//! nothing with the static solve (its own symbolic analysis).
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
        // the static solve and K_σ (the prestressed run's element stage)
        statics.push(b.timing.elements);
        f_pre = b.frequency_hz(0);
    }
    // where the extra time goes: the static solve alone (element matrices, DOF numbering,
    // assembly, symbolic analysis and Cholesky of K), that plus K_σ, and that plus the
    // explicit stability check (its own numbering, assembly, symbolic analysis and LDLᵀ)
    let (mut solve, mut unchecked, mut whole) = (vec![], vec![], vec![]);
    for _ in 0..runs {
        let t = Instant::now();
        deckspec::statics::solve_static(&model, &case, model.size())?;
        solve.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        deckspec::statics::prestress_unchecked(&model, &case, model.size())?;
        unchecked.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        deckspec::statics::prestress(&model, &case, model.size())?;
        whole.push(t.elapsed().as_secs_f64());
    }
    println!(
        "b570: static solve alone {:.3} / {:.3} s, + K_σ {:.3} / {:.3} s, + explicit stability check {:.3} / {:.3} s \
         (min / median)",
        minimum(&solve),
        median(solve.clone()),
        minimum(&unchecked),
        median(unchecked.clone()),
        minimum(&whole),
        median(whole.clone())
    );
    // the same frequencies as a solve with its own symbolic analysis (nothing shared)
    let (shared, _) = analyse_prestressed(&model, &case, &opts)?;
    let (state, elems) = deckspec::statics::prestress(&model, &case, model.size())?;
    let held = deckspec::statics::held_by_tension(&model, &state);
    let own = deckspec::modes::ModalAnalysis::from_elements(&held, &elems, &opts, Default::default())?;
    let worst = (0..shared.modes.len())
        .map(|i| (shared.frequency_hz(i) / own.frequency_hz(i) - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "b570: {} prestressed frequencies with the shared analysis against their own: largest relative \
         difference {worst:.1e}",
        shared.modes.len()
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
