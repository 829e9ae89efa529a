//! `deckspec tui [DIR]` (and `deckspec` alone): the terminal workbench.

use std::io::IsTerminal as _;
use std::path::PathBuf;

/// Arguments of `deckspec tui`.
#[derive(Debug, Default, clap::Args)]
pub struct TuiArgs {
    /// A folder of project folders, or one project folder (default: projects/).
    pub dir: Option<PathBuf>,
    /// Key bindings (TOML, see assets/keys.toml); default ~/.config/deckspec/keys.toml if present.
    #[arg(long)]
    pub keys: Option<PathBuf>,
    /// Log file (default: <DIR>/.deckspec/workbench.log).
    #[arg(long)]
    pub log: Option<PathBuf>,
    /// Plain dots instead of Braille on charts (fonts without Braille).
    #[arg(long)]
    pub no_braille: bool,
}

/// Whether stdin and stdout are a terminal.
pub fn is_terminal() -> bool {
    std::io::stdout().is_terminal() && std::io::stdin().is_terminal()
}

/// Runs the workbench.
pub fn run(args: &TuiArgs, default_dir: fn() -> PathBuf) -> anyhow::Result<()> {
    let dir = args.dir.clone().unwrap_or_else(default_dir);
    if !dir.is_dir() {
        anyhow::bail!("{}: not a folder", dir.display());
    }
    deckspec::tui::runtime::run(&deckspec::tui::runtime::Options {
        dir,
        keys: args.keys.clone(),
        log_file: args.log.clone(),
        no_braille: args.no_braille,
    })
    // The anyhow boundary; `{:#}` prints what it printed before (Terminal is transparent, so
    // the chain is the io error's own, and a key-file error has no source).
    .map_err(anyhow::Error::from)
}
