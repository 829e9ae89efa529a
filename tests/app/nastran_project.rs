//! A project on a Nastran deck: `[model] file = "mast.bdf"`, the base named by the node set
//! of an SPC1 set (`SPC1`), outputs at a GRID id and at an id range (`nset = "12:13"`); the
//! deck's `INCLUDE`d files key the parse and are watched, as an `.inp` deck's are.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use deckspec::project::result::RunResult;
use deckspec::project::{Live, LiveEvent, LiveOptions, Pipeline, load};

use crate::common::tutorial_copy;

/// The tutorial mast as bulk data: 12 CBARs of PBARL TUBE (r = 0.2 m outer, 0.19 m inner),
/// a 500 kg lamp (CONM2), the foot held by SPC1 set 1.
fn mast_bdf() -> String {
    let mut s = String::from(
        "SOL 103\nCEND\nMETHOD = 1\nSPC = 1\nBEGIN BULK\nEIGRL,1,,,10\nMAT1,1,2.1+11,,.3,7850.\n\
         PBARL,1,1,,TUBE\n,.2,.19\n",
    );
    for i in 0..13 {
        let _ = writeln!(s, "GRID,{},,0.,0.,{}.", i + 1, i);
    }
    for i in 0..12 {
        let _ = writeln!(s, "CBAR,{},1,{},{},1.,0.,0.", i + 1, i + 1, i + 2);
    }
    s.push_str("CONM2,101,13,,500.,,,,,\n,50.,,50.,,,20.\nSPC1,1,123456,1\nENDDATA\n");
    s
}

#[test]
fn a_project_runs_on_a_nastran_deck_with_an_spc1_base_and_an_id_range() {
    let (_tmp, dir) = tutorial_copy();
    std::fs::write(dir.join("mast.bdf"), mast_bdf()).expect("write");
    let p = dir.join("project.toml");
    let text = std::fs::read_to_string(&p).expect("read");
    let text = text.replacen("file = \"mast.inp\"", "file = \"mast.bdf\"", 1).replacen(
        "base = \"DECK\"",
        "base = \"SPC1\"",
        1,
    );
    let text =
        format!("{text}\n[[output]]\nname = \"top two\"\nnset = \"12:13\"\nquantity = \"displacement\"\n");
    std::fs::write(&p, text).expect("write");
    let project = load(&dir).expect("project");
    let r = Pipeline::new().run(&project, None).expect("run");
    let names: Vec<&str> = r.cases[0].outputs.iter().map(|o| o.name.as_str()).collect();
    assert!(names.iter().any(|n| n.starts_with("lamp displacement")), "{names:?}");
    // both grids of the range, named by their Nastran ids
    let top: Vec<&&str> = names.iter().filter(|n| n.starts_with("top two")).collect();
    assert!(top.iter().any(|n| n.contains("12")) && top.iter().any(|n| n.contains("13")), "{names:?}");
    // a range with no grid in it is refused like an unknown set
    let bad =
        std::fs::read_to_string(&p).expect("read").replacen("nset = \"12:13\"", "nset = \"500:600\"", 1);
    std::fs::write(&p, bad).expect("write");
    let e = Pipeline::new().run(&load(&dir).expect("project"), None).expect_err("empty range").to_string();
    assert!(e.contains("node set \"500:600\" is not in the model (or empty)"), "{e}");
}

/// The tutorial project (first case only) on the mast as bulk data whose material is in
/// `props/mat.bdf`, included by a quoted path continued over two lines.
fn bdf_tutorial_with_included_material() -> (tempfile::TempDir, PathBuf) {
    let (tmp, dir) = tutorial_copy();
    let mat = "MAT1,1,2.1+11,,.3,7850.\n";
    let deck = mast_bdf();
    assert!(deck.contains(mat), "the mast's material line moved");
    std::fs::create_dir_all(dir.join("props")).expect("folder");
    std::fs::write(dir.join("props/mat.bdf"), mat).expect("include");
    std::fs::write(dir.join("mast.bdf"), deck.replacen(mat, "INCLUDE 'props/\n mat.bdf'\n", 1))
        .expect("deck");
    let p = dir.join("project.toml");
    let text = std::fs::read_to_string(&p).expect("read");
    let (a, b) = text.split_once("\n# The paper's warning case").expect("second case");
    let b = &b[b.find("[[output]]").expect("outputs")..];
    let text = format!("{a}\n{b}").replacen("file = \"mast.inp\"", "file = \"mast.bdf\"", 1).replacen(
        "base = \"DECK\"",
        "base = \"SPC\"",
        1,
    );
    std::fs::write(&p, text).expect("write");
    (tmp, dir)
}

/// Multiplies the MAT1 density of the include by `factor`.
fn denser(dir: &Path, factor: f64) {
    let path = dir.join("props/mat.bdf");
    let text = std::fs::read_to_string(&path).expect("material");
    let rho: f64 = text.trim().rsplit(',').next().expect("RHO").parse().expect("density");
    std::fs::write(&path, format!("MAT1,1,2.1+11,,.3,{:?}\n", rho * factor)).expect("denser");
}

fn f1(r: &RunResult) -> f64 {
    r.modes[0].f_hz
}

#[test]
fn an_edit_of_an_included_bulk_data_file_reaches_the_modes() {
    let (_tmp, dir) = bdf_tutorial_with_included_material();
    let project = load(&dir).expect("load");
    // Two processes, as two `deckspec run`s: each a fresh pipeline on the disk cache.
    let first = Pipeline::new().run(&project, None).expect("first run");
    denser(&dir, 4.0);
    let second = Pipeline::new().run(&project, None).expect("second run");
    assert_eq!(second.counters.modes_solved, 1, "the cached modes were reused");
    // ω ∝ 1/√ρ for the bare mast; the 500 kg lamp makes the drop smaller than a half.
    let ratio = f1(&second) / f1(&first);
    assert!(ratio < 0.99 && ratio > 0.5, "f1 {} -> {}", f1(&first), f1(&second));
    // The same pipeline (the workbench): an unchanged run does not parse, the edit does.
    let mut p = Pipeline::new();
    p.run(&project, None).expect("warm");
    let parses = p.counters.parse;
    p.run(&project, None).expect("unchanged");
    assert_eq!(p.counters.parse, parses, "nothing changed");
    denser(&dir, 0.25);
    let r = p.run(&project, None).expect("after the edit");
    assert_eq!(p.counters.parse, parses + 1);
    assert!((f1(&r) - f1(&first)).abs() < 1e-9 * f1(&first), "back to the first density");
    let files: Vec<PathBuf> = p.model_files().files.iter().map(|f| f.path.clone()).collect();
    assert_eq!(files, vec![dir.join("mast.bdf"), dir.join("props/mat.bdf")]);
}

type Events = Receiver<LiveEvent<RunResult>>;

const WAIT: Duration = Duration::from_secs(20);

/// The next `Done` (Ok) or `Failed` (Err) within `WAIT`.
fn next_end(rx: &Events) -> Result<Arc<RunResult>, String> {
    let t0 = Instant::now();
    loop {
        let left = WAIT.checked_sub(t0.elapsed()).expect("no Done/Failed within WAIT");
        match rx.recv_timeout(left).expect("an event within WAIT") {
            LiveEvent::Done { result, .. } => return Ok(result),
            LiveEvent::Failed { error, .. } => return Err(error.to_string()),
            LiveEvent::Computing { .. } | LiveEvent::Notice { .. } => {}
        }
    }
}

#[test]
fn the_watcher_watches_a_bulk_data_include_also_while_it_is_missing() {
    let (_tmp, dir) = bdf_tutorial_with_included_material();
    let (tx, rx) = channel();
    let opts = LiveOptions { disk_cache: false, ..LiveOptions::with_debounce(Duration::from_millis(150)) };
    let _live = Live::start_with(vec![dir.clone()], opts, |_, r| r, tx);
    let first = next_end(&rx).expect("first run");
    denser(&dir, 4.0);
    let r = next_end(&rx).expect("the edit of the include recomputes");
    assert_eq!(r.counters.parse, first.counters.parse + 1);
    assert!(f1(&r) < f1(&first));
    // Gone: the error names it; it stays watched, and its return is seen.
    let mat = dir.join("props/mat.bdf");
    std::fs::rename(&mat, dir.join("props/away.txt")).expect("move away");
    let e = next_end(&rx).expect_err("missing include");
    assert!(e.contains("INCLUDE: cannot read 'props/mat.bdf'"), "{e}");
    std::fs::rename(dir.join("props/away.txt"), &mat).expect("back");
    let r = next_end(&rx).expect("the include came back");
    assert!(f1(&r) < f1(&first));
}
