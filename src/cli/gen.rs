//! `deckspec gen crane`: writes a parametric deck-crane model (`.inp`) from a preset, with
//! the mesh density as options; prints the generator's mass account.

use std::path::PathBuf;

use anyhow::{Context, bail};
use deckspec::generate::crane::{Crane, LinkRecord};

/// Arguments of `deckspec gen`.
#[derive(Debug, clap::Args)]
pub struct GenArgs {
    #[command(subcommand)]
    pub what: GenWhat,
}

/// What to generate.
#[derive(Debug, clap::Subcommand)]
pub enum GenWhat {
    /// A luffing-jib ship deck crane (pedestal, slewing column, king post, box jib, ropes).
    Crane(CraneArgs),
}

/// Arguments of `deckspec gen crane`.
#[derive(Debug, clap::Args)]
pub struct CraneArgs {
    /// Preset: b570 (shells + beams) or b577 (shells + cables).
    #[arg(long, default_value = "b570")]
    pub preset: String,
    /// Nodes around the pedestal and column (multiple of 8); default from the preset.
    #[arg(long)]
    pub n_circ: Option<usize>,
    /// Target element length along the members (m); default from the preset.
    #[arg(long)]
    pub element_length: Option<f64>,
    /// Output file (default: standard output).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Runs `deckspec gen`.
pub fn run(args: &GenArgs) -> anyhow::Result<()> {
    let GenWhat::Crane(a) = &args.what;
    let Some(mut crane) = Crane::preset(&a.preset) else {
        bail!("unknown crane preset {:?} (expected b570 or b577)", a.preset);
    };
    if let Some(n) = a.n_circ {
        crane.n_circ = n;
    }
    if let Some(l) = a.element_length {
        crane.element_length = l;
    }
    let model = crane.build()?;
    match &a.output {
        Some(p) => std::fs::write(p, &model.inp).with_context(|| format!("cannot write {}", p.display()))?,
        None => print!("{}", model.inp),
    }
    let bodies = model.links.iter().filter(|l| matches!(l, LinkRecord::RigidBody { .. })).count();
    eprintln!(
        "crane {}: {} nodes ({} fixed, ≤ {} free DOFs before the links), {} shells, {} beams, {} cables, \
         {bodies} rigid bodies, {} pins",
        a.preset,
        model.nodes,
        model.fixed_nodes,
        model.dof_bound(),
        model.shells,
        model.beams,
        model.cables,
        model.links.len() - bodies
    );
    for (name, m) in &model.mass.items {
        eprintln!("  {name:<20} {m:>12.1} kg");
    }
    eprintln!("  {:<20} {:>12.1} kg", "total", model.mass.total());
    if let Some(t) = model.luffing_tension {
        eprintln!("  luffing rope pretension {:.1} kN each", t / 1e3);
    }
    if let Some(t) = model.hoist_tension {
        eprintln!("  hoist rope pretension {:.1} kN", t / 1e3);
    }
    Ok(())
}
