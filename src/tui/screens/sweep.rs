//! Sweep: a heat map of overlap % or the worst expected maximum over a `[[sweep]]` (Hs × Tp,
//! Tp × heading, or a scatter diagram's cells), rows increasing upwards. The design sea state
//! (the case's own values) is marked `*`, the selected cell is highlighted and its value shown
//! beside the map with the axis values and units; the legend maps shade characters to value
//! ranges, so the map reads on 16-colour and monochrome terminals alike. Every value, shade
//! level and cell text comes from the snapshot ([`crate::tui::snapshot::sweep`]).

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use crate::project::text::printable;
use crate::tui::action::Action;
use crate::tui::app::App;
use crate::tui::snapshot::SweepView;
use crate::tui::snapshot::sweep::{AxisView, SWEEP_LEVELS, SweepLayer};
use crate::tui::widgets::{block, current_snapshot, empty_state, num};

/// Shade characters, lowest level first.
pub const GLYPHS: [&str; SWEEP_LEVELS] = ["·", "░", "▒", "▓", "█"];
/// A cell without a result.
pub const MISSING: &str = " ";
/// The design sea state's marker.
pub const DESIGN: &str = "*";

/// Widest and tallest cell drawn (characters, lines).
const CELL_W: u16 = 14;
const CELL_H: u16 = 6;

/// Draws the Sweep screen.
pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let Some(s) = current_snapshot(frame, area, app) else { return };
    let (Some(v), Some(cell)) = (app.sweep_view(), app.sweep_cell()) else {
        empty_state(
            frame,
            area,
            app,
            "Sweep",
            vec![
                Line::styled(format!("no sweep in {}", s.project), app.theme.warning()),
                Line::from("a [[sweep]] in project.toml (hs + tp, tp + heading_deg, or a scatter file)"),
                Line::from("fills this screen: see the one in projects/tutorial-mast/project.toml"),
            ],
        );
        return;
    };
    let Some(layer) = v.layers.get(app.sweep_layer).or_else(|| v.layers.first()) else { return };
    let side_w = if area.width >= 120 { 40 } else { 30 };
    let [map_area, side] = Layout::horizontal([Constraint::Min(0), Constraint::Length(side_w)]).areas(area);
    let several = if s.sweeps.len() > 1 {
        format!(" · sweep {}/{}", app.sweep + 1, s.sweeps.len())
    } else {
        String::new()
    };
    let b = block(app, format!("{}{several}", layer.title()));
    let map_inner = b.inner(map_area);
    frame.render_widget(b, map_area);
    heat_map(frame.buffer_mut(), map_inner, app, v, layer, cell);
    frame.render_widget(
        Paragraph::new(side_lines(app, v, layer, cell))
            .wrap(Wrap { trim: false })
            .block(block(app, format!("sweep \"{}\"", printable(&v.name)))),
        side,
    );
}

/// Draws `text` clipped to `width` columns.
fn put(buf: &mut Buffer, x: u16, y: u16, text: &str, width: u16, style: Style) {
    buf.set_stringn(x, y, text, usize::from(width), style);
}

/// The first of `visible` consecutive indices out of `n` that keeps `at` in view (centred
/// when possible).
fn window(at: usize, visible: usize, n: usize) -> usize {
    at.saturating_sub(visible / 2).min(n.saturating_sub(visible))
}

fn heat_map(buf: &mut Buffer, area: Rect, app: &App, v: &SweepView, layer: &SweepLayer, cell: [usize; 2]) {
    grid_map(buf, area, app, (&v.rows, &v.columns), v.design.index, layer, Some(cell));
}

/// A heat map of `layer` over `rows` (increasing upwards) × `columns`, the `design` cell
/// marked, the `selected` cell highlighted (and kept in view; without one the largest value
/// is kept in view).
pub(crate) fn grid_map(
    buf: &mut Buffer,
    area: Rect,
    app: &App,
    (rows, columns): (&AxisView, &AxisView),
    design: Option<[usize; 2]>,
    layer: &SweepLayer,
    selected: Option<[usize; 2]>,
) {
    let t = app.theme;
    let (n, m) = (rows.values.len(), columns.values.len());
    let cell = selected.or(layer.max_at).unwrap_or([0, 0]);
    let label_w = rows.ticks.iter().map(|s| s.chars().count()).max().unwrap_or(1) as u16 + 1;
    if area.width <= label_w + 1 || area.height < 4 || n == 0 || m == 0 {
        return;
    }
    let (gw, gh) = (area.width - label_w, area.height - 3);
    let cw = (gw / m as u16).clamp(1, CELL_W);
    let ch = (gh / n as u16).clamp(1, CELL_H);
    let (vc, vr) = (usize::from(gw / cw).min(m), usize::from(gh / ch).min(n));
    let (fc, fr) = (window(cell[1], vc, m), window(cell[0], vr, n));
    // The map centred in the space left by the axis labels.
    let (used_w, used_h) = (vc as u16 * cw, vr as u16 * ch);
    let (x0, y0) = (area.x + label_w + (gw - used_w) / 2, area.y + 1 + (gh - used_h) / 2);

    // Vertical axis title, and the values at each row's middle line.
    let scroll = |first: usize, shown: usize, total: usize| {
        if shown < total { format!(" ({}–{} of {total})", first + 1, first + shown) } else { String::new() }
    };
    let title = format!("{} [{}] ↑{}", rows.label, rows.unit, scroll(fr, vr, n));
    put(buf, area.x, y0 - 1, &title, area.width, t.header());
    for r in 0..vr {
        let i = fr + r;
        let y = y0 + (vr - 1 - r) as u16 * ch;
        let style = if design.is_some_and(|d| d[0] == i) { t.design() } else { t.text() };
        let tick = &rows.ticks[i];
        let x = area.x + (label_w - 1).saturating_sub(tick.chars().count() as u16);
        put(buf, x, y + ch / 2, tick, label_w - 1, style);
        for c in 0..vc {
            let j = fc + c;
            let level = layer.level[i][j];
            let glyph = level.map_or(MISSING, |l| GLYPHS[usize::from(l).min(SWEEP_LEVELS - 1)]);
            let mut style = level.map_or(t.dim(), |l| t.heat(l, SWEEP_LEVELS));
            if Some([i, j]) == selected {
                style = style.patch(t.selected());
            }
            let x = x0 + c as u16 * cw;
            let fill = glyph.repeat(usize::from(cw));
            for dy in 0..ch {
                put(buf, x, y + dy, &fill, cw, style);
            }
            // The value in the cell's middle line when it fits with a shade on either side.
            let text = &layer.text[i][j];
            let len = text.chars().count() as u16;
            if cw >= len + 4 {
                put(buf, x + (cw - len) / 2, y + ch / 2, text, len, style);
            }
            if design == Some([i, j]) {
                let ds = if Some([i, j]) == selected { t.selected().patch(t.design()) } else { t.design() };
                put(buf, x, y + ch / 2, DESIGN, 1, ds);
                if cw >= 3 {
                    put(buf, x + cw - 1, y + ch / 2, DESIGN, 1, ds);
                }
            }
        }
    }
    // Horizontal axis: a value under each column where it fits, then the title.
    let ty = y0 + vr as u16 * ch;
    let mut free_from = x0;
    for c in 0..vc {
        let j = fc + c;
        let tick = &columns.ticks[j];
        let len = tick.chars().count() as u16;
        let x = (x0 + c as u16 * cw + cw / 2).saturating_sub(len / 2).max(x0);
        if x < free_from || x + len > area.x + area.width {
            continue;
        }
        let style = if design.is_some_and(|d| d[1] == j) { t.design() } else { t.text() };
        put(buf, x, ty, tick, len, style);
        free_from = x + len + 1;
    }
    let title = format!("{} [{}] →{}", columns.label, columns.unit, scroll(fc, vc, m));
    let len = title.chars().count() as u16;
    let x = (x0 + used_w / 2).saturating_sub(len / 2).max(area.x).min(area.x + area.width - 1);
    put(buf, x, ty + 1, &title, area.x + area.width - x, t.dim());
}

fn side_lines(app: &App, v: &SweepView, layer: &SweepLayer, cell: [usize; 2]) -> Vec<Line<'static>> {
    let t = app.theme;
    let u = &layer.unit;
    let value =
        |c: [usize; 2]| layer.at(c).map_or_else(|| "no result".to_string(), |x| format!("{} {u}", num(x)));
    let at = |i: usize, j: usize| {
        format!(" {} · {}", v.rows.show(v.rows.values[i]), v.columns.show(v.columns.values[j]))
    };
    let [i, j] = cell;
    let mut lines = vec![
        Line::from(vec![Span::styled("over ", t.header()), Span::raw(format!("\"{}\"", v.case))]),
        Line::styled("selected", t.header()),
        Line::from(at(i, j)),
        Line::from(vec![
            Span::raw(format!(" {:<8}", layer.name.split(' ').next().unwrap_or(""))),
            Span::styled(value(cell), t.overlap()),
        ]),
    ];
    if let Some(p) = v.probability.as_ref().and_then(|p| p.get(i)).and_then(|r| r.get(j)) {
        lines.push(Line::from(format!(" probability {p:.4}")));
    }
    lines.push(Line::from(vec![
        Span::styled("design sea state ", t.header()),
        Span::styled(DESIGN, t.design()),
    ]));
    let d = v.design;
    lines.push(Line::from(format!(" {} · {}", v.rows.show(d.row_value), v.columns.show(d.column_value))));
    lines.push(match d.index {
        Some(c) => Line::from(format!(" {}", value(c))),
        None => Line::styled(" off the grid (not run here)", t.dim()),
    });
    if let (Some(c), Some((_, hi))) = (layer.max_at, layer.range) {
        lines.push(Line::from(vec![
            Span::styled("largest ", t.header()),
            Span::raw(format!("{} {u}", num(hi))),
        ]));
        lines.push(Line::from(at(c[0], c[1])));
    }
    lines.push(Line::styled(format!("legend [{u}]"), t.header()));
    if layer.range.is_some() {
        for k in (0..SWEEP_LEVELS).rev() {
            lines.push(Line::from(vec![
                Span::raw(" "),
                Span::styled(GLYPHS[k].repeat(2), t.heat(k as u8, SWEEP_LEVELS)),
                Span::raw(format!(" {} – {}", num(layer.bounds[k]), num(layer.bounds[k + 1]))),
            ]));
        }
    }
    if layer.level.iter().flatten().any(Option::is_none) {
        lines.push(Line::styled(" (blank) no result", t.dim()));
    }
    let warn = if v.warnings.is_empty() {
        String::new()
    } else {
        format!(", {} warning(s) in Log", v.warnings.len())
    };
    lines.push(Line::styled(format!("{} sea states{warn}", v.points), t.dim()));
    let k = &app.keymap;
    lines.push(Line::styled(
        format!(
            "{} metric {}/{} · {} sweep",
            k.keys_of(Action::SweepMetric),
            app.sweep_layer + 1,
            v.layers.len(),
            k.keys_of(Action::NextSweep),
        ),
        t.dim(),
    ));
    lines.push(Line::styled(format!("h j k l cell · {} design", k.keys_of(Action::ResetView)), t.dim()));
    lines
}
