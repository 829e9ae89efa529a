//! Benchmark of a `[[sweep]]` (release): a 10 × 10 Hs × Tp sweep of the tutorial project's
//! beam-sea case (12 m mast, 10 modes, three outputs = 9 components, parametric vessel).
//! Prints the cold run (modes, both cases and the sweep), the sweep stage alone after a
//! damping edit (modes and basis reused: what an interactive damping change costs with a
//! sweep on screen), and the time per sea state.
//!
//! Run: `cargo bench --bench sweep`.

use std::path::Path;
use std::time::Instant;

use deckspec::project::{Pipeline, load};
use deckspec::response::damping::Damping;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> anyhow::Result<()> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
    let tmp = tempfile::tempdir()?;
    let dir = tmp.path();
    std::fs::copy(src.join("mast.inp"), dir.join("mast.inp"))?;
    let text = std::fs::read_to_string(src.join("project.toml"))?;
    std::fs::write(
        dir.join("project.toml"),
        format!(
            "{text}\n[[sweep]]\nname = \"10 x 10\"\ncase = \"design sea, beam\"\nhs = \"1:1:10\"\n\
             tp = \"4:1.5:17.5\"\n"
        ),
    )?;
    let mut project = load(dir)?;
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let t0 = Instant::now();
    let r = p.run(&project, None)?;
    let cold = t0.elapsed().as_secs_f64();
    let s = &r.sweeps[0];
    assert_eq!(s.points, 100, "a 10 x 10 sweep");
    println!(
        "tutorial project, sweep {} x {} ({} sea states, {} output components)",
        s.rows.values.len(),
        s.columns.values.len(),
        s.points,
        s.expected_max.len()
    );
    println!(
        "cold run (modes, 2 cases, sweep): {:.1} ms, of which sweep {:.1} ms",
        cold * 1e3,
        r.timings.sweep_s * 1e3
    );

    let mut times = Vec::new();
    for i in 0..7 {
        project.damping = Damping::Constant(0.02 + 0.001 * f64::from(i));
        let t0 = Instant::now();
        let r = p.run(&project, None)?;
        let total = t0.elapsed().as_secs_f64();
        assert_eq!(r.sweeps[0].points, 100);
        times.push((r.timings.sweep_s, total));
    }
    let sweep = median(times.iter().map(|t| t.0).collect());
    let total = median(times.iter().map(|t| t.1).collect());
    println!(
        "damping edit → new results (median of 7): {:.1} ms total, sweep stage {:.1} ms ({:.2} ms per sea state)",
        total * 1e3,
        sweep * 1e3,
        sweep * 1e3 / 100.0
    );
    println!(
        "  shared deck kernels {} for {} sea states, convergence checked at {}",
        r.sweeps[0].deck_kernels, r.sweeps[0].points, r.sweeps[0].convergence_checks
    );
    println!("counters: {:?}", p.counters);

    // The per-point cost before the sweep shared work: each point as a whole case (its own
    // deck kernel, grid-convergence check and output overlaps), on 10 of the points.
    use deckspec::input::Preread;
    use deckspec::project::StageCounters;
    use deckspec::project::file::CaseKind;
    use deckspec::project::stage::excitation::case_files;
    use deckspec::project::stage::{
        basis_stage, damping_ratios, excitation_stage, modes_stage, parse_stage, response_stage,
    };
    let model = parse_stage(&project.model.file, Preread::default()).model?;
    let analysis = modes_stage(&project, &model, &mut None, &mut StageCounters::default(), &|_| {})?;
    let (basis, _) = basis_stage(&project, &model, &analysis)?;
    let xi = damping_ratios(&project, &basis)?;
    let case =
        project.cases.iter().find(|c| c.name == "design sea, beam").ok_or_else(|| anyhow::anyhow!("case"))?;
    let files = case_files(case)?;
    let mut per = Vec::new();
    for k in 0..10 {
        let mut c = case.clone();
        if let CaseKind::Sea { sea, .. } = &mut c.kind {
            sea.hs = 1.0 + f64::from(k % 10);
            sea.tp = 4.0 + 1.5 * f64::from(k);
        }
        let t0 = Instant::now();
        let e = excitation_stage(&project, &c, &files)?;
        let _ = response_stage(&project, &c, &basis, &e, &[], &xi)?;
        per.push(t0.elapsed().as_secs_f64());
    }
    println!(
        "a sea state run as a whole case (the sweep's per-point path before): median {:.2} ms",
        median(per) * 1e3
    );
    Ok(())
}
