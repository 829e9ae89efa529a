//! `deckspec export <project>`: runs the project and writes every report figure (PNG, SVG, or
//! the plot descriptions as JSON) to `<project>/figures/` or `--out`, printing each path:
//! the case figures, the sweep maps with `--sweep`, and the figures of each `[[long_term]]`
//! set (`longterm-<set>-exceedance-<output>`, `longterm-<set>-damage`,
//! `longterm-<set>-fatigue-ranking`).
//! Exit codes: 0 ok, 1 analysis or drawing error, 2 usage/input error.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use deckspec::export::{self, RenderOptions};
use deckspec::plot::{Figure, PlotError};
use deckspec::project::text::printable_lines;
use deckspec::project::{Pipeline, ProjectError};
use deckspec::report::{self, FigureContext};

/// File format of `deckspec export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    Png,
    Svg,
    /// The backend-neutral plot descriptions (deckspec::plot::Figure as JSON).
    Json,
}

/// Arguments of `deckspec export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The project folder (holding project.toml).
    pub project: PathBuf,
    /// Output folder (default: <project>/figures).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Export only the case with this name.
    #[arg(long)]
    pub case: Option<String>,
    /// File format.
    #[arg(long, value_enum, default_value = "png")]
    pub format: ExportFormat,
    /// Figure size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "1600x1000")]
    pub size: String,
    /// Resolution (dots per inch): scales text and lines; stored in the PNG.
    #[arg(long, default_value_t = 150.0)]
    pub dpi: f64,
    /// Also run the project's `[[sweep]]` tables and map their overlap and worst expected
    /// maxima (without it the sweeps are not run).
    #[arg(long)]
    pub sweep: bool,
    /// Add a seeded Monte Carlo check with this many records to the extreme-value figures.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub monte_carlo: usize,
}

/// Runs `deckspec export`.
pub fn run(args: &ExportArgs) -> ExitCode {
    let (width, height) = match export::parse_size(&args.size) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: --size: {e}");
            return ExitCode::from(2);
        }
    };
    let opts = RenderOptions { width, height, dpi: args.dpi };
    let mut project = match deckspec::project::load(&args.project) {
        Ok(p) => p,
        Err(e) => return fail(&e),
    };
    if !args.sweep {
        // The figures without `--sweep` do not need them: do not spend the run's time on them.
        project.sweeps.clear();
    }
    let mut pipeline = Pipeline::new();
    pipeline.progress = Some(Box::new(|m| eprintln!("· {}", printable_lines(m))));
    let run = match pipeline.run(&project, args.case.as_deref()) {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    let out = args.out.clone().unwrap_or_else(|| project.dir.join("figures"));
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("error: {}: cannot create: {e}", out.display());
        return ExitCode::from(1);
    }
    let cx = FigureContext::new(&run);
    let mut list = report::all_figures(&cx, None, args.monte_carlo);
    if args.sweep {
        let maps = report::sweep_figures(&cx);
        if maps.is_empty() {
            let why = match &args.case {
                Some(c) => format!("the project has no [[sweep]] over case \"{c}\""),
                None => {
                    "the project has no [[sweep]] table (assets/manual/projects.md, \"Sweeps\")".to_string()
                }
            };
            list.push(("sweep maps".to_string(), Err(PlotError::NotApplicable(why))));
        }
        list.extend(maps);
    }
    // The `[[long_term]]` sets (those over `--case` only, with it): the exceedance of every
    // output, the damage map and the fatigue ranking (`report::longterm`).
    list.extend(report::long_term_figures(&cx));
    let mut failed = false;
    for (stem, fig) in list {
        match fig {
            Ok(fig) => match write(&fig, &opts, args.format, &out, &stem) {
                Ok(path) => println!("{}", path.display()),
                Err(e) => {
                    eprintln!("error: {stem}: {e}");
                    failed = true;
                }
            },
            Err(PlotError::NotApplicable(why)) => eprintln!("skipped {stem}: {why}"),
            Err(e) => {
                eprintln!("error: {stem}: {e}");
                failed = true;
            }
        }
    }
    if failed { ExitCode::from(1) } else { ExitCode::SUCCESS }
}

fn fail(e: &ProjectError) -> ExitCode {
    eprintln!("error: {}", printable_lines(&e.to_string()));
    ExitCode::from(e.exit_code())
}

fn write(
    fig: &Figure,
    opts: &RenderOptions,
    format: ExportFormat,
    dir: &Path,
    stem: &str,
) -> Result<PathBuf, String> {
    let (fmt, ext) = match format {
        ExportFormat::Png => (Some(export::Format::Png), "png"),
        ExportFormat::Svg => (Some(export::Format::Svg), "svg"),
        ExportFormat::Json => (None, "json"),
    };
    let path = dir.join(format!("{stem}.{ext}"));
    if let Some(f) = fmt {
        export::write(fig, opts, f, &path).map_err(|e| e.to_string())?;
    } else {
        let s = serde_json::to_string_pretty(fig).map_err(|e| e.to_string())?;
        std::fs::write(&path, s).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    Ok(path)
}
