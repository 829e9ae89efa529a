//! Benchmark of the report figures (release): every figure `deckspec export` writes for
//! projects/tutorial-mast (both cases), built from a finished run and rendered to PNG at the
//! default 1600 × 1000 px, 150 dpi; also the build and render times per figure kind, and the
//! SVG variant. Target (issue 8): all figures in under 2 s.
//!
//! Run: `cargo bench --bench export`.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use deckspec::export::{self, RenderOptions};
use deckspec::project::{Pipeline, load};
use deckspec::report::{self as figures, FigureContext};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> anyhow::Result<()> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
    let project = load(&dir)?;
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let run = p.run(&project, None)?;
    let cx = FigureContext::new(&run);
    let opts = RenderOptions::default();
    export::register_font()?;

    let mut totals = Vec::new();
    let mut per_kind: BTreeMap<&'static str, (f64, f64, usize)> = BTreeMap::new();
    let mut count = 0;
    let mut bytes = 0;
    for _ in 0..5 {
        let t0 = Instant::now();
        let t_build = Instant::now();
        let list = figures::all_figures(&cx, None, 0);
        let build_s = t_build.elapsed().as_secs_f64();
        count = 0;
        bytes = 0;
        for (stem, fig) in &list {
            let Ok(fig) = fig else { anyhow::bail!("{stem}: not built") };
            let t = Instant::now();
            let png = export::render_png(fig, &opts)?;
            let e = per_kind.entry(fig.kind.stem()).or_default();
            e.1 += t.elapsed().as_secs_f64();
            e.2 += 1;
            count += 1;
            bytes += png.bytes.len();
        }
        let _ = build_s;
        totals.push(t0.elapsed().as_secs_f64());
    }
    // Build time per kind (separately, so render and build do not mix).
    for _ in 0..5 {
        let c0 = 0;
        for (kind, t) in [
            ("overlap", time(|| figures::overlap(&cx, c0, None, deckspec::plot::Scale::Linear).map(|_| ()))),
            ("deck-psd", time(|| figures::deck_psd(&cx, c0).map(|_| ()))),
            ("response-psd", time(|| figures::response_psd(&cx, c0, &[0, 1, 2]).map(|_| ()))),
            ("modal-mass", time(|| figures::modal_mass(&cx).map(|_| ()))),
            ("extremes", time(|| figures::extremes(&cx, c0, 0, None).map(|_| ()))),
            ("mode-shape", time(|| figures::mode_shape(&cx, 0, figures::View::Iso).map(|_| ()))),
        ] {
            per_kind.entry(kind).or_default().0 += t;
        }
    }
    println!(
        "export bench: {count} figures of projects/tutorial-mast at {}×{} px, {} dpi ({:.1} MB of PNG)",
        opts.width,
        opts.height,
        opts.dpi,
        bytes as f64 / 1e6
    );
    println!(
        "  all figures, build + PNG render: median {:.3} s over 5 runs (target < 2 s)",
        median(totals.clone())
    );
    println!("  per kind: build (one figure, mean) / render (mean):");
    for (kind, (b, r, n)) in &per_kind {
        println!(
            "    {kind:<13} {:>8.2} ms / {:>8.2} ms",
            1e3 * b / 5.0,
            if *n > 0 { 1e3 * r / *n as f64 } else { 0.0 }
        );
    }
    let fig = figures::deck_psd(&cx, 0)?;
    let t = Instant::now();
    let (svg, _) = export::render_svg(&fig, &opts)?;
    println!("  deck PSD as SVG: {:.2} ms ({} kB)", 1e3 * t.elapsed().as_secs_f64(), svg.len() / 1000);
    Ok(())
}

fn time(f: impl FnOnce() -> Result<(), deckspec::plot::PlotError>) -> f64 {
    let t = Instant::now();
    f().expect("figure builds");
    t.elapsed().as_secs_f64()
}
