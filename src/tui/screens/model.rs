//! Model: counts, masses, supports, quality warnings, and a wireframe (Canvas) that animates
//! the selected mode shape; rotate, tilt and zoom with keys.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Line as CLine, Points};
use ratatui::widgets::{Paragraph, Wrap};

use crate::project::text::printable;
use crate::tui::app::{App, ViewState};
use crate::tui::snapshot::{ModelView, Wireframe};
use crate::tui::theme::ColorMode;
use crate::tui::widgets::{block, current_snapshot, num};

/// Screen coordinates (right, up) of a point for the view angles.
fn project(p: [f64; 3], c: [f64; 3], v: &ViewState) -> (f64, f64) {
    let (sy, cy) = v.yaw_deg.to_radians().sin_cos();
    let (st, ct) = v.tilt_deg.to_radians().sin_cos();
    let (x, y, z) = (p[0] - c[0], p[1] - c[1], p[2] - c[2]);
    // Turn about z by the yaw, then look along the rotated −y axis from an elevation.
    let xr = x * cy - y * sy;
    let yr = x * sy + y * cy;
    (xr, z * ct + yr * st)
}

fn color(app: &App, full: Color, sixteen: Color) -> Color {
    match app.theme.mode {
        ColorMode::Full => full,
        ColorMode::Sixteen => sixteen,
        ColorMode::Mono => Color::Reset,
    }
}

fn wire_canvas(frame: &mut Frame, area: Rect, app: &App, w: &Wireframe, mode: usize, title: String) {
    let v = app.view;
    let scale = 0.12 * w.size * v.phase.sin();
    let shape = w.shapes.get(mode);
    let deformed: Vec<[f64; 3]> = w
        .nodes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let u = shape.and_then(|s| s.get(i)).copied().unwrap_or([0.0; 3]);
            [p[0] + scale * u[0], p[1] + scale * u[1], p[2] + scale * u[2]]
        })
        .collect();
    let half = 0.6 * w.size / v.zoom;
    // Terminal cells are about twice as high as wide: widen x to keep the model's proportions.
    let inner_w = f64::from(area.width.saturating_sub(2)).max(1.0);
    let inner_h = f64::from(area.height.saturating_sub(2)).max(1.0) * 2.0;
    let aspect = inner_w / inner_h;
    let (hx, hy) = if aspect >= 1.0 { (half * aspect, half) } else { (half, half / aspect) };
    let undeformed = color(app, Color::Rgb(90, 90, 90), Color::DarkGray);
    let live = color(app, Color::Rgb(250, 170, 60), Color::Yellow);
    let mass = color(app, Color::Rgb(255, 80, 200), Color::LightMagenta);
    let c = w.center;
    let canvas = Canvas::default()
        .block(block(app, title))
        .marker(app.theme.marker())
        .x_bounds([-hx, hx])
        .y_bounds([-hy, hy])
        .paint(|ctx| {
            if shape.is_some() && app.theme.mode != ColorMode::Mono {
                for &(a, b) in &w.edges {
                    let (x1, y1) = project(w.nodes[a], c, &v);
                    let (x2, y2) = project(w.nodes[b], c, &v);
                    ctx.draw(&CLine { x1, y1, x2, y2, color: undeformed });
                }
                ctx.layer();
            }
            for &(a, b) in &w.edges {
                let (x1, y1) = project(deformed[a], c, &v);
                let (x2, y2) = project(deformed[b], c, &v);
                ctx.draw(&CLine { x1, y1, x2, y2, color: live });
            }
            if w.edges.is_empty() {
                paint_nodes(
                    ctx,
                    w,
                    &deformed,
                    &v,
                    (shape.is_some() && app.theme.mode != ColorMode::Mono).then_some(undeformed),
                    live,
                );
            }
            let pts: Vec<(f64, f64)> = w.points.iter().map(|&i| project(deformed[i], c, &v)).collect();
            ctx.draw(&Points { coords: &pts, color: mass });
        });
    frame.render_widget(canvas, area);
}

/// A wireframe without edges (imported modes without elements): every node as a point, at
/// rest in `still` (if given) and moving in `live`.
fn paint_nodes(
    ctx: &mut ratatui::widgets::canvas::Context,
    w: &Wireframe,
    deformed: &[[f64; 3]],
    v: &ViewState,
    still: Option<Color>,
    live: Color,
) {
    if let Some(colour) = still {
        let rest: Vec<(f64, f64)> = w.nodes.iter().map(|&p| project(p, w.center, v)).collect();
        ctx.draw(&Points { coords: &rest, color: colour });
        ctx.layer();
    }
    let moving: Vec<(f64, f64)> = deformed.iter().map(|&p| project(p, w.center, v)).collect();
    ctx.draw(&Points { coords: &moving, color: live });
}

/// The wireframe's area for imported modes: why nothing is drawn (no coordinates), or the
/// canvas with what is drawn and what is not in a line below it.
fn imported_canvas(frame: &mut Frame, area: Rect, app: &App, w: &Wireframe, mode: usize, title: String) {
    let t = app.theme;
    if w.nodes.is_empty() {
        let lines: Vec<Line> =
            w.notes.iter().map(|n| Line::styled(printable(n).into_owned(), t.warning())).collect();
        frame.render_widget(
            Paragraph::new(lines).wrap(Wrap { trim: false }).block(block(app, "mode shapes")),
            area,
        );
        return;
    }
    let width = usize::from(area.width).max(1);
    let lines: usize = w.notes.iter().map(|n| n.chars().count().div_ceil(width)).sum();
    let h = u16::try_from(lines).unwrap_or(u16::MAX).min(area.height / 4);
    let [canvas, notes] = Layout::vertical([Constraint::Min(0), Constraint::Length(h)]).areas(area);
    wire_canvas(frame, canvas, app, w, mode, title);
    let lines: Vec<Line> = w.notes.iter().map(|n| Line::styled(printable(n).into_owned(), t.dim())).collect();
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), notes);
}

fn facts(m: &ModelView) -> Vec<Line<'static>> {
    // The file name only: the project is in the status line.
    let file = std::path::Path::new(&m.file)
        .file_name()
        .map_or_else(|| m.file.clone(), |f| f.to_string_lossy().into_owned());
    let mut v = vec![Line::from(format!("file       {}", printable(&file)))];
    if let Some(f) = &m.modes_from {
        // imported modes: the file above is the result file; where its modes came from
        v.push(Line::from(format!("modes      imported, {}", printable(&f.format))));
        v.push(Line::from(format!("  code     {}", printable(f.code.as_deref().unwrap_or("not stated")))));
        v.push(Line::from(format!("  date     {}", printable(f.date.as_deref().unwrap_or("not stated")))));
        v.push(Line::from(format!(
            "  Γ from   {}",
            if f.participation == "model_mass" { "the model's mass" } else { "the file" }
        )));
    }
    v.extend([
        Line::from(format!("nodes      {}  · free DOFs {}", m.nodes, m.free_dofs)),
        Line::from(format!("elements   {}", m.elements.iter().map(|(_, n)| n).sum::<usize>())),
    ]);
    for (k, n) in &m.elements {
        v.push(Line::from(format!("  {k:<9}{n}")));
    }
    v.push(Line::from(format!("supports   {} nodes, {} DOFs fixed", m.supported_nodes, m.fixed_dofs)));
    let mass = m.total_mass.map(num);
    v.push(Line::from(format!("mass x y z {} {} {} kg", mass[0], mass[1], mass[2])));
    v.push(Line::from(format!("  rx {}  ry {} kg·m²", mass[3], mass[4])));
    v.push(Line::from(format!("  rz {} kg·m²", mass[5])));
    // Millimetres are enough for a position; round-off below that would read as -1.388e-17.
    let mm = |x: f64| {
        let r = (x * 1000.0).round() / 1000.0;
        if r == 0.0 { "0".to_string() } else { format!("{r}") }
    };
    let p = m.reference_point_m;
    v.push(Line::from(format!("base point ({}, {}, {}) m", mm(p[0]), mm(p[1]), mm(p[2]))));
    if let Some(s) = &m.static_state {
        // the static state the modes are taken about (issue #19)
        v.push(Line::from(format!("preload    {}", printable(&s.load_case))));
        let node =
            s.max_displacement_node.map_or_else(|| "no node moves".to_string(), |n| format!("node {n}"));
        v.push(Line::from(format!("  max |u|  {} m, {node}", num(s.max_displacement_m))));
        // the components across the load are rounding (≈ 1e-12 of it): shown as 0
        let scale = s.reaction_force_sum_n.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let r = s.reaction_force_sum_n.map(|v| num(if v.abs() <= 1e-9 * scale { 0.0 } else { v }));
        v.push(Line::from(format!("  ΣR x y z {} {} {} N", r[0], r[1], r[2])));
    }
    v
}

/// Draws the Model screen.
pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let Some(s) = current_snapshot(frame, area, app) else { return };
    let t = app.theme;
    let left_w = if area.width >= 120 { 48 } else { 36 };
    let [left, right] = Layout::horizontal([Constraint::Length(left_w), Constraint::Min(0)]).areas(area);
    // Wrapped lines of the warnings (at most a third of the column).
    let width = usize::from(left_w.saturating_sub(2)).max(1);
    let lines: usize = s.model.warnings.iter().map(|w| w.chars().count().div_ceil(width).max(1)).sum();
    let warn_h = (lines.max(1) as u16 + 2).min(left.height / 3).max(3);
    let [info, warn] = Layout::vertical([Constraint::Min(0), Constraint::Length(warn_h)]).areas(left);
    frame.render_widget(
        Paragraph::new(facts(&s.model)).wrap(Wrap { trim: false }).block(block(app, "Model")),
        info,
    );
    let warn_lines: Vec<Line> = if s.model.warnings.is_empty() {
        vec![Line::styled("no model warnings", t.ok())]
    } else {
        s.model.warnings.iter().map(|w| Line::styled(printable(w).into_owned(), t.warning())).collect()
    };
    frame.render_widget(
        Paragraph::new(warn_lines).wrap(Wrap { trim: false }).block(block(app, "quality checks")),
        warn,
    );
    let mode = app.mode();
    let title = match s.modes.get(mode) {
        Some(m) => format!(
            "mode {} · {:.3} Hz{} · yaw {:.0}° tilt {:.0}° zoom {:.2}",
            m.number,
            m.f_hz,
            if app.view.animate { "" } else { " (paused)" },
            app.view.yaw_deg,
            app.view.tilt_deg,
            app.view.zoom
        ),
        None => "wireframe".into(),
    };
    let [canvas, hint] = Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(right);
    if s.model.modes_from.is_some() {
        imported_canvas(frame, canvas, app, &s.model.wire, mode, title);
    } else {
        wire_canvas(frame, canvas, app, &s.model.wire, mode, title);
    }
    frame.render_widget(
        Paragraph::new(Span::styled(
            "j/k mode  space animate  a/d rotate  w/s tilt  +/- zoom  0 reset  m markers",
            t.dim(),
        )),
        hint,
    );
}
