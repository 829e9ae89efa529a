//! The mode cache is checked, not trusted (issue #15, finding 19): loaded modes must satisfy
//! K φ = λ M φ and φᵀMφ = 1 as K and M are assembled now, and pass every check of a fresh
//! solve (Σ m_eff ≤ M); a cache entry that fails is discarded with a notice and the modes are
//! solved afresh. b5df244 used a forged entry (λ × 1.21, re-signed) as it was.

use std::path::Path;

use deckspec::project::result::ModesSource;
use deckspec::project::{Pipeline, RunResult, cache, load};

use crate::common::tutorial_copy;

/// The key and path of the project's only mode-cache file.
fn cache_entry(dir: &Path) -> (String, std::path::PathBuf) {
    let files: Vec<_> = std::fs::read_dir(dir.join(".deckspec"))
        .expect("cache folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "bin"))
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let name = files[0].file_stem().expect("stem").to_string_lossy().into_owned();
    (name.strip_prefix("modes-").expect("modes- prefix").to_string(), files[0].clone())
}

/// Runs once (solve and store), lets `forge` change the stored modes (re-signed by
/// `cache::store`), runs again in a fresh pipeline; returns both runs.
fn forged_run(
    forge: impl FnOnce(&mut deckspec::eigen::ModeSet),
) -> (tempfile::TempDir, RunResult, RunResult, std::path::PathBuf) {
    let (tmp, dir) = tutorial_copy();
    let first = Pipeline::new().run(&load(&dir).expect("project"), None).expect("first run");
    assert_eq!(first.model.modes_source, ModesSource::Solved);
    let (key, path) = cache_entry(&dir);
    let mut modes = cache::load(&dir.join(".deckspec"), &key).expect("valid cache");
    forge(&mut modes);
    cache::store(&dir.join(".deckspec"), &key, &modes).expect("re-signed");
    let second = Pipeline::new().run(&load(&dir).expect("project"), None).expect("second run");
    (tmp, first, second, path)
}

#[test]
fn scaled_eigenvalues_fail_their_residual_and_are_solved_afresh() {
    let mut lambda1 = 0.0;
    let (_tmp, first, second, path) = forged_run(|m| {
        for l in &mut m.lambda {
            *l *= 1.21;
        }
        lambda1 = m.lambda[0];
    });
    // ‖Kφ − 1.21λMφ‖ / (1.21λ‖Mφ‖) = 0.21 / 1.21 = 0.174 for every mode (λ > 1).
    let f = lambda1.sqrt() / (2.0 * std::f64::consts::PI);
    assert_eq!(
        second.notices,
        vec![format!(
            "mode cache {} failed its check against K and M (mode 1 ({f:.6} Hz) fails the residual check: \
             ‖Kφ − λMφ‖ / ‖Kφ‖ = 1.7e-1 > 1e-4: the eigenpairs are not accurate in double precision (K or M \
             spans too many decades: look for extreme input values such as 1e308)): discarded, modes solved afresh",
            path.display()
        )]
    );
    assert_eq!(second.model.modes_source, ModesSource::Solved);
    assert_eq!(second.cases, first.cases, "the fresh solve's results, not the forged ones");
}

#[test]
fn scaled_mode_shapes_fail_their_normalisation() {
    // A residual cannot see a scaled shape (it is homogeneous in φ); φᵀMφ = 1.21 can.
    let (_tmp, first, second, path) = forged_run(|m| {
        for j in 0..m.phi.ncols() {
            for x in m.phi.col_as_slice_mut(j) {
                *x *= 1.1;
            }
        }
    });
    let notice = &second.notices[0];
    assert!(
        notice.starts_with(&format!(
            "mode cache {} failed its check against K and M (mode 1: φᵀMφ = 1.21",
            path.display()
        )),
        "{notice}"
    );
    assert!(notice.ends_with(", not 1 (not mass-normalised)): discarded, modes solved afresh"), "{notice}");
    assert_eq!(second.model.modes_source, ModesSource::Solved);
    assert_eq!(second.cases, first.cases);
}

#[test]
fn cached_modes_get_the_effective_mass_check_of_a_fresh_solve() {
    // Mode 2 replaced by a copy of mode 1: each pair is a true eigenpair, but together they
    // count mode 1's effective mass twice (71 % of the mass in y, twice) — more than the mass.
    let (_tmp, first, second, path) = forged_run(|m| {
        let (a, b) = (m.phi.col(0).to_owned(), m.lambda[0]);
        m.phi.col_mut(1).copy_from(&a);
        m.lambda[1] = b;
        m.residual[1] = m.residual[0];
    });
    let notice = &second.notices[0];
    assert!(
        notice.starts_with(&format!(
            "mode cache {} failed its check against K and M (solver fault: effective masses in direction ",
            path.display()
        )),
        "{notice}"
    );
    assert!(notice.contains("(modes not M-orthonormal)): discarded, modes solved afresh"), "{notice}");
    assert_eq!(second.model.modes_source, ModesSource::Solved);
    assert_eq!(second.cases, first.cases);
}

#[test]
fn an_honest_cache_entry_is_used_and_gives_the_same_results() {
    let (tmp, dir) = tutorial_copy();
    let first = Pipeline::new().run(&load(&dir).expect("project"), None).expect("first run");
    let second = Pipeline::new().run(&load(&dir).expect("project"), None).expect("second run");
    assert_eq!(second.model.modes_source, ModesSource::DiskCache);
    assert!(second.notices.is_empty(), "{:?}", second.notices);
    assert_eq!(second.cases, first.cases);
    // The same warnings as a fresh solve (the notes say where the modes came from).
    let warnings =
        |r: &RunResult| r.warnings.iter().filter(|w| w.starts_with("warning:")).cloned().collect::<Vec<_>>();
    assert_eq!(warnings(&second), warnings(&first));
    assert!(second.warnings.contains(&"note: modes loaded from the project's cache".to_string()));
    drop(tmp);
}

#[test]
fn the_cache_key_names_the_format_the_formulation_and_the_build() {
    assert_eq!(
        cache::key_salt(),
        format!(
            "modes-cache/{} formulation/{} deckspec/{}",
            cache::CACHE_VERSION,
            cache::FORMULATION_VERSION,
            env!("CARGO_PKG_VERSION")
        )
    );
}
