//! Figures 4 and 7: the effective-mass fractions per mode and the mode-shape wireframes.

use super::context::FigureContext;
use crate::plot::build::{axis, lin_range, sig3};
use crate::plot::{
    Annotation, AnnotationKind, Bar, Dash, Figure, FigureKind, Marker, Panel, PlotError, Scale, Series,
    SeriesKind, palette,
};
use crate::project::result::ModesArtefact;
use std::collections::HashMap;

use crate::modal::ImportedModes;
use crate::model::{ElementType, Model};
use crate::response::DIRECTIONS;

/// Figure 4: effective-mass fraction Γ²/M of each mode and direction as grouped bars, and the
/// cumulative sum as a line; translations and rotations in separate panels.
pub fn modal_mass(cx: &FigureContext) -> Result<Figure, PlotError> {
    let basis = &cx.run.artefacts.basis;
    let v = basis.len();
    if v == 0 {
        return Err(PlotError::NotApplicable("no modes".into()));
    }
    let mut panels = Vec::new();
    for (dirs, title) in [(0..3, "translations"), (3..6, "rotations about the base point")] {
        let ds: Vec<usize> = dirs.filter(|&k| basis.total_mass[k] > 0.0).collect();
        if ds.is_empty() {
            continue;
        }
        let width = 0.8 / ds.len() as f64;
        let mut series = Vec::new();
        let mut annotations = Vec::new();
        for (j, &k) in ds.iter().enumerate() {
            let frac: Vec<f64> = (0..v).map(|r| 100.0 * basis.effective_mass_fraction(r, k)).collect();
            let mut cum = 0.0;
            let cumulative: Vec<[f64; 2]> = frac
                .iter()
                .enumerate()
                .map(|(r, p)| {
                    cum += p;
                    [(r + 1) as f64, cum]
                })
                .collect();
            let bars = frac
                .iter()
                .enumerate()
                .map(|(r, p)| {
                    let x0 = (r + 1) as f64 - 0.4 + j as f64 * width;
                    Bar { x0, x1: x0 + width, y0: 0.0, y1: *p }
                })
                .collect();
            series.push(Series {
                label: format!("{} (Σ {:.1} %)", DIRECTIONS[k], cum),
                colour: palette::series(j),
                kind: SeriesKind::Bars { bars, opacity: 0.85 },
            });
            series.push(Series {
                label: format!("{} cumulative", DIRECTIONS[k]),
                colour: palette::series(j),
                kind: SeriesKind::Line { runs: vec![cumulative.clone()], dash: Dash::Dashed, width: 2 },
            });
            series.push(Series {
                label: String::new(),
                colour: palette::series(j),
                kind: SeriesKind::Points { points: cumulative, marker: Marker::Circle, size: 4 },
            });
            annotations.push(
                Annotation::value(
                    AnnotationKind::Note,
                    cum,
                    "%",
                    format!("{}: {v} modes hold {cum:.1} % of the mass", DIRECTIONS[k]),
                )
                .repeated_in_legend(),
            );
        }
        panels.push(Panel {
            title: title.into(),
            x: axis("mode", "", Scale::Linear, 0.4, v as f64 + 0.6),
            y: axis("effective mass fraction", "%", Scale::Linear, 0.0, 105.0),
            series,
            annotations,
            equal_aspect: false,
            colour_bar: None,
        });
    }
    if panels.is_empty() {
        return Err(PlotError::NotApplicable("the model has no mass".into()));
    }
    Ok(cx.figure(FigureKind::ModalMass, "Effective mass fractions per mode", None, panels))
}

/// The view of a wireframe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum View {
    /// Side view: x right, z up.
    Xz,
    /// Front view: y right, z up.
    Yz,
    /// Plan: x right, y up.
    Xy,
    /// Isometric from (+x, +y, +z): screen right (−x + y)/√2, up (−x − y + 2z)/√6.
    Iso,
}

impl View {
    fn project(self, p: [f64; 3]) -> [f64; 2] {
        match self {
            View::Xz => [p[0], p[2]],
            View::Yz => [p[1], p[2]],
            View::Xy => [p[0], p[1]],
            View::Iso => [(p[1] - p[0]) / 2f64.sqrt(), (2.0 * p[2] - p[0] - p[1]) / 6f64.sqrt()],
        }
    }

    fn axes(self) -> (&'static str, &'static str) {
        match self {
            View::Xz => ("x", "z"),
            View::Yz => ("y", "z"),
            View::Xy => ("x", "y"),
            View::Iso => ("isometric horizontal", "isometric vertical"),
        }
    }

    /// Name for titles and file names.
    pub fn name(self) -> &'static str {
        match self {
            View::Xz => "xz",
            View::Yz => "yz",
            View::Xy => "xy",
            View::Iso => "iso",
        }
    }
}

/// The geometry mode shapes are drawn on: node coordinates, the element edges between them,
/// point nodes (point masses, grounded springs), supported nodes, and per mode each node's
/// translations (m, of the mode as the run has it: φᵀMφ = 1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ShapeGeometry {
    pub nodes: Vec<[f64; 3]>,
    /// Pairs of indices into `nodes`, deduplicated.
    pub edges: Vec<(usize, usize)>,
    pub points: Vec<usize>,
    pub supports: Vec<usize>,
    pub shapes: Vec<Vec<[f64; 3]>>,
    /// What is drawn and what is not, in words (imported modes).
    pub notes: Vec<String>,
}

/// The element edges (node pairs, lower index first) and point nodes (point masses, grounded
/// springs) of `model`, in model node indices, each once. Lines and shells along their
/// edges (quadratic ones through their middle nodes), solids along their edges.
pub fn element_edges(model: &Model) -> (Vec<(usize, usize)>, Vec<usize>) {
    let mut edges = Vec::new();
    let mut points = Vec::new();
    for e in &model.elements {
        match e.kind {
            ElementType::B31 | ElementType::B33 | ElementType::T3D2 | ElementType::Spring2 => {
                if e.nodes.len() >= 2 {
                    edges.push((e.nodes[0].min(e.nodes[1]), e.nodes[0].max(e.nodes[1])));
                }
            }
            ElementType::S4 | ElementType::S4R | ElementType::S3 => {
                for i in 0..e.nodes.len() {
                    let (a, b) = (e.nodes[i], e.nodes[(i + 1) % e.nodes.len()]);
                    edges.push((a.min(b), a.max(b)));
                }
            }
            ElementType::Mass | ElementType::Spring1 => points.extend(e.nodes.first().copied()),
            ElementType::C3D4
            | ElementType::C3D6
            | ElementType::C3D8
            | ElementType::C3D8I
            | ElementType::C3D8R
            | ElementType::C3D10
            | ElementType::C3D15
            | ElementType::C3D20
            | ElementType::C3D20R => {
                for [i, j] in crate::element::solid::edges(e.kind) {
                    if let (Some(&a), Some(&b)) = (e.nodes.get(i), e.nodes.get(j)) {
                        edges.push((a.min(b), a.max(b)));
                    }
                }
            }
            // Issue #18 types: quadratic lines and shells drawn through their middle nodes.
            ElementType::B32 | ElementType::B32R | ElementType::SpringA => {
                for w in e.nodes.windows(2) {
                    edges.push((w[0].min(w[1]), w[0].max(w[1])));
                }
            }
            ElementType::S8R | ElementType::S8 | ElementType::S6 => {
                let c = e.nodes.len() / 2; // corners first, then the midside nodes
                for i in 0..c {
                    for (a, b) in [(e.nodes[i], e.nodes[c + i]), (e.nodes[c + i], e.nodes[(i + 1) % c])] {
                        edges.push((a.min(b), a.max(b)));
                    }
                }
            }
        }
    }
    edges.sort_unstable();
    edges.dedup();
    points.sort_unstable();
    points.dedup();
    (edges, points)
}

/// The geometry of imported modes: the nodes of the file's node table at the coordinates
/// the file gives, else at the model's (`model`: the model named beside the file, matched by
/// node id); edges of the model's elements between drawn nodes, else of the file's own
/// connectivity (a `.frd` element block), else none (the nodes are drawn as points). Errors
/// (in words, for the screen): no node table, no coordinates for any node.
pub fn imported_geometry(modes: &ImportedModes, model: Option<&Model>) -> Result<ShapeGeometry, String> {
    let format = &modes.provenance.format;
    let Some(t) = modes.nodes.as_ref().filter(|t| !t.is_empty()) else {
        return Err(format!("no mode shapes to draw: the file ({format}) has no node table"));
    };
    let in_model: HashMap<u64, usize> =
        model.map(|m| m.nodes.iter().enumerate().map(|(i, n)| (n.id.0, i)).collect()).unwrap_or_default();
    // table position -> index of the drawn node
    let mut drawn: Vec<Option<usize>> = vec![None; t.len()];
    let mut nodes = Vec::new();
    let mut table_pos = Vec::new();
    for p in 0..t.len() {
        let xyz = t.xyz[p].or_else(|| model.zip(in_model.get(&t.ids[p])).map(|(m, &i)| m.nodes[i].xyz));
        if let Some(xyz) = xyz {
            drawn[p] = Some(nodes.len());
            nodes.push(xyz);
            table_pos.push(p);
        }
    }
    if nodes.is_empty() {
        return Err(match model {
            None => format!(
                "no geometry: the file ({format}) gives no node coordinates; name the model beside it, \
                 [model] model = \"….inp\", to draw the mode shapes"
            ),
            Some(_) => format!("no geometry: none of the file's {} nodes is in the model", t.len()),
        });
    }
    let mut g = ShapeGeometry::default();
    if let Some(m) = model {
        let at = |i: usize| t.position(m.nodes[i].id.0).and_then(|p| drawn[p]);
        let (edges, points) = element_edges(m);
        g.edges = edges.into_iter().filter_map(|(a, b)| Some((at(a)?, at(b)?))).collect();
        g.points = points.into_iter().filter_map(at).collect();
        g.supports = m.supports.iter().filter_map(|s| at(s.node)).collect();
        g.supports.sort_unstable();
        g.supports.dedup();
    }
    if g.edges.is_empty() {
        g.edges = t.edges.iter().filter_map(|&(a, b)| Some((drawn[a]?, drawn[b]?))).collect();
    }
    for e in &mut g.edges {
        *e = (e.0.min(e.1), e.0.max(e.1));
    }
    g.edges.sort_unstable();
    g.edges.dedup();
    if g.edges.is_empty() {
        g.notes.push(match model {
            None => {
                "nodes only: the file gives no elements (name the model beside it to draw them)".to_string()
            }
            Some(_) => "nodes only: no element of the model joins two nodes of the file".to_string(),
        });
    }
    if nodes.len() < t.len() {
        g.notes.push(format!(
            "{} of the file's {} nodes have no coordinates: not drawn",
            t.len() - nodes.len(),
            t.len()
        ));
    }
    g.shapes = t
        .shapes
        .iter()
        .map(|s| table_pos.iter().map(|&p| [s[6 * p], s[6 * p + 1], s[6 * p + 2]]).collect())
        .collect();
    g.nodes = nodes;
    Ok(g)
}

/// Largest displacement drawn, as a fraction of the model size.
pub const MODE_SHAPE_AMPLITUDE: f64 = 0.1;

/// Figure 7: undeformed (grey, dashed) and deformed wireframe of mode `mode` (0-based) in
/// `view`, the translations scaled so the largest is [`MODE_SHAPE_AMPLITUDE`] of the model size.
pub fn mode_shape(cx: &FigureContext, mode: usize, view: View) -> Result<Figure, PlotError> {
    let a = &cx.run.artefacts;
    // imported modes: the file's node table ([`imported_geometry`])
    let (xyz, u, edges, supports, notes, f_hz) = match &a.modes {
        ModesArtefact::Imported(im) => {
            if mode >= im.len() {
                return Err(PlotError::Invalid(format!(
                    "mode {}: the run has {} mode(s)",
                    mode + 1,
                    im.len()
                )));
            }
            let with = (!a.model.nodes.is_empty()).then_some(&*a.model);
            let g = imported_geometry(im, with).map_err(PlotError::NotApplicable)?;
            let u = g.shapes.get(mode).cloned().unwrap_or_default();
            (g.nodes, u, g.edges, g.supports, g.notes, im.frequency_hz(mode))
        }
        ModesArtefact::Solved(an) => {
            let model = &a.model;
            if mode >= an.modes.len() {
                return Err(PlotError::Invalid(format!(
                    "mode {}: the run has {} mode(s)",
                    mode + 1,
                    an.modes.len()
                )));
            }
            let dof = |n: usize, k: usize| {
                an.topology.free_index(n, crate::model::Dof::ALL[k]).map_or(0.0, |i| an.modes.phi[(i, mode)])
            };
            let u: Vec<[f64; 3]> =
                (0..model.nodes.len()).map(|n| [dof(n, 0), dof(n, 1), dof(n, 2)]).collect();
            let mut edges: Vec<(usize, usize)> = Vec::new();
            for el in &model.elements {
                let k = el.kind.node_count().min(el.nodes.len());
                match k {
                    2 => edges.push((el.nodes[0], el.nodes[1])),
                    3 | 4 => edges.extend((0..k).map(|i| (el.nodes[i], el.nodes[(i + 1) % k]))),
                    _ => {}
                }
            }
            edges.sort_unstable_by_key(|&(a, b)| (a.min(b), a.max(b)));
            edges.dedup_by_key(|&mut (a, b)| (a.min(b), a.max(b)));
            let supports = model.supports.iter().map(|s| s.node).collect();
            (
                model.nodes.iter().map(|n| n.xyz).collect::<Vec<_>>(),
                u,
                edges,
                supports,
                Vec::new(),
                an.frequency_hz(mode),
            )
        }
    };
    let umax = u.iter().map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()).fold(0.0, f64::max);
    let size = extent(&xyz);
    let scale = if umax > 0.0 && size > 0.0 { MODE_SHAPE_AMPLITUDE * size / umax } else { 0.0 };
    let at = |n: usize, s: f64| {
        let p = xyz[n];
        let d = u.get(n).copied().unwrap_or([0.0; 3]);
        view.project([p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]])
    };
    let undeformed: Vec<[[f64; 2]; 2]> = edges.iter().map(|&(a, b)| [at(a, 0.0), at(b, 0.0)]).collect();
    let deformed: Vec<[[f64; 2]; 2]> = edges.iter().map(|&(a, b)| [at(a, scale), at(b, scale)]).collect();
    let mut base: Vec<[f64; 2]> = supports.iter().map(|&n| at(n, 0.0)).collect();
    base.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    base.dedup();
    // without elements (imported modes without connectivity) the nodes are drawn as points
    let (still, moved): (Vec<[f64; 2]>, Vec<[f64; 2]>) = if edges.is_empty() {
        ((0..xyz.len()).map(|n| at(n, 0.0)).collect(), (0..xyz.len()).map(|n| at(n, scale)).collect())
    } else {
        (Vec::new(), Vec::new())
    };
    let all = undeformed.iter().chain(&deformed).flat_map(|s| s.iter()).chain(&still).chain(&moved);
    let (xs, ys): (Vec<f64>, Vec<f64>) = all.map(|p| (p[0], p[1])).unzip();
    let (mut x_lo, mut x_hi) = lin_range(xs.into_iter(), false);
    let (mut y_lo, mut y_hi) = lin_range(ys.into_iter(), false);
    // A line-like model (a mast seen from the side) still gets a readable width.
    let min_span = 0.25 * (x_hi - x_lo).max(y_hi - y_lo).max(1e-9);
    for (lo, hi) in [(&mut x_lo, &mut x_hi), (&mut y_lo, &mut y_hi)] {
        if *hi - *lo < min_span {
            let c = 0.5 * (*hi + *lo);
            *lo = c - 0.5 * min_span;
            *hi = c + 0.5 * min_span;
        }
    }
    let (hx, vy) = view.axes();
    let mut series = vec![
        Series {
            label: "undeformed".into(),
            colour: palette::GREY,
            kind: SeriesKind::Segments { segments: undeformed, dash: Dash::Dashed, width: 1 },
        },
        Series {
            label: format!("mode {} ({} Hz)", mode + 1, sig3(f_hz)),
            colour: palette::BLUE,
            kind: SeriesKind::Segments { segments: deformed, dash: Dash::Solid, width: 2 },
        },
    ];
    if !still.is_empty() {
        series.push(Series {
            label: "undeformed nodes".into(),
            colour: palette::GREY,
            kind: SeriesKind::Points { points: still, marker: Marker::Circle, size: 3 },
        });
        series.push(Series {
            label: format!("mode {} nodes", mode + 1),
            colour: palette::BLUE,
            kind: SeriesKind::Points { points: moved, marker: Marker::Circle, size: 4 },
        });
    }
    if !base.is_empty() {
        series.push(Series {
            label: "supports (base)".into(),
            colour: palette::VERMILLION,
            kind: SeriesKind::Points { points: base, marker: Marker::Cross, size: 6 },
        });
    }
    let mut annotations = vec![
        Annotation::value(AnnotationKind::Note, f_hz, "Hz", format!("f{} = {} Hz", mode + 1, sig3(f_hz)))
            .repeated_in_legend(),
        Annotation::note(
            AnnotationKind::Note,
            format!(
                "translations × {} (largest = {:.0} % of the model size); view {}",
                sig3(scale),
                100.0 * MODE_SHAPE_AMPLITUDE,
                view.name()
            ),
        ),
    ];
    annotations.extend(notes.into_iter().map(|n| Annotation::note(AnnotationKind::Note, n)));
    let panel = Panel {
        title: String::new(),
        x: axis(hx, "m", Scale::Linear, x_lo, x_hi),
        y: axis(vy, "m", Scale::Linear, y_lo, y_hi),
        series,
        annotations,
        equal_aspect: true,
        colour_bar: None,
    };
    Ok(cx.figure(
        FigureKind::ModeShape,
        format!("Mode shape {} ({} Hz)", mode + 1, sig3(f_hz)),
        None,
        vec![panel],
    ))
}

/// The largest extent of the bounding box of `xyz` (m; 0 for no nodes).
fn extent(xyz: &[[f64; 3]]) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in xyz {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
}
