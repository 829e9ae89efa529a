//! The pure update function: one message (key, tick, project event) in, state changes and
//! the [`Effect`]s the runtime must carry out (file edits, exports, quit) out.

use crossterm::event::KeyEventKind;

use super::{
    App, EditRequest, Effect, Field, LogEntry, LogKind, Msg, ProjectEvent, RunState, Screen, ViewState,
};
use crate::tui::action::Action;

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
