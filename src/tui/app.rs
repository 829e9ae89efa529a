//! The workbench's state and its pure update function: messages (keys, ticks, project
//! events) in, state changes and [`Effect`]s (file edits, exports, quit) out. No I/O here,
//! so key sequences can be tested as plain function calls.

use std::collections::HashMap;
use std::path::PathBuf;

use crossterm::event::KeyEventKind;

mod state;

pub use state::{
    EditRequest, Effect, Field, LogEntry, LogKind, Msg, ProjectEntry, ProjectEvent, RunState, Screen,
    SortKey, ViewState, default_gamma,
};

use super::action::Action;
use super::keymap::KeyMap;
use super::snapshot::ProjectSnapshot;
use super::theme::Theme;

/// The whole state of the workbench.
// Independent flags (help shown, quit, redraw needed): not a state machine.
#[allow(clippy::struct_excessive_bools)]
#[derive(Debug, Clone)]
pub struct App {
    /// The folder the workbench was opened on.
    pub root: PathBuf,
    pub projects: Vec<ProjectEntry>,
    pub selected: usize,
    pub screen: Screen,
    pub help: bool,
    /// Selected row of the Modes table (display order).
    pub mode_row: usize,
    /// Mode indices in display order.
    pub mode_order: Vec<usize>,
    pub sort: SortKey,
    pub case: usize,
    /// Row of the Response screen's critical-outputs table.
    pub output: usize,
    /// Index into the case's direction curves (Spectra).
    pub direction: usize,
    pub log_axis: bool,
    pub view: ViewState,
    /// The sweep shown (index into the snapshot's sweeps).
    pub sweep: usize,
    /// The sweep's layer shown (overlap, then expected maxima).
    pub sweep_layer: usize,
    /// The selected cell (row, column); `None`: the design cell.
    pub sweep_cell: Option<[usize; 2]>,
    /// The long-term set shown (index into the snapshot's sets).
    pub long_term: usize,
    /// Row of the Long-term screen's outputs table (display order).
    pub long_term_row: usize,
    /// The heading of the damage map: 0 summed over the headings, 1 + h heading h.
    pub long_term_heading: usize,
    pub log: Vec<LogEntry>,
    /// Log lines scrolled up from the bottom.
    pub log_scroll: usize,
    pub status: String,
    pub theme: Theme,
    pub keymap: KeyMap,
    pub field: Field,
    pub undo: Vec<EditRequest>,
    /// Values written but not yet seen in a result: (project, case, field) → value.
    pub pending: HashMap<(usize, Option<String>, Field), f64>,
    pub quit: bool,
    pub tick: u64,
    /// Something changed since the last draw.
    pub dirty: bool,
}

/// Log lines kept.
pub const LOG_KEEP: usize = 2000;

impl App {
    /// A workbench on the given project folders, nothing run yet.
    pub fn new(root: PathBuf, dirs: &[PathBuf], theme: Theme, keymap: KeyMap) -> Self {
        let projects = dirs
            .iter()
            .map(|d| ProjectEntry {
                name: d
                    .file_name()
                    .map_or_else(|| d.display().to_string(), |n| n.to_string_lossy().into_owned()),
                dir: d.clone(),
                state: RunState::NotRun,
                snapshot: None,
                last_run: None,
            })
            .collect();
        App {
            root,
            projects,
            selected: 0,
            screen: Screen::Projects,
            help: false,
            mode_row: 0,
            mode_order: Vec::new(),
            sort: SortKey::Number,
            case: 0,
            output: 0,
            direction: 0,
            log_axis: true,
            view: ViewState::default(),
            sweep: 0,
            sweep_layer: 0,
            sweep_cell: None,
            long_term: 0,
            long_term_row: 0,
            long_term_heading: 0,
            log: Vec::new(),
            log_scroll: 0,
            status: String::new(),
            theme,
            keymap,
            field: Field::Damping,
            undo: Vec::new(),
            pending: HashMap::new(),
            quit: false,
            tick: 0,
            dirty: true,
        }
    }

    /// The selected project.
    pub fn project(&self) -> Option<&ProjectEntry> {
        self.projects.get(self.selected)
    }

    /// The selected project's snapshot.
    pub fn snapshot(&self) -> Option<&ProjectSnapshot> {
        self.project().and_then(|p| p.snapshot.as_deref())
    }

    /// The selected case of the selected project.
    pub fn case_view(&self) -> Option<&super::snapshot::CaseView> {
        self.snapshot().and_then(|s| s.cases.get(self.case))
    }

    /// The sweep shown on the Sweep screen.
    pub fn sweep_view(&self) -> Option<&super::snapshot::SweepView> {
        self.snapshot().and_then(|s| s.sweeps.get(self.sweep))
    }

    /// The long-term set shown on the Long-term screen.
    pub fn long_term_view(&self) -> Option<&super::snapshot::LongTermView> {
        self.snapshot().and_then(|s| s.long_terms.get(self.long_term))
    }

    /// The heading of the Long-term damage map (`None`: summed over the headings).
    pub fn long_term_heading(&self) -> Option<usize> {
        self.long_term_heading.checked_sub(1)
    }

    /// The selected cell of the sweep shown (row, column): the design cell until moved.
    pub fn sweep_cell(&self) -> Option<[usize; 2]> {
        let v = self.sweep_view()?;
        let [i, j] = self.sweep_cell.unwrap_or_else(|| v.home());
        let (n, m) = (v.rows.values.len(), v.columns.values.len());
        (n > 0 && m > 0).then(|| [i.min(n - 1), j.min(m - 1)])
    }

    /// Moves the selected cell by (rows, columns), within the grid.
    fn move_sweep_cell(&mut self, di: isize, dj: isize) {
        let Some([i, j]) = self.sweep_cell() else { return };
        let Some(v) = self.sweep_view() else { return };
        let (n, m) = (v.rows.values.len(), v.columns.values.len());
        let step = |x: usize, d: isize, len: usize| x.saturating_add_signed(d).min(len - 1);
        self.sweep_cell = Some([step(i, di, n), step(j, dj, m)]);
    }

    /// The selected output (index into the case's outputs; `output` is its row in the
    /// critical-outputs table).
    pub fn output_index(&self) -> usize {
        self.case_view().map_or(self.output, |c| c.output_at(self.output))
    }

    /// The selected mode (index into the snapshot's modes).
    pub fn mode(&self) -> usize {
        self.mode_order.get(self.mode_row).copied().unwrap_or(0)
    }

    /// Whether anything is computing (the runtime ticks then, for the spinner).
    pub fn computing(&self) -> bool {
        self.projects.iter().any(|p| matches!(p.state, RunState::Computing { .. }))
    }

    /// Whether the runtime should tick (spinner or animation).
    pub fn wants_tick(&self) -> bool {
        self.computing() || (self.screen == Screen::Model && self.view.animate && self.snapshot().is_some())
    }

    /// The current value of an editable field (a written, not yet recomputed value first).
    pub fn field_value(&self, field: Field) -> Option<f64> {
        let snap = self.snapshot()?;
        let case = snap.cases.get(self.case);
        let key_case = if field == Field::Damping { None } else { Some(case?.name.clone()) };
        if let Some(v) = self.pending.get(&(self.selected, key_case, field)) {
            return Some(*v);
        }
        if field == Field::Damping {
            return snap.damping_xi.is_finite().then_some(snap.damping_xi);
        }
        let sea = case?.sea?;
        Some(match field {
            Field::Hs => sea.hs_m,
            Field::Tp => sea.tp_s,
            // The default γ follows Hs and Tp as written, before the recompute.
            Field::Gamma => sea.gamma.unwrap_or_else(|| {
                let hs = self.field_value(Field::Hs).unwrap_or(sea.hs_m);
                let tp = self.field_value(Field::Tp).unwrap_or(sea.tp_s);
                default_gamma(hs, tp)
            }),
            Field::Heading => sea.heading_deg,
            Field::Speed => sea.speed_kn,
            Field::Duration => sea.duration_h,
            Field::Damping => return None,
        })
    }

    /// Recomputes the Modes display order for the current sort and case.
    pub fn resort(&mut self) {
        let selected = self.mode();
        let Some(snap) = self.snapshot() else {
            self.mode_order.clear();
            self.mode_row = 0;
            return;
        };
        let n = snap.modes.len();
        let mut order: Vec<usize> = (0..n).collect();
        let key = |i: usize| -> f64 {
            match self.sort {
                SortKey::Number => -(i as f64),
                SortKey::Overlap => snap
                    .cases
                    .get(self.case)
                    .and_then(|c| c.mode_overlap.get(i))
                    .and_then(crate::response::Stat::value)
                    .unwrap_or(f64::NEG_INFINITY),
                SortKey::MeffX => snap.modes[i].meff[0],
                SortKey::MeffY => snap.modes[i].meff[1],
                SortKey::MeffZ => snap.modes[i].meff[2],
            }
        };
        // Descending by key (mode number ascending), stable on ties.
        order.sort_by(|&a, &b| key(b).total_cmp(&key(a)));
        self.mode_row = order.iter().position(|&i| i == selected).unwrap_or(0);
        self.mode_order = order;
    }

    fn clamp_selection(&mut self) {
        let (cases, outputs, dirs) = self.snapshot().map_or((0, 0, 0), |s| {
            let c = s.cases.get(self.case.min(s.cases.len().saturating_sub(1)));
            (
                s.cases.len(),
                c.map_or(0, |c| c.outputs.len()),
                c.and_then(|c| c.curves.as_ref()).map_or(0, |k| k.directions.len()),
            )
        });
        self.case = self.case.min(cases.saturating_sub(1));
        self.output = self.output.min(outputs.saturating_sub(1));
        self.direction = self.direction.min(dirs.saturating_sub(1));
        let (sweeps, layers) = self.snapshot().map_or((0, 0), |s| {
            let v = s.sweeps.get(self.sweep.min(s.sweeps.len().saturating_sub(1)));
            (s.sweeps.len(), v.map_or(0, |v| v.layers.len()))
        });
        self.sweep = self.sweep.min(sweeps.saturating_sub(1));
        self.sweep_layer = self.sweep_layer.min(layers.saturating_sub(1));
        let (sets, rows, headings) = self.snapshot().map_or((0, 0, 0), |s| {
            let v = s.long_terms.get(self.long_term.min(s.long_terms.len().saturating_sub(1)));
            (s.long_terms.len(), v.map_or(0, |v| v.order.len()), v.map_or(0, |v| v.headings_deg.len()))
        });
        self.long_term = self.long_term.min(sets.saturating_sub(1));
        self.long_term_row = self.long_term_row.min(rows.saturating_sub(1));
        self.long_term_heading = self.long_term_heading.min(headings);
        self.resort();
    }

    fn push_log(&mut self, e: LogEntry) {
        self.log.push(e);
        if self.log.len() > LOG_KEEP {
            let extra = self.log.len() - LOG_KEEP;
            self.log.drain(..extra);
        }
    }
}

fn wrap(i: usize, n: usize, forward: bool) -> usize {
    if n == 0 {
        0
    } else if forward {
        (i + 1) % n
    } else {
        (i + n - 1) % n
    }
}

/// Applies one message to the state; returns what the runtime must do.
pub fn update(app: &mut App, msg: Msg) -> Vec<Effect> {
    match msg {
        Msg::Key(ev) => {
            if ev.kind == KeyEventKind::Release {
                return Vec::new();
            }
            if let Some(a) = app.keymap.action(&ev) {
                update(app, Msg::Action(a))
            } else {
                if app.help && ev.code == crossterm::event::KeyCode::Esc {
                    app.help = false;
                    app.dirty = true;
                }
                Vec::new()
            }
        }
        Msg::Action(a) => {
            app.dirty = true;
            action(app, a)
        }
        Msg::Tick => {
            app.tick = app.tick.wrapping_add(1);
            if app.screen == Screen::Model && app.view.animate && app.snapshot().is_some() {
                app.view.phase = (app.view.phase + 0.3) % std::f64::consts::TAU;
                app.dirty = true;
            }
            if app.computing() {
                app.dirty = true;
            }
            Vec::new()
        }
        Msg::Resize => {
            app.dirty = true;
            Vec::new()
        }
        Msg::Status(s) => {
            app.status = s;
            app.dirty = true;
            Vec::new()
        }
        Msg::Log(e) => {
            app.push_log(e);
            app.dirty = true;
            Vec::new()
        }
        Msg::Project { index, event } => {
            project_event(app, index, event);
            app.dirty = true;
            Vec::new()
        }
    }
}

fn project_event(app: &mut App, index: usize, event: ProjectEvent) {
    let Some(p) = app.projects.get_mut(index) else { return };
    let name = p.name.clone();
    let (time, kind, text) = match event {
        ProjectEvent::Stale => {
            if !matches!(p.state, RunState::Computing { .. }) {
                p.state = RunState::Stale;
            }
            return;
        }
        ProjectEvent::Stage(stage) => {
            p.state = RunState::Computing { stage };
            return;
        }
        ProjectEvent::Finished { snapshot, time } => {
            let t = snapshot.timings;
            let text = format!(
                "run finished: parse {:.3} s, modes {:.3} s, basis {:.3} s, excitation {:.3} s, response {:.3} s",
                t.parse_s, t.modes_s, t.basis_s, t.excitation_s, t.response_s
            );
            let warnings: Vec<String> = snapshot
                .warnings
                .iter()
                .chain(snapshot.notices.iter())
                .chain(snapshot.cases.iter().flat_map(|c| c.warnings.iter()))
                .chain(snapshot.sweeps.iter().flat_map(|s| s.warnings.iter()))
                .chain(snapshot.long_terms.iter().flat_map(|s| s.warnings.iter()))
                .cloned()
                .collect();
            p.snapshot = Some(snapshot);
            p.state = RunState::UpToDate;
            p.last_run = Some(time.clone());
            app.pending.retain(|k, _| k.0 != index);
            for w in warnings {
                app.push_log(LogEntry {
                    time: time.clone(),
                    project: name.clone(),
                    kind: LogKind::Warning,
                    text: w,
                });
            }
            if index == app.selected {
                app.clamp_selection();
            }
            (time, LogKind::Info, text)
        }
        ProjectEvent::Failed { message, time } => {
            p.state = RunState::Error(message.clone());
            p.last_run = Some(time.clone());
            app.pending.retain(|k, _| k.0 != index);
            (time, LogKind::Error, message)
        }
    };
    app.push_log(LogEntry { time, project: name, kind, text });
}

fn edit(app: &mut App, up: bool) -> Vec<Effect> {
    let field = app.field;
    let Some(p) = app.project() else { return Vec::new() };
    let dir = p.dir.clone();
    let Some(from) = app.field_value(field) else {
        app.status = match app.case_view() {
            Some(c) if field != Field::Damping => {
                format!("{}: case \"{}\" is not a sea case", field.label(), c.name)
            }
            _ => format!("{}: no result to edit yet", field.label()),
        };
        return Vec::new();
    };
    let to = field.step(from, up);
    if to == from {
        app.status = format!("{} stays {} (limit)", field.label(), field.show(from));
        return Vec::new();
    }
    let case = if field == Field::Damping { None } else { app.case_view().map(|c| c.name.clone()) };
    let req = EditRequest { dir, case: case.clone(), field, from, to, undo: false };
    app.pending.insert((app.selected, case, field), to);
    app.undo.push(req.clone());
    app.status = format!("{} {} → {}: writing project.toml", field.label(), field.show(from), field.show(to));
    vec![Effect::Edit(req)]
}

fn undo(app: &mut App) -> Vec<Effect> {
    let Some(last) = app.undo.pop() else {
        app.status = "nothing to undo".into();
        return Vec::new();
    };
    let index = app.projects.iter().position(|p| p.dir == last.dir).unwrap_or(app.selected);
    app.pending.insert((index, last.case.clone(), last.field), last.from);
    app.status =
        format!("undo: {} {} → {}", last.field.label(), last.field.show(last.to), last.field.show(last.from));
    vec![Effect::Edit(EditRequest { from: last.to, to: last.from, undo: true, ..last })]
}

fn action(app: &mut App, a: Action) -> Vec<Effect> {
    if app.help && !matches!(a, Action::Help | Action::Quit) {
        // Any other key closes the overlay first.
        app.help = false;
        return Vec::new();
    }
    let n_projects = app.projects.len();
    let n_modes = app.mode_order.len();
    let n_cases = app.snapshot().map_or(0, |s| s.cases.len());
    let n_outputs = app.case_view().map_or(0, |c| c.outputs.len());
    let n_dirs = app.case_view().and_then(|c| c.curves.as_ref()).map_or(0, |c| c.directions.len());
    let (n_lt_rows, n_lt_headings) =
        app.long_term_view().map_or((0, 0), |v| (v.order.len(), v.headings_deg.len()));
    match a {
        Action::Quit => {
            app.quit = true;
            return vec![Effect::Quit];
        }
        Action::Help => app.help = !app.help,
        Action::ScreenProjects => app.screen = Screen::Projects,
        Action::ScreenModel => app.screen = Screen::Model,
        Action::ScreenModes => app.screen = Screen::Modes,
        Action::ScreenSpectra => app.screen = Screen::Spectra,
        Action::ScreenResponse => app.screen = Screen::Response,
        Action::ScreenSweep => app.screen = Screen::Sweep,
        Action::ScreenLongTerm => app.screen = Screen::LongTerm,
        Action::ScreenLog => app.screen = Screen::Log,
        Action::NextScreen => app.screen = Screen::ALL[wrap(app.screen.index(), Screen::ALL.len(), true)],
        Action::PrevScreen => app.screen = Screen::ALL[wrap(app.screen.index(), Screen::ALL.len(), false)],
        Action::Down | Action::Up => {
            let down = a == Action::Down;
            let step = |i: usize, n: usize| {
                if down { (i + 1).min(n.saturating_sub(1)) } else { i.saturating_sub(1) }
            };
            match app.screen {
                Screen::Projects => {
                    app.selected = step(app.selected, n_projects);
                    app.sweep_cell = None;
                    app.clamp_selection();
                }
                Screen::Model | Screen::Modes | Screen::Spectra => app.mode_row = step(app.mode_row, n_modes),
                Screen::Response => app.output = step(app.output, n_outputs),
                Screen::Log => {
                    app.log_scroll = if down {
                        app.log_scroll.saturating_sub(1)
                    } else {
                        (app.log_scroll + 1).min(app.log.len())
                    };
                }
                // Rows increase upwards on the map.
                Screen::Sweep => app.move_sweep_cell(if down { -1 } else { 1 }, 0),
                Screen::LongTerm => app.long_term_row = step(app.long_term_row, n_lt_rows),
            }
        }
        Action::Left | Action::Right => {
            let fwd = a == Action::Right;
            match app.screen {
                Screen::Model => {
                    app.view.yaw_deg = (app.view.yaw_deg + if fwd { 15.0 } else { -15.0 }).rem_euclid(360.0);
                }
                Screen::Spectra => app.direction = wrap(app.direction, n_dirs, fwd),
                Screen::Sweep => app.move_sweep_cell(0, if fwd { 1 } else { -1 }),
                // Summed over the headings, then each heading.
                Screen::LongTerm => {
                    app.long_term_heading = wrap(app.long_term_heading, n_lt_headings + 1, fwd);
                }
                Screen::Projects | Screen::Log => {}
                Screen::Modes | Screen::Response => {
                    app.case = wrap(app.case, n_cases, fwd);
                    app.clamp_selection();
                }
            }
        }
        Action::Top | Action::Bottom => {
            let top = a == Action::Top;
            let last = |n: usize| n.saturating_sub(1);
            match app.screen {
                Screen::Projects => {
                    app.selected = if top { 0 } else { last(n_projects) };
                    app.sweep_cell = None;
                    app.clamp_selection();
                }
                Screen::Model | Screen::Modes | Screen::Spectra => {
                    app.mode_row = if top { 0 } else { last(n_modes) }
                }
                Screen::Response => app.output = if top { 0 } else { last(n_outputs) },
                Screen::Log => app.log_scroll = if top { app.log.len() } else { 0 },
                // g: the top row, G: the bottom row (as the map is drawn).
                Screen::Sweep => {
                    if let (Some([_, j]), Some(v)) = (app.sweep_cell(), app.sweep_view()) {
                        let i = if top { v.rows.values.len().saturating_sub(1) } else { 0 };
                        app.sweep_cell = Some([i, j]);
                    }
                }
                Screen::LongTerm => app.long_term_row = if top { 0 } else { last(n_lt_rows) },
            }
        }
        Action::NextProject | Action::PrevProject => {
            app.selected = wrap(app.selected, n_projects, a == Action::NextProject);
            app.sweep_cell = None;
            app.clamp_selection();
        }
        Action::NextCase | Action::PrevCase => {
            app.case = wrap(app.case, n_cases, a == Action::NextCase);
            app.clamp_selection();
        }
        Action::Sort => {
            app.sort = app.sort.next();
            app.resort();
        }
        Action::ToggleLogAxis => app.log_axis = !app.log_axis,
        Action::NextDirection => app.direction = wrap(app.direction, n_dirs, true),
        Action::Animate => app.view.animate = !app.view.animate,
        Action::RotateLeft => app.view.yaw_deg = (app.view.yaw_deg - 15.0).rem_euclid(360.0),
        Action::RotateRight => app.view.yaw_deg = (app.view.yaw_deg + 15.0).rem_euclid(360.0),
        Action::TiltUp => app.view.tilt_deg = (app.view.tilt_deg + 15.0).min(90.0),
        Action::TiltDown => app.view.tilt_deg = (app.view.tilt_deg - 15.0).max(-90.0),
        Action::ZoomIn => app.view.zoom = (app.view.zoom * 1.25).min(20.0),
        Action::ZoomOut => app.view.zoom = (app.view.zoom / 1.25).max(0.1),
        Action::ResetView if app.screen == Screen::Sweep => app.sweep_cell = None,
        Action::ResetView => app.view = ViewState { animate: app.view.animate, ..ViewState::default() },
        Action::SweepMetric => {
            let n = app.sweep_view().map_or(0, |v| v.layers.len());
            app.sweep_layer = wrap(app.sweep_layer, n, true);
        }
        Action::NextSweep if app.screen == Screen::LongTerm => {
            let n = app.snapshot().map_or(0, |s| s.long_terms.len());
            app.long_term = wrap(app.long_term, n, true);
            app.long_term_row = 0;
            app.long_term_heading = 0;
            app.clamp_selection();
        }
        Action::NextSweep => {
            let n = app.snapshot().map_or(0, |s| s.sweeps.len());
            app.sweep = wrap(app.sweep, n, true);
            app.sweep_cell = None;
            app.clamp_selection();
        }
        Action::NextField => {
            let i = Field::ALL.iter().position(|f| *f == app.field).unwrap_or(0);
            app.field = Field::ALL[wrap(i, Field::ALL.len(), true)];
        }
        Action::PrevField => {
            let i = Field::ALL.iter().position(|f| *f == app.field).unwrap_or(0);
            app.field = Field::ALL[wrap(i, Field::ALL.len(), false)];
        }
        Action::Increase => return edit(app, true),
        Action::Decrease => return edit(app, false),
        Action::Undo => return undo(app),
        Action::Export | Action::ExportAll => {
            let Some(p) = app.project() else { return Vec::new() };
            return vec![Effect::Export {
                dir: p.dir.clone(),
                screen: app.screen,
                case: app.case,
                output: app.output_index(),
                mode: app.mode(),
                sweep: app.sweep,
                sweep_layer: app.sweep_layer,
                long_term: (
                    app.long_term,
                    app.long_term_view().and_then(|v| v.order.get(app.long_term_row).copied()).unwrap_or(0),
                    app.long_term_heading(),
                ),
                all: a == Action::ExportAll,
            }];
        }
        Action::ToggleMarker => app.theme.braille = !app.theme.braille,
    }
    Vec::new()
}
