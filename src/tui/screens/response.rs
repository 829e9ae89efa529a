//! Response: the selected output's PSD (log–log, drawn from log-transformed data), σ, ν₀⁺,
//! mean, Davenport E[max] ± σ, Vanmarcke, SRSS/CQC/ABS side by side; a table of outputs.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Cell, Chart, Dataset, GraphType, Paragraph, Row, Table, TableState, Wrap};

use crate::project::text::printable;
use crate::response::RsmResult;
use crate::tui::app::App;
use crate::tui::widgets::{block, current_case, kv, log_labels, num, pct, stat};

/// Draws the Response screen.
pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let Some((_, c)) = current_case(frame, area, app) else { return };
    let t = app.theme;
    let table_h = (c.outputs.len() as u16 + 3).min(area.height / 3).max(4);
    let [top, bottom] = Layout::vertical([Constraint::Length(table_h), Constraint::Min(0)]).areas(area);
    let wide = area.width >= 120;
    let mut head = vec!["#", "output", "unit", "σ", "E[max]", "u / s", "O %"];
    let mut widths = vec![
        Constraint::Length(3),
        Constraint::Min(18),
        Constraint::Length(6),
        Constraint::Length(10),
        Constraint::Length(10),
        Constraint::Length(7),
        Constraint::Length(6),
    ];
    if wide {
        head.insert(5, "limit");
        widths.insert(5, Constraint::Length(10));
    }
    // Rows in the ranking's order: limited outputs by utilisation u = E[max]/limit, then the
    // others by their share s of the largest value of their unit.
    let rows = (0..c.outputs.len()).map(|row| {
        let e = c.critical.get(row);
        let r = &c.outputs[c.output_at(row)].report;
        let crit = e.map_or_else(String::new, |e| match (e.utilisation, e.share_of_unit_max) {
            (Some(u), _) => format!("u {u:.2}"),
            (None, Some(s)) => format!("s {s:.2}"),
            _ => "n/a".into(),
        });
        let danger = e.and_then(|e| e.utilisation).is_some_and(|u| u >= 1.0);
        let mut cells = vec![
            Cell::from(e.map_or_else(|| (row + 1).to_string(), |e| e.rank.to_string())),
            Cell::from(printable(&r.name).into_owned()),
            Cell::from(r.unit),
            Cell::from(stat(&r.rms)),
            Cell::from(e.and_then(|e| e.value).map_or_else(|| "n/a".into(), num)),
            Cell::from(Span::styled(crit, if danger { t.error() } else { t.text() })),
            Cell::from(Span::styled(pct(&r.overlap_percent).replace(" %", ""), t.overlap())),
        ];
        if wide {
            cells.insert(5, Cell::from(e.and_then(|e| e.limit).map_or_else(|| "—".into(), num)));
        }
        Row::new(cells)
    });
    let table = Table::new(rows, widths)
        .header(Row::new(head).style(t.header()))
        .block(block(
            app,
            format!(
                "critical outputs · case \"{}\" · u = E[max]/limit, s = share of its unit's largest",
                printable(&c.name)
            ),
        ))
        .row_highlight_style(t.selected());
    let mut state = TableState::default().with_selected(Some(app.output));
    frame.render_stateful_widget(table, top, &mut state);

    let Some(o) = c.outputs.get(c.output_at(app.output)) else { return };
    let r = &o.report;
    let stats_w = if area.width >= 120 { 46 } else { 36 };
    let [stats, chart_area] =
        Layout::horizontal([Constraint::Length(stats_w), Constraint::Min(0)]).areas(bottom);
    let u = r.unit;
    let with_unit =
        |s: &crate::response::Stat| s.value().map_or_else(|| "n/a".into(), |v| format!("{} {u}", num(v)));
    let dav = &r.davenport;
    let pm = match (dav.peak_factor_std.value(), r.rms.value()) {
        (Some(sd), Some(sigma)) => format!(" ± {}", num(sd * sigma)),
        _ => String::new(),
    };
    let max_of = match dav.max_of {
        crate::response::extremes::MaxOf::Y => "max y",
        crate::response::extremes::MaxOf::AbsY => "max |y|",
    };
    let dur = c.duration_h.map_or_else(String::new, |h| format!(" over {h} h"));
    let mut lines = vec![
        Line::styled(printable(&r.name).into_owned(), t.header()),
        kv("σ", with_unit(&r.rms), t.text()),
        kv("mean", with_unit(&r.mean), t.text()),
        kv("ν₀⁺", stat(&r.nu0_hz) + " Hz", t.text()),
        kv("peak factor", stat(&dav.peak_factor), t.text()),
        kv(&format!("E[{max_of}]"), format!("{}{pm}", with_unit(&dav.expected_max)), t.structure()),
        kv("Vanmarcke", with_unit(&o.vanmarcke_max), t.text()),
        kv("  δ", stat(&o.vanmarcke_delta), t.dim()),
        kv("overlap", pct(&r.overlap_percent), t.overlap()),
        Line::styled(format!("Davenport{dur}"), t.dim()),
    ];
    match &r.rsm {
        RsmResult::Value(v) => {
            lines.push(Line::styled("response spectrum", t.header()));
            lines.push(Line::from(format!(
                " SRSS {}  CQC {}  ABS {} {u}",
                num(v.srss),
                num(v.cqc),
                num(v.abs)
            )));
        }
        RsmResult::NotApplicable { .. } => {
            lines.push(Line::styled("SRSS / CQC / ABS: n/a (PSD case)", t.dim()));
        }
    }
    frame.render_widget(
        Paragraph::new(lines).wrap(Wrap { trim: false }).block(block(app, "statistics")),
        stats,
    );

    let Some(psd) = &o.psd else {
        frame.render_widget(
            Paragraph::new(Line::styled("no PSD for this case (response-spectrum method)", t.dim()))
                .block(block(app, "PSD")),
            chart_area,
        );
        return;
    };
    let (x0, x1) = psd.x_range;
    let (y0, y1) = psd.y_range;
    let datasets = vec![
        Dataset::default()
            .name(format!("G [{u}²/Hz]"))
            .marker(t.marker())
            .graph_type(GraphType::Line)
            .style(t.structure())
            .data(&psd.points),
    ];
    let chart = Chart::new(datasets)
        .block(block(app, format!("PSD of {} (one-sided, per Hz; log–log)", printable(&r.name))))
        .x_axis(Axis::default().title("f [Hz]").bounds([x0, x1]).labels(log_labels(x0, x1)))
        .y_axis(Axis::default().title(format!("{u}²/Hz")).bounds([y0, y1]).labels(log_labels(y0, y1)))
        .legend_position(None);
    frame.render_widget(chart, chart_area);
}
