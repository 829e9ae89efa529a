//! The workbench's state types: screens, projects and their run state, the log, the editable
//! fields, the messages in and the effects out, the view settings. The [`App`](super::App)
//! holding them lives in the parent module, the update function in [`super::update`].

use std::path::PathBuf;
use std::sync::Arc;

use crossterm::event::KeyEvent;

use crate::tui::action::Action;
use crate::tui::snapshot::ProjectSnapshot;

/// The screens, in tab order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Screen {
    Projects,
    Model,
    Modes,
    Spectra,
    Response,
    Sweep,
    LongTerm,
    Log,
}

impl Screen {
    /// Tab order.
    pub const ALL: [Screen; 8] = [
        Screen::Projects,
        Screen::Model,
        Screen::Modes,
        Screen::Spectra,
        Screen::Response,
        Screen::Sweep,
        Screen::LongTerm,
        Screen::Log,
    ];

    /// Tab title.
    pub fn title(self) -> &'static str {
        match self {
            Screen::Projects => "Projects",
            Screen::Model => "Model",
            Screen::Modes => "Modes",
            Screen::Spectra => "Spectra",
            Screen::Response => "Response",
            Screen::Sweep => "Sweep",
            Screen::LongTerm => "Long-term",
            Screen::Log => "Log",
        }
    }

    pub(super) fn index(self) -> usize {
        Screen::ALL.iter().position(|s| *s == self).unwrap_or(0)
    }
}

/// Where a project's results stand.
#[derive(Debug, Clone, PartialEq)]
pub enum RunState {
    /// No result yet and nothing running.
    NotRun,
    /// A run is going on; `stage` names the stage ("solving 10 modes", …).
    Computing { stage: String },
    /// The last result matches the files on disk.
    UpToDate,
    /// Files changed since the last result (a run will follow).
    Stale,
    /// The last run failed (the message has file:line:col where known).
    Error(String),
}

/// One project folder.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectEntry {
    pub name: String,
    pub dir: PathBuf,
    pub state: RunState,
    /// The last good result (kept while a new run goes on or after an error).
    pub snapshot: Option<Arc<ProjectSnapshot>>,
    /// Wall-clock time of the last finished run (`HH:MM:SS`, UTC).
    pub last_run: Option<String>,
}

/// A log line's kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogKind {
    Info,
    Warning,
    Error,
}

/// One line of the Log screen.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    /// `HH:MM:SS` (UTC).
    pub time: String,
    pub project: String,
    pub kind: LogKind,
    pub text: String,
}

/// A value the keyboard can change in project.toml.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    /// The damping ratio (the fit's ratios, or the constant ratio).
    Damping,
    /// Hs of the current case (m).
    Hs,
    /// Tp of the current case (s).
    Tp,
    /// JONSWAP γ of the current case.
    Gamma,
    /// Wave heading (deg).
    Heading,
    /// Ship speed (kn).
    Speed,
    /// Duration of the extremes (h).
    Duration,
}

impl Field {
    /// Edit order.
    pub const ALL: [Field; 7] =
        [Field::Damping, Field::Hs, Field::Tp, Field::Gamma, Field::Heading, Field::Speed, Field::Duration];

    /// Label with unit.
    pub fn label(self) -> &'static str {
        match self {
            Field::Damping => "ξ",
            Field::Hs => "Hs",
            Field::Tp => "Tp",
            Field::Gamma => "γ",
            Field::Heading => "heading",
            Field::Speed => "speed",
            Field::Duration => "duration",
        }
    }

    /// The value as shown (ξ in %, others in their file units).
    pub fn show(self, v: f64) -> String {
        match self {
            Field::Damping => format!("{:.1} %", 100.0 * v),
            Field::Hs => format!("{v:.1} m"),
            Field::Tp => format!("{v:.1} s"),
            Field::Gamma => format!("{v:.1}"),
            Field::Heading => format!("{v:.0}°"),
            Field::Speed => format!("{v:.0} kn"),
            Field::Duration => format!("{v:.1} h"),
        }
    }

    /// The next value up or down: a fixed step, kept inside a sensible range (heading wraps).
    pub fn step(self, v: f64, up: bool) -> f64 {
        let s = if up { 1.0 } else { -1.0 };
        let (step, lo, hi) = match self {
            Field::Damping => (0.005, 0.005, 0.5),
            Field::Hs => (0.5, 0.5, 20.0),
            Field::Tp => (0.5, 1.0, 25.0),
            Field::Gamma => (0.5, 1.0, 7.0),
            Field::Heading => return (v + s * 15.0).rem_euclid(360.0),
            Field::Speed => (1.0, 0.0, 30.0),
            Field::Duration => (0.5, 0.5, 24.0),
        };
        // Snap to the step grid so repeated presses give round numbers.
        let snapped = ((v + s * step) / step).round() * step;
        snapped.clamp(lo, hi)
    }
}

/// JONSWAP γ when not given (DNV-RP-C205 §3.5.5.5, METHOD §2): from Tp/√Hs.
pub fn default_gamma(hs: f64, tp: f64) -> f64 {
    let r = tp / hs.sqrt();
    if r <= 3.6 {
        5.0
    } else if r < 5.0 {
        (5.75 - 1.15 * r).exp()
    } else {
        1.0
    }
}

/// A change of one value in a project file.
#[derive(Debug, Clone, PartialEq)]
pub struct EditRequest {
    /// The project folder (its project.toml is rewritten).
    pub dir: PathBuf,
    /// The case (sea-state fields); `None` for damping.
    pub case: Option<String>,
    pub field: Field,
    pub from: f64,
    pub to: f64,
    /// An undo (not pushed on the undo stack).
    pub undo: bool,
}

/// What the runtime must do after an update.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    Quit,
    /// Write the change to project.toml (the watcher then recomputes).
    Edit(EditRequest),
    /// Export the current chart (`all` = false) or all report figures to PNG.
    Export {
        dir: PathBuf,
        screen: Screen,
        case: usize,
        output: usize,
        mode: usize,
        /// The sweep and its layer (Sweep screen).
        sweep: usize,
        sweep_layer: usize,
        /// The long-term set, output (index into the set's outputs) and heading (`None`:
        /// summed) shown (Long-term screen).
        long_term: (usize, usize, Option<usize>),
        all: bool,
    },
}

/// What happened to a project's run.
#[derive(Debug, Clone, PartialEq)]
pub enum ProjectEvent {
    /// Files changed; a run will follow.
    Stale,
    /// A run (re)started or moved to a new stage.
    Stage(String),
    /// A run finished.
    Finished { snapshot: Arc<ProjectSnapshot>, time: String },
    /// A run failed.
    Failed { message: String, time: String },
}

/// Everything that can reach the update function.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    Key(KeyEvent),
    Action(Action),
    /// Animation / spinner tick.
    Tick,
    /// The terminal was resized.
    Resize,
    /// An event of project `index`.
    Project {
        index: usize,
        event: ProjectEvent,
    },
    /// A message for the status line (export written, edit failed, …).
    Status(String),
    /// A line for the Log screen.
    Log(LogEntry),
}

/// Sort column of the Modes table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SortKey {
    Number,
    Overlap,
    MeffX,
    MeffY,
    MeffZ,
}

impl SortKey {
    pub(super) fn next(self) -> Self {
        match self {
            SortKey::Number => SortKey::Overlap,
            SortKey::Overlap => SortKey::MeffX,
            SortKey::MeffX => SortKey::MeffY,
            SortKey::MeffY => SortKey::MeffZ,
            SortKey::MeffZ => SortKey::Number,
        }
    }

    /// Header label.
    pub fn label(self) -> &'static str {
        match self {
            SortKey::Number => "mode",
            SortKey::Overlap => "overlap",
            SortKey::MeffX => "meff x",
            SortKey::MeffY => "meff y",
            SortKey::MeffZ => "meff z",
        }
    }
}

/// The wireframe view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewState {
    /// Rotation about the vertical axis (deg).
    pub yaw_deg: f64,
    /// Elevation of the eye above the horizontal (deg).
    pub tilt_deg: f64,
    pub zoom: f64,
    pub animate: bool,
    /// Animation phase (rad).
    pub phase: f64,
}

impl Default for ViewState {
    fn default() -> Self {
        ViewState {
            yaw_deg: 30.0,
            tilt_deg: 20.0,
            zoom: 1.0,
            animate: true,
            phase: std::f64::consts::FRAC_PI_2,
        }
    }
}
