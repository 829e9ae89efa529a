//! Report figures: every figure of the tutorial project renders to a PNG of the asked size
//! that is not blank and has text in its title band; the shaded overlap region, the curves
//! and the heat-map cells land where the plot description's own axes put them; the sweep
//! maps draw the project's `[[sweep]]` results cell for cell; the export binary works with
//! HOME, XDG and fontconfig paths emptied (no system font is used).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use deckspec::export::{self, Layout, PixelRect, RenderOptions};
use deckspec::plot::build::slug;
use deckspec::plot::sweep::GridAxis;
use deckspec::plot::sweep::{sweep_map, viridis};
use deckspec::plot::{AnnotationKind, Axis, Figure, FigureKind, Rgb, Scale, SeriesKind, SweepGrid, palette};
use deckspec::project::{Pipeline, RunResult};
use deckspec::report::{self as figures, FigureContext, View};

use crate::common::tutorial_copy;

const DATE: &str = "2026-01-02";
/// Small figures keep the debug-build tests fast; the size logic is the same at any size.
const SMALL: RenderOptions = RenderOptions { width: 900, height: 560, dpi: 80.0 };

fn tutorial() -> &'static RunResult {
    static RUN: OnceLock<RunResult> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("projects/tutorial-mast");
        let project = deckspec::project::load(&dir).expect("tutorial loads");
        let mut p = Pipeline::new();
        p.disk_cache = false;
        p.run(&project, None).expect("tutorial runs")
    })
}

fn cx() -> FigureContext<'static> {
    FigureContext { run: tutorial(), date: DATE.into() }
}

fn case_index(name: &str) -> usize {
    tutorial().cases.iter().position(|c| c.name == name).expect("tutorial case")
}

/// One RGB pixel of a decoded PNG.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Px([u8; 3]);

/// A decoded 8-bit RGB image (our PNGs are written as 8-bit RGB by `export::render_png`;
/// the `png` crate the product already uses reads them, so the tests need no image crate).
struct RgbImage {
    width: u32,
    height: u32,
    pixels: Vec<Px>,
}

impl RgbImage {
    fn width(&self) -> u32 {
        self.width
    }

    fn height(&self) -> u32 {
        self.height
    }

    fn get_pixel(&self, x: u32, y: u32) -> &Px {
        assert!(x < self.width && y < self.height, "pixel ({x}, {y}) outside {}×{}", self.width, self.height);
        &self.pixels[(y * self.width + x) as usize]
    }

    fn pixels(&self) -> impl Iterator<Item = &Px> {
        self.pixels.iter()
    }
}

fn decode(bytes: &[u8]) -> RgbImage {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().expect("a valid PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("a PNG size that fits in memory")];
    let info = reader.next_frame(&mut buf).expect("a valid PNG frame");
    assert_eq!(info.bit_depth, png::BitDepth::Eight, "8-bit samples after STRIP_16");
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("PNG colour type {other:?}: the export writes RGB"),
    };
    let pixels = (0..info.height as usize)
        .flat_map(|y| {
            let line = &buf[y * info.line_size..][..info.width as usize * channels];
            line.chunks_exact(channels).map(|c| Px([c[0], c[1], c[2]])).collect::<Vec<_>>()
        })
        .collect();
    RgbImage { width: info.width, height: info.height, pixels }
}

fn render(fig: &Figure, opts: &RenderOptions) -> (RgbImage, Layout) {
    let png = export::render_png(fig, opts).expect("renders");
    let img = decode(&png.bytes);
    (img, png.layout)
}

fn is_white(p: Px) -> bool {
    p.0.iter().all(|&c| c >= 250)
}

fn dark_pixels(img: &RgbImage, r: PixelRect) -> usize {
    let mut n = 0;
    for y in r.y0.max(0)..r.y1.min(img.height() as i32) {
        for x in r.x0.max(0)..r.x1.min(img.width() as i32) {
            if img.get_pixel(x as u32, y as u32).0.iter().all(|&c| c < 120) {
                n += 1;
            }
        }
    }
    n
}

/// Pixel column of `v` on axis `a` drawn across `r` (the description's own mapping).
fn column(a: &Axis, r: PixelRect, v: f64) -> f64 {
    f64::from(r.x0) + a.fraction(v) * f64::from(r.x1 - r.x0 - 1)
}

fn row(a: &Axis, r: PixelRect, v: f64) -> f64 {
    f64::from(r.y1 - 1) - a.fraction(v) * f64::from(r.y1 - r.y0 - 1)
}

fn near(p: Px, c: [u8; 3], tol: i32) -> bool {
    p.0.iter().zip(c).all(|(&a, b)| (i32::from(a) - i32::from(b)).abs() <= tol)
}

/// The colour of `c` at `opacity` over white.
fn over_white(c: Rgb, opacity: f64) -> [u8; 3] {
    let m = |v: u8| (f64::from(v) * opacity + 255.0 * (1.0 - opacity)).round() as u8;
    [m(c.0), m(c.1), m(c.2)]
}

#[test]
fn every_figure_renders_at_its_size_with_a_titled_nonblank_image() {
    let cx = cx();
    let list = figures::all_figures(&cx, None, 0);
    // modal mass, 3 mode shapes, and per case overlap ×2, deck PSD, 3 response PSD units
    // (m, m/s², N/N·m for base forces and moments) with one extremes figure each.
    assert!(list.len() >= 4 + 2 * 6, "{} figures", list.len());
    let kinds: std::collections::BTreeSet<&str> =
        list.iter().filter_map(|(_, f)| f.as_ref().ok()).map(|f| f.kind.stem()).collect();
    for k in ["overlap", "deck-psd", "response-psd", "modal-mass", "extremes", "mode-shape"] {
        assert!(kinds.contains(k), "no {k} figure among {kinds:?}");
    }
    for (stem, fig) in &list {
        let fig = fig.as_ref().unwrap_or_else(|e| panic!("{stem}: {e}"));
        assert_eq!(fig.date, DATE);
        assert!(fig.subtitle().contains("tutorial"), "{stem}: subtitle {}", fig.subtitle());
        let (img, layout) = render(fig, &SMALL);
        assert_eq!((img.width(), img.height()), (SMALL.width, SMALL.height), "{stem}");
        let ink = img.pixels().filter(|p| !is_white(**p)).count();
        let total = (img.width() * img.height()) as usize;
        assert!(ink > total / 50, "{stem}: only {ink} of {total} pixels drawn");
        assert!(dark_pixels(&img, layout.title_band) > 200, "{stem}: no title text");
        assert_eq!(layout.plots.len(), fig.panels.len(), "{stem}");
        for (r, (x, y)) in layout.plots.iter().zip(&layout.axes) {
            assert!(r.x1 - r.x0 > 100 && r.y1 - r.y0 > 80, "{stem}: plot area {r:?}");
            assert!(x.min < x.max && y.min < y.max, "{stem}: axes");
            assert!(
                !x.unit.is_empty() || x.quantity == "mode",
                "{stem}: x axis {:?} has no unit",
                x.quantity
            );
        }
    }
}

#[test]
fn default_size_is_1600_by_1000_and_svg_carries_text() {
    let fig = figures::modal_mass(&cx()).expect("modal mass");
    let (img, _) = render(&fig, &RenderOptions::default());
    assert_eq!((img.width(), img.height()), (1600, 1000));
    let png = export::render_png(&fig, &RenderOptions::default()).expect("png");
    // pHYs: 150 dpi = 5906 px/m.
    let ppm = 5906u32.to_be_bytes();
    let at = png.bytes.windows(4).position(|w| w == b"pHYs").expect("pHYs chunk");
    assert_eq!(&png.bytes[at + 4..at + 8], &ppm);
    let (svg, _) = export::render_svg(&fig, &SMALL).expect("svg");
    assert!(svg.starts_with("<svg") && svg.contains("<text"), "{}", &svg[..200.min(svg.len())]);
    assert!(svg.contains("Effective mass fractions per mode"));
}

#[test]
fn overlap_shading_lies_only_where_both_densities_are_present() {
    let cx = cx();
    let c = case_index("short-period sea, beam");
    for scale in [Scale::Linear, Scale::Log10] {
        let fig = figures::overlap(&cx, c, None, scale).expect("overlap figure");
        let panel = &fig.panels[0];
        let SeriesKind::Band { x, upper, opacity, .. } = &panel.series[0].kind else { panic!("band first") };
        let pct = panel
            .annotations
            .iter()
            .find(|a| a.kind == AnnotationKind::Overlap)
            .and_then(|a| a.value)
            .expect("overlap %");
        // The shaded area is the overlap: ∫ min(p_e, p_s) df over the shown range equals the
        // engine's percentage within the ≤ 0.2 % of area the range leaves out (trapezoid on
        // the same grid: no other error).
        let area: f64 =
            x.windows(2).zip(upper.windows(2)).map(|(f, p)| 0.5 * (f[1] - f[0]) * (p[0] + p[1])).sum();
        assert!(
            (100.0 * area - pct).abs() <= 0.2 + 1e-3 * pct,
            "{scale:?}: band {} % vs {pct} %",
            100.0 * area
        );
        assert!(pct > 0.1, "the short-period case overlaps the mast's modes: {pct} %");

        // The tutorial's overlap is under 1 %: the band is a few pixels tall at full height,
        // and (the heave forcing weighting the axial mode at 44 Hz, `response::overlap`) a few
        // pixels wide on the linear axis that shows p_s to 160 Hz. Zoom both axes onto it
        // (the description's data unchanged) to see where it lies.
        let mut zoomed = fig.clone();
        zoomed.panels[0].y.max = 1.5 * upper.iter().copied().fold(0.0, f64::max);
        let shaded: Vec<f64> = x.iter().zip(upper).filter(|(_, u)| **u > 0.0).map(|(f, _)| *f).collect();
        let (f_lo, f_hi) = (shaded[0], shaded[shaded.len() - 1]);
        zoomed.panels[0].x.max = zoomed.panels[0].x.max.min(2.0 * f_hi);
        if scale == Scale::Log10 {
            zoomed.panels[0].x.min = zoomed.panels[0].x.min.max(0.5 * f_lo);
        }
        let (img, layout) = render(&zoomed, &SMALL);
        let (r, (ax, ay)) = (layout.plots[0], &layout.axes[0]);
        // Columns where the band is at least one pixel tall.
        let tall: Vec<f64> = x
            .iter()
            .zip(upper)
            .filter(|(_, u)| row(ay, r, 0.0) - row(ay, r, **u) >= 1.5)
            .map(|(f, _)| column(ax, r, *f))
            .collect();
        let (lo, hi) =
            (tall.iter().copied().fold(f64::INFINITY, f64::min), tall.iter().copied().fold(0.0, f64::max));
        let fill = over_white(panel.series[0].colour, *opacity);
        let mut hits = 0;
        for py in r.y0..r.y1 {
            for px in r.x0..r.x1 {
                if near(*img.get_pixel(px as u32, py as u32), fill, 6) {
                    hits += 1;
                    let col = f64::from(px);
                    assert!(
                        col >= lo - 3.0 && col <= hi + 3.0,
                        "{scale:?}: fill at column {px}, band spans {lo:.0}…{hi:.0}"
                    );
                }
            }
        }
        assert!(hits > 10, "{scale:?}: only {hits} shaded pixels");
        let (img, layout) = render(&fig, &SMALL);
        let (r, (ax, _)) = (layout.plots[0], &layout.axes[0]);
        // The structure density's peak: the topmost structure-colour pixel is at the column
        // of the description's largest p_s value.
        let SeriesKind::Line { runs, .. } = &panel.series[2].kind else { panic!("p_s line third") };
        let peak = runs.iter().flatten().max_by(|a, b| a[1].total_cmp(&b[1])).expect("points");
        let blue = [palette::BLUE.0, palette::BLUE.1, palette::BLUE.2];
        let top = (r.y0..r.y1)
            .find_map(|py| (r.x0..r.x1).find(|&px| near(*img.get_pixel(px as u32, py as u32), blue, 30)))
            .expect("structure line drawn");
        let want = column(ax, r, peak[0]);
        assert!(
            (f64::from(top) - want).abs() <= 4.0,
            "{scale:?}: p_s peak drawn at column {top}, expected {want:.0}"
        );
    }
}

#[test]
fn log_axes_report_what_they_cannot_show() {
    let cx = cx();
    let fig = figures::deck_psd(&cx, case_index("design sea, beam")).expect("deck PSD");
    for p in &fig.panels {
        assert_eq!((p.x.scale, p.y.scale), (Scale::Log10, Scale::Log10));
        let mut shown = 0;
        for s in &p.series {
            if let SeriesKind::Line { runs, .. } = &s.kind {
                for pt in runs.iter().flatten() {
                    assert!(pt[1] >= p.y.min && pt[1] > 0.0 && pt[0] >= p.x.min && pt[0] <= p.x.max);
                    shown += 1;
                }
            }
        }
        let deck_points = match &cx.run.artefacts.excitations[0].excitation {
            deckspec::project::stage::excitation::Excitation::Psd(d) => d.omega.len(),
            _ => panic!("sea case has a PSD"),
        };
        let lines = p.series.iter().filter(|s| matches!(s.kind, SeriesKind::Line { .. })).count();
        let missing = lines * deck_points - shown;
        let note = p.annotations.iter().find(|a| a.kind == AnnotationKind::Clipped);
        match note {
            Some(a) => assert!(a.text.starts_with(&format!("{missing} point(s)")), "{} vs {missing}", a.text),
            None => assert_eq!(missing, 0, "{missing} points dropped without a note"),
        }
        assert!(p.series.iter().all(|s| s.label.contains("RMS")), "RMS in every legend entry");
    }
}

#[test]
fn sweep_cells_take_their_colours_and_the_design_point_is_ringed() {
    let grid = SweepGrid {
        x: GridAxis { quantity: "peak period Tp".into(), unit: "s".into(), values: vec![2.0, 4.0, 6.0, 8.0] },
        y: GridAxis { quantity: "wave heading".into(), unit: "°".into(), values: vec![0.0, 90.0, 180.0] },
        z_quantity: "overlap".into(),
        z_unit: "%".into(),
        z: vec![vec![1.0, 2.0, 3.0, 4.0], vec![5.0, 6.0, f64::NAN, 8.0], vec![9.0, 10.0, 11.0, 12.0]],
        design: Some((6.0, 90.0)),
    };
    let fig = sweep_map(&grid, "p", Some("c"), "Overlap map", DATE).expect("sweep");
    assert!(fig.panels[0].annotations.iter().any(|a| a.kind == AnnotationKind::Clipped));
    let (img, layout) = render(&fig, &SMALL);
    let (r, (ax, ay)) = (layout.plots[0], &layout.axes[0]);
    // Corner cells: lowest value darkest (viridis start), highest brightest (end).
    for (xv, yv, z) in [(2.0, 0.0, 1.0), (8.0, 180.0, 12.0), (4.0, 90.0, 6.0)] {
        let p = img.get_pixel(column(ax, r, xv + 0.5) as u32, row(ay, r, yv + 20.0) as u32);
        let c = viridis((z - 1.0) / 11.0);
        assert!(near(*p, [c.0, c.1, c.2], 3), "cell ({xv}, {yv}) is {p:?}, expected {c:?}");
    }
    let ring = [palette::VERMILLION.0, palette::VERMILLION.1, palette::VERMILLION.2];
    let (cx0, cy0) = (column(ax, r, 6.0), row(ay, r, 90.0));
    let mut ring_px = 0;
    for py in r.y0..r.y1 {
        for px in r.x0..r.x1 {
            if near(*img.get_pixel(px as u32, py as u32), ring, 10) {
                ring_px += 1;
                let d = ((f64::from(px) - cx0).powi(2) + (f64::from(py) - cy0).powi(2)).sqrt();
                assert!(d < 20.0, "ring pixel {d:.1} px from the design point");
            }
        }
    }
    assert!(ring_px > 20, "design point not ringed ({ring_px} px)");
    let bad = SweepGrid { z: vec![vec![1.0]], ..grid };
    assert!(sweep_map(&bad, "p", None, "t", DATE).is_err());
}

#[test]
fn mode_shape_keeps_equal_scales_and_extremes_has_pdf_and_cdf() {
    let cx = cx();
    let fig = figures::mode_shape(&cx, 0, View::Iso).expect("mode 1");
    let (_, layout) = render(&fig, &SMALL);
    let (r, (ax, ay)) = (layout.plots[0], &layout.axes[0]);
    let sx = (ax.max - ax.min) / f64::from(r.x1 - r.x0);
    let sy = (ay.max - ay.min) / f64::from(r.y1 - r.y0);
    assert!((sx / sy - 1.0).abs() < 0.03, "metres per pixel {sx} vs {sy}");
    let SeriesKind::Segments { segments: und, .. } = &fig.panels[0].series[0].kind else { panic!() };
    let SeriesKind::Segments { segments: def, .. } = &fig.panels[0].series[1].kind else { panic!() };
    assert_eq!(und.len(), def.len());
    let moved = und
        .iter()
        .zip(def)
        .map(|(a, b)| (a[1][0] - b[1][0]).abs().max((a[1][1] - b[1][1]).abs()))
        .fold(0.0, f64::max);
    assert!(moved > 0.05 * 12.0 * 0.5, "the mode is drawn deformed ({moved} m)");
    assert!(figures::mode_shape(&cx, 99, View::Iso).is_err());

    let c = case_index("design sea, beam");
    // uy: the beam sea's response (ux is zero there but for rounding, so it has no ν₀⁺).
    let out = cx.run.cases[c].outputs.iter().position(|o| o.name == "lamp displacement uy").expect("output");
    let fig = figures::extremes(&cx, c, out, None).expect("extremes");
    assert_eq!(fig.kind, FigureKind::Extremes);
    assert_eq!(fig.panels.len(), 2);
    let e_max =
        fig.panels[0].annotations.iter().find(|a| a.kind == AnnotationKind::Extreme).and_then(|a| a.value);
    let reported = cx.run.cases[c].outputs[out].davenport.expected_max.value();
    // Same engine and the same |y| convention as `deckspec run`: equal to print precision.
    let (a, b) = (e_max.expect("E[max]"), reported.expect("reported E[max]"));
    assert!((a - b).abs() <= 1e-9 * b.abs(), "{a} vs {b}");
    // The CDF rises from ≈0 to ≈1 over the shown range.
    let SeriesKind::Line { runs, .. } = &fig.panels[1].series[0].kind else { panic!() };
    let pts: Vec<&[f64; 2]> = runs.iter().flatten().collect();
    assert!(pts[0][1] < 0.01 && pts[pts.len() - 1][1] > 0.99);
    assert!(pts.windows(2).all(|w| w[1][1] >= w[0][1]));
}

/// Two small sweeps added to the tutorial copy: Hs × Tp over the design sea, Tp × heading
/// over the short-period sea (10 sea states).
const TUTORIAL_SWEEPS: &str = r#"
[[sweep]]
name = "Hs x Tp"
case = "design sea, beam"
hs = [2.0, 5.0]
tp = [7.0, 9.0, 11.0]

[[sweep]]
name = "Tp x heading"
case = "short-period sea, beam"
tp = [1.5, 2.0]
heading_deg = [90.0, 180.0]
"#;

fn tutorial_with_sweeps() -> (tempfile::TempDir, PathBuf) {
    let (tmp, dir) = tutorial_copy();
    let toml = dir.join("project.toml");
    let text = std::fs::read_to_string(&toml).expect("read") + TUTORIAL_SWEEPS;
    std::fs::write(&toml, text).expect("write");
    (tmp, dir)
}

#[test]
fn sweep_maps_draw_the_project_sweeps_cell_for_cell() {
    let (_tmp, dir) = tutorial_with_sweeps();
    let project = deckspec::project::load(&dir).expect("tutorial with sweeps loads");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let run = p.run(&project, None).expect("runs");
    assert_eq!(run.sweeps.len(), 2);
    let cx = FigureContext { run: &run, date: DATE.into() };
    let maps = figures::sweep_figures(&cx);
    let names: Vec<&str> = maps.iter().map(|(n, _)| n.as_str()).collect();
    // Per sweep: the overlap, and the worst E[max] of each output and unit (lamp
    // displacement, lamp acceleration, base in N and in N·m).
    assert_eq!(maps.len(), 2 * (1 + run.sweeps[0].worst_expected_max.len()), "{names:?}");
    for n in ["sweep-hs-x-tp-overlap", "sweep-tp-x-heading-overlap", "sweep-hs-x-tp-base-n-m"] {
        assert!(names.contains(&n), "no {n} among {names:?}");
    }
    for sw in &run.sweeps {
        let stem = format!("sweep-{}", slug(&sw.name));
        let matrices = std::iter::once((format!("{stem}-overlap"), &sw.overlap_percent)).chain(
            sw.worst_expected_max.iter().map(|w| {
                let several = sw.worst_expected_max.iter().filter(|o| o.name == w.name).count() > 1;
                let name = if several {
                    format!("{stem}-{}-{}", slug(&w.name), slug(&w.unit))
                } else {
                    format!("{stem}-{}", slug(&w.name))
                };
                (name, &w.values)
            }),
        );
        for (name, values) in matrices {
            let fig = maps.iter().find(|(n, _)| *n == name).map(|(_, f)| f).expect("figure of the matrix");
            let fig = fig.as_ref().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(fig.kind, FigureKind::SweepMap);
            assert_eq!(fig.case.as_deref(), Some(sw.case.as_str()));
            let panel = &fig.panels[0];
            // Tp on x in both kinds; the Tp × heading sweep (Tp along its rows) is transposed.
            assert_eq!(panel.x.quantity, "peak period Tp", "{name}");
            assert_eq!(panel.x.unit, "s");
            let tp_rows = sw.rows.name == "tp_s";
            assert_eq!(panel.y.quantity, if tp_rows { "wave heading" } else { "significant wave height Hs" });
            let SeriesKind::Cells { cells } = &panel.series[0].kind else { panic!("{name}: no cells") };
            assert_eq!(cells.len(), sw.points);
            for (i, &r) in sw.rows.values.iter().enumerate() {
                for (j, &c) in sw.columns.values.iter().enumerate() {
                    let (x, y) = if tp_rows { (r, c) } else { (c, r) };
                    let cell = cells
                        .iter()
                        .find(|k| k.x0 < x && x < k.x1 && k.y0 < y && y < k.y1)
                        .unwrap_or_else(|| panic!("{name}: no cell at ({x}, {y})"));
                    let want = values[i][j].expect("every point has a value");
                    // The same number, moved only.
                    assert_eq!(cell.z, want, "{name}: cell ({x}, {y})");
                }
            }
            let SeriesKind::Points { points, .. } = &panel.series[1].kind else {
                panic!("{name}: no design")
            };
            let (dr, dc) = (sw.design.row_value, sw.design.column_value);
            assert_eq!(points[0], if tp_rows { [dr, dc] } else { [dc, dr] }, "{name}: design point");
        }
    }
    let (img, _) = render(maps[0].1.as_ref().expect("overlap map"), &SMALL);
    assert_eq!((img.width(), img.height()), (SMALL.width, SMALL.height));
}

#[test]
fn export_sweep_writes_the_maps_or_says_why_not() {
    let (_tmp, dir) = tutorial_with_sweeps();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_deckspec"))
        .args(["export"])
        .arg(&dir)
        .args(["--sweep", "--size", "640x400", "--dpi", "60"])
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "export failed: {stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    for f in [
        "sweep-hs-x-tp-overlap.png",
        "sweep-tp-x-heading-overlap.png",
        "sweep-tp-x-heading-lamp-displacement.png",
    ] {
        assert!(stdout.lines().any(|l| l.ends_with(f)), "{f} not written:\n{stdout}");
    }
    // Without sweeps in the project: said on stderr, the other figures still written.
    let (_tmp2, plain) = tutorial_copy();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_deckspec"))
        .args(["export"])
        .arg(&plain)
        .args(["--sweep", "--case", "short-period sea, beam", "--size", "640x400", "--dpi", "60"])
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "export failed: {stderr}");
    assert!(stderr.contains("skipped sweep maps: the project has no [[sweep]] over case"), "{stderr}");
    assert!(!String::from_utf8_lossy(&out.stdout).contains("sweep-"));
}

#[test]
fn export_binary_needs_no_system_fonts() {
    let (_tmp, dir) = tutorial_copy();
    let empty = tempfile::tempdir().expect("empty dir");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_deckspec"))
        .args(["export"])
        .arg(&dir)
        .args(["--case", "short-period sea, beam", "--size", "640x400", "--dpi", "60"])
        .env_clear()
        .env("HOME", "")
        .env("XDG_DATA_HOME", empty.path())
        .env("XDG_DATA_DIRS", empty.path())
        .env("XDG_CONFIG_HOME", empty.path())
        .env("FONTCONFIG_PATH", empty.path())
        .env("FONTCONFIG_FILE", empty.path().join("none.conf"))
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "export failed: {stderr}");
    let paths: Vec<PathBuf> = String::from_utf8_lossy(&out.stdout).lines().map(PathBuf::from).collect();
    assert!(paths.len() >= 8, "{paths:?}\n{stderr}");
    for p in &paths {
        assert!(p.starts_with(dir.join("figures")), "{}", p.display());
        let img = decode(&std::fs::read(p).expect("written"));
        assert_eq!((img.width(), img.height()), (640, 400), "{}", p.display());
    }
    assert!(paths.iter().any(|p| p.ends_with("short-period-sea-beam-overlap.png")), "{paths:?}");

    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_deckspec"))
        .args(["export"])
        .arg(&dir)
        .args(["--size", "big"])
        .output()
        .expect("runs");
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("WIDTHxHEIGHT"));
}

/// `deckspec export` on a project with a `[[long_term]]` set: the exceedance of every output,
/// the damage map and the fatigue ranking are written as PNGs of the asked size and listed on
/// stdout; the figures carry the set's own numbers (return levels marked at their values, the
/// damage cells summed over the headings).
#[test]
fn export_writes_the_long_term_figures() {
    let (_tmp, dir) = crate::common::long_term_strip();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_deckspec"))
        .args(["export"])
        .arg(&dir)
        .args(["--size", "640x400", "--dpi", "60"])
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "export failed: {stderr}");
    let listed: Vec<PathBuf> = String::from_utf8_lossy(&out.stdout).lines().map(PathBuf::from).collect();
    let figures = dir.join("figures");
    let mut want: Vec<String> = ["sxx", "syy", "txy"]
        .iter()
        .flat_map(|c| ["top", "mid", "bottom"].map(|s| format!("root-{s}-{c}")))
        .chain(["tip-uz".to_string()])
        .map(|o| format!("longterm-two-headings-exceedance-{o}.png"))
        .collect();
    want.extend([
        "longterm-two-headings-damage.png".into(),
        "longterm-two-headings-fatigue-ranking.png".into(),
    ]);
    for f in &want {
        let path = figures.join(f);
        assert!(listed.contains(&path), "{f} not listed:\n{listed:?}");
        let img = decode(&std::fs::read(&path).unwrap_or_else(|e| panic!("{f}: {e}")));
        assert_eq!((img.width(), img.height()), (640, 400), "{f}");
        assert!(img.pixels().any(|p| !is_white(*p)), "{f} is blank");
    }
    assert_eq!(listed.iter().filter(|p| p.to_string_lossy().contains("longterm-")).count(), want.len());

    // The figures' data: the run's own numbers.
    let project = deckspec::project::load(&dir).expect("loads");
    let mut p = Pipeline::new();
    p.disk_cache = false;
    let run = p.run(&project, None).expect("runs");
    let cx = FigureContext { run: &run, date: DATE.into() };
    let figs = figures::long_term_figures(&cx);
    let lt = &run.long_term[0];
    let tip = lt.report.outputs.iter().position(|o| o.name == "tip uz").expect("tip");
    let (_, fig) =
        figs.iter().find(|(n, _)| n == "longterm-two-headings-exceedance-tip-uz").expect("tip curve");
    let fig = fig.as_ref().expect("tip curve builds");
    assert_eq!(fig.kind, FigureKind::Exceedance);
    let panel = &fig.panels[0];
    assert_eq!((panel.x.label(), panel.y.scale), ("peak of tip uz (m)".to_string(), Scale::Log10));
    let marked: Vec<f64> = panel
        .series
        .iter()
        .filter_map(|s| match &s.kind {
            SeriesKind::VLines { x, .. } => Some(x[0]),
            _ => None,
        })
        .collect();
    let values: Vec<f64> = lt.report.outputs[tip].return_values.iter().map(|r| r.value).collect();
    assert_eq!(marked, values, "one vertical marker per return level, at its value");
    assert!(panel.series.iter().any(|s| s.label.starts_with("100-year return level")));
    // The horizontal marker sits at the curve's probability at the level: the curve is
    // log-linear between its points (41 of them), so P·N = 1 holds to the interpolation's
    // error; checked here only that it lies between the neighbouring points' probabilities.
    let curve = figures::longterm::exceedance_curve(lt, tip).expect("curve");
    for l in &curve.levels {
        let p = l.probability.expect("the level is on the curve");
        let k =
            curve.points.windows(2).position(|w| w[0][0] <= l.value && l.value <= w[1][0]).expect("bracket");
        assert!(curve.points[k + 1][1] <= p && p <= curve.points[k][1], "{} y: {p}", l.return_period_years);
    }
    let e = figures::longterm::damage_grid(lt, tip).expect_err("no fatigue on a displacement");
    assert_eq!(
        e.to_string(),
        "not applicable: long-term set \"two headings\": tip uz has no fatigue request ([[long_term.fatigue]])"
    );
    let (_, dmg) = figs.iter().find(|(n, _)| n == "longterm-two-headings-damage").expect("damage map");
    let dmg = dmg.as_ref().expect("damage builds");
    assert_eq!(dmg.kind, FigureKind::FatigueDamage);
    let top = lt.report.outputs.iter().find(|o| o.name == lt.fatigue_ranking[0].output).expect("top");
    let per_cell = &top.fatigue.as_ref().expect("fatigue").per_cell;
    let SeriesKind::Cells { cells } = &dmg.panels[0].series[0].kind else { panic!("no cells") };
    assert_eq!(cells.len(), 9);
    for (i, &hs) in lt.hs_m.iter().enumerate() {
        for (j, &tp) in lt.tp_s.iter().enumerate() {
            let c = cells.iter().find(|c| c.x0 < tp && tp < c.x1 && c.y0 < hs && hs < c.y1).expect("cell");
            assert_eq!(c.z, per_cell[0][3 * i + j] + per_cell[1][3 * i + j], "Hs {hs}, Tp {tp}");
        }
    }
    let SeriesKind::Bars { bars, .. } = &dmg.panels[1].series[0].kind else { panic!("no heading bars") };
    let sums: Vec<f64> = per_cell.iter().map(|r| r.iter().sum()).collect();
    assert_eq!(bars.iter().map(|b| b.y1).collect::<Vec<_>>(), sums);
}
