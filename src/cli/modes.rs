//! `deckspec modes`: the natural modes of a model, as an aligned table or JSON.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use deckspec::eigen::EigenOptions;
use deckspec::element::MeshQuality;
use deckspec::model::{Dof, MassFormulation};
use deckspec::modes::{ModalAnalysis, ModalOptions};
use deckspec::project::text::printable_lines;
use serde_json::json;

/// Output format of the commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Table,
    Json,
}

/// Arguments of `deckspec modes`.
#[derive(Debug, clap::Args)]
pub struct ModesArgs {
    /// The model (.inp, Abaqus/CalculiX subset).
    pub model: PathBuf,
    /// Number of modes (default: the model's *FREQUENCY request, else 30).
    #[arg(long)]
    pub modes: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Lumped instead of consistent mass matrices.
    #[arg(long)]
    pub lumped: bool,
    /// Relative residual tolerance of the Lanczos Ritz pairs, in (0, 1e-4] (default 1e-10;
    /// 1e-8 saves a few Lanczos blocks).
    #[arg(long)]
    pub tol: Option<f64>,
    /// Also write the assembled K and M (free DOFs, upper triangle) as Matrix Market files
    /// K.mtx and M.mtx into this folder.
    #[arg(long, value_name = "DIR")]
    pub export_mtx: Option<PathBuf>,
    /// Also write the modal basis (schema deckspec.basis/1: frequencies, participation
    /// factors, mode shapes, reactions, section forces and shell stresses) to this JSON file.
    #[arg(long, value_name = "FILE")]
    pub export_basis: Option<PathBuf>,
    /// Nodes of the exported basis's node table: `all`, `none` or a node set.
    #[arg(long, value_name = "all|none|SET", default_value = "all", requires = "export_basis")]
    pub nodes: deckspec::input::modal::NodeSelection,
}

/// The static state of a prestressed run (issue #19), as the table and the JSON report it
/// (the library's, which `deckspec run` reports too).
pub use deckspec::statics::StaticSummary;

/// Reads the model and solves its modes (about the static state of its preload when it has
/// one); also returns the mesh quality of its shells and the static state's summary.
pub fn analyse(
    path: &Path,
    modes: Option<usize>,
    lumped: bool,
    tol: Option<f64>,
) -> anyhow::Result<(ModalAnalysis, Option<MeshQuality>, Option<StaticSummary>)> {
    // Progress on stderr (stdout holds the table or the JSON): a large model or many modes
    // take minutes, and the memory estimate comes before the factorisation.
    let say = |m: &str| eprintln!("· {}", printable_lines(m));
    say(&format!("reading {}", path.display()));
    let mut model = deckspec::input::read_model(path)?;
    if lumped {
        model.mass_formulation = MassFormulation::Lumped;
    }
    let defaults = EigenOptions::default();
    let eigen = EigenOptions {
        modes: modes.or(model.modes_requested).unwrap_or(30),
        tol: tol.unwrap_or(defaults.tol),
        ..defaults
    };
    let opts = ModalOptions { eigen, reference: None };
    let (analysis, summary) = match &model.preload {
        Some(case) => {
            let (a, state) = deckspec::modes::analyse_prestressed_with_progress(&model, case, &opts, &say)?;
            (a, Some(state.summary(&model)))
        }
        None => (deckspec::modes::analyse_with_progress(&model, &opts, &say)?, None),
    };
    Ok((analysis, deckspec::element::mesh_quality(&model), summary))
}

/// Runs the command.
pub fn run(args: &ModesArgs) -> anyhow::Result<()> {
    let (analysis, quality, preload) = analyse(&args.model, args.modes, args.lumped, args.tol)?;
    if let Some(file) = &args.export_basis {
        deckspec::input::modal::basis::export_model_basis(
            &args.model,
            args.lumped,
            &analysis,
            &args.nodes,
            file,
        )?;
    }
    if let Some(dir) = &args.export_mtx {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        deckspec::assembly::write_matrix_market(&analysis.system.k, &dir.join("K.mtx"))?;
        deckspec::assembly::write_matrix_market(&analysis.system.m, &dir.join("M.mtx"))?;
    }
    match args.format {
        Format::Table => {
            print!("{}", printable_lines(&table(&args.model, &analysis, quality.as_ref(), preload.as_ref())));
        }
        Format::Json => {
            let doc = to_json(&args.model, &analysis, quality.as_ref(), preload.as_ref());
            println!("{}", serde_json::to_string_pretty(&doc)?);
        }
    }
    Ok(())
}

fn dir_map(values: impl Fn(usize) -> f64) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    for d in Dof::ALL {
        m.insert(d.key().into(), json!(values(d.index())));
    }
    serde_json::Value::Object(m)
}

/// The JSON document of `deckspec modes --format json` (schema `deckspec.modes/1`; `preload`
/// is null without a static state).
pub fn to_json(
    path: &Path,
    a: &ModalAnalysis,
    quality: Option<&MeshQuality>,
    preload: Option<&StaticSummary>,
) -> serde_json::Value {
    let mut cumulative = [0.0; 6];
    let modes: Vec<serde_json::Value> = (0..a.modes.len())
        .map(|i| {
            for (k, c) in cumulative.iter_mut().enumerate() {
                *c += a.effective_mass_fraction(i, k);
            }
            let f = a.frequency_hz(i);
            let cum = cumulative;
            json!({
                "mode": i + 1,
                "frequency_hz": f,
                "period_s": if f > 0.0 { json!(1.0 / f) } else { serde_json::Value::Null },
                "rigid": i < a.modes.rigid,
                "participation": dir_map(|k| a.participation[i][k]),
                "effective_mass_fraction": dir_map(|k| a.effective_mass_fraction(i, k)),
                "cumulative_mass_fraction": dir_map(|k| cum[k]),
                "residual": a.modes.residual[i],
            })
        })
        .collect();
    json!({
        "schema": "deckspec.modes/1",
        "model": path.display().to_string(),
        "dofs": a.system.n(),
        "total_mass_kg": { "x": a.total_mass[0], "y": a.total_mass[1], "z": a.total_mass[2] },
        "reference_point_m": a.reference,
        "rigid_modes": a.modes.rigid,
        "modes": modes,
        "timing_s": { "elements": a.timing.elements, "assemble": a.timing.assemble, "factor": a.timing.factor,
                      "solve": a.timing.solve, "sturm": a.timing.sturm },
        // NaN-propagating (f64::max would drop a NaN and print 0.0 where the table says NaN);
        // serde_json writes a NaN as null.
        "residual_max": a.modes.residual.iter().copied().fold(0.0, |m: f64, r| if m.is_nan() || r.is_nan() { f64::NAN } else { m.max(r) }),
        "m_orthogonality": a.modes.m_orthogonality,
        "mesh_quality": quality,
        "preload": preload,
        "warnings": a.warnings.iter().map(ToString::to_string).collect::<Vec<_>>(),
    })
}

/// The aligned table of `deckspec modes`.
pub fn table(
    path: &Path,
    a: &ModalAnalysis,
    quality: Option<&MeshQuality>,
    preload: Option<&StaticSummary>,
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} free DOFs, mass x {:.1} kg, y {:.1} kg, z {:.1} kg, base reference ({:.3}, {:.3}, {:.3}) m",
        path.display(),
        a.system.n(),
        a.total_mass[0],
        a.total_mass[1],
        a.total_mass[2],
        a.reference[0],
        a.reference[1],
        a.reference[2]
    );
    if let Some(p) = preload {
        let r = p.reaction_force_sum_n;
        let _ = writeln!(
            s,
            "prestressed about load case `{}`: max displacement {:.4e} m{}, reactions sum ({:.6e}, {:.6e}, \
             {:.6e}) N",
            p.load_case,
            p.max_displacement_m,
            p.max_displacement_node.map_or_else(String::new, |n| format!(" at node {n}")),
            r[0],
            r[1],
            r[2]
        );
    }
    let _ = writeln!(
        s,
        "{:>4} {:>11} {:>10} | {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} | {:>9}",
        "mode", "f [Hz]", "T [s]", "mx [%]", "my [%]", "mz [%]", "Σmx [%]", "Σmy [%]", "Σmz [%]", "residual"
    );
    let mut cum = [0.0; 3];
    for i in 0..a.modes.len() {
        let f = a.frequency_hz(i);
        let frac: [f64; 3] = std::array::from_fn(|k| 100.0 * a.effective_mass_fraction(i, k));
        for k in 0..3 {
            cum[k] += frac[k];
        }
        let period = if i < a.modes.rigid { "rigid".to_string() } else { format!("{:.4}", 1.0 / f) };
        let _ = writeln!(
            s,
            "{:>4} {:>11.5} {:>10} | {:>7.2} {:>7.2} {:>7.2} | {:>7.2} {:>7.2} {:>7.2} | {:>9.1e}",
            i + 1,
            f,
            period,
            frac[0],
            frac[1],
            frac[2],
            cum[0],
            cum[1],
            cum[2],
            a.modes.residual[i]
        );
    }
    let _ = writeln!(
        s,
        "timing [s]: elements {:.3}, assemble {:.3}, factor {:.3}, solve {:.3}, Sturm check {:.3}",
        a.timing.elements, a.timing.assemble, a.timing.factor, a.timing.solve, a.timing.sturm
    );
    if let Some(q) = quality {
        let _ = writeln!(s, "{q}");
    }
    for w in &a.warnings {
        let _ = writeln!(s, "{w}");
    }
    s
}
