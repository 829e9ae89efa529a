//! The project file `project.toml`: strict parsing (unknown keys, wrong types and missing
//! files are errors with `file:line:col`) into a validated [`Project`] description.

//!
//! [`spec`] holds the types, [`parse`] the parser of the tables as written, [`output`] that of
//! the `[[output]]` tables, [`ctx`] the positions and messages, [`preload`] `[model] preload`, [`longterm`] the `[[long_term]]` and `[[sn_curve]]` tables.

mod ctx;
mod longterm;
mod output;
mod parse;
mod preload;
mod spec;

pub use ctx::{NotRegular, regular_file};
pub use parse::{load, parse};
pub use spec::*;
