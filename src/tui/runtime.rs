//! The workbench's runtime: the terminal (raw mode, alternate screen, restored on quit, panic
//! and Ctrl-C), one fan-in channel of messages (keys from an input thread, project events
//! from [`crate::project::Live`]'s watcher and worker), the update/draw loop that redraws only
//! when something changed (or on a tick while computing or animating), effects, and the log
//! file (never the screen).

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use crossterm::event::{self, Event};
use crossterm::execute;
use crossterm::terminal::{EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode};
use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;

use super::app::{self, App, Effect, LogEntry, LogKind, Msg, ProjectEvent};
use super::effects;
use super::keymap::KeyMap;
use super::snapshot::ProjectSnapshot;
use super::theme::{ColorMode, Theme};
use super::view;
use crate::project::{Live, LiveEvent};

/// How the workbench is started.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// A folder of project folders (or one project folder).
    pub dir: PathBuf,
    /// A key-binding file (default: `$XDG_CONFIG_HOME/deckspec/keys.toml` or
    /// `~/.config/deckspec/keys.toml` when it exists).
    pub keys: Option<PathBuf>,
    /// The log file (default: `<dir>/.deckspec/workbench.log`).
    pub log_file: Option<PathBuf>,
    /// Plain-dot markers instead of Braille.
    pub no_braille: bool,
}

/// The project folders under `root`: `root` itself when it holds a project.toml, else its
/// sub-folders that do, sorted by name.
pub fn discover(root: &Path) -> Vec<PathBuf> {
    if root.join("project.toml").is_file() {
        return vec![root.to_path_buf()];
    }
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.join("project.toml").is_file())
        .collect();
    dirs.sort();
    dirs
}

/// `HH:MM:SS` (UTC) of now.
pub fn now_hms() -> String {
    let s = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs()) % 86_400;
    format!("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

/// Appends timestamped lines to the log file (nothing if it cannot be opened).
#[derive(Clone)]
pub struct Logger(Arc<Mutex<Option<File>>>);

impl Logger {
    /// Opens (appends to) `path`, creating its folder.
    pub fn open(path: &Path) -> Self {
        if let Some(d) = path.parent() {
            let _ = std::fs::create_dir_all(d);
        }
        Logger(Arc::new(Mutex::new(std::fs::OpenOptions::new().create(true).append(true).open(path).ok())))
    }

    /// One line.
    pub fn line(&self, kind: &str, project: &str, text: &str) {
        if let Ok(mut g) = self.0.lock() {
            if let Some(f) = g.as_mut() {
                let _ = writeln!(f, "{} {kind:<5} {project}: {text}", now_hms());
            }
        }
    }
}

fn project_name(dir: &Path) -> String {
    dir.file_name().map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// Turns a [`LiveEvent`] into a workbench message (and logs it).
pub fn live_message(dirs: &[PathBuf], ev: LiveEvent<ProjectSnapshot>, log: &Logger) -> Option<Msg> {
    let index = |p: &Path| dirs.iter().position(|d| d == p);
    match ev {
        LiveEvent::Computing { project, stage } => {
            log.line("stage", &project_name(&project), &stage);
            Some(Msg::Project { index: index(&project)?, event: ProjectEvent::Stage(stage) })
        }
        LiveEvent::Done { project, result, elapsed_s, .. } => {
            log.line("done", &project_name(&project), &format!("run finished in {elapsed_s:.3} s"));
            Some(Msg::Project {
                index: index(&project)?,
                event: ProjectEvent::Finished { snapshot: result, time: now_hms() },
            })
        }
        LiveEvent::Failed { project, error } => {
            let error = error.to_string();
            log.line("error", &project_name(&project), &error);
            Some(Msg::Project {
                index: index(&project)?,
                event: ProjectEvent::Failed { message: error, time: now_hms() },
            })
        }
        LiveEvent::Notice { project, message } => {
            let name = project.as_deref().map_or_else(|| "watcher".to_string(), project_name);
            log.line("note", &name, &message);
            Some(Msg::Log(LogEntry { time: now_hms(), project: name, kind: LogKind::Warning, text: message }))
        }
    }
}

/// Puts the terminal back: raw mode off, main screen, cursor shown.
pub fn restore_terminal() {
    let _ = disable_raw_mode();
    let _ = execute!(std::io::stdout(), LeaveAlternateScreen, crossterm::cursor::Show);
}

struct TerminalGuard;

impl Drop for TerminalGuard {
    fn drop(&mut self) {
        restore_terminal();
    }
}

fn user_keys(opts: &Options) -> Result<KeyMap, String> {
    let path = opts.keys.clone().or_else(|| {
        let base = std::env::var_os("XDG_CONFIG_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
        let p = base.join("deckspec/keys.toml");
        p.is_file().then_some(p)
    });
    match path {
        Some(p) => KeyMap::with_user_file(&p),
        None => Ok(KeyMap::default_map()),
    }
}

/// Carries out effects; returns false on quit.
fn run_effects(
    fx: Vec<Effect>,
    app: &App,
    live: &Live<ProjectSnapshot>,
    tx: &Sender<Msg>,
    log: &Logger,
) -> bool {
    for e in fx {
        match e {
            Effect::Quit => return false,
            Effect::Edit(req) => {
                let name = project_name(&req.dir);
                let msg = match effects::apply_edit(&req) {
                    Ok(s) => {
                        log.line("edit", &name, &s);
                        // The watcher sees the write too; asking directly saves the debounce.
                        live.request(&req.dir);
                        s
                    }
                    Err(e) => {
                        log.line("error", &name, &e);
                        let _ = tx.send(Msg::Log(LogEntry {
                            time: now_hms(),
                            project: name,
                            kind: LogKind::Error,
                            text: e.clone(),
                        }));
                        format!("edit refused: {e}")
                    }
                };
                let _ = tx.send(Msg::Status(msg));
            }
            Effect::Export { dir, screen, case, output, mode, sweep, sweep_layer, long_term, all } => {
                let source = app
                    .projects
                    .iter()
                    .find(|p| p.dir == dir)
                    .and_then(|p| p.snapshot.as_ref())
                    .and_then(|s| s.source.clone());
                let Some(source) = source else {
                    let _ = tx.send(Msg::Status("export: no result yet".into()));
                    continue;
                };
                let _ =
                    tx.send(Msg::Status(format!("exporting to {} …", effects::figures_dir(&dir).display())));
                let (tx, log) = (tx.clone(), log.clone());
                // Rendering PNGs takes a moment: off the UI thread.
                std::thread::spawn(move || {
                    let choice =
                        effects::ChartChoice { screen, case, output, mode, sweep, sweep_layer, long_term };
                    let status = match effects::export(&source, &choice, all) {
                        Ok(files) if files.len() == 1 => format!("wrote {}", files[0].display()),
                        Ok(files) => format!(
                            "wrote {} figures to {}",
                            files.len(),
                            effects::figures_dir(&dir).display()
                        ),
                        Err(e) => format!("export failed: {e}"),
                    };
                    log.line("export", &project_name(&dir), &status);
                    let _ = tx.send(Msg::Status(status));
                });
            }
        }
    }
    true
}

/// What stops the workbench.
#[derive(Debug, thiserror::Error)]
pub enum TuiError {
    /// The user's key file is refused (`keys.toml: …`, file:line:col where known).
    #[error("{0}")]
    Keys(String),
    /// The terminal could not be set up, drawn to or restored.
    #[error(transparent)]
    Terminal(#[from] std::io::Error),
}

/// Runs the workbench until the user quits.
pub fn run(opts: &Options) -> Result<(), TuiError> {
    let dirs = discover(&opts.dir);
    let keymap = user_keys(opts).map_err(TuiError::Keys)?;
    let log =
        Logger::open(&opts.log_file.clone().unwrap_or_else(|| opts.dir.join(".deckspec/workbench.log")));
    log.line("start", "workbench", &format!("{} project(s) in {}", dirs.len(), opts.dir.display()));
    let mut theme = Theme::new(ColorMode::from_env());
    theme.braille = !opts.no_braille;
    let mut app = App::new(opts.dir.clone(), &dirs, theme, keymap);

    let (tx, rx) = mpsc::channel::<Msg>();
    let (ltx, lrx) = mpsc::channel::<LiveEvent<ProjectSnapshot>>();
    let live = Live::start(dirs.clone(), ProjectSnapshot::from_run, ltx);
    {
        let (tx, dirs, log) = (tx.clone(), dirs.clone(), log.clone());
        std::thread::spawn(move || {
            for ev in lrx {
                if let Some(m) = live_message(&dirs, ev, &log) {
                    if tx.send(m).is_err() {
                        break;
                    }
                }
            }
        });
    }

    // Terminal: restored by the guard on return and by the panic hook on a panic.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        restore_terminal();
        default_hook(info);
    }));
    enable_raw_mode()?;
    let _guard = TerminalGuard;
    execute!(std::io::stdout(), EnterAlternateScreen, crossterm::cursor::Hide)?;
    let mut terminal = Terminal::new(CrosstermBackend::new(std::io::stdout()))?;
    terminal.clear()?;

    let stop = Arc::new(AtomicBool::new(false));
    {
        let (tx, stop) = (tx.clone(), Arc::clone(&stop));
        std::thread::spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                match event::poll(Duration::from_millis(200)) {
                    Ok(true) => {
                        let msg = match event::read() {
                            Ok(Event::Key(k)) => Msg::Key(k),
                            Ok(Event::Resize(..)) => Msg::Resize,
                            Ok(_) => continue,
                            Err(_) => break,
                        };
                        if tx.send(msg).is_err() {
                            break;
                        }
                    }
                    Ok(false) => {}
                    Err(_) => break,
                }
            }
        });
    }

    // SIGTERM / SIGHUP (a closed SSH session) quit cleanly, terminal restored. Ctrl-C in raw
    // mode arrives as a key (bound to quit); SIGINT from elsewhere quits too.
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGTERM, SIGHUP, SIGINT]) {
            let tx = tx.clone();
            std::thread::spawn(move || {
                if signals.forever().next().is_some() {
                    let _ = tx.send(Msg::Action(super::action::Action::Quit));
                }
            });
        }
    }

    let tick = Duration::from_millis(100);
    'outer: loop {
        if app.dirty {
            terminal.draw(|f| view::draw(f, &app))?;
            app.dirty = false;
        }
        // Block until something happens; tick only while computing or animating.
        let first = if app.wants_tick() {
            match rx.recv_timeout(tick) {
                Ok(m) => m,
                Err(RecvTimeoutError::Timeout) => Msg::Tick,
                Err(RecvTimeoutError::Disconnected) => break,
            }
        } else {
            match rx.recv() {
                Ok(m) => m,
                Err(_) => break,
            }
        };
        // Take everything queued before drawing again (one frame for a burst of events).
        let mut batch = vec![first];
        batch.extend(rx.try_iter());
        for m in batch {
            if let Msg::Log(e) = &m {
                log.line("log", &e.project, &e.text);
            }
            let fx = app::update(&mut app, m);
            if !run_effects(fx, &app, &live, &tx, &log) {
                break 'outer;
            }
        }
    }
    stop.store(true, Ordering::Relaxed);
    live.detach();
    log.line("quit", "workbench", "bye");
    drop(terminal);
    Ok(())
}
