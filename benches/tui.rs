//! Render time of every workbench screen at 200×60 into a TestBackend, on the tutorial's
//! real result with a 48-point Hs × Tp sweep (the one commented out in its project.toml);
//! the busiest screen must stay under 5 ms.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use deckspec::project::{Pipeline, load};
use deckspec::tui::app::{App, Msg, ProjectEvent, Screen, update};
use deckspec::tui::keymap::KeyMap;
use deckspec::tui::snapshot::ProjectSnapshot;
use deckspec::tui::theme::{ColorMode, Theme};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

const SWEEP: &str =
    "\n[[sweep]]\nname = \"Hs x Tp\"\ncase = \"design sea, beam\"\nhs = \"1:1:6\"\ntp = \"5:1:12\"\n";

fn main() {
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
    let tmp = tempfile::tempdir().expect("temp dir");
    for f in ["project.toml", "mast.inp"] {
        std::fs::copy(src.join(f), tmp.path().join(f)).expect("copy the tutorial");
    }
    let toml = tmp.path().join("project.toml");
    let text = std::fs::read_to_string(&toml).expect("read");
    std::fs::write(&toml, text + SWEEP).expect("add the sweep");
    let dir = tmp.path().to_path_buf();
    let project = load(&dir).expect("tutorial loads");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let run = p.run(&project, None).expect("tutorial runs");
    let t0 = Instant::now();
    let snap = Arc::new(ProjectSnapshot::build(&run, Some(&project)));
    println!("snapshot build (off the draw path): {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    assert_eq!(snap.sweeps.len(), 1, "the sweep ran");
    let mut app = App::new(dir.clone(), &[dir], Theme::new(ColorMode::Full), KeyMap::default_map());
    update(
        &mut app,
        Msg::Project { index: 0, event: ProjectEvent::Finished { snapshot: snap, time: "t".into() } },
    );
    let mut term = Terminal::new(TestBackend::new(200, 60)).expect("terminal");
    let mut worst = (0.0, "");
    for screen in Screen::ALL {
        app.screen = screen;
        let mut times = Vec::new();
        for _ in 0..200 {
            let t0 = Instant::now();
            term.draw(|f| deckspec::tui::view::draw(f, &app)).expect("draw");
            times.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        println!(
            "render {:<9} 200x60: median {median:.3} ms, p95 {:.3} ms",
            screen.title(),
            times[times.len() * 95 / 100]
        );
        if median > worst.0 {
            worst = (median, screen.title());
        }
    }
    println!(
        "busiest screen: {} at {:.3} ms median (target < 5 ms): {}",
        worst.1,
        worst.0,
        if worst.0 < 5.0 { "ok" } else { "TOO SLOW" }
    );
}
