//! Small drawing helpers shared by the screens: blocks, empty states, the current snapshot
//! and case. Number formatting and axis labels are in [`super::format`] (re-exported here).

use ratatui::Frame;
use ratatui::layout::{Alignment, Constraint, Flex, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph, Wrap};

use super::app::{App, RunState};
pub use super::format::{lin_labels, log_bounds, log_labels, num, pct, stat};
use super::snapshot::{CaseView, ProjectSnapshot};
use crate::project::text::printable;

/// A bordered block with a title.
pub fn block(app: &App, title: impl Into<String>) -> Block<'static> {
    Block::default()
        .borders(Borders::ALL)
        .title(Span::styled(format!(" {} ", title.into()), app.theme.header()))
}

/// The spinner frame for the current tick.
pub fn spinner(app: &App) -> &'static str {
    const BRAILLE: [&str; 8] = ["⣾", "⣽", "⣻", "⢿", "⡿", "⣟", "⣯", "⣷"];
    const ASCII: [&str; 4] = ["|", "/", "-", "\\"];
    if app.theme.braille { BRAILLE[(app.tick % 8) as usize] } else { ASCII[(app.tick % 4) as usize] }
}

/// A message in the middle of an area (empty states).
pub fn centered_message(frame: &mut Frame, area: Rect, lines: Vec<Line<'static>>) {
    let h = (lines.len() as u16).min(area.height);
    let [mid] = Layout::vertical([Constraint::Length(h)]).flex(Flex::Center).areas(area);
    frame.render_widget(Paragraph::new(lines).alignment(Alignment::Center).wrap(Wrap { trim: true }), mid);
}

/// An empty state: the screen's frame titled `title`, and `lines` in its middle.
pub fn empty_state(frame: &mut Frame, area: Rect, app: &App, title: &str, lines: Vec<Line<'static>>) {
    frame.render_widget(block(app, title), area);
    centered_message(frame, inner(area), lines);
}

/// What a project-dependent screen shows when there is no result: not run, computing,
/// error, or no project at all.
pub fn no_result(frame: &mut Frame, area: Rect, app: &App) {
    let t = app.theme;
    let lines = match app.project() {
        None => vec![
            Line::styled("no project", t.warning()),
            Line::from(format!("no folder with a project.toml in {}", app.root.display())),
        ],
        Some(p) => match &p.state {
            RunState::Computing { stage } => vec![
                Line::styled(format!("{} computing {}", spinner(app), printable(&p.name)), t.header()),
                Line::from(stage.clone()),
            ],
            RunState::Error(e) => {
                let mut v = vec![Line::styled(format!("{}: the run failed", printable(&p.name)), t.error())];
                v.extend(e.lines().map(|l| Line::from(printable(l).into_owned())));
                v
            }
            RunState::NotRun | RunState::Stale | RunState::UpToDate => vec![
                Line::styled(format!("{}: no result yet", printable(&p.name)), t.warning()),
                Line::from("the first run starts when the project is loaded"),
            ],
        },
    };
    empty_state(frame, area, app, "no result", lines);
}

/// The selected project's snapshot, or its empty state ([`no_result`]) drawn in `area`.
pub fn current_snapshot<'a>(frame: &mut Frame, area: Rect, app: &'a App) -> Option<&'a ProjectSnapshot> {
    let s = app.snapshot();
    if s.is_none() {
        no_result(frame, area, app);
    }
    s
}

/// The selected project's snapshot and case, or the empty state drawn in `area`: no result,
/// or a project without a `[[case]]`.
pub fn current_case<'a>(
    frame: &mut Frame,
    area: Rect,
    app: &'a App,
) -> Option<(&'a ProjectSnapshot, &'a CaseView)> {
    let s = current_snapshot(frame, area, app)?;
    let c = s.cases.get(app.case);
    if c.is_none() {
        empty_state(
            frame,
            area,
            app,
            "no case",
            vec![
                Line::styled(format!("{}: no [[case]] in project.toml", s.project), app.theme.warning()),
                Line::from("add a sea state, a deck PSD or a response spectrum case"),
            ],
        );
    }
    c.map(|c| (s, c))
}

/// The area inside a one-cell border.
pub fn inner(area: Rect) -> Rect {
    Rect {
        x: area.x.saturating_add(1),
        y: area.y.saturating_add(1),
        width: area.width.saturating_sub(2),
        height: area.height.saturating_sub(2),
    }
}

/// A one-line `label value` pair.
pub fn kv(label: &str, value: String, style: Style) -> Line<'static> {
    Line::from(vec![Span::raw(format!("{label:<12}")), Span::styled(value, style)])
}
