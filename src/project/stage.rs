//! The stages of a project run, one pure function each — the one [`super::Pipeline`] calls
//! and the tests call: [`parse`] (the model and the project↔model checks), [`modes`], [`basis`]
//! (output selection and coefficients), [`excitation`] (per case, with the sea-case helpers)
//! and [`response`] (per case). No caches and no I/O beyond reading the inputs they name;
//! the pipeline keys and keeps their results.

pub mod basis;
pub mod counters;
pub mod excitation;
pub mod modes;
pub mod parse;
pub mod response;

pub use basis::basis_stage;
pub use counters::{StageCounters, StageTimings};
pub use excitation::excitation_stage;
pub use modes::{analysis_from_modes, modes_stage};
pub use parse::{parse_stage, validate};
pub use response::{damping_ratios, response_stage};
