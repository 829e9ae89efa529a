//! Benchmark of the solid elements (release): the element assembly rate (element matrices
//! per second) of C3D10 and C3D20R, and 30 modes of a ~30,000-DOF C3D10 block (a 2.2 ×
//! 0.7 × 0.7 m steel column clamped at its base, 22 × 7 × 7 cells of 0.1 m, six
//! tetrahedra each: 6,468 elements, 29,700 free DOFs), with the fill-reducing ordering the
//! factorisation chose, its fill and where the time goes (elements, assembly, symbolic +
//! numeric factorisation, Lanczos, Sturm check). Target for the whole solve: ≤ 3 s.
//!
//! Run: `cargo bench --bench solid` (`DECKSPEC_SOLID_RUNS` = repetitions, default 3;
//! `DECKSPEC_SOLID_CELLS=nx,ny,nz` another block: `38,10,10` is issue #18's ~100,000-DOF case,
//! a 3.8 × 1.0 × 1.0 m column of 22,800 C3D10, 100,548 free DOFs; `DECKSPEC_SOLID_BLOCK` = the
//! Lanczos block size, default 0 = automatic).

use std::time::Instant;

use deckspec::eigen::EigenOptions;
use deckspec::generate::solid_block::{SolidBlock, Step};
use deckspec::model::ElementType;
use deckspec::modes::{ModalOptions, analyse};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Element matrices of every element of `kind` in a block of `cells`, sequentially and on
/// all threads: elements per second (median of `runs`).
fn assembly_rate(kind: ElementType, cells: [usize; 3], runs: usize) -> anyhow::Result<()> {
    use rayon::prelude::*;
    let block =
        SolidBlock::steel(kind, [0.1 * cells[0] as f64, 0.1 * cells[1] as f64, 0.1 * cells[2] as f64], cells);
    let (_, model) = block.build("rate.inp", Step::Frequency(1)).map_err(anyhow::Error::msg)?;
    let n = model.elements.len();
    let size = model.size();
    let (mut seq, mut par) = (Vec::new(), Vec::new());
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        for e in 0..n {
            std::hint::black_box(deckspec::element::element_matrices_in(&model, e, size)?);
        }
        seq.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let all = (0..n)
            .into_par_iter()
            .map(|e| deckspec::element::element_matrices_in(&model, e, size))
            .collect::<Result<Vec<_>, _>>()?;
        std::hint::black_box(all);
        par.push(t.elapsed().as_secs_f64());
    }
    let (s, p) = (median(seq), median(par));
    println!(
        "{}: {n} elements, one thread {:.0} elements/s ({:.1} µs each), {} threads {:.0} elements/s",
        kind.name(),
        n as f64 / s,
        1e6 * s / n as f64,
        rayon::current_num_threads(),
        n as f64 / p
    );
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let runs: usize = std::env::var("DECKSPEC_SOLID_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    assembly_rate(ElementType::C3D10, [20, 10, 10], runs)?;
    assembly_rate(ElementType::C3D20R, [20, 10, 10], runs)?;

    let cells: [usize; 3] = std::env::var("DECKSPEC_SOLID_CELLS")
        .ok()
        .and_then(|s| {
            let v: Vec<usize> = s.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() == 3).then(|| [v[0], v[1], v[2]])
        })
        .unwrap_or([22, 7, 7]);
    let block = SolidBlock::steel(
        ElementType::C3D10,
        [0.1 * cells[0] as f64, 0.1 * cells[1] as f64, 0.1 * cells[2] as f64],
        cells,
    );
    let t = Instant::now();
    let (_, model) = block.build("column.inp", Step::Frequency(30)).map_err(anyhow::Error::msg)?;
    let build_s = t.elapsed().as_secs_f64();
    let block: usize = std::env::var("DECKSPEC_SOLID_BLOCK").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let opts =
        ModalOptions { eigen: EigenOptions { modes: 30, block, ..EigenOptions::default() }, reference: None };
    let (mut total, mut elements, mut assemble, mut factor, mut lanczos, mut sturm) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut last = None;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        let a = analyse(&model, &opts)?;
        total.push(t.elapsed().as_secs_f64());
        elements.push(a.timing.elements);
        assemble.push(a.timing.assemble);
        factor.push(a.timing.factor);
        lanczos.push(a.timing.solve);
        sturm.push(a.timing.sturm);
        last = Some(a);
    }
    let a = last.ok_or_else(|| anyhow::anyhow!("no run"))?;
    // the symbolic analysis alone (three orderings analysed, part of "factorisation" below)
    let t = Instant::now();
    let symbolic = deckspec::eigen::Symbolic::new(&a.system)?;
    println!(
        "symbolic analysis (AMD, natural, nested dissection; kept {:?}): {:.3} s",
        symbolic.ordering(),
        t.elapsed().as_secs_f64()
    );
    drop(symbolic);
    println!(
        "C3D10 column {} x {} x {} cells: {} nodes, {} elements, {} free DOFs, nnz(K upper) {}, ordering {:?}, nnz(L) {} (model built in {build_s:.2} s)",
        cells[0],
        cells[1],
        cells[2],
        model.nodes.len(),
        model.elements.len(),
        a.system.n(),
        a.system.k.val().len(),
        a.modes.stats.ordering,
        a.modes.stats.nnz_l
    );
    println!(
        "blocks of {} ({}; DECKSPEC_SOLID_BLOCK, 0 = automatic), block solves {}",
        opts.eigen.block_for(a.modes.stats.nnz_l),
        if block == 0 { "automatic" } else { "given" },
        if a.modes.stats.nnz_l >= deckspec::eigen::LARGE_FACTOR {
            "on one thread"
        } else {
            "split over two threads"
        }
    );
    println!(
        "30 modes, medians over {} runs: total {:.3} s (target ≤ 3 s) = elements {:.3} s + assembly {:.3} s + \
         factorisation {:.3} s + Lanczos {:.3} s (block solves {:.3} s) + Sturm check {:.3} s; {} block solves, {} restarts",
        total.len(),
        median(total),
        median(elements),
        median(assemble),
        median(factor),
        median(lanczos),
        a.modes.stats.op_s,
        median(sturm),
        a.modes.stats.block_solves,
        a.modes.stats.restarts
    );
    println!(
        "max residual {:.2e}, max |ΦᵀMΦ − I| = {:.2e}, f1 = {:.3} Hz, f30 = {:.3} Hz; notes: {:?}",
        a.modes.residual.iter().copied().fold(0.0, f64::max),
        a.modes.m_orthogonality,
        a.frequency_hz(0),
        a.frequency_hz(a.modes.len() - 1),
        a.modes.notes
    );
    Ok(())
}
