//! The typed project errors as the pipeline returns them: each failure arrives as the variant
//! of its cause, with the lower layer's error as its source and the exit code of that cause
//! (the messages themselves are asserted in the e2e tests, byte for byte).

use std::error::Error as _;

use deckspec::excitation::tables::TableError;
use deckspec::model::ModelError;
use deckspec::project::{AnalysisFault, ExcitationFault, Pipeline, ProjectError, load};
use deckspec::response::ResponseError;

use crate::common::tutorial_copy;

/// The message the e2e test expects for an invalid sample project (without `error: `).
fn expected(dir: &str) -> String {
    let text = std::fs::read_to_string(format!("{dir}/expected_stderr.txt")).expect("expected_stderr.txt");
    text.strip_prefix("error: ").unwrap_or(&text).trim_end().to_string()
}

fn run(dir: &str) -> ProjectError {
    let project = load(std::path::Path::new(dir)).expect("loads");
    Pipeline::new().run(&project, None).expect_err("fails")
}

#[test]
fn an_unknown_key_is_a_syntax_error_with_the_toml_error_as_source() {
    let dir = "tests/data/projects/invalid/unknown-key";
    let e = load(std::path::Path::new(dir)).expect_err("unknown key");
    let ProjectError::Syntax(s) = &e else { panic!("not Syntax: {e:?}") };
    assert_eq!((s.line, s.col), (15, 1));
    assert_eq!(e.to_string(), expected(dir));
    assert!(e.source().and_then(|s| s.downcast_ref::<toml::de::Error>()).is_some(), "{e:?}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn a_missing_project_file_is_an_io_error_with_the_path() {
    let e = load(std::path::Path::new("tests/data/projects/no-such-project")).expect_err("no project");
    let ProjectError::Io { path, source, .. } = &e else { panic!("not Io: {e:?}") };
    assert_eq!(path, std::path::Path::new("tests/data/projects/no-such-project/project.toml"));
    assert_eq!(source.io().kind(), std::io::ErrorKind::NotFound);
    assert!(e.to_string().starts_with("tests/data/projects/no-such-project/project.toml: cannot read: "));
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn a_file_the_project_names_but_is_missing_is_a_project_file_error() {
    let dir = "tests/data/projects/invalid/missing-file";
    let e = load(std::path::Path::new(dir)).expect_err("missing file");
    assert!(matches!(e, ProjectError::ProjectFile { .. }), "{e:?}");
    assert_eq!(e.to_string(), expected(dir));
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn a_bad_table_is_an_excitation_error_whose_source_is_the_table_readers() {
    for dir in ["tests/data/projects/invalid/bad-table", "tests/data/projects/invalid/bad-unit"] {
        let e = run(dir);
        let ProjectError::Excitation { source: ExcitationFault::Table(table), .. } = &e else {
            panic!("{dir}: not an excitation table error: {e:?}")
        };
        assert_eq!(e.to_string(), expected(dir), "{dir}");
        let chained = e.source().and_then(|s| s.source()).and_then(|s| s.downcast_ref::<TableError>());
        assert_eq!(chained, Some(table), "{dir}");
        assert_eq!(e.exit_code(), 2, "{dir}");
    }
}

#[test]
fn an_uncovered_mode_is_an_analysis_error_from_the_response_engine() {
    let e = run("tests/data/projects/valid/coverage-error");
    let ProjectError::Analysis {
        context,
        source: AnalysisFault::Response(ResponseError::Coverage { modes, .. }),
    } = &e
    else {
        panic!("not a coverage error: {e:?}")
    };
    assert_eq!(context.prefixes(), ["case \"deck psd\""]);
    assert!(modes.starts_with("1 (1.6661 Hz), "), "{modes}");
    assert!(
        e.to_string().starts_with("case \"deck psd\": excitation does not cover mode(s) 1 (1.6661 Hz)"),
        "{e}"
    );
    assert_eq!(e.exit_code(), 1);
}

#[test]
fn a_bad_deck_is_a_model_error_whose_source_is_the_readers_error() {
    let (_tmp, dir) = tutorial_copy();
    let inp = dir.join("mast.inp");
    let text = std::fs::read_to_string(&inp).expect("read");
    std::fs::write(&inp, format!("{text}*NO SUCH KEYWORD\n")).expect("write");
    let project = load(&dir).expect("loads");
    let e = Pipeline::new().run(&project, None).expect_err("bad deck");
    let ProjectError::Model { context, source } = &e else { panic!("not Model: {e:?}") };
    assert!(context.prefixes().is_empty());
    // no context: the reader's message is the whole message, and it is the source
    assert_eq!(e.to_string(), source.to_string());
    assert_eq!(e.source().and_then(|s| s.downcast_ref::<ModelError>()), Some(source));
    assert!(e.to_string().starts_with(&inp.display().to_string()), "{e}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn a_failing_sea_state_of_a_sweep_keeps_its_cause_under_the_sweeps_prefix() {
    // Tp = 0.05 s puts the JONSWAP spectrum far above the parametric vessel's RAO range: the
    // excitation layer refuses that sea state, and the sweep says which one (`within`).
    let (_tmp, dir) = tutorial_copy();
    let file = dir.join("project.toml");
    let text = std::fs::read_to_string(&file).expect("read");
    let sweep =
        "\n[[sweep]]\nname = \"Hs x Tp\"\ncase = \"design sea, beam\"\nhs = [5.0]\ntp = [0.05, 9.0]\n";
    std::fs::write(&file, format!("{text}{sweep}")).expect("write");
    let project = load(&dir).expect("loads");
    let e = Pipeline::new().run(&project, None).expect_err("the 0.05 s sea state fails");
    let ProjectError::Excitation { context, source: ExcitationFault::Excitation(inner) } = &e else {
        panic!("not an excitation error: {e:?}")
    };
    let p = context.prefixes();
    assert_eq!(p.len(), 2, "{p:?}");
    assert!(p[0].ends_with(": [[sweep]] \"Hs x Tp\": sea state hs_m = 5, tp_s = 0.05"), "{}", p[0]);
    assert!(p[1].ends_with(": [[case]] \"design sea, beam\""), "{}", p[1]);
    assert_eq!(inner.to_string(), "the wave spectrum's range does not overlap the RAO range [0.05, 4] rad/s");
    assert_eq!(e.to_string(), format!("{}: {}: {inner}", p[0], p[1]));
    assert_eq!(e.exit_code(), 2);
}
