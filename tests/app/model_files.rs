//! The model's files, one list for the parse key, the parse and the watcher (issue #15
//! findings 1 and 13): the reader returns every file it opened (with the digest of the bytes
//! it parsed), on failure too; the pipeline keys the parse by that list and re-reads only it;
//! the watcher watches it, and the targets of symbolic links. Before, the pipeline found
//! includes with its own `find("INPUT=")`: `INPUT = mat.inp` was missed, and a density edit in
//! it gave the old cached modes with the new mass (f1 1.6661 Hz instead of 1.5951 Hz).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use deckspec::project::result::RunResult;
use deckspec::project::{Live, LiveEvent, LiveOptions, Pipeline, load};

const WAIT: Duration = Duration::from_secs(20);

/// The tutorial (first case only) in a temporary folder, its material moved into `include`
/// (a path relative to the folder) and included by the line `spelling`.
fn tutorial_with_material_in(include: &str, spelling: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path().to_path_buf();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
    let text = std::fs::read_to_string(src.join("project.toml")).expect("read tutorial");
    let (a, b) = text.split_once("\n# The paper's warning case").expect("second case");
    let b = &b[b.find("[[output]]").expect("outputs")..];
    std::fs::write(dir.join("project.toml"), format!("{a}\n{b}")).expect("write project");
    let inp = std::fs::read_to_string(src.join("mast.inp")).expect("model");
    let start = inp.find("*MATERIAL").expect("material");
    let end = start + inp[start..].find("\n**").expect("end of material") + 1;
    let path = dir.join(include);
    std::fs::create_dir_all(path.parent().expect("parent")).expect("include folder");
    std::fs::write(&path, &inp[start..end]).expect("include");
    // The model ends with the include line (definitions may come in any order).
    std::fs::write(dir.join("mast.inp"), format!("{}{}{spelling}\n", &inp[..start], &inp[end..]))
        .expect("model with include");
    (tmp, dir)
}

/// Multiplies the density of the material file at `path` by `factor`.
fn denser(path: &Path, factor: f64) {
    let text = std::fs::read_to_string(path).expect("material");
    let line = text.lines().skip_while(|l| !l.starts_with("*DENSITY")).nth(1).expect("density line");
    let rho: f64 = line.trim().trim_end_matches('.').parse().expect("density");
    std::fs::write(path, text.replace(line, &format!(" {}", rho * factor))).expect("denser");
}

fn f1(r: &RunResult) -> f64 {
    r.modes[0].f_hz
}

#[test]
fn an_include_edit_reaches_the_modes_whatever_the_include_spelling() {
    for spelling in [
        "*INCLUDE, INPUT = mat.inp",
        "*INCLUDE, INPUT\t=mat.inp",
        "*INCLUDE,\n  INPUT=mat.inp",
        "* INCLUDE, INPUT=mat.inp",
    ] {
        let (_tmp, dir) = tutorial_with_material_in("mat.inp", spelling);
        let project = load(&dir).expect("load");
        // Two processes, as two `deckspec run`s: each a fresh pipeline on the disk cache.
        let first = Pipeline::new().run(&project, None).expect("first run");
        denser(&dir.join("mat.inp"), 1.25);
        let second = Pipeline::new().run(&project, None).expect("second run");
        assert_eq!(second.counters.modes_solved, 1, "{spelling:?}: the cached modes were reused");
        assert!(f1(&second) < f1(&first), "{spelling:?}: f1 {} -> {}", f1(&first), f1(&second));
        // The same pipeline (the workbench): the edit re-parses, an unchanged run does not.
        let mut p = Pipeline::new();
        p.run(&project, None).expect("warm");
        let parses = p.counters.parse;
        p.run(&project, None).expect("unchanged");
        assert_eq!(p.counters.parse, parses, "{spelling:?}: nothing changed");
        denser(&dir.join("mat.inp"), 0.8);
        let r = p.run(&project, None).expect("after the edit");
        assert_eq!(p.counters.parse, parses + 1, "{spelling:?}");
        assert!((f1(&r) - f1(&first)).abs() < 1e-9 * f1(&first), "{spelling:?}: back to the first density");
        // The files the reader opened, as the watcher gets them.
        let files: Vec<&str> = p
            .model_files()
            .files
            .iter()
            .map(|f| f.path.file_name().and_then(|n| n.to_str()).expect("name"))
            .collect();
        assert_eq!(files, vec!["mast.inp", "mat.inp"], "{spelling:?}");
    }
}

type Events = Receiver<LiveEvent<RunResult>>;

fn start(dir: &Path) -> (Live<RunResult>, Events) {
    let (tx, rx) = channel();
    let opts = LiveOptions { disk_cache: false, ..LiveOptions::with_debounce(Duration::from_millis(150)) };
    let live = Live::start_with(vec![dir.to_path_buf()], opts, |_, r| r, tx);
    (live, rx)
}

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
fn the_watcher_watches_the_files_the_reader_opened() {
    // A nested include with blanks and quotes: the old scanner did not see it.
    let (_tmp, dir) =
        tutorial_with_material_in("sub dir/mat file.inp", "*INCLUDE, INPUT = \"sub dir/mat file.inp\"");
    let mat = dir.join("sub dir/mat file.inp");
    let (_live, rx) = start(&dir);
    let first = next_end(&rx).expect("first run");
    denser(&mat, 4.0);
    let r = next_end(&rx).expect("the edit of the include recomputes");
    assert_eq!(r.counters.parse, first.counters.parse + 1);
    assert!(f1(&r) < f1(&first));
    // A broken include stays watched: its fix is seen.
    let good = std::fs::read_to_string(&mat).expect("material");
    std::fs::write(&mat, good.replace("*DENSITY", "*DENSITY, BOGUS")).expect("break");
    let e = next_end(&rx).expect_err("broken include");
    assert!(e.contains("mat file.inp:4:11: *DENSITY: parameter BOGUS is not read"), "{e}");
    std::fs::write(&mat, &good).expect("fix");
    let r = next_end(&rx).expect("fixed");
    assert!((f1(&r) / f1(&first) - 1.0).abs() > 1e-3);
}

#[test]
fn an_include_that_is_not_there_yet_is_watched_until_it_comes() {
    let (_tmp, dir) = tutorial_with_material_in("mat.inp", "*INCLUDE, INPUT=later.inp");
    std::fs::rename(dir.join("mat.inp"), dir.join("material.txt")).expect("move away");
    let (_live, rx) = start(&dir);
    let e = next_end(&rx).expect_err("missing include");
    assert!(e.contains("*INCLUDE: cannot open"), "{e}");
    std::fs::rename(dir.join("material.txt"), dir.join("later.inp")).expect("appears");
    next_end(&rx).expect("the include came");
}

#[cfg(unix)]
#[test]
fn an_edit_of_a_symlinked_models_target_is_seen() {
    let (_tmp, dir) = tutorial_with_material_in("mat.inp", "*INCLUDE, INPUT=mat.inp");
    // The model and the project file live elsewhere; the project folder holds links to them.
    // (Includes resolve next to the file as opened, the link: mat.inp stays in the folder.)
    let real = dir.join("elsewhere");
    std::fs::create_dir_all(&real).expect("folder");
    std::fs::rename(dir.join("mast.inp"), real.join("mast.inp")).expect("move model");
    std::os::unix::fs::symlink(real.join("mast.inp"), dir.join("mast.inp")).expect("link model");
    std::fs::rename(dir.join("project.toml"), real.join("project.toml")).expect("move project");
    std::os::unix::fs::symlink(real.join("project.toml"), dir.join("project.toml")).expect("link project");
    let (_live, rx) = start(&dir);
    let first = next_end(&rx).expect("first run");
    // A heavier lamp, written to the link's target.
    let inp = std::fs::read_to_string(real.join("mast.inp")).expect("model");
    let lamp = "*MASS, ELSET=LAMP\n 500.";
    assert!(inp.contains(lamp), "the tutorial's lamp moved");
    std::fs::write(real.join("mast.inp"), inp.replace(lamp, "*MASS, ELSET=LAMP\n 1000.")).expect("edit");
    let r = next_end(&rx).expect("the target's edit is seen");
    assert!(f1(&r) < f1(&first), "f1 {} -> {}", f1(&first), f1(&r));
    // An edit of the project file's target too.
    let toml = std::fs::read_to_string(real.join("project.toml")).expect("project");
    let damping = "rayleigh = { fit = [[1.0, 0.02], [20.0, 0.02]] }";
    assert!(toml.contains(damping), "the tutorial's damping line moved");
    std::fs::write(real.join("project.toml"), toml.replacen(damping, "constant = 0.04", 1)).expect("edit");
    let r = next_end(&rx).expect("the project target's edit is seen");
    assert!((r.modes[0].xi - 0.04).abs() < 1e-15);
}
