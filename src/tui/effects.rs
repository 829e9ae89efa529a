//! Carrying out the update function's effects: keyboard edits written to project.toml
//! (through `project::edit`, comments and layout kept) and PNG export of the current chart or
//! of all report figures (through `report` and `export`).

use std::path::{Path, PathBuf};

use super::app::{EditRequest, Field, Screen};
use super::snapshot::{ExportSource, SweepView};
use crate::export::{self, RenderOptions};
use crate::plot::build::slug;
use crate::plot::sweep::sweep_map;
use crate::plot::{PlotError, Scale};
use crate::project::edit::{self, CaseField, DampingEdit};
use crate::report::{self, FigureContext, View};
use crate::response::damping::Damping;

/// Six significant digits: enough for any damping ratio, and no `0.020000000000000004`
/// in the user's file after a scale-and-undo.
fn round6(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = 10f64.powi(5 - v.abs().log10().floor() as i32);
    (v * e).round() / e
}

/// The damping edit that takes the representative ratio from `from` to `to` for the damping
/// the file holds now: a fit's ratios and Rayleigh a, b scale by to/from (ξ is linear in
/// them); a constant ratio becomes `to`. Per-mode ratios are not edited from the keyboard.
pub fn damping_edit(current: &Damping, from: f64, to: f64) -> Result<DampingEdit, String> {
    let k = to / from;
    match current {
        Damping::RayleighFit { f1_hz, xi1, f2_hz, xi2 } => Ok(DampingEdit::RayleighFit {
            f1_hz: *f1_hz,
            xi1: round6(xi1 * k),
            f2_hz: *f2_hz,
            xi2: round6(xi2 * k),
        }),
        Damping::Rayleigh { a, b } => Ok(DampingEdit::Rayleigh { a: round6(a * k), b: round6(b * k) }),
        Damping::Constant(_) => Ok(DampingEdit::Constant(round6(to))),
        Damping::PerMode(_) => {
            Err("per-mode damping is not edited from the keyboard: edit project.toml".into())
        }
    }
}

/// Writes one keyboard edit to `<dir>/project.toml`; returns the status-line text.
pub fn apply_edit(req: &EditRequest) -> Result<String, String> {
    let dir = &req.dir;
    let file = dir.join("project.toml");
    let what = if req.undo { "undo" } else { "wrote" };
    match (req.field, &req.case) {
        (Field::Damping, _) => {
            let project = crate::project::load(dir).map_err(|e| e.to_string())?;
            let d = damping_edit(&project.damping, req.from, req.to)?;
            edit::set_damping(dir, &d).map_err(|e| e.to_string())?;
        }
        (field, Some(case)) => {
            let f = match field {
                Field::Hs => CaseField::Hs(req.to),
                Field::Tp => CaseField::Tp(req.to),
                Field::Gamma => CaseField::Gamma(Some(req.to)),
                Field::Heading => CaseField::HeadingDeg(req.to),
                Field::Speed => CaseField::SpeedKn(req.to),
                Field::Duration => CaseField::DurationH(req.to),
                Field::Damping => unreachable!("matched above"),
            };
            edit::set_case(dir, case, &[f]).map_err(|e| e.to_string())?;
        }
        (field, None) => return Err(format!("{}: no case selected", field.label())),
    }
    Ok(format!(
        "{what} {}: {} {} → {}",
        file.display(),
        req.field.label(),
        req.field.show(req.from),
        req.field.show(req.to)
    ))
}

/// Size of exported figures (pixels, at 150 dpi), as `deckspec export` writes them.
pub const EXPORT_SIZE: (u32, u32) = (1600, 1000);

/// Where exports go: `<project>/figures/`.
pub fn figures_dir(dir: &Path) -> PathBuf {
    dir.join("figures")
}

/// What the `e` key exports on each screen.
pub struct ChartChoice {
    pub screen: Screen,
    pub case: usize,
    pub output: usize,
    pub mode: usize,
    pub sweep: usize,
    pub sweep_layer: usize,
    /// The long-term set, its output and the heading (`None`: summed) of the Long-term screen.
    pub long_term: (usize, usize, Option<usize>),
}

/// The heat map of layer `layer` of sweep `sweep` (as the Sweep screen shows it), with its
/// file stem.
fn sweep_figure(
    cx: &FigureContext,
    src: &ExportSource,
    sweep: usize,
    layer: usize,
) -> (String, Result<crate::plot::Figure, PlotError>) {
    let Some(r) = src.run.sweeps.get(sweep) else {
        return ("sweep".into(), Err(PlotError::NotApplicable("the project has no [[sweep]]".into())));
    };
    let view = SweepView::new(r);
    let Some((grid, l)) = view.grid(layer).zip(view.layers.get(layer)) else {
        return ("sweep".into(), Err(PlotError::Invalid(format!("sweep layer {layer} out of range"))));
    };
    let stem = format!("sweep-{}-{}", slug(&view.name), slug(&l.name));
    let title =
        format!("{} over {} and {} (sweep \"{}\")", l.name, view.rows.label, view.columns.label, view.name);
    (stem, sweep_map(&grid, &src.run.project, Some(&view.case), &title, &cx.date))
}

/// Exports the current screen's chart, or every report figure; returns the files written.
pub fn export(src: &ExportSource, choice: &ChartChoice, all: bool) -> Result<Vec<PathBuf>, String> {
    let cx = FigureContext::new(&src.run);
    let out = figures_dir(&src.project.dir);
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    let opts = RenderOptions { width: EXPORT_SIZE.0, height: EXPORT_SIZE.1, dpi: 150.0 };
    let list: Vec<(String, Result<crate::plot::Figure, PlotError>)> = if all {
        let mut v = report::all_figures(&cx, None, 0);
        for (i, r) in src.run.sweeps.iter().enumerate() {
            for layer in 0..crate::tui::snapshot::sweep::layers(r).len() {
                v.push(sweep_figure(&cx, src, i, layer));
            }
        }
        v.extend(report::long_term_figures(&cx));
        v
    } else {
        let case_stem = src.run.cases.get(choice.case).map_or_else(|| "case".into(), |c| slug(&c.name));
        if choice.screen == Screen::LongTerm {
            return write_all(long_term_pair(&cx, src, choice.long_term), &out, &opts, false);
        }
        let one = match choice.screen {
            Screen::Model => {
                (format!("mode-shape-{}", choice.mode + 1), report::mode_shape(&cx, choice.mode, View::Iso))
            }
            Screen::Modes => ("modal-mass".to_string(), report::modal_mass(&cx)),
            Screen::Sweep => sweep_figure(&cx, src, choice.sweep, choice.sweep_layer),
            Screen::Spectra => {
                (format!("{case_stem}-overlap"), report::overlap(&cx, choice.case, None, Scale::Log10))
            }
            Screen::Response => (
                format!("{case_stem}-response-psd-{}", choice.output + 1),
                report::response_psd(&cx, choice.case, &[choice.output]),
            ),
            Screen::LongTerm | Screen::Projects | Screen::Log => {
                (format!("{case_stem}-deck-psd"), report::deck_psd(&cx, choice.case))
            }
        };
        vec![one]
    };
    write_all(list, &out, &opts, all)
}

/// The Long-term screen's figures: the exceedance of the output shown and, for a fatigue
/// output, its damage map at the heading shown.
fn long_term_pair(
    cx: &FigureContext,
    src: &ExportSource,
    (set, output, heading): (usize, usize, Option<usize>),
) -> Vec<(String, Result<crate::plot::Figure, PlotError>)> {
    let Some(lt) = src.run.long_term.get(set) else {
        let why = PlotError::NotApplicable("the project has no [[long_term]] set".into());
        return vec![("longterm".into(), Err(why))];
    };
    let stem = format!("longterm-{}", slug(&lt.report.name));
    let name = lt.report.outputs.get(output).map_or_else(|| "output".into(), |o| slug(&o.name));
    let mut v =
        vec![(format!("{stem}-exceedance-{name}"), report::longterm::exceedance_figure(cx, lt, output))];
    let has_fatigue = lt.report.outputs.get(output).is_some_and(|o| o.fatigue.is_some());
    if has_fatigue {
        let at =
            heading.and_then(|h| lt.headings_deg.get(h)).map_or_else(|| "all".into(), |d| format!("{d}"));
        v.push((
            format!("{stem}-damage-{name}-heading-{}", slug(&at)),
            report::longterm::damage_figure(cx, lt, output, heading),
        ));
    }
    v
}

/// Writes the figures of `list` as PNG files in `out`; a figure that does not apply is an
/// error only when exporting one screen's chart (`all` false).
fn write_all(
    list: Vec<(String, Result<crate::plot::Figure, PlotError>)>,
    out: &Path,
    opts: &RenderOptions,
    all: bool,
) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    let mut errors = Vec::new();
    for (stem, fig) in list {
        match fig {
            Ok(fig) => {
                let path = out.join(format!("{stem}.png"));
                match export::write(&fig, opts, export::Format::Png, &path) {
                    Ok(()) => written.push(path),
                    Err(e) => errors.push(format!("{stem}: {e}")),
                }
            }
            Err(PlotError::NotApplicable(why)) if !all => errors.push(format!("{stem}: {why}")),
            Err(PlotError::NotApplicable(_)) => {}
            Err(e) => errors.push(format!("{stem}: {e}")),
        }
    }
    if written.is_empty() && !errors.is_empty() {
        return Err(errors.join("; "));
    }
    Ok(written)
}
