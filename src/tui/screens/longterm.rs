//! Long-term: one `[[long_term]]` set. On top its outputs, the fatigue outputs first in
//! ranking order (utilisation DFF × damage, ≥ 1 in the error colour), each with its return
//! values; below, the selected output's long-term exceedance probability per peak on a log
//! axis with each return level marked (a vertical line at the value, a horizontal one at its
//! probability), and its fatigue damage per scatter cell as a heat map over Hs × Tp (summed
//! over the headings or at one heading, `h`/`l`) with the legend and the damage per heading as
//! bars. Every number comes from the snapshot ([`crate::tui::snapshot::longterm`]).

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Cell, Chart, Dataset, GraphType, Paragraph, Row, Table, TableState, Wrap};

use super::sweep::{GLYPHS, grid_map};
use crate::plot::build::short;
use crate::plot::longterm::period_label;
use crate::project::text::printable;
use crate::tui::action::Action;
use crate::tui::app::App;
use crate::tui::snapshot::longterm::{LongTermOutput, LongTermView};
use crate::tui::snapshot::sweep::SWEEP_LEVELS;
use crate::tui::widgets::{block, current_snapshot, empty_state, lin_labels, log_labels, num};

/// Widest bar of the damage per heading (characters).
const BAR_W: usize = 10;

/// Draws the Long-term screen.
pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let Some(s) = current_snapshot(frame, area, app) else { return };
    let Some(v) = app.long_term_view() else {
        empty_state(
            frame,
            area,
            app,
            "Long-term",
            vec![
                Line::styled(format!("no long-term set in {}", printable(&s.project)), app.theme.warning()),
                Line::from("a [[long_term]] in project.toml (a sea case over a scatter diagram)"),
                Line::from("fills this screen: see the one in projects/b570-crane/project.toml"),
            ],
        );
        return;
    };
    let table_h = (v.order.len() as u16 + 3).min(area.height / 3).max(5);
    let [top, bottom] = Layout::vertical([Constraint::Length(table_h), Constraint::Min(0)]).areas(area);
    let several = if s.long_terms.len() > 1 {
        format!(" · set {}/{}", app.long_term + 1, s.long_terms.len())
    } else {
        String::new()
    };
    table(frame, top, app, v, &several);
    let Some(o) = v.output_at(app.long_term_row) else { return };
    let side_w = if area.width >= 120 { 62 } else { 38 };
    let [chart_area, side] =
        Layout::horizontal([Constraint::Min(0), Constraint::Length(side_w)]).areas(bottom);
    chart(frame, chart_area, app, o);
    fatigue(frame, side, app, v, o);
}

fn table(frame: &mut Frame, area: Rect, app: &App, v: &LongTermView, several: &str) {
    let t = app.theme;
    let wide = area.width >= 120;
    let periods: Vec<f64> = v.return_periods.iter().copied().take(if wide { 3 } else { 2 }).collect();
    let mut head: Vec<String> = vec!["#".into(), "output".into(), "unit".into()];
    let mut widths = vec![Constraint::Length(3), Constraint::Min(16), Constraint::Length(5)];
    for p in &periods {
        head.push(period_label(*p).replace("-year", " y"));
        widths.push(Constraint::Length(10));
    }
    if wide {
        head.extend(["damage".into(), "DFF".into()]);
        widths.extend([Constraint::Length(10), Constraint::Length(5)]);
    }
    head.extend(["DFF·D".into(), "life y".into()]);
    widths.extend([Constraint::Length(9), Constraint::Length(9)]);
    let rows = v.order.iter().filter_map(|&i| v.outputs.get(i)).map(|o| {
        let f = o.fatigue.as_ref();
        let mut cells = vec![
            Cell::from(f.map_or_else(|| "—".into(), |f| f.rank.to_string())),
            Cell::from(printable(&o.name).into_owned()),
            Cell::from(o.unit.clone()),
        ];
        for p in &periods {
            let value = o.return_values.iter().find(|r| r.0 == *p).map_or_else(|| "—".into(), |r| num(r.1));
            cells.push(Cell::from(value));
        }
        if wide {
            cells.push(Cell::from(f.map_or_else(|| "—".into(), |f| num(f.damage))));
            cells.push(Cell::from(f.map_or_else(|| "—".into(), |f| num(f.design_fatigue_factor))));
        }
        let style = if f.is_some_and(|f| f.fails) { t.error() } else { t.text() };
        cells.push(Cell::from(Span::styled(f.map_or_else(|| "—".into(), |f| num(f.utilisation)), style)));
        cells.push(Cell::from(f.and_then(|f| f.life_years).map_or_else(|| "—".into(), num)));
        Row::new(cells)
    });
    let title = format!(
        "long-term \"{}\" · case \"{}\" · {} cells · {} y at sea{several}",
        printable(&v.name),
        printable(&v.case),
        v.cells,
        short(v.exposure_years)
    );
    let table = Table::new(rows, widths)
        .header(Row::new(head).style(t.header()))
        .block(block(app, title))
        .row_highlight_style(t.selected());
    let mut state = TableState::default().with_selected(Some(app.long_term_row));
    frame.render_stateful_widget(table, area, &mut state);
}

fn chart(frame: &mut Frame, area: Rect, app: &App, o: &LongTermOutput) {
    let t = app.theme;
    if o.log_points.is_empty() {
        frame.render_widget(
            Paragraph::new(Line::styled("no exceedance curve for this output", t.dim()))
                .block(block(app, "exceedance")),
            area,
        );
        return;
    }
    let (x0, x1) = o.x_bounds;
    let (y0, y1) = o.y_bounds;
    let mut datasets = vec![
        Dataset::default()
            .name("P(peak > x)")
            .marker(t.marker())
            .graph_type(GraphType::Line)
            .style(t.structure())
            .data(&o.log_points),
    ];
    for (l, m) in o.curve.levels.iter().zip(&o.markers) {
        datasets.push(
            Dataset::default()
                .name(format!("{} {}", period_label(l.return_period_years), num(l.value)))
                .marker(t.marker())
                .graph_type(GraphType::Line)
                .style(t.excitation())
                .data(m),
        );
    }
    let u = &o.unit;
    let chart = Chart::new(datasets)
        .block(block(app, format!("exceedance per peak · {}", printable(&o.name))))
        .x_axis(Axis::default().title(format!("x [{u}]")).bounds([x0, x1]).labels(lin_labels(x0, x1)))
        .y_axis(Axis::default().title("P").bounds([y0, y1]).labels(log_labels(y0, y1)));
    frame.render_widget(chart, area);
}

fn fatigue(frame: &mut Frame, area: Rect, app: &App, v: &LongTermView, o: &LongTermOutput) {
    let t = app.theme;
    let k = &app.keymap;
    let keys = Line::styled(
        format!(
            "{} {} heading · j k output · {} set",
            k.keys_of(Action::Left).split(' ').next().unwrap_or("h"),
            k.keys_of(Action::Right).split(' ').next().unwrap_or("l"),
            k.keys_of(Action::NextSweep)
        ),
        t.dim(),
    );
    let Some(d) = &o.damage else {
        let mut lines = vec![
            Line::styled(format!("no fatigue request for {}", printable(&o.name)), t.warning()),
            Line::from("[[long_term.fatigue]] output = \"…\" on a stress output adds one"),
            Line::styled("return values", t.header()),
        ];
        for (p, x) in &o.return_values {
            lines.push(Line::from(format!(" {:<10} {} {}", period_label(*p), num(*x), o.unit)));
        }
        lines.push(keys);
        frame.render_widget(
            Paragraph::new(lines).wrap(Wrap { trim: false }).block(block(app, "fatigue")),
            area,
        );
        return;
    };
    let heading = app.long_term_heading();
    let layer = d.layer(heading);
    let at = match heading.and_then(|h| v.headings_deg.get(h)) {
        Some(h) => format!("heading {}°", short(*h)),
        None => "all headings".into(),
    };
    let b = block(app, format!("damage per cell · {at}"));
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let mut lines = Vec::new();
    if let Some((lo, hi)) = layer.range {
        let mut spans = vec![Span::raw("legend ")];
        for l in 0..SWEEP_LEVELS {
            spans.push(Span::styled(GLYPHS[l], t.heat(l as u8, SWEEP_LEVELS)));
        }
        spans.push(Span::raw(format!(" {} … {}", num(lo), num(hi))));
        lines.push(Line::from(spans));
    }
    let top = d.heading_totals.iter().copied().fold(0.0, f64::max);
    let mark = |on: bool| if on { "▸" } else { " " };
    lines.push(Line::from(vec![
        Span::styled(
            format!("{}all  ", mark(heading.is_none())),
            if heading.is_none() { t.selected() } else { t.text() },
        ),
        Span::raw(format!(" {:<w$} {}", "", num(d.total), w = BAR_W)),
    ]));
    for (h, (deg, dmg)) in v.headings_deg.iter().zip(&d.heading_totals).enumerate() {
        let n = if top > 0.0 { ((dmg / top) * BAR_W as f64).round() as usize } else { 0 };
        let on = heading == Some(h);
        lines.push(Line::from(vec![
            Span::styled(
                format!("{}{:>4}°", mark(on), short(*deg)),
                if on { t.selected() } else { t.text() },
            ),
            Span::styled(format!(" {:<w$}", "█".repeat(n), w = BAR_W), t.structure()),
            Span::raw(format!(" {}", num(*dmg))),
        ]));
    }
    if let Some(f) = &o.fatigue {
        let life = f.life_years.map_or_else(|| "—".into(), |y| format!("{} y", num(y)));
        let style = if f.fails { t.error() } else { t.text() };
        lines.push(Line::from(vec![
            Span::styled(format!("DFF·D {}", num(f.utilisation)), style),
            Span::raw(format!(" · {life} · {}", d.grid.method)),
        ]));
    }
    lines.push(keys);
    let list_h = (lines.len() as u16).min(inner.height.saturating_sub(4));
    let [map, list] = Layout::vertical([Constraint::Min(0), Constraint::Length(list_h)]).areas(inner);
    grid_map(frame.buffer_mut(), map, app, (&d.rows, &d.columns), None, layer, None);
    frame.render_widget(Paragraph::new(lines), list);
}
