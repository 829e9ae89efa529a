//! Drawing: tabs on top, the screen, the edit bar and the status line at the bottom, the
//! help overlay, and the "terminal too small" notice. Reads the [`App`] (and the snapshots
//! it holds) only; nothing here computes results.

use ratatui::Frame;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Row, Table, Tabs};

use super::app::{App, Field, RunState, Screen};
use super::screens;
use super::widgets::{block, centered_message, spinner};
use crate::project::text::printable;

/// The smallest terminal the workbench draws on.
pub const MIN_WIDTH: u16 = 80;
/// The smallest terminal height.
pub const MIN_HEIGHT: u16 = 24;

/// Draws the whole workbench. Whatever the screens drew, no control character reaches the
/// terminal ([`scrub`]).
pub fn draw(frame: &mut Frame, app: &App) {
    draw_screens(frame, app);
    scrub(frame.buffer_mut());
}

/// Removes from every cell of `buf` the characters that must not reach a terminal
/// ([`crate::project::text::is_unsafe`]: escape sequences in a case name would otherwise be
/// sent as they are — ratatui gives a control character zero width and appends it to the
/// cell before). A cell left empty shows U+FFFD. The screens draw user strings through
/// [`crate::project::text::printable`] where they can (visible stand-ins such as `␛`); this
/// pass is the guarantee for all the others.
pub fn scrub(buf: &mut ratatui::buffer::Buffer) {
    use crate::project::text::is_unsafe;
    for cell in &mut buf.content {
        let symbol = cell.symbol();
        if symbol.chars().any(is_unsafe) {
            let clean: String = symbol.chars().filter(|&c| !is_unsafe(c)).collect();
            cell.set_symbol(if clean.is_empty() { "\u{fffd}" } else { &clean });
        }
    }
}

fn draw_screens(frame: &mut Frame, app: &App) {
    let area = frame.area();
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        too_small(frame, area, app);
        return;
    }
    let [tabs, body, edit, status] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    draw_tabs(frame, tabs, app);
    match app.screen {
        Screen::Projects => screens::projects::draw(frame, body, app),
        Screen::Model => screens::model::draw(frame, body, app),
        Screen::Modes => screens::modes::draw(frame, body, app),
        Screen::Spectra => screens::spectra::draw(frame, body, app),
        Screen::Response => screens::response::draw(frame, body, app),
        Screen::Sweep => screens::sweep::draw(frame, body, app),
        Screen::LongTerm => screens::longterm::draw(frame, body, app),
        Screen::Log => screens::log::draw(frame, body, app),
    }
    draw_edit_bar(frame, edit, app);
    draw_status(frame, status, app);
    if app.help {
        draw_help(frame, area, app);
    }
}

fn too_small(frame: &mut Frame, area: Rect, app: &App) {
    let t = app.theme;
    centered_message(
        frame,
        area,
        vec![
            Line::styled("terminal too small", t.error()),
            Line::from(format!("{}×{} here, {MIN_WIDTH}×{MIN_HEIGHT} needed", area.width, area.height)),
            Line::from("enlarge the window, or q to quit"),
        ],
    );
}

fn draw_tabs(frame: &mut Frame, area: Rect, app: &App) {
    let titles: Vec<Line> =
        Screen::ALL.iter().enumerate().map(|(i, s)| Line::from(format!("{} {}", i + 1, s.title()))).collect();
    let selected = Screen::ALL.iter().position(|s| *s == app.screen).unwrap_or(0);
    let tabs = Tabs::new(titles)
        .select(selected)
        .style(app.theme.text())
        .highlight_style(app.theme.selected())
        .divider("│")
        .padding("", "");
    let [left, right] = Layout::horizontal([Constraint::Min(0), Constraint::Length(7)]).areas(area);
    frame.render_widget(tabs, left);
    frame.render_widget(Paragraph::new(Span::styled("? help", app.theme.dim())).right_aligned(), right);
}

fn draw_edit_bar(frame: &mut Frame, area: Rect, app: &App) {
    let t = app.theme;
    let mut spans = vec![Span::styled("edit ", t.header())];
    for f in Field::ALL {
        let value = app.field_value(f).map_or_else(|| "—".to_string(), |v| f.show(v));
        let text = format!(" {} {value} ", f.label());
        let style = if f == app.field { t.selected() } else { t.text() };
        spans.push(Span::styled(text, style));
    }
    spans.push(Span::styled(
        format!(
            "  {}/{} field  {}/{} change  {} undo",
            app.keymap.keys_of(super::action::Action::NextField),
            app.keymap.keys_of(super::action::Action::PrevField),
            app.keymap.keys_of(super::action::Action::Increase),
            app.keymap.keys_of(super::action::Action::Decrease),
            app.keymap.keys_of(super::action::Action::Undo)
        ),
        t.dim(),
    ));
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn draw_status(frame: &mut Frame, area: Rect, app: &App) {
    let t = app.theme;
    let mut spans = Vec::new();
    match app.project() {
        None => spans.push(Span::styled("no project", t.warning())),
        Some(p) => {
            spans.push(Span::styled(format!(" {} ", printable(&p.name)), t.header()));
            let (text, style) = match &p.state {
                RunState::NotRun => ("not run".to_string(), t.dim()),
                RunState::Computing { stage } => (format!("{} {stage}", spinner(app)), t.warning()),
                RunState::UpToDate => ("up to date".to_string(), t.ok()),
                RunState::Stale => ("stale".to_string(), t.warning()),
                RunState::Error(e) => {
                    (format!("error: {}", printable(e.lines().next().unwrap_or(""))), t.error())
                }
            };
            spans.push(Span::styled(text, style));
            if let Some(s) = app.snapshot() {
                if let Some(c) = s.cases.get(app.case) {
                    spans.push(Span::styled(
                        format!("  case {}/{} {}", app.case + 1, s.cases.len(), printable(&c.name)),
                        t.text(),
                    ));
                }
            }
        }
    }
    if !app.status.is_empty() {
        spans.push(Span::styled(format!("  │ {}", app.status), t.text()));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn draw_help(frame: &mut Frame, area: Rect, app: &App) {
    // Two columns of `keys  help`; help texts are at most 29 characters so that both fit
    // at 80 columns.
    let lines = app.keymap.help_lines();
    let per_col = lines.len().div_ceil(2);
    let height = (per_col as u16 + 2).min(area.height);
    let width = if area.width >= 120 { 110 } else { area.width };
    let [v] = Layout::vertical([Constraint::Length(height)]).flex(Flex::Center).areas(area);
    let [r] = Layout::horizontal([Constraint::Length(width)]).flex(Flex::Center).areas(v);
    frame.render_widget(Clear, r);
    let b = block(app, "keys · any key closes · keys.toml changes them");
    let inner = b.inner(r);
    frame.render_widget(b, r);
    let cols = Layout::horizontal([Constraint::Ratio(1, 2), Constraint::Ratio(1, 2)]).split(inner);
    let key_w = if area.width >= 120 { 14 } else { 9 };
    for (c, chunk) in cols.iter().zip(lines.chunks(per_col.max(1))) {
        let rows = chunk
            .iter()
            .map(|(k, h)| Row::new(vec![Span::styled(k.clone(), app.theme.header()), Span::raw(*h)]));
        let table = Table::new(rows, [Constraint::Length(key_w), Constraint::Min(10)]).column_spacing(1);
        frame.render_widget(table, *c);
    }
}
