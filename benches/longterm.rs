//! Speed of the long-term and fatigue core (release): 200 cells × 8 headings (1,600 sea
//! states) × 50 stress outputs from given moments — long-term distribution, 20- and
//! 100-year return values, a 41-point exceedance curve and all five damage methods on the
//! two-slope DNV D curve per output — and, separately, the PSD engine's cost of one sea
//! state (Λ matrices for 30 modes + 50 outputs' moments), which the pipeline pays per cell.
//! Prints the timings; the target for the whole long-term run with warm modes is
//! ≤ 2 s. Last, the project stage itself: the b570 sample crane (30 modes) with a
//! 20 Hs × 10 Tp scatter at 8 headings (1,600 sea states) and 55 outputs (the sample's 28
//! components and three more shells' nine stresses, 36 with fatigue), its modes solved once,
//! then re-evaluated after a damping edit (warm modes: what a live edit costs).

use deckspec::excitation::base::{DeckPsd, Interpolation};
use deckspec::modal::{ModalBasis, OutputCoefficients, Quantity};
use deckspec::response::fatigue::FatigueSpec;
use deckspec::response::fatigue::sn::{Environment, SnCurve};
use deckspec::response::grid::GridOptions;
use deckspec::response::longterm::report::{FatigueInput, OutputInput, evaluate_set};
use deckspec::response::longterm::{Cell, CellSet, LongTermOptions};
use deckspec::response::psd::{PsdEngine, PsdOptions};
use deckspec::response::stats::Moments;
use num_complex::Complex64;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::time::Instant;

const CELLS: usize = 1_600;
const OUTPUTS: usize = 50;
const MODES: usize = 30;

/// Moments of a plausible stress response per (output, cell): σ growing with Hs, ν₀⁺
/// 0.1–0.6 Hz, α₁ ≥ α₂ in (0.4, 0.95).
fn moments(rng: &mut ChaCha8Rng, hs: f64) -> Moments {
    let sigma = (2.0 + 8.0 * rng.random::<f64>()) * 1e6 * hs;
    let nu0 = 0.1 + 0.5 * rng.random::<f64>();
    let a2 = 0.4 + 0.55 * rng.random::<f64>();
    let a1 = a2 + (1.0 - a2) * rng.random::<f64>();
    let m0 = sigma * sigma;
    let m2 = m0 * (2.0 * PI * nu0).powi(2);
    Moments { m0, m1: a1 * (m0 * m2).sqrt(), m2, m4: (m2 / a2).powi(2) / m0 }
}

fn core() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut cells = Vec::with_capacity(CELLS);
    for h in 0..8 {
        for i in 0..20 {
            for j in 0..10 {
                let p = if (i + j) % 7 == 0 { 0.0 } else { rng.random::<f64>() };
                cells.push(Cell {
                    hs_m: 0.5 + 0.5 * i as f64,
                    tp_s: 4.0 + j as f64,
                    heading_deg: 45.0 * h as f64,
                    probability: p,
                });
            }
        }
    }
    let set = CellSet::new(cells).expect("cells");
    let moments: Vec<Vec<Moments>> =
        (0..OUTPUTS).map(|_| set.cells.iter().map(|c| moments(&mut rng, c.hs_m)).collect()).collect();
    let names: Vec<String> = (0..OUTPUTS).map(|k| format!("weld {k}")).collect();
    let spec = FatigueSpec::new(SnCurve::dnv("D", Environment::Air).expect("D"));
    let opts = LongTermOptions::default();
    for (label, with_fatigue) in [("long-term only", false), ("long-term + fatigue", true)] {
        let inputs: Vec<OutputInput> = names
            .iter()
            .zip(&moments)
            .map(|(n, m)| OutputInput {
                name: n,
                unit: "Pa",
                moments: m,
                means: None,
                fatigue: with_fatigue.then_some(FatigueInput { spec: &spec, fractional: None }),
            })
            .collect();
        let mut best = f64::INFINITY;
        let mut check = 0.0;
        for _ in 0..5 {
            let t = Instant::now();
            let r = evaluate_set("bench", &set, &inputs, &opts).expect("evaluates");
            best = best.min(t.elapsed().as_secs_f64());
            check += r.outputs.iter().map(|o| o.return_values[1].value).sum::<f64>();
            check += r.outputs.iter().filter_map(|o| o.fatigue.as_ref()).map(|f| f.damage).sum::<f64>();
        }
        println!(
            "{label}: {CELLS} cells × {OUTPUTS} outputs, best of 5 {:.1} ms ({} rayon threads) [checksum {check:.4e}]",
            best * 1e3,
            rayon::current_num_threads()
        );
    }
}

/// 30 modes 1–60 Hz, 50 outputs, and a rank-2 deck PSD (JONSWAP Hs 4 m, Tp `tp` s).
fn engine_per_sea_state() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let omega: Vec<f64> = (0..MODES).map(|i| 2.0 * PI * 60f64.powf(i as f64 / (MODES - 1) as f64)).collect();
    let participation = (0..MODES)
        .map(|i| {
            let s = 1.0 / (1.0 + i as f64);
            std::array::from_fn(|k| s * (rng.random::<f64>() - 0.5) * if k < 3 { 30.0 } else { 5.0 })
        })
        .collect();
    let outputs = (0..OUTPUTS)
        .map(|j| OutputCoefficients {
            name: format!("out {j}"),
            quantity: Quantity::Stress,
            derivative: 0,
            modal: (0..MODES).map(|_| 1e8 * (rng.random::<f64>() - 0.5)).collect(),
            direct: [0.0; 6],
        })
        .collect();
    let basis = ModalBasis { omega, participation, total_mass: [1e4; 6], reference_point: [0.0; 3], outputs };
    let opts = PsdOptions {
        grid: GridOptions { points_per_mode: 16, background_points: 60, ..GridOptions::default() },
        check_convergence: false,
        ..PsdOptions::default()
    };
    let xi = vec![0.02; MODES];
    let n = 16;
    let t = Instant::now();
    let mut check = 0.0;
    for k in 0..n {
        let tp = 5.0 + k as f64 * 0.5;
        let d = deck(0.2, 500.0, 60, tp);
        let e = PsdEngine::new(&basis, &d, &xi, &opts).expect("engine");
        let m = e.moments_many(&basis.outputs).expect("moments");
        check += m[0].m0;
    }
    let per = t.elapsed().as_secs_f64() / n as f64;
    println!(
        "PSD engine per sea state (Λ₀…Λ₄ on the grid for {MODES} modes + moments of {OUTPUTS} outputs): {:.2} ms \
         → × {CELLS} cells ≈ {:.2} s [checksum {check:.3e}]",
        per * 1e3,
        per * CELLS as f64
    );
}

fn jonswap(w: f64, tp: f64) -> f64 {
    let (hs, wp, gamma) = (4.0, 2.0 * PI / tp, 3.3_f64);
    let spm = 5.0 / 16.0 * hs * hs * wp.powi(4) * w.powi(-5) * (-1.25 * (w / wp).powi(-4)).exp();
    let sig = if w <= wp { 0.07 } else { 0.09 };
    (1.0 - 0.287 * gamma.ln()) * spm * gamma.powf((-(w - wp).powi(2) / (2.0 * sig * sig * wp * wp)).exp())
}

fn deck(lo: f64, hi: f64, n: usize, tp: f64) -> DeckPsd {
    let omega: Vec<f64> = (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect();
    let s = omega
        .iter()
        .map(|&w| {
            let e = jonswap(w, tp);
            let a1 = [0.3, 0.5, 1.0, 0.02, 0.05, 0.0].map(|x| Complex64::from_polar(x * w * w, 0.3 * w));
            let a2 = [0.5, 0.2, 0.8, 0.04, 0.01, 0.01].map(|x| Complex64::from_polar(x * w * w, -0.7 * w));
            let mut m = [[Complex64::new(0.0, 0.0); 6]; 6];
            for p in 0..6 {
                for q in 0..6 {
                    m[p][q] = (a1[p] * a1[q].conj() * 0.6 + a2[p] * a2[q].conj() * 0.4) * e;
                }
            }
            m
        })
        .collect();
    DeckPsd { omega, s, mean: [0.0; 6], interpolation: Interpolation::Linear }
}

/// The sample's own set: timing and the figures quoted in assets/manual/sample-projects.md.
fn sample_set(name: &str) {
    use deckspec::project::{Pipeline, load};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("projects").join(name);
    let mut project = load(&dir).expect("sample loads");
    project.sweeps.clear();
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let r = p.run(&project, None).expect("sample runs");
    let lt = &r.long_term[0];
    println!(
        "{name} sample set: {} cells, {} sea states run, {} outputs, {} deck kernels: {:.2} s",
        lt.report.cells,
        lt.sea_states,
        lt.report.outputs.len(),
        lt.deck_kernels,
        r.timings.long_term_s
    );
    for o in &lt.report.outputs {
        let design = r.cases[0]
            .outputs
            .iter()
            .find(|c| c.name == o.name)
            .and_then(|c| c.davenport.expected_max.value());
        let rv: Vec<String> =
            o.return_values.iter().map(|v| format!("{} y {:.4e}", v.return_period_years, v.value)).collect();
        let f = o.fatigue.as_ref().map_or(String::new(), |f| {
            format!(
                "; fatigue {}: damage {:.3e} (NB {:.3e}, WL {:.3e}, BT {:.3e}, ZB {:.3e}), life {:?} y, Δσ_eq {:.3} MPa",
                f.method.key(),
                f.damage,
                f.methods.narrow_band,
                f.methods.wirsching_light,
                f.methods.benasciutti_tovo,
                f.methods.zhao_baker,
                f.life_years,
                f.equivalent_stress_range_pa * 1e-6
            )
        });
        println!("  {} [{}]: {} (design sea E[max] {design:?}){f}", o.name, o.unit, rv.join(", "));
    }
    for u in &lt.fatigue_ranking {
        println!("  utilisation {}: {:.3e}", u.output, u.utilisation);
    }
    for w in &lt.warnings {
        println!("  {w}");
    }
}

/// The `[[long_term]]` stage of the b570 sample, warm modes, over 1,600 sea states and over
/// the sample's own set.
fn project_stage() {
    use deckspec::project::{Pipeline, load};
    use deckspec::response::damping::Damping;
    use deckspec::response::longterm::HeadingDistribution;
    use std::fmt::Write as _;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/b570-crane");
    let mut project = load(&dir).expect("b570 loads");
    project.sweeps.clear();
    let mut p = Pipeline::new();
    p.disk_cache = false;
    // 20 Hs × 10 Tp, every cell non-zero, at 8 headings.
    let tmp = std::env::temp_dir().join(format!("deckspec-bench-longterm-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temp dir");
    let mut csv = String::from("# values = count\nhs_m");
    for j in 0..10 {
        let _ = write!(csv, ",{}", 5.0 + j as f64);
    }
    for i in 0..20 {
        let _ = write!(csv, "\n{}", 0.5 + 0.5 * i as f64);
        for j in 0..10 {
            let _ = write!(csv, ",{}", 1 + (i * 7 + j * 3) % 11);
        }
    }
    let file = tmp.join("scatter.csv");
    std::fs::write(&file, csv + "\n").expect("write scatter");
    project.long_terms[0].scatter = file;
    project.long_terms[0].headings = HeadingDistribution::uniform((0..8).map(|k| 45.0 * k as f64).collect());
    // 50 outputs and more: three more pedestal shells' stresses (9 components each) beside the
    // sample's 28 components, each with the sample's fatigue request.
    let weld = project.outputs.iter().find(|o| o.name == "pedestal weld").expect("the weld output").clone();
    let request = project.long_terms[0].fatigue[0].clone();
    for e in [19, 20, 21] {
        let mut o = weld.clone();
        o.name = format!("pedestal shell {e}");
        o.target = deckspec::project::file::OutputTarget::Element(e);
        let mut f = request.clone();
        f.output.clone_from(&o.name);
        project.outputs.push(o);
        project.long_terms[0].fatigue.push(f);
    }
    let r = p.run(&project, None).expect("1,600 sea states");
    let first = r.timings.long_term_s;
    project.damping = Damping::Constant(0.03);
    let solved = p.counters.modes_solved;
    let r = p.run(&project, None).expect("after a damping edit");
    assert_eq!(p.counters.modes_solved, solved, "warm modes");
    let lt = &r.long_term[0];
    println!(
        "b570, 20 × 10 scatter × 8 headings: {} cells, {} outputs ({} with fatigue), {} deck kernels: {:.2} s; \
         after a damping edit (warm modes, kernels rebuilt) {:.2} s; {} rayon threads",
        lt.sea_states,
        lt.report.outputs.len(),
        lt.report.outputs.iter().filter(|o| o.fatigue.is_some()).count(),
        lt.deck_kernels,
        first,
        r.timings.long_term_s,
        rayon::current_num_threads()
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

fn main() {
    core();
    engine_per_sea_state();
    sample_set("b570-crane");
    sample_set("b577-crane");
    project_stage();
}
